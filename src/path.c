/* Path geometry: resampling the spline (fsa/spline.h), poses and finite
 * differences (see fsa/path.h; docs/model.md §Path, §Conventions). */
#include "fsa/path.h"

#include <math.h>
#include <stddef.h>

/* Pose tolerance of fsa_path_solve_poses, m: far below anything the
 * finite differences resolve, so closed forms hold to 1e-9. */
#define POSE_TOL_M 1e-10

fsa_status fsa_path_sample(const fsa_spline *sp, double step_m, fsa_path_point *pts,
                           int capacity, int *n_out)
{
    int n, i;
    double s0, len;
    if (sp == NULL || pts == NULL || n_out == NULL || !(step_m > 0.0) || !isfinite(step_m)) {
        return FSA_E_ARG;
    }
    /* Samples at the start, step, 2 step, ... past it and the end point
     * (unless the last regular sample already sits on it). The start is 0
     * but for a local spline with carried arc lengths (spline.h). */
    if (sp->n < 2) {
        return FSA_E_ARG;
    }
    s0 = sp->knots[0].s0_m;
    len = sp->length_m - s0;
    n = (int)floor(len / step_m + 1e-9) + 1;
    if ((double)(n - 1) * step_m < len - 1e-9 * (1.0 + len)) {
        n++;
    }
    *n_out = 0;
    if (n > capacity) {
        return FSA_E_CAPACITY;
    }
    for (i = 0; i < n; ++i) {
        double s = i == n - 1 ? sp->length_m : s0 + (double)i * step_m;
        fsa_status st = fsa_spline_eval(sp, s, &pts[i].x_m, &pts[i].y_m, &pts[i].psi_rad);
        if (st != FSA_OK) {
            return st;
        }
        pts[i].status = FSA_E_ARG;
        pts[i].s_m = s;
    }
    *n_out = n;
    return FSA_OK;
}

/* Warm start of point i's pose solve (fewer iterations; the tolerance, not
 * the start, sets the accuracy): extrapolated from the up to three solved
 * points right before it, into point i's own pose (free until solved). */
static const fsa_pose *path_guess(fsa_path_point *pts, int i)
{
    const fsa_pose *prev[3];
    int n = 0, k;
    while (n < 3 && i - n - 1 >= 0 && pts[i - n - 1].status == FSA_OK) {
        n++;
    }
    if (n == 0) {
        return NULL;
    }
    for (k = 0; k < n; ++k) {
        prev[k] = &pts[i - n + k].pose;
    }
    fsa_pose_extrapolate(prev, n, &pts[i].pose);
    return &pts[i].pose;
}

fsa_status fsa_path_solve_poses(const fsa_terrain *t, const fsa_vehicle *v, fsa_path_point *pts,
                                int n, int *n_ok)
{
    int i, ok = 0;
    if (t == NULL || v == NULL || pts == NULL || n < 0) {
        return FSA_E_ARG;
    }
    for (i = 0; i < n; ++i) {
        pts[i].status = fsa_pose_solve_from(t, v, pts[i].x_m, pts[i].y_m, pts[i].psi_rad,
                                            POSE_TOL_M, path_guess(pts, i), &pts[i].pose);
        ok += pts[i].status == FSA_OK;
    }
    if (n_ok != NULL) {
        *n_ok = ok;
    }
    return FSA_OK;
}

/* ---- Finite differences on the non-uniform s grid --------------------- */

/* First and second derivative weights at abscissa `at` of the quadratic
 * through (s[0], s[1], s[2]) (Lagrange): exact for quadratics, O(h^2) for
 * the first derivative at the centre, O(h) at the ends. */
static void lagrange3(const double s[3], double at, double w1[3], double w2[3])
{
    int i;
    for (i = 0; i < 3; ++i) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        double inv = 1.0 / ((s[i] - s[j]) * (s[i] - s[k]));
        w1[i] = ((at - s[j]) + (at - s[k])) * inv;
        w2[i] = 2.0 * inv;
    }
}

/* w[0] R_0 + w[1] R_1 + w[2] R_2 over the stencil's attitudes: a finite
 * difference of R, entry by entry (one expression each, no accumulator
 * in memory). */
static fsa_mat3 weighted_sum(const fsa_path_point *const st[3], const double w[3])
{
    fsa_mat3 d;
    int r, c;
    for (r = 0; r < 3; ++r) {
        for (c = 0; c < 3; ++c) {
            d.m[r][c] = w[0] * st[0]->pose.R.m[r][c] + w[1] * st[1]->pose.R.m[r][c] +
                        w[2] * st[2]->pose.R.m[r][c];
        }
    }
    return d;
}

