/**
 * @file exact3d.h
 * @brief The exact 3-D FSA of the rigid vehicle: the six Newton-Euler
 *        equations with every contact's 3-D force, friction pyramids, and
 *        the projection onto (sdd, sd^2) by iterative projection (Bretl &
 *        Lall, "Testing static equilibrium for legged robots", IEEE T-RO
 *        24(4), 2008).
 *
 * Why: the paper's quasi-3D decoupling (fsa.h) is optimistic. A tricycle
 * tips about the edge from the front wheel to the outer rear wheel, not
 * about the rear track, and its 4-sided friction pyramid contains the
 * elliptic cone. This model keeps the three (or four) contacts together.
 *
 * Model (body frame, docs/model.md §Frames; every vector below is
 * in body coordinates, origin at the CG). Unknowns: u = sdd, x = sd^2 and
 * the force f_i of every contact i:
 *     sum_i f_i + m g            = m (t u + k x)                       (3)
 *     sum_i r_i x f_i            = I (W_s u + W_ss x) [+ x W_s x I W_s] (3)
 * with t = R^T dc/ds, k = R^T d2c/ds2, g = R^T (0, 0, -g0), r_i = R^T
 * (p_i - c), I = diag(Ixx, Iyy, Izz), W_s, W_ss as in fsa_path_point. The
 * bracket is the gyroscopic term w x I w with w = W_s sd (Euler's
 * equations; docs/model.md and the paper neglect it): linear in x, included
 * when fsa_x3_options.gyroscopic is 1.
 *
 * Friction at contact i: l_i = the body x axis projected on the contact's
 * tangent plane (normalised), w_i = n_i x l_i; with N = f.n_i,
 * F_l = f.l_i, F_w = f.w_i the elliptic cone is
 * (F_l / mu_x)^2 + (F_w / mu_y)^2 <= N^2. It is replaced by the pyramid
 * over the affine image of a regular `sides`-gon:
 *  - FSA_X3_CIRCUMSCRIBED: faces cos(th_j) F_l/mu_x + sin(th_j) F_w/mu_y
 *    <= N, th_j = 2 pi j / sides: contains the cone (sides = 4 is the
 *    paper's |F_l| <= mu_x N, |F_w| <= mu_y N). Optimistic.
 *  - FSA_X3_INSCRIBED: vertices on the cone at th_j: inside the cone
 *    (sides = 4: |F_l|/mu_x + |F_w|/mu_y <= N). Conservative: the FSA is a
 *    subset of the cone's, within a factor cos(pi/sides) of friction.
 * With these angles inscribed-4 is inside inscribed-8, which is inside the
 * cone, inside circumscribed-8, inside circumscribed-4. N >= 0 holds by
 * construction. The pyramid is written by its edge rays:
 * f_i = sum_k lambda_ik (n_i + rho (mu_x cos(ph_k) l_i + mu_y sin(ph_k) w_i)),
 * lambda_ik >= 0 (ph_k = th_k + pi/sides, rho = 1/cos(pi/sides) when
 * circumscribed; ph_k = th_k, rho = 1 when inscribed), so mu = 0 needs no
 * special case and the LP has 6 equality rows only.
 *
 * FSA: the projection of that polytope onto (u, x), intersected with the
 * box |u| <= sdd_box, 0 <= x <= v_max^2 (bounds of the LP variables).
 * Iterative projection (Bretl & Lall, section IV): one LP max d.(u, x) per
 * direction d, warm started from the previous direction's basis
 * (fsa_lp_reoptimize). The inner polygon is the convex hull of the support
 * points found; the outer one the intersection of their supporting
 * half-planes. Each round takes an edge of the inner polygon whose gap
 * (the distance from the edge to the outer vertex over it) exceeds tol
 * and asks the LP in the edge's outward normal: it returns either a new
 * vertex or proof that the edge is an edge of the FSA. Bretl & Lall take
 * the widest edge; here the edges are taken counter-clockwise round the
 * polygon (a new vertex's first edge next), so every LP starts from the
 * basis of an end of its edge: 30 % fewer pivots on rough terrain for the
 * same polygon; from 12 vertices on, widest first, so
 * that an FSA of more vertices than the capacity ends with its largest
 * gaps closed. One strengthening:
 * each support point carries the whole arc of directions its optimal
 * basis stays optimal for (fsa_lp_objective_arc, objective sensitivity),
 * not just the direction asked, so the outer polygon is tighter and an
 * edge whose end vertices' arcs meet is proven without an LP: a polygon
 * of V vertices typically costs V + 1 or 2 LPs instead of 2 V + 4. The
 * FSA is a polygon with finitely many vertices, so this ends, exactly; it
 * stops at gap <= tol, at max_lp LPs, or at FSA_X3_MAX_VERTS vertices
 * (converged = 0: about 1 % of random four-contact 8-sided problems have
 * more). The result is the inner polygon: every vertex is a feasible LP
 * point (up to the LP's 1e-9 tolerance), so it never claims motion the
 * model does not allow; a vertex lying on the segment between its
 * neighbours is dropped. The constraints are the same for every direction,
 * so the first LP's phase 1 decides emptiness: infeasible there is the
 * empty FSA.
 *
 * Units: SI (m, kg, s, N); u in m/s^2, x in m^2/s^2; the LP's force
 * unknowns are per unit mass (m/s^2) so its data are of order 1.
 *
 * Cost per point (x86-64 Xeon here, -O2; tests/test_exact3d prints it for
 * the five scenes there: circle 8 m, 20 deg side slope, a general point,
 * straight, circle 20 m): tricycle circumscribed-4 about 3.3 us (5 LPs, 27
 * pivots), inscribed-8 about 7.6 us (6.6 LPs, 47 pivots); four wheels
 * circumscribed-4 about 3.6 us, inscribed-8 12 to 16 us (7.6 LPs, 63
 * pivots); the quasi-3D total (fsa_eval_point_total) 0.5 us. A pivot is
 * O(6 (2 + contacts x sides)) flops. sizeof(fsa_x3_work) about 8.9 KiB
 * (the LP tableau), caller-owned; worst stack of fsa_x3_eval about 700
 * bytes on x86-64 (-fstack-usage: eval 288, support 112, fsa_lp_solve
 * 112, run 96, pivot 64, ...), no recursion, no heap.
 */
