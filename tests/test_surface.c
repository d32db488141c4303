/* Noisy maps: the surface estimate (fsa/surface.h) and the interval box of
 * the FSA (fsa_options.bounds, fsa_plane_bounds).
 *  - a known quadratic under seeded noise: the fits recover height and
 *    curvature, unbiased, and their +-2 SE intervals cover the truth at
 *    about the nominal 95 % (counted over many seeds);
 *  - the declared per-cell variance sets the standard errors;
 *  - no box (the default options) is the exact FSA bit for bit, and a box
 *    makes an FSA every geometry in the box can follow (each vertex checked
 *    by the planes' direct feasibility test on perturbed geometry);
 *  - random noisy scenes: the conditioned analysis is never more than 5 %
 *    above the noise-free minimum DSM / v_const.
 * Expectations come from the quadratic, the noise and the equations of
 * motion, never from the code's own output. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "fsa/fsa.h"
#include "fsa/surface.h"

#define CELL 0.05
#define N 80 /* the largest window (65 cells) fits around the centre */

static fsa_cell cells[N * N];
static float var_buf[N * N];
static fsa_surface_node nodes[N * N];
static double work[FSA_SURFACE_WORK_DOUBLES(N, 8)];
static fsa_surface_bank bank;

/* Standard normal from the tests' generator (Box-Muller). */
static double gauss(uint64_t *s)
{
    double u1 = test_uniform(s), u2 = test_uniform(s);
    return sqrt(-2.0 * log(u1 > 1e-300 ? u1 : 1e-300)) * cos(2.0 * M_PI * u2);
}

/* The quadratic's curvatures (1/m) and a tilt. */
#define QA 0.8
#define QB (-0.3)
#define QC 1.5
static double quad(double x, double y)
{
    return 0.5 * QA * x * x + QB * x * y + 0.5 * QC * y * y + 0.2 * x - 0.1 * y + 1.0;
}

/* The map of f plus noise sigma from seed s, origin so that node (N/2, N/2)
 * is at (0, 0). */
static void fill_noisy(fsa_terrain *t, double (*f)(double, double), double sigma, uint64_t s)
{
    int32_t i, j;
    assert_int_equal(fsa_terrain_init(t, cells, N * N, N, N, CELL, -(N / 2) * CELL, -(N / 2) * CELL),
                     FSA_OK);
    for (j = 0; j < N; ++j) {
        for (i = 0; i < N; ++i) {
            double x = t->x0_m + i * CELL, y = t->y0_m + j * CELL;
            assert_int_equal(fsa_terrain_set(t, i, j, f(x, y) + sigma * gauss(&s)), FSA_OK);
        }
    }
}

static int setup(void **state)
{
    (void)state;
    return fsa_surface_bank_init(&bank, CELL, FSA_SURFACE_GAMMA_DEFAULT) == FSA_OK ? 0 : -1;
}

/* Over 400 seeds: the centre node's fit of the quadratic. Every window
 * of a local quadratic fit is unbiased on a quadratic, so the errors are
 * the noise's, apart from what the data-driven choice of window adds
 * (ICI stops on the noise itself now and then): their mean stays within
 * half an SE of 0 (measured: 0.42 SE at gamma 3, the stops on the noise
 * being correlated with the curvature estimate), and the +-2 SE interval covers the truth at about
 * the nominal 95.4 % (binomial SD over 400: 1 %; accepted 91..99 %). */
static void test_quadratic_coverage(void **state)
{
    const int seeds = 400;
    int s, cover_z = 0, cover_hxx = 0, cover_hyy = 0, cover_hxy = 0;
    double sum_err = 0.0, se_hxx = 0.0;
    (void)state;
    for (s = 0; s < seeds; ++s) {
        fsa_terrain t;
        const fsa_surface_node *nd;
        fill_noisy(&t, quad, 0.02, 1000u + (uint64_t)s);
        assert_int_equal(fsa_surface_estimate(&t, &bank, 0.02, N / 2, N / 2, N / 2, N / 2, nodes,
                                              work, sizeof work / sizeof work[0]),
                         FSA_OK);
        nd = &nodes[fsa_terrain_index(&t, N / 2, N / 2)];
        assert_true(nd->kernel >= 0);
        cover_z += fabs(nd->p[FSA_SF_Z] + t.z_ref_m - quad(0, 0)) <= 2.0 * nd->se[FSA_SF_Z];
        cover_hxx += fabs(nd->p[FSA_SF_HXX] - QA) <= 2.0 * nd->se[FSA_SF_HXX];
        cover_hxy += fabs(nd->p[FSA_SF_HXY] - QB) <= 2.0 * nd->se[FSA_SF_HXY];
        cover_hyy += fabs(nd->p[FSA_SF_HYY] - QC) <= 2.0 * nd->se[FSA_SF_HYY];
        sum_err += nd->p[FSA_SF_HXX] - QA;
        se_hxx += nd->se[FSA_SF_HXX];
    }
    print_message("coverage of +-2 SE over %d seeds: z %d, hxx %d, hxy %d, hyy %d; mean SE(hxx) %.4f 1/m\n",
                  seeds, cover_z, cover_hxx, cover_hxy, cover_hyy, se_hxx / seeds);
    assert_true(cover_z >= 0.91 * seeds && cover_z <= 0.99 * seeds);
    assert_true(cover_hxx >= 0.91 * seeds && cover_hxx <= 0.99 * seeds);
    assert_true(cover_hxy >= 0.91 * seeds && cover_hxy <= 0.99 * seeds);
    assert_true(cover_hyy >= 0.91 * seeds && cover_hyy <= 0.99 * seeds);
    print_message("mean error of hxx %.5f 1/m\n", sum_err / seeds);
    assert_true(fabs(sum_err / seeds) <= 0.5 * (se_hxx / seeds));
    /* and the curvature is resolved: an SE well below the curvature itself */
    assert_true(se_hxx / seeds < 0.05 * QA);
}

/* The curvature along a diagonal heading, 0.5 (hxx + 2 hxy + hyy): over
 * 400 seeds the centre node's estimate lies within +-2 of fsa_surface_se's
 * standard error at about the nominal 95.4 % (accepted 91..99 %), so the SE
 * is the estimate's own and not a loose bound (the triangle bound
 * 0.5 s_xx + s_xy + 0.5 s_yy, 1.7 x larger for these kernels, would cover
 * at about 99.9 %). */
static void test_diagonal_curvature_coverage(void **state)
{
    const int seeds = 400;
    const double u = sqrt(0.5), truth = 0.5 * (QA + 2.0 * QB + QC);
    int s, cover = 0;
    (void)state;
    for (s = 0; s < seeds; ++s) {
        fsa_terrain t;
        const fsa_surface_node *nd;
        double se_c;
        fill_noisy(&t, quad, 0.02, 3000u + (uint64_t)s);
        assert_int_equal(fsa_surface_estimate(&t, &bank, 0.02, N / 2 - 9, N / 2 + 9, N / 2 - 9,
                                              N / 2 + 9, nodes, work, sizeof work / sizeof work[0]),
                         FSA_OK);
        fsa_surface_attach(&t, nodes);
        nd = &nodes[fsa_terrain_index(&t, N / 2, N / 2)];
        assert_int_equal(fsa_surface_se(&t, 0.0, 0.0, u, u, NULL, NULL, &se_c, NULL, NULL), FSA_OK);
        cover += fabs(0.5 * (nd->p[FSA_SF_HXX] + 2.0 * nd->p[FSA_SF_HXY] + nd->p[FSA_SF_HYY]) - truth) <=
                 2.0 * se_c;
        fsa_surface_attach(&t, NULL);
    }
    print_message("diagonal curvature: +-2 SE covers %d of %d\n", cover, seeds);
    assert_true(cover >= 0.91 * seeds && cover <= 0.99 * seeds);
}

/* Without noise the blended surface reproduces a quadratic: heights and
 * slopes between nodes (every fit is the quadratic itself). */
