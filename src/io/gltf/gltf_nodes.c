/* Nodes: unique names, rest TRS, and the hierarchy (a set of disjoint trees:
 * every node has at most one parent, and no node is its own ancestor). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gltf_internal.h"

amx_mat34 amx__gltf_mat34(const float m[16])
{
    amx_mat34 out;
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 3; r++)
            out.m[3 * c + r] = m[4 * c + r];
    return out;
}

/* T * R * S of an affine matrix: translation = column 3, scale = column
 * lengths (z negative for a mirror), rotation = the orthonormalised 3x3. */
static void decompose(const amx_mat34 *m, amx_gltf_node *node)
{
    amx_vec3 x = amx_vec3_make(m->m[0], m->m[1], m->m[2]);
    amx_vec3 y = amx_vec3_make(m->m[3], m->m[4], m->m[5]);
    amx_vec3 z = amx_vec3_make(m->m[6], m->m[7], m->m[8]);
    float det = amx_vec3_dot(x, amx_vec3_cross(y, z));
    node->translation = amx_vec3_make(m->m[9], m->m[10], m->m[11]);
    node->scale = amx_vec3_make(amx_vec3_length(x), amx_vec3_length(y), amx_vec3_length(z));
    if (det < 0.0f)
        node->scale.z = -node->scale.z;
    node->rotation = amx_quat_from_mat34(m);
}

static amx_result read_trs(amx_gltf_doc *d, const cJSON *obj, amx_gltf_node *node, const char *what)
{
    float m[16], t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
    bool has_matrix, present;
    amx_result r = amx__gltf_floats(d, obj, "matrix", m, 16, &has_matrix, what);
    if (r == AMX_OK && has_matrix) {
        amx_mat34 affine = amx__gltf_mat34(m);
        decompose(&affine, node);
        return AMX_OK;
    }
    if (r == AMX_OK)
        r = amx__gltf_floats(d, obj, "translation", t, 3, &present, what);
    if (r == AMX_OK)
        r = amx__gltf_floats(d, obj, "rotation", q, 4, &present, what);
    if (r == AMX_OK)
        r = amx__gltf_floats(d, obj, "scale", s, 3, &present, what);
    node->translation = amx_vec3_make(t[0], t[1], t[2]);
    node->rotation = amx_quat_make(q[0], q[1], q[2], q[3]);
    node->scale = amx_vec3_make(s[0], s[1], s[2]);
    return r;
}

/* Sets the parent of every child listed by node i. */
static amx_result read_children(amx_gltf_doc *d, const cJSON *obj, uint32_t i, const char *what)
{
    const cJSON *children;
    uint32_t n;
    amx_result r = amx__gltf_array(d, obj, "children", &children, &n, what);
    uint32_t k = 0;
    for (const cJSON *e = children ? children->child : NULL; r == AMX_OK && e; e = e->next, k++) {
        char child_what[AMX_GLTF_WHAT_SIZE + 24];
        uint32_t child;
        snprintf(child_what, sizeof child_what, "%s children[%u]", what, k);
        r = amx__gltf_index_item(d, e, d->node_count, &child, child_what);
        if (r != AMX_OK)
            break;
        if (child == i)
            return amx__fail(d->err, AMX_ERR_CYCLE, "%s: the node is its own child", what);
        if (d->nodes[child].parent != AMX_GLTF_NONE)
            return amx__fail(d->err, AMX_ERR_INVALID_DATA, "node %u: child of both node %u and node %u", child,
                             d->nodes[child].parent, i);
        d->nodes[child].parent = i;
    }
    return r;
}

static amx_result read_node(amx_gltf_doc *d, const cJSON *obj, uint32_t i)
{
    char what[AMX_GLTF_WHAT_SIZE];
    const char *name = NULL;
    snprintf(what, sizeof what, "node %u", i);
    amx_result r = amx__gltf_string(d, obj, "name", &name, what);
    if (r == AMX_OK)
        r = amx__gltf_base_name(d, name, "node", i, &d->node_names[i], &d->node_name_sizes[i]);
    if (r == AMX_OK)
        r = amx__gltf_index(d, obj, "mesh", d->mesh_count, false, &d->nodes[i].mesh, what);
    if (r == AMX_OK)
        r = read_trs(d, obj, &d->nodes[i], what);
    return r;
}

/* Walks up from every node; a walk meeting a node stamped by itself has found
 * a cycle, one meeting a node of an earlier walk stops (already checked). O(n). */
