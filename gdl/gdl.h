/*
 * gdl: the Gaze Description Language (docs/design.md §6, docs/gdl.md).
 *
 * A GDL file is a Lua chunk assigning one global: Animation (an
 * expression), Storyboard (a list of actions), Face (a face profile) or
 * Study (a perception study).
 * gdl_load runs it in a sandbox, validates every value and copies the
 * result into the plain C structs below; gdl_emit writes the canonical
 * text back. Nothing here knows about databases or animation.
 */
#ifndef OLHAR_GDL_H
#define OLHAR_GDL_H

#include <stdbool.h>
#include <stddef.h>

#include "base/base.h"

/* Sides of the face, in the character's own frame. */
enum gdl_side { GDL_SIDE_LEFT, GDL_SIDE_RIGHT, GDL_SIDE_BOTH };

/* Brow movements; lid movements. */
enum gdl_brow_movement { GDL_BROW_UP, GDL_BROW_DOWN };
enum gdl_lid_movement { GDL_LID_RAISED, GDL_LID_LOWERED };

/* One { side, movement, intensity } tuple; movement is a gdl_brow_movement
 * or a gdl_lid_movement depending on the part. intensity is in [0, 1]. */
struct gdl_move {
	enum gdl_side side;
	int movement;
	double intensity;
};

/* A part's list of moves (at most GDL_MAX_MOVES), in file order. */
#define GDL_MAX_MOVES 8
struct gdl_moves {
	size_t count;
	struct gdl_move moves[GDL_MAX_MOVES];
};

enum gdl_blink { GDL_BLINK_DEFAULT, GDL_BLINK_SLOW, GDL_BLINK_QUICK };
enum gdl_humidity { GDL_HUMIDITY_WET, GDL_HUMIDITY_DRY, GDL_HUMIDITY_TEARS };
enum gdl_pupil { GDL_PUPIL_DEFAULT, GDL_PUPIL_DILATED, GDL_PUPIL_NARROWED };
enum gdl_mouth { GDL_MOUTH_NONE, GDL_MOUTH_TALKING, GDL_MOUTH_SMILE };
enum gdl_mode { GDL_MODE_TALKING, GDL_MODE_LISTENING };

/*
 * The eight gaze directions, in the order of the observation vocabulary
 * (docs/design.md §5) and of the `observed` behaviour's `directions` list.
 * In the character's own frame: RIGHT is the character's right.
 */
enum gdl_direction {
	GDL_DIRECTION_LEFT,
	GDL_DIRECTION_UP_LEFT,
	GDL_DIRECTION_UP,
	GDL_DIRECTION_UP_RIGHT,
	GDL_DIRECTION_RIGHT,
	GDL_DIRECTION_DOWN_RIGHT,
	GDL_DIRECTION_DOWN,
	GDL_DIRECTION_DOWN_LEFT,
};
#define GDL_DIRECTION_COUNT 8

/* The behaviours of docs/gdl.md §2, by their GDL names. */
enum gdl_behaviour_kind {
	GDL_BEHAVIOUR_DEFAULT,           /* "default", mode */
	GDL_BEHAVIOUR_STATIC,            /* "static" */
	GDL_BEHAVIOUR_PERLIN,            /* "perlin" [, amplitude] */
	GDL_BEHAVIOUR_LOOK_TO,           /* "lookTo", direction, magnitude */
	GDL_BEHAVIOUR_VISUAL_CONSTRUCT,  /* the six cognitive looks, */
	GDL_BEHAVIOUR_VISUAL_RECALL,     /* each [, magnitude] */
	GDL_BEHAVIOUR_AUDIO_CONSTRUCT,
	GDL_BEHAVIOUR_AUDIO_RECALL,
	GDL_BEHAVIOUR_KINESTHETIC,
	GDL_BEHAVIOUR_INTERNAL_DIALOGUE,
	GDL_BEHAVIOUR_CONCENTRATION,     /* "concentration", r [, q] */
	GDL_BEHAVIOUR_DISCOMFORT,        /* "discomfort", f, m */
	GDL_BEHAVIOUR_DISTRESS,          /* "distress" [, b] */
	GDL_BEHAVIOUR_IRONY,             /* "irony" [, b] */
	GDL_BEHAVIOUR_SLIDE_DOWN,        /* "slideDown" */
	GDL_BEHAVIOUR_TURN_EYES,         /* "turnEyes" */
	GDL_BEHAVIOUR_OBSERVED,          /* "observed", directions = ..., ... */
};
#define GDL_BEHAVIOUR_KIND_COUNT 17

