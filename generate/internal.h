/*
 * generate/internal.h: what the files of generate/ share among themselves.
 * Private to the module: other modules include generate/generate.h only.
 *
 *   random.c      the seeded random streams
 *   lee.c         Lee's saccade model: magnitude, direction, duration,
 *                 velocity profile, fixation intervals
 *   plan.c        the behaviours: what each one does with the next saccade
 *   face.c        the face profile's mapping of an expression to FAPs,
 *                 lid coupling, blinks, the mouth
 *   calibrated.c  the calibrated model's intervals, mutual-gaze
 *                 probability, velocity profile, head share, lids, blinks
 *   vergence.c    the calibrated eyes' convergence on the target
 *   lids.c        the calibrated upper lids: the cornea's gain, no overlap
 *   fixational.c  the calibrated microsaccades, drift and face scanning
 *   blinks.c      the calibrated blinks' waveform, amplitude, gaze-evoked
 *                 curve and gathering onto saccades
 *   turns.c       the calibrated turn-taking gaze at actions' starts, ends
 *   head.c        the calibrated head in a gaze shift: its share, its path
 *   landing.c     the calibrated saccades' undershoot and corrections
 *   ambient.c     the calibrated head's ambient motion
 *   generator.c   the runner: actions, events in time order, frames
 *   storyboard.c  pushing a whole storyboard through a resolver
 *   writers.c     the FAP, trace and events files; number formatting
 *   engines.c     ARKit blendshapes, rotations, the ARKit CSV and BVH
 *   bml.c         the BML 1.0 writer
 *   model_check.c the statistics of `olhar model check`
 *   living_check.c its rows on the calibrated model's living eyes
 *   shift_check.c its rows on landing and the head in gaze shifts
 */
#ifndef OLHAR_GENERATE_INTERNAL_H
#define OLHAR_GENERATE_INTERNAL_H

#include "generate/generate.h"

/* C11 with POSIX.1-2008 does not promise M_PI. */
#define GAZE_PI 3.14159265358979323846

/* Seconds of one storyboard frame. */
#define STORYBOARD_FRAME_S (1.0 / GENERATOR_STORYBOARD_FPS)

/* Random streams of one seed: one per kind of event. */
enum gaze_stream {
	GAZE_STREAM_SACCADES = 1,
	GAZE_STREAM_BLINKS = 2,
	GAZE_STREAM_SYLLABLES = 3,
	GAZE_STREAM_NOISE = 4,
	GAZE_STREAM_FIXATIONAL = 5,
	GAZE_STREAM_LANDING = 6,
	GAZE_STREAM_AMBIENT = 7,
};

/* ---- plan.c: the behaviours ---- */

/* When the head follows the eyes (docs/generate.md, "Head, lids and eyes"; Chopra-Khullar & Badler):
 * past 25° horizontally or 10° vertically, always, or never. */
enum head_rule { HEAD_RULE_LITERATURE, HEAD_RULE_ALWAYS, HEAD_RULE_NEVER };

/* The multiplier m of the head's coupling A·m/27.5. */
#define HEAD_MULTIPLIER 0.15
#define HEAD_MULTIPLIER_DISTRESS 0.5
/* The thresholds of the literature rule, in degrees. */
#define HEAD_HORIZONTAL_THRESHOLD 25.0
#define HEAD_VERTICAL_THRESHOLD 10.0

/* The magnitude of the scripted looks (slideDown, turnEyes), degrees. */
#define SCRIPT_MAGNITUDE 15.0
/* slideDown: 300 frames at 25 fps in five equal parts; turnEyes: 40
 * frames in four. */
#define SLIDE_DOWN_STEPS 5
#define SLIDE_DOWN_LENGTH_S 12.0
#define TURN_EYES_STEPS 4
#define TURN_EYES_LENGTH_S 1.6
/* The probability that distress (irony) opens with slideDown (turnEyes). */
#define OPENING_PROBABILITY 0.5

/* Longest script: slideDown's five looks. */
#define SCRIPT_MAX_STEPS 5

/*
 * What the action's behaviour does with the eyes. A plan may have a script
 * (saccades at fixed times: lookTo, the cognitive looks, static, slideDown,
 * turnEyes, and the openings of distress and irony), then Lee's engine with
 * the behaviour's changes, or Perlin noise.
 */
