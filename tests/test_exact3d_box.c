/* The exact 3-D FSA under the map's interval box (fsa_x3_eval_boxed,
 * fsa/exact3d.h; docs/model.md §Exact3D "Map uncertainty").
 *
 *  - A zero box (and NULL) is fsa_x3_eval, bit for bit, also through
 *    fsa_model_eval_total.
 *  - Closed forms on the tricycle's level circle (it tips about F-RR; at
 *    sdd = 0 the contact forces' resultant F passes through the CG and
 *    must meet the ground inside the support triangle, friction slack):
 *      curvature box d: the worst corner is k = (-d, 1/rho + d, -d) and
 *        v^2 = (T a g0 / 2L) / (h (1/rho + d) + (T / 2L)(a + h) d);
 *      tilt box tau: gravity components in [-g0 sin tau, g0 sin tau]
 *        (x, y) and [-g0, -g0 cos tau] (z), the worst corner gives
 *        v^2 = rho ((T / 2L)(a cos tau - h sin tau) - h sin tau) g0 / h.
 *  - Properties on random problems (tricycle and four wheels on tilted
 *    planes, random k, W_s, W_ss, boxes): the boxed FSA is inside the
 *    exact FSA of every sampled geometry in the box (k and W_ss uniform,
 *    gravity rotated by a random angle <= tau about a random axis) and of
 *    every corner; and equals the intersection of the corners' FSAs,
 *    checked by an independent route: every vertex of it is feasible for
 *    each corner's LP with (sdd, sd^2) fixed (phase 1 alone, no
 *    projection), and a point a little outside each edge is infeasible
 *    for at least one corner. The corners' gravity ends are computed here
 *    from acos / cos, not the code's sum formulas.
 *  - Cost: LPs per point, printed. */
#include "support.h"
#include "points.h"

#include "fsa/exact3d.h"
#include "fsa/fsa.h"
#include "fsa/lp.h"
#include "fsa/model.h"

#define G0 FSA_G0
#define TOL 1e-6

static fsa_x3_work work;

/* Level circle of CG radius rho turning left, heading north at (rho, 0):
 * body curvature (0, 1/rho, 0). */
static fsa_path_point circle_point(const fsa_vehicle *v, double rho)
{
    fsa_path_point pt = point_on_plane(v, fsa_v3(0, 0, 1), 0, 0, M_PI / 2, fsa_v3(0, 1, 0),
                                    fsa_v3(-1.0 / rho, 0, 0), fsa_v3(0, 0, 1.0 / rho),
                                    fsa_v3(0, 0, 0));
    pt.x_m = rho;
    return pt;
}

static fsa_geom_bounds box_of(double k, double wx, double wy, double wz, double tilt)
{
    fsa_geom_bounds b;
    b.k_m1 = k;
    b.w_ss[0] = wx;
    b.w_ss[1] = wy;
    b.w_ss[2] = wz;
    b.tilt_rad = tilt;
    b.k_course_m1 = 0.0;
    return b;
}


static fsa_x3_result eval_plain(const fsa_x3_problem *p, const fsa_x3_options *o)
{
    fsa_x3_result r;
    assert_int_equal(fsa_x3_eval(p, o, &work, &r), FSA_OK);
    return r;
}

static fsa_x3_result eval_box(const fsa_x3_problem *p, const fsa_geom_bounds *b,
                              const fsa_x3_options *o)
{
    fsa_x3_result r;
    assert_int_equal(fsa_x3_eval_boxed(p, b, o, &work, &r), FSA_OK);
    return r;
}

/* ---- Zero box ---------------------------------------------------------- */

static void assert_same_result(const fsa_x3_result *a, const fsa_x3_result *b)
{
    int i;
    assert_int_equal(a->poly.n, b->poly.n);
    for (i = 0; i < a->poly.n; ++i) {
        assert_memory_equal(&a->poly.u[i], &b->poly.u[i], sizeof(double));
        assert_memory_equal(&a->poly.x[i], &b->poly.x[i], sizeof(double));
        assert_int_equal(a->poly.label[i], b->poly.label[i]);
    }
    assert_int_equal(a->n_lp, b->n_lp);
    assert_int_equal(a->pivots, b->pivots);
    assert_int_equal(a->converged, b->converged);
    assert_memory_equal(&a->m.dsm_mps, &b->m.dsm_mps, sizeof(double));
}

static void test_zero_box_bit_identical(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = point_on_plane(&v, fsa_v3_unit(fsa_v3(0.15, -0.2, 1.0)), 0, 0, 0.3,
                                    fsa_v3_unit(fsa_v3(cos(0.3), sin(0.3), 0.05)),
                                    fsa_v3(-0.04, 0.09, 0.02), fsa_v3(0.02, -0.03, 0.1),
                                    fsa_v3(0.01, 0.005, -0.02));
    fsa_x3_problem p;
    fsa_x3_options o = fsa_x3_options_default();
    fsa_geom_bounds zero = box_of(0, 0, 0, 0, 0);
    fsa_x3_result a, b, c;
    fsa_options opt = fsa_options_default();
    fsa_polygon total;
    int exact, i;
    (void)state;
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    a = eval_plain(&p, &o);
    b = eval_box(&p, &zero, &o);
    c = eval_box(&p, NULL, &o);
    assert_true(a.poly.n >= 3);
    assert_same_result(&a, &b);
    assert_same_result(&a, &c);
    /* the model route with the options' zero box */
    v.model.kind = FSA_MODEL_EXACT3D;
    o = fsa_model_x3_options(&v, &opt);
    a = eval_plain(&p, &o);
    assert_int_equal(fsa_model_eval_total(&v, &pt, NULL, &opt, &work, &total, NULL, &exact),
                     FSA_OK);
    assert_int_equal(total.n, a.poly.n);
    for (i = 0; i < total.n; ++i) {
        assert_memory_equal(&total.u[i], &a.poly.u[i], sizeof(double));
        assert_memory_equal(&total.x[i], &a.poly.x[i], sizeof(double));
    }
}

/* ---- Closed forms ------------------------------------------------------ */

static void test_circle_curvature_box(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double rho = 8.0;
    double L = v.wheelbase_m, a = v.cg_behind_front_m, T = v.track_m, h = v.cg_height_m;
    fsa_path_point pt = circle_point(&v, rho);
    fsa_x3_problem p;
    fsa_x3_options o = fsa_x3_options_default(), orsv = o;
    static const double d[4] = {0.002, 0.01, 0.03, 0.06};
    int i;
    (void)state;
    o.box = FSA_X3_BOX_CORNERS;
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    for (i = 0; i < 4; ++i) {
        fsa_geom_bounds b = box_of(d[i], 0, 0, 0, 0);
        fsa_x3_result r = eval_box(&p, &b, &o);
        double want = sqrt((T * a * G0 / (2.0 * L)) /
                           (h * (1.0 / rho + d[i]) + (T / (2.0 * L)) * (a + h) * d[i]));
        assert_true(r.converged);
        assert_int_equal(r.n_lp >= 8, 1); /* 8 corners (three force rows) */
        fsa_x3_result rr = eval_box(&p, &b, &orsv);
        assert_close_abs(r.m.v_const_mps, want, 1e-6);
        assert_true(rr.m.v_const_mps <= want + 1e-9);
        print_message("X3BOX | tricycle circle rho 8 | |dk| %.3f 1/m | v_const expected %.9f "
                      "corners %.9f (err %.1e) | reserve %.6f (%.2f %% below) | unboxed %.6f | "
                      "%d / %d LPs\n",
                      d[i], want, r.m.v_const_mps, r.m.v_const_mps - want, rr.m.v_const_mps,
                      100.0 * (1.0 - rr.m.v_const_mps / want),
                      sqrt(rho * G0 * a * T / (2.0 * h * L)), r.n_lp, rr.n_lp);
        assert_true(rr.m.v_const_mps >= 0.85 * want); /* the reserve's price: 10 % at 0.06 */
    }
}

static void test_circle_tilt_box(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    const double rho = 8.0;
    double L = v.wheelbase_m, a = v.cg_behind_front_m, T = v.track_m, h = v.cg_height_m;
    fsa_path_point pt = circle_point(&v, rho);
    fsa_x3_problem p;
    fsa_x3_options o = fsa_x3_options_default(), orsv = o;
    static const double tau[3] = {0.005, 0.02, 0.05};
    int i;
    (void)state;
    o.box = FSA_X3_BOX_CORNERS;
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    for (i = 0; i < 3; ++i) {
        fsa_geom_bounds b = box_of(0, 0, 0, 0, tau[i]);
        fsa_x3_result r = eval_box(&p, &b, &o);
        double want = sqrt(rho *
                           ((T / (2.0 * L)) * (a * cos(tau[i]) - h * sin(tau[i])) -
                            h * sin(tau[i])) * G0 / h);
        /* the physical worst tilt: gravity rotated by tau about the body x
         * axis, to the outside of the turn (-y): a rotation, inside the box */
        fsa_x3_problem q = p;
        fsa_x3_result rq, rr = eval_box(&p, &b, &orsv);
        q.g = fsa_v3(0.0, -G0 * sin(tau[i]), -G0 * cos(tau[i]));
        rq = eval_plain(&q, &o);
        assert_true(r.converged);
        assert_close_abs(r.m.v_const_mps, want, 1e-6);
        assert_true(r.m.v_const_mps <= rq.m.v_const_mps + 1e-9);
        assert_true(rr.m.v_const_mps <= want + 1e-9);
        print_message("X3BOX | tricycle circle rho 8 | tilt %.3f rad | v_const expected %.9f "
                      "corners %.9f (err %.1e) | reserve %.6f (%.2f %% below) | rolled by tilt "
                      "(a rotation) %.6f | %d / %d LPs\n",
                      tau[i], want, r.m.v_const_mps, r.m.v_const_mps - want, rr.m.v_const_mps,
                      100.0 * (1.0 - rr.m.v_const_mps / want), rq.m.v_const_mps, r.n_lp,
                      rr.n_lp);
        assert_true(rr.m.v_const_mps >= 0.9 * want);
    }
}

/* ---- Properties -------------------------------------------------------- */

/* A random problem: tricycle or four wheels (pose plane) on a plane
 * tilted up to 0.3 rad, random tangent slope, k, W_s, W_ss. */
static int random_problem(uint64_t *seed, fsa_vehicle *v, fsa_x3_problem *p)
{
    double ax = 0.3 * (2 * test_uniform(seed) - 1), ay = 0.3 * (2 * test_uniform(seed) - 1);
    double psi = 2 * M_PI * test_uniform(seed), sl = 0.1 * (2 * test_uniform(seed) - 1);
    fsa_vec3 n = fsa_v3_unit(fsa_v3(ax, ay, 1.0)), k, ws, wss, t;
    fsa_path_point pt;
    int four = test_uniform(seed) < 0.3;
    *v = fsa_vehicle_default();
    t = fsa_v3_unit(fsa_v3(cos(psi), sin(psi), sl));
    k = fsa_v3(0.15 * (2 * test_uniform(seed) - 1), 0.15 * (2 * test_uniform(seed) - 1),
               0.05 * (2 * test_uniform(seed) - 1));
    ws = fsa_v3(0.05 * (2 * test_uniform(seed) - 1), 0.05 * (2 * test_uniform(seed) - 1),
                0.15 * (2 * test_uniform(seed) - 1));
    wss = fsa_v3(0.05 * (2 * test_uniform(seed) - 1), 0.05 * (2 * test_uniform(seed) - 1),
                 0.05 * (2 * test_uniform(seed) - 1));
    pt = point_on_plane(v, n, 0, 0, psi, t, k, ws, wss);
    return four ? fsa_x3_build_four(v, &pt, NULL, p) == FSA_OK
                : fsa_x3_build_tricycle(v, &pt, p) == FSA_OK;
}

static fsa_geom_bounds random_box(uint64_t *seed)
{
    return box_of(0.03 * test_uniform(seed), 0.03 * test_uniform(seed),
                  0.03 * test_uniform(seed), test_uniform(seed) < 0.5 ? 0.0 : 0.02 * test_uniform(seed),
                  0.04 * test_uniform(seed));
}

/* Rodrigues: v rotated by angle th about unit axis e. */
static fsa_vec3 rotate(fsa_vec3 v, fsa_vec3 e, double th)
{
    return fsa_v3_add(fsa_v3_add(fsa_v3_scale(v, cos(th)), fsa_v3_scale(fsa_v3_cross(e, v), sin(th))),
                      fsa_v3_scale(e, fsa_v3_dot(e, v) * (1.0 - cos(th))));
}

/* Component ends of gravity over the cone of directions within tau:
 * g0 cos(alpha -+ tau) clamped, alpha = acos(g_i / g0). */
static void gravity_ends(double gi, double g0, double tau, double *lo, double *hi)
{
    double al = acos(fmax(-1.0, fmin(1.0, gi / g0)));
    *hi = g0 * cos(fmax(0.0, al - tau));
    *lo = g0 * cos(fmin(M_PI, al + tau));
}

/* Corner c's problem (bit i of 0..2: force row i's required force at its
 * top: k_i + dk and gravity at its bottom; bit 3+i: W_ss_i + dw_i). */
static fsa_x3_problem corner_problem(const fsa_x3_problem *p, const fsa_geom_bounds *b, int c)
{
    fsa_x3_problem q = *p;
    double g0 = fsa_v3_norm(p->g), kk[3] = {p->k.x, p->k.y, p->k.z},
           gg[3] = {p->g.x, p->g.y, p->g.z}, ww[3] = {p->w_ss.x, p->w_ss.y, p->w_ss.z};
    int i;
    for (i = 0; i < 3; ++i) {
        double lo, hi;
        int up = (c >> i) & 1;
        gravity_ends(gg[i], g0, b->tilt_rad, &lo, &hi);
        kk[i] += up ? b->k_m1 : -b->k_m1;
        gg[i] = b->tilt_rad > 0.0 ? (up ? lo : hi) : gg[i];
        ww[i] += ((c >> (3 + i)) & 1 ? 1.0 : -1.0) * b->w_ss[i];
    }
    q.k = fsa_v3(kk[0], kk[1], kk[2]);
    q.g = fsa_v3(gg[0], gg[1], gg[2]);
    q.w_ss = fsa_v3(ww[0], ww[1], ww[2]);
    return q;
}

/* Is (u, x) feasible for problem q (its LP with u and x fixed: phase 1
 * alone), within the LP's tolerance? */
static int point_feasible(const fsa_x3_problem *q, const fsa_x3_options *o, double u, double x)
{
    fsa_lp_result res;
    assert_int_equal(fsa_x3_lp_setup(q, o, &work.lp), FSA_OK);
    if (fabs(u) > o->sdd_box_mps2 || x < 0.0 || x > q->v_max_mps * q->v_max_mps) {
        return 0;
    }
    work.lp.lo[0] = work.lp.hi[0] = u;
    work.lp.lo[1] = work.lp.hi[1] = x;
    assert_int_equal(fsa_lp_solve(&work.lp, &res), FSA_OK);
    assert_true(res == FSA_LP_OPTIMAL || res == FSA_LP_INFEASIBLE);
    return res == FSA_LP_OPTIMAL;
}

static void test_random_inside_samples_and_corners(void **state)
{
    uint64_t seed = 0x5eed0b0cULL;
    fsa_x3_options o = fsa_x3_options_default(), orsv = o;
    int trial, tested = 0, nonempty = 0, lps = 0, lps_rsv = 0, corners_tested = 0;
    double worst_dsm = 1.0, sum_dsm = 0.0;
    int n_dsm = 0;
    (void)state;
    o.box = FSA_X3_BOX_CORNERS;
    for (trial = 0; trial < 60; ++trial) {
        fsa_vehicle v;
        fsa_x3_problem p;
        fsa_geom_bounds b = random_box(&seed);
        fsa_x3_result rb, r0;
        int s, c;
        if (!random_problem(&seed, &v, &p)) {
            continue;
        }
        ++tested;
        rb = eval_box(&p, &b, &o);
        r0 = eval_plain(&p, &o);
        lps += rb.n_lp;
        assert_polygon_inside(&rb.poly, &r0.poly, TOL);
        {   /* the reserve method: inside the exact answer */
            fsa_x3_result rr = eval_box(&p, &b, &orsv);
            lps_rsv += rr.n_lp;
            assert_polygon_inside(&rr.poly, &rb.poly, TOL);
            if (rb.m.dsm_mps > 0.5) {
                double q = rr.m.dsm_mps / rb.m.dsm_mps;
                worst_dsm = q < worst_dsm ? q : worst_dsm;
                sum_dsm += q;
                ++n_dsm;
            }
        }
        nonempty += rb.poly.n > 0;
        /* random geometries inside the box */
        for (s = 0; s < 10; ++s) {
            fsa_x3_problem q = p;
            fsa_vec3 e = fsa_v3_unit(fsa_v3(2 * test_uniform(&seed) - 1,
                                            2 * test_uniform(&seed) - 1,
                                            2 * test_uniform(&seed) - 1));
            fsa_x3_result rq;
            q.k = fsa_v3_add(p.k, fsa_v3(b.k_m1 * (2 * test_uniform(&seed) - 1),
                                         b.k_m1 * (2 * test_uniform(&seed) - 1),
                                         b.k_m1 * (2 * test_uniform(&seed) - 1)));
            q.w_ss = fsa_v3_add(p.w_ss, fsa_v3(b.w_ss[0] * (2 * test_uniform(&seed) - 1),
                                               b.w_ss[1] * (2 * test_uniform(&seed) - 1),
                                               b.w_ss[2] * (2 * test_uniform(&seed) - 1)));
            q.g = rotate(p.g, e, b.tilt_rad * test_uniform(&seed));
            rq = eval_plain(&q, &o);
            assert_polygon_inside(&rb.poly, &rq.poly, TOL);
        }
        /* every corner: inside its FSA; each vertex feasible for its LP */
        for (c = 0; c < 64; ++c) {
            fsa_x3_problem q = corner_problem(&p, &b, c);
            fsa_x3_result rq = eval_plain(&q, &o);
            int i;
            assert_polygon_inside(&rb.poly, &rq.poly, TOL);
            for (i = 0; i < rb.poly.n; ++i) {
                assert_true(point_feasible(&q, &o, rb.poly.u[i], rb.poly.x[i]));
            }
            ++corners_tested;
        }
        /* tight: just outside each edge some corner refuses the point */
        if (rb.poly.n >= 3) {
            int i;
            for (i = 0; i < rb.poly.n; ++i) {
                int j = (i + 1) % rb.poly.n, refused = 0;
                double du = rb.poly.u[j] - rb.poly.u[i], dx = rb.poly.x[j] - rb.poly.x[i];
                double len = sqrt(du * du + dx * dx), mu, mx;
                if (len < 1e-3) {
                    continue;
                }
                mu = 0.5 * (rb.poly.u[i] + rb.poly.u[j]) + 1e-4 * dx / len;
                mx = 0.5 * (rb.poly.x[i] + rb.poly.x[j]) - 1e-4 * du / len;
                for (c = 0; c < 64 && !refused; ++c) {
                    fsa_x3_problem q = corner_problem(&p, &b, c);
                    refused = !point_feasible(&q, &o, mu, mx);
                }
                assert_true(refused);
            }
        }
    }
    print_message("X3BOX | random: %d problems (%d non-empty boxed FSAs), %d corner checks, "
                  "mean %.1f LPs a boxed point (corners), %.1f (reserve) | reserve DSM / "
                  "corners DSM: mean %.4f, worst %.4f (%d points)\n",
                  tested, nonempty, corners_tested, (double)lps / (tested > 0 ? tested : 1),
                  (double)lps_rsv / (tested > 0 ? tested : 1), sum_dsm / (n_dsm > 0 ? n_dsm : 1),
                  worst_dsm, n_dsm);
    assert_true(tested >= 40);
    assert_true(nonempty >= 20);
    assert_true(sum_dsm / (n_dsm > 0 ? n_dsm : 1) >= 0.85);
}

