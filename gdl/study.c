/*
 * gdl/study.c: the Study document (docs/study.md): validation of the value
 * tree into struct gdl_study, with every problem reported at its key path
 * (Study.questions[2].anchors), and its canonical text.
 *
 * What is checked here is what the file alone can tell: keys, types,
 * ranges, names, and that the names it uses refer to each other (a
 * question's target is a condition, a scene's wording a scene question, the
 * comparison two conditions). Whether its paths lead to files is for
 * study/, which knows where the file is.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdl/internal.h"

static const char *const gaze_names[] = { "behaviour", "default", "static",
					  "perlin" };
static const char *const model_names[] = { "calibrated", "thesis" };
static const char *const kind_names[] = { "likert", "choice", "text" };
static const char *const scope_names[] = { "animation", "scene", "session" };
static const char *const order_names[] = { "balanced", "fixed" };
static const char *const design_types[] = { "within-subject" };

/* The largest seed: every whole number up to it is a double. */
#define STUDY_MAX_SEED 9007199254740992.0

const char *gdl_study_gaze_name(enum gdl_study_gaze gaze)
{
	return gaze_names[gaze];
}

const char *gdl_gaze_model_name(enum gdl_gaze_model model)
{
	return model_names[model];
}

const char *gdl_question_kind_name(enum gdl_question_kind kind)
{
	return kind_names[kind];
}

const char *gdl_question_scope_name(enum gdl_question_scope scope)
{
	return scope_names[scope];
}

/* ---- reading values ---- */

/* The field `key` of table, or NULL; its path is parent.key (*path, a new
 * string the caller frees, set either way). */
static const struct gdl_value *field(const struct gdl_value *table,
				     const char *parent, const char *key,
				     char **path)
{
	*path = gdl_path_key(parent, key);
	return gdl_table_field(table, key);
}

/* True when text is a name a study may use for a scene, a condition, a
 * question or itself: 1 to GDL_STUDY_MAX_NAME bytes of lower-case ASCII
 * letters, digits and '-', starting with a letter or a digit. */
static bool is_study_name(const char *text)
{
	size_t length = strlen(text);
	if (length == 0 || length > GDL_STUDY_MAX_NAME || text[0] == '-')
		return false;
	for (const char *c = text; *c; c++)
		if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') ||
		      *c == '-'))
			return false;
	return true;
}

/* The name text would make (lower case, runs of other characters as one
 * '-'), for a suggestion; a new string the caller frees ("" when none). */
