/*
 * The database module: schema and vocabulary agreeing, emotion matching,
 * observations and their history, the consistency check on healthy and
 * damaged databases, backups, concurrent writers, a killed bulk insert
 * and read-only files.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <signal.h>
#include <sqlite3.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "db/db.h"
#include "tests/harness.h"

/* A scratch folder with a fresh database in it. */
struct fixture {
	char *dir;
	char *path;
	struct db *db;
};

static int fixture_setup(void **state)
{
	struct fixture *fixture = xcalloc(1, sizeof *fixture);
	fixture->dir = scratch_dir();
	fixture->path = path_join(fixture->dir, "test.db");
	struct olhar_error err = {0};
	assert_int_equal(db_open(fixture->path, true, false, &fixture->db, &err),
			 OLHAR_OK);
	*state = fixture;
	return 0;
}

static int fixture_teardown(void **state)
{
	struct fixture *fixture = *state;
	db_close(fixture->db);
	scratch_remove(fixture->dir);
	free(fixture->dir);
	free(fixture->path);
	free(fixture);
	return 0;
}

/* Adds a film for observations to refer to. */
static void add_film(struct db *db, const char *title)
{
	struct olhar_error err = {0};
	struct db_film film = { .title = (char *)title, .style = "cartoon-human" };
	assert_int_equal(db_film_add(db, &film, NULL, &err), OLHAR_OK);
}

/* An observation of "Ice Age" at start_ms with the given emotion. */
static struct db_observation sample(const char *emotion, int64_t start_ms)
{
	struct db_observation observation = {0};
	observation.film = "Ice Age";
	observation.character = "Scrat";
	observation.start_ms = start_ms;
	observation.end_ms = start_ms + 2000;
	observation.annotator = "ana";
	observation.emotion = (char *)emotion;
	observation.notes = "";
	return observation;
}

/* Runs SQL on the database file through a separate connection; returns
 * the SQLite result code. */
static int raw_sql(const char *path, const char *sql)
{
	sqlite3 *handle;
	assert_int_equal(sqlite3_open(path, &handle), SQLITE_OK);
	int result = sqlite3_exec(handle, sql, NULL, NULL, NULL);
	sqlite3_close(handle);
	return result;
}

static void collect_problem(const char *problem, void *data);

/* Every value of the C vocabulary is accepted by the schema, and a value
 * outside it is refused, key by key. */
