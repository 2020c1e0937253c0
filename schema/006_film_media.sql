-- olhar schema, migration 6: the film's media file. `media` is the path (absolute) or
-- URL of the video a film's observations are taken from, as `film add
-- --media` gives it; `annotate export --format eaf` names it in the ELAN
-- document's MEDIA_DESCRIPTOR. NULL: not known.
--
-- A database of an earlier version that olhar may not write is
-- read as it is: olhar reads the column only through db_film_media, which
-- finds no media in a database that lacks it.
-- olhar: read-compatible
ALTER TABLE film ADD COLUMN media TEXT
	CHECK (media IS NULL OR (length(media) > 0 AND media = trim(media)));
