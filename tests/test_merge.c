/*
 * db diff and db merge (docs/annotate.md, "Working apart"), end to end:
 * three copies of one database edited apart merge into one with exactly
 * the expected rows, the one conflict reported until it is settled;
 * merging twice changes nothing; merging A into B and B into A give the
 * same live rows; a merge killed at any write leaves the database as it
 * was or merged, never between; the other file is never changed; files
 * that are no olhar database, of a newer schema or the database itself
 * are refused; an older one is read as it is; films match through
 * either database's aliases.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "base/base.h"
#include "db/db.h"
#include "tests/harness.h"

/* The rows sql gives on db, "a|b|c\n" each (a new string). */
static char *rows(const char *db, const char *sql)
{
	sqlite3 *handle;
	assert_int_equal(sqlite3_open_v2(db, &handle, SQLITE_OPEN_READWRITE, NULL),
			 SQLITE_OK);
	sqlite3_stmt *statement;
	if (sqlite3_prepare_v2(handle, sql, -1, &statement, NULL) != SQLITE_OK)
		fail_msg("%s: %s", sql, sqlite3_errmsg(handle));
	struct strbuf text = { 0 };
	strbuf_append(&text, "");
	while (sqlite3_step(statement) == SQLITE_ROW) {
		for (int i = 0; i < sqlite3_column_count(statement); i++) {
			const unsigned char *value = sqlite3_column_text(statement, i);
			strbuf_printf(&text, "%s%s", i ? "|" : "",
				      value ? (const char *)value : "NULL");
		}
		strbuf_append_char(&text, '\n');
	}
	sqlite3_finalize(statement);
	sqlite3_close(handle);
	return strbuf_take(&text);
}

/* Runs SQL statements on db (as a study import or a script would). */
static void execute(const char *db, const char *sql)
{
	sqlite3 *handle;
	assert_int_equal(sqlite3_open(db, &handle), SQLITE_OK);
	char *message = NULL;
	if (sqlite3_exec(handle, sql, NULL, NULL, &message) != SQLITE_OK)
		fail_msg("%s: %s", sql, message);
	sqlite3_close(handle);
}

/* The uuid of observation id of db (a new string, without newline). */
static char *uuid_of(const char *db, int id)
{
	char sql[96];
	snprintf(sql, sizeof sql, "SELECT uuid FROM observation WHERE id = %d", id);
	char *uuid = rows(db, sql);
	uuid[strcspn(uuid, "\n")] = '\0';
	return uuid;
}

/* Every observation of db with its names and fields, by uuid: what a
 * merge must make equal. */
#define LIVE_ROWS                                                              \
	"SELECT o.uuid, f.title, c.name, s.start_ms, a.name, e.name, o.role, "  \
	"o.intensity, o.eyes_pupil, o.eyes_direction, o.head_yaw, o.notes, "    \
	"o.deleted, o.updated_at FROM observation o JOIN scene s ON s.id = o.scene_id JOIN "  \
	"film f ON f.id = s.film_id JOIN character c ON c.id = s.character_id " \
	"JOIN annotator a ON a.id = o.annotator_id JOIN emotion e ON "          \
	"e.id = o.emotion_id ORDER BY o.uuid"

/* Everything a database holds, as SQL text (the schema and every row). */
static char *dump(const char *db)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' .dump", db), 0);
	return out;
}

/* A study and its answers as `olhar study import` stores them: session
 * number, participant, file checksum digit; the answer's response time
 * is 1000 + session ms. */
static void add_session(const char *db, int session, const char *participant,
			char digit)
{
	char checksum[65];
	memset(checksum, digit, 64);
	checksum[64] = '\0';
	char sql[1024];
	snprintf(sql, sizeof sql,
		 "INSERT INTO study_session (study, session, participant, started_at, "
		 "finished_at, checksum, file, imported_at) VALUES ((SELECT id FROM "
		 "study WHERE name = 'pilot'), %d, '%s', '2026-01-0%dT10:00:00Z', "
		 "'2026-01-0%dT10:20:00Z', '%s', 'answers-%d.json', "
		 "'2026-01-0%dT11:00:00Z');"
		 "INSERT INTO study_response (session, trial, scene, repetition, "
		 "question, condition, label, value, answer, response_ms) VALUES "
		 "(last_insert_rowid(), 1, 'scene-1', 1, 'natural', 'thesis', 'A', "
		 "%d, NULL, %d);",
		 session, participant, session, session, checksum, session, session,
		 session + 2, 1000 + session);
	execute(db, sql);
}

/* The base every copy starts from: a film, four observations (the fourth
 * deleted) and a study. */
static void make_base(const char *db)
{
	olhar_ok(NULL, "--db", db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Ice Age", "--year", "2002", NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age", "--character", "Manny",
		 "--annotator", "Ana", "--start", "1:05", "--end", "1:09", "--emotion",
		 "joy", "eyes.direction=up", NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age", "--character", "Sid",
		 "--annotator", "Ana", "--start", "2:00", "--end", "2:04", "--emotion",
		 "fear", NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age", "--character", "Diego",
		 "--annotator", "Ana", "--start", "3:00", "--end", "3:04", "--emotion",
		 "anger", NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age", "--character", "Manny",
		 "--annotator", "Ana", "--start", "4:00", "--end", "4:04", "--emotion",
		 "sadness", NULL);
	olhar_ok(db, "annotate", "rm", "4", NULL);
	execute(db, "INSERT INTO study (name, fingerprint, source, plan, sessions, "
		    "made_at) VALUES ('pilot', '"
		    "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef"
		    "', 'Study = {}', '{}', 3, '2026-01-01T09:00:00Z')");
}

/* Three copies of the base, each edited apart (A: the lab's own). */
struct copies {
	char *dir, *a, *b, *c;
};

