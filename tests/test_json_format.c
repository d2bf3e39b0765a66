/* The JSON format: exact floats, lossless conversion with the binary format in
 * both directions, the example file, allocation failures, and errors that
 * name the JSON path of what is wrong. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "animix/amx_format.h"
#include "animix/json_format.h"
#include "format_fixtures.h"
#include "harness.h"
#include "io/json/json_internal.h"

/* ---- helpers ---- */

static amx_buffer save_json(const amx_asset *asset)
{
    amx_buffer b;
    amx_error e;
    memset(&b, 0, sizeof b);
    ff_must(amx_asset_save_json(asset, NULL, &b, &e), &e, "save json");
    return b;
}

static amx_buffer save_binary(const amx_asset *asset)
{
    amx_buffer b;
    amx_error e;
    memset(&b, 0, sizeof b);
    ff_must(amx_asset_save_binary(asset, NULL, &b, &e), &e, "save binary");
    return b;
}

/* Loads text with a counting allocator and frees the asset; checks that
 * nothing stays allocated. */
static amx_result load_text(const char *text, amx_error *e)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    memset(e, 0, sizeof *e);
    amx_result r = amx_asset_load_json(text, strlen(text), &ta.allocator, &asset, e);
    if (r == AMX_OK)
        amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
    return r;
}

/* A document with one animation "a" whose tracks object is `tracks`. */
static amx_result load_tracks(const char *tracks, amx_error *e)
{
    char text[2048];
    snprintf(text, sizeof text, "{\"format\": \"animix\", \"version\": 1, \"animations\": [{\"name\": \"a\", "
                                "\"tracks\": {%s}}]}",
             tracks);
    return load_text(text, e);
}

/* r is code, and a failure's message contains fragment. */
static void expect_failure(amx_result r, const amx_error *e, amx_result code, const char *fragment, int line)
{
    amx_test_checks++;
    if (r != code)
        amx_test_fail(__FILE__, line, "got %s, expected %s (%s)", amx_result_name(r), amx_result_name(code),
                      e->message);
    amx_test_checks++;
    if (r != AMX_OK && !strstr(e->message, fragment))
        amx_test_fail(__FILE__, line, "message '%s' lacks '%s'", e->message, fragment);
}

#define EXPECT_TRACKS(tracks, code, fragment)                                                                \
    do {                                                                                                     \
        amx_error e_;                                                                                        \
        amx_result r_ = load_tracks(tracks, &e_);                                                            \
        expect_failure(r_, &e_, code, fragment, __LINE__);                                                   \
    } while (0)

#define EXPECT_TEXT(text, code, fragment)                                                                    \
    do {                                                                                                     \
        amx_error e_;                                                                                        \
        amx_result r_ = load_text(text, &e_);                                                                \
        expect_failure(r_, &e_, code, fragment, __LINE__);                                                   \
    } while (0)

static bool same_bits(float a, float b) { return memcmp(&a, &b, sizeof a) == 0; }

/* ---- numbers ---- */

TEST(floats_are_shortest_and_exact)
{
    char buf[AMX__JSON_NUMBER_SIZE];
    static const struct {
        float f;
        const char *text;
    } cases[] = {{0.0f, "0"},           {-0.0f, "-0"},        {1.0f, "1"},     {0.1f, "0.1"},
                 {-2.5f, "-2.5"},       {1e-45f, "1e-45"},    {1e10f, "1e+10"}, {FLT_MAX, "3.4028235e+38"},
                 {0.3333333433f, "0.33333334"}, {16777216.0f, "16777216"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        amx__json_format_float(cases[i].f, buf);
        CHECK_MSG(strcmp(buf, cases[i].text) == 0, "%.9g printed as %s, expected %s", (double)cases[i].f, buf,
                  cases[i].text);
    }
    uint64_t rng = amx_test_seed();
    int wrong = 0;
    for (int i = 0; i < 200000; i++) {
        uint32_t bits = amx_test_rand_u32(&rng);
        float f, back;
        memcpy(&f, &bits, sizeof f);
        if (!isfinite(f))
            continue;
        amx__json_format_float(f, buf);
        wrong += !same_bits(strtof(buf, NULL), f);
        wrong += !amx__json_float_of(strtod(buf, NULL), &back) || !same_bits(back, f);
    }
    CHECK_EQ_INT(wrong, 0);
    float out = 0.0f;
    CHECK(!amx__json_float_of(1e39, &out) && !amx__json_float_of((double)NAN, &out));
    CHECK(amx__json_float_of(3.4028235e38, &out) && out == FLT_MAX); /* rounds to FLT_MAX */
}

/* ---- conversions ---- */

TEST(binary_json_binary_is_byte_identical)
{
    amx_asset *original = ff_full_asset(amx_test_seed(), NULL);
    amx_buffer bin = save_binary(original);
    amx_asset *from_bin = NULL;
    CHECK_RESULT(amx_asset_load_binary(bin.data, bin.size, NULL, &from_bin, NULL), AMX_OK);
    amx_buffer json = save_json(from_bin);
    CHECK_EQ_INT(strlen((const char *)json.data), json.size); /* NUL-terminated text */
    amx_asset *from_json = NULL;
    amx_error e;
    CHECK_RESULT(amx_asset_load_json(json.data, json.size, NULL, &from_json, &e), AMX_OK);
    if (from_json) {
        ff_check_assets(original, from_json, 200);
        amx_buffer bin2 = save_binary(from_json);
        CHECK(ff_same_buffers(&bin, &bin2));
        amx_buffer json2 = save_json(from_json);
        CHECK(ff_same_buffers(&json, &json2));
        amx_buffer_free(&json2);
        amx_buffer_free(&bin2);
        amx_asset_free(from_json);
    }
    amx_buffer_free(&json);
    amx_buffer_free(&bin);
    amx_asset_free(from_bin);
    amx_asset_free(original);
}

TEST(json_binary_json_is_text_identical)
{
    amx_asset *original = ff_full_asset(99, NULL);
    amx_buffer json = save_json(original);
    amx_asset *a = NULL, *b = NULL;
    CHECK_RESULT(amx_asset_load_json(json.data, json.size, NULL, &a, NULL), AMX_OK);
    if (a) {
        amx_buffer bin = save_binary(a);
        CHECK_RESULT(amx_asset_load_binary(bin.data, bin.size, NULL, &b, NULL), AMX_OK);
        if (b) {
            amx_buffer json2 = save_json(b);
            CHECK(ff_same_buffers(&json, &json2));
            amx_buffer_free(&json2);
            amx_asset_free(b);
        }
        amx_buffer_free(&bin);
        amx_asset_free(a);
    }
    amx_buffer_free(&json);
    amx_asset_free(original);
}

/* ---- the example ---- */

TEST(example_walk_loads)
{
    amx_buffer file;
    amx_error e;
    CHECK_RESULT(amx_read_file(AMX_SOURCE_DIR "/examples/walk.json", 0, NULL, &file, &e), AMX_OK);
    if (!file.data)
        return;
    CHECK_EQ_INT(amx_format_detect(file.data, file.size, "walk.json"), AMX_FORMAT_JSON);
    amx_asset *asset = NULL;
    CHECK_RESULT(amx_asset_load_json(file.data, file.size, NULL, &asset, &e), AMX_OK);
    amx_buffer_free(&file);
    if (!asset)
        return;
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t anim, channel, bone;
    CHECK_RESULT(amx_animation_set_find_animation(set, "walk", &anim), AMX_OK);
    CHECK_EQ_INT(amx_animation_track_count(amx_animation_set_animation(set, anim)), 6);
    CHECK_RESULT(amx_animation_set_find_channel(set, "Hips.pos", &channel), AMX_OK);
    amx_value v;
    CHECK_RESULT(amx_track_eval(amx_animation_set_track(set, anim, channel), 0.125f, NULL, &v), AMX_OK);
    CHECK_NEAR(v.as.v3.y, 0.975, 1e-6);
    const amx_track *kinds[4];
    const char *names[4] = {"Hips.sway", "Spine.rotquat", "LeftUpLeg.rotquat", "footstep"};
    for (int i = 0; i < 4; i++) {
        CHECK_RESULT(amx_animation_set_find_channel(set, names[i], &channel), AMX_OK);
        kinds[i] = amx_animation_set_track(set, anim, channel);
    }
    CHECK_EQ_INT(amx_track_get_kind(kinds[0]), AMX_TRACK_KIND_BEZIER);
    CHECK_EQ_INT(amx_track_get_kind(kinds[1]), AMX_TRACK_KIND_TCB);
    CHECK_RESULT(amx_track_eval(kinds[3], 0.7f, NULL, &v), AMX_OK);
    CHECK(strcmp(v.as.s, "right") == 0);
    CHECK_EQ_INT(amx_animation_set_template_count(set), 1);
    const amx_skeleton *s = amx_asset_skeleton(asset, 0);
    CHECK(strcmp(amx_asset_skeleton_name(asset, 0), "biped") == 0);
    CHECK_EQ_INT(amx_skeleton_bone_count(s), 5);
    CHECK_RESULT(amx_skeleton_find_bone(s, "Head", &bone), AMX_OK);
    CHECK(strcmp(amx_skeleton_bone_name(s, (uint32_t)amx_skeleton_bone_parent(s, bone)), "Spine") == 0);
    /* and through the binary format */
    amx_buffer bin = save_binary(asset), json = save_json(asset);
    amx_asset *again = NULL;
    CHECK_RESULT(amx_asset_load_binary(bin.data, bin.size, NULL, &again, NULL), AMX_OK);
    if (again) {
        amx_buffer json2 = save_json(again);
        CHECK(ff_same_buffers(&json, &json2));
        amx_buffer_free(&json2);
        amx_asset_free(again);
    }
    amx_buffer_free(&json);
    amx_buffer_free(&bin);
    amx_asset_free(asset);
}

/* ---- allocation failures ---- */

TEST(save_and_load_survive_allocation_failures)
{
    amx_asset *asset = ff_small_asset(NULL);
    amx_buffer json = save_json(asset);
    int saves = 0, loads = 0;
    long n;
    for (n = 1; n < 100 && saves == 0; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_buffer out;
        memset(&out, 0, sizeof out);
        amx_result r = amx_asset_save_json(asset, &ta.allocator, &out, NULL);
        CHECK(r == AMX_OK || r == AMX_ERR_OUT_OF_MEMORY);
        if (r == AMX_OK) {
            saves++;
            CHECK(ff_same_buffers(&out, &json));
            amx_buffer_free(&out);
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    CHECK_EQ_INT(saves, 1);
    for (n = 1; n < 1000 && loads == 0; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_asset *loaded = NULL;
        amx_result r = amx_asset_load_json(json.data, json.size, &ta.allocator, &loaded, NULL);
        CHECK(r == AMX_OK || r == AMX_ERR_OUT_OF_MEMORY);
        if (r == AMX_OK) {
            loads++;
            ff_check_assets(asset, loaded, 20);
            amx_asset_free(loaded);
        } else {
            CHECK(loaded == NULL);
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    CHECK_EQ_INT(loads, 1);
    printf("  load succeeded once %ld allocations could be made\n", n - 2);
    amx_buffer_free(&json);
    amx_asset_free(asset);
}

/* ---- errors ---- */

TEST(syntax_errors_are_parse_errors)
{
    EXPECT_TEXT("", AMX_ERR_PARSE, "line 1");
    EXPECT_TEXT("{\"format\": \"animix\",\n \"version\": 1,,}", AMX_ERR_PARSE, "line 2");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1} trailing", AMX_ERR_PARSE, "syntax error");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": NaN}", AMX_ERR_PARSE, "syntax error");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1}  \n", AMX_OK, "");
}

TEST(document_header_is_checked)
{
    EXPECT_TEXT("[]", AMX_ERR_BAD_MAGIC, "not an animix document");
    EXPECT_TEXT("{\"asset\": {\"version\": \"2.0\"}}", AMX_ERR_BAD_MAGIC, "format");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 2}", AMX_ERR_BAD_VERSION, "version 2");
    EXPECT_TEXT("{\"format\": \"animix\"}", AMX_ERR_INVALID_DATA, "missing field 'version'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1.5}", AMX_ERR_INVALID_DATA, "version: 1.5 is not an integer");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"animation\": []}", AMX_ERR_INVALID_DATA,
                "unknown field 'animation'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"animations\": {}}", AMX_ERR_INVALID_DATA,
                "animations: expected an array, found an object");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"animations\": [{\"tracks\": {}}]}", AMX_ERR_INVALID_DATA,
                "animations[0]: missing field 'name'");
}

