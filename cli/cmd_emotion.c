/*
 * olhar emotion list | add | alias: the affective-state vocabulary.
 */
#include <stdio.h>
#include <stdlib.h>

#include "annotate/annotate.h"
#include "cli/cli.h"
#include "db/db.h"

/* The two passes of emotion list. */
struct emotion_list {
	struct annotate_table table;
	bool printing;
};

/* db_emotion_each visitor: measures or prints one state. */
static int emotion_list_one(const struct db_emotion *emotion,
			    const char *aliases, void *data)
{
	struct emotion_list *list = data;
	const char *cells[4] = { emotion->name, emotion->group, emotion->valence,
				 aliases && aliases[0] ? aliases : "-" };
	if (list->printing)
		annotate_table_print_row(&list->table, cells, stdout);
	else
		annotate_table_measure(&list->table, cells);
	return OLHAR_OK;
}

/* olhar emotion list: the table of states, in two passes. */
static int emotion_list_exec(struct cli_context *context,
			     struct olhar_error *err)
{
	static const char *const headers[] = { "NAME", "GROUP", "VALENCE",
					       "ALIASES" };
	struct db *db;
	if (cli_open_database(context, false, true, &db, err))
		return err->status;
	struct emotion_list list = { { 0 }, false };
	annotate_table_init(&list.table, 4, headers);
	int status = db_emotion_each(db, emotion_list_one, &list, err);
	if (status == OLHAR_OK) {
		annotate_table_print_header(&list.table, stdout);
		list.printing = true;
		status = db_emotion_each(db, emotion_list_one, &list, err);
	}
	annotate_table_free(&list.table);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_emotion_list_entry = {
	.group = "emotion",
	.name = "list",
	.maximum_operands = 0,
	.summary = "list the affective states and their aliases",
	.help =
		"Prints every affective state an observation may name: its name, its\n"
		"OCC group (or basic, observed, neutral), its valence and the aliases\n"
		"that also name it (the thesis' Portuguese names among them). Names and\n"
		"aliases are matched in any case and without accents.\n",
	.exec = emotion_list_exec,
};

/* The options of emotion add. */
enum emotion_add_option { OPTION_GROUP = 1, OPTION_VALENCE };

static const struct cmd_option emotion_add_options[] = {
	{ "group", 0, "G", OPTION_GROUP, CMD_OPTION_REQUIRED },
	{ "valence", 0, "V", OPTION_VALENCE, CMD_OPTION_REQUIRED },
	{ 0 },
};

/* olhar emotion add: a new state with its group and valence. */
static int emotion_add_exec(struct cli_context *context,
			    struct olhar_error *err)
{
	const char *group = cli_option_value(context, OPTION_GROUP);
	const char *valence = cli_option_value(context, OPTION_VALENCE);
	struct db *db;
	if (cli_open_database(context, false, false, &db, err))
		return err->status;
	char *stored = NULL;
	int status = db_emotion_add(db, context->operands[0], group, valence,
				    &stored, err);
	db_close(db);
	if (status == OLHAR_OK) {
		char name[QUOTED_SIZE], shown_group[QUOTED_SIZE];
		cli_notice_printf("added the affective state %s (group %s, %s)",
				  text_quoted(stored, name),
				  text_quoted(group, shown_group), valence);
	}
	free(stored);
	return status;
}

const struct cmd_entry cmd_emotion_add_entry = {
	.group = "emotion",
	.name = "add",
	.operands = "NAME",
	.minimum_operands = 1,
	.maximum_operands = 1,
	.options = emotion_add_options,
	.summary = "add an affective state to the vocabulary",
	.help =
		"NAME is the new state's name: lower-case letters, digits and '-'.\n\n"
		"  --group G     its OCC group (e.g. well-being, attribution), or basic,\n"
		"                observed\n"
		"  --valence V   positive, negative or neutral\n\n"
		"Example:\n"
		"  olhar emotion add boredom --group observed --valence negative\n",
	.exec = emotion_add_exec,
};

/* olhar emotion alias: another name for a state. */
static int emotion_alias_exec(struct cli_context *context,
			      struct olhar_error *err)
{
	struct db *db;
	if (cli_open_database(context, false, false, &db, err))
		return err->status;
	char **words = context->operands;
	int status = db_emotion_alias(db, words[0], words[1], err);
	char *canonical = NULL;
	if (status == OLHAR_OK)
		status = db_emotion_resolve(db, words[1], &canonical, err);
	db_close(db);
	if (status == OLHAR_OK) {
		char alias[QUOTED_SIZE], name[QUOTED_SIZE];
		cli_notice_printf("%s now names the affective state %s",
				  text_quoted(words[0], alias),
				  text_quoted(canonical, name));
	}
	free(canonical);
	return status;
}

const struct cmd_entry cmd_emotion_alias_entry = {
	.group = "emotion",
	.name = "alias",
	.operands = "ALIAS NAME",
	.minimum_operands = 2,
	.maximum_operands = 2,
	.summary = "let ALIAS name the affective state NAME too",
	.help =
		"Observations, imports and filters may then write ALIAS for NAME (in any\n"
		"case, with or without accents). NAME may itself be an alias.\n\n"
		"Example:\n"
		"  olhar emotion alias Tédio boredom\n",
	.exec = emotion_alias_exec,
};
