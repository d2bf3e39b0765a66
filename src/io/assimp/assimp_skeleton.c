/* Assimp scene -> skeleton. The node tree is flattened in pre-order (an
 * explicit stack, no recursion: parents come first and every subtree is a
 * contiguous range). The skeleton is the smallest part of the tree that holds
 * the scene's root node, every animated node and every mesh bone: the nodes
 * on the paths from the root down to them (rooted at the scene root so that
 * no ancestor's transform is lost: model space = scene space, and Assimp's
 * bone offset matrices, mesh space -> bone space, are the inverse binds as
 * they are). Rest pose: each node's local transform decomposed to T R S
 * (shear is dropped; a mirror becomes a negative x scale). Inverse bind: the
 * mesh bone's offset matrix when the node is a bone, else computed by
 * amx_skeleton_create from the rest pose. Bone names are the node names; an
 * empty name becomes "node<i>" and a repeated one "<name>#<i>" (i: the node's
 * pre-order index). */
#if AMX_HAVE_ASSIMP

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/math.h"
#include "assimp_internal.h"
#include "internal.h"

uint32_t amx__assimp_string_length(const struct aiString *s)
{
    return s->length < (uint32_t)sizeof s->data ? s->length : (uint32_t)sizeof s->data - 1u;
}

bool amx__assimp_string_equal(const struct aiString *a, const struct aiString *b)
{
    return amx__assimp_string_length(a) == amx__assimp_string_length(b) && memcmp(a->data, b->data, amx__assimp_string_length(a)) == 0;
}

static int compare_names(const struct aiString *a, const struct aiString *b)
{
    uint32_t na = amx__assimp_string_length(a), nb = amx__assimp_string_length(b);
    int c = memcmp(a->data, b->data, na < nb ? na : nb);
    if (c != 0)
        return c;
    return na < nb ? -1 : (na > nb ? 1 : 0);
}

static int compare_name_entries(const void *pa, const void *pb)
{
    const ai_name_entry *a = (const ai_name_entry *)pa, *b = (const ai_name_entry *)pb;
    int c = compare_names(a->name, b->name);
    if (c != 0)
        return c;
    return a->index < b->index ? -1 : (a->index > b->index ? 1 : 0);
}

/* Index in by_name of the first entry not below name. */
static uint32_t lower_bound(const ai_scene_map *map, const struct aiString *name)
{
    uint32_t lo = 0, hi = map->node_count;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        if (compare_names(map->by_name[mid].name, name) < 0)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return lo;
}

int32_t amx__assimp_map_find(const ai_scene_map *map, const struct aiString *name)
{
    uint32_t at = lower_bound(map, name);
    if (at < map->node_count && amx__assimp_string_equal(map->by_name[at].name, name))
        return (int32_t)map->by_name[at].index;
    return -1;
}

const char *amx__assimp_map_channel_node_name(const ai_scene_map *map, const struct aiString *name)
{
    int32_t node = amx__assimp_map_find(map, name);
    if (node >= 0 && map->nodes[node].bone >= 0)
        return map->nodes[node].bone_name;
    return name->data;
}

void amx__assimp_map_free(ai_scene_map *map)
{
    amx__free(&map->allocator, map->nodes, (size_t)map->node_capacity * sizeof(ai_node_entry));
    amx__free(&map->allocator, map->by_name, (size_t)map->node_count * sizeof(ai_name_entry));
    amx__free(&map->allocator, map->names, map->names_size);
    map->nodes = NULL;
    map->by_name = NULL;
    map->names = NULL;
}

/* Grows an array of `elem`-byte items to hold `need` items (capacity doubles). */
static bool grow_array(const amx_allocator *a, void **items, uint32_t *capacity, size_t elem, uint32_t count,
                       uint32_t need)
{
    if (need <= *capacity)
        return true;
    uint32_t cap = *capacity ? *capacity : 64u;
    while (cap < need)
        cap = cap > UINT32_MAX / 2u ? need : cap * 2u;
    void *grown = amx__alloc(a, (size_t)cap * elem, 16);
    if (!grown)
        return false;
    if (count)
        memcpy(grown, *items, (size_t)count * elem);
    amx__free(a, *items, (size_t)*capacity * elem);
    *items = grown;
    *capacity = cap;
    return true;
}

