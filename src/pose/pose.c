/* Pose buffers, per-bone weighted blending and TRS -> model matrices (pose.h). */
#include <string.h>

#include "kernel/kernel_matrix.h"
#include "pose/pose_internal.h"
#include "skeleton/skeleton_internal.h"


/* ---- poses ---- */

/* A pose's one block: the public struct first (amx_pose_free casts back),
 * then the allocator and size, then the arrays. */
typedef struct pose_block {
    amx_pose pose;
    amx_allocator allocator;
    size_t size;
} pose_block;

typedef struct pose_layout {
    size_t translations, rotations, scales, work, total;
} pose_layout;

/* Bones rounded up to a multiple of 4 (the SoA blocks of the blend). */
static size_t padded(size_t n) { return (n + 3u) / 4u * 4u; }

static bool layout_of(uint32_t n, pose_layout *l)
{
    size_t off = sizeof(pose_block), bytes;
    bool ok = amx__size_mad(n, sizeof(amx_vec3), 0, &bytes) &&
              amx__size_carve(&off, bytes, _Alignof(amx_vec3), &l->translations) &&
              amx__size_mad(n, sizeof(amx_quat), 0, &bytes) &&
              amx__size_carve(&off, bytes, 16, &l->rotations) &&
              amx__size_mad(n, sizeof(amx_vec3), 0, &bytes) &&
              amx__size_carve(&off, bytes, _Alignof(amx_vec3), &l->scales) &&
              amx__size_mad(padded(n), 5u * sizeof(float), 0, &bytes) &&
              amx__size_carve(&off, bytes, 16, &l->work);
    l->total = off;
    return ok;
}


amx_result amx_pose_create(uint32_t bone_count, const amx_skeleton *skeleton, const amx_allocator *allocator,
                           amx_pose **out)
{
    amx_allocator alloc;
    pose_layout l;
    if (bone_count == 0 || !out || !amx__allocator_resolve(allocator, &alloc) ||
        (skeleton && skeleton->bone_count != bone_count))
        return AMX_ERR_INVALID_ARGUMENT;
    if (!layout_of(bone_count, &l))
        return AMX_ERR_OUT_OF_MEMORY;
    size_t total = l.total;
    unsigned char *block = (unsigned char *)amx__alloc(&alloc, total, 16);
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    pose_block *pb = (pose_block *)block;
    memset(pb, 0, sizeof *pb);
    pb->allocator = alloc;
    pb->size = total;
    unsigned char *base = block;
    amx_pose *p = &pb->pose;
    p->bone_count = bone_count;
    p->translations = (amx_vec3 *)(base + l.translations);
    p->rotations = (amx_quat *)(base + l.rotations);
    p->scales = (amx_vec3 *)(base + l.scales);
    p->work = (float *)(void *)(base + l.work);
    if (skeleton) {
        amx_pose_set_rest(p, skeleton);
    } else {
        for (uint32_t i = 0; i < bone_count; i++) {
            p->translations[i] = amx_vec3_make(0.0f, 0.0f, 0.0f);
            p->rotations[i] = amx_quat_identity();
            p->scales[i] = amx_vec3_make(1.0f, 1.0f, 1.0f);
        }
    }
    *out = p;
    return AMX_OK;
}

void amx_pose_free(amx_pose *pose)
{
    if (!pose)
        return;
    pose_block *pb = (pose_block *)(void *)pose;
    amx_allocator alloc = pb->allocator;
    amx__free(&alloc, pb, pb->size);
}

void amx_pose_set_rest(amx_pose *pose, const amx_skeleton *skeleton)
{
    if (!pose || !skeleton || pose->bone_count != skeleton->bone_count)
        return;
    for (uint32_t i = 0; i < pose->bone_count; i++) {
        pose->translations[i] = skeleton->bones[i].pos;
        pose->rotations[i] = skeleton->bones[i].rot;
        pose->scales[i] = skeleton->bones[i].scale;
    }
}

/* ---- blending ---- */

