/*
 * study/internal.h: what the study module's files share.
 */
#ifndef OLHAR_STUDY_INTERNAL_H
#define OLHAR_STUDY_INTERNAL_H

#include "study/study.h"

struct db_study;

/* The session pages' script (study/page_script.c), line by line, NULL
 * last. */
extern const char *const study_page_script[];

/* The name of the marker file study_make leaves in its folder, listing
 * the files it wrote (so that a later make may replace them). */
#define STUDY_MARKER ".olhar-study"

/* The first line of an answers file's checksum text and its format
 * name (docs/study.md, "The answers file"). The pages write version 2
 * (answers with their response times, "ms"); import reads version 1 too,
 * the files of pages made before, whose answers have no time. */
#define STUDY_ANSWERS_FORMAT "olhar-study-answers"
#define STUDY_ANSWERS_VERSION 2
#define STUDY_ANSWERS_FIRST_VERSION 1

/* The longest response time import takes, in ms (about 31 years: any a
 * clock gives; olhar's own bound, to keep it an exact whole number). */
#define STUDY_MAX_RESPONSE_MS 1e12

/* Opens the database for a study command (created when missing and
 * create is true); *notice as in struct study_made. */
int study_open_database(const char *database_path, bool create, bool read_only,
			struct db **db, char **notice, struct olhar_error *err);

/* The study called name (NULL: the only one) of the open database into
 * *row (db_study_free); none is OLHAR_INVALID saying which the database
 * holds, or how to make one (database_path names it). */
int study_find_recorded(struct db *db, const char *database_path,
			const char *name, struct db_study *row,
			struct olhar_error *err);

/* Opens the database read-only and finds the study called name (NULL:
 * the only one) as study_find_recorded does; on success the caller
 * closes *db and frees *row (db_study_free) and *notice. */
int study_open_recorded(const char *database_path, const char *name,
			struct db **db, struct db_study *row, char **notice,
			struct olhar_error *err);

/*
 * A scene's clip as the study file writes it (study/clip.c): returns the
 * real path of the file (a new string) and sets *extension to its copy's
 * extension (".mp4", ".png", ...: a static string) when it is a regular
 * file under folder, reached without ".." and without leaving folder
 * through a link, and a video or an image by its first bytes; otherwise
 * returns NULL with *problem saying why (a new string).
 */
char *study_clip_resolve(const char *folder, const char *written,
			 const char **extension, char **problem);

/* Copies the clip at source (as study_clip_resolve returned it) to to,
 * atomically, with permissions no wider than the source's; checks again
 * that it is a regular file and a video or an image. *copied gets a
 * notice of what was copied (a new string). */
int study_clip_copy(const char *source, const char *to, char **copied,
		    struct olhar_error *err);

#endif
