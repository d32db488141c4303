/* The outside program of tests/test_install.c for the ports: the daemon's
 * configuration defaults (LCM port) and a cap frame through the CAN port's
 * header, built with pkg-config --cflags --libs fsa-lcm. */
#include <stdio.h>

#include "fsa_can.h"
#include "fsa_daemon_config.h"

int main(void)
{
    fsa_daemon_config c = fsa_daemon_config_default();
    printf("rate %.17g can_id 0x%X data_id 0x%X period %.17g\n", c.rate_hz, (unsigned)c.can_id,
           (unsigned)c.can_data_id, c.can_period_ms);
    return 0;
}
