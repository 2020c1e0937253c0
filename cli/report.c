/*
 * What a command tells the user on standard error besides its result: the
 * notices ("olhar: TEXT") and the problems of an input it lists one a line
 * before it returns the error that sums them up. Every such line goes
 * through here; the error itself only cli/main.c prints, once.
 */
#include <stdarg.h>
#include <stdio.h>

#include "cli/cli.h"

void cli_notice(const char *notice)
{
	if (notice)
		fprintf(stderr, "olhar: %s\n", notice);
}

void cli_notice_printf(const char *format, ...)
{
	char notice[sizeof ((struct olhar_error *)0)->message];
	va_list args;
	va_start(args, format);
	vsnprintf(notice, sizeof notice, format, args);
	va_end(args);
	cli_notice(notice);
}

void cli_problem(const char *problem)
{
	fprintf(stderr, "%s\n", problem);
}
