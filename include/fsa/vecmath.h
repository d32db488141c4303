/**
 * @file vecmath.h
 * @brief Small fixed-size vector and matrix types (SI units by context).
 *
 * Plain structs, passed by value: no allocation, no hidden state. A matrix is
 * row-major, m[r][c]; a rotation's columns are the body axes in world frame.
 *
 * The small helpers are C99 inline definitions: every inner loop of the
 * core (pose solve, plane reduction) calls them, and a call costs more
 * than the arithmetic. vecmath.c holds their external definitions, so each
 * is still an ordinary function of the library (address, ABI, symbol).
 *
 * Errors and cost, for every function here: none can fail (pointer
 * arguments are not checked and must be valid); non-finite inputs give
 * non-finite results as IEEE 754 arithmetic does, except fsa_v3_unit.
 * Each is O(1): a few flops, one sqrt for the norms, a few libm calls
 * for the Euler-angle conversions; no stack beyond its arguments.
 */
#ifndef FSA_VECMATH_H
#define FSA_VECMATH_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fsa_vec2 { double a, b; } fsa_vec2;
typedef struct fsa_vec3 { double x, y, z; } fsa_vec3;
typedef struct fsa_mat3 { double m[3][3]; } fsa_mat3;

/** Standard gravity, m/s^2 (docs/model.md §Frames). */
#define FSA_G0 9.80665

/** The vector (x, y, z) (units the caller's). */
inline fsa_vec3 fsa_v3(double x, double y, double z)
{
    fsa_vec3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}

/** p + q. */
inline fsa_vec3 fsa_v3_add(fsa_vec3 p, fsa_vec3 q) { return fsa_v3(p.x + q.x, p.y + q.y, p.z + q.z); }
/** p - q. */
inline fsa_vec3 fsa_v3_sub(fsa_vec3 p, fsa_vec3 q) { return fsa_v3(p.x - q.x, p.y - q.y, p.z - q.z); }
/** k p. */
inline fsa_vec3 fsa_v3_scale(fsa_vec3 p, double k) { return fsa_v3(p.x * k, p.y * k, p.z * k); }
/** p . q. */
inline double fsa_v3_dot(fsa_vec3 p, fsa_vec3 q) { return p.x * q.x + p.y * q.y + p.z * q.z; }

/** p x q (right-handed). */
inline fsa_vec3 fsa_v3_cross(fsa_vec3 p, fsa_vec3 q)
{
    return fsa_v3(p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x);
}

/** |p| (no scaling against overflow: the core's vectors are of order 1 to 1e9). */
inline double fsa_v3_norm(fsa_vec3 p) { return sqrt(fsa_v3_dot(p, p)); }

/** p/|p|; returns the zero vector when |p| is 0 or not finite. */
inline fsa_vec3 fsa_v3_unit(fsa_vec3 p)
{
    double n = fsa_v3_norm(p);
    if (!(n > 0.0) || !isfinite(n)) {
        return fsa_v3(0.0, 0.0, 0.0);
    }
    return fsa_v3_scale(p, 1.0 / n);
}

/** Column c of m as a vector (c in 0..2, not checked). */
inline fsa_vec3 fsa_m3_col(const fsa_mat3 *m, int c)
{
    return fsa_v3(m->m[0][c], m->m[1][c], m->m[2][c]);
}

/** m * p. */
inline fsa_vec3 fsa_m3_mul_v(const fsa_mat3 *m, fsa_vec3 p)
{
    return fsa_v3(m->m[0][0] * p.x + m->m[0][1] * p.y + m->m[0][2] * p.z,
                  m->m[1][0] * p.x + m->m[1][1] * p.y + m->m[1][2] * p.z,
                  m->m[2][0] * p.x + m->m[2][1] * p.y + m->m[2][2] * p.z);
}

/** m^T * p. */
inline fsa_vec3 fsa_m3_tmul_v(const fsa_mat3 *m, fsa_vec3 p)
{
    return fsa_v3(m->m[0][0] * p.x + m->m[1][0] * p.y + m->m[2][0] * p.z,
                  m->m[0][1] * p.x + m->m[1][1] * p.y + m->m[2][1] * p.z,
                  m->m[0][2] * p.x + m->m[1][2] * p.y + m->m[2][2] * p.z);
}

/** Matrix with the given columns. */
inline fsa_mat3 fsa_m3_from_cols(fsa_vec3 c0, fsa_vec3 c1, fsa_vec3 c2)
{
    fsa_mat3 r;
    r.m[0][0] = c0.x; r.m[0][1] = c1.x; r.m[0][2] = c2.x;
    r.m[1][0] = c0.y; r.m[1][1] = c1.y; r.m[1][2] = c2.y;
    r.m[2][0] = c0.z; r.m[2][1] = c1.z; r.m[2][2] = c2.z;
    return r;
}

/** ZYX Euler angles (rad) of a rotation: R = Rz(yaw) Ry(pitch) Rx(roll);
 *  pitch in [-pi/2, pi/2] (R20 clamped to [-1, 1]), roll and yaw in
 *  [-pi, pi]. One asin and two atan2. */
void fsa_m3_euler_zyx(const fsa_mat3 *r, double *roll, double *pitch, double *yaw);
/** Rotation from ZYX Euler angles (rad). Three sin/cos pairs. */
fsa_mat3 fsa_m3_from_euler_zyx(double roll, double pitch, double yaw);

inline double fsa_v2_cross(fsa_vec2 p, fsa_vec2 q) { return p.a * q.b - p.b * q.a; } /**< p.a q.b - p.b q.a */
/** p . q in 2-D. */
inline double fsa_v2_dot(fsa_vec2 p, fsa_vec2 q) { return p.a * q.a + p.b * q.b; }
/** |p| in 2-D. */
inline double fsa_v2_norm(fsa_vec2 p) { return sqrt(fsa_v2_dot(p, p)); }

#ifdef __cplusplus
}
#endif

#endif /* FSA_VECMATH_H */
