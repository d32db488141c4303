/* fsa-analyze end to end, run as a subprocess ($FSA_BUILD/fsa-analyze):
 * usage and malformed input give exit 2 and FILE:LINE on stderr; a flat,
 * level, straight scene reproduces docs/model.md §Closed forms, case 1; a path
 * leaving the map or crossing NODATA cells gets non-ok rows with empty
 * margins; --v-const appends
 * the constant-speed limits, and on a level circle the yaw plane's is
 * sqrt(mu_y g0 rho) (docs/model.md §Closed forms, case 2). */
#define _POSIX_C_SOURCE 200809L /* fork, execv, waitpid, mkdtemp */

#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "support.h"
#include "scratch.h"

#define G0 9.80665
#define V_MAX 10.0
#define MU_X 0.8
#define MU_Y 0.7
#define A_M 0.8  /* cg_behind_front */
#define B_M 0.8  /* wheelbase - a */
#define H_M 0.6  /* cg_height */
#define GROUND_M 2.5
#define MAX_FIELDS 32

static const char header[] =
    "s,x,y,z,roll,pitch,yaw,dsm_pitch,dsm_roll,dsm_yaw,dsm,ssm_pitch,ssm_roll,"
    "ssm_yaw,ssm,v_cap,status";
enum { F_S, F_X, F_Y, F_Z, F_ROLL, F_PITCH, F_YAW, F_DSM_PITCH, F_DSM = 10, F_SSM_PITCH,
       F_SSM = 14, F_VCAP, F_STATUS, F_COUNT };
/* With --v-const: the same columns, then these four. */
static const char vc_columns[] = ",v_const_pitch,v_const_roll,v_const_yaw,v_const";
enum { F_VC_PITCH = F_COUNT, F_VC_ROLL, F_VC_YAW, F_VC, F_VC_COUNT };

static const char vehicle_ini[] =
    "[vehicle]\nmass = 300\nwheelbase = 1.6\ntrack = 1.2\ncg_behind_front = 0.8\n"
    "cg_height = 0.6\nixx = 50\niyy = 80\nizz = 90\nmu_x = 0.8\nmu_y = 0.7\nv_max = 10\n";

/* ------------------------------------------------------------------ */
/* Scratch directory and subprocess                                    */

/* The tests run inside a scratch directory, so file names are relative
 * and appear in messages as given. */
static char dir[64];
static char home[1024]; /* working directory before the tests */
static char exe[1100];  /* absolute path of fsa-analyze */

static void write_file(const char *name, const char *text)
{
    FILE *f = fopen(name, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* Whole file into a malloc'ed string (caller frees). */
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    char *s;
    long n;
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    s = malloc((size_t)n + 1);
    assert_non_null(s);
    assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
    s[n] = '\0';
    fclose(f);
    return s;
}

typedef struct run_result {
    int status;  /* exit status, or -1 if not exited normally */
    char *out;   /* stdout */
    char *err;   /* stderr */
} run_result;

static void redirect(const char *path, int fd)
{
    int f = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (f < 0 || dup2(f, fd) < 0) {
        _exit(127);
    }
    close(f);
}

/* Run fsa-analyze with args (NULL-terminated), capturing its output. */
static run_result run_tool(const char *const *args)
{
    char *argv[32];
    run_result r;
    pid_t pid;
    int k, ws;
    argv[0] = exe;
    for (k = 0; args[k] != NULL && k < 30; ++k) {
        argv[k + 1] = (char *)args[k];
    }
    argv[k + 1] = NULL;
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        redirect("stdout.txt", STDOUT_FILENO);
        redirect("stderr.txt", STDERR_FILENO);
        execv(exe, argv);
        _exit(127);
    }
    assert_int_equal(waitpid(pid, &ws, 0), pid);
    r.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
    r.out = slurp("stdout.txt");
    r.err = slurp("stderr.txt");
    return r;
}

static void run_free(run_result *r)
{
    free(r->out);
    free(r->err);
}

static void assert_mentions(const char *text, const char *needle)
{
    if (strstr(text, needle) == NULL) {
        print_error("\"%s\" does not mention \"%s\"\n", text, needle);
        fail();
    }
}

/* ------------------------------------------------------------------ */
/* Scenes                                                              */

