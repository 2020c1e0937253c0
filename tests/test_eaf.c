/*
 * ELAN documents end to end: `annotate export --format eaf` writes sound
 * EAF 3.0 (tests/eaf_check.h) in the documented layout, every film of the
 * demo's database re-imports identically, a hand-made document in the
 * documented naming imports, a bad one is refused whole with
 * FILE:LINE: tier T, annotation A: messages, and hostile XML is refused
 * quickly.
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
#include "tests/eaf_check.h"
#include "tests/harness.h"

/* The CPU time past which a refusal of hostile XML has run away (most
 * take milliseconds; a 64 MiB attribute, about a second). */
#define REFUSAL_SECONDS RUNAWAY_CPU_SECONDS

/* Makes a database at dir/name with the films of the demo (examples/
 * demo.sh), and imports its observations when observations is true. */
static char *database(const char *dir, const char *name, bool observations)
{
	char *db = path_join(dir, name);
	olhar_ok(db, "db", "init", NULL);
	const char *films[] = { "The Incredibles", "Final Fantasy: The Spirits Within",
				"Ice Age", "Ice Age: The Meltdown" };
	for (int i = 0; i < 4; i++)
		olhar_ok(db, "film", "add", films[i], NULL);
	if (observations) {
		char *csv = source_path("examples/observations.csv");
		olhar_ok(db, "annotate", "import", csv, NULL);
		free(csv);
	}
	return db;
}

/* The CSV export of db without its id and scene_id columns (each
 * database numbers its scenes in the order it made them), lines sorted
 * (caller frees). scene_id is the fourth column from the end; the film's
 * year, studio and style after it hold no comma here. */
static char *rows_of(const char *db)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "'%s' --db '%s' annotate export | cut -d, -f2- "
				     "| sed -E 's/,[0-9]+(,[^,]*,[^,]*,[^,]*)$/\\1/' "
				     "| LC_ALL=C sort",
			       olhar_binary(), db),
			 0);
	return out;
}

/* Counts the occurrences of needle in text. */
static size_t occurrences(const char *text, const char *needle)
{
	size_t count = 0;
	for (const char *at = text; (at = strstr(at, needle)) != NULL; at++)
		count++;
	return count;
}

/* Asserts that the document at path passes the structural check. */
static void assert_sound(const char *path)
{
	char *text = file_read(path);
	assert_non_null(text);
	char *fault = eaf_check(text);
	if (fault)
		fail_msg("%s: %s", path, fault);
	free(text);
}

/* Every film of the demo's database: a sound document that imports into
 * another database as exactly the same observations, uuids included. */
static void test_demo_export_reimports_identically(void **state)
{
	const char *dir = *state;
	char *demo = database(dir, "demo.db", true);
	char *copy = database(dir, "copy.db", false);
	const char *films[] = { "The Incredibles", "Final Fantasy: The Spirits Within",
				"Ice Age", "Ice Age: The Meltdown" };
	for (int i = 0; i < 4; i++) {
		char name[32];
		snprintf(name, sizeof name, "film%d.eaf", i);
		char *path = path_join(dir, name);
		olhar_ok(demo, "annotate", "export", "--film",
			      films[i], "-o", path, NULL);
		assert_sound(path);
		char *out = olhar_output(copy, "annotate", "import", path,
				     "--film", films[i], NULL);
		assert_non_null(strstr(out, "imported "));
		free(out);
		free(path);
	}
	char *before = rows_of(demo), *after = rows_of(copy);
	assert_true(occurrences(before, "\n") > 8);
	assert_string_equal(after, before);
	free(before);
	free(after);
	free(demo);
	free(copy);
}

/* The layout: a tier per character x field x annotator with PARTICIPANT
 * and ANNOTATOR, an overlapping observation on a lane of its own, the
 * vocabularies, the media file, text kept exactly. */
