/* Natural C2 cubic spline through the ground track's vertices, arc length
 * and evaluation (see fsa/spline.h; docs/model.md §Path). */
#include "fsa/spline.h"

#include <math.h>
#include <stddef.h>

/* ---- Natural cubic spline through the vertices ------------------------ */

/* Solve the natural-spline tridiagonal system for the second derivatives
 * of x(u) and y(u) (Thomas algorithm). Scratch: len_m holds c', x[1]/y[1]
 * hold d'; the result goes to x[2]/y[2]. */
static void second_derivatives(fsa_spline_knot *k, int n)
{
    int i;
    k[0].len_m = 0.0;
    k[0].x[1] = k[0].y[1] = 0.0;
    for (i = 1; i < n - 1; ++i) {
        double h0 = k[i].u - k[i - 1].u, h1 = k[i + 1].u - k[i].u;
        double den = 2.0 * (h0 + h1) - h0 * k[i - 1].len_m;
        double rx = 6.0 * ((k[i + 1].x[0] - k[i].x[0]) / h1 - (k[i].x[0] - k[i - 1].x[0]) / h0);
        double ry = 6.0 * ((k[i + 1].y[0] - k[i].y[0]) / h1 - (k[i].y[0] - k[i - 1].y[0]) / h0);
        k[i].len_m = h1 / den;
        k[i].x[1] = (rx - h0 * k[i - 1].x[1]) / den;
        k[i].y[1] = (ry - h0 * k[i - 1].y[1]) / den;
    }
    k[n - 1].x[2] = k[n - 1].y[2] = 0.0;
    for (i = n - 2; i >= 1; --i) {
        k[i].x[2] = k[i].x[1] - k[i].len_m * k[i + 1].x[2];
        k[i].y[2] = k[i].y[1] - k[i].len_m * k[i + 1].y[2];
    }
    k[0].x[2] = k[0].y[2] = 0.0;
}

/* Speed |d(x,y)/du| of span k at local parameter du. */
static double span_speed(const fsa_spline_knot *k, double du)
{
    double dx = k->x[1] + du * (2.0 * k->x[2] + 3.0 * du * k->x[3]);
    double dy = k->y[1] + du * (2.0 * k->y[2] + 3.0 * du * k->y[3]);
    return sqrt(dx * dx + dy * dy);
}

/* 5-point Gauss-Legendre nodes and weights on [-1, 1]. */
static const double xg[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                             0.9061798459386640};
static const double wg[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                             0.2369268850561891, 0.2369268850561891};

/* Horizontal arc length of span k from 0 to du: 5-point Gauss-Legendre. */
static double span_length(const fsa_spline_knot *k, double du)
{
    double s = 0.0;
    int i;
    for (i = 0; i < 5; ++i) {
        s += wg[i] * span_speed(k, 0.5 * du * (xg[i] + 1.0));
    }
    return 0.5 * du * s;
}

/* Whether span k's coefficients and length are finite: vertices a
 * denormal apart (1 / h overflows) or near the double range (the chord
 * overflows) give infinite ones, and a NaN arc length after them. */
static int span_finite(const fsa_spline_knot *k)
{
    int c;
    for (c = 1; c < 4; ++c) {
        if (!isfinite(k->x[c]) || !isfinite(k->y[c])) {
            return 0;
        }
    }
    return isfinite(k->len_m);
}

/* The vertices into the knots' x[0], y[0]: FSA_E_CAPACITY for more than
 * capacity, FSA_E_ARG for a non-finite one (both fits' first checks). */
static fsa_status load_vertices(fsa_spline_knot *knots, int capacity, const double *xy, int n)
{
    int i;
    if (n > capacity) {
        return FSA_E_CAPACITY;
    }
    for (i = 0; i < n; ++i) {
        if (!isfinite(xy[2 * i]) || !isfinite(xy[2 * i + 1])) {
            return FSA_E_ARG;
        }
        knots[i].x[0] = xy[2 * i];
        knots[i].y[0] = xy[2 * i + 1];
    }
    return FSA_OK;
}

fsa_status fsa_spline_fit(fsa_spline *sp, fsa_spline_knot *knots, int capacity,
                          const double *xy, int n)
{
    int i;
    double s0 = 0.0;
    fsa_status st;
    if (sp == NULL || knots == NULL || xy == NULL || n < 2) {
        return FSA_E_ARG;
    }
    st = load_vertices(knots, capacity, xy, n);
    if (st != FSA_OK) {
        return st;
    }
    for (i = 0; i < n; ++i) {
        knots[i].u = i == 0 ? 0.0
                            : knots[i - 1].u + hypot(xy[2 * i] - xy[2 * i - 2],
                                                     xy[2 * i + 1] - xy[2 * i - 1]);
        if (i > 0 && !(knots[i].u > knots[i - 1].u)) {
            return FSA_E_ARG; /* duplicate consecutive vertex */
        }
    }
    second_derivatives(knots, n);
    /* Span coefficients from the second derivatives M: c = M_i / 2,
     * d = (M_i+1 - M_i) / 6h, b = slope - h (2 M_i + M_i+1) / 6. */
    for (i = 0; i < n - 1; ++i) {
        double h = knots[i + 1].u - knots[i].u;
        double mx0 = knots[i].x[2], mx1 = knots[i + 1].x[2];
        double my0 = knots[i].y[2], my1 = knots[i + 1].y[2];
        knots[i].x[1] = (knots[i + 1].x[0] - knots[i].x[0]) / h - h * (2.0 * mx0 + mx1) / 6.0;
        knots[i].y[1] = (knots[i + 1].y[0] - knots[i].y[0]) / h - h * (2.0 * my0 + my1) / 6.0;
        knots[i].x[2] = 0.5 * mx0;
        knots[i].y[2] = 0.5 * my0;
        knots[i].x[3] = (mx1 - mx0) / (6.0 * h);
        knots[i].y[3] = (my1 - my0) / (6.0 * h);
        knots[i].s0_m = s0;
        knots[i].len_m = span_length(&knots[i], h);
        if (!span_finite(&knots[i])) {
            return FSA_E_ARG;
        }
        s0 += knots[i].len_m;
    }
    knots[n - 1].s0_m = s0;
    knots[n - 1].len_m = 0.0;
    sp->knots = knots;
    sp->capacity = capacity;
    sp->n = n;
    sp->kind = FSA_SPLINE_NATURAL;
    sp->length_m = s0;
    return FSA_OK;
}

/* ---- The local kind: quintic Hermite spans ---------------------------- */

/* One coordinate of span k's quintic in du over [0, h] from its ends'
 * position p, tangent t and half second derivative c (the knots' x[0..2]):
 * the first three coefficients are the start's, the last three solve
 * position, slope and second derivative at du = h (with D, E h, F h^2 the
 * end's misfit of the start's quadratic: b3 = 10D - 4E + F/2, b4 = -15D +
 * 7E - F, b5 = 6D - 3E + F/2, a_i = b_i / h^i). */
static void quintic_coord(double p0, double t0, double c0, double p1, double t1, double c1,
                          double h, double a[6])
{
    double d = p1 - (p0 + h * (t0 + h * c0));
    double e = (t1 - (t0 + 2.0 * c0 * h)) * h;
    double f = 2.0 * (c1 - c0) * h * h;
    double h3 = h * h * h;
    a[0] = p0;
    a[1] = t0;
    a[2] = c0;
    a[3] = (10.0 * d - 4.0 * e + 0.5 * f) / h3;
    a[4] = (-15.0 * d + 7.0 * e - f) / (h3 * h);
    a[5] = (6.0 * d - 3.0 * e + 0.5 * f) / (h3 * h * h);
}

/* Span k of a local spline (k < n - 1): its quintics and chord. */
typedef struct quintic {
    double x[6], y[6], h;
} quintic;

static void quintic_of(const fsa_spline_knot *k0, quintic *q)
{
    const fsa_spline_knot *k1 = k0 + 1;
    q->h = k0->u;
    quintic_coord(k0->x[0], k0->x[1], k0->x[2], k1->x[0], k1->x[1], k1->x[2], q->h, q->x);
    quintic_coord(k0->y[0], k0->y[1], k0->y[2], k1->y[0], k1->y[1], k1->y[2], q->h, q->y);
}

