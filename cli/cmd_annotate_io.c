/*
 * olhar annotate import | export | form: observations in bulk from and to
 * CSV and JSON files and ELAN documents, and the interactive form for
 * logging while watching.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "annotate/annotate.h"
#include "cli/cli.h"
#include "db/db.h"

/* What the import's callbacks print with. */
struct import_output {
	bool progress_shown;   /* a progress line is on the terminal */
	struct strbuf changes; /* --update: a line per observation changed */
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
	cli_problem(message);
}

/* Prints what an import read but left out, as "olhar: MESSAGE". */
static void print_notice(const char *message, void *data)
{
	progress_clear(data);
	cli_notice(message);
}

/* Tells of a film the import created (--create-film). */
static void print_film_created(const char *title, void *data)
{
	progress_clear(data);
	char shown[QUOTED_SIZE];
	cli_notice_printf("created film %s (24 fps, style other; change them with "
			  "'olhar film edit', or join it to another with 'olhar "
			  "film merge')", text_quoted(title, shown));
}

/* Keeps a line saying how --update changed an observation, printed once
 * the import is committed. */
static void keep_change(const char *message, void *data)
{
	struct import_output *output = data;
	strbuf_printf(&output->changes, "%s\n", message);
}

/* Shows how many rows have been read (only on a terminal). */
static void print_progress(uint64_t rows, void *data)
{
	struct import_output *output = data;
	fprintf(stderr, "\rolhar: %llu rows read...", (unsigned long long)rows);
	fflush(stderr);
	output->progress_shown = true;
}

/* Reads --delimiter: ',', ';' or a tab ("tab" or "\t" as typed). */
static int parse_delimiter(const char *text, char *delimiter,
			   struct olhar_error *err)
{
	static const char *const names[] = { ",", ";", "tab" };
	static const char values[] = { ',', ';', '\t' };
	if (strcmp(text, "\t") == 0 || strcmp(text, "\\t") == 0) {
		*delimiter = '\t';
		return OLHAR_OK;
	}
	size_t index;
	if (cli_parse_choice("--delimiter", "delimiter", text, names, 3, &index,
			     err))
		return err->status;
	*delimiter = values[index];
	return OLHAR_OK;
}

/* The options of annotate import. */
enum import_option {
	IMPORT_FORMAT = 1,
	IMPORT_DELIMITER,
	IMPORT_FILM,
	IMPORT_SKIP_INVALID,
	IMPORT_CREATE_FILM,
	IMPORT_ALLOW_DUPLICATES,
	IMPORT_MAP,
	IMPORT_IGNORE_COLUMN,
	IMPORT_FORCE_MEDIA,
	IMPORT_UPDATE,
};

static const struct cmd_option import_options[] = {
	{ "format", 0, "csv|json|eaf", IMPORT_FORMAT, 0 },
	{ "delimiter", 0, "D", IMPORT_DELIMITER, 0 },
	{ "film", 0, "F", IMPORT_FILM, 0 },
	{ "skip-invalid", 0, NULL, IMPORT_SKIP_INVALID, 0 },
	{ "create-film", 0, NULL, IMPORT_CREATE_FILM, 0 },
	{ "allow-duplicates", 0, NULL, IMPORT_ALLOW_DUPLICATES, 0 },
	{ "map", 0, "COLUMN=FIELD", IMPORT_MAP, CMD_OPTION_REPEATABLE },
	{ "ignore-column", 0, "NAME", IMPORT_IGNORE_COLUMN, CMD_OPTION_REPEATABLE },
	{ "force-media", 0, NULL, IMPORT_FORCE_MEDIA, 0 },
	{ "update", 0, NULL, IMPORT_UPDATE, 0 },
	{ 0 },
};

/* Reads --map COLUMN=FIELD and --ignore-column NAME into map; the names
 * are copied into names (the caller frees both). */
