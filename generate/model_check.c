/*
 * generate/model_check.c: `olhar model check`. Plays Lee's engine in each
 * mode through the generator itself (so what is checked is what generate
 * writes), gathers its saccades, and compares them with the published
 * figures of DESIGN.md §8: the direction table, the magnitude law and its
 * caps, the mutual-gaze shares, the duration law, the interval means and
 * the 50 ms minimum.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/internal.h"

/* The range of --samples. */
#define MODEL_CHECK_MIN_SAMPLES 100LL
#define MODEL_CHECK_MAX_SAMPLES 10000000LL
/* Interval means must be this close to the published ones. */
#define MEAN_TOLERANCE 0.02
/* The two-sided normal quantile at 1 %. */
#define Z_CRITICAL_1 2.5758

/* What the event callback fills while one mode plays. */
struct collector {
	struct model_check_sample *sample;
	int mode;
	long long wanted, seen;
};

/* Gathers one saccade of the mode being drawn. */
static void collect(const struct generator_event *event, void *data)
{
	struct collector *collector = data;
	struct model_check_sample *sample = collector->sample;
	if (collector->seen >= collector->wanted)
		return;
	collector->seen++;
	int mode = collector->mode;
	sample->targets[mode][event->target]++;
	sample->interval_sum[mode][event->target] += event->fixation_s;
	if (event->fixation_s < sample->shortest_interval)
		sample->shortest_interval = event->fixation_s;
	if (event->target == GAZE_TARGET_AWAY) {
		sample->directions[event->direction]++;
		sample->magnitudes[mode][sample->magnitude_count[mode]++] =
			event->magnitude_deg;
	}
	double dx = event->to_x_deg - event->from_x_deg;
	double dy = event->to_y_deg - event->from_y_deg;
	double law = lee_duration_ms(sqrt(dx * dx + dy * dy));
	double error = fabs(event->duration_ms - law);
	if (error > sample->duration_error_ms)
		sample->duration_error_ms = error;
}

/* Plays {"default", mode} a day at a time until `samples` saccades. */
static int draw_mode(enum gdl_mode mode, long long samples, uint64_t seed,
		     struct model_check_sample *sample, struct olhar_error *err)
{
	struct collector collector = { sample, (int)mode, samples, 0 };
	struct generator_options options = { .fps = 1,
					     .on_event = collect,
					     .event_data = &collector };
	struct generator *generator;
	if (generator_create(NULL, seed, &options, &generator, err))
		return err->status;
	struct generator_action action = { .name = "default",
					   .frames = GENERATOR_MAX_ACTION_FRAMES };
	gdl_behaviour_defaults(GDL_BEHAVIOUR_DEFAULT, &action.behaviour);
	action.behaviour.mode = mode;
	struct generator_frame frame;
	while (collector.seen < samples) {
		if (generator_push(generator, &action, err)) {
			generator_free(generator);
			return err->status;
		}
		while (collector.seen < samples &&
		       generator_next_frame(generator, &frame))
			;
	}
	generator_free(generator);
	return OLHAR_OK;
}

int model_check_draw(long long samples, uint64_t seed,
		     struct model_check_sample *sample,
		     struct olhar_error *err)
{
	memset(sample, 0, sizeof *sample);
	if (samples < MODEL_CHECK_MIN_SAMPLES || samples > MODEL_CHECK_MAX_SAMPLES)
		return error_set(err, OLHAR_INVALID,
				 "samples %lld is out of %lld..%lld", samples,
				 MODEL_CHECK_MIN_SAMPLES, MODEL_CHECK_MAX_SAMPLES);
	sample->shortest_interval = HUGE_VAL;
	for (int mode = 0; mode < 2; mode++) {
		sample->magnitudes[mode] = xcalloc((size_t)samples, sizeof(double));
		if (draw_mode((enum gdl_mode)mode, samples, seed, sample, err)) {
			model_check_sample_free(sample);
			return err->status;
		}
	}
	return OLHAR_OK;
}

void model_check_sample_free(struct model_check_sample *sample)
{
	for (int mode = 0; mode < 2; mode++) {
		free(sample->magnitudes[mode]);
		sample->magnitudes[mode] = NULL;
	}
}

double chi_square_statistic(const long long observed[], const double p[],
			    int count)
{
	long long total = 0;
	for (int i = 0; i < count; i++)
		total += observed[i];
	double statistic = 0.0;
	for (int i = 0; i < count; i++) {
		double expected = p[i] * (double)total;
		if (expected > 0.0)
			statistic += (observed[i] - expected) *
				     (observed[i] - expected) / expected;
	}
	return statistic;
}

double chi_square_critical_1(int degrees)
{
	static const double critical[10] = {
		6.635, 9.210, 11.345, 13.277, 15.086,
		16.812, 18.475, 20.090, 21.666, 23.209,
	};
	if (degrees < 1 || degrees > 10)
		return HUGE_VAL;
	return critical[degrees - 1];
}

double ks_statistic(const double *sorted, long long count,
		    double (*cdf)(double value, void *data), void *data)
{
	double largest = 0.0;
	long long i = 0;
	while (i < count) {
		/* A run of equal values is one step of the empirical CDF;
		 * compare both its sides with the law's (left) limits. */
		long long j = i;
		while (j < count && sorted[j] == sorted[i])
			j++;
		double below = cdf(nextafter(sorted[i], -HUGE_VAL), data);
		double at = cdf(sorted[i], data);
		double before = (double)i / (double)count;
		double after = (double)j / (double)count;
		largest = fmax(largest, fabs(below - before));
		largest = fmax(largest, fabs(at - after));
		i = j;
	}
	return largest;
}

double ks_critical_1(long long count)
{
	return 1.628 / sqrt((double)count);
}

