/*
 * olhar annotate add | edit | rm | restore | history | show | list: logging
 * one observation at a time, correcting it, and reading observations back.
 * (import, export and form are in cmd_annotate_io.c.)
 */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "annotate/annotate.h"
#include "cli/cli.h"
#include "db/db.h"

/* The problems of the fields of one observation: each but the last is
 * printed as it comes, the last becomes the command's error. */
struct problem_report {
	int count;
	struct strbuf last;
};

/* Prints the previous problem of report and keeps message, the last one
 * so far. */
static void report_message(struct problem_report *report, const char *message)
{
	if (report->count > 0)
		cli_notice(report->last.data);
	strbuf_reset(&report->last);
	strbuf_append(&report->last, message);
	report->count++;
}

/* annotate_problem_fn: report_message, with the column's name. */
static void report_problem(enum annotate_column column, const char *message,
			   void *data)
{
	struct strbuf text = {0};
	strbuf_printf(&text, "%s: %s", annotate_column_name(column), message);
	report_message(data, text.data);
	strbuf_free(&text);
}

/* Turns the problems into the command's error: the only one, or (after
 * printing the last) their count. Returns OLHAR_INVALID. */
static int report_finish(struct problem_report *report, struct olhar_error *err)
{
	if (report->count == 1) {
		error_set(err, OLHAR_INVALID, "%s", report->last.data);
	} else {
		cli_notice(report->last.data);
		error_set(err, OLHAR_INVALID, "%d problems; nothing was saved",
			  report->count);
	}
	strbuf_free(&report->last);
	return OLHAR_INVALID;
}

/* Parses the ID operand of edit, rm, restore, history and show. */
static int parse_id(const char *text, int64_t *id, struct olhar_error *err)
{
	long value = 0;
	if (cli_parse_long("ID", text, 1, LONG_MAX, &value, err))
		return err->status;
	*id = value;
	return OLHAR_OK;
}

/* Reads the ID operand of rm, restore, history and show, then opens the
 * database (read_only for the commands that only read); the caller
 * closes *db when this returns OLHAR_OK. */
static int id_and_database(struct cli_context *context, bool read_only,
			   int64_t *id, struct db **db, struct olhar_error *err)
{
	if (parse_id(context->operands[0], id, err))
		return err->status;
	return cli_open_database(context, false, read_only, db, err);
}

/* Applies the KEY=VALUE operands from index first on to fields; each
 * that is no assignment of a known key goes to report, and the others
 * are still applied, so that every problem is told at once. */
static void apply_assignments(const struct cli_context *context, int first,
			      struct annotate_fields *fields,
			      struct problem_report *report)
{
	for (int i = first; i < context->operand_count; i++) {
		struct olhar_error local;
		if (annotate_assignment_apply(fields, context->operands[i], &local))
			report_message(report, local.message);
	}
}

/* Checks fields and sets them on observation; INVALID with the problems,
 * those already in report (the assignments') first. */
static int apply_fields(struct db *db, bool create_film,
			const struct annotate_fields *fields,
			struct db_observation *observation,
			struct problem_report *report, struct olhar_error *err)
{
	struct annotate_lookup *lookup = annotate_lookup_new(db, create_film);
	int status = annotate_fields_apply(lookup, fields, observation,
					   report_problem, report, err);
	annotate_lookup_free(lookup);
	if (status == OLHAR_INVALID || (status == OLHAR_OK && report->count > 0))
		return report_finish(report, err);
	strbuf_free(&report->last);
	return status;
}

/* The options of annotate add: each but --create-film sets a column. */
enum add_option {
	ADD_FILM = 1, ADD_START, ADD_END, ADD_EMOTION, ADD_CHARACTER,
	ADD_ANNOTATOR, ADD_ROLE, ADD_INTENSITY, ADD_NOTES, ADD_CREATE_FILM,
	ADD_FROM_OPENFACE,
};

static const struct cmd_option add_options[] = {
	{ "film", 0, "F", ADD_FILM, CMD_OPTION_REQUIRED },
	{ "start", 0, "TC", ADD_START, CMD_OPTION_REQUIRED },
	{ "end", 0, "TC", ADD_END, CMD_OPTION_REQUIRED },
	{ "emotion", 0, "E", ADD_EMOTION, CMD_OPTION_REQUIRED },
	{ "character", 0, "C", ADD_CHARACTER, 0 },
	{ "annotator", 0, "A", ADD_ANNOTATOR, 0 },
	{ "role", 0, "R", ADD_ROLE, 0 },
	{ "intensity", 0, "X", ADD_INTENSITY, 0 },
	{ "notes", 0, "TEXT", ADD_NOTES, 0 },
	{ "create-film", 0, NULL, ADD_CREATE_FILM, 0 },
	{ "from-openface", 0, "FILE.csv", ADD_FROM_OPENFACE, CMD_OPTION_INPUT },
	{ 0 },
};