TEST(wrong_types_name_their_path)
{
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": [{\"t\": 0, \"v\": 1}, "
                  "{\"t\": \"0.5\", \"v\": 2}]}",
                  AMX_ERR_INVALID_DATA, "animations[0].tracks['x'].keys[1].t: expected a number, found a string");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": [{\"t\": \"NaN\", \"v\": 1}]}",
                  AMX_ERR_INVALID_DATA, "keys[0].t: expected a number");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": [{\"t\": 0, \"v\": \"Infinity\"}]}",
                  AMX_ERR_INVALID_DATA, "keys[0].v: expected a number");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": [{\"t\": 0, \"v\": 1e39}]}",
                  AMX_ERR_INVALID_DATA, "keys[0].v: 1e+39 is outside the float range");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"vec3\", \"keys\": [{\"t\": 0, \"v\": [1, 2]}]}",
                  AMX_ERR_INVALID_DATA, "keys[0].v: expected an array of 3 numbers, found 2");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"vec3\", \"keys\": [{\"t\": 0, \"v\": [1, true, 3]}]}",
                  AMX_ERR_INVALID_DATA, "keys[0].v[1]: expected a number, found a boolean");
    EXPECT_TRACKS("\"x\": {\"kind\": \"constant\", \"type\": \"int\", \"keys\": [{\"t\": 0, \"v\": 1.5}]}",
                  AMX_ERR_INVALID_DATA, "keys[0].v: 1.5 is not an integer");
    EXPECT_TRACKS("\"x\": {\"kind\": \"constant\", \"type\": \"rgba\", \"keys\": [{\"t\": 0, \"v\": [1, 2, 3, 256]}]}",
                  AMX_ERR_INVALID_DATA, "keys[0].v[3]: 256 is not an integer in [0, 255]");
    EXPECT_TRACKS("\"x\": {\"kind\": \"constant\", \"type\": \"bool\", \"keys\": [{\"t\": 0, \"v\": 1}]}",
                  AMX_ERR_INVALID_DATA, "keys[0].v: expected true or false, found a number");
    EXPECT_TRACKS("\"x\": {\"kind\": \"default\", \"type\": \"string\", \"value\": null}", AMX_ERR_INVALID_DATA,
                  "tracks['x'].value: expected a string, found null");
    EXPECT_TRACKS("\"x\": [1, 2]", AMX_ERR_INVALID_DATA, "tracks['x']: expected an object, found an array");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"loop\": 1, \"keys\": []}",
                  AMX_ERR_INVALID_DATA, "tracks['x'].loop: expected true or false");
}