#ifndef FSA_EXACT3D_H
#define FSA_EXACT3D_H

#include "fsa/fsa.h"
#include "fsa/lp.h"
#include "fsa/path.h"
#include "fsa/polygon.h"
#include "fsa/terrain.h"
#include "fsa/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most contacts (the tricycle has 3, the four-wheeler 4). */
#define FSA_X3_MAX_CONTACTS 4
/** Edge label of the exact model in the FSA polygon (a plane id would be
 *  0..2; box edges keep FSA_LABEL_BOX). */
#define FSA_X3_LABEL FSA_PLANES
/** Most vertices of the projected FSA (the polygon's capacity). */
#define FSA_X3_MAX_VERTS FSA_POLY_MAX_VERTS

#if 2 + FSA_X3_MAX_CONTACTS * FSA_X3_MAX_SIDES > FSA_LP_MAX_VARS || FSA_LP_MAX_ROWS < 6
#error "FSA_LP_MAX_VARS / FSA_LP_MAX_ROWS too small for the exact 3-D FSA"
#endif

/** Four-wheel contact order (fsa_x3_wheels4). */
enum { FSA_X3_FL = 0, FSA_X3_FR = 1, FSA_X3_RL = 2, FSA_X3_RR = 3, FSA_X3_WHEELS4 = 4 };

/* fsa_x3_pyramid and FSA_X3_MAX_SIDES: vehicle.h (a vehicle's model choice). */

typedef struct fsa_x3_contact {
    fsa_vec3 r;  /**< contact - CG, body frame, m */
    fsa_vec3 n;  /**< upward terrain normal, body frame (normalised by fsa_x3_eval) */
    double reserve_n; /**< normal force kept in reserve, N, >= 0 (docs/model.md
                       *   §Load reserve): f = reserve_n n + a force in the
                       *   pyramid; 0: none */
} fsa_x3_contact;