static char *name_like(const char *text)
{
	char *folded = name_fold(text);
	struct strbuf out = { 0 };
	bool dash = false;
	for (const char *c = folded; *c && out.length < GDL_STUDY_MAX_NAME; c++) {
		if ((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9')) {
			if (dash && out.length > 0)
				strbuf_append_char(&out, '-');
			strbuf_append_char(&out, *c);
			dash = false;
		} else {
			dash = true;
		}
	}
	free(folded);
	return strbuf_take(&out);
}

/* Reads a name (is_study_name) into *out (a copy). */
static bool read_study_name(struct gdl_report *report, const char *path,
			    const struct gdl_value *value, const char *what,
			    char **out)
{
	const char *text;
	if (!gdl_read_text(report, path, value, what, &text))
		return false;
	if (is_study_name(text)) {
		*out = xstrdup(text);
		return true;
	}
	struct strbuf message = { 0 };
	gdl_describe_value(value, &message);
	strbuf_printf(&message, " is not a name olhar can use for %s: lower-case "
			       "letters, digits and '-' (at most %d, not starting "
			       "with '-')",
		      what, GDL_STUDY_MAX_NAME);
	char *like = name_like(text);
	if (like[0] != '\0')
		strbuf_printf(&message, ", such as \"%s\"", like);
	free(like);
	gdl_report_path(report, path, "%s", message.data);
	strbuf_free(&message);
	return false;
}

/* Reads a non-empty string into *out (a copy). */
static bool read_string(struct gdl_report *report, const char *path,
			const struct gdl_value *value, const char *what,
			char **out)
{
	const char *text;
	if (!gdl_read_text(report, path, value, what, &text))
		return false;
	*out = xstrdup(text);
	return true;
}

/* Reads a whole number in [minimum, maximum]. */
static bool read_whole(struct gdl_report *report, const char *path,
		       const struct gdl_value *value, const char *what,
		       double minimum, double maximum, double *number)
{
	double read;
	if (!gdl_read_number(report, path, value, what, minimum, maximum, "",
			     &read))
		return false;
	if (read != floor(read)) {
		char written[40];
		gdl_format_number(read, false, written);
		gdl_report_path(report, path, "%s %s is not a whole number",
				what, written);
		return false;
	}
	*number = read;
	return true;
}

/* read_whole into an int. */
static void read_count(struct gdl_report *report, const char *path,
		       const struct gdl_value *value, const char *what,
		       int minimum, int maximum, int *count)
{
	double number;
	if (read_whole(report, path, value, what, minimum, maximum, &number))
		*count = (int)number;
}

/* Reads true or false. */
static void read_boolean(struct gdl_report *report, const char *path,
			 const struct gdl_value *value, bool *out)
{
	if (value->type != GDL_VALUE_BOOLEAN) {
		gdl_report_type(report, path, "true or false", value);
		return;
	}
	*out = value->boolean;
}

/* Reads a list of 1..limit non-empty strings into a new array (*count
 * set), `what` naming one of them. */
static char **read_strings(struct gdl_report *report, const char *path,
			   const struct gdl_value *value, const char *what,
			   size_t limit, size_t *count)
{
	*count = 0;
	if (!gdl_expect_table(report, path, value, "a list of strings"))
		return NULL;
	gdl_check_no_keys(report, path, value, "a list of strings");
	size_t n = value->sequence_length;
	if (n == 0 || n > limit) {
		gdl_report_path(report, path, "expected 1 to %zu %ss, found %zu",
				limit, what, n);
		return NULL;
	}
	char **texts = xcalloc(n, sizeof *texts);
	for (size_t i = 0; i < n; i++) {
		char *item_path = gdl_path_index(path, i + 1);
		if (!read_string(report, item_path, &value->entries[i].value, what,
				 &texts[i]))
			texts[i] = xstrdup("");
		free(item_path);
	}
	*count = n;
	return texts;
}

/* A text shown to participants: one string, or a list of paragraphs. */
static void read_paragraphs(struct gdl_report *report, const char *path,
			    const struct gdl_value *value,
			    struct gdl_paragraphs *paragraphs)
{
	if (value->type == GDL_VALUE_STRING) {
		char *text = NULL;
		if (read_string(report, path, value, "the text", &text)) {
			paragraphs->texts = xcalloc(1, sizeof *paragraphs->texts);
			paragraphs->texts[0] = text;
			paragraphs->count = 1;
		}
		return;
	}
	if (value->type != GDL_VALUE_TABLE) {
		gdl_report_type(report, path, "a string or a list of paragraphs",
				value);
		return;
	}
	paragraphs->texts = read_strings(report, path, value, "paragraph",
					 GDL_STUDY_MAX_PARAGRAPHS,
					 &paragraphs->count);
}

/* The index of name among count names (each `stride` bytes after the
 * last, starting at first), or -1. */
static int find_name(const char *name, const void *first, size_t count,
		     size_t stride)
{
	for (size_t i = 0; i < count; i++) {
		const char *const *candidate =
			(const char *const *)((const char *)first + i * stride);
		if (*candidate && strcmp(*candidate, name) == 0)
			return (int)i;
	}
	return -1;
}

/* The names of the study's conditions, for messages and suggestions (a
 * new array of borrowed strings the caller frees). */
static const char **condition_names(const struct gdl_study *study)
{
	const char **names = xcalloc(study->condition_count + 1, sizeof *names);
	for (size_t i = 0; i < study->condition_count; i++)
		names[i] = study->conditions[i].name ? study->conditions[i].name : "";
	return names;
}

/* Reads the name of a condition at path into *index (-1 when it is not
 * one), reporting an unknown one with the conditions and a suggestion. */
static void read_condition_reference(struct gdl_report *report,
				     const char *path,
				     const struct gdl_value *value,
				     const struct gdl_study *study, int *index)
{
	*index = -1;
	const char *name;
	if (!gdl_read_text(report, path, value, "a condition's name", &name))
		return;
	*index = find_name(name, &study->conditions[0].name,
			   study->condition_count, sizeof study->conditions[0]);
	if (*index >= 0 || study->condition_count == 0)
		return;
	const char **names = condition_names(study);
	struct strbuf message = { 0 };
	strbuf_append(&message, "unknown condition ");
	gdl_describe_value(value, &message);
	strbuf_append(&message, "; allowed: ");
	gdl_append_quoted_names(&message, names, study->condition_count);
	gdl_suggest(&message, name, names, study->condition_count);
	gdl_report_path(report, path, "%s", message.data);
	strbuf_free(&message);
	free(names);
}

/* ---- the parts ---- */

/* Reads one scene; the wording's question ids are checked later. */
static void read_scene(struct gdl_report *report, const char *path,
		       const struct gdl_value *value,
		       struct gdl_study_scene *scene)
{
	static const char *const keys[] = { "name", "title", "storyboard", "clip",
					    "questions" };
	if (!gdl_expect_table(report, path, value,
			      "a scene such as { name = \"shame\", storyboard = "
			      "\"shame.gdl\" }"))
		return;
	gdl_check_keys(report, path, value, keys, 5);
	char *part;
	const struct gdl_value *item = field(value, path, "name", &part);
	if (item)
		read_study_name(report, part, item, "a scene", &scene->name);
	else
		gdl_report_path(report, path, "a scene needs a name (name = "
				"\"shame\")");
	free(part);
	if ((item = field(value, path, "title", &part)))
		read_string(report, part, item, "the scene's title", &scene->title);
	free(part);
	if ((item = field(value, path, "storyboard", &part)))
		read_string(report, part, item, "the storyboard's path",
			    &scene->storyboard);
	else
		gdl_report_path(report, path, "a scene needs a storyboard "
				"(storyboard = \"shame.gdl\", a path from the "
				"study file's folder)");
	free(part);
	if ((item = field(value, path, "clip", &part)))
		read_string(report, part, item, "the clip's path", &scene->clip);
	free(part);
	if ((item = field(value, path, "questions", &part)) &&
	    gdl_expect_table(report, part, item,
			     "a table of question ids and texts, such as "
			     "{ identify = \"Which animation shows shame?\" }")) {
		size_t n = item->count - item->sequence_length;
		for (size_t i = 0; i < item->sequence_length; i++) {
			char *position = gdl_path_index(part, i + 1);
			gdl_report_path(report, position,
					"expected question = \"text\", found a "
					"value without a key");
			free(position);
		}
		scene->wording_ids = xcalloc(n + 1, sizeof *scene->wording_ids);
		scene->wording_texts = xcalloc(n + 1, sizeof *scene->wording_texts);
		for (size_t i = item->sequence_length; i < item->count; i++) {
			const struct gdl_entry *entry = &item->entries[i];
			if (entry->key.type != GDL_VALUE_STRING)
				continue;
			char *text_path = gdl_path_key(part, entry->key.string);
			char *text = NULL;
			if (read_string(report, text_path, &entry->value,
					"the question's text for this scene", &text)) {
				size_t k = scene->wording_count++;
				scene->wording_ids[k] = xstrdup(entry->key.string);
				scene->wording_texts[k] = text;
			}
			free(text_path);
		}
	}
	free(part);
}

/* Reads one condition; its model defaults to the study's later. */
static void read_condition(struct gdl_report *report, const char *path,
			   const struct gdl_value *value,
			   struct gdl_study_condition *condition)
{
	static const char *const keys[] = { "name", "gaze", "model", "amplitude",
					    "expressions" };
	condition->amplitude = 5.0;
	if (!gdl_expect_table(report, path, value,
			      "a condition such as { name = \"lee\", gaze = "
			      "\"default\" }"))
		return;
	gdl_check_keys(report, path, value, keys, 5);
	char *part;
	const struct gdl_value *item = field(value, path, "name", &part);
	if (item)
		read_study_name(report, part, item, "a condition", &condition->name);
	else
		gdl_report_path(report, path, "a condition needs a name (name = "
				"\"lee\")");
	free(part);
	int index = 0;
	if ((item = field(value, path, "gaze", &part))) {
		if (gdl_read_name(report, part, item, "gaze", gaze_names, 4, &index))
			condition->gaze = (enum gdl_study_gaze)index;
	} else {
		gdl_report_path(report, path, "a condition needs its gaze: gaze = "
				"\"behaviour\", \"default\", \"static\" or "
				"\"perlin\"");
	}
	free(part);
	if ((item = field(value, path, "model", &part)) &&
	    gdl_read_name(report, part, item, "model", model_names, 2, &index)) {
		condition->model = (enum gdl_gaze_model)index;
		condition->has_model = true;
	}
	free(part);
	if ((item = field(value, path, "amplitude", &part))) {
		if (condition->gaze != GDL_GAZE_PERLIN)
			gdl_report_path(report, part, "amplitude is perlin's; this "
					"condition's gaze is \"%s\"",
					gaze_names[condition->gaze]);
		else
			gdl_read_number(report, part, item, "amplitude", 0, 27.5,
					"degrees", &condition->amplitude);
	}
	free(part);
	if ((item = field(value, path, "expressions", &part)))
		read_string(report, part, item, "the expressions' folder",
			    &condition->expressions);
	free(part);
}

/* Reads one question; its target is resolved once the conditions are
 * known (study is read far enough). */
static void read_question(struct gdl_report *report, const char *path,
			  const struct gdl_value *value,
			  const struct gdl_study *study,
			  struct gdl_study_question *question)
{
	static const char *const keys[] = { "id", "kind", "scope", "text",
					    "points", "anchors", "target", "none",
					    "required" };
	question->target = -1;
	question->points = 5;
	if (!gdl_expect_table(report, path, value,
			      "a question such as { id = \"alive\", kind = "
			      "\"likert\", text = \"...\" }"))
		return;
	gdl_check_keys(report, path, value, keys, 9);
	char *part;
	const struct gdl_value *item = field(value, path, "id", &part);
	if (item)
		read_study_name(report, part, item, "a question", &question->id);
	else
		gdl_report_path(report, path, "a question needs an id (id = "
				"\"alive\")");
	free(part);
	int index = 0;
	if ((item = field(value, path, "kind", &part))) {
		if (gdl_read_name(report, part, item, "kind", kind_names, 3, &index))
			question->kind = (enum gdl_question_kind)index;
	} else {
		gdl_report_path(report, path, "a question needs its kind: kind = "
				"\"likert\", \"choice\" or \"text\"");
	}
	free(part);
	enum gdl_question_kind kind = question->kind;
	question->scope = kind == GDL_QUESTION_LIKERT ? GDL_SCOPE_ANIMATION
			  : kind == GDL_QUESTION_CHOICE ? GDL_SCOPE_SCENE
							: GDL_SCOPE_SESSION;
	question->required = kind != GDL_QUESTION_TEXT;
	if ((item = field(value, path, "scope", &part)) &&
	    gdl_read_name(report, part, item, "scope", scope_names, 3, &index)) {
		question->scope = (enum gdl_question_scope)index;
		if (kind == GDL_QUESTION_CHOICE && index != GDL_SCOPE_SCENE)
			gdl_report_path(report, part,
					"a choice is among a scene's animations, "
					"so its scope is \"scene\"");
	}
	free(part);
	if ((item = field(value, path, "text", &part)))
		read_string(report, part, item, "the question's text",
			    &question->text);
	else
		gdl_report_path(report, path, "a question needs its text (text = "
				"\"...\")");
	free(part);
	if ((item = field(value, path, "points", &part))) {
		if (kind != GDL_QUESTION_LIKERT)
			gdl_report_path(report, part, "points are a Likert item's; "
					"this question is a %s", kind_names[kind]);
		else
			read_count(report, part, item, "points", 2,
				   GDL_STUDY_MAX_POINTS, &question->points);
	}
	free(part);
	if ((item = field(value, path, "anchors", &part))) {
		if (kind != GDL_QUESTION_LIKERT) {
			gdl_report_path(report, part, "anchors are a Likert item's; "
					"this question is a %s", kind_names[kind]);
		} else {
			question->anchors = read_strings(report, part, item, "anchor",
							 GDL_STUDY_MAX_POINTS,
							 &question->anchor_count);
			if (question->anchors && question->anchor_count != 2 &&
			    question->anchor_count != (size_t)question->points)
				gdl_report_path(report, part,
						"expected 2 anchors (the ends of "
						"the scale) or %d (one a point), "
						"found %zu",
						question->points,
						question->anchor_count);
		}
	} else if (kind == GDL_QUESTION_LIKERT) {
		gdl_report_path(report, path, "a Likert item needs its anchors: "
				"anchors = { \"indifferent\", \"interested\" } "
				"(the ends) or one per point");
	}
	free(part);
	if ((item = field(value, path, "target", &part))) {
		if (kind != GDL_QUESTION_CHOICE)
			gdl_report_path(report, part, "a target is a choice's right "
					"answer; this question is a %s",
					kind_names[kind]);
		else
			read_condition_reference(report, part, item, study,
						 &question->target);
	}
	free(part);
	if ((item = field(value, path, "none", &part))) {
		if (kind != GDL_QUESTION_CHOICE)
			gdl_report_path(report, part, "none is a choice's answer "
					"\"none of them\"; this question is a %s",
					kind_names[kind]);
		else
			read_string(report, part, item, "the text of the answer "
				    "\"none of them\"", &question->none);
	}
	free(part);
	if ((item = field(value, path, "required", &part)))
		read_boolean(report, part, item, &question->required);
	free(part);
}

/* Reads design = { ... }. */
static void read_design(struct gdl_report *report, const char *path,
			const struct gdl_value *value, struct gdl_study *study)
{
	static const char *const keys[] = { "type", "sessions", "repetitions",
					    "seed", "order", "compare" };
	if (!gdl_expect_table(report, path, value,
			      "a table such as { sessions = 12, seed = 1 }"))
		return;
	gdl_check_keys(report, path, value, keys, 6);
	char *part;
	int index = 0;
	const char *type;
	const struct gdl_value *item = field(value, path, "type", &part);
	if (item && gdl_read_text(report, part, item, "the design", &type) &&
	    strcmp(type, design_types[0]) != 0) {
		struct strbuf shown = { 0 };
		gdl_describe_value(item, &shown);
		gdl_report_path(report, part, "design %s is not one olhar makes: "
				"its studies are \"within-subject\" (every "
				"participant sees every condition of every scene)",
				shown.data);
		strbuf_free(&shown);
	}
	free(part);
	if ((item = field(value, path, "sessions", &part)))
		read_count(report, part, item, "sessions", 1,
			   GDL_STUDY_MAX_SESSIONS, &study->sessions);
	else
		gdl_report_path(report, path, "the design needs its number of "
				"sessions, one a participant (sessions = 12)");
	free(part);
	if ((item = field(value, path, "repetitions", &part)))
		read_count(report, part, item, "repetitions", 1,
			   GDL_STUDY_MAX_REPETITIONS, &study->repetitions);
	free(part);
	if ((item = field(value, path, "seed", &part)))
		read_whole(report, part, item, "seed", 0, STUDY_MAX_SEED,
			   &study->seed);
	free(part);
	if ((item = field(value, path, "order", &part)) &&
	    gdl_read_name(report, part, item, "order", order_names, 2, &index))
		study->order = (enum gdl_scene_order)index;
	free(part);
	if ((item = field(value, path, "compare", &part)) &&
	    gdl_expect_table(report, part, item,
			     "two conditions' names, such as { \"behaviour\", "
			     "\"lee\" }")) {
		gdl_check_no_keys(report, part, item, "two conditions' names");
		if (item->sequence_length != 2) {
			gdl_report_path(report, part, "expected two conditions' "
					"names, found %zu values",
					item->sequence_length);
		} else {
			int first = -1, second = -1;
			char *one = gdl_path_index(part, 1), *two = gdl_path_index(part, 2);
			read_condition_reference(report, one, &item->entries[0].value,
						 study, &first);
			read_condition_reference(report, two, &item->entries[1].value,
						 study, &second);
			if (first >= 0 && first == second)
				gdl_report_path(report, part, "compares \"%s\" with "
						"itself; name two conditions",
						study->conditions[first].name);
			else if (first >= 0 && second >= 0) {
				study->compare[0] = first;
				study->compare[1] = second;
			}
			free(one);
			free(two);
		}
	}
	free(part);
}

/* Finds the list at parent.key and makes room for its parts: 1 to limit
 * of them, each `size` bytes, in a new zeroed array the caller fills (and
 * the study owns); NULL and *count 0 after reporting a missing, empty or
 * too long list. `what` names the parts in messages. */
static void *read_list(struct gdl_report *report, const char *parent,
		       const struct gdl_value *table, const char *key,
		       const char *what, size_t limit, size_t size,
		       size_t *count)
{
	*count = 0;
	char *path;
	const struct gdl_value *value = field(table, parent, key, &path);
	void *items = NULL;
	if (value == NULL) {
		gdl_report_path(report, parent, "a study needs its %s (%s = { ... })",
				key, key);
	} else if (gdl_expect_table(report, path, value, "a list")) {
		gdl_check_no_keys(report, path, value, "a list");
		size_t n = value->sequence_length;
		if (n == 0 || n > limit) {
			gdl_report_path(report, path, "expected 1 to %zu %s, found %zu",
					limit, what, n);
		} else {
			items = xcalloc(n, size);
			*count = n;
		}
	}
	free(path);
	return items;
}

/* Reports names given twice among count items (the name a char * at the
 * start of each item of `stride` bytes); kind is "scene", ... */
static void check_unique(struct gdl_report *report, const char *list_path,
			 const void *items, size_t count, size_t stride,
			 const char *kind, const char *key)
{
	for (size_t i = 0; i < count; i++) {
		const char *name = *(const char *const *)((const char *)items +
							  i * stride);
		if (name == NULL)
			continue;
		int first = find_name(name, items, i, stride);
		if (first >= 0) {
			char *path = gdl_path_index(list_path, i + 1);
			gdl_report_path(report, path, "%s \"%s\" is given twice (first "
					"at %s[%d]); each %s has its own %s",
					key, name, list_path, first + 1, kind, key);
			free(path);
		}
	}
}

/* Checks what refers across the parts once all are read: every scene's
 * wording names a scene question, a choice needs two conditions. */
static void check_references(struct gdl_report *report,
			     const struct gdl_study *study)
{
	for (size_t s = 0; s < study->scene_count; s++) {
		const struct gdl_study_scene *scene = &study->scenes[s];
		for (size_t w = 0; w < scene->wording_count; w++) {
			int q = find_name(scene->wording_ids[w], &study->questions[0].id,
					  study->question_count,
					  sizeof study->questions[0]);
			if (q >= 0 && study->questions[q].scope == GDL_SCOPE_SCENE)
				continue;
			char *scene_path = gdl_path_index("Study.scenes", s + 1);
			char *questions = gdl_path_key(scene_path, "questions");
			char *path = gdl_path_key(questions, scene->wording_ids[w]);
			if (q >= 0)
				gdl_report_path(report, path, "question \"%s\" is asked "
						"of each %s, not once a scene; a scene "
						"rewords its scene questions only",
						scene->wording_ids[w],
						scope_names[study->questions[q].scope]);
			else
				gdl_report_path(report, path, "no question has the id "
						"\"%s\"; a scene rewords the study's "
						"scene questions",
						scene->wording_ids[w]);
			free(path);
			free(questions);
			free(scene_path);
		}
	}
	for (size_t q = 0; q < study->question_count; q++) {
		if (study->questions[q].kind != GDL_QUESTION_CHOICE ||
		    study->condition_count >= 2)
			continue;
		char *path = gdl_path_index("Study.questions", q + 1);
		gdl_report_path(report, path, "a choice is among a scene's "
				"animations, one a condition: it needs two "
				"conditions or more");
		free(path);
	}
}

void gdl_validate_study(const struct gdl_value *value,
			struct gdl_report *report, struct gdl_study *study)
{
	static const char *const keys[] = { "name", "title", "language",
					    "texts", "introduction", "closing",
					    "gdl_dir", "face", "fps", "model",
					    "scenes", "conditions", "questions",
					    "design" };
	const char *path = "Study";
	memset(study, 0, sizeof *study);
	study->fps = 25;
	study->repetitions = 1;
	study->seed = 1;
	study->compare[0] = study->compare[1] = -1;
	if (!gdl_expect_table(report, path, value, "a table"))
		return;
	gdl_check_keys(report, path, value, keys, 14);
	char *part;
	const struct gdl_value *item = field(value, path, "name", &part);
	if (item)
		read_study_name(report, part, item, "a study", &study->name);
	free(part);
	if ((item = field(value, path, "title", &part)))
		read_string(report, part, item, "the study's title", &study->title);
	else
		gdl_report_path(report, path, "a study needs a title, shown to "
				"its participants (title = \"...\")");
	free(part);
	if ((item = field(value, path, "language", &part)))
		gdl_read_study_language(report, part, item, study);
	free(part);
	if ((item = field(value, path, "texts", &part)))
		gdl_read_study_texts(report, part, item, study);
	free(part);
	if ((item = field(value, path, "introduction", &part)))
		read_paragraphs(report, part, item, &study->introduction);
	free(part);
	if ((item = field(value, path, "closing", &part)))
		read_paragraphs(report, part, item, &study->closing);
	free(part);
	if ((item = field(value, path, "gdl_dir", &part)))
		read_string(report, part, item, "the expressions' folder",
			    &study->gdl_dir);
	free(part);
	if ((item = field(value, path, "face", &part)))
		read_string(report, part, item, "the face profile's path",
			    &study->face);
	free(part);
	if ((item = field(value, path, "fps", &part)))
		read_count(report, part, item, "fps", 1, 1000, &study->fps);
	free(part);
	int index = 0;
	if ((item = field(value, path, "model", &part)) &&
	    gdl_read_name(report, part, item, "model", model_names, 2, &index))
		study->model = (enum gdl_gaze_model)index;
	free(part);

	const struct gdl_value *list = gdl_table_field(value, "scenes");
	study->scenes = read_list(report, path, value, "scenes", "scenes",
				  GDL_STUDY_MAX_SCENES, sizeof *study->scenes,
				  &study->scene_count);
	for (size_t i = 0; i < study->scene_count; i++) {
		char *scene_path = gdl_path_index("Study.scenes", i + 1);
		read_scene(report, scene_path, &list->entries[i].value,
			   &study->scenes[i]);
		free(scene_path);
	}
	check_unique(report, "Study.scenes", study->scenes, study->scene_count,
		     sizeof *study->scenes, "scene", "name");

	list = gdl_table_field(value, "conditions");
	study->conditions = read_list(report, path, value, "conditions",
				      "conditions", GDL_STUDY_MAX_CONDITIONS,
				      sizeof *study->conditions,
				      &study->condition_count);
	for (size_t i = 0; i < study->condition_count; i++) {
		char *condition_path = gdl_path_index("Study.conditions", i + 1);
		read_condition(report, condition_path, &list->entries[i].value,
			       &study->conditions[i]);
		if (!study->conditions[i].has_model)
			study->conditions[i].model = study->model;
		free(condition_path);
	}
	check_unique(report, "Study.conditions", study->conditions,
		     study->condition_count, sizeof *study->conditions,
		     "condition", "name");

	list = gdl_table_field(value, "questions");
	study->questions = read_list(report, path, value, "questions",
				     "questions", GDL_STUDY_MAX_QUESTIONS,
				     sizeof *study->questions,
				     &study->question_count);
	for (size_t i = 0; i < study->question_count; i++) {
		char *question_path = gdl_path_index("Study.questions", i + 1);
		read_question(report, question_path, &list->entries[i].value, study,
			      &study->questions[i]);
		free(question_path);
	}
	check_unique(report, "Study.questions", study->questions,
		     study->question_count, sizeof *study->questions, "question",
		     "id");

	if ((item = field(value, path, "design", &part)))
		read_design(report, part, item, study);
	else
		gdl_report_path(report, path, "a study needs its design (design = "
				"{ sessions = 12 })");
	free(part);
	if (study->compare[0] < 0 && study->condition_count >= 2) {
		study->compare[0] = 0;
		study->compare[1] = 1;
	}
	check_references(report, study);
}

/* ---- freeing ---- */

/* Frees count strings and their array. */
static void free_strings(char **texts, size_t count)
{
	for (size_t i = 0; i < count; i++)
		free(texts[i]);
	free(texts);
}

void gdl_study_free(struct gdl_study *study)
{
	free(study->name);
	free(study->title);
	for (size_t i = 0; i < GDL_STUDY_TEXT_COUNT; i++)
		free(study->texts[i]);
	free_strings(study->introduction.texts, study->introduction.count);
	free_strings(study->closing.texts, study->closing.count);
	free(study->gdl_dir);
	free(study->face);
	for (size_t i = 0; i < study->scene_count; i++) {
		struct gdl_study_scene *scene = &study->scenes[i];
		free(scene->name);
		free(scene->title);
		free(scene->storyboard);
		free(scene->clip);
		free_strings(scene->wording_ids, scene->wording_count);
		free_strings(scene->wording_texts, scene->wording_count);
	}
	free(study->scenes);
	for (size_t i = 0; i < study->condition_count; i++) {
		free(study->conditions[i].name);
		free(study->conditions[i].expressions);
	}
	free(study->conditions);
	for (size_t i = 0; i < study->question_count; i++) {
		struct gdl_study_question *question = &study->questions[i];
		free(question->id);
		free(question->text);
		free_strings(question->anchors, question->anchor_count);
		free(question->none);
	}
	free(study->questions);
	memset(study, 0, sizeof *study);
}

/* ---- the canonical text ---- */

/* True when text may be written as a bare Lua key (a name that is not
 * a reserved word). */
static bool is_lua_name(const char *text)
{
	static const char *const reserved[] = {
		"and", "break", "do", "else", "elseif", "end", "false", "for",
		"function", "goto", "if", "in", "local", "nil", "not", "or",
		"repeat", "return", "then", "true", "until", "while",
	};
	if (!((text[0] >= 'a' && text[0] <= 'z') || text[0] == '_'))
		return false;
	for (const char *c = text; *c; c++)
		if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') ||
		      *c == '_'))
			return false;
	for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
		if (strcmp(text, reserved[i]) == 0)
			return false;
	return true;
}

