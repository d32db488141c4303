/* fsa-scene end to end, run as a subprocess ($FSA_BUILD/fsa-scene, then
 * $FSA_BUILD/fsa-analyze on what it wrote): each of the five closed-form
 * scenes, with its documented defaults and the default vehicle of docs/model.md §Vehicle,
 * reproduces its closed form (docs/model.md §Closed forms) within 1 %
 * relative; the side slope's FSA is empty just beyond min(mu_y, T/(2h)) and
 * not just below it; hill-crater with its defaults rewrites the bundled
 * data/hill-crater/ files byte for byte (data/README.md "Regenerating"). */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include <stdlib.h>
#include <string.h>

#include "support.h"
#include "scratch.h"

#define G0 9.80665
#define E2E 0.01
#define MAX_ROWS 2048
#define MAX_COLS 24

/* The default vehicle of docs/model.md §Vehicle. */
#define V_MAX 10.0
#define MU_X 0.8
#define MU_Y 0.7
#define A_M 0.8
#define L_M 1.6
#define T_M 1.2
#define H_M 0.6
static const char vehicle_ini[] =
    "[vehicle]\nmass = 300\nwheelbase = 1.6\ntrack = 1.2\ncg_behind_front = 0.8\n"
    "cg_height = 0.6\nixx = 50\niyy = 80\nizz = 90\nmu_x = 0.8\nmu_y = 0.7\nv_max = 10\n";

static char dir[64];
static char home[1024];
static char analyze[1100]; /* absolute paths of the tools */
static char scene[1100];

/* One margins CSV (fsa-analyze --v-const): the columns used here. */
enum { C_S, C_X, C_DSM_PITCH, C_DSM_ROLL, C_DSM_YAW, C_DSM, C_SSM, C_VC_YAW, C_STATUS, C_USED };
static const char *const used[C_USED] = {"s", "x", "dsm_pitch", "dsm_roll", "dsm_yaw",
                                         "dsm", "ssm", "v_const_yaw", "status"};
typedef struct margins {
    int n;
    double v[MAX_ROWS][C_STATUS];
    char status[MAX_ROWS][24];
} margins;
static margins g_m;

