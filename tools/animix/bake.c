/* The mixer's poses as one animation (bake.h). */
#include "bake.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "load.h"

bool cli_frames_alloc(cli_frames *f, size_t count, uint32_t bones)
{
    memset(f, 0, sizeof *f);
    f->bones = bones;
    f->times = malloc((count ? count : 1) * sizeof *f->times);
    f->pos = malloc((count ? count : 1) * bones * sizeof *f->pos);
    f->scale = malloc((count ? count : 1) * bones * sizeof *f->scale);
    f->rot = malloc((count ? count : 1) * bones * sizeof *f->rot);
    return f->times && f->pos && f->scale && f->rot;
}

void cli_frames_set(cli_frames *f, uint32_t k, uint32_t bone, amx_vec3 pos, amx_quat rot, amx_vec3 scale)
{
    size_t i = (size_t)k * f->bones + bone;
    f->pos[i] = pos;
    f->rot[i] = rot;
    f->scale[i] = scale;
}

void cli_frames_free(cli_frames *f)
{
    free(f->times);
    free(f->pos);
    free(f->scale);
    free(f->rot);
}

/* from + k / rate <= to, then to; float times strictly increasing. */
static bool frames_alloc(cli_frames *f, double from, double to, double rate, uint32_t bones)
{
    size_t n = (size_t)((to - from) * rate) + 2;
    if (!cli_frames_alloc(f, n, bones))
        return false;
    for (size_t k = 0; k < n; k++) {
        double t = k + 1 == n ? to : from + (double)k / rate;
        if (t > to)
            t = to;
        if (f->count == 0 || (float)t > f->times[f->count - 1])
            f->times[f->count++] = (float)t;
    }
    return true;
}

/* Runs the mix at every key time and keeps the bones' values. */
static amx_result sample_frames(cli_rig *rig, cli_frames *f)
{
    for (uint32_t k = 0; k < f->count; k++) {
        amx_result r = cli_rig_eval(rig, (double)f->times[k]);
        if (r != AMX_OK)
            return r;
        for (uint32_t b = 0; b < f->bones; b++) {
            const amx_transform *t = amx_skeleton_instance_bone(rig->instance, b);
            cli_frames_set(f, k, b, amx_transform_pos(t), amx_transform_rot_quat(t),
                           amx_transform_scale(t));
        }
    }
    return AMX_OK;
}

/* values[frame * stride] (each `size` bytes) all equal rest, bit for bit. */
static bool all_rest(const unsigned char *values, size_t size, uint32_t count, uint32_t stride, const void *rest)
{
    for (uint32_t k = 0; k < count; k++)
        if (memcmp(values + (size_t)k * stride * size, rest, size) != 0)
            return false;
    return true;
}

/* The LINEAR track of one bone value: frames[k * bones] (`size` bytes each),
 * or *out NULL when every frame is the rest value. */
static amx_result value_track(const cli_frames *f, const void *frames, amx_type type, const void *rest,
                              amx_track **out, amx_error *err)
{
    size_t size = type == AMX_TYPE_QUAT ? sizeof(amx_quat) : sizeof(amx_vec3);
    *out = NULL;
    if (all_rest(frames, size, f->count, f->bones, rest))
        return AMX_OK;
    unsigned char *keys = malloc(f->count * size);
    if (!keys)
        return AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t k = 0; k < f->count; k++)
        memcpy(keys + k * size, (const unsigned char *)frames + (size_t)k * f->bones * size, size);
    amx_track_desc d = {0};
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = type;
    d.key_count = f->count;
    d.times = f->times;
    if (type == AMX_TYPE_QUAT)
        d.values.q = (const amx_quat *)(const void *)keys;
    else
        d.values.v3 = (const amx_vec3 *)(const void *)keys;
    amx_result r = amx_track_create(&d, NULL, out, err);
    free(keys);
    return r;
}

/* Tracks and their names for the animated values of every bone. */
typedef struct bake_tracks {
    amx_track **tracks;
    char **names;
    uint32_t count;
} bake_tracks;

static void tracks_free(bake_tracks *t)
{
    for (uint32_t i = 0; i < t->count; i++) {
        amx_track_free(t->tracks[i]);
        free(t->names[i]);
    }
    free(t->tracks);
    free(t->names);
}

static amx_result add_track(bake_tracks *t, const char *bone, const char *value, amx_track *track)
{
    size_t n = strlen(bone) + strlen(value) + 2;
    char *name = malloc(n);
    if (!name) {
        amx_track_free(track);
        return AMX_ERR_OUT_OF_MEMORY;
    }
    snprintf(name, n, "%s.%s", bone, value);
    t->tracks[t->count] = track;
    t->names[t->count++] = name;
    return AMX_OK;
}

static amx_result bone_tracks(const cli_frames *f, const amx_skeleton *skel, uint32_t b, bake_tracks *t,
                              amx_error *err)
{
    amx_bone_desc rest;
    amx_skeleton_bone(skel, b, &rest);
    const void *frames[3] = {f->pos + b, f->rot + b, f->scale + b};
    const void *rests[3] = {&rest.pos, &rest.rot, &rest.scale};
    static const amx_type types[3] = {AMX_TYPE_VEC3, AMX_TYPE_QUAT, AMX_TYPE_VEC3};
    static const char *const values[3] = {"pos", "rotquat", "scale"};
    for (int v = 0; v < 3; v++) {
        amx_track *track = NULL;
        amx_result r = value_track(f, frames[v], types[v], rests[v], &track, err);
        if (r == AMX_OK && track)
            r = add_track(t, rest.name, values[v], track);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

/* The animation `name` of the frames' animated values. */
static amx_result frames_animation(const cli_frames *f, const amx_skeleton *skel, const char *name,
                                   amx_animation **out, amx_error *err)
{
    bake_tracks t = {0};
    t.tracks = calloc((size_t)f->bones * 3, sizeof *t.tracks);
    t.names = calloc((size_t)f->bones * 3, sizeof *t.names);
    amx_result r = t.tracks && t.names ? AMX_OK : AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t b = 0; b < f->bones && r == AMX_OK; b++)
        r = bone_tracks(f, skel, b, &t, err);
    if (r == AMX_OK) {
        amx_animation_desc d = {0};
        d.name = name;
        d.track_names = (const char *const *)t.names;
        d.tracks = t.tracks;
        d.track_count = t.count;
        d.has_min_end_time = true; /* the range even when the end holds still */
        d.min_end_time = f->times[f->count - 1];
        r = amx_animation_create(&d, NULL, out, err);
        if (r == AMX_OK)
            memset(t.tracks, 0, t.count * sizeof *t.tracks); /* the animation's now */
    }
    tracks_free(&t);
    return r;
}

int cli_frames_asset(const char *path, const cli_frames *f, const amx_skeleton *skeleton, const char *skeleton_name,
                     const char *name, amx_asset **out)
{
    amx_error err = {0};
    amx_animation *anim = NULL;
    amx_skeleton *copy = NULL;
    amx_result r = frames_animation(f, skeleton, name, &anim, &err);
    if (r == AMX_OK)
        r = cli_copy_skeleton(skeleton, NULL, &copy, &err);
    if (r == AMX_OK)
        r = cli_make_asset(&anim, 1, &copy, &skeleton_name, 1, out, &err);
    else
        amx_animation_free(anim);
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(path, "cannot make the animation", r, &err);
}

int cli_bake_mix(const char *path, const amx_asset *asset, const cli_mix *mix, const amx_skeleton *skeleton,
                 const char *skeleton_name, double from, double to, double rate, amx_asset **out)
{
    cli_frames f;
    cli_rig *rig = NULL;
    amx_result r = frames_alloc(&f, from, to, rate, amx_skeleton_bone_count(skeleton)) ? AMX_OK : AMX_ERR_OUT_OF_MEMORY;
    if (r == AMX_OK)
        r = cli_rig_create(asset, skeleton, &rig);
    if (r == AMX_OK)
        r = cli_rig_set_mix(rig, mix);
    if (r == AMX_OK)
        r = sample_frames(rig, &f);
    int status = r == AMX_OK ? cli_frames_asset(path, &f, skeleton, skeleton_name, "mix", out)
                             : cli_library_error(path, "cannot bake the mix", r, NULL);
    cli_rig_free(rig);
    cli_frames_free(&f);
    return status;
}
