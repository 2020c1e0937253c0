/*
 * The command line as a whole: every command in the table answers --help,
 * help lists them all, the man page says what the binary does, and each
 * entry's option table, usage line and help text agree, so that an option
 * is accepted exactly when its help shows it.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "base/base.h"
#include "cli/cli.h"
#include "tests/harness.h"

/* The name of an entry as `olhar help` lists it ("db init"). */
static void entry_name(const struct cmd_entry *entry, char name[64])
{
	if (entry->group)
		snprintf(name, 64, "%s %s", entry->group, entry->name);
	else
		snprintf(name, 64, "%s", entry->name);
}

/* The option of the table with this long name, or NULL. */
static const struct cmd_option *option_named(const struct cmd_option *options,
					      const char *name, size_t length)
{
	for (size_t i = 0; options && options[i].name; i++)
		if (strlen(options[i].name) == length &&
		    strncmp(options[i].name, name, length) == 0)
			return &options[i];
	return NULL;
}

/* The option of the table with this short name, or NULL. */
static const struct cmd_option *option_short(const struct cmd_option *options,
					      char short_name)
{
	for (size_t i = 0; options && options[i].name; i++)
		if (options[i].short_name == short_name)
			return &options[i];
	return NULL;
}

/* True when text holds word with no letter, digit or '-' on either side. */
static bool has_word(const char *text, const char *word)
{
	size_t length = strlen(word);
	for (const char *at = strstr(text, word); at; at = strstr(at + 1, word)) {
		char before = at == text ? ' ' : at[-1];
		char after = at[length];
		bool inside = (before >= 'a' && before <= 'z') || before == '-' ||
			      (after >= 'a' && after <= 'z') || after == '-' ||
			      (after >= '0' && after <= '9');
		if (!inside)
			return true;
	}
	return false;
}

/* Every option of every table is shown in the command's help, its short
 * form as "-o, --output"; names, short names and codes are each used
 * once; the operand counts make sense. */
static void test_every_option_is_in_its_help(void **state)
{
	(void)state;
	for (size_t i = 0; cli_commands[i]; i++) {
		const struct cmd_entry *entry = cli_commands[i];
		char name[64];
		entry_name(entry, name);
		if (entry->maximum_operands >= 0 &&
		    entry->maximum_operands < entry->minimum_operands)
			fail_msg("%s: takes at most %d operands but needs %d", name,
				 entry->maximum_operands, entry->minimum_operands);
		for (size_t j = 0; entry->options && entry->options[j].name; j++) {
			const struct cmd_option *option = &entry->options[j];
			char spelled[64];
			snprintf(spelled, sizeof spelled, "--%s", option->name);
			if (!has_word(entry->help, spelled))
				fail_msg("%s: its help does not show %s", name, spelled);
			if (option->short_name) {
				snprintf(spelled, sizeof spelled, "-%c, --%s",
					 option->short_name, option->name);
				if (strstr(entry->help, spelled) == NULL)
					fail_msg("%s: its help does not show %s", name,
						 spelled);
			}
			for (size_t k = 0; k < j; k++) {
				const struct cmd_option *other = &entry->options[k];
				if (strcmp(other->name, option->name) == 0 ||
				    other->code == option->code ||
				    (option->short_name &&
				     other->short_name == option->short_name))
					fail_msg("%s: --%s and --%s share a name or a code",
						 name, other->name, option->name);
			}
		}
	}
}

/* Every option a help text lists (a line that starts with "-") is in the
 * command's table, in the form the help shows. */
static void test_every_listed_option_is_accepted(void **state)
{
	(void)state;
	int listed = 0;
	for (size_t i = 0; cli_commands[i]; i++) {
		const struct cmd_entry *entry = cli_commands[i];
		char name[64];
		entry_name(entry, name);
		const char *line = entry->help;
		while (line && *line) {
			const char *end = strchr(line, '\n');
			size_t length = end ? (size_t)(end - line) : strlen(line);
			/* An option's line is indented by two to four spaces (its
			 * description's next lines go deeper); the names come
			 * before the first run of two spaces. */
			size_t indent = strspn(line, " ");
			const char *at = indent <= 4 ? line + indent : line + length;
			const char *names_end = strstr(at, "  ");
			if (names_end == NULL || names_end > line + length)
				names_end = line + length;
			while (at < names_end && *at == '-') {
				const char *word = at + (at[1] == '-' ? 2 : 1);
				size_t word_length = strspn(word, "abcdefghijklmnopqrstuvwxyz-");
				bool known = at[1] == '-'
						     ? option_named(entry->options, word,
								    word_length) != NULL ||
							       strncmp(word, "help ", 5) == 0
						     : word_length == 1 &&
							       option_short(entry->options,
									    word[0]) != NULL;
				if (!known)
					fail_msg("%s: its help lists %.*s, which it does "
						 "not accept", name,
						 (int)(word - at + word_length), at);
				listed++;
				at = strstr(word, "-");
				if (at == NULL || at > names_end)
					break;
				if (at[-1] != ' ')
					break;
			}
			line = end ? end + 1 : NULL;
		}
	}
	assert_true(listed > 60);
}

/* A short option is refused where no help shows it: these once worked
 * as the undocumented short forms of long options. */
static void test_undocumented_short_options_are_refused(void **state)
{
	(void)state;
	/* The words of each run; the short option is the one before last. */
	static const char *const runs[][5] = {
		{ "film", "add", "-f", "24", NULL },
		{ "coverage", "-m", "2", NULL },
		{ "compile", "-m", "2", NULL },
		{ "gdl", "show", "-s", "authored", NULL },
		{ "generate", "-s", "3", NULL },
		{ "model", "check", "-s", "3", NULL },
	};
	for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
		struct run_result run;
		assert_int_equal(run_olhar_argv(&run, NULL, runs[i]), 2);
		size_t count = 0;
		while (runs[i][count])
			count++;
		const char *flag = runs[i][count - 2];
		char expected[64];
		snprintf(expected, sizeof expected, "olhar: unknown option '%s' ",
			 flag);
		if (strncmp(run.err, expected, strlen(expected)) != 0)
			fail_msg("%s %s: %s", runs[i][0], flag, run.err);
		run_result_free(&run);
	}
}

/* Finds the entry named group name (group NULL: a one-word command). */
static const struct cmd_entry *find_entry(const char *group, const char *name)
{
	for (size_t i = 0; cli_commands[i]; i++) {
		const struct cmd_entry *entry = cli_commands[i];
		if (strcmp(entry->name, name) == 0 &&
		    (group ? entry->group && strcmp(entry->group, group) == 0
			   : entry->group == NULL))
			return entry;
	}
	fail_msg("no command %s %s", group ? group : "", name);
	return NULL;
}

/* Runs cli_parse_arguments on the words for entry; returns its status
 * and leaves the message in err. */
static int parse_for(const struct cmd_entry *entry, struct cli_context *context,
		     struct olhar_error *err, const char *const *words)
{
	static char *argv[16];
	int argc = 0;
	for (; words[argc]; argc++)
		argv[argc] = (char *)words[argc];
	argv[argc] = NULL;
	memset(context, 0, sizeof *context);
	context->entry = entry;
	error_clear(err);
	return cli_parse_arguments(context, argc, argv, err);
}

/* The usage line is made from the table: operands, then each option,
 * required ones bare, the others in brackets, short forms as declared. */
static void test_usage_comes_from_the_table(void **state)
{
	(void)state;
	struct strbuf usage = {0};
	cli_usage(find_entry("db", "backup"), &usage);
	assert_string_equal(usage.data, "db backup FILE");
	strbuf_reset(&usage);
	cli_usage(find_entry(NULL, "compile"), &usage);
	assert_string_equal(usage.data,
			    "compile [--out-dir DIR] [--min-obs N] [--emotion E ...] "
			    "[--behaviour seed|observed] [--vote scene|observation] "
			    "[--min-overlap X] [--annotator A] [--film F] [--style S] "
			    "[--consensus]");
	strbuf_reset(&usage);
	cli_usage(find_entry("gdl", "export"), &usage);
	assert_string_equal(usage.data, "gdl export --out-dir DIR");
	strbuf_reset(&usage);
	cli_usage(find_entry("annotate", "export"), &usage);
	assert_string_equal(usage.data, "annotate export [--format csv|json|eaf] "
					"[--film F] [-o FILE] [--tiers all|set]");
	strbuf_free(&usage);
}

