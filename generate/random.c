/*
 * generate/random.c: the generator's own pseudo-random numbers,
 * xoshiro256** (Blackman & Vigna) seeded through splitmix64, so that a
 * seed gives the same animation on every machine and C library.
 */
#include <math.h>

#include "generate/internal.h"

/* One step of splitmix64: advances *state and returns 64 mixed bits. */
static uint64_t splitmix64(uint64_t *state)
{
	uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
	return z ^ (z >> 31);
}

/* Rotates x left by k bits. */
static uint64_t rotate_left(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

void gaze_random_seed(struct gaze_random *random, uint64_t seed,
		      uint64_t stream)
{
	uint64_t mix = seed ^ (stream * 0xD1B54A32D192ED03ULL);
	for (int i = 0; i < 4; i++)
		random->state[i] = splitmix64(&mix);
}

uint64_t gaze_random_next(struct gaze_random *random)
{
	uint64_t *s = random->state;
	uint64_t result = rotate_left(s[1] * 5, 7) * 9;
	uint64_t t = s[1] << 17;
	s[2] ^= s[0];
	s[3] ^= s[1];
	s[1] ^= s[2];
	s[0] ^= s[3];
	s[2] ^= t;
	s[3] = rotate_left(s[3], 45);
	return result;
}

double gaze_random_uniform(struct gaze_random *random)
{
	return (double)(gaze_random_next(random) >> 11) * 0x1.0p-53;
}

double gaze_random_normal(struct gaze_random *random)
{
	/* 1 - u is in (0, 1], so the logarithm is finite. */
	double u = 1.0 - gaze_random_uniform(random);
	double v = gaze_random_uniform(random);
	return sqrt(-2.0 * log(u)) * cos(2.0 * GAZE_PI * v);
}
