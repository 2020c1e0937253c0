/*
 * The calibrated model's living eyes (docs/generate.md, "The calibrated
 * model"), through the library as generate plays it, with fixed seeds and
 * runs long enough for the statistics to settle: a decision for the point
 * already fixated is no saccade; the eyes converge on a target at
 * --target-distance; the lids never pass through each other and follow
 * the cornea; the fixational movements keep the eyes alive at any frame
 * rate and a zoomed plot shows them; and model check's rows on all of it
 * (fixational movements, the face, blinks, turn-taking) pass and each
 * fails on a sample broken for it.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/generate.h"
#include "tests/generator_helpers.h"
#include "tests/harness.h"
#include "tests/test_fap_reader.h"

/* What one run gathers from its events. */
struct record {
	long long saccades;
	long long nowhere;          /* rotations under CALIBRATED_SAME_POINT_DEG */
	double smallest;            /* the smallest rotation, degrees */
};

/* Gathers one saccade. */
static void record_event(const struct generator_event *event, void *data)
{
	struct record *record = data;
	double rotation = hypot(event->to_x_deg - event->from_x_deg,
				event->to_y_deg - event->from_y_deg);
	record->saccades++;
	if (rotation < CALIBRATED_SAME_POINT_DEG)
		record->nowhere++;
	if (rotation < record->smallest)
		record->smallest = rotation;
}

/* A calibrated generator at fps and seed recording into record (may be
 * NULL), with options' target distance (0: the default). */
static struct generator *calibrated(int fps, uint64_t seed,
				    struct record *record, double distance_m)
{
	if (record) {
		memset(record, 0, sizeof *record);
		record->smallest = HUGE_VAL;
	}
	return test_generator(GENERATOR_MODEL_CALIBRATED, fps, seed,
			      record ? record_event : NULL, record, distance_m);
}

/* Pushes {"default", mode} (or another behaviour's defaults) for frames. */
static void push(struct generator *generator, enum gdl_behaviour_kind kind,
		 enum gdl_mode mode, long frames)
{
	struct generator_action action = { .name = gdl_behaviour_name(kind),
					   .frames = frames };
	gdl_behaviour_defaults(kind, &action.behaviour);
	action.behaviour.mode = mode;
	struct olhar_error err;
	if (generator_push(generator, &action, &err))
		fail_msg("generator_push: %s", err.message);
}

/* Plays every frame, dropping them. */
static void play_out(struct generator *generator)
{
	struct generator_frame frame;
	while (generator_next_frame(generator, &frame))
		;
}

/* ---- the saccade that goes nowhere ---- */

static void test_no_saccade_goes_nowhere(void **state)
{
	(void)state;
	/* Two hours of listening at seed 5 once held a 0.002-degree saccade:
	 * an away decision beside the point fixated. */
	for (int mode = 0; mode < 2; mode++) {
		struct record record;
		struct generator *generator = calibrated(5, 5, &record, 0.0);
		push(generator, GDL_BEHAVIOUR_DEFAULT, (enum gdl_mode)mode,
		     2L * 3600 * 25);
		play_out(generator);
		generator_free(generator);
		assert_true(record.saccades > 2000);
		if (record.nowhere != 0)
			fail_msg("%lld of %lld saccades go nowhere (smallest %.6f deg)",
				 record.nowhere, record.saccades, record.smallest);
	}
}

/* ---- vergence ---- */

/* The FAP number's value on a frame. */
static int fap_of(const struct generator_frame *frame, int number)
{
	return frame->faps[generator_fap_index(number)];
}

/* Asserts that every frame at mutual of 20 s of listening (static at
 * the end too) converges on a point distance_m ahead: the eyes' yaws,
 * in the FAPs, the rotations and ARKit's blendshapes, differ by
 * 2 atan(0.0315 / d). */
static void assert_converges(double distance_m)
{
	double expected = 2.0 * atan(0.0315 / distance_m) * 180.0 / 3.14159265358979323846;
	struct generator *generator = calibrated(25, 3, NULL, distance_m);
	push(generator, GDL_BEHAVIOUR_DEFAULT, GDL_MODE_LISTENING, 20 * 25);
	struct generator_frame frame;
	long long mutual = 0;
	while (generator_next_frame(generator, &frame)) {
		if (frame.target != GAZE_TARGET_MUTUAL)
			continue;
		mutual++;
		assert_true(fabs(2.0 * frame.vergence_deg - expected) < 1e-5);
		/* FAP 23 (left) less FAP 24 (right), 1e-5 rad, each rounded. */
		double faps = (fap_of(&frame, 24) - fap_of(&frame, 23)) * 1e-5 *
			      180.0 / 3.14159265358979323846;
		if (fabs(faps - expected) > 2e-5 * 180.0 / 3.14159265358979323846)
			fail_msg("FAPs 23, 24 differ by %.5f deg, not %.5f", faps,
				 expected);
		struct generator_rotations rotations;
		generator_frame_rotations(&frame, &rotations);
		/* The left eye turns right (yaw < 0 more), the right eye left. */
		assert_true(fabs(rotations.eye_yaw_deg[1] - rotations.eye_yaw_deg[0] -
				 2.0 * frame.vergence_deg) < 1e-9);
		assert_true(rotations.eye_pitch_deg[0] == rotations.eye_pitch_deg[1]);
	}
	generator_free(generator);
	assert_true(mutual > 100);
}

