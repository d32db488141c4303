/* Heightmap: interpolation, unknown cells, rolling, tiles, ages. */
#include "support.h"

#include <string.h>

#include "fsa/terrain.h"

#define N 40
static fsa_cell cells_a[N * N], cells_b[N * N];
static fsa_terrain_block stamps_a[FSA_TERRAIN_STAMP_SLOTS(N, N)];

static double quad(double x, double y) { return 0.3 * x * x - 0.2 * x * y + 0.1 * y * y + 0.5 * x - y + 2.0; }
static double smooth(double x, double y) { return sin(0.7 * x) * cos(0.4 * y) + 0.05 * x; }

static void fill(fsa_terrain *t, double (*f)(double, double))
{
    int32_t i, j;
    for (j = 0; j < t->ny; ++j) {
        for (i = 0; i < t->nx; ++i) {
            assert_int_equal(fsa_terrain_set(t, i, j, f(t->x0_m + i * t->cell_m, t->y0_m + j * t->cell_m)), FSA_OK);
        }
    }
}

/* Catmull-Rom reproduces quadratics exactly, heights and gradients. */
static void test_quadratic_exact(void **state)
{
    fsa_terrain t;
    double x, y;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 0.25, -5.0, -5.0), FSA_OK);
    fill(&t, quad);
    for (x = -4.7; x < 4.5; x += 0.37) {
        for (y = -4.6; y < 4.5; y += 0.41) {
            double z, gx, gy, z_only, z_n;
            fsa_vec3 n, n_only;
            assert_int_equal(fsa_terrain_height(&t, x, y, &z, &gx, &gy), FSA_OK);
            assert_close_abs(z, quad(x, y), 2e-5); /* float cells */
            assert_close_abs(gx, 0.6 * x - 0.2 * y + 0.5, 1e-4);
            assert_close_abs(gy, -0.2 * x + 0.2 * y - 1.0, 1e-4);
            /* Without gradient outputs (no derivative sums), and the height
             * with the normal: the same numbers. */
            assert_int_equal(fsa_terrain_height(&t, x, y, &z_only, NULL, NULL), FSA_OK);
            assert_true(z_only == z);
            assert_int_equal(fsa_terrain_height_normal(&t, x, y, &z_n, &n), FSA_OK);
            assert_int_equal(fsa_terrain_normal(&t, x, y, &n_only), FSA_OK);
            assert_true(z_n == z && n.x == n_only.x && n.y == n_only.y && n.z == n_only.z);
            assert_close_abs(n.x * n.z + gx * n.z * n.z, 0.0, 1e-12); /* n ~ (-gx, -gy, 1) */
        }
    }
}

/* C1: value and gradient continuous across a cell boundary. */
static void test_c1_across_cells(void **state)
{
    fsa_terrain t;
    double e = 1e-7, z0, z1, g0x, g1x, g0y, g1y, xb;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 0.25, 0.0, 0.0), FSA_OK);
    fill(&t, smooth);
    xb = 10 * 0.25; /* a sample line */
    assert_int_equal(fsa_terrain_height(&t, xb - e, 3.1, &z0, &g0x, &g0y), FSA_OK);
    assert_int_equal(fsa_terrain_height(&t, xb + e, 3.1, &z1, &g1x, &g1y), FSA_OK);
    assert_close_abs(z0, z1, 1e-6);
    assert_close_abs(g0x, g1x, 1e-5);
    assert_close_abs(g0y, g1y, 1e-5);
}

/* Off the map, the stencil's edge band and any unknown cell in the stencil
 * are reported unknown, never invented. */