static void make_copies(struct copies *copies)
{
	copies->dir = scratch_dir();
	copies->a = path_join(copies->dir, "a.db");
	copies->b = path_join(copies->dir, "b.db");
	copies->c = path_join(copies->dir, "c.db");
	make_base(copies->a);
	olhar_ok(copies->a, "db", "backup", copies->b, NULL);
	olhar_ok(copies->a, "db", "backup", copies->c, NULL);
	/* A: an edit of observation 1, an add, session 1. */
	olhar_ok(copies->a, "annotate", "edit", "1", "head.yaw=left", NULL);
	olhar_ok(copies->a, "annotate", "add", "--film", "ICE AGE", "--character",
		 "manny", "--annotator", "Ana", "--start", "5:00", "--end", "5:04",
		 "--emotion", "hope", NULL);
	add_session(copies->a, 1, "p-ana", '1');
	/* B: another field of observation 1, a deletion, an add by a new
	 * annotator, an alias, session 2. */
	olhar_ok(copies->b, "annotate", "edit", "1", "eyes.pupil=dilated", NULL);
	olhar_ok(copies->b, "annotate", "rm", "2", NULL);
	olhar_ok(copies->b, "annotate", "add", "--film", "Ice Age", "--character",
		 "Diego", "--annotator", "Bruno", "--start", "6:00", "--end", "6:04",
		 "--emotion", "Alegria", NULL);
	olhar_ok(copies->b, "emotion", "alias", "Contente", "joy", NULL);
	add_session(copies->b, 2, "p-bruno", '2');
	/* C: the same field of observation 1 as A, a restoration, a new film
	 * and annotator, the same alias, session 2 as B has it and 3. */
	olhar_ok(copies->c, "annotate", "edit", "1", "head.yaw=right", NULL);
	olhar_ok(copies->c, "annotate", "restore", "4", NULL);
	olhar_ok(copies->c, "film", "add", "Up", "--year", "2009", NULL);
	olhar_ok(copies->c, "annotate", "add", "--film", "Up", "--character", "Carl",
		 "--annotator", "Carla", "--start", "0:10", "--end", "0:14", "--emotion",
		 "distress", "notes=in the rain", NULL);
	olhar_ok(copies->c, "emotion", "alias", "Contente", "joy", NULL);
	add_session(copies->c, 2, "p-bruno", '2');
	add_session(copies->c, 3, "p-carla", '3');
}

static void copies_free(struct copies *copies)
{
	scratch_remove(copies->dir);
	free(copies->dir);
	free(copies->a);
	free(copies->b);
	free(copies->c);
}

/* Three copies merge into one with exactly the expected rows; the one
 * conflict is reported, and refuses the merge, until it is settled. */
static void test_three_copies_merge(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	char *u1 = uuid_of(copies.a, 1), *u2 = uuid_of(copies.a, 2);
	char *u3 = uuid_of(copies.a, 3), *u4 = uuid_of(copies.a, 4);
	char *u5 = uuid_of(copies.a, 5);
	char *ub = uuid_of(copies.b, 5), *uc = uuid_of(copies.c, 5);
	char *b_before = dump(copies.b);

	struct run_result run;
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b,
				      "--format", "csv", NULL),
			 0);
	struct strbuf expected = { 0 };
	strbuf_printf(&expected,
		      "kind,key,side,change,fields,ours,theirs,resolution\n"
		      "alias,Contente,theirs,added,,,joy,\n"
		      "annotator,Bruno,theirs,added,,,,\n"
		      "observation,%s,theirs,edited,eyes.pupil,,,\n"
		      "observation,%s,theirs,deleted,,,,\n"
		      "observation,%s,theirs,added,,,,\n"
		      "session,pilot/2,theirs,added,,,,\n",
		      u1, u2, ub);
	assert_string_equal(run.out, expected.data);
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "olhar: merged %s: observations 1 added, 1 edited, 1 deleted, 0 "
		      "restored; other rows 3; conflicts settled 0\n",
		      copies.b);
	assert_string_equal(run.err, expected.data);
	run_result_free(&run);
	/* The other file is never changed. */
	char *b_after = dump(copies.b);
	assert_string_equal(b_after, b_before);
	free(b_after);

	/* C changed observation 1's head.yaw as A did: a conflict, listed
	 * with both values, and nothing merged. */
	char *a_before = dump(copies.a);
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.c,
				      "--format", "csv", NULL),
			 1);
	char *ours_at = rows(copies.a, "SELECT updated_at FROM observation WHERE id = 1");
	char *theirs_at = rows(copies.c, "SELECT updated_at FROM observation WHERE id = 1");
	ours_at[strcspn(ours_at, "\n")] = theirs_at[strcspn(theirs_at, "\n")] = '\0';
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "kind,key,side,change,fields,ours,theirs,resolution\n"
		      "annotator,Carla,theirs,added,,,,\n"
		      "film,Up,theirs,added,,,,\n"
		      "character,Up/Carl,theirs,added,,,,\n"
		      "observation,%s,both,conflict,head.yaw,\"left (Ana, %s)\","
		      "\"right (Ana, %s)\",\n"
		      "observation,%s,theirs,restored,,,,\n"
		      "observation,%s,theirs,added,,,,\n"
		      "session,pilot/3,theirs,added,,,,\n",
		      u1, ours_at, theirs_at, u4, uc);
	assert_string_equal(run.out, expected.data);
	free(ours_at);
	free(theirs_at);
	assert_string_equal(run.err,
			    "olhar: 1 conflict: both databases changed the same field; "
			    "nothing was merged. Settle them with --prefer "
			    "ours|theirs|newer, or one by one with --resolve "
			    "KEY=ours|theirs\n");
	run_result_free(&run);
	char *a_refused = dump(copies.a);
	assert_string_equal(a_refused, a_before);
	free(a_refused);
	free(a_before);

	/* Settled: C's value. */
	struct strbuf resolve = { 0 };
	strbuf_printf(&resolve, "%s=theirs", u1);
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.c,
				      "--resolve", resolve.data, NULL),
			 0);
	run_result_free(&run);
	strbuf_free(&resolve);
	strbuf_reset(&expected);

	/* Exactly the rows expected: A's, B's and C's work, once each. */
	char *live = rows(copies.a,
			  "SELECT o.uuid, f.title, c.name, a.name, e.name, o.eyes_pupil, "
			  "o.eyes_direction, o.head_yaw, o.notes, o.deleted FROM "
			  "observation o JOIN scene s ON s.id = o.scene_id JOIN film f "
			  "ON f.id = s.film_id JOIN character c ON c.id = s.character_id "
			  "JOIN annotator a ON a.id = o.annotator_id JOIN emotion e ON "
			  "e.id = o.emotion_id ORDER BY o.id");
	strbuf_printf(&expected,
		      "%s|Ice Age|Manny|Ana|joy|dilated|up|right||0\n"
		      "%s|Ice Age|Sid|Ana|fear|default|default|default||1\n"
		      "%s|Ice Age|Diego|Ana|anger|default|default|default||0\n"
		      "%s|Ice Age|Manny|Ana|sadness|default|default|default||0\n"
		      "%s|Ice Age|Manny|Ana|hope|default|default|default||0\n"
		      "%s|Ice Age|Diego|Bruno|joy|default|default|default||0\n"
		      "%s|Up|Carl|Carla|distress|default|default|default|in the rain|0\n",
		      u1, u2, u3, u4, u5, ub, uc);
	assert_string_equal(live, expected.data);
	strbuf_free(&expected);
	free(live);
	char *names = rows(copies.a,
			   "SELECT (SELECT group_concat(title, ',') FROM (SELECT title "
			   "FROM film ORDER BY id)), (SELECT group_concat(name, ',') FROM "
			   "(SELECT name FROM annotator ORDER BY id)), (SELECT "
			   "group_concat(alias, ',') FROM emotion_alias WHERE folded = "
			   "'contente')");
	assert_string_equal(names, "Ice Age,Up|Ana,Bruno,Carla|Contente\n");
	free(names);
	char *sessions = rows(copies.a,
			      "SELECT s.session, s.participant, r.value, r.response_ms FROM "
			      "study_session s JOIN study_response r ON r.session = s.id "
			      "ORDER BY s.session");
	assert_string_equal(sessions, "1|p-ana|3.0|1001\n2|p-bruno|4.0|1002\n"
				      "3|p-carla|5.0|1003\n");
	free(sessions);
	/* The history says which versions the merges brought. */
	char *history = olhar_output(copies.a, "annotate", "history", "1", NULL);
	assert_non_null(strstr(history, " update (merged from "));
	struct strbuf source = { 0 };
	strbuf_printf(&source, "(merged from %s, application id 0x4F4C4852)",
		      copies.c);
	assert_non_null(strstr(history, source.data));
	strbuf_free(&source);
	free(history);
	char *check = olhar_output(copies.a, "db", "check", NULL);
	free(check);

	free(b_before);
	free(u1);
	free(u2);
	free(u3);
	free(u4);
	free(u5);
	free(ub);
	free(uc);
	copies_free(&copies);
}

