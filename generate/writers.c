/*
 * generate/writers.c: the files the generator's output goes to. The FAP
 * file follows docs/generate.md, "The FAP file", to the letter (what Xface and Greta both
 * read); the trace and events files are CSV (RFC 4180) with the headers
 * docs/generate.md documents. Integers are formatted by hand: the FAP file
 * of a long animation is mostly integers, and printf would be most of the
 * time spent writing it.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "generate/internal.h"

/* The mask line: FAPs 1..68, set for exactly generator_fap_numbers. */
static const char fap_mask_line[] =
	"0 0 1 0 0 1 1 0 0 0 0 1 1 0 0 0 0 0 1 1 1 1 1 1 1 1 0 0 1 1 1 1 1 1 "
	"1 1 0 0 0 0 0 0 0 0 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";

/* "00" "01" ... "99": two digits at a time. */
static const char digit_pairs[] =
	"00010203040506070809101112131415161718192021222324252627282930313233"
	"34353637383940414243444546474849505152535455565758596061626364656667"
	"6869707172737475767778798081828384858687888990919293949596979899";

/* Digits are made from the right, two at a time. */
char *format_integer(char *p, long long value)
{
	unsigned long long magnitude = value < 0 ? 0ULL - (unsigned long long)value
						 : (unsigned long long)value;
	char digits[24];
	char *end = digits + sizeof digits, *first = end;
	while (magnitude >= 100) {
		first -= 2;
		memcpy(first, digit_pairs + 2 * (magnitude % 100), 2);
		magnitude /= 100;
	}
	if (magnitude >= 10) {
		first -= 2;
		memcpy(first, digit_pairs + 2 * magnitude, 2);
	} else {
		*--first = (char)('0' + magnitude);
	}
	if (value < 0)
		*p++ = '-';
	memcpy(p, first, (size_t)(end - first));
	return p + (end - first);
}

/* Writes millionths / 1e6 with six decimals (|millionths| < 2^30 + 1):
 * every number of the engines' files. In 32 bits, the fraction two digits
 * at a time. Returns the end. */
static char *format_millionths(char *p, int millionths)
{
	uint32_t magnitude = millionths < 0 ? 0U - (uint32_t)millionths
					    : (uint32_t)millionths;
	if (millionths < 0)
		*p++ = '-';
	uint32_t integral = magnitude / 1000000, fraction = magnitude % 1000000;
	if (integral < 10)
		*p++ = (char)('0' + integral);
	else
		p = format_integer(p, (long long)integral);
	*p++ = '.';
	uint32_t rest = fraction % 10000;
	memcpy(p, digit_pairs + 2 * (fraction / 10000), 2);
	memcpy(p + 2, digit_pairs + 2 * (rest / 100), 2);
	memcpy(p + 4, digit_pairs + 2 * (rest % 100), 2);
	return p + 6;
}

char *format_fixed(char *p, double value, int decimals)
{
	static const double scales[7] = { 1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6 };
	static const char zero[] = "0.000000";
	if (decimals < 0)
		decimals = 0;
	if (decimals > 6)
		decimals = 6;
	size_t zero_length = decimals ? (size_t)decimals + 2 : 1;
	if (value == 0.0) { /* most blendshapes of most frames: no rounding */
		memcpy(p, zero, zero_length);
		return p + zero_length;
	}
	/* round()'s result: generator_round_half_away's, inline for the
	 * numbers within its small range. */
	double product = value * scales[decimals];
	bool small = fabs(product) < GENERATOR_ROUND_SMALL_LIMIT;
	double scaled = small ? generator_round_small(product) : round(product);
	if (small && decimals == 6 && scaled != 0.0)
		return format_millionths(p, (int)scaled);
	if (!(fabs(scaled) < 9e15)) /* NaN, infinities: nothing sensible */
		scaled = 0.0;
	if (scaled == 0.0) { /* rounded to zero */
		memcpy(p, zero, zero_length);
		return p + zero_length;
	}
	long long whole = (long long)scaled;
	unsigned long long magnitude = whole < 0 ? 0ULL - (unsigned long long)whole
						 : (unsigned long long)whole;
	unsigned long long unit = (unsigned long long)scales[decimals];
	unsigned long long integral = magnitude / unit;
	unsigned long long fraction = magnitude % unit;
	if (whole < 0)
		*p++ = '-';
	if (integral < 10)
		*p++ = (char)('0' + integral);
	else
		p = format_integer(p, (long long)integral);
	if (decimals > 0) {
		*p++ = '.';
		/* The fraction's digits from the right, two at a time. */
		int i = decimals;
		for (; i >= 2; i -= 2) {
			memcpy(p + i - 2, digit_pairs + 2 * (fraction % 100), 2);
			fraction /= 100;
		}
		if (i == 1)
			p[0] = (char)('0' + fraction % 10);
		p += decimals;
	}
	return p;
}

size_t fap_header_name_length(const char *name)
{
	size_t length = strlen(name);
	if (length <= FAP_NAME_MAX)
		return length;
	/* Cut before a UTF-8 continuation byte never: back up to the start
	 * of the character that would be split. */
	size_t cut = FAP_NAME_MAX;
	while (cut > 0 && ((unsigned char)name[cut] & 0xC0) == 0x80)
		cut--;
	return cut;
}

/* The most bytes a header takes: "2.1 ", the name, two numbers. */
#define FAP_HEADER_MAX (4 + FAP_NAME_MAX + 2 * 24)

/* Writes the header line at p (at most FAP_HEADER_MAX bytes); returns the
 * end. */
static char *format_header(char *p, const char *name, int fps,
			   long long frame_count)
{
	memcpy(p, "2.1 ", 4);
	p += 4;
	if (name == NULL || name[0] == '\0')
		name = "olhar";
	size_t length = fap_header_name_length(name);
	for (size_t i = 0; i < length; i++) {
		unsigned char c = (unsigned char)name[i];
		*p++ = (char)(c <= ' ' || c == 0x7F ? '_' : c);
	}
	*p++ = ' ';
	p = format_integer(p, fps);
	*p++ = ' ';
	p = format_integer(p, frame_count);
	*p++ = '\n';
	return p;
}

void fap_write_header(FILE *stream, const char *name, int fps,
		      long long frame_count)
{
	char line[FAP_HEADER_MAX];
	char *end = format_header(line, name, fps, frame_count);
	fwrite(line, 1, (size_t)(end - line), stream);
}

/* The most bytes one frame takes: the mask line, the frame number, and
 * per FAP a space, a sign and ten digits. */
#define FAP_FRAME_MAX (sizeof fap_mask_line + 24 + GENERATOR_FAP_COUNT * 12)
/* The writer's buffer: frames are handed to the stream this much at a
 * time. */
#define FAP_WRITER_BUFFER (64 * 1024)

/* The FAP values whose texts a writer keeps: |value| < FAP_TEXT_LIMIT,
 * nearly every value of a frame (35 degrees of an eye are 61,087 angle
 * units; the lids, brows and mouth are far smaller). */
#define FAP_TEXT_LIMIT 100000
/* A kept text: a space and the digits (" -99999" at most) in the first
 * seven bytes, their count in the eighth; 0 there: not made yet. */
#define FAP_TEXT_BYTES 8

/* The decimal digits of a frame number, most significant first. */
#define FAP_INDEX_DIGITS 24

struct fap_writer {
	FILE *stream;                   /* not owned */
	size_t used;                    /* bytes of buffer holding frames */
	/* The text of each value met so far, by value + FAP_TEXT_LIMIT (the
	 * same values come back frame after frame), copied eight bytes at
	 * a time; made the first time a value is written. Allocated zeroed,
	 * so the system gives pages only to the values met. */
	char (*texts)[FAP_TEXT_BYTES];
	/* The last frame's values and the end of its line after the frame
	 * number (the values' texts and the newline), copied whole when the
	 * next frame's values are the same (in a still face, most frames). */
	bool has_last;
	int last_values[GENERATOR_FAP_COUNT];
	char values_line[GENERATOR_FAP_COUNT * 12 + 1];
	size_t values_length;
	/* The last frame's number and its digits, which the next number
	 * counts up from. */
	long long last_index;
	char index_digits[FAP_INDEX_DIGITS];
	int index_length;
	char buffer[FAP_WRITER_BUFFER];
};

/* Writes a FAP value in decimal at p; returns the end. The digits are
 * counted first and made from the right straight into place, two at a
 * time, in 32 bits (a FAP value is an int). */
static char *format_fap_value(char *p, int value)
{
	uint32_t magnitude = value < 0 ? 0U - (uint32_t)value : (uint32_t)value;
	if (value < 0)
		*p++ = '-';
	int digits = 1;
	for (uint32_t limit = 10; digits < 10 && magnitude >= limit; limit *= 10)
		digits++;
	char *end = p + digits, *first = end;
	while (magnitude >= 100) {
		first -= 2;
		memcpy(first, digit_pairs + 2 * (magnitude % 100), 2);
		magnitude /= 100;
	}
	if (magnitude >= 10)
		memcpy(first - 2, digit_pairs + 2 * magnitude, 2);
	else
		first[-1] = (char)('0' + magnitude);
	return end;
}

struct fap_writer *fap_writer_create(FILE *stream, const char *name, int fps,
				     long long frame_count)
{
	struct fap_writer *writer = xmalloc(sizeof *writer);
	writer->stream = stream;
	writer->texts = xcalloc(2 * FAP_TEXT_LIMIT, sizeof *writer->texts);
	writer->has_last = false;
	writer->last_index = -1; /* no number yet */
	writer->used = (size_t)(format_header(writer->buffer, name, fps,
					      frame_count) -
				writer->buffer);
	return writer;
}

/* Makes writer's index digits those of index: counted up by one from the
 * last frame's when index follows it (a carry at a time, from the
 * right), written anew otherwise. */
static void set_index_digits(struct fap_writer *writer, long long index)
{
	char *digits = writer->index_digits;
	if (writer->last_index >= 0 && index == writer->last_index + 1) {
		int i = writer->index_length - 1;
		while (i >= 0 && digits[i] == '9')
			digits[i--] = '0';
		if (i >= 0) {
			digits[i]++;
		} else { /* 99...9 + 1: one more digit */
			memmove(digits + 1, digits, (size_t)writer->index_length);
			digits[0] = '1';
			writer->index_length++;
		}
	} else {
		writer->index_length = (int)(format_integer(digits, index) - digits);
	}
	writer->last_index = index;
}

/* Writes " value" at p, from texts (a writer's, indexed from its centre:
 * texts[value] for |value| < FAP_TEXT_LIMIT, made there the first time);
 * returns the end. */
static char *put_fap_value(char (*texts)[FAP_TEXT_BYTES], int value, char *p)
{
	if (value <= -FAP_TEXT_LIMIT || value >= FAP_TEXT_LIMIT) {
		*p = ' ';
		return format_fap_value(p + 1, value);
	}
	char *text = texts[value];
	if (text[FAP_TEXT_BYTES - 1] == 0) {
		text[0] = ' ';
		text[FAP_TEXT_BYTES - 1] = (char)(format_fap_value(text + 1, value) - text);
	}
	memcpy(p, text, FAP_TEXT_BYTES);
	return p + text[FAP_TEXT_BYTES - 1];
}

void fap_writer_frame(struct fap_writer *writer,
		      const struct generator_frame *frame)
{
	if (writer->used > sizeof writer->buffer - FAP_FRAME_MAX)
		fap_writer_flush(writer);
	char *start = writer->buffer + writer->used;
	memcpy(start, fap_mask_line, sizeof fap_mask_line - 1);
	char *p = start + sizeof fap_mask_line - 1;
	set_index_digits(writer, frame->index);
	memcpy(p, writer->index_digits, FAP_INDEX_DIGITS); /* within the room */
	p += writer->index_length;
	if (writer->has_last &&
	    memcmp(frame->faps, writer->last_values, sizeof frame->faps) == 0) {
		memcpy(p, writer->values_line, writer->values_length);
		p += writer->values_length;
	} else {
		char *values = p;
		char (*texts)[FAP_TEXT_BYTES] = writer->texts + FAP_TEXT_LIMIT;
		for (int i = 0; i < GENERATOR_FAP_COUNT; i++)
			p = put_fap_value(texts, frame->faps[i], p);
		*p++ = '\n';
		writer->values_length = (size_t)(p - values);
		memcpy(writer->values_line, values, writer->values_length);
		memcpy(writer->last_values, frame->faps, sizeof frame->faps);
		writer->has_last = true;
	}
	writer->used += (size_t)(p - start);
}

void fap_writer_flush(struct fap_writer *writer)
{
	if (writer->used > 0)
		fwrite(writer->buffer, 1, writer->used, writer->stream);
	writer->used = 0;
}

void fap_writer_free(struct fap_writer *writer)
{
	if (writer == NULL)
		return;
	free(writer->texts);
	free(writer);
}

/* Writes ",value" with six decimals, never "-0.000000". */
static void write_decimal(FILE *stream, double value, int decimals)
{
	double unit = decimals == 3 ? 5e-4 : 5e-7;
	if (fabs(value) < unit)
		value = 0.0;
	fprintf(stream, ",%.*f", decimals, value);
}

/* Writes the columns a trace row and an events row both begin with:
 * "frame,time_s,action,behaviour". */
static void write_row_start(FILE *stream, long long frame, double time_s,
			    const char *action, const char *behaviour)
{
	fprintf(stream, "%lld", frame);
	write_decimal(stream, time_s, 6);
	fputc(',', stream);
	csv_write_field(stream, action);
	fputc(',', stream);
	csv_write_field(stream, behaviour);
}

void trace_write_header(FILE *stream)
{
	fputs("frame,time_s,action,behaviour,gaze_x_deg,gaze_y_deg,head_pitch,"
	      "head_yaw,head_roll,blink,target,look_x_deg,look_y_deg",
	      stream);
	for (int i = 0; i < GENERATOR_FAP_COUNT; i++)
		fprintf(stream, ",fap%d", generator_fap_numbers[i]);
	fputc('\n', stream);
}

void trace_write_frame(FILE *stream, const struct generator_frame *frame)
{
	write_row_start(stream, frame->index, frame->time_s, frame->action,
			frame->behaviour);
	write_decimal(stream, frame->gaze_x_deg, 6);
	write_decimal(stream, frame->gaze_y_deg, 6);
	write_decimal(stream, frame->head_pitch_deg, 6);
	write_decimal(stream, frame->head_yaw_deg, 6);
	write_decimal(stream, frame->head_roll_deg, 6);
	write_decimal(stream, frame->blink, 6);
	fputs(frame->target == GAZE_TARGET_AWAY ? ",away" : ",mutual", stream);
	write_decimal(stream, frame->look_x_deg, 6);
	write_decimal(stream, frame->look_y_deg, 6);
	char line[GENERATOR_FAP_COUNT * 13 + 2];
	char *p = line;
	for (int i = 0; i < GENERATOR_FAP_COUNT; i++) {
		*p++ = ',';
		p = format_integer(p, frame->faps[i]);
	}
	*p++ = '\n';
	fwrite(line, 1, (size_t)(p - line), stream);
}

void events_write_header(FILE *stream)
{
	fputs("frame,time_s,action,behaviour,target,direction,magnitude_deg,"
	      "from_x_deg,from_y_deg,to_x_deg,to_y_deg,duration_ms,fixation_s,"
	      "kind\n",
	      stream);
}

void events_write_row(FILE *stream, const struct generator_event *event)
{
	write_row_start(stream, event->frame, event->time_s, event->action,
			event->behaviour);
	bool away = event->target == GAZE_TARGET_AWAY;
	fprintf(stream, ",%s,%s", away ? "away" : "mutual",
		away ? gdl_direction_name(event->direction) : "none");
	write_decimal(stream, event->magnitude_deg, 6);
	write_decimal(stream, event->from_x_deg, 6);
	write_decimal(stream, event->from_y_deg, 6);
	write_decimal(stream, event->to_x_deg, 6);
	write_decimal(stream, event->to_y_deg, 6);
	write_decimal(stream, event->duration_ms, 3);
	write_decimal(stream, event->fixation_s, 6);
	fputs(event->corrective ? ",corrective\n" : ",saccade\n", stream);
}

int generator_stream_check(FILE *stream, const char *path,
			   struct olhar_error *err)
{
	if (fflush(stream) != 0 || ferror(stream))
		return error_set(err, OLHAR_IO, "%s: write failed: %s", path,
				 strerror(errno ? errno : EIO));
	return OLHAR_OK;
}
