-- olhar schema, migration 11: the uuid's CHECK says the same, for less.
--
-- An observation's uuid is 36 characters, each a lower-case hex digit or
-- a hyphen (migration 1 wrote it as length(uuid) = 36 AND uuid NOT GLOB
-- '*[^0-9a-f-]*'). SQLite matches that pattern by trying its class at each
-- of the 36 characters and reading the whole class again each time: about
-- 11,000 instructions an insert, an eighth of an import's (docs/
-- performance.md). The new CHECK first matches the shape olhar writes,
-- 8-4-4-4-12 hex digits (one class per character, the hyphens as themselves),
-- and otherwise the 36 characters one class each, for 6,800 instructions
-- (ltrim(uuid, '0123456789abcdef-') = '' costs 10,400 and reads past a
-- NUL, which length() and GLOB do not, so it is not the same rule). A
-- text matches a pattern of 36 one-character classes exactly when it has
-- 36 characters, each of the class, which is what the old CHECK said (both
-- read the text up to a first NUL, as length() counts it), and the first
-- pattern only accepts texts the second does. tests/test_upgrade.c checks
-- that the two CHECKs agree on valid and invalid uuids, chosen and random.
-- Nothing else changes: the table is rebuilt as
-- 007_partner_direction.sql rebuilt it, every row copied with its id, and
-- its indexes and triggers made again as they were.
-- olhar: read-compatible

