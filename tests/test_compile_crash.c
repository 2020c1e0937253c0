/*
 * compile --out-dir killed at every step (docs/compile.md, "Crash
 * safety"): strace's fault injection sends SIGKILL at the Nth rename,
 * write or sync of a compile, for every N the run makes. After each kill
 * the database holds the old compiled rows or the new ones, never a mix;
 * the next compile, gdl export or coverage finishes or undoes the
 * interrupted write, saying so; then no temporary is left and every file
 * in the folder is the database's compiled text. Also: a run that is
 * still writing is left alone, and a write that fails (a full disk)
 * leaves the database and the folder as they were.
 */
/* flock(2) for the lock a running compile holds. */
#define _DEFAULT_SOURCE

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/base.h"
#include "tests/harness.h"

/* The pristine state every kill starts from: a database compiled once
 * into gdl/, with new observations that change every state's text. */
struct fixture {
	char *dir;
	char *pristine;   /* dir/pristine: olhar.db and gdl/ */
	char *work;       /* dir/work: a fresh copy for each run */
	char *db;         /* dir/work/olhar.db */
	char *out;        /* dir/work/gdl */
	char *old_rows;   /* the compiled rows before and after the compile */
	char *new_rows;
};

/* The compiled rows of db, "NAME\nTEXT" each, in name order (a new
 * string the caller frees). */
static char *compiled_rows(const char *db)
{
	sqlite3 *handle;
	assert_int_equal(sqlite3_open_v2(db, &handle, SQLITE_OPEN_READONLY, NULL),
			 SQLITE_OK);
	sqlite3_stmt *statement;
	assert_int_equal(sqlite3_prepare_v2(handle,
					    "SELECT e.name, x.gdl FROM expression x "
					    "JOIN emotion e ON e.id = x.emotion_id "
					    "WHERE x.source = 'compiled' ORDER BY e.name",
					    -1, &statement, NULL),
			 SQLITE_OK);
	struct strbuf rows = {0};
	while (sqlite3_step(statement) == SQLITE_ROW)
		strbuf_printf(&rows, "%s\n%s", sqlite3_column_text(statement, 0),
			      sqlite3_column_text(statement, 1));
	sqlite3_finalize(statement);
	sqlite3_close(handle);
	return strbuf_take(&rows);
}

/* The rows of the compile journal. */
static long journal_rows(const char *db)
{
	sqlite3 *handle;
	assert_int_equal(sqlite3_open_v2(db, &handle, SQLITE_OPEN_READONLY, NULL),
			 SQLITE_OK);
	sqlite3_stmt *statement;
	assert_int_equal(sqlite3_prepare_v2(handle,
					    "SELECT count(*) FROM compile_journal", -1,
					    &statement, NULL),
			 SQLITE_OK);
	assert_int_equal(sqlite3_step(statement), SQLITE_ROW);
	long count = (long)sqlite3_column_int64(statement, 0);
	sqlite3_finalize(statement);
	sqlite3_close(handle);
	return count;
}

/* The files of folder as the rows compiled_rows gives: "NAME\nTEXT" for
 * each NAME.gdl in name order; any other name (a temporary) is listed as
 * "stray NAME\n". */
static char *folder_rows(const char *folder)
{
	char *listing = NULL;
	assert_int_equal(shell(&listing, "ls '%s'", folder), 0);
	struct strbuf rows = {0};
	char *line = listing;
	while (*line) {
		char *end = strchr(line, '\n');
		*end = '\0';
		size_t length = strlen(line);
		if (length > 4 && strcmp(line + length - 4, ".gdl") == 0) {
			char *path = path_join(folder, line);
			char *text = file_read(path);
			strbuf_printf(&rows, "%.*s\n%s", (int)(length - 4), line, text);
			free(text);
			free(path);
		} else {
			strbuf_printf(&rows, "stray %s\n", line);
		}
		line = end + 1;
	}
	free(listing);
	return strbuf_take(&rows);
}

/* The number of temporaries (NAME.tmp-*) under dir. */
static long temporaries_under(const char *dir)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "find '%s' -name '*.tmp-*' | wc -l", dir), 0);
	long count = strtol(out, NULL, 10);
	free(out);
	return count;
}

/* Puts a fresh copy of the pristine database and folder in work/. */
static void reset_work(const struct fixture *fixture)
{
	assert_int_equal(shell(NULL, "rm -rf '%s' && cp -a '%s' '%s'", fixture->work,
			       fixture->pristine, fixture->work),
			 0);
}

/* True when strace can trace here (it is installed and ptrace is
 * allowed). */
static bool strace_works(void)
{
	return shell(NULL, "strace -f -qq -o /dev/null true >/dev/null 2>&1") == 0;
}

