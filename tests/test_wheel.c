/* Finite wheels (docs/model.md §Wheels; fsa/wheel.h): the centre locus
 * of a ball wheel against closed forms, the pose and FSA built on it, and
 * the kinks. Expected values come from geometry, never from the code:
 *  - level ground: the centre r above it, contact straight below, the CG h
 *    above the ground, the FSA of r = 0 (docs/model.md §Closed forms, case 1);
 *  - a plane of slope alpha: the centre r / cos(alpha) above the surface
 *    point below it, contact r along the normal; the pose on a plane is
 *    the r = 0 pose;
 *  - a cylindrical crest of radius R: the centres lie on a circle of radius
 *    R + r (a trough of radius R > r: R - r); the top of the crest limits
 *    the speed to sqrt(g0 R_c), R_c = sqrt((R + r)^2 - L^2/4) + h - r
 *    (docs/model.md §Closed forms, case 5 with R -> R + r, h -> h - r), in both models;
 *  - the dilation by brute force (a dense lattice of contact offsets over
 *    the interpolated terrain): the locus, and on a step (the ball touching
 *    the floor and the step's edge at once) where its maximiser jumps, the
 *    kink;
 *  - r = 0: the plain height query, bit for bit. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "fsa/fsa.h"
#include "fsa/model.h"
#include "fsa/wheel.h"

#define G0 FSA_G0
#define CELL 0.05
#define MAX_CELLS (200 * 200)
#define MAX_PTS 400

typedef double (*height_fn)(double x, double y, const double *p);

static fsa_cell g_cells[MAX_CELLS];
static fsa_path_point g_pts[MAX_PTS];
static fsa_spline_knot g_knots[16];

static void fill_terrain(fsa_terrain *t, double x0, double y0, double x1, double y1,
                         height_fn f, const double *p)
{
    int32_t nx = (int32_t)((x1 - x0) / CELL + 0.5) + 1, ny = (int32_t)((y1 - y0) / CELL + 0.5) + 1;
    int32_t i, j;
    assert_true(nx * ny <= MAX_CELLS);
    assert_int_equal(fsa_terrain_init(t, g_cells, MAX_CELLS, nx, ny, CELL, x0, y0), FSA_OK);
    for (j = 0; j < ny; ++j) {
        for (i = 0; i < nx; ++i) {
            fsa_terrain_set(t, i, j, f(x0 + i * CELL, y0 + j * CELL, p));
        }
    }
}

/* The path pipeline from (x0, y) to (x1, y), every step m; returns n. */
static int run_path(const fsa_terrain *t, const fsa_vehicle *v, double x0, double x1, double y,
                    double step)
{
    const double xy[4] = {x0, y, x1, y};
    fsa_spline sp;
    int n = 0, ok = 0;
    assert_int_equal(fsa_spline_fit(&sp, g_knots, 16, xy, 2), FSA_OK);
    assert_int_equal(fsa_path_sample(&sp, step, g_pts, MAX_PTS, &n), FSA_OK);
    assert_int_equal(fsa_path_solve_poses(t, v, g_pts, n, &ok), FSA_OK);
    assert_int_equal(ok, n);
    assert_int_equal(fsa_path_differentiate(g_pts, n), FSA_OK);
    return n;
}

static double h_plane(double x, double y, const double *p) { return p[0] * x + p[1] * y + p[2]; }

/* A cylinder of radius p[0] with its axis along y: crest (p[1] = 1) or
 * trough (p[1] = -1), 0 at x = 0. */
static double h_cylinder(double x, double y, const double *p)
{
    (void)y;
    return p[1] * (sqrt(p[0] * p[0] - x * x) - p[0]);
}

/* A step of height p[0] at x = 0, rising over a few millimetres (a
 * logistic of width p[1]): on the 0.05 m grid, a step within one cell. */
static double h_step(double x, double y, const double *p)
{
    (void)y;
    return p[0] / (1.0 + exp(-x / p[1]));
}

static fsa_vehicle wheeled(double r)
{
    fsa_vehicle v = fsa_vehicle_default();
    v.wheel_radius_m = r;
    return v;
}

/* The dilation by brute force on a terrain uniform in y: the max of
 * z(x + d) + sqrt(r^2 - d^2) over 4001 offsets d in (-r, r) (the 2-D
 * maximiser lies on the line y = const there); *arg the best d. */