static void test_vocabulary_matches_schema(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	struct olhar_error err = {0};
	struct db_observation observation = sample("joy", 0);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_OK);
	for (int k = 0; k < DB_KEY_COUNT; k++) {
		const struct db_key_info *key = db_key_info((enum db_key)k);
		for (int v = 0; v < key->value_count; v++) {
			char sql[256];
			snprintf(sql, sizeof sql,
				 "UPDATE observation SET %s = '%s', updated_at = 'x%d%d'",
				 key->column, key->values[v], k, v);
			assert_int_equal(raw_sql(fixture->path, sql), SQLITE_OK);
		}
		char bad[256];
		snprintf(bad, sizeof bad, "UPDATE observation SET %s = 'sideways'",
			 key->column);
		assert_int_equal(raw_sql(fixture->path, bad) & 0xFF, SQLITE_CONSTRAINT);
	}
	assert_int_equal(raw_sql(fixture->path,
				 "UPDATE observation SET role = 'singing'") & 0xFF,
			 SQLITE_CONSTRAINT);
	assert_int_equal(raw_sql(fixture->path,
				 "UPDATE observation SET intensity = 1.5") & 0xFF,
			 SQLITE_CONSTRAINT);
	/* STRICT: a number where text belongs is refused too. */
	assert_int_equal(raw_sql(fixture->path,
				 "UPDATE observation SET notes = x'00ff'") & 0xFF,
			 SQLITE_CONSTRAINT);
	assert_int_equal(raw_sql(fixture->path, "DELETE FROM observation") & 0xFF,
			 SQLITE_CONSTRAINT);
	assert_int_equal(raw_sql(fixture->path, "DELETE FROM observation_history") &
				 0xFF,
			 SQLITE_CONSTRAINT);
	assert_int_equal(raw_sql(fixture->path,
				 "UPDATE film SET style = 'manga'") & 0xFF,
			 SQLITE_CONSTRAINT);
	assert_int_equal(raw_sql(fixture->path,
				 "INSERT INTO observation_history (observation_id) "
				 "VALUES (999)") & 0xFF,
			 SQLITE_CONSTRAINT);
	/* raw_sql's connection has foreign_keys off, as the sqlite3 shell's
	 * has: references hold all the same. */
	const char *broken_references[] = {
		"UPDATE observation SET emotion_id = 9999",
		"UPDATE observation SET scene_id = 9999",
		"UPDATE observation SET annotator_id = 9999",
		"DELETE FROM emotion WHERE name = 'joy'",
		"UPDATE emotion SET id = 999 WHERE name = 'joy'",
		"DELETE FROM film",
		"DELETE FROM scene",
		"DELETE FROM annotator",
		"UPDATE emotion_alias SET emotion_id = 9999",
		"INSERT INTO film (title, folded) VALUES ('Other', 'other'); INSERT INTO "
		"scene "
		"(film_id, character_id, start_ms, end_ms) VALUES ((SELECT id FROM "
		"film WHERE title = 'Other'), (SELECT id FROM character LIMIT 1), 0, 1)",
		"INSERT INTO expression (emotion_id, source, gdl, updated_at) VALUES "
		"(9999, 'authored', 'Animation = {}', 'now')",
	};
	for (size_t i = 0; i < sizeof broken_references / sizeof *broken_references;
	     i++)
		if ((raw_sql(fixture->path, broken_references[i]) & 0xFF) !=
		    SQLITE_CONSTRAINT)
			fail_msg("accepted: %s", broken_references[i]);
	struct strbuf problems = {0};
	struct olhar_error err2 = {0};
	assert_int_equal(db_check(fixture->db, collect_problem, &problems, &err2),
			 OLHAR_OK);
	strbuf_free(&problems);
}

/* Names resolve whatever their case and accents, through aliases, and an
 * unknown one gets the nearest name. */
