/**
 * @file planes.h
 * @brief The three planar projections (pitch, roll, yaw) and the exact
 *        reduction of their contact-force limits to half-planes in
 *        (sdd, sd^2) (docs/model.md §Planes, §Half-planes; paper sections III-VI).
 *
 * A planar problem has two contacts with 2-D forces f_i = B_i phi_i, where
 * B_i = [d1_i d2_i] is the contact's force basis in plane coordinates and
 * phi_i its force coordinates. The equations of motion (paper eqs. 17-20,
 * 24-25):
 *     f_1 + f_2 + m g      = m (t sdd + k sd^2)
 *     r_1 x f_1 + r_2 x f_2 = I (w_s sdd + w_ss sd^2)
 * i.e. E phi = U sdd + V sd^2 + Q with E 3x4. Friction sets:
 *  - FSA_FRICTION_CONE: d1 = unit normal, d2 = unit tangent;
 *    phi_1 >= 0, |phi_2| <= mu2 phi_1 (paper eqs. 13-16, 27-30).
 *  - FSA_FRICTION_BOX: d1 = rolling, d2 = lateral direction;
 *    |phi_1| <= mu1 N, |phi_2| <= mu2 N (paper eqs. 21-23, 35-42).
 * Reduction: phi = phi_p(sdd, sd^2) + lambda v with v the null vector of E
 * (signed 3x3 minors); each friction row A_j phi <= b_j becomes
 * alpha_j sdd + beta_j sd^2 + gamma_j + lambda h_j <= 0 and lambda is
 * eliminated exactly by Fourier-Motzkin. A rank-deficient E (relative
 * volume of its rows below FSA_RANK_TOL) is FSA_E_DEGENERATE: the caller
 * must treat the plane as unable to vouch for any motion.
 */
#ifndef FSA_PLANES_H
#define FSA_PLANES_H

#include "fsa/path.h"
#include "fsa/polygon.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Relative volume |v| / (|E_0||E_1||E_2|) below which E counts as rank 2. */
#define FSA_RANK_TOL 1e-9

typedef enum fsa_plane_id {
    FSA_PLANE_PITCH = 0, FSA_PLANE_ROLL = 1, FSA_PLANE_YAW = 2, FSA_PLANES = 3
} fsa_plane_id;

typedef enum fsa_friction { FSA_FRICTION_CONE = 0, FSA_FRICTION_BOX = 1 } fsa_friction;

typedef struct fsa_plane_contact {
    fsa_vec2 r;      /**< offset from the CG, plane coords, m */
    fsa_vec2 d1, d2; /**< force basis (unit vectors, plane coords) */
    double mu1, mu2; /**< cone: mu2 only; box: along d1 and d2 */
    double load_n;   /**< box: normal load N, newton, net of the load
                      *   reserve; unused for a cone */
} fsa_plane_contact;

typedef struct fsa_plane_problem {
    double mass_kg;
    double inertia_kgm2;     /**< about the plane's rotation axis */
    fsa_vec2 t;              /**< projected unit tangent */
    fsa_vec2 k;              /**< projected curvature vector, 1/m */
    fsa_vec2 g;              /**< projected gravity, m/s^2 */
    double w_s, w_ss;        /**< rate about the axis per s (rad/m), rad/m^2 */
    fsa_friction friction;
    fsa_plane_contact contact[2];
    /** The load reserve folded in (docs/model.md §Load reserve): E phi_R,
     *  the wrench of the reserved normal forces phi_R (R_i along each cone
     *  contact's d1), newton (a, b) and newton metre (about the axis),
     *  which the reduction takes off Q. fsa_plane_build fills it once;
     *  zero: no reserve (and for a box, whose loads are net of it). */
    fsa_vec3 q_reserve;
} fsa_plane_problem;

/**
 * An interval box on the right-hand side of E phi = U sdd + V sd^2 + Q:
 * |dV_i| <= dv[i], |dQ_i| <= dq[i] (newton; newton metre for i = 2), the
 * map's uncertainty in curvature, rotation rate and tilt (docs/results.md
 * "Noisy maps"). All zero is the exact problem.
 */
typedef struct fsa_plane_bounds {
    double dv[3]; /**< on V: m dk_a, m dk_b, I dW_ss */
    double dq[3]; /**< on Q: m dg_a, m dg_b, 0 */
} fsa_plane_bounds;

/** Plane name ("pitch", "roll", "yaw"); "none" for any other id, never
 *  NULL. O(1). */
const char *fsa_plane_name(fsa_plane_id id);

