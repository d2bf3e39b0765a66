/* Private to the glTF importer: the document being loaded and the functions
 * the importer's files share. Not installed.
 *
 * Every function returning amx_result fills doc->err with a message naming
 * the glTF object ("accessor 7: ...", "animation 2 channel 5: ...") and leaves
 * its outputs untouched on failure. Everything is allocated with doc->alloc
 * (cJSON excepted, see gltf.h) and released by the matching *_free. */
#ifndef AMX_GLTF_INTERNAL_H
#define AMX_GLTF_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>

#include "animix/animation.h"
#include "animix/asset.h"
#include "animix/gltf.h"
#include "animix/math.h"
#include "animix/skeleton.h"
#include "internal.h"
#include "io/json/json_guard.h"

/* Index value meaning "absent" (optional glTF ids). */
#define AMX_GLTF_NONE UINT32_MAX
/* Longest object description put in front of messages ("animation 3 channel 12 output"). */
#define AMX_GLTF_WHAT_SIZE 96

#define AMX_GLTF_DEFAULT_MAX_NODES 65536u
#define AMX_GLTF_DEFAULT_MAX_KEYS (1u << 24)
#define AMX_GLTF_DEFAULT_MAX_EXTRAS ((size_t)1 << 20)
#define AMX_GLTF_TREE_FACTOR 8u /* cJSON's tree may take 8 x the JSON text + 64 MiB */
/* 4 GiB where size_t holds it, else the largest size_t / 2. */
#define AMX_GLTF_DEFAULT_MAX_FILE_SIZE (SIZE_MAX > 0xFFFFFFFFu ? (size_t)0xFFFFFFFFu + 1u : SIZE_MAX / 2)

/* Component types (glTF accessor.componentType). */
enum {
    AMX_GLTF_BYTE = 5120,
    AMX_GLTF_UNSIGNED_BYTE = 5121,
    AMX_GLTF_SHORT = 5122,
    AMX_GLTF_UNSIGNED_SHORT = 5123,
    AMX_GLTF_UNSIGNED_INT = 5125,
    AMX_GLTF_FLOAT = 5126
};

/* Little-endian reads (any alignment). */
static inline uint32_t amx__gltf_u16le(const unsigned char *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8; }

