/*
 * Characters: listing them with what was logged of them, renaming one,
 * and merging one into another of the same film (one annotator's
 * "Kaonashi" is another's "No-Face"): the observations move to the
 * other's scenes, each move kept in the observation's history. Names
 * match as every name does: in any case and without accents.
 */
#include <stdlib.h>
#include <string.h>

#include "db/internal.h"

int db_character_each(struct db *db, int64_t film_id,
		      int (*visit)(const struct db_character *character,
				   void *data),
		      void *data, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT c.id, f.id, f.title, c.name, "
		       "count(o.id) FILTER (WHERE o.deleted = 0), "
		       "count(DISTINCT o.scene_id) FILTER (WHERE o.deleted = 0), "
		       "count(DISTINCT o.annotator_id) FILTER (WHERE o.deleted = 0 "
		       "AND a.name <> '') "
		       "FROM character c JOIN film f ON f.id = c.film_id "
		       "LEFT JOIN scene s ON s.character_id = c.id "
		       "LEFT JOIN observation o ON o.scene_id = s.id "
		       "LEFT JOIN annotator a ON a.id = o.annotator_id "
		       "WHERE c.merged_into IS NULL AND f.deleted = 0 AND "
		       "f.merged_into IS NULL AND (?1 = 0 OR f.id = ?1) "
		       "GROUP BY c.id HAVING c.name <> '' OR count(o.id) > 0 "
		       "ORDER BY f.folded, c.folded, c.id",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, film_id);
	int status = OLHAR_OK, result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		struct db_character character;
		character.id = sqlite3_column_int64(statement, 0);
		character.film_id = sqlite3_column_int64(statement, 1);
		character.film = db_column_strdup(statement, 2);
		character.name = db_column_strdup(statement, 3);
		character.observations = sqlite3_column_int64(statement, 4);
		character.scenes = sqlite3_column_int64(statement, 5);
		character.annotators = sqlite3_column_int64(statement, 6);
		status = visit(&character, data);
		free(character.film);
		free(character.name);
		if (status != OLHAR_OK)
			break;
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = db_fail(db, "listing the characters", err);
	sqlite3_finalize(statement);
	return status;
}

/* The characters in use named name (folded) in film_id, or in any film
 * when film_id is 0: how many, and the first one's id, name and film. */
struct found_character {
	int count;
	int64_t id, film_id;
	char name[256], film[256];
};

/* Looks the characters named so up. */
static int character_find(struct db *db, int64_t film_id, const char *name,
			  struct found_character *found, struct olhar_error *err)
{
	memset(found, 0, sizeof *found);
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT c.id, c.name, f.id, f.title FROM character c JOIN "
		       "film f ON f.id = c.film_id WHERE c.folded = ?1 AND "
		       "c.merged_into IS NULL AND f.deleted = 0 AND f.merged_into "
		       "IS NULL AND (?2 = 0 OR f.id = ?2) ORDER BY f.folded",
		       &statement, err))
		return err->status;
	char *folded = name_fold(name);
	db_bind_text(statement, 1, folded);
	sqlite3_bind_int64(statement, 2, film_id);
	int result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		if (found->count++ > 0)
			continue;
		found->id = sqlite3_column_int64(statement, 0);
		const unsigned char *stored = sqlite3_column_text(statement, 1);
		snprintf(found->name, sizeof found->name, "%s",
			 stored ? (const char *)stored : "");
		found->film_id = sqlite3_column_int64(statement, 2);
		stored = sqlite3_column_text(statement, 3);
		snprintf(found->film, sizeof found->film, "%s",
			 stored ? (const char *)stored : "");
	}
	sqlite3_finalize(statement);
	free(folded);
	if (result != SQLITE_DONE)
		return db_fail(db, "looking the character up", err);
	return OLHAR_OK;
}

/* The films (film_id's, or every film) where a character merged into
 * another is named so: *films how many, *film the first by title (0 when
 * none) and its title into title[size]. */
static int merged_films(struct db *db, int64_t film_id, const char *folded,
			int64_t *films, int64_t *film, char *title, size_t size,
			struct olhar_error *err)
{
	*films = *film = 0;
	title[0] = '\0';
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT DISTINCT f.id, f.title FROM character c JOIN film f "
		       "ON f.id = c.film_id WHERE c.folded = ?1 AND c.merged_into IS "
		       "NOT NULL AND f.deleted = 0 AND f.merged_into IS NULL AND (?2 "
		       "= 0 OR f.id = ?2) ORDER BY f.folded",
		       &statement, err))
		return err->status;
	db_bind_text(statement, 1, folded);
	sqlite3_bind_int64(statement, 2, film_id);
	int result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		if ((*films)++ > 0)
			continue;
		*film = sqlite3_column_int64(statement, 0);
		const unsigned char *stored = sqlite3_column_text(statement, 1);
		snprintf(title, size, "%s", stored ? (const char *)stored : "");
	}
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, "looking the character up", err);
	return OLHAR_OK;
}

/* The live character the folded name means in film (db_character_named)
 * into *into (0: none), its name into target[size]. */