typedef struct ai_stack_item {
    const struct aiNode *node;
    int32_t parent;
} ai_stack_item;

static amx_result push_node(ai_scene_map *map, const struct aiNode *node, int32_t parent, amx_error *err)
{
    if (map->node_count >= AI_IMPORT_MAX_NODES)
        return amx__fail(err, AMX_ERR_LIMIT, "assimp: more than %u nodes", AI_IMPORT_MAX_NODES);
    if (!grow_array(&map->allocator, (void **)&map->nodes, &map->node_capacity, sizeof(ai_node_entry),
                    map->node_count, map->node_count + 1u))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "assimp: out of memory for %u nodes", map->node_count + 1u);
    ai_node_entry *e = &map->nodes[map->node_count++];
    memset(e, 0, sizeof *e);
    e->node = node;
    e->parent = parent;
    e->bone = -1;
    return AMX_OK;
}

/* Pre-order: pop a node, append it, push its children last-first. */
static amx_result flatten(ai_scene_map *map, amx_error *err)
{
    ai_stack_item *stack = NULL;
    uint32_t depth = 0, capacity = 0;
    amx_result r = AMX_OK;
    if (!grow_array(&map->allocator, (void **)&stack, &capacity, sizeof *stack, 0, 1))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "assimp: out of memory");
    stack[depth++] = (ai_stack_item){map->scene->mRootNode, -1};
    while (depth > 0 && r == AMX_OK) {
        ai_stack_item item = stack[--depth];
        int32_t index = (int32_t)map->node_count;
        r = push_node(map, item.node, item.parent, err);
        uint32_t children = item.node->mChildren ? item.node->mNumChildren : 0;
        if (r == AMX_OK && children > AI_IMPORT_MAX_NODES)
            r = amx__fail(err, AMX_ERR_LIMIT, "assimp: a node with %u children", children);
        if (r == AMX_OK && !grow_array(&map->allocator, (void **)&stack, &capacity, sizeof *stack, depth,
                                       depth + children))
            r = amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "assimp: out of memory");
        for (uint32_t c = children; r == AMX_OK && c-- > 0;)
            if (item.node->mChildren[c])
                stack[depth++] = (ai_stack_item){item.node->mChildren[c], index};
    }
    amx__free(&map->allocator, stack, (size_t)capacity * sizeof *stack);
    return r;
}

static amx_result index_names(ai_scene_map *map, amx_error *err)
{
    size_t size = (size_t)map->node_count * sizeof(ai_name_entry);
    map->by_name = (ai_name_entry *)amx__alloc(&map->allocator, size, _Alignof(ai_name_entry));
    if (!map->by_name)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "assimp: out of memory (%zu bytes)", size);
    for (uint32_t i = 0; i < map->node_count; i++) {
        map->by_name[i].name = &map->nodes[i].node->mName;
        map->by_name[i].index = i;
        map->nodes[i].subtree_end = i + 1u;
    }
    qsort(map->by_name, map->node_count, sizeof(ai_name_entry), compare_name_entries);
    for (uint32_t i = map->node_count; i-- > 1;) {
        ai_node_entry *parent = &map->nodes[map->nodes[i].parent];
        if (map->nodes[i].subtree_end > parent->subtree_end)
            parent->subtree_end = map->nodes[i].subtree_end;
    }
    return AMX_OK;
}

/* Marks the nodes animations drive and the nodes meshes are skinned to. */
static void mark_nodes(ai_scene_map *map)
{
    const struct aiScene *scene = map->scene;
    for (uint32_t a = 0; scene->mAnimations && a < scene->mNumAnimations; a++) {
        const struct aiAnimation *anim = scene->mAnimations[a];
        for (uint32_t c = 0; anim && anim->mChannels && c < anim->mNumChannels; c++) {
            int32_t node = anim->mChannels[c] ? amx__assimp_map_find(map, &anim->mChannels[c]->mNodeName) : -1;
            if (node >= 0)
                map->nodes[node].marked = true;
        }
    }
    for (uint32_t m = 0; scene->mMeshes && m < scene->mNumMeshes; m++) {
        const struct aiMesh *mesh = scene->mMeshes[m];
        for (uint32_t b = 0; mesh && mesh->mBones && b < mesh->mNumBones; b++) {
            const struct aiBone *bone = mesh->mBones[b];
            int32_t node = bone ? amx__assimp_map_find(map, &bone->mName) : -1;
            if (node < 0)
                continue;
            map->nodes[node].marked = true;
            if (!map->nodes[node].offset)
                map->nodes[node].offset = &bone->mOffsetMatrix;
        }
    }
}

