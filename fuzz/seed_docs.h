/* Seed documents for the fuzz corpus and for the reliability tests
 * (tests/test_faults.c, test_badinput.c, test_threads.c): a hand-built asset
 * that uses every track kind and type, weight templates and a skeleton
 * (through the public create functions), small glTF documents (JSON with a
 * data: URI, GLB, external buffers) with skins, every sampler interpolation,
 * normalised and sparse accessors, and small BVH files. Header-only so that
 * one-file test programs can use it. Everything returned is malloc'd. */
#ifndef AMX_FUZZ_SEED_DOCS_H
#define AMX_FUZZ_SEED_DOCS_H

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"

/* ---- growable byte buffer ---- */

typedef struct sd_buf {
    unsigned char *data;
    size_t size, cap;
} sd_buf;

static inline void sd_reserve(sd_buf *b, size_t extra)
{
    if (b->size + extra + 1 <= b->cap)
        return;
    size_t cap = b->cap ? b->cap : 256;
    while (cap < b->size + extra + 1)
        cap *= 2;
    unsigned char *p = (unsigned char *)realloc(b->data, cap);
    if (!p) {
        fprintf(stderr, "seed_docs: out of memory\n");
        exit(3);
    }
    b->data = p;
    b->cap = cap;
}

static inline void sd_append(sd_buf *b, const void *data, size_t n)
{
    sd_reserve(b, n);
    memcpy(b->data + b->size, data, n);
    b->size += n;
    b->data[b->size] = 0;
}

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 2, 3)))
#endif
static inline void sd_printf(sd_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    sd_reserve(b, (size_t)n);
    va_start(ap, fmt);
    vsnprintf((char *)b->data + b->size, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->size += (size_t)n;
}

static inline void sd_put_u32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

/* ---- glTF builder ---- */

typedef struct sd_gltf {
    sd_buf bin, views, accessors;
    int view_count, accessor_count;
} sd_gltf;

/* Raw bytes (4-byte aligned) and their buffer view. */
static inline int sd_view(sd_gltf *g, const void *data, size_t bytes)
{
    static const unsigned char zeros[4] = {0, 0, 0, 0};
    sd_append(&g->bin, zeros, (4u - g->bin.size % 4u) % 4u);
    sd_printf(&g->views, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}", g->view_count ? "," : "",
              g->bin.size, bytes);
    sd_append(&g->bin, data, bytes);
    return g->view_count++;
}

/* An accessor over a new view of data; extra goes inside the object. */
static inline int sd_accessor(sd_gltf *g, const void *data, size_t bytes, int component, const char *type,
                              size_t count, const char *extra)
{
    int view = sd_view(g, data, bytes);
    sd_printf(&g->accessors, "%s{\"bufferView\":%d,\"componentType\":%d,\"type\":\"%s\",\"count\":%zu%s}",
              g->accessor_count ? "," : "", view, component, type, count, extra);
    return g->accessor_count++;
}

static inline int sd_floats(sd_gltf *g, const float *v, size_t count, const char *type, size_t per)
{
    return sd_accessor(g, v, count * per * sizeof(float), 5126, type, count, "");
}

static inline void sd_base64(const unsigned char *src, size_t n, sd_buf *out)
{
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)src[i] << 16 | (i + 1 < n ? (uint32_t)src[i + 1] << 8 : 0u) |
                     (i + 2 < n ? (uint32_t)src[i + 2] : 0u);
        char quad[4] = {alphabet[(v >> 18) & 63], alphabet[(v >> 12) & 63], i + 1 < n ? alphabet[(v >> 6) & 63] : '=',
                        i + 2 < n ? alphabet[v & 63] : '='};
        sd_append(out, quad, 4);
    }
}

/* How buffer 0 is stored. */
typedef enum sd_container {
    SD_GLTF_DATA_URI, /* .gltf, base64 data: URI */
    SD_GLTF_EXTERNAL, /* .gltf, "uri": "anim.bin" (the caller serves the bytes) */
    SD_GLB            /* .glb, BIN chunk */
} sd_container;

