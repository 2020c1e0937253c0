build/obj/cli/cmd_help.o: cli/cmd_help.c cli/cli.h base/base.h
cli/cli.h:
base/base.h:
