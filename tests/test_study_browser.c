/*
 * A study's pages in a real browser: olhar makes the thesis' study
 * (examples/study/thesis.gdl), then tests/browser/take_study.js opens
 * session pages from file:// in headless Chromium, offline, plays every
 * animation, answers every question by clicking and typing, reloads
 * part-way (nothing may be lost), and saves the answers file with the
 * page's button. The files must import, and their report must be the one
 * of the same answers written by tests/study_answers.c into a database of
 * its own: so the page records what was clicked, under the right
 * conditions, with a checksum olhar accepts. The same study in Portuguese
 * (examples/study/tese.gdl, language = "pt-BR") is taken too: its pages
 * show the Portuguese texts and no English one, and its file imports.
 *
 * make check installs Debian's chromium and the npm packages first
 * (mk/browser-deps.sh); a missing one is a failure, never a skip.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "tests/harness.h"
#include "tests/study_answers.h"

/* The sessions the browser takes. */
#define SESSIONS 2

struct fixture {
	char *dir, *db, *folder, *example;
	char *answers[SESSIONS];        /* the files the pages saved */
	char *output[SESSIONS];         /* what the driver printed */
	int status[SESSIONS];
	/* The Portuguese study's first session. */
	char *tese_db, *tese_folder, *tese_answers, *tese_output;
	int tese_status;
};

/* The Portuguese texts a pt-BR session shows (docs/study.md, "Languages"),
 * and English words it must not. */
static const char tese_shown[] =
	"Boas-vindas|Começar|Cena 1 de 4|Cena 4 de 4|Assista a cada animação quantas "
	"vezes quiser e depois responda abaixo.|Animação A|Animação B|Mostrando a "
	"animação B|Avançar|Voltar|Reproduzir|quadro|tempo|Últimas perguntas|(opcional)|"
	"Muito obrigado|Salvar minhas respostas|Salvo. Envie o arquivo à equipe da "
	"pesquisa.|Sessão 1";
static const char tese_hidden[] =
	"lee,behaviour,Animation,Scene,Watch,Next,Back,Play,Pause,Welcome,Start,Showing,"
	"optional,frame";

/* Fails unless the browser and the npm packages are there. */
static void require_browser(void)
{
	const char *chromium = getenv("OLHAR_CHROMIUM");
	if (chromium == NULL)
		chromium = "/usr/bin/chromium";
	if (access(chromium, X_OK) != 0)
		fail_msg("%s is missing: 'make check' installs it (mk/browser-deps.sh)",
			 chromium);
	char *package = source_path("tests/browser/node_modules/playwright-core/"
				    "package.json");
	bool present = file_exists(package);
	free(package);
	if (!present)
		fail_msg("tests/browser/node_modules lacks playwright-core: 'make "
			 "check' installs it (mk/browser-deps.sh)");
}

static int setup(void **state)
{
	struct fixture *f = calloc(1, sizeof *f);
	f->dir = scratch_dir();
	f->db = path_join(f->dir, "olhar.db");
	f->folder = path_join(f->dir, "study");
	f->example = source_path("examples/study/thesis.gdl");
	*state = f;
	struct run_result run;
	int made = run_olhar(&run, NULL, "--db", f->db, "study", "make", f->example, "-o",
			     f->folder, NULL);
	run_result_free(&run);
	if (made != 0)
		return -1;
	char *script = source_path("tests/browser/take_study.js");
	for (int s = 1; s <= SESSIONS; s++) {
		struct strbuf page = { 0 }, answers = { 0 };
		strbuf_printf(&page, "%s/session-%02d.html", f->folder, s);
		strbuf_printf(&answers, "%s/saved-%02d.json", f->dir, s);
		f->status[s - 1] = shell(&f->output[s - 1],
					 "node '%s' --page '%s' --save '%s' --session %d "
					 "--hidden lee,behaviour 2>&1",
					 script, page.data, answers.data, s);
		f->answers[s - 1] = strbuf_take(&answers);
		strbuf_free(&page);
	}
	/* The Portuguese study, in a database of its own. */
	f->tese_db = path_join(f->dir, "tese.db");
	f->tese_folder = path_join(f->dir, "estudo");
	f->tese_answers = path_join(f->dir, "tese-01.json");
	char *tese = source_path("examples/study/tese.gdl");
	made = run_olhar(&run, NULL, "--db", f->tese_db, "study", "make", tese, "-o",
			 f->tese_folder, NULL);
	run_result_free(&run);
	free(tese);
	if (made != 0)
		return -1;
	f->tese_status = shell(&f->tese_output,
			       "node '%s' --page '%s/session-01.html' --save '%s' --session 1 "
			       "--hidden '%s' --shown '%s' 2>&1",
			       script, f->tese_folder, f->tese_answers, tese_hidden,
			       tese_shown);
	free(script);
	return 0;
}

static int teardown(void **state)
{
	struct fixture *f = *state;
	for (int s = 0; s < SESSIONS; s++) {
		free(f->answers[s]);
		free(f->output[s]);
	}
	free(f->tese_db);
	free(f->tese_folder);
	free(f->tese_answers);
	free(f->tese_output);
	scratch_remove(f->dir);
	free(f->dir);
	free(f->db);
	free(f->folder);
	free(f->example);
	free(f);
	return 0;
}

/* The driver ran to its end in every session, and every check passed:
 * each scene complete, the animations played, no condition named on
 * screen, the answers kept over a reload, the file saved, no console
 * error and no request for anything but the page itself. */
static void test_sessions_taken_by_clicking(void **state)
{
	struct fixture *f = *state;
	require_browser();
	static const char *const checks[] = {
		"scene-1-complete", "scene-2-complete", "scene-3-complete",
		"scene-4-complete", "reload-keeps-answers", "animations-played",
		"conditions-hidden", "saved", "no-console-error", "no-network-request",
	};
	for (int s = 0; s < SESSIONS; s++) {
		const char *out = f->output[s] ? f->output[s] : "";
		if (f->status[s] != 0 || strstr(out, "\nDONE\n") == NULL)
			fail_msg("session %d: the driver did not finish (status %d):\n%s",
				 s + 1, f->status[s], out);
		for (size_t i = 0; i < sizeof checks / sizeof checks[0]; i++) {
			char pass[80];
			snprintf(pass, sizeof pass, "CHECK %s pass ", checks[i]);
			if (strstr(out, pass) == NULL)
				fail_msg("session %d: %s did not pass:\n%s", s + 1, checks[i],
					 out);
		}
		if (strstr(out, " fail "))
			fail_msg("session %d: a check failed:\n%s", s + 1, out);
	}
}

/* The saved files import; their report is the report of the same answers
 * written by the tests' own writer. */
static void test_saved_answers_import_and_report(void **state)
{
	struct fixture *f = *state;
	require_browser();
	for (int s = 0; s < SESSIONS; s++)
		if (!file_exists(f->answers[s]))
			fail_msg("session %d saved no file:\n%s", s + 1,
				 f->output[s] ? f->output[s] : "");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "import",
				   f->answers[0], f->answers[1], NULL),
			 0);
	assert_string_equal(run.out, "study \"thesis\": imported 2 sessions, 36 answers\n");
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", f->db, "study", "report", "--format",
				   "json", NULL),
			 0);
	char *from_browser = run.out;
	run.out = NULL;
	run_result_free(&run);
	/* The same answers, written by the tests' writer, in a database of
	 * their own (the same study makes the same pages and fingerprint). */
	char *db = path_join(f->dir, "expected.db"), *folder = path_join(f->dir, "expected");
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "study", "make", f->example, "-o",
				   folder, NULL),
			 0);
	run_result_free(&run);
	struct study study;
	struct gdl_problems problems = { 0 };
	struct olhar_error err = { 0 };
	assert_int_equal(study_load_file(f->example, &study, &problems, &err), OLHAR_OK);
	char *print = NULL;
	assert_int_equal(shell(&print, "sqlite3 '%s' 'SELECT fingerprint FROM study' | "
				       "tr -d '\\n'",
			       db),
			 0);
	char *files[SESSIONS];
	for (int s = 1; s <= SESSIONS; s++) {
		struct strbuf json = { 0 }, name = { 0 };
		study_answers_file(&study, print, s, 0, &json);
		strbuf_printf(&name, "%s/written-%02d.json", f->dir, s);
		file_write(name.data, json.data);
		files[s - 1] = strbuf_take(&name);
		strbuf_free(&json);
	}
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "study", "import", files[0],
				   files[1], NULL),
			 0);
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "study", "report", "--format",
				   "json", NULL),
			 0);
	assert_string_equal(from_browser, run.out);
	/* And the figures are there: 16 ratings of performance. */
	assert_non_null(strstr(run.out, "\"question\":\"performance\",\"scene\":\"all\","
					"\"condition\":\"lee\",\"n\":8,"));
	run_result_free(&run);
	/* What was typed is stored as typed. */
	char *texts = NULL;
	assert_int_equal(shell(&texts, "sqlite3 '%s' \"SELECT count(*) FROM study_response "
				       "WHERE answer = 'answer to improve'\"",
			       f->db),
			 0);
	assert_string_equal(texts, "2\n");
	free(texts);
	for (int s = 0; s < SESSIONS; s++)
		free(files[s]);
	gdl_problems_free(&problems);
	study_free(&study);
	free(print);
	free(db);
	free(folder);
	free(from_browser);
}

/* The pages record response times: each saved answer carries its ms,
 * from its trial's first showing to its last change. The driver plays
 * both animations of a trial (150 ms each, at least) before it answers,
 * and gives up after 150 s, which bound them. */
static void test_response_times_recorded(void **state)
{
	struct fixture *f = *state;
	require_browser();
	for (int s = 0; s < SESSIONS; s++) {
		char *text = file_read(f->answers[s]);
		cJSON *root = cJSON_Parse(text);
		free(text);
		assert_non_null(root);
		assert_int_equal(cJSON_GetObjectItemCaseSensitive(root, "version")->valueint, 2);
		const cJSON *answers = cJSON_GetObjectItemCaseSensitive(root, "answers");
		assert_int_equal(cJSON_GetArraySize(answers), 18);
		const cJSON *answer;
		double previous = 0;
		int previous_trial = -1;
		cJSON_ArrayForEach(answer, answers) {
			const cJSON *ms = cJSON_GetObjectItemCaseSensitive(answer, "ms");
			const cJSON *trial = cJSON_GetObjectItemCaseSensitive(answer, "trial");
			if (!cJSON_IsNumber(ms))
				fail_msg("session %d: an answer without its time", s + 1);
			if (ms->valuedouble != (double)(long)ms->valuedouble ||
			    ms->valuedouble > 150000 || (trial && ms->valuedouble < 300))
				fail_msg("session %d: an answer of trial %d in %.1f ms", s + 1,
					 trial ? trial->valueint : 0, ms->valuedouble);
			/* Within a trial (and among the session's answers) the
			 * driver answers in the file's order. */
			int number = trial ? trial->valueint : 0;
			if (number == previous_trial && ms->valuedouble < previous)
				fail_msg("session %d: the answers of trial %d out of order",
					 s + 1, number);
			previous_trial = number;
			previous = ms->valuedouble;
		}
		cJSON_Delete(root);
	}
}

/* The Portuguese study runs: every check passes, its pages showed the
 * Portuguese texts and none of the English words, and what its page saved
 * imports, typed answers as typed. */
static void test_portuguese_session(void **state)
{
	struct fixture *f = *state;
	require_browser();
	static const char *const checks[] = {
		"scene-1-complete", "scene-2-complete", "scene-3-complete",
		"scene-4-complete", "reload-keeps-answers", "animations-played",
		"conditions-hidden", "saved", "texts-shown", "no-console-error",
		"no-network-request",
	};
	const char *out = f->tese_output ? f->tese_output : "";
	if (f->tese_status != 0 || strstr(out, "\nDONE\n") == NULL)
		fail_msg("the pt-BR session: the driver did not finish (status %d):\n%s",
			 f->tese_status, out);
	for (size_t i = 0; i < sizeof checks / sizeof checks[0]; i++) {
		char pass[80];
		snprintf(pass, sizeof pass, "CHECK %s pass ", checks[i]);
		if (strstr(out, pass) == NULL)
			fail_msg("the pt-BR session: %s did not pass:\n%s", checks[i], out);
	}
	assert_non_null(strstr(out, "CHECK texts-shown pass 19 texts shown\n"));
	assert_non_null(strstr(out, "CHECK saved pass tese-session-01.json after 18 questions\n"));
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", f->tese_db, "study", "import",
				   f->tese_answers, NULL),
			 0);
	assert_string_equal(run.out, "study \"tese\": imported 1 session, 18 answers\n");
	run_result_free(&run);
	char *texts = NULL;
	assert_int_equal(shell(&texts, "sqlite3 '%s' \"SELECT count(*) FROM study_response "
				       "WHERE answer LIKE 'answer to %%'\"",
			       f->tese_db),
			 0);
	assert_string_equal(texts, "3\n");
	free(texts);
	/* Its export has every answer's response time. */
	assert_int_equal(run_olhar(&run, NULL, "--db", f->tese_db, "study", "export", NULL), 0);
	size_t rows = 0;
	for (char *line = strchr(run.out, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
		char *end = strchr(line + 1, '\n');
		if (end == NULL || end[-1] == ',')
			fail_msg("a row without its response time:\n%s", run.out);
		rows++;
	}
	assert_int_equal(rows, 18);
	run_result_free(&run);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_sessions_taken_by_clicking),
		cmocka_unit_test(test_saved_answers_import_and_report),
		cmocka_unit_test(test_response_times_recorded),
		cmocka_unit_test(test_portuguese_session),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
