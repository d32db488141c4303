/* Small dense LP: the bounded-variable primal simplex, two phases, on a
 * tableau (see fsa/lp.h for the form, the anti-cycling rule and the warm
 * start). Nonbasic variables sit at a bound (or at 0 when free); the values
 * of the basic ones are kept in lp->b and moved explicitly by each step
 * (Chvatal 1983, ch. 8), so the rhs column itself is kept apart (rhs) only
 * to recompute them exactly at the end of a call. */
#include "fsa/lp.h"

#include <math.h>
#include <stddef.h>

/* Column states; bit 0: may increase, bit 1: may decrease. */
enum { FIXED = 0, AT_LO = 1, AT_HI = 2, FREE0 = 3, BASIC = 4 };
#define CAN_UP(s) (((s) & 1) != 0)
#define CAN_DOWN(s) (((s) & 2) != 0)
#define ART (-1)               /* basis[i] = ART: row i's artificial is basic */
#define DEGENERATE_STEP 1e-12  /* a step this short leaves the objective as it was */
#define TIE_REL 1e-12          /* ratio-test ties, relative */
#define DRIVE_OUT_PIVOT 1e-7   /* smallest pivot that may replace a zero artificial */

static int n_cols(const fsa_lp *lp) { return lp->n + lp->m_in; }
static int n_rows(const fsa_lp *lp) { return lp->m_eq + lp->m_in; }
/* Columns rounded up to a multiple of 4 (<= FSA_LP_MAX_COLS, a multiple of
 * 4): the pivot's row updates run over them in blocks of 4, which the
 * compiler vectorises; the padding columns are zero throughout. */
static int padded_cols(const fsa_lp *lp) { return (n_cols(lp) + 3) & ~3; }

fsa_status fsa_lp_setup(fsa_lp *lp, int n, int m_eq, int m_in)
{
    int i, j;
    if (lp == NULL || n < 1 || n > FSA_LP_MAX_VARS || m_eq < 0 || m_in < 0 ||
        m_eq + m_in > FSA_LP_MAX_ROWS) {
        return FSA_E_ARG;
    }
    lp->n = n;
    lp->m_eq = m_eq;
    lp->m_in = m_in;
    for (i = 0; i < m_eq + m_in; ++i) {
        for (j = 0; j < n; ++j) {
            lp->a[i][j] = 0.0;
        }
        lp->b[i] = 0.0;
    }
    for (j = 0; j < FSA_LP_MAX_COLS; ++j) {
        lp->lo[j] = 0.0;
        lp->hi[j] = INFINITY;
        lp->c[j] = 0.0;
        lp->z[j] = 0.0;
    }
    lp->obj = 0.0;
    lp->iterations = 0;
    lp->max_iter = FSA_LP_DEFAULT_MAX_ITER;
    lp->tol_feas = FSA_LP_TOL_FEAS;
    lp->tol_opt = FSA_LP_TOL_OPT;
    lp->tol_pivot = FSA_LP_TOL_PIVOT;
    lp->feasible = 0;
    return FSA_OK;
}

/* Finite data, lo <= hi, and neither bound infinite on its wrong side. */
static int data_ok(const fsa_lp *lp)
{
    int i, j;
    if (lp->n < 1 || lp->n > FSA_LP_MAX_VARS || lp->m_eq < 0 || lp->m_in < 0 ||
        n_rows(lp) > FSA_LP_MAX_ROWS || !(lp->max_iter >= 0) || !(lp->tol_pivot > 0.0)) {
        return 0;
    }
    for (j = 0; j < lp->n; ++j) {
        if (isnan(lp->lo[j]) || isnan(lp->hi[j]) || lp->lo[j] > lp->hi[j] ||
            lp->lo[j] == INFINITY || lp->hi[j] == -INFINITY || !isfinite(lp->c[j])) {
            return 0;
        }
    }
    for (i = 0; i < n_rows(lp); ++i) {
        if (!isfinite(lp->b[i])) {
            return 0;
        }
        for (j = 0; j < lp->n; ++j) {
            if (!isfinite(lp->a[i][j])) {
                return 0;
            }
        }
    }
    return 1;
}

/* Where a nonbasic variable starts: its finite lower bound, else its upper
 * bound, else 0 (free). */
