/* The five closed-form cases of docs/model.md §Closed forms, each by two routes:
 *  - exact planar inputs: pose, t, k, W_s, W_ss written down analytically,
 *    agreement within 1e-9 relative (case 4's emptiness boundary too:
 *    SIDE_EXACT);
 *  - end to end: a heightmap sampled at 0.05 m, the spline path, the pose
 *    solve and the finite differences, agreement within 1 % relative.
 * Expected values come from the formulas of docs/model.md, never from the code. */
#include "support.h"
#include "points.h"

#include <stdlib.h>
#include <string.h>

#include "fsa/fsa.h"

#define G0 FSA_G0
#define EXACT 1e-9
#define E2E 0.01

static double dmin(double a, double b) { return a < b ? a : b; }

/* Assert got ~ want (relative tol, floor 1) and print a row of the
 * closed-form table: case, route, quantity, expected, computed, rel. error. */
#define CF(case_, route, what, got, want, tol)                                         \
    do {                                                                              \
        double g__ = (got), w__ = (want);                                             \
        print_message("CF | %-28s | %-5s | %-22s | %12.6f | %12.6f | %.1e |\n", case_,   \
                      route, what, w__, g__, fabs(g__ - w__) / (fabs(w__) > 1 ? fabs(w__) : 1)); \
        assert_close_rel(g__, w__, tol, 1.0);                                         \
    } while (0)

/* ---- Exact planar inputs -------------------------------------------- */

static fsa_point_result eval(const fsa_vehicle *v, const fsa_path_point *pt)
{
    fsa_point_result r;
    fsa_options o = fsa_options_default();
    assert_int_equal(fsa_eval_point(v, pt, &o, &r), FSA_OK);
    return r;
}

static const fsa_vec3 ZERO = {0.0, 0.0, 0.0};
static const fsa_vec3 UP = {0.0, 0.0, 1.0};

/* Case 1 for one vehicle: pitch sdd range, DSM = v_max, SSM. */
static void check_level_straight(const fsa_vehicle *v)
{
    double a = v->cg_behind_front_m, b = v->wheelbase_m - a, h = v->cg_height_m, lo, hi;
    fsa_path_point pt = point_on_plane(v, UP, 0, 0, 0, fsa_v3(1, 0, 0), ZERO, ZERO, ZERO);
    fsa_point_result r = eval(v, &pt);
    assert_true(fsa_polygon_u_range_at(&r.plane[FSA_PLANE_PITCH].poly, 0.0, 1e-9, &lo, &hi));
    CF("1 level straight", "exact", "pitch sdd_min", lo, -G0 * dmin(v->mu_x, a / h), EXACT);
    CF("1 level straight", "exact", "pitch sdd_max", hi, G0 * dmin(v->mu_x, b / h), EXACT);
    CF("1 level straight", "exact", "DSM", r.m.dsm_mps, v->v_max_mps, EXACT);
    CF("1 level straight", "exact", "SSM", r.m.ssm_mps2, G0 * dmin(v->mu_x, dmin(a / h, b / h)), EXACT);
    assert_true(isinf(r.plane[FSA_PLANE_ROLL].m.ssm_mps2)); /* a strip in sdd */
    assert_int_equal(r.dsm_plane, FSA_LIMIT_NONE);
}

static void test_case1_level_straight_exact(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    (void)state;
    check_level_straight(&v);        /* friction limited: mu_x < a/h, b/h */
    v.cg_height_m = 1.2;             /* tip limited: a/h = 0.667 < mu_x */
    check_level_straight(&v);
    v.cg_behind_front_m = 0.5;       /* asymmetric: a/h 0.417, b/h 0.917 */
    check_level_straight(&v);
}

/* Level circle of CG radius rho, turning left, at (rho, 0) heading north. */
static fsa_path_point circle_point(const fsa_vehicle *v, double rho)
{
    return point_on_plane(v, UP, rho, 0, M_PI / 2, fsa_v3(0, 1, 0), fsa_v3(-1.0 / rho, 0, 0),
                       fsa_v3(0, 0, 1.0 / rho), ZERO);
}

static void test_case2_level_circle_exact(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double rho = 8.0;
    double t2h = v.track_m / (2.0 * v.cg_height_m);
    fsa_path_point pt = circle_point(&v, rho);
    fsa_point_result r = eval(&v, &pt);
    (void)state;
    CF("2 circle rho 8", "exact", "roll DSM", r.plane[FSA_PLANE_ROLL].m.dsm_mps, sqrt(G0 * rho * dmin(v.mu_y, t2h)), EXACT);
    CF("2 circle rho 8", "exact", "pitch DSM", r.plane[FSA_PLANE_PITCH].m.dsm_mps, v.v_max_mps, EXACT);
    CF("2 circle rho 8", "exact", "yaw speed at sdd=0", r.plane[FSA_PLANE_YAW].m.v_const_mps, sqrt(v.mu_y * G0 * rho), EXACT);
    /* Izz > 0: the highest yaw speed lies at sdd > 0, a little higher. */
    assert_true(r.plane[FSA_PLANE_YAW].m.dsm_mps > r.plane[FSA_PLANE_YAW].m.v_const_mps * 1.001);
    assert_true(r.plane[FSA_PLANE_YAW].m.dsm_mps < r.plane[FSA_PLANE_YAW].m.v_const_mps * 1.05);
    print_message("circle rho=%.1f: yaw DSM %.6f vs sdd=0 limit %.6f (+%.2f %%)\n", rho,
                  r.plane[FSA_PLANE_YAW].m.dsm_mps, r.plane[FSA_PLANE_YAW].m.v_const_mps,
                  100.0 * (r.plane[FSA_PLANE_YAW].m.dsm_mps / r.plane[FSA_PLANE_YAW].m.v_const_mps - 1.0));
    /* Izz -> 0 (docs/model.md's Izz = 0; validation wants > 0, so the least
     * inertia it takes, 1e-9 kg m^2): the yaw DSM is the sdd = 0 limit. */
    v.izz_kgm2 = FSA_VEH_PARAM_MIN;
    r = eval(&v, &pt);
    CF("2 circle rho 8, Izz -> 0", "exact", "yaw DSM", r.plane[FSA_PLANE_YAW].m.dsm_mps, sqrt(v.mu_y * G0 * rho), EXACT);
    /* Tip-limited roll: a high CG makes T/(2h) < mu_y. */
    v = fsa_vehicle_default();
    v.cg_height_m = 1.0;
    v.mu_y = 0.9;
    pt = circle_point(&v, rho);
    r = eval(&v, &pt);
    CF("2 circle rho 8, h 1, mu_y .9", "exact", "roll DSM (tip)", r.plane[FSA_PLANE_ROLL].m.dsm_mps, sqrt(G0 * rho * v.track_m / 2.0), EXACT);
}

/* A plane rising at slope alpha towards +x, driven up (psi 0) or down (pi). */
static fsa_path_point slope_point(const fsa_vehicle *v, double alpha, int down)
{
    fsa_vec3 n = fsa_v3(-sin(alpha), 0, cos(alpha));
    double sg = down ? -1.0 : 1.0;
    return point_on_plane(v, n, 0, 0, down ? M_PI : 0.0,
                       fsa_v3(sg * cos(alpha), 0, sg * sin(alpha)), ZERO, ZERO, ZERO);
}

static void test_case3_fall_line_exact(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double deg[] = {0.0, 10.0, 20.0, 30.0, 38.0, 40.0, 50.0};
    size_t i;
    int down;
    (void)state;
    for (i = 0; i < sizeof deg / sizeof deg[0]; ++i) {
        double al = deg[i] * M_PI / 180.0;
        double want = tan(al) > v.mu_x ? 0.0 : G0 * (v.mu_x * cos(al) - sin(al));
        for (down = 0; down <= 1; ++down) {
            fsa_path_point pt = slope_point(&v, al, down);
            fsa_point_result r = eval(&v, &pt);
            char name[40];
            snprintf(name, sizeof name, "3 fall line %.0f deg %s", deg[i], down ? "down" : "up");
            CF(name, "exact", "SSM", r.m.ssm_mps2, want, EXACT);
        }
    }
}

