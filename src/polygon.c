/* Convex polygon clipping in the (sdd, sd^2) plane (see fsa/polygon.h). */
#include "fsa/polygon.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

/* External definitions of the inline helpers of polygon.h (C99 6.7.4). */
extern fsa_status fsa_halfplane_make_normed(double a, double b, double c, double n, double inv,
                                            int label, fsa_halfplane *out);
extern fsa_status fsa_halfplane_make(double a, double b, double c, int label, fsa_halfplane *out);
extern double fsa_halfplane_side(const fsa_halfplane *h, double u, double x);
extern int fsa_polygon_cuts(const fsa_polygon *p, const fsa_halfplane *h, double eps);

/* 1 if the box's bounds are finite and ordered (fsa_polygon_box,
 * fsa_polygon_from_rows). */
static int box_ok(double u_min, double u_max, double x_min, double x_max)
{
    return u_min <= u_max && x_min <= x_max && isfinite(u_min) && isfinite(u_max) &&
           isfinite(x_min) && isfinite(x_max);
}

fsa_status fsa_polygon_box(fsa_polygon *p, double u_min, double u_max,
                           double x_min, double x_max)
{
    if (p == NULL || !box_ok(u_min, u_max, x_min, x_max)) {
        return FSA_E_ARG;
    }
    p->n = 4;
    p->u[0] = u_min; p->x[0] = x_min;
    p->u[1] = u_max; p->x[1] = x_min;
    p->u[2] = u_max; p->x[2] = x_max;
    p->u[3] = u_min; p->x[3] = x_max;
    p->label[0] = p->label[1] = p->label[2] = p->label[3] = FSA_LABEL_BOX;
    return FSA_OK;
}

static int same_point(double u0, double x0, double u1, double x1)
{
    double scale = 1.0 + fabs(u0) + fabs(x0);
    return fabs(u0 - u1) <= 1e-12 * scale && fabs(x0 - x1) <= 1e-12 * scale;
}

/* A vertex on the line, where the edge from vertex i to vertex j (one
 * inside, one outside; di, dj their sides) crosses it. */
typedef struct crossing {
    double u, x;
    int label;
} crossing;

static crossing cross_edge(const fsa_polygon *p, int i, int j, double di, double dj, int label)
{
    crossing c;
    double den = di - dj;
    double f = den != 0.0 ? di / den : 0.0;
    f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
    c.u = p->u[i] + f * (p->u[j] - p->u[i]);
    c.x = p->x[i] + f * (p->x[j] - p->x[i]);
    c.label = label;
    return c;
}

static void put(fsa_polygon *p, int i, const crossing *c)
{
    p->u[i] = c->u;
    p->x[i] = c->x;
    p->label[i] = c->label;
}

/* Move vertices [from, from + count) to start at `to` (ranges may overlap:
 * copied in the safe direction). A loop, not memmove: a few vertices. */
static void move_vertex(fsa_polygon *p, int from, int to)
{
    p->u[to] = p->u[from];
    p->x[to] = p->x[from];
    p->label[to] = p->label[from];
}

static void move_vertices(fsa_polygon *p, int from, int to, int count)
{
    int i;
    if (to < from) {
        for (i = 0; i < count; ++i) {
            move_vertex(p, from + i, to + i);
        }
    } else {
        for (i = count - 1; i >= 0; --i) {
            move_vertex(p, from + i, to + i);
        }
    }
}

/* Merge coincident neighbours from vertex i on, as a scan that keeps a
 * vertex only if it is not within 1e-12 (relative) of the last one kept
 * (which then takes the label of the edge that leaves it): up to `last`
 * (the clip's new vertices and the old ones beside them; older neighbours
 * were merged when they were made), and on while the last step merged.
 * Returns the new vertex count. The clip calls it only once one of the
 * scan's first tests has merged (splice): it then makes them again. */
static int merge_run(fsa_polygon *p, int n, int i, int last)
{
    int merged = 0;
    while ((i < last || merged) && i + 1 < n) {
        merged = same_point(p->u[i], p->x[i], p->u[i + 1], p->x[i + 1]);
        if (merged) {
            p->label[i] = p->label[i + 1];
            move_vertices(p, i + 2, i + 1, n - i - 2);
            n--;
            last--;
        } else {
            i++;
        }
    }
    return n;
}

/* same_point of vertex i of p and c (the scale is the first point's: the
 * one a scan keeps), in either order. */
static int vertex_then(const fsa_polygon *p, int i, const crossing *c)
{
    return same_point(p->u[i], p->x[i], c->u, c->x);
}

static int then_vertex(const crossing *c, const fsa_polygon *p, int i)
{
    return same_point(c->u, c->x, p->u[i], p->x[i]);
}

static int prev_index(int i, int n) { return i == 0 ? n - 1 : i - 1; }
static int next_index(int i, int n) { return i == n - 1 ? 0 : i + 1; }

/* The run of vertices outside a clip line: r0..r1 (cyclic), n_out long. */
typedef struct out_run {
    int r0, r1, n_out;
} out_run;

/* Each vertex's side d[i] of h, and the outside run around the deepest
 * vertex (d > eps); 0 if none. For a convex p it is the only one; were p
 * not convex, only that run would be cut (for the core's polygons any
 * other lies within rounding of the line). The sides are computed once
 * (the crossings reuse them); the deepest vertex is chosen without a
 * branch (the first of the largest sides, as an if would), so that the
 * loop has none to mispredict. */
static int find_run(const fsa_polygon *p, const fsa_halfplane *h, double eps, double d[],
                    out_run *r)
{
    int i, k = -1, n = p->n;
    double deepest = eps;
    for (i = 0; i < n; ++i) {
        double di = fsa_halfplane_side(h, p->u[i], p->x[i]);
        int deeper = di > deepest;
        d[i] = di;
        k = deeper ? i : k;
        deepest = deeper ? di : deepest;
    }
    if (k < 0) {
        return 0;
    }
    r->n_out = 1;
    for (r->r0 = k; r->n_out < n && d[prev_index(r->r0, n)] > eps; ++r->n_out) {
        r->r0 = prev_index(r->r0, n);
    }
    for (r->r1 = k; r->n_out < n && d[next_index(r->r1, n)] > eps; ++r->n_out) {
        r->r1 = next_index(r->r1, n);
    }
    return 1;
}

/* Replace the run by the two crossings, in place, in the vertex order a
 * scan from vertex 0 produces (so the result matches a copying clip
 * exactly): with vertex 0 inside, v0..v(r0-1), X_exit, X_entry, v(r1+1)..;
 * with it outside, X_entry, v(r1+1)..v(r0-1), X_exit. Then the merges of
 * merge_run over the new vertices and their neighbours; their first tests
 * are made here on the crossings, and merge_run runs only when one of them
 * merges (rare: a line through a vertex, or an edge shorter than 1e-12
 * relative): the same tests in the same order, so the same polygon, without
 * the scan's loop for the clips that merge nothing. Returns the count. */
