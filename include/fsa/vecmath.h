/**
 * @file vecmath.h
 * @brief Small fixed-size vector and matrix types (SI units by context).
 *
 * Plain structs, passed by value: no allocation, no hidden state. A matrix is
 * row-major, m[r][c]; a rotation's columns are the body axes in world frame.
 */
#ifndef FSA_VECMATH_H
#define FSA_VECMATH_H

typedef struct fsa_vec2 { double a, b; } fsa_vec2;
typedef struct fsa_vec3 { double x, y, z; } fsa_vec3;
typedef struct fsa_mat3 { double m[3][3]; } fsa_mat3;

/** Standard gravity, m/s^2 (MODEL.md "Frames and symbols"). */
#define FSA_G0 9.80665

fsa_vec3 fsa_v3(double x, double y, double z);
fsa_vec3 fsa_v3_add(fsa_vec3 p, fsa_vec3 q);
fsa_vec3 fsa_v3_sub(fsa_vec3 p, fsa_vec3 q);
fsa_vec3 fsa_v3_scale(fsa_vec3 p, double k);
double fsa_v3_dot(fsa_vec3 p, fsa_vec3 q);
fsa_vec3 fsa_v3_cross(fsa_vec3 p, fsa_vec3 q);
double fsa_v3_norm(fsa_vec3 p);
/** p/|p|; returns the zero vector when |p| is 0 or not finite. */
fsa_vec3 fsa_v3_unit(fsa_vec3 p);
/** Column c of m as a vector (c in 0..2). */
fsa_vec3 fsa_m3_col(const fsa_mat3 *m, int c);
/** m * p. */
fsa_vec3 fsa_m3_mul_v(const fsa_mat3 *m, fsa_vec3 p);
/** m^T * p. */
fsa_vec3 fsa_m3_tmul_v(const fsa_mat3 *m, fsa_vec3 p);
/** Matrix with the given columns. */
fsa_mat3 fsa_m3_from_cols(fsa_vec3 c0, fsa_vec3 c1, fsa_vec3 c2);
/** ZYX Euler angles (rad) of a rotation: R = Rz(yaw) Ry(pitch) Rx(roll). */
void fsa_m3_euler_zyx(const fsa_mat3 *r, double *roll, double *pitch, double *yaw);
/** Rotation from ZYX Euler angles (rad). */
fsa_mat3 fsa_m3_from_euler_zyx(double roll, double pitch, double yaw);

double fsa_v2_cross(fsa_vec2 p, fsa_vec2 q); /**< p.a q.b - p.b q.a */
double fsa_v2_dot(fsa_vec2 p, fsa_vec2 q);
double fsa_v2_norm(fsa_vec2 p);

#endif /* FSA_VECMATH_H */
