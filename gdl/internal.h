/*
 * gdl/internal.h: what the files of gdl/ share among themselves. Private
 * to the module: other modules include gdl/gdl.h only.
 *
 * Loading goes in three steps, each in its own file:
 *   sandbox.c   runs the chunk in a closed Lua state and copies every
 *               global it assigned into the plain C value tree below;
 *   scan.c      reads the source text for what Lua forgets (a key given
 *               twice in one table constructor) and the leading comment;
 *   validate.c  turns the value tree into the structs of gdl.h, reporting
 *               every problem with its key path.
 * load.c drives them; emit.c writes the canonical text back.
 */
#ifndef OLHAR_GDL_INTERNAL_H
#define OLHAR_GDL_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>

#include "gdl/gdl.h"

/* ---- the value tree: a Lua value copied out of the sandbox ---- */

enum gdl_value_type {
	GDL_VALUE_BOOLEAN,
	GDL_VALUE_NUMBER,
	GDL_VALUE_STRING,
	GDL_VALUE_TABLE,
	GDL_VALUE_REFUSED, /* something GDL does not allow; `string` says
	                      what ("a function", "a string that is not
	                      valid UTF-8", ...) */
};

struct gdl_entry;

/*
 * One value. A table keeps its sequence part (keys 1..sequence_length)
 * first, in order, then its other entries sorted by key (numbers before
 * strings), so that every walk over it is deterministic.
 */
struct gdl_value {
	enum gdl_value_type type;
	bool boolean;
	double number;
	bool integer;              /* the number was a Lua integer */
	char *string;              /* owned; NUL-terminated */
	size_t string_length;
	size_t sequence_length;    /* table: entries[0..n-1] are keys 1..n */
	size_t count;              /* table: all entries */
	struct gdl_entry *entries; /* owned */
};

struct gdl_entry {
	struct gdl_value key;      /* never a table */
	struct gdl_value value;
};

/* Frees what value owns (not value itself) and zeroes it. */
void gdl_value_clear(struct gdl_value *value);

/* Finds the entry whose key is the string name; NULL when absent. */
const struct gdl_value *gdl_table_field(const struct gdl_value *table,
					const char *name);

/* ---- the sandbox ---- */

/* The globals a GDL file may assign, in this order (that of enum
 * gdl_document_kind). */
enum gdl_global {
	GDL_GLOBAL_ANIMATION,
	GDL_GLOBAL_STORYBOARD,
	GDL_GLOBAL_FACE,
	GDL_GLOBAL_STUDY,
};
#define GDL_GLOBAL_COUNT 4
#define GDL_UNKNOWN_GLOBALS_KEPT 8

/*
 * The work a chunk may do (docs/gdl.md §5): how many Lua instructions it
 * may run, how many bytes the allocator may hand it over the whole run
 * (freed or not: building a string piece by piece copies it each time),
 * and how much CPU time it may take, whatever it spends it on (a
 * comparison of long strings is one instruction). The count hook runs
 * every GDL_HOOK_INTERVAL instructions. Past any of them a file is
 * refused.
 */
#define GDL_INSTRUCTION_BUDGET 1000000
#define GDL_ALLOCATION_BUDGET (32u * 1024u * 1024u)
#define GDL_TIME_BUDGET_MS 500
#define GDL_HOOK_INTERVAL 4

/* How deep and how many the values a chunk leaves may be. */
#define GDL_MAX_DEPTH 32
#define GDL_MAX_VALUES 65536
#define GDL_MAX_STRING 1024

/* What running a chunk left behind. */
struct gdl_run {
	/* A syntax or run-time error stops everything: its line (0 when Lua
	 * cannot tell) and message, already in olhar's words. */
	bool failed;
	int error_line;
	char error[1536];

	/* The work the chunk did: instructions (counted in steps of
	 * GDL_HOOK_INTERVAL), bytes handed out in all, the most held at
	 * once, and the CPU seconds of the whole run (loading included). */
	unsigned long long instructions;
	size_t allocated, peak;
	double seconds;

	/* Every assignment to Animation, Storyboard and Face: how many, and
	 * the lines of the first two. values[] holds the last value. */
	int assignments[GDL_GLOBAL_COUNT];
	int first_line[GDL_GLOBAL_COUNT], second_line[GDL_GLOBAL_COUNT];
	struct gdl_value values[GDL_GLOBAL_COUNT];

	/* Assignments to any other global (kept up to a few): the name when
	 * it is a Lua name of at most 63 bytes, else "" and its quoted form
	 * (text_quoted) or what its key was ("a number key"). */
	size_t unknown_count;
	char unknown_names[GDL_UNKNOWN_GLOBALS_KEPT][64];
	char unknown_shown[GDL_UNKNOWN_GLOBALS_KEPT][QUOTED_SIZE];
	int unknown_lines[GDL_UNKNOWN_GLOBALS_KEPT];

	/* The copying stopped at a limit. */
	bool too_deep, too_many;
};

/* Runs the chunk (text, length bytes) in a fresh sandbox and copies out
 * what it assigned. Always fills *run (free with gdl_run_clear). */
void gdl_sandbox_run(const char *text, size_t length, struct gdl_run *run);
void gdl_run_clear(struct gdl_run *run);

/*
 * Copies the value at index of any Lua state into out with the sandbox's
 * rules (raw reads, data types only, depth and size limits, inside a
 * protected call). Used by the loader and by the tests, which can push
 * what no GDL chunk can make (a userdata). OLHAR_OK, or OLHAR_IO when Lua
 * failed (out is then empty).
 */
struct lua_State;
int gdl_copy_lua_value(struct lua_State *L, int index, struct gdl_value *out,
		       struct gdl_run *run);

