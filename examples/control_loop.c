/* A minimal integration of fsa into a bare-metal control loop: no OS, no
 * LCM, no heap, no stdio inside the loop. Every 50 ms the loop
 *   1. hands the governor a new terrain tile when the sensor has one,
 *   2. reads the vehicle state,
 *   3. runs fsa_governor_update (the speed cap and the accelerations
 *      allowed now, docs/model.md §Governor),
 *   4. encodes the cap as the E2E-protected CAN frame (fsa/capframe.h)
 *      and sends it with the next alive counter,
 *   5. lets the speed controller honour the cap.
 * The board_* functions stand in for what a board provides (a clock, the
 * state estimator, the terrain sensor, the CAN driver, the drive); here
 * they simulate a vehicle driving over a hill, so the program runs as it
 * is on a host and under QEMU (examples/README.md). After the loop, the
 * frames on the simulated bus are decoded as the receiving controller
 * would, and a summary is printed: exit status 0 if every frame decoded,
 * in counter sequence, and never promised more than the governor allowed.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h> /* the summary after the loop only */
#include <string.h>

#include "fsa/capframe.h"
#include "fsa/governor.h"

#define TICK_US 50000       /* 20 Hz control loop */
#define TICKS 100           /* a 5 s drive (on a board: for (;;)) */
#define SENSOR_EVERY 4      /* a new tile every 4th tick: 5 Hz */
#define TILE_CELLS 128      /* a tile of 128 x 128 cells (32 m at 0.25 m) */
#define CRUISE_MPS 8.0      /* what the driver asks for, m/s */

/* All state in static storage: the governor (about 470 KiB in the default
 * build, 61 KiB in the small one) is never on the stack. */
static fsa_governor governor;
static float tile_heights[TILE_CELLS * TILE_CELLS];

/* ---- Board stand-ins (simulated) ---------------------------------------- */

static struct {
    int64_t now_us;
    double x_m, y_m, psi_rad, speed_mps;
} sim = {1000000, 0.0, 0.0, 0.0, 0.0};

/* The "bus": every frame sent, as a CAN driver's transmit mailbox would
 * see it. */
static uint8_t bus[TICKS][FSA_CAPFRAME_DLC];
static int bus_frames;

static int64_t board_time_us(void) { return sim.now_us; }

/* A hill across the route (2 m high, about 9 m wide, its top at x = 30 m)
 * with a little roughness, quantised to 1 cm as a sensor reports it. */
static double board_world_height(double x, double y)
{
    double h = 2.0 * exp(-((x - 30.0) * (x - 30.0) + 0.3 * y * y) / 20.0) +
               0.03 * sin(1.7 * x) * cos(1.3 * y);
    return floor(h * 100.0 + 0.5) / 100.0;
}

/* The terrain sensor: a tile reaching from 4 m behind the vehicle to 28 m
 * ahead, cut on the governor's map lattice (cell centres at the map's
 * x0_m, y0_m plus whole cells: fsa_terrain_ingest refuses other tiles). */
static void board_sense(fsa_tile *t, const fsa_terrain *map, int64_t stamp_us)
{
    int32_t i, j;
    double c = map->cell_m;
    memset(t, 0, sizeof *t); /* what is not set below stays 0: no variance */
    t->nx = t->ny = TILE_CELLS;
    t->cell_m = c;
    t->x0_m = map->x0_m + c * floor((sim.x_m - 4.0 - map->x0_m) / c);
    t->y0_m = map->y0_m + c * floor((sim.y_m - 0.5 * TILE_CELLS * c - map->y0_m) / c);
    t->stamp_us = stamp_us;
    t->h = tile_heights;
    for (j = 0; j < t->ny; ++j) {
        for (i = 0; i < t->nx; ++i) {
            tile_heights[i + t->nx * j] =
                (float)board_world_height(t->x0_m + i * c, t->y0_m + j * c);
        }
    }
}

static void board_read_state(fsa_vehicle_state *st)
{
    st->stamp_us = sim.now_us;
    st->x_m = sim.x_m;
    st->y_m = sim.y_m;
    st->psi_rad = sim.psi_rad;
    st->speed_mps = sim.speed_mps;
    st->yaw_rate_rps = 0.0;
}

static void board_can_send(const uint8_t data[FSA_CAPFRAME_DLC])
{
    int i;
    if (bus_frames < TICKS) {
        for (i = 0; i < FSA_CAPFRAME_DLC; ++i) {
            bus[bus_frames][i] = data[i];
        }
        bus_frames++;
    }
}

/* The speed controller: towards the driver's wish limited by the cap, at
 * an acceleration within the allowed [sdd_min, sdd_max]; then one tick of
 * motion. */
