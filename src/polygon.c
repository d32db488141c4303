/* Convex polygon clipping in the (sdd, sd^2) plane (see fsa/polygon.h). */
#include "fsa/polygon.h"

#include <math.h>
#include <stddef.h>

fsa_status fsa_halfplane_make(double a, double b, double c, int label, fsa_halfplane *out)
{
    double n = sqrt(a * a + b * b);
    if (out == NULL || !isfinite(n) || !isfinite(c)) {
        return FSA_E_ARG;
    }
    /* Below this the row says nothing about (u, x) that rounding could not
     * flip; the caller decides from c alone. */
    if (n <= 1e-12 * (1.0 + fabs(c))) {
        return FSA_E_DEGENERATE;
    }
    out->a = a / n;
    out->b = b / n;
    out->c = c / n;
    out->label = label;
    return FSA_OK;
}

fsa_status fsa_polygon_box(fsa_polygon *p, double u_min, double u_max,
                           double x_min, double x_max)
{
    if (p == NULL || !(u_min <= u_max) || !(x_min <= x_max) || !isfinite(u_min) ||
        !isfinite(u_max) || !isfinite(x_min) || !isfinite(x_max)) {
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

/* Append a vertex, merging it with the previous one if they coincide: the
 * merged vertex keeps the label of the edge that leaves it. */
static void push_vertex(fsa_polygon *q, double u, double x, int label)
{
    if (q->n > 0 && same_point(q->u[q->n - 1], q->x[q->n - 1], u, x)) {
        q->label[q->n - 1] = label;
        return;
    }
    q->u[q->n] = u;
    q->x[q->n] = x;
    q->label[q->n] = label;
    q->n++;
}

/* Close the ring: drop a last vertex that coincides with the first. */
static void close_ring(fsa_polygon *q)
{
    if (q->n > 1 && same_point(q->u[0], q->x[0], q->u[q->n - 1], q->x[q->n - 1])) {
        q->n--;
    }
}

fsa_status fsa_polygon_clip(fsa_polygon *p, const fsa_halfplane *h, double eps)
{
    fsa_polygon q;
    double d[FSA_POLY_MAX_VERTS];
    int i, n_out = 0;
    if (p == NULL || h == NULL || p->n < 0 || p->n > FSA_POLY_MAX_VERTS) {
        return FSA_E_ARG;
    }
    for (i = 0; i < p->n; ++i) {
        d[i] = h->a * p->u[i] + h->b * p->x[i] + h->c;
        n_out += d[i] > eps;
    }
    if (n_out == 0) {
        return FSA_OK;
    }
    if (p->n + 1 > FSA_POLY_MAX_VERTS) {
        return FSA_E_CAPACITY;
    }
    q.n = 0;
    for (i = 0; i < p->n; ++i) {
        int j = (i + 1) % p->n;
        int in_i = d[i] <= eps, in_j = d[j] <= eps;
        if (in_i) {
            push_vertex(&q, p->u[i], p->x[i], p->label[i]);
        }
        if (in_i != in_j) {
            /* The edge crosses the line: the crossing starts the clip edge
             * when leaving, or continues the old edge when entering. */
            double den = d[i] - d[j];
            double f = den != 0.0 ? d[i] / den : 0.0;
            f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
            push_vertex(&q, p->u[i] + f * (p->u[j] - p->u[i]),
                        p->x[i] + f * (p->x[j] - p->x[i]),
                        in_i ? h->label : p->label[i]);
        }
    }
    close_ring(&q);
    *p = q;
    return FSA_OK;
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

/* Range of coordinate `w` over the polygon's intersection with the line
 * {v = v0}, where (v, w) is (x, u) or (u, x). Shared by the two slices. */
static int slice(const int n, const double *v, const double *w, double v0, double eps,
                 double *lo, double *hi)
{
    int i, hit = 0;
    double mn = 0.0, mx = 0.0;
    for (i = 0; i < n; ++i) {
        int j = (i + 1) % n;
        double cand[2];
        int nc = 0, c;
        if (fabs(v[i] - v0) <= eps) {
            cand[nc++] = w[i];
        }
        if ((v[i] - v0 > eps && v[j] - v0 < -eps) || (v[i] - v0 < -eps && v[j] - v0 > eps)) {
            double f = (v0 - v[i]) / (v[j] - v[i]);
            cand[nc++] = w[i] + f * (w[j] - w[i]);
        }
        for (c = 0; c < nc; ++c) {
            if (!hit || cand[c] < mn) {
                mn = cand[c];
            }
            if (!hit || cand[c] > mx) {
                mx = cand[c];
            }
            hit = 1;
        }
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
    int a = (i + p->n - 1) % p->n, b = (i + 1) % p->n;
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
