/* The mixer's pose path for skeleton bones (mixer_internal.h): the bone
 * channels a skeleton instance registered are evaluated with the pose kernels
 * (pose.h) instead of one channel at a time.
 *
 * Per frame and binding, with the active slots of mixer_eval.c:
 *   sample   each active slot's clip (its animation bound to the skeleton once)
 *            into a pose, with the slot's cursors;
 *   blend    AMX_QUAT_BLEND_WEIGHTED_SUM: amx_pose_blend with layer weight =
 *            slot weight and per-bone weights = the bone's channel weights
 *            (pos, rotquat and scale agree, else the generic fallback); a lone
 *            normal slot is its sample unchanged (rest where its bone weight is
 *            0), as mixer.h says; AMX_MIXER_FILL_REST adds the rest pose with
 *            per-bone weight 1 - sum(b) where that is > 0;
 *            AMX_QUAT_BLEND_CHAINED_SLERP: the seed's chain through
 *            amx_value_blend per bone, in slot order (the generic formula);
 *   additive amx_pose_sample_additive + amx_pose_add per additive slot;
 *   write    the listed, enabled bone channels whose value changed, straight
 *            into the instance's pose (amx__mixer_bones_target), marked so
 *            the instance rebuilds their matrices: whole arrays against the
 *            pose when every bone lists every kind, else arrays against the
 *            last result (b->last) and bone by bone where the pose may hold
 *            another value (a transform written or gathered since).
 * Differences from the generic path are rounding only (the bound is in
 * mixer.h). Nothing here allocates but binding and preparing slots. */
#include <string.h>

#include "animix/compress.h"
#include "mixer/mixer_internal.h"
#include "pose/pose_internal.h"
#include "skeleton/skeleton_internal.h"
#include "value/animatable_internal.h"

enum { CLIP_UNTRIED = 0, CLIP_READY = 1, CLIP_FAILED = 2 };

#define NO_CHANNEL UINT32_MAX

/* One bone a frame writes: its listed, enabled kinds (1 << AMX__POSE_*), and
 * per kind the bit of the channel's value in its owner's first flag word
 * (cleared when written: the transform's older write is superseded). */
typedef struct amx__bone_write {
    uint32_t *owner_word;  /* the bone transform's flags (NULL: no owner) */
    uint32_t bone;
    uint32_t kinds;
    uint32_t owner_mask[3];
    const amx_value *value[3]; /* per kind the channel's value (the transform's) */
} amx__bone_write;

struct amx__mixer_bones {
    amx__mixer_bones *next;
    const void *owner;                 /* the registering instance */
    const amx_skeleton *skeleton;      /* borrowed */
    amx__mixer_bones_target target;    /* borrowed */
    uint32_t bone_count, animation_count;
    char *prefix;                      /* copy, NULL when none */
    size_t prefix_size;
    uint32_t *channel;                 /* [3 * bone_count] channel id per bone and kind, NO_CHANNEL */
    uint32_t *eval;                    /* [3 * bone_count] listed, enabled bone channels */
    amx__bone_write *writes;           /* [3 * bone_count] the same per bone, what a frame writes (a bone
                                          whose channels are not adjacent in id order takes several) */
    uint32_t eval_count, write_count;
    uint32_t full_kinds;               /* kinds listed on every bone: written as whole arrays */
    bool uniform_masks;                /* every write has an owner, all with the same owner_mask */
    uint32_t superseded[8];            /* uniform_masks: owner bits cleared per set of changed kinds */
    bool complete;                     /* uniform_masks, one write per bone with every kind */
    uint32_t listed_kinds;             /* kinds of any write */
    amx_pose_clip **clips;             /* [animation_count] */
    uint8_t *clip_state;               /* [animation_count] CLIP_* */
    amx_pose *slot_pose[AMX_MIXER_SLOT_COUNT];
    amx_pose *out, *rest;
    amx_pose *last;                    /* the blend result written last (write_listed) */
    bool last_valid;                   /* the target holds last's values of the listed kinds */
    amx_track_cursor *cursors[AMX_MIXER_SLOT_COUNT];
    amx_compressed_context *contexts[AMX_MIXER_SLOT_COUNT]; /* a compressed clip's, per slot */
    const amx_compressed_clip *context_clip[AMX_MIXER_SLOT_COUNT]; /* the clip contexts[s] belongs to */
    uint32_t cursor_capacity[AMX_MIXER_SLOT_COUNT];
    int32_t cursor_animation[AMX_MIXER_SLOT_COUNT]; /* animation the cursors follow, -1 none */
    float *bone_weights;               /* [(AMX_MIXER_SLOT_COUNT + 1) * bone_count]: per slot, then fill */
    uint32_t weights_seen[AMX_MIXER_SLOT_COUNT];    /* slot_weights_version resolved */
    bool ones[AMX_MIXER_SLOT_COUNT];   /* every bone weight of the slot is 1 */
    bool uniform[AMX_MIXER_SLOT_COUNT]; /* pos, rotquat, scale weights agree on every bone */
};

/* The transform value of each pose kind (AMX__POSE_POS, _ROT, _SCALE). */
static const amx_transform_value kind_value[3] = {AMX_TRANSFORM_POS, AMX_TRANSFORM_ROTQUAT, AMX_TRANSFORM_SCALE};

