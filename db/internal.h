/*
 * Private to db/: the connection struct, its cache of prepared statements,
 * and helpers shared by the files of db/. Only db/ includes it.
 */
#ifndef OLHAR_DB_INTERNAL_H
#define OLHAR_DB_INTERNAL_H

#include <sqlite3.h>

#include "db/db.h"

/* The statements the module prepares once per connection and reuses. */
enum db_statement_id {
	STATEMENT_FILM_BY_FOLDED,
	STATEMENT_CHARACTER_FIND,
	STATEMENT_CHARACTER_INSERT,
	STATEMENT_ANNOTATOR_FIND,
	STATEMENT_ANNOTATOR_INSERT,
	STATEMENT_EMOTION_BY_FOLDED,
	STATEMENT_SCENE_FIND,
	STATEMENT_SCENE_INSERT,
	STATEMENT_SCENE_INSERT_NEW,
	STATEMENT_OBSERVATION_INSERT,
	STATEMENT_OBSERVATION_BY_UUID,
	STATEMENT_OBSERVATION_SAME,
	STATEMENT_COUNT
};

/* A remembered name → id lookup; a few recent entries per kind keep bulk
 * imports from asking the database the same question on every row. */
#define DB_CACHE_SIZE 64
struct db_cache_entry {
	int64_t owner;       /* the film of a character; 0 otherwise */
	char *name;
	int64_t id;
};
struct db_cache {
	struct db_cache_entry entries[DB_CACHE_SIZE];
	size_t next;         /* the slot the next insertion overwrites */
	size_t last;         /* the slot found last, looked at first */
};

/* The scene an observation was last added to: consecutive observations
 * of one scene (its annotators' readings) then need no look-up. */
/* An observation a bulk transaction added to the scene it created last:
 * what a later row of the same scene is compared with, instead of the
 * database, to find the same observation twice. */
struct db_scene_member {
	int64_t id, annotator, emotion;
	int role;
	bool has_intensity;
	double intensity;
	int values[DB_KEY_COUNT];
	char *notes;         /* owned */
};

/* How many observations of one new scene are kept in memory; a scene with
 * more is looked up in the database again, as any other. */
#define DB_SCENE_MEMBERS 32

struct db_last_scene {
	int64_t film, character, start_ms, end_ms;
	int64_t id;          /* 0: none */
	/* When the scene was created by the bulk transaction under way, its
	 * every observation is one of members[0 .. member_count); false when
	 * not, or when more than DB_SCENE_MEMBERS were added. */
	bool all_known;
	int member_count;
	struct db_scene_member members[DB_SCENE_MEMBERS];
};

/* Forgets the last scene and what was known of its observations; every
 * change of observations other than db_observation_insert calls it. */
void db_last_scene_forget(struct db *db);

/*
 * A vocabulary's values found by their first two letters: by_letters
 * [(c0 & 31) * 32 + (c1 & 31)] is the index + 1 of the only value that
 * starts with letters c0 c1, or 0 when none or several do. Reading a
 * stored value is then one look-up, not a comparison with each value.
 */
struct db_value_table {
	const char *const *values;
	int count;
	signed char by_letters[32 * 32];
};

/* How many reference triggers a bulk transaction sets aside. */
#define DB_BULK_TRIGGERS 2

struct db {
	sqlite3 *handle;
	char *path;
	bool read_only;
	const char *not_olhar;  /* why opening found no olhar database */
	struct db_open_options options;  /* as opened */
	sqlite3_stmt *statements[STATEMENT_COUNT];
	struct db_cache films, characters, annotators, emotions;
	struct db_last_scene last_scene;
	struct db_value_table key_values[DB_KEY_COUNT]; /* by enum db_key */
	struct db_value_table role_values;
	unsigned char random[4096]; /* buffered /dev/urandom for uuids */
	size_t random_used;
	uint64_t uuid_ms;            /* the timestamp of the last uuid made */
	uint16_t uuid_counter;       /* and its counter (RFC 9562 §6.2) */
	char *notice;                /* what opening it did, for the user */
	bool may_upgrade;            /* read-only by choice: another connection
				      * may bring its schema up to date */
	char *set_aside[DB_BULK_TRIGGERS]; /* the CREATE TRIGGER texts a bulk
					    * transaction dropped, or NULL */
	bool bulk;                   /* a bulk transaction is under way */
	/* The vocabulary texts (role, then the keys: static strings) bound
	 * to STATEMENT_OBSERVATION_INSERT, which binds only those that
	 * changed since the row before; NULL when not bound. Only
	 * observation_insert may use that statement (db_statement would
	 * clear its bindings). */
	const char *insert_bound[1 + DB_KEY_COUNT];
	char insert_now[40];         /* its timestamps, bound without a copy */
	/* The last scene a bulk transaction looked for was new: the next is
	 * most likely new too, and is inserted before it is looked for. */
	bool scene_insert_first;
};

