/* fsa-can-monitor: the vehicle controller's side of the speed-cap frame.
 *
 * Listens on a CAN interface (or reads a candump log) for the cap frame,
 * checks every frame through the library's receiver (fsa_capframe_rx_*:
 * AUTOSAR E2E Profile 1's check, then DLC, counter 0..14, contents),
 * the alive-counter continuity (each counter = previous + 1 mod 15; a
 * repeat and a jump are both violations) and the timeout (gap between two
 * frames > --timeout-ms, also after the last frame when listening), logs the
 * decoded caps, one CSV line per frame (on stdout unless --out names a file
 * or --summary-only), and prints a summary with the period statistics.
 * Exit: 0 no violation, 3 any violation (or no frame at all), 2 usage,
 * 1 I/O error. */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "fsa/capframe.h"
#include "fsa_can.h"
#include "fsa_candump.h"

#define PROG "fsa-can-monitor"
#define MAX_REPORTS 20

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

typedef struct opts {
    const char *iface;
    int iface_given;
    uint32_t id;
    uint16_t data_id;
    double period_ms, timeout_ms;
    const char *log, *out;
    double duration_s, stop_idle_ms;
    long frames;
    int quiet, summary_only;
} opts;

typedef struct stats {
    long frames, valid;
    long crc, counter15, content, dlc, repeats, jumps, lost, timeouts;
    long p01[8]; /* frames per AUTOSAR E2E P01 state (index: p01_index) */
    int have_t;
    fsa_capframe_rx rx;     /* the receiver: P01 check, decode, timeout */
    int64_t first_t, last_t;
    int64_t last_mono;      /* monotonic time of the last frame (listening) */
    int idle_stop;          /* listening ended by --stop-idle-ms */
    double *dt;
    size_t ndt, cap;
    long reports;
    FILE *csv;
    const opts *o;
} stats;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: " PROG " [options]\n"
            "Check the fsa speed-cap CAN frame as the vehicle controller sees it: AUTOSAR\n"
            "E2E Profile 1 (CRC-8 0x1D, start and XOR 0x00, data ID both bytes; the\n"
            "counter), the contents, the timeout. The summary counts the frames per P01\n"
            "state (OK, INITIAL, SYNC, OKSOMELOST, REPEATED, WRONGSEQUENCE, WRONGCRC).\n"
            "  -i, --iface IF       CAN interface to listen on (default vcan0); with --log,\n"
            "                       only that interface's lines (default: any)\n"
            "      --log F          read a candump log (candump -l/-L format) instead\n"
            "      --id ID          CAN ID (default 0x3A0; > 0x7FF = extended)\n"
            "      --data-id N      E2E data ID in the CRC (default 0x0FA5)\n"
            "      --period-ms P    nominal period, for jitter (default 20)\n"
            "      --timeout-ms T   largest allowed gap between frames (default 3 x period)\n"
            "      --out F          where the decoded caps go, one CSV line per frame (with a\n"
            "                       header): t_s,counter,cap_mps,sdd_min_mps2,sdd_max_mps2,\n"
            "                       flags,reason,status (empty fields for a rejected frame);\n"
            "                       default - : stdout, as the frames come, before the summary\n"
            "      --summary-only   no per-frame lines: the summary only\n"
            "      --duration-s S   stop after S seconds (listening)\n"
            "      --frames N       stop after N frames with the ID\n"
            "      --stop-idle-ms T stop once T ms pass without a frame after the first one\n"
            "                       (listening): the end of the stream, not a timeout\n"
            "  -q, --quiet          no per-violation messages\n"
            "  -h, --help           this text\n"
            "Runs until --duration-s, --frames, end of log, or SIGINT/SIGTERM.\n"
            "Exit status: 0 no violation, 3 violations (CRC, counter, DLC, contents,\n"
            "timeout, or no frame at all), 2 usage, 1 I/O error.\n");
}

static int parse_num(const char *s, double lo, double hi, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !(v >= lo && v <= hi)) {
        return 0;
    }
    *out = v;
    return 1;
}