/* The column each option of annotate add sets. */
static enum annotate_column add_option_column(int option)
{
	static const enum annotate_column columns[] = {
		ANNOTATE_COLUMN_FILM,	   ANNOTATE_COLUMN_START,
		ANNOTATE_COLUMN_END,	   ANNOTATE_COLUMN_EMOTION,
		ANNOTATE_COLUMN_CHARACTER, ANNOTATE_COLUMN_ANNOTATOR,
		ANNOTATE_COLUMN_ROLE,	   ANNOTATE_COLUMN_INTENSITY,
		ANNOTATE_COLUMN_NOTES,
	};
	return columns[option - ADD_FILM];
}

/* Reads annotate add's options and KEY=VALUE words into fields, the
 * words' problems into report. */
static void add_arguments(const struct cli_context *context,
			  struct annotate_fields *fields, bool *create_film,
			  struct problem_report *report)
{
	for (size_t i = 0; i < context->option_count; i++) {
		const struct cli_option_given *given = &context->options[i];
		if (given->code == ADD_CREATE_FILM)
			*create_film = true;
		else if (given->code == ADD_FROM_OPENFACE)
			continue;
		else
			fields->values[add_option_column(given->code)] = given->value;
	}
	apply_assignments(context, 0, fields, report);
}

/*
 * --from-openface: fills the keys fields does not give from what path
 * suggests for the observation's stretch (its timecodes read at the
 * film's fps, 24 for a film still to be created) and says so in the notes
 * (a new string in *notes, which fields then points to).
 */
static int openface_fill(struct db *db, const char *path,
			 struct annotate_fields *fields, char **notes,
			 struct olhar_error *err)
{
	double fps = 24;
	struct db_film film;
	struct olhar_error local;
	if (db_film_find(db, fields->values[ANNOTATE_COLUMN_FILM], &film,
			 &local) == OLHAR_OK) {
		fps = film.fps;
		db_film_free(&film);
	}
	const char *names[2] = { "--start", "--end" };
	const enum annotate_column columns[2] = { ANNOTATE_COLUMN_START,
						  ANNOTATE_COLUMN_END };
	int64_t times[2];
	for (int i = 0; i < 2; i++)
		if (annotate_timecode_parse(fields->values[columns[i]], fps, &times[i],
					    &local))
			return error_set(err, OLHAR_INVALID, "%s: %s", names[i],
					 local.message);
	struct annotate_openface_suggestion suggestion;
	if (annotate_openface_suggest(path, times[0], times[1], 0, &suggestion, err))
		return err->status;
	struct strbuf filled = {0};
	int count = annotate_openface_fill(&suggestion, fields, &filled);
	struct strbuf text = {0};
	const char *given = fields->values[ANNOTATE_COLUMN_NOTES];
	if (given && given[0])
		strbuf_printf(&text, "%s\n", given);
	strbuf_printf(&text, "from OpenFace (%s): %s", path,
		      count ? filled.data : "no key");
	*notes = strbuf_take(&text);
	fields->values[ANNOTATE_COLUMN_NOTES] = *notes;
	strbuf_free(&filled);
	annotate_openface_suggestion_free(&suggestion);
	return OLHAR_OK;
}

/* olhar annotate add: checks the fields, inserts, prints the id. */
static int annotate_add_exec(struct cli_context *context,
			     struct olhar_error *err)
{
	struct annotate_fields fields = { { NULL }, false };
	bool create_film = false;
	struct problem_report report = { 0, { 0 } };
	add_arguments(context, &fields, &create_film, &report);
	struct db *db;
	if (cli_open_database(context, false, false, &db, err)) {
		strbuf_free(&report.last);
		return err->status;
	}
	const char *openface = cli_option_value(context, ADD_FROM_OPENFACE);
	char *notes = NULL;
	if (openface && openface_fill(db, openface, &fields, &notes, err)) {
		strbuf_free(&report.last);
		db_close(db);
		return err->status;
	}
	struct db_observation observation;
	annotate_observation_init(&observation);
	int status = apply_fields(db, create_film, &fields, &observation, &report,
				  err);
	if (status == OLHAR_OK)
		status = db_observation_insert(db, &observation, create_film, err);
	if (status == OLHAR_OK)
		printf("%lld\n", (long long)observation.id);
	db_observation_free(&observation);
	db_close(db);
	free(notes);
	return status;
}