static int splice(fsa_polygon *p, const out_run *r, const crossing *x_exit,
                  const crossing *x_entry)
{
    int n = p->n, m = n - r->n_out + 2;
    if (r->r0 > 0 && r->r0 <= r->r1) {
        /* Vertex 0 inside: the run does not wrap. The scan from v(r0-1)
         * tests it against X_exit, X_exit against X_entry, and X_entry
         * against v(r1+1) if there is one (it is then vertex r0 + 2). */
        int last = r->r0 + 2 < m ? r->r0 + 2 : m - 1;
        int merges = vertex_then(p, r->r0 - 1, x_exit) ||
                     same_point(x_exit->u, x_exit->x, x_entry->u, x_entry->x) ||
                     (r->r0 + 2 < m && then_vertex(x_entry, p, r->r1 + 1));
        if (r->n_out != 2) {
            move_vertices(p, r->r1 + 1, r->r0 + 2, n - 1 - r->r1);
        }
        put(p, r->r0, x_exit);
        put(p, r->r0 + 1, x_entry);
        return merges ? merge_run(p, m, r->r0 - 1, last) : m;
    }
    /* Vertex 0 outside: X_entry, the n - n_out inside vertices (m >= 3),
     * X_exit. The scans test X_entry against v(r1+1), and the vertex
     * before X_exit against it (the last vertex: a merge moves nothing). */
    if (then_vertex(x_entry, p, r->r1 + 1)) { /* r1 < n - 1: v0 is outside */
        move_vertices(p, r->r1 + 1, 1, n - r->n_out);
        put(p, 0, x_entry);
        put(p, m - 1, x_exit);
        m = merge_run(p, m, 0, 1);
        return merge_run(p, m, m > 1 ? m - 2 : 0, m - 1);
    }
    if (r->r1 != 0) {
        move_vertices(p, r->r1 + 1, 1, n - r->n_out);
    }
    put(p, 0, x_entry);
    put(p, m - 1, x_exit);
    if (vertex_then(p, m - 2, x_exit)) {
        p->label[m - 2] = x_exit->label;
        return m - 1;
    }
    return m;
}

/* Sutherland-Hodgman for a convex polygon, in place: the vertices outside
 * (d > eps) form one cyclic run, replaced by the crossings of the edges
 * leaving and entering it. */
static fsa_status clip(fsa_polygon *p, const fsa_halfplane *h, double eps, int *cut)
{
    crossing x_exit, x_entry;
    out_run r;
    double d[FSA_POLY_MAX_VERTS];
    int m, in0, in1;
    if (!find_run(p, h, eps, d, &r)) {
        return FSA_OK; /* nothing outside: p is untouched */
    }
    if (r.n_out == p->n) {
        p->n = 0;
        *cut = 1;
        return FSA_OK;
    }
    if (p->n - r.n_out + 2 > FSA_POLY_MAX_VERTS) {
        return FSA_E_CAPACITY; /* only a clip that adds a vertex can overflow */
    }
    /* Crossings first: they read vertices the moves overwrite. Leaving, the
     * new edge is the clip line's; entering, it continues the old edge. */
    in0 = prev_index(r.r0, p->n);
    in1 = next_index(r.r1, p->n);
    x_exit = cross_edge(p, in0, r.r0, d[in0], d[r.r0], h->label);
    x_entry = cross_edge(p, r.r1, in1, d[r.r1], d[in1], p->label[r.r1]);
    m = splice(p, &r, &x_exit, &x_entry);
    /* Close the ring: a last vertex on the first is dropped. */
    if (m > 1 && same_point(p->u[0], p->x[0], p->u[m - 1], p->x[m - 1])) {
        m--;
    }
    p->n = m;
    *cut = 1;
    return FSA_OK;
}

fsa_status fsa_polygon_clip(fsa_polygon *p, const fsa_halfplane *h, double eps)
{
    int cut = 0;
    if (p == NULL || h == NULL || p->n < 0 || p->n > FSA_POLY_MAX_VERTS) {
        return FSA_E_ARG;
    }
    return clip(p, h, eps, &cut);
}

/* The bounding box of p's vertices, lo/hi of u and x. */
typedef struct bbox {
    double u_lo, u_hi, x_lo, x_hi;
} bbox;

static bbox bbox_of(const fsa_polygon *p)
{
    bbox b;
    int i;
    b.u_lo = b.u_hi = p->u[0];
    b.x_lo = b.x_hi = p->x[0];
    for (i = 1; i < p->n; ++i) {
        b.u_lo = p->u[i] < b.u_lo ? p->u[i] : b.u_lo;
        b.u_hi = p->u[i] > b.u_hi ? p->u[i] : b.u_hi;
        b.x_lo = p->x[i] < b.x_lo ? p->x[i] : b.x_lo;
        b.x_hi = p->x[i] > b.x_hi ? p->x[i] : b.x_hi;
    }
    return b;
}

/* 1 if no vertex inside box b can lie more than eps outside h: h's side
 * at the box corner furthest out, computed as fsa_halfplane_side computes
 * a vertex's. Rounding is monotone (a*u rounds to at most a*u_hi's rounding
 * for a >= 0 and u <= u_hi; so for the sums), so every vertex's computed
 * side is at most the corner's: the test is conclusive, never a guess.
 * NaN coefficients give 0 (no reject). */
static int box_inside(const bbox *b, const fsa_halfplane *h, double eps)
{
    double u = h->a >= 0.0 ? b->u_hi : b->u_lo, x = h->b >= 0.0 ? b->x_hi : b->x_lo;
    return fsa_halfplane_side(h, u, x) <= eps;
}

/* Batches shorter than this are clipped without the box: its O(vertices)
 * refresh after each cut would cost more than the few rejects can save. */
#define CLIP_ALL_BOX_MIN 8

fsa_status fsa_polygon_clip_all(fsa_polygon *p, const fsa_halfplane *hp, int m, double eps,
                                int *done)
{
    bbox b;
    int i, boxed = 0, use_box = m >= CLIP_ALL_BOX_MIN;
    fsa_status st = FSA_OK;
    if (p == NULL || (hp == NULL && m > 0) || m < 0 || p->n < 0 || p->n > FSA_POLY_MAX_VERTS) {
        if (done != NULL) {
            *done = 0;
        }
        return FSA_E_ARG;
    }
    for (i = 0; i < m && p->n > 0 && st == FSA_OK; ++i) {
        int cut = 0;
        if (use_box) {
            if (!boxed) {
                b = bbox_of(p);
                boxed = 1;
            }
            if (box_inside(&b, &hp[i], eps)) {
                continue; /* what fsa_polygon_clip would do: nothing */
            }
        }
        st = clip(p, &hp[i], eps, &cut);
        /* The box is remade only after a clip that cut (one that cut
         * nothing leaves every vertex in place). */
        boxed = boxed && !cut;
    }
    if (done != NULL) {
        *done = st == FSA_OK ? m : i - 1;
    }
    return st;
}