/* Bone i's value of kind k in pose p (AMX__POSE_POS, _ROT, _SCALE) as floats, *n of them. */
static float *bone_kind(const amx_pose *p, uint32_t k, uint32_t i, uint32_t *n)
{
    *n = k == AMX__POSE_ROT ? 4u : 3u;
    return k == AMX__POSE_POS ? &p->translations[i].x : k == AMX__POSE_ROT ? &p->rotations[i].x : &p->scales[i].x;
}

/* The floats of a bone channel's value (vec3 or quat, as its kind). */
static const float *value_floats(const amx_value *v, uint32_t k) { return k == AMX__POSE_ROT ? &v->as.q.x : &v->as.v3.x; }

static float *slot_weights(const amx__mixer_bones *b, uint32_t slot)
{
    return b->bone_weights + (size_t)slot * b->bone_count;
}

/* ---- binding ---- */

static void free_binding(const amx_allocator *a, amx__mixer_bones *b)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        amx_pose_free(b->slot_pose[s]);
        amx__free(a, b->cursors[s], (size_t)b->cursor_capacity[s] * sizeof(amx_track_cursor));
        amx_compressed_context_free(b->contexts[s]);
    }
    amx_pose_free(b->out);
    amx_pose_free(b->last);
    amx_pose_free(b->rest);
    if (b->clips)
        for (uint32_t i = 0; i < b->animation_count; i++)
            amx_pose_clip_free(b->clips[i]);
    size_t n = b->bone_count;
    amx__free(a, b->clips, b->animation_count * sizeof *b->clips);
    amx__free(a, b->clip_state, b->animation_count);
    amx__free(a, b->channel, 3u * n * sizeof(uint32_t));
    amx__free(a, b->eval, 3u * n * sizeof(uint32_t));
    amx__free(a, b->writes, 3u * n * sizeof(amx__bone_write));
    amx__free(a, b->bone_weights, (AMX_MIXER_SLOT_COUNT + 1u) * n * sizeof(float));
    amx__free(a, b->prefix, b->prefix_size);
    amx__free(a, b, sizeof *b);
}

/* Clears the BONE marks of the channels that point at b. */
static void release_channels(amx_mixer *mixer, const amx__mixer_bones *b)
{
    for (uint32_t c = 0; c < mixer->channel_count; c++) {
        amx__mixer_channel *ch = &mixer->channels[c];
        if (ch->bones == b) {
            ch->flags &= ~(uint32_t)AMX__CHANNEL_BONE;
            ch->bones = NULL;
        }
    }
}

static void unlink_owner(amx_mixer *mixer, const void *owner)
{
    for (amx__mixer_bones **link = &mixer->bones; *link; link = &(*link)->next) {
        amx__mixer_bones *b = *link;
        if (b->owner == owner) {
            *link = b->next;
            release_channels(mixer, b);
            free_binding(&mixer->allocator, b);
            return;
        }
    }
}

void amx__mixer_unbind_all(amx_mixer *mixer)
{
    while (mixer->bones) {
        amx__mixer_bones *b = mixer->bones;
        mixer->bones = b->next;
        release_channels(mixer, b);
        free_binding(&mixer->allocator, b);
    }
}

static bool allocate_binding(const amx_allocator *a, amx__mixer_bones *b, const char *prefix)
{
    size_t n = b->bone_count, bytes;
    if (!amx__size_mad(n, 3u * sizeof(uint32_t), 0, &bytes))
        return false;
    b->channel = (uint32_t *)amx__alloc(a, bytes, _Alignof(uint32_t));
    b->eval = (uint32_t *)amx__alloc(a, bytes, _Alignof(uint32_t));
    b->writes = (amx__bone_write *)amx__alloc(a, 3u * n * sizeof(amx__bone_write), _Alignof(amx__bone_write));
    b->bone_weights = (float *)amx__calloc(a, (AMX_MIXER_SLOT_COUNT + 1u) * n * sizeof(float), 16);
    b->clips = (amx_pose_clip **)amx__calloc(a, b->animation_count * sizeof *b->clips, _Alignof(amx_pose_clip *));
    b->clip_state = (uint8_t *)amx__calloc(a, b->animation_count, 1);
    if (prefix && *prefix)
        b->prefix = amx__strdup(a, prefix, &b->prefix_size);
    bool ok = b->channel && b->eval && b->writes && b->bone_weights && (b->animation_count == 0 || (b->clips && b->clip_state)) &&
              (!prefix || !*prefix || b->prefix);
    ok = ok && amx_pose_create(b->bone_count, b->skeleton, a, &b->out) == AMX_OK &&
         amx_pose_create(b->bone_count, b->skeleton, a, &b->rest) == AMX_OK &&
         amx_pose_create(b->bone_count, b->skeleton, a, &b->last) == AMX_OK;
    for (uint32_t s = 0; ok && s < AMX_MIXER_SLOT_COUNT; s++)
        ok = amx_pose_create(b->bone_count, b->skeleton, a, &b->slot_pose[s]) == AMX_OK;
    return ok;
}