struct gaze_plan {
	enum generator_model model;
	enum gdl_behaviour_kind kind;     /* the action's behaviour */
	enum gdl_behaviour_kind active;   /* the one moving the eyes now */
	enum gdl_mode mode;               /* Lee's mode */
	bool lee;                         /* Lee's engine once the script ends */
	bool perlin;                      /* smooth noise once it ends */
	double perlin_amplitude;          /* degrees */
	double weights[GDL_DIRECTION_COUNT];
	double mutual;                    /* p(next target mutual) */
	double mutual_again;              /* the same, the eyes at mutual */
	bool at_mutual;                   /* the eyes rest at mutual now */
	double face_stop;                 /* p(a crossing of the face stops) */
	bool opens_away;                  /* the first decision looks away */
	double magnitude_factor;          /* A' = A * factor, capped */
	double magnitude_cap;             /* degrees */
	double interval_factor;           /* I' = I * factor, >= 50 ms */
	enum head_rule head;
	double head_multiplier;
	/* the script */
	enum gdl_behaviour_kind script_kind;
	int script_count;                 /* 0: none */
	int script_next;                  /* next step to play */
	bool script_mutual;               /* static: back to primary */
	enum gdl_direction script[SCRIPT_MAX_STEPS];
	double script_magnitude;          /* degrees */
	double script_step_s;             /* seconds between steps */
	double script_start;              /* when step 0 plays */
	/* the calibrated model's signature (generate/signature.c) */
	int vertical;                     /* -1 looks down, 1 up, 0 neither */
	double head_pitch_deg;            /* held while it plays; > 0 down */
	double blink_factor;              /* times the mode's blink rate */
};

/* The calibrated model's signatures (docs/generate.md, "Signatures");
 * each figure is olhar's own. */
#define SIGNATURE_HALF_MASS 0.5        /* weights on the down (up) half */
#define SIGNATURE_LOOK_DEG 10.0        /* the least down (up) look */
#define SIGNATURE_MUTUAL_SHARE 0.3     /* distress, irony: at most */
#define SIGNATURE_HEAD_PITCH_DEG 8.0   /* distress down, irony up */
#define SIGNATURE_BLINK_CONCENTRATION 0.4 /* times the mode's blink rate */
#define SIGNATURE_BLINK_DISCOMFORT 1.5

/* -1 when the weights put at least SIGNATURE_HALF_MASS on the three down
 * directions, 1 on the three up ones, else 0. */
int signature_vertical_of(const double weights[GDL_DIRECTION_COUNT]);

/* Sets the plan's signature from its behaviour and weights (nothing in
 * the thesis model); call at the end of plan_prepare. */
void signature_prepare(struct gaze_plan *plan);

/* The share of time at mutual a behaviour of kind plays, given the share
 * it would have. */
double signature_mutual_share(enum gdl_behaviour_kind kind, double share);

/* An away look's magnitude under the plan's signature: a look into its
 * vertical half at least SIGNATURE_LOOK_DEG, within the cap. */
double signature_magnitude(const struct gaze_plan *plan,
			   enum gdl_direction direction, double magnitude);

/* Sets up plan for behaviour played in mode (the script, when there is
 * one, still needs its start; an opening is added by plan_open). */
void plan_prepare(struct gaze_plan *plan, const struct gdl_behaviour *behaviour,
		  enum gdl_mode mode, enum generator_model model);

/* The length of the opening distress or irony may play, 0 for others. */
double plan_opening_length(const struct gaze_plan *plan);

/* Makes plan open with slideDown (distress) or turnEyes (irony). */
void plan_open(struct gaze_plan *plan);

/* The next saccade Lee's engine chooses under the plan; a plan that
 * opens away spends that on this choice. */
struct saccade_choice {
	enum gaze_target target;
	enum gdl_direction direction;     /* away only */
	double magnitude;                 /* degrees from primary */
};
void plan_lee_choice(struct gaze_plan *plan, struct gaze_random *random,
		     struct saccade_choice *choice);

/* ---- turns.c ---- */

/* A talking action's last TURNS_END_S are at mutual; actions shorter than
 * TURNS_SHORTEST_S take no turn-taking (olhar's figures). */
#define TURNS_END_S 1.5
#define TURNS_SHORTEST_S 4.0

/* True when the turn-taking gaze applies to an action played under plan:
 * the calibrated model's Lee engine under the default behaviour, the
 * action at least TURNS_SHORTEST_S long. */
bool turns_apply(const struct gaze_plan *plan, double action_start,
		 double action_end);

