/* fsa-governor: the onboard speed governor daemon.
 *
 * Subscribes to poses, terrain tiles and (optionally) a planned path on
 * LCM, runs the governor at a fixed rate around lcm_handle_timeout,
 * publishes its status on LCM and sends each speed cap as a CAN frame
 * (SocketCAN) and/or to a candump-format log. See --help. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fsa_can.h"
#include "fsa_candump.h"
#include "fsa_daemon_config.h"
#include "fsa_loop.h"

/* Room for one encoded governor_status_t (checked at start-up). */
#define STATUS_BUF_MAX 4096

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

/* CLOCK_SIM: a simulator's time (fsa-drive): the newest message's own
 * utime and nothing else, so that a simulator slower or faster than real
 * time gets the same ticks (lock-step; the ticks run only when a message
 * brings a later time, never on the timer). */
typedef enum clock_mode { CLOCK_WALL, CLOCK_LOG, CLOCK_SIM } clock_mode;

typedef struct daemon {
    fsa_daemon_config cfg;
    fsa_lcm_node *node;
    fsa_loop loop;
    lcm_t *lcm;
    clock_mode clock;
    int64_t log_utime;  /* log clock: newest message utime ... */
    int64_t log_mono;   /* ... and the monotonic time the daemon finished
                           handling it, moved on past stalls (wait_input) */
    int log_advanced;   /* log_utime advanced in the message being handled */
    FILE *candump;
    fsa_can_port can;
    int can_open;
    int can_reported_down; /* the port's state last reported on stderr */
    int verbose;
    int started;        /* the loop's clock has started */
    /* The status message is encoded here and handed to lcm_publish: the
     * generated fsa_lcm_governor_status_t_publish() mallocs a buffer on
     * every call, and this is the per-tick path. */
    unsigned char status_buf[STATUS_BUF_MAX];
    /* Loud failures: each channel's counts at the last check (once a
     * second), to say when a channel has had every message rejected. */
    int64_t watch_mono;
    uint32_t watch_acc[3], watch_rej[3];
} daemon;

typedef struct sub_ctx {
    daemon *d;
    fsa_lcm_kind kind;
} sub_ctx;

static int64_t clock_us(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* Wall clock, or the log clock: the newest message's own utime advanced by
 * the monotonic time the stream has been silent since (LCM's file://
 * provider gives recv_utime in its playback clock, so the message's own
 * time is used). The silence starts when the daemon has finished handling
 * the message, and a stall seen in a wait is taken out of it (wait_input):
 * a stalled process or VM stalls the stream's source too (file://'s
 * provider thread, lcm-logplayer), so a stall is not the stream's silence,
 * and a timer tick after one would run on inputs that fsa-replay does not
 * have at that tick. */
static int64_t now_us(const daemon *d)
{
    if (d->clock == CLOCK_WALL) {
        return clock_us(CLOCK_REALTIME);
    }
    if (d->clock == CLOCK_SIM) {
        return d->log_utime;
    }
    return d->log_utime + (clock_us(CLOCK_MONOTONIC) - d->log_mono);
}

static void emit(daemon *d, fsa_loop_tick_out *o);

/* Log clock: the messages' own times drive the ticks, exactly as in
 * fsa-replay (every tick due before a message runs before it is handled),
 * so a log through file:// or lcm-logplayer gives the replay's frames. */
