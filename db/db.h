/*
 * db: the olhar database (docs/design.md §5, docs/schema.md). Opening applies the pragmas and
 * the migrations of schema/; the functions below give typed access to
 * films, emotions, observations, expressions and behaviour parameter sets.
 * Every statement is prepared and bound; every write transaction starts
 * with BEGIN IMMEDIATE. Errors come back in an olhar_error: OLHAR_INVALID
 * for a value the vocabulary or a constraint refuses, OLHAR_IO for the
 * database itself (missing, read-only, corrupt, busy, full).
 */
#ifndef OLHAR_DB_H
#define OLHAR_DB_H

#include <stdbool.h>
#include <stdint.h>

#include "base/base.h"

struct sqlite3;

/* An open database; opaque. One thread uses it at a time. */
struct db;

/* PRAGMA application_id of an olhar database ("OLHR"). */
#define DB_APPLICATION_ID 0x4F4C4852

/* ---- the vocabulary (Table 4.1, docs/annotate.md, "Keys and values") ---- */

/* The 22 observation keys, in the vocabulary's order. */
enum db_key {
	DB_KEY_BROWS_INNER_L,
	DB_KEY_BROWS_INNER_R,
	DB_KEY_BROWS_MEDIAL_L,
	DB_KEY_BROWS_MEDIAL_R,
	DB_KEY_BROWS_OUTER_L,
	DB_KEY_BROWS_OUTER_R,
	DB_KEY_LIDS_UPPER_L,
	DB_KEY_LIDS_UPPER_R,
	DB_KEY_LIDS_LOWER_L,
	DB_KEY_LIDS_LOWER_R,
	DB_KEY_BLINK_RATE,
	DB_KEY_EYES_MOISTURE,
	DB_KEY_EYES_PUPIL,
	DB_KEY_EYES_MAGNITUDE,
	DB_KEY_EYES_DIRECTION,
	DB_KEY_EYES_FREQUENCY,
	DB_KEY_HEAD_PITCH,
	DB_KEY_HEAD_YAW,
	DB_KEY_HEAD_ROLL,
};
#define DB_KEY_COUNT 19

/*
 * A key of the vocabulary: its dotted name ("brows.inner.l"), the column
 * that stores it ("brows_inner_l"), and its values, the first neutral.
 */
struct db_key_info {
	const char *name;
	const char *column;
	const char *const *values;
	int value_count;
};

/* The key's description; key < DB_KEY_COUNT. */
const struct db_key_info *db_key_info(enum db_key key);

/* Finds a key by dotted name (exact, lower case); false if none. */
bool db_key_from_name(const char *name, enum db_key *key);

/* Finds a value of key by name or by another name of it (case-insensitive;
 * "" is the neutral value, index 0); false if none. */
bool db_key_value_from_name(enum db_key key, const char *name, int *value);

/* The value another name of one of key's values stands for (the
 * Portuguese "interlocutor" for eyes.direction's "partner"), compared
 * case-insensitively over name's first length bytes; NULL when the name
 * is no such alias. The string is static. */
const char *db_key_value_alias(enum db_key key, const char *name, size_t length);

/* Roles of a character in the dialogue; the first is neutral. */
extern const char *const db_roles[];
#define DB_ROLE_COUNT 4

/* Film styles (the thesis' three film "languages" and other). */
extern const char *const db_film_styles[];
#define DB_FILM_STYLE_COUNT 5

/* ---- opening ---- */

/*
 * Opens the database at path. With create, a missing file is created and
 * the schema applied (db init); without, a missing file is an error naming
 * path and suggesting `olhar db init`. A database whose schema is older
 * than this olhar's is upgraded, all its missing migrations in one
 * transaction, even when read_only is asked (through a connection of its
 * own); a file that cannot be written is read as it is when every missing
 * migration is read-compatible (schema/schema.h), else refused (OLHAR_IO).
 * read_only opens without writing. The caller owns *db and closes it with
 * db_close.
 */
int db_open(const char *path, bool create, bool read_only, struct db **db,
	    struct olhar_error *err);
void db_close(struct db *db);

