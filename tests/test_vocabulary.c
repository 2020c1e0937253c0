/*
 * The vocabulary as the annotate module matches it: key values, roles,
 * intensities, column names, KEY=VALUE words, and whole records checked
 * against a database (films, emotions with their Portuguese aliases and
 * accents, timecodes at the film's fps, uuids, names).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "annotate/annotate.h"
#include "tests/harness.h"

static void test_key_values_match_in_any_case(void **state)
{
	(void)state;
	struct olhar_error err = { OLHAR_OK, "" };
	int value = -1;
	assert_int_equal(annotate_key_value_parse(DB_KEY_EYES_DIRECTION, "up-left",
						  &value, &err), OLHAR_OK);
	assert_int_equal(value, 2);
	assert_int_equal(annotate_key_value_parse(DB_KEY_EYES_DIRECTION, " UP ",
						  &value, &err), OLHAR_OK);
	assert_int_equal(value, 3);
	assert_int_equal(annotate_key_value_parse(DB_KEY_EYES_DIRECTION, "",
						  &value, &err), OLHAR_OK);
	assert_int_equal(value, 0);
	assert_int_equal(annotate_key_value_parse(DB_KEY_BROWS_INNER_L, "Down",
						  &value, &err), OLHAR_OK);
	assert_int_equal(value, 2);
	assert_int_equal(annotate_key_value_parse(DB_KEY_EYES_FREQUENCY,
						  "fixation", &value, &err),
			 OLHAR_OK);
	assert_int_equal(value, 3);
}

/* A value written as the vocabulary writes it is read without trimming,
 * folding case or looking at aliases, which holds only while no two
 * values of a key differ by case alone and no alias is a value. */
static void test_values_as_written_are_read_directly(void **state)
{
	(void)state;
	struct olhar_error err = { OLHAR_OK, "" };
	for (int k = 0; k < DB_KEY_COUNT; k++) {
		const struct db_key_info *key = db_key_info((enum db_key)k);
		for (int v = 0; v < key->value_count; v++) {
			const char *name = key->values[v];
			assert_null(db_key_value_alias((enum db_key)k, name,
						       strlen(name)));
			for (int w = 0; w < v; w++)
				assert_int_not_equal(strcasecmp(name, key->values[w]), 0);
			int value = -1;
			assert_int_equal(annotate_key_value_parse((enum db_key)k, name,
								  &value, &err),
					 OLHAR_OK);
			assert_int_equal(value, v);
		}
	}
	for (int r = 0; r < DB_ROLE_COUNT; r++) {
		for (int w = 0; w < r; w++)
			assert_int_not_equal(strcasecmp(db_roles[r], db_roles[w]), 0);
		int role = -1;
		assert_int_equal(annotate_role_parse(db_roles[r], &role, &err), OLHAR_OK);
		assert_int_equal(role, r);
	}
	/* The alias, and a value that begins as another does. */
	int value = -1;
	assert_int_equal(annotate_key_value_parse(DB_KEY_EYES_DIRECTION,
						  "interlocutor", &value, &err),
			 OLHAR_OK);
	assert_int_equal(value, 9);
	assert_int_equal(annotate_key_value_parse(DB_KEY_EYES_DIRECTION, "up-",
						  &value, &err),
			 OLHAR_INVALID);
}

static void test_a_misspelt_value_gets_a_suggestion(void **state)
{
	(void)state;
	struct olhar_error err = { OLHAR_OK, "" };
	int value = -1;
	assert_int_equal(annotate_key_value_parse(DB_KEY_EYES_DIRECTION, "upleft",
						  &value, &err), OLHAR_INVALID);
	assert_string_equal(err.message,
			    "unknown value 'upleft'; did you mean 'up-left'? "
			    "(allowed: default, left, up-left, up, up-right, "
			    "right, down-right, down, down-left, partner)");
	assert_int_equal(value, -1);
	assert_int_equal(annotate_key_value_parse(DB_KEY_LIDS_UPPER_R, "sideways",
						  &value, &err), OLHAR_INVALID);
	assert_string_equal(err.message, "unknown value 'sideways' (allowed: "
					 "default, raised, lowered)");
	/* A value of another key is not one of this key's. */
	assert_int_equal(annotate_key_value_parse(DB_KEY_HEAD_YAW, "up", &value,
						  &err), OLHAR_INVALID);
}

