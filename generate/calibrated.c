/*
 * generate/calibrated.c: what the calibrated model adds to Lee's engine,
 * each piece from a published measurement (docs/generate.md names them):
 * the fixation intervals fitted by moments with the 100 ms floor
 * accounted for, the mutual-gaze probability that gives Argyle & Cook's
 * shares of time, the saccade velocity profile, the head's share of a
 * gaze shift, the lids that follow the eye, and the blinks.
 */
#include <math.h>

#include "generate/internal.h"

/* Lee's intervals are frames at this rate. */
#define FRAMES_PER_SECOND 30.0

/* The standard normal's cumulative distribution and density. */
static double normal_cdf(double x)
{
	return 0.5 * erfc(-x / sqrt(2.0));
}

static double normal_density(double x)
{
	return exp(-0.5 * x * x) / sqrt(2.0 * GAZE_PI);
}

/* The published mean and s.d. of a mode and target, frames at 30 fps. */
static void published_frames(enum gdl_mode mode, enum gaze_target target,
			     double *mean, double *deviation)
{
	if (mode == GDL_MODE_TALKING && target == GAZE_TARGET_MUTUAL) {
		*mean = CALIBRATED_TALKING_MUTUAL_MEAN;
		*deviation = CALIBRATED_TALKING_MUTUAL_DEVIATION;
	} else if (mode == GDL_MODE_TALKING) {
		*mean = CALIBRATED_TALKING_AWAY_MEAN;
		*deviation = CALIBRATED_TALKING_AWAY_DEVIATION;
	} else if (target == GAZE_TARGET_MUTUAL) {
		*mean = CALIBRATED_LISTENING_MUTUAL_MEAN;
		*deviation = CALIBRATED_LISTENING_MUTUAL_DEVIATION;
	} else {
		*mean = CALIBRATED_LISTENING_AWAY_MEAN;
		*deviation = CALIBRATED_LISTENING_AWAY_DEVIATION;
	}
}

void calibrated_interval_published(enum gdl_mode mode, enum gaze_target target,
				   double *mean_s, double *deviation_s)
{
	published_frames(mode, target, mean_s, deviation_s);
	*mean_s /= FRAMES_PER_SECOND;
	*deviation_s /= FRAMES_PER_SECOND;
}

/* The mean and s.d. of a log-normal (log-mean mu, log-s.d. sigma) cut
 * below at floor, in closed form. */
static void lognormal_truncated(double mu, double sigma, double floor_value,
				double *mean, double *deviation)
{
	double log_floor = log(floor_value);
	double kept = normal_cdf((mu - log_floor) / sigma);
	double first = exp(mu + sigma * sigma / 2.0) *
		       normal_cdf((mu + sigma * sigma - log_floor) / sigma) / kept;
	double second = exp(2.0 * mu + 2.0 * sigma * sigma) *
			normal_cdf((mu + 2.0 * sigma * sigma - log_floor) / sigma) /
			kept;
	*mean = first;
	*deviation = sqrt(fmax(second - first * first, 0.0));
}

/* The mean and s.d. of a Normal (mu, sigma) cut below at floor. */
static void normal_truncated(double mu, double sigma, double floor_value,
			     double *mean, double *deviation)
{
	double alpha = (floor_value - mu) / sigma;
	double kept = 1.0 - normal_cdf(alpha);
	double lambda = normal_density(alpha) / kept;
	*mean = mu + sigma * lambda;
	*deviation = sigma * sqrt(fmax(1.0 + alpha * lambda - lambda * lambda, 0.0));
}

/* The log-normal's log-mean and log-s.d. of a mean and s.d. */
static void lognormal_parameters(double mean, double deviation, double *mu,
				 double *sigma)
{
	double variance = log(1.0 + (deviation / mean) * (deviation / mean));
	*mu = log(mean) - variance / 2.0;
	*sigma = sqrt(variance);
}

/*
 * Finds the untruncated mean and s.d. whose distribution, cut below at the
 * floor, has the published mean and s.d.: each round moves the untruncated
 * figures by what the truncated ones miss. Talking intervals are
 * log-normal, listening ones Normal.
 */
