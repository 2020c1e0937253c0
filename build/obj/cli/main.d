build/obj/cli/main.o: cli/main.c cli/cli.h base/base.h
cli/cli.h:
base/base.h:
