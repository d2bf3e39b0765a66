/* amx_asset: an animation set plus named skeletons. An asset is one block
 * (the struct, the skeleton arrays, the names), or the last object of a
 * loaded .amx file's block, which it then frees. */
#include <stdlib.h>
#include <string.h>

#include "animix/asset.h"
#include "internal.h"
#include "io/asset_internal.h"

struct amx_asset {
    amx_allocator allocator;
    void *block;               /* what amx_asset_free releases: the asset itself, or a loaded file's block */
    size_t block_size;
    amx_animation_set *set;
    amx_skeleton **skeletons;  /* [skeleton_count] */
    char **skeleton_names;     /* [skeleton_count] */
    uint32_t skeleton_count;
};

amx_result amx__asset_validate(const amx_asset_desc *desc, amx__name_ref *scratch, amx_error *err)
{
    if (!desc || !desc->set)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: no animation set");
    if (desc->skeleton_count && (!desc->skeletons || !desc->skeleton_names))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: skeleton arrays missing");
    for (uint32_t i = 0; i < desc->skeleton_count; i++) {
        if (!desc->skeletons[i] || !desc->skeleton_names[i] || !desc->skeleton_names[i][0])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: skeleton %u has no object or name", i);
        scratch[i] = (amx__name_ref){desc->skeleton_names[i], i};
    }
    uint32_t first, second;
    amx__name_refs_sort(scratch, desc->skeleton_count);
    if (amx__name_refs_first_duplicate(scratch, desc->skeleton_count, &first, &second))
        return amx__fail(err, AMX_ERR_DUPLICATE_NAME, "asset: two skeletons named '%s'",
                         desc->skeleton_names[second]);
    return AMX_OK;
}

bool amx__asset_layout_compute(uint32_t skeleton_count, size_t name_bytes, amx__asset_layout *l)
{
    size_t offset = sizeof(amx_asset), pointers;
    if (!amx__size_mad(skeleton_count, sizeof(void *), 0, &pointers) ||
        !amx__size_carve(&offset, pointers, _Alignof(void *), &l->skeletons) ||
        !amx__size_carve(&offset, pointers, _Alignof(void *), &l->names) ||
        !amx__size_carve(&offset, name_bytes, 1, &l->strings))
        return false;
    l->size = offset;
    return true;
}

amx_asset *amx__asset_build_at(void *mem, const amx_asset_desc *desc, const amx__asset_layout *l,
                               const amx_allocator *allocator, void *block, size_t block_size)
{
    unsigned char *at = (unsigned char *)mem;
    amx_asset *asset = (amx_asset *)mem;
    char *strings = (char *)(at + l->strings);
    asset->allocator = *allocator;
    asset->block = block;
    asset->block_size = block_size;
    asset->set = desc->set;
    asset->skeleton_count = desc->skeleton_count;
    asset->skeletons = (amx_skeleton **)(void *)(at + l->skeletons);
    asset->skeleton_names = (char **)(void *)(at + l->names);
    for (uint32_t i = 0; i < desc->skeleton_count; i++) {
        size_t len = strlen(desc->skeleton_names[i]) + 1;
        memcpy(strings, desc->skeleton_names[i], len);
        asset->skeleton_names[i] = strings;
        asset->skeletons[i] = desc->skeletons[i];
        strings += len;
    }
    return asset;
}

/* Bytes of every skeleton name with its NUL; false on overflow. */
static bool name_bytes(const amx_asset_desc *desc, size_t *out)
{
    size_t total = 0;
    for (uint32_t i = 0; i < desc->skeleton_count; i++) {
        size_t len = strlen(desc->skeleton_names[i]) + 1;
        if (len > SIZE_MAX - total)
            return false;
        total += len;
    }
    *out = total;
    return true;
}

amx_result amx_asset_create(const amx_asset_desc *desc, const amx_allocator *allocator, amx_asset **out,
                            amx_error *err)
{
    amx_allocator a;
    amx__asset_layout layout;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: allocator needs both alloc and free");
    if (!desc) /* here, not only in amx__asset_validate, for the analyzer's sake: desc is read below */
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: no animation set");
    size_t scratch_size = 0;
    amx__name_ref *scratch = NULL;
    if (desc->set && desc->skeleton_count > 0 && desc->skeletons && desc->skeleton_names) {
        scratch_size = (size_t)desc->skeleton_count * sizeof *scratch;
        scratch = (amx__name_ref *)amx__alloc(&a, scratch_size, _Alignof(amx__name_ref));
        if (!scratch)
            return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "asset: out of memory (%zu bytes)", scratch_size);
    }
    amx_result r = amx__asset_validate(desc, scratch, err);
    amx__free(&a, scratch, scratch_size);
    if (r != AMX_OK)
        return r;
    size_t names;
    if (!name_bytes(desc, &names) || !amx__asset_layout_compute(desc->skeleton_count, names, &layout))
        return amx__fail(err, AMX_ERR_LIMIT, "asset: size overflow");
    void *block = amx__alloc(&a, layout.size, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "asset: out of memory (%zu bytes)", layout.size);
    *out = amx__asset_build_at(block, desc, &layout, &a, block, layout.size);
    return AMX_OK;
}

void amx_asset_free(amx_asset *asset)
{
    if (!asset)
        return;
    for (uint32_t i = 0; i < asset->skeleton_count; i++)
        amx_skeleton_free(asset->skeletons[i]);
    amx_animation_set_free(asset->set);
    amx_allocator a = asset->allocator;
    amx__free(&a, asset->block, asset->block_size);
}

const amx_animation_set *amx_asset_animation_set(const amx_asset *asset) { return asset->set; }

uint32_t amx_asset_skeleton_count(const amx_asset *asset) { return asset->skeleton_count; }

const amx_skeleton *amx_asset_skeleton(const amx_asset *asset, uint32_t index)
{
    return index < asset->skeleton_count ? asset->skeletons[index] : NULL;
}

const char *amx_asset_skeleton_name(const amx_asset *asset, uint32_t index)
{
    return index < asset->skeleton_count ? asset->skeleton_names[index] : NULL;
}

amx_result amx_asset_find_skeleton(const amx_asset *asset, const char *name, uint32_t *index)
{
    for (uint32_t i = 0; name && i < asset->skeleton_count; i++) {
        if (strcmp(asset->skeleton_names[i], name) == 0) {
            *index = i;
            return AMX_OK;
        }
    }
    return AMX_ERR_NOT_FOUND;
}
