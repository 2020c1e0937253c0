/*
 * The calibrated gaze model (docs/generate.md) against the figures it is
 * built from, each with fixed seeds and tolerances wide enough not to
 * flake but that a broken model fails: model check passes and each of its
 * calibrated rows fails on a sample broken on purpose; two hours of
 * talking and of listening give Argyle & Cook's time at mutual, Lee's
 * interval means and s.d., Bentivoglio's blink rate with a spread; a
 * behaviour shows within its first seconds; lookTo lands the line of sight
 * and holds it while the head turns; the lids follow the eye; blinks close
 * faster than they open and large shifts bring one.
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

/* What one run gathers. */
struct record {
	long long saccades[2];      /* [gaze_target] */
	double interval_sum[2], interval_square_sum[2];
	long long zero_saccades;    /* saccades that go nowhere */
	bool down_away, up_away;    /* an away target below / above */
	long long blinks, evoked;
	double last_blink;
	double blink_gap_sum, blink_gap_square_sum;
	long long blink_gaps;
	double first_event_time;
	double landed;              /* at mutual since; 0: away */
	double look_sum;            /* looks at mutual, landing to leaving */
	long long looks;
	long long short_away;       /* fixations away under 150 ms */
};

/* Gathers one saccade. */
static void record_event(const struct generator_event *event, void *data)
{
	struct record *record = data;
	/* A corrective saccade is part of the look it corrects. */
	if (event->corrective)
		return;
	if (record->saccades[0] + record->saccades[1] == 0)
		record->first_event_time = event->time_s;
	if (event->target == GAZE_TARGET_MUTUAL && record->landed == 0.0)
		record->landed = event->time_s + event->duration_ms / 1000.0;
	if (event->target == GAZE_TARGET_AWAY && record->landed > 0.0) {
		record->look_sum += event->time_s - record->landed;
		record->looks++;
		record->landed = 0.0;
	}
	if (event->target == GAZE_TARGET_AWAY && event->fixation_s < 0.150)
		record->short_away++;
	record->saccades[event->target]++;
	record->interval_sum[event->target] += event->fixation_s;
	record->interval_square_sum[event->target] +=
		event->fixation_s * event->fixation_s;
	if (event->from_x_deg == event->to_x_deg &&
	    event->from_y_deg == event->to_y_deg)
		record->zero_saccades++;
	if (event->target == GAZE_TARGET_AWAY && event->to_y_deg < 0.0)
		record->down_away = true;
	if (event->target == GAZE_TARGET_AWAY && event->to_y_deg > 0.0)
		record->up_away = true;
}

/* Gathers one blink. */
static void record_blink(double time_s, bool evoked, void *data)
{
	struct record *record = data;
	if (record->blinks > 0) {
		double gap = time_s - record->last_blink;
		record->blink_gap_sum += gap;
		record->blink_gap_square_sum += gap * gap;
		record->blink_gaps++;
	}
	record->blinks++;
	record->evoked += evoked;
	record->last_blink = time_s;
}

/* A generator of the calibrated model at fps recording into record. */
static struct generator *calibrated(int fps, uint64_t seed,
				    struct record *record)
{
	memset(record, 0, sizeof *record);
	struct generator_options options = {
		.fps = fps,
		.on_event = record_event,
		.on_blink = record_blink,
		.event_data = record,
		.model = GENERATOR_MODEL_CALIBRATED,
	};
	struct generator *generator;
	struct olhar_error err;
	if (generator_create(NULL, seed, &options, &generator, &err))
		fail_msg("generator_create: %s", err.message);
	return generator;
}

/* Pushes an action of behaviour kind (defaults) for frames at 25 fps. */
static void push(struct generator *generator, enum gdl_behaviour_kind kind,
		 long frames, void (*adjust)(struct gdl_behaviour *))
{
	struct generator_action action = { .name = gdl_behaviour_name(kind),
					   .frames = frames };
	gdl_behaviour_defaults(kind, &action.behaviour);
	if (adjust)
		adjust(&action.behaviour);
	struct olhar_error err;
	if (generator_push(generator, &action, &err))
		fail_msg("generator_push: %s", err.message);
}

