/* Building compressed clips (compress.h): binding, the frame grid, channel
 * classification, quantisation with per-channel budgets from the chain,
 * keyframe reduction checked on every joint below the channel's bone, and
 * the clip's one block.
 *
 * Working memory: the bound tracks, block A (frame times, reference and current
 * local values and model frames for every frame and bone, per-bone figures),
 * block B (per animated channel: its encoding, decoded frame values, codes,
 * kept flags; the reduction's stack), both freed before returning. */
#include <stdio.h>
#include <stdlib.h>

#include "compress/compress_internal.h"
#include "skeleton/skeleton_internal.h"

/* Share of the tolerances quantisation may use (the rest is for reduction). */
#define QUANT_SHARE 0.8
/* Reduction passes, as fractions of the tolerances. */
static const double reduction_passes[] = {0.5, 0.75, 0.95};
/* Second-order margin of the rotation bound 2 delta / w_min. */
#define ROT_BOUND_MARGIN 1.05
/* Rotations whose relative w falls below this are kept raw. */
#define MIN_RELATIVE_W 0.05
/* Automatic grids: highest detected key rate, grid tolerance in frames. */
#define MAX_DETECTED_RATE 1000.0
#define GRID_TOLERANCE 1e-4
/* Automatic grids of curve sources: the rates tried in turn (Hz); the first
 * whose measured error (frames and between) is within the tolerances is kept,
 * else the last (the cap). */
static const double curve_rates[] = {30.0, 60.0, 120.0, 240.0, 480.0};
#define CURVE_RATE_COUNT (sizeof curve_rates / sizeof curve_rates[0])
/* A rate whose measured error exceeds the tolerances by at most 1 / MIN_SCALE
 * is built again with the tolerances scaled by MARGIN tol / error (the
 * reduction checks the frames; between them curves add a little). */
#define CURVE_RETRY_MARGIN 0.97
#define CURVE_RETRY_MIN_SCALE 0.5
/* Floats searched on each side of a computed step time for the exact change. */
#define STEP_SEARCH_ULPS 4
/* Step times examined at most (key times and their loop repeats), per frame limit. */
#define STEP_CANDIDATES_PER_FRAME 8u
/* Budget halvings tried when the quantised chain exceeds its share; growth steps. */
#define MAX_QUANT_ROUNDS 12
#define GROW_STEPS 8
#define GROW_FACTOR 1.5

enum { KIND_REST = 0, KIND_CONST = 1, KIND_ANIM = 2 };

/* One animated channel while building. */
typedef struct chan_work {
    amx__cchannel ch;  /* encoding (bit_offset, first_key, key_count filled at emit) */
    amx_quat ref;      /* reference rotation */
    uint32_t index;    /* 3 b + c */
    double budget;     /* local error budget: model units (vectors) or radians */
    double w_min;      /* smallest relative w (rotations) */
    bool constant;     /* reduced to a constant */
    bool dense;        /* every frame kept, stored without frame numbers */
    float value[4];    /* its value then */
} chan_work;

typedef struct build {
    const amx_skeleton *s;
    const amx_bone_desc *bones;
    amx__coptions o;
    amx_allocator alloc;
    uint32_t n, frames;
    float begin, end;
    double delta;            /* 0: time table */
    bool loops;
    double curve_rate;       /* grid of curve sources without options->sample_rate */
    bool curve_grid;         /* the grid is curve_rate (the caller's rate search) */
    double share;            /* of the tolerances for quantisation */
    uint64_t source_keys;
    const amx_track **tracks; /* [3 n] bound tracks (their own allocation) */
    size_t tracks_size;
    /* block A */
    void *block_a;
    size_t size_a;
    float *times;            /* [frames] */
    uint8_t *kind;           /* [3 n] KIND_* */
    uint32_t *chan_of;       /* [3 n] index in chans of an animated channel */
    amx__clocal *ref_local, *cur_local; /* [frames * n] */
    amx__cmodel *ref_model, *cur_model; /* [frames * n] */
    amx__cmodel *tmp;        /* [n] */
    uint8_t *in_sub;         /* [n] */
    double *reach;           /* [n] R_b: largest distance to a point below b */
    double *gain;            /* [n] bound of the parent's model scale */
    double *min_scale;       /* [n] smallest |scale| of the bone */
    uint32_t *depth_all, *depth_rot, *below_all, *below_rot; /* [n] */
    /* block B */
    void *block_b;
    size_t size_b;
    uint32_t chan_count, rot_count;
    chan_work *chans;        /* [chan_count], rotations first */
    float *qval;             /* [chan_count * frames * 4] decoded values */
    uint32_t *codes;         /* [chan_count * frames * 4] */
    uint8_t *kept;           /* [chan_count * frames] */
    uint32_t *stack;         /* [2 * frames] */
} build;

static amx__clocal *local_at(amx__clocal *a, const build *w, uint32_t f, uint32_t b)
{
    return &a[(size_t)f * w->n + b];
}

static amx__cmodel *model_at(amx__cmodel *a, const build *w, uint32_t f, uint32_t b)
{
    return &a[(size_t)f * w->n + b];
}

static void get_value(const amx__clocal *l, int c, float *v)
{
    if (c == AMX__CC_ROT) {
        v[0] = l->rot.x, v[1] = l->rot.y, v[2] = l->rot.z, v[3] = l->rot.w;
        return;
    }
    amx_vec3 x = c == AMX__CC_POS ? l->pos : l->scale;
    v[0] = x.x, v[1] = x.y, v[2] = x.z, v[3] = 0.0f;
}

static void set_value(amx__clocal *l, int c, const float *v)
{
    if (c == AMX__CC_ROT)
        l->rot = amx_quat_make(v[0], v[1], v[2], v[3]);
    else if (c == AMX__CC_POS)
        l->pos = amx_vec3_make(v[0], v[1], v[2]);
    else
        l->scale = amx_vec3_make(v[0], v[1], v[2]);
}

/* ---- the frame grid ---- */

