/* Skeleton assets: validation, one-block layout, clamped LOD distances and the
 * LOD table, rest DEFAULT tracks, inverse bind matrices, lookups. The binary
 * loader builds skeletons with the same code inside its own block. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skeleton/skeleton_internal.h"
#include "track/track_internal.h"

/* ---- validation (before anything is allocated) ---- */

static bool vec3_finite(amx_vec3 v)
{
    const float f[3] = {v.x, v.y, v.z};
    return amx__all_finite(f, 3);
}

static bool quat_finite(amx_quat q)
{
    const float f[4] = {q.x, q.y, q.z, q.w};
    return amx__all_finite(f, 4);
}

static amx_result check_parent(const amx_bone_desc *b, uint32_t i, amx_error *err)
{
    if (b->parent == (int32_t)i)
        return amx__fail(err, AMX_ERR_CYCLE, "bone %u '%s': is its own parent", (unsigned)i, b->name);
    if (b->parent < -1 || b->parent > (int32_t)i)
        return amx__fail(err, AMX_ERR_PARENT_ORDER, "bone %u '%s': parent %d does not precede it", (unsigned)i,
                         b->name, (int)b->parent);
    return AMX_OK;
}

/* Name of the first non-finite field, or NULL. */
static const char *non_finite_field(const amx_bone_desc *b)
{
    if (!vec3_finite(b->pos))
        return "pos";
    if (!quat_finite(b->rot))
        return "rot";
    if (!vec3_finite(b->scale))
        return "scale";
    if (!vec3_finite(b->pivot))
        return "pivot";
    if (b->inverse_bind && !amx__all_finite(b->inverse_bind->m, 12))
        return "inverse_bind";
    if (!isfinite(b->lod_distance))
        return "lod_distance";
    return NULL;
}

static amx_result validate_bone(const amx_bone_desc *b, uint32_t i, amx_error *err)
{
    if (!b->name)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "bone %u: missing name", (unsigned)i);
    if (!b->name[0])
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "bone %u: empty name", (unsigned)i);
    amx_result r = check_parent(b, i, err);
    if (r != AMX_OK)
        return r;
    const char *field = non_finite_field(b);
    if (field)
        return amx__fail(err, AMX_ERR_NON_FINITE, "bone %u '%s': non-finite %s", (unsigned)i, b->name, field);
    if (b->lod_distance < 0.0f)
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "bone %u '%s': negative LOD distance %g", (unsigned)i, b->name,
                         (double)b->lod_distance);
    return AMX_OK;
}