static void log_clock_advance(daemon *d, const lcm_recv_buf_t *rbuf)
{
    fsa_loop_tick_out out;
    int64_t t = fsa_loop_peek_utime(rbuf->data, (int)rbuf->data_size);
    if (t > d->log_utime) {
        d->log_utime = t;
        d->log_advanced = 1;
    }
    if (d->log_utime <= 0) {
        return;
    }
    if (!d->started) {
        fsa_loop_init(&d->loop, &d->cfg, d->node, d->log_utime);
        d->started = 1;
    }
    while (d->loop.next_tick_us <= d->log_utime) {
        fsa_loop_tick(&d->loop, d->loop.next_tick_us, &out);
        emit(d, &out);
    }
}

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sub_ctx *s = user;
    daemon *d = s->d;
    (void)channel;
    if (d->clock != CLOCK_WALL) {
        log_clock_advance(d, rbuf);
    }
    /* On the log clock a message is judged at its arrival in log time,
     * the newest utime so far (as fsa-replay does): the time spent running
     * the ticks it drove, or a stall meanwhile, does not age it. */
    (void)fsa_lcm_node_handle(d->node, s->kind, rbuf->data, (int)rbuf->data_size,
                              d->clock == CLOCK_LOG && d->log_utime > 0 ? d->log_utime : now_us(d));
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: fsa-governor --config FILE [options]\n"
            "\n"
            "The onboard speed governor: poses, terrain tiles and a planned path in on\n"
            "LCM; the governor's status out on LCM; the speed cap out on CAN.\n"
            "\n"
            "Options:\n"
            "  --config FILE     daemon configuration (INI, described below); required\n"
            "  --lcm-url URL     LCM provider, overrides [lcm] url; e.g.\n"
            "                    udpm://239.255.76.67:7667?ttl=0, or file:///path/log.lcm\n"
            "                    (a log drives the daemon directly; implies --clock log)\n"
            "  --clock wall|log|sim  time base: wall clock (default); log: the newest\n"
            "                    message's own timestamp, advanced by the stream's silence\n"
            "                    since (for logs and lcm-logplayer; trusts the log); sim:\n"
            "                    that timestamp alone, ticks only when a message brings a\n"
            "                    later time (lock-step with a simulator, fsa-drive --daemon)\n"
            "  --can-if NAME     CAN interface, overrides [can] interface; one that is down\n"
            "                    or missing is retried every 500 ms while the loop runs on,\n"
            "                    reported on stderr and in the status (can_state 2)\n"
            "  --candump FILE    also write every frame sent to a candump-format log (with\n"
            "                    --can-if: the frames the kernel accepted, byte for byte)\n"
            "  --duration S      exit after S seconds (default: run until SIGINT/SIGTERM)\n"
            "  -v, --verbose     print each status line to stdout\n"
            "  --help            this text\n"
            "\n"
            "Status (fsa_lcm.governor_status_t on [lcm] status_channel, every tick): the\n"
            "governor's verdict, the rejection counters, the cap profile, and the CAN\n"
            "port: can_state (0 none, 1 up, 2 down or missing), can_errno, can_counters\n"
            "(sent, tx_full: ENOBUFS/EAGAIN, tx_errors, dropped_down, down_events,\n"
            "reopen_attempts, reopens, stop_frames), and ticks_skipped: control ticks\n"
            "skipped because the loop ran a period or more late (it then runs the latest\n"
            "tick due, on the same 1/rate_hz grid). At most once a second, on stderr: each\n"
            "channel whose every message was rejected, with the last reason and its\n"
            "likely cause (e.g. too_old: a log replayed on the wall clock, use --clock log;\n"
            "resolution or lattice: [map] cell_m). At exit, on stderr: the CAN counters,\n"
            "the messages accepted and rejected (by reason), the ticks, frames and skips.\n"
            "\n"
            "SIGINT or SIGTERM stops it cleanly (the candump log complete, the CAN\n"
            "counters printed), also during start-up: then before the first tick.\n"
            "\n"
            "Exit status: 0 on a clean stop, 2 on bad usage or configuration, 1 on\n"
            "a runtime failure (LCM cannot be created).\n\n");
    fsa_daemon_config_help();
}

typedef struct args {
    const char *config, *url, *clock, *can_if, *candump;
    double duration_s;
    int verbose;
} args;

static int parse_args(int argc, char **argv, args *a)
{
    int i;
    memset(a, 0, sizeof *a);
    a->duration_s = -1.0;
    for (i = 1; i < argc; ++i) {
        const char *o = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(o, "--help") == 0) {
            usage(stdout);
            exit(0);
        } else if (strcmp(o, "-v") == 0 || strcmp(o, "--verbose") == 0) {
            a->verbose = 1;
            continue;
        }
        if (v == NULL) {
            fprintf(stderr, "fsa-governor: %s needs a value (or unknown option)\n", o);
            return -1;
        }
        if (strcmp(o, "--config") == 0) {
            a->config = v;
        } else if (strcmp(o, "--lcm-url") == 0) {
            a->url = v;
        } else if (strcmp(o, "--clock") == 0) {
            a->clock = v;
        } else if (strcmp(o, "--can-if") == 0) {
            a->can_if = v;
        } else if (strcmp(o, "--candump") == 0) {
            a->candump = v;
        } else if (strcmp(o, "--duration") == 0) {
            char *end;
            a->duration_s = strtod(v, &end);
            if (*end != '\0' || !(a->duration_s > 0.0)) {
                fprintf(stderr, "fsa-governor: --duration takes seconds > 0\n");
                return -1;
            }
        } else {
            fprintf(stderr, "fsa-governor: unknown option %s (see --help)\n", o);
            return -1;
        }
        ++i;
    }
    if (a->config == NULL) {
        fprintf(stderr, "fsa-governor: --config FILE is required (see --help)\n");
        return -1;
    }
    if (a->clock != NULL && strcmp(a->clock, "wall") != 0 && strcmp(a->clock, "log") != 0 &&
        strcmp(a->clock, "sim") != 0) {
        fprintf(stderr, "fsa-governor: --clock takes wall, log or sim\n");
        return -1;
    }
    return 0;
}