static void test_export_layout(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "layout.db");
	char *media_dir = path_join(dir, "media");
	char *out_dir = path_join(dir, "out");
	assert_int_equal(shell(NULL, "mkdir -p '%s' '%s'", media_dir, out_dir), 0);
	char *media = path_join(media_dir, "ice age.mp4");
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Ice Age", "--media", media,
		      NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age",
		      "--character", "Manny", "--annotator", "ana", "--start", "1:00",
		      "--end", "1:05", "--emotion", "joy", "eyes.direction=up",
		      "--notes", "a & b <c>\nsecond line", NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age",
		      "--character", "Manny", "--annotator", "ana", "--start", "1:03",
		      "--end", "1:08", "--emotion", "anger", "--intensity", "0.5",
		      NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age",
		      "--character", "Manny", "--annotator", "rui", "--start", "1:00",
		      "--end", "1:05", "--emotion", "joy", NULL);
	char *path = path_join(out_dir, "ice.eaf");
	olhar_ok(db, "annotate", "export", "-o", path, NULL);
	assert_sound(path);
	char *text = file_read(path);
	/* Two annotators, and ana's overlapping observation on lane 2: three
	 * sets of 23 tiers. */
	assert_int_equal(occurrences(text, "<TIER "), 3 * 23);
	assert_non_null(strstr(text, "<TIER ANNOTATOR=\"ana\" LINGUISTIC_TYPE_REF="
				     "\"emotion\" PARTICIPANT=\"Manny\" TIER_ID="
				     "\"emotion@Manny@ana\">"));
	assert_non_null(strstr(text, "TIER_ID=\"emotion@Manny@ana#2\">"));
	assert_non_null(strstr(text, "TIER_ID=\"eyes.direction@Manny@rui\">"));
	assert_non_null(strstr(text, "TIER_ID=\"brows.inner.l@Manny@ana\">"));
	/* rui gave no intensity or notes: those tiers are empty. */
	assert_non_null(strstr(text, "TIER_ID=\"notes@Manny@rui\"/>"));
	/* An observation's annotations share its two time slots. */
	assert_int_equal(occurrences(text, "<TIME_SLOT "), 2 * 3);
	/* A vocabulary per key, one for the roles, one for the states. */
	assert_int_equal(occurrences(text, "<CONTROLLED_VOCABULARY "), 19 + 2);
	assert_non_null(strstr(text, "<CV_ENTRY_ML CVE_ID=\"cve-eyes.direction-up\">"));
	assert_non_null(strstr(text, "CVE_REF=\"cve-eyes.direction-up\""));
	/* The notes, escaped. */
	assert_non_null(strstr(text, "<ANNOTATION_VALUE>a &amp; b &lt;c&gt;\nsecond "
				     "line</ANNOTATION_VALUE>"));
	/* The media file, absolute and relative to the document. */
	struct strbuf url = {0};
	strbuf_printf(&url, "MEDIA_URL=\"file://%s/ice%%20age.mp4\" MIME_TYPE="
			    "\"video/mp4\" RELATIVE_MEDIA_URL=\"../media/ice%%20age.mp4\"",
		      media_dir);
	assert_non_null(strstr(text, url.data));
	/* The schema's element order at the top. */
	const char *order[] = { "<HEADER", "<TIME_ORDER", "<TIER", "<LINGUISTIC_TYPE",
				"<LANGUAGE", "<CONSTRAINT", "<CONTROLLED_VOCABULARY" };
	for (int i = 1; i < 7; i++)
		assert_true(strstr(text, order[i - 1]) < strstr(text, order[i]));
	/* It re-imports as the same three observations. */
	char *copy = path_join(dir, "copy.db");
	olhar_ok(copy, "db", "init", NULL);
	olhar_ok(copy, "film", "add", "Ice Age", NULL);
	char *out = olhar_output(copy, "annotate", "import", path, "--film",
			     "ice age", NULL);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "imported 3 observations from %s\n", path);
	assert_string_equal(out, wanted.data);
	char *before = rows_of(db), *after = rows_of(copy);
	assert_string_equal(after, before);
	free(before);
	free(after);
	free(out);
	/* --tiers set: only the tiers something is set on, and the same
	 * observations back. */
	olhar_ok(db, "annotate", "export", "-o", path, "--tiers", "set", NULL);
	assert_sound(path);
	free(text);
	text = file_read(path);
	assert_int_equal(occurrences(text, "<TIER "), 6);
	const char *tiers[] = { "emotion@Manny@ana\"", "eyes.direction@Manny@ana\"",
				"notes@Manny@ana\"", "emotion@Manny@ana#2\"",
				"intensity@Manny@ana#2\"", "emotion@Manny@rui\"" };
	for (int i = 0; i < 6; i++) {
		strbuf_reset(&wanted);
		strbuf_printf(&wanted, "TIER_ID=\"%s", tiers[i]);
		assert_non_null(strstr(text, wanted.data));
	}
	char *sparse = path_join(dir, "sparse.db");
	olhar_ok(sparse, "db", "init", NULL);
	olhar_ok(sparse, "film", "add", "Ice Age", NULL);
	free(olhar_output(sparse, "annotate", "import", path, "--film", "Ice Age",
			  NULL));
	before = rows_of(db);
	after = rows_of(sparse);
	assert_string_equal(after, before);
	free(before);
	free(after);
	free(sparse);
	struct run_result refused;
	assert_int_equal(run_olhar(&refused, NULL, "--db", db, "annotate", "export",
				   "--format", "csv", "--tiers", "set", NULL),
			 2);
	assert_string_equal(refused.err, "olhar: --tiers is for ELAN documents "
					 "(--format eaf); CSV and JSON have every "
					 "column\n");
	run_result_free(&refused);
	assert_int_equal(run_olhar(&refused, NULL, "--db", db, "annotate", "export",
				   "-o", path, "--tiers", "some", NULL),
			 2);
	assert_non_null(strstr(refused.err, "--tiers"));
	run_result_free(&refused);
	strbuf_free(&wanted);
	strbuf_free(&url);
	free(text);
	free(path);
	free(copy);
	free(media);
	free(media_dir);
	free(out_dir);
	free(db);
}

/* film edit --media changes the film's media file, keeps the one before
 * in the film's history, and the ELAN export names the new one; --media ''
 * makes it unknown, and the export then has no MEDIA_DESCRIPTOR. */
static void test_film_edit_media(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "media.db");
	char *first = path_join(dir, "up.mp4"), *second = path_join(dir, "up.mov");
	char *path = path_join(dir, "up.eaf");
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Up", "--media", first, NULL);
	olhar_ok(db, "annotate", "add", "--film", "Up", "--start",
		      "0:01", "--end", "0:02", "--emotion", "joy", NULL);
	char *err = NULL;
	free(olhar_output_and_errors(db, &err, "film", "edit", "up", "--media", second, NULL));
	assert_string_equal(err, "olhar: film 1 ('Up') changed (see 'olhar film "
				 "history 1')\n");
	free(err);
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT media FROM film; SELECT "
				     "film_id, change, title, media FROM film_history "
				     "ORDER BY id\"",
			       db),
			 0);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "%s\n1|update|Up|%s\n", second, first);
	assert_string_equal(out, wanted.data);
	free(out);
	out = olhar_output(db, "film", "history", "Up", NULL);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "  fps: 24\n  media: %s\n", first);
	assert_non_null(strstr(out, wanted.data));
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, " update\n  media: %s -> %s\nnow: in use\n", first,
		      second);
	assert_non_null(strstr(out, wanted.data));
	free(out);
	olhar_ok(db, "annotate", "export", "-o", path, NULL);
	assert_sound(path);
	char *text = file_read(path);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "<MEDIA_DESCRIPTOR MEDIA_URL=\"file://%s\" "
		      "MIME_TYPE=\"video/quicktime\"", second);
	assert_non_null(strstr(text, wanted.data));
	free(text);
	/* --media '' makes it unknown; the same again changes nothing. */
	olhar_ok(db, "film", "edit", "Up", "--media", "", NULL);
	free(olhar_output_and_errors(db, &err, "film", "edit", "Up", "--media", "", NULL));
	assert_string_equal(err, "olhar: film 1 ('Up') unchanged\n");
	free(err);
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT media IS NULL FROM film; "
				     "SELECT change, media FROM film_history ORDER "
				     "BY id\"",
			       db),
			 0);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "1\nupdate|%s\nupdate|%s\n", first, second);
	assert_string_equal(out, wanted.data);
	free(out);
	out = olhar_output(db, "film", "list", "--format", "csv", NULL);
	assert_string_equal(out, "id,title,year,studio,style,fps,media\n"
				 "1,Up,,,other,24,\n");
	free(out);
	olhar_ok(db, "annotate", "export", "-o", path, NULL);
	assert_sound(path);
	text = file_read(path);
	assert_null(strstr(text, "<MEDIA_DESCRIPTOR"));
	free(text);
	strbuf_free(&wanted);
	free(path);
	free(second);
	free(first);
	free(db);
}

/* Makes dir/name with Coco and Inside Out, each with its media file and
 * one observation when observations is true. */
