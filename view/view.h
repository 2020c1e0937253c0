/*
 * view: pictures of an animation (docs/design.md §9, docs/view.md).
 *
 * A view_timeline holds an animation's frames as FAP channels, with the
 * storyboard's actions when they are known. It is filled from a FAP file
 * (view_fap_parse), from a trace CSV (view_trace_parse), or frame by frame
 * (view_timeline_add_frame), or from a generator in memory
 * (view_timeline_from_generator). From it, view
 * draws an SVG plot of the gaze over time (view_plot_svg) and writes a
 * self-contained HTML page with a 2D face that plays the frames
 * (view_preview_html). view_heatmap_html draws any table of support
 * figures as an HTML heat map (the coverage report uses it).
 *
 * Units are MPEG-4's: eye and head angles in AU (1e-5 rad); yaw > 0 is the
 * character's left, pitch > 0 is down, head roll > 0 the character's right.
 * Gaze in degrees follows the trace: x > 0 the character's right, y > 0 up.
 */
#ifndef OLHAR_VIEW_H
#define OLHAR_VIEW_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "base/base.h"
#include "generate/generate.h"

/* FAPs are numbered 1..VIEW_FAP_COUNT. */
#define VIEW_FAP_COUNT 68

/* The FAPs the face and the plot read (docs/generate.md, "The face mapping and face profiles"). */
enum view_fap {
	VIEW_FAP_OPEN_JAW = 3,
	VIEW_FAP_STRETCH_LEFT_CORNER = 6,
	VIEW_FAP_STRETCH_RIGHT_CORNER = 7,
	VIEW_FAP_RAISE_LEFT_CORNER = 12,
	VIEW_FAP_RAISE_RIGHT_CORNER = 13,
	VIEW_FAP_CLOSE_LEFT_UPPER_LID = 19,
	VIEW_FAP_CLOSE_RIGHT_UPPER_LID = 20,
	VIEW_FAP_CLOSE_LEFT_LOWER_LID = 21,
	VIEW_FAP_CLOSE_RIGHT_LOWER_LID = 22,
	VIEW_FAP_YAW_LEFT_EYE = 23,
	VIEW_FAP_YAW_RIGHT_EYE = 24,
	VIEW_FAP_PITCH_LEFT_EYE = 25,
	VIEW_FAP_PITCH_RIGHT_EYE = 26,
	VIEW_FAP_DILATE_LEFT_PUPIL = 29,
	VIEW_FAP_DILATE_RIGHT_PUPIL = 30,
	VIEW_FAP_RAISE_LEFT_INNER_BROW = 31,
	VIEW_FAP_RAISE_RIGHT_INNER_BROW = 32,
	VIEW_FAP_RAISE_LEFT_MEDIAL_BROW = 33,
	VIEW_FAP_RAISE_RIGHT_MEDIAL_BROW = 34,
	VIEW_FAP_RAISE_LEFT_OUTER_BROW = 35,
	VIEW_FAP_RAISE_RIGHT_OUTER_BROW = 36,
	VIEW_FAP_HEAD_PITCH = 48,
	VIEW_FAP_HEAD_YAW = 49,
	VIEW_FAP_HEAD_ROLL = 50,
};

/* An upper lid at or beyond this value (IRISD; 1024 is shut) counts as
 * closed: a frame where both are is part of a blink. 80 % of shut: the
 * calibrated model's blinks close the lids 0.85 to 1 of the way in most
 * blinks and, at 25 fps, a frame seldom falls on a blink's deepest point
 * (docs/generate.md, "Blinks"). */
#define VIEW_LID_CLOSED 819

/* A frame-to-frame gaze speed at or above this (degrees per second) is a
 * saccade; smooth movements (perlin, the head) stay well below it. */
#define VIEW_SACCADE_SPEED 30.0

/* One run of frames played by one storyboard action. */
struct view_band {
	long first_frame;
	long frame_count;
	char *action;      /* owned; the action's name as the trace gives it */
	char *behaviour;   /* owned; the eye behaviour, "" when not known */
};

/*
 * The most frames a preview page holds: an hour at 25 fps. Its data grow
 * with the frames (about 2 MB for 45,000), and a browser decodes them all
 * at once; a longer animation is previewed a stretch at a time.
 */
#define VIEW_PREVIEW_MAX_FRAMES 90000L

/* The most actions a plot or a page shows: far beyond any storyboard
 * (a GDL file of 1 MiB holds fewer), so only a hostile trace reaches it. */
