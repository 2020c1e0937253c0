/*
 * libFuzzer harness for the ELAN document reader of `annotate import`
 * (annotate/eaf_read.c, which this harness reaches through the module's
 * internal header, as no other module may): any bytes must be read
 * observation by observation or refused with a message, without a crash,
 * a leak or undefined behaviour. Seed corpus: tests/fuzz/eaf/.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "annotate/internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Touches every value of a record, as an import would. */
static int visit(const struct annotate_record *record, void *data)
{
	size_t *total = data;
	*total += record->problem_count + (size_t)record->line;
	for (int c = 0; c < ANNOTATE_COLUMN_COUNT; c++)
		if (record->fields.values[c])
			*total += strlen(record->fields.values[c]);
	return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size == 0)
		return 0;
	FILE *stream = fmemopen((void *)data, size, "r");
	if (stream == NULL)
		return 0;
	struct olhar_error err = { OLHAR_OK, "" };
	size_t total = 0;
	if (eaf_read(stream, "fuzz", "Up", visit, &total, NULL, NULL, &err) !=
		    OLHAR_OK &&
	    err.message[0] == '\0')
		abort();
	fclose(stream);
	return 0;
}
