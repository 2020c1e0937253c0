/*
 * olhar preview end to end: a FAP file, a trace or a storyboard in; one
 * self-contained HTML page out, holding the animation's frames, written
 * only when everything succeeded. (tests/test_preview_browser.c opens
 * the page in Chromium.)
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

#include "tests/harness.h"
#include "base/base.h"

struct preview_fixture {
	char *dir;
	char *storyboard;
	char *gdl_dir;
	char *db;
	char *fap;
	char *trace;
};

static const char storyboard_text[] =
	"Storyboard = {\n"
	"  { \"chat\", 50 },\n"
	"  { \"visualRecall\", 25 },\n"
	"}\n";

static const char chat_text[] =
	"Animation = {\n"
	"  mouth = \"talking\",\n"
	"  eyebrows = { inner = { { \"lr\", \"up\", 0.5 } } },\n"
	"}\n";

static int setup(void **state)
{
	struct preview_fixture *fixture = xcalloc(1, sizeof *fixture);
	fixture->dir = scratch_dir();
	fixture->storyboard = path_join(fixture->dir, "chat.gdl");
	fixture->gdl_dir = path_join(fixture->dir, "gdl");
	fixture->db = path_join(fixture->dir, "none.db");
	fixture->fap = path_join(fixture->dir, "chat.fap");
	fixture->trace = path_join(fixture->dir, "chat.csv");
	file_write(fixture->storyboard, storyboard_text);
	shell(NULL, "mkdir -p '%s'", fixture->gdl_dir);
	char *chat = path_join(fixture->gdl_dir, "chat.gdl");
	file_write(chat, chat_text);
	free(chat);
	struct run_result result;
	run_olhar(&result, NULL, "--db", fixture->db, "generate", fixture->storyboard,
		  "--gdl-dir", fixture->gdl_dir, "--seed", "5", "-o", fixture->fap,
		  "--trace", fixture->trace, NULL);
	if (result.status != 0)
		fail_msg("generate failed: %s", result.err);
	run_result_free(&result);
	*state = fixture;
	return 0;
}

static int teardown(void **state)
{
	struct preview_fixture *fixture = *state;
	scratch_remove(fixture->dir);
	free(fixture->dir);
	free(fixture->storyboard);
	free(fixture->gdl_dir);
	free(fixture->db);
	free(fixture->fap);
	free(fixture->trace);
	free(fixture);
	return 0;
}

/* Runs preview with the arguments after "preview" and returns the page
 * written to standard output (caller frees); fails unless it exits 0. */
static char *preview_page(struct preview_fixture *fixture, const char *first, ...)
{
	const char *argv[24] = { "--db", fixture->db, "preview" };
	size_t count = 3;
	va_list args;
	va_start(args, first);
	for (const char *arg = first; arg && count < 21; arg = va_arg(args, const char *))
		argv[count++] = arg;
	va_end(args);
	argv[count++] = "-o";
	argv[count++] = "-";
	argv[count] = NULL;
	struct run_result result;
	run_olhar_argv(&result, NULL, argv);
	if (result.status != 0)
		fail_msg("preview failed (%d): %s", result.status, result.err);
	char *page = result.out;
	result.out = NULL;
	run_result_free(&result);
	return page;
}

static void test_preview_of_a_storyboard_holds_its_frames_and_actions(void **state)
{
	struct preview_fixture *fixture = *state;
	char *page = preview_page(fixture, fixture->storyboard, "--gdl-dir",
				  fixture->gdl_dir, "--seed", "5", NULL);
	assert_true(strncmp(page, "<!DOCTYPE html>\n", 16) == 0);
	assert_non_null(strstr(page, "<title>chat \xE2\x80\x94 olhar preview</title>"));
	assert_non_null(strstr(page, "\"name\":\"chat\",\n\"fps\":25,\n\"frames\":75,"));
	assert_non_null(strstr(page, "\"actions\":[\n[0,\"chat\","));
	assert_non_null(strstr(page, ",\n[50,\"visualRecall\",\"visualRecall\"]"));
	/* The jaw talks, the eyes look up-left: both channels move. */
	assert_non_null(strstr(page, "{\"fap\":3,\"scale\":1,\"data\":\""));
	assert_non_null(strstr(page, "{\"fap\":23,\"scale\":1,\"data\":\""));
	assert_non_null(strstr(page, "{\"fap\":31,\"scale\":1,\"data\":\""));
	assert_string_equal(page + strlen(page) - 8, "</html>\n");
	free(page);
}

static void test_preview_is_the_same_from_storyboard_trace_and_seed(void **state)
{
	struct preview_fixture *fixture = *state;
	char *played = preview_page(fixture, fixture->storyboard, "--gdl-dir",
				    fixture->gdl_dir, "--seed", "5", NULL);
	char *again = preview_page(fixture, fixture->storyboard, "--gdl-dir",
				   fixture->gdl_dir, "--seed", "5", NULL);
	char *traced = preview_page(fixture, fixture->trace, NULL);
	char *other = preview_page(fixture, fixture->storyboard, "--gdl-dir",
				   fixture->gdl_dir, "--seed", "6", NULL);
	char *faster = preview_page(fixture, fixture->storyboard, "--gdl-dir",
				    fixture->gdl_dir, "--seed", "5", "--fps", "50",
				    NULL);
	assert_string_equal(again, played);
	assert_string_equal(traced, played);
	assert_string_not_equal(other, played);
	assert_non_null(strstr(faster, "\"fps\":50,\n\"frames\":150,"));
	free(faster);
	free(other);
	free(traced);
	free(again);
	free(played);
}

