build/obj/cli/options.o: cli/options.c cli/cli.h base/base.h
cli/cli.h:
base/base.h:
