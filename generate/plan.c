/*
 * generate/plan.c: the behaviours of docs/gdl.md §2 as changes to Lee's
 * engine (direction weights, magnitude and interval factors, the mutual
 * probability, the head rule) or as scripts of saccades at fixed times.
 */
#include <math.h>
#include <string.h>

#include "generate/internal.h"

/* The direction each cognitive look (Table 2.1) turns to. */
static enum gdl_direction cognitive_direction(enum gdl_behaviour_kind kind)
{
	switch (kind) {
	case GDL_BEHAVIOUR_VISUAL_CONSTRUCT:
		return GDL_DIRECTION_UP_RIGHT;
	case GDL_BEHAVIOUR_VISUAL_RECALL:
		return GDL_DIRECTION_UP_LEFT;
	case GDL_BEHAVIOUR_AUDIO_CONSTRUCT:
		return GDL_DIRECTION_RIGHT;
	case GDL_BEHAVIOUR_AUDIO_RECALL:
		return GDL_DIRECTION_LEFT;
	case GDL_BEHAVIOUR_KINESTHETIC:
		return GDL_DIRECTION_DOWN_RIGHT;
	default:
		return GDL_DIRECTION_DOWN_LEFT; /* internalDialogue */
	}
}

/* Gives the three directions around `centre` (down or up) mass b and the
 * other five (1 - b) / 5 each. */
static void bias_weights(double weights[GDL_DIRECTION_COUNT],
			 enum gdl_direction centre, double bias)
{
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++)
		weights[i] = (1.0 - bias) / 5.0;
	int left = (centre + GDL_DIRECTION_COUNT - 1) % GDL_DIRECTION_COUNT;
	int right = (centre + 1) % GDL_DIRECTION_COUNT;
	weights[centre] = bias / 3.0;
	weights[left] = bias / 3.0;
	weights[right] = bias / 3.0;
}

/* Makes the plan's script slideDown's five looks. */
static void script_slide_down(struct gaze_plan *plan)
{
	static const enum gdl_direction steps[SLIDE_DOWN_STEPS] = {
		GDL_DIRECTION_DOWN, GDL_DIRECTION_DOWN_RIGHT, GDL_DIRECTION_DOWN,
		GDL_DIRECTION_DOWN_LEFT, GDL_DIRECTION_DOWN,
	};
	plan->script_kind = GDL_BEHAVIOUR_SLIDE_DOWN;
	plan->script_count = SLIDE_DOWN_STEPS;
	memcpy(plan->script, steps, sizeof steps);
	plan->script_magnitude = SCRIPT_MAGNITUDE;
	plan->script_step_s = SLIDE_DOWN_LENGTH_S / SLIDE_DOWN_STEPS;
}

/* Makes the plan's script turnEyes' eye roll. */
static void script_turn_eyes(struct gaze_plan *plan)
{
	static const enum gdl_direction steps[TURN_EYES_STEPS] = {
		GDL_DIRECTION_UP_LEFT, GDL_DIRECTION_UP, GDL_DIRECTION_UP_RIGHT,
		GDL_DIRECTION_RIGHT,
	};
	plan->script_kind = GDL_BEHAVIOUR_TURN_EYES;
	plan->script_count = TURN_EYES_STEPS;
	memcpy(plan->script, steps, sizeof steps);
	plan->script_magnitude = SCRIPT_MAGNITUDE;
	plan->script_step_s = TURN_EYES_LENGTH_S / TURN_EYES_STEPS;
}

/* Makes the plan's script one look (magnitude 0 and mutual: back to the
 * primary position). */
static void script_one_look(struct gaze_plan *plan, bool mutual,
			    enum gdl_direction direction, double magnitude)
{
	plan->script_kind = plan->kind;
	plan->script_count = 1;
	plan->script_mutual = mutual;
	plan->script[0] = direction;
	plan->script_magnitude = magnitude;
	plan->script_step_s = 0.0;
}

