/* Skins -> skeletons. The parent of a joint is its nearest ancestor node that
 * is a joint of the same skin (-1 when there is none): found from the nodes'
 * preorder intervals (numbered once per document), the skin's joints sorted
 * by preorder and swept with a stack of open ancestors, O(k log k) per skin
 * of k joints whatever the depth of the hierarchy. Joints are emitted in
 * their skin order, except that a joint's parent chain is emitted before it,
 * so parents precede children and an already ordered skin keeps its order.
 * Rest pose: the node's TRS; inverse bind matrices: the skin's MAT4 accessor
 * (column-major, last row dropped), identity when absent. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gltf_internal.h"

#define GLTF_UNKNOWN (AMX_GLTF_NONE - 1u)

/* Per-document scratch, indexed by node. A node's descendants are the nodes
 * numbered in [enter, leave) of the preorder. */
typedef struct skin_scratch {
    uint32_t *joint_of; /* joint index in the current skin, or AMX_GLTF_NONE */
    uint32_t *enter;    /* preorder number */
    uint32_t *leave;    /* enter + the size of the node's subtree */
    uint32_t *root_of;  /* the root of the node's tree */
    uint32_t *stack;
    uint64_t *keys;     /* a skin's (enter << 32 | joint), sorted */
} skin_scratch;

/* Per-skin arrays, indexed by joint. */
typedef struct skin_joints {
    uint32_t count;
    uint32_t *node;     /* glTF node of each joint */
    uint32_t *parent;   /* parent joint or AMX_GLTF_NONE */
    uint32_t *order;    /* joints in emission order */
    uint32_t *position; /* emission position of each joint */
    amx_mat34 *inverse_bind;
    amx_bone_desc *bones;
} skin_joints;

/* children[first[p] .. first[p + 1]) are the children of node p (CSR). */
static void list_children(const amx_gltf_doc *d, uint32_t *first, uint32_t *children)
{
    size_t n = d->node_count;
    memset(first, 0, (n + 1) * sizeof *first);
    for (size_t i = 0; i < n; i++)
        if (d->nodes[i].parent != AMX_GLTF_NONE)
            first[d->nodes[i].parent + 1]++;
    for (size_t p = 0; p < n; p++)
        first[p + 1] += first[p];
    for (size_t i = 0; i < n; i++) { /* first[p] moves past p's children, then is restored */
        uint32_t p = d->nodes[i].parent;
        if (p != AMX_GLTF_NONE)
            children[first[p]++] = (uint32_t)i;
    }
    for (size_t p = n; p > 0; p--)
        first[p] = first[p - 1];
    first[0] = 0;
}

/* Preorder numbers of the forest (acyclic: checked with the nodes), by an
 * explicit stack: no recursion however deep. next[] is scratch. */
static void number_preorder(const amx_gltf_doc *d, skin_scratch *s, const uint32_t *first, const uint32_t *children,
                            uint32_t *next)
{
    uint32_t counter = 0;
    for (uint32_t root = 0; root < d->node_count; root++) {
        if (d->nodes[root].parent != AMX_GLTF_NONE)
            continue;
        uint32_t top = 0;
        s->stack[top++] = root;
        s->root_of[root] = root;
        s->enter[root] = counter++;
        next[root] = first[root];
        while (top > 0) {
            uint32_t n = s->stack[top - 1];
            if (next[n] == first[n + 1]) {
                s->leave[n] = counter;
                top--;
                continue;
            }
            uint32_t c = children[next[n]++];
            s->root_of[c] = root;
            s->enter[c] = counter++;
            next[c] = first[c];
            s->stack[top++] = c;
        }
    }
}

