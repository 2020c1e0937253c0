/*
 * Observations: inserting (with the film, character, annotator and scene
 * they belong to), reading, editing, soft-deleting and restoring, listing,
 * and reading their history. The schema's triggers write the history.
 */
#include <stdlib.h>
#include <string.h>

#include "db/internal.h"

/*
 * The columns every observation query selects, in the order
 * observation_from_row reads them. `o` is the observation table or its
 * history, which share these columns.
 */
#define OBSERVATION_COLUMNS                                                    \
	"o.id, o.uuid, f.title, c.name, s.start_ms, s.end_ms, f.fps, a.name, "     \
	"e.name, o.role, o.intensity, o.brows_inner_l, o.brows_inner_r, "          \
	"o.brows_medial_l, o.brows_medial_r, o.brows_outer_l, o.brows_outer_r, "   \
	"o.lids_upper_l, o.lids_upper_r, o.lids_lower_l, o.lids_lower_r, "         \
	"o.blink_rate, o.eyes_moisture, o.eyes_pupil, o.eyes_magnitude, "          \
	"o.eyes_direction, o.eyes_frequency, o.head_pitch, o.head_yaw, "           \
	"o.head_roll, o.notes, o.created_at, o.updated_at, o.deleted, "           \
	OBSERVATION_ROW_IDS
/* The ids of the rows an observation (or a version of it) refers to, and
 * its film's details. */
#define OBSERVATION_ROW_IDS                                                    \
	"o.scene_id, s.film_id, s.character_id, o.annotator_id, o.emotion_id, "   \
	"f.year, f.studio, f.style"
#define OBSERVATION_JOINS                                                      \
	" JOIN scene s ON s.id = o.scene_id JOIN film f ON f.id = s.film_id "      \
	"JOIN character c ON c.id = s.character_id "                              \
	"JOIN annotator a ON a.id = o.annotator_id "                              \
	"JOIN emotion e ON e.id = o.emotion_id "
/* In scene order: the scene table first (CROSS JOIN keeps it outer), so
 * that SQLite walks its UNIQUE (film_id, character_id, start_ms, end_ms)
 * index and each scene's observations through observation_by_scene, with
 * no sort (EXPLAIN QUERY PLAN: SCAN s USING COVERING INDEX
 * sqlite_autoindex_scene_1, SEARCH o USING INDEX observation_by_scene). */
#define OBSERVATION_SCENE_JOINS                                                \
	" FROM scene s CROSS JOIN observation o ON o.scene_id = s.id "            \
	"JOIN film f ON f.id = s.film_id "                                        \
	"JOIN character c ON c.id = s.character_id "                              \
	"JOIN annotator a ON a.id = o.annotator_id "                              \
	"JOIN emotion e ON e.id = o.emotion_id "
#define OBSERVATION_SCENE_ORDER                                                \
	" ORDER BY s.film_id, s.character_id, s.start_ms, s.end_ms, o.id"
#define FIRST_KEY_COLUMN 11
#define FIRST_ROW_ID_COLUMN (FIRST_KEY_COLUMN + DB_KEY_COUNT + 4)

void db_observation_free(struct db_observation *observation)
{
	free(observation->film);
	free(observation->character);
	free(observation->annotator);
	free(observation->emotion);
	free(observation->notes);
	free(observation->film_studio);
	free(observation->film_style);
	free(observation->created_at);
	free(observation->updated_at);
	memset(observation, 0, sizeof *observation);
}

/* True when two texts are equal; vocabulary values are a few letters, so
 * comparing them here costs less than a call to strcmp. */
static bool same_text(const char *a, const char *b)
{
	while (*a != '\0' && *a == *b) {
		a++;
		b++;
	}
	return *a == *b;
}

/* Fills table with values, placing each by its first two letters. */
static void value_table_build(struct db_value_table *table,
			      const char *const *values, int count)
{
	memset(table, 0, sizeof *table);
	table->values = values;
	table->count = count;
	for (int i = 0; i < count; i++) {
		int slot = (values[i][0] & 31) * 32 + (values[i][1] & 31);
		table->by_letters[slot] = table->by_letters[slot] ? -1
								  : (signed char)(i + 1);
	}
}

void db_value_tables_init(struct db *db)
{
	for (int k = 0; k < DB_KEY_COUNT; k++) {
		const struct db_key_info *key = db_key_info((enum db_key)k);
		value_table_build(&db->key_values[k], key->values, key->value_count);
	}
	value_table_build(&db->role_values, db_roles, DB_ROLE_COUNT);
}

