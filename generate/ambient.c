/*
 * generate/ambient.c: the calibrated head's ambient motion (docs/
 * generate.md, "Ambient head motion"). Speakers and listeners move their
 * heads gently all the time; each axis (yaw, pitch, roll) drifts from one
 * posture to the next, a posture drawn from a Normal of the mode's spread
 * every AMBIENT_SHORTEST_S to AMBIENT_LONGEST_S, along a smooth step. The
 * eyes counter-rotate, so the line of sight stays where it was.
 */
#include <math.h>

#include "generate/internal.h"

/* The s.d. of the postures drawn, degrees, [mode][axis]: yaw, pitch, roll
 * (olhar's own; speakers move their heads more than listeners, Hadar et
 * al. 1983). A smooth step between independent postures shows about 0.86
 * of that s.d. (the root of 26/35). */
static const double ambient_spread[2][AMBIENT_AXES] = {
	[GDL_MODE_TALKING] = { 2.2, 1.8, 1.2 },
	[GDL_MODE_LISTENING] = { 1.6, 1.4, 0.9 },
};

void ambient_init(struct ambient *ambient, uint64_t seed, bool on)
{
	*ambient = (struct ambient){ .on = on };
	gaze_random_seed(&ambient->random, seed, GAZE_STREAM_AMBIENT);
	ambient->next = on ? 0.0 : HUGE_VAL;
}

void ambient_event(struct ambient *ambient, double t, enum gdl_mode mode)
{
	double length = AMBIENT_SHORTEST_S +
			(AMBIENT_LONGEST_S - AMBIENT_SHORTEST_S) *
				gaze_random_uniform(&ambient->random);
	for (int axis = 0; axis < AMBIENT_AXES; axis++) {
		ambient->from[axis] = ambient->to[axis];
		ambient->to[axis] = ambient_spread[mode][axis] *
				    gaze_random_normal(&ambient->random);
	}
	ambient->start = t;
	ambient->length = length;
	ambient->next = t + length;
}

void ambient_offset(const struct ambient *ambient, double t,
		    double offset[AMBIENT_AXES])
{
	if (!ambient->on) {
		for (int axis = 0; axis < AMBIENT_AXES; axis++)
			offset[axis] = 0.0;
		return;
	}
	double s = ambient->length > 0.0 ? (t - ambient->start) / ambient->length
					 : 1.0;
	if (s < 0.0)
		s = 0.0;
	if (s > 1.0)
		s = 1.0;
	double step = s * s * (3.0 - 2.0 * s);
	for (int axis = 0; axis < AMBIENT_AXES; axis++)
		offset[axis] = ambient->from[axis] +
			       (ambient->to[axis] - ambient->from[axis]) * step;
}
