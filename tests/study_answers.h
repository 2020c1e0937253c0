/*
 * Answers files for the study tests, written as a session page writes
 * them (docs/study.md, "The answers file"), with the answers of
 * tests/browser/take_study.js's policy: the browser test's files and these
 * must import to the same report.
 */
#ifndef OLHAR_TESTS_STUDY_ANSWERS_H
#define OLHAR_TESTS_STUDY_ANSWERS_H

#include "study/study.h"

/* take_study.js's answer to a rating of the animation at label position
 * (0: A) in trial (1..) of session, on points; of the session (trial 0). */
int study_policy_rating(int session, int trial, int position, int points);

/* take_study.js's choice in trial (1..): "A", "B" or "none". */
const char *study_policy_choice(int trial, bool has_none);

/* The response time the tests' files give the n-th answer of a file
 * (1..): 1500 + 250 n ms. */
long study_policy_ms(int n);

/*
 * Appends session's answers file for study (loaded from its file), by the
 * policy, with fingerprint and its checksum, to json, in the format the
 * pages write now (version 2: each answer with its response time, by
 * study_policy_ms). Every question is answered but the omit-th answer
 * (1..; 0: none is left out). study_answers_file_version writes version 1
 * (the pages' format before response times) or 2.
 */
void study_answers_file(const struct study *study, const char *fingerprint,
			int session, int omit, struct strbuf *json);
void study_answers_file_version(const struct study *study, const char *fingerprint,
				int session, int omit, int version, struct strbuf *json);

#endif
