/* csv_clip: a raw half-plane problem (ports/file/fsa_constraints_csv.h,
 * rows a*sdd + b*sd^2 + c <= 0) to controllable sets with the core's public
 * calls: every point's polygon Omega_k = the box cut by its rows
 * (fsa_polygon_from_rows; the row-by-row clip, fsa_halfplane_make +
 * fsa_polygon_clip_all, as the baseline), then the backward pass
 * (fsa_reach_profile_arrays, x_end = 0). The work fsa-bench --constraints and its
 * constraints_vs_toppra cases time, and tools/bench/toppra_peer.cpp times
 * against TOPP-RA's backward pass: one piece of code, so both measure the
 * same calls of whatever the library is. Tool code (stdio-free, no heap:
 * the caller owns the polygons and the sets). */
#ifndef FSA_TOOLS_CSV_CLIP_H
#define FSA_TOOLS_CSV_CLIP_H

#include "fsa/polygon.h"
#include "fsa/reach.h"
#include "fsa_constraints_csv.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The box every point's polygon is cut from (docs/model.md §FSA: sdd_box plays no
 * role here: the file's half-planes are all there is). */
#define CSV_BOX_U 1e3   /* |sdd| <= 1000 m/s^2 */
#define CSV_BOX_X 1e4   /* sd^2 <= 10000 m^2/s^2 (sd <= 100 m/s) */
#define CSV_EPS 1e-9    /* the clips' on-line tolerance */

/* A problem's polygons as the pass reads them. */
typedef struct csv_window {
    const fsa_constraints *c;
    fsa_polygon *poly;    /* Omega_k, c->n_points of them */
    fsa_reach_input in;   /* callbacks into this window */
} csv_window;

/* w over problem c and caller storage poly[c->n_points]. */
void csv_window_init(csv_window *w, const fsa_constraints *c, fsa_polygon *poly);

/* Omega_k of every point: the box cut by the point's rows, all at once
 * (fsa_polygon_from_rows: the two envelopes of its rows, eps CSV_EPS; rows
 * past FSA_POLY_ROWS_MAX then clipped as csv_build_clips clips). A row
 * with (a, b) = 0 is c <= 0: with c > 0 nothing is feasible. Returns -1 - k
 * if point k's polygon would exceed FSA_POLY_MAX_VERTS, else 0. */
int csv_build(const csv_window *w);

/* The same polygons the way the core clipped them before (the baseline
 * fsa-bench times csv_build against): each row normalised by
 * fsa_halfplane_make, clipped a chunk at a time by fsa_polygon_clip_all.
 * The same sets within CSV_EPS per row, not the same bytes. */
int csv_build_clips(const csv_window *w);

/* The controllable sets K[0..n_points-1] of the polygons csv_build made:
 * fsa_reach_profile_arrays with x_end = 0 (the polygons read in place;
 * restarted before impassable points); *kept: points before the first
 * impassable one. */
fsa_status csv_pass(const csv_window *w, fsa_interval *K, int *kept);

/* The same sets straight from the rows, no polygon built
 * (fsa_reach_profile_rows: each K_k the x range of its rows and K_{k+1}'s
 * band, by Newton's steps on the envelopes' gap): within rounding of
 * csv_pass's after csv_build (fsa-bench checks). FSA_E_ARG where a point
 * has more than FSA_POLY_ROWS_MAX - 2 rows (then use csv_build +
 * csv_pass). */
fsa_status csv_pass_rows(const fsa_constraints *c, fsa_interval *K, int *kept);

/* The same through the callbacks (fsa_reach_profile, the governor's way):
 * the same sets bit for bit (fsa-bench checks). */
fsa_status csv_pass_callbacks(const csv_window *w, fsa_interval *K, int *kept);

#ifdef __cplusplus
}
#endif

#endif /* FSA_TOOLS_CSV_CLIP_H */
