/*
 * gdl/scan.c: what only the source text can tell.
 *
 * Lua forgets, once a table constructor has run, that a key was written in
 * it twice: `{ behavior = {...}, behavior = {...} }` keeps the last value
 * silently. The thesis' own scripts do exactly that (two `behavior =`
 * lines, one meant to be commented out), so olhar reads the tokens of the
 * text and reports every name key given twice in one constructor, with
 * both lines. The scan runs only on text Lua has already parsed, so it can
 * be a plain tokenizer: it needs no grammar beyond braces, brackets,
 * parentheses and the keywords that open and close blocks.
 *
 * It also finds a file's leading comment, which `gdl fmt` keeps.
 */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "gdl/internal.h"

enum token_kind { TOKEN_END, TOKEN_NAME, TOKEN_OTHER, TOKEN_SYMBOL };

/* One token: a name, a one-character symbol among { } ( ) [ ] = , ; or
 * anything else (strings, numbers, other operators) as TOKEN_OTHER. */
struct token {
	enum token_kind kind;
	const char *start;
	size_t length;
	int line;
	char symbol;
};

struct scanner {
	const char *p, *end;
	int line;
};

/* Steps over one line break (\n, \r, \r\n or \n\r), counting it. */
static void skip_newline(struct scanner *s)
{
	char first = *s->p++;
	if (s->p < s->end && (*s->p == '\n' || *s->p == '\r') && *s->p != first)
		s->p++;
	s->line++;
}

/* At '[': returns the level of a long bracket ("[==[" is 2), or -1 when
 * this is a plain '['. Does not move. */
static int long_bracket_level(const struct scanner *s)
{
	const char *q = s->p + 1;
	int level = 0;
	while (q < s->end && *q == '=') {
		q++;
		level++;
	}
	return q < s->end && *q == '[' ? level : -1;
}

/* Skips a long string or comment body that opens at s->p with level. */
static void skip_long_bracket(struct scanner *s, int level)
{
	s->p += (size_t)level + 2;
	while (s->p < s->end) {
		if (*s->p == ']') {
			const char *q = s->p + 1;
			int closing = 0;
			while (q < s->end && *q == '=') {
				q++;
				closing++;
			}
			if (closing == level && q < s->end && *q == ']') {
				s->p = q + 1;
				return;
			}
			s->p++;
		} else if (*s->p == '\n' || *s->p == '\r') {
			skip_newline(s);
		} else {
			s->p++;
		}
	}
}

/* Skips a quoted string opening at s->p. */
static void skip_short_string(struct scanner *s)
{
	char quote = *s->p++;
	while (s->p < s->end && *s->p != quote) {
		if (*s->p == '\\' && s->p + 1 < s->end) {
			s->p++;
			if (*s->p == '\n' || *s->p == '\r')
				skip_newline(s);
			else
				s->p++;
		} else if (*s->p == '\n' || *s->p == '\r') {
			return;
		} else {
			s->p++;
		}
	}
	if (s->p < s->end)
		s->p++;
}

/* Skips white space and comments. */
static void skip_space(struct scanner *s)
{
	while (s->p < s->end) {
		char c = *s->p;
		if (c == '\n' || c == '\r') {
			skip_newline(s);
		} else if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
			s->p++;
		} else if (c == '-' && s->p + 1 < s->end && s->p[1] == '-') {
			s->p += 2;
			int level = s->p < s->end && *s->p == '['
					    ? long_bracket_level(s)
					    : -1;
			if (level >= 0) {
				skip_long_bracket(s, level);
			} else {
				while (s->p < s->end && *s->p != '\n' &&
				       *s->p != '\r')
					s->p++;
			}
		} else {
			return;
		}
	}
}

/* True for the characters that may continue a numeral. */
static bool numeral_char(const char *p, const char *start)
{
	unsigned char c = (unsigned char)*p;
	if (isalnum(c) || c == '.' || c == '_')
		return true;
	if ((c == '+' || c == '-') && p > start) {
		char before = p[-1];
		return before == 'e' || before == 'E' || before == 'p' ||
		       before == 'P';
	}
	return false;
}

