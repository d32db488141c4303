/**
 * @file spline.h
 * @brief The ground track's spline: a natural C2 cubic x(u), y(u) through
 *        the polyline vertices, u = cumulative chord length, with its
 *        horizontal arc length (docs/model.md §Path).
 *
 * fsa_spline_fit fits it (knot storage is the caller's); fsa_spline_eval
 * gives position and heading at a horizontal arc length, which
 * fsa_path_sample (path.h) uses to resample the track.
 * Cost: O(n_vertices) for the fit (a tridiagonal solve and a 5-point
 * Gauss-Legendre length per span), O(log knots) plus a bounded Newton
 * inversion (<= 30 steps) per evaluation. No heap; worst stack 208 B on
 * Cortex-M7 (make cross), plus libm's sqrt/hypot/atan2.
 */
#ifndef FSA_SPLINE_H
#define FSA_SPLINE_H

#include "fsa/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One span of the spline: x(u) = x[0] + x[1] du + x[2] du^2 + x[3] du^3. */
typedef struct fsa_spline_knot {
    double u;        /**< chord-length parameter at the span start, m */
    double s0_m;     /**< horizontal arc length at the span start, m */
    double x[4], y[4];
    double len_m;    /**< horizontal arc length of the span, m */
} fsa_spline_knot;

typedef struct fsa_spline {
    fsa_spline_knot *knots; /**< caller storage, >= number of vertices */
    int capacity;
    int n;                  /**< vertices fitted (spans = n - 1) */
    double length_m;        /**< total horizontal arc length, m */
} fsa_spline;

/**
 * Fit the spline through n >= 2 vertices xy[2*i], xy[2*i+1] (world, m).
 * Workspace for the tridiagonal solve lives in the knots.
 * @return FSA_OK; FSA_E_ARG for NULL sp, knots or xy, n < 2, a non-finite
 *         vertex, consecutive duplicate vertices, or vertices the fit cannot
 *         represent (a span with a non-finite coefficient or length: vertices
 *         a denormal distance apart, coordinates near the double range);
 *         FSA_E_CAPACITY when
 *         n > capacity (knots must hold n entries). On an error sp is not
 *         a usable spline.
 * Cost: O(n): one tridiagonal solve per coordinate and a 5-point
 * Gauss-Legendre length per span.
 */
fsa_status fsa_spline_fit(fsa_spline *sp, fsa_spline_knot *knots, int capacity,
                          const double *xy, int n);

/** Position (m) and heading of the horizontal tangent (*psi, rad) at
 *  horizontal arc length s_h_m, clamped to [0, length].
 *  @return FSA_OK; FSA_E_ARG for NULL arguments, an unfitted spline or a
 *          non-finite s_h_m. O(log knots). */
fsa_status fsa_spline_eval(const fsa_spline *sp, double s_h_m, double *x,
                           double *y, double *psi_rad);

/** The point of fsa_spline_eval alone (no heading: no atan2), the same
 *  bits. Errors as fsa_spline_eval. O(log knots). */
fsa_status fsa_spline_eval_xy(const fsa_spline *sp, double s_h_m, double *x, double *y);

/** Horizontal arc length (m) of span k (0 .. n-2) from its start to local
 *  parameter du (0 .. the span's chord parameter): the Gauss-Legendre
 *  length the fit measures spans with; 0 for a bad k. O(1). The position
 *  at du is the knot's cubic: x[0] + du (x[1] + du (x[2] + du x[3])). */
double fsa_spline_span_length(const fsa_spline *sp, int k, double du);

#ifdef __cplusplus
}
#endif

#endif /* FSA_SPLINE_H */
