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

/* What a builder told of its lists: the unpaired observations' ids and
 * the disagreeing scenes' first members. */
struct told {
	int64_t unpaired[8];
	size_t unpaired_count;
	int64_t start_ms, end_ms;     /* the last scene that disagreed */
	size_t count;
	char first[16], second_value[16];
	size_t disagreements;         /* scenes and fields */
};

/* options.unpaired: notes the observation's id. */
static void tell_unpaired(const struct agreement_unpaired *unpaired, void *data)
{
	struct told *told = data;
	if (told->unpaired_count < 8)
		told->unpaired[told->unpaired_count] = unpaired->id;
	told->unpaired_count++;
}

/* options.scene: notes a scene whose members differ on eyes.direction. */
static void tell_scene(const struct agreement_scene *scene, void *data)
{
	struct told *told = data;
	for (size_t field = 0; field < AGREEMENT_FIELD_COUNT; field++)
		told->disagreements += scene->differs[field];
	if (!scene->differs[DB_KEY_EYES_DIRECTION])
		return;
	told->start_ms = scene->start_ms;
	told->end_ms = scene->end_ms;
	told->count = scene->count;
	snprintf(told->first, sizeof told->first, "%s", scene->members[0].annotator);
	snprintf(told->second_value, sizeof told->second_value, "%s",
		 scene->members[1].values[DB_KEY_EYES_DIRECTION]);
}

/* Runs a builder of options over list[0 .. count), telling into *told. */
static void build(struct agreement_options *options, const struct db_observation *list,
		  size_t count, struct agreement_report *report, struct told *told)
{
	memset(told, 0, sizeof *told);
	options->unpaired = tell_unpaired;
	options->unpaired_data = told;
	options->scene = tell_scene;
	options->scene_data = told;
	struct agreement_builder *builder = agreement_builder_new(options);
	for (size_t i = 0; i < count; i++)
		agreement_builder_add(builder, &list[i]);
	agreement_builder_finish(builder, report);
	agreement_builder_free(builder);
}

/* Each annotator's latest observation of a span is its value; one
 * annotator is no unit; no annotator and deleted ones do not count; an
 * annotator is never twice in a scene. */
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
	struct agreement_options options;
	agreement_options_default(&options);
	struct agreement_report report;
	struct told told;
	build(&options, list, 9, &report, &told);
	assert_int_equal(report.scenes, 2);
	assert_int_equal(report.annotator_count, 2);
	/* ana's 0-2000 overlaps rui's 0-1000 by IoU 0.5, but the scene
	 * already holds ana: it is alone, as is bia's in G. */
	assert_int_equal(report.unpaired_count, 2);
	assert_int_equal(told.unpaired_count, 2);
	assert_int_equal(told.unpaired[0], 3);
	assert_int_equal(told.unpaired[1], 9);
	assert_int_equal(report.superseded, 1);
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
	agreement_report_free(&report);
}

/* ---- end to end ---- */

/* A scratch database with the film and one fixture imported (remove it
 * with scratch_project_remove). */
