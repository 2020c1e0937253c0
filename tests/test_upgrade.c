/*
 * Upgrading databases made at an older schema version, through the command
 * line as users meet it: an upgrade keeps every row, uuid and history
 * version and ends in the schema a fresh database has; any command upgrades,
 * saying so once; an upgrade killed at any point leaves the old database or
 * the new one, never half of it; a failed one changes nothing; a read-only
 * old database is read as it is; a newer one is refused. The old databases
 * are made by tests/fixtures/old/make.sh from the migrations in schema/ up
 * to the version asked for.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <sqlite3.h>

#include "base/base.h"
#include "schema/schema.h"
#include "tests/harness.h"
#include "tests/study_answers.h"

/* Every table of the schema, for comparing contents. */
static const char *const tables[] = {
	"film", "character", "annotator", "emotion", "emotion_alias", "scene",
	"observation", "observation_history", "expression", "behaviour_params",
};
#define TABLE_COUNT (sizeof tables / sizeof tables[0])

/* Makes db at schema version with tests/fixtures/old/make.sh, then runs the
 * data files of tests/fixtures/old/ named (NULL-terminated). */
static void make_old_database(const char *db, int version, ...)
{
	char *source = source_path(".");
	struct strbuf command = {0};
	strbuf_printf(&command, "sh '%s/tests/fixtures/old/make.sh' '%s' %d '%s'",
		      source, source, version, db);
	va_list names;
	va_start(names, version);
	for (const char *name; (name = va_arg(names, const char *)) != NULL;)
		strbuf_printf(&command, " '%s/tests/fixtures/old/%s'", source, name);
	va_end(names);
	assert_int_equal(shell(NULL, "%s", command.data), 0);
	strbuf_free(&command);
	free(source);
}

/* The output of one sqlite3 shell query on db (caller frees). */
static char *query(const char *db, const char *sql)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"%s\"", db, sql), 0);
	return out;
}

/* What the old schema of db answers to an observation made `partner`
 * (the sqlite3 shell's error; caller frees); the database is unchanged. */
static char *old_schema_refuses_partner(const char *db)
{
	char *out = NULL;
	assert_int_not_equal(shell(&out, "sqlite3 '%s' \"UPDATE observation SET "
					 "eyes_direction = 'partner' WHERE id = 1\" 2>&1",
				   db),
			     0);
	return out;
}

/* The schema of db as sqlite3 lists it, every object's type, name, table
 * and text (caller frees). */
static char *schema_of(const char *db)
{
	return query(db, "SELECT type, name, tbl_name, sql FROM sqlite_schema "
			 "ORDER BY type, name");
}

/* The schema version of db. */
static long version_of(const char *db)
{
	char *out = query(db, "PRAGMA user_version");
	long version = strtol(out, NULL, 10);
	free(out);
	return version;
}

/* Asserts that db holds exactly the rows of reference, table by table (the
 * columns reference's tables have), and that its SQLite checks pass. */
static void assert_same_rows(const char *db, const char *reference)
{
	for (size_t i = 0; i < TABLE_COUNT; i++) {
		/* Later migrations may add columns: compare the reference's. */
		struct strbuf sql = {0};
		strbuf_printf(&sql, "SELECT group_concat(name, ', ') FROM "
				    "pragma_table_info('%s')",
			      tables[i]);
		char *columns = query(reference, sql.data);
		columns[strcspn(columns, "\n")] = '\0';
		strbuf_free(&sql);
		char *out = NULL;
		assert_int_equal(shell(&out,
				       "sqlite3 '%s' \"ATTACH '%s' AS reference; "
				       "SELECT (SELECT count(*) FROM main.%s), (SELECT "
				       "count(*) FROM reference.%s), (SELECT count(*) "
				       "FROM (SELECT %s FROM main.%s EXCEPT SELECT %s FROM "
				       "reference.%s))\"",
				       db, reference, tables[i], tables[i], columns,
				       tables[i], columns, tables[i]),
				 0);
		free(columns);
		long mine = 0, theirs = -1, different = -1;
		assert_int_equal(sscanf(out, "%ld|%ld|%ld", &mine, &theirs, &different),
				 3);
		if (mine != theirs || different != 0)
			fail_msg("table %s: %ld rows against %ld, %ld differing", tables[i],
				 mine, theirs, different);
		free(out);
	}
	char *out = query(db, "PRAGMA integrity_check; PRAGMA foreign_key_check");
	assert_string_equal(out, "ok\n");
	free(out);
}

/* Runs `olhar --db db db check` and asserts it finds db healthy with the
 * given counts. */
static void assert_check_healthy(const char *db, const char *counts)
{
	struct run_result run;
	int status = run_olhar(&run, NULL, "--db", db, "db", "check", NULL);
	if (status != 0)
		fail_msg("db check failed (%d): %s%s", status, run.out, run.err);
	struct strbuf expected = {0};
	strbuf_printf(&expected, "%s: healthy (%s)\n", db, counts);
	assert_string_equal(run.out, expected.data);
	strbuf_free(&expected);
	run_result_free(&run);
}

/* The line an upgrade of db from version 1 prints on stderr (caller
 * frees). */
static char *upgrade_notice(const char *db)
{
	struct strbuf line = {0};
	strbuf_printf(&line, "olhar: %s: upgraded the database from schema version "
			     "1 to %d\n",
		      db, schema_migration_count);
	return strbuf_take(&line);
}

/* The migrations are 001 to 011 here; only 002 to 004 and 006 on may
 * be skipped by a reader of a read-only database (005 adds the folded
 * names olhar reads; olhar reads 006's media columns, 008's film aliases
 * and 010's response times only where they exist; 007 only widens a
 * CHECK; 009's merge record is looked for before it is read; 011 only
 * rewrites a CHECK). */
static void test_migrations_marked(void **state)
{
	(void)state;
	assert_int_equal(schema_migration_count, 11);
	assert_string_equal(schema_migrations[0].name, "001_init.sql");
	assert_false(schema_migrations[0].read_compatible);
	assert_string_equal(schema_migrations[1].name, "002_equality_checks.sql");
	assert_true(schema_migrations[1].read_compatible);
	assert_string_equal(schema_migrations[2].name, "003_compile_journal.sql");
	assert_true(schema_migrations[2].read_compatible);
	assert_string_equal(schema_migrations[3].name, "004_study.sql");
	assert_true(schema_migrations[3].read_compatible);
	assert_string_equal(schema_migrations[4].name, "005_folded_names.sql");
	assert_false(schema_migrations[4].read_compatible);
	assert_string_equal(schema_migrations[5].name, "006_film_media.sql");
	assert_true(schema_migrations[5].read_compatible);
	assert_string_equal(schema_migrations[6].name, "007_partner_direction.sql");
	assert_true(schema_migrations[6].read_compatible);
	assert_string_equal(schema_migrations[7].name, "008_film_aliases.sql");
	assert_true(schema_migrations[7].read_compatible);
	assert_string_equal(schema_migrations[8].name, "009_merges.sql");
	assert_true(schema_migrations[8].read_compatible);
	assert_string_equal(schema_migrations[9].name, "010_response_times.sql");
	assert_true(schema_migrations[9].read_compatible);
	assert_string_equal(schema_migrations[10].name, "011_uuid_check.sql");
	assert_true(schema_migrations[10].read_compatible);
}

