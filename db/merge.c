/*
 * Merging another copy of the database (docs/annotate.md, "Working
 * apart"): db_diff lists what differs, db_merge brings the other's work
 * in. Observations are matched by uuid; films, characters, annotators and
 * states by their folded names (and aliases, and earlier names); studies
 * by name and their sessions by number. A row both copies hold is merged
 * three ways: its versions (the history's rows and the row itself) give
 * the last version both copies hold, and each field takes the side that
 * changed it since; a field both changed is a conflict. The other file is
 * opened read-only, on a connection of its own, in one read transaction;
 * the merge writes in one write transaction, so it is all or nothing.
 */
/* realpath is XSI in glibc's reading of POSIX.1-2008. */
#define _XOPEN_SOURCE 700

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "db/internal.h"
#include "schema/schema.h"

/* ---- a map of the other database's row ids to this one's ---- */

/* Open addressing over int64 keys; a value <= 0 means "no row here yet":
 * -id of the other's row, so that unmatched rows of the other stay apart
 * from every row of this one when compared. */
struct id_map {
	int64_t *keys, *values;
	size_t capacity, count;
};

static size_t id_slot(const struct id_map *map, int64_t key)
{
	uint64_t hash = (uint64_t)key * 0x9E3779B97F4A7C15ull;
	size_t slot = (size_t)(hash >> 17) & (map->capacity - 1);
	while (map->keys[slot] != 0 && map->keys[slot] != key)
		slot = (slot + 1) & (map->capacity - 1);
	return slot;
}

/* Maps key (> 0) to value. */
static void id_map_put(struct id_map *map, int64_t key, int64_t value)
{
	if ((map->count + 1) * 2 > map->capacity) {
		struct id_map bigger = { 0 };
		bigger.capacity = map->capacity ? map->capacity * 2 : 64;
		bigger.keys = xcalloc(bigger.capacity, sizeof *bigger.keys);
		bigger.values = xcalloc(bigger.capacity, sizeof *bigger.values);
		for (size_t i = 0; i < map->capacity; i++)
			if (map->keys[i] != 0) {
				size_t slot = id_slot(&bigger, map->keys[i]);
				bigger.keys[slot] = map->keys[i];
				bigger.values[slot] = map->values[i];
				bigger.count++;
			}
		free(map->keys);
		free(map->values);
		*map = bigger;
	}
	size_t slot = id_slot(map, key);
	if (map->keys[slot] == 0)
		map->count++;
	map->keys[slot] = key;
	map->values[slot] = value;
}

/* This database's id for the other's key: -key when it has none. */
static int64_t id_map_get(const struct id_map *map, int64_t key)
{
	if (map->capacity == 0)
		return -key;
	size_t slot = id_slot(map, key);
	return map->keys[slot] == key ? map->values[slot] : -key;
}

static void id_map_free(struct id_map *map)
{
	free(map->keys);
	free(map->values);
}

/* ---- the merge's state ---- */

struct merge {
	struct db *db;
	sqlite3 *other;          /* the other database, read-only */
	const char *other_path;
	char *other_source;      /* its absolute path, as the record keeps it */
	int other_version;       /* its user_version */
	bool write;              /* merge: add and change rows; diff: compare */
	bool report_ours;        /* diff: report this side's changes too */
	const struct db_merge_options *options;
	void (*visit)(const struct db_merge_item *item, void *data);
	void *data;
	struct id_map films, characters, annotators, emotions, scenes;
	bool film_by_alias;      /* match_name's last film matched an alias */
	int64_t record;          /* the db_merge row, 0 before it is written */
	sqlite3_stmt *record_change; /* inserts a db_merge_change row */
	bool *resolution_used;   /* one per options->resolutions */
	/* the kind of row each resolution first settled, and whether one
	 * without a kind met rows of two kinds */
	const char **resolution_kind;
	bool *resolution_ambiguous;
	struct db_merge_result result;
};

/* Tells the visitor one item. */
static void report(struct merge *m, const char *kind, const char *key,
		   const char *side, const char *change, const char *fields,
		   const char *ours, const char *theirs, const char *resolution)
{
	if (m->visit == NULL)
		return;
	struct db_merge_item item = {
		kind, key, side, change, fields ? fields : "",
		ours ? ours : "", theirs ? theirs : "",
		resolution ? resolution : "",
	};
	m->visit(&item, m->data);
}

/* Prepares sql on the other database; the error names its path. */
static int other_prepare(struct merge *m, const char *sql, sqlite3_stmt **statement,
			 struct olhar_error *err)
{
	if (sqlite3_prepare_v2(m->other, sql, -1, statement, NULL) != SQLITE_OK) {
		*statement = NULL;
		return error_set(err, OLHAR_IO, "%s: cannot read it: %s", m->other_path,
				 sqlite3_errmsg(m->other));
	}
	return OLHAR_OK;
}

/* The error of a failed step on the other database. */
static int other_fail(struct merge *m, struct olhar_error *err)
{
	return error_set(err, OLHAR_IO, "%s: cannot read it: %s", m->other_path,
			 sqlite3_errmsg(m->other));
}

/* Whether the other database has table name (older schemas lack some). */
static bool other_has_table(struct merge *m, const char *name)
{
	sqlite3_stmt *statement;
	if (sqlite3_prepare_v2(m->other,
			       "SELECT 1 FROM sqlite_master WHERE type = 'table' "
			       "AND name = ?1",
			       -1, &statement, NULL) != SQLITE_OK)
		return false;
	sqlite3_bind_text(statement, 1, name, -1, SQLITE_STATIC);
	bool found = sqlite3_step(statement) == SQLITE_ROW;
	sqlite3_finalize(statement);
	return found;
}

/* Whether the other database's table has column. */
static bool other_has_column(struct merge *m, const char *table, const char *column)
{
	sqlite3_stmt *statement;
	if (sqlite3_prepare_v2(m->other,
			       "SELECT 1 FROM pragma_table_info(?1) WHERE name = ?2",
			       -1, &statement, NULL) != SQLITE_OK)
		return false;
	sqlite3_bind_text(statement, 1, table, -1, SQLITE_STATIC);
	sqlite3_bind_text(statement, 2, column, -1, SQLITE_STATIC);
	bool found = sqlite3_step(statement) == SQLITE_ROW;
	sqlite3_finalize(statement);
	return found;
}

/* Runs one statement that gives one integer on this database, with one
 * integer and one text bound (either may be unused). *value 0 when no row. */
static int query_id(struct db *db, const char *sql, int64_t number,
		    const char *text, int64_t *value, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db, sql, &statement, err))
		return err->status;
	int count = sqlite3_bind_parameter_count(statement);
	if (count >= 1)
		sqlite3_bind_int64(statement, 1, number);
	if (count >= 2)
		db_bind_text(statement, 2, text);
	int result = sqlite3_step(statement);
	*value = result == SQLITE_ROW ? sqlite3_column_int64(statement, 0) : 0;
	sqlite3_finalize(statement);
	if (result != SQLITE_ROW && result != SQLITE_DONE)
		return db_fail(db, "comparing with the other database", err);
	return OLHAR_OK;
}

