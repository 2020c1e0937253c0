/*
 * gdl/load.c: gdl_load and gdl_load_file. Checks the raw text (size, NUL
 * bytes, bytecode, UTF-8), runs it in the sandbox, checks which globals it
 * assigned, validates the one it is, and reads the text for keys given
 * twice. Every problem found goes into the caller's gdl_problems.
 */
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gdl/internal.h"

/* Adds one message to report's problems. */
static void report_add(struct gdl_report *report, char *message)
{
	struct gdl_problems *problems = report->problems;
	problems->messages = xrealloc(problems->messages,
				      (problems->count + 1) *
					      sizeof *problems->messages);
	problems->messages[problems->count++] = message;
}

void gdl_report_line(struct gdl_report *report, int line, const char *format,
		     ...)
{
	struct strbuf buf = {0};
	if (line > 0)
		strbuf_printf(&buf, "%s:%d: ", report->name, line);
	else
		strbuf_printf(&buf, "%s: ", report->name);
	va_list args;
	va_start(args, format);
	strbuf_vprintf(&buf, format, args);
	va_end(args);
	report_add(report, strbuf_take(&buf));
}

void gdl_report_path(struct gdl_report *report, const char *path,
		     const char *format, ...)
{
	struct strbuf buf = {0};
	strbuf_printf(&buf, "%s: %s: ", report->name, path);
	va_list args;
	va_start(args, format);
	strbuf_vprintf(&buf, format, args);
	va_end(args);
	report_add(report, strbuf_take(&buf));
}

void gdl_describe_value(const struct gdl_value *value, struct strbuf *buf)
{
	char number[40];
	switch (value->type) {
	case GDL_VALUE_BOOLEAN:
		strbuf_append(buf, value->boolean ? "true" : "false");
		break;
	case GDL_VALUE_NUMBER:
		gdl_format_number(value->number, !value->integer, number);
		strbuf_append(buf, number);
		break;
	case GDL_VALUE_STRING:
		strbuf_append_quoted(buf, value->string, value->string_length,
				     '"');
		break;
	case GDL_VALUE_TABLE:
		strbuf_append(buf, "a table");
		break;
	case GDL_VALUE_REFUSED:
		strbuf_append(buf, value->string ? value->string : "nil");
		break;
	}
}

/* The line (1-based) of byte offset in text. */
static int line_of(const char *text, size_t offset)
{
	int line = 1;
	for (size_t i = 0; i < offset; i++)
		if (text[i] == '\n')
			line++;
	return line;
}

/* The offset of the first line of text that is not valid UTF-8. */
static size_t first_invalid_line(const char *text, size_t length)
{
	size_t start = 0;
	while (start < length) {
		const char *newline = memchr(text + start, '\n', length - start);
		size_t end = newline ? (size_t)(newline - text) : length;
		if (!utf8_valid(text + start, end - start))
			return start;
		start = end + 1;
	}
	return 0;
}

/*
 * Checks what must hold before the text is given to Lua. Returns false
 * (with the problem reported) when it must not be run.
 */
static bool check_raw_text(struct gdl_report *report, const char *text,
			   size_t length)
{
	if (length > GDL_FILE_LIMIT) {
		gdl_report_line(report, 0,
				"the file has %zu bytes; a GDL file may have at "
				"most %u (1 MiB)",
				length, GDL_FILE_LIMIT);
		return false;
	}
	if (length > 0 && text[0] == '\x1b') {
		gdl_report_line(report, 0,
				"this is precompiled Lua (bytecode); GDL files "
				"are loaded as text only");
		return false;
	}
	const char *nul = memchr(text, '\0', length);
	if (nul != NULL) {
		gdl_report_line(report, line_of(text, (size_t)(nul - text)),
				"the file holds a NUL byte; GDL files are text");
		return false;
	}
	if (!utf8_valid(text, length)) {
		size_t offset = first_invalid_line(text, length);
		gdl_report_line(report, line_of(text, offset),
				"the line is not valid UTF-8; GDL files are "
				"UTF-8 text");
		return false;
	}
	return true;
}

/* Reports what the run did with globals: repeats, unknown names, limits.
 * Returns the one document global assigned, or -1 after reporting none or
 * several. */