static int character_named_text(struct db *db, int64_t film, const char *folded,
				int64_t *into, char *target, size_t size,
				struct olhar_error *err)
{
	target[0] = '\0';
	if (db_character_named(db, film, folded, into, err))
		return err->status;
	if (*into == 0)
		return OLHAR_OK;
	return db_query_text_of(db, "SELECT name FROM character WHERE id = ?1",
				*into, target, size, err);
}

/* The live character the name of a character of film merged into another
 * means (along later merges): *into its id, 0 when no character of the
 * film merged into another is so named, and its name into target[size]. */
static int merged_target(struct db *db, int64_t film, const char *folded,
			 int64_t *into, char *target, size_t size,
			 struct olhar_error *err)
{
	*into = 0;
	target[0] = '\0';
	int64_t films, found;
	char title[256];
	if (merged_films(db, film, folded, &films, &found, title, sizeof title, err))
		return err->status;
	if (films == 0)
		return OLHAR_OK;
	return character_named_text(db, film, folded, into, target, size, err);
}

/* The error for a character not found, in film_id (0: in every film):
 * the one a character so named was merged into, or else the nearest name
 * of the film (or of every film). */
static int unknown_character(struct db *db, int64_t film_id, const char *name,
			     struct olhar_error *err)
{
	char *folded = name_fold(name);
	int64_t films, film, into = 0;
	char title[256], target[256];
	int status = merged_films(db, film_id, folded, &films, &film, title,
				  sizeof title, err);
	if (status == OLHAR_OK && films == 1)
		status = character_named_text(db, film, folded, &into, target,
					      sizeof target, err);
	free(folded);
	if (status != OLHAR_OK)
		return status;
	char shown[QUOTED_SIZE], other[QUOTED_SIZE], quoted_title[QUOTED_SIZE];
	if (films > 1)
		return error_set(err, OLHAR_INVALID,
				 "%s is the name of characters merged into others "
				 "in %lld films; say which with --film F",
				 text_quoted(name, shown), (long long)films);
	if (into != 0)
		return error_set(err, OLHAR_INVALID,
				 "in film %s, %s is the name of a character merged "
				 "into %s (id %lld): its observations are that one's "
				 "now (see 'olhar character list')",
				 text_quoted(title, quoted_title),
				 text_quoted(name, shown), text_quoted(target, other),
				 (long long)into);
	struct strbuf where = {0};
	if (film_id != 0) {
		status = db_query_text_of(db, "SELECT title FROM film WHERE id = ?1",
					  film_id, title, sizeof title, err);
		if (status != OLHAR_OK)
			return status;
		strbuf_printf(&where, " in film %s", text_quoted(title, quoted_title));
	}
	status = db_unknown_name(db, "character", name, where.data ? where.data : "",
				 "SELECT DISTINCT c.name FROM character c JOIN film f "
				 "ON f.id = c.film_id WHERE c.merged_into IS NULL AND "
				 "c.name <> '' AND f.deleted = 0 AND f.merged_into IS "
				 "NULL AND (?1 = 0 OR f.id = ?1) ORDER BY c.folded",
				 film_id, err);
	strbuf_free(&where);
	return status;
}

int db_character_find(struct db *db, int64_t film_id, const char *name,
		      int64_t *id, struct olhar_error *err)
{
	struct found_character found;
	if (character_find(db, film_id, name, &found, err))
		return err->status;
	if (found.count == 0)
		return unknown_character(db, film_id, name, err);
	*id = found.id;
	return OLHAR_OK;
}

/* Finds the one character old names (in film_id, or in the one film that
 * has it), for a rename or merge. */
static int character_one(struct db *db, int64_t film_id, const char *old,
			 struct found_character *found, struct olhar_error *err)
{
	char shown[QUOTED_SIZE];
	if (character_find(db, film_id, old, found, err))
		return err->status;
	if (found->count == 0)
		return unknown_character(db, film_id, old, err);
	if (found->count > 1)
		return error_set(err, OLHAR_INVALID,
				 "character %s is in %d films; say which with "
				 "--film F (see 'olhar character list')",
				 text_quoted(old, shown), found->count);
	return OLHAR_OK;
}

/* Moves every observation of character from to the scene of character
 * into with the same times (made when there is none), each move kept in
 * the observation's history; *moved counts them. */
static int move_observations(struct db *db, int64_t film, int64_t from,
			     int64_t into, int64_t *moved,
			     struct olhar_error *err)
{
	sqlite3_stmt *scenes;
	if (db_prepare(db,
		       "SELECT id, start_ms, end_ms FROM scene WHERE film_id = ?1 "
		       "AND character_id = ?2 AND EXISTS (SELECT 1 FROM observation "
		       "o WHERE o.scene_id = scene.id) ORDER BY id",
		       &scenes, err))
		return err->status;
	sqlite3_bind_int64(scenes, 1, film);
	sqlite3_bind_int64(scenes, 2, from);
	char now[40];
	db_now(now);
	int status = OLHAR_OK, step;
	while (status == OLHAR_OK && (step = sqlite3_step(scenes)) == SQLITE_ROW) {
		int64_t scene = sqlite3_column_int64(scenes, 0);
		int64_t target = 0;
		status = db_scene_in(db, film, into, sqlite3_column_int64(scenes, 1),
				     sqlite3_column_int64(scenes, 2), &target, NULL, err);
		if (status == OLHAR_OK)
			status = db_scene_observations_move(db, scene, target, now,
							    moved, err);
	}
	if (status == OLHAR_OK && step != SQLITE_DONE)
		status = db_fail(db, "reading the character's scenes", err);
	sqlite3_finalize(scenes);
	return status;
}

