/* Serialised compressed clips (compress.h, docs/format.md "Compressed clips"):
 * little-endian fields written and read one by one through the byte cursors
 * of the binary format (never a struct cast over bytes), a CRC-32 over the
 * body, and every field validated on load so that a loaded clip samples
 * safely whatever the bytes were. */
#include <stdio.h>

#include "compress/compress_internal.h"
#include "io/binary_internal.h"
#include "io/byte_cursor.h"
#include "skeleton/skeleton_internal.h"

static const unsigned char magic[4] = {'A', 'M', 'X', 'C'};
/* magic, version, total size (u64), CRC-32 of the bytes after the header. */
#define HEADER_BYTES 20u
#define FLAG_LOOPS 1u
/* Serialised channel descriptor: min, step, bit offset, first key, key count, bone, 9 bytes. */
#define CHANNEL_BYTES 47u
/* Last byte of a channel descriptor: its flags (version 1: dense only). */
#define CHANNEL_DENSE 1u
#define CHANNEL_STEP 2u
/* Oldest version read (version 1 has no step channels). */
#define OLDEST_VERSION 1u

uint32_t amx__cskeleton_fingerprint(const amx_skeleton *s)
{
    uint32_t crc = 0;
    for (uint32_t b = 0; b < s->bone_count; b++) {
        const char *name = s->bones[b].name;
        unsigned char parent[4];
        uint32_t p = (uint32_t)s->bones[b].parent;
        for (int k = 0; k < 4; k++)
            parent[k] = (unsigned char)(p >> (8 * k));
        crc = amx__crc32(crc, name, strlen(name) + 1u);
        crc = amx__crc32(crc, parent, sizeof parent);
    }
    return crc;
}

/* ---- writing ---- */

static void put_f32(amx__writer *w, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    amx__put_u32(w, u);
}

static void put_u16(amx__writer *w, uint16_t v)
{
    const unsigned char b[2] = {(unsigned char)v, (unsigned char)(v >> 8)};
    amx__put_bytes(w, b, 2);
}

static uint64_t listed_keys(const amx_compressed_clip *c)
{
    uint64_t n = 0;
    for (uint32_t i = 0; i < c->channel_count; i++)
        n += c->channels[i].dense ? 0u : c->channels[i].key_count;
    return n;
}

/* The body (everything after the header). */
static void write_body(const amx_compressed_clip *c, amx__writer *w)
{
    uint64_t delta_bits;
    memcpy(&delta_bits, &c->delta, sizeof delta_bits);
    amx__put_u32(w, amx__cskeleton_fingerprint(c->skeleton));
    amx__put_u32(w, c->bone_count);
    amx__put_u32(w, c->frame_count);
    put_f32(w, c->begin);
    put_f32(w, c->end);
    amx__put_u64(w, delta_bits);
    amx__put_u32(w, c->loops ? FLAG_LOOPS : 0u);
    const uint32_t counts[8] = {c->channel_count, c->rot_count, c->const_count, c->rest_counts[0],
                                c->rest_counts[1], c->rest_counts[2], c->raw_count, (uint32_t)c->stream_bytes};
    for (int k = 0; k < 8; k++)
        amx__put_u32(w, counts[k]);
    amx__put_u64(w, c->source_keys);
    amx__put_u64(w, c->stored_keys);
    for (uint32_t i = 0; i < c->channel_count; i++) {
        const amx__cchannel *ch = &c->channels[i];
        for (int k = 0; k < 3; k++)
            put_f32(w, ch->min[k]);
        for (int k = 0; k < 3; k++)
            put_f32(w, ch->step[k]);
        amx__put_u32(w, ch->bit_offset);
        amx__put_u32(w, ch->first_key);
        amx__put_u32(w, ch->key_count);
        put_u16(w, ch->bone);
        const uint8_t flags = (uint8_t)((ch->dense ? CHANNEL_DENSE : 0u) | (ch->hold ? CHANNEL_STEP : 0u));
        const uint8_t bytes[9] = {ch->channel, ch->mode,       ch->bits[0],    ch->bits[1], ch->bits[2],
                                  ch->bits[3], ch->key_bits, ch->components, flags};
        amx__put_bytes(w, bytes, sizeof bytes);
    }
    for (uint32_t i = 0; i < c->rot_count; i++) {
        put_f32(w, c->refs[i].x), put_f32(w, c->refs[i].y), put_f32(w, c->refs[i].z);
        put_f32(w, c->refs[i].w);
    }
    for (uint32_t i = 0; i < c->const_count; i++) {
        for (int k = 0; k < 4; k++)
            put_f32(w, c->consts[i].v[k]);
        amx__put_u32(w, c->consts[i].channel);
    }
    for (uint32_t f = 0; c->times && f < c->frame_count; f++)
        put_f32(w, c->times[f]);
    for (uint32_t i = 0; i < c->rest_count; i++)
        put_u16(w, c->rests[i]);
    for (uint64_t k = 0, n = listed_keys(c); k < n; k++)
        put_u16(w, c->key_frames[k]);
    amx__put_bytes(w, c->stream, c->stream_bytes);
}