static void start_nonbasic(fsa_lp *lp, int j)
{
    if (isfinite(lp->lo[j])) {
        lp->state[j] = lp->lo[j] == lp->hi[j] ? FIXED : AT_LO;
        lp->z[j] = lp->lo[j];
    } else if (isfinite(lp->hi[j])) {
        lp->state[j] = AT_HI;
        lp->z[j] = lp->hi[j];
    } else {
        lp->state[j] = FREE0;
        lp->z[j] = 0.0;
    }
}

static void negate_row(fsa_lp *lp, int i)
{
    int j;
    for (j = 0; j < n_cols(lp); ++j) {
        lp->a[i][j] = -lp->a[i][j];
    }
    lp->rhs[i] = -lp->rhs[i];
}

/* Phase 1 start: slack columns added; each row's basic variable is its
 * slack if that is feasible, else its artificial (the row negated so that
 * the artificial, coefficient +1, is >= 0). */
static void init_basis(fsa_lp *lp)
{
    int i, j;
    for (j = 0; j < lp->n; ++j) {
        start_nonbasic(lp, j);
    }
    for (i = 0; i < n_rows(lp); ++i) {
        double r = lp->b[i];
        for (j = 0; j < lp->n; ++j) {
            r -= lp->a[i][j] * lp->z[j];
        }
        for (j = lp->n; j < padded_cols(lp); ++j) {
            lp->a[i][j] = 0.0;
        }
        lp->rhs[i] = lp->b[i];
        lp->basis[i] = ART;
        lp->b[i] = fabs(r);
        if (i >= lp->m_eq) {
            int s = lp->n + i - lp->m_eq;
            lp->a[i][s] = 1.0;
            lp->lo[s] = 0.0;
            lp->hi[s] = INFINITY;
            start_nonbasic(lp, s);
            if (r >= 0.0) {
                lp->basis[i] = s;
                lp->state[s] = BASIC;
                continue;
            }
        }
        if (r < 0.0) {
            negate_row(lp, i);
        }
    }
}

/* Cost of row i's basic variable in phase 1 (-1 per artificial) or 2. */
static double basic_cost(const fsa_lp *lp, int i, int phase)
{
    int k = lp->basis[i];
    if (k == ART) {
        return phase == 1 ? -1.0 : 0.0;
    }
    return phase == 2 && k < lp->n ? lp->c[k] : 0.0;
}

/* d_j = c_j - c_B . (B^-1 A)_j for every column. */
static void reduced_costs(fsa_lp *lp, int phase)
{
    int i, j, nc = n_cols(lp);
    for (j = 0; j < padded_cols(lp); ++j) {
        lp->d[j] = phase == 2 && j < lp->n ? lp->c[j] : 0.0;
    }
    for (i = 0; i < n_rows(lp); ++i) {
        double cb = basic_cost(lp, i, phase);
        if (cb != 0.0) {
            for (j = 0; j < nc; ++j) {
                lp->d[j] -= cb * lp->a[i][j];
            }
        }
    }
    for (i = 0; i < n_rows(lp); ++i) {
        if (lp->basis[i] != ART) {
            lp->d[lp->basis[i]] = 0.0;
        }
    }
}

/* The entering column and its direction (+1 up, -1 down), -1 at the
 * optimum: the largest |d_j| (Dantzig), or the first improving j (Bland).
 * A fixed nonbasic column (lo = hi) cannot move and is skipped. */
static int price(const fsa_lp *lp, int bland, int *dir)
{
    int j, q = -1, nc = n_cols(lp);
    double best = lp->tol_opt;
    const double *d = lp->d;
    const signed char *state = lp->state;
    for (j = 0; j < nc; ++j) {
        double dj = d[j];
        int s = state[j];
        if (dj > best && CAN_UP(s)) {
            best = dj;
            q = j;
            *dir = 1;
        } else if (-dj > best && CAN_DOWN(s)) {
            best = -dj;
            q = j;
            *dir = -1;
        } else {
            continue;
        }
        if (bland) {
            break;
        }
    }
    return q;
}

/* Bounds of row i's basic variable; an artificial is >= 0 in phase 1 and
 * fixed at 0 in phase 2. */