static void test_eyes_converge_at_the_target_distance(void **state)
{
	(void)state;
	assert_converges(1.0);   /* 3.61 degrees, the default */
	assert_converges(0.5);
	assert_converges(4.0);
	/* The default is 1 m: 0 in the options means it. */
	struct generator *generator = calibrated(25, 3, NULL, 0.0);
	push(generator, GDL_BEHAVIOUR_STATIC, GDL_MODE_LISTENING, 25);
	struct generator_frame frame;
	assert_true(generator_next_frame(generator, &frame));
	assert_true(fabs(2.0 * frame.vergence_deg - 3.6084) < 1e-4);
	/* At the primary position ARKit's left eye looks in as much as the
	 * right one does, by the vergence's share of the blendshape's 30
	 * degrees... */
	double coefficients[ARKIT_BLENDSHAPE_COUNT];
	arkit_from_frame(&frame, NULL, coefficients);
	assert_true(coefficients[ARKIT_EYE_LOOK_IN_LEFT] > 0.0);
	assert_true(coefficients[ARKIT_EYE_LOOK_IN_LEFT] ==
		    coefficients[ARKIT_EYE_LOOK_IN_RIGHT]);
	assert_true(coefficients[ARKIT_EYE_LOOK_OUT_LEFT] == 0.0 &&
		    coefficients[ARKIT_EYE_LOOK_OUT_RIGHT] == 0.0);
	generator_free(generator);
	/* ... and the thesis model stays conjugate whatever the distance. */
	struct generator_options options = { .model = GENERATOR_MODEL_THESIS,
					     .target_distance_m = 0.5 };
	struct olhar_error err;
	assert_int_equal(generator_create(NULL, 3, &options, &generator, &err), 0);
	push(generator, GDL_BEHAVIOUR_STATIC, GDL_MODE_LISTENING, 25);
	assert_true(generator_next_frame(generator, &frame));
	assert_true(frame.vergence_deg == 0.0);
	assert_int_equal(fap_of(&frame, 23), fap_of(&frame, 24));
	generator_free(generator);
	/* A distance out of range is refused. */
	options.target_distance_m = 0.1;
	assert_int_equal(generator_create(NULL, 3, &options, &generator, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message, "target distance 0.1 m is out of [0.2, 100]");
	assert_null(generator);
}

/* ---- the fixational movements ---- */

static void test_fixational_movements_at_any_rate(void **state)
{
	(void)state;
	/* A minute of listening at 25 and 50 fps: the same movements, so
	 * frame i at 25 fps is frame 2i at 50; and the eyes never hold
	 * still, under static too. */
	for (int kind = 0; kind < 2; kind++) {
		enum gdl_behaviour_kind behaviour =
			kind ? GDL_BEHAVIOUR_STATIC : GDL_BEHAVIOUR_DEFAULT;
		struct generator *slow = calibrated(25, 9, NULL, 0.0);
		struct generator *fast = calibrated(50, 9, NULL, 0.0);
		push(slow, behaviour, GDL_MODE_LISTENING, 60 * 25);
		push(fast, behaviour, GDL_MODE_LISTENING, 60 * 25);
		struct generator_frame a, b, last = { 0 };
		long long still = 0, frames = 0;
		double farthest = 0.0;
		while (generator_next_frame(slow, &a)) {
			assert_true(generator_next_frame(fast, &b));
			if (a.index > 0)
				assert_true(generator_next_frame(fast, &b));
			assert_true(a.gaze_x_deg == b.gaze_x_deg &&
				    a.gaze_y_deg == b.gaze_y_deg);
			assert_int_equal(a.target, b.target);
			still += frames > 0 && a.gaze_x_deg == last.gaze_x_deg &&
				 a.gaze_y_deg == last.gaze_y_deg;
			farthest = fmax(farthest, hypot(a.look_x_deg, a.look_y_deg));
			last = a;
			frames++;
		}
		generator_free(slow);
		generator_free(fast);
		if (still > frames / 100)
			fail_msg("%lld of %lld frames still", still, frames);
		/* static holds the line of sight at the primary position but
		 * for microsaccades and drift (the eye counter-rotates the
		 * head's ambient motion). */
		if (kind == 1 && farthest > 2.0)
			fail_msg("static strays %.3f degrees", farthest);
	}
}

/* plot --from --to: two seconds of static show the microsaccades, steps
 * of the gaze x curve of many pixels between two frames (the gaze panel
 * spans a few degrees there, as the eye also counter-rotates the head's
 * ambient motion); the earlier +-5 degree panel made them 2 px. */
static void test_zoomed_plot_shows_microsaccades(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *svg_path = path_join(dir, "zoom.svg");
	char *board = write_in(dir, "static.story",
			       "Storyboard = { { \"static\", 250 } }\n");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "plot", board, "-o", svg_path,
				   "--from", "0", "--to", "50", NULL),
			 0);
	run_result_free(&result);
	free(board);
	char *svg = file_read(svg_path);
	assert_non_null(strstr(svg, ">1°</text>"));
	const char *points = strstr(strstr(svg, "class=\"signal-0\""), "points=\"");
	assert_non_null(points);
	points += strlen("points=\"");
	double last_y = NAN, largest_step = 0.0;
	int count = 0;
	while (*points && *points != '"') {
		char *end;
		strtod(points, &end);
		assert_true(*end == ',');
		double y = strtod(end + 1, &end);
		if (!isnan(last_y))
			largest_step = fmax(largest_step, fabs(y - last_y));
		last_y = y;
		count++;
		points = *end == ' ' ? end + 1 : end;
	}
	assert_int_equal(count, 51);
	if (largest_step < 5.0)
		fail_msg("the largest step of gaze x is %.1f px", largest_step);
	free(svg);
	free(svg_path);
	scratch_remove(dir);
	free(dir);
}

