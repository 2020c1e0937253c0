/*
 * olhar film, emotion and annotate end to end, as a user runs them: output,
 * exit codes and exact messages of every command and its error paths, and
 * the database's contents checked through olhar and through sqlite3.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <poll.h>
#include <pty.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "annotate/annotate.h"
#include "base/base.h"
#include "db/db.h"
#include "tests/harness.h"

/* Checks a run's status and its exact stderr. */
static void expect_failure(struct run_result *result, int status,
			   const char *stderr_text)
{
	if (result->status != status)
		fail_msg("status %d, not %d; stderr: %s", result->status, status,
			 result->err);
	assert_string_equal(result->err, stderr_text);
	assert_string_equal(result->out, "");
	run_result_free(result);
}

/* The output of a sqlite3 query on the fixture's database (caller frees). */
static char *sql(const struct scratch_project *fixture, const char *query)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"%s\"", fixture->db, query), 0);
	return out;
}

static void expect_sql(const struct scratch_project *fixture, const char *query,
		       const char *expected)
{
	char *out = sql(fixture, query);
	assert_string_equal(out, expected);
	free(out);
}

/* A scratch folder with an initialised database and its films. */
static int setup(void **state)
{
	scratch_project_setup(state);
	struct scratch_project *fixture = *state;
	char *id = olhar_output(fixture->db, "film", "add", "The Incredibles",
				"--year", "2004", "--studio", "Pixar", "--style",
				"cartoon-human", NULL);
	assert_string_equal(id, "1\n");
	free(id);
	id = olhar_output(fixture->db, "film", "add", "Ice Age", "--year", "2002",
			  "--studio", "Blue Sky", "--style", "cartoon-nonhuman",
			  "--fps", "25", NULL);
	assert_string_equal(id, "2\n");
	free(id);
	return 0;
}

/* Adds the anger scene of The Incredibles; returns the printed id. */
static char *add_anger(const struct scratch_project *fixture)
{
	return olhar_output(fixture->db, "annotate", "add", "--film", "The Incredibles",
			"--start", "00:29:23", "--end", "00:29:25", "--emotion",
			"Raiva", "--annotator", "ana", "--role", "listening",
			"brows.inner=down", "eyes.magnitude=none", NULL);
}

/* ---- help ---- */

static void test_every_command_has_help(void **state)
{
	struct scratch_project *fixture = *state;
	static const char *const commands[][2] = {
		{ "film", "add" },	       { "film", "list" },
		{ "film", "edit" },	       { "film", "rm" },
		{ "film", "history" },     { "annotator", "list" },
		{ "annotator", "rename" },
		{ "emotion", "list" },     { "emotion", "add" },
		{ "emotion", "alias" },    { "annotate", "add" },
		{ "annotate", "edit" },    { "annotate", "rm" },
		{ "annotate", "restore" }, { "annotate", "history" },
		{ "annotate", "show" },    { "annotate", "list" },
		{ "annotate", "import" },  { "annotate", "export" },
		{ "annotate", "form" },
	};
	for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
		struct run_result result;
		assert_int_equal(run_olhar_on(&result, fixture->db, NULL, commands[i][0],
				       commands[i][1], "--help", NULL), 0);
		char usage[64];
		snprintf(usage, sizeof usage, "usage: olhar %s %s", commands[i][0],
			 commands[i][1]);
		assert_int_equal(strncmp(result.out, usage, strlen(usage)), 0);
		assert_string_equal(result.err, "");
		run_result_free(&result);
	}
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "help", "annotate", NULL), 0);
	assert_non_null(strstr(result.out, "  olhar annotate form [--film F] "
					   "[--annotator A] [--sides] [--openface FILE.csv]\n"));
	run_result_free(&result);
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "imprt", NULL), 2);
	assert_string_equal(result.err, "olhar: unknown command 'annotate imprt'; "
					"did you mean 'import'? (see 'olhar help')\n");
	run_result_free(&result);
}

/* ---- films ---- */

