/*
 * Names that fold alike. olhar matches film titles, character names and
 * annotator names as name_fold folds them, and the schema keeps each
 * folded name unique. This file registers name_fold as the SQL function
 * olhar_fold, and, before the migration that makes the folded names
 * unique, finds the names of an older database that fold alike: the
 * upgrade is refused while there are any, unless asked to merge them,
 * and then their observations are moved to the first name of each group
 * (every move is kept in the observation's history). The migration then
 * marks the other names merged_into the first.
 */
#include <stdlib.h>
#include <string.h>

#include "db/internal.h"

/* The SQL function olhar_fold(text): name_fold of its argument. */
static void fold_function(sqlite3_context *context, int count,
			  sqlite3_value **values)
{
	(void)count;
	const unsigned char *text = sqlite3_value_text(values[0]);
	if (text == NULL) {
		sqlite3_result_null(context);
		return;
	}
	char *folded = name_fold((const char *)text);
	sqlite3_result_text(context, folded, -1, free);
}

void db_fold_function_register(sqlite3 *handle)
{
	sqlite3_create_function(handle, "olhar_fold", 1,
				SQLITE_UTF8 | SQLITE_DETERMINISTIC, NULL,
				fold_function, NULL, NULL);
}

/* One name of a group of names that fold alike. */
struct clash_name {
	int64_t id;
	int64_t film;        /* a character's film; 0 otherwise */
	char *name;
	char *film_title;    /* a character's film's title */
	char *folded;
};

/* The names of one kind that fold alike, grouped: a group is a run of
 * names with the same film and folded name, first added first. */
struct clash_list {
	struct clash_name *names;
	size_t count, capacity;
};

static void clash_list_free(struct clash_list *list)
{
	for (size_t i = 0; i < list->count; i++) {
		free(list->names[i].name);
		free(list->names[i].film_title);
		free(list->names[i].folded);
	}
	free(list->names);
	memset(list, 0, sizeof *list);
}

/* The three kinds of names, and the query that finds those of a kind
 * that fold alike: id, name, film id, film title, folded name, ordered
 * so that each group is a run, its first-added name first. */
enum name_kind { KIND_FILM, KIND_CHARACTER, KIND_ANNOTATOR };

static const char *const clash_queries[] = {
	[KIND_FILM] =
		"SELECT id, title, 0, '', olhar_fold(title) AS k FROM film "
		"WHERE k IN (SELECT olhar_fold(title) FROM film GROUP BY 1 "
		"HAVING count(*) > 1) ORDER BY k, id",
	[KIND_CHARACTER] =
		"SELECT c.id, c.name, c.film_id, f.title, olhar_fold(c.name) AS k "
		"FROM character c JOIN film f ON f.id = c.film_id "
		"WHERE (c.film_id, k) IN (SELECT film_id, olhar_fold(name) FROM "
		"character GROUP BY 1, 2 HAVING count(*) > 1) "
		"ORDER BY c.film_id, k, c.id",
	[KIND_ANNOTATOR] =
		"SELECT id, name, 0, '', olhar_fold(name) AS k FROM annotator "
		"WHERE k IN (SELECT olhar_fold(name) FROM annotator GROUP BY 1 "
		"HAVING count(*) > 1) ORDER BY k, id",
};

static const char *const kind_words[] = { "films", "characters", "annotators" };

/* Reads the names of kind that fold alike into list. */
static int clashes_find(struct db *db, enum name_kind kind,
			struct clash_list *list, struct olhar_error *err)
{
	memset(list, 0, sizeof *list);
	sqlite3_stmt *statement;
	if (db_prepare(db, clash_queries[kind], &statement, err))
		return err->status;
	int result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		if (list->count == list->capacity) {
			list->capacity = list->capacity ? list->capacity * 2 : 8;
			list->names = xrealloc(list->names,
					       list->capacity * sizeof *list->names);
		}
		struct clash_name *name = &list->names[list->count++];
		name->id = sqlite3_column_int64(statement, 0);
		name->name = db_column_strdup(statement, 1);
		name->film = sqlite3_column_int64(statement, 2);
		name->film_title = db_column_strdup(statement, 3);
		name->folded = db_column_strdup(statement, 4);
	}
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, "looking for names that fold alike", err);
	return OLHAR_OK;
}