/* The blend's working memory in out->work, m = bones rounded up to 4:
 * x, y, z, w of the rotation sums (SoA, m each) and the weight sums (m). */
typedef struct blend_work {
    float *x, *y, *z, *w, *sum;
    size_t m;
} blend_work;

static blend_work work_of(amx_pose *out)
{
    size_t m = padded(out->bone_count);
    blend_work bw = {out->work, out->work + m, out->work + 2 * m, out->work + 3 * m, out->work + 4 * m, m};
    return bw;
}

/* Weight of bone i in a layer: weight * bone_weights[i] (weight alone when
 * NULL), 0 when not > 0 (such a bone adds exactly zeros). */
static inline float layer_bone_weight(float weight, const float *bone_weights, uint32_t i)
{
    float b = bone_weights ? weight * bone_weights[i] : weight;
    return b > 0.0f ? b : 0.0f;
}

/* Rotation sums of bone i: amx__kernel_quat_accumulate on the SoA sums. */
static inline void accumulate_rotation(const blend_work *bw, uint32_t i, amx_quat q, float b)
{
    amx_quat acc = {bw->x[i], bw->y[i], bw->z[i], bw->w[i]};
    acc = amx__kernel_quat_accumulate(acc, q, b);
    bw->x[i] = acc.x, bw->y[i] = acc.y, bw->z[i] = acc.z, bw->w[i] = acc.w;
}

/* One layer's bones [from, n): weight sums, translation and scale sums (in
 * place in out, AoS: element e of bone i gets += b_i v) and rotation sums. */
static void accumulate_scalar(const amx_pose *src, float weight, const float *bone_weights, amx_pose *out,
                              const blend_work *bw, uint32_t from, uint32_t n)
{
    const float *tin = &src->translations[0].x, *sin_ = &src->scales[0].x;
    float *tout = &out->translations[0].x, *sout = &out->scales[0].x;
    for (uint32_t i = from; i < n; i++) {
        float b = layer_bone_weight(weight, bone_weights, i);
        bw->sum[i] += b;
        for (uint32_t c = 0; c < 3; c++) {
            tout[3 * i + c] += b * tin[3 * i + c];
            sout[3 * i + c] += b * sin_[3 * i + c];
        }
        accumulate_rotation(bw, i, src->rotations[i], b);
    }
}

#if AMX__SIMD
/* Bones i..i+3: the 4 quaternions transposed to SoA, then
 * amx__kernel_quat_accumulate4 (accumulate_rotation per lane). */
static inline void accumulate_rotations4_simd(const blend_work *bw, uint32_t i, const amx_quat *q, amx__v4 b)
{
    amx__v4 qv[4], a[4] = {amx__v4_load(bw->x + i), amx__v4_load(bw->y + i), amx__v4_load(bw->z + i),
                           amx__v4_load(bw->w + i)};
    amx__v4_load_quat4(q, &qv[0], &qv[1], &qv[2], &qv[3]);
    amx__kernel_quat_accumulate4(a, qv, b);
    amx__v4_store(bw->x + i, a[0]);
    amx__v4_store(bw->y + i, a[1]);
    amx__v4_store(bw->z + i, a[2]);
    amx__v4_store(bw->w + i, a[3]);
}

/* accumulate_scalar for bones [0, n4), n4 a multiple of 4, 4 bones at a time
 * in one pass: b = max(weight * bone weight, 0) (layer_bone_weight's value:
 * amx__v4_max, maxps's semantics, gives 0 for NaN and -0), the vector sums
 * with the 4 weights spread as b0 b0 b0 b1 | b1 b1 b2 b2 | b2 b3 b3 b3 over
 * 12 floats, the rotation sums. */
