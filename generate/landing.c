/*
 * generate/landing.c: where the calibrated model's saccades land (docs/
 * generate.md, "Landing"). A saccade falls a little short of its aim,
 * the more so the larger it is, with a spread that grows with its size;
 * when it misses by enough, a corrective saccade follows 100-200 ms after
 * it lands and takes the line of sight to the aim.
 */
#include <math.h>

#include "generate/internal.h"

double landing_gain(struct gaze_random *random, double amplitude_deg)
{
	if (amplitude_deg < LANDING_SMALLEST_DEG)
		return 1.0;
	double reach = amplitude_deg < LANDING_FULL_UNDERSHOOT_DEG
			       ? amplitude_deg / LANDING_FULL_UNDERSHOOT_DEG
			       : 1.0;
	double mean = 1.0 - LANDING_UNDERSHOOT * reach;
	double spread = LANDING_GAIN_SD * reach;
	double gain;
	do
		gain = mean + spread * gaze_random_normal(random);
	while (fabs(gain - mean) > LANDING_GAIN_LIMIT * spread);
	return gain;
}

bool landing_needs_correction(double error_deg)
{
	return error_deg >= LANDING_CORRECTIVE_SMALLEST_DEG;
}

double landing_corrective_latency(struct gaze_random *random)
{
	return LANDING_CORRECTIVE_EARLIEST_S +
	       (LANDING_CORRECTIVE_LATEST_S - LANDING_CORRECTIVE_EARLIEST_S) *
		       gaze_random_uniform(random);
}

bool landing_corrective_fits(double start, double duration_s, double next)
{
	return start + duration_s + LANDING_CORRECTIVE_LEAST_FIXATION_S <= next;
}
