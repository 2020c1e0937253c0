/*
 * Annotators: listing them with what they logged, renaming, and merging
 * one into another (the observations move, each move kept in the
 * observation's history; renames and merges kept in annotator_history).
 * Names match as every name does: in any case and without accents.
 */
#include <stdlib.h>
#include <string.h>

#include "db/internal.h"

int db_annotator_each(struct db *db,
		      int (*visit)(const struct db_annotator *annotator,
				   void *data),
		      void *data, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT a.id, a.name, "
		       "count(o.id) FILTER (WHERE o.deleted = 0), "
		       "count(o.id) FILTER (WHERE o.deleted = 1), "
		       "count(DISTINCT o.scene_id) FILTER (WHERE o.deleted = 0), "
		       "count(DISTINCT s.film_id) FILTER (WHERE o.deleted = 0) "
		       "FROM annotator a LEFT JOIN observation o ON o.annotator_id "
		       "= a.id LEFT JOIN scene s ON s.id = o.scene_id "
		       "WHERE a.merged_into IS NULL GROUP BY a.id "
		       "HAVING a.name <> '' OR count(o.id) > 0 "
		       "ORDER BY a.folded, a.id",
		       &statement, err))
		return err->status;
	int status = OLHAR_OK, result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		struct db_annotator annotator;
		annotator.id = sqlite3_column_int64(statement, 0);
		annotator.name = db_column_strdup(statement, 1);
		annotator.observations = sqlite3_column_int64(statement, 2);
		annotator.deleted = sqlite3_column_int64(statement, 3);
		annotator.scenes = sqlite3_column_int64(statement, 4);
		annotator.films = sqlite3_column_int64(statement, 5);
		status = visit(&annotator, data);
		free(annotator.name);
		if (status != OLHAR_OK)
			break;
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = db_fail(db, "listing the annotators", err);
	sqlite3_finalize(statement);
	return status;
}

/* An annotator in use, found by folded name. */
struct found_annotator {
	bool found;
	int64_t id;
	char name[256];
	int64_t observations;      /* live and deleted */
};

/* Looks the annotator in use whose name folds as name does up. */
static int annotator_find(struct db *db, const char *name,
			  struct found_annotator *found, struct olhar_error *err)
{
	memset(found, 0, sizeof *found);
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT a.id, a.name, (SELECT count(*) FROM observation o "
		       "WHERE o.annotator_id = a.id) FROM annotator a WHERE "
		       "a.folded = ?1 AND a.merged_into IS NULL",
		       &statement, err))
		return err->status;
	char *folded = name_fold(name);
	db_bind_text(statement, 1, folded);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW) {
		found->found = true;
		found->id = sqlite3_column_int64(statement, 0);
		const unsigned char *stored = sqlite3_column_text(statement, 1);
		snprintf(found->name, sizeof found->name, "%s",
			 stored ? (const char *)stored : "");
		found->observations = sqlite3_column_int64(statement, 2);
	}
	sqlite3_finalize(statement);
	free(folded);
	if (result != SQLITE_ROW && result != SQLITE_DONE)
		return db_fail(db, "looking the annotator up", err);
	return OLHAR_OK;
}

/* The annotator a merged annotator's name means, through later merges:
 * *into its id (0 when no annotator merged into another is named so) and
 * its name into target[size]. */
static int merged_target(struct db *db, const char *name, int64_t *into,
			 char *target, size_t size, struct olhar_error *err)
{
	*into = 0;
	target[0] = '\0';
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT 1 FROM annotator WHERE folded = ?1 AND merged_into "
		       "IS NOT NULL",
		       &statement, err))
		return err->status;
	char *folded = name_fold(name);
	db_bind_text(statement, 1, folded);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result != SQLITE_ROW) {
		free(folded);
		return result == SQLITE_DONE ? OLHAR_OK
					     : db_fail(db, "looking the annotator up", err);
	}
	sqlite3_stmt *find;
	int status = db_statement(db, STATEMENT_ANNOTATOR_FIND, &find, err);
	if (status == OLHAR_OK) {
		db_bind_text(find, 1, folded);
		result = sqlite3_step(find);
		if (result == SQLITE_ROW)
			*into = sqlite3_column_int64(find, 0);
		sqlite3_reset(find);
		sqlite3_clear_bindings(find);
		if (result != SQLITE_ROW && result != SQLITE_DONE)
			status = db_fail(db, "looking the annotator up", err);
	}
	free(folded);
	if (status == OLHAR_OK && *into != 0)
		status = db_query_text_of(db, "SELECT name FROM annotator WHERE id = ?1",
					  *into, target, size, err);
	return status;
}

/* The error for an unknown annotator: the one it was merged into, or
 * else the nearest name. */
static int unknown_annotator(struct db *db, const char *name,
			     struct olhar_error *err)
{
	int64_t into;
	char target[256];
	if (merged_target(db, name, &into, target, sizeof target, err))
		return err->status;
	char shown[QUOTED_SIZE], other[QUOTED_SIZE];
	if (into != 0)
		return error_set(err, OLHAR_INVALID,
				 "%s is the name of an annotator merged into %s (id "
				 "%lld): its observations are that one's now (see "
				 "'olhar annotator list')",
				 text_quoted(name, shown), text_quoted(target, other),
				 (long long)into);
	return db_unknown_name(db, "annotator", name, "",
			       "SELECT name FROM annotator WHERE merged_into IS "
			       "NULL AND name <> '' ORDER BY folded",
			       0, err);
}

int db_annotator_find(struct db *db, const char *name, int64_t *id,
		      struct olhar_error *err)
{
	struct found_annotator found;
	if (annotator_find(db, name, &found, err))
		return err->status;
	if (!found.found)
		return unknown_annotator(db, name, err);
	*id = found.id;
	return OLHAR_OK;
}

