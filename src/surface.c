/* Noise-aware surface estimate: separable local quadratic fits, ICI scale
 * choice, C1 blend of the fits (see fsa/surface.h; docs/results.md "Noisy maps"). */
#include "fsa/surface.h"

#include <math.h>
#include <stddef.h>

#define R_MAX FSA_SURFACE_MAX_RADIUS

/* The blend's largest node reach, cells (see the blend below). */
#ifndef FSA_SURFACE_BLEND_RADIUS
#define FSA_SURFACE_BLEND_RADIUS 8
#endif

/* The distinct x half-sizes of the bank: each gets one set of moment rows. */
#define N_RX FSA_SURFACE_RX
static const int32_t rx_list[N_RX] = {1, 2, 3, 4, 5, 8, 12, 16, 24, 32};

/* Monomials of the quadratic, x = (1, X, Y, X^2/2, XY, Y^2/2): exponents of
 * X and Y and the coefficient. */
static const int ex[FSA_SF_N] = {0, 1, 0, 2, 1, 0};
static const int ey[FSA_SF_N] = {0, 0, 1, 0, 1, 2};
static const double cq[FSA_SF_N] = {1.0, 1.0, 1.0, 0.5, 1.0, 0.5};

#if R_MAX < 32
#error "FSA_SURFACE_MAX_RADIUS must hold the bank's largest kernel (32 cells)"
#endif

/* Epanechnikov weight of offset d (cells) in a kernel of half-size r:
 * positive on every tap |d| <= r, 0 beyond. */
static double epan(int32_t d, int32_t r)
{
    double u = (double)d / (double)(r + 1);
    return d > r || d < -r ? 0.0 : 1.0 - u * u;
}

/* 1-D moments sum_d w(d)^pw (d cell)^a, a = 0..4. */
static void moments_1d(int32_t r, double cell, int pw, double m[5])
{
    int32_t d;
    int a;
    for (a = 0; a < 5; ++a) {
        m[a] = 0.0;
    }
    for (d = -r; d <= r; ++d) {
        double w = epan(d, r), x = (double)d * cell, xa = 1.0;
        w = pw == 2 ? w * w : w;
        for (a = 0; a < 5; ++a) {
            m[a] += w * xa;
            xa *= x;
        }
    }
}

/* Moment matrix sum w x x^T of the product kernel from its 1-D moments. */
static void moment_matrix(const double mx[5], const double my[5], double m[FSA_SF_N][FSA_SF_N])
{
    int q, r;
    for (q = 0; q < FSA_SF_N; ++q) {
        for (r = 0; r < FSA_SF_N; ++r) {
            m[q][r] = cq[q] * cq[r] * mx[ex[q] + ex[r]] * my[ey[q] + ey[r]];
        }
    }
}

/* Gauss-Jordan inverse with partial pivoting; 0 if (near) singular. */
static int invert6(double a[FSA_SF_N][FSA_SF_N], double inv[FSA_SF_N][FSA_SF_N])
{
    int c, r, k;
    for (r = 0; r < FSA_SF_N; ++r) {
        for (c = 0; c < FSA_SF_N; ++c) {
            inv[r][c] = r == c ? 1.0 : 0.0;
        }
    }
    for (c = 0; c < FSA_SF_N; ++c) {
        int piv = c;
        double d;
        for (r = c + 1; r < FSA_SF_N; ++r) {
            piv = fabs(a[r][c]) > fabs(a[piv][c]) ? r : piv;
        }
        if (!(fabs(a[piv][c]) > 1e-300)) {
            return 0;
        }
        for (k = 0; k < FSA_SF_N; ++k) {
            double t = a[c][k], u = inv[c][k];
            a[c][k] = a[piv][k];
            inv[c][k] = inv[piv][k];
            a[piv][k] = t;
            inv[piv][k] = u;
        }
        d = 1.0 / a[c][c];
        for (k = 0; k < FSA_SF_N; ++k) {
            a[c][k] *= d;
            inv[c][k] *= d;
        }
        for (r = 0; r < FSA_SF_N; ++r) {
            double f = a[r][c];
            if (r == c || f == 0.0) {
                continue;
            }
            for (k = 0; k < FSA_SF_N; ++k) {
                a[r][k] -= f * a[c][k];
                inv[r][k] -= f * inv[c][k];
            }
        }
    }
    return 1;
}

/* Each parameter's bias bound for a unit third-derivative rate: the
 * estimator of parameter p is sum_i l_i z_i with l_i = w_i (Minv x_i)_p,
 * exact on quadratics, so its bias on z = quadratic + R3, |R3(d)| <=
 * |d|^3 / 6, is at most sum_i |l_i| |d_i|^3 / 6 (fsa/surface.h,
 * fsa_surface_bank_class). |l_i| is not separable: one pass over the taps,
 * once per kernel. */
