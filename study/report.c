/*
 * study/report.c: `olhar study report`: the answers the database holds
 * for a study, per condition and question (n, mean, median, Student's 95 %
 * interval), the paired comparison of design.compare by Wilcoxon's
 * signed-rank test, Friedman's test for three conditions or more, each
 * choice question's confusion matrix with its accuracy against chance,
 * and a chart of the ratings like the thesis' Figure 6.2 (docs/study.md,
 * "The report").
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db/db.h"
#include "study/internal.h"
#include "view/view.h"

/* A scene index that means "every scene". */
#define ALL_SCENES ((size_t)-1)
/* A condition index for ratings of the session, of no condition. */
#define NO_CONDITION ((size_t)-1)

struct rating {
	size_t session;                 /* index into the sessions seen */
	size_t question, scene, condition;
	double value;
};

struct choice {
	size_t question, scene;
	int chosen;                     /* a condition, -1: "none" */
};

/* A free-text answer: its session (1, 2, ... as imported), question,
 * scene and condition (ALL_SCENES, NO_CONDITION: none) and its text. */
struct text_answer {
	size_t session, question, scene, condition;
	char *text;
};

/* Everything read for the report. */
struct results {
	const struct gdl_study *spec;
	size_t session_count;
	int last_session;
	size_t rating_count, choice_count, text_count;
	struct rating *ratings;
	struct choice *choices;
	struct text_answer *texts;
};

/* Finds name among a study's scenes or conditions (-1: none). */
static int scene_index(const struct gdl_study *spec, const char *name)
{
	for (size_t i = 0; name && i < spec->scene_count; i++)
		if (strcmp(spec->scenes[i].name, name) == 0)
			return (int)i;
	return -1;
}

static int condition_index(const struct gdl_study *spec, const char *name)
{
	for (size_t i = 0; name && i < spec->condition_count; i++)
		if (strcmp(spec->conditions[i].name, name) == 0)
			return (int)i;
	return -1;
}

/* The db_study_response_each visitor: files each answer. */
static int collect(const struct db_study_response *response, void *data)
{
	struct results *results = data;
	const struct gdl_study *spec = results->spec;
	if (response->session != results->last_session) {
		results->last_session = response->session;
		results->session_count++;
	}
	int question = -1;
	for (size_t i = 0; i < spec->question_count; i++)
		if (strcmp(spec->questions[i].id, response->question) == 0)
			question = (int)i;
	if (question < 0)
		return OLHAR_OK;
	const struct gdl_study_question *asked = &spec->questions[question];
	int scene = scene_index(spec, response->scene);
	int condition = condition_index(spec, response->condition);
	if (asked->kind == GDL_QUESTION_LIKERT && !isnan(response->value)) {
		results->ratings = xrealloc(results->ratings, (results->rating_count + 1) *
								      sizeof *results->ratings);
		results->ratings[results->rating_count++] = (struct rating){
			results->session_count - 1, (size_t)question,
			scene < 0 ? ALL_SCENES : (size_t)scene,
			condition < 0 ? NO_CONDITION : (size_t)condition, response->value,
		};
	} else if (asked->kind == GDL_QUESTION_CHOICE && scene >= 0) {
		results->choices = xrealloc(results->choices, (results->choice_count + 1) *
								      sizeof *results->choices);
		results->choices[results->choice_count++] = (struct choice){
			(size_t)question, (size_t)scene, condition,
		};
	} else if (asked->kind == GDL_QUESTION_TEXT) {
		results->texts = xrealloc(results->texts, (results->text_count + 1) *
								  sizeof *results->texts);
		results->texts[results->text_count++] = (struct text_answer){
			results->session_count, (size_t)question,
			scene < 0 ? ALL_SCENES : (size_t)scene,
			condition < 0 ? NO_CONDITION : (size_t)condition,
			xstrdup(response->answer ? response->answer : ""),
		};
	}
	return OLHAR_OK;
}

/* Orders free-text answers by question, scene, condition and session. */
static int compare_texts(const void *a, const void *b)
{
	const struct text_answer *left = a, *right = b;
	if (left->question != right->question)
		return left->question < right->question ? -1 : 1;
	if (left->scene != right->scene)
		return left->scene + 1 < right->scene + 1 ? -1 : 1;
	if (left->condition != right->condition)
		return left->condition + 1 < right->condition + 1 ? -1 : 1;
	return (left->session > right->session) - (left->session < right->session);
}

/* ---- the figures ---- */

/* The ratings of question in condition (NO_CONDITION: the session's) and
 * scene (ALL_SCENES: any): a new array of *count values. */
static double *ratings_of(const struct results *results, size_t question,
			  size_t condition, size_t scene, size_t *count)
{
	double *values = xcalloc(results->rating_count + 1, sizeof *values);
	*count = 0;
	for (size_t i = 0; i < results->rating_count; i++) {
		const struct rating *r = &results->ratings[i];
		if (r->question == question && r->condition == condition &&
		    (scene == ALL_SCENES || r->scene == scene))
			values[(*count)++] = r->value;
	}
	return values;
}

/* The fewest ratings whose Student's t interval the report gives: below
 * it the interval is wider than any rating scale and tells nothing (with
 * 2 ratings of 1 and 5 it runs from −22 to 28), so the report says it is
 * unreliable instead (olhar's own choice). */
#define STUDY_INTERVAL_MIN_N 5

struct summary {
	size_t n;
	double mean, median, low, high;
	bool unreliable;  /* some ratings, fewer than STUDY_INTERVAL_MIN_N */
};

static struct summary summarise(const double *values, size_t count)
{
	struct summary s = { count, study_mean(values, count),
			     study_median(values, count), NAN, NAN, false };
	if (count >= STUDY_INTERVAL_MIN_N)
		study_t_interval(values, count, 0.95, &s.low, &s.high);
	else
		s.unreliable = count > 0;
	return s;
}

