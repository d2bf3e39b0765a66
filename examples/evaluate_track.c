/* Evaluate keyframe tracks: a TCB float curve and a rotation.
 *
 * Builds two tracks from keys, then samples them forward in time with a
 * cursor (O(1) per step) and prints a small table. */
#include <stdio.h>

#include "animix/animix.h"

static amx_track *make_height_track(void)
{
    /* A bouncing height: TCB keys (tension, continuity, bias, ease to, ease from). */
    static const float times[] = {0.0f, 0.5f, 1.0f, 1.5f};
    static const float heights[] = {0.0f, 1.0f, 0.25f, 0.0f};
    static const amx_tcb params[] = {
        {0, 0, 0, 0, 0}, {0.5f, 0, 0, 0, 0}, {0, 0, 0.5f, 0, 0}, {0, 0, 0, 0.5f, 0}};
    amx_track_desc desc = {0};
    desc.kind = AMX_TRACK_KIND_TCB;
    desc.type = AMX_TYPE_FLOAT;
    desc.key_count = 4;
    desc.times = times;
    desc.values.f = heights;
    desc.tcb = params;

    amx_track *track = NULL;
    amx_error err;
    if (amx_track_create(&desc, NULL, &track, &err) != AMX_OK) {
        fprintf(stderr, "height track: %s\n", err.message);
        return NULL;
    }
    return track;
}

static amx_track *make_spin_track(void)
{
    /* A quarter turn about Z in one second, linear (shortest-arc slerp). */
    static const float times[] = {0.0f, 1.0f};
    amx_quat keys[2];
    keys[0] = amx_quat_identity();
    keys[1] = amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), AMX_PI * 0.5f);
    amx_track_desc desc = {0};
    desc.kind = AMX_TRACK_KIND_LINEAR;
    desc.type = AMX_TYPE_QUAT;
    desc.key_count = 2;
    desc.times = times;
    desc.values.q = keys;

    amx_track *track = NULL;
    amx_error err;
    if (amx_track_create(&desc, NULL, &track, &err) != AMX_OK) {
        fprintf(stderr, "spin track: %s\n", err.message);
        return NULL;
    }
    return track;
}

int main(void)
{
    amx_track *height = make_height_track();
    amx_track *spin = make_spin_track();
    if (!height || !spin)
        return 1;

    /* One cursor per track makes forward playback O(1) per evaluation. */
    amx_track_cursor height_cursor = {0}, spin_cursor = {0};
    printf("%6s %10s %24s\n", "time", "height", "spin angle (deg, about Z)");
    for (int frame = 0; frame <= 12; frame++) {
        float t = (float)frame * 0.125f;
        amx_value h, q;
        if (amx_track_eval(height, t, &height_cursor, &h) != AMX_OK ||
            amx_track_eval(spin, t, &spin_cursor, &q) != AMX_OK)
            return 1;
        amx_vec3 axis;
        float angle;
        amx_quat_to_angle_axis(q.as.q, &axis, &angle);
        printf("%6.3f %10.4f %24.2f\n", (double)t, (double)h.as.f, (double)(angle * 180.0f / AMX_PI));
    }

    amx_track_free(height);
    amx_track_free(spin);
    return 0;
}