/* The dispatcher counts the operands, checks the required options and
 * hands the options over in the order given. */
static void test_arguments_are_checked_before_the_command(void **state)
{
	(void)state;
	struct cli_context context;
	struct olhar_error err;
	const struct cmd_entry *backup = find_entry("db", "backup");
	assert_int_equal(parse_for(backup, &context, &err,
				   (const char *[]){ "backup", NULL }),
			 OLHAR_USAGE);
	assert_string_equal(err.message,
			    "missing argument (usage: olhar db backup FILE)");
	cli_arguments_free(&context);
	assert_int_equal(parse_for(backup, &context, &err,
				   (const char *[]){ "backup", "a", "b", NULL }),
			 OLHAR_USAGE);
	assert_string_equal(err.message,
			    "unexpected argument 'b' (usage: olhar db backup FILE)");
	cli_arguments_free(&context);
	assert_int_equal(parse_for(backup, &context, &err,
				   (const char *[]){ "backup", "copy.db", NULL }),
			 OLHAR_OK);
	assert_int_equal(context.operand_count, 1);
	assert_string_equal(context.operands[0], "copy.db");
	cli_arguments_free(&context);

	const struct cmd_entry *export = find_entry("gdl", "export");
	assert_int_equal(parse_for(export, &context, &err,
				   (const char *[]){ "export", NULL }),
			 OLHAR_USAGE);
	assert_string_equal(err.message, "missing --out-dir DIR (usage: olhar gdl "
					 "export --out-dir DIR)");
	cli_arguments_free(&context);

	const struct cmd_entry *compile = find_entry(NULL, "compile");
	assert_int_equal(parse_for(compile, &context, &err,
				   (const char *[]){ "compile", "--emotion", "anger",
						     "--min-obs=3", "--emotion=fear",
						     NULL }),
			 OLHAR_OK);
	assert_int_equal(context.option_count, 3);
	assert_string_equal(context.options[0].value, "anger");
	assert_string_equal(context.options[2].value, "fear");
	assert_int_equal(context.options[0].code, context.options[2].code);
	assert_string_equal(cli_option_value(&context, context.options[1].code), "3");
	assert_int_equal(context.operand_count, 0);
	cli_arguments_free(&context);
}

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
	/* help, version; 6 db, 8 film, 3 character, 2 annotator, 3 emotion,
	 * 11 annotate, 5 gdl, 4 study; compile, coverage, agreement, check,
	 * generate, model check, plot, preview, render. */
	assert_int_equal(count, 53);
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

/* --min-obs takes a whole number from 1; anything else is a usage error
 * that names the option, the value and what is allowed. */
static void test_min_observations_are_parsed(void **state)
{
	(void)state;
	struct olhar_error err;
	long value = 0;
	assert_int_equal(cli_parse_min_observations("3", &value, &err), OLHAR_OK);
	assert_int_equal(value, 3);
	assert_int_equal(cli_parse_min_observations("0", &value, &err), OLHAR_USAGE);
	assert_string_equal(err.message,
			    "--min-obs: 0 is too small; a state needs at least 1 "
			    "live observation (allowed: 1 or more)");
	assert_int_equal(cli_parse_min_observations("-2", &value, &err), OLHAR_USAGE);
	assert_string_equal(err.message,
			    "--min-obs: -2 is too small; a state needs at least 1 "
			    "live observation (allowed: 1 or more)");
	assert_int_equal(cli_parse_min_observations("2.5", &value, &err),
			 OLHAR_USAGE);
	assert_string_equal(err.message, "--min-obs: '2.5' is not a whole number");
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
		cmocka_unit_test(test_min_observations_are_parsed),
		cmocka_unit_test(test_help_needs_no_database),
		cmocka_unit_test(test_every_option_is_in_its_help),
		cmocka_unit_test(test_every_listed_option_is_accepted),
		cmocka_unit_test(test_undocumented_short_options_are_refused),
		cmocka_unit_test(test_usage_comes_from_the_table),
		cmocka_unit_test(test_arguments_are_checked_before_the_command),
	};
	return cmocka_run_group_tests_name("command line", tests, NULL, NULL);
}