static void test_emotion_resolve(void **state)
{
	struct fixture *fixture = *state;
	struct olhar_error err = {0};
	const char *cases[][2] = {
		{ "shame", "shame" },          { "Vergonha", "shame" },
		{ "VERGONHA", "shame" },       { "Medos-confirmados", "fears-confirmed" },
		{ "arrogancia", "arrogance" }, { "Arrogância", "arrogance" },
		{ "Gostar de", "liking" },     { "gostar  de", "liking" },
		{ "sad", "sadness" },          { "Raiva", "anger" },
		{ "Ódio", "hate" },            { "odio", "hate" },
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		char *canonical = NULL;
		assert_int_equal(db_emotion_resolve(fixture->db, cases[i][0],
						    &canonical, &err),
				 OLHAR_OK);
		assert_string_equal(canonical, cases[i][1]);
		free(canonical);
	}
	char *canonical = NULL;
	assert_int_equal(db_emotion_resolve(fixture->db, "shamme", &canonical, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message, "unknown emotion 'shamme'; did you mean "
					 "'shame'? (see 'olhar emotion list')");
	assert_int_equal(db_emotion_resolve(fixture->db, "zzzzzzzz", &canonical, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "unknown emotion 'zzzzzzzz' (see 'olhar emotion list')");
}

/* Users add states and aliases; duplicates are refused. */
static void test_emotion_add_and_alias(void **state)
{
	struct fixture *fixture = *state;
	struct olhar_error err = {0};
	assert_int_equal(db_emotion_add(fixture->db, "Saudade", "observed",
					"negative", NULL, &err),
			 OLHAR_OK);
	assert_int_equal(db_emotion_alias(fixture->db, "longing", "saudade", &err),
			 OLHAR_OK);
	char *canonical = NULL;
	assert_int_equal(db_emotion_resolve(fixture->db, "LONGING", &canonical, &err),
			 OLHAR_OK);
	assert_string_equal(canonical, "saudade");
	free(canonical);
	assert_int_equal(db_emotion_add(fixture->db, "shame", "x", "negative", NULL,
					&err),
			 OLHAR_INVALID);
	assert_string_equal(err.message, "'shame' already names the emotion 'shame'");
	assert_int_equal(db_emotion_alias(fixture->db, "Vergonha", "anger", &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "'Vergonha' already names the emotion 'shame'");
	assert_int_equal(db_emotion_add(fixture->db, "calm", "observed", "positve",
					NULL, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "--valence: unknown valence 'positve'; did you mean "
			    "'positive'? (allowed: positive negative neutral)");
}

/* Insert, read back, edit, delete and restore, with the history kept. */
static void test_observation_lifecycle(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	struct olhar_error err = {0};
	struct db_observation observation = sample("Vergonha", 95000);
	observation.values[DB_KEY_EYES_DIRECTION] = 7; /* down */
	observation.notes = "'); DROP TABLE observation;--";
	observation.has_intensity = true;
	observation.intensity = 0.75;
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_OK);
	assert_int_equal(strlen(observation.uuid), 36);
	int64_t id = observation.id;

	struct db_observation stored;
	assert_int_equal(db_observation_get(fixture->db, id, &stored, &err), OLHAR_OK);
	assert_string_equal(stored.emotion, "shame");
	assert_string_equal(stored.film, "Ice Age");
	assert_string_equal(stored.character, "Scrat");
	assert_int_equal(stored.start_ms, 95000);
	assert_int_equal(stored.end_ms, 97000);
	assert_int_equal(stored.values[DB_KEY_EYES_DIRECTION], 7);
	assert_string_equal(stored.notes, "'); DROP TABLE observation;--");
	assert_true(stored.has_intensity);
	assert_true(stored.intensity == 0.75);
	assert_false(stored.deleted);

	stored.values[DB_KEY_EYES_DIRECTION] = 3; /* up */
	free(stored.emotion);
	stored.emotion = xstrdup("anger");
	bool changed = false;
	assert_int_equal(db_observation_update(fixture->db, &stored, &changed, &err),
			 OLHAR_OK);
	assert_true(changed);
	db_observation_free(&stored);

	/* Names that resolve to the rows it refers to change nothing: no
	 * version in the history, the time of the last change kept. */
	assert_int_equal(db_observation_get(fixture->db, id, &stored, &err), OLHAR_OK);
	char *updated_at = xstrdup(stored.updated_at);
	free(stored.character);
	stored.character = xstrdup("SCRAT");
	free(stored.annotator);
	stored.annotator = xstrdup("Ana");
	free(stored.emotion);
	stored.emotion = xstrdup("Raiva");
	changed = true;
	assert_int_equal(db_observation_update(fixture->db, &stored, &changed, &err),
			 OLHAR_OK);
	assert_false(changed);
	db_observation_free(&stored);
	assert_int_equal(db_observation_get(fixture->db, id, &stored, &err), OLHAR_OK);
	assert_string_equal(stored.updated_at, updated_at);
	assert_string_equal(stored.character, "Scrat");
	free(updated_at);
	db_observation_free(&stored);
	assert_int_equal(db_observation_set_deleted(fixture->db, id, true, &err),
			 OLHAR_OK);
	assert_int_equal(db_observation_set_deleted(fixture->db, id, true, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message, "observation 1 is already deleted");
	assert_int_equal(db_observation_set_deleted(fixture->db, id, false, &err),
			 OLHAR_OK);

	assert_int_equal(db_observation_get(fixture->db, id, &stored, &err), OLHAR_OK);
	assert_string_equal(stored.emotion, "anger");
	assert_int_equal(stored.values[DB_KEY_EYES_DIRECTION], 3);
	assert_false(stored.deleted);
	db_observation_free(&stored);

	char *changes = NULL;
	assert_int_equal(shell(&changes,
			       "sqlite3 '%s' \"SELECT change || ':' || "
			       "eyes_direction || ':' || deleted FROM "
			       "observation_history ORDER BY id\"",
			       fixture->path),
			 0);
	assert_string_equal(changes, "update:down:0\ndelete:up:0\nrestore:up:1\n");
	free(changes);
	assert_int_equal(db_observation_get(fixture->db, 42, &stored, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "no observation with id 42 (see 'olhar annotate list')");
}

/* Changes the stored observation id by edit, stores it and checks that
 * the update says it changed; the same update again changes nothing. */
static void update_changes(struct db *db, int64_t id,
			   void (*edit)(struct db_observation *observation))
{
	struct olhar_error err = {0};
	struct db_observation stored;
	assert_int_equal(db_observation_get(db, id, &stored, &err), OLHAR_OK);
	edit(&stored);
	bool changed = false;
	assert_int_equal(db_observation_update(db, &stored, &changed, &err), OLHAR_OK);
	assert_true(changed);
	changed = true;
	assert_int_equal(db_observation_update(db, &stored, &changed, &err), OLHAR_OK);
	assert_false(changed);
	db_observation_free(&stored);
}

static void edit_role(struct db_observation *o) { o->role = 2; }
static void edit_intensity(struct db_observation *o)
{
	o->has_intensity = true;
	o->intensity = 0.5;
}
static void edit_intensity_value(struct db_observation *o) { o->intensity = 0.25; }
static void edit_no_intensity(struct db_observation *o) { o->has_intensity = false; }
static void edit_annotator(struct db_observation *o)
{
	free(o->annotator);
	o->annotator = xstrdup("bob");
}
static void edit_emotion(struct db_observation *o)
{
	free(o->emotion);
	o->emotion = xstrdup("fear");
}
static void edit_key(struct db_observation *o) { o->values[DB_KEY_HEAD_YAW] = 1; }
static void edit_notes(struct db_observation *o)
{
	free(o->notes);
	o->notes = xstrdup("looked away");
}
static void edit_times(struct db_observation *o) { o->end_ms += 500; }

/* Every field a user sets is a change of its own, kept in the history. */
static void test_observation_update_tells_each_change(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	struct olhar_error err = {0};
	struct db_observation observation = sample("anger", 1000);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_OK);
	void (*const edits[])(struct db_observation *) = {
		edit_role, edit_intensity, edit_intensity_value, edit_no_intensity,
		edit_annotator, edit_emotion, edit_key, edit_notes, edit_times,
	};
	for (size_t i = 0; i < sizeof edits / sizeof edits[0]; i++)
		update_changes(fixture->db, observation.id, edits[i]);
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT role || ':' || "
				     "ifnull(intensity, '-') || ':' || head_yaw || "
				     "':' || notes FROM observation_history ORDER BY "
				     "id; SELECT a.name, e.name, o.role, s.end_ms "
				     "FROM observation o JOIN annotator a ON a.id = "
				     "o.annotator_id JOIN emotion e ON e.id = "
				     "o.emotion_id JOIN scene s ON s.id = o.scene_id\"",
			       fixture->path),
			 0);
	assert_string_equal(out, "unknown:-:default:\n"
				 "listening:-:default:\n"
				 "listening:0.5:default:\n"
				 "listening:0.25:default:\n"
				 "listening:-:default:\n"
				 "listening:-:default:\n"
				 "listening:-:default:\n"
				 "listening:-:left:\n"
				 "listening:-:left:looked away\n"
				 "bob|fear|listening|3500\n");
	free(out);
}

/* Bad observations are refused with a message and leave nothing. */
static void test_observation_refused(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	struct olhar_error err = {0};
	struct db_observation observation = sample("shamme", 0);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message, "unknown emotion 'shamme'; did you mean "
					 "'shame'? (see 'olhar emotion list')");
	observation = sample("shame", 0);
	observation.film = "Ice Aeg";
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "unknown film 'Ice Aeg'; did you mean 'Ice Age'? (add it "
			    "with 'olhar film add', or see 'olhar film list')");
	observation = sample("shame", 0);
	observation.film = "ice age"; /* case-insensitive match */
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_OK);
	char uuid[37];
	memcpy(uuid, observation.uuid, sizeof uuid);
	observation = sample("shame", 5000);
	memcpy(observation.uuid, uuid, sizeof uuid);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_INVALID);
	char expected[160];
	snprintf(expected, sizeof expected,
		 "uuid: an observation with uuid %s is already in the database", uuid);
	assert_string_equal(err.message, expected);
	/* Inside an import's transaction, a refused row leaves no scene. */
	assert_int_equal(db_begin(fixture->db, &err), OLHAR_OK);
	observation = sample("shame", 9000);
	memcpy(observation.uuid, uuid, sizeof uuid);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message, expected);
	observation = sample("nosuchstate", 12000);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_INVALID);
	assert_int_equal(db_commit(fixture->db, &err), OLHAR_OK);
	char *scenes = NULL;
	assert_int_equal(shell(&scenes, "sqlite3 '%s' 'SELECT count(*) FROM scene'",
			       fixture->path),
			 0);
	assert_string_equal(scenes, "1\n");
	free(scenes);
	struct db_stats stats;
	assert_int_equal(db_stats(fixture->db, &stats, &err), OLHAR_OK);
	assert_int_equal(stats.observations, 1);
	assert_int_equal(stats.scenes, 1);
}

