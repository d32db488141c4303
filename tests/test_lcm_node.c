/* LCM message validation: every rule hit by a crafted bad message, which is
 * counted under its reason and changes nothing; the cap stays safe. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, unlink */
#include "support.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include <string.h>

#include "fsa_daemon_config.h"
#include "fsa_lcm_node.h"

#define T0 1700000000000000LL

static fsa_lcm_node *node;
static unsigned char buf[16384]; /* a tile message is 8.2 KiB */

static fsa_lcm_pose_t pose_at(double x, double y, int64_t t)
{
    fsa_lcm_pose_t p;
    memset(&p, 0, sizeof p);
    p.utime = t;
    p.position[0] = x;
    p.position[1] = y;
    p.orientation[0] = 1.0;
    p.speed = 2.0;
    return p;
}

static int send_pose(const fsa_lcm_pose_t *p, int64_t now)
{
    int len = fsa_lcm_pose_t_encode(buf, 0, sizeof buf, p);
    return fsa_lcm_node_handle(node, FSA_LCM_POSE, buf, len, now);
}

/* A flat 32 x 32 tile with its south-west cell centre at (x0, y0). */
static fsa_lcm_heightmap_tile_t flat_tile(double x0, double y0, int64_t t)
{
    fsa_lcm_heightmap_tile_t m;
    int i;
    memset(&m, 0, sizeof m);
    m.utime = t;
    m.resolution = 0.2;
    m.origin[0] = x0;
    m.origin[1] = y0;
    m.nx = m.ny = 32;
    for (i = 0; i < 1024; ++i) {
        m.heights[i] = 0.0f;
    }
    return m;
}

static int send_tile(const fsa_lcm_heightmap_tile_t *m, int64_t now)
{
    int len = fsa_lcm_heightmap_tile_t_encode(buf, 0, sizeof buf, m);
    return fsa_lcm_node_handle(node, FSA_LCM_TILE, buf, len, now);
}

static int setup(void **state)
{
    fsa_lcm_node_config c = fsa_lcm_node_config_default();
    (void)state;
    c.gov.cell_m = 0.2; /* the tiles below are on a 0.2 m lattice */
    node = malloc(sizeof *node);
    assert_non_null(node);
    assert_int_equal(fsa_lcm_node_init(node, &c), FSA_OK);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(node);
    return 0;
}

/* Expect one more rejection for `why` and nothing else to change. */
#define EXPECT_REJECT(call, why)                                                  \
    do {                                                                          \
        uint32_t before_ = node->rejected[why], acc_[3];                          \
        fsa_vehicle_state st_ = node->state;                                      \
        memcpy(acc_, node->accepted, sizeof acc_);                                \
        assert_int_equal((call), -1);                                             \
        assert_int_equal(node->rejected[why], before_ + 1);                       \
        assert_memory_equal(acc_, node->accepted, sizeof acc_);                   \
        assert_memory_equal(&st_, &node->state, sizeof st_);                      \
    } while (0)

static void test_pose_rules(void **state)
{
    fsa_lcm_pose_t p = pose_at(0, 0, T0);
    fsa_governor_output o;
    (void)state;
    /* No pose yet: stop. */
    fsa_lcm_node_tick(node, T0, &o);
    assert_true(o.cap_mps == 0.0 && (o.flags & FSA_GOV_F_STOP));
    assert_int_equal(send_pose(&p, T0), 0);
    p.utime = T0 + 20000;
    p.position[0] = NAN;
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_NONFINITE);
    p = pose_at(0.05, 0, T0 + 20000);
    p.yaw_rate = INFINITY;
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_NONFINITE);
    p = pose_at(0.05, 0, T0 + 20000);
    p.orientation[0] = 0.9; /* |q| = 0.9 */
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_QUATERNION);
    p = pose_at(0.05, 0, T0 + 20000);
    p.speed = -0.5;
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_SPEED);
    p.speed = 1000.0;
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_SPEED);
    p = pose_at(0.05, 0, T0 + 1000000); /* 1 s ahead of now */
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_FUTURE);
    p = pose_at(0.05, 0, T0 - 500000); /* older than 200 ms */
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_TOO_OLD);
    p = pose_at(0.05, 0, T0 - 10000); /* older than the last accepted */
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_OUT_OF_ORDER);
    p = pose_at(30.0, 0, T0 + 20000); /* 30 m in 20 ms */
    EXPECT_REJECT(send_pose(&p, T0 + 20000), FSA_REJ_JUMP);
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_POSE, buf, 10, T0 + 20000), FSA_REJ_DECODE);
    memset(buf, 0xA5, 64); /* wrong fingerprint */
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_POSE, buf, 64, T0 + 20000), FSA_REJ_DECODE);
    /* A good one still gets through. */
    p = pose_at(0.05, 0, T0 + 20000);
    assert_int_equal(send_pose(&p, T0 + 20000), 0);
    assert_int_equal(node->accepted[0], 2);
    /* After the last pose went stale, a big jump is a relocalisation. */
    p = pose_at(30.0, 0, T0 + 1000000);
    assert_int_equal(send_pose(&p, T0 + 1000000), 0);
}