TEST(missing_and_unknown_fields)
{
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": [{\"t\": 0}]}", AMX_ERR_INVALID_DATA,
                  "tracks['x'].keys[0]: missing field 'v'");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\"}", AMX_ERR_INVALID_DATA,
                  "tracks['x']: missing field 'keys'");
    EXPECT_TRACKS("\"x\": {\"type\": \"float\", \"keys\": []}", AMX_ERR_INVALID_DATA, "missing field 'kind'");
    EXPECT_TRACKS("\"x\": {\"kind\": \"cubic\", \"type\": \"float\", \"keys\": []}", AMX_ERR_INVALID_DATA,
                  "tracks['x']: unknown kind 'cubic'");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"double\", \"keys\": []}", AMX_ERR_INVALID_DATA,
                  "unknown type 'double'");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"lopp\": true, \"keys\": []}",
                  AMX_ERR_INVALID_DATA, "tracks['x']: unknown field 'lopp'");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": [{\"t\": 0, \"v\": 1, \"in\": 0}]}",
                  AMX_ERR_INVALID_DATA, "keys[0]: unknown field 'in'");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": [{\"t\": 0, \"t\": 1, \"v\": 1}]}",
                  AMX_ERR_INVALID_DATA, "keys[0]: field 't' given twice");
    EXPECT_TRACKS("\"x\": {\"kind\": \"bezier\", \"type\": \"float\", \"keys\": [{\"t\": 0, \"v\": 1, \"in\": 0, "
                  "\"out\": 0}, {\"t\": 1, \"v\": 1}]}",
                  AMX_ERR_INVALID_DATA, "keys[1]: missing field 'in'");
    EXPECT_TRACKS("\"x\": {\"kind\": \"default\", \"type\": \"float\", \"value\": 1, \"keys\": []}",
                  AMX_ERR_INVALID_DATA, "unknown field 'keys'");
}

