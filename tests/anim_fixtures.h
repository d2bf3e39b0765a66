/* Test fixtures for animations, sets and mixers: one-call track and animation
 * builders that abort the test program on unexpected failures (a fixture that
 * cannot be built makes every later check meaningless). */
#ifndef AMX_ANIM_FIXTURES_H
#define AMX_ANIM_FIXTURES_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "animix/animix.h"

/* Allocator of every fixture object (NULL: the C library); set it to count them. */
static const amx_allocator *fx_allocator = NULL;

static inline void fixture_must(amx_result r, const char *what)
{
    if (r != AMX_OK) {
        fprintf(stderr, "fixture failed: %s: %s\n", what, amx_result_name(r));
        exit(3);
    }
}

/* LINEAR float track through (times[k], values[k]). */
static inline amx_track *fx_linear_floats(uint32_t count, const float *times, const float *values, bool loop)
{
    amx_track_desc d = {0};
    amx_track *track = NULL;
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = AMX_TYPE_FLOAT;
    d.key_count = count;
    d.times = times;
    d.values.f = values;
    d.loop = loop;
    fixture_must(amx_track_create(&d, fx_allocator, &track, NULL), "linear float track");
    return track;
}

/* Two-key LINEAR float track (t0, v0) -> (t1, v1). */
static inline amx_track *fx_linear_float(float t0, float v0, float t1, float v1, bool loop)
{
    float times[2] = {t0, t1}, values[2] = {v0, v1};
    return fx_linear_floats(2, times, values, loop);
}

/* Two-key LINEAR quaternion track (t0, q0) -> (t1, q1). */
static inline amx_track *fx_linear_quat(float t0, amx_quat q0, float t1, amx_quat q1)
{
    float times[2] = {t0, t1};
    amx_quat values[2] = {q0, q1};
    amx_track_desc d = {0};
    amx_track *track = NULL;
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = AMX_TYPE_QUAT;
    d.key_count = 2;
    d.times = times;
    d.values.q = values;
    fixture_must(amx_track_create(&d, fx_allocator, &track, NULL), "linear quat track");
    return track;
}

/* One-key CONSTANT track of value v (any type). */
static inline amx_track *fx_constant(amx_value v)
{
    float time = 0.0f;
    amx_track_desc d = {0};
    amx_track *track = NULL;
    d.kind = AMX_TRACK_KIND_CONSTANT;
    d.type = v.type;
    d.key_count = 1;
    d.times = &time;
    switch (v.type) {
    case AMX_TYPE_FLOAT: d.values.f = &v.as.f; break;
    case AMX_TYPE_VEC3: d.values.v3 = &v.as.v3; break;
    case AMX_TYPE_QUAT: d.values.q = &v.as.q; break;
    case AMX_TYPE_INT: d.values.i = &v.as.i; break;
    case AMX_TYPE_RGBA: d.values.c = &v.as.c; break;
    case AMX_TYPE_BOOL: d.values.b = &v.as.b; break;
    case AMX_TYPE_STRING: d.values.s = &v.as.s; break;
    case AMX_TYPE_COUNT: break;
    }
    fixture_must(amx_track_create(&d, fx_allocator, &track, NULL), "constant track");
    return track;
}

static inline amx_track *fx_const_float(float f) { return fx_constant(amx_value_float(f)); }

static inline amx_track *fx_default(amx_value v)
{
    amx_track *track = NULL;
    fixture_must(amx_track_create_default(&v, fx_allocator, &track), "default track");
    return track;
}

/* Rotation of angle a about Z. */
static inline amx_quat fx_quat_z(float a) { return amx_quat_make(0.0f, 0.0f, sinf(0.5f * a), cosf(0.5f * a)); }

static inline amx_animation *fx_animation(const char *name, uint32_t count, const char *const *names,
                                          amx_track *const *tracks)
{
    amx_animation_desc d = {0};
    amx_animation *anim = NULL;
    d.name = name;
    d.track_names = names;
    d.tracks = tracks;
    d.track_count = count;
    fixture_must(amx_animation_create(&d, fx_allocator, &anim, NULL), "animation");
    return anim;
}

/* One-track animation. */
static inline amx_animation *fx_animation1(const char *name, const char *track_name, amx_track *track)
{
    return fx_animation(name, 1, &track_name, &track);
}

static inline amx_weight_template *fx_template(const char *name, uint32_t count, const char *const *names,
                                               const float *weights)
{
    amx_weight_template_desc d = {0};
    amx_weight_template *tpl = NULL;
    d.name = name;
    d.channel_names = names;
    d.weights = weights;
    d.count = count;
    fixture_must(amx_weight_template_create(&d, fx_allocator, &tpl, NULL), "weight template");
    return tpl;
}

static inline amx_animation_set *fx_set(uint32_t count, amx_animation *const *anims, uint32_t template_count,
                                        amx_weight_template *const *templates)
{
    amx_animation_set_desc d = {0};
    amx_animation_set *set = NULL;
    d.animations = anims;
    d.animation_count = count;
    d.templates = templates;
    d.template_count = template_count;
    fixture_must(amx_animation_set_create(&d, fx_allocator, &set, NULL), "animation set");
    return set;
}

#endif /* AMX_ANIM_FIXTURES_H */
