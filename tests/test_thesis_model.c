/*
 * The thesis' model stays reproducible to the byte: the SHA-256 of the FAP
 * file, the events file and the trace's original columns that `olhar
 * generate` wrote for the shipped examples (the storyboards of examples/storyboards, the
 * demo's storyboard against the demo's database, a storyboard of every
 * behaviour), at several seeds and at 25, 30 and 50 fps, as they were
 * recorded before any other model existed, played now with --model
 * thesis. A change to the generator that moves one byte of these fails
 * here.
 *
 * OLHAR_RECORD=1 prints the figures of the current build instead of
 * failing, to record them after a deliberate change to the thesis model.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/base.h"
#include "tests/harness.h"

/* A storyboard of every behaviour and a state of examples/gdl. */
static const char every_behaviour[] =
	EVERY_BEHAVIOUR_STORYBOARD_LINES
	"  { \"distress\", 0.9, 400 },\n"
	"}\n";

/* Where a case's states come from. */
enum source {
	SOURCE_EXAMPLES, /* --gdl-dir examples/gdl, no database */
	SOURCE_ALIASES,  /* --gdl-dir examples/gdl, a new database's aliases */
	SOURCE_DEMO,     /* the demo's database: compiled from the examples */
};

/* One recorded run and its digests. */
struct recorded_run {
	const char *storyboard; /* under examples/storyboards/, or "every" */
	enum source source;
	const char *fps, *seed, *blink_jitter; /* jitter NULL: none */
	const char *fap_sha256, *events_sha256, *trace_sha256;
};

static const struct recorded_run recorded[] = {
#include "tests/thesis_digests.h"
};

/* The columns the trace and the events gained after the recording,
 * NULL-terminated; the digests cover the others, in their order. */
static const char *const later_trace_columns[] = { "target", "look_x_deg",
						   "look_y_deg", NULL };
static const char *const later_events_columns[] = { "kind", NULL };

/* True when name is one of later_columns. */
static bool is_later_column(const char *const *later_columns, const char *name,
			    size_t length)
{
	for (size_t i = 0; later_columns[i]; i++)
		if (strlen(later_columns[i]) == length &&
		    strncmp(later_columns[i], name, length) == 0)
			return true;
	return false;
}

/* Writes the file at path back without later_columns (the examples'
 * fields hold no comma or quote, so a field ends at a comma). */
static void drop_later_columns(const char *path,
			       const char *const *later_columns)
{
	char *text = file_read(path);
	assert_non_null(text);
	bool drop[64] = { false };
	struct strbuf kept = { 0 };
	bool header = true;
	for (char *line = text; *line;) {
		char *end = strchr(line, '\n');
		assert_non_null(end);
		int column = 0;
		bool first = true;
		for (char *field = line; field <= end; column++) {
			char *stop = memchr(field, ',', (size_t)(end - field));
			if (stop == NULL)
				stop = end;
			assert_true(column < 64);
			if (header)
				drop[column] = is_later_column(later_columns, field,
							       (size_t)(stop - field));
			if (!drop[column]) {
				if (!first)
					strbuf_append(&kept, ",");
				strbuf_append_bytes(&kept, field,
						    (size_t)(stop - field));
				first = false;
			}
			field = stop + 1;
		}
		strbuf_append(&kept, "\n");
		header = false;
		line = end + 1;
	}
	file_write(path, kept.data ? kept.data : "");
	strbuf_free(&kept);
	free(text);
}

/* The SHA-256 of a file, as sha256sum prints it (caller frees). */
static char *sha256_of(const char *path)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sha256sum '%s'", path), 0);
	assert_true(strlen(out) >= 64);
	out[64] = '\0';
	return out;
}

/* Makes the demo's database in dir as examples/demo.sh does: four films,
 * the observations, compiled; returns its path (caller frees). */
static char *demo_database(const char *dir)
{
	char *db = path_join(dir, "demo.db");
	char *observations = source_path("examples/observations.csv");
	char *compiled = path_join(dir, "compiled");
	const char *films[4][4] = {
		{ "The Incredibles", "2004", "Pixar", "cartoon-human" },
		{ "Final Fantasy: The Spirits Within", "2001",
		  "Chris Lee Productions", "realistic-human" },
		{ "Ice Age", "2002", "Blue Sky", "cartoon-nonhuman" },
		{ "Ice Age: The Meltdown", "2006", "Blue Sky", "cartoon-nonhuman" },
	};
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "db", "init", NULL), 0);
	run_result_free(&result);
	for (int i = 0; i < 4; i++) {
		assert_int_equal(run_olhar(&result, NULL, "--db", db, "film", "add",
					   films[i][0], "--year", films[i][1],
					   "--studio", films[i][2], "--style",
					   films[i][3], NULL),
				 0);
		run_result_free(&result);
	}
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate",
				   "import", observations, NULL),
			 0);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "compile", "--behaviour", "seed",
				   "--out-dir", compiled, NULL),
			 0);
	run_result_free(&result);
	free(observations);
	free(compiled);
	return db;
}