/* Rejections are also counted per channel, with the last reason, so the
 * tools can say which channel gets nothing through and why (the hints name
 * the cure: --clock log, the config key). */
static void test_rejections_by_channel(void **state)
{
    fsa_lcm_heightmap_tile_t m = flat_tile(0.0, 0.0, T0);
    fsa_lcm_pose_t p = pose_at(0, 0, T0);
    (void)state;
    assert_int_equal(send_pose(&p, T0), 0);
    m.resolution = 0.25;
    assert_int_equal(send_tile(&m, T0), -1);
    assert_int_equal(send_tile(&m, T0), -1);
    assert_int_equal(node->rejected_kind[FSA_LCM_TILE], 2);
    assert_int_equal(node->last_reject[FSA_LCM_TILE], FSA_REJ_RESOLUTION);
    assert_int_equal(node->rejected_kind[FSA_LCM_POSE], 0);
    p.utime = T0 - 10000000; /* 10 s old */
    assert_int_equal(send_pose(&p, T0), -1);
    assert_int_equal(node->rejected_kind[FSA_LCM_POSE], 1);
    assert_int_equal(node->last_reject[FSA_LCM_POSE], FSA_REJ_TOO_OLD);
    assert_int_equal(node->rejected_kind[FSA_LCM_TILE], 2);
    assert_non_null(strstr(fsa_lcm_reject_hint(FSA_REJ_RESOLUTION), "[map] cell_m"));
    assert_non_null(strstr(fsa_lcm_reject_hint(FSA_REJ_LATTICE), "[map] cell_m"));
    assert_non_null(strstr(fsa_lcm_reject_hint(FSA_REJ_TOO_OLD), "--clock log"));
    assert_non_null(strstr(fsa_lcm_reject_hint(FSA_REJ_FUTURE), "--clock log"));
    assert_string_equal(fsa_lcm_reject_hint(FSA_REJ_COUNT), "?");
    assert_string_equal(fsa_lcm_kind_name(FSA_LCM_TILE), "tile");
}

static void test_tile_rules(void **state)
{
    fsa_lcm_heightmap_tile_t m = flat_tile(0.0, 0.0, T0);
    fsa_lcm_pose_t p = pose_at(0, 0, T0);
    (void)state;
    assert_int_equal(send_pose(&p, T0), 0);
    assert_int_equal(send_tile(&m, T0), 0);
    m.nx = 0;
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_TILE_SIZE);
    m.nx = 33;
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_TILE_SIZE);
    m = flat_tile(0.0, 0.0, T0);
    m.resolution = 0.25;
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_RESOLUTION);
    m = flat_tile(0.1, 0.0, T0); /* half a cell off the lattice */
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_LATTICE);
    m = flat_tile(0.0, 0.0, T0);
    m.origin[1] = NAN;
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_NONFINITE);
    m = flat_tile(0.0, 0.0, T0);
    m.heights[77] = INFINITY;
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_NONFINITE);
    m = flat_tile(0.0, 0.0, T0);
    m.variance[40] = -1e-6f; /* a variance is >= 0 */
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_VARIANCE);
    m.variance[40] = INFINITY;
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_VARIANCE);
    m = flat_tile(0.0, 0.0, T0 + 5000000);
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_FUTURE);
    m = flat_tile(0.0, 0.0, T0 - 10000000);
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_TOO_OLD);
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_TILE, buf, 100, T0), FSA_REJ_DECODE);
    /* NaN heights are unknown, not an error. */
    m = flat_tile(6.4, 0.0, T0);
    m.heights[5] = NAN;
    m.variance[6] = NAN; /* an unknown variance is not an error either */
    assert_int_equal(send_tile(&m, T0), 0);
    assert_int_equal(node->accepted[1], 2);
}