/* Appends what stands for an unreliable interval. */
static void unreliable_interval(struct strbuf *out, bool html)
{
	strbuf_printf(out, "unreliable (n %s %d)", html ? "&lt;" : "<",
		      STUDY_INTERVAL_MIN_N);
}

/* Each session's mean rating of question in condition and scene, into
 * means[session] (NAN: none). */
static void session_means(const struct results *results, size_t question,
			  size_t condition, size_t scene, double *means)
{
	size_t *counts = xcalloc(results->session_count + 1, sizeof *counts);
	for (size_t s = 0; s < results->session_count; s++)
		means[s] = 0;
	for (size_t i = 0; i < results->rating_count; i++) {
		const struct rating *r = &results->ratings[i];
		if (r->question == question && r->condition == condition &&
		    (scene == ALL_SCENES || r->scene == scene)) {
			means[r->session] += r->value;
			counts[r->session]++;
		}
	}
	for (size_t s = 0; s < results->session_count; s++)
		means[s] = counts[s] ? means[s] / (double)counts[s] : NAN;
	free(counts);
}

/* The paired comparison of question in scene: first minus second, a
 * difference a session. */
struct comparison {
	size_t question, scene;
	double mean_difference;
	struct study_signed_rank test;
};

static struct comparison compare(const struct results *results, size_t question,
				 size_t scene)
{
	const struct gdl_study *spec = results->spec;
	size_t sessions = results->session_count;
	double *first = xcalloc(sessions + 1, sizeof *first);
	double *second = xcalloc(sessions + 1, sizeof *second);
	double *differences = xcalloc(sessions + 1, sizeof *differences);
	session_means(results, question, (size_t)spec->compare[0], scene, first);
	session_means(results, question, (size_t)spec->compare[1], scene, second);
	size_t count = 0;
	for (size_t s = 0; s < sessions; s++)
		if (!isnan(first[s]) && !isnan(second[s]))
			differences[count++] = first[s] - second[s];
	struct comparison result = { question, scene, study_mean(differences, count), { 0 } };
	study_signed_rank(differences, count, &result.test);
	free(first);
	free(second);
	free(differences);
	return result;
}

/* Friedman's test of question over every condition, sessions as blocks
 * (a session missing a condition is left out). */
static struct study_friedman friedman(const struct results *results, size_t question,
				      double *mean_ranks)
{
	const struct gdl_study *spec = results->spec;
	size_t k = spec->condition_count, sessions = results->session_count;
	double *means = xcalloc(k * (sessions + 1), sizeof *means);
	double *scores = xcalloc(k * (sessions + 1), sizeof *scores);
	for (size_t c = 0; c < k; c++)
		session_means(results, question, c, ALL_SCENES, means + c * (sessions + 1));
	size_t n = 0;
	for (size_t s = 0; s < sessions; s++) {
		bool complete = true;
		for (size_t c = 0; c < k; c++)
			if (isnan(means[c * (sessions + 1) + s]))
				complete = false;
		if (!complete)
			continue;
		for (size_t c = 0; c < k; c++)
			scores[n * k + c] = means[c * (sessions + 1) + s];
		n++;
	}
	struct study_friedman result;
	study_friedman(scores, n, k, mean_ranks, &result);
	free(means);
	free(scores);
	return result;
}

/* A choice question's confusion matrix: counts[scene * (k + 1) + chosen]
 * (chosen k: "none"), and its accuracy against chance. */
struct confusion {
	size_t question;
	long *counts;
	long correct, total;
	double chance;
	struct study_binomial test;
};

static struct confusion confusion(const struct results *results, size_t question)
{
	const struct gdl_study *spec = results->spec;
	const struct gdl_study_question *asked = &spec->questions[question];
	size_t k = spec->condition_count;
	struct confusion result;
	memset(&result, 0, sizeof result);
	result.question = question;
	result.counts = xcalloc(spec->scene_count * (k + 1), sizeof(long));
	for (size_t i = 0; i < results->choice_count; i++) {
		const struct choice *c = &results->choices[i];
		if (c->question != question)
			continue;
		size_t column = c->chosen < 0 ? k : (size_t)c->chosen;
		result.counts[c->scene * (k + 1) + column]++;
		result.total++;
		if (c->chosen >= 0 && c->chosen == asked->target)
			result.correct++;
	}
	/* A participant choosing at random picks the target once in as many
	 * times as there are answers. */
	result.chance = 1.0 / (double)(k + (asked->none ? 1 : 0));
	if (asked->target >= 0 && result.total > 0)
		study_binomial(result.correct, result.total, result.chance, &result.test);
	return result;
}

/* ---- formats ---- */

/* The questions that rate each animation (and so have conditions). */
static bool rates_animations(const struct gdl_study_question *question)
{
	return question->kind == GDL_QUESTION_LIKERT && question->scope == GDL_SCOPE_ANIMATION;
}

/* Appends a number: "-" (or "" for CSV, null for JSON) when it is NAN. */
static void number(struct strbuf *out, enum study_report_format format, double value,
		   int decimals)
{
	if (isnan(value))
		strbuf_append(out, format == STUDY_REPORT_JSON ? "null"
				   : format == STUDY_REPORT_CSV ? "" : "-");
	else
		strbuf_printf(out, "%.*f", decimals, value);
}

/* A p value as reports give it: 4 decimals, or "< 0.0001". */
static void p_value(struct strbuf *out, enum study_report_format format, double p)
{
	if (format == STUDY_REPORT_TABLE && !isnan(p) && p < 0.0001)
		strbuf_append(out, "< 0.0001");
	else if (format == STUDY_REPORT_JSON || format == STUDY_REPORT_CSV)
		number(out, format, p, 6);
	else
		number(out, format, p, 4);
}