static void accumulate4_simd(const amx_pose *src, float weight, const float *bone_weights, amx_pose *out,
                             const blend_work *bw, uint32_t n4)
{
    const float *tin = &src->translations[0].x, *sin_ = &src->scales[0].x;
    float *tout = &out->translations[0].x, *sout = &out->scales[0].x;
    amx__v4 w = amx__v4_set1(weight), zero = amx__v4_zero(), lone = amx__v4_max(w, zero);
    for (uint32_t i = 0; i < n4; i += 4) {
        amx__v4 b = bone_weights ? amx__v4_max(amx__v4_mul(w, amx__v4_loadu(bone_weights + i)), zero) : lone;
        amx__v4_store(bw->sum + i, amx__v4_add(amx__v4_load(bw->sum + i), b));
        amx__v4 spread[3];
        amx__v4_spread3(b, spread);
        for (uint32_t k = 0; k < 3; k++) {
            size_t e = 3u * (size_t)i + 4u * k;
            amx__v4_storeu(tout + e,
                           amx__v4_add(amx__v4_loadu(tout + e), amx__v4_mul(spread[k], amx__v4_loadu(tin + e))));
            amx__v4_storeu(sout + e,
                           amx__v4_add(amx__v4_loadu(sout + e), amx__v4_mul(spread[k], amx__v4_loadu(sin_ + e))));
        }
        accumulate_rotations4_simd(bw, i, &src->rotations[i], b);
    }
}
#endif

/* Bone i's final values: sums / weight, rotation normalised (amx__kernel_quat_normalize);
 * rest when no layer contributed. */
static void finish_bone(const amx_pose *rest, const blend_work *bw, amx_pose *out, uint32_t i)
{
    float sum = bw->sum[i];
    if (!(sum > 0.0f)) {
        out->translations[i] = rest->translations[i];
        out->rotations[i] = rest->rotations[i];
        out->scales[i] = rest->scales[i];
        return;
    }
    float inv = 1.0f / sum;
    amx_vec3 *t = &out->translations[i], *s = &out->scales[i];
    t->x *= inv, t->y *= inv, t->z *= inv;
    s->x *= inv, s->y *= inv, s->z *= inv;
    amx_quat q = {bw->x[i], bw->y[i], bw->z[i], bw->w[i]};
    out->rotations[i] = amx__kernel_quat_normalize(q);
}

#if AMX__SIMD
/* Bones i..i+3 as finish_bone, the same operations per lane; returns a mask of
 * the lanes finish_bone must redo (no weight, or a zero / non-finite sum). */
static int finish4_simd(const blend_work *bw, amx_pose *out, uint32_t i)
{
    amx__v4 sum = amx__v4_load(bw->sum + i), one = amx__v4_set1(1.0f);
    amx__v4 inv = amx__v4_div(one, sum);
    amx__v4 w[3];
    amx__v4_spread3(inv, w);
    float *t = &out->translations[i].x, *s = &out->scales[i].x;
    for (uint32_t k = 0; k < 3; k++) {
        amx__v4_storeu(t + 4 * k, amx__v4_mul(amx__v4_loadu(t + 4 * k), w[k]));
        amx__v4_storeu(s + 4 * k, amx__v4_mul(amx__v4_loadu(s + 4 * k), w[k]));
    }
    amx__v4 q[4] = {amx__v4_load(bw->x + i), amx__v4_load(bw->y + i), amx__v4_load(bw->z + i),
                    amx__v4_load(bw->w + i)};
    amx__v4 n2 = amx__kernel_quat_normalize4(q);
    AMX__V4_STORE_QUAT4(out->rotations, i, q[0], q[1], q[2], q[3]);
    amx__v4 good = amx__v4_and(amx__v4_gt(sum, amx__v4_zero()), amx__v4_and(amx__v4_gt(n2, amx__v4_zero()),
                                                                           amx__v4_lt(n2, amx__v4_set1(INFINITY))));
    return amx__v4_movemask(good) ^ 0xF;
}
#endif

/* Divides the sums by the weights, normalises the rotations (rest where no
 * layer contributed; identity for a zero rotation sum). */
