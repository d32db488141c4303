/* Look-ahead ground track: plan or arc (see fsa/window.h). */
#include "fsa/internal/window.h"

#include <math.h>
#include <stddef.h>

/* Nearest point of span k to (x, y): sample the span, then refine by
 * golden-section on the distance (smooth and unimodal near the minimum). */
static double span_nearest(const fsa_spline *sp, int k, double x, double y, double *best_d2)
{
    const fsa_spline_knot *kn = &sp->knots[k];
    double s_lo = kn->s0_m, len = kn->len_m, best_s = s_lo, a, b;
    int i, it;
    *best_d2 = INFINITY;
    for (i = 0; i <= 8; ++i) {
        double s = s_lo + len * i / 8.0, px, py, psi, d2;
        (void)fsa_spline_eval(sp, s, &px, &py, &psi);
        d2 = (px - x) * (px - x) + (py - y) * (py - y);
        if (d2 < *best_d2) {
            *best_d2 = d2;
            best_s = s;
        }
    }
    a = best_s - len / 8.0;
    b = best_s + len / 8.0;
    a = a < s_lo ? s_lo : a;
    b = b > s_lo + len ? s_lo + len : b;
    for (it = 0; it < 40; ++it) {
        double m1 = b - 0.618033988749895 * (b - a), m2 = a + 0.618033988749895 * (b - a);
        double x1, y1, x2, y2, psi;
        (void)fsa_spline_eval(sp, m1, &x1, &y1, &psi);
        (void)fsa_spline_eval(sp, m2, &x2, &y2, &psi);
        if ((x1 - x) * (x1 - x) + (y1 - y) * (y1 - y) < (x2 - x) * (x2 - x) + (y2 - y) * (y2 - y)) {
            b = m2;
        } else {
            a = m1;
        }
    }
    {
        double px, py, psi, s = 0.5 * (a + b);
        (void)fsa_spline_eval(sp, s, &px, &py, &psi);
        if ((px - x) * (px - x) + (py - y) * (py - y) < *best_d2) {
            *best_d2 = (px - x) * (px - x) + (py - y) * (py - y);
            best_s = s;
        }
    }
    return best_s;
}

double fsa_spline_nearest(const fsa_spline *sp, double x_m, double y_m)
{
    double best = 0.0, best_d2 = INFINITY;
    int k;
    if (sp == NULL || sp->n < 2) {
        return 0.0;
    }
    for (k = 0; k < sp->n - 1; ++k) {
        double d2, s = span_nearest(sp, k, x_m, y_m, &d2);
        if (d2 < best_d2) {
            best_d2 = d2;
            best = s;
        }
    }
    return best;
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
    tr->x0_m = st->x_m;
    tr->y0_m = st->y_m;
    tr->psi0_rad = st->psi_rad;
    tr->cos0 = cos(st->psi_rad);
    tr->sin0 = sin(st->psi_rad);
    tr->curvature = 0.0;
    tr->s0_m = 0.0;
    avail = horizon_m;
    if (plan != NULL) {
        tr->s0_m = fsa_spline_nearest(plan, st->x_m, st->y_m);
        avail = plan->length_m - tr->s0_m < horizon_m ? plan->length_m - tr->s0_m : horizon_m;
    } else if (fabs(st->speed_mps) >= FSA_WINDOW_MIN_ARC_SPEED) {
        double c = st->yaw_rate_rps / st->speed_mps;
        tr->curvature = c > FSA_WINDOW_MAX_CURVATURE ? FSA_WINDOW_MAX_CURVATURE
                        : (c < -FSA_WINDOW_MAX_CURVATURE ? -FSA_WINDOW_MAX_CURVATURE : c);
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

fsa_status fsa_track_point(const fsa_track *tr, int k, double *x_m, double *y_m, double *psi_rad,
                           double *dist_m)
{
    double d, psi;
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
        return fsa_spline_eval(tr->plan, s, x_m, y_m, psi_rad);
    }
    if (dist_m != NULL) {
        *dist_m = d;
    }
    psi = tr->psi0_rad + tr->curvature * d;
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
    return FSA_OK;
}
