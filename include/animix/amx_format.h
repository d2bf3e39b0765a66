/* animix/amx_format.h - the native binary format (.amx): saving and loading assets.
 *
 * A .amx file holds one amx_asset: its animation set (animations, tracks of
 * every kind and type, weight templates) and its named skeletons. The layout
 * is specified in docs/format.md: little-endian, packed, a magic "AMX\0", a
 * format version (AMX_BINARY_FORMAT_VERSION, independent of the library
 * version), the total size and a CRC-32.
 *
 * Round trip: saving is deterministic, saving a loaded file gives back the
 * same bytes, and a loaded track evaluates bit-identically to the one saved.
 *
 * Loading trusts nothing: the header, the size and the CRC are checked first,
 * then every count against the bytes that remain, all before anything is
 * allocated; the content then passes the same validation as objects built
 * with the create functions, and must be in the stored (canonical) form the
 * writer produces. The loader makes ONE allocation: the asset and every
 * object it holds live in one block, freed by amx_asset_free (the objects in
 * it are never freed individually). The loaded asset is immutable; share it
 * freely across threads.
 *
 * Part of the core library. Thread-safe; no global state. */
#ifndef AMX_AMX_FORMAT_H
#define AMX_AMX_FORMAT_H

#include "api.h"

#include <stddef.h>

#include "alloc.h"
#include "asset.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The version this library writes and the only one it reads. */
#define AMX_BINARY_FORMAT_VERSION 1u
/* Bytes of the fixed header (magic, version, size, CRC, flags). */
#define AMX_BINARY_HEADER_SIZE 24u

/* Serialises asset into *out: one allocation from allocator (NULL: the C
 * library), owned by the caller (amx_buffer_free). AMX_ERR_INVALID_ARGUMENT
 * (NULL asset or out, half-set allocator), AMX_ERR_LIMIT (a string of 2^32
 * bytes or more), AMX_ERR_OUT_OF_MEMORY. *out untouched on failure. */
AMX_API amx_result amx_asset_save_binary(const amx_asset *asset, const amx_allocator *allocator, amx_buffer *out,
                                         amx_error *err);

/* Loads the .amx file data[size] (any alignment; only read, not kept). On
 * success *out owns a new asset (one allocation from allocator), freed with
 * amx_asset_free. Errors, err naming the object ("animation 2 'run', track
 * 'Hips.pos': key times not strictly increasing at key 17 ..."):
 *   AMX_ERR_INVALID_ARGUMENT  NULL data or out, half-set allocator
 *   AMX_ERR_BAD_MAGIC         not a .amx file
 *   AMX_ERR_BAD_VERSION       another format version
 *   AMX_ERR_TRUNCATED         fewer bytes than the header's size, or a count
 *                             that needs more bytes than remain
 *   AMX_ERR_CHECKSUM          CRC-32 mismatch
 *   AMX_ERR_INVALID_DATA      unknown kinds, types or flag bits, trailing
 *                             bytes, a NUL in a string, bool bytes other than
 *                             0 / 1, names out of order, a wrong channel count,
 *                             data not in stored form (non-unit quaternion,
 *                             zero bone scale, unclamped LOD distance)
 *   AMX_ERR_LIMIT             a count above the library's limits
 *   AMX_ERR_OUT_OF_MEMORY
 *   and every code of amx_track_create, amx_animation_create,
 *   amx_weight_template_create, amx_animation_set_create, amx_skeleton_create
 *   and amx_asset_create, for content they reject.
 * *out untouched and nothing allocated on failure. */
AMX_API amx_result amx_asset_load_binary(const void *data, size_t size, const amx_allocator *allocator, amx_asset **out,
                                         amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_AMX_FORMAT_H */
