/* The daemon over real LCM: UDP multicast on loopback (ttl=0, a private
 * port per test). A publisher feeds poses and tiles to a running
 * fsa-governor; the test reads its status messages. Also: every crafted bad
 * message is counted and the daemon keeps running with a safe cap; stale
 * poses cap the speed at 0 within one control period; replay is
 * deterministic, and the bundled log is what data/README.md's command
 * writes; a log drives the daemon through LCM's file:// provider
 * and through lcm-logplayer; stale terrain caps the speed at 0 within one
 * control period; a missing CAN interface is retried and reported in the
 * status while the loop runs on; a planned path that is not renewed is
 * dropped for the extrapolated arc once older than plan_max_age; an
 * extended [can] id reaches the frames; a daemon stopped for ten periods
 * skips whole periods only, and its frames stay at fsa-replay's times; on
 * --clock sim the messages' stamps are the only time: no tick before the
 * first message nor while they pause, and every tick a later stamp brings. */
#define _POSIX_C_SOURCE 200809L
#include "support.h"

#include <lcm/lcm.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fsa_candump.h"
#include "fsa_lcm_node.h"

#define PERIOD_US 20000
#define POSE_AGE_US 200000

static char build[512], cfg_path[1024], url[128];
static lcm_t *lcm;
static fsa_lcm_governor_status_t_subscription_t *status_sub;
static pid_t daemon_pid;
static char daemon_stderr[128]; /* if set, the daemon's stderr goes there */

/* Latest status and a log of (cap, pose_utime, utime). */
typedef struct seen {
    int n;
    int64_t prev_utime;      /* the tick before the last one */
    int64_t prev_pose_utime; /* the pose that tick used */
    fsa_lcm_governor_status_t last;
} seen;
static seen status_seen;

static int64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void nap_ms(int ms)
{
    struct timespec ts;
    ts.tv_sec = ms / 1000;
    ts.tv_nsec = (long)(ms % 1000) * 1000000L;
    while (nanosleep(&ts, &ts) != 0) {
    }
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, const fsa_lcm_governor_status_t *m, void *u)
{
    (void)rb;
    (void)ch;
    (void)u;
    status_seen.prev_utime = status_seen.last.utime;
    status_seen.prev_pose_utime = status_seen.last.pose_utime;
    status_seen.last = *m;
    status_seen.n++;
}

/* The test config: terrain_age_ms the terrain staleness limit, extra
 * appended (more sections, e.g. [can]). */
static void write_config_with(const char *path, int terrain_age_ms, const char *extra)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "[vehicle]\nmass = 300\nwheelbase = 1.6\ntrack = 1.2\ncg_behind_front = 0.8\n"
               "cg_height = 0.6\nixx = 50\niyy = 80\nizz = 90\nmu_x = 0.8\nmu_y = 0.7\nv_max = 10\n"
               "[map]\nnx = 256\nny = 256\ncell_m = 0.25\n[window]\nstep_m = 0.25\nhorizon_m = 20\n"
               "[limits]\npose_max_age_ms = 200\nterrain_max_age_ms = %d\n[control]\nrate_hz = 50\n%s",
            terrain_age_ms, extra);
    fclose(f);
}

static void write_config(const char *path)
{
    write_config_with(path, 5000, "");
}

/* Start fsa-governor on the test's private multicast port. */
static void start_daemon_args(const char *lcm_url, const char *clock, const char *candump)
{
    char exe[600];
    snprintf(exe, sizeof exe, "%s/fsa-governor", build);
    daemon_pid = fork();
    assert_true(daemon_pid >= 0);
    if (daemon_pid == 0) {
        if (daemon_stderr[0] != '\0' && freopen(daemon_stderr, "w", stderr) == NULL) {
            _exit(126);
        }
        if (candump != NULL) {
            execl(exe, exe, "--config", cfg_path, "--lcm-url", lcm_url, "--duration", "60",
                  "--clock", clock, "--candump", candump, (char *)NULL);
        } else {
            execl(exe, exe, "--config", cfg_path, "--lcm-url", lcm_url, "--duration", "60",
                  "--clock", clock, (char *)NULL);
        }
        _exit(127);
    }
}

static void start_daemon(const char *extra_url)
{
    start_daemon_args(extra_url ? extra_url : url, "wall", NULL);
}

/* Run a command line; its exit status. */
static int run_cmd(const char *cmd)
{
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The repository's bundled drive log and config. */
static void repo_file(char *out, size_t n, const char *rel)
{
    const char *repo = getenv("FSA_REPO"); /* set by scripts/run-tests.sh */
    snprintf(out, n, "%s/%s", repo ? repo : ".", rel);
}

static int stop_daemon(void)
{
    int st = 0;
    kill(daemon_pid, SIGTERM);
    waitpid(daemon_pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/* Handle LCM for ms milliseconds. */
static void pump(int ms)
{
    int64_t end = wall_us() + (int64_t)ms * 1000;
    while (wall_us() < end) {
        lcm_handle_timeout(lcm, 5);
    }
}

static void publish_pose(double x, int64_t t)
{
    fsa_lcm_pose_t p;
    memset(&p, 0, sizeof p);
    p.utime = t;
    p.position[0] = x;
    p.orientation[0] = 1.0;
    p.speed = 2.0;
    fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p);
}

static void publish_flat_terrain(int64_t t)
{
    fsa_lcm_heightmap_tile_t m;
    int i, j, k;
    for (j = -3; j < 3; ++j) {
        for (i = -3; i < 3; ++i) {
            memset(&m, 0, sizeof m);
            m.utime = t;
            m.resolution = 0.25;
            m.origin[0] = i * 8.0;
            m.origin[1] = j * 8.0;
            m.nx = m.ny = 32;
            for (k = 0; k < 1024; ++k) {
                m.heights[k] = 0.0f;
            }
            fsa_lcm_heightmap_tile_t_publish(lcm, "FSA_TILE", &m);
            pump(2);
        }
    }
}

static int setup(void **state)
{
    static int port_index;
    const char *b = getenv("FSA_BUILD");
    (void)state;
    snprintf(build, sizeof build, "%s", b ? b : "build/rel");
    snprintf(cfg_path, sizeof cfg_path, "/tmp/fsa-test-governor-%d.ini", (int)getpid());
    write_config(cfg_path);
    /* A private port per test: pid and test index. */
    snprintf(url, sizeof url, "udpm://239.255.76.67:%d?ttl=0", 20000 + (int)(getpid() % 20000) + 7 * port_index++);
    lcm = lcm_create(url);
    assert_non_null(lcm);
    memset(&status_seen, 0, sizeof status_seen);
    daemon_stderr[0] = '\0';
    status_sub = fsa_lcm_governor_status_t_subscribe(lcm, "FSA_STATUS", on_status, NULL);
    return 0;
}

static int teardown(void **state)
{
    char tmp[300];
    (void)state;
    fsa_lcm_governor_status_t_unsubscribe(lcm, status_sub);
    lcm_destroy(lcm);
    snprintf(tmp, sizeof tmp, "/tmp/fsa-test-governor-%d.ini", (int)getpid());
    unlink(tmp);
    return 0;
}

/* The stamp of the last pose the test published (us). */
static int64_t last_published_pose;

/* Drive 1 s along x at 2 m/s with fresh poses: the daemon answers with a
 * positive cap; then the rules and staleness. */
static void drive(double *x, int ms)
{
    int k;
    for (k = 0; k < ms / 20; ++k) {
        last_published_pose = wall_us();
        publish_pose(*x, last_published_pose);
        *x += 0.04;
        pump(20);
    }
}

static void test_live_cap_and_stale(void **state)
{
    double x = 0.0;
    int64_t last_pose, t_zero = 0, t_prev = 0, used_pose = 0, prev_pose = 0;
    int ticks_before;
    (void)state;
    start_daemon(NULL);
    pump(300);
    assert_true(status_seen.n > 0); /* it ticks before any input ... */
    assert_true(status_seen.last.cap == 0.0); /* ... with cap 0: no pose yet */
    publish_pose(0.0, wall_us());
    publish_flat_terrain(wall_us());
    drive(&x, 1000);
    /* Flat, known for ~20 m ahead of x: cap = v_max or the stopping distance. */
    assert_true(status_seen.last.cap > 5.0);
    assert_true(status_seen.last.accepted[0] > 30);
    assert_true(status_seen.last.accepted[1] == 36);
    assert_int_equal(status_seen.last.can_state, 0); /* no [can] interface: no port */
    /* Stop the pose stream: the first control tick after the pose goes
     * stale caps the speed at 0 (within one control period), and every
     * later tick keeps it there. Ages are taken against the pose each
     * status says it used: the last pose published may still be in flight
     * when a status goes out (a loaded sanitizer build lags by a tick). */
    last_pose = last_published_pose;
    ticks_before = status_seen.n;
    while (wall_us() - last_pose < POSE_AGE_US + 500000) {
        int n_before = status_seen.n;
        lcm_handle_timeout(lcm, 5);
        if (status_seen.n == n_before) {
            continue;
        }
        assert_true(status_seen.last.pose_utime <= last_pose);
        if (status_seen.last.utime - status_seen.last.pose_utime > POSE_AGE_US) {
            assert_true(status_seen.last.cap == 0.0); /* never vouches for a stale pose */
        }
        if (status_seen.last.cap == 0.0 && t_zero == 0) {
            t_zero = status_seen.last.utime;
            t_prev = status_seen.prev_utime;
            used_pose = status_seen.last.pose_utime;
            prev_pose = status_seen.prev_pose_utime;
            assert_true(status_seen.last.flags & FSA_GOV_F_STALE_POSE);
            assert_int_equal(status_seen.last.reason, FSA_REASON_STALE_POSE);
        }
    }
    assert_true(status_seen.n > ticks_before);
    assert_true(t_zero != 0);
    print_message("pose stale after %.1f ms; cap 0 from the tick at %.1f ms, the tick before at %.1f ms "
                  "(period %d ms)\n", POSE_AGE_US / 1000.0, (t_zero - used_pose) / 1000.0,
                  (t_prev - prev_pose) / 1000.0, PERIOD_US / 1000);
    assert_true(t_zero - used_pose > POSE_AGE_US);
    /* The tick before still had a fresh pose: the stop came at the first
     * tick after the limit. (Under a loaded sanitizer build a tick may run
     * late, which stretches that period; the loop never bursts.) */
    assert_true(t_prev - prev_pose <= POSE_AGE_US);
    assert_int_equal(stop_daemon(), 0); /* clean shutdown on SIGTERM */
}

/* Every validation rule hit by a crafted message: counted, rejected, the
 * daemon keeps running and the cap stays what the good stream gives. */
static void test_bad_messages_counted(void **state)
{
    double x = 0.0, good_cap;
    fsa_lcm_pose_t p;
    fsa_lcm_heightmap_tile_t m;
    int r, k;
    static const unsigned char junk[40] = {1, 2, 3};
    (void)state;
    start_daemon(NULL);
    pump(200);
    publish_pose(0.0, wall_us());
    publish_flat_terrain(wall_us());
    drive(&x, 600);
    good_cap = status_seen.last.cap;
    assert_true(good_cap > 5.0);
    for (r = 0; r < FSA_REJ_COUNT; ++r) {
        int before = status_seen.last.rejected[r];
        memset(&p, 0, sizeof p);
        p.utime = wall_us();
        p.position[0] = x;
        p.orientation[0] = 1.0;
        p.speed = 2.0;
        memset(&m, 0, sizeof m);
        m.utime = wall_us();
        m.resolution = 0.25;
        m.nx = m.ny = 32;
        switch (r) {
        case FSA_REJ_DECODE: lcm_publish(lcm, "FSA_POSE", junk, sizeof junk); break;
        case FSA_REJ_NONFINITE: p.position[1] = NAN; fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p); break;
        case FSA_REJ_QUATERNION: p.orientation[0] = 0.5; fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p); break;
        case FSA_REJ_FUTURE: p.utime += 10000000; fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p); break;
        case FSA_REJ_TOO_OLD: p.utime -= 10000000; fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p); break;
        case FSA_REJ_OUT_OF_ORDER: p.utime = status_seen.last.pose_utime - 1000; fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p); break;
        case FSA_REJ_JUMP: p.position[0] += 100.0; fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p); break;
        case FSA_REJ_SPEED: p.speed = -3.0; fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p); break;
        case FSA_REJ_TILE_SIZE: m.nx = 40; fsa_lcm_heightmap_tile_t_publish(lcm, "FSA_TILE", &m); break;
        case FSA_REJ_RESOLUTION: m.resolution = 0.3; fsa_lcm_heightmap_tile_t_publish(lcm, "FSA_TILE", &m); break;
        case FSA_REJ_LATTICE: m.origin[0] = 0.1; fsa_lcm_heightmap_tile_t_publish(lcm, "FSA_TILE", &m); break;
        case FSA_REJ_VARIANCE: m.variance[33] = -1e-4f; fsa_lcm_heightmap_tile_t_publish(lcm, "FSA_TILE", &m); break;
        default: {
            fsa_lcm_planned_path_t pp;
            memset(&pp, 0, sizeof pp);
            pp.utime = wall_us();
            pp.n = 1;
            fsa_lcm_planned_path_t_publish(lcm, "FSA_PATH", &pp);
        }
        }
        drive(&x, 100); /* good poses continue */
        assert_int_equal(status_seen.last.rejected[r], before + 1);
        print_message("rule %-12s rejected %d, cap %.3f\n", fsa_lcm_reject_name(r),
                      status_seen.last.rejected[r], status_seen.last.cap);
        assert_true(isfinite(status_seen.last.cap));
        assert_true(fabs(status_seen.last.cap - good_cap) < 1e-3 + 0.5); /* still driving */
    }
    for (k = 0; k < FSA_REJ_COUNT; ++k) {
        assert_int_equal(status_seen.last.rejected[k], 1);
    }
    assert_int_equal(stop_daemon(), 0);
}