static amx_result scratch_init(amx_gltf_doc *d, skin_scratch *s)
{
    size_t n = d->node_count;
    s->joint_of = (uint32_t *)amx__gltf_alloc_array(d, n, sizeof(uint32_t));
    s->enter = (uint32_t *)amx__gltf_alloc_array(d, n, sizeof(uint32_t));
    s->leave = (uint32_t *)amx__gltf_alloc_array(d, n, sizeof(uint32_t));
    s->root_of = (uint32_t *)amx__gltf_alloc_array(d, n, sizeof(uint32_t));
    s->stack = (uint32_t *)amx__gltf_alloc_array(d, n, sizeof(uint32_t));
    s->keys = (uint64_t *)amx__gltf_alloc_array(d, n, sizeof(uint64_t));
    uint32_t *first = (uint32_t *)amx__gltf_alloc_array(d, n + 1, sizeof(uint32_t));
    uint32_t *children = (uint32_t *)amx__gltf_alloc_array(d, n, sizeof(uint32_t));
    uint32_t *next = (uint32_t *)amx__gltf_alloc_array(d, n, sizeof(uint32_t));
    amx_result r = AMX_OK;
    if (!s->joint_of || !s->enter || !s->leave || !s->root_of || !s->stack || !s->keys || !first || !children ||
        !next)
        r = amx__gltf_oom(d, "skins");
    if (r == AMX_OK) {
        for (size_t i = 0; i < n; i++)
            s->joint_of[i] = AMX_GLTF_NONE;
        list_children(d, first, children);
        number_preorder(d, s, first, children, next);
    }
    amx__gltf_free_array(d, first, n + 1, sizeof(uint32_t));
    amx__gltf_free_array(d, children, n, sizeof(uint32_t));
    amx__gltf_free_array(d, next, n, sizeof(uint32_t));
    return r;
}

static void scratch_free(amx_gltf_doc *d, skin_scratch *s)
{
    amx__gltf_free_array(d, s->joint_of, d->node_count, sizeof(uint32_t));
    amx__gltf_free_array(d, s->enter, d->node_count, sizeof(uint32_t));
    amx__gltf_free_array(d, s->leave, d->node_count, sizeof(uint32_t));
    amx__gltf_free_array(d, s->root_of, d->node_count, sizeof(uint32_t));
    amx__gltf_free_array(d, s->stack, d->node_count, sizeof(uint32_t));
    amx__gltf_free_array(d, s->keys, d->node_count, sizeof(uint64_t));
}

static amx_result joints_alloc(amx_gltf_doc *d, skin_joints *j, uint32_t count)
{
    j->count = count;
    j->node = (uint32_t *)amx__gltf_alloc_array(d, count, sizeof(uint32_t));
    j->parent = (uint32_t *)amx__gltf_alloc_array(d, count, sizeof(uint32_t));
    j->order = (uint32_t *)amx__gltf_alloc_array(d, count, sizeof(uint32_t));
    j->position = (uint32_t *)amx__gltf_alloc_array(d, count, sizeof(uint32_t));
    j->inverse_bind = (amx_mat34 *)amx__gltf_alloc_array(d, count, sizeof(amx_mat34));
    j->bones = (amx_bone_desc *)amx__gltf_alloc_array(d, count, sizeof(amx_bone_desc));
    if (!j->node || !j->parent || !j->order || !j->position || !j->inverse_bind || !j->bones) {
        amx__gltf_free_array(d, j->node, count, sizeof(uint32_t));
        j->node = NULL;
        return amx__gltf_oom(d, "skin joints");
    }
    for (uint32_t k = 0; k < count; k++)
        j->node[k] = AMX_GLTF_NONE;
    return AMX_OK;
}

static void joints_free(amx_gltf_doc *d, skin_joints *j)
{
    amx__gltf_free_array(d, j->node, j->count, sizeof(uint32_t));
    amx__gltf_free_array(d, j->parent, j->count, sizeof(uint32_t));
    amx__gltf_free_array(d, j->order, j->count, sizeof(uint32_t));
    amx__gltf_free_array(d, j->position, j->count, sizeof(uint32_t));
    amx__gltf_free_array(d, j->inverse_bind, j->count, sizeof(amx_mat34));
    amx__gltf_free_array(d, j->bones, j->count, sizeof(amx_bone_desc));
    memset(j, 0, sizeof *j);
}

