/* Animatables: init from default tracks, touch bits and their layout, upward
 * propagation (per-level stop condition), set_parent, > 32 values, and
 * registration with a mixer. */
#include <stdint.h>
#include <string.h>

#include "animix/animatable.h"
#include "animix/animation.h"
#include "animix/animation_set.h"
#include "animix/mixer.h"
#include "animix/result.h"
#include "animix/track.h"
#include "harness.h"

#define MAX_VALUES 100u
#define MAX_CHILD_BITS 40u
#define MAX_WORDS AMX_ANIMATABLE_FLAG_WORDS(MAX_VALUES, MAX_CHILD_BITS)

static const char *const value_names[MAX_VALUES] = {
    "v0",  "v1",  "v2",  "v3",  "v4",  "v5",  "v6",  "v7",  "v8",  "v9",  "v10", "v11", "v12", "v13", "v14",
    "v15", "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", "v24", "v25", "v26", "v27", "v28", "v29",
    "v30", "v31", "v32", "v33", "v34", "v35", "v36", "v37", "v38", "v39", "v40", "v41", "v42", "v43", "v44",
    "v45", "v46", "v47", "v48", "v49", "v50", "v51", "v52", "v53", "v54", "v55", "v56", "v57", "v58", "v59",
    "v60", "v61", "v62", "v63", "v64", "v65", "v66", "v67", "v68", "v69", "v70", "v71", "v72", "v73", "v74",
    "v75", "v76", "v77", "v78", "v79", "v80", "v81", "v82", "v83", "v84", "v85", "v86", "v87", "v88", "v89",
    "v90", "v91", "v92", "v93", "v94", "v95", "v96", "v97", "v98", "v99",
};

/* An animatable with float values defaulting to 0, and its storage. */
typedef struct test_object {
    amx_animatable a;
    amx_value values[MAX_VALUES];
    const amx_track *defaults[MAX_VALUES];
    uint32_t flags[MAX_WORDS];
} test_object;

static amx_animatable_desc object_desc(test_object *o, uint32_t value_count, uint32_t child_bits)
{
    for (uint32_t i = 0; i < value_count; i++) {
        o->values[i] = amx_value_float(123.0f); /* overwritten by init */
        o->defaults[i] = amx_track_default_zero_float();
    }
    amx_animatable_desc d;
    d.values = o->values;
    d.value_names = value_names;
    d.default_tracks = o->defaults;
    d.value_count = value_count;
    d.child_bit_count = child_bits;
    d.flags = o->flags;
    d.flag_words = AMX_ANIMATABLE_FLAG_WORDS(value_count, child_bits);
    return d;
}

static void object_init(test_object *o, uint32_t value_count, uint32_t child_bits)
{
    memset(o->flags, 0xff, sizeof o->flags); /* init must clear them */
    amx_animatable_desc d = object_desc(o, value_count, child_bits);
    CHECK_RESULT(amx_animatable_init(&o->a, &d, NULL), AMX_OK);
}

static int count_set_bits(const uint32_t *flags, uint32_t words)
{
    int n = 0;
    for (uint32_t w = 0; w < words; w++)
        for (uint32_t b = 0; b < 32u; b++)
            n += (int)((flags[w] >> b) & 1u);
    return n;
}

static bool bit_is_set(const uint32_t *flags, uint32_t bit) { return (flags[bit / 32u] >> (bit % 32u)) & 1u; }

/* ---- init ---- */

TEST(init_sets_defaults_and_clears_flags)
{
    amx_value rest = amx_value_float(3.5f);
    amx_track *track = NULL;
    CHECK_RESULT(amx_track_create_default(&rest, NULL, &track), AMX_OK);
    test_object o;
    amx_animatable_desc d = object_desc(&o, 3, 2);
    o.defaults[1] = track;
    memset(o.flags, 0xff, sizeof o.flags);
    CHECK_RESULT(amx_animatable_init(&o.a, &d, NULL), AMX_OK);
    CHECK(o.a.values == o.values && o.a.value_count == 3 && o.a.child_bit_count == 2);
    CHECK(o.a.parent == NULL);
    CHECK(o.values[0].type == AMX_TYPE_FLOAT && o.values[0].as.f == 0.0f);
    CHECK(o.values[1].type == AMX_TYPE_FLOAT && o.values[1].as.f == 3.5f);
    CHECK(o.values[2].as.f == 0.0f);
    CHECK_EQ_INT(o.flags[0], 0);
    CHECK(!amx_animatable_any_touched(&o.a));
    for (uint32_t i = 0; i < 3; i++)
        CHECK(!amx_animatable_is_touched(&o.a, i));
    amx_track_free(track);
}