static void finish(const amx_pose *rest, const blend_work *bw, amx_pose *out, bool simd)
{
    uint32_t i = 0, n = out->bone_count;
#if AMX__SIMD
    for (; simd && i + 4 <= n; i += 4) {
        int redo = finish4_simd(bw, out, i);
        for (uint32_t lane = 0; redo && lane < 4; lane++)
            if (redo & (1 << lane)) {
                /* finish_bone from the sums: undo nothing, the lane's values are rebuilt. */
                uint32_t b = i + lane;
                if (!(bw->sum[b] > 0.0f)) {
                    out->translations[b] = rest->translations[b];
                    out->rotations[b] = rest->rotations[b];
                    out->scales[b] = rest->scales[b];
                } else {
                    amx_quat q = {bw->x[b], bw->y[b], bw->z[b], bw->w[b]};
                    out->rotations[b] = amx__kernel_quat_normalize(q);
                }
            }
    }
#else
    (void)simd;
#endif
    for (; i < n; i++)
        finish_bone(rest, bw, out, i);
}

static void blend(const amx_pose_layer *layers, uint32_t count, const amx_pose *rest, amx_pose *out, bool simd)
{
    if (!out || !rest || (count > 0 && !layers))
        return;
    size_t n = out->bone_count;
    blend_work bw = work_of(out);
    memset(out->translations, 0, n * sizeof *out->translations);
    memset(out->scales, 0, n * sizeof *out->scales);
    memset(out->work, 0, 5u * bw.m * sizeof(float));
    for (uint32_t l = 0; l < count; l++) {
        const amx_pose_layer *layer = &layers[l];
        if (!(layer->weight > 0.0f) || !layer->pose || layer->pose->bone_count != out->bone_count)
            continue;
        uint32_t from = 0;
#if AMX__SIMD
        if (simd) {
            from = out->bone_count & ~3u;
            accumulate4_simd(layer->pose, layer->weight, layer->bone_weights, out, &bw, from);
        }
#endif
        accumulate_scalar(layer->pose, layer->weight, layer->bone_weights, out, &bw, from, out->bone_count);
    }
    finish(rest, &bw, out, simd);
}

void amx_pose_blend(const amx_pose_layer *layers, uint32_t count, const amx_pose *rest, amx_pose *out)
{
    blend(layers, count, rest, out, true);
}

void amx__pose_blend_scalar(const amx_pose_layer *layers, uint32_t count, const amx_pose *rest, amx_pose *out)
{
    blend(layers, count, rest, out, false);
}

/* ---- model matrices ---- */

#if AMX__SIMD
/* A non-zero pivot (any component not +-0), from the bits: one test. */
static inline bool has_pivot(const amx_bone_desc *bone)
{
    uint32_t x, y, z;
    memcpy(&x, &bone->pivot.x, 4), memcpy(&y, &bone->pivot.y, 4), memcpy(&z, &bone->pivot.z, 4);
    return ((x | y | z) & 0x7fffffffu) != 0;
}

/* Bone i's model matrix columns: from the registers when its parent is the
 * previous bone (chains), else loaded. The 4th float of each load is the next
 * column (for c3 the next bone's matrix, which exists: parent < i < n); it is
 * never used. */
static inline amx__v4_cols parent_cols(const amx_mat34 *model, uint32_t parent, uint32_t prev, amx__v4_cols last)
{
    if (parent == prev)
        return last;
    const float *m = model[parent].m;
    amx__v4_cols a = {amx__v4_loadu(m), amx__v4_loadu(m + 3), amx__v4_loadu(m + 6), amx__v4_loadu(m + 9)};
    return a;
}

/* Stores columns with overlapping 4-float stores, each spilling one float into
 * the next column, the last into the next bone's matrix (written later); the
 * last matrix of the array gets (c2.z, c3.x, c3.y, c3.z) at m + 8 instead. */
static inline void store_cols(float *m, amx__v4_cols c, bool last)
{
    amx__v4_storeu(m, c.c0);
    amx__v4_storeu(m + 3, c.c1);
    amx__v4_storeu(m + 6, c.c2);
    if (!last)
        amx__v4_storeu(m + 9, c.c3);
    else
        amx__v4_storeu(m + 8, amx__v4_tail(c.c2, c.c3));
}

