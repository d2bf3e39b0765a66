/* animix/additive.h - additive animations: differences from a reference pose.
 *
 * An additive animation holds, for every track of a source animation, the
 * difference ("delta") between the source and a reference value of the same
 * channel. Played in an additive mixer slot (amx_mixer_set_slot_additive) or
 * added to a pose (amx_pose_add), the delta is applied on top of the normal
 * blend with a weight b (slot weight x channel or bone weight):
 *
 *   operation    delta (amx_additive_animation)   applied with weight b
 *   ADD          d = v_src - v_ref                v = v + b d
 *   quaternion   dq = conj(q_ref) q_src           q = normalise(q slerp(identity, dq, b))
 *   MULTIPLY     ds = s_src / s_ref (per axis)    s = s (1 + b (ds - 1)) (per axis)
 *
 * so with b = 1 on a base that plays the reference, the result is the source
 * (q_ref dq = q_src, ...), and with b = 0 nothing changes. slerp(identity, dq,
 * b) turns by b times dq's angle (dq taken with w >= 0, the shortest arc;
 * b > 1 extrapolates), about dq's axis: the rotation is applied in the
 * channel's local frame (after the base rotation).
 *
 * Which operation a channel uses (amx_delta_op_of): quaternions always the
 * quaternion one; vec3 channels whose name is "scale" or ends in ".scale"
 * (the scale of transforms and skeleton bones registered with a prefix ending
 * in '.', e.g. "Hips.scale", the names every importer writes) MULTIPLY; every
 * other float, vec3, int and rgba channel ADD (positions, Euler angles,
 * pivots, colours). amx_additive_desc.multiplicative lists further vec3
 * channels to multiply; a mixer channel can override the rule
 * (amx_channel_desc.delta). The maker and the player must agree: use the same
 * names (or the same overrides) on both sides.
 *
 * Per type:
 * - float, vec3: as above, in float (the delta) and double (applying it).
 * - int: d = v_src - v_ref must fit an int32 (and +-2^24 on interpolating
 *   tracks); applied as floor(v + b d + 0.5), clamped to the int32 range.
 * - rgba: an rgba track cannot hold negative numbers, so the delta is stored
 *   with a bias of 128: byte = d + 128 per channel (alpha included), d in
 *   [-128, 127] (AMX_ERR_VALUE_RANGE otherwise: choose a closer reference);
 *   applied as clamp(floor(c + b (byte - 128) + 0.5), 0, 255).
 * - bool and string (visibility, event markers, labels): copied unchanged, so
 *   the markers of the source stay in the additive animation; additive slots
 *   and amx_pose_add ignore these channels (they keep the normal blend's value).
 *
 * Exactness: the delta maps (v -> v - r, v -> v / r per axis, q -> c q for a
 * unit c) are applied to the keys, Bezier tangents (quaternion tangents as
 * 4-vectors; tangents unchanged by a subtraction), TCB keys (key 0 becomes
 * the angle-axis of c Q_0, later keys keep their angle about the axis turned
 * by c, as in retarget.h) and default values, and commute with every
 * interpolation of track.h; key times, kinds, TCB parameters, step flags,
 * ranges and loop flags are kept. So the delta track evaluates to the delta of
 * the source track at every time, not only at the keys, up to float rounding
 * (rgba and int: up to one unit where rounding an interpolated value lands on
 * a .5 boundary, and rgba where the source's curve leaves 0..255 between keys).
 *
 * Ownership: the new animation belongs to the caller (give it to an animation
 * set or free it). Memory: allocates the animation and temporary arrays (all
 * freed on failure). Thread-safe on distinct outputs: the inputs are only read. */
#ifndef AMX_ADDITIVE_H
#define AMX_ADDITIVE_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "alloc.h"
#include "animation.h"
#include "result.h"
#include "value.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How a channel's delta is made and applied (table above). */
typedef enum amx_delta_op {
    AMX_DELTA_OP_AUTO,     /* default: by type and name, amx_delta_op_of */
    AMX_DELTA_OP_ADD,      /* float, vec3, int, rgba: v + b d; quaternions: the quaternion operation */
    AMX_DELTA_OP_MULTIPLY, /* vec3 only: per-axis scale ratio */
    AMX_DELTA_OP_COUNT
} amx_delta_op;

/* The rule above: AMX_DELTA_OP_MULTIPLY for a vec3 channel named "scale" or
 * "<...>.scale", else AMX_DELTA_OP_ADD (also for quaternions, bool, string,
 * a NULL name or an invalid type). Never AMX_DELTA_OP_AUTO. */
AMX_API amx_delta_op amx_delta_op_of(const char *channel_name, amx_type type);

typedef struct amx_additive_desc {
    const amx_animation *source;           /* the animation to make additive; required */
    const amx_animation *reference;        /* NULL (default): the source itself */
    bool has_reference_time;               /* false (default): the reference's begin time */
    float reference_time;                  /* finite; every reference track is evaluated here */
    const char *const *multiplicative;     /* [multiplicative_count] more vec3 channels to multiply */
    uint32_t multiplicative_count;         /* (names without a source track are ignored) */
    const char *name;                      /* new animation's name; NULL: source's + "_additive" */
} amx_additive_desc;

/* Builds the additive animation of desc->source into *out (untouched on
 * failure): one track per source track, of the same name, type, kind and key
 * times, holding the delta from the reference value, the reference track of
 * the same name evaluated once at the reference time (amx_track_eval, so a
 * looping reference wraps). The minimum end time is kept. Errors (err, may be
 * NULL, names the track):
 * AMX_ERR_INVALID_ARGUMENT (NULL desc, source or out; a NULL multiplicative
 * array or entry with a non-zero count; a half-set allocator),
 * AMX_ERR_NON_FINITE (reference_time NaN or infinite),
 * AMX_ERR_NOT_FOUND (the reference animation has no track for a non-bool,
 * non-string source track), AMX_ERR_TYPE_MISMATCH (the reference track has
 * another type; a multiplicative name whose source track is not vec3),
 * AMX_ERR_VALUE_RANGE (a zero component of a reference scale, an int delta
 * beyond int32, an rgba delta outside [-128, 127]), AMX_ERR_OUT_OF_MEMORY,
 * and the track and animation builders' errors (a delta key or tangent
 * overflowing a float). */
AMX_API amx_result amx_additive_animation(const amx_additive_desc *desc, const amx_allocator *allocator,
                                          amx_animation **out, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ADDITIVE_H */
