/**
 * @file governor.h
 * @brief The onboard speed governor: from the vehicle state and a rolling
 *        local heightmap, the FSA over a look-ahead window and a speed cap
 *        the vehicle can always honour (docs/model.md §Governor).
 *
 * One caller-owned struct holds everything (map cells, block ages, plan,
 * window); no heap, no globals. Per control cycle:
 *   fsa_governor_ingest()  for each new terrain tile,
 *   fsa_governor_set_plan() when a planned path arrives (optional),
 *   fsa_governor_update()  with the newest vehicle state -> the cap.
 * The update recentres the map on the vehicle, builds the window (plan or
 * current arc), solves the pose and the FSA at each point, ends the window
 * at the first point whose terrain is unknown or stale or whose FSA is
 * empty, runs the controllable-set backward pass (terminal sd^2 x_end at
 * the horizon, 0 wherever the window ends early), and reports the cap, the
 * accelerations allowed now and the binding constraint.
 *
 * Safety rule: whatever the governor cannot vouch for -- a stale or
 * invalid vehicle state, unknown terrain under the vehicle, an empty FSA
 * where it stands -- gives cap 0 with FSA_GOV_F_STOP and a reason. No
 * output field is ever NaN.
 *
 * Cost: O(points) pose solves and FSA evaluations for a full update
 * (fsa-bench prints the figures: about 0.74 us a point with the quasi-3D
 * model, 5 to 17 us with the exact one, fsa_vehicle.model). With a plan and
 * FSA_GOV_INCREMENTAL, the window's nodes are kept (README "The
 * incremental window"): an update then poses the vehicle's point (the
 * nodes of its stencil kept in the ring), evaluates one FSA and those of
 * nodes new or on changed terrain, checks O(points) block records and
 * re-runs the backward pass only from the window's end down to where its
 * K come out as kept (a few steps on the bundled drive); the results
 * equal a full update's bit for bit. sizeof(fsa_governor) is
 * set by FSA_GOV_MAP_DIM and FSA_WINDOW_MAX_POINTS (fsa-bench prints it).
 * Threads: one owner per governor (docs/threads.md).
 */
#ifndef FSA_GOVERNOR_H
#define FSA_GOVERNOR_H

#include <stddef.h>
#include <stdint.h>
#include "fsa/capframe.h"
#include "fsa/condition.h"
#include "fsa/config.h"
#include "fsa/fsa.h"
#include "fsa/model.h"
#include "fsa/path.h"
#include "fsa/reason.h"
#include "fsa/reach.h"
#include "fsa/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

/* FSA_GOV_MAP_DIM, FSA_GOV_PLAN_MAX_VERTICES, FSA_GOV_POLY_VERTS and
 * FSA_GOV_EXACT3D: config.h. */

/* FSA_GOV_INCREMENTAL and FSA_TERRAIN_CHANGES: config.h. */

/** Lattice nodes the window holds (its points after the vehicle's own). */
#define FSA_GOV_NODES (FSA_WINDOW_MAX_POINTS - 1)

/* fsa_reason and the FSA_GOV_F_* flags: fsa/reason.h. */

