/* The mixer's bone path against an independent double-precision reference, on
 * every real file of ../shared/data with a skeleton and animations (glTF/GLB,
 * BVH and, with Assimp, FBX and COLLADA).
 *
 * Per file: the skeleton whose bones the animations animate most (as the CLI
 * picks it), four mixers (WEIGHTED_SUM / CHAINED_SLERP, with and without
 * AMX_MIXER_FILL_REST), each with its own registered skeleton instance. At
 * 10 000 iterations (amx_test_seed's PRNG) one mixer gets a random setup:
 * 1 to 3 normal slots at random distinct slot indices, each a random animation
 * of the file (a file with one animation plays it in several slots) at a random
 * time (its range and 5 % beyond), random slot weights in (0.05, 1] (scaled to
 * sum below 1 for the fill-rest mixers), on some iterations per-bone weights
 * (one weight per bone and slot, set alike on its pos / rotquat / scale
 * channels with amx_mixer_set_channel_weight, 0 included). After
 * amx_mixer_eval (and amx_skeleton_instance_compute on every other
 * iteration) every bone's pos / rotquat / scale, read through
 * amx_skeleton_instance_bone(), is compared with mixer.h's formula evaluated
 * here in double from the tracks alone: each slot's value by amx_track_eval (a
 * missing track gives the bone's rest value, amx_skeleton_default_track);
 * vectors the weighted mean; quaternions the hemisphere-aligned weighted sum
 * normalised (WEIGHTED_SUM) or the seed's slerp chain (CHAINED_SLERP); a lone
 * contributor unchanged; no contributor the rest; fill-rest the rest with
 * weight 1 - sum(b) when sum(b) < 1. No library blend code is used.
 *
 * The bound checked (the one mixer.h states):
 *   rotations: the arc between the mixer's quaternion and the reference's (q
 *              and -q equal) on the unit 4-sphere, at most 2e-6 rad: the
 *              rotation angle between them (twice the arc) at most 4e-6 rad.
 *              This is amx_pose_slerp's stated bound (pose.h: 2e-6 rad of
 *              arc, the rotation angle twice it), which the bone path's
 *              sampling inherits; blending adds ~3e-7 rad. Measured: up to
 *              ~2.4e-6 rad of rotation angle (1.2e-6 of arc) on Fox, robot
 *              and 01_03, the sampler alone (tests/harness.h's
 *              amx_test_within_mixer_bound checks the same 2e-6 of arc).
 *              Printed: the rotation angle (arc = half).
 *   vectors:   max |got - want| per component, divided by max(1, the largest
 *              |component| of the values that contribute (the slots' samples,
 *              the rest under fill-rest)), at most 1e-6. Relative to the
 *              inputs, not to the result: a float blend of large values that
 *              cancel keeps the inputs' absolute rounding.
 * Rotations ~180 degrees apart (hemisphere decisions within 1e-5 of a tie)
 * are ill-conditioned: either sign is accepted there (counted as
 * "ambiguous" in the summary; see TAU).
 * On one iteration in 8 the same setup also runs on the generic path (a
 * second mixer of the same kind driving plain transforms, no skeleton
 * registered), checked against the same reference and bound: that validates
 * the reference (its errors are ~3e-7).
 * One summary line per file: samples (bone values compared), the worst
 * rotation and vector errors and where they happened. Run alone:
 *   build/tests/test_mixer_reference_data
 * Skips with a message when ../shared/data (or Assimp for FBX / COLLADA) is
 * absent. AMX_REF_DEBUG=r (rotations) or v (vectors), with a second letter g
 * for the generic path, prints the first large errors with their inputs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/assimp.h"
#include "animix/bvh.h"
#include "animix/gltf.h"
#include "animix/load.h"
#include "harness.h"

#define ITERATIONS 10000
#define ROT_BOUND 4e-6 /* rotation angle: 2e-6 rad of arc on the unit 4-sphere */
#define VEC_BOUND 1e-6
#define MODES 4 /* bit 0: CHAINED_SLERP, bit 1: FILL_REST */

