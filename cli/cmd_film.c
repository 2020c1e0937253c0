/*
 * olhar film add | list | edit | rm | history | alias | aliases | merge:
 * the films observations are taken from. Titles match in any case and without accents, and are
 * unique so; edits and removals are kept in the film's history. A film
 * may name the video file it is in (--media).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "annotate/annotate.h"
#include "cli/cli.h"
#include "db/db.h"

/* The values of film add's and film edit's options, and film add's
 * TITLE; the strings are the struct's own (film_options_free). */
struct film_options {
	char *title;  /* TITLE or --title, trimmed; NULL: not given */
	bool year_given, studio_given;
	int year;
	char *studio; /* --studio trimmed; NULL: not given */
	const char *style;
	double fps;
	bool media_given;
	char *media; /* --media made absolute (a new string); NULL: not given
		      * or, in film edit, '' (not known) */
};

/* Frees what film_options_read made. */
static void film_options_free(struct film_options *film)
{
	free(film->title);
	free(film->studio);
	free(film->media);
}

/* Reads --year: a whole number, or "" for unknown (edit only). */
static int parse_year(const char *text, bool empty_allowed, int *year,
		      struct olhar_error *err)
{
	if (empty_allowed && text[0] == '\0') {
		*year = 0;
		return OLHAR_OK;
	}
	long value;
	if (cli_parse_long("--year", text, -100000, 100000, &value, err))
		return err->status;
	*year = (int)value;
	return OLHAR_OK;
}

/* The options of film add and film edit (which also takes --title). */
enum film_option { OPTION_TITLE = 1, OPTION_YEAR, OPTION_STUDIO, OPTION_STYLE,
		   OPTION_FPS, OPTION_MEDIA };

static const struct cmd_option film_add_options[] = {
	{ "year", 0, "Y", OPTION_YEAR, 0 },
	{ "studio", 0, "S", OPTION_STUDIO, 0 },
	{ "style", 0, "S", OPTION_STYLE, 0 },
	{ "fps", 0, "F", OPTION_FPS, 0 },
	{ "media", 0, "PATH", OPTION_MEDIA, 0 },
	{ 0 },
};

static const struct cmd_option film_edit_options[] = {
	{ "title", 0, "T", OPTION_TITLE, 0 },
	{ "year", 0, "Y", OPTION_YEAR, 0 },
	{ "studio", 0, "S", OPTION_STUDIO, 0 },
	{ "style", 0, "S", OPTION_STYLE, 0 },
	{ "fps", 0, "F", OPTION_FPS, 0 },
	{ "media", 0, "PATH", OPTION_MEDIA, 0 },
	{ 0 },
};

/* A title as written, trimmed (a new string); NULL with err set when it
 * is empty, not UTF-8 or holds a control character (which every command
 * that names the film would then refuse). */
static char *title_trimmed(const char *written, const char *what,
			   struct olhar_error *err)
{
	char *title = text_trimmed(written, strlen(written));
	if (title[0] == '\0' || !utf8_valid(title, strlen(title))) {
		error_set(err, OLHAR_INVALID, "%s: a film needs a title in UTF-8 text",
			  what);
		free(title);
		return NULL;
	}
	if (text_has_control(title)) {
		char shown[QUOTED_SIZE];
		error_set(err, OLHAR_INVALID, "%s: %s contains a control character; a "
			  "title is one line of text", what, text_quoted(title, shown));
		free(title);
		return NULL;
	}
	return title;
}

/* Reads the options of film add (editing false) and its TITLE, or of film
 * edit (true, where --year '' and --media '' make the year and the media
 * file unknown), the title checked last; the caller frees film with
 * film_options_free, on failure too. */
