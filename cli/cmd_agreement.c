/*
 * olhar agreement: how far the annotators agree, per key, the role and the
 * emotion label, over the scenes two or more annotators logged: alpha,
 * its bootstrap interval, Fleiss' and Cohen's kappas, the unpaired
 * observations and the disagreements (docs/compile.md, "olhar agreement").
 */
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "compile/compile.h"
#include "db/db.h"

/* The output formats: a name and the writer that renders the report. */
struct agreement_format {
	const char *name;
	int (*write)(struct db *db, const struct agreement_report *report,
		     FILE *stream, struct olhar_error *err);
};

static const struct agreement_format agreement_formats[] = {
	{ "table", agreement_write_table },
	{ "csv", agreement_write_csv },
	{ "json", agreement_write_json },
};
#define AGREEMENT_FORMAT_COUNT (sizeof agreement_formats / sizeof agreement_formats[0])

/* Finds --format's writer; a usage error naming the formats otherwise. */
static int find_format(const char *name, const struct agreement_format **format,
		       struct olhar_error *err)
{
	const char *names[AGREEMENT_FORMAT_COUNT];
	for (size_t i = 0; i < AGREEMENT_FORMAT_COUNT; i++)
		names[i] = agreement_formats[i].name;
	size_t index;
	if (cli_parse_choice("--format", "format", name, names,
			     AGREEMENT_FORMAT_COUNT, &index, err))
		return err->status;
	*format = &agreement_formats[index];
	return OLHAR_OK;
}

/* The options of agreement. */
enum agreement_option {
	OPTION_FORMAT = 1,
	OPTION_MIN_OVERLAP,
	OPTION_KEY,
	OPTION_BOOTSTRAP,
	OPTION_SEED,
	OPTION_UNITS,
	OPTION_CONSENSUS,
	OPTION_OUTPUT,
};

static const struct cmd_option agreement_options[] = {
	{ "format", 0, "table|csv|json", OPTION_FORMAT, 0 },
	{ "min-overlap", 0, "X", OPTION_MIN_OVERLAP, 0 },
	{ "key", 0, "KEY", OPTION_KEY, 0 },
	{ "bootstrap", 0, "N", OPTION_BOOTSTRAP, 0 },
	{ "seed", 0, "S", OPTION_SEED, 0 },
	{ "units", 0, NULL, OPTION_UNITS, 0 },
	{ "consensus", 0, NULL, OPTION_CONSENSUS, 0 },
	{ "output", 'o', "FILE", OPTION_OUTPUT, CMD_OPTION_OUTPUT },
	{ 0 },
};

/* Reads agreement's options into *format and agreement. */
static int agreement_arguments(const struct cli_context *context,
			       const struct agreement_format **format,
			       struct agreement_options *agreement,
			       struct olhar_error *err)
{
	const char *format_name = cli_option_value(context, OPTION_FORMAT);
	const char *overlap = cli_option_value(context, OPTION_MIN_OVERLAP);
	const char *key = cli_option_value(context, OPTION_KEY);
	const char *resamples = cli_option_value(context, OPTION_BOOTSTRAP);
	const char *seed = cli_option_value(context, OPTION_SEED);
	long number;
	if (format_name && find_format(format_name, format, err))
		return err->status;
	if (overlap && cli_parse_min_overlap(overlap, &agreement->min_overlap, err))
		return err->status;
	if (key && agreement_field_find("--key", key, &agreement->key, err))
		return err->status;
	if (resamples) {
		if (cli_parse_long("--bootstrap", resamples, 0, 1000000, &number, err))
			return err->status;
		agreement->resamples = number;
	}
	if (seed) {
		if (cli_parse_long("--seed", seed, 0, LONG_MAX, &number, err))
			return err->status;
		agreement->seed = (uint64_t)number;
	}
	return OLHAR_OK;
}

/* Where --units or --consensus writes its rows, scene by scene. */
struct scene_output {
	FILE *stream;
	bool consensus;
	struct strbuf rows;
};

/* agreement_options.scene: writes one scene's rows. */
static void write_scene(const struct agreement_scene *scene, void *data)
{
	struct scene_output *output = data;
	strbuf_reset(&output->rows);
	if (output->consensus)
		agreement_consensus_rows(scene, &output->rows);
	else
		agreement_units_rows(scene, &output->rows);
	fwrite(output->rows.data, 1, output->rows.length, output->stream);
}

/* agreement --units or --consensus: the rows to -o FILE (or standard
 * output), the report to standard output when they go to a file. */
