/*
 * study/import.c: `olhar study import`: the answers files the session
 * pages save, checked against the study the database holds (its
 * fingerprint, its plan, its questions) and their own checksum, and
 * stored all or none (docs/study.md, "The answers file").
 */
#include <cjson/cJSON.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db/db.h"
#include "study/internal.h"

/* The largest answers file read: far more than any questionnaire. */
#define STUDY_ANSWERS_LIMIT (16u * 1024u * 1024u)

/* One file's answers as checked, ready to store. */
struct checked_file {
	const char *path;
	int version;                    /* of the file's format */
	int session;
	char *participant, *started, *finished;
	char checksum[SHA256_HEX_SIZE];
	size_t count;
	struct db_study_response *responses;
	bool unreadable;                /* the file could not be read */
};

/* What import checks the files against, and what it found. */
struct import_run {
	struct db *db;
	struct db_study row;            /* the files' study */
	struct study study;             /* loaded from row.source */
	bool have_study;
	size_t problems;
	char **messages;                /* every problem, in order */
	struct olhar_error unreadable;  /* the first file that could not be read */
};

/* Reports "FILE: message" ("message" when path is NULL). */
static void problem(struct import_run *run, const char *path, const char *format, ...)
	__attribute__((format(printf, 3, 4)));
static void problem(struct import_run *run, const char *path, const char *format, ...)
{
	struct strbuf message = { 0 };
	if (path)
		strbuf_printf(&message, "%s: ", path);
	va_list args;
	va_start(args, format);
	strbuf_vprintf(&message, format, args);
	va_end(args);
	run->messages = xrealloc(run->messages, (run->problems + 1) * sizeof *run->messages);
	run->messages[run->problems++] = strbuf_take(&message);
}

/* The string member key of object, or NULL (a problem when required). */
static const char *string_member(struct import_run *run, const char *path,
				 const cJSON *object, const char *key)
{
	const cJSON *item = cJSON_GetObjectItemCaseSensitive(object, key);
	if (!cJSON_IsString(item)) {
		problem(run, path, "%s: expected a string, %s", key,
			item ? "found another value" : "missing");
		return NULL;
	}
	return item->valuestring;
}

/* True when item is a whole number in [minimum, maximum]. */
static bool whole_in(const cJSON *item, double minimum, double maximum)
{
	return cJSON_IsNumber(item) && item->valuedouble == floor(item->valuedouble) &&
	       item->valuedouble >= minimum && item->valuedouble <= maximum;
}

static void checked_file_free(struct checked_file *file)
{
	for (size_t i = 0; i < file->count; i++) {
		free(file->responses[i].scene);
		free(file->responses[i].question);
		free(file->responses[i].condition);
		free(file->responses[i].label);
		free(file->responses[i].answer);
	}
	free(file->responses);
	free(file->participant);
	free(file->started);
	free(file->finished);
	memset(file, 0, sizeof *file);
}

/* Finds the study's question called id (-1: none). */
static int find_question(const struct gdl_study *spec, const char *id)
{
	for (size_t i = 0; i < spec->question_count; i++)
		if (strcmp(spec->questions[i].id, id) == 0)
			return (int)i;
	return -1;
}

/* True when text is a SHA-256 in hex, as a study's fingerprint is. */
static bool fingerprint_form(const char *text)
{
	size_t length = strlen(text);
	return length == SHA256_HEX_SIZE - 1 &&
	       strspn(text, "0123456789abcdef") == length;
}

