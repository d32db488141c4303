/* A governor scene for the target and its host twin (scripts/target-test.sh):
 * fsa-bench's 256-point window (rolling terrain, a 256 x 256 map of 0.5 m,
 * points every 0.05 m, a left arc of curvature 0.02 1/m at 5 m/s), then a
 * the same window with the exact 3-D model, a 2 s drive at 20 Hz whose
 * every update is checked, encoded as the cap frame and decoded back, and
 * input the governor cannot vouch for.
 *
 * Printed for the comparison (scripts/target-compare.awk): every output
 * value as "VAL name value" (%.17g), the integers as "INT" lines and each
 * frame's bytes as a "FRAME" line. On the target, the instructions of the
 * updates as "INSN" lines (tests/target/insn.h: QEMU's -icount and a
 * CMSDK timer, calibrated by a loop of known length).
 *
 * The checks are properties, not recorded numbers: the cap is finite and
 * within [0, v_max], never above a window point's DSM, honourable (braking
 * or accelerating at the limits the FSAs allow stays inside every FSA),
 * and the frame never promises more than the governor allowed. */
#include "support.h"

#include <stdint.h>
#include <string.h>

#include "fsa/capframe.h"
#include "fsa/governor.h"
#include "insn.h"

#define MAP_DIM 256
#define CELL_M 0.5
#define STEP_M 0.05
#define POINTS 256
#define TILE 64
#define TICK_US 50000
#define DRIVE_TICKS 40

static fsa_governor gov; /* about 470 KiB: static, never on the stack */
static float tile_h[TILE * TILE];

/* fsa-bench's terrain: long waves up to about 0.3 slope, m. */
static double rolling(double x, double y)
{
    const double two_pi = 6.283185307179586;
    return 1.0 * sin(two_pi * x / 40.0) * cos(two_pi * y / 30.0) +
           0.5 * sin(two_pi * (x + y) / 25.0);
}

/* The one call of fsa_governor_init (its signature in one place). */
static fsa_status scene_init(const fsa_governor_config *c)
{
    return fsa_governor_init(&gov, c, 0.0, 0.0);
}

/* The 256-point configuration, the whole map sensed at stamp_us; the
 * vehicle's model as model says (NULL: the default, quasi-3D). */
static void setup(int64_t stamp_us, const fsa_vehicle_model *model)
{
    fsa_governor_config c = fsa_governor_config_default();
    int ti, tj, i, j;
    if (model != NULL) {
        c.vehicle.model = *model;
    }
    c.max_points = POINTS;
    c.step_m = STEP_M;
    c.horizon_m = (POINTS - 1) * STEP_M;
    c.map_nx = c.map_ny = MAP_DIM;
    c.cell_m = CELL_M;
    assert_int_equal(scene_init(&c), FSA_OK);
    for (tj = 0; tj < gov.map.ny; tj += TILE) {
        for (ti = 0; ti < gov.map.nx; ti += TILE) {
            fsa_tile t;
            memset(&t, 0, sizeof t); /* fields not set here stay 0 (no variance) */
            t.nx = t.ny = TILE;
            t.cell_m = gov.map.cell_m;
            t.x0_m = gov.map.x0_m + ti * t.cell_m; /* on the map's lattice */
            t.y0_m = gov.map.y0_m + tj * t.cell_m;
            t.stamp_us = stamp_us;
            t.h = tile_h;
            for (j = 0; j < TILE; ++j) {
                for (i = 0; i < TILE; ++i) {
                    tile_h[i + TILE * j] = (float)rolling(t.x0_m + i * t.cell_m, t.y0_m + j * t.cell_m);
                }
            }
            assert_int_equal(fsa_governor_ingest(&gov, &t, NULL), FSA_OK);
        }
    }
}

static void print_output(const fsa_governor_output *o)
{
    FSA_TEST_VALUE("cap_mps", o->cap_mps);
    FSA_TEST_VALUE("sdd_min_mps2", o->sdd_min_mps2);
    FSA_TEST_VALUE("sdd_max_mps2", o->sdd_max_mps2);
    FSA_TEST_VALUE("binding_s_m", o->binding_s_m);
    FSA_TEST_VALUE("window_end_s_m", o->window_end_s_m);
    print_message("INT reason %d flags 0x%x n_points %d binding_plane %d\n", (int)o->reason,
                  (unsigned)o->flags, (int)o->n_points, o->binding_plane);
}

