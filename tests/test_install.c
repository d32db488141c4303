/* make install as an integrator uses it: stage `make install DESTDIR=stage
 * PREFIX=/usr`, then build programs outside the tree (tests/install/)
 * with nothing but the staged files and pkg-config (PKG_CONFIG_SYSROOT_DIR
 * and PKG_CONFIG_PATH on the stage), run them and check what they print:
 *   - a C and a C++ program (default configuration, a flat map, one update
 *     on a 10 m circle) must print exactly what the same scenario gives here, in a
 *     program linked with the tree's library: same numbers to 17 digits;
 *   - the same C program built with other FSA_* sizes (-D, or a user config
 *     header) against the default libfsa.a is refused with FSA_E_ABI by
 *     fsa_governor_init (it used to write past its struct and crash);
 *   - a library built with other knobs (make install-core FSA_DEFS=...)
 *     carries them in fsa.pc: the same outside program, built with nothing
 *     but pkg-config, agrees with it and runs;
 *   - a knob out of range (FSA_GOV_POLY_VERTS=2) does not compile;
 *   - a ports program links with pkg-config fsa-lcm (fsa-can, fsa-file);
 *   - the stage holds the ports' libraries, the tools, the LCM types and
 *     the DBC, and no internal header;
 *   - the core built from its sources with a polygon bound too small
 *     (FSA_POLY_MAX_VERTS=4) stops with FSA_REASON_CAPACITY, its precise
 *     reason (it used to be reported as another one). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "support.h"
#include "fsa/governor.h"
#include "install/scenario.h"

static char repo[512], stage[600], pkg[2048];
static fsa_governor gov;
static float heights[FSA_GOV_MAP_DIM * FSA_GOV_MAP_DIM];

/* Run a shell command; its stdout+stderr into out (NUL-terminated);
 * returns its exit status (-1 if it did not exit). */