/** One path point of the exact model: everything in the body frame. */
typedef struct fsa_x3_problem {
    double mass_kg;          /**< m > 0 */
    fsa_vec3 inertia_kgm2;   /**< (Ixx, Iyy, Izz), principal, body axes, >= 0 */
    double mu_x, mu_y;       /**< friction along l_i / across, >= 0 */
    double v_max_mps;        /**< x <= v_max^2, > 0 */
    fsa_vec3 t;              /**< unit tangent dc/ds, body */
    fsa_vec3 k;              /**< curvature d2c/ds2, body, 1/m */
    fsa_vec3 g;              /**< gravity, body, m/s^2 */
    fsa_vec3 w_s, w_ss;      /**< W_s (rad/m), W_ss (rad/m^2), body */
    int n_contacts;          /**< 1 .. FSA_X3_MAX_CONTACTS */
    fsa_x3_contact contact[FSA_X3_MAX_CONTACTS];
} fsa_x3_problem;

/** How fsa_x3_eval_boxed makes the FSA hold for a whole interval box. */
typedef enum fsa_x3_box_method {
    /** One projection of the LP with a force reserve for the box (an
     *  affine rule for the contacts' extra forces): inside the exact
     *  answer (conservative), the cost of one point. */
    FSA_X3_BOX_RESERVE = 0,
    /** The intersection of the FSAs at the box's 2^r corners: exact for
     *  the box, 2^r projections. */
    FSA_X3_BOX_CORNERS = 1
} fsa_x3_box_method;

typedef struct fsa_x3_options {
    int sides;               /**< pyramid sides, 3 .. FSA_X3_MAX_SIDES (4 or 8 usual) */
    fsa_x3_pyramid pyramid;
    int gyroscopic;          /**< 1: the x W_s x I W_s term in the moment equation */
    double sdd_box_mps2;     /**< |sdd| bound of the box, > 0 */
    double tol;              /**< stop at inner-outer gap <= tol, (u, x) units, > 0 */
    int max_lp;              /**< LP budget of one point (of one corner), >= 4 */
    fsa_x3_box_method box;   /**< fsa_x3_eval_boxed's method (default RESERVE) */
} fsa_x3_options;

/** Caller-owned workspace of fsa_x3_eval (the LP and the projection). */
typedef struct fsa_x3_work {
    fsa_lp lp;
    int n;                   /**< inner polygon vertices */
    double u[FSA_X3_MAX_VERTS], x[FSA_X3_MAX_VERTS];
    fsa_vec2 n_lo[FSA_X3_MAX_VERTS], n_hi[FSA_X3_MAX_VERTS]; /**< known normal cone of each vertex */
    int done[FSA_X3_MAX_VERTS]; /**< edge i -> i+1 proven an edge of the FSA */
} fsa_x3_work;

typedef struct fsa_x3_result {
    fsa_status status;       /**< as returned by fsa_x3_eval */
    fsa_polygon poly;        /**< the FSA (inner polygon), counter-clockwise; n = 0 if empty */
    fsa_margins m;           /**< fsa_margins_of(poly, sdd_box, 1): DSM, SSM, v_const */
    int converged;           /**< 1: gap <= tol; 0: stopped by max_lp or FSA_X3_MAX_VERTS */
    double gap;              /**< largest inner-outer gap left, (u, x) units (0 exact) */
    int n_lp;                /**< LPs solved (phase 1 counts as one) */
    int pivots;              /**< simplex steps in all */
} fsa_x3_result;

/** Defaults: INSCRIBED, 8 sides (conservative), no gyroscopic term,
 *  sdd_box 2 g0, tol 1e-6, max_lp 4 + 2 FSA_X3_MAX_VERTS. No errors;
 *  O(1). */
fsa_x3_options fsa_x3_options_default(void);

