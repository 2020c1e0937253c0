/*
 * olhar generate and olhar model check, end to end: resolving state names
 * (--gdl-dir, then authored, then compiled expressions; aliases), the
 * compiled examples, the trace and events files, reproducibility, output
 * rate independence, and every kind of bad input: each with its message,
 * its exit status, and no output file left behind.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "db/db.h"
#include "generate/generate.h"
#include "tests/harness.h"
#include "tests/test_fap_reader.h"

/* ---- helpers ---- */

/* Runs olhar with the NULL-terminated arguments; checks the status and
 * that stderr holds `message` (when not NULL). */
static void expect(int status, const char *message, const char *const *arguments)
{
	struct run_result result;
	run_olhar_argv(&result, NULL, arguments);
	if (result.status != status)
		fail_msg("status %d, expected %d; stderr: %s", result.status, status,
			 result.err);
	if (message && strstr(result.err, message) == NULL)
		fail_msg("stderr '%s' does not say '%s'", result.err, message);
	run_result_free(&result);
}

/* Creates a database at dir/olhar.db; returns its path. */
static char *new_database(const char *dir)
{
	char *db = path_join(dir, "olhar.db");
	const char *arguments[] = { "--db", db, "db", "init", NULL };
	expect(0, NULL, arguments);
	return db;
}

/* Stores GDL text as name's expression from source. */
static void store_expression(const char *db_path, const char *name,
			     enum db_expression_source source, const char *gdl)
{
	struct db *db;
	struct olhar_error err;
	if (db_open(db_path, false, false, &db, &err))
		fail_msg("%s", err.message);
	struct db_expression expression = { (char *)name, source, (char *)gdl,
					    NULL, NULL };
	if (db_expression_put(db, &expression, &err))
		fail_msg("%s", err.message);
	db_close(db);
}

/* An expression whose left inner brow rises by `intensity`. */
static char *brow_expression(double intensity)
{
	struct strbuf buf = { 0 };
	strbuf_printf(&buf,
		      "Animation = { eyebrows = { inner = { { \"l\", \"up\", %g } } },"
		      " eyeballs = { behavior = { \"static\" } } }\n",
		      intensity);
	return strbuf_take(&buf);
}

/* Generates storyboard into dir/out.fap and returns FAP 31 at frame 10.
 * db and gdl_dir may be NULL. */
static long generated_brow(const char *dir, const char *storyboard,
			   const char *db, const char *gdl_dir)
{
	char *out = path_join(dir, "out.fap");
	char *none = path_join(dir, "none.db");
	const char *arguments[12];
	int n = 0;
	arguments[n++] = "--db";
	arguments[n++] = db ? db : none;
	arguments[n++] = "generate";
	arguments[n++] = storyboard;
	arguments[n++] = "-o";
	arguments[n++] = out;
	if (gdl_dir) {
		arguments[n++] = "--gdl-dir";
		arguments[n++] = gdl_dir;
	}
	arguments[n] = NULL;
	expect(0, NULL, arguments);
	char *text = file_read(out);
	struct fap_file file;
	char problem[256];
	if (!fap_read(text, strlen(text), &file, problem, sizeof problem))
		fail_msg("%s", problem);
	long value = fap_file_value(&file, 10, 31);
	fap_file_free(&file);
	free(text);
	free(out);
	free(none);
	return value;
}

/* ---- resolving names ---- */

static void test_help(void **state)
{
	(void)state;
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "generate", "--help", NULL), 0);
	assert_non_null(strstr(result.out, "usage: olhar generate STORYBOARD"));
	assert_non_null(strstr(result.out, "--blink-jitter J"));
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "model", "check", "--help", NULL),
			 0);
	assert_non_null(strstr(result.out, "model check [--samples N] [--seed N]"));
	run_result_free(&result);
}

