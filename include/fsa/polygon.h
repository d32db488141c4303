/**
 * @file polygon.h
 * @brief Convex polygons in the FSA plane (u, x) = (sdd m/s^2, sd^2 m^2/s^2),
 *        cut from a box by half-planes.
 *
 * A half-plane is a*u + b*x + c <= 0. Intersection is successive
 * Sutherland-Hodgman clipping of a convex polygon, O(vertices) per
 * half-plane: parallel, duplicate and redundant half-planes need no special
 * case (a redundant one clips nothing). A vertex within eps of a line counts
 * as on it, so near-coincident vertices are merged; a polygon may end up as a
 * segment or a single point (still non-empty) or with no vertex (empty).
 * Every edge carries the label of the half-plane that made it, so a caller
 * can tell which constraint is active at a vertex.
 * Stack: a few hundred bytes per call.
 */
#ifndef FSA_POLYGON_H
#define FSA_POLYGON_H

#include <math.h>
#include <stddef.h>

#include "fsa/config.h"
#include "fsa/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fsa_halfplane {
    double a, b, c;  /**< a*u + b*x + c <= 0, (a, b) of unit length */
    int label;       /**< caller's tag (the core uses the plane id) */
} fsa_halfplane;

typedef struct fsa_polygon {
    int n;                          /**< vertices, 0 = empty */
    double u[FSA_POLY_MAX_VERTS];   /**< sdd, m/s^2, counter-clockwise */
    double x[FSA_POLY_MAX_VERTS];   /**< sd^2, m^2/s^2 */
    int label[FSA_POLY_MAX_VERTS];  /**< label of edge from vertex i to i+1 */
} fsa_polygon;

/** Label of the bounding box edges. */
#define FSA_LABEL_BOX (-1)

/* The small helpers below are C99 inline definitions, as in vecmath.h:
 * the plane reduction calls them for every half-plane (about 20 per path
 * point), where a call costs more than the arithmetic; polygon.c holds
 * their external definitions. */

/** fsa_halfplane_make with the norm n = sqrt(a^2 + b^2) and its reciprocal
 *  inv = 1 / n already computed by the caller (several rows at once, so
 *  that their square roots and divisions overlap): the same decisions and
 *  the same numbers, returns and errors. O(1), no division. */
inline fsa_status fsa_halfplane_make_normed(double a, double b, double c, double n, double inv,
                                            int label, fsa_halfplane *out)
{
    if (out == NULL || !isfinite(n) || !isfinite(c)) {
        return FSA_E_ARG;
    }
    /* Below this the row says nothing about (u, x) that rounding could not
     * flip; the caller decides from c alone. */
    if (n <= 1e-12 * (1.0 + fabs(c))) {
        return FSA_E_DEGENERATE;
    }
    out->a = a * inv;
    out->b = b * inv;
    out->c = c * inv;
    out->label = label;
    return FSA_OK;
}

/** Normalise (a, b, c) so that |(a, b)| = 1. @return FSA_E_DEGENERATE if
 *  (a, b) is (near) zero: the constraint is then c <= 0, always or never;
 *  FSA_E_ARG for a NULL out or a non-finite row; out is written only on
 *  FSA_OK. O(1): one sqrt, one division. */
inline fsa_status fsa_halfplane_make(double a, double b, double c, int label,
                                     fsa_halfplane *out)
{
    double n = sqrt(a * a + b * b);
    return fsa_halfplane_make_normed(a, b, c, n, 1.0 / n, label, out);
}

/** Signed distance of (u, x) from h's line (> 0 outside), in h's units
 *  (m/s^2 for a normalised h). h is not checked. No errors; O(1). */
inline double fsa_halfplane_side(const fsa_halfplane *h, double u, double x)
{
    return h->a * u + h->b * x + h->c;
}

/** The box u_min <= u <= u_max, x_min <= x <= x_max (counter-clockwise,
 *  every edge FSA_LABEL_BOX); u in m/s^2, x in m^2/s^2. @return FSA_OK;
 *  FSA_E_ARG for a NULL p, non-finite bounds or a minimum above its
 *  maximum (p untouched). O(1). */
fsa_status fsa_polygon_box(fsa_polygon *p, double u_min, double u_max,
                           double x_min, double x_max);

/**
 * Clip convex p in place by one half-plane; eps is the on-line tolerance in
 * the half-plane's (normalised) units. Nothing is written when no vertex
 * lies outside; otherwise only the vertices that move are.
 * @return FSA_OK; FSA_E_CAPACITY (p unchanged) only if the result would
 *         exceed FSA_POLY_MAX_VERTS, i.e. a full polygon losing one vertex
 *         and gaining two; FSA_E_ARG for null input or a bad vertex count.
 * Cost: O(n); stack about 100 bytes.
 */
