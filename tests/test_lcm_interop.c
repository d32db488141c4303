/* The project's outputs through third-party clients, as a new user would
 * meet them: an AUTOSAR E2E Profile 1 checker written apart from the C code
 * (tests/check_e2e_p01.py) over the bundled drive's frames; the daemon's
 * status, live on LCM (lcm-logplayer -> fsa-governor --clock log ->
 * lcm-logger), decoded by the Python types of lcm-gen --python and the Java
 * types of fsa_lcm.jar (lcm-spy's) with the names of the .lcm constants,
 * against the C decode; the loud failures (the daemon on the wall clock
 * under lcm-logplayer, fsa-replay with a wrong [map] cell_m, a truncated
 * log); and the status CSV's exact values against the frames. */
#define _POSIX_C_SOURCE 200809L
#include "support.h"

#include <lcm/eventlog.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fsa_candump.h"
#include "fsa_lcm_node.h"

static char build[512], repo[512], tmp[256];

static void path_of(char *out, size_t n, const char *base, const char *rel)
{
    snprintf(out, n, "%s/%s", base, rel);
}

static int run(const char *cmd)
{
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Lines of file f containing every one of the (NULL-ended) needles. */
static int count_lines_with(const char *f, const char *a, const char *b)
{
    char line[4096];
    int n = 0;
    FILE *fp = fopen(f, "r");
    if (fp == NULL) {
        return -1;
    }
    while (fgets(line, sizeof line, fp) != NULL) {
        n += strstr(line, a) != NULL && (b == NULL || strstr(line, b) != NULL);
    }
    fclose(fp);
    return n;
}

static void nap_ms(int ms)
{
    struct timespec ts;
    ts.tv_sec = ms / 1000;
    ts.tv_nsec = (long)(ms % 1000) * 1000000L;
    while (nanosleep(&ts, &ts) != 0) {
    }
}

static pid_t spawn(const char *cmd)
{
    pid_t p = fork();
    if (p == 0) {
        setpgid(0, 0);
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    return p;
}

static int setup(void **state)
{
    const char *b = getenv("FSA_BUILD"), *r = getenv("FSA_REPO");
    (void)state;
    snprintf(build, sizeof build, "%s", b ? b : "build/rel");
    snprintf(repo, sizeof repo, "%s", r ? r : ".");
    snprintf(tmp, sizeof tmp, "/tmp/fsa-interop-%d", (int)getpid());
    {
        char cmd[600];
        snprintf(cmd, sizeof cmd, "mkdir -p %s", tmp);
        return run(cmd) == 0 ? 0 : -1;
    }
}

static int teardown(void **state)
{
    char cmd[600];
    (void)state;
    snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
    (void)run(cmd);
    return 0;
}

/* fsa-replay of the bundled drive: its candump log and status CSV. */
static void replay_drive(const char *cfg, const char *csv, const char *dump, const char *err,
                         int want_rc)
{
    char cmd[4096], log[700];
    path_of(log, sizeof log, repo, "data/hill-crater/drive.lcmlog");
    snprintf(cmd, sizeof cmd, "%s/fsa-replay %s --config %s --status-csv %s --candump %s 2>%s", build,
             log, cfg, csv, dump, err);
    assert_int_equal(run(cmd), want_rc);
}

/* Events of an LCM log on a channel (LCM's own reader). */
static int count_events(const char *log, const char *channel)
{
    lcm_eventlog_t *l = lcm_eventlog_create(log, "r");
    lcm_eventlog_event_t *ev;
    int n = 0;
    assert_non_null(l);
    while ((ev = lcm_eventlog_read_next_event(l)) != NULL) {
        n += strcmp(ev->channel, channel) == 0;
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(l);
    return n;
}

/* Copy src to dst with line ln's byte-1 high nibble changed (0 <-> 1). */
static void corrupt_line(const char *src, const char *dst, int ln)
{
    char line[512];
    int n = 0;
    FILE *a = fopen(src, "r"), *b = fopen(dst, "w");
    assert_non_null(a);
    assert_non_null(b);
    while (fgets(line, sizeof line, a) != NULL) {
        char *h = strchr(line, '#');
        if (++n == ln && h != NULL) {
            h[3] = h[3] == '0' ? '1' : '0';
        }
        fputs(line, b);
    }
    fclose(a);
    fclose(b);
}

static void test_p01_checker_over_the_drive(void **state)
{
    char cfg[700], dump[400], bad[400], out[400], err[400], cmd[4096], want[128];
    int frames;
    (void)state;
    path_of(cfg, sizeof cfg, repo, "data/governor.ini");
    snprintf(dump, sizeof dump, "%s/frames.log", tmp);
    snprintf(out, sizeof out, "%s/p01.txt", tmp);
    snprintf(err, sizeof err, "%s/replay.err", tmp);
    replay_drive(cfg, "/dev/null", dump, err, 0);
    frames = count_lines_with(dump, " can0 3A0#", NULL);
    assert_true(frames > 1000);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s/tests/check_e2e_p01.py %s >%s", repo, dump, out);
    assert_int_equal(run(cmd), 0);
    snprintf(want, sizeof want, "p01: %d frames, 0 rejected", frames);
    assert_int_equal(count_lines_with(out, want, NULL), 1);
    print_message("%s (the independent AUTOSAR E2E P01 checker)\n", want);
    /* The checker can fail: one frame's byte 1 (reason nibble) altered. */
    snprintf(bad, sizeof bad, "%s/bad.log", tmp);
    corrupt_line(dump, bad, 100);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s/tests/check_e2e_p01.py %s >%s", repo, bad, out);
    assert_int_equal(run(cmd), 1);
    snprintf(want, sizeof want, "p01: %d frames, 1 rejected (crc 1,", frames);
    assert_int_equal(count_lines_with(out, want, "1 OKSOMELOST"), 1); /* the frame after it */
}

/* The names of the status's enumerated values, as governor_status_t.lcm
 * spells them (the test's own table, from the .lcm file). */
static const char *const reason_names[] = {
    "REASON_NONE", "REASON_DSM", "REASON_HORIZON", "REASON_PLAN_END", "REASON_UNKNOWN_TERRAIN",
    "REASON_STALE_TERRAIN", "REASON_EMPTY_FSA", "REASON_IMPASSABLE", "REASON_STALE_POSE",
    "REASON_INVALID_POSE", "REASON_POSE_SOLVE", "REASON_MODEL", "REASON_CAPACITY",
    "REASON_INTERNAL"};
static const char *const flag_names[] = {
    "FLAG_STOP", "FLAG_OVERSPEED", "FLAG_TRUNCATED", "FLAG_UNKNOWN_AHEAD", "FLAG_STALE_TERRAIN",
    "FLAG_EMPTY_AHEAD", "FLAG_STALE_POSE", "FLAG_PLAN", "FLAG_REDUCED", "FLAG_INEXACT"};
static const char *const plane_names[] = {"PLANE_NONE", "PLANE_PITCH", "PLANE_ROLL", "PLANE_YAW",
                                          "PLANE_EXACT3D"};
static const char *const rej_names[] = {
    "REJ_DECODE", "REJ_NONFINITE", "REJ_QUATERNION", "REJ_FUTURE", "REJ_TOO_OLD",
    "REJ_OUT_OF_ORDER", "REJ_JUMP", "REJ_SPEED", "REJ_TILE_SIZE", "REJ_RESOLUTION",
    "REJ_LATTICE", "REJ_PATH", "REJ_VARIANCE"};

/* One status as the Python and Java decoders print it; numbers compared
 * as doubles (each side prints round-trip digits its own way). */
typedef struct status_line {
    long long utime;
    double cap, lo, hi;
    char names[5][160]; /* reason plane model can flags */
    char rej[400];
} status_line;

static int parse_line(const char *s, status_line *l)
{
    return sscanf(s, "%lld %lf %lf %lf %159s %159s %159s %159s %159s rej:%399s", &l->utime, &l->cap,
                  &l->lo, &l->hi, l->names[0], l->names[1], l->names[2], l->names[3], l->names[4],
                  l->rej) == 10;
}

static void c_line(const fsa_lcm_governor_status_t *m, status_line *l)
{
    int k;
    size_t n = 0;
    memset(l, 0, sizeof *l);
    l->utime = (long long)m->utime;
    l->cap = m->cap;
    l->lo = m->sdd_min;
    l->hi = m->sdd_max;
    snprintf(l->names[0], 160, "%s", m->reason >= 0 && m->reason <= 11 ? reason_names[m->reason] : "?");
    snprintf(l->names[1], 160, "%s",
             m->binding_plane >= -1 && m->binding_plane <= 3 ? plane_names[m->binding_plane + 1] : "?");
    snprintf(l->names[2], 160, "%s", m->model == 0 ? "MODEL_QUASI3D" : m->model == 1 ? "MODEL_EXACT3D" : "?");
    snprintf(l->names[3], 160, "%s",
             m->can_state == 0 ? "CAN_NONE" : m->can_state == 1 ? "CAN_UP" : m->can_state == 2 ? "CAN_DOWN" : "?");
    for (k = 0; k < 10; ++k) {
        if (m->flags & (1 << k)) {
            n += (size_t)snprintf(l->names[4] + n, 160 - n, "%s%s", n ? "|" : "", flag_names[k]);
        }
    }
    if (n == 0) {
        snprintf(l->names[4], 160, "-");
    }
    n = 0;
    for (k = 0; k < 16; ++k) {
        if (m->rejected[k] != 0) {
            n += (size_t)snprintf(l->rej + n, sizeof l->rej - n, "%s%s=%d", n ? "," : "",
                                  k < 13 ? rej_names[k] : "?", m->rejected[k]);
        }
    }
    if (n == 0) {
        snprintf(l->rej, sizeof l->rej, "-");
    }
}

/* Compare a decoder's output file with the C decode of the same log. */
static int compare_decoder(const char *out, const char *log, const char *who)
{
    char line[2048];
    FILE *f = fopen(out, "r");
    lcm_eventlog_t *l = lcm_eventlog_create(log, "r");
    lcm_eventlog_event_t *ev;
    int n = 0;
    assert_non_null(f);
    assert_non_null(l);
    while ((ev = lcm_eventlog_read_next_event(l)) != NULL) {
        fsa_lcm_governor_status_t m;
        status_line c, o;
        if (strcmp(ev->channel, "FSA_STATUS") != 0) {
            lcm_eventlog_free_event(ev);
            continue;
        }
        assert_int_equal(fsa_lcm_governor_status_t_decode(ev->data, 0, (int)ev->datalen, &m),
                         (int)ev->datalen);
        lcm_eventlog_free_event(ev);
        c_line(&m, &c);
        assert_non_null(fgets(line, sizeof line, f));
        if (!parse_line(line, &o)) {
            print_error("%s: cannot parse '%s'\n", who, line);
            fail();
        }
        if (o.utime != c.utime || o.cap != c.cap || o.lo != c.lo || o.hi != c.hi ||
            strcmp(o.names[0], c.names[0]) || strcmp(o.names[1], c.names[1]) ||
            strcmp(o.names[2], c.names[2]) || strcmp(o.names[3], c.names[3]) ||
            strcmp(o.names[4], c.names[4]) || strcmp(o.rej, c.rej)) {
            print_error("%s differs from C at message %d: %s  C: %lld %.17g %.17g %.17g %s %s %s %s %s rej:%s\n",
                        who, n, line, c.utime, c.cap, c.lo, c.hi, c.names[0], c.names[1],
                        c.names[2], c.names[3], c.names[4], c.rej);
            fail();
        }
        if (n == 120) {
            print_message("%s decode, message %d: %s", who, n, line);
        }
        n++;
    }
    lcm_eventlog_destroy(l);
    assert_non_null(fgets(line, sizeof line, f)); /* the decoder's count line */
    assert_non_null(strstr(line, " messages, 0 failed"));
    assert_int_equal(atoi(strchr(line, ':') + 1), n);
    fclose(f);
    return n;
}

/* The live recipe of the README: lcm-logplayer plays the drive, the daemon
 * runs on its clock (--clock log), lcm-logger records the status. With
 * clock "wall" instead: the daemon's loud failure. */
static void live_run(const char *clock, const char *status_log, const char *err, int seconds)
{
    char cmd[4096], cfg[700], log[700], url[128];
    pid_t logger = -1, gov, player;
    int st;
    snprintf(url, sizeof url, "udpm://239.255.76.67:%d?ttl=0", 7700 + (int)(getpid() % 200));
    path_of(cfg, sizeof cfg, repo, "data/governor.ini");
    path_of(log, sizeof log, repo, "data/hill-crater/drive.lcmlog");
    if (status_log != NULL) {
        snprintf(cmd, sizeof cmd, "exec lcm-logger --lcm-url='%s' --channel=FSA_STATUS -f %s >/dev/null 2>&1",
                 url, status_log);
        logger = spawn(cmd);
    }
    snprintf(cmd, sizeof cmd, "exec %s/fsa-governor --config %s --lcm-url '%s' --clock %s --duration %d 2>%s",
             build, cfg, url, clock, seconds, err);
    gov = spawn(cmd);
    nap_ms(500);
    snprintf(cmd, sizeof cmd, "exec lcm-logplayer --lcm-url='%s' %s", url, log);
    player = spawn(cmd);
    assert_int_equal(waitpid(gov, &st, 0), gov);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    kill(player, SIGTERM);
    waitpid(player, NULL, 0);
    if (logger > 0) {
        nap_ms(200);
        kill(logger, SIGINT);
        waitpid(logger, NULL, 0);
    }
}

static void test_status_decoded_by_python_and_java(void **state)
{
    char slog[400], err[400], out[400], cmd[4096];
    int n_py, n_java;
    (void)state;
    snprintf(slog, sizeof slog, "%s/status.lcmlog", tmp);
    snprintf(err, sizeof err, "%s/gov.err", tmp);
    live_run("log", slog, err, 4);
    /* On its log clock the daemon accepts the stream: no warning. */
    assert_int_equal(count_lines_with(err, "every message rejected", NULL), 0);
    snprintf(out, sizeof out, "%s/py.txt", tmp);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s/tests/decode_status.py %s/lcmpy %s >%s", repo, build,
             slog, out);
    assert_int_equal(run(cmd), 0);
    n_py = compare_decoder(out, slog, "python (lcm-gen --python)");
    snprintf(out, sizeof out, "%s/java.txt", tmp);
    snprintf(cmd, sizeof cmd,
             "java -cp %s/fsa_lcm.jar:/usr/share/java/lcm.jar:%s/tests/java DecodeStatus %s >%s", build,
             build, slog, out);
    assert_int_equal(run(cmd), 0);
    n_java = compare_decoder(out, slog, "java (fsa_lcm.jar)");
    assert_int_equal(n_py, n_java);
    assert_true(n_py > 100); /* 50 Hz for about 3.5 s */
    /* the first tick has no pose yet; later ones drive with a cap */
    assert_int_equal(count_lines_with(out, "REASON_STALE_POSE PLANE_NONE MODEL_QUASI3D CAN_NONE FLAG_STOP|FLAG_STALE_POSE", NULL) >= 1, 1);
    print_message("python and java decoded %d status messages, equal to C's\n", n_py);
}

static void test_daemon_says_clock_mismatch(void **state)
{
    char err[400];
    int warnings;
    (void)state;
    snprintf(err, sizeof err, "%s/wall.err", tmp);
    live_run("wall", NULL, err, 3);
    warnings = count_lines_with(err, "every message rejected", NULL);
    /* at most once a second, and with the cure */
    assert_true(warnings >= 1 && warnings <= 3);
    assert_int_equal(count_lines_with(err, "every message rejected", "--clock log"), warnings);
    assert_true(count_lines_with(err, "pose: ", "too_old") >= 1);
}

static void test_replay_loud_failures(void **state)
{
    char cfg[700], bad_cfg[400], err[400], dump[400], cmd[4096], want[256], log[700], cut[400];
    (void)state;
    path_of(cfg, sizeof cfg, repo, "data/governor.ini");
    path_of(log, sizeof log, repo, "data/hill-crater/drive.lcmlog");
    snprintf(err, sizeof err, "%s/replay.err", tmp);
    snprintf(dump, sizeof dump, "%s/frames.log", tmp);
    /* the bundled drive: every pose and tile accepted, counted */
    replay_drive(cfg, "/dev/null", dump, err, 0);
    snprintf(want, sizeof want, "accepted poses=%d tiles=%d paths=0; rejected: none",
             count_events(log, "FSA_POSE"), count_events(log, "FSA_TILE"));
    assert_int_equal(count_lines_with(err, want, NULL), 1);
    /* a map whose cells are not the tiles': exit 3, the cause and the key */
    snprintf(bad_cfg, sizeof bad_cfg, "%s/bad.ini", tmp);
    snprintf(cmd, sizeof cmd, "sed 's/^cell_m *=.*/cell_m = 0.3/' %s > %s && grep -q '^cell_m = 0.3' %s",
             cfg, bad_cfg, bad_cfg);
    assert_int_equal(run(cmd), 0);
    replay_drive(bad_cfg, "/dev/null", dump, err, 3);
    assert_int_equal(count_lines_with(err, "every tile message rejected", "[map] cell_m"), 1);
    assert_int_equal(count_lines_with(err, "no tile accepted", NULL), 1);
    /* a log cut mid-event: replayed up to there, with a warning */
    snprintf(cut, sizeof cut, "%s/cut.lcmlog", tmp);
    snprintf(cmd, sizeof cmd, "head -c 300000 %s > %s", log, cut);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s/fsa-replay %s --config %s --status-csv /dev/null 2>%s", build, cut, cfg,
             err);
    assert_int_equal(run(cmd), 0);
    assert_int_equal(count_lines_with(err, "is truncated", NULL), 1);
    /* the whole log: no such warning */
    replay_drive(cfg, "/dev/null", dump, err, 0);
    assert_int_equal(count_lines_with(err, "truncated", NULL), 0);
}

/* Largest k with k / 1000.0 <= v (fsa/capframe.h: the cap rounds down). */
static long cap_raw(double v)
{
    long k = (long)floor(v * 1000.0);
    while (k > 0 && (double)k / 1000.0 > v) {
        --k;
    }
    while ((double)(k + 1) / 1000.0 <= v) {
        ++k;
    }
    return k > 65535 ? 65535 : k;
}

static void test_status_csv_exact(void **state)
{
    char cfg[700], csv[400], dump[400], err[400], line[4096];
    FILE *fc, *fd;
    int rows = 0, frames = 0, mism = 0;
    (void)state;
    path_of(cfg, sizeof cfg, repo, "data/governor.ini");
    snprintf(csv, sizeof csv, "%s/status.csv", tmp);
    snprintf(dump, sizeof dump, "%s/frames.log", tmp);
    snprintf(err, sizeof err, "%s/replay.err", tmp);
    replay_drive(cfg, csv, dump, err, 0);
    fc = fopen(csv, "r");
    fd = fopen(dump, "r");
    assert_non_null(fc);
    assert_non_null(fd);
    assert_non_null(fgets(line, sizeof line, fc));
    assert_string_equal(line, "t_us,cap,sdd_min,sdd_max,binding_s,binding_plane,reason,flags,n_points,"
                              "poses,tiles,paths,rejected,model,rej_decode,rej_nonfinite,"
                              "rej_quaternion,rej_future,rej_too_old,rej_out_of_order,rej_jump,"
                              "rej_speed,rej_tile_size,rej_resolution,rej_lattice,rej_path,rej_variance\n");
    while (fgets(line, sizeof line, fc) != NULL) {
        long long t;
        double cap;
        int flags, total, model, r[13], k, sum = 0;
        char *p = line;
        char dl[256];
        t = strtoll(p, &p, 10);
        cap = strtod(p + 1, &p);
        for (k = 0; k < 5; ++k) { /* sdd_min sdd_max binding_s binding_plane reason */
            (void)strtod(p + 1, &p);
        }
        flags = (int)strtol(p + 1, &p, 10);
        for (k = 0; k < 4; ++k) { /* n_points poses tiles paths */
            (void)strtol(p + 1, &p, 10);
        }
        total = (int)strtol(p + 1, &p, 10);
        model = (int)strtol(p + 1, &p, 10);
        for (k = 0; k < 13; ++k) {
            r[k] = (int)strtol(p + 1, &p, 10);
            sum += r[k];
        }
        assert_int_equal(*p, '\n');
        assert_int_equal(sum, total);
        assert_int_equal(model, 0); /* the bundled config: quasi3d */
        rows++;
        /* every tick of the bundled config sends a frame: the same order */
        if (fgets(dl, sizeof dl, fd) != NULL) {
            int64_t ft;
            char ifn[16];
            uint32_t id;
            uint8_t d[8];
            int dlc;
            long raw;
            assert_int_equal(fsa_candump_parse(dl, &ft, ifn, sizeof ifn, &id, d, &dlc), FSA_CANDUMP_FRAME);
            assert_true((long long)ft == t);
            raw = (long)d[2] | (long)d[3] << 8;
            mism += raw != ((flags & 1) ? 0 : cap_raw(cap));
            frames++;
        }
    }
    fclose(fc);
    fclose(fd);
    assert_true(rows > 1000);
    assert_int_equal(frames, rows);
    assert_int_equal(mism, 0);
    print_message("status CSV: %d rows; every frame's cap is the CSV cap rounded down to 1 mm/s\n", rows);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p01_checker_over_the_drive),
        cmocka_unit_test(test_status_decoded_by_python_and_java),
        cmocka_unit_test(test_daemon_says_clock_mismatch),
        cmocka_unit_test(test_replay_loud_failures),
        cmocka_unit_test(test_status_csv_exact),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