static int film_options_read(const struct cli_context *context, bool editing,
			     struct film_options *film, struct olhar_error *err)
{
	const char *studio = cli_option_value(context, OPTION_STUDIO);
	film->studio = studio ? text_trimmed(studio, strlen(studio)) : NULL;
	film->studio_given = studio != NULL;
	const char *media = cli_option_value(context, OPTION_MEDIA);
	film->media_given = media != NULL;
	if (media && !(editing && media[0] == '\0') &&
	    annotate_media_parse("--media", media, &film->media, err))
		return err->status;
	const char *year = cli_option_value(context, OPTION_YEAR);
	if (year) {
		if (parse_year(year, editing, &film->year, err))
			return err->status;
		film->year_given = true;
	}
	film->style = cli_option_value(context, OPTION_STYLE);
	const char *fps = cli_option_value(context, OPTION_FPS);
	if (fps) {
		if (cli_parse_double("--fps", fps, &film->fps, err))
			return err->status;
		if (film->fps <= 0)
			return error_set(err, OLHAR_INVALID,
					 "--fps: %s is out of range; allowed: "
					 "more than 0 and at most 1000",
					 fps);
	}
	const char *title = editing ? cli_option_value(context, OPTION_TITLE)
				    : context->operands[0];
	if (title &&
	    (film->title = title_trimmed(title, editing ? "--title" : "TITLE",
					 err)) == NULL)
		return err->status;
	return OLHAR_OK;
}

/* olhar film add: adds the film and prints its id. */
static int film_add_exec(struct cli_context *context, struct olhar_error *err)
{
	struct film_options options = { 0 };
	if (film_options_read(context, false, &options, err)) {
		film_options_free(&options);
		return err->status;
	}
	struct db_film film = { 0 };
	film.title = options.title;
	film.year = options.year;
	film.studio = options.studio && options.studio[0] ? options.studio : NULL;
	film.style = (char *)options.style;
	film.fps = options.fps;
	film.media = options.media;
	struct db *db = NULL;
	int status = cli_open_database(context, false, false, &db, err);
	int64_t id = 0;
	if (status == OLHAR_OK)
		status = db_film_add(db, &film, &id, err);
	if (status == OLHAR_OK)
		printf("%lld\n", (long long)id);
	if (db)
		db_close(db);
	film_options_free(&options);
	return status;
}

const struct cmd_entry cmd_film_add_entry = {
	.group = "film",
	.name = "add",
	.operands = "TITLE",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.options = film_add_options,
	.summary = "add a film that observations are taken from; prints its id",
	.help =
		"TITLE is the film's title as observations name it. Titles are matched\n"
		"in any case and without accents, so a title that differs from another\n"
		"only so ('up' beside 'Up') is refused, naming the film it matches.\n\n"
		"  --year Y      the year it came out (1850 to 2200)\n"
		"  --studio S    who made it\n"
		"  --style S     its film language: cartoon-human, realistic-human,\n"
		"                cartoon-nonhuman, anime or other (the default)\n"
		"  --fps F       its frame rate, for HH:MM:SS:FF timecodes and exported\n"
		"                frame numbers (default 24; 23,976 is 23.976)\n"
		"  --media PATH  its video file (kept as an absolute path; a URL as\n"
		"                written), which ELAN documents of it name (see 'olhar\n"
		"                annotate export --format eaf')\n\n"
		"Example:\n"
		"  olhar film add 'The Incredibles' --year 2004 --studio Pixar \\\n"
		"      --style cartoon-human\n",
	.exec = film_add_exec,
};

/* The columns of film list. */
static const struct annotate_record_column film_columns[] = {
	{ "id", "ID", true },	     { "title", "TITLE", false },
	{ "year", "YEAR", true },    { "studio", "STUDIO", false },
	{ "style", "STYLE", false }, { "fps", "FPS", true },
	{ "media", "MEDIA", false },
};
#define FILM_COLUMN_COUNT (sizeof film_columns / sizeof film_columns[0])

/* What film list's visitor needs. */
struct film_list {
	struct db *db;
	struct annotate_records *records;
	struct olhar_error *err;
};

/* db_film_each visitor: adds one film, with its media file, to the list. */
static int film_list_one(const struct db_film *film, void *data)
{
	struct film_list *list = data;
	char *media = NULL;
	if (db_film_media(list->db, film->id, &media, list->err))
		return list->err->status;
	char id[32], year[16], fps[NUMBER_TEXT_SIZE];
	snprintf(id, sizeof id, "%lld", (long long)film->id);
	snprintf(year, sizeof year, "%d", film->year);
	number_format_shortest(film->fps, fps);
	const char *cells[FILM_COLUMN_COUNT] = {
		id, film->title, film->year ? year : NULL,
		film->studio && film->studio[0] ? film->studio : NULL, film->style,
		fps, media,
	};
	annotate_records_add(list->records, cells);
	free(media);
	return OLHAR_OK;
}

