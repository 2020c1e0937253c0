/*
 * olhar annotate form, driven as a user drives it: through a
 * pseudo-terminal, answer after answer, with refused answers asked again;
 * and with piped standard input, where the end of the input ends the form
 * and nothing half-entered is saved.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include "base/base.h"
#include "tests/harness.h"

/* How long to wait for the form to ask something before giving up: a
 * guard against a hung test, not a timing requirement. */
#define PTY_WAIT_MS 30000

/* The key questions, in the order the form asks them: a key with two
 * sides once. */
#define KEY_QUESTIONS 14

/* The answers to the key questions, each "" (Enter) unless set. */
struct key_answers {
	const char *answers[KEY_QUESTIONS];
};

/* A database with one film, Ice Age at 24 fps. */

/* What a script whose answers end before an observation is confirmed is
 * told. */
#define UNCONFIRMED                                                          \
	"olhar: standard input: it ended before the observation under way "  \
	"was confirmed; its answers were not saved (end an observation's "   \
	"answers with 'y' to save it)\n"

static int setup(void **state)
{
	scratch_project_setup(state);
	struct scratch_project *project = *state;
	olhar_ok(project->db, "film", "add", "Ice Age", "--fps", "24", NULL);
	return 0;
}

static void expect_sql(const struct scratch_project *fixture, const char *query,
		       const char *expected)
{
	char *out = NULL;
	assert_int_equal(shell(&out, "sqlite3 '%s' \"%s\"", fixture->db, query), 0);
	assert_string_equal(out, expected);
	free(out);
}

/* Appends one observation's answers: emotion, intensity, the keys, notes
 * and the answer to "save?". */
static void observation_answers(struct strbuf *input, const char *emotion,
				const char *intensity,
				const struct key_answers *keys,
				const char *notes, const char *save)
{
	strbuf_printf(input, "%s\n%s\n", emotion, intensity);
	for (int k = 0; k < KEY_QUESTIONS; k++)
		strbuf_printf(input, "%s\n", keys->answers[k] ? keys->answers[k] : "");
	strbuf_printf(input, "%s\n%s\n", notes, save);
}

/* ---- piped input ---- */

static void test_piped_answers_save_observations(void **state)
{
	struct scratch_project *fixture = *state;
	struct strbuf input = {0};
	strbuf_append(&input, "ana\n"                 /* annotator */
			      "ice age\n00:01:35\n00:01:40\nScrat\nl\n");
	/* brows.inner both sides up, lids.upper raised, direction up-left. */
	struct key_answers surprise = { { "u", NULL, NULL, "raised", NULL, NULL,
					  NULL, NULL, NULL, "ul" } };
	observation_answers(&input, "Surpresa", "", &surprise, "Scrat, surprised",
			    "");
	/* Another observation of the scene starts from the last one's
	 * values: only what differs is typed. */
	strbuf_append(&input, "o\n");
	struct key_answers plain = { { "-", NULL, NULL, "-", NULL, NULL, NULL,
				       NULL, NULL, "-" } };
	observation_answers(&input, "medo", "0,5", &plain,
			    "'); DROP TABLE observation;--", "y");
	strbuf_append(&input, "s\n"
			      "\n00:02:00\n00:02:05\n-\n\n");
	struct key_answers fast = { { NULL } };
	fast.answers[10] = "fa";
	observation_answers(&input, "Medos-confirmados", "", &fast, "", "n");
	strbuf_append(&input, "q\n");
	struct run_result result;
	assert_int_equal(run_olhar(&result, input.data, "--db", fixture->db,
				   "annotate", "form", NULL), 0);
	strbuf_free(&input);
	assert_non_null(strstr(result.out, "saved observation 1\n"));
	assert_non_null(strstr(result.out, "saved observation 2\n"));
	assert_non_null(strstr(result.out, "discarded\n"));
	assert_non_null(strstr(result.out, "\nIce Age, 00:01:35.000 to 00:01:40.000, "
					   "Scrat, by ana: surprise\n  role=listening "
					   "brows.inner.l=up brows.inner.r=up "
					   "lids.upper.l=raised lids.upper.r=raised "
					   "eyes.direction=up-left\n  notes: Scrat, "
					   "surprised\n"));
	assert_non_null(strstr(result.out, "film [Ice Age]: "));
	assert_non_null(strstr(result.out, "character [Scrat; '-' for none]: "));
	/* The second observation's questions name the first's values. */
	assert_non_null(strstr(result.out, "emotion [surprise] (a name or alias): "));
	assert_non_null(strstr(result.out, "brows.inner [u up, d down; - center] "
					   "(Enter: up): "));
	assert_non_null(strstr(result.out, "notes [Scrat, surprised; '-' for none]: "));
	assert_string_equal(result.out + strlen(result.out) -
				    strlen("2 observations saved\n"),
			    "2 observations saved\n");
	assert_string_equal(result.err, "");
	run_result_free(&result);
	expect_sql(fixture,
		   "SELECT c.name, a.name, e.name, o.role, o.intensity, "
		   "o.brows_inner_l, o.brows_inner_r, o.lids_upper_l, "
		   "o.lids_upper_r, o.eyes_direction, o.eyes_frequency, o.notes "
		   "FROM observation o JOIN scene s ON s.id = o.scene_id JOIN "
		   "character c ON c.id = s.character_id JOIN annotator a ON a.id "
		   "= o.annotator_id JOIN emotion e ON e.id = o.emotion_id ORDER "
		   "BY o.id",
		   "Scrat|ana|surprise|listening||up|up|raised|raised|up-left|"
		   "default|Scrat, surprised\n"
		   "Scrat|ana|fear|listening|0.5|center|center|default|default|"
		   "default|default|'); DROP TABLE observation;--\n");
	expect_sql(fixture, "SELECT count(DISTINCT scene_id) FROM observation",
		   "1\n");
}

/* KEY=VALUE answers set any fields at once, with the values written as in
 * the questions, and those are not asked again; "a/b" gives two sides
 * apart; one letter is one value (d is down for head.pitch). */
static void test_key_value_answers_and_sides(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	const char *input =
		"Ice Age\n1:00\n1:05\nManny\n"
		"start=01:00 end=1:03 character=Sid role=t\n" /* at role */
		"emotion=Raiva eyes.direction=ul head.pitch=d notes=\"looked away\"\n"
		"0,8\n"                                /* intensity */
		"up/d\n\n\n\n\n\n\n\n\n"        /* brows.inner ... eyes.magnitude */
		"eyes.frequency=slow\n"               /* at eyes.frequency */
		"\n\n"                                /* head.yaw, head.roll */
		"y\nq\n";
	assert_int_equal(run_olhar(&result, input, "--db", fixture->db, "annotate",
				   "form", "--annotator", "rui", NULL),
			 0);
	/* Neither eyes.direction, head.pitch nor notes is asked. */
	assert_null(strstr(result.out, "eyes.direction ["));
	assert_null(strstr(result.out, "head.pitch ["));
	assert_null(strstr(result.out, "notes ("));
	assert_non_null(strstr(result.out, "head.yaw [l left, r right; - default] "
					   "(Enter: default): "));
	assert_non_null(strstr(result.out, "saved observation 1\n"));
	run_result_free(&result);
	expect_sql(fixture,
		   "SELECT c.name, s.start_ms, s.end_ms, e.name, o.role, o.intensity, "
		   "o.brows_inner_l, o.brows_inner_r, o.eyes_direction, "
		   "o.eyes_frequency, o.head_pitch, o.notes FROM observation o JOIN "
		   "scene s ON s.id = o.scene_id JOIN character c ON c.id = "
		   "s.character_id JOIN emotion e ON e.id = o.emotion_id",
		   "Sid|60000|63000|anger|talking|0.8|up|down|up-left|slow|down|"
		   "looked away\n");
	/* A refused word refuses the whole answer, which is asked again;
	 * --sides asks each side. */
	input = "Ice Age\n2:00\n2:05\n\n\n"
		"anger eyes.direction=up\n"          /* not KEY=VALUE: an emotion */
		"emotion=anger eyes.direction=upleft\n"
		"emotion=anger\n\n"
		"u\nd\n";
	/* The answers end before the observation is confirmed: nothing of
	 * it is saved, and a script is told so. */
	assert_int_equal(run_olhar(&result, input, "--db", fixture->db, "annotate",
				   "form", "--annotator", "rui", "--sides", NULL),
			 1);
	assert_string_equal(result.err, UNCONFIRMED);
	assert_non_null(strstr(result.out, "  unknown emotion 'anger "
					   "eyes.direction=up'"));
	assert_non_null(strstr(result.out, "  eyes.direction: unknown value "
					   "'upleft'; did you mean 'up-left'?"));
	assert_non_null(strstr(result.out, "brows.inner.l [u up, d down; - center] "
					   "(Enter: center): brows.inner.r [u up, "
					   "d down; - center] (Enter: center): "
					   "brows.medial.l ["));
	run_result_free(&result);
	expect_sql(fixture, "SELECT count(*) FROM observation", "1\n");
}

static void test_the_end_of_input_saves_nothing_half_entered(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	/* The input ends in the middle of the keys of the second observation. */
	struct strbuf input = {0};
	strbuf_append(&input, "Ice Age\n1:00\n1:05\n\n\n");
	struct key_answers plain = { { NULL } };
	observation_answers(&input, "anger", "", &plain, "", "y");
	strbuf_append(&input, "o\nshame\n0.3\nup\ndown\n");
	assert_int_equal(run_olhar(&result, input.data, "--db", fixture->db,
				   "annotate", "form", "--annotator", "rui", NULL),
			 1);
	assert_string_equal(result.err, UNCONFIRMED);
	strbuf_free(&input);
	assert_non_null(strstr(result.out, "saved observation 1\n"));
	/* It ends on the question of brows.outer, not answered. */
	const char *ending = "brows.outer [u up, d down; - center] (Enter: "
			     "center): \n1 observation saved\n";
	assert_string_equal(result.out + strlen(result.out) - strlen(ending),
			    ending);
	assert_null(strstr(result.out, "an answer is required"));
	/* With --annotator the form does not ask for one. */
	assert_null(strstr(result.out, "annotator (your name"));
	run_result_free(&result);
	expect_sql(fixture, "SELECT e.name, a.name FROM observation o JOIN emotion "
			    "e ON e.id = o.emotion_id JOIN annotator a ON a.id = "
			    "o.annotator_id",
		   "anger|rui\n");
	/* No input at all. */
	assert_int_equal(run_olhar(&result, NULL, "--db", fixture->db, "annotate",
				   "form", NULL), 0);
	assert_string_equal(result.out + strlen(result.out) -
				    strlen("0 observations saved\n"),
			    "0 observations saved\n");
	run_result_free(&result);
	expect_sql(fixture, "SELECT count(*) FROM observation", "1\n");
}

static void test_bad_options_are_errors(void **state)
{
	struct scratch_project *fixture = *state;
	struct run_result result;
	assert_int_equal(run_olhar(&result, "", "--db", fixture->db, "annotate",
				   "form", "--film", "Ice Ag", NULL), 1);
	assert_string_equal(result.err, "olhar: --film: unknown film 'Ice Ag'; did "
					"you mean 'Ice Age'? (add it with 'olhar "
					"film add', or see 'olhar film list')\n");
	assert_string_equal(result.out, "");
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, "", "--db", fixture->db, "annotate",
				   "form", "extra", NULL), 2);
	run_result_free(&result);
}

/* ---- through a pseudo-terminal ---- */

/* A running form on a pseudo-terminal and what it has written so far. */
struct pty_session {
	pid_t pid;
	int fd;
	struct strbuf seen;
	size_t consumed;   /* what earlier expectations matched */
};

/* Starts olhar --db DB annotate form ARGS... on a new pseudo-terminal. */
static void pty_start(struct pty_session *session, const char *db,
		      const char *extra)
{
	memset(session, 0, sizeof *session);
	struct winsize size = { 40, 200, 0, 0 };
	session->pid = forkpty(&session->fd, NULL, NULL, &size);
	assert_true(session->pid >= 0);
	if (session->pid == 0) {
		unsetenv("OLHAR_DB");
		setenv("NO_COLOR", "1", 1);
		const char *argv[] = { olhar_binary(), "--db", db, "annotate",
				       "form", extra, NULL };
		execv(argv[0], (char *const *)argv);
		_exit(127);
	}
}

/* Reads what the form writes until text appears after the last match.
 * Fails the test when it does not come. */
static void pty_expect(struct pty_session *session, const char *text)
{
	for (;;) {
		const char *found = session->seen.data
					    ? strstr(session->seen.data +
							     session->consumed,
						     text)
					    : NULL;
		if (found) {
			session->consumed = (size_t)(found - session->seen.data) +
					    strlen(text);
			return;
		}
		struct pollfd poller = { session->fd, POLLIN, 0 };
		int ready = poll(&poller, 1, PTY_WAIT_MS);
		char chunk[4096];
		ssize_t got = ready > 0 ? read(session->fd, chunk, sizeof chunk) : -1;
		if (got <= 0)
			fail_msg("the form never wrote '%s'; it wrote:\n%s", text,
				 session->seen.data ? session->seen.data : "");
		strbuf_append_bytes(&session->seen, chunk, (size_t)got);
	}
}

/* Types one answer and Enter. */
static void pty_send(struct pty_session *session, const char *answer)
{
	struct strbuf line = {0};
	strbuf_printf(&line, "%s\r", answer);
	assert_int_equal(write(session->fd, line.data, line.length),
			 (ssize_t)line.length);
	strbuf_free(&line);
}

/* Waits for question, then answers it. */
static void pty_answer(struct pty_session *session, const char *question,
		       const char *answer)
{
	pty_expect(session, question);
	pty_send(session, answer);
}

/* Reads the rest of the output and returns the form's exit status. */
static int pty_finish(struct pty_session *session)
{
	char chunk[4096];
	for (;;) {
		struct pollfd poller = { session->fd, POLLIN, 0 };
		if (poll(&poller, 1, PTY_WAIT_MS) <= 0)
			break;
		ssize_t got = read(session->fd, chunk, sizeof chunk);
		if (got <= 0)
			break;
		strbuf_append_bytes(&session->seen, chunk, (size_t)got);
	}
	close(session->fd);
	int status = 0;
	assert_int_equal(waitpid(session->pid, &status, 0), session->pid);
	strbuf_free(&session->seen);
	return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* The 19 key questions, in the order the form asks them. */
static const char *const key_questions[KEY_QUESTIONS] = {
	"brows.inner [",    "brows.medial [",  "brows.outer [",
	"lids.upper [",     "lids.lower [",    "blink.rate [",
	"eyes.moisture [",  "eyes.pupil [",    "eyes.magnitude [",
	"eyes.direction [", "eyes.frequency [", "head.pitch [",
	"head.yaw [",       "head.roll [",
};

static void test_a_session_on_a_terminal(void **state)
{
	struct scratch_project *fixture = *state;
	struct pty_session session;
	pty_start(&session, fixture->db, NULL);
	pty_answer(&session, "annotator (your name; Enter: none): ", "");
	pty_answer(&session, "film: ", "Ice Ag");
	pty_expect(&session, "  unknown film 'Ice Ag'; did you mean 'Ice Age'?");
	pty_answer(&session, "film: ", "Ice Age");
	pty_answer(&session, "start (", "00:04:");
	pty_expect(&session, "  timecode '00:04:' is incomplete: the seconds are "
			     "missing");
	pty_answer(&session, "start (", "00:13:05");
	pty_answer(&session, "end (", "00:13:00");
	pty_expect(&session, "  the end must not be earlier than the start "
			     "00:13:05.000");
	pty_answer(&session, "end (", "00:13:06:12");
	pty_answer(&session, "character (Enter: none): ", "Manny");
	pty_answer(&session, "role [t talking, l listening, s silent; - unknown] "
			     "(Enter: unknown): ",
		   "t");
	pty_answer(&session, "emotion (", "shamme");
	pty_expect(&session, "  unknown emotion 'shamme'; did you mean 'shame'?");
	pty_answer(&session, "emotion (", "Arrogância");
	pty_answer(&session, "intensity (", "strong");
	pty_expect(&session, "  'strong' is not a decimal number");
	pty_answer(&session, "intensity (", "0,8");
	for (int k = 0; k < KEY_QUESTIONS; k++) {
		const char *answer = "";
		if (k == 0) {
			pty_answer(&session, key_questions[k], "x");
			pty_expect(&session, "  unknown value 'x' (allowed: u up, d down, "
					     "or - for center)");
			answer = "d/-";
		} else if (k == 6) {
			/* One letter is one value: d is dry, not default. */
			answer = "d";
		} else if (k == 9) {
			pty_answer(&session, key_questions[k], "u");
			pty_expect(&session, "eyes.frequency [f fast, s slow, i fixation; "
					     "- default] (Enter: default): ");
			pty_send(&session, "");
			pty_answer(&session, key_questions[k + 2], "d");
			k += 2;
			continue;
		}
		pty_answer(&session, key_questions[k], answer);
	}
	pty_answer(&session, "notes (Enter: none): ", "ironic with Sid");
	pty_expect(&session, "Ice Age, 00:13:05.000 to 00:13:06.500, Manny: "
			     "arrogance");
	pty_expect(&session, "  role=talking intensity=0.8 brows.inner.l=down "
			     "eyes.moisture=dry eyes.direction=up head.pitch=down");
	pty_answer(&session, "save this observation? [Y/n]: ", "maybe");
	pty_expect(&session, "  answer y (save) or n (discard)");
	pty_answer(&session, "save this observation? [Y/n]: ", "y");
	pty_expect(&session, "saved observation 1");
	pty_answer(&session, "next: ", "x");
	pty_expect(&session, "  answer o, s or q");
	pty_answer(&session, "next: ", "q");
	pty_expect(&session, "1 observation saved");
	assert_int_equal(pty_finish(&session), 0);
	expect_sql(fixture,
		   "SELECT c.name, e.name, o.role, o.intensity, s.start_ms, "
		   "s.end_ms, o.brows_inner_l, o.eyes_moisture, o.eyes_direction, "
		   "o.head_pitch, o.notes FROM observation o JOIN scene s ON s.id "
		   "= o.scene_id JOIN character c ON c.id = s.character_id JOIN "
		   "emotion e ON e.id = o.emotion_id",
		   "Manny|arrogance|talking|0.8|785000|786500|down|dry|up|down|"
		   "ironic with Sid\n");
}

static void test_ctrl_d_on_a_terminal_ends_the_form(void **state)
{
	struct scratch_project *fixture = *state;
	struct pty_session session;
	pty_start(&session, fixture->db, "--film=Ice Age");
	pty_answer(&session, "annotator (your name; Enter: none): ", "ana");
	pty_answer(&session, "film [Ice Age]: ", "");
	pty_answer(&session, "start (", "1:00");
	pty_answer(&session, "end (", "1:02");
	pty_answer(&session, "character (Enter: none): ", "");
	pty_answer(&session, "role [", "");
	pty_answer(&session, "emotion (", "anger");
	pty_expect(&session, "intensity (");
	/* Ctrl-D at the start of a line: the end of the input. */
	assert_int_equal(write(session.fd, "\x04", 1), 1);
	pty_expect(&session, "the observation under way was not saved\r\n"
			     "0 observations saved");
	assert_int_equal(pty_finish(&session), 0);
	expect_sql(fixture, "SELECT count(*) FROM observation", "0\n");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_piped_answers_save_observations,
						setup,
			scratch_project_teardown),
		cmocka_unit_test_setup_teardown(test_key_value_answers_and_sides,
						setup, scratch_project_teardown),
		cmocka_unit_test_setup_teardown(
			test_the_end_of_input_saves_nothing_half_entered, setup,
			scratch_project_teardown),
		cmocka_unit_test_setup_teardown(test_bad_options_are_errors, setup,
						scratch_project_teardown),
		cmocka_unit_test_setup_teardown(test_a_session_on_a_terminal, setup,
						scratch_project_teardown),
		cmocka_unit_test_setup_teardown(
			test_ctrl_d_on_a_terminal_ends_the_form, setup,
			scratch_project_teardown),
	};
	return cmocka_run_group_tests_name("form", tests, NULL, NULL);
}
