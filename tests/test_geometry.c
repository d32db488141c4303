/* Polygon edge cases, degenerate planes, vehicle validation, pose solve. */
#include "support.h"

#include <string.h>

#include "fsa/fsa.h"
#include "fsa/reach.h"
#include "points.h"
#include "polygon_ref.h"

static fsa_halfplane hp(double a, double b, double c)
{
    fsa_halfplane h;
    assert_int_equal(fsa_halfplane_make(a, b, c, 7, &h), FSA_OK);
    return h;
}

static void test_polygon_parallel_duplicate_redundant(void **state)
{
    fsa_polygon p;
    fsa_halfplane h;
    double lo, hi;
    int k;
    (void)state;
    assert_int_equal(fsa_polygon_box(&p, -10, 10, 0, 100), FSA_OK);
    h = hp(1, 0, -3); /* u <= 3 */
    for (k = 0; k < 5; ++k) { /* duplicates change nothing */
        assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    }
    assert_int_equal(p.n, 4);
    h = hp(1, 0, -5); /* parallel and redundant */
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    assert_int_equal(p.n, 4);
    h = hp(-1, 0, -2); /* u >= -2, parallel opposite */
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    assert_true(fsa_polygon_u_range_at(&p, 50, 1e-9, &lo, &hi));
    assert_close_abs(lo, -2, 1e-12);
    assert_close_abs(hi, 3, 1e-12);
    assert_close_abs(fsa_polygon_area(&p), 5 * 100, 1e-9);
    /* A half-plane through a vertex exactly; then a corner cut. */
    h = hp(1, 1, -103); /* u + x <= 103 passes through (3, 100) */
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    assert_int_equal(p.n, 4);
    h = hp(1, 1, -101); /* cuts the corner (3, 100): (1, 100) - (3, 98) */
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    assert_int_equal(p.n, 5);
    assert_true(fsa_polygon_x_range_at(&p, 3.0, 1e-9, &lo, &hi));
    assert_close_abs(hi, 98, 1e-12);
    assert_true(fsa_polygon_contains(&p, 0, 99.5, 1e-9));
    assert_false(fsa_polygon_contains(&p, 2, 99.5, 1e-9));
    /* Parallel lines leaving nothing: empty. */
    h = hp(0, 1, -20); /* x <= 20 */
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    h = hp(0, -1, 30); /* x >= 30 */
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    assert_int_equal(p.n, 0);
    assert_false(fsa_polygon_contains(&p, 0, 25, 1));
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK); /* clipping empty stays empty */
    assert_int_equal(p.n, 0);
}

/* Opposite half-planes meeting on a line leave a segment, still non-empty. */
static void test_polygon_degenerate_segment(void **state)
{
    fsa_polygon p;
    fsa_halfplane h;
    double lo, hi;
    (void)state;
    assert_int_equal(fsa_polygon_box(&p, -10, 10, 0, 100), FSA_OK);
    h = hp(0, 1, -40);
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    h = hp(0, -1, 40);
    assert_int_equal(fsa_polygon_clip(&p, &h, 1e-9), FSA_OK);
    assert_true(p.n >= 1 && p.n <= 2);
    assert_close_abs(fsa_polygon_max_x(&p, NULL, NULL), 40, 1e-9);
    assert_true(fsa_polygon_u_range_at(&p, 40, 1e-9, &lo, &hi));
    assert_close_abs(lo, -10, 1e-9);
    assert_close_abs(hi, 10, 1e-9);
    assert_true(fsa_polygon_contains(&p, 3, 40, 1e-9));
    assert_false(fsa_polygon_contains(&p, 3, 41, 1e-9));
    assert_int_equal(fsa_halfplane_make(0, 0, 1, 0, &h), FSA_E_DEGENERATE);
    assert_int_equal(fsa_halfplane_make(NAN, 0, 1, 0, &h), FSA_E_ARG);
}

/* Reduction keeps a convex subset (inner approximation). */
static void test_polygon_reduce_inner(void **state)
{
    fsa_polygon p, q;
    int k, i;
    (void)state;
    assert_int_equal(fsa_polygon_box(&p, -10, 10, 0, 100), FSA_OK);
    for (k = 0; k < 24; ++k) { /* a near-circle of 28 vertices */
        double a = 2.0 * M_PI * (k + 0.5) / 24.0;
        fsa_halfplane h = hp(cos(a) / 9.0, sin(a) / 45.0, -1.0 - 0.05 / 9.0 * cos(a) * 0.0 - sin(a) * 50.0 / 45.0);
        assert_int_equal(fsa_polygon_clip(&p, &h, 1e-12), FSA_OK);
    }
    q = p;
    fsa_polygon_reduce(&q, 8);
    assert_int_equal(q.n, 8);
    assert_true(fsa_polygon_area(&q) <= fsa_polygon_area(&p) + 1e-9);
    assert_true(fsa_polygon_area(&q) > 0.5 * fsa_polygon_area(&p));
    for (i = 0; i < q.n; ++i) {
        assert_true(fsa_polygon_contains(&p, q.u[i], q.x[i], 1e-9));
    }
}

/* A full polygon (FSA_POLY_MAX_VERTS vertices) may still be clipped when
 * the clip does not add a vertex; one that would add one is refused and
 * leaves it as it was. */
static void test_polygon_clip_full(void **state)
{
    fsa_polygon p, q;
    double lo, hi;
    int k;
    (void)state;
    p.n = FSA_POLY_MAX_VERTS;
    for (k = 0; k < p.n; ++k) { /* a regular polygon of radius 1 about (0, 10) */
        double a = 2.0 * M_PI * k / p.n;
        p.u[k] = cos(a);
        p.x[k] = 10.0 + sin(a);
        p.label[k] = FSA_LABEL_BOX;
    }
    q = p;
    /* u <= 0.999 cuts one vertex: two crossings, one vertex more. */
    assert_int_equal(fsa_polygon_clip(&q, &(fsa_halfplane){1, 0, -0.999, 3}, 1e-9), FSA_E_CAPACITY);
    assert_int_equal(q.n, p.n);
    assert_true(memcmp(&q, &p, sizeof p) == 0);
    /* u <= 0.95 cuts the three vertices around u = 1 (cos 11.25 deg =
     * 0.98): one vertex fewer. */
    assert_int_equal(fsa_polygon_clip(&q, &(fsa_halfplane){1, 0, -0.95, 3}, 1e-9), FSA_OK);
    assert_int_equal(q.n, FSA_POLY_MAX_VERTS - 1);
    assert_true(fsa_polygon_u_range_at(&q, 10.0, 1e-9, &lo, &hi));
    assert_close_abs(hi, 0.95, 1e-12);
    assert_close_abs(lo, -1.0, 1e-12);
    /* A half-plane every vertex satisfies already cuts nothing. */
    assert_true(fsa_polygon_inside(&q, 1, 0, -0.95 - 1e-9));
    assert_false(fsa_polygon_inside(&q, 1, 0, -0.5));
}

/* ---- fsa_polygon_clip_held: the hold-robust cut ---------------------- */