/* ---- problems ---- */

/* Where problems go while one file is checked. */
struct gdl_report {
	const char *name;              /* the file's name in messages */
	struct gdl_problems *problems;
};

/* Adds "NAME:LINE: message" (line > 0) or "NAME: message". */
void gdl_report_line(struct gdl_report *report, int line, const char *format,
		     ...) __attribute__((format(printf, 3, 4)));
/* Adds "NAME: PATH: message". */
void gdl_report_path(struct gdl_report *report, const char *path,
		     const char *format, ...)
	__attribute__((format(printf, 3, 4)));

/* Appends a short, printable description of a value to buf: a number as
 * written, a string quoted (strbuf_append_quoted: escaped, cut after 80
 * characters), "a table", ... */
void gdl_describe_value(const struct gdl_value *value, struct strbuf *buf);

/* ---- the source scan ---- */

/* Reports every key written twice in one table constructor. */
void gdl_scan_duplicate_keys(const char *text, size_t length,
			     struct gdl_report *report);

/* ---- validation (validate.c; the study's in study.c) ---- */

/* Key paths: "parent.key" and "parent[index]" (new strings the caller
 * frees). */
char *gdl_path_key(const char *parent, const char *key);
char *gdl_path_index(const char *parent, size_t index);

/* Appends "; did you mean 'X'?" for word among names, knowing the OCR
 * slips of printed scripts ("1" for "l", "0" for "o"). */
void gdl_suggest(struct strbuf *buf, const char *word,
		 const char *const *names, size_t count);

/* Appends the names as "a", "b" or "c" (quoted). */
void gdl_append_quoted_names(struct strbuf *buf, const char *const *names,
			     size_t count);

/* Reports that value is not what was expected ("a number", ...). */
void gdl_report_type(struct gdl_report *report, const char *path,
		     const char *expected, const struct gdl_value *value);

/* Typed reads: each returns true and fills its output when value is what
 * is wanted, else reports why at path and returns false. `what` names the
 * value in messages. A name is one of names[0..count); a number is finite
 * and in [minimum, maximum] (`unit` follows the range in messages); a
 * text is a non-empty string (pointing into the value). */
bool gdl_expect_table(struct gdl_report *report, const char *path,
		      const struct gdl_value *value, const char *what);
bool gdl_read_name(struct gdl_report *report, const char *path,
		   const struct gdl_value *value, const char *what,
		   const char *const *names, size_t count, int *index);
bool gdl_read_number(struct gdl_report *report, const char *path,
		     const struct gdl_value *value, const char *what,
		     double minimum, double maximum, const char *unit,
		     double *number);
bool gdl_read_text(struct gdl_report *report, const char *path,
		   const struct gdl_value *value, const char *what,
		   const char **text);

/* Reports every entry of table whose key is not among allowed (and every
 * positional value, unless sequence_allowed); gdl_check_keys allows no
 * positional value. gdl_check_no_keys reports every keyed entry of a table
 * that should be a plain list described by shape. */
void gdl_check_keys_of(struct gdl_report *report, const char *path,
		       const struct gdl_value *table,
		       const char *const *allowed, size_t count,
		       bool sequence_allowed);
void gdl_check_keys(struct gdl_report *report, const char *path,
		    const struct gdl_value *table, const char *const *allowed,
		    size_t count);
void gdl_check_no_keys(struct gdl_report *report, const char *path,
		       const struct gdl_value *table, const char *shape);


void gdl_validate_expression(const struct gdl_value *value,
			     struct gdl_report *report,
			     struct gdl_expression *expression);
void gdl_validate_storyboard(const struct gdl_value *value,
			     struct gdl_report *report,
			     struct gdl_storyboard *storyboard);
void gdl_validate_face(const struct gdl_value *value,
		       struct gdl_report *report, struct gdl_face *face);
void gdl_validate_study(const struct gdl_value *value,
			struct gdl_report *report, struct gdl_study *study);

/* A study's language = "pt-BR" and texts = { key = "...", ... }
 * (study_texts.c): unknown languages, keys and placeholders reported. */
void gdl_read_study_language(struct gdl_report *report, const char *path,
			     const struct gdl_value *value, struct gdl_study *study);
void gdl_read_study_texts(struct gdl_report *report, const char *path,
			  const struct gdl_value *value, struct gdl_study *study);

/* ---- emission (emit.c; the study's in study.c) ---- */

/* Appends a float in the canonical style (gdl_format_number, as_float),
 * and a Lua string literal in double quotes. */
void gdl_emit_number(struct strbuf *buf, double value);
void gdl_emit_string(struct strbuf *buf, const char *text);

/* Frees what a study owns and zeroes it. */
void gdl_study_free(struct gdl_study *study);

/* Appends Study = { ... } in the canonical form. */
void gdl_emit_study(struct strbuf *buf, const struct gdl_study *study);

/* ---- names (names.c) ---- */

/* Name tables indexed by their enums, for validation and emission. */
extern const char *const gdl_side_names[3];
extern const char *const gdl_brow_movement_names[2];
extern const char *const gdl_lid_movement_names[2];
extern const char *const gdl_blink_names[3];
extern const char *const gdl_humidity_names[3];
extern const char *const gdl_pupil_names[3];
extern const char *const gdl_mouth_names[3];
extern const char *const gdl_mode_names[2];
extern const char *const gdl_behaviour_names[GDL_BEHAVIOUR_KIND_COUNT];

/* The face profile's fields: name and offset of each double in struct
 * gdl_face, in the order the emitter writes them. */
struct gdl_face_field {
	const char *name;
	size_t offset;
};
extern const struct gdl_face_field gdl_face_fields[];
#define GDL_FACE_FIELD_COUNT 19

#endif