static bool any_marked(const ai_scene_map *map)
{
    for (uint32_t i = 0; i < map->node_count; i++)
        if (map->nodes[i].marked)
            return true;
    return false;
}

/* Bone indices, in pre-order, for the root and every node on a path from it
 * to a marked node. */
static void choose_bones(ai_scene_map *map)
{
    const int32_t kept = 0; /* provisional mark, replaced by the bone index */
    const uint32_t root = (uint32_t)map->skeleton_root;
    const uint32_t end = map->nodes[root].subtree_end;
    for (uint32_t i = end; i-- > root + 1u;) { /* children before parents */
        ai_node_entry *e = &map->nodes[i];
        if (e->marked)
            e->bone = kept;
        if (e->bone == kept)
            map->nodes[e->parent].bone = kept;
    }
    map->nodes[root].bone = kept;
    uint32_t count = 0;
    for (uint32_t i = root; i < end; i++)
        if (map->nodes[i].bone == kept)
            map->nodes[i].bone = (int32_t)count++;
    map->bone_count = count;
}

/* taken[i]: a node before node i with the same name is a bone. One pass over
 * by_name, whose entries of one name are sorted by index. */
static void names_taken_before(const ai_scene_map *map, bool *taken)
{
    bool bone_seen = false;
    for (uint32_t k = 0; k < map->node_count; k++) {
        if (k == 0 || !amx__assimp_string_equal(map->by_name[k - 1].name, map->by_name[k].name))
            bone_seen = false;
        uint32_t i = map->by_name[k].index;
        taken[i] = bone_seen;
        if (map->nodes[i].bone >= 0)
            bone_seen = true;
    }
}

/* Writes the bone names into one block: "<name>", "node<i>" or "<name>#<i>". */
static amx_result name_bones(ai_scene_map *map, amx_error *err)
{
    size_t size = 0;
    for (uint32_t i = 0; i < map->node_count; i++)
        if (map->nodes[i].bone >= 0)
            size += (size_t)amx__assimp_string_length(&map->nodes[i].node->mName) + 16u;
    size_t taken_size = (size_t)map->node_count * sizeof(bool);
    bool *taken = (bool *)amx__alloc(&map->allocator, taken_size, _Alignof(bool));
    map->names = taken ? (char *)amx__alloc(&map->allocator, size, 1) : NULL;
    if (!map->names) {
        amx__free(&map->allocator, taken, taken_size);
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "assimp: out of memory (%zu bytes)", size);
    }
    map->names_size = size;
    names_taken_before(map, taken);
    char *cursor = map->names;
    for (uint32_t i = 0; i < map->node_count; i++) {
        ai_node_entry *e = &map->nodes[i];
        if (e->bone < 0)
            continue;
        const struct aiString *name = &e->node->mName;
        const int len = (int)amx__assimp_string_length(name);
        size_t room = (size_t)len + 16u;
        int n;
        if (len == 0)
            n = snprintf(cursor, room, "node%u", i);
        else if (taken[i])
            n = snprintf(cursor, room, "%.*s#%u", len, name->data, i);
        else
            n = snprintf(cursor, room, "%.*s", len, name->data);
        e->bone_name = cursor;
        cursor += n > 0 ? (size_t)n + 1u : 1u;
    }
    amx__free(&map->allocator, taken, taken_size);
    return AMX_OK;
}

