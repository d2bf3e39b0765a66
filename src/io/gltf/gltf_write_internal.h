/* Private to the glTF writer (gltf.h, "writing"): the document being written
 * and what its files share. Not installed.
 *
 * The JSON is built as a cJSON tree (cJSON allocates with malloc, see gltf.h);
 * the binary buffer and every other array with w->alloc. Functions returning
 * amx_result fill w->err with a message naming the object and leave the
 * document to gltf_write.c, which frees it whatever happened. */
#ifndef AMX_GLTF_WRITE_INTERNAL_H
#define AMX_GLTF_WRITE_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>

#include "gltf_internal.h"

typedef struct amx_gltf_writer {
    amx_allocator alloc;
    amx_error *err;
    amx_gltf_write_options options;
    amx_gltf_write_report report;
    const amx_asset *asset;
    cJSON *root, *nodes, *accessors, *views, *animations;
    unsigned char *bin; /* the buffer, 4-byte aligned entries */
    size_t bin_size, bin_capacity;
    /* By node index, [node_count] of node_capacity: */
    const char **node_names; /* the node object's copy (in the cJSON tree), or the character doc's unique name */
    cJSON **node_objects;    /* the node's object in w->nodes */
    uint32_t *parent;        /* AMX_GLTF_NONE for a root */
    amx__hash_index by_name; /* node indices under the hash of their name */
    uint32_t node_count, node_capacity;
    uint32_t view_count, accessor_count; /* entries of w->views and w->accessors */
    bool onto; /* writing onto a character's document: its nodes only, names borrowed from its doc */
} amx_gltf_writer;

/* ---- gltf_write.c ---- */

/* The node named `name`, or AMX_GLTF_NONE. */
uint32_t amx__gltf_wnode_find(const amx_gltf_writer *w, const char *name);
/* Adds a root node named `name` with the identity rest pose (its index in *out). */
amx_result amx__gltf_wnode_add_root(amx_gltf_writer *w, const char *name, uint32_t *out);
/* Appends `count` elements of `components` floats (one bufferView, one FLOAT
 * accessor of glTF type `type`); min and max (per component) when with_bounds.
 * The accessor's index in *out. */
amx_result amx__gltf_waccessor(amx_gltf_writer *w, const float *data, uint32_t count, uint32_t components,
                               const char *type, bool with_bounds, uint32_t *out);

/* ---- gltf_write_anim.c ---- */

/* The asset's animations into w->animations (created when one is written). */
amx_result amx__gltf_write_animations(amx_gltf_writer *w);

#endif /* AMX_GLTF_WRITE_INTERNAL_H */
