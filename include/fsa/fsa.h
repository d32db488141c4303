/**
 * @file fsa.h
 * @brief Per-point Feasible Speeds and Accelerations and stability margins
 *        (docs/model.md §Half-planes, paper section VII).
 *
 * For one path point: the half-planes of each plane, each plane's FSA
 * polygon (cut from the box 0 <= sd^2 <= v_max^2, |sdd| <= sdd_box), the
 * total FSA (their intersection), and
 *   DSM = sqrt(max sd^2 over the FSA), 0 if empty          (paper eq. 46)
 *   SSM = min(|sdd_min|, sdd_max) at sd = 0 if sdd_max > 0 > sdd_min, else 0
 *                                                             (paper eq. 47)
 *   v_const = sqrt(max sd^2 on the slice sdd = 0), the constant-speed limit.
 * A per-plane SSM bound only by the sdd box is reported as INFINITY.
 * A degenerate plane (rank-deficient E, vanishing projected normal) makes
 * its FSA, and so the total, empty with status FSA_E_DEGENERATE: the core
 * never vouches for motion it cannot analyse.
 *
 * Cost of fsa_eval_point: 3 plane reductions and about 28 clips of small
 * polygons (16 for the per-plane FSAs, 12 more for the total: the total
 * starts from the pitch plane's); sizeof(fsa_point_result) is a few KiB
 * (printed by fsa-bench); stack about 1.2 KiB (make cross prints the
 * figures). fsa_eval_point_total, for callers that need only the total
 * (the governor): the same 16 half-planes, most of them rejected by a
 * vertex test without a clip, and a polygon instead of the whole result.
 */
#ifndef FSA_FSA_H
#define FSA_FSA_H

#include "fsa/planes.h"
#include "fsa/path.h"
#include "fsa/polygon.h"
#include "fsa/status.h"
#include "fsa/vehicle.h"
#include "fsa/version.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default |sdd| bound of the FSA box, m/s^2 (docs/model.md §FSA: 2 g0). */
#define FSA_SDD_BOX_DEFAULT (2.0 * FSA_G0)

/** Which plane limits a margin (FSA_PLANE_*), or none / the box. */
#define FSA_LIMIT_NONE (-1)

typedef struct fsa_margins {
    double dsm_mps;      /**< dynamic stability margin, m/s */
    double ssm_mps2;     /**< static stability margin, m/s^2 (INFINITY allowed per plane) */
    double v_const_mps;  /**< highest speed on the slice sdd = 0, m/s */
    int empty;           /**< 1 if the FSA is empty */
} fsa_margins;

typedef struct fsa_plane_result {
    fsa_status status;                 /**< FSA_OK or FSA_E_DEGENERATE */
    int n_hp;
    fsa_halfplane hp[FSA_PLANE_MAX_HP];/**< the plane's half-planes */
    fsa_polygon poly;                  /**< the plane's FSA */
    fsa_margins m;
} fsa_plane_result;

typedef struct fsa_point_result {
    fsa_status status;           /**< FSA_OK, or the first plane's error */
    fsa_plane_result plane[FSA_PLANES];
    fsa_polygon total;           /**< intersection of the three */
    fsa_margins m;               /**< margins of the total FSA */
    int dsm_plane;               /**< plane active at the DSM vertex, or FSA_LIMIT_NONE */
    int ssm_plane;               /**< plane active at the SSM end, or FSA_LIMIT_NONE */
} fsa_point_result;

/** Largest |sdd| box accepted, m/s^2: beyond it clipping the box can
 *  overflow to inf - inf = NaN vertices (found by fuzz_eval with 1e308). */
#define FSA_SDD_BOX_MAX 1e6

/**
 * Half-widths of an interval box on one point's geometry, for a map known
 * only within k standard errors (docs/results.md "Noisy maps";
 * fsa_surface_bounds fills it): the FSA then holds for every curvature,
 * rotation acceleration and tilt in the box (fsa_plane_bounds: exact for
 * that box). All zero (the default) is the exact geometry, bit for bit.
 * The first derivatives (t, W_s) and the contact normals are taken as
 * given: their errors are an order of the grid smaller than the second
 * derivatives'.
 */
typedef struct fsa_geom_bounds {
    double k_m1;     /**< |dk| of each projected curvature component, 1/m, >= 0 */
    double w_ss[3];  /**< |dW_ss| about body x (roll), y (pitch), z (yaw), rad/m^2, >= 0 */
    double tilt_rad; /**< tilt error of the contact plane, rad, >= 0 */
    /** |dk| of the path's horizontal curvature, 1/m, >= 0: the CG's course
     *  may curve by up to this more or less than the path's (a tracking
     *  tolerance, docs/model.md §Tracking tolerance). The curvature vector
     *  moves along the horizontal normal n_h = unit(up x t), so a
     *  component along unit axis e moves by |e . n_h| of it more
     *  (fsa_geom_k_half); 0: none. */
    double k_course_m1;
} fsa_geom_bounds;