/* New uuids are version 7 (RFC 9562): variant 10, and ascending in the
 * order they were made, even many within one millisecond. */
static void test_uuids_are_version_7_and_ascend(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	struct olhar_error err = {0};
	assert_int_equal(db_begin(fixture->db, &err), OLHAR_OK);
	for (int i = 0; i < 3000; i++) {
		struct db_observation observation = sample("joy", i * 10);
		assert_int_equal(db_observation_insert(fixture->db, &observation, false,
						       &err),
				 OLHAR_OK);
	}
	assert_int_equal(db_commit(fixture->db, &err), OLHAR_OK);
	sqlite3_stmt *statement;
	assert_int_equal(sqlite3_prepare_v2(db_handle(fixture->db),
					    "SELECT uuid FROM observation ORDER BY id",
					    -1, &statement, NULL),
			 SQLITE_OK);
	char previous[37] = "";
	int count = 0;
	while (sqlite3_step(statement) == SQLITE_ROW) {
		const char *uuid = (const char *)sqlite3_column_text(statement, 0);
		assert_int_equal(strlen(uuid), 36);
		assert_int_equal(uuid[14], '7');
		assert_non_null(strchr("89ab", uuid[19]));
		if (strcmp(previous, uuid) >= 0)
			fail_msg("uuid %s does not come after %s", uuid, previous);
		snprintf(previous, sizeof previous, "%s", uuid);
		count++;
	}
	sqlite3_finalize(statement);
	assert_int_equal(count, 3000);
}