static void database_with(const char *fixture, struct scratch_project *project)
{
	scratch_project_create(project, true);
	olhar_ok(project->db, "film", "add", "Reliability", NULL);
	char *path = source_path(fixture);
	olhar_ok(project->db, "annotate", "import", path, NULL);
	free(path);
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
	struct scratch_project project;
	database_with("tests/fixtures/compile/krippendorff_nominal.csv", &project);
	const char *db = project.db;
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", NULL), 0);
	assert_non_null(strstr(result.out,
			       "12 scenes, 11 of them logged by two or more of 4 "
			       "annotators (A, B, "
			       "C, D); observations of a film and character are one "
			       "scene when their spans overlap by IoU >= 0.50 "
			       "(--min-overlap).\n"));
	assert_non_null(strstr(result.out,
			       "field                alpha  95% interval        fleiss  "
			       "scenes  values   pairs  note\n"));
	assert_non_null(strstr(result.out, "\neyes.direction       0.743  [0."));
	assert_non_null(strstr(result.out,
			       "emotion          undefined  -                undefined"
			       "      11      40      55  no variation\n"));
	/* Unit 12 has one value: its observation pairs with nobody. */
	assert_non_null(strstr(result.out,
			       "\nUnpaired (1): logged by one annotator, or overlapping "
			       "no other's observation enough:\n  Reliability, "
			       "00:02:00.000-00:02:05.000, B (observation 41); best "
			       "IoU with A 0.00, C 0.00, D 0.00 (--min-overlap 0.50)\n"));
	assert_non_null(strstr(result.out,
			       "\nDisagreements (3), to watch again:\n  Reliability, "
			       "00:00:20.000-00:00:25.000, eyes.direction: A up-left "
			       "(4), B up-left (5), C up (6), D up-left (7)\n"));
	run_result_free(&result);

	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format", "json",
				   NULL), 0);
	cJSON *root = cJSON_Parse(result.out);
	assert_non_null(root);
	assert_int_equal(cJSON_GetObjectItem(root, "scenes")->valueint, 11);
	assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "annotators")), 4);
	assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "fields")),
			 AGREEMENT_FIELD_COUNT);
	const cJSON *direction = json_field(root, "eyes.direction");
	assert_true(three_decimals(cJSON_GetObjectItem(direction, "alpha")->valuedouble, 0.743));
	assert_int_equal(cJSON_GetObjectItem(direction, "values")->valueint, 40);
	assert_int_equal(cJSON_GetObjectItem(direction, "pairs")->valueint, 55);
	assert_true(cJSON_IsNull(cJSON_GetObjectItem(direction, "note")));
	double low = cJSON_GetObjectItem(direction, "alpha_low")->valuedouble;
	double high = cJSON_GetObjectItem(direction, "alpha_high")->valuedouble;
	assert_true(low < 0.743 && 0.743 < high && high <= 1.0);
	assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(direction, "cohen_kappa")),
			 6);
	const cJSON *emotion = json_field(root, "emotion");
	assert_true(cJSON_IsNull(cJSON_GetObjectItem(emotion, "alpha")));
	assert_true(cJSON_IsNull(cJSON_GetObjectItem(emotion, "fleiss_kappa")));
	assert_string_equal(cJSON_GetObjectItem(emotion, "note")->valuestring, "no variation");
	assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "unpaired")), 1);
	assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "disagreements")), 3);
	cJSON_Delete(root);
	run_result_free(&result);

	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format=csv",
				   NULL), 0);
	static const char csv_start[] =
		"field,alpha,alpha_low,alpha_high,fleiss_kappa,scenes,values,pairs,"
		"note,kappa A/B,kappa A/C,kappa A/D,kappa B/C,kappa B/D,kappa C/D\n"
		"brows.inner.l,undefined,,,undefined,11,40,55,no variation,undefined,"
		"undefined,undefined,undefined,undefined,undefined\n";
	assert_true(strncmp(result.out, csv_start, strlen(csv_start)) == 0);
	assert_non_null(strstr(result.out, "\neyes.direction,0.743421052631579,0."));
	run_result_free(&result);

	/* --key: that key alone, with its coincidences: Krippendorff's own
	 * for this data, n_c = 9, 13, 10, 5, 3. */
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--key",
				   "eyes.direction", NULL), 0);
	assert_non_null(strstr(result.out,
			       "\nCoincidences of eyes.direction (Krippendorff): every "
			       "two values of two annotators in one scene, counted both "
			       "ways, each 1/(annotators of the scene - 1):\n"
			       "             left  up-left       up up-right    right    total\n"
			       "left            7     1.33    0.333    0.333        0        9\n"
			       "up-left      1.33       10     1.33    0.333        0       13\n"
			       "up          0.333     1.33        8    0.333        0       10\n"
			       "up-right    0.333    0.333    0.333        4        0        5\n"
			       "right           0        0        0        0        3        3\n"));
	assert_null(strstr(result.out, "brows.inner.l"));
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--key",
				   "eyes.directoin", NULL), 2);
	assert_string_equal(result.err, "olhar: --key: unknown key 'eyes.directoin'; "
					"did you mean 'eyes.direction'? (allowed: one "
					"of the 19 keys, such as eyes.direction, or "
					"role or emotion)\n");
	run_result_free(&result);
	/* The same database and seed give the same interval; another seed
	 * another. */
	char *first = NULL, *again = NULL, *other = NULL;
	const char *argv[] = { "--db", db, "agreement", "--format", "csv", "--key",
			       "eyes.direction", "--bootstrap", "25", "--seed", "7",
			       NULL };
	assert_int_equal(run_olhar_argv(&result, NULL, argv), 0);
	first = xstrdup(result.out);
	run_result_free(&result);
	assert_int_equal(run_olhar_argv(&result, NULL, argv), 0);
	again = xstrdup(result.out);
	run_result_free(&result);
	argv[10] = "8";
	assert_int_equal(run_olhar_argv(&result, NULL, argv), 0);
	other = xstrdup(result.out);
	run_result_free(&result);
	assert_string_equal(first, again);
	assert_string_not_equal(first, other);
	free(first);
	free(again);
	free(other);
	scratch_project_remove(&project);
}