/* The option of film list. */
enum { LIST_FORMAT = 1 };
static const struct cmd_option film_list_options[] = {
	{ "format", 0, "table|csv|json", LIST_FORMAT, 0 },
	{ 0 },
};

/* cli_list_records gatherer: adds every film in use to rows. */
static int film_list_gather(const struct cli_context *context, struct db *db,
			    struct annotate_records *rows, struct olhar_error *err)
{
	(void)context;
	struct film_list list = { db, rows, err };
	return db_film_each(db, film_list_one, &list, err);
}

/* olhar film list: the films in use, as a table, CSV or JSON. */
static int film_list_exec(struct cli_context *context, struct olhar_error *err)
{
	return cli_list_records(context, LIST_FORMAT, FILM_COLUMN_COUNT,
				film_columns, film_list_gather, err);
}

const struct cmd_entry cmd_film_list_entry = {
	.group = "film",
	.name = "list",
	.maximum_operands = 0,
	.options = film_list_options,
	.summary = "list the films, by title",
	.help =
		"Prints the films in use (not removed): id, title, year, studio, film\n"
		"style, frame rate and media file.\n\n"
		"  --format F    table (the default), csv or json; an unknown year,\n"
		"                studio or media file is '-' in the table, empty in CSV,\n"
		"                null in JSON\n",
	.exec = film_list_exec,
};

/* True when text is a whole number: digits only. */
static bool all_digits(const char *text)
{
	if (text[0] == '\0')
		return false;
	for (const char *p = text; *p; p++)
		if (*p < '0' || *p > '9')
			return false;
	return true;
}

/* Finds the film an operand names: a film in use with that title (in any
 * case, without accents), else, for a number, the film with that id
 * (removed ones too when any is true). */
static int film_operand(struct db *db, const char *operand, bool any,
			struct db_film *film, struct olhar_error *err)
{
	struct olhar_error by_title;
	error_clear(&by_title);
	int status = db_film_find(db, operand, film, &by_title);
	if (status != OLHAR_INVALID || !all_digits(operand)) {
		if (status != OLHAR_OK)
			*err = by_title;
		return status;
	}
	long long id = strtoll(operand, NULL, 10);
	struct olhar_error by_id;
	error_clear(&by_id);
	status = db_film_get(db, id, film, &by_id);
	if (status == OLHAR_OK && !any && (film->deleted || film->merged_into)) {
		char shown[QUOTED_SIZE];
		status = error_set(err, OLHAR_INVALID,
				   "film %lld, %s, was %s (see 'olhar film history "
				   "%lld')",
				   id, text_quoted(film->title, shown),
				   film->deleted ? "removed" : "merged into another",
				   id);
		db_film_free(film);
		return status;
	}
	if (status != OLHAR_OK)
		*err = status == OLHAR_INVALID ? by_title : by_id;
	return status;
}

/* olhar film edit: changes a film's title, year, studio, style or fps. */
static int film_edit_exec(struct cli_context *context, struct olhar_error *err)
{
	struct film_options options = { 0 };
	int status = film_options_read(context, true, &options, err);
	if (status == OLHAR_OK && !options.title && !options.year_given &&
	    !options.studio_given && !options.style && options.fps == 0 &&
	    !options.media_given)
		status = cli_usage_error(context, err,
					 "nothing to change: give --title, --year, "
					 "--studio, --style, --fps or --media");
	if (status != OLHAR_OK) {
		film_options_free(&options);
		return status;
	}
	struct db *db = NULL;
	struct db_film film = { 0 };
	status = cli_open_database(context, false, false, &db, err);
	if (status == OLHAR_OK)
		status = film_operand(db, context->operands[0], false, &film, err);
	bool changed = false;
	if (status == OLHAR_OK) {
		struct db_film_change change = { 0 };
		change.title = options.title;
		change.set_year = options.year_given;
		change.year = options.year;
		change.set_studio = options.studio_given;
		change.studio = options.studio;
		change.style = options.style;
		change.fps = options.fps;
		change.set_media = options.media_given;
		change.media = options.media;
		status = db_film_edit(db, film.id, &change, &changed, err);
	}
	char shown[QUOTED_SIZE];
	if (status == OLHAR_OK)
		cli_notice_printf(changed ? "film %lld (%s) changed (see 'olhar film "
					    "history %lld')"
					  : "film %lld (%s) unchanged",
			(long long)film.id, text_quoted(film.title, shown),
			(long long)film.id);
	db_film_free(&film);
	if (db)
		db_close(db);
	film_options_free(&options);
	return status;
}