static void kernel_cubic(fsa_surface_kernel *k, double cell)
{
    int32_t dx, dy;
    int p, q;
    for (p = 0; p < FSA_SF_N; ++p) {
        k->bias_unit[p] = 0.0;
    }
    for (dy = -k->ry; dy <= k->ry; ++dy) {
        for (dx = -k->rx; dx <= k->rx; ++dx) {
            double X = (double)dx * cell, Y = (double)dy * cell, w = epan(dx, k->rx) * epan(dy, k->ry);
            double x[FSA_SF_N] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0}, r = sqrt(X * X + Y * Y);
            x[1] = X;
            x[2] = Y;
            x[3] = 0.5 * X * X;
            x[4] = X * Y;
            x[5] = 0.5 * Y * Y;
            for (p = 0; p < FSA_SF_N; ++p) {
                double l = 0.0;
                for (q = 0; q < FSA_SF_N; ++q) {
                    l += k->minv[p][q] * x[q];
                }
                k->bias_unit[p] += fabs(w * l) * r * r * r / 6.0;
            }
        }
    }
}

/* One kernel: its inverse moment matrix and, for unit noise, the standard
 * error of each parameter, sqrt(diag(Minv M2 Minv)) with M2 = sum w^2 x x^T
 * (the covariance of a fixed linear estimator). */
static int kernel_init(fsa_surface_kernel *k, int32_t rx, int32_t ry, double cell)
{
    double mx[5], my[5], m[FSA_SF_N][FSA_SF_N], m2[FSA_SF_N][FSA_SF_N];
    int p, q, r;
    k->rx = rx;
    k->ry = ry;
    moments_1d(rx, cell, 1, mx);
    moments_1d(ry, cell, 1, my);
    moment_matrix(mx, my, m);
    if (!invert6(m, k->minv)) {
        return 0;
    }
    moments_1d(rx, cell, 2, mx);
    moments_1d(ry, cell, 2, my);
    moment_matrix(mx, my, m2);
    for (p = 0; p < FSA_SF_N; ++p) {
        double v = 0.0;
        for (q = 0; q < FSA_SF_N; ++q) {
            for (r = 0; r < FSA_SF_N; ++r) {
                v += k->minv[p][q] * m2[q][r] * k->minv[r][p];
            }
        }
        k->se_unit[p] = sqrt(v > 0.0 ? v : 0.0);
    }
    {
        double c = 0.0, d = k->se_unit[FSA_SF_HXX] * k->se_unit[FSA_SF_HYY];
        for (q = 0; q < FSA_SF_N; ++q) {
            for (r = 0; r < FSA_SF_N; ++r) {
                c += k->minv[FSA_SF_HXX][q] * m2[q][r] * k->minv[r][FSA_SF_HYY];
            }
        }
        k->rho_hh = d > 0.0 ? c / d : 0.0;
    }
    kernel_cubic(k, cell);
    return 1;
}

fsa_status fsa_surface_bank_init(fsa_surface_bank *b, double cell_m, double gamma)
{
    /* Square 1, 2, 3, 5, 8, 12, 16, 24, 32; along x 4, 8, 16, 32 by 2; along y the same. */
    static const int32_t size[FSA_SURFACE_KERNELS][2] = {
        {1, 1}, {2, 2}, {3, 3}, {5, 5}, {8, 8}, {12, 12}, {16, 16}, {24, 24}, {32, 32},
        {4, 2}, {8, 2}, {16, 2}, {32, 2}, {2, 4}, {2, 8}, {2, 16}, {2, 32}};
    static const int8_t fam[FSA_SURFACE_FAMILIES][FSA_SURFACE_FAMILY_MAX] = {
        {0, 1, 2, 3, 4, 5, 6, 7, 8}, {0, 1, 9, 10, 11, 12, -1, -1, -1},
        {0, 1, 13, 14, 15, 16, -1, -1, -1}};
    int k, f;
    if (b == NULL || !(cell_m > 0.0) || !isfinite(cell_m) || !(gamma > 0.0) || !isfinite(gamma)) {
        return FSA_E_ARG;
    }
    b->cell_m = cell_m;
    b->gamma = gamma;
    b->m3 = 0.0;
    b->k_conf = 0.0;
    for (k = 0; k < FSA_SURFACE_KERNELS; ++k) {
        if (!kernel_init(&b->k[k], size[k][0], size[k][1], cell_m)) {
            return FSA_E_ARG; /* a cell so small the moments underflow */
        }
    }
    for (f = 0; f < FSA_SURFACE_FAMILIES; ++f) {
        for (k = 0; k < FSA_SURFACE_FAMILY_MAX; ++k) {
            b->family[f][k] = fam[f][k];
        }
    }
    return FSA_OK;
}

fsa_status fsa_surface_bank_class(fsa_surface_bank *b, double m3_per_m2, double k_conf)
{
    if (b == NULL || !(m3_per_m2 >= 0.0) || !isfinite(m3_per_m2) || !(k_conf >= 0.0) ||
        !isfinite(k_conf)) {
        return FSA_E_ARG;
    }
    b->m3 = m3_per_m2;
    b->k_conf = k_conf;
    return FSA_OK;
}

/* ---- Estimation ----------------------------------------------------- */