static void test_films(void **state)
{
	struct scratch_project *fixture = *state;
	char *out = olhar_output(fixture->db, "film", "list", NULL);
	assert_string_equal(out,
			    "ID  TITLE            YEAR  STUDIO    STYLE             FPS  MEDIA\n"
			    "2   Ice Age          2002  Blue Sky  cartoon-nonhuman  25   -\n"
			    "1   The Incredibles  2004  Pixar     cartoon-human     24   -\n");
	free(out);
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "film", "add", "Ice Age", NULL);
	expect_failure(&result, 1, "olhar: film 'Ice Age' already exists (id 2); "
				   "see 'olhar film list'\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "add", "Up", "--style", "cartoon-humam",
	      NULL);
	expect_failure(&result, 1, "olhar: --style: unknown film style "
				   "'cartoon-humam'; did you mean 'cartoon-human'? "
				   "(allowed: cartoon-human realistic-human "
				   "cartoon-nonhuman anime other)\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "add", "Up", "--year", "soon", NULL);
	expect_failure(&result, 2, "olhar: --year: 'soon' is not a whole number\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "add", "Up", "--fps", "0", NULL);
	expect_failure(&result, 1, "olhar: --fps: 0 is out of range; allowed: more "
				   "than 0 and at most 1000\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "add", NULL);
	expect_failure(&result, 2, "olhar: missing argument (usage: olhar film add "
				   "TITLE [--year Y] [--studio S] [--style S] "
				   "[--fps F] [--media PATH])\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "add", "  ", NULL);
	expect_failure(&result, 1, "olhar: TITLE: a film needs a title in UTF-8 "
				   "text\n");
	out = olhar_output(fixture->db, "film", "add", " Up ", NULL);
	assert_string_equal(out, "3\n");
	free(out);
	expect_sql(fixture, "SELECT title, style, fps FROM film WHERE id = 3",
		   "Up|other|24.0\n");
	/* --media: a path made absolute by name, a URL as written, and what
	 * is no path refused. */
	out = olhar_output(fixture->db, "film", "add", "Cars", "--media",
		       "films/../media/./cars 2006.mp4", NULL);
	free(out);
	out = olhar_output(fixture->db, "film", "add", "Coco", "--media",
		       "https://example.org/coco.mp4", NULL);
	free(out);
	char *folder = NULL;
	assert_int_equal(shell(&folder, "pwd -P"), 0);
	folder[strcspn(folder, "\n")] = '\0';
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "Cars|%s/media/cars 2006.mp4\n"
			       "Coco|https://example.org/coco.mp4\n", folder);
	expect_sql(fixture, "SELECT title, media FROM film WHERE media IS NOT NULL "
			    "ORDER BY id", wanted.data);
	out = olhar_output(fixture->db, "film", "list", NULL);
	assert_non_null(strstr(out, "  https://example.org/coco.mp4\n"));
	free(out);
	run_olhar_on(&result, fixture->db, NULL, "film", "add", "Soul", "--media", " ", NULL);
	expect_failure(&result, 1, "olhar: --media: '' is not a file path or URL "
				   "(allowed: UTF-8 text without control characters, "
				   "such as /films/ice-age.mp4)\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "add", "Soul", "--media", "a\tb.mp4",
	      NULL);
	expect_failure(&result, 1, "olhar: --media: 'a\\tb.mp4' is not a file path "
				   "or URL (allowed: UTF-8 text without control "
				   "characters, such as /films/ice-age.mp4)\n");
	expect_sql(fixture, "SELECT count(*) FROM film WHERE title = 'Soul'", "0\n");
	strbuf_free(&wanted);
	free(folder);
}

/* Titles are unique in any case and without accents: a duplicate is
 * refused naming the film it matches, and --film finds the one film. */
static void test_titles_cannot_split(void **state)
{
	struct scratch_project *fixture = *state;
	olhar_ok(fixture->db, "film", "add", "Up", "--year", "2009", NULL);
	static const char *const twins[] = { "up", "UP", "Úp", " up " };
	for (size_t i = 0; i < sizeof twins / sizeof twins[0]; i++) {
		struct run_result result;
		run_olhar_on(&result, fixture->db, NULL, "film", "add", twins[i], NULL);
		char *trimmed = text_trimmed(twins[i], strlen(twins[i]));
		struct strbuf wanted = {0};
		strbuf_printf(&wanted, "olhar: film '%s' is already in the database "
			      "as 'Up' (id 3): titles match in any case and "
			      "without accents; see 'olhar film list'\n", trimmed);
		expect_failure(&result, 1, wanted.data);
		strbuf_free(&wanted);
		free(trimmed);
	}
	expect_sql(fixture, "SELECT count(*) FROM film", "3\n");
	olhar_ok(fixture->db, "annotate", "add", "--film", "uP", "--start", "0:01",
		      "--end", "0:02", "--emotion", "joy", "--character", "Carl",
		      NULL);
	olhar_ok(fixture->db, "annotate", "add", "--film", "ÚP", "--start", "0:01",
		      "--end", "0:02", "--emotion", "joy", "--character", "carl",
		      NULL);
	/* One film, one character (as first written), one scene. */
	expect_sql(fixture, "SELECT DISTINCT f.title, c.name, s.id FROM observation "
			    "o JOIN scene s ON s.id = o.scene_id JOIN film f ON "
			    "f.id = s.film_id JOIN character c ON c.id = "
			    "s.character_id",
		   "Up|Carl|1\n");
}

/* film edit changes title, year, studio, style and fps, keeping each
 * version; film rm refuses a film observations are of. */
static void test_film_edit_rm_and_history(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "film", "edit", "ice age",
			       "--title", "Ice Age (2002)", "--studio", "", "--year",
			       "", "--style", "other", "--fps", "23,976", NULL),
			 0);
	assert_string_equal(result.out, "");
	assert_string_equal(result.err, "olhar: film 2 ('Ice Age') changed (see "
					"'olhar film history 2')\n");
	run_result_free(&result);
	expect_sql(fixture, "SELECT title, year IS NULL, studio IS NULL, style, fps "
			    "FROM film WHERE id = 2",
		   "Ice Age (2002)|1|1|other|23.976\n");
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "film", "edit", "2",
			       "--title", "ICE AGE (2002)", NULL), 0);
	run_result_free(&result);
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "film", "edit", "2",
			       "--title", "ICE AGE (2002)", NULL), 0);
	assert_string_equal(result.err, "olhar: film 2 ('ICE AGE (2002)') "
					"unchanged\n");
	run_result_free(&result);
	run_olhar_on(&result, fixture->db, NULL, "film", "edit", "2", "--title",
	      "the incredibles", NULL);
	expect_failure(&result, 1, "olhar: film 'the incredibles' is already in the "
				   "database as 'The Incredibles' (id 1): titles "
				   "match in any case and without accents; see "
				   "'olhar film list'\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "edit", "2", "--style", "cartoon",
	      NULL);
	expect_failure(&result, 1, "olhar: --style: unknown film style 'cartoon'; "
				   "did you mean 'cartoon-human'? (allowed: "
				   "cartoon-human realistic-human cartoon-nonhuman "
				   "anime other)\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "edit", "2", NULL);
	expect_failure(&result, 2, "olhar: nothing to change: give --title, --year, "
				   "--studio, --style, --fps or --media (usage: "
				   "olhar film edit FILM [--title T] [--year Y] "
				   "[--studio S] [--style S] [--fps F] [--media "
				   "PATH])\n");
	/* The new title is checked as film add checks TITLE, after the
	 * other options. */
	run_olhar_on(&result, fixture->db, NULL, "film", "edit", "2", "--title",
		     "  ", NULL);
	expect_failure(&result, 1, "olhar: --title: a film needs a title in UTF-8 "
				   "text\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "edit", "2", "--title",
		     "Ice\tAge", NULL);
	expect_failure(&result, 1, "olhar: --title: 'Ice\\tAge' contains a control "
				   "character; a title is one line of text\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "edit", "2", "--title", "",
		     "--fps", "0", NULL);
	expect_failure(&result, 1, "olhar: --fps: 0 is out of range; allowed: more "
				   "than 0 and at most 1000\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "add", "Ice\tAge", "--fps",
		     "0", NULL);
	expect_failure(&result, 1, "olhar: --fps: 0 is out of range; allowed: more "
				   "than 0 and at most 1000\n");
	run_olhar_on(&result, fixture->db, NULL, "film", "edit", "Ice Ag", "--year", "2002",
	      NULL);
	expect_failure(&result, 1, "olhar: unknown film 'Ice Ag'; did you mean "
				   "'ICE AGE (2002)'? (add it with 'olhar film "
				   "add', or see 'olhar film list')\n");
	char *history = olhar_output(fixture->db, "film", "history", "ice age (2002)", NULL);
	assert_int_equal(strncmp(history, "film 2\nfirst:\n  title: Ice Age\n"
					  "  year: 2002\n  studio: Blue Sky\n"
					  "  style: cartoon-nonhuman\n  fps: 25\n"
					  "  media: (unknown)\n",
				 118), 0);
	assert_non_null(strstr(history, " update\n  title: Ice Age -> Ice Age "
					"(2002)\n  year: 2002 -> (unknown)\n  studio: "
					"Blue Sky -> (unknown)\n  style: "
					"cartoon-nonhuman -> other\n  fps: 25 -> "
					"23.976\n"));
	assert_non_null(strstr(history, " update\n  title: Ice Age (2002) -> ICE "
					"AGE (2002)\nnow: in use\n"));
	free(history);
	/* rm: refused while an observation, even a deleted one, is of it. */
	free(add_anger(fixture));
	olhar_ok(fixture->db, "annotate", "rm", "1", NULL);
	run_olhar_on(&result, fixture->db, NULL, "film", "rm", "the incredibles", NULL);
	expect_failure(&result, 1, "olhar: film 'The Incredibles' (id 1) has 1 "
				   "observation (1 of them deleted, which 'olhar "
				   "annotate restore' can bring back); it is "
				   "removed only when none is of it: give them "
				   "another film with 'olhar annotate edit ID "
				   "film=TITLE' (see 'olhar annotate list --film "
				   "...')\n");
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "film", "rm", "2", NULL), 0);
	assert_string_equal(result.err, "olhar: film 2 ('ICE AGE (2002)') removed "
					"(its history: 'olhar film history 2')\n");
	run_result_free(&result);
	char *list = olhar_output(fixture->db, "film", "list", NULL);
	assert_null(strstr(list, "ICE AGE"));
	free(list);
	/* Its title is free again; the removed film keeps its history. */
	char *id = olhar_output(fixture->db, "film", "add", "Ice Age (2002)", NULL);
	assert_string_equal(id, "3\n");
	free(id);
	history = olhar_output(fixture->db, "film", "history", "2", NULL);
	assert_non_null(strstr(history, " delete\nnow: removed\n"));
	free(history);
	run_olhar_on(&result, fixture->db, NULL, "film", "rm", "2", NULL);
	expect_failure(&result, 1, "olhar: film 2, 'ICE AGE (2002)', was removed "
				   "(see 'olhar film history 2')\n");
	expect_sql(fixture, "SELECT film_id, change FROM film_history ORDER BY id",
		   "2|update\n2|update\n2|delete\n");
	olhar_ok(fixture->db, "db", "check", NULL);
}