/* A polygon from n vertices (counter-clockwise). */
static fsa_polygon poly_of(const double *u, const double *x, int n)
{
    fsa_polygon p;
    int i;
    p.n = n;
    for (i = 0; i < n; ++i) {
        p.u[i] = u[i];
        p.x[i] = x[i];
        p.label[i] = FSA_LABEL_BOX;
    }
    return p;
}

/* Box FSA ahead, |u| <= A, 0 <= x <= X: held over d, the slice at x is
 * u in [max(-A, -x / 2d), min(A, (X - x) / 2d)] (x + 2 d u in [0, X]);
 * with reached (a state stopping short is not held to it) [-A, min(A,
 * (X - x) / 2d)]: the box's floor is its slice at rest, [-A, A]. */
static void test_held_box_closed_form(void **state)
{
    const double A = 7.845, X = 25.0, d = 0.4;
    fsa_polygon p, ahead;
    double xs[] = {0.0, 1.0, 3.0, 10.0, 20.0, 24.0, 25.0}, lo, hi;
    int i, reached;
    (void)state;
    assert_int_equal(fsa_polygon_box(&ahead, -A, A, 0.0, X), FSA_OK);
    for (reached = 0; reached <= 1; ++reached) {
        p = ahead;
        assert_int_equal(fsa_polygon_clip_held(&p, &ahead, d, reached, 1e-9), FSA_OK);
        for (i = 0; i < (int)(sizeof xs / sizeof xs[0]); ++i) {
            double want_lo = reached ? -A : fmax(-A, -xs[i] / (2.0 * d));
            double want_hi = fmin(A, (X - xs[i]) / (2.0 * d));
            assert_true(fsa_polygon_u_range_at(&p, xs[i], 1e-9, &lo, &hi));
            assert_close_abs(lo, want_lo, 1e-9);
            assert_close_abs(hi, want_hi, 1e-9);
        }
        /* d = 0: the polygon's own rows cut nothing, bit for bit. */
        p = ahead;
        assert_int_equal(fsa_polygon_clip_held(&p, &ahead, 0.0, reached, 1e-9), FSA_OK);
        assert_true(memcmp(&p, &ahead, sizeof p) == 0);
    }
    /* The box's slice at rest is its floor; none above sd^2 = 0. */
    assert_true(fsa_polygon_floor(&ahead, &lo, &hi));
    assert_close_abs(lo, -A, 1e-12);
    assert_close_abs(hi, A, 1e-12);
    /* A polygon ahead without a floor (a minimum speed: sd^2 >= 1) takes
     * every row with reached too: nothing that stops short may pass. */
    assert_int_equal(fsa_polygon_box(&ahead, -A, A, 1.0, X), FSA_OK);
    assert_false(fsa_polygon_floor(&ahead, &lo, &hi));
    assert_int_equal(fsa_polygon_box(&p, -A, A, 0.0, X), FSA_OK);
    assert_int_equal(fsa_polygon_clip_held(&p, &ahead, d, 1, 1e-9), FSA_OK);
    assert_true(fsa_polygon_u_range_at(&p, 3.0, 1e-9, &lo, &hi));
    assert_close_abs(lo, (1.0 - 3.0) / (2.0 * d), 1e-9);
    /* Errors; an empty polygon ahead admits nothing. */
    assert_int_equal(fsa_polygon_clip_held(&p, &ahead, -1.0, 0, 1e-9), FSA_E_ARG);
    assert_int_equal(fsa_polygon_clip_held(&p, &ahead, NAN, 0, 1e-9), FSA_E_ARG);
    assert_int_equal(fsa_polygon_clip_held(NULL, &ahead, 0.1, 0, 1e-9), FSA_E_ARG);
    ahead.n = 0;
    assert_int_equal(fsa_polygon_clip_held(&p, &ahead, 0.1, 1, 1e-9), FSA_OK);
    assert_int_equal(p.n, 0);
}

/* The road bump's foot and crest (docs/results.md 9.12): the foot's FSA
 * brakes at up to -19.6 m/s^2 for sd^2 in [2, 4] (the concave foot loads
 * the wheels), the crest 0.1 and 0.15 m on allows |sdd| <= 3.6 below sd^2
 * 1.8. Held from the foot, (u, x) must land inside the foot's FSA 5 cm on
 * (the next point: reached or not) and inside the crest's FSA at
 * x + 2 d u where it gets there: the robust top is x = 1.8 + 2 (0.1) 3.6 =
 * 2.52 at u = -3.6 (the nearer crest point binds), the slice at x = 2 is
 * [-3.6, (1.8 - 2) / 0.2 = -1], and point by point on a grid every u of
 * the foot's slice is kept exactly when it lands inside every FSA it
 * reaches (the cut is exact here, not only conservative: the crest's
 * lower boundary is its floor). d -> 0 over the foot's own FSA gives the
 * foot's FSA. */
static void test_held_narrow_band(void **state)
{
    const double fu[] = {-7.84, 7.84, 7.84, -19.6, -19.6}, fx[] = {0.0, 0.0, 4.0, 4.0, 2.0};
    fsa_polygon foot = poly_of(fu, fx, 5), crest, r, ahead[3];
    double d[3] = {0.05, 0.1, 0.15}, lo, hi, x, u, top;
    int j, vtx, kept = 0, cut = 0;
    (void)state;
    assert_int_equal(fsa_polygon_box(&crest, -3.6, 3.6, 0.0, 1.8), FSA_OK);
    ahead[0] = foot; /* still on the foot 5 cm on */
    ahead[1] = ahead[2] = crest;
    r = foot;
    for (j = 0; j < 3; ++j) {
        assert_int_equal(fsa_polygon_clip_held(&r, &ahead[j], d[j], j > 0, 1e-9), FSA_OK);
    }
    top = fsa_polygon_max_x(&r, NULL, &vtx);
    assert_close_abs(top, 1.8 + 2.0 * 0.1 * 3.6, 1e-9);
    assert_close_abs(r.u[vtx], -3.6, 1e-9);
    assert_true(fsa_polygon_u_range_at(&r, 2.0, 1e-9, &lo, &hi));
    assert_close_abs(lo, -3.6, 1e-9);
    assert_close_abs(hi, -1.0, 1e-9);
    /* The foot alone brakes at -19.6 there: what the pass used to take. */
    assert_true(fsa_polygon_u_range_at(&foot, 3.0, 1e-9, &lo, &hi));
    assert_close_abs(lo, -19.6, 1e-9);
    for (x = 0.0; x <= 4.0; x += 0.05) {
        if (!fsa_polygon_u_range_at(&foot, x, 1e-9, &lo, &hi)) {
            continue;
        }
        for (u = lo; u <= hi; u += 0.1) {
            int inside = 1, out = 0, in_r = fsa_polygon_contains(&r, u, x, 1e-9);
            const double margin = 1e-6;
            for (j = 0; j < 3; ++j) {
                double xj = x + 2.0 * d[j] * u;
                int skip = j > 0 && xj < 0.0; /* stopped short of the crest */
                inside = inside && (skip || fsa_polygon_contains(&ahead[j], u, xj, 1e-9));
                /* outside by more than rounding: nudged inwards, still out;
                 * or stopping short of the crest with an sdd outside the
                 * crest's slice at rest (the convex cut's one loss) */
                out = out || (!(j > 0 && xj < -margin) &&
                              !fsa_polygon_contains(&ahead[j], u, xj, margin)) ||
                      (j > 0 && xj < 0.0 && fabs(u) > 3.6 + margin);
            }
            if (in_r) {
                assert_true(inside); /* sound: held, it stays inside */
                kept++;
            } else {
                assert_true(out); /* exact but for that: what it drops leaves an FSA */
                cut++;
            }
        }
    }
    assert_true(kept > 200 && cut > 200); /* both sides exercised */
    /* d -> 0 over the point's own FSA: the point's FSA, to O(d). */
    for (j = 0; j < 4; ++j) {
        double dd = j == 0 ? 0.0 : pow(10.0, -2.0 * j);
        fsa_polygon q = foot;
        assert_int_equal(fsa_polygon_clip_held(&q, &foot, dd, 0, 1e-9), FSA_OK);
        if (dd == 0.0) {
            assert_true(memcmp(&q, &foot, sizeof q) == 0);
        }
        /* lost area: the slopes 2 d u tilt each edge by O(d) */
        assert_true(fsa_polygon_area(&q) <= fsa_polygon_area(&foot) + 1e-9);
        assert_true(fsa_polygon_area(&q) >= fsa_polygon_area(&foot) * (1.0 - 50.0 * dd) - 1e-9);
    }
}