/* Runs one recorded case in dir; fills the three digests (caller frees). */
static void run_case(const char *dir, const struct recorded_run *run,
		     const char *demo_db, char *digests[3])
{
	char *gdl_dir = source_path("examples/gdl");
	char *storyboard;
	if (strcmp(run->storyboard, "every") == 0) {
		storyboard = path_join(dir, "every.gdl");
		file_write(storyboard, every_behaviour);
	} else {
		struct strbuf relative = { 0 };
		strbuf_printf(&relative, "examples/storyboards/%s.gdl",
			      run->storyboard);
		storyboard = source_path(relative.data);
		strbuf_free(&relative);
	}
	char *aliases = path_join(dir, "aliases.db");
	char *none = path_join(dir, "none.db");
	char *fap = path_join(dir, "out.fap");
	char *events = path_join(dir, "events.csv");
	char *trace = path_join(dir, "trace.csv");
	const char *db = run->source == SOURCE_DEMO      ? demo_db
			 : run->source == SOURCE_ALIASES ? aliases
							 : none;
	struct run_result result;
	if (run->source == SOURCE_ALIASES && !file_exists(aliases)) {
		assert_int_equal(run_olhar(&result, NULL, "--db", aliases, "db",
					   "init", NULL),
				 0);
		run_result_free(&result);
	}
	const char *argv[24];
	int count = 0;
	argv[count++] = "--db";
	argv[count++] = db;
	argv[count++] = "generate";
	argv[count++] = storyboard;
	if (run->source != SOURCE_DEMO) {
		argv[count++] = "--gdl-dir";
		argv[count++] = gdl_dir;
	}
	argv[count++] = "--model";
	argv[count++] = "thesis";
	argv[count++] = "--fps";
	argv[count++] = run->fps;
	argv[count++] = "--seed";
	argv[count++] = run->seed;
	if (run->blink_jitter) {
		argv[count++] = "--blink-jitter";
		argv[count++] = run->blink_jitter;
	}
	argv[count++] = "-o";
	argv[count++] = fap;
	argv[count++] = "--events";
	argv[count++] = events;
	argv[count++] = "--trace";
	argv[count++] = trace;
	argv[count] = NULL;
	if (run_olhar_argv(&result, NULL, argv) != 0)
		fail_msg("%s seed %s fps %s: status %d: %s", run->storyboard,
			 run->seed, run->fps, result.status, result.err);
	run_result_free(&result);
	drop_later_columns(trace, later_trace_columns);
	drop_later_columns(events, later_events_columns);
	digests[0] = sha256_of(fap);
	digests[1] = sha256_of(events);
	digests[2] = sha256_of(trace);
	free(gdl_dir);
	free(storyboard);
	free(aliases);
	free(none);
	free(fap);
	free(events);
	free(trace);
}

static void test_thesis_model_reproduces_the_recorded_bytes(void **state)
{
	const char *dir = *state;
	bool record = getenv("OLHAR_RECORD") != NULL;
	char *demo_db = demo_database(dir);
	int wrong = 0;
	for (size_t i = 0; i < sizeof recorded / sizeof recorded[0]; i++) {
		const struct recorded_run *run = &recorded[i];
		char *digests[3];
		run_case(dir, run, demo_db, digests);
		const char *expected[3] = { run->fap_sha256, run->events_sha256,
					    run->trace_sha256 };
		static const char *const what[3] = { "FAP", "events", "trace" };
		if (record) {
			printf("\t{ \"%s\", %s, \"%s\", \"%s\", %s%s%s,\n"
			       "\t  \"%s\",\n\t  \"%s\",\n\t  \"%s\" },\n",
			       run->storyboard,
			       run->source == SOURCE_DEMO      ? "SOURCE_DEMO"
			       : run->source == SOURCE_ALIASES ? "SOURCE_ALIASES"
							       : "SOURCE_EXAMPLES",
			       run->fps, run->seed, run->blink_jitter ? "\"" : "",
			       run->blink_jitter ? run->blink_jitter : "NULL",
			       run->blink_jitter ? "\"" : "", digests[0],
			       digests[1], digests[2]);
		}
		for (int k = 0; k < 3; k++) {
			if (!record && strcmp(digests[k], expected[k]) != 0) {
				print_error("%s seed %s fps %s: %s sha256 %s, "
					    "recorded %s\n",
					    run->storyboard, run->seed, run->fps,
					    what[k], digests[k], expected[k]);
				wrong++;
			}
			free(digests[k]);
		}
	}
	free(demo_db);
	if (wrong)
		fail_msg("%d digests differ from the recorded thesis model", wrong);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(
			test_thesis_model_reproduces_the_recorded_bytes,
			scratch_setup, scratch_teardown),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
