/* animix/math.h - vectors, quaternions, Euler angles and affine matrices.
 *
 * Conventions
 * - Column vectors: p' = M * p; the first transformation applied is the
 *   rightmost factor. Matrices are stored column-major.
 * - Quaternions are (x, y, z, w) with w the scalar part, Hamilton product;
 *   a * b as rotations applies b first, then a. Right-handed rotations.
 * - Angles are radians.
 * - Euler order "ABC" means R = R_A(a) * R_B(b) * R_C(c): C is applied to the
 *   point first. The angles are always stored by axis (x, y, z), whatever the
 *   order.
 *
 * Robustness contract: every function that returns a rotation returns a unit
 * quaternion for every finite input, including zero, non-unit, nearly equal and
 * nearly antipodal ones (a zero quaternion counts as the identity). The purely
 * algebraic operations (make, mul, conjugate, inverse) do not normalise.
 * Pure functions: thread-safe, no allocation, no global state. */
#ifndef AMX_MATH_H
#define AMX_MATH_H

#include "api.h"

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

#define AMX_PI 3.14159265358979323846f

typedef struct amx_vec3 {
    float x, y, z;
} amx_vec3;

typedef struct amx_quat {
    float x, y, z, w;
} amx_quat;

/* Affine 3x4 matrix, column-major: column c is m[3c .. 3c+2]; columns 0-2 are
 * the images of the X, Y, Z axes, column 3 the translation. */
typedef struct amx_mat34 {
    float m[12];
} amx_mat34;

/* 4x4 matrix, column-major: element (row r, column c) is m[4c + r]. */
typedef struct amx_mat44 {
    float m[16];
} amx_mat44;

typedef enum amx_euler_order {
    AMX_EULER_ORDER_XYZ,
    AMX_EULER_ORDER_XZY,
    AMX_EULER_ORDER_YXZ,
    AMX_EULER_ORDER_YZX,
    AMX_EULER_ORDER_ZXY,
    AMX_EULER_ORDER_ZYX,
    AMX_EULER_ORDER_COUNT
} amx_euler_order;

/* ---- vec3 ---- */
AMX_API amx_vec3 amx_vec3_make(float x, float y, float z);
AMX_API amx_vec3 amx_vec3_add(amx_vec3 a, amx_vec3 b);
AMX_API amx_vec3 amx_vec3_sub(amx_vec3 a, amx_vec3 b);
AMX_API amx_vec3 amx_vec3_scale(amx_vec3 a, float s);
AMX_API amx_vec3 amx_vec3_mul(amx_vec3 a, amx_vec3 b); /* component-wise */
AMX_API float amx_vec3_dot(amx_vec3 a, amx_vec3 b);
AMX_API amx_vec3 amx_vec3_cross(amx_vec3 a, amx_vec3 b);
AMX_API float amx_vec3_length(amx_vec3 a);
/* a / |a|; the zero vector stays zero. */
AMX_API amx_vec3 amx_vec3_normalize(amx_vec3 a);
/* a + (b - a) * t */
AMX_API amx_vec3 amx_vec3_lerp(amx_vec3 a, amx_vec3 b, float t);

/* ---- quaternions ---- */
AMX_API amx_quat amx_quat_identity(void);
AMX_API amx_quat amx_quat_make(float x, float y, float z, float w);
/* Hamilton product a * b (not normalised). */
AMX_API amx_quat amx_quat_mul(amx_quat a, amx_quat b);
AMX_API amx_quat amx_quat_conjugate(amx_quat q);
/* conj(q) / |q|^2; the zero quaternion gives the identity. */
AMX_API amx_quat amx_quat_inverse(amx_quat q);
AMX_API float amx_quat_dot(amx_quat a, amx_quat b);
AMX_API float amx_quat_length(amx_quat q);
/* q / |q|; zero (or non-finite length) gives the identity. */
AMX_API amx_quat amx_quat_normalize(amx_quat q);
/* q, or -q when dot(q, ref) < 0: the same rotation in ref's hemisphere. */
AMX_API amx_quat amx_quat_align(amx_quat q, amx_quat ref);
/* Rotation of angle radians about axis (normalised here; zero axis gives the identity). */
AMX_API amx_quat amx_quat_from_angle_axis(amx_vec3 axis, float angle);
/* Unit axis and angle in [0, pi] of normalize(q); the identity gives axis (1,0,0), angle 0. */
AMX_API void amx_quat_to_angle_axis(amx_quat q, amx_vec3 *axis, float *angle);
/* Rotates v by normalize(q). */
AMX_API amx_vec3 amx_quat_rotate(amx_quat q, amx_vec3 v);

/* Spherical interpolation along the shortest arc between normalize(a) and
 * normalize(b): t = 0 gives a, t = 1 gives b or -b (same rotation). Always a
 * unit quaternion; stable for nearly equal and nearly antipodal inputs. */
