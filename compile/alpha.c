/*
 * Krippendorff's alpha for nominal data with missing values, as in
 * "Computing Krippendorff's Alpha-Reliability" (K. Krippendorff, 2011):
 * the coincidences within each pairable unit, weighted 1 / (m_u − 1),
 * give the observed agreement; the pairable values' totals the expected.
 * For nominal data only the diagonal of the coincidence matrix and the
 * value totals are needed:
 *
 *   alpha = 1 − (n − 1) · (n − Σ_c o_cc) / (n² − Σ_c n_c²)
 *
 * Undefined when there is no pairable value (n = 0) or no variation
 * (every pairable value the same: n² = Σ n_c²).
 *
 * The same units give Fleiss' kappa (J. L. Fleiss, "Measuring nominal
 * scale agreement among many raters", 1971, eq. 1-9): P_u, the agreeing
 * share of unit u's pairs of coders, averaged over the units, against
 * P_e = Σ_c p_c², p_c the share of all values that are c. With m_u coders
 * of unit u, P_u = Σ_c n_uc (n_uc − 1) / (m_u (m_u − 1)), Fleiss' own when
 * every unit has the same number of coders.
 */
#include <stdlib.h>
#include <string.h>

#include "compile/compile.h"

void agreement_accumulator_init(struct agreement_accumulator *accumulator)
{
	memset(accumulator, 0, sizeof *accumulator);
}

void agreement_accumulator_free(struct agreement_accumulator *accumulator)
{
	free(accumulator->value_totals);
	memset(accumulator, 0, sizeof *accumulator);
}

/* Makes value_totals hold index value. */
static void reserve_value(struct agreement_accumulator *accumulator, int value)
{
	size_t needed = (size_t)value + 1;
	if (needed <= accumulator->value_capacity)
		return;
	size_t capacity = accumulator->value_capacity ? accumulator->value_capacity : 8;
	while (capacity < needed)
		capacity *= 2;
	accumulator->value_totals = xrealloc(accumulator->value_totals,
					     capacity * sizeof *accumulator->value_totals);
	memset(accumulator->value_totals + accumulator->value_capacity, 0,
	       (capacity - accumulator->value_capacity) *
		       sizeof *accumulator->value_totals);
	accumulator->value_capacity = capacity;
}

/* Orders value indices. */
static int compare_ints(const void *a, const void *b)
{
	int left = *(const int *)a, right = *(const int *)b;
	return (left > right) - (left < right);
}

void agreement_accumulator_add_unit(struct agreement_accumulator *accumulator,
				    const int *values, size_t count)
{
	if (count < 2)
		return;
	int *sorted = xmalloc(count * sizeof *sorted);
	memcpy(sorted, values, count * sizeof *sorted);
	qsort(sorted, count, sizeof *sorted, compare_ints);
	double weight = 1.0 / (double)(count - 1);
	int64_t agreeing_pairs = 0;
	for (size_t start = 0; start < count;) {
		size_t end = start;
		while (end < count && sorted[end] == sorted[start])
			end++;
		int64_t same = (int64_t)(end - start);
		reserve_value(accumulator, sorted[start]);
		accumulator->value_totals[sorted[start]] += same;
		accumulator->agreeing += (double)(same * (same - 1)) * weight;
		agreeing_pairs += same * (same - 1) / 2;
		start = end;
	}
	free(sorted);
	int64_t pairs = (int64_t)(count * (count - 1) / 2);
	/* Fleiss' P_u: the share of the unit's pairs of coders that agree. */
	accumulator->fleiss_agreement += (double)agreeing_pairs / (double)pairs;
	accumulator->disagreeing_pairs += pairs - agreeing_pairs;
	accumulator->units++;
	accumulator->values += (int64_t)count;
	accumulator->pairs += pairs;
}

void agreement_accumulator_figure(const struct agreement_accumulator *accumulator,
				  struct agreement_figure *figure)
{
	memset(figure, 0, sizeof *figure);
	figure->units = accumulator->units;
	figure->values = accumulator->values;
	figure->pairs = accumulator->pairs;
	double n = (double)accumulator->values;
	if (accumulator->values < 2)
		return;
	double squares = 0.0;
	for (size_t c = 0; c < accumulator->value_capacity; c++)
		squares += (double)accumulator->value_totals[c] *
			   (double)accumulator->value_totals[c];
	double expected = n * n - squares;
	figure->observed_disagreement = (n - accumulator->agreeing) / n;
	figure->expected_disagreement = expected / (n * (n - 1.0));
	if (expected <= 0.0)
		return;
	figure->defined = true;
	figure->alpha = 1.0 - (n - 1.0) * (n - accumulator->agreeing) / expected;
	/* Fleiss' kappa: mean P_u against the chance agreement of the
	 * pooled shares, Σ_c (n_c / n)². */
	double chance = squares / (n * n);
	if (accumulator->units > 0 && chance < 1.0) {
		double observed = accumulator->fleiss_agreement /
				  (double)accumulator->units;
		figure->fleiss = true;
		figure->fleiss_kappa = (observed - chance) / (1.0 - chance);
	}
}

void agreement_alpha_matrix(const int *values, size_t coders, size_t units,
			    struct agreement_figure *figure)
{
	struct agreement_accumulator accumulator;
	agreement_accumulator_init(&accumulator);
	int *unit_values = xmalloc((coders ? coders : 1) * sizeof *unit_values);
	for (size_t unit = 0; unit < units; unit++) {
		size_t count = 0;
		for (size_t coder = 0; coder < coders; coder++) {
			int value = values[coder * units + unit];
			if (value >= 0)
				unit_values[count++] = value;
		}
		agreement_accumulator_add_unit(&accumulator, unit_values, count);
	}
	free(unit_values);
	agreement_accumulator_figure(&accumulator, figure);
	agreement_accumulator_free(&accumulator);
}