/* ---- lids ---- */

static void test_lids_never_overlap(void **state)
{
	(void)state;
	/* Lower lids fully raised, looking about for ten minutes of
	 * listening: every blink closes the upper lid onto the lower one,
	 * never through it. */
	struct gdl_expression squint;
	gdl_expression_neutral(&squint);
	squint.lids_lower.count = 1;
	squint.lids_lower.moves[0] = (struct gdl_move){ GDL_SIDE_BOTH,
							GDL_LID_RAISED, 1.0 };
	struct generator *generator = calibrated(25, 7, NULL, 0.0);
	struct generator_action action = { .name = "squint", .expression = &squint,
					   .frames = 10 * 60 * 25 };
	struct olhar_error err;
	if (generator_push(generator, &action, &err))
		fail_msg("generator_push: %s", err.message);
	struct generator_frame frame;
	long long closed = 0;
	while (generator_next_frame(generator, &frame)) {
		for (int side = 0; side < 2; side++) {
			int upper = fap_of(&frame, 19 + side);
			int lower = fap_of(&frame, 21 + side);
			if (upper + (lower > 0 ? lower : 0) > 1024)
				fail_msg("frame %lld: upper lid %d through lower %d",
					 frame.index, upper, lower);
			closed += frame.blink > 0.0 && upper + lower >= 1023;
		}
	}
	generator_free(generator);
	assert_true(closed > 0);
}

/* ---- model check's rows ---- */

static const char *const living_rows[] = {
	"saccades to nowhere", "eye yaws apart at mutual deg",
	"lid overlap frames", "upper lid gain down", "upper lid gain up",
	"microsaccades a second talking", "still over 1 s share listening",
	"microsaccades a second static", "microsaccade median deg",
	"microsaccades 95 % under deg", "microsaccades horizontal share",
	"microsaccades apart s", "face shifts of 2-5 deg share",
	"face fixation mean s", "blink closing s", "blink opening / closing",
	"blink half open share", "blinks of amplitude 0.85-1",
	"blink with a 10 deg shift", "blink with a 20 deg shift",
	"blinks near onsets / chance", "talking turns ending on the face",
	"talking turns starting averted", "listening turns starting on the face",
};
#define LIVING_ROWS (sizeof living_rows / sizeof living_rows[0])

