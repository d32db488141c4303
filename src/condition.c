/* The governor's map conditioned when a tile arrives (see fsa/condition.h;
 * docs/results.md §8.1). */
#include "fsa/condition.h"
#include "fsa/surface.h"
#include "fsa/internal/terrain_cell.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define R FSA_GOV_COND_RADIUS
#define W (2 * R + 1)
#define SIGMA_BITS 0x3Fu
/* The bias test's small window (half-size, cells) and threshold: a node
 * whose two fits part by more than BIAS_GAMMA SE of their difference (at
 * 5, a false alarm on pure noise has P < 6e-7 a node) */
#define BIAS_R 2
#define BIAS_GAMMA 5.0
/* The same comparison over a whole block: the sum T of the n squared
 * standardised differences t = (z_R - z_2) / SE of its fitted nodes. On a
 * quadratic under white noise E T = n and Var T = 2 sum_{n,m} rho_nm^2 <=
 * 2 n RHO2[R] (rho the correlation of two nodes' differences, which share
 * cells; RHO2 = sum over all offsets of rho^2, from the difference kernel's
 * autocorrelation, recomputed by test_block_constants), so T is taken as a scaled
 * chi-square g chi2_h, g = RHO2, h = n / RHO2 (Satterthwaite), and its
 * normal score by Wilson-Hilferty's cube root; above BLOCK_Z the block
 * takes the small fit (nominal false alarm 3e-7 a block; at 4, the per-node
 * test's 64 x 6e-7, a closed-loop scene got worse: docs/results.md §9.2).
 * A feature whose difference stays
 * under 5 SE at every node but spans many (the 10 cm x 1.5 m bump across
 * the path: 2.2 cm at its crest against the nodes' 3.0 cm at sigma 2 cm)
 * is caught this way (test_block_bias_test; docs/results.md §8.1). */
#define BLOCK_Z 5.0
static const double RHO2[17] = {0.0,     0.0,     0.0,     3.07543, 4.12840, 4.42388,
                                4.41214, 4.36205, 4.31449, 4.27554, 4.24464, 4.22016,
                                4.20062, 4.18485, 4.17199, 4.16137, 4.15252};
#define FSA_COND_DROP 7 /* a cell too noisy to keep (internal) */
#define STATE_SHIFT 6

/* Largest 2-norm, over the query's place in its cell (a 65 x 65 grid of
 * fractions), of the Catmull-Rom weights of the height, of d2/dx2 and of
 * d2/dxdy (per cell^2) composed with the fit's height kernel f of half-size
 * R (index R; 0: no fit), for unit noise: the standard errors of a bicubic
 * query of the fitted map. SE_MARGIN covers the grid's step.
 * test_condition recomputes the entries fsa_cond_se reads (R =
 * FSA_GOV_COND_RADIUS and the small fit's 2, with SE_FD) on finer grids
 * from brute-force kernels and checks margin x table covers each maximum
 * by at most 3 % (test_se_table), and checks the height's and the one-cell
 * second difference's tabulated SE against a Monte Carlo of the fitted
 * map itself (test_se_monte_carlo). */
static const double SE_Z[17] = {1.0, 0.75604, 0.40750, 0.28946, 0.22627, 0.18629, 0.15854,
                                0.13809, 0.12236, 0.10988, 0.09973, 0.09130, 0.08420, 0.07813,
                                0.07287, 0.06828, 0.06424};
static const double SE_XX[17] = {6.78233, 4.03688, 0.91743, 0.37446, 0.19539, 0.11718,
                                 0.07687, 0.05369, 0.03928, 0.02977, 0.02321, 0.01852,
                                 0.01506, 0.01244, 0.01042, 0.00884, 0.00757};
static const double SE_XY[17] = {3.81250, 1.45493, 0.29393, 0.10804, 0.05139, 0.02841,
                                 0.01734, 0.01136, 0.00784, 0.00564, 0.00419, 0.00320,
                                 0.00250, 0.00199, 0.00161, 0.00132, 0.00110};
