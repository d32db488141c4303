/**
 * @file condition.h
 * @brief The governor's map conditioned when a tile arrives: noisy heights
 *        replaced in place by a local quadratic fit, and one byte of noise
 *        per stamp block, from which each contact gets its standard errors
 *        (docs/results.md §8.1; issue 12 items 3 and 5).
 *
 * A tile that declares its noise (per-cell variance, elevation_mapping /
 * grid_map's "variance" layer, or one sigma of the governor's config)
 * is written as usual (fsa_terrain_ingest), then each cell it wrote is
 * replaced by the height of a weighted least-squares quadratic
 * z + g.d + d^T H d / 2 over the (2R + 1)^2 cells around it (R =
 * FSA_GOV_COND_RADIUS, product Epanechnikov weights: the fixed-scale LPA of
 * fsa/surface.h, Cleveland & Loader 1996; its height is a fixed linear
 * combination f of the cells, exact for quadratics). The bicubic queries of
 * terrain.h then read the fitted heights, so a query costs what it did.
 * The map keeps no second layer (no memory for one on the Cortex-M7
 * budget): taps inside the tile read the tile, taps outside it the map as
 * it is (cells fitted from earlier tiles).
 *
 * Standard errors: a bicubic query of the fitted field is a fixed linear
 * combination of the raw cells (Catmull-Rom's 4x4 weights composed with f),
 * so for cells of noise sigma its height and second derivatives have a
 * standard error sigma times that combination's 2-norm; its largest value
 * over the position in the cell is tabulated per R (condition.c, checked by
 * test_condition against a Monte Carlo of the map itself). Each stamp block
 * keeps the largest sigma of the cells its fits read (6 bits, rounded up on
 * a 2^(1/4) scale through 0.02 m) and a state: EXACT (no noise declared:
 * no box, today's result bit for bit), FIT (every cell fitted with the full
 * window) or RAW (noise declared but some cell left unfitted: its window
 * met an unknown cell; the triangle bound sum |w| sigma of the bicubic's
 * weights, valid for any mix of fitted and raw cells). A query takes the
 * worst state and sigma of the blocks its stencil can touch.
 * A path point's contacts' half-widths k SE enter the planes as the interval
 * box of fsa_surface_box (the analyzer's, fsa_options.bounds): the FSA then
 * holds for every terrain whose heights and curvatures lie within k SE of
 * the fit's.
 *
 * Not covered (docs/results.md §8.1): the fit's bias (a feature narrower
 * than the window is flattened: the box holds the noise, not the
 * smoothing), and a seam between a tile and fits of earlier, independent
 * measurements (the interior SE is used there).
 */
#ifndef FSA_CONDITION_H
#define FSA_CONDITION_H

#include <stdint.h>
#include "fsa/config.h"
#include "fsa/fsa.h"
#include "fsa/path.h"
#include "fsa/terrain.h"
#include "fsa/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One stamp block's noise: bits 0-5 sigma code (0: none), bits 6-7 state. */
typedef uint8_t fsa_cond_code;

/** Block states (bits 6-7 of fsa_cond_code), in increasing uncertainty. */
enum { FSA_COND_EXACT = 0, FSA_COND_FIT = 1, FSA_COND_RAW = 2 };

/** Largest per-cell sigma a block can carry, m (code 63): a noisier cell is
 *  not terrain the governor can vouch for and is stored unknown. */
#define FSA_COND_SIGMA_MAX_M 1.0

/** sigma of code q (1..63), m: 0.02 * 2^((q - 40) / 4); 0 for q = 0. O(1). */
double fsa_cond_sigma(fsa_cond_code c);

/** The smallest code whose sigma is >= sigma_m (m, 0 .. FSA_COND_SIGMA_MAX_M),
 *  with state st. O(1). */
fsa_cond_code fsa_cond_encode(double sigma_m, int st);

/**
 * Ingest a tile (fsa_terrain_ingest) and condition what it wrote. codes:
 * one per stamp slot of t (t->nbx * t->nby, indexed as the blocks), updated
 * for every block the tile writes (replaced where the tile writes all of the
 * block's in-map cells, else combined with the old code by the worse
 * state and the larger sigma); a block whose code changes is marked changed
 * (fsa_terrain_blocks_unchanged). sigma_m (m, >= 0): the noise of tile cells
 * whose variance is NaN or absent; a cell of variance 0 and sigma 0 is
 * exact. A tile without any noise writes exactly what fsa_terrain_ingest
 * writes.
 * @return as fsa_terrain_ingest; FSA_E_ARG also for NULL codes (t needs
 *         stamps attached) or a bad sigma_m.
 * Cost: O(tile cells (2R + 1)^2) for a noisy tile.
 */
fsa_status fsa_cond_ingest(fsa_terrain *t, fsa_cond_code *codes, const fsa_tile *tile,
                           double sigma_m, int32_t *written);

/**
 * Standard errors at world (x, y) of the height (m) and of the curvature
 * along the unit horizontal direction (ux, uy) (1/m) of t's bicubic query,
 * from the codes of the blocks its stencil can touch (above). 0 and 0
 * where every one of them is EXACT.
 * @return FSA_OK; FSA_E_ARG for NULL or non-finite input. O(1).
 */
fsa_status fsa_cond_se(const fsa_terrain *t, const fsa_cond_code *codes, double x, double y,
                       double ux, double uy, double *se_z_m, double *se_curv_m1);

/**
 * The interval box of one posed path point for k_conf standard errors
 * (fsa_surface_box with dz = k SE_z, dc = k SE_curv along the heading at
 * each contact). All zero where the contacts' blocks are EXACT.
 * @return FSA_OK; FSA_E_ARG for NULL, a bad k_conf. O(1).
 */
fsa_status fsa_cond_bounds(const fsa_terrain *t, const fsa_cond_code *codes,
                           const fsa_vehicle *v, const fsa_path_point *pt, double k_conf,
                           fsa_geom_bounds *out);

#ifdef __cplusplus
}
#endif

#endif /* FSA_CONDITION_H */