/* Row r of convex polygon q (counter-clockwise) as a*u + b*x + c <= 0,
 * unnormalised: edge r's outward normal for n >= 3 (edge from vertex r to
 * r + 1, direction (du, dx): normal (dx, -du)); a segment (n = 2) is its
 * line from both sides and a cap at each end; a point (n = 1) four rows
 * u = u0, x = x0. Rows: n for n >= 3, else 4. */
static void held_row(const fsa_polygon *q, int r, double *a, double *b, double *c)
{
    if (q->n >= 3 || (q->n == 2 && r < 2)) {
        int i = r, j = r + 1 < q->n ? r + 1 : 0;
        *a = q->x[j] - q->x[i];
        *b = -(q->u[j] - q->u[i]);
        *c = -(*a * q->u[i] + *b * q->x[i]);
    } else if (q->n == 2) {
        /* caps: (p - p1) . dir <= 0 and (p0 - p) . dir <= 0, dir = p1 - p0 */
        double du = q->u[1] - q->u[0], dx = q->x[1] - q->x[0], s = r == 2 ? 1.0 : -1.0;
        int e = r == 2 ? 1 : 0;
        *a = s * du;
        *b = s * dx;
        *c = -(*a * q->u[e] + *b * q->x[e]);
    } else {
        *a = (r == 0) ? 1.0 : (r == 1 ? -1.0 : 0.0);
        *b = (r == 2) ? 1.0 : (r == 3 ? -1.0 : 0.0);
        *c = -(*a * q->u[0] + *b * q->x[0]);
    }
}

/* The lowest sd^2 counted as rest (fsa_polygon_floor). */
#define FLOOR_X 1e-9

int fsa_polygon_floor(const fsa_polygon *p, double *u_lo, double *u_hi)
{
    double x_min;
    int i;
    if (p == NULL || u_lo == NULL || u_hi == NULL || p->n < 3 || p->n > FSA_POLY_MAX_VERTS) {
        return 0;
    }
    x_min = p->x[0];
    for (i = 1; i < p->n; ++i) {
        x_min = p->x[i] < x_min ? p->x[i] : x_min;
    }
    return x_min <= FLOOR_X && fsa_polygon_u_range_at(p, x_min, FLOOR_X, u_lo, u_hi);
}

/* Clip p by one row a u + b x_ahead + c <= 0 of ahead, x_ahead = x + 2 d u. */
static fsa_status clip_row(fsa_polygon *p, double a, double b, double c, double d_m, double eps)
{
    fsa_halfplane h;
    /* a u + b (x + 2 d u) + c = (a + 2 b d) u + b x + c */
    fsa_status st = fsa_halfplane_make(a + 2.0 * b * d_m, b, c, FSA_LABEL_BOX, &h);
    if (st == FSA_E_DEGENERATE) {
        /* a zero-length edge (a repeated vertex) says nothing; a row that
         * cannot be normalised otherwise is c <= 0 */
        if (c > eps) {
            p->n = 0;
        }
        return FSA_OK;
    }
    return st != FSA_OK ? st : fsa_polygon_clip(p, &h, eps);
}

fsa_status fsa_polygon_clip_held(fsa_polygon *p, const fsa_polygon *ahead, double d_m,
                                 int reached, double eps)
{
    double ua = 0.0, ub = 0.0;
    fsa_status st = FSA_OK;
    int r, m, floor_rows;
    if (p == NULL || ahead == NULL || p->n < 0 || p->n > FSA_POLY_MAX_VERTS || ahead->n < 0 ||
        ahead->n > FSA_POLY_MAX_VERTS || !(d_m >= 0.0) || !isfinite(d_m)) {
        return FSA_E_ARG;
    }
    if (ahead->n == 0) {
        p->n = 0; /* nothing ahead admits the state: nothing here may hold */
        return FSA_OK;
    }
    /* A state that stops short of ahead (x + 2 d u < 0) is not held to it:
     * over ahead's slice at rest [ua, ub] its lower boundary is sd^2 = 0
     * (convex, x >= 0 and holding both ends), so there its upper edges
     * alone decide (docs/model.md §Hold-robust FSA). */
    floor_rows = reached && fsa_polygon_floor(ahead, &ua, &ub);
    m = ahead->n >= 3 ? ahead->n : 4;
    for (r = 0; r < m && p->n > 0 && st == FSA_OK; ++r) {
        double a, b, c;
        held_row(ahead, r, &a, &b, &c);
        if (floor_rows && b < 0.0) {
            continue; /* a lower edge: the slice at rest bounds u instead */
        }
        st = clip_row(p, a, b, c, d_m, eps);
    }
    if (floor_rows && st == FSA_OK && p->n > 0) {
        st = clip_row(p, 1.0, 0.0, -ub, d_m, eps);
        if (st == FSA_OK && p->n > 0) {
            st = clip_row(p, -1.0, 0.0, ua, d_m, eps);
        }
    }
    return st;
}

int fsa_polygon_inside(const fsa_polygon *p, double a, double b, double c)
{
    int i;
    for (i = 0; p != NULL && i < p->n; ++i) {
        if (a * p->u[i] + b * p->x[i] + c > 0.0) {
            return 0;
        }
    }
    return 1;
}

double fsa_polygon_max_x(const fsa_polygon *p, int *found, int *vertex)
{
    int i, best = -1;
    for (i = 0; p != NULL && i < p->n; ++i) {
        if (best < 0 || p->x[i] > p->x[best]) {
            best = i;
        }
    }
    if (found != NULL) {
        *found = best >= 0;
    }
    if (vertex != NULL) {
        *vertex = best;
    }
    return best >= 0 ? p->x[best] : 0.0;
}

/* A candidate w of a slice: the range so far widened to it (hit: one
 * before it), in the order the slice meets them. */
static void slice_take(double c, int *hit, double *mn, double *mx)
{
    if (!*hit || c < *mn) {
        *mn = c;
    }
    if (!*hit || c > *mx) {
        *mx = c;
    }
    *hit = 1;
}

/* Range of coordinate `w` over the polygon's intersection with the line
 * {v = v0}, where (v, w) is (x, u) or (u, x). Shared by the two slices.
 * Each vertex's offset v - v0 is computed once (as the edge's end, then
 * as the next edge's start: the same value). */
static int slice(const int n, const double *v, const double *w, double v0, double eps,
                 double *lo, double *hi)
{
    int i, hit = 0;
    double mn = 0.0, mx = 0.0, di = v[0] - v0;
    for (i = 0; i < n; ++i) {
        int j = i + 1 < n ? i + 1 : 0;
        double dj = v[j] - v0;
        if (fabs(di) <= eps) {
            slice_take(w[i], &hit, &mn, &mx);
        }
        if ((di > eps && dj < -eps) || (di < -eps && dj > eps)) {
            double f = (v0 - v[i]) / (v[j] - v[i]);
            slice_take(w[i] + f * (w[j] - w[i]), &hit, &mn, &mx);
        }
        di = dj;
    }
    if (hit) {
        *lo = mn;
        *hi = mx;
    }
    return hit;
}