/* From every older version the sqlite3 shell can make (005 on need
 * olhar's own folding function), the upgrade keeps every observation with its
 * id and history, gives the schema of a fresh database, and lets
 * eyes.direction be `partner` (or its Portuguese name `interlocutor`),
 * which the old CHECK refused. */
static void test_upgrade_takes_partner(void **state)
{
	const char *dir = *state;
	for (int version = 1; version <= 4; version++) {
		char name[32], pristine_name[32];
		snprintf(name, sizeof name, "partner%d.db", version);
		snprintf(pristine_name, sizeof pristine_name, "pristine%d.db", version);
		char *db = path_join(dir, name), *pristine = path_join(dir, pristine_name);
		char *fresh = path_join(dir, "partner-fresh.db");
		make_old_database(db, version, "history.sql", NULL);
		make_old_database(pristine, version, "history.sql", NULL);
		char *refused = old_schema_refuses_partner(db);
		assert_non_null(strstr(refused, "CHECK constraint failed"));
		free(refused);
		struct run_result run;
		assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init", NULL), 0);
		run_result_free(&run);
		assert_int_equal(version_of(db), schema_migration_count);
		assert_same_rows(db, pristine);
		assert_check_healthy(db, "4 observations, 1 deleted");
		assert_int_equal(run_olhar(&run, NULL, "--db", fresh, "db", "init", NULL), 0);
		run_result_free(&run);
		char *upgraded_schema = schema_of(db), *fresh_schema = schema_of(fresh);
		assert_non_null(strstr(fresh_schema, "eyes_direction = 'partner'"));
		assert_string_equal(upgraded_schema, fresh_schema);
		free(upgraded_schema);
		free(fresh_schema);
		assert_int_equal(run_olhar(&run, NULL, "--db", db, "annotate", "add",
					   "--film", "Ice Age", "--start", "00:30:00",
					   "--end", "00:30:02", "--emotion", "sadness",
					   "eyes.direction=partner", NULL),
				 0);
		run_result_free(&run);
		assert_int_equal(run_olhar(&run, NULL, "--db", db, "annotate", "add",
					   "--film", "Ice Age", "--start", "00:31:00",
					   "--end", "00:31:02", "--emotion", "sadness",
					   "eyes.direction=Interlocutor", NULL),
				 0);
		run_result_free(&run);
		char *directions = query(db, "SELECT eyes_direction FROM observation "
					     "WHERE id > 5 ORDER BY id");
		assert_string_equal(directions, "partner\npartner\n");
		free(directions);
		free(db);
		free(pristine);
		free(fresh);
	}
}

/* An upgraded database has exactly the schema of a fresh one; db init says
 * it upgraded, once. */
static void test_upgraded_schema_is_fresh_schema(void **state)
{
	const char *dir = *state;
	char *old = path_join(dir, "old.db"), *fresh = path_join(dir, "fresh.db");
	make_old_database(old, 1, "history.sql", NULL);
	assert_int_equal(version_of(old), 1);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", old, "db", "init", NULL), 0);
	char *notice = upgrade_notice(old);
	assert_string_equal(run.err, notice);
	struct strbuf ready = {0};
	strbuf_printf(&ready, "%s: olhar database ready (schema version %d)\n", old,
		      schema_migration_count);
	assert_string_equal(run.out, ready.data);
	run_result_free(&run);
	/* Once upgraded, nothing more is said. */
	assert_int_equal(run_olhar(&run, NULL, "--db", old, "db", "init", NULL), 0);
	assert_string_equal(run.err, "");
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", fresh, "db", "init", NULL), 0);
	assert_string_equal(run.err, "");
	run_result_free(&run);
	char *upgraded_schema = schema_of(old), *fresh_schema = schema_of(fresh);
	assert_non_null(strstr(fresh_schema, "eyes_direction = 'down-left'"));
	assert_null(strstr(fresh_schema, " IN ('"));
	assert_string_equal(upgraded_schema, fresh_schema);
	assert_int_equal(version_of(old), schema_migration_count);
	assert_check_healthy(old, "4 observations, 1 deleted");
	free(upgraded_schema);
	free(fresh_schema);
	strbuf_free(&ready);
	free(notice);
	free(old);
	free(fresh);
}

/* Any command upgrades, and every row survives: observations with their
 * uuids, their history, deletions and restorations, the states and aliases
 * users added, compiled and authored expressions. */
static void test_upgrade_keeps_everything(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "work.db"), *pristine = path_join(dir, "pristine.db");
	make_old_database(db, 1, "history.sql", NULL);
	make_old_database(pristine, 1, "history.sql", NULL);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "annotate", "history", "2",
				   NULL),
			 0);
	char *notice = upgrade_notice(db);
	assert_string_equal(run.err, notice);
	assert_non_null(strstr(run.out, "observation 2 (uuid "
					"9a8b7c6d-5e4f-4a3b-9c2d-1e0f9a8b7c6d)\n"
					"2025-03-01T10:05:00.000Z created\n"));
	assert_non_null(strstr(run.out, "2025-03-05T08:00:00.000Z update\n"
					"  eyes.direction: down-left -> down-right\n"
					"  notes: (empty) -> corrected\n"
					"2025-03-05T08:10:00.000Z update\n"
					"  intensity: (empty) -> 0.6\n"
					"now: live\n"));
	run_result_free(&run);
	assert_int_equal(version_of(db), schema_migration_count);
	assert_same_rows(db, pristine);
	/* The films of an upgraded database have no media file yet. */
	char *media = query(db, "SELECT count(*) FROM film WHERE media IS NULL");
	char *films = query(db, "SELECT count(*) FROM film");
	assert_string_equal(media, films);
	free(media);
	free(films);
	char *history = query(db, "SELECT observation_id, change FROM "
				  "observation_history ORDER BY id");
	assert_string_equal(history, "2|update\n2|update\n3|delete\n4|delete\n"
				     "4|restore\n");
	free(history);
	assert_check_healthy(db, "4 observations, 1 deleted");
	/* The authored expression is the example file, byte for byte. */
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "gdl", "show", "Raiva",
				   "--source", "authored", NULL),
			 0);
	char *path = source_path("examples/gdl/anger.gdl");
	char *example = file_read(path);
	assert_string_equal(run.out, example);
	free(example);
	free(path);
	run_result_free(&run);
	/* The state users added still resolves through its alias, and the
	 * upgraded database takes new observations. */
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "annotate", "add", "--film",
				   "Ice Age", "--start", "00:20:00", "--end", "00:20:01",
				   "--emotion", "Espanto", "eyes.direction=up", NULL),
			 0);
	assert_string_equal(run.err, "");
	run_result_free(&run);
	char *uuid = query(db, "SELECT uuid FROM observation WHERE id = 6");
	assert_int_equal(strlen(uuid), 37);
	assert_int_equal(uuid[14], '7'); /* version 7 */
	free(uuid);
	assert_check_healthy(db, "5 observations, 1 deleted");
	free(notice);
	free(db);
	free(pristine);
}