/* The vocabulary, for the help of add and edit. */
#define KEYS_HELP                                                              \
	"Keys (KEY=VALUE; the first value is neutral, and empty or absent means\n" \
	"neutral; a key without .l/.r sets both sides, as brows.inner=up):\n"     \
	"  brows.inner.l/.r brows.medial.l/.r brows.outer.l/.r  center up down\n" \
	"  lids.upper.l/.r lids.lower.l/.r       default raised lowered\n"        \
	"  blink.rate                            default fast slow\n"             \
	"  eyes.moisture                         default dry wet tears\n"         \
	"  eyes.pupil                            default dilated narrowed\n"      \
	"  eyes.magnitude                        default large small none\n"      \
	"  eyes.direction                        default left up-left up "        \
	"up-right\n"                                                              \
	"                                        right down-right down "          \
	"down-left\n"                                                             \
	"                                        partner (at the interlocutor)\n" \
	"  eyes.frequency                        default fast slow fixation\n"    \
	"  head.pitch                            default up down\n"               \
	"  head.yaw  head.roll                   default left right\n"            \
	"  role                                  unknown talking listening "      \
	"silent\n"                                                                \
	"  intensity                             empty, or a number in [0, 1]\n"  \
	"  notes                                 free text\n"                     \
	"Left and right are the character's own.\n"

const struct cmd_entry cmd_annotate_add_entry = {
	.group = "annotate",
	.name = "add",
	.operands = "[KEY=VALUE ...]",
	.minimum_operands = 0,
	.maximum_operands = -1,
	.options = add_options,
	.summary = "log one observation of a scene; prints its id",
	.help =
		"  --film F          the film (it must exist, see 'olhar film add',\n"
		"                    unless --create-film adds it at 24 fps)\n"
		"  --start, --end TC the scene's timecodes: HH:MM:SS, HH:MM:SS.mmm,\n"
		"                    MM:SS(.mmm) or HH:MM:SS:FF (frames at the film's fps)\n"
		"  --emotion E       the character's affective state, by name or alias\n"
		"                    (see 'olhar emotion list'; Vergonha is shame)\n"
		"  --character C     who is observed\n"
		"  --annotator A     who observes\n"
		"  --role R, --intensity X, --notes TEXT: as the keys below\n"
		"  --from-openface FILE.csv\n"
		"                    fill every key not given here from what this\n"
		"                    OpenFace analysis of the film suggests for the\n"
		"                    scene (see 'olhar annotate suggest'); the notes\n"
		"                    say which keys came from it\n\n"
	KEYS_HELP
		"\nExample:\n"
		"  olhar annotate add --film 'Ice Age' --start 00:13:05 --end 00:13:06 \\\n"
		"      --emotion Arrogância --character Manny eyes.direction=up-left \\\n"
		"      brows.inner=down\n",
	.exec = annotate_add_exec,
};

/* Applies the assignments to observation id and stores the result. */
static int edit_observation(struct db *db, int64_t id,
			    const struct annotate_fields *fields,
			    struct problem_report *report, struct olhar_error *err)
{
	struct db_observation before, after;
	if (db_observation_get(db, id, &before, err)) {
		strbuf_free(&report->last);
		return err->status;
	}
	int status = db_observation_get(db, id, &after, err);
	if (status == OLHAR_OK && before.deleted)
		status = error_set(err, OLHAR_INVALID,
				   "observation %lld is deleted; restore it "
				   "first with 'olhar annotate restore %lld'",
				   (long long)id, (long long)id);
	if (status == OLHAR_OK)
		status = apply_fields(db, false, fields, &after, report, err);
	else
		strbuf_free(&report->last);
	bool changed = false;
	if (status == OLHAR_OK)
		status = db_observation_update(db, &after, &changed, err);
	if (status == OLHAR_OK && changed)
		cli_notice_printf("observation %lld changed (see 'olhar annotate "
				  "history %lld')",
				  (long long)id, (long long)id);
	else if (status == OLHAR_OK)
		cli_notice_printf("observation %lld unchanged", (long long)id);
	db_observation_free(&after);
	db_observation_free(&before);
	return status;
}

