/* glTF entry points: container detection, JSON parsing, the asset check,
 * then nodes, animations and skins into one amx_asset. Any failure frees
 * everything built so far (no partial asset, *out untouched). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gltf_internal.h"
#include "io/file_internal.h"

void amx__gltf_resolve_options(const amx_gltf_options *in, amx_gltf_options *out)
{
    memset(out, 0, sizeof *out);
    if (in)
        *out = *in;
    if (out->max_nodes == 0)
        out->max_nodes = AMX_GLTF_DEFAULT_MAX_NODES;
    if (out->max_keys == 0)
        out->max_keys = AMX_GLTF_DEFAULT_MAX_KEYS;
    if (out->max_file_size == 0)
        out->max_file_size = AMX_GLTF_DEFAULT_MAX_FILE_SIZE;
    if (out->max_json_depth == 0)
        out->max_json_depth = AMX__JSON_DEFAULT_DEPTH;
    if (out->max_json_depth > AMX__JSON_MAX_DEPTH)
        out->max_json_depth = AMX__JSON_MAX_DEPTH;
    if (out->max_extras_size == 0)
        out->max_extras_size = AMX_GLTF_DEFAULT_MAX_EXTRAS;
}

/* Offset of the first byte after a UTF-8 byte order mark and blanks. */
static size_t text_start(const unsigned char *p, size_t size)
{
    size_t i = size >= 3 && p[0] == 0xEF && p[1] == 0xBB && p[2] == 0xBF ? 3 : 0;
    while (i < size && (p[i] == ' ' || p[i] == '\t' || p[i] == '\r' || p[i] == '\n'))
        i++;
    return i;
}

/* The JSON through the guard (json_guard.h) and cJSON; oversized extras are
 * blanked in a copy of the text, which lives only while cJSON parses it. */
static amx_result parse_json(amx_gltf_doc *d, const unsigned char *text, size_t size)
{
    size_t start = text_start(text, size), n = size - start;
    const char *json = (const char *)text + start;
    amx__json_guard_limits limits = {d->opt.max_json_depth, d->opt.max_extras_size, AMX_GLTF_TREE_FACTOR, "JSON",
                                     false, false};
    amx__json_guard_report report;
    amx_result r = amx__json_guard(json, n, NULL, &limits, &report, d->err);
    if (r != AMX_OK)
        return r;
    char *copy = NULL;
    if (report.extras_skipped) {
        if (!(copy = (char *)amx__alloc(&d->alloc, n, 1)))
            return amx__gltf_oom(d, "JSON text without its large extras");
        memcpy(copy, json, n);
        (void)amx__json_guard(json, n, copy, &limits, &report, NULL);
    }
    d->root = cJSON_ParseWithLengthOpts(copy ? copy : json, n, NULL, 0);
    amx__free(&d->alloc, copy, n);
    if (!d->root)
        return amx__json_parser_failed(&limits, &report, d->err);
    if (!cJSON_IsObject(d->root))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "document: the JSON root is not an object");
    return AMX_OK;
}

/* "major.minor" -> major * 1000 + minor; false when malformed. */
static bool parse_version(const char *s, long *out)
{
    char *end;
    long major = strtol(s, &end, 10);
    if (end == s || *end != '.' || major < 0 || major > 1000)
        return false;
    const char *minor_at = end + 1;
    long minor = strtol(minor_at, &end, 10);
    if (end == minor_at || *end != 0 || minor < 0 || minor > 999)
        return false;
    *out = major * 1000 + minor;
    return true;
}

/* asset.version must be 2.x and asset.minVersion (if any) at most 2.0. */
static amx_result check_asset(amx_gltf_doc *d)
{
    const cJSON *asset = cJSON_GetObjectItemCaseSensitive(d->root, "asset");
    if (!cJSON_IsObject(asset))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "document: no 'asset' object");
    const char *version = NULL, *min_version = NULL;
    const cJSON *number = cJSON_GetObjectItemCaseSensitive(asset, "version");
    if (cJSON_IsNumber(number) && number->valuedouble < 2.0) /* as some glTF 1.0 files wrote it */
        return amx__fail(d->err, AMX_ERR_BAD_VERSION,
                         "asset: glTF version %g (a number, as glTF 1.0 wrote it), only 2.0 is supported",
                         number->valuedouble);
    amx_result r = amx__gltf_string(d, asset, "version", &version, "asset");
    if (r == AMX_OK)
        r = amx__gltf_string(d, asset, "minVersion", &min_version, "asset");
    if (r != AMX_OK)
        return r;
    long v = 0, mv = 0;
    if (!version || !parse_version(version, &v))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "asset: missing or malformed 'version'");
    if (min_version && !parse_version(min_version, &mv))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "asset: malformed 'minVersion'");
    if (v / 1000 != 2 || (min_version && mv > 2000))
        return amx__fail(d->err, AMX_ERR_BAD_VERSION, "asset: glTF version %.16s%s%.16s, only 2.0 is supported",
                         version, min_version ? ", minVersion " : "", min_version ? min_version : "");
    return AMX_OK;
}