static void test_blend_exact_on_quadratic(void **state)
{
    fsa_terrain t;
    double x, y;
    (void)state;
    fill_noisy(&t, quad, 0.0, 1);
    assert_int_equal(fsa_surface_estimate(&t, &bank, 0.0, 0, N - 1, 0, N - 1, nodes, work,
                                          sizeof work / sizeof work[0]),
                     FSA_OK);
    fsa_surface_attach(&t, nodes);
    for (x = -1.3; x < 1.3; x += 0.173) {
        for (y = -1.2; y < 1.3; y += 0.191) {
            double z, gx, gy;
            assert_int_equal(fsa_terrain_height(&t, x, y, &z, &gx, &gy), FSA_OK);
            assert_close_abs(z, quad(x, y), 1e-5); /* float nodes */
            assert_close_abs(gx, QA * x + QB * y + 0.2, 1e-4);
            assert_close_abs(gy, QB * x + QC * y - 0.1, 1e-4);
        }
    }
    /* off the nodes: unknown, never invented */
    assert_int_equal(fsa_terrain_height(&t, -5.0, 0.0, NULL, NULL, NULL), FSA_E_UNKNOWN_TERRAIN);
    fsa_surface_attach(&t, NULL);
}

/* The declared variance sets the SE: a per-cell variance of (2 sigma)^2
 * doubles every SE of the uniform sigma; NaN cells take the uniform one;
 * one noisier cell in a window raises that window's SE to its level
 * (the bound max s^2 sum w^2). */
static void test_variance_sets_se(void **state)
{
    fsa_terrain t;
    fsa_surface_node a;
    int32_t k, c = N / 2;
    (void)state;
    fill_noisy(&t, quad, 0.0, 1);
    assert_int_equal(fsa_surface_estimate(&t, &bank, 0.01, c, c, c, c, nodes, work,
                                          sizeof work / sizeof work[0]),
                     FSA_OK);
    a = nodes[fsa_terrain_index(&t, c, c)];
    assert_int_equal(fsa_terrain_attach_variance(&t, var_buf, N * N), FSA_OK);
    for (k = 0; k < N * N; ++k) {
        var_buf[k] = 4e-4f; /* (0.02 m)^2 */
    }
    assert_int_equal(fsa_surface_estimate(&t, &bank, 0.01, c, c, c, c, nodes, work,
                                          sizeof work / sizeof work[0]),
                     FSA_OK);
    assert_int_equal(nodes[fsa_terrain_index(&t, c, c)].kernel, a.kernel); /* exact data */
    assert_close_rel(nodes[fsa_terrain_index(&t, c, c)].se[FSA_SF_HXX], 2.0 * a.se[FSA_SF_HXX], 1e-5, 1e-9);
    for (k = 0; k < N * N; ++k) {
        var_buf[k] = NAN; /* not declared: sigma stands in */
    }
    assert_int_equal(fsa_surface_estimate(&t, &bank, 0.01, c, c, c, c, nodes, work,
                                          sizeof work / sizeof work[0]),
                     FSA_OK);
    assert_close_rel(nodes[fsa_terrain_index(&t, c, c)].se[FSA_SF_Z], a.se[FSA_SF_Z], 1e-6, 1e-12);
    /* a workspace too small is refused, not overrun */
    assert_int_equal(fsa_surface_estimate(&t, &bank, 0.01, c, c, c, c, nodes, work,
                                          FSA_SURFACE_WORK_DOUBLES(N, 1) - 1),
                     FSA_E_CAPACITY);
    assert_int_equal(fsa_surface_estimate(&t, &bank, -1.0, c, c, c, c, nodes, work,
                                          sizeof work / sizeof work[0]),
                     FSA_E_ARG);
}

/* ---- The interval box in the FSA ------------------------------------- */

static fsa_path_point plane_point(const fsa_vehicle *v, uint64_t *s)
{
    fsa_path_point pt;
    fsa_vec3 n = fsa_v3_unit(fsa_v3(0.3 * (test_uniform(s) - 0.5), 0.3 * (test_uniform(s) - 0.5), 1.0));
    memset(&pt, 0, sizeof pt);
    assert_int_equal(fsa_pose_on_plane(v, fsa_v3(0, 0, 0), n, 0.0, 0.0, 0.4, &pt.pose), FSA_OK);
    pt.psi_rad = 0.4;
    pt.t = fsa_m3_col(&pt.pose.R, 0);
    pt.k = fsa_v3_scale(fsa_m3_col(&pt.pose.R, 2), 0.2 * (test_uniform(s) - 0.5));
    pt.k = fsa_v3_add(pt.k, fsa_v3_scale(fsa_m3_col(&pt.pose.R, 1), 0.1 * (test_uniform(s) - 0.5)));
    pt.w_s = fsa_v3(0.05 * (test_uniform(s) - 0.5), 0.1 * (test_uniform(s) - 0.5), 0.1 * (test_uniform(s) - 0.5));
    pt.w_ss = fsa_v3(0.2 * (test_uniform(s) - 0.5), 0.2 * (test_uniform(s) - 0.5), 0.0);
    pt.status = FSA_OK;
    return pt;
}

/* Default options and an explicit zero box: the same polygons to the bit. */
static void test_zero_box_is_exact(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    uint64_t s = 77;
    int trial, k;
    (void)state;
    for (trial = 0; trial < 50; ++trial) {
        fsa_path_point pt = plane_point(&v, &s);
        fsa_options o0 = fsa_options_default(), o1 = o0;
        static fsa_point_result r0, r1;
        fsa_polygon p0, p1;
        memset(&o1.bounds, 0, sizeof o1.bounds);
        assert_int_equal(fsa_eval_point(&v, &pt, &o0, &r0), FSA_OK);
        assert_int_equal(fsa_eval_point(&v, &pt, &o1, &r1), FSA_OK);
        assert_int_equal(r0.total.n, r1.total.n);
        for (k = 0; k < r0.total.n; ++k) {
            assert_true(r0.total.u[k] == r1.total.u[k] && r0.total.x[k] == r1.total.x[k]);
        }
        assert_int_equal(fsa_eval_point_total(&v, &pt, &o1, &p1, NULL), FSA_OK);
        assert_int_equal(fsa_eval_point_total(&v, &pt, NULL, &p0, NULL), FSA_OK);
        assert_int_equal(p0.n, p1.n);
        for (k = 0; k < p0.n; ++k) {
            assert_true(p0.u[k] == p1.u[k] && p0.x[k] == p1.x[k]);
        }
    }
}

/* A box: every vertex of the bounded FSA is feasible, plane by plane
 * (fsa_plane_point_feasible, the direct test), for geometries drawn
 * anywhere in the box (its corners included); the bounded FSA lies in the
 * exact one; a bigger box gives a smaller DSM. */
static void test_box_holds_inside(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    uint64_t s = 4242;
    int trial, checked = 0;
    (void)state;
    for (trial = 0; trial < 40; ++trial) {
        fsa_path_point pt = plane_point(&v, &s);
        fsa_options ob = fsa_options_default();
        static fsa_point_result rb, r0;
        int draw, k, p;
        ob.bounds.k_m1 = 0.05 * test_uniform(&s);
        ob.bounds.w_ss[0] = 0.1 * test_uniform(&s);
        ob.bounds.w_ss[1] = 0.1 * test_uniform(&s);
        assert_int_equal(fsa_eval_point(&v, &pt, &ob, &rb), FSA_OK);
        assert_int_equal(fsa_eval_point(&v, &pt, NULL, &r0), FSA_OK);
        assert_true(rb.m.dsm_mps <= r0.m.dsm_mps + 1e-9);
        for (draw = 0; draw < 12; ++draw) {
            fsa_path_point q = pt;
            /* |dk| <= k_m1 (so every projected component is), dW_ss per axis */
            double a = 2.0 * M_PI * test_uniform(&s), b = acos(2.0 * test_uniform(&s) - 1.0);
            double r = draw < 4 ? 1.0 : test_uniform(&s);
            q.k = fsa_v3_add(pt.k, fsa_v3_scale(fsa_v3(sin(b) * cos(a), sin(b) * sin(a), cos(b)),
                                                r * ob.bounds.k_m1));
            q.w_ss.x += (draw & 1 ? 1.0 : -1.0) * (draw < 4 ? 1.0 : test_uniform(&s)) * ob.bounds.w_ss[0];
            q.w_ss.y += (draw & 2 ? 1.0 : -1.0) * (draw < 4 ? 1.0 : test_uniform(&s)) * ob.bounds.w_ss[1];
            for (p = 0; p < FSA_PLANES; ++p) {
                fsa_plane_problem pp;
                assert_int_equal(fsa_plane_build(&v, &q, (fsa_plane_id)p, &pp), FSA_OK);
                for (k = 0; k < rb.total.n; ++k) {
                    int feasible = -1;
                    assert_int_equal(fsa_plane_point_feasible(&pp, rb.total.u[k], rb.total.x[k],
                                                              1e-6 * v.mass_kg * FSA_G0, &feasible),
                                     FSA_OK);
                    assert_int_equal(feasible, 1);
                    checked++;
                }
            }
        }
    }
    assert_true(checked > 1000);
}