/* Opens a turn: a talking plan's first decision looks away. */
void turns_open(struct gaze_plan *plan);

/* Bends the decision at t (first: the action's first) of an action ending
 * at action_end: a listener's first is mutual; a speaker's in the last
 * TURNS_END_S is mutual, and true says it holds to the end. */
bool turns_choice(const struct gaze_plan *plan, double t, double action_end,
		  bool first, struct saccade_choice *choice);

/* The time of the decision after one at t planned for `next`: a
 * speaker's never later than the last TURNS_END_S. */
double turns_next_decision(const struct gaze_plan *plan, double t, double next,
			   double action_end);

/* The fixation intervals of the calibrated model (calibrated.c). */
struct interval_fits;

/* The fixation after a saccade to target: the model's draw (Lee's, or
 * the calibrated fits) changed by the behaviour and clamped to the
 * model's minimum (50 or 100 ms). */
double plan_lee_interval(const struct gaze_plan *plan,
			 const struct interval_fits *fits,
			 struct gaze_random *random, enum gaze_target target);

/* The script's step `step` as a saccade choice. */
void plan_script_choice(const struct gaze_plan *plan, int step,
			struct saccade_choice *choice);

/* The head's coupling intensity for a gaze target (x, y) in degrees, by
 * the plan's rule: A·m/27.5 or 0. */
double plan_head_coupling(const struct gaze_plan *plan, double x_deg,
			  double y_deg);

/* Checks a behaviour's parameters under a model (lookTo's limit is the
 * model's); OLHAR_INVALID naming `where`. */
int plan_validate(const struct gdl_behaviour *behaviour,
		  enum generator_model model, const char *where,
		  struct olhar_error *err);

/* ---- calibrated.c ---- */

/* One fitted interval distribution, frames at 30 fps: a log-normal's
 * log-mean and log-s.d., or a Normal's mean and s.d. */
struct interval_fit {
	bool lognormal;
	double location, scale;
	double shift;                     /* frames added to a draw */
};
struct interval_fits {
	struct interval_fit fit[2][2]; /* [mode][gaze_target] */
	double crossing[2];            /* [mode]: Lee's, plan_crossing_chance */
};

/* The partner's face seen from 1 m, an ellipse about a centre below
 * the eyes (the mutual point, 0, 0): a head 15.5 cm broad, from the brows
 * 3 cm above the eyes to the chin 11 cm below them (olhar's own round
 * figures of an adult face). */
#define FACE_HALF_WIDTH_DEG 4.4
#define FACE_HALF_HEIGHT_DEG 4.0
#define FACE_CENTRE_DEG (-2.3)

/* True when the straight path from (x0, y0) to (x1, y1), degrees, passes
 * over the partner's face while both its ends lie off it. */
bool calibrated_crosses_face(double x0, double y0, double x1, double y1);

/* The chance that a look away drawn under plan, from a point away drawn
 * under it, would cross the partner's face: `pairs` pairs from a fixed
 * stream, so the same every run. */
double plan_crossing_chance(const struct gaze_plan *plan, int pairs);
/* The pairs of Lee's own looks (made once a generator) and of any other
 * behaviour's (once an action). */
#define LEE_CROSSING_PAIRS 20000
#define PLAN_CROSSING_PAIRS 2000

/* The crossing chances of the other behaviours a generator has played,
 * each kept with the plan it was drawn under: a plan whose looks away
 * are drawn alike (plan.c, same_looks_away) has the same chance, since
 * the pairs come from a fixed stream, so an action playing such a
 * behaviour again takes the chance kept instead of drawing its pairs.
 * The oldest entry makes room for a new one. Zeroed: empty. */
#define CROSSING_MEMO_SIZE 16
struct crossing_memo {
	int count, next;
	struct crossing_entry {
		struct gaze_plan plan;
		double chance;
	} entries[CROSSING_MEMO_SIZE];
};

/* Sets plan's chance that a look away crossing the face stops on it
 * first (generator.c), s = min(1, p / c), and lowers its mutual
 * probability after a look away by what those stops add: p' = (p - s c)
 * / (1 - s c); c from crossing[mode] for the default behaviour, from
 * plan_crossing_chance otherwise (kept in memo). */
void plan_allow_face_stops(struct gaze_plan *plan, const double crossing[2],
			   struct crossing_memo *memo);