/* The end of the group that starts at first. */
static size_t group_end(const struct clash_list *list, size_t first)
{
	size_t end = first + 1;
	while (end < list->count && list->names[end].film == list->names[first].film &&
	       strcmp(list->names[end].folded, list->names[first].folded) == 0)
		end++;
	return end;
}

/* Appends "films 'Up' (id 1), 'up' (id 3)" (and " of 'Ice Age'" for
 * characters) for the group [first, end). */
static void group_describe(struct strbuf *text, enum name_kind kind,
			   const struct clash_list *list, size_t first,
			   size_t end)
{
	strbuf_printf(text, "%s ", kind_words[kind]);
	for (size_t i = first; i < end; i++) {
		char shown[QUOTED_SIZE];
		strbuf_printf(text, "%s%s (id %lld)", i > first ? ", " : "",
			      text_quoted(list->names[i].name, shown),
			      (long long)list->names[i].id);
	}
	if (kind == KIND_CHARACTER) {
		char shown[QUOTED_SIZE];
		strbuf_printf(text, " of the film %s",
			      text_quoted(list->names[first].film_title, shown));
	}
}

/* Appends the sqlite3 statement that would give the second name of the
 * first group another name, as an example of keeping names apart. */
static void example_rename(struct strbuf *text, const struct clash_list lists[3])
{
	static const char *const tables[] = { "film", "character", "annotator" };
	static const char *const columns[] = { "title", "name", "name" };
	for (int kind = 0; kind < 3; kind++) {
		if (lists[kind].count < 2)
			continue;
		const struct clash_name *second = &lists[kind].names[1];
		struct strbuf renamed = {0};
		strbuf_printf(&renamed, "%s (2)", second->name);
		strbuf_printf(text, "UPDATE %s SET %s = ", tables[kind], columns[kind]);
		/* An SQL string: quotes doubled. */
		strbuf_append_char(text, '\'');
		for (const char *p = renamed.data; *p; p++) {
			if (*p == '\'')
				strbuf_append_char(text, '\'');
			strbuf_append_char(text, *p);
		}
		strbuf_printf(text, "' WHERE id = %lld", (long long)second->id);
		strbuf_free(&renamed);
		return;
	}
}

/* The most groups the refusal lists by name. */
#define CLASHES_LISTED 12

/* Fails naming every group of names that fold alike (up to
 * CLASHES_LISTED), leaving the database as it was. */
static int refuse_clashes(struct db *db, const struct clash_list lists[3],
			  struct olhar_error *err)
{
	struct strbuf text = {0};
	strbuf_printf(&text,
		      "%s: this olhar matches names in any case and without "
		      "accents, and keeps each one unique; the database holds "
		      "names that differ only so:",
		      db->path);
	size_t listed = 0, groups = 0;
	for (int kind = 0; kind < 3; kind++) {
		for (size_t first = 0; first < lists[kind].count;) {
			size_t end = group_end(&lists[kind], first);
			if (listed < CLASHES_LISTED) {
				strbuf_append(&text, "\n  ");
				group_describe(&text, (enum name_kind)kind, &lists[kind],
					       first, end);
				listed++;
			}
			groups++;
			first = end;
		}
	}
	if (groups > listed)
		strbuf_printf(&text, "\n  ... and %zu more", groups - listed);
	strbuf_printf(&text,
		      "\nThe database was not changed. 'olhar --db %s db init "
		      "--merge-names' makes each group one, under its first name "
		      "(the observations moved keep their history); to keep two "
		      "apart, give one another name first, in the sqlite3 shell (",
		      db->path);
	example_rename(&text, lists);
	strbuf_append(&text, ").");
	error_set(err, OLHAR_IO, "%s", text.data);
	strbuf_free(&text);
	return OLHAR_IO;
}

