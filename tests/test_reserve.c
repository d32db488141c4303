/* The load reserve (fsa_vehicle.load_reserve, docs/model.md §Load reserve):
 * every contact keeps R_i = eta x its static share of m g0 on level ground
 * as normal force, and only the rest carries friction.
 *
 *  - Closed forms, both models (expected values from moment balances,
 *    never from the code):
 *      level straight: the rear wheels' load is m (g0 a - d h) / L while
 *        braking at d; keeping eta m g0 a / L of it gives
 *        d <= (1 - eta) g0 a / h, and friction on the rest
 *        mu_x (1 - eta) m g0 gives d <= (1 - eta) mu_x g0 (accelerating:
 *        b instead of a, the front wheel's load);
 *      level circle, quasi-3D roll plane: the inner rear wheel's load is
 *        m g0 / 2 - m (v^2 / rho) h / T, keeping eta m g0 / 2:
 *        v^2 <= (1 - eta) rho g0 T / (2 h); friction (1 - eta) mu_y g0 rho;
 *      level circle, exact tricycle (tips about F-RR): on level ground the
 *        static shares balance gravity's force and moment, so the reserve
 *        forces are eta times the static support and the problem is the
 *        one of gravity (1 - eta) g0: v^2 = (1 - eta) rho g0 a T / (2 h L).
 *  - eta = 0 against eta > 0 (the shift is taken only when it is not 0)
 *    and against the eta = 0 closed forms of tests/test_closed_form.c.
 *  - Property: at every vertex of the FSA with a reserve, on a side
 *    slope and a general point, the forces exist with N_i >= R_i and
 *    friction within mu (N_i - R_i): for the planes by an independent
 *    solve of E phi = U sdd + V sd^2 + Q (particular solution plus null
 *    vector, an interval in its multiple), for the exact model by the LP
 *    at the vertex, its forces f_i = R_i n_i + f_i' checked in the
 *    Newton-Euler equations written out here.
 *  - Bad input: eta outside [0, 0.5] or not finite is refused. */
#include "support.h"
#include "points.h"

#include <string.h>

#include "fsa/exact3d.h"
#include "fsa/fsa.h"
#include "fsa/model.h"
#include "fsa/planes.h"

#define G0 FSA_G0
#define EXACT 1e-9
#define X3_EXACT 1e-6

static double dmin(double a, double b) { return a < b ? a : b; }

static const fsa_vec3 ZERO = {0.0, 0.0, 0.0};
static const fsa_vec3 UP = {0.0, 0.0, 1.0};

static fsa_path_point straight_point(const fsa_vehicle *v)
{
    return point_on_plane(v, UP, 0, 0, 0, fsa_v3(1, 0, 0), ZERO, ZERO, ZERO);
}

static fsa_path_point circle_point(const fsa_vehicle *v, double rho)
{
    return point_on_plane(v, UP, rho, 0, M_PI / 2, fsa_v3(0, 1, 0), fsa_v3(-1.0 / rho, 0, 0),
                       fsa_v3(0, 0, 1.0 / rho), ZERO);
}

/* Side slope gamma along the contour, falling to the right; turning
 * gently left and pitching (a general point: every plane loaded). */
static fsa_path_point general_point(const fsa_vehicle *v, double gamma)
{
    return point_on_plane(v, fsa_v3(0, -sin(gamma), cos(gamma)), 0, 0, 0, fsa_v3(1, 0, 0),
                       fsa_v3(0, 0.05, 0.02), fsa_v3(0.01, 0.02, 0.05), fsa_v3(0.0, 0.001, 0.002));
}

/* The general point with the wheels on differently tilted ground (a
 * crest under the front wheel, a rut under the left rear): the reserve
 * forces are no longer parallel, so their moment about the CG is not 0
 * (on a plane it is: the static shares balance gravity's moment). */
static fsa_path_point bumpy_point(const fsa_vehicle *v)
{
    fsa_path_point pt = general_point(v, 0.15);
    const fsa_mat3 *R = &pt.pose.R;
    fsa_vec3 ex = fsa_m3_col(R, 0), ey = fsa_m3_col(R, 1), ez = fsa_m3_col(R, 2);
    pt.pose.normal[FSA_WHEEL_F] = fsa_v3_unit(fsa_v3_add(ez, fsa_v3_scale(ex, 0.25)));
    pt.pose.normal[FSA_WHEEL_RL] = fsa_v3_unit(fsa_v3_add(ez, fsa_v3_scale(ey, -0.2)));
    pt.pose.normal[FSA_WHEEL_RR] = fsa_v3_unit(fsa_v3_add(ez, fsa_v3_scale(ex, -0.1)));
    return pt;
}

static fsa_point_result eval_q3(const fsa_vehicle *v, const fsa_path_point *pt)
{
    fsa_point_result r;
    assert_int_equal(fsa_eval_point(v, pt, NULL, &r), FSA_OK);
    return r;
}

static fsa_x3_work g_work;

static fsa_x3_result eval_x3(const fsa_vehicle *v, const fsa_path_point *pt, int four,
                             fsa_x3_problem *p)
{
    fsa_x3_options o = fsa_x3_options_default();
    fsa_x3_result r;
    if (four) {
        assert_int_equal(fsa_x3_build_four(v, pt, NULL, p), FSA_OK);
    } else {
        assert_int_equal(fsa_x3_build_tricycle(v, pt, p), FSA_OK);
    }
    assert_int_equal(fsa_x3_eval(p, &o, &g_work, &r), FSA_OK);
    assert_true(r.converged);
    return r;
}

static fsa_vehicle with_reserve(double eta)
{
    fsa_vehicle v = fsa_vehicle_default();
    v.load_reserve = eta;
    return v;
}

/* ---- Closed forms ------------------------------------------------------ */

/* Level straight, both models: sdd in (1 - eta) [-g0 min(mu_x, a/h),
 * g0 min(mu_x, b/h)] (file comment). mu_x 2: the tip limits bind. */
static void check_straight(const fsa_vehicle *v)
{
    double eta = v->load_reserve, a = v->cg_behind_front_m, b = v->wheelbase_m - a;
    double h = v->cg_height_m, lo, hi, x_mid = 0.5 * v->v_max_mps * v->v_max_mps;
    double want_lo = -(1.0 - eta) * G0 * dmin(v->mu_x, a / h);
    double want_hi = (1.0 - eta) * G0 * dmin(v->mu_x, b / h);
    fsa_path_point pt = straight_point(v);
    fsa_point_result q = eval_q3(v, &pt);
    fsa_x3_problem p;
    fsa_x3_result x = eval_x3(v, &pt, 0, &p);
    assert_true(fsa_polygon_u_range_at(&q.plane[FSA_PLANE_PITCH].poly, x_mid, 1e-9, &lo, &hi));
    assert_close_rel(lo, want_lo, EXACT, 1.0);
    assert_close_rel(hi, want_hi, EXACT, 1.0);
    assert_true(fsa_polygon_u_range_at(&x.poly, x_mid, 1e-9, &lo, &hi));
    assert_close_abs(lo, want_lo, X3_EXACT);
    assert_close_abs(hi, want_hi, X3_EXACT);
    print_message("RESERVE | straight | eta %.2f mu_x %.1f a %.2f h %.2f | sdd expected [%.6f, "
                  "%.6f] exact3d [%.6f, %.6f]\n",
                  eta, v->mu_x, a, h, want_lo, want_hi, lo, hi);
}

static void test_straight_braking(void **state)
{
    static const double etas[] = {0.0, 0.05, 0.1, 0.3, 0.5};
    int i;
    (void)state;
    for (i = 0; i < 5; ++i) {
        fsa_vehicle v = with_reserve(etas[i]);
        check_straight(&v);        /* friction limited: mu_x < a/h, b/h */
        v.mu_x = v.mu_y = 2.0;     /* tip limited: rear lift-off braking at (1 - eta) g0 a/h */
        check_straight(&v);
        v.cg_behind_front_m = 0.5; /* asymmetric: a/h 0.83, b/h 1.83 */
        check_straight(&v);
    }
}

