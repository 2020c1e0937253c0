/*
 * JSON files of observations: an array of objects read one at a time,
 * each known by its line; values as strings, numbers and null; faults of
 * an object as its problems; malformed documents refused; importing all
 * or nothing; export then import into a new database then export again
 * giving the same bytes.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "annotate/annotate.h"
#include "tests/harness.h"
#include "tests/record_dump.h"


/* Reads length bytes of JSON: the status, the dump (caller frees), err. */
static int read_json(const char *text, size_t length, char **dump,
		     struct olhar_error *err)
{
	FILE *stream = fmemopen((void *)text, length, "r");
	assert_non_null(stream);
	struct strbuf records = {0};
	error_clear(err);
	int status = annotate_json_read(stream, "in.json", record_dump, &records,
					err);
	fclose(stream);
	*dump = strbuf_take(&records);
	return status;
}

static void expect_records(const char *text, const char *expected)
{
	char *dump;
	struct olhar_error err;
	if (read_json(text, strlen(text), &dump, &err) != OLHAR_OK)
		fail_msg("refused: %s", err.message);
	assert_string_equal(dump, expected);
	free(dump);
}

static void expect_refusal(const char *text, const char *message)
{
	char *dump;
	struct olhar_error err;
	assert_int_equal(read_json(text, strlen(text), &dump, &err), OLHAR_INVALID);
	assert_string_equal(err.message, message);
	free(dump);
}

static void test_objects_strings_numbers_and_null(void **state)
{
	(void)state;
	expect_records("\xEF\xBB\xBF[\n"
		       "  {\"film\": \"Ice Age\", \"start\": \"00:01:35\",\n"
		       "   \"end\": \"00:01:40\", \"emotion\": \"Surpresa\",\n"
		       "   \"intensity\": 0.75, \"id\": 12, \"character\": null},\n"
		       "  {\"emotion\": \"Arrog\\u00e2ncia\", \"notes\": \"a \\\"b\\\"\\n"
		       "c, [d] {e}\", \"film\": \"Ice Age\"}\r\n"
		       "]\n",
		       "L2 #1 id=[12] film=[Ice Age] start=[00:01:35] "
		       "end=[00:01:40] emotion=[Surpresa] intensity=[0.75]\n"
		       "L5 #2 film=[Ice Age] emotion=[Arrog\xC3\xA2ncia] "
		       "notes=[a \"b\"\nc, [d] {e}]\n");
	expect_records("[]", "");
	expect_records("  [ ]  \n", "");
	expect_records("[{}]", "L1 #1\n");
}

static void test_faults_of_an_object_are_its_problems(void **state)
{
	(void)state;
	expect_records("[\n"
		       "{\"emotoin\": \"anger\", \"film\": 3, \"notes\": [1],\n"
		       " \"start\": true, \"intensity\": {}, \"film\": \"x\"},\n"
		       "\"not an object\",\n"
		       "42,\n"
		       "[1, 2],\n"
		       "{\"film\": \"Ice Age\",\n"
		       " \"start\": ,\n"
		       " \"end\": \"1\"},\n"
		       "{\"film\": \"ok\"}\n"
		       "]",
		       "L2 #1 !unknown column 'emotoin'; did you mean 'emotion'? "
		       "!film: expected a string, found a number !notes: expected a "
		       "string, found an array !start: expected a string, found a "
		       "boolean !intensity: expected a number or a string, found an "
		       "object !film: given twice\n"
		       "L4 #2 !item 2 is a string, not an object\n"
		       "L5 #3 !item 3 is a number, not an object\n"
		       "L6 #4 !item 4 is an array, not an object\n"
		       "L8 #5 !malformed JSON in this object\n"
		       "L10 #6 film=[ok]\n");
	expect_records("[{\"notes\": \"\xC3\x28 bad\"}]",
		       "L1 #1 !notes: not valid UTF-8\n");
	/* A lone surrogate escape is not JSON that cJSON accepts. */
	expect_records("[{\"notes\": \"\\udc00 bad\"}]",
		       "L1 #1 !malformed JSON in this object\n");
}