/* Flat ground at GROUND_M, n x n cells of 1 m, south-west corner (0, 0). */
static void write_flat_asc(const char *name, int n)
{
    char *text = malloc((size_t)n * (size_t)n * 5 + 256), *p = text;
    int r, c;
    assert_non_null(text);
    p += sprintf(p, "ncols %d\nnrows %d\nxllcorner 0\nyllcorner 0\ncellsize 1\n"
                    "NODATA_value -9999\n", n, n);
    for (r = 0; r < n; ++r) {
        for (c = 0; c < n; ++c) {
            p += sprintf(p, c + 1 < n ? "%.1f " : "%.1f\n", GROUND_M);
        }
    }
    write_file(name, text);
    free(text);
}

/* Locate the tool ($FSA_BUILD, relative to the starting directory),
 * then move into a fresh scratch directory holding the scenes. */
static int setup(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/fsa_test_analyze_XXXXXX");
    if (enter_scratch("fsa-analyze", exe, sizeof exe, home, sizeof home, dir) != 0) {
        return -1;
    }
    write_flat_asc("flat.asc", 20);
    write_file("veh.ini", vehicle_ini);
    write_file("straight.csv", "x,y\n5,10\n15,10\n"); /* 10 m east, inside the map */
    write_file("offmap.csv", "x,y\n5,10\n30,10\n");   /* leaves the map at x ~ 18 */
    return 0;
}

static int teardown(void **state)
{
    static const char *const names[] = {
        "flat.asc", "veh.ini", "straight.csv", "offmap.csv", "circle.csv", "bad.asc", "bad.csv",
        "bad.ini", "out.csv", "fsa.csv", "stdout.txt", "stderr.txt", "veh_x3.ini", "veh_bad.ini",
        "hole.asc", "hill.asc", "zero.asc", "neg.asc", "line.csv"};
    (void)state;
    return leave_scratch(names, sizeof names / sizeof names[0], home, dir);
}

/* ------------------------------------------------------------------ */
/* CSV parsing                                                         */

/* Next line of *text (modified), or NULL at the end. */
static char *next_line(char **text)
{
    char *s = *text, *nl;
    if (*s == '\0') {
        return NULL;
    }
    nl = strchr(s, '\n');
    assert_non_null(nl); /* every line is terminated */
    *nl = '\0';
    *text = nl + 1;
    return s;
}

static double num(const char *field)
{
    char *end;
    double v = strtod(field, &end);
    if (*field == '\0' || *end != '\0') {
        print_error("field \"%s\" is not a number\n", field);
        fail();
    }
    return v;
}

/* The margins CSV as rows of fields; checks the header. Returns rows. */
static int parse_margins(char *text, char *rows[][F_COUNT], int max_rows)
{
    char *line = next_line(&text);
    int n = 0;
    assert_non_null(line);
    assert_string_equal(line, header);
    while ((line = next_line(&text)) != NULL) {
        assert_true(n < max_rows);
        assert_int_equal(csv_split(line, rows[n], F_COUNT), F_COUNT);
        ++n;
    }
    return n;
}

/* ------------------------------------------------------------------ */
/* Usage and malformed input                                           */

static void help_documents_every_option(void **state)
{
    static const char *const opts[] = {"--terrain", "--path", "--vehicle", "--step", "--out",
                                       "--fsa-at", "--fsa-out", "--v-const", "--model",
                                       "--terrain-sigma", "--terrain-variance",
                                       "--terrain-confidence", "--terrain-ici-gamma",
                                       "unc_k,unc_w_ss_roll,unc_w_ss_pitch,unc_tilt", "--help", "ncols", "status_exact3d",
                                       "v_const_pitch,v_const_roll,v_const_yaw,v_const",
                                       "x,y", "[vehicle]", "polygon,vertex,sdd,sd2", header};
    const char *args[] = {"--help", NULL};
    run_result r = run_tool(args);
    size_t k;
    (void)state;
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    for (k = 0; k < sizeof opts / sizeof opts[0]; ++k) {
        assert_mentions(r.out, opts[k]);
    }
    run_free(&r);
}

static void usage_errors_exit_2(void **state)
{
    const char *none[] = {NULL};
    const char *unknown[] = {"--terrain", "flat.asc", "--bogus", NULL};
    const char *step[] = {"--terrain", "flat.asc", "--path", "straight.csv",
                          "--vehicle", "veh.ini", "--step", "-1", NULL};
    const char *pair[] = {"--terrain", "flat.asc", "--path", "straight.csv",
                          "--vehicle", "veh.ini", "--fsa-at", "3", NULL};
    const char *const *cases[4];
    const char *needles[] = {"--terrain", "unknown argument '--bogus'", "--step", "--fsa-out"};
    int k;
    (void)state;
    cases[0] = none;
    cases[1] = unknown;
    cases[2] = step;
    cases[3] = pair;
    for (k = 0; k < 4; ++k) {
        run_result r = run_tool(cases[k]);
        assert_int_equal(r.status, 2);
        assert_string_equal(r.out, "");
        assert_mentions(r.err, needles[k]);
        run_free(&r);
    }
}

