/* fsa-bench's GLPK baseline (see bench_glpk.h). */
#include "bench_glpk.h"

#include <math.h>

/* The LP of a set of planes (mask: bit p = plane p). Unknowns: sdd,
 * x = sd^2, then 4 force coordinates phi per plane (contact 0 d1, d2,
 * contact 1 d1, d2); GLPK indices are 1-based. Rows: the plane's 3
 * equations of motion E phi - U sdd - V x = Q, and for a cone plane the 4
 * rows +-phi_t - mu phi_n <= 0; phi_n >= 0 and the yaw box |phi| <= mu N are
 * column bounds. The total (all three planes): 14 columns, 17 rows. Built
 * from the fsa_plane_build output as planes.h defines it, not from planes.c. */

static void lp_put(lp_data *d, int r, int c, double v)
{
    if (v != 0.0) {
        d->ne++;
        d->ia[d->ne] = r;
        d->ja[d->ne] = c;
        d->ar[d->ne] = v;
    }
}

static void lp_col(lp_data *d, int c, double lo, double hi)
{
    d->col_type[c] = lo == hi ? GLP_FX : (isinf(lo) && isinf(hi) ? GLP_FR : (isinf(hi) ? GLP_LO : GLP_DB));
    d->col_lo[c] = isinf(lo) ? 0.0 : lo;
    d->col_hi[c] = isinf(hi) ? 0.0 : hi;
}

void lp_build(const fsa_vehicle *v, const fsa_plane_problem pp[FSA_PLANES], double box,
                     unsigned mask, lp_data *d)
{
    int p, row = 0, col = COL_X, i;
    d->ne = 0;
    lp_col(d, COL_SDD, -box, box);
    lp_col(d, COL_X, 0.0, v->v_max_mps * v->v_max_mps);
    for (p = 0; p < FSA_PLANES; ++p) {
        const fsa_plane_problem *q = &pp[p];
        double u[3], vv[3], g[3];
        int r, c0 = col + 1;
        if (!(mask & (1u << p))) {
            continue;
        }
        col += 4;
        u[0] = q->mass_kg * q->t.a; u[1] = q->mass_kg * q->t.b; u[2] = q->inertia_kgm2 * q->w_s;
        vv[0] = q->mass_kg * q->k.a; vv[1] = q->mass_kg * q->k.b; vv[2] = q->inertia_kgm2 * q->w_ss;
        g[0] = -q->mass_kg * q->g.a; g[1] = -q->mass_kg * q->g.b; g[2] = 0.0;
        for (r = 0; r < 3; ++r) {
            ++row;
            for (i = 0; i < 2; ++i) {
                const fsa_plane_contact *c = &q->contact[i];
                const fsa_vec2 *dd[2];
                int j;
                dd[0] = &c->d1;
                dd[1] = &c->d2;
                for (j = 0; j < 2; ++j) {
                    double e = r == 0 ? dd[j]->a : (r == 1 ? dd[j]->b : fsa_v2_cross(c->r, *dd[j]));
                    lp_put(d, row, c0 + 2 * i + j, e);
                }
            }
            lp_put(d, row, COL_SDD, -u[r]);
            lp_put(d, row, COL_X, -vv[r]);
            d->row_type[row] = GLP_FX;
            d->row_lo[row] = d->row_hi[row] = g[r];
        }
        for (i = 0; i < 2; ++i) {
            const fsa_plane_contact *c = &q->contact[i];
            int n1 = c0 + 2 * i, n2 = c0 + 2 * i + 1;
            if (q->friction == FSA_FRICTION_BOX) {
                lp_col(d, n1, -c->mu1 * c->load_n, c->mu1 * c->load_n);
                lp_col(d, n2, -c->mu2 * c->load_n, c->mu2 * c->load_n);
            } else {
                int sg;
                lp_col(d, n1, 0.0, INFINITY);
                lp_col(d, n2, -INFINITY, INFINITY);
                for (sg = -1; sg <= 1; sg += 2) {
                    ++row;
                    lp_put(d, row, n2, (double)sg);
                    lp_put(d, row, n1, -c->mu2);
                    d->row_type[row] = GLP_UP;
                    d->row_lo[row] = 0.0;
                    d->row_hi[row] = 0.0;
                }
            }
        }
    }
    d->n_rows = row;
    d->n_cols = col;
}