static const char *scene_name(const struct gdl_study *spec, size_t scene)
{
	return scene == ALL_SCENES ? "all" : spec->scenes[scene].name;
}

static const char *condition_name(const struct gdl_study *spec, size_t condition)
{
	return condition == NO_CONDITION ? "-" : spec->conditions[condition].name;
}

/* The rows of ratings: question, scene (all first, then each), condition. */
static void each_rating_row(const struct results *results,
			    void (*row)(const struct results *results, size_t question,
					size_t scene, size_t condition,
					const struct summary *summary, void *data),
			    void *data)
{
	const struct gdl_study *spec = results->spec;
	for (size_t q = 0; q < spec->question_count; q++) {
		const struct gdl_study_question *question = &spec->questions[q];
		if (question->kind != GDL_QUESTION_LIKERT)
			continue;
		/* A rating of each animation has a row per condition; one of
		 * the scene, a row per scene; one of the session, one row. */
		size_t conditions = rates_animations(question) ? spec->condition_count : 1;
		size_t scenes = question->scope == GDL_SCOPE_SESSION ? 0 : spec->scene_count;
		for (size_t s = 0; s <= scenes; s++) {
			size_t scene = s == 0 ? ALL_SCENES : s - 1;
			for (size_t c = 0; c < conditions; c++) {
				size_t condition = rates_animations(question) ? c : NO_CONDITION;
				size_t count;
				double *values = ratings_of(results, q, condition, scene, &count);
				struct summary summary = summarise(values, count);
				free(values);
				row(results, q, scene, condition, &summary, data);
			}
		}
	}
}

struct row_output {
	struct strbuf *out;
	enum study_report_format format;
	bool first;
};

static void rating_row(const struct results *results, size_t question, size_t scene,
		       size_t condition, const struct summary *summary, void *data)
{
	struct row_output *o = data;
	const struct gdl_study *spec = results->spec;
	struct strbuf *out = o->out;
	const char *id = spec->questions[question].id;
	if (o->format == STUDY_REPORT_TABLE) {
		strbuf_printf(out, "  %-16s %-16s %-14s %4zu  ", id, scene_name(spec, scene),
			      condition_name(spec, condition), summary->n);
		number(out, o->format, summary->mean, 2);
		strbuf_append(out, "  ");
		number(out, o->format, summary->median, 1);
		strbuf_append(out, "    ");
		if (summary->unreliable) {
			unreliable_interval(out, false);
		} else {
			number(out, o->format, summary->low, 2);
			strbuf_append(out, " .. ");
			number(out, o->format, summary->high, 2);
		}
		strbuf_append_char(out, '\n');
	} else if (o->format == STUDY_REPORT_CSV) {
		strbuf_printf(out, "rating,%s,%s,%s,%zu,", id, scene_name(spec, scene),
			      condition_name(spec, condition), summary->n);
		number(out, o->format, summary->mean, 4);
		strbuf_append_char(out, ',');
		number(out, o->format, summary->median, 4);
		strbuf_append_char(out, ',');
		number(out, o->format, summary->low, 4);
		strbuf_append_char(out, ',');
		number(out, o->format, summary->high, 4);
		strbuf_append(out, summary->unreliable ? ",,,unreliable interval\n" : ",,,\n");
	} else if (o->format == STUDY_REPORT_JSON) {
		strbuf_printf(out, "%s\n    {\"question\":\"%s\",\"scene\":\"%s\",\"condition\":",
			      o->first ? "" : ",", id, scene_name(spec, scene));
		if (condition == NO_CONDITION)
			strbuf_append(out, "null");
		else
			strbuf_printf(out, "\"%s\"", condition_name(spec, condition));
		strbuf_printf(out, ",\"n\":%zu,\"mean\":", summary->n);
		number(out, o->format, summary->mean, 6);
		strbuf_append(out, ",\"median\":");
		number(out, o->format, summary->median, 6);
		if (summary->unreliable) {
			strbuf_printf(out, ",\"ci95\":null,\"ci95_note\":\"unreliable: n < %d\"}",
				      STUDY_INTERVAL_MIN_N);
		} else {
			strbuf_append(out, ",\"ci95\":[");
			number(out, o->format, summary->low, 6);
			strbuf_append_char(out, ',');
			number(out, o->format, summary->high, 6);
			strbuf_append(out, "]}");
		}
	} else {
		strbuf_printf(out, "<tr><td>%s</td><td>%s</td><td>%s</td><td>%zu</td><td>", id,
			      scene_name(spec, scene), condition_name(spec, condition),
			      summary->n);
		number(out, o->format, summary->mean, 2);
		strbuf_append(out, "</td><td>");
		number(out, o->format, summary->median, 1);
		strbuf_append(out, "</td><td>");
		if (summary->unreliable) {
			unreliable_interval(out, true);
		} else {
			number(out, o->format, summary->low, 2);
			strbuf_append(out, " to ");
			number(out, o->format, summary->high, 2);
		}
		strbuf_append(out, "</td></tr>\n");
	}
	o->first = false;
}

/* The comparisons: each rating question, every scene together then each. */
static size_t comparisons(const struct results *results, struct comparison **out)
{
	const struct gdl_study *spec = results->spec;
	size_t count = 0;
	*out = NULL;
	if (spec->compare[0] < 0)
		return 0;
	for (size_t q = 0; q < spec->question_count; q++) {
		if (!rates_animations(&spec->questions[q]))
			continue;
		for (size_t s = 0; s <= spec->scene_count; s++) {
			*out = xrealloc(*out, (count + 1) * sizeof **out);
			(*out)[count++] = compare(results, q, s == 0 ? ALL_SCENES : s - 1);
		}
	}
	return count;
}

