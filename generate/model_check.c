/*
 * generate/model_check.c: `olhar model check`. Plays Lee's engine in each
 * mode through the generator itself (so what is checked is what generate
 * writes), gathers its saccades, and compares them with the published
 * figures of docs/generate.md: the direction table, the magnitude law and its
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
/* The calibrated model's tolerances. */
#define SHARE_TOLERANCE 0.03
#define CALIBRATED_MEAN_TOLERANCE 0.05
#define CALIBRATED_DEVIATION_TOLERANCE 0.10
#define BLINK_RATE_TOLERANCE 0.10
#define BLINK_CV_LOWEST 0.4
#define BLINK_CV_TOLERANCE 0.1
#define LANDING_TOLERANCE 1.0
/* The line of sight held after landing wanders by the fixational
 * movements (microsaccades under 1.2 degrees, a confined drift). */
#define DRIFT_TOLERANCE 1.5
/* Rayner 1998: few fixations last under 150 ms. */
#define SHORT_FIXATION_S 0.150
#define SHORT_FIXATION_SHARE 0.05
/* At most this share of saccades may cross the partner's face
 * (internal.h) without stopping on it. */
#define FACE_CROSSING_SHARE 0.05
/* The calibrated model samples its frames at this rate. */
#define CALIBRATED_CHECK_FPS 4

const double model_check_probe_amplitude[MODEL_CHECK_VELOCITY_PROBES] = {
	5.0, 15.0, 30.0, 5.0, 10.0, 20.0,
};
/* Hopf et al. 2018: horizontal 5, 15, 30 degrees; vertical 5, 10, 20. */
const double model_check_probe_mean[MODEL_CHECK_VELOCITY_PROBES] = {
	213.0, 352.0, 455.0, 208.0, 303.0, 391.0,
};
const double model_check_probe_deviation[MODEL_CHECK_VELOCITY_PROBES] = {
	29.0, 50.0, 67.0, 36.0, 50.0, 71.0,
};

/* What separates the seeds of the two modes (2^64 / golden ratio). */
#define MODEL_CHECK_SEED_STEP 0x9E3779B97F4A7C15ULL

/* What the event callback fills while one mode plays. */
struct collector {
	struct model_check_sample *sample;
	int mode;
	long long wanted, seen;
	double last_blink;         /* -HUGE_VAL: none yet */
};

/* Follows what an observer sees of one saccade: a look at mutual runs
 * from the landing of the saccade that brought the eyes there to the
 * start of the one that takes them away. */
static void collect_seen(struct model_check_sample *sample, int mode,
			 const struct generator_event *event)
{
	if (event->target == GAZE_TARGET_MUTUAL) {
		if (sample->look_landed[mode] < 0.0)
			sample->look_landed[mode] =
				event->time_s + event->duration_ms / 1000.0;
		return;
	}
	if (sample->look_landed[mode] >= 0.0) {
		double look = event->time_s - sample->look_landed[mode];
		sample->look_sum[mode] += look;
		sample->look_square_sum[mode] += look * look;
		sample->looks[mode]++;
		sample->look_landed[mode] = -1.0;
	}
	if (event->fixation_s < SHORT_FIXATION_S)
		sample->short_away[mode]++;
	if (calibrated_crosses_face(event->from_x_deg, event->from_y_deg, event->to_x_deg,
			 event->to_y_deg))
		sample->crossings[mode]++;
}

/* Gathers one saccade of the mode being drawn. */
static void collect(const struct generator_event *event, void *data)
{
	struct collector *collector = data;
	struct model_check_sample *sample = collector->sample;
	if (collector->seen >= collector->wanted)
		return;
	int mode = collector->mode;
	shift_check_collect(&sample->shifts, mode, event);
	double dx = event->to_x_deg - event->from_x_deg;
	double dy = event->to_y_deg - event->from_y_deg;
	double law = lee_duration_ms(sqrt(dx * dx + dy * dy));
	double error = fabs(event->duration_ms - law);
	if (!event->lengthened && error > sample->duration_error_ms)
		sample->duration_error_ms = error;
	/* A corrective saccade is part of the look it corrects. */
	if (event->corrective)
		return;
	collector->seen++;
	sample->targets[mode][event->target]++;
	sample->interval_sum[mode][event->target] += event->fixation_s;
	sample->interval_square_sum[mode][event->target] +=
		event->fixation_s * event->fixation_s;
	if (event->fixation_s < sample->shortest_interval)
		sample->shortest_interval = event->fixation_s;
	if (event->target == GAZE_TARGET_AWAY) {
		sample->directions[event->direction]++;
		sample->magnitudes[mode][sample->magnitude_count[mode]++] =
			event->magnitude_deg;
	}
	collect_seen(sample, mode, event);
}