/* Fits the four interval distributions so that their means and s.d.
 * are the published ones: a look at mutual cut at 100 ms, a fixation
 * away 100 ms plus a log-normal, so that it rises from the floor. */
void calibrated_fit_intervals(struct interval_fits *fits);

/* Draws a fixation interval in seconds, redrawing under 100 ms. */
double calibrated_interval(const struct interval_fits *fits,
			   struct gaze_random *random, enum gdl_mode mode,
			   enum gaze_target target);

/* The velocity profile: symmetric up to 40 ms, the acceleration a third
 * of the duration from a 40 degree saccade on (skewness). */
#define SACCADE_SYMMETRIC_DURATION_S 0.040
#define SACCADE_SKEWED_AMPLITUDE 40.0
#define SACCADE_SKEWED_SKEWNESS (1.0 / 3.0)

/* The skew b of the profile of a saccade lasting duration_s. */
double calibrated_skew(double duration_s);

/* The fraction of the rotation done at fraction t of the duration:
 * s = 3t^2 - 2t^3 + 3b t^2 (1 - t)^2, whose velocity 6t(1-t)(1+b(1-2t))
 * is a parabola (b = 0) skewed towards the start. */
double calibrated_profile(double t, double skew);

/* Lid-eye coupling: intensities of the profile's lid values per degree
 * of the eye's vertical rotation (the thesis' Eq. 4.8 and 4.7 rates). */
#define LID_UPPER_PER_DEGREE (0.7 / LEE_MAGNITUDE_CAP_TALKING)
#define LID_LOWER_PER_DEGREE (0.5 / LEE_MAGNITUDE_CAP_TALKING)
/* Outside a blink the expression lowers the upper lid by at most this
 * share of the profile's closing: 4.25 mm (MRD1) of an 11.7 mm iris. */
#define LID_COVER_LIMIT (4.25 / 11.7)

/* The lids' intensities for an eye pitched up by eye_pitch_up_deg:
 * *upper > 0 lowers the upper lid (< 0 raises it), *lower > 0 raises the
 * lower lid (< 0 lowers it). */
void calibrated_lid_follow(double eye_pitch_up_deg, double *upper,
			   double *lower);

/* Blinks: closing 70 ms, opening 2.5 times longer (blinks.c). */
#define CALIBRATED_BLINK_CLOSE_S 0.070
#define CALIBRATED_BLINK_LENGTH_S (CALIBRATED_BLINK_CLOSE_S * (1.0 + 2.5))

/* The mean interval between blinks in a mode under a blink preset. */
double calibrated_blink_mean(enum gdl_mode mode, enum gdl_blink preset);

/* Draws a blink interval: log-normal with that mean and CV 0.596, never
 * shorter than a blink. */
double calibrated_blink_interval(struct gaze_random *random, double mean_s);


/* ---- head.c ---- */

/* The head in a gaze shift (docs/generate.md, "Eye and head"): it turns
 * by what would leave the eye more than HEAD_EYE_ONLY_RANGE off centre
 * along the shift (Freedman & Sparks 1997: none below 20 degrees with
 * the eye centred, more with the eye already turned the shift's way,
 * less with it turned the other way), plus HEAD_PROPENSITY of the rest
 * (olhar's own; Fuller 1992's head movement propensity). It starts
 * HEAD_LATENCY_S after the eyes (20-40 ms) for small movements, with
 * them from HEAD_LEAD_AMPLITUDE on (Herst, Epelboim & Steinman 2001: in
 * natural large shifts the head starts first or with the eyes), and
 * takes HEAD_DURATION_BASE_S + HEAD_DURATION_PER_DEGREE_S per degree. */
#define HEAD_EYE_ONLY_RANGE 20.0
#define HEAD_PROPENSITY 0.25
#define HEAD_LATENCY_S 0.03
#define HEAD_LEAD_AMPLITUDE 20.0
#define HEAD_DURATION_BASE_S 0.12
#define HEAD_DURATION_PER_DEGREE_S 0.004
/* The calibrated head turns at most this far from straight ahead,
 * degrees, expression and gaze together: within the neck's active range
 * (about 80 degrees of rotation, 50-60 of flexion and extension, 45 of
 * lateral bending, Youdas et al. 1992); olhar's own round figures. */
#define HEAD_NECK_YAW_DEG 60.0
#define HEAD_NECK_PITCH_DEG 50.0
#define HEAD_NECK_ROLL_DEG 30.0