/*
 * Index of column's text among table's values. The schema lets no other
 * text in (and db check verifies it), so where only one value starts with
 * the text's first two letters they decide; where several do (eyes.
 * direction's up and down ones) the text is compared whole. A text that is
 * none of the values, in a damaged database, reads as the value its first
 * two letters name, or as the neutral one.
 */
static int value_index(const struct db_value_table *table, sqlite3_stmt *row,
		       int column)
{
	const char *text = (const char *)sqlite3_column_text(row, column);
	if (text == NULL || text[0] == '\0')
		return 0;
	int candidate = table->by_letters[(text[0] & 31) * 32 + (text[1] & 31)] - 1;
	if (candidate >= 0)
		return candidate;
	/* Several values start so (eyes.direction's up and down ones). */
	for (int i = 0; i < table->count; i++)
		if (same_text(table->values[i], text))
			return i;
	return 0;
}

/* Column i as text ("" for NULL): SQLite's own text when borrow (valid
 * until the row is stepped past), else a copy the caller frees. */
static char *column_text(sqlite3_stmt *row, int column, bool borrow)
{
	if (!borrow)
		return db_column_strdup(row, column);
	const unsigned char *text = sqlite3_column_text(row, column);
	/* The struct's fields are not const because a copy is freed through
	 * them; a borrowed observation is only handed out as const. */
	return text ? (char *)text : (char *)"";
}

/* Fills observation from a row of OBSERVATION_COLUMNS, with its own copies
 * of the texts, or, with borrow, SQLite's (then it must not be freed). */
static void observation_from_row(const struct db *db, sqlite3_stmt *row,
				 struct db_observation *observation, bool borrow)
{
	memset(observation, 0, sizeof *observation);
	observation->id = sqlite3_column_int64(row, 0);
	const unsigned char *uuid = sqlite3_column_text(row, 1);
	size_t uuid_length = (size_t)sqlite3_column_bytes(row, 1);
	if (uuid && uuid_length < sizeof observation->uuid)
		memcpy(observation->uuid, uuid, uuid_length + 1);
	observation->film = column_text(row, 2, borrow);
	observation->character = column_text(row, 3, borrow);
	observation->start_ms = sqlite3_column_int64(row, 4);
	observation->end_ms = sqlite3_column_int64(row, 5);
	observation->film_fps = sqlite3_column_double(row, 6);
	observation->annotator = column_text(row, 7, borrow);
	observation->emotion = column_text(row, 8, borrow);
	observation->role = value_index(&db->role_values, row, 9);
	observation->has_intensity = sqlite3_column_type(row, 10) != SQLITE_NULL;
	observation->intensity = sqlite3_column_double(row, 10);
	for (int k = 0; k < DB_KEY_COUNT; k++)
		observation->values[k] = value_index(&db->key_values[k], row,
						     FIRST_KEY_COLUMN + k);
	int next = FIRST_KEY_COLUMN + DB_KEY_COUNT;
	observation->notes = column_text(row, next, borrow);
	observation->created_at = column_text(row, next + 1, borrow);
	observation->updated_at = column_text(row, next + 2, borrow);
	observation->deleted = sqlite3_column_int(row, next + 3) != 0;
	observation->scene_id = sqlite3_column_int64(row, FIRST_ROW_ID_COLUMN);
	observation->film_id = sqlite3_column_int64(row, FIRST_ROW_ID_COLUMN + 1);
	observation->character_id = sqlite3_column_int64(row, FIRST_ROW_ID_COLUMN + 2);
	observation->annotator_id = sqlite3_column_int64(row, FIRST_ROW_ID_COLUMN + 3);
	observation->emotion_id = sqlite3_column_int64(row, FIRST_ROW_ID_COLUMN + 4);
	observation->film_year = sqlite3_column_int(row, FIRST_ROW_ID_COLUMN + 5);
	observation->film_studio = column_text(row, FIRST_ROW_ID_COLUMN + 6, borrow);
	observation->film_style = column_text(row, FIRST_ROW_ID_COLUMN + 7, borrow);
}

/* Finds the row whose name folds as name does in a (find, insert)
 * statement pair, or creates it with name as written; owner (a
 * character's film) is the first parameter when non-zero. */
