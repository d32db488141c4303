/* A ball wheel on the heightmap: the centre locus, its normal and contact,
 * and its kinks (see fsa/wheel.h; docs/model.md §Wheels). */
#include "fsa/wheel.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

/* A step of the ascent below this ends it (m): the locus height is then
 * exact to second order (the envelope), its gradient to H_z * 1e-12. */
#define STEP_DONE_M 1e-12
/* Largest step left when the bound is hit that still counts as settled. */
#define STEP_SETTLED_M 1e-9
/* Finite-difference step of the terrain's Hessian, in cells. */
#define HESS_CELLS 1e-6
/* Halvings of a step that does not raise the dilation. */
#define MAX_HALVINGS 30

/* The dilation phi(q) = z(q) + sqrt(r^2 - |q - p|^2) at one q. */
typedef struct probe {
    double qx, qy, z, gx, gy, s, phi;
} probe;

typedef struct ball {
    const fsa_terrain *t;
    double px, py, r, r2;
} ball;

/* phi at q (inside the ball's reach: |q - p| < r). */
static fsa_status eval(const ball *b, double qx, double qy, probe *o)
{
    double dx = qx - b->px, dy = qy - b->py, s2 = b->r2 - dx * dx - dy * dy;
    fsa_status st;
    if (!(s2 > 0.0)) {
        return FSA_E_DEGENERATE;
    }
    st = fsa_terrain_height(b->t, qx, qy, &o->z, &o->gx, &o->gy);
    o->qx = qx;
    o->qy = qy;
    o->s = sqrt(s2);
    o->phi = o->z + o->s;
    return st;
}

/* The ascent direction at P: Newton's on phi where its Hessian is negative
 * definite (H = H_z - I/s - d d^T/s^3, H_z by differences of the bicubic
 * gradient), else the gradient scaled by s (the sqrt term's own Newton
 * step). */
static fsa_status direction(const ball *b, const probe *p, double *ux, double *uy)
{
    double e = HESS_CELLS * b->t->cell_m, dx = p->qx - b->px, dy = p->qy - b->py;
    double inv_s = 1.0 / p->s, inv_s3 = inv_s * inv_s * inv_s;
    double fx = p->gx - dx * inv_s, fy = p->gy - dy * inv_s;
    double gx1, gy1, gx2, gy2, hxx, hxy, hyy, det;
    fsa_status st = fsa_terrain_height(b->t, p->qx + e, p->qy, NULL, &gx1, &gy1);
    if (st == FSA_OK) {
        st = fsa_terrain_height(b->t, p->qx, p->qy + e, NULL, &gx2, &gy2);
    }
    if (st != FSA_OK) {
        return st;
    }
    hxx = (gx1 - p->gx) / e - inv_s - dx * dx * inv_s3;
    hyy = (gy2 - p->gy) / e - inv_s - dy * dy * inv_s3;
    hxy = 0.5 * ((gy1 - p->gy) + (gx2 - p->gx)) / e - dx * dy * inv_s3;
    det = hxx * hyy - hxy * hxy;
    if (hxx < 0.0 && det > 0.0) {
        *ux = -(hyy * fx - hxy * fy) / det;
        *uy = -(hxx * fy - hxy * fx) / det;
    } else {
        /* Not concave here: along the gradient f, to the maximum of the
         * quadratic model on that line where it curves down; where it
         * curves up (a concave toe tighter than the ball: the maximum lies
         * on the next face), as far as the ball reaches (ascend trims the
         * step to half the room left and halves it until phi rises). */
        double ff = fx * fx + fy * fy, fhf = fx * (hxx * fx + hxy * fy) + fy * (hxy * fx + hyy * fy);
        double k = fhf < 0.0 ? -ff / fhf : ff > 0.0 ? b->r / sqrt(ff) : 0.0;
        *ux = fx * k;
        *uy = fy * k;
    }
    return FSA_OK;
}

/* Damped Newton ascent of phi from P (bounded): steps stay inside the
 * ball's reach (at most half-way to its rim), and are halved until phi
 * does not fall. On return P is the (local) maximiser. */