/* What a merge may change in db, in one text: every observation with its
 * names, fields and time, and how many history rows, merges and sessions
 * there are. */
static char *state_of(const char *db)
{
	char *live = rows(db, LIVE_ROWS);
	char *counts = rows(db, "SELECT (SELECT count(*) FROM observation_history), "
				"(SELECT count(*) FROM db_merge), (SELECT count(*) FROM "
				"db_merge_change), (SELECT count(*) FROM study_session), "
				"(SELECT count(*) FROM annotator), (SELECT count(*) FROM "
				"emotion_alias)");
	struct strbuf text = { 0 };
	strbuf_printf(&text, "%s%s", live, counts);
	free(live);
	free(counts);
	return strbuf_take(&text);
}

/* Merging the same copy again changes nothing at all, not even the
 * merge record. */
static void test_merging_twice_changes_nothing(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	olhar_ok(copies.a, "db", "merge", copies.b, NULL);
	olhar_ok(copies.a, "db", "merge", copies.c, "--prefer", "newer", NULL);
	char *before = dump(copies.a);
	struct run_result run;
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b,
				      "--format", "csv", NULL),
			 0);
	assert_string_equal(run.out, "kind,key,side,change,fields,ours,theirs,resolution\n");
	struct strbuf expected = { 0 };
	strbuf_printf(&expected,
		      "olhar: merged %s: observations 0 added, 0 edited, 0 deleted, 0 "
		      "restored; other rows 0; conflicts settled 0\n",
		      copies.b);
	assert_string_equal(run.err, expected.data);
	strbuf_free(&expected);
	run_result_free(&run);
	olhar_ok(copies.a, "db", "merge", copies.c, NULL);
	char *after = dump(copies.a);
	assert_string_equal(after, before);
	free(before);
	free(after);
	copies_free(&copies);
}

/* Without conflicts, A merged into B and B merged into A hold the same
 * observations, names and fields and times. */
static void test_merge_is_symmetric(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	/* A and B changed different fields: no conflict between them. */
	char *a_alone = path_join(copies.dir, "a-alone.db");
	olhar_ok(copies.a, "db", "backup", a_alone, NULL);
	olhar_ok(copies.a, "db", "merge", copies.b, NULL);
	olhar_ok(copies.b, "db", "merge", a_alone, NULL);
	char *a = rows(copies.a, LIVE_ROWS), *b = rows(copies.b, LIVE_ROWS);
	assert_string_equal(a, b);
	free(a);
	free(b);
	const char *names = "SELECT (SELECT group_concat(name, ',') FROM (SELECT name "
			    "FROM annotator ORDER BY name)), (SELECT "
			    "group_concat(alias, ',') FROM (SELECT alias FROM "
			    "emotion_alias ORDER BY alias)), (SELECT "
			    "group_concat(session, ',') FROM (SELECT session FROM "
			    "study_session ORDER BY session))";
	a = rows(copies.a, names);
	b = rows(copies.b, names);
	assert_string_equal(a, b);
	free(a);
	free(b);
	/* And each is whole: B's deletion and A's edit are in both. */
	a = rows(copies.a, "SELECT eyes_pupil, head_yaw FROM observation WHERE id = 1");
	assert_string_equal(a, "dilated|left\n");
	free(a);
	free(a_alone);
	copies_free(&copies);
}

