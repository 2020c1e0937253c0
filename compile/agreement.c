/*
 * olhar agreement: which observations are of the same scene, and the
 * figures over those scenes. Observations arrive in db_observation_each's
 * order (film, start, character, id) and are kept one film at a time.
 * Within a film and character, compile_scenes_group (compile/scenes.c)
 * makes the scenes (docs/compile.md, "Which observations are of one
 * scene"); a scene of two or more observations is a unit of every figure,
 * an observation alone is unpaired, and an annotator's earlier
 * observations of one span are superseded by the latest. The report keeps
 * the figures and counts its lists; agreement_list reads the database
 * again to tell the lists one by one, so nothing grows with them.
 */
#include <stdlib.h>
#include <string.h>

#include "compile/compile.h"

/* A growable list of interned names. */
struct name_list {
	char **names;
	size_t count, capacity;
	size_t last;
};

/* Returns the index of name in list, adding it when new. */
static size_t name_id(struct name_list *list, const char *name)
{
	if (list->last < list->count && strcmp(list->names[list->last], name) == 0)
		return list->last;
	for (size_t i = 0; i < list->count; i++)
		if (strcmp(list->names[i], name) == 0)
			return list->last = i;
	if (list->count == list->capacity) {
		list->capacity = list->capacity ? list->capacity * 2 : 16;
		list->names = xrealloc(list->names, list->capacity * sizeof *list->names);
	}
	list->names[list->count] = xstrdup(name);
	return list->last = list->count++;
}

static void name_list_free(struct name_list *list)
{
	for (size_t i = 0; i < list->count; i++)
		free(list->names[i]);
	free(list->names);
}

/* One observation while its film is being read. */
struct coded {
	int64_t id, start_ms, end_ms;
	size_t character, annotator;
	int fields[AGREEMENT_FIELD_COUNT];
	bool superseded;         /* set once its character is grouped */
};

/* A square table of counts or weights that grows with its values. */
struct square {
	size_t size;
	double *cells;
};

static void square_add(struct square *square, size_t row, size_t column,
		       double amount)
{
	size_t needed = (row > column ? row : column) + 1;
	if (needed > square->size) {
		size_t size = square->size ? square->size : 4;
		while (size < needed)
			size *= 2;
		double *cells = xcalloc(size * size, sizeof *cells);
		for (size_t r = 0; r < square->size; r++)
			memcpy(cells + r * size, square->cells + r * square->size,
			       square->size * sizeof *cells);
		free(square->cells);
		square->cells = cells;
		square->size = size;
	}
	square->cells[row * square->size + column] += amount;
}

/* The tables of one pair of annotators (by their ids). */
struct pair_tables {
	size_t first, second;
	struct square fields[AGREEMENT_FIELD_COUNT];
	int64_t units;
};

struct agreement_builder {
	struct agreement_options options;
	struct agreement_accumulator fields[AGREEMENT_FIELD_COUNT];
	struct name_list films, characters, annotators, emotions;
	/* The film being read. */
	bool reading;
	size_t film;
	struct coded *coded;
	size_t coded_count, coded_capacity;
	/* What the figures need besides the accumulators. */
	int64_t *units_of_size;
	size_t size_capacity;
	struct pair_tables *pairs;
	size_t pair_count, pair_capacity;
	struct square coincidences;
	bool *annotator_paired;
	size_t paired_capacity;
	int64_t scenes, observations, superseded;
	/* The lists are counted; options.unpaired and options.scene are told
	 * them, and nothing of them is kept. */
	size_t unpaired_count, disagreement_count;
	struct agreement_overlap *best;   /* one unpaired observation's */
	size_t best_capacity;
	struct agreement_alias *aliases;
	size_t alias_count, alias_capacity;
};

void agreement_options_default(struct agreement_options *options)
{
	options->min_overlap = AGREEMENT_MIN_OVERLAP;
	options->key = -1;
	options->resamples = AGREEMENT_RESAMPLES;
	options->seed = 1;
	options->scene = NULL;
	options->scene_data = NULL;
	options->unpaired = NULL;
	options->unpaired_data = NULL;
}

struct agreement_builder *agreement_builder_new(const struct agreement_options *options)
{
	struct agreement_builder *builder = xcalloc(1, sizeof *builder);
	if (options)
		builder->options = *options;
	else
		agreement_options_default(&builder->options);
	for (size_t i = 0; i < AGREEMENT_FIELD_COUNT; i++)
		agreement_accumulator_init(&builder->fields[i]);
	builder->films.last = builder->characters.last = SIZE_MAX;
	builder->annotators.last = builder->emotions.last = SIZE_MAX;
	return builder;
}

void agreement_builder_free(struct agreement_builder *builder)
{
	if (builder == NULL)
		return;
	for (size_t i = 0; i < AGREEMENT_FIELD_COUNT; i++)
		agreement_accumulator_free(&builder->fields[i]);
	name_list_free(&builder->films);
	name_list_free(&builder->characters);
	name_list_free(&builder->annotators);
	name_list_free(&builder->emotions);
	for (size_t i = 0; i < builder->pair_count; i++)
		for (size_t f = 0; f < AGREEMENT_FIELD_COUNT; f++)
			free(builder->pairs[i].fields[f].cells);
	free(builder->pairs);
	free(builder->coincidences.cells);
	free(builder->coded);
	free(builder->units_of_size);
	free(builder->annotator_paired);
	free(builder->best);
	free(builder->aliases);
	free(builder);
}

/* Grows an array of count items of size bytes to hold one more. */
static void *grow(void *items, size_t count, size_t *capacity, size_t size)
{
	if (count < *capacity)
		return items;
	*capacity = *capacity ? *capacity * 2 : 16;
	return xrealloc(items, *capacity * size);
}

/* Orders observations of a film by character, start, end, annotator and
 * id. */
static int compare_coded(const void *a, const void *b)
{
	const struct coded *left = a, *right = b;
	if (left->character != right->character)
		return left->character < right->character ? -1 : 1;
	if (left->start_ms != right->start_ms)
		return left->start_ms < right->start_ms ? -1 : 1;
	if (left->end_ms != right->end_ms)
		return left->end_ms < right->end_ms ? -1 : 1;
	if (left->annotator != right->annotator)
		return left->annotator < right->annotator ? -1 : 1;
	return (left->id > right->id) - (left->id < right->id);
}

/* The tables of annotators a and b, made when new. */
static struct pair_tables *pair_of(struct agreement_builder *builder, size_t a,
				   size_t b)
{
	size_t first = a < b ? a : b, second = a < b ? b : a;
	for (size_t i = 0; i < builder->pair_count; i++)
		if (builder->pairs[i].first == first && builder->pairs[i].second == second)
			return &builder->pairs[i];
	builder->pairs = grow(builder->pairs, builder->pair_count,
			      &builder->pair_capacity, sizeof *builder->pairs);
	struct pair_tables *pair = &builder->pairs[builder->pair_count++];
	memset(pair, 0, sizeof *pair);
	pair->first = first;
	pair->second = second;
	return pair;
}

/* Marks annotator as one who logged a scene with others. */
static void mark_paired(struct agreement_builder *builder, size_t annotator)
{
	if (annotator >= builder->paired_capacity) {
		size_t old = builder->paired_capacity;
		size_t capacity = old ? old * 2 : 16;
		while (capacity <= annotator)
			capacity *= 2;
		builder->annotator_paired = xrealloc(builder->annotator_paired,
						     capacity * sizeof *builder->annotator_paired);
		memset(builder->annotator_paired + old, 0,
		       (capacity - old) * sizeof *builder->annotator_paired);
		builder->paired_capacity = capacity;
	}
	builder->annotator_paired[annotator] = true;
}

/* Orders a scene's members by annotator name. */
static const struct name_list *member_names;