/* The output's invariants and the window's: finite, in range, under every
 * DSM ahead, and honourable in both directions. */
static void check_output(const fsa_governor_output *o)
{
    double x;
    int k, brake;
    assert_true(isfinite(o->cap_mps) && isfinite(o->sdd_min_mps2) && isfinite(o->sdd_max_mps2));
    assert_true(o->cap_mps >= 0.0 && o->cap_mps <= gov.cfg.vehicle.v_max_mps);
    assert_true(o->sdd_min_mps2 <= o->sdd_max_mps2);
    if (o->flags & FSA_GOV_F_STOP) {
        assert_true(o->cap_mps == 0.0);
        return;
    }
    for (k = 0; k < gov.n; ++k) {
        FSA_TEST_VALUE("profile_cap", fsa_governor_profile_cap(&gov, k));
        assert_true(fsa_governor_profile_cap(&gov, k) <=
                    fsa_governor_point(&gov, k)->dsm_mps * (1.0 + 1e-6) + 1e-6);
    }
    for (brake = 0; brake <= 1; ++brake) {
        x = gov.K[0].hi;
        for (k = 0; k + 1 < gov.n; ++k) {
            fsa_polygon om;
            const fsa_window_point *wk = fsa_governor_point(&gov, k);
            double ds = fsa_governor_point(&gov, k + 1)->s_m - wk->s_m, lo, hi;
            int i;
            om.n = wk->n;
            for (i = 0; i < om.n; ++i) {
                om.u[i] = wk->u[i];
                om.x[i] = wk->x[i];
                om.label[i] = 0;
            }
            assert_true(fsa_reach_accel_range(&om, x, ds, gov.K[k + 1], &lo, &hi));
            assert_true(fsa_polygon_contains(&om, brake ? lo : hi, x, 1e-6 * (1.0 + x)));
            x += 2.0 * ds * (brake ? lo : hi);
            x = x < 0.0 ? 0.0 : x;
            assert_true(x <= gov.K[k + 1].hi * (1.0 + 1e-9) + 1e-9);
            x = x > gov.K[k + 1].hi ? gov.K[k + 1].hi : x; /* a controller tracks the cap */
        }
    }
}

/* Encode o as the cap frame with counter c, print it, decode it back: the
 * frame never promises more than o. */
static void check_frame(const fsa_governor_output *o, uint8_t c)
{
    fsa_cap_msg m, d;
    uint8_t data[FSA_CAPFRAME_DLC], back;
    fsa_capframe_result r;
    int i;
    m = fsa_governor_cap_msg(o);
    r = fsa_capframe_encode(&m, c, FSA_CAPFRAME_DEFAULT_DATA_ID, data);
    assert_true(r >= 0);
    print_message("FRAME");
    for (i = 0; i < FSA_CAPFRAME_DLC; ++i) {
        print_message(" %02x", data[i]);
    }
    print_message(" (%s)\n", fsa_capframe_result_str(r));
    assert_int_equal(fsa_capframe_decode(data, FSA_CAPFRAME_DEFAULT_DATA_ID, &d, &back), FSA_CAPFRAME_OK);
    assert_int_equal(back, c);
    assert_true(d.cap_mps <= o->cap_mps);
    assert_true(d.sdd_max_mps2 <= o->sdd_max_mps2 && d.sdd_min_mps2 >= o->sdd_min_mps2);
    assert_int_equal((d.flags & FSA_GOV_F_STOP) != 0, (o->flags & FSA_GOV_F_STOP) != 0);
}

static fsa_vehicle_state bench_state(int64_t t)
{
    fsa_vehicle_state s;
    s.stamp_us = t;
    s.x_m = 0.0;
    s.y_m = 0.0;
    s.psi_rad = 0.3;
    s.speed_mps = 5.0;
    s.yaw_rate_rps = 0.1;
    return s;
}

/* fsa-bench's window (256 points) with the vehicle's model as model says:
 * `warm` updates, then `measured` ones whose instructions are reported as
 * `what`; the last output checked and framed with counter c. */