/* strace can trace here (installed, ptrace allowed). */
static bool strace_works(void)
{
	return shell(NULL, "strace -f -qq -o /dev/null true >/dev/null 2>&1") == 0;
}

/* A merge killed by SIGKILL at each of its writes in turn leaves the
 * database as it was before it, or merged whole. */
static void test_merge_killed_at_every_write(void **state)
{
	(void)state;
	if (!strace_works())
		skip(); /* needs strace and ptrace: mk/deps.sh installs strace */
	struct copies copies;
	make_copies(&copies);
	char *pristine = path_join(copies.dir, "pristine.db");
	char *work = path_join(copies.dir, "work.db");
	olhar_ok(copies.a, "db", "backup", pristine, NULL);
	char *before = state_of(pristine);
	assert_int_equal(shell(NULL, "cp '%s' '%s'", pristine, work), 0);
	olhar_ok(work, "db", "merge", copies.b, NULL);
	char *after = state_of(work);
	assert_string_not_equal(before, after);
	int kills = 0, olds = 0;
	for (int n = 1; n < 1000; n++) {
		assert_int_equal(shell(NULL, "rm -f '%s' '%s-wal' '%s-shm' && cp '%s' '%s'",
				       work, work, work, pristine, work),
				 0);
		int status = shell(NULL,
				   "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}"
				   "detect_leaks=0\" strace -f -qq -o /dev/null -e "
				   "trace=write,pwrite64,fsync,fdatasync -e "
				   "inject=write,pwrite64,fsync,fdatasync:signal=SIGKILL:when=%d "
				   "'%s' --db '%s' db merge '%s' >/dev/null 2>&1",
				   n, olhar_binary(), work, copies.b);
		if (status == 0)
			break;
		if (status != 128 + 9)
			fail_msg("write %d: the merge ended with %d, not SIGKILL", n, status);
		kills++;
		char *now = state_of(work);
		bool old = strcmp(now, before) == 0;
		if (!old && strcmp(now, after) != 0)
			fail_msg("write %d: the database is neither as it was nor merged:\n%s",
				 n, now);
		olds += old;
		free(now);
	}
	print_message("merge killed at each of its %d writes (%d left it as it was)\n",
		      kills, olds);
	assert_true(kills > 3);
	assert_true(olds > 0);
	free(before);
	free(after);
	free(pristine);
	free(work);
	copies_free(&copies);
}

/* Runs db merge OTHER on db and checks its exit status and message. */
static void merge_refused(const char *db, const char *other, const char *message)
{
	struct run_result run;
	assert_int_equal(run_olhar_on(&run, db, NULL, "db", "merge", other, NULL), 3);
	assert_string_equal(run.out, "");
	assert_string_equal(run.err, message);
	run_result_free(&run);
	assert_int_equal(run_olhar_on(&run, db, NULL, "db", "diff", other, NULL), 3);
	assert_string_equal(run.err, message);
	run_result_free(&run);
}

/* A name with a control character, which no olhar command lets in, is
 * refused from the other database too: nothing is merged. */
static void test_names_with_control_characters_are_refused(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	execute(copies.b, "INSERT INTO film (title, folded) VALUES "
			  "('Evil' || char(27) || '[2J', 'evil' || char(27) || '[2j')");
	char *before = dump(copies.a);
	struct run_result run;
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b, NULL),
			 1);
	struct strbuf message = { 0 };
	strbuf_printf(&message,
		      "olhar: %s: the film name 'Evil\\x1b[2J' holds a control "
		      "character, which no name may; nothing was merged (put it right "
		      "in that database first)\n",
		      copies.b);
	assert_string_equal(run.err, message.data);
	run_result_free(&run);
	char *after = dump(copies.a);
	assert_string_equal(after, before);
	free(after);
	free(before);
	strbuf_free(&message);
	copies_free(&copies);
}

/* An authored expression from the other database is read as gdl import
 * would read it: a text that is no valid expression is refused and
 * nothing is merged; a valid one comes in as it is. */
static void test_authored_expressions_are_checked(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	execute(copies.b, "INSERT INTO expression (emotion_id, source, gdl, "
			  "updated_at) SELECT id, 'authored', 'Animation = { eyebrows "
			  "= { inner = { { \"l\", \"sideways\", 0.5 } } } }', "
			  "'2026-02-01T00:00:00Z' FROM emotion WHERE name = 'anger'");
	char *before = dump(copies.a);
	struct run_result run;
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b, NULL),
			 1);
	assert_string_equal(run.out, "");
	struct strbuf prefix = { 0 };
	strbuf_printf(&prefix,
		      "olhar: %s: the authored expression of 'anger' is not one gdl "
		      "import would take; nothing was merged: anger:",
		      copies.b);
	if (strncmp(run.err, prefix.data, prefix.length) != 0)
		fail_msg("stderr: %s", run.err);
	assert_non_null(strstr(run.err, "sideways"));
	run_result_free(&run);
	char *after = dump(copies.a);
	assert_string_equal(after, before);
	free(after);
	/* A valid expression is taken. */
	const char *valid = "Animation = {\n  eyebrows = {\n    inner = {\n"
			    "      { \"l\", \"down\", 0.7 },\n    },\n  },\n}\n";
	char sql[512];
	snprintf(sql, sizeof sql,
		 "UPDATE expression SET gdl = '%s' WHERE source = 'authored'", valid);
	execute(copies.b, sql);
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b, NULL),
			 0);
	run_result_free(&run);
	char *stored = rows(copies.a, "SELECT x.gdl FROM expression x JOIN emotion e "
				      "ON e.id = x.emotion_id WHERE e.name = 'anger' "
				      "AND x.source = 'authored'");
	struct strbuf expected = { 0 };
	strbuf_printf(&expected, "%s\n", valid);
	assert_string_equal(stored, expected.data);
	free(stored);
	strbuf_free(&expected);
	free(before);
	strbuf_free(&prefix);
	copies_free(&copies);
}

