/* fsa-cap-sender: a test sender for the HIL harness. Sends a deterministic
 * sequence of cap messages through fsa_can_port at a fixed period (or in a
 * burst), optionally writes what it sent as a candump log, and prints the
 * port's counters; or, with --emit, prints valid frames as cansend
 * arguments without touching CAN.
 *
 *   fsa-cap-sender [--iface vcan0] [--id 0x3A0] [--data-id 0x0FA5]
 *                  [--period-ms 20] [--duration-s S | --frames N]
 *                  [--burst N] [--retry-ms 500] [--log F]
 *   fsa-cap-sender --emit N [--first K]
 *   ... --msg CAP,SDD_MIN,SDD_MAX,FLAGS,REASON   (every message that one)
 *
 * Message k (k = 0, 1, ...): cap 5 + 3 sin(k / 20) m/s, sdd in
 * [-3 - (k % 7) / 10, 1.5], flags PLAN (+ OVERSPEED every 50th), reason
 * DSM. Exit 0, or 1 if the port could not be set up / an argument is bad. */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <time.h>

#include "fsa/capframe.h"
#include "fsa/governor.h"
#include "fsa_can.h"
#include "fsa_candump.h"

#define PROG "fsa-cap-sender"

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static int g_fixed;
static fsa_cap_msg g_msg;

static fsa_cap_msg message(long k)
{
    fsa_cap_msg m;
    if (g_fixed) {
        return g_msg;
    }
    m.cap_mps = 5.0 + 3.0 * sin((double)k / 20.0);
    m.sdd_min_mps2 = -3.0 - (double)(k % 7) / 10.0;
    m.sdd_max_mps2 = 1.5;
    m.flags = FSA_GOV_F_PLAN | (k % 50 == 49 ? FSA_GOV_F_OVERSPEED : 0u);
    m.reason = FSA_REASON_DSM;
    return m;
}

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static int64_t real_us(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    return (int64_t)tv.tv_sec * 1000000 + tv.tv_usec;
}

static void sleep_until(int64_t t_us)
{
    struct timespec ts;
    ts.tv_sec = (time_t)(t_us / 1000000);
    ts.tv_nsec = (long)(t_us % 1000000) * 1000;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !g_stop) {
    }
}

static int num(const char *s, double lo, double hi, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !(v >= lo && v <= hi)) {
        fprintf(stderr, PROG ": bad number '%s'\n", s);
        return 0;
    }
    *out = v;
    return 1;
}