/* Gathers one blink of the mode being drawn: the count and, between two
 * spontaneous blinks, the interval (a blink a gaze shift brings takes a
 * spontaneous one's place, and the spread is Garcia et al.'s of
 * spontaneous blinking). */
static void collect_blink(double time_s, bool evoked, void *data)
{
	struct collector *collector = data;
	struct model_check_sample *sample = collector->sample;
	if (collector->seen >= collector->wanted)
		return;
	int mode = collector->mode;
	sample->blinks[mode]++;
	if (evoked) {
		collector->last_blink = -HUGE_VAL;
		return;
	}
	if (collector->last_blink > -HUGE_VAL) {
		double gap = time_s - collector->last_blink;
		sample->blink_interval_sum[mode] += gap;
		sample->blink_interval_square_sum[mode] += gap * gap;
		sample->blink_intervals[mode]++;
	}
	collector->last_blink = time_s;
}

/* Plays {"default", mode} a day at a time until `samples` saccades. */
static int draw_mode(enum gdl_mode mode, long long samples, uint64_t seed,
		     struct model_check_sample *sample, struct olhar_error *err)
{
	bool calibrated = sample->model == GENERATOR_MODEL_CALIBRATED;
	struct collector collector = { sample, (int)mode, samples, 0, -HUGE_VAL };
	struct generator_options options = {
		.fps = calibrated ? CALIBRATED_CHECK_FPS : 1,
		.model = sample->model,
		.on_event = collect,
		.event_data = &collector,
		.on_blink = calibrated ? collect_blink : NULL,
	};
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
		       generator_next_frame(generator, &frame)) {
			sample->frames[mode]++;
			if (frame.target == GAZE_TARGET_MUTUAL)
				sample->mutual_frames[mode]++;
			sample->played_s[mode] = frame.time_s;
			double eye = hypot(frame.gaze_x_deg, frame.gaze_y_deg);
			if (eye > sample->eye_range)
				sample->eye_range = eye;
		}
	}
	generator_free(generator);
	return OLHAR_OK;
}

/* ---- the calibrated model's probes ---- */

/* What the probes' callbacks see. */
struct probe {
	struct model_check_sample *sample;
	double last_blink;
};

/* Remembers when the last blink started. */
static void probe_blink(double time_s, bool evoked, void *data)
{
	(void)evoked;
	((struct probe *)data)->last_blink = time_s;
}

/* Counts the shifts over 33 degrees and those a blink accompanies (one
 * evoked at their start, or one already under way). */
static void probe_shift(const struct generator_event *event, void *data)
{
	struct probe *probe = data;
	double delta = hypot(event->to_x_deg - event->from_x_deg,
			     event->to_y_deg - event->from_y_deg);
	if (delta <= CALIBRATED_EVOKED_BLINK_THRESHOLD)
		return;
	probe->sample->large_shifts++;
	if (event->time_s - probe->last_blink < CALIBRATED_BLINK_LENGTH_S)
		probe->sample->accompanied_shifts++;
}

/* Pushes a lookTo (or, with magnitude 0, static) of `frames`. */
static int push_look(struct generator *generator, enum gdl_direction direction,
		     double magnitude, long frames, struct olhar_error *err)
{
	struct generator_action action = { .frames = frames };
	if (magnitude > 0.0) {
		action.name = "lookTo";
		gdl_behaviour_defaults(GDL_BEHAVIOUR_LOOK_TO, &action.behaviour);
		action.behaviour.direction = direction;
		action.behaviour.magnitude = magnitude;
	} else {
		action.name = "static";
		gdl_behaviour_defaults(GDL_BEHAVIOUR_STATIC, &action.behaviour);
	}
	return generator_push(generator, &action, err);
}

