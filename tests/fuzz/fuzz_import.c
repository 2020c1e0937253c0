/*
 * libFuzzer harness for the CSV and JSON readers that import observations:
 * any bytes must be read record by record or refused with a message,
 * without a crash, a leak or undefined behaviour. The same input goes
 * through both readers. Seed corpus: tests/fuzz/import/.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "annotate/annotate.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Touches every field of a record, as an import would. */
static int visit(const struct annotate_record *record, void *data)
{
	size_t *total = data;
	*total += record->problem_count + (size_t)record->line;
	return 0;
}

/* Runs one reader over the bytes; a refusal must say why. */
static void read_with(int (*reader)(FILE *, const char *, annotate_record_fn *,
				    void *, struct olhar_error *),
		      const uint8_t *data, size_t size)
{
	FILE *stream = fmemopen((void *)data, size, "r");
	if (stream == NULL)
		return;
	struct olhar_error err = { OLHAR_OK, "" };
	size_t total = 0;
	if (reader(stream, "fuzz", visit, &total, &err) != OLHAR_OK &&
	    err.message[0] == '\0')
		abort();
	fclose(stream);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size == 0)
		return 0;
	read_with(annotate_csv_read, data, size);
	read_with(annotate_json_read, data, size);
	return 0;
}
