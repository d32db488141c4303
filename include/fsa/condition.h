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
 * window), SMALL (a feature narrower than the window found in the block: a
 * node's large and small (half-size 2) fits part by more than 5 SE of
 * their difference, Lepski's comparison of scales, or the block's nodes
 * do together: the sum of their squared standardised differences, as a
 * scaled chi-square, above a normal score of 5; every cell of the block
 * takes the small fit and its standard errors) or RAW (noise
 * declared but some cell left unfitted: its window met an unknown cell, or
 * FIT and SMALL cells meet; the triangle bound sum |w| sigma of the
 * bicubic's weights, valid for any mix of fitted and raw cells). A query
 * takes the worst state and sigma of the blocks its stencil can touch.
 * A path point's contacts' half-widths k SE enter the planes as the interval
 * box of fsa_surface_box (the analyzer's, fsa_options.bounds): the FSA then
 * holds for every terrain whose heights and curvatures lie within k SE of
 * the fit's.
 *
 * Not covered (docs/results.md §8.1): the bias of a feature too low for
 * the tests (under about 5 SE of the fits' difference at a node, 3 cm at
 * sigma 2 cm, and too small or narrow for the block's sum) is not in the
 * box (the slack of fsa_surface_box's sum, not a bound, holds such
 * features today: a tighter per-axis box is optimistic at some), and a seam between a tile and fits of earlier,
 * independent measurements (the interior SE is used there).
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
enum { FSA_COND_EXACT = 0, FSA_COND_FIT = 1, FSA_COND_SMALL = 2, FSA_COND_RAW = 3 };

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
 * from the codes of the blocks its stencil can touch (above). The
 * curvature's: that of a second difference over points step_m (m, >= 0)
 * apart along the line (the governor differentiates three poses; the
 * smaller spacing where they differ), from the tabulated 0.5, 1 and 2 cell
 * spacings, never above the pointwise second derivative's (the bound for
 * step_m below half a cell or 0). 0 and 0 where every block is EXACT.
 * @return FSA_OK; FSA_E_ARG for NULL or non-finite input. O(1).
 */
fsa_status fsa_cond_se(const fsa_terrain *t, const fsa_cond_code *codes, double x, double y,
                       double ux, double uy, double step_m, double *se_z_m, double *se_curv_m1);

/**
 * The interval box of one posed path point for k_conf standard errors
 * (fsa_surface_box with dz = k SE_z, dc = k SE_curv along the heading at
 * each contact, for poses step_m apart: fsa_cond_se). All zero where the
 * contacts' blocks are EXACT.
 * @return FSA_OK; FSA_E_ARG for NULL, a bad k_conf or step_m. O(1).
 */
fsa_status fsa_cond_bounds(const fsa_terrain *t, const fsa_cond_code *codes,
                           const fsa_vehicle *v, const fsa_path_point *pt, double step_m,
                           double k_conf, fsa_geom_bounds *out);

#ifdef __cplusplus
}
#endif

#endif /* FSA_CONDITION_H */