/* How db_open_with opens a database. */
struct db_open_options {
	bool create;          /* as db_open's */
	bool read_only;       /* as db_open's */
	/*
	 * The upgrade that makes names unique under folding (docs/schema.md)
	 * refuses a database holding film titles, character names of a film
	 * or annotator names that differ only in case or accents; with
	 * merge_names it merges each group into its first-added name
	 * instead, moving the observations (each move kept in the history).
	 */
	bool merge_names;
	/* Told, one line each, what an upgrade merged; may be NULL. */
	void (*notice)(const char *message, void *data);
	void *notice_data;
	/* An older database that cannot be upgraded here is read as it is
	 * even when a migration it lacks is not read-compatible: db check
	 * reads a database at its own version. */
	bool read_any_version;
};

/* db_open with every option. */
int db_open_with(const char *path, const struct db_open_options *options,
		 struct db **db, struct olhar_error *err);

/* The underlying connection, for the module's own tests and benches. */
struct sqlite3 *db_handle(struct db *db);

/* The schema version (user_version) of an open database. */
int db_schema_version(struct db *db);

/* What opening the database did that its user should hear of, in one
 * line ("PATH: upgraded the database from schema version 1 to 2"), or
 * NULL; owned by db. */
const char *db_notice(const struct db *db);

/* A fresh uuid into out[37]: version 7 (RFC 9562), time-ordered, so
 * that new observations' uuids ascend; those already stored, version 4,
 * never change. */
void db_uuid_new(struct db *db, char out[37]);

/* BEGIN IMMEDIATE / COMMIT / ROLLBACK. */
int db_begin(struct db *db, struct olhar_error *err);
int db_commit(struct db *db, struct olhar_error *err);
void db_rollback(struct db *db);

/* BEGIN (deferred), for reading only: every read until db_read_end sees
 * the same commit, whatever other connections write meanwhile (agreement
 * reads the database more than once). */
int db_read_begin(struct db *db, struct olhar_error *err);
void db_read_end(struct db *db);

/*
 * The transaction of a bulk insert (annotate import): db_begin, then the
 * two INSERT reference triggers (of scene and observation) are set aside
 * for its length, since this connection's foreign keys check every row
 * they would; db_bulk_commit puts them back, from their own stored text,
 * before COMMIT. No other connection can see them gone: a writer waits for
 * the transaction, a reader sees the last commit. A rollback, a failed
 * commit or a process killed mid-way leaves them as they were. The
 * triggers stay whole for connections with foreign keys off (the sqlite3
 * shell). db_rollback ends a bulk transaction too.
 */
int db_bulk_begin(struct db *db, struct olhar_error *err);
int db_bulk_commit(struct db *db, struct olhar_error *err);

/* Sets *changed when a db merge brought a version of the observation of
 * uuid after since (ISO 8601 UTC, as updated_at is written): a merge keeps
 * a version's own time in updated_at, so only the merge record says when
 * it came in (db/merge.c). */
int db_merge_changed_since(struct db *db, const char *uuid, const char *since,
			   bool *changed, struct olhar_error *err);

/* ---- films ---- */

struct db_film {
	int64_t id;
	char *title;
	int year;            /* 0: unknown */
	char *studio;        /* NULL: unknown */
	char *style;         /* one of db_film_styles */
	double fps;
	bool deleted;        /* removed with film rm */
	int64_t merged_into; /* the film it was merged into; 0: none */
	/* The film's media file, a path or URL; NULL: unknown. db_film_add
	 * stores it; lookups leave it NULL (db_film_media reads it). */
	char *media;
};
void db_film_free(struct db_film *film);

/* Adds a film; style NULL means "other", fps 0 means 24. Fails (INVALID)
 * when a film in use has the title (in any case, without accents: the
 * message names it) or style is unknown (with a suggestion). */
int db_film_add(struct db *db, const struct db_film *film, int64_t *id,
		struct olhar_error *err);

/* The media file of film id into *media (a new string the caller frees),
 * or NULL when none is known, as in a database older than the media
 * column (schema/006_film_media.sql), which olhar reads as it is. */
int db_film_media(struct db *db, int64_t id, char **media,
		  struct olhar_error *err);

/* How many named characters film_id has (db/film_characters.c), and
 * whether it has one named like name (in any case, without accents; a
 * name merged into another character names that one). */
int db_film_character_count(struct db *db, int64_t film_id, int64_t *count,
			    struct olhar_error *err);
