/* The check every JSON text passes before cJSON parses it (glTF and the
 * native JSON format). cJSON builds a tree of about 80 bytes per value and
 * reports every failure, a nesting beyond its limit or a failed malloc
 * included, as a syntax error at some position. The guard scans the text
 * once, without allocating, and so tells these apart:
 * - syntax (RFC 8259, plus cJSON's own refusals: numbers of more than 63
 *   characters, lone UTF-16 surrogates in \u escapes) -> AMX_ERR_PARSE with
 *   the position of the first bad byte and what was expected;
 * - nesting of arrays and objects deeper than max_depth -> AMX_ERR_LIMIT;
 * - a parse tree larger than tree_factor x the text + AMX__JSON_TREE_SLACK
 *   bytes (estimated: 80 bytes per value, 32 per string, plus the string
 *   bytes) -> AMX_ERR_LIMIT, before cJSON allocates any of it;
 * - "extras" members (at any depth) whose value spans more than
 *   max_extras_size bytes: counted, and, given a writable copy of the text,
 *   replaced there by `null` and blanks (same length, so byte positions in
 *   messages stay true); they never reach the tree nor its budget.
 * A cJSON failure on a text the guard passed is then an allocation failure.
 * Not installed. */
#ifndef AMX_JSON_GUARD_H
#define AMX_JSON_GUARD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/result.h"

#define AMX__JSON_MAX_DEPTH 1000u            /* cJSON's own nesting limit */
#define AMX__JSON_DEFAULT_DEPTH 128u
#define AMX__JSON_TREE_SLACK ((size_t)64 << 20) /* bytes of tree any text may use */

typedef struct amx__json_guard_limits {
    uint32_t max_depth;     /* 1 .. AMX__JSON_MAX_DEPTH */
    size_t max_extras_size; /* 0: "extras" values kept whatever their size */
    size_t tree_factor;     /* tree budget: tree_factor * size + AMX__JSON_TREE_SLACK */
    const char *label;      /* message prefix, e.g. "JSON" or "json:" */
    bool line_column;       /* positions as "line L, column C" instead of "byte N" */
    bool whole_text;        /* only blanks may follow the value */
} amx__json_guard_limits;

typedef struct amx__json_guard_report {
    size_t end;            /* offset just after the value */
    size_t values;         /* values the tree will hold (skipped extras excluded) */
    size_t extras_skipped; /* "extras" values over max_extras_size */
    uint32_t depth;        /* deepest nesting seen */
} amx__json_guard_report;

/* Checks that text[size] starts with one JSON value (blanks before it;
 * after it only blanks with whole_text, else anything: report->end says
 * where the value stopped). blank, when
 * non-NULL, is a writable copy of text in which oversized extras are
 * replaced. Fills *report on success; err gets "<label> ..." on failure. */
amx_result amx__json_guard(const char *text, size_t size, char *blank, const amx__json_guard_limits *limits,
                           amx__json_guard_report *report, amx_error *err);

/* The message of a cJSON failure on a guarded text. */
amx_result amx__json_parser_failed(const amx__json_guard_limits *limits, const amx__json_guard_report *report,
                                   amx_error *err);

#endif /* AMX_JSON_GUARD_H */