static fsa_status ascend(const ball *b, probe *p)
{
    double last = INFINITY;
    int it;
    for (it = 0; it < FSA_WHEEL_MAX_ITER; ++it) {
        double ux, uy, len, dx, dy, room, k;
        int h;
        probe q;
        fsa_status st = direction(b, p, &ux, &uy);
        if (st != FSA_OK) {
            return st;
        }
        len = sqrt(ux * ux + uy * uy);
        if (!isfinite(len)) {
            return FSA_E_DEGENERATE;
        }
        if (len < STEP_DONE_M) {
            return FSA_OK;
        }
        /* At most half the way to the rim along the step. */
        dx = p->qx - b->px;
        dy = p->qy - b->py;
        room = b->r - sqrt(dx * dx + dy * dy);
        k = len > 0.5 * room ? 0.5 * room / len : 1.0;
        for (h = 0; h < MAX_HALVINGS; ++h) {
            st = eval(b, p->qx + k * ux, p->qy + k * uy, &q);
            if (st == FSA_E_UNKNOWN_TERRAIN) {
                return st;
            }
            /* Rounding: near the maximum phi is flat to within its last
             * bits over the last steps, which are still worth taking. */
            if (st == FSA_OK && q.phi >= p->phi - 4.0 * DBL_EPSILON * (1.0 + fabs(p->phi))) {
                break;
            }
            k *= 0.5;
        }
        if (h == MAX_HALVINGS) {
            /* No step raises phi: it is at its maximum to rounding. */
            return FSA_OK;
        }
        last = k * len;
        *p = q;
        if (last < STEP_DONE_M) {
            return FSA_OK;
        }
    }
    return last < STEP_SETTLED_M ? FSA_OK : FSA_E_NO_CONVERGENCE;
}

/* phi at grid node (i, j) if it lies strictly inside the ball's reach;
 * -INFINITY outside it; NaN for an unknown node. */
static double node_phi(const ball *b, int32_t i, int32_t j, double *x, double *y)
{
    double dx, dy, s2;
    *x = b->t->x0_m + (double)i * b->t->cell_m;
    *y = b->t->y0_m + (double)j * b->t->cell_m;
    dx = *x - b->px;
    dy = *y - b->py;
    s2 = b->r2 - dx * dx - dy * dy;
    if (!(s2 > 0.0)) {
        return -INFINITY;
    }
    return fsa_terrain_sample(b->t, i, j) + sqrt(s2);
}

/* The node square that covers the ball's reach. */
static void node_range(const ball *b, int32_t *i0, int32_t *j0, int32_t *k)
{
    *k = (int32_t)ceil(b->r * b->t->inv_cell);
    *i0 = (int32_t)floor((b->px - b->t->x0_m) * b->t->inv_cell + 0.5) - *k;
    *j0 = (int32_t)floor((b->py - b->t->y0_m) * b->t->inv_cell + 0.5) - *k;
}

/* The best node inside the reach (best->phi -INFINITY if none).
 * Unknown: a node inside the reach that is unknown or off the map. */
static fsa_status best_node(const ball *b, probe *best)
{
    int32_t i0, j0, k, i, j;
    node_range(b, &i0, &j0, &k);
    best->phi = -INFINITY;
    best->qx = b->px;
    best->qy = b->py;
    for (j = j0; j <= j0 + 2 * k; ++j) {
        for (i = i0; i <= i0 + 2 * k; ++i) {
            double x, y, f = node_phi(b, i, j, &x, &y);
            if (isnan(f)) {
                return FSA_E_UNKNOWN_TERRAIN;
            }
            if (f > best->phi) {
                best->phi = f;
                best->qx = x;
                best->qy = y;
            }
        }
    }
    return FSA_OK;
}

/* Ascend from (x, y), or from below the centre when that is higher. */
/* Ascend from the highest of: the point below the centre, the best node
 * (start), and near (x, y) when given and within the ball's reach (a
 * contact of a nearby query: then mostly one or two Newton steps are left). */
static fsa_status refine(const ball *b, const probe *start, const double *near, probe *out)
{
    probe c, h;
    fsa_status st = eval(b, b->px, b->py, &c);
    if (st != FSA_OK) {
        return st;
    }
    if (start->phi > c.phi) {
        st = eval(b, start->qx, start->qy, &c);
        if (st != FSA_OK) {
            return st;
        }
    }
    if (near != NULL && eval(b, near[0], near[1], &h) == FSA_OK && h.phi > c.phi) {
        c = h;
    }
    *out = c;
    return ascend(b, out);
}

static double dist(const probe *p, const probe *q)
{
    double dx = p->qx - q->qx, dy = p->qy - q->qy;
    return sqrt(dx * dx + dy * dy);
}

/* Whether the contact leaves its face when the ball moves from centre
 * (b->px, b->py), its contact *c, by t along (ex, ey): the face is
 * followed by an ascent started from the contact moved with the centre
 * (local). It jumps if that ascent slides away (the face ended under the
 * ball: the contact moved more than JUMP_RATIO t, where a smooth locus
 * moves it t R / (R + r) over a crest of radius R, t R / (R - r) in a
 * trough of radius R > r), or if a grid node within reach, away from
 * local, stands higher than local's maximum (another face is higher).
 * *next: local (the contact at the moved centre, while no jump). */
#define JUMP_RATIO 3.0
static fsa_status leaves_face(const ball *b, const probe *c, double ex, double ey, double t,
                              int *out, probe *next)
{
    ball m = *b;
    probe node;
    double sep = 0.01 * b->r;
    fsa_status st;
    m.px = b->px + t * ex;
    m.py = b->py + t * ey;
    *out = 0;
    st = eval(&m, c->qx + t * ex, c->qy + t * ey, next);
    if (st == FSA_OK) {
        st = ascend(&m, next);
    }
    if (st == FSA_OK) {
        st = best_node(&m, &node);
    }
    if (st != FSA_OK) {
        return st;
    }
    *out = dist(c, next) > JUMP_RATIO * t + sep ||
           (node.phi > next->phi + 4.0 * DBL_EPSILON * (1.0 + fabs(next->phi)) &&
            dist(&node, next) > sep);
    return FSA_OK;
}

/* Steps of the march along one direction, and halvings that locate a
 * kink once a step has jumped. */
#define KINK_STEPS 4
#define KINK_BISECTIONS 10

/* The distance to the first kink along (ex, ey) within reach (INFINITY if
 * none): the contact followed in KINK_STEPS steps, then bisection of the
 * step that jumped. Terrain unknown on the way ends the march (nothing
 * known to touch there). */
static fsa_status kink_along(const ball *b, const probe *c, double ex, double ey, double reach,
                             double *kink_m)
{
    ball at = *b;
    probe cur = *c, next;
    double s = 0.0, step = reach / KINK_STEPS;
    int k, jumped = 0;
    fsa_status st = FSA_OK;
    *kink_m = INFINITY;
    for (k = 0; k < KINK_STEPS && !jumped; ++k) {
        st = leaves_face(&at, &cur, ex, ey, step, &jumped, &next);
        if (st != FSA_OK || jumped) {
            break;
        }
        at.px += step * ex;
        at.py += step * ey;
        s += step;
        cur = next;
    }
    if (st == FSA_E_UNKNOWN_TERRAIN) {
        return FSA_OK;
    }
    for (k = 0; st == FSA_OK && jumped && k < KINK_BISECTIONS; ++k) {
        int j;
        step *= 0.5;
        st = leaves_face(&at, &cur, ex, ey, step, &j, &next);
        if (st == FSA_OK && !j) {
            at.px += step * ex;
            at.py += step * ey;
            s += step;
            cur = next;
        }
    }
    if (st == FSA_OK && jumped) {
        *kink_m = s + step;
    }
    return st == FSA_E_UNKNOWN_TERRAIN ? FSA_OK : st;
}

/* Whether no kink can lie within reach, provably: a ball of radius r
 * touches two points only if, on the segment between them, the terrain's
 * second derivative along it exceeds that of the ball's lower arc, >= 1/r
 * (the gap between arc and terrain vanishes at both ends and is positive
 * between, so it curves down somewhere). Along any direction u,
 * z_uu <= max(z_xx, z_yy) + |z_xy|, and on the Catmull-Rom bicubic
 * |z_xx| <= 3.75 max|D_xx| / cell^2 (p'' = (1-t)(2 D1 - D2) + t(2 D2 - D1)
 * in a cell, the other axis's weights summing to at most 1.25 in absolute
 * value), |z_xy| <= 2.25 max|D_xy| / cell^2 (the derivative weights'
 * partial sums add up to at most 1.5 per axis), over the node differences
 * D_xx = z(i+1) - 2 z(i) + z(i-1), D_xy = the 2x2 mixed difference, of
 * every node whose stencil the balls within reach read. 0 (search) where a
 * node is unknown or the bound reaches 0.9 / r. Cost: (2k+5)^2 nodes, k =
 * ceil((r + reach) / cell), 6 reads each: a fraction of one ascent. */