static inline void sd_glb_wrap(const sd_buf *json, const sd_buf *bin, sd_buf *out)
{
    size_t jpad = (json->size + 3u) & ~(size_t)3u, bpad = (bin->size + 3u) & ~(size_t)3u;
    size_t total = 12 + 8 + jpad + (bin->size ? 8 + bpad : 0);
    unsigned char header[20];
    memcpy(header, "glTF", 4);
    sd_put_u32(header + 4, 2);
    sd_put_u32(header + 8, (uint32_t)total);
    sd_put_u32(header + 12, (uint32_t)jpad);
    memcpy(header + 16, "JSON", 4);
    sd_append(out, header, 20);
    sd_append(out, json->data, json->size);
    sd_append(out, "   ", jpad - json->size);
    if (bin->size) {
        unsigned char chunk[8];
        sd_put_u32(chunk, (uint32_t)bpad);
        memcpy(chunk + 4, "BIN\0", 4);
        sd_append(out, chunk, 8);
        sd_append(out, bin->data, bin->size);
        sd_append(out, "\0\0\0", bpad - bin->size);
    }
}

/* The document: buffers, views, accessors, then `rest` (other root members). */
static inline unsigned char *sd_gltf_finish(sd_gltf *g, const char *rest, sd_container container, size_t *size)
{
    sd_buf json = {0}, out = {0};
    sd_printf(&json, "{\"asset\":{\"version\":\"2.0\",\"generator\":\"animix seed\"}");
    if (g->bin.size) {
        sd_printf(&json, ",\"buffers\":[{\"byteLength\":%zu", g->bin.size);
        if (container == SD_GLTF_DATA_URI) {
            sd_printf(&json, ",\"uri\":\"data:application/octet-stream;base64,");
            sd_base64(g->bin.data, g->bin.size, &json);
            sd_printf(&json, "\"");
        } else if (container == SD_GLTF_EXTERNAL) {
            sd_printf(&json, ",\"uri\":\"anim.bin\"");
        }
        sd_printf(&json, "}],\"bufferViews\":[%s],\"accessors\":[%s]", (const char *)g->views.data,
                  (const char *)g->accessors.data);
    }
    sd_printf(&json, "%s%s}\n", rest[0] ? "," : "", rest);
    if (container == SD_GLB) {
        sd_glb_wrap(&json, &g->bin, &out);
        free(json.data);
    } else {
        out = json;
    }
    free(g->bin.data);
    free(g->views.data);
    free(g->accessors.data);
    memset(g, 0, sizeof *g);
    *size = out.size;
    return out.data;
}

/* A skinned character: nodes root > hips > spine > head (+ a mesh node with
 * two morph targets), a skin over hips/spine/head with inverse bind
 * matrices, and an animation with LINEAR translation, LINEAR and CUBICSPLINE
 * rotations, STEP scale, normalised-short rotations, a sparse translation and
 * morph weights; a second animation with one STEP channel. */
