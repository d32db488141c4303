/* The CAN port without a CAN bus: candump line format and parser, argument
 * checks, the send schedule, the down-state re-open throttle of
 * fsa_can_port (on a host without CAN support, or with no such interface,
 * the port stays down and retries at most once per retry_us), and
 * fsa-can-monitor on candump logs ($FSA_BUILD/fsa-can-monitor --log). The
 * port on a real (virtual) bus is tested by tests/hil/. */
#define _DEFAULT_SOURCE
#include "support.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <linux/can.h> /* CAN_EFF_FLAG, CAN_RTR_FLAG */

#include "fsa/capframe.h"
#include "fsa_can.h"
#include "fsa_candump.h"
#include "scratch.h"

static void test_candump_format(void **state)
{
    static const uint8_t d[8] = {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77};
    char buf[FSA_CANDUMP_LINE_MAX];
    (void)state;
    assert_int_equal(fsa_candump_format(buf, sizeof buf, 1700000000123456LL, "vcan0", 0x3A0, d, 8),
                     47);
    assert_string_equal(buf, "(1700000000.123456) vcan0 3A0#0011223344556677\n");
    /* zero padding of seconds and microseconds, small ID, DLC 0 */
    assert_true(fsa_candump_format(buf, sizeof buf, 5000007LL, "can1", 0x7, d, 0) > 0);
    assert_string_equal(buf, "(0000000005.000007) can1 007#\n");
    /* extended: by value, or forced by the flag */
    assert_true(fsa_candump_format(buf, sizeof buf, 0, "vcan0", 0x18FEF100u, d + 6, 2) > 0);
    assert_string_equal(buf, "(0000000000.000000) vcan0 18FEF100#6677\n");
    assert_true(fsa_candump_format(buf, sizeof buf, 0, "vcan0", 0x3A0u | FSA_CANDUMP_EFF, d, 1) > 0);
    assert_string_equal(buf, "(0000000000.000000) vcan0 000003A0#00\n");
    /* bad arguments, short buffer */
    assert_int_equal(fsa_candump_format(buf, sizeof buf, -1, "vcan0", 1, d, 8), -1);
    assert_int_equal(fsa_candump_format(buf, sizeof buf, 0, "vcan0", 0x20000000u, d, 8), -1);
    assert_int_equal(fsa_candump_format(buf, sizeof buf, 0, "vcan0", 1, d, 9), -1);
    assert_int_equal(fsa_candump_format(buf, sizeof buf, 0, "v can", 1, d, 8), -1);
    assert_int_equal(fsa_candump_format(buf, sizeof buf, 0, "", 1, d, 8), -1);
    assert_int_equal(fsa_candump_format(buf, sizeof buf, 0, "vcan0", 1, NULL, 8), -1);
    assert_int_equal(fsa_candump_format(buf, 47, 1700000000123456LL, "vcan0", 0x3A0, d, 8), -1);
    assert_string_equal(buf, "");
    assert_int_equal(fsa_candump_format(buf, 48, 1700000000123456LL, "vcan0", 0x3A0, d, 8), 47);
}

