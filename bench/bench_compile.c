/*
 * bench_compile WORK_DIR: compiling 1,000,000 observations over 40
 * affective states (compile_run, in process) against one bare scan of the
 * same rows: the SELECT db_observation_each runs for compile, taken from
 * the library (db_observation_sql of compile_observation_filter's filter:
 * every column of an observation, joined to its scene, film, character,
 * annotator and emotion, in scene order: film, character, start and end),
 * stepped over every row, each column read in its declared type and each
 * text with sqlite3_column_text, not copied. Reading the rows cannot cost less, so
 * the ratio is what compile adds to it (target: at most 1.2); the compile
 * time at 250,000, 500,000 and 1,000,000 observations, to show it grows
 * linearly; and compile's peak memory (a process of its own, its peak
 * resident set through wait4) at 1,000,000 against 250,000, to show it
 * does not grow with the observations (target: at most 1.1).
 *
 * The databases are made with db_open (the schema) and raw sqlite3 on
 * db_handle, grown from 250,000 to 1,000,000 observations. Each row is
 * BENCH_REPETITIONS pairs of a scan and a compile, interleaved, on a
 * warm page cache, in CPU seconds of this process (the machine may be
 * shared; CPU time is what another process's load disturbs least): the
 * median ratio and its spread.
 * Prints the ROW lines of bench/run.sh.
 */
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench/measure.h"
#include "compile/compile.h"
#include "db/db.h"

#define STATES 40
#define FILMS 25
#define CHARACTERS_PER_FILM 6
#define ANNOTATORS 8
#define OBSERVATIONS_PER_SCENE 4
#define TARGET_RATIO 1.2
#define TARGET_MEMORY 1.1

/* CPU seconds used by this process. */
static double now_seconds(void)
{
	struct timespec time;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &time);
	return (double)time.tv_sec + (double)time.tv_nsec / 1e9;
}

/* A small deterministic generator (xorshift64*). */
static uint64_t next_random(uint64_t *state)
{
	*state ^= *state >> 12;
	*state ^= *state << 25;
	*state ^= *state >> 27;
	return *state * 2685821657736338717u;
}

/* Stops the bench with a message. */
static void die(const char *what, const char *detail)
{
	fprintf(stderr, "bench_compile: %s: %s\n", what, detail);
	exit(1);
}

/* Runs SQL that returns no rows, or dies. */
static void exec_sql(sqlite3 *handle, const char *sql)
{
	char *message = NULL;
	if (sqlite3_exec(handle, sql, NULL, NULL, &message) != SQLITE_OK)
		die(sql, message ? message : sqlite3_errmsg(handle));
}

/* Adds the films, characters, annotators and the states beyond the
 * seeded ones, so that there are STATES in all; fills their ids. */
static void add_names(struct db *db, int64_t *emotions, int64_t *characters,
		      int64_t *annotators)
{
	struct olhar_error err;
	error_clear(&err);
	for (int i = 0; i < 6; i++) {
		char name[32];
		snprintf(name, sizeof name, "bench-state-%d", i + 1);
		if (db_emotion_add(db, name, "observed", "neutral", NULL, &err))
			die("adding a state", err.message);
	}
	sqlite3 *handle = db_handle(db);
	sqlite3_stmt *statement;
	sqlite3_prepare_v2(handle, "SELECT id FROM emotion ORDER BY name", -1, &statement, NULL);
	for (int i = 0; i < STATES && sqlite3_step(statement) == SQLITE_ROW; i++)
		emotions[i] = sqlite3_column_int64(statement, 0);
	sqlite3_finalize(statement);
	for (int f = 0; f < FILMS; f++) {
		char title[32];
		snprintf(title, sizeof title, "Film %02d", f + 1);
		struct db_film film = { 0 };
		film.title = title;
		film.style = (char *)db_film_styles[f % DB_FILM_STYLE_COUNT];
		int64_t film_id;
		if (db_film_add(db, &film, &film_id, &err))
			die("adding a film", err.message);
		for (int c = 0; c < CHARACTERS_PER_FILM; c++) {
			char sql[128];
			snprintf(sql, sizeof sql,
				 "INSERT INTO character (film_id, name, folded) VALUES "
				 "(%lld, 'C%d', 'c%d')",
				 (long long)film_id, c + 1, c + 1);
			exec_sql(handle, sql);
			characters[f * CHARACTERS_PER_FILM + c] = sqlite3_last_insert_rowid(handle);
		}
	}
	for (int a = 0; a < ANNOTATORS; a++) {
		char sql[128];
		snprintf(sql, sizeof sql, "INSERT INTO annotator (name, folded) VALUES "
			 "('annotator %d', 'annotator %d')",
			 a + 1, a + 1);
		exec_sql(handle, sql);
		annotators[a] = sqlite3_last_insert_rowid(handle);
	}
}

/* Binds one observation's values, drawn so that every state's keys have
 * a realistic spread (mostly neutral, some of each other value). */
static void bind_values(sqlite3_stmt *statement, uint64_t *random)
{
	for (int k = 0; k < DB_KEY_COUNT; k++) {
		const struct db_key_info *key = db_key_info((enum db_key)k);
		uint64_t draw = next_random(random) % 100;
		int value = draw < 55 ? 0 : 1 + (int)(draw % (uint64_t)(key->value_count - 1));
		sqlite3_bind_text(statement, 7 + k, key->values[value], -1, SQLITE_STATIC);
	}
}

/* The database being grown, and what adding observations needs. */
struct bench_database {
	char path[4096];
	int64_t emotions[STATES], characters[FILMS * CHARACTERS_PER_FILM];
	int64_t annotators[ANNOTATORS];
	uint64_t random;
	int64_t scene_id;
	long count;                 /* observations so far */
};

/* Creates WORK_DIR/compile.db with the names and no observation. */
static void create_database(struct bench_database *bench, const char *work_dir)
{
	memset(bench, 0, sizeof *bench);
	snprintf(bench->path, sizeof bench->path, "%s/compile.db", work_dir);
	remove(bench->path);
	struct db *db;
	struct olhar_error err;
	error_clear(&err);
	if (db_open(bench->path, true, false, &db, &err))
		die(bench->path, err.message);
	add_names(db, bench->emotions, bench->characters, bench->annotators);
	db_close(db);
	bench->random = 0x9E3779B97F4A7C15u;
}

/* Prepares the scene and observation inserts. */
static void prepare_inserts(sqlite3 *handle, sqlite3_stmt **scene,
			    sqlite3_stmt **observation)
{
	sqlite3_prepare_v2(handle, "INSERT INTO scene (film_id, character_id, start_ms, "
				   "end_ms) SELECT film_id, id, ?2, ?3 FROM character "
				   "WHERE id = ?1", -1, scene, NULL);
	sqlite3_prepare_v2(handle,
			   "INSERT INTO observation (uuid, scene_id, annotator_id, emotion_id, "
			   "role, intensity, brows_inner_l, brows_inner_r, brows_medial_l, "
			   "brows_medial_r, brows_outer_l, brows_outer_r, lids_upper_l, "
			   "lids_upper_r, lids_lower_l, lids_lower_r, blink_rate, eyes_moisture, "
			   "eyes_pupil, eyes_magnitude, eyes_direction, eyes_frequency, "
			   "head_pitch, head_yaw, head_roll, notes, created_at, updated_at) "
			   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, "
			   "?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, '', "
			   "'2024-01-01T00:00:00.000Z', '2024-01-01T00:00:00.000Z')",
			   -1, observation, NULL);
}

/* Inserts the scene of observation number i when it starts one. */
static void insert_scene(struct bench_database *bench, sqlite3 *handle,
			 sqlite3_stmt *scene, long i)
{
	if (i % OBSERVATIONS_PER_SCENE != 0)
		return;
	long scene_number = i / OBSERVATIONS_PER_SCENE;
	sqlite3_bind_int64(scene, 1,
			   bench->characters[scene_number % (FILMS * CHARACTERS_PER_FILM)]);
	sqlite3_bind_int64(scene, 2, scene_number * 1000);
	sqlite3_bind_int64(scene, 3, scene_number * 1000 + 2000);
	if (sqlite3_step(scene) != SQLITE_DONE)
		die("inserting a scene", sqlite3_errmsg(handle));
	sqlite3_reset(scene);
	bench->scene_id = sqlite3_last_insert_rowid(handle);
}

/* Adds observations until the database holds total, in one transaction. */
static void grow_database(struct bench_database *bench, long total)
{
	struct db *db;
	struct olhar_error err;
	error_clear(&err);
	if (db_open(bench->path, false, false, &db, &err))
		die(bench->path, err.message);
	sqlite3 *handle = db_handle(db);
	/* Loading is not what is measured: skip the parent-row checks (every
	 * id bound below exists) and keep the pages in memory. */
	exec_sql(handle, "PRAGMA foreign_keys = OFF");
	exec_sql(handle, "PRAGMA cache_size = -262144");
	exec_sql(handle, "BEGIN IMMEDIATE");
	sqlite3_stmt *scene, *observation;
	prepare_inserts(handle, &scene, &observation);
	for (long i = bench->count; i < total; i++) {
		insert_scene(bench, handle, scene, i);
		char uuid[40];
		snprintf(uuid, sizeof uuid, "00000000-0000-4000-8000-%012x", (unsigned)i);
		sqlite3_bind_text(observation, 1, uuid, -1, SQLITE_TRANSIENT);
		sqlite3_bind_int64(observation, 2, bench->scene_id);
		sqlite3_bind_int64(observation, 3, bench->annotators[i % ANNOTATORS]);
		long scene_number = i / OBSERVATIONS_PER_SCENE;
		sqlite3_bind_int64(observation, 4, bench->emotions[scene_number % STATES]);
		sqlite3_bind_text(observation, 5,
				  db_roles[next_random(&bench->random) % DB_ROLE_COUNT], -1,
				  SQLITE_STATIC);
		if (next_random(&bench->random) % 2)
			sqlite3_bind_double(observation, 6,
					    (double)(next_random(&bench->random) % 101) / 100.0);
		else
			sqlite3_bind_null(observation, 6);
		bind_values(observation, &bench->random);
		if (sqlite3_step(observation) != SQLITE_DONE)
			die("inserting an observation", sqlite3_errmsg(handle));
		sqlite3_reset(observation);
	}
	sqlite3_finalize(scene);
	sqlite3_finalize(observation);
	exec_sql(handle, "COMMIT");
	db_close(db);
	bench->count = total;
}

/* The bare scan: compile's own SELECT (db_observation_sql of
 * compile_observation_filter's filter), every column of every row read in
 * the type the schema declares it, the texts through sqlite3_column_text
 * without a copy. Returns seconds. */
static double time_scan(const char *path)
{
	struct db *db;
	struct olhar_error err;
	error_clear(&err);
	if (db_open(path, false, true, &db, &err))
		die(path, err.message);
	struct db_observation_filter filter;
	compile_observation_filter(NULL, &filter);
	char *sql = db_observation_sql(&filter, false, false);
	double start = now_seconds();
	sqlite3_stmt *statement;
	if (sqlite3_prepare_v2(db_handle(db), sql, -1, &statement, NULL) != SQLITE_OK)
		die("preparing the scan", sqlite3_errmsg(db_handle(db)));
	/* Each column's declared type: 'i' INTEGER, 'r' REAL, 't' TEXT. */
	char types[64];
	int count = sqlite3_column_count(statement);
	if (count >= (int)sizeof types)
		die("the scan", "more columns than expected");
	for (int c = 0; c < count; c++) {
		const char *declared = sqlite3_column_decltype(statement, c);
		types[c] = declared == NULL ? '?' : declared[0] == 'I' ? 'i'
					       : declared[0] == 'R' ? 'r'
					       : declared[0] == 'T' ? 't' : '?';
		if (types[c] == '?')
			die("the scan", "a column of no declared type");
	}
	uint64_t sum = 0;
	while (sqlite3_step(statement) == SQLITE_ROW) {
		for (int c = 0; c < count; c++) {
			if (types[c] == 'i') {
				sum += (uint64_t)sqlite3_column_int64(statement, c);
			} else if (types[c] == 'r') {
				sum += (uint64_t)sqlite3_column_double(statement, c);
			} else {
				const unsigned char *text = sqlite3_column_text(statement, c);
				sum += text ? text[0] : 0;
			}
		}
	}
	sqlite3_finalize(statement);
	double seconds = now_seconds() - start;
	free(sql);
	db_close(db);
	if (sum == 0)
		die("the scan", "read nothing");
	return seconds;
}

/* compile_run over the whole database. Returns seconds. */
static double time_compile(const char *path)
{
	struct db *db;
	struct olhar_error err;
	error_clear(&err);
	if (db_open(path, false, false, &db, &err))
		die(path, err.message);
	struct compile_options options = { 0 };
	options.min_observations = 1;
	struct compile_report report;
	double start = now_seconds();
	if (compile_run(db, &options, &report, &err))
		die("compile", err.message);
	double seconds = now_seconds() - start;
	if (report.done_count != STATES)
		die("compile", "did not compile every state");
	compile_report_free(&report);
	db_close(db);
	return seconds;
}

/* BENCH_REPETITIONS pairs of the scan and the compile, interleaved, so
 * that both meet the same load. */
static void measure(const char *path, double *scan, double *compile)
{
	time_scan(path); /* warm the page cache */
	for (int pair = 0; pair < BENCH_REPETITIONS; pair++) {
		scan[pair] = time_scan(path);
		compile[pair] = time_compile(path);
	}
}

/* BENCH_REPETITIONS runs of this program compiling path in a process of
 * its own (--compile-once); fills their peak resident memory in KiB. */
static void measure_peak(const char *self, const char *path, double *peak_kib)
{
	const char *args[] = { self, "--compile-once", path, NULL };
	for (int run = 0; run < BENCH_REPETITIONS; run++) {
		long peak = 0;
		bench_child(args, NULL, &peak);
		peak_kib[run] = (double)peak;
	}
}

int main(int argc, char **argv)
{
	if (argc == 3 && strcmp(argv[1], "--compile-once") == 0) {
		time_compile(argv[2]);
		return 0;
	}
	if (argc != 2) {
		fprintf(stderr, "usage: bench_compile WORK_DIR\n");
		return 2;
	}
	static const long sizes[] = { 250000, 500000, 1000000 };
	double compile_seconds[3][BENCH_REPETITIONS], scan_seconds[3][BENCH_REPETITIONS];
	double peak_kib[3][BENCH_REPETITIONS];
	struct bench_database bench;
	create_database(&bench, argv[1]);
	for (int i = 0; i < 3; i++) {
		double start = now_seconds();
		grow_database(&bench, sizes[i]);
		fprintf(stderr, "bench_compile: %ld observations (%.1f s to add)\n", sizes[i],
			now_seconds() - start);
		measure(bench.path, scan_seconds[i], compile_seconds[i]);
		measure_peak(argv[0], bench.path, peak_kib[i]);
		for (int pair = 0; pair < BENCH_REPETITIONS; pair++)
			printf("compile of %ld observations: %.3f s; bare scan %.3f s\n",
			       sizes[i], compile_seconds[i][pair], scan_seconds[i][pair]);
	}
	remove(bench.path);
	char side[4200];
	snprintf(side, sizeof side, "%s-wal", bench.path);
	remove(side);
	snprintf(side, sizeof side, "%s-shm", bench.path);
	remove(side);
	double medians[3];
	for (int i = 0; i < 3; i++) {
		struct bench_spread ratio = bench_ratios(compile_seconds[i], scan_seconds[i],
							 BENCH_REPETITIONS);
		medians[i] = bench_spread_of(compile_seconds[i], BENCH_REPETITIONS).median;
		double scan = bench_spread_of(scan_seconds[i], BENCH_REPETITIONS).median;
		char work[96], olhar[32], baseline[48], target[16];
		snprintf(work, sizeof work, "compile %ld observations, %d states",
			 sizes[i], STATES);
		snprintf(olhar, sizeof olhar, "%.3f s", medians[i]);
		snprintf(baseline, sizeof baseline, "%.3f s (bare scan)", scan);
		snprintf(target, sizeof target, "<= %.1f", TARGET_RATIO);
		bench_row(work, olhar, baseline, ratio, target,
			  ratio.median <= TARGET_RATIO);
	}
	/* The cost per observation at 1,000,000 against 250,000, pair by
	 * pair. */
	double large[BENCH_REPETITIONS], small[BENCH_REPETITIONS];
	for (int pair = 0; pair < BENCH_REPETITIONS; pair++) {
		large[pair] = compile_seconds[2][pair] / (double)sizes[2];
		small[pair] = compile_seconds[0][pair] / (double)sizes[0];
	}
	struct bench_spread growth = bench_ratios(large, small, BENCH_REPETITIONS);
	char olhar[32], baseline[32];
	snprintf(olhar, sizeof olhar, "%.3f us", medians[2] / (double)sizes[2] * 1e6);
	snprintf(baseline, sizeof baseline, "%.3f us", medians[0] / (double)sizes[0] * 1e6);
	bench_row("compile cost per observation, 1000000 vs 250000", olhar, baseline,
		  growth, "<= 1.25 (linear)", growth.median <= 1.25);
	/* Peak memory at 1,000,000 against 250,000, run by run. */
	struct bench_spread memory = bench_ratios(peak_kib[2], peak_kib[0],
						  BENCH_REPETITIONS);
	char target[24];
	snprintf(olhar, sizeof olhar, "%.1f MiB",
		 bench_spread_of(peak_kib[2], BENCH_REPETITIONS).median / 1024.0);
	snprintf(baseline, sizeof baseline, "%.1f MiB",
		 bench_spread_of(peak_kib[0], BENCH_REPETITIONS).median / 1024.0);
	snprintf(target, sizeof target, "<= %.1f (flat)", TARGET_MEMORY);
	bench_row("compile peak memory, 1000000 vs 250000", olhar, baseline, memory,
		  target, memory.median <= TARGET_MEMORY);
	return 0;
}
