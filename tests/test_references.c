/*
 * The references of everything shipped: code, help texts, the man page
 * and the docs cite docs/design.md §N, a module page's numbered section
 * (docs/gdl.md §5) or heading (docs/generate.md, "The FAP file"), and the
 * pages link each other (generate.md#the-fap-file). Each such reference
 * must name a file and a section that exist, and no text may point to a
 * document outside the repository.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <ctype.h>
#include <dirent.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/base.h"
#include "tests/harness.h"

/* What a walk found: the problems, one a line, and how much it read. */
struct walk {
	const char *root;
	struct strbuf problems;
	int files;
	int references;   /* docs/NAME.md mentions and links checked */
};

/* Names of what lies outside the repository, written in two pieces so
 * that this file does not name them itself. */
static const char *const outside_pieces[][2] = {
	{ "DESIGN", ".md" },
	{ "/work", "/" },
	{ "shared/", "seed" },
	{ "../", "shared" },
};

/* The GitHub anchor of a heading's text: lower case, letters, digits,
 * '-' and '_' kept (and bytes beyond ASCII), spaces made '-', the rest
 * dropped. A new string. */
static char *heading_anchor(const char *text, size_t length)
{
	struct strbuf anchor = { 0 };
	strbuf_append(&anchor, "");
	for (size_t i = 0; i < length; i++) {
		unsigned char c = (unsigned char)text[i];
		if (c == ' ')
			strbuf_append_char(&anchor, '-');
		else if (isalnum(c) || c == '-' || c == '_' || c >= 0x80)
			strbuf_append_char(&anchor, (char)tolower(c));
	}
	return strbuf_take(&anchor);
}

/* True when the Markdown text has a heading that matches: by its anchor
 * (anchor not NULL), by its number ("5" matches "## 5. …"), or by its
 * words with the backticks dropped ("olhar coverage"), up to a colon or a
 * parenthesis. */
static bool has_heading(const char *text, const char *anchor,
			const char *number, const char *words)
{
	bool in_code = false;
	for (const char *line = text; line && *line;) {
		const char *end = strchr(line, '\n');
		size_t length = end ? (size_t)(end - line) : strlen(line);
		if (length >= 3 && strncmp(line, "```", 3) == 0)
			in_code = !in_code;
		if (!in_code && line[0] == '#') {
			const char *title = line;
			while (*title == '#')
				title++;
			while (*title == ' ')
				title++;
			size_t title_length = length - (size_t)(title - line);
			bool match = false;
			if (anchor) {
				char *own = heading_anchor(title, title_length);
				match = strcmp(own, anchor) == 0;
				free(own);
			} else if (number) {
				size_t digits = strlen(number);
				match = title_length > digits &&
					strncmp(title, number, digits) == 0 &&
					title[digits] == '.';
			} else {
				struct strbuf plain = { 0 };
				strbuf_append(&plain, "");
				for (size_t i = 0; i < title_length; i++)
					if (title[i] != '`')
						strbuf_append_char(&plain, title[i]);
				/* "Engines" names "Engines: ARKit …", and "The
				 * parameter set" "The parameter set (every …)". */
				size_t count = strlen(words);
				match = strncmp(plain.data, words, count) == 0 &&
					(plain.data[count] == '\0' ||
					 plain.data[count] == ':' ||
					 strncmp(plain.data + count, " (", 2) == 0);
				strbuf_free(&plain);
			}
			if (match)
				return true;
		}
		line = end ? end + 1 : NULL;
	}
	return false;
}

/* Reads root/relative (NULL when it is not a readable file). */
static char *read_relative(const char *root, const char *relative)
{
	char *path = path_join(root, relative);
	char *text = file_read(path);
	free(path);
	return text;
}

/* Records a problem of file at line. */
static void problem(struct walk *walk, const char *file, int line,
		    const char *format, const char *what)
{
	strbuf_printf(&walk->problems, "%s:%d: ", file, line);
	strbuf_printf(&walk->problems, format, what);
	strbuf_append_char(&walk->problems, '\n');
}

/* The line number of position in text. */
static int line_of(const char *text, const char *position)
{
	int line = 1;
	for (const char *p = text; p < position; p++)
		line += *p == '\n';
	return line;
}

/* Checks the section a mention of docs/NAME.md names right after it:
 * " §N" or ', "Heading"'. */
