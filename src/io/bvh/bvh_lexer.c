/* BVH lexer: whitespace-separated tokens with line numbers over a byte range
 * that is not NUL-terminated, and locale-independent number parsing.
 * Line breaks are "\n", "\r\n" and a lone "\r". */
#include <math.h>
#include <string.h>

#include "bvh_internal.h"

static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

/* True when p starts a line break; a '\r' followed by '\n' is a plain blank
 * (the '\n' is the break). */
static bool is_break_at(const bvh_lexer *lx, const char *p)
{
    if (*p == '\n')
        return true;
    return *p == '\r' && (p + 1 == lx->end || p[1] != '\n');
}

static bool is_blank_at(const bvh_lexer *lx, const char *p) { return is_space(*p) || *p == '\r' || is_break_at(lx, p); }

void amx__bvh_lexer_init(bvh_lexer *lx, const void *data, size_t size)
{
    lx->p = (const char *)data;
    lx->end = lx->p ? lx->p + size : lx->p;
    lx->line = 1;
}

size_t amx__bvh_remaining(const bvh_lexer *lx) { return (size_t)(lx->end - lx->p); }

/* Skips blanks on the current line only. */
static void skip_spaces(bvh_lexer *lx)
{
    while (lx->p < lx->end && !is_break_at(lx, lx->p) && is_blank_at(lx, lx->p))
        lx->p++;
}

/* Consumes the line break at p (which must be one). */
static void consume_break(bvh_lexer *lx)
{
    lx->p++;
    lx->line++;
}

static void read_word(bvh_lexer *lx, bvh_token *tok)
{
    tok->text = lx->p;
    tok->line = lx->line;
    while (lx->p < lx->end && !is_blank_at(lx, lx->p))
        lx->p++;
    tok->len = (size_t)(lx->p - tok->text);
}

bool amx__bvh_next_token(bvh_lexer *lx, bvh_token *tok)
{
    for (;;) {
        skip_spaces(lx);
        if (lx->p == lx->end)
            return false;
        if (!is_break_at(lx, lx->p))
            break;
        consume_break(lx);
    }
    read_word(lx, tok);
    return true;
}

bool amx__bvh_next_token_on_line(bvh_lexer *lx, bvh_token *tok)
{
    skip_spaces(lx);
    if (lx->p == lx->end || is_break_at(lx, lx->p))
        return false;
    read_word(lx, tok);
    return true;
}

bool amx__bvh_skip_line(bvh_lexer *lx)
{
    while (lx->p < lx->end && !is_break_at(lx, lx->p))
        lx->p++;
    if (lx->p == lx->end)
        return false;
    consume_break(lx);
    return true;
}

bool amx__bvh_skip_blank_lines(bvh_lexer *lx)
{
    for (;;) {
        skip_spaces(lx);
        if (lx->p == lx->end)
            return false;
        if (!is_break_at(lx, lx->p))
            return true;
        consume_break(lx);
    }
}

static char lower_ascii(char c) { return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c; }

static bool equals_nocase(const char *text, size_t len, const char *word)
{
    size_t n = strlen(word);
    if (n != len)
        return false;
    for (size_t i = 0; i < n; i++)
        if (lower_ascii(text[i]) != lower_ascii(word[i]))
            return false;
    return true;
}

bool amx__bvh_token_is(const bvh_token *tok, const char *keyword) { return equals_nocase(tok->text, tok->len, keyword); }

int amx__bvh_token_print_len(const bvh_token *tok) { return tok->len > 40 ? 40 : (int)tok->len; }

/* "nan", "inf", "infinity" (after the sign): the non-finite spellings. */
static bool parse_special(const char *text, size_t len, double sign, double *out)
{
    if (equals_nocase(text, len, "nan")) {
        *out = (double)NAN;
        return true;
    }
    if (equals_nocase(text, len, "inf") || equals_nocase(text, len, "infinity")) {
        *out = sign * (double)INFINITY;
        return true;
    }
    return false;
}

/* Powers of ten exactly representable in a double. */
static const double k_exact_pow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* mantissa * 10^exp10; correctly rounded when mantissa < 2^53 and |exp10| <= 22. */
static double scale_pow10(uint64_t mantissa, long exp10)
{
    double m = (double)mantissa;
    if (mantissa == 0)
        return 0.0;
    if (exp10 >= 0 && exp10 <= 22)
        return m * k_exact_pow10[exp10];
    if (exp10 < 0 && exp10 >= -22)
        return m / k_exact_pow10[-exp10];
    return m * pow(10.0, (double)exp10);
}

/* Digits of [i, len) into *mantissa (first 19 significant digits; later
 * ones only shift *dropped). Returns the number of digits read. */
static size_t read_digits(const char *text, size_t len, size_t *i, uint64_t *mantissa, int *significant,
                          long *dropped)
{
    size_t count = 0;
    while (*i < len && text[*i] >= '0' && text[*i] <= '9') {
        unsigned digit = (unsigned)(text[*i] - '0');
        if (*significant < 19) {
            *mantissa = *mantissa * 10u + digit;
            if (*mantissa != 0)
                (*significant)++;
        } else {
            (*dropped)++;
        }
        (*i)++;
        count++;
    }
    return count;
}

/* Exponent digits, saturated so that absurd exponents still give 0 or inf. */
static bool read_exponent(const char *text, size_t len, size_t *i, long *exponent)
{
    long sign = 1, value = 0;
    if (*i < len && (text[*i] == '+' || text[*i] == '-'))
        sign = text[(*i)++] == '-' ? -1 : 1;
    size_t start = *i;
    while (*i < len && text[*i] >= '0' && text[*i] <= '9') {
        if (value < 100000)
            value = value * 10 + (long)(text[*i] - '0');
        (*i)++;
    }
    *exponent = sign * value;
    return *i > start;
}

bool amx__bvh_parse_double(const char *text, size_t len, double *out)
{
    size_t i = 0;
    double sign = 1.0;
    if (i < len && (text[i] == '+' || text[i] == '-'))
        sign = text[i++] == '-' ? -1.0 : 1.0;
    if (parse_special(text + i, len - i, sign, out))
        return true;
    uint64_t mantissa = 0;
    int significant = 0;
    long dropped = 0; /* integer digits beyond the 19 kept: each scales by 10 */
    size_t int_digits = read_digits(text, len, &i, &mantissa, &significant, &dropped);
    long exp10 = dropped;
    size_t frac_digits = 0;
    if (i < len && text[i] == '.') {
        i++;
        long frac_dropped = 0;
        size_t before = i;
        frac_digits = read_digits(text, len, &i, &mantissa, &significant, &frac_dropped);
        /* kept fraction digits move the decimal point; dropped ones do not count */
        exp10 -= (long)(i - before) - frac_dropped;
    }
    if (int_digits + frac_digits == 0)
        return false;
    if (i < len && (text[i] == 'e' || text[i] == 'E')) {
        i++;
        long e = 0;
        if (!read_exponent(text, len, &i, &e))
            return false;
        exp10 += e;
    }
    if (i != len)
        return false;
    *out = sign * scale_pow10(mantissa, exp10);
    return true;
}

bool amx__bvh_parse_uint(const char *text, size_t len, uint64_t *out)
{
    if (len == 0)
        return false;
    uint64_t value = 0;
    for (size_t i = 0; i < len; i++) {
        if (text[i] < '0' || text[i] > '9')
            return false;
        unsigned digit = (unsigned)(text[i] - '0');
        value = value > (UINT64_MAX - digit) / 10u ? UINT64_MAX : value * 10u + digit;
    }
    *out = value;
    return true;
}