typedef struct fsa_governor_config {
    fsa_vehicle vehicle;      /**< with its model choice (vehicle.h, model.h) */
    fsa_options options;
    double step_m;            /**< window spacing (horizontal), m; default 0.25 */
    double horizon_m;         /**< look-ahead, m; default 30 */
    int32_t max_points;       /**< <= FSA_WINDOW_MAX_POINTS; default 256 (fewer if the build's bound is) */
    /** The plan's spline (spline.h): FSA_SPLINE_NATURAL (default: a global
     *  fit, any other plan re-evaluates every node) or FSA_SPLINE_LOCAL
     *  (spans from their neighbouring vertices alone, arc lengths from an
     *  origin a re-plan keeps: a new plan that shares a run of vertices,
     *  bit for bit, with the old keeps the nodes on the spans that come out
     *  the same, fsa_governor_set_plan). */
    int32_t plan_spline;
    double x_end_m2ps2;       /**< sd^2 allowed at the horizon; default 0 */
    int64_t pose_max_age_us;  /**< default 200 000 */
    int64_t terrain_max_age_us; /**< default 2 000 000 */
    int32_t map_nx, map_ny;   /**< <= FSA_GOV_MAP_DIM; default 256 x 256 (fewer if the build's bound is) */
    double cell_m;            /**< map resolution, m; default 0.25 */
    /** Actuation latency, us, in [0, FSA_GOV_MAX_LATENCY_US]: the time from
     *  an update to the vehicle obeying its output (bus, brake actuation)
     *  plus the frame period over which the vehicle holds one output. > 0: the cap is for the state predicted at now + this from
     *  the pose's stamp, the vehicle accelerating as hard as its FSA allows
     *  until then (fsa_governor_update). Default 0: no prediction, the cap is
     *  for the pose as received (the daemon's default is 100 ms). */
    int64_t actuation_latency_us;
#if FSA_GOV_HOLD_ROBUST
    /** Hold time T, us, in [0, FSA_GOV_MAX_HOLD_US]: how long the vehicle
     *  may hold one sdd (a frame period plus its actuator's lag). > 0: every
     *  point k's FSA the pass, the cap and the accelerations use is cut to
     *  the sdd that, held constant from k, stays inside the FSA of every
     *  point j within D_k = v_k T + u_k T^2 / 2 of path ahead (v_k, u_k: the
     *  point's own top speed and largest sdd; always j = k + 1): TOPP-RA's
     *  first-order discretisation, widened to the hold (docs/model.md
     *  §Hold-robust FSA). Default 0: each point's own FSA, bit for bit.
     *  Absent with FSA_GOV_HOLD_ROBUST 0 (the small build). */
    int64_t hold_us;
#endif
#if FSA_GOV_CONDITION
    /** Tiles with a declared noise are conditioned when they arrive
     *  (fsa/condition.h) and each point's FSA holds for every terrain
     *  within terrain_confidence_k standard errors of the fit, in [0, 10];
     *  default 2. Absent in a build with FSA_GOV_CONDITION 0. */
    double terrain_confidence_k;
    /** Noise sigma, m, of tile cells without a variance (NaN or none), in
     *  [0, FSA_COND_SIGMA_MAX_M]; default 0: such cells are exact. */
    double terrain_sigma_m;
    /** Tracking tolerance, 1/m, in [0, FSA_GOV_MAX_PATH_KAPPA_TOL]: the
     *  CG's course may curve by up to this more or less than the path's
     *  horizontal curvature (tracker corrections, sliding wheels), and every
     *  point's FSA holds for all of them (the box's k_course_m1, fsa.h;
     *  docs/model.md §Tracking tolerance). Default 0: the path's curvature
     *  as planned, bit for bit. Absent with FSA_GOV_CONDITION 0 (no box). */
    double path_curvature_tol_m1;
#endif
} fsa_governor_config;

/** Largest tracking tolerance accepted, 1/m (a 2 m radius). */
#define FSA_GOV_MAX_PATH_KAPPA_TOL 0.5

/** Largest hold time accepted, us (hold_us). */
#define FSA_GOV_MAX_HOLD_US 1000000

/** Largest actuation latency accepted, us (1 s: 20 m at 20 m/s). */
#define FSA_GOV_MAX_LATENCY_US 1000000

/** What the governor keeps per window point. */
typedef struct fsa_window_point {
    double s_m;               /**< 3-D arc length from the vehicle, m */
    float x_m, y_m;           /**< ground track, m */
    float dsm_mps;            /**< DSM of the point's FSA, m/s */
    int8_t n;                 /**< vertices of the kept FSA */
    int8_t dsm_plane;         /**< plane limiting the DSM, FSA_LIMIT_EXACT3D, or FSA_LIMIT_NONE */
    float u[FSA_GOV_POLY_VERTS], x[FSA_GOV_POLY_VERTS]; /**< the FSA, (sdd, sd^2) */
} fsa_window_point;

