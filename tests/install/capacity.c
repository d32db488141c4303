/* Built by tests/test_install.c with the core's sources and a polygon
 * bound too small for a point's FSA (-DFSA_POLY_MAX_VERTS=4: the box
 * alone): the scenario of scenario.h must stop with FSA_REASON_CAPACITY,
 * not report unknown terrain. Prints cap, reason and flags. */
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
    if (rc != 0) {
        fputs(line, stdout);
        return rc;
    }
    printf("cap %.17g reason %d flags %u\n", out.cap_mps, (int)out.reason, (unsigned)out.flags);
    return 0;
}
