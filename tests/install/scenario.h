/* The one scenario of tests/test_install.c's programs, shared by the
 * outside C and C++ programs (outside.c, outside.cpp: built against the
 * installed headers, so this header compiles as C99 and as C++17 and uses
 * the public API only), the core built from its sources with a too small
 * polygon bound (capacity.c) and test_install.c's reference run with the
 * tree's library:
 * the default configuration, a map centred at (0, 0), one flat tile over
 * all of it on the lattice the grid rule of fsa_governor_init gives, and
 * one update at t = 0 of a vehicle on a 10 m circle (5 m/s, 0.5 rad/s). */
#ifndef FSA_INSTALL_SCENARIO_H
#define FSA_INSTALL_SCENARIO_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fsa/governor.h"

/* The grid rule of fsa_governor_init for a map of n cells of cell_m
 * centred at 0: cell (0, 0) at the lattice point nearest the centre minus
 * half the map, m. Written from the rule, apart from the library's
 * (test_install.c compares the two). */
static inline double scenario_origin(int32_t n, double cell_m)
{
    return floor(-0.5 * (n - 1) + 0.5) * cell_m;
}

/* Run the scenario on g with heights (map_nx * map_ny floats of the
 * default configuration, zeroed here); *out is the update's output. The
 * line the programs print goes into line[size]: "written W cap C reason R
 * flags F n N" (cap to 17 digits), or the step that failed and its status.
 * Returns the programs' exit status: 0, 3 init refused (e.g. FSA_E_ABI:
 * built with other FSA_* knobs than the library), 4 ingest, 5 update. */
static inline int scenario_run(fsa_governor *g, float *heights, fsa_governor_output *out,
                               char *line, size_t size)
{
    fsa_governor_config cfg = fsa_governor_config_default();
    fsa_vehicle_state st;
    fsa_tile tile;
    fsa_status s;
    int32_t i, written = 0;
    s = fsa_governor_init(g, &cfg, 0.0, 0.0);
    if (s != FSA_OK) {
        snprintf(line, size, "init: %s (%d)\n", fsa_status_str(s), (int)s);
        return 3;
    }
    for (i = 0; i < cfg.map_nx * cfg.map_ny; ++i) {
        heights[i] = 0.0f;
    }
    /* Zero every field, those added later too. cppcheck's portability
     * note (C++ only: outside.cpp) is that all-zero bytes need not be 0.0;
     * they are in IEEE 754, which every target of the core has. */
    // cppcheck-suppress memsetClassFloat
    memset(&tile, 0, sizeof tile);
    tile.nx = cfg.map_nx;
    tile.ny = cfg.map_ny;
    tile.cell_m = cfg.cell_m;
    tile.x0_m = scenario_origin(cfg.map_nx, cfg.cell_m);
    tile.y0_m = scenario_origin(cfg.map_ny, cfg.cell_m);
    tile.h = heights;
    s = fsa_governor_ingest(g, &tile, &written);
    if (s != FSA_OK) {
        snprintf(line, size, "ingest: %s (%d)\n", fsa_status_str(s), (int)s);
        return 4;
    }
    // cppcheck-suppress memsetClassFloat
    memset(&st, 0, sizeof st);
    st.speed_mps = 5.0; /* on a 10 m circle */
    st.yaw_rate_rps = 0.5;
    s = fsa_governor_update(g, &st, 0, out);
    snprintf(line, size, "written %d cap %.17g reason %d flags %u n %d\n", (int)written,
             out->cap_mps, (int)out->reason, (unsigned)out->flags, (int)out->n_points);
    return s == FSA_OK ? 0 : 5;
}

#endif /* FSA_INSTALL_SCENARIO_H */