static void test_lookup_order(void **state)
{
	const char *dir = *state;
	char *db = new_database(dir);
	char *storyboard = write_in(dir, "joy.gdl.story",
				    "Storyboard = { { \"joy\", 25 } }\n");
	char *compiled = brow_expression(0.2);
	char *authored = brow_expression(0.5);
	char *file = brow_expression(1.0);
	/* Compiled only: 0.2 of 370. */
	store_expression(db, "joy", DB_SOURCE_COMPILED, compiled);
	assert_int_equal(generated_brow(dir, storyboard, db, NULL), 74);
	/* Authored beats compiled: 0.5. */
	store_expression(db, "joy", DB_SOURCE_AUTHORED, authored);
	assert_int_equal(generated_brow(dir, storyboard, db, NULL), 185);
	/* A --gdl-dir file beats both: 1.0. */
	char *gdl_dir = path_join(dir, "gdl");
	shell(NULL, "mkdir -p '%s'", gdl_dir);
	free(write_in(gdl_dir, "joy.gdl", file));
	assert_int_equal(generated_brow(dir, storyboard, db, gdl_dir), 370);
	/* Without a database the folder alone serves. */
	assert_int_equal(generated_brow(dir, storyboard, NULL, gdl_dir), 370);
	free(gdl_dir);
	free(compiled);
	free(authored);
	free(file);
	free(storyboard);
	free(db);
}

static void test_aliases_and_explicit_states(void **state)
{
	const char *dir = *state;
	char *db = new_database(dir);
	char *gdl_dir = path_join(dir, "gdl");
	shell(NULL, "mkdir -p '%s'", gdl_dir);
	char *sadness = brow_expression(0.6);
	free(write_in(gdl_dir, "sadness.gdl", sadness));
	/* "sad" is an alias of sadness: found in the folder as sadness.gdl. */
	char *storyboard = write_in(dir, "sad.story",
				    "Storyboard = { { \"sad\", 25 } }\n");
	assert_int_equal(generated_brow(dir, storyboard, db, gdl_dir), 222);
	/* And in the database under its canonical name. */
	char *stored = brow_expression(0.4);
	store_expression(db, "sadness", DB_SOURCE_AUTHORED, stored);
	assert_int_equal(generated_brow(dir, storyboard, db, NULL), 148);
	/* { state = "distress", n } plays the OCC emotion, not the
	 * behaviour. */
	char *distress = brow_expression(0.8);
	store_expression(db, "distress", DB_SOURCE_COMPILED, distress);
	char *explicit = write_in(dir, "distress.story",
				  "Storyboard = { { state = \"distress\", 25 } }\n");
	assert_int_equal(generated_brow(dir, explicit, db, NULL), 296);
	/* Written as a behaviour, it is the behaviour on a neutral face. */
	char *behaviour = write_in(dir, "behaviour.story",
				   "Storyboard = { { \"distress\", 25 } }\n");
	assert_int_equal(generated_brow(dir, behaviour, db, NULL), 0);
	free(behaviour);
	free(distress);
	free(explicit);
	free(stored);
	free(storyboard);
	free(sadness);
	free(gdl_dir);
	free(db);
}

/* db_expression_each visitor: adds { state = "NAME", 50 } for each
 * compiled expression. */
static int add_compiled(const struct db_expression *expression, void *data)
{
	struct strbuf *text = data;
	if (expression->source == DB_SOURCE_COMPILED)
		strbuf_printf(text, "  { state = \"%s\", 50 },\n", expression->name);
	return OLHAR_OK;
}

static void test_compiled_examples_generate(void **state)
{
	const char *dir = *state;
	char *db = new_database(dir);
	char *observations = source_path("examples/observations.csv");
	const char *import[] = { "--db", db, "annotate", "import", observations,
				 "--create-film", NULL };
	expect(0, NULL, import);
	const char *compile[] = { "--db", db, "compile", NULL };
	expect(0, NULL, compile);
	/* A storyboard playing every compiled expression, found in the
	 * database alone. */
	struct db *handle;
	struct olhar_error err;
	assert_int_equal(db_open(db, false, true, &handle, &err), 0);
	struct strbuf text = { 0 };
	strbuf_append(&text, "Storyboard = {\n");
	assert_int_equal(db_expression_each(handle, add_compiled, &text, &err), 0);
	strbuf_append(&text, "}\n");
	db_close(handle);
	/* The four Appendix C states are among them. */
	assert_non_null(strstr(text.data, "\"anger\""));
	assert_non_null(strstr(text.data, "\"fears-confirmed\""));
	assert_non_null(strstr(text.data, "\"shame\""));
	assert_non_null(strstr(text.data, "\"arrogance\""));
	int count = 0;
	for (const char *p = text.data; (p = strstr(p, "state =")) != NULL; p++)
		count++;
	char *storyboard = write_in(dir, "compiled.gdl", text.data);
	char *out = path_join(dir, "compiled.fap");
	const char *generate[] = { "--db", db, "generate", storyboard, "-o", out,
				   NULL };
	expect(0, NULL, generate);
	char *fap = file_read(out);
	struct fap_file file;
	char problem[256];
	if (!fap_read(fap, strlen(fap), &file, problem, sizeof problem))
		fail_msg("%s", problem);
	assert_int_equal(file.frame_count, 50 * count);
	fap_file_free(&file);
	free(fap);
	free(out);
	free(storyboard);
	strbuf_free(&text);
	free(observations);
	free(db);
}

