/*
 * schema: the SQL migrations of the olhar database, compiled into the
 * binary from schema/NNN_*.sql (see mk/embed-schema.sh).
 */
#ifndef OLHAR_SCHEMA_H
#define OLHAR_SCHEMA_H

/* One migration: its file name and its SQL text, applied in one transaction. */
struct schema_migration {
	const char *name;
	const char *sql;
};

/* The migrations in order; migration i brings user_version from i to i + 1. */
extern const struct schema_migration schema_migrations[];
extern const int schema_migration_count;

#endif