static void update_256(const fsa_vehicle_model *model, int warm, int measured, const char *what,
                       uint8_t c)
{
    const int64_t now = 1000000;
    fsa_vehicle_state s = bench_state(now);
    fsa_governor_output o;
    int r;
    setup(now, model);
    for (r = 0; r < warm + measured; ++r) {
        uint32_t t0 = insn_start();
        assert_int_equal(fsa_governor_update(&gov, &s, now, &o), FSA_OK);
        if (r >= warm) {
            insn_report(what, insn_stop(t0), 1);
        }
    }
    print_output(&o);
    assert_int_equal(o.n_points, POINTS);
    assert_true(o.cap_mps > 1.0); /* gentle waves: a 12.75 m window lets the vehicle move */
    check_output(&o);
    check_frame(&o, c);
}

/* The quasi-3D model, as fsa-bench times it: 3 updates to warm, 3 measured. */
static void test_update_256(void **state)
{
    (void)state;
    update_256(NULL, 3, 3, "256-point update", 0);
}

/* The exact 3-D model (fsa-bench's: tricycle, inscribed 8-sided friction
 * pyramids): one update to warm, one measured. */
static void test_update_256_exact(void **state)
{
    fsa_vehicle_model m = fsa_vehicle_default().model;
    (void)state;
    m.kind = FSA_MODEL_EXACT3D;
    m.contacts = FSA_CONTACTS_TRICYCLE;
    m.friction = FSA_X3_INSCRIBED;
    m.friction_sides = 8;
    update_256(&m, 1, 1, "256-point update, exact 3-D model", 1);
}

/* A 2 s drive: the vehicle follows the arc at min(cap, 5 m/s); every
 * update checked and framed, counters in sequence. */
static void test_drive(void **state)
{
    const int64_t t0_us = 1000000;
    fsa_vehicle_state s = bench_state(t0_us);
    fsa_governor_output o;
    uint8_t counter = 0;
    uint32_t total = 0;
    int k;
    (void)state;
    setup(t0_us, NULL);
    for (k = 0; k < DRIVE_TICKS; ++k) {
        int64_t now = t0_us + (int64_t)k * TICK_US;
        double dt = TICK_US * 1e-6;
        uint32_t t0;
        s.stamp_us = now;
        t0 = insn_start();
        assert_int_equal(fsa_governor_update(&gov, &s, now, &o), FSA_OK);
        total += insn_stop(t0);
        print_output(&o);
        check_output(&o);
        check_frame(&o, counter);
        counter = fsa_capframe_next_counter(counter);
        s.speed_mps = o.cap_mps < 5.0 ? o.cap_mps : 5.0;
        s.x_m += s.speed_mps * dt * cos(s.psi_rad);
        s.y_m += s.speed_mps * dt * sin(s.psi_rad);
        s.psi_rad += s.yaw_rate_rps * dt;
        FSA_TEST_VALUE("x_m", s.x_m);
    }
    insn_report("drive update (mean)", total, DRIVE_TICKS);
    assert_true(s.x_m > 5.0); /* it did drive */
}

/* What the governor cannot vouch for: cap 0, STOP, and a STOP frame. */
static void test_unvouched(void **state)
{
    const int64_t now = 1000000;
    fsa_vehicle_state s = bench_state(now);
    fsa_governor_output o;
    (void)state;
    setup(now, NULL);
    s.x_m = NAN;
    assert_int_equal(fsa_governor_update(&gov, &s, now, &o), FSA_OK);
    print_output(&o);
    assert_true(o.cap_mps == 0.0 && (o.flags & FSA_GOV_F_STOP));
    assert_int_equal(o.reason, FSA_REASON_INVALID_POSE);
    check_output(&o);
    check_frame(&o, 3);
    s = bench_state(now - 10 * 1000000); /* 10 s old */
    assert_int_equal(fsa_governor_update(&gov, &s, now, &o), FSA_OK);
    print_output(&o);
    assert_int_equal(o.reason, FSA_REASON_STALE_POSE);
    check_frame(&o, 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_update_256),
        cmocka_unit_test(test_update_256_exact),
        cmocka_unit_test(test_drive),
        cmocka_unit_test(test_unvouched),
    };
    insn_calibrate();
    return cmocka_run_group_tests_name("governor_scene", tests, NULL, NULL);
}