static int compare_floats(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* Sorts t[n] and drops repeated values and those outside [lo, hi]; the count left. */
static size_t sort_unique(float *t, size_t n, float lo, float hi)
{
    qsort(t, n, sizeof *t, compare_floats);
    size_t u = 0;
    for (size_t i = 0; i < n; i++)
        if (t[i] >= lo && t[i] <= hi && (u == 0 || t[i] != t[u - 1]))
            t[u++] = t[i];
    return u;
}

/* Whether a track holds each key until the next one: CONSTANT, or BEZIER
 * with every key a step (the last one too when a loop gap follows it). */
static bool hold_track(const amx_track *t)
{
    amx_track_kind k = amx_track_get_kind(t);
    if (k == AMX_TRACK_KIND_CONSTANT)
        return true;
    if (k != AMX_TRACK_KIND_BEZIER)
        return false;
    amx_track_desc d;
    amx_track_get_desc(t, &d);
    uint32_t n = d.key_count;
    if (!d.step || n == 0)
        return false;
    for (uint32_t j = 0; j + 1u < n; j++)
        if (!d.step[j])
            return false;
    double period = (double)amx_track_end(t) - (double)amx_track_begin(t);
    bool gap = amx_track_loops(t) && period > (double)d.times[n - 1u] - (double)d.times[0];
    return !gap || d.step[n - 1u];
}

/* A curve: BEZIER (but for holds) or TCB. */
static bool curve_track(const amx_track *t)
{
    amx_track_kind k = amx_track_get_kind(t);
    return k == AMX_TRACK_KIND_TCB || (k == AMX_TRACK_KIND_BEZIER && !hold_track(t));
}

/* True when every key of the bound tracks lies within GRID_TOLERANCE frames
 * of the grid begin + k d. */
static bool keys_on_grid(const build *w, double d)
{
    if (!(d > 0.0) || !isfinite(d) || 1.0 / d > MAX_DETECTED_RATE)
        return false;
    for (uint32_t i = 0; i < 3u * w->n; i++) {
        const amx_track *t = w->tracks[i];
        for (uint32_t j = 0; t && j < amx_track_key_count(t); j++) {
            double u = ((double)amx_track_key_time(t, j) - (double)w->begin) / d;
            if (fabs(u - floor(u + 0.5)) > GRID_TOLERANCE)
                return false;
        }
    }
    return true;
}

/* Whether a bound track is a curve (BEZIER, TCB), and the key interval of a
 * uniform grid holding every key (0 when there is none). Float key times
 * drift from k d by up to an ulp of t, so the candidates are the smallest
 * interval and the longest track's mean interval, each fitted to the
 * longest track's span. */
static double key_grid(const build *w, bool *curves)
{
    double d = (double)INFINITY, span = 0.0, mean = 0.0;
    *curves = false;
    for (uint32_t i = 0; i < 3u * w->n; i++) {
        const amx_track *t = w->tracks[i];
        uint32_t n = t ? amx_track_key_count(t) : 0u;
        if (!t)
            continue;
        *curves = *curves || curve_track(t);
        for (uint32_t j = 1; j < n; j++) {
            double g = (double)amx_track_key_time(t, j) - (double)amx_track_key_time(t, j - 1u);
            d = g > 0.0 && g < d ? g : d;
        }
        double g = n > 1u ? (double)amx_track_key_time(t, n - 1u) - (double)amx_track_key_time(t, 0) : 0.0;
        if (g > span)
            span = g, mean = g / (double)(n - 1u);
    }
    if (!isfinite(d) || !(span > 0.0))
        return 0.0;
    const double candidates[2] = {span / floor(span / d + 0.5), span / floor(span / mean + 0.5)};
    for (int c = 0; c < 2; c++)
        if (keys_on_grid(w, candidates[c]))
            return candidates[c];
    return 0.0;
}

/* Sorted distinct key times of the bound tracks (plus begin and end) into
 * *out (allocated), their count in *count. */
static amx_result key_union(build *w, float **out, size_t *out_size, uint32_t *count, amx_error *err)
{
    size_t total = 2;
    for (uint32_t i = 0; i < 3u * w->n; i++)
        if (w->tracks[i])
            total += amx_track_key_count(w->tracks[i]);
    size_t bytes;
    if (!amx__size_mad(total, sizeof(float), 0, &bytes))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: size overflow");
    float *t = (float *)amx__alloc(&w->alloc, bytes, _Alignof(float));
    if (!t)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: out of memory");
    size_t m = 0;
    t[m++] = w->begin;
    t[m++] = w->end;
    for (uint32_t i = 0; i < 3u * w->n; i++)
        for (uint32_t j = 0; w->tracks[i] && j < amx_track_key_count(w->tracks[i]); j++)
            t[m++] = amx_track_key_time(w->tracks[i], j);
    size_t u = sort_unique(t, m, w->begin, w->end);
    *out = t;
    *out_size = bytes;
    *count = u > AMX_COMPRESS_MAX_FRAMES ? AMX_COMPRESS_MAX_FRAMES + 1u : (uint32_t)u;
    return AMX_OK;
}

/* The first float within STEP_SEARCH_ULPS of (float)c where bound channel ci
 * takes another value than at the float before (the source's own rounding of
 * its loop wrap decides): false when there is none (equal keys). */
static bool step_change(const build *w, uint32_t ci, double c, float *out)
{
    const amx_bone_desc *bone = &w->bones[ci / 3u];
    int channel = (int)(ci % 3u);
    float x = (float)c, prev[4], v[4];
    for (int k = 0; k <= STEP_SEARCH_ULPS; k++)
        x = nextafterf(x, -INFINITY);
    amx__csource_value(bone, channel, w->tracks[ci], x, prev);
    for (int k = 0; k < 2 * STEP_SEARCH_ULPS + 1; k++) {
        x = nextafterf(x, INFINITY);
        amx__csource_value(bone, channel, w->tracks[ci], x, v);
        if (memcmp(v, prev, sizeof v) != 0) {
            *out = x;
            return true;
        }
        memcpy(prev, v, sizeof v);
    }
    return false;
}

/* Loop repeats of a hold track's keys that may fall in [begin, end]: the
 * first repeat *first and their count (1 without a loop). */
static double loop_repeats(const build *w, const amx_track *t, double *first)
{
    double period = (double)amx_track_end(t) - (double)amx_track_begin(t), t0 = (double)amx_track_key_time(t, 0);
    *first = 0.0;
    if (!amx_track_loops(t) || !(period > 0.0))
        return 1.0;
    *first = floor(((double)w->begin - t0) / period) - 1.0;
    return floor(((double)w->end - t0) / period) + 2.0 - *first;
}

/* The times in (begin, end) where a bound hold track changes value (its key
 * times and their loop repeats, exact), sorted, into *out (allocated, or NULL
 * when there is none). */
static amx_result step_times(const build *w, float **out, size_t *out_size, uint32_t *count, amx_error *err)
{
    const double limit = (double)STEP_CANDIDATES_PER_FRAME * (double)AMX_COMPRESS_MAX_FRAMES;
    double total = 0.0, first;
    *out = NULL, *out_size = 0, *count = 0;
    for (uint32_t ci = 0; ci < 3u * w->n; ci++)
        if (w->tracks[ci] && amx_track_key_count(w->tracks[ci]) > 1u && hold_track(w->tracks[ci]))
            total += (double)amx_track_key_count(w->tracks[ci]) * loop_repeats(w, w->tracks[ci], &first);
    if (total == 0.0)
        return AMX_OK;
    if (!(total <= limit))
        return amx__fail(err, AMX_ERR_LIMIT,
                         "amx_compressed_clip_create: step tracks change value more than %.0f times (limit %u frames)",
                         total, (unsigned)AMX_COMPRESS_MAX_FRAMES);
    size_t bytes = (size_t)total * sizeof(float), m = 0;
    float *t = (float *)amx__alloc(&w->alloc, bytes, _Alignof(float));
    if (!t)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: out of memory");
    for (uint32_t ci = 0; ci < 3u * w->n; ci++) {
        const amx_track *tr = w->tracks[ci];
        if (!tr || amx_track_key_count(tr) < 2u || !hold_track(tr))
            continue;
        double repeats = loop_repeats(w, tr, &first);
        double period = (double)amx_track_end(tr) - (double)amx_track_begin(tr);
        for (double r = 0.0; r < repeats; r++)
            for (uint32_t k = 0; k < amx_track_key_count(tr); k++) {
                double c = (double)amx_track_key_time(tr, k) + (repeats > 1.0 ? (first + r) * period : 0.0);
                float x;
                if (step_change(w, ci, c, &x) && x > w->begin && x < w->end)
                    t[m++] = x;
            }
    }
    *count = (uint32_t)sort_unique(t, m, w->begin, w->end);
    *out = t, *out_size = bytes;
    return AMX_OK;
}

/* Every time where a hold track changes value must be a frame (else its
 * channel would change at the next frame): when one is not, the grid (uniform,
 * or the table *table) becomes a time table holding them. On failure *table
 * is freed. */
static amx_result add_step_frames(build *w, float **table, size_t *table_size, amx_error *err)
{
    float *steps;
    size_t steps_size;
    uint32_t n;
    amx_result r = step_times(w, &steps, &steps_size, &n, err);
    bool present = true;
    for (uint32_t i = 0, f = 0; r == AMX_OK && i < n && present; i++) {
        if (*table) {
            while (f < w->frames && (*table)[f] < steps[i])
                f++;
            present = f < w->frames && (*table)[f] == steps[i];
        } else {
            double u = floor(((double)steps[i] - (double)w->begin) / w->delta + 0.5);
            present = u >= 0.0 && u < (double)w->frames &&
                      (float)((double)w->begin + u * w->delta) == steps[i];
        }
    }
    size_t bytes, m = 0;
    float *merged = NULL;
    if (r == AMX_OK && !present) {
        bytes = ((size_t)w->frames + n) * sizeof(float);
        merged = (float *)amx__alloc(&w->alloc, bytes, _Alignof(float));
        if (!merged)
            r = amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: out of memory");
    }
    if (merged) {
        for (uint32_t f = 0; f < w->frames; f++)
            merged[m++] = *table ? (*table)[f]
                                 : f == 0 ? w->begin
                                          : f + 1u == w->frames ? w->end
                                                                : (float)((double)w->begin + (double)f * w->delta);
        memcpy(merged + m, steps, (size_t)n * sizeof(float));
        m = sort_unique(merged, m + n, w->begin, w->end);
        amx__free(&w->alloc, *table, *table_size);
        *table = merged, *table_size = bytes;
        w->delta = 0.0;
        if (m > AMX_COMPRESS_MAX_FRAMES)
            r = amx__fail(err, AMX_ERR_LIMIT,
                          "amx_compressed_clip_create: %zu frames with the times of the step keys (limit %u; lower "
                          "sample_rate)",
                          m, (unsigned)AMX_COMPRESS_MAX_FRAMES);
        w->frames = (uint32_t)(m > AMX_COMPRESS_MAX_FRAMES ? AMX_COMPRESS_MAX_FRAMES : m);
    }
    amx__free(&w->alloc, steps, steps_size);
    if (r != AMX_OK) {
        amx__free(&w->alloc, *table, *table_size);
        *table = NULL;
    }
    return r;
}

/* Chooses the grid: w->frames, w->delta; *table (allocated, or NULL) holds
 * the times of an irregular grid. */
static amx_result choose_grid(build *w, float **table, size_t *table_size, amx_error *err)
{
    double duration = (double)w->end - (double)w->begin, rate = w->o.sample_rate;
    *table = NULL;
    bool keyed = false;
    for (uint32_t i = 0; i < 3u * w->n; i++)
        keyed = keyed || (w->tracks[i] && amx_track_key_count(w->tracks[i]) > 0);
    if (!keyed || !(duration > 0.0)) {
        w->frames = 1;
        w->delta = 1.0;
        return AMX_OK;
    }
    if (!(rate > 0.0)) {
        bool curves;
        double interval = key_grid(w, &curves);
        if (curves)
            rate = w->curve_rate, w->curve_grid = true;
        else if (interval > 0.0)
            rate = 1.0 / interval;
        else {
            amx_result r = key_union(w, table, table_size, &w->frames, err);
            if (r == AMX_OK && w->frames > AMX_COMPRESS_MAX_FRAMES) {
                amx__free(&w->alloc, *table, *table_size);
                *table = NULL;
                return amx__fail(err, AMX_ERR_LIMIT,
                                 "amx_compressed_clip_create: more than %u distinct key times (set sample_rate)",
                                 (unsigned)AMX_COMPRESS_MAX_FRAMES);
            }
            w->delta = 0.0;
            return r == AMX_OK ? add_step_frames(w, table, table_size, err) : r;
        }
    }
    double intervals = floor(duration * rate + 0.5);
    if (intervals < 1.0)
        intervals = 1.0;
    if (intervals >= (double)AMX_COMPRESS_MAX_FRAMES)
        return amx__fail(err, AMX_ERR_LIMIT,
                         "amx_compressed_clip_create: %.0f frames at %g Hz over %g s (limit %u; lower sample_rate)",
                         intervals + 1.0, rate, duration, (unsigned)AMX_COMPRESS_MAX_FRAMES);
    w->frames = (uint32_t)intervals + 1u;
    w->delta = duration / intervals;
    return add_step_frames(w, table, table_size, err);
}

/* ---- working memory ---- */

static bool carve(size_t *off, size_t count, size_t elem, size_t align, size_t *start)
{
    size_t bytes;
    return amx__size_mad(count, elem, 0, &bytes) && amx__size_carve(off, bytes, align, start);
}

static amx_result alloc_a(build *w, amx_error *err)
{
    size_t fn, off = 0, o[17];
    size_t n = w->n;
    bool ok = amx__size_mad(w->frames, n, 0, &fn) && carve(&off, w->frames, sizeof(float), 4, &o[0]) &&
              carve(&off, 3 * n, 1, 1, &o[2]) && carve(&off, 3 * n, sizeof(uint32_t), 4, &o[16]) && carve(&off, fn, sizeof(amx__clocal), 4, &o[3]) &&
              carve(&off, fn, sizeof(amx__clocal), 4, &o[4]) &&
              carve(&off, fn, sizeof(amx__cmodel), _Alignof(amx__cmodel), &o[5]) &&
              carve(&off, fn, sizeof(amx__cmodel), _Alignof(amx__cmodel), &o[6]) &&
              carve(&off, n, sizeof(amx__cmodel), _Alignof(amx__cmodel), &o[7]) && carve(&off, n, 1, 1, &o[8]);
    for (int i = 0; i < 3 && ok; i++)
        ok = carve(&off, n, sizeof(double), _Alignof(double), &o[9 + i]);
    for (int i = 0; i < 4 && ok; i++)
        ok = carve(&off, n, sizeof(uint32_t), 4, &o[12 + i]);
    if (!ok)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: size overflow");
    unsigned char *p = (unsigned char *)amx__calloc(&w->alloc, off, _Alignof(max_align_t));
    if (!p)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: out of memory");
    w->block_a = p, w->size_a = off;
    w->times = (float *)(void *)(p + o[0]);
    w->kind = p + o[2];
    w->chan_of = (uint32_t *)(void *)(p + o[16]);
    w->ref_local = (amx__clocal *)(void *)(p + o[3]);
    w->cur_local = (amx__clocal *)(void *)(p + o[4]);
    w->ref_model = (amx__cmodel *)(void *)(p + o[5]);
    w->cur_model = (amx__cmodel *)(void *)(p + o[6]);
    w->tmp = (amx__cmodel *)(void *)(p + o[7]);
    w->in_sub = p + o[8];
    w->reach = (double *)(void *)(p + o[9]);
    w->gain = (double *)(void *)(p + o[10]);
    w->min_scale = (double *)(void *)(p + o[11]);
    w->depth_all = (uint32_t *)(void *)(p + o[12]);
    w->depth_rot = (uint32_t *)(void *)(p + o[13]);
    w->below_all = (uint32_t *)(void *)(p + o[14]);
    w->below_rot = (uint32_t *)(void *)(p + o[15]);
    return AMX_OK;
}

static amx_result alloc_b(build *w, amx_error *err)
{
    size_t off = 0, o[5], cf;
    bool ok = amx__size_mad(w->chan_count, w->frames, 0, &cf) &&
              carve(&off, w->chan_count, sizeof(chan_work), _Alignof(chan_work), &o[0]) &&
              carve(&off, cf, 4 * sizeof(float), 4, &o[1]) && carve(&off, cf, 4 * sizeof(uint32_t), 4, &o[2]) &&
              carve(&off, cf, 1, 1, &o[3]) && carve(&off, 2u * (size_t)w->frames, sizeof(uint32_t), 4, &o[4]);
    if (!ok)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: size overflow");
    unsigned char *p = (unsigned char *)amx__calloc(&w->alloc, off, _Alignof(max_align_t));
    if (!p)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: out of memory");
    w->block_b = p, w->size_b = off;
    w->chans = (chan_work *)(void *)(p + o[0]);
    w->qval = (float *)(void *)(p + o[1]);
    w->codes = (uint32_t *)(void *)(p + o[2]);
    w->kept = p + o[3];
    w->stack = (uint32_t *)(void *)(p + o[4]);
    return AMX_OK;
}

/* ---- reference frames and channel kinds ---- */

static void sample_reference(build *w)
{
    for (uint32_t f = 0; f < w->frames; f++)
        w->times[f] = w->delta > 0.0 ? (float)((double)w->begin + (double)f * w->delta) : w->times[f];
    for (uint32_t f = 0; f < w->frames; f++)
        for (uint32_t b = 0; b < w->n; b++) {
            float v[4];
            amx__clocal *l = local_at(w->ref_local, w, f, b);
            for (int c = 0; c < 3; c++) {
                amx__csource_value(&w->bones[b], c, w->tracks[3u * b + (uint32_t)c], w->times[f], v);
                set_value(l, c, v);
            }
        }
    memcpy(w->cur_local, w->ref_local, (size_t)w->frames * w->n * sizeof(amx__clocal));
}

/* Model frames of every bone at frame f from locals into models. */
static void compute_models(build *w, amx__clocal *locals, amx__cmodel *models, uint32_t f)
{
    for (uint32_t b = 0; b < w->n; b++) {
        int32_t p = w->bones[b].parent;
        amx__cmodel_compute(&w->bones[b], local_at(locals, w, f, b), p >= 0 ? model_at(models, w, f, (uint32_t)p) : NULL,
                            p >= 0 ? &local_at(locals, w, f, (uint32_t)p)->scale : NULL, model_at(models, w, f, b));
    }
}

static void classify(build *w)
{
    w->chan_count = w->rot_count = 0;
    for (uint32_t ci = 0; ci < 3u * w->n; ci++) {
        uint32_t b = ci / 3u;
        int c = (int)(ci % 3u);
        float rest[4], first[4], v[4];
        amx__clocal r = {w->bones[b].pos, w->bones[b].rot, w->bones[b].scale};
        get_value(&r, c, rest);
        get_value(local_at(w->ref_local, w, 0, b), c, first);
        bool is_rest = memcmp(first, rest, sizeof rest) == 0, is_const = true;
        for (uint32_t f = 1; f < w->frames && is_const; f++) {
            get_value(local_at(w->ref_local, w, f, b), c, v);
            is_const = memcmp(v, first, sizeof v) == 0;
        }
        w->kind[ci] = !is_const ? KIND_ANIM : is_rest ? KIND_REST : KIND_CONST;
        if (w->kind[ci] == KIND_ANIM) {
            w->chan_count++;
            w->rot_count += c == AMX__CC_ROT;
        }
    }
}

/* Chain figures: animated channels above each bone and below it, the reach
 * of each bone (largest distance to a joint or tip below it, over the clip),
 * the bound of its parent's model scale, its smallest scale. */
static void chain_figures(build *w)
{
    for (uint32_t b = 0; b < w->n; b++) {
        int32_t p = w->bones[b].parent;
        uint32_t own = 0, own_rot = w->kind[3u * b + AMX__CC_ROT] == KIND_ANIM;
        for (uint32_t c = 0; c < 3; c++)
            own += w->kind[3u * b + c] == KIND_ANIM;
        w->depth_all[b] = own + (p >= 0 ? w->depth_all[p] : 0u);
        w->depth_rot[b] = own_rot + (p >= 0 ? w->depth_rot[p] : 0u);
        w->below_all[b] = w->depth_all[b], w->below_rot[b] = w->depth_rot[b];
        double s_max = 0.0, s_min = (double)INFINITY;
        for (uint32_t f = 0; f < w->frames; f++) {
            amx_vec3 s = local_at(w->ref_local, w, f, b)->scale;
            const double a[3] = {fabs((double)s.x), fabs((double)s.y), fabs((double)s.z)};
            for (int k = 0; k < 3; k++)
                s_max = a[k] > s_max ? a[k] : s_max, s_min = a[k] < s_min ? a[k] : s_min;
        }
        w->min_scale[b] = s_min > 1e-6 ? s_min : 1e-6;
        w->gain[b] = p >= 0 ? w->gain[p] * w->reach[p] : 1.0; /* reach[p] holds p's s_max for now */
        w->reach[b] = s_max > 1.0 ? s_max : 1.0;
    }
    for (uint32_t b = w->n; b-- > 0;) {
        int32_t p = w->bones[b].parent;
        w->reach[b] = w->o.tip;
        if (p >= 0) {
            w->below_all[p] = w->below_all[b] > w->below_all[p] ? w->below_all[b] : w->below_all[p];
            w->below_rot[p] = w->below_rot[b] > w->below_rot[p] ? w->below_rot[b] : w->below_rot[p];
        }
    }
    for (uint32_t f = 0; f < w->frames; f++)
        for (uint32_t b = 0; b < w->n; b++) {
            const double *o = &model_at(w->ref_model, w, f, b)->m[9];
            for (int32_t a = w->bones[b].parent; a >= 0; a = w->bones[a].parent) {
                const double *q = &model_at(w->ref_model, w, f, (uint32_t)a)->m[9];
                double d = sqrt((o[0] - q[0]) * (o[0] - q[0]) + (o[1] - q[1]) * (o[1] - q[1]) +
                                (o[2] - q[2]) * (o[2] - q[2])) + w->o.tip;
                if (d > w->reach[a])
                    w->reach[a] = d;
            }
        }
}

/* ---- quantisation ---- */

static float *qval_at(const build *w, uint32_t i, uint32_t f) { return &w->qval[((size_t)i * w->frames + f) * 4u]; }
static uint32_t *codes_at(const build *w, uint32_t i, uint32_t f)
{
    return &w->codes[((size_t)i * w->frames + f) * 4u];
}

/* The components to quantise of channel i at frame f (relative rotation for QUANT rotations). */
static void components_of(const build *w, const chan_work *cw, uint32_t f, double *x)
{
    float v[4];
    get_value(local_at(w->ref_local, w, f, cw->index / 3u), (int)(cw->index % 3u), v);
    if (cw->ch.channel != AMX__CC_ROT || cw->ch.mode == AMX__CM_RAW) {
        for (int k = 0; k < 4; k++)
            x[k] = (double)v[k];
        return;
    }
    /* r = conj(g) q */
    amx__dquat rq = amx__dquat_mul(amx__dquat_conj(amx__dquat_of(cw->ref)),
                                   amx__dquat_make((double)v[0], (double)v[1], (double)v[2], (double)v[3]));
    const double r[4] = {rq.x, rq.y, rq.z, rq.w};
    double n = sqrt(amx__dquat_dot(rq, rq)), sign = r[3] < 0.0 ? -1.0 : 1.0;
    for (int k = 0; k < 4; k++)
        x[k] = sign * r[k] / n;
}

/* Reference rotation (normalised mean of the frames aligned to frame 0) and smallest relative w. */
static void rotation_reference(const build *w, chan_work *cw)
{
    double sum[4] = {0, 0, 0, 0};
    float first[4], v[4];
    uint32_t b = cw->index / 3u;
    get_value(local_at(w->ref_local, w, 0, b), AMX__CC_ROT, first);
    for (uint32_t f = 0; f < w->frames; f++) {
        get_value(local_at(w->ref_local, w, f, b), AMX__CC_ROT, v);
        double d = (double)(v[0] * first[0] + v[1] * first[1] + v[2] * first[2] + v[3] * first[3]);
        for (int k = 0; k < 4; k++)
            sum[k] += d < 0.0 ? -(double)v[k] : (double)v[k];
    }
    double n = sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2] + sum[3] * sum[3]);
    cw->ref = n > 1e-9 ? amx_quat_make((float)(sum[0] / n), (float)(sum[1] / n), (float)(sum[2] / n),
                                       (float)(sum[3] / n))
                       : amx_quat_make(first[0], first[1], first[2], first[3]);
    cw->ch.mode = AMX__CM_QUANT;
    cw->w_min = 1.0;
    for (uint32_t f = 0; f < w->frames; f++) {
        double x[4];
        components_of(w, cw, f, x);
        cw->w_min = x[3] < cw->w_min ? x[3] : cw->w_min;
    }
}

static void set_raw(chan_work *cw)
{
    cw->ch.mode = AMX__CM_RAW;
    cw->ch.components = cw->ch.channel == AMX__CC_ROT ? 4 : 3;
    for (int k = 0; k < 4; k++)
        cw->ch.bits[k] = k < cw->ch.components ? AMX__C_RAW_BITS : 0;
    memset(cw->ch.min, 0, sizeof cw->ch.min);
    memset(cw->ch.step, 0, sizeof cw->ch.step);
}

/* Codes and decoded values of every frame; returns the largest local error
 * (model units for vectors, radians for rotations). */
static double encode_channel(build *w, uint32_t i)
{
    chan_work *cw = &w->chans[i];
    double worst = 0.0;
    for (uint32_t f = 0; f < w->frames; f++) {
        double x[4];
        uint32_t *code = codes_at(w, i, f);
        float *q = qval_at(w, i, f), src[4];
        components_of(w, cw, f, x);
        for (unsigned k = 0; k < 4; k++) {
            code[k] = 0;
            if (k >= cw->ch.components)
                continue;
            if (cw->ch.mode == AMX__CM_RAW) {
                float v = (float)x[k];
                memcpy(&code[k], &v, sizeof v);
            } else if (k < 3 && cw->ch.bits[k] > 0) {
                double top = (double)((UINT32_C(1) << cw->ch.bits[k]) - 1u);
                double u = floor(((x[k] - (double)cw->ch.min[k]) / (double)cw->ch.step[k]) + 0.5);
                code[k] = (uint32_t)(u < 0.0 ? 0.0 : u > top ? top : u);
            }
        }
        amx__cdecode_codes(&cw->ch, cw->ref, code, q);
        get_value(local_at(w->ref_local, w, f, cw->index / 3u), (int)(cw->index % 3u), src);
        double e;
        if (cw->ch.channel == AMX__CC_ROT) {
            amx__dquat b = amx__dquat_make((double)q[0], (double)q[1], (double)q[2], (double)q[3]);
            e = amx__dquat_angle(amx__dquat_unit(amx_quat_make(src[0], src[1], src[2], src[3])), b);
        } else {
            double d0 = (double)q[0] - (double)src[0], d1 = (double)q[1] - (double)src[1],
                   d2 = (double)q[2] - (double)src[2];
            e = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        }
        worst = e > worst ? e : worst;
    }
    return worst;
}

/* Component ranges of channel i over the frames into min and hi. */
static void component_ranges(const build *w, chan_work *cw, double *hi)
{
    double lo[3] = {(double)INFINITY, (double)INFINITY, (double)INFINITY};
    hi[0] = hi[1] = hi[2] = -(double)INFINITY;
    for (uint32_t f = 0; f < w->frames; f++) {
        double x[4];
        components_of(w, cw, f, x);
        for (int k = 0; k < 3; k++)
            lo[k] = x[k] < lo[k] ? x[k] : lo[k], hi[k] = x[k] > hi[k] ? x[k] : hi[k];
    }
    for (int k = 0; k < 3; k++)
        cw->ch.min[k] = (float)lo[k];
}

/* Smallest width whose half step extent / (2^b - 1) / 2 is <= half (25 when none <= 24 is). */
static uint8_t width_for(double extent, double half)
{
    if (!(extent > 0.0))
        return 0;
    unsigned bits = 1;
    while (bits <= AMX__C_MAX_BITS && extent / (double)((UINT64_C(1) << bits) - 1u) / 2.0 > half)
        bits++;
    return (uint8_t)bits;
}

/* Widths for channel i within its budget (scaled by `scale`), then widened
 * until the measured error holds; raw when 24 bits do not suffice. */