static void talking(struct gdl_behaviour *behaviour)
{
	behaviour->mode = GDL_MODE_TALKING;
}

static void listening(struct gdl_behaviour *behaviour)
{
	behaviour->mode = GDL_MODE_LISTENING;
}

/* The mean and s.d. of a record's fixations to target. */
static void interval_figures(const struct record *record, int target,
			     double *mean, double *deviation)
{
	double n = (double)record->saccades[target];
	*mean = record->interval_sum[target] / n;
	*deviation = sqrt(record->interval_square_sum[target] / n - *mean * *mean);
}

/* Asserts |value - expected| <= share * expected, saying what. */
static void assert_near(const char *what, double value, double expected,
			double share)
{
	if (!(fabs(value - expected) <= share * expected))
		fail_msg("%s: %.4f, expected %.4f within %.0f %%", what, value,
			 expected, 100.0 * share);
}

/* Plays two hours of {"default", mode}; fills the time at mutual. */
static void two_hours(enum gdl_mode mode, uint64_t seed, struct record *record,
		      double *share)
{
	struct generator *generator = calibrated(5, seed, record);
	push(generator, GDL_BEHAVIOUR_DEFAULT, 2L * 3600 * 25,
	     mode == GDL_MODE_TALKING ? talking : listening);
	struct generator_frame frame;
	long long frames = 0, mutual = 0;
	while (generator_next_frame(generator, &frame)) {
		frames++;
		mutual += frame.target == GAZE_TARGET_MUTUAL;
	}
	generator_free(generator);
	*share = (double)mutual / frames;
}

static void test_two_hours_of_talking(void **state)
{
	(void)state;
	struct record record;
	double share;
	two_hours(GDL_MODE_TALKING, 7, &record, &share);
	if (fabs(share - 0.41) > 0.03)
		fail_msg("time at mutual %.4f, expected 0.41 +- 0.03", share);
	double mean, deviation;
	interval_figures(&record, GAZE_TARGET_MUTUAL, &mean, &deviation);
	assert_near("mutual fixation mean", mean, 3.13, 0.10);
	assert_near("mutual fixation s.d.", deviation, 3.16, 0.20);
	interval_figures(&record, GAZE_TARGET_AWAY, &mean, &deviation);
	assert_near("away fixation mean", mean, 0.927, 0.10);
	assert_near("away fixation s.d.", deviation, 0.80, 0.20);
	/* A look at mutual as seen, landing to leaving, is one fixation
	 * drawn; fixations away rise from the 100 ms floor. */
	assert_near("look seen mean", record.look_sum / record.looks, 3.13, 0.05);
	assert_true(record.short_away <= 0.05 * record.saccades[GAZE_TARGET_AWAY]);
	double per_minute = record.blinks / 120.0;
	if (per_minute < 18.0 || per_minute > 32.0)
		fail_msg("%.2f blinks a minute, expected 18..32", per_minute);
	double gap = record.blink_gap_sum / record.blink_gaps;
	double cv = sqrt(record.blink_gap_square_sum / record.blink_gaps -
			 gap * gap) / gap;
	if (cv < 0.4)
		fail_msg("blink interval CV %.3f, expected >= 0.4", cv);
	assert_int_equal(record.zero_saccades, 0);
}