static const amx_transform_value kind_value[3] = {AMX_TRANSFORM_POS, AMX_TRANSFORM_ROTQUAT, AMX_TRANSFORM_SCALE};
static const char *const kind_suffix[3] = {".pos", ".rotquat", ".scale"};
static const char *const kind_name[3] = {"pos", "rotquat", "scale"};

typedef struct dq {
    double x, y, z, w;
} dq;

typedef struct worst {
    double err;
    uint32_t iteration, bone, kind, mode;
} worst;

typedef struct file_stats {
    long samples, frames, ambiguous, generic_samples;
    worst rot, vec, generic_rot, generic_vec;
    worst rot_mode[MODES], vec_mode[MODES];
    int debug_printed;
} file_stats;

/* ---- the reference, in double ---- */

static dq dq_of(amx_quat q) { return (dq){(double)q.x, (double)q.y, (double)q.z, (double)q.w}; }
static double dq_dot(dq a, dq b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
static dq dq_axpy(dq a, double sa, dq b, double sb)
{
    return (dq){sa * a.x + sb * b.x, sa * a.y + sb * b.y, sa * a.z + sb * b.z, sa * a.w + sb * b.w};
}
static dq dq_unit(dq q)
{
    double n = sqrt(dq_dot(q, q));
    return n > 0.0 ? dq_axpy(q, 1.0 / n, q, 0.0) : (dq){0.0, 0.0, 0.0, 1.0};
}

/* Hemisphere decisions whose dot product (of unit quaternions) is within TAU
 * of 0 are ill-conditioned: rotations ~180 degrees apart, where rounding
 * (float kernels, the fast slerp of the samples) decides the sign and the
 * formula jumps. The reference then follows both choices (up to 4 such
 * decisions per value) and the error is the smallest; such samples are
 * counted ("ambiguous") in the summary. */
#define TAU 1e-5

/* The decisions of one reference evaluation: `flip` says, per ambiguous
 * decision in order, to take the other sign; `ambiguous` counts them. */
typedef struct choices {
    uint32_t flip, ambiguous;
} choices;

/* True when b must be negated to be in a's hemisphere (na, nb: the norms). */
static bool hemisphere_flip(double dot, double na, double nb, choices *ch)
{
    bool flip = dot < 0.0;
    if (fabs(dot) <= TAU * na * nb) {
        if (ch->ambiguous < 4 && (ch->flip >> ch->ambiguous) & 1u)
            flip = !flip;
        ch->ambiguous++;
    }
    return flip;
}

/* Great-circle slerp from unit a to unit b (b aligned to a first), fraction t toward b. */
static dq dq_slerp(dq a, dq b, double t, choices *ch)
{
    if (hemisphere_flip(dq_dot(a, b), 1.0, 1.0, ch))
        b = dq_axpy(b, -1.0, b, 0.0);
    double d = dq_dot(a, b);
    dq e = dq_axpy(b, 1.0, a, -d);
    double s = sqrt(dq_dot(e, e));
    if (s < 1e-15)
        return a;
    e = dq_axpy(e, 1.0 / s, e, 0.0);
    double th = atan2(s, d) * t;
    return dq_unit(dq_axpy(a, cos(th), e, sin(th)));
}

/* One contributor of a bone value: its value and weight b. */
typedef struct contrib {
    double v[4];
    double b;
} contrib;

/* mixer.h's blend of n contributors (weights > 0, slot order) of kind k, rest r. */
static void reference(const contrib *c, uint32_t n, const double *rest, uint32_t kind, bool chained, bool fill,
                      choices *ch, double *out)
{
    uint32_t dims = kind == 1 ? 4u : 3u;
    double sum = 0.0;
    for (uint32_t i = 0; i < n; i++)
        sum += c[i].b;
    if (n == 0) {
        memcpy(out, rest, dims * sizeof *out);
        return;
    }
    bool add_rest = fill && sum < 1.0;
    if (n == 1 && !add_rest) {
        memcpy(out, c[0].v, dims * sizeof *out);
        return;
    }
    if (kind != 1) { /* weighted mean */
        double total = sum + (add_rest ? 1.0 - sum : 0.0);
        for (uint32_t d = 0; d < 3; d++) {
            double acc = 0.0;
            for (uint32_t i = 0; i < n; i++)
                acc += c[i].b * c[i].v[d];
            if (add_rest)
                acc += (1.0 - sum) * rest[d];
            out[d] = acc / total;
        }
        return;
    }
    dq r = {rest[0], rest[1], rest[2], rest[3]};
    if (chained) { /* acc = q_0; acc = slerp(q_k -> acc, S / (S + b_k)); fill: slerp(rest -> acc, S) */
        dq acc = dq_unit((dq){c[0].v[0], c[0].v[1], c[0].v[2], c[0].v[3]});
        double s = c[0].b;
        for (uint32_t i = 1; i < n; i++) {
            dq q = dq_unit((dq){c[i].v[0], c[i].v[1], c[i].v[2], c[i].v[3]});
            acc = dq_slerp(q, acc, s / (s + c[i].b), ch);
            s += c[i].b;
        }
        if (add_rest)
            acc = dq_slerp(dq_unit(r), acc, s, ch);
        out[0] = acc.x, out[1] = acc.y, out[2] = acc.z, out[3] = acc.w;
        return;
    }
    /* weighted sum, each contributor in the hemisphere of the sum so far (of the first while ~0) */
    dq acc = {0.0, 0.0, 0.0, 0.0}, first = {c[0].v[0], c[0].v[1], c[0].v[2], c[0].v[3]};
    double weight = 0.0;
    for (uint32_t i = 0; i <= n; i++) {
        dq q;
        double b;
        if (i < n) {
            q = (dq){c[i].v[0], c[i].v[1], c[i].v[2], c[i].v[3]};
            b = c[i].b;
        } else if (add_rest) {
            q = r;
            b = 1.0 - weight;
        } else {
            break;
        }
        double dot = dq_dot(acc, q), na = sqrt(dq_dot(acc, acc)), nq = sqrt(dq_dot(q, q));
        bool flip = false;
        if (i > 0) {
            if (!(dq_dot(acc, acc) > 1e-24 * weight * weight))
                dot = dq_dot(first, q), na = sqrt(dq_dot(first, first));
            flip = hemisphere_flip(dot, na, nq, ch);
        }
        acc = dq_axpy(acc, 1.0, q, flip ? -b : b);
        weight += b;
    }
    acc = dq_unit(acc);
    out[0] = acc.x, out[1] = acc.y, out[2] = acc.z, out[3] = acc.w;
}

/* Angle (rad) between the rotations of float q and unit double r. */
static double rot_error(amx_quat q, const double *r)
{
    dq a = dq_unit(dq_of(q)), b = {r[0], r[1], r[2], r[3]};
    if (dq_dot(a, b) < 0.0)
        b = dq_axpy(b, -1.0, b, 0.0);
    dq d = dq_axpy(a, 1.0, b, -1.0);
    double chord = sqrt(dq_dot(d, d)); /* |a - b| = 2 sin(theta / 4) */
    return 4.0 * asin(chord / 2.0 < 1.0 ? chord / 2.0 : 1.0);
}

/* ---- one file ---- */

typedef struct file_ctx {
    const char *name;
    const amx_animation_set *set;
    const amx_skeleton *sk;
    uint32_t bones, anims;
    const amx_track **tracks; /* [anims][bones][3], NULL: rest */
    double (*rest)[4];        /* [bones * 3] */
    float *begin, *span;      /* [anims] */
    amx_mixer *mixer[MODES];
    amx_skeleton_instance *inst[MODES];
    /* the generic path: the same mixers driving plain transforms (no skeleton registered) */
    amx_mixer *generic[MODES];
    amx_transform *plain[MODES];  /* [bones] */
    int32_t *plain_ids[MODES];    /* [bones * AMX_TRANSFORM_VALUE_COUNT] */
} file_ctx;

static const amx_track *track_of(const file_ctx *f, uint32_t anim, uint32_t bone, uint32_t kind)
{
    return f->tracks[((size_t)anim * f->bones + bone) * 3u + kind];
}

static uint32_t animated_bones(const amx_skeleton *sk, const amx_animation_set *set)
{
    uint32_t count = 0, channel;
    for (uint32_t b = 0; b < amx_skeleton_bone_count(sk); b++)
        for (uint32_t k = 0; k < 3; k++)
            if (amx_animation_set_find_channel2(set, amx_skeleton_bone_name(sk, b), kind_suffix[k], &channel) ==
                AMX_OK) {
                count++;
                break;
            }
    return count;
}

static bool ctx_init(file_ctx *f, const amx_asset *asset, const char *name)
{
    memset(f, 0, sizeof *f);
    f->name = name;
    f->set = amx_asset_animation_set(asset);
    f->anims = amx_animation_set_animation_count(f->set);
    uint32_t best = 0;
    for (uint32_t s = 0; s < amx_asset_skeleton_count(asset); s++) {
        const amx_skeleton *sk = amx_asset_skeleton(asset, s);
        uint32_t n = animated_bones(sk, f->set);
        if (n > best)
            best = n, f->sk = sk;
    }
    if (!f->sk || f->anims == 0)
        return false;
    f->bones = amx_skeleton_bone_count(f->sk);
    f->tracks = calloc((size_t)f->anims * f->bones * 3u, sizeof *f->tracks);
    f->rest = calloc((size_t)f->bones * 3u, sizeof *f->rest);
    f->begin = calloc(f->anims, sizeof *f->begin);
    f->span = calloc(f->anims, sizeof *f->span);
    CHECK(f->tracks && f->rest && f->begin && f->span);
    for (uint32_t b = 0; b < f->bones; b++)
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t channel;
            bool has = amx_animation_set_find_channel2(f->set, amx_skeleton_bone_name(f->sk, b), kind_suffix[k],
                                                       &channel) == AMX_OK;
            for (uint32_t a = 0; has && a < f->anims; a++)
                f->tracks[((size_t)a * f->bones + b) * 3u + k] = amx_animation_set_track(f->set, a, channel);
            amx_value v;
            CHECK_RESULT(amx_track_eval(amx_skeleton_default_track(f->sk, b, kind_value[k]), 0.0f, NULL, &v), AMX_OK);
            const float *p = k == 1 ? &v.as.q.x : &v.as.v3.x;
            for (uint32_t d = 0; d < (k == 1 ? 4u : 3u); d++)
                f->rest[b * 3u + k][d] = (double)p[d];
        }
    for (uint32_t a = 0; a < f->anims; a++) {
        const amx_animation *anim = amx_animation_set_animation(f->set, a);
        f->begin[a] = amx_animation_begin(anim);
        f->span[a] = amx_animation_end(anim) - f->begin[a];
    }
    for (uint32_t m = 0; m < MODES; m++) {
        amx_mixer_desc d = {f->set, (m & 1) ? AMX_QUAT_BLEND_CHAINED_SLERP : AMX_QUAT_BLEND_WEIGHTED_SUM,
                            (m & 2) ? AMX_MIXER_FILL_REST : 0u};
        CHECK_RESULT(amx_mixer_create(&d, NULL, &f->mixer[m]), AMX_OK);
        CHECK_RESULT(amx_skeleton_instance_create(f->sk, NULL, NULL, &f->inst[m]), AMX_OK);
        CHECK_RESULT(amx_skeleton_instance_register(f->inst[m], f->mixer[m], NULL), AMX_OK);
        CHECK_RESULT(amx_mixer_create(&d, NULL, &f->generic[m]), AMX_OK);
        f->plain[m] = calloc(f->bones, sizeof *f->plain[m]);
        f->plain_ids[m] = calloc((size_t)f->bones * AMX_TRANSFORM_VALUE_COUNT, sizeof *f->plain_ids[m]);
        CHECK(f->plain[m] && f->plain_ids[m]);
        for (uint32_t b = 0; b < f->bones; b++) {
            amx_transform_desc td;
            memset(&td, 0, sizeof td);
            for (uint32_t v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++)
                td.default_tracks[v] = amx_skeleton_default_track(f->sk, b, (amx_transform_value)v);
            CHECK_RESULT(amx_transform_init(&f->plain[m][b], &td, NULL), AMX_OK);
            char prefix[512];
            snprintf(prefix, sizeof prefix, "%s.", amx_skeleton_bone_name(f->sk, b));
            int32_t *ids = &f->plain_ids[m][(size_t)b * AMX_TRANSFORM_VALUE_COUNT];
            amx_result r = amx_transform_register(&f->plain[m][b], f->generic[m], prefix, true, ids);
            CHECK_MSG(r == AMX_OK || r == AMX_ERR_NOT_FOUND, "register %s: %s", prefix, amx_result_name(r));
        }
    }
    return true;
}

