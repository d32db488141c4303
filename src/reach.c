/* Controllable sets, backward pass (see fsa/reach.h; MODEL.md "The
 * governor"). */
#include "fsa/reach.h"

#include <math.h>
#include <stddef.h>

#define EPS 1e-9

/* x-extent of Omega clipped by lo <= x + 2 ds u <= hi. */
static int band_extent(fsa_polygon *p, double ds, fsa_interval next, fsa_interval *out)
{
    fsa_halfplane h;
    int i;
    /* x + 2 ds u - hi <= 0  and  -(x + 2 ds u) + lo <= 0. */
    if (fsa_halfplane_make(2.0 * ds, 1.0, -next.hi, FSA_LABEL_BOX, &h) != FSA_OK ||
        fsa_polygon_clip(p, &h, EPS) != FSA_OK) {
        return 0;
    }
    if (fsa_halfplane_make(-2.0 * ds, -1.0, next.lo, FSA_LABEL_BOX, &h) != FSA_OK ||
        fsa_polygon_clip(p, &h, EPS) != FSA_OK || p->n == 0) {
        return 0;
    }
    out->lo = out->hi = p->x[0];
    for (i = 1; i < p->n; ++i) {
        out->lo = p->x[i] < out->lo ? p->x[i] : out->lo;
        out->hi = p->x[i] > out->hi ? p->x[i] : out->hi;
    }
    out->lo = out->lo < 0.0 ? 0.0 : out->lo;
    return out->lo <= out->hi;
}

fsa_status fsa_reach_backward(const fsa_reach_input *in, int n, double x_end, fsa_interval *K,
                              int *first_empty)
{
    fsa_polygon p;
    int k, i;
    double s_next = 0.0;
    if (in == NULL || in->polygon == NULL || in->s == NULL || K == NULL || first_empty == NULL ||
        n < 1 || !(x_end >= 0.0) || !isfinite(x_end)) {
        return FSA_E_ARG;
    }
    *first_empty = -1;
    for (k = n - 1; k >= 0; --k) {
        fsa_interval next;
        double s_k = in->s(in->ctx, k);
        if (k < n - 1 && !(s_next > s_k)) {
            return FSA_E_ARG;
        }
        in->polygon(in->ctx, k, &p);
        if (k == n - 1) {
            /* The terminal set, cut by Omega's own x-extent: a band of
             * slope 0 through [0, x_end]. */
            next.lo = 0.0;
            next.hi = x_end;
            i = band_extent(&p, 0.0, next, &K[k]);
        } else {
            i = band_extent(&p, s_next - s_k, K[k + 1], &K[k]);
        }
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

fsa_status fsa_reach_profile(const fsa_reach_input *in, int n, double x_end, fsa_interval *K,
                             int *n_kept)
{
    int end = n, first_empty = -1;
    double xe = x_end;
    if (n_kept != NULL) {
        *n_kept = n;
    }
    while (end > 0) {
        fsa_status st = fsa_reach_backward(in, end, xe, K, &first_empty);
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
