/*
 * generate/generator.c: the runner. It keeps the actions pushed but not yet
 * played in a queue, and the state of the face as a few events in time:
 * the eye's current saccade, the head's movement, the last blink,
 * the current syllable, the blend between two actions' faces. Pulling a
 * frame at time t first plays every event up to t, in time order, then
 * reads the face at t. Every event time is computed in seconds from the
 * seeded streams, so the output rate only decides where the face is
 * sampled; nothing is kept per frame.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/internal.h"

/* The head's coupling is critically damped with this time constant (s). */
#define HEAD_TIME_CONSTANT_S 0.15
/* A calibrated saccade lasts at most this much longer than the law says
 * while the head catches up, checked at this many points of its path. */
#define GAZE_LONGEST_STRETCH_S 0.3
#define GAZE_STRETCH_SAMPLES 24
/* How often the head re-reads a Perlin gaze (s). */
#define PERLIN_HEAD_PERIOD_S 0.1
/* Perlin lattice cells per second. */
#define PERLIN_RATE 1.0
/* Syllables of talking: 4-5 Hz, opening between half and all of the
 * profile's jaw. */
#define SYLLABLE_SHORTEST_S 0.2
#define SYLLABLE_LONGEST_S 0.25
#define SYLLABLE_SMALLEST 0.5

/* FAP numbers the frame composition names. */
enum {
	FAP_JAW = 3,
	FAP_UPPER_LID_LEFT = 19,
	FAP_LOWER_LID_LEFT = 21,
	FAP_EYE_YAW_LEFT = 23,
	FAP_EYE_PITCH_LEFT = 25,
	FAP_HEAD_PITCH = 48,
	FAP_HEAD_YAW = 49,
	FAP_HEAD_ROLL = 50,
};

const int generator_fap_numbers[GENERATOR_FAP_COUNT] = {
	3,  6,  7,  12, 13, 19, 20, 21, 22, 23, 24, 25,
	26, 29, 30, 31, 32, 33, 34, 35, 36, 48, 49, 50,
};

/* Each FAP number's index in generator_fap_numbers plus one (0: not
 * written); tests/test_generate.c checks the two agree. */
static const signed char fap_positions[69] = {
	[3] = 1,   [6] = 2,   [7] = 3,   [12] = 4,  [13] = 5,  [19] = 6,
	[20] = 7,  [21] = 8,  [22] = 9,  [23] = 10, [24] = 11, [25] = 12,
	[26] = 13, [29] = 14, [30] = 15, [31] = 16, [32] = 17, [33] = 18,
	[34] = 19, [35] = 20, [36] = 21, [48] = 22, [49] = 23, [50] = 24,
};

int generator_fap_index(int number)
{
	if (number < 0 || number >= 69)
		return -1;
	return fap_positions[number] - 1;
}

/* An action waiting in the queue, or playing at its head. */
struct queued_action {
	struct queued_action *next;
	char *name;                     /* owned */
	bool has_expression;
	struct gdl_expression expression;
	struct gdl_behaviour behaviour;
	long long start_frame;          /* in storyboard frames */
	long frames;
	long number;                    /* 1-based, in push order */
};

/* The eye's current movement: from a point to another over a duration
 * (0: still at `to`). In the calibrated model the points are the line of
 * sight's, moving along the skewed profile; in the thesis' they are the
 * eye's, along Lee's bell. */
struct eye_motion {
	double from_x, from_y, to_x, to_y;
	double start, duration;
	bool calibrated;
	double skew;
};

/* One head axis of the coupling, critically damped towards its target:
 * value(t) = target + (e0 + (v0 + w e0) s) exp(-w s), s = t - since. */
struct head_axis {
	double target, error, velocity, since;
};

/* The FAP values of the last frame before and after rounding, by
 * generator_fap_numbers: most FAPs hold still from frame to frame, and a
 * value the same as the last frame's rounds as it did. Zeroed, each
 * pair is 0.0 and 0, as true as any. */
struct fap_rounding {
	double from[GENERATOR_FAP_COUNT];
	int to[GENERATOR_FAP_COUNT];
};

/* The thesis eye's last gaze, as the frames read it: the point gaze_at
 * gave, quantized, and the lids' coupling to it (face_lid_coupling). The
 * eye holds still between saccades, so most frames find it here. */
struct still_gaze {
	bool known;
	double from_x, from_y;          /* gaze_at's */
	double x, y;                    /* quantize_degrees' */
	double closing, raise;          /* face_lid_coupling's */
};

/* What a thesis frame's face depends on besides the expression's face
 * (named by when it started to show): the gaze, quantized, the head's
 * couplings, how closed a blink leaves the lids and how open the jaw is.
 * Doubles only, so that two are compared bit for bit with memcmp. */
struct thesis_inputs {
	double face_since;              /* blend_start */
	double x, y;                    /* quantize_degrees' */
	double head_pitch, head_yaw;    /* head_value's */
	double closed;                  /* blink_at's */
	double jaw;                     /* jaw_at's */
};

/* The last thesis frame that showed the action's own face unblended,
 * and its inputs: a still face (the eye between saccades, the head
 * settled, no blink) makes the same frame frame after frame. */
struct still_face {
	bool known;
	struct thesis_inputs inputs;
	struct generator_frame frame;
};

struct generator {
	struct gdl_face face;
	/* each FAP's range under face, made once (face_fap_range) */
	struct fap_range fap_ranges[69];
	uint64_t seed;
	int fps;
	enum generator_model model;
	double blink_jitter;
	double vergence;                /* each eye's turn to the nose, deg */
	generator_event_callback on_event;
	void *event_data;
	generator_blink_callback on_blink;
	struct interval_fits fits;      /* the calibrated intervals */
	struct crossing_memo crossings; /* the other behaviours' chances */

	/* actions: first is playing (once started) */
	struct queued_action *first, *last;
	long pushed;                    /* actions pushed so far */
	long long pushed_frames;        /* storyboard frames pushed */
	long long next_index;           /* next output frame */
	bool started, flushed;

	/* the action playing */
	double action_start, action_end;
	struct gaze_plan plan;
	double next_decision;           /* HUGE_VAL: none */
	enum gaze_target gaze_target;   /* of the last target */
	struct saccade_choice pending;  /* a look away after a stop on the face */
	bool has_pending;
	bool turns;                     /* the action takes turn-taking */
	bool first_decision;            /* the action's first is to come */
	bool noise_on;
	double noise_start;
	uint64_t noise_seed;

	struct gaze_random saccades, blinks, syllables;
	struct eye_motion eye;
	struct fixational fixational;   /* the calibrated eyes' */
	struct head_axis head_pitch, head_yaw; /* the thesis model's */
	/* the calibrated head: its movement on each axis (degrees, FAP
	 * senses), the line of sight's part it follows (degrees, the line
	 * of sight's axes), its ambient motion; its next targets, due a
	 * latency after the saccade (HUGE_VAL: none) */
	struct head_motion head_move_pitch, head_move_yaw;
	double head_follow_x, head_follow_y;
	struct ambient ambient;
	double head_due, head_due_pitch, head_due_yaw, head_due_duration;
	/* the calibrated saccades: where the current one aims, their
	 * landing draws, the corrective saccade due (HUGE_VAL: none) and
	 * the event it reports */
	double aim_x, aim_y;
	struct gaze_random landing;
	double corrective_due;
	struct generator_event corrective;

	/* blinks: the last one's start, the reference the next is counted
	 * from, its jitter and when it comes */
	double blink_start, blink_reference, blink_offset, next_blink;
	double blink_base;
	double blink_drawn;             /* calibrated: the gap drawn */
	double blink_amplitude;         /* calibrated: how far it closes */

	/* the syllable being said */
	double syllable_start, syllable_length, syllable_amplitude;

	/* the faces blended between actions */
	struct face_values face_from, face_to;
	double blend_start;
	/* face_to's FAPs a frame writes, clamped into their ranges
	 * (clamp_each_written), made when face_to is */
	double clamped_to[69];

	struct fap_rounding rounding;   /* the last frame's (round_faps) */
	struct still_gaze still;        /* the thesis eye's last (compose) */
	struct still_face still_face;   /* the thesis face's last (compose) */
};

/* ---- small pieces ---- */

/* Clamps a value into FAP number's range under the generator's face
 * (face_fap_range's, from the table made when the generator was
 * created). */
static double clamp_fap(const struct generator *g, int number, double value)
{
	const struct fap_range *range = &g->fap_ranges[number];
	if (value < range->low)
		return range->low;
	if (value > range->high)
		return range->high;
	return value;
}

/* The models' names, by enum generator_model. */
static const char *const model_names[GENERATOR_MODEL_COUNT] = {
	"calibrated", "thesis",
};

const char *generator_model_name(enum generator_model model)
{
	return (unsigned)model < GENERATOR_MODEL_COUNT ? model_names[model] : "?";
}

bool generator_model_from_name(const char *name, enum generator_model *model)
{
	for (int i = 0; i < GENERATOR_MODEL_COUNT; i++) {
		if (strcmp(name, model_names[i]) == 0) {
			*model = (enum generator_model)i;
			return true;
		}
	}
	return false;
}