static double brute_locus(const fsa_terrain *t, double r, double x, double y, double *arg)
{
    double best = -INFINITY;
    int k;
    for (k = -2000; k <= 2000; ++k) {
        double d = r * k / 2000.5, z;
        assert_int_equal(fsa_terrain_height(t, x + d, y, &z, NULL, NULL), FSA_OK);
        z += sqrt(r * r - d * d);
        if (z > best) {
            best = z;
            *arg = d;
        }
    }
    return best;
}

/* Where the brute-force maximiser jumps (by more than r / 4) between x0
 * and x1, scanned every mm: the kink of the locus. NAN if nowhere. */
static double brute_kink(const fsa_terrain *t, double r, double x0, double x1, double y)
{
    double prev = NAN;
    int k, n = (int)((x1 - x0) / 1e-3);
    for (k = 0; k <= n; ++k) {
        double arg, x = x0 + 1e-3 * k;
        (void)brute_locus(t, r, x, y, &arg);
        if (fabs((x + arg) - prev) > 0.25 * r) {
            return x - 0.5e-3;
        }
        prev = x + arg;
    }
    return NAN;
}

/* ---- The locus ------------------------------------------------------- */

static void test_r0_is_the_height_query(void **state)
{
    const double p[3] = {0.1, -0.05, 0.3};
    fsa_terrain t;
    uint64_t seed = 7;
    int k;
    (void)state;
    fill_terrain(&t, 0, 0, 4, 4, h_plane, p);
    for (k = 0; k < 200; ++k) {
        double x = 0.2 + 3.6 * test_uniform(&seed), y = 0.2 + 3.6 * test_uniform(&seed);
        double z, gx, gy;
        fsa_wheel_contact wc;
        assert_int_equal(fsa_terrain_height(&t, x, y, &z, &gx, &gy), FSA_OK);
        assert_int_equal(fsa_wheel_locus(&t, 0.0, x, y, 1, &wc), FSA_OK);
        assert_true(wc.z_m == z && wc.dzdx == gx && wc.dzdy == gy);
        assert_true(wc.contact.x == x && wc.contact.y == y && wc.contact.z == z);
        assert_true(isinf(wc.kink_m));
    }
}

/* On a plane of gradient (p0, p1) the ball touches along the normal n: the
 * centre is r / n_z above the point below it, the contact r n below it. */
static void test_locus_on_planes(void **state)
{
    static const double grads[][2] = {{0.0, 0.0}, {0.3, 0.0}, {0.0, -0.5}, {0.4, 0.4}};
    const double radii[] = {0.05, 0.12, 0.3, 0.6};
    size_t g, k;
    (void)state;
    for (g = 0; g < sizeof grads / sizeof grads[0]; ++g) {
        const double p[3] = {grads[g][0], grads[g][1], 0.2};
        fsa_terrain t;
        fsa_vec3 n = fsa_v3_unit(fsa_v3(-p[0], -p[1], 1.0));
        fill_terrain(&t, 0, 0, 4, 4, h_plane, p);
        for (k = 0; k < sizeof radii / sizeof radii[0]; ++k) {
            double r = radii[k], x = 2.013, y = 1.977, z = h_plane(x, y, p);
            fsa_wheel_contact wc;
            assert_int_equal(fsa_wheel_locus(&t, r, x, y, 1, &wc), FSA_OK);
            /* Heights are stored as float: 1e-7 m. */
            assert_close_abs(wc.z_m, z + r / n.z, 1e-7);
            /* Slopes: the float rounding of heights, 6e-8 m, over a cell,
             * times Catmull-Rom's derivative weights (<= 3): 4e-6. */
            assert_close_abs(wc.normal.x, n.x, 1e-5);
            assert_close_abs(wc.normal.y, n.y, 1e-5);
            assert_close_abs(wc.contact.x, x - r * n.x, 1e-5);
            assert_close_abs(wc.contact.y, y - r * n.y, 1e-5);
            assert_close_abs(wc.contact.z, wc.z_m - r * n.z, 1e-5);
            assert_true(isinf(wc.kink_m)); /* one face */
        }
    }
}

