/**
 * @file model.h
 * @brief One path point's total FSA under the vehicle's model choice
 *        (fsa_vehicle.model, vehicle.h): the paper's quasi-3D planes
 *        (fsa.h) or the exact 3-D rigid-body model (exact3d.h).
 *
 * The governor and the tools call this, so a vehicle analysed with the
 * exact model is analysed with it everywhere. Both models give the FSA as a
 * convex polygon in (sdd m/s^2, sd^2 m^2/s^2) inside the same box
 * |sdd| <= sdd_box, 0 <= sd^2 <= v_max^2; the margins follow from it by
 * fsa_margins_of (fsa.h), the same rules for both.
 *
 * Exact model, how the options are set: sides, pyramid and gyroscopic from
 * the vehicle's model, sdd_box from fsa_options, the rest
 * fsa_x3_options_default (tol 1e-6, max_lp 4 + 2 FSA_X3_MAX_VERTS).
 * Contacts: the tricycle's are the pose's three (fsa_pose_solve); the
 * four-wheeler's are placed by fsa_x3_wheels4 on the terrain (which the
 * exact four-wheel model therefore needs).
 *
 * No heap, no globals; the exact model's workspace is the caller's.
 */
#ifndef FSA_MODEL_H
#define FSA_MODEL_H

#include "fsa/exact3d.h"
#include "fsa/fsa.h"
#include "fsa/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Limit label of the exact model: what dsm_limit (and the governor's
 *  binding_plane, the LCM status) say when the exact model binds; a plane
 *  id FSA_PLANE_* means the quasi-3D plane. */
#define FSA_LIMIT_EXACT3D FSA_X3_LABEL

/** The exact model's options for vehicle v (the rules above); opt NULL:
 *  the default sdd box. v must be valid and is not checked (NULL is the
 *  caller's bug). No errors; O(1). */
fsa_x3_options fsa_model_x3_options(const fsa_vehicle *v, const fsa_options *opt);

/**
 * The exact problem of pt for v's contact set: the tricycle
 * (fsa_x3_build_tricycle) or four wheels on terrain (fsa_x3_build_four;
 * terrain NULL: on the pose's plane).
 * @return as those functions: FSA_OK, FSA_E_ARG (also for a NULL v),
 *         FSA_E_UNKNOWN_TERRAIN. O(1) (four height queries for the
 *         four-wheeler on terrain).
 */
fsa_status fsa_model_x3_problem(const fsa_vehicle *v, const fsa_path_point *pt,
                                const fsa_terrain *terrain, fsa_x3_problem *out);

/**
 * The total FSA of pt under v->model.
 * @param terrain  the map (the exact four-wheel model places its wheels on
 *                 it; otherwise unused, may be NULL)
 * @param opt      NULL: fsa_options_default
 * @param work     the exact model's workspace (may be NULL for QUASI3D)
 * @param total    out: the FSA, n = 0 if empty (also on any error)
 * @param limit    out (may be NULL): what bounds the highest vertex: a
 *                 plane (QUASI3D), FSA_LIMIT_EXACT3D, or FSA_LIMIT_NONE
 *                 (the v_max box)
 * @param exact    out (may be NULL): 1, or 0 when the exact model stopped
 *                 at its LP budget or vertex capacity before converging:
 *                 total is then its inner polygon, inside the true FSA
 *                 (conservative) within fsa_x3_result.gap
 * @return FSA_OK (the FSA may be empty); QUASI3D: as fsa_eval_point_total;
 *         EXACT3D: as fsa_x3_eval, and FSA_E_UNKNOWN_TERRAIN when a wheel
 *         of the four-wheeler is on unknown terrain; FSA_E_ARG also for a
 *         NULL work with EXACT3D. On any error total is emptied: never
 *         vouch for such a point.
 * Cost (fsa-bench medians, README "Figures and sizes"): QUASI3D 0.53 us;
 * EXACT3D tricycle circumscribed-4 / inscribed-8 4.7 / 8.9 us, four wheels
 * 7.4 / 16.5 us (5.9 - 12.3 LPs); stack about 1.1 KiB (QUASI3D) / 1.7 KiB
 * (EXACT3D, with its fsa_x3_result).
 */
fsa_status fsa_model_eval_total(const fsa_vehicle *v, const fsa_path_point *pt,
                                const fsa_terrain *terrain, const fsa_options *opt,
                                fsa_x3_work *work, fsa_polygon *total, int *limit, int *exact);

#ifdef __cplusplus
}
#endif

#endif /* FSA_MODEL_H */