/* Adds a row to the report. */
static void add_row(struct model_check_report *report, const char *statistic,
		    double observed, const char *published, const char *test,
		    bool ok)
{
	if (report->count >= MODEL_CHECK_MAX_ROWS)
		return;
	struct model_check_row *row = &report->rows[report->count++];
	snprintf(row->statistic, sizeof row->statistic, "%s", statistic);
	row->observed = observed;
	snprintf(row->published, sizeof row->published, "%s", published);
	snprintf(row->test, sizeof row->test, "%s", test);
	row->ok = ok;
	if (!ok)
		report->ok = false;
}

/* Lee's magnitude CDF for ks_statistic; data points at the mode. */
static double magnitude_cdf(double value, void *data)
{
	return lee_magnitude_cdf(value, *(const enum gdl_mode *)data);
}

/* Orders doubles for qsort. */
static int compare_doubles(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* The direction rows: each share, then the chi-square over all. */
static void evaluate_directions(const struct model_check_sample *sample,
				struct model_check_report *report)
{
	double statistic = chi_square_statistic(sample->directions,
						lee_direction_table,
						GDL_DIRECTION_COUNT);
	double critical = chi_square_critical_1(GDL_DIRECTION_COUNT - 1);
	bool ok = statistic < critical;
	long long total = 0;
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++)
		total += sample->directions[i];
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++) {
		char name[64], published[32];
		snprintf(name, sizeof name, "direction %s %%",
			 gdl_direction_name((enum gdl_direction)i));
		snprintf(published, sizeof published, "%.2f",
			 100.0 * lee_direction_table[i]);
		double share = total ? 100.0 * sample->directions[i] / total : 0.0;
		add_row(report, name, share, published, "chi-square 1%", ok);
	}
	char bound[32];
	snprintf(bound, sizeof bound, "< %.3f", critical);
	add_row(report, "direction chi-square (7 df)", statistic, bound,
		"chi-square 1%", ok);
}

/* The magnitude rows: Kolmogorov-Smirnov per mode. */
static void evaluate_magnitudes(struct model_check_sample *sample,
				struct model_check_report *report)
{
	static const char *const names[2] = { "magnitude talking KS D",
					       "magnitude listening KS D" };
	for (int mode = 0; mode < 2; mode++) {
		long long count = sample->magnitude_count[mode];
		enum gdl_mode which = (enum gdl_mode)mode;
		double statistic = 1.0, critical = 0.0;
		if (count > 0) {
			qsort(sample->magnitudes[mode], (size_t)count,
			      sizeof(double), compare_doubles);
			statistic = ks_statistic(sample->magnitudes[mode], count,
						 magnitude_cdf, &which);
			critical = ks_critical_1(count);
		}
		char bound[32];
		snprintf(bound, sizeof bound, "< %.4f", critical);
		add_row(report, names[mode], statistic, bound, "KS 1%",
			count > 0 && statistic < critical);
	}
}

/* The mutual-share rows: a z test per mode. */
static void evaluate_mutual(const struct model_check_sample *sample,
			    struct model_check_report *report)
{
	static const char *const names[2] = { "mutual share talking",
					       "mutual share listening" };
	for (int mode = 0; mode < 2; mode++) {
		double p = lee_mutual_probability((enum gdl_mode)mode);
		long long mutual = sample->targets[mode][GAZE_TARGET_MUTUAL];
		long long total = mutual + sample->targets[mode][GAZE_TARGET_AWAY];
		double share = total ? (double)mutual / total : 0.0;
		double z = total ? (share - p) / sqrt(p * (1.0 - p) / total)
				 : HUGE_VAL;
		char published[32];
		snprintf(published, sizeof published, "%.2f", p);
		add_row(report, names[mode], share, published, "z 1%",
			fabs(z) < Z_CRITICAL_1);
	}
}

/* The interval rows: each mean within 2 % of the published one. */
static void evaluate_intervals(const struct model_check_sample *sample,
			       struct model_check_report *report)
{
	static const char *const names[2][2] = {
		{ "interval talking mutual s", "interval talking away s" },
		{ "interval listening mutual s", "interval listening away s" },
	};
	for (int mode = 0; mode < 2; mode++) {
		for (int target = 0; target < 2; target++) {
			double published = lee_interval_published_mean(
				(enum gdl_mode)mode, (enum gaze_target)target);
			long long count = sample->targets[mode][target];
			double mean = count ? sample->interval_sum[mode][target] /
						      count
					    : 0.0;
			char figure[32];
			snprintf(figure, sizeof figure, "%.3f", published);
			add_row(report, names[mode][target], mean, figure,
				"within 2%",
				count > 0 && fabs(mean - published) <=
						     MEAN_TOLERANCE * published);
		}
	}
}

void model_check_evaluate(struct model_check_sample *sample,
			  struct model_check_report *report)
{
	memset(report, 0, sizeof *report);
	report->ok = true;
	for (int mode = 0; mode < 2; mode++)
		report->saccades[mode] = sample->targets[mode][0] +
					 sample->targets[mode][1];
	evaluate_directions(sample, report);
	evaluate_magnitudes(sample, report);
	evaluate_mutual(sample, report);
	add_row(report, "duration law max error ms", sample->duration_error_ms,
		"< 0.001", "D = 25 + 2.4 A", sample->duration_error_ms < 1e-3);
	evaluate_intervals(sample, report);
	double shortest = isfinite(sample->shortest_interval)
				  ? sample->shortest_interval
				  : 0.0;
	add_row(report, "shortest interval s", shortest, ">= 0.050",
		"50 ms minimum", shortest >= LEE_MINIMUM_INTERVAL_S - 1e-12);
}