/* A segment and a point ahead: their rows are the line with its end caps
 * and the point's four bounds. Held over d onto the point (u0, x0), only
 * (u0, x0 - 2 d u0) is left. */
static void test_held_degenerate_ahead(void **state)
{
    const double su[] = {-2.0, 2.0}, sx[] = {5.0, 5.0}, pu[] = {-1.0}, px[] = {4.0};
    fsa_polygon seg = poly_of(su, sx, 2), pt = poly_of(pu, px, 1), r;
    double lo, hi;
    (void)state;
    /* the segment u in [-2, 2] at x = 5, d = 0.5: x + u = 5, |u| <= 2 */
    assert_int_equal(fsa_polygon_box(&r, -7.0, 7.0, 0.0, 25.0), FSA_OK);
    assert_int_equal(fsa_polygon_clip_held(&r, &seg, 0.5, 0, 1e-9), FSA_OK);
    assert_true(r.n >= 1 && r.n <= 2);
    assert_true(fsa_polygon_contains(&r, 1.0, 4.0, 1e-7));
    assert_true(fsa_polygon_contains(&r, -2.0, 7.0, 1e-7));
    assert_false(fsa_polygon_contains(&r, 3.0, 2.0, 1e-7)); /* past the cap */
    assert_false(fsa_polygon_contains(&r, 0.0, 4.0, 1e-7));
    assert_true(fsa_polygon_x_range_at(&r, 1.0, 1e-7, &lo, &hi));
    assert_close_abs(lo, 4.0, 1e-7);
    assert_close_abs(hi, 4.0, 1e-7);
    /* the point (-1, 4) over d = 0.25: (-1, 4.5) */
    assert_int_equal(fsa_polygon_box(&r, -7.0, 7.0, 0.0, 25.0), FSA_OK);
    assert_int_equal(fsa_polygon_clip_held(&r, &pt, 0.25, 1, 1e-9), FSA_OK);
    assert_true(r.n >= 1);
    assert_true(fsa_polygon_contains(&r, -1.0, 4.5, 1e-7));
    assert_close_abs(fsa_polygon_max_x(&r, NULL, NULL), 4.5, 1e-7);
    assert_true(fsa_polygon_u_range_at(&r, 4.5, 1e-7, &lo, &hi));
    assert_close_abs(lo, -1.0, 1e-7);
    assert_close_abs(hi, -1.0, 1e-7);
}

static void test_vehicle_validation(void **state)
{
    fsa_vehicle v = fsa_vehicle_default(), b;
    (void)state;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_OK);
    assert_int_equal(fsa_vehicle_validate(NULL), FSA_E_ARG);
#define BAD(field, value, code) b = v; b.field = value; assert_int_equal(fsa_vehicle_validate(&b), code)
    BAD(mass_kg, 0.0, FSA_E_VEH_MASS);
    BAD(mass_kg, -1.0, FSA_E_VEH_MASS);
    BAD(mass_kg, NAN, FSA_E_VEH_MASS);
    BAD(wheelbase_m, 0.0, FSA_E_VEH_GEOMETRY);
    BAD(track_m, -1.2, FSA_E_VEH_GEOMETRY);
    BAD(cg_height_m, 0.0, FSA_E_VEH_GEOMETRY);
    BAD(cg_behind_front_m, 0.0, FSA_E_VEH_CG);
    BAD(cg_behind_front_m, 1.6, FSA_E_VEH_CG);
    BAD(cg_behind_front_m, 2.0, FSA_E_VEH_CG);
    BAD(ixx_kgm2, -1.0, FSA_E_VEH_INERTIA);
    BAD(izz_kgm2, INFINITY, FSA_E_VEH_INERTIA);
    BAD(mu_x, -0.1, FSA_E_VEH_FRICTION);
    BAD(mu_y, NAN, FSA_E_VEH_FRICTION);
    BAD(v_max_mps, 0.0, FSA_E_VEH_SPEED);
    BAD(iyy_kgm2, 0.0, FSA_E_VEH_INERTIA); /* no body has none (issue #2) */
#undef BAD
    b = v;
    b.ixx_kgm2 = FSA_VEH_PARAM_MIN; /* the point-mass limit, as near as allowed */
    assert_int_equal(fsa_vehicle_validate(&b), FSA_OK);
    assert_string_equal(fsa_status_str(FSA_E_VEH_CG), "CG must lie strictly between the front and rear axles");
}

/* Rank deficiency: contacts that coincide in a plane's projection, or a
 * normal along the plane's axis, give FSA_E_DEGENERATE and an empty FSA. */
static void test_degenerate_planes(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = flat_point(&v);
    fsa_plane_problem pp;
    fsa_halfplane h[FSA_PLANE_MAX_HP];
    fsa_point_result r;
    int n, inf;
    (void)state;
    /* Roll plane with RL and RR on top of each other. */
    assert_int_equal(fsa_plane_build(&v, &pt, FSA_PLANE_ROLL, &pp), FSA_OK);
    pp.contact[1].r = pp.contact[0].r;
    assert_int_equal(fsa_plane_halfplanes(&pp, 0, h, &n, &inf), FSA_E_DEGENERATE);
    /* Parallel force bases at coincident points: still rank-deficient. */
    pp.contact[1] = pp.contact[0];
    assert_int_equal(fsa_plane_halfplanes(&pp, 0, h, &n, &inf), FSA_E_DEGENERATE);
    /* A front normal along e_y: the pitch plane cannot carry that contact. */
    pt.pose.normal[FSA_WHEEL_F] = fsa_v3(0, 1, 0);
    assert_int_equal(fsa_plane_build(&v, &pt, FSA_PLANE_PITCH, &pp), FSA_E_DEGENERATE);
    assert_int_equal(fsa_eval_point(&v, &pt, NULL, &r), FSA_E_DEGENERATE);
    assert_int_equal(r.plane[FSA_PLANE_PITCH].status, FSA_E_DEGENERATE);
    assert_int_equal(r.plane[FSA_PLANE_PITCH].poly.n, 0);
    assert_true(r.m.empty);
    assert_close_abs(r.m.dsm_mps, 0.0, 0.0);
    assert_close_abs(r.m.ssm_mps2, 0.0, 0.0);
}

/* A row with no (sdd, sd^2) part that is violated makes the plane
 * infeasible: a yaw box with negative normal load (vehicle upside down). */
static void test_infeasible_row(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = flat_point(&v);
    fsa_plane_problem pp;
    fsa_halfplane h[FSA_PLANE_MAX_HP];
    fsa_point_result r;
    int n, inf;
    (void)state;
    assert_int_equal(fsa_plane_build(&v, &pt, FSA_PLANE_YAW, &pp), FSA_OK);
    pp.contact[0].load_n = pp.contact[1].load_n = -100.0;
    assert_int_equal(fsa_plane_halfplanes(&pp, 0, h, &n, &inf), FSA_OK);
    assert_int_equal(inf, 1);
    /* The same through the evaluation: a vehicle on its roof (e_z down). */
    pt.pose.R = fsa_m3_from_euler_zyx(M_PI, 0, 0);
    pt.pose.normal[0] = pt.pose.normal[1] = pt.pose.normal[2] = fsa_v3(0, 0, 1);
    assert_int_equal(fsa_eval_point(&v, &pt, NULL, &r), FSA_OK);
    assert_int_equal(r.plane[FSA_PLANE_YAW].poly.n, 0);
    assert_true(r.m.empty);
}

/* fsa_eval_point_total is fsa_eval_point's total, vertex for vertex, with
 * the same DSM plane, on tilted and curved points. */
static void test_eval_total_only(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    int i;
    (void)state;
    for (i = 0; i < 24; ++i) {
        fsa_path_point pt = flat_point(&v);
        fsa_point_result r;
        fsa_polygon total;
        int dsm_plane = 99;
        double roll = 0.02 * (i % 7) - 0.06, pitch = 0.03 * (i % 5) - 0.06;
        pt.pose.R = fsa_m3_from_euler_zyx(roll, pitch, 0.1 * i);
        pt.pose.normal[0] = pt.pose.normal[1] = pt.pose.normal[2] = fsa_m3_col(&pt.pose.R, 2);
        pt.t = fsa_m3_col(&pt.pose.R, 0);
        pt.k = fsa_v3_scale(fsa_m3_col(&pt.pose.R, 1), 0.02 * i); /* turning, radius >= 2 m */
        pt.w_s = fsa_v3(0.0, 0.0, 0.02 * i);
        assert_int_equal(fsa_eval_point(&v, &pt, NULL, &r), FSA_OK);
        assert_int_equal(fsa_eval_point_total(&v, &pt, NULL, &total, &dsm_plane), FSA_OK);
        assert_int_equal(total.n, r.total.n);
        assert_true(memcmp(total.u, r.total.u, (size_t)total.n * sizeof total.u[0]) == 0);
        assert_true(memcmp(total.x, r.total.x, (size_t)total.n * sizeof total.x[0]) == 0);
        assert_int_equal(dsm_plane, r.dsm_plane);
    }
    {
        fsa_path_point pt = flat_point(&v);
        fsa_polygon total;
        assert_int_equal(fsa_eval_point_total(&v, &pt, NULL, NULL, NULL), FSA_E_ARG);
        pt.status = FSA_E_UNKNOWN_TERRAIN;
        assert_int_equal(fsa_eval_point_total(&v, &pt, NULL, &total, NULL), FSA_E_ARG);
        pt = flat_point(&v);
        pt.pose.normal[FSA_WHEEL_F] = fsa_v3(0, 1, 0); /* pitch degenerate */
        assert_int_equal(fsa_eval_point_total(&v, &pt, NULL, &total, NULL), FSA_E_DEGENERATE);
        assert_int_equal(total.n, 0);
    }
}

static void test_eval_rejects_bad_input(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = flat_point(&v);
    fsa_point_result r;
    fsa_options o = fsa_options_default();
    (void)state;
    assert_int_equal(fsa_eval_point(NULL, &pt, &o, &r), FSA_E_ARG);
    pt.status = FSA_E_UNKNOWN_TERRAIN;
    assert_int_equal(fsa_eval_point(&v, &pt, &o, &r), FSA_E_ARG);
    pt.status = FSA_OK;
    o.sdd_box_mps2 = -1;
    assert_int_equal(fsa_eval_point(&v, &pt, &o, &r), FSA_E_ARG);
    v.mass_kg = -3;
    o = fsa_options_default();
    assert_int_equal(fsa_eval_point(&v, &pt, &o, &r), FSA_E_ARG);
}

/* Pose on a tilted plane heightmap: contacts on the terrain, R orthonormal,
 * CG h above the contact plane, heading kept; unknown terrain reported. */
static fsa_cell cells[60 * 60];

/* A 6 m square tilted plane (slopes 0.3, -0.2) with a small ripple. */
static void tilted_terrain(fsa_terrain *t)
{
    int32_t i, j;
    assert_int_equal(fsa_terrain_init(t, cells, 60 * 60, 60, 60, 0.1, 0, 0), FSA_OK);
    for (j = 0; j < 60; ++j) {
        for (i = 0; i < 60; ++i) {
            double x = i * 0.1, y = j * 0.1;
            fsa_terrain_set(t, i, j, 0.3 * x - 0.2 * y + 0.05 * sin(2.0 * x) * cos(1.5 * y));
        }
    }
}
static void test_pose_solve(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_terrain t;
    fsa_pose p;
    int32_t w;
    double z;
    (void)state;
    tilted_terrain(&t);
    assert_int_equal(fsa_pose_solve(&t, &v, 3.0, 3.0, 0.7, 1e-10, &p), FSA_OK);
    assert_true(p.iterations >= 2 && p.iterations < FSA_POSE_MAX_ITER);
    for (w = 0; w < FSA_WHEELS; ++w) {
        assert_int_equal(fsa_terrain_height(&t, p.contact[w].x, p.contact[w].y, &z, NULL, NULL), FSA_OK);
        assert_close_abs(p.contact[w].z, z, 1e-8);
        assert_close_abs(fsa_v3_norm(p.normal[w]), 1.0, 1e-12);
    }
    {
        fsa_vec3 ex = fsa_m3_col(&p.R, 0), ey = fsa_m3_col(&p.R, 1), ez = fsa_m3_col(&p.R, 2);
        assert_close_abs(fsa_v3_dot(ex, ey), 0, 1e-12);
        assert_close_abs(fsa_v3_dot(ex, ez), 0, 1e-12);
        assert_close_abs(fsa_v3_norm(ex), 1, 1e-12);
        assert_close_abs(atan2(ex.y, ex.x), 0.7, 1e-12); /* heading kept */
        assert_close_abs(fsa_v3_dot(fsa_v3_sub(p.c, p.contact[0]), ez), v.cg_height_m, 1e-9);
        assert_close_abs(p.c.x, 3.0, 1e-12);
    }
    assert_int_equal(fsa_pose_solve(&t, &v, 0.3, 3.0, 0.0, 1e-10, &p), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_pose_solve(&t, &v, 3.0, 3.0, NAN, 1e-10, &p), FSA_E_ARG);
}

