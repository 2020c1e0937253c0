/*
 * annotate: what researchers log about film scenes (docs/design.md §5, docs/annotate.md).
 *
 * This module turns text into observations and observations into text:
 * timecodes, the KEY=VALUE words of `olhar annotate add|edit`, the columns
 * of CSV and JSON files, ELAN documents (EAF 3.0, read with expat),
 * streaming import and export, the tables of `annotate list`, and the
 * interactive form of `annotate form`. It checks
 * every value against the vocabulary of db/db.h before the database sees
 * it, so errors name where, what was found and what is allowed.
 *
 * Functions return an enum olhar_status and fill a struct olhar_error;
 * they never print errors. Functions that write text write to the stream
 * they are given.
 */
#ifndef OLHAR_ANNOTATE_H
#define OLHAR_ANNOTATE_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "base/base.h"
#include "db/db.h"

/* ---- timecodes ---- */

/* Room for any formatted timecode, with its terminating NUL. */
#define ANNOTATE_TIMECODE_SIZE 32

/* The forms a timecode may take, for messages. */
#define ANNOTATE_TIMECODE_FORMS \
	"HH:MM:SS, HH:MM:SS.mmm, MM:SS, MM:SS.mmm or HH:MM:SS:FF"

/*
 * Parses a timecode in one of the four forms of docs/annotate.md, "Timecodes", into
 * milliseconds: HH:MM:SS, HH:MM:SS.mmm, MM:SS(.mmm) and HH:MM:SS:FF, where
 * FF counts frames at fps (0 <= FF < fps). The first field has 1 to 4
 * digits (hours) or 1 to 2 (the minutes of MM:SS); every later field has
 * exactly 2 (frames 3 above 100 fps), so "00:05:1" is refused, not read as
 * 00:05:01. Milliseconds have 1 to 3 digits after a point or a comma
 * (".5" and ",5" are 500 ms). Surrounding spaces are ignored. Anything
 * else, such as "00:04:", "1:2:3:4:5" or "-00:00:01", fails with
 * OLHAR_INVALID and a message that
 * says what is wrong and which forms are allowed (without saying where:
 * the caller prefixes that).
 */
int annotate_timecode_parse(const char *text, double fps, int64_t *ms,
			    struct olhar_error *err);

/* Writes ms as HH:MM:SS.mmm into text (hours grow past two digits when
 * needed). */
void annotate_timecode_format(int64_t ms, char text[ANNOTATE_TIMECODE_SIZE]);

/* The index of the frame nearest to ms at fps (frames counted from 0). */
int64_t annotate_frame_index(int64_t ms, double fps);

/* ---- columns: the names of CSV/JSON fields and of KEY=VALUE words ---- */

/*
 * Every column of an exported file, in export order. The 19 vocabulary
 * keys follow ANNOTATE_COLUMN_KEYS in enum db_key order, so
 * ANNOTATE_COLUMN_KEYS + key is the column of key.
 */
enum annotate_column {
	ANNOTATE_COLUMN_ID,
	ANNOTATE_COLUMN_UUID,
	ANNOTATE_COLUMN_FILM,
	ANNOTATE_COLUMN_CHARACTER,
	ANNOTATE_COLUMN_START,
	ANNOTATE_COLUMN_END,
	ANNOTATE_COLUMN_START_FRAME,
	ANNOTATE_COLUMN_END_FRAME,
	ANNOTATE_COLUMN_ANNOTATOR,
	ANNOTATE_COLUMN_EMOTION,
	ANNOTATE_COLUMN_ROLE,
	ANNOTATE_COLUMN_INTENSITY,
	ANNOTATE_COLUMN_KEYS,
	ANNOTATE_COLUMN_NOTES = ANNOTATE_COLUMN_KEYS + DB_KEY_COUNT,
	/* Written by exports for analysis; read and ignored by imports. */
	ANNOTATE_COLUMN_START_S,
	ANNOTATE_COLUMN_END_S,
	ANNOTATE_COLUMN_SCENE_ID,
	ANNOTATE_COLUMN_FILM_YEAR,
	ANNOTATE_COLUMN_FILM_STUDIO,
	ANNOTATE_COLUMN_FILM_STYLE,
	ANNOTATE_COLUMN_COUNT
};

/* The column's name as files write it ("film", "brows.inner.l"). */
const char *annotate_column_name(enum annotate_column column);