/* The largest 2-norm, over the direction of the line and the place of the
 * middle point in its cell (9 directions x 8 x 8 places), of the central
 * second difference (z(p + D u) - 2 z(p) + z(p - D u)) / D^2 of the fitted
 * map's bicubic, for D = 0.5, 1 and 2 cells (index R - 1): the standard
 * error of the curvature the governor differentiates from three poses D
 * apart (fsa_path_differentiate_at). A second difference is the second
 * derivative averaged over a triangle of half-width D, so it is far
 * smoother than the bicubic's pointwise second derivative (SE_XX); with
 * unequal spacings D1, D2 >= D it is smaller still (the Lagrange second
 * difference's norm: test_condition's test_se_unequal_spacing). */
static const double FD_STEP[3] = {0.5, 1.0, 2.0};
static const double SE_FD[3][16] = {
    {2.69021, 0.62087, 0.25804, 0.13607, 0.08207, 0.05400, 0.03777, 0.02765, 0.02096, 0.01634,
     0.01303, 0.01059, 0.00874, 0.00732, 0.00620, 0.00531},
    {1.53219, 0.41296, 0.17768, 0.09430, 0.05672, 0.03734, 0.02612, 0.01910, 0.01445, 0.01124,
     0.00894, 0.00725, 0.00598, 0.00499, 0.00422, 0.00361},
    {0.47434, 0.21418, 0.10902, 0.06209, 0.03867, 0.02576, 0.01807, 0.01324, 0.01002, 0.00778,
     0.00618, 0.00500, 0.00411, 0.00342, 0.00289, 0.00246}};
#define SE_MARGIN 1.02
/* Any mix of fitted and raw cells of SE <= sigma (||f|| <= 1): the triangle
 * bound sum_c |w_c| sigma. Catmull-Rom: sum |w| <= 1.25, sum |w'| <= 3.0,
 * sum |w''| <= 12 (per cell, at f = 0 or 1). */
#define TRI_Z (1.25 * 1.25)
#define TRI_XX (12.0 * 1.25)
#define TRI_XY (3.0 * 3.0 * 1.01)

double fsa_cond_sigma(fsa_cond_code c)
{
    unsigned q = (unsigned)c & SIGMA_BITS;
    return q == 0u ? 0.0 : 0.02 * pow(2.0, ((double)q - 40.0) / 4.0);
}

fsa_cond_code fsa_cond_encode(double sigma_m, int st)
{
    unsigned q = 0u;
    if (sigma_m > 0.0) {
        double x = 40.0 + 4.0 * log2(sigma_m / 0.02);
        q = x <= 1.0 ? 1u : (unsigned)ceil(x - 1e-9);
        q = q > 63u ? 63u : q;
        while (q < 63u && fsa_cond_sigma((fsa_cond_code)q) < sigma_m) {
            ++q; /* round up, whatever log2's last bit */
        }
    }
    return (fsa_cond_code)(q | ((unsigned)st << STATE_SHIFT));
}

static int code_state(fsa_cond_code c) { return (int)((unsigned)c >> STATE_SHIFT); }

/* The worse of two codes: larger sigma, worse state. */
static fsa_cond_code code_max(fsa_cond_code a, fsa_cond_code b)
{
    unsigned qa = (unsigned)a & SIGMA_BITS, qb = (unsigned)b & SIGMA_BITS;
    int sa = code_state(a), sb = code_state(b), s = sa > sb ? sa : sb;
    if ((sa == FSA_COND_FIT && sb == FSA_COND_SMALL) || (sa == FSA_COND_SMALL && sb == FSA_COND_FIT)) {
        s = FSA_COND_RAW; /* two fits side by side: no table for the mix */
    }
    return (fsa_cond_code)((qa > qb ? qa : qb) | ((unsigned)s << STATE_SHIFT));
}

static int32_t block_index(const fsa_terrain *t, int32_t bx, int32_t by)
{
    return pos_mod(bx, t->nbx) + t->nbx * pos_mod(by, t->nby);
}

/* Note that block (bx, by)'s noise changed in the call numbered t->seq
 * (what a cache of results derived from it checks). */
static void block_changed(fsa_terrain *t, int32_t bx, int32_t by)
{
#if FSA_TERRAIN_CHANGES
    t->blocks[block_index(t, bx, by)].changed = t->seq;
#else
    (void)t;
    (void)bx;
    (void)by;
#endif
}