int db_film_character_known(struct db *db, int64_t film_id, const char *name,
			    bool *known, struct olhar_error *err);

/* Looks a film in use up by title, in any case and without accents.
 * Fails (INVALID) naming the title, with a suggestion, when there is
 * none. */
int db_film_find(struct db *db, const char *title, struct db_film *film,
		 struct olhar_error *err);

/* Reads film id, removed or merged ones too. INVALID when there is
 * none. */
int db_film_get(struct db *db, int64_t id, struct db_film *film,
		struct olhar_error *err);

/* Calls visit for each film in use, ordered by title; stops when visit
 * returns non-zero and returns that. */
int db_film_each(struct db *db,
		 int (*visit)(const struct db_film *film, void *data),
		 void *data, struct olhar_error *err);

/* What db_film_edit changes; what is not set stays. */
struct db_film_change {
	const char *title;      /* NULL: unchanged */
	bool set_year;
	int year;               /* 0: unknown */
	bool set_studio;
	const char *studio;     /* NULL or "": unknown */
	const char *style;      /* NULL: unchanged */
	double fps;             /* 0: unchanged */
	bool set_media;
	const char *media;      /* NULL or "": not known */
};

/* Changes film id (in use) as change says, with the checks of add; the
 * version before is kept in the film's history. *changed is false (and
 * nothing is written) when the values are already those. */
int db_film_edit(struct db *db, int64_t id, const struct db_film_change *change,
		 bool *changed, struct olhar_error *err);

/* Removes film id: it leaves lists and lookups (its title may be used
 * again), its last version kept in the history. Refused (INVALID) while
 * any observation, live or deleted, is of it. */
int db_film_remove(struct db *db, int64_t id, struct olhar_error *err);

/* Calls visit for each earlier version of film id, oldest first, with
 * its media file (NULL when not known, as in a database older than
 * schema/006_film_media.sql); change is "update", "delete" or "merge" and
 * at its time. */
int db_film_history(struct db *db, int64_t id,
		    int (*visit)(const struct db_film *version,
				 const char *change, const char *at, void *data),
		    void *data, struct olhar_error *err);

/*
 * Adds alias as another title of the film title names (title may itself
 * be an alias): lookups of films (imports, --film, FILM operands) find
 * the film by it, in any case and without accents. The film is copied
 * into *film (the caller frees it). INVALID for an empty alias, one that
 * already names a film or an alias; IO for a database older than
 * aliases that is read as it is.
 */
int db_film_alias_add(struct db *db, const char *alias, const char *title,
		      struct db_film *film, struct olhar_error *err);

/* Calls visit for each alias of film_id (0: of every film in use),
 * ordered by film and alias. */
int db_film_alias_each(struct db *db, int64_t film_id,
		       int (*visit)(const char *alias, const struct db_film *film,
				    void *data),
		       void *data, struct olhar_error *err);

/* What db_film_merge did. */
struct db_film_merge_result {
	char from[256], into[256];  /* the titles */
	int64_t into_id;
	int64_t observations;       /* moved (live and deleted) */
	int64_t characters_added;   /* characters into did not have */
	bool retimed;
};

/*
 * Merges film from into film into, in one transaction: every
 * observation of from moves to the scene of into with the same character
 * (by name, in any case and without accents; made when into has none)
 * and times, each move kept in the observation's history; from's
 * characters and aliases become into's, from is marked merged (kept in
 * its history) and its title becomes an alias of into. When their fps
 * differ it is refused (INVALID) unless retime, which keeps each time's
 * frame: ms x from's fps / into's fps, to the nearest millisecond.
 */
int db_film_merge(struct db *db, int64_t from, int64_t into, bool retime,
		  struct db_film_merge_result *result, struct olhar_error *err);

/* ---- characters ---- */

/* A character in use and what was logged of it. */
struct db_character {
	int64_t id, film_id;
	char *film, *name;         /* the film's title; "" for "not given" */
	int64_t observations;      /* live */
	int64_t scenes, annotators; /* distinct, of the live observations */
};

/* Calls visit for each character in use of film_id (0: of every film in
 * use), by film and folded name; a character valid during the call. */
int db_character_each(struct db *db, int64_t film_id,
		      int (*visit)(const struct db_character *character,
				   void *data),
		      void *data, struct olhar_error *err);

