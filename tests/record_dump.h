/*
 * A readable dump of the records the CSV and JSON readers give, for the
 * reader tests to compare with expected text.
 */
#ifndef OLHAR_TEST_RECORD_DUMP_H
#define OLHAR_TEST_RECORD_DUMP_H

#include "annotate/annotate.h"

/* An annotate_record_fn: appends to the strbuf data one line per record,
 * "L<line> #<item>", each given column as " name=[value]" and each
 * problem as " !problem". */
int record_dump(const struct annotate_record *record, void *data);

#endif
