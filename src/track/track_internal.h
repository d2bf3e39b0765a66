/* Internal layout of a keyframe track, shared by the track sources, the
 * animation module and (later) the binary file loader. Not installed.
 *
 * A track is ONE allocation: the struct below followed by every array it
 * points to, carved from the same block (see amx__track_layout). The arrays
 * hold the key data exactly as given to amx_track_create (quaternions
 * normalised), which amx_track_get_desc hands back for serialisation, plus data
 * precomputed at build time so that evaluation is a lookup and a few flops:
 *
 *   kind/type        original keys         precomputed
 *   CONSTANT  any    times, keys           -
 *   LINEAR           times, keys           -
 *   BEZIER           times, keys,          quat without tangents (smooth squad):
 *                    in/out tangents,        quats = sign-chained keys, quat_a = A_i
 *                    step
 *   TCB  non-quat    times, keys, tcb      tan_in / tan_out (dim floats per key), ease
 *   TCB  quat        times, keys (aa), tcb quats = absolute key rotations Q_i, quat_a = A_i,
 *                                          quat_b = B_i, rel = rotation from key i-1 in
 *                                          key i-1's frame, ease
 *
 * Library-owned static tracks (DEFAULT only) and tracks built inside another
 * object's block (skeleton rest tracks, tracks of a loaded .amx file) have
 * block_size 0 and are never freed individually.
 *
 * Creation = validate + layout + allocate + build; the binary loader shares
 * the layout and the build (amx__track_layout_compute, amx__track_build_at) and
 * places the track in the file's one block instead of allocating it. */
#ifndef AMX_TRACK_INTERNAL_H
#define AMX_TRACK_INTERNAL_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/track.h"
#include "internal.h"

/* Largest |int key| of interpolating kinds: every such int is exact in a float. */
#define AMX__TRACK_INT_LIMIT (1 << 24)

/* Kochanek-Bartels ease of the segment from key k to its successor:
 * e0 = ease_from_k, e1 = ease_to_(k+1), both scaled by 1/(e0+e1) when the sum
 * exceeds 1; k = 1/(2 - e0 - e1). k == 0.5 means "no ease" (also used for a
 * key without successor). k_e0 = k/e0, k_e1 = k/e1 (0 when e0 resp. e1 is 0). */
typedef struct amx__tcb_ease {
    float e0, e1, k, k_e0, k_e1;
} amx__tcb_ease;

/* Key values of the track's type, the member matching (kind, type). */
typedef union amx__track_keys {
    const void *any;
    const float *f;
    const amx_vec3 *v3;
    const amx_quat *q;        /* normalised */
    const amx_angle_axis *aa; /* TCB quat, as given */
    const int32_t *i;
    const amx_rgba *c;
    const bool *b;
    const char *const *s; /* each points into the block */
} amx__track_keys;

struct amx_track {
    amx_track_kind kind;
    amx_type type;
    uint32_t key_count; /* 0 for DEFAULT */
    uint32_t dim;       /* floats per key value: 1 float/int, 3 vec3, 4 quat/rgba, 0 bool/string */
    bool loop;           /* DEFAULT tracks report true (as the original engine) */
    bool range_unlocked; /* false: range = [first key, last key] */
    bool smooth_quat;    /* BEZIER quat without tangents */
    float range_begin, range_end; /* effective range (0, 0 for DEFAULT) */
    double period;   /* range_end - range_begin, in double */
    double loop_gap; /* period - (last key - first key) >= 0: the last->first segment in loop mode */

    amx_allocator allocator; /* the one that allocated the block */
    size_t block_size;       /* bytes of the block; 0 for static tracks */

    amx_value default_value; /* DEFAULT: the value (a string points into the block) */

    const float *times; /* [key_count] strictly increasing */
    amx__track_keys keys;
    const float *in_tangents;  /* BEZIER [key_count * dim] or NULL */
    const float *out_tangents; /* BEZIER [key_count * dim] or NULL */
    const bool *step;          /* BEZIER [key_count] or NULL */
    const amx_tcb *tcb;        /* TCB [key_count] or NULL (all zero) */