/* Moves every observation of scene `from` to the scene of film, character,
 * start and end, making that scene when it does not exist. Adds the
 * observations moved to *moved. */
static int scene_move(struct db *db, int64_t from, int64_t film,
		      int64_t character, int64_t start, int64_t end,
		      int64_t *moved, struct olhar_error *err)
{
	int64_t into;
	if (db_scene_in(db, film, character, start, end, &into, NULL, err))
		return err->status;
	char now[40];
	db_now(now);
	db_last_scene_forget(db);  /* what it knew of a scene may change */
	return db_scene_observations_move(db, from, into, now, moved, err);
}

/* Moves the observations of every scene of character to the same times
 * of film `to_film` and character `to_character`. */
static int character_move(struct db *db, int64_t character,
			  int64_t to_film, int64_t to_character,
			  int64_t *moved, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT id, start_ms, end_ms FROM scene WHERE character_id = "
		       "?1 ORDER BY id",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, character);
	size_t count = 0, capacity = 0;
	int64_t(*scenes)[3] = NULL;
	int result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		if (count == capacity) {
			capacity = capacity ? capacity * 2 : 16;
			scenes = xrealloc(scenes, capacity * sizeof *scenes);
		}
		for (int c = 0; c < 3; c++)
			scenes[count][c] = sqlite3_column_int64(statement, c);
		count++;
	}
	sqlite3_finalize(statement);
	int status = result == SQLITE_DONE ? OLHAR_OK
					   : db_fail(db, "merging names", err);
	for (size_t i = 0; status == OLHAR_OK && i < count; i++)
		status = scene_move(db, scenes[i][0], to_film, to_character,
				    scenes[i][1], scenes[i][2], moved, err);
	free(scenes);
	return status;
}

/* The character of film named like name (folded), the first added; made
 * with name when the film has none. */
static int character_in(struct db *db, int64_t film, const char *name,
			int64_t *id, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT id FROM character WHERE film_id = ?1 AND "
		       "olhar_fold(name) = olhar_fold(?2) ORDER BY id LIMIT 1",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, film);
	db_bind_text(statement, 2, name);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW)
		*id = sqlite3_column_int64(statement, 0);
	sqlite3_finalize(statement);
	if (result == SQLITE_ROW)
		return OLHAR_OK;
	if (result != SQLITE_DONE)
		return db_fail(db, "merging names", err);
	if (db_prepare(db, "INSERT INTO character (film_id, name) VALUES (?1, ?2)",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, film);
	db_bind_text(statement, 2, name);
	result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, "merging names", err);
	*id = sqlite3_last_insert_rowid(db->handle);
	return OLHAR_OK;
}

/* Moves every observation of film `from` to film `to`, character by
 * character. */
static int film_move(struct db *db, int64_t from, int64_t to, int64_t *moved,
		     struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT id, name FROM character WHERE film_id = ?1 ORDER BY id",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, from);
	struct clash_list characters = { 0 };
	int result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		if (characters.count == characters.capacity) {
			characters.capacity = characters.capacity ? characters.capacity * 2 : 8;
			characters.names = xrealloc(characters.names,
						    characters.capacity *
							    sizeof *characters.names);
		}
		struct clash_name *name = &characters.names[characters.count++];
		memset(name, 0, sizeof *name);
		name->id = sqlite3_column_int64(statement, 0);
		name->name = db_column_strdup(statement, 1);
	}
	sqlite3_finalize(statement);
	int status = result == SQLITE_DONE ? OLHAR_OK
					   : db_fail(db, "merging names", err);
	for (size_t i = 0; status == OLHAR_OK && i < characters.count; i++) {
		int64_t target = 0;
		status = character_in(db, to, characters.names[i].name, &target, err);
		if (status == OLHAR_OK)
			status = character_move(db, characters.names[i].id, to, target,
						moved, err);
	}
	clash_list_free(&characters);
	return status;
}

/* True when film is merged into another film of films (not the first of
 * its group). */