static int compare_members(const void *a, const void *b)
{
	const struct coded *left = *(const struct coded *const *)a;
	const struct coded *right = *(const struct coded *const *)b;
	return strcmp(member_names->names[left->annotator],
		      member_names->names[right->annotator]);
}

/* Hands one scene of count members to options.scene (agreement_scene). */
static void tell_scene(const struct agreement_builder *builder,
		       const struct coded *const *members, size_t count)
{
	struct agreement_member *told = xcalloc(count, sizeof *told);
	struct agreement_scene scene = {
		.number = builder->scenes,
		.film = builder->films.names[builder->film],
		.character = builder->characters.names[members[0]->character],
		.start_ms = members[0]->start_ms, .end_ms = members[0]->end_ms,
		.count = count, .members = told,
	};
	int64_t shared_start = members[0]->start_ms, shared_end = members[0]->end_ms;
	for (size_t i = 0; i < count; i++) {
		const struct coded *coded = members[i];
		told[i].id = coded->id;
		told[i].annotator = builder->annotators.names[coded->annotator];
		told[i].start_ms = coded->start_ms;
		told[i].end_ms = coded->end_ms;
		for (int field = 0; field < AGREEMENT_FIELD_COUNT; field++) {
			int value = coded->fields[field];
			told[i].values[field] =
				field < DB_KEY_COUNT
					? db_key_info((enum db_key)field)->values[value]
				: field == AGREEMENT_FIELD_ROLE
					? db_roles[value]
					: builder->emotions.names[value];
		}
		if (coded->start_ms < scene.start_ms)
			scene.start_ms = coded->start_ms;
		if (coded->end_ms > scene.end_ms)
			scene.end_ms = coded->end_ms;
		if (coded->start_ms > shared_start)
			shared_start = coded->start_ms;
		if (coded->end_ms < shared_end)
			shared_end = coded->end_ms;
		for (int field = 0; field < AGREEMENT_FIELD_COUNT; field++)
			scene.differs[field] = scene.differs[field] ||
					       coded->fields[field] != members[0]->fields[field];
	}
	bool equal = true;
	for (size_t i = 1; i < count; i++)
		equal = equal && members[i]->start_ms == members[0]->start_ms &&
			members[i]->end_ms == members[0]->end_ms;
	scene.overlap = equal ? 1.0
		      : shared_end > shared_start && scene.end_ms > scene.start_ms
			      ? (double)(shared_end - shared_start) /
					(double)(scene.end_ms - scene.start_ms)
			      : 0.0;
	builder->options.scene(&scene, builder->options.scene_data);
	free(told);
}

/* Adds one scene of count members (two or more) to every figure. */
static void add_scene(struct agreement_builder *builder,
		      const struct coded **members, size_t count)
{
	member_names = &builder->annotators;
	qsort(members, count, sizeof *members, compare_members);
	builder->scenes++;
	if (builder->options.scene)
		tell_scene(builder, members, count);
	if (count >= builder->size_capacity) {
		size_t old = builder->size_capacity;
		size_t capacity = old ? old * 2 : 8;
		while (capacity <= count)
			capacity *= 2;
		builder->units_of_size = xrealloc(builder->units_of_size,
						  capacity * sizeof *builder->units_of_size);
		memset(builder->units_of_size + old, 0,
		       (capacity - old) * sizeof *builder->units_of_size);
		builder->size_capacity = capacity;
	}
	builder->units_of_size[count]++;
	int *values = xmalloc(count * sizeof *values);
	for (int field = 0; field < AGREEMENT_FIELD_COUNT; field++) {
		bool differ = false;
		for (size_t i = 0; i < count; i++) {
			values[i] = members[i]->fields[field];
			differ = differ || values[i] != values[0];
		}
		agreement_accumulator_add_unit(&builder->fields[field], values, count);
		bool listed = builder->options.key < 0 || builder->options.key == field;
		if (differ && listed)
			builder->disagreement_count++;
		if (field == builder->options.key)
			for (size_t i = 0; i < count; i++)
				for (size_t j = 0; j < count; j++)
					if (i != j)
						square_add(&builder->coincidences,
							   (size_t)values[i],
							   (size_t)values[j],
							   1.0 / (double)(count - 1));
	}
	free(values);
	for (size_t i = 0; i < count; i++) {
		mark_paired(builder, members[i]->annotator);
		for (size_t j = i + 1; j < count; j++) {
			struct pair_tables *pair = pair_of(builder, members[i]->annotator,
							   members[j]->annotator);
			bool in_order = members[i]->annotator == pair->first;
			const struct coded *first = in_order ? members[i] : members[j];
			const struct coded *second = in_order ? members[j] : members[i];
			pair->units++;
			for (int field = 0; field < AGREEMENT_FIELD_COUNT; field++)
				square_add(&pair->fields[field], (size_t)first->fields[field],
					   (size_t)second->fields[field], 1.0);
		}
	}
}

