/* Root motion: extraction into motion tracks, and per-frame deltas across
 * loops (formulas in include/animix/root_motion.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "animix/root_motion.h"
#include "internal.h"

#define NAME_SIZE 512

/* ---- small helpers ---- */

static amx_vec3 up_axis(amx_vec3 up)
{
    return amx_vec3_length(up) > 0.0f ? amx_vec3_normalize(up) : amx_vec3_make(0.0f, 1.0f, 0.0f);
}

static bool channel_name(char *out, const char *root, const char *suffix)
{
    int n = snprintf(out, NAME_SIZE, "%s.%s", root, suffix);
    return n > 0 && n < NAME_SIZE;
}

static const amx_track *find_track(const amx_animation *anim, const char *root, const char *suffix)
{
    char name[NAME_SIZE];
    uint32_t index;
    if (!channel_name(name, root, suffix) || amx_animation_find_track(anim, name, &index) != AMX_OK)
        return NULL;
    return amx_animation_track(anim, index);
}

/* Twist angle of q about the unit axis up: 2 atan2(dot(xyz, up), w). */
static double twist_angle(amx_quat q, amx_vec3 up)
{
    double along = (double)q.x * (double)up.x + (double)q.y * (double)up.y + (double)q.z * (double)up.z;
    return 2.0 * atan2(along, (double)q.w);
}

/* x wrapped into (-pi, pi]. */
static double wrap_pi(double x)
{
    const double two_pi = 6.283185307179586;
    x = fmod(x, two_pi);
    if (x > 3.141592653589793)
        x -= two_pi;
    else if (x <= -3.141592653589793)
        x += two_pi;
    return x;
}

static float component(amx_vec3 v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

static void set_component(amx_vec3 *v, int axis, float value)
{
    if (axis == 0)
        v->x = value;
    else if (axis == 1)
        v->y = value;
    else
        v->z = value;
}

/* ---- extraction ---- */

/* Working copies of the split tracks' arrays, from the user allocator, freed
 * once the tracks are built. */
typedef struct split_arrays {
    const amx_allocator *allocator;
    uint32_t keys;
    amx_vec3 *residual, *motion;         /* [keys] */
    float *tan_res[2], *tan_motion[2];   /* Bezier in / out tangents [keys * 3] */
    amx_quat *rotations;                 /* [keys] */
    float *yaw;                          /* [keys] */
} split_arrays;

static void *scratch(split_arrays *a, size_t element, size_t per_key)
{
    size_t size;
    if (!amx__size_mad(a->keys, element * per_key, 0, &size))
        return NULL;
    return amx__alloc(a->allocator, size, 16);
}

static void free_split(split_arrays *a)
{
    const amx_allocator *al = a->allocator;
    size_t n = a->keys;
    amx__free(al, a->residual, n * sizeof(amx_vec3)), amx__free(al, a->motion, n * sizeof(amx_vec3));
    amx__free(al, a->rotations, n * sizeof(amx_quat)), amx__free(al, a->yaw, n * sizeof(float));
    for (int i = 0; i < 2; i++)
        amx__free(al, a->tan_res[i], n * 3 * sizeof(float)), amx__free(al, a->tan_motion[i], n * 3 * sizeof(float));
}

/* Splits the keys (and Bezier tangents) of a vec3 track on the chosen axes:
 * residual = value with those axes held at key 0, motion = value - key 0 on them. */
static amx_result split_translation(const amx_track_desc *src, uint32_t axes, split_arrays *a,
                                    amx_track_desc *residual, amx_track_desc *motion)
{
    uint32_t n = src->key_count;
    a->residual = (amx_vec3 *)scratch(a, sizeof(amx_vec3), 1);
    a->motion = (amx_vec3 *)scratch(a, sizeof(amx_vec3), 1);
    if (!a->residual || !a->motion)
        return AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t k = 0; k < n; k++) {
        a->residual[k] = src->values.v3[k];
        a->motion[k] = amx_vec3_make(0.0f, 0.0f, 0.0f);
        for (int axis = 0; axis < 3; axis++) {
            if (!(axes & (1u << axis)))
                continue;
            float first = component(src->values.v3[0], axis), value = component(src->values.v3[k], axis);
            set_component(&a->residual[k], axis, first);
            set_component(&a->motion[k], axis, value - first);
        }
    }
    *residual = *src;
    *motion = *src;
    residual->values.v3 = a->residual;
    motion->values.v3 = a->motion;
    motion->loop = false;
    const float *tangents[2] = {src->in_tangents, src->out_tangents};
    for (int side = 0; side < 2 && tangents[0]; side++) {
        a->tan_res[side] = (float *)scratch(a, sizeof(float), 3);
        a->tan_motion[side] = (float *)scratch(a, sizeof(float), 3);
        if (!a->tan_res[side] || !a->tan_motion[side])
            return AMX_ERR_OUT_OF_MEMORY;
        for (uint32_t i = 0; i < n * 3; i++) {
            bool extracted = (axes & (1u << (i % 3))) != 0;
            a->tan_res[side][i] = extracted ? 0.0f : tangents[side][i];
            a->tan_motion[side][i] = extracted ? tangents[side][i] : 0.0f;
        }
    }
    if (tangents[0]) {
        residual->in_tangents = a->tan_res[0], residual->out_tangents = a->tan_res[1];
        motion->in_tangents = a->tan_motion[0], motion->out_tangents = a->tan_motion[1];
    }
    return AMX_OK;
}

/* Splits a LINEAR / CONSTANT rotation track into residual rotations (the
 * first key's yaw kept) and an unwrapped yaw track relative to key 0. */
static amx_result split_yaw(const amx_track_desc *src, amx_vec3 up, split_arrays *a, amx_track_desc *residual,
                            amx_track_desc *motion)
{
    uint32_t n = src->key_count;
    a->rotations = (amx_quat *)scratch(a, sizeof(amx_quat), 1);
    a->yaw = (float *)scratch(a, sizeof(float), 1);
    if (!a->rotations || !a->yaw)
        return AMX_ERR_OUT_OF_MEMORY;
    double raw_prev = twist_angle(src->values.q[0], up), unwrapped = 0.0;
    for (uint32_t k = 0; k < n; k++) {
        double raw = twist_angle(src->values.q[k], up);
        if (k > 0)
            unwrapped += wrap_pi(raw - raw_prev);
        raw_prev = raw;
        a->yaw[k] = (float)unwrapped;
        amx_quat unturn = amx_quat_from_angle_axis(up, (float)-unwrapped);
        a->rotations[k] = amx_quat_normalize(amx_quat_mul(unturn, src->values.q[k]));
    }
    *residual = *src;
    residual->values.q = a->rotations;
    memset(motion, 0, sizeof *motion);
    motion->kind = src->kind;
    motion->type = AMX_TYPE_FLOAT;
    motion->key_count = n;
    motion->times = src->times;
    motion->values.f = a->yaw;
    motion->range_unlocked = src->range_unlocked;
    motion->range_begin = src->range_begin;
    motion->range_end = src->range_end;
    return AMX_OK;
}

typedef struct extraction {
    const amx_root_motion_desc *desc;
    amx_vec3 up;
    uint32_t pos_index, rot_index; /* UINT32_MAX: not split */
    char pos_motion_name[NAME_SIZE], yaw_motion_name[NAME_SIZE];
} extraction;

static amx_result check_extraction(const amx_root_motion_desc *d, extraction *x, amx_error *err)
{
    if (!d || !d->source || !d->root || !d->root[0])
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "root motion: missing source animation or root name");
    if (d->axes & ~(AMX_ROOT_MOTION_X | AMX_ROOT_MOTION_Y | AMX_ROOT_MOTION_Z))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "root motion: unknown axis bits 0x%x", d->axes);
    if (!d->axes && !d->yaw)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "root motion: no axis and no yaw to extract");
    if (!isfinite(d->up.x) || !isfinite(d->up.y) || !isfinite(d->up.z))
        return amx__fail(err, AMX_ERR_NON_FINITE, "root motion: up axis is not finite");
    char name[NAME_SIZE];
    x->desc = d;
    x->up = up_axis(d->up);
    x->pos_index = x->rot_index = UINT32_MAX;
    if (!channel_name(name, d->root, "pos") || !channel_name(x->pos_motion_name, d->root, "motion_pos") ||
        !channel_name(x->yaw_motion_name, d->root, "motion_yaw"))
        return amx__fail(err, AMX_ERR_LIMIT, "root motion: root name too long");
    uint32_t index;
    if (amx_animation_find_track(d->source, x->pos_motion_name, &index) == AMX_OK ||
        amx_animation_find_track(d->source, x->yaw_motion_name, &index) == AMX_OK)
        return amx__fail(err, AMX_ERR_DUPLICATE_NAME, "root motion: '%s' already has motion tracks", d->root);
    if (d->axes && amx_animation_find_track(d->source, name, &x->pos_index) != AMX_OK)
        return amx__fail(err, AMX_ERR_NOT_FOUND, "root motion: no track '%s'", name);
    channel_name(name, d->root, "rotquat");
    if (d->yaw && amx_animation_find_track(d->source, name, &x->rot_index) != AMX_OK)
        return amx__fail(err, AMX_ERR_NOT_FOUND, "root motion: no track '%s'", name);
    return AMX_OK;
}

/* A copy of track i of the source, or its split (residual into *out, motion into *motion). */
static amx_result build_track(const extraction *x, uint32_t i, const amx_allocator *a, amx_track **out,
                              amx_track **motion, amx_error *err)
{
    amx_track_desc src, residual, moving;
    split_arrays arrays;
    memset(&arrays, 0, sizeof arrays);
    amx_track_get_desc(amx_animation_track(x->desc->source, i), &src);
    arrays.allocator = a;
    arrays.keys = src.key_count;
    residual = src;
    amx_result r = AMX_OK;
    bool split = false;
    if (i == x->pos_index && src.kind != AMX_TRACK_KIND_DEFAULT) {
        r = split_translation(&src, x->desc->axes, &arrays, &residual, &moving);
        split = true;
    } else if (i == x->rot_index && src.kind != AMX_TRACK_KIND_DEFAULT) {
        if (src.kind != AMX_TRACK_KIND_LINEAR && src.kind != AMX_TRACK_KIND_CONSTANT)
            r = amx__fail(err, AMX_ERR_UNSUPPORTED, "root motion: yaw of a %s rotation track",
                          amx_track_kind_name(src.kind));
        else
            r = split_yaw(&src, x->up, &arrays, &residual, &moving);
        split = true;
    }
    if (r == AMX_ERR_OUT_OF_MEMORY)
        amx__fail(err, r, "root motion: out of memory");
    if (r == AMX_OK)
        r = amx_track_create(&residual, a, out, err);
    if (r == AMX_OK && split && (r = amx_track_create(&moving, a, motion, err)) != AMX_OK) {
        amx_track_free(*out);
        *out = NULL;
    }
    free_split(&arrays);
    return r;
}

amx_result amx_root_motion_extract(const amx_root_motion_desc *desc, const amx_allocator *allocator,
                                   amx_animation **out, amx_error *err)
{
    extraction x;
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "root motion: allocator needs both alloc and free");
    amx_result r = check_extraction(desc, &x, err);
    if (r != AMX_OK)
        return r;
    const amx_animation *src = desc->source;
    uint32_t count = amx_animation_track_count(src), made = 0;
    size_t total = (size_t)count + 2;
    amx_track **tracks = (amx_track **)amx__calloc(&a, total * sizeof *tracks, sizeof(void *));
    const char **names = (const char **)amx__calloc(&a, total * sizeof *names, sizeof(void *));
    if (!tracks || !names) {
        amx__free(&a, tracks, total * sizeof *tracks), amx__free(&a, names, total * sizeof *names);
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "root motion: out of memory");
    }
    for (uint32_t i = 0; i < count && r == AMX_OK; i++) {
        amx_track *motion = NULL;
        r = build_track(&x, i, &a, &tracks[made], &motion, err);
        if (r != AMX_OK)
            break;
        names[made++] = amx_animation_track_name(src, i);
        if (motion) {
            names[made] = i == x.pos_index ? x.pos_motion_name : x.yaw_motion_name;
            tracks[made++] = motion;
        }
    }
    if (r == AMX_OK) {
        amx_animation_desc ad;
        memset(&ad, 0, sizeof ad);
        ad.name = desc->name ? desc->name : amx_animation_name(src);
        ad.track_names = names;
        ad.tracks = tracks;
        ad.track_count = made;
        ad.has_min_end_time = amx_animation_min_end_time(src, &ad.min_end_time);
        r = amx_animation_create(&ad, &a, out, err);
    }
    if (r != AMX_OK)
        for (uint32_t i = 0; i < made; i++)
            amx_track_free(tracks[i]);
    amx__free(&a, tracks, total * sizeof *tracks), amx__free(&a, names, total * sizeof *names);
    return r;
}

/* ---- deltas ---- */

/* Value of a motion track (zero when absent) at time t, as up to 3 floats. */
static void motion_at(const amx_track *track, double t, float v[3])
{
    amx_value out;
    v[0] = v[1] = v[2] = 0.0f;
    if (!track || amx_track_eval(track, (float)t, NULL, &out) != AMX_OK)
        return;
    if (out.type == AMX_TYPE_VEC3)
        v[0] = out.as.v3.x, v[1] = out.as.v3.y, v[2] = out.as.v3.z;
    else if (out.type == AMX_TYPE_FLOAT)
        v[0] = out.as.f;
}

/* Unwrapped motion M_u(t) = n D + M(w): t = w + n L with w in [begin, end). */
static void unwrapped_motion(const amx_track *track, double begin, double end, bool loop, double t, double m[3])
{
    double length = end - begin, n = 0.0, w = t;
    float at[3], first[3], last[3];
    if (loop && length > 0.0) {
        n = floor((t - begin) / length);
        w = t - n * length;
        if (w >= end) /* rounding */
            w = begin, n += 1.0;
    } else {
        w = t < begin ? begin : t > end ? end : t;
    }
    motion_at(track, w, at);
    motion_at(track, begin, first);
    motion_at(track, end, last);
    for (int i = 0; i < 3; i++)
        m[i] = n * ((double)last[i] - (double)first[i]) + (double)at[i];
}

amx_result amx_root_motion_delta(const amx_animation *anim, const char *root, amx_vec3 up, bool loop, double t0,
                                 double t1, amx_vec3 *delta_pos, float *delta_yaw)
{
    if (!anim || !root || !delta_pos)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(t0) || !isfinite(t1) || !isfinite(up.x) || !isfinite(up.y) || !isfinite(up.z))
        return AMX_ERR_NON_FINITE;
    const amx_track *pos = find_track(anim, root, "motion_pos"), *yaw = find_track(anim, root, "motion_yaw");
    double begin = (double)amx_animation_begin(anim), end = (double)amx_animation_end(anim);
    double p0[3], p1[3], y0[3], y1[3];
    unwrapped_motion(pos, begin, end, loop, t0, p0);
    unwrapped_motion(pos, begin, end, loop, t1, p1);
    unwrapped_motion(yaw, begin, end, loop, t0, y0);
    unwrapped_motion(yaw, begin, end, loop, t1, y1);
    amx_vec3 moved = amx_vec3_make((float)(p1[0] - p0[0]), (float)(p1[1] - p0[1]), (float)(p1[2] - p0[2]));
    /* into the character's frame at t0 */
    *delta_pos = amx_quat_rotate(amx_quat_from_angle_axis(up_axis(up), (float)-y0[0]), moved);
    if (delta_yaw)
        *delta_yaw = (float)(y1[0] - y0[0]);
    return AMX_OK;
}

amx_result amx_playlist_root_motion(const amx_playlist *pl, const char *root, amx_vec3 up, double global_t0,
                                    double global_t1, amx_vec3 *delta_pos, float *delta_yaw)
{
    if (!pl || !root || !delta_pos)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!pl->set)
        return AMX_ERR_NO_ANIMATION_SET;
    if (!isfinite(global_t0) || !isfinite(global_t1) || !isfinite(up.x) || !isfinite(up.y) || !isfinite(up.z))
        return AMX_ERR_NON_FINITE;
    double sum[4] = {0.0, 0.0, 0.0, 0.0}, weights = 0.0;
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++) {
        const amx_playlist_slot *slot = &pl->slots[s];
        float w = amx_playlist_weight(pl, s, global_t1);
        if (slot->animation < 0 || (uint32_t)slot->animation >= amx_animation_set_animation_count(pl->set) ||
            !(w > 0.0f))
            continue;
        const amx_animation *anim = amx_animation_set_animation(pl->set, (uint32_t)slot->animation);
        double begin = (double)amx_animation_begin(anim), speed = (double)slot->speed;
        amx_vec3 d;
        float yaw = 0.0f;
        amx_result r = amx_root_motion_delta(anim, root, up, slot->wrap == AMX_WRAP_MODE_REPEAT,
                                             begin + (global_t0 - slot->time_origin) * speed,
                                             begin + (global_t1 - slot->time_origin) * speed, &d, &yaw);
        if (r != AMX_OK)
            return r;
        sum[0] += (double)w * (double)d.x, sum[1] += (double)w * (double)d.y, sum[2] += (double)w * (double)d.z;
        sum[3] += (double)w * (double)yaw;
        weights += (double)w;
    }
    double k = weights > 0.0 ? 1.0 / weights : 0.0;
    *delta_pos = amx_vec3_make((float)(sum[0] * k), (float)(sum[1] * k), (float)(sum[2] * k));
    if (delta_yaw)
        *delta_yaw = (float)(sum[3] * k);
    return AMX_OK;
}