/* ---- bad input: message, status, nothing written ---- */

/* Runs generate on a storyboard text in a fresh dir/case folder with
 * extra arguments; expects status and message, and that nothing but the
 * storyboard is left in the folder. */
static void expect_refused(const char *dir, const char *text, int status,
			   const char *message, const char *const *extra)
{
	char *folder = path_join(dir, "case");
	shell(NULL, "rm -rf '%s' && mkdir -p '%s'", folder, folder);
	char *storyboard = write_in(folder, "story.gdl", text);
	char *out = path_join(folder, "out.fap");
	char *trace = path_join(folder, "trace.csv");
	char *events = path_join(folder, "events.csv");
	char *none = path_join(folder, "none.db");
	const char *arguments[24] = { "--db", none, "generate", storyboard,
				      "-o", out, "--trace", trace,
				      "--events", events };
	int n = 10;
	for (int i = 0; extra && extra[i]; i++)
		arguments[n++] = extra[i];
	arguments[n] = NULL;
	expect(status, message, arguments);
	assert_int_equal(entries_in(folder), 1);
	free(storyboard);
	free(out);
	free(trace);
	free(events);
	free(none);
	free(folder);
}

static void test_unknown_states(void **state)
{
	const char *dir = *state;
	char *gdl_dir = path_join(dir, "gdl");
	shell(NULL, "mkdir -p '%s'", gdl_dir);
	char *sad = brow_expression(0.5);
	free(write_in(gdl_dir, "sad.gdl", sad));
	const char *with_dir[] = { "--gdl-dir", gdl_dir, NULL };
	expect_refused(dir, "Storyboard = { { \"static\", 5 }, { \"sadd\", 25 } }\n",
		       1,
		       "story.gdl: Storyboard[2]: unknown state 'sadd'; did you "
		       "mean 'sad'? (looked in --gdl-dir ",
		       with_dir);
	expect_refused(dir, "Storyboard = { { \"sadd\", 25 } }\n", 1,
		       "does not exist)", with_dir);
	/* A misspelt behaviour reads as a state: the behaviour is suggested. */
	expect_refused(dir, "Storyboard = { { \"internalDialog\", 25 } }\n", 1,
		       "unknown state 'internalDialog'; did you mean "
		       "'internalDialogue'?",
		       NULL);
	/* The database's expressions are suggested too. */
	char *db = new_database(dir);
	store_expression(db, "shame", DB_SOURCE_COMPILED, sad);
	char *storyboard = write_in(dir, "shamme.gdl",
				    "Storyboard = { { \"shamme\", 25 } }\n");
	char *out = path_join(dir, "shamme.fap");
	const char *arguments[] = { "--db", db, "generate", storyboard, "-o", out,
				    NULL };
	expect(1, "unknown state 'shamme'; did you mean 'shame'? (looked in the "
		  "expressions of ",
	       arguments);
	assert_false(file_exists(out));
	/* A state the vocabulary knows but nobody described. */
	char *joy = write_in(dir, "joy.gdl", "Storyboard = { { \"joy\", 25 } }\n");
	const char *joyless[] = { "--db", db, "generate", joy, "-o", out, NULL };
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "joy.gdl: Storyboard[1]: the affective state 'joy' "
			       "has no expression in %s: compile it from its "
			       "observations ('olhar compile'), or bring one in with "
			       "'olhar gdl import FILE'\n",
		      db);
	expect(1, wanted.data, joyless);
	strbuf_free(&wanted);
	/* Named by an alias, it says which state the alias names. */
	char *alegria = write_in(dir, "alegria.gdl",
				 "Storyboard = { { \"Alegria\", 25 } }\n");
	const char *cheerless[] = { "--db", db, "generate", alegria, "-o", out, NULL };
	expect(1, "alegria.gdl: Storyboard[1]: 'Alegria' (the affective state 'joy') "
		  "has no expression in ", cheerless);
	free(alegria);
	free(joy);
	free(out);
	free(storyboard);
	free(db);
	free(sad);
	free(gdl_dir);
}

