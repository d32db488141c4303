/**
 * @file valid_vehicle.h
 * @brief Internal (not installed API): the per-point evaluations for a
 *        vehicle its caller has validated once, so that the hot path does
 *        not validate it again at every point.
 *
 * The public entry points (fsa_eval_point_total, fsa_model_eval_total,
 * fsa_x3_build*, and fsa_model_x3_problem through them) take a vehicle
 * from anyone and run fsa_vehicle_validate on it at every call (an invalid
 * one: FSA_E_ARG, before anything is computed with it). The governor validates its
 * vehicle once, in fsa_governor_config_check when it is configured, and
 * nothing changes its copy (g->cfg) after; it evaluates hundreds of points
 * an update with that one vehicle. These functions are the public ones'
 * bodies without the validation: for a vehicle with fsa_vehicle_validate(v)
 * == FSA_OK they return the public ones' results bit for bit (an invalid
 * one is the caller's bug: not checked).
 */
#ifndef FSA_INTERNAL_VALID_VEHICLE_H
#define FSA_INTERNAL_VALID_VEHICLE_H

#include "fsa/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** fsa_eval_point_total for a validated v. */
fsa_status fsa_eval_point_total_valid(const fsa_vehicle *v, const fsa_path_point *pt,
                                      const fsa_options *opt, fsa_polygon *total,
                                      int *dsm_plane);

/** fsa_model_eval_total for a validated v. */
fsa_status fsa_model_eval_total_valid(const fsa_vehicle *v, const fsa_path_point *pt,
                                      const fsa_terrain *terrain, const fsa_options *opt,
                                      fsa_x3_work *work, fsa_polygon *total, int *limit,
                                      int *exact);

/** fsa_x3_build for a validated v. */
fsa_status fsa_x3_build_valid(const fsa_vehicle *v, const fsa_path_point *pt, int n_contacts,
                              const fsa_vec3 *contact_w, const fsa_vec3 *normal_w,
                              fsa_x3_problem *out);

/** fsa_x3_build_tricycle for a validated v. */
fsa_status fsa_x3_build_tricycle_valid(const fsa_vehicle *v, const fsa_path_point *pt,
                                       fsa_x3_problem *out);

/** fsa_x3_build_four for a validated v. */
fsa_status fsa_x3_build_four_valid(const fsa_vehicle *v, const fsa_path_point *pt,
                                   const fsa_terrain *terrain, fsa_x3_problem *out);

#ifdef __cplusplus
}
#endif

#endif /* FSA_INTERNAL_VALID_VEHICLE_H */
