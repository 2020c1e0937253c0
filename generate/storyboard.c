/*
 * generate/storyboard.c: playing a whole storyboard. Its behaviour tuples
 * go to the generator as they are; its affective states are resolved to
 * expressions by whoever runs it (the CLI looks in --gdl-dir and the
 * database), through struct generator_resolver.
 */
#include <string.h>

#include "generate/internal.h"

int generator_storyboard_frames(const struct gdl_storyboard *storyboard,
				long long limit, long long *frames,
				struct olhar_error *err)
{
	*frames = 0;
	if (storyboard->count == 0)
		return error_set(err, OLHAR_INVALID,
				 "Storyboard: no actions; a storyboard plays at "
				 "least one");
	long long total = 0;
	for (size_t i = 0; i < storyboard->count; i++) {
		long length = storyboard->actions[i].frames;
		if (length < 1 || length > GENERATOR_MAX_ACTION_FRAMES)
			return error_set(err, OLHAR_INVALID,
					 "Storyboard[%zu]: length %ld frames is "
					 "out of 1..%ld (24 hours at %d fps)",
					 i + 1, length, GENERATOR_MAX_ACTION_FRAMES,
					 GENERATOR_STORYBOARD_FPS);
		total += length;
	}
	if (total > limit)
		return error_set(err, OLHAR_INVALID,
				 "Storyboard: %lld frames in all (%.1f hours) is "
				 "more than the %lld frames (%.1f hours) allowed",
				 total, total / (3600.0 * GENERATOR_STORYBOARD_FPS),
				 limit, limit / (3600.0 * GENERATOR_STORYBOARD_FPS));
	*frames = total;
	return OLHAR_OK;
}

/* Pushes one state action (the storyboard's number-th): resolves its
 * name, then plays its expression. */
static int push_state(struct generator *generator,
		      const struct gdl_action *action, size_t number,
		      const struct generator_resolver *resolver,
		      struct olhar_error *err)
{
	if (resolver == NULL || resolver->resolve == NULL)
		return error_set(err, OLHAR_INVALID,
				 "Storyboard[%zu]: state '%s' cannot be played: "
				 "nothing resolves state names here",
				 number, action->state);
	struct gdl_expression expression;
	gdl_expression_neutral(&expression);
	int status = resolver->resolve(resolver->data, action->state,
				       action->explicit_state, &expression, err);
	if (status != OLHAR_OK)
		return error_prefix(err, "Storyboard[%zu]", number);
	struct generator_action play = {
		.name = action->state,
		.expression = &expression,
		.frames = action->frames,
	};
	return generator_push(generator, &play, err);
}

int generator_push_storyboard(struct generator *generator,
			      const struct gdl_storyboard *storyboard,
			      const struct generator_resolver *resolver,
			      struct olhar_error *err)
{
	if (storyboard->count == 0)
		return error_set(err, OLHAR_INVALID,
				 "Storyboard: no actions; a storyboard plays at "
				 "least one");
	for (size_t i = 0; i < storyboard->count; i++) {
		const struct gdl_action *action = &storyboard->actions[i];
		int status;
		if (action->kind == GDL_ACTION_STATE) {
			status = push_state(generator, action, i + 1, resolver, err);
		} else {
			struct generator_action play = {
				.name = gdl_behaviour_name(action->behaviour.kind),
				.behaviour = action->behaviour,
				.frames = action->frames,
			};
			status = generator_push(generator, &play, err);
		}
		if (status != OLHAR_OK)
			return status;
	}
	return OLHAR_OK;
}