/* Moves the head's part of the line of sight (*head_x, *head_y, degrees,
 * in the line of sight's axes) for a gaze shift from (look_x, look_y) to
 * (aim_x, aim_y) by the rule above, never leaving the eye further than
 * CALIBRATED_EYE_RANGE from the aim. */
void head_shift(double look_x, double look_y, double aim_x, double aim_y,
		double *head_x, double *head_y);

/* How long a head movement of amplitude_deg takes, seconds. */
double head_movement_duration(double amplitude_deg);

/* How long after the eyes a head movement of amplitude_deg starts. */
double head_movement_latency(double amplitude_deg);

/* One axis of the calibrated head: a quintic from the state it had when
 * it started to rest at target over duration (0: at rest on target). */
struct head_motion {
	double coefficient[6];
	double start, duration, target;
};

/* Puts the axis at rest on value. */
void head_motion_rest(struct head_motion *motion, double value);

/* The axis' value at t. */
double head_motion_value(const struct head_motion *motion, double t);

/* Starts a movement at t to target over duration, from the axis'
 * position, velocity and acceleration at t (so no jump in any of them). */
void head_motion_start(struct head_motion *motion, double t, double target,
		       double duration);

/* ---- landing.c ---- */

/* Saccades fall short (Becker 1989; Abrams, Meyer & Kornblum 1989): the
 * gain (landing / aim) is 1 - LANDING_UNDERSHOOT from
 * LANDING_FULL_UNDERSHOOT_DEG on, less below, with s.d. LANDING_GAIN_SD
 * (scaled alike) drawn within LANDING_GAIN_LIMIT s.d.; none under
 * LANDING_SMALLEST_DEG. A miss of LANDING_CORRECTIVE_SMALLEST_DEG or more
 * brings a corrective saccade 100-200 ms after landing, to the aim. The
 * figures are olhar's, within the published ranges (docs/generate.md). */
#define LANDING_UNDERSHOOT 0.07
#define LANDING_FULL_UNDERSHOOT_DEG 10.0
#define LANDING_GAIN_SD 0.05
#define LANDING_GAIN_LIMIT 2.5
#define LANDING_SMALLEST_DEG 1.0
#define LANDING_CORRECTIVE_SMALLEST_DEG 0.5
#define LANDING_CORRECTIVE_EARLIEST_S 0.100
#define LANDING_CORRECTIVE_LATEST_S 0.200
/* A corrective saccade is dropped unless this much fixation is left after
 * it before the next saccade (olhar's own: no saccade starts as another
 * lands). */
#define LANDING_CORRECTIVE_LEAST_FIXATION_S 0.050

/* Draws the gain of a saccade aimed amplitude_deg away. */
double landing_gain(struct gaze_random *random, double amplitude_deg);

/* True when a landing error_deg off the aim brings a corrective saccade. */
bool landing_needs_correction(double error_deg);

/* Draws how long after landing the corrective saccade starts. */
double landing_corrective_latency(struct gaze_random *random);

/* True when a corrective saccade starting at start for duration_s leaves
 * LANDING_CORRECTIVE_LEAST_FIXATION_S before next (the next saccade or
 * the action's end). */
bool landing_corrective_fits(double start, double duration_s, double next);

/* ---- ambient.c ---- */

/* The head's axes the ambient motion moves: yaw, pitch, roll. */
#define AMBIENT_AXES 3
#define AMBIENT_YAW 0
#define AMBIENT_PITCH 1
#define AMBIENT_ROLL 2
/* A new posture every 1-2.5 s (olhar's own). */
#define AMBIENT_SHORTEST_S 1.0
#define AMBIENT_LONGEST_S 2.5

struct ambient {
	bool on;                    /* the calibrated model */
	struct gaze_random random;
	double from[AMBIENT_AXES], to[AMBIENT_AXES]; /* degrees */
	double start, length, next; /* next: HUGE_VAL when off */
};

/* Sets up the motion (on: the calibrated model) from seed's own stream. */
void ambient_init(struct ambient *ambient, uint64_t seed, bool on);

/* Draws the next posture at t, with the spread of mode. */
void ambient_event(struct ambient *ambient, double t, enum gdl_mode mode);

/* The head's ambient offset at t, degrees in the FAP senses (yaw > 0
 * turns left, pitch > 0 down, roll); 0 when off. */
void ambient_offset(const struct ambient *ambient, double t,
		    double offset[AMBIENT_AXES]);

/* ---- vergence.c ---- */