/* olhar annotate edit: applies KEY=VALUE words to one observation. */
static int annotate_edit_exec(struct cli_context *context,
			      struct olhar_error *err)
{
	int64_t id = 0;
	struct annotate_fields fields = { { NULL }, false };
	if (parse_id(context->operands[0], &id, err))
		return err->status;
	struct problem_report report = { 0, { 0 } };
	apply_assignments(context, 1, &fields, &report);
	struct db *db;
	if (cli_open_database(context, false, false, &db, err)) {
		strbuf_free(&report.last);
		return err->status;
	}
	int status = edit_observation(db, id, &fields, &report, err);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_annotate_edit_entry = {
	.group = "annotate",
	.name = "edit",
	.operands = "ID KEY=VALUE ...",
	.minimum_operands = 2,
	.maximum_operands = -1,
	.summary = "change fields of an observation, keeping the old version",
	.help =
		"Sets each KEY to VALUE in observation ID. Besides the keys below, KEY\n"
		"may be film, character, start, end, annotator or emotion. The version\n"
		"before the change is kept (see 'olhar annotate history ID').\n\n"
	KEYS_HELP
		"\nExample:\n"
		"  olhar annotate edit 12 emotion=shame eyes.direction=down notes='...'\n",
	.exec = annotate_edit_exec,
};

/* Soft-deletes or restores the observation of the single operand. */
static int set_deleted(struct cli_context *context, bool deleted,
		       struct olhar_error *err)
{
	int64_t id = 0;
	struct db *db;
	if (id_and_database(context, false, &id, &db, err))
		return err->status;
	int status = db_observation_set_deleted(db, id, deleted, err);
	db_close(db);
	if (status == OLHAR_OK && deleted)
		cli_notice_printf("observation %lld deleted (bring it back with "
				  "'olhar annotate restore %lld')",
				  (long long)id, (long long)id);
	else if (status == OLHAR_OK)
		cli_notice_printf("observation %lld restored", (long long)id);
	return status;
}

/* olhar annotate rm: soft-deletes one observation. */
static int annotate_rm_exec(struct cli_context *context, struct olhar_error *err)
{
	return set_deleted(context, true, err);
}

const struct cmd_entry cmd_annotate_rm_entry = {
	.group = "annotate",
	.name = "rm",
	.operands = "ID",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.summary = "delete an observation (it is kept, and can be restored)",
	.help =
		"Marks observation ID deleted: lists, exports and the compiler leave it\n"
		"out, but it stays in the database with its history, and 'olhar\n"
		"annotate restore ID' brings it back.\n",
	.exec = annotate_rm_exec,
};

/* olhar annotate restore: undoes annotate rm. */
static int annotate_restore_exec(struct cli_context *context,
				 struct olhar_error *err)
{
	return set_deleted(context, false, err);
}

const struct cmd_entry cmd_annotate_restore_entry = {
	.group = "annotate",
	.name = "restore",
	.operands = "ID",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.summary = "bring a deleted observation back",
	.help =
		"Undoes 'olhar annotate rm ID'; the history records both.\n",
	.exec = annotate_restore_exec,
};

/* olhar annotate history: every version of one observation. */
static int annotate_history_exec(struct cli_context *context,
				 struct olhar_error *err)
{
	int64_t id = 0;
	struct db *db;
	if (id_and_database(context, true, &id, &db, err))
		return err->status;
	int status = annotate_history(db, id, stdout, err);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_annotate_history_entry = {
	.group = "annotate",
	.name = "history",
	.operands = "ID",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.summary = "show every change made to an observation",
	.help =
		"Prints when observation ID was created and with which values, then each\n"
		"later change (update, delete, restore) with its time and the fields it\n"
		"changed, as 'key: old -> new'.\n",
	.exec = annotate_history_exec,
};

/* olhar annotate show: every field of one observation. */
static int annotate_show_exec(struct cli_context *context,
			      struct olhar_error *err)
{
	int64_t id = 0;
	struct db *db;
	if (id_and_database(context, true, &id, &db, err))
		return err->status;
	struct db_observation observation;
	int status = db_observation_get(db, id, &observation, err);
	if (status == OLHAR_OK) {
		annotate_show(&observation, stdout);
		db_observation_free(&observation);
	}
	db_close(db);
	return status;
}

const struct cmd_entry cmd_annotate_show_entry = {
	.group = "annotate",
	.name = "show",
	.operands = "ID",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.summary = "show every field of one observation",
	.help =
		"Prints one 'name: value' line per field of observation ID, deleted or\n"
		"not: its uuid, film, character, timecodes (with frame numbers), the\n"
		"annotator, the emotion, every key, the notes as written, and when it\n"
		"was created and last changed.\n",
	.exec = annotate_show_exec,
};

/* The options of annotate list. */
enum list_option {
	LIST_FILM = 1, LIST_EMOTION, LIST_ANNOTATOR, LIST_FORMAT,
	LIST_INCLUDE_DELETED, LIST_CHARACTER,
};

static const struct cmd_option list_options[] = {
	{ "film", 0, "F", LIST_FILM, 0 },
	{ "emotion", 0, "E", LIST_EMOTION, 0 },
	{ "annotator", 0, "A", LIST_ANNOTATOR, 0 },
	{ "character", 0, "C", LIST_CHARACTER, 0 },
	{ "format", 0, "table|csv|json", LIST_FORMAT, 0 },
	{ "include-deleted", 0, NULL, LIST_INCLUDE_DELETED, 0 },
	{ 0 },
};

/* What annotate list's options ask for. */
struct list_request {
	struct db_observation_filter filter;
	bool table;
	enum annotate_format format;
};

/* Reads annotate list's options. */
static int list_arguments(const struct cli_context *context,
			  struct list_request *list, struct olhar_error *err)
{
	list->filter.film = cli_option_value(context, LIST_FILM);
	list->filter.emotion = cli_option_value(context, LIST_EMOTION);
	list->filter.annotator = cli_option_value(context, LIST_ANNOTATOR);
	list->filter.character = cli_option_value(context, LIST_CHARACTER);
	list->filter.include_deleted =
		cli_option_value(context, LIST_INCLUDE_DELETED) != NULL;
	const char *format = cli_option_value(context, LIST_FORMAT);
	if (format == NULL || strcmp(format, "table") == 0)
		return OLHAR_OK;
	if (annotate_format_parse("--format", format, &list->format, err) ==
	    OLHAR_OK) {
		list->table = false;
		return OLHAR_OK;
	}
	char shown[QUOTED_SIZE];
	return error_set(err, OLHAR_USAGE,
			 "--format: unknown format %s; allowed: table, csv, json",
			 text_quoted(format, shown));
}

/* Checks the film, annotator, character and emotion of a filter, so an error names
 * the option; the emotion becomes its canonical name (*canonical, caller
 * frees). */
static int check_filter(struct db *db, struct db_observation_filter *filter,
			char **canonical, struct olhar_error *err)
{
	struct olhar_error local;
	int64_t film_id = 0;
	if (filter->film) {
		struct db_film film;
		if (cli_film_option(db, filter->film, &film, err))
			return err->status;
		film_id = film.id;
		db_film_free(&film);
	}
	if (filter->character) {
		int64_t id;
		int status = db_character_find(db, film_id, filter->character, &id,
					       &local);
		if (status)
			return error_set(err, status, "--character: %s",
					 local.message);
	}
	if (filter->annotator && cli_annotator_option(db, filter->annotator, err))
		return err->status;
	if (filter->emotion) {
		int status = db_emotion_resolve(db, filter->emotion, canonical,
						&local);
		if (status)
			return error_set(err, status, "--emotion: %s",
					 local.message);
		filter->emotion = *canonical;
	}
	return OLHAR_OK;
}

/* olhar annotate list: the filtered observations as a table, CSV or
 * JSON. */
static int annotate_list_exec(struct cli_context *context,
			      struct olhar_error *err)
{
	struct list_request list = { { 0 }, true, ANNOTATE_FORMAT_CSV };
	if (list_arguments(context, &list, err))
		return err->status;
	struct db *db;
	if (cli_open_database(context, false, true, &db, err))
		return err->status;
	char *canonical = NULL;
	int status = check_filter(db, &list.filter, &canonical, err);
	if (status == OLHAR_OK && list.table)
		status = annotate_list_table(db, &list.filter, stdout, err);
	else if (status == OLHAR_OK)
		status = annotate_export(db, &list.filter, list.format, stdout, err);
	free(canonical);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_annotate_list_entry = {
	.group = "annotate",
	.name = "list",
	.maximum_operands = 0,
	.options = list_options,
	.summary = "list observations, by film and start",
	.help =
		"  --film F            only the observations of film F\n"
		"  --emotion E         only those of affective state E (a name or alias)\n"
		"  --annotator A       only those logged by A (in any case, without\n"
		"                      accents)\n"
		"  --character C       only those of character C (of every film, or of\n"
		"                      --film's)\n"
		"  --format FORMAT     table (the default: id, film, times, character,\n"
		"                      annotator, emotion and the non-neutral values),\n"
		"                      or csv or json with every column, as 'olhar\n"
		"                      annotate export' writes them\n"
		"  --include-deleted   list deleted observations too\n",
	.exec = annotate_list_exec,
};
