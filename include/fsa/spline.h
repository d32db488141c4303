/**
 * @file spline.h
 * @brief The ground track's spline through the polyline vertices, with its
 *        horizontal arc length (docs/model.md §Path). Two kinds:
 *        - natural (fsa_spline_fit): a natural C2 cubic x(u), y(u), u =
 *          cumulative chord length: a global fit, every span depends on
 *          every vertex;
 *        - local (fsa_spline_fit_local): C2 quintic Hermite spans, span k
 *          over its own chord 0 <= du <= |P_k+1 - P_k|, whose end tangent
 *          and curvature are those of the quartic through the vertex and
 *          its two neighbours each side (one-sided at the ends): span k is
 *          a function of vertices k-2 .. k+3 alone, and its arc length
 *          coordinate can be carried over from an earlier plan with the
 *          same vertices there.
 *
 * fsa_spline_eval gives position and heading at a horizontal arc length,
 * which fsa_path_sample (path.h) uses to resample the track. Arc lengths
 * run from knots[0].s0_m (0 for the natural kind; the local kind's may be
 * an earlier plan's coordinate) to length_m.
 * Cost: O(n_vertices) for the fit (a tridiagonal solve, natural, or three
 * vertices per vertex, local, and a 5-point Gauss-Legendre length per
 * span), O(log knots) plus a bounded Newton inversion (<= 30 steps) per
 * evaluation. No heap; worst stack 208 B on Cortex-M7 (make cross), plus
 * libm's sqrt/hypot/atan2.
 */
#ifndef FSA_SPLINE_H
#define FSA_SPLINE_H

#include "fsa/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Spline kinds (fsa_spline.kind). */
#define FSA_SPLINE_NATURAL 0
#define FSA_SPLINE_LOCAL 1

/** One span of the spline. Natural: x(u) = x[0] + x[1] du + x[2] du^2 +
 *  x[3] du^3, du = u - knot u. Local: x[0], x[1], x[2] = the vertex's
 *  position, tangent (unit) and half its second derivative in du (the
 *  span's quintic's first three coefficients; the other three follow from
 *  the next knot's, fsa_spline_span_poly), x[3] = 0. */
typedef struct fsa_spline_knot {
    double u;        /**< natural: chord-length parameter at the span start, m;
                          local: the span's chord (its du range), m */
    double s0_m;     /**< horizontal arc length at the span start, m */
    double x[4], y[4];
    double len_m;    /**< horizontal arc length of the span, m */
} fsa_spline_knot;

typedef struct fsa_spline {
    fsa_spline_knot *knots; /**< caller storage, >= number of vertices */
    int capacity;
    int n;                  /**< vertices fitted (spans = n - 1) */
    int kind;               /**< FSA_SPLINE_NATURAL or FSA_SPLINE_LOCAL */
    double length_m;        /**< arc length coordinate of the end, m (the total
                                 length when knots[0].s0_m is 0: always natural) */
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

/**
 * Fit the local kind through n >= 2 vertices xy (world, m): span k a
 * quintic Hermite in du over [0, h_k], h_k = |P_k+1 - P_k|, matching at
 * both ends the vertex's position, unit tangent T and second derivative
 * kappa J T (J: +90 deg), T and kappa those of the quartic through the
 * vertex's stencil (fsa_spline_local_stencil: five vertices, in their arc
 * length on the circles through three; for n = 3, 4 the circle through
 * three, for n = 2 the chord): C2 in du and in arc length, a line on
 * collinear vertices, a circle's curvature at its vertices within 0.3 %
 * for vertices 0.1 - 0.25 R apart; span k depends on vertices k-2 .. k+3
 * only (docs/model.md §Path).
 * Arc length coordinates: vertices keep_lo .. keep_hi (0 <= keep_lo <=
 * keep_hi < n) get keep_s[0 .. keep_hi - keep_lo] (m, strictly
 * increasing: an earlier plan's coordinates of the same vertices, so that
 * the spans between keep their arc lengths bit for bit), those after are
 * the sums of the span lengths forward from keep_hi, those before the
 * differences backward from keep_lo; with keep_s NULL vertex 0 is at 0.
 * @return FSA_OK; FSA_E_ARG as fsa_spline_fit, for three consecutive
 *         vertices without a circle through them (a reversal: the first and
 *         the third equal, or the middle one outside on the same line), a
 *         bad keep range or non-finite / non-increasing keep_s or
 *         coordinates; FSA_E_CAPACITY as fsa_spline_fit. On an error sp is
 *         not a usable spline.
 * Cost: O(n): per vertex one circle, per span a 5-point Gauss-Legendre
 * length.
 */
fsa_status fsa_spline_fit_local(fsa_spline *sp, fsa_spline_knot *knots, int capacity,
                                const double *xy, int n, int keep_lo, int keep_hi,
                                const double *keep_s);

/** The vertices vertex v's tangent and curvature are estimated from in an
 *  n-vertex local spline: returns the first, *hi the last (v-2 .. v+2,
 *  shifted inside at the ends, for n >= 5; v-1 .. v+1 likewise for n = 3,
 *  4; both for n = 2). Span k reads the stencils of vertices k and k + 1
 *  (and their chord): a new plan's span is an old one's, bit for bit, where
 *  both stencils are the old ones' shifted and hold the same vertices.
 *  O(1). */
int fsa_spline_local_stencil(int v, int n, int *hi);

/** Span k's polynomials in its local parameter du in [0, *h_m]: x(du) =
 *  sum cx[i] du^i, likewise y; returns the degree (3 natural: cx[4] =
 *  cx[5] = 0; 5 local), 0 (nothing written) for a NULL argument or a bad k.
 *  O(1). */
int fsa_spline_span_poly(const fsa_spline *sp, int k, double cx[6], double cy[6], double *h_m);

/** Horizontal arc length (m) from du = 0 to du of a local span's
 *  polynomials (fsa_spline_span_poly's cx, cy of degree 5): the
 *  Gauss-Legendre length fsa_spline_span_length gives, without finding
 *  the coefficients again; 0 for NULL arrays. O(1). */
double fsa_spline_poly_length(const double cx[6], const double cy[6], double du);

/** Position (m) and heading of the horizontal tangent (*psi, rad) at
 *  horizontal arc length s_h_m, clamped to [knots[0].s0_m, length_m].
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
 *  at du is the span's polynomial (fsa_spline_span_poly; natural: the
 *  knot's cubic x[0] + du (x[1] + du (x[2] + du x[3]))). */
double fsa_spline_span_length(const fsa_spline *sp, int k, double du);

#ifdef __cplusplus
}
#endif

#endif /* FSA_SPLINE_H */
