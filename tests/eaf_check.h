/*
 * A structural check of ELAN documents against the EAF 3.0 schema
 * (EAFv3.0.xsd), for the tests of `annotate export --format eaf`: the
 * order and number of the elements the schema fixes, the attributes it
 * requires, unique ids (time slots, annotations, tiers, linguistic types,
 * languages, vocabularies and their entries), and that every reference
 * resolves (TIME_SLOT_REF1/2, LINGUISTIC_TYPE_REF,
 * CONTROLLED_VOCABULARY_REF, CVE_REF to an entry of the tier's own
 * vocabulary whose value the annotation shows, LANG_REF). It also checks
 * what ELAN relies on beyond the schema: time slots listed in time order
 * and the annotations of a tier apart from each other.
 *
 * The document is read with expat into a small tree. eaf_check returns
 * NULL for a sound document, else a new string naming the first fault.
 */
#ifndef OLHAR_TEST_EAF_CHECK_H
#define OLHAR_TEST_EAF_CHECK_H

#include <expat.h>
#include <stdlib.h>
#include <string.h>

#include "base/base.h"

/* One element of the tree: its name, attributes, text, children. */
struct eaf_node {
	char *name;
	char **attributes;          /* name, value, ..., NULL */
	struct strbuf text;
	struct eaf_node **children;
	size_t child_count;
	struct eaf_node *parent;
	unsigned long line;
};

struct eaf_tree {
	XML_Parser parser;
	struct eaf_node *root, *open;
};

static void eaf_tree_start(void *data, const XML_Char *name, const XML_Char **attributes)
{
	struct eaf_tree *tree = data;
	struct eaf_node *node = xcalloc(1, sizeof *node);
	node->name = xstrdup(name);
	size_t count = 0;
	while (attributes[count])
		count++;
	node->attributes = xcalloc(count + 1, sizeof *node->attributes);
	for (size_t i = 0; i < count; i++)
		node->attributes[i] = xstrdup(attributes[i]);
	node->line = XML_GetCurrentLineNumber(tree->parser);
	node->parent = tree->open;
	if (tree->open) {
		tree->open->children = xrealloc(tree->open->children,
						(tree->open->child_count + 1) *
							sizeof *tree->open->children);
		tree->open->children[tree->open->child_count++] = node;
	} else {
		tree->root = node;
	}
	tree->open = node;
}

static void eaf_tree_end(void *data, const XML_Char *name)
{
	(void)name;
	struct eaf_tree *tree = data;
	tree->open = tree->open->parent;
}

static void eaf_tree_text(void *data, const XML_Char *text, int length)
{
	struct eaf_tree *tree = data;
	if (tree->open)
		strbuf_append_bytes(&tree->open->text, text, (size_t)length);
}

static void eaf_node_free(struct eaf_node *node)
{
	if (node == NULL)
		return;
	for (size_t i = 0; i < node->child_count; i++)
		eaf_node_free(node->children[i]);
	for (size_t i = 0; node->attributes[i]; i++)
		free(node->attributes[i]);
	free(node->attributes);
	free(node->children);
	free(node->name);
	strbuf_free(&node->text);
	free(node);
}

/* The value of an attribute of node, or NULL. */
static const char *eaf_attribute(const struct eaf_node *node, const char *name)
{
	for (size_t i = 0; node->attributes[i]; i += 2)
		if (strcmp(node->attributes[i], name) == 0)
			return node->attributes[i + 1];
	return NULL;
}

/* The fault being reported, as "line N: <ELEMENT>: message". */
static char *eaf_fault(const struct eaf_node *node, const char *message,
		       const char *detail)
{
	struct strbuf text = {0};
	strbuf_printf(&text, "line %lu: <%s>: %s%s%s", node->line, node->name,
		      message, detail ? " " : "", detail ? detail : "");
	return strbuf_take(&text);
}

/* Checks that node's children come in the order of names (each at most
 * once when single[i]; at least once when needed[i]) and no others. */
static char *eaf_order(const struct eaf_node *node, const char *const *names,
		       const bool *single, const bool *needed, size_t count)
{
	size_t at = 0, seen[16] = {0};
	for (size_t c = 0; c < node->child_count; c++) {
		const struct eaf_node *child = node->children[c];
		size_t i = 0;
		while (i < count && strcmp(names[i], child->name) != 0)
			i++;
		if (i == count)
			return eaf_fault(child, "is not allowed in", node->name);
		if (i < at)
			return eaf_fault(child, "comes after an element the schema "
				"puts after it, in", node->name);
		at = i;
		if (++seen[i] > 1 && single[i])
			return eaf_fault(child, "is given twice in", node->name);
	}
	for (size_t i = 0; i < count; i++)
		if (needed[i] && seen[i] == 0)
			return eaf_fault(node, "lacks", names[i]);
	return NULL;
}

