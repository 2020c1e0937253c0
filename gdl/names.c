/*
 * gdl/names.c: the names GDL uses for sides, movements, behaviours and
 * directions; the defaults of behaviours, of the neutral expression and of
 * the default face profile (docs/gdl.md §2 and §4).
 */
#include <stddef.h>
#include <string.h>

#include "gdl/internal.h"

const char *const gdl_side_names[3] = { "l", "r", "lr" };
const char *const gdl_brow_movement_names[2] = { "up", "down" };
const char *const gdl_lid_movement_names[2] = { "raised", "lowered" };
const char *const gdl_blink_names[3] = { "default", "slow", "quick" };
const char *const gdl_humidity_names[3] = { "wet", "dry", "tears" };
const char *const gdl_pupil_names[3] = { "default", "dilated", "narrowed" };
const char *const gdl_mouth_names[3] = { "none", "talking", "smile" };
const char *const gdl_mode_names[2] = { "talking", "listening" };

const char *const gdl_behaviour_names[GDL_BEHAVIOUR_KIND_COUNT] = {
	"default",         "static",          "perlin",
	"lookTo",          "visualConstruct", "visualRecall",
	"audioConstruct",  "audioRecall",     "kinesthetic",
	"internalDialogue", "concentration",  "discomfort",
	"distress",        "irony",           "slideDown",
	"turnEyes",        "observed",
};

/* Directions in the vocabulary's form (docs/design.md §5), by enum. */
static const char *const direction_names[GDL_DIRECTION_COUNT] = {
	"left", "up-left", "up", "up-right",
	"right", "down-right", "down", "down-left",
};

/* Directions as lookTo writes them (thesis Appendix B), by enum. */
static const char *const look_direction_names[GDL_DIRECTION_COUNT] = {
	"left", "lup", "up", "rup", "right", "rdown", "down", "ldown",
};

#define FACE_FIELD(field) { #field, offsetof(struct gdl_face, field) }
const struct gdl_face_field gdl_face_fields[GDL_FACE_FIELD_COUNT] = {
	FACE_FIELD(upper_lid_lowered),   FACE_FIELD(upper_lid_raised),
	FACE_FIELD(upper_lid_closed),    FACE_FIELD(lower_lid_raised),
	FACE_FIELD(lower_lid_lowered),   FACE_FIELD(pupil_dilated),
	FACE_FIELD(pupil_narrowed),      FACE_FIELD(brow_up_inner),
	FACE_FIELD(brow_up_medial),      FACE_FIELD(brow_up_outer),
	FACE_FIELD(brow_down_inner),     FACE_FIELD(brow_down_medial),
	FACE_FIELD(brow_down_outer),     FACE_FIELD(head_pitch),
	FACE_FIELD(head_yaw),            FACE_FIELD(head_roll),
	FACE_FIELD(jaw_talking),         FACE_FIELD(mouth_corners_smile),
	FACE_FIELD(mouth_stretch_smile),
};
#undef FACE_FIELD

/* Returns the behaviour's GDL name ("lookTo"); "?" for a bad kind. */
const char *gdl_behaviour_name(enum gdl_behaviour_kind kind)
{
	if ((unsigned)kind >= GDL_BEHAVIOUR_KIND_COUNT)
		return "?";
	return gdl_behaviour_names[kind];
}

/* Finds a behaviour by its exact GDL name. */
bool gdl_behaviour_from_name(const char *name, enum gdl_behaviour_kind *kind)
{
	for (int i = 0; i < GDL_BEHAVIOUR_KIND_COUNT; i++) {
		if (strcmp(name, gdl_behaviour_names[i]) == 0) {
			*kind = (enum gdl_behaviour_kind)i;
			return true;
		}
	}
	return false;
}

/* Returns the direction's vocabulary name ("up-left"). */
const char *gdl_direction_name(enum gdl_direction direction)
{
	if ((unsigned)direction >= GDL_DIRECTION_COUNT)
		return "?";
	return direction_names[direction];
}

/* Returns the direction's lookTo name ("lup"). */
const char *gdl_look_direction_name(enum gdl_direction direction)
{
	if ((unsigned)direction >= GDL_DIRECTION_COUNT)
		return "?";
	return look_direction_names[direction];
}