/* Code of the block holding logical cell (i, j). */
static fsa_cond_code cell_code(const fsa_terrain *t, const fsa_cond_code *codes, int32_t i, int32_t j)
{
    return codes[block_index(t, floor_div(t->gx0 + i, FSA_STAMP_BLOCK),
                             floor_div(t->gy0 + j, FSA_STAMP_BLOCK))];
}

/* The fit's height kernel f(a, b) = r0 p_a p_b + r1 (q_a p_b + p_a q_b),
 * p = Epanechnikov weights 1 - (d / (R + 1))^2, q = p d^2 / 2: the height
 * row of the inverse moment matrix of the basis (1, x, y, x^2/2, xy, y^2/2)
 * under product weights, where the odd moments vanish and only (1, x^2/2,
 * y^2/2) couple with the height (Fan & Gijbels 1996, §3.2.2). */
typedef struct kernel {
    int r;                  /* half-size, cells */
    double p[W], q[W], r0, r1;
} kernel;

static void kernel_init(kernel *k, int r)
{
    double s0 = 0.0, s2 = 0.0, s4 = 0.0, a, b, c, det;
    int d;
    k->r = r;
    for (d = -r; d <= r; ++d) {
        double u = (double)d / (r + 1.0), w = 1.0 - u * u;
        k->p[d + r] = w;
        k->q[d + r] = 0.5 * w * d * d;
        s0 += w;
        s2 += w * d * d;
        s4 += w * d * d * d * d;
    }
    /* M = [[s0^2, s0 s2/2, s0 s2/2], [., s0 s4/4, s2^2/4], [., ., s0 s4/4]];
     * by symmetry r = (r0, r1, r1): M00 r0 + 2 M01 r1 = 1, M01 r0 + (M11 + M12) r1 = 0. */
    a = s0 * s0;
    b = 0.5 * s0 * s2;
    c = 0.25 * s0 * s4 + 0.25 * s2 * s2;
    det = a * c - 2.0 * b * b;
    k->r0 = c / det;
    k->r1 = -b / det;
}

/* Weight of cell (a, b) in kernel k's height, |a|, |b| <= k->r. */
static double kernel_weight(const kernel *k, int a, int b)
{
    int ia = a + k->r, ib = b + k->r;
    return k->r0 * k->p[ia] * k->p[ib] + k->r1 * (k->q[ia] * k->p[ib] + k->p[ia] * k->q[ib]);
}

/* The two fits of a tile: the window of half-size R and the small one of
 * BIAS_R, whose difference tests the large fit's bias (below). */
typedef struct kernels {
    kernel big, small;
    double diff_norm;       /* || f_big - f_small ||: the difference's SE for unit noise */
} kernels;

static void kernels_init(kernels *k)
{
    double ss = 0.0;
    int a, b;
    kernel_init(&k->big, R);
    kernel_init(&k->small, BIAS_R);
    for (b = -R; b <= R; ++b) {
        for (a = -R; a <= R; ++a) {
            double d = kernel_weight(&k->big, a, b);
            if (a >= -BIAS_R && a <= BIAS_R && b >= -BIAS_R && b <= BIAS_R) {
                d -= kernel_weight(&k->small, a, b);
            }
            ss += d * d;
        }
    }
    k->diff_norm = sqrt(ss);
}

/* One tap: the tile's raw cell where it has one, else the map's (fitted or
 * raw from earlier tiles, its block's sigma). 0 if unknown. */
typedef struct ctx {
    fsa_terrain *t;
    const fsa_cond_code *codes;
    const fsa_tile *tile;
    int32_t di, dj;
    double sigma2;
} ctx;

static double tile_var(const ctx *c, int32_t k)
{
    double v = c->tile->var != NULL ? (double)c->tile->var[k] : NAN;
    return isnan(v) ? c->sigma2 : v;
}