static void write_file(const char *name, const char *text)
{
    FILE *f = fopen(name, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static int setup(void **state)
{
    size_t n;
    (void)state;
    strcpy(dir, "/tmp/fsa_test_scene_XXXXXX");
    if (enter_scratch("fsa-analyze", analyze, sizeof analyze, home, sizeof home, dir) != 0) {
        return -1;
    }
    n = strlen(analyze) - strlen("fsa-analyze");
    snprintf(scene, sizeof scene, "%.*sfsa-scene", (int)n, analyze);
    write_file("veh.ini", vehicle_ini);
    return 0;
}

static int teardown(void **state)
{
    static const char *const names[] = {"veh.ini", "scene.asc", "scene.csv", "out.csv",
                                        "clean.asc", "noisy.asc", "var.asc", "noisy2.asc"};
    (void)state;
    return leave_scratch(names, sizeof names / sizeof names[0], home, dir);
}

/* fsa-scene NAME OPTS, then fsa-analyze --v-const on it into g_m. */
static void run_scene(const char *name, const char *opts)
{
    char cmd[4096], line[1024], *f[MAX_COLS];
    int col[C_USED], k, j, nf;
    FILE *in;
    snprintf(cmd, sizeof cmd, "'%s' %s %s --asc scene.asc --path scene.csv", scene, name, opts);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "'%s' --terrain scene.asc --path scene.csv --vehicle veh.ini --v-const --out out.csv",
             analyze);
    assert_int_equal(system(cmd), 0);
    in = fopen("out.csv", "r");
    assert_non_null(in);
    assert_non_null(fgets(line, sizeof line, in));
    line[strcspn(line, "\r\n")] = '\0';
    nf = csv_split(line, f, MAX_COLS);
    for (k = 0; k < C_USED; ++k) {
        col[k] = -1;
        for (j = 0; j < nf; ++j) {
            if (strcmp(f[j], used[k]) == 0) {
                col[k] = j;
            }
        }
        assert_true(col[k] >= 0);
    }
    g_m.n = 0;
    while (fgets(line, sizeof line, in) != NULL) {
        line[strcspn(line, "\r\n")] = '\0';
        assert_int_equal(csv_split(line, f, MAX_COLS), nf);
        assert_true(g_m.n < MAX_ROWS);
        for (k = 0; k < C_STATUS; ++k) {
            /* empty fields (rows without geometry) read as NaN */
            g_m.v[g_m.n][k] = f[col[k]][0] == '\0' ? NAN : strtod(f[col[k]], NULL);
        }
        snprintf(g_m.status[g_m.n], sizeof g_m.status[0], "%s", f[col[C_STATUS]]);
        ++g_m.n;
    }
    fclose(in);
    assert_true(g_m.n > 10);
}

static int ok(int i) { return strcmp(g_m.status[i], "ok") == 0; }

static void flat_straight_is_case_1(void **state)
{
    const double ssm = G0 * fmin(MU_X, fmin(A_M / H_M, (L_M - A_M) / H_M));
    int i;
    (void)state;
    run_scene("flat-straight", "");
    for (i = 0; i < g_m.n; ++i) {
        assert_true(ok(i));
        assert_close_rel(g_m.v[i][C_DSM], V_MAX, E2E, 1.0);
        assert_close_rel(g_m.v[i][C_SSM], ssm, E2E, 1.0);
    }
}

static void flat_circle_is_case_2(void **state)
{
    const double rho = 8.0, roll = sqrt(G0 * rho * fmin(MU_Y, T_M / (2.0 * H_M)));
    int i;
    (void)state;
    run_scene("flat-circle", "");
    for (i = g_m.n / 4; i < 3 * g_m.n / 4; ++i) { /* away from the spline's ends */
        assert_true(ok(i));
        assert_close_rel(g_m.v[i][C_DSM_ROLL], roll, E2E, 1.0);
        assert_close_rel(g_m.v[i][C_DSM_PITCH], V_MAX, E2E, 1.0);
        assert_close_rel(g_m.v[i][C_VC_YAW], sqrt(MU_Y * G0 * rho), E2E, 1.0);
    }
}

static void slope_fall_line_is_case_3(void **state)
{
    static const char *const opts[] = {"", "--angle 30", "--angle 40"};
    const double deg[] = {15.0, 30.0, 40.0};
    size_t k;
    int i;
    (void)state;
    for (k = 0; k < sizeof deg / sizeof deg[0]; ++k) {
        double al = deg[k] * M_PI / 180.0;
        double want = tan(al) > MU_X ? 0.0 : G0 * (MU_X * cos(al) - sin(al));
        run_scene("slope-fall-line", opts[k]);
        for (i = 0; i < g_m.n; ++i) {
            assert_true(ok(i));
            assert_close_rel(g_m.v[i][C_SSM], want, E2E, 1.0);
        }
    }
}

static void side_slope_is_case_4(void **state)
{
    /* default 20 deg; and either side of atan(min(mu_y, T/2h)) = 34.99 deg */
    static const char *const opts[] = {"", "--angle 34.6", "--angle 35.4"};
    const int empty[] = {0, 0, 1};
    size_t k;
    int i;
    (void)state;
    for (k = 0; k < sizeof empty / sizeof empty[0]; ++k) {
        run_scene("side-slope", opts[k]);
        for (i = 0; i < g_m.n; ++i) {
            assert_string_equal(g_m.status[i], empty[k] ? "empty_fsa" : "ok");
        }
    }
}

static void crest_is_case_5(void **state)
{
    const double r = 5.0, want = sqrt(G0 * (sqrt(r * r - L_M * L_M / 4.0) + H_M));
    int i, top = 0;
    (void)state;
    run_scene("crest", "");
    for (i = 1; i < g_m.n; ++i) {
        if (fabs(g_m.v[i][C_X]) < fabs(g_m.v[top][C_X])) {
            top = i;
        }
    }
    assert_true(fabs(g_m.v[top][C_X]) < 0.05);
    assert_true(ok(top));
    assert_close_rel(g_m.v[top][C_DSM_PITCH], want, E2E, 1.0);
    assert_close_rel(g_m.v[top][C_DSM_ROLL], want, E2E, 1.0);
    assert_close_rel(g_m.v[top][C_DSM_YAW], V_MAX, E2E, 1.0);
    assert_close_rel(g_m.v[top][C_DSM], want, E2E, 1.0);
}

static void hill_crater_defaults_are_the_bundled_scene(void **state)
{
    const char *repo = getenv("FSA_REPO");
    char cmd[4096];
    (void)state;
    snprintf(cmd, sizeof cmd, "'%s' hill-crater --asc scene.asc --path scene.csv", scene);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "cmp -s scene.asc '%s/data/hill-crater/terrain.asc' && "
             "cmp -s scene.csv '%s/data/hill-crater/path.csv'",
             repo != NULL ? repo : home, repo != NULL ? repo : home);
    assert_int_equal(system(cmd), 0);
}

