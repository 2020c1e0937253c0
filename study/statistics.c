/*
 * study/statistics.c: the statistics of a perception study's report, as
 * pure functions of numbers (docs/study.md, "Statistics"): mean, median,
 * Student's t interval, Wilcoxon's signed-rank test, Friedman's test with
 * Kendall's W, the exact binomial test with its Clopper–Pearson interval,
 * the distributions they need, and Williams' balanced Latin squares.
 * tests/test_study_statistics.c checks each against published worked
 * examples.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "study/study.h"

/* Two values this close (relative to their size) are equal: a mean of
 * Likert ratings computed two ways may differ in its last bit. */
#define STUDY_TIE_TOLERANCE 1e-9

/* True when a and b are equal but for rounding. */
static bool nearly_equal(double a, double b)
{
	double scale = fmax(1.0, fmax(fabs(a), fabs(b)));
	return fabs(a - b) <= STUDY_TIE_TOLERANCE * scale;
}

/* qsort's comparison of doubles, ascending. */
static int compare_doubles(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* ---- descriptive ---- */

double study_mean(const double *values, size_t count)
{
	if (count == 0)
		return NAN;
	double sum = 0.0;
	for (size_t i = 0; i < count; i++)
		sum += values[i];
	return sum / (double)count;
}

double study_median(const double *values, size_t count)
{
	if (count == 0)
		return NAN;
	double *sorted = xmalloc(count * sizeof *sorted);
	memcpy(sorted, values, count * sizeof *sorted);
	qsort(sorted, count, sizeof *sorted, compare_doubles);
	double median = count % 2 ? sorted[count / 2]
				  : (sorted[count / 2 - 1] + sorted[count / 2]) / 2.0;
	free(sorted);
	return median;
}

double study_standard_deviation(const double *values, size_t count)
{
	if (count < 2)
		return NAN;
	double mean = study_mean(values, count), sum = 0.0;
	for (size_t i = 0; i < count; i++)
		sum += (values[i] - mean) * (values[i] - mean);
	return sqrt(sum / (double)(count - 1));
}

bool study_t_interval(const double *values, size_t count, double level,
		      double *low, double *high)
{
	*low = *high = NAN;
	if (count < 2)
		return false;
	double mean = study_mean(values, count);
	double error = study_standard_deviation(values, count) / sqrt((double)count);
	double t = study_t_quantile(1.0 - (1.0 - level) / 2.0, (double)(count - 1));
	*low = mean - t * error;
	*high = mean + t * error;
	return true;
}

/* ---- distributions ---- */

double study_normal_upper(double z)
{
	return 0.5 * erfc(z / sqrt(2.0));
}

/*
 * The continued fraction of the regularized incomplete beta function,
 * evaluated by the modified Lentz method (its even and odd terms, as in
 * Abramowitz & Stegun 26.5.8); converges for x < (a + 1) / (a + b + 2).
 */
static double beta_fraction(double x, double a, double b)
{
	const double tiny = 1e-300;
	double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
	if (fabs(d) < tiny)
		d = tiny;
	d = 1.0 / d;
	double result = d;
	for (int m = 1; m <= 10000; m++) {
		double even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
		d = 1.0 + even * d;
		c = 1.0 + even / c;
		if (fabs(d) < tiny)
			d = tiny;
		if (fabs(c) < tiny)
			c = tiny;
		d = 1.0 / d;
		result *= d * c;
		double odd = -(a + m) * (a + b + m) * x /
			     ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
		d = 1.0 + odd * d;
		c = 1.0 + odd / c;
		if (fabs(d) < tiny)
			d = tiny;
		if (fabs(c) < tiny)
			c = tiny;
		d = 1.0 / d;
		double step = d * c;
		result *= step;
		if (fabs(step - 1.0) < 1e-15)
			break;
	}
	return result;
}

double study_regularized_beta(double x, double a, double b)
{
	if (x <= 0.0)
		return 0.0;
	if (x >= 1.0)
		return 1.0;
	double front = exp(lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) +
			   b * log1p(-x));
	if (x < (a + 1.0) / (a + b + 2.0))
		return front * beta_fraction(x, a, b) / a;
	return 1.0 - front * beta_fraction(1.0 - x, b, a) / b;
}

