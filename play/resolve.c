/*
 * play/resolve.c: resolving a storyboard's affective-state names: first
 * DIR/NAME.gdl of --gdl-dir, then the database's authored expression,
 * then its compiled one (an alias such as "sad" is resolved to its state,
 * "sadness", through the database). A name found nowhere is an error
 * naming where olhar looked and the nearest name that would have played.
 */
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "db/db.h"
#include "gdl/gdl.h"
#include "play/internal.h"

/* Appends the first of a load's problems to err with a count of the rest. */
int play_load_failed(struct gdl_problems *problems, struct olhar_error *err)
{
	if (problems->count > 1) {
		char first[sizeof err->message];
		snprintf(first, sizeof first, "%s", err->message);
		error_set(err, err->status, "%s (and %zu more problems; "
			  "'olhar gdl check' lists them)",
			  first, problems->count - 1);
	}
	gdl_problems_free(problems);
	return err->status;
}



/* Loads the expression file at path into *expression. */
static int load_expression_file(const char *path,
				struct gdl_expression *expression,
				struct olhar_error *err)
{
	struct gdl_document document;
	struct gdl_problems problems = { 0 };
	if (gdl_load_file(path, 1u << GDL_DOCUMENT_EXPRESSION, &document,
			  &problems, err))
		return play_load_failed(&problems, err);
	*expression = document.expression;
	gdl_document_free(&document);
	gdl_problems_free(&problems);
	return OLHAR_OK;
}

/* Looks for DIR/NAME.gdl; *found says whether it exists. */
static int try_gdl_dir(const struct play_lookup *lookup, const char *name,
		       struct gdl_expression *expression, bool *found,
		       struct olhar_error *err)
{
	*found = false;
	if (lookup->gdl_dir == NULL || strchr(name, '/') || name[0] == '.')
		return OLHAR_OK;
	struct strbuf path = { 0 };
	strbuf_printf(&path, "%s/%s.gdl", lookup->gdl_dir, name);
	int status = OLHAR_OK;
	if (access(path.data, F_OK) == 0) {
		*found = true;
		status = load_expression_file(path.data, expression, err);
	}
	strbuf_free(&path);
	return status;
}

/* Opens the database the first time it is needed; a missing file is no
 * error here (the name is then unknown), a broken one is. */
static int lookup_database(struct play_lookup *lookup, struct olhar_error *err)
{
	if (lookup->db_tried)
		return OLHAR_OK;
	lookup->db_tried = true;
	if (access(lookup->database_path, F_OK) != 0) {
		lookup->db_missing = true;
		return OLHAR_OK;
	}
	return db_open(lookup->database_path, false, true, &lookup->db, err);
}

/* Loads the database's expression of canonical, authored first. */
static int try_database(struct play_lookup *lookup, const char *canonical,
			struct gdl_expression *expression, bool *found,
			struct olhar_error *err)
{
	static const enum db_expression_source order[2] = { DB_SOURCE_AUTHORED,
							    DB_SOURCE_COMPILED };
	*found = false;
	for (int i = 0; i < 2 && !*found; i++) {
		struct db_expression stored;
		if (db_expression_get(lookup->db, canonical, order[i], &stored,
				      found, err))
			return err->status;
		if (!*found)
			continue;
		struct strbuf label = { 0 };
		strbuf_printf(&label, "%s (%s expression in %s)", canonical,
			      order[i] == DB_SOURCE_AUTHORED ? "authored" : "compiled",
			      lookup->database_path);
		struct gdl_document document;
		struct gdl_problems problems = { 0 };
		int status = gdl_load(label.data, stored.gdl, strlen(stored.gdl),
				      1u << GDL_DOCUMENT_EXPRESSION, &document,
				      &problems, err);
		strbuf_free(&label);
		db_expression_free(&stored);
		if (status)
			return play_load_failed(&problems, err);
		*expression = document.expression;
		gdl_document_free(&document);
		gdl_problems_free(&problems);
	}
	return OLHAR_OK;
}

/* A growing list of candidate names for a suggestion. */
struct candidates {
	char **names;
	size_t count;
};

/* Adds a copy of name to the list. */
static void candidates_add(struct candidates *list, const char *name)
{
	list->names = xrealloc(list->names, (list->count + 1) * sizeof *list->names);
	list->names[list->count++] = xstrdup(name);
}

/* db_expression_each visitor: adds the expression's name. */
static int add_expression_name(const struct db_expression *expression,
			       void *data)
{
	candidates_add(data, expression->name);
	return OLHAR_OK;
}

/* Collects what could have been meant: the behaviours, the files of
 * --gdl-dir and the database's expressions. */