/* Loads the study the first file names; later files must name the same. */
static bool use_study(struct import_run *run, const char *path, const char *name,
		      const char *print)
{
	if (run->have_study) {
		if (strcmp(run->row.name, name) != 0) {
			char shown[QUOTED_SIZE], first[QUOTED_SIZE];
			problem(run, path, "study: the answers of study %s, not of "
					   "%s as the first file's; import each "
					   "study's files on their own",
				text_dquoted(name, shown), text_dquoted(run->row.name, first));
			return false;
		}
	} else {
		bool found;
		struct olhar_error err = { 0 };
		if (db_study_get(run->db, name, &run->row, &found, &err)) {
			problem(run, path, "%s", err.message);
			return false;
		}
		if (!found) {
			struct strbuf names = { 0 };
			db_study_names(run->db, &names, &err);
			char shown[QUOTED_SIZE];
			problem(run, path, "study: the database holds no study %s "
					   "(%s%s); make it there with olhar study make",
				text_dquoted(name, shown),
				names.length ? "it holds " : "it holds none",
				names.length ? names.data : "");
			strbuf_free(&names);
			return false;
		}
		if (study_load_source(run->row.name, run->row.source, &run->study, &err)) {
			problem(run, path, "the database's study \"%s\" does not load: %s",
				name, err.message);
			db_study_free(&run->row);
			return false;
		}
		run->have_study = true;
	}
	if (!fingerprint_form(print)) {
		char shown[QUOTED_SIZE];
		problem(run, path, "fingerprint: %s is not a study's fingerprint (64 "
				   "hex digits, as the page wrote it)",
			text_dquoted(print, shown));
		return false;
	}
	if (strcmp(run->row.fingerprint, print) != 0) {
		problem(run, path, "fingerprint: these are answers to another version "
				   "of study \"%s\" (pages of fingerprint %.12s; the "
				   "database holds %.12s); import them into the "
				   "database that made their pages",
			name, print, run->row.fingerprint);
		return false;
	}
	return true;
}

/* Checks one answer (answers[index]) and appends it to file. key
 * (trial|question|label) is kept in *seen to refuse an answer twice. */
