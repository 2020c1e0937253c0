/*
 * End-to-end tests of `olhar gdl`: check, fmt (to stdout and in place),
 * and import / show / export through a real database.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "db/db.h"
#include "gdl/gdl.h"
#include "tests/harness.h"

/* A scratch folder with a fresh database in it. */
/* The canonical text of a source-tree file, by the library. */
static char *canonical_of(const char *relative)
{
	char *path = source_path(relative);
	char *text = file_read(path);
	assert_non_null(text);
	struct strbuf out = {0};
	struct gdl_problems problems;
	struct olhar_error err;
	assert_int_equal(gdl_format(path, text, strlen(text), 0, &out, &problems,
				    &err),
			 OLHAR_OK);
	free(text);
	free(path);
	return strbuf_take(&out);
}

/* Writes content to dir/name and returns the path (caller frees). */
static char *write_file(const char *dir, const char *name, const char *content)
{
	char *path = path_join(dir, name);
	file_write(path, content);
	return path;
}

static const char messy[] =
	"-- a hand-written expression\n"
	"Animation={mouth=\"smile\",head={yaw=0.25}}\n";
static const char tidy[] =
	"-- a hand-written expression\n"
	"Animation = {\n"
	"  head = { pitch = 0.0, yaw = 0.25, roll = 0.0 },\n"
	"  mouth = \"smile\",\n"
	"}\n";

static void test_check(void **state)
{
	struct scratch_project *f = *state;
	char *good = write_file(f->dir, "good.gdl", messy);
	char *bad = write_file(f->dir, "bad.gdl",
			       "Animation = { mouth = \"grin\",\n"
			       "  head = { pitch = 2 } }\n");
	char *missing = path_join(f->dir, "missing.gdl");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "gdl", "check", good, NULL), 0);
	struct strbuf expected = {0};
	strbuf_printf(&expected, "%s: ok (expression)\n", good);
	assert_string_equal(result.out, expected.data);
	assert_string_equal(result.err, "");
	run_result_free(&result);

	assert_int_equal(run_olhar(&result, NULL, "gdl", "check", bad, good, NULL),
			 1);
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "%s: Animation.head.pitch: intensity 2 is out of [-1, 1]\n"
		      "%s: Animation.mouth: unknown mouth \"grin\"; allowed: "
		      "\"none\", \"talking\" or \"smile\"\n"
		      "olhar: gdl check: 1 of 2 files failed\n",
		      bad, bad);
	assert_string_equal(result.err, expected.data);
	run_result_free(&result);

	/* A file that cannot be read is an I/O failure. */
	assert_int_equal(run_olhar(&result, NULL, "gdl", "check", missing, NULL),
			 3);
	strbuf_reset(&expected);
	strbuf_printf(&expected, "%s: cannot open: No such file or directory\n",
		      missing);
	assert_true(strncmp(result.err, expected.data, expected.length) == 0);
	run_result_free(&result);

	/* Standard input, and no operand at all. */
	assert_int_equal(run_olhar(&result, "Storyboard = { { \"joy\", 5 } }",
				   "gdl", "check", "-", NULL),
			 0);
	assert_string_equal(result.out, "-: ok (storyboard)\n");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "gdl", "check", NULL), 2);
	assert_string_equal(result.err, "olhar: missing argument (usage: olhar "
					"gdl check FILE...)\n");
	run_result_free(&result);
	strbuf_free(&expected);
	free(good);
	free(bad);
	free(missing);
}