/* Half the interpupillary distance, metres: a mean adult IPD of 63 mm
 * (Dodgson 2004). */
#define VERGENCE_HALF_IPD_M 0.0315

/* True when distance_m is a target distance generator_create accepts. */
bool vergence_distance_valid(double distance_m);

/* The angle, degrees, each eye turns towards the nose to fixate a point
 * distance_m ahead: atan(0.0315 / d) in the calibrated model, to the
 * micro-degree; 0 (conjugate gaze) in the thesis model. */
double vergence_half_angle(enum generator_model model, double distance_m);

/* ---- model_check.c and living_check.c ---- */

/* A look must be within a degree of its target by Lee's duration plus
 * this (the corrective saccade's time), seconds. */
#define MODEL_CHECK_LATE_S 0.25

/* Adds a row to a model check's report (a failed one fails it). */
void model_check_add_row(struct model_check_report *report,
			 const char *statistic, double observed,
			 const char *published, const char *test, bool ok);

/* Plays the living eyes' runs from seed into sample. */
int living_check_draw(uint64_t seed, struct living_sample *sample,
		      struct olhar_error *err);

/* Adds the living eyes' rows to report. */
void living_check_evaluate(const struct living_sample *sample,
			   struct model_check_report *report);

/* ---- shift_check.c ---- */

/* Gathers one saccade of model_check's run in mode into sample. */
void shift_check_collect(struct shift_sample *sample, int mode,
			 const struct generator_event *event);

/* Plays the head and wide-look probes and the ambient runs from seed. */
int shift_check_draw(uint64_t seed, struct shift_sample *sample,
		     struct olhar_error *err);

/* Adds the landing and head rows to report. */
void shift_check_evaluate(const struct shift_sample *sample,
			  struct model_check_report *report);

/* ---- fixational.c ---- */

/* Microsaccades (Martinez-Conde, Macknik & Hubel 2004): FIXATIONAL_RATE a
 * second, at least FIXATIONAL_REFRACTORY_S apart; log-normal amplitudes of
 * median FIXATIONAL_MEDIAN_DEG and log-s.d. FIXATIONAL_SPREAD (95 % under
 * 0.91 degree), redrawn over FIXATIONAL_LARGEST_DEG; the direction off
 * horizontal triangular within +-FIXATIONAL_TILT_DEG. Drift between them:
 * a speed uniform in FIXATIONAL_DRIFT_SLOWEST..FASTEST deg/s in a uniform
 * direction, turned back past FIXATIONAL_DRIFT_REACH_DEG. The face
 * (Rogers et al. 2018): the partner's eyes half each
 * of FIXATIONAL_EYE_SHARE, the mouth FIXATIONAL_MOUTH_BELOW_EYES_MM below
 * them, each held 0.3-0.8 s. docs/generate.md gives each source. */
#define FIXATIONAL_RATE 1.5
#define FIXATIONAL_REFRACTORY_S 0.150
#define FIXATIONAL_MEDIAN_DEG 0.4
#define FIXATIONAL_SPREAD 0.5
#define FIXATIONAL_LARGEST_DEG 1.2
#define FIXATIONAL_TILT_DEG 60.0
#define FIXATIONAL_DRIFT_SLOWEST 0.1
#define FIXATIONAL_DRIFT_FASTEST 0.4
#define FIXATIONAL_DRIFT_REACH_DEG 0.2
#define FIXATIONAL_EYE_SHARE 0.7
#define FIXATIONAL_MOUTH_BELOW_EYES_MM 70.0
#define FIXATIONAL_FACE_DWELL_SHORTEST_S 0.3
#define FIXATIONAL_FACE_DWELL_LONGEST_S 0.8

/* The fixational layer of one generator: the offset of the line of sight
 * from the point planned, as a small movement (from -> to over a
 * duration from move_start, along the saccade profile) and the drift after
 * it; the point it pulls back to (anchor), the face point held and where
 * the saccade landed; the next microsaccade and face shift. */
struct fixational {
	bool on;                    /* the calibrated model */
	double distance_m;          /* the partner's */
	struct gaze_random random;
	double from_x, from_y, to_x, to_y, move_start, move_duration, move_skew;
	double drift_x, drift_y;    /* deg/s after the movement */
	double anchor_x, anchor_y;
	int face_point;             /* -1: none */
	double land_x, land_y;      /* the face point landed on */
	double next_micro, next_face; /* HUGE_VAL: none */
};