static inline unsigned char *sd_gltf_character(sd_container container, size_t *size)
{
    static const float times[3] = {0.0f, 0.5f, 1.0f};
    static const float pos[9] = {0, 1, 0, 0, 1.1f, 0.2f, 0, 1, 0.4f};
    static const float rot[12] = {0, 0, 0, 1, 0, 0.38268343f, 0, 0.92387953f, 0, 0.70710678f, 0, 0.70710678f};
    static const float cubic[36] = {0, 0, 0, 0, 0, 0, 0, 1, 0.1f, 0, 0, 0, 0, 0, 0, 0, 0.5f, 0, 0, 0.8660254f,
                                    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.7071068f, 0.7071068f, 0, 0, 0, 0};
    static const float scale[9] = {1, 1, 1, 1.5f, 1.5f, 1.5f, 1, 2, 1};
    static const int16_t qrot[12] = {0, 0, 0, 32767, 12539, 0, 0, 30273, 23170, 0, 0, 23170};
    static const float weights[6] = {0, 1, 0.5f, 0.5f, 1, 0};
    static const float sparse_base[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    static const uint32_t sparse_index[1] = {1};
    static const float sparse_value[3] = {0.25f, 0.5f, 0.75f};
    static const float step_times[2] = {0.0f, 2.0f};
    static const float step_pos[6] = {0, 0, 0, 1, 0, 0};
    float ibm[48];
    for (int m = 0; m < 3; m++) {
        memset(ibm + 16 * m, 0, 16 * sizeof(float));
        ibm[16 * m + 0] = ibm[16 * m + 5] = ibm[16 * m + 10] = ibm[16 * m + 15] = 1.0f;
        ibm[16 * m + 13] = -1.0f - 0.5f * (float)m; /* translation y */
    }
    sd_gltf g;
    memset(&g, 0, sizeof g);
    int t = sd_floats(&g, times, 3, "SCALAR", 1);
    int p = sd_floats(&g, pos, 3, "VEC3", 3);
    int r = sd_floats(&g, rot, 3, "VEC4", 4);
    int c = sd_floats(&g, cubic, 9, "VEC4", 4);
    int s = sd_floats(&g, scale, 3, "VEC3", 3);
    int q = sd_accessor(&g, qrot, sizeof qrot, 5122, "VEC4", 3, ",\"normalized\":true");
    int w = sd_floats(&g, weights, 6, "SCALAR", 1);
    int ib = sd_floats(&g, ibm, 3, "MAT4", 16);
    int st = sd_floats(&g, step_times, 2, "SCALAR", 1);
    int sp = sd_floats(&g, step_pos, 2, "VEC3", 3);
    int index_view = sd_view(&g, sparse_index, sizeof sparse_index);
    int value_view = sd_view(&g, sparse_value, sizeof sparse_value);
    sd_buf extra = {0};
    sd_printf(&extra,
              ",\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":%d,\"componentType\":5125},"
              "\"values\":{\"bufferView\":%d}}",
              index_view, value_view);
    int sparse = sd_accessor(&g, sparse_base, sizeof sparse_base, 5126, "VEC3", 3, (const char *)extra.data);
    free(extra.data);
    sd_buf rest = {0};
    sd_printf(&rest,
              "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
              "\"nodes\":[{\"name\":\"root\",\"children\":[1,4]},"
              "{\"name\":\"hips\",\"translation\":[0,1,0],\"children\":[2]},"
              "{\"name\":\"spine\",\"rotation\":[0,0,0,1],\"scale\":[1,1,1],\"translation\":[0,0.5,0],"
              "\"children\":[3]},"
              "{\"name\":\"head\",\"translation\":[0,0.5,0]},"
              "{\"name\":\"face\",\"mesh\":0,\"skin\":0,\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0.5,0,1]}],"
              "\"meshes\":[{\"primitives\":[{\"attributes\":{},\"targets\":[{},{}]}],\"weights\":[0,0]}],"
              "\"skins\":[{\"name\":\"body\",\"joints\":[1,2,3],\"inverseBindMatrices\":%d,\"skeleton\":1}],"
              "\"animations\":[{\"name\":\"walk\",\"samplers\":["
              "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d,\"interpolation\":\"LINEAR\"},"
              "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"},"
              "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},{\"input\":%d,\"output\":%d},"
              "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d}],"
              "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
              "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}},"
              "{\"sampler\":2,\"target\":{\"node\":2,\"path\":\"rotation\"}},"
              "{\"sampler\":3,\"target\":{\"node\":2,\"path\":\"scale\"}},"
              "{\"sampler\":4,\"target\":{\"node\":3,\"path\":\"rotation\"}},"
              "{\"sampler\":5,\"target\":{\"node\":4,\"path\":\"weights\"}},"
              "{\"sampler\":6,\"target\":{\"node\":3,\"path\":\"translation\"}}]},"
              "{\"name\":\"jump\",\"samplers\":[{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"}],"
              "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]",
              ib, t, p, t, r, t, c, t, s, t, q, t, w, t, sparse, st, sp);
    unsigned char *doc = sd_gltf_finish(&g, (const char *)rest.data, container, size);
    free(rest.data);
    return doc;
}