/* The model route with a box: fsa_model_eval_total is fsa_x3_eval_boxed
 * of the same problem, below the unboxed DSM. */
static void test_model_route(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = circle_point(&v, 8.0);
    fsa_options opt = fsa_options_default();
    fsa_x3_problem p;
    fsa_x3_options o;
    fsa_x3_result r, r0;
    fsa_polygon total;
    int i, exact;
    (void)state;
    v.model.kind = FSA_MODEL_EXACT3D;
#if FSA_PLANE_BOUNDS
    opt.bounds = box_of(0.02, 0.01, 0.01, 0.0, 0.01);
    o = fsa_model_x3_options(&v, &opt);
    assert_int_equal(fsa_model_x3_problem(&v, &pt, NULL, &p), FSA_OK);
    r = eval_box(&p, &opt.bounds, &o);
    r0 = eval_plain(&p, &o);
    assert_int_equal(fsa_model_eval_total(&v, &pt, NULL, &opt, &work, &total, NULL, &exact),
                     FSA_OK);
    assert_int_equal(total.n, r.poly.n);
    for (i = 0; i < total.n; ++i) {
        assert_memory_equal(&total.u[i], &r.poly.u[i], sizeof(double));
        assert_memory_equal(&total.x[i], &r.poly.x[i], sizeof(double));
    }
    assert_true(r.m.dsm_mps < r0.m.dsm_mps);
    print_message("X3BOX | model route, circle 8, box k 0.02 W_ss 0.01 tilt 0.01 | DSM %.4f "
                  "(unboxed %.4f) | %d LPs\n",
                  r.m.dsm_mps, r0.m.dsm_mps, r.n_lp);
#else
    (void)p; (void)o; (void)r; (void)r0; (void)total; (void)i; (void)exact;
#endif
}

static void test_box_errors(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = circle_point(&v, 8.0);
    fsa_x3_problem p;
    fsa_x3_result r;
    fsa_geom_bounds b = box_of(-0.01, 0, 0, 0, 0.01);
    (void)state;
    assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
    assert_int_equal(fsa_x3_eval_boxed(&p, &b, NULL, &work, &r), FSA_E_ARG);
    assert_int_equal(r.poly.n, 0);
    b = box_of(0.01, NAN, 0, 0, 0);
    assert_int_equal(fsa_x3_eval_boxed(&p, &b, NULL, &work, &r), FSA_E_ARG);
    assert_int_equal(r.poly.n, 0);
    b = box_of(0.01, 0, 0, 0, 0);
    assert_int_equal(fsa_x3_eval_boxed(&p, &b, NULL, NULL, &r), FSA_E_ARG);
    assert_int_equal(r.poly.n, 0);
    assert_int_equal(fsa_x3_eval_boxed(NULL, &b, NULL, &work, &r), FSA_E_ARG);
    assert_int_equal(fsa_x3_eval_boxed(&p, &b, NULL, &work, NULL), FSA_E_ARG);
    /* a box so wide that nothing holds: empty, not an error */
    b = box_of(5.0, 0, 0, 0, 1.0);
    assert_int_equal(fsa_x3_eval_boxed(&p, &b, NULL, &work, &r), FSA_OK);
    assert_true(r.m.empty || r.m.dsm_mps < 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_box_bit_identical),
        cmocka_unit_test(test_circle_curvature_box),
        cmocka_unit_test(test_circle_tilt_box),
        cmocka_unit_test(test_random_inside_samples_and_corners),
        cmocka_unit_test(test_model_route),
        cmocka_unit_test(test_box_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