static int setup(void **state)
{
	struct fixture *fixture = xcalloc(1, sizeof *fixture);
	fixture->dir = scratch_dir();
	fixture->pristine = path_join(fixture->dir, "pristine");
	fixture->work = path_join(fixture->dir, "work");
	fixture->db = path_join(fixture->work, "olhar.db");
	fixture->out = path_join(fixture->work, "gdl");
	assert_int_equal(mkdir(fixture->work, 0755), 0);
	olhar_ok(fixture->db, "db", "init", NULL);
	table_6_2_add(fixture->db, true);
	olhar_ok(fixture->db, "compile", "--out-dir", fixture->out, NULL);
	fixture->old_rows = compiled_rows(fixture->db);
	static const char *const states[] = { "anger", "arrogance", "fears-confirmed",
					      "shame" };
	for (int i = 0; i < 4; i++) {
		const char *argv[] = { "--db", fixture->db, "annotate", "add", "--film",
				       "Ice Age", "--start", "00:20:00", "--end",
				       "00:20:01", "--emotion", states[i], "--annotator",
				       "zoe", "eyes.frequency=fast", NULL };
		struct run_result run;
		assert_int_equal(run_olhar_argv(&run, NULL, argv), 0);
		run_result_free(&run);
	}
	assert_int_equal(rename(fixture->work, fixture->pristine), 0);
	/* What the compile gives when nothing stops it. */
	reset_work(fixture);
	olhar_ok(fixture->db, "compile", "--out-dir", fixture->out, NULL);
	fixture->new_rows = compiled_rows(fixture->db);
	assert_string_not_equal(fixture->old_rows, fixture->new_rows);
	*state = fixture;
	return 0;
}

static int teardown(void **state)
{
	struct fixture *fixture = *state;
	scratch_remove(fixture->dir);
	free(fixture->dir);
	free(fixture->pristine);
	free(fixture->work);
	free(fixture->db);
	free(fixture->out);
	free(fixture->old_rows);
	free(fixture->new_rows);
	free(fixture);
	return 0;
}

/* What runs olhar under strace: LeakSanitizer cannot check a traced
 * program (it traces the program itself), so a sanitized build leaves
 * leaks to the runs that are not traced. */
#define TRACED "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" strace"

/* Runs the compile with SIGKILL injected at the nth call of the
 * syscalls; returns the shell's status (137 when killed, 0 when the run
 * made fewer than n such calls). */
static int compile_killed_at(const struct fixture *fixture, const char *syscalls,
			     int n)
{
	return shell(NULL,
		     TRACED " -f -qq -o /dev/null -e trace=%s -e "
		     "inject=%s:signal=SIGKILL:when=%d '%s' --db '%s' compile "
		     "--out-dir '%s' >/dev/null 2>&1",
		     syscalls, syscalls, n, olhar_binary(), fixture->db, fixture->out);
}

/* The three commands that find an interrupted compile, in turn. */
static void recover_with(const struct fixture *fixture, int which,
			 struct run_result *run)
{
	char *other = path_join(fixture->work, "exported");
	const char *compile[] = { "--db", fixture->db, "compile", "--out-dir",
				  fixture->out, NULL };
	const char *export[] = { "--db", fixture->db, "gdl", "export", "--out-dir",
				 other, NULL };
	const char *coverage[] = { "--db", fixture->db, "coverage", NULL };
	const char *const *argv = which == 0 ? compile : which == 1 ? export : coverage;
	run_olhar_argv(run, NULL, argv);
	free(other);
}

/*
 * Kills the compile at every call of syscalls in turn and checks each
 * outcome; returns how many kills there were.
 */
static int kill_at_every(const struct fixture *fixture, const char *syscalls)
{
	int n;
	for (n = 1;; n++) {
		reset_work(fixture);
		int status = compile_killed_at(fixture, syscalls, n);
		if (status == 0)
			break;
		if (status != 128 + 9)
			fail_msg("%s %d: the compile ended with %d, not SIGKILL", syscalls,
				 n, status);
		/* The database is old or new, never a mix. */
		char *rows = compiled_rows(fixture->db);
		bool old = strcmp(rows, fixture->old_rows) == 0;
		if (!old && strcmp(rows, fixture->new_rows) != 0)
			fail_msg("%s %d: the compiled rows are neither the old nor the "
				 "new ones", syscalls, n);
		long temporaries = temporaries_under(fixture->work);
		struct run_result run;
		recover_with(fixture, n % 3, &run);
		if (run.status != 0)
			fail_msg("%s %d: recovery failed (%d): %s", syscalls, n,
				 run.status, run.err);
		/* Recovery says what it did exactly when there was something
		 * to do: the temporaries the kill left. */
		char expected[256];
		if (temporaries == 0)
			snprintf(expected, sizeof expected, "interrupted");
		else if (old)
			snprintf(expected, sizeof expected,
				 "olhar: undid an interrupted compile into %s: removed "
				 "%ld temporary file%s; the database and the folder are "
				 "as they were before it\n",
				 fixture->out, temporaries, temporaries == 1 ? "" : "s");
		else
			snprintf(expected, sizeof expected,
				 "olhar: finished an interrupted compile into %s: put %ld "
				 "file%s in place, so the folder matches the database\n",
				 fixture->out, temporaries, temporaries == 1 ? "" : "s");
		bool said = strstr(run.err, expected) != NULL;
		if (temporaries == 0 ? said : !said)
			fail_msg("%s %d: recovery said '%s', expected '%s'", syscalls, n,
				 run.err, temporaries == 0 ? "nothing" : expected);
		run_result_free(&run);
		/* Then nothing is left over and the folder is the database. */
		assert_int_equal(temporaries_under(fixture->work), 0);
		assert_int_equal(journal_rows(fixture->db), 0);
		char *now = compiled_rows(fixture->db);
		char *files = folder_rows(fixture->out);
		if (strcmp(now, files) != 0)
			fail_msg("%s %d: the folder disagrees with the database",
				 syscalls, n);
		free(files);
		free(now);
		free(rows);
	}
	print_message("compile killed at each of its %d calls of %s\n", n - 1, syscalls);
	return n - 1;
}