/* Nodes only (TRS and matrix), unnamed and same-named nodes, no animation. */
static inline unsigned char *sd_gltf_nodes_only(sd_container container, size_t *size)
{
    sd_gltf g;
    memset(&g, 0, sizeof g);
    return sd_gltf_finish(&g,
                          "\"nodes\":[{\"children\":[1,2]},{\"name\":\"a\",\"translation\":[1,2,3]},"
                          "{\"name\":\"a\",\"matrix\":[2,0,0,0,0,2,0,0,0,0,2,0,1,1,1,1]}]",
                          container, size);
}

/* The smallest valid document. */
static inline unsigned char *sd_gltf_minimal(sd_container container, size_t *size)
{
    sd_gltf g;
    memset(&g, 0, sizeof g);
    return sd_gltf_finish(&g, "", container, size);
}

/* Animation of an unnamed node reading an external buffer (times 0, 1/32,
 * 2/32 and translations from the same bytes: the fuzz reader's pattern). */
static inline unsigned char *sd_gltf_external(size_t *size)
{
    static const char json[] =
        "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":1024,\"uri\":\"anim%20data.bin\"}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":1024}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":3},"
        "{\"bufferView\":0,\"byteOffset\":16,\"componentType\":5126,\"type\":\"VEC3\",\"count\":3}],"
        "\"nodes\":[{}],\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]}";
    char *doc = (char *)malloc(sizeof json);
    if (doc)
        memcpy(doc, json, sizeof json);
    *size = sizeof json - 1;
    return (unsigned char *)doc;
}

/* ---- BVH ---- */

/* A small mocap file: root with 6 channels, a chain with ZXY rotations, an
 * End Site, three frames. */
static const char sd_bvh_walk[] =
    "HIERARCHY\n"
    "ROOT Hips\n{\n  OFFSET 0.0 0.0 0.0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Spine\n  {\n    OFFSET 0.0 5.2 0.1\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    JOINT Head\n    {\n      OFFSET 0.0 4.0 0.0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "      End Site\n      {\n        OFFSET 0.0 2.0 0.0\n      }\n    }\n  }\n"
    "  JOINT Left Leg\n  {\n    OFFSET 1.0 -1.0 0.0\n    CHANNELS 3 Xrotation Yrotation Zrotation\n"
    "    End Site\n    {\n      OFFSET 0.0 -4.0 0.0\n    }\n  }\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.0333333\n"
    "0.0 35.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0\n"
    "0.5 35.1 0.2 10.0 -5.0 2.5 3.0 1.0 -1.0 20.0 0.0 5.0 -10.0 4.0 1.0\n"
    "1.0 35.2 0.4 20.0 -10.0 5.0 6.0 2.0 -2.0 40.0 0.0 10.0 -20.0 8.0 2.0\n";

/* Two roots, CRLF line ends, lower-case keywords, a rotation-only root and
 * a position-only joint, one frame more than announced. */
static const char sd_bvh_two_roots[] =
    "HIERARCHY\r\nROOT a\r\n{\r\n\tOFFSET 1 2 3\r\n\tCHANNELS 2 yrotation xrotation\r\n"
    "\tJOINT b {\r\n\t\tOFFSET 0 1 0\r\n\t\tCHANNELS 1 Zposition\r\n\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 1 0\r\n"
    "\t\t}\r\n\t}\r\n}\r\n"
    "ROOT c\r\n{\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 3 Xrotation Yrotation Zrotation\r\n}\r\n"
    "MOTION\r\nframes: 2\r\nframe time: 0.5\r\n"
    "90 0 1 0 0 0\r\n-90 45 2 10 20 30\r\n1 2 3 4 5 6\r\n";

/* One joint, one channel, one frame. */
static const char sd_bvh_minimal[] =
    "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n0\n";

/* ---- a hand-built asset (every track kind and type) ---- */

#define SD_TRACKS 14

typedef struct sd_track_spec {
    const char *name;
    amx_track_kind kind;
    amx_type type;
    bool loop, unlocked, extra; /* extra: Bezier tangents and steps, TCB parameters */
} sd_track_spec;

static const sd_track_spec sd_walk_tracks[SD_TRACKS] = {
    {"hips.pos", AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3, true, false, false},
    {"hips.rotquat", AMX_TRACK_KIND_LINEAR, AMX_TYPE_QUAT, true, false, false},
    {"spine.rotquat", AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, false, true, false},
    {"head.rotquat", AMX_TRACK_KIND_TCB, AMX_TYPE_QUAT, true, false, true},
    {"arm.scale", AMX_TRACK_KIND_BEZIER, AMX_TYPE_VEC3, false, false, true},
    {"arm.pivot", AMX_TRACK_KIND_CONSTANT, AMX_TYPE_VEC3, false, false, false},
    {"arm.rotquat", AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, false, false, true},
    {"fx.alpha", AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, false, true, true},
    {"fx.count", AMX_TRACK_KIND_LINEAR, AMX_TYPE_INT, false, false, false},
    {"fx.color", AMX_TRACK_KIND_BEZIER, AMX_TYPE_RGBA, true, true, true},
    {"fx.visible", AMX_TRACK_KIND_CONSTANT, AMX_TYPE_BOOL, false, false, false},
    {"fx.label", AMX_TRACK_KIND_CONSTANT, AMX_TYPE_STRING, true, false, false},
    {"fx.gain", AMX_TRACK_KIND_DEFAULT, AMX_TYPE_FLOAT, false, false, false},
    {"fx.tint", AMX_TRACK_KIND_TCB, AMX_TYPE_RGBA, false, false, false},
};

#define SD_KEYS 4

/* Key values of every type for key k (deterministic). */
typedef struct sd_keys {
    float times[SD_KEYS], f[SD_KEYS], tangents_in[SD_KEYS * 4], tangents_out[SD_KEYS * 4];
    amx_vec3 v3[SD_KEYS];
    amx_quat q[SD_KEYS];
    amx_angle_axis aa[SD_KEYS];
    int32_t i[SD_KEYS];
    amx_rgba c[SD_KEYS];
    bool b[SD_KEYS], step[SD_KEYS];
    const char *s[SD_KEYS];
    amx_tcb tcb[SD_KEYS];
} sd_keys;

static inline void sd_fill_keys(sd_keys *k, uint32_t seed)
{
    static const char *const labels[SD_KEYS] = {"idle", "say \"hi\"", "caf\xc3\xa9", ""};
    for (int n = 0; n < SD_KEYS; n++) {
        float x = (float)n + 0.125f * (float)seed;
        k->times[n] = 0.25f * (float)n + 0.0625f * (float)(n * n);
        k->f[n] = 0.5f * x - 1.0f;
        k->v3[n] = amx_vec3_make(x, 1.0f - x, 0.25f * x);
        k->q[n] = amx_quat_make(0.1f * x, 0.2f, -0.1f * x, 1.0f);
        k->aa[n].axis = amx_vec3_make(0.0f, 1.0f, 0.5f * x);
        k->aa[n].angle = 1.5f * x - 2.0f;
        k->i[n] = (int32_t)(7 * n) - 9 + (int32_t)seed;
        k->c[n] = (amx_rgba){(uint8_t)(60 * n), (uint8_t)(255 - 50 * n), 128, (uint8_t)(255 - 20 * n)};
        k->b[n] = (n + (int)seed) % 2 == 0;
        k->step[n] = n == 1;
        k->s[n] = labels[n];
        k->tcb[n] = (amx_tcb){0.25f * (float)(n % 3) - 0.25f, 0.1f, -0.2f, 0.25f, 0.5f};
    }
    for (int n = 0; n < SD_KEYS * 4; n++) {
        k->tangents_in[n] = 0.5f * (float)(n % 5) - 1.0f;
        k->tangents_out[n] = n % 3 ? k->tangents_in[n] : 0.75f;
    }
}

static inline void sd_point_values(amx_track_desc *d, const sd_keys *k)
{
    switch (d->type) {
    case AMX_TYPE_FLOAT: d->values.f = k->f; break;
    case AMX_TYPE_VEC3: d->values.v3 = k->v3; break;
    case AMX_TYPE_QUAT:
        if (d->kind == AMX_TRACK_KIND_TCB)
            d->values.aa = k->aa;
        else
            d->values.q = k->q;
        break;
    case AMX_TYPE_INT: d->values.i = k->i; break;
    case AMX_TYPE_RGBA: d->values.c = k->c; break;
    case AMX_TYPE_BOOL: d->values.b = k->b; break;
    case AMX_TYPE_STRING: d->values.s = k->s; break;
    case AMX_TYPE_COUNT: break;
    }
}

/* The desc of one track spec (arrays point into k). */
static inline void sd_track_desc(const sd_track_spec *spec, const sd_keys *k, amx_track_desc *d)
{
    memset(d, 0, sizeof *d);
    d->kind = spec->kind;
    d->type = spec->type;
    if (spec->kind == AMX_TRACK_KIND_DEFAULT) {
        d->default_value = amx_value_float(0.75f);
        return;
    }
    d->key_count = SD_KEYS;
    d->times = k->times;
    sd_point_values(d, k);
    d->loop = spec->loop;
    d->range_unlocked = spec->unlocked;
    d->range_begin = -0.5f;
    d->range_end = 2.5f;
    if (spec->kind == AMX_TRACK_KIND_BEZIER && (spec->type != AMX_TYPE_QUAT || spec->extra)) {
        d->in_tangents = k->tangents_in;
        d->out_tangents = k->tangents_out;
    }
    if (spec->kind == AMX_TRACK_KIND_BEZIER && spec->extra)
        d->step = k->step;
    if (spec->kind == AMX_TRACK_KIND_TCB && spec->extra)
        d->tcb = k->tcb;
}

static inline void sd_free_tracks(amx_track **tracks, uint32_t count)
{
    for (uint32_t i = 0; i < count; i++)
        amx_track_free(tracks[i]);
}

/* Animation `name` of the first `count` specs (0: no tracks); on failure
 * everything it built is freed. */
static inline amx_result sd_animation(const char *name, uint32_t count, uint32_t seed, bool min_end,
                                      const amx_allocator *a, amx_animation **out, amx_error *err)
{
    sd_keys k;
    amx_track *tracks[SD_TRACKS];
    const char *names[SD_TRACKS];
    amx_result r = AMX_OK;
    uint32_t built = 0;
    sd_fill_keys(&k, seed);
    for (; built < count && r == AMX_OK; built++) {
        amx_track_desc d;
        sd_track_desc(&sd_walk_tracks[built], &k, &d);
        names[built] = sd_walk_tracks[built].name;
        r = amx_track_create(&d, a, &tracks[built], err);
    }
    if (r != AMX_OK) {
        sd_free_tracks(tracks, built - 1);
        return r;
    }
    amx_animation_desc ad = {name, names, tracks, count, min_end, 3.0f};
    r = amx_animation_create(&ad, a, out, err);
    if (r != AMX_OK)
        sd_free_tracks(tracks, count);
    return r;
}

#define SD_BONES 5