static void test_roles_and_intensities(void **state)
{
	(void)state;
	struct olhar_error err = { OLHAR_OK, "" };
	int role = -1;
	assert_int_equal(annotate_role_parse("Listening", &role, &err), OLHAR_OK);
	assert_int_equal(role, 2);
	assert_int_equal(annotate_role_parse("", &role, &err), OLHAR_OK);
	assert_int_equal(role, 0);
	assert_int_equal(annotate_role_parse("talkin", &role, &err), OLHAR_INVALID);
	assert_string_equal(err.message,
			    "unknown role 'talkin'; did you mean 'talking'? "
			    "(allowed: unknown, talking, listening, silent)");
	bool has = true;
	double intensity = -1;
	assert_int_equal(annotate_intensity_parse("", &has, &intensity, &err),
			 OLHAR_OK);
	assert_false(has);
	assert_int_equal(annotate_intensity_parse(" 0.8 ", &has, &intensity, &err),
			 OLHAR_OK);
	assert_true(has);
	assert_true(intensity == 0.8);
	assert_int_equal(annotate_intensity_parse("1", &has, &intensity, &err),
			 OLHAR_OK);
	assert_true(intensity == 1.0);
	assert_int_equal(annotate_intensity_parse("1.5", &has, &intensity, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message, "1.5 is out of [0, 1]");
	assert_int_equal(annotate_intensity_parse("-0.1", &has, &intensity, &err),
			 OLHAR_INVALID);
	assert_int_equal(annotate_intensity_parse("strong", &has, &intensity,
						  &err), OLHAR_INVALID);
	assert_string_equal(err.message, "'strong' is not a decimal number "
					 "(allowed: empty, or a number in [0, 1] "
					 "such as 0.25)");
	assert_int_equal(annotate_intensity_parse("nan", &has, &intensity, &err),
			 OLHAR_INVALID);
	/* A comma with a point, or two commas, could be read two ways. */
	static const char *const ambiguous[] = { "1.000,5", "0,5.0", "0,2,5" };
	for (size_t i = 0; i < sizeof ambiguous / sizeof ambiguous[0]; i++) {
		assert_int_equal(annotate_intensity_parse(ambiguous[i], &has,
							  &intensity, &err),
				 OLHAR_INVALID);
		char wanted[128];
		snprintf(wanted, sizeof wanted, "'%s' could be read two ways; use "
			 "a point for the decimals and no thousands separator, "
			 "such as 0.25", ambiguous[i]);
		assert_string_equal(err.message, wanted);
	}
	/* Only decimal numbers: strtod's hexadecimal floats, infinities and
	 * NaNs, and numbers beyond a double, are refused. */
	static const char *const not_decimal[] = {
		"0x1p-2", "0X.8", "0x0", "inf", "-inf", "infinity", "nan(1)",
		"1e400", "-1e400", "1e", ".", "+", "1.2.3", "1e+", "0.5 0.5",
	};
	for (size_t i = 0; i < sizeof not_decimal / sizeof not_decimal[0]; i++) {
		assert_int_equal(annotate_intensity_parse(not_decimal[i], &has,
							  &intensity, &err),
				 OLHAR_INVALID);
		assert_non_null(strstr(err.message, "is not a decimal number"));
	}
	static const char *const decimal[] = { "0.25", ".5", "1.", "+0.5",
					       "2.5e-1", "25E-2", "0", "1",
					       "0,25", ",5", "2,5e-1", "1," };
	static const double values[] = { 0.25, 0.5, 1, 0.5, 0.25, 0.25, 0, 1,
					 0.25, 0.5, 0.25, 1 };
	for (size_t i = 0; i < sizeof decimal / sizeof decimal[0]; i++) {
		assert_int_equal(annotate_intensity_parse(decimal[i], &has,
							  &intensity, &err),
				 OLHAR_OK);
		assert_true(has && intensity == values[i]);
	}
	assert_int_equal(annotate_intensity_parse("0.5x", &has, &intensity, &err),
			 OLHAR_INVALID);
}

static void test_column_names(void **state)
{
	(void)state;
	struct olhar_error err = { OLHAR_OK, "" };
	assert_int_equal(ANNOTATE_COLUMN_COUNT, 38);
	assert_string_equal(annotate_column_name(ANNOTATE_COLUMN_START_S),
			    "start_s");
	assert_string_equal(annotate_column_name(ANNOTATE_COLUMN_FILM_STYLE),
			    "film_style");
	assert_string_equal(annotate_column_name(ANNOTATE_COLUMN_FILM), "film");
	assert_string_equal(annotate_column_name(ANNOTATE_COLUMN_KEYS),
			    "brows.inner.l");
	assert_string_equal(annotate_column_name(ANNOTATE_COLUMN_NOTES), "notes");
	assert_string_equal(annotate_column_name(ANNOTATE_COLUMN_KEYS +
						 DB_KEY_HEAD_ROLL),
			    "head.roll");
	/* Every name finds its own column, and no two are alike. */
	for (int c = 0; c < ANNOTATE_COLUMN_COUNT; c++) {
		enum annotate_column found;
		assert_int_equal(annotate_column_find(annotate_column_name(c),
						      &found, &err), OLHAR_OK);
		assert_int_equal(found, c);
	}
	enum annotate_column column;
	assert_int_equal(annotate_column_find("Brows_Inner_L", &column, &err),
			 OLHAR_OK);
	assert_int_equal(column, ANNOTATE_COLUMN_KEYS + DB_KEY_BROWS_INNER_L);
	assert_int_equal(annotate_column_find(" EMOTION ", &column, &err),
			 OLHAR_OK);
	assert_int_equal(column, ANNOTATE_COLUMN_EMOTION);
	assert_int_equal(annotate_column_find("emotoin", &column, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "unknown column 'emotoin'; did you mean 'emotion'?");
	assert_false(annotate_column_is_settable(ANNOTATE_COLUMN_ID));
	assert_false(annotate_column_is_settable(ANNOTATE_COLUMN_UUID));
	assert_false(annotate_column_is_settable(ANNOTATE_COLUMN_SCENE_ID));
	assert_true(annotate_column_is_derived(ANNOTATE_COLUMN_FILM_YEAR));
	assert_false(annotate_column_is_derived(ANNOTATE_COLUMN_UUID));
	/* A header may name a key without its side: both sides. */
	bool both = false;
	assert_int_equal(annotate_header_find("Lids_Lower", &column, &both, &err),
			 OLHAR_OK);
	assert_true(both);
	assert_int_equal(column, ANNOTATE_COLUMN_KEYS + DB_KEY_LIDS_LOWER_L);
	assert_int_equal(annotate_header_find("lids.lower.r", &column, &both, &err),
			 OLHAR_OK);
	assert_false(both);
	assert_int_equal(annotate_header_find("brows.iner", &column, &both, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "unknown column 'brows.iner'; did you mean 'brows.inner'?");
	assert_false(annotate_column_is_settable(ANNOTATE_COLUMN_START_FRAME));
	assert_true(annotate_column_is_settable(ANNOTATE_COLUMN_NOTES));
}

static void test_assignments(void **state)
{
	(void)state;
	struct olhar_error err = { OLHAR_OK, "" };
	struct annotate_fields fields = { { NULL }, false };
	assert_int_equal(annotate_assignment_apply(&fields, "brows.inner=up", &err),
			 OLHAR_OK);
	assert_string_equal(fields.values[ANNOTATE_COLUMN_KEYS +
					  DB_KEY_BROWS_INNER_L], "up");
	assert_string_equal(fields.values[ANNOTATE_COLUMN_KEYS +
					  DB_KEY_BROWS_INNER_R], "up");
	assert_null(fields.values[ANNOTATE_COLUMN_KEYS + DB_KEY_BROWS_MEDIAL_L]);
	/* A later word overrides an earlier one. */
	assert_int_equal(annotate_assignment_apply(&fields, "brows.inner.r=down",
						   &err), OLHAR_OK);
	assert_string_equal(fields.values[ANNOTATE_COLUMN_KEYS +
					  DB_KEY_BROWS_INNER_R], "down");
	assert_int_equal(annotate_assignment_apply(&fields, "lids.lower=raised",
						   &err), OLHAR_OK);
	assert_string_equal(fields.values[ANNOTATE_COLUMN_KEYS +
					  DB_KEY_LIDS_LOWER_L], "raised");
	assert_string_equal(fields.values[ANNOTATE_COLUMN_KEYS +
					  DB_KEY_LIDS_LOWER_R], "raised");
	assert_int_equal(annotate_assignment_apply(&fields, "notes=a=b, c", &err),
			 OLHAR_OK);
	assert_string_equal(fields.values[ANNOTATE_COLUMN_NOTES], "a=b, c");
	assert_int_equal(annotate_assignment_apply(&fields, "Emotion=Raiva", &err),
			 OLHAR_OK);
	assert_string_equal(fields.values[ANNOTATE_COLUMN_EMOTION], "Raiva");
	assert_int_equal(annotate_assignment_apply(&fields, "eyes.moisture=",
						   &err), OLHAR_OK);
	assert_string_equal(fields.values[ANNOTATE_COLUMN_KEYS +
					  DB_KEY_EYES_MOISTURE], "");

	assert_int_equal(annotate_assignment_apply(&fields, "eyes.directoin=up",
						   &err), OLHAR_INVALID);
	assert_string_equal(err.message,
			    "unknown key 'eyes.directoin' in 'eyes.directoin=up'; "
			    "did you mean 'eyes.direction'?");
	assert_int_equal(annotate_assignment_apply(&fields, "id=3", &err),
			 OLHAR_INVALID);
	assert_int_equal(annotate_assignment_apply(&fields, "uuid=x", &err),
			 OLHAR_INVALID);
	assert_int_equal(annotate_assignment_apply(&fields, "eyes.direction", &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "'eyes.direction' is not KEY=VALUE (for example "
			    "eyes.direction=up or brows.inner=down)");
	assert_int_equal(annotate_assignment_apply(&fields, "=up", &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message, "'=up' has no key before '='");
}

/* ---- records checked against a database ---- */

struct fixture {
	char *dir;
	struct db *db;
	struct annotate_lookup *lookup;
	struct strbuf problems;   /* "column: message" lines */
};

static int fixture_setup(void **state)
{
	struct fixture *fixture = xcalloc(1, sizeof *fixture);
	fixture->dir = scratch_dir();
	char *path = path_join(fixture->dir, "test.db");
	struct olhar_error err = { OLHAR_OK, "" };
	assert_int_equal(db_open(path, true, false, &fixture->db, &err), OLHAR_OK);
	free(path);
	struct db_film ice_age = { .title = "Ice Age", .fps = 25,
				   .style = "cartoon-nonhuman" };
	assert_int_equal(db_film_add(fixture->db, &ice_age, NULL, &err), OLHAR_OK);
	struct db_film incredibles = { .title = "The Incredibles",
				       .style = "cartoon-human" };
	assert_int_equal(db_film_add(fixture->db, &incredibles, NULL, &err),
			 OLHAR_OK);
	fixture->lookup = annotate_lookup_new(fixture->db, false);
	*state = fixture;
	return 0;
}

static int fixture_teardown(void **state)
{
	struct fixture *fixture = *state;
	annotate_lookup_free(fixture->lookup);
	db_close(fixture->db);
	scratch_remove(fixture->dir);
	free(fixture->dir);
	strbuf_free(&fixture->problems);
	free(fixture);
	return 0;
}

/* annotate_problem_fn: collects "column: message" lines. */
static void collect(enum annotate_column column, const char *message,
		    void *data)
{
	struct fixture *fixture = data;
	strbuf_printf(&fixture->problems, "%s: %s\n", annotate_column_name(column),
		      message);
}

/* Applies the NULL-terminated name, value pairs to a fresh observation. */
static int apply(struct fixture *fixture, struct db_observation *observation,
		 ...)
{
	struct annotate_fields fields = { { NULL }, false };
	va_list args;
	va_start(args, observation);
	const char *name;
	while ((name = va_arg(args, const char *)) != NULL) {
		enum annotate_column column;
		struct olhar_error err = { OLHAR_OK, "" };
		assert_int_equal(annotate_column_find(name, &column, &err), OLHAR_OK);
		fields.values[column] = va_arg(args, const char *);
	}
	va_end(args);
	strbuf_reset(&fixture->problems);
	annotate_observation_init(observation);
	struct olhar_error err = { OLHAR_OK, "" };
	return annotate_fields_apply(fixture->lookup, &fields, observation,
				     collect, fixture, &err);
}

static void test_emotions_resolve_through_aliases_and_accents(void **state)
{
	struct fixture *fixture = *state;
	static const char *const cases[][2] = {
		{ "Vergonha", "shame" },	     { "vergonha", "shame" },
		{ "Medos-confirmados", "fears-confirmed" },
		{ "MEDOS-CONFIRMADOS", "fears-confirmed" },
		{ "arrogancia", "arrogance" },   { "Arrogância", "arrogance" },
		{ "ARROGÂNCIA", "arrogance" },   { "Raiva", "anger" },
		{ "Gostar de", "liking" },	     { "Surpresa", "surprise" },
		{ "anger", "anger" },	     { " Shame ", "shame" },
		{ "sad", "sadness" },
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		struct db_observation observation;
		assert_int_equal(apply(fixture, &observation, "emotion", cases[i][0],
				       NULL), OLHAR_OK);
		assert_string_equal(observation.emotion, cases[i][1]);
		db_observation_free(&observation);
	}
	struct db_observation observation;
	assert_int_equal(apply(fixture, &observation, "emotion", "shamme", NULL),
			 OLHAR_INVALID);
	assert_string_equal(fixture->problems.data,
			    "emotion: unknown emotion 'shamme'; did you mean "
			    "'shame'? (see 'olhar emotion list')\n");
	db_observation_free(&observation);
}

static void test_a_whole_record(void **state)
{
	struct fixture *fixture = *state;
	struct db_observation observation;
	assert_int_equal(apply(fixture, &observation, "film", "ice age",
			       "start", "00:13:05:10", "end", "00:13:06",
			       "character", " Manny ", "annotator", "ana",
			       "emotion", "Arrogância", "role", "Talking",
			       "intensity", "0.7", "eyes.direction", "up-left",
			       "brows_inner_l", "down", "notes",
			       "'); DROP TABLE observation;--", "uuid",
			       "0A1B2C3D-0000-4000-8000-00000000ABCD", NULL),
			 OLHAR_OK);
	assert_string_equal(observation.film, "Ice Age");
	assert_true(observation.film_fps == 25);
	/* Frame 10 at the film's 25 fps is 400 ms. */
	assert_int_equal(observation.start_ms, 785400);
	assert_int_equal(observation.end_ms, 786000);
	assert_string_equal(observation.character, "Manny");
	assert_string_equal(observation.annotator, "ana");
	assert_string_equal(observation.emotion, "arrogance");
	assert_int_equal(observation.role, 1);
	assert_true(observation.has_intensity);
	assert_true(observation.intensity == 0.7);
	assert_int_equal(observation.values[DB_KEY_EYES_DIRECTION], 2);
	assert_int_equal(observation.values[DB_KEY_BROWS_INNER_L], 2);
	assert_int_equal(observation.values[DB_KEY_BROWS_INNER_R], 0);
	assert_string_equal(observation.notes, "'); DROP TABLE observation;--");
	assert_string_equal(observation.uuid, "0a1b2c3d-0000-4000-8000-00000000abcd");
	db_observation_free(&observation);
}

static void test_every_problem_of_a_record_is_reported(void **state)
{
	struct fixture *fixture = *state;
	struct db_observation observation;
	assert_int_equal(apply(fixture, &observation, "film", "Ice Ag", "start",
			       "00:04:", "end", "00:00:01", "emotion", "shamme",
			       "eyes.direction", "upleft", "intensity", "2",
			       "character", "Sid\nthe sloth", "uuid", "1234",
			       NULL),
			 OLHAR_INVALID);
	assert_string_equal(
		fixture->problems.data,
		"uuid: '1234' is not a uuid (allowed: empty for a new one, or "
		"8-4-4-4-12 hexadecimal digits)\n"
		"film: unknown film 'Ice Ag'; did you mean 'Ice Age'? (add it "
		"with 'olhar film add', or see 'olhar film list')\n"
		"character: contains a control character\n"
		"emotion: unknown emotion 'shamme'; did you mean 'shame'? (see "
		"'olhar emotion list')\n"
		"intensity: 2 is out of [0, 1]\n"
		"eyes.direction: unknown value 'upleft'; did you mean "
		"'up-left'? (allowed: default, left, up-left, up, up-right, "
		"right, down-right, down, down-left, partner)\n"
		"start: timecode '00:04:' is incomplete: the seconds are "
		"missing (allowed: HH:MM:SS, HH:MM:SS.mmm, MM:SS, MM:SS.mmm or "
		"HH:MM:SS:FF)\n");
	db_observation_free(&observation);

	assert_int_equal(apply(fixture, &observation, "film", "The Incredibles",
			       "start", "00:29:25", "end", "00:29:23", "emotion",
			       "anger", NULL),
			 OLHAR_INVALID);
	assert_string_equal(fixture->problems.data,
			    "end: 00:29:23.000 is before the start 00:29:25.000 "
			    "(allowed: an end at or after the start)\n");
	db_observation_free(&observation);

	/* Frames count at the film's fps: 24 for The Incredibles. */
	assert_int_equal(apply(fixture, &observation, "film", "The Incredibles",
			       "start", "00:29:23:24", "end", "00:29:25",
			       "emotion", "anger", NULL),
			 OLHAR_INVALID);
	assert_non_null(strstr(fixture->problems.data,
			       "frame 24 is out of range at 24 fps"));
	db_observation_free(&observation);

	assert_int_equal(apply(fixture, &observation, "film", "", "emotion", " ",
			       "notes", "\xC3\x28", NULL),
			 OLHAR_INVALID);
	assert_string_equal(fixture->problems.data, "notes: not valid UTF-8\n");
	db_observation_free(&observation);
	assert_int_equal(apply(fixture, &observation, "film", "", "emotion", " ",
			       NULL),
			 OLHAR_INVALID);
	assert_non_null(strstr(fixture->problems.data, "film: missing value"));
	assert_non_null(strstr(fixture->problems.data, "emotion: missing value"));
	db_observation_free(&observation);
}

static void test_required_fields(void **state)
{
	struct fixture *fixture = *state;
	struct annotate_fields fields = { { NULL }, false };
	fields.values[ANNOTATE_COLUMN_FILM] = "Ice Age";
	fields.values[ANNOTATE_COLUMN_START] = "  ";
	strbuf_reset(&fixture->problems);
	assert_int_equal(annotate_fields_require(&fields, collect, fixture), 3);
	assert_string_equal(fixture->problems.data,
			    "start: missing value; this column is required\n"
			    "end: missing value; this column is required\n"
			    "emotion: missing value; this column is required\n");
}

/* The lookup cache empties itself when full; answers stay right. */
static void test_many_films_through_the_bounded_cache(void **state)
{
	struct fixture *fixture = *state;
	struct olhar_error err = { OLHAR_OK, "" };
	assert_int_equal(db_begin(fixture->db, &err), OLHAR_OK);
	for (int i = 0; i < 1500; i++) {
		char title[32];
		snprintf(title, sizeof title, "Film %04d", i);
		struct db_film film = { .title = title, .fps = 20 + i % 10 };
		assert_int_equal(db_film_add(fixture->db, &film, NULL, &err),
				 OLHAR_OK);
	}
	assert_int_equal(db_commit(fixture->db, &err), OLHAR_OK);
	for (int round = 0; round < 2; round++)
		for (int i = 0; i < 1500; i++) {
			char title[32];
			snprintf(title, sizeof title, "film %04d", i);
			struct db_observation observation;
			assert_int_equal(apply(fixture, &observation, "film", title,
					       NULL), OLHAR_OK);
			title[0] = 'F';
			assert_string_equal(observation.film, title);
			assert_true(observation.film_fps == 20 + i % 10);
			db_observation_free(&observation);
		}
}

static void test_applied_values_take_their_stored_forms(void **state)
{
	struct fixture *fixture = *state;
	struct db_observation a, b;
	assert_int_equal(apply(fixture, &a, "film", "Ice Age", "emotion", "anger",
			       "eyes.pupil", "dilated", NULL), OLHAR_OK);
	assert_int_equal(apply(fixture, &b, "film", "ice age", "emotion", "Raiva",
			       "eyes.pupil", "DILATED", NULL), OLHAR_OK);
	assert_string_equal(b.film, "Ice Age");
	assert_string_equal(b.emotion, "anger");
	assert_int_equal(b.values[DB_KEY_EYES_PUPIL], 1);
	assert_memory_equal(a.values, b.values, sizeof a.values);
	assert_false(b.has_intensity);
	db_observation_free(&a);
	db_observation_free(&b);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_key_values_match_in_any_case),
		cmocka_unit_test(test_values_as_written_are_read_directly),
		cmocka_unit_test(test_a_misspelt_value_gets_a_suggestion),
		cmocka_unit_test(test_roles_and_intensities),
		cmocka_unit_test(test_column_names),
		cmocka_unit_test(test_assignments),
		cmocka_unit_test_setup_teardown(
			test_emotions_resolve_through_aliases_and_accents,
			fixture_setup, fixture_teardown),
		cmocka_unit_test_setup_teardown(test_a_whole_record, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(
			test_every_problem_of_a_record_is_reported, fixture_setup,
			fixture_teardown),
		cmocka_unit_test_setup_teardown(test_required_fields, fixture_setup,
						fixture_teardown),
		cmocka_unit_test_setup_teardown(
			test_many_films_through_the_bounded_cache, fixture_setup,
			fixture_teardown),
		cmocka_unit_test_setup_teardown(
			test_applied_values_take_their_stored_forms, fixture_setup,
			fixture_teardown),
	};
	return cmocka_run_group_tests_name("vocabulary", tests, NULL, NULL);
}