/* Run on (terrain, path, vehicle) where one is malformed; expect exit 2
 * and "FILE:LINE: ..." (or "FILE: ..." when line is 0) naming problem. */
static void expect_input_error(const char *terrain, const char *path, const char *vehicle,
                               const char *bad, int line, const char *problem)
{
    const char *args[] = {"--terrain", terrain, "--path", path,
                          "--vehicle", vehicle, NULL};
    char where[256];
    run_result r = run_tool(args);
    if (line > 0) {
        snprintf(where, sizeof where, "fsa-analyze: %s:%d: ", bad, line);
    } else {
        snprintf(where, sizeof where, "fsa-analyze: %s: ", bad);
    }
    assert_int_equal(r.status, 2);
    assert_string_equal(r.out, "");
    assert_mentions(r.err, where);
    assert_mentions(r.err, problem);
    run_free(&r);
}

static void malformed_inputs_exit_2(void **state)
{
    (void)state;
    write_file("bad.asc", "ncols 4\nnrows 4\nxllcorner 0\nyllcorner 0\ncellsize 1\n"
                          "1 2 3 4\n1 2 3 4\n1 2 three 4\n1 2 3 4\n");
    expect_input_error("bad.asc", "straight.csv", "veh.ini", "bad.asc", 8,
                       "'three' is not a finite number");
    write_file("bad.csv", "x,y\n5,10\n6;10\n");
    expect_input_error("flat.asc", "bad.csv", "veh.ini", "bad.csv", 3, "expected 2 columns");
    write_file("bad.ini", "[vehicle]\nmass = -1\n");
    expect_input_error("flat.asc", "straight.csv", "bad.ini", "bad.ini", 0,
                       "missing key 'wheelbase'");
    {
        char text[512];
        snprintf(text, sizeof text, "%scolour = red\n", vehicle_ini);
        write_file("bad.ini", text);
    }
    expect_input_error("flat.asc", "straight.csv", "bad.ini", "bad.ini", 13,
                       "unknown key 'colour'");
    expect_input_error("flat.asc", "missing.csv", "veh.ini", "missing.csv", 0, "cannot open");
}

/* ------------------------------------------------------------------ */
/* Flat scene: docs/model.md §Closed forms, case 1                    */

static void flat_level_straight_matches_closed_form(void **state)
{
    const char *args[] = {"--terrain", "flat.asc", "--path", "straight.csv",
                          "--vehicle", "veh.ini", "--step", "0.5", NULL};
    /* level and straight: no speed limit but v_max; SSM limited by
     * friction or tip-over, whichever is smaller */
    const double ssm = G0 * fmin(MU_X, fmin(A_M / H_M, B_M / H_M));
    char *rows[64][F_COUNT];
    run_result r = run_tool(args);
    int n, i;
    (void)state;
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    n = parse_margins(r.out, rows, 64);
    assert_int_equal(n, 21); /* 10 m at 0.5 m, both ends included */
    for (i = 1; i + 1 < n; ++i) {
        assert_string_equal(rows[i][F_STATUS], "ok");
        assert_close_rel(num(rows[i][F_DSM]), V_MAX, 1e-6, 1.0);
        assert_close_rel(num(rows[i][F_SSM]), ssm, 1e-6, 1.0);
        assert_close_rel(num(rows[i][F_SSM_PITCH]), ssm, 1e-6, 1.0);
        /* CG h above level ground, body level, heading east */
        assert_close_abs(num(rows[i][F_Z]), GROUND_M + H_M, 1e-9);
        assert_close_abs(num(rows[i][F_ROLL]), 0.0, 1e-9);
        assert_close_abs(num(rows[i][F_PITCH]), 0.0, 1e-9);
        assert_close_abs(num(rows[i][F_YAW]), 0.0, 1e-9);
        assert_close_abs(num(rows[i][F_Y]), 10.0, 1e-9);
        assert_close_abs(num(rows[i][F_S]), 0.5 * i, 1e-9);
        /* v_cap: the window is the rest of the path, so the cap is what
         * lets the vehicle stop by its end at the braking limit
         * g0 min(mu_x, a/h) (docs/model.md §Governor closed form). */
        assert_close_rel(num(rows[i][F_VCAP]),
                         fmin(V_MAX, sqrt(2.0 * G0 * fmin(MU_X, A_M / H_M) * (10.0 - 0.5 * i))),
                         1e-6, 1.0);
    }
    assert_close_abs(num(rows[n - 1][F_VCAP]), 0.0, 1e-9);
    run_free(&r);
}

static void out_option_writes_the_file(void **state)
{
    const char *args[] = {"--terrain", "flat.asc", "--path", "straight.csv",
                          "--vehicle", "veh.ini", "--out", "out.csv", NULL};
    run_result r = run_tool(args);
    char *text, *line, *cur;
    (void)state;
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "");
    assert_string_equal(r.err, "");
    cur = text = slurp("out.csv");
    line = next_line(&cur);
    assert_string_equal(line, header);
    free(text);
    run_free(&r);
}

/* The FSA polygons at s = 5 m: every plane and the total are present, and
 * the total is the box of case 1: sd^2 up to v_max^2, sdd within the
 * friction / tip-over bound on either side. */
static void fsa_out_gives_the_closed_form_polygon(void **state)
{
    const char *args[] = {"--terrain", "flat.asc", "--path", "straight.csv",
                          "--vehicle", "veh.ini", "--step", "0.5", "--fsa-at", "5",
                          "--fsa-out", "fsa.csv", "--out", "out.csv", NULL};
    const double brake = G0 * fmin(MU_X, A_M / H_M), accel = G0 * fmin(MU_X, B_M / H_M);
    run_result r = run_tool(args);
    char *text, *cur, *line;
    double u_min = INFINITY, u_max = -INFINITY, x_max = -INFINITY;
    int seen[4] = {0, 0, 0, 0};
    (void)state;
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    cur = text = slurp("fsa.csv");
    assert_string_equal(next_line(&cur), "polygon,vertex,sdd,sd2");
    while ((line = next_line(&cur)) != NULL) {
        static const char *const names[4] = {"pitch", "roll", "yaw", "total"};
        char *f[8];
        int k;
        assert_int_equal(csv_split(line, f, 8), 4);
        for (k = 0; k < 4 && strcmp(f[0], names[k]) != 0; ++k) {
        }
        assert_true(k < 4);
        seen[k] = 1;
        if (k == 3) {
            u_min = fmin(u_min, num(f[2]));
            u_max = fmax(u_max, num(f[2]));
            x_max = fmax(x_max, num(f[3]));
        }
    }
    assert_true(seen[0] && seen[1] && seen[2] && seen[3]);
    assert_close_rel(x_max, V_MAX * V_MAX, 1e-6, 1.0);
    assert_close_rel(u_min, -brake, 1e-6, 1.0);
    assert_close_rel(u_max, accel, 1e-6, 1.0);
    free(text);
    run_free(&r);
}

/* ------------------------------------------------------------------ */
/* Off the map                                                         */

static int is_failure_word(const char *s)
{
    static const char *const words[] = {"unknown_terrain", "no_convergence", "no_neighbour",
                                        "degenerate"};
    size_t k;
    for (k = 0; k < sizeof words / sizeof words[0]; ++k) {
        if (strcmp(s, words[k]) == 0) {
            return 1;
        }
    }
    return 0;
}

static void path_off_the_map_has_empty_margins(void **state)
{
    const char *args[] = {"--terrain", "flat.asc", "--path", "offmap.csv",
                          "--vehicle", "veh.ini", "--step", "0.5", NULL};
    char *rows[64][F_COUNT];
    run_result r = run_tool(args);
    int n, i, k, failed = 0;
    (void)state;
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    n = parse_margins(r.out, rows, 64);
    assert_int_equal(n, 51);
    assert_string_equal(rows[0][F_STATUS], "ok");
    for (i = 0; i < n; ++i) {
        if (strcmp(rows[i][F_STATUS], "ok") == 0) {
            continue;
        }
        ++failed;
        assert_true(is_failure_word(rows[i][F_STATUS]));
        for (k = F_DSM_PITCH; k <= F_VCAP; ++k) {
            assert_string_equal(rows[i][k], "");
        }
        /* the ground track is known even where the terrain is not */
        assert_close_abs(num(rows[i][F_Y]), 10.0, 1e-9);
        if (strcmp(rows[i][F_STATUS], "unknown_terrain") == 0) {
            assert_string_equal(rows[i][F_Z], ""); /* no pose, no height */
        }
    }
    /* the map's queryable edge is x = 18.5; the front wheel leads the CG
     * by 0.8 m, so every sample from x = 18 on is off the map */
    assert_true(failed >= 25);
    assert_string_equal(rows[n - 1][F_STATUS], "unknown_terrain");
    run_free(&r);
}