static int tap(const ctx *c, int32_t i, int32_t j, double *z, double *var)
{
    int32_t ti = i - c->di, tj = j - c->dj;
    if (ti >= 0 && tj >= 0 && ti < c->tile->nx && tj < c->tile->ny &&
        isfinite(c->tile->h[ti + c->tile->nx * tj])) {
        int32_t k = ti + c->tile->nx * tj;
        *z = (double)c->tile->h[k];
        *var = tile_var(c, k);
        return 1;
    }
    if (i < 0 || j < 0 || i >= c->t->nx || j >= c->t->ny) {
        return 0;
    }
    *z = decode(c->t, c->t->cells[storage_index(c->t, i, j)]);
    if (isnan(*z)) {
        return 0;
    }
    *var = fsa_cond_sigma(cell_code(c->t, c->codes, i, j));
    *var *= *var;
    return 1;
}

/* Fit logical cell (i, j) (written by the tile) with both windows: *zb,
 * *zs the large and small fits' heights, *var the largest tap variance;
 * returns EXACT (no noise in the window), RAW (a tap unknown: no fit) or
 * FIT. */
static int fit_node(const ctx *c, const kernels *k, int32_t i, int32_t j, double *zb, double *zs,
                    double *var)
{
    const kernel *g = &k->big, *h = &k->small;
    double big = 0.0, sml = 0.0, vmax = 0.0;
    int a, b, ok = 1, ok_small = 1;
    for (b = -R; b <= R; ++b) {
        double sp = 0.0, sq = 0.0, tp = 0.0, tq = 0.0;
        for (a = -R; a <= R; ++a) {
            double z, v;
            if (!tap(c, i + a, j + b, &z, &v)) {
                ok = 0;
                ok_small &= !(a >= -BIAS_R && a <= BIAS_R && b >= -BIAS_R && b <= BIAS_R);
                continue;
            }
            vmax = v > vmax ? v : vmax;
            sp += g->p[a + R] * z;
            sq += g->q[a + R] * z;
            if (a >= -BIAS_R && a <= BIAS_R) {
                tp += h->p[a + BIAS_R] * z;
                tq += h->q[a + BIAS_R] * z;
            }
        }
        big += g->r0 * g->p[b + R] * sp + g->r1 * (g->q[b + R] * sp + g->p[b + R] * sq);
        if (b >= -BIAS_R && b <= BIAS_R) {
            sml += h->r0 * h->p[b + BIAS_R] * tp +
                   h->r1 * (h->q[b + BIAS_R] * tp + h->p[b + BIAS_R] * tq);
        }
    }
    *var = vmax;
    if (!(vmax > 0.0)) {
        return FSA_COND_EXACT;
    }
    *zs = sml;
    if (!ok) {
        return ok_small ? FSA_COND_SMALL : FSA_COND_RAW;
    }
    *zb = big;
    return FSA_COND_FIT;
}

/* Whether the tile declares any noise (a finite positive variance, or NaN
 * / absent ones with sigma > 0). */
static int tile_noisy(const fsa_tile *tile, double sigma2)
{
    int32_t k;
    for (k = 0; k < tile->nx * tile->ny; ++k) {
        double v = tile->var != NULL ? (double)tile->var[k] : NAN;
        if (isfinite(tile->h[k]) && (isnan(v) ? sigma2 > 0.0 : v > 0.0)) {
            return 1;
        }
    }
    return 0;
}

static int32_t imax(int32_t a, int32_t b) { return a > b ? a : b; }
static int32_t imin(int32_t a, int32_t b) { return a < b ? a : b; }

static void put(fsa_terrain *t, int32_t i, int32_t j, double z)
{
    fsa_cell *cell = &t->cells[storage_index(t, i, j)], e = encode(t, z);
    if (!(*cell == e)) {
        *cell = e;
        mark_cell(t, i, j);
    }
}

/* Whether a block's n fitted nodes, whose squared standardised differences
 * sum to tsum, show a feature (BLOCK_Z above). */
static int block_biased(double tsum, int n)
{
    double q, z;
    if (n <= 0 || !(RHO2[R] > 0.0)) { /* R <= BIAS_R: no smaller fit to compare */
        return 0;
    }
    q = 2.0 * RHO2[R] / (9.0 * (double)n); /* 2 / (9 h) */
    z = (cbrt(tsum / (double)n) - (1.0 - q)) / sqrt(q);
    return z > BLOCK_Z;
}

/* Condition the cells of block (bx, by) the tile wrote; returns the
 * block's new code. Bias (Lepski's comparison of scales; Lepski, Mammen &
 * Spokoiny 1997): where at one node of the block the large fit parts from
 * the small one by more than BIAS_GAMMA standard errors of their
 * difference, a feature narrower than the large window is there, and the
 * whole block takes the small fit (state SMALL: its own, larger, standard
 * errors) so that the feature is not flattened. k NULL: exact data. */
static fsa_cond_code condition_block(const ctx *c, const kernels *k, int32_t bx, int32_t by)
{
    fsa_terrain *t = c->t;
    int32_t B = FSA_STAMP_BLOCK, bi0 = bx * B - t->gx0, bj0 = by * B - t->gy0, i, j;
    int32_t i0 = imax(imax(bi0, 0), c->di), i1 = imin(imin(bi0 + B - 1, t->nx - 1), c->di + c->tile->nx - 1);
    int32_t j0 = imax(imax(bj0, 0), c->dj), j1 = imin(imin(bj0 + B - 1, t->ny - 1), c->dj + c->tile->ny - 1);
    int32_t in_map = (imin(bi0 + B - 1, t->nx - 1) - imax(bi0, 0) + 1) *
                     (imin(bj0 + B - 1, t->ny - 1) - imax(bj0, 0) + 1);
    int32_t n = 0, slot = block_index(t, bx, by);
    double vmax = 0.0, zb[FSA_STAMP_BLOCK * FSA_STAMP_BLOCK], zs[FSA_STAMP_BLOCK * FSA_STAMP_BLOCK];
    int8_t sn[FSA_STAMP_BLOCK * FSA_STAMP_BLOCK];
    int st = FSA_COND_EXACT, biased = 0, small = 0, tn = 0;
    double tsum = 0.0;
    fsa_cond_code now;
    memset(sn, -1, sizeof sn);
    for (j = j0; j <= j1; ++j) {
        for (i = i0; i <= i1; ++i) {
            int32_t kt = (i - c->di) + c->tile->nx * (j - c->dj), m = (i - i0) + B * (j - j0);
            double v = 0.0;
            int s = FSA_COND_EXACT;
            sn[m] = -1;
            zb[m] = zs[m] = 0.0; /* what gcc cannot prove unread */
            if (!isfinite(c->tile->h[kt])) {
                continue;
            }
            n++;
            if (k == NULL) {
                /* exact data: nothing to fit */
            } else if (tile_var(c, kt) > FSA_COND_SIGMA_MAX_M * FSA_COND_SIGMA_MAX_M) {
                s = FSA_COND_DROP; /* not terrain to vouch for: unknown */
            } else {
                s = fit_node(c, k, i, j, &zb[m], &zs[m], &v);
                if (s == FSA_COND_FIT) {
                    double tz = (zb[m] - zs[m]) / (sqrt(v) * k->diff_norm);
                    biased |= fabs(tz) > BIAS_GAMMA;
                    tsum += tz * tz;
                    tn++;
                }
                /* a window cut by unknown cells (the sensor's frontier) that
                 * the small one is not: the block takes the small fit */
                small |= s == FSA_COND_SMALL;
            }
            sn[m] = (int8_t)s;
            vmax = v > vmax ? v : vmax;
            st = s > st && s != FSA_COND_DROP ? s : st;
        }
    }
    biased |= block_biased(tsum, tn);
    /* a tile that rewrites part of a SMALL block: its nodes take the small
     * fit too, so that the block stays one fit (SMALL and its table) and
     * not a mix of both within it, which only the triangle bound covers
     * (code_max: RAW, 15x SMALL's curvature SE; docs/results.md §8.2) */
    if (n < in_map && code_state(c->codes[slot]) == FSA_COND_SMALL) {
        small = 1;
    }
    for (j = j0; j <= j1; ++j) {
        for (i = i0; i <= i1; ++i) {
            int32_t m = (i - i0) + B * (j - j0);
            if (sn[m] == FSA_COND_FIT || sn[m] == FSA_COND_SMALL) {
                put(t, i, j, biased || small ? zs[m] : zb[m]);
            } else if (sn[m] == FSA_COND_DROP) {
                put(t, i, j, NAN);
            }
        }
    }
    if ((biased || small) && st == FSA_COND_FIT) {
        st = FSA_COND_SMALL;
    }
    now = fsa_cond_encode(sqrt(vmax), st);
    return n >= in_map ? now : code_max(now, c->codes[slot]);
}

