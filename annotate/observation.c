/*
 * Building observations from text fields: every value checked against the
 * vocabulary and the database, with cached film and emotion lookups so a
 * large import asks the database once per name.
 */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "annotate/annotate.h"

/* A lookup table holds at most LOOKUP_LIMIT names in LOOKUP_SLOTS slots;
 * when it is full it is emptied and refilled, so memory stays bounded. */
#define LOOKUP_SLOTS 1024
#define LOOKUP_LIMIT 768

/* The frame rate of a film that an import creates (docs/annotate.md, "Import"). */
#define DEFAULT_FPS 24.0

/* One remembered answer: the name as written and what it resolved to. */
struct lookup_entry {
	char *key;
	char *value;
	double fps;
	bool created;   /* a film the database lacks, that the import makes */
};

/* An open-addressing hash table of names. */
struct lookup_table {
	struct lookup_entry slots[LOOKUP_SLOTS];
	size_t used;
	/* The entry found last: rows of a file mostly name what the row
	 * before named, which it tells without hashing. */
	struct lookup_entry *last;
};

struct annotate_lookup {
	struct db *db;
	bool create_film;
	struct lookup_table films;
	struct lookup_table emotions;
};

struct annotate_lookup *annotate_lookup_new(struct db *db, bool create_film)
{
	struct annotate_lookup *lookup = xcalloc(1, sizeof *lookup);
	lookup->db = db;
	lookup->create_film = create_film;
	return lookup;
}

/* Frees every entry of table and marks it empty. */
static void table_clear(struct lookup_table *table)
{
	for (size_t i = 0; i < LOOKUP_SLOTS; i++) {
		free(table->slots[i].key);
		free(table->slots[i].value);
		table->slots[i] = (struct lookup_entry){ NULL, NULL, 0, false };
	}
	table->used = 0;
	table->last = NULL;
}

void annotate_lookup_free(struct annotate_lookup *lookup)
{
	if (lookup == NULL)
		return;
	table_clear(&lookup->films);
	table_clear(&lookup->emotions);
	free(lookup);
}

/* The slot holding key, or the empty slot where it would go. */
static struct lookup_entry *table_slot(struct lookup_table *table,
				       const char *key)
{
	if (table->last && strcmp(table->last->key, key) == 0)
		return table->last;
	/* A keyed hash (base/hash.c): names cannot be chosen to collide. */
	size_t index = hash_slot(key, LOOKUP_SLOTS - 1);
	while (table->slots[index].key &&
	       strcmp(table->slots[index].key, key) != 0)
		index = hash_slot_next(index, LOOKUP_SLOTS - 1);
	if (table->slots[index].key)
		table->last = &table->slots[index];
	return &table->slots[index];
}

/* Remembers key → value (copies both); returns the entry. */
static struct lookup_entry *table_put(struct lookup_table *table,
				      const char *key, const char *value,
				      double fps)
{
	if (table->used >= LOOKUP_LIMIT)
		table_clear(table);
	struct lookup_entry *entry = table_slot(table, key);
	entry->key = xstrdup(key);
	entry->value = xstrdup(value);
	entry->fps = fps;
	entry->created = false;
	table->used++;
	table->last = entry;
	return entry;
}

/*
 * Resolves a film title to the stored title and its fps. The returned
 * entry belongs to the lookup (valid until the next lookup). NULL with err
 * set when the film is unknown (INVALID) or the database failed (IO).
 */
static const struct lookup_entry *film_resolve(struct annotate_lookup *lookup,
					       const char *title,
					       struct olhar_error *err)
{
	struct lookup_entry *entry = table_slot(&lookup->films, title);
	if (entry->key)
		return entry;
	struct db_film film = {0};
	int status = db_film_find(lookup->db, title, &film, err);
	if (status == OLHAR_OK) {
		entry = table_put(&lookup->films, title, film.title, film.fps);
		db_film_free(&film);
		return entry;
	}
	if (status == OLHAR_INVALID && lookup->create_film) {
		error_clear(err);
		entry = table_put(&lookup->films, title, title, DEFAULT_FPS);
		entry->created = true;
		return entry;
	}
	return NULL;
}

/* text without its surrounding spaces and tabs: text itself when it has
 * none, else a copy put in *copy for the caller to free (*copy is NULL
 * otherwise). Most fields have none, and need no copy. */
