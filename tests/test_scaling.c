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

/* Every case of the catalogue has its TEST above. */
TEST(catalogue_covered) { CHECK_EQ_INT(SCALE_CASE_COUNT, 19); }

TEST_MAIN(TEST_ENTRY(amx_animations), TEST_ENTRY(amx_tracks), TEST_ENTRY(amx_skeletons), TEST_ENTRY(amx_depth),
          TEST_ENTRY(amx_flat_bones), TEST_ENTRY(json_animations), TEST_ENTRY(json_tracks),
          TEST_ENTRY(json_skeletons), TEST_ENTRY(json_depth), TEST_ENTRY(gltf_depth), TEST_ENTRY(gltf_flat),
          TEST_ENTRY(gltf_skins), TEST_ENTRY(gltf_morphs), TEST_ENTRY(gltf_animations),
          TEST_ENTRY(gltf_same_names), TEST_ENTRY(bvh_flat), TEST_ENTRY(bvh_depth), TEST_ENTRY(masks_chain),
          TEST_ENTRY(gltf_write), TEST_ENTRY(catalogue_covered))