static void test_two_hours_of_listening(void **state)
{
	(void)state;
	struct record record;
	double share;
	two_hours(GDL_MODE_LISTENING, 8, &record, &share);
	if (fabs(share - 0.75) > 0.03)
		fail_msg("time at mutual %.4f, expected 0.75 +- 0.03", share);
	double mean, deviation;
	interval_figures(&record, GAZE_TARGET_MUTUAL, &mean, &deviation);
	assert_near("mutual fixation mean", mean, 7.92, 0.05);
	interval_figures(&record, GAZE_TARGET_AWAY, &mean, &deviation);
	assert_near("away fixation mean", mean, 0.433, 0.05);
	assert_near("look seen mean", record.look_sum / record.looks, 7.92, 0.05);
	assert_true(record.short_away <= 0.05 * record.saccades[GAZE_TARGET_AWAY]);
	assert_int_equal(record.zero_saccades, 0);
}

/* How many of seeds first..first+count-1 show an away target below
 * (down) or above the eyes within a 6 s action of kind. */
static int seeds_showing(enum gdl_behaviour_kind kind, bool down,
			 uint64_t first, int count)
{
	int showing = 0;
	for (uint64_t seed = first; seed < first + (uint64_t)count; seed++) {
		struct record record;
		struct generator *generator = calibrated(5, seed, &record);
		push(generator, kind, 150, NULL);
		struct generator_frame frame;
		while (generator_next_frame(generator, &frame))
			;
		generator_free(generator);
		showing += down ? record.down_away : record.up_away;
	}
	return showing;
}

static void test_behaviours_show_within_seconds(void **state)
{
	(void)state;
	/* Without their opening, distress and irony start with an away look
	 * of their bias (80 % downward, upward); an away look the other way
	 * lasts 0.43 s, and the next decision is away again with p = 0.85.
	 * So a 6 s action shows its look with p ~ 0.96: every run of 20
	 * seeds among the first 1000 shows it in at least 16 (80 %), and a
	 * model that waits out the fixation under way (p ~ 0.8) fails. */
	for (int behaviour = 0; behaviour < 2; behaviour++) {
		enum gdl_behaviour_kind kind = behaviour == 0
						       ? GDL_BEHAVIOUR_DISTRESS
						       : GDL_BEHAVIOUR_IRONY;
		int total = 0, fewest = 20;
		for (uint64_t first = 1; first <= 1000; first += 20) {
			int showing = seeds_showing(kind, behaviour == 0, first, 20);
			total += showing;
			if (showing < fewest)
				fewest = showing;
		}
		print_message("%s shows its look in %d of 1000 seeds, at least "
			      "%d of each 20\n",
			      behaviour == 0 ? "distress" : "irony", total, fewest);
		if (fewest < 16 || total < 930)
			fail_msg("%s showed its look in %d of 1000 seeds and in "
				 "only %d of some 20 (>= 16 of every 20 wanted)",
				 behaviour == 0 ? "distress" : "irony", total, fewest);
	}
}

static void test_a_new_action_decides_at_once(void **state)
{
	(void)state;
	/* The eye at mutual, listening: the first decision is at t = 0, and
	 * 86 % of them look away, so most seeds move at once. */
	int at_once = 0;
	for (uint64_t seed = 1; seed <= 20; seed++) {
		struct record record;
		struct generator *generator = calibrated(25, seed, &record);
		push(generator, GDL_BEHAVIOUR_DISTRESS, 50, NULL);
		struct generator_frame frame;
		while (generator_next_frame(generator, &frame))
			;
		generator_free(generator);
		at_once += record.saccades[1] > 0 && record.first_event_time == 0.0;
	}
	if (at_once < 13)
		fail_msg("%d of 20 seeds moved at the action's start", at_once);
}

/* What a lookTo's events say of its first saccade: where the head heads. */
static void keep_head_target(const struct generator_event *event, void *data)
{
	double *head_yaw = data;
	if (!event->corrective && isnan(*head_yaw))
		*head_yaw = event->head_yaw_deg;
}

/* Plays lookTo magnitude to the right at 1000 fps from rest; returns how
 * far the line of sight is off the target at Lee's duration + settle_s,
 * the largest error after it, the head's target yaw and the largest eye
 * rotation. */
