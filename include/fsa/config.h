/**
 * @file config.h
 * @brief Compile-time bounds of the fsa core: every knob, its range, and the
 *        build signature that lets the library refuse a caller built with
 *        other knobs.
 *
 * Every array the core touches is bounded by one of these macros. Override
 * any of them with -D on the compiler command line, or put the overrides in
 * a header of your own and name it with
 * -DFSA_USER_CONFIG_HEADER='"my_fsa_config.h"' (read first, as libcanard's
 * and littlefs's user configs are). The library and every program using it
 * must agree: the installed fsa.pc carries the library build's -D flags, and
 * fsa_governor_init / fsa_terrain_init refuse a caller whose sizes or
 * FSA_BUILD_SIGNATURE differ from the library's with FSA_E_ABI (instead of
 * writing past the caller's struct). A knob out of its range stops the
 * compilation with #error. Sizes in bytes of each struct are printed by
 * fsa-bench.
 *
 * The other FSA_* macros of the headers are fixed constants (formats,
 * physics, tolerances), not knobs.
 */
#ifndef FSA_CONFIG_H
#define FSA_CONFIG_H

#include <stdint.h>
#include "fsa/status.h"
#include "fsa/version.h"

#ifdef FSA_USER_CONFIG_HEADER
#include FSA_USER_CONFIG_HEADER
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Terrain ------------------------------------------------------------ */

/** Largest number of columns or rows a heightmap may have, 4 .. 32768 (so
 *  that nx * ny fits an int32). Storage is the caller's (see
 *  fsa_terrain_init); this bounds indices and validation. */
#ifndef FSA_TERRAIN_MAX_DIM
#define FSA_TERRAIN_MAX_DIM 8192
#endif

/** Side, in cells, of the square blocks whose age the terrain tracks,
 *  1 .. 8 (one mask bit per cell in 64 bits). */
#ifndef FSA_STAMP_BLOCK
#define FSA_STAMP_BLOCK 8
#endif

/* FSA_CELL_INT16 (defined, no value): heights stored as int16 in steps of
 * FSA_CELL_QUANTUM_M (2 B a cell, the small build) instead of float. */

/** Height quantum of the int16 cell build (-DFSA_CELL_INT16), m, > 0 (not
 *  checkable by the preprocessor: a floating constant). */
#ifndef FSA_CELL_QUANTUM_M
#define FSA_CELL_QUANTUM_M 0.001
#endif

/* ---- Polygons, planes, pose --------------------------------------------- */

/** Vertices of the largest convex polygon the core builds, 4 .. 4096. The
 *  per-point FSA is cut from a 4-sided box by at most 4 + 4 + 16 half-planes
 *  (docs/model.md §Half-planes), so 32 is never reached; fewer give
 *  FSA_E_CAPACITY where a clip would exceed them. */
#ifndef FSA_POLY_MAX_VERTS
#define FSA_POLY_MAX_VERTS 32
#endif

/** Rows fsa_polygon_from_rows takes in one call, 1 .. 4096: its two
 *  envelopes keep a line, a breakpoint and a candidate per row on the
 *  stack (about 48 B a row). A point of the governor's planes has at most
 *  4 + 4 + 20. */
#ifndef FSA_POLY_ROWS_MAX
#define FSA_POLY_ROWS_MAX 64
#endif
#if FSA_POLY_ROWS_MAX < 1 || FSA_POLY_ROWS_MAX > 4096
#error "FSA_POLY_ROWS_MAX must be 1 .. 4096"
#endif

/** Half-planes one plane may produce, 1 .. 4096: Fourier-Motzkin over 8
 *  friction rows gives at most 4 x 4 = 16 pairs (yaw), plus rows with h = 0. */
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

/** Iteration bound of the three-contact pose solve (docs/model.md §Pose),
 *  1 .. 10000. */
#ifndef FSA_POSE_MAX_ITER
#define FSA_POSE_MAX_ITER 50
#endif