/* Appends `indent`key = "text",\n when text is set. */
static void emit_text_field(struct strbuf *buf, const char *indent,
			    const char *key, const char *text)
{
	if (text == NULL)
		return;
	strbuf_printf(buf, "%s%s = ", indent, key);
	gdl_emit_string(buf, text);
	strbuf_append(buf, ",\n");
}

/* Appends a list of strings on one line: { "a", "b" }. */
static void emit_string_list(struct strbuf *buf, char *const *texts,
			     size_t count)
{
	strbuf_append(buf, "{ ");
	for (size_t i = 0; i < count; i++) {
		if (i > 0)
			strbuf_append(buf, ", ");
		gdl_emit_string(buf, texts[i]);
	}
	strbuf_append(buf, " }");
}

/* Appends key = "text" or key = { paragraphs, one a line }. */
static void emit_paragraphs(struct strbuf *buf, const char *key,
			    const struct gdl_paragraphs *paragraphs)
{
	if (paragraphs->count == 0)
		return;
	if (paragraphs->count == 1) {
		emit_text_field(buf, "  ", key, paragraphs->texts[0]);
		return;
	}
	strbuf_printf(buf, "  %s = {\n", key);
	for (size_t i = 0; i < paragraphs->count; i++) {
		strbuf_append(buf, "    ");
		gdl_emit_string(buf, paragraphs->texts[i]);
		strbuf_append(buf, ",\n");
	}
	strbuf_append(buf, "  },\n");
}