static int parse_uint(const char *s, unsigned long hi, unsigned long *out)
{
    char *end;
    unsigned long v;
    if (s[0] == '-') {
        return 0;
    }
    errno = 0;
    v = strtoul(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0' || v > hi) {
        return 0;
    }
    *out = v;
    return 1;
}

static int parse_args(int argc, char **argv, opts *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->iface = "vcan0";
    o->id = FSA_CAPFRAME_DEFAULT_CAN_ID;
    o->data_id = FSA_CAPFRAME_DEFAULT_DATA_ID;
    o->period_ms = 20.0;
    o->timeout_ms = -1.0;
    o->frames = -1;
    o->duration_s = -1.0;
    o->stop_idle_ms = -1.0;
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        unsigned long u;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            exit(0);
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            o->quiet = 1;
            continue;
        } else if (!strcmp(a, "--summary-only")) {
            o->summary_only = 1;
            continue;
        }
        if (strcmp(a, "-i") && strcmp(a, "--iface") && strcmp(a, "--log") && strcmp(a, "--out") &&
            strcmp(a, "--id") && strcmp(a, "--data-id") && strcmp(a, "--period-ms") &&
            strcmp(a, "--timeout-ms") && strcmp(a, "--duration-s") && strcmp(a, "--frames") &&
            strcmp(a, "--stop-idle-ms")) {
            fprintf(stderr, PROG ": unknown option '%s' (see --help)\n", a);
            return 0;
        }
        if (v == NULL) {
            fprintf(stderr, PROG ": %s: missing value\n", a);
            return 0;
        }
        ++i;
        if (!strcmp(a, "-i") || !strcmp(a, "--iface")) {
            o->iface = v;
            o->iface_given = 1;
        } else if (!strcmp(a, "--log")) {
            o->log = v;
        } else if (!strcmp(a, "--out")) {
            o->out = v;
        } else if (!strcmp(a, "--id")) {
            if (!parse_uint(v, 0x1FFFFFFFul, &u)) {
                fprintf(stderr, PROG ": --id: '%s' is not a CAN ID\n", v);
                return 0;
            }
            o->id = (uint32_t)u;
        } else if (!strcmp(a, "--data-id")) {
            if (!parse_uint(v, 0xFFFFul, &u)) {
                fprintf(stderr, PROG ": --data-id: '%s' is not 0..0xFFFF\n", v);
                return 0;
            }
            o->data_id = (uint16_t)u;
        } else if (!strcmp(a, "--period-ms")) {
            if (!parse_num(v, 0.1, 1e6, &o->period_ms)) {
                fprintf(stderr, PROG ": --period-ms: '%s' is not in [0.1, 1e6]\n", v);
                return 0;
            }
        } else if (!strcmp(a, "--timeout-ms")) {
            if (!parse_num(v, 0.1, 1e7, &o->timeout_ms)) {
                fprintf(stderr, PROG ": --timeout-ms: '%s' is not in [0.1, 1e7]\n", v);
                return 0;
            }
        } else if (!strcmp(a, "--stop-idle-ms")) {
            if (!parse_num(v, 1.0, 1e7, &o->stop_idle_ms)) {
                fprintf(stderr, PROG ": --stop-idle-ms: '%s' is not in [1, 1e7]\n", v);
                return 0;
            }
        } else if (!strcmp(a, "--duration-s")) {
            if (!parse_num(v, 0.0, 1e7, &o->duration_s)) {
                fprintf(stderr, PROG ": --duration-s: '%s' is not in [0, 1e7]\n", v);
                return 0;
            }
        } else if (!strcmp(a, "--frames")) {
            if (!parse_uint(v, LONG_MAX, &u) || u == 0) {
                fprintf(stderr, PROG ": --frames: '%s' is not a positive count\n", v);
                return 0;
            }
            o->frames = (long)u;
        }
    }
    if (o->timeout_ms < 0.0) {
        o->timeout_ms = 3.0 * o->period_ms;
    }
    return 1;
}

