/* Model-space error of compressed clips (compress.h): double-precision model
 * frames, the error of a frame against its reference, option checks, track
 * binding, and amx_compressed_clip_measure. */
#include <stdio.h>

#include "compress/compress_internal.h"
#include "kernel/kernel_matrix.h"
#include "skeleton/skeleton_internal.h"

#define NAME_CAPACITY 256
#define DEG_PER_RAD 57.29577951308232
/* Samples per frame interval of the report (frames and 3 points between). */
#define REPORT_SUBSTEPS 4u

static const char *const channel_suffix[3] = {"pos", "rotquat", "scale"};
static const amx_type channel_type[3] = {AMX_TYPE_VEC3, AMX_TYPE_QUAT, AMX_TYPE_VEC3};

/* ---- model frames ---- */

void amx__cmodel_compute(const amx_bone_desc *bone, const amx__clocal *local, const amx__cmodel *parent,
                         const amx_vec3 *parent_scale, amx__cmodel *out)
{
    amx__dquat q = amx__dquat_unit(local->rot);
    const double s[3] = {(double)local->scale.x, (double)local->scale.y, (double)local->scale.z};
    const double pos[3] = {(double)local->pos.x, (double)local->pos.y, (double)local->pos.z};
    const double piv[3] = {(double)bone->pivot.x, (double)bone->pivot.y, (double)bone->pivot.z};
    double l[12];
    amx__kernel_dlocal_matrix(pos, q, s, piv, l);
    if (parent && bone->no_inherit_scale && parent_scale) {
        const double ps[3] = {(double)parent_scale->x, (double)parent_scale->y, (double)parent_scale->z};
        for (int row = 0; row < 3; row++) {
            double inv = ps[row] != 0.0 ? 1.0 / ps[row] : 0.0;
            for (int c = 0; c < 3; c++)
                l[3 * c + row] *= inv;
            l[9 + row] = pos[row] + inv * (l[9 + row] - pos[row]);
        }
    }
    if (parent) {
        amx__kernel_dmat34_mul(parent->m, l, out->m);
        out->q = amx__dquat_mul(parent->q, q);
    } else {
        memcpy(out->m, l, sizeof l);
        out->q = q;
    }
}

void amx__cmodel_error(const amx__cmodel *ref, const amx__cmodel *got, double tip_distance, amx__cerror *out)
{
    double o[3], tip = 0.0;
    for (int row = 0; row < 3; row++)
        o[row] = got->m[9 + row] - ref->m[9 + row];
    for (int c = 0; c < 3; c++) {
        const double *a = &ref->m[3 * c], *b = &got->m[3 * c];
        double na = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        double nb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        double ka = na > 0.0 ? tip_distance / na : 0.0, kb = nb > 0.0 ? tip_distance / nb : 0.0, e2 = 0.0;
        for (int row = 0; row < 3; row++) {
            double e = o[row] + b[row] * kb - a[row] * ka;
            e2 += e * e;
        }
        if (e2 > tip)
            tip = e2;
    }
    out->origin = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
    out->tip = sqrt(tip);
    out->angle = amx__dquat_angle(ref->q, got->q);
}

/* ---- options and binding ---- */

static amx_result check_option(float v, const char *name, amx_error *err)
{
    if (!isfinite(v))
        return amx__fail(err, AMX_ERR_NON_FINITE, "compress options: %s is not finite", name);
    if (v < 0.0f)
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "compress options: %s is %g (must be >= 0; 0 = default)",
                         name, (double)v);
    return AMX_OK;
}

amx_result amx__coptions_resolve(const amx_compress_options *o, amx__coptions *out, amx_error *err)
{
    amx_compress_options d;
    memset(&d, 0, sizeof d);
    if (o)
        d = *o;
    amx_result r;
    if ((r = check_option(d.units_per_meter, "units_per_meter", err)) != AMX_OK ||
        (r = check_option(d.max_position_error_mm, "max_position_error_mm", err)) != AMX_OK ||
        (r = check_option(d.max_rotation_error_deg, "max_rotation_error_deg", err)) != AMX_OK ||
        (r = check_option(d.tip_distance_mm, "tip_distance_mm", err)) != AMX_OK ||
        (r = check_option(d.sample_rate, "sample_rate", err)) != AMX_OK)
        return r;
    if (d.sample_rate > AMX_COMPRESS_MAX_SAMPLE_RATE)
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "compress options: sample_rate %g Hz above the limit %g Hz",
                         (double)d.sample_rate, (double)AMX_COMPRESS_MAX_SAMPLE_RATE);
    double upm = d.units_per_meter > 0.0f ? (double)d.units_per_meter : 1.0;
    out->units_per_mm = upm / 1000.0;
    out->tol_mm = d.max_position_error_mm > 0.0f ? (double)d.max_position_error_mm : 0.1;
    out->tol_deg = d.max_rotation_error_deg > 0.0f ? (double)d.max_rotation_error_deg : 0.01;
    out->tol_pos = out->tol_mm * out->units_per_mm;
    out->tol_rot = out->tol_deg / DEG_PER_RAD;
    out->tip = (d.tip_distance_mm > 0.0f ? (double)d.tip_distance_mm : 100.0) * out->units_per_mm;
    out->sample_rate = (double)d.sample_rate;
    out->no_reduction = d.no_reduction;
    return AMX_OK;
}