const struct cmd_entry cmd_film_edit_entry = {
	.group = "film",
	.name = "edit",
	.operands = "FILM",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.options = film_edit_options,
	.summary = "change a film's title, year, studio, style, frame rate or "
		   "media file",
	.help =
		"FILM is the film's title (in any case, without accents) or its id.\n"
		"The version before the change is kept (see 'olhar film history FILM').\n"
		"A new title must not match another film's; --year '', --studio '' and\n"
		"--media '' make them unknown. Times are stored in milliseconds, so a\n"
		"new --fps changes the frame numbers exports give, not the times.\n\n"
		"  --title T     the new title\n"
		"  --year Y      the year it came out (1850 to 2200), or ''\n"
		"  --studio S    who made it, or ''\n"
		"  --style S     cartoon-human, realistic-human, cartoon-nonhuman, anime\n"
		"                or other\n"
		"  --fps F       its frame rate (more than 0, at most 1000)\n"
		"  --media PATH  its video file (kept as an absolute path; a URL as\n"
		"                written), or ''\n",
	.exec = film_edit_exec,
};

/* olhar film rm: removes a film that no observation is of. */
static int film_rm_exec(struct cli_context *context, struct olhar_error *err)
{
	struct db *db = NULL;
	struct db_film film = { 0 };
	int status = cli_open_database(context, false, false, &db, err);
	if (status == OLHAR_OK)
		status = film_operand(db, context->operands[0], false, &film, err);
	if (status == OLHAR_OK)
		status = db_film_remove(db, film.id, err);
	char shown[QUOTED_SIZE];
	if (status == OLHAR_OK)
		cli_notice_printf("film %lld (%s) removed (its history: "
				  "'olhar film history %lld')",
			(long long)film.id, text_quoted(film.title, shown),
			(long long)film.id);
	db_film_free(&film);
	if (db)
		db_close(db);
	return status;
}

const struct cmd_entry cmd_film_rm_entry = {
	.group = "film",
	.name = "rm",
	.operands = "FILM",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.summary = "remove a film that no observation is of",
	.help =
		"FILM is the film's title (in any case, without accents) or its id. The\n"
		"film leaves 'film list' and lookups, and its title may be used again;\n"
		"it stays in the database with its history ('olhar film history ID'),\n"
		"so earlier versions of observations still name it. A film that any\n"
		"observation is of, live or deleted, is not removed: give those\n"
		"observations another film first ('olhar annotate edit ID film=...').\n",
	.exec = film_rm_exec,
};

/* The versions of a film, oldest first. */
struct film_versions {
	size_t count, capacity;
	struct db_film *versions;
	char **changes, **times;
};

/* db_film_history visitor: keeps one version. */
static int film_version_keep(const struct db_film *version, const char *change,
			     const char *at, void *data)
{
	struct film_versions *list = data;
	if (list->count == list->capacity) {
		list->capacity = list->capacity ? list->capacity * 2 : 8;
		list->versions = xrealloc(list->versions,
					  list->capacity * sizeof *list->versions);
		list->changes = xrealloc(list->changes,
					 list->capacity * sizeof *list->changes);
		list->times = xrealloc(list->times, list->capacity * sizeof *list->times);
	}
	struct db_film *copy = &list->versions[list->count];
	*copy = *version;
	copy->title = xstrdup(version->title);
	copy->studio = version->studio ? xstrdup(version->studio) : NULL;
	copy->style = xstrdup(version->style);
	copy->media = version->media ? xstrdup(version->media) : NULL;
	list->changes[list->count] = xstrdup(change ? change : "update");
	list->times[list->count] = xstrdup(at ? at : "");
	list->count++;
	return OLHAR_OK;
}

