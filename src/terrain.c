/* Heightmap with circular storage and Catmull-Rom bicubic queries
 * (see fsa/terrain.h). */
#include "fsa/terrain.h"
#include "fsa/surface.h"

#include <math.h>
#include <stddef.h>

/* ---- Cell encoding: float, or int16 millimetres (-DFSA_CELL_INT16) ---- */

#ifdef FSA_CELL_INT16
#define CELL_UNKNOWN INT16_MIN
#define CELL_STEP_M FSA_CELL_QUANTUM_M /* metres per stored unit */
static int known(fsa_cell c) { return c != CELL_UNKNOWN; }
/* A stored value for a weighted sum; an unknown one is flagged. */
static double stored(fsa_cell c, int *unknown)
{
    *unknown |= c == CELL_UNKNOWN;
    return (double)c;
}
static fsa_cell encode(const fsa_terrain *t, double z)
{
    double q = (z - t->z_ref_m) / FSA_CELL_QUANTUM_M;
    /* Out of range is unknown, never clipped to a wrong height. */
    return (isfinite(q) && q > (double)INT16_MIN + 0.5 && q < (double)INT16_MAX + 0.5)
               ? (fsa_cell)lround(q) : (fsa_cell)CELL_UNKNOWN;
}
/* A stencil's memo values as doubles: converted into buf (the memo keeps
 * the 2-byte cells, for the small build's stack). */
static const double *memo_doubles(const fsa_memo_value v[16], double buf[16])
{
    int k;
    for (k = 0; k < 16; ++k) {
        buf[k] = (double)v[k];
    }
    return buf;
}
#else
#define CELL_UNKNOWN ((fsa_cell)NAN)
#define CELL_STEP_M 1.0
static int known(fsa_cell c) { return !isnan(c); }
/* A stored value for a weighted sum: an unknown one is NaN, and NaN
 * carries through the sum (checked once there, not per cell). */
static double stored(fsa_cell c, int *unknown)
{
    (void)unknown;
    return (double)c;
}
static fsa_cell encode(const fsa_terrain *t, double z)
{
    double d = z - t->z_ref_m;
    return (isfinite(d) && fabs(d) < 3e38) ? (fsa_cell)d : CELL_UNKNOWN;
}
/* A stencil's memo values as doubles: they are (converted at fetch). */
static const double *memo_doubles(const fsa_memo_value v[16], double buf[16])
{
    (void)buf;
    return v;
}
#endif

/* Height of a stored cell, m; NaN if unknown. */
static double decode(const fsa_terrain *t, fsa_cell c)
{
    return known(c) ? t->z_ref_m + (double)c * CELL_STEP_M : NAN;
}

fsa_status fsa_terrain_init_abi(fsa_terrain *t, size_t cell_size, uint32_t signature,
                                fsa_cell *cells, int32_t capacity, int32_t nx, int32_t ny,
                                double cell_m, double x0_m, double y0_m)
{
    int32_t i;
    if (cell_size != sizeof(fsa_cell) || fsa_build_check(signature) != FSA_OK) {
        return FSA_E_ABI;
    }
    if (t == NULL || cells == NULL || nx < 4 || ny < 4 || nx > FSA_TERRAIN_MAX_DIM ||
        ny > FSA_TERRAIN_MAX_DIM || !isfinite(cell_m) || !(cell_m > 0.0) ||
        !isfinite(x0_m) || !isfinite(y0_m)) {
        return FSA_E_ARG;
    }
    if ((int64_t)nx * ny > capacity) {
        return FSA_E_CAPACITY;
    }
    t->cells = cells;
    t->capacity = capacity;
    t->nx = nx;
    t->ny = ny;
    t->cell_m = cell_m;
    t->inv_cell = 1.0 / cell_m;
    t->x0_m = x0_m;
    t->y0_m = y0_m;
    t->z_ref_m = 0.0;
    t->ox = 0;
    t->oy = 0;
    /* Lattice index of cell (0,0): blocks align with world multiples of
     * FSA_STAMP_BLOCK cells, as tiles cut on the lattice usually do. */
    t->gx0 = fabs(x0_m / cell_m) < 1e9 ? (int32_t)lround(x0_m / cell_m) : 0;
    t->gy0 = fabs(y0_m / cell_m) < 1e9 ? (int32_t)lround(y0_m / cell_m) : 0;
    t->stamp_us = FSA_STAMP_NEVER;
    t->blocks = NULL;
    t->nbx = 0;
    t->nby = 0;
    t->var = NULL;
    t->fit = NULL;
    for (i = 0; i < nx * ny; ++i) {
        t->cells[i] = CELL_UNKNOWN;
    }
    return FSA_OK;
}

/* Storage coordinate of logical index k (0 <= k < n) under offset o. */
static int32_t wrap(int32_t k, int32_t o, int32_t n)
{
    int32_t s = k + o;
    return s >= n ? s - n : s;
}

/* Storage index of logical (i, j); both already range-checked. */
static int32_t storage_index(const fsa_terrain *t, int32_t i, int32_t j)
{
    return wrap(i, t->ox, t->nx) + t->nx * wrap(j, t->oy, t->ny);
}

int32_t fsa_terrain_index(const fsa_terrain *t, int32_t i, int32_t j)
{
    return storage_index(t, i, j);
}

fsa_status fsa_terrain_set(fsa_terrain *t, int32_t i, int32_t j, double z_m)
{
    fsa_cell c;
    if (t == NULL || i < 0 || j < 0 || i >= t->nx || j >= t->ny) {
        return FSA_E_ARG;
    }
    c = encode(t, z_m);
    t->cells[storage_index(t, i, j)] = c;
    /* A finite height the cell type cannot hold is stored unknown: say so. */
    return (!isnan(z_m) && isnan(decode(t, c))) ? FSA_E_CAPACITY : FSA_OK;
}

double fsa_terrain_sample(const fsa_terrain *t, int32_t i, int32_t j)
{
    if (t == NULL || i < 0 || j < 0 || i >= t->nx || j >= t->ny) {
        return NAN;
    }
    return decode(t, t->cells[storage_index(t, i, j)]);
}

/* Catmull-Rom weights w[0..3] for samples at -1, 0, 1, 2 at the fraction
 * f in [0, 1], and (catmull_rom_d) their derivatives with respect to f. */
static inline void catmull_rom(double f, double w[4])
{
    double f2 = f * f, f3 = f2 * f;
    w[0] = 0.5 * (-f3 + 2.0 * f2 - f);
    w[1] = 0.5 * (3.0 * f3 - 5.0 * f2 + 2.0);
    w[2] = 0.5 * (-3.0 * f3 + 4.0 * f2 + f);
    w[3] = 0.5 * (f3 - f2);
}

static inline void catmull_rom_d(double f, double dw[4])
{
    double f2 = f * f;
    dw[0] = 0.5 * (-3.0 * f2 + 4.0 * f - 1.0);
    dw[1] = 0.5 * (9.0 * f2 - 10.0 * f);
    dw[2] = 0.5 * (-9.0 * f2 + 8.0 * f + 1.0);
    dw[3] = 0.5 * (3.0 * f2 - 2.0 * f);
}

/* Split grid coordinate g into the stencil base i0 (so that i0-1..i0+2 is
 * the stencil) and fraction f. Returns 0 if the stencil leaves 0..n-1. */
static int locate(double g, int32_t n, int32_t *i0, double *f)
{
    double fl;
    if (!(g >= 1.0) || !(g <= (double)(n - 2))) {
        return 0;
    }
    /* g >= 1: truncation is floor, without a libm call. */
    *i0 = (int32_t)g;
    fl = (double)*i0;
    *f = g - fl;
    if (*i0 == n - 2) { /* exactly on the last queryable sample */
        *i0 = n - 3;
        *f = 1.0;
    }
    return 1;
}

/* w . s, summed pairwise (two short dependency chains, not one long). */
static inline double dot4(const double w[4], const double s[4])
{
    return (w[0] * s[0] + w[1] * s[1]) + (w[2] * s[2] + w[3] * s[3]);
}

/* The 4x4 stencil's stored values of base (i0, j0), row by row (the
 * storage row wrapped once per stencil row, the columns once per query);
 * *unknown set if one is unknown (int16 build; in the float build an
 * unknown cell is NaN and shows in the sum). */