void plan_prepare(struct gaze_plan *plan, const struct gdl_behaviour *behaviour,
		  enum gdl_mode mode, enum generator_model model)
{
	memset(plan, 0, sizeof *plan);
	plan->model = model;
	plan->kind = behaviour->kind;
	plan->active = behaviour->kind;
	if (behaviour->kind == GDL_BEHAVIOUR_DEFAULT)
		mode = behaviour->mode;
	plan->mode = mode;
	memcpy(plan->weights, lee_direction_table, sizeof plan->weights);
	plan->mutual = lee_mutual_probability(mode);
	plan->magnitude_factor = 1.0;
	plan->magnitude_cap = lee_magnitude_cap(mode);
	plan->interval_factor = 1.0;
	plan->head = HEAD_RULE_LITERATURE;
	plan->head_multiplier = HEAD_MULTIPLIER;
	switch (behaviour->kind) {
	case GDL_BEHAVIOUR_DEFAULT:
		plan->lee = true;
		break;
	case GDL_BEHAVIOUR_STATIC:
		script_one_look(plan, true, GDL_DIRECTION_RIGHT, 0.0);
		break;
	case GDL_BEHAVIOUR_PERLIN:
		script_one_look(plan, true, GDL_DIRECTION_RIGHT, 0.0);
		plan->perlin = true;
		plan->perlin_amplitude = behaviour->amplitude;
		break;
	case GDL_BEHAVIOUR_LOOK_TO:
		script_one_look(plan, false, behaviour->direction,
				behaviour->magnitude);
		break;
	case GDL_BEHAVIOUR_VISUAL_CONSTRUCT:
	case GDL_BEHAVIOUR_VISUAL_RECALL:
	case GDL_BEHAVIOUR_AUDIO_CONSTRUCT:
	case GDL_BEHAVIOUR_AUDIO_RECALL:
	case GDL_BEHAVIOUR_KINESTHETIC:
	case GDL_BEHAVIOUR_INTERNAL_DIALOGUE:
		script_one_look(plan, false, cognitive_direction(behaviour->kind),
				behaviour->magnitude);
		break;
	case GDL_BEHAVIOUR_CONCENTRATION:
		plan->lee = true;
		plan->magnitude_factor = behaviour->range * 5.0 / plan->magnitude_cap;
		plan->interval_factor = 1.0 + behaviour->interval_increase;
		plan->head = HEAD_RULE_NEVER;
		break;
	case GDL_BEHAVIOUR_DISCOMFORT:
		plan->lee = true;
		plan->interval_factor = 1.0 - fmin(behaviour->frequency, 0.9995);
		plan->magnitude_factor =
			1.0 - fmin(behaviour->magnitude_reduction, 0.9995);
		plan->head = HEAD_RULE_NEVER;
		break;
	case GDL_BEHAVIOUR_DISTRESS:
		plan->lee = true;
		bias_weights(plan->weights, GDL_DIRECTION_DOWN, behaviour->bias);
		plan->head = HEAD_RULE_ALWAYS;
		plan->head_multiplier = HEAD_MULTIPLIER_DISTRESS;
		break;
	case GDL_BEHAVIOUR_IRONY:
		plan->lee = true;
		bias_weights(plan->weights, GDL_DIRECTION_UP, behaviour->bias);
		plan->head = HEAD_RULE_ALWAYS;
		break;
	case GDL_BEHAVIOUR_SLIDE_DOWN:
		script_slide_down(plan);
		break;
	case GDL_BEHAVIOUR_TURN_EYES:
		script_turn_eyes(plan);
		break;
	case GDL_BEHAVIOUR_OBSERVED:
		plan->lee = true;
		memcpy(plan->weights, behaviour->directions, sizeof plan->weights);
		plan->mutual = behaviour->mutual;
		plan->magnitude_factor = behaviour->magnitude_scale;
		plan->interval_factor = behaviour->interval_scale;
		break;
	}
	/* The calibrated model reads the mutual figures as shares of time. */
	if (model == GENERATOR_MODEL_CALIBRATED) {
		double share = behaviour->kind == GDL_BEHAVIOUR_OBSERVED
				       ? behaviour->mutual
				       : (mode == GDL_MODE_TALKING
						  ? CALIBRATED_MUTUAL_SHARE_TALKING
						  : CALIBRATED_MUTUAL_SHARE_LISTENING);
		share = signature_mutual_share(behaviour->kind, share);
		calibrated_mutual_probabilities(share, mode, &plan->mutual,
						&plan->mutual_again);
		/* distress and irony are their look: without the opening
		 * they start with it (docs/generate.md). */
		plan->opens_away = behaviour->kind == GDL_BEHAVIOUR_DISTRESS ||
				   behaviour->kind == GDL_BEHAVIOUR_IRONY;
	} else {
		plan->mutual_again = plan->mutual;
	}
	signature_prepare(plan);
}

static bool same_looks_away(const struct gaze_plan *a, const struct gaze_plan *b);