/* Slot of half-size rx in rx_list. */
static int rx_slot(int32_t rx)
{
    int s;
    for (s = 0; s < N_RX - 1 && rx_list[s] != rx; ++s) {
    }
    return s;
}

/* The workspace of one block: per x half-size, moment rows H_a (a = 0..2,
 * sum_dx w(dx) X^a z) and the largest variance along x, for rows
 * jb - R_MAX .. jb + nb - 1 + R_MAX. */
typedef struct block {
    const fsa_terrain *t;
    double *work;
    int32_t nx, jb, rows; /* rows = nb + 2 R_MAX */
} block;

static double *hrow(const block *bk, int slot, int a, int32_t j)
{
    /* a = 3 is the variance row */
    return bk->work + (((size_t)slot * 4 + (size_t)a) * (size_t)bk->rows +
                       (size_t)(j - (bk->jb - R_MAX))) * (size_t)bk->nx;
}

/* The variance of a cell: declared (t->var) or sigma^2, plus quantisation. */
static double cell_var(const fsa_terrain *t, int32_t i, int32_t j, double sigma2, double quant2)
{
    double v = t->var != NULL ? (double)t->var[fsa_terrain_index(t, i, j)] : NAN;
    return (isnan(v) ? sigma2 : v) + quant2;
}

/* Horizontal pass of one map row j for one half-size: NaN where the
 * window leaves the map or meets an unknown cell. */
static void horizontal_row(const block *bk, int slot, int32_t j, const double *z_row,
                           const double *v_row)
{
    const fsa_terrain *t = bk->t;
    int32_t rx = rx_list[slot], i, d;
    double w[2 * R_MAX + 1];
    double cell = t->cell_m;
    double *h0 = hrow(bk, slot, 0, j), *h1 = hrow(bk, slot, 1, j), *h2 = hrow(bk, slot, 2, j);
    double *hv = hrow(bk, slot, 3, j);
    for (d = -rx; d <= rx; ++d) {
        w[d + rx] = epan(d, rx);
    }
    for (i = 0; i < bk->nx; ++i) {
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, vm = 0.0;
        if (j < 0 || j >= t->ny || i - rx < 0 || i + rx >= t->nx) {
            h0[i] = h1[i] = h2[i] = hv[i] = NAN;
            continue;
        }
        for (d = -rx; d <= rx; ++d) {
            double z = z_row[i + d], wz = w[d + rx] * z, x = (double)d * cell;
            s0 += wz;
            s1 += wz * x;
            s2 += wz * x * x;
            vm = v_row[i + d] > vm ? v_row[i + d] : vm;
        }
        h0[i] = s0;
        h1[i] = s1;
        h2[i] = s2;
        hv[i] = vm;
    }
}

/* Every moment row of the block (heights relative to z_ref: a NaN for an
 * unknown cell spreads to every window that holds it). */
static void horizontal_pass(const block *bk, double sigma2, double quant2)
{
    const fsa_terrain *t = bk->t;
    /* The row's cells, after the moment rows in the workspace. */
    double *z_row = bk->work + (size_t)4 * N_RX * (size_t)bk->rows * (size_t)bk->nx;
    double *v_row = z_row + bk->nx;
    int32_t j, i;
    int s;
    for (j = bk->jb - R_MAX; j < bk->jb - R_MAX + bk->rows; ++j) {
        for (i = 0; j >= 0 && j < t->ny && i < t->nx; ++i) {
            z_row[i] = fsa_terrain_sample(t, i, j) - t->z_ref_m;
            v_row[i] = cell_var(t, i, j, sigma2, quant2);
        }
        for (s = 0; s < N_RX; ++s) {
            horizontal_row(bk, s, j, z_row, v_row);
        }
    }
}

/* The fit of kernel k at node (i, j): parameters b, standard errors se.
 * Returns 0 if the window leaves the map or meets an unknown cell. The
 * moment rows are read through one pointer per row kind, stepped by the
 * map's width (the same sums, in the same order, as indexing each row). */
static int fit_at(const block *bk, const fsa_surface_kernel *k, int32_t i, int32_t j,
                  double b[FSA_SF_N], double se[FSA_SF_N])
{
    int slot = rx_slot(k->rx), p, q;
    int32_t d;
    double s[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}, vmax = 0.0, rhs[FSA_SF_N];
    double cell = bk->t->cell_m;
    const double *h[3], *hv;
    ptrdiff_t step = (ptrdiff_t)bk->nx, o;
    if (j - k->ry < 0 || j + k->ry >= bk->t->ny) {
        return 0;
    }
    h[0] = hrow(bk, slot, 0, j) + i;
    h[1] = hrow(bk, slot, 1, j) + i;
    h[2] = hrow(bk, slot, 2, j) + i;
    hv = hrow(bk, slot, 3, j) + i;
    for (d = -k->ry; d <= k->ry; ++d) {
        double w = epan(d, k->ry), y = (double)d * cell, wy[3], v;
        int a;
        o = (ptrdiff_t)d * step;
        wy[0] = w;
        wy[1] = w * y;
        wy[2] = w * y * y;
        for (a = 0; a < 3; ++a) {
            double hh = h[a][o];
            s[a][0] += wy[0] * hh;
            s[a][1] += wy[1] * hh;
            s[a][2] += wy[2] * hh;
        }
        v = hv[o];
        vmax = v > vmax ? v : vmax;
        if (isnan(v)) {
            return 0;
        }
    }
    for (q = 0; q < FSA_SF_N; ++q) {
        rhs[q] = cq[q] * s[ex[q]][ey[q]];
    }
    for (p = 0; p < FSA_SF_N; ++p) {
        double v = 0.0;
        for (q = 0; q < FSA_SF_N; ++q) {
            v += k->minv[p][q] * rhs[q];
        }
        b[p] = v;
        se[p] = sqrt(vmax) * k->se_unit[p];
    }
    return isfinite(b[0]) && isfinite(b[1]) && isfinite(b[2]) && isfinite(b[3]) &&
           isfinite(b[4]) && isfinite(b[5]);
}