static char *two_films(const char *dir, const char *name, bool observations)
{
	char *db = path_join(dir, name);
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Coco", "--media", "/films/coco.mp4", NULL);
	olhar_ok(db, "film", "add", "Inside Out", "--media",
		 "/films/Inside Out.mp4", NULL);
	if (observations) {
		olhar_ok(db, "annotate", "add", "--film", "Coco", "--character",
			 "Miguel", "--start", "0:01", "--end", "0:02", "--emotion",
			 "joy", NULL);
		olhar_ok(db, "annotate", "add", "--film", "Inside Out", "--character",
			 "Joy", "--start", "0:01", "--end", "0:02", "--emotion",
			 "joy", NULL);
	}
	return db;
}

/* A document imported under the wrong film: its media file contradicts
 * the film's (refused; --force-media imports it, with a warning that none
 * of its characters is the film's); without --film the film whose media
 * file it names is taken. */
static void test_wrong_film(void **state)
{
	const char *dir = *state;
	char *db = two_films(dir, "films.db", true);
	char *path = path_join(dir, "coco.eaf");
	olhar_ok(db, "annotate", "export", "--film", "Coco", "--format", "eaf", "-o",
		 path, NULL);
	char *other = two_films(dir, "other.db", true);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", other, "annotate", "import",
				   path, "--film", "Inside Out", NULL),
			 1);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "olhar: %s: the document's media file is "
		      "'/films/coco.mp4' (MEDIA_URL 'file:///films/coco.mp4'), but "
		      "film 'Inside Out' has '/films/Inside Out.mp4'; is the document "
		      "another film's? (film 'Coco' has that media file) Name its film "
		      "with --film, or give --force-media to import it into this one "
		      "all the same\n", path);
	assert_string_equal(result.err, wanted.data);
	run_result_free(&result);
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' 'SELECT count(*) FROM observation'",
			       other),
			 0);
	assert_string_equal(out, "2\n");
	free(out);
	/* --force-media: imported, with the warning. */
	assert_int_equal(run_olhar(&result, NULL, "--db", other, "annotate", "import",
				   path, "--film", "Inside Out", "--force-media", NULL),
			 0);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "olhar: %s: warning: none of the document's "
		      "characters ('Miguel') is a character of film 'Inside Out', which "
		      "has 1; is the document another film's?\n", path);
	assert_string_equal(result.err, wanted.data);
	run_result_free(&result);
	/* Without --film: the film whose media file it names. */
	char *fresh = two_films(dir, "fresh.db", false);
	assert_int_equal(run_olhar(&result, NULL, "--db", fresh, "annotate", "import",
				   path, NULL),
			 0);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "olhar: %s: the document's media file "
		      "'/films/coco.mp4' is that of film 'Coco'; importing into it\n", path);
	assert_string_equal(result.err, wanted.data);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "imported 1 observation from %s\n", path);
	assert_string_equal(result.out, wanted.data);
	run_result_free(&result);
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT f.title, c.name FROM "
				     "observation o JOIN scene s ON s.id = o.scene_id "
				     "JOIN film f ON f.id = s.film_id JOIN character c "
				     "ON c.id = s.character_id\"", fresh),
			 0);
	assert_string_equal(out, "Coco|Miguel\n");
	free(out);
	/* A media file no film has: --film is needed. */
	olhar_ok(fresh, "film", "edit", "Coco", "--media", "/films/other.mp4", NULL);
	assert_int_equal(run_olhar(&result, NULL, "--db", fresh, "annotate", "import",
				   path, NULL),
			 2);
	assert_string_equal(result.err, "olhar: --film: no film has the document's "
					"media file '/films/coco.mp4' (film add --media, "
					"film edit --media); name its film with --film "
					"F\n");
	run_result_free(&result);
	/* --force-media is for ELAN documents. */
	char *csv = path_join(dir, "rows.csv");
	file_write(csv, "film,start,end,emotion\nCoco,0:01,0:02,joy\n");
	assert_int_equal(run_olhar(&result, NULL, "--db", fresh, "annotate", "import",
				   csv, "--force-media", NULL),
			 2);
	assert_string_equal(result.err, "olhar: --force-media is for ELAN documents, "
					"whose media file may not be their film's\n");
	run_result_free(&result);
	free(csv);
	free(fresh);
	strbuf_free(&wanted);
	free(other);
	free(path);
	free(db);
}

/* Text XML keeps only with references (a carriage return, quotes and
 * ampersands in attributes) comes back exactly; a control character XML cannot carry
 * fails the export naming the observation, and writes nothing; the date
 * is $SOURCE_DATE_EPOCH's when it is set. */
static void test_export_keeps_text_or_refuses_it(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "text.db");
	char *copy = path_join(dir, "text-copy.db");
	char *path = path_join(dir, "text.eaf");
	const char *databases[] = { db, copy };
	for (int i = 0; i < 2; i++) {
		olhar_ok(databases[i], "db", "init", NULL);
		olhar_ok(databases[i], "film", "add", "Up", NULL);
	}
	olhar_ok(db, "annotate", "add", "--film", "Up",
		      "--character", "Carl \"the old\" & <co>", "--start", "0:01", "--end",
		      "0:02", "--emotion", "joy", "--notes", "one\r\ntwo\rthree  ",
		      NULL);
	assert_int_equal(setenv("SOURCE_DATE_EPOCH", "1700000000", 1), 0);
	olhar_ok(db, "annotate", "export", "-o", path, NULL);
	assert_int_equal(unsetenv("SOURCE_DATE_EPOCH"), 0);
	assert_sound(path);
	char *text = file_read(path);
	assert_non_null(strstr(text, "DATE=\"2023-11-14T22:13:20+00:00\""));
	assert_non_null(strstr(text, "PARTICIPANT=\"Carl &quot;the old&quot; &amp; "
				     "&lt;co&gt;\""));
	assert_non_null(strstr(text, "one&#13;\ntwo&#13;three  </ANNOTATION_VALUE>"));
	free(text);
	olhar_ok(copy, "annotate", "import", path, "--film", "Up",
		      NULL);
	char *before = rows_of(db), *after = rows_of(copy);
	assert_string_equal(after, before);
	free(before);
	free(after);
	/* A control character: refused whole, the old file kept. */
	olhar_ok(db, "annotate", "add", "--film", "Up", "--start",
		      "0:03", "--end", "0:04", "--emotion", "joy", "--notes",
		      "bad\x01", NULL);
	char *kept = file_read(path);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "export",
				   "-o", path, NULL),
			 1);
	char *id = NULL;
	assert_int_equal(shell(&id, "sqlite3 '%s' \"SELECT uuid FROM observation "
				    "WHERE id = 2\"", db),
			 0);
	id[strcspn(id, "\n")] = '\0';
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "olhar: observation 2 (uuid %s): its notes 'bad\\x01' "
		      "holds a character that XML 1.0, and so an ELAN document, cannot "
		      "carry (a control character, or text that is not UTF-8); nothing "
		      "was written (change it with 'olhar annotate edit 2', or export "
		      "CSV or JSON, which keep every byte)\n", id);
	assert_string_equal(result.err, wanted.data);
	run_result_free(&result);
	char *now = file_read(path);
	assert_string_equal(now, kept);
	free(now);
	free(kept);
	free(id);
	strbuf_free(&wanted);
	free(path);
	free(copy);
	free(db);
}

/* Replaces the first from in text with to (a new string). */
static char *replaced(const char *text, const char *from, const char *to)
{
	const char *at = strstr(text, from);
	assert_non_null(at);
	struct strbuf out = {0};
	strbuf_append_bytes(&out, text, (size_t)(at - text));
	strbuf_append(&out, to);
	strbuf_append(&out, at + strlen(from));
	return strbuf_take(&out);
}

/* Asserts that the check finds a fault in text mentioning needle. */
static void assert_fault(const char *text, const char *needle)
{
	char *fault = eaf_check(text);
	if (fault == NULL || strstr(fault, needle) == NULL)
		fail_msg("wanted a fault with '%s', got %s", needle,
			 fault ? fault : "none");
	free(fault);
}

/* The structural check itself finds each kind of fault. */
static void test_check_finds_faults(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "check.db");
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Up", NULL);
	olhar_ok(db, "annotate", "add", "--film", "Up",
		      "--character", "Carl", "--start", "0:01", "--end", "0:02",
		      "--emotion", "joy", NULL);
	char *good = olhar_output(db, "annotate", "export", "--format",
			      "eaf", NULL);
	char *fault = eaf_check(good);
	assert_null(fault);
	char *bad = replaced(good, "TIME_SLOT_REF1=\"ts1\"", "TIME_SLOT_REF1=\"ts99\"");
	assert_fault(bad, "not in TIME_ORDER");
	free(bad);
	bad = replaced(good, "TIME_SLOT_ID=\"ts2\"", "TIME_SLOT_ID=\"ts1\"");
	assert_fault(bad, "repeats the id");
	free(bad);
	bad = replaced(good, "CVE_REF=\"cve-emotion-joy\"", "CVE_REF=\"cve-emotion-joyx\"");
	assert_fault(bad, "CVE_REF that is no entry");
	free(bad);
	bad = replaced(good, "<LANGUAGE ", "<HEADER/><LANGUAGE ");
	assert_fault(bad, "comes after");
	free(bad);
	bad = replaced(good, "LINGUISTIC_TYPE_REF=\"role\"", "LINGUISTIC_TYPE_REF=\"rol\"");
	assert_fault(bad, "names no LINGUISTIC_TYPE");
	free(bad);
	bad = replaced(good, "<CONTROLLED_VOCABULARY CV_ID=\"role\"",
		       "<CONTROLLED_VOCABULARY CV_ID=\"emotion\"");
	assert_fault(bad, "repeats the id");
	free(bad);
	free(good);
	free(db);
}

/* A document made by hand in ELAN, in the documented naming: tiers of any
 * case, a key without its side, a value given by its vocabulary entry, a
 * notes tier of references, time slots shared, a tier olhar leaves out. */
static const char hand_made[] =
	"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
	"<ANNOTATION_DOCUMENT AUTHOR=\"\" DATE=\"2025-01-01T00:00:00+00:00\" "
	"FORMAT=\"3.0\" VERSION=\"3.0\">\n"
	"<HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\"/>\n"
	"<TIME_ORDER>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts1\" TIME_VALUE=\"61000\"/>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts2\" TIME_VALUE=\"64500\"/>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts3\" TIME_VALUE=\"70000\"/>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts4\" TIME_VALUE=\"72000\"/>\n"
	"</TIME_ORDER>\n"
	"<TIER LINGUISTIC_TYPE_REF=\"default-lt\" PARTICIPANT=\"Manny\" "
	"TIER_ID=\"Emotion@Manny@ana\">\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a1\" "
	"TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts2\">"
	"<ANNOTATION_VALUE>Joy</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a2\" "
	"TIME_SLOT_REF1=\"ts3\" TIME_SLOT_REF2=\"ts4\">"
	"<ANNOTATION_VALUE>anger</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
	"</TIER>\n"
	"<TIER LINGUISTIC_TYPE_REF=\"default-lt\" TIER_ID=\"brows_inner@Manny@ana\">\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a3\" "
	"TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts2\">"
	"<ANNOTATION_VALUE>up</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
	"</TIER>\n"
	"<TIER LINGUISTIC_TYPE_REF=\"gaze\" TIER_ID=\"eyes.direction@Manny@ana\">\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a4\" CVE_REF=\"g-left\" "
	"TIME_SLOT_REF1=\"ts3\" TIME_SLOT_REF2=\"ts4\">"
	"<ANNOTATION_VALUE></ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
	"</TIER>\n"
	"<TIER LINGUISTIC_TYPE_REF=\"refs\" PARENT_REF=\"Emotion@Manny@ana\" "
	"TIER_ID=\"notes@Manny@ana\">\n"
	"<ANNOTATION><REF_ANNOTATION ANNOTATION_ID=\"a5\" ANNOTATION_REF=\"a2\">"
	"<ANNOTATION_VALUE>looks away &amp; frowns</ANNOTATION_VALUE>"
	"</REF_ANNOTATION></ANNOTATION>\n"
	"</TIER>\n"
	"<TIER LINGUISTIC_TYPE_REF=\"default-lt\" TIER_ID=\"Transcription\">\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a6\" "
	"TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts4\">"
	"<ANNOTATION_VALUE>Where are you going?</ANNOTATION_VALUE>"
	"</ALIGNABLE_ANNOTATION></ANNOTATION>\n"
	"</TIER>\n"
	"<LINGUISTIC_TYPE GRAPHIC_REFERENCES=\"false\" LINGUISTIC_TYPE_ID="
	"\"default-lt\" TIME_ALIGNABLE=\"true\"/>\n"
	"<LINGUISTIC_TYPE CONTROLLED_VOCABULARY_REF=\"gaze\" LINGUISTIC_TYPE_ID="
	"\"gaze\" TIME_ALIGNABLE=\"true\"/>\n"
	"<LINGUISTIC_TYPE CONSTRAINTS=\"Symbolic_Association\" LINGUISTIC_TYPE_ID="
	"\"refs\" TIME_ALIGNABLE=\"false\"/>\n"
	"<LANGUAGE LANG_DEF=\"http://cdb.iso.org/lg/CDB-00130975-001\" "
	"LANG_ID=\"und\" LANG_LABEL=\"undetermined (und)\"/>\n"
	"<CONSTRAINT DESCRIPTION=\"1-1 association with a parent annotation\" "
	"STEREOTYPE=\"Symbolic_Association\"/>\n"
	"<CONTROLLED_VOCABULARY CV_ID=\"gaze\">\n"
	"<CV_ENTRY_ML CVE_ID=\"g-left\"><CVE_VALUE LANG_REF=\"und\">left</CVE_VALUE>"
	"</CV_ENTRY_ML>\n"
	"<CV_ENTRY_ML CVE_ID=\"g-up\"><CVE_VALUE LANG_REF=\"und\">up</CVE_VALUE>"
	"</CV_ENTRY_ML>\n"
	"</CONTROLLED_VOCABULARY>\n"
	"</ANNOTATION_DOCUMENT>\n";

static void test_hand_made_document_imports(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "hand.db");
	char *path = path_join(dir, "hand.eaf");
	file_write(path, hand_made);
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Ice Age", NULL);
	char *err = NULL;
	char *out = olhar_output_and_errors(db, &err, "annotate", "import", path, "--film",
			     "Ice Age", NULL);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "imported 2 observations from %s\n", path);
	assert_string_equal(out, wanted.data);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "olhar: %s: left out 1 tier that names no olhar "
		      "field: 'Transcription'\n", path);
	assert_string_equal(err, wanted.data);
	free(out);
	free(err);
	out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT c.name, a.name, "
				     "s.start_ms, s.end_ms, e.name, o.brows_inner_l, "
				     "o.brows_inner_r, o.eyes_direction, o.notes FROM "
				     "observation o JOIN scene s ON s.id = o.scene_id "
				     "JOIN character c ON c.id = s.character_id JOIN "
				     "annotator a ON a.id = o.annotator_id JOIN emotion e "
				     "ON e.id = o.emotion_id ORDER BY s.start_ms\"",
			       db),
			 0);
	assert_string_equal(out, "Manny|ana|61000|64500|joy|up|up|default|\n"
				 "Manny|ana|70000|72000|anger|center|center|left|"
				 "looks away & frowns\n");
	free(out);
	/* An EAF 2.x vocabulary (CV_ENTRY) gives the value just as well; a
	 * misspelt tier is named with the field it is likely to be. */
	char *step = replaced(hand_made, "<CV_ENTRY_ML CVE_ID=\"g-left\"><CVE_VALUE "
				       "LANG_REF=\"und\">left</CVE_VALUE></CV_ENTRY_ML>",
			      "<CV_ENTRY CVE_ID=\"g-left\">left</CV_ENTRY>");
	char *older = replaced(step, "TIER_ID=\"Transcription\"",
			       "TIER_ID=\"eyes.diretion@Manny@ana\"");
	file_write(path, older);
	char *other = path_join(dir, "other.db");
	olhar_ok(other, "db", "init", NULL);
	olhar_ok(other, "film", "add", "Ice Age", NULL);
	out = olhar_output_and_errors(other, &err, "annotate", "import", path, "--film",
		       "Ice Age", NULL);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "olhar: %s: left out 1 tier that names no olhar "
		      "field: 'eyes.diretion@Manny@ana' (did you mean "
		      "'eyes.direction'?)\n", path);
	assert_string_equal(err, wanted.data);
	free(out);
	free(err);
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT eyes_direction FROM "
				     "observation ORDER BY id\"", other),
			 0);
	assert_string_equal(out, "default\nleft\n");
	free(out);
	/* Times in another unit are refused. */
	char *frames = replaced(hand_made, "TIME_UNITS=\"milliseconds\"",
				"TIME_UNITS=\"NTSC-frames\"");
	file_write(path, frames);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", other, "annotate", "import",
				   path, "--film", "Ice Age", NULL),
			 1);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "olhar: %s:3: TIME_UNITS is 'NTSC-frames'; olhar reads "
		      "documents timed in milliseconds (ELAN's own unit)\n", path);
	assert_string_equal(result.err, wanted.data);
	run_result_free(&result);
	free(frames);
	free(other);
	free(older);
	free(step);
	strbuf_free(&wanted);
	free(path);
	free(db);
}

/* A bad document: every problem as FILE:LINE: tier T, annotation A:
 * message, and nothing imported. */
static void test_bad_document_is_refused_whole(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "bad.db");
	char *path = path_join(dir, "bad.eaf");
	char *step = replaced(hand_made, "<ANNOTATION_VALUE>up</ANNOTATION_VALUE>",
			      "<ANNOTATION_VALUE>sideways</ANNOTATION_VALUE>");
	char *text = replaced(step, "TIME_SLOT_REF2=\"ts4\">"
				    "<ANNOTATION_VALUE>anger",
			      "TIME_SLOT_REF2=\"ts9\">"
			      "<ANNOTATION_VALUE>anger");
	file_write(path, text);
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Ice Age", NULL);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import", path,
				   "--film", "Ice Age", NULL),
			 1);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted,
		      "olhar: %s: left out 1 tier that names no olhar field: "
		      "'Transcription'\n"
		      "%s:12: tier 'Emotion@Manny@ana', annotation 'a2': its "
		      "TIME_SLOT_REF2 'ts9' names no TIME_SLOT\n"
		      "%s:18: tier 'eyes.direction@Manny@ana', annotation 'a4': no "
		      "annotation of tier 'Emotion@Manny@ana' spans 00:01:11.000, the "
		      "middle of this one; a value belongs to the observation whose "
		      "emotion annotation holds it\n"
		      "%s:21: tier 'notes@Manny@ana', annotation 'a5': its "
		      "TIME_SLOT_REF2 'ts9' names no TIME_SLOT\n"
		      "%s:15: tier 'brows_inner@Manny@ana', annotation 'a3': "
		      "brows.inner.l: unknown value 'sideways' (allowed: center, up, "
		      "down) (given for both sides)\n"
		      "olhar: %s: 1 of 1 observation is invalid, and 3 annotations "
		      "cannot be read; nothing was imported (fix them, or import "
		      "the valid observations with --skip-invalid)\n",
		      path, path, path, path, path, path);
	assert_string_equal(result.err, wanted.data);
	assert_string_equal(result.out, "");
	run_result_free(&result);
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' 'SELECT count(*) FROM observation'",
			       db),
			 0);
	assert_string_equal(out, "0\n");
	free(out);
	/* Two emotion annotations of one tier that overlap, and a second
	 * emotion tier for one character and annotator. */
	char *overlap = replaced(hand_made, "TIME_SLOT_REF1=\"ts3\" TIME_SLOT_REF2="
				 "\"ts4\">" "<ANNOTATION_VALUE>anger",
				 "TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts4\">"
				 "<ANNOTATION_VALUE>anger");
	char *twice = replaced(overlap, "TIER_ID=\"Transcription\"",
			       "TIER_ID=\"emotion@Manny@ana\"");
	file_write(path, twice);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import", path,
				   "--film", "Ice Age", NULL),
			 1);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted,
		      "%s:12: tier 'Emotion@Manny@ana', annotation 'a2': it overlaps "
		      "annotation 'a1' of the same tier; ELAN keeps a tier's "
		      "annotations apart (put an overlapping observation on a tier of "
		      "its own, named with #2)\n", path);
	assert_non_null(strstr(result.err, wanted.data));
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "%s:23: tier 'emotion@Manny@ana': a second emotion "
		      "tier for the same character and annotator (the first is "
		      "'Emotion@Manny@ana'); rename or remove one\n", path);
	assert_non_null(strstr(result.err, wanted.data));
	run_result_free(&result);
	free(twice);
	free(overlap);
	/* A second value for one field of an observation: the line is the
	 * second annotation's, not the emotion's. */
	char *second_tier = replaced(hand_made, "TIER_ID=\"Transcription\"",
				     "TIER_ID=\"eyes_direction@Manny@ana\"");
	char *second = replaced(second_tier, "TIME_SLOT_REF1=\"ts1\" "
				"TIME_SLOT_REF2=\"ts4\"><ANNOTATION_VALUE>Where are "
				"you going?",
				"TIME_SLOT_REF1=\"ts3\" TIME_SLOT_REF2=\"ts4\">"
				"<ANNOTATION_VALUE>right");
	file_write(path, second);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import", path,
				   "--film", "Ice Age", NULL),
			 1);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted,
		      "%s:24: tier 'eyes_direction@Manny@ana', annotation 'a6': a "
		      "second eyes.direction for the observation from 00:01:10.000 to "
		      "00:01:12.000 (annotation 'a4' of tier 'eyes.direction@Manny@ana' "
		      "gives one already)\n", path);
	if (strstr(result.err, wanted.data) == NULL)
		fail_msg("%s", result.err);
	run_result_free(&result);
	free(second);
	free(second_tier);
	/* --film is needed, and names a known film. */
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import",
				   path, NULL),
			 2);
	assert_string_equal(result.err, "olhar: --film: the ELAN document names no "
					"media file, so it does not say which film it "
					"is of; name it with --film F\n");
	run_result_free(&result);
	strbuf_free(&wanted);
	free(text);
	free(step);
	free(path);
	free(db);
}

/* An emotion tier that is a Time_Subdivision of a scene tier, as ELAN
 * writes one: only the parent's slots have times. */
static const char subdivided[] =
	"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
	"<ANNOTATION_DOCUMENT AUTHOR=\"\" DATE=\"2025-01-01T00:00:00+00:00\" "
	"FORMAT=\"3.0\" VERSION=\"3.0\">\n"
	"<HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\"/>\n"
	"<TIME_ORDER>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts1\" TIME_VALUE=\"61000\"/>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts2\" TIME_VALUE=\"72000\"/>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts3\"/>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts4\"/>\n"
	"<TIME_SLOT TIME_SLOT_ID=\"ts5\"/>\n"
	"</TIME_ORDER>\n"
	"<TIER LINGUISTIC_TYPE_REF=\"default-lt\" TIER_ID=\"Scene\">\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a1\" "
	"TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts2\">"
	"<ANNOTATION_VALUE>the chase</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION>"
	"</ANNOTATION>\n"
	"</TIER>\n"
	"<TIER LINGUISTIC_TYPE_REF=\"subdivision\" PARENT_REF=\"Scene\" "
	"TIER_ID=\"emotion@Manny@ana\">\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a2\" "
	"TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts3\">"
	"<ANNOTATION_VALUE>joy</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a3\" "
	"TIME_SLOT_REF1=\"ts3\" TIME_SLOT_REF2=\"ts4\">"
	"<ANNOTATION_VALUE>anger</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a4\" "
	"TIME_SLOT_REF1=\"ts4\" TIME_SLOT_REF2=\"ts2\">"
	"<ANNOTATION_VALUE>joy</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n"
	"</TIER>\n"
	"<TIER LINGUISTIC_TYPE_REF=\"default-lt\" TIER_ID=\"notes@Manny@ana\">\n"
	"<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a5\" "
	"TIME_SLOT_REF1=\"ts5\" TIME_SLOT_REF2=\"ts2\">"
	"<ANNOTATION_VALUE>no parent</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION>"
	"</ANNOTATION>\n"
	"</TIER>\n"
	"<LINGUISTIC_TYPE GRAPHIC_REFERENCES=\"false\" LINGUISTIC_TYPE_ID="
	"\"default-lt\" TIME_ALIGNABLE=\"true\"/>\n"
	"<LINGUISTIC_TYPE CONSTRAINTS=\"Time_Subdivision\" LINGUISTIC_TYPE_ID="
	"\"subdivision\" TIME_ALIGNABLE=\"true\"/>\n"
	"<CONSTRAINT DESCRIPTION=\"Time subdivision of parent annotation's time "
	"interval, no time gaps allowed within this interval\" "
	"STEREOTYPE=\"Time_Subdivision\"/>\n"
	"</ANNOTATION_DOCUMENT>\n";

/* A Time_Subdivision tier's unaligned slots divide the parent's span
 * equally among its annotations, as ELAN shows them; a slot no chain
 * from an aligned slot reaches still has no time. */
