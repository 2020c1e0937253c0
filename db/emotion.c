/*
 * Affective states and their aliases: resolving a name as a user writes
 * it (any case, with or without accents, canonical or alias), adding
 * states and aliases, listing them.
 */
#include <stdlib.h>
#include <string.h>

#include "db/internal.h"

void db_emotion_free(struct db_emotion *emotion)
{
	free(emotion->name);
	free(emotion->group);
	free(emotion->valence);
	memset(emotion, 0, sizeof *emotion);
}

/* The error for an unknown emotion, with the nearest name or alias. */
static int unknown_emotion(struct db *db, const char *name,
			   struct olhar_error *err)
{
	return db_unknown_name(db, "emotion", name, "",
			       "SELECT name FROM emotion UNION ALL "
			       "SELECT alias FROM emotion_alias ORDER BY 1",
			       0, err);
}

/* The folded form users' spellings are matched on: name_fold with
 * spaces kept (aliases like "gostar de" have them). */
int db_emotion_lookup(struct db *db, const char *name, int64_t *id,
		      char **canonical, struct olhar_error *err)
{
	if (canonical == NULL && db_cache_find(&db->emotions, 0, name, id))
		return OLHAR_OK;
	char *folded = name_fold(name);
	sqlite3_stmt *statement;
	if (db_statement(db, STATEMENT_EMOTION_BY_FOLDED, &statement, err)) {
		free(folded);
		return err->status;
	}
	db_bind_text(statement, 1, folded);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW) {
		*id = sqlite3_column_int64(statement, 0);
		if (canonical)
			*canonical = db_column_strdup(statement, 1);
		sqlite3_reset(statement);
		free(folded);
		db_cache_store(&db->emotions, 0, name, *id);
		return OLHAR_OK;
	}
	sqlite3_reset(statement);
	free(folded);
	if (result != SQLITE_DONE)
		return db_fail(db, "looking the emotion up", err);
	return unknown_emotion(db, name, err);
}

int db_emotion_resolve(struct db *db, const char *name, char **canonical,
		       struct olhar_error *err)
{
	int64_t id;
	return db_emotion_lookup(db, name, &id, canonical, err);
}

/* Makes a new state's canonical name: folded, spaces as hyphens. Returns
 * a new string, or NULL (err set) when it holds other characters. */
static char *canonical_name(const char *name, struct olhar_error *err)
{
	char *folded = name_fold(name);
	for (char *p = folded; *p; p++) {
		if (*p == ' ')
			*p = '-';
		bool allowed = (*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') ||
			       *p == '-';
		if (!allowed) {
			char shown[QUOTED_SIZE];
			error_set(err, OLHAR_INVALID,
				  "emotion name %s: only letters, digits, spaces "
				  "and hyphens are allowed",
				  text_quoted(name, shown));
			free(folded);
			return NULL;
		}
	}
	if (folded[0] == '\0') {
		error_set(err, OLHAR_INVALID, "emotion name: must not be empty");
		free(folded);
		return NULL;
	}
	return folded;
}

/* Fails when folded already names a state or an alias. */
static int name_unused(struct db *db, const char *name, const char *folded,
		       struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_statement(db, STATEMENT_EMOTION_BY_FOLDED, &statement, err))
		return err->status;
	db_bind_text(statement, 1, folded);
	int result = sqlite3_step(statement);
	char *existing = result == SQLITE_ROW ? db_column_strdup(statement, 1) : NULL;
	sqlite3_reset(statement);
	if (existing) {
		char shown[QUOTED_SIZE];
		error_set(err, OLHAR_INVALID,
			  "%s already names the emotion '%s'",
			  text_quoted(name, shown), existing);
		free(existing);
		return OLHAR_INVALID;
	}
	return result == SQLITE_DONE ? OLHAR_OK
				     : db_fail(db, "looking the emotion up", err);
}

