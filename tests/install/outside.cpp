// The outside C++ program of tests/test_install.c: outside.c's scenario
// (default configuration, a flat map, one update on a 10 m circle) in C++17, with the
// installed headers included as they are (their extern "C" guards make
// the library's symbols link), built with pkg-config --cflags --libs fsa.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "fsa/governor.h"

int main()
{
    fsa_governor_config cfg = fsa_governor_config_default();
    std::unique_ptr<fsa_governor> gov(new fsa_governor);
    fsa_status s = fsa_governor_init(gov.get(), &cfg, 0.0, 0.0);
    if (s != FSA_OK) {
        std::printf("init: %s (%d)\n", fsa_status_str(s), static_cast<int>(s));
        return 3;
    }
    std::vector<float> heights(static_cast<std::size_t>(cfg.map_nx) * static_cast<std::size_t>(cfg.map_ny), 0.0f);
    fsa_tile tile{};
    tile.nx = cfg.map_nx;
    tile.ny = cfg.map_ny;
    tile.cell_m = cfg.cell_m;
    tile.x0_m = std::floor(-0.5 * (cfg.map_nx - 1) + 0.5) * cfg.cell_m;
    tile.y0_m = std::floor(-0.5 * (cfg.map_ny - 1) + 0.5) * cfg.cell_m;
    tile.h = heights.data();
    int32_t written = 0;
    s = fsa_governor_ingest(gov.get(), &tile, &written);
    if (s != FSA_OK) {
        std::printf("ingest: %s (%d)\n", fsa_status_str(s), static_cast<int>(s));
        return 4;
    }
    fsa_vehicle_state st{};
    st.speed_mps = 5.0; // on a 10 m circle
    st.yaw_rate_rps = 0.5;
    fsa_governor_output out{};
    s = fsa_governor_update(gov.get(), &st, 0, &out);
    std::printf("written %d cap %.17g reason %d flags %u n %d\n", static_cast<int>(written),
                out.cap_mps, static_cast<int>(out.reason), static_cast<unsigned>(out.flags),
                static_cast<int>(out.n_points));
    return s == FSA_OK ? 0 : 5;
}