/* film list in its three formats. */
static void test_film_list_formats(void **state)
{
	struct scratch_project *fixture = *state;
	olhar_ok(fixture->db, "film", "add", "Up, \"the\" film", NULL);
	char *out = olhar_output(fixture->db, "film", "list", "--format", "csv", NULL);
	assert_string_equal(out, "id,title,year,studio,style,fps,media\n"
				 "2,Ice Age,2002,Blue Sky,cartoon-nonhuman,25,\n"
				 "1,The Incredibles,2004,Pixar,cartoon-human,24,\n"
				 "3,\"Up, \"\"the\"\" film\",,,other,24,\n");
	free(out);
	out = olhar_output(fixture->db, "film", "list", "--format", "json", NULL);
	assert_non_null(strstr(out, "\"title\":\t\"Up, \\\"the\\\" film\",\n"
				    "\t\t\"year\":\tnull,\n\t\t\"studio\":\tnull,"));
	assert_non_null(strstr(out, "\"id\":\t2,\n\t\t\"title\":\t\"Ice Age\",\n"
				    "\t\t\"year\":\t2002,"));
	free(out);
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "film", "list", "--format", "jsn", NULL);
	expect_failure(&result, 2, "olhar: --format: unknown format 'jsn'; allowed: "
				   "table, csv, json; did you mean 'json'?\n");
}

/* Annotators fold like every name: "carla" is Carla; rename renames, and
 * merges only with --merge, saying how many observations moved. */
static void test_annotators(void **state)
{
	struct scratch_project *fixture = *state;
	free(add_anger(fixture));  /* by ana */
	static const char *const names[] = { "Carla", "carla", "CÁRLA", "Rui" };
	for (size_t i = 0; i < 4; i++) {
		char start[16];
		snprintf(start, sizeof start, "0:%02zu", i);
		olhar_ok(fixture->db, "annotate", "add", "--film", "Ice Age",
			      "--start", start, "--end", "1:00", "--emotion", "joy",
			      "--annotator", names[i], NULL);
	}
	expect_sql(fixture, "SELECT group_concat(name, ',') FROM (SELECT name FROM "
			    "annotator ORDER BY id)",
		   "ana,Carla,Rui\n");
	char *list = olhar_output(fixture->db, "annotate", "list", "--annotator", "carla",
			      "--format", "csv", NULL);
	assert_int_equal((int)(strstr(list, "\n5,") ? 1 : 0), 0);
	int rows = 0;
	for (const char *p = list; *p; p++)
		rows += *p == '\n';
	assert_int_equal(rows, 4);
	free(list);
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "annotate", "list", "--annotator", "Karla",
	      NULL);
	expect_failure(&result, 1, "olhar: --annotator: unknown annotator 'Karla'; "
				   "did you mean 'Carla'? (see 'olhar annotator "
				   "list')\n");
	list = olhar_output(fixture->db, "annotator", "list", NULL);
	assert_string_equal(list, "ID  NAME   OBSERVATIONS  DELETED  SCENES  FILMS\n"
				  "1   ana    1             0        1       1\n"
				  "2   Carla  3             0        3       1\n"
				  "3   Rui    1             0        1       1\n");
	free(list);
	/* A new spelling of the same name is a rename. */
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotator", "rename", "ana",
			       "Ana", NULL), 0);
	assert_string_equal(result.err, "olhar: annotator 'ana' renamed 'Ana' (id "
					"1)\n");
	run_result_free(&result);
	/* Another annotator's name is a merge, only with --merge. */
	run_olhar_on(&result, fixture->db, NULL, "annotator", "rename", "rui", "carla", NULL);
	expect_failure(&result, 1, "olhar: annotator 'Carla' already exists (id 2, "
				   "3 observations): names match in any case and "
				   "without accents; add --merge to move the 1 "
				   "observation of 'Rui' to it\n");
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotator", "rename", "rui",
			       "carla", "--merge", NULL), 0);
	assert_string_equal(result.err, "olhar: merged annotator 'rui' into 'Carla' "
					"(id 2): 1 observation moved, each kept in "
					"its history\n");
	run_result_free(&result);
	list = olhar_output(fixture->db, "annotator", "list", "--format", "csv", NULL);
	assert_string_equal(list, "id,name,observations,deleted,scenes,films\n"
				  "1,Ana,1,0,1,1\n2,Carla,4,0,4,1\n");
	free(list);
	char *history = olhar_output(fixture->db, "annotate", "history", "5", NULL);
	assert_non_null(strstr(history, " update\n  annotator: Rui -> Carla\n"));
	free(history);
	expect_sql(fixture, "SELECT annotator_id, change, name FROM "
			    "annotator_history ORDER BY id",
		   "1|rename|ana\n3|merge|Rui\n");
	run_olhar_on(&result, fixture->db, NULL, "annotator", "rename", "bia", "Bia", NULL);
	expect_failure(&result, 1, "olhar: unknown annotator 'bia' (see 'olhar "
				   "annotator list')\n");
	run_olhar_on(&result, fixture->db, NULL, "annotator", "rename", "Ana", "", NULL);
	expect_failure(&result, 1, "olhar: an annotator's name must not be empty (to "
				   "give observations without one a name, use "
				   "'olhar annotate edit ID annotator=NAME')\n");
	run_olhar_on(&result, fixture->db, NULL, "annotator", "rename", "Ana", NULL);
	expect_failure(&result, 2, "olhar: missing argument (usage: olhar annotator "
				   "rename OLD NEW [--merge])\n");
	olhar_ok(fixture->db, "db", "check", NULL);
}

/* ---- emotions ---- */

static void test_emotions(void **state)
{
	struct scratch_project *fixture = *state;
	char *out = olhar_output(fixture->db, "emotion", "list", NULL);
	assert_int_equal(strncmp(out, "NAME ", 5), 0);
	assert_non_null(strstr(out, "\nshame            attribution             "
				    "negative  Vergonha\n"));
	assert_non_null(strstr(out, "\nfears-confirmed  confirmation            "
				    "negative  Medos-confirmados\n"));
	free(out);
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "emotion", "add", "boredom", "--group",
	      "observed", NULL);
	expect_failure(&result, 2, "olhar: missing --valence V (usage: olhar "
				   "emotion add NAME --group G --valence V)\n");
	run_olhar_on(&result, fixture->db, NULL, "emotion", "add", "boredom", "--group",
	      "observed", "--valence", "negativ", NULL);
	expect_failure(&result, 1, "olhar: --valence: unknown valence 'negativ'; "
				   "did you mean 'negative'? (allowed: positive "
				   "negative neutral)\n");
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "emotion", "add",
				      "boredom", "--group", "observed", "--valence",
				      "negative", NULL), 0);
	assert_string_equal(result.err, "olhar: added the affective state 'boredom' "
					"(group 'observed', negative)\n");
	run_result_free(&result);
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "emotion", "alias",
				      "Tédio", "BOREDOM", NULL), 0);
	assert_string_equal(result.err, "olhar: 'Tédio' now names the affective state "
					"'boredom'\n");
	run_result_free(&result);
	run_olhar_on(&result, fixture->db, NULL, "emotion", "alias", "Tedio", "boredom", NULL);
	expect_failure(&result, 1, "olhar: 'Tedio' already names the emotion "
				   "'boredom'\n");
	run_olhar_on(&result, fixture->db, NULL, "emotion", "alias", "Enfado", "boredum", NULL);
	expect_failure(&result, 1, "olhar: unknown emotion 'boredum'; did you mean "
				   "'boredom'? (see 'olhar emotion list')\n");
	out = olhar_output(fixture->db, "emotion", "list", NULL);
	assert_non_null(strstr(out, "\nboredom          observed                "
				    "negative  Tédio\n"));
	free(out);
	/* The new alias works in observations, without its accent too. */
	out = olhar_output(fixture->db, "annotate", "add", "--film", "ice age", "--start",
		       "0:10", "--end", "0:12", "--emotion", "TEDIO", NULL);
	assert_string_equal(out, "1\n");
	free(out);
	expect_sql(fixture, "SELECT e.name FROM observation o JOIN emotion e ON "
			    "e.id = o.emotion_id",
		   "boredom\n");
}