static void test_bad_lengths_and_storyboards(void **state)
{
	const char *dir = *state;
	expect_refused(dir, "Storyboard = { { \"static\", 0 } }\n", 1, "length",
		       NULL);
	expect_refused(dir, "Storyboard = { { \"static\", -5 } }\n", 1, "length",
		       NULL);
	expect_refused(dir, "Storyboard = { { \"static\", 2.5 } }\n", 1, "2.5",
		       NULL);
	expect_refused(dir, "Storyboard = { { \"static\", 10 }, { \"static\", "
			    "3000000 } }\n",
		       1,
		       "story.gdl: Storyboard[2]: length 3000000 is out of [1, 2160000] "
		       "frames",
		       NULL);
	struct strbuf many = { 0 };
	strbuf_append(&many, "Storyboard = {\n");
	for (int i = 0; i < 11; i++)
		strbuf_append(&many, "  { \"static\", 2000000 },\n");
	strbuf_append(&many, "}\n");
	expect_refused(dir, many.data, 1,
		       "Storyboard: 22000000 frames in all (244.4 hours) is more "
		       "than the 21600000 frames (240.0 hours) allowed",
		       NULL);
	strbuf_free(&many);
	expect_refused(dir, "Storyboard = { }\n", 1, NULL, NULL);
	expect_refused(dir, "Storyboard = {\n", 1, "story.gdl:", NULL);
	/* An expression is not a storyboard. */
	expect_refused(dir, "Animation = { mouth = \"smile\" }\n", 1, "story.gdl",
		       NULL);
	/* A missing storyboard is an I/O error. */
	char *missing = path_join(dir, "missing.gdl");
	const char *arguments[] = { "generate", missing, NULL };
	expect(3, "missing.gdl", arguments);
	free(missing);
}

static void test_bad_face_profiles(void **state)
{
	const char *dir = *state;
	char *missing = path_join(dir, "no-face.gdl");
	const char *absent[] = { "--face", missing, NULL };
	expect_refused(dir, "Storyboard = { { \"static\", 5 } }\n", 3, "no-face.gdl",
		       absent);
	char *bad = write_in(dir, "bad-face.gdl",
			     "Face = { brow_up_inner = \"high\" }\n");
	const char *invalid[] = { "--face", bad, NULL };
	expect_refused(dir, "Storyboard = { { \"static\", 5 } }\n", 1, "bad-face.gdl",
		       invalid);
	char *storyboard = write_in(dir, "not-face.gdl",
				    "Storyboard = { { \"static\", 5 } }\n");
	const char *wrong[] = { "--face", storyboard, NULL };
	expect_refused(dir, "Storyboard = { { \"static\", 5 } }\n", 1,
		       "not-face.gdl", wrong);
	free(storyboard);
	free(bad);
	free(missing);
}

static void test_bad_options(void **state)
{
	const char *dir = *state;
	const char *story = "Storyboard = { { \"static\", 5 } }\n";
	const char *fps0[] = { "--fps", "0", NULL };
	expect_refused(dir, story, 2,
		       "olhar: --fps: 0 is out of range; allowed: 1 to 1000\n", fps0);
	const char *fps1001[] = { "--fps", "1001", NULL };
	expect_refused(dir, story, 2,
		       "olhar: --fps: 1001 is out of range; allowed: 1 to 1000\n",
		       fps1001);
	const char *seed[] = { "--seed", "-1", NULL };
	expect_refused(dir, story, 2,
		       "olhar: --seed: -1 is out of range; allowed: 0 to "
		       "9223372036854775807\n", seed);
	const char *word[] = { "--seed", "one", NULL };
	expect_refused(dir, story, 2,
		       "olhar: --seed: 'one' is not a whole number\n", word);
	const char *jitter[] = { "--blink-jitter", "11", NULL };
	expect_refused(dir, story, 2, "olhar: --blink-jitter: 11 seconds is out "
				      "of [0, 10]\n",
		       jitter);
	const char *unknown[] = { "--frames", "10", NULL };
	expect_refused(dir, story, 2, "unknown option '--frames'", unknown);
	const char *operands[] = { "again.gdl", NULL };
	expect_refused(dir, story, 2, NULL, operands);
	const char *nothing[] = { "generate", NULL };
	expect(2, NULL, nothing);
	/* Two outputs in one file. */
	char *storyboard = write_in(dir, "s.gdl", story);
	char *same = path_join(dir, "same.csv");
	const char *twice[] = { "generate", storyboard, "--trace", same,
				"--events", same, NULL };
	expect(2, "--trace and --events both name", twice);
	assert_false(file_exists(same));
	free(same);
	free(storyboard);
}