static int named_row_id(struct db *db, struct db_cache *cache,
			enum db_statement_id find, enum db_statement_id insert,
			int64_t owner, const char *name, int64_t *id,
			struct olhar_error *err)
{
	if (db_cache_find(cache, owner, name, id))
		return OLHAR_OK;
	sqlite3_stmt *statement;
	int first = owner ? 2 : 1;
	char *folded = name_fold(name);
	int status = db_statement(db, find, &statement, err);
	int result = SQLITE_DONE;
	if (status == OLHAR_OK) {
		if (owner)
			sqlite3_bind_int64(statement, 1, owner);
		db_bind_text(statement, first, folded);
		result = sqlite3_step(statement);
		if (result == SQLITE_ROW)
			*id = sqlite3_column_int64(statement, 0);
		sqlite3_reset(statement);
		if (result != SQLITE_ROW && result != SQLITE_DONE)
			status = db_fail(db, "looking a name up", err);
	}
	if (status == OLHAR_OK && result == SQLITE_DONE)
		status = db_statement(db, insert, &statement, err);
	if (status == OLHAR_OK && result == SQLITE_DONE) {
		if (owner)
			sqlite3_bind_int64(statement, 1, owner);
		db_bind_text(statement, first, name);
		db_bind_text(statement, first + 1, folded);
		result = sqlite3_step(statement);
		sqlite3_reset(statement);
		if (result != SQLITE_DONE)
			status = db_fail(db, "adding a name", err);
		else
			*id = sqlite3_last_insert_rowid(db->handle);
	}
	free(folded);
	if (status == OLHAR_OK)
		db_cache_store(cache, owner, name, *id);
	return status;
}

/* Resolves the film of an observation to its id, creating it when
 * allowed. */
static int film_id(struct db *db, const char *title, bool create_film,
		   int64_t *id, struct olhar_error *err)
{
	if (db_cache_find(&db->films, 0, title, id))
		return OLHAR_OK;
	struct db_film film;
	struct olhar_error lookup = {0};
	int status = db_film_find(db, title, &film, &lookup);
	if (status == OLHAR_OK) {
		*id = film.id;
		db_film_free(&film);
	} else if (status == OLHAR_INVALID && create_film) {
		struct db_film fresh = { .title = (char *)title };
		if (db_film_add(db, &fresh, id, err))
			return err->status;
	} else {
		*err = lookup;
		return status;
	}
	db_cache_store(&db->films, 0, title, *id);
	return OLHAR_OK;
}

/* Finds the scene of film and character over observation's times, or adds
 * it, into *id; *created says which. In a bulk transaction whose last
 * scene was new, the scene is first added unless it is there, and looked
 * for only when it was. */
static int scene_id(struct db *db, int64_t film, int64_t character,
		    const struct db_observation *observation, int64_t *id,
		    bool *created, struct olhar_error *err)
{
	*created = false;
	if (db->bulk && db->scene_insert_first) {
		if (db_scene_new(db, film, character, observation->start_ms,
				 observation->end_ms, id, err))
			return err->status;
		if (*id != 0) {
			*created = true;
			return OLHAR_OK;
		}
	}
	if (db_scene_in(db, film, character, observation->start_ms,
			observation->end_ms, id, created, err))
		return err->status;
	db->scene_insert_first = db->bulk && *created;
	return OLHAR_OK;
}

void db_last_scene_forget(struct db *db)
{
	struct db_last_scene *last = &db->last_scene;
	for (int i = 0; i < last->member_count; i++)
		free(last->members[i].notes);
	memset(last, 0, sizeof *last);
}

/* Keeps observation, just inserted with ids, among the known observations
 * of the last scene when that scene's every observation is known. */
static void last_scene_note(struct db *db, int64_t annotator, int64_t emotion,
			    const struct db_observation *observation)
{
	struct db_last_scene *last = &db->last_scene;
	if (!last->all_known)
		return;
	if (last->member_count == DB_SCENE_MEMBERS) {
		last->all_known = false;
		return;
	}
	struct db_scene_member *member = &last->members[last->member_count++];
	member->id = observation->id;
	member->annotator = annotator;
	member->emotion = emotion;
	member->role = observation->role;
	member->has_intensity = observation->has_intensity;
	member->intensity = observation->intensity;
	memcpy(member->values, observation->values, sizeof member->values);
	member->notes = xstrdup(observation->notes ? observation->notes : "");
}

/* Whether role, intensity (none when !has_intensity), the keys' values
 * and notes are observation's (intensity compared as SQL's IS does; no
 * notes are empty notes, as bind_values stores them). */
static bool values_equal(int role, bool has_intensity, double intensity,
			 const int values[DB_KEY_COUNT], const char *notes,
			 const struct db_observation *observation)
{
	return role == observation->role &&
	       has_intensity == observation->has_intensity &&
	       (!has_intensity || intensity == observation->intensity) &&
	       memcmp(values, observation->values,
		      DB_KEY_COUNT * sizeof values[0]) == 0 &&
	       strcmp(notes, observation->notes ? observation->notes : "") == 0;
}

/* Whether member holds the values of observation (as the database's
 * same-observation query compares them). */