static void test_level_circle(void **state)
{
    static const double etas[] = {0.0, 0.05, 0.1, 0.3, 0.5};
    const double rho = 8.0;
    int i;
    (void)state;
    for (i = 0; i < 5; ++i) {
        fsa_vehicle v = with_reserve(etas[i]);
        double eta = etas[i], L = v.wheelbase_m, a = v.cg_behind_front_m, T = v.track_m;
        double h = v.cg_height_m, want_x3, want_roll, want_yaw;
        fsa_path_point pt;
        fsa_point_result q;
        fsa_x3_problem p;
        fsa_x3_result x;
        v.cg_height_m = h = 1.0; /* roll tip limited: T/(2h) = 0.6 < mu_y */
        v.mu_y = 0.9;
        pt = circle_point(&v, rho);
        q = eval_q3(&v, &pt);
        x = eval_x3(&v, &pt, 0, &p);
        want_roll = sqrt((1.0 - eta) * rho * G0 * T / (2.0 * h));
        want_yaw = sqrt((1.0 - eta) * v.mu_y * G0 * rho);
        want_x3 = sqrt((1.0 - eta) * rho * G0 * a * T / (2.0 * h * L));
        assert_close_rel(q.plane[FSA_PLANE_ROLL].m.dsm_mps, want_roll, EXACT, 1.0);
        assert_close_rel(q.plane[FSA_PLANE_YAW].m.v_const_mps, want_yaw, EXACT, 1.0);
        assert_close_abs(x.m.v_const_mps, want_x3, X3_EXACT);
        print_message("RESERVE | circle rho 8, h 1, mu_y 0.9 | eta %.2f | roll DSM expected %.6f "
                      "computed %.6f | yaw v(sdd=0) %.6f / %.6f | exact3d v_top %.6f / %.6f\n",
                      eta, want_roll, q.plane[FSA_PLANE_ROLL].m.dsm_mps, want_yaw,
                      q.plane[FSA_PLANE_YAW].m.v_const_mps, want_x3, x.m.v_const_mps);
    }
}

/* Four wheels on the level circle, mu 2: the outer edge FR-RR, the
 * roll limit of the rear track, scaled like g0: (1 - eta) rho g0 T/(2h). */
static void test_four_wheel_circle(void **state)
{
    fsa_vehicle v = with_reserve(0.2);
    const double rho = 8.0;
    double want = sqrt(0.8 * G0 * rho * v.track_m / (2.0 * v.cg_height_m));
    fsa_path_point pt;
    fsa_x3_problem p;
    fsa_x3_result x;
    (void)state;
    v.mu_x = v.mu_y = 2.0;
    pt = circle_point(&v, rho);
    x = eval_x3(&v, &pt, 1, &p);
    assert_close_abs(x.m.dsm_mps, want, X3_EXACT);
    assert_close_abs(x.m.v_const_mps, want, X3_EXACT);
}

/* ---- eta = 0 is today's model ----------------------------------------- */

/* At eta = 0 the reserve terms are skipped: the eta = 0 closed forms of
 * docs/model.md hold exactly as before (tests/test_closed_form.c), and a
 * vanishing reserve (eta = 1e-300, which takes the shifted route) gives
 * the same polygons to rounding. */
static void test_zero_is_today(void **state)
{
    fsa_vehicle v0 = with_reserve(0.0), vt = with_reserve(1e-300);
    fsa_path_point pt = general_point(&v0, 0.2);
    fsa_point_result a = eval_q3(&v0, &pt), b = eval_q3(&vt, &pt);
    fsa_x3_problem p;
    fsa_x3_result xa, xb;
    int i;
    (void)state;
    assert_int_equal(a.total.n, b.total.n);
    assert_true(a.total.n >= 3);
    for (i = 0; i < a.total.n; ++i) {
        assert_close_abs(a.total.u[i], b.total.u[i], 1e-12);
        assert_close_abs(a.total.x[i], b.total.x[i], 1e-12);
    }
    xa = eval_x3(&v0, &pt, 1, &p);
    for (i = 0; i < p.n_contacts; ++i) {
        assert_true(p.contact[i].reserve_n == 0.0);
    }
    xb = eval_x3(&vt, &pt, 1, &p);
    assert_int_equal(xa.poly.n, xb.poly.n);
    for (i = 0; i < xa.poly.n; ++i) {
        assert_close_abs(xa.poly.u[i], xb.poly.u[i], 1e-9);
        assert_close_abs(xa.poly.x[i], xb.poly.x[i], 1e-9);
    }
}

/* ---- Property: the forces at every vertex keep the reserve ------------- */

/* Solve the 3x3 system M y = r (columns m0, m1, m2) by Cramer's rule. */
static int solve3(fsa_vec3 m0, fsa_vec3 m1, fsa_vec3 m2, fsa_vec3 r, double y[3])
{
    double det = fsa_v3_dot(m0, fsa_v3_cross(m1, m2));
    if (fabs(det) < 1e-12) {
        return 0;
    }
    y[0] = fsa_v3_dot(r, fsa_v3_cross(m1, m2)) / det;
    y[1] = fsa_v3_dot(m0, fsa_v3_cross(r, m2)) / det;
    y[2] = fsa_v3_dot(m0, fsa_v3_cross(m1, r)) / det;
    return 1;
}

/* Is (u, x) feasible for plane problem pp with the reserves R[2] kept
 * (cone: along d1; box: loads N_box[2] for friction)? Written from the
 * equations of motion (docs/model.md §Planes): E phi = U u + V x + Q with
 * E's columns (d, r x d); phi = phi_p + lambda nu; every friction row an
 * interval in lambda; tol newton of slack. */
static int plane_feasible_with_reserve(const fsa_plane_problem *pp, const double R[2],
                                       const double n_box[2], double u, double x, double tol)
{
    fsa_vec3 col[4], rhs;
    double phi_p[4] = {0, 0, 0, 0}, nu[4], y[3] = {0, 0, 0}, lo = -INFINITY, hi = INFINITY;
    int i, k, skip = 3;
    for (i = 0; i < 2; ++i) {
        const fsa_plane_contact *c = &pp->contact[i];
        col[2 * i] = fsa_v3(c->d1.a, c->d1.b, fsa_v2_cross(c->r, c->d1));
        col[2 * i + 1] = fsa_v3(c->d2.a, c->d2.b, fsa_v2_cross(c->r, c->d2));
    }
    rhs = fsa_v3(pp->mass_kg * (pp->t.a * u + pp->k.a * x - pp->g.a),
                 pp->mass_kg * (pp->t.b * u + pp->k.b * x - pp->g.b),
                 pp->inertia_kgm2 * (pp->w_s * u + pp->w_ss * x));
    /* Null vector: the signed minors; particular solution with phi_skip = 0
     * for the best conditioned complement. */
    nu[0] = fsa_v3_dot(col[1], fsa_v3_cross(col[2], col[3]));
    nu[1] = -fsa_v3_dot(col[0], fsa_v3_cross(col[2], col[3]));
    nu[2] = fsa_v3_dot(fsa_v3_cross(col[0], col[1]), col[3]);
    nu[3] = -fsa_v3_dot(fsa_v3_cross(col[0], col[1]), col[2]);
    for (k = 0; k < 4; ++k) {
        skip = fabs(nu[k]) > fabs(nu[skip]) ? k : skip;
    }
    {
        fsa_vec3 m[3];
        int n = 0, idx[3];
        for (k = 0; k < 4; ++k) {
            if (k != skip) {
                idx[n] = k;
                m[n++] = col[k];
            }
        }
        assert_true(solve3(m[0], m[1], m[2], rhs, y));
        for (k = 0; k < 3; ++k) {
            phi_p[idx[k]] = y[k];
        }
    }
    /* Rows s . phi + c <= tol as lambda intervals. */
    for (i = 0; i < 2; ++i) {
        const fsa_plane_contact *c = &pp->contact[i];
        double rows[4][3]; /* (coefficient of phi_1, of phi_2, constant) */
        int nr = 0, j;
        if (pp->friction == FSA_FRICTION_CONE) {
            /* +-phi_2 <= mu (phi_1 - R), phi_1 >= R */
            rows[nr][0] = -c->mu2, rows[nr][1] = 1.0, rows[nr++][2] = c->mu2 * R[i];
            rows[nr][0] = -c->mu2, rows[nr][1] = -1.0, rows[nr++][2] = c->mu2 * R[i];
            rows[nr][0] = -1.0, rows[nr][1] = 0.0, rows[nr++][2] = R[i];
        } else {
            rows[nr][0] = 1.0, rows[nr][1] = 0.0, rows[nr++][2] = -c->mu1 * n_box[i];
            rows[nr][0] = -1.0, rows[nr][1] = 0.0, rows[nr++][2] = -c->mu1 * n_box[i];
            rows[nr][0] = 0.0, rows[nr][1] = 1.0, rows[nr++][2] = -c->mu2 * n_box[i];
            rows[nr][0] = 0.0, rows[nr][1] = -1.0, rows[nr++][2] = -c->mu2 * n_box[i];
        }
        for (j = 0; j < nr; ++j) {
            double val = rows[j][0] * phi_p[2 * i] + rows[j][1] * phi_p[2 * i + 1] + rows[j][2];
            double slope = rows[j][0] * nu[2 * i] + rows[j][1] * nu[2 * i + 1];
            if (fabs(slope) < 1e-12) {
                if (val > tol) {
                    return 0;
                }
            } else if (slope > 0) {
                hi = dmin(hi, (tol - val) / slope);
            } else {
                lo = -dmin(-lo, (val - tol) / slope);
            }
        }
    }
    return lo <= hi;
}