static void report(stats *s, int64_t t_us, const char *fmt, const char *what)
{
    if (s->o->quiet) {
        return;
    }
    if (s->reports < MAX_REPORTS) {
        fprintf(stderr, PROG ": t=%lld.%06lld frame %ld: ", (long long)(t_us / 1000000),
                (long long)(t_us % 1000000), s->frames);
        fprintf(stderr, fmt, what);
        fputc('\n', stderr);
    } else if (s->reports == MAX_REPORTS) {
        fprintf(stderr, PROG ": further violations not shown\n");
    }
    s->reports++;
}

static void add_dt(stats *s, double dt_ms)
{
    if (s->ndt == s->cap) {
        size_t nc = s->cap ? 2 * s->cap : 1024;
        double *p = realloc(s->dt, nc * sizeof *p);
        if (p == NULL) {
            return; /* statistics degrade, checks go on */
        }
        s->dt = p;
        s->cap = nc;
    }
    s->dt[s->ndt++] = dt_ms;
}

/* Append "+tag" to the event list ev (of EV_SIZE). */
#define EV_SIZE 64
static void add_ev(char *ev, const char *tag)
{
    size_t n = strlen(ev);
    snprintf(ev + n, EV_SIZE - n, "+%s", tag);
}

/* One frame through the library's receiver (fsa_capframe_rx: AUTOSAR
 * E2E P01's check, the decode, the timeout); the monitor counts and
 * reports. A repeat (P01 REPEATED) and a jump (OKSOMELOST or
 * WRONGSEQUENCE) are both violations; SYNC (the frame after a
 * resynchronisation) is not. */
/* The P01 states in the summary's order. */
static const fsa_e2e_p01_status p01_states[8] = {
    FSA_E2E_P01_OK,        FSA_E2E_P01_INITIAL,    FSA_E2E_P01_SYNC,          FSA_E2E_P01_OKSOMELOST,
    FSA_E2E_P01_REPEATED,  FSA_E2E_P01_WRONGSEQUENCE, FSA_E2E_P01_WRONGCRC, FSA_E2E_P01_NONEWDATA};

static int p01_index(fsa_e2e_p01_status e)
{
    int k;
    for (k = 0; k < 7 && p01_states[k] != e; ++k) {
    }
    return k;
}

static void on_frame(stats *s, int64_t t_us, const uint8_t data[8], int dlc)
{
    char ev[EV_SIZE] = "";
    fsa_capframe_rx_result r;
    int ok = 0;
    s->frames++;
    (void)fsa_capframe_rx_frame(&s->rx, t_us, data, dlc, &r);
    s->p01[p01_index(r.e2e)]++;
    if (r.gap_us >= 0) {
        add_dt(s, (double)r.gap_us / 1000.0);
    } else {
        s->first_t = t_us;
    }
    if (r.timeout) {
        char msg[64];
        s->timeouts++;
        sprintf(msg, "%.3f ms", (double)r.gap_us / 1000.0);
        report(s, t_us, "timeout: gap %s", msg);
        add_ev(ev, "timeout");
    }
    s->have_t = 1;
    s->last_t = t_us;
    if (r.decode == FSA_E_DLC) {
        s->dlc++;
        report(s, t_us, "%s", fsa_status_str(r.decode));
        add_ev(ev, "dlc");
    } else if (r.decode == FSA_E_COUNTER) {
        s->counter15++;
        add_ev(ev, "counter15");
        report(s, t_us, "%s", fsa_status_str(r.decode));
    } else if (r.e2e == FSA_E2E_P01_WRONGCRC) {
        s->crc++;
        add_ev(ev, "crc");
        report(s, t_us, "%s", fsa_status_str(FSA_E_CRC));
    } else {
        if (r.e2e == FSA_E2E_P01_REPEATED) {
            s->repeats++;
            report(s, t_us, "counter repeated (%s)", "same as the previous frame");
            add_ev(ev, "repeat");
        } else if (r.e2e == FSA_E2E_P01_OKSOMELOST || r.e2e == FSA_E2E_P01_WRONGSEQUENCE) {
            char msg[96];
            int skipped = (int)r.delta - 1;
            s->jumps++;
            s->lost += skipped;
            sprintf(msg, "-> %u, %d missing (%s)", (unsigned)r.counter, skipped,
                    fsa_e2e_p01_status_str(r.e2e));
            report(s, t_us, "counter jump %s", msg);
            add_ev(ev, "jump");
        }
        if (r.decode == FSA_OK) {
            ok = 1;
            s->valid++;
        } else {
            s->content++;
            add_ev(ev, "content");
            report(s, t_us, "%s", fsa_status_str(r.decode));
        }
    }
    if (s->csv != NULL) {
        fprintf(s->csv, "%lld.%06lld,", (long long)(t_us / 1000000), (long long)(t_us % 1000000));
        if (ok) {
            fprintf(s->csv, "%u,%.3f,%.2f,%.2f,%lu,%u,", (unsigned)r.counter, r.msg.cap_mps,
                    r.msg.sdd_min_mps2, r.msg.sdd_max_mps2, (unsigned long)r.msg.flags,
                    (unsigned)r.msg.reason);
        } else {
            fprintf(s->csv, ",,,,,,");
        }
        fprintf(s->csv, "%s\n", ev[0] ? ev + 1 : "ok");
    }
}