/* Tells options.unpaired of coded[alone], which pairs with nobody, with
 * its best overlap with each other annotator's observations among
 * [first, last), its character's. */
static void tell_unpaired(struct agreement_builder *builder, size_t first,
			  size_t last, size_t alone)
{
	const struct coded *coded = builder->coded;
	size_t count = 0;
	for (size_t j = first; j < last; j++) {
		if (coded[j].superseded || coded[j].annotator == coded[alone].annotator)
			continue;
		double overlap = compile_span_overlap(coded[alone].start_ms,
						      coded[alone].end_ms,
						      coded[j].start_ms, coded[j].end_ms);
		const char *name = builder->annotators.names[coded[j].annotator];
		size_t k = 0;
		while (k < count && builder->best[k].annotator != name)
			k++;
		if (k == count) {
			builder->best = grow(builder->best, count, &builder->best_capacity,
					     sizeof *builder->best);
			builder->best[count++] = (struct agreement_overlap){ name, overlap };
		} else if (overlap > builder->best[k].overlap) {
			builder->best[k].overlap = overlap;
		}
	}
	struct agreement_unpaired unpaired = {
		.id = coded[alone].id,
		.film = builder->films.names[builder->film],
		.character = builder->characters.names[coded[alone].character],
		.annotator = builder->annotators.names[coded[alone].annotator],
		.start_ms = coded[alone].start_ms, .end_ms = coded[alone].end_ms,
		.best_count = count, .best = builder->best,
	};
	builder->options.unpaired(&unpaired, builder->options.unpaired_data);
}

/* The seconds (in ms) the sorted spans [first, last) of coded cover, as
 * merged spans into spans (two int64_t each); returns how many. */
static size_t covered_spans(const struct coded *coded, size_t first, size_t last,
			    int64_t *spans)
{
	size_t count = 0;
	for (size_t i = first; i < last; i++) {
		if (coded[i].superseded || coded[i].end_ms <= coded[i].start_ms)
			continue;
		if (count && coded[i].start_ms <= spans[2 * count - 1]) {
			if (coded[i].end_ms > spans[2 * count - 1])
				spans[2 * count - 1] = coded[i].end_ms;
			continue;
		}
		spans[2 * count] = coded[i].start_ms;
		spans[2 * count + 1] = coded[i].end_ms;
		count++;
	}
	return count;
}

/* The length of the merged spans a and b each cover, and of both. */
static void covered_overlap(const int64_t *a, size_t a_count, const int64_t *b,
			    size_t b_count, double *both, double *either)
{
	double a_length = 0, b_length = 0, shared = 0;
	for (size_t i = 0; i < a_count; i++)
		a_length += (double)(a[2 * i + 1] - a[2 * i]);
	for (size_t j = 0; j < b_count; j++)
		b_length += (double)(b[2 * j + 1] - b[2 * j]);
	for (size_t i = 0, j = 0; i < a_count && j < b_count;) {
		int64_t start = a[2 * i] > b[2 * j] ? a[2 * i] : b[2 * j];
		int64_t end = a[2 * i + 1] < b[2 * j + 1] ? a[2 * i + 1] : b[2 * j + 1];
		if (end > start)
			shared += (double)(end - start);
		if (a[2 * i + 1] < b[2 * j + 1])
			i++;
		else
			j++;
	}
	*both = shared;
	*either = a_length + b_length - shared;
}

