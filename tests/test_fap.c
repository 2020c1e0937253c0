/*
 * FAP files as olhar writes them: the strict reader of tests/test_fap_reader.h
 * refuses each broken rule of docs/generate.md, "The FAP file", and accepts every file `olhar
 * generate` writes (the thesis' storyboard, the Appendix C scenes, every
 * behaviour, other frame rates, another face profile); the eye FAPs equal
 * the trace's degrees converted to FAP units; the trace's FAP columns equal
 * the file's; its line of sight is the gaze less the head; the signs
 * follow §8's table.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/generate.h"
#include "tests/harness.h"
#include "tests/test_fap_reader.h"

#define PI 3.14159265358979323846

/* ---- the reader itself ---- */

/* A valid two-frame file masking FAPs 3 and 48. */
static const char valid_file[] =
	"2.1 test 25 2\n"
	"0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 "
	"0 0 0 0 0 0 0 0 0 0 0 0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
	"0 10 -200\n"
	"0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 "
	"0 0 0 0 0 0 0 0 0 0 0 0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
	"1 0 36000\n";

/* Replaces the first `from` in valid_file with `to`; the caller frees. */
static char *mutate(const char *from, const char *to)
{
	const char *at = strstr(valid_file, from);
	assert_non_null(at);
	struct strbuf buf = { 0 };
	strbuf_append_bytes(&buf, valid_file, (size_t)(at - valid_file));
	strbuf_append(&buf, to);
	strbuf_append(&buf, at + strlen(from));
	return strbuf_take(&buf);
}

/* Asserts that text is refused with a problem containing `expected`. */
static void assert_refused(const char *text, const char *expected)
{
	struct fap_file file;
	char problem[256];
	if (fap_read(text, strlen(text), &file, problem, sizeof problem))
		fail_msg("accepted a file that should fail with '%s'", expected);
	if (strstr(problem, expected) == NULL)
		fail_msg("problem '%s' does not say '%s'", problem, expected);
}

static void test_reader_accepts_a_valid_file(void **state)
{
	(void)state;
	struct fap_file file;
	char problem[256];
	assert_true(fap_read(valid_file, strlen(valid_file), &file, problem,
			     sizeof problem));
	assert_string_equal(file.name, "test");
	assert_int_equal(file.fps, 25);
	assert_int_equal(file.frame_count, 2);
	assert_int_equal(file.masked, 2);
	assert_int_equal(file.numbers[0], 3);
	assert_int_equal(file.numbers[1], 48);
	assert_int_equal(fap_file_value(&file, 0, 48), -200);
	assert_int_equal(fap_file_value(&file, 1, 48), 36000);
	fap_file_free(&file);
}

static void test_reader_refuses_each_broken_rule(void **state)
{
	(void)state;
	const struct {
		const char *from, *to, *problem;
	} cases[] = {
		{ "2.1 test", "2.0 test", "version" },
		{ "2.1 test", "2.1  test", "single spaces" },
		{ "2.1 test 25 2", "2.1 test 25.0 2", "whole numbers" },
		{ "2.1 test 25 2", "2.1 test 25 3", "fewer frames" },
		{ "2.1 test 25 2", "2.1 test 25 1", "more frames" },
		{ "2.1 test 25 2", "2.1 te\tst 25 2", "whitespace" },
		{ "2.1 test 25 2\n0 0", "2.1 test 25 2\n1 0", "FAP 1 or 2" },
		{ "2.1 test 25 2\n0 0 1", "2.1 test 25 2\n0 1 1", "FAP 1 or 2" },
		{ "0 0 0 0 0 0\n0 10", "0 0 0 0 0\n0 10", "68 flags" },
		{ "0 0 0 0 0 0\n1 0", "0 0 0 0 0 1\n1 0", "differs" },
		{ "0 10 -200", "0 10 -200.5", "not an integer" },
		{ "0 10 -200", "0 10  -200", "single spaces" },
		{ "0 10 -200", "0 010 -200", "not an integer" },
		{ "0 10 -200", "0 -0 -200", "not an integer" },
		{ "0 10 -200", "0 10", "does not match the mask" },
		{ "0 10 -200", "1 10 -200", "frame number" },
		{ "1 0 36000", "2 0 36000", "frame number" },
		{ "0 10 -200\n", "0 10 -200\r\n", "CR" },
		{ "0 10 -200\n", "0 10 -200\n\n", "blank line" },
		{ "0 10 -200\n", "0 10 -200\n-- comment\n", "mask" },
		{ "1 0 36000\n", "1 0 36000", "final newline" },
		{ "1 0 36000\n", "1 0 36000\n\n", "final newline" },
		{ "1 0 36000\n", "1 0 36000 \n", "single spaces" },
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		char *text = mutate(cases[i].from, cases[i].to);
		assert_refused(text, cases[i].problem);
		free(text);
	}
}

