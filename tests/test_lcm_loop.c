/* The fixed-rate control loop (ports/lcm/fsa_loop.h): when ticks and CAN
 * frames fall due, and what a late loop does. A late loop skips whole
 * periods only, so its ticks stay on the grid t0 + k * period of an on-time
 * loop (fsa-replay's); the tick it runs is the latest due, less than a
 * period old; it never bursts; frames keep their own grid. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "fsa_loop.h"

#define T0 1700000000000000LL
#define PERIOD_US 20000LL /* rate_hz = 50 */

static fsa_lcm_node *node;
static fsa_daemon_config cfg;
static fsa_loop loop;

static int setup(void **state)
{
    (void)state;
    cfg = fsa_daemon_config_default();
    assert_true(cfg.rate_hz == 50.0);
    node = malloc(sizeof *node);
    assert_non_null(node);
    assert_int_equal(fsa_lcm_node_init(node, &cfg.node), FSA_OK);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(node);
    return 0;
}

/* One tick at now_us; its time, which the status carries too. */
static int64_t tick(int64_t now_us, int *frame_due)
{
    fsa_loop_tick_out o;
    fsa_loop_tick(&loop, now_us, &o);
    assert_true(o.status.utime == o.t_us);
    assert_true(o.status.ticks_skipped == (int64_t)loop.skipped);
    if (frame_due != NULL) {
        *frame_due = o.frame_due;
    }
    return o.t_us;
}

/* On time (or late by less than a period): ticks at t0 + k * period, one
 * frame each (can_period = period), nothing skipped. */
static void test_on_time(void **state)
{
    int k, due;
    (void)state;
    fsa_loop_init(&loop, &cfg, node, T0);
    for (k = 0; k < 10; ++k) {
        /* called 0..19.999 ms after the tick fell due */
        assert_true(tick(T0 + k * PERIOD_US + (k * 2221) % PERIOD_US, &due) == T0 + k * PERIOD_US);
        assert_int_equal(due, 1);
    }
    assert_true(loop.ticks == 10 && loop.frames == 10 && loop.skipped == 0);
    assert_true(loop.next_tick_us == T0 + 10 * PERIOD_US);
}

/* Late by 2.5 periods: the two missed ticks are skipped, the latest due
 * (t0 + 3 periods) runs; the next is a period after it. Exactly one
 * period late skips exactly one. */
static void test_late_skips_whole_periods(void **state)
{
    (void)state;
    fsa_loop_init(&loop, &cfg, node, T0);
    assert_true(tick(T0, NULL) == T0);
    assert_true(tick(T0 + PERIOD_US + 5 * PERIOD_US / 2, NULL) == T0 + 3 * PERIOD_US);
    assert_true(loop.skipped == 2);
    assert_true(loop.next_tick_us == T0 + 4 * PERIOD_US);
    assert_true(tick(T0 + 5 * PERIOD_US, NULL) == T0 + 5 * PERIOD_US); /* 1 period late */
    assert_true(loop.skipped == 3 && loop.ticks == 3);
}

/* A deterministic pseudo-random schedule of call times (late by 0 to 4.5
 * periods, a 2 s stall among them): every tick is on the grid, later than
 * the last, at most the call time and less than a period before it; every
 * grid time up to the last tick is either ticked or skipped. */
static void test_random_lateness_stays_on_grid(void **state)
{
    uint32_t r = 12345u;
    int64_t prev = T0 - PERIOD_US, t, now;
    int k;
    (void)state;
    fsa_loop_init(&loop, &cfg, node, T0);
    for (k = 0; k < 2000; ++k) {
        r = r * 1664525u + 1013904223u;
        now = loop.next_tick_us + (int64_t)((r >> 8) % (uint32_t)(9 * PERIOD_US / 2));
        if (k == 1000) {
            now += 2000000;
        }
        t = tick(now, NULL);
        assert_true((t - T0) % PERIOD_US == 0);
        assert_true(t > prev);
        assert_true(t <= now && now - t < PERIOD_US);
        prev = t;
    }
    assert_true(loop.ticks + loop.skipped == (uint64_t)((prev - T0) / PERIOD_US) + 1);
    assert_true(loop.skipped >= 2000000 / PERIOD_US - 1);
}

/* Frames every 3 ticks (can_period 60 ms): on their grid t0 + 3k periods;
 * a frame whose tick is skipped goes out with the next tick run, and the
 * one after it is back on the frame grid (phase kept, never two frames in
 * one tick). */