amx_result amx__skeleton_validate(const amx_bone_desc *bones, uint32_t count, amx_error *err)
{
    if (count == 0)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "skeleton: no bones");
    if (!bones)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "skeleton: NULL bones");
    if (count > AMX_SKELETON_MAX_BONES)
        return amx__fail(err, AMX_ERR_LIMIT, "skeleton: %u bones exceed the limit of %u", (unsigned)count,
                         (unsigned)AMX_SKELETON_MAX_BONES);
    for (uint32_t i = 0; i < count; i++) {
        amx_result r = validate_bone(&bones[i], i, err);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

/* ---- layout ---- */

static bool carve_array(size_t *offset, size_t count, size_t elem, size_t align, size_t *start)
{
    size_t bytes;
    return amx__size_mad(count, elem, 0, &bytes) && amx__size_carve(offset, bytes, align, start);
}

bool amx__skeleton_name_bytes(const amx_bone_desc *bones, uint32_t count, size_t *out)
{
    size_t names = 0;
    for (uint32_t i = 0; i < count; i++) {
        size_t len = strlen(bones[i].name) + 1;
        if (len > SIZE_MAX - names)
            return false;
        names += len;
    }
    *out = names;
    return true;
}

bool amx__skeleton_layout_compute(uint32_t count, size_t name_bytes, amx__skeleton_layout *l)
{
    size_t n = count, offset = sizeof(amx_skeleton);
    bool ok = carve_array(&offset, n, sizeof(amx_bone_desc), _Alignof(amx_bone_desc), &l->bones) &&
              carve_array(&offset, n, sizeof(amx_mat34), _Alignof(amx_mat34), &l->inverse_binds) &&
              carve_array(&offset, n * AMX__BONE_OWN_TRACKS, sizeof(amx_track), _Alignof(amx_track), &l->tracks) &&
              carve_array(&offset, n * AMX_TRANSFORM_VALUE_COUNT, sizeof(const amx_track *),
                          _Alignof(const amx_track *), &l->defaults) &&
              carve_array(&offset, n, sizeof(amx__bone_name), _Alignof(amx__bone_name), &l->by_name) &&
              carve_array(&offset, n + 1, sizeof(float), _Alignof(float), &l->lod_distances) &&
              amx__size_carve(&offset, name_bytes, 1, &l->names);
    l->size = offset;
    return ok;
}

static amx_skeleton *carve_skeleton(unsigned char *block, const amx__skeleton_layout *l,
                                    const amx_allocator *alloc, uint32_t count)
{
    amx_skeleton *s = (amx_skeleton *)block;
    memset(s, 0, sizeof *s);
    if (alloc) {
        s->allocator = *alloc;
        s->block_size = l->size;
    }
    s->bone_count = count;
    s->lod_count = 1;
    s->max_name_length = 0;
    s->bones = (amx_bone_desc *)(void *)(block + l->bones);
    s->inverse_binds = (amx_mat34 *)(void *)(block + l->inverse_binds);
    s->tracks = (amx_track *)(void *)(block + l->tracks);
    s->defaults = (const amx_track **)(void *)(block + l->defaults);
    s->by_name = (amx__bone_name *)(void *)(block + l->by_name);
    s->lod_distances = (float *)(void *)(block + l->lod_distances);
    return s;
}

/* ---- bones and their rest tracks ---- */

/* A DEFAULT track in the skeleton's block, laid out like the library's static
 * ones (block_size 0: amx_track_free leaves it alone). */
static const amx_track *init_default_track(amx_track *t, amx_value value)
{
    memset(t, 0, sizeof *t);
    t->kind = AMX_TRACK_KIND_DEFAULT;
    t->type = value.type;
    t->dim = value.type == AMX_TYPE_QUAT ? 4u : 3u;
    t->loop = true;
    t->default_value = value;
    return t;
}

static amx_vec3 defaulted_scale(amx_vec3 s)
{
    return s.x == 0.0f && s.y == 0.0f && s.z == 0.0f ? amx_vec3_make(1.0f, 1.0f, 1.0f) : s;
}

static void store_bone(amx_skeleton *s, const amx_bone_desc *src, uint32_t i, char **names)
{
    amx_bone_desc *b = &s->bones[i];
    *b = *src;
    size_t len = strlen(src->name);
    memcpy(*names, src->name, len + 1);
    b->name = *names;
    *names += len + 1;
    if (len > s->max_name_length)
        s->max_name_length = (uint32_t)len;
    b->rot = amx__quat_canonical(src->rot);
    b->scale = defaulted_scale(src->scale);
    b->inverse_bind = &s->inverse_binds[i];
    s->by_name[i].name = b->name;
    s->by_name[i].bone = i;

    amx_track *own = &s->tracks[(size_t)i * AMX__BONE_OWN_TRACKS];
    const amx_track **defaults = &s->defaults[(size_t)i * AMX_TRANSFORM_VALUE_COUNT];
    defaults[AMX_TRANSFORM_POS] = init_default_track(&own[0], amx_value_vec3(b->pos));
    defaults[AMX_TRANSFORM_ROTEULER] = amx_track_default_zero_vec3();
    defaults[AMX_TRANSFORM_ROTQUAT] = init_default_track(&own[1], amx_value_quat(b->rot));
    defaults[AMX_TRANSFORM_SCALE] = init_default_track(&own[2], amx_value_vec3(b->scale));
    defaults[AMX_TRANSFORM_PIVOT] = init_default_track(&own[3], amx_value_vec3(b->pivot));
}

/* ---- names ---- */

static int compare_names(const void *a, const void *b)
{
    return strcmp(((const amx__bone_name *)a)->name, ((const amx__bone_name *)b)->name);
}

static amx_result sort_names(amx_skeleton *s, amx_error *err)
{
    qsort(s->by_name, s->bone_count, sizeof *s->by_name, compare_names);
    for (uint32_t k = 1; k < s->bone_count; k++) {
        const amx__bone_name *a = &s->by_name[k - 1], *b = &s->by_name[k];
        if (strcmp(a->name, b->name) != 0)
            continue;
        uint32_t first = a->bone < b->bone ? a->bone : b->bone;
        uint32_t second = a->bone < b->bone ? b->bone : a->bone;
        return amx__fail(err, AMX_ERR_DUPLICATE_NAME, "bone %u '%s': name already used by bone %u",
                         (unsigned)second, b->name, (unsigned)first);
    }
    return AMX_OK;
}

/* ---- LOD ---- */

/* NeL's rule: a bone is never enabled farther than its parent. A child of a
 * bone with distance D gets D when its own is 0, else min(own, D). */
static void clamp_lod_distances(amx_skeleton *s)
{
    for (uint32_t i = 0; i < s->bone_count; i++) {
        amx_bone_desc *b = &s->bones[i];
        if (b->parent < 0)
            continue;
        float parent_d = s->bones[b->parent].lod_distance;
        if (parent_d != 0.0f && (b->lod_distance == 0.0f || b->lod_distance > parent_d))
            b->lod_distance = parent_d;
    }
}

static int compare_floats(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* Level 0 = distance 0; one more level per distinct non-zero distance, ascending. */
static void build_lod_table(amx_skeleton *s)
{
    float *d = s->lod_distances;
    uint32_t n = 0;
    for (uint32_t i = 0; i < s->bone_count; i++)
        if (s->bones[i].lod_distance > 0.0f)
            d[1 + n++] = s->bones[i].lod_distance;
    qsort(d + 1, n, sizeof *d, compare_floats);
    d[0] = 0.0f;
    uint32_t count = 1;
    for (uint32_t k = 1; k <= n; k++)
        if (d[k] != d[count - 1])
            d[count++] = d[k];
    s->lod_count = count;
}

uint32_t amx__skeleton_lod_for_distance(const amx_skeleton *s, float distance)
{
    /* Binary search of the last level with lod_distances[level] <= distance. */
    uint32_t lo = 0, hi = s->lod_count; /* answer in [lo, hi) */
    while (hi - lo > 1) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (s->lod_distances[mid] <= distance)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* ---- rest matrices ---- */

static float inverse_or_zero(float x) { return x == 0.0f ? 0.0f : 1.0f / x; }

void amx__bone_model(const amx_mat34 *parent_model, const amx_vec3 *parent_scale, const amx_mat34 *local,
                     amx_vec3 pos, amx_mat34 *out)
{
    if (!parent_model) {
        *out = *local;
        return;
    }
    if (!parent_scale) {
        *out = amx_mat34_mul(parent_model, local);
        return;
    }
    const float inv[3] = {inverse_or_zero(parent_scale->x), inverse_or_zero(parent_scale->y),
                          inverse_or_zero(parent_scale->z)};
    const float p[3] = {pos.x, pos.y, pos.z};
    amx_mat34 c;
    for (int r = 0; r < 3; r++) {
        for (int col = 0; col < 3; col++)
            c.m[3 * col + r] = inv[r] * local->m[3 * col + r];
        c.m[9 + r] = p[r] + inv[r] * (local->m[9 + r] - p[r]);
    }
    *out = amx_mat34_mul(parent_model, &c);
}

/* The bone's rest local matrix, built by a transform initialised with its rest tracks. */
static amx_result rest_local(const amx_skeleton *s, uint32_t i, amx_mat34 *out, amx_error *err)
{
    amx_transform t;
    amx_transform_desc d;
    memset(&d, 0, sizeof d);
    memcpy(d.default_tracks, amx__skeleton_bone_defaults(s, i), sizeof d.default_tracks);
    d.mode = AMX_ROTATION_MODE_QUAT;
    d.no_inherit_scale = s->bones[i].no_inherit_scale;
    amx_result r = amx_transform_init(&t, &d, err);
    if (r == AMX_OK)
        *out = *amx_transform_local_matrix(&t);
    return r;
}

/* Rest model matrices, all stored in inverse_binds[] first (parents precede
 * their children), then each replaced by the given inverse bind or its inverse. */
static amx_result build_inverse_binds(amx_skeleton *s, const amx_bone_desc *src, amx_error *err)
{
    for (uint32_t i = 0; i < s->bone_count; i++) {
        const amx_bone_desc *b = &s->bones[i];
        amx_mat34 local;
        amx_result r = rest_local(s, i, &local, err);
        if (r != AMX_OK)
            return r;
        const amx_mat34 *parent_model = b->parent >= 0 ? &s->inverse_binds[b->parent] : NULL;
        const amx_vec3 *parent_scale = b->parent >= 0 && b->no_inherit_scale ? &s->bones[b->parent].scale : NULL;
        amx__bone_model(parent_model, parent_scale, &local, b->pos, &s->inverse_binds[i]);
    }
    for (uint32_t i = 0; i < s->bone_count; i++) {
        if (src[i].inverse_bind) {
            s->inverse_binds[i] = *src[i].inverse_bind;
        } else {
            amx_mat34 model = s->inverse_binds[i];
            if (!amx_mat34_inverse(&model, &s->inverse_binds[i]))
                return amx__fail(err, AMX_ERR_VALUE_RANGE, "bone %u '%s': singular rest matrix (no inverse bind)",
                                 (unsigned)i, s->bones[i].name);
        }
    }
    return AMX_OK;
}

/* ---- create / free ---- */

static amx_result fill_skeleton(amx_skeleton *s, const amx_bone_desc *bones, char *names, amx_error *err)
{
    for (uint32_t i = 0; i < s->bone_count; i++)
        store_bone(s, &bones[i], i, &names);
    amx_result r = sort_names(s, err);
    if (r != AMX_OK)
        return r;
    clamp_lod_distances(s);
    build_lod_table(s);
    return build_inverse_binds(s, bones, err);
}

amx_result amx__skeleton_build_at(void *mem, const amx_bone_desc *bones, uint32_t count,
                                  const amx__skeleton_layout *layout, const amx_allocator *alloc,
                                  amx_skeleton **out, amx_error *err)
{
    unsigned char *block = (unsigned char *)mem;
    amx_skeleton *s = carve_skeleton(block, layout, alloc, count);
    amx_result r = fill_skeleton(s, bones, (char *)(block + layout->names), err);
    if (r == AMX_OK)
        *out = s;
    return r;
}

amx_result amx_skeleton_create(const amx_bone_desc *bones, uint32_t count, const amx_allocator *allocator,
                               amx_skeleton **out, amx_error *err)
{
    amx_allocator alloc;
    amx__skeleton_layout layout;
    size_t names;
    if (!out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "skeleton: NULL bones or out");
    if (!amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "skeleton: allocator needs both alloc and free");
    amx_result r = amx__skeleton_validate(bones, count, err);
    if (r != AMX_OK)
        return r;
    if (!amx__skeleton_name_bytes(bones, count, &names) || !amx__skeleton_layout_compute(count, names, &layout))
        return amx__fail(err, AMX_ERR_LIMIT, "skeleton: size overflow");
    void *block = amx__alloc(&alloc, layout.size, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "skeleton: out of memory (%zu bytes)", layout.size);
    r = amx__skeleton_build_at(block, bones, count, &layout, &alloc, out, err);
    if (r != AMX_OK)
        amx__free(&alloc, block, layout.size);
    return r;
}

void amx_skeleton_free(amx_skeleton *skeleton)
{
    if (!skeleton || skeleton->block_size == 0) /* 0: freed with the block it lives in */
        return;
    amx_allocator alloc = skeleton->allocator;
    amx__free(&alloc, skeleton, skeleton->block_size);
}

/* ---- queries ---- */

uint32_t amx_skeleton_bone_count(const amx_skeleton *skeleton) { return skeleton ? skeleton->bone_count : 0u; }

static bool bone_valid(const amx_skeleton *s, uint32_t bone) { return s && bone < s->bone_count; }

const char *amx_skeleton_bone_name(const amx_skeleton *skeleton, uint32_t bone)
{
    return bone_valid(skeleton, bone) ? skeleton->bones[bone].name : NULL;
}

int32_t amx_skeleton_bone_parent(const amx_skeleton *skeleton, uint32_t bone)
{
    return bone_valid(skeleton, bone) ? skeleton->bones[bone].parent : -1;
}

amx_result amx_skeleton_find_bone(const amx_skeleton *skeleton, const char *name, uint32_t *bone)
{
    if (!skeleton || !name || !bone)
        return AMX_ERR_INVALID_ARGUMENT;
    uint32_t lo = 0, hi = skeleton->bone_count;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        int c = strcmp(skeleton->by_name[mid].name, name);
        if (c == 0) {
            *bone = skeleton->by_name[mid].bone;
            return AMX_OK;
        }
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return AMX_ERR_NOT_FOUND;
}

void amx_skeleton_bone(const amx_skeleton *skeleton, uint32_t bone, amx_bone_desc *out)
{
    if (!out)
        return;
    if (bone_valid(skeleton, bone))
        *out = skeleton->bones[bone];
    else
        memset(out, 0, sizeof *out);
}

const amx_track *amx_skeleton_default_track(const amx_skeleton *skeleton, uint32_t bone, amx_transform_value v)
{
    if (!bone_valid(skeleton, bone) || (unsigned)v >= (unsigned)AMX_TRANSFORM_VALUE_COUNT)
        return NULL;
    return amx__skeleton_bone_defaults(skeleton, bone)[v];
}

bool amx_skeleton_is_descendant(const amx_skeleton *skeleton, uint32_t bone, uint32_t ancestor)
{
    if (!bone_valid(skeleton, bone) || !bone_valid(skeleton, ancestor) || bone < ancestor)
        return false;
    int32_t b = (int32_t)bone;
    /* Parents precede children: stop once below the ancestor's index. */
    while (b > (int32_t)ancestor)
        b = skeleton->bones[b].parent;
    return b == (int32_t)ancestor;
}
