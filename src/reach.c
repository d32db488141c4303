/* Controllable sets, backward pass (see fsa/reach.h; docs/model.md
 * §Governor). */
#include "fsa/reach.h"

#include <math.h>
#include <stddef.h>

#define EPS 1e-9

/* Widen [*lo, *hi] to take x in. */
static void take(double x, double *lo, double *hi)
{
    *lo = x < *lo ? x : *lo;
    *hi = x > *hi ? x : *hi;
}

/* The x where the edge from (x_i, l_i) to (x_j, l_j) crosses the line l =
 * c, taken in when it crosses strictly (an end on the line is a vertex of
 * the cut polygon already taken in as one). l = x + 2 ds u along the edge
 * is linear, so the crossing's fraction is (c - l_i) / (l_j - l_i). */
static void take_crossing(double x_i, double l_i, double x_j, double l_j, double c, double *lo,
                          double *hi)
{
    if ((l_i < c && l_j > c) || (l_i > c && l_j < c)) {
        take(x_i + (c - l_i) / (l_j - l_i) * (x_j - x_i), lo, hi);
    }
}

/* x-extent of convex Omega cut by the band lo <= x + 2 ds u <= hi. The
 * extremes of x over the cut polygon lie at its vertices: Omega's vertices
 * inside the band and the crossings of Omega's edges with the band's two
 * (parallel) lines, so no clip is needed (one pass over the edges). A
 * vertex within EPS of a line, measured along the band's unit normal,
 * counts as inside: the on-line tolerance of a clip, tol = EPS * sqrt(1 +
 * slope^2) for slope = 2 ds (the caller's, computed once per slope). Each
 * vertex's l = x + slope u is computed once (the edge from it and the edge
 * into it read the same number). */
static int band_extent(const fsa_polygon *p, double slope, double tol, fsa_interval next,
                       fsa_interval *out)
{
    double lo = INFINITY, hi = -INFINITY, l_0 = 0.0, l_i;
    int i;
    if (p->n > 0) {
        l_0 = p->x[0] + slope * p->u[0];
    }
    l_i = l_0;
    for (i = 0; i < p->n; ++i) {
        int j = i + 1 < p->n ? i + 1 : 0;
        double l_j = j == 0 ? l_0 : p->x[j] + slope * p->u[j];
        if (l_i >= next.lo - tol && l_i <= next.hi + tol) {
            take(p->x[i], &lo, &hi);
        }
        take_crossing(p->x[i], l_i, p->x[j], l_j, next.lo, &lo, &hi);
        take_crossing(p->x[i], l_i, p->x[j], l_j, next.hi, &lo, &hi);
        l_i = l_j;
    }
    out->lo = lo < 0.0 ? 0.0 : lo;
    out->hi = hi;
    return out->lo <= out->hi;
}

/* One step of the pass (fsa/reach.h): band_extent with the slope and
 * tolerance the pass computes for this ds, so the same bits. */
int fsa_reach_step(const fsa_polygon *p, double ds, fsa_interval next, fsa_interval *out)
{
    double slope = 2.0 * ds;
    if (p == NULL || out == NULL) {
        return 0;
    }
    return band_extent(p, slope, EPS * sqrt(1.0 + slope * slope), next, out);
}

/* Where the pass reads the window: the caller's callbacks (in), or arrays
 * omega[k], s[k] read in place (in == NULL). */
typedef struct window_src {
    const fsa_reach_input *in;
    const fsa_polygon *omega;
    const double *s;
} window_src;

static double src_s(const window_src *w, int k)
{
    return w->in != NULL ? w->in->s(w->in->ctx, k) : w->s[k];
}

/* Omega_k: in place from the arrays, or copied by the callback into *buf. */
static const fsa_polygon *src_polygon(const window_src *w, int k, fsa_polygon *buf)
{
    if (w->in == NULL) {
        return &w->omega[k];
    }
    w->in->polygon(w->in->ctx, k, buf);
    return buf;
}

static fsa_status backward(const window_src *w, int n, double x_end, fsa_interval *K,
                           int *first_empty)
{
    fsa_polygon buf;
    int k, i;
    double s_next = 0.0, slope_tol = NAN, tol = 0.0;
    *first_empty = -1;
    for (k = n - 1; k >= 0; --k) {
        fsa_interval next;
        double s_k = src_s(w, k), slope;
        const fsa_polygon *p;
        if (k < n - 1 && !(s_next > s_k)) {
            return FSA_E_ARG;
        }
        p = src_polygon(w, k, &buf);
        if (k == n - 1) {
            /* The terminal set, cut by Omega's own x-extent: a band of
             * slope 0 through [0, x_end]. */
            next.lo = 0.0;
            next.hi = x_end;
            slope = 2.0 * 0.0;
        } else {
            next = K[k + 1];
            slope = 2.0 * (s_next - s_k);
        }
        if (!(slope == slope_tol)) { /* a uniform grid: once */
            slope_tol = slope;
            tol = EPS * sqrt(1.0 + slope * slope);
        }
        i = band_extent(p, slope, tol, next, &K[k]);
        s_next = s_k;
        if (!i) {
            K[k].lo = 1.0;
            K[k].hi = 0.0;
            *first_empty = k;
            return FSA_OK;
        }
    }
    return FSA_OK;
}

