/*
 * The trace reader: the per-frame CSV that `olhar generate --trace`
 * writes, parsed with libcsv (RFC 4180) a block at a time into a timeline
 * whose bands are the storyboard's actions; a row may be at most
 * VIEW_TRACE_ROW_MAX bytes, so memory does not grow with the file. Its FAP columns are the same values as the
 * FAP file's, so plot and preview treat both alike.
 */
#include <csv.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "view/internal.h"

/* The trace's columns other than the FAPs. */
enum trace_column {
	COLUMN_FRAME,
	COLUMN_TIME,
	COLUMN_ACTION,
	COLUMN_BEHAVIOUR,
	COLUMN_GAZE_X,
	COLUMN_GAZE_Y,
	COLUMN_HEAD_PITCH,
	COLUMN_HEAD_YAW,
	COLUMN_HEAD_ROLL,
	COLUMN_BLINK,
	COLUMN_TARGET,
	COLUMN_LOOK_X,
	COLUMN_LOOK_Y,
	COLUMN_NAMED_COUNT,
};

static const char *const column_names[COLUMN_NAMED_COUNT] = {
	"frame", "time_s", "action", "behaviour", "gaze_x_deg", "gaze_y_deg",
	"head_pitch", "head_yaw", "head_roll", "blink", "target", "look_x_deg",
	"look_y_deg",
};

/* The columns without which a trace cannot be shown. */
static const bool column_required[COLUMN_NAMED_COUNT] = {
	true,  true,  true,  true,  false, false, false,
	false, false, false, false, false, false,
};

/* What a header cell names: a named column or FAP n. */
struct column_role {
	int named;   /* enum trace_column, or -1 for a FAP */
	int fap;     /* 1..VIEW_FAP_COUNT for a FAP column */
};

/* The parser's state between libcsv's callbacks. */
struct trace_parse {
	const char *file_name;
	struct view_timeline *timeline;
	struct olhar_error *err;
	int status;                 /* the first failure, or OLHAR_OK */
	long row;                   /* rows completed, the header is row 0 */
	char **fields;              /* the current row's fields, owned */
	size_t field_count;
	size_t field_capacity;
	struct column_role *roles;  /* per header column */
	size_t column_count;
	int named_index[COLUMN_NAMED_COUNT]; /* column of each, or -1 */
	double first_time;          /* time_s of frame 0 */
	size_t row_bytes;           /* of the current row's fields so far */
	size_t bytes_read;          /* of the whole file so far */
};

/* The line a row starts on: rows are single lines in a trace. */
static long row_line(const struct trace_parse *parse)
{
	return parse->row + 1;
}

/* Records a failure with FILE:LINE: (only the first counts). */
static void parse_fail(struct trace_parse *parse, const char *format,
		       const char *detail_a, const char *detail_b)
{
	if (parse->status != OLHAR_OK)
		return;
	char message[1024];
	snprintf(message, sizeof message, format, detail_a, detail_b);
	parse->status = error_set(parse->err, OLHAR_INVALID, "%s:%ld: %s",
				  parse->file_name, row_line(parse), message);
}

/* libcsv's field callback: keeps a copy of the field. */
static void on_field(void *data, size_t length, void *context)
{
	struct trace_parse *parse = context;
	if (parse->field_count == parse->field_capacity) {
		parse->field_capacity = parse->field_capacity
						? parse->field_capacity * 2
						: 96;
		parse->fields = xrealloc(parse->fields, parse->field_capacity *
								sizeof *parse->fields);
	}
	char *copy = xmalloc(length + 1);
	if (length)
		memcpy(copy, data, length);
	copy[length] = '\0';
	parse->fields[parse->field_count++] = copy;
	parse->row_bytes += length + 1;
}

/* Reads "fapN" into *fap; false when name is not a FAP column. */
static bool fap_column(const char *name, int *fap)
{
	if (strncmp(name, "fap", 3) != 0 || name[3] < '1' || name[3] > '9')
		return false;
	char *end = NULL;
	long number = strtol(name + 3, &end, 10);
	if (*end != '\0' || number < 1 || number > VIEW_FAP_COUNT)
		return false;
	*fap = (int)number;
	return true;
}

