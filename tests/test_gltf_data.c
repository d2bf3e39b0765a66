/* glTF importer on the real files of ../shared/data/gltf: values against the
 * three.js references, every file loading and evaluating, and a skeleton
 * weight template on Fox.glb. Each test SKIPs when the data is absent. */
#define _POSIX_C_SOURCE 200809L /* opendir */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "animix/animix.h"
#include "animix/gltf.h"
#include "harness.h"

#define MAX_NODES 256

/* Rest TRS and the importer's name of each node, read independently from the JSON. */
typedef struct node_rest {
    char name[128];
    double t[3], q[4], s[3];
} node_rest;

typedef struct doc_nodes {
    node_rest nodes[MAX_NODES];
    int count;
} doc_nodes;

static bool data_path(char *out, size_t size, const char *rel)
{
    const char *root = amx_test_shared_data();
    if (!root) {
        printf("  SKIP: ../shared/data not found (set AMX_SHARED_DATA)\n");
        return false;
    }
    snprintf(out, size, "%s/%s", root, rel);
    return true;
}

static unsigned char *read_all(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *data = (unsigned char *)malloc((size_t)n + 1);
    *size = fread(data, 1, (size_t)n, f);
    fclose(f);
    return data;
}

static uint32_t u32_at(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void read_vector(const cJSON *node, const char *key, double *out, int n)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(node, key);
    for (int i = 0; a && i < n; i++)
        out[i] = cJSON_GetArrayItem(a, i)->valuedouble;
}

static bool read_nodes(const char *path, doc_nodes *out)
{
    size_t size = 0;
    unsigned char *data = read_all(path, &size);
    if (!data)
        return false;
    const char *json = (const char *)data;
    size_t json_size = size;
    if (size >= 20 && memcmp(data, "glTF", 4) == 0) {
        json = (const char *)data + 20;
        json_size = u32_at(data + 12);
    }
    cJSON *root = cJSON_ParseWithLength(json, json_size);
    free(data);
    const cJSON *nodes = cJSON_GetObjectItemCaseSensitive(root, "nodes");
    out->count = 0;
    for (const cJSON *n = nodes ? nodes->child : NULL; n && out->count < MAX_NODES; n = n->next) {
        node_rest *r = &out->nodes[out->count];
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(n, "name");
        if (cJSON_IsString(name) && name->valuestring[0])
            snprintf(r->name, sizeof r->name, "%s", name->valuestring);
        else
            snprintf(r->name, sizeof r->name, "node%d", out->count);
        double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
        read_vector(n, "translation", t, 3);
        read_vector(n, "rotation", q, 4);
        read_vector(n, "scale", s, 3);
        memcpy(r->t, t, sizeof t);
        memcpy(r->q, q, sizeof q);
        memcpy(r->s, s, sizeof s);
        out->count++;
    }
    cJSON_Delete(root);
    return true;
}

/* ---- the three.js references ---- */

typedef struct worst_error {
    double value;
    char channel[160];
    char clip[64];
    double time;
} worst_error;

static void note_error(worst_error *w, double e, const char *channel, const char *clip, double time)
{
    if (isnan(e))
        e = (double)INFINITY;
    if (w->channel[0] && e <= w->value)
        return;
    w->value = e;
    snprintf(w->channel, sizeof w->channel, "%s", channel);
    snprintf(w->clip, sizeof w->clip, "%s", clip);
    w->time = time;
}

/* |a - b| / max(1, |b|) over the components. */
static double relative_error(const double *a, const double *b, int n)
{
    double e = 0;
    for (int i = 0; i < n; i++) {
        double d = fabs(a[i] - b[i]) / fmax(1.0, fabs(b[i]));
        e = isnan(d) ? (double)INFINITY : fmax(e, d);
    }
    return e;
}

/* Max component difference after putting a in b's hemisphere. */
static double quat_error(const double *a, const double *b)
{
    double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], sign = dot < 0 ? -1.0 : 1.0, e = 0;
    for (int i = 0; i < 4; i++) {
        double d = fabs(sign * a[i] - b[i]);
        e = isnan(d) ? (double)INFINITY : fmax(e, d);
    }
    return e;
}

