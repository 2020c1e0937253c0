/*
 * libFuzzer harness for the timecode parser: any text must parse or be
 * refused with a message, without a crash or undefined behaviour; a
 * timecode that parses must format to HH:MM:SS.mmm and parse back to the
 * same milliseconds. Seed corpus: tests/fuzz/timecode/.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "annotate/annotate.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *text = xmalloc(size + 1);
	memcpy(text, data, size);
	text[size] = '\0';
	struct olhar_error err = { OLHAR_OK, "" };
	int64_t ms = 0;
	/* The fps varies with the input, over the rates films have. */
	double fps = size > 0 ? 1 + data[0] % 60 : 24;
	if (annotate_timecode_parse(text, fps, &ms, &err) == OLHAR_OK) {
		char formatted[ANNOTATE_TIMECODE_SIZE];
		annotate_timecode_format(ms, formatted);
		int64_t again = -1;
		if (annotate_timecode_parse(formatted, fps, &again, &err) != OLHAR_OK ||
		    again != ms)
			abort();
	} else if (err.message[0] == '\0') {
		abort();
	}
	free(text);
	return 0;
}
