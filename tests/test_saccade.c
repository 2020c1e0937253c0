/*
 * Lee's saccade model (generate/lee.c) and its statistics: the seeded
 * random streams, the direction table (chi-square at 1 %), the magnitude
 * law with both caps (Kolmogorov-Smirnov against the analytic CDF with the
 * cap's atom), the duration law, the bell-shaped profile, the four interval
 * distributions (their truncated means verified numerically, and sampled
 * from the densities, not by inverting the polynomials), the 50 ms
 * minimum, and model check on the generator's own saccades.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/generate.h"
#include "tests/harness.h"

#define PI 3.14159265358979323846

/* ---- helpers ---- */

/* Orders doubles for qsort. */
static int compare_doubles(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* Simpson's rule for f on [a, b] with n (even) steps. */
static double integrate(double (*f)(double, void *), void *data, double a,
			double b, int n)
{
	double h = (b - a) / n, sum = f(a, data) + f(b, data);
	for (int i = 1; i < n; i++)
		sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h, data);
	return sum * h / 3.0;
}

/* The talking densities of docs/generate.md (frames at 30 fps), written out
 * here again so the test does not trust the library's copy. */
static double mutual_density(double x, void *data)
{
	(void)data;
	return 2.5524e-4 * x * x - 0.1763 * x + 32.2815;
}

static double away_density(double x, void *data)
{
	(void)data;
	return 1.8798e-5 * pow(x, 4) - 0.0034 * pow(x, 3) + 0.2262 * x * x -
	       6.7021 * x + 78.831;
}

/* x * density, for means. */
struct weighted {
	double (*density)(double, void *);
};

static double weighted_density(double x, void *data)
{
	const struct weighted *w = data;
	return x * w->density(x, NULL);
}

/* The mean in seconds of a talking density on [1.5, end] frames (the
 * 50 ms minimum is 1.5 frames at 30 fps). */
static double truncated_mean(double (*density)(double, void *), double end)
{
	struct weighted w = { density };
	double mass = integrate(density, NULL, 1.5, end, 20000);
	double moment = integrate(weighted_density, &w, 1.5, end, 20000);
	return moment / mass / 30.0;
}

/* The mean in seconds of Normal(mu, sigma) frames truncated below 1.5. */
static double truncated_normal_mean(double mu, double sigma)
{
	double alpha = (1.5 - mu) / sigma;
	double phi = exp(-alpha * alpha / 2.0) / sqrt(2.0 * PI);
	double tail = 0.5 * erfc(alpha / sqrt(2.0));
	return (mu + sigma * phi / tail) / 30.0;
}

/* The analytic CDF of a talking interval in seconds. */
struct interval_law {
	double (*density)(double, void *);
	double end;        /* frames */
	double mass;       /* integral over [1.5, end] */
};

static double interval_cdf(double seconds, void *data)
{
	const struct interval_law *law = data;
	double frames = seconds * 30.0;
	if (frames <= 1.5)
		return 0.0;
	if (frames >= law->end)
		return 1.0;
	return integrate(law->density, NULL, 1.5, frames, 400) / law->mass;
}

/* The uniform law on [0, 1]. */
static double uniform_cdf(double value, void *data)
{
	(void)data;
	return value <= 0.0 ? 0.0 : value >= 1.0 ? 1.0 : value;
}

/* The uniform law on [0.05, end] seconds; data points at end. */
static double flat_cdf(double seconds, void *data)
{
	double end = *(const double *)data;
	if (seconds <= 0.05)
		return 0.0;
	return seconds >= end ? 1.0 : (seconds - 0.05) / (end - 0.05);
}

/* lee_magnitude_cdf for ks_statistic; data points at the mode. */
static double magnitude_cdf(double value, void *data)
{
	return lee_magnitude_cdf(value, *(enum gdl_mode *)data);
}

/* ---- random numbers ---- */

static void test_random_reference_values(void **state)
{
	(void)state;
	/* splitmix64 seeding and xoshiro256**, computed independently. */
	struct gaze_random random;
	gaze_random_seed(&random, 1, 1);
	assert_true(gaze_random_next(&random) == 0xbaa24e21d05c2935ULL);
	assert_true(gaze_random_next(&random) == 0x19ac350577648864ULL);
	assert_true(gaze_random_next(&random) == 0x7ef054b7f95a306aULL);
	gaze_random_seed(&random, 42, 0);
	assert_true(gaze_random_next(&random) == 0x15780b2e0c2ec716ULL);
	assert_true(gaze_random_next(&random) == 0x6104d9866d113a7eULL);
}

static void test_random_streams(void **state)
{
	(void)state;
	struct gaze_random a, b, c;
	gaze_random_seed(&a, 7, 1);
	gaze_random_seed(&b, 7, 1);
	gaze_random_seed(&c, 7, 2);
	int same = 0;
	double lowest = 1.0, highest = 0.0, sum = 0.0;
	for (int i = 0; i < 100000; i++) {
		double x = gaze_random_uniform(&a);
		assert_true(x == gaze_random_uniform(&b));
		if (x == gaze_random_uniform(&c))
			same++;
		lowest = fmin(lowest, x);
		highest = fmax(highest, x);
		sum += x;
	}
	assert_int_equal(same, 0);
	assert_true(lowest >= 0.0 && highest < 1.0);
	assert_true(fabs(sum / 100000 - 0.5) < 0.005);
	double squares = 0.0, mean = 0.0;
	for (int i = 0; i < 100000; i++) {
		double z = gaze_random_normal(&a);
		mean += z;
		squares += z * z;
	}
	assert_true(fabs(mean / 100000) < 0.015);
	assert_true(fabs(squares / 100000 - 1.0) < 0.02);
}

/* ---- directions ---- */

static void test_direction_table(void **state)
{
	(void)state;
	double sum = 0.0;
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++)
		sum += lee_direction_table[i];
	assert_true(fabs(sum - 1.0) < 1e-12);
	/* 7.79, not the thesis' 7.19, normalised over 99.99. */
	assert_true(fabs(lee_direction_table[GDL_DIRECTION_DOWN_RIGHT] -
			 7.79 / 99.99) < 1e-12);
	assert_true(fabs(lee_direction_table[GDL_DIRECTION_DOWN] - 20.38 / 99.99) <
		    1e-12);
	assert_true(fabs(lee_direction_table[GDL_DIRECTION_RIGHT] - 15.54 / 99.99) <
		    1e-12);
	assert_true(lee_direction_angle(GDL_DIRECTION_RIGHT) == 0.0);
	assert_true(lee_direction_angle(GDL_DIRECTION_UP) == 90.0);
	assert_true(lee_direction_angle(GDL_DIRECTION_UP_LEFT) == 135.0);
	assert_true(lee_direction_angle(GDL_DIRECTION_DOWN_RIGHT) == 315.0);
}

static void test_direction_chi_square(void **state)
{
	(void)state;
	struct gaze_random random;
	gaze_random_seed(&random, 3, 9);
	long long counts[GDL_DIRECTION_COUNT] = { 0 };
	for (int i = 0; i < 200000; i++)
		counts[lee_direction(&random, lee_direction_table)]++;
	double chi = chi_square_statistic(counts, lee_direction_table, 8);
	assert_true(chi < chi_square_critical_1(7));
	/* The same draws are far from the thesis' uncorrected table. */
	double thesis[8];
	memcpy(thesis, lee_direction_table, sizeof thesis);
	thesis[GDL_DIRECTION_DOWN_RIGHT] = 7.19 / 99.99;
	for (int i = 0; i < 8; i++)
		thesis[i] /= 1.0 - 0.60 / 99.99;
	assert_true(chi_square_statistic(counts, thesis, 8) >
		    chi_square_critical_1(7));
	/* Weights need not sum to 1; a zero weight is never drawn. */
	double only[8] = { 0, 0, 3.0, 0, 0, 0, 1.0, 0 };
	long long some[8] = { 0 };
	for (int i = 0; i < 40000; i++)
		some[lee_direction(&random, only)]++;
	assert_int_equal(some[0] + some[1] + some[3] + some[4] + some[5] + some[7], 0);
	assert_true(fabs(some[2] / 40000.0 - 0.75) < 0.01);
}