/* Warm starts: from the pose itself, from an extrapolated guess, and with
 * the guess as the output, the solve lands on the same pose (to the
 * tolerance) in fewer iterations than from level ground. */
static void test_pose_warm_start(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_terrain t;
    fsa_pose level, cold, warm, prev[3];
    const fsa_pose *pp[3];
    int32_t w, k;
    (void)state;
    tilted_terrain(&t);
    assert_int_equal(fsa_pose_solve(&t, &v, 3.0, 3.0, 0.7, 1e-10, &level), FSA_OK);
    assert_int_equal(fsa_pose_solve_from(&t, &v, 3.0, 3.0, 0.7, 1e-10, &level, &warm), FSA_OK);
    assert_true(warm.iterations < level.iterations);
    for (w = 0; w < FSA_WHEELS; ++w) {
        assert_close_abs(fsa_v3_norm(fsa_v3_sub(warm.contact[w], level.contact[w])), 0, 1e-9);
        assert_close_abs(fsa_v3_norm(fsa_v3_sub(warm.normal[w], level.normal[w])), 0, 1e-8);
    }
    /* Three poses 0.1 m apart along the heading, extrapolated to a fourth. */
    for (k = 0; k < 3; ++k) {
        assert_int_equal(fsa_pose_solve(&t, &v, 3.0 + 0.1 * k * cos(0.7), 3.0 + 0.1 * k * sin(0.7),
                                        0.7, 1e-10, &prev[k]), FSA_OK);
        pp[k] = &prev[k];
    }
    assert_int_equal(fsa_pose_solve(&t, &v, 3.0 + 0.3 * cos(0.7), 3.0 + 0.3 * sin(0.7), 0.7, 1e-10,
                                    &cold), FSA_OK);
    warm = prev[0]; /* only the contact plane is written */
    fsa_pose_extrapolate(pp, 3, &warm);
    assert_int_equal(fsa_pose_solve_from(&t, &v, 3.0 + 0.3 * cos(0.7), 3.0 + 0.3 * sin(0.7), 0.7,
                                         1e-10, &warm, &warm), FSA_OK);
    assert_true(warm.iterations < cold.iterations);
    for (w = 0; w < FSA_WHEELS; ++w) {
        assert_close_abs(fsa_v3_norm(fsa_v3_sub(warm.contact[w], cold.contact[w])), 0, 1e-9);
    }
    /* A useless guess (a vertical plane) is ignored: the level start. */
    warm.R.m[0][2] = 1.0;
    warm.R.m[1][2] = warm.R.m[2][2] = 0.0;
    assert_int_equal(fsa_pose_solve_from(&t, &v, 3.0, 3.0, 0.7, 1e-10, &warm, &warm), FSA_OK);
    assert_int_equal(warm.iterations, level.iterations);
    assert_close_abs(fsa_v3_norm(fsa_v3_sub(warm.c, level.c)), 0, 1e-12);
}

/* A governor-style walk (0.05 m steps, each pose warm-started from the
 * three before it, tolerance 1e-6, one memo per wheel) with the memo's
 * first-order steps (fsa_pose_solve_memo) against the same walk without a
 * memo and a cold solve to 1e-12: both within the tolerance of the fixed
 * point, the normals within 1e-5 of the exact ones; and the memo walk
 * takes its own way (it differs from the plain one, bit-wise) in about as
 * many iterations. */
static void test_pose_memo_first_order(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_terrain t;
    fsa_terrain_memo memo[FSA_WHEELS];
    fsa_pose ring_m[4], ring_p[4], ref;
    int k, w, differ = 0, it_m = 0, it_p = 0;
    (void)state;
    tilted_terrain(&t);
    for (w = 0; w < FSA_WHEELS; ++w) {
        fsa_terrain_memo_reset(&memo[w]);
    }
    for (k = 0; k < 40; ++k) {
        double x = 2.0 + 0.05 * k * cos(0.7), y = 2.0 + 0.05 * k * sin(0.7);
        fsa_pose *pm = &ring_m[k % 4], *pp = &ring_p[k % 4];
        const fsa_pose *gm = NULL, *gp = NULL;
        if (k >= 3) {
            const fsa_pose *prev_m[3], *prev_p[3];
            int i;
            for (i = 0; i < 3; ++i) {
                prev_m[i] = &ring_m[(k - 3 + i) % 4];
                prev_p[i] = &ring_p[(k - 3 + i) % 4];
            }
            fsa_pose_extrapolate(prev_m, 3, pm);
            fsa_pose_extrapolate(prev_p, 3, pp);
            gm = pm;
            gp = pp;
        }
        assert_int_equal(fsa_pose_solve_memo(&t, memo, &v, x, y, 0.7, 1e-6, gm, pm), FSA_OK);
        assert_int_equal(fsa_pose_solve_from(&t, &v, x, y, 0.7, 1e-6, gp, pp), FSA_OK);
        assert_int_equal(fsa_pose_solve(&t, &v, x, y, 0.7, 1e-12, &ref), FSA_OK);
        /* The memo walk starts from the extrapolated contacts, the plain
         * one from the extrapolated contact plane: as good as each other
         * (126 and 125 iterations over the walk here). */
        assert_true(pm->iterations <= pp->iterations + 1);
        it_m += pm->iterations;
        it_p += pp->iterations;
        differ += memcmp(pm->contact, pp->contact, sizeof pm->contact) != 0;
        for (w = 0; w < FSA_WHEELS; ++w) {
            assert_true(fsa_v3_norm(fsa_v3_sub(pm->contact[w], ref.contact[w])) < 1e-6);
            assert_true(fsa_v3_norm(fsa_v3_sub(pp->contact[w], ref.contact[w])) < 1e-6);
            assert_true(fsa_v3_norm(fsa_v3_sub(pm->normal[w], ref.normal[w])) < 1e-5);
        }
    }
    assert_true(differ > 5);
    assert_true(it_m <= it_p + it_p / 20);
}

/* Too steep to stand: the contact plane is near vertical. */
static void test_pose_vertical(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_pose p;
    (void)state;
    assert_int_equal(fsa_pose_on_plane(&v, fsa_v3(0, 0, 0), fsa_v3(1, 0, 0), 0, 0, 0, &p), FSA_E_DEGENERATE);
    assert_int_equal(fsa_pose_on_plane(&v, fsa_v3(0, 0, 0), fsa_v3(0, 0, -1), 0, 0, 0, &p), FSA_E_DEGENERATE);
}

