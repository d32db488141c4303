/**
 * @file wheel.h
 * @brief A wheel of finite radius on the heightmap: the centre locus (the
 *        terrain dilated by the wheel), its normal, the true contact point,
 *        and the kinks of the locus (docs/model.md §Wheels).
 *
 * The wheel is a ball of radius r. Its centre above ground-track point
 * p = (x, y) rests at the height of the centre locus
 *
 *   C(p) = max over |q - p| <= r of  z(q) + sqrt(r^2 - |q - p|^2),
 *
 * a grey-scale dilation of the terrain by a hemisphere; the maximiser q is
 * the contact point. By the envelope theorem grad C(p) = grad z(q), so the
 * locus normal at the centre is the terrain normal at the contact, and the
 * contact lies r from the centre along it: centre - r n. That is the
 * geometry both FSA models use (pose.c places the wheel centres on C;
 * planes.c and exact3d.c read the contacts and normals it writes).
 *
 * Why a ball, not a disc in the vertical plane of the heading: the wheel
 * plane of a real tyre rolls with the body, so on a plane (any side slope)
 * its lowest point lies along the ground normal, r from the centre -- the
 * ball's contact exactly; a disc kept in the vertical plane would touch
 * the ground straight below the centre and put the centres r cos(slope)
 * from a side slope instead of r (the CG too low by r (1 - cos), slightly
 * optimistic in roll). Along the path, over features uniform across it
 * (bumps, steps, crests: the ODE validation of fsa-bumpsim), the ball and
 * the disc are the same curve. The ball is rotation-invariant, so the
 * steered front wheel and the rear wheels share one locus that does not
 * depend on the heading. Where they differ -- a feature narrower than the
 * wheel beside its track -- the ball reaches up to r sideways, about the
 * half-width of a real tyre.
 *
 * Kinks: where the terrain is concave with a radius of curvature below r
 * (the toe of a bump, the foot of a step), the ball touches two faces at
 * once and C has a slope kink: a rigid wheel rolling into it takes an
 * impact at any speed, which the quasi-static FSA cannot describe. There
 * the maximiser (the contact) jumps from one face to the other: the query
 * follows the contact's face in 4 steps out to +-reach along x and y
 * (fsa_wheel_kink_reach), and where the face ends under the ball (the
 * ascent from the moved contact slides more than 3 times the step away)
 * or a grid node stands higher than its maximum, bisects for the jump
 * (kink_m below). Near the tie, within about a tenth of a cell, the node
 * search may still take the lower face (the higher one peaking between
 * nodes): the locus is low there by less than the grid's sampling of it.
 * Likewise where the interpolant ripples between nodes (Catmull-Rom
 * overshoots a step's edge by about 1 % of its height), a ripple's peak
 * away from the ascent's basin can be missed: C low by at most that.
 *
 * Cost: a bounded search over the (2k+1)^2 grid nodes, k = ceil(r / cell)
 * <= FSA_WHEEL_MAX_CELLS (reads of stored cells, no interpolation), then a
 * damped Newton ascent of the bicubic dilation from the best node
 * (FSA_WHEEL_MAX_ITER iterations at most, 3 height queries each; 3-6 from
 * a node); with kinks asked for, first a bound on the terrain's second
 * derivatives from node differences around the ball (the (2k+5)^2 nodes
 * within r + reach, 6 reads each): where it proves that no concave spot is
 * tighter than the ball, there is no kink and nothing more is done; else
 * 16 more ascents and node passes (4 directions x 4 steps), 10 more in a
 * direction where one jumps. No heap; stack < 1 KiB.
 */
#ifndef FSA_WHEEL_H
#define FSA_WHEEL_H

#include "fsa/status.h"
#include "fsa/terrain.h"
#include "fsa/vecmath.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest wheel radius in grid cells (the node search's half-width). */
#ifndef FSA_WHEEL_MAX_CELLS
#define FSA_WHEEL_MAX_CELLS 16
#endif

/** Iteration bound of one Newton ascent of the dilation. */
#ifndef FSA_WHEEL_MAX_ITER
#define FSA_WHEEL_MAX_ITER 40
#endif

/** What one query of the centre locus gives. */
typedef struct fsa_wheel_contact {
    double z_m;       /**< C(x, y): the centre's height, m */
    double dzdx, dzdy;/**< grad C (= grad z at the contact) */
    fsa_vec3 normal;  /**< upward unit normal of C = terrain normal at the contact */
    fsa_vec3 contact; /**< the contact point on the terrain, world, m */
    /** Distance (m) from this centre, along +-x or +-y, to the nearest
     *  kink within fsa_wheel_kink_reach (to reach / 4096), where the
     *  contact jumps to a second face; INFINITY where there is none (or
     *  the search was not asked for). */
    double kink_m;
} fsa_wheel_contact;

/**
 * The centre locus of a ball wheel of radius r_m at world (x_m, y_m).
 * r_m = 0 gives the plain height query (contact straight below, kink_m
 * INFINITY). want_kink = 0 skips the second-face search (kink_m INFINITY).
 * @return FSA_OK; FSA_E_UNKNOWN_TERRAIN when a grid node within r, or a
 *         bicubic stencil the ascent needs, is unknown or off the map;
 *         FSA_E_CAPACITY when r_m exceeds FSA_WHEEL_MAX_CELLS cells;
 *         FSA_E_NO_CONVERGENCE when the ascent did not settle to 1e-9 m in
 *         FSA_WHEEL_MAX_ITER steps; FSA_E_ARG for NULL or non-finite input
 *         or r_m < 0.
 */
fsa_status fsa_wheel_locus(const fsa_terrain *t, double r_m, double x_m, double y_m,
                           int want_kink, fsa_wheel_contact *out);

/**
 * fsa_wheel_locus with a hint: near (may be NULL or non-finite: none) is a
 * contact found by a nearby query (the same wheel in the pose solve's last
 * iteration, or the point before on a path). The ascent starts from the
 * highest of the point below the centre, the best node and the hint (which
 * is taken only if higher), so the result is fsa_wheel_locus's wherever
 * the dilation has one maximum, in fewer Newton steps (1-2 instead of
 * 3-6). Errors and cost as fsa_wheel_locus's.
 */
fsa_status fsa_wheel_locus_near(const fsa_terrain *t, double r_m, double x_m, double y_m,
                                int want_kink, const fsa_vec3 *near, fsa_wheel_contact *out);

/** How far (m) from a wheel centre the kink search looks (and so the pose
 *  flags a kink, fsa_pose.kinks): one grid cell, the map's resolution, so
 *  that a path sampled at steps up to two cells flags every kink it
 *  crosses at one point at least, and the points whose finite differences
 *  straddle it at steps up to one cell (r_m is for a future rule; the
 *  result does not depend on it now). */
double fsa_wheel_kink_reach(const fsa_terrain *t, double r_m);

#ifdef __cplusplus
}
#endif

#endif /* FSA_WHEEL_H */