int fsa_polygon_u_range_at(const fsa_polygon *p, double x0, double eps,
                           double *u_lo, double *u_hi)
{
    if (p == NULL || p->n <= 0 || u_lo == NULL || u_hi == NULL) {
        return 0;
    }
    return slice(p->n, p->x, p->u, x0, eps, u_lo, u_hi);
}

int fsa_polygon_x_range_at(const fsa_polygon *p, double u0, double eps,
                           double *x_lo, double *x_hi)
{
    if (p == NULL || p->n <= 0 || x_lo == NULL || x_hi == NULL) {
        return 0;
    }
    return slice(p->n, p->u, p->x, u0, eps, x_lo, x_hi);
}

/* Distance from (u, x) to the segment from vertex i to vertex j. */
static double segment_distance(const fsa_polygon *p, int i, int j, double u, double x)
{
    double du = p->u[j] - p->u[i], dx = p->x[j] - p->x[i];
    double l2 = du * du + dx * dx, f = 0.0;
    if (l2 > 0.0) {
        f = ((u - p->u[i]) * du + (x - p->x[i]) * dx) / l2;
        f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
    }
    return hypot(u - (p->u[i] + f * du), x - (p->x[i] + f * dx));
}

int fsa_polygon_contains(const fsa_polygon *p, double u, double x, double eps)
{
    int i;
    if (p == NULL || p->n <= 0) {
        return 0;
    }
    if (p->n <= 2) {
        return segment_distance(p, 0, p->n - 1, u, x) <= eps;
    }
    for (i = 0; i < p->n; ++i) {
        int j = (i + 1) % p->n;
        double du = p->u[j] - p->u[i], dx = p->x[j] - p->x[i];
        double len = hypot(du, dx);
        /* Counter-clockwise: inside is to the left of every edge. */
        if (len > 0.0 && (du * (x - p->x[i]) - dx * (u - p->u[i])) / len < -eps) {
            return 0;
        }
    }
    return 1;
}

double fsa_polygon_area(const fsa_polygon *p)
{
    int i;
    double s = 0.0;
    for (i = 0; p != NULL && i < p->n; ++i) {
        int j = (i + 1) % p->n;
        s += p->u[i] * p->x[j] - p->u[j] * p->x[i];
    }
    return 0.5 * s;
}

/* Area of the triangle a vertex cuts off with its neighbours. */
static double ear_area(const fsa_polygon *p, int i)
{
    /* Called for a vertex i < p->n, so p->n > 0. */
    int a = (i + p->n - 1) % p->n, b = (i + 1) % p->n; // NOLINT(clang-analyzer-core.DivideZero)
    return 0.5 * fabs((p->u[i] - p->u[a]) * (p->x[b] - p->x[a]) -
                      (p->u[b] - p->u[a]) * (p->x[i] - p->x[a]));
}

void fsa_polygon_reduce(fsa_polygon *p, int max_verts)
{
    if (p == NULL || max_verts < 3) {
        return;
    }
    while (p->n > max_verts) {
        int i, best = 0;
        double best_a = ear_area(p, 0);
        for (i = 1; i < p->n; ++i) {
            double a = ear_area(p, i);
            if (a < best_a) {
                best_a = a;
                best = i;
            }
        }
        /* The new edge from the previous vertex to the next one is a
         * chord, not any half-plane's edge. */
        p->label[(best + p->n - 1) % p->n] = FSA_LABEL_BOX;
        for (i = best; i < p->n - 1; ++i) {
            p->u[i] = p->u[i + 1];
            p->x[i] = p->x[i + 1];
            p->label[i] = p->label[i + 1];
        }
        p->n--;
    }
}

/* ---- The polygon of all its rows at once (fsa_polygon_from_rows) -------- */

/* A row solved for u: u <= alpha + beta x (an upper line) or, stored
 * negated, -u <= alpha + beta x (a lower one). Both bounds are then the
 * least of their lines, and one walk serves both envelopes. */
typedef struct env_line {
    double alpha; /* m/s^2 */
    double beta;  /* (m/s^2) per (m^2/s^2) */
    int label;
} env_line;

/* An envelope min_k line[seg[k]] over [bx[0], bx[n]]: line seg[k] on
 * [bx[k], bx[k + 1]]; bx and seg point into fsa_polygon_from_rows' arrays,
 * which hold both envelopes (each has at most as many segments as lines). */
typedef struct env_chain {
    const env_line *line;
    double *bx;
    short *seg;
    int n;
} env_chain;

/* The rows sorted into lines and x bounds, the box's edges included: the
 * upper lines fill line[] from the front, the lower ones from the back
 * (together at most m + 2: one array for both). */
typedef struct env_rows {
    env_line line[FSA_POLY_ROWS_MAX + 2];
    int n_up, n_lo;             /* upper lines line[0 .. n_up), lower the last n_lo */
    double x_lo, x_hi;          /* x bounds, m^2/s^2 */
    int label_x_lo, label_x_hi; /* their rows' labels */
    int empty;                  /* a degenerate row c <= 0 with c > 0 */
} env_rows;

/* The lower lines: the last n_lo of line[]. */
static const env_line *lower_lines(const env_rows *r)
{
    return &r->line[FSA_POLY_ROWS_MAX + 2 - r->n_lo];
}

static double line_at(const env_line *l, double x)
{
    return l->alpha + l->beta * x;
}

/* The value of two lines where they meet, read off the flatter one (the
 * steeper one's beta x would carry more rounding). */
static double meet_value(const env_line *i, const env_line *j, double x)
{
    return fabs(i->beta) <= fabs(j->beta) ? line_at(i, x) : line_at(j, x);
}

/* The lowest line at x; of equal ones the smallest slope (the one that
 * stays lowest above x). */
static int lowest_at(const env_line *l, int n, double x)
{
    int i, best = 0;
    double v = line_at(&l[0], x);
    for (i = 1; i < n; ++i) {
        double vi = line_at(&l[i], x);
        if (vi < v || (vi == v && l[i].beta < l[best].beta)) {
            best = i;
            v = vi;
        }
    }
    return best;
}

/* The envelope min_i l[i] over [x_lo, x_hi], walked up in x: from the
 * current line the next is the flatter one that meets it first (of equal
 * meetings the flattest). A line no flatter than the new one, or meeting
 * the old one at or beyond x_hi, lies above the envelope from there on and
 * leaves the candidates, so every step scans fewer. A meeting rounded
 * below the last breakpoint is held at it (a zero-length segment, which
 * emit_polygon's merges drop). */
