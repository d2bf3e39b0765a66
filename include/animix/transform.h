/* animix/transform.h - animatable transforms (scene nodes).
 *
 * A transform has five animated values - pos (vec3), roteuler (vec3, radians
 * by axis), rotquat (quat), scale (vec3), pivot (vec3) - and one rotation mode:
 * quaternion (the default) or Euler with one of the 6 orders. Both rotation
 * values always exist (and may both be channels); the mode selects the one the
 * matrix uses. Local matrix (column vectors):
 *
 *     L = T(pos) * T(pivot) * R * S(scale) * T(-pivot)
 *
 * i.e. p -> pos + pivot + R * scale * (p - pivot). R is the matrix of rotquat
 * (normalised) or of roteuler in the Euler order ("ABC" => R = R_A * R_B * R_C).
 *
 * World matrix through the parent (the seed's two formulas; a root's W is L):
 *     inherit_scale:     W = W_parent * L
 *     not inherit_scale: W = W_parent * T(pos) * S(parent scale)^-1 * T(pivot) * R * S * T(-pivot)
 * where "parent scale" is the parent's scale value (a zero component inverts
 * to 0). Unlike NeL's bones, the inverse scale also applies to the pivot
 * offset, not only to the 3x3 part.
 *
 * Lazy rebuilds: the local matrix is rebuilt only when a value was touched (by
 * the mixer or a setter: the animatable's owner bit), which clears the flags
 * and increments local_version; the world matrix only when local_version or
 * the parent's world_version moved since it was built, or after set_parent.
 * Do not clear the animatable's flags yourself: the rebuild would be missed.
 * The transform hierarchy (set_parent) is separate from the animatable one:
 * a transform has no child bits, and touches do not propagate between
 * transforms (versions do the job).
 *
 * amx_transform is a transparent struct so it can be embedded without
 * allocation; treat its fields as private and use the functions. It points into
 * itself: initialise it in place and never copy or move it afterwards.
 * A parent is borrowed: it must outlive its children (or be detached first).
 * Not thread-safe: a transform belongs to one thread at a time, and so does
 * its whole parent chain (querying a world matrix updates the ancestors). */
#ifndef AMX_TRANSFORM_H
#define AMX_TRANSFORM_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "animatable.h"
#include "math.h"
#include "result.h"
#include "value.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Value indices (and channel-name suffixes). */
typedef enum amx_transform_value {
    AMX_TRANSFORM_POS,      /* "pos" */
    AMX_TRANSFORM_ROTEULER, /* "roteuler" */
    AMX_TRANSFORM_ROTQUAT,  /* "rotquat" */
    AMX_TRANSFORM_SCALE,    /* "scale" */
    AMX_TRANSFORM_PIVOT,    /* "pivot" */
    AMX_TRANSFORM_VALUE_COUNT
} amx_transform_value;

typedef enum amx_rotation_mode {
    AMX_ROTATION_MODE_QUAT,  /* default */
    AMX_ROTATION_MODE_EULER,
    AMX_ROTATION_MODE_COUNT
} amx_rotation_mode;

typedef struct amx_transform amx_transform;
struct amx_transform {
    amx_animatable animatable;
    amx_value values[AMX_TRANSFORM_VALUE_COUNT];
    const amx_track *defaults[AMX_TRANSFORM_VALUE_COUNT];
    uint32_t flags[AMX_ANIMATABLE_FLAG_WORDS(AMX_TRANSFORM_VALUE_COUNT, 0)];
    amx_rotation_mode mode;
    amx_euler_order order;
    bool inherit_scale;
    amx_transform *parent;
    amx_mat34 local;
    amx_mat34 world;
    uint64_t local_version;  /* incremented at each local rebuild */
    uint64_t world_version;  /* incremented at each world rebuild */
    uint64_t seen_local_version;
    uint64_t seen_parent_version;
    bool world_valid;
};