fsa_status fsa_polygon_clip(fsa_polygon *p, const fsa_halfplane *h, double eps);

/**
 * Clip p in place by hp[0], hp[1], ..., hp[m-1] in order: exactly what m
 * calls of fsa_polygon_clip make, bit for bit (tests/test_geometry.c), and
 * faster where many half-planes cut nothing. For m >= 8 it keeps the
 * bounding box of p's vertices (remade after each clip that cut; shorter
 * batches are clipped without it) and skips a half-plane
 * whose side at the box's outermost corner is <= eps: rounding is monotone,
 * so no vertex's side can then exceed eps and the clip would cut nothing
 * (an exact test, not an estimate; inconclusive boxes fall through to the
 * clip). Stops once p is empty (further clips cut nothing).
 * @param done  (may be NULL) the number of half-planes applied: m, or the
 *        index of the one whose clip failed.
 * @return FSA_OK; the first error of fsa_polygon_clip (p as that clip left
 *         it, i.e. clipped by hp[0..*done)); FSA_E_ARG for a NULL p, a NULL
 *         hp with m > 0, m < 0 or a bad vertex count.
 * Cost: O(vertices) per half-plane that cuts, O(1) per one the box
 * rejects; stack about 430 bytes (Cortex-M7).
 */
fsa_status fsa_polygon_clip_all(fsa_polygon *p, const fsa_halfplane *hp, int m, double eps,
                                int *done);

/**
 * The polygon of m raw rows at once: p = the box u_min <= u <= u_max,
 * x_min <= x <= x_max cut by every row a*u + b*x + c <= eps*|(a, b)|, each
 * row the triple abc[3i .. 3i+2] (any scale) and label[i] its edges' label
 * (label NULL: 0 for every row). Not a sequence of clips but the two
 * envelopes of the rows solved for u: the rows with a > 0 bound u from
 * above by min_i (alpha_i + beta_i x), those with a < 0 from below by a max
 * of the same form, those with a = 0 (or an a*u term under eps/2 over the
 * box) bound x; each envelope is walked in x from its lowest line (the next
 * line is the one whose crossing comes first), and p is where the lower
 * lies below the upper. Every vertex is a crossing of two lines computed
 * from their own coefficients, never interpolated along an edge.
 *
 * Guarantees (tests/test_polygon_rows.c, tests/fuzz/fuzz_rows.c): every
 * vertex finite, in the box and within eps (+ rounding) of every row that
 * is not degenerate; convex and counter-clockwise; each edge on its
 * label's row (or the box). p holds the exact intersection but for one
 * case: a row so nearly parallel to the u axis that its line u(x) would
 * carry more rounding than that (|a| under max(eps/2, S max|x|) |(a, b)| /
 * max|u|, S = 2^26 DBL_EPSILON = 1.5e-8; cos() gives a = 1.8e-16 for a
 * horizontal row) is read as an x bound, its a*u term taken at its worst
 * over the box, and p may lose a sliver up to 2 S max|x| thick along it.
 * Against fsa_polygon_clip_all on the same rows, normalised (whose
 * polygon lies between the exact intersection and the eps-relaxed one):
 * the same set to that sliver and rounding, not the same bytes (other
 * vertex order and rounding). Vertices within 1e-12 (relative) of the one
 * before are merged as the clip merges them; p may be a segment (2
 * vertices), a point (1) or empty (0). A row with |(a, b)| <= 1e-12 (1 +
 * |c|) is the constraint c <= 0 (as fsa_halfplane_make calls it
 * degenerate): with c > 0 p is empty, else the row says nothing; a row
 * beyond 1.3e154 is scaled by 2^-600 first (exact), so that this rule and
 * the arithmetic see a finite |(a, b)|.
 * Vertices counter-clockwise from the lowest-x one with the smallest u;
 * u in m/s^2, x in m^2/s^2, eps >= 0 in the rows' normalised units.
 * @return FSA_OK (p written, possibly empty); FSA_E_ARG for a NULL p, a NULL
 *         abc with m > 0, m < 0, m > FSA_POLY_ROWS_MAX, a bad box (as
 *         fsa_polygon_box) or one with a |bound| beyond 1e100, eps
 *         negative or beyond 1e100 (or NaN), or a non-finite row (p then
 *         untouched: the rows' own magnitude is free); FSA_E_CAPACITY if p
 *         would have more than FSA_POLY_MAX_VERTS vertices, counted with
 *         the merges (p untouched).
 * Cost: O(m h) for h lines on the envelopes (each walk step drops every
 * line it has passed), one square root and one division a row, one
 * division a crossing tried; no clip. On fsa-bench's rows of the governor's
 * planes (24 a point, 5.1 vertices) about 3.4 k x86 instructions a point,
 * 0.70 x the row-by-row clip's (docs/results.md §10.5). Stack: about 48
 * bytes a row of FSA_POLY_ROWS_MAX (3.1 KiB at 64, x86-64 gcc -O3).
 */
