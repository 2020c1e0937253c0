/*
 * olhar generate STORYBOARD: plays a storyboard through the generator and
 * writes the MPEG-4 FAP animation, and on request a per-frame trace and a
 * per-saccade events file (DESIGN.md §8, docs/generate.md).
 *
 * The storyboard's affective-state names are resolved here, not in
 * generate/: first DIR/NAME.gdl of --gdl-dir, then the database's authored
 * expression, then its compiled one (an alias such as "sad" is resolved to
 * its state, "sadness", through the database). Every output file is written
 * to a temporary name and renamed only when the whole animation is done.
 *
 * Other commands that play a storyboard (preview, plot) reuse
 * cli_generate_prepare, declared in cli/cli.h.
 */
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "db/db.h"
#include "gdl/gdl.h"
#include "generate/generate.h"

/* The longest storyboard generate plays: 240 hours at 25 fps. */
#define CLI_MAX_STORYBOARD_FRAMES (240LL * 3600 * GENERATOR_STORYBOARD_FPS)

/* Check the output streams for errors this often (frames). */
#define CHECK_EVERY_FRAMES 4096

/* ---- resolving state names ---- */

/* Where states are looked up: the folder of GDL files, then the database
 * (opened on first need, read-only). */
struct name_lookup {
	const char *gdl_dir;        /* NULL: none */
	const char *database_path;
	struct db *db;
	bool db_tried;
	bool db_missing;
};

/* Appends the first of a load's problems to err with a count of the rest. */
static int load_failed(struct gdl_problems *problems, struct olhar_error *err)
{
	if (problems->count > 1) {
		char first[sizeof err->message];
		snprintf(first, sizeof first, "%s", err->message);
		error_set(err, err->status, "%s (and %zu more problems; "
			  "'olhar gdl check' lists them)",
			  first, problems->count - 1);
	}
	gdl_problems_free(problems);
	return err->status;
}

/* Loads the expression file at path into *expression. */
static int load_expression_file(const char *path,
				struct gdl_expression *expression,
				struct olhar_error *err)
{
	struct gdl_document document;
	struct gdl_problems problems = { 0 };
	if (gdl_load_file(path, 1u << GDL_DOCUMENT_EXPRESSION, &document,
			  &problems, err))
		return load_failed(&problems, err);
	*expression = document.expression;
	gdl_document_free(&document);
	gdl_problems_free(&problems);
	return OLHAR_OK;
}

/* Looks for DIR/NAME.gdl; *found says whether it exists. */
static int try_gdl_dir(const struct name_lookup *lookup, const char *name,
		       struct gdl_expression *expression, bool *found,
		       struct olhar_error *err)
{
	*found = false;
	if (lookup->gdl_dir == NULL || strchr(name, '/') || name[0] == '.')
		return OLHAR_OK;
	struct strbuf path = { 0 };
	strbuf_printf(&path, "%s/%s.gdl", lookup->gdl_dir, name);
	int status = OLHAR_OK;
	if (access(path.data, F_OK) == 0) {
		*found = true;
		status = load_expression_file(path.data, expression, err);
	}
	strbuf_free(&path);
	return status;
}

/* Opens the database the first time it is needed; a missing file is no
 * error here (the name is then unknown), a broken one is. */
static int lookup_database(struct name_lookup *lookup, struct olhar_error *err)
{
	if (lookup->db_tried)
		return OLHAR_OK;
	lookup->db_tried = true;
	if (access(lookup->database_path, F_OK) != 0) {
		lookup->db_missing = true;
		return OLHAR_OK;
	}
	return db_open(lookup->database_path, false, true, &lookup->db, err);
}