static void test_unwritable_outputs(void **state)
{
	const char *dir = *state;
	char *storyboard = write_in(dir, "s.gdl",
				    "Storyboard = { { \"default\", \"talking\", 50 } }\n");
	char *missing = path_join(dir, "no/such/folder/out.fap");
	char *trace = path_join(dir, "trace.csv");
	const char *into_nowhere[] = { "generate", storyboard, "-o", missing,
				       "--trace", trace, NULL };
	expect(3, "out.fap", into_nowhere);
	assert_false(file_exists(trace));
	/* A folder where a file should go: refused before anything is
	 * written. */
	char *folder = path_join(dir, "taken");
	shell(NULL, "mkdir -p '%s'", folder);
	const char *over_folder[] = { "generate", storyboard, "-o", folder,
				      "--trace", trace, NULL };
	expect(3, "taken: is a folder; give the output a file name", over_folder);
	assert_false(file_exists(trace));
	assert_int_equal(entries_in(dir), 2); /* s.gdl and taken */
	assert_int_equal(entries_in(folder), 0);
	/* The trace refused: no animation either. */
	char *out = path_join(dir, "out.fap");
	const char *bad_trace[] = { "generate", storyboard, "-o", out, "--trace",
				    folder, NULL };
	expect(3, "taken", bad_trace);
	assert_false(file_exists(out));
	assert_int_equal(entries_in(dir), 2);
	free(out);
	free(folder);
	free(trace);
	free(missing);
	free(storyboard);
}

/* ---- outputs ---- */

/* Generates storyboard with seed and fps into dir/prefix.{fap,csv,ev}. */
static void generate_files(const char *dir, const char *storyboard,
			   const char *prefix, const char *seed, const char *fps)
{
	struct strbuf fap = { 0 }, trace = { 0 }, events = { 0 };
	strbuf_printf(&fap, "%s/%s.fap", dir, prefix);
	strbuf_printf(&trace, "%s/%s.csv", dir, prefix);
	strbuf_printf(&events, "%s/%s.ev", dir, prefix);
	const char *arguments[] = { "generate", storyboard, "-o", fap.data,
				    "--trace", trace.data, "--events", events.data,
				    "--seed", seed, "--fps", fps,
				    "--blink-jitter", "0.5", NULL };
	expect(0, NULL, arguments);
	strbuf_free(&fap);
	strbuf_free(&trace);
	strbuf_free(&events);
}

/* Reads dir/prefix.extension (caller frees). */
static char *read_output(const char *dir, const char *prefix,
			 const char *extension)
{
	struct strbuf path = { 0 };
	strbuf_printf(&path, "%s/%s.%s", dir, prefix, extension);
	char *text = file_read(path.data);
	assert_non_null(text);
	strbuf_free(&path);
	return text;
}

/* The events text with each row's first field (the frame) removed. */
static char *without_frames(const char *events)
{
	struct strbuf buf = { 0 };
	for (const char *line = events; *line;) {
		const char *end = strchr(line, '\n');
		const char *comma = strchr(line, ',');
		strbuf_append_bytes(&buf, comma, (size_t)(end - comma + 1));
		line = end + 1;
	}
	return strbuf_take(&buf);
}

static const char mixed_storyboard[] =
	"Storyboard = {\n"
	"  { \"default\", \"talking\", 750 },\n"
	"  { \"distress\", 400 },\n"
	"  { \"irony\", 100 },\n"
	"  { \"perlin\", 50 },\n"
	"  { \"discomfort\", 0.8, 0.3, 200 },\n"
	"  { \"default\", \"listening\", 500 },\n"
	"}\n";

