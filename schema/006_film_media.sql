-- olhar schema, migration 6: the film's media file. `media` is the path
-- (absolute) or URL of the video a film's observations are taken from, as
-- `film add --media` or `film edit --media` gives it; `annotate export
-- --format eaf` names it in the ELAN document's MEDIA_DESCRIPTOR. NULL: not
-- known. An edit of it is kept in film_history like the film's other
-- fields, so film_history gets the column too and the trigger that keeps
-- the earlier versions (schema/005_folded_names.sql) is made anew with it.
--
-- A database of an earlier version that olhar may not write is
-- read as it is: olhar reads the columns only where they exist
-- (db_film_media and db_film_history look for them first), so films are
-- read as having no media file known.
-- olhar: read-compatible
ALTER TABLE film ADD COLUMN media TEXT
	CHECK (media IS NULL OR (length(media) > 0 AND media = trim(media)));

ALTER TABLE film_history ADD COLUMN media TEXT;

DROP TRIGGER film_keep_history;
CREATE TRIGGER film_keep_history AFTER UPDATE ON film
WHEN OLD.title IS NOT NEW.title OR OLD.year IS NOT NEW.year
	OR OLD.studio IS NOT NEW.studio OR OLD.style IS NOT NEW.style
	OR OLD.fps IS NOT NEW.fps OR OLD.media IS NOT NEW.media
	OR OLD.deleted IS NOT NEW.deleted OR OLD.merged_into IS NOT NEW.merged_into
BEGIN
	INSERT INTO film_history (film_id, change, changed_at, title, year, studio,
		style, fps, media)
	VALUES (OLD.id,
		CASE WHEN NEW.deleted = 1 AND OLD.deleted = 0 THEN 'delete'
		     WHEN NEW.merged_into IS NOT NULL AND OLD.merged_into IS NULL THEN 'merge'
		     ELSE 'update' END,
		strftime('%Y-%m-%dT%H:%M:%fZ', 'now'),
		OLD.title, OLD.year, OLD.studio, OLD.style, OLD.fps, OLD.media);
END;
