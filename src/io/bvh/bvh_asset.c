/* BVH asset builder: the parsed document becomes one skeleton (rest pose =
 * OFFSETs, joints in file order) and one animation of LINEAR tracks:
 *   "<joint>.pos"     per key: the OFFSET with each position channel's
 *                     component replaced by the channel's value;
 *   "<joint>.rotquat" per key: R = R_c1(a1) R_c2(a2) ... for the rotation
 *                     channels c1, c2, ... in the file's order (degrees;
 *                     first listed = outermost), computed in double,
 *                     hemisphere-aligned to the previous key. */
#include <math.h>
#include <string.h>

#include "animix/animation.h"
#include "animix/animation_set.h"
#include "animix/skeleton.h"
#include "animix/track.h"
#include "bvh_internal.h"
#include "internal.h"

amx__dquat amx__bvh_channel_rotation(uint8_t channel, double degrees)
{
    const double half = degrees * (3.14159265358979323846 / 360.0);
    const double s = sin(half);
    amx__dquat q = amx__dquat_make(0.0, 0.0, 0.0, cos(half));
    if (channel == BVH_CHANNEL_XROT)
        q.x = s;
    else if (channel == BVH_CHANNEL_YROT)
        q.y = s;
    else
        q.z = s;
    return q;
}

static bool is_position(uint8_t channel) { return channel <= BVH_CHANNEL_ZPOS; }

static bool joint_has(const bvh_joint *joint, bool position)
{
    for (uint8_t c = 0; c < joint->channel_count; c++)
        if (is_position(joint->channels[c]) == position)
            return true;
    return false;
}

amx_quat amx__bvh_rotation(const uint8_t *channels, uint8_t count, const float *values)
{
    amx__dquat q = amx__dquat_make(0.0, 0.0, 0.0, 1.0);
    for (uint8_t c = 0; c < count; c++)
        if (!is_position(channels[c]))
            q = amx__dquat_mul(q, amx__bvh_channel_rotation(channels[c], (double)values[c]));
    double n = sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return amx_quat_make((float)(q.x / n), (float)(q.y / n), (float)(q.z / n), (float)(q.w / n));
}

/* The joint's rotation at one frame from its values. */
static amx_quat frame_rotation(const bvh_joint *joint, const float *frame_values)
{
    return amx__bvh_rotation(joint->channels, joint->channel_count, frame_values + joint->first_value);
}

static amx_vec3 frame_position(const bvh_joint *joint, const float *frame_values)
{
    float p[3] = {(float)joint->offset[0], (float)joint->offset[1], (float)joint->offset[2]};
    for (uint8_t c = 0; c < joint->channel_count; c++)
        if (is_position(joint->channels[c]))
            p[joint->channels[c] - BVH_CHANNEL_XPOS] = frame_values[joint->first_value + c];
    return amx_vec3_make(p[0], p[1], p[2]);
}

/* Temporary arrays of the build, in one allocation. */
typedef struct bvh_build {
    const bvh_document *doc;
    unsigned char *block;
    size_t block_size;
    amx_bone_desc *bones;     /* [joint_count] */
    amx_track **tracks;       /* [2 joint_count] */
    const char **track_names; /* [2 joint_count] */
    void *keys;               /* [frame_count] amx_quat or amx_vec3 */
    char *names;              /* "<joint>\0<joint>.pos\0<joint>.rotquat\0" per joint */
    uint32_t track_count;
} bvh_build;

static size_t names_size(const bvh_document *doc, bool *overflow)
{
    size_t total = 0;
    for (uint32_t j = 0; j < doc->joint_count; j++) {
        size_t n = doc->joints[j].name_len;
        if (n > (SIZE_MAX - total) / 4u - 16u) {
            *overflow = true;
            return 0;
        }
        total += 3u * n + sizeof("") + sizeof(".pos") + sizeof(".rotquat");
    }
    return total;
}

