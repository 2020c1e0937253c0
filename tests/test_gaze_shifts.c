/*
 * The calibrated model's gaze shifts (docs/generate.md, "Eye and head",
 * "Landing", "Ambient head motion"), through the library and the command
 * line: saccades land short and a corrective saccade takes the line of
 * sight to the aim 100-200 ms later; the head turns by the rule of the
 * shift's amplitude and the eye's start, in one smooth movement that a
 * new shift takes over without a jump; looks of 60 degrees are one
 * movement; the head moves gently at rest while the line of sight holds;
 * the events file marks corrective saccades and the BML file leaves them
 * out; and model check's rows on all of it pass and each fails on a
 * sample broken for it.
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

/* The rule's figures, as docs/generate.md gives them. */
#define EYE_ONLY_RANGE 20.0
#define PROPENSITY 0.25

/* The events of one run, in order. */
struct events {
	struct generator_event list[4096];
	int count;
};

/* Keeps one event. */
static void keep_event(const struct generator_event *event, void *data)
{
	struct events *events = data;
	if (events->count < (int)(sizeof events->list / sizeof events->list[0]))
		events->list[events->count++] = *event;
}

/* A calibrated generator at fps and seed keeping its events. */
static struct generator *calibrated(int fps, uint64_t seed,
				    struct events *events)
{
	if (events)
		memset(events, 0, sizeof *events);
	return test_generator(GENERATOR_MODEL_CALIBRATED, fps, seed,
			      events ? keep_event : NULL, events, 0.0);
}

/* Plays every frame. */
static void play(struct generator *generator)
{
	struct generator_frame frame;
	while (generator_next_frame(generator, &frame))
		;
}

/* Over 300 seeds of a lookTo 30 right from rest: the primary lands on the
 * line to its aim at a gain drawn about 0.93; a miss of 0.5 degree or
 * more brings a corrective saccade 100-200 ms after the landing, which
 * ends exactly on the aim; a smaller one none. */
static void test_saccades_land_short_and_correct(void **state)
{
	(void)state;
	double gain_sum = 0.0;
	int corrected = 0;
	static struct events events;
	for (uint64_t seed = 1; seed <= 300; seed++) {
		struct generator *generator = calibrated(25, seed, &events);
		test_push_look(generator, GDL_DIRECTION_RIGHT, 30.0, 25);
		play(generator);
		generator_free(generator);
		assert_true(events.count >= 1);
		const struct generator_event *primary = &events.list[0];
		assert_false(primary->corrective);
		assert_true(primary->aim_x_deg == 30.0 && primary->aim_y_deg == 0.0);
		double aim_x = primary->aim_x_deg - primary->from_x_deg;
		double aim_y = primary->aim_y_deg - primary->from_y_deg;
		double land_x = primary->to_x_deg - primary->from_x_deg;
		double land_y = primary->to_y_deg - primary->from_y_deg;
		double gain = land_x / aim_x;
		/* On the line to the aim, within 2.5 s.d. of 0.93. */
		assert_true(fabs(land_y - gain * aim_y) < 1e-5);
		assert_true(gain >= 0.93 - 0.125 - 1e-9 && gain <= 0.93 + 0.125 + 1e-9);
		gain_sum += gain;
		double miss = hypot(primary->aim_x_deg - primary->to_x_deg,
				    primary->aim_y_deg - primary->to_y_deg);
		double landing = primary->time_s + primary->duration_ms / 1000.0;
		if (miss < 0.5) {
			assert_true(events.count == 1 || !events.list[1].corrective);
			continue;
		}
		assert_true(events.count >= 2);
		const struct generator_event *corrective = &events.list[1];
		assert_true(corrective->corrective);
		double latency = corrective->time_s - landing;
		if (latency < 0.1 - 1e-9 || latency > 0.2 + 1e-9)
			fail_msg("seed %llu: corrective %g s after landing",
				 (unsigned long long)seed, latency);
		assert_true(corrective->to_x_deg == 30.0 && corrective->to_y_deg == 0.0);
		assert_int_equal(corrective->target, primary->target);
		assert_int_equal(corrective->direction, primary->direction);
		assert_true(corrective->magnitude_deg == primary->magnitude_deg);
		double rotation = hypot(corrective->to_x_deg - corrective->from_x_deg,
					corrective->to_y_deg - corrective->from_y_deg);
		assert_true(fabs(corrective->duration_ms - (25.0 + 2.4 * rotation)) < 1e-9);
		corrected++;
	}
	double mean = gain_sum / 300.0;
	if (fabs(mean - 0.93) > 0.01)
		fail_msg("mean gain %g", mean);
	/* A 30-degree shift misses by 0.5 degree or more most of the time. */
	assert_true(corrected > 240);
}

