/**
 * @file surface.h
 * @brief The terrain surface estimated from a noisy heightmap at the
 *        vehicle's scale, with its standard errors (docs/results.md "Noisy maps").
 *
 * A heightmap is a measurement: each cell is the terrain plus noise of a
 * declared variance (the tile's per-cell variance, elevation_mapping /
 * grid_map's "variance" layer, or one declared sigma). Differentiating it
 * twice (path curvature, the rate of the normals) multiplies the noise by
 * about 1/cell^2. Here each node gets a local polynomial approximation
 * (LPA): a weighted least-squares quadratic
 *     z(x0 + d) = z + g . d + d^T H d / 2
 * over a window of cells, so the fit itself gives height, gradient and
 * Hessian, each a fixed linear combination of the cells (its equivalent
 * kernel) with a standard error from the noise (Cleveland & Loader, "Smoothing
 * by local regression", 1996; Fan & Gijbels, "Local Polynomial Modelling",
 * 1996, ch. 3).
 *
 * Scale, per node: the window grows through a family of kernels and the
 * intersection of confidence intervals (ICI) rule keeps the largest one
 * whose interval [b - gamma se, b + gamma se] still meets those of all the
 * smaller ones, for the height and both slopes (Goldenshluger & Nemirovski,
 * "On spatial adaptive estimation of nonparametric regression", Math.
 * Methods Statist. 6, 1997; Katkovnik, "A new method for varying adaptive
 * bandwidth selection", IEEE Trans. SP 47(9), 1999; Katkovnik, Egiazarian &
 * Astola, "Local Approximation Techniques in Signal and Image Processing",
 * SPIE 2006, ch. 6). Bias grows with the window, noise shrinks: the rule
 * stops where bias starts to show above the noise.
 * Anisotropy: besides the square family, two families grow the window
 * along x only and along y only (the across-size held at 2 cells), so a
 * feature that varies in one direction (a bump or a bank across the path)
 * is averaged along its crest and not across it (a directional LPA-ICI in
 * the sense of Katkovnik, Foi, Egiazarian & Astola, "Directional varying
 * scale approximations for anisotropic signal processing", EUSIPCO 2004,
 * restricted to the grid axes so that every kernel is separable). Of the
 * ICI survivors of all families the node keeps the one whose curvature
 * standard error is smallest.
 *
 * Cost: kernels are products w(dx) w(dy) of Epanechnikov weights, so the
 * six weighted moments of a kernel come from one pass along x and one along
 * y: O((2 Rx + 1) * 3 + (2 Ry + 1) * 6) per node and kernel, 17 kernels
 * at most: the two kernels every family starts with are fitted once per
 * node, and a family's walk stops once none of its remaining kernels can
 * reach a smaller curvature SE than the node's best (a floor from the
 * node's own cell variance: exact, the result is the same bit for bit),
 * which on smooth ground skips both long families (hill-crater at 0.05 m,
 * sigma 2 cm: 0.51 x the full walk's time, about 3.9 s for its 0.96 M
 * nodes; docs/results.md "Noisy maps"). Done when
 * terrain arrives, over a rectangle of nodes, not per query; a query
 * blends the nodes within its reach (up to 17 x 17).
 *
 * Bias: ICI lets a window's bias reach about gamma standard errors of the
 * height and slopes before it stops; at a crest that is a curvature too
 * small (optimistic). Each node therefore also keeps a bias allowance,
 * |estimate - the next smaller surviving window's| per parameter (the
 * comparison of scales behind Lepski's method: Lepski, Mammen & Spokoiny,
 * Ann. Statist. 25(3), 1997), which the interval box adds to its k
 * standard errors (fsa_surface_bounds). With a smoothness class declared
 * (fsa_surface_bank_class: third derivatives at most M3) the allowance is
 * instead the exact Taylor bound of each fit's bias, and the window the one
 * with the smallest box k SE + bound of those ICI keeps.
 *
 * The standard errors are those of the fits at the nodes, for the declared
 * noise: where the variance changes within a window the largest one in it
 * is used (an upper bound: the kernel is fixed, sum w_n^2 s_n^2 <=
 * max s^2 sum w_n^2). Heights quantised in the int16 build add
 * quantum^2 / 12 to every variance.
 */
#ifndef FSA_SURFACE_H
#define FSA_SURFACE_H