static bool member_same(const struct db_scene_member *member, int64_t annotator,
			int64_t emotion, const struct db_observation *observation)
{
	return member->annotator == annotator && member->emotion == emotion &&
	       values_equal(member->role, member->has_intensity, member->intensity,
			    member->values, member->notes, observation);
}

/* The ids an observation's names resolve to. */
struct resolved {
	int64_t scene, annotator, emotion;
};

/* Checks an observation's values and resolves its names, creating the
 * character, annotator and scene when new. */
static int observation_resolve(struct db *db,
			       const struct db_observation *observation,
			       bool create_film, struct resolved *ids,
			       struct olhar_error *err)
{
	if (observation->film == NULL || observation->film[0] == '\0')
		return error_set(err, OLHAR_INVALID, "film: is required");
	if (observation->emotion == NULL || observation->emotion[0] == '\0')
		return error_set(err, OLHAR_INVALID, "emotion: is required");
	if (observation->start_ms < 0 || observation->end_ms < observation->start_ms)
		return error_set(err, OLHAR_INVALID,
				 "end: must not be before start");
	if (observation->role < 0 || observation->role >= DB_ROLE_COUNT)
		return error_set(err, OLHAR_INVALID, "role: out of the vocabulary");
	if (observation->has_intensity &&
	    !(observation->intensity >= 0 && observation->intensity <= 1))
		return error_set(err, OLHAR_INVALID,
				 "intensity: %g is out of [0, 1]",
				 observation->intensity);
	for (int k = 0; k < DB_KEY_COUNT; k++) {
		const struct db_key_info *key = db_key_info((enum db_key)k);
		if (observation->values[k] < 0 ||
		    observation->values[k] >= key->value_count)
			return error_set(err, OLHAR_INVALID,
					 "%s: out of the vocabulary", key->name);
	}
	/* Names that may be refused are resolved before anything is created,
	 * so a refused row leaves no new character or scene behind. */
	int64_t film, character;
	if (db_emotion_lookup(db, observation->emotion, &ids->emotion, NULL, err) ||
	    film_id(db, observation->film, create_film, &film, err) ||
	    named_row_id(db, &db->characters, STATEMENT_CHARACTER_FIND,
			 STATEMENT_CHARACTER_INSERT, film,
			 observation->character ? observation->character : "",
			 &character, err) ||
	    named_row_id(db, &db->annotators, STATEMENT_ANNOTATOR_FIND,
			 STATEMENT_ANNOTATOR_INSERT, 0,
			 observation->annotator ? observation->annotator : "",
			 &ids->annotator, err))
		return err->status;
	struct db_last_scene *last = &db->last_scene;
	if (last->id != 0 && last->film == film && last->character == character &&
	    last->start_ms == observation->start_ms &&
	    last->end_ms == observation->end_ms) {
		ids->scene = last->id;
		return OLHAR_OK;
	}
	bool created;
	int status = scene_id(db, film, character, observation, &ids->scene,
			      &created, err);
	if (status == OLHAR_OK) {
		db_last_scene_forget(db);
		last->film = film;
		last->character = character;
		last->start_ms = observation->start_ms;
		last->end_ms = observation->end_ms;
		last->id = ids->scene;
		last->all_known = db->bulk && created;
	}
	return status;
}


/* Binds role, intensity, the 19 keys and notes from position first on:
 * the order both the insert and the update use. */
static void bind_values(sqlite3_stmt *statement, int first,
			const struct db_observation *observation)
{
	db_bind_text(statement, first, db_roles[observation->role]);
	if (observation->has_intensity)
		sqlite3_bind_double(statement, first + 1, observation->intensity);
	else
		sqlite3_bind_null(statement, first + 1);
	for (int k = 0; k < DB_KEY_COUNT; k++) {
		const struct db_key_info *key = db_key_info((enum db_key)k);
		db_bind_text(statement, first + 2 + k,
			     key->values[observation->values[k]]);
	}
	db_bind_text(statement, first + 2 + DB_KEY_COUNT,
		     observation->notes ? observation->notes : "");
}

/* bind_values for STATEMENT_OBSERVATION_INSERT: the vocabulary's texts
 * are static strings, bound without a copy, so one that is the same as
 * the row before's is still bound (sqlite3_reset keeps bindings) and is
 * not bound again. Intensity and notes are bound each time. */