int db_annotator_observations_move(struct db *db, int64_t from, int64_t to,
				   int64_t *moved, const char *doing,
				   struct olhar_error *err)
{
	char now[40];
	db_now(now);
	db_last_scene_forget(db);  /* what it knew of a scene may change */
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "UPDATE observation SET updated_at = ?1, annotator_id = ?2 "
		       "WHERE annotator_id = ?3",
		       &statement, err))
		return err->status;
	db_bind_text(statement, 1, now);
	sqlite3_bind_int64(statement, 2, to);
	sqlite3_bind_int64(statement, 3, from);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, doing, err);
	*moved += sqlite3_changes(db->handle);
	return OLHAR_OK;
}

/* Refuses new_name for annotator self when it is, in any case and
 * without accents, the name of an annotator merged into another one
 * (imports that name it find that one), or exactly the name of one merged
 * into self (names are unique): OLHAR_INVALID naming the one it finds, or
 * OLHAR_OK. Another spelling of a name merged into self is self's own. */
static int merged_name_kept(struct db *db, int64_t self, const char *new_name,
			    struct olhar_error *err)
{
	int64_t into;
	char name[256];
	if (merged_target(db, new_name, &into, name, sizeof name, err))
		return err->status;
	if (into == 0)
		return OLHAR_OK;
	if (into == self) {
		sqlite3_stmt *statement;
		if (db_prepare(db,
			       "SELECT 1 FROM annotator WHERE name = ?1 AND "
			       "merged_into IS NOT NULL",
			       &statement, err))
			return err->status;
		db_bind_text(statement, 1, new_name);
		int result = sqlite3_step(statement);
		sqlite3_finalize(statement);
		if (result == SQLITE_DONE)
			return OLHAR_OK;
		if (result != SQLITE_ROW)
			return db_fail(db, "looking the annotator up", err);
	}
	char shown[QUOTED_SIZE], target[QUOTED_SIZE];
	return error_set(err, OLHAR_INVALID,
			 "%s is the name of an annotator merged into %s (id %lld), "
			 "and stays so that imports naming it find that one; "
			 "choose another name",
			 text_quoted(new_name, shown), text_quoted(name, target),
			 (long long)into);
}

/* The body of db_annotator_rename, inside a transaction. */
static int annotator_rename(struct db *db, const char *old, const char *new_name,
			    bool merge, struct db_annotator_rename_result *result,
			    struct olhar_error *err)
{
	char shown[QUOTED_SIZE], other[QUOTED_SIZE];
	if (old[0] == '\0' || new_name[0] == '\0')
		return error_set(err, OLHAR_INVALID,
				 "an annotator's name must not be empty (to give "
				 "observations without one a name, use 'olhar "
				 "annotate edit ID annotator=NAME')");
	struct found_annotator from, to;
	if (annotator_find(db, old, &from, err))
		return err->status;
	if (!from.found)
		return unknown_annotator(db, old, err);
	if (annotator_find(db, new_name, &to, err))
		return err->status;
	result->id = from.id;
	if (!to.found || to.id == from.id) {
		/* A new name, or the same one spelt otherwise. */
		snprintf(result->into, sizeof result->into, "%s", new_name);
		result->unchanged = strcmp(from.name, new_name) == 0;
		if (result->unchanged)
			return OLHAR_OK;
		if (merged_name_kept(db, from.id, new_name, err))
			return err->status;
		return db_run_rename(db,
				     "UPDATE annotator SET name = ?1, folded = ?2 "
				     "WHERE id = ?3",
				     new_name, from.id, "renaming the annotator", err);
	}
	if (!merge)
		return error_set(err, OLHAR_INVALID,
				 "annotator %s already exists (id %lld, %lld "
				 "observation%s): names match in any case and "
				 "without accents; add --merge to move the %lld "
				 "observation%s of %s to it",
				 text_quoted(to.name, shown), (long long)to.id,
				 (long long)to.observations,
				 to.observations == 1 ? "" : "s",
				 (long long)from.observations,
				 from.observations == 1 ? "" : "s",
				 text_quoted(from.name, other));
	if (db_annotator_observations_move(db, from.id, to.id, &result->moved,
					   "renaming the annotator", err))
		return err->status;
	result->merged = true;
	result->id = to.id;
	snprintf(result->into, sizeof result->into, "%s", to.name);
	const int64_t ids[2] = { to.id, from.id };
	return db_run_ids(db, "UPDATE annotator SET merged_into = ?1 WHERE id = ?2",
			  ids, 2, NULL, "renaming the annotator", err);
}

int db_annotator_rename(struct db *db, const char *old, const char *new_name,
			bool merge, struct db_annotator_rename_result *result,
			struct olhar_error *err)
{
	memset(result, 0, sizeof *result);
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	int status = annotator_rename(db, old, new_name, merge, result, err);
	db_cache_clear(&db->annotators);
	return db_change_finish(db, own, status, err);
}

int db_annotator_name_at(struct db *db, int64_t id, const char *at, char **name,
			 struct olhar_error *err)
{
	*name = NULL;
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT coalesce((SELECT h.name FROM annotator_history h WHERE "
		       "h.annotator_id = ?1 AND h.changed_at > ?2 ORDER BY h.id LIMIT "
		       "1), a.name) FROM annotator a WHERE a.id = ?1",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, id);
	db_bind_text(statement, 2, at);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW)
		*name = db_column_strdup(statement, 0);
	sqlite3_finalize(statement);
	if (result == SQLITE_ROW)
		return OLHAR_OK;
	if (result == SQLITE_DONE)
		return error_set(err, OLHAR_INVALID, "no annotator with id %lld",
				 (long long)id);
	return db_fail(db, "reading the annotator's name", err);
}