#include <stdint.h>
#include "fsa/config.h"
#include "fsa/fsa.h"
#include "fsa/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

/* FSA_SURFACE_MAX_RADIUS (the largest kernel half-size): config.h. */
/** Kernels in the bank: the square family's 9 and 4 more per axis family. */
#define FSA_SURFACE_KERNELS 17
/** Families: square, long along x, long along y. */
#define FSA_SURFACE_FAMILIES 3
/** Kernels per family at most. */
#define FSA_SURFACE_FAMILY_MAX 9

/** Parameters of a node's fit, in this order. */
enum { FSA_SF_Z = 0, FSA_SF_GX, FSA_SF_GY, FSA_SF_HXX, FSA_SF_HXY, FSA_SF_HYY, FSA_SF_N };

/** The estimate at one node (a cell centre): fit parameters and standard
 *  errors. z is relative to the terrain's z_ref_m; NaN = no estimate. */
typedef struct fsa_surface_node {
    float p[FSA_SF_N];  /**< z (m), dz/dx, dz/dy (1), d2z/dx2, d2z/dxdy, d2z/dy2 (1/m) */
    float se[FSA_SF_N]; /**< their standard errors, same units */
    float bias[FSA_SF_N]; /**< bias allowance: |change| from the next smaller window that
                               survived ICI in the same family (Lepski), same units */
    float rho_hh;       /**< correlation of the d2z/dx2 and d2z/dy2 estimates (the kernel's;
                             d2z/dxdy is uncorrelated with both, the kernel being even) */
    float crit;         /**< selection criterion of the kernel used (1/m) */
    int8_t kernel;      /**< bank index of the kernel used, -1 none */
    int8_t reach;       /**< the kernel's smaller half-size, cells (its blend reach) */
} fsa_surface_node;

/** One separable kernel: half-sizes and its 6x6 inverse moment matrix. */
typedef struct fsa_surface_kernel {
    int32_t rx, ry;               /**< half-sizes, cells, 1..FSA_SURFACE_MAX_RADIUS */
    double minv[FSA_SF_N][FSA_SF_N]; /**< inverse of sum w x x^T (x = 1, dx, dy, dx^2/2, dx dy, dy^2/2) */
    double se_unit[FSA_SF_N];     /**< each parameter's standard error for unit noise (sigma = 1 m) */
    double rho_hh;                /**< correlation of the d2z/dx2 and d2z/dy2 estimates */
    double bias_unit[FSA_SF_N];   /**< each parameter's bias bound for a unit third-derivative
                                       rate (M3 = 1 1/m^2): sum_i |l_i| |p_i - p0|^3 / 6 over the
                                       estimator's weights l_i (fsa_surface_bank_class), m^3 x
                                       the parameter's units per metre of height */
} fsa_surface_kernel;

/** The kernels and the families they form (caller-owned, built once per
 *  cell size by fsa_surface_bank_init; read-only after). */
typedef struct fsa_surface_bank {
    double cell_m;   /**< the terrain's cell, m */
    double gamma;    /**< ICI threshold (confidence multiple of se), > 0 */
    double m3;       /**< declared third-derivative rate, 1/m^2; 0 = no class declared
                          (the data-driven bias allowance: fsa_surface_bank_class) */
    double k_conf;   /**< the box's SE multiple the window choice minimises with m3 > 0 */
    fsa_surface_kernel k[FSA_SURFACE_KERNELS];
    int8_t family[FSA_SURFACE_FAMILIES][FSA_SURFACE_FAMILY_MAX]; /**< bank indices, -1 ends */
} fsa_surface_bank;

/** The ICI threshold used unless told otherwise. Katkovnik (1999) uses
 *  1..3 for images. The choice is a trade, measured (scripts/noise-study.py,
 *  0.05 m cells, sigma 2 cm): at gamma 4 a node of flat noisy ground rarely
 *  stops early (with 9 scales and 3 parameters it makes about 100 interval
 *  comparisons; a pair of independent estimates parts by chance with
 *  P < 6e-5) and smooth hill-crater keeps a median cap ratio of 0.97, but
 *  a 5 cm bump of 0.23 m sigma is smoothed away (its DSM 20..48 %
 *  optimistic, test_surface); at 3 (P < 0.3 %) every random bump scene
 *  stays within 5 % of the noise-free minimum, at the price of the early
 *  stops on smooth ground (hill-crater median ratio about 0.72). Never
 *  optimistic comes first: 3. */
