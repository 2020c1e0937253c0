/*
 * Other titles of a film (film_alias: a translated title resolves to the
 * film, as an emotion's alias does to its state), and merging one film
 * into another: its observations move to the other's scenes, each move
 * kept in the observation's history, and the merge in the film's.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "db/internal.h"

/* True when the database has film aliases (schema/008_film_aliases.sql);
 * an older one read as it is has none. */
static bool has_aliases(struct db *db)
{
	int64_t count = 0;
	struct olhar_error ignored;
	if (db_query_integer(db,
			     "SELECT count(*) FROM sqlite_master WHERE type = "
			     "'table' AND name = 'film_alias'",
			     &count, &ignored))
		return false;
	return count > 0;
}

int db_film_by_alias(struct db *db, const char *folded, struct db_film *film,
		     bool *found, struct olhar_error *err)
{
	*found = false;
	if (!has_aliases(db))
		return OLHAR_OK;
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT f.id, f.title, f.year, f.studio, f.style, f.fps, "
		       "f.deleted, f.merged_into FROM film_alias a JOIN film f ON "
		       "f.id = a.film_id WHERE a.folded = ?1 AND f.deleted = 0 "
		       "AND f.merged_into IS NULL",
		       &statement, err))
		return err->status;
	db_bind_text(statement, 1, folded);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW) {
		db_film_from_row(statement, 0, film);
		*found = true;
	}
	sqlite3_finalize(statement);
	if (result != SQLITE_ROW && result != SQLITE_DONE)
		return db_fail(db, "looking the film's alias up", err);
	return OLHAR_OK;
}

/* The film alias whose folded form is folded: its text into *alias (a
 * new string) and its film's id, or *alias NULL when there is none. */
static int alias_find(struct db *db, const char *folded, char **alias,
		      int64_t *film_id, struct olhar_error *err)
{
	*alias = NULL;
	if (!has_aliases(db))
		return OLHAR_OK;
	sqlite3_stmt *statement;
	if (db_prepare(db, "SELECT alias, film_id FROM film_alias WHERE folded = ?1",
		       &statement, err))
		return err->status;
	db_bind_text(statement, 1, folded);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW) {
		*alias = db_column_strdup(statement, 0);
		*film_id = sqlite3_column_int64(statement, 1);
	}
	sqlite3_finalize(statement);
	if (result != SQLITE_ROW && result != SQLITE_DONE)
		return db_fail(db, "looking the film's alias up", err);
	return OLHAR_OK;
}

int db_film_alias_unused(struct db *db, const char *title,
			 struct olhar_error *err)
{
	char *folded = name_fold(title);
	char *alias = NULL;
	int64_t film_id = 0;
	int status = alias_find(db, folded, &alias, &film_id, err);
	free(folded);
	if (status != OLHAR_OK || alias == NULL)
		return status;
	struct db_film film;
	char shown[QUOTED_SIZE], named[QUOTED_SIZE];
	if (db_film_get(db, film_id, &film, err) == OLHAR_OK) {
		status = error_set(err, OLHAR_INVALID,
				   "%s is an alias of film %s (id %lld); see "
				   "'olhar film aliases'",
				   text_quoted(alias, shown),
				   text_quoted(film.title, named),
				   (long long)film.id);
		db_film_free(&film);
	}
	free(alias);
	return OLHAR_INVALID;
}

/* Inserts alias (its folded form folded) for film_id. */
static int alias_insert(struct db *db, const char *alias, const char *folded,
			int64_t film_id, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "INSERT INTO film_alias (folded, alias, film_id) VALUES "
		       "(?1, ?2, ?3)",
		       &statement, err))
		return err->status;
	db_bind_text(statement, 1, folded);
	db_bind_text(statement, 2, alias);
	sqlite3_bind_int64(statement, 3, film_id);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	return result == SQLITE_DONE ? OLHAR_OK
				     : db_fail(db, "adding the film's alias", err);
}