amx_result amx__assimp_map_build(ai_scene_map *map, const struct aiScene *scene, const amx_allocator *allocator,
                        amx_error *err)
{
    memset(map, 0, sizeof *map);
    map->allocator = *allocator;
    map->scene = scene;
    map->skeleton_root = -1;
    if (!scene->mRootNode)
        return AMX_OK;
    amx_result r = flatten(map, err);
    if (r == AMX_OK)
        r = index_names(map, err);
    if (r != AMX_OK)
        return r;
    mark_nodes(map);
    if (!any_marked(map))
        return AMX_OK;
    map->skeleton_root = 0; /* the scene root: no ancestor transform is lost */
    choose_bones(map);
    return name_bones(map, err);
}

/* Row-major aiMatrix4x4 (a1..d4) to a column-major affine matrix (bottom row dropped). */
static amx_mat34 mat34_from_ai(const struct aiMatrix4x4 *m)
{
    amx_mat34 r;
    const float cols[12] = {(float)m->a1, (float)m->b1, (float)m->c1, (float)m->a2, (float)m->b2, (float)m->c2,
                            (float)m->a3, (float)m->b3, (float)m->c3, (float)m->a4, (float)m->b4, (float)m->c4};
    memcpy(r.m, cols, sizeof cols);
    return r;
}

/* M = T R S: T from column 3, S from the column lengths (negative x for a
 * mirror), R from the orthonormalised columns. */
static void decompose_trs(const amx_mat34 *m, amx_vec3 *t, amx_quat *q, amx_vec3 *s)
{
    amx_vec3 x = amx_vec3_make(m->m[0], m->m[1], m->m[2]);
    amx_vec3 y = amx_vec3_make(m->m[3], m->m[4], m->m[5]);
    amx_vec3 z = amx_vec3_make(m->m[6], m->m[7], m->m[8]);
    *t = amx_vec3_make(m->m[9], m->m[10], m->m[11]);
    float det = amx_vec3_dot(x, amx_vec3_cross(y, z));
    float sx = amx_vec3_length(x);
    amx_mat34 rot = *m;
    if (det < 0.0f) {
        sx = -sx;
        for (int i = 0; i < 3; i++)
            rot.m[i] = -rot.m[i];
    }
    *s = amx_vec3_make(sx, amx_vec3_length(y), amx_vec3_length(z));
    *q = amx_quat_from_mat34(&rot);
}

amx_result amx__assimp_build_skeleton(const ai_scene_map *map, amx_skeleton **out, amx_error *err)
{
    *out = NULL;
    if (map->skeleton_root < 0 || map->bone_count == 0)
        return AMX_OK;
    if (map->bone_count > AMX_SKELETON_MAX_BONES)
        return amx__fail(err, AMX_ERR_LIMIT, "assimp: skeleton of %u nodes, more than %u", map->bone_count,
                         AMX_SKELETON_MAX_BONES);
    size_t bones_size = (size_t)map->bone_count * sizeof(amx_bone_desc);
    size_t binds_size = (size_t)map->bone_count * sizeof(amx_mat34);
    amx_bone_desc *bones = (amx_bone_desc *)amx__calloc(&map->allocator, bones_size, 16);
    amx_mat34 *binds = bones ? (amx_mat34 *)amx__alloc(&map->allocator, binds_size, 16) : NULL;
    if (!binds) {
        amx__free(&map->allocator, bones, bones_size);
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "assimp: out of memory for %u bones", map->bone_count);
    }
    for (uint32_t i = (uint32_t)map->skeleton_root; i < map->nodes[map->skeleton_root].subtree_end; i++) {
        const ai_node_entry *e = &map->nodes[i];
        if (e->bone < 0)
            continue;
        amx_bone_desc *b = &bones[e->bone];
        amx_mat34 local = mat34_from_ai(&e->node->mTransformation);
        b->name = e->bone_name;
        b->parent = i == (uint32_t)map->skeleton_root ? -1 : map->nodes[e->parent].bone;
        decompose_trs(&local, &b->pos, &b->rot, &b->scale);
        if (e->offset) {
            binds[e->bone] = mat34_from_ai(e->offset);
            b->inverse_bind = &binds[e->bone];
        }
    }
    amx_result r = amx_skeleton_create(bones, map->bone_count, &map->allocator, out, err);
    amx__free(&map->allocator, binds, binds_size);
    amx__free(&map->allocator, bones, bones_size);
    return r;
}

#else
typedef int amx_assimp_skeleton_disabled; /* keeps the translation unit non-empty */
#endif