static int apply_args(daemon *d, const args *a)
{
    fsa_file_error err;
    if (fsa_daemon_config_read(a->config, &d->cfg, &err) != FSA_FILE_OK) {
        if (err.line > 0) {
            fprintf(stderr, "fsa-governor: %s:%d: %s\n", err.file, err.line, err.msg);
        } else {
            fprintf(stderr, "fsa-governor: %s: %s\n", err.file, err.msg);
        }
        return -1;
    }
    if (a->url != NULL) {
        snprintf(d->cfg.lcm_url, sizeof d->cfg.lcm_url, "%s", a->url);
    }
    if (a->can_if != NULL) {
        snprintf(d->cfg.can_interface, sizeof d->cfg.can_interface, "%s", a->can_if);
    }
    if (a->candump != NULL) {
        snprintf(d->cfg.candump_path, sizeof d->cfg.candump_path, "%s", a->candump);
    }
    d->clock = strncmp(d->cfg.lcm_url, "file://", 7) == 0 ? CLOCK_LOG : CLOCK_WALL;
    if (a->clock != NULL) {
        d->clock = strcmp(a->clock, "log") == 0 ? CLOCK_LOG
                   : strcmp(a->clock, "sim") == 0 ? CLOCK_SIM
                                                  : CLOCK_WALL;
    }
    d->verbose = a->verbose;
    return 0;
}

/* The CAN port's state and counters, into the status message. */
static void can_status(const daemon *d, fsa_lcm_governor_status_t *st)
{
    const fsa_can_counters *c = &d->can.c;
    if (!d->can_open) {
        return; /* no CAN port: all 0 (as fsa-replay) */
    }
    st->can_state = (int8_t)(fsa_can_port_is_up(&d->can) ? FSA_LCM_STATUS_(CAN_UP) : FSA_LCM_STATUS_(CAN_DOWN));
    st->can_errno = (int32_t)c->last_errno;
    st->can_counters[FSA_LCM_STATUS_(CANC_SENT)] = (int64_t)c->sent;
    st->can_counters[FSA_LCM_STATUS_(CANC_TX_FULL)] = (int64_t)c->tx_full;
    st->can_counters[FSA_LCM_STATUS_(CANC_TX_ERRORS)] = (int64_t)c->tx_errors;
    st->can_counters[FSA_LCM_STATUS_(CANC_DROPPED_DOWN)] = (int64_t)c->dropped_down;
    st->can_counters[FSA_LCM_STATUS_(CANC_DOWN_EVENTS)] = (int64_t)c->down_events;
    st->can_counters[FSA_LCM_STATUS_(CANC_REOPEN_ATTEMPTS)] = (int64_t)c->reopen_attempts;
    st->can_counters[FSA_LCM_STATUS_(CANC_REOPENS)] = (int64_t)c->reopens;
    st->can_counters[FSA_LCM_STATUS_(CANC_STOP_FRAMES)] = (int64_t)c->stop_frames;
}

/* One line on stderr when the port goes down or comes back (not per frame). */
static void can_report(daemon *d)
{
    int down = !fsa_can_port_is_up(&d->can);
    if (down == d->can_reported_down) {
        return;
    }
    d->can_reported_down = down;
    if (down) {
        fprintf(stderr, "fsa-governor: CAN %s down (%s): frames dropped, re-open every %lld ms\n",
                d->can.ifname, strerror(d->can.c.last_errno), (long long)(d->can.retry_us / 1000));
    } else {
        fprintf(stderr, "fsa-governor: CAN %s up again (re-open attempts so far: %llu)\n",
                d->can.ifname, (unsigned long long)d->can.c.reopen_attempts);
    }
}