/* Copies file at from to to (and nothing beside it). */
static void copy_file(const char *from, const char *to)
{
	assert_int_equal(shell(NULL, "rm -f '%s' '%s-wal' '%s-shm' && cp '%s' '%s'", to,
			       to, to, from, to),
			 0);
}

/* The size of path in bytes, 0 when it does not exist. */
static long long size_or_zero(const char *path)
{
	struct stat info;
	return stat(path, &info) == 0 ? (long long)info.st_size : 0;
}

/* Sleeps for 200 microseconds. */
static void pause_briefly(void)
{
	struct timespec wait = { 0, 200000 };
	nanosleep(&wait, NULL);
}

/*
 * Runs `olhar --db db db init` and kills it (SIGKILL) once db's WAL has
 * grown to wal_bytes (0: at once); returns true when it was killed, false
 * when it finished first. *largest gets the largest WAL size seen.
 */
static bool init_killed_at(const char *db, long long wal_bytes,
			   long long *largest)
{
	char *wal = xcalloc(strlen(db) + 5, 1);
	sprintf(wal, "%s-wal", db);
	pid_t child = fork();
	assert_true(child >= 0);
	if (child == 0) {
		if (freopen("/dev/null", "w", stdout) == NULL ||
		    freopen("/dev/null", "w", stderr) == NULL)
			_exit(127);
		execl(olhar_binary(), olhar_binary(), "--db", db, "db", "init",
		      (char *)NULL);
		_exit(127);
	}
	bool killed = false;
	*largest = 0;
	int status = 0;
	for (;;) {
		long long size = size_or_zero(wal);
		if (size > *largest)
			*largest = size;
		if (size >= wal_bytes) {
			kill(child, SIGKILL);
			killed = true;
			break;
		}
		if (waitpid(child, &status, WNOHANG) == child)
			break;
		pause_briefly();
	}
	if (killed) {
		waitpid(child, &status, 0);
		/* It may have finished just before the signal. */
		killed = WIFSIGNALED(status);
	} else {
		assert_true(WIFEXITED(status));
		assert_int_equal(WEXITSTATUS(status), 0);
	}
	free(wal);
	return killed;
}

/*
 * A large database (200,000 observations and their history) upgraded
 * whole keeps every row; killed at several points of its upgrade, from
 * the start to the commit, it is each time the old database or the new
 * one, never between, and checks healthy either way.
 */
static void test_large_upgrade_killed(void **state)
{
	const char *dir = *state;
	char *pristine = path_join(dir, "pristine.db"), *db = path_join(dir, "work.db");
	char *fresh = path_join(dir, "fresh.db");
	make_old_database(pristine, 1, "many.sql", NULL);
	char *old_schema = schema_of(pristine);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", fresh, "db", "init", NULL), 0);
	run_result_free(&run);
	char *new_schema = schema_of(fresh);
	/* Whole: every row kept; the WAL's largest size gives the kill points. */
	copy_file(pristine, db);
	long long largest = 0;
	assert_false(init_killed_at(db, 1LL << 40, &largest));
	assert_true(largest > 0);
	assert_int_equal(version_of(db), schema_migration_count);
	char *schema = schema_of(db);
	assert_string_equal(schema, new_schema);
	free(schema);
	assert_same_rows(db, pristine);
	assert_check_healthy(db, "199960 observations, 40 deleted");
	static const double points[] = { 0.0, 0.1, 0.4, 0.7, 0.95, 1.0 };
	copy_file(pristine, db);
	int old_seen = 0;
	for (size_t i = 0; i < sizeof points / sizeof points[0]; i++) {
		long long seen = 0;
		bool killed = init_killed_at(db, (long long)(points[i] * largest), &seen);
		long version = version_of(db);
		schema = schema_of(db);
		if (version == 1) {
			old_seen++;
			assert_true(killed);
			assert_string_equal(schema, old_schema);
		} else {
			assert_int_equal(version, schema_migration_count);
			assert_string_equal(schema, new_schema);
		}
		free(schema);
		assert_same_rows(db, pristine);
		if (version == 2)
			copy_file(pristine, db);
	}
	/* The kills before the commit found the old database; the last one,
	 * as the commit is written, may find either. */
	assert_true(old_seen >= 5);
	/* A database left old by a kill upgrades and checks healthy. */
	assert_int_equal(version_of(db), 1);
	assert_check_healthy(db, "199960 observations, 40 deleted");
	assert_int_equal(version_of(db), schema_migration_count);
	assert_same_rows(db, pristine);
	free(old_schema);
	free(new_schema);
	free(pristine);
	free(db);
	free(fresh);
}

/* Two commands opening the same old database at once upgrade it once. */
static void test_concurrent_upgrades(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "shared.db"), *pristine = path_join(dir, "pristine.db");
	make_old_database(db, 1, "history.sql", NULL);
	make_old_database(pristine, 1, "history.sql", NULL);
	char *out = NULL;
	assert_int_equal(shell(&out,
			       "('%s' --db '%s' db stats >/dev/null 2>'%s/one' & "
			       "'%s' --db '%s' annotate list >/dev/null 2>'%s/two' & "
			       "wait) && cat '%s/one' '%s/two'",
			       olhar_binary(), db, dir, olhar_binary(), db, dir, dir,
			       dir),
			 0);
	char *notice = upgrade_notice(db);
	assert_string_equal(out, notice);
	assert_int_equal(version_of(db), schema_migration_count);
	assert_same_rows(db, pristine);
	free(notice);
	free(out);
	free(db);
	free(pristine);
}

/* An upgrade that cannot complete changes nothing and says why; the old
 * database can still be checked, read as it is. */
static void test_failed_upgrade_changes_nothing(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "damaged.db");
	make_old_database(db, 1, "history.sql", NULL);
	/* Damage only the sqlite3 shell can do: a reference broken with its
	 * guard trigger dropped and foreign keys off. */
	char *out = query(db, "DROP TRIGGER observation_references_update; "
			      "UPDATE observation SET emotion_id = 999 WHERE id = 5");
	free(out);
	char *before = schema_of(db);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init", NULL), 3);
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "olhar: %s: upgrading to schema version %d would leave row 5 "
		      "of observation referring to a missing row of emotion; "
		      "nothing was changed (see 'olhar db check')\n",
		      db, schema_migration_count);
	assert_string_equal(run.err, expected.data);
	run_result_free(&run);
	assert_int_equal(version_of(db), 1);
	char *after = schema_of(db);
	assert_string_equal(after, before);
	free(after);
	/* db check reads it at its own version and names the damage. */
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "check", NULL), 1);
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "olhar: %s: upgrading to schema version %d would leave row 5 "
		      "of observation referring to a missing row of emotion; "
		      "nothing was changed (see 'olhar db check') (it is read as "
		      "it is, at schema version 1)\n"
		      "olhar: %s: 2 problems found; restore a backup ('olhar db "
		      "backup' makes them)\n",
		      db, schema_migration_count, db);
	assert_string_equal(run.err, expected.data);
	assert_string_equal(run.out,
			    "problem: foreign_key_check: table=observation rowid=5 "
			    "parent=emotion fkid=0\n"
			    "problem: schema: trigger observation_references_update is "
			    "missing\n");
	run_result_free(&run);
	assert_int_equal(version_of(db), 1);
	strbuf_free(&expected);
	free(before);
	free(db);
}

