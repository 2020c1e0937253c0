/*
 * gdl/study_texts.c: the fixed texts of a study's session pages in each
 * language olhar ships (docs/study.md, "Languages"), and reading a study's
 * own `language` and `texts`. Each text has a key (the name a study file
 * gives it in `texts = { ... }`) and the placeholders it must hold, which
 * the pages fill in ("Scene {number} of {count}").
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdl/internal.h"

/* The languages, in the order of struct text's columns. */
static const char *const language_names[GDL_STUDY_LANGUAGE_COUNT] = { "en", "pt-BR" };

/* One text: its key, its placeholders (each "{name}", separated by
 * spaces; all required, none other allowed) and its wording in each
 * language. */
struct text {
	const char *key;
	const char *placeholders;
	const char *words[GDL_STUDY_LANGUAGE_COUNT];
};

/* In the order of enum gdl_study_text. */
static const struct text texts[GDL_STUDY_TEXT_COUNT] = {
	{ "session", "{number}", { "Session {number}", "Sessão {number}" } },
	{ "needs_javascript", "",
	  { "This questionnaire needs JavaScript.",
	    "Este questionário precisa de JavaScript." } },
	{ "welcome", "", { "Welcome", "Boas-vindas" } },
	{ "start", "", { "Start", "Começar" } },
	{ "next", "", { "Next", "Avançar" } },
	{ "back", "", { "Back", "Voltar" } },
	{ "scene", "{number} {count}",
	  { "Scene {number} of {count}", "Cena {number} de {count}" } },
	{ "clip", "",
	  { "The scene that inspired the animations:",
	    "A cena que inspirou as animações:" } },
	{ "clip_alt", "", { "the scene", "a cena" } },
	{ "watch", "",
	  { "Watch each animation, as often as you like, then answer below.",
	    "Assista a cada animação quantas vezes quiser e depois responda "
	    "abaixo." } },
	{ "animation", "{label}", { "Animation {label}", "Animação {label}" } },
	{ "showing", "{label}",
	  { "Showing animation {label}", "Mostrando a animação {label}" } },
	{ "optional", "", { "(optional)", "(opcional)" } },
	{ "missing_one", "", { "1 answer still to give", "Falta 1 resposta" } },
	{ "missing_many", "{count}",
	  { "{count} answers still to give", "Faltam {count} respostas" } },
	{ "last_questions", "", { "A few last questions", "Últimas perguntas" } },
	{ "thank_you", "", { "Thank you", "Muito obrigado" } },
	{ "save_note", "",
	  { "Your answers are kept in this browser. Save them as a file and "
	    "send it to the researcher:",
	    "Suas respostas estão guardadas neste navegador. Salve-as em um "
	    "arquivo e envie-o à equipe da pesquisa:" } },
	{ "save", "", { "Save my answers", "Salvar minhas respostas" } },
	{ "saved", "",
	  { "Saved. Send the file to the researcher.",
	    "Salvo. Envie o arquivo à equipe da pesquisa." } },
	{ "play", "", { "Play", "Reproduzir" } },
	{ "pause", "", { "Pause", "Pausar" } },
	{ "frame", "", { "frame", "quadro" } },
	{ "time", "", { "time", "tempo" } },
	{ "keys", "",
	  { "Space plays and pauses; the arrows step one frame (with Shift, one "
	    "second); Home and End go to the ends.",
	    "A barra de espaço reproduz e pausa; as setas andam um quadro (com "
	    "Shift, um segundo); Home e End vão ao início e ao fim." } },
	{ "face", "", { "the character's face", "o rosto do personagem" } },
};

const char *gdl_study_language_name(int language)
{
	return language_names[language];
}

const char *gdl_study_text_key(enum gdl_study_text text)
{
	return texts[text].key;
}

const char *gdl_study_text(const struct gdl_study *study, enum gdl_study_text text)
{
	if (study->texts[text])
		return study->texts[text];
	return texts[text].words[study->language];
}

/* Reports every "{...}" of written that is not among the key's
 * placeholders, and every placeholder it lacks. */
static void check_placeholders(struct gdl_report *report, const char *path,
			       const struct text *text, const char *written)
{
	const char *allowed = text->placeholders;
	for (const char *open = strchr(written, '{'); open; open = strchr(open + 1, '{')) {
		const char *close = strchr(open, '}');
		size_t length = close ? (size_t)(close - open) + 1 : strlen(open);
		bool known = false;
		for (const char *p = strchr(allowed, '{'); close && p; p = strchr(p + 1, '{'))
			if (strncmp(p, open, length) == 0)
				known = true;
		if (known)
			continue;
		if (allowed[0])
			gdl_report_path(report, path, "unknown placeholder \"%.*s\"; "
					"this text may hold only %s, which the page "
					"fills in (as in \"%s\")",
					(int)length, open, allowed, text->words[0]);
		else
			gdl_report_path(report, path, "unknown placeholder \"%.*s\"; "
					"this text holds no placeholder (as in "
					"\"%s\")",
					(int)length, open, text->words[0]);
	}
	for (const char *p = strchr(allowed, '{'); p; p = strchr(p + 1, '{')) {
		int length = (int)(strchr(p, '}') - p) + 1;
		char needed[32];
		snprintf(needed, sizeof needed, "%.*s", length, p);
		if (strstr(written, needed) == NULL)
			gdl_report_path(report, path, "the text must hold %s, which "
					"the page fills in (as in \"%s\")",
					needed, text->words[0]);
	}
}

void gdl_read_study_language(struct gdl_report *report, const char *path,
			     const struct gdl_value *value, struct gdl_study *study)
{
	int index = 0;
	if (gdl_read_name(report, path, value, "language", language_names,
			  GDL_STUDY_LANGUAGE_COUNT, &index)) {
		study->language = index;
		study->has_language = true;
	}
}

void gdl_read_study_texts(struct gdl_report *report, const char *path,
			  const struct gdl_value *value, struct gdl_study *study)
{
	const char *keys[GDL_STUDY_TEXT_COUNT];
	for (size_t i = 0; i < GDL_STUDY_TEXT_COUNT; i++)
		keys[i] = texts[i].key;
	if (!gdl_expect_table(report, path, value,
			      "a table of texts, such as { save = \"Salvar\" }"))
		return;
	gdl_check_keys(report, path, value, keys, GDL_STUDY_TEXT_COUNT);
	for (size_t i = 0; i < GDL_STUDY_TEXT_COUNT; i++) {
		const struct gdl_value *item = gdl_table_field(value, keys[i]);
		if (item == NULL)
			continue;
		char *item_path = gdl_path_key(path, keys[i]);
		const char *written;
		if (gdl_read_text(report, item_path, item, "the text", &written)) {
			check_placeholders(report, item_path, &texts[i], written);
			study->texts[i] = xstrdup(written);
		}
		free(item_path);
	}
}
