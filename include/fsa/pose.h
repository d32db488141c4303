/**
 * @file pose.h
 * @brief Pose on terrain: the three-contact solve of docs/model.md §Pose.
 *
 * Given the CG ground-track point (x, y) and heading psi, find R (body to
 * world) and the CG c so that all three contacts touch the terrain. Fixed
 * point: place the wheels with the current R, read the terrain under them,
 * fit the plane through the three contacts, rebuild R from that plane and
 * psi (e_x = heading projected on the plane), put c at h above the plane,
 * repeat until no contact moves more than tol_m. Bounded by
 * FSA_POSE_MAX_ITER; non-convergence is reported, not hidden. The contact
 * normals are the terrain's at the points of the last height query, within
 * tol_m of the final contacts (that query computes them when the solve
 * expects it to be the last; otherwise three normal queries follow), or
 * within 11 tol_m after a first-order step (fsa_pose_solve_memo).
 * Cost: 3 height queries per iteration (with gradients only in the one
 * expected to be the last); stack < 1 KiB.
 *
 * Finite wheels (vehicle wheel_radius r > 0; docs/model.md §Wheels):
 * the same fixed point places the wheel centres (body offsets raised by
 * r) on the centre locus of fsa/wheel.h, with the CG h - r above their
 * plane; normals are the locus normals (the terrain's at the true
 * contacts) and contact[] holds the true contacts, centre - r normal, so
 * every model reading a pose (planes.c, exact3d.c) uses that geometry.
 * Normal forces are radial and so pass through the centre: their moments
 * are the same taken at the contact; friction acts at the contact. Cost:
 * 3 locus queries per iteration (fsa_wheel_locus, with kinks), no memo
 * and no first-order steps; r = 0 is the point-contact solve, bit for bit.
 */
#ifndef FSA_POSE_H
#define FSA_POSE_H

#include "fsa/terrain.h"
#include "fsa/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fsa_pose {
    fsa_mat3 R;                  /**< body -> world; columns e_x, e_y, e_z */
    fsa_vec3 c;                  /**< CG, world, m */
    fsa_vec3 contact[FSA_WHEELS];/**< contact points, world, m */
    fsa_vec3 normal[FSA_WHEELS]; /**< terrain unit normals at the contacts */
    int iterations;              /**< fixed-point iterations used */
    /** Bit w (1 << FSA_WHEEL_*) set: wheel w's centre lies within
     *  fsa_wheel_kink_reach of a kink of the centre locus (r > 0 only;
     *  fsa/wheel.h): the rigid wheel meets a second face there. */
    int kinks;
} fsa_pose;

/**
 * Solve the pose at ground-track point (x_m, y_m) (world, m) with heading
 * psi_rad (rad, from the x axis, counter-clockwise).
 * tol_m: contact movement (m) that ends the iteration, > 0 (1e-9 is typical).
 * @return FSA_OK; FSA_E_UNKNOWN_TERRAIN if any contact's terrain is unknown;
 *         FSA_E_NO_CONVERGENCE after FSA_POSE_MAX_ITER (pose holds the last
 *         iterate); FSA_E_DEGENERATE if the contact plane is vertical;
 *         FSA_E_ARG for null or non-finite input or tol_m <= 0.
 * Cost: at most FSA_POSE_MAX_ITER iterations of 3 height queries (and one
 * under the CG to start on level ground); a few on smooth terrain. Not timed
 * alone: a warm, memo-backed solve is part of the governor's 0.74 us per
 * point (governor.h).
 */
fsa_status fsa_pose_solve(const fsa_terrain *t, const fsa_vehicle *v,
                          double x_m, double y_m, double psi_rad, double tol_m,
                          fsa_pose *out);

/**
 * fsa_pose_solve started from a guess: the first iterate is the vehicle
 * standing on guess's contact plane (through its front contact, normal its
 * e_z) at the new ground track, instead of level ground. On a path the
 * previous point's pose is a good guess (a step of 0.05-0.25 m apart), so
 * the fixed point needs fewer iterations and no height query under the CG.
 * guess may be NULL (fsa_pose_solve) or out itself; a guess whose plane is
 * not finite or too steep (the vertical case) is ignored. Returns and
 * errors as fsa_pose_solve. Cost: as fsa_pose_solve, minus the iterations
 * the guess saves (about one per pose it was extrapolated from,
 * fsa_pose_extrapolate); stack < 1 KiB.
 */
fsa_status fsa_pose_solve_from(const fsa_terrain *t, const fsa_vehicle *v, double x_m,
                               double y_m, double psi_rad, double tol_m, const fsa_pose *guess,
                               fsa_pose *out);

/**
 * fsa_pose_solve_from with each wheel's terrain reads through memo[w]
 * (fsa_terrain_memo; NULL: none): a caller posing points along a path
 * keeps one memo per wheel from point to point, so a contact that stays
 * in its cell reads no cells again. The memos must be reset whenever the
 * terrain changes.
 * With a memo and a guess, the first iterate is guess's three contacts as
 * they are (fsa_pose_extrapolate's along a path: no placement on the
 * guess's plane; a guess with a non-finite contact falls back to it), and
 * the first iteration also reads the gradients; where it moves no contact
 * more than 10 tol_m, within its cell, the next takes its heights to
 * first order from them instead of querying (fsa_terrain_memo_taylor),
 * when that is provably within tol_m / 100 of the interpolated terrain: a
 * warm start along a path then converges on three height queries instead
 * of six. The stopping rule is unchanged, so the pose is within about
 * tol_m of the fixed point, as fsa_pose_solve_from's is; the normals come
 * from the first iteration's query, within 11 tol_m of the final
 * contacts. Without a guess the solve is fsa_pose_solve_from's, bit for
 * bit.
 * Returns and errors as fsa_pose_solve; the memos keep what the queries
 * read, whatever the result. Cost: as fsa_pose_solve_from; three height
 * queries for a warm start along a path; stack < 1 KiB.
 */
fsa_status fsa_pose_solve_memo(const fsa_terrain *t, fsa_terrain_memo memo[FSA_WHEELS],
                               const fsa_vehicle *v, double x_m, double y_m, double psi_rad,
                               double tol_m, const fsa_pose *guess, fsa_pose *out);

/**
 * A guess for the next pose along a path of equal steps from the n (1..3)
 * poses before it, prev[0] the oldest: their contact planes and contacts
 * extrapolated by the polynomial through them (constant, linear,
 * quadratic), written into out's contact plane (front contact and e_z, all
 * that fsa_pose_solve_from reads of a guess) and its three contacts (what
 * fsa_pose_solve_memo starts from); the rest of out is left as it was.
 * The error falls as step^n along a smooth path, so each pose before
 * saves about one fixed-point iteration. out may be the pose about to be
 * solved (pass it as both guess and out), or one of prev (every pose
 * in prev is read before out is written: the governor extrapolates into
 * the ring slot of the oldest).
 * No status: a NULL prev or out, or n < 1, leaves out as it was; n > 3 is
 * taken as 3 (the three newest poses are not chosen: prev[0..2] are used).
 * The poses in prev are not checked. O(1).
 */
void fsa_pose_extrapolate(const fsa_pose *const prev[], int n, fsa_pose *out);

/**
 * The pose of a vehicle standing on the plane through point p0 with upward
 * unit normal n, CG ground track (x, y), heading psi: a closed form used for
 * exact-input tests and by the solve itself.
 * @return FSA_OK; FSA_E_ARG for NULL or non-finite input; FSA_E_DEGENERATE
 *         for a normal not finite or within 0.01 rad of horizontal
 *         (n.z <= 0.01 |n|: no stance on that plane). O(1), no terrain read.
 * With a wheel radius r > 0 the wheels are balls on that plane: centres r
 * above it along n, contacts on it (the pose of r = 0 to rounding).
 */
fsa_status fsa_pose_on_plane(const fsa_vehicle *v, fsa_vec3 p0, fsa_vec3 n,
                             double x_m, double y_m, double psi_rad,
                             fsa_pose *out);

#ifdef __cplusplus
}
#endif

#endif /* FSA_POSE_H */