static void test_chi_square_and_ks_helpers(void **state)
{
	(void)state;
	long long observed[2] = { 60, 40 };
	double p[2] = { 0.5, 0.5 };
	assert_true(fabs(chi_square_statistic(observed, p, 2) - 4.0) < 1e-12);
	assert_true(chi_square_critical_1(7) == 18.475);
	assert_true(chi_square_critical_1(1) == 6.635);
	assert_true(fabs(ks_critical_1(10000) - 0.01628) < 1e-12);
	/* Uniform values at (i + 1/2) / n: D = 1 / (2n). */
	double values[4] = { 0.125, 0.375, 0.625, 0.875 };
	assert_true(fabs(ks_statistic(values, 4, uniform_cdf, NULL) - 0.125) <
		    1e-12);
	/* A run of equal values is one step of the empirical CDF: nothing
	 * below 0.5, where the law already has half its mass: D = 0.5. */
	double tied[4] = { 0.5, 0.5, 0.5, 0.9 };
	assert_true(fabs(ks_statistic(tied, 4, uniform_cdf, NULL) - 0.5) < 1e-12);
}

/* ---- magnitudes ---- */

/* Draws count magnitudes of a mode, checks them against the analytic law
 * (with the cap's atom) by Kolmogorov-Smirnov, and returns them sorted
 * (the caller frees). */
static double *check_magnitudes(enum gdl_mode mode, int count, uint64_t seed)
{
	struct gaze_random random;
	gaze_random_seed(&random, seed, 5);
	double *values = malloc(count * sizeof *values);
	for (int i = 0; i < count; i++)
		values[i] = lee_magnitude(&random, mode);
	qsort(values, count, sizeof *values, compare_doubles);
	double d = ks_statistic(values, count, magnitude_cdf, &mode);
	assert_true(d < ks_critical_1(count));
	return values;
}

static void test_magnitude_law_both_caps(void **state)
{
	(void)state;
	enum gdl_mode modes[2] = { GDL_MODE_TALKING, GDL_MODE_LISTENING };
	double caps[2] = { 27.5, 22.5 };
	for (int m = 0; m < 2; m++) {
		int n = 100000;
		double *values = check_magnitudes(modes[m], n, 11 + m);
		/* Smallest possible: P = 15 gives -6.9 ln(15/15.7). */
		assert_true(values[0] >= -6.9 * log(15.0 / 15.7) - 1e-12);
		assert_true(values[n - 1] == caps[m]);
		/* The cap's atom: P below 15.7 exp(-cap/6.9). */
		int atom = 0;
		for (int i = 0; i < n; i++)
			atom += values[i] == caps[m];
		double expected = 15.7 * exp(-caps[m] / 6.9) / 15.0;
		double sd = sqrt(expected * (1 - expected) / n);
		assert_true(fabs((double)atom / n - expected) < 4 * sd);
		/* Against the other mode's law the same draws fail. */
		enum gdl_mode other = modes[1 - m];
		assert_true(ks_statistic(values, n, magnitude_cdf, &other) >
			    ks_critical_1(n));
		free(values);
	}
}

static void test_magnitude_cdf_values(void **state)
{
	(void)state;
	assert_true(lee_magnitude_cdf(0.0, GDL_MODE_TALKING) == 0.0);
	assert_true(lee_magnitude_cdf(0.3, GDL_MODE_TALKING) == 0.0);
	assert_true(lee_magnitude_cdf(27.5, GDL_MODE_TALKING) == 1.0);
	assert_true(lee_magnitude_cdf(22.5, GDL_MODE_LISTENING) == 1.0);
	double below = lee_magnitude_cdf(22.4999999, GDL_MODE_LISTENING);
	assert_true(fabs(below - (15.0 - 15.7 * exp(-22.4999999 / 6.9)) / 15.0) <
		    1e-12);
	assert_true(below < 0.96); /* a 4 % atom at the listening cap */
	assert_true(fabs(lee_magnitude_cdf(10.0, GDL_MODE_TALKING) -
			 (15.0 - 15.7 * exp(-10.0 / 6.9)) / 15.0) < 1e-12);
	assert_true(lee_magnitude_cap(GDL_MODE_TALKING) == 27.5);
	assert_true(lee_magnitude_cap(GDL_MODE_LISTENING) == 22.5);
}

