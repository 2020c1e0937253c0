/*
 * olhar study make, import and report end to end, as a user runs them on
 * the thesis' study (examples/study/thesis.gdl): the folder and its pages,
 * the database's rows, the answers files of 21 participants (written as
 * the pages write them, tests/study_answers.c) imported all or none, every
 * kind of bad file refused with its message, and the report's figures
 * against the answers' own arithmetic. The pages in a browser:
 * tests/test_study_browser.c.
 */
#define _XOPEN_SOURCE 700
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/harness.h"
#include "tests/study_answers.h"

struct fixture {
	char *dir, *db, *folder, *example;
	char fingerprint[SHA256_HEX_SIZE];
	struct study study;
};

/* The output of one sqlite3 query on db (caller frees). */
static char *query(const char *db, const char *sql)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"%s\"", db, sql), 0);
	return out;
}

static int setup(void **state)
{
	struct fixture *f = calloc(1, sizeof *f);
	f->dir = scratch_dir();
	f->db = path_join(f->dir, "olhar.db");
	f->folder = path_join(f->dir, "study");
	f->example = source_path("examples/study/thesis.gdl");
	struct run_result run;
	if (run_olhar(&run, NULL, "--db", f->db, "study", "make", f->example, "-o",
		      f->folder, NULL) != 0) {
		fprintf(stderr, "study make failed: %s\n", run.err);
		return -1;
	}
	run_result_free(&run);
	char *print = query(f->db, "SELECT fingerprint FROM study");
	snprintf(f->fingerprint, sizeof f->fingerprint, "%.64s", print);
	free(print);
	struct gdl_problems problems = { 0 };
	struct olhar_error err = { 0 };
	if (study_load_file(f->example, &f->study, &problems, &err) != OLHAR_OK)
		return -1;
	gdl_problems_free(&problems);
	*state = f;
	return 0;
}

static int teardown(void **state)
{
	struct fixture *f = *state;
	study_free(&f->study);
	scratch_remove(f->dir);
	free(f->dir);
	free(f->db);
	free(f->folder);
	free(f->example);
	free(f);
	return 0;
}

/* Writes session's answers file (omit as study_answers_file) under dir;
 * returns its path (caller frees). */
static char *answers_file(const struct fixture *f, const char *print, int session,
			  int omit)
{
	struct strbuf json = { 0 }, name = { 0 };
	study_answers_file(&f->study, print, session, omit, &json);
	strbuf_printf(&name, "%s/answers-%02d-%d.json", f->dir, session, omit);
	file_write(name.data, json.data);
	strbuf_free(&json);
	return strbuf_take(&name);
}

/* Clears the imported sessions, for the next test. */
static void clear_answers(const struct fixture *f)
{
	char *out = query(f->db, "DELETE FROM study_response; DELETE FROM study_session;");
	free(out);
}

/* The folder: an index and 21 self-contained pages, in their own orders,
 * naming no condition; the study recorded. */
static void test_make_writes_the_folder(void **state)
{
	struct fixture *f = *state;
	char *index = path_join(f->folder, "index.html");
	char *index_text = file_read(index);
	assert_non_null(strstr(index_text, "<a href=\"session-21.html\">Session 21</a>"));
	assert_null(strstr(index_text, "session-22"));
	char *one = path_join(f->folder, "session-01.html");
	char *two = path_join(f->folder, "session-02.html");
	char *first = file_read(one), *second = file_read(two);
	assert_non_null(strstr(first, f->fingerprint));
	assert_non_null(strstr(first, "\"session\":1,"));
	assert_non_null(strstr(second, "\"session\":2,"));
	assert_null(strstr(first, "\"lee\""));
	assert_null(strstr(first, "\"behaviour\""));
	assert_null(strstr(first, "src=\"http"));
	assert_non_null(strstr(first, "window.olharPlayer = function"));
	assert_string_not_equal(first, second);
	char *rows = query(f->db, "SELECT name, sessions, length(fingerprint), "
				  "json_array_length(plan, '$.sessions') FROM study");
	assert_string_equal(rows, "thesis|21|64|21\n");
	/* Session 1 shows lee as A in its first trial, session 2 as B. */
	char *plan = query(f->db, "SELECT json_extract(plan, '$.sessions[0].trials[0]."
				  "labels.A'), json_extract(plan, '$.sessions[1].trials[0]."
				  "labels.A'), json_extract(plan, '$.sessions[0].trials[1]."
				  "labels.A') FROM study");
	assert_string_equal(plan, "lee|behaviour|behaviour\n");
	free(plan);
	free(rows);
	free(first);
	free(second);
	free(one);
	free(two);
	free(index_text);
	free(index);
}