/* Maps the header row's names to roles. */
static void read_header(struct trace_parse *parse)
{
	for (int i = 0; i < COLUMN_NAMED_COUNT; i++)
		parse->named_index[i] = -1;
	parse->column_count = parse->field_count;
	parse->roles = xcalloc(parse->field_count, sizeof *parse->roles);
	for (size_t column = 0; column < parse->field_count; column++) {
		const char *name = parse->fields[column];
		/* The generator writes no BOM, but a spreadsheet may add one. */
		if (column == 0 && strncmp(name, "\xEF\xBB\xBF", 3) == 0)
			name += 3;
		struct column_role *role = &parse->roles[column];
		role->named = -1;
		for (int i = 0; i < COLUMN_NAMED_COUNT; i++)
			if (strcmp(name, column_names[i]) == 0)
				role->named = i;
		if (role->named >= 0) {
			if (parse->named_index[role->named] >= 0)
				parse_fail(parse, "header: column '%s' appears twice%s",
					   name, "");
			parse->named_index[role->named] = (int)column;
			continue;
		}
		if (fap_column(name, &role->fap)) {
			if (parse->timeline->gives[role->fap])
				parse_fail(parse, "header: column '%s' appears twice%s",
					   name, "");
			view_timeline_use_fap(parse->timeline, role->fap);
			continue;
		}
		struct strbuf hint = {0};
		char shown[QUOTED_SIZE];
		suggestion_append(&hint, name, column_names, COLUMN_NAMED_COUNT);
		parse_fail(parse,
			   "header: unknown column %s; a trace has frame, time_s, "
			   "action, behaviour, gaze_x_deg, gaze_y_deg, head_pitch, "
			   "head_yaw, head_roll, blink, target, look_x_deg, "
			   "look_y_deg and fap1..fap68%s",
			   text_quoted(name, shown), hint.data ? hint.data : "");
		strbuf_free(&hint);
	}
	for (int i = 0; i < COLUMN_NAMED_COUNT; i++)
		if (column_required[i] && parse->named_index[i] < 0)
			parse_fail(parse, "header: no '%s' column%s", column_names[i],
				   "; a trace starts frame,time_s,action,behaviour");
}

/* Reads a whole number (the frame column). */
static bool read_long(const char *text, long *value)
{
	char *end = NULL;
	errno = 0;
	long parsed = strtol(text, &end, 10);
	if (text[0] == '\0' || *end != '\0' || errno == ERANGE)
		return false;
	*value = parsed;
	return true;
}

/* Reads a finite decimal number. */
static bool read_double(const char *text, double *value)
{
	return decimal_parse(text, value);
}

/*
 * Checks time_s against the frame rate. Frame 0 gives the start, frame 1
 * the rate (a whole number, as FAP files have), every later frame must
 * fall on frame / fps within a hundredth of a frame.
 */
static void check_time(struct trace_parse *parse, long frame, double time)
{
	struct view_timeline *timeline = parse->timeline;
	char found[64];
	snprintf(found, sizeof found, "%g", time);
	if (frame == 0) {
		parse->first_time = time;
		return;
	}
	if (frame == 1) {
		double step = time - parse->first_time;
		double fps = step > 0 ? 1.0 / step : 0;
		if (!(fps >= 0.5) || fps > 1000.5 ||
		    fabs(fps - floor(fps + 0.5)) > 0.01 * fps)
			parse_fail(parse,
				   "time_s: %s after frame 0 does not give a whole "
				   "frame rate from 1 to 1000 fps%s", found, "");
		else
			timeline->fps = (int)floor(fps + 0.5);
		return;
	}
	if (timeline->fps <= 0)
		return;
	double expected = parse->first_time + (double)frame / timeline->fps;
	if (fabs(time - expected) * timeline->fps > 0.01) {
		char wanted[96];
		snprintf(wanted, sizeof wanted, "frame %ld at %d fps is at %g s",
			 frame, timeline->fps, expected);
		parse_fail(parse, "time_s: %s; %s", found, wanted);
	}
}