static void check_section(struct walk *walk, const char *file, int line,
			  const char *page, const char *page_text,
			  const char *after)
{
	char shown[256];
	if (strncmp(after, " §", strlen(" §")) == 0) {
		const char *digits = after + strlen(" §");
		size_t count = strspn(digits, "0123456789");
		if (count == 0 || count > 3)
			return;
		char number[4];
		memcpy(number, digits, count);
		number[count] = '\0';
		if (!has_heading(page_text, NULL, number, NULL)) {
			snprintf(shown, sizeof shown, "%s §%s", page, number);
			problem(walk, file, line, "%s: no such section", shown);
		}
	} else if (strncmp(after, ", \"", 3) == 0) {
		const char *words = after + 3;
		const char *close = strchr(words, '"');
		const char *newline = strchr(words, '\n');
		if (close == NULL || (newline && newline < close) ||
		    close - words > 100)
			return;
		char heading[101];
		memcpy(heading, words, (size_t)(close - words));
		heading[close - words] = '\0';
		/* (A heading broken over two comment lines is passed over.) */
		if (!has_heading(page_text, NULL, NULL, heading)) {
			snprintf(shown, sizeof shown, "%s, \"%s\"", page, heading);
			problem(walk, file, line, "%s: no such heading", shown);
		}
	}
}

/* Checks every "docs/NAME.md" in text: the page exists, and so does the
 * section named after it. */
static void check_mentions(struct walk *walk, const char *file,
			   const char *text)
{
	for (const char *at = strstr(text, "docs/"); at;
	     at = strstr(at + 1, "docs/")) {
		const char *name = at + strlen("docs/");
		size_t length = strspn(name, "abcdefghijklmnopqrstuvwxyz0123456789_-");
		if (length == 0 || strncmp(name + length, ".md", 3) != 0)
			continue;
		char page[64];
		if (length + 9 > sizeof page)
			continue;
		snprintf(page, sizeof page, "docs/%.*s.md", (int)length, name);
		walk->references++;
		int line = line_of(text, at);
		char *page_text = read_relative(walk->root, page);
		if (page_text == NULL) {
			problem(walk, file, line, "%s: no such file", page);
			continue;
		}
		check_section(walk, file, line, page, page_text, name + length + 3);
		free(page_text);
	}
}

/* Checks every Markdown link of a page in folder: a local target exists,
 * and a #anchor names a heading of the page it points to. */
static void check_links(struct walk *walk, const char *file, const char *folder,
			const char *text)
{
	for (const char *at = strstr(text, "]("); at; at = strstr(at + 1, "](")) {
		const char *target = at + 2;
		size_t length = strcspn(target, ") \n");
		if (target[length] != ')' || length == 0 ||
		    strncmp(target, "http://", 7) == 0 ||
		    strncmp(target, "https://", 8) == 0 ||
		    strncmp(target, "mailto:", 7) == 0)
			continue;
		walk->references++;
		int line = line_of(text, at);
		char link[512];
		if (length >= sizeof link)
			continue;
		memcpy(link, target, length);
		link[length] = '\0';
		char *hash = strchr(link, '#');
		const char *anchor = NULL;
		if (hash) {
			*hash = '\0';
			anchor = hash + 1;
		}
		char *linked = link[0] ? NULL : xstrdup(text);
		if (link[0]) {
			struct strbuf relative = { 0 };
			if (folder[0])
				strbuf_printf(&relative, "%s/", folder);
			strbuf_append(&relative, link);
			char *path = path_join(walk->root, relative.data);
			if (!file_exists(path))
				problem(walk, file, line, "%s: no such file", link);
			else if (anchor && text_ends_with(link, ".md"))
				linked = file_read(path);
			free(path);
			strbuf_free(&relative);
		}
		if (anchor && linked && !has_heading(linked, anchor, NULL, NULL))
			problem(walk, file, line, "#%s: no such heading", anchor);
		free(linked);
	}
}

/* Checks one file of the tree (relative to the root). */
static void check_file(struct walk *walk, const char *relative)
{
	char *text = read_relative(walk->root, relative);
	if (text == NULL)
		return;
	walk->files++;
	for (size_t i = 0; i < sizeof outside_pieces / sizeof outside_pieces[0]; i++) {
		char outside[32];
		snprintf(outside, sizeof outside, "%s%s", outside_pieces[i][0],
			 outside_pieces[i][1]);
		const char *at = strstr(text, outside);
		/* "dir/work/olhar.db" is a path of a test's own. */
		while (at && at > text && outside[0] == '/' &&
		       (isalnum((unsigned char)at[-1]) || at[-1] == '_'))
			at = strstr(at + 1, outside);
		if (at)
			problem(walk, relative, line_of(text, at),
				"'%s' refers outside the repository", outside);
	}
	check_mentions(walk, relative, text);
	if (text_ends_with(relative, ".md")) {
		char *folder = xstrdup(relative);
		char *slash = strrchr(folder, '/');
		if (slash)
			*slash = '\0';
		else
			folder[0] = '\0';
		check_links(walk, relative, folder, text);
		free(folder);
	}
	free(text);
}

