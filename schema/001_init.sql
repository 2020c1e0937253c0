-- olhar schema, migration 1: films, scenes, observations and their history,
-- the affective-state vocabulary, expressions and behaviour parameter sets.
-- Every vocabulary is enforced here, so a bad value cannot enter even
-- through the sqlite3 shell. See docs/schema.md.

CREATE TABLE film (
	id INTEGER PRIMARY KEY,
	title TEXT NOT NULL UNIQUE CHECK (length(trim(title)) > 0 AND title = trim(title)),
	year INTEGER CHECK (year IS NULL OR year BETWEEN 1850 AND 2200),
	studio TEXT CHECK (studio IS NULL OR length(trim(studio)) > 0),
	style TEXT NOT NULL DEFAULT 'other'
		CHECK (style IN ('cartoon-human', 'realistic-human', 'cartoon-nonhuman', 'other')),
	fps REAL NOT NULL DEFAULT 24 CHECK (fps > 0 AND fps <= 1000)
) STRICT;

-- A character of a film; the name '' stands for "not given".
CREATE TABLE character (
	id INTEGER PRIMARY KEY,
	film_id INTEGER NOT NULL REFERENCES film (id),
	name TEXT NOT NULL CHECK (name = trim(name)),
	UNIQUE (film_id, name),
	UNIQUE (film_id, id)
) STRICT;

-- Who logged an observation; the name '' stands for "not given".
CREATE TABLE annotator (
	id INTEGER PRIMARY KEY,
	name TEXT NOT NULL UNIQUE CHECK (name = trim(name))
) STRICT;

-- The affective states. folded is the name folded for matching (lower
-- case, no accents), computed by olhar; db check verifies it.
CREATE TABLE emotion (
	id INTEGER PRIMARY KEY,
	name TEXT NOT NULL UNIQUE
		CHECK (length(name) > 0 AND name = lower(name) AND name NOT GLOB '*[^a-z0-9-]*'),
	folded TEXT NOT NULL UNIQUE,
	occ_group TEXT NOT NULL CHECK (length(occ_group) > 0),
	valence TEXT NOT NULL CHECK (valence IN ('positive', 'negative', 'neutral')),
	seeded INTEGER NOT NULL DEFAULT 0 CHECK (seeded IN (0, 1))
) STRICT;

