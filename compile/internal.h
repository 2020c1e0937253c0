/*
 * compile/internal.h: what the files of compile/ share among themselves.
 * Private to the module: other modules include compile/compile.h only.
 */
#ifndef OLHAR_COMPILE_INTERNAL_H
#define OLHAR_COMPILE_INTERNAL_H

#include "compile/compile.h"

/*
 * Reads the database into tally: every film's style, then every
 * observation (deleted ones too, counted as deleted) in id order, then
 * finishes the tally. Returns OLHAR_OK, or the database's status with err
 * set (the tally is then left unfinished). The tally stays the caller's.
 * compile and coverage both count this way (compile/tally.c).
 */
int compile_tally_read(struct db *db, struct compile_tally *tally,
		       struct olhar_error *err);

#endif