amx_result amx_compressed_clip_save(const amx_compressed_clip *clip, const amx_allocator *allocator,
                                    amx_buffer *out, amx_error *err)
{
    amx_allocator alloc;
    if (!clip || !out || !amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_compressed_clip_save: NULL argument");
    amx__writer count = {NULL, 0};
    write_body(clip, &count);
    size_t total;
    if (!amx__size_mad(1, count.at, HEADER_BYTES, &total))
        return amx__fail(err, AMX_ERR_LIMIT, "amx_compressed_clip_save: size overflow");
    unsigned char *data = (unsigned char *)amx__alloc(&alloc, total, 16);
    if (!data)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_compressed_clip_save: out of memory");
    amx__writer body = {data + HEADER_BYTES, 0};
    write_body(clip, &body);
    amx__writer head = {data, 0};
    amx__put_bytes(&head, magic, sizeof magic);
    amx__put_u32(&head, AMX_COMPRESSED_FORMAT_VERSION);
    amx__put_u64(&head, (uint64_t)total);
    amx__put_u32(&head, amx__crc32(0, data + HEADER_BYTES, total - HEADER_BYTES));
    out->data = data;
    out->size = total;
    out->capacity = total;
    out->allocator = alloc;
    return AMX_OK;
}

/* ---- reading ---- */

static bool get_u16(amx__cursor *c, uint16_t *out)
{
    unsigned char b[2];
    if (!amx__cur_bytes(c, b, 2))
        return false;
    *out = (uint16_t)(b[0] | b[1] << 8);
    return true;
}

/* Fixed part of the body. */
typedef struct clip_head {
    uint32_t version; /* of the envelope */
    uint32_t fingerprint, bones, frames, flags, counts[8];
    float begin, end;
    double delta;
    uint64_t source_keys, stored_keys;
} clip_head;

static amx_result read_head(amx__cursor *c, clip_head *h, amx_error *err)
{
    uint64_t delta_bits;
    bool ok = amx__cur_u32(c, &h->fingerprint) && amx__cur_u32(c, &h->bones) && amx__cur_u32(c, &h->frames) &&
              amx__cur_f32(c, &h->begin) && amx__cur_f32(c, &h->end) && amx__cur_u64(c, &delta_bits) &&
              amx__cur_u32(c, &h->flags);
    for (int k = 0; k < 8 && ok; k++)
        ok = amx__cur_u32(c, &h->counts[k]);
    ok = ok && amx__cur_u64(c, &h->source_keys) && amx__cur_u64(c, &h->stored_keys);
    if (!ok)
        return amx__fail(err, AMX_ERR_TRUNCATED, "compressed clip: header truncated");
    memcpy(&h->delta, &delta_bits, sizeof h->delta);
    return AMX_OK;
}

static amx_result check_head(const clip_head *h, const amx_skeleton *s, amx_error *err)
{
    uint64_t slots = 3u * (uint64_t)h->bones;
    const uint32_t *n = h->counts; /* channels, rotations, consts, rests x3, raw, stream bytes */
    if (h->bones != s->bone_count || h->fingerprint != amx__cskeleton_fingerprint(s))
        return amx__fail(err, AMX_ERR_INVALID_DATA,
                         "compressed clip: built for another skeleton (%u bones, fingerprint %08x)",
                         (unsigned)h->bones, (unsigned)h->fingerprint);
    if (h->frames < 1u || h->frames > AMX_COMPRESS_MAX_FRAMES || !isfinite(h->begin) || !isfinite(h->end) ||
        h->end < h->begin || !isfinite(h->delta) || h->delta < 0.0 || (h->flags & ~FLAG_LOOPS) != 0u ||
        ((h->flags & FLAG_LOOPS) && !(h->end > h->begin)))
        return amx__fail(err, AMX_ERR_INVALID_DATA, "compressed clip: bad frame grid");
    if ((uint64_t)n[0] + n[2] + n[3] + n[4] + n[5] != slots || n[1] > n[0] || n[6] > n[0] ||
        n[7] < AMX__C_PADDING)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "compressed clip: channel counts do not add up");
    return AMX_OK;
}

