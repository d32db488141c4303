/* Heightmap: the grid over caller storage and its Catmull-Rom bicubic
 * queries, the memo and its Taylor bound (see fsa/terrain.h; the rolling
 * map is terrain_map.c). */
#include "fsa/terrain.h"
#include "fsa/surface.h"
#include "fsa/internal/terrain_cell.h"

#include <math.h>
#include <stddef.h>

/* ---- Stencil values: float, or int16 millimetres (-DFSA_CELL_INT16);
 * the encoding itself: fsa/internal/terrain_cell.h ---- */

#ifdef FSA_CELL_INT16
/* A stored value for a weighted sum; an unknown one is flagged. */
static double stored(fsa_cell c, int *unknown)
{
    *unknown |= c == CELL_UNKNOWN;
    return (double)c;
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
/* A stored value for a weighted sum: an unknown one is NaN, and NaN
 * carries through the sum (checked once there, not per cell). */
static double stored(fsa_cell c, int *unknown)
{
    (void)unknown;
    return (double)c;
}
/* A stencil's memo values as doubles: they are (converted at fetch). */
static const double *memo_doubles(const fsa_memo_value v[16], double buf[16])
{
    (void)buf;
    return v;
}
#endif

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
    t->lx0_m = x0_m;
    t->ly0_m = y0_m;
    t->gx_init = t->gx0;
    t->gy_init = t->gy0;
    t->stamp_us = FSA_STAMP_NEVER;
    t->seq = 0;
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
    t->seq++;
    mark_cell(t, i, j);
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

/* Split grid coordinate g (from the init origin; the map's logical cell 0
 * is there at shift d = gx0 - gx_init) into the logical stencil base i0
 * (so that i0-1..i0+2 is the stencil) and fraction f. Returns 0 if the
 * stencil leaves 0..n-1. Where the map has not rolled (d = 0) this is the
 * plain split of g; elsewhere the same point gives the same f, bit for
 * bit (d is a whole number of cells, subtracted from the integer part). */
static int locate(double g, int32_t d, int32_t n, int32_t *i0, double *f)
{
    double fl;
    if (!(g >= 1.0 + (double)d) || !(g <= (double)(n - 2) + (double)d)) {
        return 0;
    }
    fl = d == 0 ? (double)(int32_t)g : floor(g); /* g >= 1: truncation is floor */
    *i0 = (int32_t)fl - d;
    *f = g - fl;
    if (*i0 == n - 2) { /* exactly on the last queryable sample */
        *i0 = n - 3;
        *f = 1.0;
    }
    return 1;
}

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
    return locate((x - t->lx0_m) * t->inv_cell, t->gx0 - t->gx_init, t->nx, i0, fx) &&
           locate((y - t->ly0_m) * t->inv_cell, t->gy0 - t->gy_init, t->ny, j0, fy);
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
        m->read_lo[0] = m->read_lo[1] = INT32_MAX;
        m->read_hi[0] = m->read_hi[1] = INT32_MIN;
    }
}

/* The lattice cells of the stencil based at (i0, j0), i0 - 1 .. i0 + 2
 * (fetch), into m's read ranges. */
static void memo_note_read(const fsa_terrain *t, fsa_terrain_memo *m, int32_t i0, int32_t j0)
{
    int32_t gi = t->gx0 + i0, gj = t->gy0 + j0;
    m->read_lo[0] = gi - 1 < m->read_lo[0] ? gi - 1 : m->read_lo[0];
    m->read_hi[0] = gi + 2 > m->read_hi[0] ? gi + 2 : m->read_hi[0];
    m->read_lo[1] = gj - 1 < m->read_lo[1] ? gj - 1 : m->read_lo[1];
    m->read_hi[1] = gj + 2 > m->read_hi[1] ? gj + 2 : m->read_hi[1];
}

void fsa_terrain_memo_restart(const fsa_terrain *t, fsa_terrain_memo *m)
{
    if (m == NULL || t == NULL || m->i0 == INT32_MIN) {
        fsa_terrain_memo_reset(m);
        return;
    }
    m->read_lo[0] = m->read_lo[1] = INT32_MAX;
    m->read_hi[0] = m->read_hi[1] = INT32_MIN;
    memo_note_read(t, m, m->i0, m->j0);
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
        memo_note_read(t, m, i0, j0);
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
