/* One-line error messages and small string helpers of the tool. */
#include "cli.h"
#include "progress.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Length of the valid UTF-8 sequence at p (1..4), 0 when the bytes are not
 * one (overlong forms, surrogates and code points above U+10FFFF included). */
size_t cli_utf8_length(const unsigned char *p)
{
    unsigned char c = p[0];
    if (c < 0x80)
        return 1;
    size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    /* The second byte's range narrows for E0, ED, F0 and F4. */
    unsigned char lo = c == 0xE0 ? 0xA0 : c == 0xF0 ? 0x90 : 0x80;
    unsigned char hi = c == 0xED ? 0x9F : c == 0xF4 ? 0x8F : 0xBF;
    if (n == 0 || p[1] < lo || p[1] > hi)
        return 0;
    for (size_t i = 2; i < n; i++)
        if (p[i] < 0x80 || p[i] > 0xBF)
            return 0;
    return n;
}

/* True for the code point of a valid sequence that is a control character:
 * C0, DEL or C1 (U+0080..U+009F, bytes C2 80..C2 9F). */
bool cli_utf8_is_control(const unsigned char *p, size_t length)
{
    if (length == 1)
        return p[0] < 0x20 || p[0] == 0x7F;
    return length == 2 && p[0] == 0xC2 && p[1] <= 0x9F;
}

size_t cli_safe_piece(const unsigned char **p, char piece[CLI_PIECE_SIZE])
{
    static const char hex[] = "0123456789abcdef";
    const unsigned char *c = *p;
    size_t n = cli_utf8_length(c), bytes = n ? n : 1, o = 0;
    bool escape = n == 0 || cli_utf8_is_control(c, n);
    for (size_t i = 0; i < bytes; i++) {
        if (!escape) {
            piece[o++] = (char)c[i];
            continue;
        }
        piece[o++] = '\\';
        piece[o++] = 'x';
        piece[o++] = hex[c[i] >> 4];
        piece[o++] = hex[c[i] & 15];
    }
    piece[o] = 0;
    *p = c + bytes;
    return o;
}

const char *cli_safe(const char *raw, cli_text *out)
{
    const size_t room = sizeof out->s - 4; /* "..." and the NUL */
    size_t o = 0;
    const unsigned char *p = (const unsigned char *)(raw ? raw : "");
    while (*p) {
        char piece[CLI_PIECE_SIZE];
        size_t n = cli_safe_piece(&p, piece);
        if (o + n > room) {
            memcpy(out->s + o, "...", 4);
            return out->s;
        }
        memcpy(out->s + o, piece, n);
        o += n;
    }
    out->s[o] = 0;
    return out->s;
}

static void print_line(const char *subject, const char *fmt, va_list args, const char *suffix) CLI_PRINTF(2, 0);

static void print_line(const char *subject, const char *fmt, va_list args, const char *suffix)
{
    char message[1024];
    vsnprintf(message, sizeof message, fmt, args);
    cli_text safe_message, safe_subject;
    cli_progress_interrupt();
    fprintf(stderr, "animix: %s: %s%s\n", cli_safe(subject, &safe_subject), cli_safe(message, &safe_message), suffix);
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
