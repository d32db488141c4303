/* A program outside the fsa tree, built against the installed library with
 * pkg-config --cflags --libs fsa (tests/test_install.c): the scenario of
 * scenario.h (the default configuration, a flat map, one update of a
 * vehicle on a 10 m circle). Prints the result; exit 3 with the status when
 * the library refuses the governor (built with other FSA_* knobs). */
#include <stdio.h>

#include "fsa/governor.h"
#include "scenario.h"

static fsa_governor gov;
static float heights[FSA_GOV_MAP_DIM * FSA_GOV_MAP_DIM];

int main(void)
{
    fsa_governor_output out;
    char line[256];
    int rc = scenario_run(&gov, heights, &out, line, sizeof line);
    fputs(line, stdout);
    return rc;
}