/* Made again, the same study is kept; a folder of other files is
 * refused and left as it was. */
static void test_make_again(void **state)
{
	struct fixture *f = *state;
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "make", f->example,
				   "-o", f->folder, NULL),
			 0);
	struct strbuf expected = { 0 };
	strbuf_printf(&expected, "%s: study \"thesis\", 21 sessions of 4 trials, 8 "
				 "animations (fingerprint %.12s)\nthesis: already recorded "
				 "in %s\n",
		      f->folder, f->fingerprint, f->db);
	assert_string_equal(run.out, expected.data);
	run_result_free(&run);
	char *other = path_join(f->dir, "other");
	shell(NULL, "mkdir -p '%s' && echo keep > '%s/notes.txt'", other, other);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "make", f->example,
				   "-o", other, NULL),
			 2);
	strbuf_reset(&expected);
	strbuf_printf(&expected, "olhar: -o %s: the folder holds files study make did "
				 "not write; give a new or empty folder (nothing was "
				 "changed)\n",
		      other);
	assert_string_equal(run.err, expected.data);
	run_result_free(&run);
	char *listing = NULL;
	shell(&listing, "ls -A '%s'", other);
	assert_string_equal(listing, "notes.txt\n");
	free(listing);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "make", f->example,
				   NULL),
			 2);
	assert_non_null(strstr(run.err, "olhar: missing -o DIR"));
	run_result_free(&run);
	strbuf_free(&expected);
	free(other);
}

/* Replaces the first from in the file at path by to. */
static void edit_file(const char *path, const char *from, const char *to)
{
	char *text = file_read(path);
	char *at = strstr(text, from);
	assert_non_null(at);
	struct strbuf changed = { 0 };
	strbuf_append_bytes(&changed, text, (size_t)(at - text));
	strbuf_append(&changed, to);
	strbuf_append(&changed, at + strlen(from));
	file_write(path, changed.data);
	strbuf_free(&changed);
	free(text);
}

/* A copy of the example study in the scratch folder, called name, whose
 * paths lead to the examples; returns its path (caller frees). */
static char *example_copy(const struct fixture *f, const char *name)
{
	char *copy = path_join(f->dir, name);
	char *text = file_read(f->example);
	char *gdl_relative = source_path("examples/gdl");
	char *boards_relative = source_path("examples/storyboards");
	char *gdl = realpath(gdl_relative, NULL), *boards = realpath(boards_relative, NULL);
	free(gdl_relative);
	free(boards_relative);
	struct strbuf fixed = { 0 };
	for (const char *at = text; *at; at++) {
		if (strncmp(at, "\"../gdl\"", 8) == 0) {
			strbuf_printf(&fixed, "\"%s\"", gdl);
			at += 7;
		} else if (strncmp(at, "\"../storyboards/", 16) == 0) {
			strbuf_printf(&fixed, "\"%s/", boards);
			at += 15;
		} else {
			strbuf_append_char(&fixed, *at);
		}
	}
	file_write(copy, fixed.data);
	strbuf_free(&fixed);
	free(gdl);
	free(boards);
	free(text);
	return copy;
}

/* A study file whose storyboard leads nowhere is refused at its key. */
static void test_make_refuses_a_bad_study(void **state)
{
	struct fixture *f = *state;
	char *bad = example_copy(f, "bad.gdl");
	char *boards_relative = source_path("examples/storyboards");
	char *boards = realpath(boards_relative, NULL);
	free(boards_relative);
	struct strbuf from = { 0 };
	strbuf_printf(&from, "%s/shame.gdl", boards);
	edit_file(bad, from.data, "nowhere.gdl");
	char *out = path_join(f->dir, "bad-study");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "make", bad, "-o",
				   out, NULL),
			 1);
	struct strbuf expected = { 0 };
	strbuf_printf(&expected, "olhar: %s: Study.scenes[3].storyboard: \"nowhere.gdl\" "
				 "leads nowhere (%s/nowhere.gdl); paths are read from the "
				 "study file's folder\n",
		      bad, f->dir);
	assert_string_equal(run.err, expected.data);
	assert_false(file_exists(out));
	run_result_free(&run);
	strbuf_free(&expected);
	strbuf_free(&from);
	free(boards);
	free(out);
	free(bad);
}

/* The expected figures, from the answers' own arithmetic: per condition,
 * the ratings of "performance" over every session. */
static void expected_ratings(const struct fixture *f, int sessions, const char *condition,
			     size_t *n, double *mean)
{
	const struct gdl_study *spec = f->study.spec;
	double sum = 0;
	*n = 0;
	for (int s = 1; s <= sessions; s++)
		for (size_t t = 0; t < study_trial_count(spec); t++) {
			struct study_trial trial;
			study_session_trial(spec, s, t, &trial);
			for (size_t l = 0; l < spec->condition_count; l++)
				if (strcmp(spec->conditions[trial.order[l]].name, condition) == 0) {
					sum += study_policy_rating(s, (int)t + 1, (int)l, 5);
					(*n)++;
				}
		}
	*mean = sum / (double)*n;
}

/* 21 files import in one go; the report's figures are the answers'. */
static void test_import_and_report(void **state)
{
	struct fixture *f = *state;
	clear_answers(f);
	const char *argv[40] = { "--db", f->db, "study", "import" };
	char *paths[21];
	for (int s = 1; s <= 21; s++)
		argv[3 + s] = paths[s - 1] = answers_file(f, f->fingerprint, s, 0);
	argv[25] = NULL;
	struct run_result run;
	assert_int_equal(run_olhar_argv(&run, NULL, argv), 0);
	assert_string_equal(run.out, "study \"thesis\": imported 21 sessions, 378 answers\n");
	assert_string_equal(run.err, "");
	run_result_free(&run);
	char *counts = query(f->db, "SELECT count(*), count(value), count(condition) FROM "
				    "study_response");
	/* 168 ratings of animations and 63 of sessions; 84 choices, of which
	 * 21 are "none"; 63 texts. */
	assert_string_equal(counts, "378|231|231\n");
	free(counts);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "json", NULL),
			 0);
	for (int c = 0; c < 2; c++) {
		const char *condition = c ? "behaviour" : "lee";
		size_t n;
		double mean;
		expected_ratings(f, 21, condition, &n, &mean);
		char row[200];
		snprintf(row, sizeof row, "{\"question\":\"performance\",\"scene\":\"all\","
					  "\"condition\":\"%s\",\"n\":%zu,\"mean\":%.6f,",
			 condition, n, mean);
		if (!strstr(run.out, row))
			fail_msg("the report lacks %s in:\n%s", row, run.out);
	}
	/* Sessions rate "alive" 1 + s mod 5: four each of 1 to 5, and a 2. */
	assert_non_null(strstr(run.out, "{\"question\":\"alive\",\"scene\":\"all\","
					"\"condition\":null,\"n\":21,\"mean\":2.952381,"
					"\"median\":3.000000,"));
	/* Choices: trial 1 and 3 choose B, 2 A, 3 none: a third each of the
	 * conditions' labels. Accuracy: behaviour chosen 21 times in 84. */
	char *confusion = strstr(run.out, "\"choices\":[");
	assert_non_null(confusion);
	assert_non_null(strstr(confusion, "\"target\":\"behaviour\",\"correct\":"));
	assert_non_null(strstr(confusion, "\"total\":84,"));
	assert_non_null(strstr(confusion, "\"chance\":0.333333,"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", NULL), 0);
	assert_non_null(strstr(run.out, "study thesis: 21 sessions imported of 21; 231 "
					"ratings, 84 choices, 63 texts"));
	assert_non_null(strstr(run.out, "behaviour vs lee (Wilcoxon signed-rank"));
	assert_non_null(strstr(run.out, "identify (choice; rows: the scene, columns: "
					"the condition chosen)"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "csv", NULL),
			 0);
	const char *csv = "kind,question,scene,condition,n,mean,median,ci_low,ci_high,"
			  "statistic,p,effect\nrating,performance,all,lee,84,";
	assert_true(strncmp(run.out, csv, strlen(csv)) == 0);
	run_result_free(&run);
	char *chart = path_join(f->dir, "chart.svg"), *html = path_join(f->dir, "r.html");
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "html", "-o", html, "--chart", chart, NULL),
			 0);
	assert_string_equal(run.out, "");
	run_result_free(&run);
	char *svg = file_read(chart), *page = file_read(html);
	size_t bars = 0;
	for (const char *at = svg; (at = strstr(at, "class=\"bar\"")); at++)
		bars++;
	assert_int_equal(bars, 10);  /* 2 conditions x (4 scenes + all) */
	assert_non_null(strstr(page, svg));
	/* The page runs and loads nothing. */
	assert_non_null(strstr(page, "<meta http-equiv=\"Content-Security-Policy\" "
				     "content=\"default-src 'none'; style-src "
				     "'unsafe-inline'\"/>\n<title>"));
	assert_null(strstr(page, "<script"));
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "xml", NULL),
			 2);
	assert_non_null(strstr(run.err, "--format: unknown format 'xml'"));
	run_result_free(&run);
	free(svg);
	free(page);
	free(chart);
	free(html);
	for (int s = 0; s < 21; s++)
		free(paths[s]);
}

/* Imports the files and expects exit 1, err, and nothing stored. */
static void refused(const struct fixture *f, const char *expected, const char *first,
		    const char *second)
{
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "import", first,
				   second, NULL),
			 1);
	if (strstr(run.err, expected) == NULL)
		fail_msg("expected \"%s\" in: %s", expected, run.err);
	assert_string_equal(run.out, "");
	run_result_free(&run);
	char *counts = query(f->db, "SELECT count(*) FROM study_session");
	assert_string_equal(counts, "0\n");
	free(counts);
}

/* Every kind of bad file is refused with its message, and with it the
 * good files beside it. */
static void test_import_refusals(void **state)
{
	struct fixture *f = *state;
	clear_answers(f);
	char *good = answers_file(f, f->fingerprint, 1, 0);
	char *two = answers_file(f, f->fingerprint, 2, 0);
	/* A rating changed by hand (session 3 rates trial 1's A 2). */
	char *tampered = answers_file(f, f->fingerprint, 3, 0);
	edit_file(tampered, "\"label\": \"A\", \"value\": 2", "\"label\": \"A\", \"value\": 3");
	struct strbuf expected = { 0 };
	strbuf_printf(&expected, "olhar: %s: checksum: it does not match the file's "
				 "answers, so the file was changed after its page saved "
				 "it; import the file as the page saved it; nothing was "
				 "imported\n",
		      tampered);
	refused(f, expected.data, good, tampered);
	/* Not JSON at all. */
	char *broken = path_join(f->dir, "broken.json");
	file_write(broken, "{\"format\": \"olhar-study-answers\", ");
	refused(f, "broken.json: not valid JSON (at byte", good, broken);
	/* Pages of another version. */
	char *other = answers_file(f, "0000000000000000000000000000000000000000000000000000"
				      "000000000000",
				   4, 0);
	refused(f, "fingerprint: these are answers to another version of study "
		   "\"thesis\" (pages of fingerprint 000000000000; the database holds",
		good, other);
	/* An answer left out (the file's checksum right). */
	char *missing = answers_file(f, f->fingerprint, 5, 2);
	refused(f, "answers: 1 required answer is missing (the first: question "
		   "\"performance\" of trial 1, animation B)",
		good, missing);
	/* A rating off the scale. */
	char *off = answers_file(f, f->fingerprint, 6, 0);
	edit_file(off, "\"value\": ", "\"value\": 9");
	refused(f, "answers[1].value: expected a rating from 1 to 5", good, off);
	/* The same session twice among the files. */
	refused(f, "session: session 1 again", good, good);
	/* Two problems: each on its own line, then how many. */
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "import", tampered,
				   broken, NULL),
			 1);
	assert_non_null(strstr(run.err, "olhar: 2 problems in the answers files; nothing "
					"was imported\n"));
	run_result_free(&run);
	/* A file that cannot be read is a failure of its own (exit 3), named
	 * once; the other files' problems wait for a run that reads them. */
	char *absent = path_join(f->dir, "absent-session.json");
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "import", broken,
				   absent, NULL),
			 3);
	strbuf_reset(&expected);
	strbuf_printf(&expected, "olhar: %s: cannot open: No such file or directory; "
				 "nothing was imported\n",
		      absent);
	assert_string_equal(run.err, expected.data);
	run_result_free(&run);
	free(absent);
	/* Imported once, a session is refused the second time. */
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "import", good, NULL),
			 0);
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "import", two, good,
				   NULL),
			 1);
	strbuf_reset(&expected);
	strbuf_printf(&expected, "olhar: %s: session: session 1 of study \"thesis\" is "
				 "imported already (from '%s', at '",
		      good, good);
	assert_true(strncmp(run.err, expected.data, expected.length) == 0);
	run_result_free(&run);
	char *counts = query(f->db, "SELECT count(*) FROM study_session");
	assert_string_equal(counts, "1\n");
	free(counts);
	strbuf_free(&expected);
	free(good);
	free(two);
	free(tampered);
	free(broken);
	free(other);
	free(missing);
	free(off);
}