/* plan_crossing_chance(plan, PLAN_CROSSING_PAIRS), from memo when a plan
 * whose looks away are drawn alike has had it (kept there otherwise). */
static double remembered_crossing_chance(const struct gaze_plan *plan,
					 struct crossing_memo *memo)
{
	for (int i = 0; i < memo->count; i++)
		if (same_looks_away(&memo->entries[i].plan, plan))
			return memo->entries[i].chance;
	struct crossing_entry *entry = &memo->entries[memo->next];
	entry->plan = *plan;
	entry->chance = plan_crossing_chance(plan, PLAN_CROSSING_PAIRS);
	memo->next = (memo->next + 1) % CROSSING_MEMO_SIZE;
	if (memo->count < CROSSING_MEMO_SIZE)
		memo->count++;
	return entry->chance;
}

void plan_allow_face_stops(struct gaze_plan *plan, const double crossing[2],
			   struct crossing_memo *memo)
{
	plan->face_stop = 0.0;
	if (plan->model != GENERATOR_MODEL_CALIBRATED || !plan->lee ||
	    plan->mutual_again > 0.0)
		return;
	/* Lee's own looks away have theirs made once; others their own. */
	double chance = plan->kind == GDL_BEHAVIOUR_DEFAULT
				? crossing[plan->mode]
				: remembered_crossing_chance(plan, memo);
	if (chance <= 0.0)
		return;
	/* Every crossing stops while the stops stay within the mutual
	 * probability; beyond it only that share of them. */
	plan->face_stop = fmin(1.0, plan->mutual / chance);
	double stops = plan->face_stop * chance;
	plan->mutual = stops < 1.0 ? fmax((plan->mutual - stops) / (1.0 - stops), 0.0)
				   : 0.0;
}

double plan_opening_length(const struct gaze_plan *plan)
{
	if (plan->kind == GDL_BEHAVIOUR_DISTRESS)
		return SLIDE_DOWN_LENGTH_S;
	if (plan->kind == GDL_BEHAVIOUR_IRONY)
		return TURN_EYES_LENGTH_S;
	return 0.0;
}

void plan_open(struct gaze_plan *plan)
{
	plan->opens_away = false; /* the opening is the look */
	if (plan->kind == GDL_BEHAVIOUR_DISTRESS)
		script_slide_down(plan);
	else if (plan->kind == GDL_BEHAVIOUR_IRONY)
		script_turn_eyes(plan);
	plan->active = plan->script_kind;
}

/* Draws the look away of a decision of Lee's engine under plan; what it
 * reads of the plan is what same_looks_away compares. */
static void away_choice(const struct gaze_plan *plan, struct gaze_random *random,
			struct saccade_choice *choice)
{
	choice->target = GAZE_TARGET_AWAY;
	double magnitude = lee_magnitude(random, plan->mode) *
			   plan->magnitude_factor;
	choice->magnitude = fmin(magnitude, plan->magnitude_cap);
	choice->direction = lee_direction(random, plan->weights);
	choice->magnitude = signature_magnitude(plan, choice->direction,
						choice->magnitude);
}

/* True when away_choice (with signature_magnitude) draws the same looks
 * away from the same stream under plans a and b, and plan_crossing_chance
 * seeds its stream alike for them. */
static bool same_looks_away(const struct gaze_plan *a, const struct gaze_plan *b)
{
	if (a->model != b->model || a->mode != b->mode ||
	    a->magnitude_factor != b->magnitude_factor ||
	    a->magnitude_cap != b->magnitude_cap || a->vertical != b->vertical)
		return false;
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++)
		if (a->weights[i] != b->weights[i])
			return false;
	return true;
}

/* The cosine and sine of each direction's angle, made once for the many
 * points of plan_crossing_chance. */
struct direction_units {
	double cosine[GDL_DIRECTION_COUNT], sine[GDL_DIRECTION_COUNT];
};

static void direction_units_make(struct direction_units *units)
{
	for (int d = 0; d < GDL_DIRECTION_COUNT; d++) {
		double angle = lee_direction_angle((enum gdl_direction)d) *
			       GAZE_PI / 180.0;
		units->cosine[d] = cos(angle);
		units->sine[d] = sin(angle);
	}
}

/* A look away's point, degrees. */
static void away_point(const struct direction_units *units,
		       const struct saccade_choice *choice, double *x, double *y)
{
	*x = choice->magnitude * units->cosine[choice->direction];
	*y = choice->magnitude * units->sine[choice->direction];
}