/* ---- annotate add ---- */

static void test_add_prints_the_id_and_stores_the_values(void **state)
{
	struct scratch_project *fixture = *state;
	char *id = add_anger(fixture);
	assert_string_equal(id, "1\n");
	free(id);
	expect_sql(fixture,
		   "SELECT f.title, c.name, s.start_ms, s.end_ms, a.name, e.name, "
		   "o.role, o.intensity IS NULL, o.brows_inner_l, o.brows_inner_r, "
		   "o.brows_medial_l, o.eyes_magnitude, o.notes FROM observation o "
		   "JOIN scene s ON s.id = o.scene_id JOIN film f ON f.id = "
		   "s.film_id JOIN character c ON c.id = s.character_id JOIN "
		   "annotator a ON a.id = o.annotator_id JOIN emotion e ON e.id = "
		   "o.emotion_id",
		   "The Incredibles||1763000|1765000|ana|anger|listening|1|down|"
		   "down|center|none|\n");
	id = olhar_output(fixture->db, "annotate", "add", "--film", "Ice Age", "--start",
		      "00:13:05:12", "--end", "00:13:06", "--emotion", "arrogancia",
		      "--character", "Manny", "--intensity", "0.5",
		      "eyes.direction=up-left", "--notes", "ironic", NULL);
	assert_string_equal(id, "2\n");
	free(id);
	/* Frame 12 at Ice Age's 25 fps is 480 ms. */
	expect_sql(fixture, "SELECT s.start_ms, o.intensity, o.eyes_direction, "
			    "o.notes FROM observation o JOIN scene s ON s.id = "
			    "o.scene_id WHERE o.id = 2",
		   "785480|0.5|up-left|ironic\n");
}

static void test_portuguese_names_and_accents(void **state)
{
	struct scratch_project *fixture = *state;
	static const char *const names[][2] = {
		{ "Vergonha", "shame" },
		{ "Medos-confirmados", "fears-confirmed" },
		{ "arrogancia", "arrogance" },
		{ "Arrogância", "arrogance" },
		{ "GOSTAR DE", "liking" },
	};
	for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
		char start[16];
		snprintf(start, sizeof start, "0:%02zu", i);
		char *id = olhar_output(fixture->db, "annotate", "add", "--film", "Ice Age",
				    "--start", start, "--end", "1:00", "--emotion",
				    names[i][0], NULL);
		id[strcspn(id, "\n")] = '\0';
		char *show = olhar_output(fixture->db, "annotate", "show", id, NULL);
		char line[64];
		snprintf(line, sizeof line, "\nemotion: %s\n", names[i][1]);
		if (strstr(show, line) == NULL)
			fail_msg("%s: %s", names[i][0], show);
		free(show);
		free(id);
	}
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--film", "Ice Age",
	      "--start", "0:10", "--end", "0:12", "--emotion", "shamme", NULL);
	expect_failure(&result, 1, "olhar: emotion: unknown emotion 'shamme'; did "
				   "you mean 'shame'? (see 'olhar emotion list')\n");
	expect_sql(fixture, "SELECT count(*) FROM observation", "5\n");
}

static void test_add_refuses_bad_input(void **state)
{
	struct scratch_project *fixture = *state;
	static const char *const timecodes[][3] = {
		{ "00:04:", "00:05:00",
		  "olhar: start: timecode '00:04:' is incomplete: the seconds are "
		  "missing (allowed: HH:MM:SS, HH:MM:SS.mmm, MM:SS, MM:SS.mmm or "
		  "HH:MM:SS:FF)\n" },
		{ "1:2:3:4:5", "00:05:00",
		  "olhar: start: timecode '1:2:3:4:5' has 5 fields (allowed: "
		  "HH:MM:SS, HH:MM:SS.mmm, MM:SS, MM:SS.mmm or HH:MM:SS:FF)\n" },
		{ "-00:00:01", "00:05:00",
		  "olhar: start: timecode '-00:00:01' is negative (allowed: "
		  "HH:MM:SS, HH:MM:SS.mmm, MM:SS, MM:SS.mmm or HH:MM:SS:FF)\n" },
		{ "00:05:00", "00:04:00",
		  "olhar: end: 00:04:00.000 is before the start 00:05:00.000 "
		  "(allowed: an end at or after the start)\n" },
		{ "00:05:00:24", "00:06:00",
		  "olhar: start: timecode '00:05:00:24': frame 24 is out of range "
		  "at 24 fps (allowed: 0 to 23)\n" },
	};
	for (size_t i = 0; i < sizeof timecodes / sizeof timecodes[0]; i++) {
		struct run_result result;
		run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--film",
		      "The Incredibles", "--start", timecodes[i][0], "--end",
		      timecodes[i][1], "--emotion", "anger", NULL);
		expect_failure(&result, 1, timecodes[i][2]);
	}
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--film", "Ice Ag",
	      "--start", "1:00", "--end", "1:01", "--emotion", "anger", NULL);
	expect_failure(&result, 1, "olhar: film: unknown film 'Ice Ag'; did you "
				   "mean 'Ice Age'? (add it with 'olhar film add', "
				   "or see 'olhar film list')\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--film", "Ice Age",
	      "--start", "1:00", "--end", "1:01", "--emotion", "anger",
	      "eyes.direction=upleft", NULL);
	expect_failure(&result, 1, "olhar: eyes.direction: unknown value 'upleft'; "
				   "did you mean 'up-left'? (allowed: default, "
				   "left, up-left, up, up-right, right, down-right, "
				   "down, down-left, partner)\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--film", "Ice Age",
	      "--start", "1:00", "--end", "1:01", "--emotion", "anger",
	      "eyes.directoin=up", NULL);
	expect_failure(&result, 1, "olhar: unknown key 'eyes.directoin' in "
				   "'eyes.directoin=up'; did you mean "
				   "'eyes.direction'?\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--film", "Ice Age",
	      "--start", "1:00", "--emotion", "anger", NULL);
	expect_failure(&result, 2, "olhar: missing --end TC (usage: olhar annotate "
				   "add [KEY=VALUE ...] --film F --start TC --end TC "
				   "--emotion E [--character C] [--annotator A] "
				   "[--role R] [--intensity X] [--notes TEXT] "
				   "[--create-film] [--from-openface FILE.csv])\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--film", "Ice Age",
	      "--start", "1:00", "--end", "0:30", "--emotion", "shamme", "--role",
	      "talkin", "--intensity", "2", NULL);
	expect_failure(&result, 1,
		       "olhar: emotion: unknown emotion 'shamme'; did you mean "
		       "'shame'? (see 'olhar emotion list')\n"
		       "olhar: role: unknown role 'talkin'; did you mean "
		       "'talking'? (allowed: unknown, talking, listening, "
		       "silent)\n"
		       "olhar: intensity: 2 is out of [0, 1]\n"
		       "olhar: end: 00:00:30.000 is before the start "
		       "00:01:00.000 (allowed: an end at or after the start)\n"
		       "olhar: 4 problems; nothing was saved\n");
	/* A misspelt key is one problem among the others, not the end of
	 * the checking; so is a word that is no assignment, in an edit too. */
	run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--film", "Ice Age",
		     "--start", "1:00", "--end", "1:02", "--emotion", "shamme",
		     "eyes.directon=up", "brows.inner=upp", NULL);
	expect_failure(&result, 1,
		       "olhar: unknown key 'eyes.directon' in 'eyes.directon=up'; "
		       "did you mean 'eyes.direction'?\n"
		       "olhar: emotion: unknown emotion 'shamme'; did you mean "
		       "'shame'? (see 'olhar emotion list')\n"
		       "olhar: brows.inner.l: unknown value 'upp'; did you mean "
		       "'up'? (allowed: center, up, down) (given for both sides)\n"
		       "olhar: 3 problems; nothing was saved\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "add", "--flim", "Ice Age", NULL);
	assert_int_equal(result.status, 2);
	assert_int_equal(strncmp(result.err, "olhar: unknown option '--flim'; did "
					     "you mean '--film'?",
				 53), 0);
	run_result_free(&result);
	expect_sql(fixture, "SELECT count(*) FROM observation", "0\n");
	expect_sql(fixture, "SELECT count(*) FROM scene", "0\n");
}

