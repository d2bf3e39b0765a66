/* One-line error messages and small string helpers of the tool. */
#include "cli.h"
#include "progress.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Replaces control characters so that a message stays on one line. */
static void flatten(char *text)
{
    for (char *p = text; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f)
            *p = ' ';
}

static void print_line(const char *subject, const char *fmt, va_list args, const char *suffix) CLI_PRINTF(2, 0);

static void print_line(const char *subject, const char *fmt, va_list args, const char *suffix)
{
    char message[1024];
    vsnprintf(message, sizeof message, fmt, args);
    flatten(message);
    char name[512];
    snprintf(name, sizeof name, "%s", subject);
    flatten(name);
    cli_progress_interrupt();
    fprintf(stderr, "animix: %s: %s%s\n", name, message, suffix);
}

int cli_data_error(const char *subject, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    print_line(subject, fmt, args, "");
    va_end(args);
    return CLI_EXIT_DATA;
}

int cli_usage_error(const char *command, const char *fmt, ...)
{
    char suffix[128];
    snprintf(suffix, sizeof suffix, " (see 'animix %s --help')", command);
    va_list args;
    va_start(args, fmt);
    print_line(command, fmt, args, suffix);
    va_end(args);
    return CLI_EXIT_USAGE;
}

const char *cli_error_text(amx_result code, const amx_error *err)
{
    if (err && err->message[0])
        return err->message;
    return amx_result_str(code);
}

int cli_library_error(const char *subject, const char *what, amx_result code, const amx_error *err)
{
    return cli_data_error(subject, "%s: %s", what, cli_error_text(code, err));
}

const char *cli_basename(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

bool cli_has_suffix(const char *name, const char *suffix)
{
    size_t n = strlen(name), m = strlen(suffix);
    if (m > n)
        return false;
    for (size_t i = 0; i < m; i++) {
        char a = name[n - m + i], b = suffix[i];
        if (a >= 'A' && a <= 'Z')
            a = (char)(a - 'A' + 'a');
        if (b >= 'A' && b <= 'Z')
            b = (char)(b - 'A' + 'a');
        if (a != b)
            return false;
    }
    return true;
}

/* A [...] class at *pattern (just after '['): advances *pattern past ']'.
 * An unterminated class matches a literal '['. */
static bool class_match(const char **pattern, char c)
{
    const char *p = *pattern;
    bool negate = *p == '!' || *p == '^';
    if (negate)
        p++;
    bool matched = false;
    for (bool first = true; *p && (first || *p != ']'); first = false, p++) {
        if (p[1] == '-' && p[2] && p[2] != ']') {
            matched = matched || (c >= p[0] && c <= p[2]);
            p += 2;
        } else {
            matched = matched || c == *p;
        }
    }
    if (*p != ']') {
        *pattern = *pattern - 1; /* back on the '[' */
        return c == '[';
    }
    *pattern = p;
    return matched != negate;
}

bool cli_glob_match(const char *pattern, const char *text)
{
    const char *star_p = NULL, *star_t = NULL;
    while (*text) {
        const char *p = pattern;
        bool ok;
        if (*p == '*') {
            star_p = ++pattern;
            star_t = text;
            continue;
        }
        if (*p == '?')
            ok = true;
        else if (*p == '[') {
            p++;
            ok = class_match(&p, *text);
        } else {
            if (*p == '\\' && p[1])
                p++;
            ok = *p == *text;
        }
        if (ok && *p) {
            pattern = p + 1;
            text++;
        } else if (star_p) {
            pattern = star_p;
            text = ++star_t;
        } else {
            return false;
        }
    }
    while (*pattern == '*')
        pattern++;
    return *pattern == '\0';
}
