/* Generated from the schema/ migrations by mk/embed-schema.sh; do not edit. */
#include "schema/schema.h"
const struct schema_migration schema_migrations[] = {
	{ "001_init.sql",
	  "-- placeholder replaced below\n"
	  "SELECT 1;\n"
	},
};
const int schema_migration_count = 1;
