/* The tracking tolerance (fsa_geom_bounds.k_course_m1, the governor's
 * path_curvature_tol; docs/model.md §Tracking tolerance): the CG's course
 * may curve by dk more or less than the path's horizontal curvature, i.e.
 * the curvature vector moves by s dk n_h, |s| <= 1, n_h = unit(up x t).
 *
 *  - Closed forms on the level circle of radius rho, where n_h is the
 *    body's y axis: with tolerance dk the steady limits are those of
 *    curvature 1/rho + dk (docs/model.md §Closed forms, case 2; the exact
 *    tricycle's tip about F-RR, test_exact3d_box.c's formula with the box
 *    on the lateral component alone):
 *      quasi-3D roll DSM  sqrt(g0 min(mu_y, T/2h) / (1/rho + dk)),
 *      quasi-3D yaw v_const sqrt(mu_y g0 / (1/rho + dk)),
 *      exact tricycle v_const sqrt((T a g0 / 2L) / (h (1/rho + dk))).
 *  - Zero tolerance: the map's box alone, bit for bit (fsa_geom_k_half
 *    returns k_m1 itself; a box with only zeros is no box).
 *  - The box holds the tolerance's worst case: on random tilted planes
 *    the tolerant FSA (quasi-3D total, exact tricycle by corners and by
 *    the reserve) is inside the unboxed FSA of the same point whose
 *    curvature is moved by s dk n_h, s in [-1, 1] (the ends and samples),
 *    also on top of a map box; and inside the FSA without the tolerance.
 *  - fsa_geom_k_half against its definition: the share along n_h is all
 *    of dk, across it none, a vertical tangent takes all of it. */
#include "support.h"
#include "points.h"

#include <string.h>

#include "fsa/exact3d.h"
#include "fsa/fsa.h"

#define G0 FSA_G0
#define TOL 1e-6

static fsa_x3_work work;
static const fsa_vec3 UP = {0.0, 0.0, 1.0};
static const fsa_vec3 ZERO = {0.0, 0.0, 0.0};

static fsa_geom_bounds course_box(double k_map, double dk)
{
    fsa_geom_bounds b;
    memset(&b, 0, sizeof b);
    b.k_m1 = k_map;
    b.k_course_m1 = dk;
    return b;
}

/* Level circle of CG radius 1/kappa turning left, at (1/kappa, 0) heading
 * north: t = (0, 1, 0), k = (-kappa, 0, 0), W_s = (0, 0, kappa) body. */
static fsa_path_point circle_point(const fsa_vehicle *v, double kappa)
{
    return point_on_plane(v, UP, 1.0 / kappa, 0, M_PI / 2, fsa_v3(0, 1, 0),
                          fsa_v3(-kappa, 0, 0), fsa_v3(0, 0, kappa), ZERO);
}


static fsa_point_result eval_q3(const fsa_vehicle *v, const fsa_path_point *pt,
                                const fsa_geom_bounds *b)
{
    fsa_point_result r;
    fsa_options o = fsa_options_default();
    if (b != NULL) {
        o.bounds = *b;
    }
    assert_int_equal(fsa_eval_point(v, pt, &o, &r), FSA_OK);
    return r;
}

static fsa_polygon total_q3(const fsa_vehicle *v, const fsa_path_point *pt, const fsa_geom_bounds *b)
{
    fsa_polygon p;
    fsa_options o = fsa_options_default();
    if (b != NULL) {
        o.bounds = *b;
    }
    assert_int_equal(fsa_eval_point_total(v, pt, &o, &p, NULL), FSA_OK);
    return p;
}

static fsa_x3_result eval_x3(const fsa_x3_problem *p, const fsa_geom_bounds *b, fsa_x3_box_method m)
{
    fsa_x3_result r;
    fsa_x3_options o = fsa_x3_options_default();
    o.box = m;
    assert_int_equal(fsa_x3_eval_boxed(p, b, &o, &work, &r), FSA_OK);
    return r;
}

static const double DK[4] = {0.01, 0.03, 0.065, 0.1};

/* ---- Closed forms ------------------------------------------------------ */

static void check_q3_circle(const fsa_vehicle *v, double rho)
{
    double t2h = v->track_m / (2.0 * v->cg_height_m), mroll = v->mu_y < t2h ? v->mu_y : t2h;
    fsa_path_point pt = circle_point(v, 1.0 / rho);
    int i;
    for (i = 0; i < 4; ++i) {
        fsa_geom_bounds b = course_box(0.0, DK[i]);
        fsa_point_result r = eval_q3(v, &pt, &b);
        double kap = 1.0 / rho + DK[i];
        double roll = sqrt(G0 * mroll / kap), yaw = sqrt(v->mu_y * G0 / kap);
        print_message("TRACK | quasi3d circle rho %.0f, h %.2f | dk %.3f | roll DSM %.9f (want "
                      "%.9f) | yaw v_const %.9f (want %.9f) | untolerant roll %.6f\n",
                      rho, v->cg_height_m, DK[i], r.plane[FSA_PLANE_ROLL].m.dsm_mps, roll,
                      r.plane[FSA_PLANE_YAW].m.v_const_mps, yaw, sqrt(G0 * mroll * rho));
        assert_close_rel(r.plane[FSA_PLANE_ROLL].m.dsm_mps, roll, 1e-9, 1.0);
        assert_close_rel(r.plane[FSA_PLANE_YAW].m.v_const_mps, yaw, 1e-9, 1.0);
        assert_true(r.m.v_const_mps <= yaw * (1.0 + 1e-9));
    }
}