static int run(const char *cmd, char *out, size_t size)
{
    FILE *p = popen(cmd, "r");
    size_t n = 0;
    int st;
    assert_non_null(p);
    while (n + 1 < size && fgets(out + n, (int)(size - n), p) != NULL) {
        n += strlen(out + n);
    }
    out[n] = '\0';
    st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The outside programs' scenario (install/scenario.h), here with the
 * tree's library. */
static void reference(char *line, size_t size)
{
    fsa_governor_config cfg = fsa_governor_config_default();
    fsa_governor_output out;
    char all[64];
    /* The grid rule as the header writes it places the map where the
     * library does (before the update recentres it), so the scenario's
     * one tile covers the map: every cell written. */
    assert_int_equal(fsa_governor_init(&gov, &cfg, 0.0, 0.0), FSA_OK);
    assert_true(gov.map.x0_m == scenario_origin(cfg.map_nx, cfg.cell_m));
    assert_true(gov.map.y0_m == scenario_origin(cfg.map_ny, cfg.cell_m));
    assert_int_equal(scenario_run(&gov, heights, &out, line, size), 0);
    snprintf(all, sizeof all, "written %d cap ", (int)(cfg.map_nx * cfg.map_ny));
    assert_true(strncmp(line, all, strlen(all)) == 0);
    /* On flat known ground, on a 10 m circle: the FSA binds (friction or
     * roll-over on the circle) below v_max, nothing forced to 0. */
    assert_true(out.cap_mps > 0.0 && out.cap_mps < cfg.vehicle.v_max_mps);
    assert_int_equal(out.reason, FSA_REASON_DSM);
    assert_false(out.flags & FSA_GOV_F_STOP);
}

/* Stage `make <what> DESTDIR=stage PREFIX=/usr` (the release build: the
 * outside programs are built without the sanitizers) into stage, its log
 * in stage.log, and point pkg at it. Returns make's status. */
static int make_stage(const char *what)
{
    char cmd[8192], out[8192];
    snprintf(pkg, sizeof pkg,
             "PKG_CONFIG_SYSROOT_DIR='%s' PKG_CONFIG_PATH='%s/usr/lib/pkgconfig' "
             "PKG_CONFIG_LIBDIR='%s/usr/lib/pkgconfig'",
             stage, stage, stage);
    snprintf(cmd, sizeof cmd,
             "rm -rf '%s' && make -C '%s' --no-print-directory SANITIZE=0 %s DESTDIR='%s' PREFIX=/usr "
             ">'%s.log' 2>&1",
             stage, repo, what, stage, stage);
    return run(cmd, out, sizeof out);
}

static int setup(void **state)
{
    const char *r = getenv("FSA_REPO"), *b = getenv("FSA_BUILD");
    int rc;
    (void)state;
    if (r == NULL || b == NULL) {
        fprintf(stderr, "FSA_REPO and FSA_BUILD must be set (scripts/run-tests.sh)\n");
        return -1;
    }
    snprintf(repo, sizeof repo, "%s", r);
    snprintf(stage, sizeof stage, "%s/install-stage", b);
    rc = make_stage("install");
    if (rc != 0) {
        fprintf(stderr, "make install failed (%d), see %s.log\n", rc, stage);
        return -1;
    }
    return 0;
}

/* Build src (in tests/install) with compiler cc, extra flags and the
 * pkg-config flags of module into the stage's bin/; then run it. Returns
 * the build's status; the build's or the run's output into out, the run's
 * status into *run_rc. */
static int build_run(const char *cc, const char *src, const char *extra, const char *module,
                     const char *exe, char *out, size_t size, int *run_rc)
{
    char cmd[16384];
    int rc;
    snprintf(cmd, sizeof cmd,
             "cd '%s/tests/install' && %s %s -Wall -Wextra -Werror %s -o '%s/%s' "
             "$(%s pkg-config --cflags %s) %s $(%s pkg-config --libs %s) 2>&1",
             repo, cc, strstr(cc, "++") ? "-std=c++17" : "-std=c99 -pedantic", extra, stage, exe,
             pkg, module, src, pkg, module);
    rc = run(cmd, out, size);
    if (rc != 0 || run_rc == NULL) {
        return rc;
    }
    snprintf(cmd, sizeof cmd, "'%s/%s' 2>&1", stage, exe);
    *run_rc = run(cmd, out, size);
    printf("%s: %s", exe, out);
    return rc;
}

static void test_outside_c_and_cxx(void **state)
{
    char want[256], out[8192], cmd[8192];
    int rc = -1;
    (void)state;
    reference(want, sizeof want);
    /* pkg-config resolves into the stage, and carries no -D (the default
     * build). */
    snprintf(cmd, sizeof cmd, "%s pkg-config --cflags --libs fsa", pkg);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    printf("pkg-config --cflags --libs fsa: %s", out);
    assert_non_null(strstr(out, "/install-stage/usr/include"));
    assert_non_null(strstr(out, "-lfsa"));
    assert_int_equal(build_run("cc", "outside.c", "", "fsa", "outside-c", out, sizeof out, &rc), 0);
    assert_int_equal(rc, 0);
    assert_string_equal(out, want);
    assert_int_equal(build_run("c++", "outside.cpp", "", "fsa", "outside-cxx", out, sizeof out, &rc), 0);
    assert_int_equal(rc, 0);
    assert_string_equal(out, want);
}

static void test_other_sizes_refused(void **state)
{
    char out[8192];
    int rc = -1;
    (void)state;
    /* The case: a smaller map and window than the library's. */
    assert_int_equal(build_run("cc", "outside.c", "-DFSA_GOV_MAP_DIM=128 -DFSA_WINDOW_MAX_POINTS=128",
                               "fsa", "outside-small", out, sizeof out, &rc),
                     0);
    assert_int_equal(rc, 3);
    assert_string_equal(out, "init: caller built with other FSA_* sizes than the library "
                             "(config.h) (-7)\n");
    /* A knob that changes no size of fsa_governor (the pose iterations):
     * the signature tells. */
    assert_int_equal(build_run("cc", "outside.c", "-DFSA_POSE_MAX_ITER=20", "fsa",
                               "outside-iter", out, sizeof out, &rc),
                     0);
    assert_int_equal(rc, 3);
    /* The same through a user config header. */
    assert_int_equal(build_run("cc", "outside.c", "-I. -DFSA_USER_CONFIG_HEADER='\"small_config.h\"'",
                               "fsa", "outside-user", out, sizeof out, &rc),
                     0);
    assert_int_equal(rc, 3);
    assert_non_null(strstr(out, "(-7)"));
}

static void test_configured_install(void **state)
{
    static const char defs[] = "-DFSA_GOV_MAP_DIM=128 -DFSA_WINDOW_MAX_POINTS=128";
    char cmd[8192], out[8192], what[256], main_stage[sizeof stage], main_pkg[sizeof pkg];
    int rc = -1;
    (void)state;
    memcpy(main_stage, stage, sizeof stage);
    memcpy(main_pkg, pkg, sizeof pkg);
    /* A stage of its own for the configured core (this test only). */
    assert_true(snprintf(stage, sizeof stage, "%s-small", main_stage) < (int)sizeof stage);
    snprintf(what, sizeof what, "install-core FSA_DEFS='%s'", defs);
    rc = make_stage(what);
    if (rc == 0) {
        snprintf(cmd, sizeof cmd, "%s pkg-config --cflags fsa", pkg);
        rc = run(cmd, out, sizeof out);
        printf("configured install: pkg-config --cflags fsa: %s", out);
    }
    if (rc == 0 && strstr(out, defs) != NULL) {
        int run_rc = -1;
        rc = build_run("cc", "outside.c", "", "fsa", "outside-c", out, sizeof out, &run_rc);
        rc = rc != 0 ? -2 : run_rc;
    } else {
        rc = -3;
    }
    memcpy(stage, main_stage, sizeof stage);
    memcpy(pkg, main_pkg, sizeof pkg);
    assert_int_equal(rc, 0);
    /* 128 x 128 cells written, and the update ran. */
    assert_true(strncmp(out, "written 16384 cap ", 18) == 0);
}

static void test_out_of_range_does_not_compile(void **state)
{
    char out[8192];
    (void)state;
    assert_int_not_equal(build_run("cc", "outside.c", "-DFSA_GOV_POLY_VERTS=2", "fsa",
                                   "outside-poly2", out, sizeof out, NULL),
                         0);
    printf("FSA_GOV_POLY_VERTS=2: %s", out);
    assert_non_null(strstr(out, "FSA_GOV_POLY_VERTS must be 3 .."));
    assert_int_not_equal(build_run("cc", "outside.c", "-DFSA_STAMP_BLOCK=9", "fsa",
                                   "outside-block9", out, sizeof out, NULL),
                         0);
    assert_non_null(strstr(out, "FSA_STAMP_BLOCK must be 1 .. 8"));
}

static void test_ports_and_contents(void **state)
{
    static const char *const files[] = {
        "usr/lib/libfsa.a", "usr/lib/libfsa_file.a", "usr/lib/libfsa_can.a", "usr/lib/libfsa_lcm.a",
        "usr/lib/pkgconfig/fsa.pc", "usr/lib/pkgconfig/fsa-file.pc", "usr/lib/pkgconfig/fsa-can.pc",
        "usr/lib/pkgconfig/fsa-lcm.pc", "usr/include/fsa/governor.h", "usr/include/fsa/ports/fsa_can.h",
        "usr/include/fsa/ports/fsa_loop.h", "usr/include/fsa/ports/fsa_lcm_pose_t.h",
        "usr/bin/fsa-governor", "usr/bin/fsa-replay", "usr/bin/fsa-can-monitor", "usr/bin/fsa-analyze",
        "usr/share/fsa/fsa_cap.dbc", "usr/share/fsa/lcm/pose_t.lcm",
        "usr/share/fsa/lcm/heightmap_tile_t.lcm"};
    char path[2048], out[8192];
    struct stat sb;
    size_t k;
    int rc = -1;
    (void)state;
    for (k = 0; k < sizeof files / sizeof files[0]; ++k) {
        snprintf(path, sizeof path, "%s/%s", stage, files[k]);
        if (stat(path, &sb) != 0) {
            print_error("missing in the stage: %s\n", files[k]);
            fail();
        }
    }
    snprintf(path, sizeof path, "%s/usr/include/fsa/internal", stage);
    assert_int_not_equal(stat(path, &sb), 0); /* internal headers stay in the tree */
    assert_int_equal(build_run("cc", "ports.c", "", "fsa-lcm", "outside-ports", out, sizeof out, &rc), 0);
    assert_int_equal(rc, 0);
    assert_string_equal(out, "rate 50 can_id 0x3A0 data_id 0xFA5 period 20\n");
}

static void test_capacity_reason(void **state)
{
    char cmd[8192], out[8192], want[64];
    (void)state;
    snprintf(cmd, sizeof cmd,
             "cd '%s' && cc -std=c99 -O1 -Wall -Wextra -Werror -pedantic -Iinclude "
             "-DFSA_POLY_MAX_VERTS=4 -DFSA_GOV_POLY_VERTS=4 src/*.c tests/install/capacity.c -lm "
             "-o '%s/capacity' 2>&1 && '%s/capacity' 2>&1",
             repo, stage, stage);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    printf("FSA_POLY_MAX_VERTS=4: %s", out);
    snprintf(want, sizeof want, "cap 0 reason %d flags %u\n", (int)FSA_REASON_CAPACITY,
             (unsigned)(FSA_GOV_F_STOP | FSA_GOV_F_TRUNCATED));
    assert_string_equal(out, want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_outside_c_and_cxx),
        cmocka_unit_test(test_other_sizes_refused),
        cmocka_unit_test(test_configured_install),
        cmocka_unit_test(test_out_of_range_does_not_compile),
        cmocka_unit_test(test_ports_and_contents),
        cmocka_unit_test(test_capacity_reason),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
