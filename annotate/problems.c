/*
 * The problems of a record, shared by the CSV and JSON readers.
 */
#include <stdlib.h>
#include <string.h>

#include "annotate/internal.h"

void problem_list_add(struct problem_list *list, const char *column,
		      const char *message)
{
	if (list->count == list->capacity) {
		list->capacity = list->capacity ? list->capacity * 2 : 8;
		list->messages = xrealloc(list->messages,
					  list->capacity * sizeof *list->messages);
	}
	struct strbuf text = {0};
	if (column)
		strbuf_printf(&text, "%s: %s", column, message);
	else
		strbuf_append(&text, message);
	list->messages[list->count++] = strbuf_take(&text);
}

void problem_list_clear(struct problem_list *list)
{
	for (size_t i = 0; i < list->count; i++)
		free(list->messages[i]);
	list->count = 0;
}

void problem_list_free(struct problem_list *list)
{
	problem_list_clear(list);
	free(list->messages);
	memset(list, 0, sizeof *list);
}

bool field_text_check(struct problem_list *list, enum annotate_column column,
		      const char *text, size_t length)
{
	const char *name = annotate_column_name(column);
	if (memchr(text, '\0', length)) {
		problem_list_add(list, name, "contains a NUL byte");
		return false;
	}
	if (!utf8_valid(text, length)) {
		problem_list_add(list, name, "not valid UTF-8");
		return false;
	}
	return true;
}
