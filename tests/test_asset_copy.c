/* amx_animation_copy and amx_asset_add_animations: deep copies that
 * evaluate and serialise exactly as the originals, extra animations added,
 * inputs only read, failures leaving nothing behind. */
#include <stdlib.h>
#include <string.h>

#include "animix/amx_format.h"
#include "animix/animix.h"
#include "format_fixtures.h"
#include "harness.h"

/* The binary form of an asset: equal bytes mean equal content, key for key. */
static amx_buffer saved(const amx_asset *asset)
{
    amx_buffer b = {0};
    amx_error e;
    ff_must(amx_asset_save_binary(asset, NULL, &b, &e), &e, "save");
    return b;
}

TEST(animation_copy_evaluates_like_the_original)
{
    amx_asset *asset = ff_full_asset(99, NULL);
    const amx_animation_set *set = amx_asset_animation_set(asset);
    for (uint32_t i = 0; i < amx_animation_set_animation_count(set); i++) {
        const amx_animation *src = amx_animation_set_animation(set, i);
        amx_animation *copy = NULL;
        CHECK_RESULT(amx_animation_copy(src, NULL, NULL, &copy, NULL), AMX_OK);
        ff_check_animation(src, copy, 301); /* every key's data, then 301 samples bit for bit */
        amx_animation_free(copy);
    }
    amx_animation *renamed = NULL;
    CHECK_RESULT(amx_animation_copy(amx_animation_set_animation(set, 0), "walk 2", NULL, &renamed, NULL), AMX_OK);
    CHECK(strcmp(amx_animation_name(renamed), "walk 2") == 0);
    amx_animation_free(renamed);
    amx_asset_free(asset);
}

