/* The JSON guard in front of cJSON (src/io/json/json_guard.h): syntax errors
 * at the byte a reader counts by hand, nesting and parse-tree limits before
 * any allocation, oversized glTF extras left out, and a cJSON allocation
 * failure told apart from a syntax error. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "animix/animix.h"
#include "animix/gltf.h"
#include "animix/json_format.h"
#include "harness.h"
#include "io/json/json_guard.h"

static const amx__json_guard_limits bytes_limits = {64, 0, 8, "JSON", false, true};

typedef struct syntax_case {
    const char *text;
    size_t at;            /* the offending byte, counted by hand */
    const char *expected; /* part of the message */
} syntax_case;

TEST(guard_syntax_errors_at_the_offending_byte)
{
    static const syntax_case cases[] = {
        {"", 0, "a value"},
        {"   ", 3, "a value"},
        {"{\"a\":01}", 6, "',' or '}'"},          /* leading zero: "0" then a stray 1 */
        {"{\"a\":+1}", 5, "a value"},             /* no plus sign */
        {"{\"a\":.5}", 5, "a value"},
        {"{\"a\":1.}", 7, "a digit after the decimal point"},
        {"{\"a\":1e}", 7, "a digit in the exponent"},
        {"{\"a\":-}", 6, "a digit"},
        {"[1,2,]", 5, "a value"},
        {"{\"a\":1,}", 7, "a member name"},
        {"{\"a\" 1}", 5, "':'"},
        {"{a:1}", 1, "a member name"},
        {"[tru]", 1, "a value"},
        {"[nul]", 1, "a value"},
        {"[\"x\\qy\"]", 4, "one of"},             /* \q is no escape */
        {"[\"\\u12G4\"]", 4, "4 hexadecimal digits"},
        {"[\"\\uDC00\"]", 8, "lone low surrogate"},
        {"[\"\\uD800x\"]", 8, "low surrogate after a high one"},
        {"[\"\\uD800\\u0041\"]", 14, "low surrogate after a high one"},
        {"[\"a\tb\"]", 3, "control character"},
        {"[\"open", 6, "closing quote"},
        {"[1 2]", 3, "',' or ']'"},
        {"{\"a\":[1,2}", 9, "',' or ']'"},
        {"[1] x", 4, "the end of the text"},
        {"[1,", 3, "a value"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        amx_error err = {AMX_OK, ""};
        amx__json_guard_report report = {0, 0, 0, 0};
        const char *t = cases[i].text;
        CHECK_RESULT(amx__json_guard(t, strlen(t), NULL, &bytes_limits, &report, &err), AMX_ERR_PARSE);
        char at[64];
        snprintf(at, sizeof at, "at byte %zu:", cases[i].at);
        CHECK_MSG(strstr(err.message, at) && strstr(err.message, cases[i].expected), "'%s': '%s' lacks '%s' / '%s'",
                  t, err.message, at, cases[i].expected);
    }
}

TEST(guard_accepts_what_json_allows_and_counts_values)
{
    const char *t = " {\"a\": [0, -0.5e+3, 12E-2, true, false, null, \"\\\" \\\\ \\/ \\b \\f \\n \\r \\t\"],"
                    " \"b\": {}, \"c\": [], \"\\uD83D\\uDE00\": \"\\u00e9\"} ";
    amx_error err = {AMX_OK, ""};
    amx__json_guard_report report = {0, 0, 0, 0};
    CHECK_RESULT(amx__json_guard(t, strlen(t), NULL, &bytes_limits, &report, &err), AMX_OK);
    /* root, a's array and its 7 items, b, c, the emoji member's value = 12 */
    CHECK_EQ_INT((long long)report.values, 12);
    CHECK_EQ_INT(report.depth, 2);
    /* Without whole_text, the value ends where cJSON would stop. */
    amx__json_guard_limits prefix = bytes_limits;
    prefix.whole_text = false;
    CHECK_RESULT(amx__json_guard("[1] x", 5, NULL, &prefix, &report, &err), AMX_OK);
    CHECK_EQ_INT((long long)report.end, 3);
    /* 63 characters of number are cJSON's most; 64 are refused. */
    char number[80] = "[1";
    memset(number + 2, '0', 62);
    strcpy(number + 64, "]");
    CHECK_RESULT(amx__json_guard(number, strlen(number), NULL, &bytes_limits, &report, &err), AMX_OK);
    memmove(number + 2, number + 1, strlen(number + 1) + 1);
    number[1] = '1';
    CHECK_RESULT(amx__json_guard(number, strlen(number), NULL, &bytes_limits, &report, &err), AMX_ERR_PARSE);
    CHECK(strstr(err.message, "at byte 1:") && strstr(err.message, "63 characters"));
}

TEST(guard_line_and_column)
{
    const amx__json_guard_limits lines = {64, 0, 8, "json:", true, true};
    const char *t = "{\n  \"a\": [1,\n        2 3]\n}";
    amx_error err = {AMX_OK, ""};
    amx__json_guard_report report;
    CHECK_RESULT(amx__json_guard(t, strlen(t), NULL, &lines, &report, &err), AMX_ERR_PARSE);
    CHECK_MSG(strstr(err.message, "json: syntax error at line 3, column 11") != NULL, "%s", err.message);
}

/* "[[[...1...]]]" nested n deep. */
static char *nested(size_t n)
{
    char *t = (char *)malloc(2 * n + 2);
    if (!t)
        return NULL;
    memset(t, '[', n);
    t[n] = '1';
    memset(t + n + 1, ']', n);
    t[2 * n + 1] = 0;
    return t;
}

TEST(guard_nesting_limit_is_a_limit_not_a_syntax_error)
{
    amx_error err = {AMX_OK, ""};
    amx__json_guard_report report;
    char *t = nested(64);
    CHECK(t != NULL);
    if (t)
        CHECK_RESULT(amx__json_guard(t, strlen(t), NULL, &bytes_limits, &report, &err), AMX_OK);
    free(t);
    t = nested(65);
    if (t) {
        CHECK_RESULT(amx__json_guard(t, strlen(t), NULL, &bytes_limits, &report, &err), AMX_ERR_LIMIT);
        CHECK_MSG(strstr(err.message, "nested deeper than 64 levels at byte 64") != NULL, "%s", err.message);
    }
    free(t);
    /* 100 000 levels: scanned without recursion, refused at the limit. */
    t = nested(100000);
    if (t)
        CHECK_RESULT(amx__json_guard(t, strlen(t), NULL, &bytes_limits, &report, &err), AMX_ERR_LIMIT);
    free(t);
}

TEST(guard_tree_budget)
{
    /* 1 000 000 numbers "0," (2 bytes each) in one array: 1 000 001 values
     * of 80 bytes = 80 000 080 bytes of tree for 2 000 001 bytes of text. */
    amx__json_guard_limits tight = bytes_limits;
    tight.tree_factor = 8;
    size_t n = 1000000;
    char *t = (char *)malloc(2 * n + 2);
    CHECK(t != NULL);
    if (!t)
        return;
    t[0] = '[';
    for (size_t i = 0; i < n; i++) {
        t[1 + 2 * i] = '0';
        t[2 + 2 * i] = ',';
    }
    t[2 * n] = ']';
    t[2 * n + 1] = 0;
    amx_error err = {AMX_OK, ""};
    amx__json_guard_report report;
    /* Budget 8 x 2 000 001 + 64 MiB = 83 108 872 bytes: it fits... */
    CHECK_RESULT(amx__json_guard(t, 2 * n + 1, NULL, &tight, &report, &err), AMX_OK);
    CHECK_EQ_INT((long long)report.values, 1000001);
    /* ...but not 1 x 2 000 001 + 64 MiB = 69 108 865 (80 000 080 B = 76.3 MiB). */
    tight.tree_factor = 1;
    CHECK_RESULT(amx__json_guard(t, 2 * n + 1, NULL, &tight, &report, &err), AMX_ERR_LIMIT);
    CHECK_MSG(strstr(err.message, "text of 1000001 values would take about 76 MiB") != NULL, "%s", err.message);
    free(t);
}

TEST(guard_blanks_large_extras)
{
    amx__json_guard_limits lim = bytes_limits;
    lim.max_extras_size = 8;
    const char *t = "{\"extras\":[1,2,3,4,5],\"a\":{\"extras\":{\"k\":[1]}},\"b\":{\"extras\":1}}";
    size_t n = strlen(t);
    amx_error err = {AMX_OK, ""};
    amx__json_guard_report report;
    CHECK_RESULT(amx__json_guard(t, n, NULL, &lim, &report, &err), AMX_OK);
    CHECK_EQ_INT((long long)report.extras_skipped, 2); /* [1,2,3,4,5] is 11 bytes, {"k":[1]} 9; 1 is kept */
    char *copy = (char *)malloc(n + 1);
    CHECK(copy != NULL);
    if (!copy)
        return;
    memcpy(copy, t, n + 1);
    CHECK_RESULT(amx__json_guard(t, n, copy, &lim, &report, &err), AMX_OK);
    CHECK_MSG(strcmp(copy, "{\"extras\":null       ,\"a\":{\"extras\":null     },\"b\":{\"extras\":1}}") == 0, "%s",
              copy);
    /* root, the two nulls, a, b, b's 1 */
    CHECK_EQ_INT((long long)report.values, 6);
    free(copy);
}

/* ---- through the loaders ---- */

static const char gltf_head[] = "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"name\":\"N\"}],\"extras\":";

/* A glTF whose root extras hold `count` numbers. */
static char *gltf_with_extras(size_t count, size_t *size)
{
    size_t head = sizeof gltf_head - 1, n = head + 2 * count + 3;
    char *t = (char *)malloc(n);
    if (!t)
        return NULL;
    memcpy(t, gltf_head, head);
    char *p = t + head;
    *p++ = '[';
    for (size_t i = 0; i < count; i++) {
        *p++ = '7';
        *p++ = i + 1 < count ? ',' : ']';
    }
    *p++ = '}';
    *size = (size_t)(p - t);
    return t;
}

TEST(gltf_large_extras_are_skipped)
{
    size_t size = 0;
    char *t = gltf_with_extras(2000000, &size); /* 4 MB of extras: 160 MB of cJSON tree */
    CHECK(t != NULL);
    if (!t)
        return;
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    CHECK_RESULT(amx_gltf_load(t, size, NULL, &ta.allocator, &asset, &err), AMX_OK);
    amx_asset_free(asset);
    /* Through animix's allocator: the copy of the text and little more. */
    CHECK_MSG(ta.peak_bytes < (long long)size + (1 << 20), "peak %lld for %zu bytes", ta.peak_bytes, size);
    /* Kept when the limit allows them: then the tree budget (8 x 4 MB +
     * 64 MiB < 160 MB) refuses them before cJSON allocates. */
    amx_gltf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.max_extras_size = (size_t)64 << 20;
    asset = NULL;
    CHECK_RESULT(amx_gltf_load(t, size, &opt, &ta.allocator, &asset, &err), AMX_ERR_LIMIT);
    CHECK(asset == NULL && strstr(err.message, "values would take about"));
    free(t);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(gltf_deep_json)
{
    /* {"asset":...,"extras":[[[...]]]} 5000 deep: beyond cJSON's 1000. */
    size_t depth = 5000, head = sizeof gltf_head - 1;
    char *t = (char *)malloc(head + 2 * depth + 4);
    CHECK(t != NULL);
    if (!t)
        return;
    memcpy(t, gltf_head, head);
    memset(t + head, '[', depth);
    memset(t + head + depth, ']', depth);
    memcpy(t + head + 2 * depth, "}", 2);
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    CHECK_RESULT(amx_gltf_load(t, strlen(t), NULL, NULL, &asset, &err), AMX_ERR_LIMIT);
    CHECK_MSG(strstr(err.message, "nested deeper than 128 levels at byte 186") != NULL, "%s", err.message);
    amx_gltf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.max_json_depth = 100000; /* clamped to cJSON's 1000 */
    CHECK_RESULT(amx_gltf_load(t, strlen(t), &opt, NULL, &asset, &err), AMX_ERR_LIMIT);
    CHECK_MSG(strstr(err.message, "nested deeper than 1000 levels") != NULL, "%s", err.message);
    CHECK(asset == NULL);
    free(t);
}

/* cJSON's hooks are process-wide: this test program alone sets them. */
static long cjson_budget;
static void *failing_malloc(size_t size) { return cjson_budget-- > 0 ? malloc(size) : NULL; }

TEST(cjson_allocation_failure_is_out_of_memory)
{
    const char *gltf = "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"name\":\"N\"},{\"name\":\"M\"}]}";
    const char *native = "{\"format\": \"animix\", \"version\": 1, \"animations\": []}";
    cJSON_Hooks hooks = {failing_malloc, free};
    cJSON_InitHooks(&hooks);
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    cjson_budget = 3;
    CHECK_RESULT(amx_gltf_load(gltf, strlen(gltf), NULL, NULL, &asset, &err), AMX_ERR_OUT_OF_MEMORY);
    CHECK_MSG(strstr(err.message, "parser out of memory while building the tree") != NULL, "%s", err.message);
    cjson_budget = 2;
    CHECK_RESULT(amx_asset_load_json(native, strlen(native), NULL, &asset, &err), AMX_ERR_OUT_OF_MEMORY);
    CHECK(asset == NULL);
    cJSON_InitHooks(NULL);
    CHECK_RESULT(amx_asset_load_json(native, strlen(native), NULL, &asset, &err), AMX_OK);
    amx_asset_free(asset);
}

TEST_MAIN(TEST_ENTRY(guard_syntax_errors_at_the_offending_byte), TEST_ENTRY(guard_accepts_what_json_allows_and_counts_values),
          TEST_ENTRY(guard_line_and_column), TEST_ENTRY(guard_nesting_limit_is_a_limit_not_a_syntax_error),
          TEST_ENTRY(guard_tree_budget), TEST_ENTRY(guard_blanks_large_extras), TEST_ENTRY(gltf_large_extras_are_skipped),
          TEST_ENTRY(gltf_deep_json), TEST_ENTRY(cjson_allocation_failure_is_out_of_memory))