static void bind_insert_values(struct db *db, sqlite3_stmt *statement,
			       const struct db_observation *observation)
{
	const char *role = db_roles[observation->role];
	if (db->insert_bound[0] != role) {
		sqlite3_bind_text(statement, 5, role, -1, SQLITE_STATIC);
		db->insert_bound[0] = role;
	}
	if (observation->has_intensity)
		sqlite3_bind_double(statement, 6, observation->intensity);
	else
		sqlite3_bind_null(statement, 6);
	for (int k = 0; k < DB_KEY_COUNT; k++) {
		const char *value =
			db_key_info((enum db_key)k)->values[observation->values[k]];
		if (db->insert_bound[1 + k] != value) {
			sqlite3_bind_text(statement, 7 + k, value, -1, SQLITE_STATIC);
			db->insert_bound[1 + k] = value;
		}
	}
	const char *notes = observation->notes ? observation->notes : "";
	sqlite3_bind_text(statement, 7 + DB_KEY_COUNT, notes, (int)strlen(notes),
			  SQLITE_STATIC);
}

/* Makes a constraint failure on the uuid readable. */
static int insert_failed(struct db *db, const struct db_observation *observation,
			 struct olhar_error *err)
{
	int code = sqlite3_extended_errcode(db->handle);
	const char *message = sqlite3_errmsg(db->handle);
	if (code == SQLITE_CONSTRAINT_UNIQUE && strstr(message, "uuid"))
		return error_set(err, OLHAR_INVALID,
				 "uuid: an observation with uuid %s is already in "
				 "the database",
				 observation->uuid);
	if ((code & 0xFF) == SQLITE_CONSTRAINT && strstr(message, "uuid"))
		return error_set(err, OLHAR_INVALID,
				 "uuid: '%s' is not a uuid (36 characters of "
				 "lower-case hex digits and hyphens)",
				 observation->uuid);
	return db_fail(db, "adding the observation", err);
}

/* Refuses a given uuid that is malformed or already stored, before the
 * insert creates anything it would leave behind. */
static int uuid_check(struct db *db, const struct db_observation *observation,
		      struct olhar_error *err)
{
	const char *uuid = observation->uuid;
	bool shaped = strlen(uuid) == 36;
	for (int i = 0; shaped && i < 36; i++) {
		bool hyphen = i == 8 || i == 13 || i == 18 || i == 23;
		shaped = hyphen ? uuid[i] == '-'
				: (uuid[i] >= '0' && uuid[i] <= '9') ||
					  (uuid[i] >= 'a' && uuid[i] <= 'f');
	}
	char shown[QUOTED_SIZE];
	if (!shaped)
		return error_set(err, OLHAR_INVALID,
				 "uuid: %s is not a uuid (8-4-4-4-12 lower-case "
				 "hex digits)",
				 text_quoted(uuid, shown));
	sqlite3_stmt *statement;
	if (db_statement(db, STATEMENT_OBSERVATION_BY_UUID, &statement, err))
		return err->status;
	db_bind_text(statement, 1, uuid);
	int result = sqlite3_step(statement);
	sqlite3_reset(statement);
	if (result == SQLITE_ROW)
		return error_set(err, OLHAR_INVALID,
				 "uuid: an observation with uuid %s is already in "
				 "the database",
				 uuid);
	return result == SQLITE_DONE ? OLHAR_OK
				     : db_fail(db, "looking the uuid up", err);
}

/* Looks for a live observation with the ids and values of observation;
 * *same_as is its id, or 0. */