/* Fails unless the database can hold aliases: written by this olhar. */
static int aliases_needed(struct db *db, struct olhar_error *err)
{
	if (has_aliases(db))
		return OLHAR_OK;
	return error_set(err, OLHAR_IO,
			 "%s: this database is older than film aliases and is "
			 "read as it is; run 'olhar db init' where it can be "
			 "written to upgrade it",
			 db->path);
}

/* The body of db_film_alias_add, inside a transaction. */
static int alias_add(struct db *db, const char *alias, const char *title,
		     struct db_film *film, struct olhar_error *err)
{
	char shown[QUOTED_SIZE], named[QUOTED_SIZE];
	if (aliases_needed(db, err))
		return err->status;
	char *trimmed = text_trimmed(alias, strlen(alias));
	int status = OLHAR_OK;
	bool control = false;
	for (const unsigned char *p = (const unsigned char *)trimmed; *p; p++)
		control = control || *p < 0x20 || *p == 0x7F;
	if (trimmed[0] == '\0' || !utf8_valid(trimmed, strlen(trimmed)) || control)
		status = error_set(err, OLHAR_INVALID,
				   "alias: an alias is a title in UTF-8 text, not "
				   "empty and without control characters");
	if (status == OLHAR_OK)
		status = db_film_find(db, title, film, err);
	struct db_film same;
	if (status == OLHAR_OK &&
	    db_film_find(db, trimmed, &same, &(struct olhar_error){0}) == OLHAR_OK) {
		if (same.id == film->id)
			status = error_set(err, OLHAR_INVALID,
					   "%s already names film %s (id %lld)",
					   text_quoted(trimmed, shown),
					   text_quoted(film->title, named),
					   (long long)film->id);
		else
			status = error_set(err, OLHAR_INVALID,
					   "%s already names another film, %s (id "
					   "%lld); to join the two, use 'olhar film "
					   "merge'",
					   text_quoted(trimmed, shown),
					   text_quoted(same.title, named),
					   (long long)same.id);
		db_film_free(&same);
	}
	if (status == OLHAR_OK) {
		char *folded = name_fold(trimmed);
		status = alias_insert(db, trimmed, folded, film->id, err);
		free(folded);
	}
	free(trimmed);
	db_cache_clear(&db->films);
	return status;
}

int db_film_alias_add(struct db *db, const char *alias, const char *title,
		      struct db_film *film, struct olhar_error *err)
{
	memset(film, 0, sizeof *film);
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	int status = alias_add(db, alias, title, film, err);
	if (status != OLHAR_OK)
		db_film_free(film);
	return db_change_finish(db, own, status, err);
}

int db_film_alias_each(struct db *db, int64_t film_id,
		       int (*visit)(const char *alias, const struct db_film *film,
				    void *data),
		       void *data, struct olhar_error *err)
{
	if (!has_aliases(db))
		return OLHAR_OK;
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT f.id, f.title, f.year, f.studio, f.style, f.fps, "
		       "f.deleted, f.merged_into, a.alias FROM film_alias a JOIN "
		       "film f ON f.id = a.film_id WHERE f.deleted = 0 AND "
		       "f.merged_into IS NULL AND (?1 = 0 OR f.id = ?1) ORDER BY "
		       "f.folded, a.folded",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, film_id);
	int status = OLHAR_OK, result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		struct db_film film;
		db_film_from_row(statement, 0, &film);
		status = visit((const char *)sqlite3_column_text(statement, 8), &film,
			       data);
		db_film_free(&film);
		if (status != OLHAR_OK)
			break;
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = db_fail(db, "listing the films' aliases", err);
	sqlite3_finalize(statement);
	return status;
}

/* ---- merging ---- */

/* The folded name of character id into folded (a new string the caller
 * frees). */
static int character_folded(struct db *db, int64_t id, char **folded,
			    struct olhar_error *err)
{
	*folded = NULL;
	sqlite3_stmt *statement;
	if (db_prepare(db, "SELECT folded FROM character WHERE id = ?1", &statement,
		       err))
		return err->status;
	sqlite3_bind_int64(statement, 1, id);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW)
		*folded = db_column_strdup(statement, 0);
	sqlite3_finalize(statement);
	if (result != SQLITE_ROW)
		return db_fail(db, "looking the character up", err);
	return OLHAR_OK;
}