/* The selection criterion: a bound on the SE of the curvature along any
 * horizontal direction u, u_x^2 s_xx + 2 |u_x u_y| s_xy + u_y^2 s_yy. */
static double curvature_crit(const double se[FSA_SF_N])
{
    double m = se[FSA_SF_HXX] > se[FSA_SF_HYY] ? se[FSA_SF_HXX] : se[FSA_SF_HYY];
    return m + se[FSA_SF_HXY];
}

/* The smallest criterion kernel k can reach at a node whose own cell has
 * noise SD sd: every window holds that cell, so its largest variance is at
 * least sd^2 and each SE at least sd se_unit (computed as fit_at does, so
 * the floor holds in floating point too: sqrt, products, max and sums are
 * monotone). */
/* The blend reach of a node that keeps kernel k, cells: half the smaller
 * half-size (the node's reach field), as the blend reads it (node_reach). */
static int32_t kernel_reach(const fsa_surface_kernel *k)
{
    int32_t r = (k->rx < k->ry ? k->rx : k->ry) / 2;
    r = r > 1 ? r : 1;
    return r < FSA_SURFACE_BLEND_RADIUS ? r : FSA_SURFACE_BLEND_RADIUS;
}

/* The declared class's bias bounds of a node keeping kernel k, valid at any
 * point within its blend reach rho (fsa_surface_bank_class): the node's
 * quadratic read at an offset d, |d| < rho, errs by the parameters' biases
 * carried by d (Cauchy-Schwarz per Taylor term) plus the terrain's own
 * remainder past the quadratic. */
static void class_bias(const fsa_surface_bank *b, const fsa_surface_kernel *k,
                       double out[FSA_SF_N])
{
    const double *u = k->bias_unit, m3 = b->m3;
    double rho = (double)kernel_reach(k) * b->cell_m;
    double bh = (u[FSA_SF_HXX] > u[FSA_SF_HYY] ? u[FSA_SF_HXX] : u[FSA_SF_HYY]) + u[FSA_SF_HXY];
    out[FSA_SF_Z] = m3 * (u[FSA_SF_Z] + sqrt(u[FSA_SF_GX] * u[FSA_SF_GX] + u[FSA_SF_GY] * u[FSA_SF_GY]) * rho +
                          0.5 * bh * rho * rho + rho * rho * rho / 6.0);
    out[FSA_SF_GX] = m3 * (u[FSA_SF_GX] + sqrt(u[FSA_SF_HXX] * u[FSA_SF_HXX] + u[FSA_SF_HXY] * u[FSA_SF_HXY]) * rho +
                           0.5 * rho * rho);
    out[FSA_SF_GY] = m3 * (u[FSA_SF_GY] + sqrt(u[FSA_SF_HYY] * u[FSA_SF_HYY] + u[FSA_SF_HXY] * u[FSA_SF_HXY]) * rho +
                           0.5 * rho * rho);
    out[FSA_SF_HXX] = m3 * (u[FSA_SF_HXX] + rho);
    out[FSA_SF_HXY] = m3 * (u[FSA_SF_HXY] + rho);
    out[FSA_SF_HYY] = m3 * (u[FSA_SF_HYY] + rho);
}

/* With a declared class the criterion is the curvature box itself, k SE +
 * bias bound (both bounds of the directional curvature's, curvature_crit);
 * without, the curvature SE alone. */
static double select_crit(const fsa_surface_bank *b, const fsa_surface_kernel *k,
                          const double se[FSA_SF_N])
{
    double cb[FSA_SF_N];
    if (!(b->m3 > 0.0)) {
        return curvature_crit(se);
    }
    class_bias(b, k, cb);
    return b->k_conf * curvature_crit(se) + curvature_crit(cb);
}

static double crit_floor(const fsa_surface_bank *b, const fsa_surface_kernel *k, double sd)
{
    double se[FSA_SF_N];
    int p;
    for (p = 0; p < FSA_SF_N; ++p) {
        se[p] = sd * k->se_unit[p];
    }
    return select_crit(b, k, se);
}