/* The longest action of a storyboard, in frames at 25 fps: 24 hours
 * (olhar's own bound). gdl_load refuses a longer one, and the generator
 * holds actions built in C to it (GENERATOR_MAX_ACTION_FRAMES). */
#define GDL_ACTION_FRAMES_MAX 2160000L

/*
 * The bounds of the behaviours' numeric parameters, written once: gdl_load
 * refuses a file's value outside them, and generator_push (generate/) holds
 * a behaviour built in C to the same bounds (docs/gdl.md §2).
 */
#define GDL_SACCADE_MAGNITUDE_MAX 27.5 /* degrees: Lee et al. 2002's largest
                                          talking saccade, the thesis' cap
                                          of perlin and of its looks */
#define GDL_LOOK_MAGNITUDE_MAX 60.0    /* degrees: a look under the
                                          calibrated model, the head taking
                                          what the eyes cannot */
#define GDL_CONCENTRATION_INCREASE_MAX 10.0 /* concentration q */
#define GDL_OBSERVED_SCALE_MAX 10.0    /* observed magnitude and interval */

/*
 * A behaviour tuple without its time. Only the fields of its kind are
 * meaningful; the loader fills the documented defaults for optional ones.
 */
struct gdl_behaviour {
	enum gdl_behaviour_kind kind;
	enum gdl_mode mode;               /* default */
	enum gdl_direction direction;     /* lookTo */
	double magnitude;                 /* lookTo, cognitive looks: degrees
	                                     in [0, GDL_LOOK_MAGNITUDE_MAX]
	                                     (looks: 15 default) */
	double amplitude;                 /* perlin: degrees, 5 default */
	double range;                     /* concentration r in [0, 1] */
	double interval_increase;         /* concentration q in [0, 10], 0.5
	                                     default */
	double frequency;                 /* discomfort f in [0, 1] */
	double magnitude_reduction;       /* discomfort m in [0, 1] */
	double bias;                      /* distress, irony b in [0, 1], 0.8 */
	double directions[GDL_DIRECTION_COUNT]; /* observed: weights, sum 1 */
	double magnitude_scale;           /* observed: in [0, 10] */
	double interval_scale;            /* observed: in (0, 10] */
	double mutual;                    /* observed: p in [0, 1] */
};

/*
 * An expression (Animation = {...}). The has_* flags say which optional
 * parts the file wrote, so that `gdl fmt` keeps an omitted part omitted;
 * an absent part has the neutral value.
 */
struct gdl_expression {
	bool has_eyebrows, has_eyelids, has_eyeballs, has_head, has_mouth;
	struct gdl_moves brows_inner, brows_medial, brows_outer;
	struct gdl_moves lids_upper, lids_lower;
	bool has_blink;
	enum gdl_blink blink;
	bool has_humidity, has_pupil, has_behaviour;
	enum gdl_humidity humidity;
	enum gdl_pupil pupil;
	struct gdl_behaviour behaviour;   /* default listening when absent */
	double head_pitch, head_yaw, head_roll; /* [-1, 1]; pitch > 0 down,
	                                           yaw > 0 left, roll > 0 right */
	enum gdl_mouth mouth;
};

/* One storyboard action: an affective state's expression, or a behaviour
 * played on a neutral face, for `frames` frames (> 0). */
enum gdl_action_kind { GDL_ACTION_STATE, GDL_ACTION_BEHAVIOUR };
struct gdl_action {
	enum gdl_action_kind kind;
	char *state;                      /* GDL_ACTION_STATE: the name as
	                                     written; owned by the storyboard */
	bool explicit_state;              /* written { state = "...", n } */
	struct gdl_behaviour behaviour;   /* GDL_ACTION_BEHAVIOUR */
	long frames;
};

/* Storyboard = { action, ... }: at least one action. */
struct gdl_storyboard {
	size_t count;
	struct gdl_action *actions;       /* owned; gdl_document_free frees */
};

/*
 * A face profile (Face = {...}): FAP values, in the FAP's units, of
 * intensity 1.0 for each channel (docs/generate.md, "The face mapping and face profiles", gives the default
 * profile, which gdl_face_default fills).
 */
