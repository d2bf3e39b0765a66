/* Additive layers on the fast skeleton path (pose.h, additive.h): sampling a
 * delta clip (bones without a track are the identity delta) and adding a
 * delta pose with a weight. The formulas are the mixer's additive slots'
 * (animation/additive_internal.h), so both paths agree bit for bit on the
 * same inputs. Scalar code; never allocates. */
#include "animation/additive_internal.h"
#include "pose/pose_internal.h"

/* The identity delta of bone b's channel c (translation 0, rotation identity, scale 1). */
static void set_identity(amx_pose *delta, uint32_t b, uint32_t c)
{
    static const amx_vec3 zero = {0.0f, 0.0f, 0.0f}, one = {1.0f, 1.0f, 1.0f};
    static const amx_quat identity = {0.0f, 0.0f, 0.0f, 1.0f};
    if (c == AMX__POSE_POS)
        delta->translations[b] = zero;
    else if (c == AMX__POSE_ROT)
        delta->rotations[b] = identity;
    else
        delta->scales[b] = one;
}

void amx_pose_sample_additive(const amx_pose_clip *clip, float time, amx_track_cursor *cursors, amx_pose *delta)
{
    amx_pose_sample(clip, time, cursors, delta);
    for (uint32_t ci = 0; ci < 3u * clip->bone_count; ci++)
        if (!clip->channels[ci].track)
            set_identity(delta, ci / 3u, ci % 3u);
}

void amx_pose_add(amx_pose *pose, const amx_pose *delta, float weight, const float *bone_weights)
{
    if (!(weight > 0.0f))
        return;
    for (uint32_t i = 0; i < pose->bone_count; i++) {
        double b = (double)(bone_weights ? bone_weights[i] : 1.0f) * (double)weight;
        if (b == 0.0)
            continue;
        pose->translations[i] = amx__additive_vec3(pose->translations[i], delta->translations[i], b);
        pose->rotations[i] = amx__additive_quat(pose->rotations[i], delta->rotations[i], b);
        pose->scales[i] = amx__additive_scale(pose->scales[i], delta->scales[i], b);
    }
}
