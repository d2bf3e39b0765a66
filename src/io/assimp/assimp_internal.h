/* Private to the Assimp importer (compiled only when AMX_HAVE_ASSIMP): the
 * scene's node hierarchy flattened in pre-order, name lookup, and the two
 * builders (skeleton, animations). Not installed. */
#ifndef AMX_ASSIMP_INTERNAL_H
#define AMX_ASSIMP_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <assimp/scene.h>

#include "animix/alloc.h"
#include "animix/animation.h"
#include "animix/result.h"
#include "animix/skeleton.h"

/* Most nodes a scene may have (a bound for the flattening, far above real files). */
#define AI_IMPORT_MAX_NODES (1u << 22)

typedef struct ai_node_entry {
    const struct aiNode *node;
    int32_t parent;       /* flat index, -1 for the scene root */
    uint32_t subtree_end; /* one past the node's last descendant (pre-order) */
    int32_t bone;         /* index in the skeleton, -1 when not part of it */
    const struct aiMatrix4x4 *offset; /* first mesh bone's offset matrix, or NULL */
    bool marked;          /* animated or a mesh bone */
    const char *bone_name; /* NUL-terminated, when bone >= 0 */
} ai_node_entry;

/* A node name (aiString: explicit length) with its flat index, sorted by (name, index). */
typedef struct ai_name_entry {
    const struct aiString *name;
    uint32_t index;
} ai_name_entry;

typedef struct ai_scene_map {
    amx_allocator allocator;
    const struct aiScene *scene;
    ai_node_entry *nodes; /* [node_count], pre-order: parents first, subtrees contiguous */
    uint32_t node_count, node_capacity;
    ai_name_entry *by_name; /* [node_count] */
    char *names;            /* bone names block */
    size_t names_size;
    uint32_t bone_count;
    int32_t skeleton_root; /* flat index of the skeleton's root node, -1 when no skeleton */
} ai_scene_map;

/* Flattens the hierarchy, marks animated nodes and mesh bones, chooses the
 * skeleton's nodes and names them. */
amx_result amx__assimp_map_build(ai_scene_map *map, const struct aiScene *scene, const amx_allocator *allocator,
                        amx_error *err);
void amx__assimp_map_free(ai_scene_map *map);
/* The first node (in pre-order) of that name, or -1. */
int32_t amx__assimp_map_find(const ai_scene_map *map, const struct aiString *name);
/* The skeleton of the chosen nodes (*out NULL when there is none). */
amx_result amx__assimp_build_skeleton(const ai_scene_map *map, amx_skeleton **out, amx_error *err);

/* The channel name prefix for an animated node: its bone name, or the raw name. */
const char *amx__assimp_map_channel_node_name(const ai_scene_map *map, const struct aiString *name);

/* Animation `index` of the scene named `name`. */
amx_result amx__assimp_build_animation(const ai_scene_map *map, uint32_t index, const char *name, amx_animation **out,
                              amx_error *err);

/* An Assimp string's length, never beyond its buffer. */
uint32_t amx__assimp_string_length(const struct aiString *s);
/* Equality of two Assimp strings (by length and bytes). */
bool amx__assimp_string_equal(const struct aiString *a, const struct aiString *b);

#endif /* AMX_ASSIMP_INTERNAL_H */