static void test_candump_parse(void **state)
{
    int64_t t;
    char ifn[16];
    uint32_t id;
    uint8_t d[8];
    int dlc;
    (void)state;
    assert_int_equal(fsa_candump_parse("(1700000000.123456) vcan0 3A0#0011223344556677\n", &t, ifn,
                                       sizeof ifn, &id, d, &dlc),
                     FSA_CANDUMP_FRAME);
    assert_true(t == 1700000000123456LL);
    assert_string_equal(ifn, "vcan0");
    assert_int_equal(id, 0x3A0);
    assert_int_equal(dlc, 8);
    assert_int_equal(d[0], 0x00);
    assert_int_equal(d[7], 0x77);
    /* candump -x direction, CRLF, lower case, short fraction, cansend dots */
    assert_int_equal(fsa_candump_parse("(1.5) can0 1ab#de.ad R\r\n", &t, ifn, sizeof ifn, &id, d,
                                       &dlc),
                     FSA_CANDUMP_FRAME);
    assert_true(t == 1500000);
    assert_int_equal(id, 0x1AB);
    assert_int_equal(dlc, 2);
    assert_int_equal(d[0], 0xDE);
    assert_int_equal(d[1], 0xAD);
    assert_int_equal(d[2], 0);
    /* extended, empty data, truncated interface name */
    assert_int_equal(fsa_candump_parse("(0000000009.000001) longername0 18FEF100#", &t, ifn, 5, &id,
                                       d, &dlc),
                     FSA_CANDUMP_FRAME);
    assert_int_equal(id, 0x18FEF100u | FSA_CANDUMP_EFF);
    assert_int_equal(dlc, 0);
    assert_string_equal(ifn, "long");
    /* skipped */
    assert_int_equal(fsa_candump_parse("\n", &t, ifn, sizeof ifn, &id, d, &dlc), FSA_CANDUMP_SKIP);
    assert_int_equal(fsa_candump_parse("# comment", &t, ifn, sizeof ifn, &id, d, &dlc),
                     FSA_CANDUMP_SKIP);
    assert_int_equal(fsa_candump_parse("(1.000000) vcan0 3A0#R", &t, ifn, sizeof ifn, &id, d, &dlc),
                     FSA_CANDUMP_SKIP);
    assert_int_equal(fsa_candump_parse("(1.000000) vcan0 3A0##10011", &t, ifn, sizeof ifn, &id, d,
                                       &dlc),
                     FSA_CANDUMP_SKIP);
    assert_int_equal(fsa_candump_parse("(1.000000) vcan0 20000080#0000000000000000", &t, ifn,
                                       sizeof ifn, &id, d, &dlc),
                     FSA_CANDUMP_SKIP);
    /* malformed */
    {
        static const char *bad[] = {
            "1700000000.123456 vcan0 3A0#00",     /* no parentheses */
            "(1700000000.123456)vcan0 3A0#00",    /* no space */
            "(1700000000) vcan0 3A0#00",          /* no fraction */
            "(.5) vcan0 3A0#00",                  /* no seconds */
            "(1.5) vcan0 3A0 00",                 /* no '#' */
            "(1.5) vcan0 3A0#0",                  /* odd nibble */
            "(1.5) vcan0 3A0#001122334455667788", /* 9 bytes */
            "(1.5) vcan0 3A0#0G",                 /* not hex */
            "(1.5) vcan0 800#00",                 /* 3 digits above 0x7FF */
            "(1.5) vcan0 3A00#00",                /* 4-digit ID */
            "(1.5) vcan0 3A0#00 X",               /* trailing garbage */
            "(1.5) vcan0",                        /* no frame */
            "(1.1234567890) vcan0 3A0#00",        /* 10 fraction digits */
        };
        size_t i;
        for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
            if (fsa_candump_parse(bad[i], &t, ifn, sizeof ifn, &id, d, &dlc) !=
                FSA_CANDUMP_MALFORMED) {
                print_error("accepted: %s\n", bad[i]);
                fail();
            }
        }
    }
}

static void test_candump_roundtrip(void **state)
{
    char buf[FSA_CANDUMP_LINE_MAX], ifn[16];
    uint8_t d[8], e[8];
    uint32_t id, ids[] = {0, 0x3A0, 0x7FF, 0x800, 0x1FFFFFFF};
    int64_t t;
    int dlc, n, k, j;
    (void)state;
    for (k = 0; k < 5; ++k) {
        for (n = 0; n <= 8; ++n) {
            for (j = 0; j < 8; ++j) {
                d[j] = (uint8_t)(17 * j + 31 * n + k);
            }
            assert_true(fsa_candump_format(buf, sizeof buf, 1234567890000000LL + n, "vcan0",
                                           ids[k], d, n) > 0);
            assert_int_equal(fsa_candump_parse(buf, &t, ifn, sizeof ifn, &id, e, &dlc),
                             FSA_CANDUMP_FRAME);
            assert_true(t == 1234567890000000LL + n);
            assert_int_equal(id & ~FSA_CANDUMP_EFF, ids[k]);
            assert_int_equal((id & FSA_CANDUMP_EFF) != 0, ids[k] > 0x7FF);
            assert_int_equal(dlc, n);
            assert_memory_equal(d, e, (size_t)n);
        }
    }
}