static int check_globals(struct gdl_report *report, const struct gdl_run *run,
			 unsigned expected)
{
	static const char *const names[] = { "Animation", "Storyboard", "Face",
					      "Study" };
	for (int i = 0; i < GDL_GLOBAL_COUNT; i++)
		if (run->assignments[i] > 1)
			gdl_report_line(report, run->second_line[i],
					"%s is assigned again (first at line %d); "
					"a GDL file assigns it once",
					names[i], run->first_line[i]);
	for (size_t i = 0; i < run->unknown_count && i < GDL_UNKNOWN_GLOBALS_KEPT;
	     i++) {
		const char *name = run->unknown_names[i];
		struct strbuf message = {0};
		strbuf_printf(&message,
			      "assigns the global %s; a GDL file assigns only "
			      "Animation, Storyboard, Face or Study",
			      run->unknown_shown[i]);
		if (name[0] != '\0') {
			strbuf_printf(&message, " (write 'local %s' for a helper)",
				      name);
			suggestion_append(&message, name, names, GDL_GLOBAL_COUNT);
		}
		gdl_report_line(report, run->unknown_lines[i], "%s", message.data);
		strbuf_free(&message);
	}
	if (run->too_deep)
		gdl_report_line(report, 0,
				"tables are nested deeper than %d levels",
				GDL_MAX_DEPTH);
	if (run->too_many)
		gdl_report_line(report, 0,
				"the file's values are more than %d", GDL_MAX_VALUES);
	int assigned = -1, count = 0;
	for (int i = 0; i < GDL_GLOBAL_COUNT; i++) {
		if (run->assignments[i] > 0) {
			assigned = i;
			count++;
		}
	}
	if (count > 1) {
		struct strbuf which = {0};
		for (int i = 0, listed = 0; i < GDL_GLOBAL_COUNT; i++) {
			if (run->assignments[i] == 0)
				continue;
			if (listed++ > 0)
				strbuf_append(&which, listed == count ? " and " : ", ");
			strbuf_append(&which, names[i]);
		}
		gdl_report_line(report, 0,
				"assigns %s %s; a GDL file is one expression, "
				"one storyboard, one face profile or one study",
				count == 2 ? "both" : "all of", which.data);
		strbuf_free(&which);
		return -1;
	}
	if (count == 0) {
		if (expected == (1u << GDL_DOCUMENT_EXPRESSION))
			gdl_report_line(report, 0,
					"assigns no Animation; an expression file "
					"is Animation = { ... }");
		else if (expected == (1u << GDL_DOCUMENT_STORYBOARD))
			gdl_report_line(report, 0,
					"assigns no Storyboard; a storyboard file "
					"is Storyboard = { ... }");
		else if (expected == (1u << GDL_DOCUMENT_FACE))
			gdl_report_line(report, 0,
					"assigns no Face; a face profile is "
					"Face = { ... }");
		else if (expected == (1u << GDL_DOCUMENT_STUDY))
			gdl_report_line(report, 0,
					"assigns no Study; a study file is "
					"Study = { ... }");
		else
			gdl_report_line(report, 0,
					"assigns none of Animation, Storyboard, "
					"Face or Study; a GDL file assigns one "
					"of them");
		return -1;
	}
	return assigned;
}

/* Validates the run's one document global into document. */
static void validate_document(struct gdl_report *report,
			      const struct gdl_run *run, int global,
			      unsigned expected, struct gdl_document *document)
{
	static const char *const shapes[] = { "Animation = { ... }",
					      "Storyboard = { ... }",
					      "Face = { ... }",
					      "Study = { ... }" };
	enum gdl_document_kind kind = (enum gdl_document_kind)global;
	if (expected != 0 && (expected & (1u << kind)) == 0) {
		struct strbuf wanted = {0};
		for (int i = 0, listed = 0; i < GDL_GLOBAL_COUNT; i++) {
			if ((expected & (1u << i)) == 0)
				continue;
			if (listed++ > 0)
				strbuf_append(&wanted, " or ");
			strbuf_printf(&wanted, "%s (%s)",
				      gdl_document_kind_name(
					      (enum gdl_document_kind)i),
				      shapes[i]);
		}
		gdl_report_line(report, 0, "expected %s, found %s (%s)",
				wanted.data, gdl_document_kind_name(kind),
				shapes[kind]);
		strbuf_free(&wanted);
		return;
	}
	document->kind = kind;
	const struct gdl_value *value = &run->values[global];
	if (kind == GDL_DOCUMENT_EXPRESSION)
		gdl_validate_expression(value, report, &document->expression);
	else if (kind == GDL_DOCUMENT_STORYBOARD)
		gdl_validate_storyboard(value, report, &document->storyboard);
	else if (kind == GDL_DOCUMENT_FACE)
		gdl_validate_face(value, report, &document->face);
	else
		gdl_validate_study(value, report, &document->study);
}

int gdl_load(const char *name, const char *text, size_t length,
	     unsigned expected, struct gdl_document *document,
	     struct gdl_problems *problems, struct olhar_error *err)
{
	struct gdl_problems own = { 0, NULL };
	struct gdl_problems *found = problems ? problems : &own;
	found->count = 0;
	found->messages = NULL;
	memset(document, 0, sizeof *document);
	struct gdl_report report = { name, found };

	if (check_raw_text(&report, text, length)) {
		if (length >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0) {
			text += 3;
			length -= 3;
		}
		struct gdl_run run;
		gdl_sandbox_run(text, length, &run);
		if (run.failed) {
			gdl_report_line(&report, run.error_line, "%s", run.error);
		} else {
			int global = check_globals(&report, &run, expected);
			if (global >= 0)
				validate_document(&report, &run, global, expected,
						  document);
			gdl_scan_duplicate_keys(text, length, &report);
		}
		gdl_run_clear(&run);
	}
	if (found->count == 0) {
		error_clear(err);
		return OLHAR_OK;
	}
	gdl_document_free(document);
	error_set(err, OLHAR_INVALID, "%s", found->messages[0]);
	gdl_problems_free(&own);
	return OLHAR_INVALID;
}

/*
 * Reads the file at path into a new NUL-terminated buffer (caller frees),
 * in one read when it can: GDL files are small and many. "-" is standard
 * input. OLHAR_INVALID (with *too_large) past GDL_FILE_LIMIT; OLHAR_IO
 * naming the path when it cannot be read.
 */
static int read_gdl_file(const char *path, char **content, size_t *length,
			 bool *too_large, struct olhar_error *err)
{
	*too_large = false;
	if (strcmp(path, "-") == 0)
		return file_read_all(path, GDL_FILE_LIMIT, content, length, err);
	int descriptor = open(path, O_RDONLY);
	struct stat info;
	if (descriptor < 0 || fstat(descriptor, &info) != 0 ||
	    !S_ISREG(info.st_mode)) {
		if (descriptor >= 0)
			close(descriptor);
		/* Not a plain file (or not there): the general reader says
		 * why, or reads it (a pipe). */
		return file_read_all(path, GDL_FILE_LIMIT, content, length, err);
	}
	if ((uintmax_t)info.st_size > GDL_FILE_LIMIT) {
		close(descriptor);
		*too_large = true;
		return OLHAR_INVALID;
	}
	size_t size = (size_t)info.st_size;
	char *buffer = xmalloc(size + 1);
	size_t got = 0;
	while (got < size) {
		ssize_t count = read(descriptor, buffer + got, size - got);
		if (count < 0 && errno == EINTR)
			continue;
		if (count <= 0)
			break;
		got += (size_t)count;
	}
	int saved = errno;
	close(descriptor);
	if (got < size) {
		free(buffer);
		return error_set(err, OLHAR_IO, "%s: read failed: %s", path,
				 strerror(saved));
	}
	buffer[size] = '\0';
	*content = buffer;
	*length = size;
	return OLHAR_OK;
}

int gdl_load_file(const char *path, unsigned expected,
		  struct gdl_document *document, struct gdl_problems *problems,
		  struct olhar_error *err)
{
	char *text = NULL;
	size_t length = 0;
	bool too_large = false;
	memset(document, 0, sizeof *document);
	if (problems) {
		problems->count = 0;
		problems->messages = NULL;
	}
	int status = read_gdl_file(path, &text, &length, &too_large, err);
	if (status == OLHAR_INVALID) {
		/* Larger than the limit: refused before any of it runs. */
		error_set(err, OLHAR_INVALID,
			  "%s: the file has more than %u bytes; a GDL file may "
			  "have at most %u (1 MiB)",
			  path, GDL_FILE_LIMIT, GDL_FILE_LIMIT);
		if (problems) {
			struct gdl_report report = { path, problems };
			gdl_report_line(&report, 0,
					"the file has more than %u bytes; a GDL "
					"file may have at most %u (1 MiB)",
					GDL_FILE_LIMIT, GDL_FILE_LIMIT);
		}
		return OLHAR_INVALID;
	}
	if (status != OLHAR_OK)
		return status;
	status = gdl_load(path, text, length, expected, document, problems, err);
	free(text);
	return status;
}

int gdl_format(const char *name, const char *text, size_t length,
	       unsigned expected, struct strbuf *out,
	       struct gdl_problems *problems, struct olhar_error *err)
{
	struct gdl_document document;
	int status = gdl_load(name, text, length, expected, &document, problems,
			      err);
	if (status != OLHAR_OK)
		return status;
	char *comment = gdl_leading_comment(text, length);
	gdl_emit(&document, comment, out);
	free(comment);
	gdl_document_free(&document);
	return OLHAR_OK;
}

void gdl_problems_free(struct gdl_problems *problems)
{
	if (problems == NULL)
		return;
	for (size_t i = 0; i < problems->count; i++)
		free(problems->messages[i]);
	free(problems->messages);
	problems->messages = NULL;
	problems->count = 0;
}

void gdl_document_free(struct gdl_document *document)
{
	for (size_t i = 0; i < document->storyboard.count; i++)
		free(document->storyboard.actions[i].state);
	free(document->storyboard.actions);
	free(document->face.name);
	gdl_study_free(&document->study);
	memset(document, 0, sizeof *document);
}
