/* Affine 3x4 matrices (column-major, column c is m[3c .. 3c+2], column 3 the
 * translation) and conversions to and from quaternions. */
#include <math.h>

#include "animix/math.h"

/* Element (row r, column c). */
#define M34(mat, r, c) ((mat)->m[3 * (c) + (r)])

amx_mat34 amx_mat34_identity(void)
{
    amx_mat34 out = {{1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f}};
    return out;
}

/* [Ra ta] [Rb tb] = [Ra Rb, Ra tb + ta] */
amx_mat34 amx_mat34_mul(const amx_mat34 *a, const amx_mat34 *b)
{
    amx_mat34 out;
    for (int c = 0; c < 4; c++) {
        for (int r = 0; r < 3; r++) {
            float sum = c == 3 ? M34(a, r, 3) : 0.0f;
            for (int k = 0; k < 3; k++)
                sum += M34(a, r, k) * M34(b, k, c);
            M34(&out, r, c) = sum;
        }
    }
    return out;
}

/* R p + t */
amx_vec3 amx_mat34_transform_point(const amx_mat34 *m, amx_vec3 p)
{
    return amx_vec3_add(amx_mat34_transform_vector(m, p), amx_vec3_make(M34(m, 0, 3), M34(m, 1, 3), M34(m, 2, 3)));
}

/* R v */
amx_vec3 amx_mat34_transform_vector(const amx_mat34 *m, amx_vec3 v)
{
    return amx_vec3_make(M34(m, 0, 0) * v.x + M34(m, 0, 1) * v.y + M34(m, 0, 2) * v.z,
                         M34(m, 1, 0) * v.x + M34(m, 1, 1) * v.y + M34(m, 1, 2) * v.z,
                         M34(m, 2, 0) * v.x + M34(m, 2, 1) * v.y + M34(m, 2, 2) * v.z);
}

/* [R t]^-1 = [R^-1, -R^-1 t] with R^-1 = adj(R) / det(R), in double:
 * adj(R)[r][c] is the cofactor of element (c, r). */
bool amx_mat34_inverse(const amx_mat34 *m, amx_mat34 *out)
{
    double a[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            a[r][c] = (double)M34(m, r, c);
    double cof[3][3]; /* cof[r][c] = (-1)^(r+c) minor(r, c), via cyclic indices */
    for (int r = 0; r < 3; r++) {
        int r1 = (r + 1) % 3, r2 = (r + 2) % 3;
        for (int c = 0; c < 3; c++) {
            int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
            cof[r][c] = a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1];
        }
    }
    double det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
    if (!isfinite(det) || fabs(det) < 1e-20) {
        *out = amx_mat34_identity();
        return false;
    }
    double t[3] = {(double)M34(m, 0, 3), (double)M34(m, 1, 3), (double)M34(m, 2, 3)};
    amx_mat34 inv;
    for (int r = 0; r < 3; r++) {
        double tr = 0.0;
        for (int c = 0; c < 3; c++) {
            double e = cof[c][r] / det;
            M34(&inv, r, c) = (float)e;
            tr -= e * t[c];
        }
        M34(&inv, r, 3) = (float)tr;
    }
    *out = inv;
    return true;
}

/* With s = 2 / |q|^2 (so q need not be unit):
 *   [1 - s(y2 + z2)   s(xy - zw)       s(xz + yw)    ]
 *   [s(xy + zw)       1 - s(x2 + z2)   s(yz - xw)    ]
 *   [s(xz - yw)       s(yz + xw)       1 - s(x2 + y2)] */
amx_mat34 amx_mat34_from_quat(amx_quat q)
{
    double x = (double)q.x, y = (double)q.y, z = (double)q.z, w = (double)q.w;
    double n2 = x * x + y * y + z * z + w * w;
    if (!(n2 > 0.0) || !isfinite(n2))
        return amx_mat34_identity();
    double s = 2.0 / n2;
    amx_mat34 out = amx_mat34_identity();
    M34(&out, 0, 0) = (float)(1.0 - s * (y * y + z * z));
    M34(&out, 0, 1) = (float)(s * (x * y - z * w));
    M34(&out, 0, 2) = (float)(s * (x * z + y * w));
    M34(&out, 1, 0) = (float)(s * (x * y + z * w));
    M34(&out, 1, 1) = (float)(1.0 - s * (x * x + z * z));
    M34(&out, 1, 2) = (float)(s * (y * z - x * w));
    M34(&out, 2, 0) = (float)(s * (x * z - y * w));
    M34(&out, 2, 1) = (float)(s * (y * z + x * w));
    M34(&out, 2, 2) = (float)(1.0 - s * (x * x + y * y));
    return out;
}

amx_mat34 amx_mat34_from_euler(amx_vec3 angles, amx_euler_order order)
{
    return amx_mat34_from_quat(amx_quat_from_euler(angles, order));
}

amx_mat34 amx_mat34_translation(amx_vec3 t)
{
    amx_mat34 out = amx_mat34_identity();
    M34(&out, 0, 3) = t.x;
    M34(&out, 1, 3) = t.y;
    M34(&out, 2, 3) = t.z;
    return out;
}

amx_mat34 amx_mat34_scaling(amx_vec3 s)
{
    amx_mat34 out = amx_mat34_identity();
    M34(&out, 0, 0) = s.x;
    M34(&out, 1, 1) = s.y;
    M34(&out, 2, 2) = s.z;
    return out;
}

/* T R S = [R diag(s), t]: column c of R scaled by s_c. */
amx_mat34 amx_mat34_from_trs(amx_vec3 t, amx_quat q, amx_vec3 s)
{
    amx_mat34 out = amx_mat34_from_quat(q);
    const float scale[3] = {s.x, s.y, s.z};
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < 3; r++)
            M34(&out, r, c) *= scale[c];
    M34(&out, 0, 3) = t.x;
    M34(&out, 1, 3) = t.y;
    M34(&out, 2, 3) = t.z;
    return out;
}

/* ---- quaternion of the orthonormalised 3x3 part ---- */

typedef struct dvec3 {
    double v[3];
} dvec3;

static double dvec3_dot(dvec3 a, dvec3 b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }

static dvec3 dvec3_cross(dvec3 a, dvec3 b)
{
    dvec3 r = {{a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2],
                a.v[0] * b.v[1] - a.v[1] * b.v[0]}};
    return r;
}

/* a - k b */
static dvec3 dvec3_sub_scaled(dvec3 a, dvec3 b, double k)
{
    dvec3 r = {{a.v[0] - k * b.v[0], a.v[1] - k * b.v[1], a.v[2] - k * b.v[2]}};
    return r;
}

/* *out = a / |a|; false when |a| <= min_len or not finite. */
static bool dvec3_unit(dvec3 a, double min_len, dvec3 *out)
{
    double len = sqrt(dvec3_dot(a, a));
    if (!(len > min_len) || !isfinite(len))
        return false;
    dvec3 r = {{a.v[0] / len, a.v[1] / len, a.v[2] / len}};
    *out = r;
    return true;
}

/* Relative size below which a column is treated as zero or dependent. */
#define ORTHO_REL_EPS 1e-7

/* Gram-Schmidt on columns i < j, the third column completing a right-handed
 * basis: e_i = unit(c_i), e_j = unit(c_j - (c_j.e_i) e_i), e_k = cyclic cross. */
static bool orthonormal_from_columns(const dvec3 col[3], int i, int j, double scale, dvec3 basis[3])
{
    int k = 3 - i - j;
    if (!dvec3_unit(col[i], ORTHO_REL_EPS * scale, &basis[i]))
        return false;
    dvec3 rest = dvec3_sub_scaled(col[j], basis[i], dvec3_dot(col[j], basis[i]));
    if (!dvec3_unit(rest, ORTHO_REL_EPS * scale, &basis[j]))
        return false;
    /* e_2 = e_0 x e_1, e_0 = e_1 x e_2, e_1 = e_2 x e_0 */
    basis[k] = j - i == 1 ? dvec3_cross(basis[i], basis[j]) : dvec3_cross(basis[j], basis[i]);
    return true;
}