static fsa_cap_msg cap_msg(void)
{
    fsa_cap_msg m;
    m.cap_mps = 3.0;
    m.sdd_min_mps2 = -2.0;
    m.sdd_max_mps2 = 1.0;
    m.flags = 0;
    m.reason = 0;
    return m;
}

static void test_port_args(void **state)
{
    fsa_can_port p;
    fsa_cap_msg m = cap_msg();
    (void)state;
    assert_int_equal(fsa_can_port_open(NULL, "vcan0", 0x3A0, 1), -EINVAL);
    assert_int_equal(fsa_can_port_open(&p, NULL, 0x3A0, 1), -EINVAL);
    assert_int_equal(fsa_can_port_open(&p, "", 0x3A0, 1), -EINVAL);
    assert_int_equal(fsa_can_port_open(&p, "a-name-far-too-long", 0x3A0, 1), -EINVAL);
    assert_int_equal(fsa_can_port_open(&p, "vcan0", 0x20000000u, 1), -EINVAL);
    assert_int_equal(fsa_can_port_send(&p, &m, 0), -EINVAL); /* not opened */
    assert_false(fsa_can_port_is_up(&p));
    assert_int_equal(fsa_can_port_send(NULL, &m, 0), -EINVAL);
    fsa_can_port_close(&p);
    fsa_can_port_close(NULL);
    assert_int_equal(fsa_can_rx_open(NULL, 0x3A0), -EINVAL);
    assert_int_equal(fsa_can_rx_open("vcan0", 0x20000000u), -EINVAL);
}

/* Extended IDs (> 0x7FF) go out with CAN_EFF_FLAG, standard ones without;
 * the receive filter takes exactly its ID in its own format. Matched as the
 * kernel's CAN_RAW does: (frame & mask) == (filter & mask). A port opened
 * with an extended ID keeps it (no socket needed: down here). */
static int filter_passes(uint32_t filter_of, uint32_t wire)
{
    uint32_t fid, fmask;
    fsa_can_rx_filter(filter_of, &fid, &fmask);
    return (wire & fmask) == (fid & fmask);
}

static void test_wire_id_and_filter(void **state)
{
    const uint32_t ext = 0x18FEF1A0u, std = 0x1A0u; /* the same low 11 bits */
    fsa_can_port p;
    (void)state;
    assert_int_equal(fsa_can_wire_id(0x3A0u), 0x3A0u);
    assert_int_equal(fsa_can_wire_id(0x7FFu), 0x7FFu);
    assert_int_equal(fsa_can_wire_id(0x800u), 0x800u | CAN_EFF_FLAG);
    assert_int_equal(fsa_can_wire_id(ext), ext | CAN_EFF_FLAG);
    assert_int_equal(fsa_can_wire_id(0x1FFFFFFFu), 0x1FFFFFFFu | CAN_EFF_FLAG);
    assert_true(filter_passes(ext, fsa_can_wire_id(ext)));
    assert_true(filter_passes(std, fsa_can_wire_id(std)));
    assert_false(filter_passes(std, fsa_can_wire_id(ext))); /* the format is part of the ID */
    assert_false(filter_passes(ext, std));
    assert_false(filter_passes(ext, fsa_can_wire_id(ext ^ 0x00010000u)));
    assert_false(filter_passes(ext, fsa_can_wire_id(ext) | CAN_RTR_FLAG)); /* data frames only */
    assert_false(filter_passes(std, std | CAN_RTR_FLAG));
    assert_true(fsa_can_port_open(&p, "fsanone9", ext, FSA_CAPFRAME_DEFAULT_DATA_ID) != -EINVAL);
    assert_true(p.valid);
    assert_int_equal(p.can_id, ext);
    fsa_can_port_close(&p);
}

