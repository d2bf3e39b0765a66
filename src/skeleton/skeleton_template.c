/* Skeleton weight templates built from a hierarchy, and template algebra
 * (combine, invert). Every result is built with amx_weight_template_create
 * from a temporary (name, weight) list allocated through the user allocator. */
#include <string.h>

#include "skeleton/skeleton_internal.h"

/* A temporary list of count (channel name, weight) pairs plus string storage. */
typedef struct entry_list {
    amx_allocator alloc;
    void *block;
    size_t block_size;
    const char **names;
    float *weights;
    char *strings;
    uint32_t count;
} entry_list;

/* False on overflow or allocation failure; an empty list needs no memory. */
static bool entry_list_alloc(entry_list *l, const amx_allocator *alloc, size_t count, size_t string_bytes)
{
    size_t offset = 0, names_at, weights_at, strings_at, bytes;
    memset(l, 0, sizeof *l);
    l->alloc = *alloc;
    if (!amx__size_mad(count, sizeof(const char *), 0, &bytes) ||
        !amx__size_carve(&offset, bytes, _Alignof(const char *), &names_at) ||
        !amx__size_mad(count, sizeof(float), 0, &bytes) ||
        !amx__size_carve(&offset, bytes, _Alignof(float), &weights_at) ||
        !amx__size_carve(&offset, string_bytes, 1, &strings_at))
        return false;
    if (offset == 0)
        return true;
    unsigned char *block = (unsigned char *)amx__alloc(alloc, offset, _Alignof(max_align_t));
    if (!block)
        return false;
    l->block = block;
    l->block_size = offset;
    l->names = (const char **)(block + names_at);
    l->weights = (float *)(block + weights_at);
    l->strings = (char *)(block + strings_at);
    return true;
}

static void entry_list_free(entry_list *l) { amx__free(&l->alloc, l->block, l->block_size); }

static void entry_list_push(entry_list *l, const char *name, float weight)
{
    l->names[l->count] = name;
    l->weights[l->count] = weight;
    l->count++;
}

static amx_result entry_list_build(entry_list *l, const char *name, const amx_allocator *allocator,
                                   amx_weight_template **out, amx_error *err)
{
    amx_weight_template_desc d;
    d.name = name;
    d.channel_names = l->names;
    d.weights = l->weights;
    d.count = l->count;
    amx_result r = amx_weight_template_create(&d, allocator, out, err);
    entry_list_free(l);
    return r;
}

static amx_result resolve_allocator(const amx_allocator *allocator, amx_allocator *alloc, amx_error *err)
{
    if (!amx__allocator_resolve(allocator, alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: allocator needs both alloc and free");
    return AMX_OK;
}

/* ---- from a subtree ---- */

/* depth[i]: depth of bone i below root (0 = root itself), -1 outside root's
 * subtree. One pass: parents precede their children. */
static void subtree_depths(const amx_skeleton *s, uint32_t root, int64_t *depth)
{
    for (uint32_t i = 0; i < s->bone_count; i++) {
        int32_t p = s->bones[i].parent;
        depth[i] = i == root ? 0 : i < root || p < 0 || depth[p] < 0 ? -1 : depth[p] + 1;
    }
}

/* The formula of skeleton.h: inside at depth >= falloff, a linear ramp from
 * outside toward inside above it, outside away from the subtree. */
static float subtree_weight(int64_t depth, float inside, float outside, uint32_t falloff)
{
    if (depth < 0)
        return outside;
    if (depth >= (int64_t)falloff)
        return inside;
    return outside + (inside - outside) * (float)(depth + 1) / (float)((double)falloff + 1.0);
}

/* Bytes of the channel names "<prefix><bone>.<value>" of every bone, or 0 on overflow. */
static size_t channel_name_bytes(const amx_skeleton *s, size_t prefix_len)
{
    size_t suffixes = 0, total = 0;
    for (unsigned v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++)
        suffixes += strlen(amx_transform_value_name((amx_transform_value)v)) + 2; /* '.' and NUL */
    for (uint32_t i = 0; i < s->bone_count; i++) {
        size_t per_value = prefix_len + strlen(s->bones[i].name), bone_bytes;
        if (!amx__size_mad(per_value, AMX_TRANSFORM_VALUE_COUNT, suffixes, &bone_bytes) ||
            bone_bytes > SIZE_MAX - total)
            return 0;
        total += bone_bytes;
    }
    return total;
}

static const char *append_channel_name(entry_list *l, const char *prefix, const char *bone, const char *value)
{
    char *start = l->strings;
    size_t a = strlen(prefix), b = strlen(bone), c = strlen(value);
    memcpy(l->strings, prefix, a);
    memcpy(l->strings + a, bone, b);
    l->strings[a + b] = '.';
    memcpy(l->strings + a + b + 1, value, c + 1);
    l->strings += a + b + c + 2;
    return start;
}

static amx_result check_subtree_args(const amx_skeleton *skeleton, const char *root_bone, float inside,
                                     float outside, amx_weight_template **out, uint32_t *root, amx_error *err)
{
    if (!skeleton || !root_bone || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: NULL skeleton, root bone or out");
    if (!(inside >= 0.0f && inside <= 1.0f) || !(outside >= 0.0f && outside <= 1.0f))
        return amx__fail(err, AMX_ERR_INVALID_WEIGHT, "weight template: inside %g and outside %g must lie in [0, 1]",
                         (double)inside, (double)outside);
    if (amx_skeleton_find_bone(skeleton, root_bone, root) != AMX_OK)
        return amx__fail(err, AMX_ERR_NOT_FOUND, "weight template: no bone '%s'", root_bone);
    return AMX_OK;
}

amx_result amx_weight_template_from_subtree(const amx_skeleton *skeleton, const char *name, const char *prefix,
                                            const char *root_bone, float inside, float outside,
                                            uint32_t falloff, const amx_allocator *allocator,
                                            amx_weight_template **out, amx_error *err)
{
    amx_allocator alloc;
    uint32_t root = 0;
    amx_result r = resolve_allocator(allocator, &alloc, err);
    if (r == AMX_OK)
        r = check_subtree_args(skeleton, root_bone, inside, outside, out, &root, err);
    if (r != AMX_OK)
        return r;
    if (!prefix)
        prefix = "";
    size_t string_bytes = channel_name_bytes(skeleton, strlen(prefix));
    size_t count = (size_t)skeleton->bone_count * AMX_TRANSFORM_VALUE_COUNT;
    entry_list list;
    size_t depth_bytes = (size_t)skeleton->bone_count * sizeof(int64_t);
    int64_t *depth = string_bytes ? (int64_t *)amx__alloc(&alloc, depth_bytes, _Alignof(int64_t)) : NULL;
    if (!depth || !entry_list_alloc(&list, &alloc, count, string_bytes)) {
        amx__free(&alloc, depth, depth_bytes);
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "weight template '%s': out of memory", name ? name : "");
    }
    subtree_depths(skeleton, root, depth);
    for (uint32_t i = 0; i < skeleton->bone_count; i++) {
        float w = subtree_weight(depth[i], inside, outside, falloff);
        for (unsigned v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
            const char *value = amx_transform_value_name((amx_transform_value)v);
            entry_list_push(&list, append_channel_name(&list, prefix, skeleton->bones[i].name, value), w);
        }
    }
    amx__free(&alloc, depth, depth_bytes);
    return entry_list_build(&list, name, allocator, out, err);
}

/* ---- combine / invert ---- */

static float apply_op(amx_template_op op, float a, float b)
{
    switch (op) {
    case AMX_TEMPLATE_OP_MIN:
        return a < b ? a : b;
    case AMX_TEMPLATE_OP_MAX:
        return a > b ? a : b;
    case AMX_TEMPLATE_OP_MULTIPLY:
    case AMX_TEMPLATE_OP_COUNT:
        break;
    }
    return a * b;
}

amx_result amx_weight_template_combine(const amx_weight_template *a, const amx_weight_template *b,
                                       amx_template_op op, const char *name, const amx_allocator *allocator,
                                       amx_weight_template **out, amx_error *err)
{
    amx_allocator alloc;
    if (!a || !b || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: NULL template or out");
    if ((unsigned)op >= (unsigned)AMX_TEMPLATE_OP_COUNT)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: invalid operation %d", (int)op);
    amx_result r = resolve_allocator(allocator, &alloc, err);
    if (r != AMX_OK)
        return r;
    uint32_t na = amx_weight_template_count(a), nb = amx_weight_template_count(b);
    entry_list list;
    if (!entry_list_alloc(&list, &alloc, (size_t)na + nb, 0))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "weight template '%s': out of memory", name ? name : "");
    /* Both are sorted by channel name: merge, a missing side counting as 1. */
    uint32_t i = 0, j = 0;
    while (i < na || j < nb) {
        const char *ca = i < na ? amx_weight_template_channel(a, i) : NULL;
        const char *cb = j < nb ? amx_weight_template_channel(b, j) : NULL;
        int c = !ca ? 1 : !cb ? -1 : strcmp(ca, cb);
        float wa = c <= 0 ? amx_weight_template_weight(a, i) : 1.0f;
        float wb = c >= 0 ? amx_weight_template_weight(b, j) : 1.0f;
        entry_list_push(&list, c <= 0 ? ca : cb, apply_op(op, wa, wb));
        i += c <= 0;
        j += c >= 0;
    }
    return entry_list_build(&list, name, allocator, out, err);
}

amx_result amx_weight_template_invert(const amx_weight_template *tpl, const char *name,
                                      const amx_allocator *allocator, amx_weight_template **out, amx_error *err)
{
    amx_allocator alloc;
    if (!tpl || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: NULL template or out");
    amx_result r = resolve_allocator(allocator, &alloc, err);
    if (r != AMX_OK)
        return r;
    uint32_t n = amx_weight_template_count(tpl);
    entry_list list;
    if (!entry_list_alloc(&list, &alloc, n, 0))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "weight template '%s': out of memory", name ? name : "");
    for (uint32_t i = 0; i < n; i++)
        entry_list_push(&list, amx_weight_template_channel(tpl, i), 1.0f - amx_weight_template_weight(tpl, i));
    return entry_list_build(&list, name, allocator, out, err);
}

/* ---- per-bone weights for the pose path ---- */

/* The pose path's three channels of a bone. */
static const amx_transform_value pose_values[3] = {AMX_TRANSFORM_POS, AMX_TRANSFORM_ROTQUAT, AMX_TRANSFORM_SCALE};

/* Weight of `channel` in the sorted template (binary search): w, 1 - w when
 * invert, 1 when the template does not list it (the mixer's rule). */
static float channel_weight(const amx_weight_template *tpl, const char *channel, bool invert)
{
    uint32_t lo = 0, hi = amx_weight_template_count(tpl);
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        int c = strcmp(amx_weight_template_channel(tpl, mid), channel);
        if (c == 0) {
            float w = amx_weight_template_weight(tpl, mid);
            return invert ? 1.0f - w : w;
        }
        if (c < 0)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return 1.0f;
}

/* "<prefix><bone>.<value>" into buf[AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME + 1]; false when longer. */
static bool channel_name(char *buf, const char *prefix, const char *bone, const char *value)
{
    size_t a = strlen(prefix), b = strlen(bone), c = strlen(value);
    if (a > AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME || b > AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME - a ||
        c + 1u > AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME - a - b)
        return false;
    memcpy(buf, prefix, a);
    memcpy(buf + a, bone, b);
    buf[a + b] = '.';
    memcpy(buf + a + b + 1, value, c + 1);
    return true;
}

/* Bone i's weight; AMX_ERR_LIMIT or AMX_ERR_UNSUPPORTED (channels disagree). */
static amx_result bone_weight(const amx_weight_template *tpl, bool invert, const amx_skeleton *s, const char *prefix,
                              uint32_t i, float *out, amx_error *err)
{
    char name[AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME + 1];
    float w[3];
    for (unsigned v = 0; v < 3; v++) {
        if (!channel_name(name, prefix, s->bones[i].name, amx_transform_value_name(pose_values[v])))
            return amx__fail(err, AMX_ERR_LIMIT, "weight template '%s': channel name of bone '%s' longer than %u bytes",
                             amx_weight_template_name(tpl), s->bones[i].name, AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME);
        w[v] = channel_weight(tpl, name, invert);
    }
    if (w[0] != w[1] || w[1] != w[2])
        return amx__fail(err, AMX_ERR_UNSUPPORTED,
                         "weight template '%s': bone '%s' has pos %g, rotquat %g, scale %g (one weight per bone)",
                         amx_weight_template_name(tpl), s->bones[i].name, (double)w[0], (double)w[1], (double)w[2]);
    *out = w[0];
    return AMX_OK;
}

amx_result amx_weight_template_bone_weights(const amx_weight_template *tpl, bool invert,
                                            const amx_skeleton *skeleton, const char *prefix, float *out,
                                            uint32_t count, amx_error *err)
{
    if (!tpl || !skeleton || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: NULL template, skeleton or out");
    if (count != skeleton->bone_count)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template '%s': %u weights for %u bones",
                         amx_weight_template_name(tpl), count, skeleton->bone_count);
    if (!prefix)
        prefix = "";
    float w;
    for (uint32_t i = 0; i < count; i++) { /* check every bone first: out untouched on failure */
        amx_result r = bone_weight(tpl, invert, skeleton, prefix, i, &w, err);
        if (r != AMX_OK)
            return r;
    }
    for (uint32_t i = 0; i < count; i++)
        (void)bone_weight(tpl, invert, skeleton, prefix, i, &out[i], NULL);
    return AMX_OK;
}