static void ctx_free(file_ctx *f)
{
    for (uint32_t m = 0; m < MODES; m++) {
        amx_mixer_free(f->mixer[m]);
        amx_skeleton_instance_free(f->inst[m]);
        amx_mixer_free(f->generic[m]);
        free(f->plain[m]), free(f->plain_ids[m]);
    }
    free(f->tracks), free(f->rest), free(f->begin), free(f->span);
}

/* One iteration's setup. */
typedef struct setup {
    uint32_t count, slot[3], anim[3];
    float time[3], weight[3];
    float *bone_w; /* [3][bones]: per-bone weights, or NULL */
} setup;

static const char *mode_name(uint32_t m)
{
    static const char *const names[MODES] = {"sum", "chained", "sum+fill", "chained+fill"};
    return names[m];
}

static void note(worst *w, double err, uint32_t it, uint32_t bone, uint32_t kind, uint32_t mode)
{
    if (err > w->err)
        *w = (worst){err, it, bone, kind, mode};
}

static void run_iteration(file_ctx *f, uint64_t *rng, uint32_t it, float *bone_w, file_stats *st)
{
    uint32_t mode = amx_test_rand_u32(rng) % MODES;
    bool chained = (mode & 1) != 0, fill = (mode & 2) != 0;
    amx_mixer *mixer = f->mixer[mode];
    amx_skeleton_instance *inst = f->inst[mode];
    setup s;
    memset(&s, 0, sizeof s);
    s.count = 1 + amx_test_rand_u32(rng) % 3;
    /* distinct slot indices in increasing order */
    uint32_t used = 0;
    for (uint32_t i = 0; i < s.count;) {
        uint32_t slot = amx_test_rand_u32(rng) % AMX_MIXER_SLOT_COUNT;
        if (used & (1u << slot))
            continue;
        used |= 1u << slot;
        i++;
    }
    for (uint32_t slot = 0, i = 0; slot < AMX_MIXER_SLOT_COUNT; slot++)
        if (used & (1u << slot))
            s.slot[i++] = slot;
    double wsum = 0.0;
    for (uint32_t i = 0; i < s.count; i++) {
        s.anim[i] = amx_test_rand_u32(rng) % f->anims;
        s.time[i] = f->begin[s.anim[i]] + f->span[s.anim[i]] * amx_test_rand_float(rng, -0.05f, 1.05f);
        s.weight[i] = 1.0f - amx_test_rand_float(rng, 0.0f, 0.95f); /* (0.05, 1] */
        wsum += (double)s.weight[i];
    }
    if (fill && amx_test_rand_u32(rng) % 4 != 0) { /* mostly below 1 */
        double target = (double)amx_test_rand_float(rng, 0.1f, 0.95f);
        for (uint32_t i = 0; i < s.count; i++)
            s.weight[i] = (float)((double)s.weight[i] * target / wsum);
    }
    bool per_bone = amx_test_rand_u32(rng) % 3 == 0;
    s.bone_w = per_bone ? bone_w : NULL;
    /* the generic path on one iteration in 8 */
    amx_mixer *generic = it % 8 == 0 ? f->generic[mode] : NULL;
    for (uint32_t slot = 0; slot < AMX_MIXER_SLOT_COUNT; slot++) {
        CHECK_RESULT(amx_mixer_reset_template(mixer, slot), AMX_OK);
        if (!(used & (1u << slot)))
            CHECK_RESULT(amx_mixer_empty_slot(mixer, slot), AMX_OK);
        if (generic) {
            CHECK_RESULT(amx_mixer_reset_template(generic, slot), AMX_OK);
            if (!(used & (1u << slot)))
                CHECK_RESULT(amx_mixer_empty_slot(generic, slot), AMX_OK);
        }
    }
    for (uint32_t i = 0; i < s.count; i++) {
        CHECK_RESULT(amx_mixer_set_slot_animation(mixer, s.slot[i], s.anim[i]), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, s.slot[i], s.time[i]), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_weight(mixer, s.slot[i], s.weight[i]), AMX_OK);
        if (generic) {
            CHECK_RESULT(amx_mixer_set_slot_animation(generic, s.slot[i], s.anim[i]), AMX_OK);
            CHECK_RESULT(amx_mixer_set_slot_time(generic, s.slot[i], s.time[i]), AMX_OK);
            CHECK_RESULT(amx_mixer_set_slot_weight(generic, s.slot[i], s.weight[i]), AMX_OK);
        }
        for (uint32_t b = 0; per_bone && b < f->bones; b++) {
            float w = 1.0f;
            uint32_t r = amx_test_rand_u32(rng) % 10;
            if (r < 4)
                w = r == 0 ? 0.0f : amx_test_rand_float(rng, 0.0f, 1.0f);
            bone_w[i * f->bones + b] = w;
            for (uint32_t k = 0; k < 3; k++) {
                int32_t id = amx_skeleton_instance_channel(inst, b, kind_value[k]);
                if (id >= 0)
                    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, s.slot[i], (uint32_t)id, w), AMX_OK);
                int32_t gid = f->plain_ids[mode][(size_t)b * AMX_TRANSFORM_VALUE_COUNT + kind_value[k]];
                if (generic && gid >= 0)
                    CHECK_RESULT(amx_mixer_set_channel_weight(generic, s.slot[i], (uint32_t)gid, w), AMX_OK);
            }
        }
    }
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    if (generic)
        amx_mixer_eval(generic, AMX_EVAL_ALL);
    if (it % 2)
        amx_skeleton_instance_compute(inst, NULL);
    st->frames++;
    for (uint32_t b = 0; b < f->bones; b++) {
        const amx_value *values = amx_skeleton_instance_bone(inst, b)->values;
        for (uint32_t k = 0; k < 3; k++) {
            contrib c[3];
            uint32_t n = 0;
            const double *rest = f->rest[b * 3u + k];
            double scale = 1.0;
            for (uint32_t i = 0; i < s.count; i++) {
                double bw = (double)s.weight[i] * (s.bone_w ? (double)s.bone_w[i * f->bones + b] : 1.0);
                if (bw == 0.0)
                    continue;
                const amx_track *t = track_of(f, s.anim[i], b, k);
                c[n].b = bw;
                if (t) {
                    amx_value v;
                    CHECK_RESULT(amx_track_eval(t, s.time[i], NULL, &v), AMX_OK);
                    const float *p = k == 1 ? &v.as.q.x : &v.as.v3.x;
                    for (uint32_t d = 0; d < (k == 1 ? 4u : 3u); d++)
                        c[n].v[d] = (double)p[d];
                } else {
                    memcpy(c[n].v, rest, sizeof c[n].v);
                }
                for (uint32_t d = 0; k != 1 && d < 3; d++)
                    scale = fmax(scale, fabs(c[n].v[d]));
                n++;
            }
            double sum = 0.0;
            for (uint32_t i = 0; i < n; i++)
                sum += c[i].b;
            if (n == 0 || (fill && sum < 1.0))
                for (uint32_t d = 0; k != 1 && d < 3; d++)
                    scale = fmax(scale, fabs(rest[d]));
            double want0[4], alt_want[16][4];
            choices ch = {0u, 0u};
            reference(c, n, rest, k, chained, fill, &ch, want0);
            /* the other hemisphere choices of an ill-conditioned rotation */
            uint32_t variants = k != 1 || ch.ambiguous == 0 ? 1u : 1u << (ch.ambiguous < 4 ? ch.ambiguous : 4);
            memcpy(alt_want[0], want0, sizeof want0);
            for (uint32_t v = 1; v < variants; v++) {
                choices alt = {v, 0u};
                reference(c, n, rest, k, chained, fill, &alt, alt_want[v]);
            }
            for (uint32_t src = 0; src < (generic ? 2u : 1u); src++) {
            const amx_value *got = src == 0 ? &values[kind_value[k]] : &f->plain[mode][b].values[kind_value[k]];
            double err = 0.0;
            uint32_t best = 0;
            const double *want = want0;
            if (k == 1) {
                err = rot_error(got->as.q, want);
                st->ambiguous += variants > 1 && src == 0;
                for (uint32_t v = 1; v < variants && err > ROT_BOUND; v++) {
                    double e = rot_error(got->as.q, alt_want[v]);
                    if (e < err)
                        err = e, best = v;
                }
                want = alt_want[best];
                if (src == 1) {
                    note(&st->generic_rot, err, it, b, k, mode);
                } else {
                    note(&st->rot, err, it, b, k, mode);
                    note(&st->rot_mode[mode], err, it, b, k, mode);
                }
            } else {
                const float *g = &got->as.v3.x;
                for (uint32_t d = 0; d < 3; d++)
                    err = fmax(err, fabs((double)g[d] - want[d]) / scale);
                if (isnan(g[0]) || isnan(g[1]) || isnan(g[2]))
                    err = (double)INFINITY;
                if (src == 1) {
                    note(&st->generic_vec, err, it, b, k, mode);
                } else {
                    note(&st->vec, err, it, b, k, mode);
                    note(&st->vec_mode[mode], err, it, b, k, mode);
                }
            }
            if (err > 1e-3 && getenv("AMX_REF_DEBUG") && (k != 1) == (getenv("AMX_REF_DEBUG")[0] == 'v') && (src == 1) == (getenv("AMX_REF_DEBUG")[1] == 'g') &&
                st->debug_printed++ < 6) {
                printf("    it %u mode %s bone %s kind %s err %g: got", it, mode_name(mode),
                       amx_skeleton_bone_name(f->sk, b), kind_name[k], err);
                const float *g = k == 1 ? &got->as.q.x : &got->as.v3.x;
                for (uint32_t d = 0; d < (k == 1 ? 4u : 3u); d++)
                    printf(" %.7g", (double)g[d]);
                printf(" want");
                for (uint32_t d = 0; d < (k == 1 ? 4u : 3u); d++)
                    printf(" %.7g", want[d]);
                printf(" rest");
                for (uint32_t d = 0; d < (k == 1 ? 4u : 3u); d++)
                    printf(" %.7g", rest[d]);
                printf("\n");
                for (uint32_t i = 0; i < s.count; i++)
                    printf("      slot %u anim %u t %.6g w %.6g bw %.6g track %p\n", s.slot[i], s.anim[i],
                           (double)s.time[i], (double)s.weight[i],
                           s.bone_w ? (double)s.bone_w[i * f->bones + b] : 1.0, (const void *)track_of(f, s.anim[i], b, k));
                for (uint32_t i = 0; i < n; i++) {
                    printf("      contrib b %.6g:", c[i].b);
                    for (uint32_t d = 0; d < (k == 1 ? 4u : 3u); d++)
                        printf(" %.7g", c[i].v[d]);
                    printf("\n");
                }
            }
            if (src == 0)
                st->samples++;
            else
                st->generic_samples++;
            }
        }
    }
}


