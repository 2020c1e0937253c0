/*
 * The statistics of the study report against published worked examples:
 * Wilcoxon's own paired example (1945, Darwin's maize as Fisher gave it)
 * with the exact and the normal p SciPy's documentation prints, a tied
 * example of that documentation, Hollander & Wolfe's Hamilton depression
 * scale data, Friedman's test on Hollander & Wolfe's rounding-first-base
 * times (R's friedman.test example) with Kendall's W, the exact binomial
 * test on Mendel's peas (Conover's example in R's binom.test), Student's
 * sleep data for the t interval (R's t.test), and Williams' designs as
 * crossdes::williams prints them. The exact signed-rank p with ties is also
 * checked against a count of every sign assignment.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "study/study.h"

/* Asserts |value - expected| <= tolerance, saying what. */
static void assert_near(const char *what, double value, double expected,
			double tolerance)
{
	if (!(fabs(value - expected) <= tolerance))
		fail_msg("%s: %.12g, expected %.12g (within %g)", what, value,
			 expected, tolerance);
}

/* Wilcoxon (1945), "Individual comparisons by ranking methods", paired
 * comparisons: the 15 height differences of Darwin's crossed and
 * self-fertilised maize (Fisher, The Design of Experiments §17). The
 * negative ranks sum to 24; SciPy's wilcoxon documentation gives the
 * exact two-sided p 0.041259765625 and the normal approximation's
 * 0.04088813291185591 (without continuity correction). */
static void test_wilcoxon_1945_maize(void **state)
{
	(void)state;
	const double d[] = { 6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60,
			     -67, 75 };
	struct study_signed_rank result;
	study_signed_rank(d, 15, &result);
	assert_int_equal(result.n, 15);
	assert_int_equal(result.zeros, 0);
	assert_near("W+", result.w_plus, 96, 0);
	assert_near("W-", result.w_minus, 24, 0);
	assert_true(result.exact);
	assert_false(result.ties);
	assert_near("exact p", result.p, 0.041259765625, 1e-12);
	/* (96 - 24) / 120 */
	assert_near("rank-biserial", result.rank_biserial, 0.6, 1e-12);
	double z;
	assert_near("normal p", study_signed_rank_normal_p(96, 15, 0, false, &z),
		    0.04088813291185591, 1e-12);
	assert_near("z", z, 36 / sqrt(310), 1e-12);
	/* With the continuity correction: |96 - 60| - 0.5 over sqrt(310). */
	assert_near("corrected p", study_signed_rank_normal_p(96, 15, 0, true, &z),
		    2 * study_normal_upper(35.5 / sqrt(310)), 1e-15);
	assert_near("corrected p", result.p_normal,
		    2 * study_normal_upper(35.5 / sqrt(310)), 1e-15);
}

/* SciPy's wilcoxon documentation, d = [-0.025, 0.05, 0.05, -0.05]: three
 * tied ranks; W+ = 6 and the exact one-sided p is 0.5, so the two-sided
 * one is 1. */
static void test_wilcoxon_ties_exact(void **state)
{
	(void)state;
	const double d[] = { -0.025, 0.05, 0.05, -0.05 };
	struct study_signed_rank result;
	study_signed_rank(d, 4, &result);
	assert_near("W+", result.w_plus, 6, 0);
	assert_near("W-", result.w_minus, 4, 0);
	assert_true(result.ties);
	assert_true(result.exact);
	assert_near("p", result.p, 1.0, 1e-15);
}

/* Hollander & Wolfe (1973), Table 3.1: the Hamilton depression scale
 * factor IV of nine patients before (x) and after (y) a tranquilizer;
 * V = 40 for x - y, one-sided p 0.01953 (10/512), so two-sided 20/512. */
static void test_wilcoxon_hamilton_depression(void **state)
{
	(void)state;
	const double x[] = { 1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30 };
	const double y[] = { 0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29 };
	double d[9];
	for (int i = 0; i < 9; i++)
		d[i] = x[i] - y[i];
	struct study_signed_rank result;
	study_signed_rank(d, 9, &result);
	assert_near("V", result.w_plus, 40, 0);
	assert_near("p", result.p, 20.0 / 512.0, 1e-15);
	assert_near("r", result.rank_biserial, (40.0 - 5.0) / 45.0, 1e-15);
}