static void check_answer(struct import_run *run, const char *path, const cJSON *answer,
			 int index, struct checked_file *file, struct strbuf *checksum,
			 struct strbuf *seen)
{
	const struct gdl_study *spec = run->study.spec;
	char where[64];
	snprintf(where, sizeof where, "answers[%d]", index + 1);
	if (!cJSON_IsObject(answer)) {
		problem(run, path, "%s: expected an answer object", where);
		return;
	}
	const cJSON *trial_item = cJSON_GetObjectItemCaseSensitive(answer, "trial");
	const cJSON *scene_item = cJSON_GetObjectItemCaseSensitive(answer, "scene");
	const cJSON *label_item = cJSON_GetObjectItemCaseSensitive(answer, "label");
	const cJSON *choice_item = cJSON_GetObjectItemCaseSensitive(answer, "choice");
	const cJSON *value_item = cJSON_GetObjectItemCaseSensitive(answer, "value");
	const cJSON *text_item = cJSON_GetObjectItemCaseSensitive(answer, "text");
	const cJSON *ms_item = cJSON_GetObjectItemCaseSensitive(answer, "ms");
	const char *id = string_member(run, path, answer, "question");
	if (id == NULL)
		return;
	int q = find_question(spec, id);
	if (q < 0) {
		char shown[QUOTED_SIZE];
		problem(run, path, "%s.question: the study asks no question %s",
			where, text_dquoted(id, shown));
		return;
	}
	const struct gdl_study_question *question = &spec->questions[q];
	size_t trials = study_trial_count(spec);
	struct db_study_response response = { .value = NAN, .response_ms = -1 };
	struct study_trial trial = { 0 };
	const char *label = NULL, *choice = NULL;
	if (question->scope == GDL_SCOPE_SESSION) {
		if (trial_item || scene_item || label_item || choice_item) {
			problem(run, path, "%s: question \"%s\" is asked once a session; "
					   "its answer has no trial, scene, label or choice",
				where, id);
			return;
		}
	} else {
		if (!whole_in(trial_item, 1, (double)trials)) {
			problem(run, path, "%s.trial: expected a trial number from 1 to %zu",
				where, trials);
			return;
		}
		response.trial = (int)trial_item->valuedouble;
		study_session_trial(spec, file->session, (size_t)response.trial - 1, &trial);
		const char *scene = spec->scenes[trial.scene].name;
		if (!cJSON_IsString(scene_item) || strcmp(scene_item->valuestring, scene) != 0) {
			char named[QUOTED_SIZE];
			problem(run, path, "%s.scene: trial %d of session %d shows scene "
					   "\"%s\", the answer names %s",
				where, response.trial, file->session, scene,
				cJSON_IsString(scene_item)
					? text_dquoted(scene_item->valuestring, named)
					: "none");
			return;
		}
		response.scene = xstrdup(scene);
		response.repetition = trial.repetition;
	}
	/* The label of an animation's answer, or the one chosen. */
	if (question->scope == GDL_SCOPE_ANIMATION) {
		if (!cJSON_IsString(label_item) || strlen(label_item->valuestring) != 1 ||
		    label_item->valuestring[0] < 'A' ||
		    label_item->valuestring[0] >= study_label(spec->condition_count)) {
			problem(run, path, "%s.label: expected the label of one of the "
					   "trial's animations, A to %c",
				where, study_label(spec->condition_count - 1));
			free(response.scene);
			return;
		}
		label = label_item->valuestring;
		size_t position = (size_t)(label[0] - 'A');
		response.label = xstrdup(label);
		response.condition = xstrdup(spec->conditions[trial.order[position]].name);
	} else if (label_item) {
		problem(run, path, "%s.label: question \"%s\" is not asked of each "
				   "animation",
			where, id);
		free(response.scene);
		return;
	}
	bool valid = true;
	if (ms_item && file->version < 2) {
		problem(run, path, "%s.ms: answers files of version %d have no response "
				   "times; this one says version %d",
			where, 2, file->version);
		valid = false;
	} else if (ms_item && !whole_in(ms_item, 0, STUDY_MAX_RESPONSE_MS)) {
		problem(run, path, "%s.ms: expected the response time, a whole number of "
				   "milliseconds from 0 to %.0f",
			where, STUDY_MAX_RESPONSE_MS);
		valid = false;
	} else if (ms_item) {
		response.response_ms = (int64_t)ms_item->valuedouble;
	}
	if (question->kind == GDL_QUESTION_CHOICE) {
		choice = cJSON_IsString(choice_item) ? choice_item->valuestring : NULL;
		bool none = choice && strcmp(choice, "none") == 0 && question->none;
		bool one = choice && strlen(choice) == 1 && choice[0] >= 'A' &&
			   choice[0] < study_label(spec->condition_count);
		if (!none && !one) {
			problem(run, path, "%s.choice: expected A to %c%s", where,
				study_label(spec->condition_count - 1),
				question->none ? " or \"none\"" : "");
			valid = false;
		} else {
			response.answer = xstrdup(choice);
			response.label = xstrdup(choice);
			if (one)
				response.condition = xstrdup(
					spec->conditions[trial.order[choice[0] - 'A']].name);
		}
	} else if (question->kind == GDL_QUESTION_LIKERT) {
		if (!whole_in(value_item, 1, question->points)) {
			problem(run, path, "%s.value: expected a rating from 1 to %d",
				where, question->points);
			valid = false;
		} else {
			response.value = value_item->valuedouble;
		}
	} else if (!cJSON_IsString(text_item)) {
		problem(run, path, "%s.text: expected the answer's text", where);
		valid = false;
	} else if (!utf8_valid(text_item->valuestring, strlen(text_item->valuestring))) {
		problem(run, path, "%s.text: not valid UTF-8", where);
		valid = false;
	} else {
		response.answer = xstrdup(text_item->valuestring);
	}
	/* seen holds "\nKEY\nKEY\n...": one key a line. */
	struct strbuf key = { 0 };
	strbuf_printf(&key, "\n%d|%s|%s\n", response.trial, id, label ? label : "");
	if (valid && strstr(seen->data, key.data)) {
		problem(run, path, "%s: a second answer to question \"%s\"%s; each is "
				   "answered once",
			where, id, response.trial ? " in this trial" : "");
		valid = false;
	}
	if (valid)
		strbuf_append(seen, key.data + 1);
	strbuf_free(&key);
	/* The line of the checksum, as the page wrote it. */
	if (response.trial)
		strbuf_printf(checksum, "%d", response.trial);
	strbuf_printf(checksum, "\t%s\t%s\t%s\t%s\t", response.scene ? response.scene : "",
		      id, label ? label : "", choice ? choice : "");
	if (cJSON_IsNumber(value_item) && value_item->valuedouble == floor(value_item->valuedouble) &&
	    fabs(value_item->valuedouble) < 1e9)
		strbuf_printf(checksum, "%.0f", value_item->valuedouble);
	strbuf_append_char(checksum, '\t');
	if (cJSON_IsString(text_item))
		strbuf_append(checksum, text_item->valuestring);
	if (file->version >= 2) {
		strbuf_append_char(checksum, '\t');
		if (response.response_ms >= 0)
			strbuf_printf(checksum, "%lld", (long long)response.response_ms);
	}
	strbuf_append_char(checksum, '\n');
	response.question = xstrdup(id);
	if (!valid) {
		free(response.scene);
		free(response.question);
		free(response.condition);
		free(response.label);
		free(response.answer);
		return;
	}
	file->responses = xrealloc(file->responses,
				   (file->count + 1) * sizeof *file->responses);
	file->responses[file->count++] = response;
}

