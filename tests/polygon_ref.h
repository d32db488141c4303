/* The half-plane clip as it was before the fast one (fsa 78a9b1d,
 * src/polygon.c, names prefixed ref_): the reference the property tests of
 * tests/test_geometry.c hold fsa_polygon_clip to, bit for bit. */
#ifndef FSA_TEST_POLYGON_REF_H
#define FSA_TEST_POLYGON_REF_H

#include <math.h>
#include <stddef.h>

#include "fsa/polygon.h"

static int ref_same_point(double u0, double x0, double u1, double x1)
{
    double scale = 1.0 + fabs(u0) + fabs(x0);
    return fabs(u0 - u1) <= 1e-12 * scale && fabs(x0 - x1) <= 1e-12 * scale;
}

/* Signed distance of vertex i from h's line (> 0 outside). */
static double ref_side(const fsa_polygon *p, const fsa_halfplane *h, int i)
{
    return fsa_halfplane_side(h, p->u[i], p->x[i]);
}

/* A vertex on the line, where the edge from vertex i to vertex j (one
 * inside, one outside; di, dj their sides) crosses it. */
typedef struct ref_crossing {
    double u, x;
    int label;
} ref_crossing;

static ref_crossing ref_cross_edge(const fsa_polygon *p, int i, int j, double di, double dj, int label)
{
    ref_crossing c;
    double den = di - dj;
    double f = den != 0.0 ? di / den : 0.0;
    f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
    c.u = p->u[i] + f * (p->u[j] - p->u[i]);
    c.x = p->x[i] + f * (p->x[j] - p->x[i]);
    c.label = label;
    return c;
}

static void ref_put(fsa_polygon *p, int i, const ref_crossing *c)
{
    p->u[i] = c->u;
    p->x[i] = c->x;
    p->label[i] = c->label;
}

/* Move vertices [from, from + count) to start at `to` (ranges may overlap:
 * copied in the safe direction). A loop, not memmove: a few vertices. */
static void ref_move_vertex(fsa_polygon *p, int from, int to)
{
    p->u[to] = p->u[from];
    p->x[to] = p->x[from];
    p->label[to] = p->label[from];
}

static void ref_move_vertices(fsa_polygon *p, int from, int to, int count)
{
    int i;
    if (to < from) {
        for (i = 0; i < count; ++i) {
            ref_move_vertex(p, from + i, to + i);
        }
    } else {
        for (i = count - 1; i >= 0; --i) {
            ref_move_vertex(p, from + i, to + i);
        }
    }
}

/* Merge coincident neighbours from vertex i on, as a scan that keeps a
 * vertex only if it is not within 1e-12 (relative) of the last one kept
 * (which then takes the label of the edge that leaves it): up to `last`
 * (the clip's new vertices and the old ones beside them; older neighbours
 * were merged when they were made), and on while the last step merged.
 * Returns the new vertex count. */
static int ref_merge_run(fsa_polygon *p, int n, int i, int last)
{
    int merged = 0;
    while ((i < last || merged) && i + 1 < n) {
        merged = ref_same_point(p->u[i], p->x[i], p->u[i + 1], p->x[i + 1]);
        if (merged) {
            p->label[i] = p->label[i + 1];
            ref_move_vertices(p, i + 2, i + 1, n - i - 2);
            n--;
            last--;
        } else {
            i++;
        }
    }
    return n;
}

static int ref_prev_index(int i, int n) { return i == 0 ? n - 1 : i - 1; }
static int ref_next_index(int i, int n) { return i == n - 1 ? 0 : i + 1; }

/* The run of vertices outside a clip line: r0..r1 (cyclic), n_out long. */
typedef struct ref_out_run {
    int r0, r1, n_out;
} ref_out_run;

/* Each vertex's ref_side d[i] of h, and the outside run around the deepest
 * vertex (d > eps); 0 if none. For a convex p it is the only one; were p
 * not convex, only that run would be cut (for the core's polygons any
 * other lies within rounding of the line). The sides are computed once
 * (the crossings reuse them). */
static int ref_find_run(const fsa_polygon *p, const fsa_halfplane *h, double eps, double d[],
                    ref_out_run *r)
{
    int i, k = -1, n = p->n;
    double deepest = eps;
    for (i = 0; i < n; ++i) {
        d[i] = ref_side(p, h, i);
        if (d[i] > deepest) {
            deepest = d[i];
            k = i;
        }
    }
    if (k < 0) {
        return 0;
    }
    r->n_out = 1;
    for (r->r0 = k; r->n_out < n && d[ref_prev_index(r->r0, n)] > eps; ++r->n_out) {
        r->r0 = ref_prev_index(r->r0, n);
    }
    for (r->r1 = k; r->n_out < n && d[ref_next_index(r->r1, n)] > eps; ++r->n_out) {
        r->r1 = ref_next_index(r->r1, n);
    }
    return 1;
}

/* Replace the run by the two crossings, in place, in the vertex order a
 * scan from vertex 0 produces (so the result matches a copying clip
 * exactly): with vertex 0 inside, v0..v(r0-1), X_exit, X_entry, v(r1+1)..;
 * with it outside, X_entry, v(r1+1)..v(r0-1), X_exit. Returns the count. */
static int ref_splice(fsa_polygon *p, const ref_out_run *r, const ref_crossing *x_exit,
                  const ref_crossing *x_entry)
{
    int n = p->n, m = n - r->n_out + 2;
    if (r->r0 > 0 && r->r0 <= r->r1) {
        /* Vertex 0 inside: the run does not wrap. */
        ref_move_vertices(p, r->r1 + 1, r->r0 + 2, n - 1 - r->r1);
        ref_put(p, r->r0, x_exit);
        ref_put(p, r->r0 + 1, x_entry);
        return ref_merge_run(p, m, r->r0 - 1, r->r0 + 2 < m ? r->r0 + 2 : m - 1);
    }
    ref_move_vertices(p, r->r1 + 1, 1, n - r->n_out);
    ref_put(p, 0, x_entry);
    ref_put(p, m - 1, x_exit);
    m = ref_merge_run(p, m, 0, 1);
    return ref_merge_run(p, m, m > 1 ? m - 2 : 0, m - 1);
}

/* Sutherland-Hodgman for a convex polygon, in place: the vertices outside
 * (d > eps) form one cyclic run, replaced by the crossings of the edges
 * leaving and entering it. */
static fsa_status ref_polygon_clip(fsa_polygon *p, const fsa_halfplane *h, double eps)
{
    ref_crossing x_exit, x_entry;
    ref_out_run r;
    double d[FSA_POLY_MAX_VERTS];
    int m, in0, in1;
    if (p == NULL || h == NULL || p->n < 0 || p->n > FSA_POLY_MAX_VERTS) {
        return FSA_E_ARG;
    }
    if (!ref_find_run(p, h, eps, d, &r)) {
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
    in0 = ref_prev_index(r.r0, p->n);
    in1 = ref_next_index(r.r1, p->n);
    x_exit = ref_cross_edge(p, in0, r.r0, d[in0], d[r.r0], h->label);
    x_entry = ref_cross_edge(p, r.r1, in1, d[r.r1], d[in1], p->label[r.r1]);
    m = ref_splice(p, &r, &x_exit, &x_entry);
    /* Close the ring: a last vertex on the first is dropped. */
    if (m > 1 && ref_same_point(p->u[0], p->x[0], p->u[m - 1], p->x[m - 1])) {
        m--;
    }
    p->n = m;
    return FSA_OK;
}

#endif /* FSA_TEST_POLYGON_REF_H */