static void test_path_rules(void **state)
{
    fsa_lcm_planned_path_t m;
    int len;
    (void)state;
    memset(&m, 0, sizeof m);
    m.utime = T0;
    m.n = 1;
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), FSA_REJ_PATH);
    m.n = 3;
    m.x[1] = 1.0;
    m.x[2] = 1.0; /* repeated vertex */
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), FSA_REJ_PATH);
    m.x[2] = NAN;
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), FSA_REJ_NONFINITE);
    m.x[2] = 2.0;
    m.utime = T0 - 1000001; /* older than plan_max_age (1 s) */
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), FSA_REJ_TOO_OLD);
    m.utime = T0 + 50001; /* beyond future_tol */
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), FSA_REJ_FUTURE);
    assert_false(node->gov.has_plan);
    m.utime = T0 - 1000000; /* exactly the limit: still accepted */
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    assert_int_equal(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), 0);
    assert_true(node->gov.has_plan);
    assert_int_equal(node->accepted[2], 1);
}

/* A planned path 3 m long, straight ahead of a vehicle at the origin,
 * stamped T0: the governor follows it and the cap lets the vehicle stop by
 * its end (PLAN_END). No newer plan comes; poses and terrain stay fresh.
 * Every tick up to plan_max_age (1 s) still uses the plan; the first tick
 * after it drops the plan and uses the extrapolated arc (flag PLAN off, the
 * full look-ahead over flat ground: a higher cap), and counts it. */
static void test_stale_plan_dropped(void **state)
{
    fsa_lcm_planned_path_t m;
    fsa_lcm_governor_status_t msg;
    fsa_governor_output o;
    int64_t t, last_plan_tick = 0, first_arc_tick = 0;
    double plan_cap = 0.0;
    int len, i, j;
    (void)state;
    for (j = -3; j < 3; ++j) {
        for (i = -3; i < 3; ++i) {
            fsa_lcm_heightmap_tile_t tile = flat_tile(i * 6.4, j * 6.4, T0);
            assert_int_equal(send_tile(&tile, T0), 0);
        }
    }
    memset(&m, 0, sizeof m);
    m.utime = T0;
    m.n = 4;
    for (i = 0; i < 4; ++i) {
        m.x[i] = 1.0 * i;
    }
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    assert_int_equal(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), 0);
    for (t = T0; t <= T0 + 1200000; t += 20000) {
        fsa_lcm_pose_t p = pose_at(0, 0, t);
        assert_int_equal(send_pose(&p, t), 0);
        fsa_lcm_node_tick(node, t, &o);
        fsa_lcm_node_status(node, &o, t, &msg);
        assert_true(o.cap_mps > 1.0 && !(o.flags & FSA_GOV_F_STOP)); /* drives throughout */
        if (t - T0 <= 1000000) {
            assert_true(o.flags & FSA_GOV_F_PLAN);
            assert_int_equal(o.reason, FSA_REASON_PLAN_END);
            assert_true(msg.plan_utime == T0);
            assert_int_equal(msg.plans_expired, 0);
            plan_cap = o.cap_mps;
            last_plan_tick = t;
        } else {
            assert_false(o.flags & FSA_GOV_F_PLAN);
            assert_false(node->gov.has_plan);
            assert_true(o.reason != FSA_REASON_PLAN_END);
            assert_true(o.cap_mps > plan_cap + 1.0);
            assert_true(msg.plan_utime == 0);
            assert_int_equal(msg.plans_expired, 1); /* once, not per tick */
            if (first_arc_tick == 0) {
                first_arc_tick = t;
            }
        }
    }
    print_message("plan (3 m, stamped T0): cap %.3f m/s with it, last used at +%.0f ms; the arc "
                  "from +%.0f ms: cap %.3f m/s\n", plan_cap, (last_plan_tick - T0) / 1000.0,
                  (first_arc_tick - T0) / 1000.0, o.cap_mps);
    assert_true(first_arc_tick == T0 + 1020000);
    assert_int_equal(node->rejected[FSA_REJ_TOO_OLD], 0); /* expiry is not a rejection */
}