typedef struct fsa_governor_output {
    double cap_mps;           /**< speed cap now, m/s, in [0, v_max] */
    double sdd_min_mps2, sdd_max_mps2; /**< accelerations allowed now */
    double binding_s_m;       /**< distance to the binding constraint, m */
    int binding_plane;        /**< FSA_PLANE_*, FSA_LIMIT_EXACT3D or FSA_LIMIT_NONE */
    fsa_reason reason;
    uint32_t flags;           /**< FSA_GOV_F_* */
    int32_t n_points;         /**< window points in the profile */
    double window_end_s_m;    /**< where the window ends, m */
    double predicted_s_m;     /**< where the vehicle may be when it obeys, m along the window
                                   (0 with no latency) */
    double predicted_speed_mps; /**< its speed there, worst case (the pose's with no latency) */
} fsa_governor_output;

/** What the incremental governor keeps of a lattice node beside its FSA. */
typedef struct fsa_gov_node {
    int32_t j;                /**< lattice index held (INT32_MIN: none) */
    int32_t bx0, by0;         /**< first terrain block the poses of nodes j-1..j+1 read */
    uint8_t wx, wy;           /**< blocks beyond it read, per axis (a wider box is not kept) */
    uint8_t flags;            /**< FSA_GOV_F_REDUCED / _INEXACT (>> 8) of its evaluation */
    uint8_t why;              /**< FSA_REASON_NONE, or the reason its evaluation failed (a
                                   failure is kept only while the map has not moved) */
    uint64_t seq;             /**< the map's seq when it was evaluated, or when it last passed
                                   the terrain check since (why NONE: the same check) */
    double seg_m;             /**< 3-D distance from node j-1's reference point, m */
} fsa_gov_node;

/** A posed lattice node (or the vehicle's point) of the update's sweep:
 *  the governor's own bookkeeping, not an interface (src/governor.c). */
typedef struct fsa_gov_posed {
    int32_t j;                /**< lattice index (INT32_MIN: none) */
    fsa_reason why;           /**< FSA_REASON_NONE, or why its pose failed */
#if FSA_GOV_INCREMENTAL
    uint8_t tainted;          /**< 1: its pose depends on a failed one's failure: not kept
                                   (beside why: no padding where enums are a byte) */
#endif
    int32_t box[4];           /**< blocks its solve read (with a plan also those of its
                                   chain's nodes before it): bx0, by0, bx1, by1; empty: bx0 > bx1 */
#if FSA_GOV_INCREMENTAL
    uint64_t seq;             /**< the map's seq when it was posed */
#endif
    fsa_path_point p;
} fsa_gov_posed;