/* Marks the bone channels of ids (pos, rotquat, scale of each bone) as b's. */
static void claim_channels(amx_mixer *mixer, amx__mixer_bones *b, const int32_t *ids)
{
    for (uint32_t i = 0; i < b->bone_count; i++) {
        for (uint32_t k = 0; k < 3; k++) {
            int32_t id = ids[(size_t)i * AMX_TRANSFORM_VALUE_COUNT + (size_t)kind_value[k]];
            b->channel[3u * i + k] = NO_CHANNEL;
            if (id < 0 || (uint32_t)id >= mixer->channel_count ||
                !(mixer->channels[id].flags & AMX__CHANNEL_PRESENT))
                continue;
            amx__mixer_channel *ch = &mixer->channels[id];
            ch->flags |= AMX__CHANNEL_BONE;
            ch->bones = b;
            ch->bone = i;
            ch->kind = k;
            b->channel[3u * i + k] = (uint32_t)id;
        }
    }
}

amx_result amx__mixer_bind_bones(amx_mixer *mixer, const void *owner, const amx_skeleton *skeleton,
                                 const char *prefix, const int32_t *ids, const amx__mixer_bones_target *target)
{
    unlink_owner(mixer, owner);
    mixer->to_eval_dirty = true;
    if (!mixer->set)
        return AMX_OK;
    amx__mixer_bones *b = (amx__mixer_bones *)amx__calloc(&mixer->allocator, sizeof *b, _Alignof(amx__mixer_bones));
    if (!b)
        return AMX_ERR_OUT_OF_MEMORY;
    b->owner = owner;
    b->skeleton = skeleton;
    b->target = *target;
    b->bone_count = skeleton->bone_count;
    b->animation_count = amx_animation_set_animation_count(mixer->set);
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        b->cursor_animation[s] = -1;
        b->weights_seen[s] = ~mixer->slot_weights_version[s];
    }
    if (!allocate_binding(&mixer->allocator, b, prefix)) {
        free_binding(&mixer->allocator, b);
        return AMX_ERR_OUT_OF_MEMORY;
    }
    claim_channels(mixer, b, ids);
    b->next = mixer->bones;
    mixer->bones = b;
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        if (mixer->slot_animation[s] < 0)
            continue;
        amx_result r = amx__mixer_bones_prepare_slot(mixer, s, (uint32_t)mixer->slot_animation[s]);
        if (r != AMX_OK) /* the binding stays: that slot's clip is missing, the generic path plays it */
            return r;
    }
    return AMX_OK;
}

/* ---- clips and cursors, made when a slot's animation is set ---- */

/* b's clip of `animation`, made on first use; a clip that cannot be made for
 * another reason than memory (a bone track of the wrong type) is FAILED: the
 * generic path plays that animation. */
static amx_result ensure_clip(const amx_mixer *mixer, amx__mixer_bones *b, uint32_t animation)
{
    if (animation >= b->animation_count || b->clip_state[animation] != CLIP_UNTRIED)
        return AMX_OK;
    amx_pose_clip_options options;
    memset(&options, 0, sizeof options);
    options.prefix = b->prefix;
    const amx_animation *anim = amx_animation_set_animation(mixer->set, animation);
    amx_result r = amx_pose_clip_create_with_options(b->skeleton, anim, &options, &mixer->allocator,
                                                     &b->clips[animation], NULL);
    if (r == AMX_ERR_OUT_OF_MEMORY)
        return r;
    b->clip_state[animation] = r == AMX_OK ? CLIP_READY : CLIP_FAILED;
    return AMX_OK;
}

/* Slot s's cursor array holds at least `count` cursors. */
static amx_result ensure_cursors(const amx_allocator *a, amx__mixer_bones *b, uint32_t s, uint32_t count)
{
    if (count <= b->cursor_capacity[s])
        return AMX_OK;
    amx_track_cursor *c = (amx_track_cursor *)amx__calloc(a, (size_t)count * sizeof *c, _Alignof(amx_track_cursor));
    if (!c)
        return AMX_ERR_OUT_OF_MEMORY;
    amx__free(a, b->cursors[s], (size_t)b->cursor_capacity[s] * sizeof *c);
    b->cursors[s] = c;
    b->cursor_capacity[s] = count;
    b->cursor_animation[s] = -1;
    return AMX_OK;
}

/* The compressed clip b plays for animation (NULL: its tracks). */
static const amx_compressed_clip *compressed_of(const amx_mixer *mixer, const amx__mixer_bones *b,
                                                uint32_t animation)
{
    const amx_compressed_clip *c = mixer->compressed && animation < b->animation_count ? mixer->compressed[animation]
                                                                                      : NULL;
    return c && amx_compressed_clip_bone_count(c) == b->bone_count ? c : NULL;
}

/* Slot s's sampling context belongs to clip (made when the slot first plays it). */
static amx_result ensure_context(const amx_allocator *a, amx__mixer_bones *b, uint32_t s, const amx_compressed_clip *clip)
{
    if (!clip || b->context_clip[s] == clip)
        return AMX_OK;
    amx_compressed_context *ctx = NULL;
    amx_result r = amx_compressed_context_create(clip, a, &ctx);
    if (r != AMX_OK)
        return r;
    amx_compressed_context_free(b->contexts[s]);
    b->contexts[s] = ctx;
    b->context_clip[s] = clip;
    return AMX_OK;
}