static void walk_envelope(const env_line *l, int n, double x_lo, double x_hi, env_chain *ch)
{
    short cand[FSA_POLY_ROWS_MAX + 1];
    double meet[FSA_POLY_ROWS_MAX + 1];
    int cur = lowest_at(l, n, x_lo), n_cand = 0, k = 0, i;
    for (i = 0; i < n; ++i) {
        if (l[i].beta < l[cur].beta) {
            cand[n_cand++] = (short)i;
        }
    }
    ch->line = l;
    ch->bx[0] = x_lo;
    ch->seg[0] = (short)cur;
    while (n_cand > 0) {
        int best = -1, kept = 0;
        double x_next = x_hi;
        for (i = 0; i < n_cand; ++i) {
            const env_line *c = &l[cand[i]];
            meet[i] = (c->alpha - l[cur].alpha) / (l[cur].beta - c->beta);
            if (meet[i] < x_next || (meet[i] == x_next && best >= 0 && c->beta < l[best].beta)) {
                x_next = meet[i];
                best = cand[i];
            }
        }
        if (best < 0) {
            break; /* every candidate meets the envelope at or beyond x_hi */
        }
        ++k;
        /* a meeting rounded below the last breakpoint (nearly parallel
         * lines: even -inf) is held at it */
        x_next = x_next > ch->bx[k - 1] ? x_next : ch->bx[k - 1];
        ch->bx[k] = x_next;
        ch->seg[k] = (short)best;
        for (i = 0; i < n_cand; ++i) {
            if (l[cand[i]].beta < l[best].beta && meet[i] < x_hi) {
                cand[kept++] = cand[i];
            }
        }
        n_cand = kept;
        cur = best;
    }
    ch->n = k + 1;
    ch->bx[k + 1] = x_hi;
}

/* The envelope's line over the segment that holds x (the lower one where
 * x is a breakpoint: both give the same value there). */
static const env_line *chain_line(const env_chain *ch, int k)
{
    return &ch->line[ch->seg[k]];
}

/* b x + c <= 0 into r's x bounds; with b = 0 it is c <= 0 (a row read as
 * an x bound in a box thinner in u than eps: u <= -1 in u_min = u_max = 0
 * empties p). */
static void bound_x(env_rows *r, double b, double c, int label)
{
    double x = -c / b;
    if (b == 0.0) {
        r->empty |= c > 0.0;
    } else if (b > 0.0 && x < r->x_hi) {
        r->x_hi = x;
        r->label_x_hi = label;
    } else if (b < 0.0 && x > r->x_lo) {
        r->x_lo = x;
        r->label_x_lo = label;
    }
}

/* U(x) - L(x) on segment a of the upper envelope and b of the lower
 * (stored negated: the sum of the two lines). Concave in x. */
static double gap_at(const env_chain *up, int a, const env_chain *lo, int b, double x)
{
    return line_at(chain_line(up, a), x) + line_at(chain_line(lo, b), x);
}

/* One end of the feasible x range: where gap_at >= 0 starts. */
typedef struct env_end {
    double x;     /* m^2/s^2 */
    int up, lo;   /* the envelopes' segments there */
    int meet;     /* 1: x is where the two segments' lines meet */
    double u_lo, u_up; /* the u bounds there (settle_end), m/s^2 */
    int edge;          /* the label of the edge between them */
} env_end;

/* Where the upper and the lower envelope's lines of segments a, b meet,
 * held in [x0, x1] (rounding); a parallel pair, whose gap is the same
 * (>= 0) over the whole interval, starts it at the breakpoint the scan came
 * from (x0 scanning up, x1 down: a box of u_min = u_max, whose two lines
 * are parallel, put the end at x1 and lost the segment between). */
static double gap_zero(const env_chain *up, int a, const env_chain *lo, int b, double x0,
                       double x1, int dir)
{
    const env_line *u = chain_line(up, a), *l = chain_line(lo, b);
    double den = u->beta + l->beta, x;
    if (den == 0.0) {
        return dir > 0 ? x0 : x1;
    }
    x = -(u->alpha + l->alpha) / den;
    return x < x0 ? x0 : (x > x1 ? x1 : x);
}

/* The feasible range's end on side dir (+1: its lowest x, scanning up from
 * x_lo; -1: its highest, scanning down from x_hi) over the breakpoints of
 * both envelopes; the gap is concave, so the first breakpoint where it is
 * >= 0 ends the scan and the end lies on the last interval crossed.
 * Returns 0 if the gap is < 0 everywhere (p empty). */
static int feasible_end(const env_chain *up, const env_chain *lo, int dir, env_end *e)
{
    int a = dir > 0 ? 0 : up->n - 1, b = dir > 0 ? 0 : lo->n - 1;
    double x = dir > 0 ? up->bx[0] : up->bx[up->n];
    if (gap_at(up, a, lo, b, x) >= 0.0) {
        e->x = x;
        e->up = a;
        e->lo = b;
        e->meet = 0;
        return 1;
    }
    for (;;) {
        double xu = up->bx[dir > 0 ? a + 1 : a], xl = lo->bx[dir > 0 ? b + 1 : b];
        double xn = dir > 0 ? (xu < xl ? xu : xl) : (xu > xl ? xu : xl);
        int up_end = dir > 0 ? a + 1 >= up->n : a == 0, lo_end = dir > 0 ? b + 1 >= lo->n : b == 0;
        if (gap_at(up, a, lo, b, xn) >= 0.0) {
            e->x = dir > 0 ? gap_zero(up, a, lo, b, x, xn, dir) : gap_zero(up, a, lo, b, xn, x, dir);
            e->up = a;
            e->lo = b;
            e->meet = 1;
            return 1;
        }
        if (up_end && lo_end) {
            return 0;
        }
        a += xu == xn && !up_end ? dir : 0;
        b += xl == xn && !lo_end ? dir : 0;
        x = xn;
    }
}

/* End e's two vertices (u_lo, x) and (u_up, x) and the label of the edge
 * between them: bottom (a, the other end b) or top. The box's x bound's
 * label, or where the two lines meet (one point), read off the flatter
 * line (a steep one's value carries |beta| times x's rounding: beta =
 * 4.5e13 put the top vertex 0.8 m/s^2 beside the meeting). An end at a
 * breakpoint moves to the segment beyond it (upper at the bottom, lower at
 * the top: the edges that leave the ends counter-clockwise lie on those,
 * and carry their labels), the vertex there read off the flatter of the
 * two lines; if the end was a meeting, the edge between the two vertices
 * lies on the line left behind (a steep one: its edge spans less than an
 * ulp of x, and the meeting and the breakpoint round to one x). */