TEST(validation_errors_carry_the_path)
{
    EXPECT_TRACKS("\"Hips.pos\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": [{\"t\": 0, \"v\": 1}, "
                  "{\"t\": 0, \"v\": 2}]}",
                  AMX_ERR_KEYS_NOT_INCREASING, "animations[0].tracks['Hips.pos']: key times not strictly increasing "
                                               "at key 1");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"keys\": []}", AMX_ERR_NO_KEYS,
                  "tracks['x']");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"bool\", \"keys\": [{\"t\": 0, \"v\": true}]}",
                  AMX_ERR_UNSUPPORTED, "tracks['x']");
    EXPECT_TRACKS("\"x\": {\"kind\": \"tcb\", \"type\": \"float\", \"keys\": [{\"t\": 0, \"v\": 1, "
                  "\"ease_to\": 2}]}",
                  AMX_ERR_VALUE_RANGE, "TCB ease outside [0, 1] at key 0");
    EXPECT_TRACKS("\"x\": {\"kind\": \"linear\", \"type\": \"float\", \"range\": [1, 0], \"keys\": [{\"t\": 0, "
                  "\"v\": 1}]}",
                  AMX_ERR_INVALID_RANGE, "tracks['x']");
    EXPECT_TRACKS("\"x\": {\"kind\": \"default\", \"type\": \"float\", \"value\": 1}, "
                  "\"x\": {\"kind\": \"default\", \"type\": \"float\", \"value\": 2}",
                  AMX_ERR_DUPLICATE_NAME, "two tracks named 'x'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"templates\": [{\"name\": \"t\", \"weights\": "
                "{\"a\": 2}}]}",
                AMX_ERR_INVALID_WEIGHT, "templates[0]: weight template 't'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"templates\": [{\"name\": \"t\", \"weights\": "
                "{\"a\": \"1\"}}]}",
                AMX_ERR_INVALID_DATA, "templates[0].weights['a']: expected a number");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"animations\": [{\"name\": \"a\"}, {\"name\": \"a\"}]}",
                AMX_ERR_DUPLICATE_NAME, "two animations named 'a'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"animations\": [{\"name\": \"a\", \"tracks\": {\"x\": "
                "{\"kind\": \"default\", \"type\": \"float\", \"value\": 1}}}, {\"name\": \"b\", \"tracks\": {\"x\": "
                "{\"kind\": \"default\", \"type\": \"int\", \"value\": 1}}}]}",
                AMX_ERR_TYPE_MISMATCH, "channel 'x'");
}

