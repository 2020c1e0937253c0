/*
 * libFuzzer harness for the GDL loader: any bytes must load or be refused
 * without a crash, a leak or undefined behaviour; a document that loads
 * must emit a text that loads back and emits the same bytes (fmt is
 * idempotent). Seed corpus: tests/fuzz/gdl/. Built and run by `make fuzz`
 * (clang, -fsanitize=fuzzer,address,undefined).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "gdl/gdl.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct gdl_document document;
	struct gdl_problems problems;
	struct olhar_error err;
	int status = gdl_load("fuzz.gdl", (const char *)data, size, 0, &document,
			      &problems, &err);
	if (status != OLHAR_OK) {
		if (problems.count == 0)
			abort();
		gdl_problems_free(&problems);
		return 0;
	}
	struct strbuf first = {0}, second = {0};
	gdl_emit(&document, NULL, &first);
	gdl_document_free(&document);
	if (gdl_load("fuzz.gdl", first.data, first.length, 0, &document,
		     &problems, &err) != OLHAR_OK)
		abort();
	gdl_emit(&document, NULL, &second);
	if (strcmp(first.data, second.data) != 0)
		abort();
	gdl_document_free(&document);
	strbuf_free(&first);
	strbuf_free(&second);
	return 0;
}