/* The value of one node channel: the clip's track clamped at its end, else the rest value. */
static void channel_value(const amx_animation_set *set, uint32_t anim, const node_rest *node, const char *suffix,
                          float t, const double *rest, int n, double *out)
{
    uint32_t channel;
    const amx_track *track = NULL;
    if (amx_animation_set_find_channel2(set, node->name, suffix, &channel) == AMX_OK)
        track = amx_animation_set_track(set, anim, channel);
    for (int i = 0; i < n; i++)
        out[i] = rest[i];
    amx_value v;
    if (!track || amx_track_eval(track, t, NULL, &v) != AMX_OK)
        return;
    const float *f = n == 4 ? &v.as.q.x : &v.as.v3.x;
    for (int i = 0; i < n; i++)
        out[i] = (double)f[i];
}

typedef struct csv_row {
    char clip[64];
    double time;
    int node;
    double t[3], q[4], s[3];
} csv_row;

static bool parse_row(char *line, csv_row *row)
{
    char *fields[14];
    int n = 0;
    for (char *tok = strtok(line, ",\r\n"); tok && n < 14; tok = strtok(NULL, ",\r\n"))
        fields[n++] = tok;
    if (n != 14)
        return false;
    snprintf(row->clip, sizeof row->clip, "%s", fields[0]);
    row->time = atof(fields[1]);
    row->node = atoi(fields[2]);
    for (int i = 0; i < 3; i++) {
        row->t[i] = atof(fields[4 + i]);
        row->s[i] = atof(fields[11 + i]);
    }
    for (int i = 0; i < 4; i++)
        row->q[i] = atof(fields[7 + i]);
    return true;
}

/* Compares one CSV row; returns false on a structural problem. */
static bool check_row(const amx_animation_set *set, const doc_nodes *nodes, const csv_row *row, worst_error *w)
{
    uint32_t anim;
    if (amx_animation_set_find_animation(set, row->clip, &anim) != AMX_OK || row->node < 0 ||
        row->node >= nodes->count)
        return false;
    /* The last row of a clip is "exactly the clip's duration", printed with 6
     * decimals: within 1e-6 of the end it is the end (STEP keys are exact there). */
    float end = amx_animation_end(amx_animation_set_animation(set, anim));
    float t = row->time >= (double)end - 1e-6 ? end : (float)row->time;
    const node_rest *node = &nodes->nodes[row->node];
    double pos[3], rot[4], scale[3];
    char channel[160];
    channel_value(set, anim, node, ".pos", t, node->t, 3, pos);
    channel_value(set, anim, node, ".rotquat", t, node->q, 4, rot);
    channel_value(set, anim, node, ".scale", t, node->s, 3, scale);
    snprintf(channel, sizeof channel, "%s.pos", node->name);
    note_error(w, relative_error(pos, row->t, 3), channel, row->clip, row->time);
    snprintf(channel, sizeof channel, "%s.rotquat", node->name);
    note_error(w, quat_error(rot, row->q), channel, row->clip, row->time);
    snprintf(channel, sizeof channel, "%s.scale", node->name);
    note_error(w, relative_error(scale, row->s, 3), channel, row->clip, row->time);
    return true;
}

static void check_reference(const char *model, const char *csv, int expected_rows)
{
    char model_path[1024], csv_path[1024];
    if (!data_path(model_path, sizeof model_path, model) || !data_path(csv_path, sizeof csv_path, csv))
        return;
    static doc_nodes nodes;
    CHECK(read_nodes(model_path, &nodes));
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    CHECK_RESULT(amx_gltf_load_file(model_path, NULL, &ta.allocator, &asset, &err), AMX_OK);
    FILE *f = fopen(csv_path, "r");
    CHECK(f != NULL);
    if (!asset || !f) {
        printf("  %s: %s\n", model, err.message);
        if (f)
            fclose(f);
        amx_asset_free(asset);
        return;
    }
    const amx_animation_set *set = amx_asset_animation_set(asset);
    worst_error w = {0, "", "", 0};
    char line[1024];
    int rows = 0, bad = 0;
    CHECK(fgets(line, sizeof line, f) != NULL); /* header */
    while (fgets(line, sizeof line, f)) {
        csv_row row;
        if (!parse_row(line, &row) || !check_row(set, &nodes, &row, &w))
            bad++;
        rows++;
    }
    fclose(f);
    CHECK_EQ_INT(bad, 0);
    CHECK_EQ_INT(rows, expected_rows);
    printf("  %s: %d rows, worst error %.3g at %s, clip '%s', t = %.6f\n", model, rows, w.value, w.channel, w.clip,
           w.time);
    CHECK_MSG(w.value <= 1e-5, "worst error %.3g at %s, clip '%s', t = %.6f", w.value, w.channel, w.clip, w.time);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(gltf_fox_matches_three)
{
    check_reference("gltf/Fox.glb", "reference/Fox_sampled_three.csv", 2220);
}

TEST(gltf_interpolation_test_matches_three)
{
    check_reference("gltf/interpolation_test.gltf", "reference/interpolation_test_sampled_three.csv", 319);
}

/* ---- every file ---- */

static bool value_finite(const amx_value *v)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT:
        return isfinite(v->as.f);
    case AMX_TYPE_VEC3:
        return isfinite(v->as.v3.x) && isfinite(v->as.v3.y) && isfinite(v->as.v3.z);
    case AMX_TYPE_QUAT:
        return isfinite(v->as.q.x) && isfinite(v->as.q.y) && isfinite(v->as.q.z) && isfinite(v->as.q.w);
    case AMX_TYPE_INT:
    case AMX_TYPE_RGBA:
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT:
        break;
    }
    return false;
}

static void check_animations(const amx_asset *asset, const char *file)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_animation *anim = amx_animation_set_animation(set, a);
        float begin = amx_animation_begin(anim), end = amx_animation_end(anim);
        for (uint32_t k = 0; k < amx_animation_track_count(anim); k++) {
            const amx_track *track = amx_animation_track(anim, k);
            int bad = 0;
            for (int i = 0; i < 50; i++) {
                float t = begin + (end - begin) * (float)i / 49.0f;
                amx_value v;
                if (amx_track_eval(track, t, NULL, &v) != AMX_OK || !value_finite(&v))
                    bad++;
            }
            CHECK_MSG(bad == 0, "%s: animation '%s' track '%s': %d non-finite values", file,
                      amx_animation_name(anim), amx_animation_track_name(anim, k), bad);
        }
    }
}

static void check_skeletons(const amx_asset *asset, const char *file)
{
    for (uint32_t s = 0; s < amx_asset_skeleton_count(asset); s++) {
        const amx_skeleton *sk = amx_asset_skeleton(asset, s);
        for (uint32_t b = 0; b < amx_skeleton_bone_count(sk); b++)
            CHECK_MSG(amx_skeleton_bone_parent(sk, b) < (int32_t)b, "%s: skeleton %u bone %u parent %d", file, s, b,
                      amx_skeleton_bone_parent(sk, b));
    }
}

static bool is_gltf_name(const char *name)
{
    size_t n = strlen(name);
    return (n > 5 && strcmp(name + n - 5, ".gltf") == 0) || (n > 4 && strcmp(name + n - 4, ".glb") == 0);
}