/*
 * Finds a column by name, case-insensitively; a key may also be written
 * with underscores, as its database column ("brows_inner_l"). Fails
 * (OLHAR_INVALID) with "unknown column 'X'; did you mean 'Y'?".
 */
int annotate_column_find(const char *name, enum annotate_column *column,
			 struct olhar_error *err);

/* True for the columns KEY=VALUE may set: all but id, uuid and the
 * columns an export derives (frames, seconds, scene id, the film's year,
 * studio and style). */
bool annotate_column_is_settable(enum annotate_column column);

/* True for the columns an import reads and ignores: id and the derived
 * ones (a uuid is kept). */
bool annotate_column_is_derived(enum annotate_column column);

/*
 * Finds a column of a file's header: a column as annotate_column_find
 * does, or a key without its side ("brows.inner", "lids_upper"), which
 * gives both sides: then *column is the left side's and *both_sides is
 * true. Fails (OLHAR_INVALID) with "unknown column 'X'; did you mean
 * 'Y'?".
 */
int annotate_header_find(const char *name, enum annotate_column *column,
			 bool *both_sides, struct olhar_error *err);

/*
 * The header names a user maps to columns (`annotate import --map
 * COLUMN=FIELD`) or asks to ignore (`--ignore-column NAME`: field NULL).
 * names and fields point to the caller's strings; the arrays are the
 * map's (annotate_header_map_free).
 */
struct annotate_header_map {
	size_t count;
	const char **names;
	const char **fields;
};

/* Adds name → field (NULL: ignore the column) to map. A usage error
 * naming option for an empty or repeated name, or a field that is no
 * column nor key without its side. */
int annotate_header_map_add(struct annotate_header_map *map,
			    const char *option, const char *name,
			    const char *field, struct olhar_error *err);
void annotate_header_map_free(struct annotate_header_map *map);

/*
 * Finds the column of a header name: the map's entry for it (names
 * compared folded, as name_fold does; *ignored for a column to ignore),
 * else as annotate_header_find does, else its Portuguese name ("filme",
 * "início", "fim", "emoção"...; docs/annotate.md, "Columns"). *entry is
 * the map entry used, or map->count (0 without a map). Fails as
 * annotate_header_find does.
 */
int annotate_header_resolve(const struct annotate_header_map *map,
			    const char *name, enum annotate_column *column,
			    bool *both_sides, bool *ignored, size_t *entry,
			    struct olhar_error *err);

/* Appends the Portuguese names and their columns ("filme=film, ..."). */
void annotate_portuguese_names(struct strbuf *text);

/* Appends the names a header may use, for messages: "id, uuid, film,
 * ..., and a key without its side (brows.inner, ...) for both sides". */
void annotate_columns_allowed(struct strbuf *text);

/*
 * The text values of one observation by column, as a file or the command
 * line gives them. NULL means "not given"; "" means "empty" (the neutral
 * value, no intensity, no character...). The strings belong to whoever
 * filled the struct and must outlive its use.
 */
struct annotate_fields {
	const char *values[ANNOTATE_COLUMN_COUNT];
	/* Set by a reader that has already refused every value that is not
	 * UTF-8 or holds a NUL, so that annotate_fields_apply does not check
	 * them again; false (as zeroed) for everyone else. */
	bool text_checked;
};

/*
 * Applies one KEY=VALUE word to fields: KEY is a settable column or a key
 * without its side ("brows.inner", "lids.upper"), which sets both sides.
 * The value points into word. Fails (OLHAR_INVALID) naming the word, with
 * a suggestion for a misspelt key.
 */
int annotate_assignment_apply(struct annotate_fields *fields, const char *word,
			      struct olhar_error *err);

/* ---- values ---- */

/*
 * Matches text against key's values (case-insensitively, surrounding
 * spaces ignored; "" is the neutral value, index 0). Fails (OLHAR_INVALID)
 * with "unknown value 'upleft'; did you mean 'up-left'? (allowed: default,
 * left, ...)" (the caller names the key).
 */
int annotate_key_value_parse(enum db_key key, const char *text, int *value,
			     struct olhar_error *err);

/* The same for a role (db_roles; "" is "unknown"). */
int annotate_role_parse(const char *text, int *role, struct olhar_error *err);

/* Parses an intensity: "" is none (*has false), else a number in [0, 1]. */
int annotate_intensity_parse(const char *text, bool *has, double *value,
			     struct olhar_error *err);