/* A crest of radius R: the centres on the circle of radius R + r about the
 * axis, normals radial; a trough of radius R > r: on the circle R - r
 * (within the bicubic's interpolation error on the 0.05 m grid: 2e-6 m in
 * height, 3e-4 in slope). And, exactly, the envelope: the locus gradient
 * is the terrain's at the contact, which lies r from the centre along the
 * normal; the brute-force dilation agrees. */
static void test_locus_on_cylinders(void **state)
{
    const double rr[] = {0.1, 0.2, 0.3};
    size_t k;
    int sign, i;
    (void)state;
    for (sign = 1; sign >= -1; sign -= 2) {
        const double p[2] = {3.0, (double)sign};
        fsa_terrain t;
        fill_terrain(&t, -2.0, 0, 2.0, 1.0, h_cylinder, p);
        for (k = 0; k < sizeof rr / sizeof rr[0]; ++k) {
            double r = rr[k], rl = p[0] + sign * r; /* the locus radius */
            for (i = -10; i <= 10; ++i) {
                double x = 0.1237 * i, zc, dz, gx, gy, arg;
                fsa_wheel_contact wc;
                assert_int_equal(fsa_wheel_locus(&t, r, x, 0.5, 1, &wc), FSA_OK);
                /* The axis at (0, -R) for the crest, (0, +R) for the trough. */
                zc = sign * (sqrt(rl * rl - x * x) - p[0]);
                dz = -sign * x / sqrt(rl * rl - x * x);
                assert_close_abs(wc.z_m, zc, 2e-6);
                assert_close_abs(wc.dzdx, dz, 3e-4);
                assert_close_abs(wc.dzdy, 0.0, 1e-7);
                assert_int_equal(fsa_terrain_height(&t, wc.contact.x, wc.contact.y, NULL, &gx, &gy),
                                 FSA_OK);
                assert_close_abs(wc.dzdx, gx, 1e-9);
                assert_close_abs(wc.contact.x, x - r * wc.normal.x, 1e-9);
                assert_close_abs(wc.contact.z, wc.z_m - r * wc.normal.z, 1e-9);
                assert_close_abs(wc.z_m, brute_locus(&t, r, x, 0.5, &arg), 1e-7);
                assert_true(isinf(wc.kink_m));
            }
        }
    }
}

/* A step of height H under a ball of radius r > H: on the floor the ball
 * meets the step's edge with its centre about sqrt(2 r H - H^2) before it
 * (the grid rounds the edge: where exactly, the brute-force dilation
 * says), a kink of the locus. kink_m is the distance to it within reach
 * (a cell), to 5 mm; beyond reach, no kink; the locus is the brute-force
 * one on both sides. */
static void test_locus_kink_at_a_step(void **state)
{
    const double p[2] = {0.1, 0.004}, r = 0.2, d = sqrt(2 * r * p[0] - p[0] * p[0]);
    fsa_terrain t;
    double xk, reach;
    int i, near = 0;
    (void)state;
    fill_terrain(&t, -1.5, 0, 1.5, 1.0, h_step, p);
    reach = fsa_wheel_kink_reach(&t, r);
    assert_close_abs(reach, CELL, 1e-12); /* one cell */
    xk = brute_kink(&t, r, -0.5, 0.2, 0.5);
    print_message("step H 0.1, r 0.2: kink at x = %.4f (sharp step: %.4f)\n", xk, -d);
    assert_true(fabs(xk + d) < 2 * CELL);
    for (i = 0; i <= 100; ++i) {
        double x = -0.6 + 0.008 * i, e = fabs(x - xk), arg;
        fsa_wheel_contact wc;
        assert_int_equal(fsa_wheel_locus(&t, r, x, 0.5, 1, &wc), FSA_OK);
        /* On the floor the dilation has one maximum: exact. Past the kink
         * the interpolant overshoots the step's top edge (Catmull-Rom, 1 %
         * of H) between nodes, a ripple the node search may miss: within
         * 2 % of H (wheel.h). */
        assert_close_abs(wc.z_m, brute_locus(&t, r, x, 0.5, &arg), x < xk - 0.01 ? 1e-6 : 0.02 * p[0]);
        if (e > reach + 0.002 && x < xk) {
            /* One face within reach on the floor. (On the top, past the
             * edge, the interpolant's overshoot and the flat beyond it
             * make a small kink of their own.) */
            assert_true(isinf(wc.kink_m));
        } else if (e < reach - 0.005) {
            /* Within a tenth of a cell: the node search can take the lower
             * face for a few mm past the tie (wheel.h). */
            assert_close_abs(wc.kink_m, e, 0.005);
            near++;
        }
    }
    assert_true(near >= 8);
    (void)d;
}