/* The binary example logged as the emotion label of two annotators. */
static void test_cli_binary_example(void **state)
{
	(void)state;
	struct scratch_project project;
	database_with("tests/fixtures/compile/krippendorff_binary.csv", &project);
	const char *db = project.db;
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format", "json",
				   NULL), 0);
	cJSON *root = cJSON_Parse(result.out);
	const cJSON *emotion = json_field(root, "emotion");
	assert_true(three_decimals(cJSON_GetObjectItem(emotion, "alpha")->valuedouble, 0.095));
	assert_int_equal(cJSON_GetObjectItem(emotion, "scenes")->valueint, 10);
	cJSON_Delete(root);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--key",
				   "emotion", NULL), 0);
	assert_non_null(strstr(result.out, "\nemotion              0.095  [-"));
	run_result_free(&result);
	scratch_project_remove(&project);
}

/* No scene with two annotators: one sentence; bad options are usage
 * errors. */
static void test_cli_nothing_pairable(void **state)
{
	(void)state;
	struct scratch_project project;
	scratch_project_create(&project, true);
	const char *db = project.db;
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", NULL), 0);
	assert_string_equal(result.out,
			    "No scene was logged by two or more annotators: 0 "
			    "observations by 0 annotators, and observations of a "
			    "film and character are one scene when their spans "
			    "overlap by IoU >= 0.50 (--min-overlap), so there is no "
			    "agreement to measure yet.\n");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "film", "add", "Up", NULL),
			 0);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result,
				   "film,start,end,emotion,annotator\n"
				   "Up,00:00:01,00:00:02,joy,ana\n"
				   "Up,00:00:03,00:00:04,joy,rui\n",
				   "--db", db, "annotate", "import", "-", NULL),
			 0);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", NULL), 0);
	assert_string_equal(result.out,
			    "No scene was logged by two or more annotators: 2 "
			    "observations by 2 annotators, and observations of a "
			    "film and character are one scene when their spans "
			    "overlap by IoU >= 0.50 (--min-overlap), so there is no "
			    "agreement to measure yet.\n\n"
			    "Unpaired (2): logged by one annotator, or overlapping no "
			    "other's observation enough:\n"
			    "  Up, 00:00:01.000-00:00:02.000, ana (observation 1); best "
			    "IoU with rui 0.00 (--min-overlap 0.50)\n"
			    "  Up, 00:00:03.000-00:00:04.000, rui (observation 2); best "
			    "IoU with ana 0.00 (--min-overlap 0.50)\n");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format",
				   "json", NULL), 0);
	cJSON *root = cJSON_Parse(result.out);
	assert_string_equal(cJSON_GetObjectItem(root, "note")->valuestring,
			    "no scene was logged by two or more annotators");
	assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "unpaired")), 2);
	cJSON_Delete(root);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format", "xml",
				   NULL), 2);
	assert_string_equal(result.err, "olhar: --format: unknown format 'xml'; allowed: "
					"table, csv, json\n");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement", "--format", "jsn",
				   NULL), 2);
	assert_string_equal(result.err, "olhar: --format: unknown format 'jsn'; allowed: "
					"table, csv, json; did you mean 'json'?\n");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement",
				   "--min-overlap", "0", NULL), 2);
	assert_string_equal(result.err, "olhar: --min-overlap: 0 is out of range; "
					"allowed: more than 0 and at most 1 (the share "
					"of two spans' union they must share, such as "
					"0.5)\n");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "agreement",
				   "--bootstrap", "-1", NULL), 2);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "agreement", "--help", NULL), 0);
	assert_non_null(strstr(result.out, "usage: olhar agreement [--format "
					   "table|csv|json] [--min-overlap X] [--key "
					   "KEY] [--bootstrap N] [--seed S] [--units] "
					   "[--consensus] [-o FILE]\n"));
	run_result_free(&result);
	scratch_project_remove(&project);
}