static void emit_scene(struct strbuf *buf, const struct gdl_study_scene *scene)
{
	strbuf_append(buf, "    {\n");
	emit_text_field(buf, "      ", "name", scene->name);
	emit_text_field(buf, "      ", "title", scene->title);
	emit_text_field(buf, "      ", "storyboard", scene->storyboard);
	emit_text_field(buf, "      ", "clip", scene->clip);
	if (scene->wording_count > 0) {
		strbuf_append(buf, "      questions = {\n");
		for (size_t i = 0; i < scene->wording_count; i++) {
			const char *id = scene->wording_ids[i];
			if (is_lua_name(id)) {
				strbuf_printf(buf, "        %s = ", id);
			} else {
				strbuf_append(buf, "        [");
				gdl_emit_string(buf, id);
				strbuf_append(buf, "] = ");
			}
			gdl_emit_string(buf, scene->wording_texts[i]);
			strbuf_append(buf, ",\n");
		}
		strbuf_append(buf, "      },\n");
	}
	strbuf_append(buf, "    },\n");
}

static void emit_condition(struct strbuf *buf,
			   const struct gdl_study_condition *condition)
{
	strbuf_append(buf, "    { name = ");
	gdl_emit_string(buf, condition->name);
	strbuf_printf(buf, ", gaze = \"%s\", model = \"%s\"",
		      gaze_names[condition->gaze], model_names[condition->model]);
	if (condition->gaze == GDL_GAZE_PERLIN) {
		strbuf_append(buf, ", amplitude = ");
		gdl_emit_number(buf, condition->amplitude);
	}
	if (condition->expressions) {
		strbuf_append(buf, ", expressions = ");
		gdl_emit_string(buf, condition->expressions);
	}
	strbuf_append(buf, " },\n");
}