static double quintic_at(const double *a, double du)
{
    return a[0] + du * (a[1] + du * (a[2] + du * (a[3] + du * (a[4] + du * a[5]))));
}

static double quintic_slope(const double *a, double du)
{
    return a[1] + du * (2.0 * a[2] + du * (3.0 * a[3] + du * (4.0 * a[4] + du * 5.0 * a[5])));
}

static double poly_speed(const double *x, const double *y, double du)
{
    double dx = quintic_slope(x, du), dy = quintic_slope(y, du);
    return sqrt(dx * dx + dy * dy);
}

static double quintic_speed(const quintic *q, double du)
{
    return poly_speed(q->x, q->y, du);
}

double fsa_spline_poly_length(const double cx[6], const double cy[6], double du)
{
    double s = 0.0;
    int i;
    if (cx == NULL || cy == NULL) {
        return 0.0;
    }
    for (i = 0; i < 5; ++i) {
        s += wg[i] * poly_speed(cx, cy, 0.5 * du * (xg[i] + 1.0));
    }
    return 0.5 * du * s;
}

/* 5-point Gauss-Legendre length from 0 to du, as span_length. */
static double quintic_length(const quintic *q, double du)
{
    return fsa_spline_poly_length(q->x, q->y, du);
}

/* A vertex's knot terms from its tangent (dx, dy) of length norm and its
 * curvature kap (1/m): the unit tangent T, the second derivative kap J T / 2
 * and no third term. 0, knot untouched, if norm is not positive and finite
 * or kap is not finite. */
static int put_vertex(fsa_spline_knot *kn, double dx, double dy, double norm, double kap)
{
    if (!(norm > 0.0) || !isfinite(norm) || !isfinite(kap)) {
        return 0;
    }
    kn->x[1] = dx / norm;
    kn->y[1] = dy / norm;
    kn->x[2] = -0.5 * kap * kn->y[1];
    kn->y[2] = 0.5 * kap * kn->x[1];
    kn->x[3] = kn->y[3] = 0.0;
    return 1;
}

/* The circle through vertices i0, i0 + 1, i0 + 2: its unit tangent at
 * vertex v (one of them) in the direction of travel and its signed
 * curvature kappa (left turns positive) into the knot: x[1], y[1] = T,
 * x[2], y[2] = half the second derivative kappa J T. With p0, p1 the other
 * two vertices from v (in order), the centre O (from v) solves 2 O.p_i =
 * |p_i|^2, so T_raw = |p1|^2 p0 - |p0|^2 p1 = 2 (p0 x p1) T_ccw (T_ccw =
 * -J O, the tangent of counter-clockwise travel): no division by the
 * cross product, so collinear vertices give the line. Its sign: where the
 * arc from the first to the third vertex is under 180 deg (the angle at
 * the middle one obtuse) every tangent on it points along that chord;
 * otherwise (a hairpin, the cross products well away from 0) T = sign(p0
 * x p1) sign(kappa) T_raw. kappa = 2 (P1 - P0) x (P2 - P1) / (|P1 - P0|
 * |P2 - P1| |P2 - P0|) (Menger). 0 when there is no such circle (a
 * reversal on one line, or vertices too close for the doubles). */