amx_result amx__mixer_bones_prepare_slot(amx_mixer *mixer, uint32_t slot, uint32_t animation)
{
    for (amx__mixer_bones *b = mixer->bones; b; b = b->next) {
        amx_result r = ensure_clip(mixer, b, animation);
        if (r == AMX_OK && b->clip_state[animation] == CLIP_READY)
            r = ensure_cursors(&mixer->allocator, b, slot, amx_pose_clip_cursor_count(b->clips[animation]));
        if (r == AMX_OK)
            r = ensure_context(&mixer->allocator, b, slot, compressed_of(mixer, b, animation));
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

void amx__mixer_forget_compressed(amx_mixer *mixer)
{
    if (mixer->compressed)
        amx__free(&mixer->allocator, mixer->compressed,
                  amx_animation_set_animation_count(mixer->set) * sizeof *mixer->compressed);
    mixer->compressed = NULL;
}

amx_result amx_mixer_set_compressed_clip(amx_mixer *mixer, uint32_t animation, const amx_compressed_clip *clip)
{
    if (!mixer)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!mixer->set)
        return AMX_ERR_NO_ANIMATION_SET;
    uint32_t count = amx_animation_set_animation_count(mixer->set);
    if (animation >= count)
        return AMX_ERR_INDEX_RANGE;
    if (!mixer->compressed && !clip)
        return AMX_OK;
    if (!mixer->compressed) {
        mixer->compressed = (const amx_compressed_clip **)amx__calloc(&mixer->allocator, count * sizeof *mixer->compressed,
                                                                      _Alignof(amx_compressed_clip *));
        if (!mixer->compressed)
            return AMX_ERR_OUT_OF_MEMORY;
    }
    /* The contexts of the slots playing it now, before the change is visible. */
    for (amx__mixer_bones *b = mixer->bones; b; b = b->next)
        for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
            const amx_compressed_clip *c = clip && amx_compressed_clip_bone_count(clip) == b->bone_count ? clip : NULL;
            amx_result r = mixer->slot_animation[s] == (int32_t)animation
                               ? ensure_context(&mixer->allocator, b, s, c)
                               : AMX_OK;
            if (r != AMX_OK)
                return r;
        }
    mixer->compressed[animation] = clip;
    return AMX_OK;
}

/* ---- lists ---- */

/* Adds channel ch to b's per-bone write list: to the last entry when it is
 * the same bone's (its channels are adjacent in id order in practice), else
 * a new entry (so at most one entry per channel: 3 * bone_count). Values of a
 * bone's transform are bits of its first flag word (5 values < 31 bits). */
static void add_write(amx__mixer_bones *b, const amx__mixer_channel *ch)
{
    amx__bone_write *w = b->write_count > 0 ? &b->writes[b->write_count - 1] : NULL;
    if (!w || w->bone != ch->bone || (w->kinds & (1u << ch->kind))) {
        w = &b->writes[b->write_count++];
        memset(w, 0, sizeof *w);
        w->bone = ch->bone;
        w->owner_word = ch->owner ? ch->owner->flags : NULL;
    }
    w->kinds |= 1u << ch->kind;
    w->owner_mask[ch->kind] = 1u << amx__value_bit(ch->value_index);
    w->value[ch->kind] = ch->value;
}

/* b->uniform_masks (every write has an owner and each kind's value bit at
 * the same place in it, as every bone transform has) with its table, and
 * b->complete (besides, the write list is every bone once with every kind:
 * a frame then marks all bones at once, write_all_bones). */
static void find_uniform(amx__mixer_bones *b)
{
    uint32_t mask[3] = {0, 0, 0};
    bool uniform = b->write_count > 0, complete = b->full_kinds == 7u && b->write_count == b->bone_count;
    for (uint32_t e = 0; uniform && e < b->write_count; e++) {
        const amx__bone_write *w = &b->writes[e];
        uniform = w->owner_word != NULL;
        for (uint32_t k = 0; k < 3; k++) {
            if (!(w->kinds & (1u << k)))
                continue;
            mask[k] = mask[k] ? mask[k] : w->owner_mask[k];
            uniform = uniform && w->owner_mask[k] == mask[k];
        }
        complete = complete && w->kinds == 7u;
    }
    b->uniform_masks = uniform;
    b->complete = uniform && complete;
    for (uint32_t kinds = 0; uniform && kinds < 8; kinds++) {
        uint32_t bits = 0;
        for (uint32_t k = 0; k < 3; k++)
            bits |= kinds & (1u << k) ? mask[k] : 0u;
        b->superseded[kinds] = bits;
    }
}

void amx__mixer_bones_refresh(amx_mixer *mixer)
{
    const uint32_t enabled = AMX__CHANNEL_ENABLED | AMX__CHANNEL_LOD | AMX__CHANNEL_BONE;
    for (amx__mixer_bones *b = mixer->bones; b; b = b->next) {
        uint32_t n = 0;
        b->write_count = 0;
        for (uint32_t list = 0; list < AMX__LIST_COUNT; list++)
            for (uint32_t i = 0; i < mixer->used_count[list]; i++) {
                const amx__mixer_channel *ch = &mixer->channels[mixer->used[list][i]];
                if ((ch->flags & enabled) != enabled || ch->bones != b)
                    continue;
                add_write(b, ch);
                b->eval[n++] = mixer->used[list][i];
            }
        b->eval_count = n;
        uint32_t per_kind[3] = {0, 0, 0};
        for (uint32_t e = 0; e < b->write_count; e++)
            for (uint32_t k = 0; k < 3; k++)
                per_kind[k] += (b->writes[e].kinds >> k) & 1u;
        b->full_kinds = b->listed_kinds = 0;
        for (uint32_t k = 0; k < 3; k++) {
            b->full_kinds |= per_kind[k] == b->bone_count ? 1u << k : 0u;
            b->listed_kinds |= per_kind[k] > 0 ? 1u << k : 0u;
        }
        find_uniform(b);
        b->last_valid = false;
    }
}

/* ---- per-bone weights ---- */

/* Slot s's bone weights from its channel weights: a bone's weight is that of
 * its pos / rotquat / scale channels (1 for a bone without any). */
static void resolve_weights(const amx_mixer *mixer, amx__mixer_bones *b, uint32_t s)
{
    float *w = slot_weights(b, s);
    bool ones = true, uniform = true;
    for (uint32_t i = 0; i < b->bone_count; i++) {
        float bone_w = 1.0f;
        bool have = false;
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t id = b->channel[3u * i + k];
            if (id == NO_CHANNEL || mixer->channels[id].bones != b)
                continue;
            float cw = mixer->channels[id].weights[s];
            uniform = uniform && (!have || cw == bone_w);
            bone_w = have ? bone_w : cw;
            have = true;
        }
        w[i] = bone_w;
        ones = ones && bone_w == 1.0f;
    }
    b->ones[s] = ones;
    b->uniform[s] = uniform;
    b->weights_seen[s] = mixer->slot_weights_version[s];
}

/* True when every active slot has a clip and uniform bone weights; resets the
 * cursors of slots whose animation changed. */
static bool slots_ready(const amx_mixer *mixer, amx__mixer_bones *b, const amx__slot_list *list)
{
    for (uint32_t i = 0; i < list->count; i++) {
        uint32_t s = list->slot[i];
        int32_t anim = mixer->slot_animation[s];
        if ((uint32_t)anim >= b->animation_count || b->clip_state[anim] != CLIP_READY)
            return false;
        if (b->weights_seen[s] != mixer->slot_weights_version[s])
            resolve_weights(mixer, b, s);
        if (!b->uniform[s])
            return false;
        /* A clip made while the slot's cursors could not be (out of memory
         * in amx__mixer_bind_bones): the generic path plays the slot. */
        if (b->cursor_capacity[s] < amx_pose_clip_cursor_count(b->clips[anim]))
            return false;
        if (b->cursor_animation[s] != anim) {
            if (b->cursor_capacity[s] > 0) /* none for a clip without cursors (memset of NULL) */
                memset(b->cursors[s], 0, (size_t)b->cursor_capacity[s] * sizeof(amx_track_cursor));
            b->cursor_animation[s] = anim;
        }
    }
    return true;
}

static const float *layer_bone_weights(const amx__mixer_bones *b, uint32_t s)
{
    return b->ones[s] ? NULL : slot_weights(b, s);
}

/* ---- blends ---- */

static void copy_pose(const amx_pose *src, amx_pose *dst)
{
    size_t n = src->bone_count;
    memcpy(dst->translations, src->translations, n * sizeof *dst->translations);
    memcpy(dst->rotations, src->rotations, n * sizeof *dst->rotations);
    memcpy(dst->scales, src->scales, n * sizeof *dst->scales);
}

/* A lone normal slot with bone weights: its sample where the weight is > 0, rest elsewhere. */
static void select_lone(const amx__mixer_bones *b, uint32_t s, amx_pose *out)
{
    const float *w = slot_weights(b, s);
    const amx_pose *src = b->slot_pose[s];
    for (uint32_t i = 0; i < b->bone_count; i++) {
        const amx_pose *from = w[i] > 0.0f ? src : b->rest;
        out->translations[i] = from->translations[i];
        out->rotations[i] = from->rotations[i];
        out->scales[i] = from->scales[i];
    }
}

/* Per-bone weight of the rest pose under AMX_MIXER_FILL_REST: 1 - sum(b) where > 0. */
static const float *fill_weights(const amx__mixer_bones *b, const amx__slot_list *list)
{
    float *fill = slot_weights(b, AMX_MIXER_SLOT_COUNT);
    for (uint32_t i = 0; i < b->bone_count; i++) {
        double sum = 0.0;
        for (uint32_t k = 0; k < list->count; k++) {
            uint32_t s = list->slot[k];
            sum += (b->ones[s] ? 1.0 : (double)slot_weights(b, s)[i]) * list->weight[k];
        }
        fill[i] = sum < 1.0 ? (float)(1.0 - sum) : 0.0f;
    }
    return fill;
}

/* mixer.h's "a lone contributor gives its value unchanged" per bone: where
 * per-bone weights leave one slot with b > 0, that slot's sample (the blend's
 * sum(b v) / b and normalisation would round it). Only with per-bone weights. */
static void copy_lone_bones(const amx__mixer_bones *b, const amx__slot_list *list, amx_pose *out)
{
    bool any_weights = false;
    for (uint32_t k = 0; k < list->count; k++)
        any_weights = any_weights || !b->ones[list->slot[k]];
    if (!any_weights)
        return;
    for (uint32_t i = 0; i < b->bone_count; i++) {
        uint32_t contributors = 0, lone = 0;
        for (uint32_t k = 0; k < list->count && contributors < 2; k++) {
            uint32_t s = list->slot[k];
            float bw = b->ones[s] ? (float)list->weight[k] : (float)list->weight[k] * slot_weights(b, s)[i];
            if (bw > 0.0f)
                contributors++, lone = s;
        }
        if (contributors != 1)
            continue;
        out->translations[i] = b->slot_pose[lone]->translations[i];
        out->rotations[i] = b->slot_pose[lone]->rotations[i];
        out->scales[i] = b->slot_pose[lone]->scales[i];
    }
}

/* AMX_QUAT_BLEND_WEIGHTED_SUM; returns the blended pose (a slot pose, out or rest). */
static const amx_pose *blend_sum(const amx__mixer_bones *b, const amx__slot_list *list, bool fill_rest)
{
    if (list->count == 0)
        return b->rest;
    if (list->count == 1 && !fill_rest) {
        uint32_t s = list->slot[0];
        if (b->ones[s])
            return b->slot_pose[s];
        select_lone(b, s, b->out);
        return b->out;
    }
    amx_pose_layer layers[AMX_MIXER_SLOT_COUNT + 1];
    uint32_t n = 0;
    for (uint32_t k = 0; k < list->count; k++) {
        uint32_t s = list->slot[k];
        layers[n].pose = b->slot_pose[s];
        layers[n].weight = (float)list->weight[k];
        layers[n].bone_weights = layer_bone_weights(b, s);
        n++;
    }
    if (fill_rest) {
        layers[n].pose = b->rest;
        layers[n].weight = 1.0f;
        layers[n].bone_weights = fill_weights(b, list);
        n++;
    }
    amx_pose_blend(layers, n, b->rest, b->out);
    if (!fill_rest)
        copy_lone_bones(b, list, b->out);
    return b->out;
}

/* Bone i's value of kind k in p as an amx_value. */
static amx_value kind_value_of(const amx_pose *p, uint32_t k, uint32_t i)
{
    return k == AMX__POSE_ROT ? amx_value_quat(p->rotations[i])
                              : amx_value_vec3(k == AMX__POSE_POS ? p->translations[i] : p->scales[i]);
}

/* One bone value through the seed's chain (mixer_eval.c's blend_chain, the
 * same amx_value_blend calls and weights). */
static void chain_value(const amx__mixer_bones *b, const amx__slot_list *list, bool fill_rest, uint32_t i,
                        uint32_t kind, amx_value *acc)
{
    amx_value v;
    double sum = 0.0;
    for (uint32_t k = 0; k < list->count; k++) {
        uint32_t s = list->slot[k];
        double bw = (b->ones[s] ? 1.0 : (double)slot_weights(b, s)[i]) * list->weight[k];
        if (bw == 0.0)
            continue;
        v = kind_value_of(b->slot_pose[s], kind, i);
        if (sum == 0.0)
            *acc = v;
        else
            (void)amx_value_blend(acc, &v, (float)(sum / (sum + bw)));
        sum += bw;
    }
    amx_value rest = kind_value_of(b->rest, kind, i);
    if (sum == 0.0)
        *acc = rest;
    else if (fill_rest && sum < 1.0)
        (void)amx_value_blend(acc, &rest, (float)sum);
}

/* AMX_QUAT_BLEND_CHAINED_SLERP, every bone, into out. */
static const amx_pose *blend_chained(const amx__mixer_bones *b, const amx__slot_list *list, bool fill_rest)
{
    amx_pose *out = b->out;
    for (uint32_t i = 0; i < b->bone_count; i++) {
        amx_value v;
        chain_value(b, list, fill_rest, i, AMX__POSE_POS, &v);
        out->translations[i] = v.as.v3;
        chain_value(b, list, fill_rest, i, AMX__POSE_ROT, &v);
        out->rotations[i] = v.as.q;
        chain_value(b, list, fill_rest, i, AMX__POSE_SCALE, &v);
        out->scales[i] = v.as.v3;
    }
    return out;
}

/* ---- one frame ---- */

static void sample_slots(const amx_mixer *mixer, amx__mixer_bones *b, const amx__slot_list *list, bool additive)
{
    for (uint32_t k = 0; k < list->count; k++) {
        uint32_t s = list->slot[k], anim = (uint32_t)mixer->slot_animation[s];
        const amx_pose_clip *clip = b->clips[anim];
        const amx_compressed_clip *compressed = additive ? NULL : compressed_of(mixer, b, anim);
        if (compressed && b->context_clip[s] == compressed)
            amx_compressed_clip_sample(compressed, list->time[k], b->contexts[s], b->slot_pose[s]);
        else if (additive)
            amx_pose_sample_additive(clip, list->time[k], b->cursors[s], b->slot_pose[s]);
        else
            amx_pose_sample(clip, list->time[k], b->cursors[s], b->slot_pose[s]);
    }
}

/* Copies a bone's value of one kind from src over dst when their bits
 * differ: the kind's bit (1 << AMX__POSE_*) when they did, else 0. */
static inline uint32_t copy_vec3_if_changed(amx_vec3 *dst, const amx_vec3 *src, uint32_t bit)
{
    if (memcmp(dst, src, sizeof *dst) == 0)
        return 0u;
    *dst = *src;
    return bit;
}

static inline uint32_t copy_quat_if_changed(amx_quat *dst, const amx_quat *src, uint32_t bit)
{
    if (memcmp(dst, src, sizeof *dst) == 0)
        return 0u;
    *dst = *src;
    return bit;
}

/* The kinds of `todo` whose value of bone i in src differs from dst's, copied. */
static uint32_t write_bone_kinds(amx_pose *dst, const amx_pose *src, uint32_t i, uint32_t todo)
{
    uint32_t changed = 0;
    if (todo & (1u << AMX__POSE_POS))
        changed |= copy_vec3_if_changed(&dst->translations[i], &src->translations[i], 1u << AMX__POSE_POS);
    if (todo & (1u << AMX__POSE_ROT))
        changed |= copy_quat_if_changed(&dst->rotations[i], &src->rotations[i], 1u << AMX__POSE_ROT);
    if (todo & (1u << AMX__POSE_SCALE))
        changed |= copy_vec3_if_changed(&dst->scales[i], &src->scales[i], 1u << AMX__POSE_SCALE);
    return changed;
}

/* The owner bits of write w's values of the kinds in `changed`. */
static uint32_t superseded_bits(const amx__mixer_bones *b, const amx__bone_write *w, uint32_t changed)
{
    if (b->uniform_masks)
        return b->superseded[changed];
    uint32_t bits = 0;
    for (uint32_t k = 0; k < 3; k++)
        bits |= changed & (1u << k) ? w->owner_mask[k] : 0u;
    return bits;
}

/* The float array of kind k of a pose, and its length in floats. */
static float *kind_array(const amx_pose *p, uint32_t k, size_t *floats)
{
    uint32_t per_bone;
    float *first = bone_kind(p, k, 0, &per_bone);
    *floats = (size_t)p->bone_count * per_bone;
    return first;
}

/* Kinds listed on every bone, as whole arrays: the kinds whose array changed. */
static uint32_t write_full_kinds(const amx__mixer_bones *b, const amx_pose *pose)
{
    uint32_t changed = 0;
    for (uint32_t k = 0; k < 3; k++) {
        if (!(b->full_kinds & (1u << k)))
            continue;
        size_t n;
        float *dst = kind_array(b->target.pose, k, &n);
        const float *src = kind_array(pose, k, &n);
        if (memcmp(dst, src, n * sizeof(float)) != 0) {
            memcpy(dst, src, n * sizeof(float));
            changed |= 1u << k;
        }
    }
    return changed;
}

/* Of the kinds in `kinds` (whose pose value already is this frame's), those
 * the transform wrote since the pose was gathered (its value bit set: a user
 * setter, the generic path, a channel reset to rest) with a value other than
 * the pose's: the pose is stale for the instance, which would gather the
 * transform's older value over it, so they count as changed (the later write,
 * this frame's, wins). A bit set with an equal value (amx_skeleton_instance_bone
 * synced the transform) is not a change. Called only for bones whose child
 * bit is set on the instance (a transform write since its last compute), so
 * a frame after a compute with no other writer reads no transform. */
static uint32_t stale_kinds(const amx__bone_write *w, const amx_pose *pose, uint32_t kinds)
{
    uint32_t stale = 0, word = *w->owner_word, i = w->bone;
    for (uint32_t k = 0; k < 3; k++) {
        if (!(kinds & (1u << k)) || !(word & w->owner_mask[k]))
            continue;
        uint32_t n;
        const float *current = bone_kind(pose, k, i, &n);
        stale |= memcmp(value_floats(w->value[k], k), current, n * sizeof(float)) == 0 ? 0u : 1u << k;
    }
    return stale;
}

/* A complete binding (find_uniform) with no transform written since the
 * instance's last compute: the kinds whose array changed mark every bone at
 * once (all_changed instead of changed[] bone by bone). */
static void write_all_bones(const amx__mixer_bones *b, const amx_pose *pose)
{
    const amx__mixer_bones_target *t = &b->target;
    uint32_t changed = write_full_kinds(b, pose);
    if (!changed)
        return;
    uint32_t superseded = b->superseded[changed];
    for (uint32_t e = 0; e < b->write_count; e++) {
        const amx__bone_write *w = &b->writes[e];
        t->newer[w->bone] = (uint8_t)(t->newer[w->bone] | changed);
        *w->owner_word &= ~superseded;
    }
    *t->all_changed = true;
    *t->pose_changed = true;
}

/* The kinds of `kinds` whose array in pose differs from b->last's (all of
 * them when last is not valid), copied into last. */
static uint32_t changed_since_last(amx__mixer_bones *b, const amx_pose *pose, uint32_t kinds)
{
    uint32_t changed = 0;
    for (uint32_t k = 0; k < 3; k++) {
        if (!(kinds & (1u << k)))
            continue;
        size_t n;
        float *dst = kind_array(b->last, k, &n);
        const float *src = kind_array(pose, k, &n);
        if (!b->last_valid || memcmp(dst, src, n * sizeof(float)) != 0) {
            memcpy(dst, src, n * sizeof(float));
            changed |= 1u << k;
        }
    }
    b->last_valid = true;
    return changed;
}

/* Bone i's values of `kinds` from src into dst. */
static void copy_bone_kinds(amx_pose *dst, const amx_pose *src, uint32_t i, uint32_t kinds)
{
    if (kinds & (1u << AMX__POSE_POS))
        dst->translations[i] = src->translations[i];
    if (kinds & (1u << AMX__POSE_ROT))
        dst->rotations[i] = src->rotations[i];
    if (kinds & (1u << AMX__POSE_SCALE))
        dst->scales[i] = src->scales[i];
}

/* Forgets the instance's gathered marks: the target holds this frame's
 * result for every listed kind. */
static void clear_gathered(const amx__mixer_bones_target *t, uint32_t bone_count)
{
    if (!*t->any_gathered)
        return;
    memset(t->gathered, 0, bone_count);
    *t->any_gathered = false;
}

/* A binding with uniform masks whose target holds the previous result
 * (b->last), except on the bones the instance gathered from their transforms
 * since: the kinds whose array changed since that result are written on
 * every bone that lists them, and every listed kind of a gathered bone. Each
 * such bone is marked; every bone at once when that is at least half of them
 * (the instance's whole-pose pass then runs anyway). */
static void write_listed(amx__mixer_bones *b, const amx_pose *pose)
{
    const amx__mixer_bones_target *t = &b->target;
    uint32_t changed = changed_since_last(b, pose, b->listed_kinds), marked = 0;
    bool foreign = *t->any_gathered;
    if (!changed && !foreign)
        return;
    for (uint32_t e = 0; e < b->write_count; e++) {
        const amx__bone_write *w = &b->writes[e];
        uint32_t i = w->bone, kinds = w->kinds & (foreign && t->gathered[i] ? 7u : changed);
        if (!kinds)
            continue;
        copy_bone_kinds(t->pose, pose, i, kinds);
        t->newer[i] = (uint8_t)(t->newer[i] | kinds);
        t->changed[i] = 1;
        *w->owner_word &= ~b->superseded[kinds];
        marked++;
    }
    clear_gathered(t, b->bone_count);
    if (!marked)
        return;
    *t->pose_changed = true;
    *t->all_changed = *t->all_changed || 2u * marked >= b->bone_count;
}

/* Writes the listed, enabled kinds of each bone that differ into the target
 * pose (amx__mixer_bones_target says what else is marked): kinds listed on
 * every bone as whole arrays (a bone then counts as changed when its kind's
 * array changed), the others bone by bone. */
static void write_channels(amx__mixer_bones *b, const amx_pose *pose)
{
    const amx__mixer_bones_target *t = &b->target;
    bool written = t->touched && amx_animatable_any_touched(t->touched);
    if (b->complete && !written) {
        write_all_bones(b, pose);
        return;
    }
    if (b->uniform_masks && !written && b->last_valid) {
        write_listed(b, pose);
        return;
    }
    amx_pose *dst = t->pose;
    uint32_t full_changed = write_full_kinds(b, pose), partial = 7u & ~b->full_kinds;
    bool any = false;
    for (uint32_t e = 0; e < b->write_count; e++) {
        const amx__bone_write *w = &b->writes[e];
        uint32_t i = w->bone, changed = w->kinds & full_changed, todo = w->kinds & partial;
        if (todo)
            changed |= write_bone_kinds(dst, pose, i, todo);
        if (written && w->owner_word && (w->kinds & ~changed) && amx__animatable_child_touched(t->touched, i))
            changed |= stale_kinds(w, dst, w->kinds & ~changed);
        if (!changed)
            continue;
        t->newer[i] = (uint8_t)(t->newer[i] | changed);
        t->changed[i] = 1;
        any = true;
        if (w->owner_word)
            *w->owner_word &= ~superseded_bits(b, w, changed);
    }
    if (any)
        *t->pose_changed = true;
    if (!b->complete) { /* the target now holds this result: write_listed compares with it */
        (void)changed_since_last(b, pose, b->listed_kinds);
        clear_gathered(t, b->bone_count);
    }
}

/* The fast frame of one binding; false (nothing done) when a slot needs the generic path. */
static bool eval_binding(amx_mixer *mixer, amx__mixer_bones *b, const amx__active_slots *act)
{
    if (!slots_ready(mixer, b, &act->normal) || !slots_ready(mixer, b, &act->additive))
        return false;
    bool fill_rest = (mixer->flags & AMX_MIXER_FILL_REST) != 0;
    sample_slots(mixer, b, &act->normal, false);
    const amx_pose *result = mixer->quat_blend == AMX_QUAT_BLEND_CHAINED_SLERP
                                 ? blend_chained(b, &act->normal, fill_rest)
                                 : blend_sum(b, &act->normal, fill_rest);
    if (act->additive.count > 0) {
        if (result != b->out)
            copy_pose(result, b->out);
        sample_slots(mixer, b, &act->additive, true);
        for (uint32_t k = 0; k < act->additive.count; k++) {
            uint32_t s = act->additive.slot[k];
            amx_pose_add(b->out, b->slot_pose[s], (float)act->additive.weight[k], layer_bone_weights(b, s));
        }
        result = b->out;
    }
    write_channels(b, result);
    return true;
}

void amx__mixer_bones_eval(amx_mixer *mixer, const amx__active_slots *act)
{
    bool fill_rest = (mixer->flags & AMX_MIXER_FILL_REST) != 0;
    for (amx__mixer_bones *b = mixer->bones; b; b = b->next) {
        if (b->eval_count == 0 || eval_binding(mixer, b, act))
            continue;
        for (uint32_t e = 0; e < b->eval_count; e++)
            amx__mixer_blend_channel(&mixer->channels[b->eval[e]], act, fill_rest);
    }
}
