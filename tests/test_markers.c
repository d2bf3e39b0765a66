/* Events and markers: crossings reported exactly once per crossing, across
 * loops, in backward play, with irregular frames; buffers; play lists;
 * payload tracks; errors. Expected counts come from the marker times. */
#include <math.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/markers.h"
#include "harness.h"

static const float marker_times[3] = {0.1f, 0.5f, 0.9f};
static const char *const marker_names[3] = {"step_left", "step_right", "sound"};

static amx_track *marker_track(void)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_CONSTANT;
    d.type = AMX_TYPE_STRING;
    d.key_count = 3;
    d.times = marker_times;
    d.values.s = marker_names;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

/* Counts per marker over frames from a to b (frame boundaries in `edges`). */
static void count_crossings(const amx_track *t, bool loop, const double *edges, int n, int counts[3],
                            bool *ordered)
{
    memset(counts, 0, 3 * sizeof counts[0]);
    *ordered = true;
    double last = edges[0];
    bool forward = edges[n - 1] > edges[0];
    for (int i = 0; i + 1 < n; i++) {
        amx_marker found[8];
        size_t count = 99;
        CHECK_RESULT(amx_markers_crossed(t, 0.0f, 1.0f, loop, edges[i], edges[i + 1], found, 8, &count), AMX_OK);
        for (size_t k = 0; k < count && k < 8; k++) {
            counts[found[k].key]++;
            CHECK(strcmp(found[k].name, marker_names[found[k].key]) == 0);
            CHECK_NEAR(found[k].key_time, marker_times[found[k].key], 0.0);
            if (forward ? found[k].time < last : found[k].time > last)
                *ordered = false;
            last = found[k].time;
            /* the crossing is inside the frame: (t0, t1] forward, [t1, t0) backward */
            if (forward)
                CHECK(found[k].time > edges[i] && found[k].time <= edges[i + 1]);
            else
                CHECK(found[k].time >= edges[i + 1] && found[k].time < edges[i]);
        }
    }
}

TEST(each_marker_once_per_loop_forward_backward_irregular)
{
    amx_track *t = marker_track();
    static double edges[2001];
    int counts[3];
    bool ordered;
    /* 3 loops at 60 Hz: 3 crossings each */
    for (int i = 0; i <= 180; i++)
        edges[i] = i / 60.0;
    count_crossings(t, true, edges, 181, counts, &ordered);
    CHECK(counts[0] == 3 && counts[1] == 3 && counts[2] == 3);
    CHECK(ordered);
    /* frames landing exactly on a marker (0.5 is a frame edge at 4 Hz) */
    for (int i = 0; i <= 12; i++)
        edges[i] = i * 0.25;
    count_crossings(t, true, edges, 13, counts, &ordered);
    CHECK(counts[0] == 3 && counts[1] == 3 && counts[2] == 3);
    /* backward play from 3 to 0 */
    for (int i = 0; i <= 180; i++)
        edges[i] = 3.0 - i / 60.0;
    count_crossings(t, true, edges, 181, counts, &ordered);
    CHECK(counts[0] == 3 && counts[1] == 3 && counts[2] == 3);
    CHECK(ordered);
    /* irregular frames from -2.05 to 7.95: every marker 10 times */
    uint64_t rng = amx_test_seed();
    int n = 0;
    for (double time = -2.05; time < 7.95 && n < 2000; time += (double)amx_test_rand_float(&rng, 0.001f, 0.2f))
        edges[n++] = time;
    edges[n++] = 7.95;
    count_crossings(t, true, edges, n, counts, &ordered);
    CHECK(counts[0] == 10 && counts[1] == 10 && counts[2] == 10);
    CHECK(ordered);
    /* clamped: each once over the whole range, none outside it */
    for (int i = 0; i <= 180; i++)
        edges[i] = -1.0 + i / 60.0;
    count_crossings(t, false, edges, 181, counts, &ordered);
    CHECK(counts[0] == 1 && counts[1] == 1 && counts[2] == 1);
    amx_track_free(t);
}

TEST(buffer_too_small_reports_the_total)
{
    amx_track *t = marker_track();
    amx_marker found[2];
    memset(found, 0, sizeof found);
    size_t count = 0;
    CHECK_RESULT(amx_markers_crossed(t, 0.0f, 1.0f, true, 0.0, 2.0, found, 2, &count), AMX_OK);
    CHECK_EQ_INT(count, 6);
    CHECK(strcmp(found[0].name, "step_left") == 0 && strcmp(found[1].name, "step_right") == 0);
    CHECK_RESULT(amx_markers_crossed(t, 0.0f, 1.0f, true, 0.0, 2.0, NULL, 0, &count), AMX_OK);
    CHECK_EQ_INT(count, 6);
    CHECK_RESULT(amx_markers_crossed(t, 0.0f, 1.0f, true, 0.3, 0.3, NULL, 0, &count), AMX_OK);
    CHECK_EQ_INT(count, 0);
    amx_track_free(t);
}

TEST(marker_errors)
{
    amx_track *t = marker_track();
    size_t count = 77;
    amx_value f = amx_value_float(1.0f);
    amx_track *not_markers = NULL;
    CHECK_RESULT(amx_track_create_default(&f, NULL, &not_markers), AMX_OK);
    CHECK_RESULT(amx_markers_crossed(not_markers, 0.0f, 1.0f, true, 0.0, 1.0, NULL, 0, &count),
                 AMX_ERR_TYPE_MISMATCH);
    CHECK_RESULT(amx_markers_crossed(t, 0.0f, 1.0f, true, (double)NAN, 1.0, NULL, 0, &count), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_markers_crossed(t, 1.0f, 0.0f, true, 0.0, 1.0, NULL, 0, &count), AMX_ERR_INVALID_RANGE);
    CHECK_RESULT(amx_markers_crossed(t, 0.0f, 1.0f, true, 0.0, 1e12, NULL, 0, &count), AMX_ERR_LIMIT);
    CHECK_RESULT(amx_markers_crossed(t, 0.0f, 1.0f, true, 0.0, 1.0, NULL, 4, &count), AMX_ERR_INVALID_ARGUMENT);
    CHECK_EQ_INT(count, 77);
    amx_track_free(not_markers);
    amx_track_free(t);
}

TEST(playlist_reports_markers_per_slot_with_payload)
{
    /* animation "walk": events + a float payload keyed at the same times */
    static const float volumes[3] = {0.25f, 0.5f, 1.0f};
    amx_track_desc pd;
    memset(&pd, 0, sizeof pd);
    pd.kind = AMX_TRACK_KIND_CONSTANT;
    pd.type = AMX_TYPE_FLOAT;
    pd.key_count = 3;
    pd.times = marker_times;
    pd.values.f = volumes;
    amx_track *payload = NULL;
    CHECK_RESULT(amx_track_create(&pd, NULL, &payload, NULL), AMX_OK);
    /* a keyed track over [0, 1] gives the animation its range */
    float span_times[2] = {0.0f, 1.0f}, span_values[2] = {0.0f, 1.0f};
    amx_track_desc sd_;
    memset(&sd_, 0, sizeof sd_);
    sd_.kind = AMX_TRACK_KIND_LINEAR;
    sd_.type = AMX_TYPE_FLOAT;
    sd_.key_count = 2;
    sd_.times = span_times;
    sd_.values.f = span_values;
    amx_track *span = NULL;
    CHECK_RESULT(amx_track_create(&sd_, NULL, &span, NULL), AMX_OK);
    const char *names[3] = {"events", "events.volume", "Hips.x"};
    amx_track *tracks[3] = {marker_track(), payload, span};
    amx_animation_desc ad = {"walk", names, tracks, 3, false, 0.0f};
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    amx_playlist pl;
    amx_playlist_init(&pl, set);
    /* slot 0 loops at normal speed, slot 3 plays clamped at double speed from global 1 */
    CHECK_RESULT(amx_playlist_set_animation(&pl, 0, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 3, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_speed(&pl, 3, 2.0f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_time_origin(&pl, 3, 1.0), AMX_OK);
    int per_slot[8] = {0};
    double volume_sum = 0.0;
    for (int f = 0; f < 120; f++) { /* two seconds at 60 Hz */
        amx_playlist_marker found[16];
        size_t count = 0;
        CHECK_RESULT(amx_playlist_markers(&pl, "events", f / 60.0, (f + 1) / 60.0, found, 16, &count), AMX_OK);
        for (size_t i = 0; i < count; i++) {
            per_slot[found[i].slot]++;
            amx_value v;
            CHECK_RESULT(amx_track_eval(payload, found[i].marker.key_time, NULL, &v), AMX_OK);
            volume_sum += (double)v.as.f;
        }
    }
    CHECK_EQ_INT(per_slot[0], 6); /* 2 loops x 3 markers */
    CHECK_EQ_INT(per_slot[3], 3); /* once through, between global 1 and 1.5 */
    CHECK_NEAR(volume_sum, 3.0 * (0.25 + 0.5 + 1.0), 1e-6);
    size_t count = 0;
    CHECK_RESULT(amx_playlist_markers(&pl, "no_such_track", 0.0, 2.0, NULL, 0, &count), AMX_OK);
    CHECK_EQ_INT(count, 0);
    amx_playlist unset;
    amx_playlist_init(&unset, NULL);
    CHECK_RESULT(amx_playlist_markers(&unset, "events", 0.0, 2.0, NULL, 0, &count), AMX_ERR_NO_ANIMATION_SET);
    amx_animation_set_free(set);
}

TEST_MAIN(TEST_ENTRY(each_marker_once_per_loop_forward_backward_irregular),
          TEST_ENTRY(buffer_too_small_reports_the_total), TEST_ENTRY(marker_errors),
          TEST_ENTRY(playlist_reports_markers_per_slot_with_payload))
