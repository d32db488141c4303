/**
 * @file terrain_map.h
 * @brief The rolling map of a heightmap (fsa/terrain.h): recentering on the
 *        vehicle, tile ingest, per-block ages, stamps and change records,
 *        and an optional per-cell height variance layer.
 *
 * The map rolls: logical (i, j) is stored at ((i + ox) mod nx, (j + oy) mod
 * ny), so fsa_terrain_recenter changes (ox, oy, x0_m, y0_m) without moving
 * cells, and the queries of terrain.h read through that indexing. Tiles
 * land on the map's world lattice (docs/model.md §Conventions). Ages are
 * kept per FSA_STAMP_BLOCK^2 block of cells; what a height query reads is
 * dated by fsa_terrain_oldest (terrain.h, beside the memo it caches in).
 */
#ifndef FSA_TERRAIN_MAP_H
#define FSA_TERRAIN_MAP_H

#include <stdint.h>
#include "fsa/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A tile: a rectangular patch of heights on the terrain's lattice. */
typedef struct fsa_tile {
    int32_t nx, ny;        /**< columns, rows (>= 1) */
    double cell_m;         /**< must equal the terrain's (relative 1e-9) */
    double x0_m, y0_m;     /**< centre of tile cell (0,0), on the lattice (1e-6 cell) */
    int64_t stamp_us;      /**< when it was measured, us */
    const float *h;        /**< heights, m, h[i + nx*j], j northward; NaN = not measured */
    const float *var;      /**< per-cell height variance, m^2, same layout (NULL: none
                                declared); NaN = unknown, else finite and >= 0 */
} fsa_tile;

/**
 * Track terrain age per block of FSA_STAMP_BLOCK x FSA_STAMP_BLOCK cells,
 * aligned to the world lattice (cell centres at multiples of cell_m), in
 * caller storage of at least (ceil(nx/B)+1) * (ceil(ny/B)+1) blocks
 * (FSA_TERRAIN_STAMP_SLOTS). A block's stamp never exceeds the time of the
 * last write of any of its known cells: writes (by any number of tiles)
 * are collected in a per-cell mask, and once every known in-map cell of
 * the block has been written, the stamp advances to the oldest of those
 * writes (unknown cells cannot be read, so they do not hold it back). All
 * blocks start at FSA_STAMP_NEVER.
 * @return FSA_OK; FSA_E_ARG for a NULL t or blocks; FSA_E_CAPACITY if the
 *         buffer is too small (t untouched on either). O(blocks).
 */
fsa_status fsa_terrain_attach_stamps(fsa_terrain *t, fsa_terrain_block *blocks, int32_t capacity);

/** Stamp slots needed for an nx x ny terrain. */
#define FSA_TERRAIN_STAMP_SLOTS(nx, ny)                                             \
    ((((nx) + FSA_STAMP_BLOCK - 1) / FSA_STAMP_BLOCK + 1) *                          \
     (((ny) + FSA_STAMP_BLOCK - 1) / FSA_STAMP_BLOCK + 1))

/**
 * Keep a per-cell height variance (m^2) beside the heights, in caller
 * storage of at least nx*ny floats, indexed as the cells (so it rolls with
 * them). Every entry starts NaN (not declared); fsa_terrain_ingest copies a
 * tile's var where it writes a height (NaN where the tile has none), and
 * cells exposed by fsa_terrain_recenter become NaN again. Nothing here reads
 * it: the surface estimate (fsa/surface.h) does. NaN follows the convention
 * of elevation_mapping / grid_map's "variance" layer (unknown).
 * @return FSA_E_ARG for NULL; FSA_E_CAPACITY if capacity < nx*ny. O(nx*ny).
 */
fsa_status fsa_terrain_attach_variance(fsa_terrain *t, float *var, int32_t capacity);

/** Variance of logical cell (i, j), m^2; NaN if none is attached or declared,
 *  or (i, j) is out of range. O(1). */
double fsa_terrain_variance(const fsa_terrain *t, int32_t i, int32_t j);

/** Set the variance of logical cell (i, j), m^2 (NaN = not declared).
 *  @return FSA_E_ARG if no variance is attached, (i, j) is out of range or
 *          var_m2 is negative or infinite. O(1). */
fsa_status fsa_terrain_set_variance(fsa_terrain *t, int32_t i, int32_t j, double var_m2);

/**
 * Roll the map so that world (x_m, y_m) is as near its centre as whole
 * cells allow. Cells are not moved: the circular offset changes, and the
 * cells newly exposed become unknown (blocks with no old cell are forgotten).
 * @return FSA_OK; FSA_E_ARG for a NULL t, non-finite input, or a centre more
 *         than 1e9 cells from the current one (the lattice index would
 *         overflow; the map is left as it was). O(cells exposed).
 */
fsa_status fsa_terrain_recenter(fsa_terrain *t, double x_m, double y_m);

/**
 * Write a tile's overlap with the map; cells outside the map are dropped;
 * NaN tile values leave the map cell as it was. Updates stamp_us and the
 * block stamps (see fsa_terrain_attach_stamps). With a variance attached,
 * each written cell takes the tile's variance (NaN without tile->var).
 * The tile's origin must lie
 * a whole number of cells from the map's logical (0, 0) (docs/model.md
 * §Conventions, the map lattice rule).
 * @param written  cells written (may be NULL; 0 on error)
 * @return FSA_OK (also when no cell overlaps); FSA_E_ARG for a null or
 *         malformed tile (nx, ny outside 1..FSA_TERRAIN_MAX_DIM, NULL h, a
 *         variance negative or infinite where a height is written, a
 *         non-finite or non-positive cell size, a non-finite origin or one
 *         1e9 cells away or more); FSA_E_LATTICE for a cell size other than
 *         the map's (relative 1e-9) or an origin off the lattice (1e-6
 *         cell); the map is unchanged on an error.
 *         Cost: O(tile cells) plus O(blocks the tile touches).
 */
fsa_status fsa_terrain_ingest(fsa_terrain *t, const fsa_tile *tile, int32_t *written);

/**
 * Whether the cells of lattice blocks [bx0, bx1] x [by0, by1] (block
 * coordinates: lattice cell index / FSA_STAMP_BLOCK, floored) are all in
 * the map and none changed value since the map's seq was `seq`; then
 * *oldest_us = the oldest of their stamps. What a cache of results
 * computed from those cells at seq checks before reusing them (without
 * FSA_TERRAIN_CHANGES only seq = t->seq answers 1)
 * (fsa_terrain_memo.read_lo/hi give the range a run of queries read).
 * @return 1 (unchanged) or 0 (changed, partly off the map, no stamps
 *         attached, or a NULL argument). O(blocks in the range).
 */
int fsa_terrain_blocks_unchanged(const fsa_terrain *t, int32_t bx0, int32_t by0, int32_t bx1,
                                 int32_t by1, uint64_t seq, int64_t *oldest_us);
#ifdef __cplusplus
}
#endif

#endif /* FSA_TERRAIN_MAP_H */
