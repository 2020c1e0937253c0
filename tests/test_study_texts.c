/*
 * The fixed texts of a study's session pages (docs/study.md, "Languages"):
 * English by default, Brazilian Portuguese with language = "pt-BR"
 * (examples/study/tese.gdl), a study's own texts over its language's,
 * every text escaped into the page, unknown languages, keys and
 * placeholders refused at their key paths, the canonical text keeping
 * them, and the documentation's table the catalogue's own. The pages in a
 * browser: tests/test_study_browser.c.
 */
#define _XOPEN_SOURCE 700
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/base.h"
#include "gdl/gdl.h"
#include "tests/harness.h"

/* The number of times needle occurs in text. */
static size_t occurrences(const char *text, const char *needle)
{
	size_t count = 0;
	for (const char *at = strstr(text, needle); at; at = strstr(at + 1, needle))
		count++;
	return count;
}

/* Makes the study at path into folder/ with its own database under dir;
 * returns session-01.html's text (caller frees). */
static char *make_first_page(const char *dir, const char *path, const char *name)
{
	char *db = path_join(dir, "olhar.db"), *folder = path_join(dir, name);
	struct run_result run;
	if (run_olhar(&run, NULL, "--db", db, "study", "make", path, "-o", folder, NULL) != 0)
		fail_msg("study make %s failed: %s", path, run.err);
	run_result_free(&run);
	char *page_path = path_join(folder, "session-01.html");
	char *page = file_read(page_path);
	free(page_path);
	free(folder);
	free(db);
	return page;
}

/* Writes a small study of one scene to dir/NAME.gdl with `extra` among
 * its keys; returns its path (caller frees). */
static char *small_study(const char *dir, const char *name, const char *extra)
{
	char *boards_relative = source_path("examples/storyboards");
	char *gdl_relative = source_path("examples/gdl");
	char *boards = realpath(boards_relative, NULL), *gdl = realpath(gdl_relative, NULL);
	struct strbuf text = { 0 }, file = { 0 };
	strbuf_printf(&text,
		      "Study = {\n"
		      "  name = \"%s\", title = \"T <b>&amp;\", gdl_dir = \"%s\",\n"
		      "%s"
		      "  scenes = { { name = \"anger\", storyboard = \"%s/anger.gdl\" } },\n"
		      "  conditions = { { name = \"lee\", gaze = \"default\" },\n"
		      "    { name = \"behaviour\", gaze = \"behaviour\" } },\n"
		      "  questions = {\n"
		      "    { id = \"which\", kind = \"choice\", text = \"Which?\" },\n"
		      "  },\n"
		      "  design = { sessions = 2 },\n"
		      "}\n",
		      name, gdl, extra, boards);
	strbuf_printf(&file, "%s/%s.gdl", dir, name);
	file_write(file.data, text.data);
	strbuf_free(&text);
	free(boards);
	free(gdl);
	free(boards_relative);
	free(gdl_relative);
	return strbuf_take(&file);
}

/* The thesis' study in Portuguese: the page's language, its header, the
 * player's controls and every fixed text are pt-BR; no English one is
 * left. */
