/*
 * generate: the gaze generator (docs/design.md §8, docs/generate.md).
 *
 * Lee, Badler & Badler's statistical saccade model ("Eyes Alive", 2002, as
 * the thesis gives it in §4.1.3), bent by the behaviours of docs/gdl.md §2,
 * with head-eye and lid-eye coupling, blinks, transitions between actions
 * and the MPEG-4 face mapping of a face profile; played by one of two
 * models (enum generator_model): the calibrated one, which follows
 * published human measurements where the thesis leaves something out, or
 * the thesis' own, reproduced byte for byte. It is a library: create a
 * generator with a face profile and a seed, push actions (resolved
 * expressions or behaviour tuples), pull one frame at a time. Memory does
 * not grow with the length of the animation; saccades are reported through
 * a callback as they happen.
 *
 * Time is kept in seconds. Storyboard lengths count frames at 25 fps (the
 * thesis' rate, GENERATOR_STORYBOARD_FPS), whatever the output rate, so a
 * run at 50 fps shows the same animation sampled twice as often. Random
 * draws belong to events (saccades, blinks, syllables), each kind with its
 * own seeded stream, never to frames.
 *
 * generate/ knows nothing of databases: whoever runs a storyboard resolves
 * its affective-state names to expressions (struct generator_resolver).
 */
#ifndef OLHAR_GENERATE_H
#define OLHAR_GENERATE_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "base/base.h"
#include "gdl/gdl.h"

/* ---- random numbers: xoshiro256** seeded through splitmix64 ---- */

/* One stream of pseudo-random numbers. */
struct gaze_random {
	uint64_t state[4];
};

/* Seeds a stream from a seed and a stream number (different streams of
 * one seed are independent). */
void gaze_random_seed(struct gaze_random *random, uint64_t seed,
		      uint64_t stream);
/* The next 64 random bits. */
uint64_t gaze_random_next(struct gaze_random *random);
/* A uniform double in [0, 1), 53 bits. */
double gaze_random_uniform(struct gaze_random *random);
/* A standard normal draw (Box-Muller, two uniforms per draw). */
double gaze_random_normal(struct gaze_random *random);

/* ---- Lee's saccade model (docs/generate.md) ---- */

/* Whether a fixation is on the interlocutor (the primary position) or away
 * from it. */
enum gaze_target { GAZE_TARGET_MUTUAL, GAZE_TARGET_AWAY };

/* The published figures the model is built from and checked against. */
#define LEE_MAGNITUDE_CAP_TALKING GDL_SACCADE_MAGNITUDE_MAX /* 27.5 degrees */
#define LEE_MAGNITUDE_CAP_LISTENING 22.5 /* degrees */
#define LEE_MUTUAL_TALKING 0.41          /* p(next target is mutual) */
#define LEE_MUTUAL_LISTENING 0.75
#define LEE_DURATION_BASE_MS 25.0        /* D = 25 ms + 2.4 ms/deg * A */
#define LEE_DURATION_SLOPE_MS 2.4
#define LEE_MINIMUM_INTERVAL_S 0.05      /* no fixation is shorter */

/*
 * Lee's direction table (Table 4.3 with down-right 7.79 %), normalised to
 * sum 1, in enum gdl_direction order: left, up-left, up, up-right, right,
 * down-right, down, down-left.
 */
extern const double lee_direction_table[GDL_DIRECTION_COUNT];

/* The direction's angle in degrees, counter-clockwise from the character's
 * right: right 0, up-right 45, up 90, ..., down-right 315. */
double lee_direction_angle(enum gdl_direction direction);

/* The magnitude cap of a mode (27.5 talking, 22.5 listening). */
double lee_magnitude_cap(enum gdl_mode mode);

/* The probability that the next target is mutual in a mode. */
double lee_mutual_probability(enum gdl_mode mode);

/* Draws a saccade magnitude in degrees: P uniform in (0, 15],
 * A = -6.9 ln(P / 15.7), clamped to the mode's cap. */
double lee_magnitude(struct gaze_random *random, enum gdl_mode mode);

/* The magnitude's cumulative distribution P(A <= a) in a mode, with the
 * cap's atom (1 at and above the cap). */
double lee_magnitude_cdf(double magnitude, enum gdl_mode mode);

/* Draws a direction by weights (8 values >= 0, not all 0; need not sum
 * to 1), in enum gdl_direction order. */
enum gdl_direction lee_direction(struct gaze_random *random,
				 const double weights[GDL_DIRECTION_COUNT]);

/* Duration in ms of a saccade of rotation delta_deg: 25 + 2.4 * delta. */
double lee_duration_ms(double delta_deg);

/* The bell-shaped position profile: the fraction of the rotation done at
 * fraction t in [0, 1] of the duration,
 * s = [erf(sqrt(pi)(x-3)/2) + erf(3 sqrt(pi)/2)] / (2 erf(3 sqrt(pi)/2)),
 * x = 6t. 0 at t <= 0, 1 at t >= 1. */
double lee_profile(double t);

/* Draws a fixation interval in seconds for a mode and target: the talking
 * polynomials by rejection, the listening Normals; a draw under 50 ms is
 * redrawn. */
double lee_interval(struct gaze_random *random, enum gdl_mode mode,
		    enum gaze_target target);