static double basic_lo(const fsa_lp *lp, int i)
{
    return lp->basis[i] == ART ? 0.0 : lp->lo[lp->basis[i]];
}
static double basic_hi(const fsa_lp *lp, int i, int phase)
{
    if (lp->basis[i] == ART) {
        return phase == 1 ? INFINITY : 0.0;
    }
    return lp->hi[lp->basis[i]];
}

/* Index order of Bland's rule (artificials last). */
static int var_index(const fsa_lp *lp, int i)
{
    return lp->basis[i] == ART ? n_cols(lp) + i : lp->basis[i];
}

/* Does row i (step ti, pivot |al|) beat the current choice r (step t,
 * pivot piv)? Shorter steps win; ties go to the bound flip (r = -1), then
 * to the larger pivot or, under Bland's rule, the smaller index. */
static int blocks_first(const fsa_lp *lp, int i, double ti, double al, int r, double t,
                        double piv, int bland)
{
    double tie = TIE_REL * (1.0 + (isfinite(t) ? t : 0.0));
    if (ti < t - tie) {
        return 1;
    }
    if (ti > t + tie || r < 0) {
        return 0;
    }
    return bland ? var_index(lp, i) < var_index(lp, r) : al > piv;
}

/* Ratio test: the step *t of entering q in direction dir and the row that
 * blocks it, or -1 when q reaches its own other bound first (a bound flip;
 * *t = INFINITY when nothing blocks at all). */
static int ratio(const fsa_lp *lp, int q, int dir, int bland, int phase, double *t)
{
    int i, r = -1;
    double piv = 0.0;
    *t = lp->hi[q] - lp->lo[q];
    for (i = 0; i < n_rows(lp); ++i) {
        double al = dir * lp->a[i][q], bound, ti;
        if (fabs(al) <= lp->tol_pivot) {
            continue;
        }
        bound = al > 0.0 ? basic_lo(lp, i) : basic_hi(lp, i, phase);
        if (!isfinite(bound)) {
            continue;
        }
        ti = (lp->b[i] - bound) / al;
        ti = ti > 0.0 ? ti : 0.0;
        if (blocks_first(lp, i, ti, fabs(al), r, *t, piv, bland)) {
            r = i;
            *t = ti;
            piv = fabs(al);
        }
    }
    return r;
}

/* Gauss-Jordan pivot on (r, q): column q becomes the unit column e_r, in
 * the tableau, the reduced costs and the rhs. The row pointers are
 * restrict-qualified (distinct rows never overlap) so that the update
 * vectorises; it is the inner loop of the whole solver. */
static void eliminate(double *restrict row, const double *restrict pr, double f, int nc)
{
    int j;
    for (j = 0; j < nc; j += 4) { /* nc is a multiple of 4 (padded_cols) */
        row[j] -= f * pr[j];
        row[j + 1] -= f * pr[j + 1];
        row[j + 2] -= f * pr[j + 2];
        row[j + 3] -= f * pr[j + 3];
    }
}

static void pivot(fsa_lp *lp, int r, int q)
{
    int i, j, nc = padded_cols(lp), m = n_rows(lp);
    double *pr = lp->a[r], inv = 1.0 / pr[q], f;
    for (j = 0; j < nc; ++j) {
        pr[j] *= inv;
    }
    lp->rhs[r] *= inv;
    pr[q] = 1.0;
    for (i = 0; i < m; ++i) {
        f = lp->a[i][q];
        if (i != r && f != 0.0) {
            eliminate(lp->a[i], pr, f, nc);
            lp->rhs[i] -= f * lp->rhs[r];
            lp->a[i][q] = 0.0;
        }
    }
    f = lp->d[q];
    if (f != 0.0) {
        eliminate(lp->d, pr, f, nc);
    }
    lp->d[q] = 0.0;
    lp->basis[r] = q;
    lp->state[q] = BASIC;
}

/* Move q by dir * t; the blocking row r's variable leaves at the bound it
 * reached (an artificial is dropped), or q flips to its other bound. */
static void step(fsa_lp *lp, int q, int dir, int r, double t)
{
    int i, k;
    double dq = dir * t;
    for (i = 0; i < n_rows(lp); ++i) {
        lp->b[i] -= lp->a[i][q] * dq;
    }
    if (r < 0) {
        lp->state[q] = dir > 0 ? AT_HI : AT_LO;
        lp->z[q] = dir > 0 ? lp->hi[q] : lp->lo[q];
        return;
    }
    k = lp->basis[r];
    if (k != ART) {
        int to_lo = dir * lp->a[r][q] > 0.0;
        lp->state[k] = lp->lo[k] == lp->hi[k] ? FIXED : to_lo ? AT_LO : AT_HI;
        lp->z[k] = to_lo ? lp->lo[k] : lp->hi[k];
    }
    lp->b[r] = lp->z[q] + dq;
    pivot(lp, r, q);
}

