/* BVH MOTION section, after the MOTION keyword:
 *
 *   Frames: N                (N >= 1, <= the frame limit; "Frames:N" accepted)
 *   Frame Time: dt           (finite, > 0 seconds)
 *   N lines of values_per_frame numbers, one frame per line (blank lines skipped;
 *   anything after the N-th frame line is ignored)
 *
 * Values are stored as floats, frame-major; key k is at time k * dt. */
#include <math.h>
#include <string.h>

#include "bvh_internal.h"
#include "internal.h"

/* A keyword token that may carry its value glued on ("Frames:120"): *rest is
 * the glued part (len 0 when the value is the next token). */
static bool keyword_prefix(const bvh_token *tok, const char *keyword, bvh_token *rest)
{
    size_t n = strlen(keyword);
    if (tok->len < n)
        return false;
    bvh_token head = {tok->text, n, tok->line};
    if (!amx__bvh_token_is(&head, keyword))
        return false;
    rest->text = tok->text + n;
    rest->len = tok->len - n;
    rest->line = tok->line;
    return true;
}

/* The value token after `keyword` (glued or separate). */
static amx_result read_keyword_value(bvh_lexer *lx, const char *keyword, bvh_token *value, amx_error *err)
{
    bvh_token tok;
    if (!amx__bvh_next_token(lx, &tok))
        return amx__fail(err, AMX_ERR_TRUNCATED, "line %u: unexpected end of data, expected '%s'", lx->line, keyword);
    if (!keyword_prefix(&tok, keyword, value))
        return amx__fail(err, AMX_ERR_PARSE, "line %u: expected '%s', found '%.*s'", tok.line, keyword,
                         amx__bvh_token_print_len(&tok), tok.text);
    if (value->len == 0 && !amx__bvh_next_token_on_line(lx, value))
        return amx__fail(err, amx__bvh_remaining(lx) ? AMX_ERR_PARSE : AMX_ERR_TRUNCATED,
                         "line %u: '%s' without a value", tok.line, keyword);
    return AMX_OK;
}

static amx_result read_frame_count(bvh_document *doc, bvh_lexer *lx, amx_error *err)
{
    bvh_token value;
    amx_result r = read_keyword_value(lx, "Frames:", &value, err);
    if (r != AMX_OK)
        return r;
    uint64_t frames = 0;
    if (!amx__bvh_parse_uint(value.text, value.len, &frames))
        return amx__fail(err, AMX_ERR_PARSE, "line %u: frame count '%.*s' is not a whole number", value.line,
                         amx__bvh_token_print_len(&value), value.text);
    if (frames == 0)
        return amx__fail(err, AMX_ERR_NO_KEYS, "line %u: the file has no frames", value.line);
    if (frames > doc->max_frames)
        return amx__fail(err, AMX_ERR_LIMIT, "line %u: %.*s frames, more than the limit of %u", value.line,
                         amx__bvh_token_print_len(&value), value.text, doc->max_frames);
    doc->frame_count = (uint32_t)frames;
    return AMX_OK;
}

static amx_result read_frame_time(bvh_document *doc, bvh_lexer *lx, amx_error *err)
{
    bvh_token tok, value;
    if (!amx__bvh_next_token(lx, &tok))
        return amx__fail(err, AMX_ERR_TRUNCATED, "line %u: unexpected end of data, expected 'Frame Time:'", lx->line);
    if (!amx__bvh_token_is(&tok, "Frame"))
        return amx__fail(err, AMX_ERR_PARSE, "line %u: expected 'Frame Time:', found '%.*s'", tok.line,
                         amx__bvh_token_print_len(&tok), tok.text);
    amx_result r = read_keyword_value(lx, "Time:", &value, err);
    if (r != AMX_OK)
        return r;
    double dt = 0.0;
    if (!amx__bvh_parse_double(value.text, value.len, &dt))
        return amx__fail(err, AMX_ERR_PARSE, "line %u: frame time '%.*s' is not a number", value.line,
                         amx__bvh_token_print_len(&value), value.text);
    if (!isfinite(dt))
        return amx__fail(err, AMX_ERR_NON_FINITE, "line %u: frame time '%.*s' is not finite", value.line,
                         amx__bvh_token_print_len(&value), value.text);
    if (!(dt > 0.0))
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "line %u: frame time %g is not positive", value.line, dt);
    bvh_token extra;
    if (amx__bvh_next_token_on_line(lx, &extra))
        return amx__fail(err, AMX_ERR_PARSE, "line %u: unexpected '%.*s' after the frame time", extra.line,
                         amx__bvh_token_print_len(&extra), extra.text);
    doc->frame_time = dt;
    return AMX_OK;
}

/* times[k] = float(k * dt), which must stay finite and strictly increasing. */
static amx_result fill_times(bvh_document *doc, uint32_t line, amx_error *err)
{
    for (uint32_t k = 0; k < doc->frame_count; k++) {
        float t = (float)((double)k * doc->frame_time);
        if (!isfinite(t))
            return amx__fail(err, AMX_ERR_NON_FINITE, "line %u: frame time %g: frame %u at an infinite time",
                             line, doc->frame_time, k);
        if (k > 0 && !(t > doc->times[k - 1]))
            return amx__fail(err, AMX_ERR_VALUE_RANGE,
                             "line %u: frame time %g too small: frames %u and %u at the same float time", line,
                             doc->frame_time, k - 1, k);
        doc->times[k] = t;
    }
    return AMX_OK;
}