/* ---- files olhar writes ---- */

/* Reads path and checks it under every rule; returns the file. */
static struct fap_file read_checked(const char *path, long frames, long fps)
{
	char *text = file_read(path);
	assert_non_null(text);
	struct fap_file file;
	char problem[256];
	if (!fap_read(text, strlen(text), &file, problem, sizeof problem))
		fail_msg("%s: %s", path, problem);
	free(text);
	assert_int_equal(file.frame_count, frames);
	assert_int_equal(file.fps, fps);
	/* The mask is exactly the FAPs the generator writes. */
	assert_int_equal(file.masked, GENERATOR_FAP_COUNT);
	for (int i = 0; i < GENERATOR_FAP_COUNT; i++)
		assert_int_equal(file.numbers[i], generator_fap_numbers[i]);
	return file;
}

/* Splits a CSV line without quotes (modified in place) at commas. */
static int split_csv(char *line, char **fields, int most)
{
	int count = 0;
	fields[count++] = line;
	for (char *p = line; *p && count < most; p++)
		if (*p == ',') {
			*p = '\0';
			fields[count++] = p + 1;
		}
	return count;
}

/* degrees -> FAP units, written out again: 1e-5 rad, rounded. */
static long to_au(double degrees)
{
	return lround(degrees * PI / 180.0 * 1e5);
}

/* Checks the trace against the FAP file: one row per frame, its FAP
 * columns equal to the file's, the eye FAPs equal to its degrees in AU,
 * the head's degrees equal to its FAPs. */
static void check_trace(const char *trace_path, const struct fap_file *file)
{
	char *text = file_read(trace_path);
	assert_non_null(text);
	char *line = text, *end = strchr(line, '\n');
	*end = '\0';
	struct strbuf header = { 0 };
	strbuf_append(&header, "frame,time_s,action,behaviour,gaze_x_deg,"
			       "gaze_y_deg,head_pitch,head_yaw,head_roll,blink,"
			       "target,look_x_deg,look_y_deg");
	for (int i = 0; i < GENERATOR_FAP_COUNT; i++)
		strbuf_printf(&header, ",fap%d", generator_fap_numbers[i]);
	assert_string_equal(line, header.data);
	strbuf_free(&header);
	long frame = 0;
	for (line = end + 1; *line; line = end + 1, frame++) {
		end = strchr(line, '\n');
		assert_non_null(end);
		*end = '\0';
		char *fields[64];
		assert_int_equal(split_csv(line, fields, 64), 13 + GENERATOR_FAP_COUNT);
		assert_int_equal(strtol(fields[0], NULL, 10), frame);
		char time[32];
		snprintf(time, sizeof time, "%.6f", (double)frame / file->fps);
		assert_string_equal(fields[1], time);
		for (int i = 0; i < GENERATOR_FAP_COUNT; i++)
			assert_int_equal(strtol(fields[13 + i], NULL, 10),
					 fap_file_value(file, frame,
							generator_fap_numbers[i]));
		double x = strtod(fields[4], NULL), y = strtod(fields[5], NULL);
		/* Yaw > 0 is the character's left (x < 0); pitch > 0 is down.
		 * The thesis model's eyes are conjugate; the calibrated
		 * model's converge at 1 m, each by atan(31.5 mm / 1 m) to
		 * the micro-degree (docs/generate.md, "Vergence"). */
		double vergence =
			fap_file_value(file, frame, 23) == fap_file_value(file, frame, 24)
				? 0.0
				: round(atan(0.0315) * 180.0 / 3.14159265358979323846 * 1e6) /
					  1e6;
		assert_int_equal(fap_file_value(file, frame, 23), to_au(-(x + vergence)));
		assert_int_equal(fap_file_value(file, frame, 24), to_au(-(x - vergence)));
		assert_int_equal(fap_file_value(file, frame, 25), to_au(-y));
		assert_int_equal(fap_file_value(file, frame, 26), to_au(-y));
		for (int axis = 0; axis < 3; axis++) {
			double degrees = strtod(fields[6 + axis], NULL);
			long value = fap_file_value(file, frame, 48 + axis);
			assert_true(fabs(degrees * PI / 180.0 * 1e5 - value) <= 0.51);
		}
		double blink = strtod(fields[9], NULL);
		assert_true(blink >= 0.0 && blink <= 1.0);
		/* The line of sight is the gaze less the head's yaw and pitch
		 * (yaw > 0 turns left, pitch > 0 down). */
		assert_true(strcmp(fields[10], "mutual") == 0 ||
			    strcmp(fields[10], "away") == 0);
		double look_x = strtod(fields[11], NULL);
		double look_y = strtod(fields[12], NULL);
		assert_true(fabs(look_x - (x - strtod(fields[7], NULL))) < 2e-6);
		assert_true(fabs(look_y - (y - strtod(fields[6], NULL))) < 2e-6);
	}
	assert_int_equal(frame, file->frame_count);
	free(text);
}

