/*
 * generate/lee.c: Lee, Badler & Badler's saccade model as the thesis gives
 * it (§4.1.3) with docs/design.md §8's two corrections: down-right is 7.79 %, and
 * the talking intervals are sampled from their densities (by rejection)
 * rather than by solving the polynomial for a uniform draw.
 *
 * Lee's intervals were measured in frames at 30 fps; they are converted to
 * seconds here and never meet the output rate.
 */
#include <math.h>

#include "generate/internal.h"

/* Table 4.3 in percent (down-right corrected), enum gdl_direction order. */
#define LEE_TABLE_SUM (16.80 + 7.44 + 17.69 + 6.46 + 15.54 + 7.79 + 20.38 + 7.89)
const double lee_direction_table[GDL_DIRECTION_COUNT] = {
	16.80 / LEE_TABLE_SUM, /* left */
	7.44 / LEE_TABLE_SUM,  /* up-left */
	17.69 / LEE_TABLE_SUM, /* up */
	6.46 / LEE_TABLE_SUM,  /* up-right */
	15.54 / LEE_TABLE_SUM, /* right */
	7.79 / LEE_TABLE_SUM,  /* down-right */
	20.38 / LEE_TABLE_SUM, /* down */
	7.89 / LEE_TABLE_SUM,  /* down-left */
};

/* Angles of the directions, counter-clockwise from the right. */
static const double direction_angles[GDL_DIRECTION_COUNT] = {
	180.0, 135.0, 90.0, 45.0, 0.0, 315.0, 270.0, 225.0,
};

/* Lee's intervals are in frames of this rate. */
#define LEE_FRAME_RATE 30.0

/* The talking densities' supports, in frames at 30 fps. */
#define TALKING_MUTUAL_END 345.36
#define TALKING_AWAY_END 60.85

/* The listening Normals, in frames at 30 fps. */
#define LISTENING_MUTUAL_MEAN 237.5
#define LISTENING_MUTUAL_DEVIATION 47.1
#define LISTENING_AWAY_MEAN 13.0
#define LISTENING_AWAY_DEVIATION 7.1

double lee_direction_angle(enum gdl_direction direction)
{
	return direction_angles[direction];
}

double lee_magnitude_cap(enum gdl_mode mode)
{
	return mode == GDL_MODE_TALKING ? LEE_MAGNITUDE_CAP_TALKING
					: LEE_MAGNITUDE_CAP_LISTENING;
}

double lee_mutual_probability(enum gdl_mode mode)
{
	return mode == GDL_MODE_TALKING ? LEE_MUTUAL_TALKING
					: LEE_MUTUAL_LISTENING;
}

double lee_magnitude(struct gaze_random *random, enum gdl_mode mode)
{
	/* 1 - u is in (0, 1], so P is in (0, 15]. */
	double p = 15.0 * (1.0 - gaze_random_uniform(random));
	double magnitude = -6.9 * log(p / 15.7);
	double cap = lee_magnitude_cap(mode);
	return magnitude > cap ? cap : magnitude;
}

double lee_magnitude_cdf(double magnitude, enum gdl_mode mode)
{
	/* A <= a  <=>  P >= 15.7 exp(-a / 6.9), P uniform in (0, 15]. */
	if (magnitude >= lee_magnitude_cap(mode))
		return 1.0;
	double p = 15.7 * exp(-magnitude / 6.9);
	if (p >= 15.0)
		return 0.0;
	return (15.0 - p) / 15.0;
}

enum gdl_direction lee_direction(struct gaze_random *random,
				 const double weights[GDL_DIRECTION_COUNT])
{
	double total = 0.0;
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++)
		total += weights[i];
	double pick = gaze_random_uniform(random) * total;
	int last = 0;
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++) {
		if (weights[i] <= 0.0)
			continue;
		last = i;
		if (pick < weights[i])
			return (enum gdl_direction)i;
		pick -= weights[i];
	}
	/* Rounding can leave a sliver past the last weight. */
	return (enum gdl_direction)last;
}

double lee_duration_ms(double delta_deg)
{
	return LEE_DURATION_BASE_MS + LEE_DURATION_SLOPE_MS * delta_deg;
}

double lee_profile(double t)
{
	if (t <= 0.0)
		return 0.0;
	if (t >= 1.0)
		return 1.0;
	double root_pi = sqrt(GAZE_PI);
	double edge = erf(3.0 * root_pi / 2.0);
	double x = 6.0 * t;
	return (erf(root_pi * (x - 3.0) / 2.0) + edge) / (2.0 * edge);
}

/* Lee's talking, mutual density (Eq. 4.4), unnormalised. */
static double talking_mutual_density(double x)
{
	return 2.5524e-4 * x * x - 0.1763 * x + 32.2815;
}

/* Lee's talking, away density (Eq. 4.5), unnormalised. */
static double talking_away_density(double x)
{
	return 1.8798e-5 * x * x * x * x - 0.0034 * x * x * x +
	       0.2262 * x * x - 6.7021 * x + 78.831;
}

/* Draws from density on [0, end] whose largest value is peak, by
 * rejection: uniform points under the flat roof, kept when under the
 * curve. Both talking densities fall from their value at 0. */
static double draw_by_rejection(struct gaze_random *random,
				double (*density)(double), double end,
				double peak)
{
	for (;;) {
		double x = gaze_random_uniform(random) * end;
		double height = gaze_random_uniform(random) * peak;
		if (height < density(x))
			return x;
	}
}

/* One interval draw in frames at 30 fps, before the 50 ms minimum. */
static double draw_frames(struct gaze_random *random, enum gdl_mode mode,
			  enum gaze_target target)
{
	if (mode == GDL_MODE_TALKING && target == GAZE_TARGET_MUTUAL)
		return draw_by_rejection(random, talking_mutual_density,
					 TALKING_MUTUAL_END,
					 talking_mutual_density(0.0));
	if (mode == GDL_MODE_TALKING)
		return draw_by_rejection(random, talking_away_density,
					 TALKING_AWAY_END,
					 talking_away_density(0.0));
	if (target == GAZE_TARGET_MUTUAL)
		return LISTENING_MUTUAL_MEAN +
		       LISTENING_MUTUAL_DEVIATION * gaze_random_normal(random);
	return LISTENING_AWAY_MEAN +
	       LISTENING_AWAY_DEVIATION * gaze_random_normal(random);
}

double lee_interval(struct gaze_random *random, enum gdl_mode mode,
		    enum gaze_target target)
{
	for (;;) {
		double seconds = draw_frames(random, mode, target) /
				 LEE_FRAME_RATE;
		if (seconds >= LEE_MINIMUM_INTERVAL_S)
			return seconds;
	}
}

double lee_interval_published_mean(enum gdl_mode mode,
				   enum gaze_target target)
{
	if (mode == GDL_MODE_TALKING)
		return target == GAZE_TARGET_MUTUAL ? 3.358 : 0.426;
	return target == GAZE_TARGET_MUTUAL ? 7.917 : 0.460;
}