/* Checks one data row and appends its frame. */
static void read_row(struct trace_parse *parse)
{
	struct view_timeline *timeline = parse->timeline;
	if (parse->field_count != parse->column_count) {
		char found[32], wanted[32];
		snprintf(found, sizeof found, "%zu", parse->field_count);
		snprintf(wanted, sizeof wanted, "%zu", parse->column_count);
		parse_fail(parse, "%s fields; the header has %s columns", found,
			   wanted);
		return;
	}
	long frame = -1;
	const char *frame_text = parse->fields[parse->named_index[COLUMN_FRAME]];
	if (!read_long(frame_text, &frame) || frame != timeline->frames_offered) {
		char wanted[32];
		snprintf(wanted, sizeof wanted, "%ld", timeline->frames_offered);
		char shown[QUOTED_SIZE];
		parse_fail(parse,
			   "frame: %s; expected %s (one row per frame, in order)",
			   text_quoted(frame_text, shown), wanted);
		return;
	}
	int32_t values[VIEW_FAP_COUNT + 1] = { 0 };
	int target = -1; /* 1 mutual, 0 away, -1 no column */
	for (size_t column = 0; column < parse->column_count; column++) {
		const struct column_role *role = &parse->roles[column];
		const char *text = parse->fields[column];
		double number;
		long whole;
		char shown[QUOTED_SIZE];
		text_quoted(text, shown);
		if (role->named < 0) {
			if (!read_long(text, &whole) || whole < INT32_MIN ||
			    whole > INT32_MAX) {
				char name[16];
				snprintf(name, sizeof name, "fap%d", role->fap);
				parse_fail(parse, "%s: %s is not an integer", name,
					   shown);
				return;
			}
			values[role->fap] = (int32_t)whole;
		} else if (role->named == COLUMN_TIME) {
			if (!read_double(text, &number)) {
				parse_fail(parse,
					   "time_s: %s is not a decimal number%s",
					   shown, "");
				return;
			}
			check_time(parse, frame, number);
		} else if (role->named == COLUMN_TARGET) {
			if (strcmp(text, "mutual") != 0 && strcmp(text, "away") != 0) {
				parse_fail(parse, "target: %s; allowed: mutual, "
					   "away%s", shown, "");
				return;
			}
			target = strcmp(text, "mutual") == 0;
		} else if (role->named >= COLUMN_GAZE_X &&
			   !read_double(text, &number)) {
			parse_fail(parse, "%s: %s is not a decimal number",
				   column_names[role->named], shown);
			return;
		}
	}
	if (!utf8_valid(parse->fields[parse->named_index[COLUMN_ACTION]],
			strlen(parse->fields[parse->named_index[COLUMN_ACTION]])) ||
	    !utf8_valid(parse->fields[parse->named_index[COLUMN_BEHAVIOUR]],
			strlen(parse->fields[parse->named_index[COLUMN_BEHAVIOUR]]))) {
		parse_fail(parse, "action: not UTF-8 text%s%s", "", "");
		return;
	}
	struct olhar_error refused;
	error_clear(&refused);
	if (view_timeline_add_frame(timeline, values,
				    parse->fields[parse->named_index[COLUMN_ACTION]],
				    parse->fields[parse->named_index[COLUMN_BEHAVIOUR]],
				    &refused) &&
	    parse->status == OLHAR_OK) {
		parse->status = error_set(parse->err, refused.status, "%s",
					  refused.message);
		return;
	}
	if (target >= 0)
		view_timeline_note_target(timeline, target == 1);
}

/* Frees the current row's fields. */
static void clear_row(struct trace_parse *parse)
{
	for (size_t i = 0; i < parse->field_count; i++)
		free(parse->fields[i]);
	parse->field_count = 0;
}

/* libcsv's row callback. */
static void on_row(int terminator, void *context)
{
	(void)terminator;
	struct trace_parse *parse = context;
	if (parse->status == OLHAR_OK) {
		if (parse->row == 0)
			read_header(parse);
		else
			read_row(parse);
	}
	clear_row(parse);
	parse->row_bytes = 0;
	parse->row++;
}