static int no_kink_within(const ball *b, double reach)
{
    const fsa_terrain *t = b->t;
    int32_t k = (int32_t)ceil((b->r + reach) * t->inv_cell) + 2, i, j, i0, j0;
    double dmax = 0.0, mmax = 0.0;
    i0 = (int32_t)floor((b->px - t->x0_m) * t->inv_cell + 0.5) - k;
    j0 = (int32_t)floor((b->py - t->y0_m) * t->inv_cell + 0.5) - k;
    for (j = j0; j <= j0 + 2 * k; ++j) {
        for (i = i0; i <= i0 + 2 * k; ++i) {
            double z = fsa_terrain_sample(t, i, j);
            double dxx = fsa_terrain_sample(t, i + 1, j) - 2.0 * z + fsa_terrain_sample(t, i - 1, j);
            double dyy = fsa_terrain_sample(t, i, j + 1) - 2.0 * z + fsa_terrain_sample(t, i, j - 1);
            double dxy = fsa_terrain_sample(t, i + 1, j + 1) - fsa_terrain_sample(t, i + 1, j) -
                         fsa_terrain_sample(t, i, j + 1) + z;
            if (!(isfinite(dxx) && isfinite(dyy) && isfinite(dxy))) {
                return 0;
            }
            dmax = fmax(dmax, fmax(fabs(dxx), fabs(dyy)));
            mmax = fmax(mmax, fabs(dxy));
        }
    }
    return (3.75 * dmax + 2.25 * mmax) * (t->inv_cell * t->inv_cell) * b->r < 0.9;
}

/* The nearest kink within reach along +-x and +-y. */
static fsa_status find_kink(const ball *b, const probe *c, double reach, double *kink_m)
{
    static const double dirs[4][2] = {{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}};
    int d;
    *kink_m = INFINITY;
    if (no_kink_within(b, reach)) {
        return FSA_OK;
    }
    for (d = 0; d < 4; ++d) {
        double k;
        fsa_status st = kink_along(b, c, dirs[d][0], dirs[d][1], reach, &k);
        if (st != FSA_OK) {
            return st;
        }
        *kink_m = k < *kink_m ? k : *kink_m;
    }
    return FSA_OK;
}

static void write_out(const probe *p, double kink_m, fsa_wheel_contact *out)
{
    out->z_m = p->phi;
    out->dzdx = p->gx;
    out->dzdy = p->gy;
    out->normal = fsa_v3_unit(fsa_v3(-p->gx, -p->gy, 1.0));
    out->contact = fsa_v3(p->qx, p->qy, p->z);
    out->kink_m = kink_m;
}

fsa_status fsa_wheel_locus(const fsa_terrain *t, double r_m, double x_m, double y_m,
                           int want_kink, fsa_wheel_contact *out)
{
    return fsa_wheel_locus_near(t, r_m, x_m, y_m, want_kink, NULL, out);
}

fsa_status fsa_wheel_locus_near(const fsa_terrain *t, double r_m, double x_m, double y_m,
                                int want_kink, const fsa_vec3 *near, fsa_wheel_contact *out)
{
    ball b;
    double hint[2] = {0.0, 0.0};
    probe start, p1 = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double kink_m = INFINITY;
    fsa_status st;
    if (t == NULL || out == NULL || !isfinite(x_m) || !isfinite(y_m) || !(r_m >= 0.0) ||
        !isfinite(r_m)) {
        return FSA_E_ARG;
    }
    if (r_m == 0.0) {
        p1.z = p1.gx = p1.gy = NAN; /* stays so where the query fails */
        st = fsa_terrain_height(t, x_m, y_m, &p1.z, &p1.gx, &p1.gy);
        p1.qx = x_m;
        p1.qy = y_m;
        p1.phi = p1.z;
        write_out(&p1, INFINITY, out);
        return st;
    }
    if (r_m * t->inv_cell > (double)FSA_WHEEL_MAX_CELLS) {
        return FSA_E_CAPACITY;
    }
    b.t = t;
    b.px = x_m;
    b.py = y_m;
    b.r = r_m;
    b.r2 = r_m * r_m;
    if (near != NULL) {
        hint[0] = near->x;
        hint[1] = near->y;
    }
    st = best_node(&b, &start);
    if (st == FSA_OK) {
        st = refine(&b, &start, near != NULL && isfinite(near->x + near->y) ? hint : NULL, &p1);
    }
    if (st == FSA_OK && want_kink) {
        st = find_kink(&b, &p1, fsa_wheel_kink_reach(t, r_m), &kink_m);
    }
    if (st != FSA_OK) {
        return st;
    }
    write_out(&p1, kink_m, out);
    return FSA_OK;
}

double fsa_wheel_kink_reach(const fsa_terrain *t, double r_m)
{
    (void)r_m;
    return t != NULL ? t->cell_m : 0.0;
}