-- Observations: the role and the 19 keys of Table 4.1, and the deleted flag.
CREATE TABLE observation_new (
	id INTEGER PRIMARY KEY,
	uuid TEXT NOT NULL UNIQUE CHECK (uuid GLOB '[0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f]-[0-9a-f][0-9a-f][0-9a-f][0-9a-f]-[0-9a-f][0-9a-f][0-9a-f][0-9a-f]-[0-9a-f][0-9a-f][0-9a-f][0-9a-f]-[0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f]'
		OR uuid GLOB '[0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-][0-9a-f-]'),
	scene_id INTEGER NOT NULL REFERENCES scene (id),
	annotator_id INTEGER NOT NULL REFERENCES annotator (id),
	emotion_id INTEGER NOT NULL REFERENCES emotion (id),
	role TEXT NOT NULL DEFAULT 'unknown'
		CHECK (role = 'unknown' OR role = 'talking' OR role = 'listening' OR role = 'silent'),
	intensity REAL CHECK (intensity IS NULL OR (intensity >= 0 AND intensity <= 1)),
	brows_inner_l TEXT NOT NULL DEFAULT 'center' CHECK (brows_inner_l = 'center' OR brows_inner_l = 'up' OR brows_inner_l = 'down'),
	brows_inner_r TEXT NOT NULL DEFAULT 'center' CHECK (brows_inner_r = 'center' OR brows_inner_r = 'up' OR brows_inner_r = 'down'),
	brows_medial_l TEXT NOT NULL DEFAULT 'center' CHECK (brows_medial_l = 'center' OR brows_medial_l = 'up' OR brows_medial_l = 'down'),
	brows_medial_r TEXT NOT NULL DEFAULT 'center' CHECK (brows_medial_r = 'center' OR brows_medial_r = 'up' OR brows_medial_r = 'down'),
	brows_outer_l TEXT NOT NULL DEFAULT 'center' CHECK (brows_outer_l = 'center' OR brows_outer_l = 'up' OR brows_outer_l = 'down'),
	brows_outer_r TEXT NOT NULL DEFAULT 'center' CHECK (brows_outer_r = 'center' OR brows_outer_r = 'up' OR brows_outer_r = 'down'),
	lids_upper_l TEXT NOT NULL DEFAULT 'default' CHECK (lids_upper_l = 'default' OR lids_upper_l = 'raised' OR lids_upper_l = 'lowered'),
	lids_upper_r TEXT NOT NULL DEFAULT 'default' CHECK (lids_upper_r = 'default' OR lids_upper_r = 'raised' OR lids_upper_r = 'lowered'),
	lids_lower_l TEXT NOT NULL DEFAULT 'default' CHECK (lids_lower_l = 'default' OR lids_lower_l = 'raised' OR lids_lower_l = 'lowered'),
	lids_lower_r TEXT NOT NULL DEFAULT 'default' CHECK (lids_lower_r = 'default' OR lids_lower_r = 'raised' OR lids_lower_r = 'lowered'),
	blink_rate TEXT NOT NULL DEFAULT 'default' CHECK (blink_rate = 'default' OR blink_rate = 'fast' OR blink_rate = 'slow'),
	eyes_moisture TEXT NOT NULL DEFAULT 'default' CHECK (eyes_moisture = 'default' OR eyes_moisture = 'dry' OR eyes_moisture = 'wet' OR eyes_moisture = 'tears'),
	eyes_pupil TEXT NOT NULL DEFAULT 'default' CHECK (eyes_pupil = 'default' OR eyes_pupil = 'dilated' OR eyes_pupil = 'narrowed'),
	eyes_magnitude TEXT NOT NULL DEFAULT 'default' CHECK (eyes_magnitude = 'default' OR eyes_magnitude = 'large' OR eyes_magnitude = 'small' OR eyes_magnitude = 'none'),
	eyes_direction TEXT NOT NULL DEFAULT 'default' CHECK (eyes_direction = 'default' OR eyes_direction = 'left' OR eyes_direction = 'up-left' OR eyes_direction = 'up' OR eyes_direction = 'up-right' OR eyes_direction = 'right' OR eyes_direction = 'down-right' OR eyes_direction = 'down' OR eyes_direction = 'down-left' OR eyes_direction = 'partner'),
	eyes_frequency TEXT NOT NULL DEFAULT 'default' CHECK (eyes_frequency = 'default' OR eyes_frequency = 'fast' OR eyes_frequency = 'slow' OR eyes_frequency = 'fixation'),
	head_pitch TEXT NOT NULL DEFAULT 'default' CHECK (head_pitch = 'default' OR head_pitch = 'up' OR head_pitch = 'down'),
	head_yaw TEXT NOT NULL DEFAULT 'default' CHECK (head_yaw = 'default' OR head_yaw = 'left' OR head_yaw = 'right'),
	head_roll TEXT NOT NULL DEFAULT 'default' CHECK (head_roll = 'default' OR head_roll = 'left' OR head_roll = 'right'),
	notes TEXT NOT NULL DEFAULT '',
	created_at TEXT NOT NULL,
	updated_at TEXT NOT NULL,
	deleted INTEGER NOT NULL DEFAULT 0 CHECK (deleted = 0 OR deleted = 1)
) STRICT;
INSERT INTO observation_new (id, uuid, scene_id, annotator_id, emotion_id, role, intensity, brows_inner_l, brows_inner_r, brows_medial_l, brows_medial_r, brows_outer_l, brows_outer_r, lids_upper_l, lids_upper_r, lids_lower_l, lids_lower_r, blink_rate, eyes_moisture, eyes_pupil, eyes_magnitude, eyes_direction, eyes_frequency, head_pitch, head_yaw, head_roll, notes, created_at, updated_at, deleted)
	SELECT id, uuid, scene_id, annotator_id, emotion_id, role, intensity, brows_inner_l, brows_inner_r, brows_medial_l, brows_medial_r, brows_outer_l, brows_outer_r, lids_upper_l, lids_upper_r, lids_lower_l, lids_lower_r, blink_rate, eyes_moisture, eyes_pupil, eyes_magnitude, eyes_direction, eyes_frequency, head_pitch, head_yaw, head_roll, notes, created_at, updated_at, deleted FROM observation;
DROP TABLE observation;
ALTER TABLE observation_new RENAME TO observation;
CREATE INDEX observation_by_emotion ON observation (emotion_id, deleted);
CREATE INDEX observation_by_scene ON observation (scene_id);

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

CREATE TRIGGER observation_kept_while_referred_to BEFORE DELETE ON observation
WHEN EXISTS (SELECT 1 FROM observation_history WHERE observation_id = OLD.id)
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: other rows refer to this observation');
END;

CREATE TRIGGER observation_id_fixed BEFORE UPDATE OF id ON observation
WHEN NEW.id <> OLD.id
BEGIN
	SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: an observation keeps its id');
END;