static void check_file(const char *dir, const char *name, int *files)
{
    char path[1400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    amx_result r = amx_gltf_load_file(path, NULL, &ta.allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s: %s: %s", name, amx_result_name(r), err.message);
    if (r != AMX_OK)
        return;
    (*files)++;
    const amx_animation_set *set = amx_asset_animation_set(asset);
    printf("  %-36s %2u animations, %4u channels, %u skeletons\n", name, amx_animation_set_animation_count(set),
           amx_animation_set_channel_count(set), amx_asset_skeleton_count(asset));
    check_animations(asset, name);
    check_skeletons(asset, name);
    if (strcmp(name, "Fox.glb") == 0) {
        CHECK_EQ_INT(amx_asset_skeleton_count(asset), 1);
        CHECK_EQ_INT(amx_skeleton_bone_count(amx_asset_skeleton(asset, 0)), 24);
        CHECK_EQ_INT(amx_animation_set_animation_count(set), 3);
    }
    amx_asset_free(asset);
    CHECK_MSG(ta.live_blocks == 0, "%s: %ld blocks leaked", name, ta.live_blocks);
}

TEST(gltf_every_file_loads)
{
    char dir[1024];
    if (!data_path(dir, sizeof dir, "gltf"))
        return;
    DIR *d = opendir(dir);
    CHECK(d != NULL);
    if (!d)
        return;
    int files = 0;
    for (struct dirent *e = readdir(d); e; e = readdir(d))
        if (is_gltf_name(e->d_name))
            check_file(dir, e->d_name, &files);
    closedir(d);
    CHECK(files >= 14);
}

/* ---- a skeleton weight template on Fox ---- */

/* The value of a bone channel in `anim` at t: its track, else the rest value. */
static amx_value expected_value(const amx_animation_set *set, const amx_skeleton *sk, uint32_t anim, uint32_t bone,
                                amx_transform_value v, float t)
{
    amx_value out;
    uint32_t channel;
    const amx_track *track = NULL;
    const char *suffix = v == AMX_TRANSFORM_POS ? ".pos" : v == AMX_TRANSFORM_ROTQUAT ? ".rotquat" : ".scale";
    if (amx_animation_set_find_channel2(set, amx_skeleton_bone_name(sk, bone), suffix, &channel) == AMX_OK)
        track = amx_animation_set_track(set, anim, channel);
    if (!track)
        track = amx_skeleton_default_track(sk, bone, v);
    amx_track_eval(track, t, NULL, &out);
    return out;
}

static void check_bones(amx_skeleton_instance *inst, const amx_animation_set *set, uint32_t run, uint32_t survey,
                        uint32_t spine, float t_run, float t_survey, int *inside)
{
    const amx_skeleton *sk = amx_skeleton_instance_skeleton(inst);
    static const amx_transform_value values[] = {AMX_TRANSFORM_POS, AMX_TRANSFORM_ROTQUAT, AMX_TRANSFORM_SCALE};
    for (uint32_t b = 0; b < amx_skeleton_bone_count(sk); b++) {
        bool in = amx_skeleton_is_descendant(sk, b, spine);
        *inside += in;
        for (int k = 0; k < 3; k++) {
            amx_value want = expected_value(set, sk, in ? survey : run, b, values[k], in ? t_survey : t_run);
            const amx_value *got = &amx_skeleton_instance_bone(inst, b)->values[values[k]];
            /* The mixer's bone path: within mixer.h's bound of the exact track value. */
            double err = 0.0;
            CHECK_MSG(amx_test_within_mixer_bound(got, &want, &err), "bone %s value %d: %g from %s's",
                      amx_skeleton_bone_name(sk, b), (int)values[k], err, in ? "Survey" : "Run");
        }
    }
}

TEST(gltf_fox_subtree_template)
{
    char path[1024];
    if (!data_path(path, sizeof path, "gltf/Fox.glb"))
        return;
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    CHECK_RESULT(amx_gltf_load_file(path, NULL, &ta.allocator, &asset, &err), AMX_OK);
    if (!asset)
        return;
    const amx_animation_set *set = amx_asset_animation_set(asset);
    const amx_skeleton *sk = amx_asset_skeleton(asset, 0);
    uint32_t run = 0, survey = 0, spine = 0;
    CHECK_RESULT(amx_animation_set_find_animation(set, "Run", &run), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(set, "Survey", &survey), AMX_OK);
    CHECK_RESULT(amx_skeleton_find_bone(sk, "b_Spine01_02", &spine), AMX_OK);
    amx_weight_template *upper = NULL, *lower = NULL;
    CHECK_RESULT(amx_weight_template_from_subtree(sk, "upper", "", "b_Spine01_02", 1.0f, 0.0f, 0, &ta.allocator,
                                                  &upper, &err),
                 AMX_OK);
    if (upper)
        CHECK_RESULT(amx_weight_template_invert(upper, "lower", &ta.allocator, &lower, &err), AMX_OK);
    amx_mixer_desc md;
    memset(&md, 0, sizeof md);
    md.set = set;
    amx_mixer *mixer = NULL;
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_mixer_create(&md, &ta.allocator, &mixer), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(sk, NULL, &ta.allocator, &inst), AMX_OK);
    if (upper && lower && mixer && inst) {
        const float t_run = 0.4f, t_survey = 1.3f;
        CHECK_RESULT(amx_skeleton_instance_register(inst, mixer, ""), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, run), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 1, survey), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, t_run), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 1, t_survey), AMX_OK);
        CHECK_RESULT(amx_mixer_apply_weights(mixer, 1, upper, false), AMX_OK);
        CHECK_RESULT(amx_mixer_apply_weights(mixer, 0, lower, false), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        int inside = 0;
        check_bones(inst, set, run, survey, spine, t_run, t_survey, &inside);
        CHECK_EQ_INT(inside, 10); /* spine 2, neck, head, 2 x 3 arm bones */
    }
    amx_skeleton_instance_free(inst);
    amx_mixer_free(mixer);
    amx_weight_template_free(upper);
    amx_weight_template_free(lower);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST_MAIN(TEST_ENTRY(gltf_fox_matches_three), TEST_ENTRY(gltf_interpolation_test_matches_three),
          TEST_ENTRY(gltf_every_file_loads), TEST_ENTRY(gltf_fox_subtree_template))