/* ---- building observations ---- */

/*
 * Looks films and emotions up in the database for many observations,
 * remembering the answers (a bounded cache) so an import of a million
 * rows asks the database once per film and emotion name. With
 * create_film, an unknown film is accepted (db_observation_insert creates
 * it at 24 fps). Free with annotate_lookup_free.
 */
struct annotate_lookup;
struct annotate_lookup *annotate_lookup_new(struct db *db, bool create_film);
void annotate_lookup_free(struct annotate_lookup *lookup);

/*
 * Looks a film title up as annotate_fields_apply does (surrounding spaces
 * ignored): OLHAR_OK when it is known, or unknown and the lookup may
 * create it (*created then true); OLHAR_INVALID with "unknown film 'X'
 * ..." (a suggestion, what to do) otherwise; OLHAR_IO when the database
 * failed.
 */
int annotate_lookup_film(struct annotate_lookup *lookup, const char *title,
			 bool *created, struct olhar_error *err);

/* Makes observation neutral and empty: every key neutral, role unknown,
 * no intensity, empty strings (owned by it; free with
 * db_observation_free). */
void annotate_observation_init(struct db_observation *observation);

/*
 * Makes observation, initialized and used for an earlier record, ready for
 * annotate_fields_apply of fields, keeping the memory of its texts (an
 * import makes one observation a row): as annotate_observation_init would
 * make it, except that the texts of the columns fields gives keep the
 * earlier record's, which annotate_fields_apply replaces or reports. So
 * only an observation it applied fields to without a problem is whole.
 */
void annotate_observation_reuse(struct db_observation *observation,
				const struct annotate_fields *fields);

/* Called for each problem of a record: the column it is in and the
 * message (without the column). */
typedef void annotate_problem_fn(enum annotate_column column,
				 const char *message, void *data);

/*
 * Sets the fields given (non-NULL) on observation, checking each: the film
 * exists (its title and fps are copied), timecodes (FF at the film's fps),
 * end >= start, the emotion resolves, role, intensity and keys are in the
 * vocabulary, names hold no control characters, text is UTF-8, a uuid is
 * well formed. Each problem is passed to problem and the observation may be
 * partly changed; returns OLHAR_INVALID when there was any, OLHAR_IO (err
 * set) when the database failed, else OLHAR_OK.
 */
int annotate_fields_apply(struct annotate_lookup *lookup,
			  const struct annotate_fields *fields,
			  struct db_observation *observation,
			  annotate_problem_fn *problem, void *data,
			  struct olhar_error *err);

/* Reports each required column (film, start, end, emotion) that is
 * missing or empty in fields; returns how many were. */
int annotate_fields_require(const struct annotate_fields *fields,
			    annotate_problem_fn *problem, void *data);

/*
 * Checks the media file of a film as option (--media) gives it and makes
 * what the film keeps (a new string in *media): a URL ("scheme://...") as
 * written, a path made absolute against the current folder with "." and
 * ".." resolved by name (the file need not exist here: the video may be on
 * another machine). OLHAR_INVALID for empty text, text that is not UTF-8
 * or that holds a control character.
 */
int annotate_media_parse(const char *option, const char *text, char **media,
			 struct olhar_error *err);

/* ---- reading files ---- */

enum annotate_format {
	ANNOTATE_FORMAT_CSV,
	ANNOTATE_FORMAT_JSON,
	ANNOTATE_FORMAT_EAF,     /* an ELAN document (EAF 3.0) */
};

/* The format a file name implies: json for *.json, eaf for *.eaf (in any
 * case), else csv. */
enum annotate_format annotate_format_of_path(const char *path);

/* Finds a format by name ("csv", "json", "eaf"); usage error naming
 * option. */
int annotate_format_parse(const char *option, const char *text,
			  enum annotate_format *format,
			  struct olhar_error *err);

/*
 * Where a value of a record came from, for a format whose values each
 * come from a place of their own: an ELAN document's tiers and
 * annotations. Messages about the value then say "tier T, annotation A"
 * at line.
 */
struct annotate_origin {
	uint64_t line;
	const char *tier;         /* NULL: the value has no place of its own */
	const char *annotation;
};