/* Property: the fast clip makes the reference clip's polygon (the clip as
 * it was, tests/polygon_ref.h), every byte of the struct, and the same
 * status, on random polygons cut by random lines, with the cases where
 * the merges and the ring closing act made common on purpose: lines
 * through a vertex or within 1e-13 / eps of one, duplicates of the last
 * line, axis-parallel lines, lines that cut nothing or everything, and
 * boxes of zero width. A reference clip that disagrees fails here. */
static unsigned long long geo_rng = 88172645463325252ULL;

static double geo_uniform(void)
{
    geo_rng ^= geo_rng << 13;
    geo_rng ^= geo_rng >> 7;
    geo_rng ^= geo_rng << 17;
    return (double)(geo_rng >> 11) * (1.0 / 9007199254740992.0);
}

/* A line for polygon p (kind 0..7, see above); returns its (a, b, c). */
static fsa_halfplane random_line(const fsa_polygon *p, const fsa_halfplane *last, int kind)
{
    fsa_halfplane h;
    double t = 2.0 * M_PI * geo_uniform(), a = cos(t), b = sin(t), c;
    int i = p->n > 0 ? (int)(geo_uniform() * p->n) % p->n : 0;
    double u0 = p->n > 0 ? p->u[i] : 0.0, x0 = p->n > 0 ? p->x[i] : 0.0;
    if (kind == 6) {
        a = geo_uniform() < 0.5 ? 1.0 : -1.0;
        b = 0.0;
    } else if (kind == 7) {
        a = 0.0;
        b = geo_uniform() < 0.5 ? 1.0 : -1.0;
    }
    c = -(a * u0 + b * x0); /* through vertex i */
    switch (kind) {
    case 1: c += (geo_uniform() - 0.5) * 2e-13 * (1.0 + fabs(u0) + fabs(x0)); break;
    case 2: c += (geo_uniform() < 0.5 ? -1.0 : 1.0) * 1e-9 * (1.0 + geo_uniform()); break;
    case 3: c -= geo_uniform() * 20.0; break;
    case 4: c += (geo_uniform() - 0.95) * 400.0; break;
    case 5:
        if (last != NULL) {
            return *last;
        }
        break;
    default:
        break;
    }
    h.a = a;
    h.b = b;
    h.c = c;
    h.label = (int)(geo_uniform() * 1000.0);
    return h;
}

static void test_polygon_clip_matches_reference(void **state)
{
    int trial, step, differ = 0, cuts = 0, merges = 0, calls = 0;
    (void)state;
    for (trial = 0; trial < 3000; ++trial) {
        fsa_polygon p, q;
        fsa_halfplane last;
        double w = trial % 10 == 0 ? 0.0 : 1.0 + 50.0 * geo_uniform();
        int has_last = 0;
        memset(&p, 0xA5, sizeof p);
        assert_int_equal(fsa_polygon_box(&p, -w, w * geo_uniform(), 0.0, 1.0 + 100.0 * geo_uniform()),
                         FSA_OK);
        q = p;
        for (step = 0; step < 40 && p.n > 0; ++step) {
            fsa_halfplane h = random_line(&p, has_last ? &last : NULL, (int)(geo_uniform() * 8.0));
            double eps = geo_uniform() < 0.5 ? 1e-9 : 1e-12;
            int n0 = p.n;
            fsa_status s1 = ref_polygon_clip(&p, &h, eps);
            fsa_status s2 = fsa_polygon_clip(&q, &h, eps);
            assert_int_equal(s1, s2);
            calls++;
            differ += memcmp(&p, &q, sizeof p) != 0;
            cuts += p.n != n0 || memcmp(&p, &q, sizeof p) != 0;
            merges += s1 == FSA_OK && p.n < n0 && p.n > 0;
            q = p; /* go on from the reference's polygon either way */
            last = h;
            has_last = 1;
        }
    }
    print_message("clips %d: changed %d, lost vertices %d, differ %d\n", calls, cuts, merges, differ);
    assert_int_equal(differ, 0);
    /* The cases are exercised: polygons that lose vertices (merges, or
     * runs of two and more) and many that change. */
    assert_true(calls > 20000);
    assert_true(cuts > 5000);
    assert_true(merges > 2000);
}

/* A line for the batch test: mostly ones that cut nothing, as most of a
 * point's rows in the governor do, with the box reject's edge cases on
 * purpose: lines (half of them axis-parallel, where the box corner is as
 * far out as the polygon) through the polygon's outermost vertex at side 0,
 * eps, eps (1 + 1e-6) and 2 eps, lines far outside, and the cutting lines of
 * random_line. */
static fsa_halfplane batch_line(const fsa_polygon *p, const fsa_halfplane *last, double eps)
{
    int kind = (int)(geo_uniform() * 6.0);
    if (kind < 3 && p->n > 0) {
        fsa_halfplane h;
        double t = geo_uniform() < 0.5 ? 0.5 * M_PI * (int)(geo_uniform() * 4.0)
                                       : 2.0 * M_PI * geo_uniform();
        static const double at[4] = {0.0, 1.0, 1.000001, 2.0};
        int i, v = 0;
        h.a = cos(t);
        h.b = sin(t);
        if (fabs(h.a) < 1e-15) {
            h.a = 0.0;
        }
        if (fabs(h.b) < 1e-15) {
            h.b = 0.0;
        }
        for (i = 1; i < p->n; ++i) { /* the vertex furthest along (a, b) */
            if (h.a * p->u[i] + h.b * p->x[i] > h.a * p->u[v] + h.b * p->x[v]) {
                v = i;
            }
        }
        h.c = -(h.a * p->u[v] + h.b * p->x[v]);
        if (kind == 0) {
            h.c += eps * at[(int)(geo_uniform() * 4.0) & 3];
        } else if (kind == 1) {
            h.c -= 1e3 * geo_uniform(); /* far outside: rejected */
        } else {
            h.c += 1e-13 * (geo_uniform() - 0.5) * (1.0 + fabs(p->u[v]) + fabs(p->x[v]));
        }
        h.label = 1000 + kind;
        return h;
    }
    return random_line(p, last, (int)(geo_uniform() * 8.0));
}

/* Property: fsa_polygon_clip_all makes what the clips one by one make,
 * every byte, status and count, over random batches of 1..40 lines; and
 * its box reject skips only lines that cut nothing (fsa_polygon_cuts of
 * each line against the polygon it meets is 0 whenever the batch's
 * result equals a batch without that line... checked directly: the
 * sequential clips cut with some of the box-corner lines, so a reject
 * that dropped one would change the polygon). */