/* The flat map with NODATA cells across the straight path: centres
 * x = 9.5, 10.5 and y = 8.5 .. 11.5 (columns 9, 10; rows 8 .. 11 from the
 * north). */
static void write_hole_asc(const char *name)
{
    char text[4096], *p = text;
    int r, c;
    p += sprintf(p, "ncols 20\nnrows 20\nxllcorner 0\nyllcorner 0\ncellsize 1\n"
                    "NODATA_value -9999\n");
    for (r = 0; r < 20; ++r) {
        for (c = 0; c < 20; ++c) {
            p += sprintf(p, "%s%s", r >= 8 && r <= 11 && c >= 9 && c <= 10 ? "-9999" : "2.5",
                         c + 1 < 20 ? " " : "\n");
        }
    }
    write_file(name, text);
}

static void path_over_unknown_cells_has_empty_margins(void **state)
{
    const char *args[] = {"--terrain", "hole.asc", "--path", "straight.csv",
                          "--vehicle", "veh.ini", "--step", "0.5", NULL};
    char *rows[64][F_COUNT];
    run_result r;
    int n, i, k, last_ok = -1, unknown = 0;
    (void)state;
    write_hole_asc("hole.asc");
    r = run_tool(args);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    n = parse_margins(r.out, rows, 64);
    assert_int_equal(n, 21); /* x = 5 .. 15 */
    for (i = 0; i < n; ++i) {
        double x = num(rows[i][F_X]);
        assert_close_abs(num(rows[i][F_Y]), 10.0, 1e-9);
        if (strcmp(rows[i][F_STATUS], "ok") == 0) {
            /* the wheels (CG x -+ 0.8) and their bicubic stencils clear
             * of the unknown cells */
            assert_true(x < 7.0 || x > 13.0);
            assert_close_rel(num(rows[i][F_DSM]), V_MAX, 1e-6, 1.0);
            if (x < 10.0) {
                last_ok = i;
            }
            continue;
        }
        assert_true(is_failure_word(rows[i][F_STATUS]));
        for (k = F_DSM_PITCH; k <= F_VCAP; ++k) {
            assert_string_equal(rows[i][k], "");
        }
        if (strcmp(rows[i][F_STATUS], "unknown_terrain") == 0) {
            assert_string_equal(rows[i][F_Z], ""); /* no pose, no height */
            ++unknown;
        }
        if (x >= 7.0 && x <= 13.0) { /* a wheel's stencil on an unknown cell */
            assert_string_equal(rows[i][F_STATUS], "unknown_terrain");
        }
    }
    assert_true(unknown >= 13);
    /* ok on both sides; before the gap the cap lets the vehicle stop in
     * front of it (docs/model.md §Governor: unknown terrain ends the
     * window), at the last ok point itself at 0 */
    assert_string_equal(rows[0][F_STATUS], "ok");
    assert_string_equal(rows[n - 1][F_STATUS], "ok");
    assert_true(last_ok >= 1);
    assert_close_abs(num(rows[last_ok][F_VCAP]), 0.0, 1e-9);
    for (i = 0; i < last_ok; ++i) {
        assert_true(num(rows[i][F_VCAP]) > 0.0);
        assert_true(num(rows[i][F_VCAP]) <= sqrt(2.0 * G0 * MU_X * 0.5 * (last_ok - i)) * (1.0 + 1e-8));
    }
    run_free(&r);
}

/* ------------------------------------------------------------------ */
/* --v-const                                                           */

/* Level circle of CG radius RHO about (10, 10) on the flat map, a vertex
 * every 2 degrees, counter-clockwise from the south point. */
#define RHO_M 6.0
static void write_circle_csv(const char *name)
{
    char text[16384], *p = text;
    int k;
    p += sprintf(p, "x,y\n");
    for (k = 0; k <= 180; ++k) {
        double a = 2.0 * k * M_PI / 180.0 - 0.5 * M_PI;
        p += sprintf(p, "%.9f,%.9f\n", 10.0 + RHO_M * cos(a), 10.0 + RHO_M * sin(a));
    }
    write_file(name, text);
}

