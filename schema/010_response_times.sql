-- olhar schema, migration 10: the response time of each answer of a
-- perception study (docs/study.md, "The answers file"): the milliseconds
-- from when the session page first showed the answer's trial (or, for an
-- answer of the session, its last questions) to the answer's last change,
-- as the pages record it from answers files of version 2. NULL: not known
-- (the answers of version 1 files, whose pages recorded no times, and
-- every answer imported before this migration).
--
-- A database of an earlier version that olhar may not write is read as
-- it is: olhar reads the column only where it exists, so its answers are
-- read as having no time.
-- olhar: read-compatible
ALTER TABLE study_response ADD COLUMN response_ms INTEGER
	CHECK (response_ms IS NULL OR response_ms >= 0);
