/*
 * A readable dump of reader records; see record_dump.h.
 */
#include "tests/record_dump.h"

int record_dump(const struct annotate_record *record, void *data)
{
	struct strbuf *dump = data;
	strbuf_printf(dump, "L%llu #%llu", (unsigned long long)record->line,
		      (unsigned long long)record->item);
	for (int c = 0; c < ANNOTATE_COLUMN_COUNT; c++)
		if (record->fields.values[c])
			strbuf_printf(dump, " %s=[%s]", annotate_column_name(c),
				      record->fields.values[c]);
	for (size_t i = 0; i < record->problem_count; i++)
		strbuf_printf(dump, " !%s", record->problems[i]);
	strbuf_append(dump, "\n");
	return OLHAR_OK;
}