/* Loads the database's expression of canonical, authored first. */
static int try_database(struct name_lookup *lookup, const char *canonical,
			struct gdl_expression *expression, bool *found,
			struct olhar_error *err)
{
	static const enum db_expression_source order[2] = { DB_SOURCE_AUTHORED,
							    DB_SOURCE_COMPILED };
	*found = false;
	for (int i = 0; i < 2 && !*found; i++) {
		struct db_expression stored;
		if (db_expression_get(lookup->db, canonical, order[i], &stored,
				      found, err))
			return err->status;
		if (!*found)
			continue;
		struct strbuf label = { 0 };
		strbuf_printf(&label, "%s (%s expression in %s)", canonical,
			      order[i] == DB_SOURCE_AUTHORED ? "authored" : "compiled",
			      lookup->database_path);
		struct gdl_document document;
		struct gdl_problems problems = { 0 };
		int status = gdl_load(label.data, stored.gdl, strlen(stored.gdl),
				      1u << GDL_DOCUMENT_EXPRESSION, &document,
				      &problems, err);
		strbuf_free(&label);
		db_expression_free(&stored);
		if (status)
			return load_failed(&problems, err);
		*expression = document.expression;
		gdl_document_free(&document);
		gdl_problems_free(&problems);
	}
	return OLHAR_OK;
}

/* A growing list of candidate names for a suggestion. */
struct candidates {
	char **names;
	size_t count;
};

/* Adds a copy of name to the list. */
static void candidates_add(struct candidates *list, const char *name)
{
	list->names = xrealloc(list->names, (list->count + 1) * sizeof *list->names);
	list->names[list->count++] = xstrdup(name);
}

/* db_expression_each visitor: adds the expression's name. */
static int add_expression_name(const struct db_expression *expression,
			       void *data)
{
	candidates_add(data, expression->name);
	return OLHAR_OK;
}

/* Collects what could have been meant: the behaviours, the files of
 * --gdl-dir and the database's expressions. */
static void collect_candidates(struct name_lookup *lookup,
			       struct candidates *list)
{
	for (int kind = 0; kind < GDL_BEHAVIOUR_KIND_COUNT; kind++)
		candidates_add(list,
			       gdl_behaviour_name((enum gdl_behaviour_kind)kind));
	DIR *folder = lookup->gdl_dir ? opendir(lookup->gdl_dir) : NULL;
	struct dirent *entry;
	while (folder && (entry = readdir(folder)) != NULL) {
		size_t length = strlen(entry->d_name);
		if (length > 4 && strcmp(entry->d_name + length - 4, ".gdl") == 0) {
			char *base = xstrdup(entry->d_name);
			base[length - 4] = '\0';
			candidates_add(list, base);
			free(base);
		}
	}
	if (folder)
		closedir(folder);
	if (lookup->db) {
		struct olhar_error ignored;
		db_expression_each(lookup->db, add_expression_name, list, &ignored);
	}
}

/* The error for a name found nowhere, with where it was looked for and
 * the nearest name that would have played. */
static int unknown_state(struct name_lookup *lookup, const char *name,
			 struct olhar_error *err)
{
	struct strbuf message = { 0 };
	strbuf_printf(&message, "unknown state '%s'", name);
	struct candidates list = { 0 };
	collect_candidates(lookup, &list);
	suggestion_append(&message, name, (const char *const *)list.names,
			  list.count);
	strbuf_append(&message, " (looked in ");
	if (lookup->gdl_dir)
		strbuf_printf(&message, "--gdl-dir %s and ", lookup->gdl_dir);
	if (lookup->db_missing)
		strbuf_printf(&message, "no database: %s does not exist)",
			      lookup->database_path);
	else
		strbuf_printf(&message, "the expressions of %s)",
			      lookup->database_path);
	for (size_t i = 0; i < list.count; i++)
		free(list.names[i]);
	free(list.names);
	error_set(err, OLHAR_INVALID, "%s", message.data);
	strbuf_free(&message);
	return OLHAR_INVALID;
}