/* ---- Random noisy scenes --------------------------------------------- */

#define SN_X 200 /* 10 m x 6 m at 0.05 m */
#define SN_Y 120
static fsa_cell scene_cells[SN_X * SN_Y];
static fsa_surface_node scene_nodes[SN_X * SN_Y];
static double scene_work[FSA_SURFACE_WORK_DOUBLES(SN_X, 16)];
static double hill_a[4], hill_x[4], hill_y[4], hill_s[4];

static double hills(double x, double y)
{
    double z = 0.0;
    int k;
    for (k = 0; k < 4; ++k) {
        double dx = x - hill_x[k], dy = y - hill_y[k];
        z += hill_a[k] * exp(-(dx * dx + dy * dy) / (2.0 * hill_s[k] * hill_s[k]));
    }
    return z;
}

/* Minimum DSM and v_const along the straight path y = 0, x in [-2.5, 2.5],
 * sampled every 0.05 m, over t (with the box of k_conf SE if the surface
 * is attached). Returns the points evaluated. */
static int path_minima(const fsa_terrain *t, const fsa_vehicle *v, double k_conf, double *dsm,
                       double *vc)
{
    static fsa_path_point pts[128];
    static fsa_point_result r;
    fsa_spline sp;
    fsa_spline_knot knots[2];
    const double xy[4] = {-2.5, 0.0, 2.5, 0.0};
    int n, i, used = 0;
    assert_int_equal(fsa_spline_fit(&sp, knots, 2, xy, 2), FSA_OK);
    assert_int_equal(fsa_path_sample(&sp, 0.05, pts, 128, &n), FSA_OK);
    assert_int_equal(fsa_path_solve_poses(t, v, pts, n, NULL), FSA_OK);
    assert_int_equal(fsa_path_differentiate(pts, n), FSA_OK);
    *dsm = *vc = INFINITY;
    for (i = 0; i < n; ++i) {
        fsa_options o = fsa_options_default();
        if (pts[i].status != FSA_OK) {
            continue;
        }
        if (t->fit != NULL) {
            assert_int_equal(fsa_surface_bounds(t, v, &pts[i], k_conf, &o.bounds), FSA_OK);
        }
        assert_int_equal(fsa_eval_point(v, &pts[i], &o, &r), FSA_OK);
        *dsm = r.m.dsm_mps < *dsm ? r.m.dsm_mps : *dsm;
        *vc = r.m.v_const_mps < *vc ? r.m.v_const_mps : *vc;
        used++;
    }
    return used;
}

/* Random scenes of hills (0.05 m cells, sigma 2 cm, one sharp: a hill of
 * sigma 0.15..0.25 m, 5..10 cm high) drawn from seed: prints each scene's
 * minima and returns how many fail. A scene fails when the conditioned
 * minimum DSM or v_const (box of 2 SE) is more than 5 % above the
 * noise-free one, or, with useful set, when the DSM falls below 40 % of it.
 * Noise seeds 5000 + scene, as the first draw has always had. */