/* With terrain and a pose, a cap > 0; a pose gone stale stops the vehicle
 * at the very next tick. */
/* A pose at the origin and flat tiles around it, all stamped T0, then a
 * tick 20 ms later. */
static void feed_flat_and_tick(fsa_governor_output *o)
{
    fsa_lcm_pose_t p = pose_at(0, 0, T0);
    int i, j;
    assert_int_equal(send_pose(&p, T0), 0);
    for (j = -3; j < 3; ++j) {
        for (i = -3; i < 3; ++i) {
            fsa_lcm_heightmap_tile_t m = flat_tile(i * 6.4, j * 6.4, T0);
            assert_int_equal(send_tile(&m, T0), 0);
        }
    }
    fsa_lcm_node_tick(node, T0 + 20000, o);
}

static void test_stale_pose_stops(void **state)
{
    fsa_governor_output o;
    (void)state;
    feed_flat_and_tick(&o);
    assert_true(o.cap_mps > 5.0);
    fsa_lcm_node_tick(node, T0 + 200000 + 1, &o);
    assert_true(o.cap_mps == 0.0 && (o.flags & FSA_GOV_F_STALE_POSE));
    assert_int_equal(o.reason, FSA_REASON_STALE_POSE);
}

/* Found by fuzz_lcm: the first message an off-lattice tile placed the map
 * (map_ready, the governor re-initialised around it) before the ingest
 * rejected it; a rejected message must change nothing. */
static void test_first_tile_off_lattice_changes_nothing(void **state)
{
    fsa_lcm_heightmap_tile_t m = flat_tile(0.1, 0.0, T0); /* half a cell off */
    fsa_governor *fresh = malloc(sizeof *fresh);
    (void)state;
    assert_non_null(fresh);
    memcpy(fresh, &node->gov, sizeof *fresh);
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_LATTICE);
    assert_int_equal(node->map_ready, 0);
    assert_memory_equal(fresh, &node->gov, sizeof *fresh);
    free(fresh);
    /* The next good tile places the map as usual. */
    m = flat_tile(0.2, 0.0, T0);
    assert_int_equal(send_tile(&m, T0), 0);
    assert_int_equal(node->map_ready, 1);
}

/* Found by fuzz_lcm: a path rejected for repeated vertices cleared the
 * plan in force (fsa_governor_set_plan clears on error). It is now fitted
 * on the side first: the old plan stays. */
static void test_rejected_path_keeps_plan(void **state)
{
    fsa_lcm_planned_path_t m;
    int len;
    (void)state;
    memset(&m, 0, sizeof m);
    m.utime = T0;
    m.n = 3;
    m.x[1] = 1.0;
    m.x[2] = 2.0;
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    assert_int_equal(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), 0);
    assert_true(node->gov.has_plan);
    m.x[2] = 1.0; /* repeated vertex */
    len = fsa_lcm_planned_path_t_encode(buf, 0, sizeof buf, &m);
    EXPECT_REJECT(fsa_lcm_node_handle(node, FSA_LCM_PATH, buf, len, T0), FSA_REJ_PATH);
    assert_true(node->gov.has_plan);
    assert_close_abs(node->gov.plan.knots[1].x[0], 1.0, 1e-12);
}

/* Stamps anywhere in int64 (now - utime overflowed for utime near
 * INT64_MIN: undefined, an abort under UBSan). */
