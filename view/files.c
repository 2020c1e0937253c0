/*
 * Reading the animation files plot and preview take, and writing the
 * pictures atomically so that a failure never leaves half a file.
 */
#include <stdlib.h>
#include <string.h>

#include "view/view.h"

/* FAP and trace files larger than this are refused: 30 minutes of trace
 * at 25 fps is about 20 MB. */
#define VIEW_INPUT_LIMIT (1024u * 1024u * 1024u)

/* True when path ends with suffix. */
static bool ends_with(const char *path, const char *suffix)
{
	size_t length = strlen(path), count = strlen(suffix);
	return length >= count && strcmp(path + length - count, suffix) == 0;
}

/* True when text starts like a trace's header (an optional BOM, then
 * "frame,"); a FAP file starts with "2.1 ". */
static bool looks_like_trace(const char *text)
{
	if (strncmp(text, "\xEF\xBB\xBF", 3) == 0)
		text += 3;
	return strncmp(text, "frame,", 6) == 0;
}

int view_read_file(const char *path, struct view_timeline *timeline,
		   struct olhar_error *err)
{
	char *content = NULL;
	size_t length = 0;
	int status = file_read_all(path, VIEW_INPUT_LIMIT, &content, &length, err);
	if (status != OLHAR_OK)
		return status;
	bool from_stdin = strcmp(path, "-") == 0;
	const char *name = from_stdin ? "stdin" : path;
	if (ends_with(path, ".csv") || (from_stdin && looks_like_trace(content)))
		status = view_trace_parse(name, content, length, timeline, err);
	else
		status = view_fap_parse(name, content, length, timeline, err);
	free(content);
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