/* The looks of the kinematic probe: a look of each velocity amplitude
 * from the primary position, then lookTo 35 right and up, each held 3 s. */
static int push_kinematic_probe(struct generator *generator,
				struct olhar_error *err)
{
	for (int i = 0; i < MODEL_CHECK_VELOCITY_PROBES; i++) {
		enum gdl_direction direction =
			i < 3 ? GDL_DIRECTION_RIGHT : GDL_DIRECTION_UP;
		if (push_look(generator, direction, model_check_probe_amplitude[i],
			      25, err) ||
		    push_look(generator, direction, 0.0, 25, err))
			return err->status;
	}
	if (push_look(generator, GDL_DIRECTION_RIGHT, 35.0, 75, err) ||
	    push_look(generator, GDL_DIRECTION_RIGHT, 0.0, 25, err) ||
	    push_look(generator, GDL_DIRECTION_UP, 35.0, 75, err))
		return err->status;
	return OLHAR_OK;
}

/* Reads the probe's frames at 1000 fps: the peak velocity of the line of
 * sight in each velocity look, and the landing and drift of the two
 * 35-degree looks (the first frame 250 ms after Lee's duration, then every
 * frame to the look's end). */
static void read_kinematic_probe(struct generator *generator,
				 struct model_check_sample *sample)
{
	const double slot = 2.0; /* seconds: a look and a rest */
	/* The law's duration, then the corrective saccade's time. */
	double arrival = lee_duration_ms(35.0) / 1000.0 + MODEL_CHECK_LATE_S;
	double first_35 = MODEL_CHECK_VELOCITY_PROBES * slot;
	double starts[2] = { first_35, first_35 + 4.0 };
	double targets[2][2] = { { 35.0, 0.0 }, { 0.0, 35.0 } };
	struct generator_frame frame;
	double last_x = 0.0, last_y = 0.0;
	bool have_last = false;
	while (generator_next_frame(generator, &frame)) {
		double t = frame.time_s;
		double eye = hypot(frame.gaze_x_deg, frame.gaze_y_deg);
		if (eye > sample->eye_range)
			sample->eye_range = eye;
		int probe = (int)floor(t / slot);
		if (have_last && probe < MODEL_CHECK_VELOCITY_PROBES &&
		    t - probe * slot < 1.0) {
			double speed = hypot(frame.look_x_deg - last_x,
					     frame.look_y_deg - last_y) *
				       1000.0;
			if (speed > sample->peak_velocity[probe])
				sample->peak_velocity[probe] = speed;
		}
		for (int k = 0; k < 2; k++) {
			double since = t - starts[k];
			if (since < arrival || since >= 3.0)
				continue;
			double off = hypot(frame.look_x_deg - targets[k][0],
					   frame.look_y_deg - targets[k][1]);
			if (since - arrival < 1e-3 + 1e-9 &&
			    off > sample->landing_error)
				sample->landing_error = off;
			if (off > sample->drift)
				sample->drift = off;
		}
		last_x = frame.look_x_deg;
		last_y = frame.look_y_deg;
		have_last = true;
	}
}

/* Plays the calibrated model's probes into sample. */
static int draw_probes(uint64_t seed, struct model_check_sample *sample,
		       struct olhar_error *err)
{
	struct probe probe = { sample, -HUGE_VAL };
	struct generator_options options = { .fps = 1000,
					     .model = GENERATOR_MODEL_CALIBRATED };
	struct generator *generator;
	if (generator_create(NULL, seed, &options, &generator, err))
		return err->status;
	if (push_kinematic_probe(generator, err)) {
		generator_free(generator);
		return err->status;
	}
	read_kinematic_probe(generator, sample);
	generator_free(generator);

