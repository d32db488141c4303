/* The local plan spline (fsa_spline_fit_local, fsa/spline.h; docs/model.md
 * §Path) against geometry, never against its own output:
 *  - collinear vertices, unevenly spaced: every point on the line, the
 *    heading the line's, the arc length the distance along it;
 *  - vertices on a circle of radius R at uneven angles: tangent and
 *    curvature 1/R at every vertex within the stated tolerances (the
 *    quartic through five vertices in their arc length on the circles
 *    through three), the points between within a stated distance of it
 *    and the length within a stated fraction of the arc;
 *  - C2: at every inner vertex of a noisy polyline the two spans' first and
 *    second derivatives agree (the polynomials), and the curvature seen by
 *    finite differences of the evaluated points on either side agrees to
 *    O(eps) while a C1 joint (the same spans with the vertex's curvature
 *    halved on one side) shows its jump;
 *  - locality: moving one vertex leaves every span but the six around it
 *    bit for bit, and arc lengths carried over keep the spans' coordinates;
 *  - bad input: reversals, duplicates, bad keep ranges. */
#include "support.h"

#include <string.h>

#include "fsa/path.h"
#include "fsa/spline.h"

#define NV 24

static fsa_spline_knot g_kn[NV], g_kn2[NV];

/* Derivatives of span k's polynomial at du: d[0] position, d[1] first,
 * d[2] second (x in [0], y in [1] of each). */
static void span_derivs(const fsa_spline *sp, int k, double du, double d[3][2])
{
    double cx[6], cy[6], h;
    int i, deg = fsa_spline_span_poly(sp, k, cx, cy, &h);
    assert_int_equal(deg, 5);
    memset(d, 0, sizeof(double) * 6);
    for (i = 5; i >= 0; --i) {
        d[2][0] = d[2][0] * du + 2.0 * d[1][0];
        d[2][1] = d[2][1] * du + 2.0 * d[1][1];
        d[1][0] = d[1][0] * du + d[0][0];
        d[1][1] = d[1][1] * du + d[0][1];
        d[0][0] = d[0][0] * du + cx[i];
        d[0][1] = d[0][1] * du + cy[i];
    }
}

static double curvature_of(double d[3][2])
{
    double sp = hypot(d[1][0], d[1][1]);
    return (d[1][0] * d[2][1] - d[1][1] * d[2][0]) / (sp * sp * sp);
}

static double span_h(const fsa_spline *sp, int k)
{
    double cx[6], cy[6], h;
    (void)fsa_spline_span_poly(sp, k, cx, cy, &h);
    return h;
}

static void test_line(void **state)
{
    double xy[2 * 7], ux = 0.6, uy = -0.8, d = 0.0, steps[6] = {0.3, 1.7, 0.9, 2.4, 0.05, 1.1};
    fsa_spline sp;
    int i;
    (void)state;
    xy[0] = 3.0;
    xy[1] = -2.0;
    for (i = 0; i < 6; ++i) {
        d += steps[i];
        xy[2 * i + 2] = 3.0 + ux * d;
        xy[2 * i + 3] = -2.0 + uy * d;
    }
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, xy, 7, 0, 0, NULL), FSA_OK);
    assert_int_equal(sp.kind, FSA_SPLINE_LOCAL);
    assert_true(sp.knots[0].s0_m == 0.0);
    assert_close_abs(sp.length_m, d, 1e-12 * d);
    for (i = 0; i <= 200; ++i) {
        double s = sp.length_m * i / 200.0, x, y, psi;
        assert_int_equal(fsa_spline_eval(&sp, s, &x, &y, &psi), FSA_OK);
        /* on the line, at distance s along it */
        assert_close_abs((x - 3.0) * uy - (y + 2.0) * ux, 0.0, 1e-12);
        assert_close_abs((x - 3.0) * ux + (y + 2.0) * uy, s, 1e-10);
        assert_close_abs(psi, atan2(uy, ux), 1e-12);
    }
}

