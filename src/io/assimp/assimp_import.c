/* The Assimp importer proper (built when AMX_HAVE_ASSIMP): refuses glTF,
 * imports with Assimp (FBX pivots folded into the nodes, no placeholder
 * skeleton meshes), then builds the skeleton, one animation per aiAnimation,
 * the set and the asset. Assimp's own memory is Assimp's (C++ new), not the
 * user allocator's; everything animix keeps goes through the allocator. */
#if AMX_HAVE_ASSIMP

#include <limits.h>
#include <stdio.h>
#include <string.h>

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/scene.h>

#include "animix/animation_set.h"
#include "animix/assimp.h"
#include "assimp_internal.h"
#include "internal.h"

/* Longest extension passed to Assimp as a hint (it refuses long hints). */
#define AI_HINT_MAX 15u

static char lower_ascii(char c) { return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c; }

/* The extension of a hint given as "fbx", ".fbx" or a path, lower-cased into
 * out (empty when absent or too long). */
static void hint_extension(const char *hint, char out[AI_HINT_MAX + 1])
{
    out[0] = '\0';
    if (!hint)
        return;
    const char *dot = strrchr(hint, '.');
    const char *ext = dot ? dot + 1 : hint;
    size_t n = strlen(ext);
    if (n > AI_HINT_MAX || strchr(ext, '/') || strchr(ext, '\\'))
        return;
    for (size_t i = 0; i < n; i++)
        out[i] = lower_ascii(ext[i]);
    out[n] = '\0';
}

/* glTF by extension, by the GLB magic, or as JSON (the only JSON Assimp reads is glTF). */
static bool is_gltf(const unsigned char *data, size_t size, const char *ext)
{
    if (strcmp(ext, "gltf") == 0 || strcmp(ext, "glb") == 0)
        return true;
    if (size >= 4 && memcmp(data, "glTF", 4) == 0)
        return true;
    for (size_t i = 0; i < size; i++) {
        if (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')
            continue;
        return data[i] == '{';
    }
    return false;
}

/* "<name>", "animation<i>" when unnamed, "<name>#<i>" when an earlier one has it
 * (the earlier names are found through `seen`, names[j] under their hash). */
static void animation_name(const struct aiScene *scene, uint32_t i, char *const *names, const amx__hash_index *seen,
                           char *out, size_t cap)
{
    const struct aiString *name = &scene->mAnimations[i]->mName;
    const int len = (int)amx__assimp_string_length(name);
    if (len == 0)
        snprintf(out, cap, "animation%u", i);
    else
        snprintf(out, cap, "%.*s", len, name->data);
    size_t cursor = AMX__HASH_START;
    uint64_t h = amx__hash_bytes(out, strlen(out));
    for (uint32_t j; (j = amx__hash_index_next(seen, h, &cursor)) != AMX__HASH_EMPTY;) {
        if (strcmp(names[j], out) == 0) {
            snprintf(out, cap, "%.*s#%u", len, name->data, i);
            break;
        }
    }
}

/* The animations, their names and the set, then the asset. */
typedef struct ai_asset_build {
    ai_scene_map map;
    amx_animation **anims; /* [count] */
    char **names;          /* [count] */
    unsigned char *block;
    size_t block_size;
    uint32_t count, created;
    amx_skeleton *skeleton;
} ai_asset_build;

static amx_result asset_begin(ai_asset_build *b, const struct aiScene *scene, amx_error *err)
{
    b->count = scene->mAnimations ? scene->mNumAnimations : 0;
    for (uint32_t i = 0; i < b->count; i++)
        if (!scene->mAnimations[i])
            return amx__fail(err, AMX_ERR_INVALID_DATA, "assimp: animation %u is missing", i);
    size_t offset = 0, anims_at = 0, names_at = 0, text_at = 0, text = 0;
    for (uint32_t i = 0; i < b->count; i++)
        text += (size_t)amx__assimp_string_length(&scene->mAnimations[i]->mName) + 24u;
    if (!amx__size_carve(&offset, (size_t)b->count * sizeof(void *), 16, &anims_at) ||
        !amx__size_carve(&offset, (size_t)b->count * sizeof(char *), 16, &names_at) ||
        !amx__size_carve(&offset, text + 1u, 1, &text_at))
        return amx__fail(err, AMX_ERR_LIMIT, "assimp: size overflow");
    b->block = (unsigned char *)amx__calloc(&b->map.allocator, offset, 16);
    if (!b->block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "assimp: out of memory (%zu bytes)", offset);
    b->block_size = offset;
    b->anims = (amx_animation **)(void *)(b->block + anims_at);
    b->names = (char **)(void *)(b->block + names_at);
    char *cursor = (char *)(b->block + text_at);
    amx__hash_index seen = {0};
    for (uint32_t i = 0; i < b->count; i++) {
        size_t cap = (size_t)amx__assimp_string_length(&scene->mAnimations[i]->mName) + 24u;
        b->names[i] = cursor;
        animation_name(scene, i, b->names, &seen, cursor, cap);
        if (!amx__hash_index_insert(&seen, &b->map.allocator, amx__hash_bytes(cursor, strlen(cursor)), i)) {
            amx__hash_index_free(&seen, &b->map.allocator);
            return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "assimp: out of memory (animation names)");
        }
        cursor += cap;
    }
    amx__hash_index_free(&seen, &b->map.allocator);
    return AMX_OK;
}