/* Finds a character in use named name (matched as lookups match) of
 * film_id (0: of any film). Fails (INVALID) with "unknown character 'X';
 * did you mean 'Y'?" otherwise. */
int db_character_find(struct db *db, int64_t film_id, const char *name,
		      int64_t *id, struct olhar_error *err);

/* What db_character_rename did. */
struct db_character_change {
	int64_t id;                 /* the character renamed, or merged into */
	char film[256], from[256], into[256];
	bool merged, unchanged;
	int64_t moved;              /* observations moved by a merge */
};

/*
 * Renames character old of film_id (0: of the one film that has a
 * character so named; several is INVALID, asking for the film) to
 * new_name; a new name that folds to another character of the film is
 * refused, pointing to merge. With merge, new_name is that other
 * character: every observation of old moves to its scene with the same
 * times, each move kept in the observation's history, and old is marked
 * merged into it. One transaction.
 */
int db_character_rename(struct db *db, int64_t film_id, const char *old,
			const char *new_name, bool merge,
			struct db_character_change *result,
			struct olhar_error *err);

/* ---- annotators ---- */

/* An annotator in use and what they logged. */
struct db_annotator {
	int64_t id;
	char *name;                /* "" for observations without one */
	int64_t observations;      /* live */
	int64_t deleted;
	int64_t scenes, films;     /* distinct, of the live observations */
};

/* Calls visit for each annotator in use, by folded name; the annotator
 * "" only when it has observations. */
int db_annotator_each(struct db *db,
		      int (*visit)(const struct db_annotator *annotator,
				   void *data),
		      void *data, struct olhar_error *err);

/* Finds the annotator in use whose name folds as name does. Fails
 * (INVALID) with "unknown annotator 'X'; did you mean 'Y'?" otherwise. */
int db_annotator_find(struct db *db, const char *name, int64_t *id,
		      struct olhar_error *err);

/* The name annotator id had at time `at` (ISO 8601 UTC, as the
 * histories write it): the name before the first rename or merge after
 * it, else the current one; a new string in *name. */
int db_annotator_name_at(struct db *db, int64_t id, const char *at, char **name,
			 struct olhar_error *err);

/* What db_annotator_rename did. */
struct db_annotator_rename_result {
	int64_t id;                /* the annotator renamed, or merged into */
	bool merged;               /* new named another annotator */
	bool unchanged;            /* new is old exactly */
	int64_t moved;             /* observations moved by a merge */
	char into[256];            /* the name now (as stored) */
};

/*
 * Renames annotator old (matched as lookups match) to new. When new folds
 * to another annotator's name, that is a merge: refused (INVALID, naming
 * it and its observations) unless merge, and then every observation of
 * old moves to it (each move kept in the observation's history) and old
 * is marked merged into it. Renames and merges are kept in the
 * annotator's history.
 */
int db_annotator_rename(struct db *db, const char *old, const char *new_name,
			bool merge, struct db_annotator_rename_result *result,
			struct olhar_error *err);

/* ---- affective states ---- */

struct db_emotion {
	int64_t id;
	char *name;
	char *group;        /* OCC group, "basic", "observed" or "neutral" */
	char *valence;      /* "positive", "negative" or "neutral" */
	bool seeded;
};
void db_emotion_free(struct db_emotion *emotion);

/*
 * Resolves a name or alias, case- and accent-insensitively, to the
 * canonical emotion name (a new string the caller frees). Fails (INVALID)
 * with "unknown emotion 'X'; did you mean 'Y'?" otherwise.
 */
int db_emotion_resolve(struct db *db, const char *name, char **canonical,
		       struct olhar_error *err);

/* Adds an affective state, its name made canonical (lower case, no
 * accents, '-' between words); *stored, when stored is not NULL, is that
 * name (a new string the caller frees; NULL on failure). */
int db_emotion_add(struct db *db, const char *name, const char *group,
		   const char *valence, char **stored, struct olhar_error *err);
int db_emotion_alias(struct db *db, const char *alias, const char *name,
		     struct olhar_error *err);

/* Calls visit for each emotion by name, with its aliases joined by ", "
 * (NULL when none). */
int db_emotion_each(struct db *db,
		    int (*visit)(const struct db_emotion *emotion,
				 const char *aliases, void *data),
		    void *data, struct olhar_error *err);