/* The same log replays to byte-identical outputs; the cap is finite and
 * in [0, v_max] on every tick, and some ticks drive. */
static void test_replay_deterministic(void **state)
{
    char log[700], cfg[700], cmd[8192];
    FILE *f;
    char line[512];
    int rows = 0, driving = 0;
    (void)state;
    repo_file(log, sizeof log, "data/hill-crater/drive.lcmlog");
    repo_file(cfg, sizeof cfg, "data/governor.ini");
    snprintf(cmd, sizeof cmd,
             "%s/fsa-replay %s --config %s --status-csv /tmp/fsa-r1-%d.csv --candump /tmp/fsa-r1-%d.log 2>/dev/null && "
             "%s/fsa-replay %s --config %s --status-csv /tmp/fsa-r2-%d.csv --candump /tmp/fsa-r2-%d.log 2>/dev/null && "
             "cmp -s /tmp/fsa-r1-%d.csv /tmp/fsa-r2-%d.csv && cmp -s /tmp/fsa-r1-%d.log /tmp/fsa-r2-%d.log",
             build, log, cfg, (int)getpid(), (int)getpid(), build, log, cfg, (int)getpid(),
             (int)getpid(), (int)getpid(), (int)getpid(), (int)getpid(), (int)getpid());
    assert_int_equal(run_cmd(cmd), 0);
    snprintf(line, sizeof line, "/tmp/fsa-r1-%d.csv", (int)getpid());
    f = fopen(line, "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        double t, cap;
        if (sscanf(line, "%lf,%lf", &t, &cap) == 2) {
            assert_true(isfinite(cap) && cap >= 0.0 && cap <= 10.0);
            driving += cap > 1.0;
            rows++;
        }
    }
    fclose(f);
    print_message("replay: %d ticks, %d with cap > 1 m/s, outputs byte-identical\n", rows, driving);
    assert_true(rows > 1000 && driving > rows / 2);
    snprintf(cmd, sizeof cmd, "rm -f /tmp/fsa-r[12]-%d.*", (int)getpid());
    (void)run_cmd(cmd);
}

/* data/README.md's regenerate command rewrites the bundled log byte for
 * byte. The log carries the core's pose solve and terrain interpolation
 * to the last bit, so a core change that moves those bits must come with
 * the regenerated log (it drifted twice unnoticed: 9e4fa14, 0ce9db6). */
static void test_bundled_log_regenerates(void **state)
{
    char log[700], terrain[700], path[700], vehicle[700], out[128], cmd[4096];
    (void)state;
    repo_file(log, sizeof log, "data/hill-crater/drive.lcmlog");
    repo_file(terrain, sizeof terrain, "data/hill-crater/terrain.asc");
    repo_file(path, sizeof path, "data/hill-crater/path.csv");
    repo_file(vehicle, sizeof vehicle, "data/vehicle.ini");
    snprintf(out, sizeof out, "/tmp/fsa-drive-%d.lcmlog", (int)getpid());
    snprintf(cmd, sizeof cmd, "%s/fsa-scene-log --terrain %s --path %s --vehicle %s --out %s >/dev/null",
             build, terrain, path, vehicle, out);
    assert_int_equal(run_cmd(cmd), 0);
    snprintf(cmd, sizeof cmd, "cmp %s %s", log, out);
    if (run_cmd(cmd) != 0) {
        print_error("data/hill-crater/drive.lcmlog is not what fsa-scene-log writes now: regenerate "
                    "it with data/README.md's command\n");
        unlink(out);
        fail();
    }
    print_message("fsa-scene-log with data/README.md's command = data/hill-crater/drive.lcmlog, "
                  "byte for byte\n");
    unlink(out);
}