/* Zero differences are dropped (Wilcoxon's way); with none left, p is 1
 * and the effect size undefined. */
static void test_wilcoxon_zeros(void **state)
{
	(void)state;
	const double d[] = { 0, 0, 2, -1, 3 };
	struct study_signed_rank result;
	study_signed_rank(d, 5, &result);
	assert_int_equal(result.n, 3);
	assert_int_equal(result.zeros, 2);
	assert_near("W+", result.w_plus, 5, 0);
	/* Ranks 2, 1, 3: of the 8 sign assignments, W+ >= 5 in 2 (5 and 6)
	 * and <= 5 in 7, so p = 2 * 2/8. */
	assert_near("p", result.p, 0.5, 1e-15);
	const double none[] = { 0, 0 };
	study_signed_rank(none, 2, &result);
	assert_int_equal(result.n, 0);
	assert_near("p", result.p, 1.0, 0);
	assert_true(isnan(result.rank_biserial));
}

/* The exact p with ties is the share of the 2^n sign assignments whose
 * W+ is as far from the centre (in either direction), counted one by
 * one for a tied sample of twelve. */
static void test_wilcoxon_exact_with_ties_counts_every_assignment(void **state)
{
	(void)state;
	const double d[] = { 0.5, -0.5, 1, 1, -1, 1.5, 2, -2, 2, 2.5, 3, -0.25 };
	const size_t n = 12;
	struct study_signed_rank result;
	study_signed_rank(d, n, &result);
	/* The ranks as the test gives them, recovered from a one-sided
	 * assignment: rank each |d| by brute force. */
	double ranks[12];
	for (size_t i = 0; i < n; i++) {
		double below = 0, equal = 0;
		for (size_t j = 0; j < n; j++) {
			if (fabs(d[j]) < fabs(d[i]))
				below++;
			else if (fabs(d[j]) == fabs(d[i]))
				equal++;
		}
		ranks[i] = below + (equal + 1) / 2;
	}
	double observed = 0, total = 0;
	for (size_t i = 0; i < n; i++) {
		total += ranks[i];
		if (d[i] > 0)
			observed += ranks[i];
	}
	assert_near("W+", result.w_plus, observed, 1e-12);
	long lower = 0, upper = 0;
	for (unsigned mask = 0; mask < (1u << n); mask++) {
		double sum = 0;
		for (size_t i = 0; i < n; i++)
			if (mask & (1u << i))
				sum += ranks[i];
		if (sum <= observed + 1e-9)
			lower++;
		if (sum >= observed - 1e-9)
			upper++;
	}
	double expected = 2.0 * (lower < upper ? lower : upper) / (double)(1u << n);
	assert_near("p", result.p, expected > 1 ? 1 : expected, 1e-12);
	assert_true(total == 78);
}

/* Past STUDY_SIGNED_RANK_EXACT_MAX differences, the normal approximation
 * with both corrections is the p. */
static void test_wilcoxon_large_samples_use_the_normal_approximation(void **state)
{
	(void)state;
	double d[60];
	for (int i = 0; i < 60; i++)
		d[i] = (i % 3 == 0 ? -1 : 1) * (double)(1 + i % 7);
	struct study_signed_rank result;
	study_signed_rank(d, 60, &result);
	assert_false(result.exact);
	assert_true(result.ties);
	assert_near("p", result.p, result.p_normal, 0);
	/* Recomputed: tie groups of |d| = 1..7 (sizes 9 or 8), the variance
	 * 60·61·121/24 less Σ(t³ - t)/48. */
	double tie_sum = 0;
	for (int value = 1; value <= 7; value++) {
		double t = 0;
		for (int i = 0; i < 60; i++)
			if (fabs(d[i]) == value)
				t++;
		tie_sum += t * t * t - t;
	}
	double variance = 60.0 * 61.0 * 121.0 / 24.0 - tie_sum / 48.0;
	double distance = fabs(result.w_plus - 60.0 * 61.0 / 4.0) - 0.5;
	assert_near("p", result.p, 2 * study_normal_upper(distance / sqrt(variance)),
		    1e-14);
}

