/*
 * The command table: every command olhar has, in the order `olhar help`
 * lists them. Each entry is defined in its own cli/cmd_*.c file.
 */
#include "cli/cli.h"

extern const struct cmd_entry cmd_help_entry;
extern const struct cmd_entry cmd_version_entry;

const struct cmd_entry *const cli_commands[] = {
	&cmd_help_entry,
	&cmd_version_entry,
	NULL,
};