static int64_t now_real_us(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    return (int64_t)tv.tv_sec * 1000000 + tv.tv_usec;
}

static int64_t now_mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static int done(const stats *s)
{
    return g_stop || (s->o->frames > 0 && s->frames >= s->o->frames);
}

static int run_log(stats *s)
{
    FILE *f = fopen(s->o->log, "r");
    char line[512], ifn[32];
    long ln = 0;
    if (f == NULL) {
        fprintf(stderr, PROG ": %s: %s\n", s->o->log, strerror(errno));
        return 1;
    }
    while (!done(s) && fgets(line, sizeof line, f) != NULL) {
        int64_t t;
        uint32_t id;
        uint8_t d[8];
        int dlc, r;
        ++ln;
        if (strchr(line, '\n') == NULL && !feof(f)) {
            fprintf(stderr, PROG ": %s:%ld: line too long\n", s->o->log, ln);
            fclose(f);
            return 1;
        }
        r = fsa_candump_parse(line, &t, ifn, sizeof ifn, &id, d, &dlc);
        if (r == FSA_CANDUMP_MALFORMED) {
            fprintf(stderr, PROG ": %s:%ld: not a candump log line\n", s->o->log, ln);
            fclose(f);
            return 1;
        }
        if (r != FSA_CANDUMP_FRAME || (s->o->iface_given && strcmp(ifn, s->o->iface) != 0)) {
            continue;
        }
        if ((id & ~FSA_CANDUMP_EFF) != s->o->id ||
            ((id & FSA_CANDUMP_EFF) != 0) != (s->o->id > 0x7FFu)) {
            continue;
        }
        on_frame(s, t, d, dlc);
    }
    fclose(f);
    return 0;
}

static void note(const stats *s, const char *what)
{
    if (!s->o->quiet) {
        fprintf(stderr, PROG ": %s %s\n", s->o->iface, what);
    }
}

/* Listen. The interface going down leaves the socket bound (reception
 * resumes when it is up again); the interface disappearing unbinds it, so
 * then the socket is re-opened every 100 ms until the interface is back. */
