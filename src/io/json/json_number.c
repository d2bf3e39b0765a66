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

size_t amx__json_format_float(float f, char buf[AMX__JSON_NUMBER_SIZE])
{
    int n = 0;
    for (int digits = 1; digits <= 9; digits++) {
        n = snprintf(buf, AMX__JSON_NUMBER_SIZE, "%.*g", digits, (double)f);
        if (reads_back(buf, f))
            break; /* 9 digits always read back (a float has at most 9 significant decimal digits) */
    }
    return n > 0 ? (size_t)n : 0;
}