/* An old database its user may only read is checked as it is, with a
 * notice; a command that needs a migration that is not read-compatible is
 * refused with exit 3, and nothing changes. */
static void test_read_only_old_database(void **state)
{
	const char *dir = *state;
	char *folder = path_join(dir, "published");
	assert_int_equal(mkdir(folder, 0755), 0);
	/* Another user must reach the folder through the scratch one. */
	assert_int_equal(chmod(dir, 0711), 0);
	char *db = path_join(folder, "data.db");
	make_old_database(db, 1, "history.sql", NULL);
	char *before = schema_of(db);
	assert_int_equal(chmod(db, 0444), 0);
	assert_int_equal(chmod(folder, 0555), 0);
	/* root may write any file, so run olhar as nobody then. */
	const char *as_user = geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 "
					       "--clear-groups "
					     : "";
	char *out = NULL;
	assert_int_equal(shell(&out, "%s'%s' --db '%s' db check 2>&1; echo \"status $?\"",
			       as_user, olhar_binary(), db),
			 0);
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "olhar: %s: the database has schema version 1, older than this "
		      "olhar's %d; it is read-only, so it is read as it is ('olhar "
		      "--db %s db init' upgrades it where it can be written)\n"
		      "%s: healthy (4 observations, 1 deleted)\nstatus 0\n",
		      db, schema_migration_count, db, db);
	assert_string_equal(out, expected.data);
	free(out);
	/* Other commands need the folded names of schema 5, which is not
	 * read-compatible: they are refused, saying where to upgrade. */
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "olhar: %s: the database has schema version 1, older than this "
		      "olhar's %d, and cannot be upgraded because it is read-only; "
		      "run 'olhar --db %s db init' where it can be written (or on a "
		      "copy)\nstatus 3\n",
		      db, schema_migration_count, db);
	static const char *const commands[] = { "annotate list", "annotate rm 1" };
	for (size_t i = 0; i < 2; i++) {
		assert_int_equal(shell(&out, "%s'%s' --db '%s' %s 2>&1; echo \"status $?\"",
				       as_user, olhar_binary(), db, commands[i]),
				 0);
		assert_string_equal(out, expected.data);
		free(out);
	}
	assert_int_equal(chmod(folder, 0755), 0);
	assert_int_equal(chmod(db, 0644), 0);
	assert_int_equal(version_of(db), 1);
	char *after = schema_of(db);
	assert_string_equal(after, before);
	char *deleted = query(db, "SELECT deleted FROM observation WHERE id = 1");
	assert_string_equal(deleted, "0\n");
	free(deleted);
	free(after);
	free(before);
	strbuf_free(&expected);
	free(db);
	free(folder);
}

/* A database older than film aliases keeps its films, ids and
 * observations through the upgrade; its films then take aliases and the
 * anime style, and a film an alias names cannot be deleted. */
static void test_upgrade_adds_film_aliases(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "lab.db");
	make_old_database(db, 4, NULL);
	assert_int_equal(shell(NULL, "sqlite3 '%s' \"INSERT INTO film (id, title, "
			       "year, style, fps) VALUES (5, 'Inside Out', 2015, "
			       "'cartoon-human', 24)\"", db), 0);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "film", "alias",
				   "Divertida Mente", "Inside Out", NULL), 0);
	assert_non_null(strstr(run.err, "olhar: 'Divertida Mente' now names film 5 "
					"('Inside Out')\n"));
	run_result_free(&run);
	assert_int_equal(version_of(db), schema_migration_count);
	char *rows = query(db, "SELECT id, title, year, style, fps, folded, deleted, "
			       "merged_into IS NULL FROM film; SELECT folded, alias, "
			       "film_id FROM film_alias");
	assert_string_equal(rows, "5|Inside Out|2015|cartoon-human|24.0|inside out|0|1\n"
				  "divertida mente|Divertida Mente|5\n");
	free(rows);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "film", "edit",
				   "divertida mente", "--style", "anime", NULL), 0);
	run_result_free(&run);
	rows = query(db, "SELECT style FROM film WHERE id = 5; SELECT change, style "
			 "FROM film_history");
	assert_string_equal(rows, "anime\nupdate|cartoon-human\n");
	free(rows);
	assert_int_not_equal(shell(NULL, "sqlite3 '%s' \"DELETE FROM film WHERE id "
				   "= 5\" 2>/dev/null", db), 0);
	assert_check_healthy(db, "0 observations, 0 deleted");
	free(db);
}

/* A read-only database without film aliases (the version before them) is
 * read as it is: its films are found by title and have no alias. */
static void test_read_only_database_without_aliases(void **state)
{
	const char *dir = *state;
	char *folder = path_join(dir, "published");
	assert_int_equal(mkdir(folder, 0755), 0);
	assert_int_equal(chmod(dir, 0711), 0);
	char *db = path_join(folder, "data.db");
	/* The database as the version before aliases has it, as far as
	 * reading goes: no film_alias table, and its version. */
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init", NULL), 0);
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "film", "add",
				   "Inside Out", NULL), 0);
	run_result_free(&run);
	assert_int_equal(shell(NULL, "sqlite3 '%s' \"DROP TABLE film_alias; PRAGMA "
			       "user_version = %d; PRAGMA wal_checkpoint(TRUNCATE)\" "
			       ">/dev/null", db, schema_migration_count - 1), 0);
	assert_int_equal(chmod(db, 0444), 0);
	assert_int_equal(chmod(folder, 0555), 0);
	const char *as_user = geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 "
					       "--clear-groups "
					     : "";
	char *out = NULL;
	assert_int_equal(shell(&out, "%s'%s' --db '%s' film aliases 'inside out' "
			       "2>/dev/null; echo \"status $?\"",
			       as_user, olhar_binary(), db), 0);
	assert_string_equal(out, "ALIAS  ID  FILM\nstatus 0\n");
	free(out);
	assert_int_equal(chmod(folder, 0755), 0);
	assert_int_equal(chmod(db, 0644), 0);
	assert_int_equal(version_of(db), schema_migration_count - 1);
	free(db);
	free(folder);
}

/* Writes session's answers file of the thesis' study (fingerprint print)
 * in the given version under dir; returns its path (caller frees). */