static void test_extreme_stamps(void **state)
{
    fsa_lcm_pose_t p = pose_at(0, 0, INT64_MIN);
    fsa_lcm_heightmap_tile_t m = flat_tile(0.0, 0.0, INT64_MIN + 5);
    (void)state;
    EXPECT_REJECT(send_pose(&p, T0), FSA_REJ_TOO_OLD);
    p.utime = INT64_MAX;
    EXPECT_REJECT(send_pose(&p, T0), FSA_REJ_FUTURE);
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_TOO_OLD);
    m.utime = INT64_MAX;
    EXPECT_REJECT(send_tile(&m, T0), FSA_REJ_FUTURE);
    assert_int_equal(node->map_ready, 0);
}

/* A daemon config of the default vehicle (its [vehicle] section, open, so
 * that extra may add keys to it) and extra, read from a scratch file: the
 * reader's status. */
static fsa_file_status read_config(const char *extra, fsa_daemon_config *c, fsa_file_error *err)
{
    char path[] = "/tmp/fsa-test-cfg-XXXXXX";
    int fd = mkstemp(path);
    FILE *f;
    fsa_file_status st;
    assert_true(fd >= 0);
    f = fdopen(fd, "w");
    assert_non_null(f);
    fputs("[vehicle]\nmass = 300\nwheelbase = 1.6\ntrack = 1.2\ncg_behind_front = 0.8\n"
          "cg_height = 0.6\nixx = 50\niyy = 80\nizz = 90\nmu_x = 0.8\nmu_y = 0.7\n"
          "v_max = 10\n", f);
    fputs(extra, f);
    fclose(f);
    st = fsa_daemon_config_read(path, c, err);
    unlink(path);
    return st;
}

/* Found by fuzz_ini: [limits] ages beyond int64 microseconds (1e300 ms)
 * were converted to int64_t (undefined); quat_tol = 0 or a negative
 * max_jump_m passed the file check and failed later in
 * fsa_lcm_node_init. All are now errors of the config file. */
/* The node holds a governor: a caller built with other knobs is refused
 * before the node is written (a smaller struct than the library's would be
 * overrun by the library's memset and map). */
static void test_node_abi_refused(void **state)
{
    fsa_lcm_node_config c = fsa_lcm_node_config_default();
    (void)state;
    node->map_ready = 7; /* a marker the refused calls must not touch */
    assert_int_equal(fsa_lcm_node_init_abi(node, sizeof *node - 8, FSA_BUILD_SIGNATURE, &c),
                     FSA_E_ABI);
    assert_int_equal(fsa_lcm_node_init_abi(node, sizeof *node, FSA_BUILD_SIGNATURE ^ 4u, &c),
                     FSA_E_ABI);
    assert_int_equal(node->map_ready, 7);
    assert_int_equal(fsa_lcm_node_init(node, &c), FSA_OK);
    assert_int_equal(node->map_ready, 0);
}

static void test_daemon_config_ranges(void **state)
{
    static const char *const bad[] = {
        "[limits]\npose_max_age_ms = 1e300\n", "[limits]\nterrain_max_age_ms = -1\n",
        "[limits]\nfuture_tolerance_ms = 1e30\n", "[limits]\nquat_tol = 0\n",
        "[limits]\nmax_jump_m = -1\n", "[limits]\nplan_max_age_ms = 0\n",
        "[limits]\nplan_max_age_ms = 1e300\n"};
    fsa_daemon_config c;
    fsa_file_error err;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        assert_int_equal(read_config(bad[i], &c, &err), FSA_FILE_E_INPUT);
        assert_non_null(strstr(err.msg, "[limits]"));
    }
    assert_int_equal(read_config("", &c, &err), FSA_FILE_OK);
    assert_true(c.node.plan_max_age_us == 1000000); /* the documented default */
    /* The key reaches the node's config. */
    assert_int_equal(read_config("[limits]\nplan_max_age_ms = 250\n", &c, &err), FSA_FILE_OK);
    assert_true(c.node.plan_max_age_us == 250000);
    /* [vehicle] wheel_radius reaches the governor's vehicle (default 0). */
    assert_true(c.node.gov.vehicle.wheel_radius_m == 0.0);
    assert_int_equal(read_config("wheel_radius = 0.3\n", &c, &err), FSA_FILE_OK);
    assert_true(c.node.gov.vehicle.wheel_radius_m == 0.3);
    assert_int_equal(read_config("wheel_radius = -1\n", &c, &err), FSA_FILE_E_INPUT);
    assert_non_null(strstr(err.msg, "wheel_radius"));