/* The head's target of each shift follows the rule from where the line
 * of sight starts and where the head was heading: right 35, then left 70
 * (the eye starts turned the other way), then 10 more left. */
static void test_head_turns_by_shift_and_eye_start(void **state)
{
	(void)state;
	static struct events events;
	struct generator *generator = calibrated(25, 7, &events);
	test_push_look(generator, GDL_DIRECTION_RIGHT, 35.0, 50);
	test_push_look(generator, GDL_DIRECTION_LEFT, 35.0, 50);
	test_push_look(generator, GDL_DIRECTION_LEFT, 45.0, 50);
	play(generator);
	generator_free(generator);
	/* The line of sight's part the head takes, (x, y). */
	double head_x = 0.0, head_y = 0.0;
	int primaries = 0;
	for (int i = 0; i < events.count; i++) {
		const struct generator_event *event = &events.list[i];
		if (event->corrective) {
			/* A corrective saccade leaves the head where it heads. */
			assert_true(fabs(-event->head_yaw_deg - head_x) < 1e-9);
			continue;
		}
		double dx = event->aim_x_deg - event->from_x_deg;
		double dy = event->aim_y_deg - event->from_y_deg;
		double amplitude = hypot(dx, dy);
		double along = ((event->from_x_deg - head_x) * dx +
				(event->from_y_deg - head_y) * dy) / amplitude;
		double beyond = fmax(0.0, along + amplitude - EYE_ONLY_RANGE);
		double head = beyond + PROPENSITY * fmax(0.0, amplitude - beyond);
		head_x += head * dx / amplitude;
		head_y += head * dy / amplitude;
		if (fabs(-event->head_yaw_deg - head_x) > 1e-6 ||
		    fabs(-event->head_pitch_deg - head_y) > 1e-6)
			fail_msg("shift %d: head yaw, pitch %g, %g; the rule %g, %g",
				 primaries, event->head_yaw_deg, event->head_pitch_deg,
				 -head_x, -head_y);
		primaries++;
	}
	assert_int_equal(primaries, 3);
	/* From rest, 35 degrees turn the head 15 + 0.25 * 20 = 20. */
	assert_true(fabs(events.list[0].head_yaw_deg + 20.0) < 1e-6);
}

/* A 60-degree look from rest at 250 fps: the head turns in one smooth
 * movement (no jump in its velocity from frame to frame), faster than 4
 * times its amplitude a second at its peak; the line of sight is within
 * 1 degree of the target by Lee's duration + 250 ms and stays there; once
 * the head has settled the eye is at most 20 degrees off centre. */
static void test_wide_look_is_one_movement(void **state)
{
	(void)state;
	static struct events events;
	struct generator *generator = calibrated(250, 3, &events);
	test_push_look(generator, GDL_DIRECTION_RIGHT, 60.0, 50);
	struct generator_frame frame;
	double last_yaw = 0.0, last_speed = 0.0, peak = 0.0, jerk = 0.0;
	double late = (25.0 + 2.4 * 60.0) / 1000.0 + 0.25;
	bool have_last = false, on_time = false;
	while (generator_next_frame(generator, &frame)) {
		double speed = (frame.head_yaw_deg - last_yaw) * 250.0;
		if (have_last) {
			peak = fmax(peak, fabs(speed));
			jerk = fmax(jerk, fabs(speed - last_speed));
		}
		/* Within 1 degree at Lee's duration + 250 ms; then the
		 * fixational movements (under 1.5 degrees) only. */
		double off = hypot(frame.look_x_deg - 60.0, frame.look_y_deg);
		if (frame.time_s >= late - 1e-9 && off > (on_time ? 1.5 : 1.0))
			fail_msg("%.3f s: the line of sight is at %g, %g", frame.time_s,
				 frame.look_x_deg, frame.look_y_deg);
		on_time = on_time || frame.time_s >= late - 1e-9;
		if (frame.time_s >= 1.5 - 1e-9)
			assert_true(hypot(frame.gaze_x_deg, frame.gaze_y_deg) <= 20.0);
		last_speed = speed;
		last_yaw = frame.head_yaw_deg;
		have_last = true;
	}
	generator_free(generator);
	double amplitude = fabs(events.list[0].head_yaw_deg);
	assert_true(fabs(amplitude - 45.0) < 1e-6);
	assert_true(peak >= 4.0 * amplitude);
	/* A quintic's velocity changes by under 25 deg/s in 4 ms. */
	if (jerk > 25.0)
		fail_msg("the head's velocity jumps by %g deg/s", jerk);
}