static void test_create_film(void **state)
{
	struct scratch_project *fixture = *state;
	char *id = olhar_output(fixture->db, "annotate", "add", "--film",
			    "Ice Age: The Meltdown", "--start", "01:17:27", "--end",
			    "01:27:34", "--emotion", "Vergonha", "--create-film",
			    NULL);
	assert_string_equal(id, "1\n");
	free(id);
	expect_sql(fixture, "SELECT title, fps, style FROM film WHERE id = 3",
		   "Ice Age: The Meltdown|24.0|other\n");
}

static void test_sql_looking_text_is_stored_verbatim(void **state)
{
	struct scratch_project *fixture = *state;
	const char *notes = "'); DROP TABLE observation;--";
	char *id = olhar_output(fixture->db, "annotate", "add", "--film", "Ice Age",
			    "--start", "1:00", "--end", "1:01", "--emotion", "anger",
			    "--character", "Robert'); DROP TABLE film;--",
			    "--notes", notes, NULL);
	free(id);
	char *show = olhar_output(fixture->db, "annotate", "show", "1", NULL);
	assert_non_null(strstr(show, "\nnotes: '); DROP TABLE observation;--\n"));
	assert_non_null(strstr(show, "\ncharacter: Robert'); DROP TABLE film;--\n"));
	free(show);
	expect_sql(fixture, "SELECT notes FROM observation",
		   "'); DROP TABLE observation;--\n");
	expect_sql(fixture, "SELECT count(*) FROM film", "2\n");
	char *list = olhar_output(fixture->db, "annotate", "list", "--format", "csv", NULL);
	assert_non_null(strstr(list, ",'); DROP TABLE observation;--,"));
	free(list);
	char *check = olhar_output(fixture->db, "db", "check", NULL);
	free(check);
}

/* ---- show, list ---- */

static void test_show(void **state)
{
	struct scratch_project *fixture = *state;
	free(add_anger(fixture));
	char *show = olhar_output(fixture->db, "annotate", "show", "1", NULL);
	char *uuid = sql(fixture, "SELECT uuid FROM observation");
	uuid[strlen(uuid) - 1] = '\0';
	char *times = sql(fixture, "SELECT created_at FROM observation");
	times[strlen(times) - 1] = '\0';
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "id: 1\nuuid: %s\nfilm: The Incredibles\n"
		      "character: (not given)\n"
		      "start: 00:29:23.000 (frame 42312 at 24 fps)\n"
		      "end: 00:29:25.000 (frame 42360 at 24 fps)\n"
		      "annotator: ana\nemotion: anger\nrole: listening\n"
		      "intensity: (not given)\n"
		      "brows.inner.l: down\nbrows.inner.r: down\n"
		      "brows.medial.l: center\nbrows.medial.r: center\n"
		      "brows.outer.l: center\nbrows.outer.r: center\n"
		      "lids.upper.l: default\nlids.upper.r: default\n"
		      "lids.lower.l: default\nlids.lower.r: default\n"
		      "blink.rate: default\neyes.moisture: default\n"
		      "eyes.pupil: default\neyes.magnitude: none\n"
		      "eyes.direction: default\neyes.frequency: default\n"
		      "head.pitch: default\nhead.yaw: default\nhead.roll: default\n"
		      "notes: (not given)\ncreated: %s\nupdated: %s\ndeleted: no\n",
		      uuid, times, times);
	assert_string_equal(show, expected.data);
	strbuf_free(&expected);
	free(uuid);
	free(times);
	free(show);
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "annotate", "show", "99", NULL);
	expect_failure(&result, 1, "olhar: no observation with id 99 (see 'olhar "
				   "annotate list')\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "show", "first", NULL);
	expect_failure(&result, 2, "olhar: ID: 'first' is not a whole number\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "show", NULL);
	expect_failure(&result, 2, "olhar: missing argument (usage: olhar annotate "
				   "show ID)\n");
}

static void test_list_filters_and_formats(void **state)
{
	struct scratch_project *fixture = *state;
	free(add_anger(fixture));
	olhar_ok(fixture->db, "annotate", "add", "--film", "Ice Age", "--start",
		      "00:13:05", "--end", "00:13:06", "--emotion", "Arrogância",
		      "--character", "Manny", "--annotator", "rui",
		      "eyes.direction=up", "head.pitch=down", "--intensity", "0.25",
		      NULL);
	olhar_ok(fixture->db, "annotate", "add", "--film", "Ice Age", "--start",
		      "00:01:35", "--end", "00:01:40", "--emotion", "Surpresa",
		      "--character", "Scrat", "lids.upper=raised", NULL);
	char *out = olhar_output(fixture->db, "annotate", "list", NULL);
	assert_string_equal(
		out,
		"ID  FILM             START         END           CHARACTER  "
		"ANNOTATOR  EMOTION    OBSERVED\n"
		"3   Ice Age          00:01:35.000  00:01:40.000  Scrat      -      "
		"    surprise   lids.upper.l=raised lids.upper.r=raised\n"
		"2   Ice Age          00:13:05.000  00:13:06.000  Manny      rui    "
		"    arrogance  intensity=0.25 eyes.direction=up head.pitch=down\n"
		"1   The Incredibles  00:29:23.000  00:29:25.000  -          ana    "
		"    anger      role=listening brows.inner.l=down brows.inner.r=down "
		"eyes.magnitude=none\n");
	free(out);
	out = olhar_output(fixture->db, "annotate", "list", "--film", "ice age",
		       "--emotion", "Surpresa", "--format", "csv", NULL);
	assert_int_equal(strncmp(out, "id,uuid,film,", 13), 0);
	assert_non_null(strstr(out, "\n3,"));
	assert_null(strstr(out, "\n2,"));
	free(out);
	out = olhar_output(fixture->db, "annotate", "list", "--annotator", "rui",
		       "--format", "json", NULL);
	assert_int_equal(strncmp(out, "[\n{\"id\":2,", 10), 0);
	assert_non_null(strstr(out, "\"intensity\":0.25,"));
	assert_null(strstr(out, "\"id\":1,"));
	free(out);
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "annotate", "list", "--film", "Ice Ag", NULL);
	expect_failure(&result, 1, "olhar: --film: unknown film 'Ice Ag'; did you "
				   "mean 'Ice Age'? (add it with 'olhar film add', "
				   "or see 'olhar film list')\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "list", "--emotion", "shamme",
	      NULL);
	expect_failure(&result, 1, "olhar: --emotion: unknown emotion 'shamme'; did "
				   "you mean 'shame'? (see 'olhar emotion list')\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "list", "--format", "xml", NULL);
	expect_failure(&result, 2, "olhar: --format: unknown format 'xml'; allowed: "
				   "table, csv, json\n");
}

/* ---- edit, rm, restore, history ---- */

static void test_edit_keeps_history(void **state)
{
	struct scratch_project *fixture = *state;
	free(add_anger(fixture));
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "edit", "1",
			       "emotion=Vergonha", "eyes.direction=down",
			       "brows.inner.l=", "notes=looked away", NULL),
			 0);
	assert_string_equal(result.out, "");
	assert_string_equal(result.err, "olhar: observation 1 changed (see 'olhar "
					"annotate history 1')\n");
	run_result_free(&result);
	expect_sql(fixture, "SELECT e.name, o.eyes_direction, o.brows_inner_l, "
			    "o.brows_inner_r, o.notes FROM observation o JOIN "
			    "emotion e ON e.id = o.emotion_id",
		   "shame|down|center|down|looked away\n");
	expect_sql(fixture, "SELECT change, e.name, h.eyes_direction FROM "
			    "observation_history h JOIN emotion e ON e.id = "
			    "h.emotion_id",
		   "update|anger|default\n");
	/* The same values again change nothing and add no history. */
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "edit", "1",
			       "emotion=shame", NULL), 0);
	assert_string_equal(result.err, "olhar: observation 1 unchanged\n");
	run_result_free(&result);
	expect_sql(fixture, "SELECT count(*) FROM observation_history", "1\n");
	/* So do names that find the rows it refers to: the annotator in
	 * another case, the emotion by an alias, the film by its folded
	 * title; the time of its last change stays. */
	char *updated_at = NULL;
	assert_int_equal(shell(&updated_at, "sqlite3 '%s' 'SELECT updated_at FROM "
					    "observation'", fixture->db), 0);
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "edit", "1",
				      "annotator=ANA", "emotion=Vergonha",
				      "film=the incredibles", NULL), 0);
	assert_string_equal(result.err, "olhar: observation 1 unchanged\n");
	run_result_free(&result);
	expect_sql(fixture, "SELECT count(*) FROM observation_history", "1\n");
	expect_sql(fixture, "SELECT updated_at FROM observation", updated_at);
	free(updated_at);
	/* A scene change: another film and times. */
	olhar_ok(fixture->db, "annotate", "edit", "1", "film=Ice Age",
		      "start=00:13:05:05", "end=00:13:07", NULL);
	expect_sql(fixture, "SELECT f.title, s.start_ms, s.end_ms FROM observation "
			    "o JOIN scene s ON s.id = o.scene_id JOIN film f ON "
			    "f.id = s.film_id",
		   "Ice Age|785200|787000\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "edit", "1", "end=00:13:00",
	      NULL);
	expect_failure(&result, 1, "olhar: end: 00:13:00.000 is before the start "
				   "00:13:05.200 (allowed: an end at or after the "
				   "start)\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "edit", "1", "emotoin=anger",
	      NULL);
	expect_failure(&result, 1, "olhar: unknown key 'emotoin' in "
				   "'emotoin=anger'; did you mean 'emotion'?\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "edit", "7", "emotion=anger",
	      NULL);
	expect_failure(&result, 1, "olhar: no observation with id 7 (see 'olhar "
				   "annotate list')\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "edit", "1", NULL);
	expect_failure(&result, 2, "olhar: missing argument (usage: olhar annotate "
				   "edit ID KEY=VALUE ...)\n");
	char *history = olhar_output(fixture->db, "annotate", "history", "1", NULL);
	assert_non_null(strstr(history, " created\n  film: The Incredibles\n"
					"  start: 00:29:23.000\n"
					"  end: 00:29:25.000\n  annotator: ana\n"
					"  emotion: anger\n  role: listening\n"
					"  brows.inner.l: down\n"
					"  brows.inner.r: down\n"
					"  eyes.magnitude: none\n"));
	assert_non_null(strstr(history, " update\n  emotion: anger -> shame\n"
					"  brows.inner.l: down -> center\n"
					"  eyes.direction: default -> down\n"
					"  notes: (empty) -> looked away\n"));
	assert_non_null(strstr(history, " update\n  film: The Incredibles -> Ice "
					"Age\n  start: 00:29:23.000 -> "
					"00:13:05.200\n  end: 00:29:25.000 -> "
					"00:13:07.000\n"));
	assert_non_null(strstr(history, "\nnow: live\n"));
	free(history);
}