/* Reads the joint list into j->node and marks scratch->joint_of. */
static amx_result read_joints(amx_gltf_doc *d, const cJSON *array, skin_joints *j, skin_scratch *s,
                              const char *what)
{
    uint32_t k = 0;
    amx_result r = AMX_OK;
    for (const cJSON *e = array->child; e && k < j->count; e = e->next, k++) {
        char joint_what[AMX_GLTF_WHAT_SIZE + 24];
        snprintf(joint_what, sizeof joint_what, "%s joints[%u]", what, k);
        r = amx__gltf_index_item(d, e, d->node_count, &j->node[k], joint_what);
        if (r != AMX_OK)
            break;
        if (s->joint_of[j->node[k]] != AMX_GLTF_NONE) {
            r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: node %u is listed twice (joints %u and %u)", what,
                          j->node[k], s->joint_of[j->node[k]], k);
            break;
        }
        s->joint_of[j->node[k]] = k;
    }
    return r;
}

static int compare_keys(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* j->parent of every joint: the joints in preorder, each one's nearest joint
 * ancestor is the innermost open one on the stack (those whose interval does
 * not hold it are closed first). */
static void find_parents(skin_scratch *s, skin_joints *j)
{
    for (uint32_t k = 0; k < j->count; k++)
        s->keys[k] = (uint64_t)s->enter[j->node[k]] << 32 | k;
    qsort(s->keys, j->count, sizeof *s->keys, compare_keys);
    uint32_t top = 0;
    for (uint32_t e = 0; e < j->count; e++) {
        uint32_t k = (uint32_t)(s->keys[e] & 0xFFFFFFFFu), at = s->enter[j->node[k]];
        while (top > 0 && s->leave[j->node[s->stack[top - 1]]] <= at)
            top--;
        j->parent[k] = top > 0 ? s->stack[top - 1] : AMX_GLTF_NONE;
        s->stack[top++] = k;
    }
}

/* glTF's rules on the hierarchy (as the Khronos validator checks them), the
 * joints sorted in preorder by find_parents: they share a root when the
 * first and the last lie in one tree (a tree's preorder numbers are one
 * interval), and skin.skeleton, when given, holds every joint in its subtree
 * when it holds the first and the last. */
static amx_result check_hierarchy(amx_gltf_doc *d, const cJSON *skin, const skin_scratch *s, const skin_joints *j,
                                  const char *what)
{
    uint32_t first_k = (uint32_t)(s->keys[0] & 0xFFFFFFFFu), last_k = (uint32_t)(s->keys[j->count - 1] & 0xFFFFFFFFu);
    uint32_t first = j->node[first_k], last = j->node[last_k];
    if (s->root_of[first] != s->root_of[last])
        return amx__fail(d->err, AMX_ERR_INVALID_DATA,
                         "%s: joints %u and %u (nodes %u and %u) have no common root: they are in different trees",
                         what, first_k, last_k, first, last);
    uint32_t root;
    amx_result r = amx__gltf_index(d, skin, "skeleton", d->node_count, false, &root, what);
    if (r != AMX_OK || root == AMX_GLTF_NONE)
        return r;
    bool holds_first = s->enter[root] <= s->enter[first], holds_last = s->enter[last] < s->leave[root];
    if (holds_first && holds_last)
        return AMX_OK;
    uint32_t k = holds_first ? last_k : first_k;
    return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: skeleton node %u is not an ancestor of joint %u (node %u)",
                     what, root, k, j->node[k]);
}

