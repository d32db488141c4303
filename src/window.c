/* Look-ahead ground track: plan or arc (see fsa/window.h). */
#include "fsa/internal/window.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* A span's polynomials (fsa_spline_span_poly): the natural kind's cubic
 * is read from its knot as it is, bit for bit. */
typedef struct span_fn {
    const fsa_spline_knot *kn; /* natural */
    double cx[6], cy[6], h;    /* local: the quintic */
    int local;
} span_fn;

static void span_fn_of(const fsa_spline *sp, int k, span_fn *f)
{
    f->kn = &sp->knots[k];
    f->local = sp->kind == FSA_SPLINE_LOCAL;
    if (f->local) {
        (void)fsa_spline_span_poly(sp, k, f->cx, f->cy, &f->h);
    } else {
        f->h = sp->knots[k + 1].u - f->kn->u;
    }
}

/* Span k's polynomial at local parameter du, and its squared distance from
 * (x, y): no arc-length inversion (the search runs in du). */
static double span_d2(const span_fn *f, double du, double x, double y)
{
    double px, py;
    if (f->local) {
        const double *a = f->cx, *b = f->cy;
        px = a[0] + du * (a[1] + du * (a[2] + du * (a[3] + du * (a[4] + du * a[5]))));
        py = b[0] + du * (b[1] + du * (b[2] + du * (b[3] + du * (b[4] + du * b[5]))));
    } else {
        const fsa_spline_knot *kn = f->kn;
        px = kn->x[0] + du * (kn->x[1] + du * (kn->x[2] + du * kn->x[3]));
        py = kn->y[0] + du * (kn->y[1] + du * (kn->y[2] + du * kn->y[3]));
    }
    return (px - x) * (px - x) + (py - y) * (py - y);
}

/* Span k's 9 samples du = h i / 8: the best one's du and squared
 * distance. */
static double span_samples(const fsa_spline *sp, int k, double x, double y, double *best_d2)
{
    span_fn f;
    double h, best_u = 0.0;
    int i;
    span_fn_of(sp, k, &f);
    h = f.h;
    *best_d2 = INFINITY;
    for (i = 0; i <= 8; ++i) {
        double du = h * i / 8.0, d2 = span_d2(&f, du, x, y);
        if (d2 < *best_d2) {
            *best_d2 = d2;
            best_u = du;
        }
    }
    return best_u;
}

/* The largest arc length between two neighbouring samples of span k
 * (every point of the span lies within half of it of a sample): >= 0. */
static double span_gap(const fsa_spline *sp, int k)
{
    span_fn f;
    double h, gap = 0.0, prev = 0.0;
    int i;
    span_fn_of(sp, k, &f);
    h = f.h;
    for (i = 1; i <= 8; ++i) {
        double du = h * i / 8.0;
        double len = f.local ? fsa_spline_poly_length(f.cx, f.cy, du)
                             : fsa_spline_span_length(sp, k, du);
        gap = len - prev > gap ? len - prev : gap;
        prev = len;
    }
    return gap;
}

/* Nearest point of span k to (x, y) from its best sample: golden-section
 * on the distance in du (smooth and unimodal near the minimum); returns
 * its du, *best_d2 its squared distance. */
static double span_refine(const fsa_spline *sp, int k, double best_u, double x, double y,
                          double *best_d2)
{
    span_fn f;
    double h, a, b, u, d2;
    int it;
    span_fn_of(sp, k, &f);
    h = f.h;
    a = best_u - h / 8.0;
    b = best_u + h / 8.0;
    a = a < 0.0 ? 0.0 : a;
    b = b > h ? h : b;
    for (it = 0; it < 40; ++it) {
        double m1 = b - 0.618033988749895 * (b - a), m2 = a + 0.618033988749895 * (b - a);
        if (span_d2(&f, m1, x, y) < span_d2(&f, m2, x, y)) {
            b = m2;
        } else {
            a = m1;
        }
    }
    u = 0.5 * (a + b);
    d2 = span_d2(&f, u, x, y);
    if (d2 < *best_d2) {
        *best_d2 = d2;
        best_u = u;
    }
    return best_u;
}

/* Most spans searched with pruning (FSA_GOV_PLAN_MAX_VERTICES is the
 * governor's; a longer spline is searched span by span). */
