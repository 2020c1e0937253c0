/*
 * Krippendorff's alpha (compile/alpha.c, compile/agreement.c) against the
 * worked examples of K. Krippendorff, "Computing Krippendorff's
 * Alpha-Reliability" (2011): nominal data with missing values (4 observers
 * × 12 units, alpha = 0.743) and binary data (2 observers × 10 units,
 * alpha = 0.095); undefined figures; scenes and annotators; and olhar
 * agreement end to end in its three formats.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <cmocka.h>

#include "compile/compile.h"
#include "tests/harness.h"

#define M (-1) /* a missing value */

/* Krippendorff's reliability data matrix C: observers A-D × units 1-12. */
static const int nominal_matrix[4 * 12] = {
	1, 2, 3, 3, 2, 1, 4, 1, 2, M, M, M, /* A */
	1, 2, 3, 3, 2, 2, 4, 1, 2, 5, M, 3, /* B */
	M, 3, 3, 3, 2, 3, 4, 2, 2, 5, 1, M, /* C */
	1, 2, 3, 3, 2, 4, 4, 1, 2, 5, 1, M, /* D */
};

/* His binary matrix A: observers A, B × units 1-10. */
static const int binary_matrix[2 * 10] = {
	0, 1, 0, 0, 0, 0, 0, 0, 1, 0,
	1, 1, 1, 0, 0, 1, 0, 0, 0, 0,
};

/* True when a and b agree to three decimals. */
static bool three_decimals(double a, double b)
{
	return fabs(a - b) < 0.0005;
}

/* Nominal, 4 × 12 with missing values: alpha = 0.743 from 40 pairable
 * values in 11 units (unit 12 has one value only). */
static void test_nominal_worked_example(void **state)
{
	(void)state;
	struct agreement_figure figure;
	agreement_alpha_matrix(nominal_matrix, 4, 12, &figure);
	assert_true(figure.defined);
	assert_true(three_decimals(figure.alpha, 0.743));
	assert_true(fabs(figure.alpha - (1.0 - 39.0 * 10.0 / 1520.0)) < 1e-12);
	assert_int_equal(figure.units, 11);
	assert_int_equal(figure.values, 40);
	assert_int_equal(figure.pairs, 55);
}

/* Binary, 2 × 10: alpha = 0.095. */
static void test_binary_worked_example(void **state)
{
	(void)state;
	struct agreement_figure figure;
	agreement_alpha_matrix(binary_matrix, 2, 10, &figure);
	assert_true(figure.defined);
	assert_true(three_decimals(figure.alpha, 0.095));
	assert_int_equal(figure.units, 10);
	assert_int_equal(figure.values, 20);
	assert_int_equal(figure.pairs, 10);
}

/* Perfect agreement is 1; undefined without variation or pairable
 * values, never 0 or NaN. */
static void test_perfect_and_undefined(void **state)
{
	(void)state;
	struct agreement_figure figure;
	const int perfect[2 * 3] = { 1, 2, 3, 1, 2, 3 };
	agreement_alpha_matrix(perfect, 2, 3, &figure);
	assert_true(figure.defined);
	assert_true(figure.alpha == 1.0);

	const int same[3 * 2] = { 4, 4, 4, 4, 4, M };
	agreement_alpha_matrix(same, 3, 2, &figure);
	assert_false(figure.defined);
	assert_int_equal(figure.values, 5);
	assert_string_equal(agreement_undefined_reason(&figure), "no variation");

	const int lonely[2 * 3] = { 1, M, 2, M, 3, M };
	agreement_alpha_matrix(lonely, 2, 3, &figure);
	assert_false(figure.defined);
	assert_int_equal(figure.values, 0);
	assert_int_equal(figure.units, 0);
	assert_string_equal(agreement_undefined_reason(&figure), "no pairable value");

	agreement_alpha_matrix(NULL, 0, 0, &figure);
	assert_false(figure.defined);
}

/* The accumulator takes units one by one, values in any order. */
static void test_accumulator_units(void **state)
{
	(void)state;
	struct agreement_accumulator accumulator;
	agreement_accumulator_init(&accumulator);
	for (int unit = 0; unit < 12; unit++) {
		int values[4];
		size_t count = 0;
		for (int coder = 3; coder >= 0; coder--)
			if (nominal_matrix[coder * 12 + unit] != M)
				values[count++] = nominal_matrix[coder * 12 + unit] + 100;
		agreement_accumulator_add_unit(&accumulator, values, count);
	}
	struct agreement_figure figure;
	agreement_accumulator_figure(&accumulator, &figure);
	assert_true(three_decimals(figure.alpha, 0.743));
	agreement_accumulator_free(&accumulator);
}