    const float *tan_in;  /* TCB non-quat: tangent arriving at key k (NeL TanTo), [key_count * dim] */
    const float *tan_out; /* TCB non-quat: tangent leaving key k (NeL TanFrom) */
    const amx__tcb_ease *ease; /* TCB: [key_count] */
    const amx_quat *quats;     /* TCB quat: Q_k; smooth BEZIER quat: keys sign-chained */
    const amx_quat *quat_a;    /* TCB quat / smooth BEZIER quat: outgoing squad tangent A_k */
    const amx_quat *quat_b;    /* TCB quat: incoming squad tangent B_k */
    const amx_angle_axis *rel; /* TCB quat: unit local axis, angle >= 0 from key k-1 (k = 0: from identity) */
};

/* What decides the layout of a track's block (from a desc or from a file). */
typedef struct amx__track_shape {
    amx_track_kind kind;
    amx_type type;
    uint32_t key_count;  /* 0 for DEFAULT */
    bool tangents;       /* BEZIER: in/out tangent arrays */
    bool step;           /* BEZIER: step flags */
    bool tcb;            /* TCB: per-key parameters */
    size_t string_bytes; /* STRING: bytes of every string with its NUL (DEFAULT: of the value) */
} amx__track_shape;

/* Byte offsets of the arrays inside the block (0 = absent; the struct is at 0). */
typedef struct amx__track_layout {
    size_t size;
    size_t times, keys, string_bytes, in_tangents, out_tangents, step, tcb;
    size_t tan_in, tan_out, ease, quats, quat_a, quat_b, rel;
} amx__track_layout;

/* Writable views of the precomputed arrays while a track is built. */
typedef struct amx__track_build {
    amx_track *track;
    float *tan_in, *tan_out;
    amx__tcb_ease *ease;
    amx_quat *quats, *quat_a, *quat_b;
    amx_angle_axis *rel;
} amx__track_build;

/* Where an evaluation time falls: segment a -> b with parameter s in [0, 1]
 * over duration seconds, or a hold of key a (hold true). b is a + 1, or 0 for
 * the loop gap segment (gap true). */
typedef struct amx__segment {
    uint32_t a, b;
    float s;
    float duration;
    bool hold, gap;
} amx__segment;

/* Neighbours of key k for tangent computations (key_count >= 2): predecessor
 * and successor keys and the intervals to them. In loop mode they wrap: with a
 * loop gap the first key's predecessor is the last key (interval = gap); with a
 * locked range (no gap) the first and last keys coincide, so the first key's
 * predecessor is key n-2 and the last key's successor key 1. At the ends of a
 * non-looping track has_prev / has_next are false. */
typedef struct amx__neighbours {
    uint32_t prev, next;
    float dt_in, dt_out;
    bool has_prev, has_next;
} amx__neighbours;

/* ---- track.c ---- */
/* Shape of a validated desc; false when its string bytes overflow a size_t. */
bool amx__track_shape_of(const amx_track_desc *d, amx__track_shape *out);
/* Offsets of every array and the block size (out->size); false on overflow. */
bool amx__track_layout_compute(const amx__track_shape *s, amx__track_layout *out);
/* Builds a track from a validated desc in mem (l->size bytes laid out by l
 * from the desc's shape, aligned to max_align_t): copies the keys (arrays the
 * desc takes from the block itself, as the loader fills them, are left in
 * place), sets the range and precomputes the evaluation data. allocator NULL:
 * block_size 0 (the track is part of a bigger block). May fail with
 * AMX_ERR_VALUE_RANGE (overflowing tangents); *out is set on success only. */
amx_result amx__track_build_at(void *mem, const amx_track_desc *d, const amx__track_layout *l,
                               const amx_allocator *allocator, amx_track **out, amx_error *err);
