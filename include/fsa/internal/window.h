/**
 * @file window.h
 * @brief The look-ahead window's ground track: points at a fixed step ahead
 *        of the vehicle, along a planned path or the current arc.
 *
 * With a planned path (a spline, see path.h) the window starts at the
 * path point nearest the vehicle and follows the spline; it ends at the
 * horizon or the path's end, whichever comes first. Without one it
 * extrapolates the current arc: curvature = yaw rate / speed, clamped to
 * |curvature| <= FSA_WINDOW_MAX_CURVATURE, and straight when the speed is
 * below FSA_WINDOW_MIN_ARC_SPEED (yaw rate / speed means nothing there).
 * Cost: O(points) (+ O(spline spans) for the nearest-point search).
 */
#ifndef FSA_WINDOW_H
#define FSA_WINDOW_H

#include <stdint.h>
#include "fsa/config.h"
#include "fsa/path.h"

#ifdef __cplusplus
extern "C" {
#endif

/* FSA_WINDOW_MAX_POINTS (the bound of every window buffer): config.h. */
/** Tightest arc followed without a plan, 1/m (a 2 m radius). */
#define FSA_WINDOW_MAX_CURVATURE 0.5
/** Below this speed (m/s) the arc is taken straight. */
#define FSA_WINDOW_MIN_ARC_SPEED 0.5

/* fsa_vehicle_state: vehicle.h. */

/** Where window point k lies: set up once per update, then queried per k
 *  (streamed, so no per-point buffer is needed). */
typedef struct fsa_track {
    const fsa_spline *plan; /**< NULL: follow the arc */
    double s0_m;            /**< plan: arc length of the start point */
    /** Start point (point 0), m, and heading there, rad: the vehicle's on
     *  the arc; with a plan its point at s0_m (fsa_spline_eval, once) */
    double x0_m, y0_m, psi0_rad;
    double curvature;       /**< arc: curvature, 1/m (0 with a plan) */
    double cos0, sin0;      /**< arc: cos and sin of psi0_rad (once, not per point); 0 with a plan */
    double step_m;          /**< horizontal spacing, m */
    int n;                  /**< points in the window */
} fsa_track;

/**
 * Set up the track from the vehicle state: n = floor(horizon/step) + 1
 * points (fewer if the plan ends first, then the last is the plan's end),
 * at most max_points (<= FSA_WINDOW_MAX_POINTS). plan may be NULL. step_m
 * and horizon_m: horizontal arc length, m.
 * @return FSA_OK; FSA_E_ARG for a NULL tr or st, non-finite state, step or
 *         horizon not finite and > 0, max_points outside
 *         2..FSA_WINDOW_MAX_POINTS, or a plan the spline cannot evaluate
 *         (fsa_spline_eval) at its point nearest the vehicle.
 * Cost: O(1) on the arc; with a plan, fsa_spline_nearest (O(spans)) and
 * one fsa_spline_eval (the start point, x0_m y0_m psi0_rad).
 */
fsa_status fsa_track_init(fsa_track *tr, const fsa_vehicle_state *st, const fsa_spline *plan,
                          double step_m, double horizon_m, int max_points);

/** Ground track (m) and heading (rad) of point k (0 <= k < n) and its
 *  horizontal distance from the start, m (dist_m may be NULL); point 0 of
 *  a plan is the one fsa_track_init evaluated.
 *  @return FSA_OK; FSA_E_ARG for a NULL tr or output, k outside 0 .. n-1,
 *          or a plan the spline cannot evaluate (fsa_spline_eval). O(log
 *          knots) with a plan (O(1) at k = 0), O(1) on the arc. */
fsa_status fsa_track_point(const fsa_track *tr, int k, double *x_m, double *y_m, double *psi_rad,
                           double *dist_m);

/**
 * The track's lattice: node j at horizontal arc length j * step_m from the
 * plan's origin (its start; a local plan's may lie before it, an earlier
 * plan's, fsa_spline_fit_local; its first node then at its start,
 * fsa_plan_begin_node) (the last node, j_end, at the plan's end, where the lattice
 * would put a node within FSA_LATTICE_GAP * step_m of it or past it), or
 * from the vehicle along the arc. Nodes of a plan stay where they are
 * from one update to the next (what lets the governor keep their FSAs).
 * Window: the vehicle's own point (fsa_track_point k = 0), then nodes
 * *j1 .. *j_last: *j1 the first more than FSA_LATTICE_GAP * step_m ahead
 * of the vehicle, *j_last the last within horizon_m of it, at most
 * max_points - 1 of them (none when *j1 > *j_last).
 * @return FSA_OK; FSA_E_ARG for a NULL argument, horizon_m <= 0 or
 *         max_points < 2. O(1).
 */
fsa_status fsa_track_nodes(const fsa_track *tr, double horizon_m, int max_points, int32_t *j1,
                           int32_t *j_last, int32_t *j_end);

/** Spacing kept between the vehicle's point and the first node, and
 *  between the plan's end and the node before it, in steps. */
#define FSA_LATTICE_GAP 0.1

/** Ground track (m), heading (rad) and horizontal arc length from the
 *  lattice origin (m) of lattice node j (0 <= j, <= j_end with a plan).
 *  @return FSA_OK; FSA_E_ARG for a NULL argument or j out of range; as
 *          fsa_spline_eval. O(log knots) with a plan, O(1) on the arc. */
fsa_status fsa_track_node(const fsa_track *tr, int32_t j, double *x_m, double *y_m,
                          double *psi_rad, double *s_m);

/** A plan's first lattice node: 0 where its start coordinate
 *  (knots[0].s0_m) is 0 (always the natural kind), else the last node
 *  within FSA_LATTICE_GAP * step_m past the start or before it, placed at
 *  the start (fsa_track_node); nodes before it are off the plan. 0 for a
 *  NULL or unfitted spline or a step not > 0. O(1). */
int32_t fsa_plan_begin_node(const fsa_spline *sp, double step_m);

/** A plan's last lattice node, j_end of fsa_track_nodes (1 for a NULL or
 *  unfitted spline or a step not > 0). O(1). */
int32_t fsa_plan_end_node(const fsa_spline *sp, double step_m);

/** Horizontal arc length of the plan point nearest (x, y), m; 0 for a NULL
 *  or unfitted spline. O(spans) knot tests; per span near enough 9 samples
 *  of its cubic, and for those that can still win 40 golden-section steps
 *  in its parameter and one arc length. */
double fsa_spline_nearest(const fsa_spline *sp, double x_m, double y_m);

#ifdef __cplusplus
}
#endif

#endif /* FSA_WINDOW_H */