/* Checks that every required question has its answer. */
static void check_complete(struct import_run *run, const char *path,
			   const struct strbuf *seen)
{
	const struct gdl_study *spec = run->study.spec;
	size_t trials = study_trial_count(spec), missing = 0;
	char first[160] = "";
	for (size_t q = 0; q < spec->question_count; q++) {
		const struct gdl_study_question *question = &spec->questions[q];
		if (!question->required)
			continue;
		size_t rounds = question->scope == GDL_SCOPE_SESSION ? 1 : trials;
		size_t labels = question->scope == GDL_SCOPE_ANIMATION ? spec->condition_count : 1;
		for (size_t t = 0; t < rounds; t++)
			for (size_t l = 0; l < labels; l++) {
				struct strbuf key = { 0 };
				int trial = question->scope == GDL_SCOPE_SESSION ? 0 : (int)t + 1;
				char label[2] = { question->scope == GDL_SCOPE_ANIMATION
							  ? study_label(l) : '\0', '\0' };
				strbuf_printf(&key, "\n%d|%s|%s\n", trial, question->id, label);
				bool absent = strstr(seen->data, key.data) == NULL;
				if (absent && missing++ == 0) {
					if (trial)
						snprintf(first, sizeof first,
							 "question \"%s\" of trial %d%s%s",
							 question->id, trial,
							 label[0] ? ", animation " : "", label);
					else
						snprintf(first, sizeof first, "question \"%s\"",
							 question->id);
				}
				strbuf_free(&key);
			}
	}
	if (missing)
		problem(run, path, "answers: %zu required answer%s missing (the first: "
				   "%s); the page saves a file once every required "
				   "question is answered",
			missing, missing == 1 ? " is" : "s are", first);
}

/* The first key that object (or an object inside it) holds twice, or
 * NULL: a JSON file whose keys repeat means two things at once. */
static const char *repeated_key(const cJSON *object)
{
	for (const cJSON *child = object ? object->child : NULL; child; child = child->next) {
		if (cJSON_IsObject(object) && child->string)
			for (const cJSON *earlier = object->child; earlier != child;
			     earlier = earlier->next)
				if (earlier->string && strcmp(earlier->string, child->string) == 0)
					return child->string;
		const char *inner = repeated_key(child);
		if (inner)
			return inner;
	}
	return NULL;
}

/* True when text is a time as the pages write it (JavaScript's
 * toISOString: 2026-12-15T10:02:02.947Z; the milliseconds optional). */
static bool page_time(const char *text)
{
	static const char pattern[] = "dddd-dd-ddTdd:dd:dd";
	size_t length = strlen(text);
	if (length != 20 && length != 24)
		return false;
	for (size_t i = 0; i < sizeof pattern - 1; i++)
		if (pattern[i] == 'd' ? !isdigit((unsigned char)text[i]) : text[i] != pattern[i])
			return false;
	if (length == 24 && (text[19] != '.' || !isdigit((unsigned char)text[20]) ||
			     !isdigit((unsigned char)text[21]) ||
			     !isdigit((unsigned char)text[22])))
		return false;
	if (text[length - 1] != 'Z')
		return false;
	int month = atoi(text + 5), day = atoi(text + 8), hour = atoi(text + 11);
	int minute = atoi(text + 14), second = atoi(text + 17);
	return month >= 1 && month <= 12 && day >= 1 && day <= 31 && hour <= 23 &&
	       minute <= 59 && second <= 60;
}

/* Parses text as one JSON value with nothing but white space after it
 * (cJSON alone stops at the value's end and ignores what follows). NULL
 * when it is not, with *error_at where it went wrong (or NULL) and
 * *trailing true when the value was followed by more. */
static cJSON *parse_whole(const char *text, size_t length, const char **error_at,
			  bool *trailing)
{
	const char *end = NULL;
	*trailing = false;
	cJSON *root = cJSON_ParseWithLengthOpts(text, length, &end, false);
	if (root == NULL) {
		*error_at = cJSON_GetErrorPtr();
		return NULL;
	}
	while (end < text + length && *end && strchr(" \t\r\n", *end))
		end++;
	if (end != text + length) {
		cJSON_Delete(root);
		*error_at = end;
		*trailing = true;
		return NULL;
	}
	return root;
}