static void look_right(double magnitude, double settle_s, double *landing,
		       double *drift, double *head_yaw, double *eye_largest)
{
	struct generator_options options = {
		.fps = 1000, .model = GENERATOR_MODEL_CALIBRATED,
		.on_event = keep_head_target, .event_data = head_yaw,
	};
	struct generator *generator;
	struct olhar_error err;
	*head_yaw = NAN;
	if (generator_create(NULL, 3, &options, &generator, &err))
		fail_msg("generator_create: %s", err.message);
	test_push_look(generator, GDL_DIRECTION_RIGHT, magnitude, 75);
	double arrival = lee_duration_ms(magnitude) / 1000.0 + settle_s;
	struct generator_frame frame;
	*landing = -1.0;
	*drift = 0.0;
	*eye_largest = 0.0;
	while (generator_next_frame(generator, &frame)) {
		double off = hypot(frame.look_x_deg - magnitude, frame.look_y_deg);
		*eye_largest = fmax(*eye_largest,
				    hypot(frame.gaze_x_deg, frame.gaze_y_deg));
		if (frame.time_s + 1e-9 < arrival)
			continue;
		if (*landing < 0.0)
			*landing = off;
		*drift = fmax(*drift, off);
	}
	generator_free(generator);
}

static void test_look_to_lands_and_holds(void **state)
{
	(void)state;
	double landing, drift, head_yaw, eye;
	/* Within 1 degree by Lee's duration + 250 ms (the saccade lands
	 * short, a corrective one follows), then the line of sight holds but
	 * for the fixational movements. */
	look_right(35.0, 0.25, &landing, &drift, &head_yaw, &eye);
	if (landing > 1.0 || drift > 1.5)
		fail_msg("lookTo 35: %.4f off, drifted %.4f", landing, drift);
	/* The head heads for (35 - 20) + 0.25 * 20 = 20 degrees to the right
	 * (yaw < 0), and the eye stays within its range. */
	assert_true(fabs(head_yaw + 20.0) < 1e-3);
	assert_true(eye <= CALIBRATED_EYE_RANGE + 1e-6);
	/* 60 degrees: one movement, the eye within its range while the head
	 * turns 40 + 0.25 * 20 = 45 degrees. */
	look_right(60.0, 0.25, &landing, &drift, &head_yaw, &eye);
	if (landing > 1.0 || drift > 1.5)
		fail_msg("lookTo 60: %.4f off, drifted %.4f", landing, drift);
	assert_true(eye <= CALIBRATED_EYE_RANGE + 1e-6);
	assert_true(fabs(head_yaw + 45.0) < 1e-3);
}

static void test_look_limits_per_model(void **state)
{
	(void)state;
	struct generator_action action = { .name = "lookTo", .frames = 25 };
	gdl_behaviour_defaults(GDL_BEHAVIOUR_LOOK_TO, &action.behaviour);
	action.behaviour.magnitude = 45.0;
	struct olhar_error err;
	struct generator *generator;
	struct generator_options thesis = { .model = GENERATOR_MODEL_THESIS };
	assert_int_equal(generator_create(NULL, 1, &thesis, &generator, &err), 0);
	assert_int_equal(generator_push(generator, &action, &err), OLHAR_INVALID);
	assert_string_equal(err.message,
			    "action 1 ('lookTo'): magnitude 45 is out of [0, 27.5] "
			    "in the thesis model (the calibrated model, where the "
			    "head takes what the eyes cannot, allows up to 60)");
	generator_free(generator);
	assert_int_equal(generator_create(NULL, 1, NULL, &generator, &err), 0);
	assert_int_equal(generator_push(generator, &action, &err), OLHAR_OK);
	action.behaviour.magnitude = 61.0;
	assert_int_equal(generator_push(generator, &action, &err), OLHAR_INVALID);
	assert_string_equal(err.message,
			    "action 2 ('lookTo'): magnitude 61 is out of [0, 60]");
	generator_free(generator);
	struct generator_options unknown = { .model = (enum generator_model)7 };
	assert_int_equal(generator_create(NULL, 1, &unknown, &generator, &err),
			 OLHAR_INVALID);
	assert_string_equal(err.message,
			    "unknown gaze model 7; allowed: calibrated, thesis");
}