#define VIEW_MAX_BANDS 100000L

/* What plot draws of an animation, summarised frame by frame in memory
 * that does not grow with the animation (view/sketch.c); opaque. */
struct view_sketch;

/* A run of frames (first, count): where the character looks at the
 * interlocutor, from a trace's or the generator's target. */
struct view_span {
	long first_frame;
	long frame_count;
};

/* Takes one frame of a streamed timeline (view_timeline_stream): values
 * as view_timeline_add_frame gets them, what plays in it (NULL: not
 * known). Returns OLHAR_OK, or a status with err filled, which stops the
 * reader. */
struct view_timeline;
typedef int (*view_frame_sink)(void *data, const struct view_timeline *timeline,
			       const int32_t *values, const char *action,
			       const char *behaviour, struct olhar_error *err);

/*
 * An animation's frames. faps[n] (n in 1..VIEW_FAP_COUNT) holds the values
 * of FAP n for every frame, or is NULL when the animation does not give
 * that FAP (it is then 0). Bands cover the frames in order when the
 * actions are known (from a trace or the generator) and are empty for a
 * bare FAP file. Every pointer is owned; view_timeline_free frees them.
 *
 * A timeline may keep only part of what it is given: the animation's
 * frames first_frame..last_frame (view_timeline_set_window; frame 0 of the
 * timeline is the animation's first_frame), at most frame_limit of them
 * (view_timeline_set_limit), and, with a sketch (view_timeline_summarise)
 * or a sink (view_timeline_stream), none at all: each frame is summarised
 * for the plot, or handed on, and faps stay NULL.
 */
struct view_timeline {
	char *name;
	int fps;
	long frame_count;        /* frames in the timeline (kept or summarised) */
	long frame_capacity;
	int32_t *faps[VIEW_FAP_COUNT + 1];
	bool gives[VIEW_FAP_COUNT + 1];  /* the FAPs the animation gives */
	struct view_band *bands;
	size_t band_count;
	size_t band_capacity;
	bool has_targets;             /* the input said mutual or away */
	struct view_span *mutual;     /* runs of frames at mutual gaze (kept */
	size_t mutual_count;          /* frames only; a sketch marks them) */
	size_t mutual_capacity;
	long first_frame;        /* the window: the animation's frames */
	long last_frame;         /* first_frame..last_frame (-1: to its end) */
	long frames_offered;     /* frames of the animation seen so far */
	long frame_limit;        /* 0: no limit */
	bool full;               /* a frame beyond frame_limit was offered */
	bool last_kept;          /* the frame offered last is in the timeline */
	bool too_many_bands;     /* an action beyond VIEW_MAX_BANDS */
	struct view_sketch *sketch;  /* owned; NULL: the frames are kept */
	view_frame_sink sink;        /* NULL: the frames are kept */
	void *sink_data;
};

/* Starts an empty timeline called name (copied) at fps frames per second,
 * keeping every frame. */
void view_timeline_init(struct view_timeline *timeline, const char *name,
			int fps);

/* Frees everything the timeline owns and leaves it empty. */
void view_timeline_free(struct view_timeline *timeline);

/* Names the timeline (a copy), as a reader learns its name. */
void view_timeline_set_name(struct view_timeline *timeline, const char *name);

/* Keeps only the animation's frames first..last (last -1: to the end);
 * call before any frame is added. */
void view_timeline_set_window(struct view_timeline *timeline, long first,
			      long last);

/* Refuses more than limit frames in the timeline: the frame after them
 * fails (view_timeline_add_frame, full set). */
void view_timeline_set_limit(struct view_timeline *timeline, long limit);

/* Summarises the frames for the plot instead of keeping them; call before
 * any frame is added. */
void view_timeline_summarise(struct view_timeline *timeline);

/* Hands every frame of the window to sink (with data) as it is added,
 * instead of keeping it: the timeline then keeps no frame, action or
 * target, so its memory does not grow with the animation (render's
 * video). Call before any frame is added. */
void view_timeline_stream(struct view_timeline *timeline, view_frame_sink sink,
			  void *data);

/* True when every frame the window wants has been added: a reader of a
 * generator may stop there. */
bool view_timeline_window_done(const struct view_timeline *timeline);

/* Declares that the animation gives FAP fap (1..VIEW_FAP_COUNT); frames
 * added before have 0 for it. Declaring it twice changes nothing. */
void view_timeline_use_fap(struct view_timeline *timeline, int fap);

