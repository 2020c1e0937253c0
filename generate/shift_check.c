/*
 * generate/shift_check.c: the rows of `olhar model check --model
 * calibrated` on landing and on the head in gaze shifts (docs/
 * generate.md, "Landing", "Eye and head", "Ambient head motion"). The
 * gains, corrective saccades, small saccades and the head's share come
 * from the saccades of model_check.c's runs; the head's speed and
 * duration, the wide looks and the ambient motion from probes, every
 * frame read as generate writes it.
 */
#include <math.h>
#include <string.h>

#include "generate/internal.h"

/* The probes' frame rate, and how long each look is held (s). */
#define SHIFT_PROBE_FPS 250
#define SHIFT_PROBE_HOLD_S 2.0
#define SHIFT_PROBE_FRAMES 502 /* its frames, and one to spare */
/* The head has settled this long after a wide look starts (s). */
#define SHIFT_SETTLED_S 1.5
/* The shifts the rows take: the landing gain's from this size on, the
 * corrective saccades' over this, small saccades under this, the head's
 * share in this band (degrees). */
#define SHIFT_GAIN_SMALLEST_DEG 10.0
#define SHIFT_CORRECTED_OVER_DEG 15.0
#define SHIFT_SMALL_UNDER_DEG 5.0
#define SHIFT_SHARE_SMALLEST_DEG 30.0
#define SHIFT_SHARE_LARGEST_DEG 40.0
/* The head's duration counts the frames above this share of its peak
 * velocity. */
#define SHIFT_DURATION_SHARE 0.1
/* Static actions held this long for the ambient motion (s). */
#define SHIFT_AMBIENT_S 3600.0

static const double probe_amplitudes[SHIFT_CHECK_PROBES] = { 20.0, 40.0, 60.0 };

void shift_check_collect(struct shift_sample *sample, int mode,
			 const struct generator_event *event)
{
	double aim_x = event->aim_x_deg - event->from_x_deg;
	double aim_y = event->aim_y_deg - event->from_y_deg;
	double size = hypot(aim_x, aim_y);
	double realised = hypot(event->to_x_deg - event->from_x_deg,
				event->to_y_deg - event->from_y_deg);
	sample->realised[mode]++;
	sample->realised_small[mode] += realised < SHIFT_SMALL_UNDER_DEG;
	if (event->corrective) {
		if (sample->have_last && sample->last_size > SHIFT_CORRECTED_OVER_DEG) {
			double latency = event->time_s - sample->last_landing;
			sample->corrected += latency >= LANDING_CORRECTIVE_EARLIEST_S - 1e-9 &&
					     latency <= LANDING_CORRECTIVE_LATEST_S + 1e-9;
		}
		sample->have_last = false;
		return;
	}
	if (size >= SHIFT_GAIN_SMALLEST_DEG) {
		double gain = ((event->to_x_deg - event->from_x_deg) * aim_x +
			       (event->to_y_deg - event->from_y_deg) * aim_y) /
			      (size * size);
		sample->gains++;
		sample->gain_sum += gain;
		sample->gain_square_sum += gain * gain;
	}
	sample->wide += size > SHIFT_CORRECTED_OVER_DEG;
	sample->last_landing = event->time_s + event->duration_ms / 1000.0;
	sample->last_size = size;
	sample->have_last = true;
	if (sample->have_head[mode] && size >= SHIFT_SHARE_SMALLEST_DEG &&
	    size <= SHIFT_SHARE_LARGEST_DEG) {
		/* The head's move in the line of sight's axes (yaw > 0 turns
		 * left, pitch > 0 down), along the shift. */
		double head_x = -(event->head_yaw_deg - sample->last_head_yaw[mode]);
		double head_y = -(event->head_pitch_deg - sample->last_head_pitch[mode]);
		sample->shares[mode]++;
		sample->share_sum[mode] += (head_x * aim_x + head_y * aim_y) /
					   (size * size);
	}
	sample->last_head_yaw[mode] = event->head_yaw_deg;
	sample->last_head_pitch[mode] = event->head_pitch_deg;
	sample->have_head[mode] = true;
}

/* What a probe's event callback keeps: the first primary saccade. */
struct probe_shift {
	bool seen;
	double time_s, duration_s, aim_x, aim_y, head_yaw, head_pitch;
};

/* Keeps the probe's first primary saccade. */
static void keep_shift(const struct generator_event *event, void *data)
{
	struct probe_shift *shift = data;
	if (shift->seen || event->corrective)
		return;
	*shift = (struct probe_shift){
		true, event->time_s, event->duration_ms / 1000.0,
		event->aim_x_deg, event->aim_y_deg, event->head_yaw_deg,
		event->head_pitch_deg,
	};
}

/* Makes a generator at the probes' rate playing one lookTo of magnitude
 * degrees in direction, from rest at the primary position. */
static int start_look(uint64_t seed, enum gdl_direction direction,
		      double magnitude, struct probe_shift *shift,
		      struct generator **generator, struct olhar_error *err)
{
	struct generator_options options = {
		.fps = SHIFT_PROBE_FPS, .model = GENERATOR_MODEL_CALIBRATED,
		.on_event = keep_shift, .event_data = shift,
	};
	if (generator_create(NULL, seed, &options, generator, err))
		return err->status;
	struct generator_action action = {
		.name = "lookTo",
		.frames = (long)(SHIFT_PROBE_HOLD_S * GENERATOR_STORYBOARD_FPS),
	};
	gdl_behaviour_defaults(GDL_BEHAVIOUR_LOOK_TO, &action.behaviour);
	action.behaviour.direction = direction;
	action.behaviour.magnitude = magnitude;
	if (generator_push(*generator, &action, err)) {
		generator_free(*generator);
		*generator = NULL;
		return err->status;
	}
	return OLHAR_OK;
}

/* The head's speed and duration in looks of 20, 40 and 60 degrees. */
static int draw_head_probes(uint64_t seed, struct shift_sample *sample,
			    struct olhar_error *err)
{
	static double yaws[SHIFT_PROBE_FRAMES];
	for (int i = 0; i < SHIFT_CHECK_PROBES; i++) {
		struct probe_shift shift = { 0 };
		struct generator *generator;
		if (start_look(seed + (uint64_t)i, GDL_DIRECTION_RIGHT,
			       probe_amplitudes[i], &shift, &generator, err))
			return err->status;
		struct generator_frame frame;
		int count = 0;
		while (generator_next_frame(generator, &frame) &&
		       count < (int)(sizeof yaws / sizeof yaws[0]))
			yaws[count++] = frame.head_yaw_deg;
		generator_free(generator);
		double peak = 0.0;
		for (int k = 1; k < count; k++)
			peak = fmax(peak, fabs(yaws[k] - yaws[k - 1]) * SHIFT_PROBE_FPS);
		int first = -1, last = -1;
		for (int k = 1; k < count; k++)
			if (fabs(yaws[k] - yaws[k - 1]) * SHIFT_PROBE_FPS >=
			    SHIFT_DURATION_SHARE * peak) {
				if (first < 0)
					first = k;
				last = k;
			}
		double amplitude = fabs(shift.head_yaw);
		sample->head_speed_ratio[i] = amplitude > 0.0 ? peak / amplitude : 0.0;
		sample->head_duration[i] =
			first >= 0 ? (double)(last - first + 1) / SHIFT_PROBE_FPS : 0.0;
	}
	return OLHAR_OK;
}

/* Looks of 60 degrees, five in each of the eight directions: the
 * primary's miss, the line of sight at the law's duration + 250 ms, the
 * eye in the head once the head has settled. */