/* An observation for the builder. */
static struct db_observation coded(const char *film, int64_t start, int64_t end,
				   const char *annotator, int64_t id, int direction)
{
	struct db_observation made;
	memset(&made, 0, sizeof made);
	made.id = id;
	made.film = (char *)film;
	made.character = (char *)"";
	made.annotator = (char *)annotator;
	made.emotion = (char *)"anger";
	made.notes = (char *)"";
	made.start_ms = start;
	made.end_ms = end;
	made.values[DB_KEY_EYES_DIRECTION] = direction;
	return made;
}

/* Scenes are film, character, start and end; each annotator's latest
 * observation of a scene is its value; one annotator is no unit; no
 * annotator and deleted ones do not count. */
static void test_builder_scenes(void **state)
{
	(void)state;
	struct db_observation list[9];
	list[0] = coded("F", 0, 1000, "ana", 1, 1);
	list[1] = coded("F", 0, 1000, "rui", 2, 2);
	list[2] = coded("F", 0, 2000, "ana", 3, 3);  /* another scene: end differs */
	list[3] = coded("F", 0, 1000, "ana", 4, 2);  /* ana's latest of scene 1 */
	list[4] = coded("F", 0, 1000, "", 5, 5);     /* no annotator */
	list[5] = coded("F", 5000, 6000, "ana", 6, 1);
	list[6] = coded("F", 5000, 6000, "rui", 7, 1);
	list[7] = coded("F", 5000, 6000, "bia", 8, 4);
	list[7].deleted = true;
	list[8] = coded("G", 5000, 6000, "bia", 9, 4); /* alone */
	struct agreement_builder *builder = agreement_builder_new();
	for (int i = 0; i < 9; i++)
		agreement_builder_add(builder, &list[i]);
	struct agreement_report report;
	agreement_builder_finish(builder, &report);
	agreement_builder_free(builder);
	assert_int_equal(report.scenes, 2);
	assert_int_equal(report.annotators, 2);
	const struct agreement_figure *direction = &report.fields[DB_KEY_EYES_DIRECTION];
	assert_int_equal(direction->units, 2);
	assert_int_equal(direction->values, 4);
	/* Both scenes agree (up-left twice, left twice): alpha 1. */
	assert_true(direction->defined);
	assert_true(direction->alpha == 1.0);
	assert_false(report.fields[DB_KEY_BROWS_INNER_L].defined);
	assert_string_equal(agreement_field_name(DB_KEY_EYES_DIRECTION), "eyes.direction");
	assert_string_equal(agreement_field_name(DB_KEY_COUNT), "role");
	assert_string_equal(agreement_field_name(DB_KEY_COUNT + 1), "emotion");
}

/* ---- end to end ---- */

/* A scratch database with the film and one fixture imported; returns
 * the folder (caller removes and frees) and sets *db. */
static char *database_with(const char *fixture, char **db)
{
	char *dir = scratch_dir();
	*db = path_join(dir, "olhar.db");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", *db, "db", "init", NULL), 0);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", *db, "film", "add", "Reliability",
				   NULL), 0);
	run_result_free(&result);
	char *path = source_path(fixture);
	run_olhar(&result, NULL, "--db", *db, "annotate", "import", path, NULL);
	if (result.status != 0)
		fail_msg("import of %s: %s", fixture, result.err);
	run_result_free(&result);
	free(path);
	return dir;
}

/* The field object named name in agreement's JSON. */
static const cJSON *json_field(const cJSON *root, const char *name)
{
	const cJSON *item;
	cJSON_ArrayForEach(item, cJSON_GetObjectItem(root, "fields"))
		if (strcmp(cJSON_GetObjectItem(item, "field")->valuestring, name) == 0)
			return item;
	fail_msg("no field %s", name);
	return NULL;
}

