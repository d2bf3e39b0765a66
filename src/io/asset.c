/* amx_asset: an animation set plus named skeletons; file and buffer helpers. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/asset.h"
#include "internal.h"

struct amx_asset {
    amx_allocator allocator;
    size_t block_size;
    amx_animation_set *set;
    amx_skeleton **skeletons;  /* [skeleton_count] */
    char **skeleton_names;     /* [skeleton_count] */
    uint32_t skeleton_count;
};

static amx_result check_asset_desc(const amx_asset_desc *desc, amx_error *err)
{
    if (!desc || !desc->set)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: no animation set");
    if (desc->skeleton_count && (!desc->skeletons || !desc->skeleton_names))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: skeleton arrays missing");
    for (uint32_t i = 0; i < desc->skeleton_count; i++) {
        if (!desc->skeletons[i] || !desc->skeleton_names[i] || !desc->skeleton_names[i][0])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: skeleton %u has no object or name", i);
        for (uint32_t j = 0; j < i; j++)
            if (strcmp(desc->skeleton_names[i], desc->skeleton_names[j]) == 0)
                return amx__fail(err, AMX_ERR_DUPLICATE_NAME, "asset: two skeletons named '%s'",
                                 desc->skeleton_names[i]);
    }
    return AMX_OK;
}

/* Size of the block: the struct, the two pointer arrays, the name strings. */
static bool asset_block_size(const amx_asset_desc *desc, size_t *size)
{
    size_t total = sizeof(amx_asset), at;
    for (uint32_t k = 0; k < 2; k++)
        if (!amx__size_carve(&total, (size_t)desc->skeleton_count * sizeof(void *), sizeof(void *), &at))
            return false;
    for (uint32_t i = 0; i < desc->skeleton_count; i++)
        if (!amx__size_carve(&total, strlen(desc->skeleton_names[i]) + 1, 1, &at))
            return false;
    *size = total;
    return true;
}

amx_result amx_asset_create(const amx_asset_desc *desc, const amx_allocator *allocator, amx_asset **out,
                            amx_error *err)
{
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: allocator needs both alloc and free");
    amx_result r = check_asset_desc(desc, err);
    if (r != AMX_OK)
        return r;
    size_t size;
    if (!asset_block_size(desc, &size))
        return amx__fail(err, AMX_ERR_LIMIT, "asset: size overflow");
    unsigned char *block = (unsigned char *)amx__calloc(&a, size, 16);
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "asset: out of memory (%zu bytes)", size);

    amx_asset *asset = (amx_asset *)block;
    size_t offset = sizeof(amx_asset), at = 0;
    size_t n = (size_t)desc->skeleton_count * sizeof(void *);
    amx__size_carve(&offset, n, sizeof(void *), &at);
    asset->skeletons = (amx_skeleton **)(void *)(block + at);
    amx__size_carve(&offset, n, sizeof(void *), &at);
    asset->skeleton_names = (char **)(void *)(block + at);
    for (uint32_t i = 0; i < desc->skeleton_count; i++) {
        size_t len = strlen(desc->skeleton_names[i]) + 1;
        amx__size_carve(&offset, len, 1, &at);
        asset->skeleton_names[i] = (char *)(block + at);
        memcpy(asset->skeleton_names[i], desc->skeleton_names[i], len);
        asset->skeletons[i] = desc->skeletons[i];
    }
    asset->allocator = a;
    asset->block_size = size;
    asset->set = desc->set;
    asset->skeleton_count = desc->skeleton_count;
    *out = asset;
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
    amx__free(&a, asset, asset->block_size);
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

void amx_buffer_free(amx_buffer *buffer)
{
    if (!buffer || !buffer->data)
        return;
    amx_allocator a = buffer->allocator;
    amx__free(&a, buffer->data, buffer->capacity);
    buffer->data = NULL;
    buffer->size = 0;
    buffer->capacity = 0;
}

amx_result amx_read_file(const char *path, size_t max_size, const amx_allocator *allocator, amx_buffer *out,
                         amx_error *err)
{
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "%s: allocator needs both alloc and free", path);
    FILE *f = fopen(path, "rb");
    if (!f)
        return amx__fail(err, AMX_ERR_IO, "%s: %s", path, strerror(errno));
    amx_result r = AMX_OK;
    long end = -1;
    if (fseek(f, 0, SEEK_END) != 0 || (end = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0)
        r = amx__fail(err, AMX_ERR_IO, "%s: cannot determine the size: %s", path, strerror(errno));
    else if (max_size && (unsigned long)end > max_size)
        r = amx__fail(err, AMX_ERR_LIMIT, "%s: %ld bytes, more than the limit of %zu", path, end, max_size);
    size_t size = end > 0 ? (size_t)end : 0;
    /* One spare byte so text readers may NUL-terminate; never counted in size. */
    void *data = r == AMX_OK ? amx__alloc(&a, size + 1, 16) : NULL;
    if (r == AMX_OK && !data)
        r = amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s: out of memory (%zu bytes)", path, size);
    if (r == AMX_OK && size && fread(data, 1, size, f) != size)
        r = amx__fail(err, AMX_ERR_IO, "%s: read error", path);
    fclose(f);
    if (r != AMX_OK) {
        amx__free(&a, data, size + 1);
        return r;
    }
    ((unsigned char *)data)[size] = 0;
    out->data = data;
    out->size = size;
    out->capacity = size + 1;
    out->allocator = a;
    return AMX_OK;
}
