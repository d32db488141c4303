// The outside C++ program of tests/test_install.c: outside.c's scenario
// (scenario.h: default configuration, a flat map, one update on a 10 m
// circle) from C++17, with the governor and the map on the heap, and the
// installed headers included as they are (their extern "C" guards make the
// library's symbols link), built with pkg-config --cflags --libs fsa.
#include <cstdio>
#include <memory>
#include <vector>

#include "fsa/governor.h"
#include "scenario.h"

int main()
{
    fsa_governor_config cfg = fsa_governor_config_default();
    std::unique_ptr<fsa_governor> gov(new fsa_governor);
    std::vector<float> heights(static_cast<std::size_t>(cfg.map_nx) * static_cast<std::size_t>(cfg.map_ny));
    fsa_governor_output out{};
    char line[256];
    int rc = scenario_run(gov.get(), heights.data(), &out, line, sizeof line);
    std::fputs(line, stdout);
    return rc;
}
