/*
 * bench_generate WORK_DIR: the generator's rows of docs/design.md §10.
 *
 *   1. 10 hours at 25 fps (900,000 frames) of a storyboard cycling through
 *      the behaviours and an expression, generated through the library
 *      into a FAP file with the default (calibrated) model, then with the
 *      thesis model, each against a hand-formatted writer of the same bytes:
 *      the generator's own frames, kept from a first, untimed run, each
 *      value's text copied from a table made beforehand of every value
 *      the frames hold (eight bytes a copy, no arithmetic), the frame
 *      number two digits at a time, into a 64 KiB buffer written with
 *      write(2), no stdio. That is the tightest writer of these bytes we
 *      know, so the ratio is what generating the frames adds. The two
 *      files must be equal, byte for byte. BENCH_REPETITIONS pairs,
 *      interleaved (each side writing a new file, the pairs taking turns
 *      at going first), in CPU seconds of this process (the machine may
 *      be shared). Target: at least 0.7 of the writer's frames/s.
 *   2. Peak memory (VmHWM) of a process generating 10 minutes against one
 *      generating 10 hours. Target: less than 2 MiB apart.
 *
 * Actions are pushed as the generator runs out of them, as an application
 * streaming a character's states would, so the queue holds one action at
 * a time; what is measured is what the animation's length costs.
 */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench/measure.h"
#include "generate/generate.h"

#define FPS 25
#define TEN_HOURS (10L * 3600 * FPS)
#define TEN_MINUTES (10L * 60 * FPS)
#define TARGET_RATIO 0.7

/* The mask line, as the hand-formatted writer copies it. */
static const char mask_line[] =
	"0 0 1 0 0 1 1 0 0 0 0 1 1 0 0 0 0 0 1 1 1 1 1 1 1 1 0 0 1 1 1 1 1 1 "
	"1 1 0 0 0 0 0 0 0 0 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";


/* The expression the cycle plays: raised inner brows, lowered lids, the
 * distress gaze, a lowered head, a talking mouth. */
static void sad_expression(struct gdl_expression *expression)
{
	gdl_expression_neutral(expression);
	expression->has_eyebrows = expression->has_eyelids = true;
	expression->has_head = expression->has_mouth = true;
	expression->brows_inner.count = 1;
	expression->brows_inner.moves[0] =
		(struct gdl_move){ GDL_SIDE_BOTH, GDL_BROW_UP, 1.0 };
	expression->lids_upper.count = 1;
	expression->lids_upper.moves[0] =
		(struct gdl_move){ GDL_SIDE_BOTH, GDL_LID_LOWERED, 0.4 };
	expression->has_blink = true;
	expression->blink = GDL_BLINK_QUICK;
	expression->has_behaviour = true;
	gdl_behaviour_defaults(GDL_BEHAVIOUR_DISTRESS, &expression->behaviour);
	expression->head_pitch = 0.5;
	expression->mouth = GDL_MOUTH_TALKING;
}

/* The n-th action of the cycle (lengths in frames at 25 fps). */
static struct generator_action cycle_action(long n,
					    const struct gdl_expression *sad)
{
	static const enum gdl_behaviour_kind kinds[8] = {
		GDL_BEHAVIOUR_DEFAULT,     GDL_BEHAVIOUR_DEFAULT,
		GDL_BEHAVIOUR_LOOK_TO,     GDL_BEHAVIOUR_INTERNAL_DIALOGUE,
		GDL_BEHAVIOUR_IRONY,       GDL_BEHAVIOUR_CONCENTRATION,
		GDL_BEHAVIOUR_DISCOMFORT,  GDL_BEHAVIOUR_PERLIN,
	};
	static const long lengths[9] = { 3000, 1000, 200, 50, 500, 750, 500,
					 250, 1000 };
	struct generator_action action = { 0 };
	int slot = (int)(n % 9);
	action.frames = lengths[slot];
	if (slot == 8) {
		action.name = "sad";
		action.expression = sad;
		return action;
	}
	gdl_behaviour_defaults(kinds[slot], &action.behaviour);
	action.name = gdl_behaviour_name(kinds[slot]);
	if (slot == 1)
		action.behaviour.mode = GDL_MODE_LISTENING;
	else if (slot == 0)
		action.behaviour.mode = GDL_MODE_TALKING;
	if (slot == 2) {
		action.behaviour.direction = GDL_DIRECTION_UP;
		action.behaviour.magnitude = 17.0;
	}
	if (slot == 5)
		action.behaviour.range = 0.5;
	if (slot == 6) {
		action.behaviour.frequency = 0.8;
		action.behaviour.magnitude_reduction = 0.5;
	}
	return action;
}