/*
 * Offers the animation's next frame. values[n] is FAP n's value (only the
 * declared FAPs are read; values has VIEW_FAP_COUNT + 1 entries, [0]
 * unused, the others 0 for FAPs not given). action and behaviour name what
 * plays in this frame (NULL when not known): a frame whose action differs
 * from the previous frame's opens a band. A frame outside the window is
 * only counted. Returns OLHAR_OK, or OLHAR_INVALID (with err, which may be
 * NULL) when the frame would pass frame_limit (full) or open a band past
 * VIEW_MAX_BANDS (too_many_bands): the reader then stops.
 */
int view_timeline_add_frame(struct view_timeline *timeline,
			    const int32_t *values, const char *action,
			    const char *behaviour, struct olhar_error *err);

/* Notes whether the frame offered last looks at the interlocutor
 * (mutual) or away; runs of mutual frames become timeline->mutual (or
 * marks in the sketch). Nothing for a frame outside the window. */
void view_timeline_note_target(struct view_timeline *timeline, bool mutual);

/* The line of sight of a frame in degrees, eyes and head together (x > 0
 * the character's right, y > 0 up): the gaze less the head's yaw and
 * pitch. */
void view_look_degrees(const struct view_timeline *timeline, long frame,
		       double *x, double *y);

/*
 * Pulls the frames of a generator (its actions already pushed) into a
 * timeline the caller initialised with the animation's name and the
 * generator's output rate, with the actions as bands, and stops once the
 * window is done. Returns OLHAR_OK, OLHAR_INVALID when the generator
 * gives no frame or the timeline refuses one (see add_frame).
 */
int view_timeline_from_generator(struct generator *generator,
				 struct view_timeline *timeline,
				 struct olhar_error *err);

/* FAP fap's value in frame (0 when the animation does not give it). */
int32_t view_fap_value(const struct view_timeline *timeline, int fap,
		       long frame);

/* The gaze of frame in degrees (the mean of both eyes): x > 0 is the
 * character's right, y > 0 up, as the trace writes them. */
void view_gaze_degrees(const struct view_timeline *timeline, long frame,
		       double *x, double *y);

/* The head of frame in degrees, with FAP signs: pitch > 0 down, yaw > 0
 * the character's left, roll > 0 the character's right. */
void view_head_degrees(const struct view_timeline *timeline, long frame,
		       double *pitch, double *yaw, double *roll);

/* True when both upper lids of frame are closed (VIEW_LID_CLOSED). */
bool view_frame_lids_closed(const struct view_timeline *timeline, long frame);

/* True when a saccade is under way between frame - 1 and frame (the gaze
 * moves at VIEW_SACCADE_SPEED or faster); false for frame 0. */
bool view_frame_in_saccade(const struct view_timeline *timeline, long frame);

/*
 * Parses the text of a FAP file (docs/generate.md, "The FAP file", strictly: header
 * `2.1 NAME FPS NFRAMES`, per frame a mask line of 68 flags and a value
 * line, the same mask on every frame, FAPs 1 and 2 never masked, frames
 * 0..N-1, integers, LF, single spaces, no blank lines, one final newline,
 * no line longer than VIEW_FAP_LINE_MAX) into a new timeline. file_name
 * is used in messages ("FILE:LINE: ..."). Returns OLHAR_OK, or
 * OLHAR_INVALID with err naming the first problem.
 */
#define VIEW_FAP_LINE_MAX 8192
int view_fap_parse(const char *file_name, const char *text, size_t length,
		   struct view_timeline *timeline, struct olhar_error *err);

/*
 * Parses a trace CSV as `olhar generate --trace` writes it (header
 * frame,time_s,action,behaviour,gaze_x_deg,gaze_y_deg,head_pitch,head_yaw,
 * head_roll,blink,fapN...; one row per frame, none longer than
 * VIEW_TRACE_ROW_MAX bytes) into a new timeline with the actions as bands.
 * The frame rate comes from the time_s column; name is the file's base
 * name without ".csv". Returns OLHAR_OK or OLHAR_INVALID with err naming
 * "FILE:LINE: column: problem".
 */
#define VIEW_TRACE_ROW_MAX (1024L * 1024L)
int view_trace_parse(const char *file_name, const char *text, size_t length,
		     struct view_timeline *timeline, struct olhar_error *err);