/* [can] id above 0x7FF: a 29-bit extended ID through to the frames. The
 * replay of the bundled drive with id = 0x18FEF1A0 writes every frame with
 * that ID in candump's extended form (8 hex digits), and the payloads are
 * those of the same replay with the standard 0x3A0, frame for frame. (On
 * the bus, CAN_EFF_FLAG and the receive filter: HIL daemon_ext_id.) */
static void test_extended_can_id(void **state)
{
    char log[700], a[128], b[128], cmd[4096], line[256];
    static const char *const ids[2] = {"0x18FEF1A0", "0x3A0"};
    const char *out[2];
    FILE *f[2];
    int k, frames = 0;
    (void)state;
    repo_file(log, sizeof log, "data/hill-crater/drive.lcmlog");
    snprintf(a, sizeof a, "/tmp/fsa-ext-%d.log", (int)getpid());
    snprintf(b, sizeof b, "/tmp/fsa-std-%d.log", (int)getpid());
    out[0] = a;
    out[1] = b;
    for (k = 0; k < 2; ++k) {
        char extra[64];
        snprintf(extra, sizeof extra, "[can]\nid = %s\n", ids[k]);
        write_config_with(cfg_path, 5000, extra);
        snprintf(cmd, sizeof cmd, "%s/fsa-replay %s --config %s --status-csv /dev/null --candump %s 2>/dev/null",
                 build, log, cfg_path, out[k]);
        assert_int_equal(run_cmd(cmd), 0);
        f[k] = fopen(out[k], "r");
        assert_non_null(f[k]);
    }
    while (fgets(line, sizeof line, f[0]) != NULL) {
        char other[256];
        const char *p = strchr(line, '#'), *q;
        assert_non_null(fgets(other, sizeof other, f[1]));
        q = strchr(other, '#');
        assert_non_null(p);
        assert_non_null(q);
        assert_true(p - line >= 9 && strncmp(p - 9, " 18FEF1A0#", 10) == 0);
        assert_true(q - other >= 4 && strncmp(q - 4, " 3A0#", 5) == 0);
        assert_string_equal(p, q); /* the same payload */
        frames++;
    }
    assert_null(fgets(line, sizeof line, f[1]));
    fclose(f[0]);
    fclose(f[1]);
    unlink(a);
    unlink(b);
    print_message("[can] id = 0x18FEF1A0: %d frames written as 18FEF1A0#..., payloads = those with "
                  "id = 0x3A0\n", frames);
    assert_true(frames > 1000);
}

/* Count status messages with a cap above 1 m/s for ms milliseconds. */
static int count_driving(int ms, int *total)
{
    int64_t end = wall_us() + (int64_t)ms * 1000;
    int last = status_seen.n, driving = 0;
    while (wall_us() < end) {
        lcm_handle_timeout(lcm, 5);
        if (status_seen.n != last) {
            last = status_seen.n;
            driving += status_seen.last.cap > 1.0;
            assert_true(isfinite(status_seen.last.cap));
        }
    }
    *total = last;
    return driving;
}

/* Start lcm-logplayer at speed (a factor, as text) on the test's URL,
 * stdout and stderr to /dev/null; its pid (the test stops it by it). */
static pid_t start_logplayer(const char *log, const char *speed)
{
    pid_t p = fork();
    assert_true(p >= 0);
    if (p == 0) {
        if (freopen("/dev/null", "w", stdout) == NULL || freopen("/dev/null", "w", stderr) == NULL) {
            _exit(126);
        }
        execlp("lcm-logplayer", "lcm-logplayer", "-s", speed, "-l", url, log, (char *)NULL);
        _exit(127);
    }
    return p;
}

/* lcm-logplayer into a running daemon (log clock): it drives. */
static void test_logplayer_into_daemon(void **state)
{
    char log[700];
    int total, driving;
    pid_t player;
    (void)state;
    repo_file(log, sizeof log, "data/hill-crater/drive.lcmlog");
    start_daemon_args(url, "log", NULL);
    pump(300);
    player = start_logplayer(log, "4");
    driving = count_driving(6000, &total);
    print_message("lcm-logplayer: %d status messages, %d with cap > 1 m/s\n", total, driving);
    kill(player, SIGTERM);
    waitpid(player, NULL, 0);
    assert_true(driving > 50);
    assert_int_equal(stop_daemon(), 0);
}

/* A pose at stamp t on --clock sim (the stamps are the simulator's, here
 * far in the past: never too old on this clock). */
static void publish_sim_pose(int64_t t)
{
    fsa_lcm_pose_t p;
    memset(&p, 0, sizeof p);
    p.utime = t;
    p.orientation[0] = 1.0;
    fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &p);
}

/* --clock sim (fsa-drive --daemon's lock-step): the daemon ticks only when
 * a message brings a later stamp, each tick before that message is
 * handled, and never on its timer however long the stream pauses. */
static void test_sim_clock_lock_step(void **state)
{
    const int64_t t0 = 1000000000000LL; /* 1970 + 11.6 days: a simulation's epoch */
    (void)state;
    start_daemon_args(url, "sim", NULL);
    pump(500);
    assert_int_equal(status_seen.n, 0); /* no message: no time, no tick */
    publish_sim_pose(t0);
    pump(500); /* 25 periods of wall time */
    assert_int_equal(status_seen.n, 1); /* the tick at t0 only */
    assert_true(status_seen.last.utime == t0);
    assert_true(status_seen.last.pose_utime == 0); /* it ran before the pose was handled */
    publish_sim_pose(t0 + 5 * PERIOD_US);
    pump(500);
    /* The ticks at t0 + 1..5 periods, all with the pose of t0 (that of
     * t0 + 5 periods is handled after its tick), none skipped. */
    assert_int_equal(status_seen.n, 6);
    assert_true(status_seen.last.utime == t0 + 5 * PERIOD_US);
    assert_true(status_seen.last.pose_utime == t0);
    assert_true(status_seen.last.ticks_skipped == 0);
    assert_true(status_seen.last.accepted[FSA_ACC_POSES] == 1);
    assert_int_equal(stop_daemon(), 0);
}