#define NEAREST_MAX_SPANS 64

double fsa_spline_nearest(const fsa_spline *sp, double x_m, double y_m)
{
    double best = 0.0, best_d2 = INFINITY, cut = INFINITY, ub = INFINITY;
    double u_at[NEAREST_MAX_SPANS], d2_at[NEAREST_MAX_SPANS];
    int k, spans, best_k = -1, k_lo = NEAREST_MAX_SPANS, k_hi = -1;
    if (sp == NULL || sp->n < 2) {
        return 0.0;
    }
    spans = sp->n - 1;
    /* The knots first: each is a point of the spline, so the nearest
     * knot's distance ub bounds the result, and every point of span k is
     * within len_k (arc length) of knot k: a span with |q - knot_k| -
     * len_k > ub is not sampled. Then a span whose best sample is farther
     * than the best sample of all by more than half its sample gap is not
     * refined: neither can hold the nearest point (the distance changes by
     * at most the horizontal arc length moved). Margins of 1e-9 only ever
     * search more. A span whose best sample is within the cut refines
     * whatever its gap (>= 0): the gap's 8 arc lengths are computed only
     * where they decide. */
    for (k = 0; k <= spans; ++k) {
        double dx = sp->knots[k].x[0] - x_m, dy = sp->knots[k].y[0] - y_m;
        ub = dx * dx + dy * dy < ub ? dx * dx + dy * dy : ub;
    }
    ub = sqrt(ub);
    for (k = 0; k < spans; ++k) {
        double dx = sp->knots[k].x[0] - x_m, dy = sp->knots[k].y[0] - y_m, d2, u;
        if (!(sqrt(dx * dx + dy * dy) - sp->knots[k].len_m <= ub * (1.0 + 1e-9) + 1e-9)) {
            if (k < NEAREST_MAX_SPANS) {
                d2_at[k] = INFINITY;
                u_at[k] = 0.0;
            }
            continue;
        }
        u = span_samples(sp, k, x_m, y_m, &d2);
        cut = d2 < cut ? d2 : cut;
        if (k < NEAREST_MAX_SPANS) {
            u_at[k] = u;
            d2_at[k] = d2;
            k_lo = k < k_lo ? k : k_lo;
            k_hi = k;
        } else {
            /* Beyond the arrays: refined at once (no sample pruning). */
            u = span_refine(sp, k, u, x_m, y_m, &d2);
            if (d2 < best_d2) {
                best_d2 = d2;
                best = u;
                best_k = k;
            }
        }
    }
    cut = sqrt(cut);
    /* the sampled spans' range (outside it every d2_at is INFINITY) */
    for (k = k_lo; k <= k_hi; ++k) {
        double d2 = d2_at[k], u, lim = cut * (1.0 + 1e-9) + 1e-9;
        /* sqrt(d2) - gap / 2 <= sqrt(d2) for any gap >= 0 (rounding is
         * monotone): within the cut, the gap cannot skip the span */
        if (d2 == INFINITY ||
            (!(sqrt(d2) <= lim) && !(sqrt(d2) - 0.5 * span_gap(sp, k) <= lim))) {
            continue;
        }
        u = span_refine(sp, k, u_at[k], x_m, y_m, &d2);
        if (d2 < best_d2) {
            best_d2 = d2;
            best = u;
            best_k = k;
        }
    }
    if (best_k < 0) {
        return sp->knots[0].s0_m;
    }
    best = sp->knots[best_k].s0_m + fsa_spline_span_length(sp, best_k, best);
    return best > sp->length_m ? sp->length_m : best;
}

