/* Markers crossed between two local times, across loops and in both
 * directions (rules in include/animix/markers.h). */
#include <math.h>
#include <string.h>

#include "animix/animation_set.h"
#include "animix/markers.h"
#include "internal.h"

/* Most periods one query may cross (a larger jump is AMX_ERR_LIMIT). */
#define MAX_PERIODS 1000000.0

/* Receives crossings in order; `count` counts them all, `put` stores the ones
 * that fit in the caller's buffer. */
typedef struct marker_sink {
    void (*put)(struct marker_sink *s, const amx_marker *m);
    size_t count;
    void *out;
    size_t capacity;
    uint32_t slot, animation; /* for play-list sinks */
} marker_sink;

static void sink_add(marker_sink *s, double time, float key_time, uint32_t key, const char *name)
{
    amx_marker m = {time, key_time, key, name};
    if (s->count < s->capacity)
        s->put(s, &m);
    s->count++;
}

static void put_marker(marker_sink *s, const amx_marker *m) { ((amx_marker *)s->out)[s->count] = *m; }

static void put_playlist_marker(marker_sink *s, const amx_marker *m)
{
    amx_playlist_marker *pm = &((amx_playlist_marker *)s->out)[s->count];
    pm->slot = s->slot;
    pm->animation = s->animation;
    pm->marker = *m;
}

static double clamp_time(double t, double begin, double end) { return t < begin ? begin : t > end ? end : t; }

/* Keys of one period shifted by `shift`, whose shifted time lies in
 * (lo, hi] (forward) or [lo, hi) (backward, reported from the top down). */
static void cross_period(const amx_track_desc *d, double shift, double lo, double hi, bool forward, marker_sink *s)
{
    if (forward) {
        for (uint32_t k = 0; k < d->key_count; k++) {
            double t = (double)d->times[k] + shift;
            if (t > lo && t <= hi)
                sink_add(s, t, d->times[k], k, d->values.s[k]);
        }
    } else {
        for (uint32_t k = d->key_count; k-- > 0;) {
            double t = (double)d->times[k] + shift;
            if (t >= lo && t < hi)
                sink_add(s, t, d->times[k], k, d->values.s[k]);
        }
    }
}

static amx_result cross_looping(const amx_track_desc *d, double begin, double period, double t0, double t1,
                                marker_sink *s)
{
    bool forward = t1 > t0;
    double lo = forward ? t0 : t1, hi = forward ? t1 : t0;
    double first = floor((lo - begin) / period) - 1.0, last = floor((hi - begin) / period) + 1.0;
    if (!(last - first <= MAX_PERIODS))
        return AMX_ERR_LIMIT;
    /* Counted steps: beyond 2^53 periods k + 1 == k, and a loop on k itself
     * would never end; a period index that rounds to the previous one is
     * skipped (its markers were reported). */
    double steps = last - first, previous = 0.0;
    for (double i = 0.0; i <= steps; i += 1.0) {
        double k = forward ? first + i : last - i;
        if (i > 0.0 && k == previous)
            continue;
        previous = k;
        cross_period(d, k * period, lo, hi, forward, s);
    }
    return AMX_OK;
}


/* Feeds every crossing to the sink (checks as amx_markers_crossed). */
static amx_result cross(const amx_track *track, float begin, float end, bool loop, double t0, double t1,
                        marker_sink *s)
{
    if (amx_track_get_type(track) != AMX_TYPE_STRING)
        return AMX_ERR_TYPE_MISMATCH;
    if (!isfinite(t0) || !isfinite(t1) || !isfinite(begin) || !isfinite(end))
        return AMX_ERR_NON_FINITE;
    if (end < begin)
        return AMX_ERR_INVALID_RANGE;
    amx_track_desc d;
    amx_track_get_desc(track, &d);
    double period = (double)end - (double)begin;
    if (t0 == t1 || d.key_count == 0)
        return AMX_OK;
    if (loop && period > 0.0)
        return cross_looping(&d, (double)begin, period, t0, t1, s);
    double a = clamp_time(t0, (double)begin, (double)end), b = clamp_time(t1, (double)begin, (double)end);
    if (a != b)
        cross_period(&d, 0.0, a < b ? a : b, a < b ? b : a, a < b, s);
    return AMX_OK;
}

amx_result amx_markers_crossed(const amx_track *track, float begin, float end, bool loop, double t0, double t1,
                               amx_marker *out, size_t capacity, size_t *count)
{
    if (!track || !count || (capacity && !out))
        return AMX_ERR_INVALID_ARGUMENT;
    marker_sink s = {put_marker, 0, out, capacity, 0, 0};
    amx_result r = cross(track, begin, end, loop, t0, t1, &s);
    if (r == AMX_OK)
        *count = s.count;
    return r;
}

/* ---- play lists ---- */

amx_result amx_playlist_markers(const amx_playlist *pl, const char *track_name, double g0, double g1,
                                amx_playlist_marker *out, size_t capacity, size_t *count)
{
    if (!pl || !track_name || !count || (capacity && !out))
        return AMX_ERR_INVALID_ARGUMENT;
    if (!pl->set)
        return AMX_ERR_NO_ANIMATION_SET;
    if (!isfinite(g0) || !isfinite(g1))
        return AMX_ERR_NON_FINITE;
    marker_sink s = {put_playlist_marker, 0, out, capacity, 0, 0};
    for (uint32_t slot = 0; slot < AMX_PLAYLIST_SLOT_COUNT; slot++) {
        const amx_playlist_slot *ps = &pl->slots[slot];
        uint32_t index;
        if (ps->animation < 0 || (uint32_t)ps->animation >= amx_animation_set_animation_count(pl->set))
            continue;
        const amx_animation *anim = amx_animation_set_animation(pl->set, (uint32_t)ps->animation);
        if (amx_animation_find_track(anim, track_name, &index) != AMX_OK)
            continue;
        float begin = amx_animation_begin(anim), end = amx_animation_end(anim);
        double speed = (double)ps->speed;
        double t0 = (double)begin + (g0 - ps->time_origin) * speed, t1 = (double)begin + (g1 - ps->time_origin) * speed;
        s.slot = slot;
        s.animation = (uint32_t)ps->animation;
        amx_result r = cross(amx_animation_track(anim, index), begin, end, ps->wrap == AMX_WRAP_MODE_REPEAT, t0, t1, &s);
        if (r != AMX_OK)
            return r;
    }
    *count = s.count;
    return AMX_OK;
}
