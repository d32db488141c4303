/* Synthetic worlds for the governor tests: a height function of (x, y)
 * and a sensor that delivers it over the governor's whole map. Needs
 * support.h (cmocka) and fsa/governor.h first. */
#ifndef FSA_TEST_WORLD_H
#define FSA_TEST_WORLD_H

#include <string.h>

/* Terrain height at world (x, y), m; NaN for unknown. */
typedef double (*world_fn)(double x, double y);

/* Ingest f over g's map as one tile stamped stamp_us: the cells with
 * x <= x_max (a sensor's reach), NaN beyond. buf holds buf_cells floats
 * (at least the map's cells). */
static void world_sense(fsa_governor *g, world_fn f, double x_max, int64_t stamp_us, float *buf,
                        size_t buf_cells)
{
    fsa_tile t;
    int32_t i, j, w;
    memset(&t, 0, sizeof t);
    t.nx = g->map.nx;
    t.ny = g->map.ny;
    t.cell_m = g->map.cell_m;
    t.x0_m = g->map.x0_m;
    t.y0_m = g->map.y0_m;
    t.stamp_us = stamp_us;
    t.h = buf;
    t.var = NULL;
    assert_true((size_t)t.nx * (size_t)t.ny <= buf_cells);
    for (j = 0; j < t.ny; ++j) {
        for (i = 0; i < t.nx; ++i) {
            double x = t.x0_m + i * t.cell_m, y = t.y0_m + j * t.cell_m;
            buf[i + t.nx * j] = x <= x_max ? (float)f(x, y) : NAN;
        }
    }
    assert_int_equal(fsa_governor_ingest(g, &t, &w), FSA_OK);
}

#endif
