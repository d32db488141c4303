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

/* Horizontal arc length of span k from 0 to du: 5-point Gauss-Legendre. */
static double span_length(const fsa_spline_knot *k, double du)
{
    static const double xg[5] = {0.0, -0.5384693101056831, 0.5384693101056831,
                                 -0.9061798459386640, 0.9061798459386640};
    static const double wg[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                 0.2369268850561891, 0.2369268850561891};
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

fsa_status fsa_spline_fit(fsa_spline *sp, fsa_spline_knot *knots, int capacity,
                          const double *xy, int n)
{
    int i;
    double s0 = 0.0;
    if (sp == NULL || knots == NULL || xy == NULL || n < 2) {
        return FSA_E_ARG;
    }
    if (n > capacity) {
        return FSA_E_CAPACITY;
    }
    for (i = 0; i < n; ++i) {
        if (!isfinite(xy[2 * i]) || !isfinite(xy[2 * i + 1])) {
            return FSA_E_ARG;
        }
        knots[i].x[0] = xy[2 * i];
        knots[i].y[0] = xy[2 * i + 1];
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
    sp->length_m = s0;
    return FSA_OK;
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

/* Local parameter du in span k with arc length `target` from its start:
 * Newton on the Gauss-Legendre length, kept inside [0, h] by bisection. */
static double invert_length(const fsa_spline_knot *k, double h, double target)
{
    double lo = 0.0, hi = h, du = k->len_m > 0.0 ? h * target / k->len_m : 0.0;
    int it;
    for (it = 0; it < 30; ++it) {
        double f = span_length(k, du) - target, sp = span_speed(k, du), next;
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
    return span_length(&sp->knots[k], du);
}

/* The span and local parameter of arc length s (clamped to the spline). */
static const fsa_spline_knot *locate_s(const fsa_spline *sp, double s_h_m, double *du)
{
    const fsa_spline_knot *k;
    int i;
    s_h_m = s_h_m < 0.0 ? 0.0 : (s_h_m > sp->length_m ? sp->length_m : s_h_m);
    i = find_span(sp, s_h_m);
    k = &sp->knots[i];
    *du = invert_length(k, sp->knots[i + 1].u - k->u, s_h_m - k->s0_m);
    return k;
}

fsa_status fsa_spline_eval_xy(const fsa_spline *sp, double s_h_m, double *x, double *y)
{
    const fsa_spline_knot *k;
    double du;
    if (sp == NULL || sp->n < 2 || !isfinite(s_h_m) || x == NULL || y == NULL) {
        return FSA_E_ARG;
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
    k = locate_s(sp, s_h_m, &du);
    *x = k->x[0] + du * (k->x[1] + du * (k->x[2] + du * k->x[3]));
    *y = k->y[0] + du * (k->y[1] + du * (k->y[2] + du * k->y[3]));
    dx = k->x[1] + du * (2.0 * k->x[2] + 3.0 * du * k->x[3]);
    dy = k->y[1] + du * (2.0 * k->y[2] + 3.0 * du * k->y[3]);
    *psi = atan2(dy, dx);
    return FSA_OK;
}