/* Every vertex of each plane's FSA with reserve eta keeps the reserve. */
static void check_planes_vertices(const fsa_vehicle *v, const fsa_path_point *pt)
{
    fsa_point_result r = eval_q3(v, pt);
    const double g_k = G0 * pt->pose.R.m[2][2], w = v->mass_kg * G0, eta = v->load_reserve;
    const double b_l = (v->wheelbase_m - v->cg_behind_front_m) / v->wheelbase_m;
    int id, i, checked = 0, outside = 0;
    for (id = 0; id < FSA_PLANES; ++id) {
        fsa_plane_problem pp;
        double R[2], nb[2] = {0.5 * v->mass_kg * g_k - 0.5 * eta * w,
                              0.5 * v->mass_kg * g_k - 0.5 * eta * w};
        assert_int_equal(fsa_plane_build(v, pt, (fsa_plane_id)id, &pp), FSA_OK);
        R[0] = id == FSA_PLANE_PITCH ? eta * w * b_l : 0.5 * eta * w;
        R[1] = id == FSA_PLANE_PITCH ? eta * w * (1.0 - b_l) : 0.5 * eta * w;
        for (i = 0; i < r.plane[id].poly.n; ++i) {
            double u = r.plane[id].poly.u[i], x = r.plane[id].poly.x[i];
            int ok = 0;
            assert_int_equal(fsa_plane_point_feasible(&pp, u, x, 1e-6 * w, &ok), FSA_OK);
            assert_true(ok);
            assert_true(plane_feasible_with_reserve(&pp, R, nb, u, x, 1e-6 * w));
            ++checked;
        }
        /* Not vacuous: vertices pushed out by 1 % break a row (those on
         * the box may not: the check has no box). */
        for (i = 0; i < r.plane[id].poly.n; ++i) {
            outside += !plane_feasible_with_reserve(&pp, R, nb, 1.01 * r.plane[id].poly.u[i],
                                                    1.01 * r.plane[id].poly.x[i], 1e-6 * w);
        }
    }
    assert_true(checked >= 9);
    assert_true(outside > 0);
}

/* At (u, x), the LP of the eta problem p fixed there: its contact forces
 * f_i = R_i n_i + f_i' satisfy the Newton-Euler equations with the
 * motion's wrench (written out here, exact3d.h's equations), and
 * N_i = f_i . n_i >= R_i. */