double generator_model_look_limit(enum generator_model model)
{
	return model == GENERATOR_MODEL_THESIS ? LEE_MAGNITUDE_CAP_TALKING
					       : GDL_LOOK_MAGNITUDE_MAX;
}

long generator_round(double value)
{
	if (!(fabs(value) < GENERATOR_ROUND_SMALL_LIMIT)) /* huge, infinite, NaN */
		return lround(value);
	return (long)generator_round_small(value);
}

double generator_round_half_away(double value)
{
	if (!(fabs(value) < GENERATOR_ROUND_SMALL_LIMIT))
		return round(value);
	return copysign(generator_round_small(value), value); /* round(-0.2) is -0.0 */
}

/* Degrees in FAP angle units (1e-5 rad), unrounded. */
static double degrees_in_au(double degrees)
{
	return degrees * GAZE_PI / 180.0 * 1e5;
}

long generator_degrees_to_au(double degrees)
{
	return generator_round(degrees_in_au(degrees));
}

/* Rounds a position to the micro-degree, so that the trace's six decimals
 * give back exactly the value the eye FAPs were computed from. */
static double quantize_degrees(double degrees)
{
	double micro = degrees * 1e6;
	/* generator_round_half_away, inlined for the angles of every frame
	 * (all far within generator_round_small's limit). */
	double rounded = fabs(micro) < GENERATOR_ROUND_SMALL_LIMIT
				 ? copysign(generator_round_small(micro), micro)
				 : generator_round_half_away(micro);
	double value = rounded / 1e6;
	return value == 0.0 ? 0.0 : value; /* no "-0.000000" */
}

/* Where the eye is at time t along its motion. */
static void eye_position(const struct eye_motion *eye, double t, double *x,
			 double *y)
{
	if (eye->duration <= 0.0 || t >= eye->start + eye->duration) {
		*x = eye->to_x;
		*y = eye->to_y;
		return;
	}
	double fraction = (t - eye->start) / eye->duration;
	double s = eye->calibrated ? calibrated_profile(fraction, eye->skew)
				   : lee_profile(fraction);
	*x = eye->from_x + (eye->to_x - eye->from_x) * s;
	*y = eye->from_y + (eye->to_y - eye->from_y) * s;
}

/* The head axis' value at time t. */
static double head_value(const struct head_axis *axis, double t)
{
	double w = 1.0 / HEAD_TIME_CONSTANT_S;
	double s = t - axis->since;
	if (axis->error == 0.0 && axis->velocity == 0.0)
		return axis->target;
	return axis->target +
	       (axis->error + (axis->velocity + w * axis->error) * s) *
		       exp(-w * s);
}

/* The head axis' velocity at time t. */
static double head_velocity(const struct head_axis *axis, double t)
{
	double w = 1.0 / HEAD_TIME_CONSTANT_S;
	double s = t - axis->since;
	double c = axis->velocity + w * axis->error;
	return (axis->velocity - w * c * s) * exp(-w * s);
}

/* Gives the head axis a new target at time t, keeping its position and
 * velocity continuous. */
static void head_retarget(struct head_axis *axis, double t, double target)
{
	double value = head_value(axis, t);
	double velocity = head_velocity(axis, t);
	axis->target = target;
	axis->error = value - target;
	axis->velocity = velocity;
	axis->since = t;
	/* Settled for good: keep the value exact. */
	if (fabs(axis->error) < 1e-12 && fabs(axis->velocity) < 1e-12) {
		axis->error = 0.0;
		axis->velocity = 0.0;
	}
}

/* A gradient of the Perlin lattice, in [-1, 1], from a hash of the seed,
 * the axis and the cell: the same on every run, whatever the frames. */
static double noise_gradient(uint64_t seed, int axis, long long cell)
{
	struct gaze_random random;
	gaze_random_seed(&random, seed ^ ((uint64_t)axis << 62),
			 (uint64_t)cell);
	return 2.0 * gaze_random_uniform(&random) - 1.0;
}

/* One-dimensional Perlin gradient noise at u, in [-0.5, 0.5]; 0 at every
 * whole u. */
static double perlin_noise(uint64_t seed, int axis, double u)
{
	double cell = floor(u);
	double f = u - cell;
	double g0 = noise_gradient(seed, axis, (long long)cell);
	double g1 = noise_gradient(seed, axis, (long long)cell + 1);
	double fade = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
	return g0 * f * (1.0 - fade) + g1 * (f - 1.0) * fade;
}

/* The Perlin gaze at time t, within +-amplitude on each axis. */
static void noise_position(const struct generator *g, double t, double *x,
			   double *y)
{
	double u = (t - g->noise_start) * PERLIN_RATE;
	*x = 2.0 * g->plan.perlin_amplitude * perlin_noise(g->noise_seed, 0, u);
	*y = 2.0 * g->plan.perlin_amplitude * perlin_noise(g->noise_seed, 1, u);
}

/* Where the eyes look at time t (after every event up to t). */
static void gaze_at(const struct generator *g, double t, double *x, double *y)
{
	if (g->noise_on && t >= g->noise_start)
		noise_position(g, t, x, y);
	else
		eye_position(&g->eye, t, x, y);
}

/* The output frame a time falls in. */
static long long frame_of_time(const struct generator *g, double t)
{
	long long frame = (long long)floor(t * g->fps + 1e-9);
	long long count = generator_frame_count(g);
	if (frame >= count && count > 0)
		frame = count - 1;
	return frame < 0 ? 0 : frame;
}

/* ---- the calibrated head and line of sight ---- */

/* Degrees in one FAP angle unit (1e-5 rad). */
#define DEGREES_PER_AU (1e-5 * 180.0 / GAZE_PI)

/* A calibrated head value, FAP units, held within the neck's range of
 * range_deg either way. */
static double head_within_neck(double value, double range_deg)
{
	double limit = range_deg / DEGREES_PER_AU;
	return value > limit ? limit : value < -limit ? -limit : value;
}

/* The calibrated head's FAP 48 and 49 values at t: the expression's part
 * clamped to the profile's range, plus the movement and the ambient motion
 * at t (ambient, ambient_offset's) in degrees, the sum within the neck's
 * range. (The thesis model's head is composed with its frame.) */
static void head_faps(const struct generator *g, double t,
		      const struct face_values *base, const double *ambient,
		      double *pitch, double *yaw)
{
	double coupling_pitch = head_motion_value(&g->head_move_pitch, t) +
				ambient[AMBIENT_PITCH];
	double coupling_yaw = head_motion_value(&g->head_move_yaw, t) +
			      ambient[AMBIENT_YAW];
	*pitch = head_within_neck(clamp_fap(g, FAP_HEAD_PITCH,
					    base->fap[FAP_HEAD_PITCH]) +
					  coupling_pitch / DEGREES_PER_AU,
				  HEAD_NECK_PITCH_DEG);
	*yaw = head_within_neck(clamp_fap(g, FAP_HEAD_YAW, base->fap[FAP_HEAD_YAW]) +
					coupling_yaw / DEGREES_PER_AU,
				HEAD_NECK_YAW_DEG);
}

static void gaze_at(const struct generator *g, double t, double *x, double *y);
static const struct face_values *face_at(const struct generator *g, double t,
					 struct face_values *blended);

/*
 * The calibrated eye at t: the planned line of sight less the head (so
 * the eye counter-rotates as the head turns), within the eye's range;
 * and the line of sight it gives, eye and head together. Fills the head's
 * FAP values too, from the head's ambient motion at t (ambient_offset's).
 * Signs: look x = eye x - head yaw (yaw > 0 turns left), look y = eye y -
 * head pitch (pitch > 0 is down).
 */
static void calibrated_gaze(const struct generator *g, double t,
			    const struct face_values *base,
			    const double ambient[AMBIENT_AXES], double *eye_x,
			    double *eye_y, double *look_x, double *look_y,
			    double *pitch_au, double *yaw_au)
{
	double plan_x, plan_y, offset_x, offset_y;
	gaze_at(g, t, &plan_x, &plan_y);
	fixational_offset(&g->fixational, t, &offset_x, &offset_y);
	plan_x += offset_x;
	plan_y += offset_y;
	head_faps(g, t, base, ambient, pitch_au, yaw_au);
	double head_pitch = *pitch_au * DEGREES_PER_AU;
	double head_yaw = *yaw_au * DEGREES_PER_AU;
	double x = plan_x + head_yaw, y = plan_y + head_pitch;
	double square = x * x + y * y;
	if (square > CALIBRATED_EYE_RANGE * CALIBRATED_EYE_RANGE) {
		double size = sqrt(square);
		x *= CALIBRATED_EYE_RANGE / size;
		y *= CALIBRATED_EYE_RANGE / size;
	}
	*eye_x = quantize_degrees(x);
	*eye_y = quantize_degrees(y);
	*look_x = *eye_x - head_yaw;
	*look_y = *eye_y - head_pitch;
}

/* Where the calibrated line of sight points at t. */
static void calibrated_look(const struct generator *g, double t, double *x,
			    double *y)
{
	struct face_values blended;
	const struct face_values *base = face_at(g, t, &blended);
	double ambient[AMBIENT_AXES];
	ambient_offset(&g->ambient, t, ambient);
	double eye_x, eye_y, pitch, yaw;
	calibrated_gaze(g, t, base, ambient, &eye_x, &eye_y, x, y, &pitch, &yaw);
}

