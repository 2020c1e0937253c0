/*
 * Tests of the GDL sandbox (DESIGN.md §6): every hostile file of the
 * issue is refused with a clear error, reaches nothing outside, and (when
 * not under a sanitizer, which reserves address space of its own) is
 * refused by the CLI inside a 64 MiB address-space limit.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <lauxlib.h>
#include <lua.h>

#include "gdl/gdl.h"
#include "gdl/internal.h"
#include "tests/harness.h"

/* Loads length bytes of text named "h.gdl" and returns the problems
 * (the caller frees them); asserts that it failed. */
static struct gdl_problems refused(const char *text, size_t length)
{
	struct gdl_document document;
	struct gdl_problems problems;
	struct olhar_error err;
	assert_int_equal(gdl_load("h.gdl", text, length, 0, &document,
				  &problems, &err),
			 OLHAR_INVALID);
	assert_true(problems.count >= 1);
	/* err carries the first problem. */
	assert_string_equal(err.message, problems.messages[0]);
	assert_int_equal(err.status, OLHAR_INVALID);
	return problems;
}

/* Asserts that text is refused with first problem `first`. */
static void assert_refused(const char *text, const char *first)
{
	struct gdl_problems problems = refused(text, strlen(text));
	assert_string_equal(problems.messages[0], first);
	gdl_problems_free(&problems);
}

static const char no_library[] =
	"; GDL files are data and run with no library at all (no print, os, "
	"io, string, require, load, setmetatable, ...)";

static void test_endless_loop(void **state)
{
	(void)state;
	assert_refused("Animation = {}\nwhile true do end\n",
		       "h.gdl:2: the script ran more than 10000000 instructions "
		       "without finishing (an endless loop?); GDL files are data");
	/* Endless recursion in a tail call is a loop too. */
	assert_refused("local function f() return f() end\nreturn f()\n",
		       "h.gdl:1: the script ran more than 10000000 instructions "
		       "without finishing (an endless loop?); GDL files are data");
}

static const char memory_message[] =
	"h.gdl: the script needs more than 16 MiB of memory, the limit for a "
	"GDL file";

static void test_growing_table(void **state)
{
	(void)state;
	assert_refused("local t = {}\nlocal i = 1\n"
		       "while true do t[i] = { i } i = i + 1 end\n",
		       memory_message);
}

static void test_doubling_string(void **state)
{
	(void)state;
	assert_refused("local s = \"x\"\nwhile true do s = s .. s end\n",
		       memory_message);
}

static void test_string_rep(void **state)
{
	(void)state;
	assert_refused("Animation = { mouth = (\"x\"):rep(1e9) }\n",
		       "h.gdl:1: attempt to index a string value (constant 'x'); "
		       "strings have no methods in GDL");
}

/* Asserts that calling a standard function is refused, naming it. */
static void assert_no_global(const char *text, const char *kind,
			     const char *name)
{
	struct strbuf expected = {0};
	strbuf_printf(&expected, "h.gdl:1: attempt to %s a nil value (global "
		      "'%s')%s", kind, name, no_library);
	assert_refused(text, expected.data);
	strbuf_free(&expected);
}

static void test_standard_library_is_absent(void **state)
{
	(void)state;
	assert_no_global("os.execute(\"true\")", "index", "os");
	assert_no_global("io.open(\"x\", \"w\")", "index", "io");
	assert_no_global("require(\"os\")", "call", "require");
	assert_no_global("load(\"Animation = {}\")()", "call", "load");
	assert_no_global("dofile(\"/etc/passwd\")", "call", "dofile");
	assert_no_global("setmetatable({}, {})", "call", "setmetatable");
	assert_no_global("getmetatable(\"\")", "call", "getmetatable");
	assert_no_global("collectgarbage()", "call", "collectgarbage");
	assert_no_global("print(\"hello\")", "call", "print");
	assert_no_global("string.rep(\"x\", 10)", "index", "string");
	assert_no_global("_G.print(1)", "index", "_G");
}