static void test_preview_of_a_fap_file_knows_no_actions(void **state)
{
	struct preview_fixture *fixture = *state;
	char *page = preview_page(fixture, fixture->fap, NULL);
	assert_non_null(strstr(page, "\"name\":\"chat\",\n\"fps\":25,\n\"frames\":75,"));
	assert_non_null(strstr(page, "\"actions\":[]"));
	char *fap_text = file_read(fixture->fap);
	struct run_result result;
	assert_int_equal(run_olhar(&result, fap_text, "preview", "-", "-o", "-", NULL), 0);
	assert_string_equal(result.out, page);
	run_result_free(&result);
	free(fap_text);
	free(page);
}

static void test_preview_writes_the_file_atomically(void **state)
{
	struct preview_fixture *fixture = *state;
	char *html = path_join(fixture->dir, "chat.html");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "preview", fixture->trace, "-o", html,
				   NULL),
			 0);
	assert_string_equal(result.out, "");
	assert_string_equal(result.err, "");
	run_result_free(&result);
	char *text = file_read(html);
	assert_non_null(strstr(text, "window.olharPreview = window.olharPlayer("));
	free(text);
	char *names = NULL;
	shell(&names, "ls -A '%s' | sort", fixture->dir);
	assert_string_equal(names, "chat.csv\nchat.fap\nchat.gdl\nchat.html\ngdl\n");
	free(names);
	unlink(html);
	free(html);
}

/* Expects preview of input to fail with status and want in the message,
 * leaving out.html as it was (absent here). */
static void expect_refusal(struct preview_fixture *fixture, const char *input,
			   const char *content, int status, const char *want,
			   const char *extra)
{
	char *in = path_join(fixture->dir, input);
	char *html = path_join(fixture->dir, "out.html");
	if (content)
		file_write(in, content);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", fixture->db, "preview", in,
				   "-o", html, extra, extra ? fixture->gdl_dir : NULL,
				   NULL),
			 status);
	if (strstr(result.err, want) == NULL)
		fail_msg("stderr '%s' lacks '%s'", result.err, want);
	assert_false(file_exists(html));
	run_result_free(&result);
	if (content)
		unlink(in);
	free(html);
	free(in);
}

static void test_preview_refuses_missing_empty_and_malformed_input(void **state)
{
	struct preview_fixture *fixture = *state;
	expect_refusal(fixture, "gone.fap", NULL, 3,
		       "gone.fap: cannot open: No such file or directory", NULL);
	expect_refusal(fixture, "gone.gdl", NULL, 3, "gone.gdl", NULL);
	expect_refusal(fixture, "empty.fap", "", 1, "empty.fap: empty file", NULL);
	expect_refusal(fixture, "crlf.fap", "2.1 a 25 1\r\n", 1,
		       "crlf.fap:1: CR in the line; FAP files have LF line ends only",
		       NULL);
	expect_refusal(fixture, "frames.fap",
		       "2.1 a 25 2\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1 0 "
		       "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 "
		       "0 0 0 0 0 0 0 0 0 0 0\n0 5\n",
		       1, "frames.fap:4: the file ends after 1 of the 2 frames its "
			  "header announces", NULL);
	expect_refusal(fixture, "order.csv",
		       "frame,time_s,action,behaviour,fap3\n0,0,a,b,0\n2,0.04,a,b,0\n",
		       1, "order.csv:3: frame: '2'; expected 1", NULL);
	expect_refusal(fixture, "zero.gdl", "Storyboard = { { \"chat\", 0 } }\n", 1,
		       "zero.gdl", "--gdl-dir");
	expect_refusal(fixture, "typo.gdl", "Storyboard = { { \"caht\", 10 } }\n", 1,
		       "unknown state 'caht'; did you mean 'chat'?", "--gdl-dir");
}

static void test_preview_refuses_a_missing_face(void **state)
{
	struct preview_fixture *fixture = *state;
	char *face = path_join(fixture->dir, "no-face.gdl");
	char *html = path_join(fixture->dir, "out.html");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "preview", fixture->storyboard,
				   "--face", face, "-o", html, NULL),
			 3);
	struct strbuf expected = {0};
	strbuf_printf(&expected, "olhar: %s: cannot open: No such file or "
				 "directory\n", face);
	assert_string_equal(result.err, expected.data);
	strbuf_reset(&expected);
	assert_false(file_exists(html));
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "preview", fixture->trace,
				   "--face", face, "-o", html, NULL),
			 2);
	strbuf_printf(&expected, "olhar: --face applies to a storyboard; '%s' "
				 "already holds its frames\n", fixture->trace);
	assert_string_equal(result.err, expected.data);
	strbuf_free(&expected);
	run_result_free(&result);
	free(html);
	free(face);
}

static void test_preview_help_names_the_inputs_and_keys(void **state)
{
	(void)state;
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "help", "preview", NULL), 0);
	assert_non_null(strstr(result.out, "usage: olhar preview STORYBOARD|FILE.fap|"
					   "TRACE.csv -o FILE.html [--from N] [--to N] "
					   "[--gdl-dir DIR]"));
	assert_non_null(strstr(result.out, "A page holds at most 90,000 frames"));
	assert_non_null(strstr(result.out, "space plays and\npauses"));
	run_result_free(&result);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_preview_of_a_storyboard_holds_its_frames_and_actions),
		cmocka_unit_test(test_preview_is_the_same_from_storyboard_trace_and_seed),
		cmocka_unit_test(test_preview_of_a_fap_file_knows_no_actions),
		cmocka_unit_test(test_preview_writes_the_file_atomically),
		cmocka_unit_test(test_preview_refuses_missing_empty_and_malformed_input),
		cmocka_unit_test(test_preview_refuses_a_missing_face),
		cmocka_unit_test(test_preview_help_names_the_inputs_and_keys),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