/* Shepperd: from the largest of 4w^2 = 1 + tr, 4x^2 = 1 + 2 r00 - tr, ... (each
 * >= 1 for the largest, so no cancellation), the others from off-diagonal sums
 * and differences. r[row][col] must be a rotation. */
static amx_quat quat_from_rotation(double r[3][3])
{
    double tr = r[0][0] + r[1][1] + r[2][2];
    double x, y, z, w;
    if (tr >= r[0][0] && tr >= r[1][1] && tr >= r[2][2]) {
        double s = 2.0 * sqrt(1.0 + tr); /* 4w */
        w = 0.25 * s;
        x = (r[2][1] - r[1][2]) / s;
        y = (r[0][2] - r[2][0]) / s;
        z = (r[1][0] - r[0][1]) / s;
    } else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
        double s = 2.0 * sqrt(1.0 + 2.0 * r[0][0] - tr); /* 4x */
        x = 0.25 * s;
        w = (r[2][1] - r[1][2]) / s;
        y = (r[0][1] + r[1][0]) / s;
        z = (r[0][2] + r[2][0]) / s;
    } else if (r[1][1] >= r[2][2]) {
        double s = 2.0 * sqrt(1.0 + 2.0 * r[1][1] - tr); /* 4y */
        y = 0.25 * s;
        w = (r[0][2] - r[2][0]) / s;
        x = (r[0][1] + r[1][0]) / s;
        z = (r[1][2] + r[2][1]) / s;
    } else {
        double s = 2.0 * sqrt(1.0 + 2.0 * r[2][2] - tr); /* 4z */
        z = 0.25 * s;
        w = (r[1][0] - r[0][1]) / s;
        x = (r[0][2] + r[2][0]) / s;
        y = (r[1][2] + r[2][1]) / s;
    }
    double len = sqrt(x * x + y * y + z * z + w * w);
    return amx_quat_make((float)(x / len), (float)(y / len), (float)(z / len), (float)(w / len));
}

/* Column pairs tried in turn, so one zero, dependent or non-finite column still
 * leaves a defined rotation; rank < 2 gives the identity. */
amx_quat amx_quat_from_mat34(const amx_mat34 *m)
{
    static const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    dvec3 col[3];
    double scale = 0.0;
    for (int c = 0; c < 3; c++) {
        for (int r = 0; r < 3; r++)
            col[c].v[r] = (double)M34(m, r, c);
        double len = sqrt(dvec3_dot(col[c], col[c]));
        if (isfinite(len) && len > scale)
            scale = len;
    }
    if (!(scale > 0.0))
        return amx_quat_identity();
    dvec3 basis[3];
    for (int p = 0; p < 3; p++) {
        if (orthonormal_from_columns(col, pairs[p][0], pairs[p][1], scale, basis)) {
            double r[3][3];
            for (int c = 0; c < 3; c++)
                for (int row = 0; row < 3; row++)
                    r[row][c] = basis[c].v[row];
            return quat_from_rotation(r);
        }
    }
    return amx_quat_identity();
}

amx_mat44 amx_mat44_from_mat34(const amx_mat34 *m)
{
    amx_mat44 out;
    for (int c = 0; c < 4; c++) {
        for (int r = 0; r < 3; r++)
            out.m[4 * c + r] = M34(m, r, c);
        out.m[4 * c + 3] = c == 3 ? 1.0f : 0.0f;
    }
    return out;
}

bool amx_mat34_near(const amx_mat34 *a, const amx_mat34 *b, float eps)
{
    for (int i = 0; i < 12; i++)
        if (!(fabsf(a->m[i] - b->m[i]) <= eps))
            return false;
    return true;
}
