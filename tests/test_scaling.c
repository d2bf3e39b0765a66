/* Linear costs (issue 14): every dimension of tests/scaling_cases.h at a size
 * where the quadratic code it caught took 15 s to minutes (test_n), loaded and
 * checked against counts and names computed from n. No timing assertion: a
 * generous alarm per case (a hang or a quadratic cost kills the test with
 * SIGALRM) on what takes well under a second. Under the sanitizers (slower
 * several times over) the sizes are halved, still far past where a quadratic
 * cost would exceed the alarm. */
#define _POSIX_C_SOURCE 200809L
#include <unistd.h>

#include "harness.h"
#include "internal.h"
#include "scaling_cases.h"

#if defined(__SANITIZE_ADDRESS__)
#define SCALE_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SCALE_SANITIZED 1
#endif
#endif

#ifdef SCALE_SANITIZED
#define SCALE_DIVISOR 2u
#define SCALE_ALARM_SECONDS 30u
#else
#define SCALE_DIVISOR 1u
#define SCALE_ALARM_SECONDS 10u
#endif

static void run_case(const char *dimension)
{
    const scale_case *c = NULL;
    for (size_t i = 0; i < SCALE_CASE_COUNT; i++)
        if (strcmp(scale_cases[i].dimension, dimension) == 0)
            c = &scale_cases[i];
    CHECK_MSG(c != NULL, "no case '%s'", dimension);
    if (!c)
        return;
    uint32_t n = c->test_n / SCALE_DIVISOR;
    scale_input in;
    char msg[320];
    alarm(SCALE_ALARM_SECONDS);
    bool built = c->build(n, &in);
    CHECK_MSG(built, "%s: cannot build n = %u", dimension, n);
    const char *problem = built ? scale_run(c, &in, n, msg, sizeof msg) : NULL;
    alarm(0);
    CHECK_MSG(!problem, "%s, n = %u: %s", dimension, n, problem);
    if (built)
        scale_input_free(&in);
}

TEST(amx_animations) { run_case("amx animations"); }
TEST(amx_tracks) { run_case("amx tracks/animation"); }
TEST(amx_skeletons) { run_case("amx skeletons"); }
TEST(amx_depth) { run_case("amx hierarchy depth"); }
TEST(amx_flat_bones) { run_case("amx flat bones"); }
TEST(json_animations) { run_case("json animations"); }
TEST(json_tracks) { run_case("json tracks/animation"); }
TEST(json_skeletons) { run_case("json skeletons"); }
TEST(json_depth) { run_case("json hierarchy depth"); }
TEST(gltf_depth) { run_case("gltf node depth"); }
TEST(gltf_flat) { run_case("gltf flat nodes"); }
TEST(gltf_skins) { run_case("gltf skins"); }
TEST(gltf_morphs) { run_case("gltf morph tracks/node"); }
TEST(gltf_animations) { run_case("gltf animations"); }
TEST(gltf_same_names) { run_case("gltf same names"); }
TEST(bvh_flat) { run_case("bvh joints (flat)"); }
TEST(bvh_depth) { run_case("bvh depth"); }
TEST(masks_chain) { run_case("masks chain (4)"); }
TEST(gltf_write) { run_case("gltf write bones+tracks"); }
TEST(gltf_morph_nodes) { run_case("gltf morph nodes"); }
TEST(gltf_onto_morph_targets) { run_case("gltf onto, morph targets"); }
TEST(gltf_onto_morph_nodes) { run_case("gltf onto, morph nodes"); }
TEST(bvh_write_depth) { run_case("bvh write depth"); }

/* ---- the name index against the pairwise scans it replaced ---- */

/* Random names from a small alphabet (many repeats): the sorted index's first
 * duplicate is the one the old scan "for i, for j < i" reported, and every
 * lookup finds the lowest index of its name, as a scan from 0 does. */