static int circle_at(const double *xy, int i0, int v, fsa_spline_knot *kn)
{
    const double *q = &xy[2 * i0];
    double e1x = q[2] - q[0], e1y = q[3] - q[1], e2x = q[4] - q[2], e2y = q[5] - q[3];
    double cx = q[4] - q[0], cy = q[5] - q[1];
    double p0x, p0y, p1x, p1y, a, b, t0, t1, nt, cr, kap, sgn;
    int i0v = 2 * (v == i0 ? i0 + 1 : i0), i1v = 2 * (v == i0 + 2 ? i0 + 1 : i0 + 2);
    p0x = xy[i0v] - xy[2 * v];
    p0y = xy[i0v + 1] - xy[2 * v + 1];
    p1x = xy[i1v] - xy[2 * v];
    p1y = xy[i1v + 1] - xy[2 * v + 1];
    a = p0x * p0x + p0y * p0y;
    b = p1x * p1x + p1y * p1y;
    t0 = b * p0x - a * p1x;
    t1 = b * p0y - a * p1y;
    cr = e1x * e2y - e1y * e2x;
    kap = 2.0 * cr / (hypot(e1x, e1y) * hypot(e2x, e2y) * hypot(cx, cy));
    if (e1x * e2x + e1y * e2y > 0.0) {
        sgn = t0 * cx + t1 * cy; /* the gentle case: along the chord */
    } else {
        double pc = p0x * p1y - p0y * p1x;
        if (!(fabs(cr) > 1e-12 * (e1x * e1x + e1y * e1y + e2x * e2x + e2y * e2y))) {
            return 0; /* a reversal on (nearly) one line: no circle */
        }
        sgn = (pc > 0.0) == (cr > 0.0) ? 1.0 : -1.0;
    }
    if (sgn < 0.0) {
        t0 = -t0;
        t1 = -t1;
    }
    nt = hypot(t0, t1);
    return sgn != 0.0 && put_vertex(kn, t0, t1, nt, kap);
}

/* Vertex v's tangent and curvature (knot x[1..3], y[1..3]) from its
 * neighbours only: central inside, one-sided at the ends, the chord for a
 * two-vertex spline. 0 when undefined. */
/* Vertex v's tangent and curvature from the quartic through vertices i0
 * .. i0 + 4 in their chord parameter (u = 0 at v): the derivatives of the
 * Lagrange basis at 0 (l_j' = sum_a prod_{m != j, a} (0 - u_m) / D_j, l_j''
 * likewise over pairs), P' and P'' their sums, T = P' / |P'|, kappa = P' x
 * P'' / |P'|^3. Fourth order: the tangents and curvatures of two
 * neighbouring vertices then agree with the curve between them (the
 * circle through three vertices does only to second order, which made
 * each quintic span wiggle where the curvature changes). 0 when undefined. */
/* The arc length between stencil vertices i0 + j and i0 + j + 1 (j 0 ..
 * 3) on the circle through them and their neighbour inside the stencil
 * (the one before, or after for the first): c asin(c kappa / 2) /
 * (c kappa / 2), the chord c where the circle is (nearly) a line. Exact on
 * a circle, so the quartic below is in its arc length there. */
static double arc_estimate(const double *xy, int i0, int j)
{
    const double *p = &xy[2 * (i0 + (j == 0 ? 0 : j - 1))];
    double ax = p[2] - p[0], ay = p[3] - p[1], bx = p[4] - p[2], by = p[5] - p[3];
    double cx = p[4] - p[0], cy = p[5] - p[1];
    double kap = 2.0 * (ax * by - ay * bx) / (hypot(ax, ay) * hypot(bx, by) * hypot(cx, cy));
    const double *q = &xy[2 * (i0 + j)];
    double c = hypot(q[2] - q[0], q[3] - q[1]), z = 0.5 * c * fabs(kap);
    if (!(z > 1e-8) || !(z < 1.0)) {
        return c;
    }
    return c * asin(z) / z;
}

static int quartic_at(const double *xy, int i0, int v, fsa_spline_knot *kn)
{
    double u[5], d1x = 0.0, d1y = 0.0, d2x = 0.0, d2y = 0.0, sp, kap, o;
    int j, a, b, m;
    if (v < i0 || v > i0 + 4) {
        return 0;
    }
    u[0] = 0.0;
    for (j = 1; j < 5; ++j) {
        u[j] = u[j - 1] + arc_estimate(xy, i0, j - 1);
    }
    o = u[v - i0];
    for (j = 0; j < 5; ++j) {
        u[j] -= o; /* from the vertex: u = 0 there */
    }
    for (j = 0; j < 5; ++j) {
        double den = 1.0, l1 = 0.0, l2 = 0.0;
        for (m = 0; m < 5; ++m) {
            den *= m == j ? 1.0 : u[j] - u[m];
        }
        for (a = 0; a < 5; ++a) {
            double p1 = 1.0;
            if (a == j) {
                continue;
            }
            for (m = 0; m < 5; ++m) {
                p1 *= (m == j || m == a) ? 1.0 : -u[m];
            }
            l1 += p1;
            for (b = 0; b < 5; ++b) {
                double p2 = 1.0;
                if (b == j || b == a) {
                    continue;
                }
                for (m = 0; m < 5; ++m) {
                    p2 *= (m == j || m == a || m == b) ? 1.0 : -u[m];
                }
                l2 += p2;
            }
        }
        d1x += l1 / den * xy[2 * (i0 + j)];
        d1y += l1 / den * xy[2 * (i0 + j) + 1];
        d2x += l2 / den * xy[2 * (i0 + j)];
        d2y += l2 / den * xy[2 * (i0 + j) + 1];
    }
    sp = hypot(d1x, d1y);
    kap = (d1x * d2y - d1y * d2x) / (sp * sp * sp);
    return put_vertex(kn, d1x, d1y, sp, kap);
}