-- Other names of a state (the thesis' Portuguese ones among them).
CREATE TABLE emotion_alias (
	folded TEXT PRIMARY KEY,
	alias TEXT NOT NULL CHECK (length(trim(alias)) > 0),
	emotion_id INTEGER NOT NULL REFERENCES emotion (id)
) STRICT;

-- A stretch of a film in which one character is observed.
CREATE TABLE scene (
	id INTEGER PRIMARY KEY,
	film_id INTEGER NOT NULL REFERENCES film (id),
	character_id INTEGER NOT NULL,
	start_ms INTEGER NOT NULL CHECK (start_ms >= 0),
	end_ms INTEGER NOT NULL CHECK (end_ms >= start_ms),
	UNIQUE (film_id, character_id, start_ms, end_ms),
	FOREIGN KEY (film_id, character_id) REFERENCES character (film_id, id)
) STRICT;

-- One annotator's reading of a scene: the affective state and the
-- 19 keys of Table 4.1. Rows are never deleted, only marked deleted.
CREATE TABLE observation (
	id INTEGER PRIMARY KEY,
	uuid TEXT NOT NULL UNIQUE CHECK (length(uuid) = 36 AND uuid NOT GLOB '*[^0-9a-f-]*'),
	scene_id INTEGER NOT NULL REFERENCES scene (id),
	annotator_id INTEGER NOT NULL REFERENCES annotator (id),
	emotion_id INTEGER NOT NULL REFERENCES emotion (id),
	role TEXT NOT NULL DEFAULT 'unknown'
		CHECK (role IN ('unknown', 'talking', 'listening', 'silent')),
	intensity REAL CHECK (intensity IS NULL OR (intensity >= 0 AND intensity <= 1)),
	brows_inner_l TEXT NOT NULL DEFAULT 'center' CHECK (brows_inner_l IN ('center', 'up', 'down')),
	brows_inner_r TEXT NOT NULL DEFAULT 'center' CHECK (brows_inner_r IN ('center', 'up', 'down')),
	brows_medial_l TEXT NOT NULL DEFAULT 'center' CHECK (brows_medial_l IN ('center', 'up', 'down')),
	brows_medial_r TEXT NOT NULL DEFAULT 'center' CHECK (brows_medial_r IN ('center', 'up', 'down')),
	brows_outer_l TEXT NOT NULL DEFAULT 'center' CHECK (brows_outer_l IN ('center', 'up', 'down')),
	brows_outer_r TEXT NOT NULL DEFAULT 'center' CHECK (brows_outer_r IN ('center', 'up', 'down')),
	lids_upper_l TEXT NOT NULL DEFAULT 'default' CHECK (lids_upper_l IN ('default', 'raised', 'lowered')),
	lids_upper_r TEXT NOT NULL DEFAULT 'default' CHECK (lids_upper_r IN ('default', 'raised', 'lowered')),
	lids_lower_l TEXT NOT NULL DEFAULT 'default' CHECK (lids_lower_l IN ('default', 'raised', 'lowered')),
	lids_lower_r TEXT NOT NULL DEFAULT 'default' CHECK (lids_lower_r IN ('default', 'raised', 'lowered')),
	blink_rate TEXT NOT NULL DEFAULT 'default' CHECK (blink_rate IN ('default', 'fast', 'slow')),
	eyes_moisture TEXT NOT NULL DEFAULT 'default' CHECK (eyes_moisture IN ('default', 'dry', 'wet', 'tears')),
	eyes_pupil TEXT NOT NULL DEFAULT 'default' CHECK (eyes_pupil IN ('default', 'dilated', 'narrowed')),
	eyes_magnitude TEXT NOT NULL DEFAULT 'default' CHECK (eyes_magnitude IN ('default', 'large', 'small', 'none')),
	eyes_direction TEXT NOT NULL DEFAULT 'default' CHECK (eyes_direction IN ('default', 'left', 'up-left', 'up', 'up-right', 'right', 'down-right', 'down', 'down-left')),
	eyes_frequency TEXT NOT NULL DEFAULT 'default' CHECK (eyes_frequency IN ('default', 'fast', 'slow', 'fixation')),
	head_pitch TEXT NOT NULL DEFAULT 'default' CHECK (head_pitch IN ('default', 'up', 'down')),
	head_yaw TEXT NOT NULL DEFAULT 'default' CHECK (head_yaw IN ('default', 'left', 'right')),
	head_roll TEXT NOT NULL DEFAULT 'default' CHECK (head_roll IN ('default', 'left', 'right')),
	notes TEXT NOT NULL DEFAULT '',
	created_at TEXT NOT NULL,
	updated_at TEXT NOT NULL,
	deleted INTEGER NOT NULL DEFAULT 0 CHECK (deleted IN (0, 1))
) STRICT;
CREATE INDEX observation_by_emotion ON observation (emotion_id, deleted);
CREATE INDEX observation_by_scene ON observation (scene_id);

-- Every earlier version of an observation, written by the triggers below:
-- the row as it was, and the change that replaced it.
CREATE TABLE observation_history (
	id INTEGER PRIMARY KEY,
	observation_id INTEGER NOT NULL REFERENCES observation (id),
	change TEXT NOT NULL CHECK (change IN ('update', 'delete', 'restore')),
	changed_at TEXT NOT NULL,
	uuid TEXT NOT NULL,
	scene_id INTEGER NOT NULL,
	annotator_id INTEGER NOT NULL,
	emotion_id INTEGER NOT NULL,
	role TEXT NOT NULL,
	intensity REAL,
	brows_inner_l TEXT NOT NULL,
	brows_inner_r TEXT NOT NULL,
	brows_medial_l TEXT NOT NULL,
	brows_medial_r TEXT NOT NULL,
	brows_outer_l TEXT NOT NULL,
	brows_outer_r TEXT NOT NULL,
	lids_upper_l TEXT NOT NULL,
	lids_upper_r TEXT NOT NULL,
	lids_lower_l TEXT NOT NULL,
	lids_lower_r TEXT NOT NULL,
	blink_rate TEXT NOT NULL,
	eyes_moisture TEXT NOT NULL,
	eyes_pupil TEXT NOT NULL,
	eyes_magnitude TEXT NOT NULL,
	eyes_direction TEXT NOT NULL,
	eyes_frequency TEXT NOT NULL,
	head_pitch TEXT NOT NULL,
	head_yaw TEXT NOT NULL,
	head_roll TEXT NOT NULL,
	notes TEXT NOT NULL,
	created_at TEXT NOT NULL,
	updated_at TEXT NOT NULL,
	deleted INTEGER NOT NULL
) STRICT;
CREATE INDEX observation_history_by_observation ON observation_history (observation_id);

CREATE TRIGGER observation_keep_history AFTER UPDATE ON observation
BEGIN
	INSERT INTO observation_history (observation_id, change, changed_at, uuid,
		scene_id, annotator_id, emotion_id, role, intensity, brows_inner_l, brows_inner_r, brows_medial_l, brows_medial_r, brows_outer_l, brows_outer_r, lids_upper_l, lids_upper_r, lids_lower_l, lids_lower_r, blink_rate, eyes_moisture, eyes_pupil, eyes_magnitude, eyes_direction, eyes_frequency, head_pitch, head_yaw, head_roll,
		notes, created_at, updated_at, deleted)
	VALUES (OLD.id,
		CASE WHEN NEW.deleted = 1 AND OLD.deleted = 0 THEN 'delete'
		     WHEN NEW.deleted = 0 AND OLD.deleted = 1 THEN 'restore'
		     ELSE 'update' END,
		NEW.updated_at, OLD.uuid, OLD.scene_id, OLD.annotator_id,
		OLD.emotion_id, OLD.role, OLD.intensity,
		OLD.brows_inner_l, OLD.brows_inner_r, OLD.brows_medial_l, OLD.brows_medial_r, OLD.brows_outer_l, OLD.brows_outer_r, OLD.lids_upper_l, OLD.lids_upper_r, OLD.lids_lower_l, OLD.lids_lower_r, OLD.blink_rate, OLD.eyes_moisture, OLD.eyes_pupil, OLD.eyes_magnitude, OLD.eyes_direction, OLD.eyes_frequency, OLD.head_pitch, OLD.head_yaw, OLD.head_roll,
		OLD.notes, OLD.created_at, OLD.updated_at, OLD.deleted);
END;

CREATE TRIGGER observation_uuid_fixed BEFORE UPDATE OF uuid ON observation
WHEN NEW.uuid <> OLD.uuid
BEGIN
	SELECT RAISE(ABORT, 'an observation keeps its uuid');
END;

CREATE TRIGGER observation_never_deleted BEFORE DELETE ON observation
BEGIN
	SELECT RAISE(ABORT, 'observations are never deleted; use olhar annotate rm, which keeps them');
END;

CREATE TRIGGER observation_history_append_only_update BEFORE UPDATE ON observation_history
BEGIN
	SELECT RAISE(ABORT, 'the observation history cannot be changed');
END;

CREATE TRIGGER observation_history_append_only_delete BEFORE DELETE ON observation_history
BEGIN
	SELECT RAISE(ABORT, 'the observation history cannot be changed');
END;

-- The behavioural database: one expression per state and source.
CREATE TABLE expression (
	id INTEGER PRIMARY KEY,
	emotion_id INTEGER NOT NULL REFERENCES emotion (id),
	source TEXT NOT NULL CHECK (source IN ('authored', 'compiled')),
	gdl TEXT NOT NULL CHECK (length(gdl) > 0),
	updated_at TEXT NOT NULL,
	statistics TEXT CHECK (statistics IS NULL OR json_valid(statistics)),
	UNIQUE (emotion_id, source)
) STRICT;

-- The eye-behaviour parameters compiled for a state (docs/compile.md, "The parameter set").
-- Directions in the vocabulary's order: left, up-left, up, up-right,
-- right, down-right, down, down-left.
CREATE TABLE behaviour_params (
	emotion_id INTEGER PRIMARY KEY REFERENCES emotion (id),
	behaviour TEXT NOT NULL CHECK (length(behaviour) > 0),
	w_left REAL NOT NULL CHECK (w_left BETWEEN 0 AND 1),
	w_up_left REAL NOT NULL CHECK (w_up_left BETWEEN 0 AND 1),
	w_up REAL NOT NULL CHECK (w_up BETWEEN 0 AND 1),
	w_up_right REAL NOT NULL CHECK (w_up_right BETWEEN 0 AND 1),
	w_right REAL NOT NULL CHECK (w_right BETWEEN 0 AND 1),
	w_down_right REAL NOT NULL CHECK (w_down_right BETWEEN 0 AND 1),
	w_down REAL NOT NULL CHECK (w_down BETWEEN 0 AND 1),
	w_down_left REAL NOT NULL CHECK (w_down_left BETWEEN 0 AND 1),
	magnitude_scale REAL NOT NULL CHECK (magnitude_scale >= 0),
	interval_scale REAL NOT NULL CHECK (interval_scale > 0),
	mutual REAL NOT NULL CHECK (mutual BETWEEN 0 AND 1),
	observations INTEGER NOT NULL CHECK (observations >= 0),
	direction_observations INTEGER NOT NULL CHECK (direction_observations >= 0),
	support REAL NOT NULL CHECK (support BETWEEN 0 AND 1)
) STRICT;

-- References hold even for a connection with foreign_keys off (the sqlite3
-- shell's default): each child row must name parents that exist, and a
-- parent that is referred to keeps its row and its id.

CREATE TRIGGER character_references_insert BEFORE INSERT ON character
WHEN NOT EXISTS (SELECT 1 FROM film WHERE id = NEW.film_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: character refers to a row that does not exist');
END;

CREATE TRIGGER character_references_update BEFORE UPDATE OF film_id ON character
WHEN NOT EXISTS (SELECT 1 FROM film WHERE id = NEW.film_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: character refers to a row that does not exist');
END;

CREATE TRIGGER scene_references_insert BEFORE INSERT ON scene
WHEN NOT EXISTS (SELECT 1 FROM film WHERE id = NEW.film_id)
	OR NOT EXISTS (SELECT 1 FROM character WHERE id = NEW.character_id AND film_id = NEW.film_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: scene refers to a row that does not exist');
END;

CREATE TRIGGER scene_references_update BEFORE UPDATE OF film_id, character_id ON scene
WHEN NOT EXISTS (SELECT 1 FROM film WHERE id = NEW.film_id)
	OR NOT EXISTS (SELECT 1 FROM character WHERE id = NEW.character_id AND film_id = NEW.film_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: scene refers to a row that does not exist');
END;

CREATE TRIGGER observation_references_insert BEFORE INSERT ON observation
WHEN NOT EXISTS (SELECT 1 FROM scene WHERE id = NEW.scene_id)
	OR NOT EXISTS (SELECT 1 FROM annotator WHERE id = NEW.annotator_id)
	OR NOT EXISTS (SELECT 1 FROM emotion WHERE id = NEW.emotion_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: observation refers to a row that does not exist');
END;

CREATE TRIGGER observation_references_update BEFORE UPDATE OF scene_id, annotator_id, emotion_id ON observation
WHEN NOT EXISTS (SELECT 1 FROM scene WHERE id = NEW.scene_id)
	OR NOT EXISTS (SELECT 1 FROM annotator WHERE id = NEW.annotator_id)
	OR NOT EXISTS (SELECT 1 FROM emotion WHERE id = NEW.emotion_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: observation refers to a row that does not exist');
END;

CREATE TRIGGER observation_history_references_insert BEFORE INSERT ON observation_history
WHEN NOT EXISTS (SELECT 1 FROM observation WHERE id = NEW.observation_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: observation_history refers to a row that does not exist');
END;

CREATE TRIGGER observation_history_references_update BEFORE UPDATE OF observation_id ON observation_history
WHEN NOT EXISTS (SELECT 1 FROM observation WHERE id = NEW.observation_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: observation_history refers to a row that does not exist');
END;

CREATE TRIGGER emotion_alias_references_insert BEFORE INSERT ON emotion_alias
WHEN NOT EXISTS (SELECT 1 FROM emotion WHERE id = NEW.emotion_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: emotion_alias refers to a row that does not exist');
END;

CREATE TRIGGER emotion_alias_references_update BEFORE UPDATE OF emotion_id ON emotion_alias
WHEN NOT EXISTS (SELECT 1 FROM emotion WHERE id = NEW.emotion_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: emotion_alias refers to a row that does not exist');
END;

CREATE TRIGGER expression_references_insert BEFORE INSERT ON expression
WHEN NOT EXISTS (SELECT 1 FROM emotion WHERE id = NEW.emotion_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: expression refers to a row that does not exist');
END;

CREATE TRIGGER expression_references_update BEFORE UPDATE OF emotion_id ON expression
WHEN NOT EXISTS (SELECT 1 FROM emotion WHERE id = NEW.emotion_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: expression refers to a row that does not exist');
END;

CREATE TRIGGER behaviour_params_references_insert BEFORE INSERT ON behaviour_params
WHEN NOT EXISTS (SELECT 1 FROM emotion WHERE id = NEW.emotion_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: behaviour_params refers to a row that does not exist');
END;

CREATE TRIGGER behaviour_params_references_update BEFORE UPDATE OF emotion_id ON behaviour_params
WHEN NOT EXISTS (SELECT 1 FROM emotion WHERE id = NEW.emotion_id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: behaviour_params refers to a row that does not exist');
END;

CREATE TRIGGER film_kept_while_referred_to BEFORE DELETE ON film
WHEN EXISTS (SELECT 1 FROM character WHERE film_id = OLD.id)
	OR EXISTS (SELECT 1 FROM scene WHERE film_id = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this film');
END;

CREATE TRIGGER film_id_fixed BEFORE UPDATE OF id ON film
WHEN NEW.id <> OLD.id
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: a film keeps its id');
END;

CREATE TRIGGER character_kept_while_referred_to BEFORE DELETE ON character
WHEN EXISTS (SELECT 1 FROM scene WHERE character_id = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this character');
END;

CREATE TRIGGER character_id_fixed BEFORE UPDATE OF id ON character
WHEN NEW.id <> OLD.id
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: a character keeps its id');
END;

CREATE TRIGGER scene_kept_while_referred_to BEFORE DELETE ON scene
WHEN EXISTS (SELECT 1 FROM observation WHERE scene_id = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this scene');
END;

CREATE TRIGGER scene_id_fixed BEFORE UPDATE OF id ON scene
WHEN NEW.id <> OLD.id
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: a scene keeps its id');
END;

CREATE TRIGGER annotator_kept_while_referred_to BEFORE DELETE ON annotator
WHEN EXISTS (SELECT 1 FROM observation WHERE annotator_id = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this annotator');
END;

CREATE TRIGGER annotator_id_fixed BEFORE UPDATE OF id ON annotator
WHEN NEW.id <> OLD.id
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: a annotator keeps its id');
END;

CREATE TRIGGER emotion_kept_while_referred_to BEFORE DELETE ON emotion
WHEN EXISTS (SELECT 1 FROM observation WHERE emotion_id = OLD.id)
	OR EXISTS (SELECT 1 FROM emotion_alias WHERE emotion_id = OLD.id)
	OR EXISTS (SELECT 1 FROM expression WHERE emotion_id = OLD.id)
	OR EXISTS (SELECT 1 FROM behaviour_params WHERE emotion_id = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this emotion');
END;

CREATE TRIGGER emotion_id_fixed BEFORE UPDATE OF id ON emotion
WHEN NEW.id <> OLD.id
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: a emotion keeps its id');
END;

CREATE TRIGGER observation_kept_while_referred_to BEFORE DELETE ON observation
WHEN EXISTS (SELECT 1 FROM observation_history WHERE observation_id = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this observation');
END;

CREATE TRIGGER observation_id_fixed BEFORE UPDATE OF id ON observation
WHEN NEW.id <> OLD.id
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: a observation keeps its id');
END;

-- The seeded states: Elliott's OCC table (thesis Table 2.4), Ekman's basic
-- emotions not already there, the other states the thesis logged, neutral.
INSERT INTO emotion (name, folded, occ_group, valence, seeded) VALUES
	('joy', 'joy', 'well-being', 'positive', 1),
	('distress', 'distress', 'well-being', 'negative', 1),
	('happy-for', 'happy-for', 'fortunes-of-others', 'positive', 1),
	('gloating', 'gloating', 'fortunes-of-others', 'positive', 1),
	('resentment', 'resentment', 'fortunes-of-others', 'negative', 1),
	('sorry-for', 'sorry-for', 'fortunes-of-others', 'negative', 1),
	('hope', 'hope', 'prospect-based', 'positive', 1),
	('fear', 'fear', 'prospect-based', 'negative', 1),
	('jealousy', 'jealousy', 'prospect-based', 'negative', 1),
	('envy', 'envy', 'prospect-based', 'negative', 1),
	('satisfaction', 'satisfaction', 'confirmation', 'positive', 1),
	('relief', 'relief', 'confirmation', 'positive', 1),
	('fears-confirmed', 'fears-confirmed', 'confirmation', 'negative', 1),
	('disappointment', 'disappointment', 'confirmation', 'negative', 1),
	('pride', 'pride', 'attribution', 'positive', 1),
	('admiration', 'admiration', 'attribution', 'positive', 1),
	('shame', 'shame', 'attribution', 'negative', 1),
	('reproach', 'reproach', 'attribution', 'negative', 1),
	('liking', 'liking', 'attraction', 'positive', 1),
	('disliking', 'disliking', 'attraction', 'negative', 1),
	('gratitude', 'gratitude', 'well-being/attribution', 'positive', 1),
	('anger', 'anger', 'well-being/attribution', 'negative', 1),
	('gratification', 'gratification', 'well-being/attribution', 'positive', 1),
	('remorse', 'remorse', 'well-being/attribution', 'negative', 1),
	('love', 'love', 'attraction/attribution', 'positive', 1),
	('hate', 'hate', 'attraction/attribution', 'negative', 1),
	('surprise', 'surprise', 'basic', 'neutral', 1),
	('sadness', 'sadness', 'basic', 'negative', 1),
	('disgust', 'disgust', 'basic', 'negative', 1),
	('annoyance', 'annoyance', 'observed', 'negative', 1),
	('impatience', 'impatience', 'observed', 'negative', 1),
	('hesitation', 'hesitation', 'observed', 'negative', 1),
	('arrogance', 'arrogance', 'observed', 'negative', 1),
	('neutral', 'neutral', 'neutral', 'neutral', 1);

-- Their Portuguese names as the thesis wrote them, and a few others.
INSERT INTO emotion_alias (folded, alias, emotion_id) VALUES
	('alegria', 'Alegria', (SELECT id FROM emotion WHERE name = 'joy')),
	('angustia', 'Angústia', (SELECT id FROM emotion WHERE name = 'distress')),
	('feliz-por', 'Feliz-por', (SELECT id FROM emotion WHERE name = 'happy-for')),
	('satisfacao maliciosa', 'Satisfação maliciosa', (SELECT id FROM emotion WHERE name = 'gloating')),
	('ressentimento', 'Ressentimento', (SELECT id FROM emotion WHERE name = 'resentment')),
	('pesar', 'Pesar', (SELECT id FROM emotion WHERE name = 'sorry-for')),
	('esperanca', 'Esperança', (SELECT id FROM emotion WHERE name = 'hope')),
	('medo', 'Medo', (SELECT id FROM emotion WHERE name = 'fear')),
	('ciumes', 'Ciúmes', (SELECT id FROM emotion WHERE name = 'jealousy')),
	('inveja', 'Inveja', (SELECT id FROM emotion WHERE name = 'envy')),
	('satisfacao', 'Satisfação', (SELECT id FROM emotion WHERE name = 'satisfaction')),
	('alivio', 'Alívio', (SELECT id FROM emotion WHERE name = 'relief')),
	('medos-confirmados', 'Medos-confirmados', (SELECT id FROM emotion WHERE name = 'fears-confirmed')),
	('desapontamento', 'Desapontamento', (SELECT id FROM emotion WHERE name = 'disappointment')),
	('orgulho', 'Orgulho', (SELECT id FROM emotion WHERE name = 'pride')),
	('admiracao', 'Admiração', (SELECT id FROM emotion WHERE name = 'admiration')),
	('vergonha', 'Vergonha', (SELECT id FROM emotion WHERE name = 'shame')),
	('reprovacao', 'Reprovação', (SELECT id FROM emotion WHERE name = 'reproach')),
	('gostar de', 'Gostar de', (SELECT id FROM emotion WHERE name = 'liking')),
	('desgostar de', 'Desgostar de', (SELECT id FROM emotion WHERE name = 'disliking')),
	('gratidao', 'Gratidão', (SELECT id FROM emotion WHERE name = 'gratitude')),
	('raiva', 'Raiva', (SELECT id FROM emotion WHERE name = 'anger')),
	('gratificacao', 'Gratificação', (SELECT id FROM emotion WHERE name = 'gratification')),
	('remorso', 'Remorso', (SELECT id FROM emotion WHERE name = 'remorse')),
	('amor', 'Amor', (SELECT id FROM emotion WHERE name = 'love')),
	('odio', 'Ódio', (SELECT id FROM emotion WHERE name = 'hate')),
	('surpresa', 'Surpresa', (SELECT id FROM emotion WHERE name = 'surprise')),
	('tristeza', 'Tristeza', (SELECT id FROM emotion WHERE name = 'sadness')),
	('nojo', 'Nojo', (SELECT id FROM emotion WHERE name = 'disgust')),
	('aborrecimento', 'Aborrecimento', (SELECT id FROM emotion WHERE name = 'annoyance')),
	('impaciencia', 'Impaciência', (SELECT id FROM emotion WHERE name = 'impatience')),
	('hesitacao', 'Hesitação', (SELECT id FROM emotion WHERE name = 'hesitation')),
	('arrogancia', 'Arrogância', (SELECT id FROM emotion WHERE name = 'arrogance')),
	('neutro', 'Neutro', (SELECT id FROM emotion WHERE name = 'neutral')),
	('censura', 'Censura', (SELECT id FROM emotion WHERE name = 'reproach')),
	('sad', 'sad', (SELECT id FROM emotion WHERE name = 'sadness'));
