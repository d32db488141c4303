/**
 * @file reach.h
 * @brief Controllable sets along a look-ahead window: the backward pass of
 *        docs/model.md §Governor (TOPP-RA style, Pham & Pham 2018).
 *
 * Grid s_0 < s_1 < ... < s_{N-1}, FSA polygons Omega_k in (u, x) =
 * (sdd, sd^2), segment dynamics x_{k+1} = x_k + 2 (s_{k+1} - s_k) u_k.
 *   K_{N-1} = [0, x_end] cut by the x-extent of Omega_{N-1};
 *   K_k     = x-extent of { (u, x) in Omega_k : x + 2 D_k u in K_{k+1} },
 * each the x-extent of a polygon cut by the band between two parallel
 * lines: one pass over its edges per point (no LP, no clip). Each K_k is
 * an interval [lo, hi] of sd^2 (m^2/s^2).
 * Cost: O(N * vertices). Stack < 2 KiB.
 */
#ifndef FSA_REACH_H
#define FSA_REACH_H

#include "fsa/polygon.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One interval of sd^2; empty when lo > hi. */
typedef struct fsa_interval {
    double lo, hi;
} fsa_interval;

/** The window as the pass sees it: callbacks into the caller's storage. */
typedef struct fsa_reach_input {
    const void *ctx;
    /** FSA polygon Omega_k of point k. */
    void (*polygon)(const void *ctx, int k, fsa_polygon *out);
    /** Arc length s_k of point k, m (strictly increasing in k). */
    double (*s)(const void *ctx, int k);
} fsa_reach_input;

/**
 * Backward pass over points 0..n-1 and terminal sd^2 bound x_end (>= 0).
 * Writes K[0..n-1].
 * @param first_empty  the largest k whose K_k came out empty (the pass
 *        stops there: K is then valid only above it), or -1 if none.
 * @return FSA_OK (an empty K_k is a result, not an error); FSA_E_ARG for a
 *         NULL in, callback, K or first_empty, n < 1, x_end not finite
 *         and >= 0, or s not strictly increasing (K[k..] written so far).
 * Cost: O(n * vertices): one pass over each polygon's edges, no clip;
 * K_k in m^2/s^2, s in m.
 */
fsa_status fsa_reach_backward(const fsa_reach_input *in, int n, double x_end, fsa_interval *K,
                              int *first_empty);

/**
 * Controllable sets where every point's window runs to the next impassable
 * point: the backward pass, restarted with x_end = 0 just before each point
 * whose K comes out empty (docs/model.md §Governor: "point k is impassable ... end the
 * window at k-1"). Impassable points get an empty K (lo > hi).
 * *n_kept (may be NULL): points before the first impassable one, i.e. the
 * window the vehicle at point 0 sees.
 * @return FSA_OK; otherwise the first error of fsa_reach_backward.
 * Cost: O(n * vertices) per restart; restarts <= number of impassable points.
 */
fsa_status fsa_reach_profile(const fsa_reach_input *in, int n, double x_end, fsa_interval *K,
                             int *n_kept);

/**
 * fsa_reach_profile over a window held in arrays: Omega_k = omega[k] and
 * s_k = s[k] (m, strictly increasing) for k = 0..n-1, read in place (no
 * callback, no copy of each polygon): the same K and *n_kept, bit for bit
 * (tests/test_governor.c). @return as fsa_reach_profile; FSA_E_ARG also
 * for a NULL omega or s (n >= 1 is required here).
 * Cost: O(n * vertices); stack about 820 bytes (Cortex-M7, as fsa_reach_profile).
 */
fsa_status fsa_reach_profile_arrays(const fsa_polygon *omega, const double *s, int n,
                                    double x_end, fsa_interval *K, int *n_kept);

/** A window of raw half-plane rows for fsa_reach_profile_rows: point k's
 *  rows a u + b x + c <= 0 (u = sdd in m/s^2, x = sd^2 in m^2/s^2) are
 *  abc[3 first[k] ..] to abc[3 first[k + 1]), at most FSA_POLY_ROWS_MAX - 2
 *  of them, cut from the box u_min <= u <= u_max, x_min <= x <= x_max. */
typedef struct fsa_reach_rows {
    const double *abc;  /**< a, b, c of every row, 3 doubles a row */
    const int *first;   /**< n + 1 offsets into the rows, non-decreasing */
    const double *s;    /**< n arc lengths, m, strictly increasing */
    double u_min, u_max, x_min, x_max; /**< the box, as fsa_polygon_from_rows' */
    double eps;         /**< the rows' tolerance (fsa_polygon_from_rows'): the band's too */
} fsa_reach_rows;

/**
 * fsa_reach_profile straight from raw rows, no polygon built: K_k is the
 * x range of point k's rows and the band K_{k+1}.lo <= x + 2 ds u <=
 * K_{k+1}.hi, taken as two more rows (fsa_polygon_rows_x_range, all
 * relaxed by eps: for eps = 1e-9 the band's tolerance is the polygon
 * pass's). The same restarts before impassable points. The same sets as
 * fsa_reach_profile_arrays over the polygons fsa_polygon_from_rows builds
 * from the same rows, within rounding (tests/test_polygon_rows.c), where
 * every point's rows fit FSA_POLY_ROWS_MAX - 2.
 * @return FSA_OK; FSA_E_ARG for a NULL rows, abc, first, s or K, n < 1,
 *         x_end not finite and >= 0, a point with more than
 *         FSA_POLY_ROWS_MAX - 2 rows (nothing written then), or rows,
 *         box or eps fsa_polygon_rows_x_range does not take, or s not
 *         strictly increasing (K[k..] written so far).
 * Cost: O(rows) a point and Newton step (a few steps a point); no
 *   polygon, no clip. Stack: one point's lines, about 1.7 KiB at
 *   FSA_POLY_ROWS_MAX = 64.
 */
fsa_status fsa_reach_profile_rows(const fsa_reach_rows *rows, int n, double x_end,
                                  fsa_interval *K, int *n_kept);

/** A window for fsa_reach_pass: Omega_k and the steps by callbacks, and
 *  controllable sets an earlier pass left in K that may be kept. */
typedef struct fsa_reach_steps {
    const void *ctx;
    /** FSA polygon Omega_k of point k. */
    void (*polygon)(const void *ctx, int k, fsa_polygon *out);
    /** The step ds_k = s_{k+1} - s_k from point k, m (> 0), k <= n - 2:
     *  the caller's own (a governor's kept segment lengths, not
     *  differences of arc lengths that move in their last bits). */
    double (*ds)(const void *ctx, int k);
    /** K[kept_lo .. kept_hi - 1] on entry are an earlier pass's sets, none
     *  of them empty, with Omega_k and ds_k there unchanged since (the
     *  points at and above kept_hi may have changed): when a step there
     *  reproduces its entry bit for bit, every K below it down to kept_lo
     *  would too (the same function of the same inputs), so the pass goes
     *  on at kept_lo - 1. kept_hi <= kept_lo: none (K is then write-only);
     *  otherwise 1 <= kept_lo. */
    int kept_lo, kept_hi;
} fsa_reach_steps;

/**
 * fsa_reach_profile over a window of steps (fsa_reach_steps): the same
 * restarts before each impassable point, the same K bit for bit for ds_k
 * equal to the s differences, with K kept where the caller says it may be
 * (fsa_governor_update: the steps whose inputs did not change are not
 * run). *n_kept: as fsa_reach_profile's (n when no point is impassable);
 * *n_steps (may be NULL): steps run.
 * @return FSA_OK; FSA_E_ARG for a NULL w, callback, K or n_kept, n < 1,
 *         x_end not finite and >= 0, kept_lo < 1 with kept_hi > kept_lo,
 *         or a ds not > 0 (K[k..] written so far).
 * Cost: O(steps run * vertices); no restart runs a step twice.
 */
fsa_status fsa_reach_pass(const fsa_reach_steps *w, int n, double x_end, fsa_interval *K,
                          int *n_kept, int *n_steps);

/**
 * The sdd range at point k for current sd^2 x0 that keeps x_{k+1} inside
 * K_next: { u : (u, x0) in Omega_k, x0 + 2 ds u in K_next }. x0 and K_next
 * in m^2/s^2, ds = s_{k+1} - s_k in m (> 0), u in m/s^2.
 * @return 1 and [*u_lo, *u_hi] if non-empty, else 0 (also for a NULL
 *         omega or output, or ds not > 0; outputs then untouched).
 *         O(vertices).
 */
int fsa_reach_accel_range(const fsa_polygon *omega, double x0, double ds, fsa_interval k_next,
                          double *u_lo, double *u_hi);

/**
 * The time-optimal profile through controllable sets K (fsa_reach_backward
 * or fsa_reach_profile over the same input): TOPP-RA's forward pass. From
 * sd^2 x0 at point 0 (lowered to K_0.hi if above), each segment takes the
 * largest sdd of Omega_k at x_k that keeps x_{k+1} in K_{k+1}
 * (fsa_reach_accel_range). Over a whole path, with no horizon, it is the
 * offline optimum a receding-horizon governor is measured against.
 * Writes x[0..*n_done-1] (sd^2, m^2/s^2) and *t_s, the time from point 0
 * to point *n_done - 1 at constant sdd per segment (2 ds / (v_k + v_k+1);
 * INFINITY if a segment starts and ends at rest).
 * @param n_done  points the profile reaches: n, or fewer where a K is
 *                empty or no sdd keeps the next point in its K.
 * @return FSA_E_ARG for NULL pointers, n < 1 or x0 not finite and >= 0.
 * Cost: O(n * vertices).
 */
fsa_status fsa_reach_forward(const fsa_reach_input *in, int n, double x0, const fsa_interval *K,
                             double *x, int *n_done, double *t_s);

#ifdef __cplusplus
}
#endif

#endif /* FSA_REACH_H */