static void test_time_subdivision(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "sub.db");
	char *path = path_join(dir, "sub.eaf");
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Ice Age", NULL);
	file_write(path, subdivided);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import", path,
				   "--film", "Ice Age", NULL),
			 1);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "%s:20: tier 'notes@Manny@ana', annotation 'a5': its "
		      "time slot 'ts5' has no time (olhar reads annotations whose "
		      "stretch is known)\n", path);
	if (strstr(result.err, wanted.data) == NULL)
		fail_msg("%s", result.err);
	run_result_free(&result);
	char *fine = replaced(subdivided, "TIME_SLOT_REF1=\"ts5\"",
			      "TIME_SLOT_REF1=\"ts4\"");
	file_write(path, fine);
	char *err = NULL;
	char *out = olhar_output_and_errors(db, &err, "annotate", "import", path,
					    "--film", "Ice Age", NULL);
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "imported 3 observations from %s\n", path);
	assert_string_equal(out, wanted.data);
	free(out);
	free(err);
	out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT s.start_ms, s.end_ms, "
				     "e.name, o.notes FROM observation o JOIN scene s "
				     "ON s.id = o.scene_id JOIN emotion e ON e.id = "
				     "o.emotion_id ORDER BY s.start_ms\"",
			       db),
			 0);
	assert_string_equal(out, "61000|64667|joy|\n"
				 "64667|68333|anger|\n"
				 "68333|72000|joy|no parent\n");
	free(out);
	free(fine);
	strbuf_free(&wanted);
	free(path);
	free(db);
}

/* text with the first `from` after `after` replaced by `to` (a new
 * string). */
static char *replaced_after(const char *text, const char *after,
			    const char *from, const char *to)
{
	const char *at = strstr(text, after);
	assert_non_null(at);
	const char *found = strstr(at, from);
	assert_non_null(found);
	struct strbuf out = {0};
	strbuf_append_bytes(&out, text, (size_t)(found - text));
	strbuf_append(&out, to);
	strbuf_append(&out, found + strlen(from));
	return strbuf_take(&out);
}

/* The uuid of observation id of db (a new string). */
static char *uuid_of(const char *db, int id)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' 'SELECT uuid FROM observation "
				     "WHERE id = %d'", db, id),
			 0);
	out[strcspn(out, "\n")] = '\0';
	return out;
}

/* Edits made in ELAN come back with --update: the values changed in the
 * document become edits of the observations its uuids name, kept in
 * their history, all or nothing; an observation the database changed
 * since the export is refused by name. */
static void test_update_from_elan(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "update.db");
	char *path = path_join(dir, "update.eaf");
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Ice Age", NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age", "--character", "Manny",
		 "--annotator", "ana", "--start", "1:00", "--end", "1:05",
		 "--emotion", "joy", NULL);
	olhar_ok(db, "annotate", "add", "--film", "Ice Age", "--character", "Manny",
		 "--annotator", "ana", "--start", "1:10", "--end", "1:12",
		 "--emotion", "anger", NULL);
	olhar_ok(db, "annotate", "export", "-o", path, NULL);
	char *text = file_read(path);
	assert_non_null(strstr(text, "<PROPERTY NAME=\"olhar-observations-as-of\">"));
	char *uuid = uuid_of(db, 1);
	struct strbuf id = {0};
	strbuf_printf(&id, "ANNOTATION_ID=\"brows.inner.l-%s\"", uuid);
	/* In ELAN: brows.inner.l of the first observation made "up". */
	char *step = replaced_after(text, id.data, "cve-brows.inner.l-center",
				    "cve-brows.inner.l-up");
	char *edited = replaced_after(step, id.data, ">center<", ">up<");
	file_write(path, edited);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import",
				   path, "--film", "Ice Age", "--update", NULL),
			 0);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "observation 1 (uuid %s): brows.inner.l 'center' -> "
		      "'up'\nupdated 1 observation, 1 unchanged, 0 added from %s\n",
		      uuid, path);
	assert_string_equal(result.out, wanted.data);
	run_result_free(&result);
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT id, brows_inner_l, "
				     "brows_inner_r FROM observation ORDER BY id; "
				     "SELECT observation_id, brows_inner_l FROM "
				     "observation_history\"", db),
			 0);
	assert_string_equal(out, "1|up|center\n2|center|center\n1|center\n");
	free(out);
	/* The database has changed since: the same document is refused, naming
	 * the observation, and nothing changes. */
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import",
				   path, "--film", "Ice Age", "--update", NULL),
			 1);
	assert_non_null(strstr(result.err, "observation 1 (uuid "));
	assert_non_null(strstr(result.err, "changed in the database at "));
	assert_non_null(strstr(result.err, "after the document's state"));
	assert_string_equal(result.out, "");
	run_result_free(&result);
	/* All or nothing: a fresh export with one change and one bad value. */
	olhar_ok(db, "annotate", "export", "-o", path, NULL);
	free(text);
	text = file_read(path);
	char *second = uuid_of(db, 2);
	struct strbuf other = {0};
	strbuf_printf(&other, "ANNOTATION_ID=\"eyes.direction-%s\"", second);
	free(step);
	step = replaced_after(text, other.data, ">default<", ">left<");
	free(edited);
	edited = replaced_after(step, id.data, ">up<", ">sideways<");
	file_write(path, edited);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import",
				   path, "--film", "Ice Age", "--update", NULL),
			 1);
	assert_non_null(strstr(result.err, "brows.inner.l: unknown value 'sideways'"));
	run_result_free(&result);
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT eyes_direction FROM "
				     "observation ORDER BY id; SELECT count(*) FROM "
				     "observation_history\"", db),
			 0);
	assert_string_equal(out, "default\ndefault\n1\n");
	free(out);
	/* --update needs olhar's own export, and an ELAN document. */
	file_write(path, hand_made);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import",
				   path, "--film", "Ice Age", "--update", NULL),
			 2);
	assert_string_equal(result.err, "olhar: --update: the document does not say "
					"the state of the observations it holds (its "
					"HEADER has no PROPERTY olhar-observations-as-of); "
					"--update applies a document olhar exported, "
					"edited in ELAN\n");
	run_result_free(&result);
	/* A document read as another film's (a wrong --film) would move its
	 * observations there: refused, naming each, and nothing moves. */
	olhar_ok(db, "film", "add", "Up", NULL);
	olhar_ok(db, "annotate", "export", "--film", "Ice Age", "--format", "eaf",
		 "-o", path, NULL);
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import",
				   path, "--film", "Up", "--update", NULL),
			 1);
	strbuf_free(&wanted);
	strbuf_printf(&wanted, "observation 1 (uuid %s) is of film 'Ice Age', and "
			       "the document is read as film 'Up': --update edits "
			       "observations in their own film (check --film; to "
			       "move one, 'olhar annotate edit 1 film=TITLE')",
		      uuid);
	assert_non_null(strstr(result.err, wanted.data));
	run_result_free(&result);
	assert_int_equal(shell(&out, "sqlite3 '%s' \"SELECT count(*) FROM observation "
				     "o JOIN scene s ON s.id = o.scene_id JOIN film f ON "
				     "f.id = s.film_id WHERE f.title = 'Up'\"", db),
			 0);
	assert_string_equal(out, "0\n");
	free(out);
	char *csv = path_join(dir, "update.csv");
	file_write(csv, "film,start,end,emotion\nIce Age,0:01,0:02,joy\n");
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "annotate", "import",
				   csv, "--update", NULL),
			 2);
	assert_non_null(strstr(result.err, "--update is for ELAN documents"));
	run_result_free(&result);
	free(csv);
	free(second);
	strbuf_free(&other);
	strbuf_free(&wanted);
	strbuf_free(&id);
	free(edited);
	free(step);
	free(uuid);
	free(text);
	free(path);
	free(db);
}