static void fetch(const fsa_terrain *t, int32_t i0, int32_t j0, fsa_memo_value cells[16],
                  int *unknown)
{
    int32_t col[4];
    int a, b;
    for (a = 0; a < 4; ++a) {
        col[a] = wrap(i0 - 1 + a, t->ox, t->nx);
    }
    for (b = 0; b < 4; ++b) {
        const fsa_cell *row = t->cells + t->nx * wrap(j0 - 1 + b, t->oy, t->ny);
        for (a = 0; a < 4; ++a) {
            cells[4 * b + a] = (fsa_memo_value)stored(row[col[a]], unknown);
        }
    }
}

/* The stencil sums of one query, of stored values (the weights sum to 1,
 * the derivative weights to 0, so z_ref and the cell step apply once):
 * the separable Catmull-Rom sum h = sum_b wy_b sum_a wx_a s_ab and, with
 * grad, its derivatives in grid units. Returns 0 if a cell is unknown. */
static int stencil_sums(const fsa_terrain *t, const fsa_memo_value values[16], int unknown,
                        double fx, double fy, int grad, double out[3])
{
    double wx[4], wy[4], r[4], buf[16];
    const double *cells = memo_doubles(values, buf);
    int b;
    catmull_rom(fx, wx);
    catmull_rom(fy, wy);
    for (b = 0; b < 4; ++b) {
        r[b] = dot4(wx, cells + 4 * b);
    }
    out[0] = t->z_ref_m + dot4(wy, r) * CELL_STEP_M;
    out[1] = out[2] = 0.0;
    if (grad) {
        /* d/dfx: the rows with the derivative weights; d/dfy: the row
         * sums with them. */
        double dwx[4], dwy[4], rx[4];
        catmull_rom_d(fx, dwx);
        catmull_rom_d(fy, dwy);
        for (b = 0; b < 4; ++b) {
            rx[b] = dot4(dwx, cells + 4 * b);
        }
        out[1] = dot4(wy, rx) * CELL_STEP_M;
        out[2] = dot4(dwy, r) * CELL_STEP_M;
    }
    /* Every cell reaches out[0] (no Catmull-Rom weight is NaN). */
    return !unknown && !isnan(out[0]);
}

/* The query's stencil base and fractions; 0 off the map. */
static int locate_xy(const fsa_terrain *t, double x, double y, int32_t *i0, int32_t *j0, double *fx,
                     double *fy)
{
    return locate((x - t->x0_m) * t->inv_cell, t->nx, i0, fx) &&
           locate((y - t->y0_m) * t->inv_cell, t->ny, j0, fy);
}

/* The outputs of a height query from its sums. */
static void put_height(const fsa_terrain *t, const double sum[3], double *z, double *dzdx,
                       double *dzdy)
{
    if (z != NULL) {
        *z = sum[0];
    }
    if (dzdx != NULL) {
        *dzdx = sum[1] * t->inv_cell;
    }
    if (dzdy != NULL) {
        *dzdy = sum[2] * t->inv_cell;
    }
}

fsa_status fsa_terrain_height(const fsa_terrain *t, double x, double y,
                              double *z, double *dzdx, double *dzdy)
{
    fsa_memo_value cells[16];
    int32_t i0, j0;
    int unknown = 0;
    double fx, fy, sum[3];
    if (t == NULL || !isfinite(x) || !isfinite(y)) {
        return FSA_E_ARG;
    }
    if (t->fit != NULL) {
        return fsa_surface_height(t, x, y, z, dzdx, dzdy); /* the estimate, fsa/surface.h */
    }
    if (!locate_xy(t, x, y, &i0, &j0, &fx, &fy)) {
        return FSA_E_UNKNOWN_TERRAIN;
    }
    fetch(t, i0, j0, cells, &unknown);
    if (!stencil_sums(t, cells, unknown, fx, fy, dzdx != NULL || dzdy != NULL, sum)) {
        return FSA_E_UNKNOWN_TERRAIN;
    }
    put_height(t, sum, z, dzdx, dzdy);
    return FSA_OK;
}