/* Bytes of one key value in the keys array (TCB quat: an amx_angle_axis). */
size_t amx__track_key_size(amx_track_kind kind, amx_type type);
/* True when |q|^2 is within 2^-21 of 1: such a quaternion is stored as given. */
bool amx__quat_is_unit(amx_quat q);
/* q when amx__quat_is_unit(q), else amx_quat_normalize(q): the stored form of
 * a quaternion, idempotent (a stored quaternion stays bit-identical when it is
 * built again, so files and copies round-trip exactly). */
amx_quat amx__quat_canonical(amx_quat q);
void amx__track_neighbours(const amx_track *t, uint32_t k, amx__neighbours *out);

/* ---- track_validate.c ---- */
/* Every check of amx_track_create; AMX_OK or the specific code with err filled. */
amx_result amx__track_validate(const amx_track_desc *d, amx_error *err);
/* Floats per key value of a type (0 for bool/string). */
uint32_t amx__track_type_dim(amx_type type);
/* True for LINEAR, BEZIER and TCB. */
bool amx__track_kind_interpolates(amx_track_kind kind);

/* ---- track_tcb.c ---- */
/* Ease constants of every key's outgoing segment. */
void amx__tcb_compile_ease(amx__track_build *b);
/* Kochanek-Bartels factors of a key (NeL ksm, ksp, kdm, kdp): tangent arriving
 * at key k = ksm * (V_k - V_prev) + ksp * (V_next - V_k), leaving it
 * = kdm * (V_k - V_prev) + kdp * (V_next - V_k). */
typedef struct amx__tcb_factors {
    float ksm, ksp, kdm, kdp;
} amx__tcb_factors;
amx__tcb_factors amx__tcb_factors_of(const amx_track *t, uint32_t k, const amx__neighbours *nb);
/* The key's parameters (all zero when the track has none). */
amx_tcb amx__tcb_params(const amx_track *t, uint32_t k);
float amx__tcb_ease_apply(const amx__tcb_ease *e, float s);
/* TCB tangents of a non-quaternion track; AMX_ERR_VALUE_RANGE if one overflows. */
amx_result amx__tcb_compile_tangents(amx__track_build *b, amx_error *err);
void amx__tcb_eval(const amx_track *t, const amx__segment *seg, float v[4]);

/* ---- track_bezier.c ---- */
/* Checks that every Bezier handle is finite (AMX_ERR_VALUE_RANGE otherwise). */
amx_result amx__bezier_check_handles(const amx_track *t, amx_error *err);
void amx__bezier_eval(const amx_track *t, const amx__segment *seg, float v[4]);

/* ---- track_quat.c ---- */
void amx__tcb_quat_compile(amx__track_build *b);
amx_quat amx__tcb_quat_eval(const amx_track *t, const amx__segment *seg);
void amx__smooth_quat_compile(amx__track_build *b);
amx_quat amx__smooth_quat_eval(const amx_track *t, const amx__segment *seg);

/* The value of key k as dim floats (int and rgba converted, quat components x y z w). */
static inline void amx__track_load_key(const amx_track *t, uint32_t k, float v[4])
{
    switch (t->type) {
    case AMX_TYPE_FLOAT:
        v[0] = t->keys.f[k];
        break;
    case AMX_TYPE_VEC3:
        v[0] = t->keys.v3[k].x, v[1] = t->keys.v3[k].y, v[2] = t->keys.v3[k].z;
        break;
    case AMX_TYPE_QUAT:
        v[0] = t->keys.q[k].x, v[1] = t->keys.q[k].y, v[2] = t->keys.q[k].z, v[3] = t->keys.q[k].w;
        break;
    case AMX_TYPE_INT:
        v[0] = (float)t->keys.i[k];
        break;
    case AMX_TYPE_RGBA:
        v[0] = t->keys.c[k].r, v[1] = t->keys.c[k].g, v[2] = t->keys.c[k].b, v[3] = t->keys.c[k].a;
        break;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT:
        break;
    }
}

#endif /* AMX_TRACK_INTERNAL_H */
