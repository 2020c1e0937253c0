/*
 * olhar annotate import | export | form: observations in bulk from and to
 * CSV and JSON files, and the interactive form for logging while watching.
 */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "annotate/annotate.h"
#include "cli/cli.h"
#include "db/db.h"

/* The format a file name implies: json for *.json, else csv. */
static enum annotate_format format_of_path(const char *path)
{
	size_t length = strlen(path);
	if (length >= 5 && strcmp(path + length - 5, ".json") == 0)
		return ANNOTATE_FORMAT_JSON;
	return ANNOTATE_FORMAT_CSV;
}

/* What the import's callbacks print with. */
struct import_output {
	bool progress_shown;   /* a progress line is on the terminal */
};

/* Clears the progress line, if any, before other output. */
static void progress_clear(struct import_output *output)
{
	if (output->progress_shown)
		fprintf(stderr, "\r%40s\r", "");
	output->progress_shown = false;
}

/* Prints one problem of a bad row, as FILE:LINE: column: message. */
static void print_reject(const char *message, void *data)
{
	progress_clear(data);
	fprintf(stderr, "%s\n", message);
}

/* Shows how many rows have been read (only on a terminal). */
static void print_progress(uint64_t rows, void *data)
{
	struct import_output *output = data;
	fprintf(stderr, "\rolhar: %llu rows read...", (unsigned long long)rows);
	fflush(stderr);
	output->progress_shown = true;
}

/* Reads annotate import's options into options. */
static int import_arguments(struct cli_context *context,
			    struct annotate_import_options *options,
			    bool *format_given, struct olhar_error *err)
{
	static const struct option table[] = {
		{ "format", required_argument, NULL, 256 },
		{ "skip-invalid", no_argument, NULL, 257 },
		{ "create-film", no_argument, NULL, 258 },
		{ 0, 0, 0, 0 },
	};
	int got, option;
	while ((got = cli_next_option(context, table, &option, err)) == 1) {
		if (option == 256) {
			if (annotate_format_parse("--format", optarg,
						  &options->format, err))
				return -1;
			*format_given = true;
		} else if (option == 257) {
			options->skip_invalid = true;
		} else {
			options->create_film = true;
		}
	}
	if (got < 0 || cli_require_operands(context, 1, 1, err))
		return -1;
	return 0;
}

/* olhar annotate import: the file in one transaction, bad rows on
 * stderr, the count on stdout. */
static int annotate_import_exec(struct cli_context *context,
				struct olhar_error *err)
{
	struct import_output output = { false };
	struct annotate_import_options options = { 0 };
	bool format_given = false;
	if (import_arguments(context, &options, &format_given, err))
		return err->status;
	const char *path = cli_operands(context)[0];
	if (!format_given)
		options.format = format_of_path(path);
	options.reject = print_reject;
	options.progress = isatty(STDERR_FILENO) ? print_progress : NULL;
	options.data = &output;
	struct db *db;
	if (cli_open_database(context, false, false, &db, err))
		return err->status;
	struct annotate_import_result result;
	int status = annotate_import(db, path, &options, &result, err);
	db_close(db);
	progress_clear(&output);
	if (status == OLHAR_OK) {
		printf("imported %llu observation%s from %s",
		       (unsigned long long)result.imported,
		       result.imported == 1 ? "" : "s", path);
		if (result.rejected)
			printf("; skipped %llu invalid row%s",
			       (unsigned long long)result.rejected,
			       result.rejected == 1 ? "" : "s");
		printf("\n");
	}
	return status;
}

const struct cmd_entry cmd_annotate_import_entry = {
	"annotate", "import",
	"annotate import FILE [--format csv|json] [--skip-invalid] "
	"[--create-film]",
	"add the observations of a CSV or JSON file, all or nothing",
	"FILE ('-' for standard input) is CSV (RFC 4180, UTF-8; a BOM and CRLF\n"
	"are fine) whose header names the columns, in any order, or a JSON array\n"
	"of objects with the same names. The columns are those 'olhar annotate\n"
	"export' writes: film, start, end and emotion are required; character,\n"
	"annotator, role, intensity, the 19 keys (brows.inner.l ...), notes and\n"
	"uuid are optional; id, start_frame and end_frame are ignored (the ids\n"
	"are the database's own; the frames follow from the timecodes).\n\n"
	"Every bad row is reported as FILE:LINE: column: message, and then\n"
	"nothing is imported. The import is one transaction.\n\n"
	"  --format F       csv or json (default: json for *.json, else csv)\n"
	"  --skip-invalid   import the good rows and report the bad ones\n"
	"  --create-film    add films the database does not have (24 fps);\n"
	"                   otherwise an unknown film is a bad row\n\n"
	"An observation keeps its uuid; a row whose uuid the database already\n"
	"has is a bad row (an import never overwrites), so importing the same\n"
	"export twice fails instead of doubling the observations.\n",
	annotate_import_exec,
};