/* A set of names for uniqueness and references. */
struct eaf_names {
	char **names;
	const struct eaf_node **nodes;
	size_t count;
};

static const struct eaf_node *eaf_names_find(const struct eaf_names *set,
					     const char *name)
{
	for (size_t i = 0; i < set->count; i++)
		if (strcmp(set->names[i], name) == 0)
			return set->nodes[i];
	return NULL;
}

/* Adds name (node's); false when the set has it already. */
static bool eaf_names_add(struct eaf_names *set, const char *name,
			  const struct eaf_node *node)
{
	if (eaf_names_find(set, name))
		return false;
	set->names = xrealloc(set->names, (set->count + 1) * sizeof *set->names);
	set->nodes = xrealloc(set->nodes, (set->count + 1) * sizeof *set->nodes);
	set->names[set->count] = xstrdup(name);
	set->nodes[set->count++] = node;
	return true;
}

static void eaf_names_free(struct eaf_names *set)
{
	for (size_t i = 0; i < set->count; i++)
		free(set->names[i]);
	free(set->names);
	free(set->nodes);
}

/* Requires attribute name of node; adds its value to set (unique) when
 * set is not NULL. */
static char *eaf_required(const struct eaf_node *node, const char *name,
			  struct eaf_names *set)
{
	const char *value = eaf_attribute(node, name);
	if (value == NULL)
		return eaf_fault(node, "lacks the required attribute", name);
	if (set && !eaf_names_add(set, value, node))
		return eaf_fault(node, "repeats the id", value);
	return NULL;
}

/* What the check collects. */
struct eaf_ids {
	struct eaf_names slots, annotations, tiers, types, languages, vocabularies;
	long long *slot_times;
};

/* The CV_ENTRY_ML of vocabulary whose CVE_ID is id, or NULL. */
static const struct eaf_node *eaf_entry(const struct eaf_node *vocabulary,
					const char *id)
{
	for (size_t i = 0; i < vocabulary->child_count; i++) {
		const struct eaf_node *entry = vocabulary->children[i];
		const char *entry_id = eaf_attribute(entry, "CVE_ID");
		if (strcmp(entry->name, "CV_ENTRY_ML") == 0 && entry_id &&
		    strcmp(entry_id, id) == 0)
			return entry;
	}
	return NULL;
}

/* Checks one tier's annotations. */
static char *eaf_tier_check(const struct eaf_node *tier, struct eaf_ids *ids,
			    const struct eaf_node *root)
{
	char *fault = NULL;
	const char *type_name = eaf_attribute(tier, "LINGUISTIC_TYPE_REF");
	const struct eaf_node *type = eaf_names_find(&ids->types, type_name);
	if (type == NULL)
		return eaf_fault(tier, "names no LINGUISTIC_TYPE:", type_name);
	const char *cv_name = eaf_attribute(type, "CONTROLLED_VOCABULARY_REF");
	const struct eaf_node *vocabulary =
		cv_name ? eaf_names_find(&ids->vocabularies, cv_name) : NULL;
	long long previous_end = -1;
	(void)root;
	for (size_t a = 0; a < tier->child_count && !fault; a++) {
		const struct eaf_node *holder = tier->children[a];
		if (strcmp(holder->name, "ANNOTATION") != 0)
			return eaf_fault(holder, "is not allowed in", "TIER");
		if (holder->child_count != 1 ||
		    strcmp(holder->children[0]->name, "ALIGNABLE_ANNOTATION") != 0)
			return eaf_fault(holder, "must hold one ALIGNABLE_ANNOTATION",
					 NULL);
		const struct eaf_node *annotation = holder->children[0];
		if ((fault = eaf_required(annotation, "ANNOTATION_ID", &ids->annotations)) ||
		    (fault = eaf_required(annotation, "TIME_SLOT_REF1", NULL)) ||
		    (fault = eaf_required(annotation, "TIME_SLOT_REF2", NULL)))
			return fault;
		const struct eaf_node *first =
			eaf_names_find(&ids->slots, eaf_attribute(annotation, "TIME_SLOT_REF1"));
		const struct eaf_node *second =
			eaf_names_find(&ids->slots, eaf_attribute(annotation, "TIME_SLOT_REF2"));
		if (first == NULL || second == NULL)
			return eaf_fault(annotation, "refers to a time slot that is "
					 "not in TIME_ORDER", NULL);
		long long start = atoll(eaf_attribute(first, "TIME_VALUE"));
		long long end = atoll(eaf_attribute(second, "TIME_VALUE"));
		if (end < start)
			return eaf_fault(annotation, "ends before it starts", NULL);
		if (start < previous_end || (start == previous_end && start == end))
			return eaf_fault(annotation, "overlaps the annotation before "
					 "it on its tier", NULL);
		previous_end = end;
		if (annotation->child_count != 1 ||
		    strcmp(annotation->children[0]->name, "ANNOTATION_VALUE") != 0)
			return eaf_fault(annotation, "must hold one ANNOTATION_VALUE",
					 NULL);
		const char *entry_id = eaf_attribute(annotation, "CVE_REF");
		if (entry_id == NULL && vocabulary)
			return eaf_fault(annotation, "has no CVE_REF on a tier with a "
					 "vocabulary", NULL);
		if (entry_id == NULL)
			continue;
		const struct eaf_node *entry = vocabulary ? eaf_entry(vocabulary, entry_id)
							  : NULL;
		if (entry == NULL || entry->child_count == 0)
			return eaf_fault(annotation, "has a CVE_REF that is no entry "
					 "of its tier's vocabulary:", entry_id);
		const char *shown = annotation->children[0]->text.data
					    ? annotation->children[0]->text.data : "";
		const char *listed = entry->children[0]->text.data
					     ? entry->children[0]->text.data : "";
		if (strcmp(shown, listed) != 0)
			return eaf_fault(annotation, "shows a value that is not its "
					 "entry's:", shown);
	}
	return fault;
}