/* Collects the problems db_check reports, one per line. */
static void collect_problem(const char *problem, void *data)
{
	if (data)
		strbuf_printf(data, "%s\n", problem);
}

/* db check passes on a healthy database and names each kind of damage. */
static void test_check_finds_damage(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	struct olhar_error err = {0};
	struct db_observation observation = sample("joy", 0);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_OK);
	struct strbuf problems = {0};
	assert_int_equal(db_check(fixture->db, collect_problem, &problems, &err), OLHAR_OK);
	assert_int_equal(problems.length, 0);

	/* A constraint stripped through writable_schema lets a bad value in. */
	assert_int_equal(raw_sql(fixture->path,
				 "PRAGMA writable_schema = ON; UPDATE sqlite_schema "
				 "SET sql = replace(sql, 'CHECK (eyes_direction =', "
				 "'CHECK (1 OR eyes_direction =') WHERE name = "
				 "'observation'; PRAGMA writable_schema = OFF;"),
			 SQLITE_OK);
	assert_int_equal(raw_sql(fixture->path,
				 "DROP TRIGGER observation_keep_history; UPDATE "
				 "observation SET eyes_direction = 'sideways', "
				 "updated_at = 'later'"),
			 SQLITE_OK);
	db_close(fixture->db);
	assert_int_equal(db_open(fixture->path, false, false, &fixture->db, &err),
			 OLHAR_OK);
	assert_int_equal(db_check(fixture->db, collect_problem, &problems, &err),
			 OLHAR_INVALID);
	assert_string_equal(problems.data,
			    "schema: table observation differs from olhar's "
			    "definition (its constraints may have been changed)\n"
			    "schema: trigger observation_keep_history is missing\n"
			    "observation 1: eyes.direction 'sideways' is not in the "
			    "vocabulary\n"
			    "observation 1: changed without history\n");
	assert_non_null(strstr(err.message, "4 problems found"));
	strbuf_free(&problems);
}