struct gdl_face {
	char *name;                       /* owned; "default" for the default */
	double upper_lid_lowered, upper_lid_raised, upper_lid_closed;
	double lower_lid_raised, lower_lid_lowered;
	double pupil_dilated, pupil_narrowed;
	double brow_up_inner, brow_up_medial, brow_up_outer;
	double brow_down_inner, brow_down_medial, brow_down_outer;
	double head_pitch, head_yaw, head_roll;
	double jaw_talking, mouth_corners_smile, mouth_stretch_smile;
};

/*
 * A perception study (Study = {...}, docs/study.md): scenes to show,
 * conditions to compare on each, questions to ask, and the design. The
 * loader checks the values, names and cross-references (a target names a
 * condition, a scene's wording names a scene question); paths are kept as
 * written (study/ resolves them against the study file). Every string is
 * owned by the study; gdl_document_free frees them.
 */

/* The most of each part a study may have, and the limits of its values. */
#define GDL_STUDY_MAX_SCENES 64
#define GDL_STUDY_MAX_CONDITIONS 8      /* labels A to H */
#define GDL_STUDY_MAX_QUESTIONS 64
#define GDL_STUDY_MAX_PARAGRAPHS 32
#define GDL_STUDY_MAX_NAME 64           /* bytes of a name or an id */
#define GDL_STUDY_MAX_SESSIONS 1000
#define GDL_STUDY_MAX_REPETITIONS 10
#define GDL_STUDY_MAX_POINTS 11

/* What a condition does to the eyes of every action of a scene. */
enum gdl_study_gaze {
	GDL_GAZE_BEHAVIOUR,   /* as the storyboard and its expressions say */
	GDL_GAZE_DEFAULT,     /* Lee's model, in the expression's mode */
	GDL_GAZE_STATIC,      /* still at the primary position */
	GDL_GAZE_PERLIN,      /* smooth noise */
};

/* The two gaze models (generate/'s enum generator_model, by name). */
enum gdl_gaze_model { GDL_MODEL_CALIBRATED, GDL_MODEL_THESIS };

enum gdl_question_kind { GDL_QUESTION_LIKERT, GDL_QUESTION_CHOICE,
			 GDL_QUESTION_TEXT };
/* What a question is asked of: each animation of a scene, each scene (a
 * choice among its animations), or the session once, at its end. */
enum gdl_question_scope { GDL_SCOPE_ANIMATION, GDL_SCOPE_SCENE,
			  GDL_SCOPE_SESSION };
/* How the scenes are ordered within each repetition of a session. */
enum gdl_scene_order { GDL_ORDER_BALANCED, GDL_ORDER_FIXED };

/* A text shown to participants: one string or a list of paragraphs. */
struct gdl_paragraphs {
	size_t count;
	char **texts;
};

struct gdl_study_scene {
	char *name;                 /* an id: lower-case letters, digits, '-' */
	char *title;                /* shown; NULL: none */
	char *storyboard;           /* a path, as written */
	char *clip;                 /* a reference clip's path; NULL: none */
	size_t wording_count;       /* the scene's own text for scene */
	char **wording_ids;         /* questions: wording_texts[i] asks */
	char **wording_texts;       /* question wording_ids[i] here */
};

struct gdl_study_condition {
	char *name;                 /* an id; never shown to participants */
	enum gdl_study_gaze gaze;
	enum gdl_gaze_model model;  /* the study's model when not given */
	bool has_model;
	double amplitude;           /* perlin: degrees, 5 by default */
	char *expressions;          /* a folder of NAME.gdl expressions
	                               searched first; NULL: none */
};

struct gdl_study_question {
	char *id;
	enum gdl_question_kind kind;
	enum gdl_question_scope scope;
	char *text;
	int points;                 /* likert: 2..11 */
	size_t anchor_count;        /* likert: 2 (the ends) or points */
	char **anchors;
	int target;                 /* choice: the condition that is the
	                               right answer, -1: none */
	char *none;                 /* choice: the text of "none of them";
	                               NULL: a forced choice */
	bool required;
};

/*
 * The fixed texts a participant sees on a session page (docs/study.md,
 * "Languages"): each has a key a study file's `texts = { ... }` may set,
 * and a wording in every language olhar ships, `language` choosing which
 * (en, the default, or pt-BR). gdl/study_texts.c holds them.
 */