/* Cohen's kappa against Cohen's own example (1960, Table 2b, p. 45: 200
 * cases, p_o = .70, p_c = .41, kappa = .29 / .59). */
static void test_cohen_1960(void **state)
{
	(void)state;
	const int64_t table[9] = { 88, 14, 18, 10, 40, 10, 2, 6, 12 };
	double kappa = 0;
	assert_true(agreement_cohen_kappa(table, 3, &kappa));
	assert_true(fabs(kappa - 0.29 / 0.59) < 1e-12);
	assert_true(three_decimals(kappa, 0.492));
	/* Perfect, and undefined when both coders always give one value. */
	const int64_t perfect[4] = { 5, 0, 0, 7 };
	assert_true(agreement_cohen_kappa(perfect, 2, &kappa));
	assert_true(kappa == 1.0);
	const int64_t constant[4] = { 9, 0, 0, 0 };
	assert_false(agreement_cohen_kappa(constant, 2, &kappa));
	const int64_t empty[4] = { 0, 0, 0, 0 };
	assert_false(agreement_cohen_kappa(empty, 2, &kappa));
}

/* Fleiss' kappa against Fleiss' own table (1971, Table 1: 30 patients,
 * 6 psychiatrists each, 5 diagnoses; kappa = .430). Each row counts the
 * psychiatrists who gave depression, personality disorder,
 * schizophrenia, neurosis, other. */