static void asset_end(ai_asset_build *b)
{
    for (uint32_t i = 0; i < b->created; i++)
        amx_animation_free(b->anims[i]);
    amx_skeleton_free(b->skeleton);
    amx__free(&b->map.allocator, b->block, b->block_size);
    amx__assimp_map_free(&b->map);
}

static amx_result assemble(ai_asset_build *b, amx_asset **out, amx_error *err)
{
    amx_animation_set_desc set_desc;
    memset(&set_desc, 0, sizeof set_desc);
    set_desc.animations = b->anims;
    set_desc.animation_count = b->count;
    amx_animation_set *set = NULL;
    amx_result r = amx_animation_set_create(&set_desc, &b->map.allocator, &set, err);
    if (r != AMX_OK)
        return r;
    b->created = 0; /* owned by the set */
    const char *skeleton_name = "skeleton";
    amx_asset_desc asset_desc;
    memset(&asset_desc, 0, sizeof asset_desc);
    asset_desc.set = set;
    asset_desc.skeletons = &b->skeleton;
    asset_desc.skeleton_names = &skeleton_name;
    asset_desc.skeleton_count = b->skeleton ? 1u : 0u;
    r = amx_asset_create(&asset_desc, &b->map.allocator, out, err);
    if (r != AMX_OK) {
        amx_animation_set_free(set);
        return r;
    }
    b->skeleton = NULL; /* owned by the asset */
    return AMX_OK;
}

static amx_result build_asset(const struct aiScene *scene, const amx_allocator *a, amx_asset **out,
                              amx_error *err)
{
    ai_asset_build b;
    memset(&b, 0, sizeof b);
    amx_result r = amx__assimp_map_build(&b.map, scene, a, err);
    if (r == AMX_OK)
        r = amx__assimp_build_skeleton(&b.map, &b.skeleton, err);
    if (r == AMX_OK)
        r = asset_begin(&b, scene, err);
    for (uint32_t i = 0; r == AMX_OK && i < b.count; i++) {
        r = amx__assimp_build_animation(&b.map, i, b.names[i], &b.anims[i], err);
        if (r == AMX_OK)
            b.created++;
    }
    if (r == AMX_OK)
        r = assemble(&b, out, err);
    asset_end(&b);
    return r;
}