/*
 * One record of a CSV or JSON file or one observation of an ELAN
 * document, valid during the visit only. line is the physical line it
 * starts on (CSV: its first field; JSON: its '{'; EAF: its emotion
 * annotation), item its number among the records (1 for the first after
 * the header). problems are the record's own faults the reader found
 * ("row has 3 fields; the header has 5", "notes: not valid UTF-8"), one
 * per line, each complete. origins is NULL, or where each column's value
 * came from (indexed by enum annotate_column).
 */
struct annotate_record {
	uint64_t line;
	uint64_t item;
	struct annotate_fields fields;
	size_t problem_count;
	char **problems;
	/* The line of each problem (NULL, or 0 for one: the record's line),
	 * for a problem of an ELAN document's annotation other than the
	 * record's own. */
	const uint64_t *problem_lines;
	/* A CSV header with several problems: they are its problems, handed
	 * over before the reading fails (item 0, no fields). */
	bool header;
	/* Names in it that are no column (JSON), so that a report can list
	 * the columns once. */
	size_t unknown_columns;
	const struct annotate_origin *origins;
	/* The record is a problem of an ELAN document's annotation that is
	 * part of no observation read: its problems are reported and counted
	 * apart from the observations. */
	bool annotation_only;
};

/* Called for each record; a non-zero return stops the reading and is
 * returned by the reader. */
typedef int annotate_record_fn(const struct annotate_record *record,
			       void *data);

/*
 * Reads CSV (RFC 4180: a BOM, CRLF or LF, quoted commas, quotes and line
 * breaks) from stream one record at a time, in memory that does not grow
 * with the file. The first record is the header: names in any order, each
 * a column, film, start, end and emotion required. A bad header or
 * malformed CSV fails (OLHAR_INVALID, "NAME:LINE: ..."); a record's own
 * faults go in its problems. name is the file name for messages.
 */
int annotate_csv_read(FILE *stream, const char *name, annotate_record_fn *visit,
		      void *data, struct olhar_error *err);

/*
 * annotate_csv_read with the fields separated by delimiter (',', ';' or
 * '\t'), or, with 0, by the one the header uses: the first of ',', ';'
 * and tab in its first line (a header using two is refused, naming
 * them). Names in the header may also be keys without their side
 * ("brows.inner"), which give both sides; every problem of the header is
 * reported (one: the error; several: a record with `header` set, then an
 * error counting them).
 */
int annotate_csv_read_separated(FILE *stream, const char *name, char delimiter,
				annotate_record_fn *visit, void *data,
				struct olhar_error *err);

/*
 * annotate_csv_read_separated with the header's names resolved through
 * map (NULL: none) as annotate_header_resolve does; empty names at the
 * header's end and the map's ignored columns are read and left out, and
 * a map entry that names no column of the header is a problem of the
 * header.
 */
int annotate_csv_read_mapped(FILE *stream, const char *name, char delimiter,
			     const struct annotate_header_map *map,
			     annotate_record_fn *visit, void *data,
			     struct olhar_error *err);

/*
 * Reads a JSON array of objects whose names are the columns from stream,
 * one object at a time (memory bounded by the largest object). Values are
 * strings, numbers (for intensity, id and the frames) or null (not given).
 * A file that is not such an array fails (OLHAR_INVALID,
 * "NAME:LINE: ..."); a malformed or unknown member is a problem of its
 * record.
 */
int annotate_json_read(FILE *stream, const char *name,
		       annotate_record_fn *visit, void *data,
		       struct olhar_error *err);

/* annotate_json_read with the members' names resolved through map (NULL:
 * none) as annotate_header_resolve does; ignored members are left out. */
int annotate_json_read_mapped(FILE *stream, const char *name,
			      const struct annotate_header_map *map,
			      annotate_record_fn *visit, void *data,
			      struct olhar_error *err);

/* ---- import and export ---- */