/* True when no annotator logged both [a, a_end) and [b, b_end); seen
 * holds a flag per annotator, all false, and is left so. */
static bool annotators_apart(const struct coded *coded, size_t a, size_t a_end,
			     size_t b, size_t b_end, bool *seen)
{
	for (size_t i = a; i < a_end; i++)
		seen[coded[i].annotator] = true;
	bool apart = true;
	for (size_t j = b; j < b_end && apart; j++)
		apart = !seen[coded[j].annotator];
	for (size_t i = a; i < a_end; i++)
		seen[coded[i].annotator] = false;
	return apart;
}

/* Notes the likely aliases of the film being read: two characters whose
 * covered seconds overlap by min_overlap, no annotator logging both
 * (characters not given are left out). coded is sorted by character. */
static void find_aliases(struct agreement_builder *builder)
{
	const struct coded *coded = builder->coded;
	size_t n = builder->coded_count;
	size_t *starts = xmalloc((n + 1) * sizeof *starts);
	size_t characters = 0;
	for (size_t i = 0; i < n; i++)
		if (i == 0 || coded[i].character != coded[i - 1].character)
			starts[characters++] = i;
	starts[characters] = n;
	int64_t *spans = xmalloc(2 * (n ? n : 1) * sizeof *spans);
	int64_t *other = xmalloc(2 * (n ? n : 1) * sizeof *other);
	bool *seen = xcalloc(builder->annotators.count + 1, sizeof *seen);
	for (size_t a = 0; a < characters; a++) {
		if (builder->characters.names[coded[starts[a]].character][0] == '\0')
			continue;
		size_t a_count = covered_spans(coded, starts[a], starts[a + 1], spans);
		for (size_t b = a + 1; b < characters; b++) {
			if (builder->characters.names[coded[starts[b]].character][0] == '\0' ||
			    !annotators_apart(coded, starts[a], starts[a + 1], starts[b],
					      starts[b + 1], seen))
				continue;
			size_t b_count = covered_spans(coded, starts[b], starts[b + 1], other);
			double both, either;
			covered_overlap(spans, a_count, other, b_count, &both, &either);
			if (either <= 0 || both / either < builder->options.min_overlap)
				continue;
			builder->aliases = grow(builder->aliases, builder->alias_count,
						&builder->alias_capacity,
						sizeof *builder->aliases);
			builder->aliases[builder->alias_count++] = (struct agreement_alias){
				builder->film, coded[starts[a]].character,
				coded[starts[b]].character, both / either };
		}
	}
	free(seen);
	free(other);
	free(spans);
	free(starts);
}

/* Pairs the observations [first, last) of one character into scenes
 * (rules 1-3, compile_scenes_group) and adds them (rule 4). */
static void pair_character(struct agreement_builder *builder, size_t first,
			   size_t last)
{
	struct coded *coded = builder->coded;
	size_t count = last - first;
	struct compile_scene_item *items = xcalloc(count, sizeof *items);
	for (size_t i = 0; i < count; i++) {
		const struct coded *row = &coded[first + i];
		items[i].id = row->id;
		items[i].character = (int32_t)row->character;
		items[i].annotator = (int32_t)row->annotator;
		items[i].start_ms = row->start_ms;
		items[i].end_ms = row->end_ms;
		items[i].index = first + i;
	}
	compile_scenes_group(items, count, builder->options.min_overlap);
	for (size_t i = 0; i < count; i++)
		coded[items[i].index].superseded = items[i].superseded;
	/* 4: scenes and the observations alone. */
	const struct coded **members = xmalloc(count * sizeof *members);
	for (size_t i = 0; i < count; i++) {
		if (items[i].superseded) {
			builder->superseded++;
			continue;
		}
		if (items[i].head != i)
			continue;
		size_t members_count = 0;
		for (size_t j = i; j != COMPILE_SCENE_END; j = items[j].next)
			members[members_count++] = &coded[items[j].index];
		if (members_count >= 2) {
			add_scene(builder, members, members_count);
			continue;
		}
		builder->unpaired_count++;
		if (builder->options.unpaired)
			tell_unpaired(builder, first, last, items[i].index);
	}
	free(members);
	free(items);
}