static char *thesis_answers(const char *dir, const char *print, int session, int version)
{
	char *example = source_path("examples/study/thesis.gdl");
	struct study study;
	struct gdl_problems problems = {0};
	struct olhar_error err = {0};
	assert_int_equal(study_load_file(example, &study, &problems, &err), OLHAR_OK);
	struct strbuf json = {0}, name = {0};
	study_answers_file_version(&study, print, session, 0, version, &json);
	strbuf_printf(&name, "%s/answers-%d-v%d.json", dir, session, version);
	file_write(name.data, json.data);
	strbuf_free(&json);
	gdl_problems_free(&problems);
	study_free(&study);
	free(example);
	return strbuf_take(&name);
}

/* `olhar study export` of db (caller frees its output). */
static char *study_export_of(const char *db)
{
	struct run_result run;
	int status = run_olhar(&run, NULL, "--db", db, "study", "export", NULL);
	if (status != 0)
		fail_msg("study export failed (%d): %s", status, run.err);
	char *out = run.out;
	run.out = NULL;
	run_result_free(&run);
	return out;
}

/* The answers of a database older than response times (schema 4, the
 * first with studies) keep every row through the upgrade, with no time;
 * answers imported after it have theirs; a read-only database of version
 * 9 is exported as it is, its times empty. */
static void test_upgrade_keeps_study_answers(void **state)
{
	const char *dir = *state;
	char *fresh = path_join(dir, "fresh.db"), *old = path_join(dir, "old.db");
	char *folder = path_join(dir, "pages");
	char *example = source_path("examples/study/thesis.gdl");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", fresh, "study", "make", example,
				   "-o", folder, NULL), 0);
	run_result_free(&run);
	char *print = query(fresh, "SELECT fingerprint FROM study");
	print[64] = '\0';
	char *one = thesis_answers(dir, print, 1, 1), *two = thesis_answers(dir, print, 2, 1);
	assert_int_equal(run_olhar(&run, NULL, "--db", fresh, "study", "import", one, two,
				   NULL), 0);
	run_result_free(&run);
	/* The same rows in a database of version 4, as its olhar kept them. */
	make_old_database(old, 4, NULL);
	assert_int_equal(shell(NULL, "{ sqlite3 '%s' \".mode insert study\" \"SELECT * FROM "
			       "study\"; sqlite3 '%s' \".mode insert study_session\" \"SELECT * "
			       "FROM study_session\"; sqlite3 '%s' \".mode insert study_response\" "
			       "\"SELECT id, session, trial, scene, repetition, question, "
			       "condition, label, value, answer FROM study_response\"; } | "
			       "sqlite3 '%s'",
			       fresh, fresh, fresh, old), 0);
	char *expected = study_export_of(fresh);
	assert_int_equal(run_olhar(&run, NULL, "--db", old, "study", "export", NULL), 0);
	struct strbuf notice = {0};
	strbuf_printf(&notice, "olhar: %s: upgraded the database from schema version 4 "
			       "to %d\n", old, schema_migration_count);
	assert_string_equal(run.err, notice.data);
	assert_string_equal(run.out, expected);
	/* 18 answers a session, none with a time. */
	assert_non_null(strstr(run.out, "\n0123abcd,1,1,anger,lee,A,performance,"));
	assert_int_equal(version_of(old), schema_migration_count);
	run_result_free(&run);
	char *rows = query(old, "SELECT count(*), count(response_ms) FROM study_response");
	assert_string_equal(rows, "36|0\n");
	free(rows);
	/* A session imported after the upgrade has its times. */
	char *three = thesis_answers(dir, print, 3, 2);
	assert_int_equal(run_olhar(&run, NULL, "--db", old, "study", "import", three, NULL), 0);
	run_result_free(&run);
	rows = query(old, "SELECT count(*), count(response_ms), min(response_ms), "
			  "max(response_ms) FROM study_response");
	assert_string_equal(rows, "54|18|1750|6000\n");
	free(rows);
	assert_check_healthy(old, "0 observations, 0 deleted");
	/* A read-only database of version 9 (no response_ms) is read as it is. */
	char *published = path_join(dir, "published");
	assert_int_equal(mkdir(published, 0755), 0);
	assert_int_equal(chmod(dir, 0711), 0);
	char *nine = path_join(published, "nine.db");
	assert_int_equal(shell(NULL, "sqlite3 '%s' \"PRAGMA wal_checkpoint(TRUNCATE)\" "
			       ">/dev/null && cp '%s' '%s' && sqlite3 '%s' \"ALTER TABLE "
			       "study_response DROP COLUMN response_ms; PRAGMA user_version = %d; "
			       "PRAGMA wal_checkpoint(TRUNCATE)\" >/dev/null",
			       fresh, fresh, nine, nine, schema_migration_count - 1),
			 0);
	assert_int_equal(chmod(nine, 0444), 0);
	assert_int_equal(chmod(published, 0555), 0);
	const char *as_user = geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 "
					       "--clear-groups "
					     : "";
	char *out = NULL;
	assert_int_equal(shell(&out, "%s'%s' --db '%s' study export 2>/dev/null",
			       as_user, olhar_binary(), nine), 0);
	assert_string_equal(out, expected);
	free(out);
	assert_int_equal(chmod(published, 0755), 0);
	assert_int_equal(chmod(nine, 0644), 0);
	assert_int_equal(version_of(nine), schema_migration_count - 1);
	free(nine);
	free(published);
	strbuf_free(&notice);
	free(expected);
	free(three);
	free(one);
	free(two);
	free(print);
	free(example);
	free(folder);
	free(old);
	free(fresh);
}

/* A database newer than this olhar is refused, clearly, and kept. */
static void test_newer_database_refused(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "newer.db");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init", NULL), 0);
	run_result_free(&run);
	int newer = schema_migration_count + 1;
	char pragma[64];
	snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", newer);
	char *out = query(db, pragma);
	free(out);
	static const char *const commands[][3] = {
		{ "db", "init", NULL }, { "film", "list", NULL }, { "db", "check", NULL },
	};
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "olhar: %s: the database has schema version %d, newer than "
		      "this olhar's %d; upgrade olhar\n",
		      db, newer, schema_migration_count);
	for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
		assert_int_equal(run_olhar(&run, NULL, "--db", db, commands[i][0],
					   commands[i][1], NULL),
				 3);
		assert_string_equal(run.err, expected.data);
		run_result_free(&run);
	}
	assert_int_equal(version_of(db), newer);
	strbuf_free(&expected);
	free(db);
}

/* Everything an upgrade could change, as text. */
static char *contents(const char *path)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' 'PRAGMA user_version; SELECT * "
				     "FROM film; SELECT * FROM character; SELECT * "
				     "FROM annotator; SELECT * FROM scene; SELECT * "
				     "FROM observation; SELECT count(*) FROM "
				     "observation_history; SELECT sql FROM "
				     "sqlite_schema ORDER BY name'",
			       path),
			 0);
	return out;
}

/* An older database holding names that fold alike: the upgrade lists
 * them and changes nothing; with --merge-names it merges each group into
 * its first name, every observation moved keeping its history. */