/* olhar annotate export: every live observation, in id order, to a
 * file written atomically or to stdout. */
static int annotate_export_exec(struct cli_context *context,
				struct olhar_error *err)
{
	static const struct option table[] = {
		{ "format", required_argument, NULL, 256 },
		{ "output", required_argument, NULL, 'o' },
		{ 0, 0, 0, 0 },
	};
	enum annotate_format format = ANNOTATE_FORMAT_CSV;
	bool format_given = false;
	const char *output = "-";
	int got, option;
	while ((got = cli_next_option(context, table, &option, err)) == 1) {
		if (option == 'o') {
			output = optarg;
		} else {
			if (annotate_format_parse("--format", optarg, &format, err))
				return err->status;
			format_given = true;
		}
	}
	if (got < 0 || cli_require_operands(context, 0, 0, err))
		return err->status;
	if (!format_given)
		format = format_of_path(output);
	struct db *db;
	if (cli_open_database(context, false, true, &db, err))
		return err->status;
	struct atomic_file file;
	int status = atomic_file_open(&file, output, err);
	if (status == OLHAR_OK) {
		struct db_observation_filter filter = { 0 };
		filter.in_id_order = true;
		status = annotate_export(db, &filter, format, file.stream, err);
		if (status == OLHAR_OK)
			status = atomic_file_commit(&file, err);
		else
			atomic_file_abort(&file);
	}
	db_close(db);
	return status;
}

const struct cmd_entry cmd_annotate_export_entry = {
	"annotate", "export", "annotate export [--format csv|json] [-o FILE]",
	"write every observation to a CSV or JSON file",
	"Writes every observation that is not deleted, in id order, with every\n"
	"column: id, uuid, film, character, start, end, start_frame, end_frame\n"
	"(frame numbers at the film's fps), annotator, emotion, role, intensity,\n"
	"the 19 keys and notes. 'olhar annotate import' of the file into another\n"
	"database gives the same observations, uuids included (ids are numbered\n"
	"afresh there).\n\n"
	"  --format F      csv or json (default: json when FILE ends in .json,\n"
	"                  else csv)\n"
	"  -o, --output FILE  where to write (default '-', standard output); the\n"
	"                  file is replaced only once it is complete\n",
	annotate_export_exec,
};

/* olhar annotate form: the interactive form on stdin and stdout. */
static int annotate_form_exec(struct cli_context *context,
			      struct olhar_error *err)
{
	static const struct option table[] = {
		{ "film", required_argument, NULL, 256 },
		{ "annotator", required_argument, NULL, 257 },
		{ 0, 0, 0, 0 },
	};
	struct annotate_form_options options = { NULL, NULL };
	int got, option;
	while ((got = cli_next_option(context, table, &option, err)) == 1) {
		if (option == 256)
			options.film = optarg;
		else
			options.annotator = optarg;
	}
	if (got < 0 || cli_require_operands(context, 0, 0, err))
		return err->status;
	struct db *db;
	if (cli_open_database(context, false, false, &db, err))
		return err->status;
	int saved = 0;
	int status = annotate_form_run(db, stdin, stdout, &options, &saved, err);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_annotate_form_entry = {
	"annotate", "form", "annotate form [--film F] [--annotator A]",
	"log observations interactively, field by field, while watching",
	"Asks for a scene (film, start, end, character, role), then for one\n"
	"observation of it: the emotion, the intensity and each key, showing the\n"
	"values it allows. A number or the first letters pick a value; Enter\n"
	"keeps the value in brackets (the neutral one for keys). A bad answer is\n"
	"asked again with the reason. The observation is shown and saved when\n"
	"you confirm; then the form offers another observation of the same\n"
	"scene, a new scene, or quitting. Ending the input (Ctrl-D) stops it;\n"
	"nothing half-entered is saved.\n\n"
	"  --film F        the film of the first scene\n"
	"  --annotator A   who observes (else the form asks once)\n",
	annotate_form_exec,
};
