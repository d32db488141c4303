/* The exact 3-D FSA (fsa/exact3d.h) and its LP solver (fsa/lp.h).
 *
 *  - LP: small problems with known optima (inequalities, equalities, free
 *    and bounded variables), infeasible, unbounded, Beale's cycling
 *    example, warm starts against cold solves, argument errors.
 *  - Closed forms of the exact model (expected values from geometry,
 *    never from the code):
 *      tricycle on a level circle: tips about the edge F-RR (left turn),
 *        v = sqrt(rho g0 a T / (2 h L)) (6.263 m/s for the default vehicle
 *        at rho = 8 m; quasi-3D 7.41);
 *      four wheels, mu = 2, level circle: the rear-track roll limit
 *        sqrt(g0 rho T / (2 h)), equal to the quasi-3D roll DSM;
 *      flat straight ground: docs/model.md §Closed forms, case 1, sdd in
 *        [-g0 min(mu_x, a/h), g0 min(mu_x, b/h)];
 *      side slope gamma along the contour: braking tips about F-RR,
 *        SSM = g0 cos(gamma) (a - 2 L h tan(gamma) / T) / h (3.34 m/s^2 at
 *        20 deg; quasi-3D 7.37).
 *  - Orderings inscribed-4 <= inscribed-8 <= circumscribed-8 <=
 *    circumscribed-4 (support values, DSM, SSM).
 *  - Empty FSA, degenerate normals, arguments, the four-wheel terrain
 *    route, and the cost per point (printed, not asserted).
 * The brute-force comparison is tests/test_exact3d_brute.cpp. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "support.h"
#include "points.h"

#include <time.h>

#include "fsa/exact3d.h"
#include "fsa/model.h"
#include "fsa/fsa.h"
#include "fsa/lp.h"

#define G0 FSA_G0
#define EXACT 1e-6
#define DIRS 64

static double dmin(double a, double b) { return a < b ? a : b; }

/* fsa_lp_solve / fsa_lp_reoptimize that must accept their input: what
 * the LP found. */
static fsa_lp_result solve(fsa_lp *lp)
{
    fsa_lp_result r = (fsa_lp_result)99;
    assert_int_equal(fsa_lp_solve(lp, &r), FSA_OK);
    return r;
}

static fsa_lp_result reopt(fsa_lp *lp, const double *c)
{
    fsa_lp_result r = (fsa_lp_result)99;
    assert_int_equal(fsa_lp_reoptimize(lp, c, &r), FSA_OK);
    return r;
}

/* ---- LP ---------------------------------------------------------------- */

static void test_lp_inequalities(void **state)
{
    /* max x + y, x + 2y <= 4, 3x + y <= 6, x, y >= 0: (1.6, 1.2), 2.8. */
    fsa_lp lp;
    (void)state;
    assert_int_equal(fsa_lp_setup(&lp, 2, 0, 2), FSA_OK);
    lp.a[0][0] = 1; lp.a[0][1] = 2; lp.b[0] = 4;
    lp.a[1][0] = 3; lp.a[1][1] = 1; lp.b[1] = 6;
    lp.c[0] = lp.c[1] = 1;
    assert_int_equal(solve(&lp), FSA_LP_OPTIMAL);
    assert_close_abs(lp.z[0], 1.6, 1e-12);
    assert_close_abs(lp.z[1], 1.2, 1e-12);
    assert_close_abs(lp.obj, 2.8, 1e-12);
    /* Warm start: max x alone, then min y (max -y). */
    {
        double c1[2] = {1, 0}, c2[2] = {0, -1};
        assert_int_equal(reopt(&lp, c1), FSA_LP_OPTIMAL);
        assert_close_abs(lp.obj, 2.0, 1e-12);
        assert_int_equal(reopt(&lp, c2), FSA_LP_OPTIMAL);
        assert_close_abs(lp.obj, 0.0, 1e-12);
    }
}

static void test_lp_equalities_free_bounded(void **state)
{
    /* max z0: z0 + z1 = 3, z1 - z2 = 1, z0 <= 10, z1 free, 0 <= z2 <= 5:
     * z0 = 3 - z1 = 2 - z2, best 2 at z2 = 0. min z0 (max -z0): -2 at z2 = 5. */
    fsa_lp lp;
    double c[3] = {-1, 0, 0};
    (void)state;
    assert_int_equal(fsa_lp_setup(&lp, 3, 2, 0), FSA_OK);
    lp.a[0][0] = 1; lp.a[0][1] = 1; lp.b[0] = 3;
    lp.a[1][1] = 1; lp.a[1][2] = -1; lp.b[1] = 1;
    lp.lo[0] = -INFINITY; lp.hi[0] = 10;
    lp.lo[1] = -INFINITY; lp.hi[1] = INFINITY;
    lp.hi[2] = 5;
    lp.c[0] = 1;
    assert_int_equal(solve(&lp), FSA_LP_OPTIMAL);
    assert_close_abs(lp.z[0], 2.0, 1e-12);
    assert_close_abs(lp.z[1], 1.0, 1e-12);
    assert_close_abs(lp.z[2], 0.0, 1e-12);
    assert_int_equal(reopt(&lp, c), FSA_LP_OPTIMAL);
    assert_close_abs(lp.z[0], -3.0, 1e-12);
    assert_close_abs(lp.z[2], 5.0, 1e-12);
}