static void settle_end(const env_rows *r, const env_chain *up, const env_chain *lo, env_end *e,
                       const env_end *other, int bottom)
{
    const env_line *lu = chain_line(up, e->up), *ll = chain_line(lo, e->lo);
    e->u_up = line_at(lu, e->x);
    e->u_lo = -line_at(ll, e->x);
    e->edge = bottom ? r->label_x_lo : r->label_x_hi;
    if (e->meet) {
        e->u_lo = e->u_up = fabs(lu->beta) <= fabs(ll->beta) ? e->u_up : e->u_lo;
    }
    while (bottom && e->up < other->up && up->bx[e->up + 1] <= e->x) {
        ++e->up;
        e->u_up = meet_value(chain_line(up, e->up - 1), chain_line(up, e->up), e->x);
        e->edge = e->meet ? lu->label : e->edge;
    }
    while (!bottom && e->lo > other->lo && lo->bx[e->lo] >= e->x) {
        --e->lo;
        e->u_lo = -meet_value(chain_line(lo, e->lo), chain_line(lo, e->lo + 1), e->x);
        e->edge = e->meet ? ll->label : e->edge;
    }
}

/* Where emit_polygon puts its vertices: p, or (p NULL) nowhere, only
 * counting them, for FSA_E_CAPACITY's test before p is touched. */
typedef struct vertex_sink {
    fsa_polygon *p;
    int n;                 /* vertices kept so far */
    double u0, x0, ul, xl; /* the first and the last one kept */
} vertex_sink;

/* Append vertex (u, x) whose edge to the next carries label, merging it
 * into the last one kept if within 1e-12 of it (which then takes its
 * label: the edge that leaves the two), as the clip merges. Only the
 * first FSA_POLY_MAX_VERTS are written (the count goes on). */
static inline void put_vertex(vertex_sink *s, double u, double x, int label)
{
    if (s->n > 0 && same_point(s->ul, s->xl, u, x)) {
        if (s->p != NULL && s->n <= FSA_POLY_MAX_VERTS) {
            s->p->label[s->n - 1] = label;
        }
        return;
    }
    if (s->p != NULL && s->n < FSA_POLY_MAX_VERTS) {
        s->p->u[s->n] = u;
        s->p->x[s->n] = x;
        s->p->label[s->n] = label;
    }
    if (s->n == 0) {
        s->u0 = u;
        s->x0 = x;
    }
    s->ul = u;
    s->xl = x;
    s->n++;
}

/* Close the ring: a last vertex on the first is dropped (while counting,
 * only one: the count is then an upper bound, exact unless two last
 * vertices lie within 1e-12 of the first, never seen). */
static void close_ring(vertex_sink *s)
{
    while (s->n > 1 && same_point(s->u0, s->x0, s->ul, s->xl)) {
        s->n--;
        if (s->p == NULL) {
            return;
        }
        s->ul = s->p->u[s->n - 1];
        s->xl = s->p->x[s->n - 1];
    }
}

/* p from the two envelopes between ends a (bottom) and b (top):
 * counter-clockwise, the bottom edge, up the upper envelope (u's right
 * bound), the top edge, down the lower one. p NULL: only counted. Returns
 * the vertex count (written to p only if it is at most
 * FSA_POLY_MAX_VERTS, which the caller makes sure of). */
static int emit_polygon(const env_chain *up, const env_chain *lo, const env_end *a,
                        const env_end *b, fsa_polygon *p)
{
    vertex_sink s;
    int k;
    s.p = p;
    s.n = 0;
    s.u0 = s.x0 = s.ul = s.xl = 0.0;
    put_vertex(&s, a->u_lo, a->x, a->edge);
    put_vertex(&s, a->u_up, a->x, chain_line(up, a->up)->label);
    for (k = a->up + 1; k <= b->up; ++k) {
        if (up->bx[k] > a->x && up->bx[k] < b->x) {
            put_vertex(&s, meet_value(chain_line(up, k - 1), chain_line(up, k), up->bx[k]),
                       up->bx[k], chain_line(up, k)->label);
        }
    }
    put_vertex(&s, b->u_up, b->x, b->edge);
    put_vertex(&s, b->u_lo, b->x, chain_line(lo, b->lo)->label);
    for (k = b->lo; k > a->lo; --k) {
        if (lo->bx[k] > a->x && lo->bx[k] < b->x) {
            put_vertex(&s, -meet_value(chain_line(lo, k - 1), chain_line(lo, k), lo->bx[k]),
                       lo->bx[k], chain_line(lo, k - 1)->label);
        }
    }
    close_ring(&s);
    if (p != NULL) {
        p->n = s.n;
    }
    return s.n;
}

/* A row that is not a line into r: degenerate (|(a, b)| = n <= 1e-12
 * (1 + |c|)) it is c <= 0; else it bounds x (its a*u term is under eps/2
 * over the box, or its line so steep that it is one in x): b x + cr +
 * |a| u_abs <= 0, the a*u term taken at its worst over the box, so that
 * every point kept is within eps of the row (and, the term being under
 * eps/2, every point of the row's own half-plane is kept; under ROWS_STEEP
 * max |x|, all but a sliver that thin). */
static void sort_bound(env_rows *r, double n, double a, double b, double c, double cr,
                       double u_abs, int label)
{
    if (n <= 1e-12 * (1.0 + fabs(c))) {
        r->empty |= c > 0.0;
    } else {
        bound_x(r, b, cr + fabs(a) * u_abs, label);
    }
}

/* Row (a, b, c) into r, relaxed by eps (cr = c - eps n: within eps of
 * its line counts as on it) and solved for u: u <= -(cr + b x) / a for
 * a > 0, -u <= (cr + b x) / a for a < 0; unless sort_bound takes it.
 * a_min: the least |a| / |(a, b)| of a line: below max(eps/2, ROWS_STEEP
 * max |x|) / max |u| its a*u term is under eps/2 over the box, or the line
 * so steep that its values carry more rounding than an x bound loses (cos()
 * makes a = 1.8e-16 of a horizontal row); below 1e-250 its slope b/a could
 * overflow. FSA_E_ARG for a non-finite row. */
static fsa_status sort_row(env_rows *r, double a, double b, double c, int label, double eps,
                           double a_min, double u_abs)
{
    double n = sqrt(a * a + b * b), cr;
    if (!(n <= DBL_MAX) && fabs(a) <= DBL_MAX && fabs(b) <= DBL_MAX) {
        /* A finite row beyond 1.3e154, whose a*a + b*b overflows: the same
         * row scaled by 2^-600 (exact), as any scale is the same row. */
        a *= 0x1p-600;
        b *= 0x1p-600;
        c *= 0x1p-600;
        n = sqrt(a * a + b * b);
    }
    if (!(n <= DBL_MAX) || !(fabs(c) <= DBL_MAX)) {
        return FSA_E_ARG;
    }
    cr = c - eps * n;
    if (fabs(a) > a_min * n && fabs(cr) <= 1e250 * fabs(a) && n > 1e-12 * (1.0 + fabs(c))) {
        double s = a > 0.0 ? -1.0 / a : 1.0 / a;
        env_line *l = a > 0.0 ? &r->line[r->n_up++] : &r->line[FSA_POLY_ROWS_MAX + 1 - r->n_lo++];
        l->alpha = cr * s;
        l->beta = b * s;
        l->label = label;
    } else {
        sort_bound(r, n, a, b, c, cr, u_abs, label);
    }
    return FSA_OK;
}