/* generator_resolver callback: finds the expression of a state name. */
static int resolve_state(void *data, const char *name, bool explicit_state,
			 struct gdl_expression *expression,
			 struct olhar_error *err)
{
	(void)explicit_state; /* a state either way; the loader decided */
	struct name_lookup *lookup = data;
	bool found;
	if (try_gdl_dir(lookup, name, expression, &found, err) || found)
		return err->status;
	if (lookup_database(lookup, err))
		return err->status;
	if (lookup->db == NULL)
		return unknown_state(lookup, name, err);
	char *canonical = NULL;
	struct olhar_error unknown;
	if (db_emotion_resolve(lookup->db, name, &canonical, &unknown))
		return unknown_state(lookup, name, err);
	int status = OLHAR_OK;
	if (strcmp(canonical, name) != 0)
		status = try_gdl_dir(lookup, canonical, expression, &found, err);
	if (status == OLHAR_OK && !found)
		status = try_database(lookup, canonical, expression, &found, err);
	free(canonical);
	if (status == OLHAR_OK && !found)
		status = unknown_state(lookup, name, err);
	return status;
}

/* ---- preparing a generator ---- */

/* The FAP file's NAME: the storyboard file's base name without ".gdl". */
static char *animation_name(const char *storyboard_path)
{
	if (strcmp(storyboard_path, "-") == 0)
		return xstrdup("storyboard");
	const char *slash = strrchr(storyboard_path, '/');
	char *name = xstrdup(slash ? slash + 1 : storyboard_path);
	size_t length = strlen(name);
	if (length > 4 && strcmp(name + length - 4, ".gdl") == 0)
		name[length - 4] = '\0';
	return name;
}

/* Loads the face profile of --face (NULL: the default) into *face. */
static int load_face(const char *face_path, struct gdl_document *document,
		     bool *loaded, struct olhar_error *err)
{
	*loaded = false;
	if (face_path == NULL)
		return OLHAR_OK;
	struct gdl_problems problems = { 0 };
	if (gdl_load_file(face_path, 1u << GDL_DOCUMENT_FACE, document,
			  &problems, err))
		return load_failed(&problems, err);
	gdl_problems_free(&problems);
	*loaded = true;
	return OLHAR_OK;
}

/* Loads and checks the storyboard file. */
static int load_storyboard(const char *storyboard_path,
			   struct gdl_document *document,
			   struct olhar_error *err)
{
	struct gdl_problems problems = { 0 };
	if (gdl_load_file(storyboard_path, 1u << GDL_DOCUMENT_STORYBOARD,
			  document, &problems, err))
		return load_failed(&problems, err);
	gdl_problems_free(&problems);
	long long frames;
	if (generator_storyboard_frames(&document->storyboard,
					CLI_MAX_STORYBOARD_FRAMES, &frames, err)) {
		char message[sizeof err->message];
		snprintf(message, sizeof message, "%s", err->message);
		error_set(err, OLHAR_INVALID, "%s: %s", storyboard_path, message);
		gdl_document_free(document);
		return OLHAR_INVALID;
	}
	return OLHAR_OK;
}

/*
 * Loads the storyboard (and the face profile of face_path, when not NULL),
 * creates a generator and pushes every action, resolving state names in
 * gdl_dir (may be NULL) and the database at database_path. On success the
 * caller owns *generator (generator_free) and *name (free), the animation's
 * name for a FAP header.
 */
int cli_generate_prepare(const char *storyboard_path, const char *gdl_dir,
			 const char *face_path, const char *database_path,
			 int fps, uint64_t seed, double blink_jitter,
			 generator_event_callback on_event, void *event_data,
			 struct generator **generator, char **name,
			 struct olhar_error *err)
{
	*generator = NULL;
	*name = NULL;
	struct gdl_document face, storyboard;
	bool face_loaded;
	if (load_face(face_path, &face, &face_loaded, err))
		return err->status;
	if (load_storyboard(storyboard_path, &storyboard, err)) {
		if (face_loaded)
			gdl_document_free(&face);
		return err->status;
	}
	struct generator_options options = { fps, blink_jitter, on_event,
					      event_data };
	int status = generator_create(face_loaded ? &face.face : NULL, seed,
				      &options, generator, err);
	struct name_lookup lookup = { gdl_dir, database_path, NULL, false, false };
	struct generator_resolver resolver = { resolve_state, &lookup };
	if (status == OLHAR_OK) {
		status = generator_push_storyboard(*generator, &storyboard.storyboard,
						   &resolver, err);
		/* Name the file, as the storyboard's other errors do. */
		if (status != OLHAR_OK) {
			struct olhar_error action = *err;
			error_set(err, action.status, "%s: %s", storyboard_path,
				  action.message);
		}
	}
	if (lookup.db)
		db_close(lookup.db);
	gdl_document_free(&storyboard);
	if (face_loaded)
		gdl_document_free(&face);
	if (status != OLHAR_OK) {
		generator_free(*generator);
		*generator = NULL;
		return status;
	}
	*name = animation_name(storyboard_path);
	return OLHAR_OK;
}