static void test_rm_and_restore(void **state)
{
	struct scratch_project *fixture = *state;
	free(add_anger(fixture));
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "rm", "1", NULL),
			 0);
	assert_string_equal(result.err, "olhar: observation 1 deleted (bring it "
					"back with 'olhar annotate restore 1')\n");
	run_result_free(&result);
	char *list = olhar_output(fixture->db, "annotate", "list", NULL);
	assert_null(strstr(list, "\n1 "));
	free(list);
	list = olhar_output(fixture->db, "annotate", "list", "--include-deleted", NULL);
	assert_non_null(strstr(list, "\n1 (deleted)  The Incredibles"));
	free(list);
	char *export = olhar_output(fixture->db, "annotate", "export", NULL);
	assert_null(strstr(export, "\n1,"));
	free(export);
	run_olhar_on(&result, fixture->db, NULL, "annotate", "rm", "1", NULL);
	expect_failure(&result, 1, "olhar: observation 1 is already deleted\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "edit", "1", "emotion=fear", NULL);
	expect_failure(&result, 1, "olhar: observation 1 is deleted; restore it "
				   "first with 'olhar annotate restore 1'\n");
	char *show = olhar_output(fixture->db, "annotate", "show", "1", NULL);
	assert_non_null(strstr(show, "\ndeleted: yes\n"));
	free(show);
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "restore", "1",
			       NULL), 0);
	assert_string_equal(result.err, "olhar: observation 1 restored\n");
	run_result_free(&result);
	run_olhar_on(&result, fixture->db, NULL, "annotate", "restore", "1", NULL);
	expect_failure(&result, 1, "olhar: observation 1 is not deleted; nothing to "
				   "restore\n");
	list = olhar_output(fixture->db, "annotate", "list", NULL);
	assert_non_null(strstr(list, "\n1   The Incredibles"));
	free(list);
	expect_sql(fixture, "SELECT change, deleted FROM observation_history ORDER "
			    "BY id",
		   "delete|0\nrestore|1\n");
	char *history = olhar_output(fixture->db, "annotate", "history", "1", NULL);
	assert_non_null(strstr(history, " delete\n"));
	assert_non_null(strstr(history, " restore\nnow: live\n"));
	free(history);
	olhar_ok(fixture->db, "db", "check", NULL);
}

/* ---- import and export ---- */

static void test_import_reports_every_bad_row(void **state)
{
	struct scratch_project *fixture = *state;
	char *file = path_join(fixture->dir, "in.csv");
	file_write(file, "film,start,end,emotion,notes\r\n"
			 "Ice Age,00:01:35,00:01:40,Surpresa,\"a, b\"\r\n"
			 "Ice Age,00:04:,00:04:10,Aborrecimento,\"two\r\nlines\"\r\n"
			 "Ice Age,00:05:00,00:05:10,shamme,\r\n");
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "annotate", "import", file, NULL);
	struct strbuf expected = {0};
	strbuf_printf(&expected,
		      "%s:3: start: timecode '00:04:' is incomplete: the seconds are "
		      "missing (allowed: HH:MM:SS, HH:MM:SS.mmm, MM:SS, MM:SS.mmm or "
		      "HH:MM:SS:FF)\n"
		      "%s:5: emotion: unknown emotion 'shamme'; did you mean "
		      "'shame'? (see 'olhar emotion list')\n"
		      "olhar: %s: 2 of 3 rows are invalid; nothing was imported "
		      "(fix them, or import the others with --skip-invalid)\n",
		      file, file, file);
	expect_failure(&result, 1, expected.data);
	expect_sql(fixture, "SELECT count(*) FROM observation", "0\n");
	assert_int_equal(run_olhar_on(&result, fixture->db, NULL, "annotate", "import", file,
			       "--skip-invalid", NULL), 0);
	strbuf_reset(&expected);
	strbuf_printf(&expected, "imported 1 observation from %s; skipped 2 "
		      "invalid rows\n", file);
	assert_string_equal(result.out, expected.data);
	assert_non_null(strstr(result.err, ":5: emotion: unknown emotion"));
	run_result_free(&result);
	expect_sql(fixture, "SELECT notes FROM observation", "a, b\n");
	strbuf_free(&expected);
	run_olhar_on(&result, fixture->db, NULL, "annotate", "import", "missing.csv", NULL);
	expect_failure(&result, 3, "olhar: missing.csv: cannot open: No such file "
				   "or directory\n");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "import", file, "--format", "jsno",
	      NULL);
	expect_failure(&result, 2, "olhar: --format: unknown format 'jsno'; did you "
				   "mean 'json'? (allowed: csv, json, eaf)\n");
	free(file);
}

