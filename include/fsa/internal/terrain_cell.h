/**
 * @file terrain_cell.h
 * @brief Internal to terrain.c and terrain_map.c (not installed API): the
 *        stored cell's encoding, the circular storage index, the lattice
 *        blocks' slots and the change record of one cell, which both the
 *        queries (terrain.c) and the rolling map (terrain_map.c) need.
 *
 * Moved unchanged out of terrain.c when the rolling map became a module of
 * its own; static inline so that each of the two units keeps its private
 * copy, as the one unit had.
 */
#ifndef FSA_INTERNAL_TERRAIN_CELL_H
#define FSA_INTERNAL_TERRAIN_CELL_H

#include <math.h>
#include <stdint.h>
#include "fsa/terrain.h"

/* ---- Cell encoding: float, or int16 millimetres (-DFSA_CELL_INT16) ---- */

#ifdef FSA_CELL_INT16
#define CELL_UNKNOWN INT16_MIN
#define CELL_STEP_M FSA_CELL_QUANTUM_M /* metres per stored unit */
static inline int known(fsa_cell c) { return c != CELL_UNKNOWN; }
static inline fsa_cell encode(const fsa_terrain *t, double z)
{
    double q = (z - t->z_ref_m) / FSA_CELL_QUANTUM_M;
    /* Out of range is unknown, never clipped to a wrong height. */
    return (isfinite(q) && q > (double)INT16_MIN + 0.5 && q < (double)INT16_MAX + 0.5)
               ? (fsa_cell)lround(q) : (fsa_cell)CELL_UNKNOWN;
}
#else
#define CELL_UNKNOWN ((fsa_cell)NAN)
#define CELL_STEP_M 1.0
static inline int known(fsa_cell c) { return !isnan(c); }
static inline fsa_cell encode(const fsa_terrain *t, double z)
{
    double d = z - t->z_ref_m;
    return (isfinite(d) && fabs(d) < 3e38) ? (fsa_cell)d : CELL_UNKNOWN;
}
#endif

/* Height of a stored cell, m; NaN if unknown. */
static inline double decode(const fsa_terrain *t, fsa_cell c)
{
    return known(c) ? t->z_ref_m + (double)c * CELL_STEP_M : NAN;
}

/* Storage coordinate of logical index k (0 <= k < n) under offset o. */
static inline int32_t wrap(int32_t k, int32_t o, int32_t n)
{
    int32_t s = k + o;
    return s >= n ? s - n : s;
}

/* Storage index of logical (i, j); both already range-checked. */
static inline int32_t storage_index(const fsa_terrain *t, int32_t i, int32_t j)
{
    return wrap(i, t->ox, t->nx) + t->nx * wrap(j, t->oy, t->ny);
}

/* Floor division and non-negative modulo for lattice indices. */
static inline int32_t floor_div(int32_t a, int32_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
static inline int32_t pos_mod(int32_t a, int32_t b) { int32_t r = a % b; return r < 0 ? r + b : r; }

static inline fsa_terrain_block *block_slot(const fsa_terrain *t, int32_t bx, int32_t by)
{
    return &t->blocks[pos_mod(bx, t->nbx) + t->nbx * pos_mod(by, t->nby)];
}

/* Note that logical cell (i, j) changed in the call numbered t->seq. */
static inline void mark_cell(fsa_terrain *t, int32_t i, int32_t j)
{
#if FSA_TERRAIN_CHANGES
    if (t->blocks != NULL) {
        block_slot(t, floor_div(t->gx0 + i, FSA_STAMP_BLOCK), floor_div(t->gy0 + j, FSA_STAMP_BLOCK))
            ->changed = t->seq;
    }
#else
    (void)t;
    (void)i;
    (void)j;
#endif
}

#endif /* FSA_INTERNAL_TERRAIN_CELL_H */