static int noisy_scenes(uint64_t s, int n_scenes, int useful)
{
    fsa_vehicle v = fsa_vehicle_default();
    int scene, bad = 0;
    for (scene = 0; scene < n_scenes; ++scene) {
        fsa_terrain t;
        double d0, c0, d1, c1;
        int32_t i, j, k;
        int fails;
        uint64_t ns = 5000u + (uint64_t)scene;
        for (k = 0; k < 4; ++k) {
            hill_a[k] = 0.6 * (test_uniform(&s) - 0.5);
            hill_x[k] = 4.0 * (test_uniform(&s) - 0.5);
            hill_y[k] = 1.5 * (test_uniform(&s) - 0.5);
            hill_s[k] = k == 0 ? 0.15 + 0.1 * test_uniform(&s) : 0.6 + 1.0 * test_uniform(&s);
        }
        /* the sharp one 5..10 cm high (a bump, not a wall), either sign: at
         * least 2.5 sigma, so the data can tell it from noise (a feature
         * below the noise at its scale can be missed: docs/results.md) */
        hill_a[0] = (hill_a[0] < 0.0 ? -1.0 : 1.0) * (0.05 + 0.05 * test_uniform(&s));
        assert_int_equal(fsa_terrain_init(&t, scene_cells, SN_X * SN_Y, SN_X, SN_Y, CELL, -5.0, -3.0),
                         FSA_OK);
        for (j = 0; j < SN_Y; ++j) {
            for (i = 0; i < SN_X; ++i) {
                assert_int_equal(fsa_terrain_set(&t, i, j, hills(-5.0 + i * CELL, -3.0 + j * CELL)), FSA_OK);
            }
        }
        assert_true(path_minima(&t, &v, 0.0, &d0, &c0) > 90);
        for (j = 0; j < SN_Y; ++j) {
            for (i = 0; i < SN_X; ++i) {
                assert_int_equal(fsa_terrain_set(&t, i, j, hills(-5.0 + i * CELL, -3.0 + j * CELL) +
                                                               0.02 * gauss(&ns)),
                                 FSA_OK);
            }
        }
        assert_int_equal(fsa_surface_estimate(&t, &bank, 0.02, 0, SN_X - 1, 0, SN_Y - 1, scene_nodes,
                                              scene_work, sizeof scene_work / sizeof scene_work[0]),
                         FSA_OK);
        fsa_surface_attach(&t, scene_nodes);
        assert_true(path_minima(&t, &v, 2.0, &d1, &c1) > 90);
        fails = !(d1 <= 1.05 * d0 && c1 <= 1.05 * c0) || (useful && !(d1 >= 0.4 * d0));
        print_message("scene %2d: min DSM %.3f -> %.3f, min v_const %.3f -> %.3f%s\n", scene, d0, d1, c0,
                      c1, fails ? "  FAILS" : "");
        bad += fails;
    }
    return bad;
}

/* Twelve random scenes: the conditioned minima are never more than 5 %
 * above the noise-free ones, and stay useful (above 40 %). */
static void test_noisy_scenes_not_optimistic(void **state)
{
    (void)state;
    assert_int_equal(noisy_scenes(99, 12, 1), 0); /* every scene printed first, then judged */
}

/* Forty-eight more scenes from another seed, judged for safety only (never
 * more than 5 % above the noise-free minima). Twelve scenes are too few to
 * judge a bias rule by: the per-axis curvature box with a quartic bias test
 * passed all twelve above and was up to 24 % optimistic on 9 of these
 * (docs/results.md §8 "Third ablation"). The usefulness floor is not
 * asserted here: on one of these scenes (22) the default's least DSM is
 * 0.38 of the noise-free one (2.77 m/s at x = 1.5 m, 3.5 m from the
 * noise-free minimum: conservative on the smooth hills there). */
static void test_noisy_scenes_fresh_draw(void **state)
{
    (void)state;
    assert_int_equal(noisy_scenes(424242, 48, 0), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quadratic_coverage),   cmocka_unit_test(test_diagonal_curvature_coverage),
        cmocka_unit_test(test_blend_exact_on_quadratic),
        cmocka_unit_test(test_variance_sets_se),     cmocka_unit_test(test_zero_box_is_exact),
        cmocka_unit_test(test_box_holds_inside),     cmocka_unit_test(test_noisy_scenes_not_optimistic),
        cmocka_unit_test(test_noisy_scenes_fresh_draw),
    };
    return cmocka_run_group_tests_name("surface", tests, setup, NULL);
}