/* fsa_loop_send_fn of the CAN port: the loop's payload as it is; never
 * blocks (see fsa_can.h). */
static int send_on_can(void *ctx, const uint8_t frame[8], fsa_capframe_encoding r)
{
    return fsa_can_port_send_frame(ctx, frame, r, clock_us(CLOCK_MONOTONIC));
}

static void emit(daemon *d, fsa_loop_tick_out *o)
{
    const char *ifname = d->cfg.can_interface[0] ? d->cfg.can_interface : "can0";
    int len, delivered = 0;
    if (o->frame_due) {
        /* One encoding, one alive counter (the loop's): the frame sent is
         * the frame logged, and a dropped one is in neither. */
        delivered = fsa_loop_deliver(&d->loop, o, d->can_open ? send_on_can : NULL, &d->can);
        if (d->can_open) {
            can_report(d);
        }
    }
    /* The status after this tick's send: the port's state in it is current. */
    can_status(d, &o->status);
    len = fsa_lcm_governor_status_t_encode(d->status_buf, 0, (int)sizeof d->status_buf, &o->status);
    if (len > 0) {
        lcm_publish(d->lcm, d->cfg.status_channel, d->status_buf, len);
    }
    if (delivered && d->candump != NULL) {
        char line[128];
        fsa_candump_format(line, sizeof line, o->t_us, ifname, (uint32_t)d->cfg.can_id, o->frame, 8);
        fputs(line, d->candump); /* the line ends with its newline */
        fflush(d->candump);
    }
    if (d->verbose) {
        printf("%.6f cap=%.3f sdd=[%.3f,%.3f] reason=%d flags=0x%x n=%d can=%d\n", o->t_us * 1e-6,
               o->gov.cap_mps, o->gov.sdd_min_mps2, o->gov.sdd_max_mps2, (int)o->gov.reason,
               (unsigned)o->gov.flags, (int)o->gov.n_points, (int)o->status.can_state);
        fflush(stdout);
    }
}

/* At the stop: the messages accepted, and those rejected by reason. */
static void report_messages(const fsa_lcm_node *n)
{
    int r;
    fprintf(stderr, "fsa-governor: accepted poses=%lu tiles=%lu paths=%lu; rejected:", (unsigned long)n->accepted[0],
            (unsigned long)n->accepted[1], (unsigned long)n->accepted[2]);
    for (r = 0; r < FSA_REJ_COUNT; ++r) {
        if (n->rejected[r] != 0) {
            fprintf(stderr, " %s=%lu", fsa_lcm_reject_name(r), (unsigned long)n->rejected[r]);
        }
    }
    fprintf(stderr, "\n");
}

/* At most once a second: for each channel whose every message since the
 * last check was rejected, one line on stderr with the count, the last
 * reason and its likely cause (fsa_lcm_reject_hint: --clock log for a
 * clock mismatch, the config key for a resolution or lattice mismatch). A
 * governor rejecting everything caps at 0, which alone looks like a
 * cautious governor, not a misconfigured one. */
static void watch_channels(daemon *d)
{
    const fsa_lcm_node *n = d->node;
    int64_t now = clock_us(CLOCK_MONOTONIC);
    char line[256], why[768];
    size_t len = 0, wlen = 0;
    int k, hinted[FSA_REJ_COUNT] = {0};
    if (now - d->watch_mono < 1000000) {
        return;
    }
    for (k = 0; k < 3; ++k) {
        uint32_t rej = n->rejected_kind[k] - d->watch_rej[k];
        if (rej > 0 && n->accepted[k] == d->watch_acc[k] && len < sizeof line) {
            len += (size_t)snprintf(line + len, sizeof line - len, "%s%s: %lu, last %s",
                                    len ? "; " : "", fsa_lcm_kind_name((fsa_lcm_kind)k),
                                    (unsigned long)rej, fsa_lcm_reject_name(n->last_reject[k]));
        }
    }
    for (k = 0; k < 3 && len > 0; ++k) { /* each likely cause once */
        int r = n->last_reject[k];
        if (n->rejected_kind[k] != d->watch_rej[k] && n->accepted[k] == d->watch_acc[k] &&
            !hinted[r] && wlen < sizeof why) {
            hinted[r] = 1;
            wlen += (size_t)snprintf(why + wlen, sizeof why - wlen, "%s%s", wlen ? "; " : "",
                                     fsa_lcm_reject_hint(r));
        }
    }
    if (len > 0) {
        fprintf(stderr, "fsa-governor: every message rejected in the last %.1f s (%s): %s\n",
                (double)(now - d->watch_mono) * 1e-6, line, why);
    }
    for (k = 0; k < 3; ++k) {
        d->watch_rej[k] = n->rejected_kind[k];
        d->watch_acc[k] = n->accepted[k];
    }
    d->watch_mono = now;
}