/* ---- duration and profile ---- */

static void test_duration_law(void **state)
{
	(void)state;
	assert_true(lee_duration_ms(0.0) == 25.0);
	assert_true(fabs(lee_duration_ms(10.0) - 49.0) < 1e-12);
	assert_true(fabs(lee_duration_ms(27.5) - 91.0) < 1e-12);
	assert_true(fabs(lee_duration_ms(3.25) - 32.8) < 1e-12);
}

/* V = exp(-(pi/4)(x-3)^2) of the velocity profile, x in [0, 6]. */
static double velocity(double x, void *data)
{
	(void)data;
	return exp(-(PI / 4.0) * (x - 3.0) * (x - 3.0));
}

static void test_bell_profile(void **state)
{
	(void)state;
	assert_true(lee_profile(0.0) == 0.0);
	assert_true(lee_profile(-1.0) == 0.0);
	assert_true(lee_profile(1.0) == 1.0);
	assert_true(lee_profile(2.0) == 1.0);
	assert_true(fabs(lee_profile(0.5) - 0.5) < 1e-15);
	double total = integrate(velocity, NULL, 0.0, 6.0, 2000);
	for (int i = 1; i < 20; i++) {
		double t = i / 20.0;
		/* The position is the integral of the bell velocity. */
		double done = integrate(velocity, NULL, 0.0, 6.0 * t, 2000) / total;
		assert_true(fabs(lee_profile(t) - done) < 1e-9);
		/* Symmetric, and rising. */
		assert_true(fabs(lee_profile(t) + lee_profile(1.0 - t) - 1.0) < 1e-12);
		assert_true(lee_profile(t) > lee_profile(t - 0.05));
	}
	/* The fastest part is the middle. */
	double middle = lee_profile(0.55) - lee_profile(0.45);
	assert_true(middle > lee_profile(0.35) - lee_profile(0.25));
	assert_true(middle > lee_profile(0.75) - lee_profile(0.65));
}

/* ---- intervals ---- */

static void test_published_means_verified(void **state)
{
	(void)state;
	/* docs/generate.md's means, from the densities truncated at 50 ms. */
	double talking_mutual = truncated_mean(mutual_density, 345.36);
	double talking_away = truncated_mean(away_density, 60.85);
	double listening_mutual = truncated_normal_mean(237.5, 47.1);
	double listening_away = truncated_normal_mean(13.0, 7.1);
	assert_true(fabs(talking_mutual - 3.358) < 0.0005);
	assert_true(fabs(talking_away - 0.426) < 0.0005);
	assert_true(fabs(listening_mutual - 7.917) < 0.0005);
	assert_true(fabs(listening_away - 0.460) < 0.0005);
	assert_true(lee_interval_published_mean(GDL_MODE_TALKING,
						GAZE_TARGET_MUTUAL) == 3.358);
	assert_true(lee_interval_published_mean(GDL_MODE_TALKING,
						GAZE_TARGET_AWAY) == 0.426);
	assert_true(lee_interval_published_mean(GDL_MODE_LISTENING,
						GAZE_TARGET_MUTUAL) == 7.917);
	assert_true(lee_interval_published_mean(GDL_MODE_LISTENING,
						GAZE_TARGET_AWAY) == 0.460);
	/* Both talking densities stay positive on their supports. */
	for (double x = 0.0; x <= 345.36; x += 0.01)
		assert_true(mutual_density(x, NULL) > 0.0);
	for (double x = 0.0; x <= 60.85; x += 0.001)
		assert_true(away_density(x, NULL) > 0.0);
}