/* Walks the folder (relative to the root; "" for the root itself),
 * leaving out what is not shipped: the build, git's own files, the
 * browser tests' installed packages and the fuzz corpora. */
static void walk_folder(struct walk *walk, const char *relative)
{
	char *path = relative[0] ? path_join(walk->root, relative)
				 : xstrdup(walk->root);
	DIR *folder = opendir(path);
	free(path);
	if (folder == NULL)
		return;
	struct dirent *entry;
	while ((entry = readdir(folder)) != NULL) {
		const char *name = entry->d_name;
		if (name[0] == '.' && strcmp(name, ".ci") != 0)
			continue;
		struct strbuf child = { 0 };
		if (relative[0])
			strbuf_printf(&child, "%s/", relative);
		strbuf_append(&child, name);
		char *full = path_join(walk->root, child.data);
		struct stat info;
		bool skipped = strcmp(child.data, "build") == 0 ||
			       strcmp(name, "node_modules") == 0 ||
			       (strncmp(child.data, "tests/fuzz/", 11) == 0 &&
				!text_ends_with(name, ".c"));
		if (!skipped && lstat(full, &info) == 0) {
			if (S_ISDIR(info.st_mode))
				walk_folder(walk, child.data);
			else if (S_ISREG(info.st_mode) && info.st_size < (1 << 20) &&
				 !text_ends_with(name, ".png") &&
				 !text_ends_with(name, ".db"))
				check_file(walk, child.data);
		}
		free(full);
		strbuf_free(&child);
	}
	closedir(folder);
}

/* The repository's own references all hold. */
static void test_every_reference_holds(void **state)
{
	(void)state;
	struct walk walk = { 0 };
	char *root = source_path("");
	walk.root = root;
	strbuf_append(&walk.problems, "");
	walk_folder(&walk, "");
	if (walk.problems.length > 0)
		fail_msg("references that do not hold:\n%s", walk.problems.data);
	/* The walk read the tree: every module's files and the docs. */
	assert_true(walk.files > 150);
	assert_true(walk.references > 100);
	strbuf_free(&walk.problems);
	free(root);
}

/* A tree with one of each broken reference gets each reported, with its
 * file and line. */
static void test_broken_references_are_reported(void **state)
{
	(void)state;
	char *root = scratch_dir();
	char *docs = path_join(root, "docs");
	assert_int_equal(mkdir(docs, 0777), 0);
	char *page = path_join(docs, "design.md");
	file_write(page, "# Design\n\n## 1. The pipeline\n\n## Files\n\n"
			 "[ok](design.md#1-the-pipeline) [gone](design.md#2-layout)\n"
			 "[none](missing.md) [self](#files)\n");
	char *code = path_join(root, "code.c");
	struct strbuf text = { 0 };
	strbuf_printf(&text, "/* docs/design.md §1, docs/design.md §7,\n"
			     " * docs/design.md, \"Files\", docs/design.md, \"Nothing\",\n"
			     " * %sother.md, %s%s §2 */\n",
		      "docs/", outside_pieces[0][0], outside_pieces[0][1]);
	file_write(code, text.data);
	struct walk walk = { root, { 0 }, 0, 0 };
	strbuf_append(&walk.problems, "");
	walk_folder(&walk, "");
	/* The walk's order is the folder's: compare the sorted lines. */
	char *sorted = NULL;
	char *listing = path_join(root, "problems");
	file_write(listing, walk.problems.data);
	assert_int_equal(shell(&sorted, "LC_ALL=C sort '%s'", listing), 0);
	struct strbuf expected = { 0 };
	strbuf_printf(&expected,
		      "code.c:1: docs/design.md §7: no such section\n"
		      "code.c:2: docs/design.md, \"Nothing\": no such heading\n"
		      "code.c:3: '%s%s' refers outside the repository\n"
		      "code.c:3: %sother.md: no such file\n"
		      "docs/design.md:7: #2-layout: no such heading\n"
		      "docs/design.md:8: missing.md: no such file\n",
		      outside_pieces[0][0], outside_pieces[0][1], "docs/");
	assert_string_equal(sorted, expected.data);
	strbuf_free(&expected);
	assert_int_equal(walk.files, 2);
	free(sorted);
	free(listing);
	strbuf_free(&walk.problems);
	strbuf_free(&text);
	scratch_remove(root);
	free(code);
	free(page);
	free(docs);
	free(root);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_every_reference_holds),
		cmocka_unit_test(test_broken_references_are_reported),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