/* ---- observations ---- */

/*
 * One observation, as stored. Text fields are owned by the struct (free
 * with db_observation_free), except in the observations
 * db_observation_each and db_observation_history hand to their visitors,
 * whose texts are SQLite's own, valid during the call and never freed;
 * values[k] indexes db_key_info(k)->values.
 */
struct db_observation {
	int64_t id;
	char uuid[37];
	char *film;
	char *character;    /* "" when not given */
	int64_t start_ms, end_ms;
	double film_fps;
	int film_year;      /* 0: unknown */
	char *film_studio;  /* "" when unknown */
	char *film_style;
	char *annotator;    /* "" when not given */
	char *emotion;      /* canonical name */
	int role;           /* index into db_roles */
	bool has_intensity;
	double intensity;   /* [0, 1] when has_intensity */
	int values[DB_KEY_COUNT];
	char *notes;        /* "" when none */
	char *created_at, *updated_at; /* ISO 8601 UTC */
	bool deleted;
	/* The ids of the rows it refers to, when read from the database (0
	 * otherwise; insert and update ignore them): equal ids, equal names. */
	int64_t scene_id, film_id, character_id, annotator_id, emotion_id;
};
void db_observation_free(struct db_observation *observation);

/*
 * Inserts an observation (id, times and deleted are ignored; an empty uuid
 * makes a new one, written back). The film must exist unless create_film;
 * the emotion is resolved through aliases; character, annotator and scene
 * are created when new. Runs inside the caller's transaction when one is
 * open, else in its own.
 */
int db_observation_insert(struct db *db, struct db_observation *observation,
			  bool create_film, struct olhar_error *err);

/*
 * db_observation_insert that first looks for a live observation identical
 * to it in every field a user gives (scene, annotator, emotion, role,
 * intensity, the 19 keys, notes; the uuid aside): when there is one,
 * nothing is inserted, *same_as is its id and the result is OLHAR_INVALID
 * with "the same observation is already in the database (id N)". Without
 * one, *same_as is 0 and the observation is inserted.
 */
int db_observation_insert_new(struct db *db, struct db_observation *observation,
			      bool create_film, int64_t *same_as,
			      struct olhar_error *err);

/* The id of the observation with uuid into *id, 0 when there is none
 * (db/observation_uuid.c). */
int db_observation_id_by_uuid(struct db *db, const char *uuid, int64_t *id,
			      struct olhar_error *err);

/* Reads observation id (deleted ones too). INVALID when there is none. */
int db_observation_get(struct db *db, int64_t id,
		       struct db_observation *observation,
		       struct olhar_error *err);

/* Replaces the stored fields of observation->id (the history keeps the old
 * row); the same rules as insert. When its names resolve to the rows the
 * observation already refers to (a character or annotator written in
 * another case, an alias of its emotion, a name merged into its own) and
 * every value is the stored one, nothing is written, no version is added
 * to the history and *changed is false; else *changed is true. */
int db_observation_update(struct db *db,
			  const struct db_observation *observation,
			  bool *changed, struct olhar_error *err);

/* Soft-deletes or restores an observation (kept in the history). */
int db_observation_set_deleted(struct db *db, int64_t id, bool deleted,
			       struct olhar_error *err);

/* What db_observation_each visits. NULL fields do not filter. */
struct db_observation_filter {
	const char *film;
	const char *emotion;      /* canonical */
	const char *annotator;    /* matched as lookups match */
	const char *character;    /* matched as lookups match */
	bool include_deleted;
	bool in_id_order;         /* order by id only: the fastest scan */
	bool in_scene_order;      /* order by the scene's film, character,
	                             start and end (their row ids), then id:
	                             a span's observations together */
};

/* The SELECT db_observation_each runs for filter (by_film, by_emotion:
 * whether the film and state it names were found, bound as ?1 and ?2;
 * the annotator and character folded as ?3 and ?4): the observation
 * columns of a struct db_observation, in their order. A new string the
 * caller frees; bench_compile scans with it. */
char *db_observation_sql(const struct db_observation_filter *filter,
			 bool by_film, bool by_emotion);

/* Calls visit for each matching observation, ordered by film, start,
 * character and id (or by id alone, with in_id_order, or by scene, with
 * in_scene_order). The observation
 * passed is valid during the call only. */
