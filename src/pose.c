/* Pose on terrain: the three-contact fixed point of MODEL.md "Vehicle"
 * (the paper's inverse kinematics, eqs. 6-10, without wheel radius). */
#include "fsa/pose.h"

#include <math.h>
#include <stddef.h>

/* Smallest n.z accepted: a contact plane steeper than ~89.4 deg is vertical
 * for our purposes (the vehicle cannot stand on it and R is ill-defined). */
#define MIN_NORMAL_Z 1e-2

fsa_status fsa_pose_on_plane(const fsa_vehicle *v, fsa_vec3 p0, fsa_vec3 n, double x_m,
                             double y_m, double psi_rad, fsa_pose *out)
{
    fsa_vec3 heading, ex, ey;
    double zc;
    int w;
    if (v == NULL || out == NULL || !isfinite(x_m) || !isfinite(y_m) || !isfinite(psi_rad)) {
        return FSA_E_ARG;
    }
    n = fsa_v3_unit(n);
    if (!(n.z > MIN_NORMAL_Z)) {
        return FSA_E_DEGENERATE;
    }
    /* e_x: in the contact plane and in the vertical plane of the heading,
     * so that its horizontal projection points along psi (paper eq. 10). */
    heading = fsa_v3(cos(psi_rad), sin(psi_rad), 0.0);
    heading.z = -(heading.x * n.x + heading.y * n.y) / n.z;
    ex = fsa_v3_unit(heading);
    ey = fsa_v3_cross(n, ex);
    out->R = fsa_m3_from_cols(ex, ey, n);
    /* CG at height h above the plane, straight above the ground track. */
    zc = p0.z + (v->cg_height_m - (x_m - p0.x) * n.x - (y_m - p0.y) * n.y) / n.z;
    out->c = fsa_v3(x_m, y_m, zc);
    for (w = 0; w < FSA_WHEELS; ++w) {
        out->contact[w] = fsa_v3_add(out->c, fsa_m3_mul_v(&out->R, fsa_vehicle_contact_body(v, w)));
        out->normal[w] = n;
    }
    return FSA_OK;
}

/* Terrain point under each contact's horizontal position. */
static fsa_status ground_points(const fsa_terrain *t, const fsa_pose *p, fsa_vec3 g[FSA_WHEELS])
{
    int w;
    for (w = 0; w < FSA_WHEELS; ++w) {
        double z;
        fsa_status st = fsa_terrain_height(t, p->contact[w].x, p->contact[w].y, &z, NULL, NULL);
        if (st != FSA_OK) {
            return st;
        }
        g[w] = fsa_v3(p->contact[w].x, p->contact[w].y, z);
    }
    return FSA_OK;
}

static double max_move(const fsa_pose *a, const fsa_pose *b)
{
    double m = 0.0;
    int w;
    for (w = 0; w < FSA_WHEELS; ++w) {
        double d = fsa_v3_norm(fsa_v3_sub(a->contact[w], b->contact[w]));
        m = d > m ? d : m;
    }
    return m;
}

fsa_status fsa_pose_solve(const fsa_terrain *t, const fsa_vehicle *v, double x_m, double y_m,
                          double psi_rad, double tol_m, fsa_pose *out)
{
    fsa_pose next;
    fsa_vec3 g[FSA_WHEELS];
    fsa_status st;
    double z0;
    int it, w;
    if (t == NULL || v == NULL || out == NULL || !(tol_m > 0.0)) {
        return FSA_E_ARG;
    }
    st = fsa_terrain_height(t, x_m, y_m, &z0, NULL, NULL);
    if (st != FSA_OK) {
        return st;
    }
    st = fsa_pose_on_plane(v, fsa_v3(x_m, y_m, z0), fsa_v3(0.0, 0.0, 1.0), x_m, y_m, psi_rad, out);
    for (it = 1; st == FSA_OK && it <= FSA_POSE_MAX_ITER; ++it) {
        st = ground_points(t, out, g);
        if (st != FSA_OK) {
            break;
        }
        /* Plane through F, RL, RR: (RL - F) x (RR - F) points up. */
        st = fsa_pose_on_plane(v, g[FSA_WHEEL_F],
                               fsa_v3_cross(fsa_v3_sub(g[FSA_WHEEL_RL], g[FSA_WHEEL_F]),
                                            fsa_v3_sub(g[FSA_WHEEL_RR], g[FSA_WHEEL_F])),
                               x_m, y_m, psi_rad, &next);
        if (st != FSA_OK) {
            break;
        }
        next.iterations = it;
        if (max_move(out, &next) < tol_m) {
            *out = next;
            for (w = 0; w < FSA_WHEELS && st == FSA_OK; ++w) {
                st = fsa_terrain_normal(t, out->contact[w].x, out->contact[w].y, &out->normal[w]);
            }
            return st;
        }
        *out = next;
    }
    return st != FSA_OK ? st : FSA_E_NO_CONVERGENCE;
}
