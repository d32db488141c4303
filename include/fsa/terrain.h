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
 * y0_m) without moving cells (fsa/terrain_map.h: recentering, tiles, ages,
 * variance). Queries go through that indexing, so they work across the wrap.
 *
 * Interpolation: Catmull-Rom bicubic convolution (Keys, a = -1/2) on a 4x4
 * stencil: C1 across cells, exact for quadratics, O(h^3) heights. A query
 * whose stencil leaves the grid or meets an unknown cell reports
 * FSA_E_UNKNOWN_TERRAIN: terrain is never invented. Heights are therefore
 * queryable from 1 to (n-2) cells in from the edges.
 *
 * Cost: one query reads 16 cells, O(1), about 320 bytes of stack; a query
 * without gradient outputs skips the derivative sums.
 */
#ifndef FSA_TERRAIN_H
#define FSA_TERRAIN_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "fsa/config.h"
#include "fsa/status.h"
#include "fsa/vecmath.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef FSA_CELL_INT16
/** One height sample: int16 in FSA_CELL_QUANTUM_M steps above z_ref_m;
 *  INT16_MIN = unknown. Heights out of range are stored as unknown. */
typedef int16_t fsa_cell;
#else
typedef float fsa_cell;  /**< one height sample, m above z_ref_m; NaN = unknown */
#endif

/* FSA_TERRAIN_CHANGES: config.h. */

/** Stamp of terrain never written (older than anything). */
#define FSA_STAMP_NEVER INT64_MIN

/** Age bookkeeping of one FSA_STAMP_BLOCK^2 block of cells (B <= 8, so a
 *  64-bit mask holds one bit per cell). */
typedef struct fsa_terrain_block {
    int64_t stamp;    /**< every known cell was written at or after this, us */
    int64_t pending;  /**< oldest write since the mask was last complete, us */
    uint64_t mask;    /**< cells written since then (bit i + B*j) */
#if FSA_TERRAIN_CHANGES
    uint64_t changed; /**< fsa_terrain.seq of the last call that changed one of its cells'
                           values (or made them unknown), 0 for none since attach */
#endif
} fsa_terrain_block;

typedef struct fsa_terrain {
    fsa_cell *cells;   /**< caller-owned storage, capacity >= nx*ny */
    int32_t capacity;  /**< cells in the buffer */
    int32_t nx, ny;    /**< columns (x) and rows (y), 4..FSA_TERRAIN_MAX_DIM */
    double cell_m;     /**< grid spacing, m, > 0 */
    double inv_cell;   /**< 1 / cell_m, 1/m (fsa_terrain_init: queries multiply by it) */
    double x0_m, y0_m; /**< world position of logical cell (0,0) centre, m */
    double z_ref_m;    /**< heights are stored relative to this, m (0 at init) */
    int32_t ox, oy;    /**< circular storage offset of logical (0,0) */
    int32_t gx0, gy0;  /**< lattice index of logical (0,0) (0 at init) */
    double lx0_m, ly0_m; /**< x0_m, y0_m at init, m: queries place a point on the lattice
                              from these (and gx0 - gx_init), so a height at a world point
                              is the same, bit for bit, wherever the map has rolled */
    int32_t gx_init, gy_init; /**< gx0, gy0 at init */
    int64_t stamp_us;  /**< time of the newest terrain data, us (caller's clock) */
    fsa_terrain_block *blocks; /**< optional per-block ages (fsa_terrain_attach_stamps) */
    int32_t nbx, nby;  /**< stamp blocks per axis (circular, lattice-aligned) */
    float *var;        /**< optional per-cell height variance, m^2, NaN = not
                            declared (fsa_terrain_attach_variance); same
                            circular indexing as cells */
    const struct fsa_surface_node *fit; /**< optional per-cell surface estimate
                            (fsa/surface.h): when set, height queries answer
                            from it instead of the bicubic of the cells */
    uint64_t seq;      /**< count of the calls that changed the map (ingest, set, recenter):
                            what a cache of results derived from cells compares with */
} fsa_terrain;

/**
 * Set up a terrain of nx x ny cells over caller storage, every cell unknown.
 * cell_m: spacing, m, > 0; (x0_m, y0_m): world position of the centre of
 * logical cell (0, 0), m (docs/model.md §Conventions: cell centres).
 * A macro: it passes the caller's sizeof(fsa_cell) and FSA_BUILD_SIGNATURE to
 * fsa_terrain_init_abi (config.h).
 * @return FSA_OK; FSA_E_ABI for a caller built with other FSA_* knobs (its
 *         cells would not be the library's); FSA_E_ARG for a null pointer,
 *         nx or ny outside 4..FSA_TERRAIN_MAX_DIM, a non-positive or
 *         non-finite cell size or origin; FSA_E_CAPACITY when capacity <
 *         nx*ny (t untouched on any error). Cost: O(nx*ny), one write per
 *         cell.
 */