static void test_upgrade_with_split_names(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "split.db");
	make_old_database(db, 4, "split_names.sql", NULL);
	char *before = contents(db);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init",
				   NULL),
			 3);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted,
		      "olhar: %s: this olhar matches names in any case and without "
		      "accents, and keeps each one unique; the database holds "
		      "names that differ only so:\n"
		      "  films 'Up' (id 1), 'up' (id 2)\n"
		      "  characters 'Manny' (id 3), 'manny' (id 4) of the film "
		      "'Ice Age'\n"
		      "  annotators 'Carla' (id 1), 'carla' (id 2)\n"
		      "The database was not changed. 'olhar --db %s db init "
		      "--merge-names' makes each group one, under its first name "
		      "(the observations moved keep their history); to keep two "
		      "apart, give one another name first, in the sqlite3 shell "
		      "(UPDATE film SET title = 'up (2)' WHERE id = 2).\n",
		      db, db);
	assert_string_equal(run.err, wanted.data);
	assert_string_equal(run.out, "");
	strbuf_reset(&wanted);
	run_result_free(&run);
	char *after = contents(db);
	assert_string_equal(after, before);
	free(after);
	free(before);
	/* Merged on request. */
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init",
				   "--merge-names", NULL),
			 0);
	strbuf_printf(&wanted,
		      "olhar: merged films 'Up' (id 1), 'up' (id 2) into 'Up': 2 "
		      "observations moved\n"
		      "olhar: merged characters 'Manny' (id 3), 'manny' (id 4) of "
		      "the film 'Ice Age' into 'Manny': 1 observation moved\n"
		      "olhar: merged annotators 'Carla' (id 1), 'carla' (id 2) "
		      "into 'Carla': 2 observations moved\n"
		      "olhar: %s: upgraded the database from schema version 4 to "
		      "%d\n",
		      db, schema_migration_count);
	assert_string_equal(run.err, wanted.data);
	strbuf_free(&wanted);
	run_result_free(&run);
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT o.id, f.title, c.name, "
				     "s.start_ms, a.name FROM observation o JOIN "
				     "scene s ON s.id = o.scene_id JOIN film f ON "
				     "f.id = s.film_id JOIN character c ON c.id = "
				     "s.character_id JOIN annotator a ON a.id = "
				     "o.annotator_id ORDER BY o.id\"",
			       db),
			 0);
	assert_string_equal(out, "1|Up|Carl|1000|Carla\n2|Up|Carl|1000|Carla\n"
				 "3|Ice Age|Manny|5000|Carla\n"
				 "4|Ice Age|Manny|5000|rui\n"
				 "5|Up|Russell|0|Carla\n");
	free(out);
	/* Nothing lost: the names merged away stay, marked, and each
	 * observation moved has its earlier version. */
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT 'film', id, merged_into "
				     "FROM film WHERE merged_into IS NOT NULL UNION "
				     "ALL SELECT 'character', id, merged_into FROM "
				     "character WHERE merged_into IS NOT NULL UNION "
				     "ALL SELECT 'annotator', id, merged_into FROM "
				     "annotator WHERE merged_into IS NOT NULL; "
				     "SELECT observation_id, count(*) FROM "
				     "observation_history GROUP BY 1\"",
			       db),
			 0);
	assert_string_equal(out, "film|2|1\ncharacter|4|3\nannotator|2|1\n"
				 "2|2\n4|1\n5|2\n");
	free(out);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "annotate",
				   "history", "2", NULL),
			 0);
	assert_non_null(strstr(run.out, " update\n  film: up -> Up\n  character: "
					"carl -> Carl\n"));
	assert_non_null(strstr(run.out, " update\n  annotator: carla -> Carla\n"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "film",
				   "history", "2", NULL),
			 0);
	assert_non_null(strstr(run.out, "  title: up\n"));
	assert_non_null(strstr(run.out, " merge\nnow: merged into film 1 ('Up')\n"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "check",
				   NULL),
			 0);
	run_result_free(&run);
	/* Lookups find the one name left. */
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "annotate", "add",
				   "--film", "UP", "--start", "00:00:01", "--end",
				   "00:00:02", "--emotion", "joy", "--character",
				   "CARL", "--annotator", "CARLA", NULL),
			 0);
	run_result_free(&run);
	assert_int_equal(shell(&out, "sqlite3 '%s' 'SELECT scene_id, annotator_id "
				     "FROM observation WHERE id = 6'",
			       db),
			 0);
	assert_string_equal(out, "1|1\n");
	free(out);
	free(db);
}

/* An older database without such names upgrades at once, its names
 * folded, and checks healthy. */
static void test_upgrade_folds_the_names(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "folded.db");
	make_old_database(db, 1, "folding.sql", NULL);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init",
				   NULL),
			 0);
	char *notice = upgrade_notice(db);
	assert_string_equal(run.err, notice);
	free(notice);
	run_result_free(&run);
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT folded FROM film UNION "
				     "ALL SELECT folded FROM annotator UNION ALL "
				     "SELECT folded FROM character\"",
			       db),
			 0);
	assert_string_equal(out, "ice age\na era do gelo 2\ncarla\n\nmanny\n\n");
	free(out);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "check",
				   NULL),
			 0);
	run_result_free(&run);
	/* Written without its folded name, as the sqlite3 shell would, a row
	 * is refused; with a wrong one, db check says so. */
	assert_int_not_equal(shell(&out, "sqlite3 '%s' \"INSERT INTO film (title) "
					 "VALUES ('Up')\" 2>&1",
				   db),
			     0);
	assert_non_null(strstr(out, "film.folded must hold the folded title"));
	free(out);
	assert_int_equal(shell(NULL, "sqlite3 '%s' \"INSERT INTO film (title, folded) "
				     "VALUES ('Up', 'down')\"",
			       db),
			 0);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "check",
				   NULL),
			 1);
	assert_non_null(strstr(run.out, "problem: film 'Up': its matching key is "
					"'down', not 'up'\n"));
	run_result_free(&run);
	free(db);
}

/* The uuid's CHECK before schema/011_uuid_check.sql, as 001 to 009 wrote it. */
#define OLD_UUID_CHECK "CHECK (length(uuid) = 36 AND uuid NOT GLOB '*[^0-9a-f-]*')"

/* Opens db with the SQLite library itself, foreign keys off as in the
 * sqlite3 shell (the schema's triggers guard the references then). */
static sqlite3 *open_raw(const char *db)
{
	sqlite3 *handle = NULL;
	assert_int_equal(sqlite3_open(db, &handle), SQLITE_OK);
	return handle;
}

/* Runs sql on handle and asserts it succeeds. */
static void exec_raw(sqlite3 *handle, const char *sql)
{
	char *message = NULL;
	if (sqlite3_exec(handle, sql, NULL, NULL, &message) != SQLITE_OK)
		fail_msg("%s: %s", sql, message);
}

/* Makes db as the olhar before schema/011_uuid_check.sql left it: a fresh
 * database whose observation table has the old uuid CHECK again (the
 * only difference 011 makes) and the version before 011, then the rows of
 * tests/fixtures/old/uuids.sql, written by the sqlite3 shell under that
 * schema. */