static void test_reproducible_and_rate_independent(void **state)
{
	const char *dir = *state;
	char *storyboard = write_in(dir, "mixed.gdl", mixed_storyboard);
	generate_files(dir, storyboard, "a", "7", "25");
	generate_files(dir, storyboard, "b", "7", "25");
	generate_files(dir, storyboard, "c", "8", "25");
	generate_files(dir, storyboard, "d", "7", "50");
	static const char *const extensions[3] = { "fap", "csv", "ev" };
	for (int i = 0; i < 3; i++) {
		char *a = read_output(dir, "a", extensions[i]);
		char *b = read_output(dir, "b", extensions[i]);
		char *c = read_output(dir, "c", extensions[i]);
		/* Same inputs, same seed: the same bytes; another seed:
		 * another animation. */
		assert_string_equal(a, b);
		assert_string_not_equal(a, c);
		free(a);
		free(b);
		free(c);
	}
	/* At 50 fps the same saccades start at the same times. */
	char *a = read_output(dir, "a", "ev"), *d = read_output(dir, "d", "ev");
	char *a_rows = without_frames(a), *d_rows = without_frames(d);
	assert_true(strlen(a_rows) > 1000);
	assert_string_equal(a_rows, d_rows);
	assert_string_not_equal(a, d);
	free(a_rows);
	free(d_rows);
	free(a);
	free(d);
	/* And every other 50 fps frame is the 25 fps frame. */
	char *fap25 = read_output(dir, "a", "fap"), *fap50 = read_output(dir, "d", "fap");
	struct fap_file x, y;
	char problem[256];
	assert_true(fap_read(fap25, strlen(fap25), &x, problem, sizeof problem));
	assert_true(fap_read(fap50, strlen(fap50), &y, problem, sizeof problem));
	assert_int_equal(y.frame_count, 2 * x.frame_count);
	for (long f = 0; f < x.frame_count; f++)
		assert_memory_equal(&x.values[f * x.masked],
				    &y.values[2 * f * y.masked],
				    x.masked * sizeof x.values[0]);
	fap_file_free(&x);
	fap_file_free(&y);
	free(fap25);
	free(fap50);
	free(storyboard);
}

/* Splits a CSV line without quotes (modified in place). */
static int split_fields(char *line, char **fields, int most)
{
	int count = 0;
	fields[count++] = line;
	for (char *p = line; *p && count < most; p++)
		if (*p == ',') {
			*p = '\0';
			fields[count++] = p + 1;
		}
	return count;
}

static void test_events_file(void **state)
{
	const char *dir = *state;
	/* Half an hour of Lee's model talking, sampled once a second. */
	char *storyboard = write_in(dir, "talk.gdl",
				    "Storyboard = { { \"default\", \"talking\", 45000 } }\n");
	char *events = path_join(dir, "events.csv");
	char *out = path_join(dir, "talk.fap");
	const char *arguments[] = { "generate", storyboard, "--model", "thesis",
				    "--fps", "1", "-o", out, "--events", events,
				    NULL };
	expect(0, NULL, arguments);
	char *text = file_read(events);
	char *line = text, *end = strchr(line, '\n');
	*end = '\0';
	assert_string_equal(line, "frame,time_s,action,behaviour,target,direction,"
				  "magnitude_deg,from_x_deg,from_y_deg,to_x_deg,"
				  "to_y_deg,duration_ms,fixation_s,kind");
	static const char *const names[8] = { "left", "up-left", "up", "up-right",
					      "right", "down-right", "down",
					      "down-left" };
	long rows = 0, mutual = 0;
	double previous = -1.0;
	for (line = end + 1; *line; line = end + 1) {
		end = strchr(line, '\n');
		*end = '\0';
		char *f[16];
		assert_int_equal(split_fields(line, f, 16), 14);
		/* The thesis model has no corrective saccades. */
		assert_string_equal(f[13], "saccade");
		rows++;
		double time = strtod(f[1], NULL);
		assert_true(time > previous);
		previous = time;
		assert_int_equal(strtol(f[0], NULL, 10), (long)floor(time));
		assert_string_equal(f[2], "default");
		assert_string_equal(f[3], "default");
		double magnitude = strtod(f[6], NULL);
		double x0 = strtod(f[7], NULL), y0 = strtod(f[8], NULL);
		double x1 = strtod(f[9], NULL), y1 = strtod(f[10], NULL);
		/* The duration law on the actual rotation, to the ms and
		 * better. */
		double law = 25.0 + 2.4 * hypot(x1 - x0, y1 - y0);
		assert_true(fabs(strtod(f[11], NULL) - law) < 0.001);
		/* No fixation under 50 ms. */
		assert_true(strtod(f[12], NULL) >= 0.05);
		if (strcmp(f[4], "mutual") == 0) {
			mutual++;
			assert_string_equal(f[5], "none");
			assert_true(magnitude == 0.0 && x1 == 0.0 && y1 == 0.0);
			continue;
		}
		assert_string_equal(f[4], "away");
		int d = 0;
		while (d < 8 && strcmp(f[5], names[d]) != 0)
			d++;
		assert_true(d < 8);
		double angle = lee_direction_angle((enum gdl_direction)d) *
			       3.14159265358979323846 / 180.0;
		assert_true(fabs(x1 - magnitude * cos(angle)) < 2e-6);
		assert_true(fabs(y1 - magnitude * sin(angle)) < 2e-6);
		assert_true(magnitude > 0.3 && magnitude <= 27.5);
	}
	/* The share of mutual targets is Lee's talking 0.41. */
	assert_true(rows > 800);
	double share = (double)mutual / rows;
	assert_true(fabs(share - 0.41) < 4.0 * sqrt(0.41 * 0.59 / rows));
	free(text);
	free(out);
	free(events);
	free(storyboard);
}

