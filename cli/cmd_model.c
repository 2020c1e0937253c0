/*
 * olhar model check: draws many saccades from the generator's own engine
 * and compares their statistics with the published figures (DESIGN.md §8):
 * direction frequencies (chi-square), magnitudes per mode
 * (Kolmogorov-Smirnov), mutual-gaze shares, the duration law, the interval
 * means and the 50 ms minimum. Prints one table row per statistic; exits 1
 * when any is off.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "generate/generate.h"

/* Prints the report as a table on stdout. */
static void print_report(const struct model_check_report *report,
			 long long samples, long seed)
{
	printf("Lee's saccade model: %lld saccades per mode, seed %ld\n\n",
	       samples, seed);
	printf("%-30s %12s %12s  %-16s %s\n", "statistic", "olhar", "published",
	       "test", "verdict");
	for (size_t i = 0; i < report->count; i++) {
		const struct model_check_row *row = &report->rows[i];
		printf("%-30s %12.4f %12s  %-16s %s\n", row->statistic,
		       row->observed, row->published, row->test,
		       row->ok ? "ok" : "OFF");
	}
	printf("\n%s\n", report->ok ? "every statistic agrees with the model"
				    : "some statistics are off (marked OFF)");
}

/* olhar model check: draws, compares, prints the table; 1 when off. */
static int model_check_exec(struct cli_context *context,
			    struct olhar_error *err)
{
	static const struct option options[] = {
		{ "samples", required_argument, NULL, 'n' },
		{ "seed", required_argument, NULL, 's' },
		{ 0, 0, 0, 0 },
	};
	long samples = 100000, seed = 1;
	int got, option;
	while ((got = cli_next_option(context, options, &option, err)) == 1) {
		int status = option == 'n'
				     ? cli_parse_long("--samples", optarg, 100,
						      10000000, &samples, err)
				     : cli_parse_long("--seed", optarg, 0, INT64_MAX,
						      &seed, err);
		if (status != OLHAR_OK)
			return status;
	}
	if (got < 0)
		return err->status;
	if (cli_require_operands(context, 0, 0, err))
		return err->status;
	struct model_check_sample sample;
	if (model_check_draw(samples, (uint64_t)seed, &sample, err))
		return err->status;
	struct model_check_report report;
	model_check_evaluate(&sample, &report);
	model_check_sample_free(&sample);
	print_report(&report, samples, seed);
	if (!report.ok)
		return error_set(err, OLHAR_INVALID,
				 "model check: some statistics are off the "
				 "published figures");
	return OLHAR_OK;
}

const struct cmd_entry cmd_model_check_entry = {
	"model",
	"check",
	"model check [--samples N] [--seed N]",
	"check the saccade engine's statistics against the published figures",
	"Draws N saccades (default 100000; 100..10000000) in each of Lee's\n"
	"modes, talking and listening, from the same engine 'olhar generate'\n"
	"uses, and compares them with the figures of Lee et al. (2002) as the\n"
	"thesis gives them: the direction table (chi-square at 1 %), the\n"
	"magnitude law with its 27.5 and 22.5 degree caps (Kolmogorov-Smirnov\n"
	"at 1 %), the share of mutual gaze (0.41, 0.75; z test at 1 %), the\n"
	"duration law D = 25 ms + 2.4 ms/deg, the mean fixation interval per\n"
	"mode and target (3.358, 0.426, 7.917, 0.460 s, within 2 %) and the\n"
	"50 ms minimum.\n"
	"\n"
	"options:\n"
	"  --samples N   saccades per mode (default 100000)\n"
	"  --seed N      random seed (default 1)\n"
	"\n"
	"Exit status 1 when any statistic is off.\n",
	model_check_exec,
};