/* The frame at time t of a lookTo direction 20 with expression (may be
 * NULL) at 100 fps. */
static struct generator_frame look_frame(enum gdl_direction direction,
					 const struct gdl_expression *expression,
					 double t)
{
	struct record record;
	struct generator *generator = calibrated(100, 2, &record);
	struct generator_action action = { .name = "look", .frames = 50,
					   .expression = expression };
	struct gdl_expression with_look;
	if (expression) {
		with_look = *expression;
		with_look.has_behaviour = true;
		gdl_behaviour_defaults(GDL_BEHAVIOUR_LOOK_TO, &with_look.behaviour);
		with_look.behaviour.direction = direction;
		with_look.behaviour.magnitude = 20.0;
		action.expression = &with_look;
	} else {
		gdl_behaviour_defaults(GDL_BEHAVIOUR_LOOK_TO, &action.behaviour);
		action.behaviour.direction = direction;
		action.behaviour.magnitude = 20.0;
	}
	struct olhar_error err;
	if (generator_push(generator, &action, &err))
		fail_msg("generator_push: %s", err.message);
	struct generator_frame frame, found = { 0 };
	while (generator_next_frame(generator, &frame))
		if (fabs(frame.time_s - t) < 1e-9)
			found = frame;
	generator_free(generator);
	return found;
}

/* The value of FAP number in a frame. */
static int fap_of(const struct generator_frame *frame, int number)
{
	for (int i = 0; i < GENERATOR_FAP_COUNT; i++)
		if (generator_fap_numbers[i] == number)
			return frame->faps[i];
	fail_msg("FAP %d is not written", number);
	return 0;
}

/* How far the cornea of an eye pitched up by degrees moves up, IRISD. */
static double cornea_of(double degrees)
{
	return 12.0 / 11.7 * 1024.0 * sin(degrees * 3.14159265358979323846 / 180.0);
}

static void test_lids_follow_the_eye(void **state)
{
	(void)state;
	/* 1.5 s in: no blink is due so early at seed 2 (checked below). */
	struct generator_frame up = look_frame(GDL_DIRECTION_UP, NULL, 1.5);
	struct generator_frame down = look_frame(GDL_DIRECTION_DOWN, NULL, 1.5);
	struct generator_frame side = look_frame(GDL_DIRECTION_RIGHT, NULL, 1.5);
	assert_true(up.blink == 0.0 && down.blink == 0.0 && side.blink == 0.0);
	/* The upper lid follows the cornea, 12 mm * sin(pitch) in 11.7 mm
	 * iris diameters: 0.8 of it up, all of it down; the lower lid follows
	 * a little. The eye is 20 degrees off but for its fixational
	 * movements, which the lids follow too; the eye in the head is the
	 * line of sight less the head's part. */
	assert_true(fabs(up.look_y_deg - 20.0) < 1.5 && fabs(down.look_y_deg + 20.0) < 1.5);
	assert_true(fabs(up.gaze_y_deg - (up.look_y_deg + up.head_pitch_deg)) < 1e-6);
	assert_true(up.gaze_y_deg > 10.0 && down.gaze_y_deg < -10.0);
	double cornea_up = cornea_of(up.gaze_y_deg), cornea_down = -cornea_of(down.gaze_y_deg);
	assert_int_equal(fap_of(&up, 19), (int)lround(-0.8 * cornea_up));
	assert_int_equal(fap_of(&down, 19), (int)lround(cornea_down));
	assert_int_equal(fap_of(&up, 21), (int)lround(up.gaze_y_deg * 0.5 / 27.5 * 650.0));
	assert_int_equal(fap_of(&down, 21), (int)lround(down.gaze_y_deg * 0.5 / 27.5 * 200.0));
	assert_true(abs(fap_of(&side, 19)) <= (int)lround(cornea_of(1.5)));
	/* Sadness' fully lowered lids looking down: the expression's part is
	 * held to the cover limit, the eye's part added. */
	struct gdl_expression sad;
	gdl_expression_neutral(&sad);
	sad.lids_upper.count = 1;
	sad.lids_upper.moves[0] = (struct gdl_move){ GDL_SIDE_BOTH, GDL_LID_LOWERED,
						     1.0 };
	struct generator_frame sad_down = look_frame(GDL_DIRECTION_DOWN, &sad, 1.5);
	double cover = 4.25 / 11.7 * 1024.0;
	assert_int_equal(fap_of(&sad_down, 19),
			 (int)lround(cover - cornea_of(sad_down.gaze_y_deg)));
}