/* Margins CSV with the v_const columns as rows of fields. */
static int parse_margins_vc(char *text, char *rows[][F_VC_COUNT], int max_rows)
{
    char want[512], *line = next_line(&text);
    int n = 0;
    snprintf(want, sizeof want, "%s%s", header, vc_columns);
    assert_non_null(line);
    assert_string_equal(line, want);
    while ((line = next_line(&text)) != NULL) {
        assert_true(n < max_rows);
        assert_int_equal(csv_split(line, rows[n], F_VC_COUNT), F_VC_COUNT);
        ++n;
    }
    return n;
}

/* Level, straight: v_const is v_max in every plane, like the DSM; the
 * columns before the new ones are those of the default output. */
static void v_const_columns_on_the_straight(void **state)
{
    const char *args[] = {"--terrain", "flat.asc", "--path", "straight.csv",
                          "--vehicle", "veh.ini", "--step", "0.5", "--v-const", NULL};
    static char *rows[64][F_VC_COUNT];
    run_result r = run_tool(args);
    int n, i, k;
    (void)state;
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    n = parse_margins_vc(r.out, rows, 64);
    assert_int_equal(n, 21);
    for (i = 1; i + 1 < n; ++i) {
        assert_string_equal(rows[i][F_STATUS], "ok");
        for (k = F_VC_PITCH; k <= F_VC; ++k) {
            assert_close_rel(num(rows[i][k]), V_MAX, 1e-6, 1.0);
        }
    }
    run_free(&r);
}

/* docs/model.md §Closed forms, case 2: on a level circle the yaw plane's speed limit on the
 * slice sdd = 0 is sqrt(mu_y g0 rho) (friction-limited: mu_y < T/(2h));
 * the yaw DSM lies above it (Izz > 0), and the total v_const is not above
 * the yaw plane's. The spline's natural end conditions distort the
 * curvature near the ends: only the middle 80 % is checked. */
static void v_const_yaw_on_a_level_circle(void **state)
{
    const char *args[] = {"--terrain", "flat.asc", "--path", "circle.csv",
                          "--vehicle", "veh.ini", "--step", "0.25", "--v-const", NULL};
    const double want = sqrt(MU_Y * G0 * RHO_M);
    static char *rows[256][F_VC_COUNT];
    run_result r;
    int n, i, checked = 0;
    (void)state;
    write_circle_csv("circle.csv");
    r = run_tool(args);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    n = parse_margins_vc(r.out, rows, 256);
    assert_true(n > 140); /* 2 pi 6 m at 0.25 m */
    for (i = n / 10; i < n - n / 10; ++i) {
        double vc_yaw = num(rows[i][F_VC_YAW]);
        assert_string_equal(rows[i][F_STATUS], "ok");
        assert_close_rel(vc_yaw, want, 0.01, 1.0);
        assert_true(num(rows[i][F_DSM_PITCH + 2]) >= vc_yaw); /* dsm_yaw */
        assert_true(num(rows[i][F_VC]) <= vc_yaw * (1.0 + 1e-9));
        assert_true(num(rows[i][F_VC]) <= num(rows[i][F_DSM]) * (1.0 + 1e-9));
        ++checked;
    }
    assert_true(checked > 100);
    run_free(&r);
}

/* ------------------------------------------------------------------ */
/* --model                                                             */

/* With --model both and --v-const: the quasi-3D columns, the v_const
 * columns, then these five. */
static const char x3_columns[] =
    ",dsm_exact3d,ssm_exact3d,v_const_exact3d,v_cap_exact3d,status_exact3d";
enum { F_X3_DSM = F_VC_COUNT, F_X3_SSM, F_X3_VC, F_X3_VCAP, F_X3_STATUS, F_X3_COUNT };

static int parse_rows(char *text, const char *want_header, char *rows[][F_X3_COUNT], int fields,
                      int max_rows)
{
    char *line = next_line(&text);
    int n = 0;
    assert_non_null(line);
    assert_string_equal(line, want_header);
    while ((line = next_line(&text)) != NULL) {
        assert_true(n < max_rows);
        assert_int_equal(csv_split(line, rows[n], F_X3_COUNT), fields);
        ++n;
    }
    return n;
}

/* The exact model on the level circle (issue #7): the tricycle tips about
 * the edge from the front wheel to the outer rear wheel at
 * v = sqrt(rho g0 a T / (2 h L)) (geometry: the moment of m g and the
 * centripetal force about that edge), below the friction limit of the
 * inscribed 8-sided pyramid, sqrt(cos(pi/8) mu_y g0 rho); the quasi-3D
 * v_const is the yaw plane's friction limit sqrt(mu_y g0 rho) (case 2),
 * optimistic. --model exact3d writes the exact values in the vehicle's
 * columns and nothing per plane; a vehicle file naming exact3d selects it
 * without --model. */
