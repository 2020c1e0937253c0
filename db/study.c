/*
 * The perception studies' rows (schema/004_study.sql): the studies made,
 * the sessions imported and their answers. study/ decides what they mean;
 * this file only keeps them.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "db/internal.h"

void db_study_free(struct db_study *study)
{
	free(study->name);
	free(study->fingerprint);
	free(study->source);
	free(study->plan);
	memset(study, 0, sizeof *study);
}

/* True when the database has the study tables (a read-only database of
 * an older schema, read as it is, has none). */
static int has_study_tables(struct db *db, bool *has, struct olhar_error *err)
{
	int64_t count = 0;
	if (db_query_integer(db, "SELECT count(*) FROM sqlite_master WHERE "
				 "type = 'table' AND name = 'study'",
			     &count, err))
		return err->status;
	*has = count > 0;
	return OLHAR_OK;
}

/* Reads the row statement stands on into *study. */
static void read_study_row(sqlite3_stmt *statement, struct db_study *study)
{
	study->id = sqlite3_column_int64(statement, 0);
	study->name = db_column_strdup(statement, 1);
	study->fingerprint = db_column_strdup(statement, 2);
	study->source = db_column_strdup(statement, 3);
	study->plan = db_column_strdup(statement, 4);
	study->sessions = sqlite3_column_int(statement, 5);
	study->imported = sqlite3_column_int64(statement, 6);
}

#define STUDY_COLUMNS                                                          \
	"SELECT id, name, fingerprint, source, plan, sessions, (SELECT count(*) " \
	"FROM study_session WHERE study_session.study = study.id) FROM study "

int db_study_get(struct db *db, const char *name, struct db_study *study,
		 bool *found, struct olhar_error *err)
{
	memset(study, 0, sizeof *study);
	*found = false;
	bool has = false;
	if (has_study_tables(db, &has, err))
		return err->status;
	if (!has)
		return OLHAR_OK;
	sqlite3_stmt *statement;
	if (db_prepare(db, name ? STUDY_COLUMNS "WHERE name = ?1"
				: STUDY_COLUMNS "ORDER BY name",
		       &statement, err))
		return err->status;
	if (name)
		db_bind_text(statement, 1, name);
	int status = OLHAR_OK, result;
	struct strbuf names = { 0 };
	size_t count = 0;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		if (count == 0)
			read_study_row(statement, study);
		strbuf_printf(&names, "%s%s", count ? ", " : "",
			      (const char *)sqlite3_column_text(statement, 1));
		count++;
	}
	if (result != SQLITE_DONE)
		status = db_fail(db, "reading the studies", err);
	sqlite3_finalize(statement);
	if (status == OLHAR_OK && count > 1)
		status = error_set(err, OLHAR_USAGE,
				   "the database holds %zu studies (%s); name one "
				   "with --study NAME",
				   count, names.data);
	strbuf_free(&names);
	if (status != OLHAR_OK || count == 0) {
		db_study_free(study);
		return status;
	}
	*found = true;
	return OLHAR_OK;
}

int db_study_names(struct db *db, struct strbuf *names, struct olhar_error *err)
{
	bool has = false;
	if (has_study_tables(db, &has, err))
		return err->status;
	if (!has)
		return OLHAR_OK;
	sqlite3_stmt *statement;
	if (db_prepare(db, "SELECT name FROM study ORDER BY name", &statement, err))
		return err->status;
	int result, count = 0;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		/* A database from elsewhere may name a study with anything:
		 * shown as a terminal should show it. */
		const char *name = (const char *)sqlite3_column_text(statement, 0);
		if (count++)
			strbuf_append(names, ", ");
		strbuf_append_printable(names, name ? name : "",
					name ? strlen(name) : 0);
	}
	int status = result == SQLITE_DONE ? OLHAR_OK
					   : db_fail(db, "reading the studies", err);
	sqlite3_finalize(statement);
	return status;
}

