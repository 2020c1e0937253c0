/*
 * compile_run: the compiler against a database (compile.h, layer 3).
 *
 * One write transaction holds the whole run: read the films and the
 * observations, choose the states, derive each one and check its GDL text
 * with gdl_load, then
 *
 *   1. write every GDL file to a temporary beside its final name;
 *   2. replace the compiled rows (authored ones are never touched);
 *   3. rename the temporaries into place, remembering what each replaced;
 *   4. commit.
 *
 * A failure before 4 rolls the transaction back, removes the temporaries
 * and puts back the files already renamed, so the previous compiled
 * database and files stay as they were.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "compile/internal.h"

/* One state being compiled, and what its installation replaced. */
struct compile_item {
	const struct compile_state *state;
	struct compile_derivation derivation;
	char *text;                  /* the GDL file */
	char *path;                  /* out_dir/NAME.gdl, or NULL */
	struct atomic_file file;     /* its temporary, while staged */
	bool staged, installed;
	char *previous;              /* the file it replaced, or NULL */
	size_t previous_length;
};

/* Everything one run holds. */
struct compile_job {
	struct db *db;
	const struct compile_options *options;
	struct compile_tally *tally;
	struct compile_item *items;
	size_t item_count;
};

void compile_report_free(struct compile_report *report)
{
	for (size_t i = 0; i < report->done_count; i++) {
		free(report->done[i].emotion);
		free(report->done[i].behaviour);
		free(report->done[i].path);
	}
	free(report->done);
	for (size_t i = 0; i < report->skipped_count; i++)
		free(report->skipped[i].emotion);
	free(report->skipped);
	memset(report, 0, sizeof *report);
}

/* ---- choosing the states ---- */

/* Adds a state to the job's items. */
static void add_item(struct compile_job *job, const struct compile_state *state)
{
	job->items = xrealloc(job->items, (job->item_count + 1) * sizeof *job->items);
	struct compile_item *item = &job->items[job->item_count++];
	memset(item, 0, sizeof *item);
	item->state = state;
}

/* Appends why a state cannot be compiled, or nothing when it can. */
static bool append_shortfall(struct strbuf *buf, const char *name,
			     const struct compile_state *state, long minimum)
{
	int64_t live = state ? state->observations : 0;
	int64_t deleted = state ? state->deleted : 0;
	if (live >= minimum)
		return false;
	if (buf->length)
		strbuf_append(buf, "; ");
	if (live == 0 && deleted == 0)
		strbuf_printf(buf, "--emotion %s: no observations", name);
	else if (live == 0)
		strbuf_printf(buf, "--emotion %s: no live observations (all %lld deleted)",
			      name, (long long)deleted);
	else
		strbuf_printf(buf, "--emotion %s: %lld live observation%s, fewer than "
			      "--min-obs %ld", name, (long long)live, live == 1 ? "" : "s",
			      minimum);
	return true;
}

/* The states named by --emotion, each of which must have enough. */
static int choose_named(struct compile_job *job, struct olhar_error *err)
{
	struct strbuf problems = {0};
	for (size_t i = 0; i < job->options->emotion_count; i++) {
		const char *name = job->options->emotions[i];
		bool repeated = false;
		for (size_t j = 0; j < i; j++)
			repeated = repeated || strcmp(job->options->emotions[j], name) == 0;
		if (repeated)
			continue;
		const struct compile_state *state = compile_tally_find(job->tally, name);
		if (!append_shortfall(&problems, name, state, job->options->min_observations))
			add_item(job, state);
	}
	int status = OLHAR_OK;
	if (problems.length)
		status = error_set(err, OLHAR_INVALID, "nothing compiled: %s", problems.data);
	strbuf_free(&problems);
	return status;
}

/* Every state with enough live observations; the others are skipped. */
static int choose_all(struct compile_job *job, struct compile_report *report,
		      struct olhar_error *err)
{
	int64_t live = 0, deleted = 0;
	const struct compile_state *most = NULL;
	size_t count = compile_tally_state_count(job->tally);
	for (size_t i = 0; i < count; i++) {
		const struct compile_state *state = compile_tally_state(job->tally, i);
		live += state->observations;
		deleted += state->deleted;
		if (most == NULL || state->observations > most->observations)
			most = state;
		if (state->observations >= job->options->min_observations) {
			add_item(job, state);
			continue;
		}
		report->skipped = xrealloc(report->skipped, (report->skipped_count + 1) *
								    sizeof *report->skipped);
		struct compile_skipped *skipped = &report->skipped[report->skipped_count++];
		skipped->emotion = xstrdup(state->emotion);
		skipped->observations = state->observations;
		skipped->deleted = state->deleted;
	}
	if (live == 0 && deleted == 0)
		return error_set(err, OLHAR_INVALID,
				 "nothing to compile: the database has no observations; "
				 "add some with 'olhar annotate add' or 'olhar annotate import'");
	if (live == 0)
		return error_set(err, OLHAR_INVALID,
				 "nothing to compile: all %lld observations are deleted "
				 "('olhar annotate restore ID' brings one back)",
				 (long long)deleted);
	if (job->item_count == 0)
		return error_set(err, OLHAR_INVALID,
				 "nothing to compile: no affective state has --min-obs %ld "
				 "live observations; the most is %lld (%s)",
				 job->options->min_observations, (long long)most->observations,
				 most->emotion);
	return OLHAR_OK;
}

