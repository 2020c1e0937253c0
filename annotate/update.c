/*
 * annotate import FILE.eaf --update (docs/annotate.md, "Edits made in
 * ELAN"): a record whose uuid the database has is applied to that
 * observation as an edit, kept in its history, instead of being refused
 * as a second copy; one the database changed after the document's state
 * (EAF_STATE_PROPERTY) is refused, naming it.
 */
#include <stdlib.h>
#include <string.h>

#include "annotate/internal.h"

/* Appends "; " and "NAME: FROM -> TO" to text. */
static void change_append(struct strbuf *text, const char *name,
			  const char *from, const char *to)
{
	char a[QUOTED_SIZE], b[QUOTED_SIZE];
	strbuf_printf(text, "%s%s %s -> %s", text->length ? "; " : "", name,
		      text_quoted(from, a), text_quoted(to, b));
}

void annotate_update_describe(const struct db_observation *before,
			      const struct db_observation *after,
			      struct strbuf *text)
{
	char from[ANNOTATE_TIMECODE_SIZE], to[ANNOTATE_TIMECODE_SIZE];
	if (strcmp(before->character, after->character) != 0)
		change_append(text, "character", before->character, after->character);
	if (before->start_ms != after->start_ms) {
		annotate_timecode_format(before->start_ms, from);
		annotate_timecode_format(after->start_ms, to);
		change_append(text, "start", from, to);
	}
	if (before->end_ms != after->end_ms) {
		annotate_timecode_format(before->end_ms, from);
		annotate_timecode_format(after->end_ms, to);
		change_append(text, "end", from, to);
	}
	if (strcmp(before->annotator, after->annotator) != 0)
		change_append(text, "annotator", before->annotator, after->annotator);
	if (strcmp(before->emotion, after->emotion) != 0)
		change_append(text, "emotion", before->emotion, after->emotion);
	if (before->role != after->role)
		change_append(text, "role", db_roles[before->role],
			      db_roles[after->role]);
	if (before->has_intensity != after->has_intensity ||
	    (before->has_intensity && before->intensity != after->intensity)) {
		char a[NUMBER_TEXT_SIZE] = "", b[NUMBER_TEXT_SIZE] = "";
		if (before->has_intensity)
			number_format_shortest(before->intensity, a);
		if (after->has_intensity)
			number_format_shortest(after->intensity, b);
		change_append(text, "intensity", a, b);
	}
	for (int k = 0; k < DB_KEY_COUNT; k++)
		if (before->values[k] != after->values[k]) {
			const struct db_key_info *info = db_key_info((enum db_key)k);
			change_append(text, info->name, info->values[before->values[k]],
				      info->values[after->values[k]]);
		}
	if (strcmp(before->notes, after->notes) != 0)
		change_append(text, "notes", before->notes, after->notes);
}

int annotate_update_apply(struct db *db, struct annotate_lookup *lookup,
			  int64_t id, const char *state,
			  const struct annotate_fields *fields,
			  annotate_problem_fn *problem, void *data,
			  struct strbuf *refusal, struct strbuf *changes,
			  struct olhar_error *err)
{
	struct db_observation before, after;
	if (db_observation_get(db, id, &before, err))
		return err->status;
	int status = db_observation_get(db, id, &after, err);
	if (status != OLHAR_OK) {
		db_observation_free(&before);
		return status;
	}
	if (before.deleted) {
		strbuf_printf(refusal, "observation %lld (uuid %s) is deleted in the "
			      "database; --update changes live observations "
			      "(restore it with 'olhar annotate restore %lld')",
			      (long long)id, before.uuid, (long long)id);
		status = OLHAR_INVALID;
	} else if (strcmp(before.updated_at, state) > 0) {
		strbuf_printf(refusal, "observation %lld (uuid %s) changed in the "
			      "database at %s, after the document's state (%s): "
			      "--update would undo that change; export the film "
			      "again and make the edit in the new document (see "
			      "'olhar annotate history %lld')",
			      (long long)id, before.uuid, before.updated_at, state,
			      (long long)id);
		status = OLHAR_INVALID;
	} else {
		bool merged = false;
		status = db_merge_changed_since(db, before.uuid, state, &merged, err);
		if (status == OLHAR_OK && merged) {
			strbuf_printf(refusal, "observation %lld (uuid %s) was changed "
				      "by a db merge after the document's state (%s): "
				      "--update would undo that change; export the film "
				      "again and make the edit in the new document (see "
				      "'olhar annotate history %lld')",
				      (long long)id, before.uuid, state, (long long)id);
			status = OLHAR_INVALID;
		} else if (status == OLHAR_OK) {
			status = annotate_fields_apply(lookup, fields, &after, problem,
						       data, err);
		}
		/* A document read as another film's would move the
		 * observation there: a wrong --film, not an edit. */
		if (status == OLHAR_OK && strcmp(before.film, after.film) != 0) {
			char stored[QUOTED_SIZE], given[QUOTED_SIZE];
			strbuf_printf(refusal, "observation %lld (uuid %s) is of film "
				      "%s, and the document is read as film %s: "
				      "--update edits observations in their own "
				      "film (check --film; to move one, 'olhar "
				      "annotate edit %lld film=TITLE')",
				      (long long)id, before.uuid,
				      text_quoted(before.film, stored),
				      text_quoted(after.film, given), (long long)id);
			status = OLHAR_INVALID;
		}
	}
	bool changed = false;
	if (status == OLHAR_OK)
		status = db_observation_update(db, &after, &changed, err);
	db_observation_free(&after);
	/* What changed is told from the row as stored, whose names are the
	 * database's, not as the document wrote them. */
	if (status == OLHAR_OK && changed)
		status = db_observation_get(db, id, &after, err);
	if (status == OLHAR_OK && changed) {
		strbuf_printf(changes, "observation %lld (uuid %s): ",
			      (long long)id, before.uuid);
		struct strbuf what = {0};
		annotate_update_describe(&before, &after, &what);
		strbuf_append(changes, what.data ? what.data : "");
		strbuf_free(&what);
		db_observation_free(&after);
	}
	db_observation_free(&before);
	return status;
}