/* Emission order: each joint after its parent chain. */
static void order_joints(skin_joints *j, uint32_t *chain)
{
    uint32_t emitted = 0;
    for (uint32_t k = 0; k < j->count; k++)
        j->position[k] = AMX_GLTF_NONE;
    for (uint32_t k = 0; k < j->count; k++) {
        uint32_t len = 0;
        for (uint32_t c = k; c != AMX_GLTF_NONE && j->position[c] == AMX_GLTF_NONE; c = j->parent[c]) {
            chain[len++] = c;
            j->position[c] = GLTF_UNKNOWN; /* on the chain */
        }
        while (len > 0) {
            uint32_t c = chain[--len];
            j->position[c] = emitted;
            j->order[emitted++] = c;
        }
    }
}

static amx_result read_inverse_binds(amx_gltf_doc *d, const cJSON *skin, skin_joints *j, const char *what)
{
    uint32_t index;
    amx_result r = amx__gltf_index(d, skin, "inverseBindMatrices", d->accessor_count, false, &index, what);
    if (r != AMX_OK)
        return r;
    for (uint32_t k = 0; k < j->count; k++)
        j->inverse_bind[k] = amx_mat34_identity();
    if (index == AMX_GLTF_NONE)
        return AMX_OK;
    char acc_what[AMX_GLTF_WHAT_SIZE + 24];
    snprintf(acc_what, sizeof acc_what, "%s inverseBindMatrices", what);
    amx_gltf_accessor_rule rule = {AMX_GLTF_MAT4, false, false, 0, false};
    amx_gltf_floats m = {0};
    r = amx__gltf_accessor_read(d, index, &rule, &m, acc_what);
    if (r == AMX_OK && m.count < j->count)
        r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: %u matrices for %u joints", acc_what, m.count, j->count);
    for (uint32_t k = 0; r == AMX_OK && k < j->count; k++) {
        const float *src = m.v + (size_t)k * 16;
        if (!amx__all_finite(src, 16)) {
            r = amx__fail(d->err, AMX_ERR_NON_FINITE, "%s: matrix %u is not finite", acc_what, k);
            break;
        }
        j->inverse_bind[k] = amx__gltf_mat34(src);
    }
    amx__gltf_floats_free(d, &m);
    return r;
}

static void fill_bones(const amx_gltf_doc *d, skin_joints *j)
{
    for (uint32_t e = 0; e < j->count; e++) {
        uint32_t k = j->order[e];
        const amx_gltf_node *node = &d->nodes[j->node[k]];
        amx_bone_desc *b = &j->bones[e];
        memset(b, 0, sizeof *b);
        b->name = d->node_names[j->node[k]];
        b->parent = j->parent[k] == AMX_GLTF_NONE ? -1 : (int32_t)j->position[j->parent[k]];
        b->pos = node->translation;
        b->rot = node->rotation;
        b->scale = node->scale;
        b->inverse_bind = &j->inverse_bind[k];
    }
}

static amx_result joint_list(amx_gltf_doc *d, const cJSON *skin, const cJSON **array, uint32_t *count,
                             const char *what)
{
    amx_result r = amx__gltf_array(d, skin, "joints", array, count, what);
    if (r == AMX_OK && *count == 0)
        r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: no joints", what);
    if (r == AMX_OK && *count > AMX_SKELETON_MAX_BONES)
        r = amx__fail(d->err, AMX_ERR_LIMIT, "%s: %u joints, more than %u", what, *count, AMX_SKELETON_MAX_BONES);
    return r;
}