static void test_lp_infeasible_unbounded(void **state)
{
    fsa_lp lp;
    (void)state;
    /* z0 + z1 = -1, z >= 0. */
    assert_int_equal(fsa_lp_setup(&lp, 2, 1, 0), FSA_OK);
    lp.a[0][0] = lp.a[0][1] = 1;
    lp.b[0] = -1;
    assert_int_equal(solve(&lp), FSA_LP_INFEASIBLE);
    {
        fsa_lp_result r = (fsa_lp_result)99;
        assert_int_equal(fsa_lp_reoptimize(&lp, NULL, &r), FSA_E_ARG); /* no feasible basis */
        assert_int_equal(r, 99);
    }
    /* max z0: z0 - z1 <= 1, z >= 0. */
    assert_int_equal(fsa_lp_setup(&lp, 2, 0, 1), FSA_OK);
    lp.a[0][0] = 1; lp.a[0][1] = -1; lp.b[0] = 1;
    lp.c[0] = 1;
    assert_int_equal(solve(&lp), FSA_LP_UNBOUNDED);
    /* Redundant equalities: z0 + z1 = 1 twice, max z0 = 1. */
    assert_int_equal(fsa_lp_setup(&lp, 2, 2, 0), FSA_OK);
    lp.a[0][0] = lp.a[0][1] = lp.a[1][0] = lp.a[1][1] = 1;
    lp.b[0] = lp.b[1] = 1;
    lp.c[0] = 1;
    assert_int_equal(solve(&lp), FSA_LP_OPTIMAL);
    assert_close_abs(lp.obj, 1.0, 1e-12);
}

static void test_lp_beale_cycling(void **state)
{
    /* Beale (1955): Dantzig's rule with the textbook tie-break cycles.
     * max 3/4 z0 - 20 z1 + 1/2 z2 - 6 z3 subject to
     * 1/4 z0 - 8 z1 - z2 + 9 z3 <= 0, 1/2 z0 - 12 z1 - 1/2 z2 + 3 z3 <= 0,
     * z2 <= 1; optimum 5/4 at (1, 0, 1, 0) (dual y = (0, 3/2, 5/4)). */
    static const double a[3][4] = {{0.25, -8, -1, 9}, {0.5, -12, -0.5, 3}, {0, 0, 1, 0}};
    static const double c[4] = {0.75, -20, 0.5, -6};
    fsa_lp lp;
    int i, j;
    (void)state;
    assert_int_equal(fsa_lp_setup(&lp, 4, 0, 3), FSA_OK);
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 4; ++j) {
            lp.a[i][j] = a[i][j];
        }
    }
    lp.b[2] = 1;
    for (j = 0; j < 4; ++j) {
        lp.c[j] = c[j];
    }
    assert_int_equal(solve(&lp), FSA_LP_OPTIMAL);
    assert_close_abs(lp.obj, 1.25, 1e-12);
    assert_close_abs(lp.z[0], 1.0, 1e-12);
    assert_close_abs(lp.z[2], 1.0, 1e-12);
    print_message("LP | Beale's example | optimum 1.25 in %d steps\n", lp.iterations);
}

/* The inequality problem of test_lp_inequalities, set up afresh. */
static void lp_small(fsa_lp *lp)
{
    assert_int_equal(fsa_lp_setup(lp, 2, 0, 2), FSA_OK);
    lp->a[0][0] = 1; lp->a[0][1] = 2; lp->b[0] = 4;
    lp->a[1][0] = 3; lp->a[1][1] = 1; lp->b[1] = 6;
    lp->c[0] = lp->c[1] = 1;
}

/* fsa_lp_solve refuses lp as it stands: FSA_E_ARG, *result untouched. */
static void expect_solve_refused(fsa_lp *lp)
{
    fsa_lp_result r = (fsa_lp_result)99;
    assert_int_equal(fsa_lp_solve(lp, &r), FSA_E_ARG);
    assert_int_equal(r, 99);
}

/* Every error path of lp.h returns the code its header documents (always
 * FSA_E_ARG, with *result and the arc untouched), and the results are
 * results: an LP out of steps is FSA_OK with FSA_LP_ITER_LIMIT. */
