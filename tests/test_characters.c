/*
 * olhar character list | rename | merge and annotate list --character end
 * to end: one annotator's Kaonashi is another's No-Face.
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

/* Runs olhar on the fixture and checks its status and whole output. */
static void expect_run(const struct scratch_project *fixture, int status,
		       const char *out, const char *err, ...)
{
	const char *words[12] = { NULL };
	size_t count = 0;
	va_list args;
	va_start(args, err);
	for (const char *word; (word = va_arg(args, const char *)) != NULL;)
		words[count++] = word;
	va_end(args);
	struct run_result result;
	int got = run_olhar_on(&result, fixture->db, NULL, words[0], words[1],
			       words[2], words[3], words[4], words[5], words[6],
			       words[7], NULL);
	if (got != status)
		fail_msg("status %d, not %d; stderr: %s", got, status, result.err);
	assert_string_equal(result.out, out);
	assert_string_equal(result.err, err);
	run_result_free(&result);
}

/* Two films; Spirited Away's spirit logged as Kaonashi by bia and as
 * No-Face by ana, and a Sen in both films. */
static int setup(void **state)
{
	scratch_project_setup(state);
	struct scratch_project *fixture = *state;
	olhar_ok(fixture->db, "film", "add", "Spirited Away", NULL);
	olhar_ok(fixture->db, "film", "add", "Coco", NULL);
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db,
				      "film,character,start,end,emotion,annotator\n"
				      "Spirited Away,Kaonashi,0:01,0:02,joy,bia\n"
				      "Spirited Away,No-Face,0:01,0:02,fear,ana\n"
				      "Spirited Away,No-Face,0:05,0:06,fear,ana\n"
				      "Coco,Miguel,0:01,0:02,joy,ana\n"
				      "Coco,Sen,0:01,0:02,joy,ana\n"
				      "Spirited Away,Sen,0:01,0:02,joy,ana\n"
				      "Spirited Away,Kaonashi,0:09,0:10,joy,bia\n",
				      "annotate", "import", "-", NULL), 0);
	run_result_free(&result);
	olhar_ok(fixture->db, "annotate", "rm", "7", NULL);
	return 0;
}

static void test_list(void **state)
{
	struct scratch_project *fixture = *state;
	expect_run(fixture, 0,
		   "ID  FILM           NAME      OBSERVATIONS  SCENES  ANNOTATORS\n"
		   "3   Coco           Miguel    1             1       1\n"
		   "4   Coco           Sen       1             1       1\n"
		   "1   Spirited Away  Kaonashi  1             1       1\n"
		   "2   Spirited Away  No-Face   2             2       1\n"
		   "5   Spirited Away  Sen       1             1       1\n",
		   "", "character", "list", NULL);
	expect_run(fixture, 0,
		   "id,film,name,observations,scenes,annotators\n"
		   "3,Coco,Miguel,1,1,1\n4,Coco,Sen,1,1,1\n",
		   "", "character", "list", "--film", "COCO", "--format", "csv",
		   NULL);
	expect_run(fixture, 1, "",
		   "olhar: --film: unknown film 'Cocoa'; did you mean 'Coco'? (add "
		   "it with 'olhar film add', or see 'olhar film list')\n",
		   "character", "list", "--film", "Cocoa", NULL);
	/* An observation with no annotator is no annotator more, as db stats
	 * counts them. */
	olhar_ok(fixture->db, "annotate", "add", "--film", "Coco", "--start", "0:05",
		 "--end", "0:06", "--emotion", "joy", "--character", "Miguel", NULL);
	expect_run(fixture, 0,
		   "id,film,name,observations,scenes,annotators\n"
		   "3,Coco,Miguel,2,2,1\n4,Coco,Sen,1,1,1\n",
		   "", "character", "list", "--film", "Coco", "--format", "csv",
		   NULL);
}