static void check_file(const char *path, const char *name)
{
    amx_error err;
    memset(&err, 0, sizeof err);
    amx_asset *asset = NULL;
    amx_result r = amx_asset_load_file(path, NULL, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s: %s", path, err.message);
    if (r != AMX_OK)
        return;
    file_ctx f;
    if (!ctx_init(&f, asset, name)) {
        printf("  %-24s no animated skeleton, skipped\n", name);
        ctx_free(&f);
        amx_asset_free(asset);
        return;
    }
    float *bone_w = calloc((size_t)3 * f.bones, sizeof *bone_w);
    CHECK(bone_w != NULL);
    uint64_t rng = amx_test_seed() ^ (uint64_t)strlen(name) * 0x9E3779B97F4A7C15ull;
    for (const char *p = name; *p; p++)
        rng = rng * 31u + (unsigned char)*p;
    rng |= 1u;
    file_stats st;
    memset(&st, 0, sizeof st);
    for (uint32_t it = 0; it < ITERATIONS; it++)
        run_iteration(&f, &rng, it, bone_w, &st);
    printf("  %-24s %3u bones %2u anims %8ld samples: worst rotation %.3g rad (%s, %s, it %u), worst vec %.3g rel (%s.%s, "
           "%s, it %u)\n",
           name, f.bones, f.anims, st.samples, st.rot.err, amx_skeleton_bone_name(f.sk, st.rot.bone),
           mode_name(st.rot.mode), st.rot.iteration, st.vec.err, amx_skeleton_bone_name(f.sk, st.vec.bone),
           kind_name[st.vec.kind], mode_name(st.vec.mode), st.vec.iteration);
    printf("  %-24s per mode rot/vec:", "");
    for (uint32_t m = 0; m < MODES; m++)
        printf(" %s %.2g/%.2g", mode_name(m), st.rot_mode[m].err, st.vec_mode[m].err);
    printf("; %ld ambiguous rotations (~180 degrees apart)\n", st.ambiguous);
    printf("  %-24s generic path (no skeleton registered), %ld samples: worst rotation %.3g rad, worst vec %.3g rel\n",
           "", st.generic_samples, st.generic_rot.err, st.generic_vec.err);
    CHECK_MSG(st.rot.err <= ROT_BOUND, "%s: rotation angle error %.3g rad > %g (arc %.3g > %g)", name, st.rot.err,
              ROT_BOUND, st.rot.err / 2.0, ROT_BOUND / 2.0);
    CHECK_MSG(st.vec.err <= VEC_BOUND, "%s: vector error %.3g > %g", name, st.vec.err, VEC_BOUND);
    CHECK_MSG(st.generic_rot.err <= ROT_BOUND && st.generic_vec.err <= VEC_BOUND,
              "%s: generic path off the reference: %.3g rad, %.3g", name, st.generic_rot.err, st.generic_vec.err);
    free(bone_w);
    ctx_free(&f);
    amx_asset_free(asset);
}

static void check_entry(const char *path, const char *name, void *user)
{
    (void)user;
    check_file(path, name);
}

/* check_file on every file of data/<folder> with one of the suffixes, in name order. */
static void check_folder(const char *folder, const char *suffix1, const char *suffix2)
{
    (void)amx_test_each_data_file(folder, suffix1, suffix2, check_entry, NULL);
}

TEST(gltf_files_match_the_reference) { check_folder("gltf", ".gltf", ".glb"); }

TEST(bvh_files_match_the_reference) { check_folder("bvh", ".bvh", NULL); }

TEST(assimp_files_match_the_reference)
{
    if (!amx_assimp_available()) {
        amx_test_skip("built without Assimp");
        return;
    }
    check_folder("fbx", ".fbx", NULL);
    check_folder("collada", ".dae", NULL);
}

TEST_MAIN(TEST_ENTRY(gltf_files_match_the_reference), TEST_ENTRY(bvh_files_match_the_reference),
          TEST_ENTRY(assimp_files_match_the_reference))