static int subscribe_all(daemon *d, sub_ctx subs[3])
{
    const char *ch[3];
    int k;
    ch[0] = d->cfg.pose_channel;
    ch[1] = d->cfg.tile_channel;
    ch[2] = d->cfg.path_channel;
    for (k = 0; k < 3; ++k) {
        subs[k].d = d;
        subs[k].kind = (fsa_lcm_kind)k;
        if (lcm_subscribe(d->lcm, ch[k], on_message, &subs[k]) == NULL) {
            return -1;
        }
    }
    return 0;
}

/* One wait for LCM input of at most wait_ms: lcm_handle_timeout's result.
 * On the log clock it keeps the stream's silence (now_us): a message that
 * advanced the log time restarts it, from the end of its handling. A wait
 * that came back later than asked by more than a period was stalled
 * somewhere in it, the source with it; a source that was asleep until its
 * next message then sleeps out what it had left after the stall (LCM's
 * file:// timer thread takes a relative select() timeout), at most one gap
 * between messages, a period: so the excess and a period are taken out of
 * the silence, and the stream has that long awake to deliver before a tick
 * runs on the timer. A shorter overshoot is not taken for a stall (a VM's
 * timers overshoot by several milliseconds routinely); the time spent
 * handling messages and ticking counts as silence, as it should: the
 * ticks' grid is the log's, not the daemon's speed. */
static int wait_input(daemon *d, int wait_ms)
{
    int64_t t0 = clock_us(CLOCK_MONOTONIC), dt, asked = (int64_t)wait_ms * 1000;
    int rc = lcm_handle_timeout(d->lcm, wait_ms);
    if (d->clock != CLOCK_LOG) {
        return rc;
    }
    dt = clock_us(CLOCK_MONOTONIC) - t0;
    if (rc > 0 && d->log_advanced) {
        d->log_mono = t0 + dt;
        d->log_advanced = 0;
    } else if (rc >= 0 && dt > asked + d->loop.period_us) {
        d->log_mono += dt - asked + d->loop.period_us;
    }
    return rc;
}

/* The loop: handle LCM until the next tick is due, tick, repeat. On the
 * log clock, messages drive the ticks (log_clock_advance); the timer only
 * fires once the stream has paused for a whole period, so that a cut
 * stream still reaches its staleness limits. On the sim clock the time
 * stands still between messages, so the timer never fires: a simulator
 * that pauses pauses the daemon. */