/* The analytic mean in seconds of lee_interval's distribution (truncated
 * at 50 ms), as docs/generate.md gives it: 3.358, 0.426, 7.917, 0.460. */
double lee_interval_published_mean(enum gdl_mode mode,
				   enum gaze_target target);

/* ---- the models ---- */

/*
 * Which gaze model a generator plays (docs/generate.md):
 * GENERATOR_MODEL_CALIBRATED (the default, 0) keeps Lee's and the thesis'
 * distributions and follows published human measurements where they
 * leave something out: mutual gaze as a share of time, Lee's reported
 * talking intervals, eye-head coordination, lid-eye coupling, random and
 * gaze-evoked blinks, a human saccade velocity profile.
 * GENERATOR_MODEL_THESIS is the thesis' engine as olhar first built it,
 * reproduced byte for byte.
 */
enum generator_model { GENERATOR_MODEL_CALIBRATED, GENERATOR_MODEL_THESIS };
#define GENERATOR_MODEL_COUNT 2

/* The model's name ("calibrated", "thesis"). */
const char *generator_model_name(enum generator_model model);

/* The model named name; false when there is none by that name. */
bool generator_model_from_name(const char *name, enum generator_model *model);

/* The largest magnitude lookTo and the cognitive looks accept under a
 * model, degrees: 27.5 (thesis), 60 (calibrated: the head takes what the
 * eyes cannot). */
double generator_model_look_limit(enum generator_model model);

/* ---- the calibrated model's published figures (docs/generate.md) ---- */

/* Lee et al. 2002's talking intervals, frames at 30 fps (mean, s.d.). */
#define CALIBRATED_TALKING_MUTUAL_MEAN 93.9
#define CALIBRATED_TALKING_MUTUAL_DEVIATION 94.9
#define CALIBRATED_TALKING_AWAY_MEAN 27.8
#define CALIBRATED_TALKING_AWAY_DEVIATION 24.0
/* The thesis' listening Normals (§4.1.3), frames at 30 fps. */
#define CALIBRATED_LISTENING_MUTUAL_MEAN 237.5
#define CALIBRATED_LISTENING_MUTUAL_DEVIATION 47.1
#define CALIBRATED_LISTENING_AWAY_MEAN 13.0
#define CALIBRATED_LISTENING_AWAY_DEVIATION 7.1
/* Argyle & Cook's shares of time at mutual gaze. */
#define CALIBRATED_MUTUAL_SHARE_TALKING 0.41
#define CALIBRATED_MUTUAL_SHARE_LISTENING 0.75
/* No fixation is shorter (s): the shortest human intersaccadic time. */
#define CALIBRATED_MINIMUM_INTERVAL_S 0.1
/* Blinks a minute in conversation and at rest (Bentivoglio et al. 1997)
 * and the inter-blink interval's coefficient of variation (Garcia et al.
 * 2011: 5.2 +- 3.1 s). */
#define CALIBRATED_BLINKS_TALKING 26.0
#define CALIBRATED_BLINKS_LISTENING 17.0
#define CALIBRATED_BLINK_INTERVAL_CV (3.1 / 5.2)
/* Gaze-evoked blinks: 97 % of gaze shifts larger than 33 degrees
 * (Evinger et al. 1994). */
#define CALIBRATED_EVOKED_BLINK_THRESHOLD 33.0
#define CALIBRATED_EVOKED_BLINK_SHARE 0.97
/* A decision for a target this close to the point fixated (degrees) is
 * no saccade: the fixation goes on (olhar's own). */
#define CALIBRATED_SAME_POINT_DEG 0.1
/* The eye's range in the head, degrees (Freedman & Sparks 1997). */
#define CALIBRATED_EYE_RANGE 35.0

/* The mean (s) and standard deviation (s) of the calibrated model's
 * fixation interval in a mode and target: Lee's and the thesis' figures
 * converted from frames at 30 fps. */
void calibrated_interval_published(enum gdl_mode mode, enum gaze_target target,
				   double *mean_s, double *deviation_s);

/* The mutual-gaze probabilities of one decision, after a look away and
 * after a look at mutual, that give a long-run share `share` of time at
 * mutual in a mode, from the mode's mean intervals and the mean flight of
 * a saccade. A look at mutual ends by looking away (after_mutual 0)
 * unless the share is beyond what alternating gives (then after_away
 * is 1). */
void calibrated_mutual_probabilities(double share, enum gdl_mode mode,
				     double *after_away, double *after_mutual);

/* The peak velocity (deg/s) of a calibrated saccade of rotation
 * delta_deg over Lee's duration. */
double calibrated_peak_velocity(double delta_deg);

/* ---- the face ---- */

/* The FAPs olhar writes, ascending; the FAP file's mask has exactly these
 * set (never 1 or 2). */
#define GENERATOR_FAP_COUNT 24
extern const int generator_fap_numbers[GENERATOR_FAP_COUNT];
/* The index of FAP number in generator_fap_numbers, or -1 when a frame
 * does not hold it. */
int generator_fap_index(int number);

/* The degrees -> FAP angle units conversion of the eyes and head: one AU
 * is 1e-5 rad; the result is rounded half away from zero. */
long generator_degrees_to_au(double degrees);

/* The FAP value of a frame's value: exactly lround(value) (the nearest
 * integer, halves away from zero), without the library call where value
 * is within +-2^31. */