int fsa_spline_local_stencil(int v, int n, int *hi)
{
    int lo;
    if (n >= 5) {
        lo = v < 2 ? 0 : (v > n - 3 ? n - 5 : v - 2);
        *hi = lo + 4;
    } else if (n >= 3) {
        lo = v == 0 ? 0 : (v == n - 1 ? n - 3 : v - 1);
        *hi = lo + 2;
    } else {
        lo = 0;
        *hi = n - 1;
    }
    return lo;
}

/* Vertex v's tangent and curvature (knot x[1..3], y[1..3]) from its
 * stencil only (fsa_spline_local_stencil): the quartic through five
 * vertices, the circle through three (n = 3, 4), the chord for two. 0 when
 * undefined. */
static int vertex_shape(const double *xy, int n, int v, fsa_spline_knot *kn)
{
    int hi, lo = fsa_spline_local_stencil(v, n, &hi);
    if (n >= 5) {
        /* The circle through the vertex and its neighbours first: it refuses
         * a reversal, and its tangent must agree with the quartic's (a
         * quartic through a hairpin may point backwards). */
        double tx, ty;
        if (!circle_at(xy, v == 0 ? 0 : (v == n - 1 ? n - 3 : v - 1), v, kn)) {
            return 0;
        }
        tx = kn->x[1];
        ty = kn->y[1];
        return quartic_at(xy, lo, v, kn) && tx * kn->x[1] + ty * kn->y[1] > 0.0;
    }
    if (n == 2) {
        double dx = xy[2] - xy[0], dy = xy[3] - xy[1], h = hypot(dx, dy);
        kn->x[1] = dx / h;
        kn->y[1] = dy / h;
        kn->x[2] = kn->y[2] = kn->x[3] = kn->y[3] = 0.0;
        return h > 0.0 && isfinite(kn->x[1]) && isfinite(kn->y[1]);
    }
    return circle_at(xy, lo, v, kn);
}

/* The local fit's arc length coordinates (see fsa_spline_fit_local). */
static int local_coordinates(fsa_spline_knot *kn, int n, int lo, int hi, const double *keep_s)
{
    int i;
    if (keep_s == NULL) {
        lo = hi = 0;
        kn[0].s0_m = 0.0;
    } else {
        for (i = lo; i <= hi; ++i) {
            kn[i].s0_m = keep_s[i - lo];
            if (!isfinite(kn[i].s0_m) || (i > lo && !(kn[i].s0_m > kn[i - 1].s0_m))) {
                return 0;
            }
        }
    }
    for (i = hi + 1; i < n; ++i) {
        kn[i].s0_m = kn[i - 1].s0_m + kn[i - 1].len_m;
    }
    for (i = lo - 1; i >= 0; --i) {
        kn[i].s0_m = kn[i + 1].s0_m - kn[i].len_m;
    }
    for (i = 0; i < n; ++i) {
        if (!isfinite(kn[i].s0_m) || (i > 0 && !(kn[i].s0_m > kn[i - 1].s0_m))) {
            return 0;
        }
    }
    return 1;
}

