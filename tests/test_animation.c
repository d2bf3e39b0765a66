/* Animations, weight templates and animation sets: ranges, sorting, lookups,
 * validation codes and allocation-failure injection. */
#include <string.h>

#include "anim_fixtures.h"
#include "harness.h"

/* ---- animation ---- */

TEST(animation_range_from_keyed_tracks)
{
    /* keyed [1, 3] and [0.5, 2]; a DEFAULT track does not pull begin to 0 */
    const char *names[3] = {"a", "b", "rest"};
    amx_track *tracks[3] = {fx_linear_float(1.0f, 0.0f, 3.0f, 1.0f, false),
                            fx_linear_float(0.5f, 0.0f, 2.0f, 1.0f, false), fx_default(amx_value_float(7.0f))};
    amx_animation *anim = fx_animation("walk", 3, names, tracks);
    CHECK(strcmp(amx_animation_name(anim), "walk") == 0);
    CHECK_NEAR(amx_animation_begin(anim), 0.5, 0.0);
    CHECK_NEAR(amx_animation_end(anim), 3.0, 0.0);
    CHECK(!amx_animation_loops(anim));
    CHECK_EQ_INT(amx_animation_track_count(anim), 3);
    amx_animation_free(anim);
}

TEST(animation_min_end_time)
{
    const char *name = "a";
    float cases[4][2] = {/* min_end, expected end */ {5.0f, 5.0f}, {1.0f, 3.0f}, {3.0f, 3.0f}, {-4.0f, 3.0f}};
    for (int i = 0; i < 4; i++) {
        amx_track *track = fx_linear_float(1.0f, 0.0f, 3.0f, 1.0f, false);
        amx_animation_desc d = {"anim", &name, &track, 1, true, cases[i][0]};
        amx_animation *anim = NULL;
        CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_OK);
        CHECK_NEAR(amx_animation_begin(anim), 1.0, 0.0);
        CHECK_NEAR(amx_animation_end(anim), cases[i][1], 0.0);
        amx_animation_free(anim);
    }
}

TEST(animation_without_keyed_tracks)
{
    /* begin = end = 0, then end = max(0, min_end_time) */
    const char *name = "rest";
    float min_ends[3] = {2.5f, -1.0f, 0.0f}, ends[3] = {2.5f, 0.0f, 0.0f};
    for (int i = 0; i < 3; i++) {
        amx_track *track = fx_default(amx_value_float(1.0f));
        amx_animation_desc d = {"anim", &name, &track, 1, true, min_ends[i]};
        amx_animation *anim = NULL;
        CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_OK);
        CHECK_NEAR(amx_animation_begin(anim), 0.0, 0.0);
        CHECK_NEAR(amx_animation_end(anim), ends[i], 0.0);
        amx_animation_free(anim);
    }
    amx_animation_desc empty = {"empty", NULL, NULL, 0, false, 0.0f};
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&empty, NULL, &anim, NULL), AMX_OK);
    CHECK_NEAR(amx_animation_begin(anim), 0.0, 0.0);
    CHECK_NEAR(amx_animation_end(anim), 0.0, 0.0);
    CHECK(amx_animation_loops(anim)); /* no track: every track loops */
    CHECK_EQ_INT(amx_animation_track_count(anim), 0);
    amx_animation_free(anim);
}

TEST(animation_loops_iff_all_tracks_loop)
{
    const char *names[2] = {"x", "y"};
    amx_track *looping[2] = {fx_linear_float(0.0f, 0.0f, 1.0f, 1.0f, true),
                             fx_linear_float(0.0f, 0.0f, 2.0f, 1.0f, true)};
    amx_animation *anim = fx_animation("loop", 2, names, looping);
    CHECK(amx_animation_loops(anim));
    amx_animation_free(anim);
    amx_track *mixed[2] = {fx_linear_float(0.0f, 0.0f, 1.0f, 1.0f, true),
                           fx_linear_float(0.0f, 0.0f, 2.0f, 1.0f, false)};
    anim = fx_animation("mixed", 2, names, mixed);
    CHECK(!amx_animation_loops(anim));
    amx_animation_free(anim);
}

TEST(animation_tracks_sorted_and_found)
{
    const char *names[4] = {"b", "Z", "a", "\xc3\xa9t\xc3\xa9"}; /* byte-wise: "Z" < "a" < "b" < UTF-8 */
    amx_track *tracks[4] = {fx_const_float(1.0f), fx_const_float(2.0f), fx_const_float(3.0f), fx_const_float(4.0f)};
    amx_animation *anim = fx_animation("anim", 4, names, tracks);
    const char *sorted[4] = {"Z", "a", "b", "\xc3\xa9t\xc3\xa9"};
    const amx_track *sorted_tracks[4] = {tracks[1], tracks[2], tracks[0], tracks[3]};
    for (uint32_t i = 0; i < 4; i++) {
        uint32_t index = 99;
        CHECK(strcmp(amx_animation_track_name(anim, i), sorted[i]) == 0);
        CHECK(amx_animation_track(anim, i) == sorted_tracks[i]);
        CHECK_RESULT(amx_animation_find_track(anim, sorted[i], &index), AMX_OK);
        CHECK_EQ_INT(index, i);
    }
    uint32_t index = 77;
    CHECK_RESULT(amx_animation_find_track(anim, "c", &index), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_animation_find_track(anim, "", &index), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_animation_find_track(anim, "aa", &index), AMX_ERR_NOT_FOUND);
    CHECK_EQ_INT(index, 77);
    CHECK(amx_animation_track_name(anim, 4) == NULL);
    CHECK(amx_animation_track(anim, 4) == NULL);
    amx_animation_free(anim);
}

TEST(animation_names_are_copied)
{
    char name[8] = "run", track_name[8] = "pos";
    const char *names[1] = {track_name};
    amx_track *track = fx_const_float(1.0f);
    amx_animation *anim = fx_animation(name, 1, names, &track);
    strcpy(name, "xxx");
    strcpy(track_name, "yyy");
    CHECK(strcmp(amx_animation_name(anim), "run") == 0);
    CHECK(strcmp(amx_animation_track_name(anim, 0), "pos") == 0);
    amx_animation_free(anim);
}

static void *refuse_alloc(void *user, size_t size, size_t align)
{
    (void)user;
    (void)size;
    (void)align;
    return NULL;
}

TEST(animation_rejects_bad_descs)
{
    amx_track *tracks[2] = {fx_const_float(1.0f), fx_const_float(2.0f)};
    const char *dup[2] = {"same", "same"}, *ok[2] = {"a", "b"}, *empty[2] = {"a", ""}, *null_name[2] = {"a", NULL};
    amx_track *null_track[2] = {tracks[0], NULL};
    amx_animation *anim = (amx_animation *)&anim; /* must stay untouched */
    amx_animation *const untouched = anim;
    amx_error err = {AMX_OK, ""};

    amx_animation_desc d = {"anim", dup, tracks, 2, false, 0.0f};
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, &err), AMX_ERR_DUPLICATE_NAME);
    CHECK_RESULT(err.code, AMX_ERR_DUPLICATE_NAME);
    CHECK(strstr(err.message, "same") != NULL);
    d.track_names = empty;
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_ERR_INVALID_ARGUMENT);
    d.track_names = null_name;
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_ERR_INVALID_ARGUMENT);
    d.track_names = ok;
    d.tracks = null_track;
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_ERR_INVALID_ARGUMENT);
    amx_track *twice[3] = {tracks[1], tracks[0], tracks[1]}; /* would be freed twice */
    const char *three[3] = {"a", "b", "c"};
    amx_animation_desc d3 = {"anim", three, twice, 3, false, 0.0f};
    CHECK_RESULT(amx_animation_create(&d3, NULL, &anim, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "'a'") != NULL && strstr(err.message, "twice") != NULL);
    d.tracks = tracks;
    d.name = "";
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_ERR_INVALID_ARGUMENT);
    d.name = NULL;
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_ERR_INVALID_ARGUMENT);
    d.name = "anim";
    d.has_min_end_time = true;
    d.min_end_time = NAN;
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_ERR_NON_FINITE);
    d.min_end_time = INFINITY;
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_ERR_NON_FINITE);
    d.has_min_end_time = false;
    amx_allocator half = {refuse_alloc, NULL, NULL}; /* alloc without free */
    CHECK_RESULT(amx_animation_create(&d, &half, &anim, NULL), AMX_ERR_INVALID_ARGUMENT);
    d.track_names = NULL;
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_animation_create(NULL, NULL, &anim, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(anim == untouched);
    /* the caller still owns the tracks after every failure */
    amx_track_free(tracks[0]);
    amx_track_free(tracks[1]);
}

