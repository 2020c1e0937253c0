/*
 * generate/bml.c: the animation as one BML 1.0 block a realizer can play
 * (docs/generate.md, "BML 1.0"). Each saccade is a <gazeShift> at the
 * interlocutor with the target's offset; each blink a <faceFacs> (BML's
 * core extensions) of action unit 45; each change of the brows, lids and
 * smile a <faceFacs> with its amount; each change of the expression's
 * head pose a <headDirectionShift> back to the interlocutor, or, with
 * olhar's extensions, an <olhar:headShift> carrying the pose in degrees.
 * Only BML 1.0 core and core-extension elements are written unless the
 * extensions are asked for. Elements are written as soon as their times are known,
 * so memory does not grow with the animation: a saccade's at once, a face
 * element's when the next change of its channel ends it.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/internal.h"

#define BML_NAMESPACE "http://www.bml-initiative.org/bml/bml-1.0"
#define BML_EXTENSIONS_NAMESPACE \
	"http://www.bml-initiative.org/bml/coreextensions-1.0"
#define BML_OLHAR_NAMESPACE "urn:olhar:bml"
/* The gaze target: whom the character talks to. */
#define BML_TARGET "interlocutor"
/* Amounts and angles are written, and compared for a change, to this. */
#define BML_STEP 1e-3
/* The longest block id kept from the animation's name. */
#define BML_ID_LIMIT 64

/* The face channels, each a FACS action unit. */
enum bml_channel {
	CHANNEL_INNER_BROW_RAISER, /* AU 1 */
	CHANNEL_OUTER_BROW_RAISER, /* AU 2 */
	CHANNEL_BROW_LOWERER,      /* AU 4 */
	CHANNEL_UPPER_LID_RAISER,  /* AU 5 */
	CHANNEL_LID_TIGHTENER,     /* AU 7 */
	CHANNEL_LIP_CORNER_PULLER, /* AU 12 */
	CHANNEL_EYES_CLOSED,       /* AU 43 */
	CHANNEL_COUNT
};
static const int channel_units[CHANNEL_COUNT] = { 1, 2, 4, 5, 7, 12, 43 };

/* The blink's action unit. */
#define BML_BLINK_UNIT 45

/* What a channel shows: amounts by side, from start, at full from
 * attack_peak, leaving from relax once a change began. */
struct face_element {
	bool present;
	double amount[2];
	double start, attack_peak, relax;
};

/* A channel's values on the previous frame and the change under way. */
struct channel_state {
	double last[3];
	double raw[3];  /* the amounts last stepped into `last` (NaN: none) */
	bool moving;
	double move_start;
	struct face_element held;
};

struct bml_writer {
	FILE *stream;
	struct gdl_face face;        /* a copy, without its name */
	enum generator_model model;
	bool extensions;             /* write olhar's own elements */
	long gazes, blinks, faces, heads;
	double head_pitch, head_yaw; /* the last shift's head part */
	bool evoked_pending;         /* a blink a gaze shift brings */
	double evoked_time;
	bool started;
	double previous_time;        /* of the previous frame */
	struct channel_state channels[CHANNEL_COUNT];
	struct channel_state head;   /* the expression's pitch, yaw, roll */
};

/* ---- small pieces ---- */

/* value rounded to the step written. */
static double stepped(double value)
{
	double rounded = generator_round_half_away(value / BML_STEP) * BML_STEP;
	return rounded == 0.0 ? 0.0 : rounded;
}

/* value with three decimals, into text (at least 32 bytes). */
static const char *number(char *text, double value)
{
	*format_fixed(text, value, 3) = '\0';
	return text;
}

/* BML's name of an olhar direction. */
static const char *bml_direction(enum gdl_direction direction)
{
	switch (direction) {
	case GDL_DIRECTION_LEFT: return "LEFT";
	case GDL_DIRECTION_UP_LEFT: return "UPLEFT";
	case GDL_DIRECTION_UP: return "UP";
	case GDL_DIRECTION_UP_RIGHT: return "UPRIGHT";
	case GDL_DIRECTION_RIGHT: return "RIGHT";
	case GDL_DIRECTION_DOWN_RIGHT: return "DOWNRIGHT";
	case GDL_DIRECTION_DOWN: return "DOWN";
	case GDL_DIRECTION_DOWN_LEFT: return "DOWNLEFT";
	default: break;
	}
	return "RIGHT";
}