/* Pairs every character of the film being read, then forgets it. */
static void flush_film(struct agreement_builder *builder)
{
	if (builder->coded_count == 0)
		return;
	qsort(builder->coded, builder->coded_count, sizeof *builder->coded,
	      compare_coded);
	for (size_t first = 0; first < builder->coded_count;) {
		size_t last = first;
		while (last < builder->coded_count &&
		       builder->coded[last].character == builder->coded[first].character)
			last++;
		pair_character(builder, first, last);
		first = last;
	}
	find_aliases(builder);
	builder->coded_count = 0;
}

void agreement_builder_add(struct agreement_builder *builder,
			   const struct db_observation *observation)
{
	if (observation->deleted || observation->annotator == NULL ||
	    observation->annotator[0] == '\0')
		return;
	size_t film = name_id(&builder->films, observation->film);
	if (!builder->reading || film != builder->film) {
		flush_film(builder);
		builder->film = film;
		builder->reading = true;
	}
	builder->observations++;
	builder->coded = grow(builder->coded, builder->coded_count,
			      &builder->coded_capacity, sizeof *builder->coded);
	struct coded *row = &builder->coded[builder->coded_count++];
	memset(row, 0, sizeof *row);
	row->id = observation->id;
	row->start_ms = observation->start_ms;
	row->end_ms = observation->end_ms;
	row->character = name_id(&builder->characters,
				 observation->character ? observation->character : "");
	row->annotator = name_id(&builder->annotators, observation->annotator);
	for (int key = 0; key < DB_KEY_COUNT; key++)
		row->fields[key] = observation->values[key] >= 0 ? observation->values[key] : 0;
	row->fields[AGREEMENT_FIELD_ROLE] = observation->role >= 0 ? observation->role : 0;
	row->fields[AGREEMENT_FIELD_EMOTION] =
		(int)name_id(&builder->emotions, observation->emotion);
}

/* Moves a name list into the report's arrays. */
static char **take_names(struct name_list *list, size_t *count)
{
	*count = list->count;
	char **names = list->names;
	memset(list, 0, sizeof *list);
	return names;
}

/* The annotators' order in the report: those who logged scenes with
 * others, by name, then the others. rank[old] is the new index. */
static const struct name_list *ranked_names;
static const bool *ranked_paired;
static size_t ranked_paired_count;

static bool is_paired(size_t annotator)
{
	return annotator < ranked_paired_count && ranked_paired[annotator];
}

static int compare_ranked(const void *a, const void *b)
{
	size_t left = *(const size_t *)a, right = *(const size_t *)b;
	if (is_paired(left) != is_paired(right))
		return is_paired(left) ? -1 : 1;
	return strcmp(ranked_names->names[left], ranked_names->names[right]);
}