/* Writes "  name: before -> after" when the two differ. */
static void film_field_change(const char *name, const char *before,
			      const char *after)
{
	if (strcmp(before, after) == 0)
		return;
	printf("  %s: ", name);
	printable_write(stdout, before[0] ? before : "(unknown)");
	fputs(" -> ", stdout);
	printable_write(stdout, after[0] ? after : "(unknown)");
	putchar('\n');
}

/* The text of a film's fields, for comparing versions. */
struct film_texts {
	char year[16], fps[NUMBER_TEXT_SIZE];
	const char *title, *studio, *style, *media;
};

static void film_texts_fill(const struct db_film *film, struct film_texts *texts)
{
	texts->title = film->title;
	texts->studio = film->studio ? film->studio : "";
	texts->style = film->style;
	texts->media = film->media ? film->media : "";
	if (film->year)
		snprintf(texts->year, sizeof texts->year, "%d", film->year);
	else
		texts->year[0] = '\0';
	number_format_shortest(film->fps, texts->fps);
}

/* Writes what changed from version before to after. */
static void film_changes(const struct db_film *before, const struct db_film *after)
{
	struct film_texts a, b;
	film_texts_fill(before, &a);
	film_texts_fill(after, &b);
	film_field_change("title", a.title, b.title);
	film_field_change("year", a.year, b.year);
	film_field_change("studio", a.studio, b.studio);
	film_field_change("style", a.style, b.style);
	film_field_change("fps", a.fps, b.fps);
	film_field_change("media", a.media, b.media);
}

/* Writes the "now:" line of a film's history: removed, in use, or the
 * film it was merged into, and where that one went in turn (along later
 * merges, as a title finds it). */
static int film_now_write(struct db *db, const struct db_film *film,
			  struct olhar_error *err)
{
	if (!film->merged_into) {
		printf("now: %s\n", film->deleted ? "removed" : "in use");
		return OLHAR_OK;
	}
	char title[QUOTED_SIZE];
	int64_t next = film->merged_into;
	for (int hop = 0; next != 0 && hop < 64; hop++) {
		struct db_film into;
		if (db_film_get(db, next, &into, err)) {
			putchar('\n');  /* the line so far ends; the error follows */
			return err->status;
		}
		printf(hop == 0 ? "now: merged into film %lld (%s)"
				: ", itself merged into film %lld (%s)",
		       (long long)into.id, text_quoted(into.title, title));
		if (!into.merged_into && into.deleted)
			printf(", since removed");
		next = into.merged_into;
		db_film_free(&into);
	}
	putchar('\n');
	return OLHAR_OK;
}

/* olhar film history: every version of a film. */
static int film_history_exec(struct cli_context *context, struct olhar_error *err)
{
	struct db *db = NULL;
	struct db_film film = { 0 };
	int status = cli_open_database(context, false, true, &db, err);
	if (status == OLHAR_OK)
		status = film_operand(db, context->operands[0], true, &film, err);
	if (status == OLHAR_OK)
		status = db_film_media(db, film.id, &film.media, err);
	struct film_versions list = { 0 };
	if (status == OLHAR_OK)
		status = db_film_history(db, film.id, film_version_keep, &list, err);
	if (status == OLHAR_OK) {
		printf("film %lld\n", (long long)film.id);
		const struct db_film *first = list.count ? &list.versions[0] : &film;
		struct film_texts texts;
		film_texts_fill(first, &texts);
		printf("first:\n  title: ");
		printable_write(stdout, texts.title);
		printf("\n  year: %s\n  studio: ", texts.year[0] ? texts.year : "(unknown)");
		printable_write(stdout, texts.studio[0] ? texts.studio : "(unknown)");
		printf("\n  style: %s\n  fps: %s\n  media: ", texts.style, texts.fps);
		printable_write(stdout, texts.media[0] ? texts.media : "(unknown)");
		putchar('\n');
		for (size_t i = 0; i < list.count; i++) {
			printf("%s %s\n", list.times[i], list.changes[i]);
			film_changes(&list.versions[i],
				     i + 1 < list.count ? &list.versions[i + 1] : &film);
		}
		status = film_now_write(db, &film, err);
	}
	for (size_t i = 0; i < list.count; i++) {
		db_film_free(&list.versions[i]);
		free(list.changes[i]);
		free(list.times[i]);
	}
	free(list.versions);
	free(list.changes);
	free(list.times);
	db_film_free(&film);
	if (db)
		db_close(db);
	return status;
}

