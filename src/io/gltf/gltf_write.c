/* The glTF writer (gltf.h, "writing"): nodes from the skeletons' bones,
 * skins, the buffer and its accessors, then the JSON text or the GLB
 * container. The animations are in gltf_write_anim.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/version.h"
#include "gltf_write_internal.h"
#include "io/file_internal.h"

#define DEFAULT_SAMPLE_RATE 30.0f
#define GLB_HEADER_SIZE 12u
#define GLB_CHUNK_HEADER_SIZE 8u
#define GLB_MAGIC 0x46546C67u      /* "glTF" */
#define GLB_CHUNK_JSON 0x4E4F534Au /* "JSON" */
#define GLB_CHUNK_BIN 0x004E4942u  /* "BIN\0" */

/* ---- errors ---- */

static amx_result oom(amx_gltf_writer *w, const char *what)
{
    return amx__fail(w->err, AMX_ERR_OUT_OF_MEMORY, "glTF write: %s: out of memory", what);
}

/* A cJSON item made (non-NULL) or AMX_ERR_OUT_OF_MEMORY. */
static amx_result made(amx_gltf_writer *w, const void *item, const char *what)
{
    return item ? AMX_OK : oom(w, what);
}

/* ---- JSON helpers ---- */

static bool add_number(cJSON *object, const char *key, double v) { return cJSON_AddNumberToObject(object, key, v); }

