/*
 * olhar agreement: Krippendorff's alpha (nominal) per key, for the role and
 * for the emotion label, over the scenes (film, character, start, end) that
 * two or more annotators observed. A scene is a unit, an annotator a coder,
 * and the value an annotator gave is that of its latest live observation of
 * the scene (the highest id). Observations come in db_observation_each's
 * order (film, start, character, id), so the rows of one (film, start,
 * character) arrive together and are buffered only that long.
 */
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "compile/compile.h"

/* The field index of the role and of the emotion label. */
#define FIELD_ROLE DB_KEY_COUNT
#define FIELD_EMOTION (DB_KEY_COUNT + 1)

/* What one buffered observation gave. */
struct coded_row {
	int64_t id, end_ms;
	int32_t annotator;           /* interned */
	int fields[AGREEMENT_FIELD_COUNT];
};

/* A growable list of interned names (small: emotions, annotators). */
struct name_list {
	char **names;
	size_t count, capacity;
	int32_t last;
};

struct agreement_builder {
	struct agreement_accumulator fields[AGREEMENT_FIELD_COUNT];
	struct name_list emotions, annotators;
	bool *annotator_paired;      /* by annotator id */
	size_t annotator_paired_capacity;
	/* The group being buffered: one film, character and start. */
	char *film, *character;
	int64_t start_ms;
	struct coded_row *rows;
	size_t row_count, row_capacity;
	int64_t scenes;
};

/* Returns the id of name in list, adding it when new. */
static int32_t name_id(struct name_list *list, const char *name)
{
	if (list->last >= 0 && strcmp(list->names[list->last], name) == 0)
		return list->last;
	for (size_t i = 0; i < list->count; i++)
		if (strcmp(list->names[i], name) == 0)
			return list->last = (int32_t)i;
	if (list->count == list->capacity) {
		list->capacity = list->capacity ? list->capacity * 2 : 16;
		list->names = xrealloc(list->names, list->capacity * sizeof *list->names);
	}
	list->names[list->count] = xstrdup(name);
	return list->last = (int32_t)list->count++;
}

static void name_list_free(struct name_list *list)
{
	for (size_t i = 0; i < list->count; i++)
		free(list->names[i]);
	free(list->names);
}

struct agreement_builder *agreement_builder_new(void)
{
	struct agreement_builder *builder = xcalloc(1, sizeof *builder);
	for (size_t i = 0; i < AGREEMENT_FIELD_COUNT; i++)
		agreement_accumulator_init(&builder->fields[i]);
	builder->emotions.last = builder->annotators.last = -1;
	return builder;
}

void agreement_builder_free(struct agreement_builder *builder)
{
	if (builder == NULL)
		return;
	for (size_t i = 0; i < AGREEMENT_FIELD_COUNT; i++)
		agreement_accumulator_free(&builder->fields[i]);
	name_list_free(&builder->emotions);
	name_list_free(&builder->annotators);
	free(builder->annotator_paired);
	free(builder->film);
	free(builder->character);
	free(builder->rows);
	free(builder);
}

/* Orders buffered rows by end, annotator, then id. */
static int compare_rows(const void *a, const void *b)
{
	const struct coded_row *left = a, *right = b;
	if (left->end_ms != right->end_ms)
		return left->end_ms < right->end_ms ? -1 : 1;
	if (left->annotator != right->annotator)
		return left->annotator < right->annotator ? -1 : 1;
	return (left->id > right->id) - (left->id < right->id);
}

/* Marks an annotator as having a pairable value. */
static void mark_paired(struct agreement_builder *builder, int32_t annotator)
{
	if ((size_t)annotator >= builder->annotator_paired_capacity) {
		size_t old = builder->annotator_paired_capacity;
		size_t capacity = old ? old * 2 : 16;
		while (capacity <= (size_t)annotator)
			capacity *= 2;
		builder->annotator_paired = xrealloc(builder->annotator_paired,
						     capacity * sizeof *builder->annotator_paired);
		memset(builder->annotator_paired + old, 0,
		       (capacity - old) * sizeof *builder->annotator_paired);
		builder->annotator_paired_capacity = capacity;
	}
	builder->annotator_paired[annotator] = true;
}