static void comparison_output(struct strbuf *out, enum study_report_format format,
			      const struct gdl_study *spec, const struct comparison *c,
			      bool first)
{
	const char *id = spec->questions[c->question].id;
	const struct study_signed_rank *t = &c->test;
	if (format == STUDY_REPORT_TABLE) {
		strbuf_printf(out, "  %-16s %-16s %4zu %5zu  ", id, scene_name(spec, c->scene),
			      t->n, t->zeros);
		if (isnan(c->mean_difference))
			strbuf_append(out, "    -");
		else
			strbuf_printf(out, "%+5.2f", c->mean_difference);
		strbuf_printf(out, "  %6.1f %6.1f  ", t->w_plus, t->w_minus);
		size_t before = out->length;
		p_value(out, format, t->p);
		strbuf_printf(out, "%*s %-6s  ", (int)(8 - (out->length - before)), "",
			      t->n == 0 ? "-" : t->exact ? "exact" : "normal");
		number(out, format, t->rank_biserial, 2);
		strbuf_append_char(out, '\n');
	} else if (format == STUDY_REPORT_CSV) {
		strbuf_printf(out, "comparison,%s,%s,%s-%s,%zu,", id, scene_name(spec, c->scene),
			      spec->conditions[spec->compare[0]].name,
			      spec->conditions[spec->compare[1]].name, t->n);
		number(out, format, c->mean_difference, 4);
		strbuf_printf(out, ",,,,%.1f,", t->w_plus);
		p_value(out, format, t->p);
		strbuf_append_char(out, ',');
		number(out, format, t->rank_biserial, 4);
		strbuf_append_char(out, '\n');
	} else if (format == STUDY_REPORT_JSON) {
		strbuf_printf(out, "%s\n    {\"question\":\"%s\",\"scene\":\"%s\",\"n\":%zu,"
				   "\"zeros\":%zu,\"mean_difference\":",
			      first ? "" : ",", id, scene_name(spec, c->scene), t->n, t->zeros);
		number(out, format, c->mean_difference, 6);
		strbuf_printf(out, ",\"w_plus\":%.1f,\"w_minus\":%.1f,\"exact\":%s,\"p\":",
			      t->w_plus, t->w_minus, t->exact ? "true" : "false");
		p_value(out, format, t->p);
		strbuf_append(out, ",\"rank_biserial\":");
		number(out, format, t->rank_biserial, 6);
		strbuf_append_char(out, '}');
	} else {
		strbuf_printf(out, "<tr><td>%s</td><td>%s</td><td>%zu</td><td>", id,
			      scene_name(spec, c->scene), t->n);
		number(out, format, c->mean_difference, 2);
		strbuf_printf(out, "</td><td>%.1f</td><td>%.1f</td><td>", t->w_plus, t->w_minus);
		p_value(out, format, t->p);
		strbuf_append(out, "</td><td>");
		number(out, format, t->rank_biserial, 2);
		strbuf_append(out, "</td></tr>\n");
	}
}

static void friedman_output(struct strbuf *out, enum study_report_format format,
			    const struct gdl_study *spec, size_t question,
			    const struct study_friedman *f, bool first)
{
	const char *id = spec->questions[question].id;
	if (format == STUDY_REPORT_TABLE) {
		strbuf_printf(out, "  %-16s %4zu  %2.0f  ", id, f->n, f->df);
		number(out, format, f->statistic, 3);
		strbuf_append(out, "  ");
		p_value(out, format, f->p);
		strbuf_append(out, "  ");
		number(out, format, f->kendall_w, 3);
		strbuf_append_char(out, '\n');
	} else if (format == STUDY_REPORT_CSV) {
		strbuf_printf(out, "friedman,%s,all,,%zu,,,,,", id, f->n);
		number(out, format, f->statistic, 4);
		strbuf_append_char(out, ',');
		p_value(out, format, f->p);
		strbuf_append_char(out, ',');
		number(out, format, f->kendall_w, 4);
		strbuf_append_char(out, '\n');
	} else if (format == STUDY_REPORT_JSON) {
		strbuf_printf(out, "%s\n    {\"question\":\"%s\",\"n\":%zu,\"df\":%.0f,"
				   "\"chi_square\":",
			      first ? "" : ",", id, f->n, f->df);
		number(out, format, f->statistic, 6);
		strbuf_append(out, ",\"p\":");
		p_value(out, format, f->p);
		strbuf_append(out, ",\"kendall_w\":");
		number(out, format, f->kendall_w, 6);
		strbuf_append_char(out, '}');
	} else {
		strbuf_printf(out, "<tr><td>%s</td><td>%zu</td><td>%.0f</td><td>", id, f->n, f->df);
		number(out, format, f->statistic, 3);
		strbuf_append(out, "</td><td>");
		p_value(out, format, f->p);
		strbuf_append(out, "</td><td>");
		number(out, format, f->kendall_w, 3);
		strbuf_append(out, "</td></tr>\n");
	}
}

