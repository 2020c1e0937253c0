/*
 * bench_version WORK_DIR: how long `olhar --version` takes (docs/design.md §10:
 * under 5 ms), the start-up cost every command pays, against starting
 * /bin/true, the least a process can cost.
 *
 * Each is started RUNS times with fork/exec and waited for; the mean wall
 * time per start counts. Prints the ROW line of bench/run.sh.
 */
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define RUNS 200

/* Seconds on the monotonic clock. */
static double now(void)
{
	struct timespec time_now;
	clock_gettime(CLOCK_MONOTONIC, &time_now);
	return (double)time_now.tv_sec + (double)time_now.tv_nsec / 1e9;
}

/* Mean seconds to start program with argument, run it and reap it;
 * exits when the program cannot be run. */
static double mean_start(const char *program, const char *argument)
{
	double begin = now();
	for (int i = 0; i < RUNS; i++) {
		pid_t child = fork();
		if (child == 0) {
			freopen("/dev/null", "w", stdout);
			execl(program, program, argument, (char *)NULL);
			_exit(127);
		}
		int status = 0;
		waitpid(child, &status, 0);
		if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
			fprintf(stderr, "bench_version: %s %s failed\n", program,
				argument ? argument : "");
			exit(1);
		}
	}
	return (now() - begin) / RUNS;
}

int main(int argc, char **argv)
{
	(void)argc;
	(void)argv;
	const char *olhar = getenv("OLHAR_BIN");
	if (olhar == NULL) {
		fprintf(stderr, "bench_version: set OLHAR_BIN to the olhar binary\n");
		return 1;
	}
	double baseline = mean_start("/bin/true", NULL);
	double version = mean_start(olhar, "--version");
	printf("olhar --version: %.2f ms per run; /bin/true: %.2f ms\n",
	       version * 1e3, baseline * 1e3);
	printf("ROW\tolhar --version\t%.2f ms\t%.2f ms (/bin/true)\t%.2f\t"
	       "under 5 ms\t%s\n",
	       version * 1e3, baseline * 1e3, version / baseline,
	       version < 0.005 ? "ok" : "MISSED");
	return 0;
}