static amx_result open_container(amx_gltf_doc *d, const unsigned char *data, size_t size)
{
    if (size == 0)
        return amx__fail(d->err, AMX_ERR_TRUNCATED, "document: no data");
    if (amx__gltf_looks_glb(data, size)) {
        amx_gltf_glb glb;
        amx_result r = amx__gltf_glb_parse(data, size, &glb, d->err);
        if (r != AMX_OK)
            return r;
        d->is_glb = true;
        d->bin = glb.bin;
        d->bin_size = glb.bin_size;
        return parse_json(d, glb.json, glb.json_size);
    }
    size_t start = text_start(data, size);
    if (start < size && data[start] != '{')
        return amx__fail(d->err, AMX_ERR_BAD_MAGIC, "document: neither glTF JSON nor a GLB container");
    return parse_json(d, data, size);
}

amx_result amx__gltf_doc_open(amx_gltf_doc *d, const unsigned char *data, size_t size)
{
    amx_result r = open_container(d, data, size);
    if (r == AMX_OK)
        r = check_asset(d);
    if (r == AMX_OK)
        r = amx__gltf_table(d, "accessors", &d->accessors, &d->accessor_count);
    if (r == AMX_OK)
        r = amx__gltf_table(d, "bufferViews", &d->views, &d->view_count);
    if (r == AMX_OK)
        r = amx__gltf_table(d, "meshes", &d->meshes, &d->mesh_count);
    if (r == AMX_OK)
        r = amx__gltf_buffers_init(d);
    if (r == AMX_OK)
        r = amx__gltf_nodes_load(d);
    return r;
}

void amx__gltf_doc_close(amx_gltf_doc *d)
{
    amx__gltf_nodes_free(d);
    amx__gltf_buffers_free(d);
    amx__gltf_free_array(d, (void *)d->accessors, d->accessor_count, sizeof *d->accessors);
    amx__gltf_free_array(d, (void *)d->views, d->view_count, sizeof *d->views);
    amx__gltf_free_array(d, (void *)d->meshes, d->mesh_count, sizeof *d->meshes);
    cJSON_Delete(d->root);
    d->root = NULL;
}

/* What the asset is made of, owned until amx_asset_create succeeds. */
typedef struct asset_parts {
    amx_animation **animations;
    uint32_t animation_count;
    amx_animation_set *set;
    amx_skeleton **skeletons;
    char **skeleton_names;
    size_t *skeleton_name_sizes;
    uint32_t skeleton_count;
} asset_parts;

static void parts_free(amx_gltf_doc *d, asset_parts *p, bool free_objects)
{
    if (free_objects) {
        if (p->set)
            amx_animation_set_free(p->set);
        else
            for (uint32_t i = 0; i < p->animation_count; i++)
                amx_animation_free(p->animations[i]);
        for (uint32_t i = 0; i < p->skeleton_count; i++)
            amx_skeleton_free(p->skeletons[i]);
    }
    amx__gltf_free_array(d, p->animations, p->animation_count, sizeof *p->animations);
    amx__gltf_free_array(d, p->skeletons, p->skeleton_count, sizeof *p->skeletons);
    amx__gltf_free_names(d, p->skeleton_names, p->skeleton_name_sizes, p->skeleton_count);
}

static amx_result make_set(amx_gltf_doc *d, asset_parts *p)
{
    amx_animation_set_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.animations = p->animations;
    desc.animation_count = p->animation_count;
    amx_error inner = {AMX_OK, ""};
    amx_result r = amx_animation_set_create(&desc, &d->alloc, &p->set, &inner);
    return r == AMX_OK ? AMX_OK : amx__gltf_wrap(d, r, &inner, "animation set");
}

static amx_result make_asset(amx_gltf_doc *d, asset_parts *p, amx_asset **out)
{
    amx_asset_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.set = p->set;
    desc.skeletons = p->skeletons;
    desc.skeleton_names = (const char *const *)p->skeleton_names;
    desc.skeleton_count = p->skeleton_count;
    amx_error inner = {AMX_OK, ""};
    amx_result r = amx_asset_create(&desc, &d->alloc, out, &inner);
    return r == AMX_OK ? AMX_OK : amx__gltf_wrap(d, r, &inner, "asset");
}