/* ---- Surface estimation (surface.h) ------------------------------------- */

/** Largest kernel half-size of the surface fit, cells (window 2R+1),
 *  32 .. 256 (the kernel bank's largest is 32). */
#ifndef FSA_SURFACE_MAX_RADIUS
#define FSA_SURFACE_MAX_RADIUS 32
#endif

/* ---- The exact model's LP (lp.h) ----------------------------------------- */

/** Most rows (equalities + inequalities) of an LP, 1 .. 64 (the exact 3-D
 *  FSA needs 6: exact3d.h). */
#ifndef FSA_LP_MAX_ROWS
#define FSA_LP_MAX_ROWS 12
#endif
/** Most structural variables of an LP, 1 .. 256. The exact 3-D FSA needs
 *  2 + 4 contacts x 8 pyramid edges = 34. */
#ifndef FSA_LP_MAX_VARS
#define FSA_LP_MAX_VARS 40
#endif

/* ---- The governor (governor.h, window.h) -------------------------------- */

/** Most window points (compile-time bound of every window buffer),
 *  3 .. 65536. */
#ifndef FSA_WINDOW_MAX_POINTS
#define FSA_WINDOW_MAX_POINTS 1024
#endif
/** Largest map side, cells (storage inside fsa_governor),
 *  4 .. FSA_TERRAIN_MAX_DIM. */
#ifndef FSA_GOV_MAP_DIM
#define FSA_GOV_MAP_DIM 256
#endif
/** Most vertices of a planned path, 2 .. 65536. */
#ifndef FSA_GOV_PLAN_MAX_VERTICES
#define FSA_GOV_PLAN_MAX_VERTICES 64
#endif
/** A plan the vehicle has left is dropped (fsa_governor_update): its CG
 *  farther than this from the plan's nearest point, m, or heading more
 *  than 90 deg from the plan's there. The window's FSAs are posed on the
 *  plan; a vehicle 1 m beside it stands on other terrain (more than a
 *  wheel's width, less than the path trackers' 0.45 m corner cutting
 *  twice over: docs/results.md 9.8). */
#ifndef FSA_GOV_PLAN_MAX_OFFSET_M
#define FSA_GOV_PLAN_MAX_OFFSET_M 1.0
#endif
/** Vertices kept of each window point's FSA (inner approximation beyond),
 *  3 .. min(FSA_POLY_MAX_VERTS, 127): fsa_polygon_reduce keeps at least a
 *  triangle, and the count is stored in an int8. */
#ifndef FSA_GOV_POLY_VERTS
#define FSA_GOV_POLY_VERTS 16
#endif
/** 1: the governor carries the exact model's workspace (fsa_x3_work, about
 *  8.9 KiB) and accepts vehicles with model EXACT3D; 0 (the small build):
 *  such a configuration is refused with FSA_E_CAPACITY. */
#ifndef FSA_GOV_EXACT3D
#define FSA_GOV_EXACT3D 1
#endif
/** 1: each stamp block also records the last call that changed one of its
 *  cells (fsa_terrain_blocks_unchanged can then tell a cache its cells are
 *  the same); 0 (the small build, whose governor keeps no cache): 8 bytes
 *  less per block, and fsa_terrain_blocks_unchanged answers for the stamps
 *  only, as if seq were the map's. */
#ifndef FSA_TERRAIN_CHANGES
#define FSA_TERRAIN_CHANGES 1
#endif
/** 1: the governor keeps each lattice node's FSA with the terrain blocks
 *  its poses read and, with a planned path, evaluates per update only the
 *  nodes new to the window or whose terrain changed (the results are those
 *  of a full evaluation, bit for bit: fsa_governor_invalidate); 0 (the
 *  small build, for its 64 KiB): every update evaluates every point. */
#ifndef FSA_GOV_INCREMENTAL
#define FSA_GOV_INCREMENTAL 1
#endif