struct annotate_import_options {
	enum annotate_format format;
	bool skip_invalid;   /* import the good rows, report the others */
	bool create_film;    /* accept films the database does not have */
	/* Import rows identical to a live observation (or to an earlier row)
	 * instead of refusing them as duplicates. */
	bool allow_duplicates;
	/* CSV: the delimiter, ',', ';' or '\t'; 0 to take the header's. */
	char delimiter;
	/* CSV and JSON: header names mapped to columns or ignored (--map,
	 * --ignore-column); NULL for none. */
	const struct annotate_header_map *header_map;
	/* The film an ELAN document is of (required for EAF, which does not
	 * name it; refused for CSV and JSON, whose rows do). */
	const char *film;
	/* ELAN: import into film although the document's media file is not
	 * the film's. */
	bool force_media;
	/* ELAN: a record whose uuid the database has is applied to that
	 * observation as an edit (docs/annotate.md, "Edits made in ELAN"). */
	bool update;
	/* With update: told each observation changed, as "observation N
	 * (uuid U): KEY 'FROM' -> 'TO'; ..."; may be NULL. */
	void (*changed)(const char *message, void *data);
	/* Each problem of a bad row, as "NAME:LINE: column: message" (an ELAN
	 * document's: "NAME:LINE: tier T, annotation A: column: message"). */
	void (*reject)(const char *message, void *data);
	/* Told, in one line, what was read but not imported (the tiers of an
	 * ELAN document that name no olhar field); may be NULL. */
	void (*notice)(const char *message, void *data);
	/* Told, after the import is committed, of each film it created
	 * (--create-film), in the order first met; may be NULL. */
	void (*film_created)(const char *title, void *data);
	/* Called every few thousand rows with the count so far; may be NULL. */
	void (*progress)(uint64_t rows, void *data);
	void *data;
};

struct annotate_import_result {
	uint64_t rows;       /* records read */
	uint64_t imported;   /* observations added */
	uint64_t updated;    /* with update: observations changed */
	uint64_t unchanged;  /* with update: observations the same already */
	uint64_t rejected;   /* bad rows */
	/* An ELAN document's annotations that belong to no observation
	 * that could be read (a reference that resolves to nothing, a value
	 * outside every emotion annotation). */
	uint64_t annotations_rejected;
};

/*
 * Imports path ("-" is stdin) in one transaction. Every bad row is passed
 * to options->reject. Without skip_invalid one bad row means nothing is
 * imported and the result is OLHAR_INVALID; with it, the good rows are
 * committed and the result is OLHAR_OK. A uuid that the database (or an
 * earlier row) already has is a bad row: an import never overwrites. So
 * is, unless allow_duplicates, a row identical in every field to a live
 * observation or to an earlier row of the file (the message gives its
 * id or line).
 */
int annotate_import(struct db *db, const char *path,
		    const struct annotate_import_options *options,
		    struct annotate_import_result *result,
		    struct olhar_error *err);

/*
 * Writes the observations filter selects as CSV (a header, then one row
 * each) or JSON (an array, one object a line): id, uuid, every column and
 * start_frame/end_frame. Importing it into another database reproduces the
 * observations, uuids included.
 */
int annotate_export(struct db *db, const struct db_observation_filter *filter,
		    enum annotate_format format, FILE *stream,
		    struct olhar_error *err);

/*
 * Writes the live observations of film (NULL: the one film that has any)
 * as an ELAN document (EAF 3.0; docs/annotate.md, "ELAN documents"): a
 * tier per character, field and annotator, a controlled vocabulary per
 * key, one for the roles and one for the affective states, the film's
 * media file in the header. output is where the document goes (a path, or
 * "-"), for the media file's relative URL. Fails (OLHAR_INVALID) without
 * writing anything when a value holds a character XML 1.0 cannot carry.
 */
enum eaf_tiers {
	EAF_TIERS_ALL,   /* every field's tier for each character and annotator */
	EAF_TIERS_SET,   /* only those some observation sets (docs/annotate.md) */
};
/* The most observations one ELAN document holds: the export refuses a
 * film with more, and the import's limits (annotate/eaf_read.c) follow
 * from it, so that whatever the export writes the import reads. */
#define EAF_OBSERVATION_LIMIT 250000
int annotate_export_eaf(struct db *db, const char *film, const char *output,
			enum eaf_tiers tiers, FILE *stream, struct olhar_error *err);

/* Writes the observations filter selects as an aligned table: id, film,
 * start, end, character, annotator, emotion and the non-neutral values. */
int annotate_list_table(struct db *db,
			const struct db_observation_filter *filter,
			FILE *stream, struct olhar_error *err);

/* Writes every field of observation, one "name: value" line each. */
void annotate_show(const struct db_observation *observation, FILE *stream);

/* Writes the history of observation id: each earlier version with what
 * changed, then the current one. */
int annotate_history(struct db *db, int64_t id, FILE *stream,
		     struct olhar_error *err);

/* ---- aligned tables ---- */

