/* CRC-32 (zlib's), slice-by-8: eight bytes per step through eight tables that
 * are built on the stack at each call (a few microseconds; no global state). */

#include "io/binary_internal.h"

#define CRC32_POLY 0xEDB88320u /* x^32 + x^26 + ... + 1, bit-reflected */

/* t[0][b] = CRC of the byte b; t[k][b] = CRC of b followed by k zero bytes. */
static void build_tables(uint32_t t[8][256])
{
    for (uint32_t b = 0; b < 256; b++) {
        uint32_t c = b;
        for (int bit = 0; bit < 8; bit++)
            c = (c & 1u) ? CRC32_POLY ^ (c >> 1) : c >> 1;
        t[0][b] = c;
    }
    for (uint32_t b = 0; b < 256; b++)
        for (int k = 1; k < 8; k++)
            t[k][b] = (t[k - 1][b] >> 8) ^ t[0][t[k - 1][b] & 0xFFu];
}

static uint32_t load_le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

uint32_t amx__crc32(uint32_t crc, const void *data, size_t size)
{
    uint32_t t[8][256];
    const unsigned char *p = (const unsigned char *)data;
    uint32_t c = ~crc;
    build_tables(t);
    for (; size >= 8; p += 8, size -= 8) {
        uint32_t lo = load_le32(p) ^ c, hi = load_le32(p + 4);
        c = t[7][lo & 0xFFu] ^ t[6][(lo >> 8) & 0xFFu] ^ t[5][(lo >> 16) & 0xFFu] ^ t[4][lo >> 24] ^
            t[3][hi & 0xFFu] ^ t[2][(hi >> 8) & 0xFFu] ^ t[1][(hi >> 16) & 0xFFu] ^ t[0][hi >> 24];
    }
    for (; size > 0; p++, size--)
        c = (c >> 8) ^ t[0][(c ^ *p) & 0xFFu];
    return ~c;
}