typedef struct fsa_governor {
    fsa_governor_config cfg;
    fsa_terrain map;
    fsa_cell cells[FSA_GOV_MAP_DIM * FSA_GOV_MAP_DIM];
    fsa_terrain_block blocks[FSA_TERRAIN_STAMP_SLOTS(FSA_GOV_MAP_DIM, FSA_GOV_MAP_DIM)];
    fsa_spline plan;
    fsa_spline_knot knots[FSA_GOV_PLAN_MAX_VERTICES];
    int has_plan;
    int32_t n;                /**< points of the last window */
    int32_t j1;               /**< lattice node of window point 1 */
    int32_t n_evaluated;      /**< FSAs the last update computed (the rest were kept) */
    /** win[0]: the vehicle's own point; node j in win[1 + j mod FSA_GOV_NODES]
     *  (window point k: fsa_governor_point). */
    fsa_window_point win[FSA_WINDOW_MAX_POINTS];
    fsa_interval K[FSA_WINDOW_MAX_POINTS]; /**< controllable sets, sd^2 */
#if FSA_GOV_INCREMENTAL
    fsa_gov_node node[FSA_GOV_NODES]; /**< beside win[1 + j mod FSA_GOV_NODES] */
    /** The sweep's last three posed nodes (node j in ring[j mod 3]), kept
     *  from one update to the next while the blocks their solves read are
     *  unchanged: the vehicle's stencil nodes are then not posed again. */
    fsa_gov_posed ring[3];
    /** Node of K[1] in the last backward pass and its points (INT32_MIN:
     *  nothing kept): a pass re-runs from the window's end only down to
     *  the first unchanged node whose K comes out as before. */
    int32_t pass_j1, pass_n;
    uint64_t moved_seq;       /**< the map's seq when it last moved (recentred by a cell or more) */
    int32_t n_posed;          /**< pose solves the last update made (the rest were kept) */
    int32_t n_pass_steps;     /**< backward-pass steps it ran (the rest of K was kept) */
    int32_t n_replan_dropped; /**< kept nodes and ring poses the last fsa_governor_set_plan
                                   dropped (local spline; every one with the natural) */
    /** Kept nodes chk_lo..chk_hi passed the last sweep that reached them
     *  (lo > hi: none), their seq raised to the map's then, and the oldest
     *  stamp of their blocks is >= chk_oldest_us: while a node's seq is the
     *  map's, its terrain check gives that answer again without its blocks. */
    int32_t chk_lo, chk_hi;
    /** The node where the last update's binding walk stopped (its binding
     *  point's, or one past its window; INT32_MIN: no walk): from that
     *  update's first node up to it none was binding. */
    int32_t bind_j;
    int64_t chk_oldest_us;
#endif
#if FSA_GOV_CONDITION
    fsa_cond_code cond[FSA_TERRAIN_STAMP_SLOTS(FSA_GOV_MAP_DIM, FSA_GOV_MAP_DIM)]; /**< per block */
    /** Some block's code is not EXACT (refreshed by every ingest): 0 means
     *  no noise is declared anywhere on the map, so every point's interval
     *  box is zero and the update need not look it up. */
    uint8_t cond_any;
#endif
#if FSA_GOV_EXACT3D
    fsa_x3_work x3;           /**< the exact model's LP and projection (scratch) */
#endif
} fsa_governor;

/**
 * Defaults (above) with the docs/model.md §Vehicle default vehicle, valid in any build:
 * max_points is clamped to FSA_WINDOW_MAX_POINTS and the map side to
 * FSA_GOV_MAP_DIM. The default map, 256 cells of 0.25 m, spans 64 m, i.e.
 * +-32 m around the vehicle, so the default 30 m horizon fits in it. A
 * build with a smaller map (the small configuration, 128 cells: +-16 m)
 * keeps the 30 m horizon: the window then ends where the known terrain
 * does (FSA_REASON_UNKNOWN_TERRAIN, conservative) unless the caller sets
 * a shorter horizon or a coarser cell. No errors; O(1).
 */
fsa_governor_config fsa_governor_config_default(void);

/** Check a configuration without touching a governor: FSA_OK, FSA_E_ARG
 *  (NULL, step_m not > 0, horizon_m < 2 step_m, max_points outside
 *  3..FSA_WINDOW_MAX_POINTS, a negative x_end, a non-positive age limit,
 *  an sdd box outside (0, FSA_SDD_BOX_MAX], a map side below 4 or a cell
 *  not > 0), FSA_E_CAPACITY (map larger than FSA_GOV_MAP_DIM, or model
 *  EXACT3D in a build without FSA_GOV_EXACT3D) or FSA_E_VEH_*
 *  (fsa_vehicle_validate). O(1). */
fsa_status fsa_governor_config_check(const fsa_governor_config *cfg);

/**
 * Validate cfg and set up g: map_nx x map_ny cells, all unknown, centred as
 * near (x0_m, y0_m), world m, as the world lattice allows.
 *
 * The grid rule (docs/model.md §Conventions): map cell centres lie on the
 * world lattice, at integer multiples of cell_m in x and y (so cell (0,0)
 * of the map is at round((x0_m - (map_nx - 1) cell_m / 2) / cell_m) cell_m,
 * likewise in y, and an even-sized map centred at (0, 0) is half a cell off
 * centre). A tile must have the map's cell_m and its origin (the centre of
 * its cell (0,0)) on that lattice, within 1e-6 cell; otherwise
 * fsa_governor_ingest refuses it with FSA_E_LATTICE. Recentring moves the
 * map by whole cells, so the rule holds for the governor's life.
 *
 * fsa_governor_init is a macro: it passes the caller's sizeof(fsa_governor)
 * and FSA_BUILD_SIGNATURE to fsa_governor_init_abi, which refuses a caller
 * built with other FSA_* knobs (config.h) with FSA_E_ABI, before writing to g.
 *
 * @return FSA_OK; FSA_E_ABI as above (g untouched); FSA_E_ARG for a NULL g
 *         or cfg or a non-finite centre (or one whose map origin
 *         overflows); FSA_E_ARG / FSA_E_VEH_* / FSA_E_CAPACITY for a bad
 *         config (fsa_governor_config_check; g not set up). O(map cells).
 */
#define fsa_governor_init(g, cfg, x0_m, y0_m)                                                  \
    fsa_governor_init_abi((g), sizeof(fsa_governor), FSA_BUILD_SIGNATURE, (cfg), (x0_m), (y0_m))
/** fsa_governor_init with the caller's struct size, bytes, and signature. */
fsa_status fsa_governor_init_abi(fsa_governor *g, size_t size, uint32_t signature,
                                 const fsa_governor_config *cfg, double x0_m, double y0_m);

/** Ingest a terrain tile (see fsa_terrain_ingest).
 *  @return FSA_OK; FSA_E_ARG for a NULL g or as fsa_terrain_ingest;
 *          FSA_E_LATTICE for a tile off the map's lattice (fsa_governor_init)
 *          (the map unchanged on an error). O(tile cells). */
fsa_status fsa_governor_ingest(fsa_governor *g, const fsa_tile *tile, int32_t *written);

/** Set the planned path (n >= 2 vertices, <= FSA_GOV_PLAN_MAX_VERTICES), or
 *  clear it with n = 0. On error the previous plan is cleared. The spline
 *  is cfg.plan_spline's. The same vertices again keep every node; with the
 *  natural spline any other plan re-evaluates every node. With the local
 *  one (FSA_GOV_INCREMENTAL) a new plan whose vertices share a run, bit
 *  for bit, with the old plan's (the planner dropped vertices behind and
 *  appended some ahead) keeps the old arc-length coordinates on the spans
 *  whose vertices k-2 .. k+3 are in the run with the same stencils
 *  (fsa_spline_local_stencil: they fit the same spans), so
 *  their lattice nodes stay where they were and keep their poses, FSAs,
 *  block records and controllable sets; the nodes whose stencil (j-1 ..
 *  j+1, and the chain before it) touches another span, either plan's
 *  first or last node, are evaluated again. Cost O(n + n_old n) for the
 *  run, O(FSA_GOV_NODES) for the nodes. A local plan that would start
 *  before the origin (vertices prepended) starts a new origin (every node
 *  re-evaluated). An update
 *  whose vehicle has left the plan (its CG farther than
 *  FSA_GOV_PLAN_MAX_OFFSET_M from the plan's nearest point, or heading
 *  more than 90 deg from it) clears it too and follows the vehicle's arc
 *  (no FSA_GOV_F_PLAN) until a plan is set again.
 *  @return FSA_OK; FSA_E_ARG for a NULL g or as fsa_spline_fit (NULL xy,
 *          n = 1, non-finite or repeated vertices); FSA_E_CAPACITY for more
 *          than FSA_GOV_PLAN_MAX_VERTICES vertices. O(n). */
fsa_status fsa_governor_set_plan(fsa_governor *g, const double *xy, int n);

/**
 * One control cycle at time now_us (the caller's clock, the one of the
 * stamps, us). Always fills out (cap 0 + reason on any problem); returns
 * FSA_OK unless an argument is NULL (FSA_E_ARG, out untouched).
 * Cost (fsa-bench medians, README "Figures and sizes", quasi-3D, 0.05 m
 * step): 49.5 / 189 / 791 us for 64 / 256 / 1024 points, 118 us for the
 * default config (121 points); 3.6 ms for 256 points with the exact model
 * (tricycle, inscribed-8). Worst stack 4,884 B on Cortex-M7 (4,428 B in
 * the small build; make cross).
 *
 * Actuation latency L = cfg.actuation_latency_us > 0 (docs/model.md
 * §Governor): the output is obeyed at now + L, and until then the
 * vehicle is assumed to do the worst its FSA admits: from the pose's state
 * at st->stamp_us it accelerates along the window at the largest sdd of
 * each point's FSA at its sd^2 (never past the FSA's top) for
 * T = now + L - stamp (>= 0), which puts it farthest and fastest at every
 * s (any admissible motion is behind and slower). The cap is then sqrt of
 * the least K_j.hi over the points j it may have reached (the point ahead
 * of the predicted position included), so whatever it did in between,
 * obeying the cap from now + L keeps it in a controllable set; the
 * accelerations are the ones allowed at the predicted state, narrowed to
 * what the pose's own point allows at its own speed when that leaves an
 * interval (a vehicle that did not accelerate flat out is behind the
 * prediction); if the prediction leaves a K_j on the way (or runs past the
 * window) FSA_GOV_F_OVERSPEED is set and they are the hardest braking its
 * FSA allows there. Overspeed at or beyond an FSA's top where the top is
 * one point (its apex: a turn's tipping limit) takes the slice at the cap
 * K_j.hi instead, and where that slice is accelerations only but the FSA
 * holds sdd = 0 at lower speeds the interval is [0, 0]: hold the speed,
 * never accelerate past the top. The lower bounds K_j.lo (a minimum speed) are not
 * propagated: the worst case is taken as the fastest one. Cost: one
 * polygon slice per point passed.
 */
fsa_status fsa_governor_update(fsa_governor *g, const fsa_vehicle_state *st, int64_t now_us,
                               fsa_governor_output *out);

/** Window point k (0 .. n-1) of the last update, NULL outside. O(1). */
const fsa_window_point *fsa_governor_point(const fsa_governor *g, int k);

/** Forget the kept node FSAs: the next update evaluates every point (what
 *  the incremental one must equal, bit for bit). O(window). */
void fsa_governor_invalidate(fsa_governor *g);

/** Cap profile: sqrt(K_k.hi) at window point k of the last update, m/s
 *  (0 outside the window, for an empty K_k and for a NULL g). O(1). */
double fsa_governor_profile_cap(const fsa_governor *g, int k);

/** The cap frame's message (fsa/capframe.h) of an output: its cap_mps,
 *  sdd_min_mps2, sdd_max_mps2, flags and reason, as they are (the
 *  encoder, fsa_capframe_encode, rounds them inwards and turns what it
 *  cannot represent into a STOP frame). A NULL out gives a STOP message
 *  (cap 0, sdd 0, FSA_GOV_F_STOP, reason FSA_CAPFRAME_REASON_INVALID),
 *  which encodes as a STOP frame. No errors; O(1). */
fsa_cap_msg fsa_governor_cap_msg(const fsa_governor_output *out);

#ifdef __cplusplus
}
#endif

#endif /* FSA_GOVERNOR_H */