/* Adds one scene: rows[0..count) share an end and are sorted by annotator
 * and id; each annotator's last row is its value. */
static void add_scene(struct agreement_builder *builder,
		      const struct coded_row *rows, size_t count)
{
	const struct coded_row **chosen = xmalloc(count * sizeof *chosen);
	size_t coders = 0;
	for (size_t i = 0; i < count; i++) {
		if (i + 1 < count && rows[i + 1].annotator == rows[i].annotator)
			continue;
		chosen[coders++] = &rows[i];
	}
	if (coders >= 2) {
		builder->scenes++;
		int *values = xmalloc(coders * sizeof *values);
		for (size_t field = 0; field < AGREEMENT_FIELD_COUNT; field++) {
			for (size_t c = 0; c < coders; c++)
				values[c] = chosen[c]->fields[field];
			agreement_accumulator_add_unit(&builder->fields[field], values,
						       coders);
		}
		for (size_t c = 0; c < coders; c++)
			mark_paired(builder, chosen[c]->annotator);
		free(values);
	}
	free(chosen);
}

/* Splits the buffered group into scenes by end and adds each. */
static void flush_group(struct agreement_builder *builder)
{
	if (builder->row_count == 0)
		return;
	qsort(builder->rows, builder->row_count, sizeof *builder->rows, compare_rows);
	for (size_t start = 0; start < builder->row_count;) {
		size_t end = start;
		while (end < builder->row_count &&
		       builder->rows[end].end_ms == builder->rows[start].end_ms)
			end++;
		add_scene(builder, builder->rows + start, end - start);
		start = end;
	}
	builder->row_count = 0;
}

/* True when the observation belongs to the group being buffered. */
static bool same_group(const struct agreement_builder *builder,
		       const struct db_observation *observation)
{
	const char *character = observation->character ? observation->character : "";
	return builder->film && strcmp(builder->film, observation->film) == 0 &&
	       strcmp(builder->character, character) == 0 &&
	       builder->start_ms == observation->start_ms;
}

void agreement_builder_add(struct agreement_builder *builder,
			   const struct db_observation *observation)
{
	if (observation->deleted || observation->annotator == NULL ||
	    observation->annotator[0] == '\0')
		return;
	if (!same_group(builder, observation)) {
		flush_group(builder);
		free(builder->film);
		free(builder->character);
		builder->film = xstrdup(observation->film);
		builder->character = xstrdup(observation->character ? observation->character : "");
		builder->start_ms = observation->start_ms;
	}
	if (builder->row_count == builder->row_capacity) {
		builder->row_capacity = builder->row_capacity ? builder->row_capacity * 2 : 16;
		builder->rows = xrealloc(builder->rows,
					 builder->row_capacity * sizeof *builder->rows);
	}
	struct coded_row *row = &builder->rows[builder->row_count++];
	row->id = observation->id;
	row->end_ms = observation->end_ms;
	row->annotator = name_id(&builder->annotators, observation->annotator);
	for (int key = 0; key < DB_KEY_COUNT; key++)
		row->fields[key] = observation->values[key] >= 0 ? observation->values[key] : 0;
	row->fields[FIELD_ROLE] = observation->role >= 0 ? observation->role : 0;
	row->fields[FIELD_EMOTION] = name_id(&builder->emotions, observation->emotion);
}

void agreement_builder_finish(struct agreement_builder *builder,
			      struct agreement_report *report)
{
	flush_group(builder);
	memset(report, 0, sizeof *report);
	report->scenes = builder->scenes;
	for (size_t i = 0; i < builder->annotator_paired_capacity; i++)
		if (builder->annotator_paired[i])
			report->annotators++;
	for (size_t field = 0; field < AGREEMENT_FIELD_COUNT; field++)
		agreement_accumulator_figure(&builder->fields[field],
					     &report->fields[field]);
}

const char *agreement_undefined_reason(const struct agreement_figure *figure)
{
	if (figure->defined)
		return "";
	return figure->values == 0 ? "no pairable value" : "no variation";
}

const char *agreement_field_name(size_t field)
{
	if (field < DB_KEY_COUNT)
		return db_key_info((enum db_key)field)->name;
	return field == FIELD_ROLE ? "role" : "emotion";
}

/* db_observation_each's visitor: feeds the builder. */
static int visit_observation(const struct db_observation *observation, void *data)
{
	agreement_builder_add(data, observation);
	return 0;
}

int agreement_collect(struct db *db, struct agreement_report *report,
		      struct olhar_error *err)
{
	struct agreement_builder *builder = agreement_builder_new();
	struct db_observation_filter filter = { 0 };
	int status = db_observation_each(db, &filter, visit_observation, builder, err);
	if (status == OLHAR_OK)
		agreement_builder_finish(builder, report);
	agreement_builder_free(builder);
	return status;
}

/* ---- writers ---- */

void agreement_write_table(const struct agreement_report *report,
			   struct strbuf *buf)
{
	strbuf_printf(buf,
		      "Krippendorff's alpha (nominal) over %lld scene%s observed by two "
		      "or more annotators (%lld annotator%s)\n",
		      (long long)report->scenes, report->scenes == 1 ? "" : "s",
		      (long long)report->annotators, report->annotators == 1 ? "" : "s");
	strbuf_printf(buf, "%-16s %9s %7s %7s %7s  %s\n", "field", "alpha", "scenes",
		      "values", "pairs", "note");
	for (size_t field = 0; field < AGREEMENT_FIELD_COUNT; field++) {
		const struct agreement_figure *figure = &report->fields[field];
		char alpha[32];
		if (figure->defined)
			snprintf(alpha, sizeof alpha, "%.3f", figure->alpha);
		else
			snprintf(alpha, sizeof alpha, "undefined");
		strbuf_printf(buf, "%-16s %9s %7lld %7lld %7lld  %s\n",
			      agreement_field_name(field), alpha,
			      (long long)figure->units, (long long)figure->values,
			      (long long)figure->pairs, agreement_undefined_reason(figure));
	}
}

void agreement_write_csv(const struct agreement_report *report,
			 struct strbuf *buf)
{
	strbuf_append(buf, "field,alpha,scenes,values,pairs,note\n");
	for (size_t field = 0; field < AGREEMENT_FIELD_COUNT; field++) {
		const struct agreement_figure *figure = &report->fields[field];
		strbuf_printf(buf, "%s,", agreement_field_name(field));
		if (figure->defined)
			compile_append_number(buf, figure->alpha);
		else
			strbuf_append(buf, "undefined");
		strbuf_printf(buf, ",%lld,%lld,%lld,%s\n", (long long)figure->units,
			      (long long)figure->values, (long long)figure->pairs,
			      agreement_undefined_reason(figure));
	}
}

void agreement_write_json(const struct agreement_report *report,
			  struct strbuf *buf)
{
	cJSON *root = cJSON_CreateObject();
	cJSON_AddNumberToObject(root, "scenes", (double)report->scenes);
	cJSON_AddNumberToObject(root, "annotators", (double)report->annotators);
	cJSON *fields = cJSON_AddArrayToObject(root, "fields");
	for (size_t field = 0; field < AGREEMENT_FIELD_COUNT; field++) {
		const struct agreement_figure *figure = &report->fields[field];
		cJSON *item = cJSON_CreateObject();
		cJSON_AddStringToObject(item, "field", agreement_field_name(field));
		if (figure->defined)
			cJSON_AddNumberToObject(item, "alpha", figure->alpha);
		else
			cJSON_AddNullToObject(item, "alpha");
		cJSON_AddNumberToObject(item, "scenes", (double)figure->units);
		cJSON_AddNumberToObject(item, "values", (double)figure->values);
		cJSON_AddNumberToObject(item, "pairs", (double)figure->pairs);
		if (figure->defined)
			cJSON_AddNullToObject(item, "note");
		else
			cJSON_AddStringToObject(item, "note", agreement_undefined_reason(figure));
		cJSON_AddItemToArray(fields, item);
	}
	char *text = cJSON_Print(root);
	strbuf_append(buf, text);
	strbuf_append(buf, "\n");
	cJSON_free(text);
	cJSON_Delete(root);
}
