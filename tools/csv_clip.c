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

/* The core's clip, row by row in order, stopping at the first error. */
static fsa_status core_clip_all(fsa_polygon *p, const fsa_halfplane *hp, int m)
{
    int i;
    for (i = 0; i < m; ++i) {
        fsa_status st = fsa_polygon_clip(p, &hp[i], CSV_EPS);
        if (st != FSA_OK) {
            return st;
        }
    }
    return FSA_OK;
}

int csv_build(const csv_window *w)
{
    const fsa_constraints *c = w->c;
    int k;
    for (k = 0; k < c->n_points; ++k) {
        fsa_halfplane hp[CSV_CHUNK];
        fsa_polygon *p = &w->poly[k];
        int r, m = 0;
        fsa_status st = FSA_OK;
        (void)fsa_polygon_box(p, -CSV_BOX_U, CSV_BOX_U, 0.0, CSV_BOX_X);
        for (r = c->first[k]; r <= c->first[k + 1] && st == FSA_OK; ++r) {
            if (r < c->first[k + 1]) {
                const double *row = &c->abc[3 * r];
                fsa_status mk = fsa_halfplane_make(row[0], row[1], row[2], 0, &hp[m]);
                if (mk == FSA_OK) {
                    m++;
                } else if (row[2] > 0.0) {
                    p->n = 0; /* 0 a + 0 b + c <= 0 with c > 0 */
                }
            }
            if (m == CSV_CHUNK || (r == c->first[k + 1] && m > 0)) {
                st = core_clip_all(p, hp, m);
                m = 0;
            }
        }
        if (st != FSA_OK) {
            return -1 - k;
        }
    }
    return 0;
}

fsa_status csv_pass(const csv_window *w, fsa_interval *K, int *kept)
{
    return fsa_reach_profile(&w->in, w->c->n_points, 0.0, K, kept);
}