TEST(name_index_matches_scans)
{
    uint64_t seed = amx_test_seed();
    enum { N = 300 };
    char names[N][4];
    amx__name_ref refs[N];
    for (int round = 0; round < 50; round++) {
        uint32_t n = 1 + amx_test_rand_u32(&seed) % N, letters = 2 + amx_test_rand_u32(&seed) % 20;
        for (uint32_t i = 0; i < n; i++) {
            for (int c = 0; c < 3; c++)
                names[i][c] = (char)('a' + amx_test_rand_u32(&seed) % letters);
            names[i][3] = 0;
            refs[i] = (amx__name_ref){names[i], i};
        }
        uint32_t scan_first = 0, scan_second = UINT32_MAX;
        for (uint32_t i = 0; i < n && scan_second == UINT32_MAX; i++)
            for (uint32_t j = 0; j < i; j++)
                if (strcmp(names[i], names[j]) == 0) {
                    scan_first = j, scan_second = i;
                    break;
                }
        amx__name_refs_sort(refs, n);
        uint32_t first = 0, second = UINT32_MAX;
        bool found = amx__name_refs_first_duplicate(refs, n, &first, &second);
        CHECK_EQ_INT(found, scan_second != UINT32_MAX);
        if (found)
            CHECK_MSG(first == scan_first && second == scan_second, "duplicate (%u, %u), the scan says (%u, %u)",
                      first, second, scan_first, scan_second);
        for (uint32_t i = 0; i < n; i++) {
            uint32_t lowest = i, at = UINT32_MAX;
            for (uint32_t j = 0; j < i; j++)
                if (strcmp(names[j], names[i]) == 0) {
                    lowest = j;
                    break;
                }
            CHECK(amx__name_refs_find(refs, n, names[i], &at) && at == lowest);
        }
        CHECK(!amx__name_refs_find(refs, n, "zzzz", &first));
    }
}

/* The hash index returns every item stored under a hash, collisions included. */
TEST(hash_index_finds_every_item)
{
    amx_allocator a;
    amx__allocator_resolve(NULL, &a);
    amx__hash_index h = {0};
    enum { N = 5000 };
    for (uint32_t i = 0; i < N; i++)
        CHECK(amx__hash_index_insert(&h, &a, i % 700, i)); /* hashes 0..699, about 7 items each */
    for (uint64_t k = 0; k < 700; k++) {
        uint32_t seen = 0, expected = 0;
        size_t cursor = AMX__HASH_START;
        for (uint32_t item; (item = amx__hash_index_next(&h, k, &cursor)) != AMX__HASH_EMPTY;) {
            CHECK_EQ_INT(item % 700, k);
            seen++;
        }
        for (uint32_t i = 0; i < N; i++)
            expected += i % 700 == k;
        CHECK_EQ_INT(seen, expected);
    }
    size_t cursor = AMX__HASH_START;
    CHECK_EQ_INT(amx__hash_index_next(&h, 700, &cursor), AMX__HASH_EMPTY);
    amx__hash_index_free(&h, &a);
}

/* The asset's duplicate-skeleton message names what the old pairwise scan did:
 * in x, y, y, x the first name met again is y (index 2), not x (index 3). */
TEST(asset_duplicate_named_as_before)
{
    amx_animation_set_desc sd = {NULL, 0, NULL, 0};
    amx_animation_set *set = NULL;
    const char *bone_names[1] = {"b"};
    amx_skeleton *skels[4] = {NULL, NULL, NULL, NULL};
    const char *names[4] = {"x", "y", "y", "x"};
    CHECK_EQ_INT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    for (int i = 0; i < 4; i++)
        skels[i] = scale_skeleton(1, false, bone_names);
    amx_asset_desc ad = {set, skels, names, 4};
    amx_asset *asset = NULL;
    amx_error e = {AMX_OK, ""};
    CHECK_EQ_INT(amx_asset_create(&ad, NULL, &asset, &e), AMX_ERR_DUPLICATE_NAME);
    CHECK_MSG(strcmp(e.message, "asset: two skeletons named 'y'") == 0, "message: %s", e.message);
    for (int i = 0; i < 4; i++)
        amx_skeleton_free(skels[i]);
    amx_animation_set_free(set);
}

/* Every case of the catalogue has its TEST above. */
TEST(catalogue_covered) { CHECK_EQ_INT(SCALE_CASE_COUNT, 23); }

TEST_MAIN(TEST_ENTRY(amx_animations), TEST_ENTRY(amx_tracks), TEST_ENTRY(amx_skeletons), TEST_ENTRY(amx_depth),
          TEST_ENTRY(amx_flat_bones), TEST_ENTRY(json_animations), TEST_ENTRY(json_tracks),
          TEST_ENTRY(json_skeletons), TEST_ENTRY(json_depth), TEST_ENTRY(gltf_depth), TEST_ENTRY(gltf_flat),
          TEST_ENTRY(gltf_skins), TEST_ENTRY(gltf_morphs), TEST_ENTRY(gltf_animations),
          TEST_ENTRY(gltf_same_names), TEST_ENTRY(bvh_flat), TEST_ENTRY(bvh_depth), TEST_ENTRY(masks_chain),
          TEST_ENTRY(gltf_write), TEST_ENTRY(gltf_morph_nodes), TEST_ENTRY(gltf_onto_morph_targets),
          TEST_ENTRY(gltf_onto_morph_nodes), TEST_ENTRY(bvh_write_depth), TEST_ENTRY(catalogue_covered), TEST_ENTRY(name_index_matches_scans),
          TEST_ENTRY(hash_index_finds_every_item), TEST_ENTRY(asset_duplicate_named_as_before))
