/*
 * generate/face.c: the face mapping of docs/generate.md. An expression's
 * intensities become FAP values under a face profile (intensity 1.0 is the
 * profile's value for that channel); the lids follow the eyes (Eqs. 4.7,
 * 4.8); blinks have the thesis' 8-frame shape. In FAPs 19-36 odd numbers
 * are the character's left.
 */
#include <math.h>
#include <string.h>

#include "generate/internal.h"

/* FAP numbers of the channels, left then right. */
enum {
	FAP_OPEN_JAW = 3,
	FAP_STRETCH_LEFT = 6,
	FAP_STRETCH_RIGHT = 7,
	FAP_CORNER_LEFT = 12,
	FAP_CORNER_RIGHT = 13,
	FAP_UPPER_LID_LEFT = 19,
	FAP_UPPER_LID_RIGHT = 20,
	FAP_LOWER_LID_LEFT = 21,
	FAP_LOWER_LID_RIGHT = 22,
	FAP_PUPIL_LEFT = 29,
	FAP_PUPIL_RIGHT = 30,
	FAP_BROW_INNER_LEFT = 31,
	FAP_BROW_MEDIAL_LEFT = 33,
	FAP_BROW_OUTER_LEFT = 35,
	FAP_HEAD_PITCH = 48,
	FAP_HEAD_YAW = 49,
	FAP_HEAD_ROLL = 50,
};

/* Adds value to the FAP pair (left, left + 1) on the move's side(s). */
static void add_on_side(struct face_values *values, int left_fap,
			enum gdl_side side, double value)
{
	if (side == GDL_SIDE_LEFT || side == GDL_SIDE_BOTH)
		values->fap[left_fap] += value;
	if (side == GDL_SIDE_RIGHT || side == GDL_SIDE_BOTH)
		values->fap[left_fap + 1] += value;
}

/* Adds one brow part's moves: up moves scale `up`, down moves `down`. */
static void add_brow_part(struct face_values *values, int left_fap,
			  const struct gdl_moves *moves, double up, double down)
{
	for (size_t i = 0; i < moves->count; i++) {
		const struct gdl_move *move = &moves->moves[i];
		double full = move->movement == GDL_BROW_UP ? up : down;
		add_on_side(values, left_fap, move->side,
			    move->intensity * full);
	}
}

/* Adds one lid's moves: raised moves scale `raised`, lowered `lowered`. */
static void add_lid(struct face_values *values, int left_fap,
		    const struct gdl_moves *moves, double raised,
		    double lowered)
{
	for (size_t i = 0; i < moves->count; i++) {
		const struct gdl_move *move = &moves->moves[i];
		double full = move->movement == GDL_LID_RAISED ? raised : lowered;
		add_on_side(values, left_fap, move->side,
			    move->intensity * full);
	}
}

void face_values_of(const struct gdl_face *face,
		    const struct gdl_expression *expression,
		    struct face_values *values)
{
	memset(values, 0, sizeof *values);
	if (expression == NULL)
		return;
	add_brow_part(values, FAP_BROW_INNER_LEFT, &expression->brows_inner,
		      face->brow_up_inner, face->brow_down_inner);
	add_brow_part(values, FAP_BROW_MEDIAL_LEFT, &expression->brows_medial,
		      face->brow_up_medial, face->brow_down_medial);
	add_brow_part(values, FAP_BROW_OUTER_LEFT, &expression->brows_outer,
		      face->brow_up_outer, face->brow_down_outer);
	add_lid(values, FAP_UPPER_LID_LEFT, &expression->lids_upper,
		face->upper_lid_raised, face->upper_lid_lowered);
	add_lid(values, FAP_LOWER_LID_LEFT, &expression->lids_lower,
		face->lower_lid_raised, face->lower_lid_lowered);
	double pupil = 0.0;
	if (expression->pupil == GDL_PUPIL_DILATED)
		pupil = face->pupil_dilated;
	else if (expression->pupil == GDL_PUPIL_NARROWED)
		pupil = face->pupil_narrowed;
	values->fap[FAP_PUPIL_LEFT] = pupil;
	values->fap[FAP_PUPIL_RIGHT] = pupil;
	values->fap[FAP_HEAD_PITCH] = expression->head_pitch * face->head_pitch;
	values->fap[FAP_HEAD_YAW] = expression->head_yaw * face->head_yaw;
	values->fap[FAP_HEAD_ROLL] = expression->head_roll * face->head_roll;
	if (expression->mouth == GDL_MOUTH_SMILE) {
		values->fap[FAP_CORNER_LEFT] = face->mouth_corners_smile;
		values->fap[FAP_CORNER_RIGHT] = face->mouth_corners_smile;
		values->fap[FAP_STRETCH_LEFT] = face->mouth_stretch_smile;
		values->fap[FAP_STRETCH_RIGHT] = face->mouth_stretch_smile;
	}
	values->talking = expression->mouth == GDL_MOUTH_TALKING ? 1.0 : 0.0;
}