static void collect_candidates(struct play_lookup *lookup,
			       struct candidates *list)
{
	for (int kind = 0; kind < GDL_BEHAVIOUR_KIND_COUNT; kind++)
		candidates_add(list,
			       gdl_behaviour_name((enum gdl_behaviour_kind)kind));
	DIR *folder = lookup->gdl_dir ? opendir(lookup->gdl_dir) : NULL;
	struct dirent *entry;
	while (folder && (entry = readdir(folder)) != NULL) {
		if (strcmp(entry->d_name, ".gdl") != 0 &&
		    text_ends_with(entry->d_name, ".gdl")) {
			char *base = path_stem(entry->d_name, ".gdl");
			candidates_add(list, base);
			free(base);
		}
	}
	if (folder)
		closedir(folder);
	if (lookup->db) {
		struct olhar_error ignored;
		db_expression_each(lookup->db, add_expression_name, list, &ignored);
	}
}

/* The error for a name found nowhere, with where it was looked for and
 * the nearest name that would have played; for an affective state of
 * the database that has no expression yet, how to make one. */
static int unknown_state(struct play_lookup *lookup, const char *name,
			 struct olhar_error *err)
{
	struct strbuf message = { 0 };
	char shown[QUOTED_SIZE];
	char *canonical = NULL;
	struct olhar_error ignored;
	if (lookup->db &&
	    db_emotion_resolve(lookup->db, name, &canonical, &ignored) == OLHAR_OK) {
		char state[QUOTED_SIZE];
		if (strcmp(name, canonical) != 0)
			strbuf_printf(&message, "%s (the affective state %s) has no "
						"expression",
				      text_quoted(name, shown),
				      text_quoted(canonical, state));
		else
			strbuf_printf(&message, "the affective state %s has no "
						"expression",
				      text_quoted(canonical, state));
		if (lookup->gdl_dir)
			strbuf_printf(&message, " in --gdl-dir %s or", lookup->gdl_dir);
		strbuf_printf(&message, " in %s: compile it from its observations "
					"('olhar compile'), or bring one in with 'olhar "
					"gdl import FILE'",
			      lookup->database_path);
		free(canonical);
		error_set(err, OLHAR_INVALID, "%s", message.data);
		strbuf_free(&message);
		return OLHAR_INVALID;
	}
	strbuf_printf(&message, "unknown state %s", text_quoted(name, shown));
	struct candidates list = { 0 };
	collect_candidates(lookup, &list);
	suggestion_append(&message, name, (const char *const *)list.names,
			  list.count);
	strbuf_append(&message, " (looked in ");
	if (lookup->gdl_dir)
		strbuf_printf(&message, "--gdl-dir %s and ", lookup->gdl_dir);
	if (lookup->db_missing)
		strbuf_printf(&message, "no database: %s does not exist)",
			      lookup->database_path);
	else
		strbuf_printf(&message, "the expressions of %s)",
			      lookup->database_path);
	for (size_t i = 0; i < list.count; i++)
		free(list.names[i]);
	free(list.names);
	error_set(err, OLHAR_INVALID, "%s", message.data);
	strbuf_free(&message);
	return OLHAR_INVALID;
}

int play_resolve_state(void *data, const char *name, bool explicit_state,
			 struct gdl_expression *expression,
			 struct olhar_error *err)
{
	(void)explicit_state; /* a state either way; the loader decided */
	struct play_lookup *lookup = data;
	bool found;
	if (try_gdl_dir(lookup, name, expression, &found, err) || found)
		return err->status;
	if (lookup_database(lookup, err))
		return err->status;
	if (lookup->db == NULL)
		return unknown_state(lookup, name, err);
	char *canonical = NULL;
	struct olhar_error unknown;
	if (db_emotion_resolve(lookup->db, name, &canonical, &unknown))
		return unknown_state(lookup, name, err);
	int status = OLHAR_OK;
	if (strcmp(canonical, name) != 0)
		status = try_gdl_dir(lookup, canonical, expression, &found, err);
	if (status == OLHAR_OK && !found)
		status = try_database(lookup, canonical, expression, &found, err);
	free(canonical);
	if (status == OLHAR_OK && !found)
		status = unknown_state(lookup, name, err);
	return status;
}

void play_lookup_init(struct play_lookup *lookup, const char *gdl_dir,
		      const char *database_path)
{
	*lookup = (struct play_lookup){ gdl_dir, database_path, NULL, false,
					false };
}

void play_lookup_close(struct play_lookup *lookup)
{
	if (lookup->db)
		db_close(lookup->db);
	lookup->db = NULL;
}