static amx_result build_begin(bvh_build *b, const bvh_document *doc, amx_error *err)
{
    memset(b, 0, sizeof *b);
    b->doc = doc;
    const size_t joints = doc->joint_count;
    bool overflow = false;
    size_t offset = 0, bones_at = 0, tracks_at = 0, names_at = 0, keys_at = 0, text_at = 0;
    size_t text = names_size(doc, &overflow);
    bool ok = !overflow && amx__size_carve(&offset, joints * sizeof(amx_bone_desc), 16, &bones_at) &&
              amx__size_carve(&offset, 2u * joints * sizeof(amx_track *), sizeof(void *), &tracks_at) &&
              amx__size_carve(&offset, 2u * joints * sizeof(char *), sizeof(void *), &names_at) &&
              amx__size_carve(&offset, (size_t)doc->frame_count * sizeof(amx_quat), 16, &keys_at) &&
              amx__size_carve(&offset, text, 1, &text_at);
    if (!ok)
        return amx__fail(err, AMX_ERR_LIMIT, "bvh: size overflow");
    b->block = (unsigned char *)amx__calloc(&doc->allocator, offset, 16);
    if (!b->block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "bvh: out of memory (%zu bytes)", offset);
    b->block_size = offset;
    b->bones = (amx_bone_desc *)(void *)(b->block + bones_at);
    b->tracks = (amx_track **)(void *)(b->block + tracks_at);
    b->track_names = (const char **)(void *)(b->block + names_at);
    b->keys = b->block + keys_at;
    b->names = (char *)(b->block + text_at);
    return AMX_OK;
}

/* Frees the temporaries and the tracks still owned by the build. */
static void build_end(bvh_build *b)
{
    for (uint32_t i = 0; i < b->track_count; i++)
        amx_track_free(b->tracks[i]);
    amx__free(&b->doc->allocator, b->block, b->block_size);
}

/* Writes "<joint><suffix>\0" at *cursor and returns it. */
static const char *put_name(char **cursor, const bvh_joint *joint, const char *suffix)
{
    char *start = *cursor;
    size_t suffix_len = strlen(suffix);
    memcpy(start, joint->name, joint->name_len);
    memcpy(start + joint->name_len, suffix, suffix_len + 1);
    *cursor = start + joint->name_len + suffix_len + 1;
    return start;
}

static amx_result create_skeleton(bvh_build *b, amx_skeleton **skeleton, amx_error *err)
{
    const bvh_document *doc = b->doc;
    char *cursor = b->names;
    for (uint32_t j = 0; j < doc->joint_count; j++) {
        const bvh_joint *joint = &doc->joints[j];
        amx_bone_desc *bone = &b->bones[j];
        bone->name = put_name(&cursor, joint, "");
        bone->parent = joint->parent;
        bone->pos = amx_vec3_make((float)joint->offset[0], (float)joint->offset[1], (float)joint->offset[2]);
        bone->rot = amx_quat_identity();
        bone->scale = amx_vec3_make(1.0f, 1.0f, 1.0f);
    }
    return amx_skeleton_create(b->bones, doc->joint_count, &doc->allocator, skeleton, err);
}

/* Adds a LINEAR track of `type` over the document's key times. */
static amx_result add_track(bvh_build *b, const char *name, amx_type type, amx_error *err)
{
    amx_track_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.kind = AMX_TRACK_KIND_LINEAR;
    desc.type = type;
    desc.key_count = b->doc->frame_count;
    desc.times = b->doc->times;
    if (type == AMX_TYPE_QUAT)
        desc.values.q = (const amx_quat *)b->keys;
    else
        desc.values.v3 = (const amx_vec3 *)b->keys;
    amx_track *track = NULL;
    amx_result r = amx_track_create(&desc, &b->doc->allocator, &track, err);
    if (r != AMX_OK)
        return r;
    b->track_names[b->track_count] = name;
    b->tracks[b->track_count++] = track;
    return AMX_OK;
}

static amx_result add_position_track(bvh_build *b, const bvh_joint *joint, const char *name, amx_error *err)
{
    const bvh_document *doc = b->doc;
    amx_vec3 *keys = (amx_vec3 *)b->keys;
    for (uint32_t k = 0; k < doc->frame_count; k++)
        keys[k] = frame_position(joint, doc->values + (size_t)k * doc->values_per_frame);
    return add_track(b, name, AMX_TYPE_VEC3, err);
}

static amx_result add_rotation_track(bvh_build *b, const bvh_joint *joint, const char *name, amx_error *err)
{
    const bvh_document *doc = b->doc;
    amx_quat *keys = (amx_quat *)b->keys;
    for (uint32_t k = 0; k < doc->frame_count; k++) {
        amx_quat q = frame_rotation(joint, doc->values + (size_t)k * doc->values_per_frame);
        keys[k] = k > 0 ? amx_quat_align(q, keys[k - 1]) : q;
    }
    return add_track(b, name, AMX_TYPE_QUAT, err);
}

/* The tracks of every joint, named after the bone names already written. */
static amx_result create_tracks(bvh_build *b, amx_error *err)
{
    const bvh_document *doc = b->doc;
    char *cursor = b->names;
    amx_result r = AMX_OK;
    for (uint32_t j = 0; j < doc->joint_count && r == AMX_OK; j++) {
        const bvh_joint *joint = &doc->joints[j];
        cursor += joint->name_len + 1; /* the bone name */
        const char *pos_name = put_name(&cursor, joint, ".pos");
        const char *rot_name = put_name(&cursor, joint, ".rotquat");
        if (joint_has(joint, true))
            r = add_position_track(b, joint, pos_name, err);
        if (r == AMX_OK && joint_has(joint, false))
            r = add_rotation_track(b, joint, rot_name, err);
    }
    return r;
}

/* Animation, set and asset; takes the tracks and the skeleton on success. */
static amx_result assemble(bvh_build *b, const char *name, amx_skeleton *skeleton, amx_asset **out,
                           amx_error *err)
{
    const amx_allocator *a = &b->doc->allocator;
    amx_animation_desc anim_desc;
    memset(&anim_desc, 0, sizeof anim_desc);
    anim_desc.name = name;
    anim_desc.track_names = b->track_names;
    anim_desc.tracks = b->tracks;
    anim_desc.track_count = b->track_count;
    amx_animation *anim = NULL;
    amx_result r = amx_animation_create(&anim_desc, a, &anim, err);
    if (r != AMX_OK)
        return r;
    b->track_count = 0; /* owned by the animation now */

    amx_animation_set_desc set_desc;
    memset(&set_desc, 0, sizeof set_desc);
    set_desc.animations = &anim;
    set_desc.animation_count = 1;
    amx_animation_set *set = NULL;
    r = amx_animation_set_create(&set_desc, a, &set, err);
    if (r != AMX_OK) {
        amx_animation_free(anim);
        return r;
    }
    amx_asset_desc asset_desc;
    memset(&asset_desc, 0, sizeof asset_desc);
    asset_desc.set = set;
    asset_desc.skeletons = &skeleton;
    asset_desc.skeleton_names = &name;
    asset_desc.skeleton_count = 1;
    r = amx_asset_create(&asset_desc, a, out, err);
    if (r != AMX_OK)
        amx_animation_set_free(set);
    return r;
}

amx_result amx__bvh_build_asset(const bvh_document *doc, const char *name, amx_asset **out, amx_error *err)
{
    bvh_build b;
    amx_result r = build_begin(&b, doc, err);
    if (r != AMX_OK)
        return r;
    amx_skeleton *skeleton = NULL;
    r = create_skeleton(&b, &skeleton, err);
    if (r == AMX_OK)
        r = create_tracks(&b, err);
    if (r == AMX_OK)
        r = assemble(&b, name, skeleton, out, err);
    if (r != AMX_OK)
        amx_skeleton_free(skeleton);
    build_end(&b);
    return r;
}
