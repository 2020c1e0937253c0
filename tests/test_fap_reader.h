/*
 * A strict reader of MPEG-4 FAP 2.1 files, for the tests: it accepts a file
 * only when it follows every rule of docs/generate.md, "The FAP file" (what Xface and Greta
 * both read), and says which rule a file breaks:
 *
 *   - the header "2.1 NAME FPS NFRAMES": NAME without whitespace, FPS and
 *     NFRAMES whole numbers (FPS > 0);
 *   - per frame two lines: a mask of exactly 68 "0"/"1" flags (FAPs 1..68)
 *     separated by single spaces, then the frame number followed by the
 *     value of each masked FAP, ascending;
 *   - frames numbered 0..N-1 in order, N = NFRAMES; the same mask on every
 *     frame; FAPs 1 and 2 never masked; every value an integer (no sign
 *     on zero, no leading zeros);
 *   - LF line ends only, single spaces, no comments, no blank lines, one
 *     final newline.
 *
 * Header-only, with static functions, so every test program that checks
 * FAP files olhar writes can include it.
 */
#ifndef OLHAR_TEST_FAP_READER_H
#define OLHAR_TEST_FAP_READER_H

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* What a valid FAP file holds. values has frame_count * masked entries. */
struct fap_file {
	char name[256];
	long fps;
	long frame_count;
	bool mask[69];          /* by FAP number, 1..68 */
	int masked;
	int numbers[68];        /* the masked FAPs, ascending */
	long *values;           /* owned; free with fap_file_free */
};

static void fap_file_free(struct fap_file *file)
{
	free(file->values);
	file->values = NULL;
}

/* The value of FAP number at frame, or 0 when it is not masked. */
static long fap_file_value(const struct fap_file *file, long frame, int number)
{
	for (int i = 0; i < file->masked; i++)
		if (file->numbers[i] == number)
			return file->values[frame * file->masked + i];
	return 0;
}

/* True when token is a whole number: "0", or an optional '-' and digits
 * not starting with 0. allow_sign says whether '-' is allowed. */
static bool fap_is_integer(const char *token, bool allow_sign)
{
	const char *p = token;
	if (*p == '-' && allow_sign)
		p++;
	if (*p == '\0')
		return false;
	if (*p == '0')
		return p[1] == '\0' && p == token; /* "0", never "-0" or "01" */
	for (; *p; p++)
		if (*p < '0' || *p > '9')
			return false;
	return true;
}

/*
 * Splits line (modified in place) at single spaces into at most `most`
 * tokens. Fails on an empty token: a leading, trailing or double space.
 */
static bool fap_split(char *line, char **tokens, int most, int *count)
{
	*count = 0;
	char *start = line;
	for (char *p = line;; p++) {
		if (*p == ' ' || *p == '\0') {
			bool end = *p == '\0';
			if (p == start || *count >= most)
				return false;
			*p = '\0';
			tokens[(*count)++] = start;
			if (end)
				return true;
			start = p + 1;
		}
	}
}

/* Fills problem with "line N: message". */
static bool fap_problem(char *problem, size_t size, long line,
			const char *message)
{
	snprintf(problem, size, "line %ld: %s", line, message);
	return false;
}

/* Checks the header line into file. */
static bool fap_read_header(char *line, struct fap_file *file, char *problem,
			    size_t size)
{
	char *tokens[5];
	int count;
	if (!fap_split(line, tokens, 5, &count) || count != 4)
		return fap_problem(problem, size, 1,
				   "the header is not '2.1 NAME FPS NFRAMES' with "
				   "single spaces");
	if (strcmp(tokens[0], "2.1") != 0)
		return fap_problem(problem, size, 1, "the version is not 2.1");
	for (const char *p = tokens[1]; *p; p++)
		if ((unsigned char)*p <= ' ' || *p == 0x7F)
			return fap_problem(problem, size, 1,
					   "NAME holds whitespace or a control "
					   "character");
	if (!fap_is_integer(tokens[2], false) || !fap_is_integer(tokens[3], false))
		return fap_problem(problem, size, 1,
				   "FPS and NFRAMES must be whole numbers");
	snprintf(file->name, sizeof file->name, "%s", tokens[1]);
	file->fps = strtol(tokens[2], NULL, 10);
	file->frame_count = strtol(tokens[3], NULL, 10);
	if (file->fps <= 0)
		return fap_problem(problem, size, 1, "FPS must be positive");
	return true;
}