/* LCM's file:// provider drives the daemon directly from the log; on the
 * log clock its frames are byte-identical to fsa-replay's. */
static void test_file_provider(void **state)
{
    char log[700], cfg[700], file_url[800], dump[128], rdump[128], cmd[4096];
    int st;
    (void)state;
    repo_file(log, sizeof log, "data/hill-crater/drive.lcmlog");
    repo_file(cfg, sizeof cfg, "data/governor.ini");
    snprintf(file_url, sizeof file_url, "file://%s?speed=8", log);
    snprintf(dump, sizeof dump, "/tmp/fsa-file-%d.log", (int)getpid());
    snprintf(rdump, sizeof rdump, "/tmp/fsa-file-replay-%d.log", (int)getpid());
    snprintf(cfg_path, sizeof cfg_path, "%s", cfg); /* the bundled config */
    start_daemon_args(file_url, "log", dump);
    waitpid(daemon_pid, &st, 0); /* ends by itself at the end of the log */
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    snprintf(cmd, sizeof cmd, "%s/fsa-replay %s --config %s --status-csv /dev/null --candump %s 2>/dev/null",
             build, log, cfg, rdump);
    assert_int_equal(run_cmd(cmd), 0);
    snprintf(cmd, sizeof cmd, "cmp -s %s %s", dump, rdump);
    assert_int_equal(run_cmd(cmd), 0);
    print_message("file:// provider: the daemon's frames are byte-identical to fsa-replay's\n");
    snprintf(cmd, sizeof cmd, "rm -f %s %s", dump, rdump);
    (void)run_cmd(cmd);
}

static long stop_line_skipped(const char *err_path);

/* The same with the daemon stopped (SIGSTOP) for 100 ms every 250 ms of
 * the drive, as a loaded machine or a VM's stalled vCPU does: LCM's file://
 * provider is a thread of the daemon, stalled with it, and its stalls are
 * not the stream's silence (fsa-governor.c wait_input). The frames are
 * still fsa-replay's, byte for byte, and no tick is skipped. (The HIL
 * daemon_replay failed this way: after a stall a tick ran on the timer
 * before the messages due before it, on other inputs, and skipped ticks;
 * a message handled after a stall was aged by it and rejected too_old.) */
static void test_file_provider_stalled(void **state)
{
    char log[700], cfg[700], file_url[800], dump[128], rdump[128], cmd[4096];
    int st = 0, stalls = 0;
    long skipped;
    (void)state;
    repo_file(log, sizeof log, "data/hill-crater/drive.lcmlog");
    repo_file(cfg, sizeof cfg, "data/governor.ini");
    snprintf(file_url, sizeof file_url, "file://%s?speed=4", log);
    snprintf(dump, sizeof dump, "/tmp/fsa-stall-%d.log", (int)getpid());
    snprintf(rdump, sizeof rdump, "/tmp/fsa-stall-replay-%d.log", (int)getpid());
    snprintf(daemon_stderr, sizeof daemon_stderr, "/tmp/fsa-stall-%d.err", (int)getpid());
    snprintf(cfg_path, sizeof cfg_path, "%s", cfg); /* the bundled config */
    start_daemon_args(file_url, "log", dump);
    for (;;) {
        nap_ms(150);
        if (waitpid(daemon_pid, &st, WNOHANG) == daemon_pid || kill(daemon_pid, SIGSTOP) != 0) {
            break;
        }
        nap_ms(100);
        assert_int_equal(kill(daemon_pid, SIGCONT), 0);
        stalls++;
    }
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    skipped = stop_line_skipped(daemon_stderr);
    snprintf(cmd, sizeof cmd, "%s/fsa-replay %s --config %s --status-csv /dev/null --candump %s 2>/dev/null",
             build, log, cfg, rdump);
    assert_int_equal(run_cmd(cmd), 0);
    snprintf(cmd, sizeof cmd, "cmp -s %s %s", dump, rdump);
    st = run_cmd(cmd);
    print_message("file:// provider, daemon stopped %d times for 100 ms: %ld ticks skipped, frames %s fsa-replay's\n",
                  stalls, skipped, st == 0 ? "byte-identical to" : "DIFFERENT from");
    assert_true(stalls >= 10);
    assert_int_equal(skipped, 0);
    assert_int_equal(st, 0);
    snprintf(cmd, sizeof cmd, "rm -f %s %s %s", dump, rdump, daemon_stderr);
    (void)run_cmd(cmd);
}

/* A candump log of cap frames (fsa_candump_parse): times (us), payloads. */
#define MAX_FRAMES 4096
typedef struct frames {
    int n;
    int64_t t[MAX_FRAMES];
    uint8_t data[MAX_FRAMES][8];
} frames;

static void read_frames(const char *path, frames *f)
{
    FILE *in = fopen(path, "r");
    char line[256], ifname[16];
    uint32_t id;
    int dlc;
    assert_non_null(in);
    f->n = 0;
    while (fgets(line, sizeof line, in) != NULL && f->n < MAX_FRAMES) {
        int r = fsa_candump_parse(line, &f->t[f->n], ifname, sizeof ifname, &id, f->data[f->n], &dlc);
        assert_int_equal(r, FSA_CANDUMP_FRAME);
        assert_int_equal(dlc, 8);
        f->n++;
    }
    fclose(in);
}

/* The index of the frame of ref at time t_us (binary search), or -1. */
static int frame_at(const frames *ref, int64_t t_us)
{
    int lo = 0, hi = ref->n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (ref->t[mid] == t_us) {
            return mid;
        }
        if (ref->t[mid] < t_us) {
            lo = mid + 1;
        } else {
            hi = mid - 1;
        }
    }
    return -1;
}