/* Fills the report's Cohen's kappas, its pairs ordered by the names. */
static void finish_pairs(struct agreement_builder *builder,
			 struct agreement_report *report, const size_t *rank)
{
	report->pair_count = builder->pair_count;
	report->pairs = xcalloc(builder->pair_count ? builder->pair_count : 1,
				sizeof *report->pairs);
	for (size_t i = 0; i < builder->pair_count; i++) {
		const struct pair_tables *tables = &builder->pairs[i];
		struct agreement_pair *pair = &report->pairs[i];
		size_t a = rank[tables->first], b = rank[tables->second];
		bool swap = a > b;
		pair->first = swap ? b : a;
		pair->second = swap ? a : b;
		pair->units = tables->units;
		for (int field = 0; field < AGREEMENT_FIELD_COUNT; field++) {
			const struct square *square = &tables->fields[field];
			size_t size = square->size;
			int64_t *table = xcalloc(size ? size * size : 1, sizeof *table);
			for (size_t r = 0; r < size; r++)
				for (size_t c = 0; c < size; c++)
					table[swap ? c * size + r : r * size + c] =
						(int64_t)square->cells[r * size + c];
			pair->defined[field] = agreement_cohen_kappa(table, size,
								     &pair->kappa[field]);
			free(table);
		}
	}
	/* By the first name, then the second. */
	for (size_t i = 1; i < report->pair_count; i++)
		for (size_t j = i; j > 0; j--) {
			struct agreement_pair *x = &report->pairs[j - 1];
			struct agreement_pair *y = &report->pairs[j];
			if (x->first < y->first ||
			    (x->first == y->first && x->second < y->second))
				break;
			struct agreement_pair swap = *x;
			*x = *y;
			*y = swap;
		}
}

void agreement_builder_finish(struct agreement_builder *builder,
			      struct agreement_report *report)
{
	flush_film(builder);
	memset(report, 0, sizeof *report);
	report->options = builder->options;
	report->scenes = builder->scenes;
	report->observations = builder->observations;
	report->superseded = builder->superseded;
	for (int field = 0; field < AGREEMENT_FIELD_COUNT; field++) {
		agreement_accumulator_figure(&builder->fields[field],
					     &report->fields[field]);
		agreement_bootstrap(&builder->fields[field], builder->units_of_size,
				    builder->size_capacity, builder->options.resamples,
				    builder->options.seed + (uint64_t)field,
				    &report->fields[field]);
	}
	/* Annotators by name, those of scenes with others first. */
	size_t count = builder->annotators.count;
	size_t *order = xmalloc((count ? count : 1) * sizeof *order);
	size_t *rank = xmalloc((count ? count : 1) * sizeof *rank);
	for (size_t i = 0; i < count; i++)
		order[i] = i;
	ranked_names = &builder->annotators;
	ranked_paired = builder->annotator_paired;
	ranked_paired_count = builder->paired_capacity;
	qsort(order, count, sizeof *order, compare_ranked);
	report->logging_annotators = count;
	for (size_t i = 0; i < count; i++) {
		rank[order[i]] = i;
		if (is_paired(order[i]))
			report->annotator_count++;
	}
	finish_pairs(builder, report, rank);
	report->annotators = xcalloc(count ? count : 1, sizeof *report->annotators);
	for (size_t i = 0; i < count; i++)
		report->annotators[i] = xstrdup(builder->annotators.names[order[i]]);
	report->annotator_name_count = count;
	report->unpaired_count = builder->unpaired_count;
	report->disagreement_count = builder->disagreement_count;
	report->aliases = builder->aliases;
	report->alias_count = builder->alias_count;
	builder->aliases = NULL;
	free(order);
	free(rank);
	report->films = take_names(&builder->films, &report->film_count);
	report->characters = take_names(&builder->characters, &report->character_count);
	report->emotions = take_names(&builder->emotions, &report->emotion_count);
	/* The key's coincidences, as a square of its values. */
	if (builder->options.key >= 0) {
		int key = builder->options.key;
		size_t values = key < DB_KEY_COUNT
					? (size_t)db_key_info((enum db_key)key)->value_count
				: key == AGREEMENT_FIELD_ROLE ? DB_ROLE_COUNT
							      : report->emotion_count;
		report->value_count = values;
		report->coincidences = xcalloc(values ? values * values : 1,
					       sizeof *report->coincidences);
		const struct square *square = &builder->coincidences;
		for (size_t r = 0; r < square->size && r < values; r++)
			for (size_t c = 0; c < square->size && c < values; c++)
				report->coincidences[r * values + c] =
					square->cells[r * square->size + c];
	}
}

