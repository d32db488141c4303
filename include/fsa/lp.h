/**
 * @file lp.h
 * @brief A small dense linear-programming solver of fixed maximum size:
 *        the support-function LPs of the exact 3-D FSA (exact3d.h).
 *
 * Form (n structural variables z, m_eq equality and m_in inequality rows):
 *
 *     maximise   c . z
 *     subject to A_eq z  = b_eq           rows 0 .. m_eq-1
 *                A_in z <= b_in           rows m_eq .. m_eq+m_in-1
 *                lo_j <= z_j <= hi_j      lo_j may be -INFINITY, hi_j +INFINITY
 *
 * Method: the bounded-variable primal simplex on a dense tableau (Chvatal,
 * "Linear Programming", 1983, ch. 8 for the bounds; two phases, ch. 3).
 * Each inequality row gets a slack column s >= 0 (column n + row - m_eq).
 * Phase 1 starts from the slack where it is feasible and from an
 * artificial variable elsewhere (artificial columns are not stored: an
 * artificial that leaves the basis never re-enters), and minimises the sum
 * of the artificials; a positive minimum is FSA_LP_INFEASIBLE. An
 * artificial left basic at zero on a row with no usable pivot marks a
 * redundant equality and stays fixed at 0. Phase 2 maximises c . z.
 * Pricing: Dantzig's largest reduced cost; after FSA_LP_DEGENERATE_RUN
 * consecutive degenerate steps, Bland's smallest-index rule (entering and
 * leaving) until the objective moves again: the objective never
 * decreases, and within a stretch of constant objective Bland's rule
 * cannot cycle, so the method terminates. Ratio-test ties are broken by
 * the largest pivot magnitude (stability), or by the smallest index under
 * Bland's rule. Every call is bounded by max_iter steps (pivots and bound
 * flips): FSA_LP_ITER_LIMIT.
 *
 * Warm start: the constraints are consumed (the matrix becomes the
 * tableau B^-1 [A | I_slack] of the current basis), and the basis that one
 * solve ends with is primal feasible for the next objective:
 * fsa_lp_reoptimize() runs phase 2 alone from it. Successive objectives
 * that differ little (the directions of iterative projection) then take a
 * few pivots each.
 *
 * Use:
 *     fsa_lp_setup(lp, n, m_eq, m_in);            zeroes A, b, c; bounds [0, inf)
 *     lp->a[i][j] = ...; lp->b[i] = ...;          j < n
 *     lp->lo[j] = ...; lp->hi[j] = ...; lp->c[j] = ...;
 *     st = fsa_lp_solve(lp, &res);                lp->z[], lp->obj if res is OPTIMAL
 *     st = fsa_lp_reoptimize(lp, c2, &res);       same constraints, objective c2
 *
 * Errors and results: every function returns an fsa_status (status.h):
 * FSA_OK, or FSA_E_ARG for input it cannot take (nothing solved). What a
 * solve found -- an optimum, or that the problem is infeasible, unbounded
 * or took more than max_iter steps -- is not an error: it goes to the
 * caller's fsa_lp_result, written whenever the call returns FSA_OK.
 *
 * Scaling: the tolerances are absolute (FSA_LP_TOL_* or lp->tol_*), so the
 * data should be of order 1 (exact3d writes forces per unit mass).
 *
 * Cost: one step is O(m (n + m_in)) flops (one Gauss-Jordan pivot and one
 * pricing pass; about 0.15 us for 6 rows and 26 columns on the x86-64
 * here); a solve takes O(m) to a few times (m + n) steps in practice, at
 * most max_iter. sizeof(fsa_lp) is about 8 FSA_LP_MAX_ROWS FSA_LP_MAX_COLS
 * plus 41 FSA_LP_MAX_COLS bytes: 7424 bytes with the defaults,
 * caller-owned. Stack: under 400 bytes per call (-fstack-usage on x86-64:
 * solve 112, run 96, finish 120, pivot 64), no recursion.
 */
#ifndef FSA_LP_H
#define FSA_LP_H

#include "fsa/config.h"
#include "fsa/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* FSA_LP_MAX_ROWS (most rows: equalities + inequalities) and
 * FSA_LP_MAX_VARS (most structural variables): config.h. */
/** Columns of the tableau: the structural variables and one slack a row,
 *  rounded up to a multiple of 4 (the pivot updates rows in blocks of 4). */
#define FSA_LP_MAX_COLS ((FSA_LP_MAX_VARS + FSA_LP_MAX_ROWS + 3) / 4 * 4)

/** Consecutive degenerate steps after which Bland's rule takes over. */
#define FSA_LP_DEGENERATE_RUN 8
/** Default bound on the steps of one call. */
#define FSA_LP_DEFAULT_MAX_ITER 400
/** Default tolerances (absolute, for data of order 1). */
#define FSA_LP_TOL_FEAS 1e-9  /**< bound violation allowed, sum of artificials */
#define FSA_LP_TOL_OPT 1e-9   /**< reduced cost counted as zero */
#define FSA_LP_TOL_PIVOT 1e-9 /**< tableau entry counted as zero in a ratio test */

/** What a solve found (a result, not an error: the call returned FSA_OK). */
typedef enum fsa_lp_result {
    FSA_LP_OPTIMAL = 0,     /**< z maximises c . z (z, obj set) */
    FSA_LP_INFEASIBLE = 1,  /**< phase 1 minimum > tol_feas: no z satisfies the rows and bounds */
    FSA_LP_UNBOUNDED = 2,   /**< c . z grows without bound (z: the last feasible vertex) */
    FSA_LP_ITER_LIMIT = 3   /**< max_iter steps: z is feasible only if phase 2 was reached */
} fsa_lp_result;

/** Caller-owned problem and solver state (fill between setup and solve). */
typedef struct fsa_lp {
    int n, m_eq, m_in;      /**< sizes (fsa_lp_setup) */
    double a[FSA_LP_MAX_ROWS][FSA_LP_MAX_COLS]; /**< in: A (columns < n); then the tableau */
    double b[FSA_LP_MAX_ROWS];   /**< in: right-hand sides; then the basic values */
    double lo[FSA_LP_MAX_COLS];  /**< bounds (slack bounds are set by the solver) */
    double hi[FSA_LP_MAX_COLS];
    double c[FSA_LP_MAX_COLS];   /**< objective, maximised (columns < n) */
    double z[FSA_LP_MAX_COLS];   /**< out: solution (structural, then slacks) */
    double obj;                  /**< out: c . z */
    int iterations;              /**< out: steps of the last call */
    int max_iter;                /**< steps allowed per call (default FSA_LP_DEFAULT_MAX_ITER) */
    double tol_feas, tol_opt, tol_pivot; /**< tolerances (defaults FSA_LP_TOL_*) */
    /* Solver state (read only). */
    double d[FSA_LP_MAX_COLS];   /**< reduced costs */
    double rhs[FSA_LP_MAX_ROWS]; /**< B^-1 b (the basic values are recomputed from it) */
    int basis[FSA_LP_MAX_ROWS];  /**< basic column of each row; -1: its artificial */
    signed char state[FSA_LP_MAX_COLS]; /**< nonbasic fixed / at lo / at hi / free at 0, or basic */
    int feasible;                /**< 1 while a primal feasible basis is held */
} fsa_lp;

/**
 * Start a problem: sizes, A = 0, b = 0, c = 0, bounds 0 <= z < +inf,
 * max_iter and tolerances at their defaults.
 * @return FSA_OK, or FSA_E_ARG for NULL, n < 1, m_eq or m_in < 0, or sizes
 *         beyond FSA_LP_MAX_VARS / FSA_LP_MAX_ROWS (lp untouched).
 *         O(m x FSA_LP_MAX_COLS) writes.
 */
fsa_status fsa_lp_setup(fsa_lp *lp, int n, int m_eq, int m_in);

/**
 * Solve from scratch (two phases). Consumes a and b (see the file comment).
 * *result (required): FSA_LP_OPTIMAL (z, obj set), FSA_LP_INFEASIBLE,
 * FSA_LP_UNBOUNDED or FSA_LP_ITER_LIMIT.
 * @return FSA_OK (*result written), or FSA_E_ARG (NULL lp or result, sizes
 *         out of range, max_iter < 0, tol_pivot not > 0, lo > hi, a bound
 *         infinite on its wrong side, non-finite data: nothing consumed,
 *         *result untouched).
 * Cost: at most max_iter steps of O(m (n + m_in)) flops each, about
 * 0.15 us a step for 6 rows and 26 columns (file comment).
 */
fsa_status fsa_lp_solve(fsa_lp *lp, fsa_lp_result *result);

/**
 * Maximise a new objective c (n entries, copied into lp->c; NULL: lp->c as
 * the caller has just written it) over the same constraints, by phase 2
 * from the basis the previous call ended with (which must have reached
 * phase 2: lp->feasible). O(m n) to price, then the pivots.
 * *result (required): as fsa_lp_solve's (INFEASIBLE does not occur).
 * @return FSA_OK (*result written), or FSA_E_ARG (NULL lp or result, no
 *         feasible basis, a non-finite objective coefficient: *result
 *         untouched, the basis kept; lp->c holds c up to that entry).
 */
fsa_status fsa_lp_reoptimize(fsa_lp *lp, const double *c, fsa_lp_result *result);

/**
 * Objective sensitivity in a plane of two variables: for an objective
 * c = d0[0] e_j0 + d0[1] e_j1 (unit d0; the last call's, whose result was
 * FSA_LP_OPTIMAL), the arc of unit directions d for which the current
 * basis stays optimal -- every reduced cost keeps its optimal sign, so the
 * current z maximises d . (z_j0, z_j1) for every d on it. The arc runs
 * counter-clockwise from cw to ccw, contains d0, and is at most pi to each
 * side of it (a full circle when nothing limits it). Iterative projection
 * uses it as the vertex's known normal cone: adjacent vertices whose arcs
 * meet span an edge with no further LP. O(m + n + m_in); stack < 100 bytes.
 * @return FSA_OK, or FSA_E_ARG for NULL, bad indices (outside 0..n-1, or
 *         j0 == j1) or no feasible basis (cw, ccw untouched).
 */
fsa_status fsa_lp_objective_arc(const fsa_lp *lp, int j0, int j1, const double d0[2],
                                double cw[2], double ccw[2]);

#ifdef __cplusplus
}
#endif

#endif /* FSA_LP_H */