	/* Gaze-evoked blinks: 80-degree shifts, left and right. */
	options = (struct generator_options){ .fps = 1,
					      .model = GENERATOR_MODEL_CALIBRATED,
					      .on_event = probe_shift,
					      .on_blink = probe_blink,
					      .event_data = &probe };
	if (generator_create(NULL, seed, &options, &generator, err))
		return err->status;
	for (int i = 0; i < 2000; i++) {
		enum gdl_direction direction =
			i % 2 ? GDL_DIRECTION_LEFT : GDL_DIRECTION_RIGHT;
		if (push_look(generator, direction, 40.0, 25, err)) {
			generator_free(generator);
			return err->status;
		}
	}
	struct generator_frame frame;
	while (generator_next_frame(generator, &frame))
		;
	generator_free(generator);
	return OLHAR_OK;
}

int model_check_draw(long long samples, uint64_t seed,
		     enum generator_model model,
		     struct model_check_sample *sample,
		     struct olhar_error *err)
{
	memset(sample, 0, sizeof *sample);
	sample->model = model;
	if (samples < MODEL_CHECK_MIN_SAMPLES || samples > MODEL_CHECK_MAX_SAMPLES)
		return error_set(err, OLHAR_INVALID,
				 "samples %lld is out of %lld..%lld", samples,
				 MODEL_CHECK_MIN_SAMPLES, MODEL_CHECK_MAX_SAMPLES);
	sample->shortest_interval = HUGE_VAL;
	sample->look_landed[0] = sample->look_landed[1] = -1.0;
	for (int mode = 0; mode < 2; mode++) {
		sample->magnitudes[mode] = xcalloc((size_t)samples, sizeof(double));
		/* Each mode its own seed: with one seed both would draw the same
		 * directions, and the chi-square over both would count each
		 * draw twice. */
		uint64_t mode_seed = seed + (uint64_t)mode * MODEL_CHECK_SEED_STEP;
		if (draw_mode((enum gdl_mode)mode, samples, mode_seed, sample, err)) {
			model_check_sample_free(sample);
			return err->status;
		}
	}
	if (model == GENERATOR_MODEL_CALIBRATED &&
	    (draw_probes(seed, sample, err) ||
	     living_check_draw(seed, &sample->living, err) ||
	     shift_check_draw(seed, &sample->shifts, err))) {
		model_check_sample_free(sample);
		return err->status;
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

void model_check_add_row(struct model_check_report *report,
			 const char *statistic, double observed,
			 const char *published, const char *test, bool ok)
{
	add_row(report, statistic, observed, published, test, ok);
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

/* A mean and s.d. from sums of count values. */
static void moments(double sum, double square_sum, long long count,
		    double *mean, double *deviation)
{
	*mean = count ? sum / count : 0.0;
	double square = count ? square_sum / count : 0.0;
	*deviation = sqrt(fmax(square - *mean * *mean, 0.0));
}

/* Adds a mean and an s.d. row against published figures, within the
 * given shares of them. */
static void add_moment_rows(struct model_check_report *report, const char *what,
			    double mean, double deviation, long long count,
			    double mean_s, double deviation_s,
			    double mean_tolerance, double deviation_tolerance)
{
	char name[64], figure[32], test[32];
	snprintf(name, sizeof name, "%s mean s", what);
	snprintf(figure, sizeof figure, "%.3f", mean_s);
	snprintf(test, sizeof test, "within %.0f%%", 100.0 * mean_tolerance);
	add_row(report, name, mean, figure, test,
		count > 0 && fabs(mean - mean_s) <= mean_tolerance * mean_s);
	snprintf(name, sizeof name, "%s s.d. s", what);
	snprintf(figure, sizeof figure, "%.3f", deviation_s);
	snprintf(test, sizeof test, "within %.0f%%", 100.0 * deviation_tolerance);
	add_row(report, name, deviation, figure, test,
		count > 1 &&
			fabs(deviation - deviation_s) <= deviation_tolerance * deviation_s);
}

/*
 * The calibrated model's interval rows, as an observer sees them: a look
 * at mutual from landing to leaving (talking within 5 % and 10 % of Lee's
 * 3.13 +- 3.16 s; listening within 10 % and 20 % of the thesis' 7.92 +-
 * 1.57 s), a fixation away (within 5 % and 10 %) and the share of
 * fixations away under 150 ms (Rayner 1998).
 */
static void evaluate_calibrated_intervals(const struct model_check_sample *sample,
					  struct model_check_report *report)
{
	static const char *const modes[2] = { "talking", "listening" };
	static const double look_tolerance[2][2] = { { 0.05, 0.10 },
						     { 0.10, 0.20 } };
	for (int mode = 0; mode < 2; mode++) {
		double mean_s, deviation_s, mean, deviation;
		char what[64];
		calibrated_interval_published((enum gdl_mode)mode,
					      GAZE_TARGET_MUTUAL, &mean_s,
					      &deviation_s);
		moments(sample->look_sum[mode], sample->look_square_sum[mode],
			sample->looks[mode], &mean, &deviation);
		snprintf(what, sizeof what, "look seen %s mutual", modes[mode]);
		add_moment_rows(report, what, mean, deviation, sample->looks[mode],
				mean_s, deviation_s, look_tolerance[mode][0],
				look_tolerance[mode][1]);
		calibrated_interval_published((enum gdl_mode)mode, GAZE_TARGET_AWAY,
					      &mean_s, &deviation_s);
		long long away = sample->targets[mode][GAZE_TARGET_AWAY];
		moments(sample->interval_sum[mode][GAZE_TARGET_AWAY],
			sample->interval_square_sum[mode][GAZE_TARGET_AWAY], away,
			&mean, &deviation);
		snprintf(what, sizeof what, "fixation %s away", modes[mode]);
		add_moment_rows(report, what, mean, deviation, away, mean_s,
				deviation_s, CALIBRATED_MEAN_TOLERANCE,
				CALIBRATED_DEVIATION_TOLERANCE);
		double short_share = away ? (double)sample->short_away[mode] / away
					  : 1.0;
		char name[64], figure[32];
		snprintf(name, sizeof name, "away under 150 ms share %s",
			 modes[mode]);
		snprintf(figure, sizeof figure, "<= %.2f", SHORT_FIXATION_SHARE);
		add_row(report, name, short_share, figure, "Rayner 1998",
			away > 0 && short_share <= SHORT_FIXATION_SHARE);
		long long saccades = sample->targets[mode][0] +
				     sample->targets[mode][1];
		double crossing = saccades ? (double)sample->crossings[mode] /
						     saccades
					   : 1.0;
		snprintf(name, sizeof name, "across the face share %s",
			 modes[mode]);
		snprintf(figure, sizeof figure, "<= %.2f", FACE_CROSSING_SHARE);
		add_row(report, name, crossing, figure, "face at 1 m",
			saccades > 0 && crossing <= FACE_CROSSING_SHARE);
	}
}

/* The calibrated model's time at mutual, per mode, within 0.03. */
static void evaluate_time_share(const struct model_check_sample *sample,
				struct model_check_report *report)
{
	static const char *const names[2] = { "time at mutual talking",
					       "time at mutual listening" };
	static const double shares[2] = { CALIBRATED_MUTUAL_SHARE_TALKING,
					  CALIBRATED_MUTUAL_SHARE_LISTENING };
	for (int mode = 0; mode < 2; mode++) {
		double share = sample->frames[mode]
				       ? (double)sample->mutual_frames[mode] /
						 sample->frames[mode]
				       : 0.0;
		char figure[32];
		snprintf(figure, sizeof figure, "%.2f", shares[mode]);
		add_row(report, names[mode], share, figure, "within 0.03",
			sample->frames[mode] > 0 &&
				fabs(share - shares[mode]) <= SHARE_TOLERANCE);
	}
}

/* The calibrated model's blinks: the rate per mode within 10 % of
 * Bentivoglio et al.'s, the intervals' CV at least 0.4 and within 0.1 of
 * Garcia et al.'s 0.596. */
static void evaluate_blinks(const struct model_check_sample *sample,
			    struct model_check_report *report)
{
	static const char *const rates[2] = { "blinks a minute talking",
					      "blinks a minute listening" };
	static const char *const spreads[2] = { "blink interval CV talking",
						"blink interval CV listening" };
	static const double published[2] = { CALIBRATED_BLINKS_TALKING,
					     CALIBRATED_BLINKS_LISTENING };
	for (int mode = 0; mode < 2; mode++) {
		double minutes = sample->played_s[mode] / 60.0;
		double rate = minutes > 0.0 ? sample->blinks[mode] / minutes : 0.0;
		char figure[32];
		snprintf(figure, sizeof figure, "%.0f", published[mode]);
		add_row(report, rates[mode], rate, figure, "within 10%",
			fabs(rate - published[mode]) <=
				BLINK_RATE_TOLERANCE * published[mode]);
		long long count = sample->blink_intervals[mode];
		double mean = count ? sample->blink_interval_sum[mode] / count : 0.0;
		double square = count ? sample->blink_interval_square_sum[mode] / count
				      : 0.0;
		double cv = mean > 0.0 ? sqrt(fmax(square - mean * mean, 0.0)) / mean
				       : 0.0;
		snprintf(figure, sizeof figure, "%.3f", CALIBRATED_BLINK_INTERVAL_CV);
		add_row(report, spreads[mode], cv, figure, ">= 0.4, within 0.1",
			cv >= BLINK_CV_LOWEST &&
				fabs(cv - CALIBRATED_BLINK_INTERVAL_CV) <=
					BLINK_CV_TOLERANCE);
	}
	double n = (double)sample->large_shifts;
	double share = n > 0 ? sample->accompanied_shifts / n : 0.0;
	double p = CALIBRATED_EVOKED_BLINK_SHARE;
	double z = n > 0 ? (share - p) / sqrt(p * (1.0 - p) / n) : HUGE_VAL;
	add_row(report, "shifts > 33 deg with a blink", share, "0.97", "z 1%",
		fabs(z) < Z_CRITICAL_1);
}

/* The calibrated model's kinematics: peak velocities within the
 * published s.d., landing, drift and the eye's range. */
static void evaluate_kinematics(const struct model_check_sample *sample,
				struct model_check_report *report)
{
	for (int i = 0; i < MODEL_CHECK_VELOCITY_PROBES; i++) {
		char name[64], figure[32];
		snprintf(name, sizeof name, "peak velocity %s %.0f deg/s",
			 i < 3 ? "horizontal" : "vertical",
			 model_check_probe_amplitude[i]);
		snprintf(figure, sizeof figure, "%.0f +- %.0f",
			 model_check_probe_mean[i], model_check_probe_deviation[i]);
		add_row(report, name, sample->peak_velocity[i], figure,
			"within 1 s.d.",
			fabs(sample->peak_velocity[i] - model_check_probe_mean[i]) <=
				model_check_probe_deviation[i]);
	}
	add_row(report, "off lookTo 35 at D + 250 ms deg", sample->landing_error,
		"<= 1", "line of sight", sample->landing_error <= LANDING_TOLERANCE);
	add_row(report, "drift after landing deg", sample->drift, "<= 1.5",
		"line of sight", sample->drift <= DRIFT_TOLERANCE);
	add_row(report, "eye in head largest deg", sample->eye_range, "<= 35",
		"oculomotor range",
		sample->eye_range <= CALIBRATED_EYE_RANGE + 1e-6);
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
	double shortest = isfinite(sample->shortest_interval)
				  ? sample->shortest_interval
				  : 0.0;
	if (sample->model == GENERATOR_MODEL_CALIBRATED) {
		evaluate_time_share(sample, report);
		add_row(report, "duration law max error ms",
			sample->duration_error_ms, "< 0.001", "D = 25 + 2.4 A",
			sample->duration_error_ms < 1e-3);
		evaluate_calibrated_intervals(sample, report);
		add_row(report, "shortest interval s", shortest, ">= 0.100",
			"100 ms minimum",
			shortest >= CALIBRATED_MINIMUM_INTERVAL_S - 1e-12);
		evaluate_blinks(sample, report);
		evaluate_kinematics(sample, report);
		living_check_evaluate(&sample->living, report);
		shift_check_evaluate(&sample->shifts, report);
		return;
	}
	evaluate_mutual(sample, report);
	add_row(report, "duration law max error ms", sample->duration_error_ms,
		"< 0.001", "D = 25 + 2.4 A", sample->duration_error_ms < 1e-3);
	evaluate_intervals(sample, report);
	add_row(report, "shortest interval s", shortest, ">= 0.050",
		"50 ms minimum", shortest >= LEE_MINIMUM_INTERVAL_S - 1e-12);
}