/* Draws from a fixed stream, so the same every run. */
#define CROSSING_STREAM 0x46414345ULL /* "FACE" */

double plan_crossing_chance(const struct gaze_plan *plan, int pairs)
{
	struct gaze_random random;
	gaze_random_seed(&random, CROSSING_STREAM, (uint64_t)plan->mode);
	struct direction_units units;
	direction_units_make(&units);
	int crossed = 0;
	for (int i = 0; i < pairs; i++) {
		struct saccade_choice from = {0}, to = {0};
		double x0, y0, x1, y1;
		away_choice(plan, &random, &from);
		away_choice(plan, &random, &to);
		away_point(&units, &from, &x0, &y0);
		away_point(&units, &to, &x1, &y1);
		crossed += calibrated_crosses_face(x0, y0, x1, y1);
	}
	return pairs > 0 ? (double)crossed / pairs : 0.0;
}

void plan_lee_choice(struct gaze_plan *plan, struct gaze_random *random,
		     struct saccade_choice *choice)
{
	memset(choice, 0, sizeof *choice);
	double p = plan->at_mutual ? plan->mutual_again : plan->mutual;
	bool mutual = gaze_random_uniform(random) < p;
	if (plan->opens_away)
		mutual = false;
	plan->opens_away = false;
	if (mutual) {
		choice->target = GAZE_TARGET_MUTUAL;
		return;
	}
	away_choice(plan, random, choice);
}

double plan_lee_interval(const struct gaze_plan *plan,
			 const struct interval_fits *fits,
			 struct gaze_random *random, enum gaze_target target)
{
	if (plan->model == GENERATOR_MODEL_CALIBRATED) {
		double interval = calibrated_interval(fits, random, plan->mode,
						      target) *
				  plan->interval_factor;
		return fmax(interval, CALIBRATED_MINIMUM_INTERVAL_S);
	}
	double interval = lee_interval(random, plan->mode, target) *
			  plan->interval_factor;
	return fmax(interval, LEE_MINIMUM_INTERVAL_S);
}

void plan_script_choice(const struct gaze_plan *plan, int step,
			struct saccade_choice *choice)
{
	memset(choice, 0, sizeof *choice);
	if (plan->script_mutual) {
		choice->target = GAZE_TARGET_MUTUAL;
		return;
	}
	choice->target = GAZE_TARGET_AWAY;
	choice->direction = plan->script[step];
	choice->magnitude = plan->script_magnitude;
}

double plan_head_coupling(const struct gaze_plan *plan, double x_deg,
			  double y_deg)
{
	double magnitude = sqrt(x_deg * x_deg + y_deg * y_deg);
	switch (plan->head) {
	case HEAD_RULE_NEVER:
		return 0.0;
	case HEAD_RULE_ALWAYS:
		return magnitude * plan->head_multiplier / LEE_MAGNITUDE_CAP_TALKING;
	case HEAD_RULE_LITERATURE:
		break;
	}
	if (fabs(x_deg) > HEAD_HORIZONTAL_THRESHOLD ||
	    fabs(y_deg) > HEAD_VERTICAL_THRESHOLD)
		return magnitude * plan->head_multiplier / LEE_MAGNITUDE_CAP_TALKING;
	return 0.0;
}

/* Fails unless low <= value <= high (NaN fails too). */
static int check_range(const char *where, const char *what, double value,
		       double low, double high, struct olhar_error *err)
{
	if (value >= low && value <= high)
		return OLHAR_OK;
	return error_set(err, OLHAR_INVALID, "%s: %s %g is out of [%g, %g]",
			 where, what, value, low, high);
}

/* Checks the observed behaviour's estimates. */
static int validate_observed(const struct gdl_behaviour *behaviour,
			     const char *where, struct olhar_error *err)
{
	double total = 0.0;
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++) {
		if (check_range(where, "direction weight",
				behaviour->directions[i], 0.0, 1.0, err))
			return err->status;
		total += behaviour->directions[i];
	}
	if (!(total > 0.0))
		return error_set(err, OLHAR_INVALID,
				 "%s: the direction weights are all 0; at least "
				 "one must be positive",
				 where);
	if (check_range(where, "magnitude scale", behaviour->magnitude_scale,
			0.0, GDL_OBSERVED_SCALE_MAX, err) ||
	    check_range(where, "mutual-gaze probability", behaviour->mutual,
			0.0, 1.0, err))
		return err->status;
	if (!(behaviour->interval_scale > 0.0 &&
	      behaviour->interval_scale <= GDL_OBSERVED_SCALE_MAX))
		return error_set(err, OLHAR_INVALID,
				 "%s: interval scale %g is out of (0, %g]",
				 where, behaviour->interval_scale,
				 GDL_OBSERVED_SCALE_MAX);
	return OLHAR_OK;
}

