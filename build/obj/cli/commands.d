build/obj/cli/commands.o: cli/commands.c cli/cli.h base/base.h
cli/cli.h:
base/base.h:
