/* fsa_polygon_from_rows: a point's polygon from all its rows at once (the
 * two envelopes of the rows solved for u). Closed forms first, then the
 * property that holds it to the row-by-row clip (fsa_polygon_clip_all,
 * itself held to the frozen reference clip by test_geometry): the same set
 * within eps per row, every edge on its own row's line, every vertex
 * feasible, convex and counter-clockwise, and the same controllable sets.
 * Then the rows' x range without the polygon (fsa_polygon_rows_x_range)
 * and the controllable sets straight from rows (fsa_reach_profile_rows):
 * closed forms, and both held to the polygons' x extent and pass. */
#include "support.h"

#include <string.h>

#include "fsa/polygon.h"
#include "fsa/reach.h"
#include "points.h"

#define EPS 1e-9

static void assert_vertex(const fsa_polygon *p, int i, double u, double x, int label)
{
    assert_true(i < p->n);
    assert_true(fabs(p->u[i] - u) <= 1e-12 * (1.0 + fabs(u)));
    assert_true(fabs(p->x[i] - x) <= 1e-12 * (1.0 + fabs(x)));
    assert_int_equal(p->label[i], label);
}

/* No rows: the box, counter-clockwise from its lowest-x, least-u corner. */
static void test_rows_box_only(void **state)
{
    fsa_polygon p;
    (void)state;
    assert_int_equal(fsa_polygon_from_rows(&p, -3.0, 4.0, 1.0, 9.0, NULL, NULL, 0, EPS), FSA_OK);
    assert_int_equal(p.n, 4);
    assert_vertex(&p, 0, -3.0, 1.0, FSA_LABEL_BOX);
    assert_vertex(&p, 1, 4.0, 1.0, FSA_LABEL_BOX);
    assert_vertex(&p, 2, 4.0, 9.0, FSA_LABEL_BOX);
    assert_vertex(&p, 3, -3.0, 9.0, FSA_LABEL_BOX);
}

/* u <= 5 - x/20 and u >= -5 + x/20 in |u| <= 10, 0 <= x <= 100: the
 * triangle (-5, 0), (5, 0), (0, 100); its slanted edges carry their rows'
 * labels. Rows at any scale (x 3 and x 1e-4) make the same polygon. */
static void test_rows_triangle(void **state)
{
    const double abc[6] = {3.0, 0.15, -15.0, -1e-4, 5e-6, -5e-4};
    const int label[2] = {10, 11};
    fsa_polygon p;
    (void)state;
    assert_int_equal(fsa_polygon_from_rows(&p, -10.0, 10.0, 0.0, 100.0, abc, label, 2, 0.0),
                     FSA_OK);
    assert_int_equal(p.n, 3);
    assert_vertex(&p, 0, -5.0, 0.0, FSA_LABEL_BOX);
    assert_vertex(&p, 1, 5.0, 0.0, 10);
    assert_vertex(&p, 2, 0.0, 100.0, 11);
    assert_true(fabs(fsa_polygon_area(&p) - 500.0) <= 1e-9);
}

/* Rows with a = 0 bound x; a row so steep (a = 1e-20) that it is one bound
 * x too: the rectangle |u| <= 10, 10 <= x <= 30. */
static void test_rows_x_bounds_and_steep(void **state)
{
    const double abc[9] = {0.0, 1.0, -50.0, 0.0, -1.0, 10.0, 1e-20, 1.0, -30.0};
    const int label[3] = {20, 21, 22};
    fsa_polygon p;
    (void)state;
    assert_int_equal(fsa_polygon_from_rows(&p, -10.0, 10.0, 0.0, 100.0, abc, label, 3, EPS),
                     FSA_OK);
    assert_int_equal(p.n, 4);
    assert_vertex(&p, 0, -10.0, 10.0 - EPS, 21);
    assert_vertex(&p, 1, 10.0, 10.0 - EPS, FSA_LABEL_BOX);
    assert_vertex(&p, 2, 10.0, 30.0 + EPS, 22);
    assert_vertex(&p, 3, -10.0, 30.0 + EPS, FSA_LABEL_BOX);
}

/* A point, a segment, empty; the eps that keeps a row missed by less than
 * eps from emptying the polygon; degenerate rows c <= 0. */
static void test_rows_degenerate(void **state)
{
    const double point[12] = {1.0, 0.0, -1.0, -1.0, 0.0, 1.0, 0.0, 1.0, -2.0, 0.0, -1.0, 2.0};
    const double apart[6] = {1.0, 0.0, 0.0, -1.0, 0.0, 0.5e-9};
    const double never[3] = {1e-14, 0.0, 1.0}, always[3] = {0.0, 0.0, -1.0};
    fsa_polygon p;
    (void)state;
    assert_int_equal(fsa_polygon_from_rows(&p, -5.0, 5.0, 0.0, 3.0, point, NULL, 4, 0.0), FSA_OK);
    assert_int_equal(p.n, 1);
    assert_vertex(&p, 0, 1.0, 2.0, 0);
    assert_int_equal(fsa_polygon_from_rows(&p, -5.0, 5.0, 0.0, 3.0, point, NULL, 2, 0.0), FSA_OK);
    assert_int_equal(p.n, 2);
    assert_vertex(&p, 0, 1.0, 0.0, 0);
    assert_vertex(&p, 1, 1.0, 3.0, 0);
    /* u <= 0 and u >= 0.5e-9: empty exactly, a sliver within eps = 1e-9 */
    assert_int_equal(fsa_polygon_from_rows(&p, -5.0, 5.0, 0.0, 3.0, apart, NULL, 2, 0.0), FSA_OK);
    assert_int_equal(p.n, 0);
    assert_int_equal(fsa_polygon_from_rows(&p, -5.0, 5.0, 0.0, 3.0, apart, NULL, 2, EPS), FSA_OK);
    assert_int_equal(p.n, 4); /* -0.5e-9 <= u <= 1e-9: each row moved out by eps */
    assert_true(fabs(p.u[1] - p.u[0] - 1.5e-9) <= 1e-15);
    assert_int_equal(fsa_polygon_from_rows(&p, -5.0, 5.0, 0.0, 3.0, never, NULL, 1, EPS), FSA_OK);
    assert_int_equal(p.n, 0);
    assert_int_equal(fsa_polygon_from_rows(&p, -5.0, 5.0, 0.0, 3.0, always, NULL, 1, EPS), FSA_OK);
    assert_int_equal(p.n, 4);
}

/* Bad input: FSA_E_ARG and p untouched. */
static void test_rows_errors(void **state)
{
    double abc[6] = {1.0, 0.0, -1.0, 1.0, 0.0, -1.0};
    fsa_polygon p;
    (void)state;
    p.n = 3;
    abc[4] = NAN;
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, abc, NULL, 2, EPS), FSA_E_ARG);
    abc[4] = INFINITY;
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, abc, NULL, 2, EPS), FSA_E_ARG);
    abc[4] = 0.0;
    abc[2] = -INFINITY;
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, abc, NULL, 2, EPS), FSA_E_ARG);
    abc[2] = -1.0;
    assert_int_equal(fsa_polygon_from_rows(NULL, -1.0, 1.0, 0.0, 1.0, abc, NULL, 2, EPS), FSA_E_ARG);
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, NULL, NULL, 2, EPS), FSA_E_ARG);
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, abc, NULL, -1, EPS), FSA_E_ARG);
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, abc, NULL,
                                           FSA_POLY_ROWS_MAX + 1, EPS), FSA_E_ARG);
    assert_int_equal(fsa_polygon_from_rows(&p, 1.0, -1.0, 0.0, 1.0, abc, NULL, 2, EPS), FSA_E_ARG);
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, NAN, abc, NULL, 2, EPS), FSA_E_ARG);
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, abc, NULL, 2, -1e-9), FSA_E_ARG);
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, abc, NULL, 2, NAN), FSA_E_ARG);
    assert_int_equal(p.n, 3);
}

/* The n tangents of a circle of radius R about (0, 50): the regular n-gon
 * around it, every vertex at R / cos(pi / n), area n R^2 tan(pi / n), each
 * edge on its own tangent; more vertices than FSA_POLY_MAX_VERTS:
 * FSA_E_CAPACITY, p untouched. */
static int circle_rows(int n, double R, double *abc, int *label)
{
    int i;
    for (i = 0; i < n; ++i) {
        double t = 2.0 * M_PI * (i + 0.5) / n;
        abc[3 * i] = cos(t);
        abc[3 * i + 1] = sin(t);
        abc[3 * i + 2] = -sin(t) * 50.0 - R;
        label[i] = i;
    }
    return n;
}

static void test_rows_circle_and_capacity(void **state)
{
    double abc[3 * 40];
    int label[40], i, n = circle_rows(24, 10.0, abc, label);
    double r_vertex = 10.0 / cos(M_PI / n);
    fsa_polygon p;
    (void)state;
    assert_int_equal(fsa_polygon_from_rows(&p, -100.0, 100.0, 0.0, 1000.0, abc, label, n, 0.0),
                     FSA_OK);
    assert_int_equal(p.n, n);
    for (i = 0; i < p.n; ++i) {
        int j = (i + 1) % p.n, k = p.label[i];
        assert_true(fabs(hypot(p.u[i], p.x[i] - 50.0) - r_vertex) <= 1e-9);
        /* edge i -> j lies on tangent k */
        assert_true(k >= 0 && k < n);
        assert_true(fabs(abc[3 * k] * p.u[i] + abc[3 * k + 1] * p.x[i] + abc[3 * k + 2]) <= 1e-9);
        assert_true(fabs(abc[3 * k] * p.u[j] + abc[3 * k + 1] * p.x[j] + abc[3 * k + 2]) <= 1e-9);
    }
    assert_true(fabs(fsa_polygon_area(&p) - n * 100.0 * tan(M_PI / n)) <= 1e-9);
    n = circle_rows(40, 10.0, abc, label);
    p.n = 3;
    assert_int_equal(fsa_polygon_from_rows(&p, -100.0, 100.0, 0.0, 1000.0, abc, label, n, 0.0),
                     FSA_E_CAPACITY);
    assert_int_equal(p.n, 3);
}

/* ---- Property: the envelopes against the row-by-row clip ------------------ */

static uint64_t rows_rng = 0x9E3779B97F4A7C15ULL;

static double rows_uniform(void)
{
    return test_uniform(&rows_rng);
}

/* A random problem in box b = (u_min, u_max, x_min, x_max): rows in
 * random directions, at any scale, most of them keeping a point q of the
 * box's middle inside (at a random distance from their line, so that the
 * polygon is seldom empty), the rest through a random point; with
 * duplicates, parallel pairs, axis-parallel rows and rows that cut nothing
 * or everything mixed in. Returns the row count. */
static int random_rows(const double b[4], double *abc)
{
    int m = (int)(rows_uniform() * 41.0), i;
    double uq = b[0] + (0.3 + 0.4 * rows_uniform()) * (b[1] - b[0]);
    double xq = b[2] + (0.3 + 0.4 * rows_uniform()) * (b[3] - b[2]);
    double spread = 0.3 * hypot(b[1] - b[0], b[3] - b[2]);
    for (i = 0; i < m; ++i) {
        double t = 2.0 * M_PI * rows_uniform(), a = cos(t), bb = sin(t);
        double u0 = b[0] + (0.2 + 0.6 * rows_uniform()) * (b[1] - b[0]);
        double x0 = b[2] + (0.2 + 0.6 * rows_uniform()) * (b[3] - b[2]);
        double scale = pow(10.0, 12.0 * rows_uniform() - 6.0), kind = rows_uniform();
        double c;
        if (kind < 0.08) {
            a = 0.0;
            bb = rows_uniform() < 0.5 ? 1.0 : -1.0;
        } else if (kind < 0.16) {
            a = rows_uniform() < 0.5 ? 1.0 : -1.0;
            bb = 0.0;
        }
        c = rows_uniform() < 0.9 ? -(a * uq + bb * xq) - spread * pow(rows_uniform(), 3.0)
                                 : -(a * u0 + bb * x0);
        abc[3 * i] = a * scale;
        abc[3 * i + 1] = bb * scale;
        abc[3 * i + 2] = c * scale;
        if (kind > 0.92 && i > 0) { /* a duplicate, or the previous row's parallel */
            abc[3 * i] = abc[3 * i - 3];
            abc[3 * i + 1] = abc[3 * i - 2];
            abc[3 * i + 2] = abc[3 * i - 1] * (kind > 0.96 ? 1.0 : -1.0);
        } else if (kind > 0.88) { /* far outside (cuts nothing) or beyond (cuts all) */
            abc[3 * i + 2] += (rows_uniform() < 0.9 ? -1.0 : 1.0) * 1e6 * scale;
        }
    }
    return m;
}

/* The reference: the box clipped row by row, each row normalised (a
 * degenerate one is c <= 0, as fsa_polygon_from_rows reads it). */
static void clip_rows(const double b[4], const double *abc, int m, fsa_polygon *p)
{
    int i;
    assert_int_equal(fsa_polygon_box(p, b[0], b[1], b[2], b[3]), FSA_OK);
    for (i = 0; i < m; ++i) {
        fsa_halfplane h;
        fsa_status st = fsa_halfplane_make(abc[3 * i], abc[3 * i + 1], abc[3 * i + 2], i, &h);
        if (st == FSA_E_DEGENERATE) {
            p->n = abc[3 * i + 2] > 0.0 ? 0 : p->n;
        } else {
            assert_int_equal(st, FSA_OK);
            assert_int_equal(fsa_polygon_clip_all(p, &h, 1, EPS, NULL), FSA_OK);
        }
    }
}

/* Side of (u, x) of row i in its normalised units. */
static double row_side(const double *abc, int i, double u, double x)
{
    double n = hypot(abc[3 * i], abc[3 * i + 1]);
    return (abc[3 * i] * u + abc[3 * i + 1] * x + abc[3 * i + 2]) / n;
}

/* 1 if edge i of p lies on the box's side or its row's relaxed line. */
static int edge_on_its_line(const fsa_polygon *p, int i, const double b[4], const double *abc,
                            double tol)
{
    int j = (i + 1) % p->n, k = p->label[i];
    if (k == FSA_LABEL_BOX) {
        int on_u = (fabs(p->u[i] - b[0]) <= tol && fabs(p->u[j] - b[0]) <= tol) ||
                   (fabs(p->u[i] - b[1]) <= tol && fabs(p->u[j] - b[1]) <= tol);
        int on_x = (fabs(p->x[i] - b[2]) <= tol && fabs(p->x[j] - b[2]) <= tol) ||
                   (fabs(p->x[i] - b[3]) <= tol && fabs(p->x[j] - b[3]) <= tol);
        return on_u || on_x;
    }
    return fabs(row_side(abc, k, p->u[i], p->x[i]) - EPS) <= tol &&
           fabs(row_side(abc, k, p->u[j], p->x[j]) - EPS) <= tol;
}

/* The checks of one problem; returns the number that failed. */
static int check_problem(const double b[4], const double *abc, int m, const fsa_polygon *p,
                         const fsa_polygon *ref)
{
    double scale = 1.0 + fabs(b[0]) + fabs(b[1]) + fabs(b[3]), tol = 1e-7 * scale;
    int fails = 0, i, j, d;
    if (p->n == 0 || ref->n == 0) {
        /* only a sliver under eps may be empty on one side */
        return (p->n == 0 ? polygon_diameter(ref) : polygon_diameter(p)) > 1e-6 * scale;
    }
    for (d = 0; d < 32; ++d) {
        double t = 2.0 * M_PI * d / 32.0;
        fails += fabs(polygon_support(p, cos(t), sin(t)) - polygon_support(ref, cos(t), sin(t))) > tol;
    }
    for (i = 0; i < p->n; ++i) {
        const int k = (i + 1) % p->n, l = (i + 2) % p->n;
        double cross = (p->u[k] - p->u[i]) * (p->x[l] - p->x[k]) -
                       (p->x[k] - p->x[i]) * (p->u[l] - p->u[k]);
        fails += !edge_on_its_line(p, i, b, abc, tol);
        fails += p->n >= 3 && cross < -tol * scale; /* convex, counter-clockwise */
        fails += p->u[i] < b[0] - tol || p->u[i] > b[1] + tol || p->x[i] < b[2] - tol ||
                 p->x[i] > b[3] + tol;
        for (j = 0; j < m; ++j) {
            if (hypot(abc[3 * j], abc[3 * j + 1]) > 1e-12 * (1.0 + fabs(abc[3 * j + 2]))) {
                fails += row_side(abc, j, p->u[i], p->x[i]) > EPS + tol;
            }
        }
    }
    return fails;
}

static void test_rows_match_clips(void **state)
{
    int trial, fails = 0, nonempty = 0, worst = 0;
    (void)state;
    for (trial = 0; trial < 3000; ++trial) {
        double b[4], abc[3 * 40];
        fsa_polygon p, ref;
        int m, f;
        b[0] = -(1.0 + 999.0 * rows_uniform());
        b[1] = -b[0] * (0.2 + rows_uniform());
        b[2] = 0.0;
        b[3] = 1.0 + 1e4 * rows_uniform();
        int lab[40], i;
        m = random_rows(b, abc);
        for (i = 0; i < m; ++i) {
            lab[i] = i; /* edge_on_its_line reads the row back from its label */
        }
        assert_int_equal(fsa_polygon_from_rows(&p, b[0], b[1], b[2], b[3], abc, lab, m, EPS),
                         FSA_OK);
        clip_rows(b, abc, m, &ref);
        f = check_problem(b, abc, m, &p, &ref);
        fails += f;
        worst = f > worst ? f : worst;
        nonempty += p.n > 0;
    }
    print_message("from_rows vs clips: 3000 problems, %d non-empty, %d failed checks\n", nonempty,
                  fails);
    assert_true(nonempty > 1000); /* the draw is not all empty polygons */
    assert_int_equal(fails, 0);
}

/* The controllable sets of a window built both ways agree (the pass reads
 * vertices, not bytes): random windows of 60 points, 0 .. 40 rows each. */
static void test_rows_same_sets(void **state)
{
    static fsa_polygon a[60], c[60];
    double s[60];
    int w, k, kept_a, kept_c;
    (void)state;
    for (w = 0; w < 40; ++w) {
        fsa_interval Ka[60], Kc[60];
        const double b[4] = {-20.0, 20.0, 0.0, 400.0};
        for (k = 0; k < 60; ++k) {
            double abc[3 * 40];
            int m = random_rows(b, abc);
            s[k] = 0.25 * k;
            assert_int_equal(fsa_polygon_from_rows(&a[k], b[0], b[1], b[2], b[3], abc, NULL, m,
                                                   EPS), FSA_OK);
            clip_rows(b, abc, m, &c[k]);
        }
        assert_int_equal(fsa_reach_profile_arrays(a, s, 60, 0.0, Ka, &kept_a), FSA_OK);
        assert_int_equal(fsa_reach_profile_arrays(c, s, 60, 0.0, Kc, &kept_c), FSA_OK);
        assert_int_equal(kept_a, kept_c);
        for (k = 0; k < kept_a; ++k) {
            assert_true(fabs(Ka[k].lo - Kc[k].lo) <= 1e-6 * (1.0 + fabs(Kc[k].lo)));
            assert_true(fabs(Ka[k].hi - Kc[k].hi) <= 1e-6 * (1.0 + fabs(Kc[k].hi)));
        }
    }
}

/* ---- Regressions (tests/fuzz/fuzz_rows.c and the review of s7-rowsfuzz) -- */

/* A box thinner in u than eps/2 (u_min == u_max included) reads every row
 * as an x bound; one with b = 0 is then c <= 0 over the box (u <= -1 here:
 * empty), not dropped. */
static void test_rows_thin_box_u_rows(void **state)
{
    const double never[3] = {1.0, 0.0, 1.0}, ok[3] = {1.0, 0.0, -1.0};
    fsa_polygon p;
    (void)state;
    assert_int_equal(fsa_polygon_from_rows(&p, 0.0, 0.0, 0.0, 10.0, never, NULL, 1, EPS), FSA_OK);
    assert_int_equal(p.n, 0);
    assert_int_equal(fsa_polygon_from_rows(&p, -1e-10, 1e-10, 0.0, 10.0, never, NULL, 1, EPS),
                     FSA_OK);
    assert_int_equal(p.n, 0);
    assert_int_equal(fsa_polygon_from_rows(&p, 0.0, 0.0, 0.0, 10.0, ok, NULL, 1, EPS), FSA_OK);
    assert_int_equal(p.n, 2); /* the segment u = 0, 0 <= x <= 10 */
    assert_true(fabs(p.x[1] - p.x[0]) == 10.0 && p.u[0] == 0.0 && p.u[1] == 0.0);
}

/* Finite rows whose |(a, b)| overflows a*a + b*b (any scale is any
 * scale): u <= 1 at 1e200, u + x <= 10 at 1e300; not FSA_E_ARG. */
static void test_rows_huge_scale(void **state)
{
    const double r1[3] = {1e200, 0.0, -1e200}, r2[3] = {1e300, 1e300, -1e301};
    fsa_polygon p;
    (void)state;
    assert_int_equal(fsa_polygon_from_rows(&p, -10.0, 10.0, 0.0, 10.0, r1, NULL, 1, 0.0), FSA_OK);
    assert_int_equal(p.n, 4);
    assert_vertex(&p, 1, 1.0, 0.0, 0);
    assert_vertex(&p, 2, 1.0, 10.0, FSA_LABEL_BOX);
    assert_int_equal(fsa_polygon_from_rows(&p, -10.0, 10.0, 0.0, 10.0, r2, NULL, 1, 0.0), FSA_OK);
    assert_int_equal(p.n, 4);
    assert_vertex(&p, 1, 10.0, 0.0, 0);
    assert_vertex(&p, 2, 0.0, 10.0, FSA_LABEL_BOX);
}

/* The tangents of a circle whose horizontal ones come out of cos() as
 * a = +-1.8e-16, not 0, at eps = 0: rows so steep in u(x) that an ulp of
 * x is a metre per second squared of u along them. Every one of the n
 * vertices at R / cos(pi / n) (not a chain lost at a rounded tie). */
static void test_rows_subulp_steep(void **state)
{
    double abc[3 * 40];
    int label[40], i, n = circle_rows(30, 10.0, abc, label);
    fsa_polygon p;
    (void)state;
    assert_true(fabs(abc[3 * 22]) > 0.0 && fabs(abc[3 * 22]) < 1e-15); /* the premise */
    assert_int_equal(fsa_polygon_from_rows(&p, -100.0, 100.0, 0.0, 1000.0, abc, label, n, 0.0),
                     FSA_OK);
    assert_int_equal(p.n, n);
    for (i = 0; i < p.n; ++i) {
        assert_true(fabs(hypot(p.u[i], p.x[i] - 50.0) - 10.0 / cos(M_PI / n)) <= 1e-9);
    }
    assert_true(fabs(fsa_polygon_area(&p) - n * 100.0 * tan(M_PI / n)) <= 1e-9);
}

/* FSA_POLY_MAX_VERTS vertices fit: the 32-gon of 32 tangents (pointed at
 * both ends, where the walk's count over-estimates by two); 33 do not. */
static void test_rows_capacity_exact(void **state)
{
    double abc[3 * 40];
    int label[40], n;
    fsa_polygon p;
    (void)state;
    for (n = FSA_POLY_MAX_VERTS - 1; n <= FSA_POLY_MAX_VERTS; ++n) {
        int i;
        circle_rows(n, 10.0, abc, label);
        for (i = 0; i < n; ++i) {
            assert_true(fabs(abc[3 * i]) > 1e-3); /* no horizontal tangent: pointed ends */
        }
        assert_int_equal(fsa_polygon_from_rows(&p, -100.0, 100.0, 0.0, 1000.0, abc, label, n,
                                               0.0), FSA_OK);
        assert_int_equal(p.n, n);
    }
    circle_rows(FSA_POLY_MAX_VERTS + 1, 10.0, abc, label);
    p.n = 3;
    assert_int_equal(fsa_polygon_from_rows(&p, -100.0, 100.0, 0.0, 1000.0, abc, label,
                                           FSA_POLY_MAX_VERTS + 1, 0.0), FSA_E_CAPACITY);
    assert_int_equal(p.n, 3);
}

/* The polygon's lowest point exactly at a kink of the upper envelope
 * (u <= x, u <= 4 - x, u >= 6 - 2x: the bottom (2, 2)): the edge that
 * leaves it upwards lies on u <= 4 - x, and carries its label. */
static void test_rows_end_at_kink(void **state)
{
    const double abc[9] = {1.0, -1.0, 0.0, 1.0, 1.0, -4.0, -1.0, -2.0, 6.0};
    const int label[3] = {10, 11, 12};
    fsa_polygon p;
    (void)state;
    assert_int_equal(fsa_polygon_from_rows(&p, -10.0, 10.0, 0.0, 10.0, abc, label, 3, 0.0),
                     FSA_OK);
    assert_int_equal(p.n, 4);
    assert_vertex(&p, 0, 2.0, 2.0, 11);
    assert_vertex(&p, 1, -6.0, 10.0, FSA_LABEL_BOX);
    assert_vertex(&p, 2, -10.0, 10.0, FSA_LABEL_BOX);
    assert_vertex(&p, 3, -10.0, 8.0, 12);
}

/* A box or eps beyond 1e100 is FSA_E_ARG, p untouched (a box of 1e308
 * and a row (1, 1, 0) made inf - inf: a vertex 1.4e308 outside it); rows
 * of any magnitude are taken, and a box of 1e100 is. */
static void test_rows_bound_limit(void **state)
{
    const double abc[3] = {1e308, 1e308, 0.0};
    fsa_polygon p;
    (void)state;
    p.n = 3;
    assert_int_equal(fsa_polygon_from_rows(&p, -5e216, 1e308, 1e308, 1e308, abc, NULL, 1, 0.0),
                     FSA_E_ARG);
    assert_int_equal(fsa_polygon_from_rows(&p, -1.0, 1.0, 0.0, 1.0, abc, NULL, 1, 1e300),
                     FSA_E_ARG);
    assert_int_equal(p.n, 3);
    assert_int_equal(fsa_polygon_from_rows(&p, -1e100, 1e100, -1e100, 1e100, abc, NULL, 1, 1e100),
                     FSA_OK);
    assert_true(p.n >= 3);
    assert_true(fabs(p.u[0]) <= 1e100 && fabs(p.x[0]) <= 1e100);
}

/* Rows nearly parallel to the u axis (|a| / |b| from 1e-16 to 1e-6, two
 * a problem, with random others), eps 0 and 1e-9, against the clip: every
 * vertex within eps (+ rounding) of every row, and the support functions
 * within 1e-6 of the box's scale (an x bound read from a row of |a| under
 * 1.5e-8 loses a sliver that thin, which a narrow wedge widens). Reading
 * u(x) off such a line at 64 ulps put vertices 0.4 m/s^2 outside a row. */
static void test_rows_steep_rows(void **state)
{
    int trial, fails = 0;
    double worst_side = 0.0, worst_support = 0.0;
    (void)state;
    for (trial = 0; trial < 4000; ++trial) {
        const double b[4] = {-100.0, 100.0, 0.0, 100.0}, scale = 201.0;
        double abc[3 * 20], eps = trial % 2 ? EPS : 0.0;
        double uq = -2.0 + 4.0 * rows_uniform(), xq = 20.0 + 60.0 * rows_uniform();
        int m = 3 + (int)(rows_uniform() * 15.0), i, j, d;
        fsa_polygon p, ref;
        for (i = 0; i < m; ++i) {
            double t = 2.0 * M_PI * rows_uniform(), a = cos(t), bb = sin(t);
            if (i < 2) {
                a = (rows_uniform() < 0.5 ? -1.0 : 1.0) * pow(10.0, -16.0 + 10.0 * rows_uniform());
                bb = rows_uniform() < 0.5 ? -1.0 : 1.0;
            }
            abc[3 * i] = a;
            abc[3 * i + 1] = bb;
            abc[3 * i + 2] = -(a * uq + bb * xq) - 5.0 * pow(rows_uniform(), 2.0);
        }
        assert_int_equal(fsa_polygon_from_rows(&p, b[0], b[1], b[2], b[3], abc, NULL, m, eps),
                         FSA_OK);
        assert_int_equal(fsa_polygon_box(&ref, b[0], b[1], b[2], b[3]), FSA_OK);
        for (i = 0; i < m; ++i) {
            fsa_halfplane h;
            assert_int_equal(fsa_halfplane_make(abc[3 * i], abc[3 * i + 1], abc[3 * i + 2], i, &h),
                             FSA_OK);
            assert_int_equal(fsa_polygon_clip_all(&ref, &h, 1, eps, NULL), FSA_OK);
        }
        for (i = 0; i < p.n; ++i) {
            for (j = 0; j < m; ++j) {
                double e = row_side(abc, j, p.u[i], p.x[i]) - eps;
                worst_side = e > worst_side ? e : worst_side;
            }
        }
        if (p.n == 0 || ref.n == 0) {
            fails += (p.n == 0 ? polygon_diameter(&ref) : polygon_diameter(&p)) > 1e-6 * scale;
            continue;
        }
        for (d = 0; d < 64; ++d) {
            double t = 2.0 * M_PI * d / 64.0;
            double e = fabs(polygon_support(&p, cos(t), sin(t)) - polygon_support(&ref, cos(t), sin(t)));
            worst_support = e > worst_support ? e : worst_support;
        }
    }
    print_message("steep rows: worst side beyond eps %.3g, worst support difference %.3g, %d "
                  "emptiness mismatches\n", worst_side, worst_support, fails);
    assert_true(worst_side <= 1e-12 * 201.0);
    assert_true(worst_support <= 1e-6 * 201.0);
    assert_int_equal(fails, 0);
}

/* A box of u_min = u_max = -1 (its two lines parallel) and a row that
 * bounds x there from below, eps 1e-12: the segment u = -1, 9.94 <= x <= 10
 * (the scan up, meeting the parallel pair past a breakpoint where rounding
 * left the gap just under 0, put the end at x_max: one point). */
static void test_rows_parallel_end(void **state)
{
    const double abc[3] = {837.20684866722172, -589.62758801187351, 6697.6547893377738};
    const double x0 = (abc[2] - abc[0]) / -abc[1];
    const double epss[3] = {0.0, 1e-12, 1e-9};
    fsa_polygon p;
    int k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        assert_int_equal(fsa_polygon_from_rows(&p, -1.0, -1.0, 0.0, 10.0, abc, NULL, 1, epss[k]),
                         FSA_OK);
        assert_int_equal(p.n, 2);
        assert_true(p.u[0] == -1.0 && p.u[1] == -1.0);
        assert_true(fabs(p.x[0] - x0) <= 1e-8 && p.x[1] == 10.0);
    }
}

/* ---- The x range of rows, no polygon (fsa_polygon_rows_x_range) -------- */

/* range of rows with no guess; asserts FSA_OK */
static void x_range(const double b[4], const double *abc, int m, double *lo, double *hi)
{
    *lo = NAN;
    *hi = NAN;
    assert_int_equal(fsa_polygon_rows_x_range(b[0], b[1], b[2], b[3], abc, m, EPS, NULL, lo, hi), FSA_OK);
}

/* Closed forms: the box; u <= 4 - x / 2 against u >= -2 + x / 4 (their
 * gap 6 - 3x/4 closes at x = 8); x bounds; rows that leave nothing; every
 * guess (none, inside, outside, at an end) the same range. */
static void test_rows_x_range_closed_forms(void **state)
{
    const double b[4] = {-100.0, 100.0, 0.0, 100.0};
    /* u + x/2 - 4 <= 0 and -u + x/4 - 2 <= 0 */
    const double wedge[6] = {1.0, 0.5, -4.0, -1.0, 0.25, -2.0};
    /* x <= 5 and x >= 1 */
    const double xb[6] = {0.0, 1.0, -5.0, 0.0, -1.0, 1.0};
    /* u <= -1 and u >= 1 */
    const double none[6] = {1.0, 0.0, 1.0, -1.0, 0.0, 1.0};
    const double guesses[6] = {NAN, -5.0, 0.0, 3.0, 8.0, 50.0};
    double lo, hi;
    int g, h;
    (void)state;
    x_range(b, NULL, 0, &lo, &hi);
    assert_true(lo == 0.0 && hi == 100.0);
    for (g = 0; g < 6; ++g) {
        for (h = 0; h < 6; ++h) {
            double tol = 1e-8; /* eps relaxes each line by eps |(a, b)| / |a| */
            lo = guesses[g];
            hi = guesses[h];
            assert_int_equal(fsa_polygon_rows_x_range(b[0], b[1], b[2], b[3], wedge, 2, EPS, NULL,
                                                      &lo, &hi), FSA_OK);
            assert_true(lo == 0.0);
            assert_true(fabs(hi - 8.0) <= tol);
        }
    }
    x_range(b, xb, 2, &lo, &hi);
    assert_true(fabs(lo - 1.0) <= 1e-8 && fabs(hi - 5.0) <= 1e-8);
    x_range(b, none, 2, &lo, &hi);
    assert_true(lo > hi);
    /* a band 2 <= x + 4 u <= 6 (u <= 3/2 - x/4, u >= 1/2 - x/4): at x = 0
     * 3/2 >= 1/2, and from x = 5 on the gap 3/2 - x/4 - (-2 + x/4) closes
     * at x = 7: [0, 7], the same as with the two rows appended */
    {
        const fsa_rows_band band = {4.0, 2.0, 6.0};
        const double rows[12] = {1.0, 0.5, -4.0, -1.0, 0.25, -2.0, 4.0, 1.0, -6.0, -4.0, -1.0, 2.0};
        double lo2, hi2;
        lo = hi = NAN;
        assert_int_equal(fsa_polygon_rows_x_range(b[0], b[1], b[2], b[3], wedge, 2, EPS, &band,
                                                  &lo, &hi), FSA_OK);
        x_range(b, rows, 4, &lo2, &hi2);
        assert_true(lo == 0.0 && fabs(hi - 7.0) <= 1e-7);
        assert_true(lo == lo2 && hi == hi2);
    }
    /* and the wedge beyond the box: x >= 10 leaves nothing */
    {
        const double more[9] = {1.0, 0.5, -4.0, -1.0, 0.25, -2.0, 0.0, -1.0, 10.0};
        x_range(b, more, 3, &lo, &hi);
        assert_true(lo > hi);
    }
}

static void test_rows_x_range_errors(void **state)
{
    const double row[3 * FSA_POLY_ROWS_MAX] = {1.0, 0.0, -1.0}, bad[3] = {NAN, 0.0, 0.0};
    const fsa_rows_band band = {1.0, 0.0, 1.0}, nan_band = {NAN, 0.0, 1.0};
    double lo = 7.0, hi = 9.0;
    (void)state;
    assert_int_equal(fsa_polygon_rows_x_range(-1, 1, 0, 1, row, 1, EPS, NULL, NULL, &hi), FSA_E_ARG);
    assert_int_equal(fsa_polygon_rows_x_range(-1, 1, 0, 1, NULL, 1, EPS, NULL, &lo, &hi), FSA_E_ARG);
    assert_int_equal(fsa_polygon_rows_x_range(-1, 1, 0, 1, row, -1, EPS, NULL, &lo, &hi), FSA_E_ARG);
    assert_int_equal(fsa_polygon_rows_x_range(-1, 1, 0, 1, row, FSA_POLY_ROWS_MAX + 1, EPS, NULL,
                                              &lo, &hi), FSA_E_ARG);
    assert_int_equal(fsa_polygon_rows_x_range(-1, 1, 0, 1, row, FSA_POLY_ROWS_MAX - 1, EPS, &band,
                                              &lo, &hi), FSA_E_ARG);
    assert_int_equal(fsa_polygon_rows_x_range(-1, 1, 0, 1, row, 1, EPS, &nan_band, &lo, &hi),
                     FSA_E_ARG);
    assert_int_equal(fsa_polygon_rows_x_range(1, -1, 0, 1, row, 1, EPS, NULL, &lo, &hi), FSA_E_ARG);
    assert_int_equal(fsa_polygon_rows_x_range(-1, 1, 0, 1, row, 1, -1.0, NULL, &lo, &hi), FSA_E_ARG);
    assert_int_equal(fsa_polygon_rows_x_range(-1, 1, 0, 1, bad, 1, EPS, NULL, &lo, &hi), FSA_E_ARG);
    assert_true(lo == 7.0 && hi == 9.0); /* untouched */
}

/* Held to the polygon: on random problems the range is the x extent of
 * fsa_polygon_from_rows' polygon (empty where it is, but for slivers under
 * eps), from any guess. */
static void test_rows_x_range_matches_polygon(void **state)
{
    int trial, nonempty = 0, fails = 0, guessed = 0;
    (void)state;
    for (trial = 0; trial < 3000; ++trial) {
        double b[4], abc[3 * 40], lo, hi, plo = INFINITY, phi = -INFINITY, tol;
        fsa_polygon p;
        int m, i, g;
        b[0] = -(1.0 + 999.0 * rows_uniform());
        b[1] = -b[0] * (0.2 + rows_uniform());
        b[2] = 0.0;
        b[3] = 1.0 + 1e4 * rows_uniform();
        tol = 1e-9 * (1.0 + b[3]);
        m = random_rows(b, abc);
        assert_int_equal(fsa_polygon_from_rows(&p, b[0], b[1], b[2], b[3], abc, NULL, m, EPS),
                         FSA_OK);
        for (i = 0; i < p.n; ++i) {
            plo = p.x[i] < plo ? p.x[i] : plo;
            phi = p.x[i] > phi ? p.x[i] : phi;
        }
        x_range(b, abc, m, &lo, &hi);
        if (p.n == 0 || lo > hi) {
            /* only a sliver under eps may be empty on one side */
            fails += p.n > 0 ? polygon_diameter(&p) > 1e-6 * (1.0 + b[3] - b[0]) : (lo <= hi && hi - lo > tol);
            continue;
        }
        nonempty++;
        fails += fabs(lo - plo) > tol || fabs(hi - phi) > tol;
        for (g = 0; g < 4; ++g) { /* guesses anywhere give the same ends */
            double glo = b[3] * (1.2 * rows_uniform() - 0.1), ghi = b[3] * (1.2 * rows_uniform() - 0.1);
            assert_int_equal(fsa_polygon_rows_x_range(b[0], b[1], b[2], b[3], abc, m, EPS, NULL,
                                                      &glo, &ghi), FSA_OK);
            fails += !(fabs(glo - lo) <= tol && fabs(ghi - hi) <= tol);
            guessed++;
        }
    }
    print_message("rows x range vs polygons: 3000 problems, %d non-empty, %d guesses, %d failed\n",
                  nonempty, guessed, fails);
    assert_true(nonempty > 1000);
    assert_int_equal(fails, 0);
}

/* ---- Controllable sets straight from rows (fsa_reach_profile_rows) ------ */

/* A window of rows abc (point k's from first[k]) at arc lengths s in box
 * b = (u_min, u_max, x_min, x_max), tolerance EPS. */
static fsa_reach_rows rows_window(const double *abc, const int *first, const double *s,
                                  const double b[4])
{
    fsa_reach_rows r;
    r.abc = abc;
    r.first = first;
    r.s = s;
    r.u_min = b[0];
    r.u_max = b[1];
    r.x_min = b[2];
    r.x_max = b[3];
    r.eps = EPS;
    return r;
}

/* Braking D, accelerating A, top speed V on a uniform grid, rest at the
 * end: K_k = [0, min(V^2, 2 D (s_end - s_k))], exactly as the bang-bang
 * closed form; an impassable point (0 u + 0 x + 1 <= 0) restarts the pass
 * before it with rest there. */
static void test_reach_rows_braking(void **state)
{
    enum { N = 41 };
    const double D = 3.0, A = 2.0, V = 5.0, ds = 0.25;
    const double box[4] = {-100.0, 100.0, 0.0, 1e4};
    double abc[3 * 3 * N], s[N];
    int first[N + 1], k, kept = -1;
    fsa_interval K[N];
    fsa_reach_rows r;
    (void)state;
    for (k = 0; k < N; ++k) {
        double *row = &abc[9 * k];
        row[0] = -1.0; row[1] = 0.0; row[2] = -D;     /* -u - D <= 0 */
        row[3] = 1.0;  row[4] = 0.0; row[5] = -A;     /* u - A <= 0 */
        row[6] = 0.0;  row[7] = 1.0; row[8] = -V * V; /* x - V^2 <= 0 */
        first[k] = 3 * k;
        s[k] = ds * k;
    }
    first[N] = 3 * N;
    r = rows_window(abc, first, s, box);
    assert_int_equal(fsa_reach_profile_rows(&r, N, 0.0, K, &kept), FSA_OK);
    assert_int_equal(kept, N);
    for (k = 0; k < N; ++k) {
        double want = 2.0 * D * (s[N - 1] - s[k]);
        want = want < V * V ? want : V * V;
        assert_true(K[k].lo == 0.0);
        assert_true(fabs(K[k].hi - want) <= 1e-7 * (1.0 + want));
    }
    /* point 30 impassable: the window the vehicle sees ends before it */
    abc[9 * 30 + 6] = 0.0;
    abc[9 * 30 + 7] = 0.0;
    abc[9 * 30 + 8] = 1.0;
    assert_int_equal(fsa_reach_profile_rows(&r, N, 0.0, K, &kept), FSA_OK);
    assert_int_equal(kept, 30);
    assert_true(K[30].lo > K[30].hi);
    for (k = 0; k < 30; ++k) {
        double want = 2.0 * D * (s[29] - s[k]);
        want = want < V * V ? want : V * V;
        assert_true(fabs(K[k].hi - want) <= 1e-7 * (1.0 + want));
    }
}