static void test_locus_errors(void **state)
{
    const double p[3] = {0.0, 0.0, 0.0};
    fsa_terrain t;
    fsa_wheel_contact wc;
    (void)state;
    fill_terrain(&t, 0, 0, 2, 2, h_plane, p);
    assert_int_equal(fsa_wheel_locus(&t, -0.1, 1, 1, 1, &wc), FSA_E_ARG);
    assert_int_equal(fsa_wheel_locus(&t, NAN, 1, 1, 1, &wc), FSA_E_ARG);
    assert_int_equal(fsa_wheel_locus(NULL, 0.1, 1, 1, 1, &wc), FSA_E_ARG);
    assert_int_equal(fsa_wheel_locus(&t, 0.1, 1, INFINITY, 1, &wc), FSA_E_ARG);
    /* More cells than the search may span. */
    assert_int_equal(fsa_wheel_locus(&t, CELL * (FSA_WHEEL_MAX_CELLS + 1), 1, 1, 1, &wc),
                     FSA_E_CAPACITY);
    /* The ball reaches off the map, or over an unknown cell. */
    assert_int_equal(fsa_wheel_locus(&t, 0.3, 0.2, 1, 1, &wc), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_terrain_set(&t, 22, 20, NAN), FSA_OK);
    assert_int_equal(fsa_wheel_locus(&t, 0.3, 1.0, 1.0, 1, &wc), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_wheel_locus(&t, 0.05, 1.5, 1.5, 1, &wc), FSA_OK);
}

/* ---- The vehicle on it ----------------------------------------------- */

static void test_wheel_radius_validation(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    (void)state;
    assert_true(v.wheel_radius_m == 0.0);
    v.wheel_radius_m = 0.3;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_OK);
    v.wheel_radius_m = -1e-3;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_E_VEH_GEOMETRY);
    v.wheel_radius_m = v.cg_height_m; /* the CG at the centres' height */
    assert_int_equal(fsa_vehicle_validate(&v), FSA_E_VEH_GEOMETRY);
    v.wheel_radius_m = NAN;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_E_VEH_GEOMETRY);
}

/* On a plane a ball wheel stands exactly as a point: the pose of r = 0
 * (CG h above the plane, contacts on it, its normal), both through the
 * closed-form placement and the terrain solve. */
static void test_pose_on_planes_is_r0(void **state)
{
    static const double grads[][2] = {{0.0, 0.0}, {0.25, 0.0}, {0.0, 0.3}, {-0.2, 0.15}};
    size_t g;
    int w, c;
    (void)state;
    for (g = 0; g < sizeof grads / sizeof grads[0]; ++g) {
        const double p[3] = {grads[g][0], grads[g][1], 0.1};
        fsa_vehicle v0 = wheeled(0.0), v1 = wheeled(0.25);
        fsa_pose a, b, c0, c1;
        fsa_terrain t;
        fsa_vec3 n = fsa_v3_unit(fsa_v3(-p[0], -p[1], 1.0));
        fill_terrain(&t, 0, 0, 5, 5, h_plane, p);
        assert_int_equal(fsa_pose_on_plane(&v0, fsa_v3(0, 0, 0.1), n, 2.5, 2.4, 0.3, &a), FSA_OK);
        assert_int_equal(fsa_pose_on_plane(&v1, fsa_v3(0, 0, 0.1), n, 2.5, 2.4, 0.3, &b), FSA_OK);
        assert_int_equal(fsa_pose_solve(&t, &v0, 2.5, 2.4, 0.3, 1e-10, &c0), FSA_OK);
        assert_int_equal(fsa_pose_solve(&t, &v1, 2.5, 2.4, 0.3, 1e-10, &c1), FSA_OK);
        /* CG h above the plane along its normal. */
        assert_close_abs((b.c.z - h_plane(b.c.x, b.c.y, p)) * n.z, v1.cg_height_m, 1e-12);
        for (c = 0; c < 3; ++c) {
            assert_close_abs(fsa_v3_dot(fsa_v3_sub(b.c, a.c), fsa_v3(c == 0, c == 1, c == 2)), 0.0, 1e-12);
            assert_close_abs(c1.c.z, c0.c.z, 1e-7);
        }
        for (w = 0; w < FSA_WHEELS; ++w) {
            assert_close_abs(fsa_v3_norm(fsa_v3_sub(b.contact[w], a.contact[w])), 0.0, 1e-12);
            /* Through the map (float heights; slopes to 4e-6, as above). */
            assert_close_abs(fsa_v3_norm(fsa_v3_sub(c1.contact[w], c0.contact[w])), 0.0, 1e-5);
            assert_close_abs(fsa_v3_norm(fsa_v3_sub(c1.normal[w], n)), 0.0, 1e-5);
            assert_close_abs(c1.contact[w].z, h_plane(c1.contact[w].x, c1.contact[w].y, p), 1e-7);
        }
        assert_int_equal(c1.kinks, 0);
    }
}