long generator_round(double value);
/* Exactly round(value) (halves away from zero, the sign of zero kept),
 * without the library call where value is within +-2^30. */
double generator_round_half_away(double value);

/* ---- the generator ---- */

/* Storyboard lengths count frames at this rate. */
#define GENERATOR_STORYBOARD_FPS 25
/* The longest action: 24 hours at 25 fps, the GDL's own bound. */
#define GENERATOR_MAX_ACTION_FRAMES GDL_ACTION_FRAMES_MAX
/* Output rates accepted. */
#define GENERATOR_MIN_FPS 1
#define GENERATOR_MAX_FPS 1000
/* --target-distance: how far the eyes' fixation point is, metres
 * (default 1 m; the nearest comfortable vergence to far away). */
#define GENERATOR_DEFAULT_TARGET_DISTANCE_M 1.0
#define GENERATOR_MIN_TARGET_DISTANCE_M 0.2
#define GENERATOR_MAX_TARGET_DISTANCE_M 100.0
/* The longest --blink-jitter, in seconds. */
#define GENERATOR_MAX_BLINK_JITTER 10.0

/*
 * One saccade, reported as the generator starts it. Strings belong to the
 * generator and are valid during the callback only. Positions are in
 * degrees, x > 0 the character's right, y > 0 up: the eye's in the thesis
 * model, the line of sight's (eye and head together) in the calibrated
 * one. A calibrated decision for the point already fixated is no saccade
 * and is not reported.
 */
struct generator_event {
	long long frame;            /* output frame the saccade starts in */
	double time_s;              /* when it starts */
	const char *action;         /* the action's name */
	const char *behaviour;      /* the behaviour moving the eyes */
	enum gaze_target target;
	enum gdl_direction direction; /* away targets only */
	double magnitude_deg;       /* the target's offset from primary */
	double from_x_deg, from_y_deg, to_x_deg, to_y_deg; /* where it
	                               starts and lands */
	double aim_x_deg, aim_y_deg; /* where it was aimed (the calibrated
	                               model lands short of it; the thesis
	                               model's is to) */
	bool corrective;            /* a corrective saccade to the aim of the
	                               one before it (calibrated model) */
	bool lengthened;            /* longer than the law: the eye waits for
	                               the head (calibrated model) */
	double duration_ms;         /* by the law, on the actual rotation */
	double fixation_s;          /* the interval that follows */
	double head_pitch_deg, head_yaw_deg; /* the head's part of the shift:
	                               where its coupling heads, degrees in
	                               the FAP senses (0, 0: the eyes alone) */
};

typedef void (*generator_event_callback)(const struct generator_event *event,
					 void *data);

/* How a generator samples and reports. Zero-initialise, then set. */
/* A blink, reported as it starts: its time and whether a gaze shift
 * evoked it (calibrated model only; thesis blinks are never evoked). */
typedef void (*generator_blink_callback)(double time_s, bool evoked,
					 void *data);

struct generator_options {
	int fps;                    /* output rate; 0 means 25 */
	double blink_jitter;        /* seconds, each blink interval +-; >= 0 */
	generator_event_callback on_event; /* may be NULL */
	void *event_data;
	generator_blink_callback on_blink; /* may be NULL; gets event_data */
	enum generator_model model; /* 0: calibrated */
	double target_distance_m;   /* the partner's distance; 0 means 1.0 */
};

/*
 * One action to play. A state's action gives its expression (the face and,
 * in expression->behaviour, the eye behaviour); a behaviour's action gives
 * the behaviour and expression NULL (a neutral face). Lengths count frames
 * at 25 fps. Everything is copied by generator_push.
 */
struct generator_action {
	const char *name;                       /* as the storyboard wrote it */
	const struct gdl_expression *expression; /* NULL: neutral face */
	struct gdl_behaviour behaviour;         /* ignored with an expression */
	long frames;
};

/* One output frame. The strings belong to the generator and stay valid
 * until the next call on it. */
struct generator_frame {
	long long index;            /* 0, 1, 2, ... */
	double time_s;              /* index / fps */
	const char *action;
	const char *behaviour;
	double gaze_x_deg, gaze_y_deg; /* x > 0 right, y > 0 up; multiples
	                                  of 1e-6 degree */
	double vergence_deg;        /* each eye's turn towards the nose: the
	                               left eye looks at gaze_x_deg + this,
	                               the right at gaze_x_deg - this (0 in
	                               the thesis model) */
	double head_pitch_deg, head_yaw_deg, head_roll_deg; /* FAP senses:
	                               pitch > 0 down, yaw > 0 left, roll > 0
	                               right */
	double blink;               /* 0 open .. 1 closed */
	enum gaze_target target;    /* of the fixation or saccade under way */
	double look_x_deg, look_y_deg; /* the line of sight, head and eyes
	                               together, in the gaze's signs */
	int faps[GENERATOR_FAP_COUNT]; /* by generator_fap_numbers */
	/* What the expression alone asks of the lids and the head, before
	 * the lids follow the eye, a blink closes them and the head follows
	 * the gaze: FAPs 19, 20, 21, 22 (upper left, upper right, lower
	 * left, lower right; their units and senses, unrounded) and the head
	 * in degrees (FAP senses). Engines that move lids and head with the
	 * gaze themselves (ARKit rigs, BML realizers) take these. */
	double expression_lids[4];
	double expression_head_pitch_deg, expression_head_yaw_deg,
		expression_head_roll_deg;
};

