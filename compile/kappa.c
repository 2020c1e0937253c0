/*
 * Agreement beside alpha: Cohen's kappa of two coders (J. Cohen, "A
 * coefficient of agreement for nominal scales", 1960), Fleiss' kappa of
 * many (J. L. Fleiss, "Measuring nominal scale agreement among many
 * raters", 1971), and Krippendorff's bootstrap of alpha (A. F. Hayes & K.
 * Krippendorff, "Answering the call for a standard reliability measure
 * for coding data", 2007; K. Krippendorff, "Algorithm for bootstrapping a
 * distribution of alpha", 2006, revised 2011). docs/compile.md gives the
 * formulas and the worked examples tests/test_agreement.c checks.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "compile/compile.h"

bool agreement_cohen_kappa(const int64_t *table, size_t count, double *kappa)
{
	double total = 0, agreeing = 0, chance = 0;
	for (size_t row = 0; row < count; row++)
		for (size_t column = 0; column < count; column++)
			total += (double)table[row * count + column];
	if (total <= 0)
		return false;
	for (size_t value = 0; value < count; value++) {
		double first = 0, second = 0;
		for (size_t other = 0; other < count; other++) {
			first += (double)table[value * count + other];
			second += (double)table[other * count + value];
		}
		agreeing += (double)table[value * count + value];
		chance += (first / total) * (second / total);
	}
	if (chance >= 1.0)
		return false;
	*kappa = (agreeing / total - chance) / (1.0 - chance);
	return true;
}

bool agreement_fleiss_kappa(const int64_t *counts, size_t units, size_t values,
			    double *kappa)
{
	struct agreement_accumulator accumulator;
	agreement_accumulator_init(&accumulator);
	int *unit = xmalloc((values ? values : 1) * sizeof *unit);
	size_t unit_capacity = values ? values : 1;
	for (size_t u = 0; u < units; u++) {
		size_t count = 0;
		for (size_t c = 0; c < values; c++)
			count += (size_t)counts[u * values + c];
		if (count > unit_capacity) {
			unit_capacity = count;
			unit = xrealloc(unit, unit_capacity * sizeof *unit);
		}
		size_t at = 0;
		for (size_t c = 0; c < values; c++)
			for (int64_t k = 0; k < counts[u * values + c]; k++)
				unit[at++] = (int)c;
		agreement_accumulator_add_unit(&accumulator, unit, count);
	}
	free(unit);
	struct agreement_figure figure;
	agreement_accumulator_figure(&accumulator, &figure);
	agreement_accumulator_free(&accumulator);
	if (figure.fleiss)
		*kappa = figure.fleiss_kappa;
	return figure.fleiss;
}

/* splitmix64 (S. Vigna): the bootstrap's random numbers, the same for the
 * same seed on every machine. */
static uint64_t next_random(uint64_t *state)
{
	uint64_t z = (*state += 0x9E3779B97F4A7C15u);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
	return z ^ (z >> 31);
}

/* A uniform number in (0, 1). */
static double next_uniform(uint64_t *state)
{
	return ((double)(next_random(state) >> 11) + 0.5) * 0x1.0p-53;
}

/* The number of successes in trials draws of probability p: the gaps
 * between successes are geometric, so the work is about trials · p (the
 * failures are counted instead when p > 0.5). */
static int64_t binomial(int64_t trials, double p, uint64_t *state)
{
	if (p <= 0 || trials <= 0)
		return 0;
	if (p >= 1)
		return trials;
	bool flip = p > 0.5;
	double q = flip ? 1.0 - p : p;
	double log_miss = log1p(-q);
	int64_t hits = 0;
	double position = 0;
	for (;;) {
		position += floor(log(next_uniform(state)) / log_miss) + 1;
		if (position > (double)trials)
			break;
		hits++;
	}
	return flip ? trials - hits : hits;
}

/* Orders doubles. */
static int compare_doubles(const void *a, const void *b)
{
	double left = *(const double *)a, right = *(const double *)b;
	return (left > right) - (left < right);
}

void agreement_bootstrap(const struct agreement_accumulator *accumulator,
			 const int64_t *units_of_size, size_t sizes,
			 int64_t resamples, uint64_t seed,
			 struct agreement_figure *figure)
{
	figure->interval = false;
	figure->resamples = 0;
	if (!figure->defined || resamples <= 0 || accumulator->pairs <= 0)
		return;
	double n = (double)accumulator->values;
	double expected = figure->expected_disagreement;
	double p = (double)accumulator->disagreeing_pairs / (double)accumulator->pairs;
	double *alphas = xmalloc((size_t)resamples * sizeof *alphas);
	uint64_t state = seed;
	int64_t kept = 0;
	for (int64_t x = 0; x < resamples; x++) {
		double sum = 0;
		for (size_t m = 2; m < sizes; m++) {
			if (units_of_size[m] == 0)
				continue;
			int64_t draws = units_of_size[m] * (int64_t)(m * (m - 1) / 2);
			double weight = 2.0 / (n * expected * (double)(m - 1));
			sum += weight * (double)binomial(draws, p, &state);
		}
		double alpha = 1.0 - sum;
		if (alpha >= -1.0)
			alphas[kept++] = alpha;
	}
	if (kept > 0) {
		qsort(alphas, (size_t)kept, sizeof *alphas, compare_doubles);
		size_t low = (size_t)floor(0.025 * (double)kept);
		size_t high = (size_t)ceil(0.975 * (double)kept);
		if (high > 0)
			high--;
		figure->interval = true;
		figure->alpha_low = alphas[low];
		figure->alpha_high = alphas[high];
		figure->resamples = kept;
	}
	free(alphas);
}
