/* Quaternion tracks with squad tangents:
 * - TCB rotations (nel-behaviour 2.6): keys are angle-axis rotations relative
 *   to the previous key with a world axis, of any angle; Kochanek-Bartels
 *   tangents on log-differences; multi-revolution squad for angles >= 2 pi.
 * - smooth Bezier rotations (2.8): squad through sign-chained keys with
 *   A_i = Q_i exp(-(log(Q_i^-1 Q_prev) + log(Q_i^-1 Q_next)) / 4).
 * In loop mode the last -> first segment over the loop gap is a plain squad
 * to the first key taken in the last key's hemisphere. */
#include <math.h>

#include "track_internal.h"

/* A relative angle above this is a full turn or more (NeL: 2 pi - 1e-6). */
#define AMX__MULTI_TURN_TANGENT (2.0 * 3.14159265358979323846 - 1e-6)
/* squadrev switches to the multi-revolution path when angle / 2 reaches this. */
#define AMX__MULTI_TURN_HALF_ANGLE (3.14159265358979323846 - 1e-6)

static amx_quat quat_negate(amx_quat q) { return amx_quat_make(-q.x, -q.y, -q.z, -q.w); }

/* (a qm + b qp) / 2 on pure quaternions. */
static amx_quat pure_combine(amx_quat qm, float a, amx_quat qp, float b)
{
    return amx_quat_make((a * qm.x + b * qp.x) * 0.5f, (a * qm.y + b * qp.y) * 0.5f, (a * qm.z + b * qp.z) * 0.5f,
                         0.0f);
}

/* ---- TCB: absolute rotations ---- */

/* Q_k = Q_(k-1) rel_k, rel_k about the key's world axis brought into the frame
 * of Q_(k-1), with the angle made >= 0. */
static void compile_rotations(amx__track_build *b)
{
    const amx_track *t = b->track;
    amx_quat q = amx_quat_identity();
    for (uint32_t k = 0; k < t->key_count; k++) {
        amx_angle_axis aa = t->keys.aa[k];
        amx_vec3 axis = amx_vec3_normalize(aa.axis);
        if (k > 0)
            axis = amx_vec3_normalize(amx_quat_rotate(amx_quat_conjugate(q), axis));
        if (aa.angle < 0.0f) {
            aa.angle = -aa.angle;
            axis = amx_vec3_scale(axis, -1.0f);
        }
        b->rel[k].axis = axis;
        b->rel[k].angle = aa.angle;
        q = amx_quat_normalize(amx_quat_mul(q, amx_quat_from_angle_axis(axis, aa.angle)));
        b->quats[k] = q;
    }
}

/* Rotation of the segment arriving at / leaving key k; NULL for the loop gap
 * segment, which is a shortest arc. With a locked loop the first and last keys
 * coincide: key 0 is reached by the segment ending at the last key, and the
 * last key left by the segment starting at key 0. */
static const amx_angle_axis *incoming_rel(const amx_track *t, uint32_t k)
{
    if (k > 0)
        return &t->rel[k];
    return t->loop_gap > 0.0 ? NULL : &t->rel[t->key_count - 1];
}

static const amx_angle_axis *outgoing_rel(const amx_track *t, uint32_t k)
{
    if (k + 1 < t->key_count)
        return &t->rel[k + 1];
    return t->loop_gap > 0.0 ? NULL : &t->rel[1];
}

static bool is_multi_turn(const amx_angle_axis *rel) { return rel && (double)rel->angle > AMX__MULTI_TURN_TANGENT; }

/* log(Q_(k-1)'^-1 Q_k) with the predecessor in Q_k's hemisphere; (pi/2) axis
 * for a multi-turn segment. */
static amx_quat incoming_log(const amx_track *t, uint32_t k, uint32_t prev)
{
    const amx_angle_axis *rel = incoming_rel(t, k);
    if (is_multi_turn(rel))
        return amx_quat_make(rel->axis.x * (AMX_PI * 0.5f), rel->axis.y * (AMX_PI * 0.5f),
                             rel->axis.z * (AMX_PI * 0.5f), 0.0f);
    amx_quat from = amx_quat_align(t->quats[prev], t->quats[k]);
    return amx_quat_log(amx_quat_mul(amx_quat_inverse(from), t->quats[k]));
}

static amx_quat outgoing_log(const amx_track *t, uint32_t k, uint32_t next)
{
    const amx_angle_axis *rel = outgoing_rel(t, k);
    if (is_multi_turn(rel))
        return amx_quat_make(rel->axis.x * (AMX_PI * 0.5f), rel->axis.y * (AMX_PI * 0.5f),
                             rel->axis.z * (AMX_PI * 0.5f), 0.0f);
    amx_quat to = amx_quat_align(t->quats[next], t->quats[k]);
    return amx_quat_log(amx_quat_mul(amx_quat_inverse(t->quats[k]), to));
}