/* The largest |bound| of the box and eps fsa_polygon_from_rows takes:
 * with it every line value alpha + beta x stays under 1e251 (|alpha| <=
 * 1e250 and, the lines being no steeper than 1 / (64 ulps of max |x|) a
 * u range, |beta x| <= max |u| / (64 DBL_EPSILON)) and eps |(a, b)| is
 * finite, so no sum of them overflows; a box of 1e300 made inf - inf. */
#define ROWS_BOUND_MAX 1e100

/* Rows whose line u(x) is steeper than max |u| / (ROWS_STEEP max |x|) are
 * read as x bounds. A steep line's value at an x carries |beta| times x's
 * rounding (u = -(c + b x) / a: the cancellation in c + b x, over a small
 * a), which an envelope read at breakpoints cannot avoid (the clip, which
 * evaluates sides, does); an x bound instead loses a sliver up to
 * ROWS_STEEP max |x| thick. 2^26 DBL_EPSILON (1.5e-8) balances the two:
 * lines keep under 2^-25 max |u| of rounding, x bounds lose under 1.5e-8
 * max |x| (the clip's own error is about DBL_EPSILON). At 64 ulps a line
 * of beta = 5e13 read its value 0.9 m/s^2 off and made a vertex 0.4
 * m/s^2 outside a row. */
#define ROWS_STEEP (0x1p26 * DBL_EPSILON)

/* The band's rows (slope, 1, -hi) and (-slope, -1, lo) into r as sort_row
 * sorts them, bit for bit, with their one norm: where both are lines
 * (slope > 0 not steep, |lo|, |hi| <= 1e11 so that neither is degenerate
 * nor its cr beyond 1e250 slope) straight away, else by sort_row. */
static fsa_status sort_band(env_rows *r, const fsa_rows_band *b, double eps, double a_min,
                            double u_abs)
{
    double n = sqrt(1.0 + b->slope * b->slope), t, inv;
    env_line *up, *lo;
    if (!(b->slope >= 1e-40 && b->slope <= 1e100 && b->slope > a_min * n &&
          fabs(b->lo) <= 1e11 && fabs(b->hi) <= 1e11)) {
        return sort_row(r, b->slope, 1.0, -b->hi, FSA_LABEL_BOX, eps, a_min, u_abs) != FSA_OK ||
                       sort_row(r, -b->slope, -1.0, b->lo, FSA_LABEL_BOX, eps, a_min, u_abs) !=
                           FSA_OK
                   ? FSA_E_ARG
                   : FSA_OK;
    }
    t = eps * n;
    inv = 1.0 / b->slope;
    up = &r->line[r->n_up++];
    lo = &r->line[FSA_POLY_ROWS_MAX + 1 - r->n_lo++];
    up->alpha = (b->hi + t) * inv; /* sort_row's (-hi - t) (-1 / slope) */
    up->beta = -inv;
    up->label = FSA_LABEL_BOX;
    lo->alpha = (t - b->lo) * inv; /* (lo - t) (1 / -slope) */
    lo->beta = inv;
    lo->label = FSA_LABEL_BOX;
    return FSA_OK;
}

/* The arguments fsa_polygon_from_rows and fsa_polygon_rows_x_range take:
 * rows abc (NULL only with m = 0), 0 <= m <= m_max, eps and the box's
 * bounds within ROWS_BOUND_MAX, a box fsa_polygon_box takes. */
static int rows_args_ok(double u_min, double u_max, double x_min, double x_max,
                        const double *abc, int m, int m_max, double eps)
{
    return (abc != NULL || m == 0) && m >= 0 && m <= m_max &&
           eps >= 0.0 && eps <= ROWS_BOUND_MAX && box_ok(u_min, u_max, x_min, x_max) &&
           fabs(u_min) <= ROWS_BOUND_MAX && fabs(u_max) <= ROWS_BOUND_MAX &&
           fabs(x_min) <= ROWS_BOUND_MAX && fabs(x_max) <= ROWS_BOUND_MAX;
}

/* The box and the rows into r, and the band's two rows lo <= x + slope u
 * <= hi if band is not NULL (fsa_polygon_rows_x_range: at most
 * FSA_POLY_ROWS_MAX - 2 rows then); FSA_E_ARG at a non-finite row. */
static fsa_status sort_rows(env_rows *r, double u_min, double u_max, double x_min, double x_max,
                            const double *abc, const int *label, int m, double eps,
                            const fsa_rows_band *band)
{
    double u_abs = fabs(u_min) > fabs(u_max) ? fabs(u_min) : fabs(u_max);
    double x_abs = fabs(x_min) > fabs(x_max) ? fabs(x_min) : fabs(x_max);
    double a_tol = 0.5 * eps > ROWS_STEEP * x_abs ? 0.5 * eps : ROWS_STEEP * x_abs;
    double a_min = u_abs > 0.0 ? a_tol / u_abs : DBL_MAX;
    int i;
    a_min = a_min > 1e-250 ? a_min : 1e-250;
    r->line[0].alpha = u_max;
    r->line[0].beta = 0.0;
    r->line[0].label = FSA_LABEL_BOX;
    r->line[FSA_POLY_ROWS_MAX + 1].alpha = -u_min;
    r->line[FSA_POLY_ROWS_MAX + 1].beta = 0.0;
    r->line[FSA_POLY_ROWS_MAX + 1].label = FSA_LABEL_BOX;
    r->n_up = r->n_lo = 1;
    r->x_lo = x_min;
    r->x_hi = x_max;
    r->label_x_lo = r->label_x_hi = FSA_LABEL_BOX;
    r->empty = 0;
    for (i = 0; i < m; ++i) {
        if (sort_row(r, abc[3 * i], abc[3 * i + 1], abc[3 * i + 2], label != NULL ? label[i] : 0,
                     eps, a_min, u_abs) != FSA_OK) {
            return FSA_E_ARG;
        }
    }
    if (band != NULL) {
        return sort_band(r, band, eps, a_min, u_abs);
    }
    return FSA_OK;
}