static void test_summary_and_trace_quoting(void **state)
{
	const char *dir = *state;
	char *gdl_dir = path_join(dir, "gdl");
	shell(NULL, "mkdir -p '%s'", gdl_dir);
	char *joy = brow_expression(1.0);
	free(write_in(gdl_dir, "joy, at last.gdl", joy));
	char *storyboard = write_in(dir, "s.gdl",
				    "Storyboard = { { \"joy, at last\", 5 } }\n");
	char *out = path_join(dir, "s.fap");
	char *trace = path_join(dir, "s.csv");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "generate", storyboard, "-o", out,
				   "--trace", trace, "--gdl-dir", gdl_dir, NULL),
			 0);
	struct strbuf summary = { 0 };
	strbuf_printf(&summary, "olhar: wrote %s: 5 frames at 25 fps (0.20 s, "
		      "calibrated model)\n",
		      out);
	assert_string_equal(result.err, summary.data);
	assert_string_equal(result.out, "");
	strbuf_free(&summary);
	run_result_free(&result);
	char *text = file_read(trace);
	assert_non_null(strstr(text, "\n0,0.000000,\"joy, at last\",static,"));
	free(text);
	free(trace);
	free(out);
	free(storyboard);
	free(joy);
	free(gdl_dir);
}

/* ---- model check ---- */

/* The header line of the FAP file at path (a new string). */
static char *fap_header(const char *path)
{
	char *text = file_read(path);
	assert_non_null(text);
	char *end = strchr(text, '\n');
	assert_non_null(end);
	*end = '\0';
	return text;
}

/* Xface reads the header's NAME into a char[255]: a name of 255 bytes or
 * more is cut to 254, never inside a UTF-8 character. */
static void test_fap_name_fits_xface(void **state)
{
	const char *dir = *state;
	static const char storyboard[] = "Storyboard = { { \"static\", 5 } }\n";
	char *out = path_join(dir, "out.fap");
	struct strbuf name = { 0 };
	/* 255 bytes (a storyboard file need not end in .gdl). */
	for (int i = 0; i < 255; i++)
		strbuf_append_char(&name, 'n');
	char *path = write_in(dir, name.data, storyboard);
	const char *arguments[] = { "generate", path, "-o", out, NULL };
	expect(0, NULL, arguments);
	char *header = fap_header(out);
	struct strbuf wanted = { 0 };
	strbuf_printf(&wanted, "2.1 %.254s 25 5", name.data);
	assert_string_equal(header, wanted.data);
	free(header);
	free(path);
	strbuf_reset(&wanted);
	/* "x" and 127 two-byte characters: 255 bytes, cut to 253. */
	strbuf_reset(&name);
	strbuf_append_char(&name, 'x');
	for (int i = 0; i < 127; i++)
		strbuf_append(&name, "\xC3\xA9");
	path = write_in(dir, name.data, storyboard);
	const char *accented[] = { "generate", path, "-o", out, NULL };
	expect(0, NULL, accented);
	header = fap_header(out);
	strbuf_printf(&wanted, "2.1 %.253s 25 5", name.data);
	assert_string_equal(header, wanted.data);
	assert_int_equal(strlen(header), 4 + 253 + 5);
	free(header);
	free(path);
	/* A shorter name is kept whole. */
	char *short_path = write_in(dir, "scene.gdl", storyboard);
	const char *short_arguments[] = { "generate", short_path, "-o", out, NULL };
	expect(0, NULL, short_arguments);
	header = fap_header(out);
	assert_string_equal(header, "2.1 scene 25 5");
	free(header);
	free(short_path);
	strbuf_free(&wanted);
	strbuf_free(&name);
	free(out);
}