int main(int argc, char **argv)
{
    const char *iface = "vcan0", *logf = NULL;
    double id = FSA_CAPFRAME_DEFAULT_CAN_ID, did = FSA_CAPFRAME_DEFAULT_DATA_ID, period_ms = 20,
           duration_s = -1, frames = -1, burst = 0, retry_ms = 500, emit = -1, first = 0;
    fsa_can_port p;
    FILE *log = NULL;
    struct sigaction sa;
    int i, rc;
    long k = 0, attempts = 0;
    int64_t t0, end, max_call = 0;
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int ok;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            printf("see the comment at the top of tests/hil/cap_sender.c\n");
            return 0;
        }
        if (v == NULL) {
            fprintf(stderr, PROG ": %s needs a value\n", a);
            return 1;
        }
        ++i;
        if (!strcmp(a, "--iface")) {
            iface = v;
            ok = 1;
        } else if (!strcmp(a, "--log")) {
            logf = v;
            ok = 1;
        } else if (!strcmp(a, "--id")) {
            ok = num(v, 0, 0x1FFFFFFF, &id);
        } else if (!strcmp(a, "--data-id")) {
            ok = num(v, 0, 0xFFFF, &did);
        } else if (!strcmp(a, "--period-ms")) {
            ok = num(v, 0.1, 1e6, &period_ms);
        } else if (!strcmp(a, "--duration-s")) {
            ok = num(v, 0, 1e6, &duration_s);
        } else if (!strcmp(a, "--frames")) {
            ok = num(v, 1, 1e9, &frames);
        } else if (!strcmp(a, "--burst")) {
            ok = num(v, 1, 1e9, &burst);
        } else if (!strcmp(a, "--retry-ms")) {
            ok = num(v, 0, 1e6, &retry_ms);
        } else if (!strcmp(a, "--emit")) {
            ok = num(v, 1, 1e6, &emit);
        } else if (!strcmp(a, "--msg")) {
            unsigned long fl, rs;
            char tail;
            ok = sscanf(v, "%lf,%lf,%lf,%lu,%lu%c", &g_msg.cap_mps, &g_msg.sdd_min_mps2,
                        &g_msg.sdd_max_mps2, &fl, &rs, &tail) == 5 &&
                 rs <= 255;
            g_msg.flags = (uint32_t)fl;
            g_msg.reason = (uint8_t)rs;
            g_fixed = 1;
            if (!ok) {
                fprintf(stderr, PROG ": --msg wants CAP,SDD_MIN,SDD_MAX,FLAGS,REASON\n");
            }
        } else if (!strcmp(a, "--first")) {
            ok = num(v, 0, 1e9, &first);
        } else {
            fprintf(stderr, PROG ": unknown option %s\n", a);
            return 1;
        }
        if (!ok) {
            return 1;
        }
    }
    if (emit > 0) { /* frames k = first .. first + emit - 1, counters k mod 15 */
        for (k = (long)first; k < (long)(first + emit); ++k) {
            uint8_t d[8];
            fsa_cap_msg m = message(k);
            int j;
            if (fsa_capframe_encode(&m, (uint8_t)(k % 15), (uint16_t)did, d, NULL) != FSA_OK) {
                return 1;
            }
            printf("%03lX#", (unsigned long)id);
            for (j = 0; j < 8; ++j) {
                printf("%02X", d[j]);
            }
            printf("\n");
        }
        return 0;
    }
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (logf != NULL && (log = fopen(logf, "w")) == NULL) {
        fprintf(stderr, PROG ": %s: %s\n", logf, strerror(errno));
        return 1;
    }
    rc = fsa_can_port_open(&p, iface, (uint32_t)id, (uint16_t)did);
    if (rc == -EINVAL) {
        fprintf(stderr, PROG ": bad interface name or ID\n");
        return 1;
    }
    if (rc != 0) {
        fprintf(stderr, PROG ": %s not up yet (%s): retrying\n", iface, strerror(-rc));
    }
    p.retry_us = (int64_t)(retry_ms * 1000.0);
    t0 = mono_us();
    end = duration_s >= 0 ? t0 + (int64_t)(duration_s * 1e6) : INT64_MAX;
    while (!g_stop) {
        int64_t now = mono_us(), a, b;
        fsa_cap_msg m;
        uint8_t cnt = p.counter;
        if (now >= end || (frames > 0 && attempts >= (long)frames) ||
            (burst > 0 && attempts >= (long)burst)) {
            break;
        }
        if (burst <= 0 && !fsa_can_port_due(&p, now, (int64_t)(period_ms * 1000.0))) {
            sleep_until(fsa_can_port_next_due(&p));
            continue;
        }
        m = message(k);
        a = mono_us();
        rc = fsa_can_port_send(&p, &m, now);
        b = mono_us();
        if (b - a > max_call) {
            max_call = b - a;
        }
        ++attempts;
        if (rc == 0) {
            if (log != NULL) {
                char line[FSA_CANDUMP_LINE_MAX];
                uint8_t d[8];
                (void)fsa_capframe_encode(&m, cnt, (uint16_t)did, d, NULL);
                if (fsa_candump_format(line, sizeof line, real_us(), iface, (uint32_t)id, d, 8) >
                    0) {
                    fputs(line, log);
                }
            }
            ++k; /* the next message only once this one went out */
        }
    }
    if (log != NULL) {
        fclose(log);
    }
    printf("sender: attempts=%ld sent=%llu tx_full=%llu tx_errors=%llu dropped_down=%llu "
           "stop_frames=%llu down_events=%llu reopen_attempts=%llu reopens=%llu down=%d "
           "last_errno=%d(%s) max_send_call_us=%lld\n",
           attempts, (unsigned long long)p.c.sent, (unsigned long long)p.c.tx_full,
           (unsigned long long)p.c.tx_errors, (unsigned long long)p.c.dropped_down,
           (unsigned long long)p.c.stop_frames, (unsigned long long)p.c.down_events,
           (unsigned long long)p.c.reopen_attempts, (unsigned long long)p.c.reopens, p.c.down,
           p.c.last_errno, p.c.last_errno ? strerror(p.c.last_errno) : "-", (long long)max_call);
    fsa_can_port_close(&p);
    return 0;
}