/*
 * Generates `frames` frames of the cycle into stream (FAP), pushing the
 * next action whenever the generator runs out. When sample is not NULL,
 * keeps every frame's values there. Returns 0 or 1.
 */
static int generate(long frames, FILE *stream, int *sample,
		    enum generator_model model)
{
	struct gdl_expression sad;
	sad_expression(&sad);
	struct generator *generator;
	struct olhar_error err;
	struct generator_options options = { .model = model };
	if (generator_create(NULL, 1, &options, &generator, &err)) {
		fprintf(stderr, "bench_generate: %s\n", err.message);
		return 1;
	}
	struct fap_writer *writer = fap_writer_create(stream, "bench", FPS, frames);
	struct generator_frame frame;
	long done = 0, pushed = 0;
	while (done < frames) {
		if (!generator_next_frame(generator, &frame)) {
			struct generator_action action = cycle_action(pushed++, &sad);
			if (generator_push(generator, &action, &err)) {
				fprintf(stderr, "bench_generate: %s\n", err.message);
				fap_writer_free(writer);
				generator_free(generator);
				return 1;
			}
			continue;
		}
		fap_writer_frame(writer, &frame);
		if (sample)
			memcpy(sample + done * GENERATOR_FAP_COUNT, frame.faps,
			       sizeof frame.faps);
		done++;
	}
	fap_writer_flush(writer);
	fap_writer_free(writer);
	generator_free(generator);
	return 0;
}

/* "00" "01" ... "99", for the hand-formatted writer. */
static const char digit_pairs[] =
	"00010203040506070809101112131415161718192021222324252627282930313233"
	"34353637383940414243444546474849505152535455565758596061626364656667"
	"6869707172737475767778798081828384858687888990919293949596979899";

/* Writes value in decimal at p, two digits at a time; returns the end. */
static char *put_integer(char *p, long value)
{
	unsigned long magnitude = value < 0 ? 0UL - (unsigned long)value
					    : (unsigned long)value;
	char digits[24], *end = digits + sizeof digits, *first = end;
	while (magnitude >= 100) {
		first -= 2;
		memcpy(first, digit_pairs + 2 * (magnitude % 100), 2);
		magnitude /= 100;
	}
	if (magnitude >= 10) {
		first -= 2;
		memcpy(first, digit_pairs + 2 * magnitude, 2);
	} else {
		*--first = (char)('0' + magnitude);
	}
	if (value < 0)
		*p++ = '-';
	memcpy(p, first, (size_t)(end - first));
	return p + (end - first);
}

/* Writes all of buffer[0, length) to descriptor, or exits. */
static void write_all(int descriptor, const char *buffer, size_t length)
{
	while (length > 0) {
		ssize_t done = write(descriptor, buffer, length);
		if (done <= 0) {
			perror("bench_generate: write");
			exit(1);
		}
		buffer += done;
		length -= (size_t)done;
	}
}

/* The text of one FAP value: its bytes, padded to eight. */
struct value_text {
	char bytes[8];
	int length;
};

/* The table of every value in sample: texts[v - *lowest] for lowest <= v
 * <= highest, made outside the timing (the caller frees). */
static struct value_text *value_texts(long frames, const int *sample,
				      int *lowest)
{
	int low = 0, high = 0;
	for (long i = 0; i < frames * GENERATOR_FAP_COUNT; i++) {
		if (sample[i] < low)
			low = sample[i];
		if (sample[i] > high)
			high = sample[i];
	}
	struct value_text *texts = calloc((size_t)(high - low) + 1, sizeof *texts);
	if (texts == NULL) {
		fprintf(stderr, "bench_generate: out of memory\n");
		exit(1);
	}
	for (long v = low; v <= high; v++) {
		char text[24];
		char *end = put_integer(text, v);
		struct value_text *entry = &texts[v - low];
		entry->length = (int)(end - text);
		if (entry->length > 8) {
			fprintf(stderr, "bench_generate: FAP value %ld too long\n", v);
			exit(1);
		}
		memcpy(entry->bytes, text, (size_t)entry->length);
	}
	*lowest = low;
	return texts;
}