/* The whole check of a tree. */
static char *eaf_tree_check(const struct eaf_node *root)
{
	static const char *const top[] = {
		"LICENSE", "HEADER", "TIME_ORDER", "TIER", "LINGUISTIC_TYPE", "LOCALE",
		"LANGUAGE", "CONSTRAINT", "CONTROLLED_VOCABULARY", "LEXICON_REF",
		"REF_LINK_SET", "EXTERNAL_REF",
	};
	static const bool top_single[] = { 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
	static const bool top_needed[] = { 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
	static const char *const header[] = {
		"MEDIA_DESCRIPTOR", "LINKED_FILE_DESCRIPTOR", "PROPERTY",
	};
	static const bool none[3] = { 0, 0, 0 };
	static const char *const vocabulary[] = { "DESCRIPTION", "CV_ENTRY_ML" };
	if (strcmp(root->name, "ANNOTATION_DOCUMENT") != 0)
		return eaf_fault(root, "is not ANNOTATION_DOCUMENT", NULL);
	char *fault = NULL;
	const char *format = eaf_attribute(root, "FORMAT");
	if ((fault = eaf_required(root, "DATE", NULL)) ||
	    (fault = eaf_required(root, "AUTHOR", NULL)) ||
	    (fault = eaf_required(root, "VERSION", NULL)))
		return fault;
	if (format == NULL || strcmp(format, "3.0") != 0)
		return eaf_fault(root, "FORMAT is not 3.0", NULL);
	if ((fault = eaf_order(root, top, top_single, top_needed, 12)))
		return fault;
	struct eaf_ids ids = { 0 };
	/* First the ids that others refer to. */
	for (size_t c = 0; c < root->child_count && !fault; c++) {
		const struct eaf_node *child = root->children[c];
		if (strcmp(child->name, "HEADER") == 0) {
			const char *units = eaf_attribute(child, "TIME_UNITS");
			if (units == NULL || strcmp(units, "milliseconds") != 0)
				fault = eaf_fault(child, "TIME_UNITS is not milliseconds", NULL);
			if (!fault)
				fault = eaf_order(child, header, none, none, 3);
			for (size_t m = 0; m < child->child_count && !fault; m++)
				if (strcmp(child->children[m]->name, "MEDIA_DESCRIPTOR") == 0 &&
				    !(fault = eaf_required(child->children[m], "MEDIA_URL", NULL)))
					fault = eaf_required(child->children[m], "MIME_TYPE", NULL);
		} else if (strcmp(child->name, "TIME_ORDER") == 0) {
			long long previous = -1;
			for (size_t s = 0; s < child->child_count && !fault; s++) {
				const struct eaf_node *slot = child->children[s];
				if (strcmp(slot->name, "TIME_SLOT") != 0)
					fault = eaf_fault(slot, "is not allowed in", "TIME_ORDER");
				else if (!(fault = eaf_required(slot, "TIME_SLOT_ID", &ids.slots)) &&
					 !(fault = eaf_required(slot, "TIME_VALUE", NULL))) {
					long long time = atoll(eaf_attribute(slot, "TIME_VALUE"));
					if (time < previous)
						fault = eaf_fault(slot, "is out of time order", NULL);
					previous = time;
				}
			}
		} else if (strcmp(child->name, "LINGUISTIC_TYPE") == 0) {
			fault = eaf_required(child, "LINGUISTIC_TYPE_ID", &ids.types);
		} else if (strcmp(child->name, "LANGUAGE") == 0) {
			fault = eaf_required(child, "LANG_ID", &ids.languages);
		} else if (strcmp(child->name, "CONSTRAINT") == 0) {
			fault = eaf_required(child, "STEREOTYPE", NULL);
		} else if (strcmp(child->name, "CONTROLLED_VOCABULARY") == 0) {
			fault = eaf_required(child, "CV_ID", &ids.vocabularies);
		}
	}
	/* Then the elements that refer. */
	for (size_t c = 0; c < root->child_count && !fault; c++) {
		const struct eaf_node *child = root->children[c];
		if (strcmp(child->name, "TIER") == 0) {
			if (!(fault = eaf_required(child, "TIER_ID", &ids.tiers)) &&
			    !(fault = eaf_required(child, "LINGUISTIC_TYPE_REF", NULL)) &&
			    !(fault = eaf_required(child, "PARTICIPANT", NULL)) &&
			    !(fault = eaf_required(child, "ANNOTATOR", NULL)))
				fault = eaf_tier_check(child, &ids, root);
		} else if (strcmp(child->name, "LINGUISTIC_TYPE") == 0) {
			const char *cv = eaf_attribute(child, "CONTROLLED_VOCABULARY_REF");
			if (cv && !eaf_names_find(&ids.vocabularies, cv))
				fault = eaf_fault(child, "names no CONTROLLED_VOCABULARY:", cv);
		} else if (strcmp(child->name, "CONTROLLED_VOCABULARY") == 0) {
			fault = eaf_order(child, vocabulary, none, none, 2);
			struct eaf_names entries = { 0 };
			for (size_t e = 0; e < child->child_count && !fault; e++) {
				const struct eaf_node *entry = child->children[e];
				if (strcmp(entry->name, "DESCRIPTION") == 0) {
					const char *language = eaf_attribute(entry, "LANG_REF");
					if (language == NULL ||
					    !eaf_names_find(&ids.languages, language))
						fault = eaf_fault(entry, "names no LANGUAGE", NULL);
					continue;
				}
				if ((fault = eaf_required(entry, "CVE_ID", &entries)))
					break;
				if (entry->child_count == 0)
					fault = eaf_fault(entry, "has no CVE_VALUE", NULL);
				for (size_t v = 0; v < entry->child_count && !fault; v++) {
					const struct eaf_node *value = entry->children[v];
					const char *language = eaf_attribute(value, "LANG_REF");
					if (strcmp(value->name, "CVE_VALUE") != 0)
						fault = eaf_fault(value, "is not allowed in",
								  "CV_ENTRY_ML");
					else if (language == NULL ||
						 !eaf_names_find(&ids.languages, language))
						fault = eaf_fault(value, "names no LANGUAGE", NULL);
				}
			}
			eaf_names_free(&entries);
		}
	}
	eaf_names_free(&ids.slots);
	eaf_names_free(&ids.annotations);
	eaf_names_free(&ids.tiers);
	eaf_names_free(&ids.types);
	eaf_names_free(&ids.languages);
	eaf_names_free(&ids.vocabularies);
	return fault;
}

/* Checks the ELAN document text; NULL when sound, else the fault (a new
 * string). */
static char *eaf_check(const char *text)
{
	struct eaf_tree tree = { 0 };
	tree.parser = XML_ParserCreate(NULL);
	XML_SetUserData(tree.parser, &tree);
	XML_SetElementHandler(tree.parser, eaf_tree_start, eaf_tree_end);
	XML_SetCharacterDataHandler(tree.parser, eaf_tree_text);
	char *fault = NULL;
	if (XML_Parse(tree.parser, text, (int)strlen(text), 1) == XML_STATUS_ERROR) {
		struct strbuf message = {0};
		strbuf_printf(&message, "line %lu: not well-formed: %s",
			      (unsigned long)XML_GetCurrentLineNumber(tree.parser),
			      XML_ErrorString(XML_GetErrorCode(tree.parser)));
		fault = strbuf_take(&message);
	} else {
		fault = eaf_tree_check(tree.root);
	}
	eaf_node_free(tree.root);
	XML_ParserFree(tree.parser);
	return fault;
}

#endif
