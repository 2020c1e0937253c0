/*
 * generate/measure.c: what an animation shows (docs/generate.md,
 * "Measuring an animation"): one expression played for a number of seeds
 * and seconds, its frames and saccades counted into shares of time, mean
 * angles and rates. `olhar check` sets these beside the observations.
 */
#include <math.h>
#include <string.h>

#include "generate/internal.h"

/* A line of sight closer than this to the primary position points in
 * no direction. */
#define MEASURE_CENTRE_DEG 1.0
/* "Down" and "up" mean beyond this many degrees. */
#define MEASURE_VERTICAL_DEG 3.0

/* What the callbacks count while one seed plays. */
struct counter {
	long long saccades;
	double saccade_degrees;
	long long blinks;
};

/* Counts a gaze shift and its size (a corrective saccade is part of the
 * shift it corrects, as an observer of the film sees it). */
static void count_saccade(const struct generator_event *event, void *data)
{
	struct counter *counter = data;
	if (event->corrective)
		return;
	double dx = event->to_x_deg - event->from_x_deg;
	double dy = event->to_y_deg - event->from_y_deg;
	counter->saccades++;
	counter->saccade_degrees += sqrt(dx * dx + dy * dy);
}

/* Counts a blink. */
static void count_blink(double time_s, bool evoked, void *data)
{
	(void)time_s;
	(void)evoked;
	struct counter *counter = data;
	counter->blinks++;
}

enum gdl_direction measure_direction_of(double x_deg, double y_deg)
{
	/* Sectors of 45 degrees centred on right (0), up-right (45), ... */
	static const enum gdl_direction sectors[GDL_DIRECTION_COUNT] = {
		GDL_DIRECTION_RIGHT, GDL_DIRECTION_UP_RIGHT, GDL_DIRECTION_UP,
		GDL_DIRECTION_UP_LEFT, GDL_DIRECTION_LEFT, GDL_DIRECTION_DOWN_LEFT,
		GDL_DIRECTION_DOWN, GDL_DIRECTION_DOWN_RIGHT,
	};
	double angle = atan2(y_deg, x_deg) * 180.0 / GAZE_PI;
	if (angle < 0.0)
		angle += 360.0;
	int sector = (int)floor((angle + 22.5) / 45.0) % GDL_DIRECTION_COUNT;
	return sectors[sector];
}

/* Plays one seed and adds its frames to the sums of measure. */
static int play_seed(const struct gdl_expression *expression,
		     const struct gdl_behaviour *behaviour,
		     enum generator_model model, uint64_t seed, long frames,
		     struct generator_measure *measure, double *away_frames,
		     struct olhar_error *err)
{
	struct counter counter = {0};
	struct generator_options options = {
		.fps = GENERATOR_STORYBOARD_FPS,
		.on_event = count_saccade,
		.on_blink = count_blink,
		.event_data = &counter,
		.model = model,
	};
	struct generator *generator;
	if (generator_create(NULL, seed, &options, &generator, err))
		return err->status;
	struct generator_action action = {
		.name = "measured",
		.expression = expression,
		.frames = frames,
	};
	if (behaviour != NULL)
		action.behaviour = *behaviour;
	if (generator_push(generator, &action, err)) {
		generator_free(generator);
		return err->status;
	}
	int lid = generator_fap_index(19) /* close_t_l_eyelid */;
	struct generator_frame frame;
	while (generator_next_frame(generator, &frame)) {
		measure->frames++;
		if (frame.target == GAZE_TARGET_MUTUAL)
			measure->mutual_share += 1.0;
		else if (hypot(frame.look_x_deg, frame.look_y_deg) >
			 MEASURE_CENTRE_DEG) {
			*away_frames += 1.0;
			measure->direction_share[measure_direction_of(
				frame.look_x_deg, frame.look_y_deg)] += 1.0;
		}
		if (frame.look_y_deg < -MEASURE_VERTICAL_DEG)
			measure->down_share += 1.0;
		if (frame.look_y_deg > MEASURE_VERTICAL_DEG)
			measure->up_share += 1.0;
		measure->mean_look_y_deg += frame.look_y_deg;
		measure->mean_head_pitch_deg += frame.head_pitch_deg;
		measure->mean_head_yaw_deg += frame.head_yaw_deg;
		measure->mean_upper_lid += frame.faps[lid];
	}
	generator_free(generator);
	measure->saccades += counter.saccades;
	measure->mean_saccade_deg += counter.saccade_degrees;
	measure->blinks += counter.blinks;
	return OLHAR_OK;
}

int generator_measure(const struct gdl_expression *expression,
		      const struct gdl_behaviour *behaviour,
		      enum generator_model model, int seeds, double seconds,
		      struct generator_measure *measure, struct olhar_error *err)
{
	memset(measure, 0, sizeof *measure);
	long frames = lround(seconds * GENERATOR_STORYBOARD_FPS);
	double away_frames = 0.0;
	for (int seed = 1; seed <= seeds; seed++)
		if (play_seed(expression, behaviour, model, (uint64_t)seed, frames,
			      measure, &away_frames, err))
			return err->status;
	double all = (double)measure->frames;
	double minutes = all / GENERATOR_STORYBOARD_FPS / 60.0;
	measure->seconds = all / GENERATOR_STORYBOARD_FPS;
	measure->mutual_share /= all;
	measure->away_share = away_frames / all;
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++)
		measure->direction_share[i] =
			away_frames > 0.0 ? measure->direction_share[i] / away_frames
					  : 0.0;
	measure->down_share /= all;
	measure->up_share /= all;
	measure->mean_look_y_deg /= all;
	measure->mean_head_pitch_deg /= all;
	measure->mean_head_yaw_deg /= all;
	measure->mean_upper_lid /= all;
	measure->blinks_per_minute = (double)measure->blinks / minutes;
	measure->saccades_per_minute = (double)measure->saccades / minutes;
	measure->mean_saccade_deg = measure->saccades > 0
					    ? measure->mean_saccade_deg /
						      (double)measure->saccades
					    : 0.0;
	return OLHAR_OK;
}