static int run_live(stats *s)
{
    int fd = fsa_can_rx_open(s->o->iface, s->o->id), down_reported = 0;
    int64_t t0 = now_mono_us(), last_try = 0;
    int64_t end = s->o->duration_s >= 0.0 ? t0 + (int64_t)(s->o->duration_s * 1e6) : INT64_MAX;
    if (fd < 0) {
        fprintf(stderr, PROG ": %s: %s\n", s->o->iface, strerror(-fd));
        fprintf(stderr,
                PROG ": no CAN interface %s to listen on: to check recorded frames, read a "
                "candump log with --log F (e.g. fsa-replay's --candump output); to listen, "
                "name the bus with -i IF (a virtual one: ip link add dev vcan0 type vcan; "
                "ip link set up vcan0)\n",
                s->o->iface);
        return 1;
    }
    note(s, "listening");
    while (!done(s)) {
        struct pollfd pfd;
        int64_t now = now_mono_us(), wait_ms;
        int r;
        if (now >= end) {
            break;
        }
        if (s->o->stop_idle_ms > 0.0 && s->have_t &&
            (double)(now - s->last_mono) >= s->o->stop_idle_ms * 1000.0) {
            s->idle_stop = 1;
            break;
        }
        if (fd < 0 && now - last_try >= 100000) {
            last_try = now;
            fd = fsa_can_rx_open(s->o->iface, s->o->id);
            if (fd >= 0) {
                note(s, "is back: listening again");
            }
        }
        wait_ms = (end - now) / 1000 + 1;
        if (wait_ms > 100) {
            wait_ms = 100;
        }
        pfd.fd = fd;
        pfd.events = POLLIN;
        pfd.revents = 0;
        r = fd >= 0 ? poll(&pfd, 1, (int)wait_ms) : poll(NULL, 0, (int)wait_ms);
        if (r < 0 && errno != EINTR) {
            fprintf(stderr, PROG ": poll: %s\n", strerror(errno));
            if (fd >= 0) {
                close(fd);
            }
            return 1;
        }
        while (r > 0 && fd >= 0 && !done(s)) {
            uint32_t id;
            uint8_t d[8];
            int dlc;
            int64_t t;
            int k = fsa_can_rx_read(fd, &id, d, &dlc, &t);
            if (k == 0) {
                break;
            }
            if (k == -ENETDOWN) { /* the socket stays bound: go on */
                if (!down_reported) {
                    note(s, "went down");
                }
                down_reported = 1;
                break;
            }
            if (k == -ENODEV || k == -ENXIO) { /* unbound: re-open */
                note(s, "disappeared: re-opening");
                close(fd);
                fd = -1;
                last_try = now_mono_us();
                break;
            }
            if (k < 0) {
                fprintf(stderr, PROG ": read: %s\n", strerror(-k));
                close(fd);
                return 1;
            }
            down_reported = 0;
            if (id != s->o->id) {
                /* Not ours: the socket's filter (set before bind) passes
                 * only o->id, so this never happens; never decode it. */
                continue;
            }
            s->last_mono = now_mono_us();
            on_frame(s, t, d, dlc);
        }
    }
    if (fd >= 0) {
        close(fd);
    }
    /* Silence after the last frame is a timeout too (the sender stopped),
     * unless it is the end of the stream --stop-idle-ms waited for. */
    if (s->idle_stop) {
        note(s, "idle: stopped (--stop-idle-ms)");
    } else if (s->have_t && !(s->o->frames > 0 && s->frames >= s->o->frames)) {
        int64_t t = now_real_us();
        fsa_capframe_rx_result r;
        (void)fsa_capframe_rx_none(&s->rx, t, &r); /* the receiver's timeout */
        if (r.timeout) {
            char msg[64];
            s->timeouts++;
            sprintf(msg, "%.3f ms", (double)r.gap_us / 1000.0);
            report(s, t, "timeout: no frame for the last %s", msg);
        }
    }
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void summary(stats *s)
{
    double mn = 0, mx = 0, mean = 0, sd = 0, p50 = 0, p99 = 0, jit = 0;
    long viol = s->crc + s->counter15 + s->content + s->dlc + s->repeats + s->jumps + s->timeouts;
    const opts *o = s->o;
    if (s->ndt > 0) {
        double sum = 0, ss = 0;
        size_t i;
        for (i = 0; i < s->ndt; ++i) {
            sum += s->dt[i];
            if (fabs(s->dt[i] - o->period_ms) > jit) {
                jit = fabs(s->dt[i] - o->period_ms);
            }
        }
        mean = sum / (double)s->ndt;
        for (i = 0; i < s->ndt; ++i) {
            ss += (s->dt[i] - mean) * (s->dt[i] - mean);
        }
        sd = s->ndt > 1 ? sqrt(ss / (double)(s->ndt - 1)) : 0.0;
        qsort(s->dt, s->ndt, sizeof *s->dt, cmp_double);
        mn = s->dt[0];
        mx = s->dt[s->ndt - 1];
        p50 = s->dt[(s->ndt - 1) / 2];
        p99 = s->dt[(size_t)((double)(s->ndt - 1) * 0.99)];
    }
    printf(PROG ": %s%s id 0x%lX data-id 0x%04X period %.3f ms timeout %.3f ms\n",
           o->log ? "log " : "", o->log ? o->log : o->iface, (unsigned long)o->id,
           (unsigned)o->data_id, o->period_ms, o->timeout_ms);
    printf("  frames %ld (valid %ld) over %.3f s\n", s->frames, s->valid,
           s->have_t ? (double)(s->last_t - s->first_t) / 1e6 : 0.0);
    printf("  crc errors %ld, counter errors %ld (repeats %ld, jumps %ld, %ld frames missing), "
           "counter 15 %ld, contents %ld, dlc %ld, timeouts %ld\n",
           s->crc, s->repeats + s->jumps, s->repeats, s->jumps, s->lost, s->counter15,
           s->content, s->dlc, s->timeouts);
    printf("  AUTOSAR E2E P01 states (receiver called once per frame):");
    {
        int k;
        for (k = 0; k < 8; ++k) {
            printf("%s %s %ld", k ? "," : "", fsa_e2e_p01_status_str(p01_states[k]) + sizeof "E2E_P01STATUS_" - 1, s->p01[k]);
        }
    }
    printf(" (NONEWDATA: DLC or counter-15 frames, no E2E check)\n");
    if (s->ndt > 0) {
        printf("  period ms: min %.3f max %.3f mean %.3f std %.3f p50 %.3f p99 %.3f; "
               "jitter (max |period - %.3f|) %.3f ms\n",
               mn, mx, mean, sd, p50, p99, o->period_ms, jit);
    }
    printf("summary: frames=%ld valid=%ld crc_errors=%ld counter_errors=%ld repeats=%ld jumps=%ld "
           "lost=%ld counter15=%ld content_errors=%ld dlc_errors=%ld timeouts=%ld "
           "period_min_ms=%.3f period_max_ms=%.3f period_mean_ms=%.3f period_std_ms=%.3f "
           "period_p99_ms=%.3f jitter_max_ms=%.3f violations=%ld\n",
           s->frames, s->valid, s->crc, s->repeats + s->jumps, s->repeats, s->jumps, s->lost,
           s->counter15, s->content, s->dlc, s->timeouts, mn, mx, mean, sd, p99, jit,
           viol + (s->frames == 0));
    if (s->frames == 0) {
        printf("result: FAIL (no frame with the ID)\n");
    } else {
        printf("result: %s\n", viol ? "FAIL (violations)" : "PASS");
    }
}

int main(int argc, char **argv)
{
    opts o;
    stats s;
    struct sigaction sa;
    int rc;
    long viol;
    if (!parse_args(argc, argv, &o)) {
        usage(stderr);
        return 2;
    }
    memset(&s, 0, sizeof s);
    s.o = &o;
    (void)fsa_capframe_rx_init(&s.rx, o.data_id, (int64_t)floor(o.timeout_ms * 1000.0));
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (!o.summary_only) {
        /* The decoded caps are the controller's view: logged by default
         * (issue #5), line-buffered so that each frame's line is out as it
         * is decoded, also into a pipe. */
        if (o.out == NULL || !strcmp(o.out, "-")) {
            o.out = "stdout";
            s.csv = stdout;
        } else if ((s.csv = fopen(o.out, "w")) == NULL) {
            fprintf(stderr, PROG ": %s: %s\n", o.out, strerror(errno));
            return 1;
        }
        setvbuf(s.csv, NULL, _IOLBF, 0);
        fprintf(s.csv, "t_s,counter,cap_mps,sdd_min_mps2,sdd_max_mps2,flags,reason,status\n");
    }
    rc = o.log != NULL ? run_log(&s) : run_live(&s);
    if (s.csv != NULL && (s.csv == stdout ? fflush(s.csv) : fclose(s.csv)) != 0) {
        fprintf(stderr, PROG ": %s: %s\n", o.out, strerror(errno));
        rc = 1;
    }
    if (rc != 0) {
        free(s.dt);
        return rc;
    }
    summary(&s);
    fflush(stdout);
    free(s.dt);
    viol = s.crc + s.counter15 + s.content + s.dlc + s.repeats + s.jumps + s.timeouts;
    return (viol > 0 || s.frames == 0) ? 3 : 0;
}
