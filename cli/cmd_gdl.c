/*
 * olhar gdl check | fmt | import | show | export: the Gaze Description
 * Language as files, and the behavioural database's expressions as GDL.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <dirent.h>

#include "cli/cli.h"
#include "db/db.h"
#include "gdl/gdl.h"

/* Prints every problem of a file on stderr, one a line. */
static void print_problems(const struct gdl_problems *problems)
{
	for (size_t i = 0; i < problems->count; i++)
		cli_problem(problems->messages[i]);
}

/* The word for a document kind in `gdl check`'s report. */
static const char *kind_word(enum gdl_document_kind kind)
{
	switch (kind) {
	case GDL_DOCUMENT_EXPRESSION:
		return "expression";
	case GDL_DOCUMENT_STORYBOARD:
		return "storyboard";
	case GDL_DOCUMENT_FACE:
		return "face profile";
	case GDL_DOCUMENT_STUDY:
		return "study";
	}
	return "document";
}

/* ---- gdl check ---- */

/* Checks one file: prints "FILE: ok (kind)" on stdout or its problems on
 * stderr. Returns the file's status. */
static int check_one(const char *path)
{
	struct gdl_document document;
	struct gdl_problems problems;
	struct olhar_error file_err = { OLHAR_OK, "" };
	int status = gdl_load_file(path, 0, &document, &problems, &file_err);
	if (status == OLHAR_OK) {
		printf("%s: ok (%s)\n", path, kind_word(document.kind));
		gdl_document_free(&document);
	} else if (problems.count > 0) {
		print_problems(&problems);
	} else {
		cli_problem(file_err.message);
	}
	gdl_problems_free(&problems);
	return status;
}

/* olhar gdl check FILE...: checks every file, reporting each problem. */
static int gdl_check_exec(struct cli_context *context, struct olhar_error *err)
{
	int count = context->operand_count;
	char **paths = context->operands;
	int worst = OLHAR_OK, failed = 0;
	for (int i = 0; i < count; i++) {
		int status = check_one(paths[i]);
		if (status != OLHAR_OK) {
			failed++;
			if (status > worst)
				worst = status;
		}
	}
	if (failed == 0)
		return OLHAR_OK;
	return error_set(err, worst, "gdl check: %d of %d file%s failed", failed,
			 count, count == 1 ? "" : "s");
}

const struct cmd_entry cmd_gdl_check_entry = {
	.group = "gdl",
	.name = "check",
	.operands = "FILE...",
	.minimum_operands = 1,
	.maximum_operands = -1,
	.summary = "check GDL files: expressions, storyboards, face profiles",
	.help =
		"Loads each FILE in olhar's sandbox and validates it. A valid file is\n"
		"reported on standard output as 'FILE: ok (expression)'; every problem\n"
		"of every file goes to standard error, one a line, as\n"
		"'FILE:LINE: message' or 'FILE: Key.path: message'. '-' reads standard\n"
		"input. Exit status 1 when any file is invalid, 3 when one cannot be\n"
		"read. docs/gdl.md is the language reference.\n",
	.exec = gdl_check_exec,
};

/* ---- gdl fmt ---- */

/*
 * Formats one file. With in_place, rewrites it (atomically, only when
 * valid and not already canonical); else prints the canonical text.
 */
static int format_one(const char *path, bool in_place,
		      struct olhar_error *err)
{
	char *text = NULL;
	size_t length = 0;
	int status = file_read_all(path, GDL_FILE_LIMIT, &text, &length, err);
	if (status != OLHAR_OK)
		return status;
	struct strbuf canonical = {0};
	struct gdl_problems problems;
	status = gdl_format(path, text, length, 0, &canonical, &problems, err);
	if (status != OLHAR_OK) {
		print_problems(&problems);
		gdl_problems_free(&problems);
		error_set(err, status, "%s: not formatted: the file is invalid",
			  path);
	} else if (!in_place) {
		fputs(canonical.data, stdout);
	} else if (canonical.length != length ||
		   memcmp(canonical.data, text, length) != 0) {
		struct atomic_file file;
		status = atomic_file_open(&file, path, err);
		if (status == OLHAR_OK) {
			fputs(canonical.data, file.stream);
			status = atomic_file_commit(&file, err);
		}
	}
	strbuf_free(&canonical);
	free(text);
	return status;
}