void fsa_terrain_memo_reset(fsa_terrain_memo *m)
{
    if (m != NULL) {
        m->i0 = m->j0 = INT32_MIN;
        m->unknown = 0;
        m->has_oldest = 0;
        m->oldest = FSA_STAMP_NEVER;
        m->range_m = m->fx = m->fy = NAN;
    }
}

/* max - min of a stencil's stored values, m; NaN if one is unknown (a NaN
 * cell of the float build shows in the sum). */
static double stencil_range(const fsa_memo_value cells[16], int unknown)
{
    double lo = (double)cells[0], hi = lo, sum = 0.0;
    int k;
    for (k = 0; k < 16; ++k) {
        double c = (double)cells[k];
        lo = c < lo ? c : lo;
        hi = c > hi ? c : hi;
        sum += c;
    }
    return unknown || isnan(sum) ? NAN : (hi - lo) * CELL_STEP_M;
}

/* Point the memo at stencil base (i0, j0), reading its cells if it held
 * another's (which forgets the last height query's place). */
static void memo_load(const fsa_terrain *t, fsa_terrain_memo *m, int32_t i0, int32_t j0)
{
    if (m->i0 != i0 || m->j0 != j0) {
        m->i0 = i0;
        m->j0 = j0;
        m->unknown = 0;
        m->has_oldest = 0;
        fetch(t, i0, j0, m->cells, &m->unknown);
        m->range_m = stencil_range(m->cells, m->unknown);
        m->fx = m->fy = NAN;
    }
}

/* External definition of the inline fsa_terrain_memo_taylor (C99 6.7.4). */
extern int fsa_terrain_memo_taylor(const fsa_terrain *t, const fsa_terrain_memo *m, double dx_m,
                                   double dy_m, double *err_m);

fsa_status fsa_terrain_height_memo(const fsa_terrain *t, fsa_terrain_memo *m, double x, double y,
                                   double *z, double *dzdx, double *dzdy)
{
    int32_t i0, j0;
    double fx, fy, sum[3];
    if (m == NULL) {
        return fsa_terrain_height(t, x, y, z, dzdx, dzdy);
    }
    if (t == NULL || !isfinite(x) || !isfinite(y)) {
        return FSA_E_ARG;
    }
    if (t->fit != NULL) {
        m->fx = m->fy = NAN; /* no first-order step from the cells' bicubic */
        return fsa_surface_height(t, x, y, z, dzdx, dzdy);
    }
    if (!locate_xy(t, x, y, &i0, &j0, &fx, &fy)) {
        return FSA_E_UNKNOWN_TERRAIN;
    }
    memo_load(t, m, i0, j0);
    m->fx = fx;
    m->fy = fy;
    if (!stencil_sums(t, m->cells, m->unknown, fx, fy, dzdx != NULL || dzdy != NULL, sum)) {
        return FSA_E_UNKNOWN_TERRAIN;
    }
    put_height(t, sum, z, dzdx, dzdy);
    return FSA_OK;
}

fsa_status fsa_terrain_height_normal_memo(const fsa_terrain *t, fsa_terrain_memo *m, double x,
                                          double y, double *z, fsa_vec3 *n)
{
    double gx, gy;
    fsa_status st = fsa_terrain_height_memo(t, m, x, y, z, &gx, &gy);
    if (st == FSA_OK && n != NULL) {
        *n = fsa_v3_unit(fsa_v3(-gx, -gy, 1.0));
    }
    return st;
}

fsa_status fsa_terrain_height_normal(const fsa_terrain *t, double x, double y, double *z,
                                     fsa_vec3 *n)
{
    return fsa_terrain_height_normal_memo(t, NULL, x, y, z, n);
}

fsa_status fsa_terrain_normal(const fsa_terrain *t, double x, double y, fsa_vec3 *n)
{
    return fsa_terrain_height_normal(t, x, y, NULL, n);
}

/* ---- Rolling: block stamps, recentering, tiles ------------------------ */