static void test_polygon_clip_all_matches_clips(void **state)
{
    int trial, corner_cuts = 0, batches = 0, trials_cut = 0;
    (void)state;
    for (trial = 0; trial < 4000; ++trial) {
        fsa_polygon p, q, start;
        fsa_halfplane h[40];
        double w = 1.0 + 50.0 * geo_uniform(), eps = geo_uniform() < 0.5 ? 1e-9 : 1e-12;
        int m = 1 + (int)(geo_uniform() * 40.0), i, done = -1, done_ref = m;
        fsa_status st = FSA_OK, st_ref = FSA_OK;
        memset(&p, 0x5A, sizeof p);
        assert_int_equal(fsa_polygon_box(&p, -w, w * geo_uniform(), 0.0, 1.0 + 100.0 * geo_uniform()),
                         FSA_OK);
        /* A few cuts first, so that the polygons are not all boxes. */
        for (i = 0; i < 3; ++i) {
            fsa_halfplane c = random_line(&p, NULL, 3);
            (void)fsa_polygon_clip(&p, &c, eps);
        }
        start = q = p;
        for (i = 0; i < m; ++i) {
            h[i] = batch_line(&q, i > 0 ? &h[i - 1] : NULL, eps);
            if (st_ref == FSA_OK) {
                int cuts = fsa_polygon_cuts(&q, &h[i], eps);
                corner_cuts += cuts && h[i].label == 1000;
                st_ref = fsa_polygon_clip(&q, &h[i], eps);
                done_ref = st_ref == FSA_OK ? m : i;
            }
        }
        st = fsa_polygon_clip_all(&p, h, m, eps, &done);
        assert_int_equal(st, st_ref);
        assert_int_equal(done, done_ref);
        if (q.n == 0) {
            assert_int_equal(p.n, 0); /* clip_all stops once empty */
        } else {
            assert_memory_equal(&p, &q, sizeof p);
        }
        batches += memcmp(&start, &q, sizeof q) != 0;
        trials_cut += st_ref == FSA_OK && q.n > 0;
    }
    print_message("batches %d changed (%d non-empty), box-corner lines that cut %d\n", batches, trials_cut, corner_cuts);
    assert_true(batches > 1000);
    assert_true(corner_cuts > 100);
    {
        /* Errors: a full polygon that would gain a vertex stops the batch
         * at that line (done = its index), the earlier ones applied. */
        fsa_polygon f, g;
        fsa_halfplane hs[2] = {{0.0, 1.0, -1e3, 1}, {1.0, 0.0, -0.999, 3}};
        int k, done = -1;
        f.n = FSA_POLY_MAX_VERTS;
        for (k = 0; k < f.n; ++k) {
            f.u[k] = cos(2.0 * M_PI * k / f.n);
            f.x[k] = 10.0 + sin(2.0 * M_PI * k / f.n);
            f.label[k] = FSA_LABEL_BOX;
        }
        g = f;
        assert_int_equal(fsa_polygon_clip_all(&f, hs, 2, 1e-9, &done), FSA_E_CAPACITY);
        assert_int_equal(done, 1);
        assert_memory_equal(&f, &g, sizeof f);
        assert_int_equal(fsa_polygon_clip_all(NULL, hs, 2, 1e-9, &done), FSA_E_ARG);
        assert_int_equal(done, 0);
        assert_int_equal(fsa_polygon_clip_all(&f, NULL, 2, 1e-9, &done), FSA_E_ARG);
        assert_int_equal(fsa_polygon_clip_all(&f, hs, -1, 1e-9, &done), FSA_E_ARG);
        assert_int_equal(fsa_polygon_clip_all(&f, NULL, 0, 1e-9, &done), FSA_OK);
        assert_int_equal(done, 0);
    }
}

/* The pass over arrays (fsa_reach_profile_arrays) gives the callbacks'
 * pass's sets bit for bit, with restarts at impassable points, on random
 * polygons; and the closed form of a box window with a slow zone:
 * min(V, sqrt(vb^2 + 2 D sb), sqrt(2 D S)). */
typedef struct arr_window {
    const fsa_polygon *omega;
    const double *s;
} arr_window;

static void arr_polygon(const void *ctx, int k, fsa_polygon *out)
{
    *out = ((const arr_window *)ctx)->omega[k];
}

static double arr_s(const void *ctx, int k) { return ((const arr_window *)ctx)->s[k]; }

/* *in reading omega and s through *w. */
static void arr_input(arr_window *w, const fsa_polygon *omega, const double *s, fsa_reach_input *in)
{
    w->omega = omega;
    w->s = s;
    in->ctx = w;
    in->polygon = arr_polygon;
    in->s = arr_s;
}

static void test_reach_arrays_match_callbacks(void **state)
{
    static fsa_polygon omega[300];
    static double s[300];
    static fsa_interval K1[300], K2[300];
    fsa_reach_input in;
    arr_window w;
    int trial, k, restarts = 0;
    (void)state;
    arr_input(&w, omega, s, &in);
    for (trial = 0; trial < 60; ++trial) {
        int n = 1 + (int)(geo_uniform() * 300.0), kept1 = -5, kept2 = -7;
        double ds = trial % 2 ? 0.05 : 0.0; /* 0: a non-uniform grid */
        for (k = 0; k < n; ++k) {
            fsa_polygon *p = &omega[k];
            int c;
            s[k] = k == 0 ? 0.0 : s[k - 1] + (ds > 0.0 ? ds : 0.01 + 0.2 * geo_uniform());
            (void)fsa_polygon_box(p, -3.0 - geo_uniform(), 1.0 + geo_uniform(), 0.0,
                                  100.0 * geo_uniform());
            for (c = 0; c < 6; ++c) {
                fsa_halfplane h = random_line(p, NULL, 4);
                (void)fsa_polygon_clip(p, &h, 1e-9);
            }
        }
        assert_int_equal(fsa_reach_profile(&in, n, 0.0, K1, &kept1), FSA_OK);
        assert_int_equal(fsa_reach_profile_arrays(omega, s, n, 0.0, K2, &kept2), FSA_OK);
        assert_int_equal(kept1, kept2);
        assert_memory_equal(K1, K2, (size_t)n * sizeof K1[0]);
        restarts += kept1 < n;
    }
    assert_true(restarts > 5);
    /* Closed form: |sdd| in [-2, 1.5], sd <= 8, a slow zone sd <= 3 from
     * s = 10 m, window S = 40 m, grid 0.05 m: cap min(8, 7, 12.6) = 7. */
    for (k = 0; k < 300; ++k) {
        double v = k * 0.05 >= 10.0 - 1e-12 ? 3.0 : 8.0;
        s[k] = k * 0.05;
        (void)fsa_polygon_box(&omega[k], -2.0, 1.5, 0.0, v * v);
    }
    {
        int kept = 0;
        /* 300 points: S = 14.95 m; cap min(8, sqrt(9 + 40), sqrt(4 S)). */
        double want = fmin(8.0, fmin(sqrt(9.0 + 2.0 * 2.0 * 10.0), sqrt(2.0 * 2.0 * 14.95)));
        assert_int_equal(fsa_reach_profile_arrays(omega, s, 300, 0.0, K2, &kept), FSA_OK);
        assert_int_equal(kept, 300);
        assert_close_rel(sqrt(K2[0].hi), want, 1e-9, 1.0);
    }
    assert_int_equal(fsa_reach_profile_arrays(NULL, s, 3, 0.0, K2, NULL), FSA_E_ARG);
    assert_int_equal(fsa_reach_profile_arrays(omega, NULL, 3, 0.0, K2, NULL), FSA_E_ARG);
    assert_int_equal(fsa_reach_profile_arrays(omega, s, 0, 0.0, K2, NULL), FSA_E_ARG);
    assert_int_equal(fsa_reach_profile_arrays(omega, s, 3, NAN, K2, NULL), FSA_E_ARG);
    s[1] = s[0]; /* not strictly increasing */
    assert_int_equal(fsa_reach_profile_arrays(omega, s, 3, 0.0, K2, NULL), FSA_E_ARG);
}

