/*
 * What the tests of the generator share: making a generator, pushing a
 * lookTo, finding a row of a model check's report. Each fails the test
 * (cmocka's fail_msg) when the library refuses.
 */
#ifndef OLHAR_TEST_GENERATOR_HELPERS_H
#define OLHAR_TEST_GENERATOR_HELPERS_H

#include "generate/generate.h"

/* A generator of model at fps and seed whose events go to on_event with
 * data (both may be NULL), the partner at distance_m (0: the default);
 * the caller frees it with generator_free. */
struct generator *test_generator(enum generator_model model, int fps,
				 uint64_t seed, generator_event_callback on_event,
				 void *data, double distance_m);

/* Pushes a lookTo of magnitude degrees towards direction for frames. */
void test_push_look(struct generator *generator, enum gdl_direction direction,
		    double magnitude, long frames);

/* The report's row named statistic (the report keeps it). */
struct model_check_row *test_report_row(struct model_check_report *report,
					const char *statistic);

#endif
