/* 3-component float vectors. Lengths are accumulated in double so that large
 * components do not overflow and tiny ones do not underflow when squared. */
#include <math.h>

#include "animix/math.h"

amx_vec3 amx_vec3_make(float x, float y, float z)
{
    amx_vec3 v = {x, y, z};
    return v;
}

amx_vec3 amx_vec3_add(amx_vec3 a, amx_vec3 b) { return amx_vec3_make(a.x + b.x, a.y + b.y, a.z + b.z); }

amx_vec3 amx_vec3_sub(amx_vec3 a, amx_vec3 b) { return amx_vec3_make(a.x - b.x, a.y - b.y, a.z - b.z); }

amx_vec3 amx_vec3_scale(amx_vec3 a, float s) { return amx_vec3_make(a.x * s, a.y * s, a.z * s); }

amx_vec3 amx_vec3_mul(amx_vec3 a, amx_vec3 b) { return amx_vec3_make(a.x * b.x, a.y * b.y, a.z * b.z); }

float amx_vec3_dot(amx_vec3 a, amx_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/* a x b = (ay bz - az by, az bx - ax bz, ax by - ay bx) */
amx_vec3 amx_vec3_cross(amx_vec3 a, amx_vec3 b)
{
    return amx_vec3_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

static double vec3_length_d(amx_vec3 a)
{
    double x = (double)a.x, y = (double)a.y, z = (double)a.z;
    return sqrt(x * x + y * y + z * z);
}

float amx_vec3_length(amx_vec3 a) { return (float)vec3_length_d(a); }

amx_vec3 amx_vec3_normalize(amx_vec3 a)
{
    double len = vec3_length_d(a);
    if (!(len > 0.0) || !isfinite(len))
        return amx_vec3_make(0.0f, 0.0f, 0.0f);
    return amx_vec3_make((float)((double)a.x / len), (float)((double)a.y / len),
                         (float)((double)a.z / len));
}

amx_vec3 amx_vec3_lerp(amx_vec3 a, amx_vec3 b, float t)
{
    return amx_vec3_make(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t);
}