static bool finite_n(const float *v, int n)
{
    for (int k = 0; k < n; k++)
        if (!isfinite(v[k]))
            return false;
    return true;
}

static bool unit_quat(const float *v)
{
    float n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
    return finite_n(v, 4) && n2 > 0.99f && n2 < 1.01f;
}

/* Largest magnitude of a decoded vector component: the sampler's
 * interpolation a + (b - a) s between two of them stays finite. */
#define VALUE_LIMIT 1e38f
/* Quantised rotations hold x, y, z of a unit quaternion (1 % slack, as unit_quat). */
#define ROT_COMPONENT_LIMIT 1.01f

/* Every value a quantised channel decodes, min + code * step for codes up to
 * 2^bits - 1 (monotonic in the code, so its two ends), lies within limit. */
static bool quant_range_ok(const amx__cchannel *ch, float limit)
{
    for (unsigned k = 0; k < 3; k++) {
        float top = (float)((UINT32_C(1) << ch->bits[k]) - 1u);
        float lo = ch->min[k], hi = ch->min[k] + top * ch->step[k];
        if (!(fabsf(lo) <= limit && fabsf(hi) <= limit))
            return false;
    }
    return true;
}

/* One channel descriptor read and checked (i: its index). */
static bool read_channel(amx__cursor *c, const clip_head *h, uint32_t i, amx__cchannel *ch)
{
    uint8_t b[9];
    bool ok = true;
    for (int k = 0; k < 3 && ok; k++)
        ok = amx__cur_f32(c, &ch->min[k]);
    for (int k = 0; k < 3 && ok; k++)
        ok = amx__cur_f32(c, &ch->step[k]);
    ok = ok && amx__cur_u32(c, &ch->bit_offset) && amx__cur_u32(c, &ch->first_key) &&
         amx__cur_u32(c, &ch->key_count) && get_u16(c, &ch->bone) && amx__cur_bytes(c, b, sizeof b);
    if (!ok)
        return false;
    uint8_t known = h->version >= 2u ? CHANNEL_DENSE | CHANNEL_STEP : CHANNEL_DENSE;
    if (b[8] & ~known)
        return false;
    ch->channel = b[0], ch->mode = b[1], ch->key_bits = b[6], ch->components = b[7];
    ch->dense = (uint8_t)(b[8] & CHANNEL_DENSE), ch->hold = (uint8_t)((b[8] & CHANNEL_STEP) != 0u);
    memcpy(ch->bits, &b[2], 4);
    bool rot = i < h->counts[1];
    unsigned sum = 0, want = ch->mode == AMX__CM_RAW ? AMX__C_RAW_BITS : AMX__C_MAX_BITS;
    unsigned comps = ch->mode == AMX__CM_RAW && rot ? 4u : 3u;
    for (unsigned k = 0; k < 4; k++) {
        bool used = k < comps;
        if ((used && (ch->mode == AMX__CM_RAW ? ch->bits[k] != want : ch->bits[k] > want)) ||
            (!used && ch->bits[k] != 0))
            return false;
        sum += ch->bits[k];
    }
    return ch->bone < h->bones && ch->channel < 3u && (ch->channel == AMX__CC_ROT) == rot &&
           ch->mode <= AMX__CM_RAW && ch->components == comps && ch->key_bits == sum &&
           ch->key_count >= 2u && ch->key_count <= h->frames && (!ch->dense || ch->key_count == h->frames) &&
           finite_n(ch->min, 3) && finite_n(ch->step, 3) &&
           (ch->mode == AMX__CM_RAW || quant_range_ok(ch, rot ? ROT_COMPONENT_LIMIT : VALUE_LIMIT));
}