static void test_q3_level_circle(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    (void)state;
    check_q3_circle(&v, 8.0);  /* sliding limited: mu_y < T / 2h */
    v.cg_height_m = 1.0;        /* tip limited: T / 2h = 0.6 < mu_y */
    v.mu_y = 0.9;
    check_q3_circle(&v, 8.0);
    v.v_max_mps = 20.0; /* the 20 m circle's limits lie above the default 10 m/s */
    check_q3_circle(&v, 20.0);
}

static void test_x3_level_circle(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double rho = 8.0;
    double L = v.wheelbase_m, a = v.cg_behind_front_m, T = v.track_m, h = v.cg_height_m;
    fsa_path_point pt = circle_point(&v, 1.0 / rho);
    fsa_x3_problem p;
    int i;
    (void)state;
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    for (i = 0; i < 4; ++i) {
        fsa_geom_bounds b = course_box(0.0, DK[i]);
        fsa_x3_result rc = eval_x3(&p, &b, FSA_X3_BOX_CORNERS);
        fsa_x3_result rr = eval_x3(&p, &b, FSA_X3_BOX_RESERVE);
        double want = sqrt((T * a * G0 / (2.0 * L)) / (h * (1.0 / rho + DK[i])));
        print_message("TRACK | exact tricycle circle rho 8 | dk %.3f | v_const corners %.9f "
                      "reserve %.6f want %.9f | untolerant %.6f\n",
                      DK[i], rc.m.v_const_mps, rr.m.v_const_mps, want,
                      sqrt(rho * G0 * a * T / (2.0 * h * L)));
        assert_true(rc.converged);
        assert_close_abs(rc.m.v_const_mps, want, 1e-6);
        assert_true(rr.m.v_const_mps <= want + 1e-9);
        assert_true(rr.m.v_const_mps >= 0.85 * want);
    }
}

/* ---- Zero tolerance ---------------------------------------------------- */

static void test_zero_tolerance_identical(void **state)
{
    uint64_t seed = 0x7a11e5eedULL;
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = circle_point(&v, 0.125);
    fsa_geom_bounds zero = course_box(0.0, 0.0), map = course_box(0.02, 0.0);
    fsa_options o = fsa_options_default();
    fsa_polygon a, b;
    int i;
    (void)state;
    assert_true(fsa_geom_bounds_empty(&zero));
    o.bounds = zero;
    assert_null(fsa_options_bounds(&o));
    o.bounds.k_course_m1 = 0.01; /* a tolerance alone is a box */
    assert_false(fsa_geom_bounds_empty(&o.bounds));
    assert_non_null(fsa_options_bounds(&o));
    for (i = 0; i < 100; ++i) {
        fsa_vec3 e = fsa_v3_unit(fsa_v3(test_uniform(&seed) - 0.5, test_uniform(&seed) - 0.5,
                                        test_uniform(&seed) - 0.5));
        fsa_vec3 t = fsa_v3_unit(fsa_v3(test_uniform(&seed) - 0.5, test_uniform(&seed) - 0.5,
                                        test_uniform(&seed) - 0.5));
        double k = fsa_geom_k_half(&map, e, t, UP);
        assert_memory_equal(&k, &map.k_m1, sizeof k);
    }
    a = total_q3(&v, &pt, NULL);
    b = total_q3(&v, &pt, &zero);
    assert_int_equal(a.n, b.n);
    assert_memory_equal(a.u, b.u, sizeof(double) * (size_t)a.n);
    assert_memory_equal(a.x, b.x, sizeof(double) * (size_t)a.n);
}

static void test_k_half_definition(void **state)
{
    fsa_geom_bounds b = course_box(0.01, 0.05);
    fsa_vec3 t = fsa_v3_unit(fsa_v3(3.0, 4.0, 1.0));
    fsa_vec3 nh = fsa_v3(-0.8, 0.6, 0.0); /* unit(up x t) by hand */
    (void)state;
    assert_close_abs(fsa_geom_k_half(&b, nh, t, UP), 0.06, 1e-15);
    assert_close_abs(fsa_geom_k_half(&b, fsa_v3_scale(nh, -1.0), t, fsa_v3(0, 0, -9.81)), 0.06, 1e-15);
    assert_close_abs(fsa_geom_k_half(&b, UP, t, UP), 0.01, 1e-15);
    assert_close_abs(fsa_geom_k_half(&b, fsa_v3_unit(fsa_v3(0.6, 0.8, 0.0)), t, UP), 0.01, 1e-15);
    /* 45 deg between e and n_h: half of sqrt(2) of dk */
    assert_close_abs(fsa_geom_k_half(&b, fsa_v3_unit(fsa_v3(-0.8, 0.6, 1.0)), t, UP),
                     0.01 + 0.05 / sqrt(2.0), 1e-15);
    assert_close_abs(fsa_geom_k_half(&b, nh, UP, UP), 0.06, 1e-15); /* vertical: all of it */
}