/* Simplex steps of one phase until optimal, unbounded or out of steps. */
static fsa_lp_result run(fsa_lp *lp, int phase)
{
    int degenerate = 0;
    while (lp->iterations < lp->max_iter) {
        int dir = 1, r, q = price(lp, degenerate >= FSA_LP_DEGENERATE_RUN, &dir);
        double t;
        if (q < 0) {
            return FSA_LP_OPTIMAL;
        }
        r = ratio(lp, q, dir, degenerate >= FSA_LP_DEGENERATE_RUN, phase, &t);
        if (!isfinite(t)) {
            return FSA_LP_UNBOUNDED;
        }
        step(lp, q, dir, r, t);
        ++lp->iterations;
        degenerate = t <= DEGENERATE_STEP ? degenerate + 1 : 0;
    }
    return FSA_LP_ITER_LIMIT;
}

/* End of phase 1: replace each artificial still basic (at zero) by a
 * nonbasic column with a usable pivot; one without any marks a redundant
 * equality and stays, fixed at 0. */
static void drive_out_artificials(fsa_lp *lp)
{
    int i, j;
    for (i = 0; i < n_rows(lp); ++i) {
        int q = -1;
        double best = DRIVE_OUT_PIVOT;
        if (lp->basis[i] != ART) {
            continue;
        }
        for (j = 0; j < n_cols(lp); ++j) {
            if (lp->state[j] != BASIC && fabs(lp->a[i][j]) > best) {
                best = fabs(lp->a[i][j]);
                q = j;
            }
        }
        if (q >= 0) {
            lp->b[i] = lp->z[q];
            pivot(lp, i, q);
        }
    }
}

/* Basic values recomputed from the rhs (no drift), the solution and c . z.
 * Only the nonbasic columns away from 0 contribute (most sit at 0). */
static void finish(fsa_lp *lp)
{
    int i, j, k, nz = 0, nonzero[FSA_LP_MAX_COLS];
    for (j = 0; j < n_cols(lp); ++j) {
        if (lp->state[j] != BASIC && lp->z[j] != 0.0) {
            nonzero[nz++] = j;
        }
    }
    for (i = 0; i < n_rows(lp); ++i) {
        double v = lp->rhs[i];
        for (k = 0; k < nz; ++k) {
            v -= lp->a[i][nonzero[k]] * lp->z[nonzero[k]];
        }
        lp->b[i] = v;
        if (lp->basis[i] != ART) {
            lp->z[lp->basis[i]] = v;
        }
    }
    lp->obj = 0.0;
    for (j = 0; j < lp->n; ++j) {
        lp->obj += lp->c[j] * lp->z[j];
    }
}

static fsa_lp_result phase2(fsa_lp *lp)
{
    fsa_lp_result st;
    reduced_costs(lp, 2);
    st = run(lp, 2);
    finish(lp);
    return st;
}

/* Sum of the artificials' values (the phase 1 objective, negated). */
static double infeasibility(const fsa_lp *lp)
{
    int i;
    double w = 0.0;
    for (i = 0; i < n_rows(lp); ++i) {
        w += lp->basis[i] == ART ? lp->b[i] : 0.0;
    }
    return w;
}

/* Largest |b_i|, before phase 1: the scale of the infeasibility test. */
static double rhs_scale(const fsa_lp *lp)
{
    int i;
    double s = 1.0;
    for (i = 0; i < n_rows(lp); ++i) {
        s = fabs(lp->b[i]) > s ? fabs(lp->b[i]) : s;
    }
    return s;
}

