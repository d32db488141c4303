/* The polygon clip as it was before the fast one (src/polygon.c at the
 * commit that replaced it): Sutherland-Hodgman in place, one half-plane a
 * call, every vertex's side computed and the outside run found by loops.
 * Kept verbatim (names prefixed base_) as fsa-bench's same-process
 * baseline for the clip and as test_geometry's reference: the fast clip
 * must give the same polygons, bit for bit. Include after fsa/polygon.h. */
#ifndef FSA_CLIP_BASELINE_H
#define FSA_CLIP_BASELINE_H

#include <math.h>

#include "fsa/polygon.h"

static int base_same_point(double u0, double x0, double u1, double x1)
{
    double scale = 1.0 + fabs(u0) + fabs(x0);
    return fabs(u0 - u1) <= 1e-12 * scale && fabs(x0 - x1) <= 1e-12 * scale;
}

/* Signed distance of vertex i from h's line (> 0 outside). */
static double base_side(const fsa_polygon *p, const fsa_halfplane *h, int i)
{
    return fsa_halfplane_side(h, p->u[i], p->x[i]);
}

/* A vertex on the line, where the edge from vertex i to vertex j (one
 * inside, one outside; di, dj their sides) crosses it. */
typedef struct base_crossing {
    double u, x;
    int label;
} base_crossing;

static base_crossing base_cross_edge(const fsa_polygon *p, int i, int j, double di, double dj, int label)
{
    base_crossing c;
    double den = di - dj;
    double f = den != 0.0 ? di / den : 0.0;
    f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
    c.u = p->u[i] + f * (p->u[j] - p->u[i]);
    c.x = p->x[i] + f * (p->x[j] - p->x[i]);
    c.label = label;
    return c;
}

static void base_put(fsa_polygon *p, int i, const base_crossing *c)
{
    p->u[i] = c->u;
    p->x[i] = c->x;
    p->label[i] = c->label;
}

/* Move vertices [from, from + count) to start at `to` (ranges may overlap:
 * copied in the safe direction). A loop, not memmove: a few vertices. */
static void base_move_vertex(fsa_polygon *p, int from, int to)
{
    p->u[to] = p->u[from];
    p->x[to] = p->x[from];
    p->label[to] = p->label[from];
}

static void base_move_vertices(fsa_polygon *p, int from, int to, int count)
{
    int i;
    if (to < from) {
        for (i = 0; i < count; ++i) {
            base_move_vertex(p, from + i, to + i);
        }
    } else {
        for (i = count - 1; i >= 0; --i) {
            base_move_vertex(p, from + i, to + i);
        }
    }
}

/* Merge coincident neighbours from vertex i on, as a scan that keeps a
 * vertex only if it is not within 1e-12 (relative) of the last one kept
 * (which then takes the label of the edge that leaves it): up to `last`
 * (the clip's new vertices and the old ones beside them; older neighbours
 * were merged when they were made), and on while the last step merged.
 * Returns the new vertex count. */
static int base_merge_run(fsa_polygon *p, int n, int i, int last)
{
    int merged = 0;
    while ((i < last || merged) && i + 1 < n) {
        merged = base_same_point(p->u[i], p->x[i], p->u[i + 1], p->x[i + 1]);
        if (merged) {
            p->label[i] = p->label[i + 1];
            base_move_vertices(p, i + 2, i + 1, n - i - 2);
            n--;
            last--;
        } else {
            i++;
        }
    }
    return n;
}

static int base_prev_index(int i, int n) { return i == 0 ? n - 1 : i - 1; }
static int base_next_index(int i, int n) { return i == n - 1 ? 0 : i + 1; }

/* The run of vertices outside a clip line: r0..r1 (cyclic), n_out long. */
typedef struct base_out_run {
    int r0, r1, n_out;
} base_out_run;

/* Each vertex's base_side d[i] of h, and the outside run around the deepest
 * vertex (d > eps); 0 if none. For a convex p it is the only one; were p
 * not convex, only that run would be cut (for the core's polygons any
 * other lies within rounding of the line). The sides are computed once
 * (the crossings reuse them). */
