/*
 * olhar film alias | aliases | merge end to end: translated titles that
 * resolve on import and on the command line, and a split made by
 * --create-film undone by film merge, all or nothing, kept in history,
 * refused across frame rates unless --retime.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/base.h"
#include "tests/harness.h"

/* Compares the output of a sqlite3 query on the fixture's database. */
static void expect_sql(const struct scratch_project *fixture, const char *query,
		       const char *expected)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"%s\"", fixture->db, query), 0);
	assert_string_equal(out, expected);
	free(out);
}

/* Runs olhar on the fixture and checks its status and whole output. */
static void expect_run(const struct scratch_project *fixture, const char *input,
		       int status, const char *out, const char *err, ...)
{
	const char *words[16];
	size_t count = 0;
	va_list args;
	va_start(args, err);
	for (const char *word; (word = va_arg(args, const char *)) != NULL;)
		words[count++] = word;
	va_end(args);
	for (size_t i = count; i < 16; i++)
		words[i] = NULL;
	struct run_result result;
	int got = run_olhar_on(&result, fixture->db, input, words[0], words[1],
			       words[2], words[3], words[4], words[5], words[6],
			       words[7], words[8], words[9], words[10], NULL);
	if (got != status)
		fail_msg("status %d, not %d; stderr: %s", got, status, result.err);
	assert_string_equal(result.out, out);
	assert_string_equal(result.err, err);
	run_result_free(&result);
}

/* Inside Out and Spirited Away (23.976 fps). */
static int setup(void **state)
{
	scratch_project_setup(state);
	struct scratch_project *fixture = *state;
	olhar_ok(fixture->db, "film", "add", "Inside Out", "--year", "2015", NULL);
	olhar_ok(fixture->db, "film", "add", "Spirited Away", "--fps", "23.976",
		 "--style", "anime", NULL);
	return 0;
}

/* Observations, SQL: film, character, start, end, annotator, by id. */
#define ROWS_QUERY                                                              \
	"SELECT o.id, f.title, c.name, s.start_ms, s.end_ms, a.name FROM "      \
	"observation o JOIN scene s ON s.id = o.scene_id JOIN film f ON f.id = " \
	"s.film_id JOIN character c ON c.id = s.character_id JOIN annotator a " \
	"ON a.id = o.annotator_id ORDER BY o.id"

static void test_alias_resolves_on_import_and_command_line(void **state)
{
	struct scratch_project *fixture = *state;
	const char *sheet = "filme,início,fim,emoção,personagem\n"
			    "Divertida Mente,0:01,0:02,Alegria,Alegria\n"
			    "A Viagem de Chihiro,0:10,0:12,Medo,Sen\n";
	/* Without aliases the Brazilian titles are unknown films. */
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db, sheet, "annotate",
				      "import", "-", NULL), 1);
	run_result_free(&result);
	expect_run(fixture, NULL, 0, "",
		   "olhar: 'Divertida Mente' now names film 1 ('Inside Out')\n",
		   "film", "alias", "Divertida Mente", "Inside Out", NULL);
	expect_run(fixture, NULL, 0, "",
		   "olhar: 'A Viagem de Chihiro' now names film 2 ('Spirited "
		   "Away')\n",
		   "film", "alias", " A Viagem de Chihiro ", "spirited away", NULL);
	/* An alias may name the film through another alias or its id. */
	expect_run(fixture, NULL, 0, "",
		   "olhar: 'Chihiro' now names film 2 ('Spirited Away')\n",
		   "film", "alias", "Chihiro", "a viagem de chihiro", NULL);
	expect_run(fixture, sheet, 0, "imported 2 observations from -\n", "",
		   "annotate", "import", "-", NULL);
	expect_sql(fixture, ROWS_QUERY,
		   "1|Inside Out|Alegria|1000|2000|\n"
		   "2|Spirited Away|Sen|10000|12000|\n");
	/* --film and FILM operands take aliases too. */
	char *list = olhar_output(fixture->db, "annotate", "list", "--film",
				  "DIVERTIDA MENTE", NULL);
	assert_non_null(strstr(list, "\n1   Inside Out  00:00:01.000"));
	assert_null(strstr(list, "Spirited"));
	free(list);
	expect_run(fixture, NULL, 0, "",
		   "olhar: film 2 ('Spirited Away') changed (see 'olhar film "
		   "history 2')\n",
		   "film", "edit", "chihiro", "--year", "2001", NULL);
	expect_run(fixture, NULL, 0,
		   "ALIAS                ID  FILM\n"
		   "Divertida Mente      1   Inside Out\n"
		   "A Viagem de Chihiro  2   Spirited Away\n"
		   "Chihiro              2   Spirited Away\n",
		   "", "film", "aliases", NULL);
	expect_run(fixture, NULL, 0,
		   "ALIAS            ID  FILM\n"
		   "Divertida Mente  1   Inside Out\n",
		   "", "film", "aliases", "1", NULL);
	/* Refusals: a title in use, an alias given, an unknown film, an
	 * empty alias; and a new film may not take an alias's title. */
	expect_run(fixture, NULL, 1, "",
		   "olhar: 'inside out' already names film 'Inside Out' (id 1)\n",
		   "film", "alias", "inside out", "Inside Out", NULL);
	expect_run(fixture, NULL, 1, "",
		   "olhar: 'Chihiro' already names another film, 'Spirited Away' "
		   "(id 2); to join the two, use 'olhar film merge'\n",
		   "film", "alias", "Chihiro", "Inside Out", NULL);
	expect_run(fixture, NULL, 1, "",
		   "olhar: unknown film 'Insde Out'; did you mean 'Inside Out'? "
		   "(add it with 'olhar film add', or see 'olhar film list')\n",
		   "film", "alias", "Inside Out 2015", "Insde Out", NULL);
	expect_run(fixture, NULL, 1, "",
		   "olhar: alias: an alias is a title in UTF-8 text, not empty and "
		   "without control characters\n",
		   "film", "alias", " ", "Inside Out", NULL);
	expect_run(fixture, NULL, 1, "",
		   "olhar: 'Divertida Mente' is an alias of film 'Inside Out' (id "
		   "1); see 'olhar film aliases'\n",
		   "film", "add", "Divertida mente", NULL);
	expect_sql(fixture, "SELECT count(*) FROM film_alias; SELECT count(*) FROM "
			    "film", "3\n2\n");
}

