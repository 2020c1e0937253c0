/*
 * The layout olhar gives ELAN documents (docs/annotate.md, "ELAN
 * documents"): which fields have tiers, how tiers, annotations and
 * vocabulary entries are named, and how a tier's name is read back. The
 * reader and the writer share it, so that what one writes the other
 * reads.
 */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "annotate/internal.h"

enum annotate_column eaf_field_column(int field)
{
	static const enum annotate_column first[] = {
		ANNOTATE_COLUMN_EMOTION, ANNOTATE_COLUMN_ROLE,
		ANNOTATE_COLUMN_INTENSITY,
	};
	if (field < 3)
		return first[field];
	if (field < 3 + DB_KEY_COUNT)
		return (enum annotate_column)(ANNOTATE_COLUMN_KEYS + field - 3);
	return ANNOTATE_COLUMN_NOTES;
}

void eaf_tier_id(struct strbuf *id, enum annotate_column column,
		 const char *character, const char *annotator, int lane)
{
	strbuf_append(id, annotate_column_name(column));
	if (character[0] || annotator[0])
		strbuf_printf(id, "%c%s", EAF_PART_SEPARATOR, character);
	if (annotator[0])
		strbuf_printf(id, "%c%s", EAF_PART_SEPARATOR, annotator);
	if (lane > 1)
		strbuf_printf(id, "%c%d", EAF_LANE_SEPARATOR, lane);
}

/* Keys written without their side set both (as in KEY=VALUE words). */
static const char *const sideless[] = {
	"brows.inner", "brows.medial", "brows.outer", "lids.upper", "lids.lower",
};
#define SIDELESS_COUNT (sizeof sideless / sizeof sideless[0])

/* True when the length bytes at text are name in any case, '_' and '.'
 * alike. */
static bool same_name(const char *text, size_t length, const char *name)
{
	if (strlen(name) != length)
		return false;
	for (size_t i = 0; i < length; i++) {
		char a = (char)tolower((unsigned char)text[i]);
		char b = name[i];
		if (a == '_')
			a = '.';
		if (a != b)
			return false;
	}
	return true;
}

int eaf_field_columns(const char *field, size_t length,
		      enum annotate_column columns[2])
{
	for (int f = 0; f < EAF_FIELD_COUNT; f++) {
		enum annotate_column column = eaf_field_column(f);
		if (same_name(field, length, annotate_column_name(column))) {
			columns[0] = column;
			return 1;
		}
	}
	for (size_t i = 0; i < SIDELESS_COUNT; i++) {
		if (!same_name(field, length, sideless[i]))
			continue;
		for (int side = 0; side < 2; side++) {
			char name[64];
			snprintf(name, sizeof name, "%s.%c", sideless[i],
				 side ? 'r' : 'l');
			enum db_key key;
			db_key_from_name(name, &key);
			columns[side] = (enum annotate_column)(ANNOTATE_COLUMN_KEYS +
							       key);
		}
		return 2;
	}
	return 0;
}

const char *eaf_field_suggest(const char *field)
{
	const char *names[EAF_FIELD_COUNT + SIDELESS_COUNT];
	size_t count = 0;
	for (int f = 0; f < EAF_FIELD_COUNT; f++)
		names[count++] = annotate_column_name(eaf_field_column(f));
	for (size_t i = 0; i < SIDELESS_COUNT; i++)
		names[count++] = sideless[i];
	return name_suggest(field, names, count);
}

void eaf_tier_split(const char *tier_id, size_t *field_length,
		    const char **rest)
{
	const char *separator = strchr(tier_id, EAF_PART_SEPARATOR);
	if (separator) {
		*field_length = (size_t)(separator - tier_id);
		*rest = separator + 1;
		return;
	}
	/* A tier without character and annotator may still have a lane. */
	const char *lane = strrchr(tier_id, EAF_LANE_SEPARATOR);
	if (lane && lane[1] && strspn(lane + 1, "0123456789") == strlen(lane + 1)) {
		*field_length = (size_t)(lane - tier_id);
		*rest = lane;
		return;
	}
	*field_length = strlen(tier_id);
	*rest = tier_id + *field_length;
}

void eaf_rest_names(const char *rest, char **character, char **annotator)
{
	size_t length = strlen(rest);
	const char *lane = strrchr(rest, EAF_LANE_SEPARATOR);
	if (lane && lane[1] && strspn(lane + 1, "0123456789") == strlen(lane + 1))
		length = (size_t)(lane - rest);
	const char *separator = NULL;
	for (size_t i = 0; i < length; i++)
		if (rest[i] == EAF_PART_SEPARATOR)
			separator = rest + i;
	if (separator == NULL) {
		*character = text_trimmed(rest, length);
		*annotator = xstrdup("");
		return;
	}
	*character = text_trimmed(rest, (size_t)(separator - rest));
	*annotator = text_trimmed(separator + 1,
				  length - (size_t)(separator + 1 - rest));
}

void eaf_annotation_id(struct strbuf *id, enum annotate_column column,
		       const char *uuid)
{
	strbuf_printf(id, "%s-%s", annotate_column_name(column), uuid);
}

bool eaf_annotation_uuid(const char *id, char uuid[37])
{
	const char *prefix = annotate_column_name(ANNOTATE_COLUMN_EMOTION);
	size_t length = strlen(prefix);
	if (strncasecmp(id, prefix, length) != 0 || id[length] != '-' ||
	    strlen(id + length + 1) != 36)
		return false;
	const char *text = id + length + 1;
	for (int i = 0; i < 36; i++) {
		bool dash = i == 8 || i == 13 || i == 18 || i == 23;
		if (dash ? text[i] != '-' : !isxdigit((unsigned char)text[i]))
			return false;
		uuid[i] = (char)tolower((unsigned char)text[i]);
	}
	uuid[36] = '\0';
	return true;
}

void eaf_entry_id(struct strbuf *id, const char *vocabulary, const char *value)
{
	strbuf_printf(id, "cve-%s-%s", vocabulary, value);
}