/* Key frames, stream ranges and every channel's bounds against the arrays. */
static bool check_keys(const amx_compressed_clip *clip, uint64_t listed)
{
    uint64_t stored = 0, stream_bits = (uint64_t)(clip->stream_bytes - AMX__C_PADDING) * 8u;
    for (uint32_t i = 0; i < clip->channel_count; i++) {
        const amx__cchannel *ch = &clip->channels[i];
        stored += ch->key_count;
        if ((uint64_t)ch->bit_offset + (uint64_t)ch->key_count * ch->key_bits > stream_bits)
            return false;
        if (ch->dense)
            continue;
        if ((uint64_t)ch->first_key + ch->key_count > listed)
            return false;
        const uint16_t *f = clip->key_frames + ch->first_key;
        if (f[0] != 0u || f[ch->key_count - 1u] != clip->frame_count - 1u)
            return false;
        for (uint32_t k = 1; k < ch->key_count; k++)
            if (f[k] <= f[k - 1u])
                return false;
    }
    return stored == clip->stored_keys;
}

/* The keys of the raw channels (float bits in the stream; after check_keys):
 * unit rotations as the reference ones, vectors within VALUE_LIMIT. */
static bool check_raw(const amx_compressed_clip *clip)
{
    for (uint32_t i = 0; i < clip->channel_count; i++) {
        const amx__cchannel *ch = &clip->channels[i];
        for (uint32_t k = 0; ch->mode == AMX__CM_RAW && k < ch->key_count; k++) {
            float v[4];
            amx__cdecode(clip, i, k, v);
            bool ok = i < clip->rot_count ? unit_quat(v)
                                          : fabsf(v[0]) <= VALUE_LIMIT && fabsf(v[1]) <= VALUE_LIMIT &&
                                                fabsf(v[2]) <= VALUE_LIMIT;
            if (!ok)
                return false;
        }
    }
    return true;
}

static bool check_times(const amx_compressed_clip *c)
{
    if (!c->times)
        return c->delta > 0.0 || c->frame_count == 1u;
    if (c->times[0] != c->begin || c->times[c->frame_count - 1u] != c->end)
        return false;
    for (uint32_t f = 1; f < c->frame_count; f++)
        if (!isfinite(c->times[f]) || !(c->times[f] > c->times[f - 1u]))
            return false;
    return true;
}

/* Every channel index taken exactly once (animated, constant or rest). */
static bool check_coverage(const amx_compressed_clip *c, uint8_t *seen)
{
    memset(seen, 0, 3u * (size_t)c->bone_count);
    for (uint32_t i = 0; i < c->channel_count; i++)
        seen[3u * c->channels[i].bone + c->channels[i].channel]++;
    for (uint32_t i = 0; i < c->const_count; i++) {
        if (c->consts[i].channel >= 3u * c->bone_count || !finite_n(c->consts[i].v, 4) ||
            (c->consts[i].channel % 3u == AMX__CC_ROT && !unit_quat(c->consts[i].v)))
            return false;
        seen[c->consts[i].channel]++;
    }
    const uint16_t *r = c->rests;
    for (uint32_t kind = 0; kind < 3; kind++)
        for (uint32_t i = 0; i < c->rest_counts[kind]; i++, r++) {
            if (*r >= c->bone_count)
                return false;
            seen[3u * *r + kind]++;
        }
    for (size_t i = 0; i < 3u * (size_t)c->bone_count; i++)
        if (seen[i] != 1u)
            return false;
    return true;
}