enum gdl_study_text {
	GDL_TEXT_SESSION, GDL_TEXT_NEEDS_JAVASCRIPT, GDL_TEXT_WELCOME,
	GDL_TEXT_START, GDL_TEXT_NEXT, GDL_TEXT_BACK, GDL_TEXT_SCENE,
	GDL_TEXT_CLIP, GDL_TEXT_CLIP_ALT, GDL_TEXT_WATCH, GDL_TEXT_ANIMATION,
	GDL_TEXT_SHOWING, GDL_TEXT_OPTIONAL, GDL_TEXT_MISSING_ONE,
	GDL_TEXT_MISSING_MANY, GDL_TEXT_LAST_QUESTIONS, GDL_TEXT_THANK_YOU,
	GDL_TEXT_SAVE_NOTE, GDL_TEXT_SAVE, GDL_TEXT_SAVED, GDL_TEXT_PLAY,
	GDL_TEXT_PAUSE, GDL_TEXT_FRAME, GDL_TEXT_TIME, GDL_TEXT_KEYS,
	GDL_TEXT_FACE,
	GDL_STUDY_TEXT_COUNT
};
#define GDL_STUDY_LANGUAGE_COUNT 2      /* en, pt-BR */

struct gdl_study {
	char *name;                 /* an id; NULL: not given */
	char *title;
	int language;               /* 0 en, 1 pt-BR (gdl_study_language_name) */
	bool has_language;          /* written in the file */
	char *texts[GDL_STUDY_TEXT_COUNT]; /* the file's own; NULL: the
	                               language's */
	struct gdl_paragraphs introduction, closing;
	char *gdl_dir;              /* NULL: none */
	char *face;                 /* NULL: the default face */
	int fps;                    /* 25 */
	enum gdl_gaze_model model;  /* calibrated */
	size_t scene_count;
	struct gdl_study_scene *scenes;
	size_t condition_count;
	struct gdl_study_condition *conditions;
	size_t question_count;
	struct gdl_study_question *questions;
	/* design */
	int sessions;
	int repetitions;            /* 1 */
	double seed;                /* a whole number in [0, 2^53] */
	enum gdl_scene_order order; /* balanced */
	int compare[2];             /* the paired comparison, first minus
	                               second; -1 -1 when fewer than two
	                               conditions */
};

enum gdl_document_kind {
	GDL_DOCUMENT_EXPRESSION,
	GDL_DOCUMENT_STORYBOARD,
	GDL_DOCUMENT_FACE,
	GDL_DOCUMENT_STUDY,
};

/* What a GDL file held. */
struct gdl_document {
	enum gdl_document_kind kind;
	struct gdl_expression expression;
	struct gdl_storyboard storyboard;
	struct gdl_face face;
	struct gdl_study study;
};

/* Names of the study's enums, as GDL writes them. */
const char *gdl_study_gaze_name(enum gdl_study_gaze gaze);
const char *gdl_gaze_model_name(enum gdl_gaze_model model);
const char *gdl_question_kind_name(enum gdl_question_kind kind);
const char *gdl_question_scope_name(enum gdl_question_scope scope);

/* A language's name ("en", "pt-BR"); a text's key in `texts`; the text a
 * study's pages show (its own, else its language's; placeholders such as
 * {label} left for the page to fill). All static or the study's. */
const char *gdl_study_language_name(int language);
const char *gdl_study_text_key(enum gdl_study_text text);
const char *gdl_study_text(const struct gdl_study *study, enum gdl_study_text text);

/* The sandbox's limits (docs/gdl.md §5). */
#define GDL_MEMORY_LIMIT (16u * 1024u * 1024u)
#define GDL_FILE_LIMIT (1024u * 1024u)

/*
 * Every problem found in one file, each message already prefixed with
 * "NAME:LINE:" or "NAME: KEY.PATH:". Owned by the caller after a load;
 * free with gdl_problems_free.
 */
struct gdl_problems {
	size_t count;
	char **messages;
};
void gdl_problems_free(struct gdl_problems *problems);