/* root > hips > spine > head, hips > arm: LOD distances, a pivot, scale not
 * inherited, an explicit inverse bind matrix. */
static inline void sd_bones(amx_bone_desc b[SD_BONES], amx_mat34 *bind)
{
    static const char *const names[SD_BONES] = {"root", "hips", "spine", "head", "arm"};
    static const int32_t parents[SD_BONES] = {-1, 0, 1, 2, 1};
    *bind = amx_mat34_identity();
    bind->m[7] = -1.5f;
    memset(b, 0, SD_BONES * sizeof *b);
    for (int i = 0; i < SD_BONES; i++) {
        b[i].name = names[i];
        b[i].parent = parents[i];
        b[i].pos = amx_vec3_make(0.0f, i ? 0.5f : 0.0f, 0.0f);
        b[i].rot = amx_quat_make(0.0f, 0.1f * (float)i, 0.0f, 1.0f);
        b[i].scale = amx_vec3_make(1.0f, 1.0f, 1.0f);
    }
    b[2].lod_distance = 20.0f;
    b[3].lod_distance = 10.0f;
    b[4].pivot = amx_vec3_make(0.1f, 0.0f, 0.0f);
    b[4].no_inherit_scale = true;
    b[4].inverse_bind = bind;
}

static inline amx_result sd_skeleton(const amx_allocator *a, amx_skeleton **out, amx_error *err)
{
    amx_bone_desc bones[SD_BONES];
    amx_mat34 bind;
    sd_bones(bones, &bind);
    return amx_skeleton_create(bones, SD_BONES, a, out, err);
}

static inline amx_result sd_template(const amx_allocator *a, amx_weight_template **out, amx_error *err)
{
    static const char *const channels[3] = {"arm.rotquat", "head.rotquat", "spine.rotquat"};
    static const float weights[3] = {1.0f, 0.5f, 0.25f};
    amx_weight_template_desc d = {"upper", channels, weights, 3};
    return amx_weight_template_create(&d, a, out, err);
}

/* Set of "walk" (every track), "run" (the first 6, a minimum end time) and
 * "idle" (no track) with template "upper". */
static inline amx_result sd_set(const amx_allocator *a, amx_animation_set **out, amx_error *err)
{
    amx_animation *anims[3] = {NULL, NULL, NULL};
    amx_weight_template *tpl = NULL;
    amx_result r = sd_animation("walk", SD_TRACKS, 0, false, a, &anims[0], err);
    if (r == AMX_OK)
        r = sd_animation("run", 6, 3, true, a, &anims[1], err);
    if (r == AMX_OK)
        r = sd_animation("idle", 0, 0, true, a, &anims[2], err);
    if (r == AMX_OK)
        r = sd_template(a, &tpl, err);
    if (r == AMX_OK) {
        amx_animation_set_desc sd = {anims, 3, &tpl, 1};
        r = amx_animation_set_create(&sd, a, out, err);
    }
    if (r != AMX_OK) {
        for (int i = 0; i < 3; i++)
            amx_animation_free(anims[i]);
        amx_weight_template_free(tpl);
    }
    return r;
}

/* The whole asset: the set above and skeleton "body". */
static inline amx_result sd_asset(const amx_allocator *a, amx_asset **out, amx_error *err)
{
    amx_animation_set *set = NULL;
    amx_skeleton *skeleton = NULL;
    amx_result r = sd_set(a, &set, err);
    if (r == AMX_OK)
        r = sd_skeleton(a, &skeleton, err);
    if (r == AMX_OK) {
        static const char *const names[1] = {"body"};
        amx_asset_desc d = {set, &skeleton, names, 1};
        r = amx_asset_create(&d, a, out, err);
    }
    if (r != AMX_OK) {
        amx_animation_set_free(set);
        amx_skeleton_free(skeleton);
    }
    return r;
}

#endif /* AMX_FUZZ_SEED_DOCS_H */