const struct cmd_entry cmd_film_history_entry = {
	.group = "film",
	.name = "history",
	.operands = "FILM",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.summary = "show every change made to a film",
	.help =
		"FILM is the film's title (in any case, without accents) or its id, of\n"
		"a removed film too. Prints the film's first values, then each change\n"
		"(update, delete, merge) with its time and the fields it changed, as\n"
		"'field: old -> new', then whether the film is in use now.\n",
	.exec = film_history_exec,
};

/* olhar film alias: another title that names a film. */
static int film_alias_exec(struct cli_context *context, struct olhar_error *err)
{
	struct db *db;
	if (cli_open_database(context, false, false, &db, err))
		return err->status;
	struct db_film film;
	int status = db_film_alias_add(db, context->operands[0],
				       context->operands[1], &film, err);
	db_close(db);
	if (status == OLHAR_OK) {
		char alias[QUOTED_SIZE], title[QUOTED_SIZE];
		char *trimmed = text_trimmed(context->operands[0],
					     strlen(context->operands[0]));
		cli_notice_printf("%s now names film %lld (%s)",
				  text_quoted(trimmed, alias), (long long)film.id,
				  text_quoted(film.title, title));
		free(trimmed);
		db_film_free(&film);
	}
	return status;
}

const struct cmd_entry cmd_film_alias_entry = {
	.group = "film",
	.name = "alias",
	.operands = "ALIAS TITLE",
	.minimum_operands = 2,
	.maximum_operands = 2,
	.summary = "let ALIAS name the film TITLE too",
	.help =
		"Imports, --film and FILM operands may then write ALIAS (a translated\n"
		"title, say) for the film, in any case and without accents. TITLE may\n"
		"itself be an alias or an id. An alias that is already a film's title\n"
		"or alias is refused; to join two films, use 'olhar film merge'.\n\n"
		"Example:\n"
		"  olhar film alias \"Divertida Mente\" \"Inside Out\"\n",
	.exec = film_alias_exec,
};

/* The two passes of film aliases. */
struct alias_list {
	struct annotate_table table;
	bool printing;
};

/* db_film_alias_each visitor: measures or prints one alias. */
static int alias_row(const char *alias, const struct db_film *film, void *data)
{
	struct alias_list *list = data;
	char id[24];
	snprintf(id, sizeof id, "%lld", (long long)film->id);
	const char *cells[] = { alias, id, film->title };
	if (list->printing)
		annotate_table_print_row(&list->table, cells, stdout);
	else
		annotate_table_measure(&list->table, cells);
	return OLHAR_OK;
}

/* olhar film aliases: the other titles of the films, or of one. */
static int film_aliases_exec(struct cli_context *context, struct olhar_error *err)
{
	struct db *db = NULL;
	struct db_film film = { 0 };
	int status = cli_open_database(context, false, true, &db, err);
	if (status == OLHAR_OK && context->operand_count == 1)
		status = film_operand(db, context->operands[0], false, &film, err);
	static const char *const headers[] = { "ALIAS", "ID", "FILM" };
	struct alias_list list = { { 0 }, false };
	annotate_table_init(&list.table, 3, headers);
	if (status == OLHAR_OK)
		status = db_film_alias_each(db, film.id, alias_row, &list, err);
	if (status == OLHAR_OK) {
		annotate_table_print_header(&list.table, stdout);
		list.printing = true;
		status = db_film_alias_each(db, film.id, alias_row, &list, err);
	}
	annotate_table_free(&list.table);
	db_film_free(&film);
	if (db)
		db_close(db);
	return status;
}

