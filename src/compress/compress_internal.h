/* Internal layout of compressed clips (compress.h), shared by the builder,
 * the sampler and the error measure. Not installed.
 *
 * A clip is one block carved in this order: the struct, the animated channel
 * descriptors (rotations first), the reference rotations (one per rotation
 * channel), the constant channels, the time table (irregular grids only), the
 * rest list, the key frame numbers, the bit stream (+ 8 bytes of padding, so
 * a field is read with one unaligned 64-bit load). Channel index 3 b + c is
 * bone b's position (c = 0), rotation (1) or scale (2). */
#ifndef AMX_COMPRESS_INTERNAL_H
#define AMX_COMPRESS_INTERNAL_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "animix/compress.h"
#include "internal.h"
#include "kernel/kernel_dquat.h"
#include "kernel/kernel_quat.h"

enum { AMX__CC_POS = 0, AMX__CC_ROT = 1, AMX__CC_SCALE = 2 };
/* Encoding of an animated channel. */
enum {
    AMX__CM_QUANT = 0, /* vectors: 3 quantised components; rotations: relative x, y, z quantised */
    AMX__CM_RAW = 1    /* float bits (vectors 3, rotations 4 absolute components) */
};
#define AMX__C_MAX_BITS 24u /* widest quantised component (codes exact in float) */
#define AMX__C_RAW_BITS 32u
#define AMX__C_PADDING 8u

/* An animated channel: key_count >= 2 keys at frames key_frames[first_key ..]
 * (dense: key k at frame k, every frame kept), the first at frame 0 and the
 * last at frame F - 1. A step channel (source tracks that hold each key:
 * CONSTANT, or BEZIER with every key a step) takes the key at or before the
 * time, without interpolation. */
typedef struct amx__cchannel {
    float min[3];        /* component minimum (QUANT) */
    float step[3];       /* extent / (2^bits - 1), 0 for 0 bits */
    uint32_t bit_offset; /* of key 0 in the stream */
    uint32_t first_key;  /* in key_frames */
    uint32_t key_count;
    uint16_t bone;
    uint8_t channel;     /* AMX__CC_* */
    uint8_t mode;        /* AMX__CM_* */
    uint8_t bits[4];     /* per component */
    uint8_t key_bits;    /* sum of bits */
    uint8_t components;  /* 3, or 4 for raw rotations */
    uint8_t dense;       /* 1: every frame is a key (no frame numbers) */
    uint8_t hold;        /* 1: a step channel, key k held until key k + 1 */
} amx__cchannel;

typedef struct amx__cconst {
    float v[4];          /* vec3 in v[0..2], quat x y z w */
    uint32_t channel;    /* 3 b + c */
} amx__cconst;

struct amx_compressed_clip {
    amx_allocator allocator;
    size_t size;                 /* the block */
    const amx_skeleton *skeleton;
    uint32_t bone_count;
    uint32_t frame_count;
    float begin, end;
    double delta;                /* seconds per frame (uniform grid), 0 with a time table */
    bool loops;
    uint32_t channel_count, rot_count; /* animated; rotations are [0, rot_count) */
    uint32_t const_count, rest_count, raw_count;
    uint64_t source_keys, stored_keys;
    const amx__cchannel *channels;
    const amx_quat *refs;        /* [rot_count] */
    const amx__cconst *consts;
    const float *times;          /* [frame_count] or NULL (uniform) */
    uint32_t rest_counts[3];     /* REST channels of each kind */
    const uint16_t *rests;       /* [rest_count] bones: positions, then rotations, then scales */
    const uint16_t *key_frames;
    const unsigned char *stream;
    size_t stream_bytes;         /* padding included */
};

/* Decoded segments of channels, structure of arrays (a context's, or one
 * local entry): entry j holds key a's time ta[j], key b's time tb[j]
 * (INFINITY after the last key: a hold), inv[j] = 1 / (tb - ta) (0 for a
 * hold: after the last key, or a step channel), key[j] = index of key a
 * (UINT32_MAX: empty, with ta = INFINITY, tb = -INFINITY so that no time is
 * inside), a[j], b[j] the decoded keys (rotations absolute; vectors x y z 0). */
typedef struct amx__cslots {
    float *ta, *tb, *inv;
    uint32_t *key;
    amx_quat *a, *b;
} amx__cslots;

/* A key whose decoding a sample defers until every segment is found (so
 * that the quantised rotations decode 4 at a time): key `key` of channel
 * `channel` into *dst. */
typedef struct amx__cpending {
    uint32_t channel, key;
    amx_quat *dst;
} amx__cpending;

/* A context: the slots of the clip's animated channels (entry i = channel
 * i), padded to a multiple of 4 entries (padding: ta = -INFINITY,
 * tb = INFINITY, inv = 0, always inside), each channel's destination target[]
 * (rotations: the bone; vectors: 2 bone + 1 for a scale, 2 bone for a
 * position) and the static image: every bone's REST and CONSTANT values (the
 * animated channels at their rest values), copied whole before the animated
 * channels are written. The arrays are 16-byte aligned. */