#define FSA_SURFACE_GAMMA_DEFAULT 3.0

/**
 * Build the kernels for cells of cell_m (m): square half-sizes 1, 2, 3, 5,
 * 8, 12, 16, 24, 32 cells; along x (and y) 4, 8, 16, 32 by 2 (each family
 * starts with the square 1 and 2). gamma: ICI threshold, > 0.
 * @return FSA_E_ARG for NULL, a non-positive cell or gamma. O(kernels * R).
 */
fsa_status fsa_surface_bank_init(fsa_surface_bank *b, double cell_m, double gamma);

/**
 * Declare a smoothness class (docs/results.md "A declared smoothness
 * class"): the terrain's third derivatives are bounded, |d^3 z / dl^3| <=
 * m3_per_m2 along every horizontal direction. By Taylor's theorem with
 * remainder along the segment from the node p0 to a cell p, z(p) = (the
 * terrain's quadratic at p0)(p) + R3(p), |R3(p)| <= m3 |p - p0|^3 / 6, so
 * every fit parameter (a linear estimator sum_i l_i z_i exact on
 * quadratics) has |bias| <= m3 sum_i |l_i| |p_i - p0|^3 / 6 = m3 bias_unit:
 * exact and non-asymptotic (a bound, not an estimate; no test can make it
 * honest without the class: Low, Ann. Statist. 25, 1997; Cai & Low, Ann.
 * Statist. 32, 2004). With m3 > 0 a node's bias allowance is this bound
 * carried to any point of its blend reach rho (the height's Taylor terms
 * of the parameters' bounds up to rho, plus m3 rho^3 / 6; the slopes' plus
 * m3 rho^2 / 2; each curvature's plus m3 rho: the third-derivative tensor's
 * norm is its largest directional value, Banach 1938), instead of Lepski's
 * comparison, and the node keeps, of the windows ICI keeps, the one whose
 * curvature box k_conf SE + bias bound is smallest (ICI stays as what
 * detects terrain outside the class). m3 = 0: no class, today's estimate
 * bit for bit. m3_per_m2 >= 0, k_conf >= 0, both finite.
 * @return FSA_OK; FSA_E_ARG for NULL or a bad value. O(1).
 */
fsa_status fsa_surface_bank_class(fsa_surface_bank *b, double m3_per_m2, double k_conf);

/** Distinct x half-sizes of the bank (one set of moment rows each). */
#define FSA_SURFACE_RX 10
/** Workspace of fsa_surface_estimate for a map nx cells wide and a block
 *  of nodes rows high, doubles: per x half-size three moment rows and a
 *  variance row for each map row the block reads, and two rows of cells. */
#define FSA_SURFACE_WORK_DOUBLES(nx, rows)                                                  \
    ((size_t)4 * FSA_SURFACE_RX * (size_t)(nx) * ((size_t)(rows) + 2 * FSA_SURFACE_MAX_RADIUS) + \
     (size_t)2 * (size_t)(nx))

/**
 * Estimate the nodes of logical columns i0..i1 and rows j0..j1 of t into
 * nodes (storage indexed as t's cells: nodes[storage index of (i, j)], at
 * least nx*ny of them), from t's heights and per-cell variances (t->var
 * where attached and not NaN, else sigma_m^2; sigma_m >= 0, m), plus the
 * int16 build's quantisation. A node whose smallest window leaves the map
 * or meets an unknown cell gets no estimate (z NaN, kernel -1). Rows are
 * done in blocks that fit the workspace (work_doubles >=
 * FSA_SURFACE_WORK_DOUBLES(nx, 1)).
 * @return FSA_OK; FSA_E_ARG for NULL, a bank of another cell size, a bad
 *         range or sigma; FSA_E_CAPACITY for too small a workspace.
 * Cost: see the file comment; no heap, stack 1.8 KiB on the Cortex-M7
 * (make cross: 1,648 B here + 200 B in the fit, 56 B more for the declared
 * class; 1.45 KiB before the shared
 * fits).
 */
fsa_status fsa_surface_estimate(const fsa_terrain *t, const fsa_surface_bank *b, double sigma_m,
                                int32_t i0, int32_t i1, int32_t j0, int32_t j1,
                                fsa_surface_node *nodes, double *work, size_t work_doubles);

/**
 * The surface at world (x, y) from the four nodes around it: their
 * quadratics blended with C1 weights s(f) = f^2 (3 - 2 f) per axis (a
 * partition of unity whose gradient vanishes at the nodes), so the height,
 * gradient and curvature are the fits' own at a node and vary smoothly
 * between (no second differencing of smoothed heights). Outputs may be
 * NULL. @return FSA_OK; FSA_E_UNKNOWN_TERRAIN off the nodes or next to one
 * without an estimate; FSA_E_ARG for NULL t or fit, non-finite x, y. O(1).
 */
fsa_status fsa_surface_height(const fsa_terrain *t, double x, double y, double *z,
                              double *dzdx, double *dzdy);

/** Standard errors at (x, y) along unit horizontal direction (ux, uy): the
 *  nodes' height SE, slope SE |ux| se_gx + |uy| se_gy (a bound) and the
 *  exact SE of the directional curvature ux^2 hxx + 2 ux uy hxy + uy^2 hyy,
 *  sqrt(ux^4 s_xx^2 + uy^4 s_yy^2 + 2 ux^2 uy^2 (rho s_xx s_yy + 2 s_xy^2))
 *  (the kernel is even in x and in y, so hxy is uncorrelated with hxx and
 *  hyy; rho is the kernel's hxx-hyy correlation: about 0.6 of the
 *  triangle bound ux^2 s_xx + 2|ux uy| s_xy + uy^2 s_yy on a diagonal
 *  heading, equal to it along a grid axis), blended with the weights of
 *  fsa_surface_height (the SE of a weighted sum is at most the weighted sum
 *  of the SEs). @return as fsa_surface_height. */
fsa_status fsa_surface_se(const fsa_terrain *t, double x, double y, double ux, double uy,
                          double *se_z_m, double *se_slope, double *se_curv_m1, double *bias_z_m,
                          double *bias_curv_m1);

/**
 * The interval box of one path point's geometry for a map known within
 * k_conf standard errors (docs/results.md "Noisy maps"), from the surface's SEs at
 * the pose's contacts along the heading: the contact plane's height at the
 * CG is (1 - a/L) z_F + (a/2L)(z_RL + z_RR), its pitch (z_F - z_R)/L and
 * roll (z_RL - z_RR)/T, so each half-width adds with those weights (a
 * bound, whatever the correlations):
 *   w_ss pitch = (c_F + (c_RL + c_RR)/2) / L,  w_ss roll = (c_RL + c_RR) / T,
 *   k_m1 = (1 - a/L) c_F + a/(2L) (c_RL + c_RR) + h max(w_ss),
 *   tilt = (z_F + (z_RL + z_RR)/2) / L + (z_RL + z_RR) / T,
 * c = k_conf SE + bias allowance of a contact's curvature along the
 * heading, z the same of its height; yaw 0 (the map does not move the
 * ground track). k_conf >= 0 (0 leaves the bias allowances).
 * @return FSA_OK; FSA_E_UNKNOWN_TERRAIN where a contact has no estimate;
 *         FSA_E_ARG for NULL, no surface attached, a bad k_conf. O(1).
 */
fsa_status fsa_surface_bounds(const fsa_terrain *t, const fsa_vehicle *v, const fsa_path_point *pt,
                              double k_conf, fsa_geom_bounds *out);

/** The interval box of fsa_surface_bounds from the contacts' half-widths
 *  already formed: dz_m[w] of each contact's height (m) and dc_m1[w] of its
 *  curvature along the heading (1/m), each >= 0 (the formulas of
 *  fsa_surface_bounds; what the governor's conditioned map, fsa/condition.h,
 *  uses with its own standard errors). v valid (not checked). O(1). */
void fsa_surface_box(const fsa_vehicle *v, const double dz_m[FSA_WHEELS],
                     const double dc_m1[FSA_WHEELS], fsa_geom_bounds *out);

/** Attach nodes to t: from then on t's height queries (fsa_terrain_height*,
 *  with or without a memo) answer from fsa_surface_height; NULL detaches. */
void fsa_surface_attach(fsa_terrain *t, const fsa_surface_node *nodes);

#ifdef __cplusplus
}
#endif

#endif /* FSA_SURFACE_H */