/* Returns the cached statement id, prepared on first use and reset. */
int db_statement(struct db *db, enum db_statement_id id, sqlite3_stmt **statement,
		 struct olhar_error *err);

/* db_statement, keeping the values bound before (for a caller that binds
 * only what changed); *fresh is true when it was just prepared and holds
 * none. */
int db_statement_keeping(struct db *db, enum db_statement_id id,
			 sqlite3_stmt **statement, bool *fresh,
			 struct olhar_error *err);

/* Prepares sql (caller finalizes). */
int db_prepare(struct db *db, const char *sql, sqlite3_stmt **statement,
	       struct olhar_error *err);

/*
 * Turns the connection's last SQLite error into an olhar error: a
 * constraint or vocabulary refusal is OLHAR_INVALID, anything else
 * (read-only, busy, full, corrupt) OLHAR_IO. doing says what was being
 * done ("adding the film"). Returns the status.
 */
int db_fail(struct db *db, const char *doing, struct olhar_error *err);

/* Binds text, or NULL when text is NULL. */
int db_bind_text(sqlite3_stmt *statement, int index, const char *text);

/* Copies column i as a new string ("" for NULL); the caller frees. */
char *db_column_strdup(sqlite3_stmt *statement, int column);

/* Every value of the first column that sql gives, for suggestions, its
 * ?1 (when it has one) bound to owner: *count strings, none when sql
 * cannot be run. The caller frees them with db_names_free. */
char **db_names_read(struct db *db, const char *sql, int64_t owner,
		     size_t *count);
void db_names_free(char **names, size_t count);

/* Fails (returns OLHAR_INVALID) with "unknown KIND 'NAME'WHERE; did you
 * mean 'X'? (see 'olhar KIND list')": WHERE may be "", and X is the
 * nearest of the names db_names_read(db, sql, owner) gives, the
 * suggestion left out when none is near. */
int db_unknown_name(struct db *db, const char *kind, const char *name,
		    const char *where, const char *sql, int64_t owner,
		    struct olhar_error *err);

/* Ends a change: when it opened its own transaction (own), commits on
 * success and rolls back on failure; inside the caller's, leaves it to
 * the caller. Returns the change's status. */
int db_change_finish(struct db *db, bool own, int status,
		     struct olhar_error *err);

/* Runs a query that gives one integer (a count, a pragma) into *value. */
int db_query_integer(struct db *db, const char *sql, int64_t *value,
		     struct olhar_error *err);
/* The text in the one row of sql's one column, ?1 bound to id, into
 * text (size bytes; "" when there is no row). */
int db_query_text_of(struct db *db, const char *sql, int64_t id, char *text,
		     size_t size, struct olhar_error *err);

/* Runs one statement binding the count integers of ids in order, as ?1,
 * ?2, ...; *changes, when not NULL, gets the rows it changed. doing
 * words a failure (db_fail). */
int db_run_ids(struct db *db, const char *sql, const int64_t *ids, int count,
	       int64_t *changes, const char *doing, struct olhar_error *err);

/* Runs a rename, sql binding ?1 the new name, ?2 its name_fold and ?3
 * the row's id; doing words a failure. */
int db_run_rename(struct db *db, const char *sql, const char *name,
		  int64_t id, const char *doing, struct olhar_error *err);

/* Moves every observation of annotator from to annotator to, each move
 * kept in the observation's history; adds how many to *moved. doing
 * words a failure (db/annotator.c). */
int db_annotator_observations_move(struct db *db, int64_t from, int64_t to,
				   int64_t *moved, const char *doing,
				   struct olhar_error *err);

/* True when a transaction is open on the connection. */
bool db_in_transaction(struct db *db);

