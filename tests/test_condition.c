/* The governor's conditioned map (fsa/condition.h): exact data unchanged
 * bit for bit, the standard errors covering a known quadratic's heights and
 * curvatures at about the nominal rate, and the governor's caps on noisy
 * tiles against the same scene noise-free. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fsa/condition.h"
#include "fsa/governor.h"

#define N 64
#define CELL 0.25

static fsa_cell cells_a[N * N], cells_b[N * N];
static fsa_terrain_block blocks_a[FSA_TERRAIN_STAMP_SLOTS(N, N)], blocks_b[FSA_TERRAIN_STAMP_SLOTS(N, N)];
static fsa_cond_code codes[FSA_TERRAIN_STAMP_SLOTS(N, N)];
static float th[N * N], tv[N * N];

/* A seeded standard normal (xorshift + Box-Muller): the test's own noise. */
static double gauss(uint64_t *s)
{
    double u1, u2;
    *s ^= *s << 13; *s ^= *s >> 7; *s ^= *s << 17;
    u1 = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
    *s ^= *s << 13; *s ^= *s >> 7; *s ^= *s << 17;
    u2 = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

static void terrain(fsa_terrain *t, fsa_cell *c, fsa_terrain_block *b)
{
    assert_int_equal(fsa_terrain_init(t, c, N * N, N, N, CELL, 0.0, 0.0), FSA_OK);
    assert_int_equal(fsa_terrain_attach_stamps(t, b, FSA_TERRAIN_STAMP_SLOTS(N, N)), FSA_OK);
}

static fsa_tile tile_of(const float *var)
{
    fsa_tile tl;
    memset(&tl, 0, sizeof tl);
    tl.nx = tl.ny = N;
    tl.cell_m = CELL;
    tl.stamp_us = 1000;
    tl.h = th;
    tl.var = var;
    return tl;
}

/* No noise declared (no variance, NaN variances, or zeros; sigma 0): the
 * map holds exactly what fsa_terrain_ingest writes and every code is 0. */
static void test_no_noise_identical(void **state)
{
    fsa_terrain a, b;
    uint64_t s = 7;
    int k, pass;
    (void)state;
    for (k = 0; k < N * N; ++k) {
        th[k] = (float)(0.3 * gauss(&s));
    }
    for (pass = 0; pass < 3; ++pass) {
        fsa_tile tl;
        for (k = 0; k < N * N; ++k) {
            tv[k] = pass == 1 ? NAN : 0.0f;
        }
        tl = tile_of(pass == 0 ? NULL : tv);
        terrain(&a, cells_a, blocks_a);
        terrain(&b, cells_b, blocks_b);
        memset(codes, 0, sizeof codes);
        assert_int_equal(fsa_terrain_ingest(&a, &tl, NULL), FSA_OK);
        assert_int_equal(fsa_cond_ingest(&b, codes, &tl, 0.0, NULL), FSA_OK);
        assert_memory_equal(cells_a, cells_b, sizeof cells_a);
        for (k = 0; k < FSA_TERRAIN_STAMP_SLOTS(N, N); ++k) {
            assert_int_equal(codes[k], 0);
        }
    }
}

/* The code's sigma is never below what it encodes, and at most 2^(1/4)
 * above (0.02 m is exact). */
static void test_sigma_code(void **state)
{
    int e;
    (void)state;
    assert_true(fabs(fsa_cond_sigma(fsa_cond_encode(0.02, FSA_COND_FIT)) - 0.02) < 1e-12);
    assert_int_equal(fsa_cond_encode(0.0, FSA_COND_EXACT), 0);
    for (e = 0; e <= 136; ++e) {
        double sg = 1e-4 * pow(1.07, e), q = fsa_cond_sigma(fsa_cond_encode(sg, FSA_COND_FIT));
        assert_true(q >= sg && q <= sg * 1.1893);
    }
}

static double quad(double x, double y) { return 0.05 * x * x - 0.03 * x * y + 0.08 * y * y + 0.1 * x; }
/* its second derivative along (ux, uy) */
static double quad_curv(double ux, double uy) { return 0.1 * ux * ux - 0.06 * ux * uy + 0.16 * uy * uy; }

/* A quadratic surface under declared noise (sigma 2 cm on 0.25 m cells):
 * the fit is exact for quadratics, so the conditioned map's errors are the
 * noise's alone, and the +-2 SE intervals of the height and of the
 * directional curvature (from the bicubic's heights by central differences
 * within a cell) must hold the truth at about 95 % or more, and not be
 * wildly conservative (RMS error over SE at least 0.25). */
static void test_quadratic_coverage(void **state)
{
    const double sigma = 0.02;
    int seed, in_z = 0, in_c = 0, in_f = 0, n = 0;
    double ssz = 0.0, ssc = 0.0, sez = 0.0, sec = 0.0, ssf = 0.0, sef = 0.0;
    (void)state;
    for (seed = 1; seed <= 40; ++seed) {
        fsa_terrain t;
        fsa_tile tl;
        uint64_t s = 1000u + (uint64_t)seed, r = 77u * (uint64_t)seed;
        int k, p;
        terrain(&t, cells_a, blocks_a);
        memset(codes, 0, sizeof codes);
        for (k = 0; k < N * N; ++k) {
            double x = (double)(k % N) * CELL, y = (double)(k / N) * CELL;
            th[k] = (float)(quad(x, y) + sigma * gauss(&s));
            tv[k] = (float)(sigma * sigma);
        }
        tl = tile_of(tv);
        assert_int_equal(fsa_cond_ingest(&t, codes, &tl, 0.0, NULL), FSA_OK);
        for (p = 0; p < 12; ++p) {
            /* interior points, 0.2 .. 0.8 of a cell in, away from the map's
             * edge by two blocks: the edge block is RAW, its SE the triangle bound) */
            double lo = 2.0 * FSA_STAMP_BLOCK * CELL, span = (N - 1) * CELL - 2.0 * lo;
            double x = lo + span * (0.5 + 0.5 * tanh(gauss(&r))), y = lo + span * (0.5 + 0.5 * tanh(gauss(&r)));
            double ang = 6.283185307179586 * (0.5 + gauss(&r) / 8.0), ux = cos(ang), uy = sin(ang);
            double d = 0.01, z, zp, zm, se_z, se_c, c;
            x = (floor(x / CELL) + 0.5) * CELL + 0.3 * CELL * tanh(gauss(&r));
            y = (floor(y / CELL) + 0.5) * CELL + 0.3 * CELL * tanh(gauss(&r));
            assert_int_equal(fsa_terrain_height(&t, x, y, &z, NULL, NULL), FSA_OK);
            assert_int_equal(fsa_terrain_height(&t, x + d * ux, y + d * uy, &zp, NULL, NULL), FSA_OK);
            assert_int_equal(fsa_terrain_height(&t, x - d * ux, y - d * uy, &zm, NULL, NULL), FSA_OK);
            assert_int_equal(fsa_cond_se(&t, codes, x, y, ux, uy, 0.0, &se_z, &se_c), FSA_OK);
            assert_true(se_z > 0.0 && se_c > 0.0);
            c = (zp - 2.0 * z + zm) / (d * d);
            {
                /* the governor's second difference over poses one cell apart */
                double zf, zb, se_f, cf;
                assert_int_equal(fsa_terrain_height(&t, x + CELL * ux, y + CELL * uy, &zf, NULL, NULL), FSA_OK);
                assert_int_equal(fsa_terrain_height(&t, x - CELL * ux, y - CELL * uy, &zb, NULL, NULL), FSA_OK);
                assert_int_equal(fsa_cond_se(&t, codes, x, y, ux, uy, CELL, &se_z, &se_f), FSA_OK);
                assert_true(se_f > 0.0 && se_f <= se_c);
                cf = (zf - 2.0 * z + zb) / (CELL * CELL);
                in_f += fabs(cf - quad_curv(ux, uy)) <= 2.0 * se_f;
                ssf += (cf - quad_curv(ux, uy)) * (cf - quad_curv(ux, uy));
                sef += se_f * se_f;
            }
            in_z += fabs(z - quad(x, y)) <= 2.0 * se_z;
            in_c += fabs(c - quad_curv(ux, uy)) <= 2.0 * se_c;
            ssz += (z - quad(x, y)) * (z - quad(x, y));
            ssc += (c - quad_curv(ux, uy)) * (c - quad_curv(ux, uy));
            sez += se_z * se_z;
            sec += se_c * se_c;
            n++;
        }
    }
    print_message("coverage +-2 SE: height %d / %d, curvature %d / %d, second difference %d / %d; "
                  "RMS/SE height %.3f, curvature %.3f, second difference %.3f\n",
                  in_z, n, in_c, n, in_f, n, sqrt(ssz / sez), sqrt(ssc / sec), sqrt(ssf / sef));
    assert_true(in_f >= (int)(0.93 * n));
    assert_true(sqrt(ssf / sef) >= 0.4 && sqrt(ssf / sef) <= 1.0);
    assert_true(in_z >= (int)(0.93 * n));
    assert_true(in_c >= (int)(0.93 * n));
    assert_true(sqrt(ssz / sez) >= 0.25 && sqrt(ssz / sez) <= 1.0);
    assert_true(sqrt(ssc / sec) >= 0.25 && sqrt(ssc / sec) <= 1.0);
}

/* Tile 1 of the mixed-stencil tests, into a fresh t (codes[] cleared):
 * flat ground of noise sigma (deviates from *s into th[]), unknown beyond
 * x = 42 cells, so that the frontier cuts the large windows of block 4
 * (cells 32..39, SMALL) but not block 3's (FIT). */
static void ingest_frontier_tile(fsa_terrain *t, double sigma, uint64_t *s)
{
    fsa_tile tl;
    int k;
    terrain(t, cells_a, blocks_a);
    memset(codes, 0, sizeof codes);
    for (k = 0; k < N * N; ++k) {
        th[k] = k % N > 42 ? NAN : (float)(sigma * gauss(s));
        tv[k] = (float)(sigma * sigma);
    }
    tl = tile_of(tv);
    assert_int_equal(fsa_cond_ingest(t, codes, &tl, 0.0, NULL), FSA_OK);
}

/* Flat ground's one-cell second difference along x against its SE. */
typedef struct sd_coverage {
    int in, n;          /* |second difference| <= 2 SE, of n queries */
    double ss, se2;     /* sums of its squares and of the SE's squares */
    double lo_se, hi_se; /* the SE's range, 1/m */
} sd_coverage;

static void sd_sample(const fsa_terrain *t, double x, double y, sd_coverage *c)
{
    double z, zf, zb, se_z, se_f, cf;
    assert_int_equal(fsa_terrain_height(t, x, y, &z, NULL, NULL), FSA_OK);
    assert_int_equal(fsa_terrain_height(t, x + CELL, y, &zf, NULL, NULL), FSA_OK);
    assert_int_equal(fsa_terrain_height(t, x - CELL, y, &zb, NULL, NULL), FSA_OK);
    assert_int_equal(fsa_cond_se(t, codes, x, y, 1.0, 0.0, CELL, &se_z, &se_f), FSA_OK);
    cf = (zf - 2.0 * z + zb) / (CELL * CELL);
    c->in += fabs(cf) <= 2.0 * se_f;
    c->ss += cf * cf;
    c->se2 += se_f * se_f;
    c->lo_se = se_f < c->lo_se ? se_f : c->lo_se;
    c->hi_se = se_f > c->hi_se ? se_f : c->hi_se;
    c->n++;
}

/* Where a block of the large fit meets one of the small fit (here: the
 * sensor's frontier cuts the large windows of block 4 (cells 32..39) but
 * not the small ones; NaN beyond x = 42 cells), a query's stencil mixes
 * the two kernels and its SE is computed exactly for the mix (far below
 * the triangle bound), and +-2 SE covers flat noisy ground's second
 * difference at about the nominal rate (RMS/SE near 1). */
static void test_mixed_stencil_coverage(void **state)
{
    const double sigma = 0.02;
    sd_coverage c = {0, 0, 0.0, 0.0, INFINITY, 0.0};
    int seed;
    (void)state;
    for (seed = 1; seed <= 60; ++seed) {
        fsa_terrain t;
        uint64_t s = 5000u + (uint64_t)seed, r = 91u * (uint64_t)seed;
        int p;
        ingest_frontier_tile(&t, sigma, &s);
        for (p = 0; p < 8; ++p) {
            /* x about the FIT / SMALL block boundary nearest the frontier
             * (the frontier cuts large windows from cell 43 - R on: block 4
             * (cells 32..39) is SMALL, block 3 FIT), y in the interior */
            double x = (31.2 + 1.6 * (0.5 + 0.5 * tanh(gauss(&r)))) * CELL;
            double y = (16.0 + 32.0 * (0.5 + 0.5 * tanh(gauss(&r)))) * CELL;
            sd_sample(&t, x, y, &c);
        }
    }
    print_message("mixed stencils: +-2 SE covers %d / %d, RMS/SE %.3f, SE %.4f .. %.4f 1/m\n", c.in,
                  c.n, sqrt(c.ss / c.se2), c.lo_se, c.hi_se);
    assert_true(c.in >= (int)(0.93 * c.n));
    assert_true(sqrt(c.ss / c.se2) >= 0.4 && sqrt(c.ss / c.se2) <= 1.0);
    /* the mix's own SE, far below the triangle bound (15 sigma / cell^2 =
     * 4.8 1/m) that a RAW stencil takes */
    assert_true(c.hi_se < 0.5);
}

/* A later tile that rewrites only part of a SMALL block (the bundled
 * drive's tiles overlap by a few cells: docs/results.md §8.2). Tile 1 as
 * in test_mixed_stencil_coverage (NaN beyond x = 42 cells: block 4, cells
 * 32..39, SMALL, block 3 FIT); tile 2 the same cells (one deviate per
 * cell, a fused map) over x <= 35 only, whose nodes' large windows are
 * complete (they read the map beyond the tile). Block 4 then holds
 * 2-cell fits and, unless its new nodes take the small fit too, large
 * ones: a mix within one block that only the triangle bound covers (15
 * sigma / cell^2 for a second difference, 4.8 1/m here, where SMALL's own
 * SE is 0.13 1/m). The SE of queries in the rewritten part covers flat
 * ground's second difference at about the nominal rate, RMS/SE near 1. */
static void test_partial_rewrite_of_small(void **state)
{
    const double sigma = 0.02;
    static float th2[36 * N], tv2[36 * N];
    sd_coverage c = {0, 0, 0.0, 0.0, INFINITY, 0.0};
    int seed;
    (void)state;
    for (seed = 1; seed <= 60; ++seed) {
        fsa_terrain t;
        fsa_tile t2;
        uint64_t s = 7000u + (uint64_t)seed, r = 37u * (uint64_t)seed;
        int k, p;
        ingest_frontier_tile(&t, sigma, &s);
        for (k = 0; k < 36 * N; ++k) {
            th2[k] = th[k % 36 + N * (k / 36)];
            tv2[k] = tv[k % 36 + N * (k / 36)];
        }
        t2 = tile_of(tv2);
        t2.nx = 36;
        t2.h = th2;
        t2.stamp_us = 2000;
        assert_int_equal(fsa_cond_ingest(&t, codes, &t2, 0.0, NULL), FSA_OK);
        for (p = 0; p < 8; ++p) {
            /* x in block 4's rewritten cells 32..35, y in the interior */
            double x = (32.1 + 2.8 * (0.5 + 0.5 * tanh(gauss(&r)))) * CELL;
            double y = (16.0 + 32.0 * (0.5 + 0.5 * tanh(gauss(&r)))) * CELL;
            sd_sample(&t, x, y, &c);
        }
    }
    print_message("partial rewrite of a SMALL block: +-2 SE covers %d / %d, RMS/SE %.3f, SE <= %.4f 1/m\n",
                  c.in, c.n, sqrt(c.ss / c.se2), c.hi_se);
    assert_true(c.in >= (int)(0.93 * c.n));
    assert_true(sqrt(c.ss / c.se2) >= 0.4 && sqrt(c.ss / c.se2) <= 1.0);
    assert_true(c.hi_se < 0.5); /* not the triangle bound */
}

/* SMALL blocks of codes[] (t: N x N at 0, 0, unrolled) among the
 * interior ones (whose R windows stay in the map), and of those in column
 * bx_c (*in_col). */
static int small_blocks(const fsa_terrain *t, int bx_c, int *in_col)
{
    int nb = N / FSA_STAMP_BLOCK, bx, by, n = 0;
    *in_col = 0;
    for (by = 1; by < nb - 1; ++by) {
        for (bx = 1; bx < nb - 1; ++bx) {
            int small = (codes[bx + t->nbx * by] >> 6) == FSA_COND_SMALL; /* gx0 = gy0 = 0 */
            n += small;
            *in_col += small && bx == bx_c;
        }
    }
    return n;
}

/* The LPA height kernel of half-size r by brute force: the weighted normal
 * equations of the basis (1, x, y, x^2/2, xy, y^2/2) over the (2r+1)^2
 * cells, product Epanechnikov weights 1 - (d / (r + 1))^2, solved by
 * Gauss-Jordan; f[(a + r) + (2r + 1)(b + r)] = the height row applied to
 * cell (a, b). Independent of condition.c's closed form. */
#define KMAX 9
static void lpa_kernel(int r, double *f)
{
    double M[6][7];
    int a, b, i, j, c, n = 2 * r + 1;
    memset(M, 0, sizeof M);
    for (b = -r; b <= r; ++b) {
        for (a = -r; a <= r; ++a) {
            double w = (1.0 - (a / (r + 1.0)) * (a / (r + 1.0))) * (1.0 - (b / (r + 1.0)) * (b / (r + 1.0)));
            double x[6] = {1.0, a, b, 0.5 * a * a, (double)a * b, 0.5 * b * b};
            for (i = 0; i < 6; ++i) {
                for (j = 0; j < 6; ++j) {
                    M[i][j] += w * x[i] * x[j];
                }
            }
        }
    }
    for (i = 0; i < 6; ++i) {
        M[i][6] = i == 0 ? 1.0 : 0.0; /* solve M g = e0: g is the height row of M^-1 */
    }
    for (c = 0; c < 6; ++c) {
        double piv = M[c][c];
        for (j = c; j < 7; ++j) {
            M[c][j] /= piv;
        }
        for (i = 0; i < 6; ++i) {
            double m = M[i][c];
            if (i != c) {
                for (j = c; j < 7; ++j) {
                    M[i][j] -= m * M[c][j];
                }
            }
        }
    }
    for (b = -r; b <= r; ++b) {
        for (a = -r; a <= r; ++a) {
            double w = (1.0 - (a / (r + 1.0)) * (a / (r + 1.0))) * (1.0 - (b / (r + 1.0)) * (b / (r + 1.0)));
            double x[6] = {1.0, a, b, 0.5 * a * a, (double)a * b, 0.5 * b * b};
            double v = 0.0;
            for (i = 0; i < 6; ++i) {
                v += M[i][6] * x[i];
            }
            f[(a + r) + n * (b + r)] = w * v;
        }
    }
}

/* The block test's constants (condition.c: diff_norm and RHO2[R]) from the
 * brute-force kernels: the 2-norm of f_R - f_2 (the SE of the two fits'
 * difference for unit noise) and the sum over offsets of its squared
 * autocorrelation, for R = 4 (the default) and 8. */
static void test_block_constants(void **state)
{
    static const int rs[2] = {4, 8};
    static const double want_norm[2] = {0.299926, 0.377239}, want_rho2[2] = {4.12840, 4.31449};
    static double fb[(2 * KMAX + 1) * (2 * KMAX + 1)], fs[25], d[(2 * KMAX + 1) * (2 * KMAX + 1)];
    int q;
    (void)state;
    for (q = 0; q < 2; ++q) {
        int r = rs[q], n = 2 * r + 1, a, b, da, db;
        double ss = 0.0, rho2 = 0.0;
        lpa_kernel(r, fb);
        lpa_kernel(2, fs);
        for (b = -r; b <= r; ++b) {
            for (a = -r; a <= r; ++a) {
                double v = fb[(a + r) + n * (b + r)];
                if (abs(a) <= 2 && abs(b) <= 2) {
                    v -= fs[(a + 2) + 5 * (b + 2)];
                }
                d[(a + r) + n * (b + r)] = v;
                ss += v * v;
            }
        }
        for (db = -2 * r; db <= 2 * r; ++db) {
            for (da = -2 * r; da <= 2 * r; ++da) {
                double c = 0.0;
                for (b = -r; b <= r; ++b) {
                    for (a = -r; a <= r; ++a) {
                        if (abs(a + da) <= r && abs(b + db) <= r) {
                            c += d[(a + r) + n * (b + r)] * d[(a + da + r) + n * (b + db + r)];
                        }
                    }
                }
                rho2 += (c / ss) * (c / ss);
            }
        }
        print_message("R = %d: ||f_R - f_2|| %.6f, sum rho^2 %.5f\n", r, sqrt(ss), rho2);
        assert_true(fabs(sqrt(ss) - want_norm[q]) < 2e-6);
        assert_true(fabs(rho2 - want_rho2[q]) < 2e-5);
    }
}

/* ---- The SE tables (condition.c: SE_Z, SE_XX, SE_XY, SE_FD) ----
 * Recomputed here on their own: the brute-force height kernel f of
 * lpa_kernel composed with Catmull-Rom weights derived from the cubic
 * Hermite basis (tangents (p[k+1] - p[k-1]) / 2), not terrain.c's
 * polynomials. A query at logical (gx, gy) adds c times its weights on the
 * raw cells (the node weights, or their derivatives per cell, times each
 * node's kernel) to a grid of offsets about cell (0, 0). */
#define SE_G (2 * (KMAX + 6) + 1) /* offsets -(KMAX + 6) .. KMAX + 6 */
#define SMALL_R 2                  /* the small fit's half-size (fsa/condition.h) */

/* Catmull-Rom weights of samples -1, 0, 1, 2 at fraction t, or their
 * first (deriv 1) or second (deriv 2) derivatives in t. */
static void cr_weights(double t, int deriv, double w[4])
{
    double h00, h10, h01, h11;
    if (deriv == 0) {
        h00 = 2 * t * t * t - 3 * t * t + 1; h10 = t * t * t - 2 * t * t + t;
        h01 = -2 * t * t * t + 3 * t * t;    h11 = t * t * t - t * t;
    } else if (deriv == 1) {
        h00 = 6 * t * t - 6 * t; h10 = 3 * t * t - 4 * t + 1;
        h01 = -6 * t * t + 6 * t; h11 = 3 * t * t - 2 * t;
    } else {
        h00 = 12 * t - 6; h10 = 6 * t - 4; h01 = -12 * t + 6; h11 = 6 * t - 2;
    }
    /* p(t) = h00 p0 + h10 (p1 - p_-1) / 2 + h01 p1 + h11 (p2 - p0) / 2 */
    w[0] = -0.5 * h10;
    w[1] = h00 - 0.5 * h11;
    w[2] = h01 + 0.5 * h10;
    w[3] = 0.5 * h11;
}

static void se_add(const double *f, int r, double gx, double gy, int dx, int dy, double c, double *G)
{
    int i0 = (int)floor(gx), j0 = (int)floor(gy), n = 2 * r + 1, a, b, u, v;
    double wx[4], wy[4];
    cr_weights(gx - i0, dx, wx);
    cr_weights(gy - j0, dy, wy);
    for (b = 0; b < 4; ++b) {
        for (a = 0; a < 4; ++a) {
            double w = c * wx[a] * wy[b];
            for (v = -r; v <= r; ++v) {
                for (u = -r; u <= r; ++u) {
                    int gi = i0 - 1 + a + u + KMAX + 6, gj = j0 - 1 + b + v + KMAX + 6;
                    G[gi + SE_G * gj] += w * f[(u + r) + n * (v + r)];
                }
            }
        }
    }
}

static double se_norm(const double *G)
{
    double ss = 0.0;
    int k;
    for (k = 0; k < SE_G * SE_G; ++k) {
        ss += G[k] * G[k];
    }
    return sqrt(ss);
}

/* The norm, for unit noise, of the Lagrange second difference of kernel
 * f's bicubic over the places p - h1 u, p, p + h2 u (cells from the cell's
 * corner; u a unit direction): weights 2 / (h2 (h1 + h2)), -2 / (h1 h2),
 * 2 / (h1 (h1 + h2)), i.e. (1, -2, 1) / D^2 for h1 = h2 = D (the
 * governor's second difference, fsa_path_differentiate_at). G is the
 * caller's workspace. */
static double second_difference_norm(const double *f, int r, double fx, double fy, double ux,
                                     double uy, double h1, double h2, double *G)
{
    memset(G, 0, SE_G * SE_G * sizeof G[0]);
    se_add(f, r, fx + h2 * ux, fy + h2 * uy, 0, 0, 2.0 / (h2 * (h1 + h2)), G);
    se_add(f, r, fx, fy, 0, 0, -2.0 / (h1 * h2), G);
    se_add(f, r, fx - h1 * ux, fy - h1 * uy, 0, 0, 2.0 / (h1 * (h1 + h2)), G);
    return se_norm(G);
}

/* Largest norms over a 97 x 97 grid of places in the cell (not the
 * table's 65 x 65: 1/96 steps fall between its 1/64 ones): height,
 * d2/dx2 and d2/dxdy per cell^2, and the second difference over D cells
 * along 19 directions 0 .. 90 deg (the others by the kernel's symmetry)
 * at 33 x 33 places (the table's: 9 x 8 x 8). */
static void se_maxima(int r, double D, double *mz, double *mxx, double *mxy, double *mfd)
{
    static double f[(2 * KMAX + 1) * (2 * KMAX + 1)], G[SE_G * SE_G];
    int i, j, d;
    lpa_kernel(r, f);
    *mz = *mxx = *mxy = *mfd = 0.0;
    for (j = 0; j <= 96; ++j) {
        for (i = 0; i <= 96; ++i) {
            double fx = i / 96.0, fy = j / 96.0, nz, nxx, nxy;
            memset(G, 0, sizeof G);
            se_add(f, r, fx, fy, 0, 0, 1.0, G);
            nz = se_norm(G);
            memset(G, 0, sizeof G);
            se_add(f, r, fx, fy, 2, 0, 1.0, G);
            nxx = se_norm(G);
            memset(G, 0, sizeof G);
            se_add(f, r, fx, fy, 1, 1, 1.0, G);
            nxy = se_norm(G);
            *mz = nz > *mz ? nz : *mz;
            *mxx = nxx > *mxx ? nxx : *mxx;
            *mxy = nxy > *mxy ? nxy : *mxy;
        }
    }
    for (d = 0; d <= 18; ++d) {
        double ux = cos(d * M_PI / 36.0), uy = sin(d * M_PI / 36.0);
        for (j = 0; j <= 32; ++j) {
            for (i = 0; i <= 32; ++i) {
                double nfd = second_difference_norm(f, r, i / 32.0, j / 32.0, ux, uy, D, D, G);
                *mfd = nfd > *mfd ? nfd : *mfd;
            }
        }
    }
}

/* fsa_cond_se on a map whose every block is code (sigma 2 cm, state st)
 * at an interior point, for unit sigma and cells: the table entries times
 * the margin. *cz height, *cxx along x pointwise (step 0), *cxy from the
 * diagonal's (cxx + cxy: the sum of the parts), *cfd along x at step D. */
static void se_public(int st, double D, double *cz, double *cxx, double *cxy, double *cfd)
{
    const double sigma = 0.02, h2 = 1.0 / (CELL * CELL), x = 30.3 * CELL, y = 29.6 * CELL;
    fsa_terrain t;
    double se_z, se_c, s = sqrt(0.5);
    int k;
    terrain(&t, cells_a, blocks_a);
    for (k = 0; k < FSA_TERRAIN_STAMP_SLOTS(N, N); ++k) {
        codes[k] = fsa_cond_encode(sigma, st);
    }
    assert_true(fabs(fsa_cond_sigma(codes[0]) - sigma) < 1e-12);
    assert_int_equal(fsa_cond_se(&t, codes, x, y, 1.0, 0.0, 0.0, &se_z, &se_c), FSA_OK);
    *cz = se_z / sigma;
    *cxx = se_c / (sigma * h2);
    assert_int_equal(fsa_cond_se(&t, codes, x, y, s, s, 0.0, &se_z, &se_c), FSA_OK);
    *cxy = se_c / (sigma * h2) - *cxx;
    assert_int_equal(fsa_cond_se(&t, codes, x, y, 1.0, 0.0, D * CELL, &se_z, &se_c), FSA_OK);
    *cfd = se_c / (sigma * h2);
}

/* Each tabulated SE (times condition.c's 2 % margin) covers the largest
 * norm found on a finer grid of places and directions, and is not more
 * than 3 % above it: for the fit (R = FSA_GOV_COND_RADIUS, state FIT) and
 * the small one (R = 2, SMALL), the second difference over 0.5, 1 and 2
 * cells. */
static void test_se_table(void **state)
{
    static const int st[2] = {FSA_COND_FIT, FSA_COND_SMALL}, rs[2] = {FSA_GOV_COND_RADIUS, SMALL_R};
    static const double Ds[3] = {0.5, 1.0, 2.0};
    int q, m;
    (void)state;
    for (q = 0; q < 2; ++q) {
        for (m = 0; m < 3; ++m) {
            double mz, mxx, mxy, mfd, cz, cxx, cxy, cfd;
            se_maxima(rs[q], Ds[m], &mz, &mxx, &mxy, &mfd);
            se_public(st[q], Ds[m], &cz, &cxx, &cxy, &cfd);
            print_message("R = %d D = %.1f: table x margin / recomputed max: height %.5f / %.5f, "
                          "d2/dx2 %.5f / %.5f, d2/dxdy %.5f / %.5f, second difference %.5f / %.5f\n",
                          rs[q], Ds[m], cz, mz, cxx, mxx, cxy, mxy, cfd, mfd);
            assert_true(cz >= mz && cz <= 1.03 * mz);
            assert_true(cxx >= mxx && cxx <= 1.03 * mxx);
            assert_true(cxy >= mxy && cxy <= 1.03 * mxy);
            assert_true(cfd >= mfd && cfd <= 1.03 * mfd);
        }
    }
}

/* Unequal spacings (condition.c, SE_FD): the governor's second difference
 * over three poses h1 and h2 apart is the Lagrange one, 2 (z0 / (h1 (h1 +
 * h2)) - z1 / (h1 h2) + z2 / (h2 (h1 + h2))); its largest norm over 10
 * directions 0 .. 90 deg and 17 x 17 places is at most what fsa_cond_se
 * reports for the smaller spacing (R = FSA_GOV_COND_RADIUS). */
static void test_se_unequal_spacing(void **state)
{
    static const double hs[6][2] = {{1.0, 1.5}, {1.5, 1.0}, {1.0, 2.0}, {1.0, 3.0}, {0.5, 0.75}, {0.6, 1.0}};
    static double f[(2 * KMAX + 1) * (2 * KMAX + 1)], G[SE_G * SE_G];
    int p;
    (void)state;
    lpa_kernel(FSA_GOV_COND_RADIUS, f);
    for (p = 0; p < 6; ++p) {
        double h1 = hs[p][0], h2 = hs[p][1], lo = h1 < h2 ? h1 : h2, worst = 0.0, cz, cxx, cxy, cfd;
        int d, i, j;
        for (d = 0; d <= 9; ++d) {
            double ux = cos(d * M_PI / 18.0), uy = sin(d * M_PI / 18.0);
            for (j = 0; j <= 16; ++j) {
                for (i = 0; i <= 16; ++i) {
                    double nv = second_difference_norm(f, FSA_GOV_COND_RADIUS, i / 16.0, j / 16.0,
                                                       ux, uy, h1, h2, G);
                    worst = nv > worst ? nv : worst;
                }
            }
        }
        se_public(FSA_COND_FIT, lo, &cz, &cxx, &cxy, &cfd);
        print_message("spacings %.2f, %.2f cells: largest norm %.5f, fsa_cond_se at %.2f %.5f\n", h1, h2,
                      worst, lo, cfd);
        assert_true(worst <= cfd);
    }
}

/* The place (*px, *py) in the cell, on a 33 x 33 grid, of the largest norm
 * of the height (D = 0) or of the second difference along x over D cells
 * of kernel r's bicubic; returns that norm. */
static double se_argmax(int r, double D, double *px, double *py)
{
    static double f[(2 * KMAX + 1) * (2 * KMAX + 1)], G[SE_G * SE_G];
    double best = 0.0;
    int i, j;
    lpa_kernel(r, f);
    for (j = 0; j <= 32; ++j) {
        for (i = 0; i <= 32; ++i) {
            double fx = i / 32.0, fy = j / 32.0, nv;
            if (D > 0.0) {
                nv = second_difference_norm(f, r, fx, fy, 1.0, 0.0, D, D, G);
            } else {
                memset(G, 0, sizeof G);
                se_add(f, r, fx, fy, 0, 0, 1.0, G);
                nv = se_norm(G);
            }
            if (nv > best) {
                best = nv;
                *px = fx;
                *py = fy;
            }
        }
    }
    return best;
}

/* Monte Carlo of the map itself: flat ground under 2 cm of declared noise
 * (the tile's variance layer) fitted by fsa_cond_ingest over 300 seeds;
 * at the place in the cell where the height's SE peaks (and, for the
 * second difference along x over one cell, where that one's does), every
 * interior cell's query. The empirical RMS over what fsa_cond_se reports
 * must be <= 1 (the table bounds the error) and, for the height, >= 0.8
 * (the table is its maximum, not a loose bound: expected 1 / 1.02). */
static void test_se_monte_carlo(void **state)
{
    const double sigma = 0.02;
    double zx = 0.0, zy = 0.0, cx = 0.0, cy = 0.0, nz, nc, ssz = 0.0, ssc = 0.0, sez = 0.0, sec = 0.0;
    int seed, n = 0;
    (void)state;
    nz = se_argmax(FSA_GOV_COND_RADIUS, 0.0, &zx, &zy);
    nc = se_argmax(FSA_GOV_COND_RADIUS, 1.0, &cx, &cy);
    for (seed = 1; seed <= 300; ++seed) {
        fsa_terrain t;
        fsa_tile tl;
        uint64_t s = 9000u + (uint64_t)seed;
        int k, i, j;
        terrain(&t, cells_a, blocks_a);
        memset(codes, 0, sizeof codes);
        for (k = 0; k < N * N; ++k) {
            th[k] = (float)(sigma * gauss(&s));
            tv[k] = (float)(sigma * sigma);
        }
        tl = tile_of(tv);
        assert_int_equal(fsa_cond_ingest(&t, codes, &tl, 0.0, NULL), FSA_OK);
        for (j = 16; j <= 46; ++j) {
            for (i = 16; i <= 46; ++i) {
                double x = (i + zx) * CELL, y = (j + zy) * CELL, z, zf, zb, se_z, se_c, cf;
                assert_int_equal(fsa_terrain_height(&t, x, y, &z, NULL, NULL), FSA_OK);
                assert_int_equal(fsa_cond_se(&t, codes, x, y, 1.0, 0.0, 0.0, &se_z, &se_c), FSA_OK);
                ssz += z * z;
                sez += se_z * se_z;
                x = (i + cx) * CELL;
                y = (j + cy) * CELL;
                assert_int_equal(fsa_terrain_height(&t, x, y, &z, NULL, NULL), FSA_OK);
                assert_int_equal(fsa_terrain_height(&t, x + CELL, y, &zf, NULL, NULL), FSA_OK);
                assert_int_equal(fsa_terrain_height(&t, x - CELL, y, &zb, NULL, NULL), FSA_OK);
                assert_int_equal(fsa_cond_se(&t, codes, x, y, 1.0, 0.0, CELL, &se_z, &se_c), FSA_OK);
                cf = (zf - 2.0 * z + zb) / (CELL * CELL);
                ssc += cf * cf;
                sec += se_c * se_c;
                n++;
            }
        }
    }
    print_message("Monte Carlo R = %d, %d queries: height at (%.3f, %.3f) RMS/SE %.4f (RMS/(sigma x "
                  "recomputed norm) %.4f); second difference along x over 1 cell at (%.3f, %.3f) RMS/SE "
                  "%.4f (RMS/(sigma x norm) %.4f)\n",
                  FSA_GOV_COND_RADIUS, n, zx, zy, sqrt(ssz / sez), sqrt(ssz / n) / (sigma * nz), cx, cy,
                  sqrt(ssc / sec), sqrt(ssc / n) / (sigma * nc / (CELL * CELL)));
    assert_true(sqrt(ssz / sez) <= 1.0 && sqrt(ssz / sez) >= 0.8);
    assert_true(sqrt(ssc / sec) <= 1.0 && sqrt(ssc / sec) >= 0.5);
    /* the map's own error against the recomputed norm: the kernel is the fit's */
    assert_true(fabs(sqrt(ssz / n) / (sigma * nz) - 1.0) < 0.03);
    assert_true(fabs(sqrt(ssc / n) / (sigma * nc / (CELL * CELL)) - 1.0) < 0.03);
}

/* The bias test over a block (condition.c, BLOCK_Z). On a quadratic under
 * 2 cm of noise no interior block of 40 maps takes the small fit (nominal
 * false alarm 3e-7 a block). On
 * the 10 cm x 1.5 m cosine bump across the map (crest at 8 m: the first
 * column of block 4) the two fits part by 2.2, 1.2 and 1.2 cm at the crest
 * and 1 and 2 cells beside it (-0.82, 1.17 cm the other way), 0.6 cm the
 * difference's SE: the crest block's expected sum is 64 + 8 x 23.5 over
 * its 64 nodes, a normal score of about 5.3 against BLOCK_Z = 5, so it
 * must take the small fit in at least half of the rows and seeds (nominal
 * power about 60 %). The per-node test alone (crest 3.6 SE against 5)
 * catches it in 100 of 240 (docs/results.md §8.1). */
static void test_block_bias_test(void **state)
{
    const double sigma = 0.02;
    int seed, false_alarms = 0, crest = 0, rows = 0;
    (void)state;
    for (seed = 1; seed <= 40; ++seed) {
        fsa_terrain t;
        fsa_tile tl;
        uint64_t s = 3000u + (uint64_t)seed;
        int k, bump, col;
        for (bump = 0; bump < 2; ++bump) {
            terrain(&t, cells_a, blocks_a);
            memset(codes, 0, sizeof codes);
            for (k = 0; k < N * N; ++k) {
                double x = (double)(k % N) * CELL, y = (double)(k / N) * CELL, u = x - 8.0;
                double z = bump ? (fabs(u) < 0.75 ? 0.05 * (1.0 + cos(6.283185307179586 * u / 1.5)) : 0.0)
                                : quad(x, y);
                th[k] = (float)(z + sigma * gauss(&s));
                tv[k] = (float)(sigma * sigma);
            }
            tl = tile_of(tv);
            assert_int_equal(fsa_cond_ingest(&t, codes, &tl, 0.0, NULL), FSA_OK);
            k = small_blocks(&t, 4, &col);
            if (bump) {
                crest += col;
                rows += N / FSA_STAMP_BLOCK - 2;
            } else {
                false_alarms += k;
            }
        }
    }
    print_message("block bias test: %d false alarms in 40 x 36 blocks; the bump's crest block small in %d "
                  "of %d\n", false_alarms, crest, rows);
    assert_int_equal(false_alarms, 0);
    assert_true(2 * crest >= rows);
}

/* ---- The governor on noisy tiles ---------------------------------------- */

typedef double (*world_fn)(double x, double y);

static fsa_governor gov;
static float gov_h[256 * 256], gov_v[256 * 256];

/* The world over the whole map as one tile, with seeded noise of sigma
 * (m) declared as each cell's variance (0: no noise, no variance). */
static void sense_noisy(world_fn f, double sigma, uint64_t seed)
{
    fsa_tile t;
    int32_t i, j;
    uint64_t s = seed;
    memset(&t, 0, sizeof t);
    t.nx = gov.map.nx;
    t.ny = gov.map.ny;
    t.cell_m = gov.map.cell_m;
    t.x0_m = gov.map.x0_m;
    t.y0_m = gov.map.y0_m;
    t.stamp_us = 1000;
    t.h = gov_h;
    t.var = sigma > 0.0 ? gov_v : NULL;
    for (j = 0; j < t.ny; ++j) {
        for (i = 0; i < t.nx; ++i) {
            double x = t.x0_m + i * t.cell_m, y = t.y0_m + j * t.cell_m;
            gov_h[i + t.nx * j] = (float)(f(x, y) + (sigma > 0.0 ? sigma * gauss(&s) : 0.0));
            gov_v[i + t.nx * j] = (float)(sigma * sigma);
        }
    }
    assert_int_equal(fsa_governor_ingest(&gov, &t, NULL), FSA_OK);
}

/* Mean of the cap profile over the window, and the update's output. */
static double drive_cap(world_fn f, double sigma, uint64_t seed, double k, fsa_governor_output *o)
{
    fsa_governor_config c = fsa_governor_config_default();
    fsa_vehicle_state st;
    double sum = 0.0;
    int i;
    c.horizon_m = 20.0;
    c.vehicle.v_max_mps = 20.0;
    c.terrain_confidence_k = k;
    assert_int_equal(fsa_governor_init(&gov, &c, 0.0, 0.0), FSA_OK);
    sense_noisy(f, sigma, seed);
    memset(&st, 0, sizeof st);
    st.stamp_us = 2000;
    st.x_m = -10.0;
    st.speed_mps = 5.0;
    assert_int_equal(fsa_governor_update(&gov, &st, 2000, o), FSA_OK);
    for (i = 0; i < o->n_points; ++i) {
        sum += fsa_governor_profile_cap(&gov, i);
    }
    return o->n_points > 0 ? sum / o->n_points : 0.0;
}

static double w_flat(double x, double y) { (void)x; (void)y; return 0.0; }
static double w_swell(double x, double y) { return 0.3 * sin(0.25 * x) * cos(0.2 * y); }

/* Flat and gently rolling ground under 2 cm of declared noise. With k = 0
 * (the fit alone) the cap profile is within 5 % of the noise-free one and
 * never STOPs where the noise-free governor does not; with k = 2 it is
 * never above the noise-free profile by more than 2 % (the box only
 * removes). Issue 12's >= 0.9 with k = 2 is NOT met by this design
 * (docs/results.md §8.1: 0.40 on flat ground); the figures are printed. */
static void test_governor_smooth_noisy(void **state)
{
    world_fn fs[2] = {w_flat, w_swell};
    int w;
    uint64_t seed;
    (void)state;
    for (w = 0; w < 2; ++w) {
        fsa_governor_output o0, o;
        double c0 = drive_cap(fs[w], 0.0, 1, 2.0, &o0);
        for (seed = 1; seed <= 3; ++seed) {
            double c = drive_cap(fs[w], 0.02, seed, 2.0, &o), ck;
            print_message("world %d seed %d: k=2 mean profile cap %.3f vs %.3f noise-free (%.3f)\n",
                          w, (int)seed, c, c0, c / c0);
            assert_true(c <= 1.02 * c0);
            ck = drive_cap(fs[w], 0.02, seed, 0.0, &o);
            print_message("world %d seed %d: k=0 %.3f (%.3f)\n", w, (int)seed, ck, ck / c0);
            assert_true(fabs(ck / c0 - 1.0) <= 0.05);
            assert_true(!(o.flags & FSA_GOV_F_STOP) || (o0.flags & FSA_GOV_F_STOP));
        }
    }
}

/* A cosine bump 10 cm high and 1.5 m long across the path at x = 0 (issue
 * 12's second bump), sampled on the governor's 0.25 m lattice. */
static double w_bump(double x, double y)
{
    (void)y;
    return fabs(x) < 0.75 ? 0.05 * (1.0 + cos(6.283185307179586 * x / 1.5)) : 0.0;
}

/* Least cap of the profile within 2 m of the bump. */
static double bump_min(world_fn f, double sigma, uint64_t seed)
{
    fsa_governor_output o;
    double m = INFINITY;
    int i;
    (void)drive_cap(f, sigma, seed, 2.0, &o);
    for (i = 0; i < o.n_points; ++i) {
        const fsa_window_point *p = fsa_governor_point(&gov, i);
        if (fabs(p->x_m) < 2.0) {
            double c = fsa_governor_profile_cap(&gov, i);
            m = c < m ? c : m;
        }
    }
    return m;
}

/* On the sharp bump the fit must not flatten the feature into a higher
 * cap: the least cap near it, noisy (2 cm, k = 2), is never more than 5 %
 * above the noise-free one, for every seed (the bias test hands the
 * bump's blocks to the small fit). */
static void test_governor_sharp_feature(void **state)
{
    double m0 = bump_min(w_bump, 0.0, 1);
    uint64_t seed;
    (void)state;
    assert_true(m0 < 20.0);
    for (seed = 1; seed <= 5; ++seed) {
        double m = bump_min(w_bump, 0.02, seed);
        print_message("bump seed %d: least cap near it %.3f vs %.3f noise-free (%.3f)\n", (int)seed, m, m0,
                      m / m0);
        assert_true(m <= 1.05 * m0);
    }
}

/* ---- Random bumps under the governor ------------------------------------ */

static double rb_a[4], rb_x[4], rb_y[4], rb_s[4], rb_sy[4];
static int rb_cos; /* the sharp one a raised cosine, else a Gaussian */

static double w_random_bumps(double x, double y)
{
    double z = 0.0;
    int k;
    for (k = 0; k < 4; ++k) {
        double dx = (x - rb_x[k]) / rb_s[k], dy = (y - rb_y[k]) / rb_sy[k];
        if (k == 0 && rb_cos) {
            /* a raised cosine 4 sigma long (its curvature jumps at the
             * ends, as the sharp feature's does) */
            z += fabs(dx) < 2.0 ? 0.5 * rb_a[k] * (1.0 + cos(1.5707963267948966 * dx)) * exp(-0.5 * dy * dy)
                                : 0.0;
        } else {
            z += rb_a[k] * exp(-0.5 * (dx * dx + dy * dy));
        }
    }
    return z;
}

/* Least cap of the profile within 2 m (along x) of x_c, after the last
 * drive_cap. */
static double least_cap_near(const fsa_governor_output *o, double x_c)
{
    double m = INFINITY;
    int i;
    for (i = 0; i < o->n_points; ++i) {
        const fsa_window_point *p = fsa_governor_point(&gov, i);
        if (fabs(p->x_m - x_c) < 2.0) {
            double c = fsa_governor_profile_cap(&gov, i);
            m = c < m ? c : m;
        }
    }
    return m;
}

/* Twelve seeded scenes on the governor's 0.25 m lattice, each three smooth
 * hills (sigma 1.5 .. 4 m, up to +-0.3 m) and one sharp bump or dip across
 * the wheels' tracks (sigma 0.25 .. 0.6 m along the path, 0.3 .. 3 m
 * across it: from a knoll to a ridge; a Gaussian in even scenes, a raised
 * cosine 4 sigma long in odd ones; 5 .. 15 cm: 2.5 .. 7.5 noise SDs,
 * which the data can tell from noise), under 2 cm of declared noise (k = 2,
 * 3 seeds each): the conditioned least cap near the bump is never more
 * than 5 % above the noise-free one (a fit that flattened the bump beyond
 * what its box holds would be). The ratios are printed, then judged. */
static void test_governor_random_bumps(void **state)
{
    uint64_t s = 4242;
    int scene, bad = 0;
    (void)state;
    for (scene = 0; scene < 12; ++scene) {
        fsa_governor_output o;
        double m0;
        uint64_t seed;
        int k;
        for (k = 0; k < 4; ++k) {
            rb_a[k] = 0.6 * (test_uniform(&s) - 0.5);
            rb_x[k] = 10.0 * (test_uniform(&s) - 0.5);
            rb_y[k] = (k == 0 ? 1.6 : 8.0) * (test_uniform(&s) - 0.5);
            rb_s[k] = k == 0 ? 0.25 + 0.35 * test_uniform(&s) : 1.5 + 2.5 * test_uniform(&s);
            rb_sy[k] = k == 0 ? 0.3 + 2.7 * test_uniform(&s) : rb_s[k];
        }
        rb_a[0] = (rb_a[0] < 0.0 ? -1.0 : 1.0) * (0.05 + 0.10 * test_uniform(&s));
        rb_cos = scene % 2;
        (void)drive_cap(w_random_bumps, 0.0, 1, 2.0, &o);
        m0 = least_cap_near(&o, rb_x[0]);
        assert_true(m0 > 0.0 && m0 < 20.0);
        for (seed = 1; seed <= 3; ++seed) {
            double m;
            (void)drive_cap(w_random_bumps, 0.02, 100u * (uint64_t)scene + seed, 2.0, &o);
            m = least_cap_near(&o, rb_x[0]);
            print_message("scene %2d (%s %+.3f m, sigma %.2f x %.2f m at x %+.2f) seed %d: least cap "
                          "%.3f vs %.3f noise-free (%.3f)%s\n",
                          scene, rb_cos ? "cosine" : "gauss", rb_a[0], rb_s[0], rb_sy[0], rb_x[0], (int)seed,
                          m, m0, m / m0,
                          m <= 1.05 * m0 ? "" : "  FAILS");
            bad += !(m <= 1.05 * m0);
        }
    }
    assert_int_equal(bad, 0); /* every scene printed first, then judged */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_noise_identical),
        cmocka_unit_test(test_sigma_code),
        cmocka_unit_test(test_quadratic_coverage),
        cmocka_unit_test(test_mixed_stencil_coverage),
        cmocka_unit_test(test_partial_rewrite_of_small),
        cmocka_unit_test(test_block_constants),
        cmocka_unit_test(test_se_table),
        cmocka_unit_test(test_se_monte_carlo),
        cmocka_unit_test(test_se_unequal_spacing),
        cmocka_unit_test(test_block_bias_test),
        cmocka_unit_test(test_governor_smooth_noisy),
        cmocka_unit_test(test_governor_sharp_feature),
        cmocka_unit_test(test_governor_random_bumps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