/* ---- writing ---- */

/* The three output files; a NULL path is not written. */
struct outputs {
	struct atomic_file fap, trace, events;
	bool has_trace, has_events;
};

/* Fails when path names an existing folder: its rename would fail only
 * after the other outputs were already in place. */
static int refuse_folder(const char *path, struct olhar_error *err)
{
	struct stat info;
	if (path && strcmp(path, "-") != 0 && stat(path, &info) == 0 &&
	    S_ISDIR(info.st_mode))
		return error_set(err, OLHAR_IO,
				 "%s: is a folder; give the output a file name",
				 path);
	return OLHAR_OK;
}

/* Opens every output; on failure closes and removes what was opened. */
static int outputs_open(struct outputs *outputs, const char *fap_path,
			const char *trace_path, const char *events_path,
			struct olhar_error *err)
{
	memset(outputs, 0, sizeof *outputs);
	if (refuse_folder(fap_path, err) || refuse_folder(trace_path, err) ||
	    refuse_folder(events_path, err))
		return err->status;
	if (atomic_file_open(&outputs->fap, fap_path, err))
		return err->status;
	if (trace_path) {
		if (atomic_file_open(&outputs->trace, trace_path, err)) {
			atomic_file_abort(&outputs->fap);
			return err->status;
		}
		outputs->has_trace = true;
	}
	if (events_path) {
		if (atomic_file_open(&outputs->events, events_path, err)) {
			atomic_file_abort(&outputs->fap);
			if (outputs->has_trace)
				atomic_file_abort(&outputs->trace);
			return err->status;
		}
		outputs->has_events = true;
	}
	return OLHAR_OK;
}

/* Removes every temporary output: nothing is left half-written. */
static void outputs_abort(struct outputs *outputs)
{
	atomic_file_abort(&outputs->fap);
	if (outputs->has_trace)
		atomic_file_abort(&outputs->trace);
	if (outputs->has_events)
		atomic_file_abort(&outputs->events);
}

/* Checks every output stream; the first failure fills err. */
static int outputs_check(struct outputs *outputs, struct olhar_error *err)
{
	if (generator_stream_check(outputs->fap.stream, outputs->fap.path, err))
		return err->status;
	if (outputs->has_trace &&
	    generator_stream_check(outputs->trace.stream, outputs->trace.path, err))
		return err->status;
	if (outputs->has_events &&
	    generator_stream_check(outputs->events.stream, outputs->events.path,
				   err))
		return err->status;
	return OLHAR_OK;
}

/* Renames every output into place, the animation last. */
static int outputs_commit(struct outputs *outputs, struct olhar_error *err)
{
	if (outputs->has_events && atomic_file_commit(&outputs->events, err)) {
		outputs->has_events = false;
		outputs_abort(outputs);
		return err->status;
	}
	outputs->has_events = false;
	if (outputs->has_trace && atomic_file_commit(&outputs->trace, err)) {
		outputs->has_trace = false;
		outputs_abort(outputs);
		return err->status;
	}
	outputs->has_trace = false;
	return atomic_file_commit(&outputs->fap, err);
}

/* generator_event_callback: one events row per saccade. */
static void write_event(const struct generator_event *event, void *data)
{
	struct outputs *outputs = data;
	if (outputs->has_events)
		events_write_row(outputs->events.stream, event);
}