static void test_fmt(void **state)
{
	struct scratch_project *f = *state;
	char *path = write_file(f->dir, "messy.gdl", messy);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "gdl", "fmt", path, NULL), 0);
	assert_string_equal(result.out, tidy);
	run_result_free(&result);
	/* fmt of fmt is the same. */
	assert_int_equal(run_olhar(&result, tidy, "gdl", "fmt", "-", NULL), 0);
	assert_string_equal(result.out, tidy);
	run_result_free(&result);
	/* The file itself is untouched without --in-place. */
	char *content = file_read(path);
	assert_string_equal(content, messy);
	free(content);

	assert_int_equal(run_olhar(&result, NULL, "gdl", "fmt", "--in-place", path,
				   NULL),
			 0);
	assert_string_equal(result.out, "");
	content = file_read(path);
	assert_string_equal(content, tidy);
	free(content);
	run_result_free(&result);

	/* An invalid file is reported and left as it was. */
	static const char broken[] = "Animation = { mouth = \"smiley\" }\n";
	char *bad = write_file(f->dir, "broken.gdl", broken);
	assert_int_equal(run_olhar(&result, NULL, "gdl", "fmt", "--in-place", bad,
				   NULL),
			 1);
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "%s: Animation.mouth: unknown mouth \"smiley\"; allowed: "
		      "\"none\", \"talking\" or \"smile\"; did you mean 'smile'?\n"
		      "olhar: %s: not formatted: the file is invalid\n",
		      bad, bad);
	assert_string_equal(result.err, expected.data);
	content = file_read(bad);
	assert_string_equal(content, broken);
	free(content);
	run_result_free(&result);

	/* Usage errors. */
	assert_int_equal(run_olhar(&result, NULL, "gdl", "fmt", "--in-place", "-",
				   NULL),
			 2);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "gdl", "fmt", path, bad, NULL),
			 2);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "gdl", "fmt", "--inplace", path,
				   NULL),
			 2);
	assert_non_null(strstr(result.err, "unknown option '--inplace'; did you "
					   "mean '--in-place'?"));
	run_result_free(&result);
	strbuf_free(&expected);
	free(bad);
	free(path);
}

static void test_fmt_of_the_examples_is_stable(void **state)
{
	(void)state;
	static const char *const examples[] = {
		"examples/gdl/anger.gdl",   "examples/gdl/fears-confirmed.gdl",
		"examples/gdl/shame.gdl",   "examples/gdl/arrogance.gdl",
		"examples/gdl/sadness.gdl", "examples/gdl/storyboard.gdl",
	};
	for (size_t i = 0; i < sizeof examples / sizeof examples[0]; i++) {
		char *path = source_path(examples[i]);
		struct run_result first, second;
		assert_int_equal(run_olhar(&first, NULL, "gdl", "fmt", path, NULL),
				 0);
		assert_int_equal(run_olhar(&second, first.out, "gdl", "fmt", "-",
					   NULL),
				 0);
		assert_string_equal(first.out, second.out);
		/* The provenance comment at the top is kept. */
		assert_true(strncmp(first.out, "-- ", 3) == 0);
		run_result_free(&first);
		run_result_free(&second);
		free(path);
	}
}

/* Runs `olhar --db DB gdl show NAME` and returns its stdout (caller
 * frees); asserts exit status. */
static char *show(const struct scratch_project *f, const char *name, int status)
{
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "show",
				   name, NULL),
			 status);
	char *out = xstrdup(status == 0 ? result.out : result.err);
	run_result_free(&result);
	return out;
}

static void test_import_and_show(void **state)
{
	struct scratch_project *f = *state;
	char *anger = source_path("examples/gdl/anger.gdl");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   anger, NULL),
			 0);
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "%s: imported as the authored expression of 'anger'\n",
		      anger);
	assert_string_equal(result.out, expected.data);
	run_result_free(&result);
	/* Stored in canonical form; found by name or alias. */
	char *canonical = canonical_of("examples/gdl/anger.gdl");
	char *shown = show(f, "anger", 0);
	assert_string_equal(shown, canonical);
	free(shown);
	shown = show(f, "Raiva", 0);
	assert_string_equal(shown, canonical);
	free(shown);
	free(canonical);

	/* --as with an alias; the file's own name does not matter. */
	char *shame = source_path("examples/gdl/shame.gdl");
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   shame, "--as", "Vergonha", NULL),
			 0);
	run_result_free(&result);
	canonical = canonical_of("examples/gdl/shame.gdl");
	shown = show(f, "shame", 0);
	assert_string_equal(shown, canonical);
	free(shown);
	free(canonical);

	/* Errors: unknown state, state without expression, no database. */
	shown = show(f, "shamme", 1);
	assert_string_equal(shown, "olhar: unknown emotion 'shamme'; did you mean "
				   "'shame'? (see 'olhar emotion list')\n");
	free(shown);
	shown = show(f, "joy", 1);
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "olhar: 'joy' has no authored or compiled expression in "
		      "%s; import one with 'olhar gdl import FILE' or compile "
		      "observations with 'olhar compile'\n",
		      f->db);
	assert_string_equal(shown, expected.data);
	free(shown);
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   anger, "--as", "furious", NULL),
			 1);
	assert_string_equal(result.err, "olhar: unknown emotion 'furious' (see "
					"'olhar emotion list')\n");
	run_result_free(&result);
	char *nowhere = path_join(f->dir, "nowhere.db");
	assert_int_equal(run_olhar(&result, NULL, "--db", nowhere, "gdl", "show",
				   "anger", NULL),
			 3);
	run_result_free(&result);
	free(nowhere);
	strbuf_free(&expected);
	free(anger);
	free(shame);
}

/* Counts the expressions stored in the fixture's database. */
static int expression_count(const struct scratch_project *f)
{
	char *out = NULL;
	shell(&out, "sqlite3 '%s' 'SELECT count(*) FROM expression'", f->db);
	int count = atoi(out);
	free(out);
	return count;
}

static void test_invalid_import_changes_nothing(void **state)
{
	struct scratch_project *f = *state;
	char *fixture = source_path(
		"tests/fixtures/gdl/thesis/appendix-c2-fears-confirmed.gdl");
	struct run_result result;
	assert_int_equal(expression_count(f), 0);
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   fixture, "--as", "fears-confirmed", NULL),
			 1);
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "olhar: %s: not imported: the file is invalid; the "
		      "database was not changed\n",
		      fixture);
	assert_non_null(strstr(result.err, expected.data));
	assert_non_null(strstr(result.err, "Animation.eyebrows.inner[1]: "
					   "unknown side \"1\""));
	run_result_free(&result);
	assert_int_equal(expression_count(f), 0);
	/* A storyboard is not an expression. */
	char *storyboard = source_path("examples/gdl/storyboard.gdl");
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   storyboard, "--as", "joy", NULL),
			 1);
	run_result_free(&result);
	assert_int_equal(expression_count(f), 0);
	/* An invalid file replacing a valid one leaves the valid one. */
	char *anger = source_path("examples/gdl/anger.gdl");
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   anger, NULL),
			 0);
	run_result_free(&result);
	char *before = show(f, "anger", 0);
	assert_int_equal(run_olhar(&result, "Animation = { mouth = 1 }", "--db",
				   f->db, "gdl", "import", "-", "--as", "anger",
				   NULL),
			 1);
	run_result_free(&result);
	char *after = show(f, "anger", 0);
	assert_string_equal(before, after);
	assert_int_equal(expression_count(f), 1);
	free(before);
	free(after);
	strbuf_free(&expected);
	free(anger);
	free(storyboard);
	free(fixture);
}

/* Stores a compiled expression for name directly through the db API. */
static void put_compiled(const struct scratch_project *f, const char *name,
			 const char *text)
{
	struct db *db = NULL;
	struct olhar_error err;
	assert_int_equal(db_open(f->db, false, false, &db, &err), OLHAR_OK);
	struct db_expression expression = { 0 };
	expression.name = (char *)name;
	expression.source = DB_SOURCE_COMPILED;
	expression.gdl = (char *)text;
	expression.statistics = "{}";
	assert_int_equal(db_expression_put(db, &expression, &err), OLHAR_OK);
	db_close(db);
}

static const char joy_compiled[] =
	"-- compiled\nAnimation = {\n  mouth = \"smile\",\n}\n";