TEST(animation_copy_rejects_bad_arguments)
{
    amx_asset *asset = ff_small_asset(NULL);
    const amx_animation *src = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
    amx_animation *out = (amx_animation *)&out, *const untouched = out;
    amx_error err = {AMX_OK, ""};
    CHECK_RESULT(amx_animation_copy(NULL, NULL, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(err.code == AMX_ERR_INVALID_ARGUMENT && err.message[0]);
    CHECK_RESULT(amx_animation_copy(src, NULL, NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_animation_copy(src, "", NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(out == untouched);
    amx_asset_free(asset);
}

TEST(asset_copy_serialises_byte_for_byte)
{
    amx_asset *base = ff_full_asset(7, NULL), *copy = NULL;
    CHECK_RESULT(amx_asset_add_animations(base, NULL, 0, NULL, &copy, NULL), AMX_OK);
    amx_buffer a = saved(base), b = saved(copy);
    CHECK(ff_same_buffers(&a, &b)); /* animations, templates, skeletons, names, order */
    amx_buffer_free(&a);
    amx_buffer_free(&b);
    amx_asset_free(copy);
    amx_asset_free(base);
}

TEST(asset_gets_the_extra_animations)
{
    amx_asset *base = ff_small_asset(NULL), *other = ff_full_asset(3, NULL), *out = NULL;
    const amx_animation_set *oset = amx_asset_animation_set(other);
    /* "run" and "idle" of the other asset: their channels do not clash with "clip"'s */
    const amx_animation *extra[2] = {amx_animation_set_animation(oset, 1), amx_animation_set_animation(oset, 2)};
    CHECK_RESULT(amx_asset_add_animations(base, extra, 2, NULL, &out, NULL), AMX_OK);
    const amx_animation_set *set = amx_asset_animation_set(out);
    CHECK_EQ_INT(amx_animation_set_animation_count(set), 3);
    CHECK_EQ_INT(amx_animation_set_template_count(set), 1);
    CHECK_EQ_INT(amx_asset_skeleton_count(out), 1);
    CHECK(strcmp(amx_asset_skeleton_name(out, 0), "rig") == 0);
    uint32_t index = 0;
    CHECK_RESULT(amx_animation_set_find_animation(set, "run", &index), AMX_OK);
    ff_check_animation(extra[0], amx_animation_set_animation(set, index), 101);
    CHECK_RESULT(amx_animation_set_find_animation(set, "clip", &index), AMX_OK);
    ff_check_animation(amx_animation_set_animation(amx_asset_animation_set(base), 0),
                       amx_animation_set_animation(set, index), 101);
    amx_asset_free(out);
    amx_asset_free(other); /* the extra animations stayed the other asset's */
    amx_asset_free(base);
}

TEST(asset_add_rejects_bad_inputs)
{
    amx_asset *base = ff_small_asset(NULL), *other = ff_full_asset(5, NULL);
    amx_asset *out = (amx_asset *)&out, *const untouched = out;
    amx_error err = {AMX_OK, ""};
    const amx_animation *same_name[1] = {amx_animation_set_animation(amx_asset_animation_set(base), 0)};
    CHECK_RESULT(amx_asset_add_animations(base, same_name, 1, NULL, &out, &err), AMX_ERR_DUPLICATE_NAME);
    CHECK(strstr(err.message, "clip") != NULL);
    amx_animation *clash = NULL; /* "c.linear" as a float track; the base has it as vec3 */
    amx_track *t = ff_track(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 1, &(uint64_t){1}, NULL);
    const char *name = "c.linear";
    amx_animation_desc d = {"clash", &name, &t, 1, false, 0.0f};
    CHECK_RESULT(amx_animation_create(&d, NULL, &clash, NULL), AMX_OK);
    const amx_animation *mismatch[1] = {clash};
    CHECK_RESULT(amx_asset_add_animations(base, mismatch, 1, NULL, &out, &err), AMX_ERR_TYPE_MISMATCH);
    const amx_animation *null_entry[1] = {NULL};
    CHECK_RESULT(amx_asset_add_animations(base, null_entry, 1, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_asset_add_animations(base, NULL, 1, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_asset_add_animations(NULL, NULL, 0, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_asset_add_animations(base, NULL, 0, NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(out == untouched);
    amx_animation_free(clash); /* still the caller's after the failure */
    amx_asset_free(other);
    amx_asset_free(base);
}

/* Every allocation failing in turn: OUT_OF_MEMORY, nothing leaked, output untouched. */
TEST(asset_add_allocation_failures)
{
    amx_asset *base = ff_full_asset(11, NULL), *other = ff_small_asset(NULL);
    const amx_animation *extra[1] = {amx_animation_set_animation(amx_asset_animation_set(other), 0)};
    long fail_at = 1; /* the fail_at-th allocation fails (0: none) */
    for (;; fail_at++) {
        amx_test_allocator a;
        amx_test_allocator_init(&a, fail_at);
        amx_asset *out = NULL;
        amx_result r = amx_asset_add_animations(base, extra, 1, &a.allocator, &out, NULL);
        if (r == AMX_OK) {
            amx_asset_free(out);
            CHECK_EQ_INT(a.live_blocks, 0);
            break;
        }
        CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        CHECK(out == NULL);
        CHECK_EQ_INT(a.live_blocks, 0);
        if (fail_at > 100000)
            break;
    }
    CHECK(fail_at > 10); /* many allocations were each made to fail once */
    amx_asset_free(other);
    amx_asset_free(base);
}

TEST(animation_copy_renames_tracks)
{
    amx_asset *asset = ff_small_asset(NULL);
    const amx_animation *src = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
    /* the tracks in name order: a.const b.default c.linear d.bezier e.tcb f.bool */
    const char *names[6] = {NULL, NULL, "z.linear", NULL, "a.tcb", NULL};
    amx_animation *out = NULL;
    CHECK_RESULT(amx_animation_copy_renamed(src, "moved", names, NULL, &out, NULL), AMX_OK);
    CHECK(strcmp(amx_animation_name(out), "moved") == 0);
    static const char *const expected[6] = {"a.const", "a.tcb", "b.default", "d.bezier", "f.bool", "z.linear"};
    static const uint32_t from[6] = {0, 4, 1, 3, 5, 2}; /* the source track of each */
    CHECK_EQ_INT(amx_animation_track_count(out), 6);
    for (uint32_t i = 0; i < 6 && amx_animation_track_count(out) == 6; i++) {
        CHECK(strcmp(amx_animation_track_name(out, i), expected[i]) == 0);
        ff_check_track_desc(amx_animation_track(src, from[i]), amx_animation_track(out, i));
        ff_check_track_samples(amx_animation_track(src, from[i]), amx_animation_track(out, i), 101);
    }
    amx_animation_free(out);
    const char *clash[6] = {"b.default", NULL, NULL, NULL, NULL, NULL};
    out = (amx_animation *)&out;
    amx_animation *const untouched = out;
    CHECK_RESULT(amx_animation_copy_renamed(src, NULL, clash, NULL, &out, NULL), AMX_ERR_DUPLICATE_NAME);
    CHECK(out == untouched);
    amx_asset_free(asset);
}

TEST_MAIN(TEST_ENTRY(animation_copy_evaluates_like_the_original), TEST_ENTRY(animation_copy_rejects_bad_arguments),
          TEST_ENTRY(animation_copy_renames_tracks),
          TEST_ENTRY(asset_copy_serialises_byte_for_byte), TEST_ENTRY(asset_gets_the_extra_animations),
          TEST_ENTRY(asset_add_rejects_bad_inputs), TEST_ENTRY(asset_add_allocation_failures))