void agreement_report_free(struct agreement_report *report)
{
	char **lists[] = { report->films, report->characters, report->annotators,
			   report->emotions };
	size_t counts[] = { report->film_count, report->character_count,
			    report->annotator_name_count, report->emotion_count };
	for (int l = 0; l < 4; l++) {
		for (size_t i = 0; lists[l] && i < counts[l]; i++)
			free(lists[l][i]);
		free(lists[l]);
	}
	free(report->pairs);
	free(report->aliases);
	free(report->coincidences);
	memset(report, 0, sizeof *report);
}

const char *agreement_undefined_reason(const struct agreement_figure *figure)
{
	if (figure->defined)
		return "";
	return figure->values == 0 ? "no pairable value" : "no variation";
}

const char *agreement_field_name(size_t field)
{
	if (field < DB_KEY_COUNT)
		return db_key_info((enum db_key)field)->name;
	return field == AGREEMENT_FIELD_ROLE ? "role" : "emotion";
}

int agreement_field_find(const char *option, const char *name, int *field,
			 struct olhar_error *err)
{
	const char *names[AGREEMENT_FIELD_COUNT];
	for (size_t i = 0; i < AGREEMENT_FIELD_COUNT; i++) {
		names[i] = agreement_field_name(i);
		if (strcmp(name, names[i]) == 0) {
			*field = (int)i;
			return OLHAR_OK;
		}
	}
	struct strbuf message = {0};
	char shown[QUOTED_SIZE];
	strbuf_printf(&message, "%s: unknown key %s", option, text_quoted(name, shown));
	suggestion_append(&message, name, names, AGREEMENT_FIELD_COUNT);
	strbuf_append(&message, " (allowed: one of the 19 keys, such as "
		      "eyes.direction, or role or emotion)");
	error_set(err, OLHAR_USAGE, "%s", message.data);
	strbuf_free(&message);
	return OLHAR_USAGE;
}

const char *agreement_value_name(const struct agreement_report *report,
				 int field, int value)
{
	if (value < 0)
		return "";
	if (field < DB_KEY_COUNT) {
		const struct db_key_info *key = db_key_info((enum db_key)field);
		return value < key->value_count ? key->values[value] : "";
	}
	if (field == AGREEMENT_FIELD_ROLE)
		return value < DB_ROLE_COUNT ? db_roles[value] : "";
	return (size_t)value < report->emotion_count ? report->emotions[value] : "";
}

/* db_observation_each's visitor: feeds the builder. */
static int visit_observation(const struct db_observation *observation, void *data)
{
	agreement_builder_add(data, observation);
	return 0;
}

int agreement_collect(struct db *db, const struct agreement_options *options,
		      struct agreement_report *report, struct olhar_error *err)
{
	struct agreement_builder *builder = agreement_builder_new(options);
	struct db_observation_filter filter = { 0 };
	int status = db_observation_each(db, &filter, visit_observation, builder, err);
	if (status == OLHAR_OK)
		agreement_builder_finish(builder, report);
	agreement_builder_free(builder);
	return status;
}

int agreement_list(struct db *db, const struct agreement_report *report,
		   void (*unpaired)(const struct agreement_unpaired *unpaired, void *data),
		   void (*scene)(const struct agreement_scene *scene, void *data),
		   void *data, struct olhar_error *err)
{
	struct agreement_options options = report->options;
	options.resamples = 0;
	options.unpaired = unpaired;
	options.unpaired_data = data;
	options.scene = scene;
	options.scene_data = data;
	struct agreement_report again;
	int status = agreement_collect(db, &options, &again, err);
	if (status == OLHAR_OK)
		agreement_report_free(&again);
	return status;
}

size_t agreement_annotator_rank(const struct agreement_report *report,
				const char *name)
{
	size_t rank = 0;
	while (rank < report->annotator_name_count &&
	       strcmp(report->annotators[rank], name) != 0)
		rank++;
	return rank;
}