/* Writes the block's id: the name with everything but letters, digits,
 * '_', '-' and '.' made '_', starting with a letter or '_'. */
static void write_block_id(FILE *stream, const char *name)
{
	if (name == NULL || name[0] == '\0')
		name = "olhar";
	unsigned char first = (unsigned char)name[0];
	if (!((first >= 'A' && first <= 'Z') || (first >= 'a' && first <= 'z') ||
	      first == '_'))
		fputs("bml_", stream);
	for (int i = 0; name[i] && i < BML_ID_LIMIT; i++) {
		unsigned char c = (unsigned char)name[i];
		bool safe = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
			    (c >= '0' && c <= '9') || c == '_' || c == '-' ||
			    c == '.';
		fputc(safe ? c : '_', stream);
	}
}

struct bml_writer *bml_writer_create(FILE *stream, const char *name,
				     const struct gdl_face *face,
				     enum generator_model model, bool extensions)
{
	struct bml_writer *writer = xcalloc(1, sizeof *writer);
	writer->stream = stream;
	if (face) {
		writer->face = *face;
	} else {
		gdl_face_default(&writer->face);
		free(writer->face.name);
	}
	writer->face.name = NULL;
	writer->model = model;
	writer->extensions = extensions;
	for (int channel = 0; channel < CHANNEL_COUNT; channel++)
		for (int i = 0; i < 3; i++)
			writer->channels[channel].raw[i] = NAN;
	for (int i = 0; i < 3; i++)
		writer->head.raw[i] = NAN;
	fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
	      "<bml xmlns=\"" BML_NAMESPACE "\" xmlns:bmlext=\""
	      BML_EXTENSIONS_NAMESPACE "\"",
	      stream);
	if (extensions)
		fputs(" xmlns:olhar=\"" BML_OLHAR_NAMESPACE "\"", stream);
	fputs(" id=\"", stream);
	write_block_id(stream, name);
	fputs("\">\n"
	      "  <!-- Written by olhar. The target \"" BML_TARGET "\" is whom "
	      "the character\n"
	      "       talks to; offsetDirection and side are the character's "
	      "own.\n",
	      stream);
	if (extensions)
		fputs("       olhar:headShift holds the expression's head pose in "
		      "degrees:\n"
		      "       pitch > 0 down, yaw > 0 left, roll > 0 right. -->\n",
		      stream);
	else
		fputs("       headDirectionShift marks each change of the "
		      "expression's\n"
		      "       head pose; olhar's extensions carry its angles. -->\n",
		      stream);
	return writer;
}

void bml_writer_free(struct bml_writer *writer)
{
	free(writer);
}

/* ---- blinks ---- */

/* A blink's attack peak, relax and end after its start, seconds. */
static void blink_shape(enum generator_model model, double *attack_peak,
			double *relax, double *end)
{
	if (model == GENERATOR_MODEL_CALIBRATED) {
		*attack_peak = CALIBRATED_BLINK_CLOSE_S;
		*relax = CALIBRATED_BLINK_CLOSE_S;
		*end = CALIBRATED_BLINK_LENGTH_S;
		return;
	}
	/* The thesis' 8 steps: closed from the third to the fourth, open
	 * at the seventh. */
	double step = FACE_BLINK_LENGTH_S / 8.0;
	*attack_peak = 3.0 * step;
	*relax = 4.0 * step;
	*end = 7.0 * step;
}

/* Writes one blink starting at time_s, or at the start of gaze shift
 * `gaze` (> 0) when it brought the blink. */
static void write_blink(struct bml_writer *writer, double time_s, long gaze)
{
	double offsets[3];
	blink_shape(writer->model, &offsets[0], &offsets[1], &offsets[2]);
	static const char *const names[4] = { "start", "attackPeak", "relax",
					      "end" };
	fprintf(writer->stream, "  <bmlext:faceFacs id=\"b%ld\" au=\"%d\" side=\"BOTH\" "
		"amount=\"1\"",
		++writer->blinks, BML_BLINK_UNIT);
	char text[32];
	for (int i = 0; i < 4; i++) {
		double offset = i == 0 ? 0.0 : offsets[i - 1];
		if (gaze > 0 && i == 0)
			fprintf(writer->stream, " %s=\"g%ld:start\"", names[i], gaze);
		else if (gaze > 0)
			fprintf(writer->stream, " %s=\"g%ld:start+%s\"", names[i], gaze,
				number(text, offset));
		else
			fprintf(writer->stream, " %s=\"%s\"", names[i],
				number(text, time_s + offset));
	}
	fputs("/>\n", writer->stream);
}