static void test_nothing_outside_is_touched(void **state)
{
	(void)state;
	char *dir = scratch_dir();
	char *victim = path_join(dir, "victim");
	char *script = path_join(dir, "hostile.gdl");
	struct strbuf text = {0};
	strbuf_printf(&text,
		      "os.execute(\"touch %s\")\n"
		      "Animation = { mouth = io and io.open(\"%s\", \"w\") }\n",
		      victim, victim);
	file_write(script, text.data);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "gdl", "check", script, NULL),
			 1);
	assert_non_null(strstr(result.err, "attempt to index a nil value "
					   "(global 'os')"));
	assert_false(file_exists(victim));
	/* The second line alone: io is nil, so mouth is nil (absent). */
	strbuf_reset(&text);
	strbuf_printf(&text, "Animation = { mouth = io and io.open(\"%s\", "
		      "\"w\") }\n", victim);
	file_write(script, text.data);
	run_result_free(&result);
	assert_int_equal(run_olhar(&result, NULL, "gdl", "check", script, NULL),
			 0);
	assert_false(file_exists(victim));
	run_result_free(&result);
	strbuf_free(&text);
	scratch_remove(dir);
	free(script);
	free(victim);
	free(dir);
}

/* A lua_Writer collecting a dumped chunk. */
static int collect_dump(lua_State *L, const void *bytes, size_t size,
			void *data)
{
	(void)L;
	strbuf_append_bytes(data, bytes, size);
	return 0;
}

static void test_bytecode(void **state)
{
	(void)state;
	lua_State *L = luaL_newstate();
	assert_int_equal(luaL_loadstring(L, "Animation = {}"), LUA_OK);
	struct strbuf bytecode = {0};
	assert_int_equal(lua_dump(L, collect_dump, &bytecode, 0), 0);
	lua_close(L);
	assert_int_equal(bytecode.data[0], 0x1b);
	struct gdl_problems problems = refused(bytecode.data, bytecode.length);
	assert_string_equal(problems.messages[0],
			    "h.gdl: this is precompiled Lua (bytecode); GDL files "
			    "are loaded as text only");
	gdl_problems_free(&problems);
	strbuf_free(&bytecode);
}

static void test_deep_nesting(void **state)
{
	(void)state;
	/* Written out: the parser refuses it. */
	struct strbuf text = {0};
	strbuf_append(&text, "Animation = ");
	for (int i = 0; i < 100000; i++)
		strbuf_append_char(&text, '{');
	for (int i = 0; i < 100000; i++)
		strbuf_append_char(&text, '}');
	assert_refused(text.data, "h.gdl: syntax error: C stack overflow (tables "
				  "or expressions nested too deeply)");
	strbuf_free(&text);
	/* Built at run time: the copy stops at the depth limit. */
	struct gdl_problems problems = refused(
		"local t = {}\nfor i = 1, 100000 do t = { t } end\nAnimation = t\n",
		strlen("local t = {}\nfor i = 1, 100000 do t = { t } end\n"
		       "Animation = t\n"));
	assert_string_equal(problems.messages[0],
			    "h.gdl: tables are nested deeper than 32 levels");
	gdl_problems_free(&problems);
	/* A table holding itself is as deep as it gets. */
	assert_refused("local t = {}\nt[1] = t\nStoryboard = t\n",
		       "h.gdl: tables are nested deeper than 32 levels");
}

static void test_ten_megabytes(void **state)
{
	(void)state;
	size_t size = 10u * 1024u * 1024u;
	char *text = xmalloc(size + 1);
	memset(text, ' ', size);
	memcpy(text, "Animation = {", 13);
	text[size - 1] = '}';
	text[size] = '\0';
	struct gdl_problems problems = refused(text, size);
	assert_string_equal(problems.messages[0],
			    "h.gdl: the file has 10485760 bytes; a GDL file may "
			    "have at most 1048576 (1 MiB)");
	gdl_problems_free(&problems);
	/* From a file, and through the CLI. */
	char *dir = scratch_dir();
	char *path = path_join(dir, "big.gdl");
	file_write(path, text);
	struct gdl_document document;
	struct olhar_error err;
	assert_int_equal(gdl_load_file(path, 0, &document, &problems, &err),
			 OLHAR_INVALID);
	assert_int_equal(problems.count, 1);
	struct strbuf expected = {0};
	strbuf_printf(&expected, "%s: the file has more than 1048576 bytes; a "
		      "GDL file may have at most 1048576 (1 MiB)", path);
	assert_string_equal(problems.messages[0], expected.data);
	gdl_problems_free(&problems);
	struct run_result result;
	assert_int_equal(run_olhar(&result, NULL, "gdl", "check", path, NULL), 1);
	strbuf_append_char(&expected, '\n');
	assert_true(strncmp(result.err, expected.data, expected.length) == 0);
	run_result_free(&result);
	strbuf_free(&expected);
	scratch_remove(dir);
	free(path);
	free(dir);
	free(text);
}

static void test_nul_bytes(void **state)
{
	(void)state;
	static const char text[] = "Animation = {\n  mouth = \"no\0ne\",\n}\n";
	struct gdl_problems problems = refused(text, sizeof text - 1);
	assert_string_equal(problems.messages[0],
			    "h.gdl:2: the file holds a NUL byte; GDL files are "
			    "text");
	gdl_problems_free(&problems);
	/* A NUL made by an escape is refused as a value. */
	assert_refused("Animation = { mouth = \"no\\0ne\" }",
		       "h.gdl: Animation.mouth: a string holding a NUL byte is "
		       "not allowed in GDL, which holds only tables, strings, "
		       "numbers and booleans; expected a mouth (\"none\", "
		       "\"talking\" or \"smile\")");
}

static void test_invalid_utf8(void **state)
{
	(void)state;
	assert_refused("Storyboard = {\n  { \"tri\xC0ste\", 10 },\n}\n",
		       "h.gdl:2: the line is not valid UTF-8; GDL files are "
		       "UTF-8 text");
	assert_refused("Storyboard = { { \"tri\\xffste\", 10 } }",
		       "h.gdl: Storyboard[1]: an action starts with an "
		       "affective state's or a behaviour's name, such as "
		       "{ \"sad\", 1000 }");
	assert_refused("Animation = { mouth = \"\\xed\\xa0\\x80\" }",
		       "h.gdl: Animation.mouth: a string that is not valid UTF-8 "
		       "is not allowed in GDL, which holds only tables, strings, "
		       "numbers and booleans; expected a mouth (\"none\", "
		       "\"talking\" or \"smile\")");
	/* Valid UTF-8 is kept as it is. */
	struct gdl_document document;
	struct gdl_problems problems;
	struct olhar_error err;
	const char *text = "Storyboard = { { \"Arrogância\", 10 } }";
	assert_int_equal(gdl_load("h.gdl", text, strlen(text), 0, &document,
				  &problems, &err),
			 OLHAR_OK);
	assert_string_equal(document.storyboard.actions[0].state, "Arrogância");
	gdl_document_free(&document);
}

static void test_function_value(void **state)
{
	(void)state;
	assert_refused("Animation = { head = { pitch = function() end } }",
		       "h.gdl: Animation.head.pitch: a function is not allowed in "
		       "GDL, which holds only tables, strings, numbers and "
		       "booleans; expected intensity (a number)");
	assert_refused("Animation = function() end",
		       "h.gdl: Animation: a function is not allowed in GDL, which "
		       "holds only tables, strings, numbers and booleans; "
		       "expected a table");
	assert_refused("Animation = { [{}] = 1 }",
		       "h.gdl: Animation: unexpected key a table used as a key; "
		       "allowed keys: eyebrows, eyelids, eyeballs, head, mouth");
}

static void test_userdata_value(void **state)
{
	(void)state;
	/* No GDL chunk can make a userdata; push one from C into the copy
	 * the loader uses, inside a table, and validate the result. */
	lua_State *L = luaL_newstate();
	lua_newtable(L);
	lua_newtable(L);
	lua_newuserdatauv(L, 16, 0);
	lua_setfield(L, -2, "yaw");
	lua_setfield(L, -2, "head");
	struct gdl_value value;
	struct gdl_run run;
	memset(&run, 0, sizeof run);
	assert_int_equal(gdl_copy_lua_value(L, -1, &value, &run), OLHAR_OK);
	lua_close(L);
	const struct gdl_value *head = gdl_table_field(&value, "head");
	assert_non_null(head);
	const struct gdl_value *yaw = gdl_table_field(head, "yaw");
	assert_int_equal(yaw->type, GDL_VALUE_REFUSED);
	assert_string_equal(yaw->string, "a userdata");
	struct gdl_problems problems = { 0, NULL };
	struct gdl_report report = { "h.gdl", &problems };
	struct gdl_expression expression;
	gdl_validate_expression(&value, &report, &expression);
	assert_int_equal(problems.count, 1);
	assert_string_equal(problems.messages[0],
			    "h.gdl: Animation.head.yaw: a userdata is not allowed "
			    "in GDL, which holds only tables, strings, numbers and "
			    "booleans; expected intensity (a number)");
	gdl_problems_free(&problems);
	gdl_value_clear(&value);
}

static void test_animation_twice_or_never(void **state)
{
	(void)state;
	assert_refused("Animation = { mouth = \"none\" }\n\n"
		       "Animation = { mouth = \"smile\" }\n",
		       "h.gdl:3: Animation is assigned again (first at line 1); "
		       "a GDL file assigns it once");
	assert_refused("for i = 1, 2 do\n  Animation = {}\nend\n",
		       "h.gdl:2: Animation is assigned again (first at line 2); "
		       "a GDL file assigns it once");
	assert_refused("local Animation = {}\n",
		       "h.gdl: assigns none of Animation, Storyboard or Face; a "
		       "GDL file assigns one of them");
	assert_refused("", "h.gdl: assigns none of Animation, Storyboard or "
			   "Face; a GDL file assigns one of them");
	assert_refused("Animation = nil",
		       "h.gdl: Animation: expected a table, found nil");
}

static void test_expression_and_storyboard(void **state)
{
	(void)state;
	assert_refused("Animation = {}\nStoryboard = { { \"sad\", 10 } }\n",
		       "h.gdl: assigns both Animation and Storyboard; a GDL file "
		       "is one expression, one storyboard or one face profile");
	assert_refused("Animation = {}\nStoryboard = {}\nFace = {}\n",
		       "h.gdl: assigns all of Animation, Storyboard and Face; a GDL "
		       "file is one expression, one storyboard or one face profile");
}

static void test_values_beyond_the_limit(void **state)
{
	(void)state;
	assert_refused("local t = {}\nfor i = 1, 70000 do t[i] = i end\n"
		       "Storyboard = t\n",
		       "h.gdl: the file's values are more than 65536");
}

#if !defined(__SANITIZE_ADDRESS__)
/* Writes text to a scratch file and runs `olhar gdl check` on it with its
 * address space limited to 64 MiB; returns the exit status. */
static int check_within_64_mib(const char *dir, const char *text)
{
	char *path = path_join(dir, "limited.gdl");
	file_write(path, text);
	int status = shell(NULL, "ulimit -v 65536 && exec '%s' gdl check '%s' "
			   ">/dev/null 2>&1", olhar_binary(), path);
	free(path);
	return status;
}
#endif

static void test_cli_stays_within_64_mib(void **state)
{
	(void)state;
#if defined(__SANITIZE_ADDRESS__)
	skip();
#else
	char *dir = scratch_dir();
	static const char *const hostile[] = {
		"while true do end",
		"local t = {} local i = 1 while true do t[i] = i i = i + 1 end",
		"local s = \"x\" while true do s = s .. s end",
		"local t = {} for i = 1, 100000 do t = { t } end Animation = t",
		"local t = {} for i = 1, 70000 do t[i] = { i, i } end "
		"Storyboard = t",
	};
	for (size_t i = 0; i < sizeof hostile / sizeof hostile[0]; i++)
		assert_int_equal(check_within_64_mib(dir, hostile[i]), 1);
	/* A valid file passes under the same limit. */
	assert_int_equal(check_within_64_mib(dir, "Animation = {}"), 0);
	scratch_remove(dir);
	free(dir);
#endif
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_endless_loop),
		cmocka_unit_test(test_growing_table),
		cmocka_unit_test(test_doubling_string),
		cmocka_unit_test(test_string_rep),
		cmocka_unit_test(test_standard_library_is_absent),
		cmocka_unit_test(test_nothing_outside_is_touched),
		cmocka_unit_test(test_bytecode),
		cmocka_unit_test(test_deep_nesting),
		cmocka_unit_test(test_ten_megabytes),
		cmocka_unit_test(test_nul_bytes),
		cmocka_unit_test(test_invalid_utf8),
		cmocka_unit_test(test_function_value),
		cmocka_unit_test(test_userdata_value),
		cmocka_unit_test(test_animation_twice_or_never),
		cmocka_unit_test(test_expression_and_storyboard),
		cmocka_unit_test(test_values_beyond_the_limit),
		cmocka_unit_test(test_cli_stays_within_64_mib),
	};
	return cmocka_run_group_tests_name("gdl sandbox", tests, NULL, NULL);
}