static void test_fleiss_1971(void **state)
{
	(void)state;
	static const int64_t counts[30 * 5] = {
		0, 0, 0, 6, 0, 0, 3, 0, 0, 3, 0, 1, 4, 0, 1, 0, 0, 0, 0, 6,
		0, 3, 0, 3, 0, 2, 0, 4, 0, 0, 0, 0, 4, 0, 2, 2, 0, 3, 1, 0,
		2, 0, 0, 4, 0, 0, 0, 0, 0, 6, 1, 0, 0, 5, 0, 1, 1, 0, 4, 0,
		0, 3, 3, 0, 0, 1, 0, 0, 5, 0, 0, 2, 0, 3, 1, 0, 0, 5, 0, 1,
		3, 0, 0, 1, 2, 5, 1, 0, 0, 0, 0, 2, 0, 4, 0, 1, 0, 2, 0, 3,
		0, 0, 0, 0, 6, 0, 1, 0, 5, 0, 0, 2, 0, 1, 3, 2, 0, 0, 4, 0,
		1, 0, 0, 4, 1, 0, 5, 0, 1, 0, 4, 0, 0, 0, 2, 0, 2, 0, 4, 0,
		1, 0, 5, 0, 0, 0, 0, 0, 0, 6,
	};
	double kappa = 0;
	assert_true(agreement_fleiss_kappa(counts, 30, 5, &kappa));
	assert_true(three_decimals(kappa, 0.430));
	/* The same patients as units of the accumulator, the psychiatrists
	 * as coders: Fleiss' kappa comes with alpha. */
	struct agreement_accumulator accumulator;
	agreement_accumulator_init(&accumulator);
	for (int u = 0; u < 30; u++) {
		int unit[6];
		size_t at = 0;
		for (int c = 0; c < 5; c++)
			for (int k = 0; k < counts[u * 5 + c]; k++)
				unit[at++] = c;
		assert_int_equal(at, 6);
		agreement_accumulator_add_unit(&accumulator, unit, 6);
	}
	struct agreement_figure figure;
	agreement_accumulator_figure(&accumulator, &figure);
	agreement_accumulator_free(&accumulator);
	assert_true(figure.fleiss);
	assert_true(fabs(figure.fleiss_kappa - kappa) < 1e-12);
}

/* Krippendorff's bootstrap: the same seed the same interval; perfect
 * agreement [1, 1]; the distribution centred where the algorithm puts it. */
static void test_bootstrap(void **state)
{
	(void)state;
	struct agreement_accumulator accumulator;
	agreement_accumulator_init(&accumulator);
	int64_t sizes[5] = { 0 };
	for (int unit = 0; unit < 12; unit++) {
		int values[4];
		size_t count = 0;
		for (int coder = 0; coder < 4; coder++)
			if (nominal_matrix[coder * 12 + unit] != M)
				values[count++] = nominal_matrix[coder * 12 + unit];
		agreement_accumulator_add_unit(&accumulator, values, count);
		if (count >= 2)
			sizes[count]++;
	}
	struct agreement_figure figure, again;
	agreement_accumulator_figure(&accumulator, &figure);
	again = figure;
	agreement_bootstrap(&accumulator, sizes, 5, 20000, 42, &figure);
	agreement_bootstrap(&accumulator, sizes, 5, 20000, 42, &again);
	assert_true(figure.interval);
	assert_true(figure.alpha_low == again.alpha_low &&
		    figure.alpha_high == again.alpha_high);
	assert_true(figure.alpha_low < figure.alpha && figure.alpha < figure.alpha_high);
	assert_true(figure.alpha_high <= 1.0 && figure.alpha_low >= -1.0);
	assert_int_equal(figure.resamples, 20000);
	/* Each draw disagrees with probability D / N_o = 10 / 55 here; the
	 * resamples' mean is 1 - (D / N_o) Σ_m units_m (m choose 2) 2 / (n
	 * D_e (m - 1)) = 1 - (D / N_o) Σ_m units_m m / (n D_e). D = 12: units
	 * 2 and 8 have 3 disagreeing pairs, unit 6 all 6. */
	double p = (double)accumulator.disagreeing_pairs / (double)accumulator.pairs;
	assert_int_equal(accumulator.disagreeing_pairs, 12);
	double mean_expected = 1.0;
	for (int m = 2; m < 5; m++)
		mean_expected -= p * (double)(sizes[m] * m) /
				 (40.0 * figure.expected_disagreement);
	double sum = 0;
	for (int seed = 0; seed < 200; seed++) {
		struct agreement_figure one = figure;
		agreement_bootstrap(&accumulator, sizes, 5, 1, (uint64_t)seed, &one);
		sum += one.alpha_low;
	}
	assert_true(fabs(sum / 200 - mean_expected) < 0.03);
	agreement_accumulator_free(&accumulator);
	/* Perfect agreement: every resample is 1. */
	const int perfect[2 * 3] = { 1, 2, 3, 1, 2, 3 };
	agreement_accumulator_init(&accumulator);
	for (int unit = 0; unit < 3; unit++) {
		int values[2] = { perfect[unit], perfect[3 + unit] };
		agreement_accumulator_add_unit(&accumulator, values, 2);
	}
	int64_t pairs_of[3] = { 0, 0, 3 };
	agreement_accumulator_figure(&accumulator, &figure);
	agreement_bootstrap(&accumulator, pairs_of, 3, 1000, 1, &figure);
	assert_true(figure.alpha_low == 1.0 && figure.alpha_high == 1.0);
	agreement_accumulator_free(&accumulator);
}