/* The character of film into that character from's name means there
 * (db_character_named: so named, or merged into), made when it has
 * none, into *id. */
static int character_in(struct db *db, int64_t into, int64_t from, int64_t *id,
			bool *made, struct olhar_error *err)
{
	*made = false;
	char *folded;
	if (character_folded(db, from, &folded, err))
		return err->status;
	int status = db_character_named(db, into, folded, id, err);
	free(folded);
	if (status != OLHAR_OK || *id != 0)
		return status;
	int64_t ids[2] = { into, from };
	if (db_run_ids(db,
		    "INSERT INTO character (film_id, name, folded) SELECT ?1, "
		    "name, folded FROM character WHERE id = ?2",
		    ids, 2, NULL, "adding the character", err))
		return err->status;
	*id = sqlite3_last_insert_rowid(db->handle);
	*made = true;
	return OLHAR_OK;
}

/* Marks every live character of film from merged into the character its
 * name means in film into, where into has one. */
static int characters_merged_into(struct db *db, int64_t from, int64_t into,
				  struct olhar_error *err)
{
	/* One character at a time, the query reset before its update, so
	 * that no scan of the table is under way while it changes. */
	sqlite3_stmt *next;
	if (db_prepare(db,
		       "SELECT id, folded FROM character WHERE film_id = ?1 AND "
		       "merged_into IS NULL AND id > ?2 ORDER BY id LIMIT 1",
		       &next, err))
		return err->status;
	int status = OLHAR_OK;
	int64_t last = 0;
	while (status == OLHAR_OK) {
		sqlite3_bind_int64(next, 1, from);
		sqlite3_bind_int64(next, 2, last);
		int step = sqlite3_step(next);
		char *folded = NULL;
		if (step == SQLITE_ROW) {
			last = sqlite3_column_int64(next, 0);
			folded = db_column_strdup(next, 1);
		}
		sqlite3_reset(next);
		if (step == SQLITE_DONE)
			break;
		if (step != SQLITE_ROW) {
			status = db_fail(db, "reading the film's characters", err);
			break;
		}
		int64_t ids[2] = { 0, last };
		status = db_character_named(db, into, folded, &ids[0], err);
		free(folded);
		if (status == OLHAR_OK && ids[0] != 0)
			status = db_run_ids(db,
					    "UPDATE character SET merged_into = ?1 "
					    "WHERE id = ?2",
					    ids, 2, NULL, "merging the characters", err);
	}
	sqlite3_finalize(next);
	return status;
}

/* A time of film from kept at the same frame at into's frame rate. */
static int64_t retimed(int64_t ms, double from_fps, double into_fps)
{
	return (int64_t)llround((double)ms * from_fps / into_fps);
}

/* Moves the observations of every scene of from to the scenes of into
 * with the same character (by folded name) and times (retimed when
 * asked), each move kept in the observation's history. */
static int move_scenes(struct db *db, const struct db_film *from,
		       const struct db_film *into, bool retime,
		       struct db_film_merge_result *result,
		       struct olhar_error *err)
{
	sqlite3_stmt *scenes;
	if (db_prepare(db,
		       "SELECT id, character_id, start_ms, end_ms FROM scene WHERE "
		       "film_id = ?1 AND EXISTS (SELECT 1 FROM observation o "
		       "WHERE o.scene_id = scene.id) ORDER BY id",
		       &scenes, err))
		return err->status;
	sqlite3_bind_int64(scenes, 1, from->id);
	char now[40];
	db_now(now);
	int status = OLHAR_OK, step;
	while (status == OLHAR_OK && (step = sqlite3_step(scenes)) == SQLITE_ROW) {
		int64_t scene = sqlite3_column_int64(scenes, 0);
		int64_t character = sqlite3_column_int64(scenes, 1);
		int64_t start = sqlite3_column_int64(scenes, 2);
		int64_t end = sqlite3_column_int64(scenes, 3);
		if (retime) {
			start = retimed(start, from->fps, into->fps);
			end = retimed(end, from->fps, into->fps);
		}
		int64_t target_character = 0, target = 0;
		bool made;
		status = character_in(db, into->id, character, &target_character,
				      &made, err);
		if (status == OLHAR_OK && made)
			result->characters_added++;
		if (status == OLHAR_OK)
			status = db_scene_in(db, into->id, target_character, start,
					     end, &target, NULL, err);
		if (status == OLHAR_OK)
			status = db_scene_observations_move(db, scene, target, now,
							    &result->observations,
							    err);
	}
	if (status == OLHAR_OK && step != SQLITE_DONE)
		status = db_fail(db, "reading the film's scenes", err);
	sqlite3_finalize(scenes);
	return status;
}