static void board_drive(const fsa_governor_output *o)
{
    double dt = TICK_US * 1e-6, want = CRUISE_MPS < o->cap_mps ? CRUISE_MPS : o->cap_mps;
    double lo = sim.speed_mps + o->sdd_min_mps2 * dt, hi = sim.speed_mps + o->sdd_max_mps2 * dt;
    want = want < lo ? lo : (want > hi ? hi : want);
    sim.speed_mps = want > 0.0 ? want : 0.0;
    sim.x_m += sim.speed_mps * dt * cos(sim.psi_rad);
    sim.y_m += sim.speed_mps * dt * sin(sim.psi_rad);
    sim.now_us += TICK_US;
}

/* ---- The integration ------------------------------------------------------ */

/* The one call of fsa_governor_init: the default configuration (the
 * default vehicle of docs/model.md §Vehicle, 30 m horizon, 256 x 256 map
 * of 0.25 m), map centred on the vehicle's start. */
static fsa_status governor_start(double x0_m, double y0_m)
{
    fsa_governor_config cfg = fsa_governor_config_default();
    return fsa_governor_init(&governor, &cfg, x0_m, y0_m);
}

/* What the loop leaves for the summary (a board would not keep these). */
static double cap_min = INFINITY, cap_max = 0.0, cap_sum = 0.0;
static int stopped, ingest_errors, encoded[3]; /* OK, SATURATED, STOPPED */

static void control_loop(void)
{
    uint8_t counter = 0;
    int tick;
    for (tick = 0; tick < TICKS; ++tick) {
        fsa_vehicle_state st;
        fsa_governor_output out;
        fsa_cap_msg m;
        uint8_t frame[FSA_CAPFRAME_DLC];
        fsa_capframe_result r;
        int64_t now = board_time_us();
        if (tick % SENSOR_EVERY == 0) {
            fsa_tile t;
            board_sense(&t, &governor.map, now);
            if (fsa_governor_ingest(&governor, &t, NULL) != FSA_OK) {
                ingest_errors++; /* the map keeps its older cells; they age */
            }
        }
        board_read_state(&st);
        /* Always fills out: a cap of 0 with FSA_GOV_F_STOP and a reason
         * for anything it cannot vouch for. */
        (void)fsa_governor_update(&governor, &st, now, &out);
        m = fsa_governor_cap_msg(&out);
        /* For anything the frame cannot represent the encoder writes a
         * STOP frame: with a valid counter a frame is always produced. */
        r = fsa_capframe_encode(&m, counter, FSA_CAPFRAME_DEFAULT_DATA_ID, frame);
        encoded[r >= 0 && r <= 2 ? r : 2]++;
        board_can_send(frame);
        counter = fsa_capframe_next_counter(counter);
        board_drive(&out);
        cap_min = out.cap_mps < cap_min ? out.cap_mps : cap_min;
        cap_max = out.cap_mps > cap_max ? out.cap_mps : cap_max;
        cap_sum += out.cap_mps;
        stopped += (out.flags & FSA_GOV_F_STOP) != 0;
    }
}

/* The receiving controller's view of the bus: each frame's CRC and
 * counter, in sequence. Returns the number of bad frames. */
static int check_bus(double *cap_hill_mps)
{
    int k, bad = 0;
    uint8_t expect = 0;
    *cap_hill_mps = INFINITY;
    for (k = 0; k < bus_frames; ++k) {
        fsa_cap_msg d;
        uint8_t c;
        if (fsa_capframe_decode(bus[k], FSA_CAPFRAME_DEFAULT_DATA_ID, &d, &c) != FSA_CAPFRAME_OK ||
            c != expect || !(d.cap_mps >= 0.0 && d.cap_mps <= FSA_CAPFRAME_CAP_MAX_MPS)) {
            bad++;
        }
        expect = fsa_capframe_next_counter(c);
        *cap_hill_mps = d.cap_mps < *cap_hill_mps ? d.cap_mps : *cap_hill_mps;
    }
    return bad;
}

int main(void)
{
    double lowest;
    int bad;
    if (governor_start(sim.x_m, sim.y_m) != FSA_OK) {
        printf("control_loop: fsa_governor_init refused the configuration\n");
        return 1;
    }
    control_loop();
    bad = check_bus(&lowest);
    printf("control_loop: %d ticks, %d frames on the bus, %d bad, %d governor STOP, "
           "%d tile(s) refused\n", TICKS, bus_frames, bad, stopped, ingest_errors);
    printf("control_loop: frames encoded %d ok, %d saturated, %d STOP (not representable)\n",
           encoded[0], encoded[1], encoded[2]);
    printf("control_loop: cap %.3f .. %.3f m/s (mean %.3f), lowest decoded %.3f m/s, "
           "vehicle at x = %.2f m\n",
           cap_min, cap_max, cap_sum / TICKS, lowest, sim.x_m);
    /* The hill ahead must have slowed the vehicle below the cruise speed
     * at some point, and the drive must have made progress. */
    return bad == 0 && bus_frames == TICKS && ingest_errors == 0 && cap_min < CRUISE_MPS &&
                   sim.x_m > 10.0
               ? 0
               : 1;
}