/* The code of every block a tile's map cells i0..i1 x j0..j1 touch, from
 * c with kernels k (NULL: exact data), into codes; a block whose code
 * changes is marked changed. */
static void code_blocks(const ctx *c, const kernels *k, fsa_cond_code *codes, int32_t i0,
                        int32_t i1, int32_t j0, int32_t j1)
{
    fsa_terrain *t = c->t;
    int32_t bx, by, B = FSA_STAMP_BLOCK;
    for (by = floor_div(t->gy0 + j0, B); by <= floor_div(t->gy0 + j1, B); ++by) {
        for (bx = floor_div(t->gx0 + i0, B); bx <= floor_div(t->gx0 + i1, B); ++bx) {
            int32_t slot = block_index(t, bx, by);
            fsa_cond_code now = condition_block(c, k, bx, by);
            if (now != codes[slot]) {
                codes[slot] = now;
                block_changed(t, bx, by);
            }
        }
    }
}

fsa_status fsa_cond_ingest(fsa_terrain *t, fsa_cond_code *codes, const fsa_tile *tile,
                           double sigma_m, int32_t *written)
{
    fsa_status st;
    ctx c;
    kernels k;
    int32_t i0, i1, j0, j1;
    if (t == NULL || codes == NULL || t->blocks == NULL || !(sigma_m >= 0.0) ||
        !(sigma_m <= FSA_COND_SIGMA_MAX_M)) {
        if (written != NULL) {
            *written = 0;
        }
        return FSA_E_ARG;
    }
    st = fsa_terrain_ingest(t, tile, written);
    if (st != FSA_OK) {
        return st;
    }
    c.t = t;
    c.codes = codes;
    c.tile = tile;
    c.sigma2 = sigma_m * sigma_m;
    /* the tile's offset on the map (fsa_terrain_ingest checked the lattice) */
    c.di = (int32_t)lround((tile->x0_m - t->x0_m) * t->inv_cell);
    c.dj = (int32_t)lround((tile->y0_m - t->y0_m) * t->inv_cell);
    i0 = imax(c.di, 0);
    j0 = imax(c.dj, 0);
    i1 = imin(c.di + tile->nx - 1, t->nx - 1);
    j1 = imin(c.dj + tile->ny - 1, t->ny - 1);
    if (i0 > i1 || j0 > j1) {
        return FSA_OK;
    }
    if (!tile_noisy(tile, c.sigma2)) {
        /* exact data: the heights as written; the blocks it fills become exact */
        code_blocks(&c, NULL, codes, i0, i1, j0, j1);
        return FSA_OK;
    }
    kernels_init(&k);
    code_blocks(&c, &k, codes, i0, i1, j0, j1);
    return FSA_OK;
}

/* Exact standard errors where the stencil's blocks mix the two fits (FIT
 * and SMALL, nothing RAW): the query's weights on the raw cells, composed
 * of the Catmull-Rom weights and each node's own kernel, summed on a grid
 * around the point, and their 2-norm (the largest sigma of the blocks
 * bounds every cell's: Var = sum sigma_n^2 K_n^2). For the second
 * difference the three points x - D u, x, x + D u with D = min(step, 1
 * cell) (the SE falls with the spacing: the tables above). Only for R <=
 * MIX_R_MAX (the grid is on the stack: 1.3 KiB); returns 0 (use the
 * triangle bound) otherwise or where a node's block is neither fit. */
#define MIX_R_MAX 5
#define MIX_G (2 * (1 + 2 + MIX_R_MAX) + 2)

static void catmull_rom_w(double f, double w[4])
{
    double f2 = f * f, f3 = f2 * f;
    w[0] = 0.5 * (-f3 + 2.0 * f2 - f);
    w[1] = 0.5 * (3.0 * f3 - 5.0 * f2 + 2.0);
    w[2] = 0.5 * (-3.0 * f3 + 4.0 * f2 + f);
    w[3] = 0.5 * (f3 - f2);
}