static void test_circle(void **state)
{
    const double R = 10.0, cx = 4.0, cy = -7.0;
    double xy[2 * NV], ang[NV], a = 0.1;
    double max_r = 0.0, arc, worst_k = 0.0, worst_t = 0.0;
    fsa_spline sp;
    uint64_t seed = 7;
    int i, k, n = 16;
    (void)state;
    for (i = 0; i < n; ++i) {
        ang[i] = a;
        xy[2 * i] = cx + R * cos(a);
        xy[2 * i + 1] = cy + R * sin(a);
        a += 0.1 + 0.15 * test_uniform(&seed); /* chords 1.0 .. 2.5 m: h / R up to 0.25 */
    }
    arc = R * (ang[n - 1] - ang[0]);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, xy, n, 0, 0, NULL), FSA_OK);
    /* At every vertex, both spans: curvature 1/R (left turn) within 0.3 %
     * and the unit tangent along the circle within 3e-4 (a quartic in the
     * arc length through five points of a circle; chords 0.1 - 0.25 R). */
    for (k = 0; k < n - 1; ++k) {
        double d[3][2];
        int e;
        for (e = 0; e < 2; ++e) {
            int v = k + e;
            span_derivs(&sp, k, e ? span_h(&sp, k) : 0.0, d);
            worst_k = fmax(worst_k, fabs(curvature_of(d) * R - 1.0));
            worst_t = fmax(worst_t, hypot(d[1][0] + sin(ang[v]), d[1][1] - cos(ang[v])));
        }
    }
    /* Between the vertices the quintic leaves the circle by under 2e-5 R
     * (chord h up to 2.5 m over R = 10: the end data are exact, the
     * parameter is the chord, not the arc) and its length is within 1e-5
     * of the arc's. */
    for (i = 0; i <= 1000; ++i) {
        double x, y;
        assert_int_equal(fsa_spline_eval_xy(&sp, sp.length_m * i / 1000.0, &x, &y), FSA_OK);
        max_r = fmax(max_r, fabs(hypot(x - cx, y - cy) - R));
    }
    printf("local spline on a circle: curvature at the vertices within %.3g of 1/R, tangents "
           "%.3g; max radial error %.3g m, length %.12g vs arc %.12g\n",
           worst_k, worst_t, max_r, sp.length_m, arc);
    assert_true(worst_k < 3e-3);
    assert_true(worst_t < 3e-4);
    assert_true(max_r < 2e-5 * R);
    assert_close_rel(sp.length_m, arc, 1e-5, 0.0);
}

/* A noisy polyline: a meander with jittered vertices. */
static int meander(double *xy, uint64_t *seed)
{
    int i;
    for (i = 0; i < NV; ++i) {
        double t = 1.3 * i;
        xy[2 * i] = t + 0.3 * (test_uniform(seed) - 0.5);
        xy[2 * i + 1] = 3.0 * sin(0.35 * t) + 0.3 * (test_uniform(seed) - 0.5);
    }
    return NV;
}

/* Curvature by finite differences of evaluated points at c - e, c, c + e
 * (Menger curvature of the three: kappa(c) + O(e^2)). */
static double menger(const fsa_spline *sp, double c, double e)
{
    double x[3], y[3], ax, ay, bx, by;
    int i;
    for (i = 0; i < 3; ++i) {
        assert_int_equal(fsa_spline_eval_xy(sp, c + (i - 1) * e, &x[i], &y[i]), FSA_OK);
    }
    ax = x[1] - x[0];
    ay = y[1] - y[0];
    bx = x[2] - x[1];
    by = y[2] - y[1];
    return 2.0 * (ax * by - ay * bx) /
           (hypot(ax, ay) * hypot(bx, by) * hypot(x[2] - x[0], y[2] - y[0]));
}

/* The curvature at s seen from one side (dir -1: before s, +1: after) by
 * points on that side only: the Menger curvatures centred at s + dir e and
 * s + 2 dir e extrapolated linearly to s (O(e^2) where the curve is C3 on
 * that side, as each quintic span is). */
static double side_curvature(const fsa_spline *sp, double s, double e, int dir)
{
    return 2.0 * menger(sp, s + dir * e, e) - menger(sp, s + 2.0 * dir * e, e);
}

/* The worst difference over the inner vertices between the curvatures
 * seen from either side at offset e. */
static double worst_side_step(const fsa_spline *sp, double e)
{
    double worst = 0.0;
    int v;
    for (v = 1; v < sp->n - 1; ++v) {
        double s = sp->knots[v].s0_m;
        worst = fmax(worst, fabs(side_curvature(sp, s, e, -1) - side_curvature(sp, s, e, 1)));
    }
    return worst;
}