/* Reads the next token. */
static void next_token(struct scanner *s, struct token *token)
{
	skip_space(s);
	token->start = s->p;
	token->line = s->line;
	token->symbol = 0;
	if (s->p >= s->end) {
		token->kind = TOKEN_END;
		token->length = 0;
		return;
	}
	unsigned char c = (unsigned char)*s->p;
	if (isalpha(c) || c == '_') {
		while (s->p < s->end &&
		       (isalnum((unsigned char)*s->p) || *s->p == '_'))
			s->p++;
		token->kind = TOKEN_NAME;
	} else if (isdigit(c) ||
		   (c == '.' && s->p + 1 < s->end &&
		    isdigit((unsigned char)s->p[1]))) {
		const char *start = s->p;
		while (s->p < s->end && numeral_char(s->p, start))
			s->p++;
		token->kind = TOKEN_OTHER;
	} else if (c == '"' || c == '\'') {
		skip_short_string(s);
		token->kind = TOKEN_OTHER;
	} else if (c == '[' && long_bracket_level(s) >= 0) {
		skip_long_bracket(s, long_bracket_level(s));
		token->kind = TOKEN_OTHER;
	} else if (c == '=' && s->p + 1 < s->end && s->p[1] == '=') {
		s->p += 2;
		token->kind = TOKEN_OTHER;
	} else if ((c == '<' || c == '>' || c == '~') && s->p + 1 < s->end &&
		   s->p[1] == '=') {
		s->p += 2;
		token->kind = TOKEN_OTHER;
	} else if (strchr("{}()[]=,;", c) != NULL) {
		s->p++;
		token->kind = TOKEN_SYMBOL;
		token->symbol = (char)c;
	} else {
		s->p++;
		token->kind = TOKEN_OTHER;
	}
	token->length = (size_t)(s->p - token->start);
}

/* True when the name token is the keyword word. */
static bool is_keyword(const struct token *token, const char *word)
{
	return token->kind == TOKEN_NAME && token->length == strlen(word) &&
	       memcmp(token->start, word, token->length) == 0;
}

/* A key written in a constructor: where its name is and its line. */
struct written_key {
	const char *name;
	size_t length;
	int line;
};

/* An open table constructor: the block and bracket depths it opened at
 * (its own keys are written at exactly those) and its keys so far. */
struct constructor {
	int blocks, brackets;
	size_t count, capacity;
	struct written_key *keys;
};

/* Everything the scan tracks. */
struct key_scan {
	struct constructor *open;
	size_t depth, capacity;
	int blocks, brackets;
	struct gdl_report *report;
};

/* Opens a constructor at the current depths. */
static void constructor_push(struct key_scan *scan)
{
	if (scan->depth == scan->capacity) {
		scan->capacity = scan->capacity ? scan->capacity * 2 : 16;
		scan->open = xrealloc(scan->open,
				      scan->capacity * sizeof *scan->open);
	}
	struct constructor *top = &scan->open[scan->depth++];
	memset(top, 0, sizeof *top);
	top->blocks = scan->blocks;
	top->brackets = scan->brackets;
}

/* Closes the innermost constructor. */
static void constructor_pop(struct key_scan *scan)
{
	if (scan->depth == 0)
		return;
	free(scan->open[--scan->depth].keys);
}

/* Records key in the innermost constructor, reporting a repeat. */
static void constructor_add_key(struct key_scan *scan,
				const struct token *key)
{
	struct constructor *top = &scan->open[scan->depth - 1];
	for (size_t i = 0; i < top->count; i++) {
		if (top->keys[i].length == key->length &&
		    memcmp(top->keys[i].name, key->start, key->length) == 0) {
			gdl_report_line(scan->report, key->line,
					"key '%.*s' is given twice in one table "
					"(first at line %d); Lua would silently "
					"keep the last one only: remove one or "
					"comment it out",
					(int)key->length, key->start,
					top->keys[i].line);
			return;
		}
	}
	if (top->count == top->capacity) {
		top->capacity = top->capacity ? top->capacity * 2 : 8;
		top->keys = xrealloc(top->keys, top->capacity * sizeof *top->keys);
	}
	top->keys[top->count++] =
		(struct written_key){ key->start, key->length, key->line };
}