/** 1: the governor can make its FSAs hold-robust (fsa_governor_config
 *  .hold_us > 0: each point's polygon cut to the sdd that, held constant,
 *  stays inside every FSA it reaches over the hold, docs/model.md
 *  §Hold-robust FSA); 0 (the small build, whose 12 spare bytes of its
 *  64 KiB would not take the key and the scratch polygon): the key is
 *  absent. */
#ifndef FSA_GOV_HOLD_ROBUST
#define FSA_GOV_HOLD_ROBUST 1
#endif

/* Nodes per pose chain of the governor's plan lattice (governor.c,
 * chain_start): the first node of each chain is posed cold, the others
 * warm from the nodes before them, so a node's pose is a function of its
 * lattice index and its chain's terrain. 1: every node cold. On the
 * bundled drive (0.25 m lattice over a noisy map) a warm start saves
 * little (14 height queries a pose instead of 15.6), while the window's
 * first nodes and every new one re-pose their chain: chains of 2 / 4 / 8
 * cost the incremental update +9 / +25 / +50 % of its instructions and
 * the full one -1 ... +2 %, so the default is 1. The arc window (nothing
 * kept) is one warm chain whatever this is. */
#ifndef FSA_GOV_POSE_CHAIN
#define FSA_GOV_POSE_CHAIN 1
#endif

/** 1: the governor conditions each tile with a declared noise (its
 *  per-cell variance, or fsa_governor_config.terrain_sigma_m) when it
 *  arrives: the heights are replaced in place by a local quadratic fit
 *  (fsa/condition.h) and each stamp block keeps one byte of its noise
 *  (1 B a block), whose standard errors enter the planes as the interval
 *  box of fsa_options.bounds (k = terrain_confidence_k); 0 (the default
 *  where FSA_PLANE_BOUNDS is 0: the small build): tiles' variances are
 *  validated and dropped, as before. Needs FSA_PLANE_BOUNDS. */
#ifndef FSA_GOV_CONDITION
#define FSA_GOV_CONDITION FSA_PLANE_BOUNDS
#endif
/** Half-size, cells, of the conditioning fit's window (2R + 1 cells a
 *  side), 1 .. 16 (docs/results.md §8.1: 4, 2.25 m at 0.25 m cells, measured best of 4 .. 8). */
#ifndef FSA_GOV_COND_RADIUS
#define FSA_GOV_COND_RADIUS 4
#endif

/* ---- Range checks ------------------------------------------------------- */

#if FSA_TERRAIN_MAX_DIM < 4 || FSA_TERRAIN_MAX_DIM > 32768
#error "FSA_TERRAIN_MAX_DIM must be 4 .. 32768"
#endif
#if FSA_STAMP_BLOCK < 1 || FSA_STAMP_BLOCK > 8
#error "FSA_STAMP_BLOCK must be 1 .. 8 (one mask bit per cell)"
#endif
#if FSA_POLY_MAX_VERTS < 4 || FSA_POLY_MAX_VERTS > 4096
#error "FSA_POLY_MAX_VERTS must be 4 .. 4096"
#endif
#if FSA_PLANE_MAX_HP < 1 || FSA_PLANE_MAX_HP > 4096
#error "FSA_PLANE_MAX_HP must be 1 .. 4096"
#endif
#if FSA_PLANE_BOUNDS != 0 && FSA_PLANE_BOUNDS != 1
#error "FSA_PLANE_BOUNDS must be 0 or 1"
#endif
#if FSA_POSE_MAX_ITER < 1 || FSA_POSE_MAX_ITER > 10000
#error "FSA_POSE_MAX_ITER must be 1 .. 10000"
#endif
#if FSA_SURFACE_MAX_RADIUS < 32 || FSA_SURFACE_MAX_RADIUS > 256
#error "FSA_SURFACE_MAX_RADIUS must be 32 .. 256 (the bank's largest kernel: surface.c)"
#endif
#if FSA_LP_MAX_ROWS < 1 || FSA_LP_MAX_ROWS > 64
#error "FSA_LP_MAX_ROWS must be 1 .. 64"
#endif
#if FSA_LP_MAX_VARS < 1 || FSA_LP_MAX_VARS > 256
#error "FSA_LP_MAX_VARS must be 1 .. 256"
#endif
#if FSA_WINDOW_MAX_POINTS < 3 || FSA_WINDOW_MAX_POINTS > 65536
#error "FSA_WINDOW_MAX_POINTS must be 3 .. 65536"
#endif
#if FSA_GOV_MAP_DIM < 4 || FSA_GOV_MAP_DIM > FSA_TERRAIN_MAX_DIM
#error "FSA_GOV_MAP_DIM must be 4 .. FSA_TERRAIN_MAX_DIM"
#endif
#if FSA_GOV_PLAN_MAX_VERTICES < 2 || FSA_GOV_PLAN_MAX_VERTICES > 65536
#error "FSA_GOV_PLAN_MAX_VERTICES must be 2 .. 65536"
#endif
#if FSA_GOV_POLY_VERTS < 3 || FSA_GOV_POLY_VERTS > 127 || FSA_GOV_POLY_VERTS > FSA_POLY_MAX_VERTS
#error "FSA_GOV_POLY_VERTS must be 3 .. min(FSA_POLY_MAX_VERTS, 127)"
#endif
#if FSA_GOV_EXACT3D != 0 && FSA_GOV_EXACT3D != 1
#error "FSA_GOV_EXACT3D must be 0 or 1"
#endif
#if FSA_TERRAIN_CHANGES != 0 && FSA_TERRAIN_CHANGES != 1
#error "FSA_TERRAIN_CHANGES must be 0 or 1"
#endif
#if FSA_GOV_POSE_CHAIN < 1 || FSA_GOV_POSE_CHAIN > 64
#error "FSA_GOV_POSE_CHAIN must be 1 .. 64"
#endif
#if FSA_GOV_INCREMENTAL != 0 && FSA_GOV_INCREMENTAL != 1
#error "FSA_GOV_INCREMENTAL must be 0 or 1"
#endif
#if FSA_GOV_CONDITION != 0 && FSA_GOV_CONDITION != 1
#error "FSA_GOV_CONDITION must be 0 or 1"
#endif
#if FSA_GOV_CONDITION && !FSA_PLANE_BOUNDS
#error "FSA_GOV_CONDITION needs FSA_PLANE_BOUNDS (the planes' interval box)"
#endif
#if FSA_GOV_COND_RADIUS < 1 || FSA_GOV_COND_RADIUS > 16
#error "FSA_GOV_COND_RADIUS must be 1 .. 16"
#endif
#if FSA_GOV_HOLD_ROBUST != 0 && FSA_GOV_HOLD_ROBUST != 1
#error "FSA_GOV_HOLD_ROBUST must be 0 or 1"
#endif
#if FSA_GOV_INCREMENTAL && !FSA_TERRAIN_CHANGES
#error "FSA_GOV_INCREMENTAL needs FSA_TERRAIN_CHANGES (the map's record of changed blocks)"
#endif

/* ---- Build signature ---------------------------------------------------- */

#ifdef FSA_CELL_INT16
#define FSA_CELL_INT16_ON 1u
#else
#define FSA_CELL_INT16_ON 0u
#endif

/* One FNV-1a step over a knob's value (32 bits). */
#define FSA_SIG_MIX_(h, v) ((((h) ^ (uint32_t)(v)) * 16777619u) & 0xFFFFFFFFu)

/** A 32-bit hash of the version and every knob above: equal in the library
 *  and a caller exactly when both were built with the same configuration
 *  (up to a hash collision; the struct sizes are compared as well). */
#define FSA_SIG_0_ 2166136261u
#define FSA_SIG_1_ FSA_SIG_MIX_(FSA_SIG_0_, FSA_VERSION_MAJOR)
#define FSA_SIG_2_ FSA_SIG_MIX_(FSA_SIG_1_, FSA_VERSION_MINOR)
#define FSA_SIG_3_ FSA_SIG_MIX_(FSA_SIG_2_, FSA_VERSION_PATCH)
#define FSA_SIG_4_ FSA_SIG_MIX_(FSA_SIG_3_, FSA_TERRAIN_MAX_DIM)
#define FSA_SIG_5_ FSA_SIG_MIX_(FSA_SIG_4_, FSA_STAMP_BLOCK)
#define FSA_SIG_6_ FSA_SIG_MIX_(FSA_SIG_5_, FSA_CELL_INT16_ON)
#define FSA_SIG_7_ FSA_SIG_MIX_(FSA_SIG_6_, FSA_CELL_QUANTUM_M * 1e9) /* in nm, truncated */
#define FSA_SIG_8_ FSA_SIG_MIX_(FSA_SIG_7_, FSA_POLY_MAX_VERTS)
#define FSA_SIG_9_ FSA_SIG_MIX_(FSA_SIG_8_, FSA_PLANE_MAX_HP)
#define FSA_SIG_10_ FSA_SIG_MIX_(FSA_SIG_9_, FSA_POSE_MAX_ITER)
#define FSA_SIG_11_ FSA_SIG_MIX_(FSA_SIG_10_, FSA_LP_MAX_ROWS)
#define FSA_SIG_12_ FSA_SIG_MIX_(FSA_SIG_11_, FSA_LP_MAX_VARS)
#define FSA_SIG_13_ FSA_SIG_MIX_(FSA_SIG_12_, FSA_WINDOW_MAX_POINTS)
#define FSA_SIG_14_ FSA_SIG_MIX_(FSA_SIG_13_, FSA_GOV_MAP_DIM)
#define FSA_SIG_15_ FSA_SIG_MIX_(FSA_SIG_14_, FSA_GOV_PLAN_MAX_VERTICES)
#define FSA_SIG_16_ FSA_SIG_MIX_(FSA_SIG_15_, FSA_GOV_POLY_VERTS)
#define FSA_SIG_17_ FSA_SIG_MIX_(FSA_SIG_16_, FSA_GOV_EXACT3D)
#define FSA_SIG_18_ FSA_SIG_MIX_(FSA_SIG_17_, FSA_PLANE_BOUNDS)
#define FSA_SIG_19_ FSA_SIG_MIX_(FSA_SIG_18_, FSA_SURFACE_MAX_RADIUS)
#define FSA_SIG_20_ FSA_SIG_MIX_(FSA_SIG_19_, FSA_TERRAIN_CHANGES)
#define FSA_SIG_21_ FSA_SIG_MIX_(FSA_SIG_20_, FSA_GOV_INCREMENTAL)
#define FSA_SIG_22_ FSA_SIG_MIX_(FSA_SIG_21_, FSA_GOV_CONDITION)
#define FSA_SIG_23_ FSA_SIG_MIX_(FSA_SIG_22_, FSA_GOV_COND_RADIUS)
#define FSA_SIG_24_ FSA_SIG_MIX_(FSA_SIG_23_, FSA_GOV_POSE_CHAIN)
#define FSA_SIG_25_ FSA_SIG_MIX_(FSA_SIG_24_, FSA_GOV_HOLD_ROBUST)
#define FSA_BUILD_SIGNATURE FSA_SIG_25_

/** The library's own FSA_BUILD_SIGNATURE (as it was compiled). O(1). */
uint32_t fsa_build_signature(void);

/** FSA_OK if signature is the library's (a caller passes its
 *  FSA_BUILD_SIGNATURE), FSA_E_ABI otherwise. O(1). */
fsa_status fsa_build_check(uint32_t signature);

#ifdef __cplusplus
}
#endif

#endif /* FSA_CONFIG_H */