/* An expression whose inner brows are lowered by amount (a string). */
#define BROWS_DOWN(amount)                                                    \
	"Animation = {\n  eyebrows = {\n    inner = {\n      { \"l\", \"down\", " \
	amount " },\n    },\n  },\n}\n"

/* Puts an authored expression of state, with its text, into db. */
static void put_expression(const char *db, const char *state, const char *gdl)
{
	char sql[512];
	snprintf(sql, sizeof sql,
		 "INSERT INTO expression (emotion_id, source, gdl, updated_at) "
		 "SELECT id, 'authored', '%s', '2026-02-01T00:00:00Z' FROM emotion "
		 "WHERE name = '%s'",
		 gdl, state);
	execute(db, sql);
}

/* --resolve KEY settles the rows of every kind with that key; when rows
 * of two kinds (an expression and a study both called anger) conflict,
 * it is refused and KIND:KEY settles each. */
static void test_resolve_names_the_kind(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	put_expression(copies.a, "anger", BROWS_DOWN("0.7"));
	put_expression(copies.b, "anger", BROWS_DOWN("0.5"));
	for (int side = 0; side < 2; side++) {
		char sql[512];
		snprintf(sql, sizeof sql,
			 "INSERT INTO study (name, fingerprint, source, plan, sessions, "
			 "made_at) VALUES ('anger', printf('%%064d', %d), 'Study = {}', "
			 "'{}', 1, '2026-01-0%dT09:00:00Z')",
			 side, side + 1);
		execute(side ? copies.b : copies.a, sql);
	}
	char *before = dump(copies.a);
	struct run_result run;
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b,
				      "--resolve", "anger=ours", NULL),
			 2);
	struct strbuf message = { 0 };
	strbuf_printf(&message,
		      "olhar: --resolve anger: rows of more than one kind have this "
		      "key; give the kind too, as KIND:KEY (expression:anger, the kind "
		      "as 'olhar db diff %s' lists it); nothing was merged\n",
		      copies.b);
	assert_string_equal(run.err, message.data);
	run_result_free(&run);
	char *after = dump(copies.a);
	assert_string_equal(after, before);
	free(after);
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b,
				      "--resolve", "expression:anger=theirs",
				      "--resolve", "study:anger=ours", NULL),
			 0);
	run_result_free(&run);
	char *stored = rows(copies.a, "SELECT x.gdl FROM expression x JOIN emotion e "
				      "ON e.id = x.emotion_id WHERE e.name = 'anger'");
	assert_string_equal(stored, BROWS_DOWN("0.5") "\n");
	free(stored);
	stored = rows(copies.a, "SELECT substr(fingerprint, 64) FROM study WHERE "
				"name = 'anger'");
	assert_string_equal(stored, "0\n");
	free(stored);
	free(before);
	strbuf_free(&message);
	copies_free(&copies);
}

/* An ELAN document exported before a merge does not undo, with --update,
 * what the merge brought: a merge keeps a version's own time, so the
 * merge record says it came in after the document. */
static void test_update_does_not_undo_a_merge(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *a = path_join(dir, "a.db"), *b = path_join(dir, "b.db");
	char *eaf = path_join(dir, "a.eaf");
	olhar_ok(a, "db", "init", NULL);
	olhar_ok(a, "film", "add", "Up", NULL);
	olhar_ok(a, "annotate", "add", "--film", "Up", "--start", "0:01", "--end", "0:02",
		 "--emotion", "joy", "--character", "Carl", "--annotator", "ana", NULL);
	olhar_ok(a, "annotate", "add", "--film", "Up", "--start", "0:03", "--end", "0:04",
		 "--emotion", "joy", "--character", "Carl", "--annotator", "ana", NULL);
	olhar_ok(a, "db", "backup", b, NULL);
	/* b's edit of 1 comes before a's edit of 2, and so before the
	 * document's state, the latest time of what it holds. */
	olhar_ok(b, "annotate", "edit", "1", "head.pitch=down", NULL);
	struct timespec pause = { 0, 20 * 1000 * 1000 };
	nanosleep(&pause, NULL);
	olhar_ok(a, "annotate", "edit", "2", "head.yaw=left", NULL);
	olhar_ok(a, "annotate", "export", "--format", "eaf", "--film", "Up", "-o", eaf,
		 NULL);
	olhar_ok(a, "db", "merge", b, NULL);
	char *before = rows(a, "SELECT id, head_pitch, head_yaw FROM observation ORDER BY id");
	assert_string_equal(before, "1|down|default\n2|default|left\n");
	struct run_result run;
	assert_int_equal(run_olhar_on(&run, a, NULL, "annotate", "import", eaf, "--film",
				      "Up", "--update", NULL),
			 1);
	assert_non_null(strstr(run.err, "observation 1 (uuid "));
	assert_non_null(strstr(run.err, ") was changed by a db merge after the document's "
					"state ("));
	run_result_free(&run);
	char *after = rows(a, "SELECT id, head_pitch, head_yaw FROM observation ORDER BY id");
	assert_string_equal(after, before);
	free(after);
	free(before);
	free(eaf);
	free(a);
	free(b);
	scratch_remove(dir);
	free(dir);
}

/* Files that are no olhar database, a newer one, and the database itself
 * are refused, the database unchanged; an older one is read as it is. */