static void test_portuguese_pages(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *example = source_path("examples/study/tese.gdl");
	char *page = make_first_page(dir, example, "estudo");
	assert_non_null(strstr(page, "<html xmlns=\"http://www.w3.org/1999/xhtml\" "
				     "lang=\"pt-BR\">\n"));
	assert_non_null(strstr(page, "<title>Como a personagem se sente?, Sessão 1</title>\n"));
	assert_non_null(strstr(page, "<header><h1>Como a personagem se sente?</h1>"
				     "<p>Sessão 1</p></header>\n"));
	assert_non_null(strstr(page, "<svg id=\"face\" xmlns=\"http://www.w3.org/2000/svg\" "
				     "viewBox=\"-200 -235 400 470\" width=\"400\" height=\"470\" "
				     "role=\"img\" aria-label=\"o rosto do personagem\">\n"));
	assert_non_null(strstr(page, "<button id=\"play\" type=\"button\" "
				     "data-play=\"Reproduzir\" data-pause=\"Pausar\">"
				     "Reproduzir</button>\n"));
	assert_non_null(strstr(page, "aria-label=\"quadro\"/>\n"));
	assert_non_null(strstr(page, "<dt>quadro</dt><dd id=\"frame-readout\">0</dd>\n"
				     "<dt>tempo</dt><dd id=\"time-readout\">0:00.000</dd>\n"
				     "</dl>\n<p class=\"keys\">A barra de espaço reproduz e "
				     "pausa; as setas andam um quadro (com Shift, um segundo); "
				     "Home e End vão ao início e ao fim.</p>\n"));
	assert_non_null(strstr(page, "<noscript><p>Este questionário precisa de "
				     "JavaScript.</p></noscript>\n"));
	assert_non_null(strstr(page,
		"\"texts\":{\"session\":\"Sessão {number}\",\"needs_javascript\":\"Este "
		"questionário precisa de JavaScript.\",\"welcome\":\"Boas-vindas\",\"start\":"
		"\"Começar\",\"next\":\"Avançar\",\"back\":\"Voltar\",\"scene\":\"Cena {number} "
		"de {count}\",\"clip\":\"A cena que inspirou as animações:\",\"clip_alt\":\"a "
		"cena\",\"watch\":\"Assista a cada animação quantas vezes quiser e depois "
		"responda abaixo.\",\"animation\":\"Animação {label}\",\"showing\":\"Mostrando "
		"a animação {label}\",\"optional\":\"(opcional)\",\"missing_one\":\"Falta 1 "
		"resposta\",\"missing_many\":\"Faltam {count} respostas\",\"last_questions\":"
		"\"Últimas perguntas\",\"thank_you\":\"Muito obrigado\",\"save_note\":\"Suas "
		"respostas estão guardadas neste navegador. Salve-as em um arquivo e envie-o "
		"à equipe da pesquisa:\",\"save\":\"Salvar minhas respostas\",\"saved\":\"Salvo. "
		"Envie o arquivo à equipe da pesquisa.\",\"play\":\"Reproduzir\",\"pause\":"
		"\"Pausar\",\"frame\":\"quadro\",\"time\":\"tempo\",\"keys\":\"A barra de espaço "
		"reproduz e pausa; as setas andam um quadro (com Shift, um segundo); Home e End "
		"vão ao início e ao fim.\",\"face\":\"o rosto do personagem\"},\n"));
	/* The script says nothing of its own: every text is the study's. */
	static const char *const english[] = {
		"Save my answers", "Watch each animation", "Session 1", ">Play<",
		"'Animation '", "'Scene '", "still to give", "Welcome", "'Next'",
		"'Back'", "A few last questions", "Thank you", "the researcher",
		"The scene that inspired", "needs JavaScript",
	};
	for (size_t i = 0; i < sizeof english / sizeof english[0]; i++)
		if (strstr(page, english[i]))
			fail_msg("the pt-BR page holds the English \"%s\"", english[i]);
	/* The index is the researcher's, in English. */
	char *index_path = path_join(dir, "estudo/index.html");
	char *index = file_read(index_path);
	assert_non_null(strstr(index, "lang=\"en\">\n"));
	assert_non_null(strstr(index, "<a href=\"session-21.html\">Session 21</a>"));
	free(index);
	free(index_path);
	free(page);
	free(example);
	scratch_remove(dir);
	free(dir);
}

/* Without a language the texts are English; the thesis' own study's
 * pages say so as before. */
static void test_english_by_default(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *path = small_study(dir, "plain", "");
	char *page = make_first_page(dir, path, "pages");
	assert_non_null(strstr(page, "lang=\"en\">\n"));
	assert_non_null(strstr(page, "<p>Session 1</p></header>\n"));
	assert_non_null(strstr(page, "<button id=\"play\" type=\"button\" data-play=\"Play\" "
				     "data-pause=\"Pause\">Play</button>\n"));
	assert_non_null(strstr(page, "\"save\":\"Save my answers\""));
	assert_non_null(strstr(page, "\"watch\":\"Watch each animation, as often as you "
				     "like, then answer below.\""));
	assert_non_null(strstr(page, "<noscript><p>This questionnaire needs JavaScript."
				     "</p></noscript>\n"));
	free(page);
	free(path);
	scratch_remove(dir);
	free(dir);
}

/* A study's own texts win over its language's, any language, and come
 * into the page as text: escaped in the markup, JSON strings in the
 * script, so a study file cannot put markup or script into the pages. */
static void test_own_texts_escaped(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *path = small_study(dir, "own",
				 "  language = \"pt-BR\",\n"
				 "  texts = {\n"
				 "    session = \"Сессия {number} </p><script>alert(1)</script>\",\n"
				 "    save = \"保存 \\\"</script><b>&\",\n"
				 "    play = \"Tocar\\\" onclick=\\\"x()\",\n"
				 "    needs_javascript = \"<i>JS</i> & co\",\n"
				 "  },\n");
	char *page = make_first_page(dir, path, "pages");
	assert_non_null(strstr(page, "<title>T &lt;b&gt;&amp;amp;, Сессия 1 &lt;/p&gt;"
				     "&lt;script&gt;alert(1)&lt;/script&gt;</title>\n"));
	assert_non_null(strstr(page, "<p>Сессия 1 &lt;/p&gt;&lt;script&gt;alert(1)"
				     "&lt;/script&gt;</p></header>\n"));
	assert_non_null(strstr(page, "<button id=\"play\" type=\"button\" "
				     "data-play=\"Tocar&quot; onclick=&quot;x()\" "
				     "data-pause=\"Pausar\">Tocar&quot; onclick=&quot;x()"
				     "</button>\n"));
	assert_non_null(strstr(page, "<noscript><p>&lt;i&gt;JS&lt;/i&gt; &amp; co</p>"
				     "</noscript>\n"));
	assert_non_null(strstr(page, "\"session\":\"Сессия {number} \\u003c/p\\u003e"
				     "\\u003cscript\\u003ealert(1)\\u003c/script\\u003e\""));
	assert_non_null(strstr(page, "\"save\":\"保存 \\\"\\u003c/script\\u003e"
				     "\\u003cb\\u003e\\u0026\""));
	/* The others stay Portuguese. */
	assert_non_null(strstr(page, "\"watch\":\"Assista a cada animação"));
	/* Only the page's own three scripts open and close. */
	assert_int_equal(occurrences(page, "<script>"), 3);
	assert_int_equal(occurrences(page, "</script>"), 3);
	free(page);
	free(path);
	scratch_remove(dir);
	free(dir);
}

/* An unknown language, key or placeholder is refused at its key path
 * with what is allowed, and nothing is made. */
static void test_refused(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *path = small_study(dir, "bad",
				 "  language = \"pt-br\",\n"
				 "  texts = {\n"
				 "    sav = \"Salvar\",\n"
				 "    animation = \"Animação {lable}\",\n"
				 "    scene = \"Cena {number}\",\n"
				 "    welcome = \"Olá {name}\",\n"
				 "    back = 3,\n"
				 "  },\n");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "gdl", "check", path, NULL), 1);
	struct strbuf expected = { 0 };
	static const char template[] =
		"@: Study.language: unknown language \"pt-br\"; allowed: \"en\" or "
		"\"pt-BR\"; did you mean 'pt-BR'?\n"
		"@: Study.texts: unknown key \"sav\"; allowed keys: session, "
		"needs_javascript, welcome, start, next, back, scene, clip, clip_alt, "
		"watch, animation, showing, optional, missing_one, missing_many, "
		"last_questions, thank_you, save_note, save, saved, play, pause, frame, "
		"time, keys, face; did you mean 'save_note'?\n"
		"@: Study.texts.welcome: unknown placeholder \"{name}\"; this text holds "
		"no placeholder (as in \"Welcome\")\n"
		"@: Study.texts.back: expected the text (a string), found 3\n"
		"@: Study.texts.scene: the text must hold {count}, which the page fills "
		"in (as in \"Scene {number} of {count}\")\n"
		"@: Study.texts.animation: unknown placeholder \"{lable}\"; this text may "
		"hold only {label}, which the page fills in (as in \"Animation {label}\")\n"
		"@: Study.texts.animation: the text must hold {label}, which the page "
		"fills in (as in \"Animation {label}\")\n"
		"olhar: gdl check: 1 of 1 file failed\n";
	for (const char *c = template; *c; c++)
		if (*c == '@')
			strbuf_append(&expected, path);
		else
			strbuf_append_char(&expected, *c);
	assert_string_equal(run.err, expected.data);
	run_result_free(&run);
	char *db = path_join(dir, "olhar.db"), *out = path_join(dir, "pages");
	assert_int_equal(run_olhar(&run, NULL, "--db", db, "study", "make", path, "-o", out,
				   NULL),
			 1);
	assert_non_null(strstr(run.err, "Study.language: unknown language \"pt-br\""));
	assert_false(file_exists(out));
	assert_false(file_exists(db));
	run_result_free(&run);
	strbuf_free(&expected);
	free(db);
	free(out);
	free(path);
	scratch_remove(dir);
	free(dir);
}

/* The canonical text keeps the language and the study's own texts (in
 * the catalogue's order) and loads to itself. */
static void test_canonical(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *path = small_study(dir, "canon",
				 "  texts = { save = \"Enviar\", back = \"Atrás\" },\n"
				 "  language = \"pt-BR\",\n");
	struct run_result run;
	assert_int_equal(run_olhar(&run, NULL, "gdl", "fmt", path, NULL), 0);
	assert_non_null(strstr(run.out, "  title = \"T <b>&amp;\",\n"
					"  language = \"pt-BR\",\n"
					"  texts = {\n"
					"    back = \"Atrás\",\n"
					"    save = \"Enviar\",\n"
					"  },\n"));
	char *once = path_join(dir, "once.gdl");
	file_write(once, run.out);
	char *first = run.out;
	run.out = NULL;
	run_result_free(&run);
	assert_int_equal(run_olhar(&run, NULL, "gdl", "fmt", once, NULL), 0);
	assert_string_equal(run.out, first);
	run_result_free(&run);
	/* A study without them writes neither. */
	char *plain = small_study(dir, "plain", "");
	assert_int_equal(run_olhar(&run, NULL, "gdl", "fmt", plain, NULL), 0);
	assert_null(strstr(run.out, "language"));
	assert_null(strstr(run.out, "texts"));
	run_result_free(&run);
	free(plain);
	free(first);
	free(once);
	free(path);
	scratch_remove(dir);
	free(dir);
}

/* docs/study.md's table of the texts is the catalogue: every key with its
 * English and Portuguese wording and its placeholders. */
static void test_documented(void **state)
{
	(void)state;
	char *doc_path = source_path("docs/study.md");
	char *doc = file_read(doc_path);
	struct gdl_study english = { .language = 0 }, portuguese = { .language = 1 };
	assert_string_equal(gdl_study_language_name(0), "en");
	assert_string_equal(gdl_study_language_name(1), "pt-BR");
	for (int i = 0; i < GDL_STUDY_TEXT_COUNT; i++) {
		const char *en = gdl_study_text(&english, (enum gdl_study_text)i);
		struct strbuf row = { 0 };
		strbuf_printf(&row, "| `%s` | %s | %s |", gdl_study_text_key((enum gdl_study_text)i),
			      en, gdl_study_text(&portuguese, (enum gdl_study_text)i));
		for (const char *open = strchr(en, '{'); open; open = strchr(open + 1, '{'))
			strbuf_printf(&row, " `%.*s`", (int)(strchr(open, '}') - open) + 1, open);
		strbuf_append(&row, " |\n");
		if (strstr(doc, row.data) == NULL)
			fail_msg("docs/study.md lacks the row\n%s", row.data);
		strbuf_free(&row);
	}
	free(doc);
	free(doc_path);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_portuguese_pages),
		cmocka_unit_test(test_english_by_default),
		cmocka_unit_test(test_own_texts_escaped),
		cmocka_unit_test(test_refused),
		cmocka_unit_test(test_canonical),
		cmocka_unit_test(test_documented),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
