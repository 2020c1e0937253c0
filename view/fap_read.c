/*
 * The strict FAP file reader: every rule of docs/generate.md, "The FAP file", so that what
 * plot and preview show is exactly what Xface or Greta would play, and a
 * malformed file is refused with FILE:LINE: and what was expected. It
 * reads the file a block at a time, one line at a time, so its memory does
 * not grow with the file.
 */
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "view/internal.h"

/* The largest frame rate and frame count a header may announce: a day at
 * 1000 fps is far beyond any animation olhar writes. */
#define MAX_FPS 1000
#define MAX_FRAMES 100000000L

/* The size of the blocks read from the file. */
#define READ_BLOCK 65536

/* Reads the file one LF-terminated line at a time. */
struct line_reader {
	const char *file_name;
	struct view_input *input;
	char block[READ_BLOCK];
	size_t start, end;    /* the unread bytes of block */
	char line[VIEW_FAP_LINE_MAX + 1];
	long number;          /* the line last returned, from 1 */
};

size_t view_input_read(struct view_input *input, char *buffer, size_t size)
{
	if (input->ahead_length > 0) {
		size_t count = input->ahead_length < size ? input->ahead_length : size;
		memcpy(buffer, input->ahead, count);
		input->ahead += count;
		input->ahead_length -= count;
		return count;
	}
	if (input->stream == NULL)
		return 0;
	size_t got = fread(buffer, 1, size, input->stream);
	if (got == 0 && ferror(input->stream))
		input->error = errno ? errno : EIO;
	return got;
}

/* True when unread bytes are left (reading a block when needed). */
static bool bytes_left(struct line_reader *reader)
{
	if (reader->start < reader->end)
		return true;
	reader->start = 0;
	reader->end = view_input_read(reader->input, reader->block, READ_BLOCK);
	return reader->end > 0;
}

/* The failure of a read (OLHAR_IO), as next_line returns it. */
static int read_failed(struct line_reader *reader, struct olhar_error *err)
{
	error_set(err, OLHAR_IO, "%s: read failed: %s", reader->file_name,
		  strerror(reader->input->error));
	return -OLHAR_IO;
}

/*
 * Takes the next line (without its LF) into *line and *line_length.
 * Returns 1 for a line, 0 at the end of the file, or a status's negation
 * with err set: a read error (OLHAR_IO), or OLHAR_INVALID for a line
 * without its final LF, a NUL, a CR, a blank line or one too long.
 */
static int next_line(struct line_reader *reader, const char **line,
		     size_t *line_length, struct olhar_error *err)
{
	if (!bytes_left(reader))
		return reader->input->error ? read_failed(reader, err) : 0;
	reader->number++;
	size_t count = 0;
	bool ended = false;
	while (!ended) {
		if (!bytes_left(reader)) {
			if (reader->input->error)
				return read_failed(reader, err);
			error_set(err, OLHAR_INVALID,
				  "%s:%ld: the last line has no final newline; a FAP "
				  "file ends with one LF", reader->file_name,
				  reader->number);
			return -OLHAR_INVALID;
		}
		const char *start = reader->block + reader->start;
		size_t left = reader->end - reader->start;
		const char *end = memchr(start, '\n', left);
		size_t take = end ? (size_t)(end - start) : left;
		if (count + take > VIEW_FAP_LINE_MAX) {
			error_set(err, OLHAR_INVALID,
				  "%s:%ld: the line is longer than %d bytes; no line "
				  "of a FAP file is", reader->file_name, reader->number,
				  VIEW_FAP_LINE_MAX);
			return -OLHAR_INVALID;
		}
		memcpy(reader->line + count, start, take);
		count += take;
		reader->start += take + (end ? 1 : 0);
		ended = end != NULL;
	}
	reader->line[count] = '\0';
	if (memchr(reader->line, '\0', count)) {
		error_set(err, OLHAR_INVALID, "%s:%ld: NUL byte; a FAP file is text",
			  reader->file_name, reader->number);
		return -OLHAR_INVALID;
	}
	if (memchr(reader->line, '\r', count)) {
		error_set(err, OLHAR_INVALID,
			  "%s:%ld: CR in the line; FAP files have LF line ends only",
			  reader->file_name, reader->number);
		return -OLHAR_INVALID;
	}
	if (count == 0) {
		error_set(err, OLHAR_INVALID,
			  "%s:%ld: blank line; a FAP file has none",
			  reader->file_name, reader->number);
		return -OLHAR_INVALID;
	}
	*line = reader->line;
	*line_length = count;
	return 1;
}