/* Level ground, straight: docs/model.md §Closed forms, case 1 for r > 0 along a path (the
 * wheel radius changes nothing on a plane). */
static void test_level_ground_case1(void **state)
{
    const double p[3] = {0.0, 0.0, 0.0};
    fsa_terrain t;
    fsa_vehicle v = wheeled(0.3);
    double a = v.cg_behind_front_m, b = v.wheelbase_m - a, h = v.cg_height_m;
    int n, i;
    (void)state;
    fill_terrain(&t, 0, 0, 6, 3, h_plane, p);
    n = run_path(&t, &v, 1.5, 4.5, 1.5, 0.1);
    for (i = 0; i < n; ++i) {
        fsa_point_result r;
        fsa_options o = fsa_options_default();
        assert_close_abs(g_pts[i].pose.c.z, h, 1e-9);
        assert_int_equal(fsa_eval_point(&v, &g_pts[i], &o, &r), FSA_OK);
        assert_close_rel(r.m.dsm_mps, v.v_max_mps, 1e-9, 1.0);
        assert_close_rel(r.m.ssm_mps2, G0 * fmin(v.mu_x, fmin(a / h, b / h)), 1e-9, 1.0);
    }
}

/* The top of a crest of radius R under wheels of radius r: docs/model.md §Closed forms, case 5
 * with R -> R + r, h -> h - r, in the quasi-3D planes and the exact model. */
static void test_crest_is_crest_of_r_plus_R(void **state)
{
    static const double cases[][2] = {{4.0, 0.3}, {5.0, 0.1}, {5.0, 0.3}, {2.5, 0.2}};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        const double p[2] = {cases[k][0], 1.0};
        double R = p[0], r = cases[k][1];
        fsa_vehicle v = wheeled(r), x3 = wheeled(r);
        double rc = sqrt((R + r) * (R + r) - v.wheelbase_m * v.wheelbase_m / 4.0) +
                    v.cg_height_m - r;
        double rc0 = sqrt(R * R - v.wheelbase_m * v.wheelbase_m / 4.0) + v.cg_height_m;
        fsa_terrain t;
        fsa_point_result res;
        fsa_options o = fsa_options_default();
        fsa_x3_work work;
        fsa_polygon total;
        int n, top, limit, exact;
        fill_terrain(&t, -2.4, 0, 2.4, 3, h_cylinder, p);
        n = run_path(&t, &v, -1.2, 1.2, 1.5, 0.05);
        top = n / 2;
        assert_close_abs(g_pts[top].x_m, 0.0, 1e-9);
        assert_int_equal(fsa_eval_point(&v, &g_pts[top], &o, &res), FSA_OK);
        print_message("crest R %.1f r %.1f: DSM %.5f, closed form %.5f (r ignored: %.5f)\n", R, r,
                      res.m.dsm_mps, sqrt(G0 * rc), sqrt(G0 * rc0));
        assert_close_rel(res.plane[FSA_PLANE_PITCH].m.dsm_mps, sqrt(G0 * rc), 0.01, 1.0);
        assert_close_rel(res.plane[FSA_PLANE_ROLL].m.dsm_mps, sqrt(G0 * rc), 0.01, 1.0);
        assert_close_rel(res.m.dsm_mps, sqrt(G0 * rc), 0.01, 1.0);
        /* Tighter than the gap to the point-wheel answer. */
        assert_true(fabs(res.m.dsm_mps - sqrt(G0 * rc)) < 0.25 * fabs(sqrt(G0 * rc) - sqrt(G0 * rc0)));
        /* The exact model on the same contacts. */
        x3.model.kind = FSA_MODEL_EXACT3D;
        assert_int_equal(fsa_model_eval_total(&x3, &g_pts[top], &t, &o, &work, &total, &limit, &exact),
                         FSA_OK);
        assert_close_rel(fsa_margins_of(&total, o.sdd_box_mps2, 1).dsm_mps, sqrt(G0 * rc), 0.01, 1.0);
        assert_int_equal(g_pts[top].pose.kinks, 0);
    }
}