/* Whether a kernel from position n of family f on could still be kept:
 * once the node's best criterion is at or below every remaining kernel's
 * floor, the rest of the walk can change nothing (a survivor is kept only
 * with a strictly smaller criterion), so it is skipped. On smooth ground
 * the square family reaches its large windows first and the two long
 * families, whose across-size stays 2 cells, are skipped whole. */
static int family_can_win(const fsa_surface_bank *b, int f, int n, double sd,
                          const fsa_surface_node *best)
{
    if (best->kernel < 0 || !(sd > 0.0)) {
        return 1;
    }
    for (; n < FSA_SURFACE_FAMILY_MAX && b->family[f][n] >= 0; ++n) {
        if (crit_floor(b, &b->k[b->family[f][n]], sd) < (double)best->crit) {
            return 1;
        }
    }
    return 0;
}

/* Parameters whose intervals ICI intersects: height and slopes. Adding the
 * Hessian's was measured worse (fsa-noise-study, hill-crater 0.05 m, 2 cm):
 * twice the comparisons, twice the false stops, and on the bump the
 * curvature intervals of the small windows are so wide that they stop
 * nothing the slopes do not. */
#define ICI_PARAMS 3

/* Every family starts with the square kernels 1 and 2 (bank indices 0 and
 * 1, fsa_surface_bank_init): their fits at a node are made once and shared
 * by the three families' walks (a kernel's fit at a node is the same in
 * whichever family it appears, so this holds for any bank). */
#define SHARED_FITS 2
typedef struct fit_memo {
    double sd_centre;       /* the node's own cell's noise SD, m (a floor of every window's) */
    int state[SHARED_FITS]; /* 0 not yet fitted, 1 fitted, -1 no fit */
    double b[SHARED_FITS][FSA_SF_N], se[SHARED_FITS][FSA_SF_N];
} fit_memo;

static int fit_shared(const block *bk, const fsa_surface_kernel *kern, int k, int32_t i, int32_t j,
                      fit_memo *memo, double beta[FSA_SF_N], double se[FSA_SF_N])
{
    int p;
    if (k < 0 || k >= SHARED_FITS) {
        return fit_at(bk, kern, i, j, beta, se);
    }
    if (memo->state[k] == 0) {
        memo->state[k] = fit_at(bk, kern, i, j, memo->b[k], memo->se[k]) ? 1 : -1;
    }
    for (p = 0; p < FSA_SF_N; ++p) {
        beta[p] = memo->b[k][p];
        se[p] = memo->se[k][p];
    }
    return memo->state[k] > 0;
}

/* ICI along one family at node (i, j): walk the kernels from small to
 * large, intersect the intervals b +- gamma se of height and slopes, and
 * offer every survivor to *best (kept if its criterion is smaller). */
static void family_ici(const block *bk, const fsa_surface_bank *b, int f, int32_t i, int32_t j,
                       fit_memo *memo, fsa_surface_node *best)
{
    double lo[FSA_SF_N], hi[FSA_SF_N];
    double prev_b[FSA_SURFACE_FAMILY_MAX][FSA_SF_N], prev_se[FSA_SURFACE_FAMILY_MAX][FSA_SF_N];
    int n, p, m;
    for (p = 0; p < FSA_SF_N; ++p) {
        lo[p] = -INFINITY;
        hi[p] = INFINITY;
    }
    for (n = 0; n < FSA_SURFACE_FAMILY_MAX && b->family[f][n] >= 0; ++n) {
        int k = b->family[f][n];
        double beta[FSA_SF_N], se[FSA_SF_N], crit;
        int dead = 0;
        if (!family_can_win(b, f, n, memo->sd_centre, best)) {
            return;
        }
        if (!fit_shared(bk, &b->k[k], k, i, j, memo, beta, se)) {
            return; /* larger windows hold the same unknown cell or edge */
        }
        for (p = 0; p < ICI_PARAMS; ++p) {
            double l = beta[p] - b->gamma * se[p], h = beta[p] + b->gamma * se[p];
            lo[p] = l > lo[p] ? l : lo[p];
            hi[p] = h < hi[p] ? h : hi[p];
            dead |= lo[p] > hi[p];
        }
        if (dead && n > 0) {
            return; /* bias shows: the last survivor stands */
        }
        crit = select_crit(b, &b->k[k], se);
        if (best->kernel < 0 || crit < (double)best->crit) {
            double cb[FSA_SF_N] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
            if (b->m3 > 0.0) {
                class_bias(b, &b->k[k], cb);
            }
            for (p = 0; p < FSA_SF_N; ++p) {
                /* Bias allowance (Lepski's comparison of scales): the most
                 * this window's estimate lies outside the gamma SE band of
                 * a smaller survivor's, which is nearly unbiased. Noise
                 * alone leaves a 3 SE band with P about 0.3 % per
                 * comparison, and a node makes about 70 (measured: on
                 * noisy hill-crater this allowance is half the curvature
                 * box, on the noise-free map zero; docs/results.md "Why
                 * smooth ground loses"); a smoothed-away crest does leave
                 * it. */
                double bias = 0.0;
                for (m = 0; m < n; ++m) {
                    double e = fabs(beta[p] - prev_b[m][p]) - b->gamma * prev_se[m][p];
                    bias = e > bias ? e : bias;
                }
                best->p[p] = (float)beta[p];
                best->se[p] = (float)se[p];
                best->bias[p] = (float)(b->m3 > 0.0 ? cb[p] : bias);
            }
            best->rho_hh = (float)b->k[k].rho_hh;
            best->crit = (float)crit;
            best->kernel = (int8_t)k;
            best->reach = (int8_t)((b->k[k].rx < b->k[k].ry ? b->k[k].rx : b->k[k].ry) / 2);
        }
        for (p = 0; p < FSA_SF_N; ++p) {
            prev_b[n][p] = beta[p];
            prev_se[n][p] = se[p];
        }
    }
}

