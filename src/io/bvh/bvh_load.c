/* Public entry points of the BVH importer: argument checks, options, the
 * three stages (hierarchy, motion, asset) and file loading. */
#include <string.h>

#include "animix/bvh.h"
#include "animix/skeleton.h"
#include "animix/track.h"
#include "bvh_internal.h"
#include "io/file_internal.h"
#include "internal.h"

#define BVH_DEFAULT_MAX_JOINTS 1024u
#define BVH_DEFAULT_MAX_FRAMES (1u << 22)

/* Options with 0 replaced by the defaults and clamped to what skeletons and
 * tracks accept. */
static void effective_limits(const amx_bvh_options *options, uint32_t *max_joints, uint32_t *max_frames)
{
    *max_joints = options && options->max_joints ? options->max_joints : BVH_DEFAULT_MAX_JOINTS;
    *max_frames = options && options->max_frames ? options->max_frames : BVH_DEFAULT_MAX_FRAMES;
    if (*max_joints > AMX_SKELETON_MAX_BONES)
        *max_joints = AMX_SKELETON_MAX_BONES;
    if (*max_frames > AMX_TRACK_MAX_KEYS)
        *max_frames = AMX_TRACK_MAX_KEYS;
}

amx_result amx_bvh_load(const void *data, size_t size, const char *name, const amx_bvh_options *options,
                        const amx_allocator *allocator, amx_asset **out, amx_error *err)
{
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "bvh: allocator needs both alloc and free");
    if (!out || (!data && size) || !name || !name[0])
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "bvh: %s", !out ? "no output" : !name || !name[0] ? "no name" : "no data");
    uint32_t max_joints = 0, max_frames = 0;
    effective_limits(options, &max_joints, &max_frames);

    bvh_document doc;
    amx__bvh_document_init(&doc, &a, max_joints, max_frames);
    bvh_lexer lx;
    amx__bvh_lexer_init(&lx, data, size);
    amx_result r = amx__bvh_parse_hierarchy(&doc, &lx, err);
    if (r == AMX_OK)
        r = amx__bvh_parse_motion(&doc, &lx, err);
    if (r == AMX_OK)
        r = amx__bvh_build_asset(&doc, name, out, err);
    amx__bvh_document_free(&doc);
    return r;
}

amx_result amx_bvh_load_file(const char *path, const amx_bvh_options *options, const amx_allocator *allocator,
                             amx_asset **out, amx_error *err)
{
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "bvh: allocator needs both alloc and free");
    if (!path || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "bvh: %s", path ? "no output" : "no path");
    const char *stem = NULL;
    size_t stem_len = 0;
    amx__path_stem(path, &stem, &stem_len);
    if (stem_len == 0)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "%s: no file name to name the animation", path);
    char *name = (char *)amx__alloc(&a, stem_len + 1, 1);
    if (!name)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s: out of memory", path);
    memcpy(name, stem, stem_len);
    name[stem_len] = '\0';

    amx_buffer buffer;
    memset(&buffer, 0, sizeof buffer);
    amx_error inner;
    amx_result r = amx_read_file(path, 0, &a, &buffer, err);
    if (r == AMX_OK) {
        r = amx_bvh_load(buffer.data, buffer.size, name, options, &a, out, &inner);
        if (r != AMX_OK)
            amx__fail(err, r, "%s: %s", path, inner.message);
    }
    amx_buffer_free(&buffer);
    amx__free(&a, name, stem_len + 1);
    return r;
}
