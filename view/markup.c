/*
 * view/markup.c: writing text into pages: escaped for XML and HTML, as a
 * string literal a script may hold, and bytes as base64.
 */
#include "view/view.h"

void view_append_escaped(struct strbuf *html, const char *text)
{
	for (const char *c = text ? text : ""; *c; c++) {
		switch (*c) {
		case '&': strbuf_append(html, "&amp;"); break;
		case '<': strbuf_append(html, "&lt;"); break;
		case '>': strbuf_append(html, "&gt;"); break;
		case '"': strbuf_append(html, "&quot;"); break;
		default:
			if ((unsigned char)*c < 0x20 && *c != '\n')
				strbuf_append_char(html, '?');
			else
				strbuf_append_char(html, *c);
		}
	}
}

/* Appends a JSON string literal that is also safe inside a script element
 * of an XHTML page: the characters <, >, & and the JavaScript line
 * separators are written as \u escapes. */
void view_append_script_string(struct strbuf *html, const char *text)
{
	strbuf_append_char(html, '"');
	for (const unsigned char *c = (const unsigned char *)text; *c; c++) {
		if (*c == '"' || *c == '\\') {
			strbuf_append_char(html, '\\');
			strbuf_append_char(html, (char)*c);
		} else if (*c < 0x20 || *c == '<' || *c == '>' || *c == '&') {
			strbuf_printf(html, "\\u%04x", *c);
		} else if (c[0] == 0xE2 && c[1] == 0x80 &&
			   (c[2] == 0xA8 || c[2] == 0xA9)) {
			strbuf_printf(html, "\\u%04x", c[2] == 0xA8 ? 0x2028 : 0x2029);
			c += 2;
		} else {
			strbuf_append_char(html, (char)*c);
		}
	}
	strbuf_append_char(html, '"');
}

/* Appends count bytes as base64 (RFC 4648, with padding). */
void view_append_base64(struct strbuf *html, const unsigned char *bytes,
			size_t count)
{
	static const char alphabet[] =
		"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
	char quad[4];
	for (size_t i = 0; i < count; i += 3) {
		unsigned long group = (unsigned long)bytes[i] << 16;
		if (i + 1 < count)
			group |= (unsigned long)bytes[i + 1] << 8;
		if (i + 2 < count)
			group |= bytes[i + 2];
		quad[0] = alphabet[(group >> 18) & 63];
		quad[1] = alphabet[(group >> 12) & 63];
		quad[2] = i + 1 < count ? alphabet[(group >> 6) & 63] : '=';
		quad[3] = i + 2 < count ? alphabet[group & 63] : '=';
		strbuf_append_bytes(html, quad, 4);
	}
}

