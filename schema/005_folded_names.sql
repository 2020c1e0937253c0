-- olhar schema, migration 5: names that cannot split. A film's title, a character's
-- name within its film and an annotator's name are unique under the
-- folding that lookups use (lower case, Latin accents removed, '_' and
-- runs of spaces as one space: olhar's name_fold), kept in `folded`. A
-- film can be edited and removed, and both are kept in film_history; an
-- annotator can be renamed or merged into another, kept in
-- annotator_history. A row merged into another keeps its place (earlier
-- versions of observations still name it) with merged_into set.
--
-- olhar_fold() is name_fold, registered by olhar on its own connections;
-- it is only called here, while the existing names are folded. Before
-- this migration runs, olhar looks for names that fold alike: it refuses
-- to upgrade while there are any, unless asked to merge them (db init
-- --merge-names), and then it moves their observations first, in the
-- upgrade's transaction. The UPDATEs that set merged_into below mark the
-- names so merged. See docs/schema.md.
--
-- Not read-compatible: olhar reads the new columns (folded, deleted,
-- merged_into), so a read-only database without this migration is not
-- read as it is; it is upgraded where it can be written.

ALTER TABLE film ADD COLUMN folded TEXT NOT NULL DEFAULT '';
ALTER TABLE film ADD COLUMN deleted INTEGER NOT NULL DEFAULT 0 CHECK (deleted = 0 OR deleted = 1);
ALTER TABLE film ADD COLUMN merged_into INTEGER REFERENCES film (id);
ALTER TABLE character ADD COLUMN folded TEXT NOT NULL DEFAULT '';
ALTER TABLE character ADD COLUMN merged_into INTEGER REFERENCES character (id);
ALTER TABLE annotator ADD COLUMN folded TEXT NOT NULL DEFAULT '';
ALTER TABLE annotator ADD COLUMN merged_into INTEGER REFERENCES annotator (id);

UPDATE film SET folded = olhar_fold(title);
UPDATE character SET folded = olhar_fold(name);
UPDATE annotator SET folded = olhar_fold(name);

-- Every earlier version of a film, and the change that replaced it.
CREATE TABLE film_history (
	id INTEGER PRIMARY KEY,
	film_id INTEGER NOT NULL,
	change TEXT NOT NULL CHECK (change = 'update' OR change = 'delete' OR change = 'merge'),
	changed_at TEXT NOT NULL,
	title TEXT NOT NULL,
	year INTEGER,
	studio TEXT,
	style TEXT NOT NULL,
	fps REAL NOT NULL
) STRICT;
CREATE INDEX film_history_by_film ON film_history (film_id);

CREATE TRIGGER film_keep_history AFTER UPDATE ON film
WHEN OLD.title IS NOT NEW.title OR OLD.year IS NOT NEW.year
	OR OLD.studio IS NOT NEW.studio OR OLD.style IS NOT NEW.style
	OR OLD.fps IS NOT NEW.fps OR OLD.deleted IS NOT NEW.deleted
	OR OLD.merged_into IS NOT NEW.merged_into
BEGIN
	INSERT INTO film_history (film_id, change, changed_at, title, year, studio, style, fps)
	VALUES (OLD.id,
		CASE WHEN NEW.deleted = 1 AND OLD.deleted = 0 THEN 'delete'
		     WHEN NEW.merged_into IS NOT NULL AND OLD.merged_into IS NULL THEN 'merge'
		     ELSE 'update' END,
		strftime('%Y-%m-%dT%H:%M:%fZ', 'now'),
		OLD.title, OLD.year, OLD.studio, OLD.style, OLD.fps);
END;

CREATE TRIGGER film_history_append_only_update BEFORE UPDATE ON film_history
BEGIN
	SELECT RAISE(ABORT, 'the film history cannot be changed');
END;

CREATE TRIGGER film_history_append_only_delete BEFORE DELETE ON film_history
BEGIN
	SELECT RAISE(ABORT, 'the film history cannot be changed');
END;

-- Every earlier name of an annotator, and what replaced it.
CREATE TABLE annotator_history (
	id INTEGER PRIMARY KEY,
	annotator_id INTEGER NOT NULL,
	change TEXT NOT NULL CHECK (change = 'rename' OR change = 'merge'),
	changed_at TEXT NOT NULL,
	name TEXT NOT NULL
) STRICT;
CREATE INDEX annotator_history_by_annotator ON annotator_history (annotator_id);

CREATE TRIGGER annotator_keep_history AFTER UPDATE ON annotator
WHEN OLD.name IS NOT NEW.name OR OLD.merged_into IS NOT NEW.merged_into
BEGIN
	INSERT INTO annotator_history (annotator_id, change, changed_at, name)
	VALUES (OLD.id,
		CASE WHEN NEW.merged_into IS NOT NULL AND OLD.merged_into IS NULL
		     THEN 'merge' ELSE 'rename' END,
		strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), OLD.name);