static void test_refusals_and_older_schema(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	char *before = dump(copies.a);
	struct strbuf message = { 0 };

	char *text = write_in(copies.dir, "notes.txt", "not a database at all, but text\n");
	strbuf_printf(&message,
		      "olhar: %s: not an olhar database: SQLite cannot read it (file "
		      "is not a database)\n",
		      text);
	merge_refused(copies.a, text, message.data);

	char *foreign = path_join(copies.dir, "foreign.db");
	execute(foreign, "CREATE TABLE invoices (id INTEGER)");
	strbuf_reset(&message);
	strbuf_printf(&message,
		      "olhar: %s: not an olhar database: it holds another program's "
		      "tables (application id 0)\n",
		      foreign);
	merge_refused(copies.a, foreign, message.data);

	char *empty = write_in(copies.dir, "empty.db", "");
	strbuf_reset(&message);
	strbuf_printf(&message, "olhar: %s: not an olhar database: it holds no olhar "
				"schema\n",
		      empty);
	merge_refused(copies.a, empty, message.data);

	char *newer = path_join(copies.dir, "newer.db");
	olhar_ok(copies.b, "db", "backup", newer, NULL);
	execute(newer, "PRAGMA user_version = 99");
	char *version = rows(copies.a, "PRAGMA user_version");
	version[strcspn(version, "\n")] = '\0';
	strbuf_reset(&message);
	strbuf_printf(&message,
		      "olhar: %s: its schema version 99 is newer than this olhar's "
		      "(%s); merge it with a newer olhar\n",
		      newer, version);
	merge_refused(copies.a, newer, message.data);

	char *same = path_join(copies.dir, "same.db");
	assert_int_equal(link(copies.a, same), 0);
	strbuf_reset(&message);
	strbuf_printf(&message,
		      "olhar: %s: is this database itself (%s); give another copy of "
		      "it, such as one made with 'olhar db backup'\n",
		      same, copies.a);
	merge_refused(copies.a, same, message.data);

	char *missing = path_join(copies.dir, "missing.db");
	strbuf_reset(&message);
	strbuf_printf(&message, "olhar: %s: no such database\n", missing);
	merge_refused(copies.a, missing, message.data);

	char *after = dump(copies.a);
	assert_string_equal(after, before);
	free(after);

	/* B as an olhar of the schema before the merge record left it: read
	 * as it is, merged, and not changed. */
	char *older = path_join(copies.dir, "older.db");
	olhar_ok(copies.b, "db", "backup", older, NULL);
	char sql[256];
	snprintf(sql, sizeof sql,
		 "DROP TABLE db_merge_change; DROP TABLE db_merge; PRAGMA "
		 "user_version = %d",
		 atoi(version) - 1);
	execute(older, sql);
	char *older_before = dump(older);
	olhar_ok(copies.a, "db", "merge", older, NULL);
	char *older_after = dump(older);
	assert_string_equal(older_after, older_before);
	char *merged = rows(copies.a, "SELECT count(*) FROM observation WHERE deleted = 0");
	assert_string_equal(merged, "4\n");
	free(merged);
	free(older_before);
	free(older_after);
	free(older);

	strbuf_free(&message);
	free(version);
	free(before);
	free(text);
	free(foreign);
	free(empty);
	free(newer);
	free(same);
	free(missing);
	copies_free(&copies);
}

/* --dry-run lists what the merge would bring and changes nothing; db
 * diff lists both sides' changes. */
static void test_dry_run_and_diff(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	char *u1 = uuid_of(copies.a, 1), *u2 = uuid_of(copies.a, 2);
	char *u5 = uuid_of(copies.a, 5), *ub = uuid_of(copies.b, 5);
	char *before = dump(copies.a);
	struct run_result run;
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b,
				      "--dry-run", "--format", "json", NULL),
			 0);
	struct strbuf expected = { 0 };
	strbuf_printf(&expected,
		      "olhar: would merge %s: observations 1 added, 1 edited, 1 "
		      "deleted, 0 restored; other rows 3; conflicts settled 0 (dry "
		      "run: nothing was changed)\n",
		      copies.b);
	assert_string_equal(run.err, expected.data);
	assert_non_null(strstr(run.out, "\"kind\":\t\"alias\",\n\t\t\"key\":\t\"Contente\","));
	run_result_free(&run);
	char *after = dump(copies.a);
	assert_string_equal(after, before);
	free(after);

	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "diff", copies.b,
				      "--format", "csv", NULL),
			 0);
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "kind,key,side,change,fields,ours,theirs,resolution\n"
		      "alias,Contente,theirs,added,,,joy,\n"
		      "annotator,Bruno,theirs,added,,,,\n"
		      "observation,%s,ours,edited,head.yaw,,,\n"
		      "observation,%s,theirs,edited,eyes.pupil,,,\n"
		      "observation,%s,theirs,deleted,,,,\n"
		      "observation,%s,theirs,added,,,,\n"
		      "observation,%s,ours,added,,,,\n"
		      "session,pilot/2,theirs,added,,,,\n"
		      "session,pilot/1,ours,added,,,,\n",
		      u1, u1, u2, ub, u5);
	assert_string_equal(run.out, expected.data);
	assert_string_equal(run.err, "");
	run_result_free(&run);
	after = dump(copies.a);
	assert_string_equal(after, before);
	free(after);

	/* A --resolve that names no conflict is a usage error. */
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b,
				      "--resolve", "nothing=ours", NULL),
			 2);
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "olhar: --resolve nothing: no conflict has this key; 'olhar db "
		      "diff %s' lists the conflicts\n",
		      copies.b);
	assert_string_equal(run.err, expected.data);
	run_result_free(&run);
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.b,
				      "--resolve", "nothing", NULL),
			 2);
	assert_string_equal(run.err,
			    "olhar: --resolve nothing: give KEY=ours or KEY=theirs, the "
			    "KEY as 'olhar db diff' lists it\n");
	run_result_free(&run);
	after = dump(copies.a);
	assert_string_equal(after, before);
	free(after);

	strbuf_free(&expected);
	free(before);
	free(u1);
	free(u2);
	free(u5);
	free(ub);
	copies_free(&copies);
}

