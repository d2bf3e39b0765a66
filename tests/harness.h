/* Minimal test runner: TEST(name) functions listed in a table, CHECK macros
 * that record failures and go on, a counting allocator that can fail the n-th
 * allocation, and a seeded PRNG. Each test executable ends with the line
 * "N passed, N failed". Run one test: ./test_x name. */
#ifndef AMX_TEST_HARNESS_H
#define AMX_TEST_HARNESS_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "animix/alloc.h"

typedef struct amx_test_case {
    const char *name;
    void (*fn)(void);
} amx_test_case;

#define TEST(name) static void name(void)
#define TEST_ENTRY(name) {#name, name}

int amx_test_run(int argc, char **argv, const amx_test_case *cases, size_t count);
#define TEST_MAIN(...)                                                                   \
    int main(int argc, char **argv)                                                      \
    {                                                                                    \
        static const amx_test_case cases_[] = {__VA_ARGS__};                             \
        return amx_test_run(argc, argv, cases_, sizeof cases_ / sizeof cases_[0]);       \
    }

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 3, 4)))
#endif
void amx_test_fail(const char *file, int line, const char *fmt, ...);
extern int amx_test_checks;

#define CHECK(cond)                                                                      \
    do {                                                                                 \
        amx_test_checks++;                                                               \
        if (!(cond))                                                                     \
            amx_test_fail(__FILE__, __LINE__, "CHECK(%s)", #cond);                        \
    } while (0)

#define CHECK_MSG(cond, ...)                                                             \
    do {                                                                                 \
        amx_test_checks++;                                                               \
        if (!(cond))                                                                     \
            amx_test_fail(__FILE__, __LINE__, __VA_ARGS__);                              \
    } while (0)

#define CHECK_EQ_INT(a, b)                                                               \
    do {                                                                                 \
        long long a_ = (long long)(a), b_ = (long long)(b);                              \
        amx_test_checks++;                                                               \
        if (a_ != b_)                                                                    \
            amx_test_fail(__FILE__, __LINE__, "%s == %s: %lld != %lld", #a, #b, a_, b_); \
    } while (0)

/* |a - b| <= eps (doubles; NaN fails). */
#define CHECK_NEAR(a, b, eps)                                                            \
    do {                                                                                 \
        double a_ = (double)(a), b_ = (double)(b);                                       \
        amx_test_checks++;                                                               \
        if (!(fabs(a_ - b_) <= (double)(eps)))                                           \
            amx_test_fail(__FILE__, __LINE__, "%s ~= %s: %.9g vs %.9g (eps %g)", #a, #b, \
                          a_, b_, (double)(eps));                                        \
    } while (0)

/* Result code check with names. */
#define CHECK_RESULT(expr, expected)                                                     \
    do {                                                                                 \
        int r_ = (int)(expr), e_ = (int)(expected);                                      \
        amx_test_checks++;                                                               \
        if (r_ != e_)                                                                    \
            amx_test_fail(__FILE__, __LINE__, "%s: got %s, expected %s", #expr,          \
                          amx_result_name((amx_result)r_), amx_result_name((amx_result)e_)); \
    } while (0)

/* Counting allocator: counts live blocks and bytes; fails allocation number
 * fail_at (1-based) and every later one when persistent; 0 = never fail. */
typedef struct amx_test_allocator {
    amx_allocator allocator; /* pass &x.allocator */
    long allocations;        /* successful allocations so far */
    long frees;
    long live_blocks;
    long long live_bytes;
    long long peak_bytes; /* the largest live_bytes so far */
    long attempts;
    long fail_at;
    int persistent;
} amx_test_allocator;

void amx_test_allocator_init(amx_test_allocator *a, long fail_at);

/* Deterministic PRNG (xorshift64*); seed printed by the runner, set with AMX_TEST_SEED. */
uint64_t amx_test_seed(void);
uint32_t amx_test_rand_u32(uint64_t *state);
/* Uniform in [lo, hi). */
float amx_test_rand_float(uint64_t *state, float lo, float hi);

/* Marks the running case skipped, printing why ("skip <case>: <reason>").
 * A program in which a case was skipped and none failed exits with
 * AMX_TEST_SKIPPED, which CTest reports as skipped (SKIP_RETURN_CODE). */
#define AMX_TEST_SKIPPED 77
void amx_test_skip(const char *reason);

/* Path of ../shared/data (from AMX_SHARED_DATA or the source tree); NULL if
 * absent, after amx_test_skip: the caller returns. */
const char *amx_test_shared_data(void);

/* fn(path, name, user) on every file of ../shared/data/<folder> whose name
 * ends in suffix1 or suffix2 (NULL: none), in name order (at most 256).
 * Without the data: skips the case (amx_test_skip) and returns 0; else returns the number
 * of files, a failed check when the folder cannot be read or has none. */
typedef void (*amx_test_file_fn)(const char *path, const char *name, void *user);
int amx_test_each_data_file(const char *folder, const char *suffix1, const char *suffix2, amx_test_file_fn fn,
                            void *user);

/* mixer.h's bound between the mixer's bone path (pose kernels) and the exact
 * per-channel evaluation: quaternions within 2e-6 rad of arc on the unit
 * sphere, acos |q.q'| (as rotations: q and -q are equal; the rotation angle
 * is twice the arc), vectors within 1e-6 * max(1, largest |component| of
 * want). Other types must be equal. Returns the error found (radians of arc
 * or relative units) in *err when non-NULL. */
#include "animix/value.h"
bool amx_test_within_mixer_bound(const amx_value *got, const amx_value *want, double *err);
#define AMX_TEST_MIXER_ROT_BOUND 2e-6
#define AMX_TEST_MIXER_VEC_BOUND 1e-6

#endif /* AMX_TEST_HARNESS_H */