typedef struct amx_transform_desc {
    /* Rest values, one DEFAULT-style track per value (NULL: pos 0, euler 0,
     * identity, scale 1, pivot 0). Borrowed: must outlive the transform. */
    const amx_track *default_tracks[AMX_TRANSFORM_VALUE_COUNT];
    amx_rotation_mode mode;   /* default AMX_ROTATION_MODE_QUAT */
    amx_euler_order order;    /* Euler order, default AMX_EULER_ORDER_XYZ */
    bool no_inherit_scale;    /* default false: inherit the parent's scale */
} amx_transform_desc;

/* Initialises t in place with its values at their defaults, no parent, and
 * builds the local matrix (local_version 1, flags clear). desc may be NULL.
 * AMX_ERR_TYPE_MISMATCH when a default track has the wrong type,
 * AMX_ERR_INVALID_ARGUMENT for a NULL t, a bad mode or order; t untouched on failure. */
AMX_API amx_result amx_transform_init(amx_transform *t, const amx_transform_desc *desc, amx_error *err);

/* Changes the rotation mode and Euler order (components are kept; the
 * rotation value the new mode uses is touched, so the matrix is rebuilt).
 * AMX_ERR_INVALID_ARGUMENT for bad values or a NULL t (t unchanged). */
AMX_API amx_result amx_transform_set_mode(amx_transform *t, amx_rotation_mode mode, amx_euler_order order);
/* Sets (or clears, with NULL) the parent; the world matrix is rebuilt at the
 * next query. AMX_ERR_CYCLE (unchanged) if parent is t or below t. */
AMX_API amx_result amx_transform_set_parent(amx_transform *t, amx_transform *parent);

/* Setters store the value as given (a quaternion is normalised only when the
 * matrix is built) and touch it. Non-finite components: AMX_ERR_NON_FINITE,
 * unchanged and not touched. NULL t: AMX_ERR_INVALID_ARGUMENT. */
AMX_API amx_result amx_transform_set_pos(amx_transform *t, amx_vec3 pos);
AMX_API amx_result amx_transform_set_rot_euler(amx_transform *t, amx_vec3 angles);
AMX_API amx_result amx_transform_set_rot_quat(amx_transform *t, amx_quat q);
AMX_API amx_result amx_transform_set_scale(amx_transform *t, amx_vec3 scale);
AMX_API amx_result amx_transform_set_pivot(amx_transform *t, amx_vec3 pivot);

/* The current values (the fields of amx_transform are private: read them
 * through these). t must not be NULL. */
AMX_API amx_vec3 amx_transform_pos(const amx_transform *t);
AMX_API amx_vec3 amx_transform_rot_euler(const amx_transform *t);
AMX_API amx_quat amx_transform_rot_quat(const amx_transform *t);
AMX_API amx_vec3 amx_transform_scale(const amx_transform *t);
AMX_API amx_vec3 amx_transform_pivot(const amx_transform *t);

/* The local matrix, rebuilt first if a value was touched since the last build
 * (the touch flags are then cleared). */
AMX_API const amx_mat34 *amx_transform_local_matrix(amx_transform *t);
/* The world matrix, updating the parent chain first (root to t, iteratively:
 * any depth); rebuilt only when the local matrix or the parent's world matrix
 * changed. The pointers stay valid as long as t. */
AMX_API const amx_mat34 *amx_transform_world_matrix(amx_transform *t);

/* Registers the five values with the mixer as prefix + "pos", ... (global
 * channels unless detail). out_channel_ids: NULL or 5 entries (-1 = not added). */
AMX_API amx_result amx_transform_register(amx_transform *t, amx_mixer *mixer, const char *prefix, bool detail,
                                          int32_t *out_channel_ids);

/* Value names: "pos", "roteuler", "rotquat", "scale", "pivot"; NULL if invalid. */
AMX_API const char *amx_transform_value_name(amx_transform_value v);

#ifdef __cplusplus
}
#endif

#endif /* AMX_TRANSFORM_H */
