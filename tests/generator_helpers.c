/*
 * The generator tests' shared helpers (tests/generator_helpers.h).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "tests/generator_helpers.h"

struct generator *test_generator(enum generator_model model, int fps,
				 uint64_t seed, generator_event_callback on_event,
				 void *data, double distance_m)
{
	struct generator_options options = {
		.fps = fps, .model = model, .on_event = on_event,
		.event_data = data, .target_distance_m = distance_m,
	};
	struct generator *generator;
	struct olhar_error err;
	if (generator_create(NULL, seed, &options, &generator, &err))
		fail_msg("generator_create: %s", err.message);
	return generator;
}

void test_push_look(struct generator *generator, enum gdl_direction direction,
		    double magnitude, long frames)
{
	struct generator_action action = { .name = "lookTo", .frames = frames };
	gdl_behaviour_defaults(GDL_BEHAVIOUR_LOOK_TO, &action.behaviour);
	action.behaviour.direction = direction;
	action.behaviour.magnitude = magnitude;
	struct olhar_error err;
	if (generator_push(generator, &action, &err))
		fail_msg("generator_push: %s", err.message);
}

struct model_check_row *test_report_row(struct model_check_report *report,
					const char *statistic)
{
	for (size_t i = 0; i < report->count; i++)
		if (strcmp(report->rows[i].statistic, statistic) == 0)
			return &report->rows[i];
	fail_msg("no row '%s'", statistic);
	return NULL;
}