/* The values of an .asc (after its 6 header lines) into v; their count. */
static int asc_values(const char *name, double *v, int max)
{
    FILE *f = fopen(name, "r");
    char word[64];
    int n = 0, k;
    assert_non_null(f);
    for (k = 0; k < 12; ++k) { /* 6 keys, 6 values */
        assert_int_equal(fscanf(f, "%63s", word), 1);
    }
    while (n < max && fscanf(f, "%lf", &v[n]) == 1) {
        n++;
    }
    fclose(f);
    return n;
}

/* --noise 0 changes nothing; --noise 0.02 adds noise of that standard
 * deviation (sample SD over 28 800 cells within 2 %: 4.8 of its SDs; mean
 * within 4 SE),
 * seeded (the same seed twice: the same file; another seed: another),
 * and --variance writes sigma^2 in every cell. */
static void noise_option_adds_declared_noise(void **state)
{
    static double a[70000], b[70000];
    char cmd[4096];
    double sum = 0.0, sum2 = 0.0, mean, sd;
    int n, k;
    (void)state;
    snprintf(cmd, sizeof cmd, "'%s' road-bump --res 0.05 --asc clean.asc --path scene.csv && "
             "'%s' road-bump --res 0.05 --noise 0 --asc scene.asc --path scene.csv && cmp -s clean.asc scene.asc",
             scene, scene);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "'%s' road-bump --res 0.05 --noise 0.02 --seed 7 --variance var.asc "
             "--asc noisy.asc --path scene.csv && '%s' road-bump --res 0.05 --noise 0.02 --seed 7 "
             "--asc noisy2.asc --path scene.csv && cmp -s noisy.asc noisy2.asc && '%s' road-bump --res 0.05 "
             "--noise 0.02 --seed 8 --asc noisy2.asc --path scene.csv && ! cmp -s noisy.asc noisy2.asc",
             scene, scene, scene);
    assert_int_equal(system(cmd), 0);
    n = asc_values("clean.asc", a, 70000);
    assert_int_equal(asc_values("noisy.asc", b, 70000), n);
    assert_true(n > 25000);
    for (k = 0; k < n; ++k) {
        sum += b[k] - a[k];
        sum2 += (b[k] - a[k]) * (b[k] - a[k]);
    }
    mean = sum / n;
    sd = sqrt(sum2 / n - mean * mean);
    print_message("noise over %d cells: mean %.2e m, SD %.5f m\n", n, mean, sd);
    assert_true(fabs(sd - 0.02) <= 0.02 * 0.02);
    assert_true(fabs(mean) <= 4.0 * 0.02 / sqrt((double)n));
    assert_int_equal(asc_values("var.asc", b, 70000), n);
    for (k = 0; k < n; ++k) {
        assert_true(fabs(b[k] - 4e-4) < 1e-12);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flat_straight_is_case_1),
        cmocka_unit_test(flat_circle_is_case_2),
        cmocka_unit_test(slope_fall_line_is_case_3),
        cmocka_unit_test(side_slope_is_case_4),
        cmocka_unit_test(crest_is_case_5),
        cmocka_unit_test(hill_crater_defaults_are_the_bundled_scene),
        cmocka_unit_test(noise_option_adds_declared_noise),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