static int header_map_arguments(const struct cli_context *context,
				struct annotate_header_map *map,
				struct strbuf *names, struct olhar_error *err)
{
	/* Each name is copied once, NUL-ended, before any pointer into the
	 * buffer is taken, so that its growing moves nothing taken. */
	size_t *offsets = xcalloc(context->option_count + 1, sizeof *offsets);
	for (size_t i = 0; i < context->option_count; i++) {
		const struct cli_option_given *given = &context->options[i];
		offsets[i] = names->length;
		if (given->code != IMPORT_MAP)
			continue;
		const char *equals = strchr(given->value, '=');
		size_t length = equals ? (size_t)(equals - given->value)
				       : strlen(given->value);
		strbuf_append_bytes(names, given->value, length);
		strbuf_append_char(names, '\0');
	}
	int status = OLHAR_OK;
	for (size_t i = 0; status == OLHAR_OK && i < context->option_count; i++) {
		const struct cli_option_given *given = &context->options[i];
		if (given->code == IMPORT_IGNORE_COLUMN) {
			status = annotate_header_map_add(map, "--ignore-column",
							 given->value, NULL, err);
			continue;
		}
		if (given->code != IMPORT_MAP)
			continue;
		const char *equals = strchr(given->value, '=');
		if (equals == NULL) {
			char shown[QUOTED_SIZE];
			status = error_set(err, OLHAR_USAGE,
					   "--map: %s is not COLUMN=FIELD (for "
					   "example --map cena_inicio=start)",
					   text_quoted(given->value, shown));
			continue;
		}
		status = annotate_header_map_add(map, "--map",
						 names->data + offsets[i],
						 equals + 1, err);
	}
	free(offsets);
	return status;
}

/* Reads annotate import's options into options; the format is the one
 * --format names, else the one the file's name implies. */
static int import_arguments(const struct cli_context *context,
			    struct annotate_import_options *options,
			    struct olhar_error *err)
{
	const char *format = cli_option_value(context, IMPORT_FORMAT);
	const char *delimiter = cli_option_value(context, IMPORT_DELIMITER);
	options->skip_invalid =
		cli_option_value(context, IMPORT_SKIP_INVALID) != NULL;
	options->create_film =
		cli_option_value(context, IMPORT_CREATE_FILM) != NULL;
	options->allow_duplicates =
		cli_option_value(context, IMPORT_ALLOW_DUPLICATES) != NULL;
	options->force_media = cli_option_value(context, IMPORT_FORCE_MEDIA) != NULL;
	options->update = cli_option_value(context, IMPORT_UPDATE) != NULL;
	if (delimiter && parse_delimiter(delimiter, &options->delimiter, err))
		return err->status;
	options->film = cli_option_value(context, IMPORT_FILM);
	if (format)
		return annotate_format_parse("--format", format, &options->format,
					     err);
	options->format = annotate_format_of_path(context->operands[0]);
	return OLHAR_OK;
}

/* olhar annotate import: the file in one transaction, bad rows on
 * stderr, the count on stdout. */
static int annotate_import_exec(struct cli_context *context,
				struct olhar_error *err)
{
	struct import_output output = { false };
	struct annotate_import_options options = { 0 };
	if (import_arguments(context, &options, err))
		return err->status;
	struct annotate_header_map map = { 0 };
	struct strbuf map_names = { 0 };
	if (header_map_arguments(context, &map, &map_names, err)) {
		annotate_header_map_free(&map);
		strbuf_free(&map_names);
		return err->status;
	}
	options.header_map = &map;
	const char *path = context->operands[0];
	options.reject = print_reject;
	options.notice = print_notice;
	options.film_created = print_film_created;
	options.progress = isatty(STDERR_FILENO) ? print_progress : NULL;
	options.changed = keep_change;
	options.data = &output;
	struct db *db;
	if (cli_open_database(context, false, false, &db, err)) {
		annotate_header_map_free(&map);
		strbuf_free(&map_names);
		return err->status;
	}
	struct annotate_import_result result;
	int status = annotate_import(db, path, &options, &result, err);
	db_close(db);
	annotate_header_map_free(&map);
	strbuf_free(&map_names);
	progress_clear(&output);
	if (status == OLHAR_OK && options.update) {
		fputs(output.changes.data ? output.changes.data : "", stdout);
		printf("updated %llu observation%s, %llu unchanged, %llu added from %s",
		       (unsigned long long)result.updated,
		       result.updated == 1 ? "" : "s",
		       (unsigned long long)result.unchanged,
		       (unsigned long long)result.imported, path);
	} else if (status == OLHAR_OK) {
		printf("imported %llu observation%s from %s",
		       (unsigned long long)result.imported,
		       result.imported == 1 ? "" : "s", path);
	}
	if (status == OLHAR_OK) {
		const char *what = options.format == ANNOTATE_FORMAT_EAF
					   ? "observation" : "row";
		if (result.rejected)
			printf("; skipped %llu invalid %s%s",
			       (unsigned long long)result.rejected, what,
			       result.rejected == 1 ? "" : "s");
		if (result.annotations_rejected)
			printf("; left out %llu annotation%s that cannot be read",
			       (unsigned long long)result.annotations_rejected,
			       result.annotations_rejected == 1 ? "" : "s");
		printf("\n");
	}
	strbuf_free(&output.changes);
	return status;
}

