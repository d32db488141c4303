/**
 * @file terrain.h
 * @brief Heightmap: a regular grid of heights with unknown cells, and C1
 *        height/normal queries.
 *
 * Grid: nx columns (x, east) by ny rows (y, north); logical cell (i, j) is a
 * height sample at the cell centre x0_m + i*cell_m, y0_m + j*cell_m (world
 * frame, metres). NaN marks an unknown cell. Storage is the caller's: a
 * buffer of at least nx*ny cells that outlives the struct (no heap here).
 *
 * Built to roll: logical (i, j) is stored at ((i + ox) mod nx, (j + oy) mod ny)
 * so the rolling map of the governor recentres by changing (ox, oy, x0_m,
 * y0_m) without moving cells. Queries go through that indexing, so they work
 * across the wrap.
 *
 * Interpolation: Catmull-Rom bicubic convolution (Keys, a = -1/2) on a 4x4
 * stencil: C1 across cells, exact for quadratics, O(h^3) heights. A query
 * whose stencil leaves the grid or meets an unknown cell reports
 * FSA_E_UNKNOWN_TERRAIN: terrain is never invented. Heights are therefore
 * queryable from 1 to (n-2) cells in from the edges.
 *
 * Cost: one query reads 16 cells, O(1), about 200 bytes of stack.
 */
#ifndef FSA_TERRAIN_H
#define FSA_TERRAIN_H

#include <stdint.h>
#include "fsa/config.h"
#include "fsa/status.h"
#include "fsa/vecmath.h"

typedef float fsa_cell;  /**< one height sample, metres; NaN = unknown */

typedef struct fsa_terrain {
    fsa_cell *cells;   /**< caller-owned storage, capacity >= nx*ny */
    int32_t capacity;  /**< cells in the buffer */
    int32_t nx, ny;    /**< columns (x) and rows (y), 4..FSA_TERRAIN_MAX_DIM */
    double cell_m;     /**< grid spacing, m, > 0 */
    double x0_m, y0_m; /**< world position of logical cell (0,0) centre, m */
    int32_t ox, oy;    /**< circular storage offset of logical (0,0) */
    int64_t stamp_us;  /**< time of the newest terrain data, us (caller's clock) */
} fsa_terrain;

/**
 * Set up a terrain of nx x ny cells over caller storage, every cell unknown.
 * @return FSA_E_ARG for a null pointer, nx or ny outside 4..FSA_TERRAIN_MAX_DIM,
 *         a non-positive or non-finite cell size or origin; FSA_E_CAPACITY when
 *         capacity < nx*ny. O(nx*ny).
 */
fsa_status fsa_terrain_init(fsa_terrain *t, fsa_cell *cells, int32_t capacity,
                            int32_t nx, int32_t ny, double cell_m,
                            double x0_m, double y0_m);

/** Pointer to the storage of logical cell (i, j), or NULL if out of range. */
fsa_cell *fsa_terrain_cell(fsa_terrain *t, int32_t i, int32_t j);
/** Height of logical cell (i, j), NaN if out of range or unknown. */
double fsa_terrain_sample(const fsa_terrain *t, int32_t i, int32_t j);

/**
 * Interpolated height z (m) and gradient (dz/dx, dz/dy) at world (x, y).
 * Any output pointer may be NULL.
 * @return FSA_OK, FSA_E_UNKNOWN_TERRAIN (off the map or an unknown cell in the
 *         stencil), FSA_E_ARG (null t, non-finite x or y).
 */
fsa_status fsa_terrain_height(const fsa_terrain *t, double x, double y,
                              double *z, double *dzdx, double *dzdy);

/** Upward unit normal at (x, y): normalise(-dz/dx, -dz/dy, 1). Errors as
 *  fsa_terrain_height. */
fsa_status fsa_terrain_normal(const fsa_terrain *t, double x, double y,
                              fsa_vec3 *n);

#endif /* FSA_TERRAIN_H */
