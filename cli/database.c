/*
 * Opening the database a command works on.
 */
#include "cli/cli.h"
#include "db/db.h"

int cli_open_database(const struct cli_context *context, bool create,
		      bool read_only, struct db **db, struct olhar_error *err)
{
	return db_open(context->database_path, create, read_only, db, err);
}
