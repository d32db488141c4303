/* Controllable sets, backward pass (see fsa/reach.h; docs/model.md
 * §Governor). */
#include "fsa/reach.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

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

/* Where the pass reads the window: the caller's callbacks with arc
 * lengths (in) or with steps (steps), arrays omega[k], s[k] read in place
 * (both NULL), or raw rows (rows: no polygon at all). */
typedef struct window_src {
    const fsa_reach_input *in;
    const fsa_reach_steps *steps;
    const fsa_polygon *omega;
    const double *s;
    const fsa_reach_rows *rows;
} window_src;

static window_src source(const fsa_reach_input *in, const fsa_reach_steps *steps,
                         const fsa_polygon *omega, const double *s)
{
    window_src w;
    w.in = in;
    w.steps = steps;
    w.omega = omega;
    w.s = s;
    w.rows = NULL;
    return w;
}

/* Omega_k: in place from the arrays, or copied by the callback into *buf. */
static const fsa_polygon *src_polygon(const window_src *w, int k, fsa_polygon *buf)
{
    if (w->steps != NULL) {
        w->steps->polygon(w->steps->ctx, k, buf);
        return buf;
    }
    if (w->in == NULL) {
        return &w->omega[k];
    }
    w->in->polygon(w->in->ctx, k, buf);
    return buf;
}

/* Arc length s_k (sources with arc lengths). */
static double src_s(const window_src *w, int k)
{
    return w->in != NULL ? w->in->s(w->in->ctx, k) : (w->rows != NULL ? w->rows->s[k] : w->s[k]);
}

/* K_k of point k's raw rows: the x range of its rows and the band's two
 * (next.lo <= x + slope u <= next.hi as rows relaxed by the rows' eps,
 * which is band_extent's tol for eps = EPS), sd^2 >= 0 as band_extent
 * clamps it. 1, or 0 if empty; -1 for rows fsa_polygon_rows_x_range does
 * not take (a non-finite one, a bad box or eps; at most FSA_POLY_ROWS_MAX
 * - 2 rows a point: fsa_reach_profile_rows checks). */
static int rows_extent(const fsa_reach_rows *r, int k, double slope, fsa_interval next,
                       fsa_interval *out)
{
    fsa_rows_band band;
    band.slope = slope;
    band.lo = next.lo;
    band.hi = next.hi;
    out->lo = next.lo; /* the guesses: K_{k+1}'s ends */
    out->hi = next.hi;
    if (fsa_polygon_rows_x_range(r->u_min, r->u_max, r->x_min, r->x_max, &r->abc[3 * r->first[k]],
                                 r->first[k + 1] - r->first[k], r->eps, &band, &out->lo,
                                 &out->hi) != FSA_OK) {
        return -1;
    }
    out->lo = out->lo < 0.0 ? 0.0 : out->lo;
    return out->lo <= out->hi;
}

/* K_k from the source's point k and K_{k+1} (the band): 1, 0 if empty, -1
 * for rows that cannot be taken. */
static int step_extent(const window_src *w, int k, fsa_polygon *buf, double slope, double tol,
                       fsa_interval next, fsa_interval *out)
{
    if (w->rows != NULL) {
        return rows_extent(w->rows, k, slope, next, out);
    }
    return band_extent(src_polygon(w, k, buf), slope, tol, next, out);
}

/* The bits, not the values: a kept K must be the one the step computes
 * (a -0 for a +0 would not be). */
static int same_interval(fsa_interval a, fsa_interval b)
{
    return memcmp(&a.lo, &b.lo, sizeof a.lo) == 0 && // NOLINT(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c)
           memcmp(&a.hi, &b.hi, sizeof a.hi) == 0;   // NOLINT(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c)
}

/* What one pass did. */
typedef struct pass_out {
    int end;         /* points before the lowest restart (n if none) */
    int first_empty; /* without restarts: the point whose K came out empty, or -1 */
    int steps;       /* steps run */
} pass_out;

/* The backward pass over points n-1 .. 0 (fsa/reach.h): K_k from Omega_k
 * and K_{k+1}, the terminal set [0, xe] at the window's end, a band of
 * slope 0. An empty K_k (then (1, 0)) ends the pass there (restart 0:
 * fsa_reach_backward) or restarts it before k with xe = 0 (restart 1:
 * fsa_reach_profile: K[k..] already final), and nothing below is kept
 * then (its terminal changed). The one loop of every pass. */
