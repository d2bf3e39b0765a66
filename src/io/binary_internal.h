/* Constants of the binary .amx format shared by its reader and writer
 * (docs/format.md is the specification), and the CRC-32. Not installed. */
#ifndef AMX_BINARY_INTERNAL_H
#define AMX_BINARY_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

/* Header: magic[4] "AMX\0", u32 version, u64 file size, u32 CRC-32 of bytes
 * [AMX__BIN_CRC_FROM, file size), u32 flags (0). */
#define AMX__BIN_MAGIC "AMX"       /* with its NUL: 4 bytes */
#define AMX__BIN_OFFSET_VERSION 4u
#define AMX__BIN_OFFSET_SIZE 8u
#define AMX__BIN_OFFSET_CRC 16u
#define AMX__BIN_CRC_FROM 20u      /* the CRC covers every byte after its own field */

/* Track flags byte. */
enum {
    AMX__TRACK_FLAG_LOOP = 0x01u,
    AMX__TRACK_FLAG_RANGE = 0x02u,    /* explicit range: two f32 follow the key count */
    AMX__TRACK_FLAG_TANGENTS = 0x04u, /* BEZIER: in and out tangent arrays */
    AMX__TRACK_FLAG_STEP = 0x08u,     /* BEZIER: step flags */
    AMX__TRACK_FLAG_TCB = 0x10u,      /* TCB: per-key parameters */
    AMX__TRACK_FLAGS_ALL = 0x1Fu
};

/* Animation flags byte. */
enum { AMX__ANIMATION_FLAG_MIN_END = 0x01u, AMX__ANIMATION_FLAGS_ALL = 0x01u };

/* Bone flags byte. */
enum { AMX__BONE_FLAG_NO_INHERIT_SCALE = 0x01u, AMX__BONE_FLAGS_ALL = 0x01u };

/* Bytes of one bone record besides its name: parent, pos, rot, scale, pivot,
 * inverse bind, LOD distance (all 4 bytes) and the flags byte. */
#define AMX__BIN_BONE_BYTES (4u * (1u + 3u + 4u + 3u + 3u + 12u + 1u) + 1u)

/* CRC-32 (ISO-HDLC, as zlib's crc32: reflected polynomial 0xEDB88320, initial
 * value and final xor 0xFFFFFFFF) of data[size], continuing from crc (0 to
 * start): amx__crc32(0, "123456789", 9) == 0xCBF43926. */
uint32_t amx__crc32(uint32_t crc, const void *data, size_t size);

#endif /* AMX_BINARY_INTERNAL_H */