static void confusion_output(struct strbuf *out, enum study_report_format format,
			     const struct gdl_study *spec, const struct confusion *m,
			     bool first)
{
	const struct gdl_study_question *question = &spec->questions[m->question];
	size_t k = spec->condition_count;
	size_t columns = k + (question->none ? 1 : 0);
	bool tested = question->target >= 0 && m->total > 0;
	if (format == STUDY_REPORT_TABLE) {
		strbuf_printf(out, "\n%s (choice; rows: the scene, columns: the condition "
				   "chosen)\n  %-16s",
			      question->id, "scene");
		for (size_t c = 0; c < columns; c++)
			strbuf_printf(out, " %10s", c < k ? spec->conditions[c].name : "none");
		strbuf_append_char(out, '\n');
		for (size_t s = 0; s < spec->scene_count; s++) {
			strbuf_printf(out, "  %-16s", spec->scenes[s].name);
			for (size_t c = 0; c < columns; c++)
				strbuf_printf(out, " %10ld", m->counts[s * (k + 1) + c]);
			strbuf_append_char(out, '\n');
		}
		if (tested) {
			strbuf_printf(out, "  accuracy: %ld of %ld chose %s, %.1f %% (95 %% "
					   "interval %.1f to %.1f %%); chance %.1f %%; "
					   "binomial p (above chance) ",
				      m->correct, m->total, spec->conditions[question->target].name,
				      100 * m->test.estimate, 100 * m->test.low, 100 * m->test.high,
				      100 * m->chance);
			p_value(out, format, m->test.p_greater);
			strbuf_append(out, ", two-sided ");
			p_value(out, format, m->test.p_two_sided);
			strbuf_append_char(out, '\n');
		}
	} else if (format == STUDY_REPORT_CSV) {
		for (size_t s = 0; s < spec->scene_count; s++)
			for (size_t c = 0; c < columns; c++)
				strbuf_printf(out, "choice,%s,%s,%s,%ld,,,,,,,\n", question->id,
					      spec->scenes[s].name,
					      c < k ? spec->conditions[c].name : "none",
					      m->counts[s * (k + 1) + c]);
		if (tested) {
			strbuf_printf(out, "accuracy,%s,all,%s,%ld,", question->id,
				      spec->conditions[question->target].name, m->total);
			number(out, format, m->test.estimate, 4);
			strbuf_append(out, ",,");
			number(out, format, m->test.low, 4);
			strbuf_append_char(out, ',');
			number(out, format, m->test.high, 4);
			strbuf_printf(out, ",%ld,", m->correct);
			p_value(out, format, m->test.p_greater);
			strbuf_append_char(out, ',');
			number(out, format, m->chance, 4);
			strbuf_append_char(out, '\n');
		}
	} else if (format == STUDY_REPORT_JSON) {
		strbuf_printf(out, "%s\n    {\"question\":\"%s\",\"columns\":[", first ? "" : ",",
			      question->id);
		for (size_t c = 0; c < columns; c++)
			strbuf_printf(out, "%s\"%s\"", c ? "," : "",
				      c < k ? spec->conditions[c].name : "none");
		strbuf_append(out, "],\"rows\":{");
		for (size_t s = 0; s < spec->scene_count; s++) {
			strbuf_printf(out, "%s\"%s\":[", s ? "," : "", spec->scenes[s].name);
			for (size_t c = 0; c < columns; c++)
				strbuf_printf(out, "%s%ld", c ? "," : "", m->counts[s * (k + 1) + c]);
			strbuf_append_char(out, ']');
		}
		strbuf_append(out, "}");
		if (tested) {
			strbuf_printf(out, ",\"target\":\"%s\",\"correct\":%ld,\"total\":%ld,"
					   "\"accuracy\":",
				      spec->conditions[question->target].name, m->correct, m->total);
			number(out, format, m->test.estimate, 6);
			strbuf_append(out, ",\"ci95\":[");
			number(out, format, m->test.low, 6);
			strbuf_append_char(out, ',');
			number(out, format, m->test.high, 6);
			strbuf_append(out, "],\"chance\":");
			number(out, format, m->chance, 6);
			strbuf_append(out, ",\"p_above_chance\":");
			p_value(out, format, m->test.p_greater);
			strbuf_append(out, ",\"p_two_sided\":");
			p_value(out, format, m->test.p_two_sided);
		}
		strbuf_append_char(out, '}');
	} else {
		strbuf_printf(out, "<h3>%s</h3>\n<table>\n<tr><th>scene</th>", question->id);
		for (size_t c = 0; c < columns; c++)
			strbuf_printf(out, "<th>%s</th>", c < k ? spec->conditions[c].name : "none");
		strbuf_append(out, "</tr>\n");
		for (size_t s = 0; s < spec->scene_count; s++) {
			strbuf_printf(out, "<tr><td>%s</td>", spec->scenes[s].name);
			for (size_t c = 0; c < columns; c++)
				strbuf_printf(out, "<td>%ld</td>", m->counts[s * (k + 1) + c]);
			strbuf_append(out, "</tr>\n");
		}
		strbuf_append(out, "</table>\n");
		if (tested) {
			strbuf_printf(out, "<p>Accuracy: %ld of %ld chose %s, %.1f %% (95 %% "
					   "interval %.1f to %.1f %%); chance %.1f %%; binomial "
					   "p (above chance) ",
				      m->correct, m->total, spec->conditions[question->target].name,
				      100 * m->test.estimate, 100 * m->test.low, 100 * m->test.high,
				      100 * m->chance);
			p_value(out, format, m->test.p_greater);
			strbuf_append(out, ".</p>\n");
		}
	}
}

/* ---- the chart ---- */

/* Bar colours of the conditions, in order. */
static const char *const bar_colours[] = { "#8da0b3", "#2f6f9f", "#c77d2b", "#5b9e5b",
					    "#9b5fa8", "#b0483f", "#6b6b6b", "#3f9ea0" };

/* The characters of UTF-8 text (its bytes that start one). */
static size_t utf8_length(const char *text)
{
	size_t count = 0;
	for (const unsigned char *p = (const unsigned char *)text; *p; p++)
		count += (*p & 0xC0) != 0x80;
	return count;
}

/*
 * The chart: for each question that rates the animations, a panel of bar
 * groups, one a scene and one for all of them, with a bar a condition
 * (its mean, and its 95 % interval as a whisker), on the question's scale;
 * a legend of the conditions. As the thesis' Figure 6.2 and 6.8.
 */
static void chart_svg(const struct results *results, const char *title, struct strbuf *svg)
{
	const struct gdl_study *spec = results->spec;
	size_t panels = 0;
	for (size_t q = 0; q < spec->question_count; q++)
		panels += rates_animations(&spec->questions[q]);
	size_t k = spec->condition_count, groups = spec->scene_count + 1;
	double bar = 18, gap = 16, left = 50, top = 40, height = 160, panel_gap = 60;
	double width = left + 20 + (double)groups * ((double)k * bar + gap);
	if (width < 360)
		width = 360;
	/* The title, in 13 px bold, takes up to 0.62 em a character
	 * (sans-serif's widest lower case); the legend 110 px a condition. */
	static const char title_tail[] =
		": mean rating per condition (whiskers: 95 % interval)";
	double title_width = left + 10 +
			     0.62 * 13 * (double)(utf8_length(title) +
						  utf8_length(title_tail));
	if (width < title_width)
		width = title_width;
	if (width < left + 110 * (double)k)
		width = left + 110 * (double)k;
	double total = top + (double)(panels ? panels : 1) * (height + panel_gap) + 30;
	strbuf_printf(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" "
			   "height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" "
			   "font-size=\"11\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"#fff\"/>\n"
			   "<text x=\"%.0f\" y=\"18\" font-size=\"13\" font-weight=\"bold\">",
		      width, total, width, total, left);
	view_append_escaped(svg, title);
	strbuf_append(svg, title_tail);
	strbuf_append(svg, "</text>\n");
	for (size_t c = 0; c < k; c++)
		strbuf_printf(svg, "<rect x=\"%.0f\" y=\"24\" width=\"10\" height=\"10\" "
				   "fill=\"%s\"/><text x=\"%.0f\" y=\"33\">%s</text>\n",
			      left + (double)c * 110, bar_colours[c % 8], left + (double)c * 110 + 14,
			      spec->conditions[c].name);
	size_t panel = 0;
	for (size_t q = 0; q < spec->question_count; q++) {
		const struct gdl_study_question *question = &spec->questions[q];
		if (!rates_animations(question))
			continue;
		double y0 = top + 20 + (double)panel * (height + panel_gap);
		double points = question->points;
		strbuf_printf(svg, "<g class=\"panel\" data-question=\"%s\">\n<text x=\"%.0f\" "
				   "y=\"%.0f\" font-weight=\"bold\">%s</text>\n",
			      question->id, left, y0 - 6, question->id);
		for (int tick = 1; tick <= question->points; tick++) {
			double y = y0 + height - ((double)tick - 1) / (points - 1) * height;
			strbuf_printf(svg, "<line x1=\"%.0f\" x2=\"%.0f\" y1=\"%.1f\" y2=\"%.1f\" "
					   "stroke=\"#ddd\"/><text x=\"%.0f\" y=\"%.1f\" "
					   "text-anchor=\"end\">%d</text>\n",
				      left, width - 10, y, y, left - 6, y + 4, tick);
		}
		for (size_t g = 0; g < groups; g++) {
			size_t scene = g == spec->scene_count ? ALL_SCENES : g;
			double x0 = left + 10 + (double)g * ((double)k * bar + gap);
			for (size_t c = 0; c < k; c++) {
				size_t count;
				double *values = ratings_of(results, q, c, scene, &count);
				struct summary s = summarise(values, count);
				free(values);
				if (isnan(s.mean))
					continue;
				double scale = height / (points - 1);
				double y = y0 + height - (s.mean - 1) * scale;
				double x = x0 + (double)c * bar;
				strbuf_printf(svg, "<rect class=\"bar\" data-scene=\"%s\" "
						   "data-condition=\"%s\" data-mean=\"%.4f\" "
						   "x=\"%.1f\" y=\"%.1f\" width=\"%.0f\" height=\"%.1f\" "
						   "fill=\"%s\"><title>%s, %s: mean %.2f (n %zu)</title></rect>\n",
					      scene_name(spec, scene), spec->conditions[c].name, s.mean,
					      x, y, bar - 2, y0 + height - y + 0.5, bar_colours[c % 8],
					      scene_name(spec, scene), spec->conditions[c].name, s.mean,
					      s.n);
				if (!isnan(s.low)) {
					double low = fmax(s.low, 1), high = fmin(s.high, points);
					strbuf_printf(svg, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" "
							   "y2=\"%.1f\" stroke=\"#222\"/>\n",
						      x + (bar - 2) / 2, x + (bar - 2) / 2,
						      y0 + height - (low - 1) * scale,
						      y0 + height - (high - 1) * scale);
				}
			}
			strbuf_printf(svg, "<text x=\"%.1f\" y=\"%.0f\" text-anchor=\"middle\">%s</text>\n",
				      x0 + (double)k * bar / 2, y0 + height + 16,
				      scene == ALL_SCENES ? "all scenes" : spec->scenes[scene].name);
		}
		strbuf_append(svg, "</g>\n");
		panel++;
	}
	strbuf_append(svg, "</svg>\n");
}

/* Appends text with its control characters as spaces (a table's cell). */
static void append_printable(struct strbuf *out, const char *text)
{
	for (const char *p = text; *p; p++)
		strbuf_append_char(out, (unsigned char)*p < 0x20 || *p == 0x7F ? ' ' : *p);
}

/* Appends text as a CSV field, quoted. */
static void append_csv_text(struct strbuf *out, const char *text)
{
	strbuf_append_char(out, '"');
	for (const char *p = text; *p; p++) {
		if (*p == '"')
			strbuf_append_char(out, '"');
		strbuf_append_char(out, *p);
	}
	strbuf_append_char(out, '"');
}

/* The free-text answers, by question, scene and condition. */
static void texts_output(struct strbuf *out, enum study_report_format format,
			 const struct results *results)
{
	const struct gdl_study *spec = results->spec;
	if (format == STUDY_REPORT_TABLE && results->text_count)
		strbuf_printf(out, "\nfree-text answers (%zu; question, scene, condition, "
				   "session: answer)\n", results->text_count);
	else if (format == STUDY_REPORT_HTML && results->text_count)
		strbuf_append(out, "<h2>Free-text answers</h2>\n<table>\n<tr><th>question"
				   "</th><th>scene</th><th>condition</th><th>session</th>"
				   "<th>answer</th></tr>\n");
	else if (format == STUDY_REPORT_JSON)
		strbuf_append(out, ",\n  \"texts\":[");
	for (size_t i = 0; i < results->text_count; i++) {
		const struct text_answer *t = &results->texts[i];
		const char *id = spec->questions[t->question].id;
		const char *scene = scene_name(spec, t->scene);
		const char *condition = condition_name(spec, t->condition);
		if (format == STUDY_REPORT_TABLE) {
			strbuf_printf(out, "  %-16s %-16s %-14s %4zu  ", id, scene, condition,
				      t->session);
			append_printable(out, t->text);
			strbuf_append_char(out, '\n');
		} else if (format == STUDY_REPORT_CSV) {
			strbuf_printf(out, "text,%s,%s,%s,%zu,,,,,,,", id, scene, condition,
				      t->session);
			append_csv_text(out, t->text);
			strbuf_append_char(out, '\n');
		} else if (format == STUDY_REPORT_JSON) {
			strbuf_printf(out, "%s\n    {\"question\":\"%s\",\"scene\":\"%s\","
					   "\"condition\":", i ? "," : "", id, scene);
			if (t->condition == NO_CONDITION)
				strbuf_append(out, "null");
			else
				strbuf_printf(out, "\"%s\"", condition);
			strbuf_printf(out, ",\"session\":%zu,\"text\":", t->session);
			view_append_script_string(out, t->text);
			strbuf_append_char(out, '}');
		} else {
			strbuf_printf(out, "<tr><td>%s</td><td>%s</td><td>%s</td><td>%zu</td><td>",
				      id, scene, condition, t->session);
			view_append_escaped(out, t->text);
			strbuf_append(out, "</td></tr>\n");
		}
	}
	if (format == STUDY_REPORT_JSON)
		strbuf_append(out, "\n  ]");
	else if (format == STUDY_REPORT_HTML && results->text_count)
		strbuf_append(out, "</table>\n");
}

/* ---- the report ---- */

