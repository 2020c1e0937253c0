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
	if (cli_no_options(context, err) || cli_require_operands(context, 0, 0, err))
		return err->status;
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
	"emotion", "list", "emotion list",
	"list the affective states and their aliases",
	"Prints every affective state an observation may name: its name, its\n"
	"OCC group (or basic, observed, neutral), its valence and the aliases\n"
	"that also name it (the thesis' Portuguese names among them). Names and\n"
	"aliases are matched in any case and without accents.\n",
	emotion_list_exec,
};

/* olhar emotion add: a new state with its group and valence. */
static int emotion_add_exec(struct cli_context *context,
			    struct olhar_error *err)
{
	static const struct option options[] = {
		{ "group", required_argument, NULL, 'g' },
		{ "valence", required_argument, NULL, 'v' },
		{ 0, 0, 0, 0 },
	};
	const char *group = NULL, *valence = NULL;
	int got, option;
	while ((got = cli_next_option(context, options, &option, err)) == 1)
		if (option == 'g')
			group = optarg;
		else
			valence = optarg;
	if (got < 0 || cli_require_operands(context, 1, 1, err))
		return err->status;
	if (group == NULL || valence == NULL)
		return error_set(err, OLHAR_USAGE,
				 "missing %s (usage: olhar %s)",
				 group == NULL ? "--group G" : "--valence V",
				 context->entry->usage);
	struct db *db;
	if (cli_open_database(context, false, false, &db, err))
		return err->status;
	int status = db_emotion_add(db, cli_operands(context)[0], group, valence,
				    err);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_emotion_add_entry = {
	"emotion", "add", "emotion add NAME --group G --valence V",
	"add an affective state to the vocabulary",
	"NAME is the new state's name: lower-case letters, digits and '-'.\n\n"
	"  --group G     its OCC group (e.g. well-being, attribution), or basic,\n"
	"                observed\n"
	"  --valence V   positive, negative or neutral\n\n"
	"Example:\n"
	"  olhar emotion add boredom --group observed --valence negative\n",
	emotion_add_exec,
};

/* olhar emotion alias: another name for a state. */
static int emotion_alias_exec(struct cli_context *context,
			      struct olhar_error *err)
{
	if (cli_no_options(context, err) || cli_require_operands(context, 2, 2, err))
		return err->status;
	struct db *db;
	if (cli_open_database(context, false, false, &db, err))
		return err->status;
	char **words = cli_operands(context);
	int status = db_emotion_alias(db, words[0], words[1], err);
	db_close(db);
	return status;
}

const struct cmd_entry cmd_emotion_alias_entry = {
	"emotion", "alias", "emotion alias ALIAS NAME",
	"let ALIAS name the affective state NAME too",
	"Observations, imports and filters may then write ALIAS for NAME (in any\n"
	"case, with or without accents). NAME may itself be an alias.\n\n"
	"Example:\n"
	"  olhar emotion alias Tédio boredom\n",
	emotion_alias_exec,
};