static void test_frames_keep_their_grid(void **state)
{
    int due, k, frames = 0;
    int64_t t;
    (void)state;
    cfg.can_period_ms = 60.0;
    fsa_loop_init(&loop, &cfg, node, T0);
    for (k = 0; k < 7; ++k) { /* t0 .. t0 + 6 periods, on time */
        t = tick(T0 + k * PERIOD_US, &due);
        assert_int_equal(due, k % 3 == 0);
        frames += due;
    }
    assert_int_equal(frames, 3);
    /* Next due t0 + 7p; called at t0 + 10.5p: ticks 7..9 skipped (the frame
     * due at t0 + 9p with them), t0 + 10p runs and carries that frame. */
    t = tick(T0 + 21 * PERIOD_US / 2, &due);
    assert_true(t == T0 + 10 * PERIOD_US);
    assert_int_equal(due, 1);
    assert_true(loop.next_can_us == T0 + 12 * PERIOD_US); /* not t0 + 13p */
    assert_true(tick(T0 + 11 * PERIOD_US, &due) == T0 + 11 * PERIOD_US && due == 0);
    assert_true(tick(T0 + 12 * PERIOD_US, &due) == T0 + 12 * PERIOD_US && due == 1);
    assert_true(loop.frames == 5 && loop.skipped == 3);
}

/* The bus of test_dropped_sends: what a send hook let through. Sends k
 * with k % 3 == 1 fail (a full queue, ENOBUFS), and 10 .. 17 too (a link
 * down for 8 frames). */
typedef struct bus {
    uint8_t frame[64][8];
    int n, calls;
} bus;

static int flaky_send(void *ctx, const uint8_t frame[8], fsa_capframe_encoding r)
{
    bus *b = ctx;
    int k = b->calls++;
    /* the tick's encoding wrote a frame: one of the three ways */
    assert_true(r == FSA_CAPFRAME_EXACT || r == FSA_CAPFRAME_SATURATED || r == FSA_CAPFRAME_STOPPED);
    if (k % 3 == 1 || (k >= 10 && k < 18)) {
        return -105; /* ENOBUFS on Linux; any non-zero is a drop */
    }
    assert_true(b->n < 64);
    memcpy(b->frame[b->n++], frame, 8);
    return 0;
}

/* One frame encoding (fsa_loop_deliver): with sends dropped, the frames
 * logged (those it says went out) are the frames on the bus, byte for byte,
 * and their alive counter is continuous there (a drop gives its counter to
 * the next frame); without a bus every frame goes out, counters 0, 1, ... */
static void test_dropped_sends(void **state)
{
    static bus b;
    uint8_t log[64][8], c;
    fsa_cap_msg m;
    fsa_loop_tick_out o;
    int k, n_log = 0, drops = 0;
    (void)state;
    memset(&b, 0, sizeof b);
    fsa_loop_init(&loop, &cfg, node, T0);
    for (k = 0; k < 40; ++k) {
        fsa_loop_tick(&loop, T0 + k * PERIOD_US, &o);
        assert_true(o.frame_due); /* can_period = period */
        if (fsa_loop_deliver(&loop, &o, flaky_send, &b)) {
            memcpy(log[n_log++], o.frame, 8);
        } else {
            drops++;
        }
    }
    print_message("40 frames due, %d sends dropped, %d on the bus, %d logged\n", drops, b.n, n_log);
    assert_int_equal(b.calls, 40);
    assert_true(drops >= 8 + 8);
    assert_int_equal((int)loop.frames_dropped, drops);
    assert_int_equal(b.n, 40 - drops);
    assert_int_equal(n_log, b.n);
    for (k = 0; k < b.n; ++k) {
        assert_memory_equal(log[k], b.frame[k], 8);
        assert_int_equal(fsa_capframe_decode(b.frame[k], (uint16_t)cfg.can_data_id, &m, &c),
                         FSA_OK);
        assert_int_equal(c, k % 15);
    }
    /* No bus (fsa-replay, a log-only daemon): every frame, no gap. */
    fsa_loop_init(&loop, &cfg, node, T0);
    for (k = 0; k < 20; ++k) {
        fsa_loop_tick(&loop, T0 + k * PERIOD_US, &o);
        assert_int_equal(o.counter, k % 15);
        assert_int_equal(fsa_loop_deliver(&loop, &o, NULL, NULL), 1);
        assert_int_equal(fsa_capframe_decode(o.frame, (uint16_t)cfg.can_data_id, &m, &c),
                         FSA_OK);
        assert_int_equal(c, k % 15);
    }
    assert_int_equal((int)loop.frames_dropped, 0);
    /* No frame due: nothing delivered, nothing sent. */
    o.frame_due = 0;
    b.calls = 0;
    assert_int_equal(fsa_loop_deliver(&loop, &o, flaky_send, &b), 0);
    assert_int_equal(b.calls, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_on_time, setup, teardown),
        cmocka_unit_test_setup_teardown(test_late_skips_whole_periods, setup, teardown),
        cmocka_unit_test_setup_teardown(test_random_lateness_stays_on_grid, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frames_keep_their_grid, setup, teardown),
        cmocka_unit_test_setup_teardown(test_dropped_sends, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