static void both_models_on_a_level_circle(void **state)
{
    const char *both[] = {"--terrain", "flat.asc", "--path", "circle.csv", "--vehicle",
                          "veh_x3.ini", "--step", "0.25", "--v-const", "--model", "both", NULL};
    const char *exact[] = {"--terrain", "flat.asc", "--path", "circle.csv", "--vehicle",
                           "veh_x3.ini", "--step", "0.25", "--v-const", NULL};
    const double T = 1.2, L = 1.6, tip = sqrt(RHO_M * G0 * A_M * T / (2.0 * H_M * L));
    static char *rows[256][F_X3_COUNT], *xrows[256][F_X3_COUNT];
    char want[768], ini[512];
    run_result r, x;
    int n, i, checked = 0;
    (void)state;
    assert_true(tip < sqrt(cos(M_PI / 8.0) * MU_Y * G0 * RHO_M)); /* tipping binds */
    snprintf(ini, sizeof ini, "%smodel = exact3d\n", vehicle_ini);
    write_file("veh_x3.ini", ini);
    write_circle_csv("circle.csv");
    r = run_tool(both);
    x = run_tool(exact);
    assert_int_equal(r.status, 0);
    assert_int_equal(x.status, 0);
    assert_string_equal(r.err, "");
    snprintf(want, sizeof want, "%s%s%s", header, vc_columns, x3_columns);
    n = parse_rows(r.out, want, rows, F_X3_COUNT, 256);
    snprintf(want, sizeof want, "%s%s", header, vc_columns);
    assert_int_equal(parse_rows(x.out, want, xrows, F_VC_COUNT, 256), n);
    for (i = 0; i < n; ++i) {
        /* the exact run's vehicle columns are the both run's exact ones */
        assert_string_equal(xrows[i][F_DSM], rows[i][F_X3_DSM]);
        assert_string_equal(xrows[i][F_SSM], rows[i][F_X3_SSM]);
        assert_string_equal(xrows[i][F_VC], rows[i][F_X3_VC]);
        assert_string_equal(xrows[i][F_VCAP], rows[i][F_X3_VCAP]);
        assert_string_equal(xrows[i][F_STATUS], rows[i][F_X3_STATUS]);
        assert_string_equal(xrows[i][F_DSM_PITCH], "");
        assert_string_equal(xrows[i][F_VC_ROLL], "");
    }
    for (i = n / 10; i < n - n / 10; ++i) {
        assert_string_equal(rows[i][F_X3_STATUS], "ok");
        assert_close_rel(num(rows[i][F_X3_VC]), tip, 0.01, 1.0);
        assert_close_rel(num(rows[i][F_VC]), sqrt(MU_Y * G0 * RHO_M), 0.01, 1.0);
        assert_true(num(rows[i][F_X3_VCAP]) <= num(rows[i][F_X3_DSM]) * (1.0 + 1e-9));
        assert_true(num(rows[i][F_X3_VCAP]) < num(rows[i][F_VCAP]));
        ++checked;
    }
    assert_true(checked > 100);
    run_free(&r);
    run_free(&x);
}

static void model_option_errors(void **state)
{
    const char *bad[] = {"--terrain", "flat.asc", "--path", "straight.csv", "--vehicle",
                         "veh.ini", "--model", "exact", NULL};
    run_result r = run_tool(bad);
    (void)state;
    assert_int_equal(r.status, 2);
    assert_mentions(r.err, "--model: 'exact' is not quasi3d, exact3d or both");
    run_free(&r);
    write_file("veh_bad.ini", "[vehicle]\nmass = 300\nwheelbase = 1.6\ntrack = 1.2\n"
                              "cg_behind_front = 0.8\ncg_height = 0.6\nixx = 50\niyy = 80\n"
                              "izz = 90\nmu_x = 0.8\nmu_y = 0.7\nv_max = 10\ncontacts = four\n");
    bad[5] = "veh_bad.ini";
    bad[7] = "both";
    r = run_tool(bad);
    assert_int_equal(r.status, 2);
    assert_mentions(r.err, "veh_bad.ini:13: 'contacts' applies to model = exact3d only");
    run_free(&r);
}

/* A smooth 30 x 30 m hill of 1 m cells (value v per cell if v >= 0: a
 * variance grid of the same shape). */