/* The nominal example logged as eyes.direction by four annotators. */
static void test_cli_nominal_example(void **state)
{
	(void)state;
	char *db;
	char *dir = database_with("tests/fixtures/compile/krippendorff_nominal.csv", &db);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", NULL), 0);
	assert_non_null(strstr(result.out,
			       "Krippendorff's alpha (nominal) over 11 scenes observed by "
			       "two or more annotators (4 annotators)\n"
			       "field                alpha  scenes  values   pairs  note\n"));
	assert_non_null(strstr(result.out,
			       "eyes.direction       0.743      11      40      55  \n"));
	assert_non_null(strstr(result.out,
			       "emotion          undefined      11      40      55  no variation\n"));
	assert_non_null(strstr(result.out,
			       "brows.inner.l    undefined      11      40      55  no variation\n"));
	run_result_free(&result);

	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format", "json",
				   NULL), 0);
	cJSON *root = cJSON_Parse(result.out);
	assert_non_null(root);
	assert_int_equal(cJSON_GetObjectItem(root, "scenes")->valueint, 11);
	assert_int_equal(cJSON_GetObjectItem(root, "annotators")->valueint, 4);
	assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "fields")),
			 AGREEMENT_FIELD_COUNT);
	const cJSON *direction = json_field(root, "eyes.direction");
	assert_true(three_decimals(cJSON_GetObjectItem(direction, "alpha")->valuedouble, 0.743));
	assert_int_equal(cJSON_GetObjectItem(direction, "values")->valueint, 40);
	assert_int_equal(cJSON_GetObjectItem(direction, "pairs")->valueint, 55);
	assert_true(cJSON_IsNull(cJSON_GetObjectItem(direction, "note")));
	const cJSON *emotion = json_field(root, "emotion");
	assert_true(cJSON_IsNull(cJSON_GetObjectItem(emotion, "alpha")));
	assert_string_equal(cJSON_GetObjectItem(emotion, "note")->valuestring, "no variation");
	cJSON_Delete(root);
	run_result_free(&result);

	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format=csv",
				   NULL), 0);
	static const char csv_start[] = "field,alpha,scenes,values,pairs,note\n"
					"brows.inner.l,undefined,11,40,55,no variation\n";
	assert_true(strncmp(result.out, csv_start, strlen(csv_start)) == 0);
	assert_non_null(strstr(result.out, "\neyes.direction,0.743421052631579,11,40,55,\n"));
	run_result_free(&result);
	scratch_remove(dir);
	free(dir);
	free(db);
}

/* The binary example logged as the emotion label of two annotators. */
static void test_cli_binary_example(void **state)
{
	(void)state;
	char *db;
	char *dir = database_with("tests/fixtures/compile/krippendorff_binary.csv", &db);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format", "json",
				   NULL), 0);
	cJSON *root = cJSON_Parse(result.out);
	const cJSON *emotion = json_field(root, "emotion");
	assert_true(three_decimals(cJSON_GetObjectItem(emotion, "alpha")->valuedouble, 0.095));
	assert_int_equal(cJSON_GetObjectItem(emotion, "scenes")->valueint, 10);
	cJSON_Delete(root);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", NULL), 0);
	assert_non_null(strstr(result.out,
			       "emotion              0.095      10      20      10  \n"));
	run_result_free(&result);
	scratch_remove(dir);
	free(dir);
	free(db);
}

/* No scene with two annotators: every figure undefined, "no pairable
 * value"; a bad --format is a usage error. */
static void test_cli_nothing_pairable(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *db = path_join(dir, "olhar.db");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "db", "init", NULL), 0);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", NULL), 0);
	assert_non_null(strstr(result.out, "over 0 scenes observed by two or more "
					   "annotators (0 annotators)\n"));
	assert_non_null(strstr(result.out,
			       "emotion          undefined       0       0       0  no pairable value\n"));
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format", "xml",
				   NULL), 2);
	assert_string_equal(result.err, "olhar: --format: unknown format 'xml'; allowed: "
					"table, csv, json\n");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format", "jsn",
				   NULL), 2);
	assert_non_null(strstr(result.err, "did you mean 'json'?"));
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "agreement", "--help", NULL), 0);
	assert_non_null(strstr(result.out, "usage: olhar agreement [--format table|csv|json]\n"));
	run_result_free(&result);
	scratch_remove(dir);
	free(dir);
	free(db);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_nominal_worked_example),
		cmocka_unit_test(test_binary_worked_example),
		cmocka_unit_test(test_perfect_and_undefined),
		cmocka_unit_test(test_accumulator_units),
		cmocka_unit_test(test_builder_scenes),
		cmocka_unit_test(test_cli_nominal_example),
		cmocka_unit_test(test_cli_binary_example),
		cmocka_unit_test(test_cli_nothing_pairable),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