/* Runs olhar generate with the arguments (NULL-terminated) and expects
 * success. */
static void generate_ok(const char *const *arguments)
{
	struct run_result result;
	if (run_olhar_argv(&result, NULL, arguments) != 0)
		fail_msg("olhar generate failed (%d): %s", result.status, result.err);
	run_result_free(&result);
}

/* Generates STORYBOARD with --gdl-dir examples/gdl into dir, checks the
 * FAP file and the trace, and returns the FAP file. db may be NULL. */
static struct fap_file generate_checked(const char *dir, const char *storyboard,
					const char *db, const char *fps,
					long frames, const char *face)
{
	char *out = path_join(dir, "out.fap");
	char *trace = path_join(dir, "trace.csv");
	char *gdl_dir = source_path("examples/gdl");
	char *none = path_join(dir, "none.db");
	const char *arguments[24];
	int n = 0;
	arguments[n++] = "--db";
	arguments[n++] = db ? db : none;
	arguments[n++] = "generate";
	arguments[n++] = storyboard;
	arguments[n++] = "--gdl-dir";
	arguments[n++] = gdl_dir;
	arguments[n++] = "-o";
	arguments[n++] = out;
	arguments[n++] = "--trace";
	arguments[n++] = trace;
	arguments[n++] = "--fps";
	arguments[n++] = fps;
	if (face) {
		arguments[n++] = "--face";
		arguments[n++] = face;
	}
	arguments[n] = NULL;
	generate_ok(arguments);
	struct fap_file file = read_checked(out, frames, strtol(fps, NULL, 10));
	check_trace(trace, &file);
	free(out);
	free(trace);
	free(gdl_dir);
	free(none);
	return file;
}

/* A fresh database in dir (for aliases such as sad -> sadness). */
static char *new_database(const char *dir)
{
	char *db = path_join(dir, "olhar.db");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "--db", db, "db", "init", NULL), 0);
	run_result_free(&result);
	return db;
}

static void test_thesis_storyboard(void **state)
{
	const char *dir = *state;
	char *db = new_database(dir);
	char *storyboard = source_path("examples/storyboards/thesis.gdl");
	struct fap_file file = generate_checked(dir, storyboard, db, "25",
						3000 + 1000 + 1000 + 200 + 50, NULL);
	assert_string_equal(file.name, "thesis");
	/* "sad" played sadness' raised inner brows (1.0 of 370 ENS). */
	assert_int_equal(fap_file_value(&file, 3500, 31), 370);
	assert_int_equal(fap_file_value(&file, 100, 31), 0);
	fap_file_free(&file);
	free(storyboard);
	free(db);
}

static void test_appendix_c_storyboards(void **state)
{
	const char *dir = *state;
	const struct {
		const char *name;
		long frames;
		int fap, value; /* a FAP the expression sets, mid-scene */
	} scenes[4] = {
		{ "anger", 425, 31, -137 },          /* inner brows down 0.7 */
		{ "fears-confirmed", 425, 32, 370 }, /* inner right up 1.0 */
		{ "shame", 450, 31, 333 },           /* inner brows up 0.9 */
		{ "arrogance", 425, 31, -98 },       /* inner brows down 0.5 */
	};
	for (int i = 0; i < 4; i++) {
		struct strbuf path = { 0 };
		strbuf_printf(&path, "examples/storyboards/%s.gdl", scenes[i].name);
		char *storyboard = source_path(path.data);
		struct fap_file file = generate_checked(dir, storyboard, NULL, "25",
							scenes[i].frames, NULL);
		assert_string_equal(file.name, scenes[i].name);
		assert_int_equal(fap_file_value(&file, 200, scenes[i].fap),
				 scenes[i].value);
		/* Neutral before the scene. */
		assert_int_equal(fap_file_value(&file, 10, scenes[i].fap), 0);
		fap_file_free(&file);
		free(storyboard);
		strbuf_free(&path);
	}
	/* The four in a row. */
	char *storyboard = source_path("examples/storyboards/scenes.gdl");
	struct fap_file file = generate_checked(dir, storyboard, NULL, "25",
						5 * 50 + 3 * 250 + 350, NULL);
	assert_int_equal(fap_file_value(&file, 150, 31), -137); /* anger */
	assert_int_equal(fap_file_value(&file, 950, 31), 333);  /* shame */
	fap_file_free(&file);
	free(storyboard);
}