struct generator;

/*
 * Creates a generator with a face profile (copied; NULL: the default) and
 * a seed. options may be NULL (25 fps, no jitter, no callback). Returns
 * OLHAR_OK, or OLHAR_INVALID naming a bad option. Free with
 * generator_free.
 */
int generator_create(const struct gdl_face *face, uint64_t seed,
		     const struct generator_options *options,
		     struct generator **generator, struct olhar_error *err);

/*
 * Appends an action to the animation (it plays after those pushed before).
 * Fails with OLHAR_INVALID naming the action and the value when its length
 * is not in 1..GENERATOR_MAX_ACTION_FRAMES or a behaviour parameter is out
 * of its range. Actions may be pushed while frames are being pulled.
 */
int generator_push(struct generator *generator,
		   const struct generator_action *action,
		   struct olhar_error *err);

/* The output frame count of everything pushed so far:
 * round(frames * fps / 25). */
long long generator_frame_count(const struct generator *generator);

/*
 * Computes the next frame into *frame and returns true; returns false when
 * every pushed frame has been pulled (reporting, the first time, the
 * saccades that start after the last frame but before the end).
 */
bool generator_next_frame(struct generator *generator,
			  struct generator_frame *frame);

void generator_free(struct generator *generator);

/* The face profile the generator plays (its own copy, valid until
 * generator_free). */
const struct gdl_face *generator_face(const struct generator *generator);

/*
 * Resolves a storyboard's affective-state names: fills *expression (the
 * caller of resolve owns it afterwards; it holds no pointers) or fails with
 * OLHAR_INVALID (unknown name, with a suggestion) or OLHAR_IO.
 */
struct generator_resolver {
	int (*resolve)(void *data, const char *name, bool explicit_state,
		       struct gdl_expression *expression,
		       struct olhar_error *err);
	void *data;
};

/* Pushes every action of a storyboard, resolving its states through
 * resolver. Fails on an empty storyboard or the first action that does
 * not resolve or push (the message names the action by number). */
int generator_push_storyboard(struct generator *generator,
			      const struct gdl_storyboard *storyboard,
			      const struct generator_resolver *resolver,
			      struct olhar_error *err);

/* The storyboard's length in frames at 25 fps; fails (OLHAR_INVALID) when
 * it exceeds limit frames. */
int generator_storyboard_frames(const struct gdl_storyboard *storyboard,
				long long limit, long long *frames,
				struct olhar_error *err);

/* ---- writers (docs/generate.md); each returns OLHAR_IO when the stream
 * failed, naming `path` ---- */

/*
 * FAP 2.1: the header "2.1 NAME FPS NFRAMES" (NAME with whitespace made
 * '_', "olhar" when empty, at most FAP_NAME_MAX bytes), then per frame the
 * 68-flag mask line and the frame number with the value of each masked
 * FAP, LF line ends.
 */
/* Xface reads NAME into a char[255]: 254 bytes and the terminating NUL. */
#define FAP_NAME_MAX 254
/* The bytes of name the header keeps: all of it up to FAP_NAME_MAX, else
 * the most that end on a whole UTF-8 character. */
size_t fap_header_name_length(const char *name);
/* Greta plays every FAP file at this rate, whatever its header says. */
#define FAP_GRETA_FPS 25
void fap_write_header(FILE *stream, const char *name, int fps,
		      long long frame_count);
/*
 * A FAP file being written to a stream: fap_writer_create formats the
 * header and each fap_writer_frame a frame straight into the writer's own
 * 64 KiB buffer, which goes to the stream whenever it fills and at
 * fap_writer_flush (stdio passes most of each 64 KiB to the system
 * without copying it, in two writes instead of sixteen). The
 * caller owns the writer (freed by fap_writer_free, which writes nothing)
 * and the stream; errors show on the stream (generator_stream_check) once
 * flushed.
 */
struct fap_writer;
struct fap_writer *fap_writer_create(FILE *stream, const char *name, int fps,
				     long long frame_count);
void fap_writer_frame(struct fap_writer *writer,
		      const struct generator_frame *frame);
void fap_writer_flush(struct fap_writer *writer);
void fap_writer_free(struct fap_writer *writer);

/* The trace CSV: header, then one row per frame (docs/generate.md). */
void trace_write_header(FILE *stream);
void trace_write_frame(FILE *stream, const struct generator_frame *frame);

/* The events CSV: header, then one row per saccade. */
void events_write_header(FILE *stream);
void events_write_row(FILE *stream, const struct generator_event *event);

/* Checks a written stream: flushes and returns OLHAR_IO naming path when
 * a write failed. */
int generator_stream_check(FILE *stream, const char *path,
			   struct olhar_error *err);

/* ---- today's engines: rotations, ARKit blendshapes, BVH, BML
 * (docs/generate.md, "Engines") ---- */

/*
 * The head's and the eyes' rotations of one frame, in degrees, in an
 * engine-neutral convention: right-handed axes of the character's head,
 * +X its own left, +Y up, +Z forward (out of the face); each angle's sign
 * by the right-hand rule: yaw about +Y (> 0 turns towards the character's
 * left), pitch about +X (> 0 tips down), roll about +Z (> 0 tilts the top
 * towards the character's right). A joint's rotation is
 * R = Ry(yaw) Rx(pitch) Rz(roll), yaw outermost (the eye's are Fick
 * angles: the horizontal turn, then the vertical). These are the FAP
 * senses; ARKit's face anchor has these axes, BVH (Y up, Z forward) too.
 * The eyes are relative to the head; they look the same way but for the
 * frame's vergence (each turns towards the nose by vergence_deg) and
 * never roll.
 */