static void test_c2(void **state)
{
    double xy[2 * NV], w3, w1;
    uint64_t seed = 11;
    fsa_spline sp;
    int n = meander(xy, &seed), v;
    (void)state;
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, xy, n, 0, 0, NULL), FSA_OK);
    for (v = 1; v < n - 1; ++v) {
        double l[3][2], r[3][2];
        int c;
        span_derivs(&sp, v - 1, span_h(&sp, v - 1), l);
        span_derivs(&sp, v, 0.0, r);
        for (c = 0; c < 2; ++c) {
            assert_close_abs(l[0][c], r[0][c], 1e-12 * (1.0 + fabs(r[0][c])));
            assert_close_abs(l[1][c], r[1][c], 1e-9);
            assert_close_abs(l[2][c], r[2][c], 1e-7);
        }
    }
    /* The curvature the evaluated points show on either side of a vertex:
     * where the curve is C2 the step is the extrapolations' O(e^2) and
     * shrinks 9x from e = 3 mm to 1 mm; a jump in curvature (a C1 joint)
     * would stay. */
    w3 = worst_side_step(&sp, 3e-3);
    w1 = worst_side_step(&sp, 1e-3);
    printf("local spline C2: worst one-sided curvature step %.3g / %.3g 1/m at e = 3 / 1 mm\n",
           w3, w1);
    assert_true(w1 < 5e-5);
    assert_true(w3 > 5.0 * w1);
}

static void test_line_to_circle(void **state)
{
    /* A straight line joined to a circle of radius 5 at their common
     * tangent (a C1 joint with a curvature jump of 0.2 1/m): the local
     * spline through their vertices ramps its curvature over the spans
     * around the joint instead, continuous at the joint vertex (5), a line
     * where a vertex's stencil is on the line and the circle's curvature
     * where it is on the circle. */
    double xy[2 * 11], d[3][2];
    fsa_spline a;
    int i;
    (void)state;
    for (i = 0; i < 6; ++i) {
        xy[2 * i] = -6.0 + i; /* the line y = 0 up to x = -1 */
        xy[2 * i + 1] = 0.0;
    }
    for (i = 0; i < 5; ++i) {
        double t = 0.2 * (i + 1);
        xy[2 * (i + 6)] = -1.0 + 5.0 * sin(t);
        xy[2 * (i + 6) + 1] = 5.0 - 5.0 * cos(t);
    }
    assert_int_equal(fsa_spline_fit_local(&a, g_kn, NV, xy, 11, 0, 0, NULL), FSA_OK);
    assert_true(fabs(side_curvature(&a, a.knots[5].s0_m, 1e-3, -1) -
                     side_curvature(&a, a.knots[5].s0_m, 1e-3, 1)) < 1e-4);
    for (i = 0; i <= 3; ++i) { /* stencils 0 .. 4, 1 .. 5 */
        span_derivs(&a, i, 0.0, d);
        assert_close_abs(curvature_of(d), 0.0, 1e-12);
    }
    span_derivs(&a, 8, 0.0, d); /* stencil 6 .. 10: on the circle */
    assert_close_rel(curvature_of(d), 0.2, 3e-3, 0.0);
}

static int same_span(const fsa_spline *a, int ka, const fsa_spline *b, int kb)
{
    double ax[6], ay[6], ah, bx[6], by[6], bh;
    (void)fsa_spline_span_poly(a, ka, ax, ay, &ah);
    (void)fsa_spline_span_poly(b, kb, bx, by, &bh);
    return memcmp(ax, bx, sizeof ax) == 0 && memcmp(ay, by, sizeof ay) == 0 && ah == bh &&
           memcmp(&a->knots[ka].len_m, &b->knots[kb].len_m, sizeof(double)) == 0;
}

