// Model predictions for fsa-bumpsim's tip and slide scenes: see
// scene_models.h.
#include "scene_models.h"

#include <cmath>
#include <initializer_list>

extern "C" {
#include "fsa/exact3d.h"
#include "fsa/fsa.h"
#include "fsa/polygon.h"
#include "fsa/pose.h"
}

namespace scene_models {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A point standing on the plane through the origin with upward normal n,
// CG ground track (x, y), heading psi, path derivatives t, k (world) and
// W_s (body), W_ss = 0 (docs/model.md §Frames).
bool plane_point(const fsa_vehicle &v, const fsa_vec3 &n, double x, double y, double psi,
                 const fsa_vec3 &t, const fsa_vec3 &k, const fsa_vec3 &w_s, fsa_path_point *pt)
{
    *pt = fsa_path_point();
    pt->x_m = x;
    pt->y_m = y;
    pt->psi_rad = psi;
    pt->t = t;
    pt->k = k;
    pt->w_s = w_s;
    pt->status = FSA_OK;
    return fsa_pose_on_plane(&v, fsa_v3(0, 0, 0), n, x, y, psi, &pt->pose) == FSA_OK;
}

// The FSA polygons of both models at one point (the exact one with the
// circumscribed 4-pyramid, the friction box of the simulation).
struct Fsas {
    fsa_point_result quasi;
    fsa_x3_result exact;
};

bool eval_both(const fsa_vehicle &v, const fsa_path_point &pt, Fsas *out)
{
    static fsa_x3_work work;  // 9 KiB: off the stack
    fsa_x3_options o = fsa_x3_options_default();
    o.pyramid = FSA_X3_CIRCUMSCRIBED;
    o.sides = 4;
    fsa_x3_problem p;
    return fsa_eval_point(&v, &pt, nullptr, &out->quasi) == FSA_OK &&
           fsa_x3_build_tricycle(&v, &pt, &p) == FSA_OK &&
           fsa_x3_eval(&p, &o, &work, &out->exact) == FSA_OK && out->exact.converged;
}

// The sdd range on the line sd^2 = x as (braking -sdd_min, sdd_max);
// false if the line misses the polygon.
bool sdd_range_at(const fsa_polygon &poly, double x, double *braking, double *accel)
{
    double lo = 0.0, hi = 0.0;
    if (!fsa_polygon_u_range_at(&poly, x, 1e-9, &lo, &hi)) {
        return false;
    }
    *braking = -lo;
    *accel = hi;
    return true;
}

bool slope_point(const fsa_vehicle &v, double slope_rad, fsa_path_point *pt)
{
    const fsa_vec3 zero = fsa_v3(0, 0, 0);
    return plane_point(v, fsa_v3(0, -std::sin(slope_rad), std::cos(slope_rad)), 0, 0, 0,
                       fsa_v3(1, 0, 0), zero, zero, pt);
}

}  // namespace

fsa_vehicle core_vehicle(const bumpsim::Vehicle &v)
{
    fsa_vehicle c = fsa_vehicle_default();
    c.mass_kg = v.mass;
    c.wheelbase_m = v.wheelbase;
    c.track_m = v.track;
    c.cg_behind_front_m = v.cg_behind_front;
    c.cg_height_m = v.cg_height;
    c.ixx_kgm2 = v.ixx;
    c.iyy_kgm2 = v.iyy;
    c.izz_kgm2 = v.izz;
    c.mu_x = v.mu_x;
    c.mu_y = v.mu_y;
    c.v_max_mps = v.v_max;
    return c;
}

Prediction circle_v_const(const fsa_vehicle &v, double rho_m, double heading_offset_rad)
{
    // At (rho, 0) heading north around the origin: t north, k towards the
    // centre, W_s the yaw rate per metre about the body's up axis.
    const fsa_vec3 up = fsa_v3(0, 0, 1), t = fsa_v3(0, 1, 0), k = fsa_v3(-1.0 / rho_m, 0, 0);
    const fsa_vec3 w_s = fsa_v3(0, 0, 1.0 / rho_m);
    Prediction r;
    fsa_path_point pt, slip;
    Fsas f, g;
    r.ok = plane_point(v, up, rho_m, 0, 0.5 * kPi, t, k, w_s, &pt) && eval_both(v, pt, &f) &&
           plane_point(v, up, rho_m, 0, 0.5 * kPi - heading_offset_rad, t, k, w_s, &slip) &&
           eval_both(v, slip, &g);
    if (r.ok) {
        r.quasi3d = f.quasi.m.v_const_mps;
        r.exact3d = f.exact.m.v_const_mps;
        r.exact3d_sim = g.exact.m.v_const_mps;
    }
    return r;
}

SlopePrediction slope_limits(const fsa_vehicle &v, double slope_rad, double v_mps)
{
    SlopePrediction r;
    fsa_path_point pt;
    Fsas f;
    const double x = v_mps * v_mps;
    const bool ok = slope_point(v, slope_rad, &pt) && eval_both(v, pt, &f) &&
                    sdd_range_at(f.quasi.total, x, &r.braking.quasi3d, &r.accelerating.quasi3d) &&
                    sdd_range_at(f.exact.poly, x, &r.braking.exact3d, &r.accelerating.exact3d);
    if (ok) {
        r.ssm.quasi3d = f.quasi.m.ssm_mps2;
        r.ssm.exact3d = f.exact.m.ssm_mps2;
    }
    for (Prediction *p : {&r.braking, &r.accelerating, &r.ssm}) {
        p->exact3d_sim = p->exact3d;
        p->ok = ok;
    }
    return r;
}

}  // namespace scene_models