/* Reads and checks one file into *file. */
static void check_file(struct import_run *run, const char *path, struct checked_file *file)
{
	memset(file, 0, sizeof *file);
	file->path = path;
	char *text;
	size_t length;
	struct olhar_error err = { 0 };
	if (file_read_all(path, STUDY_ANSWERS_LIMIT, &text, &length, &err)) {
		/* The message names the file. A file that cannot be read is
		 * the system's failure, not the file's: the first one ends
		 * the import as one (exit 3). */
		if (err.status != OLHAR_IO)
			problem(run, NULL, "%s", err.message);
		else if (run->unreadable.status == OLHAR_OK)
			run->unreadable = err;
		file->unreadable = true;
		return;
	}
	size_t before = run->problems;
	cJSON *root = NULL;
	const char *at = NULL;
	bool trailing = false;
	if (!utf8_valid(text, length))
		problem(run, path, "not valid UTF-8; an answers file is the JSON a "
				   "study page saved");
	else if ((root = parse_whole(text, length, &at, &trailing)) == NULL ||
		 !cJSON_IsObject(root)) {
		long offset = at && at >= text && at <= text + length ? (long)(at - text) : -1;
		if (root)
			problem(run, path, "not an answers file: expected a JSON object");
		else if (trailing)
			problem(run, path, "more follows the JSON object (at byte %ld); an "
					   "answers file is the JSON a study page saved",
				offset);
		else if (offset >= 0)
			problem(run, path, "not valid JSON (at byte %ld); an answers file "
					   "is the JSON a study page saved",
				offset);
		else
			problem(run, path, "not valid JSON; an answers file is the JSON "
					   "a study page saved");
	}
	free(text);
	const char *twice = run->problems > before ? NULL : repeated_key(root);
	if (twice) {
		char shown[QUOTED_SIZE];
		problem(run, path, "the key %s is there twice; an answers file is the "
				   "JSON a study page saved",
			text_dquoted(twice, shown));
	}
	if (run->problems > before) {
		cJSON_Delete(root);
		return;
	}
	const char *format = string_member(run, path, root, "format");
	const cJSON *version = cJSON_GetObjectItemCaseSensitive(root, "version");
	char shown[QUOTED_SIZE];
	if (format && strcmp(format, STUDY_ANSWERS_FORMAT) != 0)
		problem(run, path, "format: %s is not an answers file's (\"%s\")",
			text_dquoted(format, shown), STUDY_ANSWERS_FORMAT);
	else if (format && !whole_in(version, STUDY_ANSWERS_FIRST_VERSION,
				    STUDY_ANSWERS_VERSION))
		problem(run, path, "version: this olhar reads answers files of versions "
				   "%d to %d",
			STUDY_ANSWERS_FIRST_VERSION, STUDY_ANSWERS_VERSION);
	else if (format)
		file->version = (int)version->valuedouble;
	const char *name = string_member(run, path, root, "study");
	const char *print = string_member(run, path, root, "fingerprint");
	const char *participant = string_member(run, path, root, "participant");
	const char *started = string_member(run, path, root, "started");
	const char *finished = string_member(run, path, root, "finished");
	const char *checksum = string_member(run, path, root, "checksum");
	const char *times[] = { started, finished };
	for (int i = 0; i < 2; i++)
		if (times[i] && !page_time(times[i]))
			problem(run, path, "%s: %s is not a time as the pages write it "
					   "(2026-12-15T10:02:02.947Z)",
				i == 0 ? "started" : "finished",
				text_dquoted(times[i], shown));
	const cJSON *session = cJSON_GetObjectItemCaseSensitive(root, "session");
	const cJSON *answers = cJSON_GetObjectItemCaseSensitive(root, "answers");
	if (!cJSON_IsArray(answers))
		problem(run, path, "answers: expected a list of answers");
	if (run->problems > before || !use_study(run, path, name, print)) {
		cJSON_Delete(root);
		return;
	}
	if (!whole_in(session, 1, run->row.sessions)) {
		problem(run, path, "session: expected a session number from 1 to %d",
			run->row.sessions);
		cJSON_Delete(root);
		return;
	}
	file->session = (int)session->valuedouble;
	struct strbuf lines = { 0 }, seen = { 0 };
	strbuf_append_char(&seen, '\n');
	strbuf_printf(&lines, "%s %d\n%s\n%s\n%d\n%s\n%s\n%s\n", STUDY_ANSWERS_FORMAT,
		      file->version, name, print, file->session, participant,
		      started, finished);
	int index = 0;
	const cJSON *answer;
	cJSON_ArrayForEach(answer, answers)
		check_answer(run, path, answer, index++, file, &lines, &seen);
	sha256_hex(lines.data, lines.length, file->checksum);
	if (run->problems == before && strcmp(file->checksum, checksum) != 0)
		problem(run, path, "checksum: it does not match the file's answers, so "
				   "the file was changed after its page saved it; "
				   "import the file as the page saved it");
	if (run->problems == before)
		check_complete(run, path, &seen);
	file->participant = xstrdup(participant);
	file->started = xstrdup(started);
	file->finished = xstrdup(finished);
	strbuf_free(&lines);
	strbuf_free(&seen);
	cJSON_Delete(root);
}

