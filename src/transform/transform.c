/* Transforms: five animated values, a lazily rebuilt local matrix and a world
 * matrix through the parent chain (see animix/transform.h for the formulas).
 *
 * Change tracking: the local matrix is rebuilt when the animatable's owner bit
 * is set (a value was touched); that clears the flags and bumps local_version.
 * The world matrix remembers the local_version and the parent's world_version
 * it was built from and is rebuilt when either moved (or after set_parent). */
#include <math.h>
#include <stddef.h>

#include "animix/track.h"
#include "animix/transform.h"
#include "internal.h"

static const char *const value_names[AMX_TRANSFORM_VALUE_COUNT] = {
    "pos", "roteuler", "rotquat", "scale", "pivot",
};

static const amx_type value_types[AMX_TRANSFORM_VALUE_COUNT] = {
    AMX_TYPE_VEC3, AMX_TYPE_VEC3, AMX_TYPE_QUAT, AMX_TYPE_VEC3, AMX_TYPE_VEC3,
};

const char *amx_transform_value_name(amx_transform_value v)
{
    return (unsigned)v < (unsigned)AMX_TRANSFORM_VALUE_COUNT ? value_names[v] : NULL;
}

/* The library's rest track for value v: pos 0, euler 0, identity, scale 1, pivot 0. */
static const amx_track *static_default_track(amx_transform_value v)
{
    switch (v) {
    case AMX_TRANSFORM_ROTQUAT:
        return amx_track_default_identity_quat();
    case AMX_TRANSFORM_SCALE:
        return amx_track_default_one_vec3();
    case AMX_TRANSFORM_POS:
    case AMX_TRANSFORM_ROTEULER:
    case AMX_TRANSFORM_PIVOT:
    case AMX_TRANSFORM_VALUE_COUNT:
        break;
    }
    return amx_track_default_zero_vec3();
}

static amx_vec3 value_vec3(const amx_transform *t, amx_transform_value v) { return t->values[v].as.v3; }

/* ---- matrices ---- */

/* R: the rotation the mode selects. */
static amx_mat34 rotation_matrix(const amx_transform *t)
{
    if (t->mode == AMX_ROTATION_MODE_EULER)
        return amx_mat34_from_euler(value_vec3(t, AMX_TRANSFORM_ROTEULER), t->order);
    return amx_mat34_from_quat(t->values[AMX_TRANSFORM_ROTQUAT].as.q);
}

/* P = T(pivot) * R * S(scale) * T(-pivot): 3x3 part R*S, translation pivot - R*S*pivot. */
static amx_mat34 pivot_part(const amx_transform *t)
{
    amx_mat34 rotation = rotation_matrix(t);
    amx_mat34 scaling = amx_mat34_scaling(value_vec3(t, AMX_TRANSFORM_SCALE));
    amx_mat34 m = amx_mat34_mul(&rotation, &scaling);
    amx_vec3 pivot = value_vec3(t, AMX_TRANSFORM_PIVOT);
    amx_vec3 offset = amx_vec3_sub(pivot, amx_mat34_transform_vector(&m, pivot));
    m.m[9] = offset.x;
    m.m[10] = offset.y;
    m.m[11] = offset.z;
    return m;
}

/* T(v) * m: adds v to the translation column. */
static amx_mat34 translated(amx_mat34 m, amx_vec3 v)
{
    m.m[9] += v.x;
    m.m[10] += v.y;
    m.m[11] += v.z;
    return m;
}

/* 1/s per component, 0 for a zero component. */
static float inverse_or_zero(float s) { return s == 0.0f ? 0.0f : 1.0f / s; }

static amx_vec3 inverse_scale(amx_vec3 s)
{
    return amx_vec3_make(inverse_or_zero(s.x), inverse_or_zero(s.y), inverse_or_zero(s.z));
}

static void rebuild_local(amx_transform *t)
{
    t->local = translated(pivot_part(t), value_vec3(t, AMX_TRANSFORM_POS));
    amx_animatable_clear_flags(&t->animatable);
    t->local_version++;
}

/* The local matrix, rebuilt when a value was touched. */
static void update_local(amx_transform *t)
{
    if (amx_animatable_any_touched(&t->animatable))
        rebuild_local(t);
}

/* W_parent * L, or W_parent * T(pos) * S(parent scale)^-1 * P without scale inheritance. */
static void rebuild_world(amx_transform *t)
{
    const amx_transform *parent = t->parent;
    if (!parent) {
        t->world = t->local;
    } else if (t->inherit_scale) {
        t->world = amx_mat34_mul(&parent->world, &t->local);
    } else {
        amx_mat34 unscale = amx_mat34_scaling(inverse_scale(value_vec3(parent, AMX_TRANSFORM_SCALE)));
        amx_mat34 pivoted = pivot_part(t);
        amx_mat34 local = translated(amx_mat34_mul(&unscale, &pivoted), value_vec3(t, AMX_TRANSFORM_POS));
        t->world = amx_mat34_mul(&parent->world, &local);
    }
    t->seen_local_version = t->local_version;
    t->seen_parent_version = parent ? parent->world_version : 0u;
    t->world_valid = true;
    t->world_version++;
}

/* Brings t's world matrix up to date, assuming its parent's already is. */
static void update_world_one(amx_transform *t)
{
    update_local(t);
    bool stale = !t->world_valid || t->seen_local_version != t->local_version ||
                 (t->parent && t->seen_parent_version != t->parent->world_version);
    if (stale)
        rebuild_world(t);
}

/* Updates the chain root .. t top-down without recursion or a stack: the walk
 * up reverses the parent links, the walk down restores each link just before
 * updating that node (single-threaded by contract, so nobody sees the reversal). */
static void update_world_chain(amx_transform *t)
{
    amx_transform *below = NULL;
    amx_transform *node = t;
    while (node) {
        amx_transform *up = node->parent;
        node->parent = below;
        below = node;
        node = up;
    }
    amx_transform *above = NULL;
    node = below; /* the root */
    while (node) {
        amx_transform *down = node->parent;
        node->parent = above;
        update_world_one(node);
        above = node;
        node = down;
    }
}

const amx_mat34 *amx_transform_local_matrix(amx_transform *t)
{
    update_local(t);
    return &t->local;
}

const amx_mat34 *amx_transform_world_matrix(amx_transform *t)
{
    update_world_chain(t);
    return &t->world;
}

/* ---- init, mode, parent ---- */

static bool mode_is_valid(amx_rotation_mode mode) { return (unsigned)mode < (unsigned)AMX_ROTATION_MODE_COUNT; }

static bool order_is_valid(amx_euler_order order) { return (unsigned)order < (unsigned)AMX_EULER_ORDER_COUNT; }

static amx_result check_default_tracks(const amx_track *const tracks[AMX_TRANSFORM_VALUE_COUNT], amx_error *err)
{
    for (unsigned v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
        if (!tracks[v] || amx_track_get_type(tracks[v]) == value_types[v])
            continue;
        const char *have = amx_type_name(amx_track_get_type(tracks[v]));
        return amx__fail(err, AMX_ERR_TYPE_MISMATCH, "transform: default track of '%s' is %s, expected %s",
                         value_names[v], have ? have : "invalid", amx_type_name(value_types[v]));
    }
    return AMX_OK;
}

amx_result amx_transform_init(amx_transform *t, const amx_transform_desc *desc, amx_error *err)
{
    if (!t)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "transform: NULL transform");
    amx_rotation_mode mode = desc ? desc->mode : AMX_ROTATION_MODE_QUAT;
    amx_euler_order order = desc ? desc->order : AMX_EULER_ORDER_XYZ;
    if (!mode_is_valid(mode) || !order_is_valid(order))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "transform: invalid rotation mode %d or Euler order %d",
                         (int)mode, (int)order);
    if (desc) {
        amx_result r = check_default_tracks(desc->default_tracks, err);
        if (r != AMX_OK)
            return r;
    }

    for (unsigned v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
        const amx_track *given = desc ? desc->default_tracks[v] : NULL;
        t->defaults[v] = given ? given : static_default_track((amx_transform_value)v);
        t->values[v].type = value_types[v];
    }
    amx_animatable_desc anim;
    anim.values = t->values;
    anim.value_names = value_names;
    anim.default_tracks = t->defaults;
    anim.value_count = AMX_TRANSFORM_VALUE_COUNT;
    anim.child_bit_count = 0;
    anim.flags = t->flags;
    anim.flag_words = (uint32_t)(sizeof t->flags / sizeof t->flags[0]);
    amx_result r = amx_animatable_init(&t->animatable, &anim, err);
    if (r != AMX_OK)
        return r;

    t->mode = mode;
    t->order = order;
    t->inherit_scale = !(desc && desc->no_inherit_scale);
    t->parent = NULL;
    t->local_version = 0;
    t->world_version = 0;
    t->seen_local_version = 0;
    t->seen_parent_version = 0;
    t->world_valid = false;
    t->world = amx_mat34_identity();
    rebuild_local(t); /* local_version 1: the rest pose */
    return AMX_OK;
}

amx_result amx_transform_set_mode(amx_transform *t, amx_rotation_mode mode, amx_euler_order order)
{
    if (!t || !mode_is_valid(mode) || !order_is_valid(order))
        return AMX_ERR_INVALID_ARGUMENT;
    t->mode = mode;
    t->order = order;
    /* Touch the rotation now in use so the local matrix is rebuilt. */
    amx_animatable_touch(&t->animatable,
                         mode == AMX_ROTATION_MODE_EULER ? AMX_TRANSFORM_ROTEULER : AMX_TRANSFORM_ROTQUAT);
    return AMX_OK;
}

amx_result amx_transform_set_parent(amx_transform *t, amx_transform *parent)
{
    if (!t)
        return AMX_ERR_INVALID_ARGUMENT;
    for (const amx_transform *p = parent; p; p = p->parent)
        if (p == t)
            return AMX_ERR_CYCLE;
    t->parent = parent;
    t->world_valid = false;
    return AMX_OK;
}

/* ---- setters ---- */

static amx_result set_vec3(amx_transform *t, amx_transform_value v, amx_vec3 x)
{
    if (!t)
        return AMX_ERR_INVALID_ARGUMENT;
    const float components[3] = {x.x, x.y, x.z};
    if (!amx__all_finite(components, 3))
        return AMX_ERR_NON_FINITE;
    t->values[v].as.v3 = x;
    amx_animatable_touch(&t->animatable, (uint32_t)v);
    return AMX_OK;
}

amx_vec3 amx_transform_pos(const amx_transform *t) { return t->values[AMX_TRANSFORM_POS].as.v3; }
amx_vec3 amx_transform_rot_euler(const amx_transform *t) { return t->values[AMX_TRANSFORM_ROTEULER].as.v3; }
amx_quat amx_transform_rot_quat(const amx_transform *t) { return t->values[AMX_TRANSFORM_ROTQUAT].as.q; }
amx_vec3 amx_transform_scale(const amx_transform *t) { return t->values[AMX_TRANSFORM_SCALE].as.v3; }
amx_vec3 amx_transform_pivot(const amx_transform *t) { return t->values[AMX_TRANSFORM_PIVOT].as.v3; }

amx_result amx_transform_set_pos(amx_transform *t, amx_vec3 pos) { return set_vec3(t, AMX_TRANSFORM_POS, pos); }

amx_result amx_transform_set_rot_euler(amx_transform *t, amx_vec3 angles)
{
    return set_vec3(t, AMX_TRANSFORM_ROTEULER, angles);
}

amx_result amx_transform_set_scale(amx_transform *t, amx_vec3 scale) { return set_vec3(t, AMX_TRANSFORM_SCALE, scale); }

amx_result amx_transform_set_pivot(amx_transform *t, amx_vec3 pivot) { return set_vec3(t, AMX_TRANSFORM_PIVOT, pivot); }

amx_result amx_transform_set_rot_quat(amx_transform *t, amx_quat q)
{
    if (!t)
        return AMX_ERR_INVALID_ARGUMENT;
    const float components[4] = {q.x, q.y, q.z, q.w};
    if (!amx__all_finite(components, 4))
        return AMX_ERR_NON_FINITE;
    t->values[AMX_TRANSFORM_ROTQUAT].as.q = q;
    amx_animatable_touch(&t->animatable, AMX_TRANSFORM_ROTQUAT);
    return AMX_OK;
}

/* ---- mixer ---- */

amx_result amx_transform_register(amx_transform *t, amx_mixer *mixer, const char *prefix, bool detail,
                                  int32_t *out_channel_ids)
{
    if (!t)
        return AMX_ERR_INVALID_ARGUMENT;
    return amx_animatable_register(&t->animatable, mixer, prefix, detail, out_channel_ids);
}