/* A bone of the general path (lane of loc): amx__kernel_local_matrix's pivot terms, then
 * M = L for a root, skeleton.h's formula without scale inheritance, else the
 * product. Returns bone i's columns when it went through the product. */
static bool special_bone(const amx_skeleton *skeleton, const amx_pose *pose, const float *loc, uint32_t i,
                         uint32_t lane, bool spill, uint32_t prev, amx__v4_cols *cols, amx_mat34 *model)
{
    const amx_bone_desc *bone = &skeleton->bones[i];
    amx_vec3 p = bone->pivot;
    float t[3] = {pose->translations[i].x, pose->translations[i].y, pose->translations[i].z};
    if (has_pivot(bone)) {
        const float *m = loc + lane;
        t[0] += p.x - (m[0] * p.x + m[12] * p.y + m[24] * p.z);
        t[1] += p.y - (m[4] * p.x + m[16] * p.y + m[28] * p.z);
        t[2] += p.z - (m[8] * p.x + m[20] * p.y + m[32] * p.z);
    }
    int32_t parent = bone->parent;
    if (parent >= 0 && !bone->no_inherit_scale) {
        *cols = amx__kernel_product4(parent_cols(model, (uint32_t)parent, prev, *cols), loc, lane, t);
        store_cols(model[i].m, *cols, !spill || i + 1 == pose->bone_count);
        return true;
    }
    amx_mat34 local;
    for (int e = 0; e < 9; e++)
        local.m[e] = loc[4 * e + (int)lane];
    local.m[9] = t[0], local.m[10] = t[1], local.m[11] = t[2];
    if (parent < 0)
        model[i] = local;
    else
        amx__bone_model(&model[parent], &pose->scales[parent], &local, pose->translations[i], &model[i]);
    return false;
}

/* amx__kernel_local_rs4 as a function of its own (not inline): to_model_simd's
 * loop stays as small as before the kernels moved (measured faster). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static void local_rs4(const amx_quat *q, const amx_vec3 *s, float *loc)
{
    amx__kernel_local_rs4(q, s, loc);
}

/* Model matrices of bones b[0..count) (count <= 4) from their lanes of loc:
 * ordinary bones (a parent, scale inherited, no pivot) take the straight
 * path, the others go through special_bone (the same operations). `spill`:
 * store_cols may write one float into the next bone's matrix (which the
 * caller writes later). *prev / *cols: the last bone made and its columns. */
static void model_lanes(const amx_skeleton *skeleton, const amx_pose *pose, const uint32_t *b, uint32_t count,
                        const float *loc, bool spill, uint32_t *prev, amx__v4_cols *cols, amx_mat34 *model)
{
    const amx_bone_desc *bones = skeleton->bones;
    uint32_t n = pose->bone_count;
    for (uint32_t lane = 0; lane < count; lane++) {
        uint32_t i = b[lane];
        const amx_bone_desc *bone = &bones[i];
        if (bone->parent < 0 || bone->no_inherit_scale || has_pivot(bone)) {
            *prev = special_bone(skeleton, pose, loc, i, lane, spill, *prev, cols, model) ? i : UINT32_MAX;
            continue;
        }
        *cols = amx__kernel_product4(parent_cols(model, (uint32_t)bone->parent, *prev, *cols), loc, lane,
                                     &pose->translations[i].x);
        store_cols(model[i].m, *cols, !spill || i + 1 == n);
        *prev = i;
    }
}

/* Rotations and scales of bones b[0..count) (count <= 4) into 4-entry
 * arrays, the lanes past count identities. */
static void gather_rs4(const amx_pose *pose, const uint32_t *b, uint32_t count, amx_quat q[4], amx_vec3 s[4])
{
    for (uint32_t j = 0; j < 4; j++) {
        q[j] = j < count ? pose->rotations[b[j]] : (amx_quat){0.0f, 0.0f, 0.0f, 1.0f};
        s[j] = j < count ? pose->scales[b[j]] : (amx_vec3){1.0f, 1.0f, 1.0f};
    }
}