int db_observation_each(struct db *db,
			const struct db_observation_filter *filter,
			int (*visit)(const struct db_observation *observation,
				     void *data),
			void *data, struct olhar_error *err);

/* Calls visit for each earlier version of observation id, oldest first;
 * `change` is "insert", "update", "delete" or "restore" and `at` its time. */
int db_observation_history(struct db *db, int64_t id,
			   int (*visit)(const struct db_observation *version,
					const char *change, const char *at,
					void *data),
			   void *data, struct olhar_error *err);

/* ---- expressions and behaviour parameter sets ---- */

enum db_expression_source { DB_SOURCE_AUTHORED, DB_SOURCE_COMPILED };

struct db_expression {
	char *name;          /* canonical emotion name */
	enum db_expression_source source;
	char *gdl;           /* the GDL text */
	char *updated_at;
	char *statistics;    /* compiled: JSON of what it came from; else NULL */
};
void db_expression_free(struct db_expression *expression);

/* Stores (inserts or replaces) the expression of (name, source). */
int db_expression_put(struct db *db, const struct db_expression *expression,
		      struct olhar_error *err);

/* Reads the expression of name from source; *found says whether it
 * exists. */
int db_expression_get(struct db *db, const char *name,
		      enum db_expression_source source,
		      struct db_expression *expression, bool *found,
		      struct olhar_error *err);

/* Calls visit for each expression, by name then source. */
int db_expression_each(struct db *db,
		       int (*visit)(const struct db_expression *expression,
				    void *data),
		       void *data, struct olhar_error *err);

/*
 * A compiled behaviour parameter set (docs/compile.md, "The parameter set"): the eye behaviour
 * chosen for an emotion, as a GDL tuple's text, and the estimates behind
 * the `observed` behaviour. directions follow enum gdl_direction's order
 * (left, up-left, up, up-right, right, down-right, down, down-left).
 */
struct db_behaviour_params {
	char *emotion;          /* canonical name */
	char *behaviour;        /* e.g. {"distress", 0.83} */
	double directions[8];
	double magnitude_scale, interval_scale, mutual;
	int64_t observations;   /* live observations behind it */
	int64_t direction_observations; /* of them, naming a direction */
	double support;         /* the share the chosen rule held at */
};
void db_behaviour_params_free(struct db_behaviour_params *params);
int db_behaviour_params_put(struct db *db,
			    const struct db_behaviour_params *params,
			    struct olhar_error *err);

/* Deletes every compiled expression and parameter set (inside the
 * caller's transaction). */
int db_compiled_clear(struct db *db, struct olhar_error *err);

/* ---- the compile journal ---- */

/*
 * One file a `compile --out-dir` run writes (schema/002_compile_journal.sql,
 * docs/compile.md): the run, the folder, the file and its temporary (all
 * absolute), and how far the run got: STAGED before its compiled rows were
 * committed, COMMITTED in the transaction that committed them.
 */
enum db_journal_phase { DB_JOURNAL_STAGED, DB_JOURNAL_COMMITTED };
struct db_journal_entry {
	char *run;
	char *directory;
	char *file;
	char *temporary;
	enum db_journal_phase phase;
};
void db_journal_entry_free(struct db_journal_entry *entry);

/* Records one file (inside the caller's transaction). */
int db_journal_add(struct db *db, const struct db_journal_entry *entry,
		   struct olhar_error *err);
/* Marks every file of run committed (inside the caller's transaction). */
int db_journal_commit_run(struct db *db, const char *run, struct olhar_error *err);
/* Deletes run's rows (in a transaction of its own, or the caller's). */
int db_journal_remove_run(struct db *db, const char *run, struct olhar_error *err);
/* The number of rows: 0 when no compile run was stopped part-way. */
int db_journal_count(struct db *db, int64_t *count, struct olhar_error *err);
/* Visits every row, ordered by run; visit's non-zero status stops the walk
 * and is returned. The entry is freed after the visit. */
int db_journal_each(struct db *db,
		    int (*visit)(const struct db_journal_entry *entry, void *data),
		    void *data, struct olhar_error *err);