/* Finds a direction by its lookTo name or its vocabulary name. */
bool gdl_direction_from_name(const char *name, enum gdl_direction *direction)
{
	for (int i = 0; i < GDL_DIRECTION_COUNT; i++) {
		if (strcmp(name, look_direction_names[i]) == 0 ||
		    strcmp(name, direction_names[i]) == 0) {
			*direction = (enum gdl_direction)i;
			return true;
		}
	}
	return false;
}

/* Names a document kind for messages ("an expression"). */
const char *gdl_document_kind_name(enum gdl_document_kind kind)
{
	switch (kind) {
	case GDL_DOCUMENT_EXPRESSION:
		return "an expression";
	case GDL_DOCUMENT_STORYBOARD:
		return "a storyboard";
	case GDL_DOCUMENT_FACE:
		return "a face profile";
	case GDL_DOCUMENT_STUDY:
		return "a study";
	}
	return "a document";
}

/* Fills behaviour with kind and every optional parameter at its default
 * (docs/gdl.md §2); the parameters the kind does not use are zero. */
void gdl_behaviour_defaults(enum gdl_behaviour_kind kind,
			    struct gdl_behaviour *behaviour)
{
	memset(behaviour, 0, sizeof *behaviour);
	behaviour->kind = kind;
	switch (kind) {
	case GDL_BEHAVIOUR_DEFAULT:
		behaviour->mode = GDL_MODE_LISTENING;
		break;
	case GDL_BEHAVIOUR_PERLIN:
		behaviour->amplitude = 5.0;
		break;
	case GDL_BEHAVIOUR_VISUAL_CONSTRUCT:
	case GDL_BEHAVIOUR_VISUAL_RECALL:
	case GDL_BEHAVIOUR_AUDIO_CONSTRUCT:
	case GDL_BEHAVIOUR_AUDIO_RECALL:
	case GDL_BEHAVIOUR_KINESTHETIC:
	case GDL_BEHAVIOUR_INTERNAL_DIALOGUE:
		behaviour->magnitude = 15.0;
		break;
	case GDL_BEHAVIOUR_CONCENTRATION:
		behaviour->interval_increase = 0.5;
		break;
	case GDL_BEHAVIOUR_DISTRESS:
	case GDL_BEHAVIOUR_IRONY:
		behaviour->bias = 0.8;
		break;
	case GDL_BEHAVIOUR_OBSERVED:
		behaviour->magnitude_scale = 1.0;
		behaviour->interval_scale = 1.0;
		break;
	default:
		break;
	}
}

/* The neutral expression: every part absent, Lee's listening gaze. */
void gdl_expression_neutral(struct gdl_expression *expression)
{
	memset(expression, 0, sizeof *expression);
	expression->blink = GDL_BLINK_DEFAULT;
	expression->humidity = GDL_HUMIDITY_WET;
	expression->pupil = GDL_PUPIL_DEFAULT;
	gdl_behaviour_defaults(GDL_BEHAVIOUR_DEFAULT, &expression->behaviour);
	expression->mouth = GDL_MOUTH_NONE;
}

/* The default face profile (docs/generate.md, "The face mapping and face
 * profiles"); face->name is owned. */
void gdl_face_default(struct gdl_face *face)
{
	memset(face, 0, sizeof *face);
	face->name = xstrdup("default");
	face->upper_lid_lowered = 940;
	face->upper_lid_raised = -450;
	face->upper_lid_closed = 1024;
	face->lower_lid_raised = 650;
	face->lower_lid_lowered = -200;
	face->pupil_dilated = 256;
	face->pupil_narrowed = -256;
	face->brow_up_inner = 370;
	face->brow_up_medial = 310;
	face->brow_up_outer = 360;
	face->brow_down_inner = -195;
	face->brow_down_medial = -195;
	face->brow_down_outer = -100;
	face->head_pitch = 36000;
	face->head_yaw = 60000;
	face->head_roll = 60000;
	face->jaw_talking = 220;
	face->mouth_corners_smile = 200;
	face->mouth_stretch_smile = 150;
}