static int base_find_run(const fsa_polygon *p, const fsa_halfplane *h, double eps, double d[],
                    base_out_run *r)
{
    int i, k = -1, n = p->n;
    double deepest = eps;
    for (i = 0; i < n; ++i) {
        d[i] = base_side(p, h, i);
        if (d[i] > deepest) {
            deepest = d[i];
            k = i;
        }
    }
    if (k < 0) {
        return 0;
    }
    r->n_out = 1;
    for (r->r0 = k; r->n_out < n && d[base_prev_index(r->r0, n)] > eps; ++r->n_out) {
        r->r0 = base_prev_index(r->r0, n);
    }
    for (r->r1 = k; r->n_out < n && d[base_next_index(r->r1, n)] > eps; ++r->n_out) {
        r->r1 = base_next_index(r->r1, n);
    }
    return 1;
}

/* Replace the run by the two crossings, in place, in the vertex order a
 * scan from vertex 0 produces (so the result matches a copying clip
 * exactly): with vertex 0 inside, v0..v(r0-1), X_exit, X_entry, v(r1+1)..;
 * with it outside, X_entry, v(r1+1)..v(r0-1), X_exit. Returns the count. */
static int base_splice(fsa_polygon *p, const base_out_run *r, const base_crossing *x_exit,
                  const base_crossing *x_entry)
{
    int n = p->n, m = n - r->n_out + 2;
    if (r->r0 > 0 && r->r0 <= r->r1) {
        /* Vertex 0 inside: the run does not wrap. */
        base_move_vertices(p, r->r1 + 1, r->r0 + 2, n - 1 - r->r1);
        base_put(p, r->r0, x_exit);
        base_put(p, r->r0 + 1, x_entry);
        return base_merge_run(p, m, r->r0 - 1, r->r0 + 2 < m ? r->r0 + 2 : m - 1);
    }
    base_move_vertices(p, r->r1 + 1, 1, n - r->n_out);
    base_put(p, 0, x_entry);
    base_put(p, m - 1, x_exit);
    m = base_merge_run(p, m, 0, 1);
    return base_merge_run(p, m, m > 1 ? m - 2 : 0, m - 1);
}

/* Sutherland-Hodgman for a convex polygon, in place: the vertices outside
 * (d > eps) form one cyclic run, replaced by the crossings of the edges
 * leaving and entering it. */
static fsa_status base_polygon_clip(fsa_polygon *p, const fsa_halfplane *h, double eps)
{
    base_crossing x_exit, x_entry;
    base_out_run r;
    double d[FSA_POLY_MAX_VERTS];
    int m, in0, in1;
    if (p == NULL || h == NULL || p->n < 0 || p->n > FSA_POLY_MAX_VERTS) {
        return FSA_E_ARG;
    }
    if (!base_find_run(p, h, eps, d, &r)) {
        return FSA_OK; /* nothing outside: p is untouched */
    }
    if (r.n_out == p->n) {
        p->n = 0;
        return FSA_OK;
    }
    if (p->n - r.n_out + 2 > FSA_POLY_MAX_VERTS) {
        return FSA_E_CAPACITY; /* only a clip that adds a vertex can overflow */
    }
    /* Crossings first: they read vertices the moves overwrite. Leaving, the
     * new edge is the clip line's; entering, it continues the old edge. */
    in0 = base_prev_index(r.r0, p->n);
    in1 = base_next_index(r.r1, p->n);
    x_exit = base_cross_edge(p, in0, r.r0, d[in0], d[r.r0], h->label);
    x_entry = base_cross_edge(p, r.r1, in1, d[r.r1], d[in1], p->label[r.r1]);
    m = base_splice(p, &r, &x_exit, &x_entry);
    /* Close the ring: a last vertex on the first is dropped. */
    if (m > 1 && base_same_point(p->u[0], p->x[0], p->u[m - 1], p->x[m - 1])) {
        m--;
    }
    p->n = m;
    return FSA_OK;
}

/* The baseline's batch: each half-plane in order (as the core's callers
 * did), stopping at the first error. */
static fsa_status base_polygon_clip_all(fsa_polygon *p, const fsa_halfplane *hp, int n, double eps)
{
    int i;
    for (i = 0; i < n; ++i) {
        fsa_status st = base_polygon_clip(p, &hp[i], eps);
        if (st != FSA_OK) {
            return st;
        }
    }
    return FSA_OK;
}

#endif /* FSA_CLIP_BASELINE_H */