/*
 * The calibrated head's targets, degrees in the FAP senses, for a gaze
 * shift from the line of sight (look_x, look_y) to (x, y): the part of
 * the line of sight it follows moves by head_shift's rule (head.c); the
 * behaviour adds its own head movement (distress and irony: the thesis'
 * A·m/27.5 of the profile's range, and the signature's pitch); none for
 * discomfort and concentration, whose head comes back to rest.
 */
static void calibrated_head_target(struct generator *g, double look_x,
				   double look_y, double x, double y,
				   double *pitch, double *yaw)
{
	*pitch = g->plan.head_pitch_deg; /* the signature's (signature.c) */
	*yaw = 0.0;
	if (g->plan.head == HEAD_RULE_NEVER) {
		g->head_follow_x = g->head_follow_y = 0.0;
		return;
	}
	head_shift(look_x, look_y, x, y, &g->head_follow_x, &g->head_follow_y);
	/* Following the line of sight right (x > 0) turns the head right:
	 * yaw < 0; up (y > 0) raises it: pitch < 0. */
	*yaw = -g->head_follow_x;
	*pitch -= g->head_follow_y;
	double size = sqrt(x * x + y * y);
	if (g->plan.head == HEAD_RULE_ALWAYS && size > 0.0) {
		double intensity = size * g->plan.head_multiplier /
				   LEE_MAGNITUDE_CAP_TALKING;
		*yaw -= intensity * x / size * fabs(g->face.head_yaw) *
			DEGREES_PER_AU;
		*pitch -= intensity * y / size * fabs(g->face.head_pitch) *
			  DEGREES_PER_AU;
	}
}

/* ---- blinks (the calibrated model's, and the report) ---- */

static double blink_time(double seconds);
static double blink_gap(const struct generator *g);
static void draw_blink_offset(struct generator *g);

/* Starts a blink a gaze shift brings at t: it takes the place of the
 * spontaneous blink due next, so the next spontaneous one comes a gap
 * after that one's time and the rate stays the mode's. */
static void evoked_blink_at(struct generator *g, double t)
{
	double slot = g->next_blink;
	g->blink_start = t;
	g->blink_reference = slot;
	g->blink_amplitude = blinks_amplitude(&g->blinks);
	g->blink_drawn = calibrated_blink_interval(&g->blinks, g->blink_base);
	draw_blink_offset(g);
	g->next_blink = blink_time(g->blink_reference + blink_gap(g));
	if (g->on_blink)
		g->on_blink(t, true, g->event_data);
}

/* Starts a calibrated blink at t and draws the gap to the next one. */
static void calibrated_blink_at(struct generator *g, double t, bool evoked)
{
	g->blink_start = t;
	g->blink_reference = t;
	g->blink_amplitude = blinks_amplitude(&g->blinks);
	g->blink_drawn = calibrated_blink_interval(&g->blinks, g->blink_base);
	draw_blink_offset(g);
	g->next_blink = blink_time(g->blink_reference + blink_gap(g));
	if (g->on_blink)
		g->on_blink(t, evoked, g->event_data);
}

/* ---- saccades ---- */

/* True when the calibrated eyes scan the partner's face at mutual: every
 * behaviour but static, which holds them still. */
static bool scans_face(const struct generator *g)
{
	return g->plan.kind != GDL_BEHAVIOUR_STATIC &&
	       g->plan.active != GDL_BEHAVIOUR_STATIC;
}

/* Points the head's coupling at what a gaze shift from the line of sight
 * (look_x, look_y) to (x, y) calls for: in the calibrated model by
 * head_shift's rule, its latency after the eyes start (latency false: at
 * once); in the thesis model A·m/27.5 by the plan's rule (the line of
 * sight's start plays no part). */
static void couple_head(struct generator *g, double t, double look_x,
			double look_y, double x, double y, bool latency)
{
	if (g->model == GENERATOR_MODEL_CALIBRATED) {
		double pitch, yaw;
		calibrated_head_target(g, look_x, look_y, x, y, &pitch, &yaw);
		double from_pitch = head_motion_value(&g->head_move_pitch, t);
		double from_yaw = head_motion_value(&g->head_move_yaw, t);
		double amplitude = hypot(pitch - from_pitch, yaw - from_yaw);
		g->head_due = t + (latency ? head_movement_latency(amplitude) : 0.0);
		g->head_due_pitch = pitch;
		g->head_due_yaw = yaw;
		g->head_due_duration = head_movement_duration(amplitude);
		return;
	}
	double intensity = plan_head_coupling(&g->plan, x, y);
	double magnitude = sqrt(x * x + y * y);
	double pitch = 0.0, yaw = 0.0;
	if (intensity > 0.0 && magnitude > 0.0) {
		/* Gaze right (x > 0) turns the head right: yaw < 0. Gaze up
		 * raises it: pitch < 0. */
		yaw = -intensity * x / magnitude;
		pitch = -intensity * y / magnitude;
	}
	head_retarget(&g->head_pitch, t, pitch);
	head_retarget(&g->head_yaw, t, yaw);
}

/* The point a choice sends the eye to, in degrees. */
static void choice_point(const struct saccade_choice *choice, double *x,
			 double *y)
{
	*x = 0.0;
	*y = 0.0;
	if (choice->target == GAZE_TARGET_AWAY) {
		double angle = lee_direction_angle(choice->direction) * GAZE_PI /
			       180.0;
		*x = quantize_degrees(choice->magnitude * cos(angle));
		*y = quantize_degrees(choice->magnitude * sin(angle));
	}
}

/*
 * The duration of a calibrated saccade from (from_x, from_y) to (to_x,
 * to_y) starting at t: the law's, law_s, unless the eye would leave its
 * range before the head (just sent towards its next targets) has turned
 * enough; then the shortest, by milliseconds, that keeps the eye within
 * it (head-free gaze saccades last longer: Tomlinson & Bahra 1986).
 */
static double calibrated_gaze_duration(const struct generator *g, double t,
				       double from_x, double from_y,
				       double to_x, double to_y, double law_s)
{
	struct head_motion pitch = g->head_move_pitch, yaw = g->head_move_yaw;
	head_motion_start(&pitch, g->head_due, g->head_due_pitch,
			  g->head_due_duration);
	head_motion_start(&yaw, g->head_due, g->head_due_yaw,
			  g->head_due_duration);
	struct face_values blended;
	const struct face_values *base = face_at(g, t, &blended);
	double ambient[AMBIENT_AXES];
	ambient_offset(&g->ambient, t, ambient);
	double still_pitch = clamp_fap(g, FAP_HEAD_PITCH, base->fap[FAP_HEAD_PITCH]) *
				     DEGREES_PER_AU + ambient[AMBIENT_PITCH];
	double still_yaw = clamp_fap(g, FAP_HEAD_YAW, base->fap[FAP_HEAD_YAW]) *
				   DEGREES_PER_AU + ambient[AMBIENT_YAW];
	double limit = CALIBRATED_EYE_RANGE * CALIBRATED_EYE_RANGE;
	/* Where the eye ends once the head has arrived: when even that is
	 * out of its range (the expression's head, or a head that does not
	 * follow), no waiting helps, and the law's duration stands. */
	double settled = fmax(t + law_s, g->head_due + g->head_due_duration);
	double end_x = to_x + head_motion_value(&yaw, settled) + still_yaw;
	double end_y = to_y + head_motion_value(&pitch, settled) + still_pitch;
	if (end_x * end_x + end_y * end_y > limit + 1e-9)
		return law_s;
	for (double duration = law_s; duration < law_s + GAZE_LONGEST_STRETCH_S;
	     duration += 0.001) {
		double skew = calibrated_skew(duration);
		bool within = true;
		for (int k = 1; k <= GAZE_STRETCH_SAMPLES && within; k++) {
			double fraction = (double)k / GAZE_STRETCH_SAMPLES;
			double when = t + duration * fraction;
			double along = calibrated_profile(fraction, skew);
			const struct head_motion *p = when < g->head_due
								? &g->head_move_pitch
								: &pitch;
			const struct head_motion *y = when < g->head_due
							      ? &g->head_move_yaw
							      : &yaw;
			double eye_x = from_x + (to_x - from_x) * along +
				       head_motion_value(y, when) + still_yaw;
			double eye_y = from_y + (to_y - from_y) * along +
				       head_motion_value(p, when) + still_pitch;
			within = eye_x * eye_x + eye_y * eye_y <= limit + 1e-9;
		}
		if (within)
			return duration;
	}
	return law_s + GAZE_LONGEST_STRETCH_S;
}

/* Starts a calibrated saccade at t from (from_x, from_y) to (to_x, to_y)
 * over duration_s: the eye's motion, and the fixational movements from
 * its arrival. */
static void move_line_of_sight(struct generator *g, double t, double from_x,
			       double from_y, double to_x, double to_y,
			       double duration_s)
{
	fixational_restart(&g->fixational, t + duration_s);
	g->noise_on = false;
	g->eye = (struct eye_motion){
		from_x, from_y, to_x, to_y, t, duration_s, true,
		calibrated_skew(duration_s),
	};
}

