/* The governor's map conditioned when a tile arrives (see fsa/condition.h;
 * docs/results.md §8.1). */
#include "fsa/condition.h"
#include "fsa/surface.h"
#include "fsa/internal/terrain_cell.h"

#include <math.h>
#include <stddef.h>

#define R FSA_GOV_COND_RADIUS
#define W (2 * R + 1)
#define SIGMA_BITS 0x3Fu
#define STATE_SHIFT 6

/* Largest 2-norm, over the query's place in its cell (a 65 x 65 grid of
 * fractions), of the Catmull-Rom weights of the height, of d2/dx2 and of
 * d2/dxdy (per cell^2) composed with the fit's height kernel f of half-size
 * R (index R; 0: no fit), for unit noise: the standard errors of a bicubic
 * query of the fitted map. Computed by the independent program of
 * test_condition (test_se_table), which also checks them against a Monte
 * Carlo of the map itself. SE_MARGIN covers the grid's step. */
static const double SE_Z[9] = {1.0, 0.75604, 0.40750, 0.28946, 0.22627,
                               0.18629, 0.15854, 0.13809, 0.12236};
static const double SE_XX[9] = {6.78233, 4.03688, 0.91743, 0.37446, 0.19539,
                                0.11718, 0.07687, 0.05369, 0.03928};
static const double SE_XY[9] = {3.81250, 1.45493, 0.29393, 0.10804, 0.05139,
                                0.02841, 0.01734, 0.01136, 0.00784};
#define SE_MARGIN 1.01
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
    int sa = code_state(a), sb = code_state(b);
    return (fsa_cond_code)((qa > qb ? qa : qb) | ((unsigned)(sa > sb ? sa : sb) << STATE_SHIFT));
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
    double p[W], q[W], r0, r1;
} kernel;