TEST(init_rejects_bad_desc_and_leaves_object)
{
    test_object o;
    amx_animatable_desc d = object_desc(&o, 3, 1);
    amx_animatable before;
    memset(&before, 0xab, sizeof before);
    amx_error err;
    memset(&err, 0, sizeof err);

    o.a = before;
    CHECK_RESULT(amx_animatable_init(&o.a, NULL, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(memcmp(&o.a, &before, sizeof before) == 0);
    CHECK_RESULT(amx_animatable_init(NULL, &d, NULL), AMX_ERR_INVALID_ARGUMENT);

    amx_animatable_desc bad = d;
    bad.values = NULL;
    CHECK_RESULT(amx_animatable_init(&o.a, &bad, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(err.code, AMX_ERR_INVALID_ARGUMENT);
    CHECK(err.message[0] != '\0');
    bad = d;
    bad.value_names = NULL;
    CHECK_RESULT(amx_animatable_init(&o.a, &bad, NULL), AMX_ERR_INVALID_ARGUMENT);
    bad = d;
    bad.default_tracks = NULL;
    CHECK_RESULT(amx_animatable_init(&o.a, &bad, NULL), AMX_ERR_INVALID_ARGUMENT);
    bad = d;
    bad.flags = NULL;
    CHECK_RESULT(amx_animatable_init(&o.a, &bad, NULL), AMX_ERR_INVALID_ARGUMENT);
    /* 1 + 31 values + 1 child bit = 33 bits need 2 words. */
    bad = object_desc(&o, 31, 1);
    bad.flag_words = 1;
    CHECK_RESULT(amx_animatable_init(&o.a, &bad, NULL), AMX_ERR_INVALID_ARGUMENT);
    bad.flag_words = 2;
    bad.child_bit_count = UINT32_MAX;
    CHECK_RESULT(amx_animatable_init(&o.a, &bad, NULL), AMX_ERR_INVALID_ARGUMENT);
    bad = d;
    o.defaults[2] = NULL;
    CHECK_RESULT(amx_animatable_init(&o.a, &bad, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(memcmp(&o.a, &before, sizeof before) == 0);

    /* A vec3 default track for a float value. */
    d = object_desc(&o, 3, 1);
    o.defaults[2] = amx_track_default_zero_vec3();
    o.values[0] = amx_value_float(7.0f);
    memset(&err, 0, sizeof err);
    CHECK_RESULT(amx_animatable_init(&o.a, &d, &err), AMX_ERR_TYPE_MISMATCH);
    CHECK_RESULT(err.code, AMX_ERR_TYPE_MISMATCH);
    CHECK(strstr(err.message, "v2") != NULL);
    CHECK(memcmp(&o.a, &before, sizeof before) == 0);
    CHECK(o.values[0].as.f == 7.0f); /* values untouched too */
}

TEST(init_without_values)
{
    amx_animatable a;
    uint32_t flags[1] = {0xffffffffu};
    amx_animatable_desc d;
    memset(&d, 0, sizeof d);
    d.child_bit_count = 4;
    d.flags = flags;
    d.flag_words = 1;
    CHECK_RESULT(amx_animatable_init(&a, &d, NULL), AMX_OK);
    CHECK_EQ_INT(flags[0], 0);
    amx_animatable_touch_child(&a, 3);
    CHECK(amx_animatable_is_child_touched(&a, 3));
    CHECK_EQ_INT(flags[0], (1u << 0) | (1u << 4)); /* owner + child bit 1 + 0 + 3 */
}

/* ---- touch bits ---- */

TEST(touch_sets_value_and_owner_bits)
{
    test_object o;
    object_init(&o, 3, 2);
    amx_animatable_touch(&o.a, 1);
    CHECK(amx_animatable_is_touched(&o.a, 1));
    CHECK(!amx_animatable_is_touched(&o.a, 0));
    CHECK(!amx_animatable_is_touched(&o.a, 2));
    CHECK(amx_animatable_any_touched(&o.a));
    /* Layout: bit 0 owner, bits 1..3 values, bits 4..5 child bits. */
    CHECK_EQ_INT(o.flags[0], (1u << 0) | (1u << 2));
    amx_animatable_touch_child(&o.a, 1);
    CHECK(amx_animatable_is_child_touched(&o.a, 1));
    CHECK(!amx_animatable_is_child_touched(&o.a, 0));
    CHECK_EQ_INT(o.flags[0], (1u << 0) | (1u << 2) | (1u << 5));
    /* Out-of-range indices: ignored, and never reported touched. */
    amx_animatable_touch(&o.a, 3);
    amx_animatable_touch_child(&o.a, 2);
    CHECK_EQ_INT(o.flags[0], (1u << 0) | (1u << 2) | (1u << 5));
    CHECK(!amx_animatable_is_touched(&o.a, 3));
    CHECK(!amx_animatable_is_child_touched(&o.a, 2));
    CHECK(!amx_animatable_is_touched(&o.a, UINT32_MAX));
}

TEST(touch_child_alone_sets_owner)
{
    test_object o;
    object_init(&o, 2, 3);
    amx_animatable_touch_child(&o.a, 2);
    CHECK(amx_animatable_any_touched(&o.a));
    CHECK(!amx_animatable_is_touched(&o.a, 0) && !amx_animatable_is_touched(&o.a, 1));
    CHECK_EQ_INT(o.flags[0], (1u << 0) | (1u << 5)); /* 1 + 2 values + child 2 */
}

TEST(clear_flags_clears_only_that_object)
{
    test_object parent, child;
    object_init(&parent, 1, 1);
    object_init(&child, 2, 0);
    CHECK_RESULT(amx_animatable_set_parent(&child.a, &parent.a, 0), AMX_OK);
    amx_animatable_touch(&child.a, 0);
    amx_animatable_touch(&parent.a, 0);
    amx_animatable_clear_flags(&parent.a);
    CHECK(!amx_animatable_any_touched(&parent.a));
    CHECK(!amx_animatable_is_touched(&parent.a, 0));
    CHECK(!amx_animatable_is_child_touched(&parent.a, 0));
    CHECK(amx_animatable_is_touched(&child.a, 0));
    CHECK(amx_animatable_any_touched(&child.a));
    amx_animatable_clear_flags(&child.a);
    CHECK_EQ_INT(child.flags[0], 0);
    CHECK_EQ_INT(parent.flags[0], 0);
}

/* ---- propagation ---- */

TEST(touch_propagates_across_levels)
{
    /* root <-(bit 1)- mid <-(bit 0)- leaf, and great <-(bit 2)- root: 4 levels. */
    test_object great, root, mid, leaf;
    object_init(&great, 1, 3);
    object_init(&root, 1, 2);
    object_init(&mid, 1, 1);
    object_init(&leaf, 2, 0);
    CHECK_RESULT(amx_animatable_set_parent(&root.a, &great.a, 2), AMX_OK);
    CHECK_RESULT(amx_animatable_set_parent(&mid.a, &root.a, 1), AMX_OK);
    CHECK_RESULT(amx_animatable_set_parent(&leaf.a, &mid.a, 0), AMX_OK);
    CHECK(!amx_animatable_any_touched(&great.a));

    amx_animatable_touch(&leaf.a, 1);
    CHECK(amx_animatable_is_touched(&leaf.a, 1) && amx_animatable_any_touched(&leaf.a));
    CHECK(amx_animatable_is_child_touched(&mid.a, 0) && amx_animatable_any_touched(&mid.a));
    CHECK(amx_animatable_is_child_touched(&root.a, 1) && amx_animatable_any_touched(&root.a));
    CHECK(!amx_animatable_is_child_touched(&root.a, 0));
    CHECK(amx_animatable_is_child_touched(&great.a, 2) && amx_animatable_any_touched(&great.a));
    CHECK(!amx_animatable_is_child_touched(&great.a, 0) && !amx_animatable_is_child_touched(&great.a, 1));
    /* Value bits of the ancestors are not set. */
    CHECK(!amx_animatable_is_touched(&mid.a, 0));
    CHECK(!amx_animatable_is_touched(&root.a, 0));
    CHECK(!amx_animatable_is_touched(&great.a, 0));
    CHECK_EQ_INT(great.flags[0], (1u << 0) | (1u << 4)); /* owner + 1 + 1 value + bit 2 */
}

TEST(propagation_stop_tests_each_levels_own_bit)
{
    /* leaf is attached at mid's bit 0, mid at root's bit 1. root's bit 0 is set
     * beforehand: the original tested the starting object's bit (0) at every
     * level and would stop at root; the fix tests root's bit for mid (1). */
    test_object root, mid, leaf;
    object_init(&root, 1, 2);
    object_init(&mid, 1, 1);
    object_init(&leaf, 1, 0);
    CHECK_RESULT(amx_animatable_set_parent(&mid.a, &root.a, 1), AMX_OK);
    CHECK_RESULT(amx_animatable_set_parent(&leaf.a, &mid.a, 0), AMX_OK);
    amx_animatable_touch_child(&root.a, 0);
    CHECK(amx_animatable_is_child_touched(&root.a, 0));
    CHECK(!amx_animatable_is_child_touched(&root.a, 1));
    amx_animatable_touch(&leaf.a, 0);
    CHECK(amx_animatable_is_child_touched(&mid.a, 0));
    CHECK(amx_animatable_is_child_touched(&root.a, 1));
}

TEST(propagation_stops_at_first_flagged_ancestor)
{
    test_object root, mid, leaf;
    object_init(&root, 1, 1);
    object_init(&mid, 1, 1);
    object_init(&leaf, 1, 0);
    CHECK_RESULT(amx_animatable_set_parent(&mid.a, &root.a, 0), AMX_OK);
    CHECK_RESULT(amx_animatable_set_parent(&leaf.a, &mid.a, 0), AMX_OK);
    amx_animatable_touch(&leaf.a, 0);
    CHECK(amx_animatable_any_touched(&root.a));
    /* root consumed its flags, mid did not: mid's bit is already set, so the
     * walk stops there and root stays clear (mid's ancestors are assumed flagged). */
    amx_animatable_clear_flags(&root.a);
    amx_animatable_touch(&leaf.a, 0);
    CHECK(amx_animatable_is_child_touched(&mid.a, 0));
    CHECK(!amx_animatable_any_touched(&root.a));
    /* Once mid is cleared too, the next touch reaches root again. */
    amx_animatable_clear_flags(&mid.a);
    amx_animatable_touch(&leaf.a, 0);
    CHECK(amx_animatable_is_child_touched(&root.a, 0));
    CHECK(amx_animatable_any_touched(&root.a));
}

TEST(propagation_from_touch_child)
{
    test_object root, mid;
    object_init(&root, 0, 1);
    object_init(&mid, 0, 2);
    CHECK_RESULT(amx_animatable_set_parent(&mid.a, &root.a, 0), AMX_OK);
    amx_animatable_touch_child(&mid.a, 1);
    CHECK(amx_animatable_is_child_touched(&root.a, 0));
    CHECK(amx_animatable_any_touched(&root.a));
}

/* ---- set_parent ---- */

TEST(set_parent_propagates_touched_child)
{
    test_object grand, parent, child;
    object_init(&grand, 0, 1);
    object_init(&parent, 1, 2);
    object_init(&child, 1, 0);
    CHECK_RESULT(amx_animatable_set_parent(&parent.a, &grand.a, 0), AMX_OK);
    /* An untouched child changes nothing. */
    CHECK_RESULT(amx_animatable_set_parent(&child.a, &parent.a, 1), AMX_OK);
    CHECK(!amx_animatable_any_touched(&parent.a));
    CHECK(child.a.parent == &parent.a && child.a.parent_child_bit == 1);
    /* Detach, touch, re-attach: the flags follow at once, up to the grandparent. */
    CHECK_RESULT(amx_animatable_set_parent(&child.a, NULL, 0), AMX_OK);
    CHECK(child.a.parent == NULL);
    amx_animatable_touch(&child.a, 0);
    CHECK(!amx_animatable_any_touched(&parent.a));
    CHECK_RESULT(amx_animatable_set_parent(&child.a, &parent.a, 1), AMX_OK);
    CHECK(amx_animatable_is_child_touched(&parent.a, 1));
    CHECK(!amx_animatable_is_child_touched(&parent.a, 0));
    CHECK(amx_animatable_any_touched(&parent.a));
    CHECK(amx_animatable_is_child_touched(&grand.a, 0));
    CHECK(amx_animatable_any_touched(&grand.a));
}

TEST(set_parent_rejects_cycles_and_bad_bits)
{
    test_object a, b, c;
    object_init(&a, 1, 2);
    object_init(&b, 1, 2);
    object_init(&c, 1, 2);
    CHECK_RESULT(amx_animatable_set_parent(&b.a, &a.a, 0), AMX_OK);
    CHECK_RESULT(amx_animatable_set_parent(&c.a, &b.a, 1), AMX_OK);
    CHECK_RESULT(amx_animatable_set_parent(&a.a, &a.a, 0), AMX_ERR_CYCLE);
    CHECK_RESULT(amx_animatable_set_parent(&a.a, &b.a, 0), AMX_ERR_CYCLE);
    CHECK_RESULT(amx_animatable_set_parent(&a.a, &c.a, 0), AMX_ERR_CYCLE);
    CHECK(a.a.parent == NULL);
    CHECK_RESULT(amx_animatable_set_parent(&c.a, &a.a, 2), AMX_ERR_INDEX_RANGE);
    CHECK(c.a.parent == &b.a && c.a.parent_child_bit == 1);
    CHECK_RESULT(amx_animatable_set_parent(NULL, &a.a, 0), AMX_ERR_INVALID_ARGUMENT);
    /* Re-parenting within the tree without a cycle is fine. */
    CHECK_RESULT(amx_animatable_set_parent(&c.a, &a.a, 1), AMX_OK);
    CHECK(c.a.parent == &a.a);
    CHECK_RESULT(amx_animatable_set_parent(&b.a, &c.a, 0), AMX_OK);
    CHECK_RESULT(amx_animatable_set_parent(&c.a, &b.a, 0), AMX_ERR_CYCLE);
}

/* ---- no 32-value limit ---- */

TEST(hundred_values_and_forty_child_bits)
{
    static test_object big;
    object_init(&big, MAX_VALUES, MAX_CHILD_BITS);
    CHECK_EQ_INT(AMX_ANIMATABLE_FLAG_WORDS(100, 40), 5); /* 141 bits */
    for (uint32_t i = 0; i < MAX_VALUES; i++) {
        amx_animatable_clear_flags(&big.a);
        amx_animatable_touch(&big.a, i);
        CHECK(amx_animatable_is_touched(&big.a, i));
        CHECK(bit_is_set(big.flags, 1u + i));
        CHECK(amx_animatable_any_touched(&big.a));
        CHECK_EQ_INT(count_set_bits(big.flags, MAX_WORDS), 2);
    }
    amx_animatable_clear_flags(&big.a);
    CHECK_EQ_INT(count_set_bits(big.flags, MAX_WORDS), 0);
    amx_animatable_touch(&big.a, 99);  /* bit 100: word 3, bit 4 */
    amx_animatable_touch_child(&big.a, 39); /* bit 140: word 4, bit 12 */
    CHECK_EQ_INT(big.flags[0], 1);
    CHECK_EQ_INT(big.flags[3], 1u << 4);
    CHECK_EQ_INT(big.flags[4], 1u << 12);
    CHECK(amx_animatable_is_child_touched(&big.a, 39));
    CHECK(!amx_animatable_is_child_touched(&big.a, 38));
    CHECK(!amx_animatable_is_touched(&big.a, 98));

    /* A child attached at child bit 35 of the big object. */
    test_object small;
    object_init(&small, 1, 0);
    amx_animatable_clear_flags(&big.a);
    CHECK_RESULT(amx_animatable_set_parent(&small.a, &big.a, 35), AMX_OK);
    amx_animatable_touch(&small.a, 0);
    CHECK(amx_animatable_is_child_touched(&big.a, 35));
    CHECK(bit_is_set(big.flags, 1u + 100u + 35u));
    CHECK_EQ_INT(count_set_bits(big.flags, MAX_WORDS), 2);
}

/* ---- registration ---- */

/* An animation set whose one animation animates "obj.v0" and "obj.v2" (floats). */
static amx_animation_set *make_set(void)
{
    amx_value one = amx_value_float(1.0f);
    amx_track *tracks[2] = {NULL, NULL};
    CHECK_RESULT(amx_track_create_default(&one, NULL, &tracks[0]), AMX_OK);
    CHECK_RESULT(amx_track_create_default(&one, NULL, &tracks[1]), AMX_OK);
    const char *const names[2] = {"obj.v0", "obj.v2"};
    amx_animation_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.name = "anim";
    ad.track_names = names;
    ad.tracks = tracks;
    ad.track_count = 2;
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    amx_animation_set_desc sd;
    memset(&sd, 0, sizeof sd);
    amx_animation *const anims[1] = {anim};
    sd.animations = anims;
    sd.animation_count = 1;
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    return set;
}

TEST(register_adds_animated_values_only)
{
    amx_animation_set *set = make_set();
    amx_mixer *mixer = NULL;
    CHECK_RESULT(amx_mixer_create(NULL, NULL, &mixer), AMX_OK);
    CHECK_RESULT(amx_mixer_set_animation_set(mixer, set), AMX_OK);
    test_object o;
    object_init(&o, 3, 0);
    int32_t ids[3] = {7, 7, 7};
    CHECK_RESULT(amx_animatable_register(&o.a, mixer, "obj.", false, ids), AMX_OK);
    uint32_t v0 = 99, v2 = 99;
    CHECK_RESULT(amx_animation_set_find_channel(set, "obj.v0", &v0), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_channel(set, "obj.v2", &v2), AMX_OK);
    CHECK_EQ_INT(ids[0], v0);
    CHECK_EQ_INT(ids[1], -1); /* "obj.v1" is not animated */
    CHECK_EQ_INT(ids[2], v2);
    CHECK(amx_mixer_has_channel(mixer, v0) && amx_mixer_has_channel(mixer, v2));
    /* Adding a channel applies the default value and touches it. */
    CHECK(amx_animatable_is_touched(&o.a, 0));
    CHECK(!amx_animatable_is_touched(&o.a, 1));
    CHECK(amx_animatable_is_touched(&o.a, 2));
    /* Wrong prefix: nothing matches, still AMX_OK. */
    test_object other;
    object_init(&other, 3, 0);
    CHECK_RESULT(amx_animatable_register(&other.a, mixer, "nobody.", true, ids), AMX_OK);
    CHECK(ids[0] == -1 && ids[1] == -1 && ids[2] == -1);
    CHECK_RESULT(amx_animatable_register(&other.a, mixer, NULL, true, NULL), AMX_OK);
    CHECK_RESULT(amx_animatable_register(NULL, mixer, "obj.", false, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_animatable_register(&o.a, NULL, "obj.", false, NULL), AMX_ERR_INVALID_ARGUMENT);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

TEST(register_reports_mixer_errors)
{
    amx_mixer *mixer = NULL;
    CHECK_RESULT(amx_mixer_create(NULL, NULL, &mixer), AMX_OK);
    test_object o;
    object_init(&o, 2, 0);
    int32_t ids[2] = {5, 5};
    CHECK_RESULT(amx_animatable_register(&o.a, mixer, "obj.", false, ids), AMX_ERR_NO_ANIMATION_SET);
    CHECK(ids[0] == -1 && ids[1] == -1);
    /* A type mismatch: the set animates "obj.v0" as float, the value is a vec3. */
    amx_animation_set *set = make_set();
    CHECK_RESULT(amx_mixer_set_animation_set(mixer, set), AMX_OK);
    test_object wrong;
    amx_animatable_desc d = object_desc(&wrong, 1, 0);
    wrong.values[0] = amx_value_vec3(amx_vec3_make(0.0f, 0.0f, 0.0f));
    wrong.defaults[0] = amx_track_default_zero_vec3();
    CHECK_RESULT(amx_animatable_init(&wrong.a, &d, NULL), AMX_OK);
    CHECK_RESULT(amx_animatable_register(&wrong.a, mixer, "obj.", false, ids), AMX_ERR_TYPE_MISMATCH);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

TEST_MAIN(TEST_ENTRY(init_sets_defaults_and_clears_flags), TEST_ENTRY(init_rejects_bad_desc_and_leaves_object),
          TEST_ENTRY(init_without_values), TEST_ENTRY(touch_sets_value_and_owner_bits),
          TEST_ENTRY(touch_child_alone_sets_owner), TEST_ENTRY(clear_flags_clears_only_that_object),
          TEST_ENTRY(touch_propagates_across_levels), TEST_ENTRY(propagation_stop_tests_each_levels_own_bit),
          TEST_ENTRY(propagation_stops_at_first_flagged_ancestor), TEST_ENTRY(propagation_from_touch_child),
          TEST_ENTRY(set_parent_propagates_touched_child), TEST_ENTRY(set_parent_rejects_cycles_and_bad_bits),
          TEST_ENTRY(hundred_values_and_forty_child_bits), TEST_ENTRY(register_adds_animated_values_only),
          TEST_ENTRY(register_reports_mixer_errors))