static void check_x3_point(const fsa_x3_problem *p, double u, double x)
{
    fsa_x3_options o = fsa_x3_options_default();
    fsa_lp *lp = &g_work.lp;
    fsa_lp_result res = FSA_LP_ITER_LIMIT;
    fsa_vec3 f_sum = ZERO, m_sum = ZERO, want_f, want_m;
    double m = p->mass_kg;
    int i, k;
    double ray[FSA_X3_MAX_CONTACTS * FSA_X3_MAX_SIDES][3];
    assert_int_equal(fsa_x3_lp_setup(p, &o, lp), FSA_OK);
    /* The rays (force part of each column) before the solve consumes a. */
    for (k = 0; k < p->n_contacts * o.sides; ++k) {
        ray[k][0] = lp->a[0][2 + k];
        ray[k][1] = lp->a[1][2 + k];
        ray[k][2] = lp->a[2][2 + k];
    }
    lp->lo[0] = lp->hi[0] = u;
    lp->lo[1] = lp->hi[1] = x;
    assert_int_equal(fsa_lp_solve(lp, &res), FSA_OK);
    assert_int_equal(res, FSA_LP_OPTIMAL);
    for (i = 0; i < p->n_contacts; ++i) {
        fsa_vec3 n = fsa_v3_unit(p->contact[i].n), f = fsa_v3_scale(n, p->contact[i].reserve_n);
        fsa_vec3 fp = ZERO;
        for (k = 0; k < o.sides; ++k) {
            int j = i * o.sides + k;
            fp = fsa_v3_add(fp, fsa_v3_scale(fsa_v3(ray[j][0], ray[j][1], ray[j][2]),
                                             m * lp->z[2 + j]));
        }
        f = fsa_v3_add(f, fp);
        /* The reserve is kept; friction only on the rest (the inscribed
         * pyramid is inside the cone of N - R). */
        assert_true(fsa_v3_dot(f, n) >= p->contact[i].reserve_n - 1e-6 * m);
        {
            double nn = fsa_v3_dot(fp, n);
            fsa_vec3 tang = fsa_v3_sub(fp, fsa_v3_scale(n, nn));
            double mu = p->mu_x > p->mu_y ? p->mu_x : p->mu_y;
            assert_true(fsa_v3_norm(tang) <= mu * nn + 1e-6 * m);
        }
        f_sum = fsa_v3_add(f_sum, f);
        m_sum = fsa_v3_add(m_sum, fsa_v3_cross(p->contact[i].r, f));
    }
    /* sum f + m g = m (t u + k x); sum r x f = I (W_s u + W_ss x). */
    want_f = fsa_v3_scale(fsa_v3_sub(fsa_v3_add(fsa_v3_scale(p->t, u), fsa_v3_scale(p->k, x)), p->g), m);
    want_m = fsa_v3(p->inertia_kgm2.x * (p->w_s.x * u + p->w_ss.x * x),
                    p->inertia_kgm2.y * (p->w_s.y * u + p->w_ss.y * x),
                    p->inertia_kgm2.z * (p->w_s.z * u + p->w_ss.z * x));
    assert_true(fsa_v3_norm(fsa_v3_sub(f_sum, want_f)) <= 1e-6 * m * G0);
    assert_true(fsa_v3_norm(fsa_v3_sub(m_sum, want_m)) <= 1e-6 * m * G0);
}

static void check_x3_vertices(const fsa_vehicle *v, const fsa_path_point *pt, int four)
{
    fsa_x3_problem p;
    fsa_x3_result r = eval_x3(v, pt, four, &p);
    double cu = 0.0, cx = 0.0;
    int i;
    assert_true(r.poly.n >= 3);
    for (i = 0; i < p.n_contacts; ++i) {
        double share = fsa_vehicle_static_share(v, p.n_contacts, i);
        assert_close_rel(p.contact[i].reserve_n, v->load_reserve * share * v->mass_kg * G0, 1e-12, 1.0);
    }
    for (i = 0; i < r.poly.n; ++i) {
        cu += r.poly.u[i] / r.poly.n;
        cx += r.poly.x[i] / r.poly.n;
    }
    for (i = 0; i < r.poly.n; ++i) {
        /* 1e-7 towards the centroid: inside the LP's 1e-9 tolerance. */
        check_x3_point(&p, r.poly.u[i] + 1e-7 * (cu - r.poly.u[i]),
                       r.poly.x[i] + 1e-7 * (cx - r.poly.x[i]));
    }
}

static void test_vertices_keep_reserve(void **state)
{
    static const double etas[] = {0.05, 0.1, 0.3};
    int i, four;
    (void)state;
    for (i = 0; i < 3; ++i) {
        fsa_vehicle v = with_reserve(etas[i]);
        fsa_path_point side = general_point(&v, 0.15), circ = circle_point(&v, 8.0);
        fsa_path_point bumpy = bumpy_point(&v);
        check_planes_vertices(&v, &side);
        check_planes_vertices(&v, &circ);
        check_planes_vertices(&v, &bumpy);
        check_x3_vertices(&v, &bumpy, 0);
        for (four = 0; four < 2; ++four) {
            check_x3_vertices(&v, &side, four);
            check_x3_vertices(&v, &circ, four);
        }
    }
}