/**
 * Project the vehicle at one path point onto plane id (docs/model.md §Planes).
 * Pitch: axes (e_z, e_x), contacts F and the rear-axle midpoint with the
 * normalised mean rear normal, cone mu_x. Roll: axes (e_y, e_z), RL and RR,
 * cone mu_y. Yaw: axes (e_x, e_y), F steered by beta = atan(L W_s.z) and the
 * rear midpoint, box with N = m g_k / 2, g_k = g0 e_z.z.
 * pt's pose and derivatives must be set (pt->status FSA_OK); units as in
 * fsa_path_point, out in SI (forces N, lever arms m).
 * @return FSA_OK; FSA_E_DEGENERATE if a projected normal vanishes (the
 *         terrain normal lies along the plane's axis); FSA_E_ARG for null
 *         input or an id outside 0..FSA_PLANES-1. O(1).
 */
fsa_status fsa_plane_build(const fsa_vehicle *v, const fsa_path_point *pt,
                           fsa_plane_id id, fsa_plane_problem *out);

/**
 * Half-planes a sdd + b sd^2 + c <= 0 of one planar problem, labelled with
 * `label`. At most FSA_PLANE_MAX_HP. Half-planes with (a, b) = 0 are not
 * emitted: if such a row is violated (c > 0), *infeasible is set to 1.
 * @return FSA_OK, FSA_E_DEGENERATE (rank-deficient E), FSA_E_ARG.
 * Cost: O(1): at most 8 rows, 16 pairs.
 */
fsa_status fsa_plane_halfplanes(const fsa_plane_problem *pp, int label,
                                fsa_halfplane *hp, int *n_hp, int *infeasible);

/**
 * Clip p by the half-planes of one planar problem, in the order
 * fsa_plane_halfplanes gives them, without storing them: the route of a
 * total-only FSA (fsa_eval_point_total). eps: on-line tolerance of the
 * clips (fsa_polygon_clip). A degenerate or infeasible plane (a violated
 * row with (a, b) = 0) empties p.
 * @return FSA_OK; FSA_E_DEGENERATE (rank-deficient E, p emptied);
 *         FSA_E_CAPACITY (a clip would exceed FSA_POLY_MAX_VERTS, p
 *         emptied); FSA_E_ARG for null input.
 * Each half-plane is normalised and clipped exactly as a stored one would
 * be (fsa_polygon_clip returns at once when it cuts nothing), so the
 * polygon is the one clipping fsa_plane_halfplanes' output gives.
 * Cost: as fsa_plane_halfplanes plus one clip per half-plane; stack about
 * 0.8 KiB (no half-plane array).
 */
fsa_status fsa_plane_clip(const fsa_plane_problem *pp, int label, double eps, fsa_polygon *p);

/** fsa_plane_halfplanes and fsa_plane_clip holding for every V, Q in the
 *  box b (NULL: exactly those): each row moves by its worst case over the
 *  box (b, c grow by sum |a_i| dv_i, sum |a_i| dq_i, a_i its weights of
 *  the equations of motion), exact because the Fourier-Motzkin multipliers
 *  depend on E alone. Same errors and cost (plus 12 products a row); in a
 *  build with FSA_PLANE_BOUNDS 0 a non-empty box gives FSA_E_CAPACITY
 *  (FSA emptied: never vouched for). */
fsa_status fsa_plane_halfplanes_bounded(const fsa_plane_problem *pp, const fsa_plane_bounds *b,
                                        int label, fsa_halfplane *hp, int *n_hp, int *infeasible);
fsa_status fsa_plane_clip_bounded(const fsa_plane_problem *pp, const fsa_plane_bounds *b, int label,
                                  double eps, fsa_polygon *p);

/**
 * Direct feasibility test of one point (sdd in m/s^2, x = sd^2 in m^2/s^2)
 * of a planar problem, with tolerance tol_n (newton) on the friction rows:
 * solves for the one-parameter family of forces and intersects the lambda
 * intervals. Used by tests as a second route. *feasible: 1 if the point is
 * feasible, 0 if not.
 * @return FSA_OK (*feasible written), FSA_E_ARG (NULL pp or feasible) or
 *         FSA_E_DEGENERATE (a rank-deficient E, as fsa_plane_halfplanes);
 *         *feasible untouched on an error. O(1): at most 8 rows.
 */
fsa_status fsa_plane_point_feasible(const fsa_plane_problem *pp, double sdd, double x,
                                    double tol_n, int *feasible);

#ifdef __cplusplus
}
#endif

#endif /* FSA_PLANES_H */