/* Refuses new_name for character self of the film when it is, in any
 * case and without accents, the name of a character of the film merged
 * into another one (imports that name it find that one), or exactly the
 * name of one merged into self (names are unique in a film):
 * OLHAR_INVALID naming the one it finds, or OLHAR_OK. Another spelling of
 * a name merged into self is self's own. */
static int merged_name_kept(struct db *db, int64_t film_id, const char *film,
			    int64_t self, const char *new_name,
			    struct olhar_error *err)
{
	char *folded = name_fold(new_name);
	int64_t into;
	char name[256];
	int status = merged_target(db, film_id, folded, &into, name, sizeof name,
				   err);
	free(folded);
	if (status != OLHAR_OK || into == 0)
		return status;
	if (into == self) {
		sqlite3_stmt *statement;
		if (db_prepare(db,
			       "SELECT 1 FROM character WHERE film_id = ?1 AND name "
			       "= ?2 AND merged_into IS NOT NULL",
			       &statement, err))
			return err->status;
		sqlite3_bind_int64(statement, 1, film_id);
		db_bind_text(statement, 2, new_name);
		int result = sqlite3_step(statement);
		sqlite3_finalize(statement);
		if (result == SQLITE_DONE)
			return OLHAR_OK;
		if (result != SQLITE_ROW)
			return db_fail(db, "looking the character up", err);
	}
	char shown[QUOTED_SIZE], other[QUOTED_SIZE], target[QUOTED_SIZE];
	return error_set(err, OLHAR_INVALID,
			 "in film %s, %s is the name of a character merged into "
			 "%s (id %lld), and stays so that imports naming it find "
			 "that one; choose another name",
			 text_quoted(film, shown), text_quoted(new_name, other),
			 text_quoted(name, target), (long long)into);
}

/* The body of db_character_rename, inside a transaction. */
static int character_rename(struct db *db, int64_t film_id, const char *old,
			    const char *new_name, bool merge,
			    struct db_character_change *result,
			    struct olhar_error *err)
{
	char shown[QUOTED_SIZE], other[QUOTED_SIZE];
	if (old[0] == '\0' || new_name[0] == '\0')
		return error_set(err, OLHAR_INVALID,
				 "a character's name must not be empty (to give "
				 "observations without one a character, use "
				 "'olhar annotate edit ID character=NAME')");
	struct found_character from, to;
	if (character_one(db, film_id, old, &from, err))
		return err->status;
	if (character_find(db, from.film_id, new_name, &to, err))
		return err->status;
	snprintf(result->film, sizeof result->film, "%s", from.film);
	snprintf(result->from, sizeof result->from, "%s", from.name);
	result->id = from.id;
	if (merge) {
		if (to.count == 0)
			return unknown_character(db, from.film_id, new_name, err);
		if (to.id == from.id)
			return error_set(err, OLHAR_INVALID,
					 "%s and %s are the same character",
					 text_quoted(old, shown),
					 text_quoted(new_name, other));
		if (move_observations(db, from.film_id, from.id, to.id,
				      &result->moved, err))
			return err->status;
		result->merged = true;
		result->id = to.id;
		snprintf(result->into, sizeof result->into, "%s", to.name);
		const int64_t ids[2] = { to.id, from.id };
		return db_run_ids(db,
				  "UPDATE character SET merged_into = ?1 WHERE id = ?2",
				  ids, 2, NULL, "changing the character", err);
	}
	if (to.count && to.id != from.id)
		return error_set(err, OLHAR_INVALID,
				 "film %s already has a character %s (names match "
				 "in any case and without accents); to make the two "
				 "one, use 'olhar character merge %s %s'",
				 text_quoted(from.film, shown),
				 text_quoted(to.name, other), from.name, to.name);
	snprintf(result->into, sizeof result->into, "%s", new_name);
	result->unchanged = strcmp(from.name, new_name) == 0;
	if (result->unchanged)
		return OLHAR_OK;
	if (merged_name_kept(db, from.film_id, from.film, from.id, new_name, err))
		return err->status;
	return db_run_rename(db,
			     "UPDATE character SET name = ?1, folded = ?2 WHERE id = ?3",
			     new_name, from.id, "changing the character", err);
}

int db_character_rename(struct db *db, int64_t film_id, const char *old,
			const char *new_name, bool merge,
			struct db_character_change *result,
			struct olhar_error *err)
{
	memset(result, 0, sizeof *result);
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	int status = character_rename(db, film_id, old, new_name, merge, result,
				      err);
	db_cache_clear(&db->characters);
	db->last_scene.id = 0;
	return db_change_finish(db, own, status, err);
}