static void kernel_init(kernel *k)
{
    double s0 = 0.0, s2 = 0.0, s4 = 0.0, a, b, c, det;
    int d;
    for (d = -R; d <= R; ++d) {
        double u = (double)d / (R + 1.0), w = 1.0 - u * u;
        k->p[d + R] = w;
        k->q[d + R] = 0.5 * w * d * d;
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

/* Fit logical cell (i, j) (written by the tile): *z the fitted height,
 * *var the largest tap variance; returns the node's state. */
static int fit_node(const ctx *c, const kernel *k, int32_t i, int32_t j, double *z, double *var)
{
    double zs = 0.0, vmax = 0.0;
    int a, b, ok = 1;
    for (b = -R; b <= R; ++b) {
        double sp = 0.0, sq = 0.0;
        for (a = -R; a <= R; ++a) {
            double h, v;
            if (!tap(c, i + a, j + b, &h, &v)) {
                ok = 0;
                continue;
            }
            vmax = v > vmax ? v : vmax;
            sp += k->p[a + R] * h;
            sq += k->q[a + R] * h;
        }
        zs += k->r0 * k->p[b + R] * sp + k->r1 * (k->q[b + R] * sp + k->p[b + R] * sq);
    }
    *var = vmax;
    if (!(vmax > 0.0)) {
        return FSA_COND_EXACT;
    }
    if (!ok) {
        return FSA_COND_RAW;
    }
    *z = zs;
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

/* Condition the cells of block (bx, by) the tile wrote; returns the
 * block's new code. */
static fsa_cond_code condition_block(const ctx *c, const kernel *k, int32_t bx, int32_t by)
{
    fsa_terrain *t = c->t;
    int32_t B = FSA_STAMP_BLOCK, bi0 = bx * B - t->gx0, bj0 = by * B - t->gy0, i, j;
    int32_t i0 = imax(imax(bi0, 0), c->di), i1 = imin(imin(bi0 + B - 1, t->nx - 1), c->di + c->tile->nx - 1);
    int32_t j0 = imax(imax(bj0, 0), c->dj), j1 = imin(imin(bj0 + B - 1, t->ny - 1), c->dj + c->tile->ny - 1);
    int32_t in_map = (imin(bi0 + B - 1, t->nx - 1) - imax(bi0, 0) + 1) *
                     (imin(bj0 + B - 1, t->ny - 1) - imax(bj0, 0) + 1);
    int32_t n = 0, slot = block_index(t, bx, by);
    double vmax = 0.0;
    int st = FSA_COND_EXACT;
    fsa_cond_code now;
    for (j = j0; j <= j1; ++j) {
        for (i = i0; i <= i1; ++i) {
            int32_t kt = (i - c->di) + c->tile->nx * (j - c->dj);
            double z = NAN, v = 0.0;
            int s = FSA_COND_EXACT, drop = 0;
            if (!isfinite(c->tile->h[kt])) {
                continue;
            }
            n++;
            if (k == NULL) {
                /* exact data: nothing to fit */
            } else if (tile_var(c, kt) > FSA_COND_SIGMA_MAX_M * FSA_COND_SIGMA_MAX_M) {
                drop = 1; /* not terrain to vouch for: unknown */
            } else {
                s = fit_node(c, k, i, j, &z, &v);
            }
            vmax = v > vmax ? v : vmax;
            st = s > st ? s : st;
            if (s == FSA_COND_FIT || drop) {
                fsa_cell *cell = &t->cells[storage_index(t, i, j)], e = encode(t, z);
                if (!(*cell == e)) {
                    *cell = e;
                    mark_cell(t, i, j);
                }
            }
        }
    }
    now = fsa_cond_encode(sqrt(vmax), st);
    return n >= in_map ? now : code_max(now, c->codes[slot]);
}

fsa_status fsa_cond_ingest(fsa_terrain *t, fsa_cond_code *codes, const fsa_tile *tile,
                           double sigma_m, int32_t *written)
{
    fsa_status st;
    ctx c;
    kernel k;
    int32_t bx, by, B = FSA_STAMP_BLOCK, i0, i1, j0, j1;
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
        for (by = floor_div(t->gy0 + j0, B); by <= floor_div(t->gy0 + j1, B); ++by) {
            for (bx = floor_div(t->gx0 + i0, B); bx <= floor_div(t->gx0 + i1, B); ++bx) {
                int32_t slot = block_index(t, bx, by);
                fsa_cond_code now = condition_block(&c, NULL, bx, by);
                if (now != codes[slot]) {
                    codes[slot] = now;
                    block_changed(t, bx, by);
                }
            }
        }
        return FSA_OK;
    }
    kernel_init(&k);
    for (by = floor_div(t->gy0 + j0, B); by <= floor_div(t->gy0 + j1, B); ++by) {
        for (bx = floor_div(t->gx0 + i0, B); bx <= floor_div(t->gx0 + i1, B); ++bx) {
            int32_t slot = block_index(t, bx, by);
            fsa_cond_code now = condition_block(&c, &k, bx, by);
            if (now != codes[slot]) {
                codes[slot] = now;
                block_changed(t, bx, by);
            }
        }
    }
    return FSA_OK;
}

fsa_status fsa_cond_se(const fsa_terrain *t, const fsa_cond_code *codes, double x, double y,
                       double ux, double uy, double *se_z_m, double *se_curv_m1)
{
    int32_t B = FSA_STAMP_BLOCK, i, j, bx, by;
    double gx, gy, sig, cz, cxx, cxy, h2;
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
            worst = code_max(worst, codes[block_index(t, bx, by)]);
        }
    }
    sig = fsa_cond_sigma(worst);
    if (code_state(worst) == FSA_COND_EXACT || sig == 0.0) {
        *se_z_m = 0.0;
        *se_curv_m1 = 0.0;
        return FSA_OK;
    }
    if (code_state(worst) == FSA_COND_FIT) {
        cz = SE_MARGIN * SE_Z[R];
        cxx = SE_MARGIN * SE_XX[R];
        cxy = SE_MARGIN * SE_XY[R];
    } else {
        cz = TRI_Z;
        cxx = TRI_XX;
        cxy = TRI_XY;
    }
    h2 = t->inv_cell * t->inv_cell;
    *se_z_m = sig * cz;
    /* the directional second derivative ux^2 zxx + 2 ux uy zxy + uy^2 zyy:
     * its SE at most the sum of the parts' (zyy's table is zxx's: f is
     * symmetric in x and y) */
    *se_curv_m1 = sig * h2 * ((ux * ux + uy * uy) * cxx + 2.0 * fabs(ux * uy) * cxy);
    return FSA_OK;
}

fsa_status fsa_cond_bounds(const fsa_terrain *t, const fsa_cond_code *codes,
                           const fsa_vehicle *v, const fsa_path_point *pt, double k_conf,
                           fsa_geom_bounds *out)
{
    double ux, uy, dz[FSA_WHEELS], dc[FSA_WHEELS];
    int w;
    if (t == NULL || codes == NULL || v == NULL || pt == NULL || out == NULL ||
        !(k_conf >= 0.0) || !isfinite(k_conf) || !isfinite(pt->psi_rad)) {
        return FSA_E_ARG;
    }
    ux = cos(pt->psi_rad);
    uy = sin(pt->psi_rad);
    for (w = 0; w < FSA_WHEELS; ++w) {
        fsa_status st = fsa_cond_se(t, codes, pt->pose.contact[w].x, pt->pose.contact[w].y, ux,
                                    uy, &dz[w], &dc[w]);
        if (st != FSA_OK) {
            return st;
        }
        dz[w] *= k_conf;
        dc[w] *= k_conf;
    }
    fsa_surface_box(v, dz, dc, out);
    return FSA_OK;
}