/* Checks a mask line: 68 flags, the same as the first frame's. */
static bool fap_read_mask(char *line, long number, long frame,
			  struct fap_file *file, char *problem, size_t size)
{
	char *tokens[69];
	int count;
	if (!fap_split(line, tokens, 69, &count) || count != 68)
		return fap_problem(problem, size, number,
				   "the mask is not 68 flags with single spaces");
	bool mask[69] = { false };
	for (int i = 0; i < 68; i++) {
		if (strcmp(tokens[i], "0") != 0 && strcmp(tokens[i], "1") != 0)
			return fap_problem(problem, size, number,
					   "a mask flag is not 0 or 1");
		mask[i + 1] = tokens[i][0] == '1';
	}
	if (mask[1] || mask[2])
		return fap_problem(problem, size, number,
				   "FAP 1 or 2 is masked; they must never be");
	if (frame == 0) {
		memcpy(file->mask, mask, sizeof mask);
		file->masked = 0;
		for (int n = 1; n <= 68; n++)
			if (mask[n])
				file->numbers[file->masked++] = n;
		file->values = calloc((size_t)file->frame_count * file->masked + 1,
				      sizeof *file->values);
	} else if (memcmp(mask, file->mask, sizeof mask) != 0) {
		return fap_problem(problem, size, number,
				   "the mask differs from the first frame's");
	}
	return true;
}

/* Checks a value line: the frame number, then one integer per mask flag. */
static bool fap_read_values(char *line, long number, long frame,
			    struct fap_file *file, char *problem, size_t size)
{
	char *tokens[70];
	int count;
	if (!fap_split(line, tokens, 70, &count))
		return fap_problem(problem, size, number,
				   "the values are not separated by single spaces");
	if (count != file->masked + 1)
		return fap_problem(problem, size, number,
				   "the number of values does not match the mask");
	if (!fap_is_integer(tokens[0], false) || strtol(tokens[0], NULL, 10) != frame)
		return fap_problem(problem, size, number,
				   "the frame number is not the next in 0..N-1");
	for (int i = 1; i < count; i++) {
		if (!fap_is_integer(tokens[i], true))
			return fap_problem(problem, size, number,
					   "a value is not an integer");
		file->values[frame * file->masked + i - 1] =
			strtol(tokens[i], NULL, 10);
	}
	return true;
}

/*
 * Reads text (length bytes) as a FAP file. Returns true and fills *file
 * (fap_file_free it) when it follows every rule; otherwise returns false
 * with the broken rule in problem.
 */
static bool fap_read(const char *text, size_t length, struct fap_file *file,
		     char *problem, size_t size)
{
	memset(file, 0, sizeof *file);
	if (length == 0 || text[length - 1] != '\n')
		return fap_problem(problem, size, 0, "no final newline");
	if (length >= 2 && text[length - 2] == '\n')
		return fap_problem(problem, size, 0,
				   "a blank line, or more than one final newline");
	if (memchr(text, '\r', length))
		return fap_problem(problem, size, 0, "a CR: line ends must be LF");
	if (memchr(text, '\0', length))
		return fap_problem(problem, size, 0, "a NUL byte");
	char *copy = malloc(length + 1);
	memcpy(copy, text, length);
	copy[length] = '\0';
	bool ok = true;
	long number = 0, frame = 0;
	char *line = copy;
	while (ok && *line) {
		char *end = strchr(line, '\n');
		*end = '\0';
		number++;
		if (*line == '\0')
			ok = fap_problem(problem, size, number, "a blank line");
		else if (number == 1)
			ok = fap_read_header(line, file, problem, size);
		else if (frame >= file->frame_count)
			ok = fap_problem(problem, size, number,
					 "more frames than NFRAMES");
		else if (number % 2 == 0)
			ok = fap_read_mask(line, number, frame, file, problem, size);
		else
			ok = fap_read_values(line, number, frame++, file, problem,
					     size);
		line = end + 1;
	}
	free(copy);
	if (ok && (frame != file->frame_count || number % 2 == 0))
		ok = fap_problem(problem, size, number,
				 "fewer frames than NFRAMES, or a frame without "
				 "its values");
	if (!ok)
		fap_file_free(file);
	return ok;
}

#endif
