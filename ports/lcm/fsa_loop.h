/**
 * @file fsa_loop.h
 * @brief The fixed-rate control loop shared by fsa-governor (wall or log
 *        clock, live LCM) and fsa-replay (log time, eventlog): when ticks
 *        fall due, what each tick produces (governor verdict, status
 *        message, and the CAN speed-cap frame when its period is due).
 *
 * Deterministic: given the same messages at the same times, the same
 * ticks produce byte-identical outputs.
 *
 * Return values: README "Error conventions" (the ports' conventions in
 * one place).
 */
#ifndef FSA_LOOP_H
#define FSA_LOOP_H

#include <stdint.h>

#include "fsa/capframe.h"
#include "fsa_daemon_config.h"
#include "fsa_lcm_node.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fsa_loop {
    const fsa_daemon_config *cfg;
    fsa_lcm_node *node;
    int64_t period_us;      /**< control period */
    int64_t can_period_us;  /**< CAN frame period */
    int64_t next_tick_us;   /**< when the next tick is due */
    int64_t next_can_us;    /**< when the next frame is due */
    uint8_t counter;        /**< E2E alive counter of the next frame, 0..14: the one
                                 counter of the frames (fsa_loop_deliver) */
    uint64_t ticks, frames; /**< done so far (frames: due) */
    uint64_t frames_dropped; /**< due frames whose send failed (fsa_loop_deliver) */
    uint64_t skipped;       /**< ticks skipped because the loop ran late */
} fsa_loop;

typedef struct fsa_loop_tick_out {
    int64_t t_us;                   /**< the tick's time */
    fsa_governor_output gov;        /**< the governor's verdict */
    fsa_lcm_governor_status_t status; /**< the status message */
    int frame_due;                  /**< 1 if a CAN frame goes out this tick */
    uint8_t frame[8];               /**< its payload (classic CAN, DLC 8) */
    uint8_t counter;                /**< its alive counter */
    fsa_capframe_result frame_result; /**< its encoding's result (fsa_capframe_encode) */
} fsa_loop_tick_out;

/** Sends a frame's payload (r: its encode result); 0 if it went out, else
 *  non-zero (a negative errno for the CAN port: fsa_can_port_send_frame). */
typedef int (*fsa_loop_send_fn)(void *ctx, const uint8_t frame[8], fsa_capframe_result r);

/** Start the loop with the first tick at t0_us. */
void fsa_loop_init(fsa_loop *l, const fsa_daemon_config *cfg, fsa_lcm_node *node, int64_t t0_us);

/**
 * Run the tick due at l->next_tick_us (call when now_us >= it) and schedule
 * the next one, a period later. Called a period or more late (now_us -
 * next_tick_us >= period), it skips the missed ticks (counted in skipped)
 * and runs the latest one due instead, at the grid time in
 * (now_us - period, now_us]: the loop never bursts, and every tick time is
 * t0 + k * period, whatever the lateness, so a late loop's ticks stay at the
 * times of an on-time one (fsa-replay's). The frame is the cap of this
 * tick's verdict; frames go out at t0 + k * can_period (the first tick at or
 * after each). O(1); no allocation.
 */
void fsa_loop_tick(fsa_loop *l, int64_t now_us, fsa_loop_tick_out *out);

/**
 * Deliver the frame of the tick just run (o, before the next tick): send it
 * with send (NULL: no bus, e.g. fsa-replay or a log-only daemon: delivered).
 * The one encoding and the one alive counter: the payload is o->frame, as
 * the tick encoded it, so the caller logs exactly that payload when this
 * returns 1, and the log is the bus. A failed send (send non-zero) counts in
 * frames_dropped and gives its counter back: the next frame takes it, so
 * the counter advances only for frames that went out (no gap on the bus
 * for a drop at the sender, as fsa_can_port_send's own counter).
 * @return 1 if the frame went out (log it), 0 if it did not or none was due.
 *         O(1) + send.
 */
int fsa_loop_deliver(fsa_loop *l, const fsa_loop_tick_out *o, fsa_loop_send_fn send, void *ctx);

/** Big-endian utime of an LCM message of ours (it follows the 8-byte
 *  fingerprint), or -1 if too short. */
int64_t fsa_loop_peek_utime(const void *data, int len);

#ifdef __cplusplus
}
#endif

#endif /* FSA_LOOP_H */