/** Evaluation options. */
typedef struct fsa_options {
    double sdd_box_mps2;  /**< |sdd| bound of the FSA box, in (0, FSA_SDD_BOX_MAX] */
#if FSA_PLANE_BOUNDS
    fsa_geom_bounds bounds; /**< the geometry's interval box (zero: exact); absent
                                 in a build with FSA_PLANE_BOUNDS 0 (fsa/config.h) */
#endif
} fsa_options;

/** The defaults: sdd_box = 2 g0 (m/s^2), exact geometry (no box). No errors;
 *  O(1). */
fsa_options fsa_options_default(void);

/** 1 when b is NULL or every half-width is zero (or NaN: not > 0), i.e.
 *  the exact geometry; 0 otherwise. No errors; O(1). */
int fsa_geom_bounds_empty(const fsa_geom_bounds *b);

/** Half-width, 1/m, of the curvature's component along the unit axis e
 *  over box b: b->k_m1 + b->k_course_m1 |e . n_h|, n_h = unit(up x t) the
 *  horizontal normal of the tangent t (up: any vector along the vertical;
 *  e, t, up in one frame). Where t is within 1e-9 of vertical, n_h is
 *  undefined and the whole k_course_m1 is taken (conservative). No
 *  errors (b valid); O(1). */
double fsa_geom_k_half(const fsa_geom_bounds *b, fsa_vec3 e, fsa_vec3 t, fsa_vec3 up);

/** opt's geometry box, or NULL when it is empty (fsa_geom_bounds_empty:
 *  the unboxed route, bit for bit), opt is NULL, or the build has no box
 *  (FSA_PLANE_BOUNDS 0). No errors; O(1). */
const fsa_geom_bounds *fsa_options_bounds(const fsa_options *opt);

/**
 * Evaluate one path point (pt->status must be FSA_OK); opt NULL: the
 * defaults (sdd_box in (0, FSA_SDD_BOX_MAX], m/s^2).
 * @return FSA_OK (the FSA may still be empty: check out->m.empty);
 *         FSA_E_DEGENERATE (out filled, FSA empty): the first failing
 *         plane's status, as out->status (each plane's is in
 *         out->plane[i].status; a failing plane's FSA is empty, and so is
 *         the total); FSA_E_ARG for null, invalid vehicle, a point without
 *         valid geometry or an sdd box out of range (out not written).
 * Cost: 0.88 us per point (fsa-bench median, README "Figures and sizes");
 * 3 plane reductions and about 28 clips (file comment).
 */
fsa_status fsa_eval_point(const fsa_vehicle *v, const fsa_path_point *pt,
                          const fsa_options *opt, fsa_point_result *out);

/**
 * The total FSA of one path point alone, without per-plane polygons,
 * half-planes or margins: the box 0 <= sd^2 <= v_max^2, |sdd| <= sdd_box
 * (opt NULL: the default) clipped plane by plane by the same half-planes,
 * in the same order, as fsa_eval_point's total, and emptied by the same
 * rule: a plane whose own FSA is empty empties the total, also where
 * clipping that plane into the others' polygon would leave a sliver within
 * the clip tolerance (checked only for a total that may be that thin, so
 * the planes' own polygons are rarely made). Emptiness and polygon agree
 * with fsa_eval_point's exactly.
 * total: (u, x) = (sdd m/s^2, sd^2 m^2/s^2), n = 0 if empty; DSM =
 * sqrt(max x). *dsm_plane (may be NULL): the plane active at the highest
 * vertex, or FSA_LIMIT_NONE (as fsa_point_result.dsm_plane).
 * @return FSA_OK (the FSA may be empty); FSA_E_DEGENERATE or
 *         FSA_E_CAPACITY from the first plane that fails before the FSA is
 *         known to be empty (total emptied: never vouch for such a point);
 *         FSA_E_ARG for null, invalid vehicle or a point without valid
 *         geometry.
 * Cost: 3 plane reductions and at most 16 clips (about 6 that cut
 * anything): 0.53 us per point with the margins (fsa-bench median, README
 * "Figures and sizes"), 60 % of fsa_eval_point; stack about 1.1 KiB and
 * no fsa_point_result.
 */
fsa_status fsa_eval_point_total(const fsa_vehicle *v, const fsa_path_point *pt,
                                const fsa_options *opt, fsa_polygon *total, int *dsm_plane);

/**
 * The edge label active at the highest vertex of an FSA polygon p (a plane
 * id FSA_PLANE_*, or FSA_X3_LABEL for the exact model): the label of the
 * edge leaving that vertex, else of the edge entering it, skipping box
 * edges; FSA_LIMIT_NONE when p is empty, only box edges meet there, or the
 * vertex is at sd^2 = v_max2 (m^2/s^2: the speed limit binds), and for a
 * NULL p. No errors; O(p->n).
 */
int fsa_dsm_label(const fsa_polygon *p, double v_max2);

/**
 * Margins of a polygon (the rules above; docs/model.md §Margins). sdd_box
 * (m/s^2) bounds the box edges so that a box-bound SSM is reported as
 * INFINITY when box_is_inf is 1. No errors: a NULL or empty p gives
 * empty = 1 and zero margins. O(p->n).
 */
fsa_margins fsa_margins_of(const fsa_polygon *p, double sdd_box, int box_is_inf);

#ifdef __cplusplus
}
#endif

#endif /* FSA_FSA_H */