/* Local matrices 4 bones at a time (local_rs4; a last partial block padded
 * with identities), then per bone M = M_parent L (model_lanes: the parent's
 * columns from the registers along chains). */
static void to_model_simd(const amx_skeleton *skeleton, const amx_pose *pose, amx_mat34 *model)
{
    uint32_t n = pose->bone_count, prev = UINT32_MAX;
    float loc[36];
    amx__v4_cols cols = {amx__v4_zero(), amx__v4_zero(), amx__v4_zero(), amx__v4_zero()};
    for (uint32_t i = 0; i < n; i += 4) {
        uint32_t count = n - i < 4 ? n - i : 4, b[4] = {i, i + 1, i + 2, i + 3};
        if (count == 4) {
            local_rs4(&pose->rotations[i], &pose->scales[i], loc);
        } else {
            amx_quat q[4];
            amx_vec3 s[4];
            gather_rs4(pose, b, count, q, s);
            local_rs4(q, s, loc);
        }
        model_lanes(skeleton, pose, b, count, loc, true, &prev, &cols, model);
    }
}
#endif

/* The scalar reference: M = L for roots, M_parent L, or skeleton.h's formula
 * without scale inheritance. */
static void to_model_scalar(const amx_skeleton *skeleton, const amx_pose *pose, amx_mat34 *model)
{
    const amx_bone_desc *bones = skeleton->bones;
    for (uint32_t i = 0; i < pose->bone_count; i++)
        amx__pose_bone_model(skeleton, pose, i, bones[i].pivot, model);
}

void amx__pose_bone_model(const amx_skeleton *skeleton, const amx_pose *pose, uint32_t i, amx_vec3 pivot,
                          amx_mat34 *model)
{
    const amx_bone_desc *bone = &skeleton->bones[i];
    amx_mat34 local;
    amx__kernel_local_matrix(pose->rotations[i], pose->scales[i], pose->translations[i], pivot, &local);
    int32_t p = bone->parent;
    if (p < 0)
        model[i] = local;
    else if (bone->no_inherit_scale)
        amx__bone_model(&model[p], &pose->scales[p], &local, pose->translations[i], &model[i]);
    else
        amx__kernel_mat34_mul(&model[p], &local, &model[i]);
}

void amx__pose_to_model_bones(const amx_skeleton *skeleton, const amx_pose *pose, const uint32_t *bones,
                              uint32_t count, amx_mat34 *model)
{
#if AMX__SIMD
    uint32_t prev = UINT32_MAX;
    float loc[36];
    amx__v4_cols cols = {amx__v4_zero(), amx__v4_zero(), amx__v4_zero(), amx__v4_zero()};
    for (uint32_t k = 0; k < count; k += 4) {
        uint32_t block = count - k < 4 ? count - k : 4;
        amx_quat q[4];
        amx_vec3 s[4];
        gather_rs4(pose, bones + k, block, q, s);
        local_rs4(q, s, loc);
        model_lanes(skeleton, pose, bones + k, block, loc, false, &prev, &cols, model);
    }
#else
    for (uint32_t k = 0; k < count; k++)
        amx__pose_bone_model(skeleton, pose, bones[k], skeleton->bones[bones[k]].pivot, model);
#endif
}

void amx_pose_to_model(const amx_skeleton *skeleton, const amx_pose *pose, amx_mat34 *model)
{
    if (!skeleton || !pose || !model || pose->bone_count != skeleton->bone_count)
        return;
#if AMX__SIMD
    to_model_simd(skeleton, pose, model);
#else
    to_model_scalar(skeleton, pose, model);
#endif
}

void amx__pose_to_model_scalar(const amx_skeleton *skeleton, const amx_pose *pose, amx_mat34 *model)
{
    if (skeleton && pose && model && pose->bone_count == skeleton->bone_count)
        to_model_scalar(skeleton, pose, model);
}
