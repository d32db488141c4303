/* The fixed-rate control loop (see fsa_loop.h). */
#include "fsa_loop.h"

#include <math.h>
#include <string.h>

void fsa_loop_init(fsa_loop *l, const fsa_daemon_config *cfg, fsa_lcm_node *node, int64_t t0_us)
{
    memset(l, 0, sizeof *l);
    l->cfg = cfg;
    l->node = node;
    l->period_us = (int64_t)llround(1e6 / cfg->rate_hz);
    l->can_period_us = (int64_t)llround(cfg->can_period_ms * 1000.0);
    l->next_tick_us = t0_us;
    l->next_can_us = t0_us;
}

void fsa_loop_tick(fsa_loop *l, int64_t now_us, fsa_loop_tick_out *out)
{
    int64_t t;
    fsa_cap_msg m;
    /* A period or more late (a stalled process, a paused stream): skip the
     * missed ticks and run the latest one due, so that the verdict is less
     * than a period old, and the loop never bursts. Only whole periods are
     * skipped: every tick stays on the grid t0 + k * period, so after a
     * stall a late daemon's ticks fall at fsa-replay's times again (an
     * off-grid tick would see every later message at another phase). */
    if (now_us - l->next_tick_us >= l->period_us) {
        int64_t missed = (now_us - l->next_tick_us) / l->period_us;
        l->skipped += (uint64_t)missed;
        l->next_tick_us += missed * l->period_us;
    }
    t = l->next_tick_us;
    memset(out, 0, sizeof *out);
    out->t_us = t;
    fsa_lcm_node_tick(l->node, t, &out->gov);
    fsa_lcm_node_status(l->node, &out->gov, t, &out->status);
    out->status.ticks_skipped = (int64_t)l->skipped;
    l->ticks++;
    l->next_tick_us += l->period_us;
    if (t >= l->next_can_us) {
        m = fsa_governor_cap_msg(&out->gov);
        /* A non-finite value is encoded as a stop frame by the codec. */
        out->frame_result = fsa_capframe_encode(&m, l->counter, (uint16_t)l->cfg->can_data_id, out->frame);
        out->counter = l->counter;
        out->frame_due = 1;
        l->counter = fsa_capframe_next_counter(l->counter);
        l->frames++;
        /* The next frame: the first time of the frame grid t0 + k *
         * can_period after this tick (t >= next_can_us here), so skipped
         * ticks never bunch the frames nor shift their phase. */
        l->next_can_us += ((t - l->next_can_us) / l->can_period_us + 1) * l->can_period_us;
    }
}

int fsa_loop_deliver(fsa_loop *l, const fsa_loop_tick_out *o, fsa_loop_send_fn send, void *ctx)
{
    if (l == NULL || o == NULL || !o->frame_due) {
        return 0;
    }
    if (send != NULL && send(ctx, o->frame, o->frame_result) != 0) {
        l->frames_dropped++;
        l->counter = o->counter; /* the next frame takes the dropped one's counter */
        return 0;
    }
    return 1;
}

int64_t fsa_loop_peek_utime(const void *data, int len)
{
    const unsigned char *b = data;
    uint64_t v = 0;
    int i;
    if (data == NULL || len < 16) {
        return -1;
    }
    for (i = 8; i < 16; ++i) {
        v = (v << 8) | b[i];
    }
    return (int64_t)v;
}
