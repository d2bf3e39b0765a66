/* Internal two-step creation of assets, shared by amx_asset_create and the
 * binary loader (which builds the asset inside the file's one block). Not
 * installed. */
#ifndef AMX_ASSET_INTERNAL_H
#define AMX_ASSET_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/asset.h"
#include "internal.h"

/* Offsets of the skeleton pointers, name pointers and name bytes, and the size. */
typedef struct amx__asset_layout {
    size_t skeletons, names, strings, size;
} amx__asset_layout;

/* Every check of amx_asset_create on desc (AMX_ERR_INVALID_ARGUMENT, AMX_ERR_DUPLICATE_NAME
 * naming the first name an in-order scan finds again). scratch: desc->skeleton_count
 * entries (NULL when 0). O(n log n). */
amx_result amx__asset_validate(const amx_asset_desc *desc, amx__name_ref *scratch, amx_error *err);
/* name_bytes: every skeleton name with its NUL. False on overflow. */
bool amx__asset_layout_compute(uint32_t skeleton_count, size_t name_bytes, amx__asset_layout *out);
/* Builds the asset in mem (layout->size bytes aligned to max_align_t) from a
 * validated desc. amx_asset_free will free `block` (block_size bytes) with
 * allocator: mem itself after amx_asset_create, the file's block after a load. */
amx_asset *amx__asset_build_at(void *mem, const amx_asset_desc *desc, const amx__asset_layout *layout,
                               const amx_allocator *allocator, void *block, size_t block_size);

#endif /* AMX_ASSET_INTERNAL_H */