/* ---- deriving ---- */

/* Derives every item and checks that its text loads as GDL. */
static int derive_items(struct compile_job *job, struct olhar_error *err)
{
	for (size_t i = 0; i < job->item_count; i++) {
		struct compile_item *item = &job->items[i];
		compile_derive(item->state, job->options->behaviour, &item->derivation);
		struct strbuf text = {0};
		compile_gdl_text(item->state, &item->derivation, &text);
		item->text = strbuf_take(&text);
		struct gdl_document document;
		struct gdl_problems problems = { 0 };
		struct olhar_error check;
		error_clear(&check);
		int status = gdl_load(item->state->emotion, item->text, strlen(item->text),
				      1u << GDL_DOCUMENT_EXPRESSION, &document, &problems,
				      &check);
		gdl_problems_free(&problems);
		if (status != OLHAR_OK)
			return error_set(err, OLHAR_INVALID,
					 "the expression compiled for '%s' does not pass "
					 "the GDL check: %s",
					 item->state->emotion, check.message);
		gdl_document_free(&document);
	}
	return OLHAR_OK;
}

/* ---- files ---- */

/* Creates dir and its missing parents. */
static int make_directory(const char *dir, struct olhar_error *err)
{
	char *path = xstrdup(dir);
	int status = OLHAR_OK;
	for (char *p = path + 1; status == OLHAR_OK; p++) {
		bool end = *p == '\0';
		if (*p != '/' && !end)
			continue;
		*p = '\0';
		if (mkdir(path, 0777) != 0 && errno != EEXIST)
			status = error_set(err, OLHAR_IO, "--out-dir %s: cannot create %s: %s",
					   dir, path, strerror(errno));
		if (end)
			break;
		*p = '/';
	}
	free(path);
	struct stat info;
	if (status == OLHAR_OK && (stat(dir, &info) != 0 || !S_ISDIR(info.st_mode)))
		status = error_set(err, OLHAR_IO, "--out-dir %s: not a directory", dir);
	return status;
}

/* Writes every item's text to its temporary file. */
static int stage_files(struct compile_job *job, struct olhar_error *err)
{
	if (make_directory(job->options->out_dir, err))
		return err->status;
	for (size_t i = 0; i < job->item_count; i++) {
		struct compile_item *item = &job->items[i];
		struct strbuf path = {0};
		strbuf_printf(&path, "%s/%s.gdl", job->options->out_dir, item->state->emotion);
		item->path = strbuf_take(&path);
		if (atomic_file_open(&item->file, item->path, err))
			return err->status;
		item->staged = true;
		size_t length = strlen(item->text);
		if (fwrite(item->text, 1, length, item->file.stream) != length ||
		    fflush(item->file.stream) != 0)
			return error_set(err, OLHAR_IO, "%s: cannot write: %s", item->path,
					 strerror(errno));
	}
	return OLHAR_OK;
}

/* Remembers the regular file an item is about to replace. */
static void remember_previous(struct compile_item *item)
{
	struct stat info;
	if (stat(item->path, &info) != 0 || !S_ISREG(info.st_mode))
		return;
	if (file_read_all(item->path, 0, &item->previous, &item->previous_length, NULL))
		item->previous = NULL;
}

/* Puts back what an installed item replaced (or removes it when it was
 * new). Returns false when that failed. */
static bool restore_item(struct compile_item *item)
{
	if (item->previous == NULL)
		return unlink(item->path) == 0;
	struct atomic_file file;
	if (atomic_file_open(&file, item->path, NULL))
		return false;
	if (fwrite(item->previous, 1, item->previous_length, file.stream) !=
	    item->previous_length) {
		atomic_file_abort(&file);
		return false;
	}
	return atomic_file_commit(&file, NULL) == OLHAR_OK;
}

/* Undoes the files: removes temporaries, restores installed ones. Adds to
 * err's message that they were left as they were, or which could not be
 * put back. */