/* Checks a look's magnitude against the model's limit, naming the
 * other model when it would take the value. */
static int check_look(const char *where, double magnitude,
		      enum generator_model model, struct olhar_error *err)
{
	double limit = generator_model_look_limit(model);
	if (magnitude >= 0.0 && magnitude <= limit)
		return OLHAR_OK;
	if (model == GENERATOR_MODEL_THESIS && magnitude > limit &&
	    magnitude <= generator_model_look_limit(GENERATOR_MODEL_CALIBRATED))
		return error_set(err, OLHAR_INVALID,
				 "%s: magnitude %g is out of [0, %g] in the "
				 "thesis model (the calibrated model, where the "
				 "head takes what the eyes cannot, allows up to "
				 "%g)",
				 where, magnitude, limit,
				 generator_model_look_limit(
					 GENERATOR_MODEL_CALIBRATED));
	return error_set(err, OLHAR_INVALID, "%s: magnitude %g is out of [0, %g]",
			 where, magnitude, limit);
}

int plan_validate(const struct gdl_behaviour *behaviour,
		  enum generator_model model, const char *where,
		  struct olhar_error *err)
{
	if ((unsigned)behaviour->kind >= GDL_BEHAVIOUR_KIND_COUNT)
		return error_set(err, OLHAR_INVALID, "%s: unknown behaviour %d",
				 where, (int)behaviour->kind);
	switch (behaviour->kind) {
	case GDL_BEHAVIOUR_DEFAULT:
		if (behaviour->mode != GDL_MODE_TALKING &&
		    behaviour->mode != GDL_MODE_LISTENING)
			return error_set(err, OLHAR_INVALID,
					 "%s: unknown mode %d; allowed are "
					 "talking and listening",
					 where, (int)behaviour->mode);
		return OLHAR_OK;
	case GDL_BEHAVIOUR_PERLIN:
		return check_range(where, "amplitude", behaviour->amplitude, 0.0,
				   GDL_SACCADE_MAGNITUDE_MAX, err);
	case GDL_BEHAVIOUR_LOOK_TO:
		if ((unsigned)behaviour->direction >= GDL_DIRECTION_COUNT)
			return error_set(err, OLHAR_INVALID,
					 "%s: unknown direction %d", where,
					 (int)behaviour->direction);
		return check_look(where, behaviour->magnitude, model, err);
	case GDL_BEHAVIOUR_VISUAL_CONSTRUCT:
	case GDL_BEHAVIOUR_VISUAL_RECALL:
	case GDL_BEHAVIOUR_AUDIO_CONSTRUCT:
	case GDL_BEHAVIOUR_AUDIO_RECALL:
	case GDL_BEHAVIOUR_KINESTHETIC:
	case GDL_BEHAVIOUR_INTERNAL_DIALOGUE:
		return check_look(where, behaviour->magnitude, model, err);
	case GDL_BEHAVIOUR_CONCENTRATION:
		if (check_range(where, "range", behaviour->range, 0.0, 1.0, err))
			return err->status;
		return check_range(where, "interval increase",
				   behaviour->interval_increase, 0.0,
				   GDL_CONCENTRATION_INCREASE_MAX, err);
	case GDL_BEHAVIOUR_DISCOMFORT:
		if (check_range(where, "frequency", behaviour->frequency, 0.0, 1.0,
				err))
			return err->status;
		return check_range(where, "magnitude reduction",
				   behaviour->magnitude_reduction, 0.0, 1.0, err);
	case GDL_BEHAVIOUR_DISTRESS:
	case GDL_BEHAVIOUR_IRONY:
		return check_range(where, "bias", behaviour->bias, 0.0, 1.0, err);
	case GDL_BEHAVIOUR_OBSERVED:
		return validate_observed(behaviour, where, err);
	case GDL_BEHAVIOUR_STATIC:
	case GDL_BEHAVIOUR_SLIDE_DOWN:
	case GDL_BEHAVIOUR_TURN_EYES:
		break;
	}
	return OLHAR_OK;
}