/*
 * Loads and validates the GDL text (length bytes; NUL bytes are an error)
 * named `name` in messages. expected limits which kinds are accepted
 * (a bit set of 1 << gdl_document_kind; 0 accepts any). On success fills
 * *document (free with gdl_document_free) and returns OLHAR_OK. On invalid
 * input returns OLHAR_INVALID with every problem in *problems and err set
 * to the first. Nothing the text does reaches outside the sandbox.
 */
int gdl_load(const char *name, const char *text, size_t length,
	     unsigned expected, struct gdl_document *document,
	     struct gdl_problems *problems, struct olhar_error *err);

/*
 * Bounds the CPU time that every GDL file loaded from now on in this
 * process takes together to seconds (each file keeps its own bound too):
 * a command that loads the files another file names, as study make loads
 * a study's storyboards, costs at most that much, however many files, or
 * however many times one heavy file, are named. A file loaded once the
 * time is spent fails like one that ran out of its own.
 */
void gdl_command_time_budget(double seconds);
/* The budget study make gives its GDL files (olhar's choice: four files'
 * own bound of 0.5 s). */
#define GDL_COMMAND_TIME_BUDGET_SECONDS 2.0

/* Reads the file at path and gdl_loads it. */
int gdl_load_file(const char *path, unsigned expected,
		  struct gdl_document *document, struct gdl_problems *problems,
		  struct olhar_error *err);

void gdl_document_free(struct gdl_document *document);

/*
 * Writes the canonical text of a document (docs/gdl.md §7 style, stable key
 * order, shortest round-tripping numbers) to buf. `comment`, when not NULL,
 * is written first as "-- " lines (the compiler's provenance).
 */
void gdl_emit(const struct gdl_document *document, const char *comment,
	      struct strbuf *buf);

/* Appends one behaviour tuple as gdl_emit writes it in an expression's
 * behavior line ({ "distress", 0.83 }, every parameter written out) to
 * buf. The compiler keeps this text with the expressions it makes. */
void gdl_emit_behaviour(const struct gdl_behaviour *behaviour,
			struct strbuf *buf);

/* The neutral expression (every part absent). */
void gdl_expression_neutral(struct gdl_expression *expression);

/* Fills the default face profile (docs/generate.md; name "default", owned). */
void gdl_face_default(struct gdl_face *face);

/* Behaviour and direction names, as GDL writes them ("lookTo", "up-left"
 * in the vocabulary's form), and the lookup of a behaviour by name:
 * returns false when name is not a behaviour. */
const char *gdl_behaviour_name(enum gdl_behaviour_kind kind);
bool gdl_behaviour_from_name(const char *name, enum gdl_behaviour_kind *kind);
const char *gdl_direction_name(enum gdl_direction direction);

/* A behaviour of kind with every optional parameter at its default. */
void gdl_behaviour_defaults(enum gdl_behaviour_kind kind,
			    struct gdl_behaviour *behaviour);

/* The lookTo form of a direction ("lup", "rdown", ...), which the emitter
 * writes; and the lookup of a direction by either form ("lup" or
 * "up-left"): returns false when name is neither. */
const char *gdl_look_direction_name(enum gdl_direction direction);
bool gdl_direction_from_name(const char *name, enum gdl_direction *direction);

/* "an expression", "a storyboard" or "a face profile", for messages. */
const char *gdl_document_kind_name(enum gdl_document_kind kind);

/*
 * The canonical text of a GDL source, as `gdl fmt` prints it: the file's
 * leading comment (its first lines, when they are "--" comments) kept,
 * then gdl_emit of the loaded document, appended to out. Fails as gdl_load
 * does, leaving out as it was.
 */
int gdl_format(const char *name, const char *text, size_t length,
	       unsigned expected, struct strbuf *out,
	       struct gdl_problems *problems, struct olhar_error *err);

/* The text of the leading "--" comment lines of a source, one line per
 * line without the "--" and one space; NULL when there is none. The caller
 * frees it. */
char *gdl_leading_comment(const char *text, size_t length);

/*
 * Writes number the canonical way into out: number_format_shortest's text
 * (base/base.h: the fewest significant digits that read back to the same
 * double, in fixed notation when its decimal exponent is in -7..15,
 * 0.00001, 3000, else with one, 1e+21); with as_float, a number that would read as an integer gets ".0" (1.0,
 * 3000.0), as GDL writes intensities, degrees and FAP values.
 */
void gdl_format_number(double number, bool as_float, char out[40]);

#endif
