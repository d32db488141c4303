/**
 * @file path.h
 * @brief Path geometry: resampling the spline through the ground track
 *        (fsa/spline.h), poses, and the differential geometry the planes
 *        need (docs/model.md §Path).
 *
 * 1. fsa_spline_fit (spline.h): natural C2 cubic spline x(u), y(u) through
 *    the polyline vertices, u = cumulative chord length.
 * 2. fsa_path_sample: points every step_m of *horizontal* arc length (the
 *    spline's, integrated by 5-point Gauss-Legendre per span), heading =
 *    the spline's horizontal tangent.
 * 3. fsa_path_solve_poses: the three-contact pose at every point (warm
 *    started from its predecessor).
 * 4. fsa_path_differentiate: s = 3-D arc length of the CG polyline; then,
 *    with three-point finite differences on the non-uniform s grid (central
 *    inside, one-sided second order at the ends; O(ds^2) error for smooth
 *    paths): t = dc/ds (renormalised), k = d2c/ds2, W_s = vee(R^T dR/ds)
 *    (skew part, docs/model.md §Frames), W_ss = dW_s/ds. A point whose stencil
 *    touches a point without a pose gets FSA_E_NO_NEIGHBOUR (its pose stays
 *    valid, its derivatives do not).
 * Cost: O(n) in points. Stack < 2 KiB.
 */
#ifndef FSA_PATH_H
#define FSA_PATH_H

#include "fsa/pose.h"
#include "fsa/spline.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Geometry of one path point: everything the planes need. */
typedef struct fsa_path_point {
    double x_m, y_m, psi_rad; /**< ground track and heading */
    double s_m;               /**< 3-D arc length of the CG path from point 0 */
    fsa_pose pose;
    fsa_vec3 t;               /**< unit tangent dc/ds, world */
    fsa_vec3 k;               /**< curvature vector d2c/ds2, world, 1/m */
    fsa_vec3 w_s;             /**< body angular rate per unit s, body, rad/m */
    fsa_vec3 w_ss;            /**< dW_s/ds, body, rad/m^2 */
    fsa_status status;        /**< FSA_OK when all of the above is valid */
} fsa_path_point;

/**
 * Sample the spline every step_m (> 0) of horizontal arc length, starting at
 * its start (0; a local spline's carried start, spline.h) and including
 * the end point (s_m: the spline's arc length coordinate). Fills x_m, y_m, psi_rad; status is set to
 * FSA_E_ARG until poses are solved.
 * @return FSA_OK; FSA_E_ARG for NULL sp, pts or n_out, an unfitted sp, or
 *         step_m not finite and > 0; FSA_E_CAPACITY if more than capacity points would
 *         be needed (none are written past capacity).
 * Cost: O(points), each point one arc-length inversion on its span (a few
 * Newton steps on the Gauss-Legendre length) and one fsa_spline_eval.
 */
fsa_status fsa_path_sample(const fsa_spline *sp, double step_m,
                           fsa_path_point *pts, int capacity, int *n_out);

/** Solve the pose of every point (status per point) to 1e-10 m, each
 *  started from the previous point's pose when that one succeeded
 *  (fsa_pose_solve_from). Returns FSA_OK even if some points fail (each
 *  point's status says why: fsa_pose_solve's codes); *n_ok counts the
 *  successes (may be NULL); FSA_E_ARG for a NULL t, v or pts, or n < 0.
 *  Cost: n pose solves, each warm started. */
fsa_status fsa_path_solve_poses(const fsa_terrain *t, const fsa_vehicle *v,
                                fsa_path_point *pts, int n, int *n_ok);

/**
 * Derivatives of point `at` (which must be p0, p1 or p2, with its s_m
 * set) from the three-point stencil p0, p1, p2 of increasing s_m: the
 * building block of fsa_path_differentiate, for callers that stream points.
 * @return FSA_OK (at->t, k, w_s, w_ss set); FSA_E_ARG for a NULL pointer;
 *         FSA_E_DEGENERATE if the s_m are not strictly increasing. O(1).
 */
fsa_status fsa_path_differentiate_at(const fsa_path_point *p0, const fsa_path_point *p1,
                                     const fsa_path_point *p2, fsa_path_point *at);

/** Arc length and derivatives (see file comment). n >= 3. Points without a
 *  pose keep their status; a point whose stencil lacks a pose gets
 *  FSA_E_NO_NEIGHBOUR in its status.
 *  @return FSA_OK (per-point verdicts in pts[].status); FSA_E_ARG for a NULL
 *          pts or n < 3. O(n). */
fsa_status fsa_path_differentiate(fsa_path_point *pts, int n);

#ifdef __cplusplus
}
#endif

#endif /* FSA_PATH_H */