static void test_killed_at_every_rename(void **state)
{
	if (!strace_works())
		skip(); /* needs strace and ptrace: mk/deps.sh installs strace */
	/* One rename for each of the four files. */
	assert_int_equal(kill_at_every(*state, "?rename,?renameat,?renameat2"), 4);
}

static void test_killed_at_every_write(void **state)
{
	if (!strace_works())
		skip();
	/* SQLite's journal and pages, the temporaries, the report. */
	assert_true(kill_at_every(*state, "write,pwrite64,writev,pwritev") > 20);
}

static void test_killed_at_every_sync(void **state)
{
	if (!strace_works())
		skip();
	assert_true(kill_at_every(*state, "fsync,fdatasync") >= 8);
}

/* A compile still writing its folder (it holds the folder's lock) is not
 * disturbed by a coverage that finds its journal; once it is gone, the
 * next coverage finishes its work. */
static void test_a_running_compile_is_left_alone(void **state)
{
	if (!strace_works())
		skip();
	struct fixture *fixture = *state;
	reset_work(fixture);
	assert_int_equal(compile_killed_at(fixture, "?rename,?renameat,?renameat2", 2), 128 + 9);
	assert_int_equal(temporaries_under(fixture->work), 3);
	int folder = open(fixture->out, O_RDONLY | O_DIRECTORY);
	assert_true(folder >= 0);
	assert_int_equal(flock(folder, LOCK_EX), 0);
	struct run_result run;
	recover_with(fixture, 2, &run);
	assert_int_equal(run.status, 0);
	assert_null(strstr(run.err, "interrupted"));
	run_result_free(&run);
	assert_int_equal(temporaries_under(fixture->work), 3);
	assert_int_equal(journal_rows(fixture->db), 4);
	close(folder);
	recover_with(fixture, 2, &run);
	assert_int_equal(run.status, 0);
	assert_non_null(strstr(run.err, "put 3 files in place"));
	run_result_free(&run);
	assert_int_equal(temporaries_under(fixture->work), 0);
}

/* A disk that fills up while the temporaries are written: the compile
 * fails with exit 3 and leaves the database and the folder as they were,
 * with no temporary and no journal row. */
static void test_a_full_disk_changes_nothing(void **state)
{
	if (!strace_works())
		skip();
	struct fixture *fixture = *state;
	reset_work(fixture);
	char *before = folder_rows(fixture->out);
	char *err = NULL;
	/* olhar's own write(2) calls write the temporaries (SQLite uses
	 * pwrite64): the second one fails. */
	int status = shell(&err,
			   TRACED " -f -qq -o /dev/null -e trace=write -e "
			   "inject=write:error=ENOSPC:when=2 '%s' --db '%s' compile "
			   "--out-dir '%s' 2>&1 >/dev/null",
			   olhar_binary(), fixture->db, fixture->out);
	assert_int_equal(status, 3);
	char expected[512];
	snprintf(expected, sizeof expected,
		 "olhar: %s/arrogance.gdl: write failed: No space left on device; the "
		 "database and the files in %s were left as they were\n",
		 fixture->out, fixture->out);
	assert_string_equal(err, expected);
	free(err);
	char *rows = compiled_rows(fixture->db);
	assert_string_equal(rows, fixture->old_rows);
	free(rows);
	char *after = folder_rows(fixture->out);
	assert_string_equal(after, before);
	assert_int_equal(journal_rows(fixture->db), 0);
	free(before);
	free(after);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_killed_at_every_rename),
		cmocka_unit_test(test_killed_at_every_write),
		cmocka_unit_test(test_killed_at_every_sync),
		cmocka_unit_test(test_a_running_compile_is_left_alone),
		cmocka_unit_test(test_a_full_disk_changes_nothing),
	};
	return cmocka_run_group_tests_name("compile killed part-way", tests, setup,
					   teardown);
}