static void node_unknown(fsa_surface_node *nd)
{
    int p;
    for (p = 0; p < FSA_SF_N; ++p) {
        nd->p[p] = nd->se[p] = nd->bias[p] = NAN;
    }
    nd->rho_hh = 0.0f;
    nd->crit = NAN;
    nd->kernel = -1;
    nd->reach = 0;
}

fsa_status fsa_surface_estimate(const fsa_terrain *t, const fsa_surface_bank *b, double sigma_m,
                                int32_t i0, int32_t i1, int32_t j0, int32_t j1,
                                fsa_surface_node *nodes, double *work, size_t work_doubles)
{
    block bk;
    int32_t nb, jb, i, j;
    double quant2 = 0.0;
    int f;
    if (t == NULL || b == NULL || nodes == NULL || work == NULL || !(sigma_m >= 0.0) ||
        !isfinite(sigma_m) || !(fabs(b->cell_m - t->cell_m) <= 1e-9 * t->cell_m) || i0 < 0 ||
        j0 < 0 || i1 >= t->nx || j1 >= t->ny || i0 > i1 || j0 > j1) {
        return FSA_E_ARG;
    }
    if (work_doubles < FSA_SURFACE_WORK_DOUBLES(t->nx, 1)) {
        return FSA_E_CAPACITY;
    }
#ifdef FSA_CELL_INT16
    quant2 = FSA_CELL_QUANTUM_M * FSA_CELL_QUANTUM_M / 12.0; /* rounding to the quantum */
#endif
    /* Rows per block from the workspace: 4 N_RX rows of nx per map row. */
    nb = (int32_t)((work_doubles - (size_t)2 * (size_t)t->nx) / ((size_t)4 * N_RX * (size_t)t->nx)) -
         2 * R_MAX;
    bk.t = t;
    bk.work = work;
    bk.nx = t->nx;
    for (jb = j0; jb <= j1; jb += nb) {
        int32_t je = jb + nb - 1 < j1 ? jb + nb - 1 : j1;
        bk.jb = jb;
        bk.rows = je - jb + 1 + 2 * R_MAX;
        horizontal_pass(&bk, sigma_m * sigma_m, quant2);
        for (j = jb; j <= je; ++j) {
            for (i = i0; i <= i1; ++i) {
                fsa_surface_node *nd = &nodes[fsa_terrain_index(t, i, j)];
                fit_memo memo = {0.0, {0, 0}, {{0.0}}, {{0.0}}};
                memo.sd_centre = sqrt(cell_var(t, i, j, sigma_m * sigma_m, quant2));
                node_unknown(nd);
                for (f = 0; f < FSA_SURFACE_FAMILIES; ++f) {
                    family_ici(&bk, b, f, i, j, &memo, nd);
                }
            }
        }
    }
    return FSA_OK;
}

/* ---- Queries ---------------------------------------------------------- */

void fsa_surface_attach(fsa_terrain *t, const fsa_surface_node *nodes)
{
    if (t != NULL) {
        t->fit = nodes;
    }
}

/* The blend: a Shepard partition of unity over the nodes around the point,
 * node n weighing w = (1 - r^2/rho_n^2)^3 (C2, compact) with its own reach
 * rho_n = half its window's smaller half-size, 1..FSA_SURFACE_BLEND_RADIUS
 * cells. Two nodes whose fits chose different windows disagree by their
 * bias difference d (millimetres at a crater rim); a blend turns d into a
 * curvature of about d / rho^2: with the four nearest nodes (rho = 1 cell
 * = 5 cm) 1 mm is 2.4 1/m, the noise the fits removed brought back
 * (measured on hill-crater at 0.05 m: points within 10 % of the noise-free
 * cap 78 % with the 4-node blend, 99 % with reach up to 8 cells, without
 * the interval box). A node with a small window (a sharp feature) keeps a
 * short reach, so the blend smooths no more than its fit did. */
#define BLEND_R FSA_SURFACE_BLEND_RADIUS

/* One node's weight and its gradient (per cell) at offset (dx, dy) cells;
 * 0 outside the reach. */