static int same_observation(struct db *db, const struct resolved *ids,
			    const struct db_observation *observation,
			    int64_t *same_as, struct olhar_error *err)
{
	*same_as = 0;
	const struct db_last_scene *last = &db->last_scene;
	if (last->all_known && last->id == ids->scene) {
		for (int i = 0; i < last->member_count; i++)
			if (member_same(&last->members[i], ids->annotator,
					ids->emotion, observation)) {
				*same_as = last->members[i].id;
				break;
			}
		return OLHAR_OK;
	}
	sqlite3_stmt *statement;
	if (db_statement(db, STATEMENT_OBSERVATION_SAME, &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, ids->scene);
	sqlite3_bind_int64(statement, 2, ids->annotator);
	sqlite3_bind_int64(statement, 3, ids->emotion);
	bind_values(statement, 4, observation);
	int result = sqlite3_step(statement);
	if (result == SQLITE_ROW)
		*same_as = sqlite3_column_int64(statement, 0);
	sqlite3_reset(statement);
	if (result != SQLITE_ROW && result != SQLITE_DONE)
		return db_fail(db, "looking for the same observation", err);
	return OLHAR_OK;
}

/* The body of db_observation_insert, inside a transaction; with same_as,
 * an observation identical to a live one is refused. */
static int observation_insert(struct db *db, struct db_observation *observation,
			      bool create_film, int64_t *same_as,
			      struct olhar_error *err)
{
	if (observation->uuid[0] != '\0' && uuid_check(db, observation, err))
		return err->status;
	struct resolved ids;
	if (observation_resolve(db, observation, create_film, &ids, err))
		return err->status;
	if (same_as && same_observation(db, &ids, observation, same_as, err))
		return err->status;
	if (same_as && *same_as)
		return error_set(err, OLHAR_INVALID,
				 "the same observation is already in the database "
				 "(id %lld)",
				 (long long)*same_as);
	if (observation->uuid[0] == '\0')
		db_uuid_new(db, observation->uuid);
	db_now(db->insert_now);
	sqlite3_stmt *statement;
	bool fresh;
	if (db_statement_keeping(db, STATEMENT_OBSERVATION_INSERT, &statement,
				 &fresh, err))
		return err->status;
	if (fresh)
		memset(db->insert_bound, 0, sizeof db->insert_bound);
	db_bind_text(statement, 1, observation->uuid);
	sqlite3_bind_int64(statement, 2, ids.scene);
	sqlite3_bind_int64(statement, 3, ids.annotator);
	sqlite3_bind_int64(statement, 4, ids.emotion);
	bind_insert_values(db, statement, observation);
	sqlite3_bind_text(statement, 27, db->insert_now, -1, SQLITE_STATIC);
	int result = sqlite3_step(statement);
	sqlite3_reset(statement);
	if (result != SQLITE_DONE)
		return insert_failed(db, observation, err);
	observation->id = sqlite3_last_insert_rowid(db->handle);
	if (db->last_scene.id == ids.scene)
		last_scene_note(db, ids.annotator, ids.emotion, observation);
	return OLHAR_OK;
}

int db_observation_insert(struct db *db, struct db_observation *observation,
			  bool create_film, struct olhar_error *err)
{
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	int status = observation_insert(db, observation, create_film, NULL, err);
	return db_change_finish(db, own, status, err);
}

int db_observation_insert_new(struct db *db, struct db_observation *observation,
			      bool create_film, int64_t *same_as,
			      struct olhar_error *err)
{
	*same_as = 0;
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	int status = observation_insert(db, observation, create_film, same_as, err);
	return db_change_finish(db, own, status, err);
}

int db_observation_get(struct db *db, int64_t id,
		       struct db_observation *observation,
		       struct olhar_error *err)
{
	sqlite3_stmt *statement;
	if (db_prepare(db,
		       "SELECT " OBSERVATION_COLUMNS " FROM observation o"
		       OBSERVATION_JOINS "WHERE o.id = ?1",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, id);
	int result = sqlite3_step(statement);
	int status = OLHAR_OK;
	if (result == SQLITE_ROW)
		observation_from_row(db, statement, observation, false);
	else if (result == SQLITE_DONE)
		status = error_set(err, OLHAR_INVALID,
				   "no observation with id %lld (see 'olhar "
				   "annotate list')",
				   (long long)id);
	else
		status = db_fail(db, "reading the observation", err);
	sqlite3_finalize(statement);
	return status;
}

/* True when storing observation, its names resolved to ids, would leave
 * the stored row current as it is. */
static bool stored_unchanged(const struct db_observation *current,
			     const struct resolved *ids,
			     const struct db_observation *observation)
{
	return current->scene_id == ids->scene &&
	       current->annotator_id == ids->annotator &&
	       current->emotion_id == ids->emotion &&
	       values_equal(current->role, current->has_intensity,
			    current->intensity, current->values, current->notes,
			    observation);
}

/* The body of db_observation_update, inside a transaction. */
static int observation_update(struct db *db,
			      const struct db_observation *observation,
			      bool *changed, struct olhar_error *err)
{
	struct db_observation current;
	if (db_observation_get(db, observation->id, &current, err))
		return err->status;
	struct resolved ids;
	int status = observation_resolve(db, observation, false, &ids, err);
	bool unchanged = status == OLHAR_OK &&
			 stored_unchanged(&current, &ids, observation);
	db_observation_free(&current);
	if (status != OLHAR_OK)
		return status;
	*changed = !unchanged;
	if (unchanged)
		return OLHAR_OK;
	char now[40];
	db_now(now);
	sqlite3_stmt *statement;
	db_last_scene_forget(db);  /* what it knew of a scene may change */
	if (db_prepare(db,
		       "UPDATE observation SET scene_id = ?1, annotator_id = ?2, "
		       "emotion_id = ?3, role = ?4, intensity = ?5, "
		       "brows_inner_l = ?6, brows_inner_r = ?7, brows_medial_l = ?8, "
		       "brows_medial_r = ?9, brows_outer_l = ?10, brows_outer_r = ?11, "
		       "lids_upper_l = ?12, lids_upper_r = ?13, lids_lower_l = ?14, "
		       "lids_lower_r = ?15, blink_rate = ?16, eyes_moisture = ?17, "
		       "eyes_pupil = ?18, eyes_magnitude = ?19, eyes_direction = ?20, "
		       "eyes_frequency = ?21, head_pitch = ?22, head_yaw = ?23, "
		       "head_roll = ?24, notes = ?25, updated_at = ?26 WHERE id = ?27",
		       &statement, err))
		return err->status;
	sqlite3_bind_int64(statement, 1, ids.scene);
	sqlite3_bind_int64(statement, 2, ids.annotator);
	sqlite3_bind_int64(statement, 3, ids.emotion);
	bind_values(statement, 4, observation);
	sqlite3_bind_text(statement, 26, now, -1, SQLITE_TRANSIENT);
	sqlite3_bind_int64(statement, 27, observation->id);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, "changing the observation", err);
	return OLHAR_OK;
}

int db_observation_update(struct db *db,
			  const struct db_observation *observation,
			  bool *changed, struct olhar_error *err)
{
	*changed = false;
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	int status = observation_update(db, observation, changed, err);
	if (status != OLHAR_OK)
		*changed = false;
	return db_change_finish(db, own, status, err);
}

/* The body of db_observation_set_deleted, inside a transaction. */
static int observation_set_deleted(struct db *db, int64_t id, bool deleted,
				   struct olhar_error *err)
{
	struct db_observation current;
	if (db_observation_get(db, id, &current, err))
		return err->status;
	bool was_deleted = current.deleted;
	db_observation_free(&current);
	if (was_deleted == deleted)
		return error_set(err, OLHAR_INVALID,
				 deleted ? "observation %lld is already deleted"
					 : "observation %lld is not deleted; nothing "
					   "to restore",
				 (long long)id);
	char now[40];
	db_now(now);
	sqlite3_stmt *statement;
	db_last_scene_forget(db);  /* what it knew of a scene may change */
	if (db_prepare(db,
		       "UPDATE observation SET deleted = ?1, updated_at = ?2 "
		       "WHERE id = ?3",
		       &statement, err))
		return err->status;
	sqlite3_bind_int(statement, 1, deleted ? 1 : 0);
	sqlite3_bind_text(statement, 2, now, -1, SQLITE_TRANSIENT);
	sqlite3_bind_int64(statement, 3, id);
	int result = sqlite3_step(statement);
	sqlite3_finalize(statement);
	if (result != SQLITE_DONE)
		return db_fail(db, deleted ? "deleting the observation"
					   : "restoring the observation",
			       err);
	return OLHAR_OK;
}

int db_observation_set_deleted(struct db *db, int64_t id, bool deleted,
			       struct olhar_error *err)
{
	bool own = !db_in_transaction(db);
	if (own && db_begin(db, err))
		return err->status;
	int status = observation_set_deleted(db, id, deleted, err);
	return db_change_finish(db, own, status, err);
}

/* Steps statement, a query of OBSERVATION_COLUMNS, through visit. Each
 * observation visited holds SQLite's own texts, valid during the call. */
static int visit_rows(struct db *db, sqlite3_stmt *statement,
		      int (*visit)(const struct db_observation *observation,
				   void *data),
		      void *data, struct olhar_error *err)
{
	int status = OLHAR_OK, result;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		struct db_observation observation;
		observation_from_row(db, statement, &observation, true);
		status = visit(&observation, data);
		if (status != OLHAR_OK)
			return status;
	}
	if (result != SQLITE_DONE)
		return db_fail(db, "reading the observations", err);
	return OLHAR_OK;
}