const struct cmd_entry cmd_film_aliases_entry = {
	.group = "film",
	.name = "aliases",
	.operands = "[FILM]",
	.minimum_operands = 0,
	.maximum_operands = 1,
	.summary = "list the other titles of the films, or of FILM",
	.help =
		"Prints ALIAS, ID and FILM for each alias of a film in use ('olhar film\n"
		"alias' adds them; 'olhar film merge' makes the merged film's title\n"
		"one), ordered by film. FILM is a title, an alias or an id.\n",
	.exec = film_aliases_exec,
};

/* The option of film merge. */
enum merge_option { MERGE_RETIME = 1 };

static const struct cmd_option film_merge_options[] = {
	{ "retime", 0, NULL, MERGE_RETIME, 0 },
	{ 0 },
};

/* olhar film merge: moves every observation of one film to another. */
static int film_merge_exec(struct cli_context *context, struct olhar_error *err)
{
	struct db *db = NULL;
	struct db_film from = { 0 }, into = { 0 };
	int status = cli_open_database(context, false, false, &db, err);
	if (status == OLHAR_OK)
		status = film_operand(db, context->operands[0], false, &from, err);
	if (status == OLHAR_OK)
		status = film_operand(db, context->operands[1], false, &into, err);
	char shown[QUOTED_SIZE], other[QUOTED_SIZE], title[QUOTED_SIZE];
	if (status == OLHAR_OK && from.id == into.id)
		status = error_set(err, OLHAR_INVALID,
				   "%s and %s are the same film, %s (id %lld)",
				   text_quoted(context->operands[0], shown),
				   text_quoted(context->operands[1], other),
				   text_quoted(into.title, title),
				   (long long)into.id);
	struct db_film_merge_result result;
	if (status == OLHAR_OK)
		status = db_film_merge(db, from.id, into.id,
				       cli_option_value(context, MERGE_RETIME) != NULL,
				       &result, err);
	if (status == OLHAR_OK) {
		printf("merged film %lld (%s) into film %lld (%s): %lld observation%s "
		       "moved", (long long)from.id, text_quoted(result.from, shown),
		       (long long)result.into_id, text_quoted(result.into, other),
		       (long long)result.observations,
		       result.observations == 1 ? "" : "s");
		if (result.characters_added)
			printf(", %lld character%s added",
			       (long long)result.characters_added,
			       result.characters_added == 1 ? "" : "s");
		if (result.retimed)
			printf(", times retimed to keep their frames");
		printf("; %s is now an alias of %s\n", shown, other);
	}
	db_film_free(&from);
	db_film_free(&into);
	if (db)
		db_close(db);
	return status;
}

const struct cmd_entry cmd_film_merge_entry = {
	.group = "film",
	.name = "merge",
	.operands = "FROM INTO",
	.minimum_operands = 2,
	.maximum_operands = 2,
	.options = film_merge_options,
	.summary = "move every observation of film FROM to film INTO",
	.help =
		"Undoes a split: FROM's observations (live and deleted) move to INTO's\n"
		"scenes with the same character (names matched in any case and without\n"
		"accents; a character INTO lacks is added) and times, each move kept in\n"
		"the observation's history ('olhar annotate history ID'). FROM is then\n"
		"marked merged ('olhar film history FROM'), its characters and aliases\n"
		"become INTO's, and its title an alias of INTO, so later imports that\n"
		"name it find INTO. All or nothing, in one transaction. FROM and INTO\n"
		"are titles, aliases or ids.\n\n"
		"Films at different frame rates are refused: times counted in frames\n"
		"at FROM's rate would mean other moments at INTO's.\n\n"
		"  --retime   keep each time's frame instead: a time becomes\n"
		"             time x FROM's fps / INTO's fps, to the millisecond (to\n"
		"             keep the times as they are, give FROM INTO's fps first\n"
		"             with 'olhar film edit FROM --fps F')\n",
	.exec = film_merge_exec,
};