/* "... N ticks skipped (late)" of the daemon's last stderr line, or -1. */
static long stop_line_skipped(const char *err_path)
{
    FILE *f = fopen(err_path, "r");
    char line[512];
    unsigned long long ticks, frames_sent, skipped;
    long n = -1;
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        if (sscanf(line, "fsa-governor: stopped after %llu ticks, %llu frames, %llu ticks skipped", &ticks,
                   &frames_sent, &skipped) == 3) {
            n = (long)skipped;
        }
    }
    fclose(f);
    return n;
}

/* The daemon stalls: lcm-logplayer plays the drive into it (log clock)
 * and is stopped for 0.6 s 1.5 s in; while the stream is paused the daemon
 * itself is stopped for 200 ms (SIGSTOP). On the log clock a stall seen
 * in a wait is taken out of the stream's silence (fsa-governor.c
 * wait_input): its own stall is not silence, so it skips no tick; every
 * frame it sends is at the time of one of fsa-replay's frames, and once
 * the stream is back its frames are fsa-replay's again, value for value
 * (bytes 2-7; the alive counter runs on from the frames sent). (The HIL
 * daemon_replay failed on this twice: a late tick rescheduled the loop a
 * period after the late call, off the grid; and a whole-VM stall, which
 * stalled LCM's file:// provider thread with the daemon, was taken for
 * the stream's silence, so a tick ran on the timer before the messages
 * due before it, skipping ticks.) The late loop's skipping of whole
 * periods (the wall clock) is test_lcm_loop's. */
static void test_late_daemon_stays_on_grid(void **state)
{
    static frames own, ref;
    char log[700], cfg[700], dump[128], rdump[128], cmd[4096];
    int k, off_grid = 0, differ = 0, after = 0, after_differ = 0, runs = 0;
    long missing = 0;
    long skipped;
    pid_t player;
    (void)state;
    repo_file(log, sizeof log, "data/hill-crater/drive.lcmlog");
    repo_file(cfg, sizeof cfg, "data/governor.ini");
    snprintf(dump, sizeof dump, "/tmp/fsa-late-%d.log", (int)getpid());
    snprintf(rdump, sizeof rdump, "/tmp/fsa-late-replay-%d.log", (int)getpid());
    snprintf(daemon_stderr, sizeof daemon_stderr, "/tmp/fsa-late-%d.err", (int)getpid());
    snprintf(cfg_path, sizeof cfg_path, "%s", cfg); /* the bundled config */
    start_daemon_args(url, "log", dump);
    nap_ms(300); /* subscribed */
    player = start_logplayer(log, "1");
    nap_ms(1500);
    assert_int_equal(kill(player, SIGSTOP), 0);
    nap_ms(300); /* the stream paused: the daemon ticks on its timer */
    assert_int_equal(kill(daemon_pid, SIGSTOP), 0);
    nap_ms(200);
    assert_int_equal(kill(daemon_pid, SIGCONT), 0);
    nap_ms(100);
    assert_int_equal(kill(player, SIGCONT), 0); /* the stream resumes ~2.1 s in */
    pump(3000);
    assert_int_equal(stop_daemon(), 0); /* on a live stream, then the player */
    kill(player, SIGTERM);
    waitpid(player, NULL, 0);
    snprintf(cmd, sizeof cmd, "%s/fsa-replay %s --config %s --status-csv /dev/null --candump %s 2>/dev/null",
             build, log, cfg, rdump);
    assert_int_equal(run_cmd(cmd), 0);
    read_frames(dump, &own);
    read_frames(rdump, &ref);
    skipped = stop_line_skipped(daemon_stderr);
    assert_true(own.n > 150);
    for (k = 0; k < own.n; ++k) {
        int j = frame_at(&ref, own.t[k]), same;
        if (j < 0 || (k > 0 && own.t[k] <= own.t[k - 1])) {
            off_grid++;
            continue;
        }
        if (k > 0 && own.t[k] - own.t[k - 1] > PERIOD_US) { /* ticks missing before this one */
            runs++;
            missing += (long)((own.t[k] - own.t[k - 1]) / PERIOD_US - 1);
        }
        same = memcmp(own.data[k] + 2, ref.data[j] + 2, 6) == 0; /* bytes 2-7 */
        differ += !same;
        if (own.t[k] >= own.t[0] + 3000000) { /* 0.9 s after the stream resumed */
            after++;
            after_differ += !same;
        }
    }
    print_message("late daemon: %d frames, %ld ticks skipped (%ld missing from its log, in %d run(s)), "
                  "%d off fsa-replay's times, %d differing in value; of the %d frames from 3 s on, %d differ\n",
                  own.n, skipped, missing, runs, off_grid, differ, after, after_differ);
    assert_int_equal(off_grid, 0); /* every frame on the grid */
    assert_int_equal(skipped, 0); /* its own 200 ms stop was not the stream's silence */
    assert_true(missing == skipped);
    assert_true(status_seen.n > 100 && status_seen.last.ticks_skipped == skipped); /* and in the status */
    assert_int_equal(runs, 0);
    /* Stale verdicts while the stream paused (0.6 s: 30 ticks) and around
     * the stop; once it is back, fsa-replay's frames (a loaded test machine
     * that delays lcm-logplayer, a process apart, past the daemon's grace
     * gives a timer tick on stale inputs: 10 %). */
    assert_true(differ <= 60);
    assert_true(after >= 50);
    assert_true(after_differ * 10 <= after);
    snprintf(cmd, sizeof cmd, "rm -f %s %s %s", dump, rdump, daemon_stderr);
    (void)run_cmd(cmd);
}

/* Terrain goes stale while fresh poses keep coming: the first control tick
 * after terrain_max_age caps the speed at 0 with STALE_TERRAIN (within one
 * control period), and every later tick keeps it there. */