/* ---- The worst case inside the box ------------------------------------ */

/* A random point on a plane tilted up to 0.35 rad, heading psi, the
 * tangent in the plane, random k, W_s, W_ss. */
static fsa_path_point random_point(uint64_t *seed, const fsa_vehicle *v)
{
    double tilt = 0.35 * test_uniform(seed), az = 2.0 * M_PI * test_uniform(seed);
    double psi = 2.0 * M_PI * test_uniform(seed);
    fsa_vec3 n = fsa_v3(sin(tilt) * cos(az), sin(tilt) * sin(az), cos(tilt));
    fsa_vec3 d = fsa_v3(cos(psi), sin(psi), 0.0);
    fsa_vec3 t = fsa_v3_unit(fsa_v3(d.x, d.y, -(n.x * d.x + n.y * d.y) / n.z));
    fsa_vec3 k = fsa_v3(0.1 * (test_uniform(seed) - 0.5), 0.1 * (test_uniform(seed) - 0.5),
                        0.1 * (test_uniform(seed) - 0.5));
    k = fsa_v3_sub(k, fsa_v3_scale(t, fsa_v3_dot(k, t))); /* normal to t */
    return point_on_plane(v, n, 0, 0, psi, t, k,
                          fsa_v3(0.02 * (test_uniform(seed) - 0.5), 0.02 * (test_uniform(seed) - 0.5),
                                 0.1 * (test_uniform(seed) - 0.5)),
                          fsa_v3(0.01 * (test_uniform(seed) - 0.5), 0.01 * (test_uniform(seed) - 0.5),
                                 0.01 * (test_uniform(seed) - 0.5)));
}

static void test_worst_case_inside(void **state)
{
    static const double S[5] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    uint64_t seed = 0x5eedc0deULL;
    fsa_vehicle v = fsa_vehicle_default();
    int trial, nonempty_q3 = 0, nonempty_x3 = 0;
    (void)state;
    for (trial = 0; trial < 40; ++trial) {
        fsa_path_point pt = random_point(&seed, &v);
        double dk = 0.1 * test_uniform(&seed), kmap = trial % 2 ? 0.01 * test_uniform(&seed) : 0.0;
        fsa_geom_bounds b = course_box(kmap, dk), bmap = course_box(kmap, 0.0);
        fsa_vec3 nh = fsa_v3_unit(fsa_v3_cross(UP, pt.t));
        fsa_polygon tol = total_q3(&v, &pt, &b), none = total_q3(&v, &pt, &bmap);
        fsa_x3_problem p;
        fsa_x3_result xc, xr, x0;
        int s;
        assert_polygon_inside(&tol, &none, TOL);
        assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
        xc = eval_x3(&p, &b, FSA_X3_BOX_CORNERS);
        xr = eval_x3(&p, &b, FSA_X3_BOX_RESERVE);
        x0 = eval_x3(&p, &bmap, FSA_X3_BOX_CORNERS);
        assert_polygon_inside(&xc.poly, &x0.poly, TOL);
        assert_polygon_inside(&xr.poly, &xc.poly, TOL);
        nonempty_q3 += tol.n > 0;
        nonempty_x3 += xc.poly.n > 0;
        for (s = 0; s < 5; ++s) {
            /* the course curving by S[s] dk off the path's (unboxed but for
             * the map's box, which both share) */
            fsa_path_point q = pt;
            fsa_x3_problem qx = p;
            fsa_polygon tq;
            fsa_x3_result rq;
            q.k = fsa_v3_add(pt.k, fsa_v3_scale(nh, S[s] * dk));
            tq = total_q3(&v, &q, &bmap);
            assert_polygon_inside(&tol, &tq, TOL);
            qx.k = fsa_m3_tmul_v(&pt.pose.R, q.k);
            rq = eval_x3(&qx, &bmap, FSA_X3_BOX_CORNERS);
            assert_polygon_inside(&xc.poly, &rq.poly, TOL);
        }
    }
    print_message("TRACK | random tilted points: %d / 40 quasi-3D, %d / 40 exact non-empty\n",
                  nonempty_q3, nonempty_x3);
    assert_true(nonempty_q3 >= 30 && nonempty_x3 >= 30); /* the inclusions were tested */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_q3_level_circle),
        cmocka_unit_test(test_x3_level_circle),
        cmocka_unit_test(test_zero_tolerance_identical),
        cmocka_unit_test(test_k_half_definition),
        cmocka_unit_test(test_worst_case_inside),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
