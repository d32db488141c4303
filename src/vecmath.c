/* Small vector and matrix helpers (see fsa/vecmath.h). The inline ones
 * are defined in the header; these declarations make this file hold their
 * external definitions (C99 6.7.4). */
#include "fsa/vecmath.h"

#include <math.h>

extern fsa_vec3 fsa_v3(double x, double y, double z);
extern fsa_vec3 fsa_v3_add(fsa_vec3 p, fsa_vec3 q);
extern fsa_vec3 fsa_v3_sub(fsa_vec3 p, fsa_vec3 q);
extern fsa_vec3 fsa_v3_scale(fsa_vec3 p, double k);
extern double fsa_v3_dot(fsa_vec3 p, fsa_vec3 q);
extern fsa_vec3 fsa_v3_cross(fsa_vec3 p, fsa_vec3 q);
extern double fsa_v3_norm(fsa_vec3 p);
extern fsa_vec3 fsa_v3_unit(fsa_vec3 p);
extern fsa_vec3 fsa_m3_col(const fsa_mat3 *m, int c);
extern fsa_vec3 fsa_m3_mul_v(const fsa_mat3 *m, fsa_vec3 p);
extern fsa_vec3 fsa_m3_tmul_v(const fsa_mat3 *m, fsa_vec3 p);
extern fsa_mat3 fsa_m3_from_cols(fsa_vec3 c0, fsa_vec3 c1, fsa_vec3 c2);
extern double fsa_v2_cross(fsa_vec2 p, fsa_vec2 q);
extern double fsa_v2_dot(fsa_vec2 p, fsa_vec2 q);
extern double fsa_v2_norm(fsa_vec2 p);

void fsa_m3_euler_zyx(const fsa_mat3 *r, double *roll, double *pitch, double *yaw)
{
    /* R = Rz(yaw) Ry(pitch) Rx(roll): R20 = -sin(pitch). Clamp for safety. */
    double s = -r->m[2][0];
    s = s > 1.0 ? 1.0 : (s < -1.0 ? -1.0 : s);
    *pitch = asin(s);
    *roll = atan2(r->m[2][1], r->m[2][2]);
    *yaw = atan2(r->m[1][0], r->m[0][0]);
}

fsa_mat3 fsa_m3_from_euler_zyx(double roll, double pitch, double yaw)
{
    double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch);
    double cy = cos(yaw), sy = sin(yaw);
    fsa_mat3 r;
    r.m[0][0] = cy * cp; r.m[0][1] = cy * sp * sr - sy * cr; r.m[0][2] = cy * sp * cr + sy * sr;
    r.m[1][0] = sy * cp; r.m[1][1] = sy * sp * sr + cy * cr; r.m[1][2] = sy * sp * cr - cy * sr;
    r.m[2][0] = -sp;     r.m[2][1] = cp * sr;                r.m[2][2] = cp * cr;
    return r;
}
