/* Helpers shared by the track tests: descriptors, building, evaluation, and
 * the failure check every validation test uses. */
#ifndef AMX_TRACK_HELPERS_H
#define AMX_TRACK_HELPERS_H

#include <string.h>

#include "animix/track.h"
#include "harness.h"

static inline amx_track_desc keyed(amx_track_kind kind, amx_type type, uint32_t n, const float *times)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.type = type;
    d.key_count = n;
    d.times = times;
    return d;
}

static inline amx_track *make(const amx_track_desc *d)
{
    amx_track *t = NULL;
    amx_error err;
    memset(&err, 0, sizeof err);
    amx_result r = amx_track_create(d, NULL, &t, &err);
    CHECK_MSG(r == AMX_OK, "amx_track_create: %s (%s)", amx_result_name(r), err.message);
    return t;
}

/* Evaluation into a value pre-filled with garbage (so a partial write shows). */
static inline amx_value eval_at(const amx_track *t, float time)
{
    amx_value v;
    memset(&v, 0xAB, sizeof v);
    CHECK_RESULT(amx_track_eval(t, time, NULL, &v), AMX_OK);
    return v;
}

static inline float eval_f(const amx_track *t, float time)
{
    amx_value v = eval_at(t, time);
    CHECK_EQ_INT(v.type, AMX_TYPE_FLOAT);
    return v.as.f;
}

static inline int32_t eval_i(const amx_track *t, float time)
{
    amx_value v = eval_at(t, time);
    CHECK_EQ_INT(v.type, AMX_TYPE_INT);
    return v.as.i;
}

static inline amx_quat eval_q(const amx_track *t, float time)
{
    amx_value v = eval_at(t, time);
    CHECK_EQ_INT(v.type, AMX_TYPE_QUAT);
    return v.as.q;
}

static int track_sentinel_object;
#define SENTINEL ((amx_track *)(void *)&track_sentinel_object)

/* amx_track_create must fail with code, leave *out untouched, allocate nothing
 * and (when needle is set) put needle in the message. */
static inline void expect_fail(const amx_track_desc *d, amx_result code, const char *needle)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_track *out = SENTINEL;
    amx_error err;
    memset(&err, 0, sizeof err);
    CHECK_RESULT(amx_track_create(d, &ta.allocator, &out, &err), code);
    CHECK(out == SENTINEL);
    CHECK_EQ_INT(ta.live_blocks, 0);
    CHECK_EQ_INT(err.code, code);
    CHECK(err.message[0] != '\0');
    if (needle)
        CHECK_MSG(strstr(err.message, needle) != NULL, "message '%s' lacks '%s'", err.message, needle);
}

#endif /* AMX_TRACK_HELPERS_H */