/* No such interface (or no CAN at all): down from the start, re-open
 * attempts at most once per retry_us, frames dropped, never an error that
 * is not a down state. */
static void test_port_down_throttle(void **state)
{
    fsa_can_port p;
    fsa_cap_msg m = cap_msg();
    int rc, i;
    int64_t t;
    (void)state;
    rc = fsa_can_port_open(&p, "fsanone9", 0x3A0, FSA_CAPFRAME_DEFAULT_DATA_ID);
    assert_true(rc < 0 && rc != -EINVAL);
    assert_false(fsa_can_port_is_up(&p));
    assert_int_equal(p.c.down, 1);
    assert_int_equal(p.c.down_events, 1);
    assert_int_equal(p.c.last_errno, -rc);
    assert_int_equal(p.retry_us, FSA_CAN_DEFAULT_RETRY_US);
    /* first send: re-open at once */
    assert_true(fsa_can_port_send(&p, &m, 1000000) < 0);
    assert_int_equal(p.c.reopen_attempts, 1);
    assert_int_equal(p.c.dropped_down, 1);
    /* 20 ms sends for 5 s: one attempt per 500 ms */
    for (i = 1, t = 1000000; i <= 250; ++i) {
        t += 20000;
        assert_true(fsa_can_port_send(&p, &m, t) < 0);
    }
    assert_int_equal(p.c.reopen_attempts, 11);
    assert_int_equal(p.c.dropped_down, 251);
    assert_int_equal(p.c.sent, 0);
    assert_int_equal(p.c.tx_errors, 0);
    assert_int_equal(p.c.down_events, 1); /* still the same down period */
    assert_int_equal(p.c.reopens, 0);
    assert_int_equal(p.counter, 0); /* nothing went out: counter unchanged */
    /* retry period may be changed */
    p.retry_us = 0;
    assert_true(fsa_can_port_send(&p, &m, t) < 0);
    assert_int_equal(p.c.reopen_attempts, 12);
    fsa_can_port_close(&p);
}

static void test_port_due(void **state)
{
    fsa_can_port p;
    int64_t t;
    int n = 0;
    (void)state;
    memset(&p, 0, sizeof p);
    assert_true(fsa_can_port_due(&p, 1000, 20000)); /* first: due */
    assert_true(fsa_can_port_next_due(&p) == 21000);
    assert_false(fsa_can_port_due(&p, 20999, 20000));
    assert_true(fsa_can_port_due(&p, 21500, 20000)); /* late by 500 us: no drift */
    assert_true(fsa_can_port_next_due(&p) == 41000);
    /* polled every 1 ms for 1 s: exactly 50 due */
    for (t = 41000; t < 1041000; t += 1000) {
        n += fsa_can_port_due(&p, t, 20000);
    }
    assert_int_equal(n, 50);
    /* a whole period behind: restart from now, no catch-up burst */
    assert_true(fsa_can_port_due(&p, 5000000, 20000));
    assert_true(fsa_can_port_next_due(&p) == 5020000);
    assert_false(fsa_can_port_due(&p, 5000001, 20000));
    assert_false(fsa_can_port_due(NULL, 0, 20000));
}

/* ---- fsa-can-monitor on logs --------------------------------------- */

static char mon[1200], dir[64], home[1024];

static int mon_setup(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/fsa_test_can_XXXXXX");
    return enter_scratch("fsa-can-monitor", mon, sizeof mon, home, sizeof home, dir);
}

static int mon_teardown(void **state)
{
    static const char *const names[] = {"a.log", "out.txt", "err.txt", "out.csv"};
    (void)state;
    return leave_scratch(names, sizeof names / sizeof names[0], home, dir);
}

/* Log writer: frame k of a clean 20 ms sequence, then edits. */
typedef struct logw {
    FILE *f;
    int64_t t;
} logw;