static void write_hill_asc(const char *name, double v)
{
    char *text = malloc(30 * 30 * 16 + 256), *p = text;
    int r, c;
    assert_non_null(text);
    p += sprintf(p, "ncols 30\nnrows 30\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n");
    for (r = 0; r < 30; ++r) {
        for (c = 0; c < 30; ++c) {
            double x = c + 0.5, y = 29.5 - r;
            double z = v >= 0.0 ? v : 0.8 * exp(-((x - 15) * (x - 15) + (y - 14) * (y - 14)) / 18.0);
            p += sprintf(p, c + 1 < 30 ? "%.6f " : "%.6f\n", z);
        }
    }
    write_file(name, text);
    free(text);
}

/* No noise declared, sigma 0, or a variance grid of zeros: the same rows
 * to the byte (the exact map's analysis), the zero box in the unc columns;
 * a positive sigma makes the estimate and a box that only lowers caps. */
static void zero_noise_is_the_exact_analysis(void **state)
{
    const char *plain[] = {"--terrain", "hill.asc", "--path", "line.csv", "--vehicle", "veh.ini", NULL};
    const char *zero[] = {"--terrain", "hill.asc", "--path", "line.csv", "--vehicle", "veh.ini",
                          "--terrain-sigma", "0", NULL};
    const char *zvar[] = {"--terrain", "hill.asc", "--path", "line.csv", "--vehicle", "veh.ini",
                          "--terrain-variance", "zero.asc", "--terrain-confidence", "3", NULL};
    const char *noisy[] = {"--terrain", "hill.asc", "--path", "line.csv", "--vehicle", "veh.ini",
                           "--terrain-sigma", "0.02", NULL};
    const char *bad[] = {"--terrain", "hill.asc", "--path", "line.csv", "--vehicle", "veh.ini",
                         "--terrain-variance", "neg.asc", NULL};
    run_result a, b, c, d, e;
    char *pa, *pb, *pc, *la, *lb, *lc;
    int rows = 0;
    (void)state;
    write_hill_asc("hill.asc", -1.0);
    write_hill_asc("zero.asc", 0.0);
    {
        /* one negative variance: refused with its cell named */
        char *z = slurp("zero.asc"), *first = strstr(z, "\n0.000000");
        assert_non_null(first);
        memcpy(first + 1, "-0.0001 ", 8);
        write_file("neg.asc", z);
        free(z);
    }
    write_file("line.csv", "x,y\n5,14\n25,14\n");
    a = run_tool(plain);
    b = run_tool(zero);
    c = run_tool(zvar);
    d = run_tool(noisy);
    e = run_tool(bad);
    assert_int_equal(a.status, 0);
    assert_int_equal(b.status, 0);
    assert_int_equal(c.status, 0);
    assert_int_equal(d.status, 0);
    assert_int_equal(e.status, 2);
    assert_mentions(e.err, "a variance is >= 0");
    pa = a.out;
    pb = b.out;
    pc = c.out;
    while ((la = next_line(&pa)) != NULL) {
        lb = next_line(&pb);
        lc = next_line(&pc);
        assert_non_null(lb);
        assert_non_null(lc);
        if (rows == 0) {
            assert_string_equal(la, header);
            assert_int_equal(strncmp(lb, la, strlen(la)), 0);
            assert_string_equal(lb + strlen(la), ",unc_k,unc_w_ss_roll,unc_w_ss_pitch,unc_tilt");
        } else {
            assert_int_equal(strncmp(lb, la, strlen(la)), 0); /* the same bytes */
            assert_string_equal(lb + strlen(la), ",0,0,0,0");
            assert_string_equal(lb, lc);
        }
        rows++;
    }
    assert_true(rows > 100);
    assert_mentions(d.out, "unc_tilt");
    assert_true(strcmp(d.out, b.out) != 0);
    run_free(&a);
    run_free(&b);
    run_free(&c);
    run_free(&d);
    run_free(&e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(help_documents_every_option),
        cmocka_unit_test(usage_errors_exit_2),
        cmocka_unit_test(malformed_inputs_exit_2),
        cmocka_unit_test(flat_level_straight_matches_closed_form),
        cmocka_unit_test(out_option_writes_the_file),
        cmocka_unit_test(fsa_out_gives_the_closed_form_polygon),
        cmocka_unit_test(path_off_the_map_has_empty_margins),
        cmocka_unit_test(path_over_unknown_cells_has_empty_margins),
        cmocka_unit_test(v_const_columns_on_the_straight),
        cmocka_unit_test(v_const_yaw_on_a_level_circle),
        cmocka_unit_test(both_models_on_a_level_circle),
        cmocka_unit_test(model_option_errors),
        cmocka_unit_test(zero_noise_is_the_exact_analysis),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