static int draw_wide_looks(uint64_t seed, struct shift_sample *sample,
			   struct olhar_error *err)
{
	double wide = probe_amplitudes[SHIFT_CHECK_PROBES - 1];
	double late = lee_duration_ms(wide) / 1000.0 + MODEL_CHECK_LATE_S;
	double miss_sum = 0.0;
	for (int look = 0; look < SHIFT_CHECK_WIDE_LOOKS; look++) {
		struct probe_shift shift = { 0 };
		struct generator *generator;
		enum gdl_direction direction =
			(enum gdl_direction)(look % GDL_DIRECTION_COUNT);
		if (start_look(seed + 100 + (uint64_t)look, direction, wide, &shift,
			       &generator, err))
			return err->status;
		struct generator_frame frame;
		bool primary = false, lateness = false, settled = false;
		while (generator_next_frame(generator, &frame)) {
			if (!shift.seen)
				continue;
			double since = frame.time_s - shift.time_s;
			double miss = hypot(frame.look_x_deg - shift.aim_x,
					    frame.look_y_deg - shift.aim_y);
			if (!primary && since >= shift.duration_s - 1e-9) {
				primary = true;
				miss_sum += miss / wide;
			}
			if (!lateness && since >= late - 1e-9) {
				lateness = true;
				sample->wide_late_miss = fmax(sample->wide_late_miss, miss);
			}
			if (!settled && since >= SHIFT_SETTLED_S - 1e-9) {
				settled = true;
				sample->wide_eye_settled =
					fmax(sample->wide_eye_settled,
					     hypot(frame.gaze_x_deg, frame.gaze_y_deg));
			}
		}
		generator_free(generator);
	}
	sample->wide_primary_miss = miss_sum / SHIFT_CHECK_WIDE_LOOKS;
	return OLHAR_OK;
}

/* The head's s.d. on each axis over an hour of static in each mode (the
 * head does nothing else there). */
static int draw_ambient(uint64_t seed, struct shift_sample *sample,
			struct olhar_error *err)
{
	for (int mode = 0; mode < 2; mode++) {
		struct gdl_expression expression;
		gdl_expression_neutral(&expression);
		gdl_behaviour_defaults(GDL_BEHAVIOUR_STATIC, &expression.behaviour);
		expression.has_behaviour = true;
		expression.mouth = mode == GDL_MODE_TALKING ? GDL_MOUTH_TALKING
							    : GDL_MOUTH_NONE;
		expression.has_mouth = true;
		struct generator_options options = {
			.fps = GENERATOR_STORYBOARD_FPS,
			.model = GENERATOR_MODEL_CALIBRATED,
		};
		struct generator *generator;
		if (generator_create(NULL, seed + 200 + (uint64_t)mode, &options,
				     &generator, err))
			return err->status;
		struct generator_action action = {
			.name = "static", .expression = &expression,
			.frames = (long)(SHIFT_AMBIENT_S * GENERATOR_STORYBOARD_FPS),
		};
		if (generator_push(generator, &action, err)) {
			generator_free(generator);
			return err->status;
		}
		double sum[3] = { 0 }, square[3] = { 0 };
		long long frames = 0;
		struct generator_frame frame;
		while (generator_next_frame(generator, &frame)) {
			double axes[3] = { frame.head_yaw_deg, frame.head_pitch_deg,
					   frame.head_roll_deg };
			for (int axis = 0; axis < 3; axis++) {
				sum[axis] += axes[axis];
				square[axis] += axes[axis] * axes[axis];
			}
			frames++;
		}
		generator_free(generator);
		for (int axis = 0; axis < 3; axis++) {
			double mean = sum[axis] / (double)frames;
			sample->ambient_sd[mode][axis] =
				sqrt(fmax(0.0, square[axis] / (double)frames - mean * mean));
		}
	}
	return OLHAR_OK;
}

int shift_check_draw(uint64_t seed, struct shift_sample *sample,
		     struct olhar_error *err)
{
	if (draw_head_probes(seed, sample, err) ||
	    draw_wide_looks(seed, sample, err) || draw_ambient(seed, sample, err))
		return err->status;
	return OLHAR_OK;
}