/* A storyboard that plays every behaviour and a state. */
static const char every_behaviour[] =
	EVERY_BEHAVIOUR_STORYBOARD_LINES
	"}\n";

static void test_every_behaviour_at_several_rates(void **state)
{
	const char *dir = *state;
	char *storyboard = path_join(dir, "every.gdl");
	file_write(storyboard, every_behaviour);
	const long frames = 200 + 100 + 30 + 60 + 30 + 30 + 20 * 6 + 40 + 50 + 100 +
			    320 + 60 + 300 + 40 + 100 + 50;
	const struct {
		const char *fps;
		long frames;
	} rates[4] = { { "25", frames },
		       { "30", (frames * 30 + 12) / 25 },
		       { "50", frames * 2 },
		       { "1", (frames + 12) / 25 } };
	for (int i = 0; i < 4; i++) {
		struct fap_file file = generate_checked(dir, storyboard, NULL,
							rates[i].fps, rates[i].frames,
							NULL);
		assert_string_equal(file.name, "every");
		fap_file_free(&file);
	}
	free(storyboard);
}

static void test_face_profile_file(void **state)
{
	const char *dir = *state;
	char *face = path_join(dir, "face.gdl");
	file_write(face, "Face = { brow_up_inner = 100, head_pitch = 1000 }\n");
	char *storyboard = source_path("examples/storyboards/shame.gdl");
	struct fap_file file = generate_checked(dir, storyboard, NULL, "25", 450,
						face);
	/* shame's inner brows up 0.9, of 100 now. The profile scales the
	 * expression's head pitch (-0.05 of 1000); the calibrated head's
	 * gaze and ambient parts are degrees, within the neck's 50 degrees
	 * (87,266 FAP units) either way. */
	assert_int_equal(fap_file_value(&file, 200, 31), 90);
	long largest = 0;
	for (long f = 0; f < file.frame_count; f++)
		largest = labs(fap_file_value(&file, f, 48)) > largest
				  ? labs(fap_file_value(&file, f, 48))
				  : largest;
	assert_true(largest > 1000 && largest <= 87266);
	fap_file_free(&file);
	free(storyboard);
	free(face);
}

