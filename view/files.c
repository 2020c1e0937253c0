/*
 * Reading the animation files plot and preview take, as they stream in,
 * and writing the pictures atomically so that a failure never leaves half
 * a file.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "view/internal.h"

/* True when text starts like a trace's header (an optional BOM, then
 * "frame,"); a FAP file starts with "2.1 ". */
static bool looks_like_trace(const char *text, size_t length)
{
	if (length >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0) {
		text += 3;
		length -= 3;
	}
	return length >= 6 && memcmp(text, "frame,", 6) == 0;
}

int view_read_file(const char *path, struct view_timeline *timeline,
		   struct olhar_error *err)
{
	bool from_stdin = strcmp(path, "-") == 0;
	FILE *stream = from_stdin ? stdin : fopen(path, "rb");
	if (stream == NULL)
		return error_set(err, OLHAR_IO, "%s: cannot open: %s", path,
				 strerror(errno));
	/* Standard input is told apart by its first bytes, read ahead. */
	char ahead[9];
	size_t ahead_length = from_stdin ? fread(ahead, 1, sizeof ahead, stream) : 0;
	struct view_input input = { ahead, ahead_length, stream, 0 };
	const char *name = from_stdin ? "stdin" : path;
	int status;
	if (text_ends_with(path, ".csv") || (from_stdin && looks_like_trace(ahead, ahead_length)))
		status = view_trace_read(name, &input, timeline, err);
	else
		status = view_fap_read(name, &input, timeline, err);
	if (!from_stdin)
		fclose(stream);
	return status;
}

int view_write_file(const char *path, const char *text, size_t length,
		    struct olhar_error *err)
{
	struct atomic_file file;
	int status = atomic_file_open(&file, path, err);
	if (status != OLHAR_OK)
		return status;
	if (fwrite(text, 1, length, file.stream) != length) {
		atomic_file_abort(&file);
		return error_set(err, OLHAR_IO, "%s: write failed", path);
	}
	return atomic_file_commit(&file, err);
}