static void test_export_round_trip(void **state)
{
	struct scratch_project *f = *state;
	static const char *const names[] = { "anger", "arrogance",
					     "fears-confirmed", "shame" };
	struct run_result result;
	for (size_t i = 0; i < 4; i++) {
		struct strbuf relative = {0};
		strbuf_printf(&relative, "examples/gdl/%s.gdl", names[i]);
		char *path = source_path(relative.data);
		assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl",
					   "import", path, NULL),
				 0);
		run_result_free(&result);
		free(path);
		strbuf_free(&relative);
	}
	/* anger also has a compiled expression: the authored one wins.
	 * joy has only a compiled one. */
	put_compiled(f, "anger", "-- compiled\nAnimation = {}\n");
	put_compiled(f, "joy", joy_compiled);
	char *out_dir = path_join(f->dir, "exported");
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "export",
				   "--out-dir", out_dir, NULL),
			 0);
	struct strbuf expected = {0};
	static const char *const exported[] = { "anger", "arrogance",
						"fears-confirmed", "joy",
						"shame" };
	for (size_t i = 0; i < 5; i++)
		strbuf_printf(&expected, "%s/%s.gdl\n", out_dir, exported[i]);
	assert_string_equal(result.out, expected.data);
	run_result_free(&result);
	for (size_t i = 0; i < 5; i++) {
		char *file = path_join(out_dir, exported[i]);
		struct strbuf path = {0};
		strbuf_printf(&path, "%s.gdl", file);
		char *written = file_read(path.data);
		char *shown = show(f, exported[i], 0);
		assert_string_equal(written, shown);
		/* Every exported file is valid and already canonical. */
		struct run_result formatted;
		assert_int_equal(run_olhar(&formatted, NULL, "gdl", "fmt",
					   path.data, NULL),
				 0);
		assert_string_equal(formatted.out, written);
		run_result_free(&formatted);
		free(shown);
		free(written);
		strbuf_free(&path);
		free(file);
	}
	char *joy = path_join(out_dir, "joy.gdl");
	char *joy_text = file_read(joy);
	assert_string_equal(joy_text, joy_compiled);
	free(joy_text);
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "show",
				   "anger", "--source", "compiled", NULL),
			 0);
	assert_string_equal(result.out, "-- compiled\nAnimation = {}\n");
	run_result_free(&result);

	/* Importing the exported files again changes nothing. */
	char *before = show(f, "fears-confirmed", 0);
	char *again = path_join(out_dir, "fears-confirmed.gdl");
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   again, NULL),
			 0);
	run_result_free(&result);
	char *after = show(f, "fears-confirmed", 0);
	assert_string_equal(before, after);
	free(before);
	free(after);
	free(again);
	free(joy);

	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "export",
				   NULL),
			 2);
	assert_string_equal(result.err, "olhar: missing --out-dir DIR "
					"(usage: olhar gdl export --out-dir DIR)\n");
	run_result_free(&result);
	strbuf_free(&expected);
	free(out_dir);
}

/* Several files, or a folder of NAME.gdl files, import all or nothing. */
static void test_import_many_files_or_a_folder(void **state)
{
	struct scratch_project *f = *state;
	char *anger = source_path("examples/gdl/anger.gdl");
	char *shame = source_path("examples/gdl/shame.gdl");
	char *folder = source_path("examples/gdl");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   anger, shame, NULL),
			 0);
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "%s: imported as the authored expression of 'anger'\n"
		      "%s: imported as the authored expression of 'shame'\n",
		      anger, shame);
	assert_string_equal(result.out, expected.data);
	run_result_free(&result);
	assert_int_equal(expression_count(f), 2);
	/* A folder with one invalid file (a storyboard) imports nothing. */
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   folder, NULL),
			 1);
	assert_non_null(strstr(result.err, "gdl import: 1 of 6 files are invalid; "
					   "nothing was imported and the database "
					   "was not changed\n"));
	assert_string_equal(result.out, "");
	run_result_free(&result);
	assert_int_equal(expression_count(f), 2);
	/* What gdl export writes imports back, whole. */
	char *exported = path_join(f->dir, "exported");
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "export",
				   "--out-dir", exported, NULL),
			 0);
	run_result_free(&result);
	char *other = path_join(f->dir, "other.db");
	assert_int_equal(run_olhar(&result, NULL, "--db", other, "db", "init", NULL),
			 0);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", other, "gdl", "import",
				   exported, NULL),
			 0);
	strbuf_reset(&expected);
	strbuf_printf(&expected,
		      "%s/anger.gdl: imported as the authored expression of "
		      "'anger'\n%s/shame.gdl: imported as the authored "
		      "expression of 'shame'\n",
		      exported, exported);
	assert_string_equal(result.out, expected.data);
	run_result_free(&result);
	/* Two files for one state, an unknown name, --as with two files. */
	char *raiva = path_join(f->dir, "Raiva.gdl");
	char *text = file_read(anger);
	file_write(raiva, text);
	free(text);
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   anger, raiva, NULL),
			 1);
	strbuf_reset(&expected);
	strbuf_printf(&expected, "olhar: %s and %s are both for 'anger'; give one "
		      "expression per state; nothing was imported\n", anger, raiva);
	assert_string_equal(result.err, expected.data);
	run_result_free(&result);
	char *furious = path_join(f->dir, "furious.gdl");
	text = file_read(anger);
	file_write(furious, text);
	free(text);
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   shame, furious, NULL),
			 1);
	strbuf_reset(&expected);
	strbuf_printf(&expected, "%s: unknown emotion 'furious' (see 'olhar emotion "
		      "list')\nolhar: gdl import: 1 of 2 files are named after no "
		      "known state (see 'olhar emotion list'); nothing was "
		      "imported\n", furious);
	assert_string_equal(result.err, expected.data);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   anger, shame, "--as", "anger", NULL),
			 2);
	assert_string_equal(result.err, "olhar: --as NAME names the state of one "
					"file; 2 are given (usage: olhar gdl import "
					"FILE|DIR... [--as NAME])\n");
	run_result_free(&result);
	char *empty = path_join(f->dir, "empty");
	assert_int_equal(shell(NULL, "mkdir '%s'", empty), 0);
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "import",
				   empty, NULL),
			 1);
	strbuf_reset(&expected);
	strbuf_printf(&expected, "olhar: %s: the folder holds no NAME.gdl file\n",
		      empty);
	assert_string_equal(result.err, expected.data);
	run_result_free(&result);
	assert_int_equal(expression_count(f), 2);
	strbuf_free(&expected);
	free(empty);
	free(furious);
	free(raiva);
	free(other);
	free(exported);
	free(folder);
	free(shame);
	free(anger);
}

