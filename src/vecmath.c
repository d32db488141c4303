/* Small vector and matrix helpers (see fsa/vecmath.h). */
#include "fsa/vecmath.h"

#include <math.h>

fsa_vec3 fsa_v3(double x, double y, double z)
{
    fsa_vec3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}

fsa_vec3 fsa_v3_add(fsa_vec3 p, fsa_vec3 q) { return fsa_v3(p.x + q.x, p.y + q.y, p.z + q.z); }
fsa_vec3 fsa_v3_sub(fsa_vec3 p, fsa_vec3 q) { return fsa_v3(p.x - q.x, p.y - q.y, p.z - q.z); }
fsa_vec3 fsa_v3_scale(fsa_vec3 p, double k) { return fsa_v3(p.x * k, p.y * k, p.z * k); }
double fsa_v3_dot(fsa_vec3 p, fsa_vec3 q) { return p.x * q.x + p.y * q.y + p.z * q.z; }

fsa_vec3 fsa_v3_cross(fsa_vec3 p, fsa_vec3 q)
{
    return fsa_v3(p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x);
}

double fsa_v3_norm(fsa_vec3 p) { return sqrt(fsa_v3_dot(p, p)); }

fsa_vec3 fsa_v3_unit(fsa_vec3 p)
{
    double n = fsa_v3_norm(p);
    if (!(n > 0.0) || !isfinite(n)) {
        return fsa_v3(0.0, 0.0, 0.0);
    }
    return fsa_v3_scale(p, 1.0 / n);
}

fsa_vec3 fsa_m3_col(const fsa_mat3 *m, int c)
{
    return fsa_v3(m->m[0][c], m->m[1][c], m->m[2][c]);
}

fsa_vec3 fsa_m3_mul_v(const fsa_mat3 *m, fsa_vec3 p)
{
    return fsa_v3(m->m[0][0] * p.x + m->m[0][1] * p.y + m->m[0][2] * p.z,
                  m->m[1][0] * p.x + m->m[1][1] * p.y + m->m[1][2] * p.z,
                  m->m[2][0] * p.x + m->m[2][1] * p.y + m->m[2][2] * p.z);
}

fsa_vec3 fsa_m3_tmul_v(const fsa_mat3 *m, fsa_vec3 p)
{
    return fsa_v3(m->m[0][0] * p.x + m->m[1][0] * p.y + m->m[2][0] * p.z,
                  m->m[0][1] * p.x + m->m[1][1] * p.y + m->m[2][1] * p.z,
                  m->m[0][2] * p.x + m->m[1][2] * p.y + m->m[2][2] * p.z);
}

fsa_mat3 fsa_m3_from_cols(fsa_vec3 c0, fsa_vec3 c1, fsa_vec3 c2)
{
    fsa_mat3 r;
    r.m[0][0] = c0.x; r.m[0][1] = c1.x; r.m[0][2] = c2.x;
    r.m[1][0] = c0.y; r.m[1][1] = c1.y; r.m[1][2] = c2.y;
    r.m[2][0] = c0.z; r.m[2][1] = c1.z; r.m[2][2] = c2.z;
    return r;
}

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

double fsa_v2_cross(fsa_vec2 p, fsa_vec2 q) { return p.a * q.b - p.b * q.a; }
double fsa_v2_dot(fsa_vec2 p, fsa_vec2 q) { return p.a * q.a + p.b * q.b; }
double fsa_v2_norm(fsa_vec2 p) { return sqrt(fsa_v2_dot(p, p)); }