END;

CREATE TRIGGER annotator_history_append_only_update BEFORE UPDATE ON annotator_history
BEGIN
	SELECT RAISE(ABORT, 'the annotator history cannot be changed');
END;

CREATE TRIGGER annotator_history_append_only_delete BEFORE DELETE ON annotator_history
BEGIN
	SELECT RAISE(ABORT, 'the annotator history cannot be changed');
END;

-- Names that fold alike (only present when olhar was asked to merge them,
-- their observations already moved): each joins the first one added.
UPDATE film SET merged_into = (SELECT min(f.id) FROM film f WHERE f.folded = film.folded)
WHERE id > (SELECT min(f.id) FROM film f WHERE f.folded = film.folded);
UPDATE character SET merged_into = (SELECT min(c.id) FROM character c
	WHERE c.film_id = character.film_id AND c.folded = character.folded)
WHERE id > (SELECT min(c.id) FROM character c
	WHERE c.film_id = character.film_id AND c.folded = character.folded);
UPDATE annotator SET merged_into = (SELECT min(a.id) FROM annotator a WHERE a.folded = annotator.folded)
WHERE id > (SELECT min(a.id) FROM annotator a WHERE a.folded = annotator.folded);

-- The folded names are unique among the films in use, the characters of
-- a film and the annotators.
CREATE UNIQUE INDEX film_by_folded ON film (folded) WHERE deleted = 0 AND merged_into IS NULL;
CREATE UNIQUE INDEX character_by_folded ON character (film_id, folded) WHERE merged_into IS NULL;
CREATE UNIQUE INDEX annotator_by_folded ON annotator (folded) WHERE merged_into IS NULL;

-- A row written without its folded name (as the sqlite3 shell would) is
-- refused; db check verifies that every folded name is the name folded.
CREATE TRIGGER film_folded_given BEFORE INSERT ON film
WHEN NEW.folded = ''
BEGIN
	SELECT RAISE(ABORT, 'film.folded must hold the folded title (olhar computes it)');
END;

CREATE TRIGGER character_folded_given BEFORE INSERT ON character
WHEN NEW.folded = '' AND NEW.name <> ''
BEGIN
	SELECT RAISE(ABORT, 'character.folded must hold the folded name (olhar computes it)');
END;

CREATE TRIGGER annotator_folded_given BEFORE INSERT ON annotator
WHEN NEW.folded = '' AND NEW.name <> ''
BEGIN
	SELECT RAISE(ABORT, 'annotator.folded must hold the folded name (olhar computes it)');
END;

-- A merged row keeps its id and its place; it is never deleted while
-- others name it.
CREATE TRIGGER film_kept_while_merged_into BEFORE DELETE ON film
WHEN EXISTS (SELECT 1 FROM film WHERE merged_into = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this film');
END;

CREATE TRIGGER character_kept_while_merged_into BEFORE DELETE ON character
WHEN EXISTS (SELECT 1 FROM character WHERE merged_into = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this character');
END;

CREATE TRIGGER annotator_kept_while_merged_into BEFORE DELETE ON annotator
WHEN EXISTS (SELECT 1 FROM annotator WHERE merged_into = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this annotator');
END;
