/*
 * Short lists of records (films, annotators, a database's counts) written
 * as an aligned table, as CSV or as JSON, for the commands that list them
 * with --format table|csv|json. The records are kept until written: these
 * lists are small.
 */
#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#include "annotate/annotate.h"

struct annotate_records {
	size_t columns;
	const struct annotate_record_column *layout;
	size_t count, capacity;
	char **cells;              /* count × columns; NULL: not known */
};

int annotate_list_format_parse(const char *option, const char *text,
			       enum annotate_list_format *format,
			       struct olhar_error *err)
{
	static const char *const names[] = { "table", "csv", "json" };
	for (int i = 0; i < 3; i++) {
		if (strcmp(text, names[i]) == 0) {
			*format = (enum annotate_list_format)i;
			return OLHAR_OK;
		}
	}
	struct strbuf message = {0};
	char shown[QUOTED_SIZE];
	strbuf_printf(&message, "%s: unknown format %s; allowed: table, csv, json",
		      option, text_quoted(text, shown));
	suggestion_append(&message, text, names, 3);
	error_set(err, OLHAR_USAGE, "%s", message.data);
	strbuf_free(&message);
	return OLHAR_USAGE;
}

struct annotate_records *annotate_records_new(
	size_t columns, const struct annotate_record_column *layout)
{
	struct annotate_records *records = xcalloc(1, sizeof *records);
	records->columns = columns;
	records->layout = layout;
	return records;
}

void annotate_records_add(struct annotate_records *records,
			  const char *const *cells)
{
	if (records->count == records->capacity) {
		records->capacity = records->capacity ? records->capacity * 2 : 16;
		records->cells = xrealloc(records->cells, records->capacity *
							  records->columns *
							  sizeof *records->cells);
	}
	char **row = records->cells + records->count * records->columns;
	for (size_t c = 0; c < records->columns; c++)
		row[c] = cells[c] ? xstrdup(cells[c]) : NULL;
	records->count++;
}

/* The cell of row r, column c, as the table shows it. */
static const char *table_cell(const struct annotate_records *records, size_t r,
			      size_t c)
{
	const char *cell = records->cells[r * records->columns + c];
	return cell && cell[0] ? cell : "-";
}

/* Writes the records as an aligned table under their headers. */
static void write_table(const struct annotate_records *records, FILE *stream)
{
	const char **headers = xcalloc(records->columns, sizeof *headers);
	for (size_t c = 0; c < records->columns; c++)
		headers[c] = records->layout[c].header;
	struct annotate_table table;
	annotate_table_init(&table, records->columns, headers);
	const char **cells = xcalloc(records->columns, sizeof *cells);
	for (int pass = 0; pass < 2; pass++) {
		if (pass == 1)
			annotate_table_print_header(&table, stream);
		for (size_t r = 0; r < records->count; r++) {
			for (size_t c = 0; c < records->columns; c++)
				cells[c] = table_cell(records, r, c);
			if (pass == 0)
				annotate_table_measure(&table, cells);
			else
				annotate_table_print_row(&table, cells, stream);
		}
	}
	annotate_table_free(&table);
	free(cells);
	free(headers);
}

/* Writes the records as CSV: a header of their names, then one row
 * each, every byte kept. */
static void write_csv(const struct annotate_records *records, FILE *stream)
{
	for (size_t c = 0; c < records->columns; c++)
		fprintf(stream, "%s%s", c ? "," : "", records->layout[c].name);
	fputc('\n', stream);
	for (size_t r = 0; r < records->count; r++) {
		for (size_t c = 0; c < records->columns; c++) {
			if (c)
				fputc(',', stream);
			const char *cell = records->cells[r * records->columns + c];
			csv_write_field(stream, cell ? cell : "");
		}
		fputc('\n', stream);
	}
}

/* One record as a JSON object: numbers as numbers, unknown as null. */
static cJSON *json_record(const struct annotate_records *records, size_t r)
{
	cJSON *object = cJSON_CreateObject();
	for (size_t c = 0; c < records->columns; c++) {
		const char *name = records->layout[c].name;
		const char *cell = records->cells[r * records->columns + c];
		if (cell == NULL)
			cJSON_AddNullToObject(object, name);
		else if (records->layout[c].numeric)
			cJSON_AddRawToObject(object, name, cell);
		else
			cJSON_AddStringToObject(object, name, cell);
	}
	return object;
}

/* Writes a JSON value with a line break after it. */
static void write_json_value(cJSON *value, FILE *stream)
{
	char *text = cJSON_Print(value);
	if (text == NULL) {
		fputs("olhar: out of memory\n", stderr);
		abort();
	}
	fputs(text, stream);
	fputc('\n', stream);
	cJSON_free(text);
	cJSON_Delete(value);
}

void annotate_records_write(const struct annotate_records *records,
			    enum annotate_list_format format, FILE *stream)
{
	if (format == ANNOTATE_LIST_TABLE) {
		write_table(records, stream);
	} else if (format == ANNOTATE_LIST_CSV) {
		write_csv(records, stream);
	} else {
		cJSON *array = cJSON_CreateArray();
		for (size_t r = 0; r < records->count; r++)
			cJSON_AddItemToArray(array, json_record(records, r));
		write_json_value(array, stream);
	}
}

void annotate_records_write_one(const struct annotate_records *records,
				enum annotate_list_format format, FILE *stream)
{
	if (format == ANNOTATE_LIST_CSV) {
		write_csv(records, stream);
	} else if (format == ANNOTATE_LIST_JSON) {
		write_json_value(records->count ? json_record(records, 0)
						: cJSON_CreateObject(),
				 stream);
	} else {
		size_t width = 0;
		for (size_t c = 0; c < records->columns; c++)
			if (strlen(records->layout[c].header) > width)
				width = strlen(records->layout[c].header);
		for (size_t c = 0; c < records->columns && records->count; c++) {
			fprintf(stream, "%-*s   ", (int)width, records->layout[c].header);
			printable_write(stream, table_cell(records, 0, c));
			fputc('\n', stream);
		}
	}
}

void annotate_records_free(struct annotate_records *records)
{
	if (records == NULL)
		return;
	for (size_t i = 0; i < records->count * records->columns; i++)
		free(records->cells[i]);
	free(records->cells);
	free(records);
}