static amx_result check_cycles(amx_gltf_doc *d)
{
    uint32_t *stamp = (uint32_t *)amx__gltf_alloc_array(d, d->node_count, sizeof *stamp);
    if (!stamp)
        return amx__gltf_oom(d, "nodes");
    memset(stamp, 0, d->node_count * sizeof *stamp);
    amx_result r = AMX_OK;
    for (uint32_t i = 0; i < d->node_count && r == AMX_OK; i++) {
        for (uint32_t n = i; n != AMX_GLTF_NONE; n = d->nodes[n].parent) {
            if (stamp[n] == i + 1) {
                r = amx__fail(d->err, AMX_ERR_CYCLE, "node %u: the node hierarchy has a cycle through it", n);
                break;
            }
            if (stamp[n] != 0)
                break;
            stamp[n] = i + 1;
        }
    }
    amx__gltf_free_array(d, stamp, d->node_count, sizeof *stamp);
    return r;
}

static amx_result allocate_nodes(amx_gltf_doc *d, uint32_t count)
{
    d->nodes = (amx_gltf_node *)amx__gltf_alloc_array(d, count, sizeof *d->nodes);
    d->node_names = (char **)amx__gltf_alloc_array(d, count, sizeof *d->node_names);
    d->node_name_sizes = (size_t *)amx__gltf_alloc_array(d, count, sizeof *d->node_name_sizes);
    if (!d->nodes || !d->node_names || !d->node_name_sizes) {
        d->node_count = count;
        if (d->node_names) /* nothing to free inside: mark the entries empty */
            memset(d->node_names, 0, count * sizeof *d->node_names);
        if (d->node_name_sizes)
            memset(d->node_name_sizes, 0, count * sizeof *d->node_name_sizes);
        return amx__gltf_oom(d, "nodes");
    }
    d->node_count = count;
    for (uint32_t i = 0; i < count; i++) {
        d->nodes[i].parent = AMX_GLTF_NONE;
        d->nodes[i].mesh = AMX_GLTF_NONE;
        d->node_names[i] = NULL;
        d->node_name_sizes[i] = 0;
    }
    return AMX_OK;
}

amx_result amx__gltf_nodes_load(amx_gltf_doc *d)
{
    const cJSON **table = NULL;
    uint32_t count = 0;
    amx_result r = amx__gltf_table(d, "nodes", &table, &count);
    if (r != AMX_OK || count == 0)
        return r;
    if (count > d->opt.max_nodes)
        r = amx__fail(d->err, AMX_ERR_LIMIT, "document: %u nodes, more than max_nodes %u", count, d->opt.max_nodes);
    if (r == AMX_OK)
        r = allocate_nodes(d, count);
    for (uint32_t i = 0; i < count && r == AMX_OK; i++)
        r = read_node(d, table[i], i);
    for (uint32_t i = 0; i < count && r == AMX_OK; i++) {
        char what[AMX_GLTF_WHAT_SIZE];
        snprintf(what, sizeof what, "node %u", i);
        r = read_children(d, table[i], i, what);
    }
    if (r == AMX_OK)
        r = check_cycles(d);
    if (r == AMX_OK)
        r = amx__gltf_dedupe_names(d, d->node_names, d->node_name_sizes, count, "node");
    amx__gltf_free_array(d, (void *)table, count, sizeof *table);
    return r;
}

void amx__gltf_nodes_free(amx_gltf_doc *d)
{
    if (d->node_names && d->node_name_sizes)
        for (uint32_t i = 0; i < d->node_count; i++)
            amx__free(&d->alloc, d->node_names[i], d->node_name_sizes[i]);
    amx__gltf_free_array(d, d->node_names, d->node_count, sizeof *d->node_names);
    amx__gltf_free_array(d, d->node_name_sizes, d->node_count, sizeof *d->node_name_sizes);
    amx__gltf_free_array(d, d->nodes, d->node_count, sizeof *d->nodes);
    d->nodes = NULL;
    d->node_names = NULL;
    d->node_name_sizes = NULL;
    d->node_count = 0;
}

static uint32_t array_length(const cJSON *obj, const char *key)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(obj, key);
    int n = cJSON_IsArray(a) ? cJSON_GetArraySize(a) : 0;
    return n > 0 ? (uint32_t)n : 0u;
}

uint32_t amx__gltf_mesh_target_count(const amx_gltf_doc *d, uint32_t mesh)
{
    if (mesh >= d->mesh_count)
        return 0;
    uint32_t n = array_length(d->meshes[mesh], "weights");
    if (n > 0)
        return n;
    const cJSON *prims = cJSON_GetObjectItemCaseSensitive(d->meshes[mesh], "primitives");
    return cJSON_IsArray(prims) ? array_length(cJSON_GetArrayItem(prims, 0), "targets") : 0u;
}