static void test_interval_means_and_minimum(void **state)
{
	(void)state;
	struct gaze_random random;
	gaze_random_seed(&random, 21, 3);
	enum gdl_mode modes[2] = { GDL_MODE_TALKING, GDL_MODE_LISTENING };
	enum gaze_target targets[2] = { GAZE_TARGET_MUTUAL, GAZE_TARGET_AWAY };
	/* Upper ends of the talking supports, in seconds. */
	double ends[2] = { 345.36 / 30.0, 60.85 / 30.0 };
	for (int m = 0; m < 2; m++) {
		for (int t = 0; t < 2; t++) {
			int n = 200000;
			double sum = 0.0, shortest = 1e9, longest = 0.0;
			for (int i = 0; i < n; i++) {
				double x = lee_interval(&random, modes[m], targets[t]);
				sum += x;
				shortest = fmin(shortest, x);
				longest = fmax(longest, x);
			}
			double published = lee_interval_published_mean(modes[m],
								       targets[t]);
			assert_true(fabs(sum / n - published) <= 0.02 * published);
			assert_true(shortest >= 0.05);
			if (modes[m] == GDL_MODE_TALKING)
				assert_true(longest <= ends[t]);
		}
	}
}

/* The talking intervals follow their densities (KS against the
 * integrated polynomial); solving the polynomial for a uniform draw would
 * not. */
static void test_talking_intervals_follow_densities(void **state)
{
	(void)state;
	struct gaze_random random;
	gaze_random_seed(&random, 8, 8);
	struct interval_law laws[2] = {
		{ mutual_density, 345.36, 0 },
		{ away_density, 60.85, 0 },
	};
	enum gaze_target targets[2] = { GAZE_TARGET_MUTUAL, GAZE_TARGET_AWAY };
	for (int t = 0; t < 2; t++) {
		laws[t].mass = integrate(laws[t].density, NULL, 1.5, laws[t].end,
					 20000);
		int n = 20000;
		double *values = malloc(n * sizeof *values);
		for (int i = 0; i < n; i++)
			values[i] = lee_interval(&random, GDL_MODE_TALKING, targets[t]);
		qsort(values, n, sizeof *values, compare_doubles);
		assert_true(ks_statistic(values, n, interval_cdf, &laws[t]) <
			    ks_critical_1(n));
		/* A uniform law on the same support is rejected. */
		double end = laws[t].end / 30.0;
		assert_true(ks_statistic(values, n, flat_cdf, &end) >
			    ks_critical_1(n));
		free(values);
	}
}

/* ---- model check on the generator's own saccades ---- */

static void test_model_check_passes(void **state)
{
	(void)state;
	struct model_check_sample sample;
	struct olhar_error err;
	assert_int_equal(model_check_draw(60000, 5, GENERATOR_MODEL_THESIS, &sample, &err), OLHAR_OK);
	assert_int_equal(sample.targets[0][0] + sample.targets[0][1], 60000);
	assert_int_equal(sample.targets[1][0] + sample.targets[1][1], 60000);
	/* Mutual targets per mode: 0.41 talking, 0.75 listening. */
	for (int mode = 0; mode < 2; mode++) {
		double p = lee_mutual_probability((enum gdl_mode)mode);
		double share = sample.targets[mode][0] / 60000.0;
		assert_true(fabs(share - p) < 4 * sqrt(p * (1 - p) / 60000));
	}
	assert_true(sample.shortest_interval >= 0.05);
	assert_true(sample.duration_error_ms < 1e-6);
	struct model_check_report report;
	model_check_evaluate(&sample, &report);
	model_check_sample_free(&sample);
	for (size_t i = 0; i < report.count; i++)
		if (!report.rows[i].ok)
			fail_msg("model check row '%s' is off: %g vs %s",
				 report.rows[i].statistic, report.rows[i].observed,
				 report.rows[i].published);
	assert_true(report.ok);
	assert_true(report.count >= 19);
}

/* Finds a row of the report by name. */
static const struct model_check_row *find_row(
	const struct model_check_report *report, const char *name)
{
	for (size_t i = 0; i < report->count; i++)
		if (strcmp(report->rows[i].statistic, name) == 0)
			return &report->rows[i];
	fail_msg("no row '%s'", name);
	return NULL;
}