struct amx_compressed_context {
    amx_allocator allocator;
    size_t size;
    const amx_compressed_clip *clip;
    uint32_t padded;    /* channel_count rounded up to a multiple of 4 */
    amx__cslots slots;  /* [padded] */
    uint32_t *target;   /* [channel_count] */
    amx_vec3 *image_translations, *image_scales; /* [bone_count] */
    amx_quat *image_rotations;                   /* [bone_count] */
    amx__cpending *pending_rot;   /* [2 channel_count]: keys to decode, quantised rotations */
    amx__cpending *pending_other; /* [2 channel_count]: the others */
};

/* Time of frame f (the builder and the sampler use this one formula). */
static inline float amx__cframe_time(const amx_compressed_clip *c, uint32_t f)
{
    return c->times ? c->times[f] : (float)((double)c->begin + (double)f * c->delta);
}

/* Frame of key k of channel ch. */
static inline uint32_t amx__ckey_frame(const amx_compressed_clip *c, const amx__cchannel *ch, uint32_t k)
{
    return ch->dense ? k : c->key_frames[ch->first_key + k];
}

/* Little-endian 64-bit load of 8 bytes. */
static inline uint64_t amx__cload64(const unsigned char *p)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uint64_t v;
    memcpy(&v, p, sizeof v);
    return v;
#else
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--)
        v = (v << 8) | p[i];
    return v;
#endif
}

/* width (<= 32) bits at bit position pos of the stream. */
static inline uint32_t amx__cread_bits(const unsigned char *stream, uint64_t pos, unsigned width)
{
    uint64_t w = amx__cload64(stream + (pos >> 3)) >> (pos & 7u);
    return (uint32_t)(w & ((UINT64_C(1) << width) - 1u));
}

/* The value of a key from its component codes (rotations: ref is the
 * channel's reference rotation): v[4], vectors with v[3] = 0. */