static void test_stale_terrain_stops(void **state)
{
    double x = 0.0;
    int64_t t_terrain, t_zero = 0, t_prev = 0, end;
    const int64_t age_us = 1000000;
    (void)state;
    write_config_with(cfg_path, (int)(age_us / 1000), "");
    start_daemon(NULL);
    pump(200);
    publish_pose(0.0, wall_us());
    t_terrain = wall_us();
    publish_flat_terrain(t_terrain); /* once: it ages from here */
    drive(&x, 400);
    assert_true(status_seen.last.cap > 5.0);
    assert_true(status_seen.last.terrain_utime == t_terrain);
    end = t_terrain + age_us + 500000;
    while (wall_us() < end) {
        last_published_pose = wall_us();
        publish_pose(x, last_published_pose); /* poses stay fresh */
        x += 0.04;
        while (wall_us() - last_published_pose < 20000) {
            int n_before = status_seen.n;
            lcm_handle_timeout(lcm, 5); /* one message per call: every status is seen */
            if (status_seen.n == n_before) {
                continue;
            }
            if (status_seen.last.utime - status_seen.last.terrain_utime > age_us) {
                assert_true(status_seen.last.cap == 0.0); /* never vouches for stale terrain */
                if (t_zero == 0) {
                    t_zero = status_seen.last.utime;
                    t_prev = status_seen.prev_utime;
                    assert_true(status_seen.last.flags & FSA_GOV_F_STOP);
                    assert_true(status_seen.last.flags & FSA_GOV_F_STALE_TERRAIN);
                    assert_int_equal(status_seen.last.reason, FSA_REASON_STALE_TERRAIN);
                }
            } else {
                assert_true(status_seen.last.cap > 1.0); /* fresh terrain and pose: it drives */
            }
        }
    }
    assert_true(t_zero != 0);
    print_message("terrain stale after %.1f ms; cap 0 from the tick at %.1f ms, the tick before at %.1f ms "
                  "(period %d ms)\n", age_us / 1000.0, (t_zero - t_terrain) / 1000.0,
                  (t_prev - t_terrain) / 1000.0, PERIOD_US / 1000);
    /* The tick before still had fresh terrain: the stop came at the first
     * tick after the limit. (A late tick stretches that period; the loop
     * never bursts.) */
    assert_true(t_prev - t_terrain <= age_us);
    assert_int_equal(stop_daemon(), 0);
}

/* A planned path that is not renewed: the running daemon follows it (flag
 * PLAN, plan_utime its stamp) while it is at most plan_max_age old, and from
 * the first tick after that it drops it and drives on the extrapolated arc
 * (flag PLAN off, plan_utime 0, plans_expired 1); poses and terrain stay
 * fresh, so it never stops. */
static void test_stale_plan_dropped(void **state)
{
    double x = 0.0;
    fsa_lcm_planned_path_t pp;
    int64_t t_plan, t_first = 0, t_arc = 0, t_prev = 0, end;
    const int64_t age_us = 500000;
    int k, with_plan = 0, on_arc = 0;
    (void)state;
    write_config_with(cfg_path, 5000, "[limits]\nplan_max_age_ms = 500\n");
    start_daemon(NULL);
    pump(200);
    publish_pose(0.0, wall_us());
    publish_flat_terrain(wall_us());
    drive(&x, 400);
    assert_true(status_seen.last.cap > 5.0);
    assert_false(status_seen.last.flags & FSA_GOV_F_PLAN);
    memset(&pp, 0, sizeof pp);
    pp.n = 4;
    for (k = 0; k < 4; ++k) {
        pp.x[k] = x + 2.0 * k; /* 6 m straight ahead */
    }
    t_plan = pp.utime = wall_us();
    fsa_lcm_planned_path_t_publish(lcm, "FSA_PATH", &pp); /* once: it ages from here */
    end = t_plan + age_us + 500000;
    while (wall_us() < end) {
        last_published_pose = wall_us();
        publish_pose(x, last_published_pose);
        x += 0.04;
        while (wall_us() - last_published_pose < 20000) {
            const fsa_lcm_governor_status_t *st = &status_seen.last;
            int n_before = status_seen.n;
            lcm_handle_timeout(lcm, 5);
            if (status_seen.n == n_before) {
                continue;
            }
            assert_true(st->cap > 1.0 && !(st->flags & FSA_GOV_F_STOP)); /* drives throughout */
            if (st->flags & FSA_GOV_F_PLAN) {
                assert_true(st->utime - t_plan <= age_us); /* never a stale plan */
                assert_true(st->plan_utime == t_plan);
                assert_int_equal(st->plans_expired, 0);
                if (t_first == 0) {
                    t_first = st->utime;
                }
                with_plan++;
            } else if (t_first != 0) {
                assert_true(st->utime - t_plan > age_us); /* kept until the limit */
                assert_true(st->plan_utime == 0);
                assert_int_equal(st->plans_expired, 1);
                if (t_arc == 0) {
                    t_arc = st->utime;
                    t_prev = status_seen.prev_utime;
                }
                on_arc++;
            }
        }
    }
    print_message("plan stamped at 0: followed from %.1f ms (%d ticks), the arc from the tick at "
                  "%.1f ms (%d ticks), the tick before at %.1f ms (plan_max_age %.0f ms)\n",
                  (t_first - t_plan) / 1000.0, with_plan, (t_arc - t_plan) / 1000.0, on_arc,
                  (t_prev - t_plan) / 1000.0, age_us / 1000.0);
    assert_true(with_plan > 10 && on_arc > 10);
    assert_true(t_prev - t_plan <= age_us); /* dropped at the first tick after the limit */
    assert_int_equal(status_seen.last.accepted[2], 1);
    assert_int_equal(stop_daemon(), 0);
}

/* SIGTERM or SIGINT during start-up: the daemon is held in its start-up by
 * a candump FIFO nobody reads yet (fopen blocks, after LCM is up and before
 * the CAN port and the loop). The signal arrives there; once the FIFO is
 * opened it finishes start-up, runs no tick and exits 0 through the usual
 * shutdown. (With the handlers installed after start-up, the default action
 * killed it.) */