char *db_observation_sql(const struct db_observation_filter *filter,
			 bool by_film, bool by_emotion)
{
	/* Only the filters given become conditions, so that a full scan
	 * evaluates none and a filtered one may use an index. */
	struct strbuf sql = {0};
	strbuf_append(&sql, filter->in_scene_order
				    ? "SELECT " OBSERVATION_COLUMNS OBSERVATION_SCENE_JOINS
				      "WHERE 1"
				    : "SELECT " OBSERVATION_COLUMNS " FROM observation o"
				      OBSERVATION_JOINS "WHERE 1");
	if (by_film)
		strbuf_append(&sql, " AND s.film_id = ?1");
	if (by_emotion)
		strbuf_append(&sql, " AND o.emotion_id = ?2");
	if (filter->annotator)
		strbuf_append(&sql, " AND a.folded = ?3");
	if (filter->character)
		strbuf_append(&sql, " AND c.folded = ?4");
	if (!filter->include_deleted)
		strbuf_append(&sql, " AND o.deleted = 0");
	strbuf_append(&sql, filter->in_scene_order ? OBSERVATION_SCENE_ORDER
			    : filter->in_id_order
				    ? " ORDER BY o.id"
				    : " ORDER BY f.title, s.start_ms, c.name, o.id");
	return strbuf_take(&sql);
}