fsa_status fsa_spline_fit_local(fsa_spline *sp, fsa_spline_knot *knots, int capacity,
                                const double *xy, int n, int keep_lo, int keep_hi,
                                const double *keep_s)
{
    int i;
    fsa_status st;
    if (sp == NULL || knots == NULL || xy == NULL || n < 2 ||
        (keep_s != NULL && (keep_lo < 0 || keep_hi < keep_lo || keep_hi >= n))) {
        return FSA_E_ARG;
    }
    st = load_vertices(knots, capacity, xy, n);
    if (st != FSA_OK) {
        return st;
    }
    for (i = 1; i < n; ++i) {
        knots[i - 1].u = hypot(xy[2 * i] - xy[2 * i - 2], xy[2 * i + 1] - xy[2 * i - 1]);
        if (!(knots[i - 1].u > 0.0) || !isfinite(knots[i - 1].u)) {
            return FSA_E_ARG; /* duplicate consecutive vertex, or overflow */
        }
    }
    knots[n - 1].u = 0.0;
    for (i = 0; i < n; ++i) {
        if (!vertex_shape(xy, n, i, &knots[i])) {
            return FSA_E_ARG;
        }
    }
    knots[n - 1].len_m = 0.0;
    for (i = 0; i + 1 < n; ++i) {
        quintic q;
        int c;
        quintic_of(&knots[i], &q);
        knots[i].len_m = quintic_length(&q, q.h);
        for (c = 3; c < 6; ++c) {
            if (!isfinite(q.x[c]) || !isfinite(q.y[c])) {
                return FSA_E_ARG;
            }
        }
        if (!(knots[i].len_m > 0.0) || !isfinite(knots[i].len_m)) {
            return FSA_E_ARG;
        }
    }
    if (!local_coordinates(knots, n, keep_lo, keep_hi, keep_s)) {
        return FSA_E_ARG;
    }
    sp->knots = knots;
    sp->capacity = capacity;
    sp->n = n;
    sp->kind = FSA_SPLINE_LOCAL;
    sp->length_m = knots[n - 1].s0_m;
    return FSA_OK;
}

int fsa_spline_span_poly(const fsa_spline *sp, int k, double cx[6], double cy[6], double *h_m)
{
    int i;
    if (sp == NULL || cx == NULL || cy == NULL || h_m == NULL || k < 0 || k >= sp->n - 1) {
        return 0;
    }
    if (sp->kind == FSA_SPLINE_LOCAL) {
        quintic q;
        quintic_of(&sp->knots[k], &q);
        for (i = 0; i < 6; ++i) {
            cx[i] = q.x[i];
            cy[i] = q.y[i];
        }
        *h_m = q.h;
        return 5;
    }
    for (i = 0; i < 6; ++i) {
        cx[i] = i < 4 ? sp->knots[k].x[i] : 0.0;
        cy[i] = i < 4 ? sp->knots[k].y[i] : 0.0;
    }
    *h_m = sp->knots[k + 1].u - sp->knots[k].u;
    return 3;
}

/* Span containing horizontal arc length s (binary search on s0_m). */
static int find_span(const fsa_spline *sp, double s)
{
    int lo = 0, hi = sp->n - 2;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (sp->knots[mid].s0_m <= s) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    return lo;
}

/* A span of either kind for the inversion: the natural kind's knot (q
 * NULL) or a local span's quintic. */
typedef struct span_ref {
    const fsa_spline_knot *k;
    const quintic *q;
} span_ref;

static double ref_length(const span_ref *r, double du)
{
    return r->q != NULL ? quintic_length(r->q, du) : span_length(r->k, du);
}

static double ref_speed(const span_ref *r, double du)
{
    return r->q != NULL ? quintic_speed(r->q, du) : span_speed(r->k, du);
}

/* Local parameter du in a span (parameter range h, length len) with arc
 * length `target` from its start: Newton on the Gauss-Legendre length,
 * kept inside [0, h] by bisection. */
static double invert_length(const span_ref *r, double h, double len, double target)
{
    double lo = 0.0, hi = h, du = len > 0.0 ? h * target / len : 0.0;
    int it;
    for (it = 0; it < 30; ++it) {
        double f = ref_length(r, du) - target, sp = ref_speed(r, du), next;
        if (fabs(f) < 1e-12 * (1.0 + h)) {
            break;
        }
        if (f > 0.0) {
            hi = du;
        } else {
            lo = du;
        }
        next = sp > 0.0 ? du - f / sp : 0.5 * (lo + hi);
        du = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
    }
    return du;
}

