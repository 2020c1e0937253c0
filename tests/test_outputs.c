/*
 * Where olhar's outputs go (README, "Files olhar writes"): a regular file
 * is replaced atomically and keeps its permissions; a character device, a
 * FIFO, /dev/stdout are written directly and stay what they are; a
 * symbolic link (or a chain of them, or one that dangles) is followed and
 * stays a link; a folder, a socket or a block device is refused. Every
 * writer is tried: generate -o/--trace/--events, annotate export -o, plot
 * and preview -o, gdl fmt --in-place, gdl export and compile --out-dir,
 * db backup. Devices are made with mknod in the scratch folder (root
 * only); nothing outside it is touched.
 */
/* mknod(2), makedev and S_IFCHR. */
#define _DEFAULT_SOURCE

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include "base/base.h"
#include "tests/harness.h"

/* A scratch folder with a database holding observations, and a
 * storyboard that needs no database. */
struct fixture {
	char *dir;
	char *db;
	char *story;
};

static int setup(void **state)
{
	struct fixture *fixture = xcalloc(1, sizeof *fixture);
	fixture->dir = scratch_dir();
	fixture->db = path_join(fixture->dir, "olhar.db");
	fixture->story = path_join(fixture->dir, "story.gdl");
	file_write(fixture->story, "Storyboard = {\n  { \"default\", \"talking\", 60 },\n"
				   "  { \"lookTo\", \"up\", 17.0, 20 },\n}\n");
	olhar_ok(fixture->db, "db", "init", NULL);
	table_6_2_add(fixture->db, true);
	*state = fixture;
	return 0;
}

static int teardown(void **state)
{
	struct fixture *fixture = *state;
	scratch_remove(fixture->dir);
	free(fixture->dir);
	free(fixture->db);
	free(fixture->story);
	free(fixture);
	return 0;
}

/* Runs olhar --db DB with the arguments and expects status. */
static void run_expect(const struct fixture *fixture, struct run_result *run,
		       int status, const char *const *arguments)
{
	const char *argv[16] = { "--db", fixture->db };
	size_t count = 2;
	for (size_t i = 0; arguments[i] && count < 15; i++)
		argv[count++] = arguments[i];
	argv[count] = NULL;
	run_olhar_argv(run, NULL, argv);
	if (run->status != status)
		fail_msg("%s %s: exit %d, expected %d\n%s%s", arguments[0], arguments[1],
			 run->status, status, run->out, run->err);
}

/* The names in dir that are temporaries (NAME.tmp-*), one a line. */
static char *temporaries(const char *dir)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "find '%s' -name '*.tmp-*'", dir), 0);
	return out;
}

/* Fails unless path is a character device with the given numbers. */
static void assert_device(const char *path, unsigned major_number,
			  unsigned minor_number)
{
	struct stat info;
	assert_int_equal(lstat(path, &info), 0);
	if (!S_ISCHR(info.st_mode))
		fail_msg("%s is no longer a character device", path);
	assert_int_equal(major(info.st_rdev), major_number);
	assert_int_equal(minor(info.st_rdev), minor_number);
}

/* Every writer writes through a character device (the null device, made
 * in the scratch folder) and leaves it a device. */
static void test_a_device_is_written_not_replaced(void **state)
{
	struct fixture *fixture = *state;
	if (geteuid() != 0)
		skip(); /* mknod needs root; the FIFO test covers direct writes */
	static const char *const names[] = { "null-fap", "null-trace", "null-events",
					     "null-export", "null-svg", "null-html",
					     "null-backup" };
	char *devices[7];
	for (int i = 0; i < 7; i++) {
		devices[i] = path_join(fixture->dir, names[i]);
		assert_int_equal(mknod(devices[i], S_IFCHR | 0666, makedev(1, 3)), 0);
	}
	struct run_result run;
	const char *generate[] = { "generate", fixture->story, "-o", devices[0], "--trace",
				   devices[1], "--events", devices[2], NULL };
	run_expect(fixture, &run, 0, generate);
	run_result_free(&run);
	const char *export[] = { "annotate", "export", "-o", devices[3], NULL };
	run_expect(fixture, &run, 0, export);
	run_result_free(&run);
	const char *plot[] = { "plot", fixture->story, "-o", devices[4], NULL };
	run_expect(fixture, &run, 0, plot);
	run_result_free(&run);
	const char *preview[] = { "preview", fixture->story, "-o", devices[5], NULL };
	run_expect(fixture, &run, 0, preview);
	run_result_free(&run);
	/* A backup is a database file: a device is refused, and kept. */
	const char *backup[] = { "db", "backup", devices[6], NULL };
	run_expect(fixture, &run, 3, backup);
	char expected[512];
	snprintf(expected, sizeof expected,
		 "olhar: %s: is not a regular file; a backup is an SQLite database "
		 "file: give a file name\n", devices[6]);
	assert_string_equal(run.err, expected);
	run_result_free(&run);
	for (int i = 0; i < 7; i++) {
		assert_device(devices[i], 1, 3);
		free(devices[i]);
	}
	char *left = temporaries(fixture->dir);
	assert_string_equal(left, "");
	free(left);
}

/* A FIFO gets the same bytes a file would, and stays a FIFO. */
static void test_a_fifo_is_written_not_replaced(void **state)
{
	struct fixture *fixture = *state;
	char *fifo = path_join(fixture->dir, "pipe");
	char *file = path_join(fixture->dir, "file.fap");
	char *got = path_join(fixture->dir, "got.fap");
	assert_int_equal(mkfifo(fifo, 0644), 0);
	struct run_result run;
	const char *to_file[] = { "generate", fixture->story, "-o", file, NULL };
	run_expect(fixture, &run, 0, to_file);
	run_result_free(&run);
	/* A reader on the other end, as `olhar ... -o pipe` expects one. */
	assert_int_equal(shell(NULL,
			       "(timeout 60 cat '%s' > '%s' &) ; timeout 60 '%s' "
			       "generate '%s' -o '%s' 2>/dev/null; sleep 0.2",
			       fifo, got, olhar_binary(), fixture->story, fifo),
			 0);
	char *expected = file_read(file);
	char *through = file_read(got);
	assert_non_null(through);
	assert_string_equal(through, expected);
	free(expected);
	free(through);
	struct stat info;
	assert_int_equal(lstat(fifo, &info), 0);
	assert_true(S_ISFIFO(info.st_mode));
	/* A backup into a FIFO is refused, without waiting for a reader. */
	const char *backup[] = { "db", "backup", fifo, NULL };
	run_expect(fixture, &run, 3, backup);
	run_result_free(&run);
	assert_int_equal(lstat(fifo, &info), 0);
	assert_true(S_ISFIFO(info.st_mode));
	free(got);
	free(file);
	free(fifo);
}

/* /dev/stdout is standard output itself: appended to when the shell
 * appends, never replaced. */
static void test_dev_stdout_is_standard_output(void **state)
{
	struct fixture *fixture = *state;
	char *log = path_join(fixture->dir, "log.txt");
	file_write(log, "before\n");
	assert_int_equal(shell(NULL, "'%s' --db '%s' annotate export -o /dev/stdout >> "
				     "'%s'",
			       olhar_binary(), fixture->db, log),
			 0);
	char *text = file_read(log);
	assert_true(strncmp(text, "before\nid,uuid,film,character,", 26) == 0);
	free(text);
	char *left = temporaries(fixture->dir);
	assert_string_equal(left, "");
	free(left);
	free(log);
}

/* A symbolic link is followed to its target (through a chain, from its
 * own folder), which is replaced with its permissions kept; the link
 * stays a link; a dangling one makes its target. */
static void test_symbolic_links_are_followed(void **state)
{
	struct fixture *fixture = *state;
	char *sub = path_join(fixture->dir, "sub");
	assert_int_equal(mkdir(sub, 0755), 0);
	char *target = path_join(sub, "real.csv");
	file_write(target, "old\n");
	assert_int_equal(chmod(target, 0600), 0);
	char *link = path_join(fixture->dir, "link.csv");
	char *chain = path_join(fixture->dir, "chain.csv");
	assert_int_equal(symlink("sub/real.csv", link), 0);
	assert_int_equal(symlink("link.csv", chain), 0);
	struct run_result run;
	const char *export[] = { "annotate", "export", "-o", chain, NULL };
	run_expect(fixture, &run, 0, export);
	run_result_free(&run);
	struct stat info;
	assert_int_equal(lstat(chain, &info), 0);
	assert_true(S_ISLNK(info.st_mode));
	assert_int_equal(lstat(link, &info), 0);
	assert_true(S_ISLNK(info.st_mode));
	assert_int_equal(lstat(target, &info), 0);
	assert_true(S_ISREG(info.st_mode));
	assert_int_equal(info.st_mode & 0777, 0600);
	char *text = file_read(target);
	assert_true(strncmp(text, "id,uuid,film,", 13) == 0);
	free(text);
	/* A dangling link: the file it names is made. */
	char *dangling = path_join(fixture->dir, "dangling.svg");
	char *made = path_join(sub, "new.svg");
	assert_int_equal(symlink("sub/new.svg", dangling), 0);
	const char *plot[] = { "plot", fixture->story, "-o", dangling, NULL };
	run_expect(fixture, &run, 0, plot);
	run_result_free(&run);
	assert_int_equal(lstat(dangling, &info), 0);
	assert_true(S_ISLNK(info.st_mode));
	text = file_read(made);
	assert_non_null(strstr(text, "<svg"));
	free(text);
	/* gdl fmt --in-place edits the file a link leads to. */
	char *expression = path_join(sub, "joy.gdl");
	char *expression_link = path_join(fixture->dir, "joy.gdl");
	file_write(expression, "Animation = { mouth = \"talking\" }\n");
	assert_int_equal(symlink("sub/joy.gdl", expression_link), 0);
	const char *fmt[] = { "gdl", "fmt", "--in-place", expression_link, NULL };
	run_expect(fixture, &run, 0, fmt);
	run_result_free(&run);
	assert_int_equal(lstat(expression_link, &info), 0);
	assert_true(S_ISLNK(info.st_mode));
	text = file_read(expression);
	assert_non_null(strstr(text, "mouth = \"talking\""));
	assert_string_not_equal(text, "Animation = { mouth = \"talking\" }\n");
	free(text);
	/* db backup follows a link too. */
	char *backup_target = path_join(sub, "copy.db");
	char *backup_link = path_join(fixture->dir, "copy.db");
	assert_int_equal(symlink("sub/copy.db", backup_link), 0);
	const char *backup[] = { "db", "backup", backup_link, NULL };
	run_expect(fixture, &run, 0, backup);
	run_result_free(&run);
	assert_int_equal(lstat(backup_link, &info), 0);
	assert_true(S_ISLNK(info.st_mode));
	assert_int_equal(lstat(backup_target, &info), 0);
	assert_true(S_ISREG(info.st_mode) && info.st_size > 0);
	char *left = temporaries(fixture->dir);
	assert_string_equal(left, "");
	free(left);
	free(backup_target);
	free(backup_link);
	free(expression);
	free(expression_link);
	free(dangling);
	free(made);
	free(chain);
	free(link);
	free(target);
	free(sub);
}

/* compile and gdl export write through links in their folder, and refuse
 * a FIFO there before writing anything. */
static void test_out_dir_files_follow_links(void **state)
{
	struct fixture *fixture = *state;
	char *out = path_join(fixture->dir, "gdl");
	char *elsewhere = path_join(fixture->dir, "elsewhere");
	assert_int_equal(mkdir(out, 0755), 0);
	assert_int_equal(mkdir(elsewhere, 0755), 0);
	char *link = path_join(out, "anger.gdl");
	char *target = path_join(elsewhere, "anger.gdl");
	assert_int_equal(symlink("../elsewhere/anger.gdl", link), 0);
	struct run_result run;
	const char *compile[] = { "compile", "--out-dir", out, NULL };
	run_expect(fixture, &run, 0, compile);
	run_result_free(&run);
	struct stat info;
	assert_int_equal(lstat(link, &info), 0);
	assert_true(S_ISLNK(info.st_mode));
	char *text = file_read(target);
	assert_non_null(strstr(text, "-- anger: compiled by olhar"));
	free(text);
	assert_int_equal(unlink(target), 0);
	const char *export[] = { "gdl", "export", "--out-dir", out, NULL };
	run_expect(fixture, &run, 0, export);
	run_result_free(&run);
	assert_int_equal(lstat(link, &info), 0);
	assert_true(S_ISLNK(info.st_mode));
	text = file_read(target);
	assert_non_null(strstr(text, "-- anger: compiled by olhar"));
	free(text);
	char *fifo = path_join(out, "shame.gdl");
	assert_int_equal(unlink(fifo), 0);
	assert_int_equal(mkfifo(fifo, 0644), 0);
	run_expect(fixture, &run, 3, compile);
	char expected[512];
	snprintf(expected, sizeof expected,
		 "olhar: %s: is a device or a FIFO; compile writes regular files in "
		 "--out-dir; the database and the files in %s were left as they were\n",
		 fifo, out);
	assert_string_equal(run.err, expected);
	run_result_free(&run);
	assert_int_equal(lstat(fifo, &info), 0);
	assert_true(S_ISFIFO(info.st_mode));
	run_expect(fixture, &run, 3, export);
	snprintf(expected, sizeof expected,
		 "olhar: %s: is a device or a FIFO; gdl export writes regular files "
		 "in --out-dir\n", fifo);
	assert_non_null(strstr(run.err, expected));
	run_result_free(&run);
	assert_int_equal(lstat(fifo, &info), 0);
	assert_true(S_ISFIFO(info.st_mode));
	char *left = temporaries(fixture->dir);
	assert_string_equal(left, "");
	free(left);
	free(fifo);
	free(target);
	free(link);
	free(elsewhere);
	free(out);
}

/* What cannot be written is refused with exit 3 and left as it is: a
 * folder (also through a link), a socket, a loop of links. */
static void test_what_cannot_be_written_is_refused(void **state)
{
	struct fixture *fixture = *state;
	char *folder = path_join(fixture->dir, "folder");
	char *folder_link = path_join(fixture->dir, "folder-link");
	char *socket_path = path_join(fixture->dir, "sock");
	char *loop_a = path_join(fixture->dir, "loop-a");
	char *loop_b = path_join(fixture->dir, "loop-b");
	assert_int_equal(mkdir(folder, 0755), 0);
	assert_int_equal(symlink("folder", folder_link), 0);
	assert_int_equal(symlink("loop-b", loop_a), 0);
	assert_int_equal(symlink("loop-a", loop_b), 0);
	int listener = socket(AF_UNIX, SOCK_STREAM, 0);
	assert_true(listener >= 0);
	struct sockaddr_un address = { .sun_family = AF_UNIX };
	assert_true(strlen(socket_path) < sizeof address.sun_path);
	strcpy(address.sun_path, socket_path);
	assert_int_equal(bind(listener, (struct sockaddr *)&address, sizeof address), 0);
	struct run_result run;
	char expected[512];
	const char *to_link[] = { "annotate", "export", "-o", folder_link, NULL };
	run_expect(fixture, &run, 3, to_link);
	snprintf(expected, sizeof expected,
		 "olhar: %s: is a folder (where its symbolic link leads); give a file "
		 "name\n", folder_link);
	assert_string_equal(run.err, expected);
	run_result_free(&run);
	const char *to_socket[] = { "plot", fixture->story, "-o", socket_path, NULL };
	run_expect(fixture, &run, 3, to_socket);
	snprintf(expected, sizeof expected,
		 "olhar: %s: is a socket; olhar writes to a file, a FIFO, a character "
		 "device or '-' (standard output)\n", socket_path);
	assert_string_equal(run.err, expected);
	run_result_free(&run);
	const char *to_loop[] = { "annotate", "export", "-o", loop_a, NULL };
	run_expect(fixture, &run, 3, to_loop);
	snprintf(expected, sizeof expected,
		 "olhar: %s: cannot write: Too many levels of symbolic links\n", loop_a);
	assert_string_equal(run.err, expected);
	run_result_free(&run);
	struct stat info;
	assert_int_equal(lstat(socket_path, &info), 0);
	assert_true(S_ISSOCK(info.st_mode));
	assert_int_equal(lstat(folder_link, &info), 0);
	assert_true(S_ISLNK(info.st_mode));
	close(listener);
	char *left = temporaries(fixture->dir);
	assert_string_equal(left, "");
	free(left);
	free(loop_a);
	free(loop_b);
	free(socket_path);
	free(folder_link);
	free(folder);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_a_device_is_written_not_replaced,
						setup, teardown),
		cmocka_unit_test_setup_teardown(test_a_fifo_is_written_not_replaced,
						setup, teardown),
		cmocka_unit_test_setup_teardown(test_dev_stdout_is_standard_output,
						setup, teardown),
		cmocka_unit_test_setup_teardown(test_symbolic_links_are_followed, setup,
						teardown),
		cmocka_unit_test_setup_teardown(test_out_dir_files_follow_links, setup,
						teardown),
		cmocka_unit_test_setup_teardown(test_what_cannot_be_written_is_refused,
						setup, teardown),
	};
	return cmocka_run_group_tests_name("where outputs go", tests, NULL, NULL);
}