static void test_signs_follow_the_table(void **state)
{
	const char *dir = *state;
	char *gdl_dir = path_join(dir, "gdl");
	shell(NULL, "mkdir -p '%s'", gdl_dir);
	char *expression = path_join(gdl_dir, "joy.gdl");
	file_write(expression,
		   "Animation = {\n"
		   "  eyebrows = { inner = { { \"l\", \"up\", 1.0 } },\n"
		   "               outer = { { \"lr\", \"down\", 1.0 } } },\n"
		   "  eyelids = { upper = { \"lr\", \"lowered\", 1.0 },\n"
		   "              lower = { \"lr\", \"raised\", 1.0 } },\n"
		   "  eyeballs = { pupil = \"dilated\", behavior = { \"static\" } },\n"
		   "  head = { pitch = 0.5, yaw = 0.5, roll = 0.5 },\n"
		   "  mouth = \"smile\",\n"
		   "}\n");
	char *storyboard = path_join(dir, "signs.gdl");
	file_write(storyboard, "Storyboard = {\n"
			       "  { \"lookTo\", \"right\", 10.0, 25 },\n"
			       "  { \"lookTo\", \"left\", 10.0, 25 },\n"
			       "  { \"lookTo\", \"up\", 10.0, 25 },\n"
			       "  { \"lookTo\", \"down\", 10.0, 25 },\n"
			       "  { \"joy\", 50 },\n"
			       "}\n");
	char *out = path_join(dir, "signs.fap");
	char *none = path_join(dir, "none.db");
	const char *arguments[] = { "--db", none, "generate", storyboard,
				    "--gdl-dir", gdl_dir, "--model", "thesis",
				    "-o", out, NULL };
	generate_ok(arguments);
	struct fap_file file = read_checked(out, 150, 25);
	/* Eyes: yaw > 0 is the character's left, pitch > 0 is down. */
	assert_true(fap_file_value(&file, 20, 23) < 0); /* right */
	assert_true(fap_file_value(&file, 45, 23) > 0); /* left */
	assert_true(fap_file_value(&file, 70, 25) < 0); /* up */
	assert_true(fap_file_value(&file, 95, 25) > 0); /* down */
	assert_int_equal(fap_file_value(&file, 20, 23), -17453);
	long f = 140;
	/* Head: pitch > 0 down, yaw > 0 left, roll > 0 right. */
	assert_int_equal(fap_file_value(&file, f, 48), 18000);
	assert_int_equal(fap_file_value(&file, f, 49), 30000);
	assert_int_equal(fap_file_value(&file, f, 50), 30000);
	/* Odd FAPs are the left: the left inner brow only. */
	assert_int_equal(fap_file_value(&file, f, 31), 370);
	assert_int_equal(fap_file_value(&file, f, 32), 0);
	assert_int_equal(fap_file_value(&file, f, 35), -100);
	assert_int_equal(fap_file_value(&file, f, 36), -100);
	assert_int_equal(fap_file_value(&file, f, 19), 940);
	assert_int_equal(fap_file_value(&file, f, 20), 940);
	assert_int_equal(fap_file_value(&file, f, 21), 650);
	assert_int_equal(fap_file_value(&file, f, 29), 256);
	assert_int_equal(fap_file_value(&file, f, 12), 200);
	assert_int_equal(fap_file_value(&file, f, 13), 200);
	assert_int_equal(fap_file_value(&file, f, 6), 150);
	assert_int_equal(fap_file_value(&file, f, 7), 150);
	fap_file_free(&file);
	free(out);
	free(none);
	free(storyboard);
	free(expression);
	free(gdl_dir);
}

static void test_standard_output(void **state)
{
	const char *dir = *state;
	char *storyboard = path_join(dir, "short.gdl");
	file_write(storyboard, "Storyboard = { { \"default\", \"talking\", 60 } }\n");
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "generate", storyboard, NULL), 0);
	struct fap_file file;
	char problem[256];
	if (!fap_read(result.out, strlen(result.out), &file, problem, sizeof problem))
		fail_msg("stdout: %s", problem);
	assert_int_equal(file.frame_count, 60);
	assert_string_equal(file.name, "short");
	assert_string_equal(result.err, "");
	fap_file_free(&file);
	run_result_free(&result);
	/* A storyboard on standard input is called "storyboard". */
	assert_int_equal(run_olhar(&result, "Storyboard = { { \"static\", 3 } }\n",
				   "generate", "-", NULL),
			 0);
	assert_true(strncmp(result.out, "2.1 storyboard 25 3\n", 20) == 0);
	run_result_free(&result);
	free(storyboard);
}

/* The mask line fap_writer_frame writes before each frame's values. */
static const char writer_mask_line[] =
	"0 0 1 0 0 1 1 0 0 0 0 1 1 0 0 0 0 0 1 1 1 1 1 1 1 1 0 0 1 1 1 1 1 1 "
	"1 1 0 0 0 0 0 0 0 0 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";

/* The FAP writer formats every int as printf's "%d" would, at every
 * number of digits and both signs, over enough frames to fill its buffer
 * many times; frames formatted but not flushed are not written. */