/* Where a calibrated saccade from (from_x, from_y) for choice aims: the
 * choice's point, at mutual a face point of the partner's (fixational.c);
 * kept as the generator's aim, and the head sent towards its share. */
static void aim_calibrated(struct generator *g, double t,
			   const struct saccade_choice *choice, double from_x,
			   double from_y, double *aim_x, double *aim_y)
{
	double land_x, land_y;
	fixational_land(&g->fixational,
			choice->target == GAZE_TARGET_MUTUAL && scans_face(g), from_x,
			from_y, &land_x, &land_y);
	*aim_x = quantize_degrees(*aim_x + land_x);
	*aim_y = quantize_degrees(*aim_y + land_y);
	g->aim_x = *aim_x;
	g->aim_y = *aim_y;
	couple_head(g, t, from_x, from_y, *aim_x, *aim_y, true);
}

/* Starts a calibrated saccade from (from_x, from_y) aimed at (aim_x,
 * aim_y): it lands at the drawn gain (landing.c) at (*to_x, *to_y), over
 * the law's duration or longer while the head catches up (*duration_ms,
 * *lengthened), and a corrective saccade is due when it misses by
 * enough. */
static void land_calibrated(struct generator *g, double t, double from_x,
			    double from_y, double aim_x, double aim_y,
			    double *to_x, double *to_y, double *duration_ms,
			    bool *lengthened)
{
	double gain = landing_gain(&g->landing, hypot(aim_x - from_x, aim_y - from_y));
	*to_x = quantize_degrees(from_x + (aim_x - from_x) * gain);
	*to_y = quantize_degrees(from_y + (aim_y - from_y) * gain);
	double law_ms = lee_duration_ms(hypot(*to_x - from_x, *to_y - from_y));
	double duration_s = calibrated_gaze_duration(g, t, from_x, from_y, *to_x,
						     *to_y, law_ms / 1000.0);
	*lengthened = duration_s > law_ms / 1000.0;
	*duration_ms = *lengthened ? duration_s * 1000.0 : law_ms;
	move_line_of_sight(g, t, from_x, from_y, *to_x, *to_y, duration_s);
	g->corrective_due = HUGE_VAL;
	if (landing_needs_correction(hypot(aim_x - *to_x, aim_y - *to_y)))
		g->corrective_due = t + duration_s +
				    landing_corrective_latency(&g->landing);
}

/*
 * Starts the saccade `choice` at time t: the eye moves from where it is,
 * over the duration the law gives its actual rotation, and the head takes
 * its new coupling target. In the calibrated model the saccade lands
 * short of its aim by the drawn gain (landing.c), may last longer while
 * the head catches up, and a corrective saccade is due when it misses by
 * enough. Fills *event (all but fixation_s) for the report.
 */
static void start_saccade(struct generator *g, double t,
			  const struct saccade_choice *choice,
			  struct generator_event *event)
{
	bool calibrated = g->model == GENERATOR_MODEL_CALIBRATED;
	double from_x, from_y, to_x, to_y;
	if (calibrated)
		calibrated_look(g, t, &from_x, &from_y);
	else
		gaze_at(g, t, &from_x, &from_y);
	from_x = quantize_degrees(from_x);
	from_y = quantize_degrees(from_y);
	choice_point(choice, &to_x, &to_y);
	double aim_x = to_x, aim_y = to_y, duration_ms;
	bool lengthened = false;
	if (calibrated) {
		aim_calibrated(g, t, choice, from_x, from_y, &aim_x, &aim_y);
		land_calibrated(g, t, from_x, from_y, aim_x, aim_y, &to_x, &to_y,
				&duration_ms, &lengthened);
	} else {
		double delta = sqrt((to_x - from_x) * (to_x - from_x) +
				    (to_y - from_y) * (to_y - from_y));
		duration_ms = lee_duration_ms(delta);
		g->noise_on = false;
		g->eye = (struct eye_motion){
			from_x, from_y, to_x, to_y, t, duration_ms / 1000.0, false,
			0.0,
		};
	}
	g->gaze_target = choice->target;
	double head_pitch, head_yaw;
	if (calibrated) {
		head_pitch = g->head_due_pitch;
		head_yaw = g->head_due_yaw;
	} else {
		couple_head(g, t, from_x, from_y, to_x, to_y, true);
		head_pitch = g->head_pitch.target * g->face.head_pitch *
			     DEGREES_PER_AU;
		head_yaw = g->head_yaw.target * g->face.head_yaw * DEGREES_PER_AU;
	}
	/* A gaze shift brings a blink that starts with it, the likelier the
	 * larger (blinks.c). */
	double shift = hypot(aim_x - from_x, aim_y - from_y);
	if (calibrated && t >= g->blink_start + CALIBRATED_BLINK_LENGTH_S &&
	    gaze_random_uniform(&g->blinks) < blinks_evoked_probability(shift))
		evoked_blink_at(g, t);
	*event = (struct generator_event){
		.frame = frame_of_time(g, t),
		.time_s = t,
		.action = g->first->name,
		.behaviour = gdl_behaviour_name(g->plan.active),
		.target = choice->target,
		.direction = choice->direction,
		.magnitude_deg = choice->target == GAZE_TARGET_AWAY
					 ? choice->magnitude
					 : 0.0,
		.from_x_deg = from_x,
		.from_y_deg = from_y,
		.to_x_deg = to_x,
		.to_y_deg = to_y,
		.aim_x_deg = aim_x,
		.aim_y_deg = aim_y,
		.duration_ms = duration_ms,
		.lengthened = lengthened,
		.head_pitch_deg = head_pitch + 0.0, /* never -0 */
		.head_yaw_deg = head_yaw + 0.0,
	};
	if (calibrated)
		g->corrective = *event;
}

/* Plays the corrective saccade due at t: from where the line of sight
 * is to the aim of the saccade it corrects, reported as its own event
 * with the fixation left before the next decision. */
static void corrective_saccade(struct generator *g, double t)
{
	g->corrective_due = HUGE_VAL;
	/* Smooth noise has taken the eyes over, or a face shift since the
	 * landing has moved on: nothing to correct. */
	double held_x, held_y;
	fixational_held(&g->fixational, &held_x, &held_y);
	if (g->noise_on || held_x != 0.0 || held_y != 0.0)
		return;
	double from_x, from_y;
	calibrated_look(g, t, &from_x, &from_y);
	from_x = quantize_degrees(from_x);
	from_y = quantize_degrees(from_y);
	if (hypot(g->aim_x - from_x, g->aim_y - from_y) < CALIBRATED_SAME_POINT_DEG)
		return;
	double duration_ms = lee_duration_ms(hypot(g->aim_x - from_x,
						   g->aim_y - from_y));
	/* The next saccade, or the action's end, comes too soon after it. */
	double rest = g->next_decision < g->action_end ? g->next_decision
						       : g->action_end;
	if (!landing_corrective_fits(t, duration_ms / 1000.0, rest))
		return;
	move_line_of_sight(g, t, from_x, from_y, g->aim_x, g->aim_y,
			   duration_ms / 1000.0);
	struct generator_event event = g->corrective;
	event.frame = frame_of_time(g, t);
	event.time_s = t;
	event.from_x_deg = from_x;
	event.from_y_deg = from_y;
	event.to_x_deg = g->aim_x;
	event.to_y_deg = g->aim_y;
	event.duration_ms = duration_ms;
	event.lengthened = false;
	event.corrective = true;
	event.fixation_s = rest - (t + duration_ms / 1000.0);
	if (g->on_event)
		g->on_event(&event, g->event_data);
}

/* Reports a saccade with the fixation that follows it. */
static void report_saccade(struct generator *g, struct generator_event *event,
			   double fixation_s)
{
	event->fixation_s = fixation_s > 0.0 ? fixation_s : 0.0;
	if (g->on_event)
		g->on_event(event, g->event_data);
}

/* The time the eye arrives where its current motion ends. */
static double arrival_time(const struct generator *g)
{
	return g->eye.start + g->eye.duration;
}

/* True when the eye already rests where choice would send it at t: at
 * that very point; the calibrated model: at mutual for mutual, or within
 * CALIBRATED_SAME_POINT_DEG of it (which the fixational movements cover
 * anyway). */
static bool already_there(const struct generator *g, double t,
			  const struct saccade_choice *choice)
{
	if (g->noise_on || t < arrival_time(g))
		return false;
	double x, y;
	choice_point(choice, &x, &y);
	/* At mutual the calibrated eyes may hold any of the face's points. */
	if (g->model == GENERATOR_MODEL_CALIBRATED &&
	    choice->target == GAZE_TARGET_MUTUAL &&
	    g->gaze_target == GAZE_TARGET_MUTUAL)
		return true;
	if (g->model == GENERATOR_MODEL_CALIBRATED) {
		/* The point held, or where the fixational movements have
		 * taken the line of sight. */
		double held_x, held_y, now_x, now_y;
		fixational_held(&g->fixational, &held_x, &held_y);
		calibrated_look(g, t, &now_x, &now_y);
		return hypot(g->aim_x + held_x - x, g->aim_y + held_y - y) <
			       CALIBRATED_SAME_POINT_DEG ||
		       hypot(now_x - x, now_y - y) < CALIBRATED_SAME_POINT_DEG;
	}
	return g->eye.to_x == x && g->eye.to_y == y;
}