/* Writes the change record of one row the merge added or changed. */
static int record_change(struct merge *m, const char *kind, const char *item,
			 const char *change, int64_t history, struct olhar_error *err)
{
	if (m->record_change == NULL &&
	    db_prepare(m->db,
		       "INSERT INTO db_merge_change (merge, kind, item, change, history) "
		       "VALUES (?1, ?2, ?3, ?4, ?5)",
		       &m->record_change, err))
		return err->status;
	sqlite3_stmt *statement = m->record_change;
	sqlite3_bind_int64(statement, 1, m->record);
	sqlite3_bind_text(statement, 2, kind, -1, SQLITE_STATIC);
	sqlite3_bind_text(statement, 3, item, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(statement, 4, change, -1, SQLITE_STATIC);
	if (history > 0)
		sqlite3_bind_int64(statement, 5, history);
	else
		sqlite3_bind_null(statement, 5);
	int result = sqlite3_step(statement);
	sqlite3_reset(statement);
	if (result != SQLITE_DONE)
		return db_fail(m->db, "recording the merge", err);
	return OLHAR_OK;
}

/* ---- versions and the three-way rule ---- */

/* The most fields a merged row has (an observation's). */
#define MERGE_MAX_FIELDS 26

/* One version of a row: its fields as text (ids as "oN", this database's
 * row N, or "tN", the other's row N that this one lacks), when it was made
 * (its updated_at, or the time the change that made it was recorded), and
 * the annotator who logged it (observations). */
struct version {
	char *fields[MERGE_MAX_FIELDS];
	char *at;
	char *who;
};

struct version_list {
	struct version *versions;
	size_t count, capacity;
	size_t field_count;
	/* Whether a version is its fields and its time (observations, whose
	 * every version has its updated_at), or its fields alone (films,
	 * whose versions' times are when each copy recorded them). */
	bool timed;
};

static struct version *version_add(struct version_list *list)
{
	if (list->count == list->capacity) {
		list->capacity = list->capacity ? list->capacity * 2 : 8;
		list->versions = xrealloc(list->versions,
					  list->capacity * sizeof *list->versions);
	}
	struct version *version = &list->versions[list->count++];
	memset(version, 0, sizeof *version);
	return version;
}

static void version_list_free(struct version_list *list)
{
	for (size_t i = 0; i < list->count; i++) {
		for (size_t f = 0; f < list->field_count; f++)
			free(list->versions[i].fields[f]);
		free(list->versions[i].at);
		free(list->versions[i].who);
	}
	free(list->versions);
	memset(list, 0, sizeof *list);
}

static bool same_fields(const struct version *a, const struct version *b,
			size_t count)
{
	for (size_t f = 0; f < count; f++)
		if (strcmp(a->fields[f], b->fields[f]) != 0)
			return false;
	return true;
}

/* Whether list holds version (its fields and its time). */
static bool list_holds(const struct version_list *list, const struct version *version)
{
	for (size_t i = 0; i < list->count; i++)
		if (same_fields(&list->versions[i], version, list->field_count) &&
		    (!list->timed || strcmp(list->versions[i].at, version->at) == 0))
			return true;
	return false;
}

/* How one row compares: what each side changed since the last version
 * both hold, the conflicts, and the merged fields. */
struct comparison {
	bool equal;              /* the same fields on both sides */
	bool theirs_ahead;       /* ours is an earlier version of theirs */
	bool ours_changed[MERGE_MAX_FIELDS], theirs_changed[MERGE_MAX_FIELDS];
	bool conflict[MERGE_MAX_FIELDS];
};

/* Compares the current (last) versions of ours and theirs, three ways. */
static void compare_versions(const struct version_list *ours,
			     const struct version_list *theirs,
			     struct comparison *comparison)
{
	memset(comparison, 0, sizeof *comparison);
	size_t count = ours->field_count;
	const struct version *o = &ours->versions[ours->count - 1];
	const struct version *t = &theirs->versions[theirs->count - 1];
	if (same_fields(o, t, count)) {
		comparison->equal = true;
		return;
	}
	const struct version *base = NULL;
	if (list_holds(ours, t)) {
		base = t;
	} else if (list_holds(theirs, o)) {
		base = o;
		comparison->theirs_ahead = true;
	} else {
		for (size_t i = ours->count; i-- > 0 && base == NULL;)
			if (list_holds(theirs, &ours->versions[i]))
				base = &ours->versions[i];
	}
	for (size_t f = 0; f < count; f++) {
		if (strcmp(o->fields[f], t->fields[f]) == 0)
			continue;
		bool ours_kept = base && strcmp(o->fields[f], base->fields[f]) == 0;
		bool theirs_kept = base && strcmp(t->fields[f], base->fields[f]) == 0;
		comparison->ours_changed[f] = !ours_kept;
		comparison->theirs_changed[f] = !theirs_kept;
		comparison->conflict[f] = !ours_kept && !theirs_kept;
	}
}

/* The fields flagged, comma-separated, except the one at skip (the
 * deleted flag, which the change's name says); a new string. */
static char *field_list(const bool *flags, const char *const *names, size_t count,
			size_t skip)
{
	struct strbuf list = { 0 };
	strbuf_append(&list, "");
	for (size_t f = 0; f < count; f++)
		if (flags[f] && f != skip)
			strbuf_printf(&list, "%s%s", list.length ? "," : "", names[f]);
	return strbuf_take(&list);
}

/* The change a side made: "deleted" or "restored" when it changed the
 * deleted flag (field deleted_field, now value), else "edited". */
static const char *change_name(const bool *changed, size_t deleted_field,
			       const struct version *version)
{
	if (deleted_field < MERGE_MAX_FIELDS && changed[deleted_field])
		return strcmp(version->fields[deleted_field], "1") == 0 ? "deleted"
									 : "restored";
	return "edited";
}

/* True when resolution names the row key of kind: KEY, or KIND:KEY. */
static bool resolution_names(const char *resolution, const char *kind,
			     const char *key, bool *qualified)
{
	size_t length = strlen(kind);
	*qualified = strncmp(resolution, kind, length) == 0 &&
		     resolution[length] == ':' &&
		     strcmp(resolution + length + 1, key) == 0;
	return *qualified || strcmp(resolution, key) == 0;
}

/* The side that settles the conflicts of the row key of kind: true for
 * theirs, false for ours; *settled false when nothing says. A --resolve
 * KEY without its kind that meets rows of two kinds is marked ambiguous
 * (db_merge then refuses it). */
static bool conflict_side(struct merge *m, const char *kind, const char *key,
			  const char *ours_at, const char *theirs_at, bool *settled)
{
	*settled = true;
	const struct db_merge_options *options = m->options;
	if (options == NULL) {
		*settled = false;
		return false;
	}
	for (size_t i = 0; i < options->resolution_count; i++) {
		bool qualified;
		if (!resolution_names(options->resolutions[i].key, kind, key,
				      &qualified))
			continue;
		if (!qualified && m->resolution_kind[i] &&
		    strcmp(m->resolution_kind[i], kind) != 0)
			m->resolution_ambiguous[i] = true;
		if (m->resolution_kind[i] == NULL)
			m->resolution_kind[i] = kind;
		m->resolution_used[i] = true;
		return options->resolutions[i].theirs;
	}
	switch (options->prefer) {
	case DB_MERGE_PREFER_OURS:
		return false;
	case DB_MERGE_PREFER_THEIRS:
		return true;
	case DB_MERGE_PREFER_NEWER:
		return strcmp(theirs_at, ours_at) > 0;
	case DB_MERGE_PREFER_NONE:
		break;
	}
	*settled = false;
	return false;
}

/* ---- opening the other database ---- */

/* Opens other_path read-only into m->other, checking that it is an olhar
 * database this olhar reads and not db's own file, and starts one read
 * transaction, so every row read comes from one moment of it. */
static int other_open(struct merge *m, struct db *db, const char *path,
		      struct olhar_error *err)
{
	m->other_path = path;
	struct stat other_info, own_info;
	if (stat(path, &other_info) != 0)
		return error_set(err, OLHAR_IO, "%s: no such database", path);
	if (S_ISDIR(other_info.st_mode))
		return error_set(err, OLHAR_IO, "%s: is a folder, not a database", path);
	if (stat(db->path, &own_info) == 0 && own_info.st_dev == other_info.st_dev &&
	    own_info.st_ino == other_info.st_ino)
		return error_set(err, OLHAR_IO,
				 "%s: is this database itself (%s); give another "
				 "copy of it, such as one made with 'olhar db backup'",
				 path, db->path);
	char *absolute = realpath(path, NULL);
	m->other_source = absolute ? absolute : xstrdup(path);
	if (sqlite3_open_v2(path, &m->other, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX,
			    NULL) != SQLITE_OK)
		return other_fail(m, err);
	db_fold_function_register(m->other);
	sqlite3_busy_timeout(m->other, 5000);
	if (sqlite3_exec(m->other, "BEGIN", NULL, NULL, NULL) != SQLITE_OK)
		return other_fail(m, err);
	sqlite3_stmt *statement;
	int64_t application_id = 0, version = 0, tables = 0;
	if (sqlite3_prepare_v2(m->other,
			       "SELECT (SELECT application_id FROM pragma_application_id), "
			       "(SELECT user_version FROM pragma_user_version), "
			       "(SELECT count(*) FROM sqlite_master)",
			       -1, &statement, NULL) != SQLITE_OK)
		return error_set(err, OLHAR_IO,
				 "%s: not an olhar database: SQLite cannot read it (%s)",
				 path, sqlite3_errmsg(m->other));
	if (sqlite3_step(statement) == SQLITE_ROW) {
		application_id = sqlite3_column_int64(statement, 0);
		version = sqlite3_column_int64(statement, 1);
		tables = sqlite3_column_int64(statement, 2);
	}
	sqlite3_finalize(statement);
	if (application_id != DB_APPLICATION_ID && tables > 0)
		return error_set(err, OLHAR_IO,
				 "%s: not an olhar database: it holds another "
				 "program's tables (application id %lld)",
				 path, (long long)application_id);
	if (application_id != DB_APPLICATION_ID || version < 1)
		return error_set(err, OLHAR_IO,
				 "%s: not an olhar database: it holds no olhar schema",
				 path);
	if (version > schema_migration_count)
		return error_set(err, OLHAR_IO,
				 "%s: its schema version %lld is newer than this "
				 "olhar's (%d); merge it with a newer olhar",
				 path, (long long)version, schema_migration_count);
	m->other_version = (int)version;
	return OLHAR_OK;
}

static void merge_free(struct merge *m)
{
	sqlite3_finalize(m->record_change);
	if (m->other) {
		sqlite3_exec(m->other, "ROLLBACK", NULL, NULL, NULL);
		sqlite3_close(m->other);
	}
	free(m->other_source);
	free(m->resolution_used);
	free(m->resolution_kind);
	free(m->resolution_ambiguous);
	id_map_free(&m->films);
	id_map_free(&m->characters);
	id_map_free(&m->annotators);
	id_map_free(&m->emotions);
	id_map_free(&m->scenes);
}

/* ---- names: states, aliases, annotators, films, characters ---- */

/*
 * The one place where a name of the other database finds its row here:
 * the state whose name or alias folds as name does (emotion_alias). Other
 * kinds of aliases, when olhar has them, are looked up here too.
 */
static int match_emotion(struct merge *m, const char *name, int64_t *id,
			 struct olhar_error *err)
{
	char *folded = name_fold(name);
	int status = query_id(m->db,
			      "SELECT id FROM emotion WHERE ?1 = ?1 AND folded = ?2 "
			      "UNION ALL SELECT emotion_id FROM emotion_alias "
			      "WHERE folded = ?2 LIMIT 1",
			      0, folded, id, err);
	free(folded);
	return status;
}

/* The states of the other database: each matched by name or alias, or
 * added (merge) with its group and valence. */
static int merge_emotions(struct merge *m, struct olhar_error *err)
{
	sqlite3_stmt *theirs;
	if (other_prepare(m, "SELECT id, name, occ_group, valence, seeded FROM emotion "
			     "ORDER BY id",
			  &theirs, err))
		return err->status;
	int status = OLHAR_OK, result;
	while (status == OLHAR_OK && (result = sqlite3_step(theirs)) == SQLITE_ROW) {
		int64_t their_id = sqlite3_column_int64(theirs, 0), id = 0;
		const char *name = (const char *)sqlite3_column_text(theirs, 1);
		const char *group = (const char *)sqlite3_column_text(theirs, 2);
		const char *valence = (const char *)sqlite3_column_text(theirs, 3);
		status = match_emotion(m, name, &id, err);
		if (status != OLHAR_OK)
			break;
		if (id == 0) {
			report(m, "emotion", name, "theirs", "added", "", NULL, NULL, NULL);
			m->result.other_rows++;
			if (m->write) {
				sqlite3_stmt *insert;
				char *folded = name_fold(name);
				status = db_prepare(m->db,
						    "INSERT INTO emotion (name, folded, occ_group, "
						    "valence, seeded) VALUES (?1, ?2, ?3, ?4, ?5)",
						    &insert, err);
				if (status == OLHAR_OK) {
					db_bind_text(insert, 1, name);
					db_bind_text(insert, 2, folded);
					db_bind_text(insert, 3, group);
					db_bind_text(insert, 4, valence);
					sqlite3_bind_int(insert, 5, sqlite3_column_int(theirs, 4));
					if (sqlite3_step(insert) != SQLITE_DONE)
						status = db_fail(m->db, "adding a state", err);
					id = sqlite3_last_insert_rowid(db_handle(m->db));
					sqlite3_finalize(insert);
				}
				free(folded);
				if (status == OLHAR_OK)
					status = record_change(m, "emotion", name, "add", 0, err);
			}
		} else {
			/* A state both have: its group and valence are not edited
			 * by any command; different ones are reported. */
			sqlite3_stmt *ours;
			status = db_prepare(m->db,
					    "SELECT occ_group, valence, name FROM emotion WHERE id = ?1",
					    &ours, err);
			if (status == OLHAR_OK) {
				sqlite3_bind_int64(ours, 1, id);
				if (sqlite3_step(ours) == SQLITE_ROW) {
					const char *our_group = (const char *)sqlite3_column_text(ours, 0);
					const char *our_valence = (const char *)sqlite3_column_text(ours, 1);
					if (strcmp(our_group, group) != 0 ||
					    strcmp(our_valence, valence) != 0) {
						struct strbuf a = { 0 }, b = { 0 };
						strbuf_printf(&a, "%s, %s", our_group, our_valence);
						strbuf_printf(&b, "%s, %s", group, valence);
						report(m, "emotion", name, "both", "differs",
						       "group,valence", a.data, b.data, "ours");
						strbuf_free(&a);
						strbuf_free(&b);
					}
				}
				sqlite3_finalize(ours);
			}
		}
		id_map_put(&m->emotions, their_id, id > 0 ? id : -their_id);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(theirs);
	return status;
}

/* The canonical name of state id of this database (a new string). */
static char *our_emotion_name(struct merge *m, int64_t id)
{
	sqlite3_stmt *statement;
	char *name = NULL;
	if (db_prepare(m->db, "SELECT name FROM emotion WHERE id = ?1", &statement, NULL) ==
	    OLHAR_OK) {
		sqlite3_bind_int64(statement, 1, id);
		if (sqlite3_step(statement) == SQLITE_ROW)
			name = db_column_strdup(statement, 0);
		sqlite3_finalize(statement);
	}
	return name ? name : xstrdup("");
}

/* The other's aliases: added when new here; one that names another state
 * here is reported and kept as it is. */
static int merge_aliases(struct merge *m, struct olhar_error *err)
{
	sqlite3_stmt *theirs;
	if (other_prepare(m, "SELECT a.folded, a.alias, a.emotion_id, e.name FROM "
			     "emotion_alias a JOIN emotion e ON e.id = a.emotion_id "
			     "ORDER BY a.folded",
			  &theirs, err))
		return err->status;
	int status = OLHAR_OK, result;
	while (status == OLHAR_OK && (result = sqlite3_step(theirs)) == SQLITE_ROW) {
		const char *alias = (const char *)sqlite3_column_text(theirs, 1);
		const char *their_state = (const char *)sqlite3_column_text(theirs, 3);
		int64_t state = id_map_get(&m->emotions, sqlite3_column_int64(theirs, 2));
		int64_t id = 0;
		status = match_emotion(m, alias, &id, err);
		if (status != OLHAR_OK)
			break;
		if (id == state)
			continue;
		if (id != 0) {
			char *ours = our_emotion_name(m, id);
			report(m, "alias", alias, "both", "differs", "emotion", ours,
			       their_state, "ours");
			free(ours);
			continue;
		}
		report(m, "alias", alias, "theirs", "added", "", NULL, their_state, NULL);
		m->result.other_rows++;
		if (!m->write)
			continue;
		sqlite3_stmt *insert;
		status = db_prepare(m->db,
				    "INSERT INTO emotion_alias (folded, alias, emotion_id) "
				    "VALUES (?1, ?2, ?3)",
				    &insert, err);
		if (status != OLHAR_OK)
			break;
		char *folded = name_fold(alias);
		db_bind_text(insert, 1, folded);
		db_bind_text(insert, 2, alias);
		sqlite3_bind_int64(insert, 3, state);
		if (sqlite3_step(insert) != SQLITE_DONE)
			status = db_fail(m->db, "adding an alias", err);
		sqlite3_finalize(insert);
		free(folded);
		if (status == OLHAR_OK)
			status = record_change(m, "alias", alias, "add", 0, err);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(theirs);
	return status;
}

/* Follows merged_into from row id of table (film, character or
 * annotator) of this database to the row in use. */
static int follow_merged(struct merge *m, const char *table, int64_t *id,
			 struct olhar_error *err)
{
	char sql[128];
	snprintf(sql, sizeof sql, "SELECT merged_into FROM %s WHERE id = ?1", table);
	for (int hops = 0; hops < 64 && *id > 0; hops++) {
		int64_t next = 0;
		if (query_id(m->db, sql, *id, NULL, &next, err))
			return err->status;
		if (next == 0)
			break;
		*id = next;
	}
	return OLHAR_OK;
}

/* Refuses a name of the other database that holds a control character,
 * which no olhar command lets in (text_has_control, the one rule names
 * follow); table says whose name it is. */
static int name_allowed(const struct merge *m, const char *table, const char *name,
			struct olhar_error *err)
{
	if (!text_has_control(name))
		return OLHAR_OK;
	char shown[QUOTED_SIZE];
	return error_set(err, OLHAR_INVALID,
			 "%s: the %s name %s holds a control character, which no name "
			 "may; nothing was merged (put it right in that database "
			 "first)",
			 m->other_path, table, text_quoted(name, shown));
}

/* The film in use here that folded names: by its title, else by one of
 * its aliases (film_alias); *id 0 when none does. */
static int film_by_folded(struct merge *m, const char *folded, int64_t *id,
			  struct olhar_error *err)
{
	int status = query_id(m->db,
			      "SELECT id FROM film WHERE ?1 = ?1 AND folded = ?2 AND "
			      "merged_into IS NULL AND deleted = 0",
			      0, folded, id, err);
	if (status == OLHAR_OK && *id == 0)
		status = query_id(m->db,
				  "SELECT a.film_id FROM film_alias a JOIN film f ON "
				  "f.id = a.film_id WHERE ?1 = ?1 AND a.folded = ?2 AND "
				  "f.merged_into IS NULL AND f.deleted = 0",
				  0, folded, id, err);
	return status;
}

/* A film of theirs matched through aliases: its title is an alias of a
 * film here, or one of its aliases there (when their database has
 * aliases) is the title or an alias of a film here. *id 0 when none. */
static int match_film_alias(struct merge *m, const char *title, int64_t their_id,
			    int64_t *id, struct olhar_error *err)
{
	char *folded = name_fold(title);
	int status = film_by_folded(m, folded, id, err);
	free(folded);
	m->film_by_alias = true;
	if (status != OLHAR_OK || *id != 0 || !other_has_table(m, "film_alias"))
		return status;
	sqlite3_stmt *aliases;
	if (other_prepare(m, "SELECT alias FROM film_alias WHERE film_id = ?1 "
			     "ORDER BY folded",
			  &aliases, err))
		return err->status;
	sqlite3_bind_int64(aliases, 1, their_id);
	int result = SQLITE_DONE;
	while (status == OLHAR_OK && *id == 0 &&
	       (result = sqlite3_step(aliases)) == SQLITE_ROW) {
		char *alias = name_fold((const char *)sqlite3_column_text(aliases, 0));
		status = film_by_folded(m, alias, id, err);
		free(alias);
	}
	if (status == OLHAR_OK && *id == 0 && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(aliases);
	return status;
}

/*
 * The one place where a name of the other database finds its annotator
 * or film here: the row in use whose folded name is the name's, else the
 * row that had that name before (its history), else the row in use named
 * as the other's row was named before (their_history_sql, bound to
 * their_id, lists those names). table is "annotator" or "film"; a film
 * is then looked up by aliases, both databases' (match_film_alias).
 */
static int match_name(struct merge *m, const char *table, const char *name,
		      const char *their_history_sql, int64_t their_id, int64_t *id,
		      struct olhar_error *err)
{
	if (name_allowed(m, table, name, err))
		return err->status;
	m->film_by_alias = false;
	char *folded = name_fold(name);
	char current[192], earlier[256];
	snprintf(current, sizeof current,
		 "SELECT id FROM %s WHERE ?1 = ?1 AND folded = ?2 AND merged_into IS NULL%s",
		 table, strcmp(table, "film") == 0 ? " AND deleted = 0" : "");
	snprintf(earlier, sizeof earlier,
		 "SELECT %s_id FROM %s_history WHERE ?1 = ?1 AND olhar_fold(%s) = ?2 "
		 "ORDER BY id DESC LIMIT 1",
		 table, table, strcmp(table, "film") == 0 ? "title" : "name");
	int status = query_id(m->db, current, 0, folded, id, err);
	if (status == OLHAR_OK && *id == 0) {
		status = query_id(m->db, earlier, 0, folded, id, err);
		if (status == OLHAR_OK)
			status = follow_merged(m, table, id, err);
	}
	free(folded);
	if (status != OLHAR_OK || *id != 0)
		return status;
	if (their_history_sql != NULL) {
		sqlite3_stmt *names;
		if (other_prepare(m, their_history_sql, &names, err))
			return err->status;
		sqlite3_bind_int64(names, 1, their_id);
		while (status == OLHAR_OK && *id == 0 &&
		       sqlite3_step(names) == SQLITE_ROW) {
			char *old = name_fold((const char *)sqlite3_column_text(names, 0));
			status = query_id(m->db, current, 0, old, id, err);
			free(old);
		}
		sqlite3_finalize(names);
	}
	if (status == OLHAR_OK && *id == 0 && strcmp(table, "film") == 0)
		status = match_film_alias(m, name, their_id, id, err);
	return status;
}

/* The other's annotators: each matched by name, or added. */
static int merge_annotators(struct merge *m, struct olhar_error *err)
{
	bool merged = m->other_version >= db_folded_names_version();
	sqlite3_stmt *theirs;
	if (other_prepare(m,
			  merged ? "SELECT id, name, merged_into FROM annotator "
				   "ORDER BY merged_into IS NOT NULL, id"
				 : "SELECT id, name, NULL FROM annotator ORDER BY id",
			  &theirs, err))
		return err->status;
	const char *history = merged ? "SELECT name FROM annotator_history WHERE "
				       "annotator_id = ?1 ORDER BY id DESC"
				     : NULL;
	int status = OLHAR_OK, result;
	while (status == OLHAR_OK && (result = sqlite3_step(theirs)) == SQLITE_ROW) {
		int64_t their_id = sqlite3_column_int64(theirs, 0), id = 0;
		const char *name = (const char *)sqlite3_column_text(theirs, 1);
		if (sqlite3_column_type(theirs, 2) != SQLITE_NULL) {
			/* Merged there into another: here it is that one. */
			id = id_map_get(&m->annotators, sqlite3_column_int64(theirs, 2));
			id_map_put(&m->annotators, their_id, id);
			continue;
		}
		status = match_name(m, "annotator", name, history, their_id, &id, err);
		if (status != OLHAR_OK)
			break;
		if (id == 0) {
			report(m, "annotator", name, "theirs", "added", "", NULL, NULL, NULL);
			m->result.other_rows++;
			if (m->write) {
				sqlite3_stmt *insert;
				status = db_prepare(m->db,
						    "INSERT INTO annotator (name, folded) VALUES (?1, ?2)",
						    &insert, err);
				if (status != OLHAR_OK)
					break;
				char *folded = name_fold(name);
				db_bind_text(insert, 1, name);
				db_bind_text(insert, 2, folded);
				if (sqlite3_step(insert) != SQLITE_DONE)
					status = db_fail(m->db, "adding an annotator", err);
				id = sqlite3_last_insert_rowid(db_handle(m->db));
				sqlite3_finalize(insert);
				free(folded);
				if (status == OLHAR_OK)
					status = record_change(m, "annotator", name, "add", 0, err);
			}
		}
		id_map_put(&m->annotators, their_id, id > 0 ? id : -their_id);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(theirs);
	return status;
}

/* A film's fields, as merged: title, year, studio, style, fps, media,
 * deleted. */
#define FILM_FIELD_COUNT 7
static const char *const film_field_names[FILM_FIELD_COUNT] = {
	"title", "year", "studio", "style", "fps", "media", "deleted",
};
#define FILM_DELETED_FIELD 6

/* Column i of statement as text: "" for NULL; a number as SQLite
 * writes it. A new string. */
static char *column_text(sqlite3_stmt *statement, int i)
{
	const unsigned char *text = sqlite3_column_text(statement, i);
	return xstrdup(text ? (const char *)text : "");
}

/* Reads a film's versions: its history's rows, oldest first (each made
 * at the time the one before it was replaced), then the row itself.
 * film_history keeps no deleted flag: an earlier version was in use,
 * since only the last change of a film removes it (film rm). */
static int film_versions(struct merge *m, sqlite3 *handle, bool theirs, int64_t id,
			 struct version_list *list, struct olhar_error *err)
{
	bool history = !theirs || m->other_version >= db_folded_names_version();
	bool media = !theirs || other_has_column(m, "film", "media");
	list->field_count = FILM_FIELD_COUNT;
	struct strbuf sql = { 0 };
	if (history)
		strbuf_printf(&sql,
			      "SELECT title, year, studio, style, fps, %s, 0, changed_at, "
			      "0 AS place, id AS row_order FROM film_history WHERE "
			      "film_id = ?1 UNION ALL ",
			      media ? "media" : "NULL");
	strbuf_printf(&sql,
		      "SELECT title, year, studio, style, fps, %s, %s, '', 1 AS place, "
		      "0 AS row_order FROM film WHERE id = ?1 ORDER BY place, row_order",
		      media ? "media" : "NULL", history ? "deleted" : "0");
	sqlite3_stmt *statement;
	int status = sqlite3_prepare_v2(handle, sql.data, -1, &statement, NULL);
	strbuf_free(&sql);
	if (status != SQLITE_OK)
		return theirs ? other_fail(m, err) : db_fail(m->db, "reading a film", err);
	sqlite3_bind_int64(statement, 1, id);
	char *made = xstrdup("");
	while (sqlite3_step(statement) == SQLITE_ROW) {
		struct version *version = version_add(list);
		for (int f = 0; f < FILM_FIELD_COUNT; f++)
			version->fields[f] = column_text(statement, f);
		version->at = made;
		made = column_text(statement, 7);
	}
	free(made);
	sqlite3_finalize(statement);
	return OLHAR_OK;
}

/* The merged fields of a row: for each field, ours, or theirs where only
 * they changed it, or the side that settles its conflict. Returns false
 * when a conflict is left unsettled. Reports the conflicts. */
static bool merged_fields(struct merge *m, const char *kind, const char *key,
			  const struct version_list *ours,
			  const struct version_list *theirs,
			  const struct comparison *comparison,
			  const char *const *names,
			  char *(*show)(struct merge *m, size_t field, const char *value,
					bool theirs),
			  const char **result)
{
	const struct version *o = &ours->versions[ours->count - 1];
	const struct version *t = &theirs->versions[theirs->count - 1];
	bool settled_all = true;
	for (size_t f = 0; f < ours->field_count; f++) {
		result[f] = o->fields[f];
		if (!comparison->theirs_changed[f])
			continue;
		if (!comparison->conflict[f]) {
			result[f] = t->fields[f];
			continue;
		}
		bool settled;
		bool take_theirs = conflict_side(m, kind, key, o->at, t->at, &settled);
		m->result.conflicts++;
		if (!settled) {
			m->result.unresolved++;
			settled_all = false;
		}
		if (settled && take_theirs)
			result[f] = t->fields[f];
		char *a = show(m, f, o->fields[f], false);
		char *b = show(m, f, t->fields[f], true);
		struct strbuf ours_text = { 0 }, theirs_text = { 0 };
		strbuf_printf(&ours_text, "%s (%s%s%s)", a, o->who ? o->who : "",
			      o->who ? ", " : "", o->at[0] ? o->at : "earlier");
		strbuf_printf(&theirs_text, "%s (%s%s%s)", b, t->who ? t->who : "",
			      t->who ? ", " : "", t->at[0] ? t->at : "earlier");
		report(m, kind, key, "both", "conflict", names[f], ours_text.data,
		       theirs_text.data,
		       settled ? (take_theirs ? "theirs" : "ours") : "");
		strbuf_free(&ours_text);
		strbuf_free(&theirs_text);
		free(a);
		free(b);
	}
	return settled_all;
}

/* Reports each side's changes of a row (ours only for a diff). */
static void report_sides(struct merge *m, const char *kind, const char *key,
			 const struct version_list *ours,
			 const struct version_list *theirs,
			 const struct comparison *comparison,
			 const char *const *names, size_t deleted_field)
{
	size_t count = ours->field_count;
	bool ours_only[MERGE_MAX_FIELDS], theirs_only[MERGE_MAX_FIELDS];
	bool any_ours = false, any_theirs = false;
	for (size_t f = 0; f < count; f++) {
		ours_only[f] = comparison->ours_changed[f] && !comparison->conflict[f];
		theirs_only[f] = comparison->theirs_changed[f] && !comparison->conflict[f];
		any_ours |= ours_only[f];
		any_theirs |= theirs_only[f];
	}
	if (any_ours && m->report_ours) {
		char *fields = field_list(ours_only, names, count, deleted_field);
		report(m, kind, key, "ours",
		       change_name(ours_only, deleted_field,
				   &ours->versions[ours->count - 1]),
		       fields, NULL, NULL, NULL);
		free(fields);
	}
	if (any_theirs) {
		char *fields = field_list(theirs_only, names, count, deleted_field);
		report(m, kind, key, "theirs",
		       change_name(theirs_only, deleted_field,
				   &theirs->versions[theirs->count - 1]),
		       fields, NULL, NULL, NULL);
		free(fields);
	}
}

/* A film field's value as shown in a conflict. */
static char *show_film_field(struct merge *m, size_t field, const char *value,
			     bool theirs)
{
	(void)m;
	(void)theirs;
	if (field == FILM_DELETED_FIELD)
		return xstrdup(strcmp(value, "1") == 0 ? "removed" : "in use");
	return xstrdup(value[0] ? value : "unknown");
}

/* Writes merged film fields to film id (its history keeps the version
 * before); a removal is not written while observations are of it. */
static int film_write(struct merge *m, int64_t id, const char **fields,
		      struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(m->db,
		       "UPDATE film SET title = ?1, folded = olhar_fold(?1), "
		       "year = CAST(nullif(?2, '') AS INTEGER), studio = nullif(?3, ''), "
		       "style = ?4, fps = CAST(?5 AS REAL), media = nullif(?6, ''), "
		       "deleted = CAST(?7 AS INTEGER) WHERE id = ?8",
		       &statement, err))
		return err->status;
	for (int f = 0; f < FILM_FIELD_COUNT; f++)
		db_bind_text(statement, f + 1, fields[f]);
	sqlite3_bind_int64(statement, 8, id);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(m->db, "merging a film", err);
	return OLHAR_OK;
}

/* Merges film their_id, matched here as id, three ways. */
static int merge_film_fields(struct merge *m, int64_t their_id, int64_t id,
			     struct olhar_error *err)
{
	struct version_list ours = { 0 }, theirs = { 0 };
	int status = film_versions(m, db_handle(m->db), false, id, &ours, err);
	if (status == OLHAR_OK)
		status = film_versions(m, m->other, true, their_id, &theirs, err);
	if (status != OLHAR_OK || ours.count == 0 || theirs.count == 0) {
		version_list_free(&ours);
		version_list_free(&theirs);
		return status;
	}
	struct comparison comparison;
	compare_versions(&ours, &theirs, &comparison);
	if (!comparison.equal) {
		const char *key = ours.versions[ours.count - 1].fields[0];
		report_sides(m, "film", key, &ours, &theirs, &comparison, film_field_names,
			     FILM_DELETED_FIELD);
		const char *fields[FILM_FIELD_COUNT];
		bool settled = merged_fields(m, "film", key, &ours, &theirs, &comparison,
					     film_field_names, show_film_field, fields);
		bool changes = false;
		for (int f = 0; f < FILM_FIELD_COUNT; f++)
			changes |= strcmp(fields[f], ours.versions[ours.count - 1].fields[f]) != 0;
		if (changes && strcmp(fields[FILM_DELETED_FIELD], "1") == 0) {
			int64_t used = 0;
			status = query_id(m->db,
					  "SELECT count(*) FROM scene WHERE film_id = ?1",
					  id, NULL, &used, err);
			if (status == OLHAR_OK && used > 0)
				fields[FILM_DELETED_FIELD] = "0";
		}
		if (status == OLHAR_OK && settled && changes) {
			m->result.other_rows++;
			if (m->write) {
				status = film_write(m, id, fields, err);
				int64_t history = 0;
				if (status == OLHAR_OK)
					status = query_id(m->db,
							  "SELECT max(id) FROM film_history "
							  "WHERE film_id = ?1",
							  id, NULL, &history, err);
				if (status == OLHAR_OK)
					status = record_change(
						m, "film", fields[0],
						strcmp(fields[FILM_DELETED_FIELD], "1") == 0
							? "delete"
							: "update",
						history, err);
			}
		}
	}
	version_list_free(&ours);
	version_list_free(&theirs);
	return status;
}

/* Adds the other's film (its last version) here; *id the new row. */
static int film_add(struct merge *m, sqlite3_stmt *theirs, int64_t *id,
		    struct olhar_error *err)
{
	sqlite3_stmt *insert;
	if (db_prepare(m->db,
		       "INSERT INTO film (title, folded, year, studio, style, fps, media, "
		       "deleted) VALUES (?1, olhar_fold(?1), ?2, ?3, ?4, ?5, ?6, ?7)",
		       &insert, err))
		return err->status;
	for (int i = 1; i <= 7; i++)
		sqlite3_bind_value(insert, i, sqlite3_column_value(theirs, i));
	int status = OLHAR_OK;
	if (sqlite3_step(insert) != SQLITE_DONE)
		status = db_fail(m->db, "adding a film", err);
	*id = sqlite3_last_insert_rowid(db_handle(m->db));
	sqlite3_finalize(insert);
	return status;
}

/* The other's films: each matched by title (in any case, without
 * accents, or a title it had), merged three ways, or added. */
static int merge_films(struct merge *m, struct olhar_error *err)
{
	bool v5 = m->other_version >= db_folded_names_version();
	bool media = other_has_column(m, "film", "media");
	struct strbuf sql = { 0 };
	strbuf_printf(&sql,
		      "SELECT id, title, year, studio, style, fps, %s, %s, %s FROM film "
		      "ORDER BY %s, id",
		      media ? "media" : "NULL", v5 ? "deleted" : "0",
		      v5 ? "merged_into" : "NULL",
		      v5 ? "merged_into IS NOT NULL, deleted" : "id");
	sqlite3_stmt *theirs;
	int status = other_prepare(m, sql.data, &theirs, err);
	strbuf_free(&sql);
	if (status != OLHAR_OK)
		return status;
	const char *history = v5 ? "SELECT title FROM film_history WHERE film_id = ?1 "
				   "ORDER BY id DESC"
				 : NULL;
	int result;
	while (status == OLHAR_OK && (result = sqlite3_step(theirs)) == SQLITE_ROW) {
		int64_t their_id = sqlite3_column_int64(theirs, 0), id = 0;
		const char *title = (const char *)sqlite3_column_text(theirs, 1);
		if (sqlite3_column_type(theirs, 8) != SQLITE_NULL) {
			id = id_map_get(&m->films, sqlite3_column_int64(theirs, 8));
			id_map_put(&m->films, their_id, id);
			continue;
		}
		bool removed = sqlite3_column_int(theirs, 7) == 1;
		status = match_name(m, "film", title, history, their_id, &id, err);
		if (status != OLHAR_OK)
			break;
		/* A film matched already by another of theirs (one in use
		 * before one removed) is that one's. */
		bool taken = false;
		for (size_t i = 0; id > 0 && i < m->films.capacity; i++)
			taken |= m->films.keys[i] != 0 && m->films.values[i] == id;
		if (id > 0 && !taken) {
			/* A film matched through an alias is one film known
			 * by two titles: its fields here are kept as they are. */
			if (!m->film_by_alias)
				status = merge_film_fields(m, their_id, id, err);
		} else if (id == 0 || removed) {
			if (!removed) {
				report(m, "film", title, "theirs", "added", "", NULL, NULL, NULL);
				m->result.other_rows++;
			}
			id = 0;
			if (m->write) {
				status = film_add(m, theirs, &id, err);
				if (status == OLHAR_OK && !removed)
					status = record_change(m, "film", title, "add", 0, err);
			}
		}
		id_map_put(&m->films, their_id, id > 0 ? id : -their_id);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(theirs);
	return status;
}

/* The other's characters: each matched by film and name, or added. */
static int merge_characters(struct merge *m, struct olhar_error *err)
{
	bool v5 = m->other_version >= db_folded_names_version();
	sqlite3_stmt *theirs;
	if (other_prepare(m,
			  v5 ? "SELECT c.id, c.film_id, c.name, c.merged_into, f.title FROM "
			       "character c JOIN film f ON f.id = c.film_id "
			       "ORDER BY c.merged_into IS NOT NULL, c.id"
			     : "SELECT c.id, c.film_id, c.name, NULL, f.title FROM "
			       "character c JOIN film f ON f.id = c.film_id ORDER BY c.id",
			  &theirs, err))
		return err->status;
	int status = OLHAR_OK, result;
	while (status == OLHAR_OK && (result = sqlite3_step(theirs)) == SQLITE_ROW) {
		int64_t their_id = sqlite3_column_int64(theirs, 0), id = 0;
		int64_t film = id_map_get(&m->films, sqlite3_column_int64(theirs, 1));
		const char *name = (const char *)sqlite3_column_text(theirs, 2);
		if (sqlite3_column_type(theirs, 3) != SQLITE_NULL) {
			id = id_map_get(&m->characters, sqlite3_column_int64(theirs, 3));
			id_map_put(&m->characters, their_id, id);
			continue;
		}
		if (name_allowed(m, "character", name, err)) {
			status = err->status;
			break;
		}
		char *folded = name_fold(name);
		if (film > 0)
			status = query_id(m->db,
					  "SELECT id FROM character WHERE film_id = ?1 AND "
					  "folded = ?2 AND merged_into IS NULL",
					  film, folded, &id, err);
		if (status == OLHAR_OK && id == 0 && name[0]) {
			struct strbuf key = { 0 };
			strbuf_printf(&key, "%s/%s", (const char *)sqlite3_column_text(theirs, 4),
				      name);
			report(m, "character", key.data, "theirs", "added", "", NULL, NULL,
			       NULL);
			m->result.other_rows++;
			if (m->write)
				status = record_change(m, "character", key.data, "add", 0, err);
			strbuf_free(&key);
		}
		if (status == OLHAR_OK && id == 0 && m->write) {
			sqlite3_stmt *insert;
			status = db_prepare(m->db,
					    "INSERT INTO character (film_id, name, folded) "
					    "VALUES (?1, ?2, ?3)",
					    &insert, err);
			if (status == OLHAR_OK) {
				sqlite3_bind_int64(insert, 1, film);
				db_bind_text(insert, 2, name);
				db_bind_text(insert, 3, folded);
				if (sqlite3_step(insert) != SQLITE_DONE)
					status = db_fail(m->db, "adding a character", err);
				id = sqlite3_last_insert_rowid(db_handle(m->db));
				sqlite3_finalize(insert);
			}
		}
		free(folded);
		id_map_put(&m->characters, their_id, id > 0 ? id : -their_id);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(theirs);
	return status;
}

/* The other's scenes: each matched by film, character and times, or
 * added (merge). */
static int merge_scenes(struct merge *m, struct olhar_error *err)
{
	sqlite3_stmt *theirs, *find = NULL, *insert = NULL;
	if (other_prepare(m, "SELECT id, film_id, character_id, start_ms, end_ms FROM "
			     "scene ORDER BY id",
			  &theirs, err))
		return err->status;
	int status = db_prepare(m->db,
				"SELECT id FROM scene WHERE film_id = ?1 AND "
				"character_id = ?2 AND start_ms = ?3 AND end_ms = ?4",
				&find, err);
	if (status == OLHAR_OK && m->write)
		status = db_prepare(m->db,
				    "INSERT INTO scene (film_id, character_id, start_ms, "
				    "end_ms) VALUES (?1, ?2, ?3, ?4)",
				    &insert, err);
	int result = SQLITE_DONE;
	while (status == OLHAR_OK && (result = sqlite3_step(theirs)) == SQLITE_ROW) {
		int64_t their_id = sqlite3_column_int64(theirs, 0), id = 0;
		int64_t film = id_map_get(&m->films, sqlite3_column_int64(theirs, 1));
		int64_t character = id_map_get(&m->characters, sqlite3_column_int64(theirs, 2));
		if (film > 0 && character > 0) {
			sqlite3_bind_int64(find, 1, film);
			sqlite3_bind_int64(find, 2, character);
			sqlite3_bind_int64(find, 3, sqlite3_column_int64(theirs, 3));
			sqlite3_bind_int64(find, 4, sqlite3_column_int64(theirs, 4));
			if (sqlite3_step(find) == SQLITE_ROW)
				id = sqlite3_column_int64(find, 0);
			sqlite3_reset(find);
			if (id == 0 && insert) {
				sqlite3_bind_int64(insert, 1, film);
				sqlite3_bind_int64(insert, 2, character);
				sqlite3_bind_int64(insert, 3, sqlite3_column_int64(theirs, 3));
				sqlite3_bind_int64(insert, 4, sqlite3_column_int64(theirs, 4));
				if (sqlite3_step(insert) != SQLITE_DONE)
					status = db_fail(m->db, "adding a scene", err);
				id = sqlite3_last_insert_rowid(db_handle(m->db));
				sqlite3_reset(insert);
			}
		}
		id_map_put(&m->scenes, their_id, id > 0 ? id : -their_id);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(theirs);
	sqlite3_finalize(find);
	sqlite3_finalize(insert);
	return status;
}

/* ---- observations ---- */

/* An observation's fields: its scene, annotator and state, role,
 * intensity, the 19 keys, notes and the deleted flag. */
#define OBSERVATION_FIELD_COUNT (5 + DB_KEY_COUNT + 2)
#define OBSERVATION_DELETED_FIELD (OBSERVATION_FIELD_COUNT - 1)
#define OBSERVATION_SCENE_FIELD 0
#define OBSERVATION_ANNOTATOR_FIELD 1
#define OBSERVATION_EMOTION_FIELD 2
#define OBSERVATION_INTENSITY_FIELD 4

/* The columns read for a version, in field order, then updated_at and
 * created_at. */
#define VERSION_COLUMNS                                                          \
	"scene_id, annotator_id, emotion_id, role, intensity, brows_inner_l, "  \
	"brows_inner_r, brows_medial_l, brows_medial_r, brows_outer_l, "       \
	"brows_outer_r, lids_upper_l, lids_upper_r, lids_lower_l, lids_lower_r, " \
	"blink_rate, eyes_moisture, eyes_pupil, eyes_magnitude, eyes_direction, " \
	"eyes_frequency, head_pitch, head_yaw, head_roll, notes, deleted, "     \
	"updated_at, created_at"

static const char *observation_field_names[OBSERVATION_FIELD_COUNT];

/* Fills observation_field_names from the vocabulary. */
static void observation_fields_init(void)
{
	observation_field_names[0] = "scene";
	observation_field_names[1] = "annotator";
	observation_field_names[2] = "emotion";
	observation_field_names[3] = "role";
	observation_field_names[4] = "intensity";
	for (int k = 0; k < DB_KEY_COUNT; k++)
		observation_field_names[5 + k] = db_key_info((enum db_key)k)->name;
	observation_field_names[5 + DB_KEY_COUNT] = "notes";
	observation_field_names[OBSERVATION_DELETED_FIELD] = "deleted";
}

/* A row id as a field: this database's row (o) or, unmatched, the
 * other's (t). */
static char *id_field(int64_t id)
{
	char text[32];
	snprintf(text, sizeof text, "%c%lld", id > 0 ? 'o' : 't',
		 (long long)(id > 0 ? id : -id));
	return xstrdup(text);
}

/* Reads one version from a row of VERSION_COLUMNS starting at column
 * first; the other's ids are mapped to this database's. at: its
 * updated_at. */
static void version_read(struct merge *m, sqlite3_stmt *row, int first, bool theirs,
			 struct version *version)
{
	int64_t scene = sqlite3_column_int64(row, first);
	int64_t annotator = sqlite3_column_int64(row, first + 1);
	int64_t emotion = sqlite3_column_int64(row, first + 2);
	if (theirs) {
		scene = id_map_get(&m->scenes, scene);
		annotator = id_map_get(&m->annotators, annotator);
		emotion = id_map_get(&m->emotions, emotion);
	}
	version->fields[0] = id_field(scene);
	version->fields[1] = id_field(annotator);
	version->fields[2] = id_field(emotion);
	version->fields[3] = column_text(row, first + 3);
	if (sqlite3_column_type(row, first + 4) == SQLITE_NULL) {
		version->fields[4] = xstrdup("");
	} else {
		char text[40];
		snprintf(text, sizeof text, "%.17g", sqlite3_column_double(row, first + 4));
		version->fields[4] = xstrdup(text);
	}
	for (int f = 5; f < OBSERVATION_FIELD_COUNT; f++)
		version->fields[f] = column_text(row, first + f);
	version->at = column_text(row, first + OBSERVATION_FIELD_COUNT);
}

/* The name of annotator field value (oN or tN), a new string. */
static char *named_row(struct merge *m, const char *value, const char *sql)
{
	bool theirs = value[0] == 't';
	sqlite3 *handle = theirs ? m->other : db_handle(m->db);
	sqlite3_stmt *statement;
	char *name = NULL;
	if (sqlite3_prepare_v2(handle, sql, -1, &statement, NULL) == SQLITE_OK) {
		sqlite3_bind_int64(statement, 1, strtoll(value + 1, NULL, 10));
		if (sqlite3_step(statement) == SQLITE_ROW)
			name = column_text(statement, 0);
		sqlite3_finalize(statement);
	}
	return name ? name : xstrdup(value);
}

/* An observation field's value as a user reads it. */
static char *show_observation_field(struct merge *m, size_t field, const char *value,
				    bool theirs)
{
	(void)theirs;
	switch (field) {
	case OBSERVATION_SCENE_FIELD:
		return named_row(m, value,
				 "SELECT f.title || ' / ' || c.name || ' ' || s.start_ms || "
				 "'-' || s.end_ms || ' ms' FROM scene s JOIN film f ON "
				 "f.id = s.film_id JOIN character c ON c.id = s.character_id "
				 "WHERE s.id = ?1");
	case OBSERVATION_ANNOTATOR_FIELD:
		return named_row(m, value, "SELECT name FROM annotator WHERE id = ?1");
	case OBSERVATION_EMOTION_FIELD:
		return named_row(m, value, "SELECT name FROM emotion WHERE id = ?1");
	case OBSERVATION_INTENSITY_FIELD:
		return xstrdup(value[0] ? value : "none");
	case OBSERVATION_DELETED_FIELD:
		return xstrdup(strcmp(value, "1") == 0 ? "deleted" : "live");
	default:
		return xstrdup(value);
	}
}

/* The statements the observation step reuses. */
struct observation_statements {
	sqlite3_stmt *their_rows, *their_history;
	sqlite3_stmt *our_row, *our_history;
	sqlite3_stmt *insert, *insert_history, *update;
};

static void observation_statements_free(struct observation_statements *s)
{
	sqlite3_finalize(s->their_rows);
	sqlite3_finalize(s->their_history);
	sqlite3_finalize(s->our_row);
	sqlite3_finalize(s->our_history);
	sqlite3_finalize(s->insert);
	sqlite3_finalize(s->insert_history);
	sqlite3_finalize(s->update);
}

static int observation_statements_prepare(struct merge *m,
					  struct observation_statements *s,
					  struct olhar_error *err)
{
	memset(s, 0, sizeof *s);
	if (other_prepare(m, "SELECT id, uuid, " VERSION_COLUMNS " FROM observation "
			     "ORDER BY id",
			  &s->their_rows, err) ||
	    other_prepare(m, "SELECT change, changed_at, " VERSION_COLUMNS
			     " FROM observation_history WHERE observation_id = ?1 "
			     "ORDER BY id",
			  &s->their_history, err) ||
	    db_prepare(m->db, "SELECT id, " VERSION_COLUMNS " FROM observation "
			      "WHERE uuid = ?1",
		       &s->our_row, err) ||
	    db_prepare(m->db, "SELECT change, changed_at, " VERSION_COLUMNS
			      " FROM observation_history WHERE observation_id = ?1 "
			      "ORDER BY id",
		       &s->our_history, err))
		return err->status;
	if (!m->write)
		return OLHAR_OK;
	if (db_prepare(m->db,
		       "INSERT INTO observation (uuid, " VERSION_COLUMNS ") VALUES (?1, "
		       "?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, "
		       "?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29)",
		       &s->insert, err) ||
	    db_prepare(m->db,
		       "INSERT INTO observation_history (observation_id, change, "
		       "changed_at, uuid, " VERSION_COLUMNS ") VALUES (?1, ?2, ?3, ?4, "
		       "?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, "
		       "?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29, ?30, ?31, ?32)",
		       &s->insert_history, err) ||
	    db_prepare(m->db,
		       "UPDATE observation SET scene_id = ?1, annotator_id = ?2, "
		       "emotion_id = ?3, role = ?4, intensity = ?5, brows_inner_l = ?6, "
		       "brows_inner_r = ?7, brows_medial_l = ?8, brows_medial_r = ?9, "
		       "brows_outer_l = ?10, brows_outer_r = ?11, lids_upper_l = ?12, "
		       "lids_upper_r = ?13, lids_lower_l = ?14, lids_lower_r = ?15, "
		       "blink_rate = ?16, eyes_moisture = ?17, eyes_pupil = ?18, "
		       "eyes_magnitude = ?19, eyes_direction = ?20, eyes_frequency = ?21, "
		       "head_pitch = ?22, head_yaw = ?23, head_roll = ?24, notes = ?25, "
		       "deleted = ?26, updated_at = ?27 WHERE id = ?28",
		       &s->update, err))
		return err->status;
	return OLHAR_OK;
}

/* Binds fields (and then updated_at, created_at when given) from
 * parameter first on. */
static void bind_fields(sqlite3_stmt *statement, int first, const char *const *fields,
			const char *updated_at, const char *created_at)
{
	for (int f = 0; f < OBSERVATION_FIELD_COUNT; f++) {
		const char *value = fields[f];
		int index = first + f;
		if (f <= OBSERVATION_EMOTION_FIELD || f == OBSERVATION_DELETED_FIELD)
			sqlite3_bind_int64(statement, index,
					   strtoll(value + (f == OBSERVATION_DELETED_FIELD ? 0 : 1),
						   NULL, 10));
		else if (f == OBSERVATION_INTENSITY_FIELD)
			value[0] ? sqlite3_bind_double(statement, index, strtod(value, NULL))
				 : sqlite3_bind_null(statement, index);
		else
			sqlite3_bind_text(statement, index, value, -1, SQLITE_STATIC);
	}
	if (updated_at)
		sqlite3_bind_text(statement, first + OBSERVATION_FIELD_COUNT, updated_at, -1,
				  SQLITE_STATIC);
	if (created_at)
		sqlite3_bind_text(statement, first + OBSERVATION_FIELD_COUNT + 1, created_at,
				  -1, SQLITE_STATIC);
}

/* Reads the versions of an observation: its history's rows (oldest
 * first), then current (read by the caller, appended last). history is
 * reset after. */
static void history_read(struct merge *m, sqlite3_stmt *history, int64_t id,
			 bool theirs, struct version_list *list,
			 struct version_list *changes)
{
	list->field_count = OBSERVATION_FIELD_COUNT;
	list->timed = true;
	sqlite3_bind_int64(history, 1, id);
	while (sqlite3_step(history) == SQLITE_ROW) {
		version_read(m, history, 2, theirs, version_add(list));
		if (changes) {
			/* change, changed_at and created_at, for copying */
			struct version *change = version_add(changes);
			change->fields[0] = column_text(history, 0);
			change->fields[1] = column_text(history, 1);
			change->fields[2] = column_text(history,
							2 + OBSERVATION_FIELD_COUNT + 1);
		}
	}
	sqlite3_reset(history);
}

/* Adds the other's observation (the current row of s->their_rows) with
 * its uuid and history. */
static int observation_add(struct merge *m, struct observation_statements *s,
			   const char *uuid, int64_t their_id, struct olhar_error *err)
{
	struct version_list theirs = { 0 }, changes = { 0 };
	changes.field_count = 3;
	history_read(m, s->their_history, their_id, true, &theirs, &changes);
	struct version current = { 0 };
	version_read(m, s->their_rows, 2, true, &current);
	char *created_at = column_text(s->their_rows, 2 + OBSERVATION_FIELD_COUNT + 1);
	int status = OLHAR_OK;
	for (int f = 0; f <= OBSERVATION_EMOTION_FIELD; f++)
		if (current.fields[f][0] == 't')
			status = error_set(err, OLHAR_IO,
					   "%s: observation %s names a %s this merge "
					   "could not match or add",
					   m->other_path, uuid, observation_field_names[f]);
	sqlite3_bind_text(s->insert, 1, uuid, -1, SQLITE_STATIC);
	bind_fields(s->insert, 2, (const char *const *)current.fields, current.at,
		    created_at);
	if (status == OLHAR_OK && sqlite3_step(s->insert) != SQLITE_DONE)
		status = db_fail(m->db, "adding an observation", err);
	sqlite3_reset(s->insert);
	int64_t id = sqlite3_last_insert_rowid(db_handle(m->db));
	for (size_t i = 0; status == OLHAR_OK && i < theirs.count; i++) {
		struct version *version = &theirs.versions[i];
		bool unmatched = false;
		for (int f = 0; f <= OBSERVATION_EMOTION_FIELD; f++)
			unmatched |= version->fields[f][0] == 't';
		if (unmatched)
			continue;
		sqlite3_bind_int64(s->insert_history, 1, id);
		sqlite3_bind_text(s->insert_history, 2, changes.versions[i].fields[0], -1,
				  SQLITE_STATIC);
		sqlite3_bind_text(s->insert_history, 3, changes.versions[i].fields[1], -1,
				  SQLITE_STATIC);
		sqlite3_bind_text(s->insert_history, 4, uuid, -1, SQLITE_STATIC);
		bind_fields(s->insert_history, 5, (const char *const *)version->fields,
			    version->at, changes.versions[i].fields[2]);
		if (sqlite3_step(s->insert_history) != SQLITE_DONE)
			status = db_fail(m->db, "adding an observation's history", err);
		sqlite3_reset(s->insert_history);
	}
	if (status == OLHAR_OK)
		status = record_change(m, "observation", uuid, "add", 0, err);
	for (int f = 0; f < OBSERVATION_FIELD_COUNT; f++)
		free(current.fields[f]);
	free(current.at);
	free(created_at);
	version_list_free(&theirs);
	version_list_free(&changes);
	return status;
}

/* Sets each version's who: the annotator's name. */
static void versions_name_annotators(struct merge *m, struct version_list *list)
{
	for (size_t i = 0; i < list->count; i++)
		list->versions[i].who =
			named_row(m, list->versions[i].fields[OBSERVATION_ANNOTATOR_FIELD],
				  "SELECT name FROM annotator WHERE id = ?1");
}

/* Merges an observation both databases hold (ours: id), three ways. */
static int observation_merge(struct merge *m, struct observation_statements *s,
			     const char *uuid, int64_t id, int64_t their_id,
			     struct olhar_error *err)
{
	struct version_list ours = { 0 }, theirs = { 0 };
	history_read(m, s->our_history, id, false, &ours, NULL);
	version_read(m, s->our_row, 1, false, version_add(&ours));
	history_read(m, s->their_history, their_id, true, &theirs, NULL);
	version_read(m, s->their_rows, 2, true, version_add(&theirs));
	struct comparison comparison;
	compare_versions(&ours, &theirs, &comparison);
	int status = OLHAR_OK;
	if (comparison.equal)
		goto done;
	versions_name_annotators(m, &ours);
	versions_name_annotators(m, &theirs);
	report_sides(m, "observation", uuid, &ours, &theirs, &comparison,
		     observation_field_names, OBSERVATION_DELETED_FIELD);
	const char *fields[OBSERVATION_FIELD_COUNT];
	bool settled = merged_fields(m, "observation", uuid, &ours, &theirs, &comparison,
				     observation_field_names, show_observation_field,
				     fields);
	const struct version *o = &ours.versions[ours.count - 1];
	const struct version *t = &theirs.versions[theirs.count - 1];
	bool changes = false, as_theirs = true;
	for (int f = 0; f < OBSERVATION_FIELD_COUNT; f++) {
		changes |= strcmp(fields[f], o->fields[f]) != 0;
		as_theirs &= strcmp(fields[f], t->fields[f]) == 0;
	}
	if (!settled || !changes)
		goto done;
	const char *deleted = fields[OBSERVATION_DELETED_FIELD];
	const char *change = strcmp(deleted, o->fields[OBSERVATION_DELETED_FIELD]) == 0
				     ? "update"
			     : strcmp(deleted, "1") == 0 ? "delete"
							  : "restore";
	if (strcmp(change, "update") == 0)
		m->result.updated++;
	else if (strcmp(change, "delete") == 0)
		m->result.deleted++;
	else
		m->result.restored++;
	if (!m->write)
		goto done;
	for (int f = 0; f <= OBSERVATION_EMOTION_FIELD; f++)
		if (fields[f][0] == 't') {
			status = error_set(err, OLHAR_IO,
					   "%s: observation %s names a %s this merge "
					   "could not match or add",
					   m->other_path, uuid, observation_field_names[f]);
			goto done;
		}
	/* The merged version is theirs when it holds their fields, else
	 * a new one, made at the later of the two times: both directions
	 * of a merge make the same row. */
	const char *at = as_theirs || strcmp(t->at, o->at) > 0 ? t->at : o->at;
	bind_fields(s->update, 1, fields, at, NULL);
	sqlite3_bind_int64(s->update, OBSERVATION_FIELD_COUNT + 2, id);
	if (sqlite3_step(s->update) != SQLITE_DONE)
		status = db_fail(m->db, "merging an observation", err);
	sqlite3_reset(s->update);
	int64_t history = 0;
	if (status == OLHAR_OK)
		status = query_id(m->db,
				  "SELECT max(id) FROM observation_history WHERE "
				  "observation_id = ?1",
				  id, NULL, &history, err);
	if (status == OLHAR_OK)
		status = record_change(m, "observation", uuid, change, history, err);
done:
	version_list_free(&ours);
	version_list_free(&theirs);
	return status;
}

/* The other's observations, by uuid; for a diff, then ours it lacks. */
static int merge_observations(struct merge *m, struct olhar_error *err)
{
	observation_fields_init();
	struct observation_statements s;
	int status = observation_statements_prepare(m, &s, err);
	int result = SQLITE_DONE;
	while (status == OLHAR_OK && (result = sqlite3_step(s.their_rows)) == SQLITE_ROW) {
		int64_t their_id = sqlite3_column_int64(s.their_rows, 0);
		const char *uuid = (const char *)sqlite3_column_text(s.their_rows, 1);
		sqlite3_bind_text(s.our_row, 1, uuid, -1, SQLITE_STATIC);
		int found = sqlite3_step(s.our_row);
		if (found == SQLITE_ROW) {
			status = observation_merge(m, &s, uuid,
						   sqlite3_column_int64(s.our_row, 0),
						   their_id, err);
		} else if (found == SQLITE_DONE) {
			bool deleted = sqlite3_column_int(s.their_rows,
							  2 + OBSERVATION_DELETED_FIELD) == 1;
			report(m, "observation", uuid, "theirs", "added",
			       deleted ? "deleted" : "", NULL, NULL, NULL);
			m->result.added++;
			if (m->write)
				status = observation_add(m, &s, uuid, their_id, err);
		} else {
			status = db_fail(m->db, "comparing observations", err);
		}
		sqlite3_reset(s.our_row);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	observation_statements_free(&s);
	if (status != OLHAR_OK || !m->report_ours)
		return status;
	/* Ours alone: every uuid of ours the other lacks. */
	sqlite3_stmt *ours, *find;
	if (db_prepare(m->db, "SELECT uuid, deleted FROM observation ORDER BY id", &ours,
		       err))
		return err->status;
	if (other_prepare(m, "SELECT 1 FROM observation WHERE uuid = ?1", &find, err)) {
		sqlite3_finalize(ours);
		return err->status;
	}
	while (sqlite3_step(ours) == SQLITE_ROW) {
		sqlite3_bind_value(find, 1, sqlite3_column_value(ours, 0));
		if (sqlite3_step(find) == SQLITE_DONE)
			report(m, "observation", (const char *)sqlite3_column_text(ours, 0),
			       "ours", "added", sqlite3_column_int(ours, 1) ? "deleted" : "",
			       NULL, NULL, NULL);
		sqlite3_reset(find);
	}
	sqlite3_finalize(find);
	sqlite3_finalize(ours);
	return OLHAR_OK;
}

/* ---- authored expressions ---- */

/* The other's authored expressions, by state. An expression keeps no
 * history, so two different texts are a conflict whichever side wrote
 * its text last. */
static int merge_expressions(struct merge *m, struct olhar_error *err)
{
	sqlite3_stmt *theirs;
	if (other_prepare(m, "SELECT x.emotion_id, e.name, x.gdl, x.updated_at FROM "
			     "expression x JOIN emotion e ON e.id = x.emotion_id WHERE "
			     "x.source = 'authored' ORDER BY e.name",
			  &theirs, err))
		return err->status;
	int status = OLHAR_OK, result;
	while (status == OLHAR_OK && (result = sqlite3_step(theirs)) == SQLITE_ROW) {
		int64_t state = id_map_get(&m->emotions, sqlite3_column_int64(theirs, 0));
		const char *name = (const char *)sqlite3_column_text(theirs, 1);
		const char *gdl = (const char *)sqlite3_column_text(theirs, 2);
		const char *at = (const char *)sqlite3_column_text(theirs, 3);
		sqlite3_stmt *ours;
		if (db_prepare(m->db, "SELECT id, gdl, updated_at FROM expression WHERE "
				      "emotion_id = ?1 AND source = 'authored'",
			       &ours, err)) {
			status = err->status;
			break;
		}
		sqlite3_bind_int64(ours, 1, state);
		bool found = sqlite3_step(ours) == SQLITE_ROW;
		bool take = !found;
		if (found && strcmp((const char *)sqlite3_column_text(ours, 1), gdl) != 0) {
			const char *our_at = (const char *)sqlite3_column_text(ours, 2);
			bool settled;
			take = conflict_side(m, "expression", name, our_at, at, &settled);
			m->result.conflicts++;
			if (!settled) {
				m->result.unresolved++;
				take = false;
			}
			struct strbuf a = { 0 }, b = { 0 };
			strbuf_printf(&a, "authored text (%s)", our_at);
			strbuf_printf(&b, "authored text (%s)", at);
			report(m, "expression", name, "both", "conflict", "gdl", a.data,
			       b.data, settled ? (take ? "theirs" : "ours") : "");
			strbuf_free(&a);
			strbuf_free(&b);
		} else if (!found) {
			report(m, "expression", name, "theirs", "added", "", NULL, NULL, NULL);
		}
		sqlite3_finalize(ours);
		if (!take)
			continue;
		/* A database from elsewhere brings its text: it must be an
		 * expression, as gdl import would take it. */
		if (m->write && m->options && m->options->check_expression &&
		    m->options->check_expression(name, gdl, err) != OLHAR_OK) {
			char shown[QUOTED_SIZE];
			status = error_prefix(err, "%s: the authored expression of %s "
					      "is not one gdl import would take; "
					      "nothing was merged",
					      m->other_path, text_quoted(name, shown));
			break;
		}
		m->result.other_rows++;
		if (!m->write)
			continue;
		sqlite3_stmt *put;
		status = db_prepare(m->db,
				    found ? "UPDATE expression SET gdl = ?2, updated_at = ?3 "
					    "WHERE emotion_id = ?1 AND source = 'authored'"
					  : "INSERT INTO expression (emotion_id, source, gdl, "
					    "updated_at) VALUES (?1, 'authored', ?2, ?3)",
				    &put, err);
		if (status != OLHAR_OK)
			break;
		sqlite3_bind_int64(put, 1, state);
		db_bind_text(put, 2, gdl);
		db_bind_text(put, 3, at);
		if (sqlite3_step(put) != SQLITE_DONE)
			status = db_fail(m->db, "merging an authored expression", err);
		sqlite3_finalize(put);
		if (status == OLHAR_OK)
			status = record_change(m, "expression", name, found ? "update" : "add",
					       0, err);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(theirs);
	return status;
}

/* ---- studies and their sessions ---- */

/* Copies the other's session their_session (of our study) with its
 * answers. */
static int session_copy(struct merge *m, sqlite3_stmt *session, int64_t study,
			struct olhar_error *err)
{
	sqlite3_stmt *insert, *answers, *answer;
	if (db_prepare(m->db,
		       "INSERT INTO study_session (study, session, participant, "
		       "started_at, finished_at, checksum, file, imported_at) VALUES "
		       "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
		       &insert, err))
		return err->status;
	sqlite3_bind_int64(insert, 1, study);
	for (int i = 2; i <= 8; i++)
		sqlite3_bind_value(insert, i, sqlite3_column_value(session, i - 1));
	int status = OLHAR_OK;
	if (sqlite3_step(insert) != SQLITE_DONE)
		status = db_fail(m->db, "adding a study session", err);
	sqlite3_finalize(insert);
	int64_t id = sqlite3_last_insert_rowid(db_handle(m->db));
	if (status != OLHAR_OK)
		return status;
	/* The response times, where the other copy has them (migration 10). */
	if (other_prepare(m, other_has_column(m, "study_response", "response_ms")
				     ? "SELECT trial, scene, repetition, question, condition, "
				       "label, value, answer, response_ms FROM study_response "
				       "WHERE session = ?1 ORDER BY id"
				     : "SELECT trial, scene, repetition, question, condition, "
				       "label, value, answer, NULL FROM study_response "
				       "WHERE session = ?1 ORDER BY id",
			  &answers, err))
		return err->status;
	if (db_prepare(m->db,
		       "INSERT INTO study_response (session, trial, scene, repetition, "
		       "question, condition, label, value, answer, response_ms) VALUES "
		       "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
		       &answer, err)) {
		sqlite3_finalize(answers);
		return err->status;
	}
	sqlite3_bind_int64(answers, 1, sqlite3_column_int64(session, 0));
	while (status == OLHAR_OK && sqlite3_step(answers) == SQLITE_ROW) {
		sqlite3_bind_int64(answer, 1, id);
		for (int i = 0; i < 9; i++)
			sqlite3_bind_value(answer, i + 2, sqlite3_column_value(answers, i));
		if (sqlite3_step(answer) != SQLITE_DONE)
			status = db_fail(m->db, "adding a study answer", err);
		sqlite3_reset(answer);
	}
	sqlite3_finalize(answers);
	sqlite3_finalize(answer);
	return status;
}

/* The sessions of the other's study their_study, merged into our study
 * (0: none yet, in a diff) by session number: one both hold with the
 * same file's checksum is one; with different answers, a conflict. */
static int merge_sessions(struct merge *m, const char *name, int64_t their_study,
			  int64_t study, struct olhar_error *err)
{
	sqlite3_stmt *sessions;
	if (other_prepare(m, "SELECT id, session, participant, started_at, finished_at, "
			     "checksum, file, imported_at FROM study_session WHERE "
			     "study = ?1 ORDER BY session",
			  &sessions, err))
		return err->status;
	sqlite3_bind_int64(sessions, 1, their_study);
	int status = OLHAR_OK;
	while (status == OLHAR_OK && sqlite3_step(sessions) == SQLITE_ROW) {
		int number = sqlite3_column_int(sessions, 1);
		struct strbuf key = { 0 };
		strbuf_printf(&key, "%s/%d", name, number);
		sqlite3_stmt *ours;
		status = db_prepare(m->db,
				    "SELECT id, checksum, participant, file, imported_at "
				    "FROM study_session WHERE study = ?1 AND session = ?2",
				    &ours, err);
		if (status != OLHAR_OK) {
			strbuf_free(&key);
			break;
		}
		sqlite3_bind_int64(ours, 1, study);
		sqlite3_bind_int(ours, 2, number);
		bool found = sqlite3_step(ours) == SQLITE_ROW;
		bool take = !found;
		int64_t our_session = found ? sqlite3_column_int64(ours, 0) : 0;
		if (found && strcmp((const char *)sqlite3_column_text(ours, 1),
				    (const char *)sqlite3_column_text(sessions, 5)) != 0) {
			bool settled;
			take = conflict_side(m, "session", key.data,
					     (const char *)sqlite3_column_text(ours, 4),
					     (const char *)sqlite3_column_text(sessions, 7),
					     &settled);
			m->result.conflicts++;
			if (!settled) {
				m->result.unresolved++;
				take = false;
			}
			struct strbuf a = { 0 }, b = { 0 };
			strbuf_printf(&a, "participant %s, %s (%s)",
				      (const char *)sqlite3_column_text(ours, 2),
				      (const char *)sqlite3_column_text(ours, 3),
				      (const char *)sqlite3_column_text(ours, 4));
			strbuf_printf(&b, "participant %s, %s (%s)",
				      (const char *)sqlite3_column_text(sessions, 2),
				      (const char *)sqlite3_column_text(sessions, 6),
				      (const char *)sqlite3_column_text(sessions, 7));
			report(m, "session", key.data, "both", "conflict", "answers", a.data,
			       b.data, settled ? (take ? "theirs" : "ours") : "");
			strbuf_free(&a);
			strbuf_free(&b);
		} else if (!found) {
			report(m, "session", key.data, "theirs", "added", "", NULL, NULL, NULL);
		}
		sqlite3_finalize(ours);
		if (take) {
			m->result.other_rows++;
			if (m->write && our_session) {
				/* The answers of the session chosen replace ours,
				 * as the user asked. */
				sqlite3_stmt *drop;
				status = db_prepare(m->db,
						    "DELETE FROM study_response WHERE session = ?1",
						    &drop, err);
				if (status == OLHAR_OK) {
					sqlite3_bind_int64(drop, 1, our_session);
					if (sqlite3_step(drop) != SQLITE_DONE)
						status = db_fail(m->db, "replacing a session", err);
					sqlite3_finalize(drop);
				}
				if (status == OLHAR_OK &&
				    db_prepare(m->db, "DELETE FROM study_session WHERE id = ?1",
					       &drop, err) == OLHAR_OK) {
					sqlite3_bind_int64(drop, 1, our_session);
					if (sqlite3_step(drop) != SQLITE_DONE)
						status = db_fail(m->db, "replacing a session", err);
					sqlite3_finalize(drop);
				}
			}
			if (m->write && status == OLHAR_OK)
				status = session_copy(m, sessions, study, err);
			if (m->write && status == OLHAR_OK)
				status = record_change(m, "session", key.data,
						       our_session ? "update" : "add", 0, err);
		}
		strbuf_free(&key);
	}
	sqlite3_finalize(sessions);
	return status;
}

/* The other's studies, by name; a study both hold in two versions (their
 * fingerprints differ) is a conflict. */
static int merge_studies(struct merge *m, struct olhar_error *err)
{
	if (!other_has_table(m, "study"))
		return OLHAR_OK;
	sqlite3_stmt *theirs;
	if (other_prepare(m, "SELECT id, name, fingerprint, source, plan, sessions, "
			     "made_at FROM study ORDER BY name",
			  &theirs, err))
		return err->status;
	int status = OLHAR_OK, result;
	while (status == OLHAR_OK && (result = sqlite3_step(theirs)) == SQLITE_ROW) {
		const char *name = (const char *)sqlite3_column_text(theirs, 1);
		const char *fingerprint = (const char *)sqlite3_column_text(theirs, 2);
		int64_t study = 0;
		sqlite3_stmt *ours;
		if (db_prepare(m->db, "SELECT id, fingerprint, made_at FROM study WHERE name = ?1",
			       &ours, err)) {
			status = err->status;
			break;
		}
		db_bind_text(ours, 1, name);
		bool found = sqlite3_step(ours) == SQLITE_ROW;
		bool same = found && strcmp((const char *)sqlite3_column_text(ours, 1),
					    fingerprint) == 0;
		if (found)
			study = sqlite3_column_int64(ours, 0);
		if (found && !same) {
			bool settled;
			bool take = conflict_side(m, "study", name,
						  (const char *)sqlite3_column_text(ours, 2),
						  (const char *)sqlite3_column_text(theirs, 6),
						  &settled);
			m->result.conflicts++;
			if (!settled)
				m->result.unresolved++;
			report(m, "study", name, "both", "conflict", "fingerprint",
			       (const char *)sqlite3_column_text(ours, 1), fingerprint,
			       settled ? (take ? "theirs" : "ours") : "");
			if (settled && take && m->write)
				status = error_set(err, OLHAR_INVALID,
						   "study %s: the two databases hold two "
						   "versions of it; olhar keeps a study's "
						   "answers with the version they answered, so "
						   "only 'ours' settles it",
						   name);
		}
		sqlite3_finalize(ours);
		if (status != OLHAR_OK || (found && !same))
			continue;
		if (!found) {
			report(m, "study", name, "theirs", "added", "", NULL, NULL, NULL);
			m->result.other_rows++;
			if (m->write) {
				sqlite3_stmt *insert;
				status = db_prepare(m->db,
						    "INSERT INTO study (name, fingerprint, source, "
						    "plan, sessions, made_at) VALUES (?1, ?2, ?3, "
						    "?4, ?5, ?6)",
						    &insert, err);
				if (status != OLHAR_OK)
					break;
				for (int i = 1; i <= 6; i++)
					sqlite3_bind_value(insert, i, sqlite3_column_value(theirs, i));
				if (sqlite3_step(insert) != SQLITE_DONE)
					status = db_fail(m->db, "adding a study", err);
				study = sqlite3_last_insert_rowid(db_handle(m->db));
				sqlite3_finalize(insert);
				if (status == OLHAR_OK)
					status = record_change(m, "study", name, "add", 0, err);
			}
		}
		if (status == OLHAR_OK)
			status = merge_sessions(m, name, sqlite3_column_int64(theirs, 0), study,
						err);
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = other_fail(m, err);
	sqlite3_finalize(theirs);
	return status;
}

/* ---- what only this database has (db diff) ---- */

/* Whether map sends some row of the other database to id. */
static bool id_map_reaches(const struct id_map *map, int64_t id)
{
	for (size_t i = 0; i < map->capacity; i++)
		if (map->keys[i] != 0 && map->values[i] == id)
			return true;
	return false;
}

/* Reports each row sql lists (id, key) that no row of the other database
 * matched (map) as added on our side. */
static int report_unmatched(struct merge *m, const char *kind, const char *sql,
			    const struct id_map *map, struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(m->db, sql, &statement, err))
		return err->status;
	while (sqlite3_step(statement) == SQLITE_ROW)
		if (!id_map_reaches(map, sqlite3_column_int64(statement, 0)))
			report(m, kind, (const char *)sqlite3_column_text(statement, 1), "ours",
			       "added", "", NULL, NULL, NULL);
	sqlite3_finalize(statement);
	return OLHAR_OK;
}

/* Reports each row sql lists on this database (key, then the values
 * bound to their_sql) that their_sql finds no row for in the other. */
static int report_missing_there(struct merge *m, const char *kind, const char *sql,
				const char *their_sql, struct olhar_error *err)
{
	sqlite3_stmt *ours, *theirs;
	if (db_prepare(m->db, sql, &ours, err))
		return err->status;
	if (other_prepare(m, their_sql, &theirs, err)) {
		sqlite3_finalize(ours);
		return err->status;
	}
	int bound = sqlite3_bind_parameter_count(theirs);
	while (sqlite3_step(ours) == SQLITE_ROW) {
		for (int i = 1; i <= bound; i++)
			sqlite3_bind_value(theirs, i, sqlite3_column_value(ours, i));
		if (sqlite3_step(theirs) != SQLITE_ROW)
			report(m, kind, (const char *)sqlite3_column_text(ours, 0), "ours",
			       "added", "", NULL, NULL, NULL);
		sqlite3_reset(theirs);
	}
	sqlite3_finalize(ours);
	sqlite3_finalize(theirs);
	return OLHAR_OK;
}

/* The names, aliases, authored expressions, studies and sessions only
 * this database has (observations: merge_observations). */
static int diff_ours_only(struct merge *m, struct olhar_error *err)
{
	if (report_unmatched(m, "emotion", "SELECT id, name FROM emotion ORDER BY name",
			     &m->emotions, err) ||
	    report_missing_there(m, "alias",
				 "SELECT alias, folded FROM emotion_alias ORDER BY folded",
				 "SELECT 1 FROM emotion_alias WHERE folded = ?1", err) ||
	    report_unmatched(m, "annotator",
			     "SELECT id, name FROM annotator WHERE merged_into IS NULL "
			     "AND name <> '' ORDER BY folded",
			     &m->annotators, err) ||
	    report_unmatched(m, "film",
			     "SELECT id, title FROM film WHERE deleted = 0 AND "
			     "merged_into IS NULL ORDER BY folded",
			     &m->films, err) ||
	    report_unmatched(m, "character",
			     "SELECT c.id, f.title || '/' || c.name FROM character c "
			     "JOIN film f ON f.id = c.film_id WHERE c.merged_into IS "
			     "NULL AND c.name <> '' AND f.deleted = 0 ORDER BY f.folded, "
			     "c.folded",
			     &m->characters, err) ||
	    report_missing_there(m, "expression",
				 "SELECT e.name, e.name FROM expression x JOIN emotion e "
				 "ON e.id = x.emotion_id WHERE x.source = 'authored' "
				 "ORDER BY e.name",
				 "SELECT 1 FROM expression x JOIN emotion e ON e.id = "
				 "x.emotion_id WHERE x.source = 'authored' AND e.name = ?1",
				 err))
		return err->status;
	if (!other_has_table(m, "study"))
		return report_missing_there(m, "study",
					    "SELECT name, name FROM study ORDER BY name",
					    "SELECT 1 WHERE ?1 IS NULL", err);
	return report_missing_there(m, "study", "SELECT name, name FROM study ORDER BY name",
				    "SELECT 1 FROM study WHERE name = ?1", err) ||
			       report_missing_there(
				       m, "session",
				       "SELECT s.name || '/' || t.session, s.name, t.session "
				       "FROM study_session t JOIN study s ON s.id = t.study "
				       "ORDER BY s.name, t.session",
				       "SELECT 1 FROM study_session t JOIN study s ON s.id = "
				       "t.study WHERE s.name = ?1 AND t.session = ?2",
				       err)
		       ? err->status
		       : OLHAR_OK;
}

/* ---- the steps, the diff and the merge ---- */

/* Every step in the order references need: states, then names, then
 * scenes, observations, expressions and studies. */
static int merge_steps(struct merge *m, struct olhar_error *err)
{
	if (merge_emotions(m, err) || merge_aliases(m, err) ||
	    merge_annotators(m, err) || merge_films(m, err) ||
	    merge_characters(m, err) || merge_scenes(m, err) ||
	    merge_observations(m, err) || merge_expressions(m, err) ||
	    merge_studies(m, err))
		return err->status;
	return m->report_ours ? diff_ours_only(m, err) : OLHAR_OK;
}

int db_diff(struct db *db, const char *other_path,
	    void (*visit)(const struct db_merge_item *item, void *data), void *data,
	    struct olhar_error *err)
{
	struct merge m = { 0 };
	m.db = db;
	m.report_ours = true;
	m.visit = visit;
	m.data = data;
	int status = other_open(&m, db, other_path, err);
	bool own = status == OLHAR_OK && !db_in_transaction(db);
	if (own)
		status = db_exec(db, "BEGIN", "reading the database", err);
	if (status == OLHAR_OK)
		status = merge_steps(&m, err);
	if (own)
		db_exec(db, "ROLLBACK", "ending the read", NULL);
	merge_free(&m);
	return status;
}

/* Writes the merge's own record: the other's path, application id and
 * version, and the time. */
static int record_merge(struct merge *m, struct olhar_error *err)
{
	char now[40];
	db_now(now);
	sqlite3_stmt *statement;
	if (db_prepare(m->db,
		       "INSERT INTO db_merge (source, application_id, source_version, "
		       "merged_at) VALUES (?1, ?2, ?3, ?4)",
		       &statement, err))
		return err->status;
	db_bind_text(statement, 1, m->other_source);
	sqlite3_bind_int64(statement, 2, DB_APPLICATION_ID);
	sqlite3_bind_int(statement, 3, m->other_version);
	sqlite3_bind_text(statement, 4, now, -1, SQLITE_TRANSIENT);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(m->db, "recording the merge", err);
	m->record = sqlite3_last_insert_rowid(db_handle(m->db));
	return OLHAR_OK;
}

int db_merge(struct db *db, const char *other_path,
	     const struct db_merge_options *options, struct db_merge_result *result,
	     struct olhar_error *err)
{
	memset(result, 0, sizeof *result);
	struct merge m = { 0 };
	m.db = db;
	m.write = true;
	m.options = options;
	m.visit = options->visit;
	m.data = options->data;
	m.resolution_used = xcalloc(options->resolution_count + 1, sizeof(bool));
	m.resolution_kind = xcalloc(options->resolution_count + 1, sizeof(const char *));
	m.resolution_ambiguous = xcalloc(options->resolution_count + 1, sizeof(bool));
	int status = other_open(&m, db, other_path, err);
	if (status == OLHAR_OK && db->read_only)
		status = error_set(err, OLHAR_IO,
				   "%s: the database is read-only here; nothing was merged",
				   db->path);
	if (status == OLHAR_OK)
		status = db_begin(db, err);
	if (status != OLHAR_OK) {
		merge_free(&m);
		return status;
	}
	status = record_merge(&m, err);
	if (status == OLHAR_OK)
		status = merge_steps(&m, err);
	for (size_t i = 0; status == OLHAR_OK && i < options->resolution_count; i++)
		if (!m.resolution_used[i])
			status = error_set(err, OLHAR_USAGE,
					   "--resolve %s: no conflict has this key; "
					   "'olhar db diff %s' lists the conflicts",
					   options->resolutions[i].key, other_path);
		else if (m.resolution_ambiguous[i])
			status = error_set(err, OLHAR_USAGE,
					   "--resolve %s: rows of more than one kind have "
					   "this key; give the kind too, as KIND:KEY (%s:%s, "
					   "the kind as 'olhar db diff %s' lists it); "
					   "nothing was merged",
					   options->resolutions[i].key,
					   m.resolution_kind[i], options->resolutions[i].key,
					   other_path);
	if (status == OLHAR_OK && m.result.unresolved > 0)
		status = error_set(err, OLHAR_INVALID,
				   "%lld conflict%s: both databases changed the same "
				   "field; nothing was merged. Settle them with --prefer "
				   "ours|theirs|newer, or one by one with --resolve "
				   "KEY=ours|theirs",
				   (long long)m.result.unresolved,
				   m.result.unresolved == 1 ? "" : "s");
	int64_t changed = m.result.added + m.result.updated + m.result.deleted +
			  m.result.restored;
	if (status == OLHAR_OK && changed > 0)
		status = db_compiled_stale(db, &m.result.stale, err);
	/* A merge that brought nothing leaves no record either: merging
	 * twice changes nothing the second time. */
	int64_t brought = 0;
	if (status == OLHAR_OK)
		status = query_id(db, "SELECT count(*) FROM db_merge_change WHERE merge = ?1",
				  m.record, NULL, &brought, err);
	*result = m.result;
	merge_free(&m);
	if (status == OLHAR_OK && !options->dry_run && brought > 0)
		return db_commit(db, err);
	db_rollback(db);
	return status;
}

int db_compiled_stale(struct db *db, int64_t *count, struct olhar_error *err)
{
	return db_query_integer(db,
				"SELECT count(*) FROM expression WHERE source = 'compiled' "
				"AND updated_at < (SELECT max(m.merged_at) FROM db_merge m "
				"WHERE EXISTS (SELECT 1 FROM db_merge_change c WHERE "
				"c.merge = m.id AND c.kind = 'observation'))",
				count, err);
}

int db_merge_of_history(struct db *db, int64_t history, char **source,
			struct olhar_error *err)
{
	*source = NULL;
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT m.source, m.application_id FROM db_merge_change c JOIN "
		       "db_merge m ON m.id = c.merge WHERE c.kind = 'observation' AND "
		       "c.history = ?1",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, history);
	if (sqlite3_step(statement) == SQLITE_ROW) {
		struct strbuf text = { 0 };
		strbuf_printf(&text, "merged from %s (application id 0x%08llX)",
			      (const char *)sqlite3_column_text(statement, 0),
			      (unsigned long long)sqlite3_column_int64(statement, 1));
		*source = strbuf_take(&text);
	}
	sqlite3_finalize(statement);
	return OLHAR_OK;
}

int db_merge_changed_since(struct db *db, const char *uuid, const char *since,
			   bool *changed, struct olhar_error *err)
{
	*changed = false;
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT 1 FROM db_merge_change c JOIN db_merge m ON m.id = c.merge "
		       "WHERE c.kind = 'observation' AND c.item = ?1 AND m.merged_at > ?2 "
		       "LIMIT 1",
		       &statement, err))
		return err->status;
	db_bind_text(statement, 1, uuid);
	db_bind_text(statement, 2, since);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result == SQLITE_ROW)
		*changed = true;
	else if (result != SQLITE_DONE)
		return db_fail(db, "reading the merge record", err);
	return OLHAR_OK;
}