static void test_unknown(void **state)
{
    fsa_terrain t;
    double z;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 1.0, 0.0, 0.0), FSA_OK);
    assert_int_equal(fsa_terrain_height(&t, 10, 10, &z, NULL, NULL), FSA_E_UNKNOWN_TERRAIN);
    fill(&t, smooth);
    assert_int_equal(fsa_terrain_height(&t, 10, 10, &z, NULL, NULL), FSA_OK);
    assert_int_equal(fsa_terrain_height(&t, 0.5, 10, &z, NULL, NULL), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_terrain_height(&t, 1.0, 10, &z, NULL, NULL), FSA_OK);
    assert_int_equal(fsa_terrain_height(&t, N - 2.0, 10, &z, NULL, NULL), FSA_OK);
    assert_int_equal(fsa_terrain_height(&t, N - 1.5, 10, &z, NULL, NULL), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_terrain_height(&t, -100, 10, &z, NULL, NULL), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_terrain_height(&t, NAN, 10, &z, NULL, NULL), FSA_E_ARG);
    assert_int_equal(fsa_terrain_set(&t, 20, 20, NAN), FSA_OK);
    /* Every query whose 4x4 stencil holds (20, 20), i.e. x, y in [18, 22),
     * is unknown; just outside it is known. */
    assert_int_equal(fsa_terrain_height(&t, 18.0, 18.0, &z, NULL, NULL), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_terrain_height(&t, 21.99, 21.99, &z, NULL, NULL), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_terrain_height(&t, 17.99, 20, &z, NULL, NULL), FSA_OK);
    assert_int_equal(fsa_terrain_height(&t, 22.0, 20, &z, NULL, NULL), FSA_OK);
    assert_true(isnan(fsa_terrain_sample(&t, 20, 20)));
    assert_true(isnan(fsa_terrain_sample(&t, -1, 0)));
    assert_int_equal(fsa_terrain_set(&t, N, 0, 1.0), FSA_E_ARG);
}

static void test_init_errors(void **state)
{
    fsa_terrain t;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, 3, N, 1.0, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 0.0, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, NAN, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N - 1, N, N, 1.0, 0, 0), FSA_E_CAPACITY);
    assert_int_equal(fsa_terrain_init(&t, NULL, N * N, N, N, 1.0, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 1.0, INFINITY, 0), FSA_E_ARG);
}

/* Fill t from the world function where its cells are, the way a sensor
 * would: one tile covering the whole map. */
static void ingest_world(fsa_terrain *t, double (*f)(double, double), int64_t stamp)
{
    static float h[N * N];
    fsa_tile tile;
    int32_t i, j, w;
    for (j = 0; j < t->ny; ++j) {
        for (i = 0; i < t->nx; ++i) {
            h[i + t->nx * j] = (float)f(t->x0_m + i * t->cell_m, t->y0_m + j * t->cell_m);
        }
    }
    tile.nx = t->nx;
    tile.ny = t->ny;
    tile.cell_m = t->cell_m;
    tile.x0_m = t->x0_m;
    tile.y0_m = t->y0_m;
    tile.stamp_us = stamp;
    tile.h = h;
    tile.var = NULL;
    assert_int_equal(fsa_terrain_ingest(t, &tile, &w), FSA_OK);
    assert_int_equal(w, t->nx * t->ny);
}

/* Rolling across many wraps answers every query exactly as a map built
 * afresh at the same place; cells exposed by a move are unknown. */
static void test_recenter_many_wraps(void **state)
{
    fsa_terrain roll, fresh;
    double cx = 0.0, cy = 0.0;
    int step, q;
    (void)state;
    assert_int_equal(fsa_terrain_init(&roll, cells_a, N * N, N, N, 0.5, -9.75, -9.75), FSA_OK);
    ingest_world(&roll, smooth, 1);
    for (step = 0; step < 300; ++step) {
        /* Drive a wandering course: 300 steps of ~0.37 m wrap the 40-cell
         * ring several times in x and y. */
        cx += 0.37 * cos(0.05 * step);
        cy += 0.37 * sin(0.03 * step) + 0.1;
        assert_int_equal(fsa_terrain_recenter(&roll, cx, cy), FSA_OK);
        ingest_world(&roll, smooth, step + 2);
    }
    assert_true(roll.ox != 0 || roll.oy != 0);
    assert_true(fabs(roll.x0_m + 9.75) > 10.0 * N * 0.5 || fabs(roll.y0_m + 9.75) > 2.0 * N * 0.5);
    assert_int_equal(fsa_terrain_init(&fresh, cells_b, N * N, N, N, 0.5, roll.x0_m, roll.y0_m), FSA_OK);
    ingest_world(&fresh, smooth, 1);
    for (q = 0; q < 2000; ++q) {
        double x = roll.x0_m + 0.5 + fmod(q * 0.7368, (N - 3) * 0.5);
        double y = roll.y0_m + 0.5 + fmod(q * 0.3131, (N - 3) * 0.5);
        double z1, z2, g1, g2, h1, h2;
        assert_int_equal(fsa_terrain_height(&roll, x, y, &z1, &g1, &h1), FSA_OK);
        assert_int_equal(fsa_terrain_height(&fresh, x, y, &z2, &g2, &h2), FSA_OK);
        assert_true(z1 == z2 && g1 == g2 && h1 == h2); /* same cells, same arithmetic */
    }
    /* A move exposes unknown cells only on the leading side. */
    assert_int_equal(fsa_terrain_recenter(&roll, cx + 2.0, cy), FSA_OK);
    assert_true(isnan(fsa_terrain_sample(&roll, N - 1, N / 2)));
    assert_true(isnan(fsa_terrain_sample(&roll, N - 4, N / 2)));
    assert_false(isnan(fsa_terrain_sample(&roll, N - 5, N / 2)));
    assert_false(isnan(fsa_terrain_sample(&roll, 0, N / 2)));
    /* A jump farther than the map forgets everything. */
    assert_int_equal(fsa_terrain_recenter(&roll, cx + 1000.0, cy - 1000.0), FSA_OK);
    for (q = 0; q < N * N; ++q) {
        assert_true(isnan(fsa_terrain_sample(&roll, q % N, q / N)));
    }
}