/*
 * Checks that a row names only what a compile run could have written
 * (docs/compile.md, "Crash safety"): a real, absolute folder; a NAME.gdl
 * in it, or one a symbolic link in it leads to; a temporary named
 * NAME.gdl.tmp-XXXXXXXX (eight hex digits) beside that file, which, if it
 * is there, is a regular file of this user. OLHAR_INVALID with err saying
 * what the row names otherwise. A database from elsewhere is not trusted
 * to say which files recovery may rename or remove.
 */
int db_journal_entry_check(const struct db_journal_entry *entry,
			   struct olhar_error *err);

/* ---- maintenance ---- */

/* Counts for `db stats`. */
struct db_stats {
	int64_t films, scenes, observations, deleted_observations;
	int64_t annotators, characters, emotions_covered, expressions;
};
int db_stats(struct db *db, struct db_stats *stats, struct olhar_error *err);

/*
 * Runs integrity_check, foreign_key_check and olhar's own consistency
 * checks. Each problem found is passed to report; returns OLHAR_OK when
 * healthy, OLHAR_INVALID when any problem was found.
 */
int db_check(struct db *db, void (*report)(const char *problem, void *data),
	     void *data, struct olhar_error *err);

/*
 * Opens the database at path read-only for db_check. A file that is there
 * but is no olhar database (SQLite cannot read it, another program's, no
 * schema) is itself a failed check: reported as one problem, returning
 * OLHAR_INVALID. A missing or unreadable file is OLHAR_IO, as db_open.
 */
int db_open_for_check(const char *path, void (*report)(const char *problem, void *data),
		      void *data, struct db **db, struct olhar_error *err);

/* Online backup to path (written atomically), safe while others write. */
int db_backup(struct db *db, const char *path, struct olhar_error *err);

/* ---- perception studies (schema/004_study.sql, study/) ---- */

/* A study as recorded by `olhar study make`; strings owned. */
struct db_study {
	int64_t id;
	char *name, *fingerprint, *source, *plan;
	int sessions;
	int64_t imported;           /* sessions imported */
};
void db_study_free(struct db_study *study);

/* The study called name, or with name NULL the only one (a usage error
 * naming them when there are several). *found false: none (a database
 * without the study tables has none). */
int db_study_get(struct db *db, const char *name, struct db_study *study,
		 bool *found, struct olhar_error *err);

/* Appends the names of the studies, comma-separated, each as a terminal
 * should show it (strbuf_append_printable). */
int db_study_names(struct db *db, struct strbuf *names, struct olhar_error *err);

/* Records the study (its name, fingerprint, source, plan, sessions), in
 * its own transaction: a study of that name and fingerprint is kept as it
 * is (*registered false); another version replaces it unless answers of
 * it were imported (OLHAR_INVALID). */
int db_study_put(struct db *db, const struct db_study *study, bool *registered,
		 struct olhar_error *err);

/* One imported session; strings are the caller's. */
struct db_study_session {
	int64_t study;
	int session;
	const char *participant, *started_at, *finished_at, *checksum, *file;
};

/* Whether session `session` of study is imported, and if so from which
 * file and when (*file, *imported_at: new strings the caller frees). */
int db_study_session_find(struct db *db, int64_t study, int session,
			  char **file, char **imported_at, bool *found,
			  struct olhar_error *err);

/* Stores a session inside the caller's transaction; *id its row. A
 * session of the study stored already is OLHAR_INVALID ("session:
 * session N is imported already ..."), never SQLite's own message. */
int db_study_session_add(struct db *db, const struct db_study_session *session,
			 int64_t *id, struct olhar_error *err);

/* One answer (schema/004_study.sql says what each column holds): trial
 * and repetition 0 and strings NULL where they do not apply, value NAN
 * when it is no rating, response_ms the response time
 * (schema/010_response_times.sql), -1 when not known. session and
 * participant are set by db_study_response_each. */
struct db_study_response {
	int session;
	char *participant;
	int trial, repetition;
	char *scene, *question, *condition, *label, *answer;
	double value;
	int64_t response_ms;
};

/* Stores an answer of session (its row id) inside the caller's
 * transaction. */
int db_study_response_add(struct db *db, int64_t session,
			  const struct db_study_response *response,
			  struct olhar_error *err);

/* Visits every answer of the study, session by session in the order
 * stored; the strings are valid during the visit only. A database read
 * as it is without the response times gives -1 for each. */
