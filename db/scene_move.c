/*
 * Scenes found or made, and observations moved to another scene, as an
 * observation's insert or update, character merge, film merge and the
 * merge of names that fold alike do: the scene (made when there is none,
 * through the connection's cached statements), and the move itself,
 * which a new updated_at keeps in each observation's history.
 */
#include "db/internal.h"

/* Binds film, character, start and end to ?1..?4 of a scene statement. */
static void scene_bind(sqlite3_stmt *statement, int64_t film, int64_t character,
		       int64_t start_ms, int64_t end_ms)
{
	sqlite3_bind_int64(statement, 1, film);
	sqlite3_bind_int64(statement, 2, character);
	sqlite3_bind_int64(statement, 3, start_ms);
	sqlite3_bind_int64(statement, 4, end_ms);
}

int db_scene_new(struct db *db, int64_t film, int64_t character,
		 int64_t start_ms, int64_t end_ms, int64_t *id,
		 struct olhar_error *err)
{
	*id = 0;
	sqlite3_stmt *statement;
	if (db_statement(db, STATEMENT_SCENE_INSERT_NEW, &statement, err))
		return err->status;
	scene_bind(statement, film, character, start_ms, end_ms);
	int result = sqlite3_step(statement);
	sqlite3_reset(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, "adding the scene", err);
	if (sqlite3_changes(db->handle) == 1)
		*id = sqlite3_last_insert_rowid(db->handle);
	return OLHAR_OK;
}

int db_scene_in(struct db *db, int64_t film, int64_t character,
		int64_t start_ms, int64_t end_ms, int64_t *id, bool *created,
		struct olhar_error *err)
{
	if (created)
		*created = false;
	sqlite3_stmt *statement;
	if (db_statement(db, STATEMENT_SCENE_FIND, &statement, err))
		return err->status;
	scene_bind(statement, film, character, start_ms, end_ms);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW)
		*id = sqlite3_column_int64(statement, 0);
	sqlite3_reset(statement);
	if (result == SQLITE_ROW)
		return OLHAR_OK;
	if (result != SQLITE_DONE)
		return db_fail(db, "looking the scene up", err);
	if (db_statement(db, STATEMENT_SCENE_INSERT, &statement, err))
		return err->status;
	scene_bind(statement, film, character, start_ms, end_ms);
	result = sqlite3_step(statement);
	sqlite3_reset(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, "adding the scene", err);
	*id = sqlite3_last_insert_rowid(db->handle);
	if (created)
		*created = true;
	return OLHAR_OK;
}

int db_scene_observations_move(struct db *db, int64_t from, int64_t into,
			       const char *now, int64_t *moved,
			       struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "UPDATE observation SET updated_at = ?1, scene_id = ?2 "
		       "WHERE scene_id = ?3",
		       &statement, err))
		return err->status;
	db_bind_text(statement, 1, now);
	sqlite3_bind_int64(statement, 2, into);
	sqlite3_bind_int64(statement, 3, from);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, "moving the observations", err);
	*moved += sqlite3_changes(db->handle);
	return OLHAR_OK;
}