static fsa_status pass(const window_src *w, int n, double x_end, int restart, fsa_interval *K,
                       pass_out *o)
{
    fsa_polygon buf;
    int k, end = n, kept_lo = 0, kept_hi = 0;
    double xe = x_end, s_next = 0.0, s_k = 0.0, slope_tol = NAN, tol = 0.0;
    if (w->steps != NULL) {
        kept_lo = w->steps->kept_lo;
        kept_hi = w->steps->kept_hi;
    }
    o->end = n;
    o->first_empty = -1;
    o->steps = 0;
    for (k = n - 1; k >= 0; --k) {
        fsa_interval next, kept = {0.0, 0.0};
        double slope = 2.0 * 0.0, ds = 0.0;
        if (w->steps == NULL) {
            s_k = src_s(w, k);
        }
        if (k < end - 1) {
            ds = w->steps != NULL ? w->steps->ds(w->steps->ctx, k) : s_next - s_k;
            if (!(ds > 0.0)) {
                return FSA_E_ARG;
            }
            next = K[k + 1];
            slope = 2.0 * ds;
        } else {
            next.lo = 0.0;
            next.hi = xe;
        }
        if (k >= kept_lo && k < kept_hi) {
            kept = K[k];
        }
        if (!(slope == slope_tol)) { /* a uniform grid: once */
            slope_tol = slope;
            tol = EPS * sqrt(1.0 + slope * slope);
        }
        o->steps++;
        s_next = s_k;
        int in = step_extent(w, k, &buf, slope, tol, next, &K[k]);
        if (in < 0) {
            return FSA_E_ARG;
        }
        if (!in) {
            K[k].lo = 1.0;
            K[k].hi = 0.0;
            if (!restart) {
                o->first_empty = k;
                return FSA_OK;
            }
            o->end = end = k;
            xe = 0.0;
            kept_hi = 0;
        } else if (k >= kept_lo && k < kept_hi && same_interval(kept, K[k])) {
            k = kept_lo; /* K[kept_lo..k] as kept */
        }
    }
    return FSA_OK;
}

fsa_status fsa_reach_backward(const fsa_reach_input *in, int n, double x_end, fsa_interval *K,
                              int *first_empty)
{
    window_src w = source(in, NULL, NULL, NULL);
    pass_out o;
    fsa_status st;
    if (in == NULL || in->polygon == NULL || in->s == NULL || K == NULL || first_empty == NULL ||
        n < 1 || !(x_end >= 0.0) || !isfinite(x_end)) {
        return FSA_E_ARG;
    }
    st = pass(&w, n, x_end, 0, K, &o);
    *first_empty = o.first_empty;
    return st;
}

/* fsa_reach_profile over a window source (arguments checked by the caller). */
static fsa_status profile(const window_src *w, int n, double x_end, fsa_interval *K, int *n_kept)
{
    pass_out o;
    fsa_status st = pass(w, n, x_end, 1, K, &o);
    if (n_kept != NULL) {
        *n_kept = o.end;
    }
    return st;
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
    w = source(NULL, NULL, omega, s);
    return profile(&w, n, x_end, K, n_kept);
}

fsa_status fsa_reach_profile_rows(const fsa_reach_rows *rows, int n, double x_end,
                                  fsa_interval *K, int *n_kept)
{
    window_src w;
    int k;
    if (n_kept != NULL) {
        *n_kept = n;
    }
    if (rows == NULL || rows->abc == NULL || rows->first == NULL || rows->s == NULL ||
        K == NULL || n < 1 || !(x_end >= 0.0) || !isfinite(x_end)) {
        return FSA_E_ARG;
    }
    for (k = 0; k < n; ++k) {
        int m = rows->first[k + 1] - rows->first[k];
        if (m < 0 || m > FSA_POLY_ROWS_MAX - 2) {
            return FSA_E_ARG;
        }
    }
    w = source(NULL, NULL, NULL, NULL);
    w.rows = rows;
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
    w = source(in, NULL, NULL, NULL);
    return profile(&w, n, x_end, K, n_kept);
}

fsa_status fsa_reach_pass(const fsa_reach_steps *w, int n, double x_end, fsa_interval *K,
                          int *n_kept, int *n_steps)
{
    window_src src = source(NULL, w, NULL, NULL);
    pass_out o;
    fsa_status st;
    if (n_steps != NULL) {
        *n_steps = 0;
    }
    if (w == NULL || w->polygon == NULL || w->ds == NULL || K == NULL || n_kept == NULL || n < 1 ||
        !(x_end >= 0.0) || !isfinite(x_end) || (w->kept_hi > w->kept_lo && w->kept_lo < 1)) {
        return FSA_E_ARG;
    }
    st = pass(&src, n, x_end, 1, K, &o);
    *n_kept = o.end;
    if (n_steps != NULL) {
        *n_steps = o.steps;
    }
    return st;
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