/* Exporting a database without expressions writes nothing, creates no
 * folder, and says so in a notice. */
static void test_export_of_nothing_says_so(void **state)
{
	struct scratch_project *f = *state;
	char *out_dir = path_join(f->dir, "exported");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", f->db, "gdl", "export",
				   "--out-dir", out_dir, NULL),
			 0);
	assert_string_equal(result.out, "");
	struct strbuf expected = {0};
	strbuf_printf(&expected, "olhar: %s holds no expressions; nothing was "
				 "written\n", f->db);
	assert_string_equal(result.err, expected.data);
	struct stat status;
	assert_int_equal(stat(out_dir, &status), -1);
	run_result_free(&result);
	strbuf_free(&expected);
	free(out_dir);
}

static void test_help(void **state)
{
	(void)state;
	static const char *const commands[] = { "check", "fmt", "import", "show",
						"export" };
	for (size_t i = 0; i < 5; i++) {
		struct run_result result;
		assert_int_equal(run_olhar(&result, NULL, "gdl", commands[i],
					   "--help", NULL),
				 0);
		struct strbuf expected = {0};
		strbuf_printf(&expected, "usage: olhar gdl %s", commands[i]);
		assert_true(strncmp(result.out, expected.data, expected.length) == 0);
		strbuf_free(&expected);
		run_result_free(&result);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(
			test_check, scratch_project_setup,
			scratch_project_teardown),
		cmocka_unit_test_setup_teardown(
			test_fmt, scratch_project_setup,
			scratch_project_teardown),
		cmocka_unit_test(test_fmt_of_the_examples_is_stable),
		cmocka_unit_test_setup_teardown(
			test_import_and_show, scratch_project_setup,
			scratch_project_teardown),
		cmocka_unit_test_setup_teardown(
			test_invalid_import_changes_nothing, scratch_project_setup,
			scratch_project_teardown),
		cmocka_unit_test_setup_teardown(
			test_export_round_trip, scratch_project_setup,
			scratch_project_teardown),
		cmocka_unit_test_setup_teardown(
			test_import_many_files_or_a_folder, scratch_project_setup,
			scratch_project_teardown),
		cmocka_unit_test_setup_teardown(
			test_export_of_nothing_says_so, scratch_project_setup,
			scratch_project_teardown),
		cmocka_unit_test(test_help),
	};
	return cmocka_run_group_tests_name("gdl cli", tests, NULL, NULL);
}
