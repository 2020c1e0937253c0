/*
 * gdl/emit.c: the canonical text of a GDL document (docs/gdl.md §7).
 *
 * The canonical form is the style of docs/gdl.md §1-§4 and §7: two
 * spaces of indentation, sections and keys in a fixed order, every
 * behaviour parameter written out (defaults too), brow parts always as
 * lists, a lid part with one move as a single tuple. Numbers: a whole
 * count of frames is written as an integer (3000); every other number is
 * written with the fewest significant digits that read back to the same
 * double, in fixed notation (an exponent only below 1e-7 or from 1e16 up),
 * and always as a float (1.0, 0.35, 3000.0, 0.00001). Loading the text gives
 * back exactly the document it came from, so `gdl fmt` is idempotent.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdl/internal.h"

void gdl_format_number(double value, bool as_float, char out[40])
{
	number_format_shortest(value, out);
	if (as_float && isfinite(value) && strpbrk(out, ".e") == NULL)
		strcat(out, ".0");
}

void gdl_emit_number(struct strbuf *buf, double value)
{
	char text[40];
	gdl_format_number(value, true, text);
	strbuf_append(buf, text);
}

/* UTF-8 text is kept as it is; quotes, backslashes and control
 * characters are escaped. */
void gdl_emit_string(struct strbuf *buf, const char *text)
{
	strbuf_append_char(buf, '"');
	for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
		if (*p == '"' || *p == '\\')
			strbuf_printf(buf, "\\%c", *p);
		else if (*p == '\n')
			strbuf_append(buf, "\\n");
		else if (*p == '\t')
			strbuf_append(buf, "\\t");
		else if (*p < 0x20 || *p == 0x7F)
			strbuf_printf(buf, "\\%03u", *p);
		else
			strbuf_append_char(buf, (char)*p);
	}
	strbuf_append_char(buf, '"');
}

/* Appends one { "side", "movement", intensity } tuple. */
static void emit_move(struct strbuf *buf, const struct gdl_move *move,
		      const char *const *movements)
{
	strbuf_append(buf, "{ ");
	gdl_emit_string(buf, gdl_side_names[move->side]);
	strbuf_append(buf, ", ");
	gdl_emit_string(buf, movements[move->movement]);
	strbuf_append(buf, ", ");
	gdl_emit_number(buf, move->intensity);
	strbuf_append(buf, " }");
}

/* Appends "indent key = moves,\n"; a single tuple when single_form and
 * there is one move; nothing when there is none. */
static void emit_moves(struct strbuf *buf, const char *key,
		       const struct gdl_moves *moves,
		       const char *const *movements, bool single_form)
{
	if (moves->count == 0)
		return;
	strbuf_printf(buf, "    %s = ", key);
	if (single_form && moves->count == 1) {
		emit_move(buf, &moves->moves[0], movements);
	} else {
		strbuf_append(buf, "{ ");
		for (size_t i = 0; i < moves->count; i++) {
			if (i > 0)
				strbuf_append(buf, ", ");
			emit_move(buf, &moves->moves[i], movements);
		}
		strbuf_append(buf, " }");
	}
	strbuf_append(buf, ",\n");
}