/* Under static the head moves gently on all three axes while the eyes
 * counter-rotate: the line of sight stays within the fixational
 * movements' reach of the primary position. */
static void test_ambient_head_motion(void **state)
{
	(void)state;
	struct generator *generator = calibrated(25, 11, NULL);
	struct generator_action action = { .name = "static", .frames = 25 * 600 };
	gdl_behaviour_defaults(GDL_BEHAVIOUR_STATIC, &action.behaviour);
	struct olhar_error err;
	assert_int_equal(generator_push(generator, &action, &err), OLHAR_OK);
	struct generator_frame frame;
	double sum[3] = { 0 }, square[3] = { 0 }, look = 0.0;
	long frames = 0;
	while (generator_next_frame(generator, &frame)) {
		double axes[3] = { frame.head_yaw_deg, frame.head_pitch_deg,
				   frame.head_roll_deg };
		for (int axis = 0; axis < 3; axis++) {
			sum[axis] += axes[axis];
			square[axis] += axes[axis] * axes[axis];
		}
		look = fmax(look, hypot(frame.look_x_deg, frame.look_y_deg));
		frames++;
	}
	generator_free(generator);
	for (int axis = 0; axis < 3; axis++) {
		double mean = sum[axis] / frames;
		double sd = sqrt(square[axis] / frames - mean * mean);
		if (sd < (axis == 2 ? 0.3 : 0.7) || sd > 3.0)
			fail_msg("axis %d: s.d. %g", axis, sd);
	}
	assert_true(look < 1.5);
}

/* A corrective saccade never starts so late that the next saccade
 * follows it within 50 ms, and never outlives its action: over half an
 * hour each of talking and listening, each corrective saccade lands at
 * least 50 ms before the next saccade starts. */
static void test_corrective_saccades_leave_a_fixation(void **state)
{
	(void)state;
	static struct events events;
	int correctives = 0;
	for (int mode = 0; mode < 2; mode++) {
		struct generator *generator = calibrated(1, 3 + (uint64_t)mode, &events);
		struct generator_action action = { .name = "default", .frames = 25 * 1800 };
		gdl_behaviour_defaults(GDL_BEHAVIOUR_DEFAULT, &action.behaviour);
		action.behaviour.mode = mode ? GDL_MODE_LISTENING : GDL_MODE_TALKING;
		struct olhar_error err;
		assert_int_equal(generator_push(generator, &action, &err), OLHAR_OK);
		play(generator);
		generator_free(generator);
		assert_true(events.count > 200);
		for (int i = 0; i + 1 < events.count; i++) {
			const struct generator_event *event = &events.list[i];
			if (!event->corrective)
				continue;
			correctives++;
			double landed = event->time_s + event->duration_ms / 1000.0;
			if (events.list[i + 1].time_s < landed + 0.05 - 1e-9)
				fail_msg("the saccade at %.3f s starts %.0f ms after a "
					 "corrective one lands",
					 events.list[i + 1].time_s,
					 (events.list[i + 1].time_s - landed) * 1000.0);
			assert_true(event->fixation_s >= 0.05 - 1e-9);
		}
	}
	assert_true(correctives > 100);
}

/* Smooth noise after a look away, in the calibrated model: the saccade
 * back lands short, and its corrective saccade must not stop the noise,
 * which keeps moving the eyes to the action's end. */