int db_study_response_each(struct db *db, int64_t study,
			   int (*visit)(const struct db_study_response *response,
					void *data),
			   void *data, struct olhar_error *err);

/* ---- merging another copy (db/merge.c, docs/annotate.md "Working apart") ---- */

/*
 * One difference between the database and another copy of it, as db_diff
 * and db_merge report them. kind is "observation", "film", "character",
 * "annotator", "emotion", "alias", "expression", "study" or "session";
 * key names the row (an observation's uuid, a film's title, "NAME" of a
 * state, "STUDY/N" of a session): --resolve takes it. side is "ours"
 * (only this database changed it since the last common version),
 * "theirs" (only the other did) or "both". change is "added", "edited",
 * "deleted", "restored", "conflict" (both changed one field: ours and
 * theirs hold both values, who changed them and when) or "differs" (a
 * name that matches rows that cannot be one: reported, kept as ours).
 * fields lists the fields changed, comma-separated ("" when none).
 * Strings are valid during the visit only; any may be "".
 */
struct db_merge_item {
	const char *kind, *key, *side, *change, *fields;
	const char *ours, *theirs;
	const char *resolution;  /* a conflict's: "ours", "theirs" or "" */
};

/* How db_merge settles a conflict when --resolve names none. */
enum db_merge_prefer {
	DB_MERGE_PREFER_NONE,    /* refuse the merge */
	DB_MERGE_PREFER_OURS,
	DB_MERGE_PREFER_THEIRS,
	DB_MERGE_PREFER_NEWER,   /* the side whose version is later */
};

/* One --resolve KEY=ours|theirs. */
struct db_merge_resolution {
	const char *key;
	bool theirs;
};

struct db_merge_options {
	enum db_merge_prefer prefer;
	const struct db_merge_resolution *resolutions;
	size_t resolution_count;
	bool dry_run;            /* do everything, then roll it back */
	/* Told each difference brought in (and each conflict, resolved or
	 * not); may be NULL. */
	void (*visit)(const struct db_merge_item *item, void *data);
	void *data;
	/* Checks the text of an authored expression of state before it is
	 * brought in (the database module reads no GDL): OLHAR_OK, or a
	 * status with err set, which fails the merge; NULL takes any text. */
	int (*check_expression)(const char *state, const char *gdl,
				struct olhar_error *err);
};

/* What db_merge did (or, dry, would do). */
struct db_merge_result {
	int64_t added, updated, deleted, restored;  /* observations */
	int64_t other_rows;      /* films, characters, ... added or changed */
	int64_t conflicts, unresolved;
	int64_t stale;           /* compiled expressions now stale */
};

/*
 * Lists, through visit, every difference between db and the olhar
 * database at other_path, by uuid for observations and by name (folded,
 * through aliases) for the rest: each side's changes since the last
 * version both hold (found from the history) and the conflicts. Reads
 * only; other_path is opened read-only and never changed. Refuses
 * (OLHAR_IO) a file that is not an olhar database, one of a newer schema
 * and db's own file.
 */
int db_diff(struct db *db, const char *other_path,
	    void (*visit)(const struct db_merge_item *item, void *data),
	    void *data, struct olhar_error *err);

/*
 * Brings the other database's work into db, in one transaction: rows only
 * it has are added with their uuids and history; a row changed on one
 * side takes that side's version; changes of both sides to different
 * fields both apply; a field both changed is a conflict, settled by
 * options' resolutions or prefer, else the merge is refused
 * (OLHAR_INVALID, nothing changed) after every conflict was visited.
 * The merge is recorded (db_merge, db_merge_change) with the other's path
 * and application id; compiled expressions are not merged and become
 * stale. The same refusals as db_diff.
 */
int db_merge(struct db *db, const char *other_path,
	     const struct db_merge_options *options,
	     struct db_merge_result *result, struct olhar_error *err);

/* The compiled expressions older than the last merge that brought
 * observations: the next compile redoes them. */
int db_compiled_stale(struct db *db, int64_t *count, struct olhar_error *err);

/* Whether history row `history` of an observation was written by a merge,
 * and then that merge's source and application id into source (a new
 * string the caller frees; NULL when not). */
int db_merge_of_history(struct db *db, int64_t history, char **source,
			struct olhar_error *err);

#endif