int db_study_put(struct db *db, const struct db_study *study, bool *registered,
		 struct olhar_error *err)
{
	*registered = false;
	if (db_begin(db, err))
		return err->status;
	struct db_study old;
	bool found;
	int status = db_study_get(db, study->name, &old, &found, err);
	char now[40];
	db_now(now);
	sqlite3_stmt *statement = NULL;
	if (status == OLHAR_OK && found && strcmp(old.fingerprint, study->fingerprint) == 0) {
		db_study_free(&old);
		return db_change_finish(db, true, OLHAR_OK, err);
	}
	if (status == OLHAR_OK && found && old.imported > 0)
		status = error_set(err, OLHAR_INVALID,
				   "the database holds the answers of %lld "
				   "session%s of another version of study \"%s\" "
				   "(fingerprint %.12s, this file's is %.12s); "
				   "give the changed study another name (Study.name) "
				   "so that the answers of each version stay apart",
				   (long long)old.imported, old.imported == 1 ? "" : "s",
				   study->name, old.fingerprint, study->fingerprint);
	if (status == OLHAR_OK)
		status = db_prepare(db, found
				? "UPDATE study SET fingerprint = ?2, source = ?3, "
				  "plan = ?4, sessions = ?5, made_at = ?6 WHERE name = ?1"
				: "INSERT INTO study (name, fingerprint, source, plan, "
				  "sessions, made_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
				&statement, err);
	if (found)
		db_study_free(&old);
	if (status == OLHAR_OK) {
		db_bind_text(statement, 1, study->name);
		db_bind_text(statement, 2, study->fingerprint);
		db_bind_text(statement, 3, study->source);
		db_bind_text(statement, 4, study->plan);
		sqlite3_bind_int(statement, 5, study->sessions);
		sqlite3_bind_text(statement, 6, now, -1, SQLITE_TRANSIENT);
		if (sqlite3_step(statement) != SQLITE_DONE)
			status = db_fail(db, "recording the study", err);
		else
			*registered = true;
	}
	sqlite3_finalize(statement);
	return db_change_finish(db, true, status, err);
}