static void test_lp_args(void **state)
{
    fsa_lp lp;
    fsa_lp_result r;
    double d0[2] = {1.0, 0.0}, cw[2] = {7.0, 7.0}, ccw[2] = {7.0, 7.0};
    (void)state;
    assert_int_equal(fsa_lp_setup(NULL, 2, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_lp_setup(&lp, 0, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_lp_setup(&lp, FSA_LP_MAX_VARS + 1, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_lp_setup(&lp, 2, FSA_LP_MAX_ROWS, 1), FSA_E_ARG);
    assert_int_equal(fsa_lp_setup(&lp, 2, -1, 0), FSA_E_ARG);
    assert_int_equal(fsa_lp_setup(&lp, 2, 0, -1), FSA_E_ARG);
    assert_int_equal(fsa_lp_setup(&lp, 2, 1, 0), FSA_OK);
    lp.lo[0] = 2;
    lp.hi[0] = 1;
    expect_solve_refused(&lp); /* lo > hi */
    lp.lo[0] = 0;
    lp.a[0][1] = NAN;
    expect_solve_refused(&lp); /* non-finite data */
    lp.a[0][1] = 0;
    lp.b[0] = INFINITY;
    expect_solve_refused(&lp);
    lp.b[0] = 0;
    lp.c[1] = NAN;
    expect_solve_refused(&lp);
    lp.c[1] = 0;
    lp.lo[1] = INFINITY; /* a bound infinite on its wrong side */
    lp.hi[1] = INFINITY;
    expect_solve_refused(&lp);
    lp.lo[1] = 0;
    lp.max_iter = -1;
    expect_solve_refused(&lp);
    lp.max_iter = FSA_LP_DEFAULT_MAX_ITER;
    lp.tol_pivot = 0.0;
    expect_solve_refused(&lp);
    assert_int_equal(fsa_lp_solve(NULL, &r), FSA_E_ARG);
    lp_small(&lp);
    assert_int_equal(fsa_lp_solve(&lp, NULL), FSA_E_ARG);
    /* Refused calls consumed nothing: the same lp still solves. */
    assert_int_equal(solve(&lp), FSA_LP_OPTIMAL);
    assert_close_abs(lp.obj, 2.8, 1e-12);
    assert_int_equal(fsa_lp_reoptimize(NULL, NULL, &r), FSA_E_ARG);
    assert_int_equal(fsa_lp_reoptimize(&lp, NULL, NULL), FSA_E_ARG);
    {
        double bad[2] = {1.0, NAN};
        r = (fsa_lp_result)99;
        assert_int_equal(fsa_lp_reoptimize(&lp, bad, &r), FSA_E_ARG);
        assert_int_equal(r, 99);
    }
    /* fsa_lp_objective_arc: NULLs, indices outside 0..n-1 or equal. */
    assert_int_equal(fsa_lp_objective_arc(NULL, 0, 1, d0, cw, ccw), FSA_E_ARG);
    assert_int_equal(fsa_lp_objective_arc(&lp, 0, 1, NULL, cw, ccw), FSA_E_ARG);
    assert_int_equal(fsa_lp_objective_arc(&lp, 0, 1, d0, NULL, ccw), FSA_E_ARG);
    assert_int_equal(fsa_lp_objective_arc(&lp, 0, 1, d0, cw, NULL), FSA_E_ARG);
    assert_int_equal(fsa_lp_objective_arc(&lp, -1, 1, d0, cw, ccw), FSA_E_ARG);
    assert_int_equal(fsa_lp_objective_arc(&lp, 0, 2, d0, cw, ccw), FSA_E_ARG);
    assert_int_equal(fsa_lp_objective_arc(&lp, 1, 1, d0, cw, ccw), FSA_E_ARG);
    assert_true(cw[0] == 7.0 && cw[1] == 7.0 && ccw[0] == 7.0 && ccw[1] == 7.0);
    /* With the optimum of max x + y at (1.6, 1.2): the arc is OK. */
    assert_int_equal(reopt(&lp, (const double[2]){1.0, 1.0}), FSA_LP_OPTIMAL);
    d0[0] = d0[1] = sqrt(0.5);
    assert_int_equal(fsa_lp_objective_arc(&lp, 0, 1, d0, cw, ccw), FSA_OK);
    /* The vertex (1.6, 1.2) is optimal between the normals of its two
     * edges: (3, 1) and (1, 2), normalised; the arc runs cw -> ccw. */
    assert_close_abs(cw[0], 3.0 / sqrt(10.0), 1e-9);
    assert_close_abs(cw[1], 1.0 / sqrt(10.0), 1e-9);
    assert_close_abs(ccw[0], 1.0 / sqrt(5.0), 1e-9);
    assert_close_abs(ccw[1], 2.0 / sqrt(5.0), 1e-9);
    /* Out of steps is a result: max_iter = 0 from scratch. */
    lp_small(&lp);
    lp.max_iter = 0;
    assert_int_equal(solve(&lp), FSA_LP_ITER_LIMIT);
    assert_int_equal(lp.iterations, 0);
    /* No feasible basis after it (phase 1 did not finish): arc and
     * reoptimize refuse. */
    r = (fsa_lp_result)99;
    assert_int_equal(fsa_lp_reoptimize(&lp, NULL, &r), FSA_E_ARG);
    assert_int_equal(r, 99);
    assert_int_equal(fsa_lp_objective_arc(&lp, 0, 1, d0, cw, ccw), FSA_E_ARG);
    /* One step short of the optimum (it takes 2 pivots from the slacks). */
    lp_small(&lp);
    lp.max_iter = 1;
    assert_int_equal(solve(&lp), FSA_LP_ITER_LIMIT);
    assert_int_equal(lp.iterations, 1);
}

/* ---- Scenes ------------------------------------------------------------ */

static const fsa_vec3 ZERO = {0.0, 0.0, 0.0};
static const fsa_vec3 UP = {0.0, 0.0, 1.0};

/* Level circle of CG radius rho, turning left, at (rho, 0) heading north. */
static fsa_path_point circle_point(const fsa_vehicle *v, double rho)
{
    return point_on_plane(v, UP, rho, 0, M_PI / 2, fsa_v3(0, 1, 0), fsa_v3(-1.0 / rho, 0, 0),
                       fsa_v3(0, 0, 1.0 / rho), ZERO);
}

/* Along the contour of a side slope gamma, heading east, ground rising to
 * the north (the vehicle's left): it falls to the right. */
static fsa_path_point side_slope_point(const fsa_vehicle *v, double gamma)
{
    return point_on_plane(v, fsa_v3(0, -sin(gamma), cos(gamma)), 0, 0, 0, fsa_v3(1, 0, 0), ZERO,
                       ZERO, ZERO);
}

static fsa_path_point straight_point(const fsa_vehicle *v)
{
    return point_on_plane(v, UP, 0, 0, 0, fsa_v3(1, 0, 0), ZERO, ZERO, ZERO);
}

static fsa_x3_options opts(fsa_x3_pyramid pyr, int sides)
{
    fsa_x3_options o = fsa_x3_options_default();
    o.pyramid = pyr;
    o.sides = sides;
    return o;
}

/* The exact FSA of pt: tricycle (four = 0) or four wheels on pt's plane. */
static fsa_x3_result eval_x3(const fsa_vehicle *v, const fsa_path_point *pt, int four,
                             const fsa_x3_options *o)
{
    static fsa_x3_work w;
    fsa_x3_problem p;
    fsa_x3_result r;
    if (four) {
        assert_int_equal(fsa_x3_build_four(v, pt, NULL, &p), FSA_OK);
    } else {
        assert_int_equal(fsa_x3_build_tricycle(v, pt, &p), FSA_OK);
    }
    assert_int_equal(fsa_x3_eval(&p, o, &w, &r), FSA_OK);
    assert_true(r.converged && r.gap <= o->tol);
    return r;
}

/* The quasi-3D FSA of the same point (default options). */
static fsa_point_result eval_q3(const fsa_vehicle *v, const fsa_path_point *pt)
{
    fsa_point_result r;
    assert_int_equal(fsa_eval_point(v, pt, NULL, &r), FSA_OK);
    return r;
}

static const char *pyr_name(fsa_x3_pyramid p) { return p == FSA_X3_INSCRIBED ? "insc" : "circ"; }

/* ---- Closed forms ------------------------------------------------------ */

/* Level circle, left turn: the outer rear wheel is RR and the tipping edge
 * F-RR. In the ground plane the CG is at (0, 0), F at (a, 0), RR at
 * (-b, -T/2): the line F-RR crosses the CG's lateral line x = 0 at
 * y = -(T/2)(a/L), so the resultant of gravity and the inertial force
 * (lateral m v^2/rho at height h) leaves the support triangle when
 * (v^2/rho) h / g0 = a T / (2 L):  v = sqrt(rho g0 a T / (2 h L)). At sdd = 0
 * there is no yaw or pitch moment to carry (W_s along z, W_ss = 0, the
 * gyroscopic term is 0), and friction needs only v^2/(rho g0) = 0.5 of the
 * load at F and RR: every pyramid below leaves it slack (inscribed-4 at
 * 0.5 / 0.7 of its lateral reach). */
static void test_tricycle_circle_tip_edge(void **state)
{
    static const fsa_x3_pyramid pyr[2] = {FSA_X3_CIRCUMSCRIBED, FSA_X3_INSCRIBED};
    static const int sides[2] = {4, 8};
    fsa_vehicle v = fsa_vehicle_default();
    const double rho = 8.0;
    double L = v.wheelbase_m, a = v.cg_behind_front_m, T = v.track_m, h = v.cg_height_m;
    double want = sqrt(rho * G0 * a * T / (2.0 * h * L));
    fsa_path_point pt = circle_point(&v, rho);
    fsa_point_result q = eval_q3(&v, &pt);
    int i, j;
    (void)state;
    for (i = 0; i < 2; ++i) {
        for (j = 0; j < 2; ++j) {
            fsa_x3_options o = opts(pyr[i], sides[j]);
            fsa_x3_result r = eval_x3(&v, &pt, 0, &o);
            assert_close_abs(r.m.v_const_mps, want, EXACT);
            print_message("X3 | tricycle circle rho 8 | %s-%d | v_const expected %.9f computed "
                          "%.9f (err %.1e) | DSM %.4f | quasi-3D v_const %.4f | %d LPs %d "
                          "pivots %d verts\n",
                          pyr_name(pyr[i]), sides[j], want, r.m.v_const_mps,
                          r.m.v_const_mps - want, r.m.dsm_mps, q.m.v_const_mps, r.n_lp, r.pivots,
                          r.poly.n);
        }
    }
    assert_close_rel(q.m.v_const_mps, sqrt(G0 * rho * v.mu_y), 1e-9, 1.0); /* 7.41 */
    /* The gyroscopic term is W_s x I W_s = 0 here: the same answer. */
    {
        fsa_x3_options o = opts(FSA_X3_CIRCUMSCRIBED, 4);
        fsa_x3_result r;
        o.gyroscopic = 1;
        r = eval_x3(&v, &pt, 0, &o);
        assert_close_abs(r.m.v_const_mps, want, EXACT);
    }
}

/* Four wheels, mu 2: the outer edge FR-RR is parallel to x at y = -T/2,
 * so the lateral tip limit is v^2/rho = g0 T/(2h) at any sdd (friction in
 * the ground plane has no moment about that edge, the tangential inertial
 * force none either): DSM = v_const = sqrt(g0 rho T/(2h)), the quasi-3D
 * roll DSM sqrt(g0 rho min(mu_y, T/(2h))) with mu_y = 2. */
static void test_four_wheel_roll_limit(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double rho = 8.0;
    double want = sqrt(G0 * rho * v.track_m / (2.0 * v.cg_height_m));
    fsa_path_point pt;
    fsa_point_result q;
    int pyr;
    (void)state;
    v.mu_x = v.mu_y = 2.0;
    pt = circle_point(&v, rho);
    q = eval_q3(&v, &pt);
    assert_close_rel(q.plane[FSA_PLANE_ROLL].m.dsm_mps, want, 1e-9, 1.0);
    for (pyr = 0; pyr < 2; ++pyr) {
        fsa_x3_options o = opts((fsa_x3_pyramid)pyr, 8);
        fsa_x3_result r = eval_x3(&v, &pt, 1, &o);
        assert_close_abs(r.m.v_const_mps, want, EXACT);
        assert_close_abs(r.m.dsm_mps, want, EXACT);
        print_message("X3 | four wheels circle rho 8 mu 2 | %s-8 | DSM expected %.9f computed "
                      "%.9f (err %.1e) | v_const %.9f | quasi-3D roll DSM %.9f\n",
                      pyr_name((fsa_x3_pyramid)pyr), want, r.m.dsm_mps, r.m.dsm_mps - want,
                      r.m.v_const_mps, q.plane[FSA_PLANE_ROLL].m.dsm_mps);
    }
}

/* docs/model.md §Closed forms, case 1 for one vehicle and pyramid: no lateral load, so the
 * longitudinal friction limit is mu_x for every pyramid here (a vertex or
 * a face normal lies on the l axis), and the support triangle's front
 * vertex F and rear edge give a/h and b/h. */
static void check_straight(const fsa_vehicle *v, const fsa_x3_options *o)
{
    double a = v->cg_behind_front_m, b = v->wheelbase_m - a, h = v->cg_height_m, lo, hi;
    double want_lo = -G0 * dmin(v->mu_x, a / h), want_hi = G0 * dmin(v->mu_x, b / h);
    double x_mid = 0.5 * v->v_max_mps * v->v_max_mps;
    fsa_path_point pt = straight_point(v);
    fsa_x3_result r = eval_x3(v, &pt, 0, o);
    assert_true(fsa_polygon_u_range_at(&r.poly, 0.0, 1e-9, &lo, &hi));
    assert_close_abs(lo, want_lo, EXACT);
    assert_close_abs(hi, want_hi, EXACT);
    assert_true(fsa_polygon_u_range_at(&r.poly, x_mid, 1e-9, &lo, &hi));
    assert_close_abs(lo, want_lo, EXACT);
    assert_close_abs(hi, want_hi, EXACT);
    assert_close_abs(r.m.dsm_mps, v->v_max_mps, EXACT);
    assert_close_abs(r.m.ssm_mps2, G0 * dmin(v->mu_x, dmin(a / h, b / h)), EXACT);
    print_message("X3 | straight a %.2f h %.2f | %s-%d | sdd expected [%.9f, %.9f] computed "
                  "[%.9f, %.9f] (err %.1e, %.1e)\n",
                  a, h, pyr_name(o->pyramid), o->sides, want_lo, want_hi, lo, hi, lo - want_lo,
                  hi - want_hi);
}

static void test_straight_case1(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_x3_options c4 = opts(FSA_X3_CIRCUMSCRIBED, 4), i8 = opts(FSA_X3_INSCRIBED, 8);
    (void)state;
    check_straight(&v, &c4); /* friction limited: mu_x < a/h, b/h */
    check_straight(&v, &i8);
    v.cg_height_m = 1.2;     /* tip limited: a/h = 0.667 < mu_x */
    check_straight(&v, &c4);
    v.cg_behind_front_m = 0.5; /* asymmetric: a/h 0.417, b/h 0.917 */
    check_straight(&v, &c4);
    check_straight(&v, &i8);
}

/* Side slope gamma falling to the right, standing (sd = 0), braking at
 * |sdd|: in the ground plane the resultant of gravity and the inertial
 * force meets the ground at X = |sdd| h / (g0 cos gamma) ahead of the CG
 * and Y = -h tan(gamma) to the right; it crosses the edge F-RR
 * (Y = -(T/2)(a - X)/L) at X = a - 2 L h tan(gamma)/T: the braking limit
 * |sdd| = g0 cos(gamma) (a - 2 L h tan(gamma) / T) / h. Accelerating is
 * friction bound at mu_x g0 cos(gamma), higher; with the circumscribed
 * pyramids friction leaves the braking tip limit as the SSM. */
static void test_side_slope_ssm(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    double gam = 20.0 * M_PI / 180.0, L = v.wheelbase_m, a = v.cg_behind_front_m;
    double h = v.cg_height_m, T = v.track_m;
    double want = G0 * cos(gam) * (a - 2.0 * L * h * tan(gam) / T) / h;
    fsa_path_point pt = side_slope_point(&v, gam);
    fsa_point_result q = eval_q3(&v, &pt);
    int pyr, sides;
    (void)state;
    for (pyr = 0; pyr < 2; ++pyr) {
        for (sides = 4; sides <= 8; sides += 4) {
            fsa_x3_options o = opts((fsa_x3_pyramid)pyr, sides);
            fsa_x3_result r = eval_x3(&v, &pt, 0, &o);
            if (pyr == FSA_X3_CIRCUMSCRIBED) {
                assert_close_abs(r.m.ssm_mps2, want, EXACT);
            } else {
                assert_true(r.m.ssm_mps2 <= want + EXACT);
            }
            print_message("X3 | side slope 20 deg | %s-%d | SSM expected %.9f computed %.9f "
                          "(err %.1e) | quasi-3D SSM %.4f | DSM %.4f\n",
                          pyr_name((fsa_x3_pyramid)pyr), sides, want, r.m.ssm_mps2,
                          r.m.ssm_mps2 - want, q.m.ssm_mps2, r.m.dsm_mps);
        }
    }
    assert_close_rel(q.m.ssm_mps2, G0 * v.mu_x * cos(gam), 1e-9, 1.0); /* 7.37 */
}

/* ---- Orderings --------------------------------------------------------- */

/* inner polygon a inside b: support values, DSM and SSM. */
static void check_nested(const fsa_x3_result *a, const fsa_x3_result *b, double tol)
{
    int k;
    if (a->poly.n == 0) {
        return;
    }
    assert_true(b->poly.n > 0);
    for (k = 0; k < DIRS; ++k) {
        double th = 2.0 * M_PI * k / DIRS;
        assert_true(polygon_support(&a->poly, cos(th), sin(th)) <=
                    polygon_support(&b->poly, cos(th), sin(th)) + tol);
    }
    assert_true(a->m.dsm_mps <= b->m.dsm_mps + tol);
    assert_true(a->m.ssm_mps2 <= b->m.ssm_mps2 + tol);
}

static void check_ordering(const char *name, const fsa_vehicle *v, const fsa_path_point *pt,
                           int four)
{
    static const int pyr[4] = {FSA_X3_INSCRIBED, FSA_X3_INSCRIBED, FSA_X3_CIRCUMSCRIBED,
                               FSA_X3_CIRCUMSCRIBED};
    static const int sides[4] = {4, 8, 8, 4};
    fsa_x3_result r[4];
    int i;
    for (i = 0; i < 4; ++i) {
        fsa_x3_options o = opts((fsa_x3_pyramid)pyr[i], sides[i]);
        r[i] = eval_x3(v, pt, four, &o);
    }
    for (i = 0; i + 1 < 4; ++i) {
        check_nested(&r[i], &r[i + 1], 1e-5);
    }
    print_message("X3 | order %-26s | DSM i4 %.4f <= i8 %.4f <= c8 %.4f <= c4 %.4f | SSM %.4f <= "
                  "%.4f <= %.4f <= %.4f\n",
                  name, r[0].m.dsm_mps, r[1].m.dsm_mps, r[2].m.dsm_mps, r[3].m.dsm_mps,
                  r[0].m.ssm_mps2, r[1].m.ssm_mps2, r[2].m.ssm_mps2, r[3].m.ssm_mps2);
}

/* A banked, pitched, yawing point with angular acceleration: nothing
 * special, everything active. */
static fsa_path_point general_point(const fsa_vehicle *v)
{
    fsa_path_point pt = point_on_plane(v, fsa_v3_unit(fsa_v3(0.15, -0.2, 1.0)), 0, 0, 0.3,
                                    fsa_v3_unit(fsa_v3(cos(0.3), sin(0.3), 0.05)),
                                    fsa_v3(-0.04, 0.09, 0.02), fsa_v3(0.02, -0.03, 0.1), ZERO);
    pt.w_ss = fsa_v3(0.01, 0.005, -0.02);
    return pt;
}

static void test_pyramid_ordering(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point c = circle_point(&v, 8.0), s = side_slope_point(&v, 20.0 * M_PI / 180.0);
    fsa_path_point g = general_point(&v), st = straight_point(&v);
    (void)state;
    check_ordering("tricycle circle 8", &v, &c, 0);
    check_ordering("four wheels circle 8", &v, &c, 1);
    check_ordering("tricycle side slope 20", &v, &s, 0);
    check_ordering("four wheels side slope 20", &v, &s, 1);
    check_ordering("tricycle general", &v, &g, 0);
    check_ordering("four wheels general", &v, &g, 1);
    check_ordering("tricycle straight", &v, &st, 0);
}

/* ---- Empty, degenerate, arguments, terrain -------------------------------- */

static void test_empty_and_errors(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = side_slope_point(&v, 40.0 * M_PI / 180.0); /* tan 0.84 > mu_y */
    fsa_x3_options o = fsa_x3_options_default();
    fsa_x3_problem p;
    static fsa_x3_work w;
    fsa_x3_result r;
    (void)state;
    r = eval_x3(&v, &pt, 0, &o);
    assert_int_equal(r.poly.n, 0);
    assert_true(r.m.empty);
    assert_int_equal(r.n_lp, 1);
    /* A normal along the body x axis: l undefined. */
    pt = straight_point(&v);
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    p.contact[1].n = fsa_v3(1, 0, 0);
    assert_int_equal(fsa_x3_eval(&p, &o, &w, &r), FSA_E_DEGENERATE);
    assert_true(r.m.empty);
    /* Arguments. */
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    assert_int_equal(fsa_x3_eval(&p, &o, NULL, &r), FSA_E_ARG);
    assert_int_equal(fsa_x3_eval(NULL, &o, &w, &r), FSA_E_ARG);
    assert_int_equal(fsa_x3_eval(&p, &o, &w, NULL), FSA_E_ARG);
    o.sides = 2;
    assert_int_equal(fsa_x3_eval(&p, &o, &w, &r), FSA_E_ARG);
    o = fsa_x3_options_default();
    p.mass_kg = 0.0;
    assert_int_equal(fsa_x3_eval(&p, &o, &w, &r), FSA_E_ARG);
    pt.status = FSA_E_ARG;
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_E_ARG);
    assert_int_equal(fsa_x3_build(&v, &pt, 0, pt.pose.contact, pt.pose.normal, &p), FSA_E_ARG);
    /* NULL options: the defaults. */
    pt = straight_point(&v);
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    assert_int_equal(fsa_x3_eval(&p, NULL, &w, &r), FSA_OK);
    assert_true(r.poly.n >= 3);
}

/* A small LP budget stops early with a conservative inner polygon. */
static void test_budget(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = general_point(&v);
    fsa_x3_options o = fsa_x3_options_default();
    fsa_x3_problem p;
    static fsa_x3_work w;
    fsa_x3_result full, part;
    int k;
    (void)state;
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    assert_int_equal(fsa_x3_eval(&p, &o, &w, &full), FSA_OK);
    assert_true(full.converged);
    o.max_lp = 4;
    assert_int_equal(fsa_x3_eval(&p, &o, &w, &part), FSA_OK);
    assert_false(part.converged);
    assert_true(part.gap > o.tol);
    assert_true(part.poly.n >= 3);
    for (k = 0; k < DIRS; ++k) {
        double th = 2.0 * M_PI * k / DIRS;
        assert_true(polygon_support(&part.poly, cos(th), sin(th)) <=
                    polygon_support(&full.poly, cos(th), sin(th)) + 1e-9);
    }
}

/* The four-wheel terrain route on a flat grid equals the rigid one. */
static void test_four_wheel_terrain(void **state)
{
    static fsa_cell cells[32 * 32];
    fsa_vehicle v = fsa_vehicle_default();
    fsa_terrain t;
    fsa_path_point pt = circle_point(&v, 8.0);
    fsa_x3_problem a, b;
    int i, j;
    (void)state;
    pt = point_on_plane(&v, UP, 4.0, 4.0, M_PI / 2, fsa_v3(0, 1, 0), fsa_v3(-1.0 / 8.0, 0, 0),
                     fsa_v3(0, 0, 1.0 / 8.0), ZERO);
    assert_int_equal(fsa_terrain_init(&t, cells, 32 * 32, 32, 32, 0.25, 0.0, 0.0), FSA_OK);
    for (i = 0; i < 32; ++i) {
        for (j = 0; j < 32; ++j) {
            assert_int_equal(fsa_terrain_set(&t, i, j, 0.0), FSA_OK);
        }
    }
    assert_int_equal(fsa_x3_build_four(&v, &pt, &t, &a), FSA_OK);
    assert_int_equal(fsa_x3_build_four(&v, &pt, NULL, &b), FSA_OK);
    for (i = 0; i < FSA_X3_WHEELS4; ++i) {
        assert_close_abs(fsa_v3_norm(fsa_v3_sub(a.contact[i].r, b.contact[i].r)), 0.0, 1e-9);
        assert_close_abs(fsa_v3_norm(fsa_v3_sub(a.contact[i].n, b.contact[i].n)), 0.0, 1e-9);
    }
    assert_close_abs(b.contact[FSA_X3_FR].r.y, -0.5 * v.track_m, 1e-12);
    assert_close_abs(b.contact[FSA_X3_FR].r.x, v.cg_behind_front_m, 1e-12);
    pt.pose.c.x = 100.0; /* off the map */
    assert_int_equal(fsa_x3_build_four(&v, &pt, &t, &a), FSA_E_UNKNOWN_TERRAIN);
    /* An invalid vehicle is refused before its wheels are placed: the
     * argument error, not the terrain's (which its geometry would decide:
     * a wheelbase past the bounds puts the rear pair anywhere). */
    v.mass_kg = 0.0;
    assert_int_equal(fsa_x3_build_four(&v, &pt, &t, &a), FSA_E_ARG);
    assert_int_equal(fsa_model_x3_problem(&v, &pt, &t, &a), FSA_E_ARG);
}

/* ---- Cost per point (printed, not asserted) ------------------------------ */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* What one timed call evaluates: the exact FSA of every point (tricycle
 * or four wheels, options o) or, with o NULL, the quasi-3D total. */
typedef struct timed {
    const fsa_vehicle *v;
    const fsa_path_point *pts;
    int n, four;
    const fsa_x3_options *o;
    double checksum;
    long lps, pivots, evals;
} timed;

static void timed_points(timed *tm)
{
    static fsa_x3_work w;
    int i;
    for (i = 0; i < tm->n; ++i) {
        fsa_x3_problem p;
        fsa_x3_result r;
        fsa_polygon total;
        if (tm->o == NULL) {
            (void)fsa_eval_point_total(tm->v, &tm->pts[i], NULL, &total, NULL);
            continue;
        }
        if (tm->four) {
            (void)fsa_x3_build_four(tm->v, &tm->pts[i], NULL, &p);
        } else {
            (void)fsa_x3_build_tricycle(tm->v, &tm->pts[i], &p);
        }
        (void)fsa_x3_eval(&p, tm->o, &w, &r);
        tm->checksum += r.m.dsm_mps;
        tm->lps += r.n_lp;
        tm->pivots += r.pivots;
        ++tm->evals;
    }
}

/* Microseconds per point: the fastest of GROUPS timed groups of REPS
 * passes (the machine is shared: the minimum filters out the other load). */
static double fastest_us(timed *tm)
{
    enum { GROUPS = 60, REPS = 20 };
    double best = INFINITY;
    int g, k;
    for (g = 0; g < GROUPS; ++g) {
        double t0 = now_s(), t;
        for (k = 0; k < REPS; ++k) {
            timed_points(tm);
        }
        t = (now_s() - t0) / (REPS * tm->n);
        best = t < best ? t : best;
    }
    return 1e6 * best;
}

static void time_config(const char *name, const fsa_vehicle *v, const fsa_path_point *pts, int n,
                        int four, const fsa_x3_options *o)
{
    timed tm = {v, pts, n, four, o, 0.0, 0, 0, 0};
    double us = fastest_us(&tm);
    print_message("X3 | cost %-12s | %s-%d | %.2f us/point (fastest group) | %.1f LPs %.1f pivots "
                  "per point | checksum %.3f\n",
                  name, pyr_name(o->pyramid), o->sides, us, (double)tm.lps / tm.evals,
                  (double)tm.pivots / tm.evals, tm.checksum * n / tm.evals);
}

static void test_cost_per_point(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pts[5];
    fsa_x3_options i8 = fsa_x3_options_default(), c4 = opts(FSA_X3_CIRCUMSCRIBED, 4);
    (void)state;
    pts[0] = circle_point(&v, 8.0);
    pts[1] = side_slope_point(&v, 20.0 * M_PI / 180.0);
    pts[2] = general_point(&v);
    pts[3] = straight_point(&v);
    pts[4] = circle_point(&v, 20.0);
    time_config("tricycle", &v, pts, 5, 0, &c4);
    time_config("tricycle", &v, pts, 5, 0, &i8);
    time_config("four wheels", &v, pts, 5, 1, &c4);
    time_config("four wheels", &v, pts, 5, 1, &i8);
    {
        timed q3 = {&v, pts, 5, 0, NULL, 0.0, 0, 0, 0};
        print_message("X3 | cost quasi-3D total (fsa_eval_point_total), same points: %.2f "
                      "us/point\n", fastest_us(&q3));
    }
    print_message("X3 | sizeof fsa_x3_work %u, fsa_lp %u, fsa_x3_result %u bytes\n",
                  (unsigned)sizeof(fsa_x3_work), (unsigned)sizeof(fsa_lp),
                  (unsigned)sizeof(fsa_x3_result));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lp_inequalities),
        cmocka_unit_test(test_lp_equalities_free_bounded),
        cmocka_unit_test(test_lp_infeasible_unbounded),
        cmocka_unit_test(test_lp_beale_cycling),
        cmocka_unit_test(test_lp_args),
        cmocka_unit_test(test_tricycle_circle_tip_edge),
        cmocka_unit_test(test_four_wheel_roll_limit),
        cmocka_unit_test(test_straight_case1),
        cmocka_unit_test(test_side_slope_ssm),
        cmocka_unit_test(test_pyramid_ordering),
        cmocka_unit_test(test_empty_and_errors),
        cmocka_unit_test(test_budget),
        cmocka_unit_test(test_four_wheel_terrain),
        cmocka_unit_test(test_cost_per_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