/* A_k = Q_k exp((kdm qm + (kdp - 1) qp) / 2), B_k = Q_k exp(((1 - ksm) qm - ksp qp) / 2). */
static void compile_tangent_quats(amx__track_build *b, uint32_t k)
{
    const amx_track *t = b->track;
    amx__neighbours nb;
    amx__track_neighbours(t, k, &nb);
    amx_quat qm = amx_quat_make(0.0f, 0.0f, 0.0f, 0.0f), qp = qm;
    if (nb.has_prev)
        qm = incoming_log(t, k, nb.prev);
    if (nb.has_next)
        qp = outgoing_log(t, k, nb.next);
    if (!nb.has_prev)
        qm = qp;
    if (!nb.has_next)
        qp = qm;
    amx__tcb_factors f = amx__tcb_factors_of(t, k, &nb);
    amx_quat qa = pure_combine(qm, f.kdm, qp, f.kdp - 1.0f);
    amx_quat qb = pure_combine(qm, 1.0f - f.ksm, qp, -f.ksp);
    b->quat_a[k] = amx_quat_normalize(amx_quat_mul(t->quats[k], amx_quat_exp(qa)));
    b->quat_b[k] = amx_quat_normalize(amx_quat_mul(t->quats[k], amx_quat_exp(qb)));
}

void amx__tcb_quat_compile(amx__track_build *b)
{
    const amx_track *t = b->track;
    compile_rotations(b);
    for (uint32_t k = 0; k < t->key_count; k++) {
        if (t->key_count >= 2) {
            compile_tangent_quats(b, k);
        } else {
            b->quat_a[k] = b->quats[k];
            b->quat_b[k] = b->quats[k];
        }
    }
}

/* ---- TCB: evaluation ---- */

/* Multi-revolution squad from qa to qb = qa rel (rel->angle may be many turns):
 * below a full turn a plain squad; otherwise u = 2 n s (n = angle / 2pi turns)
 * runs a squad into the first half turn, slerps through the middle turns and a
 * squad out of the last half turn. */
static amx_quat squad_rev(const amx_angle_axis *rel, amx_quat qa, amx_quat ta, amx_quat tb, amx_quat qb, float s)
{
    double omega = (double)rel->angle * 0.5;
    if (omega < AMX__MULTI_TURN_HALF_ANGLE)
        return amx_quat_squad(qa, ta, tb, qb, s);
    double turns = omega / 3.14159265358979323846;
    amx_quat half = amx_quat_make(rel->axis.x, rel->axis.y, rel->axis.z, 0.0f);
    amx_quat qa_half = amx_quat_mul(qa, half);
    double u = 2.0 * turns * (double)s;
    if (u < 1.0)
        return amx_quat_squad(qa, ta, qa_half, qa_half, (float)u);
    double v = u - (2.0 * turns - 1.0);
    if (v <= 0.0)
        return amx_quat_slerp_direct(qa, qa_half, (float)fmod(u, 2.0));
    amx_quat qq = quat_negate(amx_quat_mul(qb, half));
    return amx_quat_squad(qq, qq, tb, qb, (float)v);
}

amx_quat amx__tcb_quat_eval(const amx_track *t, const amx__segment *seg)
{
    uint32_t a = seg->a, b = seg->b;
    float s = amx__tcb_ease_apply(&t->ease[a], seg->s);
    if (seg->gap) {
        bool flip = amx_quat_dot(t->quats[b], t->quats[a]) < 0.0f;
        amx_quat qb = flip ? quat_negate(t->quats[b]) : t->quats[b];
        amx_quat tb = flip ? quat_negate(t->quat_b[b]) : t->quat_b[b];
        return amx_quat_squad(t->quats[a], t->quat_a[a], tb, qb, s);
    }
    return squad_rev(&t->rel[b], t->quats[a], t->quat_a[a], t->quat_b[b], t->quats[b], s);
}

/* ---- smooth Bezier ---- */

void amx__smooth_quat_compile(amx__track_build *b)
{
    const amx_track *t = b->track;
    uint32_t n = t->key_count;
    b->quats[0] = t->keys.q[0];
    for (uint32_t k = 1; k < n; k++)
        b->quats[k] = amx_quat_align(t->keys.q[k], b->quats[k - 1]);
    for (uint32_t k = 0; k < n; k++) {
        amx_quat q = b->quats[k];
        if (n < 2) {
            b->quat_a[k] = q;
            continue;
        }
        amx__neighbours nb;
        amx__track_neighbours(t, k, &nb);
        uint32_t prev = nb.has_prev ? nb.prev : nb.next, next = nb.has_next ? nb.next : nb.prev;
        amx_quat inv = amx_quat_inverse(q);
        amx_quat lp = amx_quat_log(amx_quat_mul(inv, amx_quat_align(b->quats[prev], q)));
        amx_quat ln = amx_quat_log(amx_quat_mul(inv, amx_quat_align(b->quats[next], q)));
        amx_quat e = amx_quat_make(-(lp.x + ln.x) * 0.25f, -(lp.y + ln.y) * 0.25f, -(lp.z + ln.z) * 0.25f, 0.0f);
        b->quat_a[k] = amx_quat_normalize(amx_quat_mul(q, amx_quat_exp(e)));
    }
}

amx_quat amx__smooth_quat_eval(const amx_track *t, const amx__segment *seg)
{
    uint32_t a = seg->a, b = seg->b;
    amx_quat qb = t->quats[b], tb = t->quat_a[b];
    if (seg->gap && amx_quat_dot(qb, t->quats[a]) < 0.0f) {
        qb = quat_negate(qb);
        tb = quat_negate(tb);
    }
    return amx_quat_squad(t->quats[a], t->quat_a[a], tb, qb, seg->s);
}