/* The arrays after the fixed part, into the clip's block. */
static bool read_arrays(amx__cursor *c, const clip_head *h, amx_compressed_clip *clip, const amx__cblock *b,
                        uint64_t listed)
{
    for (uint32_t i = 0; i < clip->channel_count; i++)
        if (!read_channel(c, h, i, &b->channels[i]))
            return false;
    for (uint32_t i = 0; i < clip->rot_count; i++) {
        float q[4];
        for (int k = 0; k < 4; k++)
            if (!amx__cur_f32(c, &q[k]))
                return false;
        if (!unit_quat(q))
            return false;
        b->refs[i] = amx_quat_make(q[0], q[1], q[2], q[3]);
    }
    for (uint32_t i = 0; i < clip->const_count; i++) {
        for (int k = 0; k < 4; k++)
            if (!amx__cur_f32(c, &b->consts[i].v[k]))
                return false;
        if (!amx__cur_u32(c, &b->consts[i].channel))
            return false;
    }
    for (uint32_t f = 0; b->times && f < clip->frame_count; f++)
        if (!amx__cur_f32(c, &b->times[f]))
            return false;
    for (uint32_t i = 0; i < clip->rest_count; i++)
        if (!get_u16(c, &b->rests[i]))
            return false;
    for (uint64_t k = 0; k < listed; k++)
        if (!get_u16(c, &b->frames[k]))
            return false;
    return amx__cur_bytes(c, b->stream, clip->stream_bytes);
}

/* Keys with a frame number, from the descriptors (read before the arrays' sizes are known). */
static bool peek_listed(amx__cursor c, const clip_head *h, uint64_t *listed)
{
    *listed = 0;
    for (uint32_t i = 0; i < h->counts[0]; i++) {
        amx__cchannel ch;
        memset(&ch, 0, sizeof ch);
        if (!read_channel(&c, h, i, &ch))
            return false;
        *listed += ch.dense ? 0u : ch.key_count;
    }
    return true;
}

static amx_result check_envelope(const unsigned char *p, size_t size, uint32_t *version_out, amx_error *err)
{
    if (size < HEADER_BYTES)
        return amx__fail(err, AMX_ERR_TRUNCATED, "compressed clip: %zu bytes, shorter than its header", size);
    if (memcmp(p, magic, sizeof magic) != 0)
        return amx__fail(err, AMX_ERR_BAD_MAGIC, "compressed clip: not an AMXC block");
    uint32_t version = amx__le32(p + 4), crc = amx__le32(p + 16);
    uint64_t total = (uint64_t)amx__le32(p + 8) | (uint64_t)amx__le32(p + 12) << 32;
    if (version < OLDEST_VERSION || version > AMX_COMPRESSED_FORMAT_VERSION)
        return amx__fail(err, AMX_ERR_BAD_VERSION,
                         "compressed clip: format version %u (this library reads %u to %u)", (unsigned)version,
                         (unsigned)OLDEST_VERSION, (unsigned)AMX_COMPRESSED_FORMAT_VERSION);
    if (total > size)
        return amx__fail(err, AMX_ERR_TRUNCATED, "compressed clip: %llu bytes announced, %zu given",
                         (unsigned long long)total, size);
    if (total != size)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "compressed clip: %llu bytes announced, %zu given",
                         (unsigned long long)total, size);
    if (amx__crc32(0, p + HEADER_BYTES, size - HEADER_BYTES) != crc)
        return amx__fail(err, AMX_ERR_CHECKSUM, "compressed clip: checksum mismatch");
    *version_out = version;
    return AMX_OK;
}