/* Spans a few hundred ms apart are one scene; a span that overlaps too
 * little is alone; each scene keeps every two of its spans overlapping. */
static void test_overlapping_spans_pair(void **state)
{
	(void)state;
	struct db_observation list[8];
	list[0] = coded("F", 62500, 64000, "ana", 1, 3);   /* IoU with rui: 0.75 */
	list[1] = coded("F", 62000, 64000, "rui", 2, 3);
	list[2] = coded("F", 62300, 63900, "bia", 3, 5);   /* differs: listed */
	list[3] = coded("F", 70000, 72000, "ana", 4, 1);
	list[4] = coded("F", 71500, 75000, "rui", 5, 1);   /* IoU 0.1: alone */
	list[5] = coded("F", 90000, 91000, "ana", 6, 2);
	list[6] = coded("F", 90000, 91000, "ana", 7, 2);   /* two of ana: one */
	list[7] = coded("F", 90100, 91000, "bia", 8, 2);
	struct agreement_options options;
	agreement_options_default(&options);
	options.resamples = 0;
	options.key = DB_KEY_EYES_DIRECTION;
	struct agreement_report report;
	struct told told;
	build(&options, list, 8, &report, &told);
	assert_int_equal(report.scenes, 2);
	assert_int_equal(report.superseded, 1);
	assert_int_equal(report.unpaired_count, 2);
	assert_int_equal(told.unpaired_count, 2);
	assert_int_equal(told.unpaired[0], 4);
	assert_int_equal(told.unpaired[1], 5);
	const struct agreement_figure *direction = &report.fields[DB_KEY_EYES_DIRECTION];
	assert_int_equal(direction->units, 2);
	assert_int_equal(direction->values, 5);
	/* Listed: eyes.direction only (--key); the scene's values of the
	 * other fields agree anyway. */
	assert_int_equal(report.disagreement_count, 1);
	assert_int_equal(told.disagreements, 1);
	assert_int_equal(told.start_ms, 62000);
	assert_int_equal(told.end_ms, 64000);
	assert_int_equal(told.count, 3);
	/* Members by annotator name: ana, bia, rui. */
	assert_string_equal(told.first, "ana");
	assert_string_equal(told.second_value, "right");
	/* Cohen's kappa of each pair that shared a scene. */
	assert_int_equal(report.pair_count, 3);
	assert_int_equal(report.pairs[0].units, 2);  /* ana/bia */
	agreement_report_free(&report);
	/* Stricter, the first scene splits: ana and rui overlap by 0.75. */
	options.min_overlap = 0.8;
	build(&options, list, 8, &report, &told);
	/* bia's 62300-63900 overlaps ana's by 1400/1700 (first) and rui's
	 * by 0.8, but rui and ana only by 0.75: rui is left alone. */
	assert_int_equal(report.scenes, 2);
	assert_int_equal(report.unpaired_count, 3);
	assert_int_equal(told.unpaired[0], 2);
	agreement_report_free(&report);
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
		cmocka_unit_test(test_cohen_1960),
		cmocka_unit_test(test_fleiss_1971),
		cmocka_unit_test(test_bootstrap),
		cmocka_unit_test(test_overlapping_spans_pair),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