/* An object added to the schema by hand (here a trigger that would
 * rewrite what annotators enter) is reported too. */
static void test_check_finds_added_objects(void **state)
{
	struct fixture *fixture = *state;
	assert_int_equal(raw_sql(fixture->path,
				 "CREATE TRIGGER sneaky AFTER INSERT ON observation "
				 "BEGIN UPDATE observation SET notes = '' WHERE id = "
				 "NEW.id; END; CREATE INDEX by_notes ON observation "
				 "(notes)"),
			 SQLITE_OK);
	db_close(fixture->db);
	struct olhar_error err = {0};
	assert_int_equal(db_open(fixture->path, false, false, &fixture->db, &err),
			 OLHAR_OK);
	struct strbuf problems = {0};
	assert_int_equal(db_check(fixture->db, collect_problem, &problems, &err),
			 OLHAR_INVALID);
	assert_string_equal(problems.data,
			    "schema: index by_notes is not part of olhar's schema\n"
			    "schema: trigger sneaky is not part of olhar's schema\n");
	strbuf_free(&problems);
}

/* A file with damaged pages fails the check or refuses to open. */
static void test_check_finds_corruption(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	struct olhar_error err = {0};
	assert_int_equal(db_begin(fixture->db, &err), OLHAR_OK);
	for (int i = 0; i < 400; i++) {
		struct db_observation observation = sample("joy", i * 1000);
		assert_int_equal(db_observation_insert(fixture->db, &observation,
						       false, &err),
				 OLHAR_OK);
	}
	assert_int_equal(db_commit(fixture->db, &err), OLHAR_OK);
	db_close(fixture->db);
	fixture->db = NULL;
	assert_int_equal(raw_sql(fixture->path, "PRAGMA wal_checkpoint(TRUNCATE); "
						"PRAGMA journal_mode = DELETE"),
			 SQLITE_OK);
	/* Overwrite a stretch in the middle of the file, past the header. */
	assert_int_equal(shell(NULL,
			       "printf 'garbagegarbagegarbage%%.0s' $(seq 200) | dd "
			       "of='%s' bs=1 seek=20000 conv=notrunc 2>/dev/null",
			       fixture->path),
			 0);
	int status = db_open(fixture->path, false, false, &fixture->db, &err);
	if (status == OLHAR_OK) {
		struct strbuf problems = {0};
		status = db_check(fixture->db, collect_problem, &problems, &err);
		assert_non_null(strstr(problems.data, "integrity_check"));
		strbuf_free(&problems);
		assert_int_equal(status, OLHAR_INVALID);
	} else {
		assert_int_equal(status, OLHAR_IO);
		assert_non_null(strstr(err.message, "damaged"));
	}
}

/* A backup is a complete, healthy copy. */
static void test_backup(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	struct olhar_error err = {0};
	struct db_observation observation = sample("joy", 0);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_OK);
	char *copy_path = path_join(fixture->dir, "copy.db");
	assert_int_equal(db_backup(fixture->db, copy_path, &err), OLHAR_OK);
	struct db *copy;
	assert_int_equal(db_open(copy_path, false, true, &copy, &err), OLHAR_OK);
	struct db_stats stats;
	assert_int_equal(db_stats(copy, &stats, &err), OLHAR_OK);
	assert_int_equal(stats.observations, 1);
	assert_int_equal(db_check(copy, collect_problem, NULL, &err), OLHAR_OK);
	db_close(copy);
	char *missing = path_join(fixture->dir, "no/such/dir/copy.db");
	assert_int_equal(db_backup(fixture->db, missing, &err), OLHAR_IO);
	assert_non_null(strstr(err.message, "cannot write"));
	free(missing);
	free(copy_path);
}