/**
 * The exact problem of one path point from world-frame contacts and
 * normals: r_i = R^T (contact_i - c), n_i = R^T normal_i, t, k, g rotated
 * into the body frame; mass, inertias, friction and v_max from v.
 * pt->pose supplies R and c, pt the path derivatives (pt->status FSA_OK).
 * @return FSA_OK; FSA_E_ARG for NULL, an invalid vehicle or point,
 *         n_contacts outside 1..FSA_X3_MAX_CONTACTS or non-finite input.
 *         O(contacts).
 */
fsa_status fsa_x3_build(const fsa_vehicle *v, const fsa_path_point *pt, int n_contacts,
                        const fsa_vec3 *contact_w, const fsa_vec3 *normal_w,
                        fsa_x3_problem *out);

/** The tricycle: the three contacts F, RL, RR and normals of pt->pose
 *  (fsa_pose_solve). Errors as fsa_x3_build (FSA_E_ARG also for a NULL
 *  pt). O(1). */
fsa_status fsa_x3_build_tricycle(const fsa_vehicle *v, const fsa_path_point *pt,
                                 fsa_x3_problem *out);

/**
 * Four wheels FL, FR, RL, RR at body (a, +T/2, -h), (a, -T/2, -h),
 * (-b, +T/2, -h), (-b, -T/2, -h), placed in the world by pose R and c.
 * terrain NULL: those rigid positions, every normal the pose's e_z (the
 * vehicle on the plane of the pose). Otherwise each contact is the terrain
 * point under the rigid position's (x, y), with the terrain normal there:
 * the rigid body cannot touch uneven ground with four wheels, and the
 * suspension is taken to absorb the difference. With a wheel radius r > 0
 * each wheel is a ball centred r above that rigid position along e_z: the
 * contact and normal come from the centre locus under the centre
 * (fsa_wheel_locus; the pose's own three use the same, pose.h).
 * @return FSA_OK; FSA_E_ARG for NULL; the terrain's errors
 *         (FSA_E_UNKNOWN_TERRAIN) and fsa_wheel_locus's. O(1): four
 *         height-and-normal queries on terrain (r = 0), four locus queries
 *         (r > 0), none without.
 */
fsa_status fsa_x3_wheels4(const fsa_vehicle *v, const fsa_pose *pose, const fsa_terrain *terrain,
                          fsa_vec3 contact_w[FSA_X3_WHEELS4], fsa_vec3 normal_w[FSA_X3_WHEELS4]);

/** fsa_x3_wheels4 then fsa_x3_build: the four-wheeler at pt (the vehicle
 *  validated first).
 *  @return FSA_OK; FSA_E_ARG (NULL or an invalid vehicle, whatever the
 *          terrain; as fsa_x3_build); FSA_E_UNKNOWN_TERRAIN when a wheel
 *          of a valid vehicle stands on unknown terrain. O(1), as
 *          fsa_x3_wheels4. */
fsa_status fsa_x3_build_four(const fsa_vehicle *v, const fsa_path_point *pt,
                             const fsa_terrain *terrain, fsa_x3_problem *out);

/**
 * The LP of a problem in lp (fsa_lp_setup, rows and bounds written,
 * objective 0): variables 0 = u, 1 = x, then lambda_ik (contact i, edge
 * k) at 2 + i sides + k, per unit mass. For callers that ask their own
 * directions (fsa_lp_solve, then fsa_lp_reoptimize).
 * @return FSA_OK; FSA_E_ARG for bad problem or options; FSA_E_DEGENERATE
 *         when a normal vanishes or lies along the body x axis (l_i
 *         undefined); FSA_E_CAPACITY if the LP would exceed FSA_LP_MAX_*
 *         (excluded at compile time by the #error above).
 * Cost: O(6 x (2 + contacts x sides)) entries written, one sin/cos pair
 * per contact.
 */
fsa_status fsa_x3_lp_setup(const fsa_x3_problem *p, const fsa_x3_options *opt, fsa_lp *lp);

/**
 * The exact FSA of one problem (see the file comment), opt NULL for the
 * defaults.
 * @return FSA_OK: out->poly is the FSA (may be empty: out->m.empty) or,
 *         with out->converged = 0 (the LP budget max_lp spent, or an FSA
 *         of more than FSA_X3_MAX_VERTS vertices: seen on about 1 % of
 *         random four-contact 8-sided problems, gap up to about 0.01), the inner
 *         polygon found so far: inside the FSA (conservative), within
 *         out->gap of it. FSA_E_ARG, FSA_E_DEGENERATE as fsa_x3_lp_setup
 *         (out: empty FSA); FSA_E_NO_CONVERGENCE when an LP hits its step
 *         limit (out->poly: the vertices found before it, still inside
 *         the FSA; empty if it was the first LP).
 * Cost: see the file comment; measured through fsa_model_eval_total
 * (fsa-bench medians, README "Figures and sizes"): tricycle
 * circumscribed-4 / inscribed-8 4.7 / 8.9 us, four wheels 7.4 / 16.5 us;
 * at most max_lp LPs of at most FSA_LP_DEFAULT_MAX_ITER steps each;
 * stack under 1 KiB.
 */
fsa_status fsa_x3_eval(const fsa_x3_problem *p, const fsa_x3_options *opt, fsa_x3_work *w,
                       fsa_x3_result *out);

/**
 * The exact model's FSA made to hold for every geometry in the interval
 * box b (fsa_geom_bounds, fsa.h: the map known within k standard errors;
 * the box the quasi-3D planes take; docs/model.md §Exact3D "Map
 * uncertainty"): each body component k_i of the curvature within
 * fsa_geom_k_half(b, e_i, t, g) (b->k_m1 plus the course tolerance
 * b->k_course_m1's share along e_i), each of W_ss within b->w_ss[i], the gravity direction within
 * b->tilt_rad of p->g's (t, W_s, the contacts and normals as given). For
 * fixed (u, x) the force the contacts must supply is affine in k, W_ss
 * and g, each entering one row of the Newton-Euler equations; the forces
 * they can supply form a convex cone. opt->box chooses:
 *  - FSA_X3_BOX_RESERVE (default): one projection of the LP with a force
 *    reserve (the contacts answer each row's deviation with its least-norm
 *    forces, charged in advance for the whole box): every point holds for
 *    the whole box, conservative (measured: DSM 0.91 x the exact answer on
 *    average on random problems, 0.80 at worst).
 *  - FSA_X3_BOX_CORNERS: the intersection of the FSAs at the box's 2^r
 *    corners (r <= 6 rows with a non-zero half-width; k and g share a row
 *    and go to its ends together since x >= 0): exact for the box.
 * Tilt: the box holds each gravity component's exact interval over the
 * cone of directions within tilt, so it contains every tilted gravity
 * (conservative for the cone, tighter than the planes' g0 tilt). b NULL
 * or all zero: fsa_x3_eval, bit for bit.
 * @return FSA_OK (out->poly may be empty; converged 0 when a projection
 *         stopped early, or the corners' intersection passed
 *         FSA_POLY_MAX_VERTS and lost a vertex: still inside, conservative);
 *         FSA_E_ARG (NULL, bad problem, options or a negative / non-finite
 *         half-width), FSA_E_DEGENERATE, FSA_E_NO_CONVERGENCE as
 *         fsa_x3_eval: out->poly empty on every error.
 * Cost: RESERVE: fsa_x3_eval's plus a 6 x 6 Cholesky and O(36 columns)
 * per row of the box (8.6 LPs a point on random problems, against 6.5
 * unboxed); CORNERS: one fsa_x3_eval per corner (32 with the governor's
 * box, whose yaw W_ss is 0; at most 2^6 max_lp LPs in all; 414 LPs a
 * point on random problems with six rows), stopping at the first corner
 * that empties it; n_lp and pivots are the sums, gap the largest. Stack:
 * fsa_x3_eval's plus about 450 bytes (the 6 x 6 factor); the corners'
 * intersection is out->poly itself.
 */
fsa_status fsa_x3_eval_boxed(const fsa_x3_problem *p, const fsa_geom_bounds *b,
                             const fsa_x3_options *opt, fsa_x3_work *w, fsa_x3_result *out);

#ifdef __cplusplus
}
#endif

#endif /* FSA_EXACT3D_H */
