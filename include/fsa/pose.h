/**
 * @file pose.h
 * @brief Pose on terrain: the three-contact solve of MODEL.md "Vehicle".
 *
 * Given the CG ground-track point (x, y) and heading psi, find R (body to
 * world) and the CG c so that all three contacts touch the terrain. Fixed
 * point: place the wheels with the current R, read the terrain under them,
 * fit the plane through the three contacts, rebuild R from that plane and
 * psi (e_x = heading projected on the plane), put c at h above the plane,
 * repeat until no contact moves more than tol_m. Bounded by
 * FSA_POSE_MAX_ITER; non-convergence is reported, not hidden.
 * Cost: 3 terrain queries per iteration; stack < 1 KiB.
 */
#ifndef FSA_POSE_H
#define FSA_POSE_H

#include "fsa/terrain.h"
#include "fsa/vehicle.h"

typedef struct fsa_pose {
    fsa_mat3 R;                  /**< body -> world; columns e_x, e_y, e_z */
    fsa_vec3 c;                  /**< CG, world, m */
    fsa_vec3 contact[FSA_WHEELS];/**< contact points, world, m */
    fsa_vec3 normal[FSA_WHEELS]; /**< terrain unit normals at the contacts */
    int iterations;              /**< fixed-point iterations used */
} fsa_pose;

/**
 * Solve the pose at ground-track point (x_m, y_m) with heading psi_rad.
 * tol_m: contact movement (m) that ends the iteration, > 0 (1e-9 is typical).
 * @return FSA_OK; FSA_E_UNKNOWN_TERRAIN if any contact's terrain is unknown;
 *         FSA_E_NO_CONVERGENCE after FSA_POSE_MAX_ITER (pose holds the last
 *         iterate); FSA_E_DEGENERATE if the contact plane is vertical;
 *         FSA_E_ARG for null or non-finite input.
 */
fsa_status fsa_pose_solve(const fsa_terrain *t, const fsa_vehicle *v,
                          double x_m, double y_m, double psi_rad, double tol_m,
                          fsa_pose *out);

/**
 * The pose of a vehicle standing on the plane through point p0 with upward
 * unit normal n, CG ground track (x, y), heading psi: a closed form used for
 * exact-input tests and by the solve itself.
 */
fsa_status fsa_pose_on_plane(const fsa_vehicle *v, fsa_vec3 p0, fsa_vec3 n,
                             double x_m, double y_m, double psi_rad,
                             fsa_pose *out);

#endif /* FSA_POSE_H */
