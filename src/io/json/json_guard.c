/* The JSON guard (json_guard.h): one pass over the text, no allocation, an
 * explicit stack instead of recursion (any depth is safe to scan). */
#include <string.h>

#include "internal.h"
#include "io/json/json_guard.h"

/* Estimated bytes of cJSON's tree (json_guard.h). */
#define TREE_BYTES_PER_VALUE 80u
#define TREE_BYTES_PER_STRING 32u
#define MAX_NUMBER_LENGTH 63u /* cJSON copies at most 63 characters of a number */

typedef struct counts {
    size_t values, strings, string_bytes;
} counts;

typedef struct scanner {
    const unsigned char *text;
    size_t size, at;
    char *blank;
    const amx__json_guard_limits *lim;
    amx_error *err;
    counts n;
    uint32_t depth, deepest;
    unsigned char stack[AMX__JSON_MAX_DEPTH]; /* '{' or '[' per open level */
    /* The oversized-extras candidate being scanned, if any. */
    bool extras_open;
    uint32_t extras_depth;
    size_t extras_start;
    counts before_extras;
    size_t extras_skipped;
} scanner;

static bool is_blank(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
static bool is_digit(unsigned char c) { return c >= '0' && c <= '9'; }

static void skip_blanks(scanner *s)
{
    while (s->at < s->size && is_blank(s->text[s->at]))
        s->at++;
}

/* The byte at the cursor, or -1 at the end. */
static int peek(const scanner *s) { return s->at < s->size ? s->text[s->at] : -1; }

static amx_result syntax_error(scanner *s, const char *expected)
{
    const char *label = s->lim->label;
    if (!s->lim->line_column)
        return amx__fail(s->err, AMX_ERR_PARSE, "%s syntax error at byte %zu: expected %s", label, s->at, expected);
    unsigned long line = 1, column = 1;
    for (size_t i = 0; i < s->at && i < s->size; i++) {
        if (s->text[i] == '\n')
            line++, column = 1;
        else
            column++;
    }
    return amx__fail(s->err, AMX_ERR_PARSE, "%s syntax error at line %lu, column %lu: expected %s", label, line, column,
                     expected);
}

/* ---- scalars ---- */

/* The 4 hex digits after "\u" at the cursor (moved past them), or -1. */
static long hex4(scanner *s)
{
    if (s->size - s->at < 4)
        return -1;
    long v = 0;
    for (int i = 0; i < 4; i++) {
        int h = amx__hex_digit(s->text[s->at + (size_t)i]);
        if (h < 0)
            return -1;
        v = v * 16 + h;
    }
    s->at += 4;
    return v;
}

/* A \u escape, the cursor after the 'u': a high surrogate must be followed
 * by an escaped low one, and a low one may not stand alone (cJSON's rule). */
static amx_result unicode_escape(scanner *s)
{
    long code = hex4(s);
    if (code < 0)
        return syntax_error(s, "4 hexadecimal digits after \\u");
    if (code >= 0xDC00 && code <= 0xDFFF)
        return syntax_error(s, "a \\u escape that is no lone low surrogate");
    if (code < 0xD800 || code > 0xDBFF)
        return AMX_OK;
    if (s->size - s->at < 2 || s->text[s->at] != '\\' || s->text[s->at + 1] != 'u')
        return syntax_error(s, "a \\u low surrogate after a high one");
    s->at += 2;
    long low = hex4(s);
    if (low < 0xDC00 || low > 0xDFFF)
        return syntax_error(s, "a \\u low surrogate after a high one");
    return AMX_OK;
}

/* A string, the cursor on its opening quote. */
static amx_result scan_string(scanner *s)
{
    size_t start = ++s->at;
    while (s->at < s->size) {
        unsigned char c = s->text[s->at];
        if (c == '"') {
            s->n.strings++;
            s->n.string_bytes += s->at - start + 1;
            s->at++;
            return AMX_OK;
        }
        if (c < 0x20)
            return syntax_error(s, "no control character inside a string (escape it)");
        s->at++;
        if (c != '\\')
            continue;
        int e = peek(s);
        s->at++;
        if (e == 'u') {
            amx_result r = unicode_escape(s);
            if (r != AMX_OK)
                return r;
        } else if (e < 0 || !strchr("\"\\/bfnrt", e)) {
            s->at--;
            return syntax_error(s, "one of \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\u");
        }
    }
    return syntax_error(s, "the closing quote of a string");
}

static void skip_digits(scanner *s)
{
    while (s->at < s->size && is_digit(s->text[s->at]))
        s->at++;
}

/* -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)? */
static amx_result scan_number(scanner *s)
{
    size_t start = s->at;
    if (peek(s) == '-')
        s->at++;
    if (peek(s) == '0')
        s->at++;
    else if (peek(s) >= '1' && peek(s) <= '9')
        skip_digits(s);
    else
        return syntax_error(s, "a digit");
    if (peek(s) == '.') {
        s->at++;
        if (!is_digit((unsigned char)peek(s)))
            return syntax_error(s, "a digit after the decimal point");
        skip_digits(s);
    }
    if (peek(s) == 'e' || peek(s) == 'E') {
        s->at++;
        if (peek(s) == '+' || peek(s) == '-')
            s->at++;
        if (!is_digit((unsigned char)peek(s)))
            return syntax_error(s, "a digit in the exponent");
        skip_digits(s);
    }
    if (s->at - start > MAX_NUMBER_LENGTH) {
        s->at = start;
        return syntax_error(s, "a number of at most 63 characters");
    }
    return AMX_OK;
}

static amx_result scan_literal(scanner *s)
{
    static const char *const words[] = {"true", "false", "null"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++) {
        size_t len = strlen(words[i]);
        if (s->size - s->at >= len && memcmp(s->text + s->at, words[i], len) == 0) {
            s->at += len;
            return AMX_OK;
        }
    }
    return syntax_error(s, "a value");
}

/* ---- containers ---- */

static amx_result open_level(scanner *s, unsigned char kind)
{
    if (s->depth >= s->lim->max_depth)
        return amx__fail(s->err, AMX_ERR_LIMIT, "%s nested deeper than %u levels at byte %zu", s->lim->label,
                         s->lim->max_depth, s->at);
    s->stack[s->depth++] = kind;
    if (s->depth > s->deepest)
        s->deepest = s->depth;
    s->at++;
    return AMX_OK;
}

/* An "extras" value just ended at the cursor: over the limit, it is left out. */
static void close_extras(scanner *s)
{
    s->extras_open = false;
    size_t span = s->at - s->extras_start;
    if (span <= s->lim->max_extras_size)
        return;
    s->extras_skipped++;
    s->n = s->before_extras;
    s->n.values++; /* the null that replaces it */
    if (s->blank) {
        memset(s->blank + s->extras_start, ' ', span);
        memcpy(s->blank + s->extras_start, "null", 4);
    }
}

/* A member's key and colon, the cursor on the key's quote. */
static amx_result scan_key(scanner *s)
{
    if (peek(s) != '"')
        return syntax_error(s, "a member name in quotes");
    size_t key = s->at;
    amx_result r = scan_string(s);
    if (r != AMX_OK)
        return r;
    bool extras = s->at - key == 8 && memcmp(s->text + key, "\"extras\"", 8) == 0;
    skip_blanks(s);
    if (peek(s) != ':')
        return syntax_error(s, "':' after a member name");
    s->at++;
    skip_blanks(s);
    if (extras && s->lim->max_extras_size && !s->extras_open) {
        s->extras_open = true;
        s->extras_depth = s->depth;
        s->extras_start = s->at;
        s->before_extras = s->n;
    }
    return AMX_OK;
}

typedef enum scan_state { EXPECT_VALUE, AFTER_VALUE, EXPECT_KEY, DONE } scan_state;

/* The start of a value at the cursor; *state tells what follows. */
static amx_result scan_value(scanner *s, scan_state *state)
{
    int c = peek(s);
    s->n.values++;
    amx_result r = AMX_OK;
    *state = AFTER_VALUE;
    if (c == '{' || c == '[') {
        r = open_level(s, (unsigned char)c);
        skip_blanks(s);
        if (r == AMX_OK && peek(s) == (c == '{' ? '}' : ']')) {
            s->depth--;
            s->at++;
        } else if (r == AMX_OK) {
            *state = c == '{' ? EXPECT_KEY : EXPECT_VALUE;
        }
    } else if (c == '"') {
        r = scan_string(s);
    } else if (c == '-' || is_digit((unsigned char)c)) {
        r = scan_number(s);
    } else if (c >= 0) {
        r = scan_literal(s);
    } else {
        r = syntax_error(s, "a value");
    }
    return r;
}

/* After a complete value: a separator, the end of a level, or the end. */
static amx_result after_value(scanner *s, scan_state *state)
{
    if (s->extras_open && s->depth == s->extras_depth)
        close_extras(s);
    if (s->depth == 0) {
        *state = DONE;
        return AMX_OK;
    }
    skip_blanks(s);
    bool object = s->stack[s->depth - 1] == '{';
    int c = peek(s);
    if (c == ',') {
        s->at++;
        skip_blanks(s);
        *state = object ? EXPECT_KEY : EXPECT_VALUE;
        return AMX_OK;
    }
    if (c != (object ? '}' : ']'))
        return syntax_error(s, object ? "',' or '}'" : "',' or ']'");
    s->at++;
    s->depth--;
    *state = AFTER_VALUE;
    return AMX_OK;
}

static amx_result check_tree(scanner *s)
{
    size_t bytes = 0, budget = 0;
    bool fits = amx__size_mad(s->n.values, TREE_BYTES_PER_VALUE, 0, &bytes) &&
                amx__size_mad(s->n.strings, TREE_BYTES_PER_STRING, bytes, &bytes) &&
                amx__size_mad(1, bytes, s->n.string_bytes, &bytes);
    if (!amx__size_mad(s->lim->tree_factor, s->size, AMX__JSON_TREE_SLACK, &budget))
        budget = (size_t)-1;
    if (fits && bytes <= budget)
        return AMX_OK;
    return amx__fail(s->err, AMX_ERR_LIMIT,
                     "%s text of %zu values would take about %zu MiB to parse, more than the %zu MiB allowed "
                     "(%zu x the text + %zu MiB)",
                     s->lim->label, s->n.values, fits ? bytes >> 20 : (size_t)-1 >> 20, budget >> 20,
                     s->lim->tree_factor, AMX__JSON_TREE_SLACK >> 20);
}

amx_result amx__json_guard(const char *text, size_t size, char *blank, const amx__json_guard_limits *limits,
                           amx__json_guard_report *report, amx_error *err)
{
    scanner s;
    memset(&s, 0, sizeof s);
    s.text = (const unsigned char *)text;
    s.size = size;
    s.blank = blank;
    s.lim = limits;
    s.err = err;
    skip_blanks(&s);
    scan_state state = EXPECT_VALUE;
    amx_result r = AMX_OK;
    while (r == AMX_OK && state != DONE) {
        if (state == EXPECT_KEY)
            r = scan_key(&s), state = EXPECT_VALUE;
        else if (state == EXPECT_VALUE)
            r = scan_value(&s, &state);
        else
            r = after_value(&s, &state);
    }
    if (r == AMX_OK && limits->whole_text) {
        skip_blanks(&s);
        if (s.at < size)
            r = syntax_error(&s, "the end of the text after the value");
    }
    if (r == AMX_OK)
        r = check_tree(&s);
    if (r != AMX_OK)
        return r;
    report->end = s.at;
    report->values = s.n.values;
    report->extras_skipped = s.extras_skipped;
    report->depth = s.deepest;
    return AMX_OK;
}

amx_result amx__json_parser_failed(const amx__json_guard_limits *limits, const amx__json_guard_report *report,
                                   amx_error *err)
{
    return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s parser out of memory while building the tree of %zu values",
                     limits->label, report->values);
}