/* The option of gdl fmt. */
enum fmt_option { FMT_IN_PLACE = 1 };

static const struct cmd_option fmt_options[] = {
	{ "in-place", 0, NULL, FMT_IN_PLACE, 0 },
	{ 0 },
};

/* olhar gdl fmt FILE [--in-place]: prints or rewrites canonical text. */
static int gdl_fmt_exec(struct cli_context *context, struct olhar_error *err)
{
	bool in_place = cli_option_value(context, FMT_IN_PLACE) != NULL;
	int count = context->operand_count;
	char **paths = context->operands;
	char shown[QUOTED_SIZE];
	if (!in_place && count > 1)
		return cli_usage_error(context, err,
				       "unexpected argument %s: only --in-place "
				       "formats several files",
				       text_quoted(paths[1], shown));
	for (int i = 0; in_place && i < count; i++)
		if (strcmp(paths[i], "-") == 0)
			return cli_usage_error(context, err,
					       "--in-place cannot rewrite "
					       "standard input");
	int worst = OLHAR_OK;
	struct olhar_error file_err;
	for (int i = 0; i < count; i++) {
		error_clear(&file_err);
		int status = format_one(paths[i], in_place, &file_err);
		if (status == OLHAR_OK)
			continue;
		if (count > 1)
			cli_notice(file_err.message);
		if (status > worst) {
			worst = status;
			*err = file_err;
		}
	}
	if (worst != OLHAR_OK && count > 1)
		return error_set(err, worst, "gdl fmt: some files were not "
				 "formatted");
	return worst;
}

const struct cmd_entry cmd_gdl_fmt_entry = {
	.group = "gdl",
	.name = "fmt",
	.operands = "FILE...",
	.minimum_operands = 1,
	.maximum_operands = -1,
	.options = fmt_options,
	.summary = "print a GDL file in canonical form, or rewrite it",
	.help =
		"Prints FILE's canonical text on standard output: the style of\n"
		"docs/gdl.md, keys in a fixed order, every behaviour parameter written\n"
		"out, numbers with the fewest digits that read back exactly. The file's\n"
		"leading '--' comment lines are kept; other comments are not. fmt is\n"
		"idempotent. An invalid file is reported as 'gdl check' does and\n"
		"nothing is printed.\n\n"
		"  --in-place   rewrite FILE (several may be given) instead, atomically\n"
		"               and only when it is valid\n",
	.exec = gdl_fmt_exec,
};

/* ---- gdl import ---- */

/* The affective state a file is named after: its base name without a
 * ".gdl" ending (a new string the caller frees). */
static char *name_from_path(const char *path)
{
	return path_stem(path, ".gdl");
}

/* One file of a gdl import: its path, its canonical text once valid, and
 * the state it is for. */
struct import_file {
	char *path;
	char *canonical;
	char *state;           /* the canonical state name, once resolved */
};

/* The files of a gdl import, in the order they are imported. */
struct import_list {
	struct import_file *files;
	size_t count, capacity;
};

static void import_list_add(struct import_list *list, const char *path)
{
	if (list->count == list->capacity) {
		list->capacity = list->capacity ? list->capacity * 2 : 8;
		list->files = xrealloc(list->files, list->capacity * sizeof *list->files);
	}
	list->files[list->count++] = (struct import_file){ xstrdup(path), NULL, NULL };
}

static void import_list_free(struct import_list *list)
{
	for (size_t i = 0; i < list->count; i++) {
		free(list->files[i].path);
		free(list->files[i].canonical);
		free(list->files[i].state);
	}
	free(list->files);
}