/* Plays a decision of Lee's engine at time t: the next target and the
 * fixation after it, changed by the behaviour. */
static void lee_decision(struct generator *g, double t)
{
	struct saccade_choice choice;
	struct generator_event event;
	g->plan.active = g->plan.kind;
	g->plan.at_mutual = !g->noise_on && g->gaze_target == GAZE_TARGET_MUTUAL;
	if (g->has_pending)
		choice = g->pending;
	else
		plan_lee_choice(&g->plan, &g->saccades, &choice);
	g->has_pending = false;
	bool to_end = g->turns && turns_choice(&g->plan, t, g->action_end,
					       g->first_decision, &choice);
	g->first_decision = false;
	/* Calibrated: a look away from a point away that would cross the
	 * partner's face stops on it first (with the plan's chance), for a
	 * look at mutual; the look away comes next. */
	if (g->model == GENERATOR_MODEL_CALIBRATED && !to_end && !g->noise_on &&
	    choice.target == GAZE_TARGET_AWAY &&
	    g->gaze_target == GAZE_TARGET_AWAY) {
		double x, y;
		choice_point(&choice, &x, &y);
		if (calibrated_crosses_face(g->aim_x, g->aim_y, x, y) &&
		    (g->plan.face_stop >= 1.0 ||
		     gaze_random_uniform(&g->saccades) < g->plan.face_stop)) {
			g->pending = choice;
			g->has_pending = true;
			memset(&choice, 0, sizeof choice);
			choice.target = GAZE_TARGET_MUTUAL;
		}
	}
	double fixation = plan_lee_interval(&g->plan, &g->fits, &g->saccades,
					    choice.target);
	if (to_end)
		fixation = g->action_end - t;
	/* Calibrated: deciding for the point already fixated is no saccade;
	 * the fixation goes on. */
	if (g->model == GENERATOR_MODEL_CALIBRATED &&
	    already_there(g, t, &choice)) {
		g->next_decision = t + fixation;
		if (g->turns)
			g->next_decision = turns_next_decision(
				&g->plan, t, g->next_decision, g->action_end);
		return;
	}
	start_saccade(g, t, &choice, &event);
	report_saccade(g, &event, fixation);
	g->next_decision = arrival_time(g) + fixation;
	if (g->turns)
		g->next_decision = turns_next_decision(&g->plan, t, g->next_decision,
						       g->action_end);
}

/* Plays the script's next step at time t, and says what comes after it:
 * the next step, Lee's engine when the opening is over, Perlin noise from
 * the eye's arrival, or stillness to the end of the action. */
static void script_decision(struct generator *g, double t)
{
	struct gaze_plan *plan = &g->plan;
	int step = plan->script_next++;
	bool last = plan->script_next >= plan->script_count;
	struct saccade_choice choice;
	plan_script_choice(plan, step, &choice);
	bool moves = !already_there(g, t, &choice);
	struct generator_event event;
	if (moves)
		start_saccade(g, t, &choice, &event);
	double next;
	if (!last)
		next = plan->script_start + plan->script_next * plan->script_step_s;
	else if (plan->lee)
		next = plan->script_start + plan->script_count * plan->script_step_s;
	else if (plan->perlin)
		next = fmax(t, arrival_time(g));
	else
		next = g->action_end;
	if (moves)
		report_saccade(g, &event, fmin(next, g->action_end) - arrival_time(g));
	g->next_decision = next;
	if (last && !plan->lee && plan->perlin) {
		g->noise_on = true;
		g->noise_start = next;
	} else if (last && !plan->lee) {
		g->next_decision = HUGE_VAL;
	}
}

/* Plays one Perlin tick at t: the head re-reads the noise's gaze. */
static void perlin_decision(struct generator *g, double t)
{
	double x, y;
	noise_position(g, t, &x, &y);
	double look_x = x, look_y = y;
	if (g->model == GENERATOR_MODEL_CALIBRATED)
		calibrated_look(g, t, &look_x, &look_y);
	couple_head(g, t, look_x, look_y, x, y, false);
	g->next_decision = t + PERLIN_HEAD_PERIOD_S;
}

/* Plays the plan's decision due at t. */
static void decide(struct generator *g, double t)
{
	struct gaze_plan *plan = &g->plan;
	if (plan->script_next < plan->script_count)
		script_decision(g, t);
	else if (plan->lee)
		lee_decision(g, t);
	else if (plan->perlin && g->noise_on)
		perlin_decision(g, t);
	else
		g->next_decision = HUGE_VAL;
}

/* ---- the face between events ---- */

/* The expression part of the face at time t: the blend from the previous
 * action's face to this one's over FACE_BLEND_S. Returns the generator's
 * own face (valid until the next event) or, while two faces blend,
 * `blended`, filled. */
static const struct face_values *face_at(const struct generator *g, double t,
					 struct face_values *blended)
{
	double weight = (t - g->blend_start) / FACE_BLEND_S;
	if (weight >= 1.0)
		return &g->face_to;
	if (weight <= 0.0)
		return &g->face_from;
	face_values_blend(&g->face_from, &g->face_to, weight, blended);
	return blended;
}

/* How far the jaw of a talking mouth is open at t, 0..1. */
static double syllable_at(const struct generator *g, double t)
{
	double since = t - g->syllable_start;
	if (since < 0.0 || since >= g->syllable_length)
		return 0.0;
	double wave = sin(GAZE_PI * since / g->syllable_length);
	return g->syllable_amplitude * wave * wave;
}

/* How closed a blink leaves the lids at t, 0..1. */
static double blink_at(const struct generator *g, double t)
{
	if (g->model == GENERATOR_MODEL_CALIBRATED)
		return blinks_shape(t - g->blink_start, g->blink_amplitude);
	return face_blink_shape(t - g->blink_start);
}

/* ---- blinks and syllables ---- */

/* The gap from one blink to the next under the current rate and jitter,
 * never shorter than a blink. */
static double blink_gap(const struct generator *g)
{
	if (g->model == GENERATOR_MODEL_CALIBRATED)
		return fmax(g->blink_drawn + g->blink_offset,
			    CALIBRATED_BLINK_LENGTH_S);
	return fmax(g->blink_base + g->blink_offset, FACE_BLINK_LENGTH_S);
}

/* Draws the jitter of the next blink interval, uniform in +-J. */
static void draw_blink_offset(struct generator *g)
{
	g->blink_offset = 0.0;
	if (g->blink_jitter > 0.0)
		g->blink_offset = (2.0 * gaze_random_uniform(&g->blinks) - 1.0) *
				  g->blink_jitter;
}

/* Rounds a blink time to the microsecond, so that blinks every 3.4 s
 * fall exactly on frames of 25 fps however many have gone by. */
static double blink_time(double seconds)
{
	return round(seconds * 1e6) / 1e6;
}

/* Plays the blink due now. */
static void blink(struct generator *g)
{
	if (g->model == GENERATOR_MODEL_CALIBRATED) {
		/* A blink due just before Lee's next decision waits for it,
		 * to start with its saccade. */
		if (g->plan.lee && g->next_decision < g->action_end &&
		    blinks_gathered(g->next_blink, g->next_decision)) {
			g->next_blink = g->next_decision;
			return;
		}
		calibrated_blink_at(g, g->next_blink, false);
		return;
	}
	if (g->on_blink)
		g->on_blink(g->next_blink, false, g->event_data);
	g->blink_start = g->next_blink;
	g->blink_reference = g->next_blink;
	draw_blink_offset(g);
	g->next_blink = blink_time(g->blink_reference + blink_gap(g));
}

/* Changes the blink rate at time t: the next blink comes the new gap
 * after the last one, but not before t nor during a blink. */
static void set_blink_rate(struct generator *g, double t, enum gdl_blink rate)
{
	double base = face_blink_interval(rate);
	if (g->model == GENERATOR_MODEL_CALIBRATED) {
		/* The gap drawn keeps its place in the distribution. */
		base = calibrated_blink_mean(g->plan.mode, rate) /
		       g->plan.blink_factor; /* the signature's (signature.c) */
		if (base == g->blink_base)
			return;
		g->blink_drawn *= base / g->blink_base;
		g->blink_base = base;
		double next = fmax(t, blink_time(g->blink_reference + blink_gap(g)));
		g->next_blink =
			fmax(next, g->blink_start + CALIBRATED_BLINK_LENGTH_S);
		return;
	}
	if (base == g->blink_base)
		return;
	g->blink_base = base;
	double next = fmax(t, blink_time(g->blink_reference + blink_gap(g)));
	g->next_blink = fmax(next, g->blink_start + FACE_BLINK_LENGTH_S);
}

/* Draws the syllable that starts at `start`. */
static void next_syllable(struct generator *g, double start)
{
	g->syllable_start = start;
	g->syllable_length =
		SYLLABLE_SHORTEST_S + (SYLLABLE_LONGEST_S - SYLLABLE_SHORTEST_S) *
					      gaze_random_uniform(&g->syllables);
	g->syllable_amplitude =
		SYLLABLE_SMALLEST +
		(1.0 - SYLLABLE_SMALLEST) * gaze_random_uniform(&g->syllables);
}