static void test_noise_goes_on_after_a_landing(void **state)
{
	(void)state;
	for (uint64_t seed = 1; seed <= 6; seed++) {
		struct generator *generator = calibrated(25, seed, NULL);
		test_push_look(generator, GDL_DIRECTION_LEFT, 15.0, 25);
		struct generator_action noise = { .name = "perlin", .frames = 200 };
		gdl_behaviour_defaults(GDL_BEHAVIOUR_PERLIN, &noise.behaviour);
		noise.behaviour.amplitude = 5.0;
		struct olhar_error err;
		assert_int_equal(generator_push(generator, &noise, &err), OLHAR_OK);
		struct generator_frame frame;
		double largest = 0.0;
		while (generator_next_frame(generator, &frame))
			if (frame.time_s > 1.5)
				largest = fmax(largest, hypot(frame.look_x_deg,
							      frame.look_y_deg));
		generator_free(generator);
		/* The fixational movements and the face alone stay under 4.5. */
		if (largest < 4.5)
			fail_msg("seed %llu: the noise stopped (%.2f degrees at most)",
				 (unsigned long long)seed, largest);
	}
}

/* The thesis model has none of it: no corrective saccade, the aim is
 * where the eye lands, and the head keeps its roll at the expression's. */
static void test_thesis_model_lands_on_its_aim(void **state)
{
	(void)state;
	static struct events events;
	memset(&events, 0, sizeof events);
	struct generator_options options = {
		.fps = 25, .model = GENERATOR_MODEL_THESIS,
		.on_event = keep_event, .event_data = &events,
	};
	struct generator *generator;
	struct olhar_error err;
	assert_int_equal(generator_create(NULL, 5, &options, &generator, &err),
			 OLHAR_OK);
	struct generator_action action = { .name = "default", .frames = 25 * 120 };
	gdl_behaviour_defaults(GDL_BEHAVIOUR_DEFAULT, &action.behaviour);
	assert_int_equal(generator_push(generator, &action, &err), OLHAR_OK);
	struct generator_frame frame;
	while (generator_next_frame(generator, &frame))
		assert_true(frame.head_roll_deg == 0.0);
	generator_free(generator);
	assert_true(events.count > 10);
	for (int i = 0; i < events.count; i++) {
		assert_false(events.list[i].corrective);
		assert_true(events.list[i].aim_x_deg == events.list[i].to_x_deg &&
			    events.list[i].aim_y_deg == events.list[i].to_y_deg);
	}
}

/* Counts the lines of text that contain needle. */
static int count_lines_with(const char *text, const char *needle)
{
	int count = 0;
	for (const char *line = text; *line;) {
		const char *end = strchr(line, '\n');
		size_t length = end ? (size_t)(end - line) : strlen(line);
		const char *hit = strstr(line, needle);
		if (hit && hit < line + length)
			count++;
		line += length + (end ? 1 : 0);
	}
	return count;
}

/* generate --events marks corrective saccades in its kind column; the
 * BML file has a gazeShift for each other saccade only. */
static void test_events_and_bml_files(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *events = path_join(dir, "events.csv");
	char *bml = path_join(dir, "gaze.bml");
	char *fap = path_join(dir, "gaze.fap");
	const char *board = "Storyboard = { { \"lookTo\", \"right\", 30, 50 }, "
			    "{ \"lookTo\", \"left\", 30, 50 }, { \"default\", \"talking\", 500 } }\n";
	struct run_result result;
	assert_int_equal(run_olhar(&result, board, "generate", "-", "--seed", "2",
				   "-o", fap, "--events", events, "--bml",
				   bml, NULL),
			 0);
	run_result_free(&result);
	char *table = file_read(events);
	char *markup = file_read(bml);
	assert_non_null(table);
	assert_non_null(markup);
	const char *header = "frame,time_s,action,behaviour,target,direction,"
			     "magnitude_deg,from_x_deg,from_y_deg,to_x_deg,to_y_deg,"
			     "duration_ms,fixation_s,kind\n";
	assert_memory_equal(table, header, strlen(header));
	int saccades = count_lines_with(table, ",saccade");
	int correctives = count_lines_with(table, ",corrective");
	assert_true(saccades > 10);
	assert_true(correctives > 2);
	/* Header, rows, nothing else. */
	assert_int_equal(count_lines_with(table, ",") , 1 + saccades + correctives);
	assert_int_equal(count_lines_with(markup, "<gazeShift "), saccades);
	free(table);
	free(markup);
	free(events);
	free(bml);
	free(fap);
	scratch_remove(dir);
	free(dir);
}