/* Compiled expressions are not merged: a merge that brings observations
 * makes them stale, and says so. */
static void test_compiled_expressions_become_stale(void **state)
{
	(void)state;
	struct copies copies;
	copies.dir = scratch_dir();
	copies.a = path_join(copies.dir, "a.db");
	copies.b = path_join(copies.dir, "b.db");
	copies.c = path_join(copies.dir, "c.db");
	olhar_ok(NULL, "--db", copies.a, "db", "init", NULL);
	table_6_2_add(copies.a, true);
	olhar_ok(copies.a, "compile", NULL);
	char *compiled = rows(copies.a, "SELECT count(*) FROM expression WHERE source = "
					"'compiled'");
	olhar_ok(copies.a, "db", "backup", copies.b, NULL);
	olhar_ok(copies.b, "annotate", "edit", "1", "eyes.pupil=dilated", NULL);
	char *out = NULL, *err = NULL;
	out = olhar_output_and_errors(copies.a, &err, "db", "merge", copies.b, NULL);
	compiled[strcspn(compiled, "\n")] = '\0';
	struct strbuf expected = { 0 };
	strbuf_printf(&expected,
		      "olhar: compiled expressions stale now: %s; 'olhar compile' "
		      "redoes them\n",
		      compiled);
	assert_non_null(strstr(err, expected.data));
	strbuf_free(&expected);
	free(out);
	free(err);
	/* The compiled rows stay as they were: not merged. */
	char *still = rows(copies.a, "SELECT count(*) FROM expression WHERE source = "
				     "'compiled'");
	still[strcspn(still, "\n")] = '\0';
	assert_string_equal(still, compiled);
	free(still);
	free(compiled);
	copies_free(&copies);
}

/* Films merge three ways too: a rename on one side and an edit of another
 * field on the other both apply, the rename's observations stay one
 * film's; the same field edited on both sides is a conflict keyed by the
 * title. */
static void test_films_merge_three_ways(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	olhar_ok(copies.b, "film", "edit", "Ice Age", "--title", "Ice Age (2002)", NULL);
	olhar_ok(copies.a, "film", "edit", "Ice Age", "--studio", "Blue Sky", NULL);
	olhar_ok(copies.a, "db", "merge", copies.b, NULL);
	char *films = rows(copies.a, "SELECT title, year, studio, deleted FROM film "
				     "ORDER BY id");
	assert_string_equal(films, "Ice Age (2002)|2002|Blue Sky|0\n");
	free(films);
	char *scenes = rows(copies.a, "SELECT count(DISTINCT film_id) FROM scene");
	assert_string_equal(scenes, "1\n");
	free(scenes);

	olhar_ok(copies.a, "film", "edit", "Ice Age (2002)", "--year", "2003", NULL);
	olhar_ok(copies.c, "film", "edit", "Ice Age", "--year", "2001", NULL);
	struct run_result run;
	assert_int_equal(run_olhar_on(&run, copies.a, NULL, "db", "merge", copies.c,
				      "--format", "csv", "--prefer", "theirs",
				      "--resolve", "Ice Age (2002)=ours", NULL),
			 0);
	char *conflict = strstr(run.out, "film,Ice Age (2002),both,conflict,year,2003 (");
	assert_non_null(conflict);
	assert_non_null(strstr(conflict, "),2001 ("));
	assert_non_null(strstr(conflict, "),ours\n"));
	run_result_free(&run);
	films = rows(copies.a, "SELECT title, year, studio FROM film WHERE title LIKE "
			       "'Ice%'");
	assert_string_equal(films, "Ice Age (2002)|2003|Blue Sky\n");
	free(films);
	copies_free(&copies);
}

/* Films match through their aliases too: another lab's film titled as
 * an alias of one here is that film, and so is one whose alias there is
 * a title here; its observations join the film's, and no film is added. */
static void test_films_match_by_alias(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *ours = path_join(dir, "ours.db"), *theirs = path_join(dir, "theirs.db");
	olhar_ok(NULL, "--db", ours, "db", "init", NULL);
	olhar_ok(ours, "film", "add", "Inside Out", "--year", "2015", NULL);
	olhar_ok(ours, "film", "alias", "Divertida Mente", "Inside Out", NULL);
	olhar_ok(ours, "annotate", "add", "--film", "Inside Out", "--character",
		 "Joy", "--annotator", "Ana", "--start", "1:00", "--end", "1:04",
		 "--emotion", "joy", NULL);
	olhar_ok(NULL, "--db", theirs, "db", "init", NULL);
	olhar_ok(theirs, "film", "add", "Divertida Mente", "--year", "2015", NULL);
	olhar_ok(theirs, "annotate", "add", "--film", "Divertida Mente",
		 "--character", "Joy", "--annotator", "Bia", "--start", "2:00",
		 "--end", "2:04", "--emotion", "joy", NULL);
	olhar_ok(ours, "db", "merge", theirs, NULL);
	char *films = rows(ours, "SELECT title FROM film ORDER BY id");
	assert_string_equal(films, "Inside Out\n");
	free(films);
	char *observations = rows(ours, "SELECT f.title, s.start_ms FROM observation o "
					"JOIN scene s ON s.id = o.scene_id JOIN film f ON "
					"f.id = s.film_id ORDER BY s.start_ms");
	assert_string_equal(observations, "Inside Out|60000\nInside Out|120000\n");
	free(observations);

	/* The other way round: their film's alias is our title. */
	char *second = path_join(dir, "second.db");
	olhar_ok(NULL, "--db", second, "db", "init", NULL);
	olhar_ok(second, "film", "add", "Divertida Mente", "--year", "2015", NULL);
	olhar_ok(second, "db", "merge", ours, NULL);
	films = rows(second, "SELECT title FROM film WHERE merged_into IS NULL");
	assert_string_equal(films, "Divertida Mente\n");
	free(films);
	char *count = rows(second, "SELECT count(*), count(DISTINCT s.film_id) FROM "
				   "observation o JOIN scene s ON s.id = o.scene_id");
	assert_string_equal(count, "2|1\n");
	free(count);
	free(second);
	free(ours);
	free(theirs);
	scratch_remove(dir);
	free(dir);
}

