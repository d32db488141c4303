/* fsa-bench's GLPK baseline: the total FSA's (and each plane's) DSM and
 * SSM as linear programs over the plane problems of planes.h, solved by
 * GLPK's simplex (docs/model.md §Margins, eqs. 46-47), the same-process peer fsa-bench
 * times the fsa core against (lp_ratio). Built from fsa_plane_build's
 * output as planes.h defines it, not from planes.c. Tool code: GLPK,
 * no core rules. */
#ifndef FSA_BENCH_GLPK_H
#define FSA_BENCH_GLPK_H

#include <glpk.h>

#include "fsa/planes.h"
#include "fsa/vehicle.h"

/* Unknowns: sdd, x = sd^2, then 4 force coordinates phi per plane
 * (contact 0 d1, d2, contact 1 d1, d2); GLPK indices are 1-based. The
 * total (all three planes): 14 columns, 17 rows. */
#define COL_SDD 1
#define COL_X 2
#define LP_MAX_COLS 14
#define LP_MAX_ROWS 17
#define LP_MAX_NZ 80
#define MASK_ALL 7u

typedef struct lp_data {
    int n_rows, n_cols, ne;
    int ia[1 + LP_MAX_NZ], ja[1 + LP_MAX_NZ];
    double ar[1 + LP_MAX_NZ];
    int row_type[1 + LP_MAX_ROWS];
    double row_lo[1 + LP_MAX_ROWS], row_hi[1 + LP_MAX_ROWS];
    int col_type[1 + LP_MAX_COLS];
    double col_lo[1 + LP_MAX_COLS], col_hi[1 + LP_MAX_COLS];
} lp_data;

/* The LP of a set of planes (mask: bit p = plane p), sdd in [-box, box]. */
void lp_build(const fsa_vehicle *v, const fsa_plane_problem pp[FSA_PLANES], double box,
              unsigned mask, lp_data *d);
/* Load d's bounds and matrix into lp (rows and columns added already). */
void lp_load(glp_prob *lp, const lp_data *d);
/* The 3 LPs: DSM^2 = max x; SSM from min and max sdd with x fixed to 0
 * (box-bound SSM reported as INFINITY, as fsa does). Returns 1 solved, 0
 * empty FSA, -1 error. */
int lp_margins(glp_prob *lp, const glp_smcp *parm, double box, double *dsm, double *ssm);
/* Fresh problem: create, load, 3 solves (warm between them), delete. */
int lp_fresh(const fsa_vehicle *v, const fsa_plane_problem pp[FSA_PLANES], double box,
             unsigned mask, const glp_smcp *parm, double *dsm, double *ssm);
/* The three plane problems of a point; -1 if one cannot be built. */
int build_planes(const fsa_vehicle *v, const fsa_path_point *pt, fsa_plane_problem pp[FSA_PLANES]);

#endif /* FSA_BENCH_GLPK_H */