static fsa_vec3 vee_skew(const fsa_mat3 *r, const fsa_mat3 *d)
{
    /* vee of the skew part of S = R^T D (docs/model.md §Frames / paper eq. 5):
     * S_ij = r_i . d_j over the columns, only the off-diagonal pairs. */
    fsa_vec3 r0 = fsa_m3_col(r, 0), r1 = fsa_m3_col(r, 1), r2 = fsa_m3_col(r, 2);
    fsa_vec3 d0 = fsa_m3_col(d, 0), d1 = fsa_m3_col(d, 1), d2 = fsa_m3_col(d, 2);
    return fsa_v3(0.5 * (fsa_v3_dot(r2, d1) - fsa_v3_dot(r1, d2)),
                  0.5 * (fsa_v3_dot(r0, d2) - fsa_v3_dot(r2, d0)),
                  0.5 * (fsa_v3_dot(r1, d0) - fsa_v3_dot(r0, d1)));
}

fsa_status fsa_path_differentiate_at(const fsa_path_point *p0, const fsa_path_point *p1,
                                     const fsa_path_point *p2, fsa_path_point *at)
{
    const fsa_path_point *st[3];
    double s[3], w1[3], w2[3];
    fsa_mat3 d1, d2;
    fsa_vec3 t = fsa_v3(0, 0, 0), k = fsa_v3(0, 0, 0);
    int i;
    if (p0 == NULL || p1 == NULL || p2 == NULL || at == NULL) {
        return FSA_E_ARG;
    }
    st[0] = p0;
    st[1] = p1;
    st[2] = p2;
    for (i = 0; i < 3; ++i) {
        s[i] = st[i]->s_m;
    }
    if (!(s[1] > s[0]) || !(s[2] > s[1])) {
        return FSA_E_DEGENERATE;
    }
    lagrange3(s, at->s_m, w1, w2);
    d1 = weighted_sum(st, w1);
    d2 = weighted_sum(st, w2);
    for (i = 0; i < 3; ++i) {
        t = fsa_v3_add(t, fsa_v3_scale(st[i]->pose.c, w1[i]));
        k = fsa_v3_add(k, fsa_v3_scale(st[i]->pose.c, w2[i]));
    }
    at->t = fsa_v3_unit(t);
    at->k = k;
    /* S(W_s) = R^T R'; d/ds gives S(W_ss) = skew(R^T R'') because R'^T R'
     * is symmetric: one stencil gives both rates. */
    at->w_s = vee_skew(&at->pose.R, &d1);
    at->w_ss = vee_skew(&at->pose.R, &d2);
    return FSA_OK;
}

/* A point keeps its pose when only its finite-difference stencil failed. */
static int has_pose(fsa_status st)
{
    return st == FSA_OK || st == FSA_E_NO_NEIGHBOUR;
}

fsa_status fsa_path_differentiate(fsa_path_point *pts, int n)
{
    int i;
    if (pts == NULL || n < 3) {
        return FSA_E_ARG;
    }
    /* s: 3-D chord length of the CG polyline; across a point without a pose
     * the horizontal step stands in (its derivatives are invalid anyway). */
    pts[0].s_m = 0.0;
    for (i = 1; i < n; ++i) {
        int both = has_pose(pts[i].status) && has_pose(pts[i - 1].status);
        double ds = both ? fsa_v3_norm(fsa_v3_sub(pts[i].pose.c, pts[i - 1].pose.c))
                         : hypot(pts[i].x_m - pts[i - 1].x_m, pts[i].y_m - pts[i - 1].y_m);
        pts[i].s_m = pts[i - 1].s_m + ds;
    }
    for (i = 0; i < n; ++i) {
        /* Central stencil inside, one-sided at the ends. */
        int base = i == 0 ? 0 : (i == n - 1 ? n - 3 : i - 1);
        int idx[3];
        idx[0] = base;
        idx[1] = base + 1;
        idx[2] = base + 2;
        if (!has_pose(pts[i].status)) {
            continue;
        }
        if (!has_pose(pts[idx[0]].status) || !has_pose(pts[idx[1]].status) ||
            !has_pose(pts[idx[2]].status)) {
            pts[i].status = FSA_E_NO_NEIGHBOUR;
            continue;
        }
        pts[i].status = fsa_path_differentiate_at(&pts[idx[0]], &pts[idx[1]], &pts[idx[2]], &pts[i]);
    }
    return FSA_OK;
}