/* The rows model check adds on landing and the head. */
static const char *const shift_rows[] = {
	"landing gain shifts >= 10 deg", "landing gain s.d.",
	"corrected shifts > 15 deg", "saccades under 5 deg talking",
	"head share 30-40 deg shifts talking",
	"head share 30-40 deg shifts listening",
	"head peak / amplitude lookTo 20", "head peak / amplitude lookTo 40",
	"head peak / amplitude lookTo 60", "head duration lookTo 60 s",
	"lookTo 60 primary miss share", "lookTo 60 miss at D + 250 ms deg",
	"eye in head after lookTo 60 deg", "ambient head yaw s.d. talking",
	"ambient head roll s.d. listening", "off lookTo 35 at D + 250 ms deg",
	"duration law max error ms",
};
#define SHIFT_ROWS (sizeof shift_rows / sizeof shift_rows[0])

/* Breaks sample for row i (as a model that lands exactly, whose head
 * is slow or never moves, would). */
static void break_shifts(struct model_check_sample *sample, size_t i)
{
	struct shift_sample *shifts = &sample->shifts;
	switch (i) {
	case 0: shifts->gain_sum = (double)shifts->gains; break;
	case 1: shifts->gain_square_sum = shifts->gain_sum * shifts->gain_sum /
					   (double)shifts->gains; break;
	case 2: shifts->corrected = shifts->wide / 3; break;
	case 3: shifts->realised_small[0] = shifts->realised[0] / 3; break;
	case 4: shifts->share_sum[0] = 0.1 * (double)shifts->shares[0]; break;
	case 5: shifts->share_sum[1] = 0.03 * (double)shifts->shares[1]; break;
	case 6: shifts->head_speed_ratio[0] = 2.45; break;
	case 7: shifts->head_speed_ratio[1] = 2.45; break;
	case 8: shifts->head_speed_ratio[2] = 2.45; break;
	case 9: shifts->head_duration[2] = shifts->head_duration[0]; break;
	case 10: shifts->wide_primary_miss = 0.25; break;
	case 11: shifts->wide_late_miss = 17.5; break;
	case 12: shifts->wide_eye_settled = 28.6; break;
	case 13: shifts->ambient_sd[0][0] = 0.0; break;
	case 14: shifts->ambient_sd[1][2] = 0.0; break;
	case 15: sample->landing_error = 4.4; break;
	default: sample->duration_error_ms = 50.0; break;
	}
}

static void test_model_check_rows_of_gaze_shifts(void **state)
{
	(void)state;
	struct model_check_sample sample;
	struct olhar_error err;
	assert_int_equal(model_check_draw(100000, 1, GENERATOR_MODEL_CALIBRATED,
					  &sample, &err),
			 OLHAR_OK);
	assert_true(sample.shifts.gains > 50000 && sample.shifts.wide > 20000);
	assert_true(sample.shifts.shares[0] > 300 && sample.shifts.shares[1] > 300);
	struct model_check_report report;
	model_check_evaluate(&sample, &report);
	for (size_t i = 0; i < SHIFT_ROWS; i++)
		if (!test_report_row(&report, shift_rows[i])->ok)
			fail_msg("row '%s' is off: %g", shift_rows[i],
				 test_report_row(&report, shift_rows[i])->observed);
	for (size_t i = 0; i < SHIFT_ROWS; i++) {
		struct model_check_sample broken = sample;
		break_shifts(&broken, i);
		model_check_evaluate(&broken, &report);
		assert_false(report.ok);
		assert_false(test_report_row(&report, shift_rows[i])->ok);
	}
	model_check_sample_free(&sample);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_saccades_land_short_and_correct),
		cmocka_unit_test(test_head_turns_by_shift_and_eye_start),
		cmocka_unit_test(test_wide_look_is_one_movement),
		cmocka_unit_test(test_ambient_head_motion),
		cmocka_unit_test(test_corrective_saccades_leave_a_fixation),
		cmocka_unit_test(test_noise_goes_on_after_a_landing),
		cmocka_unit_test(test_thesis_model_lands_on_its_aim),
		cmocka_unit_test(test_events_and_bml_files),
		cmocka_unit_test(test_model_check_rows_of_gaze_shifts),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
