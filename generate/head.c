/*
 * generate/head.c: the calibrated model's head in a gaze shift (docs/
 * generate.md, "Eye and head"). How far the head turns comes from the
 * shift's amplitude and where the eye starts in the head (Freedman &
 * Sparks 1997): what would leave the eye beyond its eye-only range, plus
 * a share of the rest. The head moves along a quintic that starts from
 * its position, velocity and acceleration of the moment and comes to rest
 * on its target, so a new shift may take it over in flight; the larger
 * the movement, the longer and the faster.
 */
#include <math.h>

#include "generate/internal.h"

void head_shift(double look_x, double look_y, double aim_x, double aim_y,
		double *head_x, double *head_y)
{
	double dx = aim_x - look_x, dy = aim_y - look_y;
	double amplitude = sqrt(dx * dx + dy * dy);
	if (amplitude > 0.0) {
		double ux = dx / amplitude, uy = dy / amplitude;
		/* The eye in the head, along the shift: > 0 already turned
		 * the way the shift goes. */
		double along = (look_x - *head_x) * ux + (look_y - *head_y) * uy;
		double beyond = along + amplitude - HEAD_EYE_ONLY_RANGE;
		double head = beyond > 0.0 ? beyond : 0.0;
		if (head < amplitude)
			head += HEAD_PROPENSITY * (amplitude - head);
		*head_x += head * ux;
		*head_y += head * uy;
	}
	/* Never leave the eye more than its range from the target. */
	double eye_x = aim_x - *head_x, eye_y = aim_y - *head_y;
	double eye = sqrt(eye_x * eye_x + eye_y * eye_y);
	if (eye > CALIBRATED_EYE_RANGE) {
		double keep = CALIBRATED_EYE_RANGE / eye;
		*head_x = aim_x - eye_x * keep;
		*head_y = aim_y - eye_y * keep;
	}
}

double head_movement_duration(double amplitude_deg)
{
	return HEAD_DURATION_BASE_S + HEAD_DURATION_PER_DEGREE_S * amplitude_deg;
}

double head_movement_latency(double amplitude_deg)
{
	if (amplitude_deg >= HEAD_LEAD_AMPLITUDE)
		return 0.0;
	return HEAD_LATENCY_S * (1.0 - amplitude_deg / HEAD_LEAD_AMPLITUDE);
}

void head_motion_rest(struct head_motion *motion, double value)
{
	*motion = (struct head_motion){ .coefficient = { value }, .target = value };
}

/* The motion's position (derivative 0), velocity (1) or acceleration (2)
 * at t: the quintic in s = (t - start) / duration, constant at its target
 * once it has ended. */
static double motion_derivative(const struct head_motion *motion, double t,
				int order)
{
	if (motion->duration <= 0.0 || t >= motion->start + motion->duration)
		return order == 0 ? motion->target : 0.0;
	double s = (t - motion->start) / motion->duration;
	if (s < 0.0)
		s = 0.0;
	const double *c = motion->coefficient;
	double d = motion->duration;
	if (order == 0)
		return c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
	if (order == 1)
		return (c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] +
			s * (4.0 * c[4] + s * 5.0 * c[5])))) / d;
	return (2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]))) /
	       (d * d);
}

double head_motion_value(const struct head_motion *motion, double t)
{
	return motion_derivative(motion, t, 0);
}

void head_motion_start(struct head_motion *motion, double t, double target,
		       double duration)
{
	double p0 = motion_derivative(motion, t, 0);
	double v0 = motion_derivative(motion, t, 1);
	double a0 = motion_derivative(motion, t, 2);
	if (duration <= 0.0 || (fabs(target - p0) < 1e-12 && fabs(v0) < 1e-9 &&
				fabs(a0) < 1e-9)) {
		head_motion_rest(motion, target);
		return;
	}
	/* p(s) = c0 + c1 s + ... + c5 s^5 with p, p', p'' at s = 0 those of
	 * the moment and p(1) = target, p'(1) = p''(1) = 0. */
	double c1 = v0 * duration, c2 = a0 * duration * duration / 2.0;
	double h = target - p0 - c1 - c2;
	double b = -(c1 + 2.0 * c2), c = -2.0 * c2;
	motion->coefficient[0] = p0;
	motion->coefficient[1] = c1;
	motion->coefficient[2] = c2;
	motion->coefficient[3] = 10.0 * h - 4.0 * b + c / 2.0;
	motion->coefficient[4] = 7.0 * b - 15.0 * h - c;
	motion->coefficient[5] = 6.0 * h - 3.0 * b + c / 2.0;
	motion->start = t;
	motion->duration = duration;
	motion->target = target;
}