static void write_report(const struct results *results, const char *name,
			 const char *fingerprint, enum study_report_format format,
			 struct strbuf *out, const char *chart)
{
	const struct gdl_study *spec = results->spec;
	const char *title = spec->title ? spec->title : name;
	struct row_output rows = { out, format, true };
	struct comparison *tests;
	size_t test_count = comparisons(results, &tests);
	if (format == STUDY_REPORT_TABLE) {
		strbuf_printf(out, "study %s: %zu session%s imported of %d; %zu ratings, %zu "
				   "choices, %zu texts (fingerprint %.12s)\n\nratings (95 %% "
				   "interval: Student's t)\n  %-16s %-16s %-14s %4s  %4s  %6s  %s\n",
			      name, results->session_count, results->session_count == 1 ? "" : "s",
			      spec->sessions, results->rating_count, results->choice_count,
			      results->text_count, fingerprint, "question", "scene",
			      "condition", "n", "mean", "median", "95 % interval");
		each_rating_row(results, rating_row, &rows);
		if (test_count) {
			strbuf_printf(out, "\n%s vs %s (Wilcoxon signed-rank, each session's "
					   "mean difference; n: the non-zero differences, zeros "
					   "dropped; r: rank-biserial)\n  %-16s %-16s %4s %5s  "
					   "%5s  %6s %6s  %-8s %-6s  %s\n",
				      spec->conditions[spec->compare[0]].name,
				      spec->conditions[spec->compare[1]].name, "question", "scene",
				      "n", "zeros", "diff", "W+", "W-", "p", "", "r");
			for (size_t i = 0; i < test_count; i++)
				comparison_output(out, format, spec, &tests[i], false);
		}
	} else if (format == STUDY_REPORT_CSV) {
		strbuf_append(out, "kind,question,scene,condition,n,mean,median,ci_low,ci_high,"
				   "statistic,p,effect\n");
		each_rating_row(results, rating_row, &rows);
		for (size_t i = 0; i < test_count; i++)
			comparison_output(out, format, spec, &tests[i], false);
	} else if (format == STUDY_REPORT_JSON) {
		strbuf_printf(out, "{\n  \"study\":\"%s\",\n  \"fingerprint\":\"%s\",\n"
				   "  \"sessions\":%zu,\n  \"ratings\":[",
			      name, fingerprint, results->session_count);
		each_rating_row(results, rating_row, &rows);
		strbuf_append(out, "\n  ],\n  \"compare\":");
		if (spec->compare[0] >= 0)
			strbuf_printf(out, "[\"%s\",\"%s\"]", spec->conditions[spec->compare[0]].name,
				      spec->conditions[spec->compare[1]].name);
		else
			strbuf_append(out, "null");
		strbuf_append(out, ",\n  \"signed_rank\":[");
		for (size_t i = 0; i < test_count; i++)
			comparison_output(out, format, spec, &tests[i], i == 0);
		strbuf_append(out, "\n  ]");
	} else {
		strbuf_append(out, "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" "
				   "lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
				   /* A report is data: it runs and loads nothing. */
				   "<meta http-equiv=\"Content-Security-Policy\" "
				   "content=\"default-src 'none'; style-src 'unsafe-inline'\"/>\n"
				   "<title>");
		view_append_escaped(out, title);
		strbuf_append(out, " \xE2\x80\x94 olhar study report</title>\n<style>/*<![CDATA[*/\n"
				   "body { font-family: system-ui, sans-serif; margin: 20px; color: #222; }\n"
				   "table { border-collapse: collapse; margin: 8px 0 16px; }\n"
				   "td, th { border: 1px solid #cdd5df; padding: 3px 8px; text-align: right; }\n"
				   "td:first-child, th:first-child { text-align: left; }\n"
				   "/*]]>*/</style>\n</head>\n<body>\n<h1>");
		view_append_escaped(out, title);
		strbuf_append(out, "</h1>\n<p>Study ");
		view_append_escaped(out, name);
		strbuf_printf(out, ": %zu sessions imported of %d (fingerprint %.12s).</p>\n",
			      results->session_count, spec->sessions, fingerprint);
		strbuf_append(out, chart);
		strbuf_append(out, "<h2>Ratings</h2>\n<table>\n<tr><th>question</th><th>scene</th>"
				   "<th>condition</th><th>n</th><th>mean</th><th>median</th>"
				   "<th>95 % interval</th></tr>\n");
		each_rating_row(results, rating_row, &rows);
		strbuf_append(out, "</table>\n");
		if (test_count) {
			strbuf_printf(out, "<h2>%s vs %s (Wilcoxon signed-rank)</h2>\n<table>\n"
					   "<tr><th>question</th><th>scene</th><th>n</th>"
					   "<th>mean difference</th><th>W+</th><th>W-</th><th>p</th>"
					   "<th>rank-biserial r</th></tr>\n",
				      spec->conditions[spec->compare[0]].name,
				      spec->conditions[spec->compare[1]].name);
			for (size_t i = 0; i < test_count; i++)
				comparison_output(out, format, spec, &tests[i], false);
			strbuf_append(out, "</table>\n");
		}
	}
	free(tests);
	/* Friedman's test, with three conditions or more. */
	bool first = true;
	if (format == STUDY_REPORT_JSON)
		strbuf_append(out, ",\n  \"friedman\":[");
	if (spec->condition_count >= 3) {
		if (format == STUDY_REPORT_TABLE)
			strbuf_printf(out, "\nFriedman's test over the %zu conditions (W: "
					   "Kendall's)\n  %-16s %4s  %2s  %6s  %-8s  %s\n",
				      spec->condition_count, "question", "n", "df", "chi2", "p", "W");
		else if (format == STUDY_REPORT_HTML)
			strbuf_append(out, "<h2>Friedman's test</h2>\n<table>\n<tr><th>question</th>"
					   "<th>n</th><th>df</th><th>&#967;&#178;</th><th>p</th>"
					   "<th>Kendall's W</th></tr>\n");
		for (size_t q = 0; q < spec->question_count; q++) {
			if (!rates_animations(&spec->questions[q]))
				continue;
			struct study_friedman f = friedman(results, q, NULL);
			friedman_output(out, format, spec, q, &f, first);
			first = false;
		}
		if (format == STUDY_REPORT_HTML)
			strbuf_append(out, "</table>\n");
	}
	if (format == STUDY_REPORT_JSON)
		strbuf_append(out, "\n  ],\n  \"choices\":[");
	else if (format == STUDY_REPORT_HTML)
		strbuf_append(out, "<h2>Choices</h2>\n");
	first = true;
	for (size_t q = 0; q < spec->question_count; q++) {
		if (spec->questions[q].kind != GDL_QUESTION_CHOICE)
			continue;
		struct confusion m = confusion(results, q);
		confusion_output(out, format, spec, &m, first);
		free(m.counts);
		first = false;
	}
	if (format == STUDY_REPORT_JSON)
		strbuf_append(out, "\n  ]");
	texts_output(out, format, results);
	if (format == STUDY_REPORT_JSON)
		strbuf_append(out, "\n}\n");
	else if (format == STUDY_REPORT_HTML)
		strbuf_append(out, "</body>\n</html>\n");
}

int study_report(const char *database_path, const char *name,
		 enum study_report_format format, struct strbuf *out,
		 struct strbuf *chart, char **notice, struct olhar_error *err)
{
	struct db *db;
	struct db_study row;
	int status = study_open_recorded(database_path, name, &db, &row, notice,
					 err);
	if (status != OLHAR_OK)
		return status;
	struct study study;
	status = study_load_source(row.name, row.source, &study, err);
	struct results results = { .spec = study.spec, .last_session = 0 };
	if (status == OLHAR_OK)
		status = db_study_response_each(db, row.id, collect, &results, err);
	db_close(db);
	if (status == OLHAR_OK && results.session_count == 0)
		status = error_set(err, OLHAR_INVALID,
				   "study %s: no answers imported yet; import the "
				   "participants' files with olhar study import FILE.json...",
				   row.name);
	if (status == OLHAR_OK && results.text_count > 1)
		qsort(results.texts, results.text_count, sizeof *results.texts,
		      compare_texts);
	if (status == OLHAR_OK) {
		struct strbuf svg = { 0 };
		chart_svg(&results, study.spec->title ? study.spec->title : row.name, &svg);
		write_report(&results, row.name, row.fingerprint, format, out, svg.data);
		if (chart)
			strbuf_append_bytes(chart, svg.data, svg.length);
		strbuf_free(&svg);
	}
	free(results.ratings);
	free(results.choices);
	for (size_t i = 0; i < results.text_count; i++)
		free(results.texts[i].text);
	free(results.texts);
	if (study.spec || study.name)
		study_free(&study);
	db_study_free(&row);
	return status;
}