static void test_model_check_catches_errors(void **state)
{
	(void)state;
	struct model_check_sample sample;
	struct olhar_error err;
	assert_int_equal(model_check_draw(100000, 9, GENERATOR_MODEL_THESIS, &sample, &err), OLHAR_OK);
	/* A table with down-right at the thesis' 7.19 %. */
	sample.directions[GDL_DIRECTION_DOWN_RIGHT] =
		sample.directions[GDL_DIRECTION_DOWN_RIGHT] * 719 / 779;
	/* Intervals 3 % long in talking, mutual. */
	sample.interval_sum[0][0] *= 1.03;
	/* A fixation under 50 ms. */
	sample.shortest_interval = 0.049;
	/* Magnitudes that never reach the talking cap. */
	for (long long i = 0; i < sample.magnitude_count[0]; i++)
		sample.magnitudes[0][i] = fmin(sample.magnitudes[0][i], 20.0);
	/* Durations off the law by 1 ms. */
	sample.duration_error_ms = 1.0;
	struct model_check_report report;
	model_check_evaluate(&sample, &report);
	model_check_sample_free(&sample);
	assert_false(report.ok);
	assert_false(find_row(&report, "direction chi-square (7 df)")->ok);
	assert_false(find_row(&report, "interval talking mutual s")->ok);
	assert_true(find_row(&report, "interval talking away s")->ok);
	assert_true(find_row(&report, "interval listening mutual s")->ok);
	assert_false(find_row(&report, "shortest interval s")->ok);
	assert_false(find_row(&report, "magnitude talking KS D")->ok);
	assert_true(find_row(&report, "magnitude listening KS D")->ok);
	assert_false(find_row(&report, "duration law max error ms")->ok);
	assert_true(find_row(&report, "mutual share talking")->ok);
}

static void test_model_check_samples_range(void **state)
{
	(void)state;
	struct model_check_sample sample;
	struct olhar_error err;
	assert_int_equal(model_check_draw(99, 1, GENERATOR_MODEL_THESIS, &sample, &err), OLHAR_INVALID);
	assert_string_equal(err.message, "samples 99 is out of 100..10000000");
}

/* The two modes are independent samples: over 40 seeds the direction
 * chi-square (7 df) of model check averages its expected 7. Drawn from one
 * seed, both modes chose the same directions, each draw counted twice, and
 * the mean rose to ~10 (a sample that rejects a true model 1 % of the time
 * by design rejected it far more often). */
static void test_model_check_modes_are_independent(void **state)
{
	(void)state;
	for (int model = 0; model < 2; model++) {
		enum generator_model which = model ? GENERATOR_MODEL_CALIBRATED
						   : GENERATOR_MODEL_THESIS;
		double sum = 0.0;
		for (uint64_t seed = 1; seed <= 40; seed++) {
			struct model_check_sample sample;
			struct olhar_error err;
			assert_int_equal(model_check_draw(20000, seed, which, &sample, &err),
					 OLHAR_OK);
			sum += chi_square_statistic(sample.directions,
						    lee_direction_table, 8);
			model_check_sample_free(&sample);
		}
		double mean = sum / 40.0;
		if (mean > 8.5)
			fail_msg("%s: mean direction chi-square %.2f over 40 seeds, "
				 "expected about 7 (< 8.5)",
				 generator_model_name(which), mean);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_random_reference_values),
		cmocka_unit_test(test_random_streams),
		cmocka_unit_test(test_direction_table),
		cmocka_unit_test(test_direction_chi_square),
		cmocka_unit_test(test_chi_square_and_ks_helpers),
		cmocka_unit_test(test_magnitude_law_both_caps),
		cmocka_unit_test(test_magnitude_cdf_values),
		cmocka_unit_test(test_duration_law),
		cmocka_unit_test(test_bell_profile),
		cmocka_unit_test(test_published_means_verified),
		cmocka_unit_test(test_interval_means_and_minimum),
		cmocka_unit_test(test_talking_intervals_follow_densities),
		cmocka_unit_test(test_model_check_passes),
		cmocka_unit_test(test_model_check_catches_errors),
		cmocka_unit_test(test_model_check_samples_range),
		cmocka_unit_test(test_model_check_modes_are_independent),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