static void test_blinks_close_faster_than_they_open(void **state)
{
	(void)state;
	/* The first blink of static at 1000 fps: closing 70 ms to its
	 * amplitude, opening 175 ms, fast first (half open within 0.21 of
	 * the opening) then a slow tail. */
	struct record record;
	struct generator *generator = calibrated(1000, 4, &record);
	push(generator, GDL_BEHAVIOUR_STATIC, 250, NULL);
	struct generator_frame frame;
	double start = -1.0, peak = 0.0, peak_time = -1.0, half = -1.0, open = -1.0;
	double last = 0.0;
	while (generator_next_frame(generator, &frame)) {
		if (open >= 0.0)
			continue;
		if (start < 0.0 && frame.blink > 0.0)
			start = frame.time_s - 0.001;
		if (start >= 0.0 && frame.blink > peak) {
			peak = frame.blink;
			peak_time = frame.time_s;
		}
		if (peak_time >= 0.0 && half < 0.0 && frame.blink <= peak / 2.0)
			half = frame.time_s;
		if (peak_time >= 0.0 && frame.blink == 0.0 && last > 0.0)
			open = frame.time_s;
		last = frame.blink;
	}
	generator_free(generator);
	assert_true(start >= 0.0 && peak_time > start && open > peak_time);
	assert_true(peak >= 0.6 && peak <= 1.0);
	assert_true(fabs((peak_time - start) - 0.070) < 0.002);
	assert_true(fabs((open - peak_time) - 0.175) < 0.002);
	assert_true((half - peak_time) / (open - peak_time) < 0.25);
}

static void test_large_shifts_bring_a_blink(void **state)
{
	(void)state;
	struct record record;
	struct generator *generator = calibrated(25, 6, &record);
	for (int i = 0; i < 200; i++)
		test_push_look(generator, i % 2 ? GDL_DIRECTION_LEFT : GDL_DIRECTION_RIGHT,
		     40.0, 25);
	struct generator_frame frame;
	while (generator_next_frame(generator, &frame))
		;
	generator_free(generator);
	/* 199 shifts of 80 degrees (the first is 40): 97 % evoke a blink
	 * unless one is already under way. */
	if (record.evoked < 170 || record.evoked > 199)
		fail_msg("%lld gaze-evoked blinks of 199 shifts", record.evoked);
}