struct generator_rotations {
	double head_yaw_deg, head_pitch_deg, head_roll_deg;
	double eye_yaw_deg[2], eye_pitch_deg[2]; /* [0] left eye, [1] right */
};

/* The frame's rotations: the head as FAPs 48-50, the eyes as the gaze
 * (left eye yaw = -(gaze_x_deg + vergence_deg), right eye yaw =
 * -(gaze_x_deg - vergence_deg), pitch = -gaze_y_deg). */
void generator_frame_rotations(const struct generator_frame *frame,
			       struct generator_rotations *rotations);

/*
 * Apple's ARKit blendshapes (ARFaceAnchor.BlendShapeLocation), in the
 * column order Unreal's Live Link Face app writes them. Left and Right
 * are the face's own, as olhar's are (eyeBlinkLeft: the character's left
 * eye).
 */
enum arkit_blendshape {
	ARKIT_EYE_BLINK_LEFT, ARKIT_EYE_LOOK_DOWN_LEFT, ARKIT_EYE_LOOK_IN_LEFT,
	ARKIT_EYE_LOOK_OUT_LEFT, ARKIT_EYE_LOOK_UP_LEFT, ARKIT_EYE_SQUINT_LEFT,
	ARKIT_EYE_WIDE_LEFT, ARKIT_EYE_BLINK_RIGHT, ARKIT_EYE_LOOK_DOWN_RIGHT,
	ARKIT_EYE_LOOK_IN_RIGHT, ARKIT_EYE_LOOK_OUT_RIGHT, ARKIT_EYE_LOOK_UP_RIGHT,
	ARKIT_EYE_SQUINT_RIGHT, ARKIT_EYE_WIDE_RIGHT, ARKIT_JAW_FORWARD,
	ARKIT_JAW_RIGHT, ARKIT_JAW_LEFT, ARKIT_JAW_OPEN, ARKIT_MOUTH_CLOSE,
	ARKIT_MOUTH_FUNNEL, ARKIT_MOUTH_PUCKER, ARKIT_MOUTH_RIGHT, ARKIT_MOUTH_LEFT,
	ARKIT_MOUTH_SMILE_LEFT, ARKIT_MOUTH_SMILE_RIGHT, ARKIT_MOUTH_FROWN_LEFT,
	ARKIT_MOUTH_FROWN_RIGHT, ARKIT_MOUTH_DIMPLE_LEFT, ARKIT_MOUTH_DIMPLE_RIGHT,
	ARKIT_MOUTH_STRETCH_LEFT, ARKIT_MOUTH_STRETCH_RIGHT,
	ARKIT_MOUTH_ROLL_LOWER, ARKIT_MOUTH_ROLL_UPPER, ARKIT_MOUTH_SHRUG_LOWER,
	ARKIT_MOUTH_SHRUG_UPPER, ARKIT_MOUTH_PRESS_LEFT, ARKIT_MOUTH_PRESS_RIGHT,
	ARKIT_MOUTH_LOWER_DOWN_LEFT, ARKIT_MOUTH_LOWER_DOWN_RIGHT,
	ARKIT_MOUTH_UPPER_UP_LEFT, ARKIT_MOUTH_UPPER_UP_RIGHT, ARKIT_BROW_DOWN_LEFT,
	ARKIT_BROW_DOWN_RIGHT, ARKIT_BROW_INNER_UP, ARKIT_BROW_OUTER_UP_LEFT,
	ARKIT_BROW_OUTER_UP_RIGHT, ARKIT_CHEEK_PUFF, ARKIT_CHEEK_SQUINT_LEFT,
	ARKIT_CHEEK_SQUINT_RIGHT, ARKIT_NOSE_SNEER_LEFT, ARKIT_NOSE_SNEER_RIGHT,
	ARKIT_TONGUE_OUT,
	ARKIT_BLENDSHAPE_COUNT
};

/* Apple's identifiers ("eyeBlinkLeft", ...) by enum arkit_blendshape. */
extern const char *const arkit_blendshape_names[ARKIT_BLENDSHAPE_COUNT];

/* Where an eye coefficient reaches 1 (degrees of the eye in the head),
 * as Live Link Face recordings relate the coefficients to the eye's
 * rotation (docs/generate.md, "ARKit blendshapes"): eyeLookUp at 25 and
 * eyeLookDown at 35 of pitch; eyeLookIn at 26.5 and eyeLookOut at 41 of
 * yaw, the middles of the 24-29 and 38-44 the takes show. Beyond, the
 * coefficient stays 1. */
#define ARKIT_EYE_UP_FULL_DEG 25.0
#define ARKIT_EYE_DOWN_FULL_DEG 35.0
#define ARKIT_EYE_IN_FULL_DEG 26.5
#define ARKIT_EYE_OUT_FULL_DEG 41.0
/* jawOpen reaches 1 at this FAP 3 value: one mouth-nose separation. */
#define ARKIT_JAW_FULL 1024.0