int db_study_session_find(struct db *db, int64_t study, int session,
			  char **file, char **imported_at, bool *found,
			  struct olhar_error *err)
{
	*found = false;
	sqlite3_stmt *statement;
	if (db_prepare(db, "SELECT file, imported_at FROM study_session WHERE "
			   "study = ?1 AND session = ?2",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, study);
	sqlite3_bind_int(statement, 2, session);
	int status = OLHAR_OK, result = sqlite3_step(statement);
	if (result == SQLITE_ROW) {
		*found = true;
		*file = db_column_strdup(statement, 0);
		*imported_at = db_column_strdup(statement, 1);
	} else if (result != SQLITE_DONE) {
		status = db_fail(db, "reading the sessions", err);
	}
	sqlite3_finalize(statement);
	return status;
}

int db_study_session_add(struct db *db, const struct db_study_session *session,
			 int64_t *id, struct olhar_error *err)
{
	char now[40];
	db_now(now);
	sqlite3_stmt *statement;
	if (db_prepare(db, "INSERT INTO study_session (study, session, participant, "
			   "started_at, finished_at, checksum, file, imported_at) "
			   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, session->study);
	sqlite3_bind_int(statement, 2, session->session);
	db_bind_text(statement, 3, session->participant);
	db_bind_text(statement, 4, session->started_at);
	db_bind_text(statement, 5, session->finished_at);
	db_bind_text(statement, 6, session->checksum);
	db_bind_text(statement, 7, session->file);
	sqlite3_bind_text(statement, 8, now, -1, SQLITE_TRANSIENT);
	int status = OLHAR_OK;
	/* Another import of the same session may have committed since the
	 * caller looked (db_study_session_find): the schema's UNIQUE says so. */
	int result = sqlite3_step(statement);
	if (result != SQLITE_DONE &&
	    sqlite3_extended_errcode(db_handle(db)) == SQLITE_CONSTRAINT_UNIQUE)
		status = error_set(err, OLHAR_INVALID, "session: session %d is imported "
				   "already (by an import that ran at the same time); "
				   "nothing of it is imported twice",
				   session->session);
	else if (result != SQLITE_DONE)
		status = db_fail(db, "storing the session", err);
	else
		*id = sqlite3_last_insert_rowid(db_handle(db));
	sqlite3_finalize(statement);
	return status;
}

/* Binds an integer, or NULL when it is 0. */
static void bind_count(sqlite3_stmt *statement, int index, int value)
{
	if (value > 0)
		sqlite3_bind_int(statement, index, value);
	else
		sqlite3_bind_null(statement, index);
}

int db_study_response_add(struct db *db, int64_t session,
			  const struct db_study_response *response,
			  struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db, "INSERT INTO study_response (session, trial, scene, "
			   "repetition, question, condition, label, value, answer, "
			   "response_ms) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, session);
	bind_count(statement, 2, response->trial);
	db_bind_text(statement, 3, response->scene);
	bind_count(statement, 4, response->repetition);
	db_bind_text(statement, 5, response->question);
	db_bind_text(statement, 6, response->condition);
	db_bind_text(statement, 7, response->label);
	if (isnan(response->value))
		sqlite3_bind_null(statement, 8);
	else
		sqlite3_bind_double(statement, 8, response->value);
	db_bind_text(statement, 9, response->answer);
	if (response->response_ms >= 0)
		sqlite3_bind_int64(statement, 10, response->response_ms);
	else
		sqlite3_bind_null(statement, 10);
	int status = OLHAR_OK;
	if (sqlite3_step(statement) != SQLITE_DONE)
		status = db_fail(db, "storing an answer", err);
	sqlite3_finalize(statement);
	return status;
}

/* Copies column i as a new string, or NULL for NULL. */
static char *column_or_null(sqlite3_stmt *statement, int column)
{
	if (sqlite3_column_type(statement, column) == SQLITE_NULL)
		return NULL;
	return db_column_strdup(statement, column);
}

/* Whether study_response has its response times (a database read as it
 * is may be older than schema/010_response_times.sql). */
static bool responses_have_times(struct db *db)
{
	int64_t count = 0;
	struct olhar_error ignored;
	return db_query_integer(db, "SELECT count(*) FROM pragma_table_info("
				    "'study_response') WHERE name = 'response_ms'",
				&count, &ignored) == OLHAR_OK &&
	       count == 1;
}

int db_study_response_each(struct db *db, int64_t study,
			   int (*visit)(const struct db_study_response *response,
					void *data),
			   void *data, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	const char *sql = responses_have_times(db)
		? "SELECT s.session, r.trial, r.scene, r.repetition, r.question, "
		  "r.condition, r.label, r.value, r.answer, s.participant, "
		  "r.response_ms FROM study_response r JOIN study_session s ON "
		  "s.id = r.session WHERE s.study = ?1 ORDER BY s.session, r.id"
		: "SELECT s.session, r.trial, r.scene, r.repetition, r.question, "
		  "r.condition, r.label, r.value, r.answer, s.participant, NULL "
		  "FROM study_response r JOIN study_session s ON s.id = r.session "
		  "WHERE s.study = ?1 ORDER BY s.session, r.id";
	if (db_prepare(db, sql, &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, study);
	int status = OLHAR_OK, result;
	while (status == OLHAR_OK && (result = sqlite3_step(statement)) == SQLITE_ROW) {
		struct db_study_response response = {
			.session = sqlite3_column_int(statement, 0),
			.trial = sqlite3_column_int(statement, 1),
			.scene = column_or_null(statement, 2),
			.repetition = sqlite3_column_int(statement, 3),
			.question = db_column_strdup(statement, 4),
			.condition = column_or_null(statement, 5),
			.label = column_or_null(statement, 6),
			.value = sqlite3_column_type(statement, 7) == SQLITE_NULL
					 ? NAN
					 : sqlite3_column_double(statement, 7),
			.answer = column_or_null(statement, 8),
			.participant = db_column_strdup(statement, 9),
			.response_ms = sqlite3_column_type(statement, 10) == SQLITE_NULL
					       ? -1
					       : sqlite3_column_int64(statement, 10),
		};
		status = visit(&response, data);
		free(response.scene);
		free(response.question);
		free(response.condition);
		free(response.label);
		free(response.answer);
		free(response.participant);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = db_fail(db, "reading the answers", err);
	sqlite3_finalize(statement);
	return status;
}