static amx_result build_asset(amx_gltf_doc *d, amx_asset **out)
{
    asset_parts p;
    memset(&p, 0, sizeof p);
    amx_result r = amx__gltf_animations_build(d, &p.animations, &p.animation_count);
    if (r == AMX_OK)
        r = amx__gltf_skins_build(d, &p.skeletons, &p.skeleton_names, &p.skeleton_name_sizes, &p.skeleton_count);
    if (r == AMX_OK)
        r = make_set(d, &p);
    if (r == AMX_OK)
        r = make_asset(d, &p, out);
    parts_free(d, &p, r != AMX_OK);
    return r;
}

amx_result amx_gltf_load(const void *data, size_t size, const amx_gltf_options *options,
                         const amx_allocator *allocator, amx_asset **out, amx_error *err)
{
    amx_gltf_doc d;
    memset(&d, 0, sizeof d);
    d.err = err;
    if (!out || (!data && size > 0))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF: NULL data or out");
    if (!amx__allocator_resolve(allocator, &d.alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF: allocator needs both alloc and free");
    amx__gltf_resolve_options(options, &d.opt);
    if (size > d.opt.max_file_size)
        return amx__fail(err, AMX_ERR_LIMIT, "glTF: %zu bytes, more than max_file_size %zu", size,
                         d.opt.max_file_size);
    amx_asset *asset = NULL;
    amx_result r = amx__gltf_doc_open(&d, (const unsigned char *)data, size);
    if (r == AMX_OK)
        r = build_asset(&d, &asset);
    amx__gltf_doc_close(&d);
    if (r == AMX_OK)
        *out = asset;
    return r;
}

/* The unique node names, each followed by a NUL, in one buffer. */
static amx_result names_buffer(amx_gltf_doc *d, amx_buffer *out)
{
    size_t total = 1;
    for (uint32_t i = 0; i < d->node_count; i++)
        total += strlen(d->node_names[i]) + 1;
    char *text = (char *)amx__alloc(&d->alloc, total, 1);
    if (!text)
        return amx__fail(d->err, AMX_ERR_OUT_OF_MEMORY, "glTF: out of memory for the node names");
    size_t at = 0;
    for (uint32_t i = 0; i < d->node_count; i++) {
        size_t n = strlen(d->node_names[i]) + 1;
        memcpy(text + at, d->node_names[i], n);
        at += n;
    }
    text[at] = '\0';
    out->data = text;
    out->size = at;
    out->capacity = total;
    out->allocator = d->alloc;
    return AMX_OK;
}

amx_result amx_gltf_node_names(const void *data, size_t size, const amx_allocator *allocator, amx_buffer *out,
                               uint32_t *count, amx_error *err)
{
    amx_gltf_doc d;
    memset(&d, 0, sizeof d);
    d.err = err;
    if (!out || !count || (!data && size > 0))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF node names: NULL data, out or count");
    if (!amx__allocator_resolve(allocator, &d.alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF: allocator needs both alloc and free");
    amx__gltf_resolve_options(NULL, &d.opt);
    amx_result r = amx__gltf_doc_open(&d, (const unsigned char *)data, size);
    if (r == AMX_OK)
        r = names_buffer(&d, out);
    if (r == AMX_OK)
        *count = d.node_count;
    amx__gltf_doc_close(&d);
    return r;
}

amx_result amx_gltf_load_file(const char *path, const amx_gltf_options *options, const amx_allocator *allocator,
                              amx_asset **out, amx_error *err)
{
    amx_allocator a;
    if (!path || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF: NULL path or out");
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF: allocator needs both alloc and free");
    amx_gltf_options opt;
    amx__gltf_resolve_options(options, &opt);
    amx_buffer file = {0};
    amx_result r = amx_read_file(path, opt.max_file_size, &a, &file, err);
    if (r != AMX_OK)
        return r;
    size_t dir_size = 0;
    char *dir = amx__path_directory(&a, path, &dir_size);
    amx_error inner = {AMX_OK, ""};
    if (!dir) {
        r = amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s: out of memory", path);
    } else {
        opt.base_dir = dir;
        r = amx_gltf_load(file.data, file.size, &opt, &a, out, &inner);
        if (r != AMX_OK)
            amx__fail(err, r, "%s: %s", path, inner.message);
    }
    amx__free(&a, dir, dir_size);
    amx_buffer_free(&file);
    return r;
}