/*
 * The 52 coefficients, each in [0, 1], of a frame played under face (the
 * generator's profile: generator_face; NULL: the default profile): the
 * eyes' look from the gaze, eyeBlink, eyeWide and eyeSquint from the
 * expression's lids and the blink, the brows, jawOpen from the talking
 * jaw, mouthSmile from a smile; every other coefficient 0.
 * docs/generate.md gives each mapping.
 */
void arkit_from_frame(const struct generator_frame *frame,
		      const struct gdl_face *face,
		      double coefficients[ARKIT_BLENDSHAPE_COUNT]);

/* The Live Link Face CSV (LF line ends): the header "Timecode,
 * BlendShapeCount," the 52 names with a capital first letter, then
 * HeadYaw, HeadPitch, HeadRoll, LeftEyeYaw ... RightEyeRoll; one row per
 * frame: its timecode HH:MM:SS:FF.000 at fps, 61, the coefficients and
 * the nine rotations in radians (generator_rotations' senses), six
 * decimals. fps 0 means 25, as in generator_options. */
void arkit_write_header(FILE *stream);
void arkit_write_frame(FILE *stream, const struct generator_frame *frame,
		       const struct gdl_face *face, int fps);
/*
 * The same file written through a writer's own 64 KiB buffer, as the FAP
 * writer does: arkit_writer_create writes the header, each
 * arkit_writer_frame formats a row straight into the buffer, which goes
 * to the stream whenever it fills and at arkit_writer_flush. The caller
 * owns the writer (freed by arkit_writer_free, which writes nothing), the
 * stream and the face (which must outlive the writer).
 */
struct arkit_writer;
struct arkit_writer *arkit_writer_create(FILE *stream,
					 const struct gdl_face *face, int fps);
void arkit_writer_frame(struct arkit_writer *writer,
			const struct generator_frame *frame);
void arkit_writer_flush(struct arkit_writer *writer);
void arkit_writer_free(struct arkit_writer *writer);

/* The BVH skeleton's proportions, centimetres: the eyes 6.3 cm apart, 9 cm
 * above and 8.5 cm in front of the Head joint; each eye's end site 1.2 cm
 * ahead (the eyeball's radius). */
#define BVH_EYE_SEPARATION_CM 6.3
#define BVH_EYE_HEIGHT_CM 9.0
#define BVH_EYE_DEPTH_CM 8.5
#define BVH_EYE_RADIUS_CM 1.2

/* BVH: the hierarchy Head (root, position and rotation channels),
 * LeftEye, RightEye, rotations in degrees in the order Yrotation
 * Xrotation Zrotation (generator_rotations' senses; Y up, Z forward, X the
 * character's left), then "Frames: N" and "Frame Time: 1/fps" (fps 0
 * means 25); one line of twelve values per frame. */
void bvh_write_header(FILE *stream, int fps, long long frame_count);
void bvh_write_frame(FILE *stream, const struct generator_frame *frame);

/*
 * BML 1.0: one <bml> block of the whole animation, written as it plays.
 * Feed it every saccade (bml_write_event), every blink (bml_write_blink),
 * every frame (bml_write_frame), then bml_write_end with the animation's
 * length; its memory does not grow with the animation. name is the
 * block's id (made safe for XML); face the generator's profile (NULL: the
 * default); model says the shape of its blinks; extensions adds
 * olhar's own elements (urn:olhar:bml), else only BML 1.0 core and
 * core-extension elements are written. Free with bml_writer_free.
 * docs/generate.md gives every element.
 */
struct bml_writer;
struct bml_writer *bml_writer_create(FILE *stream, const char *name,
				     const struct gdl_face *face,
				     enum generator_model model, bool extensions);
void bml_write_event(struct bml_writer *writer,
		     const struct generator_event *event);
void bml_write_blink(struct bml_writer *writer, double time_s, bool evoked);
void bml_write_frame(struct bml_writer *writer,
		     const struct generator_frame *frame);
void bml_write_end(struct bml_writer *writer, double end_s);
void bml_writer_free(struct bml_writer *writer);

/*
 * What an animation shows (docs/generate.md, "Measuring an animation"):
 * expression (NULL: a neutral face playing behaviour) played in model
 * for the seeds 1..seeds, seconds each, at 25 fps. Shares are of all the
 * frames, except direction_share, which divides the frames looking away
 * (more than 1 degree from the primary position, by the 45-degree sector
 * of the line of sight) among the eight directions. Angles are in
 * degrees in the frame's senses (look y > 0 up; head pitch > 0 down, yaw
 * > 0 left); the upper lid is FAP 19's mean value. Returns OLHAR_OK, or
 * the generator's OLHAR_INVALID for a behaviour out of its range.
 */
struct generator_measure {
	long long frames;
	double seconds;
	double mutual_share;
	double away_share;                       /* away, off the centre */
	double direction_share[GDL_DIRECTION_COUNT];
	double down_share, up_share;             /* line of sight beyond 3 degrees */
	double mean_look_y_deg;
	double mean_head_pitch_deg, mean_head_yaw_deg;
	long long blinks, saccades;
	double blinks_per_minute, saccades_per_minute;
	double mean_saccade_deg;                 /* from where to where */
	double mean_upper_lid;
};
int generator_measure(const struct gdl_expression *expression,
		      const struct gdl_behaviour *behaviour,
		      enum generator_model model, int seeds, double seconds,
		      struct generator_measure *measure, struct olhar_error *err);

