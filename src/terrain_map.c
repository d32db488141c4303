/* The rolling map of a heightmap: per-block ages, stamps and change
 * records, recentering, tile ingest and the variance layer (see
 * fsa/terrain_map.h; the queries are terrain.c). */
#include "fsa/terrain_map.h"
#include "fsa/internal/terrain_cell.h"

#include <math.h>
#include <string.h>
#include <stddef.h>

/* ---- Rolling: block stamps, recentering, tiles ------------------------ */

/* Whether two stored cells are the same bits (a float -0 is not a +0: the
 * cache of fsa_terrain_blocks_unchanged promises bit-identical results). */
static int same_cell(fsa_cell a, fsa_cell b)
{
    return memcmp(&a, &b, sizeof a) == 0; // NOLINT(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c): the bits are the point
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
#if FSA_TERRAIN_CHANGES
        t->blocks[i].changed = 0;
#endif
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

/* Mark lattice blocks [b_lo, b_hi] along one axis (all blocks of the other
 * axis) changed: cells of them left or entered the map. */
static void mark_blocks(fsa_terrain *t, int axis, int32_t b_lo, int32_t b_hi)
{
    int32_t b, o, n_other = axis == 0 ? t->nby : t->nbx;
    if (t->blocks == NULL || !FSA_TERRAIN_CHANGES) {
        return;
    }
    for (b = b_lo; b <= b_hi && b - b_lo < (axis == 0 ? t->nbx : t->nby); ++b) {
        for (o = 0; o < n_other; ++o) {
#if FSA_TERRAIN_CHANGES
            (axis == 0 ? block_slot(t, b, o) : block_slot(t, o, b))->changed = t->seq;
#endif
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
    /* Logical cells [lo, hi] along the axis are new; the old map's cells
     * [g_old + n - ad, g_old + n - 1] (d < 0) or [g_old, g_old + ad - 1]
     * left: their blocks and the new cells' changed. */
    lo = d > 0 ? n - ad : 0;
    hi = d > 0 ? n - 1 : ad - 1;
    mark_blocks(t, axis, floor_div(g_new + lo, FSA_STAMP_BLOCK), floor_div(g_new + hi, FSA_STAMP_BLOCK));
    mark_blocks(t, axis, floor_div(d > 0 ? g_old : g_old + n - ad, FSA_STAMP_BLOCK),
                floor_div(d > 0 ? g_old + ad - 1 : g_old + n - 1, FSA_STAMP_BLOCK));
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
    if (dx != 0 || dy != 0) {
        t->seq++;
    }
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
    t->seq++;
    if (!tile_variance_ok(tile)) {
        return FSA_E_ARG;
    }
    for (j = dj < 0 ? -dj : 0; j < tile->ny && dj + j < t->ny; ++j) {
        for (i = di < 0 ? -di : 0; i < tile->nx && di + i < t->nx; ++i) {
            float h = tile->h[i + tile->nx * j];
            if (isfinite(h)) {
                fsa_cell *c = &t->cells[storage_index(t, di + i, dj + j)], v = encode(t, (double)h);
                int32_t k = storage_index(t, di + i, dj + j);
                if (!same_cell(*c, v)) {
                    *c = v;
                    mark_cell(t, di + i, dj + j);
                }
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

int fsa_terrain_blocks_unchanged(const fsa_terrain *t, int32_t bx0, int32_t by0, int32_t bx1,
                                 int32_t by1, uint64_t seq, int64_t *oldest_us)
{
    int32_t bx, by, sx0, sy, B = FSA_STAMP_BLOCK;
    int64_t oldest = INT64_MAX;
    if (t == NULL || oldest_us == NULL || t->blocks == NULL || bx0 > bx1 || by0 > by1 ||
        bx0 < floor_div(t->gx0, B) || bx1 > floor_div(t->gx0 + t->nx - 1, B) ||
        by0 < floor_div(t->gy0, B) || by1 > floor_div(t->gy0 + t->ny - 1, B)) {
        return 0;
    }
#if !FSA_TERRAIN_CHANGES
    if (seq != t->seq) {
        return 0;
    }
#endif
    /* The ring's slots walked with a wrap, not block_slot's two modulos a
     * block (the same blocks, in the same order): the incremental update
     * checks every kept node's box, every update. */
    sx0 = pos_mod(bx0, t->nbx);
    sy = pos_mod(by0, t->nby);
    for (by = by0; by <= by1; ++by) {
        const fsa_terrain_block *row = &t->blocks[t->nbx * sy];
        int32_t sx = sx0;
        for (bx = bx0; bx <= bx1; ++bx) {
            const fsa_terrain_block *b = &row[sx];
#if FSA_TERRAIN_CHANGES
            if (b->changed > seq) {
                return 0;
            }
#endif
            oldest = b->stamp < oldest ? b->stamp : oldest;
            sx = sx + 1 == t->nbx ? 0 : sx + 1;
        }
        sy = sy + 1 == t->nby ? 0 : sy + 1;
    }
    *oldest_us = oldest;
    return 1;
}
