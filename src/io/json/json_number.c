/* Exact float <-> decimal text for the JSON format. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/json/json_internal.h"

/* FLT_MAX + half an ulp: doubles below it round to FLT_MAX, not infinity. */
#define AMX__FLT_ROUNDING_LIMIT 0x1.ffffffp127

bool amx__json_float_of(double d, float *out)
{
    if (!(fabs(d) < AMX__FLT_ROUNDING_LIMIT))
        return false;
    *out = fabs(d) > (double)FLT_MAX ? copysignf(FLT_MAX, (float)copysign(1.0, d)) : (float)d;
    return true;
}

static bool same_bits(float a, float b) { return memcmp(&a, &b, sizeof a) == 0; }

/* True when text reads back as f through both parsers. */
static bool reads_back(const char *text, float f)
{
    float via_double;
    return same_bits(strtof(text, NULL), f) && amx__json_float_of(strtod(text, NULL), &via_double) &&
           same_bits(via_double, f);
}

/* "%.<digits>g" of f into buf; true when it reads back as f. */
static bool format_reads_back(float f, int digits, char buf[AMX__JSON_NUMBER_SIZE], int *n)
{
    *n = snprintf(buf, AMX__JSON_NUMBER_SIZE, "%.*g", digits, (double)f);
    return reads_back(buf, f);
}

/* The fewest digits that read back, by bisection over 1..9: if p digits read
 * back, p + 1 do too (the nearest (p+1)-digit decimal is at least as close to
 * f as the p-digit one, which is also a (p+1)-digit decimal), and 9 always do
 * (a float has at most 9 significant decimal digits). About 3 tries instead
 * of up to 9. */
size_t amx__json_format_float(float f, char buf[AMX__JSON_NUMBER_SIZE])
{
    int lo = 1, hi = 9, n = 0, in_buf = 0; /* in_buf: the digits of buf's text */
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        in_buf = mid;
        if (format_reads_back(f, mid, buf, &n))
            hi = mid;
        else
            lo = mid + 1;
    }
    if (in_buf != hi)
        n = snprintf(buf, AMX__JSON_NUMBER_SIZE, "%.*g", hi, (double)f);
    return n > 0 ? (size_t)n : 0;
}