/* The body of db_film_merge, inside a transaction. */
static int film_merge(struct db *db, int64_t from_id, int64_t into_id,
		      bool retime, struct db_film_merge_result *result,
		      struct olhar_error *err)
{
	char shown[QUOTED_SIZE], other[QUOTED_SIZE];
	if (aliases_needed(db, err))
		return err->status;
	struct db_film from, into;
	if (db_film_get(db, from_id, &from, err))
		return err->status;
	if (db_film_get(db, into_id, &into, err)) {
		db_film_free(&from);
		return err->status;
	}
	int status = OLHAR_OK;
	if (from.id == into.id)
		status = error_set(err, OLHAR_INVALID,
				   "%s and %s are the same film (id %lld)",
				   text_quoted(from.title, shown),
				   text_quoted(into.title, other),
				   (long long)from.id);
	if (status == OLHAR_OK && from.fps != into.fps && !retime) {
		char a[NUMBER_TEXT_SIZE], b[NUMBER_TEXT_SIZE];
		number_format_shortest(from.fps, a);
		number_format_shortest(into.fps, b);
		status = error_set(err, OLHAR_INVALID,
				   "film %s is at %s fps and %s at %s fps: add "
				   "--retime to keep each time's frame (times "
				   "counted in frames of %s fps), or first give "
				   "%s the fps of %s with 'olhar film edit' to keep "
				   "the times as they are",
				   text_quoted(from.title, shown), a,
				   text_quoted(into.title, other), b, a,
				   text_quoted(from.title, shown),
				   text_quoted(into.title, other));
	}
	result->retimed = status == OLHAR_OK && from.fps != into.fps;
	if (status == OLHAR_OK)
		status = move_scenes(db, &from, &into, result->retimed, result, err);
	int64_t ids[2] = { into.id, from.id };
	/* The characters of from are those of into now. */
	if (status == OLHAR_OK)
		status = characters_merged_into(db, from.id, into.id, err);
	if (status == OLHAR_OK)
		status = db_run_ids(db,
				 "UPDATE film_alias SET film_id = ?1 WHERE film_id = ?2",
				 ids, 2, NULL, "moving the film's aliases", err);
	if (status == OLHAR_OK)
		status = db_run_ids(db, "UPDATE film SET merged_into = ?1 WHERE id = ?2",
				 ids, 2, NULL, "merging the film", err);
	/* from's title names into from now on. */
	if (status == OLHAR_OK) {
		char *folded = name_fold(from.title);
		status = alias_insert(db, from.title, folded, into.id, err);
		free(folded);
	}
	if (status == OLHAR_OK) {
		snprintf(result->from, sizeof result->from, "%s", from.title);
		snprintf(result->into, sizeof result->into, "%s", into.title);
		result->into_id = into.id;
	}
	db_film_free(&from);
	db_film_free(&into);
	db_cache_clear(&db->films);
	db_cache_clear(&db->characters);
	db->last_scene.id = 0;
	return status;
}

int db_film_merge(struct db *db, int64_t from, int64_t into, bool retime,
		  struct db_film_merge_result *result, struct olhar_error *err)
{
	memset(result, 0, sizeof *result);
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	int status = film_merge(db, from, into, retime, result, err);
	return db_change_finish(db, own, status, err);
}