TEST(skeleton_errors)
{
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"skeletons\": [{\"name\": \"s\", \"bones\": ["
                "{\"name\": \"a\", \"parent\": \"nobody\"}]}]}",
                AMX_ERR_INVALID_DATA, "skeletons[0].bones[0]: unknown parent 'nobody'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"skeletons\": [{\"name\": \"s\", \"bones\": ["
                "{\"name\": \"a\", \"parent\": \"b\"}, {\"name\": \"b\"}]}]}",
                AMX_ERR_PARENT_ORDER, "skeletons[0]: bone 0 'a'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"skeletons\": [{\"name\": \"s\", \"bones\": ["
                "{\"name\": \"a\", \"pos\": [0, 0]}]}]}",
                AMX_ERR_INVALID_DATA, "skeletons[0].bones[0].pos: expected an array of 3 numbers");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"skeletons\": [{\"name\": \"s\", \"bones\": []}]}",
                AMX_ERR_INVALID_DATA, "skeletons[0]: skeleton 's' has no bones");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"skeletons\": [{\"name\": \"s\", \"bones\": ["
                "{\"name\": \"a\"}]}, {\"name\": \"s\", \"bones\": [{\"name\": \"a\"}]}]}",
                AMX_ERR_DUPLICATE_NAME, "two skeletons named 's'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"skeletons\": [{\"name\": \"s\", \"bones\": ["
                "{\"name\": \"a\", \"lod\": 1}]}]}",
                AMX_ERR_INVALID_DATA, "bones[0]: unknown field 'lod'");
    EXPECT_TEXT("{\"format\": \"animix\", \"version\": 1, \"skeletons\": [{\"name\": \"s\", \"bones\": ["
                "{\"name\": \"a\"}, {\"name\": \"b\", \"parent\": \"a\", \"scale\": [1, 1, 1], \"rot\": [0, 0, 1, 0], "
                "\"lod_distance\": 2, \"no_inherit_scale\": true}]}]}",
                AMX_OK, "");
}

TEST(hand_written_defaults)
{
    /* TCB parameters and steps may be given on some keys only (the others are 0 / false). */
    EXPECT_TRACKS("\"x\": {\"kind\": \"tcb\", \"type\": \"vec3\", \"keys\": [{\"t\": 0, \"v\": [0, 0, 0]}, "
                  "{\"t\": 1, \"v\": [1, 0, 0], \"bias\": 0.5}, {\"t\": 2, \"v\": [0, 0, 0]}]}, "
                  "\"y\": {\"kind\": \"bezier\", \"type\": \"quat\", \"keys\": [{\"t\": 0, \"v\": [0, 0, 0, 2]}, "
                  "{\"t\": 1, \"v\": [0, 1, 0, 1], \"step\": true}]}",
                  AMX_OK, "");
}

TEST(invalid_arguments)
{
    amx_asset *out = NULL;
    amx_buffer b;
    CHECK_RESULT(amx_asset_load_json(NULL, 0, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_asset_load_json("{}", 2, NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_asset_save_json(NULL, NULL, &b, NULL), AMX_ERR_INVALID_ARGUMENT);
    /* text need not be NUL-terminated: only size bytes are read */
    const char text[] = "{\"format\": \"animix\", \"version\": 1}xxxx";
    CHECK_RESULT(amx_asset_load_json(text, sizeof text - 5, NULL, &out, NULL), AMX_OK);
    amx_asset_free(out);
}

TEST_MAIN(TEST_ENTRY(floats_are_shortest_and_exact), TEST_ENTRY(binary_json_binary_is_byte_identical),
          TEST_ENTRY(json_binary_json_is_text_identical), TEST_ENTRY(example_walk_loads),
          TEST_ENTRY(save_and_load_survive_allocation_failures), TEST_ENTRY(syntax_errors_are_parse_errors),
          TEST_ENTRY(document_header_is_checked), TEST_ENTRY(wrong_types_name_their_path),
          TEST_ENTRY(missing_and_unknown_fields), TEST_ENTRY(validation_errors_carry_the_path),
          TEST_ENTRY(skeleton_errors), TEST_ENTRY(hand_written_defaults), TEST_ENTRY(invalid_arguments))