/* Once answers are imported, a changed study of the same name is refused. */
static void test_changed_study_refused(void **state)
{
	struct fixture *f = *state;
	clear_answers(f);
	char *good = answers_file(f, f->fingerprint, 1, 0);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "import", good, NULL),
			 0);
	run_result_free(&run);
	char *changed = example_copy(f, "changed.gdl");
	edit_file(changed, "sessions = 21", "sessions = 20");
	char *out = path_join(f->dir, "changed-study");
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "make", changed, "-o",
				   out, NULL),
			 1);
	assert_non_null(strstr(run.err, "olhar: the database holds the answers of 1 session "
					"of another version of study \"thesis\""));
	assert_false(file_exists(out));
	run_result_free(&run);
	free(out);
	free(changed);
	free(good);
}

/* Fewer than 5 ratings give no interval: the report says it is
 * unreliable, in every format; the chart is as wide as its title. */
static void test_report_of_few_sessions(void **state)
{
	struct fixture *f = *state;
	clear_answers(f);
	char *paths[2];
	for (int s = 1; s <= 2; s++)
		paths[s - 1] = answers_file(f, f->fingerprint, s, 0);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "import",
				   paths[0], paths[1], NULL), 0);
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", NULL), 0);
	/* Each condition has 8 ratings of all the scenes, 2 of each scene. */
	static const char *const rows[] = {
		"\n  performance      all              lee               8  3.50  4.0    "
		"2.09 .. 4.91\n",
		"\n  performance      anger            lee               2  4.50  4.5    "
		"unreliable (n < 5)\n",
	};
	for (size_t i = 0; i < 2; i++)
		if (!strstr(run.out, rows[i]))
			fail_msg("the report lacks %s in:\n%s", rows[i], run.out);
	assert_null(strstr(run.out, " .. -"));
	run_result_free(&run);
	/* The free-text answers, in every format; one with a quote, a line
	 * break and markup. */
	char *changed = query(f->db, "UPDATE study_response SET answer = 'too ' || "
				     "char(34) || 'slow' || char(34) || char(10) || "
				     "'<b>' WHERE rowid = (SELECT "
				     "min(rowid) FROM study_response WHERE question = "
				     "'improve')");
	free(changed);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", NULL), 0);
	assert_non_null(strstr(run.out, "\nfree-text answers (6; question, scene, "
					"condition, session: answer)\n"
					"  incoherent       all              -                 "
					"1  answer to incoherent\n"));
	assert_non_null(strstr(run.out, "  improve          all              -       "
					"          1  too \"slow\" <b>\n"
					"  improve          all              -                 "
					"2  answer to improve\n"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "csv", NULL), 0);
	assert_non_null(strstr(run.out, "\ntext,improve,all,-,1,,,,,,,\"too \"\"slow\"\"\n"
					"<b>\"\ntext,improve,all,-,2,,,,,,,\"answer to "
					"improve\"\n"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "json", NULL), 0);
	assert_non_null(strstr(run.out, "{\"question\":\"improve\",\"scene\":\"all\","
					"\"condition\":null,\"session\":1,\"text\":\"too "
					"\\\"slow\\\"\\u000a\\u003cb\\u003e\"}"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "html", NULL), 0);
	assert_non_null(strstr(run.out, "<tr><td>improve</td><td>all</td><td>-</td>"
					"<td>1</td><td>too &quot;slow&quot;\n&lt;b&gt;</td></tr>"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "json", NULL), 0);
	assert_non_null(strstr(run.out, "\"ci95\":null,\"ci95_note\":\"unreliable: n < 5\"}"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "csv", NULL), 0);
	assert_non_null(strstr(run.out, ",,,,unreliable interval\n"));
	run_result_free(&run);
	char *chart = path_join(f->dir, "few.svg");
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "html", "--chart", chart, NULL), 0);
	assert_non_null(strstr(run.out, "<td>unreliable (n &lt; 5)</td>"));
	run_result_free(&run);
	char *svg = file_read(chart);
	/* The title's characters at 0.62 em of 13 px, after the 50 px margin. */
	const char *title = strstr(svg, "font-weight=\"bold\">") + 20;
	size_t characters = 0;
	for (const char *p = title; *p != '<'; p++)
		characters += ((unsigned char)*p & 0xC0) != 0x80;
	double width = strtod(strstr(svg, "width=\"") + 7, NULL);
	assert_true(width >= 50 + 0.62 * 13 * (double)characters);
	free(svg);
	free(chart);
	free(paths[0]);
	free(paths[1]);
}