fsa_status fsa_polygon_from_rows(fsa_polygon *p, double u_min, double u_max, double x_min,
                                 double x_max, const double *abc, const int *label, int m,
                                 double eps);

/** The slice at rest of p: where p's lowest vertex lies at sd^2 <= 1e-9
 *  (p holds sd^2 = 0), its u-range there, m/s^2; 1 and [*u_lo, *u_hi],
 *  else 0 (also for NULL arguments or fewer than 3 vertices; outputs then
 *  untouched). O(vertices). */
int fsa_polygon_floor(const fsa_polygon *p, double *u_lo, double *u_hi);

/**
 * Clip convex p in place to the states whose sdd, held constant over the
 * next d_m metres of path, lands inside convex polygon ahead (counter-
 * clockwise, FSA plane): with x_ahead = x + 2 d_m u (the segment dynamics
 * of docs/model.md §Governor), every row a*u + b*x + c <= 0 of ahead
 * becomes (a + 2 b d_m) u + b x + c <= 0 on p (docs/model.md
 * §Hold-robust FSA). The rows are ahead's edges from its vertices (a segment: its line
 * and end caps; a point: its four bounds), each clipped with
 * fsa_polygon_clip at tolerance eps (normalised units). An empty ahead
 * empties p. d_m = 0 clips p by ahead itself.
 * reached = 1: a state that stops before ahead (x_ahead < 0) need not
 * hold there. Where ahead holds sd^2 = 0 (its lowest vertex at sd^2 <=
 * 1e-9) its lower edges are replaced by its slice there, ua <= u <= ub:
 * for u in that slice ahead's lower boundary is sd^2 = 0, so a state that
 * arrives (x_ahead >= 0) with u there is inside ahead exactly when its
 * upper edges hold, and one that stops before it is not cut. The cut is
 * then inside the exact set {x_ahead < 0 or (u, x_ahead) in ahead} and
 * loses the sdd ahead allows only at speed (outside [ua, ub]). Ahead
 * without such a floor (or of 1 or 2 vertices) takes every row.
 * reached = 0: every row (a state must arrive: x_ahead >= 0).
 * @return FSA_OK; FSA_E_ARG for a NULL p or ahead, a bad vertex count, or
 *         d_m not finite and >= 0; FSA_E_CAPACITY as fsa_polygon_clip (p
 *         clipped by the rows before). Cost: O(rows x vertices), rows =
 *         ahead's vertices (+ 2 with reached; 4 for a segment or point);
 *         stack about 150 bytes.
 */
fsa_status fsa_polygon_clip_held(fsa_polygon *p, const fsa_polygon *ahead, double d_m,
                                 int reached, double eps);

/** Two more rows for fsa_polygon_rows_x_range: lo <= x + slope u <= hi,
 *  i.e. (slope, 1, -hi) and (-slope, -1, lo), relaxed by eps as the others
 *  (eps sqrt(1 + slope^2) in x + slope u). A controllable-set step's band
 *  x_{k+1} = x + 2 ds u in K_{k+1}: slope = 2 ds. */
typedef struct fsa_rows_band {
    double slope; /**< (m^2/s^2) per (m/s^2) */
    double lo, hi; /**< m^2/s^2 */
} fsa_rows_band;

/**
 * The x range of the polygon fsa_polygon_from_rows(p, u_min, u_max, x_min,
 * x_max, abc, NULL, m, eps) would build (with band's two rows after abc's,
 * if band is not NULL), without building it: where the least of the rows'
 * upper lines u(x) lies at or above the greatest of their lower ones (the
 * same rows, relaxed by eps, the same x bounds and steep rows, the same
 * degenerate ones). The ends come from Newton's steps on that concave,
 * piecewise-linear gap, inward from the x bounds or from a guess: each
 * step lands on the root of a line that supports the gap, which is at or
 * before the range's end, so they are monotone and pass a breakpoint
 * each. What a controllable-set step needs of a point's rows
 * (fsa_reach_profile_rows: the band is K_{k+1}).
 * @param band  NULL, or two more rows (at most FSA_POLY_ROWS_MAX - 2 in
 *        abc then).
 * @param x_lo, x_hi  on entry a guess of each end (a neighbouring point's;
 *        NaN or outside the x bounds: none), which changes the steps
 *        taken and the ends only within rounding; on return the range,
 *        m^2/s^2, *x_lo > *x_hi (1, 0) if empty. Within rounding of the x extent of the polygon
 *        fsa_polygon_from_rows builds (tests/test_polygon_rows.c).
 * @return FSA_OK; FSA_E_ARG as fsa_polygon_from_rows (a NULL output
 *         instead of a NULL p; a non-finite band; outputs then untouched).
 * Cost: O(m) to sort the rows into lines (one square root and one
 * division a row) plus O(m) a Newton step, a few steps an end (at most
 * 2 m + 9); no polygon. On fsa-bench's TOPP-RA cases of 24 rows a point
 * about 2.7 k x86 instructions with the band, 0.73 x fsa_polygon_from_rows
 * and the pass's step over its polygon (docs/results.md §10.8). Stack:
 * about 24 bytes a row of FSA_POLY_ROWS_MAX (1.6 KiB at 64).
 */
fsa_status fsa_polygon_rows_x_range(double u_min, double u_max, double x_min, double x_max,
                                    const double *abc, int m, double eps,
                                    const fsa_rows_band *band, double *x_lo, double *x_hi);

/** 1 if some vertex of p lies more than eps outside h: exactly when
 *  fsa_polygon_clip(p, h, eps) would cut anything (the same test). p and h
 *  are not checked. No errors; O(vertices). */
inline int fsa_polygon_cuts(const fsa_polygon *p, const fsa_halfplane *h, double eps)
{
    int i;
    /* Two vertices a step: most calls scan every vertex (nothing cut). */
    for (i = 0; i + 1 < p->n; i += 2) {
        if (fsa_halfplane_side(h, p->u[i], p->x[i]) > eps ||
            fsa_halfplane_side(h, p->u[i + 1], p->x[i + 1]) > eps) {
            return 1;
        }
    }
    return i < p->n && fsa_halfplane_side(h, p->u[i], p->x[i]) > eps;
}

/** 1 if every vertex of p satisfies a*u + b*x + c <= 0 (any scale of
 *  (a, b, c); vacuously for an empty p): a clip by it would cut nothing,
 *  tested without normalising it. A NULL p counts as empty. No errors;
 *  O(vertices). */
int fsa_polygon_inside(const fsa_polygon *p, double a, double b, double c);

/** Largest x over the polygon (m^2/s^2); returns 0 for an empty or NULL one
 *  (*found = 0, *vertex = -1). found and vertex may be NULL. O(vertices). */
double fsa_polygon_max_x(const fsa_polygon *p, int *found, int *vertex);

/**
 * The u-range of the polygon on the horizontal line x = x0; eps: on-line
 * tolerance, in x units.
 * @return 1 and [*u_lo, *u_hi] if the line meets the polygon, else 0 (also
 *         for a NULL or empty p or a NULL output; outputs then untouched).
 *         O(vertices).
 */
int fsa_polygon_u_range_at(const fsa_polygon *p, double x0, double eps,
                           double *u_lo, double *u_hi);

/**
 * The x-range of the polygon on the vertical line u = u0; eps: on-line
 * tolerance, in u units.
 * @return 1 and [*x_lo, *x_hi] if the line meets the polygon, else 0 (also
 *         for a NULL or empty p or a NULL output; outputs then untouched).
 *         O(vertices).
 */
int fsa_polygon_x_range_at(const fsa_polygon *p, double u0, double eps,
                           double *x_lo, double *x_hi);

/** 1 if (u, x) is inside p or within eps of its boundary; 0 otherwise and
 *  for a NULL or empty p. O(vertices). */
int fsa_polygon_contains(const fsa_polygon *p, double u, double x, double eps);

/**
 * Reduce p to at most max_verts (>= 3) vertices by repeatedly dropping the
 * vertex whose removal loses the least area: the result is a convex subset
 * of p (an inner, hence conservative, approximation). A NULL p or
 * max_verts < 3 does nothing. No errors. O(n^2) for n vertices (n <=
 * FSA_POLY_MAX_VERTS).
 */
void fsa_polygon_reduce(fsa_polygon *p, int max_verts);

/** Signed area (> 0 for counter-clockwise), (m/s^2)(m^2/s^2); 0 for a NULL
 *  or empty p. O(vertices). */
double fsa_polygon_area(const fsa_polygon *p);

#ifdef __cplusplus
}
#endif

#endif /* FSA_POLYGON_H */