/* Floor division and non-negative modulo for lattice indices. */
static int32_t floor_div(int32_t a, int32_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
static int32_t pos_mod(int32_t a, int32_t b) { int32_t r = a % b; return r < 0 ? r + b : r; }

static fsa_terrain_block *block_slot(const fsa_terrain *t, int32_t bx, int32_t by)
{
    return &t->blocks[pos_mod(bx, t->nbx) + t->nbx * pos_mod(by, t->nby)];
}

static void block_forget(fsa_terrain_block *b)
{
    b->stamp = FSA_STAMP_NEVER;
    b->pending = INT64_MAX;
    b->mask = 0;
}

fsa_status fsa_terrain_attach_stamps(fsa_terrain *t, fsa_terrain_block *blocks, int32_t capacity)
{
    int32_t i;
    if (t == NULL || blocks == NULL) {
        return FSA_E_ARG;
    }
    if (capacity < FSA_TERRAIN_STAMP_SLOTS(t->nx, t->ny)) {
        return FSA_E_CAPACITY;
    }
    t->blocks = blocks;
    t->nbx = (t->nx + FSA_STAMP_BLOCK - 1) / FSA_STAMP_BLOCK + 1;
    t->nby = (t->ny + FSA_STAMP_BLOCK - 1) / FSA_STAMP_BLOCK + 1;
    for (i = 0; i < t->nbx * t->nby; ++i) {
        block_forget(&t->blocks[i]);
    }
    return FSA_OK;
}

/* Forget the stamps of lattice blocks [b_lo, b_hi] along one axis (all
 * blocks of the other axis): they enter the map with no known cell. */
static void forget_blocks(fsa_terrain *t, int axis, int32_t b_lo, int32_t b_hi)
{
    int32_t b, o, n_other = axis == 0 ? t->nby : t->nbx;
    if (t->blocks == NULL) {
        return;
    }
    for (b = b_lo; b <= b_hi && b - b_lo < (axis == 0 ? t->nbx : t->nby); ++b) {
        for (o = 0; o < n_other; ++o) {
            block_forget(axis == 0 ? block_slot(t, b, o) : block_slot(t, o, b));
        }
    }
}

/* Shift the map by d whole cells along one axis (0 = x, 1 = y). */
static void shift_axis(fsa_terrain *t, int axis, int32_t d)
{
    int32_t n = axis == 0 ? t->nx : t->ny, m = axis == 0 ? t->ny : t->nx;
    int32_t g_old = axis == 0 ? t->gx0 : t->gy0, g_new = g_old + d, k, o, lo, hi;
    int32_t ad = d < 0 ? -d : d;
    if (ad > n) {
        ad = n;
    }
    if (axis == 0) {
        t->ox = pos_mod(t->ox + pos_mod(d, n), n);
        t->x0_m += d * t->cell_m;
        t->gx0 = g_new;
    } else {
        t->oy = pos_mod(t->oy + pos_mod(d, n), n);
        t->y0_m += d * t->cell_m;
        t->gy0 = g_new;
    }
    /* Logical cells [lo, hi] along the axis are new. */
    lo = d > 0 ? n - ad : 0;
    hi = d > 0 ? n - 1 : ad - 1;
    for (k = lo; k <= hi; ++k) {
        for (o = 0; o < m; ++o) {
            int32_t i = axis == 0 ? k : o, j = axis == 0 ? o : k;
            t->cells[storage_index(t, i, j)] = CELL_UNKNOWN;
            if (t->var != NULL) {
                t->var[storage_index(t, i, j)] = NAN;
            }
        }
    }
    /* Blocks holding only new cells may alias slots of blocks that left. */
    {
        int32_t b_lo = floor_div(g_new + lo, FSA_STAMP_BLOCK), b_hi = floor_div(g_new + hi, FSA_STAMP_BLOCK);
        int32_t old_lo = floor_div(g_old, FSA_STAMP_BLOCK), old_hi = floor_div(g_old + n - 1, FSA_STAMP_BLOCK);
        if (b_lo <= old_hi && b_lo >= old_lo) {
            b_lo = old_hi + 1; /* the block shared with the old map keeps its age */
        }
        if (b_hi >= old_lo && b_hi <= old_hi) {
            b_hi = old_lo - 1;
        }
        forget_blocks(t, axis, b_lo, b_hi);
    }
}

fsa_status fsa_terrain_recenter(fsa_terrain *t, double x_m, double y_m)
{
    double cx, cy;
    int32_t dx, dy;
    if (t == NULL || !isfinite(x_m) || !isfinite(y_m)) {
        return FSA_E_ARG;
    }
    cx = t->x0_m + 0.5 * (t->nx - 1) * t->cell_m;
    cy = t->y0_m + 0.5 * (t->ny - 1) * t->cell_m;
    if (fabs(x_m - cx) > 1e9 * t->cell_m || fabs(y_m - cy) > 1e9 * t->cell_m) {
        return FSA_E_ARG; /* would overflow the lattice index */
    }
    dx = (int32_t)lround((x_m - cx) / t->cell_m);
    dy = (int32_t)lround((y_m - cy) / t->cell_m);
    if (dx != 0) {
        shift_axis(t, 0, dx);
    }
    if (dy != 0) {
        shift_axis(t, 1, dy);
    }
    return FSA_OK;
}

/* Lattice offset of a tile origin from the map's logical (0,0):
 * FSA_E_ARG for a non-finite origin or one 1e9 cells away or more,
 * FSA_E_LATTICE for one off the lattice by more than 1e-6 cell. */
static fsa_status tile_offset(const fsa_terrain *t, const fsa_tile *tile, int32_t *di, int32_t *dj)
{
    double fi = (tile->x0_m - t->x0_m) / t->cell_m, fj = (tile->y0_m - t->y0_m) / t->cell_m;
    if (!isfinite(fi) || !isfinite(fj) || fabs(fi) > 1e9 || fabs(fj) > 1e9) {
        return FSA_E_ARG;
    }
    if (fabs(fi - floor(fi + 0.5)) > 1e-6 || fabs(fj - floor(fj + 0.5)) > 1e-6) {
        return FSA_E_LATTICE;
    }
    *di = (int32_t)floor(fi + 0.5);
    *dj = (int32_t)floor(fj + 0.5);
    return FSA_OK;
}

/* Mask bits of the block's cells in logical ranges [i_lo, i_hi] x
 * [j_lo, j_hi]; (bi0, bj0) is the block's first logical cell. */
static uint64_t range_bits(int32_t bi0, int32_t bj0, int32_t i_lo, int32_t i_hi, int32_t j_lo,
                           int32_t j_hi)
{
    uint64_t m = 0;
    int32_t i, j;
    for (j = j_lo; j <= j_hi; ++j) {
        for (i = i_lo; i <= i_hi; ++i) {
            m |= (uint64_t)1 << ((i - bi0) + FSA_STAMP_BLOCK * (j - bj0));
        }
    }
    return m;
}

/* Mask bits of the block's cells the tile wrote (finite heights). */
static uint64_t written_bits(const fsa_tile *tile, int32_t di, int32_t dj, int32_t bi0, int32_t bj0,
                             int32_t i_lo, int32_t i_hi, int32_t j_lo, int32_t j_hi)
{
    uint64_t m = 0;
    int32_t i, j;
    for (j = j_lo; j <= j_hi; ++j) {
        for (i = i_lo; i <= i_hi; ++i) {
            if (isfinite(tile->h[(i - di) + tile->nx * (j - dj)])) {
                m |= (uint64_t)1 << ((i - bi0) + FSA_STAMP_BLOCK * (j - bj0));
            }
        }
    }
    return m;
}

/* Mask bits of the block's in-map cells that are unknown. */
static uint64_t unknown_bits(const fsa_terrain *t, int32_t bi0, int32_t bj0, int32_t i_lo,
                             int32_t i_hi, int32_t j_lo, int32_t j_hi)
{
    uint64_t m = 0;
    int32_t i, j;
    for (j = j_lo; j <= j_hi; ++j) {
        for (i = i_lo; i <= i_hi; ++i) {
            if (isnan(decode(t, t->cells[storage_index(t, i, j)]))) {
                m |= (uint64_t)1 << ((i - bi0) + FSA_STAMP_BLOCK * (j - bj0));
            }
        }
    }
    return m;
}

static int32_t imax(int32_t a, int32_t b) { return a > b ? a : b; }
static int32_t imin(int32_t a, int32_t b) { return a < b ? a : b; }

/* Collect the tile's writes in the blocks' masks; a block whose known
 * in-map cells have all been written since its mask last completed
 * advances its stamp to the oldest of those writes. Unknown cells do not
 * hold a block back: no query can use them. */
static void renew_stamps(fsa_terrain *t, const fsa_tile *tile, int32_t di, int32_t dj)
{
    int32_t bx, by, B = FSA_STAMP_BLOCK;
    int32_t i0 = imax(di, 0), j0 = imax(dj, 0);
    int32_t i1 = imin(di + tile->nx - 1, t->nx - 1), j1 = imin(dj + tile->ny - 1, t->ny - 1);
    if (t->blocks == NULL || i0 > i1 || j0 > j1) {
        return;
    }
    for (by = floor_div(t->gy0 + j0, B); by <= floor_div(t->gy0 + j1, B); ++by) {
        for (bx = floor_div(t->gx0 + i0, B); bx <= floor_div(t->gx0 + i1, B); ++bx) {
            int32_t bi0 = bx * B - t->gx0, bj0 = by * B - t->gy0;
            fsa_terrain_block *b = block_slot(t, bx, by);
            int32_t ci0 = imax(bi0, 0), ci1 = imin(bi0 + B - 1, t->nx - 1);
            int32_t cj0 = imax(bj0, 0), cj1 = imin(bj0 + B - 1, t->ny - 1);
            uint64_t in_map = range_bits(bi0, bj0, ci0, ci1, cj0, cj1);
            uint64_t w = written_bits(tile, di, dj, bi0, bj0, imax(bi0, i0), imin(bi0 + B - 1, i1),
                                      imax(bj0, j0), imin(bj0 + B - 1, j1));
            if (w == 0) {
                continue;
            }
            b->mask |= w;
            b->pending = tile->stamp_us < b->pending ? tile->stamp_us : b->pending;
            if (((b->mask | unknown_bits(t, bi0, bj0, ci0, ci1, cj0, cj1)) & in_map) == in_map) {
                b->stamp = b->pending > b->stamp ? b->pending : b->stamp;
                b->mask = 0;
                b->pending = INT64_MAX;
            }
        }
    }
}

/* A tile's variances, where it has heights, are NaN (unknown) or finite
 * and >= 0 (a negative or infinite one is a broken source: reject it). */
static int tile_variance_ok(const fsa_tile *tile)
{
    int32_t k;
    for (k = 0; tile->var != NULL && k < tile->nx * tile->ny; ++k) {
        float v = tile->var[k];
        if (isfinite(tile->h[k]) && !isnan(v) && !(v >= 0.0f && isfinite(v))) {
            return 0;
        }
    }
    return 1;
}

fsa_status fsa_terrain_attach_variance(fsa_terrain *t, float *var, int32_t capacity)
{
    int32_t k;
    if (t == NULL || var == NULL) {
        return FSA_E_ARG;
    }
    if ((int64_t)t->nx * t->ny > capacity) {
        return FSA_E_CAPACITY;
    }
    t->var = var;
    for (k = 0; k < t->nx * t->ny; ++k) {
        var[k] = NAN;
    }
    return FSA_OK;
}

double fsa_terrain_variance(const fsa_terrain *t, int32_t i, int32_t j)
{
    if (t == NULL || t->var == NULL || i < 0 || j < 0 || i >= t->nx || j >= t->ny) {
        return NAN;
    }
    return (double)t->var[storage_index(t, i, j)];
}

fsa_status fsa_terrain_set_variance(fsa_terrain *t, int32_t i, int32_t j, double var_m2)
{
    if (t == NULL || t->var == NULL || i < 0 || j < 0 || i >= t->nx || j >= t->ny ||
        (!isnan(var_m2) && !(var_m2 >= 0.0 && var_m2 < 3e38))) {
        return FSA_E_ARG;
    }
    t->var[storage_index(t, i, j)] = (float)var_m2;
    return FSA_OK;
}

fsa_status fsa_terrain_ingest(fsa_terrain *t, const fsa_tile *tile, int32_t *written)
{
    int32_t di, dj, i, j, n = 0;
    fsa_status st;
    if (written != NULL) {
        *written = 0;
    }
    if (t == NULL || tile == NULL || tile->h == NULL || tile->nx < 1 || tile->ny < 1 ||
        tile->nx > FSA_TERRAIN_MAX_DIM || tile->ny > FSA_TERRAIN_MAX_DIM ||
        !(tile->cell_m > 0.0) || !isfinite(tile->cell_m)) {
        return FSA_E_ARG;
    }
    if (!(fabs(tile->cell_m - t->cell_m) <= 1e-9 * t->cell_m)) {
        return FSA_E_LATTICE; /* another resolution: another lattice */
    }
    st = tile_offset(t, tile, &di, &dj);
    if (st != FSA_OK) {
        return st;
    }
    if (!tile_variance_ok(tile)) {
        return FSA_E_ARG;
    }
    for (j = dj < 0 ? -dj : 0; j < tile->ny && dj + j < t->ny; ++j) {
        for (i = di < 0 ? -di : 0; i < tile->nx && di + i < t->nx; ++i) {
            float h = tile->h[i + tile->nx * j];
            if (isfinite(h)) {
                int32_t k = storage_index(t, di + i, dj + j);
                t->cells[k] = encode(t, (double)h);
                if (t->var != NULL) {
                    t->var[k] = tile->var != NULL ? tile->var[i + tile->nx * j] : NAN;
                }
                n++;
            }
        }
    }
    renew_stamps(t, tile, di, dj);
    if (n > 0 && tile->stamp_us > t->stamp_us) {
        t->stamp_us = tile->stamp_us;
    }
    if (written != NULL) {
        *written = n;
    }
    return FSA_OK;
}

/* Oldest stamp of the blocks the stencil of base (i0, j0) reads. */
static int64_t stencil_oldest(const fsa_terrain *t, int32_t i0, int32_t j0)
{
    /* The stencil's lattice blocks; their slots are circular, so one
     * modulo per axis and then a step with wrap (not one per block). */
    int32_t bx0 = floor_div(t->gx0 + i0 - 1, FSA_STAMP_BLOCK), bx1 = floor_div(t->gx0 + i0 + 2, FSA_STAMP_BLOCK);
    int32_t by0 = floor_div(t->gy0 + j0 - 1, FSA_STAMP_BLOCK), by1 = floor_div(t->gy0 + j0 + 2, FSA_STAMP_BLOCK);
    int32_t sx0, sy, bx, by;
    int64_t oldest = INT64_MAX;
    if (t->blocks == NULL) {
        return t->stamp_us; /* and no slots: nbx = nby = 0 */
    }
    sx0 = pos_mod(bx0, t->nbx);
    sy = pos_mod(by0, t->nby);
    for (by = by0; by <= by1; ++by, sy = sy + 1 == t->nby ? 0 : sy + 1) {
        int32_t sx = sx0;
        for (bx = bx0; bx <= bx1; ++bx, sx = sx + 1 == t->nbx ? 0 : sx + 1) {
            int64_t s = t->blocks[sx + t->nbx * sy].stamp;
            oldest = s < oldest ? s : oldest;
        }
    }
    return oldest;
}

fsa_status fsa_terrain_oldest(const fsa_terrain *t, double x_m, double y_m, int64_t *stamp_us)
{
    return fsa_terrain_oldest_memo(t, NULL, x_m, y_m, stamp_us);
}

fsa_status fsa_terrain_oldest_memo(const fsa_terrain *t, fsa_terrain_memo *m, double x_m,
                                   double y_m, int64_t *stamp_us)
{
    int32_t i0, j0;
    double fx, fy;
    if (t == NULL || stamp_us == NULL || !isfinite(x_m) || !isfinite(y_m)) {
        return FSA_E_ARG;
    }
    if (!locate_xy(t, x_m, y_m, &i0, &j0, &fx, &fy)) {
        return FSA_E_UNKNOWN_TERRAIN;
    }
    if (m == NULL) {
        *stamp_us = stencil_oldest(t, i0, j0);
        return FSA_OK;
    }
    memo_load(t, m, i0, j0);
    if (!m->has_oldest) {
        m->oldest = stencil_oldest(t, i0, j0);
        m->has_oldest = 1;
    }
    *stamp_us = m->oldest;
    return FSA_OK;
}