static void test_import_from_stdin_and_json(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, fixture->db,
			       "film,start,end,emotion\nIce Age,1:00,1:05,Raiva\n",
			       "annotate", "import", "-", NULL), 0);
	assert_string_equal(result.out, "imported 1 observation from -\n");
	run_result_free(&result);
	assert_int_equal(run_olhar_on(&result, fixture->db,
			       "[{\"film\": \"Ice Age\", \"start\": \"2:00\", "
			       "\"end\": \"2:05\", \"emotion\": \"Medo\"}]",
			       "annotate", "import", "-", "--format", "json", NULL),
			 0);
	run_result_free(&result);
	run_olhar_on(&result, fixture->db, "[\n{\"film\": \"Ice Age\", \"emotoin\": \"x\"}\n]",
	      "annotate", "import", "-", "--format", "json", NULL);
	struct strbuf wanted = {0};
	strbuf_append(&wanted, "stdin:2: unknown column 'emotoin'; did you mean "
		      "'emotion'?\nolhar: stdin: 1 of 1 rows are invalid; nothing "
		      "was imported (fix them, or import the others with "
		      "--skip-invalid); the columns are those of 'olhar annotate "
		      "export': ");
	annotate_columns_allowed(&wanted);
	strbuf_append(&wanted, "\n");
	expect_failure(&result, 1, wanted.data);
	strbuf_free(&wanted);
	expect_sql(fixture, "SELECT group_concat(name) FROM (SELECT e.name FROM "
			    "observation o JOIN emotion e ON e.id = o.emotion_id "
			    "ORDER BY o.id)",
		   "anger,fear\n");
}

/* Removes the columns a database numbers afresh from a CSV export without
 * line breaks in its fields: id (the first) and scene_id (the fourth from
 * the end; the film's year, studio and style, after it, hold no comma
 * here). */
static char *without_ids(const char *csv)
{
	struct strbuf out = {0};
	for (const char *line = csv; *line;) {
		const char *end = strchr(line, '\n');
		const char *comma = strchr(line, ',');
		const char *cut = end;
		for (int field = 0; field < 4; field++)
			while (cut > comma && *--cut != ',')
				;
		const char *after = cut + 1;
		while (*after != ',')
			after++;
		strbuf_append_bytes(&out, comma + 1, (size_t)(cut - comma - 1));
		strbuf_append_bytes(&out, after, (size_t)(end - after + 1));
		line = end + 1;
	}
	return strbuf_take(&out);
}

/* Adds the fixture's films, and the Meltdown, as the fixture has them. */
static void add_the_films(const struct scratch_project *copy)
{
	olhar_ok(copy->db, "film", "add", "The Incredibles", "--year", "2004",
		 "--studio", "Pixar", "--style", "cartoon-human", NULL);
	olhar_ok(copy->db, "film", "add", "Ice Age", "--year", "2002", "--studio",
		 "Blue Sky", "--style", "cartoon-nonhuman", "--fps", "25", NULL);
	olhar_ok(copy->db, "film", "add", "Ice Age: The Meltdown", NULL);
}

static void test_export_import_export_round_trip(void **state)
{
	struct scratch_project *fixture = *state;
	char *example = source_path("examples/observations.csv");
	olhar_ok(fixture->db, "film", "add", "Ice Age: The Meltdown", NULL);
	char *out = olhar_output(fixture->db, "annotate", "import", example, NULL);
	struct strbuf expected = {0};
	strbuf_printf(&expected, "imported 8 observations from %s\n", example);
	assert_string_equal(out, expected.data);
	strbuf_free(&expected);
	free(out);
	free(example);
	olhar_ok(fixture->db, "annotate", "edit", "3", "notes=edited, \"quoted\"",
		      NULL);
	static const char *const formats[] = { "csv", "json" };
	for (int f = 0; f < 2; f++) {
		char *file = path_join(fixture->dir, f ? "all.json" : "all.csv");
		out = olhar_output(fixture->db, "annotate", "export", "-o", file, NULL);
		assert_string_equal(out, "");
		free(out);
		char *first = file_read(file);
		char *stdout_copy = olhar_output(fixture->db, "annotate", "export",
					     "--format", formats[f], NULL);
		assert_string_equal(stdout_copy, first);
		free(stdout_copy);
		struct scratch_project copy = { fixture->dir, NULL };
		copy.db = path_join(fixture->dir, f ? "copy-json.db" : "copy-csv.db");
		olhar_ok(copy.db, "db", "init", NULL);
		add_the_films(&copy);
		olhar_ok(copy.db, "annotate", "import", file, NULL);
		char *second = olhar_output(copy.db, "annotate", "export", "--format",
					formats[f], NULL);
		assert_string_equal(second, first);
		free(second);
		/* The uuids are kept: importing again is refused. */
		struct run_result result;
		run_olhar_on(&result, copy.db, NULL, "annotate", "import", file, NULL);
		assert_int_equal(result.status, 1);
		assert_non_null(strstr(result.err, ": uuid: an observation with uuid "));
		run_result_free(&result);
		free(copy.db);
		free(first);
		free(file);
	}
	/* A deleted observation is left out; the others renumber. */
	olhar_ok(fixture->db, "annotate", "rm", "2", NULL);
	char *before = olhar_output(fixture->db, "annotate", "export", NULL);
	struct scratch_project copy = { fixture->dir, path_join(fixture->dir, "copy.db") };
	olhar_ok(copy.db, "db", "init", NULL);
	add_the_films(&copy);
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, copy.db, before, "annotate", "import", "-",
			       NULL), 0);
	assert_string_equal(result.out, "imported 7 observations from -\n");
	run_result_free(&result);
	char *after = olhar_output(copy.db, "annotate", "export", NULL);
	assert_null(strstr(before, "\n2,"));
	assert_non_null(strstr(before, "\n8,"));
	assert_non_null(strstr(after, "\n2,"));
	assert_null(strstr(after, "\n8,"));
	char *a = without_ids(before), *b = without_ids(after);
	assert_string_equal(b, a);
	free(a);
	free(b);
	free(before);
	free(after);
	free(copy.db);
}

static void test_export_errors(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	run_olhar_on(&result, fixture->db, NULL, "annotate", "export", "-o",
	      "/nonexistent/dir/out.csv", NULL);
	expect_failure(&result, 3, "olhar: /nonexistent/dir/out.csv: cannot write: "
				   "the folder '/nonexistent/dir' does not exist "
				   "(create it first, e.g. mkdir -p "
				   "'/nonexistent/dir')\n");
	char *file = path_join(fixture->dir, "plain");
	file_write(file, "not a folder\n");
	char *inside = path_join(file, "out.csv");
	run_olhar_on(&result, fixture->db, NULL, "annotate", "export", "-o", inside, NULL);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "olhar: %s: cannot write: '%s' is a file, not a "
		      "folder\n", inside, file);
	expect_failure(&result, 3, wanted.data);
	strbuf_free(&wanted);
	free(inside);
	free(file);
	run_olhar_on(&result, fixture->db, NULL, "annotate", "export", "extra", NULL);
	expect_failure(&result, 2, "olhar: unexpected argument 'extra' (usage: "
				   "olhar annotate export [--format csv|json|eaf] "
				   "[--film F] "
				   "[-o FILE] [--tiers all|set])\n");
	char *out = olhar_output(fixture->db, "annotate", "export", "--format", "json", NULL);
	assert_string_equal(out, "[]\n");
	free(out);
	out = olhar_output(fixture->db, "annotate", "export", NULL);
	assert_int_equal(strncmp(out, "id,uuid,film,character,start,end,", 33), 0);
	assert_int_equal(strchr(out, '\n') - out + 1, (long)strlen(out));
	free(out);
}