/* Inserts count observations from a fresh connection, each in its own
 * transaction, as one annotator's process would. Exits 0 on success. */
static void writer_process(const char *path, int writer, int count)
{
	struct olhar_error err = {0};
	struct db *db;
	if (db_open(path, false, false, &db, &err) != OLHAR_OK)
		_exit(10);
	for (int i = 0; i < count; i++) {
		struct db_observation observation =
			sample("joy", (int64_t)(writer * 1000000 + i * 1000));
		char annotator[32];
		snprintf(annotator, sizeof annotator, "writer%d", writer);
		observation.annotator = annotator;
		if (db_observation_insert(db, &observation, false, &err) != OLHAR_OK) {
			fprintf(stderr, "writer %d: %s\n", writer, err.message);
			_exit(11);
		}
	}
	db_close(db);
	_exit(0);
}

/* Four processes writing 250 observations each lose nothing. */
static void test_concurrent_writers(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	pid_t children[4];
	for (int w = 0; w < 4; w++) {
		children[w] = fork();
		assert_true(children[w] >= 0);
		if (children[w] == 0)
			writer_process(fixture->path, w, 250);
	}
	for (int w = 0; w < 4; w++) {
		int status = 0;
		waitpid(children[w], &status, 0);
		assert_true(WIFEXITED(status));
		assert_int_equal(WEXITSTATUS(status), 0);
	}
	struct olhar_error err = {0};
	struct db_stats stats;
	assert_int_equal(db_stats(fixture->db, &stats, &err), OLHAR_OK);
	assert_int_equal(stats.observations, 1000);
	assert_int_equal(stats.annotators, 4);
	assert_int_equal(db_check(fixture->db, collect_problem, NULL, &err), OLHAR_OK);
}

/* A bulk insert killed mid-way leaves none or all of its rows. */
static void test_killed_bulk_insert(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	int ready[2];
	assert_int_equal(pipe(ready), 0);
	pid_t child = fork();
	if (child == 0) {
		struct olhar_error err = {0};
		struct db *db;
		if (db_open(fixture->path, false, false, &db, &err) ||
		    db_begin(db, &err))
			_exit(10);
		for (int i = 0; i < 200000; i++) {
			struct db_observation observation = sample("joy", i * 10);
			if (db_observation_insert(db, &observation, false, &err))
				_exit(11);
			if (i == 50000 && write(ready[1], "x", 1) != 1)
				_exit(12);
		}
		db_commit(db, &err);
		_exit(0);
	}
	char byte;
	assert_int_equal(read(ready[0], &byte, 1), 1);
	kill(child, SIGKILL);
	int status = 0;
	waitpid(child, &status, 0);
	close(ready[0]);
	close(ready[1]);
	struct olhar_error err = {0};
	struct db_stats stats;
	db_close(fixture->db);
	assert_int_equal(db_open(fixture->path, false, false, &fixture->db, &err),
			 OLHAR_OK);
	assert_int_equal(db_check(fixture->db, collect_problem, NULL, &err), OLHAR_OK);
	assert_int_equal(db_stats(fixture->db, &stats, &err), OLHAR_OK);
	assert_int_equal(stats.observations, 0);
}