static void test_writer_formats_every_value(void **state)
{
	(void)state;
	static const int edges[] = {
		0, 1, -1, 9, -9, 10, -10, 99, -99, 100, -100, 101, 999, 1000,
		-1000, 9999, 10000, 99999, 100000, 999999, 1000000, 9999999,
		10000000, 99999999, 100000000, 999999999, 1000000000,
		-999999999, -1000000000, 2147483647, -2147483647 - 1, 36000, -200,
	};
	const size_t edge_count = sizeof edges / sizeof edges[0];
	const long frames = 3000; /* about 900 KB: the buffer fills 13 times */
	char *written = NULL, *expected = NULL;
	size_t written_size = 0, expected_size = 0;
	FILE *stream = open_memstream(&written, &written_size);
	FILE *reference = open_memstream(&expected, &expected_size);
	assert_non_null(stream);
	assert_non_null(reference);
	struct fap_writer *writer = fap_writer_create(stream, "edges", 30, frames);
	fprintf(reference, "2.1 edges 30 %ld\n", frames);
	struct generator_frame frame;
	memset(&frame, 0, sizeof frame);
	for (long f = 0; f < frames; f++) {
		frame.index = f;
		fprintf(reference, "%s%ld", writer_mask_line, f);
		for (int i = 0; i < GENERATOR_FAP_COUNT; i++) {
			frame.faps[i] = edges[((size_t)f * 7 + (size_t)i) % edge_count];
			fprintf(reference, " %d", frame.faps[i]);
		}
		fputc('\n', reference);
		fap_writer_frame(writer, &frame);
	}
	fap_writer_flush(writer);
	frame.index = frames; /* formatted, never flushed */
	fap_writer_frame(writer, &frame);
	fap_writer_free(writer);
	assert_int_equal(fclose(stream), 0);
	assert_int_equal(fclose(reference), 0);
	assert_int_equal(written_size, expected_size);
	assert_memory_equal(written, expected, expected_size);
	free(written);
	free(expected);
}

/* Frames whose values repeat the last frame's, and frame numbers that
 * count up across every power of ten, jump, go back and start anywhere,
 * come out as printf would write them; so do values at the edges of the
 * writer's table of value texts (|value| < 100,000). */
static void test_writer_repeats_values_and_counts_frames(void **state)
{
	(void)state;
	static const int values[] = {
		0, 99999, -99999, 100000, -100000, 99998, -100001, 5, -5, 61087,
	};
	const size_t value_count = sizeof values / sizeof values[0];
	/* Runs of consecutive numbers: from, count. */
	static const long long runs[][2] = {
		{ 7, 5 },         { 0, 12 },       { 95, 10 },
		{ 990, 15 },      { 9990, 20 },    { 99998, 4 },
		{ 999999995, 9 }, { 42, 1 },       { 41, 2 },
		{ 9999999999999998LL, 3 },
	};
	char *written = NULL, *expected = NULL;
	size_t written_size = 0, expected_size = 0;
	FILE *stream = open_memstream(&written, &written_size);
	FILE *reference = open_memstream(&expected, &expected_size);
	assert_non_null(stream);
	assert_non_null(reference);
	struct fap_writer *writer = fap_writer_create(stream, "counts", 25, 81);
	fprintf(reference, "2.1 counts 25 81\n");
	struct generator_frame frame;
	memset(&frame, 0, sizeof frame);
	long n = 0;
	for (size_t r = 0; r < sizeof runs / sizeof runs[0]; r++) {
		for (long long k = 0; k < runs[r][1]; k++, n++) {
			frame.index = runs[r][0] + k;
			/* Of every four frames, one changes every value, one
			 * only the last (whose text ends the line), and two
			 * repeat the frame before. */
			if (n % 4 == 0)
				for (int i = 0; i < GENERATOR_FAP_COUNT; i++)
					frame.faps[i] = values[((size_t)n + (size_t)i) %
							       value_count];
			else if (n % 4 == 2)
				frame.faps[GENERATOR_FAP_COUNT - 1] =
					values[(size_t)n / 2 % value_count];
			fprintf(reference, "%s%lld", writer_mask_line, frame.index);
			for (int i = 0; i < GENERATOR_FAP_COUNT; i++)
				fprintf(reference, " %d", frame.faps[i]);
			fputc('\n', reference);
			fap_writer_frame(writer, &frame);
		}
	}
	fap_writer_flush(writer);
	fap_writer_free(writer);
	assert_int_equal(fclose(stream), 0);
	assert_int_equal(fclose(reference), 0);
	assert_int_equal(written_size, expected_size);
	assert_memory_equal(written, expected, expected_size);
	free(written);
	free(expected);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_reader_accepts_a_valid_file),
		cmocka_unit_test(test_reader_refuses_each_broken_rule),
		cmocka_unit_test_setup_teardown(test_thesis_storyboard, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_appendix_c_storyboards,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_every_behaviour_at_several_rates,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_face_profile_file, scratch_setup,
						scratch_teardown),
		cmocka_unit_test_setup_teardown(test_signs_follow_the_table,
						scratch_setup, scratch_teardown),
		cmocka_unit_test_setup_teardown(test_standard_output, scratch_setup,
						scratch_teardown),
		cmocka_unit_test(test_writer_formats_every_value),
		cmocka_unit_test(test_writer_repeats_values_and_counts_frames),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
