/* Little-endian byte cursors for the binary format: a reader that knows how
 * many bytes remain (every read is checked, nothing is ever cast over the
 * bytes) and a writer that counts bytes when it has no buffer, so one
 * serialisation function both measures and writes. Not installed. */
#ifndef AMX_BYTE_CURSOR_H
#define AMX_BYTE_CURSOR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* True on little-endian hosts (folded to a constant by compilers). Arrays of
 * 32-bit words are then copied with memcpy instead of word by word. */
static inline bool amx__host_little_endian(void)
{
    const uint32_t one = 1u;
    unsigned char first;
    memcpy(&first, &one, 1);
    return first == 1u;
}

/* ---- reading ---- */

typedef struct amx__cursor {
    const unsigned char *p; /* next byte */
    size_t left;            /* bytes from p to the end */
} amx__cursor;

/* Skips n bytes, or copies them to dst when dst is non-NULL; false (cursor
 * unchanged) when fewer than n bytes remain. */
static inline bool amx__cur_bytes(amx__cursor *c, void *dst, size_t n)
{
    if (n > c->left)
        return false;
    if (dst && n > 0)
        memcpy(dst, c->p, n);
    c->p += n;
    c->left -= n;
    return true;
}

static inline uint32_t amx__le32(const unsigned char *b)
{
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static inline bool amx__cur_u8(amx__cursor *c, uint8_t *out) { return amx__cur_bytes(c, out, 1); }

static inline bool amx__cur_u32(amx__cursor *c, uint32_t *out)
{
    if (c->left < 4)
        return false;
    *out = amx__le32(c->p);
    c->p += 4;
    c->left -= 4;
    return true;
}

static inline bool amx__cur_u64(amx__cursor *c, uint64_t *out)
{
    uint32_t lo, hi;
    if (c->left < 8)
        return false;
    amx__cur_u32(c, &lo);
    amx__cur_u32(c, &hi);
    *out = (uint64_t)hi << 32 | lo;
    return true;
}

static inline bool amx__cur_i32(amx__cursor *c, int32_t *out)
{
    uint32_t u;
    if (!amx__cur_u32(c, &u))
        return false;
    memcpy(out, &u, 4); /* two's complement bits */
    return true;
}

static inline bool amx__cur_f32(amx__cursor *c, float *out)
{
    uint32_t u;
    if (!amx__cur_u32(c, &u))
        return false;
    memcpy(out, &u, 4); /* IEEE 754 binary32 bits */
    return true;
}

/* count 32-bit words (floats or int32) into the bytes at dst (any object
 * made of such words), or skipped when dst is NULL. */
static inline bool amx__cur_words(amx__cursor *c, void *dst, size_t count)
{
    if (count > c->left / 4)
        return false;
    if (!dst || amx__host_little_endian())
        return amx__cur_bytes(c, dst, count * 4);
    unsigned char *out = (unsigned char *)dst;
    for (size_t i = 0; i < count; i++) {
        uint32_t u = amx__le32(c->p + 4 * i);
        memcpy(out + 4 * i, &u, 4);
    }
    return amx__cur_bytes(c, NULL, count * 4);
}

/* ---- writing ---- */

typedef struct amx__writer {
    unsigned char *p; /* NULL: only count */
    size_t at;        /* bytes written (or counted) so far */
} amx__writer;

static inline void amx__put_bytes(amx__writer *w, const void *src, size_t n)
{
    if (w->p && n > 0)
        memcpy(w->p + w->at, src, n);
    w->at += n;
}

static inline void amx__put_u8(amx__writer *w, uint8_t v) { amx__put_bytes(w, &v, 1); }

static inline void amx__put_u32(amx__writer *w, uint32_t v)
{
    const unsigned char b[4] = {(unsigned char)v, (unsigned char)(v >> 8), (unsigned char)(v >> 16),
                                (unsigned char)(v >> 24)};
    amx__put_bytes(w, b, 4);
}

static inline void amx__put_u64(amx__writer *w, uint64_t v)
{
    amx__put_u32(w, (uint32_t)v);
    amx__put_u32(w, (uint32_t)(v >> 32));
}

static inline void amx__put_i32(amx__writer *w, int32_t v)
{
    uint32_t u;
    memcpy(&u, &v, 4);
    amx__put_u32(w, u);
}

static inline void amx__put_f32(amx__writer *w, float v)
{
    uint32_t u;
    memcpy(&u, &v, 4);
    amx__put_u32(w, u);
}

/* count 32-bit words read from the bytes at src. */
static inline void amx__put_words(amx__writer *w, const void *src, size_t count)
{
    if (!w->p || amx__host_little_endian()) {
        amx__put_bytes(w, src, count * 4);
        return;
    }
    const unsigned char *in = (const unsigned char *)src;
    for (size_t i = 0; i < count; i++) {
        uint32_t u;
        memcpy(&u, in + 4 * i, 4);
        amx__put_u32(w, u);
    }
}

#endif /* AMX_BYTE_CURSOR_H */