static void make_database_before_uuid_check(const char *db)
{
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init", NULL), 0);
	run_result_free(&run);
	sqlite3 *handle = open_raw(db);
	sqlite3_stmt *statement;
	assert_int_equal(sqlite3_prepare_v2(handle, "SELECT sql FROM sqlite_schema "
						    "WHERE name = 'observation'",
					    -1, &statement, NULL),
			 SQLITE_OK);
	assert_int_equal(sqlite3_step(statement), SQLITE_ROW);
	const char *sql = (const char *)sqlite3_column_text(statement, 0);
	const char *check = strstr(sql, "uuid TEXT NOT NULL UNIQUE CHECK (");
	assert_non_null(check);
	check += strlen("uuid TEXT NOT NULL UNIQUE ");
	const char *after = strstr(check, ",\n\tscene_id");
	assert_non_null(after);
	struct strbuf old = {0};
	strbuf_append_bytes(&old, sql, (size_t)(check - sql));
	strbuf_append(&old, OLD_UUID_CHECK);
	strbuf_append(&old, after);
	sqlite3_finalize(statement);
	exec_raw(handle, "PRAGMA writable_schema = ON");
	assert_int_equal(sqlite3_prepare_v2(handle, "UPDATE sqlite_schema SET sql = ?1 "
						    "WHERE name = 'observation'",
					    -1, &statement, NULL),
			 SQLITE_OK);
	sqlite3_bind_text(statement, 1, old.data, -1, SQLITE_STATIC);
	assert_int_equal(sqlite3_step(statement), SQLITE_DONE);
	sqlite3_finalize(statement);
	strbuf_free(&old);
	struct strbuf version = {0};
	strbuf_printf(&version, "PRAGMA writable_schema = OFF; PRAGMA user_version = %d",
		      schema_migration_count - 1);
	exec_raw(handle, version.data);
	strbuf_free(&version);
	sqlite3_close(handle);
	char *source = source_path(".");
	assert_int_equal(shell(NULL, "sqlite3 -bail '%s' \"PRAGMA foreign_keys = ON\" "
				     "\".read '%s/tests/fixtures/old/uuids.sql'\" "
				     "\"PRAGMA wal_checkpoint(TRUNCATE)\" >/dev/null",
			       db, source),
			 0);
	free(source);
	char *schema = query(db, "SELECT sql FROM sqlite_schema WHERE name = 'observation'");
	assert_non_null(strstr(schema, OLD_UUID_CHECK));
	free(schema);
}

/* What an INSERT of an observation with uuid (bytes bytes) does to the
 * database behind handle, undone at once: "ok", or SQLite's message
 * (caller frees). */
static char *insert_uuid(sqlite3 *handle, const char *uuid, int bytes)
{
	exec_raw(handle, "SAVEPOINT probe");
	sqlite3_stmt *statement;
	assert_int_equal(sqlite3_prepare_v2(handle,
					    "INSERT INTO observation (uuid, scene_id, "
					    "annotator_id, emotion_id, created_at, "
					    "updated_at) VALUES (?1, 1, 1, 1, "
					    "'2026-01-03T00:00:00.000Z', "
					    "'2026-01-03T00:00:00.000Z')",
					    -1, &statement, NULL),
			 SQLITE_OK);
	sqlite3_bind_text(statement, 1, uuid, bytes, SQLITE_STATIC);
	int result = sqlite3_step(statement);
	char *answer = xstrdup(result == SQLITE_DONE ? "ok" : sqlite3_errmsg(handle));
	sqlite3_finalize(statement);
	exec_raw(handle, "ROLLBACK TO probe; RELEASE probe");
	return answer;
}

/* The message SQLite gives for sql on handle, or "ok"; undone at once
 * (caller frees). */
static char *refusal(sqlite3 *handle, const char *sql)
{
	exec_raw(handle, "SAVEPOINT probe");
	char *message = NULL;
	int result = sqlite3_exec(handle, sql, NULL, NULL, &message);
	char *answer = xstrdup(result == SQLITE_OK ? "ok" : message);
	sqlite3_free(message);
	exec_raw(handle, "ROLLBACK TO probe; RELEASE probe");
	return answer;
}

/* splitmix64, for the same random texts on every run. */
static uint64_t next_random(uint64_t *state)
{
	uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
	return z ^ (z >> 31);
}

/* Asserts the uuid CHECKs of old (before 011) and upgraded answer uuid
 * alike; returns whether they took it. The messages differ only in the
 * CHECK they name. */
static bool assert_uuid_alike(sqlite3 *old, sqlite3 *upgraded, const char *uuid,
			      int bytes)
{
	char *before = insert_uuid(old, uuid, bytes);
	char *after = insert_uuid(upgraded, uuid, bytes);
	bool taken = strcmp(before, "ok") == 0;
	if (taken != (strcmp(after, "ok") == 0) ||
	    (!taken && strncmp(before, "CHECK constraint failed: ", 25) != 0 &&
	     strcmp(before, after) != 0) ||
	    (!taken && strncmp(before, "CHECK constraint failed: ", 25) == 0 &&
	     strncmp(after, "CHECK constraint failed: uuid GLOB ", 35) != 0))
		fail_msg("uuid '%.*s' (%d bytes): before %s, after %s", bytes, uuid,
			 bytes, before, after);
	free(before);
	free(after);
	return taken;
}

/* schema/011_uuid_check.sql: an old database upgrades with every row (the
 * uuids of every shape the old CHECK allowed, their history) and gives
 * the schema of a fresh one; the new uuid CHECK takes and refuses exactly
 * what the old one did, over chosen and 20,000 random texts; every other
 * refusal of the observation table is the same, message for message. */