/* Writes a file of head, count copies of unit, and tail. */
static void write_repeated(const char *path, const char *head, const char *unit,
			   size_t count, const char *tail)
{
	FILE *file = fopen(path, "wb");
	assert_non_null(file);
	fputs(head, file);
	for (size_t i = 0; i < count; i++)
		fputs(unit, file);
	fputs(tail, file);
	assert_int_equal(fclose(file), 0);
}

/* Imports path; asserts exit 1 in under REFUSAL_SECONDS of CPU time with
 * a message holding needle, and nothing imported. */
static void assert_hostile_refused(const char *db, const char *path,
				   const char *needle)
{
	const char *argv[] = { "--db", db, "annotate", "import", path, "--film",
			       "Up", NULL };
	struct run_result result;
	struct run_cost cost;
	run_olhar_cost(&result, &cost, argv);
	if (result.status != 1 || cost.seconds >= REFUSAL_SECONDS ||
	    strstr(result.err, needle) == NULL)
		fail_msg("%s: status %d after %.2f s: %.400s (wanted '%s')", path,
			 result.status, cost.seconds, result.err, needle);
	run_result_free(&result);
}

static void test_hostile_xml_is_refused_quickly(void **state)
{
	const char *dir = *state;
	char *db = path_join(dir, "hostile.db");
	char *path = path_join(dir, "hostile.eaf");
	olhar_ok(db, "db", "init", NULL);
	olhar_ok(db, "film", "add", "Up", NULL);
	/* Billion laughs: ten levels of ten references. */
	struct strbuf laughs = {0};
	strbuf_append(&laughs, "<?xml version=\"1.0\"?>\n<!DOCTYPE ANNOTATION_DOCUMENT [\n"
			       "<!ENTITY lol0 \"lol\">\n");
	for (int level = 1; level < 10; level++) {
		strbuf_printf(&laughs, "<!ENTITY lol%d \"", level);
		for (int i = 0; i < 10; i++)
			strbuf_printf(&laughs, "&lol%d;", level - 1);
		strbuf_append(&laughs, "\">\n");
	}
	strbuf_append(&laughs, "]>\n<ANNOTATION_DOCUMENT>&lol9;</ANNOTATION_DOCUMENT>\n");
	file_write(path, laughs.data);
	struct strbuf wanted = {0};
	strbuf_printf(&wanted, "olhar: %s:2: a document type declaration "
		      "(<!DOCTYPE ...>) is refused", path);
	assert_hostile_refused(db, path, wanted.data);
	/* An external entity that would read a file of the machine. */
	file_write(path, "<?xml version=\"1.0\"?>\n<!DOCTYPE d [<!ENTITY x SYSTEM "
			 "\"file:///etc/passwd\">]>\n<ANNOTATION_DOCUMENT>&x;"
			 "</ANNOTATION_DOCUMENT>\n");
	assert_hostile_refused(db, path, "a document type declaration");
	/* An external DTD, and a parameter entity. */
	file_write(path, "<?xml version=\"1.0\"?>\n<!DOCTYPE ANNOTATION_DOCUMENT "
			 "SYSTEM \"http://example.org/evil.dtd\">\n"
			 "<ANNOTATION_DOCUMENT/>\n");
	assert_hostile_refused(db, path, "a document type declaration");
	/* An entity reference with no declaration at all. */
	file_write(path, "<?xml version=\"1.0\"?>\n<ANNOTATION_DOCUMENT>&lol9;"
			 "</ANNOTATION_DOCUMENT>\n");
	assert_hostile_refused(db, path, "not well-formed XML: undefined entity");
	/* A million levels of nesting. */
	write_repeated(path, "<ANNOTATION_DOCUMENT>", "<a>", 1000000,
		       "</ANNOTATION_DOCUMENT>");
	strbuf_reset(&wanted);
	strbuf_printf(&wanted, "olhar: %s:1: elements nest more than 32 levels "
		      "deep; an ELAN document nests 5\n", path);
	assert_hostile_refused(db, path, wanted.data);
	/* An attribute of 64 MiB, and a comment as long. */
	write_repeated(path, "<ANNOTATION_DOCUMENT><TIER TIER_ID=\"", "xxxxxxxx",
		       8u << 20, "\"/></ANNOTATION_DOCUMENT>");
	assert_hostile_refused(db, path, "a tag or comment is longer than 16 MiB "
					 "(is a quote or a '>' missing?)");
	write_repeated(path, "<ANNOTATION_DOCUMENT><!--", "xxxxxxxx", 8u << 20,
		       "--></ANNOTATION_DOCUMENT>");
	assert_hostile_refused(db, path, "a tag or comment is longer than 16 MiB");
	/* Not ELAN at all, empty, cut short. */
	file_write(path, "<svg/>");
	assert_hostile_refused(db, path, "the root element is 'svg', not "
					 "ANNOTATION_DOCUMENT: this is no ELAN document");
	file_write(path, "");
	assert_hostile_refused(db, path, ":1: the file is empty; an ELAN document "
					 "was expected");
	file_write(path, "<ANNOTATION_DOCUMENT><TIER TIER_ID=\"emotion\">");
	assert_hostile_refused(db, path, "not well-formed XML");
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' 'SELECT count(*) FROM observation'",
			       db),
			 0);
	assert_string_equal(out, "0\n");
	free(out);
	strbuf_free(&wanted);
	strbuf_free(&laughs);
	free(path);
	free(db);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_demo_export_reimports_identically,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_film_edit_media, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_export_layout, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_export_keeps_text_or_refuses_it,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_check_finds_faults, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_hand_made_document_imports,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_time_subdivision, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_wrong_film, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_update_from_elan, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_bad_document_is_refused_whole,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_hostile_xml_is_refused_quickly,
						scratch_setup, scratch_teardown),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