const struct cmd_entry cmd_annotate_import_entry = {
	.group = "annotate",
	.name = "import",
	.operands = "FILE",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.options = import_options,
	.summary = "add the observations of a CSV, JSON or ELAN file, all or "
		   "nothing",
	.help =
		"FILE ('-' for standard input) is CSV (RFC 4180, UTF-8; a BOM and CRLF\n"
		"are fine; fields separated by ',', ';' or tabs, as the header shows)\n"
		"whose header names the columns, in any order, or a JSON array of\n"
		"objects with the same names. The columns are those 'olhar annotate\n"
		"export' writes: film, start, end and emotion are required; character,\n"
		"annotator, role, intensity, the 19 keys (brows.inner.l ...; a key\n"
		"without its side, brows.inner, gives both sides), notes and uuid are\n"
		"optional; id and the columns an export derives (start_frame, start_s,\n"
		"scene_id, film_year ...) are ignored. A decimal comma is read as a\n"
		"point (0,7; 01:02:03,5). Portuguese names are columns too (filme,\n"
		"personagem, início, fim, anotador, emoção, papel, intensidade, notas;\n"
		"docs/annotate.md, \"Columns\"). Empty names at the header's end and\n"
		"rows of separators alone (;;;;) are ignored, as blank lines are.\n\n"
		"FILE may also be an ELAN document (*.eaf) whose tiers are named\n"
		"FIELD@CHARACTER@ANNOTATOR (emotion@Manny@ana, eyes.direction@Manny@ana;\n"
		"docs/annotate.md, \"ELAN documents\"); --film names its film, which\n"
		"may be left out when the document's media file is one film's. A\n"
		"document whose media file is not --film's is refused (another film's?),\n"
		"and a warning says so when none of its characters is the film's. Tiers\n"
		"that name no field are left out, with a notice.\n\n"
		"Every bad row is reported as FILE:LINE: column: message (an ELAN\n"
		"document's as FILE:LINE: tier T, annotation A: message), and then\n"
		"nothing is imported. The import is one transaction.\n\n"
		"  --format F        csv, json or eaf (default: json for *.json, eaf for\n"
		"                    *.eaf, else csv)\n"
		"  --delimiter D     the CSV's separator: ',', ';' or tab (default: the\n"
		"                    one its header uses)\n"
		"  --film F          the film an ELAN document is of (for eaf; default:\n"
		"                    the film whose media file the document names)\n"
		"  --force-media     import an ELAN document into --film although its\n"
		"                    media file is not the film's\n"
		"  --skip-invalid    import the good rows and report the bad ones\n"
		"  --create-film     add films the database does not have (24 fps);\n"
		"                    otherwise an unknown film is a bad row\n"
		"  --allow-duplicates  import rows identical to a live observation too\n"
		"  --map COLUMN=FIELD  read the file's column COLUMN as FIELD (a column\n"
		"                    or a key without its side); repeatable\n"
		"  --ignore-column NAME  read the column NAME and leave it out; repeatable\n\n"
		"  --update          for an ELAN document olhar exported and ELAN edited:\n"
		"                    apply its values to the observations whose uuids it\n"
		"                    carries, as edits kept in their history (each\n"
		"                    change printed), and add the others; refused when\n"
		"                    the database changed one of them since the export\n\n"
		"An observation keeps its uuid; a row whose uuid the database already\n"
		"has is a bad row (an import never overwrites), so importing the same\n"
		"export twice fails instead of doubling the observations. A row\n"
		"identical in every field to a live observation (same scene, annotator,\n"
		"state, keys and notes) or to an earlier row of the file is a bad row\n"
		"too, naming the observation's id or the row's line, so importing the\n"
		"same hand-made spreadsheet twice fails as well.\n",
	.exec = annotate_import_exec,
};