/* Without answers there is nothing to report; without a study, neither. */
static void test_report_needs_answers(void **state)
{
	struct fixture *f = *state;
	clear_answers(f);
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", NULL), 1);
	assert_string_equal(run.err, "olhar: study thesis: no answers imported yet; import "
				     "the participants' files with olhar study import "
				     "FILE.json...\n");
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--study",
				   "other", NULL),
			 1);
	assert_string_equal(run.err, "olhar: --study other: the database holds no such "
				     "study (it holds thesis)\n");
	run_result_free(&run);
}

/* A study file's problems are reported at their key paths, every one. */
static void test_study_file_problems(void **state)
{
	struct fixture *f = *state;
	char *bad = path_join(f->dir, "problems.gdl");
	file_write(bad,
		   "Study = {\n"
		   "  title = \"T\",\n"
		   "  scenes = { { name = \"Shame Scene\", storyboard = \"s.gdl\" } },\n"
		   "  conditions = { { name = \"lee\", gaze = \"defualt\" },\n"
		   "    { name = \"b\", gaze = \"behaviour\", amplitude = 3 } },\n"
		   "  questions = {\n"
		   "    { id = \"q\", kind = \"likert\", text = \"x\", anchors = { \"a\", \"b\", \"c\" } },\n"
		   "    { id = \"c\", kind = \"choice\", text = \"x\", target = \"nobody\" },\n"
		   "  },\n"
		   "  design = { sessions = 0, colour = 1 },\n"
		   "}\n");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "gdl", "check", bad, NULL), 1);
	struct strbuf expected = { 0 };
	static const char template[] =
		      "@: Study.scenes[1].name: \"Shame Scene\" is not a name olhar can "
		      "use for a scene: lower-case letters, digits and '-' (at most 64, not "
		      "starting with '-'), such as \"shame-scene\"\n"
		      "@: Study.conditions[1].gaze: unknown gaze \"defualt\"; allowed: "
		      "\"behaviour\", \"default\", \"static\" or \"perlin\"; did you mean "
		      "'default'?\n"
		      "@: Study.conditions[2].amplitude: amplitude is perlin's; this "
		      "condition's gaze is \"behaviour\"\n"
		      "@: Study.questions[1].anchors: expected 2 anchors (the ends of the "
		      "scale) or 5 (one a point), found 3\n"
		      "@: Study.questions[2].target: unknown condition \"nobody\"; "
		      "allowed: \"lee\" or \"b\"\n"
		      "@: Study.design: unknown key \"colour\"; allowed keys: type, "
		      "sessions, repetitions, seed, order, compare\n"
		      "@: Study.design.sessions: sessions 0 is out of [1, 1000]\n"
		      "olhar: gdl check: 1 of 1 file failed\n";
	for (const char *c = template; *c; c++)
		if (*c == '@')
			strbuf_append(&expected, bad);
		else
			strbuf_append_char(&expected, *c);
	assert_string_equal(run.err, expected.data);
	run_result_free(&run);
	/* study make prints each and says how many, making nothing. */
	char *out = path_join(f->dir, "problems-study");
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "make", bad, "-o", out,
				   NULL),
			 1);
	assert_non_null(strstr(run.err, "olhar: "));
	assert_non_null(strstr(run.err, "Study.design.sessions: sessions 0 is out of"));
	assert_false(file_exists(out));
	run_result_free(&run);
	strbuf_free(&expected);
	free(out);
	free(bad);
}