double study_t_cdf(double t, double df)
{
	double tail = 0.5 * study_regularized_beta(df / (df + t * t), df / 2.0, 0.5);
	return t > 0 ? 1.0 - tail : tail;
}

/* The x in [low, high] where the increasing function f reaches target,
 * by bisection to the last bits of a double. */
static double bisect(double (*f)(double, const double *), const double *parameters,
		     double target, double low, double high)
{
	for (int i = 0; i < 400 && high - low > 4 * DBL_EPSILON * fmax(1.0, fabs(low));
	     i++) {
		double middle = low + (high - low) / 2.0;
		if (f(middle, parameters) < target)
			low = middle;
		else
			high = middle;
	}
	return low + (high - low) / 2.0;
}

/* study_t_cdf as bisect wants it: parameters[0] is df. */
static double t_cdf_of(double t, const double *parameters)
{
	return study_t_cdf(t, parameters[0]);
}

double study_t_quantile(double p, double df)
{
	if (p == 0.5)
		return 0.0;
	if (p < 0.5)
		return -study_t_quantile(1.0 - p, df);
	double high = 1.0;
	while (study_t_cdf(high, df) < p && high < 1e12)
		high *= 2.0;
	return bisect(t_cdf_of, &df, p, 0.0, high);
}

/* The regularized lower incomplete gamma P(a, x) by its series, for
 * x < a + 1 (Abramowitz & Stegun 6.5.29). */
static double gamma_series(double a, double x)
{
	double term = 1.0 / a, sum = term;
	for (int n = 1; n < 10000; n++) {
		term *= x / (a + n);
		sum += term;
		if (fabs(term) < fabs(sum) * 1e-16)
			break;
	}
	return sum * exp(-x + a * log(x) - lgamma(a));
}

/* The regularized upper incomplete gamma Q(a, x) by its continued
 * fraction (modified Lentz), for x >= a + 1 (A&S 6.5.31). */
static double gamma_fraction(double a, double x)
{
	const double tiny = 1e-300;
	double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, result = d;
	for (int i = 1; i < 10000; i++) {
		double an = -i * (i - a);
		b += 2.0;
		d = an * d + b;
		if (fabs(d) < tiny)
			d = tiny;
		c = b + an / c;
		if (fabs(c) < tiny)
			c = tiny;
		d = 1.0 / d;
		double step = d * c;
		result *= step;
		if (fabs(step - 1.0) < 1e-16)
			break;
	}
	return exp(-x + a * log(x) - lgamma(a)) * result;
}

double study_chi_square_upper(double x, double df)
{
	if (x <= 0.0)
		return 1.0;
	double a = df / 2.0, half = x / 2.0;
	if (half < a + 1.0)
		return 1.0 - gamma_series(a, half);
	return gamma_fraction(a, half);
}

/* study_regularized_beta as bisect wants it: parameters are a and b. */
static double beta_of(double x, const double *parameters)
{
	return study_regularized_beta(x, parameters[0], parameters[1]);
}

double study_beta_quantile(double p, double a, double b)
{
	double parameters[2] = { a, b };
	return bisect(beta_of, parameters, p, 0.0, 1.0);
}

/* ---- ranks ---- */

/* One value to rank and where it came from. */
struct ranked {
	double value;
	size_t index;
};

static int compare_ranked(const void *a, const void *b)
{
	return compare_doubles(&((const struct ranked *)a)->value,
			       &((const struct ranked *)b)->value);
}

/*
 * Ranks count values, ties (nearly_equal) sharing the mean of their
 * ranks: doubled[i] gets twice value i's rank (a whole number even for
 * tied ranks). *tie_sum gets the sum of t^3 - t over the tie groups (t the
 * group's size), which the tests' variances correct for.
 */