static double blend_weight(double dx, double dy, double reach, double *wx, double *wy)
{
    double inv2 = 1.0 / (reach * reach), r2 = (dx * dx + dy * dy) * inv2, u;
    if (!(r2 < 1.0)) {
        *wx = *wy = 0.0;
        return 0.0;
    }
    u = 1.0 - r2;
    /* d/dx (1 - r2)^3 = -3 (1 - r2)^2 2 dx / reach^2 */
    *wx = -6.0 * u * u * dx * inv2;
    *wy = -6.0 * u * u * dy * inv2;
    return u * u * u;
}

/* A node's reach, cells: the blend may not smooth more than the node's own
 * fit did, so a small window (a sharp feature) keeps a short reach. */
static double node_reach(const fsa_surface_node *n)
{
    double r = n->reach > 1 ? (double)n->reach : 1.0;
    return r < (double)BLEND_R ? r : (double)BLEND_R;
}

/* Visit the nodes in reach of (x, y): sums of the blend. With se (dir u),
 * the blended standard errors instead. Returns 0 off the map or when a
 * node in reach has no estimate. */
typedef struct blend_sums {
    double w, wq, wqx, wqy, gw[2];          /* sum w, w Q, w dQ, Q dw, dw */
    double sz, sg, sh;                       /* sum w se */
    double bz, bh;                           /* sum w bias (height, curvature) */
} blend_sums;

/* The exact SE of a node's curvature along unit (ux, uy): the variance of
 * ux^2 hxx + 2 ux uy hxy + uy^2 hyy, hxy uncorrelated with hxx and hyy
 * (the separable kernel is even in x and in y). */
static double curvature_se(const fsa_surface_node *n, double ux, double uy)
{
    double a = ux * ux * n->se[FSA_SF_HXX], b = uy * uy * n->se[FSA_SF_HYY];
    double c = 2.0 * ux * uy * n->se[FSA_SF_HXY];
    double v = a * a + b * b + 2.0 * (double)n->rho_hh * a * b + c * c;
    return sqrt(v > 0.0 ? v : 0.0);
}

static int blend(const fsa_terrain *t, double x, double y, double ux, double uy, blend_sums *bs)
{
    double gx = (x - t->x0_m) * t->inv_cell, gy = (y - t->y0_m) * t->inv_cell;
    int32_t i, j, ilo, ihi, jlo, jhi;
    if (!(gx >= 0.0) || !(gy >= 0.0) || !(gx <= (double)(t->nx - 1)) ||
        !(gy <= (double)(t->ny - 1))) {
        return 0;
    }
    ilo = (int32_t)ceil(gx - BLEND_R);
    ihi = (int32_t)floor(gx + BLEND_R);
    jlo = (int32_t)ceil(gy - BLEND_R);
    jhi = (int32_t)floor(gy + BLEND_R);
    if (ilo < 0 || jlo < 0 || ihi >= t->nx || jhi >= t->ny) {
        return 0;
    }
    bs->w = bs->wq = bs->wqx = bs->wqy = bs->gw[0] = bs->gw[1] = 0.0;
    bs->sz = bs->sg = bs->sh = bs->bz = bs->bh = 0.0;
    for (j = jlo; j <= jhi; ++j) {
        for (i = ilo; i <= ihi; ++i) {
            double ddx = gx - (double)i, ddy = gy - (double)j, dwx, dwy, w;
            const fsa_surface_node *n = &t->fit[fsa_terrain_index(t, i, j)];
            const float *p, *s;
            double dx, dy, q;
            if (n->kernel < 0) {
                if (ddx * ddx + ddy * ddy < 1.0) {
                    return 0; /* a neighbour of the point is unknown */
                }
                continue;
            }
            w = blend_weight(ddx, ddy, node_reach(n), &dwx, &dwy);
            if (w <= 0.0) {
                continue;
            }
            p = n->p;
            s = n->se;
            dx = ddx * t->cell_m;
            dy = ddy * t->cell_m;
            q = p[FSA_SF_Z] + p[FSA_SF_GX] * dx + p[FSA_SF_GY] * dy + 0.5 * p[FSA_SF_HXX] * dx * dx +
                p[FSA_SF_HXY] * dx * dy + 0.5 * p[FSA_SF_HYY] * dy * dy;
            bs->w += w;
            bs->wq += w * q;
            bs->wqx += w * (p[FSA_SF_GX] + p[FSA_SF_HXX] * dx + p[FSA_SF_HXY] * dy) + dwx * t->inv_cell * q;
            bs->wqy += w * (p[FSA_SF_GY] + p[FSA_SF_HXY] * dx + p[FSA_SF_HYY] * dy) + dwy * t->inv_cell * q;
            bs->gw[0] += dwx * t->inv_cell;
            bs->gw[1] += dwy * t->inv_cell;
            bs->sz += w * s[FSA_SF_Z];
            bs->sg += w * (fabs(ux) * s[FSA_SF_GX] + fabs(uy) * s[FSA_SF_GY]);
            bs->sh += w * curvature_se(n, ux, uy);
            bs->bz += w * n->bias[FSA_SF_Z];
            bs->bh += w * (ux * ux * n->bias[FSA_SF_HXX] + 2.0 * fabs(ux * uy) * n->bias[FSA_SF_HXY] +
                           uy * uy * n->bias[FSA_SF_HYY]);
        }
    }
    return bs->w > 0.0;
}