/* The import of a lab's sheet with Brazilian titles and --create-film. */
static const char split_sheet[] =
	"film,character,start,end,emotion,annotator\n"
	"Divertida Mente,Alegria,0:01,0:02,joy,bia\n"
	"Inside Out,alegria,0:01,0:02,joy,ana\n"
	"Divertida Mente,Tristeza,0:05,0:07,sadness,bia\n";

static void test_merge_undoes_a_split(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db, split_sheet, "annotate",
				      "import", "-", "--create-film", NULL), 0);
	run_result_free(&result);
	olhar_ok(fixture->db, "annotate", "rm", "3", NULL);
	expect_run(fixture, NULL, 0,
		   "merged film 3 ('Divertida Mente') into film 1 ('Inside Out'): "
		   "2 observations moved, 1 character added; 'Divertida Mente' is "
		   "now an alias of 'Inside Out'\n",
		   "", "film", "merge", "Divertida Mente", "inside out", NULL);
	/* Alegria meets alegria: one scene, two annotators. */
	expect_sql(fixture, ROWS_QUERY,
		   "1|Inside Out|alegria|1000|2000|bia\n"
		   "2|Inside Out|alegria|1000|2000|ana\n"
		   "3|Inside Out|Tristeza|5000|7000|bia\n");
	expect_sql(fixture, "SELECT count(DISTINCT scene_id) FROM observation; "
			    "SELECT deleted FROM observation WHERE id = 3",
		   "2\n1\n");
	/* Each move is in the observation's history, the merge in the
	 * film's. */
	char *history = olhar_output(fixture->db, "annotate", "history", "1", NULL);
	assert_non_null(strstr(history, " update\n  film: Divertida Mente -> "
					"Inside Out\n  character: Alegria -> "
					"alegria\n"));
	free(history);
	history = olhar_output(fixture->db, "film", "history", "3", NULL);
	assert_non_null(strstr(history, " merge\nnow: merged into film 1 ('Inside Out')\n"));
	free(history);
	char *films = olhar_output(fixture->db, "film", "list", "--format", "csv",
				   NULL);
	assert_null(strstr(films, "Divertida"));
	free(films);
	/* The title now names Inside Out: the next import of the same
	 * sheet creates no film. */
	expect_run(fixture, split_sheet, 0, "imported 3 observations from -\n", "",
		   "annotate", "import", "-", "--create-film", "--allow-duplicates",
		   NULL);
	expect_sql(fixture, "SELECT count(*) FROM film; SELECT count(DISTINCT "
			    "scene_id) FROM observation", "3\n2\n");
	/* Merging again, or into itself, is refused. */
	expect_run(fixture, NULL, 1, "",
		   "olhar: 'Divertida Mente' and 'Inside Out' are the same film, "
		   "'Inside Out' (id 1)\n",
		   "film", "merge", "Divertida Mente", "Inside Out", NULL);
	/* Along a later merge and a removal, the history says where the
	 * film went. */
	olhar_ok(fixture->db, "film", "add", "Joe's Film", NULL);
	olhar_ok(fixture->db, "film", "add", "Emptied", NULL);
	olhar_ok(fixture->db, "film", "merge", "Joe's Film", "Emptied", NULL);
	olhar_ok(fixture->db, "film", "rm", "Emptied", NULL);
	history = olhar_output(fixture->db, "film", "history", "4", NULL);
	assert_non_null(strstr(history, " merge\nnow: merged into film 5 ('Emptied'), "
					"since removed\n"));
	free(history);
	olhar_ok(fixture->db, "film", "add", "Third", NULL);
	olhar_ok(fixture->db, "film", "merge", "Inside Out", "Third", NULL);
	history = olhar_output(fixture->db, "film", "history", "3", NULL);
	assert_non_null(strstr(history, "now: merged into film 1 ('Inside Out'), "
					"itself merged into film 6 ('Third')\n"));
	free(history);
	olhar_ok(fixture->db, "film", "add", "Quoted's", NULL);
	olhar_ok(fixture->db, "film", "merge", "Third", "Quoted's", NULL);
	history = olhar_output(fixture->db, "film", "history", "6", NULL);
	assert_non_null(strstr(history, "now: merged into film 7 ('Quoted\\'s')\n"));
	free(history);
}

static void test_merge_across_frame_rates(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db,
				      "film,character,start,end,emotion\n"
				      "A Viagem de Chihiro,Sen,00:00:10:12,"
				      "00:01:00:00,fear\n"
				      "Spirited Away,Sen,0:10.5,0:12,fear\n",
				      "annotate", "import", "-", "--create-film",
				      NULL), 0);
	run_result_free(&result);
	expect_run(fixture, NULL, 1, "",
		   "olhar: film 'A Viagem de Chihiro' is at 24 fps and 'Spirited "
		   "Away' at 23.976 fps: add --retime to keep each time's frame "
		   "(times counted in frames of 24 fps), or first give 'A Viagem de "
		   "Chihiro' the fps of 'Spirited Away' with 'olhar film edit' to "
		   "keep the times as they are\n",
		   "film", "merge", "A Viagem de Chihiro", "Spirited Away", NULL);
	expect_sql(fixture, ROWS_QUERY,
		   "1|A Viagem de Chihiro|Sen|10500|60000|\n"
		   "2|Spirited Away|Sen|10500|12000|\n");
	/* Frame 252 at 24 fps is 10.5 s; at 23.976 fps, 10.511 s. */
	expect_run(fixture, NULL, 0,
		   "merged film 3 ('A Viagem de Chihiro') into film 2 ('Spirited "
		   "Away'): 1 observation moved, times retimed to keep their "
		   "frames; 'A Viagem de Chihiro' is now an alias of 'Spirited "
		   "Away'\n",
		   "", "film", "merge", "3", "Spirited Away", "--retime", NULL);
	expect_sql(fixture, ROWS_QUERY,
		   "1|Spirited Away|Sen|10511|60060|\n"
		   "2|Spirited Away|Sen|10500|12000|\n");
}

static void test_merge_is_all_or_nothing(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db, split_sheet, "annotate",
				      "import", "-", "--create-film", NULL), 0);
	run_result_free(&result);
	/* The second move fails: nothing of the merge is kept. */
	assert_int_equal(shell(NULL, "sqlite3 '%s' \"CREATE TRIGGER refuse BEFORE "
				     "UPDATE ON observation WHEN OLD.id = 3 BEGIN "
				     "SELECT RAISE(ABORT, 'refused'); END\"",
			       fixture->db), 0);
	run_olhar_on(&result, fixture->db, NULL, "film", "merge", "Divertida Mente",
		     "Inside Out", NULL);
	assert_int_equal(result.status, 1);
	assert_string_equal(result.out, "");
	char expected[512];
	snprintf(expected, sizeof expected, "olhar: %s: moving the observations: "
		 "refused\n", fixture->db);
	assert_string_equal(result.err, expected);
	run_result_free(&result);
	expect_sql(fixture, ROWS_QUERY,
		   "1|Divertida Mente|Alegria|1000|2000|bia\n"
		   "2|Inside Out|alegria|1000|2000|ana\n"
		   "3|Divertida Mente|Tristeza|5000|7000|bia\n");
	expect_sql(fixture, "SELECT count(*) FROM film WHERE merged_into IS NOT "
			    "NULL; SELECT count(*) FROM film_alias; SELECT count(*) "
			    "FROM character; SELECT count(*) FROM film_history; "
			    "SELECT count(*) FROM observation_history",
		   "0\n0\n3\n0\n0\n");
}

int main(void)
{
#define TEST(name) cmocka_unit_test_setup_teardown(name, setup, scratch_project_teardown)
	const struct CMUnitTest tests[] = {
		TEST(test_alias_resolves_on_import_and_command_line),
		TEST(test_merge_undoes_a_split),
		TEST(test_merge_across_frame_rates),
		TEST(test_merge_is_all_or_nothing),
	};
#undef TEST
	return cmocka_run_group_tests_name("film_merge", tests, NULL, NULL);
}