static void test_rename(void **state)
{
	struct scratch_project *fixture = *state;
	expect_run(fixture, 1, "",
		   "olhar: character 'Sen' is in 2 films; say which with --film F "
		   "(see 'olhar character list')\n",
		   "character", "rename", "Sen", "Chihiro", NULL);
	expect_run(fixture, 0, "",
		   "olhar: character 'Sen' of 'Spirited Away' renamed 'Chihiro' (id "
		   "5)\n",
		   "character", "rename", "sen", "Chihiro", "--film",
		   "spirited away", NULL);
	expect_run(fixture, 0, "",
		   "olhar: character 'Miguel' of 'Coco' unchanged\n",
		   "character", "rename", "miguel", "Miguel", NULL);
	expect_run(fixture, 1, "",
		   "olhar: film 'Spirited Away' already has a character 'No-Face' "
		   "(names match in any case and without accents); to make the two "
		   "one, use 'olhar character merge Kaonashi No-Face'\n",
		   "character", "rename", "Kaonashi", "no-face", NULL);
	expect_run(fixture, 1, "",
		   "olhar: unknown character 'Kaonasi'; did you mean 'Kaonashi'? "
		   "(see 'olhar character list')\n",
		   "character", "rename", "Kaonasi", "Spirit", NULL);
	char *out = olhar_output(fixture->db, "annotate", "list", "--character",
				 "chihiro", "--format", "csv", NULL);
	assert_non_null(strstr(out, ",Spirited Away,Chihiro,00:00:01.000,"));
	assert_null(strstr(out, "Coco"));
	free(out);
}

static void test_merge_and_list_by_character(void **state)
{
	struct scratch_project *fixture = *state;
	expect_run(fixture, 0, "",
		   "olhar: merged character 'Kaonashi' of 'Spirited Away' into "
		   "'No-Face' (id 2): 2 observations moved, each kept in its "
		   "history\n",
		   "character", "merge", "kaonashi", "No-Face", NULL);
	expect_run(fixture, 0,
		   "ID  FILM           NAME     OBSERVATIONS  SCENES  ANNOTATORS\n"
		   "2   Spirited Away  No-Face  3             2       2\n"
		   "5   Spirited Away  Sen      1             1       1\n",
		   "", "character", "list", "--film", "Spirited Away", NULL);
	/* bia's and ana's observations of 0:01 are one scene now. */
	expect_run(fixture, 0,
		   "ID  FILM           START         END           CHARACTER  "
		   "ANNOTATOR  EMOTION  OBSERVED\n"
		   "1   Spirited Away  00:00:01.000  00:00:02.000  No-Face    bia   "
		   "     joy      -\n"
		   "2   Spirited Away  00:00:01.000  00:00:02.000  No-Face    ana   "
		   "     fear     -\n"
		   "3   Spirited Away  00:00:05.000  00:00:06.000  No-Face    ana   "
		   "     fear     -\n",
		   "", "annotate", "list", "--character", "no-face", NULL);
	char *history = olhar_output(fixture->db, "annotate", "history", "7", NULL);
	assert_non_null(strstr(history, " update\n  character: Kaonashi -> "
					"No-Face\nnow: deleted\n"));
	free(history);
	expect_run(fixture, 1, "",
		   "olhar: --character: in film 'Spirited Away', 'Kaonashi' is the "
		   "name of a character merged into 'No-Face' (id 2): its "
		   "observations are that one's now (see 'olhar character list')\n",
		   "annotate", "list", "--character", "Kaonashi", NULL);
	expect_run(fixture, 1, "",
		   "olhar: --character: unknown character 'Miguel' in film 'Spirited "
		   "Away' (see 'olhar character list')\n",
		   "annotate", "list", "--character", "Miguel", "--film",
		   "Spirited Away", NULL);
	expect_run(fixture, 1, "",
		   "olhar: 'No-Face' and 'no-face' are the same character\n",
		   "character", "merge", "No-Face", "no-face", NULL);
}

/* agreement says why an observation pairs with nobody, and that two
 * characters covering the same seconds for different annotators are
 * likely one: once merged, they pair. */