static const char *trimmed_text(const char *text, char **copy)
{
	*copy = NULL;
	size_t length = strlen(text);
	if (length == 0 || (text[0] != ' ' && text[0] != '\t' &&
			    text[length - 1] != ' ' && text[length - 1] != '\t'))
		return text;
	*copy = text_trimmed(text, length);
	return *copy;
}

int annotate_lookup_film(struct annotate_lookup *lookup, const char *title,
			 bool *created, struct olhar_error *err)
{
	char *copy;
	const char *trimmed = trimmed_text(title, &copy);
	*created = false;
	const struct lookup_entry *film = film_resolve(lookup, trimmed, err);
	free(copy);
	if (film == NULL)
		return err->status;
	*created = film->created;
	return OLHAR_OK;
}

/* Resolves an emotion name or alias to its canonical name (owned by the
 * lookup); NULL with err set otherwise. */
static const char *emotion_resolve(struct annotate_lookup *lookup,
				   const char *name, struct olhar_error *err)
{
	struct lookup_entry *entry = table_slot(&lookup->emotions, name);
	if (entry->key)
		return entry->value;
	char *canonical = NULL;
	if (db_emotion_resolve(lookup->db, name, &canonical, err) != OLHAR_OK)
		return NULL;
	entry = table_put(&lookup->emotions, name, canonical, 0);
	free(canonical);
	return entry->value;
}

void annotate_observation_init(struct db_observation *observation)
{
	memset(observation, 0, sizeof *observation);
	observation->film = xstrdup("");
	observation->character = xstrdup("");
	observation->annotator = xstrdup("");
	observation->emotion = xstrdup("");
	observation->notes = xstrdup("");
	observation->film_fps = DEFAULT_FPS;
}

void annotate_observation_reuse(struct db_observation *observation,
				const struct annotate_fields *fields)
{
	char *texts[] = { observation->film, observation->character,
			  observation->annotator, observation->emotion,
			  observation->notes };
	static const enum annotate_column columns[] = {
		ANNOTATE_COLUMN_FILM, ANNOTATE_COLUMN_CHARACTER,
		ANNOTATE_COLUMN_ANNOTATOR, ANNOTATE_COLUMN_EMOTION,
		ANNOTATE_COLUMN_NOTES,
	};
	for (size_t i = 0; i < sizeof columns / sizeof columns[0]; i++)
		if (fields->values[columns[i]] == NULL)
			texts[i][0] = '\0';
	observation->film = NULL;
	observation->character = NULL;
	observation->annotator = NULL;
	observation->emotion = NULL;
	observation->notes = NULL;
	db_observation_free(observation);
	observation->film = texts[0];
	observation->character = texts[1];
	observation->annotator = texts[2];
	observation->emotion = texts[3];
	observation->notes = texts[4];
	observation->film_fps = DEFAULT_FPS;
}

/* Replaces *slot (owned) by text: in place when it is no longer, so that
 * an observation used again for the next row rarely allocates. */
static void replace_text(char **slot, const char *text)
{
	size_t length = strlen(text);
	if (strlen(*slot) >= length) {
		memmove(*slot, text, length + 1);
		return;
	}
	char *copy = xstrdup(text);
	free(*slot);
	*slot = copy;
}

/* What annotate_fields_apply carries from field to field. */
struct apply_state {
	struct annotate_lookup *lookup;
	struct db_observation *observation;
	annotate_problem_fn *problem;
	void *data;
	int problems;
	struct olhar_error *err;   /* for database failures */
	bool failed;               /* the database failed */
};

/* Reports a problem of column. */
static void report(struct apply_state *state, enum annotate_column column,
		   const char *message)
{
	state->problems++;
	if (state->problem)
		state->problem(column, message, state->data);
}

/* Checks and sets a uuid: 8-4-4-4-12 hex digits (stored lower case), or
 * "" for a new one. */
static void apply_uuid(struct apply_state *state, const char *text)
{
	char *value = text_trimmed(text, strlen(text));
	size_t length = strlen(value);
	bool good = length == 0 || length == 36;
	for (size_t i = 0; good && i < length; i++) {
		bool dash = i == 8 || i == 13 || i == 18 || i == 23;
		good = dash ? value[i] == '-' : isxdigit((unsigned char)value[i]);
		value[i] = (char)tolower((unsigned char)value[i]);
	}
	if (!good) {
		char message[QUOTED_SIZE + 128], shown[QUOTED_SIZE];
		snprintf(message, sizeof message,
			 "%s is not a uuid (allowed: empty for a new one, "
			 "or 8-4-4-4-12 hexadecimal digits)",
			 text_quoted(value, shown));
		report(state, ANNOTATE_COLUMN_UUID, message);
	} else {
		snprintf(state->observation->uuid,
			 sizeof state->observation->uuid, "%s", value);
	}
	free(value);
}