/* Greta plays every FAP file at 25 fps: another --fps gets a note saying
 * how long the animation lasts there; 25 gets none. */
static void test_fps_note_for_greta(void **state)
{
	const char *dir = *state;
	char *path = write_in(dir, "scene.gdl", "Storyboard = { { \"static\", 70 } }\n");
	char *out = path_join(dir, "out.fap");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "generate", path, "-o", out, "--fps", "50",
				   NULL),
			 0);
	char expected[512];
	snprintf(expected, sizeof expected,
		 "olhar: note: --fps 50: Greta plays FAP files at 25 fps whatever their "
		 "header says, so there this animation lasts 5.60 s instead of 2.80 s "
		 "(Xface follows the header); use --fps 25 for Greta\n"
		 "olhar: wrote %s: 140 frames at 50 fps (2.80 s, calibrated model)\n",
		 out);
	assert_string_equal(run.err, expected);
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "generate", path, "-o", out, "--fps", "10",
				   NULL),
			 0);
	assert_non_null(strstr(run.err, "so there this animation lasts 1.12 s instead "
					"of 2.80 s"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "generate", path, "-o", out, NULL), 0);
	assert_null(strstr(run.err, "Greta"));
	run_result_free(&run);
	/* A BVH file carries its own frame time: no note. */
	char *bvh = path_join(dir, "out.bvh");
	assert_int_equal(run_olhar(&run, NULL, "generate", path, "-o", bvh, "--fps", "50",
				   NULL),
			 0);
	assert_null(strstr(run.err, "Greta"));
	run_result_free(&run);
	free(bvh);
	free(out);
	free(path);
}

static void test_model_check_command(void **state)
{
	(void)state;
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "model", "check", NULL), 0);
	assert_non_null(strstr(result.out, "100000 saccades per mode, seed 1"));
	assert_non_null(strstr(result.out, "direction chi-square (7 df)"));
	assert_non_null(strstr(result.out, "magnitude listening KS D"));
	assert_non_null(strstr(result.out, "look seen talking mutual mean s"));
	assert_non_null(strstr(result.out, "away under 150 ms share listening"));
	assert_non_null(strstr(result.out, "across the face share talking"));
	assert_non_null(strstr(result.out, "every statistic agrees with the model"));
	assert_null(strstr(result.out, "OFF"));
	run_result_free(&result);
	/* 100 saccades are too few for 2 %: some means are off, and said so. */
	assert_int_equal(run_olhar(&result, NULL, "model", "check", "--samples",
				   "100", "--seed", "3", NULL),
			 1);
	assert_non_null(strstr(result.out, "OFF"));
	assert_string_equal(result.err, "olhar: model check: some statistics are "
					"off the published figures\n");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "model", "check", "--samples",
				   "99", NULL),
			 2);
	assert_non_null(strstr(result.err, "--samples"));
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "model", "check", "extra", NULL), 2);
	run_result_free(&result);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_help),
		cmocka_unit_test_setup_teardown(test_lookup_order, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_aliases_and_explicit_states,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_compiled_examples_generate,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_unknown_states, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_bad_lengths_and_storyboards,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_bad_face_profiles, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_bad_options, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_unwritable_outputs, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_reproducible_and_rate_independent,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_events_file, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_summary_and_trace_quoting,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_fap_name_fits_xface, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_fps_note_for_greta, scratch_setup,
						scratch_teardown),
		cmocka_unit_test(test_model_check_command),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