static void frame_k(int k, uint8_t d[8])
{
    fsa_cap_msg m = cap_msg();
    fsa_capframe_encoding how = FSA_CAPFRAME_STOPPED;
    m.cap_mps = 2.0 + 0.01 * k;
    assert_int_equal(fsa_capframe_encode(&m, (uint8_t)(k % 15), FSA_CAPFRAME_DEFAULT_DATA_ID, d, &how),
                     FSA_OK);
    assert_int_equal(how, FSA_CAPFRAME_EXACT);
}

static void put(logw *w, const char *ifn, uint32_t id, const uint8_t *d, int dlc, int64_t dt_us)
{
    char line[FSA_CANDUMP_LINE_MAX];
    w->t += dt_us;
    assert_true(fsa_candump_format(line, sizeof line, w->t, ifn, id, d, dlc) > 0);
    fputs(line, w->f);
}

static logw open_log(void)
{
    logw w;
    w.f = fopen("a.log", "w");
    assert_non_null(w.f);
    w.t = 1700000000000000LL;
    return w;
}

/* Run the monitor; return its exit status, stdout in out.txt. */
static int run_mon(const char *args)
{
    char cmd[2048];
    int st;
    snprintf(cmd, sizeof cmd, "'%s' %s >out.txt 2>err.txt", mon, args);
    st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Value of key= in the monitor's "summary:" line. */
static double summary_value(const char *key)
{
    char line[1024], pat[64];
    FILE *f = fopen("out.txt", "r");
    assert_non_null(f);
    snprintf(pat, sizeof pat, " %s=", key);
    while (fgets(line, sizeof line, f) != NULL) {
        const char *p;
        if (strncmp(line, "summary:", 8) == 0 && (p = strstr(line, pat)) != NULL) {
            fclose(f);
            return atof(p + strlen(pat));
        }
    }
    fclose(f);
    print_error("no %s in the summary\n", key);
    fail();
    return -1;
}

static void test_monitor_clean_log(void **state)
{
    logw w = open_log();
    uint8_t d[8];
    int k, lines = 0;
    char line[256];
    FILE *f;
    (void)state;
    for (k = 0; k < 100; ++k) {
        frame_k(k, d);
        put(&w, "vcan0", 0x3A0, d, 8, k == 0 ? 0 : (k % 2 ? 19500 : 20500));
        put(&w, "vcan0", 0x123, d, 3, 1); /* other IDs are ignored */
    }
    fclose(w.f);
    assert_int_equal(run_mon("--log a.log --out out.csv"), 0);
    assert_true(summary_value("frames") == 100);
    assert_true(summary_value("valid") == 100);
    assert_true(summary_value("violations") == 0);
    assert_close_abs(summary_value("period_min_ms"), 19.501, 1e-9);
    assert_close_abs(summary_value("period_max_ms"), 20.501, 1e-9);
    assert_close_abs(summary_value("jitter_max_ms"), 0.501, 1e-9);
    f = fopen("out.csv", "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "t_s,counter,cap_mps,sdd_min_mps2,sdd_max_mps2,flags,reason,status\n");
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "1700000000.000000,0,2.000,-2.00,1.00,0,0,ok\n");
    for (lines = 2; fgets(line, sizeof line, f) != NULL; ++lines) {
    }
    fclose(f);
    assert_int_equal(lines, 101);
    /* --frames stops early */
    assert_int_equal(run_mon("--log a.log --frames 10"), 0);
    assert_true(summary_value("frames") == 10);
}

/* Lines of a file that start with prefix. */
static int count_lines(const char *path, const char *prefix)
{
    char line[1024];
    int n = 0;
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        n += strncmp(line, prefix, strlen(prefix)) == 0;
    }
    fclose(f);
    return n;
}

/* Issue #5: the stand-in logs the decoded caps. Without --out they go to
 * stdout, one CSV line per frame (header first, the summary after them);
 * --out F moves them to F; --summary-only leaves them out. A rejected
 * frame has a line with empty fields and its violation. */