#define fsa_terrain_init(t, cells, capacity, nx, ny, cell_m, x0_m, y0_m)                        \
    fsa_terrain_init_abi((t), sizeof(fsa_cell), FSA_BUILD_SIGNATURE, (cells), (capacity), (nx),  \
                         (ny), (cell_m), (x0_m), (y0_m))
/** fsa_terrain_init with the caller's cell size, bytes, and signature. */
fsa_status fsa_terrain_init_abi(fsa_terrain *t, size_t cell_size, uint32_t signature,
                                fsa_cell *cells, int32_t capacity, int32_t nx, int32_t ny,
                                double cell_m, double x0_m, double y0_m);

/** Set logical cell (i, j) to height z_m (NaN = unknown). A height the
 *  cell type cannot hold (int16 build: beyond +-32.767 m of z_ref_m; float:
 *  infinite) is stored as unknown and reported with FSA_E_CAPACITY.
 *  Callers set z_ref_m (before filling) to the middle of their heights.
 *  @return FSA_E_ARG if (i, j) is out of range. O(1). */
fsa_status fsa_terrain_set(fsa_terrain *t, int32_t i, int32_t j, double z_m);
/** Storage index of logical cell (i, j) (0 <= i < nx, 0 <= j < ny, not
 *  checked): where its cell, variance and surface node live. O(1). */
int32_t fsa_terrain_index(const fsa_terrain *t, int32_t i, int32_t j);

/** Height of logical cell (i, j), m: NaN if t is NULL, (i, j) is outside
 *  0..nx-1 x 0..ny-1, or the cell is unknown. O(1). */
double fsa_terrain_sample(const fsa_terrain *t, int32_t i, int32_t j);

/**
 * Interpolated height z (m) and gradient (dz/dx, dz/dy) at world (x, y).
 * Any output pointer may be NULL.
 * @return FSA_OK, FSA_E_UNKNOWN_TERRAIN (off the map or an unknown cell in the
 *         stencil), FSA_E_ARG (null t, non-finite x or y); outputs are
 *         written only on FSA_OK.
 * Cost: O(1): 16 cells read (see the file comment); not timed alone (the
 * governor's whole per-point cost, three such queries included, is about
 * 0.74 us: governor.h).
 */
fsa_status fsa_terrain_height(const fsa_terrain *t, double x, double y,
                              double *z, double *dzdx, double *dzdy);

/** Upward unit normal at (x, y): normalise(-dz/dx, -dz/dy, 1). Errors as
 *  fsa_terrain_height (n may be NULL). O(1): one query with gradients and
 *  one normalisation. */
fsa_status fsa_terrain_normal(const fsa_terrain *t, double x, double y,
                              fsa_vec3 *n);

/** Height (z may be NULL) and upward unit normal at (x, y) from one query
 *  (the normal of fsa_terrain_normal). Errors as fsa_terrain_height. O(1),
 *  as fsa_terrain_normal. */
fsa_status fsa_terrain_height_normal(const fsa_terrain *t, double x, double y, double *z,
                                     fsa_vec3 *n);

#ifdef FSA_CELL_INT16
/** A memo's stencil value: the stored cell itself (2 B: the small build's
 *  stack), converted per query. */
typedef fsa_cell fsa_memo_value;
#else
/** A memo's stencil value: the stored height as a double, converted once
 *  per stencil. */
typedef double fsa_memo_value;
#endif

/**
 * A memo of one run of nearby queries (a wheel's contact from one pose
 * iteration, or path point, to the next: mostly the same cell): the 4x4
 * stencil cells of the last query and the oldest stamp of their blocks.
 * Queries through it give what the plain ones give, bit for bit; they read
 * the map only when the stencil moves. Valid while the terrain does not
 * change: fsa_terrain_memo_reset it after any ingest, set or recenter (or
 * before each run). Caller-owned: 192 bytes (96 in the int16 build).
 */
typedef struct fsa_terrain_memo {
    int32_t i0, j0;      /**< stencil base of cells[], INT32_MIN for none */
    int unknown;         /**< one of cells[] is unknown (int16 build) */
    int has_oldest;      /**< oldest is known for this stencil */
    int64_t oldest;      /**< oldest block stamp the stencil reads, us */
    double range_m;      /**< max - min of the stencil's heights, m (NaN if one is unknown) */
    double fx, fy;       /**< last height query's place in its cell, 0..1 (NaN: none) */
    int32_t read_lo[2], read_hi[2]; /**< lattice cell ranges (x, y) of every stencil loaded
                                         since the reset (lo > hi: none): what a cache of
                                         results derived from those queries depends on */
    fsa_memo_value cells[16]; /**< the stencil's stored values, row by row */
} fsa_terrain_memo;

/** Forget what the memo holds (m may be NULL: nothing happens). No errors;
 *  O(1). */
void fsa_terrain_memo_reset(fsa_terrain_memo *m);

/** Keep the stencil m holds (its values stay valid while t does not
 *  change) but restart its read ranges at that stencil's cells: from now
 *  on they cover the stencil held and those loaded after, as after a
 *  reset and a reload of it, without the reload. A memo holding none is
 *  reset. m may be NULL. No errors; O(1). */
void fsa_terrain_memo_restart(const fsa_terrain *t, fsa_terrain_memo *m);

/** fsa_terrain_height through a memo (NULL: the plain query). Returns,
 *  errors and outputs as fsa_terrain_height. Cost: O(1); the 16 cells are
 *  read only when the stencil moves (otherwise the weights alone). */
fsa_status fsa_terrain_height_memo(const fsa_terrain *t, fsa_terrain_memo *m, double x,
                                   double y, double *z, double *dzdx, double *dzdy);

/** fsa_terrain_height_normal through a memo (NULL: the plain query).
 *  Errors as fsa_terrain_height; cost as fsa_terrain_height_memo. */
fsa_status fsa_terrain_height_normal_memo(const fsa_terrain *t, fsa_terrain_memo *m, double x,
                                          double y, double *z, fsa_vec3 *n);

/**
 * Whether the height a displacement (dx_m, dy_m) away from the point of
 * m's last height query on t (fsa_terrain_height_memo or _height_normal_memo;
 * a staleness query that moves m to another stencil forgets it) may be
 * taken to first order from that query, z + dz/dx dx + dz/dy dy, and how
 * far off that can be. Only within the query's bicubic piece (its cell);
 * there the error is at most
 *   *err_m = 6 R (dx^2 + dy^2) / cell^2,
 * R the stencil's height range (m->range_m): Catmull-Rom's weights sum to
 * at most 1.25 in absolute value, their first derivatives to 3 and their
 * second derivatives to 12 (per cell; each derivative's weights sum to 0,
 * so a sum of them over the stencil is at most their absolute sum times
 * R / 2), so a second derivative along any direction is at most
 * 12 R / cell^2, and Taylor's remainder is half that times the squared
 * distance.
 * @return 1 with *err_m; 0 if the point leaves the cell, m holds no height
 *         query, or one of its cells is unknown.
 * Cost: O(1), no division: what the pose solve's last iteration uses
 * instead of three queries (fsa/pose.h). A C99 inline definition (as in
 * vecmath.h: called per wheel and iteration); terrain.c has the external
 * one.
 */
inline int fsa_terrain_memo_taylor(const fsa_terrain *t, const fsa_terrain_memo *m, double dx_m,
                                   double dy_m, double *err_m)
{
    double fx, fy;
    if (t == NULL || m == NULL || err_m == NULL) {
        return 0;
    }
    /* NaN (no query, no stencil, unknown cells) fails every test below. */
    fx = m->fx + dx_m * t->inv_cell;
    fy = m->fy + dy_m * t->inv_cell;
    if (!(fx >= 0.0 && fx <= 1.0 && fy >= 0.0 && fy <= 1.0 && m->range_m >= 0.0)) {
        return 0;
    }
    *err_m = 6.0 * m->range_m * (dx_m * dx_m + dy_m * dy_m) * (t->inv_cell * t->inv_cell);
    return isfinite(*err_m);
}

/**
 * Oldest stamp of the terrain a height query at (x, y) reads (its 4x4
 * stencil's blocks); the map's stamp_us when no block stamps are attached.
 * @return FSA_OK; FSA_E_ARG for NULL t or stamp_us, or non-finite (x, y);
 *         FSA_E_UNKNOWN_TERRAIN off the map. O(1).
 */
fsa_status fsa_terrain_oldest(const fsa_terrain *t, double x_m, double y_m, int64_t *stamp_us);

/** fsa_terrain_oldest through a memo (NULL: the plain query): the blocks
 *  are read once per stencil. Returns and errors as fsa_terrain_oldest;
 *  O(1). */
fsa_status fsa_terrain_oldest_memo(const fsa_terrain *t, fsa_terrain_memo *m, double x_m,
                                   double y_m, int64_t *stamp_us);

#ifdef __cplusplus
}
#endif

/* The rolling map (recentering, tiles, per-block ages, the variance layer):
 * its own header, included here so that every caller of terrain.h builds
 * as before. */
#include "fsa/terrain_map.h"

#endif /* FSA_TERRAIN_H */