static void emit_question(struct strbuf *buf, const struct gdl_study *study,
			  const struct gdl_study_question *question)
{
	strbuf_append(buf, "    {\n");
	emit_text_field(buf, "      ", "id", question->id);
	strbuf_printf(buf, "      kind = \"%s\",\n      scope = \"%s\",\n",
		      kind_names[question->kind], scope_names[question->scope]);
	emit_text_field(buf, "      ", "text", question->text);
	if (question->kind == GDL_QUESTION_LIKERT) {
		strbuf_printf(buf, "      points = %d,\n      anchors = ",
			      question->points);
		emit_string_list(buf, question->anchors, question->anchor_count);
		strbuf_append(buf, ",\n");
	}
	if (question->target >= 0)
		emit_text_field(buf, "      ", "target",
				study->conditions[question->target].name);
	emit_text_field(buf, "      ", "none", question->none);
	strbuf_printf(buf, "      required = %s,\n",
		      question->required ? "true" : "false");
	strbuf_append(buf, "    },\n");
}

void gdl_emit_study(struct strbuf *buf, const struct gdl_study *study)
{
	strbuf_append(buf, "Study = {\n");
	emit_text_field(buf, "  ", "name", study->name);
	emit_text_field(buf, "  ", "title", study->title);
	if (study->has_language)
		emit_text_field(buf, "  ", "language",
				gdl_study_language_name(study->language));
	bool texts = false;
	for (size_t i = 0; i < GDL_STUDY_TEXT_COUNT; i++) {
		if (study->texts[i] == NULL)
			continue;
		if (!texts)
			strbuf_append(buf, "  texts = {\n");
		texts = true;
		emit_text_field(buf, "    ", gdl_study_text_key(i), study->texts[i]);
	}
	if (texts)
		strbuf_append(buf, "  },\n");
	emit_paragraphs(buf, "introduction", &study->introduction);
	emit_paragraphs(buf, "closing", &study->closing);
	emit_text_field(buf, "  ", "gdl_dir", study->gdl_dir);
	emit_text_field(buf, "  ", "face", study->face);
	strbuf_printf(buf, "  fps = %d,\n  model = \"%s\",\n", study->fps,
		      model_names[study->model]);
	strbuf_append(buf, "  scenes = {\n");
	for (size_t i = 0; i < study->scene_count; i++)
		emit_scene(buf, &study->scenes[i]);
	strbuf_append(buf, "  },\n  conditions = {\n");
	for (size_t i = 0; i < study->condition_count; i++)
		emit_condition(buf, &study->conditions[i]);
	strbuf_append(buf, "  },\n  questions = {\n");
	for (size_t i = 0; i < study->question_count; i++)
		emit_question(buf, study, &study->questions[i]);
	strbuf_printf(buf, "  },\n  design = {\n    type = \"within-subject\",\n"
			   "    sessions = %d,\n    repetitions = %d,\n"
			   "    seed = %.0f,\n    order = \"%s\",\n",
		      study->sessions, study->repetitions, study->seed,
		      order_names[study->order]);
	if (study->compare[0] >= 0) {
		strbuf_append(buf, "    compare = { ");
		gdl_emit_string(buf, study->conditions[study->compare[0]].name);
		strbuf_append(buf, ", ");
		gdl_emit_string(buf, study->conditions[study->compare[1]].name);
		strbuf_append(buf, " },\n");
	}
	strbuf_append(buf, "  },\n}\n");
}