/* Orders paths by name. */
static int compare_paths(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Adds the NAME.gdl files of folder dir (what gdl export writes), by
 * name. A folder without one is an error. */
static int add_folder(struct import_list *list, const char *dir,
		      struct olhar_error *err)
{
	DIR *folder = opendir(dir);
	if (folder == NULL)
		return error_set(err, OLHAR_IO, "%s: cannot read the folder: %s", dir,
				 strerror(errno));
	char **names = NULL;
	size_t count = 0;
	struct dirent *entry;
	while ((entry = readdir(folder)) != NULL) {
		size_t length = strlen(entry->d_name);
		if (entry->d_name[0] == '.' || length <= 4 ||
		    strcmp(entry->d_name + length - 4, ".gdl") != 0)
			continue;
		names = xrealloc(names, (count + 1) * sizeof *names);
		struct strbuf path = {0};
		strbuf_printf(&path, "%s/%s", dir, entry->d_name);
		names[count++] = strbuf_take(&path);
	}
	closedir(folder);
	if (count > 1) /* qsort may not be given the NULL of an empty folder */
		qsort(names, count, sizeof *names, compare_paths);
	for (size_t i = 0; i < count; i++) {
		import_list_add(list, names[i]);
		free(names[i]);
	}
	free(names);
	if (count == 0)
		return error_set(err, OLHAR_INVALID,
				 "%s: the folder holds no NAME.gdl file", dir);
	return OLHAR_OK;
}

/* Validates every file, keeping each one's canonical text; prints the
 * problems of the invalid ones. Fails when any is invalid. */
static int validate_files(struct import_list *list, struct olhar_error *err)
{
	size_t invalid = 0;
	int worst = OLHAR_OK;
	struct olhar_error first = { OLHAR_OK, "" };
	for (size_t i = 0; i < list->count; i++) {
		struct import_file *file = &list->files[i];
		char *text = NULL;
		size_t length = 0;
		struct olhar_error file_err = { OLHAR_OK, "" };
		int status = file_read_all(file->path, GDL_FILE_LIMIT, &text, &length,
					   &file_err);
		struct strbuf canonical = {0};
		struct gdl_problems problems = { 0 };
		if (status == OLHAR_OK) {
			status = gdl_format(file->path, text, length,
					    1u << GDL_DOCUMENT_EXPRESSION, &canonical,
					    &problems, &file_err);
			free(text);
		}
		if (status == OLHAR_OK) {
			file->canonical = strbuf_take(&canonical);
			continue;
		}
		size_t problem_count = problems.count;
		print_problems(&problems);
		gdl_problems_free(&problems);
		strbuf_free(&canonical);
		if (problem_count == 0 && list->count > 1)
			cli_problem(file_err.message);
		if (invalid++ == 0) {
			first = file_err;
			if (problem_count)
				error_set(&first, status, "%s: not imported: the file "
					  "is invalid; the database was not changed",
					  file->path);
		}
		if (status > worst)
			worst = status;
	}
	if (invalid == 0)
		return OLHAR_OK;
	if (list->count == 1) {
		*err = first;
		return first.status;
	}
	return error_set(err, worst,
			 "gdl import: %zu of %zu files are invalid; nothing was "
			 "imported and the database was not changed",
			 invalid, list->count);
}

/* Resolves the state of every file: --as, else its name without ".gdl".
 * Every unknown name is reported, and two files for one state refused. */
static int resolve_states(struct db *db, struct import_list *list,
			  const char *as_name, struct olhar_error *err)
{
	size_t unknown = 0;
	struct olhar_error first = { OLHAR_OK, "" };
	for (size_t i = 0; i < list->count; i++) {
		struct import_file *file = &list->files[i];
		char *name = as_name ? xstrdup(as_name) : name_from_path(file->path);
		struct olhar_error local = { OLHAR_OK, "" };
		int status = db_emotion_resolve(db, name, &file->state, &local);
		free(name);
		if (status == OLHAR_IO) {
			*err = local;
			return status;
		}
		if (status != OLHAR_OK) {
			if (list->count > 1)
				fprintf(stderr, "%s: %s\n", file->path, local.message);
			if (unknown++ == 0)
				first = local;
			continue;
		}
		for (size_t j = 0; j < i; j++)
			if (list->files[j].state &&
			    strcmp(list->files[j].state, file->state) == 0)
				return error_set(err, OLHAR_INVALID,
						 "%s and %s are both for '%s'; give one "
						 "expression per state; nothing was "
						 "imported",
						 list->files[j].path, file->path,
						 file->state);
	}
	if (unknown == 0)
		return OLHAR_OK;
	if (list->count == 1) {
		*err = first;
		return first.status;
	}
	return error_set(err, OLHAR_INVALID,
			 "gdl import: %zu of %zu files are named after no known "
			 "state (see 'olhar emotion list'); nothing was imported",
			 unknown, list->count);
}

/* Stores every file as its state's authored expression, in one
 * transaction. */
static int store_all(struct db *db, const struct import_list *list,
		     struct olhar_error *err)
{
	if (db_begin(db, err))
		return err->status;
	int status = OLHAR_OK;
	for (size_t i = 0; status == OLHAR_OK && i < list->count; i++) {
		struct db_expression expression = { 0 };
		expression.name = list->files[i].state;
		expression.source = DB_SOURCE_AUTHORED;
		expression.gdl = list->files[i].canonical;
		status = db_expression_put(db, &expression, err);
	}
	if (status == OLHAR_OK)
		return db_commit(db, err);
	db_rollback(db);
	return status;
}

/* The option of gdl import. */
enum import_option { IMPORT_AS = 1 };

static const struct cmd_option import_options[] = {
	{ "as", 0, "NAME", IMPORT_AS, 0 },
	{ 0 },
};

/* olhar gdl import FILE|DIR... [--as NAME]: validates every file, then
 * stores each canonical text as its state's authored expression, all in
 * one transaction. */
static int gdl_import_exec(struct cli_context *context, struct olhar_error *err)
{
	const char *as_name = cli_option_value(context, IMPORT_AS);
	int count = context->operand_count;
	char **operands = context->operands;
	struct import_list list = { 0 };
	int status = OLHAR_OK;
	for (int i = 0; status == OLHAR_OK && i < count; i++) {
		struct stat info;
		if (strcmp(operands[i], "-") != 0 && stat(operands[i], &info) == 0 &&
		    S_ISDIR(info.st_mode))
			status = add_folder(&list, operands[i], err);
		else
			import_list_add(&list, operands[i]);
	}
	bool from_stdin = false;
	for (size_t i = 0; i < list.count; i++)
		from_stdin = from_stdin || strcmp(list.files[i].path, "-") == 0;
	if (status == OLHAR_OK && as_name && list.count != 1)
		status = cli_usage_error(context, err,
					 "--as NAME names the state of one file; %zu "
					 "are given",
					 list.count);
	if (status == OLHAR_OK && from_stdin && as_name == NULL)
		status = cli_usage_error(context, err,
					 "importing standard input needs --as NAME");
	if (status == OLHAR_OK)
		status = validate_files(&list, err);
	struct db *db = NULL;
	if (status == OLHAR_OK)
		status = cli_open_database(context, false, false, &db, err);
	if (status == OLHAR_OK)
		status = resolve_states(db, &list, as_name, err);
	if (status == OLHAR_OK)
		status = store_all(db, &list, err);
	for (size_t i = 0; status == OLHAR_OK && i < list.count; i++)
		printf("%s: imported as the authored expression of '%s'\n",
		       list.files[i].path, list.files[i].state);
	if (db)
		db_close(db);
	import_list_free(&list);
	return status;
}

const struct cmd_entry cmd_gdl_import_entry = {
	.group = "gdl",
	.name = "import",
	.operands = "FILE|DIR...",
	.minimum_operands = 1,
	.maximum_operands = -1,
	.options = import_options,
	.summary = "store hand-authored expressions in the behavioural database",
	.help =
		"Validates each FILE (an expression, Animation = {...}), or each\n"
		"NAME.gdl file of a folder DIR (what 'olhar gdl export' writes), and\n"
		"stores its canonical text (as 'gdl fmt' prints it) as the authored\n"
		"expression of the affective state it is named after: its base name\n"
		"without '.gdl' (anger.gdl is anger), or NAME. The name may be an alias\n"
		"or differ in case and accents ('Raiva' is anger); it must be a known\n"
		"state (see 'olhar emotion list'). An authored expression replaces the\n"
		"state's previous authored one; 'olhar compile' never overwrites it.\n\n"
		"All or nothing: every file is checked first, and one invalid file, one\n"
		"unknown name or two files for one state import none; the rest are\n"
		"stored in one transaction.\n\n"
		"  --as NAME    the affective state to store one FILE for\n",
	.exec = gdl_import_exec,
};

/* ---- gdl show ---- */

/* Parses --source's value. */
static int parse_source(const char *text, int *source, struct olhar_error *err)
{
	if (strcmp(text, "authored") == 0)
		*source = DB_SOURCE_AUTHORED;
	else if (strcmp(text, "compiled") == 0)
		*source = DB_SOURCE_COMPILED;
	else {
		char shown[QUOTED_SIZE];
		return error_set(err, OLHAR_USAGE,
				 "--source: %s is not a source; allowed: "
				 "authored, compiled",
				 text_quoted(text, shown));
	}
	return OLHAR_OK;
}

/* Reads the expression of the resolved state from source, or authored
 * then compiled when source < 0. */
static int find_expression(struct db *db, const char *state, int source,
			   struct db_expression *expression, bool *found,
			   struct olhar_error *err)
{
	int first = source < 0 ? DB_SOURCE_AUTHORED : source;
	int status = db_expression_get(db, state, first, expression, found, err);
	if (status == OLHAR_OK && !*found && source < 0)
		status = db_expression_get(db, state, DB_SOURCE_COMPILED,
					   expression, found, err);
	return status;
}

/* The option of gdl show. */
enum show_option { SHOW_SOURCE = 1 };

static const struct cmd_option show_options[] = {
	{ "source", 0, "authored|compiled", SHOW_SOURCE, 0 },
	{ 0 },
};

/* olhar gdl show NAME: prints the state's stored expression. */
static int gdl_show_exec(struct cli_context *context, struct olhar_error *err)
{
	int source = -1;
	const char *source_name = cli_option_value(context, SHOW_SOURCE);
	if (source_name && parse_source(source_name, &source, err))
		return err->status;
	const char *name = context->operands[0];
	struct db *db = NULL;
	int status = cli_open_database(context, false, true, &db, err);
	if (status != OLHAR_OK)
		return status;
	char *state = NULL;
	status = db_emotion_resolve(db, name, &state, err);
	struct db_expression expression = { 0 };
	bool found = false;
	if (status == OLHAR_OK)
		status = find_expression(db, state, source, &expression, &found,
					 err);
	if (status == OLHAR_OK && !found)
		status = error_set(err, OLHAR_INVALID,
				   "'%s' has no %s expression in %s; import one "
				   "with 'olhar gdl import FILE' or compile "
				   "observations with 'olhar compile'",
				   state,
				   source == DB_SOURCE_AUTHORED   ? "authored"
				   : source == DB_SOURCE_COMPILED ? "compiled"
								  : "authored or compiled",
				   context->database_path);
	if (status == OLHAR_OK) {
		fputs(expression.gdl, stdout);
		size_t length = strlen(expression.gdl);
		if (length == 0 || expression.gdl[length - 1] != '\n')
			putchar('\n');
	}
	db_expression_free(&expression);
	free(state);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_gdl_show_entry = {
	.group = "gdl",
	.name = "show",
	.operands = "NAME",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.options = show_options,
	.summary = "print an affective state's expression from the database",
	.help =
		"Prints the GDL text of NAME's expression (a state's name or alias):\n"
		"the authored one when there is one, else the compiled one.\n\n"
		"  --source S   only the authored or only the compiled expression\n",
	.exec = gdl_show_exec,
};

/* ---- gdl export ---- */

/* One expression chosen for export. */
struct export_item {
	char *name;
	int source;
	char *gdl;
};

/* What export collects: one item per state, authored winning. */
struct export_list {
	size_t count;
	struct export_item *items;
};

/* db_expression_each visitor: keeps each state's authored expression
 * over its compiled one. */
static int collect_expression(const struct db_expression *expression,
			      void *data)
{
	struct export_list *list = data;
	for (size_t i = 0; i < list->count; i++) {
		struct export_item *item = &list->items[i];
		if (strcmp(item->name, expression->name) != 0)
			continue;
		if (expression->source == DB_SOURCE_AUTHORED) {
			free(item->gdl);
			item->gdl = xstrdup(expression->gdl);
			item->source = DB_SOURCE_AUTHORED;
		}
		return OLHAR_OK;
	}
	list->items = xrealloc(list->items,
			       (list->count + 1) * sizeof *list->items);
	list->items[list->count++] = (struct export_item){
		xstrdup(expression->name), (int)expression->source,
		xstrdup(expression->gdl)
	};
	return OLHAR_OK;
}

/* Frees the collected items. */
static void export_list_free(struct export_list *list)
{
	for (size_t i = 0; i < list->count; i++) {
		free(list->items[i].name);
		free(list->items[i].gdl);
	}
	free(list->items);
}

/* Creates dir when it does not exist yet. */
static int ensure_directory(const char *dir, struct olhar_error *err)
{
	struct stat info;
	if (stat(dir, &info) == 0) {
		if (S_ISDIR(info.st_mode))
			return OLHAR_OK;
		return error_set(err, OLHAR_IO, "--out-dir %s: not a directory",
				 dir);
	}
	if (mkdir(dir, 0777) != 0)
		return error_set(err, OLHAR_IO, "--out-dir %s: cannot create: %s",
				 dir, strerror(errno));
	return OLHAR_OK;
}

/* Writes one item as DIR/NAME.gdl, atomically. */
static int export_one(const char *dir, const struct export_item *item,
		      struct olhar_error *err)
{
	if (strchr(item->name, '/') != NULL || item->name[0] == '.')
		return error_set(err, OLHAR_INVALID,
				 "the state '%s' cannot be a file name",
				 item->name);
	struct strbuf path = {0};
	strbuf_printf(&path, "%s/%s.gdl", dir, item->name);
	/* A folder of files: a FIFO or a device among them is refused, not
	 * written to (it would wait for a reader, or lose the text). */
	struct output_target target;
	int status = output_resolve(path.data, &target, err);
	if (status == OLHAR_OK && target.kind != OUTPUT_NEW &&
	    target.kind != OUTPUT_REGULAR)
		status = error_set(err, OLHAR_IO,
				   "%s: is a device or a FIFO; gdl export writes "
				   "regular files in --out-dir", path.data);
	output_target_free(&target);
	if (status != OLHAR_OK) {
		strbuf_free(&path);
		return status;
	}
	struct atomic_file file;
	status = atomic_file_open(&file, path.data, err);
	if (status == OLHAR_OK) {
		fputs(item->gdl, file.stream);
		size_t length = strlen(item->gdl);
		if (length == 0 || item->gdl[length - 1] != '\n')
			fputc('\n', file.stream);
		status = atomic_file_commit(&file, err);
	}
	if (status == OLHAR_OK)
		printf("%s\n", path.data);
	strbuf_free(&path);
	return status;
}

/* The option of gdl export. */
enum export_option { EXPORT_OUT_DIR = 1 };

static const struct cmd_option export_options[] = {
	{ "out-dir", 0, "DIR", EXPORT_OUT_DIR, CMD_OPTION_REQUIRED },
	{ 0 },
};

/* olhar gdl export --out-dir DIR: writes DIR/NAME.gdl for every state
 * with an expression. */
static int gdl_export_exec(struct cli_context *context, struct olhar_error *err)
{
	const char *dir = cli_option_value(context, EXPORT_OUT_DIR);
	cli_recover_compiles(context);
	struct db *db = NULL;
	int status = cli_open_database(context, false, true, &db, err);
	if (status != OLHAR_OK)
		return status;
	struct export_list list = { 0, NULL };
	status = db_expression_each(db, collect_expression, &list, err);
	db_close(db);
	if (status == OLHAR_OK && list.count > 0)
		status = ensure_directory(dir, err);
	for (size_t i = 0; status == OLHAR_OK && i < list.count; i++)
		status = export_one(dir, &list.items[i], err);
	if (status == OLHAR_OK && list.count == 0)
		cli_notice_printf("%s holds no expressions; nothing was written",
				  context->database_path);
	export_list_free(&list);
	return status;
}

const struct cmd_entry cmd_gdl_export_entry = {
	.group = "gdl",
	.name = "export",
	.maximum_operands = 0,
	.options = export_options,
	.summary = "write every expression of the database as DIR/NAME.gdl",
	.help =
		"Writes each affective state's expression to DIR/NAME.gdl (DIR is\n"
		"created when missing), the authored one when a state has both, each\n"
		"file written atomically. Prints the paths written.\n\n"
		"  --out-dir DIR   where to write\n",
	.exec = gdl_export_exec,
};