void shift_check_evaluate(const struct shift_sample *sample,
			  struct model_check_report *report)
{
	double n = (double)sample->gains;
	double gain = n > 0 ? sample->gain_sum / n : 0.0;
	double spread = n > 1 ? sqrt(fmax(0.0, (sample->gain_square_sum - n * gain * gain) /
						       (n - 1.0)))
			      : 0.0;
	model_check_add_row(report, "landing gain shifts >= 10 deg", gain,
			    "0.93 +- 0.03", "Lee's shifts",
			    fabs(gain - 0.93) <= 0.03);
	model_check_add_row(report, "landing gain s.d.", spread, "0.03 .. 0.08",
			    "of the amplitude", spread >= 0.03 && spread <= 0.08);
	double corrected = sample->wide > 0
				   ? (double)sample->corrected / (double)sample->wide
				   : 0.0;
	model_check_add_row(report, "corrected shifts > 15 deg", corrected,
			    ">= 0.50", "100-200 ms later", corrected >= 0.5);
	double small = sample->realised[GDL_MODE_TALKING] > 0
			       ? (double)sample->realised_small[GDL_MODE_TALKING] /
					 (double)sample->realised[GDL_MODE_TALKING]
			       : 0.0;
	model_check_add_row(report, "saccades under 5 deg talking", small,
			    "0.45 .. 0.60", "Malinov et al. 2000",
			    small >= 0.45 && small <= 0.60);
	static const char *const modes[2] = { "talking", "listening" };
	for (int mode = 0; mode < 2; mode++) {
		char name[64];
		double share = sample->shares[mode] > 0
				       ? sample->share_sum[mode] / (double)sample->shares[mode]
				       : 0.0;
		snprintf(name, sizeof name, "head share 30-40 deg shifts %s",
			 modes[mode]);
		model_check_add_row(report, name, share, ">= 0.25",
			       "the events' head", share >= 0.25);
	}
	bool growing = true;
	for (int i = 0; i < SHIFT_CHECK_PROBES; i++) {
		char name[64];
		snprintf(name, sizeof name, "head peak / amplitude lookTo %.0f",
			 probe_amplitudes[i]);
		model_check_add_row(report, name, sample->head_speed_ratio[i],
				    ">= 4 /s", "from rest",
				    sample->head_speed_ratio[i] >= 4.0);
		if (i > 0 && sample->head_duration[i] <= sample->head_duration[i - 1])
			growing = false;
	}
	model_check_add_row(report, "head duration lookTo 60 s",
			    sample->head_duration[SHIFT_CHECK_PROBES - 1],
			    "> lookTo 40, 20", "grows", growing);
	model_check_add_row(report, "lookTo 60 primary miss share",
			    sample->wide_primary_miss, "<= 0.10", "one movement",
			    sample->wide_primary_miss <= 0.10);
	model_check_add_row(report, "lookTo 60 miss at D + 250 ms deg",
			    sample->wide_late_miss, "<= 1", "40 looks",
			    sample->wide_late_miss <= 1.0);
	model_check_add_row(report, "eye in head after lookTo 60 deg",
			    sample->wide_eye_settled, "<= 20", "head settled",
			    sample->wide_eye_settled <= 20.0);
	static const char *const axes[3] = { "yaw", "pitch", "roll" };
	for (int mode = 0; mode < 2; mode++)
		for (int axis = 0; axis < 3; axis++) {
			char name[64];
			snprintf(name, sizeof name, "ambient head %s s.d. %s",
				 axes[axis], modes[mode]);
			double sd = sample->ambient_sd[mode][axis];
			bool roll = axis == 2;
			model_check_add_row(report, name, sd,
					    roll ? "0.3 .. 3" : "1 .. 3",
					    "static, 1 h",
					    sd >= (roll ? 0.3 : 1.0) && sd <= 3.0);
		}
}