static void test_reach_rows_errors(void **state)
{
    const double box[4] = {-1.0, 1.0, 0.0, 10.0};
    double abc[3 * FSA_POLY_ROWS_MAX] = {0}, s[2] = {0.0, 1.0};
    int first[3] = {0, 1, 2}, kept = 5;
    fsa_interval K[2];
    fsa_reach_rows r;
    (void)state;
    abc[0] = 1.0;
    abc[3] = 1.0;
    r = rows_window(abc, first, s, box);
    assert_int_equal(fsa_reach_profile_rows(NULL, 2, 0.0, K, &kept), FSA_E_ARG);
    assert_int_equal(fsa_reach_profile_rows(&r, 0, 0.0, K, &kept), FSA_E_ARG);
    assert_int_equal(fsa_reach_profile_rows(&r, 2, -1.0, K, &kept), FSA_E_ARG);
    assert_int_equal(fsa_reach_profile_rows(&r, 2, 0.0, NULL, &kept), FSA_E_ARG);
    first[2] = 1 + FSA_POLY_ROWS_MAX - 1; /* point 1: more than FSA_POLY_ROWS_MAX - 2 rows */
    assert_int_equal(fsa_reach_profile_rows(&r, 2, 0.0, K, &kept), FSA_E_ARG);
    first[2] = 2;
    s[1] = 0.0; /* not increasing */
    assert_int_equal(fsa_reach_profile_rows(&r, 2, 0.0, K, &kept), FSA_E_ARG);
    s[1] = 1.0;
    abc[4] = INFINITY; /* a non-finite row */
    assert_int_equal(fsa_reach_profile_rows(&r, 2, 0.0, K, &kept), FSA_E_ARG);
    abc[4] = 0.0;
    assert_int_equal(fsa_reach_profile_rows(&r, 2, 0.0, K, &kept), FSA_OK);
    assert_int_equal(kept, 2);
}

/* Rows of a point a vehicle can stand at and drive through: 0 .. 24 rows
 * in random directions at any scale, each keeping the segment u = 0, 0 <=
 * x <= X (X random, up to b's x bound) inside, at a random distance; one
 * point in fifty also gets 0 u + 0 x + 1 <= 0 (impassable). */
static int window_rows(const double b[4], double *abc)
{
    int m = (int)(rows_uniform() * 25.0), i;
    double X = b[3] * rows_uniform(), spread = 0.3 * hypot(b[1] - b[0], b[3] - b[2]);
    for (i = 0; i < m; ++i) {
        double t = 2.0 * M_PI * rows_uniform(), a = cos(t), bb = sin(t);
        double scale = pow(10.0, 12.0 * rows_uniform() - 6.0);
        double c = -(bb > 0.0 ? bb * X : 0.0) - spread * pow(rows_uniform(), 3.0);
        abc[3 * i] = a * scale;
        abc[3 * i + 1] = bb * scale;
        abc[3 * i + 2] = c * scale;
    }
    if (rows_uniform() < 0.02) {
        abc[3 * m] = 0.0;
        abc[3 * m + 1] = 0.0;
        abc[3 * m + 2] = 1.0;
        m++;
    }
    return m;
}

/* Held to the polygons' pass: random windows of 60 points (random_rows'
 * problems, and window_rows', mostly passable), give the same restarts and
 * the same sets (fsa_reach_profile_arrays over fsa_polygon_from_rows'
 * polygons). */
static void test_reach_rows_same_sets(void **state)
{
    static fsa_polygon a[60];
    static double abc[60 * 3 * 40];
    double s[60];
    int first[61], w, k, kept_a, kept_r, restarts = 0, sets = 0, open = 0;
    (void)state;
    for (w = 0; w < 60; ++w) {
        fsa_interval Ka[60], Kr[60];
        const double b[4] = {-20.0, 20.0, 0.0, 400.0};
        fsa_reach_rows r;
        first[0] = 0;
        for (k = 0; k < 60; ++k) {
            int m = w % 2 == 0 ? random_rows(b, &abc[3 * first[k]])
                               : window_rows(b, &abc[3 * first[k]]);
            assert_int_equal(fsa_polygon_from_rows(&a[k], b[0], b[1], b[2], b[3],
                                                   &abc[3 * first[k]], NULL, m, EPS), FSA_OK);
            first[k + 1] = first[k] + m;
            s[k] = 0.25 * k + (w % 3 == 2 ? 0.1 * rows_uniform() : 0.0);
            sets += a[k].n > 0;
        }
        r = rows_window(abc, first, s, b);
        assert_int_equal(fsa_reach_profile_arrays(a, s, 60, 0.0, Ka, &kept_a), FSA_OK);
        assert_int_equal(fsa_reach_profile_rows(&r, 60, 0.0, Kr, &kept_r), FSA_OK);
        assert_int_equal(kept_a, kept_r);
        restarts += kept_a < 60;
        for (k = 0; k < 60; ++k) {
            int ea = Ka[k].lo > Ka[k].hi, er = Kr[k].lo > Kr[k].hi;
            assert_int_equal(ea, er);
            if (!ea) {
                open += Ka[k].hi > 1e-3;
                assert_true(fabs(Ka[k].lo - Kr[k].lo) <= 1e-6 * (1.0 + fabs(Ka[k].lo)));
                assert_true(fabs(Ka[k].hi - Kr[k].hi) <= 1e-6 * (1.0 + fabs(Ka[k].hi)));
            }
        }
    }
    print_message("rows pass vs polygons' pass: 60 windows of 60 points (%d non-empty polygons), "
                  "%d with restarts, %d sets above sd^2 = 1e-3\n", sets, restarts, open);
    assert_true(restarts > 30 && restarts < 58); /* the draw exercises the restarts */
    assert_true(open > 1000);                  /* and sets that are not rest alone */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rows_box_only),
        cmocka_unit_test(test_rows_triangle),
        cmocka_unit_test(test_rows_x_bounds_and_steep),
        cmocka_unit_test(test_rows_degenerate),
        cmocka_unit_test(test_rows_errors),
        cmocka_unit_test(test_rows_circle_and_capacity),
        cmocka_unit_test(test_rows_match_clips),
        cmocka_unit_test(test_rows_same_sets),
        cmocka_unit_test(test_rows_thin_box_u_rows),
        cmocka_unit_test(test_rows_huge_scale),
        cmocka_unit_test(test_rows_subulp_steep),
        cmocka_unit_test(test_rows_capacity_exact),
        cmocka_unit_test(test_rows_end_at_kink),
        cmocka_unit_test(test_rows_bound_limit),
        cmocka_unit_test(test_rows_steep_rows),
        cmocka_unit_test(test_rows_parallel_end),
        cmocka_unit_test(test_rows_x_range_closed_forms),
        cmocka_unit_test(test_rows_x_range_errors),
        cmocka_unit_test(test_rows_x_range_matches_polygon),
        cmocka_unit_test(test_reach_rows_braking),
        cmocka_unit_test(test_reach_rows_errors),
        cmocka_unit_test(test_reach_rows_same_sets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