int study_import(const char *database_path, char *const *paths, size_t count,
		 study_problem_callback on_problem, void *data,
		 struct study_imported *imported, struct olhar_error *err)
{
	memset(imported, 0, sizeof *imported);
	struct import_run run = { 0 };
	int status = study_open_database(database_path, false, false, &run.db,
					 &imported->notice, err);
	if (status != OLHAR_OK)
		return status;
	struct checked_file *files = xcalloc(count, sizeof *files);
	for (size_t i = 0; i < count; i++) {
		size_t before = run.problems;
		check_file(&run, paths[i], &files[i]);
		if (run.problems > before || files[i].unreadable)
			continue;
		for (size_t k = 0; k < i; k++)
			if (!files[k].unreadable && files[k].session == files[i].session) {
				problem(&run, paths[i], "session: session %d again (%s is "
							"session %d too); each session is "
							"one participant's",
					files[i].session, paths[k], files[k].session);
				break;
			}
		char *file = NULL, *when = NULL;
		bool found = false;
		if (db_study_session_find(run.db, run.row.id, files[i].session, &file,
					  &when, &found, err) == OLHAR_OK &&
		    found) {
			/* The database's own record of the earlier import is
			 * quoted as any input is. */
			char from[QUOTED_SIZE], at[QUOTED_SIZE];
			problem(&run, paths[i], "session: session %d of study \"%s\" is "
						"imported already (from %s, at %s); nothing "
						"of it is imported twice",
				files[i].session, run.row.name,
				text_quoted(file ? file : "", from),
				text_quoted(when ? when : "", at));
		}
		free(file);
		free(when);
	}
	if (run.unreadable.status != OLHAR_OK) {
		status = error_set(err, run.unreadable.status, "%s; nothing was imported",
				   run.unreadable.message);
	} else if (run.problems > 0) {
		if (run.problems == 1) {
			status = error_set(err, OLHAR_INVALID, "%s; nothing was imported",
					   run.messages[0]);
		} else {
			for (size_t i = 0; on_problem && i < run.problems; i++)
				on_problem(run.messages[i], data);
			status = error_set(err, OLHAR_INVALID,
					   "%zu problems in the answers files; nothing was "
					   "imported",
					   run.problems);
		}
	} else {
		status = db_begin(run.db, err);
		for (size_t i = 0; status == OLHAR_OK && i < count; i++) {
			struct db_study_session session = {
				.study = run.row.id, .session = files[i].session,
				.participant = files[i].participant,
				.started_at = files[i].started,
				.finished_at = files[i].finished,
				.checksum = files[i].checksum, .file = files[i].path,
			};
			int64_t id = 0;
			status = db_study_session_add(run.db, &session, &id, err);
			if (status == OLHAR_INVALID) {
				error_prefix(err, "%s", files[i].path);
				size_t length = strlen(err->message);
				snprintf(err->message + length, sizeof err->message - length,
					 "; nothing was imported");
			}
			for (size_t k = 0; status == OLHAR_OK && k < files[i].count; k++)
				status = db_study_response_add(run.db, id, &files[i].responses[k],
							       err);
			imported->answers += files[i].count;
		}
		if (status == OLHAR_OK)
			status = db_commit(run.db, err);
		else
			db_rollback(run.db);
		if (status == OLHAR_OK) {
			imported->sessions = count;
			imported->study = xstrdup(run.row.name);
		} else {
			imported->answers = 0;
		}
	}
	for (size_t i = 0; i < count; i++)
		checked_file_free(&files[i]);
	free(files);
	for (size_t i = 0; i < run.problems; i++)
		free(run.messages[i]);
	free(run.messages);
	if (run.have_study) {
		study_free(&run.study);
		db_study_free(&run.row);
	}
	db_close(run.db);
	return status;
}