/* Breaks the sample's figure for living_rows[which]. */
static void break_living(struct living_sample *living, size_t which)
{
	switch (which) {
	case 0: living->nowhere[1] = 1; break;
	case 1: living->vergence_worst = 3.4; break;
	case 2: living->lid_overlaps = 1; break;
	case 3: living->lid_gain[0] = 1.31; break;
	case 4: living->lid_gain[1] = 0.63; break;
	case 5: living->micro[0] /= 3; break;  /* frozen eyes */
	case 6: living->still_s[1] = 0.64 * living->played_s[1]; break;
	case 7: living->micro[2] = 0; break;   /* static perfectly still */
	case 8: /* every microsaccade 1.2 degrees */
	case 9:
		for (int run = 0; run < 3; run++) {
			memset(living->micro_sizes[run], 0,
			       sizeof living->micro_sizes[run]);
			living->micro_sizes[run][which == 8 ? 70 : 110] =
				living->micro[run];
		}
		break;
	case 10: living->micro_horizontal[0] = living->micro_horizontal[1] =
			 living->micro_horizontal[2] = 0; break;
	case 11: living->micro_closest[1] = 0.12; break;
	case 12: living->face_shifts_in = living->face_shifts / 2; break;
	case 13: living->face_dwell_sum = 1.2 * living->face_dwells; break;
	case 14: living->closing_sum = 0.1 * living->blinks; break;
	case 15: living->opening_sum = 1.44 * living->closing_sum; break;
	case 16: living->half_open_sum = 0.5 * living->blinks; break;
	case 17: living->blinks_complete = living->blinks / 2; break;
	case 18: living->evoked_share[0] = 0.0; break;    /* the old step */
	case 19: living->evoked_share[1] = 0.05; break;
	case 20: living->talking_near = living->talking_blinks / 10; break;
	case 21: living->talking_end_face = living->turns[0] / 2; break;
	case 22: living->talking_start_away = living->turns[0] / 2; break;
	default: living->listening_start_face = living->turns[1] * 6 / 10; break;
	}
}

static void test_model_check_rows_of_the_living_eyes(void **state)
{
	(void)state;
	struct model_check_sample sample;
	struct olhar_error err;
	assert_int_equal(model_check_draw(100, 1, GENERATOR_MODEL_CALIBRATED,
					  &sample, &err),
			 OLHAR_OK);
	/* Four hours of each mode were played, at 250 fps. */
	assert_int_equal(sample.living.frames[0], 4LL * 3600 * 250);
	assert_int_equal(sample.living.frames[1], 4LL * 3600 * 250);
	assert_true(sample.living.played_s[2] > 3599.0);
	assert_true(sample.living.saccades[0] > 4000 &&
		    sample.living.saccades[1] > 4000);
	struct model_check_report report;
	model_check_evaluate(&sample, &report);
	for (size_t i = 0; i < LIVING_ROWS; i++)
		if (!test_report_row(&report, living_rows[i])->ok)
			fail_msg("row '%s' is off: %g", living_rows[i],
				 test_report_row(&report, living_rows[i])->observed);
	/* Each row fails on a sample broken for it. */
	for (size_t i = 0; i < LIVING_ROWS; i++) {
		struct model_check_sample broken = sample;
		break_living(&broken.living, i);
		model_check_evaluate(&broken, &report);
		assert_false(report.ok);
		assert_false(test_report_row(&report, living_rows[i])->ok);
	}
	model_check_sample_free(&sample);
}

/* generate --target-distance: the FAP file's eye yaws differ by the
 * distance's vergence; a distance out of range is a usage error. */
static void test_target_distance_end_to_end(void **state)
{
	(void)state;
	const char *board = "Storyboard = { { \"static\", 5 } }\n";
	struct run_result result;
	assert_int_equal(run_olhar(&result, board, "generate", "-",
				   "--target-distance", "2", NULL),
			 0);
	struct fap_file file;
	char problem[256];
	if (!fap_read(result.out, strlen(result.out), &file, problem, sizeof problem))
		fail_msg("stdout: %s", problem);
	/* 2 atan(0.0315 / 2) = 0.031497 rad: each eye's 1575 (1e-5 rad)
	 * to the nose, rounded. */
	for (long f = 0; f < file.frame_count; f++) {
		long left = fap_file_value(&file, f, 23);
		long right = fap_file_value(&file, f, 24);
		if (labs(right - left - 3150) > 1)
			fail_msg("frame %ld: FAPs 23, 24 are %ld, %ld", f, left, right);
	}
	fap_file_free(&file);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, board, "generate", "-",
				   "--target-distance", "150", NULL),
			 2);
	assert_string_equal(result.err, "olhar: --target-distance: 150 metres is "
					"out of [0.2, 100]\n");
	assert_string_equal(result.out, "");
	run_result_free(&result);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_no_saccade_goes_nowhere),
		cmocka_unit_test(test_eyes_converge_at_the_target_distance),
		cmocka_unit_test(test_target_distance_end_to_end),
		cmocka_unit_test(test_lids_never_overlap),
		cmocka_unit_test(test_fixational_movements_at_any_rate),
		cmocka_unit_test(test_zoomed_plot_shows_microsaccades),
		cmocka_unit_test(test_model_check_rows_of_the_living_eyes),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