static inline uint32_t amx__gltf_u32le(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* ---- GLB container (gltf_glb.c) ---- */

typedef struct amx_gltf_glb {
    const unsigned char *json; /* JSON chunk, inside the input */
    size_t json_size;
    const unsigned char *bin;  /* BIN chunk or NULL */
    size_t bin_size;
} amx_gltf_glb;

/* True when data starts with the GLB magic "glTF" (or is a prefix of it). */
bool amx__gltf_looks_glb(const unsigned char *data, size_t size);
/* Splits a GLB into its JSON and BIN chunks: AMX_ERR_TRUNCATED, AMX_ERR_BAD_MAGIC,
 * AMX_ERR_BAD_VERSION, AMX_ERR_INVALID_DATA (chunk order, lengths). */
amx_result amx__gltf_glb_parse(const unsigned char *data, size_t size, amx_gltf_glb *out, amx_error *err);

/* ---- base64 and URIs (gltf_base64.c, gltf_uri.c) ---- */

/* Bytes that `len` base64 characters decode to; false when len is not a valid
 * base64 length (len % 4 == 1 once '=' padding is removed). */
bool amx__gltf_base64_size(const char *text, size_t len, size_t *out);
/* Decodes exactly amx__gltf_base64_size(text, len) bytes into out; false on a
 * character outside the alphabet or misplaced padding. */
bool amx__gltf_base64_decode(const char *text, size_t len, unsigned char *out);

typedef enum amx_gltf_uri_kind {
    AMX_GLTF_URI_DATA,     /* data:[<mediatype>];base64,<payload> */
    AMX_GLTF_URI_RELATIVE, /* a relative path */
    AMX_GLTF_URI_ABSOLUTE, /* starts with '/' or '\' */
    AMX_GLTF_URI_SCHEME,   /* another scheme (http:, file:, C:) */
    AMX_GLTF_URI_COUNT
} amx_gltf_uri_kind;

amx_gltf_uri_kind amx__gltf_uri_kind(const char *uri);
/* The base64 payload of a data URI; false when it is not base64-encoded. */
bool amx__gltf_data_uri_payload(const char *uri, const char **payload, size_t *len);
/* Percent-decodes uri into out (capacity strlen(uri) + 1 suffices); false for a
 * malformed escape or an escaped NUL. */
bool amx__gltf_percent_decode(const char *uri, char *out);
/* Normalises a relative path lexically into out (capacity strlen(path) + 1):
 * empty and "." segments dropped, ".." removes the segment before it. False
 * when a ".." would climb above the folder the path starts in ("a/../../b").
 * "" results for a path naming the folder itself. */
bool amx__gltf_normalize_relative(const char *path, char *out);

/* ---- the document ---- */

typedef struct amx_gltf_buffer {
    const char *uri;           /* NULL: the GLB BIN chunk */
    const unsigned char *data; /* at least size bytes once loaded */
    size_t size;               /* the buffer's byteLength */
    unsigned char *decoded;    /* owned base64 payload (decoded_size bytes) */
    size_t decoded_size;
    amx_buffer file;           /* owned external file */
    bool loaded;
} amx_gltf_buffer;

typedef struct amx_gltf_node {
    uint32_t parent;   /* AMX_GLTF_NONE for a root */
    uint32_t mesh;     /* AMX_GLTF_NONE without a mesh */
    amx_vec3 translation;
    amx_quat rotation;
    amx_vec3 scale;
} amx_gltf_node;

typedef struct amx_gltf_doc {
    amx_allocator alloc;
    amx_error *err;
    amx_gltf_options opt;         /* limits resolved to their defaults */
    cJSON *root;
    const unsigned char *bin;     /* GLB BIN chunk or NULL */
    size_t bin_size;
    bool is_glb;
    /* Root arrays as tables of objects (random access; cJSON arrays are lists). */
    const cJSON **accessors, **views, **meshes;
    uint32_t accessor_count, view_count, mesh_count;
    amx_gltf_buffer *buffers;     /* [buffer_count], loaded on first use */
    uint32_t buffer_count;
    amx_gltf_node *nodes;         /* [node_count] */
    char **node_names;            /* [node_count] unique channel / bone names, owned */
    size_t *node_name_sizes;      /* [node_count] */
    uint32_t node_count;
} amx_gltf_doc;

/* ---- the document (gltf_load.c) ---- */

/* Options with their limits resolved to the defaults (options may be NULL). */
void amx__gltf_resolve_options(const amx_gltf_options *options, amx_gltf_options *out);
/* Opens a document for reading (d->alloc, d->err and d->opt set): the
 * container and JSON, the asset version, the accessor / view / mesh tables,
 * the buffers (not loaded) and the nodes with their unique names. Closed
 * with amx__gltf_doc_close whatever the result (which frees d->root unless
 * the caller took it: set it to NULL). */
amx_result amx__gltf_doc_open(amx_gltf_doc *d, const unsigned char *data, size_t size);
void amx__gltf_doc_close(amx_gltf_doc *d);

/* ---- JSON helpers (gltf_json.c) ---- */

/* The array obj[key] and its length (NULL, 0 when absent, and on failure);
 * AMX_ERR_INVALID_DATA when present but not an array. */
amx_result amx__gltf_array(amx_gltf_doc *d, const cJSON *obj, const char *key, const cJSON **out,
                           uint32_t *count, const char *what);
/* obj[key] as an index below count; absent: *out = AMX_GLTF_NONE, or
 * AMX_ERR_INVALID_DATA when required. Not a non-negative integer:
 * AMX_ERR_INVALID_DATA; >= count: AMX_ERR_INDEX_RANGE. */
amx_result amx__gltf_index(amx_gltf_doc *d, const cJSON *obj, const char *key, uint32_t count, bool required,
                           uint32_t *out, const char *what);
/* obj[key] as an integer in [min, max]; absent: def, or AMX_ERR_INVALID_DATA when required. */
amx_result amx__gltf_uint(amx_gltf_doc *d, const cJSON *obj, const char *key, bool required, uint64_t def,
                          uint64_t min, uint64_t max, uint64_t *out, const char *what);
/* An array element's value as an index below count (same codes as amx__gltf_index). */
amx_result amx__gltf_index_item(amx_gltf_doc *d, const cJSON *item, uint32_t count, uint32_t *out,
                                const char *what);
/* obj[key] as exactly n finite floats (absent: out untouched, *present false). */
amx_result amx__gltf_floats(amx_gltf_doc *d, const cJSON *obj, const char *key, float *out, uint32_t n,
                            bool *present, const char *what);
/* obj[key] as a string; absent: NULL; not a string: AMX_ERR_INVALID_DATA. */
amx_result amx__gltf_string(amx_gltf_doc *d, const cJSON *obj, const char *key, const char **out,
                            const char *what);
/* A table of the elements of root array `key`, each checked to be an object
 * (absent: NULL, 0). Free with amx__gltf_free_array(d, table, count, sizeof *table). */
amx_result amx__gltf_table(amx_gltf_doc *d, const char *key, const cJSON ***out, uint32_t *count);

/* ---- names (gltf_names.c) ---- */

/* A name allocated with d->alloc: `name` when non-empty, else fallback<index>. */
amx_result amx__gltf_base_name(amx_gltf_doc *d, const char *name, const char *fallback, uint32_t index,
                               char **out, size_t *out_size);
/* Makes names[count] unique: every name used more than once gets "#<index>"
 * appended (each of them), repeated until no two are equal. Reallocates the
 * changed names (sizes updated). */
amx_result amx__gltf_dedupe_names(amx_gltf_doc *d, char **names, size_t *sizes, uint32_t count,
                                  const char *what);
/* Frees names[count] (NULL entries skipped) and the two arrays. */
void amx__gltf_free_names(amx_gltf_doc *d, char **names, size_t *sizes, uint32_t count);

/* ---- buffers (gltf_buffers.c) ---- */

/* Reads the buffers array (sizes, URIs are checked on first use). */
amx_result amx__gltf_buffers_init(amx_gltf_doc *d);
/* The bytes of buffer `index`, loading it on first use (data URI, GLB BIN
 * chunk, external file through read_file or base_dir). */
amx_result amx__gltf_buffer_get(amx_gltf_doc *d, uint32_t index, const unsigned char **data, size_t *size);
void amx__gltf_buffers_free(amx_gltf_doc *d);

/* ---- accessors (gltf_accessor.c) ---- */

/* Element types. */
typedef enum amx_gltf_type {
    AMX_GLTF_SCALAR,
    AMX_GLTF_VEC2,
    AMX_GLTF_VEC3,
    AMX_GLTF_VEC4,
    AMX_GLTF_MAT2,
    AMX_GLTF_MAT3,
    AMX_GLTF_MAT4,
    AMX_GLTF_TYPE_COUNT
} amx_gltf_type;

/* What a use of an accessor accepts. */
typedef struct amx_gltf_accessor_rule {
    amx_gltf_type type;
    bool allow_normalized;   /* 8/16-bit normalised integers */
    bool allow_integers;     /* 8/16-bit integers as their value */
    uint32_t max_count;      /* 0: no limit beyond max_file_size */
    /* Elements must all differ (key times): an accessor without a bufferView
     * holds zeros except where its sparse part writes, so more than
     * 1 + sparse.count elements are refused (AMX_ERR_KEYS_NOT_INCREASING)
     * before anything is allocated. */
    bool distinct;
} amx_gltf_accessor_rule;

/* An accessor read as floats: count elements of `components` floats each. */
typedef struct amx_gltf_floats {
    float *v;          /* [count * components], owned */
    uint32_t count;
    uint32_t components;
} amx_gltf_floats;

/* Reads accessor `index` (sparse substitution included), converting normalised
 * integers by the glTF rules (c / 255, max(c / 127, -1), c / 65535,
 * max(c / 32767, -1)). AMX_ERR_INVALID_DATA (type, component type, stride,
 * sparse data), AMX_ERR_INDEX_RANGE (views, buffers, sparse indices),
 * AMX_ERR_INVALID_DATA for data outside its view or buffer, AMX_ERR_LIMIT. */
amx_result amx__gltf_accessor_read(amx_gltf_doc *d, uint32_t index, const amx_gltf_accessor_rule *rule,
                                   amx_gltf_floats *out, const char *what);
void amx__gltf_floats_free(amx_gltf_doc *d, amx_gltf_floats *f);
/* The element count of accessor `index` (>= 1), without reading its data. */
amx_result amx__gltf_accessor_count(amx_gltf_doc *d, uint32_t index, uint32_t *count, const char *what);

/* ---- nodes (gltf_nodes.c) ---- */

/* Reads every node: unique names, TRS (or decomposed matrix), parents from
 * children lists (AMX_ERR_INDEX_RANGE, AMX_ERR_INVALID_DATA for two parents,
 * AMX_ERR_CYCLE), AMX_ERR_LIMIT above max_nodes. */
amx_result amx__gltf_nodes_load(amx_gltf_doc *d);
void amx__gltf_nodes_free(amx_gltf_doc *d);
/* Morph target count of a mesh (its weights, else its first primitive's
 * targets), 0 when unknown. */
uint32_t amx__gltf_mesh_target_count(const amx_gltf_doc *d, uint32_t mesh);
/* A glTF column-major 4x4 matrix as an affine 3x4 (the last row, 0 0 0 1, dropped). */
amx_mat34 amx__gltf_mat34(const float m[16]);

/* ---- animations and skins (gltf_animation.c, gltf_skin.c) ---- */

/* Builds every animation; *out is an array of *count animations (d->alloc). */
amx_result amx__gltf_animations_build(amx_gltf_doc *d, amx_animation ***out, uint32_t *count);
/* Builds every skin's skeleton and its unique name. */
amx_result amx__gltf_skins_build(amx_gltf_doc *d, amx_skeleton ***out, char ***names, size_t **name_sizes,
                                 uint32_t *count);

/* Wraps the error `inner` of another module: code kept, "<what>: <message>". */
amx_result amx__gltf_wrap(amx_gltf_doc *d, amx_result code, const amx_error *inner, const char *what);

/* Allocation helpers through d->alloc (count * size, overflow-checked; NULL on failure). */
void *amx__gltf_alloc_array(amx_gltf_doc *d, size_t count, size_t size);
void amx__gltf_free_array(amx_gltf_doc *d, void *p, size_t count, size_t size);
/* AMX_ERR_OUT_OF_MEMORY with a message naming what. */
amx_result amx__gltf_oom(amx_gltf_doc *d, const char *what);

#endif /* AMX_GLTF_INTERNAL_H */