/* Sets up the layer (on: the calibrated model) from seed's own stream. */
void fixational_init(struct fixational *f, uint64_t seed, bool on,
		     double distance_m);

/* The offset at t, degrees (0 when off). */
void fixational_offset(const struct fixational *f, double t, double *x,
		       double *y);

/* Where a saccade to mutual from (from_x, from_y) lands off the mutual
 * point when face is true (the eyes scan the face): a face point drawn,
 * never the one the eye is on; else (0, 0). */
void fixational_land(struct fixational *f, bool face, double from_x,
		     double from_y, double *x, double *y);

/* A saccade lands at arrival: the offset starts at 0 there, and the next
 * microsaccade and face shift (when it landed on a face point) are drawn. */
void fixational_restart(struct fixational *f, double arrival);

/* The eye holds its point from t without a saccade (an action starts):
 * microsaccades go on or start; face true scans the face from there,
 * false stops it. */
void fixational_hold(struct fixational *f, double t, bool face);

/* The point the eye holds, as an offset from where its saccade landed:
 * the face point it moved to since (0, 0: the landing point). */
void fixational_held(const struct fixational *f, double *x, double *y);

/* When the next fixational event is due (HUGE_VAL: none). */
double fixational_next(const struct fixational *f);

/* Plays the fixational event due at t: a microsaccade or a face shift. */
void fixational_event(struct fixational *f, double t);

/* ---- blinks.c ---- */

/* A blink's amplitude (how far it closes the lids): BLINKS_COMPLETE_SHARE
 * of blinks close 0.85-1.0, the rest 0.6-0.85; a shift's blink follows
 * the logistic of midpoint BLINKS_EVOKED_MIDPOINT_DEG and scale
 * BLINKS_EVOKED_SCALE_DEG up to 33 degrees, 0.97 beyond; a spontaneous
 * blink due at most BLINKS_GATHER_S before a saccade waits for its onset
 * (olhar's figures; docs/generate.md, "Blinks"). */
#define BLINKS_COMPLETE_SHARE 0.9
#define BLINKS_COMPLETE_LOWEST 0.85
#define BLINKS_PARTIAL_LOWEST 0.6
#define BLINKS_EVOKED_MIDPOINT_DEG 24.0
#define BLINKS_EVOKED_SCALE_DEG 6.0
#define BLINKS_GATHER_S 0.3

/* How closed a calibrated blink of `amplitude` leaves the lids `since`
 * seconds after it started: a smooth step to amplitude over
 * CALIBRATED_BLINK_CLOSE_S, then (1 - u)^3 back to 0. */
double blinks_shape(double since, double amplitude);

/* Draws a blink's amplitude from random. */
double blinks_amplitude(struct gaze_random *random);

/* The chance that a gaze shift of shift_deg brings a blink. */
double blinks_evoked_probability(double shift_deg);

/* True when a spontaneous blink due at `due` waits for the saccade that
 * starts at next_saccade. */
bool blinks_gathered(double due, double next_saccade);

/* ---- face.c ---- */

/*
 * The values of every FAP olhar writes that come from the expression (the
 * "base" of the face: brows, lids, pupils, head, smile), indexed by FAP
 * number, plus how much the mouth talks (0 or 1, blended in between).
 * Eye FAPs, coupling, blinks and the jaw are added per frame.
 */
struct face_values {
	double fap[69];
	double talking;
};

/* The smallest and largest value a FAP may take under a face profile. */
struct fap_range {
	double low, high;
};

/* Fills values with an expression's base FAPs under face (NULL expression:
 * the neutral face). */
void face_values_of(const struct gdl_face *face,
		    const struct gdl_expression *expression,
		    struct face_values *values);

/* values = from + (to - from) * weight, channel by channel. */
void face_values_blend(const struct face_values *from,
		       const struct face_values *to, double weight,
		       struct face_values *values);

/* The range of FAP number under face. */
struct fap_range face_fap_range(const struct gdl_face *face, int number);

/* The lid coupling of a gaze position (Eqs. 4.7 and 4.8): the intensity
 * added to the upper lids' closing and to the lower lids' raise. */
void face_lid_coupling(double x_deg, double y_deg, double *upper_closing,
		       double *lower_raise);

/* How closed a blink that started `since` seconds ago leaves the lids:
 * 0, 1/3, 2/3, 1, 1, 2/3, 1/3, 0 at 40 ms steps, linear in between. */