fsa_status fsa_lp_solve(fsa_lp *lp, fsa_lp_result *result)
{
    fsa_lp_result st;
    double scale;
    if (lp == NULL || result == NULL || !data_ok(lp)) {
        return FSA_E_ARG;
    }
    scale = rhs_scale(lp);
    lp->feasible = 0;
    lp->iterations = 0;
    init_basis(lp);
    reduced_costs(lp, 1);
    st = run(lp, 1);
    finish(lp);
    if (st != FSA_LP_OPTIMAL) {
        *result = FSA_LP_ITER_LIMIT; /* phase 1 is bounded: only the step limit stops it */
    } else if (infeasibility(lp) > lp->tol_feas * scale) {
        *result = FSA_LP_INFEASIBLE;
    } else {
        drive_out_artificials(lp);
        lp->feasible = 1;
        *result = phase2(lp);
    }
    return FSA_OK;
}

fsa_status fsa_lp_reoptimize(fsa_lp *lp, const double *c, fsa_lp_result *result)
{
    int j;
    if (lp == NULL || result == NULL || !lp->feasible) {
        return FSA_E_ARG;
    }
    for (j = 0; j < lp->n; ++j) {
        lp->c[j] = c != NULL ? c[j] : lp->c[j];
        if (!isfinite(lp->c[j])) {
            return FSA_E_ARG;
        }
    }
    lp->iterations = 0;
    *result = phase2(lp);
    return FSA_OK;
}

/* Row in which column j is basic, or -1. */
static int basic_row(const fsa_lp *lp, int j)
{
    int i;
    for (i = 0; i < n_rows(lp); ++i) {
        if (lp->basis[i] == j) {
            return i;
        }
    }
    return -1;
}

/* Narrow the arc by one reduced cost g . d that must stay <= 0. Its
 * boundary directions are g turned by -90 deg (counter-clockwise end) and
 * +90 deg (clockwise end); an end is kept when it is nearer to d0 (angle
 * compared through 1 - cos, monotone on [0, pi]). An end that lies on the
 * wrong side of d0 (d0 violates g by less than the optimality tolerance)
 * is d0 itself. */
static void narrow_arc(const double d0[2], double ga, double gb, double cw[2], double ccw[2])
{
    double len = sqrt(ga * ga + gb * gb), e[2][2];
    int s;
    if (!(len > 1e-12)) {
        return;
    }
    e[0][0] = gb / len; /* counter-clockwise end */
    e[0][1] = -ga / len;
    e[1][0] = -gb / len; /* clockwise end */
    e[1][1] = ga / len;
    for (s = 0; s < 2; ++s) {
        double *end = s == 0 ? ccw : cw, side = d0[0] * e[s][1] - d0[1] * e[s][0];
        double cos_new = d0[0] * e[s][0] + d0[1] * e[s][1];
        if ((s == 0 ? side : -side) < 0.0 && cos_new > 0.0) {
            e[s][0] = d0[0];
            e[s][1] = d0[1];
            cos_new = 1.0;
        }
        if (cos_new > d0[0] * end[0] + d0[1] * end[1]) {
            end[0] = e[s][0];
            end[1] = e[s][1];
        }
    }
}

fsa_status fsa_lp_objective_arc(const fsa_lp *lp, int j0, int j1, const double d0[2],
                                double cw[2], double ccw[2])
{
    int j, r0, r1;
    if (lp == NULL || d0 == NULL || cw == NULL || ccw == NULL || !lp->feasible || j0 < 0 ||
        j1 < 0 || j0 >= lp->n || j1 >= lp->n || j0 == j1) {
        return FSA_E_ARG;
    }
    r0 = basic_row(lp, j0);
    r1 = basic_row(lp, j1);
    cw[0] = ccw[0] = -d0[0]; /* pi either way: no limit yet */
    cw[1] = ccw[1] = -d0[1];
    for (j = 0; j < n_cols(lp); ++j) {
        /* d_j(d) = d . (ga, gb): the reduced cost of column j as a linear
         * function of the direction. */
        double ga = (j == j0 ? 1.0 : 0.0) - (r0 >= 0 ? lp->a[r0][j] : 0.0);
        double gb = (j == j1 ? 1.0 : 0.0) - (r1 >= 0 ? lp->a[r1][j] : 0.0);
        int s = lp->state[j];
        if (CAN_UP(s)) { /* may increase: needs d_j <= 0 */
            narrow_arc(d0, ga, gb, cw, ccw);
        }
        if (CAN_DOWN(s)) { /* may decrease: needs d_j >= 0 */
            narrow_arc(d0, -ga, -gb, cw, ccw);
        }
    }
    return FSA_OK;
}
