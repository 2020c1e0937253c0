build/obj/base/base.o: base/base.c base/base.h
base/base.h:
