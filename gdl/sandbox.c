/*
 * gdl/sandbox.c: runs a GDL chunk where it can do no harm (DESIGN.md §6)
 * and copies what it assigned into C.
 *
 * Every file gets a fresh lua_State whose allocator refuses to hold more
 * than GDL_MEMORY_LIMIT bytes and whose count hook stops the chunk after
 * GDL_INSTRUCTION_BUDGET instructions. No library is opened, not even the
 * base library or string (whose metatable would give every string `rep`).
 * The chunk is loaded as text only and its _ENV is an empty proxy table:
 * reading a global looks in a private store, and assigning one goes
 * through a C __newindex that counts the assignments (so `Animation`
 * assigned twice is seen) before storing the value. The chunk cannot
 * reach that metatable: getmetatable does not exist here.
 *
 * After the chunk has run, the stored values are read with raw accesses
 * only (lua_rawgeti, lua_rawget, lua_next), inside the same protected call,
 * and copied into struct gdl_value trees before the state is closed.
 */
#include <lauxlib.h>
#include <lua.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdl/internal.h"

static const char *const global_names[GDL_GLOBAL_COUNT] = {
	"Animation", "Storyboard", "Face",
};

/* Returns the global's name. */
const char *gdl_global_name(enum gdl_global global)
{
	return global_names[global];
}

/* Everything one run needs, reachable from the allocator's user data. */
struct sandbox {
	size_t used;               /* bytes the state holds now */
	bool budget_exceeded;      /* the count hook stopped the chunk */
	int budget_line;
	const char *text;
	size_t length;
	struct gdl_run *run;
	size_t values_copied;
	int load_status;           /* what luaL_loadbufferx returned */
	enum { PHASE_LOADING, PHASE_RUNNING, PHASE_READING } phase;
};

/*
 * The state's allocator: realloc, refusing any growth past the memory
 * limit (Lua then raises "not enough memory", which the pcall catches).
 */
static void *sandbox_alloc(void *data, void *pointer, size_t old_size,
			   size_t new_size)
{
	struct sandbox *box = data;
	size_t old = pointer ? old_size : 0;
	if (new_size == 0) {
		free(pointer);
		box->used -= old;
		return NULL;
	}
	if (new_size > old && box->used - old + new_size > GDL_MEMORY_LIMIT)
		return NULL;
	void *grown = realloc(pointer, new_size);
	if (grown == NULL)
		return NULL;
	box->used = box->used - old + new_size;
	return grown;
}

/* Returns the sandbox of a state (its allocator's user data). */
static struct sandbox *sandbox_of(lua_State *L)
{
	void *data = NULL;
	lua_getallocf(L, &data);
	return data;
}

/* The line the Lua function at stack level `level` is running; 0 if
 * unknown. */
static int current_line(lua_State *L, int level)
{
	lua_Debug where;
	if (lua_getstack(L, level, &where) && lua_getinfo(L, "l", &where))
		return where.currentline > 0 ? where.currentline : 0;
	return 0;
}

/* The count hook: called once the budget of instructions is spent; stops
 * the chunk with an error. */
static void budget_hook(lua_State *L, lua_Debug *event)
{
	(void)event;
	struct sandbox *box = sandbox_of(L);
	box->budget_exceeded = true;
	box->budget_line = current_line(L, 0);
	lua_pushliteral(L, "instruction budget spent");
	lua_error(L);
}

/* Records an assignment to a global that GDL does not know. */
static void record_unknown_global(struct gdl_run *run, lua_State *L, int line)
{
	if (run->unknown_count < GDL_UNKNOWN_GLOBALS_KEPT) {
		char *name = run->unknown_names[run->unknown_count];
		if (lua_type(L, 2) == LUA_TSTRING)
			snprintf(name, sizeof run->unknown_names[0], "%s",
				 lua_tostring(L, 2));
		else
			snprintf(name, sizeof run->unknown_names[0], "(a %s key)",
				 luaL_typename(L, 2));
		run->unknown_lines[run->unknown_count] = line;
	}
	run->unknown_count++;
}

/*
 * _ENV's __newindex(proxy, key, value): counts the assignment (with its
 * line) and stores the value in the private store (upvalue 1).
 */
static int environment_assign(lua_State *L)
{
	struct sandbox *box = sandbox_of(L);
	struct gdl_run *run = box->run;
	int line = current_line(L, 1);
	int global = -1;
	if (lua_type(L, 2) == LUA_TSTRING) {
		const char *name = lua_tostring(L, 2);
		for (int i = 0; i < GDL_GLOBAL_COUNT; i++)
			if (strcmp(name, global_names[i]) == 0)
				global = i;
	}
	if (global >= 0) {
		run->assignments[global]++;
		if (run->assignments[global] == 1)
			run->first_line[global] = line;
		else if (run->assignments[global] == 2)
			run->second_line[global] = line;
	} else {
		record_unknown_global(run, L, line);
	}
	if (lua_isnil(L, 2))
		return 0;
	lua_pushvalue(L, 2);
	lua_pushvalue(L, 3);
	lua_rawset(L, lua_upvalueindex(1));
	return 0;
}

/* _ENV's __index(proxy, key): reads the private store (upvalue 1). */
static int environment_read(lua_State *L)
{
	lua_pushvalue(L, 2);
	lua_rawget(L, lua_upvalueindex(1));
	return 1;
}

/* Marks out as refused, saying why (reason is a constant string). */
static void refuse(struct gdl_value *out, const char *reason)
{
	out->type = GDL_VALUE_REFUSED;
	out->string = xstrdup(reason);
	out->string_length = strlen(reason);
}

/* Copies any value (declared here: tables recurse through it). */
static void copy_value(lua_State *L, int index, struct gdl_value *out,
		       int depth, struct sandbox *box);

/* Copies the string at index, refusing long, NUL-holding or invalid
 * UTF-8 ones. */
static void copy_string(lua_State *L, int index, struct gdl_value *out)
{
	size_t length = 0;
	const char *text = lua_tolstring(L, index, &length);
	if (length > GDL_MAX_STRING) {
		refuse(out, "a string longer than 1024 bytes");
	} else if (memchr(text, '\0', length) != NULL) {
		refuse(out, "a string holding a NUL byte");
	} else if (!utf8_valid(text, length)) {
		refuse(out, "a string that is not valid UTF-8");
	} else {
		out->type = GDL_VALUE_STRING;
		out->string = xmalloc(length + 1);
		memcpy(out->string, text, length + 1);
		out->string_length = length;
	}
}

/* Orders table keys: booleans, then numbers, then strings, then refused
 * keys, each group by value. */
static int key_rank(const struct gdl_value *key)
{
	switch (key->type) {
	case GDL_VALUE_BOOLEAN:
		return 0;
	case GDL_VALUE_NUMBER:
		return 1;
	case GDL_VALUE_STRING:
		return 2;
	default:
		return 3;
	}
}

/* qsort comparison of two entries by key. */
static int entry_compare(const void *left, const void *right)
{
	const struct gdl_value *a = &((const struct gdl_entry *)left)->key;
	const struct gdl_value *b = &((const struct gdl_entry *)right)->key;
	int rank_a = key_rank(a), rank_b = key_rank(b);
	if (rank_a != rank_b)
		return rank_a - rank_b;
	switch (a->type) {
	case GDL_VALUE_BOOLEAN:
		return (int)a->boolean - (int)b->boolean;
	case GDL_VALUE_NUMBER:
		return (a->number > b->number) - (a->number < b->number);
	case GDL_VALUE_STRING:
		return strcmp(a->string, b->string);
	default:
		return 0;
	}
}

/* Copies a table key (at index) into out: tables and other non-data keys
 * are refused. */
static void copy_key(lua_State *L, int index, struct gdl_value *out,
		     struct sandbox *box)
{
	if (lua_type(L, index) == LUA_TTABLE)
		refuse(out, "a table used as a key");
	else
		copy_value(L, index, out, GDL_MAX_DEPTH, box);
}

/*
 * Copies the table at index. The entries are allocated (zeroed) before
 * they are filled, so that whatever an error leaves half-built can still
 * be freed by gdl_value_clear.
 */
static void copy_table(lua_State *L, int index, struct gdl_value *out,
		       int depth, struct sandbox *box)
{
	if (depth >= GDL_MAX_DEPTH) {
		box->run->too_deep = true;
		refuse(out, "a table nested deeper than 32 levels");
		return;
	}
	luaL_checkstack(L, 4, "GDL tables nested too deep");
	index = lua_absindex(L, index);
	size_t total = 0;
	lua_pushnil(L);
	while (lua_next(L, index) != 0) {
		lua_pop(L, 1);
		total++;
	}
	if (box->values_copied + 2 * total > GDL_MAX_VALUES) {
		box->run->too_many = true;
		refuse(out, "a table with too many values");
		return;
	}
	box->values_copied += 2 * total;
	out->type = GDL_VALUE_TABLE;
	out->entries = xcalloc(total, sizeof *out->entries);
	out->count = total;
	size_t filled = 0;
	for (size_t i = 1; i <= total; i++) {
		lua_rawgeti(L, index, (lua_Integer)i);
		if (lua_isnil(L, -1)) {
			lua_pop(L, 1);
			break;
		}
		struct gdl_entry *entry = &out->entries[filled++];
		entry->key.type = GDL_VALUE_NUMBER;
		entry->key.number = (double)i;
		entry->key.integer = true;
		copy_value(L, -1, &entry->value, depth + 1, box);
		lua_pop(L, 1);
	}
	size_t sequence = filled;
	lua_pushnil(L);
	while (lua_next(L, index) != 0) {
		if (filled >= total) {
			lua_pop(L, 2);
			break;
		}
		if (lua_isinteger(L, -2) && lua_tointeger(L, -2) >= 1 &&
		    (size_t)lua_tointeger(L, -2) <= sequence) {
			lua_pop(L, 1);
			continue;
		}
		struct gdl_entry *entry = &out->entries[filled++];
		copy_key(L, -2, &entry->key, box);
		copy_value(L, -1, &entry->value, depth + 1, box);
		lua_pop(L, 1);
	}
	out->sequence_length = sequence;
	out->count = filled;
	qsort(out->entries + sequence, filled - sequence, sizeof *out->entries,
	      entry_compare);
}

/* Copies any value at index into out (data types only; anything else is
 * a refused value naming its type). */
static void copy_value(lua_State *L, int index, struct gdl_value *out,
		       int depth, struct sandbox *box)
{
	switch (lua_type(L, index)) {
	case LUA_TBOOLEAN:
		out->type = GDL_VALUE_BOOLEAN;
		out->boolean = lua_toboolean(L, index);
		break;
	case LUA_TNUMBER:
		out->type = GDL_VALUE_NUMBER;
		out->integer = lua_isinteger(L, index);
		out->number = lua_tonumber(L, index);
		break;
	case LUA_TSTRING:
		copy_string(L, index, out);
		break;
	case LUA_TTABLE:
		copy_table(L, index, out, depth, box);
		break;
	case LUA_TFUNCTION:
		refuse(out, "a function");
		break;
	case LUA_TUSERDATA:
	case LUA_TLIGHTUSERDATA:
		refuse(out, "a userdata");
		break;
	case LUA_TTHREAD:
		refuse(out, "a coroutine");
		break;
	default:
		refuse(out, "nil");
		break;
	}
}

/* Copies Animation, Storyboard and Face out of the store (stack index
 * store). */
static void copy_globals(lua_State *L, int store, struct sandbox *box)
{
	for (int i = 0; i < GDL_GLOBAL_COUNT; i++) {
		if (box->run->assignments[i] == 0)
			continue;
		lua_pushstring(L, global_names[i]);
		lua_rawget(L, store);
		if (!lua_isnil(L, -1))
			copy_value(L, -1, &box->run->values[i], 0, box);
		else
			refuse(&box->run->values[i], "nil");
		lua_pop(L, 1);
	}
}

/*
 * Builds the chunk's environment: an empty proxy whose metatable sends
 * reads and writes to the store at stack index store, and makes it the
 * chunk's (at index chunk) first upvalue, _ENV.
 */
static void install_environment(lua_State *L, int chunk, int store)
{
	lua_newtable(L);                      /* the proxy */
	lua_createtable(L, 0, 2);             /* its metatable */
	lua_pushvalue(L, store);
	lua_pushcclosure(L, environment_assign, 1);
	lua_setfield(L, -2, "__newindex");
	lua_pushvalue(L, store);
	lua_pushcclosure(L, environment_read, 1);
	lua_setfield(L, -2, "__index");
	lua_setmetatable(L, -2);
	if (lua_setupvalue(L, chunk, 1) == NULL)
		lua_pop(L, 1);
}

/*
 * The protected body of a run (argument: the sandbox as a light
 * userdata): load the text, install the environment, call the chunk,
 * copy the globals out. A syntax error is recorded and returned as a
 * normal result; run-time errors propagate to the caller's lua_pcall.
 */
static int protected_run(lua_State *L)
{
	struct sandbox *box = lua_touserdata(L, 1);
	box->phase = PHASE_LOADING;
	box->load_status =
		luaL_loadbufferx(L, box->text, box->length, "=gdl", "t");
	if (box->load_status != LUA_OK)
		return lua_error(L);
	int chunk = lua_gettop(L);
	lua_newtable(L);
	int store = lua_gettop(L);
	install_environment(L, chunk, store);
	box->phase = PHASE_RUNNING;
	lua_pushvalue(L, chunk);
	lua_call(L, 0, 0);
	box->phase = PHASE_READING;
	copy_globals(L, store, box);
	return 0;
}

/*
 * Splits a Lua message "gdl:LINE: text" into its line and text; other
 * messages keep line 0.
 */
static const char *split_lua_message(const char *message, int *line)
{
	*line = 0;
	if (strncmp(message, "gdl:", 4) != 0)
		return message;
	char *end = NULL;
	long number = strtol(message + 4, &end, 10);
	if (end == message + 4 || end[0] != ':')
		return message;
	*line = (int)number;
	return end[1] == ' ' ? end + 2 : end + 1;
}

/* Adds a hint to the run-time errors that come from reaching for
 * something the sandbox does not have. */
static const char *runtime_hint(const char *text)
{
	if (strstr(text, "attempt to index a string") ||
	    strstr(text, "attempt to index a constant string"))
		return "; strings have no methods in GDL";
	if (strstr(text, "attempt to call") || strstr(text, "attempt to index"))
		return "; GDL files are data and run with no library at all "
		       "(no print, os, io, string, require, load, "
		       "setmetatable, ...)";
	return "";
}

/* Adds a hint to the syntax errors whose cause is common in GDL. */
static const char *syntax_hint(const char *text)
{
	if (strstr(text, "C stack overflow") || strstr(text, "too many"))
		return " (tables or expressions nested too deeply)";
	if (strstr(text, "near '='"))
		return "; is a '{' or a ',' missing before it?";
	return "";
}

/* Fills run's error from a failed protected_run. */
static void record_failure(struct gdl_run *run, struct sandbox *box,
			   int status, const char *message)
{
	run->failed = true;
	if (box->budget_exceeded) {
		run->error_line = box->budget_line;
		snprintf(run->error, sizeof run->error,
			 "the script ran more than %d instructions without "
			 "finishing (an endless loop?); GDL files are data",
			 GDL_INSTRUCTION_BUDGET);
		return;
	}
	if (status == LUA_ERRMEM || box->load_status == LUA_ERRMEM) {
		run->error_line = 0;
		snprintf(run->error, sizeof run->error,
			 "the script needs more than %u MiB of memory, the "
			 "limit for a GDL file",
			 GDL_MEMORY_LIMIT / (1024u * 1024u));
		return;
	}
	int line = 0;
	const char *text = split_lua_message(message ? message : "error",
					     &line);
	run->error_line = line;
	if (box->phase == PHASE_LOADING)
		snprintf(run->error, sizeof run->error, "syntax error: %s%s",
			 text, syntax_hint(text));
	else
		snprintf(run->error, sizeof run->error, "%s%s", text,
			 runtime_hint(text));
}

void gdl_sandbox_run(const char *text, size_t length, struct gdl_run *run)
{
	memset(run, 0, sizeof *run);
	struct sandbox box = { 0 };
	box.text = text;
	box.length = length;
	box.run = run;
	lua_State *L = lua_newstate(sandbox_alloc, &box);
	if (L == NULL) {
		run->failed = true;
		snprintf(run->error, sizeof run->error,
			 "cannot start the GDL sandbox: out of memory");
		return;
	}
	lua_sethook(L, budget_hook, LUA_MASKCOUNT, GDL_INSTRUCTION_BUDGET);
	lua_pushcfunction(L, protected_run);
	lua_pushlightuserdata(L, &box);
	int status = lua_pcall(L, 1, 0, 0);
	if (status != LUA_OK) {
		const char *message = lua_type(L, -1) == LUA_TSTRING
					      ? lua_tostring(L, -1)
					      : NULL;
		record_failure(run, &box, status, message);
		for (int i = 0; i < GDL_GLOBAL_COUNT; i++)
			gdl_value_clear(&run->values[i]);
	}
	lua_close(L);
}

void gdl_run_clear(struct gdl_run *run)
{
	for (int i = 0; i < GDL_GLOBAL_COUNT; i++)
		gdl_value_clear(&run->values[i]);
}

void gdl_value_clear(struct gdl_value *value)
{
	free(value->string);
	if (value->entries) {
		/* The whole allocated block may hold half-built entries
		 * after an error; they were zeroed, so clearing is safe. */
		for (size_t i = 0; i < value->count; i++) {
			gdl_value_clear(&value->entries[i].key);
			gdl_value_clear(&value->entries[i].value);
		}
		free(value->entries);
	}
	memset(value, 0, sizeof *value);
}

const struct gdl_value *gdl_table_field(const struct gdl_value *table,
					const char *name)
{
	if (table->type != GDL_VALUE_TABLE)
		return NULL;
	for (size_t i = table->sequence_length; i < table->count; i++) {
		const struct gdl_entry *entry = &table->entries[i];
		if (entry->key.type == GDL_VALUE_STRING &&
		    strcmp(entry->key.string, name) == 0)
			return &entry->value;
	}
	return NULL;
}

/* What gdl_copy_lua_value runs protected: the value is at index 1, the
 * destination and the sandbox are light userdata at 2 and 3. */
static int protected_copy(lua_State *L)
{
	struct gdl_value *out = lua_touserdata(L, 2);
	struct sandbox *box = lua_touserdata(L, 3);
	copy_value(L, 1, out, 0, box);
	return 0;
}

int gdl_copy_lua_value(lua_State *L, int index, struct gdl_value *out,
		       struct gdl_run *run)
{
	struct sandbox box = { 0 };
	box.run = run;
	memset(out, 0, sizeof *out);
	index = lua_absindex(L, index);
	lua_pushcfunction(L, protected_copy);
	lua_pushvalue(L, index);
	lua_pushlightuserdata(L, out);
	lua_pushlightuserdata(L, &box);
	int status = lua_pcall(L, 3, 0, 0);
	if (status != LUA_OK) {
		lua_pop(L, 1);
		gdl_value_clear(out);
		return OLHAR_IO;
	}
	return OLHAR_OK;
}