static void test_malformed_documents_are_refused(void **state)
{
	(void)state;
	expect_refusal("{\"film\": \"x\"}",
		       "in.json:1: expected '[': the file must be a JSON array of "
		       "observation objects");
	expect_refusal("", "in.json:1: expected '[': the file must be a JSON "
			   "array of observation objects");
	expect_refusal("[\n{\"film\": \"x\"},\n]",
		       "in.json:3: a ',' before the closing ']'");
	expect_refusal("[{\"film\": \"x\"} {\"film\": \"y\"}]",
		       "in.json:1: expected ',' or ']' after item 1");
	expect_refusal("[{\"film\": \"x\"}\n",
		       "in.json:2: the file ends before the array's ']'");
	expect_refusal("[\n{\"film\": \"x\"\n",
		       "in.json:3: the file ends inside an item; an object, array "
		       "or string is not closed");
	expect_refusal("[{\"film\": \"x\"}]\n[]",
		       "in.json:2: unexpected text after the array's closing ']'");
	expect_refusal("[,]", "in.json:1: expected a value in the array");
}

static void test_large_objects_span_chunks(void **state)
{
	(void)state;
	struct strbuf text = {0};
	strbuf_append(&text, "[{\"film\": \"Ice Age\", \"notes\": \"");
	for (int i = 0; i < 200000; i++)
		strbuf_append(&text, i % 1000 == 999 ? "\\n" : "x");
	strbuf_append(&text, "\"},\n{\"film\": \"after\"}]");
	char *dump;
	struct olhar_error err;
	assert_int_equal(read_json(text.data, text.length, &dump, &err), OLHAR_OK);
	assert_non_null(strstr(dump, "\nL2 #2 film=[after]\n"));
	free(dump);
	strbuf_free(&text);
}

/* ---- importing and exporting ---- */

struct fixture {
	char *dir;
	struct db *db;
	struct strbuf rejects;
};

/* Opens a new database in dir with the films of the tests. */
static struct db *new_database(const char *dir, const char *name)
{
	char *path = path_join(dir, name);
	struct olhar_error err = { OLHAR_OK, "" };
	struct db *db;
	assert_int_equal(db_open(path, true, false, &db, &err), OLHAR_OK);
	free(path);
	struct db_film ice_age = { .title = "Ice Age", .style = "cartoon-nonhuman",
				   .fps = 24 };
	struct db_film incredibles = { .title = "The Incredibles", .fps = 25,
				       .style = "cartoon-human" };
	assert_int_equal(db_film_add(db, &ice_age, NULL, &err), OLHAR_OK);
	assert_int_equal(db_film_add(db, &incredibles, NULL, &err), OLHAR_OK);
	return db;
}

static int fixture_setup(void **state)
{
	struct fixture *fixture = xcalloc(1, sizeof *fixture);
	fixture->dir = scratch_dir();
	fixture->db = new_database(fixture->dir, "first.db");
	*state = fixture;
	return 0;
}

static int fixture_teardown(void **state)
{
	struct fixture *fixture = *state;
	db_close(fixture->db);
	scratch_remove(fixture->dir);
	free(fixture->dir);
	strbuf_free(&fixture->rejects);
	free(fixture);
	return 0;
}

static void keep_reject(const char *message, void *data)
{
	struct fixture *fixture = data;
	strbuf_printf(&fixture->rejects, "%s\n", message);
}

/* Writes content to dir/name and imports it into db. */
static int import_file(struct fixture *fixture, struct db *db, const char *name,
		       const char *content, enum annotate_format format,
		       struct annotate_import_result *result,
		       struct olhar_error *err)
{
	char *path = path_join(fixture->dir, name);
	file_write(path, content);
	strbuf_reset(&fixture->rejects);
	struct annotate_import_options options = { 0 };
	options.format = format;
	options.reject = keep_reject;
	options.data = fixture;
	error_clear(err);
	int status = annotate_import(db, path, &options, result, err);
	free(path);
	return status;
}