TEST(animation_allocation_failures)
{
    const char *names[3] = {"c", "a", "b"};
    amx_track *tracks[3] = {fx_const_float(1.0f), fx_const_float(2.0f), fx_const_float(3.0f)};
    amx_animation_desc d = {"anim", names, tracks, 3, false, 0.0f};
    bool created = false;
    for (long n = 1; n < 20 && !created; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_animation *anim = NULL;
        amx_result r = amx_animation_create(&d, &ta.allocator, &anim, NULL);
        if (r == AMX_OK) {
            created = true;
            CHECK(ta.live_blocks > 0);
            CHECK_EQ_INT(amx_animation_track_count(anim), 3);
            /* the animation owns the tracks now; freeing it frees them and its memory */
            amx_animation_free(anim);
            CHECK_EQ_INT(ta.live_blocks, 0);
            CHECK_EQ_INT(ta.live_bytes, 0);
        } else {
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
            CHECK(anim == NULL);
            CHECK_EQ_INT(ta.live_blocks, 0);
            /* the tracks are still the caller's and still valid */
            amx_value v;
            CHECK_RESULT(amx_track_eval(tracks[0], 0.0f, NULL, &v), AMX_OK);
            CHECK_NEAR(v.as.f, 1.0, 0.0);
        }
    }
    CHECK(created);
}

/* ---- weight templates ---- */

TEST(template_sorted_and_validated)
{
    const char *names[3] = {"Spine.rotquat", "Hips.pos", "Head.rotquat"};
    float weights[3] = {1.0f, 0.0f, 0.5f};
    amx_weight_template *tpl = fx_template("upper", 3, names, weights);
    CHECK(strcmp(amx_weight_template_name(tpl), "upper") == 0);
    CHECK_EQ_INT(amx_weight_template_count(tpl), 3);
    CHECK(strcmp(amx_weight_template_channel(tpl, 0), "Head.rotquat") == 0);
    CHECK(strcmp(amx_weight_template_channel(tpl, 1), "Hips.pos") == 0);
    CHECK(strcmp(amx_weight_template_channel(tpl, 2), "Spine.rotquat") == 0);
    CHECK_NEAR(amx_weight_template_weight(tpl, 0), 0.5, 0.0);
    CHECK_NEAR(amx_weight_template_weight(tpl, 1), 0.0, 0.0);
    CHECK_NEAR(amx_weight_template_weight(tpl, 2), 1.0, 0.0);
    CHECK(amx_weight_template_channel(tpl, 3) == NULL);
    amx_weight_template_free(tpl);

    float bad[5] = {NAN, -0.1f, 1.1f, INFINITY, -INFINITY};
    for (int i = 0; i < 5; i++) {
        amx_weight_template *out = NULL;
        amx_weight_template_desc d = {"t", names, &bad[i], 1};
        CHECK_RESULT(amx_weight_template_create(&d, NULL, &out, NULL), AMX_ERR_INVALID_WEIGHT);
        CHECK(out == NULL);
    }
    const char *dup[2] = {"a", "a"}, *empty[1] = {""};
    float two[2] = {0.5f, 0.5f};
    amx_weight_template *out = NULL;
    amx_weight_template_desc d = {"t", dup, two, 2};
    CHECK_RESULT(amx_weight_template_create(&d, NULL, &out, NULL), AMX_ERR_DUPLICATE_NAME);
    d.channel_names = empty;
    d.count = 1;
    CHECK_RESULT(amx_weight_template_create(&d, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    d.channel_names = names;
    d.name = "";
    CHECK_RESULT(amx_weight_template_create(&d, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    d.name = "t";
    d.weights = NULL;
    CHECK_RESULT(amx_weight_template_create(&d, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(out == NULL);
}

TEST(template_allocation_failures)
{
    const char *names[2] = {"b", "a"};
    float weights[2] = {0.25f, 0.75f};
    amx_weight_template_desc d = {"t", names, weights, 2};
    bool created = false;
    for (long n = 1; n < 10 && !created; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_weight_template *tpl = NULL;
        amx_result r = amx_weight_template_create(&d, &ta.allocator, &tpl, NULL);
        if (r == AMX_OK) {
            created = true;
            CHECK_NEAR(amx_weight_template_weight(tpl, 0), 0.75, 0.0);
            amx_weight_template_free(tpl);
        } else {
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
            CHECK(tpl == NULL);
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    CHECK(created);
}

/* ---- animation sets ---- */

/* Set of two animations: "walk" {b: float, d: vec3}, "run" {a, b: float, c: quat}. */
static amx_animation_set *make_two_animation_set(amx_track **walk_b, amx_track **run_b)
{
    const char *walk_names[2] = {"d", "b"};
    amx_track *walk_tracks[2] = {fx_constant(amx_value_vec3(amx_vec3_make(1.0f, 2.0f, 3.0f))), fx_const_float(1.0f)};
    const char *run_names[3] = {"c", "b", "a"};
    amx_track *run_tracks[3] = {fx_constant(amx_value_quat(amx_quat_identity())), fx_const_float(2.0f),
                                fx_const_float(3.0f)};
    *walk_b = walk_tracks[1];
    *run_b = run_tracks[1];
    amx_animation *anims[2] = {fx_animation("walk", 2, walk_names, walk_tracks),
                               fx_animation("run", 3, run_names, run_tracks)};
    return fx_set(2, anims, 0, NULL);
}

TEST(set_channels_are_sorted_union)
{
    amx_track *walk_b, *run_b;
    amx_animation_set *set = make_two_animation_set(&walk_b, &run_b);
    const char *expected[4] = {"a", "b", "c", "d"};
    amx_type types[4] = {AMX_TYPE_FLOAT, AMX_TYPE_FLOAT, AMX_TYPE_QUAT, AMX_TYPE_VEC3};
    CHECK_EQ_INT(amx_animation_set_channel_count(set), 4);
    for (uint32_t c = 0; c < 4; c++) {
        uint32_t id = 99;
        CHECK(strcmp(amx_animation_set_channel_name(set, c), expected[c]) == 0);
        CHECK_EQ_INT(amx_animation_set_channel_type(set, c), types[c]);
        CHECK_RESULT(amx_animation_set_find_channel(set, expected[c], &id), AMX_OK);
        CHECK_EQ_INT(id, c);
    }
    CHECK(amx_animation_set_channel_name(set, 4) == NULL);
    CHECK_EQ_INT(amx_animation_set_channel_type(set, 4), AMX_TYPE_COUNT);
    /* animations in creation order, found by name */
    uint32_t index = 99;
    CHECK(strcmp(amx_animation_name(amx_animation_set_animation(set, 0)), "walk") == 0);
    CHECK(strcmp(amx_animation_name(amx_animation_set_animation(set, 1)), "run") == 0);
    CHECK_RESULT(amx_animation_set_find_animation(set, "run", &index), AMX_OK);
    CHECK_EQ_INT(index, 1);
    CHECK_RESULT(amx_animation_set_find_animation(set, "walk", &index), AMX_OK);
    CHECK_EQ_INT(index, 0);
    index = 99;
    CHECK_RESULT(amx_animation_set_find_animation(set, "jump", &index), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_animation_set_find_template(set, "upper", &index), AMX_ERR_NOT_FOUND);
    CHECK_EQ_INT(index, 99);
    CHECK(amx_animation_set_animation(set, 2) == NULL);
    /* per-animation track of a channel */
    CHECK(amx_animation_set_track(set, 0, 1) == walk_b);
    CHECK(amx_animation_set_track(set, 1, 1) == run_b);
    CHECK(amx_animation_set_track(set, 0, 0) == NULL); /* walk has no "a" */
    CHECK(amx_animation_set_track(set, 0, 2) == NULL);
    CHECK(amx_animation_set_track(set, 0, 3) != NULL);
    CHECK(amx_animation_set_track(set, 1, 3) == NULL);
    CHECK(amx_animation_set_track(set, 2, 0) == NULL);
    CHECK(amx_animation_set_track(set, 0, 4) == NULL);
    amx_animation_set_free(set);
}

TEST(set_find_channel_with_prefix)
{
    const char *names[3] = {"Hips.pos", "Hips.rotquat", "Hip"};
    amx_track *tracks[3] = {fx_const_float(1.0f), fx_const_float(1.0f), fx_const_float(1.0f)};
    amx_animation *anim = fx_animation("a", 3, names, tracks);
    amx_animation_set *set = fx_set(1, &anim, 0, NULL);
    uint32_t id = 99, direct = 98;
    CHECK_RESULT(amx_animation_set_find_channel(set, "Hips.pos", &direct), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_channel2(set, "Hips.", "pos", &id), AMX_OK);
    CHECK_EQ_INT(id, direct);
    CHECK_RESULT(amx_animation_set_find_channel2(set, "Hi", "ps.pos", &id), AMX_OK);
    CHECK_EQ_INT(id, direct);
    CHECK_RESULT(amx_animation_set_find_channel2(set, NULL, "Hips.pos", &id), AMX_OK);
    CHECK_EQ_INT(id, direct);
    CHECK_RESULT(amx_animation_set_find_channel2(set, "", "Hip", &id), AMX_OK);
    CHECK_EQ_INT(id, 0); /* "Hip" sorts first */
    CHECK_RESULT(amx_animation_set_find_channel2(set, "Hips.", "", &id), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_animation_set_find_channel2(set, "Hips.", "po", &id), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_animation_set_find_channel2(set, "Hips.", "posx", &id), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_animation_set_find_channel2(set, "Hip", "", &id), AMX_OK);
    CHECK_EQ_INT(id, 0);
    id = 55;
    CHECK_RESULT(amx_animation_set_find_channel(set, "Hips", &id), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_animation_set_find_channel(set, "", &id), AMX_ERR_NOT_FOUND);
    CHECK_EQ_INT(id, 55);
    amx_animation_set_free(set);
}

TEST(set_rejects_type_mismatch_and_duplicates)
{
    amx_animation *a = fx_animation1("a", "x", fx_const_float(1.0f));
    amx_animation *b = fx_animation1("b", "x", fx_constant(amx_value_vec3(amx_vec3_make(0.0f, 0.0f, 0.0f))));
    amx_animation *a2 = fx_animation1("a", "y", fx_const_float(1.0f));
    const char *tn = "x";
    float tw = 0.5f;
    amx_weight_template *t1 = fx_template("upper", 1, &tn, &tw), *t2 = fx_template("upper", 1, &tn, &tw);
    amx_animation_set *set = NULL;
    amx_error err = {AMX_OK, ""};

    amx_animation *mismatch[2] = {a, b};
    amx_animation_set_desc d = {mismatch, 2, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&d, NULL, &set, &err), AMX_ERR_TYPE_MISMATCH);
    CHECK(strstr(err.message, "'x'") != NULL);
    amx_animation *dup[2] = {a, a2};
    d.animations = dup;
    CHECK_RESULT(amx_animation_set_create(&d, NULL, &set, NULL), AMX_ERR_DUPLICATE_NAME);
    amx_animation *same[2] = {a, a};
    d.animations = same;
    CHECK_RESULT(amx_animation_set_create(&d, NULL, &set, NULL), AMX_ERR_DUPLICATE_NAME);
    amx_weight_template *templates[2] = {t1, t2};
    d.animations = &a;
    d.animation_count = 1;
    d.templates = templates;
    d.template_count = 2;
    CHECK_RESULT(amx_animation_set_create(&d, NULL, &set, NULL), AMX_ERR_DUPLICATE_NAME);
    amx_animation *null_anim = NULL;
    d.animations = &null_anim;
    d.template_count = 0;
    CHECK_RESULT(amx_animation_set_create(&d, NULL, &set, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(set == NULL);

    /* everything is still the caller's: a valid set takes a and t1 */
    d.animations = &a;
    d.templates = &t1;
    d.template_count = 1;
    CHECK_RESULT(amx_animation_set_create(&d, NULL, &set, NULL), AMX_OK);
    uint32_t index = 9;
    CHECK_RESULT(amx_animation_set_find_template(set, "upper", &index), AMX_OK);
    CHECK_EQ_INT(index, 0);
    CHECK(amx_animation_set_template(set, 0) == t1);
    CHECK_EQ_INT(amx_animation_set_template_count(set), 1);
    amx_animation_set_free(set);
    amx_animation_free(b);
    amx_animation_free(a2);
    amx_weight_template_free(t2);
}

TEST(set_empty)
{
    amx_animation_set *set = NULL;
    amx_animation_set_desc d = {NULL, 0, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&d, NULL, &set, NULL), AMX_OK);
    uint32_t id;
    CHECK_EQ_INT(amx_animation_set_channel_count(set), 0);
    CHECK_EQ_INT(amx_animation_set_animation_count(set), 0);
    CHECK_RESULT(amx_animation_set_find_channel(set, "x", &id), AMX_ERR_NOT_FOUND);
    amx_animation_set_free(set);
    amx_animation_set_free(NULL);
    amx_animation_free(NULL);
    amx_weight_template_free(NULL);
}

TEST(set_allocation_failures)
{
    /* animations and template built with their own allocator: only the set's counts */
    const char *names[2] = {"p", "q"};
    amx_track *walk[2] = {fx_const_float(1.0f), fx_const_float(2.0f)};
    amx_animation *anims[2] = {fx_animation("walk", 2, names, walk), fx_animation1("run", "r", fx_const_float(3.0f))};
    float w = 0.5f;
    amx_weight_template *tpl = fx_template("t", 1, names, &w);
    amx_animation_set_desc d = {anims, 2, &tpl, 1};
    bool created = false;
    for (long n = 1; n < 20 && !created; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_animation_set *set = NULL;
        amx_result r = amx_animation_set_create(&d, &ta.allocator, &set, NULL);
        if (r == AMX_OK) {
            created = true;
            CHECK_EQ_INT(amx_animation_set_channel_count(set), 3);
            CHECK_EQ_INT(ta.live_blocks, 1); /* the scratch array is released */
            amx_animation_set_free(set);
        } else {
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
            CHECK(set == NULL);
            CHECK(strcmp(amx_animation_name(anims[0]), "walk") == 0); /* still alive, still the caller's */
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
        CHECK_EQ_INT(ta.live_bytes, 0);
    }
    CHECK(created);
}

TEST(user_allocator_used_for_everything)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    const char *name = "x";
    amx_track *track = fx_const_float(1.0f);
    amx_animation_desc ad = {"a", &name, &track, 1, false, 0.0f};
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, &ta.allocator, &anim, NULL), AMX_OK);
    float w = 1.0f;
    amx_weight_template_desc td = {"t", &name, &w, 1};
    amx_weight_template *tpl = NULL;
    CHECK_RESULT(amx_weight_template_create(&td, &ta.allocator, &tpl, NULL), AMX_OK);
    amx_animation_set_desc sd = {&anim, 1, &tpl, 1};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, &ta.allocator, &set, NULL), AMX_OK);
    CHECK_EQ_INT(ta.live_blocks, 3);
    amx_animation_set_free(set);
    CHECK_EQ_INT(ta.live_blocks, 0);
    CHECK_EQ_INT(ta.live_bytes, 0);
}

TEST_MAIN(TEST_ENTRY(animation_range_from_keyed_tracks), TEST_ENTRY(animation_min_end_time),
          TEST_ENTRY(animation_without_keyed_tracks), TEST_ENTRY(animation_loops_iff_all_tracks_loop),
          TEST_ENTRY(animation_tracks_sorted_and_found), TEST_ENTRY(animation_names_are_copied),
          TEST_ENTRY(animation_rejects_bad_descs), TEST_ENTRY(animation_allocation_failures),
          TEST_ENTRY(template_sorted_and_validated), TEST_ENTRY(template_allocation_failures),
          TEST_ENTRY(set_channels_are_sorted_union), TEST_ENTRY(set_find_channel_with_prefix),
          TEST_ENTRY(set_rejects_type_mismatch_and_duplicates), TEST_ENTRY(set_empty),
          TEST_ENTRY(set_allocation_failures), TEST_ENTRY(user_allocator_used_for_everything))