double fsa_spline_span_length(const fsa_spline *sp, int k, double du)
{
    if (sp == NULL || k < 0 || k >= sp->n - 1) {
        return 0.0;
    }
    if (sp->kind == FSA_SPLINE_LOCAL) {
        quintic q;
        quintic_of(&sp->knots[k], &q);
        return quintic_length(&q, du);
    }
    return span_length(&sp->knots[k], du);
}

/* A local spline's point (and its tangent, dx/dy may be NULL) at s. */
static void local_eval(const fsa_spline *sp, double s, double *x, double *y, double *dx,
                       double *dy)
{
    quintic q;
    double du;
    int i;
    s = s < sp->knots[0].s0_m ? sp->knots[0].s0_m : (s > sp->length_m ? sp->length_m : s);
    i = find_span(sp, s);
    quintic_of(&sp->knots[i], &q);
    {
        span_ref r;
        r.k = &sp->knots[i];
        r.q = &q;
        du = invert_length(&r, q.h, sp->knots[i].len_m, s - sp->knots[i].s0_m);
    }
    *x = quintic_at(q.x, du);
    *y = quintic_at(q.y, du);
    if (dx != NULL && dy != NULL) {
        *dx = quintic_slope(q.x, du);
        *dy = quintic_slope(q.y, du);
    }
}

/* The span and local parameter of arc length s (clamped to the spline). */
static const fsa_spline_knot *locate_s(const fsa_spline *sp, double s_h_m, double *du)
{
    const fsa_spline_knot *k;
    int i;
    s_h_m = s_h_m < 0.0 ? 0.0 : (s_h_m > sp->length_m ? sp->length_m : s_h_m);
    i = find_span(sp, s_h_m);
    k = &sp->knots[i];
    {
        span_ref r;
        r.k = k;
        r.q = NULL;
        *du = invert_length(&r, sp->knots[i + 1].u - k->u, k->len_m, s_h_m - k->s0_m);
    }
    return k;
}

fsa_status fsa_spline_eval_xy(const fsa_spline *sp, double s_h_m, double *x, double *y)
{
    const fsa_spline_knot *k;
    double du;
    if (sp == NULL || sp->n < 2 || !isfinite(s_h_m) || x == NULL || y == NULL) {
        return FSA_E_ARG;
    }
    if (sp->kind == FSA_SPLINE_LOCAL) {
        local_eval(sp, s_h_m, x, y, NULL, NULL);
        return FSA_OK;
    }
    k = locate_s(sp, s_h_m, &du);
    *x = k->x[0] + du * (k->x[1] + du * (k->x[2] + du * k->x[3]));
    *y = k->y[0] + du * (k->y[1] + du * (k->y[2] + du * k->y[3]));
    return FSA_OK;
}

fsa_status fsa_spline_eval(const fsa_spline *sp, double s_h_m, double *x, double *y, double *psi)
{
    const fsa_spline_knot *k;
    double du, dx, dy;
    if (sp == NULL || sp->n < 2 || !isfinite(s_h_m) || x == NULL || y == NULL || psi == NULL) {
        return FSA_E_ARG;
    }
    if (sp->kind == FSA_SPLINE_LOCAL) {
        local_eval(sp, s_h_m, x, y, &dx, &dy);
        *psi = atan2(dy, dx);
        return FSA_OK;
    }
    k = locate_s(sp, s_h_m, &du);
    *x = k->x[0] + du * (k->x[1] + du * (k->x[2] + du * k->x[3]));
    *y = k->y[0] + du * (k->y[1] + du * (k->y[2] + du * k->y[3]));
    dx = k->x[1] + du * (2.0 * k->x[2] + 3.0 * du * k->x[3]);
    dy = k->y[1] + du * (2.0 * k->y[2] + 3.0 * du * k->y[3]);
    *psi = atan2(dy, dx);
    return FSA_OK;
}