static void test_agreement_finds_the_alias(void **state)
{
	struct scratch_project *fixture = *state;
	char *out = olhar_output(fixture->db, "agreement", "--bootstrap", "0", NULL);
	assert_non_null(strstr(out, "\n  Spirited Away, Kaonashi, 00:00:01.000-00:00:02.000, "
				    "bia (observation 1); no other annotator logged the "
				    "character\n"));
	assert_non_null(strstr(out, "\nLikely aliases (2): characters of a film whose "
				    "observations cover the same seconds, logged by "
				    "different annotators ('olhar character merge' makes "
				    "two one):\n  Spirited Away: Sen and Kaonashi (IoU of "
				    "their seconds 1.00)\n  Spirited Away: Kaonashi and "
				    "No-Face (IoU of their seconds 0.50)\n"));
	free(out);
	olhar_ok(fixture->db, "character", "merge", "Kaonashi", "No-Face", NULL);
	out = olhar_output(fixture->db, "agreement", "--bootstrap", "0", NULL);
	assert_true(strncmp(out, "5 scenes, 1 of them logged by two or more of 2 "
				 "annotators (ana, bia);", 69) == 0);
	assert_non_null(strstr(out, "\n  Spirited Away, No-Face, 00:00:05.000-00:00:06.000, "
				    "ana (observation 3); best IoU with bia 0.00 "
				    "(--min-overlap 0.50)\n"));
	assert_null(strstr(out, "Likely aliases"));
	free(out);
	out = olhar_output(fixture->db, "agreement", "--format", "json", "--bootstrap",
			   "0", NULL);
	assert_non_null(strstr(out, "\"best_overlaps\":\t[{\n\t\t\t\t\t\"annotator\":\t"
				    "\"bia\",\n\t\t\t\t\t\"overlap\":\t0\n\t\t\t\t}]"));
	assert_non_null(strstr(out, "\"likely_aliases\":\t[],"));
	free(out);
}

/* A new name that is not one line of UTF-8 text is refused by every
 * rename, and an unknown list format by every list, changing nothing. */
static void test_refusals(void **state)
{
	struct scratch_project *fixture = *state;
	const char *const control = "olhar: NEW: contains a control character\n";
	const char *const not_utf8 = "olhar: NEW: not valid UTF-8\n";
	expect_run(fixture, 1, "", control, "character", "rename", "Sen",
		   "Chi\thiro", "--film", "Coco", NULL);
	expect_run(fixture, 1, "", not_utf8, "character", "rename", "Sen",
		   "Chi\xffhiro", "--film", "Coco", NULL);
	expect_run(fixture, 1, "", control, "character", "merge", "Kaonashi",
		   "No-Face\x7f", NULL);
	expect_run(fixture, 1, "", control, "annotator", "rename", "ana",
		   "A\nna", NULL);
	expect_run(fixture, 1, "", not_utf8, "annotator", "rename", "ana",
		   "\xc3", NULL);
	const char *const format =
		"olhar: --format: unknown format 'xml'; allowed: table, csv, json\n";
	expect_run(fixture, 2, "", format, "character", "list", "--format",
		   "xml", NULL);
	expect_run(fixture, 2, "", format, "annotator", "list", "--format",
		   "xml", NULL);
	expect_run(fixture, 2, "", format, "film", "list", "--format", "xml",
		   NULL);
	expect_run(fixture, 0,
		   "id,name,observations,deleted,scenes,films\n"
		   "2,ana,5,0,5,2\n1,bia,1,1,1,1\n",
		   "", "annotator", "list", "--format", "csv", NULL);
	expect_run(fixture, 0,
		   "id,film,name,observations,scenes,annotators\n"
		   "3,Coco,Miguel,1,1,1\n4,Coco,Sen,1,1,1\n",
		   "", "character", "list", "--film", "coco", "--format", "csv",
		   NULL);
}

/* A name merged into another goes on naming that one: an observation or
 * an import that names it lands on the character (or annotator) it was
 * merged into, along later merges too; a film merged into one where the
 * name was merged follows it; and a rename to a name a merged one still
 * bears is refused, naming why, changing nothing. */