/* The canonical form of the example loads to itself. */
static void test_study_file_canonical(void **state)
{
	struct fixture *f = *state;
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "gdl", "fmt", f->example, NULL), 0);
	char *once = path_join(f->dir, "once.gdl");
	file_write(once, run.out);
	assert_non_null(strstr(run.out, "    { name = \"lee\", gaze = \"default\", model = "
					"\"thesis\" },\n"));
	assert_non_null(strstr(run.out, "    compare = { \"behaviour\", \"lee\" },\n"));
	char *first = run.out;
	run.out = NULL;
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "gdl", "fmt", once, NULL), 0);
	assert_string_equal(run.out, first);
	run_result_free(&run);
	free(first);
	free(once);
}

/* A study of three conditions, two rounds of the scenes in a fixed
 * order, a rating of each scene and free text about each animation:
 * Friedman's test over the conditions, chance a third. */
static void test_three_conditions(void **state)
{
	struct fixture *f = *state;
	char *gdl_relative = source_path("examples/gdl");
	char *boards_relative = source_path("examples/storyboards");
	char *gdl = realpath(gdl_relative, NULL), *boards = realpath(boards_relative, NULL);
	char *path = path_join(f->dir, "three.gdl");
	struct strbuf text = { 0 };
	strbuf_printf(&text,
		      "Study = {\n"
		      "  name = \"three\", title = \"Three\", gdl_dir = \"%s\",\n"
		      "  scenes = {\n"
		      "    { name = \"anger\", storyboard = \"%s/anger.gdl\" },\n"
		      "    { name = \"shame\", storyboard = \"%s/shame.gdl\" },\n"
		      "  },\n"
		      "  conditions = {\n"
		      "    { name = \"still\", gaze = \"static\" },\n"
		      "    { name = \"noise\", gaze = \"perlin\", amplitude = 4 },\n"
		      "    { name = \"behaviour\", gaze = \"behaviour\" },\n"
		      "  },\n"
		      "  questions = {\n"
		      "    { id = \"natural\", kind = \"likert\", points = 7,\n"
		      "      text = \"How natural?\", anchors = { \"not\", \"very\" } },\n"
		      "    { id = \"clear\", kind = \"likert\", scope = \"scene\",\n"
		      "      text = \"How clear was the scene?\", anchors = { \"not\", \"very\" } },\n"
		      "    { id = \"which\", kind = \"choice\", text = \"Which is it?\",\n"
		      "      target = \"behaviour\" },\n"
		      "    { id = \"note\", kind = \"text\", scope = \"animation\", text = \"Why?\" },\n"
		      "  },\n"
		      "  design = { sessions = 6, repetitions = 2, order = \"fixed\", seed = 5 },\n"
		      "}\n",
		      gdl, boards, boards);
	file_write(path, text.data);
	char *db = path_join(f->dir, "three.db"), *out = path_join(f->dir, "three-study");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "study", "make", path, "-o", out,
				   NULL),
			 0);
	assert_non_null(strstr(run.out, "study \"three\", 6 sessions of 4 trials, 12 "
					"animations"));
	run_result_free(&run);
	struct study study;
	struct gdl_problems problems = { 0 };
	struct olhar_error err = { 0 };
	assert_int_equal(study_load_file(path, &study, &problems, &err), OLHAR_OK);
	/* Fixed order: the scenes as written, twice. */
	struct study_trial trial;
	study_session_trial(study.spec, 4, 2, &trial);
	assert_int_equal(trial.scene, 0);
	assert_int_equal(trial.repetition, 2);
	char *print = query(db, "SELECT fingerprint FROM study");
	print[64] = '\0';
	const char *argv[16] = { "--db", db, "study", "import" };
	char *files[6];
	for (int s = 1; s <= 6; s++) {
		struct strbuf json = { 0 }, name = { 0 };
		study_answers_file(&study, print, s, 0, &json);
		strbuf_printf(&name, "%s/three-%d.json", f->dir, s);
		file_write(name.data, json.data);
		argv[3 + s] = files[s - 1] = strbuf_take(&name);
		strbuf_free(&json);
	}
	argv[10] = NULL;
	assert_int_equal(run_olhar_argv(&run, NULL, argv), 0);
	/* A session: 4 trials of 3 ratings, 3 notes, a rating of the scene
	 * and a choice. */
	assert_string_equal(run.out, "study \"three\": imported 6 sessions, 192 answers\n");
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "study", "report", "--format",
				   "json", NULL),
			 0);
	/* Friedman's test on each session's mean rating per condition. */
	double scores[6 * 3];
	for (int s = 1; s <= 6; s++)
		for (size_t c = 0; c < 3; c++) {
			double sum = 0;
			int n = 0;
			for (size_t t = 0; t < 4; t++) {
				study_session_trial(study.spec, s, t, &trial);
				for (size_t l = 0; l < 3; l++)
					if (trial.order[l] == c) {
						sum += study_policy_rating(s, (int)t + 1, (int)l, 7);
						n++;
					}
			}
			scores[(s - 1) * 3 + c] = sum / n;
		}
	struct study_friedman expected;
	study_friedman(scores, 6, 3, NULL, &expected);
	char row[160];
	snprintf(row, sizeof row, "{\"question\":\"natural\",\"n\":6,\"df\":2,"
				  "\"chi_square\":%.6f,",
		 expected.statistic);
	if (!strstr(run.out, row))
		fail_msg("the report lacks %s in:\n%s", row, run.out);
	const char *clear = "{\"question\":\"clear\",\"scene\":\"anger\","
			    "\"condition\":null,\"n\":12,";
	if (!strstr(run.out, clear))
		fail_msg("the report lacks %s in:\n%s", clear, run.out);
	assert_non_null(strstr(run.out, "\"columns\":[\"still\",\"noise\",\"behaviour\"]"));
	assert_non_null(strstr(run.out, "\"chance\":0.333333,"));
	run_result_free(&run);
	char *notes = query(db, "SELECT count(*), count(DISTINCT condition) FROM "
				"study_response WHERE question = 'note'");
	assert_string_equal(notes, "72|3\n");
	free(notes);
	for (int s = 0; s < 6; s++)
		free(files[s]);
	gdl_problems_free(&problems);
	study_free(&study);
	strbuf_free(&text);
	free(print);
	free(db);
	free(out);
	free(path);
	free(gdl);
	free(boards);
	free(gdl_relative);
	free(boards_relative);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_make_writes_the_folder),
		cmocka_unit_test(test_make_again),
		cmocka_unit_test(test_make_refuses_a_bad_study),
		cmocka_unit_test(test_import_and_report),
		cmocka_unit_test(test_import_refusals),
		cmocka_unit_test(test_changed_study_refused),
		cmocka_unit_test(test_report_of_few_sessions),
		cmocka_unit_test(test_report_needs_answers),
		cmocka_unit_test(test_study_file_problems),
		cmocka_unit_test(test_study_file_canonical),
		cmocka_unit_test(test_three_conditions),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