/* Pulls every frame into the outputs. */
static int write_frames(struct generator *generator, struct outputs *outputs,
			const char *name, int fps, struct olhar_error *err)
{
	fap_write_header(outputs->fap.stream, name, fps,
			 generator_frame_count(generator));
	if (outputs->has_trace)
		trace_write_header(outputs->trace.stream);
	if (outputs->has_events)
		events_write_header(outputs->events.stream);
	struct generator_frame frame;
	while (generator_next_frame(generator, &frame)) {
		fap_write_frame(outputs->fap.stream, &frame);
		if (outputs->has_trace)
			trace_write_frame(outputs->trace.stream, &frame);
		if (frame.index % CHECK_EVERY_FRAMES == 0 &&
		    outputs_check(outputs, err))
			return err->status;
	}
	return outputs_check(outputs, err);
}

/* ---- the command ---- */

/* Parses --blink-jitter (cli.h): a number of seconds, 0 to
 * GENERATOR_MAX_BLINK_JITTER. */
int cli_parse_blink_jitter(const char *text, double *value,
			   struct olhar_error *err)
{
	if (cli_parse_double("--blink-jitter", text, value, err))
		return err->status;
	if (!(*value >= 0.0 && *value <= GENERATOR_MAX_BLINK_JITTER))
		return error_set(err, OLHAR_USAGE,
				 "option '--blink-jitter': %s seconds is out "
				 "of [0, %g]",
				 text, GENERATOR_MAX_BLINK_JITTER);
	return OLHAR_OK;
}

/* What the command line asked for. */
struct generate_arguments {
	const char *output, *gdl_dir, *trace, *events, *face;
	long fps, seed;
	double blink_jitter;
};

/* Reads the options; returns -1 after --help or a bad option (err then
 * holds the status: OK after --help, USAGE otherwise), else a status. */
static int parse_arguments(struct cli_context *context,
			   struct generate_arguments *arguments,
			   struct olhar_error *err)
{
	static const struct option options[] = {
		{ "output", required_argument, NULL, 'o' },
		{ "gdl-dir", required_argument, NULL, 'g' },
		{ "fps", required_argument, NULL, 'f' },
		{ "seed", required_argument, NULL, 's' },
		{ "trace", required_argument, NULL, 't' },
		{ "events", required_argument, NULL, 'e' },
		{ "face", required_argument, NULL, 'F' },
		{ "blink-jitter", required_argument, NULL, 'j' },
		{ 0, 0, 0, 0 },
	};
	*arguments = (struct generate_arguments){ .output = "-", .fps = 25,
						  .seed = 1 };
	int got, option;
	while ((got = cli_next_option(context, options, &option, err)) == 1) {
		int status = OLHAR_OK;
		switch (option) {
		case 'o': arguments->output = optarg; break;
		case 'g': arguments->gdl_dir = optarg; break;
		case 't': arguments->trace = optarg; break;
		case 'e': arguments->events = optarg; break;
		case 'F': arguments->face = optarg; break;
		case 'f':
			status = cli_parse_long("--fps", optarg, GENERATOR_MIN_FPS,
						GENERATOR_MAX_FPS, &arguments->fps,
						err);
			break;
		case 's':
			status = cli_parse_long("--seed", optarg, 0, INT64_MAX,
						&arguments->seed, err);
			break;
		case 'j':
			status = cli_parse_blink_jitter(optarg,
							&arguments->blink_jitter, err);
			break;
		}
		if (status != OLHAR_OK)
			return status;
	}
	if (got < 0)
		return -1;
	return cli_require_operands(context, 1, 1, err);
}

/* Refuses to write two outputs to one file. */
static int check_distinct(const struct generate_arguments *arguments,
			  struct olhar_error *err)
{
	const char *paths[3] = { arguments->output, arguments->trace,
				 arguments->events };
	static const char *const names[3] = { "-o", "--trace", "--events" };
	for (int i = 0; i < 3; i++)
		for (int j = i + 1; j < 3; j++)
			if (paths[i] && paths[j] && strcmp(paths[i], paths[j]) == 0)
				return error_set(err, OLHAR_USAGE,
						 "%s and %s both name '%s'; give "
						 "each output its own file",
						 names[i], names[j], paths[i]);
	return OLHAR_OK;
}