/* The tightest writer: the FAP file of frames whose values are in sample,
 * in the bytes olhar's FAP writer writes, each value's text copied from
 * texts (lowest its first value), made in a 64 KiB buffer and written
 * with write(2). */
static void bare_writer(long frames, const char *path, const int *sample,
			const struct value_text *texts, int lowest)
{
	int descriptor = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
	if (descriptor < 0) {
		perror(path);
		exit(1);
	}
	static char buffer[64 * 1024];
	char *p = buffer;
	p += snprintf(p, 64, "2.1 bench %d %ld\n", FPS, frames);
	for (long f = 0; f < frames; f++) {
		if ((size_t)(p - buffer) > sizeof buffer - 1024) {
			write_all(descriptor, buffer, (size_t)(p - buffer));
			p = buffer;
		}
		const int *values = sample + f * GENERATOR_FAP_COUNT;
		memcpy(p, mask_line, sizeof mask_line - 1);
		p = put_integer(p + sizeof mask_line - 1, f);
		for (int i = 0; i < GENERATOR_FAP_COUNT; i++) {
			const struct value_text *text = &texts[values[i] - lowest];
			*p++ = ' ';
			memcpy(p, text->bytes, 8);
			p += text->length;
		}
		*p++ = '\n';
	}
	write_all(descriptor, buffer, (size_t)(p - buffer));
	if (close(descriptor) != 0) {
		perror(path);
		exit(1);
	}
}

/* Opens dir/name for writing, or exits. */
static FILE *open_in(const char *dir, const char *name, char *path, size_t size)
{
	snprintf(path, size, "%s/%s", dir, name);
	FILE *stream = fopen(path, "w");
	if (stream == NULL) {
		perror(path);
		exit(1);
	}
	return stream;
}

/* True when the files at a and b hold the same bytes. */
static bool same_bytes(const char *a, const char *b)
{
	FILE *left = fopen(a, "rb"), *right = fopen(b, "rb");
	bool same = left && right;
	static char one[65536], other[65536];
	while (same) {
		size_t got = fread(one, 1, sizeof one, left);
		same = fread(other, 1, sizeof other, right) == got &&
		       memcmp(one, other, got) == 0;
		if (got < sizeof one)
			break;
	}
	if (left)
		fclose(left);
	if (right)
		fclose(right);
	return same;
}

/* Row 1: frames/s of the generator (of model) against the hand-formatted
 * writer. */
static int speed_row(const char *dir, enum generator_model model)
{
	char path[4096], bare_path[4096];
	int *sample = calloc((size_t)TEN_HOURS, sizeof(int) * GENERATOR_FAP_COUNT);
	if (sample == NULL)
		return 1;
	snprintf(bare_path, sizeof bare_path, "%s/bare.fap", dir);
	/* A first, untimed run keeps the frames' values; the generator is
	 * deterministic, so every later run makes the same frames. */
	FILE *stream = open_in(dir, "olhar.fap", path, sizeof path);
	if (generate(TEN_HOURS, stream, sample, model) || fclose(stream) != 0)
		return 1;
	int lowest;
	struct value_text *texts = value_texts(TEN_HOURS, sample, &lowest);
	double olhar[BENCH_REPETITIONS], bare[BENCH_REPETITIONS];
	for (int pair = 0; pair < BENCH_REPETITIONS; pair++) {
		/* Each side writes a new file (truncating the last run's 190
		 * MB would charge the system's freeing of it to the run), and
		 * the pairs take turns at going first. */
		for (int turn = 0; turn < 2; turn++) {
			if ((turn == 0) == (pair % 2 == 0)) {
				remove(path);
				stream = open_in(dir, "olhar.fap", path, sizeof path);
				double start = bench_cpu_seconds();
				if (generate(TEN_HOURS, stream, NULL, model) ||
				    fclose(stream) != 0)
					return 1;
				olhar[pair] = bench_cpu_seconds() - start;
			} else {
				remove(bare_path);
				double start = bench_cpu_seconds();
				bare_writer(TEN_HOURS, bare_path, sample, texts, lowest);
				bare[pair] = bench_cpu_seconds() - start;
			}
		}
	}
	if (!same_bytes(path, bare_path)) {
		fprintf(stderr, "bench_generate: the tightest writer's file "
				"differs from olhar's\n");
		return 1;
	}
	remove(path);
	remove(bare_path);
	free(sample);
	free(texts);
	/* (frames / olhar) / (frames / bare), pair by pair. */
	struct bench_spread ratio = bench_ratios(bare, olhar, BENCH_REPETITIONS);
	double olhar_median = bench_spread_of(olhar, BENCH_REPETITIONS).median;
	double bare_median = bench_spread_of(bare, BENCH_REPETITIONS).median;
	const char *name = generator_model_name(model);
	printf("generate (%s): %ld frames in %.2f s (%.0f frames/s); "
	       "tightest writer %.2f s (%.0f frames/s), medians\n",
	       name, TEN_HOURS, olhar_median, TEN_HOURS / olhar_median,
	       bare_median, TEN_HOURS / bare_median);
	char work[160], olhar_text[64], bare_text[64], target[32];
	snprintf(work, sizeof work, "generate 10 h at 25 fps (%ld frames) to FAP, "
		 "%s model", TEN_HOURS, name);
	snprintf(olhar_text, sizeof olhar_text, "%.0f frames/s",
		 TEN_HOURS / olhar_median);
	snprintf(bare_text, sizeof bare_text, "%.0f frames/s (tightest writer)",
		 TEN_HOURS / bare_median);
	snprintf(target, sizeof target, ">= %.2f", TARGET_RATIO);
	bench_row(work, olhar_text, bare_text, ratio, target,
		  ratio.median >= TARGET_RATIO);
	return 0;
}