fsa_status fsa_track_init(fsa_track *tr, const fsa_vehicle_state *st, const fsa_spline *plan,
                          double step_m, double horizon_m, int max_points)
{
    double avail, nd;
    int n;
    if (tr == NULL || st == NULL || !isfinite(st->x_m) || !isfinite(st->y_m) ||
        !isfinite(st->psi_rad) || !isfinite(st->speed_mps) || !isfinite(st->yaw_rate_rps) ||
        !(step_m > 0.0) || !isfinite(step_m) || !(horizon_m > 0.0) || !isfinite(horizon_m) ||
        max_points < 2 || max_points > FSA_WINDOW_MAX_POINTS) {
        return FSA_E_ARG;
    }
    tr->plan = plan;
    tr->step_m = step_m;
    tr->curvature = 0.0;
    tr->s0_m = 0.0;
    avail = horizon_m;
    if (plan != NULL) {
        /* The start point is evaluated once, here: the window's point 0
         * (fsa_track_point) and the caller's check of it read it. */
        tr->s0_m = fsa_spline_nearest(plan, st->x_m, st->y_m);
        if (fsa_spline_eval(plan, tr->s0_m, &tr->x0_m, &tr->y0_m, &tr->psi0_rad) != FSA_OK) {
            return FSA_E_ARG;
        }
        tr->cos0 = 0.0; /* arc only */
        tr->sin0 = 0.0;
        avail = plan->length_m - tr->s0_m < horizon_m ? plan->length_m - tr->s0_m : horizon_m;
    } else {
        tr->x0_m = st->x_m;
        tr->y0_m = st->y_m;
        tr->psi0_rad = st->psi_rad;
        tr->cos0 = cos(st->psi_rad);
        tr->sin0 = sin(st->psi_rad);
        if (fabs(st->speed_mps) >= FSA_WINDOW_MIN_ARC_SPEED) {
            double c = st->yaw_rate_rps / st->speed_mps;
            tr->curvature = c > FSA_WINDOW_MAX_CURVATURE ? FSA_WINDOW_MAX_CURVATURE
                            : (c < -FSA_WINDOW_MAX_CURVATURE ? -FSA_WINDOW_MAX_CURVATURE : c);
        }
    }
    /* In doubles first: avail / step_m may exceed int's range (a tiny step
     * over a long horizon) and converting such a value is undefined. */
    nd = floor(avail / step_m + 1e-9) + 1.0;
    if (!(nd <= (double)max_points)) {
        tr->n = max_points;
        return FSA_OK;
    }
    if (nd < 1.0) {
        tr->n = 1;
        return FSA_OK;
    }
    n = (int)nd;
    if (plan != NULL && (double)(n - 1) * step_m < avail - 1e-9 * (1.0 + avail)) {
        n++; /* end exactly on the plan's end */
    }
    tr->n = n > max_points ? max_points : n; /* >= 1: nd >= 1 above */
    return FSA_OK;
}

/* The arc's point d (m) from its start. */
static void arc_at(const fsa_track *tr, double d, double *x_m, double *y_m, double *psi_rad)
{
    double psi = tr->psi0_rad + tr->curvature * d;
    if (fabs(tr->curvature * d) < 1e-9) {
        *x_m = tr->x0_m + d * tr->cos0;
        *y_m = tr->y0_m + d * tr->sin0;
    } else {
        /* Circular arc of radius 1/curvature (psi in a local, not through
         * psi_rad, which x_m may alias: one sincos, not a sin and a cos). */
        double r = 1.0 / tr->curvature;
        *x_m = tr->x0_m + (sin(psi) - tr->sin0) * r;
        *y_m = tr->y0_m - (cos(psi) - tr->cos0) * r;
    }
    *psi_rad = psi;
}

fsa_status fsa_track_point(const fsa_track *tr, int k, double *x_m, double *y_m, double *psi_rad,
                           double *dist_m)
{
    double d;
    if (tr == NULL || k < 0 || k >= tr->n || x_m == NULL || y_m == NULL || psi_rad == NULL) {
        return FSA_E_ARG;
    }
    d = (double)k * tr->step_m;
    if (tr->plan != NULL) {
        double end = tr->plan->length_m;
        double s = tr->s0_m + d > end ? end : tr->s0_m + d;
        if (dist_m != NULL) {
            *dist_m = s - tr->s0_m;
        }
        if (k == 0) {
            *x_m = tr->x0_m; /* fsa_spline_eval at s0_m, fsa_track_init's */
            *y_m = tr->y0_m;
            *psi_rad = tr->psi0_rad;
            return FSA_OK;
        }
        return fsa_spline_eval(tr->plan, s, x_m, y_m, psi_rad);
    }
    if (dist_m != NULL) {
        *dist_m = d;
    }
    arc_at(tr, d, x_m, y_m, psi_rad);
    return FSA_OK;
}

/* The plan's last node: the first whose lattice place j * step is within
 * the gap of the plan's end (or past it). */
static int32_t end_node(const fsa_spline *sp, double step_m)
{
    double nd = ceil((sp->length_m - FSA_LATTICE_GAP * step_m) / step_m - 1e-9);
    if (!(nd >= 1.0)) {
        return 1;
    }
    return nd > (double)(INT32_MAX / 2) ? INT32_MAX / 2 : (int32_t)nd;
}

static int32_t plan_end_node(const fsa_track *tr)
{
    return end_node(tr->plan, tr->step_m);
}

int32_t fsa_plan_begin_node(const fsa_spline *sp, double step_m)
{
    double nd;
    if (sp == NULL || sp->n < 2 || !(sp->knots[0].s0_m > 0.0) || !(step_m > 0.0)) {
        return 0; /* the natural kind: node 0 at the plan's start, 0 */
    }
    nd = floor((sp->knots[0].s0_m + FSA_LATTICE_GAP * step_m) / step_m + 1e-9);
    return nd > (double)(INT32_MAX / 4) ? INT32_MAX / 4 : (int32_t)nd;
}

int32_t fsa_plan_end_node(const fsa_spline *sp, double step_m)
{
    if (sp == NULL || sp->n < 2 || !(step_m > 0.0)) {
        return 1;
    }
    return end_node(sp, step_m);
}

fsa_status fsa_track_nodes(const fsa_track *tr, double horizon_m, int max_points, int32_t *j1,
                           int32_t *j_last, int32_t *j_end)
{
    double first, last;
    if (tr == NULL || j1 == NULL || j_last == NULL || j_end == NULL || !(horizon_m > 0.0) ||
        max_points < 2) {
        return FSA_E_ARG;
    }
    if (tr->plan == NULL) {
        double nd = floor(horizon_m / tr->step_m + 1e-9);
        *j_end = INT32_MAX / 2;
        *j1 = 1;
        *j_last = nd < (double)(max_points - 1) ? (int32_t)nd : max_points - 1;
        return FSA_OK;
    }
    *j_end = plan_end_node(tr);
    /* In doubles first (a tiny step over a long plan). */
    first = floor((tr->s0_m + FSA_LATTICE_GAP * tr->step_m) / tr->step_m) + 1.0;
    last = floor((tr->s0_m + horizon_m) / tr->step_m + 1e-9);
    first = first < 1.0 ? 1.0 : first;
    if (tr->plan->knots[0].s0_m > 0.0) {
        double b = (double)fsa_plan_begin_node(tr->plan, tr->step_m) + 1.0;
        first = first < b ? b : first; /* a local plan whose start is past 0 */
    }
    if (first > (double)*j_end) {
        *j1 = *j_end + 1;
        *j_last = *j_end;
        return FSA_OK;
    }
    *j1 = (int32_t)first;
    if (last >= (double)*j_end ||
        tr->plan->length_m - tr->s0_m <= horizon_m * (1.0 + 1e-12) + 1e-9) {
        last = (double)*j_end;
    }
    if (last > first + (double)(max_points - 2)) {
        last = first + (double)(max_points - 2);
    }
    *j_last = last < first ? *j1 - 1 : (int32_t)last;
    return FSA_OK;
}

fsa_status fsa_track_node(const fsa_track *tr, int32_t j, double *x_m, double *y_m,
                          double *psi_rad, double *s_m)
{
    double d;
    if (tr == NULL || j < 0 || x_m == NULL || y_m == NULL || psi_rad == NULL || s_m == NULL) {
        return FSA_E_ARG;
    }
    d = (double)j * tr->step_m;
    if (tr->plan != NULL) {
        int32_t e = plan_end_node(tr);
        int32_t b = tr->plan->knots[0].s0_m > 0.0 ? fsa_plan_begin_node(tr->plan, tr->step_m) : 0;
        if (j > e || j < b) {
            return FSA_E_ARG;
        }
        *s_m = j == e ? tr->plan->length_m : (j == b && b > 0 ? tr->plan->knots[0].s0_m : d);
        return fsa_spline_eval(tr->plan, *s_m, x_m, y_m, psi_rad);
    }
    *s_m = d;
    arc_at(tr, d, x_m, y_m, psi_rad);
    return FSA_OK;
}