/* Appends the parameters of a behaviour after its name: ", p1, p2". */
static void emit_behaviour_parameters(struct strbuf *buf,
				      const struct gdl_behaviour *behaviour)
{
	switch (behaviour->kind) {
	case GDL_BEHAVIOUR_DEFAULT:
		strbuf_append(buf, ", ");
		gdl_emit_string(buf, gdl_mode_names[behaviour->mode]);
		break;
	case GDL_BEHAVIOUR_PERLIN:
		strbuf_append(buf, ", ");
		gdl_emit_number(buf, behaviour->amplitude);
		break;
	case GDL_BEHAVIOUR_LOOK_TO:
		strbuf_append(buf, ", ");
		gdl_emit_string(buf, gdl_look_direction_name(behaviour->direction));
		strbuf_append(buf, ", ");
		gdl_emit_number(buf, behaviour->magnitude);
		break;
	case GDL_BEHAVIOUR_VISUAL_CONSTRUCT:
	case GDL_BEHAVIOUR_VISUAL_RECALL:
	case GDL_BEHAVIOUR_AUDIO_CONSTRUCT:
	case GDL_BEHAVIOUR_AUDIO_RECALL:
	case GDL_BEHAVIOUR_KINESTHETIC:
	case GDL_BEHAVIOUR_INTERNAL_DIALOGUE:
		strbuf_append(buf, ", ");
		gdl_emit_number(buf, behaviour->magnitude);
		break;
	case GDL_BEHAVIOUR_CONCENTRATION:
		strbuf_append(buf, ", ");
		gdl_emit_number(buf, behaviour->range);
		strbuf_append(buf, ", ");
		gdl_emit_number(buf, behaviour->interval_increase);
		break;
	case GDL_BEHAVIOUR_DISCOMFORT:
		strbuf_append(buf, ", ");
		gdl_emit_number(buf, behaviour->frequency);
		strbuf_append(buf, ", ");
		gdl_emit_number(buf, behaviour->magnitude_reduction);
		break;
	case GDL_BEHAVIOUR_DISTRESS:
	case GDL_BEHAVIOUR_IRONY:
		strbuf_append(buf, ", ");
		gdl_emit_number(buf, behaviour->bias);
		break;
	case GDL_BEHAVIOUR_OBSERVED:
		strbuf_append(buf, ", directions = { ");
		for (int i = 0; i < GDL_DIRECTION_COUNT; i++) {
			if (i > 0)
				strbuf_append(buf, ", ");
			gdl_emit_number(buf, behaviour->directions[i]);
		}
		strbuf_append(buf, " }, magnitude = ");
		gdl_emit_number(buf, behaviour->magnitude_scale);
		strbuf_append(buf, ", interval = ");
		gdl_emit_number(buf, behaviour->interval_scale);
		strbuf_append(buf, ", mutual = ");
		gdl_emit_number(buf, behaviour->mutual);
		break;
	default:
		break;
	}
}

/* Appends a behaviour tuple; with_frames adds the length last (a
 * storyboard's action). */
static void emit_behaviour(struct strbuf *buf,
			   const struct gdl_behaviour *behaviour,
			   bool with_frames, long frames)
{
	strbuf_append(buf, "{ ");
	gdl_emit_string(buf, gdl_behaviour_name(behaviour->kind));
	emit_behaviour_parameters(buf, behaviour);
	if (with_frames)
		strbuf_printf(buf, ", %ld", frames);
	strbuf_append(buf, " }");
}

/* The tuple of gdl.h's gdl_emit_behaviour: an action's without its
 * frames. */
void gdl_emit_behaviour(const struct gdl_behaviour *behaviour,
			struct strbuf *buf)
{
	emit_behaviour(buf, behaviour, false, 0);
}

/* Appends the eyebrows section. */
static void emit_eyebrows(struct strbuf *buf, const struct gdl_expression *e)
{
	if (e->brows_inner.count + e->brows_medial.count + e->brows_outer.count ==
	    0) {
		strbuf_append(buf, "  eyebrows = {},\n");
		return;
	}
	strbuf_append(buf, "  eyebrows = {\n");
	emit_moves(buf, "inner", &e->brows_inner, gdl_brow_movement_names, false);
	emit_moves(buf, "medial", &e->brows_medial, gdl_brow_movement_names,
		   false);
	emit_moves(buf, "outer", &e->brows_outer, gdl_brow_movement_names, false);
	strbuf_append(buf, "  },\n");
}

/* Appends the eyelids section. */
static void emit_eyelids(struct strbuf *buf, const struct gdl_expression *e)
{
	if (e->lids_upper.count + e->lids_lower.count == 0 && !e->has_blink) {
		strbuf_append(buf, "  eyelids = {},\n");
		return;
	}
	strbuf_append(buf, "  eyelids = {\n");
	emit_moves(buf, "upper", &e->lids_upper, gdl_lid_movement_names, true);
	emit_moves(buf, "lower", &e->lids_lower, gdl_lid_movement_names, true);
	if (e->has_blink) {
		strbuf_append(buf, "    blink = ");
		gdl_emit_string(buf, gdl_blink_names[e->blink]);
		strbuf_append(buf, ",\n");
	}
	strbuf_append(buf, "  },\n");
}

/* Appends the eyeballs section. */
static void emit_eyeballs(struct strbuf *buf, const struct gdl_expression *e)
{
	if (!e->has_humidity && !e->has_pupil && !e->has_behaviour) {
		strbuf_append(buf, "  eyeballs = {},\n");
		return;
	}
	strbuf_append(buf, "  eyeballs = {\n");
	if (e->has_humidity) {
		strbuf_append(buf, "    humidity = ");
		gdl_emit_string(buf, gdl_humidity_names[e->humidity]);
		strbuf_append(buf, ",\n");
	}
	if (e->has_pupil) {
		strbuf_append(buf, "    pupil = ");
		gdl_emit_string(buf, gdl_pupil_names[e->pupil]);
		strbuf_append(buf, ",\n");
	}
	if (e->has_behaviour) {
		strbuf_append(buf, "    behavior = ");
		emit_behaviour(buf, &e->behaviour, false, 0);
		strbuf_append(buf, ",\n");
	}
	strbuf_append(buf, "  },\n");
}