/* olhar generate: prepares the generator, then writes every output. */
static int generate_exec(struct cli_context *context, struct olhar_error *err)
{
	struct generate_arguments arguments;
	int status = parse_arguments(context, &arguments, err);
	if (status < 0)
		return err->status;
	if (status != OLHAR_OK || check_distinct(&arguments, err))
		return err->status;
	const char *storyboard_path = cli_operands(context)[0];
	struct outputs outputs;
	struct generator *generator;
	char *name;
	memset(&outputs, 0, sizeof outputs);
	if (cli_generate_prepare(storyboard_path, arguments.gdl_dir,
				 arguments.face, context->database_path,
				 (int)arguments.fps, (uint64_t)arguments.seed,
				 arguments.blink_jitter, write_event, &outputs,
				 &generator, &name, err))
		return err->status;
	long long frames = generator_frame_count(generator);
	status = outputs_open(&outputs, arguments.output, arguments.trace,
			      arguments.events, err);
	if (status == OLHAR_OK) {
		status = write_frames(generator, &outputs, name, (int)arguments.fps,
				      err);
		if (status == OLHAR_OK)
			status = outputs_commit(&outputs, err);
		else
			outputs_abort(&outputs);
	}
	generator_free(generator);
	free(name);
	if (status == OLHAR_OK && strcmp(arguments.output, "-") != 0)
		fprintf(stderr, "generate: wrote %s: %lld frames at %ld fps "
			"(%.2f s)\n",
			arguments.output, frames, arguments.fps,
			(double)frames / arguments.fps);
	return status;
}

const struct cmd_entry cmd_generate_entry = {
	NULL,
	"generate",
	"generate STORYBOARD [-o OUT.fap] [--gdl-dir DIR] [--fps N] [--seed N] "
	"[--trace FILE.csv] [--events FILE.csv] [--face FILE] "
	"[--blink-jitter J]",
	"play a storyboard: MPEG-4 FAP animation, trace and saccade events",
	"Plays the storyboard file STORYBOARD (a GDL Storyboard = {...}; '-' is\n"
	"standard input) and writes its MPEG-4 FAP 2.1 animation to OUT.fap\n"
	"(default: standard output). Each action's length counts frames at\n"
	"25 fps whatever --fps is; --fps only changes how often the animation\n"
	"is sampled.\n"
	"\n"
	"A state name is looked up as DIR/NAME.gdl of --gdl-dir first, then as\n"
	"the database's authored expression, then its compiled one (aliases\n"
	"such as 'sad' resolve to their state). A behaviour's name always plays\n"
	"the behaviour; { state = \"distress\", N } plays the state.\n"
	"\n"
	"options:\n"
	"  -o, --output OUT.fap  where the animation goes (default '-')\n"
	"  --gdl-dir DIR         folder of expression files NAME.gdl\n"
	"  --fps N               output frame rate, 1..1000 (default 25)\n"
	"  --seed N              random seed, 0..2^63-1 (default 1): the same\n"
	"                        inputs and seed give the same bytes\n"
	"  --trace FILE.csv      one row per frame: time, action, behaviour,\n"
	"                        gaze and head in degrees, blink, every FAP\n"
	"  --events FILE.csv     one row per saccade: target, direction,\n"
	"                        magnitude, from/to, duration, fixation\n"
	"  --face FILE           a face profile (Face = {...}) instead of the\n"
	"                        default one\n"
	"  --blink-jitter J      vary each blink interval by up to +-J seconds\n"
	"                        (0..10, default 0)\n"
	"\n"
	"Every file is written to a temporary name and renamed when complete.\n"
	"docs/generate.md describes the model and every column.\n",
	generate_exec,
};