/* Allocates and fills the clip from the validated header; *out on success. */
static amx_result load_body(amx__cursor *c, const clip_head *h, const amx_skeleton *s, const amx_allocator *alloc,
                            amx_compressed_clip **out, amx_error *err)
{
    uint64_t listed;
    amx__clayout l;
    bool table = h->delta == 0.0 && h->frames > 1u;
    if (!peek_listed(*c, h, &listed))
        return amx__fail(err, AMX_ERR_INVALID_DATA, "compressed clip: bad channel descriptor");
    /* The arrays' bytes as the counts announce them, before allocating for them. */
    uint64_t rests = (uint64_t)h->counts[3] + h->counts[4] + h->counts[5];
    uint64_t announced = CHANNEL_BYTES * (uint64_t)h->counts[0] + 16u * (uint64_t)h->counts[1] +
                         20u * (uint64_t)h->counts[2] + (table ? 4u * (uint64_t)h->frames : 0u) + 2u * rests +
                         2u * listed + h->counts[7];
    if (announced != (uint64_t)c->left)
        return amx__fail(err, AMX_ERR_INVALID_DATA,
                         "compressed clip: the counts announce %llu bytes of arrays, %zu follow",
                         (unsigned long long)announced, c->left);
    if (!amx__clayout_compute(h->counts[0], h->counts[1], h->counts[2], table ? h->frames : 0u, (uint32_t)rests,
                              listed, h->counts[7], &l))
        return amx__fail(err, AMX_ERR_LIMIT, "compressed clip: size overflow");
    unsigned char *block = (unsigned char *)amx__calloc(alloc, l.size, _Alignof(max_align_t));
    uint8_t *seen = (uint8_t *)amx__alloc(alloc, 3u * (size_t)h->bones, 1);
    if (!block || !seen) {
        amx__free(alloc, block, l.size), amx__free(alloc, seen, 3u * (size_t)h->bones);
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "compressed clip: out of memory");
    }
    amx_compressed_clip *clip = (amx_compressed_clip *)(void *)block;
    clip->allocator = *alloc, clip->size = l.size, clip->skeleton = s, clip->bone_count = h->bones;
    clip->frame_count = h->frames, clip->begin = h->begin, clip->end = h->end, clip->delta = h->delta;
    clip->loops = (h->flags & FLAG_LOOPS) != 0u;
    clip->channel_count = h->counts[0], clip->rot_count = h->counts[1], clip->const_count = h->counts[2];
    clip->rest_count = h->counts[3] + h->counts[4] + h->counts[5], clip->raw_count = h->counts[6];
    memcpy(clip->rest_counts, &h->counts[3], sizeof clip->rest_counts);
    clip->stream_bytes = h->counts[7], clip->source_keys = h->source_keys, clip->stored_keys = h->stored_keys;
    amx__cblock b;
    amx__clayout_apply(clip, &l, table, &b);
    bool ok = read_arrays(c, h, clip, &b, listed) && c->left == 0 && check_times(clip) &&
              check_keys(clip, listed) && check_raw(clip) && check_coverage(clip, seen);
    uint32_t raw = 0;
    for (uint32_t i = 0; ok && i < clip->channel_count; i++)
        raw += clip->channels[i].mode == AMX__CM_RAW;
    amx__free(alloc, seen, 3u * (size_t)h->bones);
    if (!ok || raw != clip->raw_count) {
        amx__free(alloc, block, l.size);
        return amx__fail(err, AMX_ERR_INVALID_DATA, "compressed clip: inconsistent arrays");
    }
    *out = clip;
    return AMX_OK;
}

amx_result amx_compressed_clip_load(const void *data, size_t size, const amx_skeleton *skeleton,
                                    const amx_allocator *allocator, amx_compressed_clip **out, amx_error *err)
{
    amx_allocator alloc;
    if (!data || !skeleton || !out || !amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_compressed_clip_load: NULL argument");
    const unsigned char *p = (const unsigned char *)data;
    uint32_t version = 0;
    amx_result r = check_envelope(p, size, &version, err);
    if (r != AMX_OK)
        return r;
    amx__cursor c = {p + HEADER_BYTES, size - HEADER_BYTES};
    clip_head h;
    memset(&h, 0, sizeof h);
    h.version = version;
    if ((r = read_head(&c, &h, err)) != AMX_OK || (r = check_head(&h, skeleton, err)) != AMX_OK)
        return r;
    return load_body(&c, &h, skeleton, &alloc, out, err);
}