/* The direction (45-degree sector) a line of sight (x > 0 right, y > 0
 * up) points in. */
enum gdl_direction measure_direction_of(double x_deg, double y_deg);

/* The files generate writes an animation to. */
enum generator_format {
	GENERATOR_FORMAT_FAP,
	GENERATOR_FORMAT_ARKIT,
	GENERATOR_FORMAT_BVH,
	GENERATOR_FORMAT_BML,
};
#define GENERATOR_FORMAT_COUNT 4

/* The format's name ("fap", "arkit", "bvh", "bml"), its file extension
 * (".fap", ".csv", ".bvh", ".bml") and what it is, for messages. */
const char *generator_format_name(enum generator_format format);
const char *generator_format_extension(enum generator_format format);
const char *generator_format_title(enum generator_format format);

/* The format named name; false when there is none by that name. */
bool generator_format_from_name(const char *name,
				enum generator_format *format);

/* The format a file name's extension calls for, compared without case;
 * false for an extension that is none of the formats'. A name without an
 * extension, and "-", are FAP (as generate wrote before the others). */
bool generator_format_from_path(const char *path,
				enum generator_format *format);

/* ---- model check: the engine's statistics against the published ones ---- */

/* The calibrated model's kinematic probes: peak velocities of the
 * line of sight at these amplitudes (degrees), horizontal then vertical,
 * against Hopf et al. 2018's means and s.d. (deg/s). */
#define MODEL_CHECK_VELOCITY_PROBES 6
extern const double model_check_probe_amplitude[MODEL_CHECK_VELOCITY_PROBES];
extern const double model_check_probe_mean[MODEL_CHECK_VELOCITY_PROBES];
extern const double model_check_probe_deviation[MODEL_CHECK_VELOCITY_PROBES];

/* What model check gathers from the generator's own saccades, frames and
 * blinks. */
/* The calibrated model's living eyes, from LIVING_CHECK_HOURS of each
 * mode (generate/living_check.c). */
#define LIVING_CHECK_HOURS 4.0
/* The frames' rate the fixational movements are read at, and the bins
 * of their sizes (0.01 degree each, up to 2 degrees). */
#define LIVING_CHECK_FPS 250
#define LIVING_SIZE_BINS 200
/* The turn-taking runs: seeds, and pairs of 8 s turns each. */
#define LIVING_TURN_SEEDS 20
#define LIVING_TURN_PAIRS 10
struct living_sample {
	long long frames[2], saccades[2];
	long long nowhere[2];      /* saccades under CALIBRATED_SAME_POINT_DEG */
	double vergence_worst;     /* the yaws' difference at mutual farthest
	                              from 2 atan(31.5 mm / 1 m), degrees */
	long long lid_overlaps;    /* lid sides with FAP 19 + max(FAP 21, 0)
	                              over 1024 */
	double lid_gain[2];        /* the upper lid on the cornea: down, up */
	/* the fixational movements, read from the frames at
	 * LIVING_CHECK_FPS: per mode (talking, listening, static) */
	long long micro[3];        /* microsaccades (moves under 1.5 deg) */
	long long micro_horizontal[3];
	long long micro_sizes[3][LIVING_SIZE_BINS]; /* by 0.01 deg */
	double micro_closest[3];   /* the shortest onset-to-onset, s */
	double fixating_s[3];      /* time outside Lee's saccades */
	double still_s[3];         /* time in still periods over 1 s */
	double played_s[3];
	long long face_shifts;     /* moves of 1.5 deg or more at mutual */
	double face_smallest, face_largest; /* their sizes, deg */
	long long face_shifts_in;  /* of them, 2-5 deg */
	long long face_dwells;     /* face fixations ended by a face shift */
	double face_dwell_sum;
	long long face_dwells_in;  /* of them, 0.3-0.8 s */
	/* blinks, from the same runs' frames and callbacks */
	long long blinks;          /* whole blinks read from the frames */
	double closing_sum, opening_sum; /* s */
	double half_open_sum;      /* peak to half open, share of opening */
	long long blinks_complete; /* peaks of 0.85-1.0 */
	long long talking_blinks, talking_near; /* near: within 100 ms of a
	                              saccade onset */
	long long talking_onsets;
	double evoked_share[2];    /* blinks with 10- and 20-degree shifts */
	/* turns: alternating talking and listening actions of 8 s over
	 * LIVING_TURN_SEEDS seeds; how many talking turns end and start,
	 * and listening turns start, mostly on the face (start: averted) */
	long long turns[2];        /* [mode] */
	long long talking_end_face, talking_start_away, listening_start_face;
};

/* Landing and the head in gaze shifts (generate/shift_check.c): from the
 * saccades of model_check's runs, per mode, and from probes of looks of
 * 20-60 degrees from rest and of static actions. */