/* Runs Assimp on the bytes; NULL with err filled on failure. */
/* Assimp's scene of data, or the failure: a file no importer of Assimp's
 * recognises is AMX_ERR_BAD_MAGIC (Assimp names it "$$$___magic___$$$.<ext>",
 * its in-memory file, which the message leaves out). */
static amx_result import_scene(const void *data, size_t size, const char *ext, const char *label,
                               const struct aiScene **out, amx_error *err)
{
    struct aiPropertyStore *props = aiCreatePropertyStore();
    if (!props)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s: Assimp could not create its settings", label);
    aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, 0);
    aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
    /* No post-processing: aiProcess_ValidateDataStructure would refuse the
     * scenes without meshes that animation files are. */
    *out = aiImportFileFromMemoryWithProperties((const char *)data, (unsigned int)size, 0u, ext, props);
    aiReleasePropertyStore(props);
    if (*out)
        return AMX_OK;
    const char *why = aiGetErrorString();
    if (why && strstr(why, "No suitable reader"))
        return amx__fail(err, AMX_ERR_BAD_MAGIC,
                         "%s: not a file animix reads: neither .amx, .json, .gltf, .glb, .bvh nor a format of "
                         "Assimp's (FBX, COLLADA, OBJ, ...)",
                         label);
    return amx__fail(err, AMX_ERR_PARSE, "%s: Assimp: %s", label, why && why[0] ? why : "import failed");
}

/* The import of data (already checked) with messages prefixed by label. */
static amx_result load_memory(const void *data, size_t size, const char *ext, const char *label,
                              const amx_allocator *a, amx_asset **out, amx_error *err)
{
    if (size == 0)
        return amx__fail(err, AMX_ERR_TRUNCATED, "%s: no data", label);
    if (size > UINT_MAX)
        return amx__fail(err, AMX_ERR_LIMIT, "%s: %zu bytes, more than Assimp reads from memory", label, size);
    if (is_gltf((const unsigned char *)data, size, ext))
        return amx__fail(err, AMX_ERR_UNSUPPORTED,
                         "%s: glTF is not read through Assimp (Assimp 5.2 loses its interpolation modes); use "
                         "amx_gltf_load",
                         label);
    const struct aiScene *scene = NULL;
    amx_result imported = import_scene(data, size, ext, label, &scene, err);
    if (imported != AMX_OK)
        return imported;
    amx_error inner;
    amx_result r = build_asset(scene, a, out, &inner);
    aiReleaseImport(scene);
    if (r != AMX_OK)
        return amx__fail(err, r, "%s: %s", label, inner.message);
    return AMX_OK;
}

amx_result amx_assimp_load(const void *data, size_t size, const char *hint, const amx_allocator *allocator,
                           amx_asset **out, amx_error *err)
{
    const char *label = hint && hint[0] ? hint : "file";
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "%s: allocator needs both alloc and free", label);
    if (!out || (!data && size))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "%s: %s", label, out ? "no data" : "no output");
    char ext[AI_HINT_MAX + 1];
    hint_extension(hint, ext);
    return load_memory(data, size, ext, label, &a, out, err);
}

amx_result amx_assimp_load_file(const char *path, const amx_allocator *allocator, amx_asset **out,
                                amx_error *err)
{
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "assimp: allocator needs both alloc and free");
    if (!path || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "assimp: %s", path ? "no output" : "no path");
    char ext[AI_HINT_MAX + 1];
    hint_extension(strrchr(path, '.') ? path : NULL, ext);
    amx_buffer buffer;
    memset(&buffer, 0, sizeof buffer);
    amx_result r = amx_read_file(path, 0, &a, &buffer, err);
    if (r == AMX_OK)
        r = load_memory(buffer.data, buffer.size, ext, path, &a, out, err);
    amx_buffer_free(&buffer);
    return r;
}

#else
typedef int amx_assimp_import_disabled; /* keeps the translation unit non-empty */
#endif
