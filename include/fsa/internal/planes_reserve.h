/**
 * @file planes_reserve.h
 * @brief The vehicle's load reserve folded into a plane's problem
 *        (docs/model.md §Load reserve), for src/planes.c only.
 *
 * A unit of its own (src/planes_reserve.c): fsa_plane_build hands a
 * vehicle with a reserve over to it, so the compiler cannot merge its
 * work into the build without one (merged, the reserve's few lines cost
 * the default path's plane build 17 instructions a call in saved
 * registers: 2.8 M x86 instructions over the bundled drive).
 */
#ifndef FSA_INTERNAL_PLANES_RESERVE_H
#define FSA_INTERNAL_PLANES_RESERVE_H

#include "fsa/planes.h"

/* Column of E for contact c's force-basis vector d (docs/model.md
 * §Planes): d with its moment r x d (2-D cross, the moment about the
 * plane's axis). */
static inline fsa_vec3 fsa_plane_e_column(const fsa_plane_contact *c, fsa_vec2 d)
{
    return fsa_v3(d.a, d.b, fsa_v2_cross(c->r, d));
}

/* fsa_plane_build's problem without the load reserve (q_reserve zero,
 * the boxes' full loads), arguments checked: src/planes.c. */
fsa_status fsa_plane_build_plain(const fsa_vehicle *v, const fsa_path_point *pt,
                                 fsa_plane_id id, fsa_plane_problem *out);

/* fsa_plane_build for a vehicle with load_reserve > 0, arguments
 * checked: the plain problem with the reserve folded in. Same errors;
 * O(1). */
fsa_status fsa_plane_build_reserved(const fsa_vehicle *v, const fsa_path_point *pt,
                                    fsa_plane_id id, fsa_plane_problem *out);

#endif /* FSA_INTERNAL_PLANES_RESERVE_H */