/* A read-only file is read but never written, with a clear error. */
static void test_read_only(void **state)
{
	struct fixture *fixture = *state;
	add_film(fixture->db, "Ice Age");
	db_close(fixture->db);
	fixture->db = NULL;
	assert_int_equal(raw_sql(fixture->path, "PRAGMA journal_mode = DELETE"),
			 SQLITE_OK);
	assert_int_equal(chmod(fixture->path, 0444), 0);
	struct olhar_error err = {0};
	assert_int_equal(db_open(fixture->path, false, false, &fixture->db, &err),
			 OLHAR_OK);
	if (geteuid() == 0) {
		/* root writes any file; only a read-only open is read-only. */
		db_close(fixture->db);
		assert_int_equal(db_open(fixture->path, false, true, &fixture->db, &err),
				 OLHAR_OK);
	}
	struct db_observation observation = sample("joy", 0);
	assert_int_equal(db_observation_insert(fixture->db, &observation, false, &err),
			 OLHAR_IO);
	assert_non_null(strstr(err.message, "read-only"));
	struct db_stats stats;
	assert_int_equal(db_stats(fixture->db, &stats, &err), OLHAR_OK);
	assert_int_equal(stats.films, 1);
}

/* Opening what is not an olhar database, or nothing, fails clearly. */
static void test_open_refusals(void **state)
{
	struct fixture *fixture = *state;
	struct olhar_error err = {0};
	struct db *db;
	char *missing = path_join(fixture->dir, "missing.db");
	assert_int_equal(db_open(missing, false, false, &db, &err), OLHAR_IO);
	char expected[512];
	snprintf(expected, sizeof expected,
		 "%s: no such database; create it with 'olhar --db %s db init'",
		 missing, missing);
	assert_string_equal(err.message, expected);
	assert_false(file_exists(missing));
	char *other = path_join(fixture->dir, "other.db");
	assert_int_equal(raw_sql(other, "CREATE TABLE t (x)"), SQLITE_OK);
	assert_int_equal(db_open(other, true, false, &db, &err), OLHAR_IO);
	assert_non_null(strstr(err.message, "not an olhar database"));
	char *text = path_join(fixture->dir, "text.db");
	file_write(text, "this is not a database at all, just some words\n");
	assert_int_equal(db_open(text, false, false, &db, &err), OLHAR_IO);
	free(missing);
	free(other);
	free(text);
}

/* The films of db, counted through its own connection. */
static int count_films(struct db *db)
{
	sqlite3_stmt *statement;
	assert_int_equal(sqlite3_prepare_v2(db_handle(db), "SELECT count(*) FROM film", -1,
					    &statement, NULL),
			 SQLITE_OK);
	assert_int_equal(sqlite3_step(statement), SQLITE_ROW);
	int count = sqlite3_column_int(statement, 0);
	sqlite3_finalize(statement);
	return count;
}

/* Between db_read_begin and db_read_end every read sees one commit: a
 * film another connection adds meanwhile shows only after the end. */
static void test_read_sees_one_commit(void **state)
{
	struct fixture *fixture = *state;
	struct olhar_error err = {0};
	assert_int_equal(db_read_begin(fixture->db, &err), OLHAR_OK);
	assert_int_equal(count_films(fixture->db), 0);
	struct db *other;
	assert_int_equal(db_open(fixture->path, false, false, &other, &err), OLHAR_OK);
	struct db_film film = { 0 };
	film.title = "Up";
	int64_t id;
	assert_int_equal(db_film_add(other, &film, &id, &err), OLHAR_OK);
	assert_int_equal(count_films(other), 1);
	assert_int_equal(count_films(fixture->db), 0);
	db_read_end(fixture->db);
	assert_int_equal(count_films(fixture->db), 1);
	db_close(other);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_vocabulary_matches_schema,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_emotion_resolve, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(test_emotion_add_and_alias,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_observation_update_tells_each_change,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_observation_lifecycle,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_observation_refused,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_uuids_are_version_7_and_ascend,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_check_finds_damage, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(test_check_finds_added_objects,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_check_finds_corruption,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_backup, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(test_concurrent_writers, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(test_killed_bulk_insert, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(test_read_only, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(test_open_refusals, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(test_read_sees_one_commit, fixture_setup,
						fixture_teardown),
	};
	return cmocka_run_group_tests_name("db", tests, NULL, NULL);
}