static void rank_values(const double *values, size_t count, long *doubled,
			double *tie_sum)
{
	struct ranked *order = xmalloc((count ? count : 1) * sizeof *order);
	for (size_t i = 0; i < count; i++)
		order[i] = (struct ranked){ values[i], i };
	qsort(order, count, sizeof *order, compare_ranked);
	*tie_sum = 0.0;
	for (size_t first = 0; first < count;) {
		size_t last = first;
		while (last + 1 < count &&
		       nearly_equal(order[last + 1].value, order[first].value))
			last++;
		/* Ranks first + 1 .. last + 1 share their mean. */
		long shared = (long)(first + 1) + (long)(last + 1);
		for (size_t i = first; i <= last; i++)
			doubled[order[i].index] = shared;
		double t = (double)(last - first + 1);
		*tie_sum += t * t * t - t;
		first = last + 1;
	}
	free(order);
}

/* ---- Wilcoxon's signed-rank test ---- */

double study_signed_rank_normal_p(double w_plus, size_t n, double tie_sum,
				  bool continuity, double *z)
{
	double count = (double)n;
	double mean = count * (count + 1.0) / 4.0;
	double variance = count * (count + 1.0) * (2.0 * count + 1.0) / 24.0 -
			  tie_sum / 48.0;
	double distance = fabs(w_plus - mean);
	if (continuity)
		distance = fmax(0.0, distance - 0.5);
	double score = variance > 0 ? distance / sqrt(variance) : 0.0;
	if (z)
		*z = w_plus >= mean ? score : -score;
	return fmin(1.0, 2.0 * study_normal_upper(score));
}

/*
 * The exact two-sided p of W+ (as doubled ranks) under the null
 * hypothesis: each rank's sign + or - with probability 1/2, so the
 * distribution of the doubled sum of the positive ranks is built one rank
 * at a time (a convolution of the ranks). Conditional on the ties, as
 * they are.
 */
static double signed_rank_exact_p(const long *doubled, size_t n, long observed)
{
	long total = 0;
	for (size_t i = 0; i < n; i++)
		total += doubled[i];
	double *probability = xcalloc((size_t)total + 1, sizeof *probability);
	probability[0] = 1.0;
	long reach = 0;
	for (size_t i = 0; i < n; i++) {
		for (long sum = reach; sum >= 0; sum--) {
			double half = probability[sum] / 2.0;
			probability[sum] = half;
			probability[sum + doubled[i]] += half;
		}
		reach += doubled[i];
	}
	double lower = 0.0, upper = 0.0;
	for (long sum = 0; sum <= total; sum++) {
		if (sum <= observed)
			lower += probability[sum];
		if (sum >= observed)
			upper += probability[sum];
	}
	free(probability);
	return fmin(1.0, 2.0 * fmin(lower, upper));
}

void study_signed_rank(const double *differences, size_t count,
		       struct study_signed_rank *result)
{
	memset(result, 0, sizeof *result);
	double *kept = xmalloc((count ? count : 1) * sizeof *kept);
	bool *positive = xmalloc((count ? count : 1) * sizeof *positive);
	size_t n = 0;
	for (size_t i = 0; i < count; i++) {
		if (nearly_equal(differences[i], 0.0)) {
			result->zeros++;
			continue;
		}
		positive[n] = differences[i] > 0;
		kept[n++] = fabs(differences[i]);
	}
	result->n = n;
	result->p = 1.0;
	result->rank_biserial = NAN;
	if (n == 0) {
		free(kept);
		free(positive);
		return;
	}
	long *doubled = xmalloc(n * sizeof *doubled);
	double tie_sum;
	rank_values(kept, n, doubled, &tie_sum);
	long positive_doubled = 0, all_doubled = 0;
	for (size_t i = 0; i < n; i++) {
		all_doubled += doubled[i];
		if (positive[i])
			positive_doubled += doubled[i];
	}
	result->w_plus = positive_doubled / 2.0;
	result->w_minus = (all_doubled - positive_doubled) / 2.0;
	result->ties = tie_sum > 0;
	result->rank_biserial = (result->w_plus - result->w_minus) /
				(result->w_plus + result->w_minus);
	result->p_normal = study_signed_rank_normal_p(result->w_plus, n, tie_sum,
						      true, &result->z);
	result->exact = n <= STUDY_SIGNED_RANK_EXACT_MAX;
	result->p = result->exact
			    ? signed_rank_exact_p(doubled, n, positive_doubled)
			    : result->p_normal;
	free(doubled);
	free(kept);
	free(positive);
}