static void test_mutual_probability_gives_the_time_shares(void **state)
{
	(void)state;
	/* A share of 0 or 1 is a probability of 0 or 1; a look at mutual
	 * ends by looking away, so that after one the probability is 0;
	 * after a look away, talking's is near s (T_a + d) / ((1 - s)
	 * (T_m + d)) = 0.21 and listening's 0.18; it grows with the share;
	 * past what alternating gives (0.77 talking), every look away is
	 * followed by one at mutual and looks at mutual go on. */
	double after_away, after_mutual;
	calibrated_mutual_probabilities(0.0, GDL_MODE_TALKING, &after_away,
					&after_mutual);
	assert_true(after_away == 0.0 && after_mutual == 0.0);
	calibrated_mutual_probabilities(1.0, GDL_MODE_TALKING, &after_away,
					&after_mutual);
	assert_true(after_away == 1.0 && after_mutual == 1.0);
	double talking, listening;
	calibrated_mutual_probabilities(0.41, GDL_MODE_TALKING, &talking,
					&after_mutual);
	assert_true(after_mutual == 0.0);
	assert_true(talking > 0.20 && talking < 0.22);
	calibrated_mutual_probabilities(0.75, GDL_MODE_LISTENING, &listening,
					&after_mutual);
	assert_true(after_mutual == 0.0);
	assert_true(listening > 0.17 && listening < 0.19);
	calibrated_mutual_probabilities(0.5, GDL_MODE_TALKING, &after_away,
					&after_mutual);
	assert_true(after_away > talking);
	calibrated_mutual_probabilities(0.9, GDL_MODE_TALKING, &after_away,
					&after_mutual);
	assert_true(after_away == 1.0);
	assert_true(after_mutual > 0.0 && after_mutual < 1.0);
}

static void test_peak_velocity_on_the_main_sequence(void **state)
{
	(void)state;
	/* Hopf et al. 2018: 213 +- 29 (5), 352 +- 50 (15), 455 +- 67 (30). */
	assert_true(fabs(calibrated_peak_velocity(5.0) - 213.0) <= 29.0);
	assert_true(fabs(calibrated_peak_velocity(15.0) - 352.0) <= 50.0);
	assert_true(fabs(calibrated_peak_velocity(30.0) - 455.0) <= 67.0);
	/* It saturates: under 700 deg/s at 60 degrees, and rising. */
	assert_true(calibrated_peak_velocity(60.0) < 700.0);
	assert_true(calibrated_peak_velocity(60.0) > calibrated_peak_velocity(30.0));
}

/* Evaluates a copy of sample after breaking it with change; asserts that
 * the row `name` (and the report) fail. */
static void assert_breaks(const struct model_check_sample *sample,
			  void (*change)(struct model_check_sample *),
			  const char *name)
{
	struct model_check_sample broken = *sample;
	for (int mode = 0; mode < 2; mode++) {
		broken.magnitudes[mode] = malloc(
			(size_t)(sample->magnitude_count[mode] + 1) * sizeof(double));
		memcpy(broken.magnitudes[mode], sample->magnitudes[mode],
		       (size_t)sample->magnitude_count[mode] * sizeof(double));
	}
	change(&broken);
	struct model_check_report report;
	model_check_evaluate(&broken, &report);
	model_check_sample_free(&broken);
	if (test_report_row(&report, name)->ok || report.ok)
		fail_msg("row '%s' did not fail on a broken sample", name);
}

static void more_mutual_time(struct model_check_sample *s)
{
	s->mutual_frames[0] = (long long)(s->frames[0] * 0.45);
}
static void longer_mutual(struct model_check_sample *s)
{
	s->look_sum[0] *= 1.07;
	s->look_square_sum[0] *= 1.07 * 1.07;
}
static void wider_listening_looks(struct model_check_sample *s)
{
	s->look_square_sum[1] *= 1.5;
}
static void short_away_fixations(struct model_check_sample *s)
{
	s->short_away[1] = s->targets[1][GAZE_TARGET_AWAY] / 10;
}
static void crossing_the_face(struct model_check_sample *s)
{
	s->crossings[0] = (s->targets[0][0] + s->targets[0][1]) / 15;
}
static void narrower_away(struct model_check_sample *s)
{
	double n = (double)s->targets[0][1];
	double mean = s->interval_sum[0][1] / n;
	double square = s->interval_square_sum[0][1] / n;
	/* shrink the variance to 70 % */
	s->interval_square_sum[0][1] = n * (mean * mean +
					    0.7 * (square - mean * mean));
}
static void short_fixation(struct model_check_sample *s)
{
	s->shortest_interval = 0.08;
}
static void periodic_blinks(struct model_check_sample *s)
{
	double n = (double)s->blink_intervals[0];
	double mean = s->blink_interval_sum[0] / n;
	s->blink_interval_square_sum[0] = n * mean * mean * 1.01;
}
static void slow_blinks(struct model_check_sample *s)
{
	s->blinks[0] = (long long)(s->blinks[0] * 0.8);
}
static void no_evoked_blinks(struct model_check_sample *s)
{
	s->accompanied_shifts = s->large_shifts / 2;
}
static void fast_saccades(struct model_check_sample *s)
{
	s->peak_velocity[1] = 595.0 * 1.5;
}
static void missed_landing(struct model_check_sample *s)
{
	s->landing_error = 5.2;
}
static void drifting(struct model_check_sample *s)
{
	s->drift = 5.2;
}
static void eye_too_far(struct model_check_sample *s)
{
	s->eye_range = 40.0;
}