fsa_status fsa_reach_backward(const fsa_reach_input *in, int n, double x_end, fsa_interval *K,
                              int *first_empty)
{
    window_src w;
    if (in == NULL || in->polygon == NULL || in->s == NULL || K == NULL || first_empty == NULL ||
        n < 1 || !(x_end >= 0.0) || !isfinite(x_end)) {
        return FSA_E_ARG;
    }
    w.in = in;
    w.omega = NULL;
    w.s = NULL;
    return backward(&w, n, x_end, K, first_empty);
}

/* fsa_reach_profile over a window source (arguments checked by the caller). */
static fsa_status profile(const window_src *w, int n, double x_end, fsa_interval *K, int *n_kept)
{
    int end = n, first_empty = -1;
    double xe = x_end;
    if (n_kept != NULL) {
        *n_kept = n;
    }
    while (end > 0) {
        fsa_status st = backward(w, end, xe, K, &first_empty);
        if (st != FSA_OK) {
            return st;
        }
        if (first_empty < 0) {
            break;
        }
        end = first_empty; /* K[first_empty..] already final */
        xe = 0.0;
        if (n_kept != NULL) {
            *n_kept = end;
        }
    }
    return FSA_OK;
}

fsa_status fsa_reach_profile_arrays(const fsa_polygon *omega, const double *s, int n,
                                    double x_end, fsa_interval *K, int *n_kept)
{
    window_src w;
    if (n_kept != NULL) {
        *n_kept = n;
    }
    if (omega == NULL || s == NULL || K == NULL || n < 1 || !(x_end >= 0.0) || !isfinite(x_end)) {
        return FSA_E_ARG;
    }
    w.in = NULL;
    w.omega = omega;
    w.s = s;
    return profile(&w, n, x_end, K, n_kept);
}

fsa_status fsa_reach_profile(const fsa_reach_input *in, int n, double x_end, fsa_interval *K,
                             int *n_kept)
{
    window_src w;
    if (n_kept != NULL) {
        *n_kept = n;
    }
    if (in == NULL || in->polygon == NULL || in->s == NULL || K == NULL || n < 1 ||
        !(x_end >= 0.0) || !isfinite(x_end)) {
        return n > 0 ? FSA_E_ARG : FSA_OK;
    }
    w.in = in;
    w.omega = NULL;
    w.s = NULL;
    return profile(&w, n, x_end, K, n_kept);
}

int fsa_reach_accel_range(const fsa_polygon *omega, double x0, double ds, fsa_interval k_next,
                          double *u_lo, double *u_hi)
{
    double lo, hi;
    if (omega == NULL || u_lo == NULL || u_hi == NULL || !(ds > 0.0) ||
        !fsa_polygon_u_range_at(omega, x0, EPS * (1.0 + fabs(x0)), &lo, &hi)) {
        return 0;
    }
    /* x0 + 2 ds u in [k_next.lo, k_next.hi]. */
    if ((k_next.lo - x0) / (2.0 * ds) > lo) {
        lo = (k_next.lo - x0) / (2.0 * ds);
    }
    if ((k_next.hi - x0) / (2.0 * ds) < hi) {
        hi = (k_next.hi - x0) / (2.0 * ds);
    }
    if (lo > hi) {
        /* At the top of K_k the range is one point, where the edge slope
         * can amplify rounding of x; 1e-7 m/s^2 is physically nothing. */
        if (lo > hi + 1e-7 * (1.0 + fabs(hi))) {
            return 0;
        }
        lo = hi = 0.5 * (lo + hi);
    }
    *u_lo = lo;
    *u_hi = hi;
    return 1;
}

fsa_status fsa_reach_forward(const fsa_reach_input *in, int n, double x0, const fsa_interval *K,
                             double *x, int *n_done, double *t_s)
{
    fsa_polygon p;
    int k;
    double t = 0.0;
    if (in == NULL || in->polygon == NULL || in->s == NULL || K == NULL || x == NULL ||
        n_done == NULL || t_s == NULL || n < 1 || !(x0 >= 0.0) || !isfinite(x0)) {
        return FSA_E_ARG;
    }
    *n_done = 0;
    *t_s = 0.0;
    if (!(K[0].lo <= K[0].hi) || x0 < K[0].lo - EPS * (1.0 + x0)) {
        return FSA_OK; /* no admissible start */
    }
    x[0] = x0 < K[0].hi ? x0 : K[0].hi;
    for (k = 0; k + 1 < n; ++k) {
        double ds = in->s(in->ctx, k + 1) - in->s(in->ctx, k), lo, hi, v0, v1;
        in->polygon(in->ctx, k, &p);
        if (!(K[k + 1].lo <= K[k + 1].hi) || !fsa_reach_accel_range(&p, x[k], ds, K[k + 1], &lo, &hi)) {
            break;
        }
        x[k + 1] = x[k] + 2.0 * ds * hi;
        /* Rounding at the top of K: never above it, never below 0. */
        x[k + 1] = x[k + 1] > K[k + 1].hi ? K[k + 1].hi : (x[k + 1] < 0.0 ? 0.0 : x[k + 1]);
        v0 = sqrt(x[k]);
        v1 = sqrt(x[k + 1]);
        t += v0 + v1 > 0.0 ? 2.0 * ds / (v0 + v1) : INFINITY;
    }
    *n_done = k + 1;
    *t_s = t;
    return FSA_OK;
}