int db_emotion_add(struct db *db, const char *name, const char *group,
		   const char *valence, char **stored, struct olhar_error *err)
{
	if (stored)
		*stored = NULL;
	static const char *const valences[] = { "positive", "negative", "neutral" };
	bool valence_known = false;
	for (int i = 0; i < 3; i++)
		valence_known = valence_known || strcmp(valence, valences[i]) == 0;
	if (!valence_known) {
		struct strbuf message = {0};
		char shown[QUOTED_SIZE];
		strbuf_printf(&message, "--valence: unknown valence %s",
			      text_quoted(valence, shown));
		suggestion_append(&message, valence, valences, 3);
		strbuf_append(&message, " (allowed: positive negative neutral)");
		error_set(err, OLHAR_INVALID, "%s", message.data);
		strbuf_free(&message);
		return OLHAR_INVALID;
	}
	if (group == NULL || group[0] == '\0')
		return error_set(err, OLHAR_INVALID,
				 "--group: must not be empty (e.g. well-being, "
				 "attribution, basic, observed)");
	char *canonical = canonical_name(name, err);
	if (canonical == NULL)
		return err->status;
	int status = name_unused(db, name, canonical, err);
	if (status == OLHAR_OK && db->read_only)
		status = db_begin(db, err);
	sqlite3_stmt *statement = NULL;
	if (status == OLHAR_OK &&
	    (status = db_prepare(db,
				 "INSERT INTO emotion (name, folded, occ_group, "
				 "valence) VALUES (?1, ?1, ?2, ?3)",
				 &statement, err)) == OLHAR_OK) {
		db_bind_text(statement, 1, canonical);
		db_bind_text(statement, 2, group);
		db_bind_text(statement, 3, valence);
		if (sqlite3_step(statement) != SQLITE_DONE)
			status = db_fail(db, "adding the emotion", err);
	}
	sqlite3_finalize(statement);
	if (status == OLHAR_OK && stored)
		*stored = canonical;
	else
		free(canonical);
	return status;
}

int db_emotion_alias(struct db *db, const char *alias, const char *name,
		     struct olhar_error *err)
{
	int64_t id;
	if (db_emotion_lookup(db, name, &id, NULL, err))
		return err->status;
	char *folded = name_fold(alias);
	int status = OLHAR_OK;
	if (folded[0] == '\0')
		status = error_set(err, OLHAR_INVALID, "alias: must not be empty");
	if (status == OLHAR_OK)
		status = name_unused(db, alias, folded, err);
	if (status == OLHAR_OK && db->read_only)
		status = db_begin(db, err);
	sqlite3_stmt *statement = NULL;
	if (status == OLHAR_OK &&
	    (status = db_prepare(db,
				 "INSERT INTO emotion_alias (folded, alias, "
				 "emotion_id) VALUES (?1, ?2, ?3)",
				 &statement, err)) == OLHAR_OK) {
		db_bind_text(statement, 1, folded);
		db_bind_text(statement, 2, alias);
		sqlite3_bind_int64(statement, 3, id);
		if (sqlite3_step(statement) != SQLITE_DONE)
			status = db_fail(db, "adding the alias", err);
	}
	sqlite3_finalize(statement);
	free(folded);
	return status;
}

int db_emotion_each(struct db *db,
		    int (*visit)(const struct db_emotion *emotion,
				 const char *aliases, void *data),
		    void *data, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT e.id, e.name, e.occ_group, e.valence, e.seeded, "
		       "(SELECT group_concat(alias, ', ') FROM (SELECT alias FROM "
		       "emotion_alias a WHERE a.emotion_id = e.id ORDER BY alias)) "
		       "FROM emotion e ORDER BY e.name",
		       &statement, err))
		return err->status;
	int status = OLHAR_OK, result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		struct db_emotion emotion = {
			.id = sqlite3_column_int64(statement, 0),
			.name = db_column_strdup(statement, 1),
			.group = db_column_strdup(statement, 2),
			.valence = db_column_strdup(statement, 3),
			.seeded = sqlite3_column_int(statement, 4) != 0,
		};
		const unsigned char *aliases = sqlite3_column_text(statement, 5);
		status = visit(&emotion, (const char *)aliases, data);
		db_emotion_free(&emotion);
		if (status != OLHAR_OK)
			break;
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = db_fail(db, "listing the emotions", err);
	sqlite3_finalize(statement);
	return status;
}