/* Tiles at and beyond the edges write only their overlap; NaN keeps the
 * old value; a tile off the lattice or of another resolution is refused. */
static void test_tiles_at_edges(void **state)
{
    fsa_terrain t;
    float h[10 * 6];
    fsa_tile tile;
    int32_t w, i, j;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 1.0, 0.0, 0.0), FSA_OK);
    for (i = 0; i < 60; ++i) {
        h[i] = (float)(100 + i);
    }
    tile.nx = 10;
    tile.ny = 6;
    tile.cell_m = 1.0;
    tile.stamp_us = 5;
    tile.h = h;
    tile.var = NULL;
    tile.x0_m = -4.0; /* hangs 4 columns off the west edge, 2 rows off the north */
    tile.y0_m = N - 4.0;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_int_equal(w, 6 * 4);
    for (j = 0; j < 4; ++j) {
        for (i = 0; i < 6; ++i) {
            assert_close_abs(fsa_terrain_sample(&t, i, N - 4 + j), 100 + (i + 4) + 10 * j, 0);
        }
    }
    tile.x0_m = N + 1.0; /* entirely beyond the east edge */
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_int_equal(w, 0);
    h[4 + 10 * 0] = NAN; /* NaN: cell (0, N-4) keeps its value */
    tile.x0_m = -4.0;
    h[5] = 7.0f;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_int_equal(w, 6 * 4 - 1);
    assert_close_abs(fsa_terrain_sample(&t, 0, N - 4), 104, 0);
    assert_close_abs(fsa_terrain_sample(&t, 1, N - 4), 7, 0);
    tile.x0_m = 0.5; /* half a cell off the lattice: its own status */
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_E_LATTICE);
    tile.x0_m = 0.0;
    tile.cell_m = 0.5; /* another resolution is another lattice */
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_E_LATTICE);
    tile.cell_m = 1.0;
    tile.nx = 0;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_E_ARG);
}

/* Ages: a block is renewed only by a tile that covers all of it; rolling
 * forgets blocks that enter the map; the oldest block of a stencil rules. */
static void test_block_ages(void **state)
{
    fsa_terrain t;
    static float h[N * N];
    fsa_tile tile;
    int64_t s;
    int32_t w, i;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 1.0, 0.0, 0.0), FSA_OK);
    assert_int_equal(fsa_terrain_attach_stamps(&t, stamps_a, 3), FSA_E_CAPACITY);
    assert_int_equal(fsa_terrain_attach_stamps(&t, stamps_a, FSA_TERRAIN_STAMP_SLOTS(N, N)), FSA_OK);
    for (i = 0; i < N * N; ++i) {
        h[i] = 1.0f;
    }
    tile.nx = N;
    tile.ny = N;
    tile.cell_m = 1.0;
    tile.x0_m = 0.0;
    tile.y0_m = 0.0;
    tile.h = h;
    tile.var = NULL;
    tile.stamp_us = 1000;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_int_equal(fsa_terrain_oldest(&t, 20.0, 20.0, &s), FSA_OK);
    assert_true(s == 1000);
    /* A newer tile over x 16..23, y 16..23 (one whole block) renews it. */
    tile.nx = tile.ny = 8;
    tile.x0_m = tile.y0_m = 16.0;
    tile.stamp_us = 2000;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_int_equal(fsa_terrain_oldest(&t, 19.5, 19.5, &s), FSA_OK);
    assert_true(s == 2000);
    assert_int_equal(fsa_terrain_oldest(&t, 16.5, 19.5, &s), FSA_OK); /* stencil reaches x 15 */
    assert_true(s == 1000);
    /* A newer tile covering part of a block leaves its stamp (oldest rules)
     * ... until other tiles have written the rest; then the oldest of
     * those writes. */
    tile.nx = tile.ny = 4;
    tile.x0_m = tile.y0_m = 24.0;
    tile.stamp_us = 3000;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_int_equal(fsa_terrain_oldest(&t, 27.5, 27.5, &s), FSA_OK);
    assert_true(s == 1000);
    assert_true(t.stamp_us == 3000);
    tile.nx = 8;
    tile.ny = 4;
    tile.x0_m = 24.0;
    tile.y0_m = 28.0;
    tile.stamp_us = 4000;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK); /* rows 28..31 */
    assert_int_equal(fsa_terrain_oldest(&t, 27.5, 27.5, &s), FSA_OK);
    assert_true(s == 1000); /* cells 28..31 x 24..27 still missing */
    tile.nx = 4;
    tile.x0_m = 28.0;
    tile.y0_m = 24.0;
    tile.stamp_us = 3500;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    /* block x 24..31, y 24..31 complete: the oldest write, 3000 */
    assert_int_equal(fsa_terrain_oldest(&t, 27.5, 27.5, &s), FSA_OK);
    assert_true(s == 3000);
    /* The stencil of x = 24.5 reaches block x 16..23, y 24..31: still 1000. */
    assert_int_equal(fsa_terrain_oldest(&t, 24.5, 27.5, &s), FSA_OK);
    assert_true(s == 1000);
    /* Roll east by 20 cells: the new eastern blocks are never-seen. */
    assert_int_equal(fsa_terrain_recenter(&t, 19.5 + 20.0, 19.5), FSA_OK);
    assert_int_equal(fsa_terrain_oldest(&t, 20.5 + 20.0 + 10.0, 20.0, &s), FSA_OK);
    assert_true(s == FSA_STAMP_NEVER);
    assert_int_equal(fsa_terrain_oldest(&t, 28.5, 28.5, &s), FSA_OK);
    assert_true(s == 3000);
}

/* Queries through a memo (fsa_terrain_memo) give the plain queries'
 * numbers bit for bit, heights, gradients, normals, unknown cells and ages,
 * on a rolled map (across the storage wrap), for a walk that stays in a
 * cell, crosses cells and leaves the map; a reset memo sees a change. */
static void test_memo_same_as_plain(void **state)
{
    fsa_terrain t;
    fsa_terrain_memo m;
    static float h[N * N];
    fsa_tile tile;
    int k, i;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 0.5, -9.75, -9.75), FSA_OK);
    assert_int_equal(fsa_terrain_attach_stamps(&t, stamps_a, FSA_TERRAIN_STAMP_SLOTS(N, N)), FSA_OK);
    fill(&t, smooth);
    assert_int_equal(fsa_terrain_recenter(&t, 3.3, -2.1), FSA_OK);
    fill(&t, smooth);
    for (i = 0; i < 16; ++i) {
        h[i] = 1.0f;
    }
    tile.nx = tile.ny = 4;
    tile.cell_m = 0.5;
    tile.x0_m = t.x0_m + 8.0;
    tile.y0_m = t.y0_m + 8.0;
    tile.stamp_us = 77;
    tile.h = h;
    tile.var = NULL;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, NULL), FSA_OK);
    assert_int_equal(fsa_terrain_set(&t, 30, 30, NAN), FSA_OK);
    fsa_terrain_memo_reset(&m);
    for (k = 0; k < 400; ++k) {
        /* Small steps along a slanted line, then jumps (k % 7 == 0). */
        double x = t.x0_m + 0.3 + 0.0371 * k + (k % 7 == 0 ? 0.9 * (k % 3) : 0.0);
        double y = t.y0_m + 0.2 + 0.0413 * k;
        /* Outputs start equal: a failing query leaves them. */
        double z0 = 0, gx0 = 0, gy0 = 0, z1 = 0, gx1 = 0, gy1 = 0;
        fsa_vec3 n0 = {0, 0, 0}, n1 = {0, 0, 0};
        int64_t s0 = 0, s1 = 0;
        assert_int_equal(fsa_terrain_height(&t, x, y, &z0, &gx0, &gy0),
                         fsa_terrain_height_memo(&t, &m, x, y, &z1, &gx1, &gy1));
        assert_true(memcmp(&z0, &z1, sizeof z0) == 0 && memcmp(&gx0, &gx1, sizeof gx0) == 0 &&
                    memcmp(&gy0, &gy1, sizeof gy0) == 0);
        assert_int_equal(fsa_terrain_height_normal(&t, x, y, NULL, &n0),
                         fsa_terrain_height_normal_memo(&t, &m, x, y, NULL, &n1));
        assert_true(memcmp(&n0, &n1, sizeof n0) == 0);
        assert_int_equal(fsa_terrain_oldest(&t, x, y, &s0), fsa_terrain_oldest_memo(&t, &m, x, y, &s1));
        assert_true(s0 == s1);
    }
    /* A change the memo cannot see until it is reset. */
    assert_int_equal(fsa_terrain_height_memo(&t, &m, 0.0, 0.0, &tile.x0_m, NULL, NULL), FSA_OK);
    assert_int_equal(fsa_terrain_set(&t, 19, 19, 100.0), FSA_OK);
    fsa_terrain_memo_reset(&m);
    {
        double z0 = 0, z1 = 1;
        assert_int_equal(fsa_terrain_height(&t, 0.0, 0.0, &z0, NULL, NULL), FSA_OK);
        assert_int_equal(fsa_terrain_height_memo(&t, &m, 0.0, 0.0, &z1, NULL, NULL), FSA_OK);
        assert_true(z0 == z1);
    }
    assert_int_equal(fsa_terrain_height_memo(&t, &m, NAN, 0.0, NULL, NULL, NULL), FSA_E_ARG);
    assert_int_equal(fsa_terrain_oldest_memo(NULL, &m, 0.0, 0.0, &tile.stamp_us), FSA_E_ARG);
    fsa_terrain_memo_reset(NULL);
}

/* A rough surface for the first-order bound: steep, short waves. */
static double rough(double x, double y) { return 0.4 * sin(3.1 * x + 1.0) * cos(2.3 * y) + 0.3 * sin(1.7 * (x + y)); }

/* fsa_terrain_memo_taylor: within the last query's cell the first-order
 * height z0 + grad . d is off the interpolated height by at most the bound
 * it returns (checked against real queries on a rough map at 2,000 random
 * points and displacements up to a fifth of a cell, the bound used in
 * full at least once within a factor of 20, so it is no vacuous one); it
 * refuses a displacement that leaves the cell, a memo with no height query
 * (a staleness query on another stencil forgets it), and unknown cells. */
static void test_memo_first_order_bound(void **state)
{
    fsa_terrain t;
    fsa_terrain_memo m;
    uint64_t seed = 12345u;
    double worst_ratio = 0.0, err;
    int k, checked = 0;
    int64_t stamp;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 0.25, -4.875, -4.875), FSA_OK);
    fill(&t, rough);
    for (k = 0; k < 2000; ++k) {
        double x = -3.5 + 7.0 * test_uniform(&seed), y = -3.5 + 7.0 * test_uniform(&seed);
        double dx = 0.05 * (2.0 * test_uniform(&seed) - 1.0), dy = 0.05 * (2.0 * test_uniform(&seed) - 1.0);
        double z0, gx, gy, z1;
        fsa_terrain_memo_reset(&m);
        assert_int_equal(fsa_terrain_height_memo(&t, &m, x, y, &z0, &gx, &gy), FSA_OK);
        if (!fsa_terrain_memo_taylor(&t, &m, dx, dy, &err)) {
            continue; /* left the cell */
        }
        assert_int_equal(fsa_terrain_height(&t, x + dx, y + dy, &z1, NULL, NULL), FSA_OK);
        assert_true(fabs(z0 + gx * dx + gy * dy - z1) <= err * (1.0 + 1e-9) + 1e-15);
        worst_ratio = fmax(worst_ratio, fabs(z0 + gx * dx + gy * dy - z1) / err);
        checked++;
    }
    assert_true(checked > 500);
    assert_true(worst_ratio > 0.05);
    /* Leaving the cell, no query, a query forgotten, unknown cells. */
    fsa_terrain_memo_reset(&m);
    assert_false(fsa_terrain_memo_taylor(&t, &m, 0.0, 0.0, &err));
    assert_int_equal(fsa_terrain_height_memo(&t, &m, 0.01, 0.01, NULL, NULL, NULL), FSA_OK);
    assert_true(fsa_terrain_memo_taylor(&t, &m, 0.0, 0.0, &err) && err == 0.0);
    assert_false(fsa_terrain_memo_taylor(&t, &m, 0.3, 0.0, &err));
    assert_false(fsa_terrain_memo_taylor(&t, &m, 0.0, -0.3, &err));
    assert_false(fsa_terrain_memo_taylor(&t, NULL, 0.0, 0.0, &err));
    assert_false(fsa_terrain_memo_taylor(NULL, &m, 0.0, 0.0, &err));
    assert_int_equal(fsa_terrain_oldest_memo(&t, &m, 2.01, 2.01, &stamp), FSA_OK);
    assert_false(fsa_terrain_memo_taylor(&t, &m, 0.0, 0.0, &err));
    assert_int_equal(fsa_terrain_set(&t, 20, 20, NAN), FSA_OK);
    fsa_terrain_memo_reset(&m);
    /* Cell (20, 20) is in the stencil of the query below (cell 19..20). */
    assert_int_not_equal(fsa_terrain_height_memo(&t, &m, t.x0_m + 19.5 * 0.25, t.y0_m + 19.5 * 0.25, NULL,
                                                 NULL, NULL),
                         FSA_OK);
    assert_false(fsa_terrain_memo_taylor(&t, &m, 0.0, 0.0, &err));
}

/* The variance layer rides with the cells: a tile's variances land where
 * its heights do (NaN without a var array), a broken variance refuses the
 * whole tile, and a move exposes NaN (not declared) with the unknown cells. */
static void test_variance_layer(void **state)
{
    static float var_buf[N * N], h[16], v[16];
    fsa_terrain t;
    fsa_tile tile;
    int32_t k, w;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells_a, N * N, N, N, 0.5, 0.0, 0.0), FSA_OK);
    assert_true(isnan(fsa_terrain_variance(&t, 3, 3))); /* none attached */
    assert_int_equal(fsa_terrain_set_variance(&t, 3, 3, 1.0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_attach_variance(&t, var_buf, N * N - 1), FSA_E_CAPACITY);
    assert_int_equal(fsa_terrain_attach_variance(&t, var_buf, N * N), FSA_OK);
    for (k = 0; k < 16; ++k) {
        h[k] = 0.1f * (float)k;
        v[k] = 1e-4f * (float)k;
    }
    h[5] = NAN; /* not measured: its cell and variance stay as they were */
    tile.nx = tile.ny = 4;
    tile.cell_m = 0.5;
    tile.x0_m = 2.0;
    tile.y0_m = 1.0;
    tile.stamp_us = 7;
    tile.h = h;
    tile.var = v;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_int_equal(w, 15);
    /* tile (i, j) is map cell (4 + i, 2 + j) */
    assert_true(fsa_terrain_variance(&t, 4 + 2, 2 + 3) == (double)v[2 + 4 * 3]);
    assert_true(isnan(fsa_terrain_variance(&t, 4 + 1, 2 + 1))); /* h[5] unmeasured */
    assert_true(isnan(fsa_terrain_variance(&t, 0, 0)));
    v[9] = -1e-6f;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_E_ARG);
    v[9] = INFINITY;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_E_ARG);
    v[9] = NAN; /* unknown is fine */
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_true(isnan(fsa_terrain_variance(&t, 4 + 1, 2 + 2)));
    tile.var = NULL; /* a source without variances: NaN where it writes */
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &w), FSA_OK);
    assert_true(isnan(fsa_terrain_variance(&t, 4 + 2, 2 + 3)));
    assert_int_equal(fsa_terrain_set_variance(&t, 6, 5, 4e-4), FSA_OK);
    assert_true(fsa_terrain_variance(&t, 6, 5) == (double)(float)4e-4);
    assert_int_equal(fsa_terrain_set_variance(&t, 6, 5, -1.0), FSA_E_ARG);
    /* Rolling: the cell keeps its variance while in the map; exposed ones are NaN. */
    assert_int_equal(fsa_terrain_recenter(&t, t.x0_m + 0.5 * (N - 1) * 0.5 + 1.0,
                                          t.y0_m + 0.5 * (N - 1) * 0.5), FSA_OK);
    assert_true(fsa_terrain_variance(&t, 4, 5) == (double)(float)4e-4);
    assert_true(isnan(fsa_terrain_variance(&t, N - 1, 5)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quadratic_exact),   cmocka_unit_test(test_c1_across_cells),
        cmocka_unit_test(test_unknown),           cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_recenter_many_wraps), cmocka_unit_test(test_tiles_at_edges),
        cmocka_unit_test(test_block_ages),        cmocka_unit_test(test_memo_same_as_plain),
        cmocka_unit_test(test_memo_first_order_bound), cmocka_unit_test(test_variance_layer),
    };
    return cmocka_run_group_tests_name("terrain", tests, NULL, NULL);
}