/* Hollander & Wolfe (1973) p. 140ff, R's friedman.test example: the
 * times of 22 players rounding first base three ways. Friedman
 * chi-squared = 11.143, df = 2, p-value = 0.003805; Kendall's W =
 * 11.143 / (22 · 2) = 0.2532468. */
static void test_friedman_rounding_times(void **state)
{
	(void)state;
	const double times[] = {
		5.40, 5.50, 5.55, 5.85, 5.70, 5.75, 5.20, 5.60, 5.50, 5.55, 5.50,
		5.40, 5.90, 5.85, 5.70, 5.45, 5.55, 5.60, 5.40, 5.40, 5.35, 5.45,
		5.50, 5.35, 5.25, 5.15, 5.00, 5.85, 5.80, 5.70, 5.25, 5.20, 5.10,
		5.65, 5.55, 5.45, 5.60, 5.35, 5.45, 5.05, 5.00, 4.95, 5.50, 5.50,
		5.40, 5.45, 5.55, 5.50, 5.55, 5.55, 5.35, 5.45, 5.50, 5.55, 5.50,
		5.45, 5.25, 5.65, 5.60, 5.40, 5.70, 5.65, 5.55, 6.30, 6.30, 6.25,
	};
	struct study_friedman result;
	double mean_ranks[3];
	study_friedman(times, 22, 3, mean_ranks, &result);
	assert_near("chi-squared", result.statistic, 11.143, 5e-4);
	assert_near("df", result.df, 2, 0);
	assert_near("p", result.p, 0.003805, 5e-7);
	assert_near("W", result.kendall_w, 0.2532468, 5e-7);
	/* The mean ranks sum to (k + 1) k / 2. */
	assert_near("ranks", mean_ranks[0] + mean_ranks[1] + mean_ranks[2], 6, 1e-12);
}

/* Mendel's peas (Conover 1971, p. 97f; R's binom.test example): 682
 * giant plants of 925 against 3/4: p-value = 0.3825, 95 percent
 * confidence interval 0.7076683 0.7654066. */
static void test_binomial_mendel(void **state)
{
	(void)state;
	struct study_binomial result;
	study_binomial(682, 925, 0.75, &result);
	assert_near("p", result.p_two_sided, 0.3825, 5e-5);
	assert_near("low", result.low, 0.7076683, 5e-8);
	assert_near("high", result.high, 0.7654066, 5e-8);
	assert_near("estimate", result.estimate, 682.0 / 925.0, 1e-15);
	/* One-sided, above chance: 682 is below 693.75, so more than 0.5. */
	assert_true(result.p_greater > 0.5);
	/* 9 of 10 against a coin: P(X >= 9) = 11/1024, two-sided 22/1024. */
	study_binomial(9, 10, 0.5, &result);
	assert_near("greater", result.p_greater, 11.0 / 1024.0, 1e-15);
	assert_near("two-sided", result.p_two_sided, 22.0 / 1024.0, 1e-15);
	study_binomial(0, 4, 0.5, &result);
	assert_near("low", result.low, 0, 0);
	assert_near("high", result.high, 1 - pow(0.025, 0.25), 1e-9);
}

/* Student (1908), R's sleep data: the ten differences of extra sleep
 * between the two drugs; t.test(paired = TRUE) gives the mean -1.58 and
 * the 95 percent interval -2.4598858 -0.7001142. */
