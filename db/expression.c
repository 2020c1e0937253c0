/*
 * The behavioural database: expressions (authored or compiled GDL text per
 * affective state) and compiled behaviour parameter sets.
 */
#include <stdlib.h>
#include <string.h>

#include "db/internal.h"

static const char *const source_names[] = { "authored", "compiled" };

void db_expression_free(struct db_expression *expression)
{
	free(expression->name);
	free(expression->gdl);
	free(expression->updated_at);
	free(expression->statistics);
	memset(expression, 0, sizeof *expression);
}

int db_expression_put(struct db *db, const struct db_expression *expression,
		      struct olhar_error *err)
{
	int64_t emotion;
	if (db_emotion_lookup(db, expression->name, &emotion, NULL, err))
		return err->status;
	if (expression->gdl == NULL || expression->gdl[0] == '\0')
		return error_set(err, OLHAR_INVALID,
				 "expression '%s': the GDL text is empty",
				 expression->name);
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	char now[40];
	db_now(now);
	sqlite3_stmt *statement;
	int status = db_prepare(db,
				"INSERT INTO expression (emotion_id, source, gdl, "
				"updated_at, statistics) VALUES (?1, ?2, ?3, ?4, ?5) "
				"ON CONFLICT (emotion_id, source) DO UPDATE SET "
				"gdl = excluded.gdl, updated_at = excluded.updated_at, "
				"statistics = excluded.statistics",
				&statement, err);
	if (status == OLHAR_OK) {
		sqlite3_bind_int64(statement, 1, emotion);
		db_bind_text(statement, 2, source_names[expression->source]);
		db_bind_text(statement, 3, expression->gdl);
		sqlite3_bind_text(statement, 4, now, -1, SQLITE_TRANSIENT);
		db_bind_text(statement, 5, expression->statistics);
		if (sqlite3_step(statement) != SQLITE_DONE)
			status = db_fail(db, "storing the expression", err);
		sqlite3_finalize(statement);
	}
	return db_change_finish(db, own, status, err);
}

/* Fills expression from a row of name, source, gdl, updated_at,
 * statistics. */
static void expression_from_row(sqlite3_stmt *row,
				struct db_expression *expression)
{
	expression->name = db_column_strdup(row, 0);
	const char *source = (const char *)sqlite3_column_text(row, 1);
	expression->source = source && strcmp(source, "compiled") == 0
				     ? DB_SOURCE_COMPILED
				     : DB_SOURCE_AUTHORED;
	expression->gdl = db_column_strdup(row, 2);
	expression->updated_at = db_column_strdup(row, 3);
	expression->statistics = sqlite3_column_type(row, 4) == SQLITE_NULL
					 ? NULL
					 : db_column_strdup(row, 4);
}

int db_expression_get(struct db *db, const char *name,
		      enum db_expression_source source,
		      struct db_expression *expression, bool *found,
		      struct olhar_error *err)
{
	memset(expression, 0, sizeof *expression);
	*found = false;
	int64_t emotion;
	if (db_emotion_lookup(db, name, &emotion, NULL, err))
		return err->status;
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT e.name, x.source, x.gdl, x.updated_at, x.statistics "
		       "FROM expression x JOIN emotion e ON e.id = x.emotion_id "
		       "WHERE x.emotion_id = ?1 AND x.source = ?2",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, emotion);
	db_bind_text(statement, 2, source_names[source]);
	int result = sqlite3_step(statement);
	int status = OLHAR_OK;
	if (result == SQLITE_ROW) {
		expression_from_row(statement, expression);
		*found = true;
	} else if (result != SQLITE_DONE) {
		status = db_fail(db, "reading the expression", err);
	}
	sqlite3_finalize(statement);
	return status;
}

int db_expression_each(struct db *db,
		       int (*visit)(const struct db_expression *expression,
				    void *data),
		       void *data, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT e.name, x.source, x.gdl, x.updated_at, x.statistics "
		       "FROM expression x JOIN emotion e ON e.id = x.emotion_id "
		       "ORDER BY e.name, x.source",
		       &statement, err))
		return err->status;
	int status = OLHAR_OK, result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		struct db_expression expression;
		expression_from_row(statement, &expression);
		status = visit(&expression, data);
		db_expression_free(&expression);
		if (status != OLHAR_OK)
			break;
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = db_fail(db, "listing the expressions", err);
	sqlite3_finalize(statement);
	return status;
}

void db_behaviour_params_free(struct db_behaviour_params *params)
{
	free(params->emotion);
	free(params->behaviour);
	memset(params, 0, sizeof *params);
}

int db_behaviour_params_put(struct db *db,
			    const struct db_behaviour_params *params,
			    struct olhar_error *err)
{
	int64_t emotion;
	if (db_emotion_lookup(db, params->emotion, &emotion, NULL, err))
		return err->status;
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	sqlite3_stmt *statement;
	int status = db_prepare(
		db,
		"INSERT OR REPLACE INTO behaviour_params (emotion_id, behaviour, "
		"w_left, w_up_left, w_up, w_up_right, w_right, w_down_right, w_down, "
		"w_down_left, magnitude_scale, interval_scale, mutual, observations, "
		"direction_observations, support) VALUES (?1, ?2, ?3, ?4, ?5, ?6, "
		"?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
		&statement, err);
	if (status == OLHAR_OK) {
		sqlite3_bind_int64(statement, 1, emotion);
		db_bind_text(statement, 2, params->behaviour);
		for (int i = 0; i < 8; i++)
			sqlite3_bind_double(statement, 3 + i, params->directions[i]);
		sqlite3_bind_double(statement, 11, params->magnitude_scale);
		sqlite3_bind_double(statement, 12, params->interval_scale);
		sqlite3_bind_double(statement, 13, params->mutual);
		sqlite3_bind_int64(statement, 14, params->observations);
		sqlite3_bind_int64(statement, 15, params->direction_observations);
		sqlite3_bind_double(statement, 16, params->support);
		if (sqlite3_step(statement) != SQLITE_DONE)
			status = db_fail(db, "storing the behaviour parameters", err);
		sqlite3_finalize(statement);
	}
	return db_change_finish(db, own, status, err);
}

int db_compiled_clear(struct db *db, struct olhar_error *err)
{
	if (!db_in_transaction(db))
		return error_set(err, OLHAR_IO,
				 "%s: clearing compiled expressions needs an open "
				 "transaction",
				 db->path);
	if (db_exec(db, "DELETE FROM expression WHERE source = 'compiled'",
		    "clearing the compiled expressions", err) ||
	    db_exec(db, "DELETE FROM behaviour_params",
		    "clearing the behaviour parameters", err))
		return err->status;
	return OLHAR_OK;
}
