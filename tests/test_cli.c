/*
 * The command line as a whole: every command in the table answers --help,
 * help lists them all, and the man page says what the binary does.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "base/base.h"
#include "tests/harness.h"

/* The commands `olhar help` lists, one per line ("db init"). */
static char *listed_commands(void)
{
	char *out = NULL;
	assert_int_equal(shell(&out,
			       "'%s' help | sed -n 's/^  \\([a-z][a-z]*\\( "
			       "[a-z][a-z]*\\)\\{0,1\\}\\)   *.*/\\1/p'",
			       olhar_binary()),
			 0);
	return out;
}

/* Each command's --help exits 0 and starts with its usage line. */
static void test_every_command_has_help(void **state)
{
	(void)state;
	char *commands = listed_commands();
	int count = 0;
	for (char *line = strtok(commands, "\n"); line; line = strtok(NULL, "\n")) {
		char *out = NULL;
		assert_int_equal(shell(&out, "'%s' %s --help", olhar_binary(), line), 0);
		char prefix[128];
		snprintf(prefix, sizeof prefix, "usage: olhar %s", line);
		if (strncmp(out, prefix, strlen(prefix)) != 0)
			fail_msg("'%s --help' begins: %.60s", line, out);
		free(out);
		assert_int_equal(shell(&out, "'%s' help %s", olhar_binary(), line), 0);
		assert_int_equal(strncmp(out, prefix, strlen(prefix)), 0);
		free(out);
		count++;
	}
	/* help, version; 4 db, 2 film, 3 emotion, 10 annotate, 5 gdl; compile,
	 * coverage, agreement, generate, model check, plot, preview. */
	assert_int_equal(count, 33);
	free(commands);
}

/* The committed man page is what mk/manpage.sh makes from this binary. */
static void test_man_page_is_current(void **state)
{
	(void)state;
	char *script = source_path("mk/manpage.sh");
	char *page_path = source_path("docs/olhar.1");
	char *made = NULL;
	assert_int_equal(shell(&made, "sh '%s' '%s'", script, olhar_binary()), 0);
	char *page = file_read(page_path);
	assert_non_null(page);
	if (strcmp(made, page) != 0)
		fail_msg("docs/olhar.1 is out of date: run 'make man'");
	free(made);
	free(page);
	free(script);
	free(page_path);
}

/* No command prints help to stderr or needs a database for --help. */
static void test_help_needs_no_database(void **state)
{
	(void)state;
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "--db", "/nonexistent/x.db", "annotate",
				   "list", "--help", NULL),
			 0);
	assert_string_equal(run.err, "");
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, NULL), 0);
	assert_non_null(strstr(run.out, "usage: olhar [--db PATH] COMMAND [ARGS]"));
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "help", "nosuch", NULL), 2);
	assert_string_equal(run.err, "olhar: help: unknown command 'nosuch'\n");
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "anotate", "list", NULL), 2);
	assert_string_equal(run.err, "olhar: unknown command 'anotate'; did you mean "
				     "'annotate'? (see 'olhar help')\n");
	run_result_free(&run);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_every_command_has_help),
		cmocka_unit_test(test_man_page_is_current),
		cmocka_unit_test(test_help_needs_no_database),
	};
	return cmocka_run_group_tests_name("command line", tests, NULL, NULL);
}