static inline void amx__cdecode_codes(const amx__cchannel *ch, amx_quat ref, const uint32_t *codes, float *v)
{
    float comp[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    if (ch->mode == AMX__CM_RAW)
        memcpy(comp, codes, ch->components * sizeof comp[0]);
    else
        for (unsigned j = 0; j < 3; j++)
            comp[j] = ch->min[j] + (float)codes[j] * ch->step[j];
    if (ch->channel == AMX__CC_ROT && ch->mode == AMX__CM_QUANT) {
        float n2 = comp[0] * comp[0] + comp[1] * comp[1] + comp[2] * comp[2];
        amx_quat r = {comp[0], comp[1], comp[2], n2 < 1.0f ? sqrtf(1.0f - n2) : 0.0f};
        amx_quat q = amx__kernel_quat_mul(ref, r);
        float len2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
        float inv = len2 > 0.0f ? 1.0f / sqrtf(len2) : 0.0f;
        comp[0] = q.x * inv, comp[1] = q.y * inv, comp[2] = q.z * inv, comp[3] = q.w * inv;
    }
    memcpy(v, comp, sizeof comp);
}

/* The first n (<= ch->components) component codes of key k of channel ch;
 * with a constant n the reads unroll. */
static inline void amx__ccodes_n(const amx_compressed_clip *c, const amx__cchannel *ch, uint32_t k, unsigned n,
                                 uint32_t *codes)
{
    uint64_t pos = (uint64_t)ch->bit_offset + (uint64_t)k * ch->key_bits;
    for (unsigned j = 0; j < n; j++) {
        codes[j] = amx__cread_bits(c->stream, pos, ch->bits[j]);
        pos += ch->bits[j];
    }
}

/* The component codes of key k of channel ch (codes[components..3] = 0). */
static inline void amx__ccodes(const amx_compressed_clip *c, const amx__cchannel *ch, uint32_t k, uint32_t *codes)
{
    codes[3] = 0;
    amx__ccodes_n(c, ch, k, ch->components, codes);
}

/* Key k of animated channel i, read from the stream and decoded into v[4]. */
static inline void amx__cdecode(const amx_compressed_clip *c, uint32_t i, uint32_t k, float *v)
{
    const amx__cchannel *ch = &c->channels[i];
    uint32_t codes[4] = {0, 0, 0, 0};
    amx__ccodes(c, ch, k, codes);
    amx_quat identity = {0.0f, 0.0f, 0.0f, 1.0f};
    amx__cdecode_codes(ch, i < c->rot_count ? c->refs[i] : identity, codes, v);
}

/* Interpolation parameter of t in a segment starting at ta with inv = 1 / (tb - ta).
 * Keys closer than 1 / FLT_MAX give inv = inf, and 0 * inf at t = ta is NaN:
 * NaN goes to 0 (key a), as every s <= 0 does. */
static inline float amx__cparam(float t, float ta, float inv)
{
    float s = (t - ta) * inv;
    return s > 0.0f ? (s < 1.0f ? s : 1.0f) : 0.0f;
}

#if AMX__SIMD
/* amx__cparam of 4 lanes (t - ta) inv, the same comparisons: s > 0 ? (s < 1 ? s : 1) : 0. */
static inline amx__v4 amx__cparam4(amx__v4 t, amx__v4 ta, amx__v4 inv)
{
    amx__v4 s = amx__v4_mul(amx__v4_sub(t, ta), inv), one = amx__v4_set1(1.0f);
    amx__v4 below = amx__v4_lt(s, one);
    amx__v4 s1 = amx__v4_xor(amx__v4_and(below, s), amx__v4_andnot(below, one)); /* disjoint: an or */
    return amx__v4_and(amx__v4_gt(s, amx__v4_zero()), s1);
}
#endif

/* Rotation interpolation of compressed clips: the kernels' fast slerp
 * (amx__kernel_slerp, kernel_quat.h: within 2e-6 rad of slerp at any angle;
 * keys up to 36 degrees apart take its corrected nlerp, farther ones halve
 * the arc first), a itself at s = 0. The builder measures its errors with
 * this same function. */
static inline amx_quat amx__cslerp(const float *a, const float *b, float s)
{
    amx_quat qa = {a[0], a[1], a[2], a[3]};
    return s == 0.0f ? qa : amx__kernel_slerp_at(a, b, s);
}

/* The interpolation of the sampler between decoded keys a and b at s in
 * [0, 1] (rotations: amx__cslerp; vectors: a + (b - a) s). */
static inline void amx__cinterp(uint8_t channel, const float *a, const float *b, float s, float *out)
{
    if (channel == AMX__CC_ROT) {
        amx_quat q = amx__cslerp(a, b, s);
        out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
        return;
    }
    for (int j = 0; j < 3; j++)
        out[j] = a[j] + (b[j] - a[j]) * s;
    out[3] = 0.0f;
}

/* ---- the block ---- */

/* Offsets of a clip's arrays in its block (after the struct) and its size. */
typedef struct amx__clayout {
    size_t channels, refs, consts, times, rests, frames, stream, size;
} amx__clayout;

/* Layout for the given counts (times: frames of a time table, 0 for a
 * uniform grid; listed: keys with a frame number); false on overflow. */
bool amx__clayout_compute(uint32_t channels, uint32_t rots, uint32_t consts, uint32_t times, uint32_t rests,
                          uint64_t listed, size_t stream_bytes, amx__clayout *out);
/* Writable views of a block's arrays (for the builder and the loader). */
typedef struct amx__cblock {
    amx__cchannel *channels;
    amx_quat *refs;
    amx__cconst *consts;
    float *times;          /* NULL for a uniform grid */
    uint16_t *rests, *frames;
    unsigned char *stream;
} amx__cblock;

/* Points the clip's arrays (and *out) into its block, which starts with the
 * clip; table: the clip has a time table. */
void amx__clayout_apply(amx_compressed_clip *clip, const amx__clayout *l, bool table, amx__cblock *out);

/* CRC-32 of the skeleton's bone names and parents (a clip's binding). */
uint32_t amx__cskeleton_fingerprint(const amx_skeleton *s);

/* ---- double-precision model space (compress_error.c), for the build and the report ---- */

/* Model-space frame of a joint: 3x4 matrix (column-major, as amx_mat34) and
 * the product of local rotations. */
typedef struct amx__cmodel {
    double m[12];
    amx__dquat q;
} amx__cmodel;

/* Local values of one bone. */
typedef struct amx__clocal {
    amx_vec3 pos;
    amx_quat rot;
    amx_vec3 scale;
} amx__clocal;

/* Bone b's model frame from its local values, its parent's model frame
 * (NULL for a root) and its parent's local scale (used when the bone does
 * not inherit scale). skeleton.h's formulas in double. */
void amx__cmodel_compute(const amx_bone_desc *bone, const amx__clocal *local, const amx__cmodel *parent,
                         const amx_vec3 *parent_scale, amx__cmodel *out);

/* Errors of a model frame against the reference: origin distance, largest tip
 * distance (tips at d along the normalised axes) and rotation angle (rad). */
typedef struct amx__cerror {
    double origin, tip, angle;
} amx__cerror;
void amx__cmodel_error(const amx__cmodel *ref, const amx__cmodel *got, double tip_distance, amx__cerror *out);

/* Resolved options: defaults applied, lengths in model units, angles in radians. */
typedef struct amx__coptions {
    double units_per_mm;
    double tol_pos, tol_rot, tip;
    double tol_mm, tol_deg; /* the tolerances as given (defaults applied) */
    double sample_rate; /* 0: automatic */
    bool no_reduction;
} amx__coptions;

/* Checks and resolves options (NULL = defaults). */
amx_result amx__coptions_resolve(const amx_compress_options *o, amx__coptions *out, amx_error *err);

/* Bone b, channel c's track of the animation (NULL when absent). AMX_ERR_LIMIT
 * (name too long), AMX_ERR_TYPE_MISMATCH. */
amx_result amx__cfind_track(const amx_skeleton *s, const amx_animation *a, const char *prefix, uint32_t b, int c,
                            const amx_track **out, amx_error *err);

/* Source value of a bound channel at time t (rest when track is NULL or fails). */
void amx__csource_value(const amx_bone_desc *bone, int c, const amx_track *track, float t, float *v);

#endif /* AMX_COMPRESS_INTERNAL_H */