/* ---- actions ---- */

/* Stops Perlin noise where it is, so the next action starts from there. */
static void freeze_gaze(struct generator *g, double t)
{
	if (!g->noise_on)
		return;
	double x, y;
	noise_position(g, t, &x, &y);
	x = quantize_degrees(x);
	y = quantize_degrees(y);
	g->eye = (struct eye_motion){ x, y, x, y, t, 0.0, g->eye.calibrated, 0.0 };
	g->noise_on = false;
}

static void clamp_each_written(const struct generator *g,
			       const struct face_values *base, double value[69]);

/* Starts playing the action at the head of the queue. The face blends
 * from where it is; the eyes carry on (a saccade in flight ends first). */
static void start_action(struct generator *g)
{
	struct queued_action *action = g->first;
	double t = (double)action->start_frame / GENERATOR_STORYBOARD_FPS;
	g->action_start = t;
	g->action_end = (double)(action->start_frame + action->frames) /
			GENERATOR_STORYBOARD_FPS;
	struct face_values blended;
	struct face_values now = *face_at(g, t, &blended);
	const struct gdl_expression *expression =
		action->has_expression ? &action->expression : NULL;
	face_values_of(&g->face, expression, &g->face_to);
	clamp_each_written(g, &g->face_to, g->clamped_to);
	g->face_from = g->started ? now : g->face_to;
	g->blend_start = t;
	g->started = true;

	enum gdl_mode mode = expression && expression->mouth == GDL_MOUTH_TALKING
				     ? GDL_MODE_TALKING
				     : GDL_MODE_LISTENING;
	freeze_gaze(g, t);
	plan_prepare(&g->plan, &action->behaviour, mode, g->model);
	if (g->model == GENERATOR_MODEL_CALIBRATED)
		plan_allow_face_stops(&g->plan, g->fits.crossing,
				      &g->crossings);
	g->has_pending = false;
	g->corrective_due = HUGE_VAL;
	if (g->plan.head == HEAD_RULE_NEVER &&
	    g->model == GENERATOR_MODEL_CALIBRATED) {
		double from_pitch = head_motion_value(&g->head_move_pitch, t);
		double from_yaw = head_motion_value(&g->head_move_yaw, t);
		g->head_follow_x = g->head_follow_y = 0.0;
		g->head_due = t;
		g->head_due_pitch = 0.0;
		g->head_due_yaw = 0.0;
		g->head_due_duration =
			head_movement_duration(hypot(from_pitch, from_yaw));
	} else if (g->plan.head == HEAD_RULE_NEVER) {
		g->head_due = HUGE_VAL;
		head_retarget(&g->head_pitch, t, 0.0);
		head_retarget(&g->head_yaw, t, 0.0);
	}
	g->turns = turns_apply(&g->plan, t, g->action_end);
	g->first_decision = true;
	if (g->turns)
		turns_open(&g->plan);
	double opening = plan_opening_length(&g->plan);
	if (opening > 0.0 && g->action_end - t >= opening - 1e-9 &&
	    gaze_random_uniform(&g->saccades) < OPENING_PROBABILITY)
		plan_open(&g->plan);
	double ready = fmax(t, arrival_time(g));
	if (g->model == GENERATOR_MODEL_CALIBRATED)
		fixational_hold(&g->fixational, ready,
				g->gaze_target == GAZE_TARGET_MUTUAL &&
					scans_face(g));
	g->plan.script_start = ready;
	g->next_decision = HUGE_VAL;
	if (g->plan.script_count > 0)
		g->next_decision = ready;
	else if (g->plan.lee && g->model == GENERATOR_MODEL_CALIBRATED)
		g->next_decision = ready; /* a new action decides anew */
	else if (g->plan.lee)
		g->next_decision = ready + plan_lee_interval(&g->plan, &g->fits,
							     &g->saccades,
							     g->gaze_target);
	g->noise_seed = g->seed ^ ((uint64_t)action->number * 0x9E3779B97F4A7C15ULL);
	set_blink_rate(g, t,
		       expression && expression->has_blink ? expression->blink
							   : GDL_BLINK_DEFAULT);
}

/* Drops the action that just ended and starts the next one. */
static void switch_action(struct generator *g)
{
	struct queued_action *done = g->first;
	g->first = done->next;
	if (g->first == NULL)
		g->last = NULL;
	free(done->name);
	free(done);
	start_action(g);
}

/* What happens next in time. */
enum next_event { NEXT_NONE, NEXT_START, NEXT_SWITCH, NEXT_DECISION,
		  NEXT_BLINK, NEXT_SYLLABLE, NEXT_HEAD, NEXT_FIXATIONAL,
		  NEXT_CORRECTIVE, NEXT_AMBIENT };

/* Finds the earliest pending event and its time. */
static enum next_event earliest_event(const struct generator *g, double *when)
{
	enum next_event what = NEXT_NONE;
	*when = HUGE_VAL;
	if (!g->started) {
		if (g->first) {
			*when = 0.0;
			what = NEXT_START;
		}
	} else {
		if (g->first->next && g->action_end < *when) {
			*when = g->action_end;
			what = NEXT_SWITCH;
		}
		if (g->next_decision < g->action_end && g->next_decision < *when) {
			*when = g->next_decision;
			what = NEXT_DECISION;
		}
	}
	if (g->next_blink < *when) {
		*when = g->next_blink;
		what = NEXT_BLINK;
	}
	double syllable_end = g->syllable_start + g->syllable_length;
	if (syllable_end < *when) {
		*when = syllable_end;
		what = NEXT_SYLLABLE;
	}
	if (g->head_due < *when) {
		*when = g->head_due;
		what = NEXT_HEAD;
	}
	double fixational = fixational_next(&g->fixational);
	if (fixational < *when) {
		*when = fixational;
		what = NEXT_FIXATIONAL;
	}
	if (g->corrective_due < *when) {
		*when = g->corrective_due;
		what = NEXT_CORRECTIVE;
	}
	if (g->ambient.next < *when) {
		*when = g->ambient.next;
		what = NEXT_AMBIENT;
	}
	return what;
}

/* Plays every event up to t (inclusive) or before t (exclusive), in time
 * order. */
static void advance(struct generator *g, double t, bool inclusive)
{
	for (;;) {
		double when;
		enum next_event what = earliest_event(g, &when);
		if (what == NEXT_NONE || when > t || (!inclusive && when >= t))
			return;
		switch (what) {
		case NEXT_START:
			start_action(g);
			break;
		case NEXT_SWITCH:
			switch_action(g);
			break;
		case NEXT_DECISION:
			decide(g, when);
			break;
		case NEXT_BLINK:
			blink(g);
			break;
		case NEXT_SYLLABLE:
			next_syllable(g, when);
			break;
		case NEXT_HEAD: /* the calibrated head's (the thesis' retargets at once) */
			head_motion_start(&g->head_move_pitch, when, g->head_due_pitch,
					  g->head_due_duration);
			head_motion_start(&g->head_move_yaw, when, g->head_due_yaw,
					  g->head_due_duration);
			g->head_due = HUGE_VAL;
			break;
		case NEXT_FIXATIONAL:
			fixational_event(&g->fixational, when);
			break;
		case NEXT_CORRECTIVE:
			corrective_saccade(g, when);
			break;
		case NEXT_AMBIENT:
			ambient_event(&g->ambient, when, g->plan.mode);
			break;
		case NEXT_NONE:
			return;
		}
	}
}

/* ---- frames ---- */

/* value[n] = base's FAP n clamped into its range, for each FAP a frame
 * writes (the other entries are left alone and never read). */
static void clamp_each_written(const struct generator *g,
			       const struct face_values *base, double value[69])
{
	for (int i = 0; i < GENERATOR_FAP_COUNT; i++) {
		int number = generator_fap_numbers[i];
		value[number] = clamp_fap(g, number, base->fap[number]);
	}
}

/* clamp_each_written of the expression's face at a frame: copied from
 * clamped_to while the action's own face shows (no blend), which is most
 * frames. */
static void clamp_written_faps(const struct generator *g,
			       const struct face_values *base, double value[69])
{
	if (base == &g->face_to) {
		for (int i = 0; i < GENERATOR_FAP_COUNT; i++) {
			int number = generator_fap_numbers[i];
			value[number] = g->clamped_to[number];
		}
		return;
	}
	clamp_each_written(g, base, value);
}

/* How open a talking mouth's jaw is at t: the expression's share of
 * talking, the syllable and the profile's jaw (no syllable is read while
 * the mouth does not talk). */
static double jaw_at(const struct generator *g, const struct face_values *base,
		     double t)
{
	if (base->talking == 0.0)
		return 0.0;
	return base->talking * syllable_at(g, t) * g->face.jaw_talking;
}

/* Fills the frame's FAP values, rounded: the eyes' from the gaze (x, y)
 * in degrees (generator_degrees_to_au; set into value first), every
 * other from value. A value the same as the last frame's takes its
 * rounding from `rounding`, which keeps this frame's. */