/* Exports every observation of db in id order (caller frees). */
static char *export_all(struct db *db, enum annotate_format format)
{
	char *text = NULL;
	size_t length = 0;
	FILE *stream = open_memstream(&text, &length);
	struct db_observation_filter filter = { 0 };
	filter.in_id_order = true;
	struct olhar_error err = { OLHAR_OK, "" };
	assert_int_equal(annotate_export(db, &filter, format, stream, &err),
			 OLHAR_OK);
	fclose(stream);
	return text;
}

static void test_a_bad_object_imports_nothing(void **state)
{
	struct fixture *fixture = *state;
	struct annotate_import_result result;
	struct olhar_error err;
	assert_int_equal(import_file(fixture, fixture->db, "in.json",
				     "[\n"
				     "  {\"film\": \"Ice Age\", \"start\": \"00:01:35\", "
				     "\"end\": \"00:01:40\", \"emotion\": \"Surpresa\"},\n"
				     "  {\"film\": \"Ice Age\", \"start\": \"00:04:\",\n"
				     "   \"end\": \"00:04:05\", \"emotion\": \"shamme\"},\n"
				     "  {\"film\": \"Ice Age\", \"end\": \"00:05:00\", "
				     "\"emotion\": \"Raiva\", \"intensity\": 1.5}\n"
				     "]\n",
				     ANNOTATE_FORMAT_JSON, &result, &err),
			 OLHAR_INVALID);
	struct strbuf expected = {0};
	char *path = path_join(fixture->dir, "in.json");
	strbuf_printf(&expected,
		      "%s:3: emotion: unknown emotion 'shamme'; did you mean "
		      "'shame'? (see 'olhar emotion list')\n"
		      "%s:3: start: timecode '00:04:' is incomplete: the seconds "
		      "are missing (allowed: HH:MM:SS, HH:MM:SS.mmm, MM:SS, "
		      "MM:SS.mmm or HH:MM:SS:FF)\n"
		      "%s:5: start: missing value; this column is required\n"
		      "%s:5: intensity: 1.5 is out of [0, 1]\n",
		      path, path, path, path);
	assert_string_equal(fixture->rejects.data, expected.data);
	strbuf_free(&expected);
	free(path);
	assert_int_equal(result.rows, 3);
	assert_int_equal(result.rejected, 2);
	char *exported = export_all(fixture->db, ANNOTATE_FORMAT_JSON);
	assert_string_equal(exported, "[]\n");
	free(exported);
}

/* Fills the first database with observations that use every column. */
static void fill(struct fixture *fixture)
{
	struct annotate_import_result result;
	struct olhar_error err;
	const char *csv =
		"film,start,end,character,annotator,emotion,role,intensity,"
		"brows.inner.l,brows.inner.r,eyes.direction,eyes.frequency,"
		"head.pitch,lids.upper.l,eyes.moisture,notes\n"
		"The Incredibles,00:29:23,00:29:25,Mr. Incredible,ana,Raiva,"
		"talking,0.8,down,down,,fixation,,,wet,\"Bob, angry\"\n"
		"The Incredibles,01:00:49:12,01:00:52,Bob,rui,Medos-confirmados,"
		"listening,,up,up,left,fast,,lowered,,\"quote \"\" and\nnewline\"\n"
		"Ice Age,00:13:05,00:13:06,Manny,ana,Arrogância,silent,0.1,,,"
		"up-left,,up,,dry,'); DROP TABLE observation;--\n"
		"Ice Age,00:01:35.123,00:01:40,Scrat,,Surpresa,,0.3333333333333333,"
		",,up,,,,,\xC3\xA1\xC3\xA7\xC3\xA3o\n";
	assert_int_equal(import_file(fixture, fixture->db, "fill.csv", csv,
				     ANNOTATE_FORMAT_CSV, &result, &err),
			 OLHAR_OK);
	assert_int_equal(result.imported, 4);
}