static void test_merged_names_name_what_they_were_merged_into(void **state)
{
	struct scratch_project *fixture = *state;
	olhar_ok(fixture->db, "character", "merge", "Kaonashi", "No-Face", NULL);
	olhar_ok(fixture->db, "annotator", "rename", "bia", "ana", "--merge", NULL);
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "add",
				      "--film", "Spirited Away", "--start", "0:20",
				      "--end", "0:21", "--emotion", "joy",
				      "--character", "KAONASHI", "--annotator", "Bia",
				      NULL), 0);
	assert_string_equal(result.out, "8\n");
	run_result_free(&result);
	assert_int_equal(run_olhar_on(&result, fixture->db,
				      "film,character,start,end,emotion,annotator\n"
				      "Spirited Away,Kaonashi,0:30,0:31,fear,bia\n",
				      "annotate", "import", "-", NULL), 0);
	run_result_free(&result);
	for (int id = 8; id <= 9; id++) {
		char text[16];
		snprintf(text, sizeof text, "%d", id);
		char *out = olhar_output(fixture->db, "annotate", "show", text, NULL);
		assert_non_null(strstr(out, "\ncharacter: No-Face\n"));
		assert_non_null(strstr(out, "\nannotator: ana\n"));
		free(out);
	}
	/* An edit naming the merged character, or the annotator in another
	 * case, changes nothing and adds no version to the history. */
	expect_run(fixture, 0, "", "olhar: observation 8 unchanged\n", "annotate",
		   "edit", "8", "character=Kaonashi", "annotator=BIA", NULL);
	char *versions = olhar_output(fixture->db, "annotate", "history", "8", NULL);
	assert_null(strstr(versions, " update\n"));
	free(versions);
	/* A list by a merged name says whose observations they are now. */
	expect_run(fixture, 1, "",
		   "olhar: --character: in film 'Spirited Away', 'kaonashi' is the "
		   "name of a character merged into 'No-Face' (id 2): its "
		   "observations are that one's now (see 'olhar character list')\n",
		   "annotate", "list", "--character", "kaonashi", NULL);
	expect_run(fixture, 1, "",
		   "olhar: --annotator: 'BIA' is the name of an annotator merged "
		   "into 'ana' (id 2): its observations are that one's now (see "
		   "'olhar annotator list')\n",
		   "annotate", "list", "--annotator", "BIA", NULL);
	char *out;
	/* Along a later merge: Kaonashi -> No-Face -> Sen. */
	olhar_ok(fixture->db, "character", "merge", "No-Face", "Sen", "--film",
		 "Spirited Away", NULL);
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "add",
				      "--film", "Spirited Away", "--start", "0:40",
				      "--end", "0:41", "--emotion", "joy",
				      "--character", "Kaonashi", "--annotator", "ana",
				      NULL), 0);
	run_result_free(&result);
	out = olhar_output(fixture->db, "annotate", "show", "10", NULL);
	assert_non_null(strstr(out, "\ncharacter: Sen\n"));
	free(out);
	/* Nothing changes on a refused rename. */
	char *before = olhar_output(fixture->db, "character", "list", NULL);
	expect_run(fixture, 1, "",
		   "olhar: in film 'Spirited Away', 'Kaonashi' is the name of a "
		   "character merged into 'Sen' (id 5), and stays so that imports "
		   "naming it find that one; choose another name\n",
		   "character", "rename", "Sen", "Kaonashi", "--film",
		   "Spirited Away", NULL);
	expect_run(fixture, 1, "",
		   "olhar: 'bia' is the name of an annotator merged into 'ana' (id "
		   "2), and stays so that imports naming it find that one; choose "
		   "another name\n",
		   "annotator", "rename", "ana", "bia", NULL);
	char *after = olhar_output(fixture->db, "character", "list", NULL);
	assert_string_equal(after, before);
	free(before);
	free(after);
	/* A film whose Kaonashi meets the merged one goes to Sen. */
	olhar_ok(fixture->db, "film", "add", "Sen to Chihiro", NULL);
	olhar_ok(fixture->db, "annotate", "add", "--film", "Sen to Chihiro", "--start",
		 "0:50", "--end", "0:51", "--emotion", "joy", "--character",
		 "Kaonashi", "--annotator", "ana", NULL);
	expect_run(fixture, 0,
		   "merged film 3 ('Sen to Chihiro') into film 1 ('Spirited Away'): 1 "
		   "observation moved; 'Sen to Chihiro' is now an alias of 'Spirited "
		   "Away'\n",
		   "", "film", "merge", "Sen to Chihiro", "Spirited Away", NULL);
	out = olhar_output(fixture->db, "annotate", "list", "--character", "Sen",
			   "--film", "Spirited Away", "--format", "csv", NULL);
	assert_non_null(strstr(out, ",Spirited Away,Sen,00:00:50.000,00:00:51.000,"));
	free(out);
	out = olhar_output(fixture->db, "character", "list", NULL);
	assert_null(strstr(out, "Kaonashi"));
	free(out);
	/* A merged name may not be taken in any other case either. */
	olhar_ok(fixture->db, "annotate", "add", "--film", "Coco", "--start", "0:30",
		 "--end", "0:31", "--emotion", "joy", "--annotator", "carl", NULL);
	expect_run(fixture, 1, "",
		   "olhar: 'Bia' is the name of an annotator merged into 'ana' (id "
		   "2), and stays so that imports naming it find that one; choose "
		   "another name\n",
		   "annotator", "rename", "carl", "Bia", NULL);
	olhar_ok(fixture->db, "annotate", "add", "--film", "Spirited Away", "--start",
		 "0:35", "--end", "0:36", "--emotion", "joy", "--character", "Haku",
		 NULL);
	expect_run(fixture, 1, "",
		   "olhar: in film 'Spirited Away', 'KAONASHI' is the name of a "
		   "character merged into 'Sen' (id 5), and stays so that imports "
		   "naming it find that one; choose another name\n",
		   "character", "rename", "Haku", "KAONASHI", "--film",
		   "Spirited Away", NULL);
	/* Twins an older database held (schema 005 merged them into one):
	 * another spelling of a name merged into an annotator or character
	 * is still its own to take; the merged twin's very name is not. */
	char *raw = NULL;
	assert_int_equal(shell(&raw, "sqlite3 '%s' \"INSERT INTO annotator (name, "
				     "folded, merged_into) VALUES ('Ana', 'ana', 2); "
				     "INSERT INTO character (film_id, name, folded, "
				     "merged_into) VALUES (2, 'miguel', 'miguel', 3)\"",
			       fixture->db),
			 0);
	free(raw);
	expect_run(fixture, 0, "", "olhar: annotator 'ana' renamed 'ANA' (id 2)\n",
		   "annotator", "rename", "ana", "ANA", NULL);
	expect_run(fixture, 1, "",
		   "olhar: 'Ana' is the name of an annotator merged into 'ANA' (id "
		   "2), and stays so that imports naming it find that one; choose "
		   "another name\n",
		   "annotator", "rename", "ANA", "Ana", NULL);
	expect_run(fixture, 0, "",
		   "olhar: character 'Miguel' of 'Coco' renamed 'MIGUEL' (id 3)\n",
		   "character", "rename", "Miguel", "MIGUEL", "--film", "Coco", NULL);
	olhar_ok(fixture->db, "character", "rename", "MIGUEL", "Miguel", "--film",
		 "Coco", NULL);
	/* The same name merged in two films: which one is asked. */
	olhar_ok(fixture->db, "annotate", "add", "--film", "Coco", "--start", "0:40",
		 "--end", "0:41", "--emotion", "joy", "--character", "Kaonashi",
		 NULL);
	olhar_ok(fixture->db, "character", "merge", "Kaonashi", "Miguel", "--film",
		 "Coco", NULL);
	expect_run(fixture, 1, "",
		   "olhar: --character: 'Kaonashi' is the name of characters merged "
		   "into others in 2 films; say which with --film F\n",
		   "annotate", "list", "--character", "Kaonashi", NULL);
	expect_run(fixture, 1, "",
		   "olhar: --character: in film 'Coco', 'Kaonashi' is the name of a "
		   "character merged into 'Miguel' (id 3): its observations are that "
		   "one's now (see 'olhar character list')\n",
		   "annotate", "list", "--character", "Kaonashi", "--film", "Coco",
		   NULL);
}

int main(void)
{
#define TEST(name) cmocka_unit_test_setup_teardown(name, setup, scratch_project_teardown)
	const struct CMUnitTest tests[] = {
		TEST(test_list),
		TEST(test_rename),
		TEST(test_merge_and_list_by_character),
		TEST(test_agreement_finds_the_alias),
		TEST(test_refusals),
		TEST(test_merged_names_name_what_they_were_merged_into),
	};
#undef TEST
	return cmocka_run_group_tests_name("characters", tests, NULL, NULL);
}