double face_blink_shape(double since);

/* How long one blink lasts, in seconds (8 frames at 25 fps). */
#define FACE_BLINK_LENGTH_S 0.32

/* The base interval between blinks of a blink rate, in seconds. */
double face_blink_interval(enum gdl_blink blink);

/* The blend between two actions' faces, in seconds (6 frames at 25 fps). */
#define FACE_BLEND_S 0.24

/* ---- lids.c ---- */

/* The eyeball's radius and the iris' diameter, mm (the IRISD unit is
 * 1/1024 of the iris' diameter), and the upper lid's gains on the
 * cornea's vertical motion, down and up (docs/generate.md, "Lids"). */
#define LIDS_EYE_RADIUS_MM 12.0
#define LIDS_IRIS_DIAMETER_MM 11.7
#define LIDS_IRISD_PER_DIAMETER 1024.0
#define LIDS_GAIN_DOWN 1.0
#define LIDS_GAIN_UP 0.8

/* How far the cornea moves up, IRISD, for an eye pitched up by
 * eye_pitch_up_deg: 12 mm * sin(pitch) in 11.7 mm iris diameters. */
double lids_cornea_irisd(double eye_pitch_up_deg);

/* The upper lid's part that follows the eye, FAP 19's units and sense
 * (> 0 lowers it): the cornea's motion times the gain of its way. */
double lids_upper_follow(double eye_pitch_up_deg);

/* The upper lid's value held so that it does not pass the lower one:
 * upper + max(lower, 0) <= 1024 IRISD. */
double lids_apart(double upper, double lower);

/* FAP 19 and 21, the left upper and lower lids (20 and 22 the right). */
#define LIDS_UPPER_FAP 19
#define LIDS_LOWER_FAP 21

/* Sets the lid FAPs 19-22 of value for the calibrated model: the
 * expression's (the upper lid lowered by at most LID_COVER_LIMIT of the
 * closing), plus the eye's following (the upper by lids_upper_follow, the
 * lower by calibrated_lid_follow), closed by the blink's share `closed`,
 * the upper held off the lower, each within its range; fills
 * expression_lids with the expression's part alone. */
void lids_compose(const struct gdl_face *face, const struct fap_range ranges[69],
		  const struct face_values *base, double eye_pitch_up_deg,
		  double closed, double value[69], double expression_lids[4]);

/* ---- writers.c: numbers formatted by hand ---- */

/* Writes value in decimal at p (at most 20 characters); returns the end. */

/* The largest magnitude (exclusive) generator_round_small takes: every
 * FAP value, and every number the engines' writers scale to millionths,
 * is far within it. */
#define GENERATOR_ROUND_SMALL_LIMIT 1073741824.0 /* 2^30 */

/*
 * lround(value) for |value| < GENERATOR_ROUND_SMALL_LIMIT: there the cast
 * truncates exactly, value - whole is exact (Sterbenz) and whole +- 1
 * fits an int, so the comparisons with 0.5 decide as lround does. Without
 * branches: the fraction of a FAP value is not predictable. Inline, since
 * every FAP of every frame and every number of an ARKit row comes here.
 */
static inline double generator_round_small(double value)
{
	double whole = (double)(int)value;
	double rest = value - whole;
	double up = rest >= 0.5 ? 1.0 : 0.0, down = rest <= -0.5 ? 1.0 : 0.0;
	return whole + up - down;
}
char *format_integer(char *p, long long value);

/* Writes value with `decimals` (0..6) digits after the point, rounded
 * half away from zero, never "-0.000" (at most 24 characters); returns
 * the end. */
char *format_fixed(char *p, double value, int decimals);

/* ---- engines.c: what the face shows, as shares of the profile ---- */

/*
 * The face channels engines take, each a share in [0, 1] of the face
 * profile's value for it, by side ([0] the character's left, [1] its
 * right): the brows raised at their inner and outer ends (the medial
 * part raises both) and lowered (any part), the expression's upper lid
 * lowered (as a share of the full closure) and raised, its lower lid
 * raised, the mouth's corners in a smile; and the jaw's opening.
 */
struct face_shares {
	double brow_inner_up[2], brow_outer_up[2], brow_down[2];
	double lid_closure[2], lid_raise[2], lower_lid_raise[2];
	double smile[2];
	double jaw;
};
void face_shares_of(const struct generator_frame *frame,
		    const struct gdl_face *face, struct face_shares *shares);

#endif
