/*
 * tests/study_answers.c: see study_answers.h.
 */
#include <stdio.h>
#include <string.h>

#include "tests/study_answers.h"

int study_policy_rating(int session, int trial, int position, int points)
{
	if (trial == 0)
		return 1 + session % points;
	return 1 + (3 * trial + 2 * position + session) % points;
}

const char *study_policy_choice(int trial, bool has_none)
{
	if (trial == 3 && has_none)
		return "none";
	return trial % 2 ? "B" : "A";
}

long study_policy_ms(int n)
{
	return 1500 + 250L * n;
}

/* Appends one answer to json and its line to lines; count[0] counts the
 * answers, count[1] is the one left out, count[2] the file's version. */
static void answer(struct strbuf *json, struct strbuf *lines, int *count, int trial,
		   const char *scene, const char *question, const char *label,
		   const char *choice, int value, const char *text)
{
	if (++count[0] == count[1])
		return;
	/* The answers written so far, for their response time. */
	int written = count[0] - (count[1] > 0 && count[1] < count[0]);
	strbuf_append(json, count[0] == 1 || (count[0] == 2 && count[1] == 1) ? "\n  {" : ",\n  {");
	if (trial)
		strbuf_printf(json, "\"trial\": %d, \"scene\": \"%s\", ", trial, scene);
	strbuf_printf(json, "\"question\": \"%s\"", question);
	if (label)
		strbuf_printf(json, ", \"label\": \"%s\"", label);
	if (choice)
		strbuf_printf(json, ", \"choice\": \"%s\"", choice);
	if (value)
		strbuf_printf(json, ", \"value\": %d", value);
	if (text)
		strbuf_printf(json, ", \"text\": \"%s\"", text);
	if (count[2] >= 2)
		strbuf_printf(json, ", \"ms\": %ld", study_policy_ms(written));
	strbuf_append_char(json, '}');
	if (trial)
		strbuf_printf(lines, "%d", trial);
	strbuf_printf(lines, "\t%s\t%s\t%s\t%s\t", trial ? scene : "", question,
		      label ? label : "", choice ? choice : "");
	if (value)
		strbuf_printf(lines, "%d", value);
	strbuf_printf(lines, "\t%s", text ? text : "");
	if (count[2] >= 2)
		strbuf_printf(lines, "\t%ld", study_policy_ms(written));
	strbuf_append_char(lines, '\n');
}

void study_answers_file(const struct study *study, const char *fingerprint,
			int session, int omit, struct strbuf *json)
{
	study_answers_file_version(study, fingerprint, session, omit, 2, json);
}

void study_answers_file_version(const struct study *study, const char *fingerprint,
				int session, int omit, int version, struct strbuf *json)
{
	const struct gdl_study *spec = study->spec;
	struct strbuf lines = { 0 }, answers = { 0 };
	const char *participant = "0123abcd", *started = "2026-01-02T10:00:00.000Z",
		   *finished = "2026-01-02T10:20:00.000Z";
	strbuf_printf(&lines, "olhar-study-answers %d\n%s\n%s\n%d\n%s\n%s\n%s\n",
		      version, study->name, fingerprint, session, participant, started,
		      finished);
	int count[3] = { 0, omit, version };
	size_t trials = study_trial_count(spec);
	for (size_t t = 0; t < trials; t++) {
		struct study_trial trial;
		study_session_trial(spec, session, t, &trial);
		const char *scene = spec->scenes[trial.scene].name;
		int number = (int)t + 1;
		/* As the page: each animation's questions, then the scene's. */
		for (size_t q = 0; q < spec->question_count; q++) {
			const struct gdl_study_question *question = &spec->questions[q];
			if (question->scope != GDL_SCOPE_ANIMATION)
				continue;
			char text[96];
			snprintf(text, sizeof text, "answer to %s", question->id);
			for (size_t l = 0; l < spec->condition_count; l++) {
				char label[2] = { study_label(l), '\0' };
				if (question->kind == GDL_QUESTION_LIKERT)
					answer(&answers, &lines, count, number, scene,
					       question->id, label, NULL,
					       study_policy_rating(session, number, (int)l,
								   question->points),
					       NULL);
				else if (question->kind == GDL_QUESTION_TEXT)
					answer(&answers, &lines, count, number, scene,
					       question->id, label, NULL, 0, text);
			}
		}
		for (size_t q = 0; q < spec->question_count; q++) {
			const struct gdl_study_question *question = &spec->questions[q];
			if (question->scope != GDL_SCOPE_SCENE)
				continue;
			char text[96];
			snprintf(text, sizeof text, "answer to %s", question->id);
			if (question->kind == GDL_QUESTION_CHOICE)
				answer(&answers, &lines, count, number, scene, question->id,
				       NULL, study_policy_choice(number, question->none != NULL),
				       0, NULL);
			else if (question->kind == GDL_QUESTION_LIKERT)
				answer(&answers, &lines, count, number, scene, question->id,
				       NULL, NULL,
				       study_policy_rating(session, number, 0, question->points),
				       NULL);
			else
				answer(&answers, &lines, count, number, scene, question->id,
				       NULL, NULL, 0, text);
		}
	}
	for (size_t q = 0; q < spec->question_count; q++) {
		const struct gdl_study_question *question = &spec->questions[q];
		if (question->scope != GDL_SCOPE_SESSION)
			continue;
		char text[96];
		snprintf(text, sizeof text, "answer to %s", question->id);
		if (question->kind == GDL_QUESTION_LIKERT)
			answer(&answers, &lines, count, 0, NULL, question->id, NULL, NULL,
			       study_policy_rating(session, 0, 0, question->points), NULL);
		else if (question->kind == GDL_QUESTION_TEXT)
			answer(&answers, &lines, count, 0, NULL, question->id, NULL, NULL, 0,
			       text);
	}
	char checksum[SHA256_HEX_SIZE];
	sha256_hex(lines.data, lines.length, checksum);
	strbuf_printf(json, "{\n \"format\": \"olhar-study-answers\",\n \"version\": %d,\n"
			    " \"study\": \"%s\",\n \"fingerprint\": \"%s\",\n \"session\": %d,\n"
			    " \"participant\": \"%s\",\n \"started\": \"%s\",\n"
			    " \"finished\": \"%s\",\n \"answers\": [%s\n ],\n"
			    " \"checksum\": \"%s\"\n}\n",
		      version, study->name, fingerprint, session, participant, started,
		      finished, answers.data, checksum);
	strbuf_free(&lines);
	strbuf_free(&answers);
}