/* Checks and sets the film, copying its stored title and fps. */
static void apply_film(struct apply_state *state, const char *text)
{
	char *copy;
	const char *title = trimmed_text(text, &copy);
	struct olhar_error local;
	error_clear(&local);
	if (title[0] == '\0') {
		report(state, ANNOTATE_COLUMN_FILM, "missing value; a film title "
		       "is required");
	} else if (text_has_control(title)) {
		report(state, ANNOTATE_COLUMN_FILM,
		       "contains a control character");
	} else {
		const struct lookup_entry *film =
			film_resolve(state->lookup, title, &local);
		if (film) {
			replace_text(&state->observation->film, film->value);
			state->observation->film_fps = film->fps;
		} else if (local.status == OLHAR_INVALID) {
			report(state, ANNOTATE_COLUMN_FILM, local.message);
		} else {
			error_set(state->err, local.status, "%s", local.message);
			state->failed = true;
		}
	}
	free(copy);
}

/* Checks and sets a name (character or annotator; "" allowed). */
static void apply_name(struct apply_state *state, enum annotate_column column,
		       char **slot, const char *text)
{
	char *copy;
	const char *name = trimmed_text(text, &copy);
	if (text_has_control(name))
		report(state, column, "contains a control character");
	else
		replace_text(slot, name);
	free(copy);
}

/* Checks and sets the emotion, resolved through the aliases. */
static void apply_emotion(struct apply_state *state, const char *text)
{
	char *copy;
	const char *name = trimmed_text(text, &copy);
	struct olhar_error local;
	error_clear(&local);
	if (name[0] == '\0') {
		report(state, ANNOTATE_COLUMN_EMOTION,
		       "missing value; an affective state is required (see "
		       "'olhar emotion list')");
	} else {
		const char *canonical =
			emotion_resolve(state->lookup, name, &local);
		if (canonical) {
			replace_text(&state->observation->emotion, canonical);
		} else if (local.status == OLHAR_INVALID) {
			report(state, ANNOTATE_COLUMN_EMOTION, local.message);
		} else {
			error_set(state->err, local.status, "%s", local.message);
			state->failed = true;
		}
	}
	free(copy);
}

/* True when key is the left side of a pair (brows.inner.l, whose right
 * side, brows.inner.r, is the next key). */
static bool key_is_left_side(int key)
{
	const char *name = db_key_info((enum db_key)key)->name;
	size_t length = strlen(name);
	return key + 1 < DB_KEY_COUNT && length > 2 &&
	       strcmp(name + length - 2, ".l") == 0;
}

/* Checks and sets role, intensity and the vocabulary keys. */
static void apply_vocabulary(struct apply_state *state,
			     const struct annotate_fields *fields)
{
	struct olhar_error local;
	const char *role = fields->values[ANNOTATE_COLUMN_ROLE];
	if (role && annotate_role_parse(role, &state->observation->role, &local))
		report(state, ANNOTATE_COLUMN_ROLE, local.message);
	const char *intensity = fields->values[ANNOTATE_COLUMN_INTENSITY];
	if (intensity &&
	    annotate_intensity_parse(intensity, &state->observation->has_intensity,
				     &state->observation->intensity, &local))
		report(state, ANNOTATE_COLUMN_INTENSITY, local.message);
	for (int key = 0; key < DB_KEY_COUNT; key++) {
		const char *value = fields->values[ANNOTATE_COLUMN_KEYS + key];
		if (value == NULL || annotate_key_value_parse(
				     (enum db_key)key, value,
				     &state->observation->values[key],
				     &local) == OLHAR_OK)
			continue;
		/* A key without its side gave both sides one text: its
		 * fault is told once, on the left side. */
		const char *right = key + 1 < DB_KEY_COUNT
					    ? fields->values[ANNOTATE_COLUMN_KEYS +
							     key + 1]
					    : NULL;
		if (right == value && key_is_left_side(key)) {
			char message[sizeof local.message + 64];
			snprintf(message, sizeof message,
				 "%s (given for both sides)", local.message);
			report(state, ANNOTATE_COLUMN_KEYS + key, message);
			key++;
			continue;
		}
		report(state, ANNOTATE_COLUMN_KEYS + key, local.message);
	}
}