amx_result amx__cfind_track(const amx_skeleton *s, const amx_animation *a, const char *prefix, uint32_t b, int c,
                            const amx_track **out, amx_error *err)
{
    char name[NAME_CAPACITY];
    int n = snprintf(name, sizeof name, "%s%s.%s", prefix ? prefix : "", s->bones[b].name, channel_suffix[c]);
    if (n < 0 || (size_t)n >= sizeof name)
        return amx__fail(err, AMX_ERR_LIMIT, "bone %u '%s': channel name too long", (unsigned)b, s->bones[b].name);
    uint32_t index;
    *out = NULL;
    if (amx_animation_find_track(a, name, &index) != AMX_OK)
        return AMX_OK;
    const amx_track *t = amx_animation_track(a, index);
    if (amx_track_get_type(t) != channel_type[c])
        return amx__fail(err, AMX_ERR_TYPE_MISMATCH, "track '%s': type %s, expected %s", name,
                         amx_type_name(amx_track_get_type(t)), amx_type_name(channel_type[c]));
    *out = t;
    return AMX_OK;
}

void amx__csource_value(const amx_bone_desc *bone, int c, const amx_track *track, float t, float *v)
{
    amx_value val;
    bool ok = track && amx_track_eval(track, t, NULL, &val) == AMX_OK;
    if (c == AMX__CC_ROT) {
        amx_quat q = ok ? val.as.q : bone->rot;
        v[0] = q.x, v[1] = q.y, v[2] = q.z, v[3] = q.w;
        return;
    }
    amx_vec3 x = ok ? val.as.v3 : c == AMX__CC_POS ? bone->pos : bone->scale;
    v[0] = x.x, v[1] = x.y, v[2] = x.z, v[3] = 0.0f;
}

/* ---- the report ---- */

/* Working memory of a measure: bound tracks, two model and two local arrays. */
typedef struct measure_work {
    const amx_track **tracks;  /* [3 n] */
    amx__cmodel *ref, *got;    /* [n] */
    amx__clocal *ref_local;    /* [n] */
    size_t size;
    void *block;
} measure_work;

static bool measure_alloc(const amx_allocator *a, uint32_t n, measure_work *w)
{
    size_t off = 0, t_off, r_off, g_off, l_off, bytes;
    if (!amx__size_mad(3u * (size_t)n, sizeof(const amx_track *), 0, &bytes) ||
        !amx__size_carve(&off, bytes, _Alignof(const amx_track *), &t_off) ||
        !amx__size_mad(n, sizeof(amx__cmodel), 0, &bytes) ||
        !amx__size_carve(&off, bytes, _Alignof(amx__cmodel), &r_off) ||
        !amx__size_carve(&off, bytes, _Alignof(amx__cmodel), &g_off) ||
        !amx__size_mad(n, sizeof(amx__clocal), 0, &bytes) ||
        !amx__size_carve(&off, bytes, _Alignof(amx__clocal), &l_off))
        return false;
    unsigned char *block = (unsigned char *)amx__alloc(a, off, _Alignof(max_align_t));
    if (!block)
        return false;
    w->block = block;
    w->size = off;
    w->tracks = (const amx_track **)(void *)(block + t_off);
    w->ref = (amx__cmodel *)(void *)(block + r_off);
    w->got = (amx__cmodel *)(void *)(block + g_off);
    w->ref_local = (amx__clocal *)(void *)(block + l_off);
    return true;
}

/* Reference local values of every bone at t. */
static void reference_pose(const amx_skeleton *s, const measure_work *w, float t)
{
    for (uint32_t b = 0; b < s->bone_count; b++) {
        float v[3][4];
        for (int c = 0; c < 3; c++)
            amx__csource_value(&s->bones[b], c, w->tracks[3u * b + (uint32_t)c], t, v[c]);
        w->ref_local[b].pos = amx_vec3_make(v[0][0], v[0][1], v[0][2]);
        w->ref_local[b].rot = amx_quat_make(v[1][0], v[1][1], v[1][2], v[1][3]);
        w->ref_local[b].scale = amx_vec3_make(v[2][0], v[2][1], v[2][2]);
    }
}

/* Errors of one time into the report (sums for the mean in *sum). */
static void measure_time(const amx_compressed_clip *clip, const amx__coptions *o, const measure_work *w,
                         const amx_pose *pose, float t, amx_compress_report *rep, double *sum)
{
    const amx_skeleton *s = clip->skeleton;
    reference_pose(s, w, t);
    for (uint32_t b = 0; b < s->bone_count; b++) {
        const amx_bone_desc *bone = &s->bones[b];
        int32_t p = bone->parent;
        amx__clocal got = {pose->translations[b], pose->rotations[b], pose->scales[b]};
        amx__cmodel_compute(bone, &w->ref_local[b], p >= 0 ? &w->ref[p] : NULL,
                            p >= 0 ? &w->ref_local[p].scale : NULL, &w->ref[b]);
        amx_vec3 gs = p >= 0 ? pose->scales[p] : amx_vec3_make(1.0f, 1.0f, 1.0f);
        amx__cmodel_compute(bone, &got, p >= 0 ? &w->got[p] : NULL, &gs, &w->got[b]);
        amx__cerror e;
        amx__cmodel_error(&w->ref[b], &w->got[b], o->tip, &e);
        double origin_mm = e.origin / o->units_per_mm, tip_mm = e.tip / o->units_per_mm;
        double worst_mm = origin_mm > tip_mm ? origin_mm : tip_mm, deg = e.angle * DEG_PER_RAD;
        *sum += origin_mm;
        if (worst_mm > rep->max_position_error_mm) {
            rep->max_position_error_mm = worst_mm;
            rep->position_bone = b, rep->position_time = t, rep->position_at_tip = tip_mm > origin_mm;
        }
        if (deg > rep->max_rotation_error_deg)
            rep->max_rotation_error_deg = deg, rep->rotation_bone = b, rep->rotation_time = t;
        double local_deg =
            amx__dquat_angle(amx__dquat_unit(w->ref_local[b].rot), amx__dquat_unit(got.rot)) * DEG_PER_RAD;
        if (local_deg > rep->max_local_rotation_error_deg)
            rep->max_local_rotation_error_deg = local_deg;
    }
}

amx_result amx_compressed_clip_measure(const amx_compressed_clip *clip, const amx_animation *animation,
                                       const char *prefix, const amx_compress_options *options,
                                       const amx_allocator *allocator, amx_compress_report *out,
                                       amx_error *err)
{
    amx_allocator alloc;
    if (!clip || !animation || !out || !amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_compressed_clip_measure: NULL argument");
    amx__coptions o;
    amx_result r = amx__coptions_resolve(options, &o, err);
    if (r != AMX_OK)
        return r;
    const amx_skeleton *s = clip->skeleton;
    measure_work w;
    if (!measure_alloc(&alloc, s->bone_count, &w))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_measure: out of memory");
    for (uint32_t b = 0; b < s->bone_count && r == AMX_OK; b++)
        for (int c = 0; c < 3 && r == AMX_OK; c++)
            r = amx__cfind_track(s, animation, prefix, b, c, &w.tracks[3u * b + (uint32_t)c], err);
    amx_pose *pose = NULL;
    if (r == AMX_OK && amx_pose_create(s->bone_count, s, &alloc, &pose) != AMX_OK)
        r = amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_measure: out of memory");
    if (r != AMX_OK) {
        amx__free(&alloc, w.block, w.size);
        return r;
    }
    amx_compress_report rep;
    memset(&rep, 0, sizeof rep);
    double sum = 0.0;
    uint32_t last = clip->frame_count - 1u;
    for (uint32_t f = 0; f <= last; f++) {
        uint32_t steps = f < last ? REPORT_SUBSTEPS : 1u;
        float t0 = amx__cframe_time(clip, f), t1 = f < last ? amx__cframe_time(clip, f + 1u) : t0;
        for (uint32_t i = 0; i < steps; i++) {
            float t = i == 0 ? t0 : (float)((double)t0 + ((double)t1 - (double)t0) * (double)i / REPORT_SUBSTEPS);
            amx_compressed_clip_sample(clip, t, NULL, pose);
            measure_time(clip, &o, &w, pose, t, &rep, &sum);
            rep.samples++;
        }
    }
    rep.mean_position_error_mm = sum / ((double)rep.samples * (double)s->bone_count);
    rep.within_tolerance = rep.max_position_error_mm <= o.tol_mm && rep.max_rotation_error_deg <= o.tol_deg;
    amx_pose_free(pose);
    amx__free(&alloc, w.block, w.size);
    *out = rep;
    return AMX_OK;
}