static void round_faps(struct fap_rounding *rounding,
		       struct generator_frame *frame, double value[69],
		       double x, double y)
{
	double vergence = frame->vergence_deg;
	value[FAP_EYE_YAW_LEFT] = degrees_in_au(-(x + vergence));
	value[FAP_EYE_YAW_LEFT + 1] = degrees_in_au(-(x - vergence));
	value[FAP_EYE_PITCH_LEFT] = value[FAP_EYE_PITCH_LEFT + 1] =
		degrees_in_au(-y);
	for (int i = 0; i < GENERATOR_FAP_COUNT; i++) {
		double written = value[generator_fap_numbers[i]];
		if (written != rounding->from[i]) {
			rounding->from[i] = written;
			rounding->to[i] =
				fabs(written) < GENERATOR_ROUND_SMALL_LIMIT
					? (int)generator_round_small(written)
					: (int)generator_round(written);
		}
		frame->faps[i] = rounding->to[i];
	}
}

/* Composes a frame of the calibrated model: the eye takes the line of
 * sight less the head, the lids follow the eye. */
static void compose_calibrated(struct generator *g, long long index, double t,
			       struct generator_frame *frame)
{
	struct face_values blended;
	const struct face_values *base = face_at(g, t, &blended);
	double ambient[AMBIENT_AXES];
	ambient_offset(&g->ambient, t, ambient);
	double x, y, look_x, look_y, pitch, yaw;
	calibrated_gaze(g, t, base, ambient, &x, &y, &look_x, &look_y, &pitch, &yaw);
	double value[69];
	clamp_written_faps(g, base, value);
	value[FAP_HEAD_PITCH] = pitch;
	value[FAP_HEAD_YAW] = yaw;
	value[FAP_HEAD_ROLL] = head_within_neck(value[FAP_HEAD_ROLL] +
							ambient[AMBIENT_ROLL] /
								DEGREES_PER_AU,
						HEAD_NECK_ROLL_DEG);
	double closed = blink_at(g, t);
	lids_compose(&g->face, g->fap_ranges, base, y, closed, value,
		     frame->expression_lids);
	value[FAP_JAW] = clamp_fap(g, FAP_JAW, jaw_at(g, base, t));
	frame->index = index;
	frame->time_s = t;
	frame->action = g->first->name;
	frame->behaviour = gdl_behaviour_name(g->plan.active);
	frame->gaze_x_deg = x;
	frame->gaze_y_deg = y;
	frame->vergence_deg = g->vergence;
	frame->head_pitch_deg = value[FAP_HEAD_PITCH] * DEGREES_PER_AU;
	frame->head_yaw_deg = value[FAP_HEAD_YAW] * DEGREES_PER_AU;
	frame->head_roll_deg = value[FAP_HEAD_ROLL] * DEGREES_PER_AU;
	frame->blink = closed;
	frame->target = g->gaze_target;
	frame->look_x_deg = look_x;
	frame->look_y_deg = look_y;
	frame->expression_head_pitch_deg =
		clamp_fap(g, FAP_HEAD_PITCH, base->fap[FAP_HEAD_PITCH]) *
		DEGREES_PER_AU;
	frame->expression_head_yaw_deg =
		clamp_fap(g, FAP_HEAD_YAW, base->fap[FAP_HEAD_YAW]) * DEGREES_PER_AU;
	frame->expression_head_roll_deg =
		clamp_fap(g, FAP_HEAD_ROLL, base->fap[FAP_HEAD_ROLL]) *
		DEGREES_PER_AU;
	round_faps(&g->rounding, frame, value, x, y);
}

/* Fills a thesis frame's face from base and the frame's inputs (the
 * fields that depend on the time alone are the caller's). */
static void thesis_face(struct generator *g,
			const struct face_values *base,
			const struct thesis_inputs *in, double closing,
			double raise, struct generator_frame *frame)
{
	const struct gdl_face *face = &g->face;
	double value[69];
	clamp_written_faps(g, base, value);
	double expression_pitch = value[FAP_HEAD_PITCH];
	double expression_yaw = value[FAP_HEAD_YAW];

	value[FAP_HEAD_PITCH] = clamp_fap(g, FAP_HEAD_PITCH,
					  base->fap[FAP_HEAD_PITCH] +
						  in->head_pitch * face->head_pitch);
	value[FAP_HEAD_YAW] = clamp_fap(g, FAP_HEAD_YAW,
					base->fap[FAP_HEAD_YAW] +
						in->head_yaw * face->head_yaw);

	for (int side = 0; side < 2; side++) {
		int upper = FAP_UPPER_LID_LEFT + side;
		int lower = FAP_LOWER_LID_LEFT + side;
		frame->expression_lids[side] = value[upper];
		frame->expression_lids[2 + side] = value[lower];
		double lid = clamp_fap(g, upper, base->fap[upper] +
							 closing * face->upper_lid_lowered);
		lid += (face->upper_lid_closed - lid) * in->closed;
		value[upper] = clamp_fap(g, upper, lid);
		value[lower] = clamp_fap(g, lower, base->fap[lower] +
							   raise * face->lower_lid_raised);
	}
	value[FAP_JAW] = clamp_fap(g, FAP_JAW, in->jaw);

	double x = in->x, y = in->y;
	frame->gaze_x_deg = x;
	frame->gaze_y_deg = y;
	frame->vergence_deg = 0.0;
	double to_degrees = 1e-5 * 180.0 / GAZE_PI;
	frame->head_pitch_deg = value[FAP_HEAD_PITCH] * to_degrees;
	frame->head_yaw_deg = value[FAP_HEAD_YAW] * to_degrees;
	frame->head_roll_deg = value[FAP_HEAD_ROLL] * to_degrees;
	frame->blink = in->closed;
	frame->look_x_deg = x - frame->head_yaw_deg;
	frame->look_y_deg = y - frame->head_pitch_deg;
	frame->expression_head_pitch_deg = expression_pitch * to_degrees;
	frame->expression_head_yaw_deg = expression_yaw * to_degrees;
	frame->expression_head_roll_deg = frame->head_roll_deg;
	round_faps(&g->rounding, frame, value, x, y);
}

/* Composes the frame at time t from the state after every event up to t. */
static void compose(struct generator *g, long long index, double t,
		    struct generator_frame *frame)
{
	if (g->model == GENERATOR_MODEL_CALIBRATED) {
		compose_calibrated(g, index, t, frame);
		return;
	}
	struct face_values blended;
	const struct face_values *base = face_at(g, t, &blended);
	double x, y;
	gaze_at(g, t, &x, &y);
	struct still_gaze *still = &g->still;
	if (!still->known || x != still->from_x || y != still->from_y) {
		still->known = true;
		still->from_x = x;
		still->from_y = y;
		still->x = quantize_degrees(x);
		still->y = quantize_degrees(y);
		face_lid_coupling(still->x, still->y, &still->closing,
				  &still->raise);
	}
	struct thesis_inputs in = {
		.face_since = g->blend_start,
		.x = still->x,
		.y = still->y,
		.head_pitch = head_value(&g->head_pitch, t),
		.head_yaw = head_value(&g->head_yaw, t),
		.closed = blink_at(g, t),
		.jaw = jaw_at(g, base, t),
	};
	/* The action's own face with the inputs of the last such frame
	 * (bit for bit) makes that frame's face again. */
	struct still_face *last = &g->still_face;
	if (base != &g->face_to) { /* blending: no frame is the same */
		last->known = false;
		thesis_face(g, base, &in, still->closing, still->raise, frame);
	} else {
		if (!last->known || memcmp(&in, &last->inputs, sizeof in) != 0) {
			thesis_face(g, base, &in, still->closing, still->raise,
				    &last->frame);
			last->known = true;
			last->inputs = in;
		}
		*frame = last->frame;
	}
	frame->index = index;
	frame->time_s = t;
	frame->action = g->first->name;
	frame->behaviour = gdl_behaviour_name(g->plan.active);
	frame->target = g->gaze_target;
}

long long generator_frame_count(const struct generator *g)
{
	return (g->pushed_frames * g->fps + GENERATOR_STORYBOARD_FPS / 2) /
	       GENERATOR_STORYBOARD_FPS;
}

bool generator_next_frame(struct generator *g, struct generator_frame *frame)
{
	if (g->next_index >= generator_frame_count(g)) {
		if (!g->flushed && g->started) {
			double end = (double)g->pushed_frames /
				     GENERATOR_STORYBOARD_FPS;
			advance(g, end, false);
			g->flushed = true;
		}
		return false;
	}
	double t = (double)g->next_index / g->fps;
	advance(g, t, true);
	compose(g, g->next_index, t, frame);
	g->next_index++;
	return true;
}

/* ---- creating, pushing, freeing ---- */