void face_values_blend(const struct face_values *from,
		       const struct face_values *to, double weight,
		       struct face_values *values)
{
	for (int i = 0; i < 69; i++)
		values->fap[i] = from->fap[i] + (to->fap[i] - from->fap[i]) * weight;
	values->talking = from->talking + (to->talking - from->talking) * weight;
}

/* The range spanned by 0 and up to three profile values. */
static struct fap_range span(double a, double b, double c)
{
	struct fap_range range = { 0.0, 0.0 };
	double values[3] = { a, b, c };
	for (int i = 0; i < 3; i++) {
		if (values[i] < range.low)
			range.low = values[i];
		if (values[i] > range.high)
			range.high = values[i];
	}
	return range;
}

struct fap_range face_fap_range(const struct gdl_face *face, int number)
{
	switch (number) {
	case FAP_OPEN_JAW:
		return span(face->jaw_talking, 0.0, 0.0);
	case FAP_STRETCH_LEFT:
	case FAP_STRETCH_RIGHT:
		return span(face->mouth_stretch_smile, 0.0, 0.0);
	case FAP_CORNER_LEFT:
	case FAP_CORNER_RIGHT:
		return span(face->mouth_corners_smile, 0.0, 0.0);
	case FAP_UPPER_LID_LEFT:
	case FAP_UPPER_LID_RIGHT:
		return span(face->upper_lid_lowered, face->upper_lid_raised,
			    face->upper_lid_closed);
	case FAP_LOWER_LID_LEFT:
	case FAP_LOWER_LID_RIGHT:
		return span(face->lower_lid_raised, face->lower_lid_lowered, 0.0);
	case FAP_PUPIL_LEFT:
	case FAP_PUPIL_RIGHT:
		return span(face->pupil_dilated, face->pupil_narrowed, 0.0);
	case FAP_BROW_INNER_LEFT:
	case FAP_BROW_INNER_LEFT + 1:
		return span(face->brow_up_inner, face->brow_down_inner, 0.0);
	case FAP_BROW_MEDIAL_LEFT:
	case FAP_BROW_MEDIAL_LEFT + 1:
		return span(face->brow_up_medial, face->brow_down_medial, 0.0);
	case FAP_BROW_OUTER_LEFT:
	case FAP_BROW_OUTER_LEFT + 1:
		return span(face->brow_up_outer, face->brow_down_outer, 0.0);
	case FAP_HEAD_PITCH:
		return span(fabs(face->head_pitch), -fabs(face->head_pitch), 0.0);
	case FAP_HEAD_YAW:
		return span(fabs(face->head_yaw), -fabs(face->head_yaw), 0.0);
	case FAP_HEAD_ROLL:
		return span(fabs(face->head_roll), -fabs(face->head_roll), 0.0);
	default: {
		/* The eyeballs are exact angles: no range. */
		struct fap_range open = { -HUGE_VAL, HUGE_VAL };
		return open;
	}
	}
}

/*
 * How much a direction of sine `sine` (of the gaze's angle) counts as one
 * of the three upward directions: 1 from 45° to 135° (up-right, up,
 * up-left), 0 at or below 22.5° (right, left and everything downward),
 * linear in the sine in between, so the lids follow a moving eye smoothly.
 */
static double upward_share(double sine)
{
	double low = sin(22.5 * GAZE_PI / 180.0);
	double high = sin(45.0 * GAZE_PI / 180.0);
	double share = (sine - low) / (high - low);
	if (share < 0.0)
		return 0.0;
	return share > 1.0 ? 1.0 : share;
}

void face_lid_coupling(double x_deg, double y_deg, double *upper_closing,
		       double *lower_raise)
{
	double magnitude = sqrt(x_deg * x_deg + y_deg * y_deg);
	*upper_closing = 0.0;
	*lower_raise = 0.0;
	if (magnitude <= 0.0)
		return;
	double sine = y_deg / magnitude;
	*lower_raise = magnitude * 0.5 / LEE_MAGNITUDE_CAP_TALKING *
		       upward_share(sine);
	*upper_closing = magnitude * 0.7 / LEE_MAGNITUDE_CAP_TALKING *
			 upward_share(-sine);
}

double face_blink_shape(double since)
{
	static const double shape[9] = {
		0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0, 2.0 / 3.0, 1.0 / 3.0, 0.0, 0.0,
	};
	const double step = FACE_BLINK_LENGTH_S / 8.0;
	if (since < 0.0 || since >= FACE_BLINK_LENGTH_S)
		return 0.0;
	double position = since / step;
	int index = (int)floor(position);
	if (index > 7)
		index = 7;
	double fraction = position - index;
	return shape[index] + (shape[index + 1] - shape[index]) * fraction;
}

double face_blink_interval(enum gdl_blink blink)
{
	switch (blink) {
	case GDL_BLINK_SLOW:
		return 4.2;
	case GDL_BLINK_QUICK:
		return 1.0;
	case GDL_BLINK_DEFAULT:
		break;
	}
	return 3.4;
}