static void fit_one(enum gdl_mode mode, enum gaze_target target,
		    struct interval_fit *fit)
{
	double mean, deviation;
	published_frames(mode, target, &mean, &deviation);
	double floor_value = CALIBRATED_MINIMUM_INTERVAL_S * FRAMES_PER_SECOND;
	double m = mean, s = deviation;
	fit->shift = 0.0;
	/* A fixation away is the floor and a log-normal above it, with
	 * the published moments exactly: few fall near the floor. */
	if (target == GAZE_TARGET_AWAY) {
		fit->lognormal = true;
		fit->shift = floor_value;
		lognormal_parameters(mean - floor_value, deviation, &fit->location,
				     &fit->scale);
		return;
	}
	fit->lognormal = mode == GDL_MODE_TALKING;
	for (int round = 0; round < 400; round++) {
		double got_mean, got_deviation;
		if (fit->lognormal) {
			double mu, sigma;
			lognormal_parameters(m, s, &mu, &sigma);
			lognormal_truncated(mu, sigma, floor_value, &got_mean,
					    &got_deviation);
			m *= mean / got_mean;
		} else {
			normal_truncated(m, s, floor_value, &got_mean,
					 &got_deviation);
			m += mean - got_mean;
		}
		s *= deviation / got_deviation;
	}
	if (fit->lognormal)
		lognormal_parameters(m, s, &fit->location, &fit->scale);
	else {
		fit->location = m;
		fit->scale = s;
	}
}

bool calibrated_crosses_face(double x0, double y0, double x1, double y1)
{
	/* In units where the face is the unit disc. */
	x0 /= FACE_HALF_WIDTH_DEG;
	x1 /= FACE_HALF_WIDTH_DEG;
	y0 = (y0 - FACE_CENTRE_DEG) / FACE_HALF_HEIGHT_DEG;
	y1 = (y1 - FACE_CENTRE_DEG) / FACE_HALF_HEIGHT_DEG;
	if (hypot(x0, y0) <= 1.0 || hypot(x1, y1) <= 1.0)
		return false;
	double dx = x1 - x0, dy = y1 - y0;
	double length = dx * dx + dy * dy;
	double t = length > 0.0 ? -(x0 * dx + y0 * dy) / length : 0.0;
	t = fmin(fmax(t, 0.0), 1.0);
	return hypot(x0 + t * dx, y0 + t * dy) <= 1.0;
}

void calibrated_fit_intervals(struct interval_fits *fits)
{
	for (int mode = 0; mode < 2; mode++) {
		for (int target = 0; target < 2; target++)
			fit_one((enum gdl_mode)mode, (enum gaze_target)target,
				&fits->fit[mode][target]);
		/* Lee's own looks away in the mode. */
		struct gdl_behaviour lee;
		gdl_behaviour_defaults(GDL_BEHAVIOUR_DEFAULT, &lee);
		lee.mode = (enum gdl_mode)mode;
		struct gaze_plan plan;
		plan_prepare(&plan, &lee, (enum gdl_mode)mode,
			     GENERATOR_MODEL_CALIBRATED);
		fits->crossing[mode] = plan_crossing_chance(&plan, LEE_CROSSING_PAIRS);
	}
}

double calibrated_interval(const struct interval_fits *fits,
			   struct gaze_random *random, enum gdl_mode mode,
			   enum gaze_target target)
{
	const struct interval_fit *fit = &fits->fit[mode][target];
	for (;;) {
		double z = gaze_random_normal(random);
		double frames = fit->shift +
				(fit->lognormal ? exp(fit->location + fit->scale * z)
						: fit->location + fit->scale * z);
		double seconds = frames / FRAMES_PER_SECOND;
		if (seconds >= CALIBRATED_MINIMUM_INTERVAL_S)
			return seconds;
	}
}

/*
 * The share of time at mutual of decisions that go to mutual with
 * probability p after a look away and q after a look at mutual: the
 * chain spends pi_m = p / (1 - q + p) of its decisions at mutual, each
 * followed by its fixation (mean T_m or T_a); every change of target and
 * every look away from a point away is a flight of mean duration d,
 * counted to the target flown to.
 */
static double mutual_share_of(double p, double q, double mutual, double away,
			      double flight)
{
	double pi_m = p / (1.0 - q + p), pi_a = 1.0 - pi_m;
	double at_mutual = pi_m * mutual + pi_a * p * flight;
	double at_away = pi_a * away +
			 (pi_m * (1.0 - q) + pi_a * (1.0 - p)) * flight;
	return at_mutual / (at_mutual + at_away);
}

/* Bisects the probability (of after_away when vary_away, else of
 * after_mutual) that gives share. */
static double solve_share(double share, bool vary_away, double mutual,
			  double away, double flight)
{
	double low = 0.0, high = 1.0;
	for (int round = 0; round < 60; round++) {
		double middle = 0.5 * (low + high);
		double got = vary_away
				     ? mutual_share_of(middle, 0.0, mutual, away, flight)
				     : mutual_share_of(1.0, middle, mutual, away, flight);
		if (got < share)
			low = middle;
		else
			high = middle;
	}
	return 0.5 * (low + high);
}

