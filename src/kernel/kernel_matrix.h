/* TRS -> matrix and parent x local kernels (internal, not installed): the
 * local-to-model arithmetic of the pose path (float, scalar and 4-wide) and
 * of the compressed clips' error measure (double).
 *
 * Contract: matrices are amx_mat34 layout, column-major 3x4 (column c is
 * m[3c .. 3c+2], column 3 the translation); a local matrix is
 *   L = T(pos) T(pivot) R(q) S(scale) T(-pivot)
 * (skeleton.h's formula; the no-inherit-scale variant is amx__bone_model).
 * Each function performs its operations in the order written in its comment
 * (-ffp-contract=off), and the 4-wide kernels lane by lane the same as the
 * scalar ones: bit-identical (tests/test_pose.c). No approximation: the
 * error is the rounding of those operations only (float kernels: a few ulp
 * per element and per level of the hierarchy; double kernels: double
 * rounding). Pure functions. */
#ifndef AMX_KERNEL_MATRIX_H
#define AMX_KERNEL_MATRIX_H

#include <string.h>

#include "kernel/kernel_dquat.h"
#include "kernel/kernel_simd.h"

/* The local matrix of (t, q, s) with pivot p, in float. R from q scaled by
 * k = 2 / |q|^2 (a non-unit q is normalised without a square root; zero q:
 * k = 0, R = I): xx = k x x, xy = k x y, ..., wz = k w z;
 * column 0 = (1 - yy - zz, xy + wz, xz - wy) s.x, column 1 = (xy - wz,
 * 1 - xx - zz, yz + wx) s.y, column 2 = (xz + wy, yz - wx, 1 - xx - yy) s.z;
 * translation t, plus p - (RS) p (row by row, (m0 p.x + m3 p.y) + m6 p.z)
 * when p is not zero. */
static inline void amx__kernel_local_matrix(amx_quat q, amx_vec3 s, amx_vec3 t, amx_vec3 p, amx_mat34 *out)
{
    float n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    float k = n2 > 0.0f ? 2.0f / n2 : 0.0f;
    float xx = k * q.x * q.x, yy = k * q.y * q.y, zz = k * q.z * q.z;
    float xy = k * q.x * q.y, xz = k * q.x * q.z, yz = k * q.y * q.z;
    float wx = k * q.w * q.x, wy = k * q.w * q.y, wz = k * q.w * q.z;
    float *m = out->m;
    m[0] = (1.0f - yy - zz) * s.x, m[1] = (xy + wz) * s.x, m[2] = (xz - wy) * s.x;
    m[3] = (xy - wz) * s.y, m[4] = (1.0f - xx - zz) * s.y, m[5] = (yz + wx) * s.y;
    m[6] = (xz + wy) * s.z, m[7] = (yz - wx) * s.z, m[8] = (1.0f - xx - yy) * s.z;
    m[9] = t.x, m[10] = t.y, m[11] = t.z;
    if (p.x != 0.0f || p.y != 0.0f || p.z != 0.0f) {
        m[9] += p.x - (m[0] * p.x + m[3] * p.y + m[6] * p.z);
        m[10] += p.y - (m[1] * p.x + m[4] * p.y + m[7] * p.z);
        m[11] += p.z - (m[2] * p.x + m[5] * p.y + m[8] * p.z);
    }
}

/* out = a b (parent x local), in float: element (r, c) = ((a_r0 b_0c +
 * a_r1 b_1c) + a_r2 b_2c), + a_r3 for the translation column. out must not
 * be a or b. (amx_mat34_mul adds the translation first: another rounding.) */
static inline void amx__kernel_mat34_mul(const amx_mat34 *a, const amx_mat34 *b, amx_mat34 *out)
{
    for (int c = 0; c < 4; c++) {
        const float *bc = &b->m[3 * c];
        for (int r = 0; r < 3; r++) {
            float v = a->m[r] * bc[0] + a->m[3 + r] * bc[1] + a->m[6 + r] * bc[2];
            out->m[3 * c + r] = c == 3 ? v + a->m[9 + r] : v;
        }
    }
}

#if AMX__SIMD
/* The rotation-scale part of the local matrices of 4 bones (q, s: 4 entries
 * each), structure of arrays: loc[4 e + lane] = amx__kernel_local_matrix's
 * m[e], e < 9, of that lane, with the same operations in the same order. */