/* The timeline's name: the file's base name without ".csv". */
static char *trace_name(const char *file_name)
{
	if (strcmp(file_name, "-") == 0)
		return xstrdup("stdin");
	char *name = path_stem(file_name, ".csv");
	for (char *c = name; *c; c++)
		if ((unsigned char)*c <= ' ')
			*c = '_';
	return name;
}

/* The size of the blocks read from the file. */
#define READ_BLOCK 65536

/* Feeds the file to libcsv a block at a time; stops at the first problem
 * or at a row too long. */
static void parse_blocks(struct trace_parse *parse, struct csv_parser *csv,
			 struct view_input *input)
{
	char *block = xmalloc(READ_BLOCK);
	size_t got;
	while (parse->status == OLHAR_OK &&
	       (got = view_input_read(input, block, READ_BLOCK)) > 0) {
		parse->bytes_read += got;
		if (csv_parse(csv, block, got, on_field, on_row, parse) != got) {
			if (parse->status == OLHAR_OK)
				parse->status = error_set(parse->err, OLHAR_INVALID,
							  "%s:%ld: not valid CSV (%s)",
							  parse->file_name, row_line(parse),
							  csv_strerror(csv_error(csv)));
			break;
		}
		/* libcsv keeps the field it is reading; the row's fields so
		 * far are copied. Either too long stops the reading. */
		if (parse->status == OLHAR_OK &&
		    (csv_get_buffer_size(csv) > (size_t)VIEW_TRACE_ROW_MAX ||
		     parse->row_bytes > (size_t)VIEW_TRACE_ROW_MAX)) {
			char limit[32];
			snprintf(limit, sizeof limit, "%ld", VIEW_TRACE_ROW_MAX);
			parse_fail(parse, "the row is longer than %s bytes; a trace's "
				   "rows are short%s", limit, "");
		}
	}
	free(block);
}

int view_trace_read(const char *file_name, struct view_input *input,
		    struct view_timeline *timeline, struct olhar_error *err)
{
	char *name = trace_name(file_name);
	view_timeline_set_name(timeline, name);
	free(name);
	struct trace_parse parse = { 0 };
	parse.file_name = file_name;
	parse.timeline = timeline;
	parse.err = err;
	parse.status = OLHAR_OK;
	struct csv_parser csv;
	csv_init(&csv, CSV_STRICT | CSV_STRICT_FINI);
	parse_blocks(&parse, &csv, input);
	if (parse.status == OLHAR_OK && input->error)
		parse.status = error_set(err, OLHAR_IO, "%s: read failed: %s",
					 file_name, strerror(input->error));
	if (parse.status == OLHAR_OK && parse.bytes_read == 0)
		parse.status = error_set(err, OLHAR_INVALID,
					 "%s: empty file; a trace starts with the header "
					 "frame,time_s,action,behaviour,...", file_name);
	if (parse.status == OLHAR_OK && csv_fini(&csv, on_field, on_row, &parse) != 0 &&
	    parse.status == OLHAR_OK)
		parse.status = error_set(err, OLHAR_INVALID, "%s:%ld: not valid CSV (%s)",
					 file_name, row_line(&parse),
					 csv_strerror(csv_error(&csv)));
	csv_free(&csv);
	clear_row(&parse);
	free(parse.fields);
	free(parse.roles);
	if (parse.status == OLHAR_OK && parse.row <= 1)
		parse.status = error_set(err, OLHAR_INVALID,
					 "%s: the trace has a header but no frame",
					 file_name);
	if (parse.status == OLHAR_OK && timeline->fps <= 0)
		parse.status = error_set(err, OLHAR_INVALID,
					 "%s: one frame only; a trace needs two to "
					 "tell its frame rate", file_name);
	return parse.status;
}

int view_trace_parse(const char *file_name, const char *text, size_t length,
		     struct view_timeline *timeline, struct olhar_error *err)
{
	view_timeline_init(timeline, NULL, 0);
	struct view_input input = { text, length, NULL, 0 };
	int status = view_trace_read(file_name, &input, timeline, err);
	if (status != OLHAR_OK)
		view_timeline_free(timeline);
	return status;
}
