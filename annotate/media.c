/*
 * The media file of a film, as `film add --media` gives it: checked and
 * made absolute, so that an ELAN document written anywhere names it.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "annotate/annotate.h"

/* Appends the path component of length bytes at part to path (a folder,
 * "/" at least), resolving "." and ".." by their names alone. */
static void path_component_append(struct strbuf *path, const char *part,
				  size_t length)
{
	if (length == 0 || (length == 1 && part[0] == '.'))
		return;
	if (length == 2 && part[0] == '.' && part[1] == '.') {
		char *slash = strrchr(path->data, '/');
		size_t keep = slash && slash != path->data
				      ? (size_t)(slash - path->data) : 1;
		path->data[keep] = '\0';
		path->length = keep;
		return;
	}
	if (path->data[path->length - 1] != '/')
		strbuf_append_char(path, '/');
	strbuf_append_bytes(path, part, length);
}

/* True when text holds a control character (C0 or DEL). */
static bool has_control(const char *text)
{
	for (const unsigned char *p = (const unsigned char *)text; *p; p++)
		if (*p < 0x20 || *p == 0x7F)
			return true;
	return false;
}

int annotate_media_parse(const char *option, const char *text, char **media,
			 struct olhar_error *err)
{
	*media = NULL;
	char *trimmed = text_trimmed(text, strlen(text));
	char shown[QUOTED_SIZE];
	if (trimmed[0] == '\0' || !utf8_valid(trimmed, strlen(trimmed)) ||
	    has_control(trimmed)) {
		int status = error_set(err, OLHAR_INVALID,
				       "%s: %s is not a file path or URL (allowed: "
				       "UTF-8 text without control characters, "
				       "such as /films/ice-age.mp4)",
				       option, text_quoted(trimmed, shown));
		free(trimmed);
		return status;
	}
	if (strstr(trimmed, "://") != NULL) {
		*media = trimmed;
		return OLHAR_OK;
	}
	struct strbuf path = {0};
	if (trimmed[0] == '/') {
		strbuf_append_char(&path, '/');
	} else {
		char *folder = getcwd(NULL, 0);
		if (folder == NULL) {
			int status = error_set(err, OLHAR_IO,
					       "%s: cannot tell the current folder "
					       "to make %s absolute: %s (give an "
					       "absolute path)",
					       option, text_quoted(trimmed, shown),
					       strerror(errno));
			free(trimmed);
			return status;
		}
		strbuf_append(&path, folder);
		free(folder);
	}
	for (const char *part = trimmed; *part;) {
		size_t length = strcspn(part, "/");
		path_component_append(&path, part, length);
		part += length + (part[length] == '/');
	}
	free(trimmed);
	*media = strbuf_take(&path);
	return OLHAR_OK;
}