/* The exact model's four wheels on a plane: as for r = 0. */
static void test_four_wheels_on_a_plane(void **state)
{
    const double p[3] = {0.2, -0.1, 0.0};
    fsa_terrain t;
    fsa_vehicle v0 = wheeled(0.0), v1 = wheeled(0.2);
    fsa_pose pose;
    fsa_vec3 c0[FSA_X3_WHEELS4], n0[FSA_X3_WHEELS4], c1[FSA_X3_WHEELS4], n1[FSA_X3_WHEELS4];
    int w;
    (void)state;
    fill_terrain(&t, 0, 0, 5, 5, h_plane, p);
    assert_int_equal(fsa_pose_solve(&t, &v1, 2.5, 2.5, 0.4, 1e-10, &pose), FSA_OK);
    assert_int_equal(fsa_x3_wheels4(&v0, &pose, &t, c0, n0), FSA_OK);
    assert_int_equal(fsa_x3_wheels4(&v1, &pose, &t, c1, n1), FSA_OK);
    for (w = 0; w < FSA_X3_WHEELS4; ++w) {
        assert_close_abs(fsa_v3_norm(fsa_v3_sub(c0[w], c1[w])), 0.0, 1e-6); /* float heights */
        assert_close_abs(fsa_v3_norm(fsa_v3_sub(n0[w], n1[w])), 0.0, 1e-7);
    }
}

/* Along a path over a step: the pose flags the wheel that meets the
 * kink, at the points whose centre is within reach of it, and no other. */
static void test_pose_flags_the_kink(void **state)
{
    const double p[2] = {0.1, 0.004}, r = 0.2;
    fsa_terrain t;
    fsa_vehicle v = wheeled(r);
    double reach, xk;
    int n, i, front = 0;
    (void)state;
    fill_terrain(&t, -3.0, 0, 2.0, 3, h_step, p);
    reach = fsa_wheel_kink_reach(&t, r);
    xk = brute_kink(&t, r, -0.5, 0.2, 1.5);
    n = run_path(&t, &v, -2.0, -0.5, 1.5, 0.05);
    for (i = 0; i < n; ++i) {
        /* The front wheel's centre: r from its contact along the normal. */
        double xf = g_pts[i].pose.contact[FSA_WHEEL_F].x + r * g_pts[i].pose.normal[FSA_WHEEL_F].x;
        double dist = fabs(xf - xk);
        int f = (g_pts[i].pose.kinks >> FSA_WHEEL_F) & 1;
        if (dist > reach + 0.06 && xf < xk) {
            assert_int_equal(f, 0); /* on the floor (the top: see above) */
        }
        if (dist < 0.5 * reach) {
            assert_int_equal(f, 1);
        }
        front += f;
        /* The rear wheels stay on the floor. */
        assert_int_equal(g_pts[i].pose.kinks & ~(1 << FSA_WHEEL_F), 0);
    }
    assert_true(front >= 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_r0_is_the_height_query),
        cmocka_unit_test(test_locus_on_planes),
        cmocka_unit_test(test_locus_on_cylinders),
        cmocka_unit_test(test_locus_kink_at_a_step),
        cmocka_unit_test(test_locus_errors),
        cmocka_unit_test(test_wheel_radius_validation),
        cmocka_unit_test(test_pose_on_planes_is_r0),
        cmocka_unit_test(test_level_ground_case1),
        cmocka_unit_test(test_crest_is_crest_of_r_plus_R),
        cmocka_unit_test(test_four_wheels_on_a_plane),
        cmocka_unit_test(test_pose_flags_the_kink),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
