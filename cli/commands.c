/*
 * The command table: every command olhar has, in the order `olhar help`
 * lists them. Each entry is defined in its own cli/cmd_*.c file.
 */
#include "cli/cli.h"

extern const struct cmd_entry cmd_help_entry;
extern const struct cmd_entry cmd_version_entry;
extern const struct cmd_entry cmd_db_init_entry;
extern const struct cmd_entry cmd_db_check_entry;
extern const struct cmd_entry cmd_db_backup_entry;
extern const struct cmd_entry cmd_db_stats_entry;

const struct cmd_entry *const cli_commands[] = {
	&cmd_help_entry,
	&cmd_version_entry,
	&cmd_db_init_entry,
	&cmd_db_check_entry,
	&cmd_db_backup_entry,
	&cmd_db_stats_entry,
	NULL,
};
