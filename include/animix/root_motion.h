/* animix/root_motion.h - root motion: moving the character, not the root bone.
 *
 * Extraction (offline): amx_root_motion_extract() copies an animation and
 * splits the root bone's motion out of it:
 *   - the chosen translation axes of "<root>.pos" go into a new vec3 track
 *     "<root>.motion_pos" holding the displacement from the first key; the
 *     root's pos track keeps the first key's value on those axes;
 *   - with `yaw`, the rotation about the up axis of "<root>.rotquat" goes
 *     into a float track "<root>.motion_yaw" (radians from the first key,
 *     unwrapped, so several turns accumulate); the root's rotation keeps the
 *     first key's yaw: q'_k = R_up(-(yaw_k - yaw_0)) * q_k, where yaw_k is
 *     the twist of q_k about up, 2 atan2(dot(xyz, up), w).
 * The motion tracks never loop (they are read over the animation's range).
 * Translations split exactly for every track kind (keys, Bezier tangents and
 * TCB keys are linear in the values). Yaw is split at the keys of a LINEAR or
 * CONSTANT rotation track (other kinds: AMX_ERR_UNSUPPORTED); between keys
 * the two parts are interpolated separately, which equals the original
 * whenever the rotation between two keys turns about the up axis only.
 *
 * Per-frame delta: amx_root_motion_delta() gives the motion between two
 * UNWRAPPED local times (begin + (global - origin) * speed, before any
 * wrapping). Played looping, every crossed loop adds the loop's whole
 * displacement M(end) - M(begin), so the deltas of consecutive frames always
 * sum to the motion between the first and last time - across wraps and in
 * backward play; played clamped, the times are clamped to [begin, end]. The
 * translation delta is expressed in the character's frame at t0 (rotated by
 * -motion_yaw(t0) about up), so a game moves its character with
 *     position += R_up(heading) * delta_pos;  heading += delta_yaw.
 * amx_playlist_root_motion() blends the deltas of a play list's slots by
 * their weights.
 *
 * (up: the zero vector means (0, 1, 0).)
 *
 * Thread-safe (pure functions over immutable animations); no allocation but
 * in amx_root_motion_extract. */
#ifndef AMX_ROOT_MOTION_H
#define AMX_ROOT_MOTION_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "alloc.h"
#include "animation.h"
#include "animation_set.h"
#include "math.h"
#include "playlist.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Translation axes of amx_root_motion_desc.axes. */
#define AMX_ROOT_MOTION_X 1u
#define AMX_ROOT_MOTION_Y 2u
#define AMX_ROOT_MOTION_Z 4u

typedef struct amx_root_motion_desc {
    const amx_animation *source; /* read only */
    const char *root;            /* root bone channel prefix: "Hips" for "Hips.pos" */
    const char *name;            /* the new animation's name (NULL: the source's) */
    uint32_t axes;               /* AMX_ROOT_MOTION_* translation axes to extract (0: none) */
    bool yaw;                    /* also extract the rotation about up */
    amx_vec3 up;                 /* up axis for yaw (zero: (0, 1, 0), glTF's) */
} amx_root_motion_desc;

/* Builds the animation without root motion plus the motion tracks (*out owns
 * it; the source is unchanged). AMX_ERR_INVALID_ARGUMENT (missing source,
 * root, unknown axis bits, nothing to extract), AMX_ERR_NOT_FOUND (no
 * "<root>.pos" track when axes are set, no "<root>.rotquat" with yaw),
 * AMX_ERR_DUPLICATE_NAME (the motion tracks already exist),
 * AMX_ERR_UNSUPPORTED (yaw of a Bezier or TCB rotation), AMX_ERR_NON_FINITE
 * (a NaN or infinite up component), AMX_ERR_LIMIT (a root name so long that
 * "<root>.motion_yaw" exceeds 511 bytes), and the codes of amx_track_create /
 * amx_animation_create (e.g. a displacement overflowing a float). */
AMX_API amx_result amx_root_motion_extract(const amx_root_motion_desc *desc, const amx_allocator *allocator,
                                           amx_animation **out, amx_error *err);

/* Motion of `root` in anim between unwrapped local times t0 and t1 (see
 * above). A missing motion track contributes zero. AMX_ERR_INVALID_ARGUMENT
 * for a NULL animation, root or delta_pos, AMX_ERR_NON_FINITE for NaN/inf
 * times or up components; outputs untouched on failure. delta_yaw may be NULL. */
AMX_API amx_result amx_root_motion_delta(const amx_animation *anim, const char *root, amx_vec3 up, bool loop, double t0,
                                         double t1, amx_vec3 *delta_pos, float *delta_yaw);

/* Weighted mean of the deltas of every play list slot with an animation and
 * a weight > 0 at global_t1, between global_t0 and global_t1: each slot's
 * unwrapped local times from its origin and speed, looping when its wrap mode
 * is REPEAT (sync groups are not taken into account). No such slot: zero
 * motion. AMX_ERR_NO_ANIMATION_SET, AMX_ERR_NON_FINITE (times or up, checked
 * whether or not a slot plays); outputs untouched on failure. */
AMX_API amx_result amx_playlist_root_motion(const amx_playlist *pl, const char *root, amx_vec3 up, double global_t0,
                                            double global_t1, amx_vec3 *delta_pos, float *delta_yaw);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ROOT_MOTION_H */