static void test_signal_during_startup(void **state)
{
    static const int sigs[2] = {SIGTERM, SIGINT};
    char fifo[128];
    int k;
    (void)state;
    snprintf(fifo, sizeof fifo, "/tmp/fsa-test-fifo-%d", (int)getpid());
    for (k = 0; k < 2; ++k) {
        int st = 0, fd, n, total = 0;
        char b[256];
        int64_t end;
        unlink(fifo);
        assert_int_equal(mkfifo(fifo, 0600), 0);
        start_daemon_args(url, "wall", fifo);
        pump(300);
        assert_int_equal(status_seen.n, 0); /* still starting: no tick yet */
        assert_int_equal(kill(daemon_pid, sigs[k]), 0);
        pump(100);
        /* Non-blocking: opening never waits, even if the daemon is gone. */
        fd = open(fifo, O_RDONLY | O_NONBLOCK);
        assert_true(fd >= 0);
        end = wall_us() + 5000000;
        while (wall_us() < end) { /* until the daemon closes its end */
            n = (int)read(fd, b, sizeof b);
            if (n == 0 && waitpid(daemon_pid, &st, WNOHANG) == daemon_pid) {
                break;
            }
            total += n > 0 ? n : 0;
            lcm_handle_timeout(lcm, 5);
        }
        close(fd);
        unlink(fifo);
        print_message("%s during start-up: %s %d, %d candump bytes, %d status messages\n",
                      k == 0 ? "SIGTERM" : "SIGINT", WIFEXITED(st) ? "exit" : "killed by signal",
                      WIFEXITED(st) ? WEXITSTATUS(st) : WTERMSIG(st), total, status_seen.n);
        assert_true(WIFEXITED(st));
        assert_int_equal(WEXITSTATUS(st), 0);
        assert_int_equal(total, 0);          /* no frame */
        assert_int_equal(status_seen.n, 0);  /* no tick */
    }
}

/* A CAN interface that does not exist: the daemon starts anyway, keeps
 * ticking and driving, retries the port (at most every 500 ms) and reports
 * it in its status (can_state 2, the errno, the counters). On this project's
 * machines the kernel has no CAN at all (EAFNOSUPPORT); elsewhere ENODEV. */
static void test_can_missing_reported(void **state)
{
    double x = 0.0;
    const fsa_lcm_governor_status_t *st = &status_seen.last;
    int64_t t_start;
    long most, log_bytes;
    char log_path[64];
    FILE *f;
    (void)state;
    write_config_with(cfg_path, 5000, "[can]\ninterface = fsanosuch0\n");
    snprintf(log_path, sizeof log_path, "/tmp/fsa-nocan-%d.log", (int)getpid());
    t_start = wall_us();
    start_daemon_args(url, "wall", log_path);
    pump(300);
    assert_true(status_seen.n > 0);
    assert_int_equal(st->can_state, 2);
    assert_true(st->can_errno != 0);
    assert_int_equal(st->can_counters[4], 1); /* down_events: the failed first open */
    publish_pose(0.0, wall_us());
    publish_flat_terrain(wall_us());
    drive(&x, 1500);
    print_message("CAN fsanosuch0: can_state %d, errno %d (%s); sent %lld, dropped_down %lld, "
                  "down_events %lld, reopen_attempts %lld, reopens %lld; cap %.3f\n",
                  st->can_state, st->can_errno, strerror(st->can_errno), (long long)st->can_counters[0],
                  (long long)st->can_counters[3], (long long)st->can_counters[4],
                  (long long)st->can_counters[5], (long long)st->can_counters[6], st->cap);
    assert_true(st->cap > 5.0); /* the loop runs on */
    assert_int_equal(st->can_state, 2);
    assert_int_equal(st->can_counters[0], 0);                     /* sent */
    assert_true(st->can_counters[3] > 50);                         /* dropped_down: every frame */
    assert_int_equal(st->can_counters[4], 1);                     /* one down period */
    most = (long)((st->utime - t_start) / 500000) + 2; /* one attempt per 500 ms of the run, + 2 */
    assert_true(st->can_counters[5] >= 2 && st->can_counters[5] <= most); /* retried, throttled */
    assert_int_equal(st->can_counters[6], 0);                     /* reopens */
    assert_int_equal(stop_daemon(), 0);
    /* One frame encoding: the candump log holds the frames sent, and none
     * was (it used to hold every frame due, none of which was on a bus). */
    f = fopen(log_path, "r");
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    log_bytes = ftell(f);
    fclose(f);
    remove(log_path);
    print_message("candump log of the run without a bus: %ld bytes\n", log_bytes);
    assert_int_equal(log_bytes, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_live_cap_and_stale, setup, teardown),
        cmocka_unit_test_setup_teardown(test_bad_messages_counted, setup, teardown),
        cmocka_unit_test_setup_teardown(test_replay_deterministic, setup, teardown),
        cmocka_unit_test_setup_teardown(test_bundled_log_regenerates, setup, teardown),
        cmocka_unit_test_setup_teardown(test_extended_can_id, setup, teardown),
        cmocka_unit_test_setup_teardown(test_logplayer_into_daemon, setup, teardown),
        cmocka_unit_test_setup_teardown(test_file_provider, setup, teardown),
        cmocka_unit_test_setup_teardown(test_file_provider_stalled, setup, teardown),
        cmocka_unit_test_setup_teardown(test_sim_clock_lock_step, setup, teardown),
        cmocka_unit_test_setup_teardown(test_late_daemon_stays_on_grid, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stale_terrain_stops, setup, teardown),
        cmocka_unit_test_setup_teardown(test_can_missing_reported, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stale_plan_dropped, setup, teardown),
        cmocka_unit_test_setup_teardown(test_signal_during_startup, setup, teardown),
    };
    return cmocka_run_group_tests_name("lcm_daemon", tests, NULL, NULL);
}