static inline void amx__kernel_local_rs4(const amx_quat *q, const amx_vec3 *s, float *loc)
{
    amx__v4 x, y, z, w, sx, sy, sz;
    amx__v4_load_quat4(q, &x, &y, &z, &w);
    amx__v4_load_vec3x4(s, &sx, &sy, &sz);
    amx__v4 n2 = amx__v4_dot4(x, y, z, w, x, y, z, w);
    amx__v4 zero = amx__v4_zero(), one = amx__v4_set1(1.0f);
    /* n2 > 0 ? 2 / n2 : 0 */
    amx__v4 k = amx__v4_and(amx__v4_div(amx__v4_set1(2.0f), n2), amx__v4_gt(n2, zero));
    amx__v4 kx = amx__v4_mul(k, x), ky = amx__v4_mul(k, y), kz = amx__v4_mul(k, z), kw = amx__v4_mul(k, w);
    amx__v4 xx = amx__v4_mul(kx, x), yy = amx__v4_mul(ky, y), zz = amx__v4_mul(kz, z);
    amx__v4 xy = amx__v4_mul(kx, y), xz = amx__v4_mul(kx, z), yz = amx__v4_mul(ky, z);
    amx__v4 wx = amx__v4_mul(kw, x), wy = amx__v4_mul(kw, y), wz = amx__v4_mul(kw, z);
    amx__v4_storeu(loc + 0, amx__v4_mul(amx__v4_sub(amx__v4_sub(one, yy), zz), sx));
    amx__v4_storeu(loc + 4, amx__v4_mul(amx__v4_add(xy, wz), sx));
    amx__v4_storeu(loc + 8, amx__v4_mul(amx__v4_sub(xz, wy), sx));
    amx__v4_storeu(loc + 12, amx__v4_mul(amx__v4_sub(xy, wz), sy));
    amx__v4_storeu(loc + 16, amx__v4_mul(amx__v4_sub(amx__v4_sub(one, xx), zz), sy));
    amx__v4_storeu(loc + 20, amx__v4_mul(amx__v4_add(yz, wx), sy));
    amx__v4_storeu(loc + 24, amx__v4_mul(amx__v4_add(xz, wy), sz));
    amx__v4_storeu(loc + 28, amx__v4_mul(amx__v4_sub(yz, wx), sz));
    amx__v4_storeu(loc + 32, amx__v4_mul(amx__v4_sub(amx__v4_sub(one, xx), yy), sz));
}

/* A matrix as 4 columns in registers (lanes 0-2; lane 3 is not used). */
typedef struct amx__v4_cols {
    amx__v4 c0, c1, c2, c3;
} amx__v4_cols;

/* One product column: ((a0 b0 + a1 b1) + a2 b2), b0..b2 broadcast from memory. */
static inline amx__v4 amx__kernel_column4(amx__v4_cols a, const float *b0, const float *b1, const float *b2)
{
    return amx__v4_add(amx__v4_add(amx__v4_mul(a.c0, amx__v4_load1(b0)), amx__v4_mul(a.c1, amx__v4_load1(b1))),
                       amx__v4_mul(a.c2, amx__v4_load1(b2)));
}

/* Parent x local with the local's rotation-scale elements in SoA lane `lane`
 * of loc (amx__kernel_local_rs4) and its translation t: the columns of
 * amx__kernel_mat34_mul (bit-identical). */
static inline amx__v4_cols amx__kernel_product4(amx__v4_cols a, const float *loc, uint32_t lane, const float *t)
{
    const float *m = loc + lane;
    amx__v4_cols r;
    r.c0 = amx__kernel_column4(a, m, m + 4, m + 8);
    r.c1 = amx__kernel_column4(a, m + 12, m + 16, m + 20);
    r.c2 = amx__kernel_column4(a, m + 24, m + 28, m + 32);
    r.c3 = amx__v4_add(amx__kernel_column4(a, t, t + 1, t + 2), a.c3);
    return r;
}
#endif

/* ---- double precision ---- */

/* r = a b for 3x4 column-major matrices in double, element (r, c) as
 * amx__kernel_mat34_mul; r may be a or b. */
static inline void amx__kernel_dmat34_mul(const double *a, const double *b, double *r)
{
    double out[12];
    for (int c = 0; c < 4; c++)
        for (int row = 0; row < 3; row++) {
            double v = a[row] * b[3 * c] + a[3 + row] * b[3 * c + 1] + a[6 + row] * b[3 * c + 2];
            out[3 * c + row] = c == 3 ? v + a[9 + row] : v;
        }
    memcpy(r, out, sizeof out);
}

/* The local matrix of (pos, unit q, s) with pivot piv into l[12], in double:
 * R = [1 - 2 (y y + z z), 2 (x y + w z), 2 (x z - w y) | 2 (x y - w z),
 * 1 - 2 (x x + z z), 2 (y z + w x) | 2 (x z + w y), 2 (y z - w x),
 * 1 - 2 (x x + y y)], column c scaled by s[c], translation
 * pos + piv - (RS) piv. */
static inline void amx__kernel_dlocal_matrix(const double pos[3], amx__dquat q, const double s[3],
                                             const double piv[3], double l[12])
{
    double x = q.x, y = q.y, z = q.z, w = q.w;
    double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
                   2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
                   2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
    for (int c = 0; c < 3; c++)
        for (int row = 0; row < 3; row++)
            l[3 * c + row] = r[3 * c + row] * s[c];
    for (int row = 0; row < 3; row++)
        l[9 + row] = pos[row] + piv[row] - (l[row] * piv[0] + l[3 + row] * piv[1] + l[6 + row] * piv[2]);
}

#endif /* AMX_KERNEL_MATRIX_H */