fsa_status fsa_polygon_from_rows(fsa_polygon *p, double u_min, double u_max, double x_min,
                                 double x_max, const double *abc, const int *label, int m,
                                 double eps)
{
    env_rows r;
    env_chain up, lo;
    env_end a, b;
    double bx[FSA_POLY_ROWS_MAX + 4];
    short seg[FSA_POLY_ROWS_MAX + 4];
    int count;
    if (p == NULL || !rows_args_ok(u_min, u_max, x_min, x_max, abc, m, FSA_POLY_ROWS_MAX, eps) ||
        sort_rows(&r, u_min, u_max, x_min, x_max, abc, label, m, eps, NULL) != FSA_OK) {
        return FSA_E_ARG;
    }
    if (r.empty || !(r.x_lo <= r.x_hi)) {
        p->n = 0;
        return FSA_OK;
    }
    up.bx = bx;
    up.seg = seg;
    walk_envelope(r.line, r.n_up, r.x_lo, r.x_hi, &up);
    lo.bx = &bx[r.n_up + 1]; /* up used bx[0 .. n_up] at most */
    lo.seg = &seg[r.n_up + 1];
    walk_envelope(lower_lines(&r), r.n_lo, r.x_lo, r.x_hi, &lo);
    if (!feasible_end(&up, &lo, 1, &a) || !feasible_end(&up, &lo, -1, &b)) {
        p->n = 0;
        return FSA_OK;
    }
    if (b.x < a.x) {
        b = a; /* concave gap, rounding: the range is one x */
    }
    settle_end(&r, &up, &lo, &a, &b, 1);
    settle_end(&r, &up, &lo, &b, &a, 0);
    /* At most 4 + the breakpoints between the ends; counted exactly (the
     * merges made) only when that could be too many, p still untouched:
     * a first pass into no polygon (one call site, which the compiler
     * inlines as it did the single emit). */
    count = 4 + (b.up - a.up) + (b.lo - a.lo) > FSA_POLY_MAX_VERTS;
    for (;;) {
        int n = emit_polygon(&up, &lo, &a, &b, count ? NULL : p);
        if (!count) {
            return FSA_OK;
        }
        if (n > FSA_POLY_MAX_VERTS) {
            return FSA_E_CAPACITY;
        }
        count = 0;
    }
}

/* ---- The x range of rows, no polygon (fsa_polygon_rows_x_range) -------- */

/* The least of lines l[0 .. n) at x (the first of equal ones); two lines
 * a step (the loop's own instructions are a third of a one-line step;
 * two running minima, one a chain, took as long and 4 % more
 * instructions). */
static inline const env_line *least_at(const env_line *l, int n, double x)
{
    int i, best = 0;
    double v = line_at(&l[0], x);
    for (i = 1; i + 1 < n; i += 2) {
        double vi = line_at(&l[i], x), vj = line_at(&l[i + 1], x);
        best = vi < v ? i : best;
        v = vi < v ? vi : v;
        best = vj < v ? i + 1 : best;
        v = vj < v ? vj : v;
    }
    if (i < n && line_at(&l[i], x) < v) {
        best = i;
    }
    return &l[best];
}

/* The gap G(x) = U(x) - L(x) of r's lines (U the least upper line, L the
 * greatest lower one: the lower lines stored negated, G is the sum of the
 * two sets' least lines) and the slope of a line that supports G at x
 * (the sum of the two least lines there: concave G lies below it
 * everywhere, whichever of equal lines a tie takes). */
static double gap_of(const env_rows *r, double x, double *slope)
{
    const env_line *a = least_at(r->line, r->n_up, x);
    const env_line *b = least_at(lower_lines(r), r->n_lo, x);
    *slope = a->beta + b->beta;
    return line_at(a, x) + line_at(b, x);
}

/* Where to start the search for the end on side dir from a guess x (a
 * neighbour's end): outside the range (G < 0, rising inward) it is a
 * start; inside (G >= 0) one Newton step outward goes past the end (the
 * supporting line lies above G), unless that line does not fall outward.
 * Otherwise the bound, r->x_lo or r->x_hi. */
static double gap_start(const env_rows *r, int dir, double x)
{
    double bound = dir > 0 ? r->x_lo : r->x_hi, slope, g, y;
    if (!(x > r->x_lo && x < r->x_hi)) {
        return bound;
    }
    g = gap_of(r, x, &slope);
    if (g < 0.0) {
        return dir * slope > 0.0 ? x : bound;
    }
    if (!(dir * slope > 0.0)) {
        return bound;
    }
    y = x - g / slope;
    return dir > 0 ? (y > r->x_lo ? y : bound) : (y < r->x_hi ? y : bound);
}

/* One end of the x range where G >= 0 on side dir (+1: the lowest x,
 * searched up from x; -1: the highest, down from it), x at or outside the
 * end (gap_start). Newton's steps on G: each goes to the root of the
 * line supporting G at x (gap_of), which lies above G, so the root is at
 * or before the end; the steps are monotone, and each leaves the pieces
 * of G it started on (at most one a line of either set, and one more
 * where a tie at a breakpoint took the other side's line). Where that
 * line does not rise inward, G < 0 all the way in (G lies below it). A
 * step that does not move is the end within rounding. Returns 0 where G <
 * 0 from x over the whole range (or, never in exact arithmetic, the steps
 * run out: no range is then the safe answer). */
static int gap_end(const env_rows *r, int dir, double x, double *x_end)
{
    int it;
    for (it = 0; it <= 2 * (r->n_up + r->n_lo); ++it) {
        double slope, g = gap_of(r, x, &slope), y;
        if (g >= 0.0) {
            *x_end = x;
            return 1;
        }
        if (!(dir * slope > 0.0)) {
            return 0; /* G falls toward the range: < 0 all over it */
        }
        y = x - g / slope;
        if (dir > 0 ? !(y > x) : !(y < x)) {
            *x_end = x; /* the end within x's rounding */
            return 1;
        }
        if (dir > 0 ? y > r->x_hi : y < r->x_lo) {
            return 0;
        }
        x = y;
    }
    return 0;
}

fsa_status fsa_polygon_rows_x_range(double u_min, double u_max, double x_min, double x_max,
                                    const double *abc, int m, double eps,
                                    const fsa_rows_band *band, double *x_lo, double *x_hi)
{
    env_rows r;
    double lo, hi, lo_guess, hi_guess;
    if (x_lo == NULL || x_hi == NULL ||
        !rows_args_ok(u_min, u_max, x_min, x_max, abc, m,
                      FSA_POLY_ROWS_MAX - (band != NULL ? 2 : 0), eps) ||
        sort_rows(&r, u_min, u_max, x_min, x_max, abc, NULL, m, eps, band) != FSA_OK) {
        return FSA_E_ARG;
    }
    lo_guess = *x_lo;
    hi_guess = *x_hi;
    *x_lo = 1.0;
    *x_hi = 0.0;
    if (r.empty || !(r.x_lo <= r.x_hi)) {
        return FSA_OK;
    }
    if (!gap_end(&r, 1, gap_start(&r, 1, lo_guess), &lo) ||
        !gap_end(&r, -1, gap_start(&r, -1, hi_guess), &hi)) {
        return FSA_OK;
    }
    *x_lo = lo;
    *x_hi = hi > lo ? hi : lo; /* concave gap, rounding: the range is one x */
    return FSA_OK;
}