fsa_status fsa_surface_height(const fsa_terrain *t, double x, double y, double *z, double *dzdx,
                              double *dzdy)
{
    blend_sums bs;
    double inv, zz;
    if (t == NULL || t->fit == NULL || !isfinite(x) || !isfinite(y)) {
        return FSA_E_ARG;
    }
    if (!blend(t, x, y, 0.0, 0.0, &bs)) {
        return FSA_E_UNKNOWN_TERRAIN;
    }
    /* z = sum w Q / sum w; grad z = (sum (w dQ + Q dw) - z sum dw) / sum w. */
    inv = 1.0 / bs.w;
    zz = bs.wq * inv;
    if (z != NULL) {
        *z = t->z_ref_m + zz;
    }
    if (dzdx != NULL) {
        *dzdx = (bs.wqx - zz * bs.gw[0]) * inv;
    }
    if (dzdy != NULL) {
        *dzdy = (bs.wqy - zz * bs.gw[1]) * inv;
    }
    return FSA_OK;
}

fsa_status fsa_surface_se(const fsa_terrain *t, double x, double y, double ux, double uy,
                          double *se_z_m, double *se_slope, double *se_curv_m1, double *bias_z_m,
                          double *bias_curv_m1)
{
    blend_sums bs;
    double inv;
    if (t == NULL || t->fit == NULL || !isfinite(x) || !isfinite(y) || !isfinite(ux) ||
        !isfinite(uy)) {
        return FSA_E_ARG;
    }
    /* The blend is sum w_n Q_n / sum w: its error the same average of the
     * fits' errors, whose SE is at most the average of their SEs whatever
     * the correlations (the terms of the weights' derivatives are left
     * out: they carry the fits' disagreement, kept small by the reach). */
    if (!blend(t, x, y, ux, uy, &bs)) {
        return FSA_E_UNKNOWN_TERRAIN;
    }
    inv = 1.0 / bs.w;
    if (se_z_m != NULL) {
        *se_z_m = bs.sz * inv;
    }
    if (se_slope != NULL) {
        *se_slope = bs.sg * inv;
    }
    if (se_curv_m1 != NULL) {
        *se_curv_m1 = bs.sh * inv;
    }
    if (bias_z_m != NULL) {
        *bias_z_m = bs.bz * inv;
    }
    if (bias_curv_m1 != NULL) {
        *bias_curv_m1 = bs.bh * inv;
    }
    return FSA_OK;
}

fsa_status fsa_surface_bounds(const fsa_terrain *t, const fsa_vehicle *v, const fsa_path_point *pt,
                              double k_conf, fsa_geom_bounds *out)
{
    double ux, uy, sz[FSA_WHEELS], sc[FSA_WHEELS], bz, bc;
    int w;
    if (t == NULL || t->fit == NULL || v == NULL || pt == NULL || out == NULL ||
        !(k_conf >= 0.0) || !isfinite(k_conf) || !isfinite(pt->psi_rad)) {
        return FSA_E_ARG;
    }
    ux = cos(pt->psi_rad);
    uy = sin(pt->psi_rad);
    for (w = 0; w < FSA_WHEELS; ++w) {
        fsa_status st = fsa_surface_se(t, pt->pose.contact[w].x, pt->pose.contact[w].y, ux, uy,
                                       &sz[w], NULL, &sc[w], &bz, &bc);
        if (st != FSA_OK) {
            return st;
        }
        /* half-widths: k standard errors plus the bias allowance */
        sz[w] = k_conf * sz[w] + bz;
        sc[w] = k_conf * sc[w] + bc;
    }
    fsa_surface_box(v, sz, sc, out);
    return FSA_OK;
}

void fsa_surface_box(const fsa_vehicle *v, const double dz_m[FSA_WHEELS],
                     const double dc_m1[FSA_WHEELS], fsa_geom_bounds *out)
{
    double a_l = v->cg_behind_front_m / v->wheelbase_m;
    double rear_z = dz_m[FSA_WHEEL_RL] + dz_m[FSA_WHEEL_RR];
    double rear_c = dc_m1[FSA_WHEEL_RL] + dc_m1[FSA_WHEEL_RR];
    out->w_ss[0] = rear_c / v->track_m;
    out->w_ss[1] = (dc_m1[FSA_WHEEL_F] + 0.5 * rear_c) / v->wheelbase_m;
    out->w_ss[2] = 0.0;
    out->k_m1 = ((1.0 - a_l) * dc_m1[FSA_WHEEL_F] + 0.5 * a_l * rear_c) +
                v->cg_height_m * (out->w_ss[0] > out->w_ss[1] ? out->w_ss[0] : out->w_ss[1]);
    out->tilt_rad = (dz_m[FSA_WHEEL_F] + 0.5 * rear_z) / v->wheelbase_m + rear_z / v->track_m;
    out->k_course_m1 = 0.0; /* the map's box: no tracking tolerance (the governor adds it) */
}