static void test_monitor_logs_caps_by_default(void **state)
{
    logw w = open_log();
    uint8_t d[8];
    char line[256];
    FILE *f;
    int k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        frame_k(k, d);
        put(&w, "vcan0", 0x3A0, d, 8, 20000);
    }
    frame_k(3, d);
    d[3] ^= 0x10; /* a CRC error */
    put(&w, "vcan0", 0x3A0, d, 8, 20000);
    fclose(w.f);
    assert_int_equal(run_mon("--log a.log -q"), 3);
    f = fopen("out.txt", "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "t_s,counter,cap_mps,sdd_min_mps2,sdd_max_mps2,flags,reason,status\n");
    for (k = 0; k < 3; ++k) {
        char want[128];
        assert_non_null(fgets(line, sizeof line, f));
        snprintf(want, sizeof want, "1700000000.%06d,%d,%.3f,-2.00,1.00,0,0,ok\n", 20000 * (k + 1), k,
                 2.0 + 0.01 * k);
        assert_string_equal(line, want);
    }
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "1700000000.080000,,,,,,,crc\n");
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "fsa-can-monitor: log a.log")); /* then the summary */
    fclose(f);
    assert_true(summary_value("frames") == 4);
    assert_true(summary_value("crc_errors") == 1);
    /* --out F: the lines in F, none on stdout */
    assert_int_equal(run_mon("--log a.log -q --out out.csv"), 3);
    assert_int_equal(count_lines("out.txt", "1700000000."), 0);
    assert_int_equal(count_lines("out.csv", "1700000000."), 4);
    /* --out - is stdout; --summary-only: no line anywhere */
    assert_int_equal(run_mon("--log a.log -q --out -"), 3);
    assert_int_equal(count_lines("out.txt", "1700000000."), 4);
    assert_int_equal(run_mon("--log a.log -q --summary-only"), 3);
    assert_int_equal(count_lines("out.txt", "1700000000."), 0);
    assert_int_equal(count_lines("out.txt", "t_s,"), 0);
    assert_true(summary_value("frames") == 4);
}

static void test_monitor_violations_log(void **state)
{
    logw w = open_log();
    uint8_t d[8];
    int k;
    (void)state;
    for (k = 0; k < 5; ++k) { /* 0..4 clean */
        frame_k(k, d);
        put(&w, "vcan0", 0x3A0, d, 8, 20000);
    }
    frame_k(5, d);
    d[3] ^= 0x10; /* corrupted 5: crc */
    put(&w, "vcan0", 0x3A0, d, 8, 20000);
    frame_k(5, d); /* 5 (retransmitted intact: continuity from 4 holds) */
    put(&w, "vcan0", 0x3A0, d, 8, 20000);
    put(&w, "vcan0", 0x3A0, d, 8, 20000); /* 5 again: repeat */
    frame_k(8, d);                        /* 8: jump, 2 missing */
    put(&w, "vcan0", 0x3A0, d, 8, 20000);
    frame_k(9, d);
    put(&w, "vcan0", 0x3A0, d, 4, 20000); /* dlc 4 */
    frame_k(9, d);
    put(&w, "vcan0", 0x3A0, d, 8, 100000); /* 9 after 100 ms: timeout */
    frame_k(10, d);
    d[6] ^= 0x01;
    put(&w, "vcan1", 0x3A0, d, 8, 5000); /* another bus: ignored with --iface */
    frame_k(10, d);
    put(&w, "vcan0", 0x3A0, d, 8, 15000);
    assert_int_equal(fsa_capframe_encode(&(fsa_cap_msg){1.0, -1.0, 1.0, 0, 0}, 14,
                                         FSA_CAPFRAME_DEFAULT_DATA_ID, d, NULL),
                     FSA_OK);
    d[1] = (uint8_t)((d[1] & 0xF0) | 0x0F); /* counter 15, good CRC */
    d[0] = fsa_capframe_crc(d, FSA_CAPFRAME_DEFAULT_DATA_ID);
    put(&w, "vcan0", 0x3A0, d, 8, 20000);
    frame_k(11, d);
    put(&w, "vcan0", 0x3A0, d, 8, 20000);
    fclose(w.f);
    assert_int_equal(run_mon("--log a.log --iface vcan0 --out out.csv -q"), 3);
    assert_true(summary_value("frames") == 14);
    assert_true(summary_value("valid") == 11);
    assert_true(summary_value("crc_errors") == 1);
    assert_true(summary_value("repeats") == 1);
    assert_true(summary_value("jumps") == 1);
    assert_true(summary_value("lost") == 2);
    assert_true(summary_value("counter_errors") == 2);
    assert_true(summary_value("counter15") == 1);
    assert_true(summary_value("dlc_errors") == 1);
    assert_true(summary_value("timeouts") == 1);
    assert_true(summary_value("violations") == 6);
    /* the same frames in AUTOSAR E2E P01's states (worked out by hand: the
     * check widens MaxDeltaCounter per call, so 5 -> 8 after the repeat is
     * OKSOMELOST; the DLC-4 and counter-15 frames get no E2E check) */
    assert_int_equal(count_lines("out.txt", "  AUTOSAR E2E P01 states (receiver called once per frame): "
                                            "OK 8, INITIAL 1, SYNC 0, OKSOMELOST 1, REPEATED 1, "
                                            "WRONGSEQUENCE 0, WRONGCRC 1, NONEWDATA 2"), 1);
    /* without --iface the vcan1 frame counts (a CRC error) */
    assert_int_equal(run_mon("--log a.log -q"), 3);
    assert_true(summary_value("frames") == 15);
    assert_true(summary_value("crc_errors") == 2);
    /* a wrong data ID: every frame a CRC error */
    assert_int_equal(run_mon("--log a.log --data-id 0x0FA4 -q"), 3);
    assert_true(summary_value("valid") == 0);
    /* a longer timeout: no timeout */
    assert_int_equal(run_mon("--log a.log --iface vcan0 --timeout-ms 150 -q"), 3);
    assert_true(summary_value("timeouts") == 0);
}