/* Add c times the fitted map's height query at logical (gx, gy) to grid K
 * (origin logical (oi, oj)). 0 if a node's block is not FIT or SMALL or a
 * tap falls off the grid. */
static int add_query(const fsa_terrain *t, const fsa_cond_code *codes, const kernels *k,
                     double gx, double gy, double c, int32_t oi, int32_t oj, float *K)
{
    int32_t i0 = (int32_t)floor(gx), j0 = (int32_t)floor(gy);
    double wx[4], wy[4];
    int a, b, u, v;
    catmull_rom_w(gx - i0, wx);
    catmull_rom_w(gy - j0, wy);
    for (b = 0; b < 4; ++b) {
        for (a = 0; a < 4; ++a) {
            int32_t ni = i0 - 1 + a, nj = j0 - 1 + b;
            int st = code_state(cell_code(t, codes, ni, nj));
            const kernel *kn = st == FSA_COND_FIT ? &k->big : (st == FSA_COND_SMALL ? &k->small : NULL);
            double w = c * wx[a] * wy[b];
            if (kn == NULL) {
                return 0;
            }
            if (ni - kn->r - oi < 0 || nj - kn->r - oj < 0 || ni + kn->r - oi >= MIX_G ||
                nj + kn->r - oj >= MIX_G) {
                return 0;
            }
            for (v = -kn->r; v <= kn->r; ++v) {
                for (u = -kn->r; u <= kn->r; ++u) {
                    K[(ni + u - oi) + MIX_G * (nj + v - oj)] += (float)(w * kernel_weight(kn, u, v));
                }
            }
        }
    }
    return 1;
}

static double grid_norm(const float *K)
{
    double ss = 0.0;
    int n;
    for (n = 0; n < MIX_G * MIX_G; ++n) {
        ss += (double)K[n] * (double)K[n];
    }
    return sqrt(ss);
}

static int mixed_se(const fsa_terrain *t, const fsa_cond_code *codes, double gx, double gy,
                    double ux, double uy, double d, double sig, double *se_z, double *se_c)
{
    float K[MIX_G * MIX_G];
    kernels k;
    int32_t oi = (int32_t)floor(gx) - MIX_G / 2, oj = (int32_t)floor(gy) - MIX_G / 2;
    if (R > MIX_R_MAX) {
        return 0;
    }
    kernel_init(&k.big, R);
    kernel_init(&k.small, BIAS_R);
    memset(K, 0, sizeof K);
    if (!add_query(t, codes, &k, gx, gy, 1.0, oi, oj, K)) {
        return 0;
    }
    *se_z = SE_MARGIN * sig * grid_norm(K);
    if (!(d >= 0.5)) {
        return 0; /* pointwise: no tabulated mix; the triangle bound */
    }
    d = d > 1.0 ? 1.0 : d;
    memset(K, 0, sizeof K);
    if (!add_query(t, codes, &k, gx - d * ux, gy - d * uy, 1.0, oi, oj, K) ||
        !add_query(t, codes, &k, gx, gy, -2.0, oi, oj, K) ||
        !add_query(t, codes, &k, gx + d * ux, gy + d * uy, 1.0, oi, oj, K)) {
        return 0;
    }
    *se_c = SE_MARGIN * sig * grid_norm(K) / (d * d) * (t->inv_cell * t->inv_cell);
    return 1;
}

