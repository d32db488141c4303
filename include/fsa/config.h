/**
 * @file config.h
 * @brief Compile-time bounds of the fsa core.
 *
 * Every array the core touches is bounded by one of these macros. Override
 * any of them with -D on the compiler command line (the whole library and its
 * users must agree). Sizes in bytes of each struct are printed by fsa-bench.
 */
#ifndef FSA_CONFIG_H
#define FSA_CONFIG_H

/** Largest number of columns or rows a heightmap may have. Storage is the
 *  caller's (see fsa_terrain_init); this bounds indices and validation. */
#ifndef FSA_TERRAIN_MAX_DIM
#define FSA_TERRAIN_MAX_DIM 8192
#endif

/** Side, in cells, of the square blocks whose age the terrain tracks
 *  (1..8: one mask bit per cell in 64 bits). */
#ifndef FSA_STAMP_BLOCK
#define FSA_STAMP_BLOCK 8
#endif

/** Height quantum of the int16 cell build (-DFSA_CELL_INT16), m. */
#ifndef FSA_CELL_QUANTUM_M
#define FSA_CELL_QUANTUM_M 0.001
#endif

/** Vertices of the largest convex polygon the core builds. The per-point FSA
 *  is cut from a 4-sided box by at most 4 + 4 + 16 half-planes (docs/model.md
 *  §Half-planes), so 32 is never reached. */
#ifndef FSA_POLY_MAX_VERTS
#define FSA_POLY_MAX_VERTS 32
#endif

/** Half-planes one plane may produce: Fourier-Motzkin over 8 friction rows
 *  gives at most 4 x 4 = 16 pairs (yaw), plus rows with h = 0. */
#ifndef FSA_PLANE_MAX_HP
#define FSA_PLANE_MAX_HP 20
#endif

/** 1: the plane reduction tracks each row's weights of the equations of
 *  motion (3 doubles a row) so that it can hold for an interval box of the
 *  geometry (fsa_plane_bounds, noisy maps); 0 (the small build, for its
 *  64 KiB: 168 B of stack): a non-empty box is refused with
 *  FSA_E_CAPACITY, never ignored. */
#ifndef FSA_PLANE_BOUNDS
#define FSA_PLANE_BOUNDS 1
#endif

/** Iteration bound of the three-contact pose solve (docs/model.md §Pose). */
#ifndef FSA_POSE_MAX_ITER
#define FSA_POSE_MAX_ITER 50
#endif

#endif /* FSA_CONFIG_H */