static void test_locality_and_carry(void **state)
{
    double xy[2 * NV], xy2[2 * NV], keep[NV];
    uint64_t seed = 5;
    fsa_spline a, b;
    int n = meander(xy, &seed), k, v, drop = 3, add = 2;
    (void)state;
    assert_int_equal(fsa_spline_fit_local(&a, g_kn, NV, xy, n, 0, 0, NULL), FSA_OK);
    /* Move vertex 10: spans 7 .. 12 (their end shapes read it) change, the
     * others are the same bit for bit. */
    memcpy(xy2, xy, sizeof xy);
    xy2[2 * 10 + 1] += 0.25;
    assert_int_equal(fsa_spline_fit_local(&b, g_kn2, NV, xy2, n, 0, 0, NULL), FSA_OK);
    for (k = 0; k < n - 1; ++k) {
        assert_int_equal(same_span(&a, k, &b, k), k < 7 || k > 12);
    }
    /* Drop 3 vertices at the start, append 2 (a planner sliding forward),
     * carrying the old coordinates of vertices 2 .. n-6 (new indices, old
     * 5 .. n-3: the vertices whose stencils are central in both plans, so
     * the spans between have their shapes from the same vertices): those
     * spans keep their coordinates bit for bit. */
    memcpy(xy2, xy + 2 * drop, sizeof(double) * 2 * (size_t)(n - drop));
    for (v = 0; v < add; ++v) {
        xy2[2 * (n - drop + v)] = xy[2 * (n - 1)] + 1.2 * (v + 1);
        xy2[2 * (n - drop + v) + 1] = xy[2 * (n - 1) + 1] + 0.4 * (v + 1);
    }
    for (v = 2; v <= n - drop - 3; ++v) {
        keep[v - 2] = a.knots[v + drop].s0_m;
    }
    assert_int_equal(fsa_spline_fit_local(&b, g_kn2, NV, xy2, n - drop + add, 2, n - drop - 3,
                                          keep),
                     FSA_OK);
    for (k = 2; k < n - drop - 3; ++k) {
        assert_true(same_span(&a, k + drop, &b, k));
        assert_true(memcmp(&a.knots[k + drop].s0_m, &b.knots[k].s0_m, sizeof(double)) == 0);
    }
    /* the new first two spans (one-sided shapes now) are others, the
     * start near the old vertex's */
    assert_false(same_span(&a, drop, &b, 0));
    assert_false(same_span(&a, drop + 1, &b, 1));
    assert_close_abs(b.knots[0].s0_m, a.knots[drop].s0_m, 0.1);
    assert_true(b.knots[0].s0_m > 0.0);
    {
        /* a point on a carried span evaluates to the same bits */
        double s = 0.5 * (b.knots[5].s0_m + b.knots[6].s0_m), x1, y1, p1, x2, y2, p2;
        assert_int_equal(fsa_spline_eval(&a, s, &x1, &y1, &p1), FSA_OK);
        assert_int_equal(fsa_spline_eval(&b, s, &x2, &y2, &p2), FSA_OK);
        assert_true(x1 == x2 && y1 == y2 && p1 == p2);
    }
}

/* fsa_path_sample on a local spline whose arc lengths start past 0 (carried
 * from an earlier plan): from its first vertex to its last, step apart. */
static void test_sample_carried(void **state)
{
    static fsa_path_point pts[64];
    double xy[2 * 6], keep[2] = {100.0, 102.0};
    fsa_spline sp;
    int i, n;
    (void)state;
    for (i = 0; i < 6; ++i) {
        xy[2 * i] = 2.0 * i; /* a line along x, 2 m apart */
        xy[2 * i + 1] = 1.0;
    }
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, xy, 6, 2, 3, keep), FSA_OK);
    assert_close_abs(sp.knots[0].s0_m, 96.0, 1e-9);
    assert_close_abs(sp.length_m, 106.0, 1e-9);
    assert_int_equal(fsa_path_sample(&sp, 0.5, pts, 64, &n), FSA_OK);
    assert_int_equal(n, 21); /* 10 m at 0.5 m, both ends */
    for (i = 0; i < n; ++i) {
        assert_close_abs(pts[i].x_m, 0.5 * i, 1e-9);
        assert_close_abs(pts[i].y_m, 1.0, 1e-12);
        assert_close_abs(pts[i].s_m, 96.0 + 0.5 * i, 1e-9);
    }
}

static void test_bad_input(void **state)
{
    double rev[6] = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0}; /* back onto the first */
    double back[6] = {0.0, 0.0, 2.0, 0.0, 1.0, 0.0}; /* a reversal on one line */
    double dup[6] = {0.0, 0.0, 1.0, 1.0, 1.0, 1.0};
    double back5[10] = {0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 1.5, 0.0, 3.0, 0.0}; /* back and on */
    double ok[6] = {0.0, 0.0, 1.0, 0.2, 2.0, 0.0}, s_bad[2] = {1.0, 0.5}, s_nan[2] = {0.0, NAN};
    fsa_spline sp;
    (void)state;
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, rev, 3, 0, 0, NULL), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, back, 3, 0, 0, NULL), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, dup, 3, 0, 0, NULL), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, back5, 5, 0, 0, NULL), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, 2, ok, 3, 0, 0, NULL), FSA_E_CAPACITY);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, ok, 3, 0, 1, s_bad), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, ok, 3, 0, 1, s_nan), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, ok, 3, 1, 3, s_bad), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, ok, 3, 2, 1, s_bad), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(NULL, g_kn, NV, ok, 3, 0, 0, NULL), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, ok, 1, 0, 0, NULL), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, ok, 3, 0, 0, NULL), FSA_OK);
    /* two vertices: the straight chord */
    assert_int_equal(fsa_spline_fit_local(&sp, g_kn, NV, ok, 2, 0, 0, NULL), FSA_OK);
    assert_close_abs(sp.length_m, hypot(1.0, 0.2), 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_line),
        cmocka_unit_test(test_circle),
        cmocka_unit_test(test_c2),
        cmocka_unit_test(test_line_to_circle),
        cmocka_unit_test(test_locality_and_carry),
        cmocka_unit_test(test_sample_carried),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