fsa_status fsa_cond_se(const fsa_terrain *t, const fsa_cond_code *codes, double x, double y,
                       double ux, double uy, double step_m, double *se_z_m, double *se_curv_m1)
{
    int32_t B = FSA_STAMP_BLOCK, i, j, bx, by;
    double gx, gy, sig, cz, cxx, cxy, h2;
    int r = 0, raw = 0; /* r: the fit's half-size where all the stencil's blocks share one */
    fsa_cond_code worst = 0;
    if (t == NULL || codes == NULL || se_z_m == NULL || se_curv_m1 == NULL || !isfinite(x) ||
        !isfinite(y) || !isfinite(ux) || !isfinite(uy)) {
        return FSA_E_ARG;
    }
    gx = (x - t->x0_m) * t->inv_cell;
    gy = (y - t->y0_m) * t->inv_cell;
    if (!(fabs(gx) < 1e9 && fabs(gy) < 1e9)) {
        return FSA_E_ARG;
    }
    i = (int32_t)floor(gx);
    j = (int32_t)floor(gy);
    /* the stencil i-1 .. i+2, one cell wider for the rounding of gx */
    for (by = floor_div(t->gy0 + j - 2, B); by <= floor_div(t->gy0 + j + 3, B); ++by) {
        for (bx = floor_div(t->gx0 + i - 2, B); bx <= floor_div(t->gx0 + i + 3, B); ++bx) {
            fsa_cond_code cb = codes[block_index(t, bx, by)];
            worst = code_max(worst, cb);
            raw |= code_state(cb) == FSA_COND_RAW;
        }
    }
    sig = fsa_cond_sigma(worst);
    if (code_state(worst) == FSA_COND_EXACT || sig == 0.0) {
        *se_z_m = 0.0;
        *se_curv_m1 = 0.0;
        return FSA_OK;
    }
    if (code_state(worst) == FSA_COND_FIT || code_state(worst) == FSA_COND_SMALL) {
        r = code_state(worst) == FSA_COND_FIT ? R : BIAS_R;
        cz = SE_MARGIN * SE_Z[r];
        cxx = SE_MARGIN * SE_XX[r];
        cxy = SE_MARGIN * SE_XY[r];
    } else {
        cz = TRI_Z;
        cxx = TRI_XX;
        cxy = TRI_XY;
    }
    h2 = t->inv_cell * t->inv_cell;
    if (code_state(worst) == FSA_COND_RAW && !raw &&
        mixed_se(t, codes, gx, gy, ux, uy, step_m * t->inv_cell, sig, se_z_m, se_curv_m1)) {
        return FSA_OK; /* FIT beside SMALL: the exact SE of the mix */
    }
    *se_z_m = sig * cz;
    /* the directional second derivative ux^2 zxx + 2 ux uy zxy + uy^2 zyy:
     * its SE at most the sum of the parts' (zyy's table is zxx's: f is
     * symmetric in x and y) */
    *se_curv_m1 = sig * h2 * ((ux * ux + uy * uy) * cxx + 2.0 * fabs(ux * uy) * cxy);
    if (r > 0 && step_m * t->inv_cell >= FD_STEP[0]) {
        /* a second difference over poses step_m apart: the tighter table
         * at the largest tabulated spacing not above it */
        double d = step_m * t->inv_cell, fd;
        int m = d >= FD_STEP[2] ? 2 : (d >= FD_STEP[1] ? 1 : 0);
        fd = sig * h2 * SE_MARGIN * SE_FD[m][r - 1];
        *se_curv_m1 = fd < *se_curv_m1 ? fd : *se_curv_m1;
    }
    return FSA_OK;
}

fsa_status fsa_cond_bounds(const fsa_terrain *t, const fsa_cond_code *codes,
                           const fsa_vehicle *v, const fsa_path_point *pt, double step_m,
                           double k_conf, fsa_geom_bounds *out)
{
    double ux, uy, dz[FSA_WHEELS], dc[FSA_WHEELS];
    int w;
    if (t == NULL || codes == NULL || v == NULL || pt == NULL || out == NULL ||
        !(k_conf >= 0.0) || !isfinite(k_conf) || !isfinite(pt->psi_rad) || !(step_m >= 0.0)) {
        return FSA_E_ARG;
    }
    ux = cos(pt->psi_rad);
    uy = sin(pt->psi_rad);
    for (w = 0; w < FSA_WHEELS; ++w) {
        fsa_status st = fsa_cond_se(t, codes, pt->pose.contact[w].x, pt->pose.contact[w].y, ux,
                                    uy, step_m, &dz[w], &dc[w]);
        if (st != FSA_OK) {
            return st;
        }
        dz[w] *= k_conf;
        dc[w] *= k_conf;
    }
    fsa_surface_box(v, dz, dc, out);
    return FSA_OK;
}