static bool film_merged_away(const struct clash_list *films, int64_t film)
{
	for (size_t i = 0; films && i < films->count; i++)
		if (films->names[i].id == film)
			return i > 0 && strcmp(films->names[i - 1].folded,
					       films->names[i].folded) == 0;
	return false;
}

/* Merges every group of list into its first name, telling notice what it
 * did. Groups of characters of a film that films merges away are left to
 * that film's merge. */
static int merge_groups(struct db *db, enum name_kind kind,
			const struct clash_list *list,
			const struct clash_list *films,
			const struct db_open_options *options,
			struct olhar_error *err)
{
	for (size_t first = 0; first < list->count;) {
		size_t end = group_end(list, first);
		if (kind == KIND_CHARACTER &&
		    film_merged_away(films, list->names[first].film)) {
			first = end;
			continue;
		}
		const struct clash_name *keep = &list->names[first];
		int64_t moved = 0;
		int status = OLHAR_OK;
		for (size_t i = first + 1; status == OLHAR_OK && i < end; i++) {
			const struct clash_name *other = &list->names[i];
			if (kind == KIND_FILM)
				status = film_move(db, other->id, keep->id, &moved, err);
			else if (kind == KIND_CHARACTER)
				status = character_move(db, other->id, keep->film,
							keep->id, &moved, err);
			else
				status = db_annotator_observations_move(
					db, other->id, keep->id, &moved,
					"merging names", err);
		}
		if (status != OLHAR_OK)
			return status;
		if (options && options->notice) {
			struct strbuf text = {0};
			char shown[QUOTED_SIZE];
			strbuf_append(&text, "merged ");
			group_describe(&text, kind, list, first, end);
			strbuf_printf(&text, " into %s: %lld observation%s moved",
				      text_quoted(keep->name, shown), (long long)moved,
				      moved == 1 ? "" : "s");
			options->notice(text.data, options->notice_data);
			strbuf_free(&text);
		}
		first = end;
	}
	return OLHAR_OK;
}

/* Reads the names of each kind that fold alike. */
static int clashes_find_all(struct db *db, struct clash_list lists[3],
			    struct olhar_error *err)
{
	int status = OLHAR_OK;
	for (int kind = 0; kind < 3 && status == OLHAR_OK; kind++)
		status = clashes_find(db, (enum name_kind)kind, &lists[kind], err);
	return status;
}

int db_names_check_folding(struct db *db, const struct db_open_options *options,
			   struct olhar_error *err)
{
	if (options && options->merge_names)
		return OLHAR_OK;
	struct clash_list lists[3] = { { 0 } };
	int status = clashes_find_all(db, lists, err);
	if (status == OLHAR_OK && (lists[0].count || lists[1].count || lists[2].count))
		status = refuse_clashes(db, lists, err);
	for (int kind = 0; kind < 3; kind++)
		clash_list_free(&lists[kind]);
	return status;
}

int db_names_merge_folding(struct db *db, const struct db_open_options *options,
			   struct olhar_error *err)
{
	struct clash_list lists[3] = { { 0 } };
	int status = clashes_find_all(db, lists, err);
	if (status == OLHAR_OK && lists[0].count + lists[1].count + lists[2].count &&
	    !(options && options->merge_names))
		status = refuse_clashes(db, lists, err);
	/* Films first: the characters of a film merged into another join
	 * that film's characters of the same folded name, so what is left
	 * of them has no observation to move. */
	if (status == OLHAR_OK)
		status = merge_groups(db, KIND_FILM, &lists[KIND_FILM], NULL,
				      options, err);
	if (status == OLHAR_OK)
		status = merge_groups(db, KIND_CHARACTER, &lists[KIND_CHARACTER],
				      &lists[KIND_FILM], options, err);
	if (status == OLHAR_OK)
		status = merge_groups(db, KIND_ANNOTATOR, &lists[KIND_ANNOTATOR],
				      NULL, options, err);
	for (int kind = 0; kind < 3; kind++)
		clash_list_free(&lists[kind]);
	return status;
}