int db_observation_each(struct db *db,
			const struct db_observation_filter *filter,
			int (*visit)(const struct db_observation *observation,
				     void *data),
			void *data, struct olhar_error *err)
{
	struct db_observation_filter none = {0};
	if (filter == NULL)
		filter = &none;
	int64_t film = 0, emotion = 0;
	if (filter->film) {
		struct db_film found;
		if (db_film_find(db, filter->film, &found, err))
			return err->status;
		film = found.id;
		db_film_free(&found);
	}
	if (filter->emotion &&
	    db_emotion_lookup(db, filter->emotion, &emotion, NULL, err))
		return err->status;
	char *sql = db_observation_sql(filter, film != 0, emotion != 0);
	sqlite3_stmt *statement;
	int prepared = db_prepare(db, sql, &statement, err);
	free(sql);
	if (prepared)
		return err->status;
	if (film)
		sqlite3_bind_int64(statement, 1, film);
	if (emotion)
		sqlite3_bind_int64(statement, 2, emotion);
	char *annotator = filter->annotator ? name_fold(filter->annotator) : NULL;
	if (annotator)
		db_bind_text(statement, 3, annotator);
	char *character = filter->character ? name_fold(filter->character) : NULL;
	if (character)
		db_bind_text(statement, 4, character);
	int status = visit_rows(db, statement, visit, data, err);
	sqlite3_finalize(statement);
	free(annotator);
	free(character);
	return status;
}

int db_observation_history(struct db *db, int64_t id,
			   int (*visit)(const struct db_observation *version,
					const char *change, const char *at,
					void *data),
			   void *data, struct olhar_error *err)
{
	struct db_observation current;
	if (db_observation_get(db, id, &current, err))
		return err->status;
	db_observation_free(&current);
	/* A version a merge replaced says so (schema/009_merges.sql); a
	 * database without the merge record has had no merge. */
	int64_t merges = 0;
	if (db_query_integer(db,
			     "SELECT count(*) FROM sqlite_master WHERE name = "
			     "'db_merge_change'",
			     &merges, err))
		return err->status;
	const char *change =
		merges ? "o.change || coalesce((SELECT ' (merged from ' || m.source || "
			 "', application id ' || printf('0x%08X', m.application_id) || "
			 "')' FROM db_merge_change g JOIN db_merge m ON m.id = g.merge "
			 "WHERE g.kind = 'observation' AND g.history = o.id), '')"
		       : "o.change";
	struct strbuf sql = {0};
	strbuf_printf(&sql,
		       "SELECT o.observation_id, o.uuid, f.title, c.name, s.start_ms, "
		       "s.end_ms, f.fps, a.name, e.name, o.role, o.intensity, "
		       "o.brows_inner_l, o.brows_inner_r, o.brows_medial_l, "
		       "o.brows_medial_r, o.brows_outer_l, o.brows_outer_r, "
		       "o.lids_upper_l, o.lids_upper_r, o.lids_lower_l, "
		       "o.lids_lower_r, o.blink_rate, o.eyes_moisture, o.eyes_pupil, "
		       "o.eyes_magnitude, o.eyes_direction, o.eyes_frequency, "
		       "o.head_pitch, o.head_yaw, o.head_roll, o.notes, "
		       "o.created_at, o.updated_at, o.deleted, " OBSERVATION_ROW_IDS
		       ", %s, o.changed_at "
		       "FROM observation_history o" OBSERVATION_JOINS
		       "WHERE o.observation_id = ?1 ORDER BY o.id",
		       change);
	sqlite3_stmt *statement;
	int prepared = db_prepare(db, sql.data, &statement, err);
	strbuf_free(&sql);
	if (prepared)
		return err->status;
	sqlite3_bind_int64(statement, 1, id);
	int status = OLHAR_OK, result;
	int change_column = FIRST_ROW_ID_COLUMN + 8;
	while ((result = sqlite3_step(statement)) == SQLITE_ROW) {
		struct db_observation version;
		observation_from_row(db, statement, &version, true);
		status = visit(&version,
			       (const char *)sqlite3_column_text(statement,
								 change_column),
			       (const char *)sqlite3_column_text(statement,
								 change_column + 1),
			       data);
		if (status != OLHAR_OK)
			break;
	}
	if (status == OLHAR_OK && result != SQLITE_DONE)
		status = db_fail(db, "reading the history", err);
	sqlite3_finalize(statement);
	return status;
}