AMX_API amx_quat amx_quat_slerp(amx_quat a, amx_quat b, float t);
/* Normalised linear interpolation along the shortest arc (cheaper, not constant speed). */
AMX_API amx_quat amx_quat_nlerp(amx_quat a, amx_quat b, float t);
/* Spherical interpolation from a to b without hemisphere correction: follows the
 * arc from a to b as given (the long one when dot(a, b) < 0). Unit result.
 * t outside [0, 1] extrapolates along the same great circle. */
AMX_API amx_quat amx_quat_slerp_direct(amx_quat a, amx_quat b, float t);
/* Spherical quadrangle interpolation:
 * squad(q0, a0, a1, q1, t) = slerp_direct(slerp_direct(q0, q1, t), slerp_direct(a0, a1, t), 2t(1 - t)).
 * Unit result. */
AMX_API amx_quat amx_quat_squad(amx_quat q0, amx_quat a0, amx_quat a1, amx_quat q1, float t);
/* Logarithm of normalize(q) = (u sin h, cos h): (u h, 0) = (axis * angle / 2, 0)
 * with h = atan2(|xyz|, w) in [0, pi] (equal to acos(w), without acos's loss of
 * precision near w = +-1). |xyz| < 1e-6 gives zero, so exp(log(q)) == q except
 * for q within 1e-6 of -1, which gives the identity (the same rotation). */
AMX_API amx_quat amx_quat_log(amx_quat q);
/* Exponential of a pure quaternion (v, 0): (v/|v| sin|v|, cos|v|); |v| < 1e-6 gives
 * the identity. The w of the argument is ignored. */
AMX_API amx_quat amx_quat_exp(amx_quat q);

/* Rotation from Euler angles (by axis, radians) composed in the given order.
 * An invalid order gives the identity (and zero angles for to_euler). */
AMX_API amx_quat amx_quat_from_euler(amx_vec3 angles, amx_euler_order order);
/* Euler angles (by axis) of normalize(q) for the order: the first and last angles
 * in (-pi, pi], the middle one in [-pi/2, pi/2]. At the gimbal lock (middle angle
 * +-pi/2, detected as cos(middle) < 1e-9) the last angle is set to 0.
 * from_euler(to_euler(q)) == +-q. */
AMX_API amx_vec3 amx_quat_to_euler(amx_quat q, amx_euler_order order);
/* "XYZ", "XZY", ... ; NULL for an invalid value. */
AMX_API const char *amx_euler_order_name(amx_euler_order order);

/* ---- matrices ---- */
AMX_API amx_mat34 amx_mat34_identity(void);
/* a * b: applies b, then a. */
AMX_API amx_mat34 amx_mat34_mul(const amx_mat34 *a, const amx_mat34 *b);
AMX_API amx_vec3 amx_mat34_transform_point(const amx_mat34 *m, amx_vec3 p);
AMX_API amx_vec3 amx_mat34_transform_vector(const amx_mat34 *m, amx_vec3 v);
/* Inverse of an affine matrix. Returns false (and *out = identity) when the 3x3
 * part is singular (|det| < 1e-20 or not finite). */
AMX_API bool amx_mat34_inverse(const amx_mat34 *m, amx_mat34 *out);
/* Rotation matrix of q (normalised first, so a non-unit q never shears). */
AMX_API amx_mat34 amx_mat34_from_quat(amx_quat q);
/* Rotation matrix of Euler angles in the given order. */
AMX_API amx_mat34 amx_mat34_from_euler(amx_vec3 angles, amx_euler_order order);
AMX_API amx_mat34 amx_mat34_translation(amx_vec3 t);
AMX_API amx_mat34 amx_mat34_scaling(amx_vec3 s);
/* T(t) * R(q) * S(s) */
AMX_API amx_mat34 amx_mat34_from_trs(amx_vec3 t, amx_quat q, amx_vec3 s);
/* Unit rotation of the orthonormalised 3x3 part (for a rotation matrix: exact inverse
 * of from_quat up to sign). Gram-Schmidt on columns X, Y with Z = X x Y, so scale
 * and shear are removed and a mirror is dropped; if X or Y is zero or they are
 * parallel, the next pair (X, Z) then (Y, Z) is used; a non-finite column counts
 * as zero; rank < 2 gives the identity. */
AMX_API amx_quat amx_quat_from_mat34(const amx_mat34 *m);
AMX_API amx_mat44 amx_mat44_from_mat34(const amx_mat34 *m);
/* True when every element differs by at most eps. */
AMX_API bool amx_mat34_near(const amx_mat34 *a, const amx_mat34 *b, float eps);

#ifdef __cplusplus
}
#endif

#endif /* AMX_MATH_H */
