/* A program outside the fsa tree, built against the installed library with
 * pkg-config --cflags --libs fsa (tests/test_install.c): the default
 * configuration, a map centred at (0, 0), one flat tile over all of it on
 * the lattice the grid rule of fsa_governor_init gives, and one update of
 * a vehicle on a 10 m circle. Prints the result; exit 3 with the status when the
 * library refuses the governor (built with other FSA_* knobs). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fsa/governor.h"

static fsa_governor gov;
static float heights[FSA_GOV_MAP_DIM * FSA_GOV_MAP_DIM];

int main(void)
{
    fsa_governor_config cfg = fsa_governor_config_default();
    fsa_vehicle_state st;
    fsa_governor_output out;
    fsa_tile tile;
    fsa_status s;
    int32_t i, written = 0;

    s = fsa_governor_init(&gov, &cfg, 0.0, 0.0);
    if (s != FSA_OK) {
        printf("init: %s (%d)\n", fsa_status_str(s), (int)s);
        return 3;
    }
    for (i = 0; i < cfg.map_nx * cfg.map_ny; ++i) {
        heights[i] = 0.0f;
    }
    memset(&tile, 0, sizeof tile);
    tile.nx = cfg.map_nx;
    tile.ny = cfg.map_ny;
    tile.cell_m = cfg.cell_m;
    /* The grid rule: cell (0,0) at the lattice point nearest the centre
     * minus half the map. */
    tile.x0_m = floor(-0.5 * (cfg.map_nx - 1) + 0.5) * cfg.cell_m;
    tile.y0_m = floor(-0.5 * (cfg.map_ny - 1) + 0.5) * cfg.cell_m;
    tile.h = heights;
    s = fsa_governor_ingest(&gov, &tile, &written);
    if (s != FSA_OK) {
        printf("ingest: %s (%d)\n", fsa_status_str(s), (int)s);
        return 4;
    }
    memset(&st, 0, sizeof st);
    st.speed_mps = 5.0; /* on a 10 m circle */
    st.yaw_rate_rps = 0.5;
    s = fsa_governor_update(&gov, &st, 0, &out);
    printf("written %d cap %.17g reason %d flags %u n %d\n", (int)written, out.cap_mps,
           (int)out.reason, (unsigned)out.flags, (int)out.n_points);
    return s == FSA_OK ? 0 : 5;
}