/* One value of a frame: a number that is finite as a float. */
static amx_result parse_value(const bvh_token *tok, uint32_t frame, uint32_t index, float *out, amx_error *err)
{
    double v = 0.0;
    if (!amx__bvh_parse_double(tok->text, tok->len, &v))
        return amx__fail(err, AMX_ERR_PARSE, "line %u: frame %u value %u '%.*s' is not a number", tok->line, frame,
                         index, amx__bvh_token_print_len(tok), tok->text);
    float f = (float)v;
    if (!isfinite(f))
        return amx__fail(err, AMX_ERR_NON_FINITE, "line %u: frame %u value %u '%.*s' is not a finite float",
                         tok->line, frame, index, amx__bvh_token_print_len(tok), tok->text);
    *out = f;
    return AMX_OK;
}

/* Frame `frame` from the next non-blank line into dest (values_per_frame
 * floats), or only checked when dest is NULL. */
static amx_result parse_frame(const bvh_document *doc, bvh_lexer *lx, uint32_t frame, float *dest, amx_error *err)
{
    const uint32_t expected = doc->values_per_frame;
    if (!amx__bvh_skip_blank_lines(lx))
        return amx__fail(err, AMX_ERR_TRUNCATED, "line %u: end of data after %u of %u frames", lx->line, frame,
                         doc->frame_count);
    const uint32_t line = lx->line;
    uint32_t count = 0;
    bvh_token tok;
    while (amx__bvh_next_token_on_line(lx, &tok)) {
        if (count < expected) {
            float value = 0.0f;
            amx_result r = parse_value(&tok, frame, count, &value, err);
            if (r != AMX_OK)
                return r;
            if (dest)
                dest[count] = value;
        }
        if (count < UINT32_MAX)
            count++;
    }
    if (count < expected && amx__bvh_remaining(lx) == 0)
        return amx__fail(err, AMX_ERR_TRUNCATED, "line %u: end of data in frame %u after %u of %u values", line,
                         frame, count, expected);
    if (count != expected)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "line %u: frame %u has %u values, expected %u", line, frame,
                         count, expected);
    return AMX_OK;
}

static amx_result parse_frames(const bvh_document *doc, bvh_lexer *lx, float *values, amx_error *err)
{
    for (uint32_t k = 0; k < doc->frame_count; k++) {
        float *dest = values ? values + (size_t)k * doc->values_per_frame : NULL;
        amx_result r = parse_frame(doc, lx, k, dest, err);
        if (r != AMX_OK)
            return r;
    }
    /* Lines after the announced frames are ignored, as three.js and Assimp do
     * (some exporters write one frame more than they announce). */
    return AMX_OK;
}

/* True when the remaining bytes can hold the frames: each value needs a byte
 * and a separator, so N frames of C values need at least 2 N C - 1 bytes. */
static bool frames_can_fit(const bvh_document *doc, const bvh_lexer *lx)
{
    size_t need = 0;
    if (!amx__size_mad((size_t)doc->frame_count, 2u * (size_t)doc->values_per_frame, 0, &need))
        return false;
    return need - 1u <= amx__bvh_remaining(lx);
}

static amx_result allocate_frames(bvh_document *doc, amx_error *err)
{
    size_t values_size = 0;
    if (!amx__size_mad((size_t)doc->frame_count, (size_t)doc->values_per_frame * sizeof(float), 0, &values_size))
        return amx__fail(err, AMX_ERR_LIMIT, "bvh: %u frames of %u values overflow", doc->frame_count,
                         doc->values_per_frame);
    size_t times_size = (size_t)doc->frame_count * sizeof(float);
    doc->values = (float *)amx__alloc(&doc->allocator, values_size, _Alignof(float));
    if (!doc->values)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "bvh: out of memory for %u frames (%zu bytes)",
                         doc->frame_count, values_size);
    doc->values_size = values_size;
    doc->times = (float *)amx__alloc(&doc->allocator, times_size, _Alignof(float));
    if (!doc->times)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "bvh: out of memory for %u key times", doc->frame_count);
    return AMX_OK;
}

amx_result amx__bvh_parse_motion(bvh_document *doc, bvh_lexer *lx, amx_error *err)
{
    const uint32_t motion_line = lx->line;
    if (doc->values_per_frame == 0)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "line %u: no joint has channels", motion_line);
    amx_result r = read_frame_count(doc, lx, err);
    if (r == AMX_OK)
        r = read_frame_time(doc, lx, err);
    if (r != AMX_OK)
        return r;
    const uint32_t time_line = lx->line;
    if (!frames_can_fit(doc, lx)) {
        /* A frame count the data cannot hold: find and report the defect
         * without allocating for the announced count. */
        r = parse_frames(doc, lx, NULL, err);
        return r != AMX_OK ? r
                           : amx__fail(err, AMX_ERR_TRUNCATED, "line %u: data too short for %u frames", time_line,
                                       doc->frame_count);
    }
    r = allocate_frames(doc, err);
    if (r == AMX_OK)
        r = fill_times(doc, time_line, err);
    if (r == AMX_OK)
        r = parse_frames(doc, lx, doc->values, err);
    return r;
}