/* ---- Friedman's test ---- */

void study_friedman(const double *scores, size_t n, size_t k,
		    double *mean_ranks, struct study_friedman *result)
{
	memset(result, 0, sizeof *result);
	result->n = n;
	result->k = k;
	result->df = (double)k - 1.0;
	result->p = 1.0;
	result->statistic = NAN;
	result->kendall_w = NAN;
	if (n == 0 || k < 2)
		return;
	double *sums = xcalloc(k, sizeof *sums);
	long *doubled = xmalloc(k * sizeof *doubled);
	double ties = 0.0;
	for (size_t row = 0; row < n; row++) {
		double tie_sum;
		rank_values(scores + row * k, k, doubled, &tie_sum);
		ties += tie_sum;
		for (size_t column = 0; column < k; column++)
			sums[column] += doubled[column] / 2.0;
	}
	double rows = (double)n, columns = (double)k, squares = 0.0;
	for (size_t column = 0; column < k; column++) {
		double centred = sums[column] - rows * (columns + 1.0) / 2.0;
		squares += centred * centred;
		if (mean_ranks)
			mean_ranks[column] = sums[column] / rows;
	}
	double denominator = rows * columns * (columns + 1.0) -
			     ties / (columns - 1.0);
	if (denominator > 0) {
		result->statistic = 12.0 * squares / denominator;
		result->p = study_chi_square_upper(result->statistic, result->df);
		result->kendall_w = result->statistic / (rows * (columns - 1.0));
	}
	free(sums);
	free(doubled);
}

/* ---- the exact binomial test ---- */

/* P(X = k) for X ~ Binomial(n, p). */
static double binomial_probability(long k, long n, double p)
{
	if (p <= 0.0)
		return k == 0;
	if (p >= 1.0)
		return k == n;
	return exp(lgamma(n + 1.0) - lgamma(k + 1.0) - lgamma(n - k + 1.0) +
		   k * log(p) + (n - k) * log1p(-p));
}

void study_binomial(long successes, long trials, double chance,
		    struct study_binomial *result)
{
	memset(result, 0, sizeof *result);
	result->estimate = trials > 0 ? (double)successes / trials : NAN;
	result->p_two_sided = result->p_greater = 1.0;
	result->low = result->high = NAN;
	if (trials <= 0)
		return;
	/* Two-sided: every outcome no more likely than the one observed
	 * (with R's binom.test's relative allowance of 1e-7). */
	double observed = binomial_probability(successes, trials, chance);
	double two = 0.0, greater = 0.0;
	for (long k = 0; k <= trials; k++) {
		double probability = binomial_probability(k, trials, chance);
		if (probability <= observed * (1.0 + 1e-7))
			two += probability;
		if (k >= successes)
			greater += probability;
	}
	result->p_two_sided = fmin(1.0, two);
	result->p_greater = fmin(1.0, greater);
	/* Clopper & Pearson (1934): the exact 95 % interval from beta
	 * quantiles. */
	result->low = successes == 0
			      ? 0.0
			      : study_beta_quantile(0.025, (double)successes,
						    (double)(trials - successes + 1));
	result->high = successes == trials
			       ? 1.0
			       : study_beta_quantile(0.975, (double)(successes + 1),
						     (double)(trials - successes));
}

/* ---- Williams' designs ---- */

size_t study_williams_rows(size_t k)
{
	if (k <= 1)
		return 1;
	return k % 2 == 0 ? k : 2 * k;
}

void study_williams_row(size_t k, size_t row, size_t *order)
{
	if (k <= 1) {
		if (k == 1)
			order[0] = 0;
		return;
	}
	/* The first row goes 0, 1, k-1, 2, k-2, ...; row r adds r to each
	 * (mod k). For an odd k the next k rows are the first k reversed. */
	row %= study_williams_rows(k);
	size_t base = row % k;
	bool reversed = row >= k;
	for (size_t j = 0; j < k; j++) {
		size_t first = j == 0 ? 0 : j % 2 ? (j + 1) / 2 : k - j / 2;
		size_t position = reversed ? k - 1 - j : j;
		order[position] = (first + base) % k;
	}
}