/* Reads a whole number of digits only (no sign) into *value; false when
 * the text is not one or exceeds maximum. */
static bool parse_count(const char *text, size_t length, long maximum,
			long *value)
{
	if (length == 0 || length > 12)
		return false;
	long parsed = 0;
	for (size_t i = 0; i < length; i++) {
		if (text[i] < '0' || text[i] > '9')
			return false;
		parsed = parsed * 10 + (text[i] - '0');
	}
	if (parsed > maximum)
		return false;
	*value = parsed;
	return true;
}

/* Reads an optionally negative integer within int32 range. */
static bool parse_value(const char *text, size_t length, int32_t *value)
{
	bool negative = length > 0 && text[0] == '-';
	size_t digits = negative ? 1 : 0;
	if (length <= digits || length - digits > 10)
		return false;
	long long parsed = 0;
	for (size_t i = digits; i < length; i++) {
		if (text[i] < '0' || text[i] > '9')
			return false;
		parsed = parsed * 10 + (text[i] - '0');
	}
	if (negative)
		parsed = -parsed;
	if (parsed < INT32_MIN || parsed > INT32_MAX)
		return false;
	*value = (int32_t)parsed;
	return true;
}

/*
 * Splits line at single spaces into at most max_fields fields (start and
 * length of each). Returns the field count, or -1 when a field is empty
 * (a leading, trailing or double space); max_fields + 1 when there are
 * more fields than max_fields.
 */
static int split_fields(const char *line, size_t length, const char **starts,
			size_t *lengths, int max_fields)
{
	int count = 0;
	size_t field_start = 0;
	for (size_t i = 0; i <= length; i++) {
		if (i < length && line[i] != ' ')
			continue;
		if (i == field_start)
			return -1;
		if (count == max_fields)
			return max_fields + 1;
		starts[count] = line + field_start;
		lengths[count] = i - field_start;
		count++;
		field_start = i + 1;
	}
	return count;
}

/* True when name is a valid NAME: UTF-8 without whitespace or controls. */
static bool name_acceptable(const char *name, size_t length)
{
	for (size_t i = 0; i < length; i++)
		if ((unsigned char)name[i] <= ' ' || name[i] == 0x7f)
			return false;
	return utf8_valid(name, length);
}

/* Parses the header line into a fresh timeline. */
static int parse_header(struct line_reader *reader, const char *line,
			size_t length, struct view_timeline *timeline,
			long *frame_count, struct olhar_error *err)
{
	const char *starts[5];
	size_t lengths[5];
	int count = split_fields(line, length, starts, lengths, 4);
	if (count != 4)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: header: expected '2.1 NAME FPS NFRAMES' "
				 "(four fields, single spaces)",
				 reader->file_name, reader->number);
	if (lengths[0] != 3 || memcmp(starts[0], "2.1", 3) != 0)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: header: version '%.*s'; allowed: 2.1",
				 reader->file_name, reader->number,
				 (int)(lengths[0] > 32 ? 32 : lengths[0]), starts[0]);
	if (!name_acceptable(starts[1], lengths[1]))
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: header: NAME must be UTF-8 text without "
				 "control characters", reader->file_name,
				 reader->number);
	long fps = 0;
	if (!parse_count(starts[2], lengths[2], MAX_FPS, &fps) || fps < 1)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: header: FPS '%.*s' is not a whole number "
				 "from 1 to %d", reader->file_name, reader->number,
				 (int)(lengths[2] > 32 ? 32 : lengths[2]), starts[2],
				 MAX_FPS);
	if (!parse_count(starts[3], lengths[3], MAX_FRAMES, frame_count))
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: header: NFRAMES '%.*s' is not a whole "
				 "number from 1 to %ld", reader->file_name,
				 reader->number,
				 (int)(lengths[3] > 32 ? 32 : lengths[3]), starts[3],
				 MAX_FRAMES);
	if (*frame_count == 0)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: header: NFRAMES is 0; there is no frame "
				 "to show", reader->file_name, reader->number);
	char *name = xmalloc(lengths[1] + 1);
	memcpy(name, starts[1], lengths[1]);
	name[lengths[1]] = '\0';
	view_timeline_set_name(timeline, name);
	timeline->fps = (int)fps;
	free(name);
	return OLHAR_OK;
}

/* Checks a mask line's shape and reads its flags into mask[1..68]. */
static int parse_mask(struct line_reader *reader, const char *line,
		      size_t length, bool *mask, struct olhar_error *err)
{
	size_t flag = 0;
	for (size_t i = 0; i < length; i++) {
		if (i % 2 == 1) {
			if (line[i] != ' ')
				return error_set(err, OLHAR_INVALID,
						 "%s:%ld: mask: expected a single "
						 "space after flag %zu, found '%c'",
						 reader->file_name, reader->number,
						 flag, line[i]);
			continue;
		}
		if (line[i] != '0' && line[i] != '1')
			return error_set(err, OLHAR_INVALID,
					 "%s:%ld: mask: flag %zu is '%c'; allowed: "
					 "0 or 1", reader->file_name,
					 reader->number, flag + 1, line[i]);
		flag++;
		if (flag <= VIEW_FAP_COUNT)
			mask[flag] = line[i] == '1';
	}
	if (length % 2 == 0)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: mask: ends with a space; flags are "
				 "separated by single spaces", reader->file_name,
				 reader->number);
	if (flag != VIEW_FAP_COUNT)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: mask: %zu flags; a FAP mask has exactly "
				 "%d, single spaces between them",
				 reader->file_name, reader->number, flag,
				 VIEW_FAP_COUNT);
	for (int fap = 1; fap <= 2; fap++)
		if (mask[fap])
			return error_set(err, OLHAR_INVALID,
					 "%s:%ld: mask: FAP %d is masked; FAPs 1 "
					 "and 2 are never masked (readers disagree "
					 "on their arity)", reader->file_name,
					 reader->number, fap);
	return OLHAR_OK;
}

/* Reads a value line: the frame number, then one integer per masked FAP. */
static int parse_values(struct line_reader *reader, const char *line,
			size_t length, const bool *mask, long frame,
			int32_t *values, struct olhar_error *err)
{
	const char *starts[VIEW_FAP_COUNT + 2];
	size_t lengths[VIEW_FAP_COUNT + 2];
	int count = split_fields(line, length, starts, lengths,
				 VIEW_FAP_COUNT + 1);
	if (count < 0)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: values: empty field; fields are "
				 "separated by single spaces",
				 reader->file_name, reader->number);
	long number = -1;
	if (!parse_count(starts[0], lengths[0], MAX_FRAMES, &number) ||
	    number != frame)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: values: frame number '%.*s'; expected "
				 "%ld (frames are numbered 0..N-1 in order)",
				 reader->file_name, reader->number,
				 (int)(lengths[0] > 32 ? 32 : lengths[0]), starts[0],
				 frame);
	int masked = 0;
	for (int fap = 1; fap <= VIEW_FAP_COUNT; fap++)
		masked += mask[fap];
	if (count - 1 != masked)
		return error_set(err, OLHAR_INVALID,
				 "%s:%ld: values: frame %ld has %s%d values; its "
				 "mask sets %d FAPs", reader->file_name,
				 reader->number, frame,
				 count > VIEW_FAP_COUNT + 1 ? "more than " : "",
				 count > VIEW_FAP_COUNT + 1 ? VIEW_FAP_COUNT
							    : count - 1,
				 masked);
	int field = 1;
	for (int fap = 1; fap <= VIEW_FAP_COUNT; fap++) {
		if (!mask[fap])
			continue;
		if (!parse_value(starts[field], lengths[field], &values[fap]))
			return error_set(err, OLHAR_INVALID,
					 "%s:%ld: values: FAP %d is '%.*s'; FAP "
					 "values are integers", reader->file_name,
					 reader->number, fap,
					 (int)(lengths[field] > 32 ? 32 : lengths[field]),
					 starts[field]);
		field++;
	}
	return OLHAR_OK;
}