static cJSON *float_array(const float *v, uint32_t n)
{
    cJSON *a = cJSON_CreateArray();
    for (uint32_t i = 0; a && i < n; i++) {
        cJSON *x = cJSON_CreateNumber((double)v[i]);
        if (!x || !cJSON_AddItemToArray(a, x)) {
            cJSON_Delete(x);
            cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

static bool add_floats(cJSON *object, const char *key, const float *v, uint32_t n)
{
    cJSON *a = float_array(v, n);
    if (a && cJSON_AddItemToObject(object, key, a))
        return true;
    cJSON_Delete(a);
    return false;
}

/* ---- the buffer ---- */

/* Appends bytes at a 4-byte aligned offset (zero padding); the offset in *at. */
static amx_result bin_append(amx_gltf_writer *w, const void *data, size_t bytes, size_t *at)
{
    size_t start = (w->bin_size + 3u) & ~(size_t)3u;
    if (start < w->bin_size || bytes > (size_t)UINT32_MAX - start)
        return amx__fail(w->err, AMX_ERR_LIMIT, "glTF write: the buffer would exceed 2^32 - 1 bytes");
    if (start + bytes > w->bin_capacity) {
        size_t capacity = w->bin_capacity ? w->bin_capacity : 4096u;
        while (capacity < start + bytes)
            capacity = capacity > (size_t)UINT32_MAX / 2u ? (size_t)UINT32_MAX : 2u * capacity;
        unsigned char *grown = (unsigned char *)amx__alloc(&w->alloc, capacity, 16);
        if (!grown)
            return oom(w, "buffer");
        if (w->bin_size)
            memcpy(grown, w->bin, w->bin_size);
        amx__free(&w->alloc, w->bin, w->bin_capacity);
        w->bin = grown;
        w->bin_capacity = capacity;
    }
    memset(w->bin + w->bin_size, 0, start - w->bin_size);
    memcpy(w->bin + start, data, bytes);
    w->bin_size = start + bytes;
    *at = start;
    return AMX_OK;
}

/* Per component, the smallest and largest of count elements. */
static void bounds(const float *data, uint32_t count, uint32_t components, float *lo, float *hi)
{
    for (uint32_t c = 0; c < components; c++)
        lo[c] = hi[c] = data[c];
    for (uint32_t i = 1; i < count; i++)
        for (uint32_t c = 0; c < components; c++) {
            float v = data[(size_t)i * components + c];
            lo[c] = v < lo[c] ? v : lo[c];
            hi[c] = v > hi[c] ? v : hi[c];
        }
}

amx_result amx__gltf_waccessor(amx_gltf_writer *w, const float *data, uint32_t count, uint32_t components,
                               const char *type, bool with_bounds, uint32_t *out)
{
    size_t at = 0, bytes = (size_t)count * components * sizeof(float);
    amx_result r = bin_append(w, data, bytes, &at);
    if (r != AMX_OK)
        return r;
    cJSON *view = cJSON_CreateObject(), *accessor = cJSON_CreateObject();
    bool ok = view && accessor && add_number(view, "buffer", 0) && add_number(view, "byteOffset", (double)at) &&
              add_number(view, "byteLength", (double)bytes) && cJSON_AddItemToArray(w->views, view);
    if (!ok)
        cJSON_Delete(view);
    if (ok)
        w->view_count++;
    ok = ok && add_number(accessor, "bufferView", w->view_count - 1u) &&
         add_number(accessor, "componentType", AMX_GLTF_FLOAT) && add_number(accessor, "count", count) &&
         cJSON_AddStringToObject(accessor, "type", type);
    if (ok && with_bounds) {
        float lo[16], hi[16];
        bounds(data, count, components, lo, hi);
        ok = add_floats(accessor, "min", lo, components) && add_floats(accessor, "max", hi, components);
    }
    if (!ok || !cJSON_AddItemToArray(w->accessors, accessor)) {
        cJSON_Delete(accessor);
        return oom(w, "accessor");
    }
    *out = w->accessor_count++;
    return AMX_OK;
}

/* ---- nodes ---- */

static uint64_t name_hash(const char *name) { return amx__hash_bytes(name, strlen(name)); }

uint32_t amx__gltf_wnode_find(const amx_gltf_writer *w, const char *name)
{
    uint64_t h = name_hash(name);
    size_t cursor = AMX__HASH_START;
    for (uint32_t i; (i = amx__hash_index_next(&w->by_name, h, &cursor)) != AMX__HASH_EMPTY;)
        if (strcmp(w->node_names[i], name) == 0)
            return i;
    return AMX_GLTF_NONE;
}

/* Moves count elements of elem bytes from *array (capacity old) to fresh, freeing *array. */
static void *move_array(amx_gltf_writer *w, void *array, void *fresh, size_t elem, uint32_t count, uint32_t old)
{
    if (count)
        memcpy(fresh, array, (size_t)count * elem);
    amx__free(&w->alloc, array, (size_t)old * elem);
    return fresh;
}

/* Room for one more node in the per-node arrays. */
static amx_result reserve_node(amx_gltf_writer *w)
{
    if (w->node_count < w->node_capacity)
        return AMX_OK;
    uint32_t capacity = w->node_capacity ? 2u * w->node_capacity : 64u, n = w->node_count, old = w->node_capacity;
    const char **names = (const char **)amx__alloc(&w->alloc, capacity * sizeof *names, _Alignof(const char *));
    cJSON **objects = (cJSON **)amx__alloc(&w->alloc, capacity * sizeof *objects, _Alignof(cJSON *));
    uint32_t *parents = (uint32_t *)amx__alloc(&w->alloc, capacity * sizeof *parents, _Alignof(uint32_t));
    if (!names || !objects || !parents) {
        amx__free(&w->alloc, names, capacity * sizeof *names);
        amx__free(&w->alloc, objects, capacity * sizeof *objects);
        amx__free(&w->alloc, parents, capacity * sizeof *parents);
        return oom(w, "nodes");
    }
    w->node_names = (const char **)move_array(w, (void *)w->node_names, (void *)names, sizeof *names, n, old);
    w->node_objects = (cJSON **)move_array(w, w->node_objects, objects, sizeof *objects, n, old);
    w->parent = (uint32_t *)move_array(w, w->parent, parents, sizeof *parents, n, old);
    w->node_capacity = capacity;
    return AMX_OK;
}

/* Adds node `index` (the next one): its name (kept, not copied) and object. */
static amx_result index_node(amx_gltf_writer *w, const char *name, uint32_t index, cJSON *object)
{
    if (!amx__hash_index_insert(&w->by_name, &w->alloc, name_hash(name), index))
        return oom(w, "node names");
    w->node_names[index] = name;
    w->node_objects[index] = object;
    w->parent[index] = AMX_GLTF_NONE;
    w->node_count++;
    return AMX_OK;
}

static bool is_zero3(amx_vec3 v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }

/* A node object with its name and the rest pose's non-default TRS. */
static cJSON *node_object(const char *name, amx_vec3 t, amx_quat q, amx_vec3 s)
{
    cJSON *node = cJSON_CreateObject();
    float tv[3] = {t.x, t.y, t.z}, qv[4] = {q.x, q.y, q.z, q.w}, sv[3] = {s.x, s.y, s.z};
    bool ok = node && cJSON_AddStringToObject(node, "name", name);
    if (ok && !is_zero3(t))
        ok = add_floats(node, "translation", tv, 3);
    if (ok && !(q.x == 0.0f && q.y == 0.0f && q.z == 0.0f && q.w == 1.0f))
        ok = add_floats(node, "rotation", qv, 4);
    if (ok && !(s.x == 1.0f && s.y == 1.0f && s.z == 1.0f))
        ok = add_floats(node, "scale", sv, 3);
    if (!ok) {
        cJSON_Delete(node);
        return NULL;
    }
    return node;
}

static amx_result add_node(amx_gltf_writer *w, const char *name, amx_vec3 t, amx_quat q, amx_vec3 s, uint32_t *out)
{
    if (reserve_node(w) != AMX_OK)
        return AMX_ERR_OUT_OF_MEMORY;
    cJSON *node = node_object(name, t, q, s);
    if (!node || !cJSON_AddItemToArray(w->nodes, node)) {
        cJSON_Delete(node);
        return oom(w, "node");
    }
    *out = w->node_count;
    return index_node(w, cJSON_GetObjectItem(node, "name")->valuestring, *out, node); /* the tree's copy */
}

amx_result amx__gltf_wnode_add_root(amx_gltf_writer *w, const char *name, uint32_t *out)
{
    return add_node(w, name, amx_vec3_make(0.0f, 0.0f, 0.0f), amx_quat_identity(), amx_vec3_make(1.0f, 1.0f, 1.0f),
                    out);
}

/* Appends child to the "children" of node parent, unless child has a parent
 * already (a bone named like one of an earlier skeleton keeps that place). */
static amx_result add_child(amx_gltf_writer *w, uint32_t parent, uint32_t child)
{
    if (w->parent[child] != AMX_GLTF_NONE || child == parent)
        return AMX_OK;
    w->parent[child] = parent;
    cJSON *node = w->node_objects[parent], *children = cJSON_GetObjectItem(node, "children");
    if (!children)
        children = cJSON_AddArrayToObject(node, "children");
    cJSON *index = cJSON_CreateNumber(child);
    if (!children || !index || !cJSON_AddItemToArray(children, index)) {
        cJSON_Delete(index);
        return oom(w, "node children");
    }
    return AMX_OK;
}

/* glTF has no pivot and always inherits scale: such bones are refused. */
static amx_result check_bone(amx_gltf_writer *w, const char *skeleton, const amx_bone_desc *b)
{
    if (!is_zero3(b->pivot))
        return amx__fail(w->err, AMX_ERR_UNSUPPORTED, "glTF write: skeleton '%s' bone '%s' has a pivot, which glTF "
                         "cannot hold", skeleton, b->name);
    if (b->no_inherit_scale)
        return amx__fail(w->err, AMX_ERR_UNSUPPORTED, "glTF write: skeleton '%s' bone '%s' does not inherit its "
                         "parent's scale, which glTF cannot hold", skeleton, b->name);
    return AMX_OK;
}

/* The nodes of one skeleton's bones (existing ones reused by name): their
 * indices into joints[bone count]. */
static amx_result skeleton_nodes(amx_gltf_writer *w, const amx_skeleton *s, const char *name, uint32_t *joints)
{
    for (uint32_t i = 0; i < amx_skeleton_bone_count(s); i++) {
        amx_bone_desc b;
        amx_skeleton_bone(s, i, &b);
        amx_result r = check_bone(w, name, &b);
        if (r != AMX_OK)
            return r;
        joints[i] = amx__gltf_wnode_find(w, b.name);
        if (joints[i] != AMX_GLTF_NONE)
            continue;
        r = add_node(w, b.name, b.pos, b.rot, b.scale, &joints[i]);
        if (r == AMX_OK && b.parent >= 0)
            r = add_child(w, joints[b.parent], joints[i]);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

/* ---- skins ---- */

/* amx_mat34 (columns x, y, z, t) as a glTF MAT4, column-major. */
static void mat4_of(const amx_mat34 *m, float out[16])
{
    for (int c = 0; c < 4; c++) {
        out[4 * c] = m->m[3 * c];
        out[4 * c + 1] = m->m[3 * c + 1];
        out[4 * c + 2] = m->m[3 * c + 2];
        out[4 * c + 3] = c == 3 ? 1.0f : 0.0f;
    }
}

/* A skeleton with several root bones: a node "<skeleton>.root" made their
 * parent (glTF wants a skin's joints to have a common root). */
static amx_result common_root(amx_gltf_writer *w, const amx_skeleton *s, const char *name, const uint32_t *joints)
{
    uint32_t roots = 0, n = amx_skeleton_bone_count(s);
    for (uint32_t i = 0; i < n; i++)
        roots += amx_skeleton_bone_parent(s, i) < 0;
    if (roots < 2)
        return AMX_OK;
    size_t length = strlen(name) + sizeof ".root";
    char *root_name = (char *)amx__alloc(&w->alloc, length, 1);
    if (!root_name)
        return oom(w, "skin root");
    snprintf(root_name, length, "%s.root", name);
    uint32_t root = amx__gltf_wnode_find(w, root_name);
    amx_result r = root == AMX_GLTF_NONE ? amx__gltf_wnode_add_root(w, root_name, &root) : AMX_OK;
    amx__free(&w->alloc, root_name, length);
    for (uint32_t i = 0; r == AMX_OK && i < n; i++)
        if (amx_skeleton_bone_parent(s, i) < 0)
            r = add_child(w, root, joints[i]);
    return r;
}

static amx_result skin_object(amx_gltf_writer *w, const amx_skeleton *s, const char *name, const uint32_t *joints,
                              cJSON *skins)
{
    uint32_t n = amx_skeleton_bone_count(s);
    float *matrices = (float *)amx__alloc(&w->alloc, (size_t)n * 16u * sizeof(float), 16);
    if (!matrices)
        return oom(w, "inverse bind matrices");
    for (uint32_t i = 0; i < n; i++) {
        amx_bone_desc b;
        amx_skeleton_bone(s, i, &b);
        mat4_of(b.inverse_bind, matrices + 16u * i);
    }
    uint32_t accessor = 0;
    amx_result r = amx__gltf_waccessor(w, matrices, n, 16, "MAT4", false, &accessor);
    amx__free(&w->alloc, matrices, (size_t)n * 16u * sizeof(float));
    if (r != AMX_OK)
        return r;
    cJSON *skin = cJSON_CreateObject(), *list = cJSON_CreateArray();
    bool ok = skin && list && cJSON_AddStringToObject(skin, "name", name) &&
              add_number(skin, "inverseBindMatrices", accessor);
    for (uint32_t i = 0; ok && i < n; i++) {
        cJSON *j = cJSON_CreateNumber(joints[i]);
        ok = j && cJSON_AddItemToArray(list, j);
        if (!ok)
            cJSON_Delete(j);
    }
    ok = ok && cJSON_AddItemToObject(skin, "joints", list);
    if (!ok)
        cJSON_Delete(list);
    if (!ok || !cJSON_AddItemToArray(skins, skin)) {
        cJSON_Delete(skin);
        return oom(w, "skin");
    }
    return AMX_OK;
}

static amx_result write_skeletons(amx_gltf_writer *w)
{
    uint32_t count = amx_asset_skeleton_count(w->asset);
    if (count == 0)
        return AMX_OK;
    cJSON *skins = cJSON_AddArrayToObject(w->root, "skins");
    if (!skins)
        return oom(w, "skins");
    amx_result r = AMX_OK;
    for (uint32_t k = 0; k < count && r == AMX_OK; k++) {
        const amx_skeleton *s = amx_asset_skeleton(w->asset, k);
        const char *name = amx_asset_skeleton_name(w->asset, k);
        uint32_t n = amx_skeleton_bone_count(s);
        uint32_t *joints = (uint32_t *)amx__alloc(&w->alloc, (size_t)n * sizeof *joints, _Alignof(uint32_t));
        if (!joints)
            return oom(w, "joints");
        r = skeleton_nodes(w, s, name, joints);
        if (r == AMX_OK)
            r = common_root(w, s, name, joints);
        if (r == AMX_OK)
            r = skin_object(w, s, name, joints, skins);
        amx__free(&w->alloc, joints, (size_t)n * sizeof *joints);
    }
    w->report.skins = count;
    return r;
}

/* ---- the document ---- */

static amx_result write_header(amx_gltf_writer *w)
{
    cJSON *asset = cJSON_AddObjectToObject(w->root, "asset");
    const char *generator = w->options.generator ? w->options.generator : "animix " AMX_VERSION_STRING;
    bool ok = asset && cJSON_AddStringToObject(asset, "generator", generator) &&
              cJSON_AddStringToObject(asset, "version", "2.0");
    return ok ? AMX_OK : oom(w, "asset");
}

/* scenes[0] with the root nodes, the default scene. */
static amx_result write_scene(amx_gltf_writer *w)
{
    uint32_t n = (uint32_t)cJSON_GetArraySize(w->nodes);
    if (n == 0) {
        cJSON_DeleteItemFromObject(w->root, "nodes");
        w->nodes = NULL;
        return AMX_OK;
    }
    cJSON *scenes = cJSON_AddArrayToObject(w->root, "scenes"), *scene = cJSON_CreateObject();
    cJSON *roots = scene ? cJSON_AddArrayToObject(scene, "nodes") : NULL;
    bool ok = scenes && scene && roots && cJSON_AddItemToArray(scenes, scene);
    if (!ok)
        cJSON_Delete(scene);
    for (uint32_t i = 0; ok && i < n; i++) {
        if (w->parent[i] != AMX_GLTF_NONE)
            continue;
        cJSON *index = cJSON_CreateNumber(i);
        ok = index && cJSON_AddItemToArray(roots, index);
        if (!ok)
            cJSON_Delete(index);
    }
    ok = ok && add_number(w->root, "scene", 0);
    w->report.nodes = n;
    return ok ? AMX_OK : oom(w, "scene");
}

static amx_result write_buffer_entry(amx_gltf_writer *w)
{
    if (w->bin_size == 0) {
        cJSON_DeleteItemFromObject(w->root, "accessors");
        cJSON_DeleteItemFromObject(w->root, "bufferViews");
        return AMX_OK;
    }
    cJSON *buffers = cJSON_AddArrayToObject(w->root, "buffers"), *buffer = cJSON_CreateObject();
    bool ok = buffers && buffer && add_number(buffer, "byteLength", (double)w->bin_size);
    if (ok && !w->options.binary)
        ok = cJSON_AddStringToObject(buffer, "uri", w->options.bin_uri ? w->options.bin_uri : "buffer.bin");
    if (!ok || !cJSON_AddItemToArray(buffers, buffer)) {
        cJSON_Delete(buffer);
        return oom(w, "buffers");
    }
    return AMX_OK;
}

/* The document's arrays, in glTF's usual order (asset, scene, nodes, ...). */
static amx_result build(amx_gltf_writer *w)
{
    w->root = cJSON_CreateObject();
    amx_result r = made(w, w->root, "document");
    if (r == AMX_OK)
        r = write_header(w);
    if (r == AMX_OK) {
        w->nodes = cJSON_AddArrayToObject(w->root, "nodes");
        w->animations = cJSON_AddArrayToObject(w->root, "animations");
        w->accessors = cJSON_AddArrayToObject(w->root, "accessors");
        w->views = cJSON_AddArrayToObject(w->root, "bufferViews");
        r = made(w, w->nodes && w->animations && w->accessors && w->views ? w->root : NULL, "document");
    }
    if (r == AMX_OK)
        r = write_skeletons(w);
    if (r == AMX_OK)
        r = amx__gltf_write_animations(w);
    if (r == AMX_OK && cJSON_GetArraySize(w->animations) == 0)
        cJSON_DeleteItemFromObject(w->root, "animations");
    if (r == AMX_OK)
        r = write_scene(w);
    if (r == AMX_OK)
        r = write_buffer_entry(w);
    return r;
}

/* ---- output ---- */

static void put_u32le(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static amx_result take_bytes(amx_gltf_writer *w, size_t size, amx_buffer *out, unsigned char **data)
{
    *data = (unsigned char *)amx__alloc(&w->alloc, size ? size : 1u, 16);
    if (!*data)
        return oom(w, "output");
    out->data = *data;
    out->size = size;
    out->capacity = size ? size : 1u;
    out->allocator = w->alloc;
    return AMX_OK;
}

/* GLB: header, the JSON chunk padded with spaces, the BIN chunk (when the
 * buffer is not empty) padded with zeros, every chunk 4-byte aligned. */
static amx_result pack_glb(amx_gltf_writer *w, const char *json, amx_buffer *out)
{
    size_t json_size = strlen(json), json_padded = (json_size + 3u) & ~(size_t)3u;
    size_t bin_padded = (w->bin_size + 3u) & ~(size_t)3u;
    size_t total = GLB_HEADER_SIZE + GLB_CHUNK_HEADER_SIZE + json_padded +
                   (w->bin_size ? GLB_CHUNK_HEADER_SIZE + bin_padded : 0u);
    if (json_size > (size_t)UINT32_MAX / 2u || total > (size_t)UINT32_MAX || total < bin_padded)
        return amx__fail(w->err, AMX_ERR_LIMIT, "glTF write: the GLB would exceed 2^32 - 1 bytes");
    unsigned char *p;
    amx_result r = take_bytes(w, total, out, &p);
    if (r != AMX_OK)
        return r;
    put_u32le(p, GLB_MAGIC), put_u32le(p + 4, 2u), put_u32le(p + 8, (uint32_t)total);
    put_u32le(p + 12, (uint32_t)json_padded), put_u32le(p + 16, GLB_CHUNK_JSON);
    memcpy(p + 20, json, json_size);
    memset(p + 20 + json_size, ' ', json_padded - json_size);
    if (w->bin_size) {
        unsigned char *chunk = p + 20 + json_padded;
        put_u32le(chunk, (uint32_t)bin_padded), put_u32le(chunk + 4, GLB_CHUNK_BIN);
        memcpy(chunk + 8, w->bin, w->bin_size);
        memset(chunk + 8 + w->bin_size, 0, bin_padded - w->bin_size);
    }
    return AMX_OK;
}

static amx_result emit(amx_gltf_writer *w, amx_buffer *out, amx_buffer *bin)
{
    char *json = cJSON_PrintUnformatted(w->root);
    if (!json)
        return oom(w, "JSON text");
    amx_result r;
    unsigned char *p;
    if (w->options.binary) {
        r = pack_glb(w, json, out);
    } else {
        size_t size = strlen(json);
        amx_buffer text = {0}, data = {0};
        r = take_bytes(w, size, &text, &p);
        if (r == AMX_OK) {
            memcpy(p, json, size);
            r = take_bytes(w, w->bin_size, &data, &p);
            if (r == AMX_OK && w->bin_size)
                memcpy(p, w->bin, w->bin_size);
        }
        if (r == AMX_OK && bin) { /* bin is set whenever the form is JSON (amx_gltf_write checks) */
            *out = text;
            *bin = data;
        } else {
            amx_buffer_free(&text);
            amx_buffer_free(&data);
        }
    }
    cJSON_free(json);
    return r;
}

static void writer_free(amx_gltf_writer *w)
{
    cJSON_Delete(w->root);
    amx__free(&w->alloc, w->bin, w->bin_capacity);
    amx__free(&w->alloc, w->node_names, w->node_capacity * sizeof *w->node_names);
    amx__free(&w->alloc, w->node_objects, w->node_capacity * sizeof *w->node_objects);
    amx__free(&w->alloc, w->parent, w->node_capacity * sizeof *w->parent);
    amx__hash_index_free(&w->by_name, &w->alloc);
}

static amx_result check_options(const amx_gltf_write_options *o, amx_error *err)
{
    if (o && (!isfinite(o->sample_rate) || o->sample_rate < 0.0f))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF write: sample rate %g is not a positive number",
                         (double)o->sample_rate);
    return AMX_OK;
}

/* A zeroed writer with the allocator, the options (defaults resolved) and
 * the asset; AMX_ERR_INVALID_ARGUMENT for a half-set allocator or bad options. */
static amx_result writer_init(amx_gltf_writer *w, const amx_asset *asset, const amx_gltf_write_options *options,
                              const amx_allocator *allocator, amx_error *err)
{
    memset(w, 0, sizeof *w);
    if (!amx__allocator_resolve(allocator, &w->alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF write: allocator with only one of alloc / free");
    amx_result r = check_options(options, err);
    if (r != AMX_OK)
        return r;
    if (options)
        w->options = *options;
    if (!(w->options.sample_rate > 0.0f))
        w->options.sample_rate = DEFAULT_SAMPLE_RATE;
    w->err = err;
    w->asset = asset;
    return AMX_OK;
}

amx_result amx_gltf_write(const amx_asset *asset, const amx_gltf_write_options *options,
                          const amx_allocator *allocator, amx_buffer *out, amx_buffer *bin,
                          amx_gltf_write_report *report, amx_error *err)
{
    amx_gltf_writer w;
    if (!asset || !out || (!(options && options->binary) && !bin))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF write: NULL asset or output buffer");
    amx_result r = writer_init(&w, asset, options, allocator, err);
    if (r != AMX_OK)
        return r;
    r = build(&w);
    if (r == AMX_OK)
        r = emit(&w, out, bin);
    if (r == AMX_OK && report)
        *report = w.report;
    writer_free(&w);
    return r;
}

/* ---- files ---- */

static bool ends_with_glb(const char *path)
{
    size_t n = strlen(path);
    if (n < 4)
        return false;
    const char *e = path + n - 4;
    return e[0] == '.' && (e[1] | 0x20) == 'g' && (e[2] | 0x20) == 'l' && (e[3] | 0x20) == 'b';
}

/* name percent-encoded (every byte but A-Z a-z 0-9 - . _ ~) for a URI,
 * allocated; *size its allocation. */
static char *uri_of(const amx_allocator *a, const char *name, size_t *size)
{
    static const char hex[] = "0123456789ABCDEF";
    size_t n = strlen(name);
    *size = 3u * n + 1u;
    char *out = (char *)amx__alloc(a, *size, 1), *p = out;
    for (size_t i = 0; out && i < n; i++) {
        unsigned char c = (unsigned char)name[i];
        bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
                     c == '.' || c == '_' || c == '~';
        if (plain) {
            *p++ = (char)c;
        } else {
            *p++ = '%', *p++ = hex[c >> 4], *p++ = hex[c & 15u];
        }
    }
    if (out)
        *p = '\0';
    return out;
}

/* path with its extension (after the last '.' of the last component)
 * replaced by ".bin", allocated; *size its allocation. */
static char *bin_path_of(const amx_allocator *a, const char *path, size_t *size)
{
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    size_t stem = dot && (!slash || dot > slash) ? (size_t)(dot - path) : strlen(path);
    *size = stem + sizeof ".bin";
    char *out = (char *)amx__alloc(a, *size, 1);
    if (out) {
        memcpy(out, path, stem);
        memcpy(out + stem, ".bin", sizeof ".bin");
    }
    return out;
}

amx_result amx_gltf_write_file(const amx_asset *asset, const char *path, const amx_gltf_write_options *options,
                               const amx_allocator *allocator, amx_gltf_write_report *report, amx_error *err)
{
    if (!path)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF write: NULL path");
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF write: allocator with only one of alloc / free");
    amx_gltf_write_options o;
    memset(&o, 0, sizeof o);
    if (options)
        o = *options;
    o.binary = ends_with_glb(path);
    size_t bin_size = 0, uri_size = 0;
    char *bin_path = o.binary ? NULL : bin_path_of(&a, path, &bin_size), *uri = NULL;
    if (bin_path) {
        const char *slash = strrchr(bin_path, '/');
        uri = uri_of(&a, slash ? slash + 1 : bin_path, &uri_size); /* beside the .gltf: its name only */
        o.bin_uri = uri;
    }
    if (!o.binary && (!bin_path || !uri)) {
        amx__free(&a, bin_path, bin_size);
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s: out of memory", path);
    }
    amx_buffer main = {0}, bin = {0};
    amx_gltf_write_report rep;
    amx_result r = amx_gltf_write(asset, &o, &a, &main, &bin, &rep, err);
    if (r == AMX_OK && bin_path && bin.size > 0)
        r = amx_write_file(bin_path, bin.data, bin.size, err);
    if (r == AMX_OK && (r = amx_write_file(path, main.data, main.size, err)) != AMX_OK && bin_path && bin.size > 0)
        (void)remove(bin_path); /* the .gltf could not be written: no buffer left without it */
    if (r == AMX_OK && report)
        *report = rep;
    amx_buffer_free(&main);
    amx_buffer_free(&bin);
    amx__free(&a, bin_path, bin_size);
    amx__free(&a, uri, uri_size);
    return r;
}

/* ---- onto a character ---- */

/* obj[key] as an array, added when absent. */
static cJSON *array_of(cJSON *obj, const char *key)
{
    cJSON *a = cJSON_GetObjectItemCaseSensitive(obj, key);
    return cJSON_IsArray(a) ? a : cJSON_AddArrayToObject(obj, key);
}

/* The character's document as the writer's: its arrays (the missing ones
 * added), its one buffer (a GLB's BIN chunk, a data URI or a file) as the
 * start of the output's BIN chunk, its nodes' unique names (borrowed from d,
 * open until the end) as the name table. */
static amx_result onto_setup(amx_gltf_writer *w, amx_gltf_doc *d)
{
    cJSON *buffers = cJSON_GetObjectItemCaseSensitive(d->root, "buffers");
    if (cJSON_GetArraySize(buffers) > 1)
        return amx__fail(w->err, AMX_ERR_UNSUPPORTED, "glTF write onto a character: the character has %d buffers "
                         "(one is supported: it becomes the output's BIN chunk)", cJSON_GetArraySize(buffers));
    const unsigned char *bytes = NULL;
    size_t size = 0;
    amx_result r = d->buffer_count > 0 ? amx__gltf_buffer_get(d, 0, &bytes, &size) : AMX_OK;
    if (r != AMX_OK)
        return r;
    cJSON_DeleteItemFromObjectCaseSensitive(cJSON_GetArrayItem(buffers, 0), "uri"); /* now the BIN chunk */
    w->root = d->root;
    d->root = NULL; /* the writer's now: freed with it */
    w->nodes = array_of(w->root, "nodes");
    w->animations = array_of(w->root, "animations");
    w->accessors = array_of(w->root, "accessors");
    w->views = array_of(w->root, "bufferViews");
    if (!w->nodes || !w->animations || !w->accessors || !w->views)
        return oom(w, "document");
    size_t at = 0;
    r = size ? bin_append(w, bytes, size, &at) : AMX_OK;
    w->view_count = (uint32_t)cJSON_GetArraySize(w->views);
    w->accessor_count = (uint32_t)cJSON_GetArraySize(w->accessors);
    cJSON *object = w->nodes->child;
    for (uint32_t i = 0; r == AMX_OK && i < d->node_count; i++, object = object ? object->next : NULL) {
        r = reserve_node(w);
        if (r == AMX_OK)
            r = index_node(w, d->node_names[i], i, object);
    }
    return r;
}

/* buffers[0].byteLength: the BIN chunk with the new keys (added when the
 * character had no buffer). */
static amx_result onto_buffer(amx_gltf_writer *w)
{
    cJSON *buffers = array_of(w->root, "buffers"), *first = cJSON_GetArrayItem(buffers, 0);
    if (!buffers)
        return oom(w, "buffers");
    if (!first) {
        if (w->bin_size == 0)
            return AMX_OK;
        first = cJSON_CreateObject();
        if (!first || !cJSON_AddItemToArray(buffers, first)) {
            cJSON_Delete(first);
            return oom(w, "buffers");
        }
    }
    cJSON *length = cJSON_CreateNumber((double)w->bin_size);
    if (!length || !(cJSON_GetObjectItemCaseSensitive(first, "byteLength")
                         ? cJSON_ReplaceItemInObjectCaseSensitive(first, "byteLength", length)
                         : cJSON_AddItemToObject(first, "byteLength", length))) {
        cJSON_Delete(length);
        return oom(w, "buffers");
    }
    return AMX_OK;
}

/* amx_gltf_write_onto with the character's external buffer under base_dir (NULL: none). */
static amx_result write_onto(const amx_asset *asset, const void *character, size_t size, const char *base_dir,
                             const amx_gltf_write_options *options, const amx_allocator *allocator, amx_buffer *out,
                             amx_gltf_write_report *report, amx_error *err)
{
    amx_gltf_writer w;
    if (!asset || !out || !character)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF write onto a character: NULL asset, character or output");
    amx_result r = writer_init(&w, asset, options, allocator, err);
    if (r != AMX_OK)
        return r;
    w.options.binary = true;
    w.onto = true;
    amx_gltf_doc d;
    memset(&d, 0, sizeof d);
    d.alloc = w.alloc, d.err = err;
    amx_gltf_options load = {0};
    load.base_dir = base_dir;
    amx__gltf_resolve_options(&load, &d.opt);
    r = amx__gltf_doc_open(&d, (const unsigned char *)character, size);
    if (r == AMX_OK)
        r = onto_setup(&w, &d);
    if (r == AMX_OK)
        r = amx__gltf_write_animations(&w);
    if (r == AMX_OK)
        r = onto_buffer(&w);
    w.report.nodes = (uint32_t)cJSON_GetArraySize(w.nodes);
    if (r == AMX_OK)
        r = emit(&w, out, NULL);
    if (r == AMX_OK && report)
        *report = w.report;
    writer_free(&w); /* before the doc: the name table borrows its names */
    amx__gltf_doc_close(&d);
    return r;
}

amx_result amx_gltf_write_onto(const amx_asset *asset, const void *character, size_t size,
                               const amx_gltf_write_options *options, const amx_allocator *allocator, amx_buffer *out,
                               amx_gltf_write_report *report, amx_error *err)
{
    return write_onto(asset, character, size, NULL, options, allocator, out, report, err);
}

amx_result amx_gltf_write_onto_file(const amx_asset *asset, const char *character_path, const char *out_path,
                                    const amx_gltf_write_options *options, const amx_allocator *allocator,
                                    amx_gltf_write_report *report, amx_error *err)
{
    if (!character_path || !out_path)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF write onto a character: NULL path");
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "glTF write: allocator with only one of alloc / free");
    size_t dir_size = 0;
    char *dir = amx__path_directory(&a, character_path, &dir_size);
    if (!dir)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s: out of memory", character_path);
    amx_buffer in = {0}, out = {0};
    amx_result r = amx_read_file(character_path, 0, &a, &in, err);
    if (r == AMX_OK)
        r = write_onto(asset, in.data, in.size, dir, options, &a, &out, report, err);
    if (r == AMX_OK)
        r = amx_write_file(out_path, out.data, out.size, err);
    amx_buffer_free(&in);
    amx_buffer_free(&out);
    amx__free(&a, dir, dir_size);
    return r;
}