void bml_write_blink(struct bml_writer *writer, double time_s, bool evoked)
{
	if (writer->evoked_pending)
		write_blink(writer, writer->evoked_time, 0);
	writer->evoked_pending = false;
	if (evoked) {
		/* Its gaze shift is reported next: the blink will start with
		 * it. */
		writer->evoked_pending = true;
		writer->evoked_time = time_s;
		return;
	}
	write_blink(writer, time_s, 0);
}

/* ---- saccades ---- */

void bml_write_event(struct bml_writer *writer,
		     const struct generator_event *event)
{
	/* A realiser lands its own gaze shifts: the shift to the target
	 * says it all. */
	if (event->corrective)
		return;
	long id = ++writer->gazes;
	/* The head takes part when its part of the shift changes. */
	bool head = fabs(event->head_pitch_deg - writer->head_pitch) > BML_STEP ||
		    fabs(event->head_yaw_deg - writer->head_yaw) > BML_STEP;
	writer->head_pitch = event->head_pitch_deg;
	writer->head_yaw = event->head_yaw_deg;
	char start[32], end[32], angle[32];
	fprintf(writer->stream, "  <gazeShift id=\"g%ld\" target=\"" BML_TARGET
		"\" influence=\"%s\"",
		id, head ? "HEAD" : "EYES");
	if (event->target == GAZE_TARGET_AWAY)
		fprintf(writer->stream, " offsetAngle=\"%s\" offsetDirection=\"%s\"",
			number(angle, event->magnitude_deg),
			bml_direction(event->direction));
	fprintf(writer->stream, " start=\"%s\" end=\"%s\"/>\n",
		number(start, event->time_s),
		number(end, event->time_s + event->duration_ms / 1000.0));
	if (writer->evoked_pending &&
	    fabs(writer->evoked_time - event->time_s) < 1e-9) {
		write_blink(writer, event->time_s, id);
		writer->evoked_pending = false;
	}
}

/* ---- the face ---- */

/* Writes one faceFacs element of a channel's unit on a side. */
static void write_face_element(struct bml_writer *writer, int unit,
			       const char *side, double amount,
			       const struct face_element *element, double end)
{
	char text[4][32], value[32];
	fprintf(writer->stream,
		"  <bmlext:faceFacs id=\"f%ld\" au=\"%d\" side=\"%s\" amount=\"%s\" "
		"start=\"%s\" attackPeak=\"%s\" relax=\"%s\" end=\"%s\"/>\n",
		++writer->faces, unit, side, number(value, amount),
		number(text[0], element->start),
		number(text[1], element->attack_peak), number(text[2], element->relax),
		number(text[3], end));
}

/* Writes what a channel showed, ending at end: one element for both
 * sides when they agree, else one per side that shows something. */
static void write_face(struct bml_writer *writer, int unit,
		       const struct face_element *element, double end)
{
	if (!element->present)
		return;
	if (element->amount[0] == element->amount[1]) {
		write_face_element(writer, unit, "BOTH", element->amount[0], element,
				   end);
		return;
	}
	static const char *const sides[2] = { "LEFT", "RIGHT" };
	for (int side = 0; side < 2; side++)
		if (element->amount[side] > 0.0)
			write_face_element(writer, unit, sides[side],
					   element->amount[side], element, end);
}

/* A channel's change that ended at `settled`: what it showed before is
 * written, what it shows now is held. */
static void settle_face(struct bml_writer *writer, int channel,
			double settled)
{
	struct channel_state *state = &writer->channels[channel];
	state->moving = false;
	write_face(writer, channel_units[channel], &state->held, settled);
	state->held.present = state->last[0] > 0.0 || state->last[1] > 0.0;
	state->held.amount[0] = state->last[0];
	state->held.amount[1] = state->last[1];
	state->held.start = state->move_start;
	state->held.attack_peak = settled;
	state->held.relax = settled;
}

/* Follows one face channel to this frame: a change starts when its
 * values differ from the previous frame's and ends when they hold. */