void calibrated_mutual_probabilities(double share, enum gdl_mode mode,
				     double *after_away, double *after_mutual)
{
	double mutual, away, deviation;
	calibrated_interval_published(mode, GAZE_TARGET_MUTUAL, &mutual, &deviation);
	calibrated_interval_published(mode, GAZE_TARGET_AWAY, &away, &deviation);
	*after_mutual = 0.0;
	if (share <= 0.0) {
		*after_away = 0.0;
		return;
	}
	if (share >= 1.0) {
		*after_away = *after_mutual = 1.0;
		return;
	}
	/* A flight lasts about Lee's duration of his mean magnitude,
	 * 6.9 (1 + ln(15.7 / 15)) degrees. */
	double flight = lee_duration_ms(6.9 * (1.0 + log(15.7 / 15.0))) / 1000.0;
	/* A look at mutual ends by looking away, so that one look seen is
	 * one fixation drawn; only a share beyond what alternation gives
	 * lets a look at mutual go on. */
	if (mutual_share_of(1.0, 0.0, mutual, away, flight) >= share) {
		*after_away = solve_share(share, true, mutual, away, flight);
		return;
	}
	*after_away = 1.0;
	*after_mutual = solve_share(share, false, mutual, away, flight);
}

/* ---- the saccade's velocity profile ---- */

/*
 * The skewness (the share of the duration spent accelerating) of a
 * saccade of duration D: 1/2 up to 40 ms, 1/3 from 121 ms (a 40 degree
 * saccade), linear in D between.
 */
static double skewness_of(double duration_s)
{
	double short_s = SACCADE_SYMMETRIC_DURATION_S;
	double long_s = lee_duration_ms(SACCADE_SKEWED_AMPLITUDE) / 1000.0;
	if (duration_s <= short_s)
		return 0.5;
	if (duration_s >= long_s)
		return SACCADE_SKEWED_SKEWNESS;
	double share = (duration_s - short_s) / (long_s - short_s);
	return 0.5 + (SACCADE_SKEWED_SKEWNESS - 0.5) * share;
}

double calibrated_skew(double duration_s)
{
	/* v(t) = 6 t (1 - t)(1 + b (1 - 2t)) peaks at t = S when
	 * b = (1 - 2S) / (2S(1 - S) - (1 - 2S)^2). */
	double s = skewness_of(duration_s);
	double a = 1.0 - 2.0 * s;
	return a / (2.0 * s * (1.0 - s) - a * a);
}

double calibrated_profile(double t, double skew)
{
	if (t <= 0.0)
		return 0.0;
	if (t >= 1.0)
		return 1.0;
	double rest = 1.0 - t;
	return t * t * (3.0 - 2.0 * t) + 3.0 * skew * t * t * rest * rest;
}

/* The normalised velocity 6 t (1 - t)(1 + b (1 - 2t)) at t. */
static double profile_velocity(double t, double skew)
{
	return 6.0 * t * (1.0 - t) * (1.0 + skew * (1.0 - 2.0 * t));
}

double calibrated_peak_velocity(double delta_deg)
{
	double duration_s = lee_duration_ms(delta_deg) / 1000.0;
	double skew = calibrated_skew(duration_s);
	double s = skewness_of(duration_s);
	return profile_velocity(s, skew) * delta_deg / duration_s;
}

/* ---- lids ---- */

void calibrated_lid_follow(double eye_pitch_up_deg, double *upper, double *lower)
{
	/* Looking up raises both lids, looking down lowers them. */
	*upper = -eye_pitch_up_deg * LID_UPPER_PER_DEGREE;
	*lower = eye_pitch_up_deg * LID_LOWER_PER_DEGREE;
}

/* ---- blinks ---- */

double calibrated_blink_mean(enum gdl_mode mode, enum gdl_blink preset)
{
	double per_minute = mode == GDL_MODE_TALKING ? CALIBRATED_BLINKS_TALKING
						     : CALIBRATED_BLINKS_LISTENING;
	/* The presets keep the thesis' ratios to its default interval. */
	return 60.0 / per_minute * face_blink_interval(preset) /
	       face_blink_interval(GDL_BLINK_DEFAULT);
}

double calibrated_blink_interval(struct gaze_random *random, double mean_s)
{
	double mu, sigma;
	lognormal_parameters(mean_s, mean_s * CALIBRATED_BLINK_INTERVAL_CV, &mu,
			     &sigma);
	for (;;) {
		double gap = exp(mu + sigma * gaze_random_normal(random));
		if (gap >= CALIBRATED_BLINK_LENGTH_S)
			return gap;
	}
}
