/* Built by tests/test_install.c with the core's sources and a polygon
 * bound too small for a point's FSA (-DFSA_POLY_MAX_VERTS=4: the box
 * alone): the governor must stop with FSA_REASON_CAPACITY, not report
 * unknown terrain. Prints cap, reason and flags. */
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
    int32_t i;
    if (fsa_governor_init(&gov, &cfg, 0.0, 0.0) != FSA_OK) {
        return 3;
    }
    for (i = 0; i < cfg.map_nx * cfg.map_ny; ++i) {
        heights[i] = 0.0f;
    }
    memset(&tile, 0, sizeof tile);
    tile.nx = cfg.map_nx;
    tile.ny = cfg.map_ny;
    tile.cell_m = cfg.cell_m;
    tile.x0_m = gov.map.x0_m;
    tile.y0_m = gov.map.y0_m;
    tile.h = heights;
    if (fsa_governor_ingest(&gov, &tile, NULL) != FSA_OK) {
        return 4;
    }
    memset(&st, 0, sizeof st);
    st.speed_mps = 5.0;
    st.yaw_rate_rps = 0.5;
    if (fsa_governor_update(&gov, &st, 0, &out) != FSA_OK) {
        return 5;
    }
    printf("cap %.17g reason %d flags %u\n", out.cap_mps, (int)out.reason, (unsigned)out.flags);
    return 0;
}