/* Appends Animation = { ... }. */
static void emit_expression(struct strbuf *buf, const struct gdl_expression *e)
{
	if (!e->has_eyebrows && !e->has_eyelids && !e->has_eyeballs &&
	    !e->has_head && !e->has_mouth) {
		strbuf_append(buf, "Animation = {}\n");
		return;
	}
	strbuf_append(buf, "Animation = {\n");
	if (e->has_eyebrows)
		emit_eyebrows(buf, e);
	if (e->has_eyelids)
		emit_eyelids(buf, e);
	if (e->has_eyeballs)
		emit_eyeballs(buf, e);
	if (e->has_head) {
		strbuf_append(buf, "  head = { pitch = ");
		gdl_emit_number(buf, e->head_pitch);
		strbuf_append(buf, ", yaw = ");
		gdl_emit_number(buf, e->head_yaw);
		strbuf_append(buf, ", roll = ");
		gdl_emit_number(buf, e->head_roll);
		strbuf_append(buf, " },\n");
	}
	if (e->has_mouth) {
		strbuf_append(buf, "  mouth = ");
		gdl_emit_string(buf, gdl_mouth_names[e->mouth]);
		strbuf_append(buf, ",\n");
	}
	strbuf_append(buf, "}\n");
}

/* Appends Storyboard = { ... }, one action a line. A state whose name is
 * also a behaviour's is written { state = "name", n } so it stays a
 * state. */
static void emit_storyboard(struct strbuf *buf,
			    const struct gdl_storyboard *storyboard)
{
	strbuf_append(buf, "Storyboard = {\n");
	for (size_t i = 0; i < storyboard->count; i++) {
		const struct gdl_action *action = &storyboard->actions[i];
		strbuf_append(buf, "  ");
		if (action->kind == GDL_ACTION_BEHAVIOUR) {
			emit_behaviour(buf, &action->behaviour, true,
				       action->frames);
		} else {
			enum gdl_behaviour_kind ignored;
			const char *name = action->state ? action->state : "";
			bool explicit_form =
				action->explicit_state ||
				gdl_behaviour_from_name(name, &ignored);
			strbuf_append(buf, explicit_form ? "{ state = " : "{ ");
			gdl_emit_string(buf, name);
			strbuf_printf(buf, ", %ld }", action->frames);
		}
		strbuf_append(buf, ",\n");
	}
	strbuf_append(buf, "}\n");
}

/* Appends Face = { ... } with every field. */
static void emit_face(struct strbuf *buf, const struct gdl_face *face)
{
	strbuf_append(buf, "Face = {\n  name = ");
	gdl_emit_string(buf, face->name ? face->name : "default");
	strbuf_append(buf, ",\n");
	for (size_t i = 0; i < GDL_FACE_FIELD_COUNT; i++) {
		const double *value = (const double *)((const char *)face +
						       gdl_face_fields[i].offset);
		strbuf_printf(buf, "  %s = ", gdl_face_fields[i].name);
		gdl_emit_number(buf, *value);
		strbuf_append(buf, ",\n");
	}
	strbuf_append(buf, "}\n");
}

/* Appends the comment as "-- " lines. */
static void emit_comment(struct strbuf *buf, const char *comment)
{
	const char *line = comment;
	while (true) {
		const char *end = strchr(line, '\n');
		size_t length = end ? (size_t)(end - line) : strlen(line);
		if (length > 0) {
			strbuf_append(buf, "-- ");
			strbuf_append_bytes(buf, line, length);
			strbuf_append_char(buf, '\n');
		} else {
			strbuf_append(buf, "--\n");
		}
		if (end == NULL)
			break;
		line = end + 1;
	}
}

void gdl_emit(const struct gdl_document *document, const char *comment,
	      struct strbuf *buf)
{
	if (comment != NULL)
		emit_comment(buf, comment);
	switch (document->kind) {
	case GDL_DOCUMENT_EXPRESSION:
		emit_expression(buf, &document->expression);
		break;
	case GDL_DOCUMENT_STORYBOARD:
		emit_storyboard(buf, &document->storyboard);
		break;
	case GDL_DOCUMENT_FACE:
		emit_face(buf, &document->face);
		break;
	case GDL_DOCUMENT_STUDY:
		gdl_emit_study(buf, &document->study);
		break;
	}
}