static void test_monitor_errors(void **state)
{
    FILE *f;
    (void)state;
    f = fopen("a.log", "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(run_mon("--log a.log"), 3); /* no frame at all */
    assert_true(summary_value("frames") == 0);
    f = fopen("a.log", "w");
    assert_non_null(f);
    fputs("(1700000000.000000) vcan0 3A0#00\nnot a line\n", f);
    fclose(f);
    assert_int_equal(run_mon("--log a.log"), 1);
    assert_int_equal(run_mon("--log /nonexistent/x.log"), 1);
    assert_int_equal(run_mon("--bogus"), 2);
    assert_int_equal(run_mon("--frames 0"), 2);
    assert_int_equal(run_mon("--id 0x20000000"), 2);
    assert_int_equal(run_mon("--timeout-ms"), 2);
    assert_int_equal(run_mon("--help"), 0);
}

/* Without a bus (an interface that does not exist) the monitor fails with
 * status 1 and points at --log, the way to check recorded frames. */
static void test_monitor_no_bus_points_at_log(void **state)
{
    char line[1024];
    int hint = 0;
    FILE *f;
    (void)state;
    assert_int_equal(run_mon("-i fsanobus0 --summary-only"), 1);
    f = fopen("err.txt", "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        hint += strstr(line, "fsanobus0") != NULL && strstr(line, "--log F") != NULL;
    }
    fclose(f);
    assert_int_equal(hint, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_candump_format),   cmocka_unit_test(test_candump_parse),
        cmocka_unit_test(test_candump_roundtrip), cmocka_unit_test(test_port_args),
        cmocka_unit_test(test_port_down_throttle), cmocka_unit_test(test_port_due),
        cmocka_unit_test(test_wire_id_and_filter),
        cmocka_unit_test(test_monitor_clean_log), cmocka_unit_test(test_monitor_logs_caps_by_default),
        cmocka_unit_test(test_monitor_violations_log),
        cmocka_unit_test(test_monitor_errors),
        cmocka_unit_test(test_monitor_no_bus_points_at_log),
    };
    return cmocka_run_group_tests(tests, mon_setup, mon_teardown);
}