/* Runs olhar --db DB annotate import FILE on a pseudo-terminal and
 * returns all it wrote there (caller frees) and its exit status. */
static char *import_on_a_terminal(const struct scratch_project *fixture,
				  const char *file, int *status)
{
	int terminal;
	pid_t child = forkpty(&terminal, NULL, NULL, NULL);
	assert_true(child >= 0);
	if (child == 0) {
		unsetenv("OLHAR_DB");
		setenv("NO_COLOR", "1", 1);
		const char *argv[] = { olhar_binary(), "--db", fixture->db,
				       "annotate", "import", file, NULL };
		execv(argv[0], (char *const *)argv);
		_exit(127);
	}
	struct strbuf seen = {0};
	char chunk[4096];
	struct pollfd poller = { terminal, POLLIN, 0 };
	/* The timeout only guards against a hung test. */
	while (poll(&poller, 1, 60000) > 0) {
		ssize_t got = read(terminal, chunk, sizeof chunk);
		if (got <= 0)
			break;
		strbuf_append_bytes(&seen, chunk, (size_t)got);
	}
	close(terminal);
	int wait_status = 0;
	assert_int_equal(waitpid(child, &wait_status, 0), child);
	*status = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128;
	return strbuf_take(&seen);
}

static void test_import_progress_shows_on_a_terminal_only(void **state)
{
	struct scratch_project *fixture = *state;
	char *file = path_join(fixture->dir, "many.csv");
	struct strbuf rows = {0};
	strbuf_append(&rows, "film,start,end,emotion,annotator\n");
	for (int i = 0; i < 25000; i++)
		strbuf_printf(&rows, "Ice Age,%d:%02d:%02d,%d:%02d:%02d,anger,a%d\n",
			      i / 3600, i / 60 % 60, i % 60, i / 3600, i / 60 % 60,
			      i % 60, i % 5);
	file_write(file, rows.data);
	strbuf_free(&rows);
	int status = -1;
	char *seen = import_on_a_terminal(fixture, file, &status);
	assert_int_equal(status, 0);
	assert_non_null(strstr(seen, "\rolhar: 10000 rows read..."));
	assert_non_null(strstr(seen, "\rolhar: 20000 rows read..."));
	assert_non_null(strstr(seen, "imported 25000 observations from "));
	free(seen);
	/* Piped, there is no progress. */
	struct scratch_project second = { fixture->dir, path_join(fixture->dir, "b.db") };
	olhar_ok(second.db, "db", "init", NULL);
	olhar_ok(second.db, "film", "add", "Ice Age", NULL);
	struct run_result result;
	assert_int_equal(run_olhar_on(&result, second.db, NULL, "annotate", "import", file,
			       NULL), 0);
	assert_string_equal(result.err, "");
	run_result_free(&result);
	free(second.db);
	free(file);
	expect_sql(fixture, "SELECT count(*) FROM observation", "25000\n");
}

static void test_a_missing_database(void **state)
{
	struct scratch_project *fixture = *state;
	struct scratch_project missing = { fixture->dir, path_join(fixture->dir, "none.db") };
	struct run_result result;
	run_olhar_on(&result, missing.db, NULL, "annotate", "list", NULL);
	struct strbuf expected = {0};
	strbuf_printf(&expected, "olhar: %s: no such database; create it with "
		      "'olhar --db %s db init'\n", missing.db, missing.db);
	expect_failure(&result, 3, expected.data);
	strbuf_free(&expected);
	run_olhar_on(&result, missing.db, NULL, "film", "add", "Up", NULL);
	assert_int_equal(result.status, 3);
	run_result_free(&result);
	assert_false(file_exists(missing.db));
	free(missing.db);
}

/* annotate add's help names every value of every key's vocabulary, as
 * the schema holds it (db/vocabulary.c). */
static void test_help_names_every_value(void **state)
{
	(void)state;
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "annotate", "add", "--help", NULL), 0);
	for (int k = 0; k < DB_KEY_COUNT; k++) {
		const struct db_key_info *key = db_key_info((enum db_key)k);
		for (int v = 0; v < key->value_count; v++) {
			char word[64];
			snprintf(word, sizeof word, " %s", key->values[v]);
			if (strstr(result.out, word) == NULL)
				fail_msg("annotate add --help does not name %s's value '%s'",
					 key->name, key->values[v]);
		}
	}
	run_result_free(&result);
}

/* History shows the annotator as typed the first time, not renamed
 * since; a rename shows as a change at the next version. */
static void test_history_keeps_the_annotator_as_typed(void **state)
{
	struct scratch_project *fixture = *state;
	olhar_ok(fixture->db, "annotate", "add", "--film", "Ice Age", "--start", "0:01",
		 "--end", "0:02", "--emotion", "joy", "--annotator", "zé", NULL);
	olhar_ok(fixture->db, "annotate", "add", "--film", "Ice Age", "--start", "0:03",
		 "--end", "0:04", "--emotion", "joy", "--annotator", "ZE", NULL);
	olhar_ok(fixture->db, "annotator", "rename", "ze", "José", NULL);
	olhar_ok(fixture->db, "annotate", "edit", "2", "notes=revisto", NULL);
	char *history = olhar_output(fixture->db, "annotate", "history", "1", NULL);
	assert_non_null(strstr(history, " created\n  film: Ice Age\n  start: "
					"00:00:01.000\n  end: 00:00:02.000\n  annotator: "
					"zé\n  emotion: joy\nnow: live\n"));
	free(history);
	history = olhar_output(fixture->db, "annotate", "history", "2", NULL);
	assert_non_null(strstr(history, "  annotator: zé\n  emotion: joy\n"));
	assert_non_null(strstr(history, " update\n  annotator: zé -> José\n  notes: "
					"(empty) -> revisto\nnow: live\n"));
	free(history);
	char *list = olhar_output(fixture->db, "annotate", "list", NULL);
	assert_non_null(strstr(list, "José"));
	free(list);
}

int main(void)
{
#define TEST(name) cmocka_unit_test_setup_teardown(name, setup, scratch_project_teardown)
	const struct CMUnitTest tests[] = {
		TEST(test_every_command_has_help),
		TEST(test_help_names_every_value),
		TEST(test_films),
		TEST(test_titles_cannot_split),
		TEST(test_film_edit_rm_and_history),
		TEST(test_film_list_formats),
		TEST(test_annotators),
		TEST(test_emotions),
		TEST(test_add_prints_the_id_and_stores_the_values),
		TEST(test_portuguese_names_and_accents),
		TEST(test_add_refuses_bad_input),
		TEST(test_create_film),
		TEST(test_sql_looking_text_is_stored_verbatim),
		TEST(test_show),
		TEST(test_list_filters_and_formats),
		TEST(test_edit_keeps_history),
		TEST(test_rm_and_restore),
		TEST(test_import_reports_every_bad_row),
		TEST(test_import_from_stdin_and_json),
		TEST(test_export_import_export_round_trip),
		TEST(test_export_errors),
		TEST(test_import_progress_shows_on_a_terminal_only),
		TEST(test_a_missing_database),
		TEST(test_history_keeps_the_annotator_as_typed),
	};
#undef TEST
	return cmocka_run_group_tests_name("annotate_cli", tests, NULL, NULL);
}