#define SHIFT_CHECK_PROBES 3        /* lookTo 20, 40, 60 degrees right */
#define SHIFT_CHECK_WIDE_LOOKS 40   /* lookTo 60 in eight directions */
struct shift_sample {
	/* primaries of 10 degrees or more: their gains */
	long long gains;
	double gain_sum, gain_square_sum;
	/* primaries over 15 degrees, and those a corrective saccade
	 * follows 100-200 ms after landing */
	long long wide, corrected;
	/* the last primary: its landing time, size, the head's targets */
	double last_landing, last_size;
	bool have_last;
	double last_head_pitch[2], last_head_yaw[2];
	bool have_head[2];
	/* every saccade (corrective ones too), and those under 5 degrees */
	long long realised[2], realised_small[2];
	/* shifts of 30-40 degrees: the head's share of each */
	long long shares[2];
	double share_sum[2];
	/* the probes, from rest: the head's peak velocity over its
	 * amplitude, and its duration (above 10 % of the peak), lookTo
	 * 20, 40, 60 */
	double head_speed_ratio[SHIFT_CHECK_PROBES];
	double head_duration[SHIFT_CHECK_PROBES];
	/* lookTo 60 in eight directions: the primary's miss as a share of
	 * 60 (mean), the line of sight's largest miss at the law's
	 * duration + 250 ms, the largest eye-in-head once the head settles */
	double wide_primary_miss, wide_late_miss, wide_eye_settled;
	/* static actions of an hour: the head's s.d., [mode][yaw, pitch,
	 * roll], degrees */
	double ambient_sd[2][3];
};

struct model_check_sample {
	enum generator_model model;
	long long directions[GDL_DIRECTION_COUNT]; /* away targets, both modes */
	long long targets[2][2];   /* [mode][gaze_target] */
	double interval_sum[2][2]; /* fixation_s sums, [mode][target] */
	double interval_square_sum[2][2];
	double shortest_interval;  /* seconds */
	double *magnitudes[2];     /* away magnitudes per mode (owned) */
	long long magnitude_count[2];
	double duration_error_ms;  /* the largest |D - law(actual rotation)| */
	/* the calibrated model's */
	long long frames[2], mutual_frames[2]; /* sampled frames per mode */
	double played_s[2];        /* seconds played per mode */
	long long blinks[2];
	double blink_interval_sum[2], blink_interval_square_sum[2];
	long long blink_intervals[2];
	long long large_shifts, accompanied_shifts; /* shifts > 33 degrees,
	                                and those with a blink under way */
	double peak_velocity[MODEL_CHECK_VELOCITY_PROBES]; /* deg/s */
	double landing_error;      /* degrees, lookTo 35 at its arrival */
	double drift;              /* degrees, off target after landing */
	double eye_range;          /* the largest eye-in-head rotation */
	struct living_sample living; /* the living eyes' */
	struct shift_sample shifts; /* landing and the head */
	/* looks as seen: at mutual from landing to leaving, however many
	 * decisions it holds; fixations away; saccades across the face */
	double look_sum[2], look_square_sum[2];
	long long looks[2];
	double look_landed[2];     /* -1: not at mutual */
	long long short_away[2];   /* fixations away under 150 ms */
	long long crossings[2];    /* saccades over the face, not stopping */
};

/* One line of the report. */
struct model_check_row {
	char statistic[64];
	double observed;
	char published[32];        /* the figure or the bound compared with */
	char test[32];
	bool ok;
};

#define MODEL_CHECK_MAX_ROWS 96
struct model_check_report {
	size_t count;
	struct model_check_row rows[MODEL_CHECK_MAX_ROWS];
	bool ok;                   /* every row ok */
	long long saccades[2];     /* per mode */
};

/*
 * Draws `samples` saccades in each mode from generators of `model`
 * playing {"default", mode} with seed, gathers them into *sample (free
 * with model_check_sample_free). The calibrated model also samples the
 * frames (the time at mutual), the blinks, and plays the kinematic
 * probes: lookTo at the velocity amplitudes, lookTo 35 right and up for
 * the landing, 40-degree looks left and right for gaze-evoked blinks.
 * Fails (OLHAR_INVALID) when samples is out of 100..10,000,000.
 */
int model_check_draw(long long samples, uint64_t seed,
		     enum generator_model model,
		     struct model_check_sample *sample,
		     struct olhar_error *err);
void model_check_sample_free(struct model_check_sample *sample);

/* Compares a sample with its model's figures. Both models: the
 * direction table (chi-square, 1 %), the magnitudes per mode
 * (Kolmogorov-Smirnov against lee_magnitude_cdf, 1 %), the duration law
 * (to 1e-6 ms). Thesis: the mutual share of decisions per mode (z, 1 %),
 * the interval means (within 2 %) and the 50 ms minimum. Calibrated: the
 * time at mutual (+-0.03), the interval means (5 %) and s.d. (10 %), the
 * 100 ms minimum, the blink rates (10 %) and interval CV (>= 0.4, within
 * 0.1 of 0.596), the share of shifts over 33 degrees with a blink (z,
 * 1 %), the peak velocities (within the published s.d.), the landing
 * error (0.5 degree), the drift (1 degree) and the eye's range (35
 * degrees). Sorts the magnitudes in place. */
void model_check_evaluate(struct model_check_sample *sample,
			  struct model_check_report *report);

/* Statistics the check (and the tests) use. */
double chi_square_statistic(const long long observed[], const double p[],
			    int count);
/* The chi-square critical value at 1 % for 1..10 degrees of freedom. */
double chi_square_critical_1(int degrees);
/* The Kolmogorov-Smirnov statistic of sorted values against cdf. */
double ks_statistic(const double *sorted, long long count,
		    double (*cdf)(double value, void *data), void *data);
/* The KS critical value at 1 % for count values (1.628 / sqrt(n)). */
double ks_critical_1(long long count);

#endif