/*
 * A table printed with aligned columns in two passes, so rows need not be
 * kept: annotate_table_measure every row, then annotate_table_print_header
 * and annotate_table_print_row every row again. Widths count UTF-8
 * characters.
 */
struct annotate_table {
	size_t columns;
	const char *const *headers;
	size_t *widths;
};
void annotate_table_init(struct annotate_table *table, size_t columns,
			 const char *const *headers);
void annotate_table_measure(struct annotate_table *table,
			    const char *const *cells);
void annotate_table_print_header(const struct annotate_table *table,
				 FILE *stream);
void annotate_table_print_row(const struct annotate_table *table,
			      const char *const *cells, FILE *stream);
void annotate_table_free(struct annotate_table *table);

/* ---- short lists as a table, CSV or JSON ---- */

/* The formats of `film list`, `annotator list`, `db stats` and the other
 * lists that take --format table|csv|json. */
enum annotate_list_format {
	ANNOTATE_LIST_TABLE,
	ANNOTATE_LIST_CSV,
	ANNOTATE_LIST_JSON,
};

/* Finds a list format by name; a usage error naming option and the
 * formats otherwise. */
int annotate_list_format_parse(const char *option, const char *text,
			       enum annotate_list_format *format,
			       struct olhar_error *err);

/* A column of a list: its name in CSV and JSON, its header in the table,
 * and whether JSON writes it as a number. */
struct annotate_record_column {
	const char *name;
	const char *header;
	bool numeric;
};

/*
 * A short list of records (films, annotators, counts), kept until
 * written. Cells are text; a NULL cell is not known (empty in CSV, null
 * in JSON, "-" in the table). layout must outlive the list.
 */
struct annotate_records;
struct annotate_records *annotate_records_new(
	size_t columns, const struct annotate_record_column *layout);
/* Adds a record: one cell per column, copied. */
void annotate_records_add(struct annotate_records *records,
			  const char *const *cells);
/* Writes every record: an aligned table, CSV with a header, or a JSON
 * array of objects. */
void annotate_records_write(const struct annotate_records *records,
			    enum annotate_list_format format, FILE *stream);
/* Writes the first record alone: "header   value" lines, CSV with a
 * header, or one JSON object. */
void annotate_records_write_one(const struct annotate_records *records,
				enum annotate_list_format format, FILE *stream);
void annotate_records_free(struct annotate_records *records);

/* ---- suggestions from an OpenFace analysis of the video ---- */

/*
 * What an OpenFace 2.x FeatureExtraction CSV file suggests for a stretch
 * of the video (docs/annotate.md, "Suggestions from OpenFace"). Each rule
 * names a key, or a key without its side, which sets both (OpenFace's
 * action units are not lateralised): brows.inner, brows.medial,
 * brows.outer, lids.upper, lids.lower, blink.rate, eyes.direction,
 * eyes.magnitude, eyes.frequency, head.pitch, head.yaw, head.roll.
 */
enum annotate_openface_rule {
	OPENFACE_BROWS_INNER,
	OPENFACE_BROWS_MEDIAL,
	OPENFACE_BROWS_OUTER,
	OPENFACE_LIDS_UPPER,
	OPENFACE_LIDS_LOWER,
	OPENFACE_BLINK_RATE,
	OPENFACE_EYES_DIRECTION,
	OPENFACE_EYES_MAGNITUDE,
	OPENFACE_EYES_FREQUENCY,
	OPENFACE_HEAD_PITCH,
	OPENFACE_HEAD_YAW,
	OPENFACE_HEAD_ROLL,
	OPENFACE_RULE_COUNT
};

/* The key word a rule prints ("brows.inner", "blink.rate"). */
const char *annotate_openface_rule_name(enum annotate_openface_rule rule);

/* The keys a rule sets (one, or both sides); returns how many. */
int annotate_openface_rule_keys(enum annotate_openface_rule rule,
				enum db_key keys[2]);

/* What one rule concluded. evidence says why (when decided) or why it
 * could not tell (when not); owned by the suggestion. */
struct annotate_openface_key {
	bool decided;
	int value;              /* index into the key's values */
	char *evidence;
};

struct annotate_openface_suggestion {
	struct annotate_openface_key rules[OPENFACE_RULE_COUNT];
	uint64_t frames;          /* frames in the stretch */
	uint64_t tracked;         /* of them, used */
	uint64_t not_tracked;     /* success = 0 */
	uint64_t low_confidence;  /* success = 1 but confidence too low */
	double tracked_seconds;   /* the time the used frames cover */
};