static void test_export_import_export_gives_the_same_bytes(void **state)
{
	struct fixture *fixture = *state;
	fill(fixture);
	static const enum annotate_format formats[] = { ANNOTATE_FORMAT_CSV,
							ANNOTATE_FORMAT_JSON };
	for (int f = 0; f < 2; f++) {
		char *first = export_all(fixture->db, formats[f]);
		char name[32];
		snprintf(name, sizeof name, "copy%d.db", f);
		struct db *copy = new_database(fixture->dir, name);
		struct annotate_import_result result;
		struct olhar_error err;
		int status = import_file(fixture, copy, "export", first, formats[f],
					 &result, &err);
		if (status != OLHAR_OK)
			fail_msg("re-import failed: %s %s", err.message,
				 fixture->rejects.data);
		assert_int_equal(result.imported, 4);
		char *second = export_all(copy, formats[f]);
		assert_string_equal(second, first);
		free(second);
		free(first);
		db_close(copy);
	}
}

static void test_the_json_export_is_exact(void **state)
{
	struct fixture *fixture = *state;
	fill(fixture);
	char *exported = export_all(fixture->db, ANNOTATE_FORMAT_JSON);
	/* The second observation, at 25 fps: frame 12 is 480 ms. */
	assert_non_null(strstr(
		exported,
		",\n{\"id\":2,\"uuid\":\""));
	assert_non_null(strstr(
		exported,
		"\",\"film\":\"The Incredibles\",\"character\":\"Bob\","
		"\"start\":\"01:00:49.480\",\"end\":\"01:00:52.000\","
		"\"start_frame\":91237,\"end_frame\":91300,\"annotator\":\"rui\","
		"\"emotion\":\"fears-confirmed\",\"role\":\"listening\","
		"\"intensity\":null,\"brows.inner.l\":\"up\",\"brows.inner.r\":\"up\","));
	assert_non_null(strstr(exported, "\"notes\":\"quote \\\" and\\nnewline\","
					 "\"start_s\":"));
	assert_non_null(strstr(exported, "\"intensity\":0.3333333333333333,"));
	assert_non_null(strstr(exported, "\"notes\":\"'); DROP TABLE observation;--\","));
	assert_int_equal(strncmp(exported, "[\n{\"id\":1,", 10), 0);
	assert_string_equal(exported + strlen(exported) - 5, "\"}\n]\n");
	assert_non_null(strstr(exported, "\"start_s\":3649.48,\"end_s\":3652,"
					 "\"scene_id\":2,\"film_year\":null,"
					 "\"film_studio\":null,\"film_style\":"));
	free(exported);
	char *csv = export_all(fixture->db, ANNOTATE_FORMAT_CSV);
	assert_int_equal(strncmp(csv, "id,uuid,film,character,start,end,start_frame,"
				      "end_frame,annotator,emotion,role,intensity,"
				      "brows.inner.l,", 89), 0);
	assert_non_null(strstr(csv, ",\"quote \"\" and\nnewline\",3649.48,3652,2,,,"));
	assert_non_null(strstr(csv, ",\"Bob, angry\","));
	free(csv);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_objects_strings_numbers_and_null),
		cmocka_unit_test(test_faults_of_an_object_are_its_problems),
		cmocka_unit_test(test_malformed_documents_are_refused),
		cmocka_unit_test(test_large_objects_span_chunks),
		cmocka_unit_test_setup_teardown(test_a_bad_object_imports_nothing,
						fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(
			test_export_import_export_gives_the_same_bytes, fixture_setup,
			fixture_teardown),
		cmocka_unit_test_setup_teardown(test_the_json_export_is_exact,
						fixture_setup, fixture_teardown),
	};
	return cmocka_run_group_tests_name("json", tests, NULL, NULL);
}