#if FSA_GOV_CONDITION
    /* [window] path_curvature_tol reaches the governor (default 0), in
     * [0, 0.5] 1/m; NaN and negatives are errors naming the key. */
    assert_int_equal(read_config("", &c, &err), FSA_FILE_OK);
    assert_true(c.node.gov.path_curvature_tol_m1 == 0.0);
    assert_int_equal(read_config("[window]\npath_curvature_tol = 0.065\n", &c, &err), FSA_FILE_OK);
    assert_true(c.node.gov.path_curvature_tol_m1 == 0.065);
    assert_int_equal(read_config("[window]\npath_curvature_tol = 0.5\n", &c, &err), FSA_FILE_OK);
    assert_int_equal(read_config("[window]\npath_curvature_tol = -0.01\n", &c, &err), FSA_FILE_E_INPUT);
    assert_non_null(strstr(err.msg, "path_curvature_tol"));
    assert_int_equal(read_config("[window]\npath_curvature_tol = 0.6\n", &c, &err), FSA_FILE_E_INPUT);
    assert_non_null(strstr(err.msg, "path_curvature_tol"));
    assert_int_equal(read_config("[window]\npath_curvature_tol = nan\n", &c, &err), FSA_FILE_E_INPUT);
#endif
#if FSA_GOV_HOLD_ROBUST
    /* [control] hold_ms reaches the governor as hold_us (default 0: none),
     * in [0, 1000] ms; beyond, negative or NaN: an error naming the key. */
    assert_int_equal(read_config("", &c, &err), FSA_FILE_OK);
    assert_true(c.node.gov.hold_us == 0);
    assert_int_equal(read_config("[control]\nhold_ms = 150\n", &c, &err), FSA_FILE_OK);
    assert_true(c.node.gov.hold_us == 150000);
    assert_int_equal(read_config("[control]\nhold_ms = 1001\n", &c, &err), FSA_FILE_E_INPUT);
    assert_non_null(strstr(err.msg, "hold_ms"));
    assert_int_equal(read_config("[control]\nhold_ms = -1\n", &c, &err), FSA_FILE_E_INPUT);
    assert_int_equal(read_config("[control]\nhold_ms = nan\n", &c, &err), FSA_FILE_E_INPUT);
#endif
    /* [window] plan_spline reaches the governor: natural by default, local
     * when asked; anything else is an error naming the key. */
    assert_int_equal(read_config("", &c, &err), FSA_FILE_OK);
    assert_int_equal(c.node.gov.plan_spline, FSA_SPLINE_NATURAL);
    assert_int_equal(read_config("[window]\nplan_spline = local\n", &c, &err), FSA_FILE_OK);
    assert_int_equal(c.node.gov.plan_spline, FSA_SPLINE_LOCAL);
    assert_int_equal(read_config("[window]\nplan_spline = natural\n", &c, &err), FSA_FILE_OK);
    assert_int_equal(c.node.gov.plan_spline, FSA_SPLINE_NATURAL);
    assert_int_equal(read_config("[window]\nplan_spline = cubic\n", &c, &err), FSA_FILE_E_INPUT);
    assert_non_null(strstr(err.msg, "plan_spline"));
}

/* The [can] keys, one table: period_ms must be a whole multiple of the
 * control period (frames go out on control ticks: 10 ms at 50 Hz was sent
 * every 20 ms, 30 ms alternated 20 and 40 ms); id 0..0x7FF is standard,
 * 0x800..0x1FFFFFFF a 29-bit extended ID (as the CAN port and
 * fsa-can-monitor --id take it). A bad value is an error naming its key. */