/* The exact FSA with a reserve lies inside the one without, on a slope
 * too (conservative: the reserve only removes states). */
static void test_reserve_shrinks(void **state)
{
    fsa_vehicle v0 = with_reserve(0.0), v1 = with_reserve(0.1);
    fsa_path_point pt = general_point(&v0, 0.2);
    fsa_x3_problem p;
    fsa_x3_result a = eval_x3(&v0, &pt, 0, &p), b = eval_x3(&v1, &pt, 0, &p);
    fsa_point_result qa = eval_q3(&v0, &pt), qb = eval_q3(&v1, &pt);
    int i;
    (void)state;
    for (i = 0; i < b.poly.n; ++i) {
        assert_true(fsa_polygon_contains(&a.poly, b.poly.u[i], b.poly.x[i], 1e-6));
    }
    for (i = 0; i < qb.total.n; ++i) {
        assert_true(fsa_polygon_contains(&qa.total, qb.total.u[i], qb.total.x[i], 1e-6));
    }
    assert_true(b.m.dsm_mps < a.m.dsm_mps);
    assert_true(qb.m.dsm_mps < qa.m.dsm_mps);
}

/* The map's interval box (fsa_x3_eval_boxed) rewrites the LP's force
 * rows: the load reserve must survive it. Level straight, mu_x 2: the
 * box of a small tilt and curvature error keeps the reserve's braking
 * limit (1 - eta) g0 a/h within the box's own effect (measured at
 * eta = 0 against its closed form), by both methods. */
static void test_boxed_keeps_reserve(void **state)
{
    static const fsa_x3_box_method method[2] = {FSA_X3_BOX_RESERVE, FSA_X3_BOX_CORNERS};
    fsa_geom_bounds b;
    int k, e;
    (void)state;
    memset(&b, 0, sizeof b);
    b.tilt_rad = 1e-4;
    b.k_m1 = 1e-4;
    for (k = 0; k < 2; ++k) {
        double shift0 = 0.0;
        for (e = 0; e < 2; ++e) {
            fsa_vehicle v = with_reserve(e ? 0.1 : 0.0);
            fsa_path_point pt;
            fsa_x3_options o = fsa_x3_options_default();
            fsa_x3_problem p;
            fsa_x3_result r;
            double lo, hi, want;
            v.mu_x = v.mu_y = 2.0;
            pt = straight_point(&v);
            o.box = method[k];
            want = -(1.0 - v.load_reserve) * G0 * v.cg_behind_front_m / v.cg_height_m;
            assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_OK);
            assert_int_equal(fsa_x3_eval_boxed(&p, &b, &o, &g_work, &r), FSA_OK);
            assert_true(fsa_polygon_u_range_at(&r.poly, 1.0, 1e-9, &lo, &hi));
            if (e == 0) {
                shift0 = lo - want; /* the box's own narrowing, >= 0 */
                assert_true(shift0 >= -X3_EXACT && shift0 < 0.05);
            } else {
                assert_close_abs(lo - want, shift0 * (1.0 - v.load_reserve), 0.02);
            }
        }
    }
}

static void test_bad_reserve(void **state)
{
    static const double bad[] = {-1e-9, 0.5000001, 1.0, NAN, INFINITY};
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = straight_point(&v);
    fsa_x3_problem p;
    fsa_point_result r;
    int i;
    (void)state;
    for (i = 0; i < 5; ++i) {
        v.load_reserve = bad[i];
        assert_int_equal(fsa_vehicle_validate(&v), FSA_E_VEH_RESERVE);
        assert_int_not_equal(fsa_eval_point(&v, &pt, NULL, &r), FSA_OK);
        assert_int_equal(fsa_x3_build_tricycle(&v, &pt, &p), FSA_E_ARG);
    }
    v.load_reserve = 0.5;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_straight_braking),
        cmocka_unit_test(test_level_circle),
        cmocka_unit_test(test_four_wheel_circle),
        cmocka_unit_test(test_zero_is_today),
        cmocka_unit_test(test_vertices_keep_reserve),
        cmocka_unit_test(test_reserve_shrinks),
        cmocka_unit_test(test_boxed_keeps_reserve),
        cmocka_unit_test(test_bad_reserve),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