static int agreement_rows_exec(struct cli_context *context,
			       const struct agreement_format *format,
			       struct agreement_options *agreement,
			       struct olhar_error *err)
{
	bool consensus = cli_option_value(context, OPTION_CONSENSUS) != NULL;
	if (consensus && cli_option_value(context, OPTION_UNITS))
		return cli_usage_error(context, err,
				       "--units and --consensus write different "
				       "rows; give one of them");
	const char *path = cli_option_value(context, OPTION_OUTPUT);
	struct db *db = NULL;
	if (cli_open_database(context, false, true, &db, err))
		return err->status;
	struct atomic_file file;
	int status = atomic_file_open(&file, path ? path : "-", err);
	if (status != OLHAR_OK) {
		db_close(db);
		return status;
	}
	struct scene_output output = { file.stream, consensus, { 0 } };
	if (consensus)
		agreement_consensus_header(&output.rows);
	else
		agreement_units_header(&output.rows);
	fwrite(output.rows.data, 1, output.rows.length, file.stream);
	agreement->scene = write_scene;
	agreement->scene_data = &output;
	/* The rows need no interval: the resamples are the report's. */
	if (path == NULL)
		agreement->resamples = 0;
	/* The report reads the database again for its lists: one snapshot. */
	struct agreement_report report;
	status = db_read_begin(db, err);
	bool reading = status == OLHAR_OK, collected = false;
	if (reading) {
		status = agreement_collect(db, agreement, &report, err);
		collected = status == OLHAR_OK;
	}
	strbuf_free(&output.rows);
	if (status == OLHAR_OK)
		status = atomic_file_commit(&file, err);
	else
		atomic_file_abort(&file);
	if (status == OLHAR_OK && path)
		status = format->write(db, &report, stdout, err);
	if (collected)
		agreement_report_free(&report);
	if (reading)
		db_read_end(db);
	db_close(db);
	return status;
}

static int agreement_exec(struct cli_context *context, struct olhar_error *err)
{
	const struct agreement_format *format = &agreement_formats[0];
	struct agreement_options agreement;
	agreement_options_default(&agreement);
	if (agreement_arguments(context, &format, &agreement, err))
		return err->status;
	if (cli_option_value(context, OPTION_UNITS) ||
	    cli_option_value(context, OPTION_CONSENSUS))
		return agreement_rows_exec(context, format, &agreement, err);
	if (cli_option_value(context, OPTION_OUTPUT))
		return cli_usage_error(context, err,
				       "-o is for the rows of --units or "
				       "--consensus; the report goes to standard "
				       "output");
	struct db *db = NULL;
	if (cli_open_database(context, false, true, &db, err))
		return err->status;
	/* The report reads the database again for its lists: one snapshot. */
	struct agreement_report report;
	int status = db_read_begin(db, err);
	if (status == OLHAR_OK) {
		status = agreement_collect(db, &agreement, &report, err);
		if (status == OLHAR_OK) {
			status = format->write(db, &report, stdout, err);
			agreement_report_free(&report);
		}
		db_read_end(db);
	}
	db_close(db);
	return status;
}

const struct cmd_entry cmd_agreement_entry = {
	.name = "agreement",
	.maximum_operands = 0,
	.options = agreement_options,
	.summary = "show how far the annotators agree, per key",
	.help =
		"Pairs the observations of each film and character into scenes: two\n"
		"observations of different annotators are of one scene when the\n"
		"intersection of their spans over their union is at least\n"
		"--min-overlap (0.5), taken from the best overlap down, a scene holding\n"
		"one observation per annotator that all overlap so. An annotator's\n"
		"latest observation of a span counts; observations without an\n"
		"annotator are left out. docs/compile.md gives the rule.\n\n"
		"For each of the 19 keys, the role and the emotion label: Krippendorff's\n"
		"alpha (nominal) with a 95% interval from Krippendorff's bootstrap,\n"
		"Fleiss' kappa, and Cohen's kappa for each pair of annotators. Then the\n"
		"observations that pair with nobody, and every scene whose annotators\n"
		"disagree, with film, character and times, to watch again. alpha and\n"
		"kappa are 1 for perfect agreement, 0 for agreement no better than\n"
		"chance; undefined (JSON null) when no value can be paired or when\n"
		"every value is the same.\n"
		"\n"
		"  --format F        table (default), csv (the figures per field) or json\n"
		"                    (everything)\n"
		"  --min-overlap X   the share of their union two spans must share\n"
		"                    (more than 0, at most 1; default 0.5)\n"
		"  --key KEY         one key (or role, emotion) only, with its matrix of\n"
		"                    coincidences (which values were given together)\n"
		"  --bootstrap N     resamples for the interval (default 1000; 0: none)\n"
		"  --seed S          the resamples' random numbers (default 1): the same\n"
		"                    database and seed give the same interval\n"
		"  --units           write one CSV row per scene, annotator and field\n"
		"                    (scene, film, character, start_s, end_s, annotator,\n"
		"                    observation, key, value, overlap), for R's irr or\n"
		"                    any tool (docs/compile.md, \"Units for R\")\n"
		"  --consensus       write one CSV row per scene and field: the majority\n"
		"                    value, its votes and whether it is a tie\n"
		"  -o, --output FILE where --units or --consensus write (default:\n"
		"                    standard output, instead of the report; with a\n"
		"                    file, the report still goes to standard output)\n",
	.exec = agreement_exec,
};
