-- Perception studies (docs/study.md): a study as `olhar study make` made
-- it (its canonical text, the plan of its sessions and its fingerprint),
-- the sessions `olhar study import` stored (one a participant's answers
-- file) and their answers. A file's answers are checked against the
-- study's fingerprint, so the answers of another version of a study are
-- never mixed with these.
--
-- Only the study commands read these tables; a read-only database of
-- version 3 is read as it is, and holds no study.
-- olhar: read-compatible
CREATE TABLE study (
	id INTEGER PRIMARY KEY,
	name TEXT NOT NULL UNIQUE CHECK (length(name) BETWEEN 1 AND 64),
	fingerprint TEXT NOT NULL CHECK (length(fingerprint) = 64),
	source TEXT NOT NULL,
	plan TEXT NOT NULL,
	sessions INTEGER NOT NULL CHECK (sessions >= 1),
	made_at TEXT NOT NULL
) STRICT;

CREATE TABLE study_session (
	id INTEGER PRIMARY KEY,
	study INTEGER NOT NULL REFERENCES study (id),
	session INTEGER NOT NULL CHECK (session >= 1),
	participant TEXT NOT NULL,
	started_at TEXT NOT NULL,
	finished_at TEXT NOT NULL,
	checksum TEXT NOT NULL CHECK (length(checksum) = 64),
	file TEXT NOT NULL,
	imported_at TEXT NOT NULL,
	UNIQUE (study, session)
) STRICT;

-- One answer: a rating of one animation (trial, condition and label
-- given), a choice among a scene's animations (label the one chosen,
-- 'none' or NULL for "none of them"; condition the chosen one's), or an
-- answer of the session (trial NULL). value holds a rating, answer a
-- choice's label or a text.
CREATE TABLE study_response (
	id INTEGER PRIMARY KEY,
	session INTEGER NOT NULL REFERENCES study_session (id),
	trial INTEGER CHECK (trial IS NULL OR trial >= 1),
	scene TEXT,
	repetition INTEGER,
	question TEXT NOT NULL,
	condition TEXT,
	label TEXT,
	value REAL,
	answer TEXT
) STRICT;

CREATE INDEX study_response_by_session ON study_response (session);