/* True when a name right now would be a key of the innermost
 * constructor (not inside a nested block or bracket of it). */
static bool at_constructor_level(const struct key_scan *scan)
{
	if (scan->depth == 0)
		return false;
	const struct constructor *top = &scan->open[scan->depth - 1];
	return top->blocks == scan->blocks && top->brackets == scan->brackets;
}

/* Follows block keywords and brackets. */
static void track_depths(struct key_scan *scan, const struct token *token)
{
	if (is_keyword(token, "function") || is_keyword(token, "if") ||
	    is_keyword(token, "do") || is_keyword(token, "repeat"))
		scan->blocks++;
	else if (is_keyword(token, "end") || is_keyword(token, "until"))
		scan->blocks--;
	else if (token->symbol == '(' || token->symbol == '[')
		scan->brackets++;
	else if (token->symbol == ')' || token->symbol == ']')
		scan->brackets--;
}

void gdl_scan_duplicate_keys(const char *text, size_t length,
			     struct gdl_report *report)
{
	struct scanner s = { text, text + length, 1 };
	struct key_scan scan = { 0 };
	scan.report = report;
	struct token previous = { TOKEN_SYMBOL, text, 0, 1, ';' };
	struct token token, candidate = { 0 };
	bool have_candidate = false;
	for (next_token(&s, &token); token.kind != TOKEN_END;
	     next_token(&s, &token)) {
		if (have_candidate && token.symbol == '=')
			constructor_add_key(&scan, &candidate);
		have_candidate = false;
		if (token.kind == TOKEN_NAME && at_constructor_level(&scan) &&
		    (previous.symbol == '{' || previous.symbol == ',' ||
		     previous.symbol == ';')) {
			candidate = token;
			have_candidate = true;
		}
		if (token.symbol == '{')
			constructor_push(&scan);
		else if (token.symbol == '}')
			constructor_pop(&scan);
		else
			track_depths(&scan, &token);
		previous = token;
	}
	while (scan.depth > 0)
		constructor_pop(&scan);
	free(scan.open);
}

/* Appends one comment line's text (after "--" and one space) to buf. */
static void append_comment_line(struct strbuf *buf, const char *start,
				const char *end)
{
	if (start < end && *start == ' ')
		start++;
	while (end > start && (end[-1] == ' ' || end[-1] == '\t'))
		end--;
	if (buf->length > 0)
		strbuf_append_char(buf, '\n');
	strbuf_append_bytes(buf, start, (size_t)(end - start));
}

char *gdl_leading_comment(const char *text, size_t length)
{
	const char *p = text, *end = text + length;
	if (length >= 3 && memcmp(p, "\xEF\xBB\xBF", 3) == 0)
		p += 3;
	struct strbuf buf = {0};
	bool any = false;
	while (p < end) {
		const char *line_end = p;
		while (line_end < end && *line_end != '\n' && *line_end != '\r')
			line_end++;
		const char *q = p;
		while (q < line_end && (*q == ' ' || *q == '\t'))
			q++;
		bool comment = line_end - q >= 2 && q[0] == '-' && q[1] == '-';
		/* A long comment ("--[[") is not a line comment: stop. */
		if (comment && line_end - q >= 3 && q[2] == '[')
			comment = false;
		if (!comment)
			break;
		append_comment_line(&buf, q + 2, line_end);
		any = true;
		p = line_end;
		if (p < end && *p == '\r')
			p++;
		if (p < end && *p == '\n')
			p++;
	}
	if (!any) {
		strbuf_free(&buf);
		return NULL;
	}
	return strbuf_take(&buf);
}
