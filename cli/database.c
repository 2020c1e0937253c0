/*
 * Opening the database a command works on.
 */
#include <stdio.h>

#include "cli/cli.h"
#include "compile/compile.h"
#include "db/db.h"

int cli_open_database_at(const char *path, bool create, bool read_only,
			 struct db **db, struct olhar_error *err)
{
	int status = db_open(path, create, read_only, db, err);
	if (status == OLHAR_OK)
		cli_notice(db_notice(*db));
	return status;
}

int cli_open_database(const struct cli_context *context, bool create,
		      bool read_only, struct db **db, struct olhar_error *err)
{
	return cli_open_database_at(context->database_path, create, read_only, db,
				    err);
}

/* Prints a notice of what recovery did, in the style of olhar's notes. */
static void print_notice(const char *message, void *data)
{
	(void)data;
	cli_notice(message);
}

const struct compile_notices cli_compile_notices = { print_notice, NULL };

void cli_recover_compiles(const struct cli_context *context)
{
	/* Most databases have nothing to recover: look with a reader first,
	 * so that a command that only reads opens nothing for writing. */
	struct db *db = NULL;
	struct olhar_error err;
	error_clear(&err);
	int64_t pending = 0;
	if (db_open(context->database_path, false, true, &db, &err))
		return;
	cli_notice(db_notice(db)); /* opening first may have upgraded it */
	if (db_journal_count(db, &pending, &err))
		pending = 0;
	db_close(db);
	if (pending == 0)
		return;
	db = NULL;
	int status = db_open(context->database_path, false, false, &db, &err);
	if (status == OLHAR_OK)
		status = compile_recover(db, NULL, &cli_compile_notices, &err);
	if (status != OLHAR_OK)
		cli_notice_printf("an interrupted compile was left as it was: %s",
				  err.message);
	db_close(db);
}