/* Checks that every value of the face profile is a finite number. */
static int validate_face(const struct gdl_face *face, struct olhar_error *err)
{
	const double values[] = {
		face->upper_lid_lowered, face->upper_lid_raised,
		face->upper_lid_closed,  face->lower_lid_raised,
		face->lower_lid_lowered, face->pupil_dilated,
		face->pupil_narrowed,    face->brow_up_inner,
		face->brow_up_medial,    face->brow_up_outer,
		face->brow_down_inner,   face->brow_down_medial,
		face->brow_down_outer,   face->head_pitch,
		face->head_yaw,          face->head_roll,
		face->jaw_talking,       face->mouth_corners_smile,
		face->mouth_stretch_smile,
	};
	for (size_t i = 0; i < sizeof values / sizeof values[0]; i++)
		if (!isfinite(values[i]) || fabs(values[i]) > 1e6)
			return error_set(err, OLHAR_INVALID,
					 "face profile '%s': value %g is not a "
					 "FAP value (allowed: finite, within "
					 "+-1000000)",
					 face->name ? face->name : "?", values[i]);
	return OLHAR_OK;
}

int generator_create(const struct gdl_face *face, uint64_t seed,
		     const struct generator_options *options,
		     struct generator **generator, struct olhar_error *err)
{
	*generator = NULL;
	struct generator_options defaults = { 0 };
	if (options == NULL)
		options = &defaults;
	int fps = options->fps == 0 ? GENERATOR_STORYBOARD_FPS : options->fps;
	if (fps < GENERATOR_MIN_FPS || fps > GENERATOR_MAX_FPS)
		return error_set(err, OLHAR_INVALID,
				 "frame rate %d is out of %d..%d", fps,
				 GENERATOR_MIN_FPS, GENERATOR_MAX_FPS);
	if (!(options->blink_jitter >= 0.0 &&
	      options->blink_jitter <= GENERATOR_MAX_BLINK_JITTER))
		return error_set(err, OLHAR_INVALID,
				 "blink jitter %g s is out of [0, %g]",
				 options->blink_jitter, GENERATOR_MAX_BLINK_JITTER);
	if ((unsigned)options->model >= GENERATOR_MODEL_COUNT)
		return error_set(err, OLHAR_INVALID,
				 "unknown gaze model %d; allowed: calibrated, "
				 "thesis",
				 (int)options->model);
	double distance = options->target_distance_m == 0.0
				  ? GENERATOR_DEFAULT_TARGET_DISTANCE_M
				  : options->target_distance_m;
	if (!vergence_distance_valid(distance))
		return error_set(err, OLHAR_INVALID,
				 "target distance %g m is out of [%g, %g]",
				 distance, GENERATOR_MIN_TARGET_DISTANCE_M,
				 GENERATOR_MAX_TARGET_DISTANCE_M);
	if (face && validate_face(face, err))
		return err->status;
	struct generator *g = xcalloc(1, sizeof *g);
	if (face) {
		g->face = *face;
		g->face.name = xstrdup(face->name ? face->name : "face");
	} else {
		gdl_face_default(&g->face);
	}
	for (int number = 0; number < 69; number++)
		g->fap_ranges[number] = face_fap_range(&g->face, number);
	g->seed = seed;
	g->fps = fps;
	g->model = options->model;
	g->blink_jitter = options->blink_jitter;
	g->vergence = vergence_half_angle(g->model, distance);
	g->on_event = options->on_event;
	g->event_data = options->event_data;
	g->on_blink = options->on_blink;
	g->head_due = HUGE_VAL;
	g->corrective_due = HUGE_VAL;
	head_motion_rest(&g->head_move_pitch, 0.0);
	head_motion_rest(&g->head_move_yaw, 0.0);
	gaze_random_seed(&g->landing, seed, GAZE_STREAM_LANDING);
	ambient_init(&g->ambient, seed, g->model == GENERATOR_MODEL_CALIBRATED);
	if (g->model == GENERATOR_MODEL_CALIBRATED)
		calibrated_fit_intervals(&g->fits);
	gaze_random_seed(&g->saccades, seed, GAZE_STREAM_SACCADES);
	gaze_random_seed(&g->blinks, seed, GAZE_STREAM_BLINKS);
	gaze_random_seed(&g->syllables, seed, GAZE_STREAM_SYLLABLES);
	fixational_init(&g->fixational, seed, g->model == GENERATOR_MODEL_CALIBRATED,
			distance);
	g->gaze_target = GAZE_TARGET_MUTUAL;
	g->next_decision = HUGE_VAL;
	g->blink_start = -HUGE_VAL;
	g->blink_reference = 0.0;
	g->blink_base = face_blink_interval(GDL_BLINK_DEFAULT);
	if (g->model == GENERATOR_MODEL_CALIBRATED) {
		g->plan.mode = GDL_MODE_LISTENING;
		g->blink_base = calibrated_blink_mean(GDL_MODE_LISTENING,
						      GDL_BLINK_DEFAULT);
		g->blink_drawn = calibrated_blink_interval(&g->blinks,
							   g->blink_base);
	}
	draw_blink_offset(g);
	g->next_blink = blink_time(blink_gap(g));
	next_syllable(g, 0.0);
	*generator = g;
	return OLHAR_OK;
}

/* Fails unless every move of a part is well formed. */
static int validate_moves(const struct gdl_moves *moves, const char *where,
			  const char *part, struct olhar_error *err)
{
	if (moves->count > GDL_MAX_MOVES)
		return error_set(err, OLHAR_INVALID,
				 "%s: %s has %zu moves; at most %d are allowed",
				 where, part, moves->count, GDL_MAX_MOVES);
	for (size_t i = 0; i < moves->count; i++) {
		const struct gdl_move *move = &moves->moves[i];
		if ((unsigned)move->side > GDL_SIDE_BOTH ||
		    (move->movement != 0 && move->movement != 1))
			return error_set(err, OLHAR_INVALID,
					 "%s: %s[%zu] has an unknown side or "
					 "movement",
					 where, part, i + 1);
		if (!(move->intensity >= 0.0 && move->intensity <= 1.0))
			return error_set(err, OLHAR_INVALID,
					 "%s: %s[%zu]: intensity %g is out of "
					 "[0, 1]",
					 where, part, i + 1, move->intensity);
	}
	return OLHAR_OK;
}

/* Fails unless an expression's values are in their ranges. */
static int validate_expression(const struct gdl_expression *expression,
			       const char *where, struct olhar_error *err)
{
	if (validate_moves(&expression->brows_inner, where, "eyebrows.inner", err) ||
	    validate_moves(&expression->brows_medial, where, "eyebrows.medial",
			   err) ||
	    validate_moves(&expression->brows_outer, where, "eyebrows.outer", err) ||
	    validate_moves(&expression->lids_upper, where, "eyelids.upper", err) ||
	    validate_moves(&expression->lids_lower, where, "eyelids.lower", err))
		return err->status;
	const double head[3] = { expression->head_pitch, expression->head_yaw,
				 expression->head_roll };
	static const char *const head_names[3] = { "pitch", "yaw", "roll" };
	for (int i = 0; i < 3; i++)
		if (!(head[i] >= -1.0 && head[i] <= 1.0))
			return error_set(err, OLHAR_INVALID,
					 "%s: head.%s %g is out of [-1, 1]", where,
					 head_names[i], head[i]);
	if ((unsigned)expression->blink > GDL_BLINK_QUICK ||
	    (unsigned)expression->pupil > GDL_PUPIL_NARROWED ||
	    (unsigned)expression->mouth > GDL_MOUTH_SMILE)
		return error_set(err, OLHAR_INVALID,
				 "%s: unknown blink, pupil or mouth value", where);
	return OLHAR_OK;
}

int generator_push(struct generator *g, const struct generator_action *action,
		   struct olhar_error *err)
{
	char where[160];
	const char *name = action->name ? action->name : "";
	snprintf(where, sizeof where, "action %ld ('%.100s')", g->pushed + 1,
		 name);
	if (action->frames < 1 || action->frames > GENERATOR_MAX_ACTION_FRAMES)
		return error_set(err, OLHAR_INVALID,
				 "%s: length %ld frames is out of 1..%ld (24 "
				 "hours at %d fps)",
				 where, action->frames, GENERATOR_MAX_ACTION_FRAMES,
				 GENERATOR_STORYBOARD_FPS);
	struct gdl_behaviour behaviour = action->behaviour;
	if (action->expression) {
		if (validate_expression(action->expression, where, err))
			return err->status;
		if (action->expression->has_behaviour)
			behaviour = action->expression->behaviour;
		else
			gdl_behaviour_defaults(GDL_BEHAVIOUR_DEFAULT, &behaviour);
	}
	if (plan_validate(&behaviour, g->model, where, err))
		return err->status;
	struct queued_action *queued = xcalloc(1, sizeof *queued);
	queued->name = xstrdup(name);
	queued->has_expression = action->expression != NULL;
	if (action->expression)
		queued->expression = *action->expression;
	queued->behaviour = behaviour;
	queued->start_frame = g->pushed_frames;
	queued->frames = action->frames;
	queued->number = ++g->pushed;
	if (g->last)
		g->last->next = queued;
	else
		g->first = queued;
	g->last = queued;
	g->pushed_frames += action->frames;
	g->flushed = false;
	return OLHAR_OK;
}

void generator_free(struct generator *g)
{
	if (g == NULL)
		return;
	while (g->first) {
		struct queued_action *next = g->first->next;
		free(g->first->name);
		free(g->first);
		g->first = next;
	}
	free(g->face.name);
	free(g);
}

const struct gdl_face *generator_face(const struct generator *g)
{
	return &g->face;
}