static void test_upgrade_keeps_uuid_check(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "uuids.db"), *pristine = path_join(dir, "pristine.db");
	char *fresh = path_join(dir, "fresh.db");
	assert_non_null(strstr(schema_migrations[6].sql, OLD_UUID_CHECK));
	make_database_before_uuid_check(db);
	make_database_before_uuid_check(pristine);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "db", "init", NULL), 0);
	struct strbuf notice = {0};
	strbuf_printf(&notice, "olhar: %s: upgraded the database from schema version "
			       "%d to %d\n",
		      db, schema_migration_count - 1, schema_migration_count);
	assert_string_equal(run.err, notice.data);
	strbuf_free(&notice);
	run_result_free(&run);
	assert_int_equal(version_of(db), schema_migration_count);
	assert_same_rows(db, pristine);
	char *uuids = query(db, "SELECT id, uuid, deleted FROM observation ORDER BY id; "
				"SELECT count(*) FROM observation_history");
	assert_string_equal(uuids, "1|9a8b7c6d-5e4f-4a3b-9c2d-1e0f9a8b7c6d|0\n"
				   "2|019b4f2e-8a10-7c3d-9e5f-0a1b2c3d4e5f|0\n"
				   "3|0123456789abcdef0123456789abcdef0123|0\n"
				   "4|------------------------------------|1\n"
				   "5|-9a8b7c6d5e4f-4a3b-9c2d-1e0f9a8b7c6-|0\n"
				   "2\n");
	free(uuids);
	assert_check_healthy(db, "4 observations, 1 deleted");
	assert_int_equal(run_olhar(&run, NULL, "--db", fresh, "db", "init", NULL), 0);
	run_result_free(&run);
	char *upgraded_schema = schema_of(db), *fresh_schema = schema_of(fresh);
	assert_null(strstr(upgraded_schema, OLD_UUID_CHECK));
	assert_string_equal(upgraded_schema, fresh_schema);
	free(upgraded_schema);
	free(fresh_schema);

	sqlite3 *old = open_raw(pristine), *upgraded = open_raw(db);
	/* Chosen texts: the shapes above, the edges of each rule, a NUL (both
	 * CHECKs read up to it), bytes that are not UTF-8. */
	static const struct {
		const char *text;
		int bytes;
	} chosen[] = {
		{ "123e4567-e89b-42d3-a456-426614174000", 36 },
		{ "ffffffff-ffff-ffff-ffff-ffffffffffff", 36 },
		{ "000000000000000000000000000000000000", 36 },
		{ "------------------------------------", 36 },
		{ "abcdef-0123456789-abcdef-0123456789-", 36 },
		{ "9a8b7c6d-5e4f-4a3b-9c2d-1e0f9a8b7c6d", 36 }, /* taken: UNIQUE */
		{ "", 0 },
		{ "123e4567-e89b-42d3-a456-42661417400", 35 },
		{ "123e4567-e89b-42d3-a456-4266141740000", 37 },
		{ "123E4567-E89B-42D3-A456-426614174000", 36 },
		{ "123e4567-e89b-42d3-a456-42661417400g", 36 },
		{ "123e4567 e89b-42d3-a456-426614174000", 36 },
		{ "123e4567_e89b-42d3-a456-426614174000", 36 },
		{ "{23e4567-e89b-42d3-a456-426614174000", 36 },
		{ "123e4567-e89b-42d3-a456-42661417400\xc3\xa9", 37 },
		{ "123e4567-e89b-42d3-a456-4266141740\xc3\xa9", 36 },
		{ "123e4567-e89b-42d3-a456-426614174000\0zz", 39 },
		{ "123e4567-e89b-42d3\0a456-426614174000", 36 },
		{ "123e4567-e89b-42d3-a456-42661417400\x80", 36 },
		{ "123e4567-e89b-42d3-a456-4266141740\x80" "0", 36 },
		{ "123e4567-e89b-42d3-a456-42661417400\xff", 36 },
		{ "123e4567-e89b-42d3-a456-4266141740\xc3", 35 },
	};
	int taken = 0;
	for (size_t i = 0; i < sizeof chosen / sizeof chosen[0]; i++)
		taken += assert_uuid_alike(old, upgraded, chosen[i].text,
					   chosen[i].bytes);
	assert_int_equal(taken, 5);
	/* Random texts of 34 to 38 bytes, mostly of the allowed characters,
	 * half of them first laid out as olhar writes uuids (8-4-4-4-12),
	 * then up to two bytes replaced by others (a hyphen among them). */
	static const char allowed[] = "0123456789abcdef-";
	static const char other[] = "-gzAF_.:/ {`\x7f\x80\xc3\xa9\xff";
	uint64_t seed = 27;
	int random_taken = 0, random_refused = 0;
	for (int i = 0; i < 20000; i++) {
		char text[40];
		bool shaped = next_random(&seed) % 2 == 0;
		int bytes = shaped || next_random(&seed) % 2 == 0
				    ? 36
				    : 34 + (int)(next_random(&seed) % 5);
		int odd_ones = (int)(next_random(&seed) % 3);
		for (int at = 0; at < bytes; at++) {
			bool hyphen = at == 8 || at == 13 || at == 18 || at == 23;
			text[at] = shaped && hyphen ? '-'
				   : shaped	    ? allowed[next_random(&seed) % 16]
						    : allowed[next_random(&seed) %
							      (sizeof allowed - 1)];
		}
		for (int k = 0; k < odd_ones; k++)
			text[next_random(&seed) % (uint64_t)bytes] =
				other[next_random(&seed) % (sizeof other - 1)];
		if (assert_uuid_alike(old, upgraded, text, bytes))
			random_taken++;
		else
			random_refused++;
	}
	assert_true(random_taken > 2000);
	assert_true(random_refused > 2000);
	/* Every other refusal, word for word. */
	static const char *const refused[] = {
		"UPDATE observation SET eyes_direction = 'sideways' WHERE id = 1",
		"UPDATE observation SET role = 'shouting' WHERE id = 1",
		"UPDATE observation SET intensity = 1.5 WHERE id = 1",
		"UPDATE observation SET deleted = 2 WHERE id = 1",
		"UPDATE observation SET brows_inner_l = 'Up' WHERE id = 1",
		"UPDATE observation SET uuid = '123e4567-e89b-42d3-a456-426614174000' "
		"WHERE id = 1",
		"UPDATE observation SET scene_id = 99 WHERE id = 1",
		"UPDATE observation SET id = 99 WHERE id = 1",
		"UPDATE observation SET created_at = NULL WHERE id = 1",
		"UPDATE observation SET notes = x'00' WHERE id = 1",
		"DELETE FROM observation WHERE id = 2",
		"INSERT INTO observation (uuid, scene_id, annotator_id, emotion_id, "
		"created_at, updated_at) VALUES ('123e4567-e89b-42d3-a456-426614174000', "
		"99, 1, 1, 'x', 'x')",
		"INSERT INTO observation (uuid, scene_id, annotator_id, emotion_id, "
		"created_at, updated_at) VALUES ('9a8b7c6d-5e4f-4a3b-9c2d-1e0f9a8b7c6d', "
		"1, 1, 1, 'x', 'x')",
	};
	for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
		char *before = refusal(old, refused[i]), *after = refusal(upgraded, refused[i]);
		if (strcmp(before, "ok") == 0 || strcmp(after, before) != 0)
			fail_msg("%s: before %s, after %s", refused[i], before, after);
		free(before);
		free(after);
	}
	sqlite3_close(old);
	sqlite3_close(upgraded);
	assert_same_rows(db, pristine);
	free(db);
	free(pristine);
	free(fresh);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_migrations_marked),
		cmocka_unit_test_setup_teardown(test_upgrade_takes_partner,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_upgraded_schema_is_fresh_schema,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_upgrade_keeps_everything,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_large_upgrade_killed, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_concurrent_upgrades, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_failed_upgrade_changes_nothing,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_read_only_old_database,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_upgrade_adds_film_aliases,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_read_only_database_without_aliases,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_upgrade_keeps_study_answers,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_newer_database_refused,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_upgrade_with_split_names,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_upgrade_folds_the_names,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_upgrade_keeps_uuid_check,
						scratch_setup, scratch_teardown),
	};
	return cmocka_run_group_tests_name("upgrade", tests, NULL, NULL);
}