/* Along the contour of a side slope gamma (rising to the left, +y). */
static fsa_path_point side_point(const fsa_vehicle *v, double gamma)
{
    return point_on_plane(v, fsa_v3(0, -sin(gamma), cos(gamma)), 0, 0, 0, fsa_v3(1, 0, 0), ZERO,
                       ZERO, ZERO);
}

/* On a side slope the roll plane's limit is a row without (sdd, sd^2)
 * terms; the reduction calls it infeasible only beyond 1e-12 of its force
 * scale (src/planes.c, emit_unnormalised: rounding, not a constraint),
 * which keeps the FSA non-empty about 3e-12 (relative) beyond the
 * closed-form limit (with 1e-9 there it was 3e-9). */
#define SIDE_EXACT 1e-9

static int side_empty(const fsa_vehicle *v, double tan_gamma)
{
    fsa_path_point pt = side_point(v, atan(tan_gamma));
    return eval(v, &pt).m.empty;
}

static void check_side_slope(const fsa_vehicle *v)
{
    double lim = dmin(v->mu_y, v->track_m / (2.0 * v->cg_height_m)), lo, hi;
    const double f[] = {0.5, 0.9, 1.0 - SIDE_EXACT, 1.0 + SIDE_EXACT, 1.1, 1.5};
    char name[40];
    size_t i;
    for (i = 0; i < sizeof f / sizeof f[0]; ++i) {
        assert_int_equal(side_empty(v, lim * f[i]), f[i] > 1.0);
    }
    /* the boundary itself, by bisection on tan(gamma) */
    lo = 0.8 * lim;
    hi = 1.1 * lim;
    for (i = 0; i < 80; ++i) {
        double mid = 0.5 * (lo + hi);
        if (side_empty(v, mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    snprintf(name, sizeof name, "4 side slope %s", v->mu_y < v->track_m / (2.0 * v->cg_height_m) ? "(slide)" : "(tip)");
    CF(name, "exact", "max tan(gamma), FSA", lo, lim, SIDE_EXACT);
}

static void test_case4_side_slope_exact(void **state)
{
    fsa_vehicle v = fsa_vehicle_default(); /* friction: mu_y 0.7 < T/2h 1.0 */
    (void)state;
    check_side_slope(&v);
    v.cg_height_m = 0.8; /* tip: T/2h 0.75 < mu_y 0.9 */
    v.mu_y = 0.9;
    check_side_slope(&v);
}

/* CG path radius over a cylindrical crest of radius r (docs/model.md §Closed forms, case 5). */
static double crest_rc(const fsa_vehicle *v, double r)
{
    return sqrt(r * r - v->wheelbase_m * v->wheelbase_m / 4.0) + v->cg_height_m;
}

static void test_case5_crest_exact(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double radius = 5.0, rc = crest_rc(&v, radius);
    double th = asin(v.wheelbase_m / 2.0 / radius);
    fsa_path_point pt = point_on_plane(&v, UP, 0, 0, 0, fsa_v3(1, 0, 0), fsa_v3(0, 0, -1.0 / rc),
                                    fsa_v3(0, 1.0 / rc, 0), ZERO);
    fsa_point_result r;
    (void)state;
    /* Radial normals at the contacts, front at +x, rear at -x. */
    pt.pose.normal[FSA_WHEEL_F] = fsa_v3(sin(th), 0, cos(th));
    pt.pose.normal[FSA_WHEEL_RL] = pt.pose.normal[FSA_WHEEL_RR] = fsa_v3(-sin(th), 0, cos(th));
    r = eval(&v, &pt);
    CF("5 crest R 5", "exact", "pitch DSM", r.plane[FSA_PLANE_PITCH].m.dsm_mps, sqrt(G0 * rc), EXACT);
    CF("5 crest R 5", "exact", "roll DSM", r.plane[FSA_PLANE_ROLL].m.dsm_mps, sqrt(G0 * rc), EXACT);
    CF("5 crest R 5", "exact", "yaw DSM", r.plane[FSA_PLANE_YAW].m.dsm_mps, v.v_max_mps, EXACT);
    CF("5 crest R 5", "exact", "DSM", r.m.dsm_mps, sqrt(G0 * rc), EXACT);
}

/* ---- End to end: heightmap at 0.05 m, spline, poses, differences ----- */

#define CELL 0.05
#define MAX_CELLS (430 * 430)
#define MAX_PTS 1200

typedef double (*height_fn)(double x, double y, const double *p);

static fsa_cell g_cells[MAX_CELLS];
static fsa_path_point g_pts[MAX_PTS];
static fsa_spline_knot g_knots[400];

static void fill_terrain(fsa_terrain *t, double x0, double y0, double x1, double y1,
                         height_fn f, const double *p)
{
    int32_t nx = (int32_t)((x1 - x0) / CELL) + 1, ny = (int32_t)((y1 - y0) / CELL) + 1, i, j;
    assert_int_equal(fsa_terrain_init(t, g_cells, MAX_CELLS, nx, ny, CELL, x0, y0), FSA_OK);
    for (j = 0; j < ny; ++j) {
        for (i = 0; i < nx; ++i) {
            fsa_terrain_set(t, i, j, f(x0 + i * CELL, y0 + j * CELL, p));
        }
    }
}

/* Run the path pipeline; returns the number of points. */
static int run_path(const fsa_terrain *t, const fsa_vehicle *v, const double *xy, int nv, double step)
{
    fsa_spline sp;
    int n = 0, ok = 0;
    assert_int_equal(fsa_spline_fit(&sp, g_knots, 400, xy, nv), FSA_OK);
    assert_int_equal(fsa_path_sample(&sp, step, g_pts, MAX_PTS, &n), FSA_OK);
    assert_int_equal(fsa_path_solve_poses(t, v, g_pts, n, &ok), FSA_OK);
    assert_int_equal(ok, n);
    assert_int_equal(fsa_path_differentiate(g_pts, n), FSA_OK);
    return n;
}

static double h_plane(double x, double y, const double *p) { return p[0] * x + p[1] * y; }

static void check_level_straight_e2e(const fsa_vehicle *v)
{
    fsa_terrain t;
    const double p[2] = {0.0, 0.0}, xy[4] = {1.5, 2.0, 8.5, 2.0};
    double a = v->cg_behind_front_m, b = v->wheelbase_m - a, h = v->cg_height_m, lo, hi;
    int n, i;
    fill_terrain(&t, 0, 0, 10, 4, h_plane, p);
    n = run_path(&t, v, xy, 2, 0.1);
    for (i = 0; i < n; ++i) {
        fsa_point_result r = eval(v, &g_pts[i]);
        assert_true(fsa_polygon_u_range_at(&r.plane[FSA_PLANE_PITCH].poly, 0.0, 1e-9, &lo, &hi));
        assert_close_rel(lo, -G0 * dmin(v->mu_x, a / h), E2E, 1.0);
        assert_close_rel(hi, G0 * dmin(v->mu_x, b / h), E2E, 1.0);
        assert_close_rel(r.m.dsm_mps, v->v_max_mps, E2E, 1.0);
        assert_close_rel(r.m.ssm_mps2, G0 * dmin(v->mu_x, dmin(a / h, b / h)), E2E, 1.0);
        if (i == n / 2) {
            CF("1 level straight", "e2e", "pitch sdd_min", lo, -G0 * dmin(v->mu_x, a / h), E2E);
            CF("1 level straight", "e2e", "pitch sdd_max", hi, G0 * dmin(v->mu_x, b / h), E2E);
            CF("1 level straight", "e2e", "DSM", r.m.dsm_mps, v->v_max_mps, E2E);
            CF("1 level straight", "e2e", "SSM", r.m.ssm_mps2, G0 * dmin(v->mu_x, dmin(a / h, b / h)), E2E);
        }
    }
}

static void test_case1_level_straight_e2e(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    (void)state;
    check_level_straight_e2e(&v);    /* the three vehicles of the exact route */
    v.cg_height_m = 1.2;
    check_level_straight_e2e(&v);
    v.cg_behind_front_m = 0.5;
    check_level_straight_e2e(&v);
}

static double h_flat(double x, double y, const double *p)
{
    (void)x; (void)y; (void)p;
    return 0.0;
}

static void check_level_circle_e2e(const fsa_vehicle *v, const char *name)
{
    fsa_terrain t;
    const double rho = 8.0;
    double xy[2 * 181], roll = sqrt(G0 * rho * dmin(v->mu_y, v->track_m / (2.0 * v->cg_height_m)));
    int n, i, checked = 0;
    fill_terrain(&t, -10.5, -10.5, 10.5, 10.5, h_flat, NULL);
    for (i = 0; i <= 180; ++i) { /* a half circle, counter-clockwise, every 1 deg */
        xy[2 * i] = rho * cos(i * M_PI / 180.0);
        xy[2 * i + 1] = rho * sin(i * M_PI / 180.0);
    }
    n = run_path(&t, v, xy, 181, 0.1);
    for (i = n / 4; i < 3 * n / 4; i += 10) { /* away from the natural ends */
        fsa_point_result r = eval(v, &g_pts[i]);
        assert_close_rel(r.plane[FSA_PLANE_ROLL].m.dsm_mps, roll, E2E, 1.0);
        assert_close_rel(r.plane[FSA_PLANE_YAW].m.v_const_mps, sqrt(v->mu_y * G0 * rho), E2E, 1.0);
        assert_close_rel(r.plane[FSA_PLANE_PITCH].m.dsm_mps, v->v_max_mps, E2E, 1.0);
        if (checked == 12) {
            CF(name, "e2e", "roll DSM", r.plane[FSA_PLANE_ROLL].m.dsm_mps, roll, E2E);
            CF(name, "e2e", "pitch DSM", r.plane[FSA_PLANE_PITCH].m.dsm_mps, v->v_max_mps, E2E);
            CF(name, "e2e", "yaw speed at sdd=0", r.plane[FSA_PLANE_YAW].m.v_const_mps, sqrt(v->mu_y * G0 * rho), E2E);
        }
        checked++;
    }
    assert_true(checked > 10);
}

static void test_case2_level_circle_e2e(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    (void)state;
    check_level_circle_e2e(&v, "2 circle rho 8");
    v.cg_height_m = 1.0; /* tip-limited roll: T/(2h) 0.6 < mu_y 0.9 */
    v.mu_y = 0.9;
    check_level_circle_e2e(&v, "2 circle rho 8, h 1, mu_y .9");
}

static void test_case3_fall_line_e2e(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double deg[] = {10.0, 25.0, 35.0, 45.0};
    fsa_terrain t;
    size_t k;
    (void)state;
    for (k = 0; k < sizeof deg / sizeof deg[0]; ++k) {
        double al = deg[k] * M_PI / 180.0, p[2], want;
        const double up[4] = {1.5, 1.5, 6.5, 1.5}, down[4] = {6.5, 1.5, 1.5, 1.5};
        int n, i;
        p[0] = tan(al);
        p[1] = 0.0;
        want = tan(al) > v.mu_x ? 0.0 : G0 * (v.mu_x * cos(al) - sin(al));
        fill_terrain(&t, 0, 0, 8, 3, h_plane, p);
        n = run_path(&t, &v, up, 2, 0.1);
        for (i = 0; i < n; i += 5) {
            assert_close_rel(eval(&v, &g_pts[i]).m.ssm_mps2, want, E2E, 1.0);
        }
        {
            char name[40];
            snprintf(name, sizeof name, "3 fall line %.0f deg up", deg[k]);
            print_message("CF | %-28s | %-5s | %-22s | %12.6f | %12.6f | %.1e |\n", name, "e2e", "SSM",
                          want, eval(&v, &g_pts[n / 2]).m.ssm_mps2,
                          fabs(eval(&v, &g_pts[n / 2]).m.ssm_mps2 - want) / (want > 1 ? want : 1));
        }
        n = run_path(&t, &v, down, 2, 0.1);
        for (i = 0; i < n; i += 5) {
            assert_close_rel(eval(&v, &g_pts[i]).m.ssm_mps2, want, E2E, 1.0);
        }
        {
            char name[40];
            snprintf(name, sizeof name, "3 fall line %.0f deg down", deg[k]);
            CF(name, "e2e", "SSM", eval(&v, &g_pts[n / 2]).m.ssm_mps2, want, E2E);
        }
    }
}

/* Side slope of tangent tan_gamma rising to the left (+y), driven east
 * along the contour: 1 if the FSA is empty at every 5th point, 0 if it is
 * non-empty at all of them (fails on a mix). */
static int side_empty_e2e(const fsa_vehicle *v, double tan_gamma)
{
    const double p[2] = {0.0, tan_gamma}, xy[4] = {1.5, 1.5, 6.5, 1.5};
    fsa_terrain t;
    int n, i, empty = -1;
    fill_terrain(&t, 0, 0, 8, 3, h_plane, p);
    n = run_path(&t, v, xy, 2, 0.1);
    for (i = 0; i < n; i += 5) {
        int e = eval(v, &g_pts[i]).m.empty;
        if (empty < 0) {
            empty = e;
        }
        assert_int_equal(e, empty);
    }
    return empty;
}

static void check_side_slope_e2e(const fsa_vehicle *v, const char *name)
{
    const double f[] = {0.9, 0.99, 1.01, 1.1};
    double lim = dmin(v->mu_y, v->track_m / (2.0 * v->cg_height_m)), lo = 0.8 * lim, hi = 1.1 * lim;
    size_t k;
    for (k = 0; k < sizeof f / sizeof f[0]; ++k) {
        assert_int_equal(side_empty_e2e(v, lim * f[k]), f[k] > 1.0);
    }
    for (k = 0; k < 24; ++k) { /* the boundary on the heightmap, to 2e-8 */
        double mid = 0.5 * (lo + hi);
        if (side_empty_e2e(v, mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    CF(name, "e2e", "max tan(gamma), FSA", lo, lim, E2E);
}

static void test_case4_side_slope_e2e(void **state)
{
    fsa_vehicle v = fsa_vehicle_default(); /* friction: mu_y 0.7 < T/2h 1.0 */
    (void)state;
    check_side_slope_e2e(&v, "4 side slope (slide)");
    v.cg_height_m = 0.8; /* tip: T/2h 0.75 < mu_y 0.9 */
    v.mu_y = 0.9;
    check_side_slope_e2e(&v, "4 side slope (tip)");
}

static double h_crest(double x, double y, const double *p)
{
    (void)y;
    return sqrt(p[0] * p[0] - x * x) - p[0];
}

static void test_case5_crest_e2e(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double radius[] = {5.0, 4.0};
    fsa_terrain t;
    size_t k;
    (void)state;
    for (k = 0; k < sizeof radius / sizeof radius[0]; ++k) {
        const double p[1] = {radius[k]}, xy[4] = {-2.0, 1.5, 2.0, 1.5};
        double want = sqrt(G0 * crest_rc(&v, radius[k]));
        fsa_point_result r;
        int n, top;
        fill_terrain(&t, -3.5, 0, 3.5, 3, h_crest, p);
        n = run_path(&t, &v, xy, 2, 0.1);
        top = n / 2; /* x = 0 */
        assert_close_abs(g_pts[top].x_m, 0.0, 1e-9);
        r = eval(&v, &g_pts[top]);
        {
            char name[40];
            snprintf(name, sizeof name, "5 crest R %.0f", radius[k]);
            CF(name, "e2e", "pitch DSM", r.plane[FSA_PLANE_PITCH].m.dsm_mps, want, E2E);
            CF(name, "e2e", "roll DSM", r.plane[FSA_PLANE_ROLL].m.dsm_mps, want, E2E);
            CF(name, "e2e", "yaw DSM", r.plane[FSA_PLANE_YAW].m.dsm_mps, v.v_max_mps, E2E);
            CF(name, "e2e", "DSM", r.m.dsm_mps, want, E2E);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_case1_level_straight_exact),
        cmocka_unit_test(test_case2_level_circle_exact),
        cmocka_unit_test(test_case3_fall_line_exact),
        cmocka_unit_test(test_case4_side_slope_exact),
        cmocka_unit_test(test_case5_crest_exact),
        cmocka_unit_test(test_case1_level_straight_e2e),
        cmocka_unit_test(test_case2_level_circle_e2e),
        cmocka_unit_test(test_case3_fall_line_e2e),
        cmocka_unit_test(test_case4_side_slope_e2e),
        cmocka_unit_test(test_case5_crest_e2e),
    };
    return cmocka_run_group_tests_name("closed_form", tests, NULL, NULL);
}