/* The options of annotate export. */
enum export_option { EXPORT_FORMAT = 1, EXPORT_OUTPUT, EXPORT_FILM, EXPORT_TIERS };

/* The values of --tiers, by enum eaf_tiers. */
static const char *const tiers_names[] = { "all", "set" };

static const struct cmd_option export_options[] = {
	{ "format", 0, "csv|json|eaf", EXPORT_FORMAT, 0 },
	{ "film", 0, "F", EXPORT_FILM, 0 },
	{ "output", 'o', "FILE", EXPORT_OUTPUT, CMD_OPTION_OUTPUT },
	{ "tiers", 0, "all|set", EXPORT_TIERS, 0 },
	{ 0 },
};

/* olhar annotate export: every live observation (of one film, with
 * --film), in id order, or an ELAN document of one film, to a file
 * written atomically or to stdout. */
static int annotate_export_exec(struct cli_context *context,
				struct olhar_error *err)
{
	const char *output = cli_option_value(context, EXPORT_OUTPUT);
	const char *format_name = cli_option_value(context, EXPORT_FORMAT);
	const char *film = cli_option_value(context, EXPORT_FILM);
	if (output == NULL)
		output = "-";
	enum annotate_format format = annotate_format_of_path(output);
	if (format_name &&
	    annotate_format_parse("--format", format_name, &format, err))
		return err->status;
	const char *tiers_name = cli_option_value(context, EXPORT_TIERS);
	size_t tiers = EAF_TIERS_ALL;
	if (tiers_name && cli_parse_choice("--tiers", "tier choice", tiers_name,
					   tiers_names, 2, &tiers, err))
		return err->status;
	if (tiers_name && format != ANNOTATE_FORMAT_EAF)
		return error_set(err, OLHAR_USAGE, "--tiers is for ELAN documents "
				 "(--format eaf); CSV and JSON have every column");
	struct db *db;
	if (cli_open_database(context, false, true, &db, err))
		return err->status;
	struct atomic_file file;
	int status = atomic_file_open(&file, output, err);
	if (status == OLHAR_OK) {
		struct db_observation_filter filter = { 0 };
		filter.in_id_order = true;
		filter.film = film;
		if (format == ANNOTATE_FORMAT_EAF)
			status = annotate_export_eaf(db, film, output,
						     (enum eaf_tiers)tiers, file.stream,
						     err);
		else
			status = annotate_export(db, &filter, format, file.stream,
						 err);
		if (status == OLHAR_OK)
			status = atomic_file_commit(&file, err);
		else
			atomic_file_abort(&file);
	}
	db_close(db);
	return status;
}