static void test_t_interval_student_sleep(void **state)
{
	(void)state;
	const double d[] = { -1.2, -2.4, -1.3, -1.3, 0.0, -1.0, -1.8, -0.8, -4.6,
			     -1.4 };
	double low, high;
	assert_true(study_t_interval(d, 10, 0.95, &low, &high));
	assert_near("mean", study_mean(d, 10), -1.58, 1e-12);
	assert_near("low", low, -2.4598858, 5e-8);
	assert_near("high", high, -0.7001142, 5e-8);
	assert_near("median", study_median(d, 10), -1.3, 1e-12);
	assert_false(study_t_interval(d, 1, 0.95, &low, &high));
	assert_true(isnan(low));
	/* The t quantiles of tables: t(0.975, 9) = 2.262157, t(0.975, 1) =
	 * 12.706205. */
	assert_near("t9", study_t_quantile(0.975, 9), 2.262157, 5e-7);
	assert_near("t1", study_t_quantile(0.975, 1), 12.706205, 5e-6);
	assert_near("chi2", study_chi_square_upper(3.841459, 1), 0.05, 1e-7);
}

/* Williams' designs as crossdes::williams prints them (1-based there). */
static void test_williams_designs(void **state)
{
	(void)state;
	size_t order[10];
	assert_int_equal(study_williams_rows(4), 4);
	const size_t four[4][4] = { { 1, 2, 4, 3 }, { 2, 3, 1, 4 }, { 3, 4, 2, 1 },
				    { 4, 1, 3, 2 } };
	for (size_t row = 0; row < 4; row++) {
		study_williams_row(4, row, order);
		for (size_t j = 0; j < 4; j++)
			assert_int_equal(order[j] + 1, four[row][j]);
	}
	assert_int_equal(study_williams_rows(3), 6);
	const size_t three[6][3] = { { 1, 2, 3 }, { 2, 3, 1 }, { 3, 1, 2 },
				     { 3, 2, 1 }, { 1, 3, 2 }, { 2, 1, 3 } };
	for (size_t row = 0; row < 6; row++) {
		study_williams_row(3, row, order);
		for (size_t j = 0; j < 3; j++)
			assert_int_equal(order[j] + 1, three[row][j]);
	}
	const size_t ten[10] = { 1, 2, 10, 3, 9, 4, 8, 5, 7, 6 };
	study_williams_row(10, 0, order);
	for (size_t j = 0; j < 10; j++)
		assert_int_equal(order[j] + 1, ten[j]);
	study_williams_row(10, 5, order);
	assert_int_equal(order[0] + 1, 6);
	assert_int_equal(order[9] + 1, 1);
	/* Two conditions: A B, then B A. */
	study_williams_row(2, 0, order);
	assert_int_equal(order[0], 0);
	study_williams_row(2, 1, order);
	assert_int_equal(order[0], 1);
	study_williams_row(2, 2, order);
	assert_int_equal(order[0], 0);
	/* Every even design up to 8: each treatment once in each position,
	 * and each ordered pair of neighbours once. */
	for (size_t k = 2; k <= 8; k += 2) {
		int positions[8][8] = { { 0 } }, pairs[8][8] = { { 0 } };
		for (size_t row = 0; row < k; row++) {
			study_williams_row(k, row, order);
			for (size_t j = 0; j < k; j++) {
				positions[order[j]][j]++;
				if (j > 0)
					pairs[order[j - 1]][order[j]]++;
			}
		}
		for (size_t a = 0; a < k; a++)
			for (size_t b = 0; b < k; b++) {
				assert_int_equal(positions[a][b], 1);
				assert_int_equal(pairs[a][b], a == b ? 0 : 1);
			}
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_wilcoxon_1945_maize),
		cmocka_unit_test(test_wilcoxon_ties_exact),
		cmocka_unit_test(test_wilcoxon_hamilton_depression),
		cmocka_unit_test(test_wilcoxon_zeros),
		cmocka_unit_test(test_wilcoxon_exact_with_ties_counts_every_assignment),
		cmocka_unit_test(test_wilcoxon_large_samples_use_the_normal_approximation),
		cmocka_unit_test(test_friedman_rounding_times),
		cmocka_unit_test(test_binomial_mendel),
		cmocka_unit_test(test_t_interval_student_sleep),
		cmocka_unit_test(test_williams_designs),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