static void test_model_check_passes_and_catches_errors(void **state)
{
	(void)state;
	struct model_check_sample sample;
	struct olhar_error err;
	assert_int_equal(model_check_draw(60000, 5, GENERATOR_MODEL_CALIBRATED,
					  &sample, &err),
			 OLHAR_OK);
	struct model_check_sample copy = sample;
	struct model_check_report report;
	for (int mode = 0; mode < 2; mode++) {
		copy.magnitudes[mode] = malloc(
			(size_t)sample.magnitude_count[mode] * sizeof(double));
		memcpy(copy.magnitudes[mode], sample.magnitudes[mode],
		       (size_t)sample.magnitude_count[mode] * sizeof(double));
	}
	model_check_evaluate(&copy, &report);
	model_check_sample_free(&copy);
	for (size_t i = 0; i < report.count; i++)
		if (!report.rows[i].ok)
			fail_msg("row '%s' is off: %g against %s",
				 report.rows[i].statistic, report.rows[i].observed,
				 report.rows[i].published);
	assert_true(report.ok);
	assert_breaks(&sample, more_mutual_time, "time at mutual talking");
	assert_breaks(&sample, longer_mutual, "look seen talking mutual mean s");
	assert_breaks(&sample, wider_listening_looks,
		      "look seen listening mutual s.d. s");
	assert_breaks(&sample, narrower_away, "fixation talking away s.d. s");
	assert_breaks(&sample, short_away_fixations,
		      "away under 150 ms share listening");
	assert_breaks(&sample, crossing_the_face, "across the face share talking");
	assert_breaks(&sample, short_fixation, "shortest interval s");
	assert_breaks(&sample, periodic_blinks, "blink interval CV talking");
	assert_breaks(&sample, slow_blinks, "blinks a minute talking");
	assert_breaks(&sample, no_evoked_blinks, "shifts > 33 deg with a blink");
	assert_breaks(&sample, fast_saccades, "peak velocity horizontal 15 deg/s");
	assert_breaks(&sample, missed_landing, "off lookTo 35 at D + 250 ms deg");
	assert_breaks(&sample, drifting, "drift after landing deg");
	assert_breaks(&sample, eye_too_far, "eye in head largest deg");
	model_check_sample_free(&sample);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_two_hours_of_talking),
		cmocka_unit_test(test_two_hours_of_listening),
		cmocka_unit_test(test_behaviours_show_within_seconds),
		cmocka_unit_test(test_a_new_action_decides_at_once),
		cmocka_unit_test(test_look_to_lands_and_holds),
		cmocka_unit_test(test_look_limits_per_model),
		cmocka_unit_test(test_lids_follow_the_eye),
		cmocka_unit_test(test_blinks_close_faster_than_they_open),
		cmocka_unit_test(test_large_shifts_bring_a_blink),
		cmocka_unit_test(test_mutual_probability_gives_the_time_shares),
		cmocka_unit_test(test_peak_velocity_on_the_main_sequence),
		cmocka_unit_test(test_model_check_passes_and_catches_errors),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