/*
 * Applies migrations from .. to - 1 of schema/ on handle, inside the
 * caller's transaction and with foreign keys off, then checks that every
 * reference holds and records application_id and user_version = to. The
 * upgrade and db check's reference schema both build with it. path names
 * the database in errors. before, when not NULL, runs before each
 * migration with its index and data; an error it returns stops the
 * upgrade.
 */
int db_apply_migrations(sqlite3 *handle, int from, int to, const char *path,
			int (*before)(int migration, void *data,
				      struct olhar_error *err),
			void *data, struct olhar_error *err);

/* The schema version from which film, character and annotator names are
 * folded and unique so (schema/005_folded_names.sql). */
int db_folded_names_version(void);

/* Builds db's tables of vocabulary values (struct db_value_table). */
void db_value_tables_init(struct db *db);

/* Runs one SQL text without results. */
int db_exec(struct db *db, const char *sql, const char *doing,
	    struct olhar_error *err);

/* The current UTC time as "YYYY-MM-DDTHH:MM:SS.mmmZ" into out[40]. */
void db_now(char out[40]);

/* Looks the film in use that has the alias whose folded form is folded
 * up (db/film_alias.c); *found says whether there is one (then film is
 * filled). A database without aliases has none. */
int db_film_by_alias(struct db *db, const char *folded, struct db_film *film,
		     bool *found, struct olhar_error *err);

/* Fails (INVALID) when title, folded, is a film's alias, naming the
 * film. */
int db_film_alias_unused(struct db *db, const char *title,
			 struct olhar_error *err);

/* Name lookups through a cache: returns true and sets *id on a hit. */
bool db_cache_find(struct db_cache *cache, int64_t owner, const char *name,
		   int64_t *id);
void db_cache_store(struct db_cache *cache, int64_t owner, const char *name,
		    int64_t id);
void db_cache_clear(struct db_cache *cache);

/* Registers olhar_fold(text), name_fold as an SQL function, on a
 * connection (db/names.c). */
void db_fold_function_register(sqlite3 *handle);

/* Before any migration runs, when the one that makes folded names unique
 * is pending: refuses (OLHAR_IO, listing them, nothing changed) when film
 * titles, character names of a film or annotator names fold alike,
 * unless options->merge_names (db/names.c). */
int db_names_check_folding(struct db *db, const struct db_open_options *options,
			   struct olhar_error *err);

/* Inside that migration's transaction, before its SQL: moves the
 * observations of each group of names that fold alike to its first name,
 * telling options->notice; refuses as above without merge_names. */
int db_names_merge_folding(struct db *db, const struct db_open_options *options,
			   struct olhar_error *err);

/* The columns of a film row, in the order film rows are read, and the
 * function that reads them (db/film.c). */
#define FILM_COLUMNS "id, title, year, studio, style, fps, deleted, merged_into"
void db_film_from_row(sqlite3_stmt *statement, int first, struct db_film *film);

/* The scene of film, character, start and end, added when there is
 * none, into *id; *created (when not NULL) says which (db/scene_move.c). */
int db_scene_in(struct db *db, int64_t film, int64_t character,
		int64_t start_ms, int64_t end_ms, int64_t *id, bool *created,
		struct olhar_error *err);

/* Adds the scene of film, character, start and end unless it is there
 * (ON CONFLICT DO NOTHING), into *id, 0 when it was there. */
int db_scene_new(struct db *db, int64_t film, int64_t character,
		 int64_t start_ms, int64_t end_ms, int64_t *id,
		 struct olhar_error *err);

/* The live character the folded name means in film_id into *id (0: none):
 * the one so named, or the one a character so named was merged into
 * (db/film_characters.c; STATEMENT_CHARACTER_FIND's rule). */
int db_character_named(struct db *db, int64_t film_id, const char *folded,
		       int64_t *id, struct olhar_error *err);

/* Moves every observation of scene from to scene into, their updated_at
 * set to now (so each move is kept in the observation's history); adds
 * how many moved to *moved. */
int db_scene_observations_move(struct db *db, int64_t from, int64_t into,
			       const char *now, int64_t *moved,
			       struct olhar_error *err);

/* Resolves an emotion name or alias to its id and canonical name (may be
 * NULL); INVALID with a suggestion when unknown. */
int db_emotion_lookup(struct db *db, const char *name, int64_t *id,
		      char **canonical, struct olhar_error *err);

#endif
