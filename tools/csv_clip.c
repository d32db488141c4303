/* csv_clip: raw half-planes -> polygons -> controllable sets (csv_clip.h). */
#include "csv_clip.h"

/* Omega_k's vertices (what the pass reads; not the 648-byte struct). */
static void csv_polygon(const void *ctx, int k, fsa_polygon *out)
{
    const fsa_polygon *p = &((const csv_window *)ctx)->poly[k];
    int i;
    out->n = p->n;
    for (i = 0; i < p->n; ++i) {
        out->u[i] = p->u[i];
        out->x[i] = p->x[i];
        out->label[i] = p->label[i];
    }
}

static double csv_s(const void *ctx, int k)
{
    return ((const csv_window *)ctx)->c->s[k];
}

void csv_window_init(csv_window *w, const fsa_constraints *c, fsa_polygon *poly)
{
    w->c = c;
    w->poly = poly;
    w->in.ctx = w;
    w->in.polygon = csv_polygon;
    w->in.s = csv_s;
}

/* Half-planes normalised at a time (fsa_polygon_clip_all's batch). */
#define CSV_CHUNK 64

/* Normalise rows [r, r + m) of c into hp (fsa_halfplane_make); returns how
 * many normalised. A row with (a, b) = 0 is c <= 0: with c > 0 nothing is
 * feasible (*infeasible = 1); a non-finite one is skipped. */
static int csv_rows(const fsa_constraints *c, int r, int m, fsa_halfplane *hp, int *infeasible)
{
    int i, nh = 0;
    for (i = 0; i < m; ++i) {
        const double *row = &c->abc[3 * (r + i)];
        if (fsa_halfplane_make(row[0], row[1], row[2], 0, &hp[nh]) == FSA_OK) {
            nh++;
        } else if (row[2] > 0.0) {
            *infeasible = 1;
        }
    }
    return nh;
}

int csv_build_clips(const csv_window *w)
{
    const fsa_constraints *c = w->c;
    int k;
    for (k = 0; k < c->n_points; ++k) {
        fsa_halfplane hp[CSV_CHUNK];
        fsa_polygon *p = &w->poly[k];
        int r, infeasible = 0;
        (void)fsa_polygon_box(p, -CSV_BOX_U, CSV_BOX_U, 0.0, CSV_BOX_X);
        for (r = c->first[k]; r < c->first[k + 1] && !infeasible; r += CSV_CHUNK) {
            int m = c->first[k + 1] - r < CSV_CHUNK ? c->first[k + 1] - r : CSV_CHUNK;
            int nh = csv_rows(c, r, m, hp, &infeasible);
            if (!infeasible && fsa_polygon_clip_all(p, hp, nh, CSV_EPS, NULL) != FSA_OK) {
                return -1 - k;
            }
        }
        if (infeasible) {
            p->n = 0; /* 0 a + 0 b + c <= 0 with c > 0 */
        }
    }
    return 0;
}

/* Rows past the first FSA_POLY_ROWS_MAX of a point: clipped one batch at a
 * time, as csv_build_clips does (a file may give a point any number). */
static int csv_clip_rest(const fsa_constraints *c, int r, int end, fsa_polygon *p)
{
    for (; r < end && p->n > 0; r += CSV_CHUNK) {
        fsa_halfplane hp[CSV_CHUNK];
        int m = end - r < CSV_CHUNK ? end - r : CSV_CHUNK, infeasible = 0;
        int nh = csv_rows(c, r, m, hp, &infeasible);
        if (infeasible) {
            p->n = 0;
        } else if (fsa_polygon_clip_all(p, hp, nh, CSV_EPS, NULL) != FSA_OK) {
            return -1;
        }
    }
    return 0;
}

int csv_build(const csv_window *w)
{
    const fsa_constraints *c = w->c;
    int k;
    for (k = 0; k < c->n_points; ++k) {
        int r = c->first[k], n = c->first[k + 1] - r;
        int m = n < FSA_POLY_ROWS_MAX ? n : FSA_POLY_ROWS_MAX;
        if (fsa_polygon_from_rows(&w->poly[k], -CSV_BOX_U, CSV_BOX_U, 0.0, CSV_BOX_X,
                                  &c->abc[3 * r], NULL, m, CSV_EPS) != FSA_OK ||
            csv_clip_rest(c, r + m, r + n, &w->poly[k]) != 0) {
            return -1 - k;
        }
    }
    return 0;
}

fsa_status csv_pass(const csv_window *w, fsa_interval *K, int *kept)
{
    return fsa_reach_profile_arrays(w->poly, w->c->s, w->c->n_points, 0.0, K, kept);
}

fsa_status csv_pass_callbacks(const csv_window *w, fsa_interval *K, int *kept)
{
    return fsa_reach_profile(&w->in, w->c->n_points, 0.0, K, kept);
}

fsa_status csv_pass_rows(const fsa_constraints *c, fsa_interval *K, int *kept)
{
    fsa_reach_rows r;
    r.abc = c->abc;
    r.first = c->first;
    r.s = c->s;
    r.u_min = -CSV_BOX_U;
    r.u_max = CSV_BOX_U;
    r.x_min = 0.0;
    r.x_max = CSV_BOX_X;
    r.eps = CSV_EPS;
    return fsa_reach_profile_rows(&r, c->n_points, 0.0, K, kept);
}