/* The library call that db merge runs: what it reports and counts, and a
 * dry run that changes nothing. */
static void count_items(const struct db_merge_item *item, void *data)
{
	int *counts = data;
	counts[0]++;
	if (strcmp(item->change, "conflict") == 0)
		counts[1]++;
}

static void test_db_merge_counts(void **state)
{
	(void)state;
	struct copies copies;
	make_copies(&copies);
	struct db *db;
	struct olhar_error err = { 0 };
	assert_int_equal(db_open(copies.a, false, false, &db, &err), OLHAR_OK);
	int counts[2] = { 0, 0 };
	struct db_merge_options options = { 0 };
	options.dry_run = true;
	options.visit = count_items;
	options.data = counts;
	struct db_merge_result result;
	assert_int_equal(db_merge(db, copies.c, &options, &result, &err), OLHAR_INVALID);
	assert_int_equal(result.added, 1);
	assert_int_equal(result.restored, 1);
	assert_int_equal(result.conflicts, 1);
	assert_int_equal(result.unresolved, 1);
	/* Carla, Up, Up/Carl, the conflict, the restoration, the new
	 * observation, the alias and sessions 2 and 3. */
	assert_int_equal(counts[0], 9);
	assert_int_equal(counts[1], 1);
	error_clear(&err);
	options.prefer = DB_MERGE_PREFER_NEWER;
	counts[0] = counts[1] = 0;
	assert_int_equal(db_merge(db, copies.c, &options, &result, &err), OLHAR_OK);
	assert_int_equal(result.unresolved, 0);
	assert_int_equal(result.updated, 1);
	int64_t stale = -1;
	assert_int_equal(db_compiled_stale(db, &stale, &err), OLHAR_OK);
	assert_int_equal(stale, 0);
	db_close(db);
	/* The dry runs changed nothing. */
	char *merges = rows(copies.a, "SELECT count(*) FROM db_merge");
	assert_string_equal(merges, "0\n");
	free(merges);
	copies_free(&copies);
}

/* A database of schema version 1 and of version 4 (before names were
 * folded; films without history) is read as it is: every observation,
 * state, alias and name of it comes in, the file stays as it was. */
static void test_merge_from_first_schemas(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *source = source_path(".");
	const int versions[] = { 1, 4 };
	for (size_t v = 0; v < 2; v++) {
		char name[32];
		snprintf(name, sizeof name, "old-%d.db", versions[v]);
		char *old = path_join(dir, name), *lab = path_join(dir, "lab.db");
		assert_int_equal(shell(NULL, "rm -f '%s'* && sh '%s/tests/fixtures/old/make.sh' "
					     "'%s' %d '%s' '%s/tests/fixtures/old/history.sql'",
				       lab, source, source, versions[v], old, source),
				 0);
		olhar_ok(NULL, "--db", lab, "db", "init", NULL);
		char *before = dump(old);
		olhar_ok(lab, "db", "merge", old, NULL);
		char *after = dump(old);
		assert_string_equal(after, before);
		const char *sql = "SELECT o.uuid, f.title, c.name, a.name, e.name, "
				  "o.intensity, o.notes, o.deleted, o.updated_at, "
				  "(SELECT count(*) FROM observation_history h WHERE "
				  "h.observation_id = o.id) FROM observation o JOIN scene s "
				  "ON s.id = o.scene_id JOIN film f ON f.id = s.film_id "
				  "JOIN character c ON c.id = s.character_id JOIN "
				  "annotator a ON a.id = o.annotator_id JOIN emotion e ON "
				  "e.id = o.emotion_id ORDER BY o.uuid";
		char *theirs = rows(old, sql), *ours = rows(lab, sql);
		assert_string_equal(ours, theirs);
		assert_true(strlen(ours) > 0);
		char *alias = rows(lab, "SELECT e.name FROM emotion_alias a JOIN emotion e "
					"ON e.id = a.emotion_id WHERE a.folded = 'espanto'");
		assert_string_equal(alias, "awe\n");
		char *version = rows(old, "PRAGMA user_version");
		char expected[16];
		snprintf(expected, sizeof expected, "%d\n", versions[v]);
		assert_string_equal(version, expected);
		/* And again: nothing more. */
		char *once = dump(lab);
		olhar_ok(lab, "db", "merge", old, NULL);
		char *twice = dump(lab);
		assert_string_equal(twice, once);
		free(once);
		free(twice);
		free(version);
		free(alias);
		free(theirs);
		free(ours);
		free(before);
		free(after);
		free(old);
		free(lab);
	}
	free(source);
	scratch_remove(dir);
	free(dir);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_three_copies_merge),
		cmocka_unit_test(test_merging_twice_changes_nothing),
		cmocka_unit_test(test_merge_is_symmetric),
		cmocka_unit_test(test_merge_killed_at_every_write),
		cmocka_unit_test(test_refusals_and_older_schema),
		cmocka_unit_test(test_names_with_control_characters_are_refused),
		cmocka_unit_test(test_authored_expressions_are_checked),
		cmocka_unit_test(test_resolve_names_the_kind),
		cmocka_unit_test(test_update_does_not_undo_a_merge),
		cmocka_unit_test(test_dry_run_and_diff),
		cmocka_unit_test(test_compiled_expressions_become_stale),
		cmocka_unit_test(test_films_merge_three_ways),
		cmocka_unit_test(test_films_match_by_alias),
		cmocka_unit_test(test_db_merge_counts),
		cmocka_unit_test(test_merge_from_first_schemas),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