/* In a child: generates frames to /dev/null and prints VmHWM in kB. */
static int memory_child(long frames)
{
	FILE *stream = fopen("/dev/null", "w");
	if (stream == NULL ||
	    generate(frames, stream, NULL, GENERATOR_MODEL_CALIBRATED))
		return 1;
	fclose(stream);
	FILE *status = fopen("/proc/self/status", "r");
	char line[256];
	while (status && fgets(line, sizeof line, status))
		if (strncmp(line, "VmHWM:", 6) == 0)
			printf("%ld\n", strtol(line + 6, NULL, 10));
	if (status)
		fclose(status);
	return 0;
}

/* Runs this program again as a memory child for frames; returns its peak
 * memory in kB, or -1. */
static long peak_memory(const char *self, long frames)
{
	int pipe_ends[2];
	if (pipe(pipe_ends) != 0)
		return -1;
	pid_t child = fork();
	if (child == 0) {
		char count[32];
		snprintf(count, sizeof count, "%ld", frames);
		dup2(pipe_ends[1], STDOUT_FILENO);
		close(pipe_ends[0]);
		close(pipe_ends[1]);
		execl(self, self, "--memory-child", count, (char *)NULL);
		_exit(127);
	}
	close(pipe_ends[1]);
	char text[64] = "";
	ssize_t got = read(pipe_ends[0], text, sizeof text - 1);
	close(pipe_ends[0]);
	int status;
	waitpid(child, &status, 0);
	if (got <= 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
		return -1;
	text[got] = '\0';
	return strtol(text, NULL, 10);
}

/* Row 2: peak memory of 10 minutes against 10 hours. */
static int memory_row(const char *self)
{
	long short_run = peak_memory(self, TEN_MINUTES);
	long long_run = peak_memory(self, TEN_HOURS);
	if (short_run < 0 || long_run < 0) {
		fprintf(stderr, "bench_generate: the memory children failed\n");
		return 1;
	}
	double difference = (long_run - short_run) / 1024.0;
	printf("peak memory: 10 min %ld kB, 10 h %ld kB\n", short_run, long_run);
	/* Memory repeats exactly from run to run: one pair tells it. */
	printf("ROW\tgenerate peak memory, 10 h vs 10 min\t%.2f MiB\t%.2f MiB\t"
	       "%+.2f MiB apart\t< 2 MiB apart\t%s\n",
	       long_run / 1024.0, short_run / 1024.0, difference,
	       difference < 2.0 && difference > -2.0 ? "ok" : "MISSED");
	return 0;
}

int main(int argc, char **argv)
{
	if (argc == 3 && strcmp(argv[1], "--memory-child") == 0)
		return memory_child(strtol(argv[2], NULL, 10));
	if (argc != 2) {
		fprintf(stderr, "usage: bench_generate WORK_DIR\n");
		return 2;
	}
	if (speed_row(argv[1], GENERATOR_MODEL_CALIBRATED) ||
	    speed_row(argv[1], GENERATOR_MODEL_THESIS))
		return 1;
	return memory_row("/proc/self/exe") ? 1 : 0;
}
