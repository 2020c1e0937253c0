build/obj/gen/schema_sql.o: build/gen/schema_sql.c schema/schema.h
schema/schema.h:
