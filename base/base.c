/*
 * base: errors, growable strings, name folding, suggestions, UTF-8 checks
 * and atomic files. See base.h.
 */
#include "base/base.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Fills err from a printf-style message. Returns status. */
int error_set(struct olhar_error *err, enum olhar_status status,
	      const char *format, ...)
{
	if (err == NULL)
		return status;
	va_list args;
	va_start(args, format);
	vsnprintf(err->message, sizeof err->message, format, args);
	va_end(args);
	err->status = status;
	return status;
}

/* Resets err to success. */
void error_clear(struct olhar_error *err)
{
	if (err == NULL)
		return;
	err->status = OLHAR_OK;
	err->message[0] = '\0';
}

/* Prints the out-of-memory message and stops: there is no way on. */
static void out_of_memory(void)
{
	fputs("olhar: out of memory\n", stderr);
	abort();
}

void *xmalloc(size_t size)
{
	void *pointer = malloc(size ? size : 1);
	if (pointer == NULL)
		out_of_memory();
	return pointer;
}

void *xcalloc(size_t count, size_t size)
{
	void *pointer = calloc(count ? count : 1, size ? size : 1);
	if (pointer == NULL)
		out_of_memory();
	return pointer;
}

void *xrealloc(void *pointer, size_t size)
{
	void *grown = realloc(pointer, size ? size : 1);
	if (grown == NULL)
		out_of_memory();
	return grown;
}

char *xstrdup(const char *text)
{
	size_t length = strlen(text);
	char *copy = xmalloc(length + 1);
	memcpy(copy, text, length + 1);
	return copy;
}

/* Makes room for extra more bytes plus the terminating NUL. */
static void strbuf_reserve(struct strbuf *buf, size_t extra)
{
	size_t needed = buf->length + extra + 1;
	if (needed <= buf->capacity)
		return;
	size_t capacity = buf->capacity ? buf->capacity : 64;
	while (capacity < needed)
		capacity *= 2;
	buf->data = xrealloc(buf->data, capacity);
	buf->capacity = capacity;
}

void strbuf_append_bytes(struct strbuf *buf, const char *bytes, size_t count)
{
	strbuf_reserve(buf, count);
	memcpy(buf->data + buf->length, bytes, count);
	buf->length += count;
	buf->data[buf->length] = '\0';
}

void strbuf_append(struct strbuf *buf, const char *text)
{
	strbuf_append_bytes(buf, text, strlen(text));
}

void strbuf_append_char(struct strbuf *buf, char c)
{
	strbuf_append_bytes(buf, &c, 1);
}

void strbuf_vprintf(struct strbuf *buf, const char *format, va_list args)
{
	va_list copy;
	va_copy(copy, args);
	int needed = vsnprintf(NULL, 0, format, copy);
	va_end(copy);
	if (needed < 0)
		return;
	strbuf_reserve(buf, (size_t)needed);
	vsnprintf(buf->data + buf->length, (size_t)needed + 1, format, args);
	buf->length += (size_t)needed;
}

void strbuf_printf(struct strbuf *buf, const char *format, ...)
{
	va_list args;
	va_start(args, format);
	strbuf_vprintf(buf, format, args);
	va_end(args);
}

void strbuf_reset(struct strbuf *buf)
{
	buf->length = 0;
	if (buf->data)
		buf->data[0] = '\0';
}

char *strbuf_take(struct strbuf *buf)
{
	char *data = buf->data ? buf->data : xstrdup("");
	buf->data = NULL;
	buf->length = buf->capacity = 0;
	return data;
}

void strbuf_free(struct strbuf *buf)
{
	free(buf->data);
	buf->data = NULL;
	buf->length = buf->capacity = 0;
}

/*
 * ASCII letters for U+00C0..U+00FF in lower case; '\0' keeps the character
 * (× and ÷). Multi-letter foldings (æ, ß, þ) are handled apart.
 */
static const char latin1_base[64] = "aaaaaaaceeeeiiiidnooooo\0ouuuuyts"
				    "aaaaaaaceeeeiiiidnooooo\0ouuuuyty";

char *name_fold(const char *name)
{
	struct strbuf out = {0};
	const unsigned char *p = (const unsigned char *)name;
	bool pending_space = false;
	while (*p) {
		unsigned c = *p;
		if (c == ' ' || c == '\t' || c == '_') {
			pending_space = out.length > 0;
			p++;
			continue;
		}
		if (pending_space) {
			strbuf_append_char(&out, ' ');
			pending_space = false;
		}
		if (c == 0xC3 && p[1] >= 0x80 && p[1] <= 0xBF) {
			unsigned index = (p[1] - 0x80) & 0x3F;
			char base = latin1_base[index];
			if (index == 0x06 || index == 0x26)
				strbuf_append(&out, "ae");
			else if (index == 0x1F)
				strbuf_append(&out, "ss");
			else if (index == 0x1E || index == 0x3E)
				strbuf_append(&out, "th");
			else if (base)
				strbuf_append_char(&out, base);
			else
				strbuf_append_bytes(&out, (const char *)p, 2);
			p += 2;
			continue;
		}
		/* Combining diacritical marks (U+0300..U+036F), from text in
		 * decomposed form, are dropped like the precomposed accents. */
		if ((c == 0xCC && p[1] >= 0x80 && p[1] <= 0xBF) ||
		    (c == 0xCD && p[1] >= 0x80 && p[1] <= 0xAF)) {
			p += 2;
			continue;
		}
		if (c >= 'A' && c <= 'Z')
			c = c - 'A' + 'a';
		strbuf_append_char(&out, (char)c);
		p++;
	}
	return strbuf_take(&out);
}

size_t edit_distance(const char *a, const char *b)
{
	/* Optimal string alignment: insertions, deletions, substitutions and
	 * transpositions of neighbours ("hlep" is one edit from "help"). */
	size_t length_a = strlen(a), length_b = strlen(b);
	size_t width = length_b + 1;
	size_t *cell = xmalloc((length_a + 1) * width * sizeof *cell);
	for (size_t i = 0; i <= length_a; i++)
		cell[i * width] = i;
	for (size_t j = 0; j <= length_b; j++)
		cell[j] = j;
	for (size_t i = 1; i <= length_a; i++) {
		for (size_t j = 1; j <= length_b; j++) {
			size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
			size_t best = cell[(i - 1) * width + j - 1] + cost;
			if (cell[(i - 1) * width + j] + 1 < best)
				best = cell[(i - 1) * width + j] + 1;
			if (cell[i * width + j - 1] + 1 < best)
				best = cell[i * width + j - 1] + 1;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] &&
			    a[i - 2] == b[j - 1] &&
			    cell[(i - 2) * width + j - 2] + 1 < best)
				best = cell[(i - 2) * width + j - 2] + 1;
			cell[i * width + j] = best;
		}
	}
	size_t distance = cell[length_a * width + length_b];
	free(cell);
	return distance;
}

const char *name_suggest(const char *word, const char *const *candidates,
			 size_t count)
{
	char *folded_word = name_fold(word);
	size_t length = strlen(folded_word);
	/* A third of the word, at least one edit and at most three: close
	 * enough to be a slip, far enough not to suggest nonsense. */
	size_t limit = length / 3;
	if (limit < 1)
		limit = 1;
	if (limit > 3)
		limit = 3;
	const char *best = NULL;
	size_t best_distance = limit + 1;
	for (size_t i = 0; i < count; i++) {
		char *folded = name_fold(candidates[i]);
		size_t distance = edit_distance(folded_word, folded);
		/* A word that is a prefix of a candidate is also a likely
		 * shortening ("fears" for "fears-confirmed"). */
		if (distance > limit && length >= 3 &&
		    strncmp(folded, folded_word, length) == 0)
			distance = limit;
		free(folded);
		if (distance < best_distance) {
			best_distance = distance;
			best = candidates[i];
		}
	}
	free(folded_word);
	return best;
}

void suggestion_append(struct strbuf *buf, const char *word,
		       const char *const *candidates, size_t count)
{
	const char *nearest = name_suggest(word, candidates, count);
	if (nearest)
		strbuf_printf(buf, "; did you mean '%s'?", nearest);
}

char *text_trimmed(const char *text, size_t length)
{
	size_t start = 0, end = length;
	while (start < end && (text[start] == ' ' || text[start] == '\t'))
		start++;
	while (end > start && (text[end - 1] == ' ' || text[end - 1] == '\t'))
		end--;
	char *copy = xmalloc(end - start + 1);
	memcpy(copy, text + start, end - start);
	copy[end - start] = '\0';
	return copy;
}

void csv_write_field(FILE *stream, const char *text)
{
	size_t length = strlen(text);
	bool quote = strpbrk(text, ",\"\r\n") != NULL ||
		     (length > 0 && (text[0] == ' ' || text[0] == '\t' ||
				     text[length - 1] == ' ' ||
				     text[length - 1] == '\t'));
	if (!quote) {
		fputs(text, stream);
		return;
	}
	fputc('"', stream);
	for (const char *p = text; *p; p++) {
		if (*p == '"')
			fputc('"', stream);
		fputc(*p, stream);
	}
	fputc('"', stream);
}

bool utf8_valid(const char *text, size_t count)
{
	const unsigned char *p = (const unsigned char *)text;
	const unsigned char *end = p + count;
	while (p < end) {
		unsigned c = *p;
		size_t extra;
		uint32_t code, minimum;
		if (c < 0x80) {
			p++;
			continue;
		} else if ((c & 0xE0) == 0xC0) {
			extra = 1, code = c & 0x1F, minimum = 0x80;
		} else if ((c & 0xF0) == 0xE0) {
			extra = 2, code = c & 0x0F, minimum = 0x800;
		} else if ((c & 0xF8) == 0xF0) {
			extra = 3, code = c & 0x07, minimum = 0x10000;
		} else {
			return false;
		}
		if ((size_t)(end - p) <= extra)
			return false;
		for (size_t i = 1; i <= extra; i++) {
			if ((p[i] & 0xC0) != 0x80)
				return false;
			code = (code << 6) | (p[i] & 0x3F);
		}
		if (code < minimum || code > 0x10FFFF ||
		    (code >= 0xD800 && code <= 0xDFFF))
			return false;
		p += extra + 1;
	}
	return true;
}

int temporary_beside(const char *path, char **temporary, struct olhar_error *err)
{
	struct strbuf name = {0};
	/* mkstemp replaces the six X with random characters. */
	strbuf_printf(&name, "%s.tmp-XXXXXX", path);
	int descriptor = mkstemp(name.data);
	if (descriptor < 0) {
		int saved = errno;
		strbuf_free(&name);
		error_set(err, OLHAR_IO, "%s: cannot write: %s", path, strerror(saved));
		return -1;
	}
	/* mkstemp makes 0600; an output file should follow the umask. */
	mode_t mask = umask(0);
	umask(mask);
	fchmod(descriptor, 0666 & ~mask);
	*temporary = strbuf_take(&name);
	return descriptor;
}

int atomic_file_open(struct atomic_file *file, const char *path,
		     struct olhar_error *err)
{
	memset(file, 0, sizeof *file);
	if (strcmp(path, "-") == 0) {
		file->stream = stdout;
		file->path = xstrdup(path);
		return OLHAR_OK;
	}
	char *temporary = NULL;
	int descriptor = temporary_beside(path, &temporary, err);
	if (descriptor < 0)
		return err->status;
	file->stream = fdopen(descriptor, "w");
	if (file->stream == NULL) {
		int saved = errno;
		close(descriptor);
		unlink(temporary);
		free(temporary);
		return error_set(err, OLHAR_IO, "%s: cannot write: %s", path,
				 strerror(saved));
	}
	file->path = xstrdup(path);
	file->temporary = temporary;
	return OLHAR_OK;
}

/* Frees the names held by file. */
static void atomic_file_release(struct atomic_file *file)
{
	free(file->path);
	free(file->temporary);
	memset(file, 0, sizeof *file);
}

int atomic_file_commit(struct atomic_file *file, struct olhar_error *err)
{
	int status = OLHAR_OK;
	if (file->temporary == NULL) {
		if (fflush(file->stream) != 0 || ferror(file->stream))
			status = error_set(err, OLHAR_IO,
					   "standard output: write failed: %s",
					   strerror(errno));
		atomic_file_release(file);
		return status;
	}
	bool failed = fflush(file->stream) != 0 || ferror(file->stream) ||
		      fsync(fileno(file->stream)) != 0;
	int saved = errno;
	if (fclose(file->stream) != 0 && !failed) {
		failed = true;
		saved = errno;
	}
	if (!failed && rename(file->temporary, file->path) != 0) {
		failed = true;
		saved = errno;
	}
	if (failed) {
		unlink(file->temporary);
		status = error_set(err, OLHAR_IO, "%s: write failed: %s",
				   file->path, strerror(saved));
	}
	atomic_file_release(file);
	return status;
}

void atomic_file_abort(struct atomic_file *file)
{
	if (file->stream && file->temporary) {
		fclose(file->stream);
		unlink(file->temporary);
	}
	atomic_file_release(file);
}

int file_read_all(const char *path, size_t limit, char **content,
		  size_t *length, struct olhar_error *err)
{
	bool from_stdin = strcmp(path, "-") == 0;
	FILE *stream = from_stdin ? stdin : fopen(path, "rb");
	if (stream == NULL)
		return error_set(err, OLHAR_IO, "%s: cannot open: %s", path,
				 strerror(errno));
	struct strbuf buf = {0};
	char chunk[65536];
	size_t got;
	int status = OLHAR_OK;
	while ((got = fread(chunk, 1, sizeof chunk, stream)) > 0) {
		strbuf_append_bytes(&buf, chunk, got);
		if (limit && buf.length > limit) {
			status = error_set(err, OLHAR_INVALID,
					   "%s: file is larger than the limit "
					   "of %zu bytes",
					   path, limit);
			break;
		}
	}
	if (status == OLHAR_OK && ferror(stream))
		status = error_set(err, OLHAR_IO, "%s: read failed: %s", path,
				   strerror(errno));
	if (!from_stdin)
		fclose(stream);
	if (status != OLHAR_OK) {
		strbuf_free(&buf);
		return status;
	}
	*length = buf.length;
	*content = strbuf_take(&buf);
	return OLHAR_OK;
}