/* fsa_reach_pass: with ds_k = s_{k+1} - s_k, fsa_reach_profile's sets and
 * kept count bit for bit, one step per point; with an earlier pass's sets
 * kept below changed top points, the sets of a fresh pass over the changed
 * window bit for bit, in fewer steps. */
static double arr_ds(const void *ctx, int k)
{
    const arr_window *w = (const arr_window *)ctx;
    return w->s[k + 1] - w->s[k];
}

static void test_reach_pass_steps_and_kept(void **state)
{
    static fsa_polygon omega[300];
    static double s[300];
    static fsa_interval K1[300], K2[300], K3[300];
    fsa_reach_input in;
    fsa_reach_steps st;
    arr_window w;
    int trial, k, restarts = 0, kept_runs = 0, saved = 0;
    (void)state;
    arr_input(&w, omega, s, &in);
    st.ctx = &w;
    st.polygon = arr_polygon;
    st.ds = arr_ds;
    for (trial = 0; trial < 60; ++trial) {
        int n = 2 + (int)(geo_uniform() * 298.0), kept1 = -5, kept2 = -7, kept3 = -9, steps = -1;
        int top = n - 1 - (int)(geo_uniform() * 0.3 * n);
        for (k = 0; k < n; ++k) {
            fsa_polygon *p = &omega[k];
            int c;
            s[k] = k == 0 ? 0.0 : s[k - 1] + 0.01 + 0.2 * geo_uniform();
            (void)fsa_polygon_box(p, -3.0 - geo_uniform(), 1.0 + geo_uniform(), 0.0,
                                  100.0 * geo_uniform());
            for (c = 0; c < 6; ++c) {
                /* Two trials in three: lines x + a u <= c, c > 0, which keep
                 * (0, 0) and so every point passable. */
                fsa_halfplane h = random_line(p, NULL, 4);
                if (trial % 3 &&
                    fsa_halfplane_make(2.0 * geo_uniform() - 1.0, 1.0, -(5.0 + 60.0 * geo_uniform()),
                                       0, &h) != FSA_OK) {
                    continue;
                }
                (void)fsa_polygon_clip(p, &h, 1e-9);
            }
        }
        st.kept_lo = st.kept_hi = 0;
        assert_int_equal(fsa_reach_profile(&in, n, 0.0, K1, &kept1), FSA_OK);
        assert_int_equal(fsa_reach_pass(&st, n, 0.0, K2, &kept2, &steps), FSA_OK);
        assert_int_equal(kept1, kept2);
        assert_int_equal(steps, n);
        assert_memory_equal(K1, K2, (size_t)n * sizeof K1[0]);
        restarts += kept1 < n;
        if (kept1 < n || top < 2) {
            continue; /* kept sets come from a pass without impassable points */
        }
        /* The points from top up change (their speed bound lowered); K2
         * keeps the earlier pass's sets below. */
        for (k = top; k < n; ++k) {
            fsa_halfplane h;
            int found = 0, vertex = 0;
            double top_x = fsa_polygon_max_x(&omega[k], &found, &vertex);
            assert_int_equal(fsa_halfplane_make(0.0, 1.0, -0.9 * top_x, 0, &h),
                             FSA_OK);
            (void)fsa_polygon_clip(&omega[k], &h, 1e-9);
        }
        st.kept_lo = 1;
        st.kept_hi = top;
        assert_int_equal(fsa_reach_pass(&st, n, 0.0, K2, &kept2, &steps), FSA_OK);
        assert_int_equal(fsa_reach_profile(&in, n, 0.0, K3, &kept3), FSA_OK);
        assert_int_equal(kept2, kept3);
        assert_memory_equal(K2, K3, (size_t)n * sizeof K2[0]);
        assert_true(steps <= n);
        saved += n - steps;
        ++kept_runs;
    }
    print_message("reach_pass: %d restarting windows, %d kept runs, %d steps saved\n", restarts,
                  kept_runs, saved);
    assert_true(restarts > 5);
    assert_true(kept_runs > 5);
    assert_true(saved > 0);
    st.kept_lo = st.kept_hi = 0;
    assert_int_equal(fsa_reach_pass(NULL, 3, 0.0, K2, &k, NULL), FSA_E_ARG);
    assert_int_equal(fsa_reach_pass(&st, 3, 0.0, NULL, &k, NULL), FSA_E_ARG);
    assert_int_equal(fsa_reach_pass(&st, 3, 0.0, K2, NULL, NULL), FSA_E_ARG);
    assert_int_equal(fsa_reach_pass(&st, 0, 0.0, K2, &k, NULL), FSA_E_ARG);
    assert_int_equal(fsa_reach_pass(&st, 3, INFINITY, K2, &k, NULL), FSA_E_ARG);
    st.kept_hi = 2; /* kept_lo 0 with a range */
    assert_int_equal(fsa_reach_pass(&st, 3, 0.0, K2, &k, NULL), FSA_E_ARG);
    st.kept_hi = 0;
    st.ds = NULL;
    assert_int_equal(fsa_reach_pass(&st, 3, 0.0, K2, &k, NULL), FSA_E_ARG);
    st.ds = arr_ds;
    s[1] = s[0]; /* a step of 0 */
    assert_int_equal(fsa_reach_pass(&st, 3, 0.0, K2, &k, NULL), FSA_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_polygon_parallel_duplicate_redundant),
        cmocka_unit_test(test_polygon_degenerate_segment),
        cmocka_unit_test(test_polygon_reduce_inner),
        cmocka_unit_test(test_polygon_clip_full),
        cmocka_unit_test(test_polygon_clip_matches_reference),
        cmocka_unit_test(test_polygon_clip_all_matches_clips),
        cmocka_unit_test(test_reach_arrays_match_callbacks),
        cmocka_unit_test(test_reach_pass_steps_and_kept),
        cmocka_unit_test(test_held_box_closed_form),
        cmocka_unit_test(test_held_narrow_band),
        cmocka_unit_test(test_held_degenerate_ahead),
        cmocka_unit_test(test_vehicle_validation),
        cmocka_unit_test(test_degenerate_planes),
        cmocka_unit_test(test_infeasible_row),
        cmocka_unit_test(test_eval_total_only),
        cmocka_unit_test(test_eval_rejects_bad_input),
        cmocka_unit_test(test_pose_solve),
        cmocka_unit_test(test_pose_warm_start),
        cmocka_unit_test(test_pose_memo_first_order),
        cmocka_unit_test(test_pose_vertical),
    };
    return cmocka_run_group_tests_name("geometry", tests, NULL, NULL);
}