/*
 * Reads the frames of path between start_ms (included) and end_ms
 * (excluded; included when equal to start_ms) and fills *suggestion. The
 * frames are placed by their timestamp column, or, when fps > 0, by their
 * frame number (frame 1 at 0 s). Columns are found by name, in any order
 * and with the spaces OpenFace writes after its commas. Fails
 * (OLHAR_INVALID, "PATH:LINE: ...") for a file that is no OpenFace CSV, a
 * value that is no number, or a stretch without a tracked frame; OLHAR_IO
 * when it cannot be read. Free with annotate_openface_suggestion_free.
 */
int annotate_openface_suggest(const char *path, int64_t start_ms,
			      int64_t end_ms, double fps,
			      struct annotate_openface_suggestion *suggestion,
			      struct olhar_error *err);

/* How a file is read: fps as above; face the face_id whose lines are read
 * (FaceLandmarkVidMulti writes one line per face and frame), or -1 for a
 * file that must hold one face (several are refused, each listed with its
 * frames and time span); offset_ms added to the file's times, where a
 * clip starts in the film. */
struct annotate_openface_options {
	double fps;
	int face;
	int64_t offset_ms;
};
void annotate_openface_options_default(struct annotate_openface_options *options);

/* annotate_openface_suggest with options; annotate_openface_suggest is
 * this with the defaults (one face, no offset) and its fps. */
int annotate_openface_suggest_with(const char *path, int64_t start_ms,
				   int64_t end_ms,
				   const struct annotate_openface_options *options,
				   struct annotate_openface_suggestion *suggestion,
				   struct olhar_error *err);
void annotate_openface_suggestion_free(
	struct annotate_openface_suggestion *suggestion);

/* Appends "N of M frames used; K left out: ..." for the suggestion's
 * frames to text (a line without its end). */
void annotate_openface_frames_summary(
	const struct annotate_openface_suggestion *suggestion,
	struct strbuf *text);

/* Appends the suggestion to text as `annotate suggest` prints it: a line
 * "KEY=VALUE  evidence" per rule told, "# KEY: not told: why" per other
 * rule, and "# N of M frames used ..., S s". */
void annotate_openface_lines(const struct annotate_openface_suggestion *suggestion,
			     struct strbuf *text);

/* The value the suggestion tells for key into *value (an index into the
 * key's values); false when no rule told it. */
bool annotate_openface_value(const struct annotate_openface_suggestion *suggestion,
			     enum db_key key, int *value);

/*
 * Sets every key of fields not given (NULL) to the value the suggestion
 * tells for it (the values are the vocabulary's own strings) and appends
 * the keys it set to filled as "KEY=VALUE KEY=VALUE"; returns how many.
 */
int annotate_openface_fill(const struct annotate_openface_suggestion *suggestion,
			   struct annotate_fields *fields, struct strbuf *filled);

/* ---- the interactive form ---- */

struct annotate_form_options {
	const char *film;       /* the first scene's film, or NULL to ask */
	const char *annotator;  /* who logs, or NULL to ask once */
	bool sides;             /* ask the left and right of a key apart */
	/* An OpenFace FeatureExtraction CSV file of the film, or NULL: what
	 * it suggests for each scene becomes the keys' defaults. */
	const char *openface;
};

/*
 * Runs the form of `annotate form`: reads answers a line at a time from in
 * and writes questions to out. It asks for the annotator once (unless
 * given), then for the scene (film, start, end, character, role), then for
 * each observation the emotion, intensity, each key (a key with two sides
 * once, unless options->sides; a value's shortcut letter or first letters
 * pick it, "-" the neutral one, Enter keeps the one in brackets) and
 * notes; re-asks a bad answer with the reason. Any answer may be KEY=VALUE
 * words, which set those fields at once (all or none) and are not asked
 * again. It shows the observation and saves it when confirmed; then
 * offers another observation of the same scene (starting from this one's
 * values), a new scene, or quitting. The end of the input ends the form,
 * saving nothing half-entered. *saved counts the observations saved.
 * Fails only when the database does (OLHAR_IO).
 */
int annotate_form_run(struct db *db, FILE *in, FILE *out,
		      const struct annotate_form_options *options,
		      int *saved, struct olhar_error *err);

#endif