static void quantise_channel(build *w, uint32_t i, double scale)
{
    chan_work *cw = &w->chans[i];
    double budget = cw->budget * scale, hi[3];
    bool rot = cw->ch.channel == AMX__CC_ROT;
    cw->ch.mode = AMX__CM_QUANT;
    cw->ch.components = 3;
    if (rot)
        rotation_reference(w, cw);
    if (rot && cw->w_min < MIN_RELATIVE_W) {
        set_raw(cw);
    } else {
        component_ranges(w, cw, hi);
        /* Per-component half step: budget / sqrt(3), through 2 delta / w_min for rotations. */
        double half = (rot ? budget * cw->w_min / (2.0 * ROT_BOUND_MARGIN) : budget) / sqrt(3.0);
        for (int k = 0; k < 3; k++)
            cw->ch.bits[k] = width_for(hi[k] - (double)cw->ch.min[k], half);
        cw->ch.bits[3] = 0;
    }
    for (;;) {
        bool raw = cw->ch.mode == AMX__CM_RAW;
        for (int k = 0; k < 3 && !raw; k++)
            raw = cw->ch.bits[k] > AMX__C_MAX_BITS;
        if (raw)
            set_raw(cw);
        for (int k = 0; k < 3 && !raw; k++)
            cw->ch.step[k] = cw->ch.bits[k] ? (float)((hi[k] - (double)cw->ch.min[k]) /
                                                      (double)((UINT32_C(1) << cw->ch.bits[k]) - 1u))
                                            : 0.0f;
        cw->ch.key_bits = 0;
        for (unsigned k = 0; k < cw->ch.components; k++)
            cw->ch.key_bits = (uint8_t)(cw->ch.key_bits + cw->ch.bits[k]);
        double e = encode_channel(w, i);
        if (raw || e <= budget)
            return;
        bool widened = false;
        for (int k = 0; k < 3; k++)
            if (cw->ch.bits[k])
                cw->ch.bits[k]++, widened = true;
        if (!widened) /* float rounding alone exceeds the budget */
            cw->ch.bits[0] = AMX__C_MAX_BITS + 1u;
    }
}

/* Local budgets from the chain (compress.h, step 3). */
static void channel_budgets(build *w)
{
    for (uint32_t i = 0; i < w->chan_count; i++) {
        chan_work *cw = &w->chans[i];
        uint32_t b = cw->index / 3u;
        double all = (double)w->below_all[b], pos = w->share * w->o.tol_pos / all;
        if (cw->ch.channel == AMX__CC_ROT) {
            double by_rot = w->share * w->o.tol_rot / (double)w->below_rot[b], by_pos = pos / w->reach[b];
            cw->budget = by_rot < by_pos ? by_rot : by_pos;
        } else if (cw->ch.channel == AMX__CC_POS) {
            cw->budget = pos / w->gain[b];
        } else {
            cw->budget = pos * w->min_scale[b] / w->reach[b];
        }
    }
}

/* Largest chain error of the current state relative to the tolerances. */
static double chain_ratio(build *w)
{
    double worst = 0.0;
    for (uint32_t f = 0; f < w->frames; f++) {
        compute_models(w, w->cur_local, w->cur_model, f);
        for (uint32_t b = 0; b < w->n; b++) {
            amx__cerror e;
            amx__cmodel_error(model_at(w->ref_model, w, f, b), model_at(w->cur_model, w, f, b), w->o.tip, &e);
            double p = (e.origin > e.tip ? e.origin : e.tip) / w->o.tol_pos, r = e.angle / w->o.tol_rot;
            worst = p > worst ? p : worst;
            worst = r > worst ? r : worst;
        }
    }
    return worst;
}

static void apply_quantised(build *w)
{
    for (uint32_t i = 0; i < w->chan_count; i++)
        for (uint32_t f = 0; f < w->frames; f++)
            set_value(local_at(w->cur_local, w, f, w->chans[i].index / 3u), (int)(w->chans[i].index % 3u),
                      qval_at(w, i, f));
}

static double quantise_all(build *w, double scale)
{
    for (uint32_t i = 0; i < w->chan_count; i++)
        quantise_channel(w, i, scale);
    apply_quantised(w);
    return chain_ratio(w);
}

/* Budgets halved until the quantised chain is within its share (else every
 * channel raw), then grown while it stays within it (the budgets add the
 * channels' worst cases; measured errors are smaller). */
static void quantise(build *w)
{
    double scale = 1.0;
    int round = 0;
    while (round < MAX_QUANT_ROUNDS && quantise_all(w, scale) > w->share)
        scale *= 0.5, round++;
    if (round == MAX_QUANT_ROUNDS) {
        for (uint32_t i = 0; i < w->chan_count; i++) {
            set_raw(&w->chans[i]);
            w->chans[i].ch.key_bits = (uint8_t)(w->chans[i].ch.components * AMX__C_RAW_BITS);
            (void)encode_channel(w, i);
        }
        apply_quantised(w);
        (void)chain_ratio(w); /* leaves cur_model up to date */
        return;
    }
    double good = scale, applied = scale;
    for (int i = 0; i < GROW_STEPS; i++) {
        applied = good * GROW_FACTOR;
        if (quantise_all(w, applied) > w->share)
            break;
        good = applied;
    }
    if (applied != good)
        (void)quantise_all(w, good);
}

/* ---- keyframe reduction ---- */

static uint32_t kept_count(const build *w, uint32_t i)
{
    uint32_t k = 0;
    for (uint32_t f = 0; f < w->frames; f++)
        k += w->kept[(size_t)i * w->frames + f];
    return k;
}


static void mark_subtree(build *w, uint32_t j)
{
    memset(w->in_sub, 0, w->n);
    w->in_sub[j] = 1;
    for (uint32_t k = j + 1u; k < w->n; k++) {
        int32_t p = w->bones[k].parent;
        w->in_sub[k] = (uint8_t)(p >= 0 && w->in_sub[p]);
    }
}

/* Bone j's subtree at frame f with channel c of j set to v: true when every
 * joint (origin, tips, rotation) is within the limits. commit: the state
 * (locals and models) takes the new value, no check. */
static bool frame_ok(build *w, uint32_t f, uint32_t j, int c, const float *v, double lim_pos, double lim_rot,
                     bool commit)
{
    amx__clocal lj = *local_at(w->cur_local, w, f, j);
    set_value(&lj, c, v);
    for (uint32_t k = j; k < w->n; k++) {
        if (!w->in_sub[k])
            continue;
        int32_t p = w->bones[k].parent;
        const amx__clocal *l = k == j ? &lj : local_at(w->cur_local, w, f, k);
        const amx__cmodel *pm = p < 0 ? NULL : k == j ? model_at(w->cur_model, w, f, (uint32_t)p) : &w->tmp[p];
        const amx_vec3 *ps = p < 0 ? NULL : (uint32_t)p == j ? &lj.scale : &local_at(w->cur_local, w, f, (uint32_t)p)->scale;
        amx__cmodel_compute(&w->bones[k], l, pm, ps, &w->tmp[k]);
        if (commit)
            continue;
        amx__cerror e;
        amx__cmodel_error(model_at(w->ref_model, w, f, k), &w->tmp[k], w->o.tip, &e);
        if (e.origin > lim_pos || e.tip > lim_pos || e.angle > lim_rot)
            return false;
    }
    if (commit) {
        *local_at(w->cur_local, w, f, j) = lj;
        for (uint32_t k = j; k < w->n; k++)
            if (w->in_sub[k])
                *model_at(w->cur_model, w, f, k) = w->tmp[k];
    }
    return true;
}

/* Value of channel i at frame f on the segment of frames a, b (the sampler's
 * formula: a step channel holds a). */
static void segment_value(const build *w, uint32_t i, uint32_t a, uint32_t b, uint32_t f, float *v)
{
    if (w->chans[i].ch.hold) {
        memcpy(v, qval_at(w, i, a), 4 * sizeof *v);
        return;
    }
    float inv = 1.0f / (w->times[b] - w->times[a]);
    amx__cinterp(w->chans[i].ch.channel, qval_at(w, i, a), qval_at(w, i, b), amx__cparam(w->times[f], w->times[a], inv),
                 v);
}

/* How far v is from channel i's decoded value at f (monotone in the error). */
static double deviation(const build *w, uint32_t i, uint32_t f, const float *v)
{
    const float *q = qval_at(w, i, f);
    if (w->chans[i].ch.channel == AMX__CC_ROT)
        return 1.0 - fabs((double)(q[0] * v[0] + q[1] * v[1] + q[2] * v[2] + q[3] * v[3]));
    double d0 = (double)(q[0] - v[0]), d1 = (double)(q[1] - v[1]), d2 = (double)(q[2] - v[2]);
    return d0 * d0 + d1 * d1 + d2 * d2;
}

/* Segment (a, b) of channel i: *split = its kept interior frame of largest
 * deviation (UINT32_MAX: none, nothing changes); true when every frame
 * inside stays within the limits (the split frame checked first). */
static bool segment_ok(build *w, uint32_t i, uint32_t a, uint32_t b, double lp, double lr, uint32_t *split)
{
    const uint8_t *kept = &w->kept[(size_t)i * w->frames];
    uint32_t j = w->chans[i].index / 3u, m = UINT32_MAX;
    int c = (int)(w->chans[i].index % 3u);
    double worst = -1.0;
    float v[4];
    for (uint32_t f = a + 1u; f < b; f++) {
        if (!kept[f])
            continue;
        segment_value(w, i, a, b, f, v);
        double d = deviation(w, i, f, v);
        if (d > worst)
            worst = d, m = f;
    }
    *split = m;
    if (m == UINT32_MAX)
        return true;
    if (w->chans[i].ch.channel == AMX__CC_ROT && !w->chans[i].ch.hold) { /* keep reduced segments on the sampler's fast path */
        const float *qa = qval_at(w, i, a), *qb = qval_at(w, i, b);
        if (fabsf(qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]) < AMX__KERNEL_NLERP_DOT)
            return false;
    }
    segment_value(w, i, a, b, m, v);
    if (!frame_ok(w, m, j, c, v, lp, lr, false))
        return false;
    for (uint32_t f = a + 1u; f < b; f++) {
        segment_value(w, i, a, b, f, v);
        if (f != m && !frame_ok(w, f, j, c, v, lp, lr, false))
            return false;
    }
    return true;
}

/* Channel c of bone j held at v over every frame: checked (worst deviation
 * from the current state first), then committed when within the limits. */
static bool try_hold(build *w, uint32_t j, int c, const float *v, double lp, double lr)
{
    uint32_t m = 0;
    double worst = -1.0;
    mark_subtree(w, j);
    for (uint32_t f = 0; f < w->frames; f++) {
        float cur[4];
        get_value(local_at(w->cur_local, w, f, j), c, cur);
        double d = 0.0;
        for (int k = 0; k < 4; k++)
            d += (double)(cur[k] - v[k]) * (double)(cur[k] - v[k]);
        if (d > worst)
            worst = d, m = f;
    }
    if (!frame_ok(w, m, j, c, v, lp, lr, false))
        return false;
    for (uint32_t f = 0; f < w->frames; f++)
        if (f != m && !frame_ok(w, f, j, c, v, lp, lr, false))
            return false;
    for (uint32_t f = 0; f < w->frames; f++)
        (void)frame_ok(w, f, j, c, v, lp, lr, true);
    return true;
}

static void rest_value(const build *w, uint32_t ci, float *v)
{
    amx__clocal r = {w->bones[ci / 3u].pos, w->bones[ci / 3u].rot, w->bones[ci / 3u].scale};
    get_value(&r, (int)(ci % 3u), v);
}

/* One reduction pass of channel i at fraction frac of the tolerances
 * (Ramer-Douglas-Peucker over its kept frames). */
static void reduce_channel(build *w, uint32_t i, double frac)
{
    chan_work *cw = &w->chans[i];
    if (cw->constant)
        return;
    uint32_t j = cw->index / 3u, sp = 0;
    int c = (int)(cw->index % 3u);
    double lp = frac * w->o.tol_pos, lr = frac * w->o.tol_rot;
    rest_value(w, cw->index, cw->value);
    if (try_hold(w, j, c, cw->value, lp, lr)) {
        cw->constant = true;
        return;
    }
    get_value(local_at(w->ref_local, w, 0, j), c, cw->value);
    if (try_hold(w, j, c, cw->value, lp, lr)) {
        cw->constant = true;
        return;
    }
    mark_subtree(w, j);
    uint8_t *kept = &w->kept[(size_t)i * w->frames];
    w->stack[sp++] = 0, w->stack[sp++] = w->frames - 1u;
    while (sp > 0) {
        uint32_t b = w->stack[--sp], a = w->stack[--sp], m;
        if (b - a < 2u)
            continue;
        if (segment_ok(w, i, a, b, lp, lr, &m)) {
            if (m == UINT32_MAX)
                continue;
            for (uint32_t f = a + 1u; f < b; f++) {
                float v[4];
                segment_value(w, i, a, b, f, v);
                (void)frame_ok(w, f, j, c, v, lp, lr, true);
                kept[f] = 0;
            }
            continue;
        }
        w->stack[sp++] = a, w->stack[sp++] = m;
        w->stack[sp++] = m, w->stack[sp++] = b;
    }
}

/* Channels that keep so many frames that storing every frame without frame
 * numbers is smaller become dense, when the frames put back (exact decoded
 * keys instead of interpolations) keep the chain within the last pass's limits. */
static void densify(build *w)
{
    double frac = reduction_passes[sizeof reduction_passes / sizeof reduction_passes[0] - 1u];
    double lp = frac * w->o.tol_pos, lr = frac * w->o.tol_rot;
    for (uint32_t i = 0; i < w->chan_count; i++) {
        chan_work *cw = &w->chans[i];
        uint8_t *kept = &w->kept[(size_t)i * w->frames];
        uint64_t keys = kept_count(w, i), bits = cw->ch.key_bits;
        if (cw->constant || (uint64_t)w->frames * bits >= keys * (16u + bits))
            continue;
        uint32_t j = cw->index / 3u;
        int c = (int)(cw->index % 3u);
        bool ok = true;
        mark_subtree(w, j);
        for (uint32_t f = 0; f < w->frames && ok; f++)
            ok = kept[f] || frame_ok(w, f, j, c, qval_at(w, i, f), lp, lr, false);
        if (!ok)
            continue;
        for (uint32_t f = 0; f < w->frames; f++)
            if (!kept[f])
                (void)frame_ok(w, f, j, c, qval_at(w, i, f), lp, lr, true), kept[f] = 1;
        cw->dense = true;
    }
}

static void reduce(build *w)
{
    memset(w->kept, 1, (size_t)w->chan_count * w->frames);
    /* Constant channels that may take the rest value (exporters' rounding). */
    for (uint32_t ci = 0; ci < 3u * w->n && !w->o.no_reduction; ci++) {
        float v[4];
        rest_value(w, ci, v);
        if (w->kind[ci] == KIND_CONST && try_hold(w, ci / 3u, (int)(ci % 3u), v, reduction_passes[0] * w->o.tol_pos,
                                                  reduction_passes[0] * w->o.tol_rot))
            w->kind[ci] = KIND_REST;
    }
    if (!w->o.no_reduction && w->frames >= 3u)
        for (size_t p = 0; p < sizeof reduction_passes / sizeof reduction_passes[0]; p++)
            for (uint32_t i = 0; i < w->chan_count; i++)
                reduce_channel(w, i, reduction_passes[p]);
    densify(w);
}

/* ---- the clip's block ---- */

typedef struct clip_layout {
    uint32_t anim, rot, consts, rests, raw, rest_counts[3];
    uint64_t keys, listed, bits; /* stored keys, those with a frame number, stream bits */
    size_t stream_bytes;
    amx__clayout block;
} clip_layout;

/* Final kind of channel ci: KIND_* after reduction (constant channels equal to the rest become REST). */
static int final_kind(const build *w, uint32_t ci, const chan_work **cw_out)
{
    *cw_out = NULL;
    if (w->kind[ci] != KIND_ANIM)
        return w->kind[ci];
    const chan_work *cw = &w->chans[w->chan_of[ci]];
    *cw_out = cw;
    if (!cw->constant)
        return KIND_ANIM;
    float rest[4];
    rest_value(w, ci, rest);
    return memcmp(rest, cw->value, sizeof rest) == 0 ? KIND_REST : KIND_CONST;
}

static bool compute_layout(const build *w, clip_layout *l)
{
    memset(l, 0, sizeof *l);
    for (uint32_t ci = 0; ci < 3u * w->n; ci++) {
        const chan_work *cw;
        int k = final_kind(w, ci, &cw);
        l->consts += k == KIND_CONST, l->rests += k == KIND_REST;
        l->rest_counts[ci % 3u] += k == KIND_REST;
    }
    for (uint32_t i = 0; i < w->chan_count; i++) {
        const chan_work *cw = &w->chans[i];
        if (cw->constant)
            continue;
        uint32_t keys = kept_count(w, i);
        l->anim++, l->rot += cw->ch.channel == AMX__CC_ROT, l->raw += cw->ch.mode == AMX__CM_RAW;
        l->keys += keys;
        l->listed += cw->dense ? 0u : keys;
        l->bits += (uint64_t)keys * cw->ch.key_bits;
    }
    if (l->keys > UINT32_MAX || l->bits > UINT32_MAX)
        return false;
    l->stream_bytes = (size_t)((l->bits + 7u) / 8u) + AMX__C_PADDING;
    return amx__clayout_compute(l->anim, l->rot, l->consts, w->delta > 0.0 ? 0u : w->frames, l->rests, l->listed,
                                l->stream_bytes, &l->block);
}

static void write_bits(unsigned char *stream, uint64_t pos, unsigned width, uint32_t code)
{
    uint64_t v = (uint64_t)(code & (uint32_t)((UINT64_C(1) << width) - 1u)) << (pos & 7u);
    unsigned char *p = stream + (pos >> 3);
    for (unsigned k = 0; v; k++, v >>= 8)
        p[k] = (unsigned char)(p[k] | (unsigned char)(v & 0xFFu));
}

/* Fills the static channels (consts, rests) of the clip. */
static void fill_static(const build *w, amx_compressed_clip *clip, amx__cconst *consts, uint16_t *rests)
{
    uint32_t nc = 0, nr = 0;
    for (uint32_t kind = 0; kind < 3; kind++)
        for (uint32_t ci = kind; ci < 3u * w->n; ci += 3u) {
            const chan_work *cw;
            if (final_kind(w, ci, &cw) == KIND_REST)
                rests[nr++] = (uint16_t)(ci / 3u), clip->rest_counts[kind]++;
        }
    for (uint32_t ci = 0; ci < 3u * w->n; ci++) {
        const chan_work *cw;
        int k = final_kind(w, ci, &cw);
        if (k == KIND_CONST) {
            consts[nc].channel = ci;
            if (cw)
                memcpy(consts[nc].v, cw->value, sizeof consts[nc].v);
            else
                get_value(local_at(w->ref_local, w, 0, ci / 3u), (int)(ci % 3u), consts[nc].v);
            nc++;
        }
    }
    clip->const_count = nc, clip->rest_count = nr;
}

/* Fills the animated channels, their key frames and the bit stream. */
static void fill_channels(const build *w, amx_compressed_clip *clip, amx__cchannel *channels, amx_quat *refs,
                          uint16_t *frames, unsigned char *stream)
{
    uint32_t out = 0, key = 0;
    uint64_t bit = 0;
    for (uint32_t i = 0; i < w->chan_count; i++) {
        const chan_work *cw = &w->chans[i];
        if (cw->constant)
            continue;
        amx__cchannel *ch = &channels[out];
        *ch = cw->ch;
        ch->bone = (uint16_t)(cw->index / 3u);
        ch->channel = (uint8_t)(cw->index % 3u);
        ch->bit_offset = (uint32_t)bit;
        ch->first_key = key;
        ch->dense = cw->dense;
        ch->key_count = 0;
        if (ch->channel == AMX__CC_ROT)
            refs[out] = cw->ref;
        for (uint32_t f = 0; f < w->frames; f++) {
            if (!w->kept[(size_t)i * w->frames + f])
                continue;
            ch->key_count++;
            if (!cw->dense)
                frames[key++] = (uint16_t)f;
            const uint32_t *code = codes_at(w, i, f);
            for (unsigned k = 0; k < ch->components; k++) {
                write_bits(stream, bit, ch->bits[k], code[k]);
                bit += ch->bits[k];
            }
        }
        out++;
    }
    clip->channel_count = out;
}

static amx_result emit(const build *w, amx_compressed_clip **out, amx_error *err)
{
    clip_layout l;
    if (!compute_layout(w, &l))
        return amx__fail(err, AMX_ERR_LIMIT, "amx_compressed_clip_create: more than 2^32 stored keys or bits");
    unsigned char *block = (unsigned char *)amx__calloc(&w->alloc, l.block.size, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: out of memory");
    amx_compressed_clip *clip = (amx_compressed_clip *)(void *)block;
    clip->allocator = w->alloc;
    clip->size = l.block.size;
    clip->skeleton = w->s;
    clip->bone_count = w->n;
    clip->frame_count = w->frames;
    clip->begin = w->begin, clip->end = w->end, clip->delta = w->delta, clip->loops = w->loops;
    clip->rot_count = l.rot, clip->raw_count = l.raw;
    clip->source_keys = w->source_keys, clip->stored_keys = l.keys;
    clip->stream_bytes = l.stream_bytes;
    amx__cblock b;
    amx__clayout_apply(clip, &l.block, w->delta == 0.0, &b);
    if (b.times)
        memcpy(b.times, w->times, (size_t)w->frames * sizeof(float));
    fill_static(w, clip, b.consts, b.rests);
    fill_channels(w, clip, b.channels, b.refs, b.frames, b.stream);
    *out = clip;
    return AMX_OK;
}

/* ---- the entry point ---- */

static amx_result bind_tracks(build *w, const amx_animation *animation, const char *prefix, amx_error *err)
{
    size_t bytes;
    if (!amx__size_mad(3u * (size_t)w->n, sizeof(const amx_track *), 0, &bytes))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: size overflow");
    w->tracks = (const amx_track **)amx__calloc(&w->alloc, bytes, _Alignof(const amx_track *));
    if (!w->tracks)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_create: out of memory");
    w->tracks_size = bytes;
    for (uint32_t b = 0; b < w->n; b++)
        for (int c = 0; c < 3; c++) {
            const amx_track **t = &w->tracks[3u * b + (uint32_t)c];
            amx_result r = amx__cfind_track(w->s, animation, prefix, b, c, t, err);
            if (r != AMX_OK)
                return r;
            w->source_keys += *t ? amx_track_key_count(*t) : 0u;
        }
    return AMX_OK;
}

/* Orders the animated channels (rotations first) and sets their budgets. */
static void list_channels(build *w)
{
    uint32_t next = 0;
    for (int pass = 0; pass < 2; pass++)
        for (uint32_t ci = 0; ci < 3u * w->n; ci++) {
            bool rot = ci % 3u == AMX__CC_ROT;
            if (w->kind[ci] != KIND_ANIM || rot != (pass == 0))
                continue;
            w->chan_of[ci] = next;
            chan_work *cw = &w->chans[next++];
            memset(cw, 0, sizeof *cw);
            cw->index = ci;
            cw->ref = amx_quat_identity();
            cw->ch.channel = (uint8_t)(ci % 3u);
            cw->ch.bone = (uint16_t)(ci / 3u);
            cw->ch.hold = (uint8_t)(w->tracks[ci] && hold_track(w->tracks[ci]));
        }
    channel_budgets(w);
}

static amx_result compress(build *w, const amx_animation *animation, const char *prefix, amx_error *err)
{
    amx_result r = bind_tracks(w, animation, prefix, err);
    if (r != AMX_OK)
        return r;
    float *table = NULL;
    size_t table_size = 0;
    if ((r = choose_grid(w, &table, &table_size, err)) != AMX_OK)
        return r;
    r = alloc_a(w, err);
    if (r == AMX_OK && table)
        memcpy(w->times, table, (size_t)w->frames * sizeof(float));
    amx__free(&w->alloc, table, table_size);
    if (r != AMX_OK)
        return r;
    sample_reference(w);
    for (uint32_t f = 0; f < w->frames; f++)
        compute_models(w, w->ref_local, w->ref_model, f);
    memcpy(w->cur_model, w->ref_model, (size_t)w->frames * w->n * sizeof(amx__cmodel));
    classify(w);
    chain_figures(w);
    if ((r = alloc_b(w, err)) != AMX_OK)
        return r;
    list_channels(w);
    quantise(w);
    reduce(w);
    return AMX_OK;
}

static void free_work(build *w)
{
    amx__free(&w->alloc, w->block_b, w->size_b);
    amx__free(&w->alloc, w->block_a, w->size_a);
    amx__free(&w->alloc, (void *)w->tracks, w->tracks_size);
}

/* One build with the tolerances scaled by `scale`; curve sources without a
 * rate on a curve_rate grid (*curve_grid tells whether that rate was used). */
static amx_result build_clip(const amx_skeleton *skeleton, const amx_animation *animation, const char *prefix,
                             const amx__coptions *o, double scale, const amx_allocator *alloc, double curve_rate,
                             amx_compressed_clip **out, bool *curve_grid, amx_error *err)
{
    build w;
    memset(&w, 0, sizeof w);
    w.o = *o, w.alloc = *alloc;
    w.o.tol_pos *= scale, w.o.tol_rot *= scale;
    w.s = skeleton, w.bones = skeleton->bones, w.n = skeleton->bone_count;
    w.begin = amx_animation_begin(animation), w.end = amx_animation_end(animation);
    w.loops = amx_animation_loops(animation) && w.end > w.begin;
    w.share = QUANT_SHARE;
    w.curve_rate = curve_rate;
    amx_result r = compress(&w, animation, prefix, err);
    if (r == AMX_OK)
        r = emit(&w, out, err);
    free_work(&w);
    *curve_grid = w.curve_grid;
    return r;
}

/* Scale of the tolerances for a second build at the same curve rate, from the
 * measured excess of the first (0: none, the excess is the curves' own). */
static double retry_scale(const amx__coptions *o, const amx_compress_report *rep)
{
    double p = rep->max_position_error_mm > 0.0 ? o->tol_mm / rep->max_position_error_mm : 1.0;
    double r = rep->max_rotation_error_deg > 0.0 ? o->tol_deg / rep->max_rotation_error_deg : 1.0;
    double s = CURVE_RETRY_MARGIN * (p < r ? p : r);
    return s >= CURVE_RETRY_MIN_SCALE && s < 1.0 ? s : 0.0;
}

amx_result amx_compressed_clip_create(const amx_skeleton *skeleton, const amx_animation *animation,
                                      const char *prefix, const amx_compress_options *options,
                                      const amx_allocator *allocator, amx_compressed_clip **out,
                                      amx_compress_report *report, amx_error *err)
{
    amx_allocator alloc;
    amx__coptions o;
    if (!skeleton || !animation || !out || !amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_compressed_clip_create: NULL argument");
    amx_result r = amx__coptions_resolve(options, &o, err);
    if (r != AMX_OK)
        return r;
    /* Curve sources without a rate: the rates of curve_rates in turn until
     * the measured error is within the tolerances, each built at the
     * tolerances, then (when the excess allows) at tolerances scaled down by
     * it; else the clip of the last rate at the tolerances. */
    amx_compressed_clip *clip = NULL;
    amx_compress_report rep;
    memset(&rep, 0, sizeof rep);
    for (size_t k = 0; k < CURVE_RATE_COUNT; k++) {
        amx_compressed_clip *next = NULL;
        amx_error scratch;
        bool curve_grid = false;
        memset(&scratch, 0, sizeof scratch);
        r = build_clip(skeleton, animation, prefix, &o, 1.0, &alloc, curve_rates[k], &next, &curve_grid,
                       k == 0 ? err : &scratch);
        if (r == AMX_ERR_LIMIT && clip) { /* more frames than the limit: the lower rate stays */
            r = AMX_OK;
            break;
        }
        if (r != AMX_OK) {
            if (k > 0 && err)
                *err = scratch;
            break;
        }
        amx_compressed_clip_free(clip);
        clip = next;
        if (!curve_grid && !report)
            break;
        if ((r = amx_compressed_clip_measure(clip, animation, prefix, options, allocator, &rep, err)) != AMX_OK ||
            !curve_grid || rep.within_tolerance)
            break;
        double scale = retry_scale(&o, &rep);
        if (scale == 0.0)
            continue;
        amx_compress_report again;
        next = NULL;
        r = build_clip(skeleton, animation, prefix, &o, scale, &alloc, curve_rates[k], &next, &curve_grid, err);
        if (r == AMX_OK)
            r = amx_compressed_clip_measure(next, animation, prefix, options, allocator, &again, err);
        if (r != AMX_OK || again.within_tolerance) {
            if (r == AMX_OK)
                amx_compressed_clip_free(clip), clip = next, rep = again;
            else
                amx_compressed_clip_free(next);
            break;
        }
        amx_compressed_clip_free(next);
    }
    if (r != AMX_OK) {
        amx_compressed_clip_free(clip);
        return r;
    }
    if (report)
        *report = rep;
    *out = clip;
    return AMX_OK;
}