void lp_load(glp_prob *lp, const lp_data *d)
{
    int i;
    for (i = 1; i <= d->n_rows; ++i) {
        glp_set_row_bnds(lp, i, d->row_type[i], d->row_lo[i], d->row_hi[i]);
    }
    for (i = 1; i <= d->n_cols; ++i) {
        glp_set_col_bnds(lp, i, d->col_type[i], d->col_lo[i], d->col_hi[i]);
    }
    glp_load_matrix(lp, d->ne, d->ia, d->ja, d->ar);
}

/* One simplex solve; retries from the standard basis if the warm basis
 * is unusable. Returns 1 optimal (value in *val), 0 infeasible, -1 error. */
static int lp_solve(glp_prob *lp, const glp_smcp *parm, double *val)
{
    int ret = glp_simplex(lp, parm), st;
    if (ret != 0) {
        glp_std_basis(lp);
        ret = glp_simplex(lp, parm);
    }
    if (ret != 0) {
        return -1;
    }
    st = glp_get_status(lp);
    if (st == GLP_OPT) {
        *val = glp_get_obj_val(lp);
        return 1;
    }
    return st == GLP_NOFEAS ? 0 : -1;
}

/* The 3 LPs: DSM^2 = max x; SSM from min and max sdd with x fixed to 0
 * (docs/model.md §Margins, eqs. 46-47; box-bound SSM reported as INFINITY, as fsa does). */
int lp_margins(glp_prob *lp, const glp_smcp *parm, double box, double *dsm, double *ssm)
{
    double xmax = 0.0, lo = 0.0, hi = 0.0;
    int r;
    glp_set_obj_coef(lp, COL_SDD, 0.0);
    glp_set_obj_coef(lp, COL_X, 1.0);
    glp_set_obj_dir(lp, GLP_MAX);
    r = lp_solve(lp, parm, &xmax);
    *dsm = 0.0;
    *ssm = 0.0;
    if (r <= 0) {
        return r; /* 0: empty FSA */
    }
    *dsm = xmax > 0.0 ? sqrt(xmax) : 0.0;
    glp_set_col_bnds(lp, COL_X, GLP_FX, 0.0, 0.0);
    glp_set_obj_coef(lp, COL_X, 0.0);
    glp_set_obj_coef(lp, COL_SDD, 1.0);
    glp_set_obj_dir(lp, GLP_MIN);
    r = lp_solve(lp, parm, &lo);
    if (r < 0) {
        return -1;
    }
    if (r == 1) {
        glp_set_obj_dir(lp, GLP_MAX);
        if (lp_solve(lp, parm, &hi) != 1) {
            return -1;
        }
        if (hi > 0.0 && lo < 0.0) {
            *ssm = hi <= -lo ? hi : -lo;
            if (*ssm >= box * (1.0 - 1e-12)) {
                *ssm = INFINITY;
            }
        }
    }
    return 1;
}

/* Fresh problem: create, load, 3 solves (warm between them), delete. */
int lp_fresh(const fsa_vehicle *v, const fsa_plane_problem pp[FSA_PLANES], double box,
                    unsigned mask, const glp_smcp *parm, double *dsm, double *ssm)
{
    lp_data d;
    glp_prob *lp;
    int r;
    lp_build(v, pp, box, mask, &d);
    lp = glp_create_prob();
    glp_add_rows(lp, d.n_rows);
    glp_add_cols(lp, d.n_cols);
    lp_load(lp, &d);
    r = lp_margins(lp, parm, box, dsm, ssm);
    glp_delete_prob(lp);
    return r;
}

int build_planes(const fsa_vehicle *v, const fsa_path_point *pt, fsa_plane_problem pp[FSA_PLANES])
{
    int p;
    for (p = 0; p < FSA_PLANES; ++p) {
        if (fsa_plane_build(v, pt, (fsa_plane_id)p, &pp[p]) != FSA_OK) {
            return -1;
        }
    }
    return 0;
}