const struct cmd_entry cmd_annotate_export_entry = {
	.group = "annotate",
	.name = "export",
	.maximum_operands = 0,
	.options = export_options,
	.summary = "write every observation to a CSV, JSON or ELAN file",
	.help =
		"Writes every observation that is not deleted, in id order, with every\n"
		"column: id, uuid, film, character, start, end, start_frame, end_frame\n"
		"(frame numbers at the film's fps), annotator, emotion, role, intensity,\n"
		"the 19 keys and notes. 'olhar annotate import' of the file into another\n"
		"database gives the same observations, uuids included (ids are numbered\n"
		"afresh there).\n\n"
		"--format eaf writes an ELAN document (EAF 3.0) of one film: a tier per\n"
		"character, field and annotator (FIELD@CHARACTER@ANNOTATOR) with its\n"
		"PARTICIPANT and ANNOTATOR, a controlled vocabulary per key, one for\n"
		"the roles and one for the affective states, and the film's media file\n"
		"(film add --media). ELAN opens it as it is; 'olhar annotate import\n"
		"FILE.eaf --film F' reads it back, uuids included (docs/annotate.md,\n"
		"\"ELAN documents\").\n\n"
		"  --format F      csv, json or eaf (default: json when FILE ends in\n"
		"                  .json, eaf for .eaf, else csv)\n"
		"  --film F        only the observations of film F (for eaf: the film\n"
		"                  of the document; needed when several have any)\n"
		"  -o, --output FILE  where to write (default '-', standard output); the\n"
		"                  file is replaced only once it is complete\n"
		"  --tiers T       for eaf: all (default: every field's tier for each\n"
		"                  character and annotator) or set (only the tiers of\n"
		"                  the keys and role some observation sets, with the\n"
		"                  emotions, intensities and notes)\n",
	.exec = annotate_export_exec,
};

/* The options of annotate form. */
enum form_option { FORM_FILM = 1, FORM_ANNOTATOR, FORM_SIDES, FORM_OPENFACE };

static const struct cmd_option form_options[] = {
	{ "film", 0, "F", FORM_FILM, 0 },
	{ "annotator", 0, "A", FORM_ANNOTATOR, 0 },
	{ "sides", 0, NULL, FORM_SIDES, 0 },
	{ "openface", 0, "FILE.csv", FORM_OPENFACE, CMD_OPTION_INPUT },
	{ 0 },
};

/* olhar annotate form: the interactive form on stdin and stdout. */
static int annotate_form_exec(struct cli_context *context,
			      struct olhar_error *err)
{
	struct annotate_form_options options = {
		cli_option_value(context, FORM_FILM),
		cli_option_value(context, FORM_ANNOTATOR),
		cli_option_value(context, FORM_SIDES) != NULL,
		cli_option_value(context, FORM_OPENFACE),
	};
	struct db *db;
	if (cli_open_database(context, false, false, &db, err))
		return err->status;
	int saved = 0;
	int status = annotate_form_run(db, stdin, stdout, &options, &saved, err);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_annotate_form_entry = {
	.group = "annotate",
	.name = "form",
	.maximum_operands = 0,
	.options = form_options,
	.summary = "log observations interactively, field by field, while watching",
	.help =
		"Asks for a scene (film, start, end, character, role), then for one\n"
		"observation of it: the emotion, the intensity and each key, showing the\n"
		"values it allows, each with its shortcut (a letter; ul, ur, dl, dr for\n"
		"the diagonal directions). A shortcut or the first letters pick a value,\n"
		"'-' the neutral one, and Enter keeps the value in brackets. A key with\n"
		"two sides (brows.inner, lids.upper ...) is asked once for both; 'up/down'\n"
		"gives the left and the right apart. Any answer may be KEY=VALUE words\n"
		"that set those fields at once (eyes.direction=up head.pitch=down\n"
		"notes=\"looked away\"); they are not asked again. A bad answer is asked\n"
		"again with the reason. The observation is shown and saved when you\n"
		"confirm; then the form offers another observation of the same scene\n"
		"(every field starting from the last one's value), a new scene, or\n"
		"quitting. Ending the input (Ctrl-D) stops it; nothing half-entered is\n"
		"saved, and piped answers that end before an observation is confirmed\n"
		"exit 1.\n\n"
		"  --film F        the film of the first scene\n"
		"  --annotator A   who observes (else the form asks once)\n"
		"  --sides         ask the left and the right side of a key apart\n"
		"  --openface FILE.csv  an OpenFace FeatureExtraction file of the film:\n"
		"                  for each scene, what it suggests (see 'olhar annotate\n"
		"                  suggest') is the keys' default, marked 'from\n"
		"                  OpenFace'\n",
	.exec = annotate_form_exec,
};