/* Reads the file at path ("-" is stdin) as it streams in, into a timeline
 * the caller initialised (and windowed, limited or set to summarise): a
 * trace when path ends in ".csv" (or stdin starts "frame,"), else a FAP
 * file. Memory does not grow with the file. A missing or unreadable file
 * is OLHAR_IO; an empty or malformed one OLHAR_INVALID. */
int view_read_file(const char *path, struct view_timeline *timeline,
		   struct olhar_error *err);

/*
 * Appends to svg a standalone SVG picture of the timeline: gaze x and y in
 * degrees over time with saccades and blinks marked, head pitch, yaw and
 * roll, and the actions as labelled bands, with axes and units. Long
 * animations are drawn per pixel column (the range each column covers),
 * so the picture stays readable and its size bounded. The timeline must
 * have at least one frame; it may keep its frames or summarise them.
 */
void view_plot_svg(const struct view_timeline *timeline, struct strbuf *svg);

/*
 * Appends to html one self-contained HTML page (no network, no external
 * script or font) with a 2D face that plays the timeline at its frame
 * rate, with play/pause, a frame slider, the frame, time and action shown,
 * and the keyboard (space, arrows). Only the FAPs that move are stored,
 * as base64 of little-endian Int16 arrays. The page's script API
 * (window.olharPreview) is documented in docs/view.md.
 */
void view_preview_html(const struct view_timeline *timeline,
		       struct strbuf *html);

/*
 * The preview's player on its own, for other pages that play animations
 * with the same face (a study's session pages): view_player_style appends
 * the style rules of the face and its controls (inside a <style>),
 * view_player_markup the face and its controls (with the action readout
 * or not: a blinded page must not name what plays), view_player_script the
 * script that defines window.olharPlayer(data) (inside a <script>; its API
 * is docs/view.md's), and view_player_data the data of one animation as a
 * JavaScript object literal (with_actions false leaves out its name and
 * its actions). The page must have one face and one player. words, when
 * not NULL, are the words of the controls in the page's language (the
 * preview's English otherwise); they are escaped.
 */
struct view_player_words {
	const char *face;           /* the face's accessible name */
	const char *play, *pause;   /* the button */
	const char *frame, *time;   /* the readouts (and the slider's name) */
	const char *keys;           /* the line on the keys */
};
void view_player_style(struct strbuf *html);
void view_player_markup(struct strbuf *html, bool with_action,
			const struct view_player_words *words);
void view_player_script(struct strbuf *html);
void view_player_data(const struct view_timeline *timeline, bool with_actions,
		      struct strbuf *html);

/* Appends text escaped for XML and HTML (content or a quoted attribute;
 * control characters but newlines become '?'); a JSON string literal that
 * is also safe inside a script element of an XHTML page (<, >, & and the
 * JavaScript line separators as \u escapes); count bytes as base64 (RFC
 * 4648, with padding). */
void view_append_escaped(struct strbuf *html, const char *text);
void view_append_script_string(struct strbuf *html, const char *text);
void view_append_base64(struct strbuf *html, const unsigned char *bytes,
			size_t count);

/* One cell of a heat map: a share in [0, 1] (negative: no value), the
 * text shown on hover, whether to draw its figure muted (say, a share of
 * neutral values only), how many observations it is of (written small
 * under the figure; 0: not told) and how solid its colour is, in (0, 1]
 * (the colour is blended with white by 1 − strength; 0 counts as 1), so
 * that a share of one observation does not look like one of thirteen. */
struct view_heat_cell {
	double share;
	const char *detail;
	bool muted;
	int64_t n;
	double strength;
};

/*
 * A table of shares to draw as a heat map: row_count rows (row_names),
 * column_count columns (column_names), cells row by row
 * (cells[row * column_count + column]), and a list of notes shown below
 * it (e.g. the states with no data). Nothing here is owned by view.
 */
struct view_heatmap {
	const char *title;
	const char *subtitle;
	size_t row_count;
	const char *const *row_names;
	const char *const *row_details;   /* per row, may be NULL */
	size_t column_count;
	const char *const *column_names;
	const struct view_heat_cell *cells;
	const char *notes_title;
	size_t note_count;
	const char *const *notes;
};

/* Appends to html a self-contained HTML page drawing heatmap as a table
 * coloured by share, with each cell's detail on hover. */
void view_heatmap_html(const struct view_heatmap *heatmap, struct strbuf *html);

/* Writes text to path ("-" is stdout) atomically: on any failure path is
 * left as it was. OLHAR_IO with err naming path on failure. */
int view_write_file(const char *path, const char *text, size_t length,
		    struct olhar_error *err);

#endif