/* Checks and sets start and end (at the film's fps), then end >= start. */
static void apply_times(struct apply_state *state,
			const struct annotate_fields *fields)
{
	struct db_observation *observation = state->observation;
	const char *start = fields->values[ANNOTATE_COLUMN_START];
	const char *end = fields->values[ANNOTATE_COLUMN_END];
	bool start_good = true, end_good = true;
	struct olhar_error local;
	if (start) {
		start_good = annotate_timecode_parse(start, observation->film_fps,
						     &observation->start_ms,
						     &local) == OLHAR_OK;
		if (!start_good)
			report(state, ANNOTATE_COLUMN_START, local.message);
	}
	if (end) {
		end_good = annotate_timecode_parse(end, observation->film_fps,
						   &observation->end_ms,
						   &local) == OLHAR_OK;
		if (!end_good)
			report(state, ANNOTATE_COLUMN_END, local.message);
	}
	if ((start || end) && start_good && end_good &&
	    observation->end_ms < observation->start_ms) {
		char from[ANNOTATE_TIMECODE_SIZE], to[ANNOTATE_TIMECODE_SIZE];
		char message[160];
		annotate_timecode_format(observation->start_ms, from);
		annotate_timecode_format(observation->end_ms, to);
		snprintf(message, sizeof message,
			 "%s is before the start %s (allowed: an end at or "
			 "after the start)", to, from);
		report(state, ANNOTATE_COLUMN_END, message);
	}
}

/* Reports each given field that is not valid UTF-8; true when all are. */
static bool check_utf8(struct apply_state *state,
		       const struct annotate_fields *fields)
{
	bool good = true;
	for (int c = 0; c < ANNOTATE_COLUMN_COUNT; c++) {
		const char *value = fields->values[c];
		if (value && !utf8_valid(value, strlen(value))) {
			report(state, c, "not valid UTF-8");
			good = false;
		}
	}
	return good;
}

int annotate_fields_apply(struct annotate_lookup *lookup,
			  const struct annotate_fields *fields,
			  struct db_observation *observation,
			  annotate_problem_fn *problem, void *data,
			  struct olhar_error *err)
{
	struct apply_state state = { lookup, observation, problem, data, 0, err,
				     false };
	if (!fields->text_checked && !check_utf8(&state, fields))
		return OLHAR_INVALID;
	const char *const *values = fields->values;
	if (values[ANNOTATE_COLUMN_UUID])
		apply_uuid(&state, values[ANNOTATE_COLUMN_UUID]);
	if (values[ANNOTATE_COLUMN_FILM])
		apply_film(&state, values[ANNOTATE_COLUMN_FILM]);
	if (!state.failed && values[ANNOTATE_COLUMN_CHARACTER])
		apply_name(&state, ANNOTATE_COLUMN_CHARACTER,
			   &observation->character,
			   values[ANNOTATE_COLUMN_CHARACTER]);
	if (!state.failed && values[ANNOTATE_COLUMN_ANNOTATOR])
		apply_name(&state, ANNOTATE_COLUMN_ANNOTATOR,
			   &observation->annotator,
			   values[ANNOTATE_COLUMN_ANNOTATOR]);
	if (!state.failed && values[ANNOTATE_COLUMN_EMOTION])
		apply_emotion(&state, values[ANNOTATE_COLUMN_EMOTION]);
	if (state.failed)
		return OLHAR_IO;
	apply_vocabulary(&state, fields);
	if (values[ANNOTATE_COLUMN_NOTES])
		replace_text(&observation->notes, values[ANNOTATE_COLUMN_NOTES]);
	apply_times(&state, fields);
	return state.problems ? OLHAR_INVALID : OLHAR_OK;
}

int annotate_fields_require(const struct annotate_fields *fields,
			    annotate_problem_fn *problem, void *data)
{
	static const enum annotate_column required[] = {
		ANNOTATE_COLUMN_FILM, ANNOTATE_COLUMN_START, ANNOTATE_COLUMN_END,
		ANNOTATE_COLUMN_EMOTION,
	};
	int missing = 0;
	for (size_t i = 0; i < sizeof required / sizeof required[0]; i++) {
		const char *value = fields->values[required[i]];
		bool blank = true;
		for (const char *p = value; p && *p && blank; p++)
			blank = *p == ' ' || *p == '\t';
		if (blank) {
			missing++;
			if (problem)
				problem(required[i], "missing value; this column "
					"is required", data);
		}
	}
	return missing;
}