/* Reads the frames after the header into timeline. */
static int parse_frames(struct line_reader *reader, long frame_count,
			struct view_timeline *timeline, struct olhar_error *err)
{
	bool first_mask[VIEW_FAP_COUNT + 1] = { false };
	bool mask[VIEW_FAP_COUNT + 1];
	int32_t values[VIEW_FAP_COUNT + 1];
	for (long frame = 0; frame < frame_count; frame++) {
		const char *line;
		size_t length;
		for (int part = 0; part < 2; part++) {
			int got = next_line(reader, &line, &length, err);
			if (got < 0)
				return -got;
			if (got == 0)
				return error_set(err, OLHAR_INVALID,
						 "%s:%ld: the file ends after %ld of "
						 "the %ld frames its header announces",
						 reader->file_name, reader->number + 1,
						 frame, frame_count);
			int status;
			if (part == 0) {
				memset(mask, 0, sizeof mask);
				status = parse_mask(reader, line, length, mask, err);
			} else {
				memset(values, 0, sizeof values);
				status = parse_values(reader, line, length, mask,
						      frame, values, err);
			}
			if (status != OLHAR_OK)
				return status;
		}
		if (frame == 0) {
			memcpy(first_mask, mask, sizeof mask);
			for (int fap = 1; fap <= VIEW_FAP_COUNT; fap++)
				if (mask[fap])
					view_timeline_use_fap(timeline, fap);
		} else {
			for (int fap = 1; fap <= VIEW_FAP_COUNT; fap++)
				if (mask[fap] != first_mask[fap])
					return error_set(err, OLHAR_INVALID,
							 "%s:%ld: mask: FAP %d is %d "
							 "here and %d in frame 0; the "
							 "mask is the same on every frame",
							 reader->file_name,
							 reader->number - 1, fap,
							 mask[fap], first_mask[fap]);
		}
		if (view_timeline_add_frame(timeline, values, NULL, NULL, err))
			return err->status;
	}
	return OLHAR_OK;
}

int view_fap_read(const char *file_name, struct view_input *input,
		  struct view_timeline *timeline, struct olhar_error *err)
{
	struct line_reader *reader = xmalloc(sizeof *reader);
	reader->file_name = file_name;
	reader->input = input;
	reader->start = reader->end = 0;
	reader->number = 0;
	const char *line;
	size_t line_length;
	int status = OLHAR_OK;
	int got = next_line(reader, &line, &line_length, err);
	if (got == 0)
		status = error_set(err, OLHAR_INVALID,
				   "%s: empty file; a FAP file starts with the header "
				   "'2.1 NAME FPS NFRAMES'", file_name);
	else if (got < 0)
		status = -got;
	long frame_count = 0;
	if (status == OLHAR_OK)
		status = parse_header(reader, line, line_length, timeline,
				      &frame_count, err);
	if (status == OLHAR_OK)
		status = parse_frames(reader, frame_count, timeline, err);
	/* The window may end before the file: the rest is still checked. */
	if (status == OLHAR_OK && bytes_left(reader))
		status = error_set(err, OLHAR_INVALID,
				   "%s:%ld: more lines after the %ld frames the "
				   "header announces", file_name, reader->number + 1,
				   frame_count);
	if (status == OLHAR_OK && reader->input->error)
		status = -read_failed(reader, err);
	free(reader);
	return status;
}

int view_fap_parse(const char *file_name, const char *text, size_t length,
		   struct view_timeline *timeline, struct olhar_error *err)
{
	view_timeline_init(timeline, NULL, 0);
	struct view_input input = { text, length, NULL, 0 };
	int status = view_fap_read(file_name, &input, timeline, err);
	if (status != OLHAR_OK)
		view_timeline_free(timeline);
	return status;
}