static void test_daemon_config_can_keys(void **state)
{
    static const struct {
        const char *text;
        int ok;
        const char *key; /* named by the error */
        int id;          /* can_id read, or -1: not checked */
    } cases[] = {
        {"[can]\nperiod_ms = 10\n", 0, "[can] period_ms", -1},
        {"[can]\nperiod_ms = 30\n", 0, "[can] period_ms", -1},
        {"[can]\nperiod_ms = 20.5\n", 0, "[can] period_ms", -1},
        {"[can]\nperiod_ms = 20\n", 1, "", -1},
        {"[can]\nperiod_ms = 40\n", 1, "", -1},
        {"[control]\nrate_hz = 100\n[can]\nperiod_ms = 10\n", 1, "", -1},
        {"[control]\nrate_hz = 3\n[can]\nperiod_ms = 1000\n", 1, "", -1}, /* 333 333 us ticks */
        {"[can]\nid = 0x3A0\n", 1, "", 0x3A0},
        {"[can]\nid = 0x7FF\n", 1, "", 0x7FF},
        {"[can]\nid = 0x800\n", 1, "", 0x800},
        {"[can]\nid = 0x18FEF1A0\n", 1, "", 0x18FEF1A0},
        {"[can]\nid = 0x1FFFFFFF\n", 1, "", 0x1FFFFFFF},
        {"[can]\nid = 0x20000000\n", 0, "[can] id", -1},
        {"[can]\nid = -1\n", 0, "[can] id", -1},
    };
    fsa_daemon_config c;
    fsa_file_error err;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        if (cases[i].ok) {
            assert_int_equal(read_config(cases[i].text, &c, &err), FSA_FILE_OK);
            if (cases[i].id >= 0) {
                assert_int_equal(c.can_id, cases[i].id);
            }
        } else {
            assert_int_equal(read_config(cases[i].text, &c, &err), FSA_FILE_E_INPUT);
            assert_non_null(strstr(err.msg, cases[i].key));
        }
    }
}

/* The model keys of the daemon config reach the governor and its LCM
 * status: the exact four-wheel model on flat ground gives a positive cap
 * bound by the exact model or by nothing (v_max), and status.model = 1. */
static void test_daemon_config_model(void **state)
{
    fsa_daemon_config c;
    fsa_file_error err;
    fsa_governor_output o;
    fsa_lcm_governor_status_t msg;
    (void)state;
    /* More [vehicle] keys after the default vehicle's. */
    assert_int_equal(read_config("model = exact3d\ncontacts = four\nfriction = inscribed\n"
                                 "friction_sides = 8\n[map]\ncell_m = 0.2\n",
                                 &c, &err),
                     FSA_FILE_OK);
    assert_int_equal(c.node.gov.vehicle.model.kind, FSA_MODEL_EXACT3D);
    assert_int_equal(c.node.gov.vehicle.model.contacts, FSA_CONTACTS_FOUR);
    assert_int_equal(fsa_lcm_node_init(node, &c.node), FSA_OK);
    feed_flat_and_tick(&o);
    assert_true(o.cap_mps > 5.0);
    fsa_lcm_node_status(node, &o, T0 + 20000, &msg);
    assert_int_equal(msg.model, FSA_MODEL_EXACT3D);
    assert_true(msg.binding_plane == FSA_LIMIT_EXACT3D || msg.binding_plane == FSA_LIMIT_NONE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_pose_rules, setup, teardown),
        cmocka_unit_test_setup_teardown(test_tile_rules, setup, teardown),
        cmocka_unit_test_setup_teardown(test_rejections_by_channel, setup, teardown),
        cmocka_unit_test_setup_teardown(test_path_rules, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stale_pose_stops, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stale_plan_dropped, setup, teardown),
        cmocka_unit_test_setup_teardown(test_first_tile_off_lattice_changes_nothing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_rejected_path_keeps_plan, setup, teardown),
        cmocka_unit_test_setup_teardown(test_extreme_stamps, setup, teardown),
        cmocka_unit_test_setup_teardown(test_node_abi_refused, setup, teardown),
        cmocka_unit_test(test_daemon_config_ranges),
        cmocka_unit_test(test_daemon_config_can_keys),
        cmocka_unit_test_setup_teardown(test_daemon_config_model, setup, teardown),
    };
    return cmocka_run_group_tests_name("lcm_node", tests, NULL, NULL);
}