static void undo_files(struct compile_job *job, struct olhar_error *err)
{
	struct strbuf unrestored = {0};
	bool touched = false;
	for (size_t i = 0; i < job->item_count; i++) {
		struct compile_item *item = &job->items[i];
		touched = touched || item->staged || item->installed;
		if (item->staged)
			atomic_file_abort(&item->file);
		item->staged = false;
		if (item->installed && !restore_item(item))
			strbuf_printf(&unrestored, "%s%s", unrestored.length ? ", " : "",
				      item->path);
		item->installed = false;
	}
	if (touched && err) {
		struct strbuf message = {0};
		if (unrestored.length)
			strbuf_printf(&message, "%s; the database was left as it was, but "
				      "could not put back %s", err->message, unrestored.data);
		else
			strbuf_printf(&message, "%s; the database and the files in %s were "
				      "left as they were", err->message, job->options->out_dir);
		error_set(err, err->status, "%s", message.data);
		strbuf_free(&message);
	}
	strbuf_free(&unrestored);
}

/* Renames every temporary into place. */
static int install_files(struct compile_job *job, struct olhar_error *err)
{
	for (size_t i = 0; i < job->item_count; i++) {
		struct compile_item *item = &job->items[i];
		remember_previous(item);
		item->staged = false;
		if (atomic_file_commit(&item->file, err))
			return err->status;
		item->installed = true;
	}
	return OLHAR_OK;
}

/* ---- the database ---- */

/* The current UTC time, ISO 8601, into out. */
static void now_utc(char out[32])
{
	time_t now = time(NULL);
	struct tm parts;
	gmtime_r(&now, &parts);
	strftime(out, 32, "%Y-%m-%dT%H:%M:%SZ", &parts);
}

/* Replaces the compiled rows by the items' expressions and parameters. */
static int store_items(struct compile_job *job, struct olhar_error *err)
{
	if (job->options->emotion_count == 0 && db_compiled_clear(job->db, err))
		return err->status;
	char compiled_at[32];
	now_utc(compiled_at);
	for (size_t i = 0; i < job->item_count; i++) {
		struct compile_item *item = &job->items[i];
		struct strbuf statistics = {0};
		compile_append_statistics(&statistics, item->state, &item->derivation,
					  compiled_at);
		struct db_expression expression = { 0 };
		expression.name = (char *)item->state->emotion;
		expression.source = DB_SOURCE_COMPILED;
		expression.gdl = item->text;
		expression.statistics = statistics.data;
		int status = db_expression_put(job->db, &expression, err);
		strbuf_free(&statistics);
		if (status)
			return status;
		struct db_behaviour_params params;
		compile_behaviour_params(item->state, &item->derivation, &params);
		status = db_behaviour_params_put(job->db, &params, err);
		db_behaviour_params_free(&params);
		if (status)
			return status;
	}
	return OLHAR_OK;
}

/* Fills the report's compiled entries. */
static void report_done(const struct compile_job *job, struct compile_report *report)
{
	report->done = xcalloc(job->item_count + 1, sizeof *report->done);
	report->done_count = job->item_count;
	for (size_t i = 0; i < job->item_count; i++) {
		const struct compile_item *item = &job->items[i];
		struct compile_done *done = &report->done[i];
		done->emotion = xstrdup(item->state->emotion);
		done->observations = item->state->observations;
		done->rule = item->derivation.rule;
		done->rule_support = item->derivation.rule_support;
		struct strbuf tuple = {0};
		gdl_emit_behaviour(&item->derivation.expression.behaviour, &tuple);
		done->behaviour = strbuf_take(&tuple);
		done->path = item->path ? xstrdup(item->path) : NULL;
	}
}

/* The steps of a run inside its transaction, up to the commit. */
static int run_steps(struct compile_job *job, struct compile_report *report,
		     struct olhar_error *err)
{
	if (compile_tally_read(job->db, job->tally, err))
		return err->status;
	int status = job->options->emotion_count ? choose_named(job, err)
						 : choose_all(job, report, err);
	if (status || derive_items(job, err))
		return err->status;
	if (job->options->out_dir && stage_files(job, err))
		return err->status;
	if (store_items(job, err))
		return err->status;
	if (job->options->out_dir && install_files(job, err))
		return err->status;
	return db_commit(job->db, err);
}

/* Frees a job's items and tally. */
static void job_free(struct compile_job *job)
{
	for (size_t i = 0; i < job->item_count; i++) {
		free(job->items[i].text);
		free(job->items[i].path);
		free(job->items[i].previous);
	}
	free(job->items);
	compile_tally_free(job->tally);
}

int compile_run(struct db *db, const struct compile_options *options,
		struct compile_report *report, struct olhar_error *err)
{
	memset(report, 0, sizeof *report);
	if (options->min_observations < 1)
		return error_set(err, OLHAR_INVALID,
				 "--min-obs %ld: a state needs at least 1 observation "
				 "to be compiled", options->min_observations);
	struct compile_job job = { db, options, compile_tally_new(), NULL, 0 };
	int status = db_begin(db, err);
	if (status == OLHAR_OK) {
		status = run_steps(&job, report, err);
		if (status != OLHAR_OK) {
			db_rollback(db);
			undo_files(&job, err);
		}
	}
	if (status == OLHAR_OK)
		report_done(&job, report);
	else
		compile_report_free(report);
	job_free(&job);
	return status;
}