static int run(daemon *d, double duration_s)
{
    int64_t start = clock_us(CLOCK_MONOTONIC);
    fsa_loop_tick_out out;
    d->started = d->clock == CLOCK_WALL;
    fsa_loop_init(&d->loop, &d->cfg, d->node, now_us(d));
    d->watch_mono = start;
    while (!stop_requested) {
        int64_t now = now_us(d), wait_ms;
        /* On the log clock a tick waits a period (grace) for the message
         * that would drive it; that wait is not lateness, so the loop is
         * told the time less the grace: it skips ticks only when the daemon
         * itself ran late (fsa_loop_tick). */
        int64_t grace = d->clock == CLOCK_LOG ? d->loop.period_us : 0;
        int64_t due = d->loop.next_tick_us + grace;
        int rc;
        if (duration_s > 0 && (double)(clock_us(CLOCK_MONOTONIC) - start) * 1e-6 >= duration_s) {
            break;
        }
        watch_channels(d);
        if (d->started && now >= due) {
            /* On the log clock, messages already waiting drive the ticks
             * first (a tick on the timer is for a stream that stopped). */
            rc = d->clock == CLOCK_LOG ? wait_input(d, 0) : 0;
            if (rc > 0) {
                continue;
            }
            if (rc < 0) {
                if (!stop_requested) {
                    fprintf(stderr, "fsa-governor: lcm_handle_timeout: end of input\n");
                }
                break;
            }
            fsa_loop_tick(&d->loop, now - grace, &out);
            emit(d, &out);
            continue;
        }
        wait_ms = d->started ? (due - now + 999) / 1000 : 100;
        rc = wait_input(d, (int)(wait_ms > 1000 ? 1000 : wait_ms));
        if (rc < 0) {
            /* The end of a file:// log (or an LCM failure): stop cleanly. */
            if (!stop_requested) {
                fprintf(stderr, "fsa-governor: lcm_handle_timeout: end of input\n");
            }
            break;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    daemon d;
    args a;
    sub_ctx subs[3];
    struct sigaction sa;
    /* The handlers first: a SIGINT or SIGTERM during start-up (LCM's
     * sockets, a candump FIFO, the CAN port) only sets the flag, start-up
     * finishes its step and the daemon stops before its first tick, through
     * the same shutdown as later (exit 0). SA_RESTART: a start-up call the
     * signal interrupts resumes instead of failing with EINTR. The loop's
     * lcm_handle_timeout waits in select(), which the kernel never restarts,
     * so a stop still ends the wait at once. */
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    memset(&d, 0, sizeof d);
    if (parse_args(argc, argv, &a) != 0 || apply_args(&d, &a) != 0) {
        return 2;
    }
    d.node = malloc(sizeof *d.node); /* start-up only: nothing allocates later */
    if (d.node == NULL || fsa_lcm_node_init(d.node, &d.cfg.node) != FSA_OK) {
        fprintf(stderr, "fsa-governor: cannot set up the governor\n");
        return 1;
    }
    {
        /* Fixed-size arrays only: every status encodes to the same size. */
        fsa_lcm_governor_status_t probe;
        memset(&probe, 0, sizeof probe);
        if (fsa_lcm_governor_status_t_encoded_size(&probe) > (int)sizeof d.status_buf) {
            fprintf(stderr, "fsa-governor: the status message exceeds %d bytes\n", STATUS_BUF_MAX);
            return 1;
        }
    }
    d.lcm = lcm_create(d.cfg.lcm_url[0] ? d.cfg.lcm_url : NULL);
    if (d.lcm == NULL || subscribe_all(&d, subs) != 0) {
        fprintf(stderr, "fsa-governor: cannot create LCM for '%s'\n", d.cfg.lcm_url);
        return 1;
    }
    if (d.cfg.candump_path[0] && (d.candump = fopen(d.cfg.candump_path, "w")) == NULL) {
        fprintf(stderr, "fsa-governor: %s: %s\n", d.cfg.candump_path, strerror(errno));
        return 2;
    }
    if (d.cfg.can_interface[0] && !stop_requested) {
        /* A missing or down interface is retried by the port; not fatal. */
        (void)fsa_can_port_open(&d.can, d.cfg.can_interface, (uint32_t)d.cfg.can_id,
                                (uint16_t)d.cfg.can_data_id);
        if (!d.can.valid) {
            fprintf(stderr, "fsa-governor: [can] interface '%s' is not a valid interface name\n",
                    d.cfg.can_interface);
            return 2;
        }
        d.can_open = 1;
        can_report(&d); /* down at start: said once, then retried */
    }
    if (stop_requested) {
        fprintf(stderr, "fsa-governor: stop requested during start-up\n");
    }
    run(&d, a.duration_s);
    if (d.can_open) {
        const fsa_can_counters *c = &d.can.c;
        fsa_can_port_close(&d.can);
        fprintf(stderr,
                "fsa-governor: CAN %s: sent=%llu tx_full=%llu tx_errors=%llu dropped_down=%llu "
                "down_events=%llu reopen_attempts=%llu reopens=%llu stop_frames=%llu down=%d\n",
                d.can.ifname, (unsigned long long)c->sent, (unsigned long long)c->tx_full,
                (unsigned long long)c->tx_errors, (unsigned long long)c->dropped_down,
                (unsigned long long)c->down_events, (unsigned long long)c->reopen_attempts,
                (unsigned long long)c->reopens, (unsigned long long)c->stop_frames, c->down);
    }
    if (d.candump != NULL) {
        fclose(d.candump);
    }
    report_messages(d.node);
    fprintf(stderr, "fsa-governor: stopped after %llu ticks, %llu frames, %llu ticks skipped (late)\n",
            (unsigned long long)d.loop.ticks, (unsigned long long)d.loop.frames,
            (unsigned long long)d.loop.skipped);
    lcm_destroy(d.lcm);
    free(d.node);
    return 0;
}