static void follow_face(struct bml_writer *writer, int channel,
			const double amounts[2])
{
	struct channel_state *state = &writer->channels[channel];
	/* The same amounts as the last frame's (the face between blends):
	 * the same steps. */
	bool same = amounts[0] == state->raw[0] && amounts[1] == state->raw[1];
	double now[2] = { same ? state->last[0] : stepped(amounts[0]),
			  same ? state->last[1] : stepped(amounts[1]) };
	state->raw[0] = amounts[0];
	state->raw[1] = amounts[1];
	bool changed = now[0] != state->last[0] || now[1] != state->last[1];
	if (changed && !state->moving) {
		state->moving = true;
		state->move_start = writer->previous_time;
		state->held.relax = writer->previous_time;
	} else if (!changed && state->moving) {
		settle_face(writer, channel, writer->previous_time);
	}
	state->last[0] = now[0];
	state->last[1] = now[1];
}

/* Writes the expression's head pose that a change reached at `settled`:
 * BML 1.0's core has no held head angle but towards a target, so the
 * core's element re-orients the head to the interlocutor over the change;
 * olhar's extension carries the pose. */
static void settle_head(struct bml_writer *writer, double settled)
{
	struct channel_state *state = &writer->head;
	state->moving = false;
	char text[5][32];
	if (!writer->extensions) {
		fprintf(writer->stream,
			"  <headDirectionShift id=\"h%ld\" target=\"" BML_TARGET
			"\" start=\"%s\" end=\"%s\"/>\n",
			++writer->heads, number(text[0], state->move_start),
			number(text[1], settled));
		return;
	}
	fprintf(writer->stream,
		"  <olhar:headShift id=\"h%ld\" start=\"%s\" end=\"%s\" pitch=\"%s\" "
		"yaw=\"%s\" roll=\"%s\"/>\n",
		++writer->heads, number(text[0], state->move_start),
		number(text[1], settled), number(text[2], state->last[0]),
		number(text[3], state->last[1]), number(text[4], state->last[2]));
}

/* Follows the expression's head pose to this frame. */
static void follow_head(struct bml_writer *writer,
			const struct generator_frame *frame)
{
	struct channel_state *state = &writer->head;
	const double raw[3] = { frame->expression_head_pitch_deg,
				frame->expression_head_yaw_deg,
				frame->expression_head_roll_deg };
	double now[3];
	for (int i = 0; i < 3; i++)
		now[i] = raw[i] == state->raw[i] ? state->last[i] : stepped(raw[i]);
	memcpy(state->raw, raw, sizeof raw);
	bool changed = now[0] != state->last[0] || now[1] != state->last[1] ||
		       now[2] != state->last[2];
	if (changed && !state->moving) {
		state->moving = true;
		state->move_start = writer->previous_time;
	} else if (!changed && state->moving) {
		settle_head(writer, writer->previous_time);
	}
	memcpy(state->last, now, sizeof now);
}

void bml_write_frame(struct bml_writer *writer,
		     const struct generator_frame *frame)
{
	if (!writer->started) {
		/* The face before the first frame is neutral. */
		writer->started = true;
		writer->previous_time = frame->time_s;
	}
	struct face_shares shares;
	face_shares_of(frame, &writer->face, &shares);
	const double *amounts[CHANNEL_COUNT] = {
		shares.brow_inner_up,   shares.brow_outer_up, shares.brow_down,
		shares.lid_raise,       shares.lower_lid_raise, shares.smile,
		shares.lid_closure,
	};
	for (int channel = 0; channel < CHANNEL_COUNT; channel++)
		follow_face(writer, channel, amounts[channel]);
	follow_head(writer, frame);
	writer->previous_time = frame->time_s;
}

void bml_write_end(struct bml_writer *writer, double end_s)
{
	if (writer->evoked_pending)
		write_blink(writer, writer->evoked_time, 0);
	writer->evoked_pending = false;
	double last = writer->previous_time;
	for (int channel = 0; channel < CHANNEL_COUNT; channel++) {
		struct channel_state *state = &writer->channels[channel];
		if (state->moving)
			settle_face(writer, channel, last);
		/* What is shown at the end stays to the end. */
		state->held.relax = fmax(end_s, state->held.attack_peak);
		write_face(writer, channel_units[channel], &state->held,
			   state->held.relax);
		state->held.present = false;
	}
	if (writer->head.moving)
		settle_head(writer, last);
	fputs("</bml>\n", writer->stream);
}