static amx_result build_skin(amx_gltf_doc *d, const cJSON *skin, uint32_t index, skin_scratch *s,
                             amx_skeleton **out)
{
    char what[AMX_GLTF_WHAT_SIZE];
    snprintf(what, sizeof what, "skin %u", index);
    const cJSON *array;
    uint32_t count;
    skin_joints j;
    memset(&j, 0, sizeof j);
    amx_result r = joint_list(d, skin, &array, &count, what);
    if (r == AMX_OK)
        r = joints_alloc(d, &j, count);
    if (r == AMX_OK)
        r = read_joints(d, array, &j, s, what);
    if (r == AMX_OK)
        r = read_inverse_binds(d, skin, &j, what);
    if (r == AMX_OK) {
        find_parents(s, &j);
        r = check_hierarchy(d, skin, s, &j, what);
    }
    if (r == AMX_OK) {
        order_joints(&j, s->stack);
        fill_bones(d, &j);
        amx_error inner = {AMX_OK, ""};
        r = amx_skeleton_create(j.bones, count, &d->alloc, out, &inner);
        if (r != AMX_OK)
            r = amx__gltf_wrap(d, r, &inner, what);
    }
    for (uint32_t k = 0; j.node && k < count; k++) /* unmark this skin's joints */
        if (j.node[k] < d->node_count && s->joint_of[j.node[k]] == k)
            s->joint_of[j.node[k]] = AMX_GLTF_NONE;
    joints_free(d, &j);
    return r;
}

/* Skeleton names: the skin's name or "skin<i>", deduplicated. */
static amx_result skin_names(amx_gltf_doc *d, const cJSON **table, uint32_t count, char **names, size_t *sizes)
{
    amx_result r = AMX_OK;
    for (uint32_t i = 0; i < count && r == AMX_OK; i++) {
        char what[AMX_GLTF_WHAT_SIZE];
        const char *name = NULL;
        snprintf(what, sizeof what, "skin %u", i);
        r = amx__gltf_string(d, table[i], "name", &name, what);
        if (r == AMX_OK)
            r = amx__gltf_base_name(d, name, "skin", i, &names[i], &sizes[i]);
    }
    return r == AMX_OK ? amx__gltf_dedupe_names(d, names, sizes, count, "skin") : r;
}

static amx_result build_all(amx_gltf_doc *d, const cJSON **table, uint32_t count, amx_skeleton **skeletons)
{
    skin_scratch s;
    memset(&s, 0, sizeof s);
    amx_result r = scratch_init(d, &s);
    uint32_t built = 0;
    while (r == AMX_OK && built < count) {
        r = build_skin(d, table[built], built, &s, &skeletons[built]);
        if (r == AMX_OK)
            built++;
    }
    if (r != AMX_OK)
        for (uint32_t i = 0; i < built; i++)
            amx_skeleton_free(skeletons[i]);
    scratch_free(d, &s);
    return r;
}

amx_result amx__gltf_skins_build(amx_gltf_doc *d, amx_skeleton ***out, char ***names, size_t **name_sizes,
                                 uint32_t *count)
{
    const cJSON **table = NULL;
    uint32_t n = 0;
    amx_result r = amx__gltf_table(d, "skins", &table, &n);
    *out = NULL;
    *names = NULL;
    *name_sizes = NULL;
    *count = 0;
    if (r != AMX_OK || n == 0)
        return r;
    amx_skeleton **skeletons = (amx_skeleton **)amx__gltf_alloc_array(d, n, sizeof *skeletons);
    char **skin_name = (char **)amx__gltf_alloc_array(d, n, sizeof *skin_name);
    size_t *sizes = (size_t *)amx__gltf_alloc_array(d, n, sizeof *sizes);
    if (skin_name)
        memset(skin_name, 0, n * sizeof *skin_name);
    if (sizes)
        memset(sizes, 0, n * sizeof *sizes);
    if (!skeletons || !skin_name || !sizes)
        r = amx__gltf_oom(d, "skins");
    if (r == AMX_OK)
        r = skin_names(d, table, n, skin_name, sizes);
    if (r == AMX_OK)
        r = build_all(d, table, n, skeletons);
    amx__gltf_free_array(d, (void *)table, n, sizeof *table);
    if (r != AMX_OK) {
        amx__gltf_free_names(d, skin_name, sizes, n);
        amx__gltf_free_array(d, skeletons, n, sizeof *skeletons);
        return r;
    }
    *out = skeletons;
    *names = skin_name;
    *name_sizes = sizes;
    *count = n;
    return AMX_OK;
}
