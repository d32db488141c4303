/* fsa-bench: timing and size figures of the fsa core (a benchmark, not a
 * test: nothing here fails the build; targets are printed as PASS/FAIL).
 *
 *   fsa-bench [--json] [--reps N]
 *       per_point_ns      the total FSA's DSM and SSM (fsa_eval_point_total +
 *                         margins, the governor's evaluation) on real path
 *                         points (hill, crest, circle built with the
 *                         spline/pose/difference code); per_point_full_ns:
 *                         fsa_eval_point (3 planes + total, 4 margins)
 *       lp_per_point_ns   the same total DSM and SSM by GLPK simplex
 *                         (3 LPs per point), checked against fsa;
 *                         lp_ratio = lp_per_point_ns / per_point_ns; the
 *                         12 LPs of every plane's and the total's margins
 *                         against per_point_full_ns: lp_full_ratio
 *       exact3d           the exact 3-D model per point, 4 contact and
 *                         friction sets, and its 256-point governor window
 *       window_us         fsa_governor_update for 64, 256, 1024 points
 *       incremental_drive the bundled drive with its plan (FSA_REPO: the
 *                         repository root): kept vs full-recompute update
 *       constraints_vs_toppra  half-planes -> controllable sets, 64/256/1024
 *                         points x 3/24 half-planes, against TOPP-RA's C++
 *       sizeof            every state struct; 512 KiB / 64 KiB budgets
 *   fsa-bench --constraints FILE [--profile F] [--json] [--reps N]
 *       clips + backward pass, and the pass alone, on half-planes from a CSV
 *   fsa-bench --write-cases DIR
 *       the six constraints_vs_toppra problems as such CSV files
 *
 * Built a second time as fsa-bench-small (-DFSA_BENCH_SMALL with the small
 * configuration -DFSA_GOV_MAP_DIM=128 -DFSA_WINDOW_MAX_POINTS=128
 * -DFSA_CELL_INT16 -DFSA_GOV_POLY_VERTS=10, no GLPK): it prints that configuration's sizes and
 * governor timings; fsa-bench runs it from its own directory.
 *
 * Every figure is the median over repeated runs (CLOCK_MONOTONIC); results
 * go to a volatile sink so that nothing timed can be optimised away. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "fsa/fsa.h"
#include "fsa/governor.h"
#include "fsa/model.h"
#include "fsa/path.h"
#include "fsa/planes.h"
#include "fsa/polygon.h"
#include "fsa/reach.h"
#include "fsa/terrain.h"
#include "fsa/internal/window.h"
#include "fsa_constraints_csv.h"
#include "csv_clip.h"

#ifndef FSA_BENCH_SMALL
#include "bench_glpk.h"
#include "drive_replay.h"
#endif

#define DEFAULT_REPS 31
#define MAX_REPS 1001

static volatile double sink;

/* ---- Timing and statistics -------------------------------------------- */

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

typedef struct stats {
    double med, min, p90, p99, max;
} stats;

/* Most samples a figure takes (the drive's steps). */
#define MAX_SAMPLES 4096

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* Nearest-rank percentile q (0..1) of n sorted samples. */
static double rank(const double *s, int n, double q)
{
    int k = (int)ceil(q * n) - 1;
    return s[k < 0 ? 0 : k];
}

/* Median, minimum, 90th and 99th percentiles (nearest rank) and maximum
 * of n samples (at most MAX_SAMPLES). */
static stats stats_of(const double *v, int n)
{
    static double s[MAX_SAMPLES];
    stats r;
    int i;
    n = n > MAX_SAMPLES ? MAX_SAMPLES : n;
    if (n < 1) {
        memset(&r, 0, sizeof r);
        return r;
    }
    for (i = 0; i < n; ++i) {
        s[i] = v[i];
    }
    qsort(s, (size_t)n, sizeof s[0], cmp_double);
    r.min = s[0];
    r.med = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    r.p90 = rank(s, n, 0.9);
    r.p99 = rank(s, n, 0.99);
    r.max = s[n - 1];
    return r;
}

static stats stats_scaled(stats s, double k)
{
    s.med *= k;
    s.min *= k;
    s.p90 *= k;
    s.p99 *= k;
    s.max *= k;
    return s;
}

typedef void (*bench_fn)(void *ctx);

/* Time run(ctx) reps times (1..MAX_REPS), each run on its own clock
 * readings: the stats of the runs' times in ns, each divided by per (the
 * items a run does, e.g. the points it evaluates: ns per item). check(ctx),
 * if not NULL, runs after each run, untimed (deviations from a reference).
 * run keeps its results live through sink. */
static stats time_median(bench_fn run, bench_fn check, void *ctx, int reps, int per)
{
    static double t[MAX_REPS];
    int r;
    reps = reps > MAX_REPS ? MAX_REPS : reps;
    for (r = 0; r < reps; ++r) {
        double t0 = now_ns();
        run(ctx);
        t[r] = (now_ns() - t0) / per;
        if (check != NULL) {
            check(ctx);
        }
    }
    return stats_of(t, reps);
}

static void json_stats(const char *key, stats s, double scale)
{
    printf("\"%s\": {\"median\": %.6g, \"min\": %.6g, \"p90\": %.6g, \"p99\": %.6g, \"max\": %.6g}",
           key, s.med * scale, s.min * scale, s.p90 * scale, s.p99 * scale, s.max * scale);
}

/* A JSON string literal. */
static void json_str(const char *s)
{
    putchar('"');
    for (; *s != '\0'; ++s) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') {
            printf("\\%c", c);
        } else if (c < 0x20) {
            printf("\\u%04x", c);
        } else {
            putchar(c);
        }
    }
    putchar('"');
}

/* ---- The machine -------------------------------------------------------- */

static void cpu_model(char *buf, size_t len)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[512];
    snprintf(buf, len, "unknown");
    if (f == NULL) {
        return;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *colon = strchr(line, ':');
        if (strncmp(line, "model name", 10) == 0 && colon != NULL) {
            char *p = colon + 1;
            size_t n;
            while (*p == ' ' || *p == '\t') {
                ++p;
            }
            n = strcspn(p, "\r\n");
            snprintf(buf, len, "%.*s", (int)n, p);
            break;
        }
    }
    fclose(f);
}

static long n_cpus(void)
{
    return sysconf(_SC_NPROCESSORS_ONLN);
}

/* ---- Sizes ------------------------------------------------------------- */

typedef struct size_row {
    const char *name;
    size_t bytes;
} size_row;

#define SZ(T) { #T, sizeof(T) }
static const size_row SIZES[] = {
    SZ(fsa_terrain), SZ(fsa_vehicle), SZ(fsa_pose), SZ(fsa_path_point), SZ(fsa_spline_knot),
    SZ(fsa_polygon), SZ(fsa_plane_problem), SZ(fsa_point_result), SZ(fsa_window_point),
    SZ(fsa_governor_config), SZ(fsa_governor), SZ(fsa_governor_output), SZ(fsa_track),
};
#define N_SIZES ((int)(sizeof SIZES / sizeof SIZES[0]))

#ifdef FSA_BENCH_SMALL
#define RAM_BUDGET (64u * 1024u)
#define RAM_BUDGET_NAME "64 KiB"
#else
#define RAM_BUDGET (512u * 1024u)
#define RAM_BUDGET_NAME "512 KiB"
#endif

static void print_sizes_text(void)
{
    int i;
    printf("  %-22s %10s\n", "struct", "bytes");
    for (i = 0; i < N_SIZES; ++i) {
        printf("  %-22s %10zu\n", SIZES[i].name, SIZES[i].bytes);
    }
    printf("  config: FSA_GOV_MAP_DIM=%d FSA_WINDOW_MAX_POINTS=%d cell=%s FSA_GOV_POLY_VERTS=%d\n",
           FSA_GOV_MAP_DIM, FSA_WINDOW_MAX_POINTS,
#ifdef FSA_CELL_INT16
           "int16",
#else
           "float",
#endif
           FSA_GOV_POLY_VERTS);
    printf("  sizeof(fsa_governor) = %zu B = %.1f KiB <= %s: %s\n", sizeof(fsa_governor),
           sizeof(fsa_governor) / 1024.0, RAM_BUDGET_NAME,
           sizeof(fsa_governor) <= RAM_BUDGET ? "PASS" : "FAIL");
}

static void print_sizes_json(void)
{
    int i;
    printf("\"sizeof\": {");
    for (i = 0; i < N_SIZES; ++i) {
        printf("%s\"%s\": %zu", i ? ", " : "", SIZES[i].name, SIZES[i].bytes);
    }
    printf("}, \"ram_budget_bytes\": %u, \"fits\": %s", RAM_BUDGET,
           sizeof(fsa_governor) <= RAM_BUDGET ? "true" : "false");
}

/* ---- Synthetic terrain for the governor -------------------------------- */

/* Smooth rolling terrain, m: long waves up to about 0.3 slope. */
static double rolling(double x, double y)
{
    const double two_pi = 6.283185307179586;
    return 1.0 * sin(two_pi * x / 40.0) * cos(two_pi * y / 30.0) +
           0.5 * sin(two_pi * (x + y) / 25.0);
}

#define TILE 64
static float tile_h[TILE * TILE], tile_v[TILE * TILE];
/* Declared tile noise of the governor runs, m (0: exact tiles, no variance),
 * and the time fill_map spent per tile, ns (mean over the map's tiles). */
static double bench_sigma = 0.0, bench_tile_ns = 0.0;

/* A deterministic deviate in [-sqrt 3, sqrt 3] (unit variance) per cell. */
static double cell_noise(int i, int j)
{
    uint32_t h = (uint32_t)i * 2654435761u ^ ((uint32_t)j * 40503u + 0x9E3779B9u);
    h ^= h >> 15;
    h *= 2246822519u;
    h ^= h >> 13;
    return ((double)(h & 0xFFFFFFu) / 16777215.0 - 0.5) * 3.4641016151377544;
}

/* Fill the whole map with tiles on its lattice, stamped `stamp`. */
static int fill_map(fsa_governor *g, int64_t stamp)
{
    int ti, tj, i, j, n_tiles = 0;
    double cell = g->map.cell_m;
    bench_tile_ns = 0.0;
    for (tj = 0; tj < g->map.ny; tj += TILE) {
        for (ti = 0; ti < g->map.nx; ti += TILE) {
            fsa_tile t;
            t.nx = TILE;
            t.ny = TILE;
            t.cell_m = cell;
            t.x0_m = g->map.x0_m + ti * cell;
            t.y0_m = g->map.y0_m + tj * cell;
            t.stamp_us = stamp;
            t.h = tile_h;
            t.var = bench_sigma > 0.0 ? tile_v : NULL;
            for (j = 0; j < TILE; ++j) {
                for (i = 0; i < TILE; ++i) {
                    tile_h[i + TILE * j] = (float)(rolling(t.x0_m + i * cell, t.y0_m + j * cell) +
                                                   bench_sigma * cell_noise(ti + i, tj + j));
                    tile_v[i + TILE * j] = (float)(bench_sigma * bench_sigma);
                }
            }
            {
                double t0 = now_ns();
                if (fsa_governor_ingest(g, &t, NULL) != FSA_OK) {
                    return -1;
                }
                bench_tile_ns += now_ns() - t0;
                n_tiles++;
            }
        }
    }
    bench_tile_ns /= n_tiles > 0 ? n_tiles : 1;
    return 0;
}

/* One window size: the governor timing and what it produced. */
typedef struct window_fig {
    int n;            /* requested points */
    int got;          /* out.n_points of the last update */
    stats us;
    double cap_mps;
    int reason;
    unsigned flags;
    double horizon_m, end_m;
    fsa_status init_status;
    int map_dim, max_points;
    double cell_m, step_m;
} window_fig;

static fsa_governor gov; /* ~450 KiB (default build): static, never on the stack */
/* The vehicle's wheel radius in the governor runs (m; 0: point wheels). */
static double bench_wheel_r = 0.0;

/* One governor update of a bench_window_model run. */
typedef struct window_run {
    fsa_vehicle_state st;
    int64_t now_us;
    fsa_governor_output out;
} window_run;

static void window_update(void *ctx)
{
    window_run *w = (window_run *)ctx;
    (void)fsa_governor_update(&gov, &w->st, w->now_us, &w->out);
    sink += w->out.cap_mps;
}

static int bench_window_model(int n, double step, double cell, int map_dim, int reps,
                              const fsa_vehicle_model *model, window_fig *f)
{
    fsa_governor_config cfg = fsa_governor_config_default();
    window_run w;
    const int64_t now = 1000000;
    int r, as_default = n <= 0; /* n <= 0: fsa_governor_config_default() as it is */
    memset(&w, 0, sizeof w);
    if (!as_default) {
        cfg.max_points = n;
        cfg.step_m = step;
        cfg.horizon_m = (n - 1) * step;
        cfg.map_nx = cfg.map_ny = map_dim;
        cfg.cell_m = cell;
    } else {
        n = (int)floor(cfg.horizon_m / cfg.step_m + 1e-9) + 1;
        n = n > cfg.max_points ? cfg.max_points : n;
    }
    if (model != NULL) {
        cfg.vehicle.model = *model;
    }
    cfg.vehicle.wheel_radius_m = bench_wheel_r;
    f->init_status = fsa_governor_init(&gov, &cfg, 0.0, 0.0);
    f->max_points = cfg.max_points;
    f->map_dim = cfg.map_nx;
    f->cell_m = cfg.cell_m;
    f->step_m = cfg.step_m;
    if (f->init_status != FSA_OK) {
        f->n = n;
        return as_default ? 1 : -1; /* the default configuration may not fit this build */
    }
    if (fill_map(&gov, now) != 0) {
        fprintf(stderr, "fsa-bench: filling the map failed\n");
        return -1;
    }
    /* Along a gentle left arc (curvature 0.1/5 = 0.02 1/m) over the waves. */
    w.st.stamp_us = now;
    w.st.x_m = 0.0;
    w.st.y_m = 0.0;
    w.st.psi_rad = 0.3;
    w.st.speed_mps = 5.0;
    w.st.yaw_rate_rps = 0.1;
    w.now_us = now;
    for (r = 0; r < 3; ++r) {
        window_update(&w);
    }
    f->us = stats_scaled(time_median(window_update, NULL, &w, reps, 1), 1e-3);
    f->n = n;
    f->got = w.out.n_points;
    f->horizon_m = cfg.horizon_m;
    f->end_m = w.out.window_end_s_m;
    f->cap_mps = w.out.cap_mps;
    f->reason = (int)w.out.reason;
    f->flags = w.out.flags;
    return 0;
}

/* The governor with the vehicle's default (quasi-3D) model. */
static int bench_window(int n, double step, double cell, int map_dim, int reps, window_fig *f)
{
    return bench_window_model(n, step, cell, map_dim, reps, NULL, f);
}

static void print_window_text(const window_fig *f, int nf, double step, double cell, int map_dim)
{
    int i;
    printf("  set-up: map %dx%d cells of %.2f m (%.0f m square), step %.3f m, horizon (N-1)*step,\n"
           "         arc of curvature 0.02 1/m over rolling terrain, v = 5 m/s\n",
           map_dim, map_dim, cell, map_dim * cell, step);
    printf("  %6s %6s %10s %10s %10s %8s %s\n", "N", "got", "median_us", "min_us", "p90_us",
           "cap_m/s", "reason/flags");
    for (i = 0; i < nf; ++i) {
        printf("  %6d %6d %10.1f %10.1f %10.1f %8.3f %d/0x%x%s\n", f[i].n, f[i].got, f[i].us.med,
               f[i].us.min, f[i].us.p90, f[i].cap_mps, f[i].reason, f[i].flags,
               f[i].got == f[i].n ? "" : "  (WINDOW SHORTER THAN REQUESTED)");
    }
}

static void print_window_json(const window_fig *f, int nf)
{
    int i;
    printf("\"window_us\": {");
    for (i = 0; i < nf; ++i) {
        printf("%s\"%d\": %.6g", i ? ", " : "", f[i].n, f[i].us.med);
    }
    printf("}, \"window_detail\": {");
    for (i = 0; i < nf; ++i) {
        printf("%s\"%d\": {\"points\": %d, ", i ? ", " : "", f[i].n, f[i].got);
        json_stats("us", f[i].us, 1.0);
        printf(", \"cap_mps\": %.6g}", f[i].cap_mps);
    }
    printf("}");
}

/* The governor as fsa_governor_config_default() sets it up. */
static void print_default_text(const window_fig *d)
{
    if (d->init_status != FSA_OK) {
        printf("  fsa_governor_config_default(): rejected by this build (%s): its map_nx %d and\n"
               "    max_points %d exceed FSA_GOV_MAP_DIM %d / FSA_WINDOW_MAX_POINTS %d\n",
               fsa_status_str(d->init_status), d->map_dim, d->max_points, FSA_GOV_MAP_DIM,
               FSA_WINDOW_MAX_POINTS);
        return;
    }
    printf("  fsa_governor_config_default() (map %dx%d of %.2f m, step %.2f m, horizon %.0f m):\n"
           "    %d points asked, %d kept (window ends at s = %.2f m), median %.1f us (min %.1f, p90 %.1f),\n"
           "    cap %.3f m/s, reason %d, flags 0x%x%s\n",
           d->map_dim, d->map_dim, d->cell_m, d->step_m, d->horizon_m, d->n, d->got, d->end_m, d->us.med,
           d->us.min, d->us.p90, d->cap_mps, d->reason, d->flags,
           d->got < d->n ? "  (TRUNCATED: the horizon does not fit in the map)" : "");
}

static void print_default_json(const window_fig *d)
{
    if (d->init_status != FSA_OK) {
        printf("\"window_default\": {\"init\": \"%s\"}", fsa_status_str(d->init_status));
        return;
    }
    printf("\"window_default\": {\"points_asked\": %d, \"points\": %d, \"end_m\": %.6g, \"cap_mps\": %.6g, "
           "\"flags\": %u, ",
           d->n, d->got, d->end_m, d->cap_mps, d->flags);
    json_stats("us", d->us, 1.0);
    printf("}");
}

/* ---- --constraints: half-planes -> controllable sets -------------------- */

/* The figures of one half-plane problem. */
typedef struct csv_figs {
    stats pass;           /* the backward pass alone (fsa_reach_profile), ns */
    stats clip_pass;      /* half-planes -> polygons (clips) -> pass, ns */
    stats clip;           /* the polygons alone (csv_build: fsa_polygon_from_rows), ns */
    stats clip_base;      /* the same polygons clipped row by row (csv_build_clips), ns */
    stats rows_pass;      /* half-planes -> sets straight from the rows (csv_pass_rows), ns;
                             all 0 when a point has too many rows for it (rows_ok 0) */
    int rows_ok;
    double set_diff;      /* largest |K - K_base| / (1 + |K|) over both ends, every point */
    double rows_diff;     /* the same for the rows route's sets against the polygons' */
    int kept;
    double cap;           /* sqrt(K_0.hi) */
} csv_figs;

/* The largest difference of two runs' sets, relative to 1 + |K|, or 1e300
 * when one has a set the other has not. */
static double sets_diff(const fsa_interval *K, int kept, const fsa_interval *K2, int kept2)
{
    double worst = 0.0;
    int k;
    if (kept != kept2) {
        return 1e300;
    }
    for (k = 0; k < kept; ++k) {
        double lo = fabs(K[k].lo - K2[k].lo) / (1.0 + fabs(K[k].lo));
        double hi = fabs(K[k].hi - K2[k].hi) / (1.0 + fabs(K[k].hi));
        worst = lo > worst ? lo : worst;
        worst = hi > worst ? hi : worst;
    }
    return worst;
}

/* The sets of the polygons in w four ways: the pass over arrays, the
 * callbacks' pass (the governor's; bit for bit the same, checked), over
 * the baseline's polygons base (within CSV_EPS: f->set_diff) and straight
 * from the rows (f->rows_diff; f->rows_ok 0 where a point has more rows
 * than csv_pass_rows takes). 0, or 1 with a message. */
static int csv_check(const csv_window *w, const csv_window *base, fsa_interval *K, csv_figs *f)
{
    int n = w->c->n_points, kept2 = -1, kept3 = -1, kept4 = -1, same;
    fsa_interval *K2 = malloc((size_t)n * sizeof *K2), *K3 = malloc((size_t)n * sizeof *K3);
    if (K2 == NULL || K3 == NULL) {
        fprintf(stderr, "fsa-bench: out of memory\n");
        free(K2);
        free(K3);
        return 1;
    }
    (void)csv_pass_callbacks(w, K2, &kept2);
    (void)csv_pass(w, K, &f->kept);
    (void)csv_pass(base, K3, &kept3);
    same = kept2 == f->kept && memcmp(K, K2, (size_t)n * sizeof *K) == 0;
    f->set_diff = sets_diff(K, f->kept, K3, kept3);
    f->rows_ok = csv_pass_rows(w->c, K3, &kept4) == FSA_OK;
    f->rows_diff = f->rows_ok ? sets_diff(K, f->kept, K3, kept4) : 0.0;
    free(K2);
    free(K3);
    if (!same) {
        fprintf(stderr, "fsa-bench: fsa_reach_profile_arrays and fsa_reach_profile disagree\n");
        return 1;
    }
    if (!(f->set_diff <= 1e-6)) {
        fprintf(stderr, "fsa-bench: the envelopes' sets and the clips' differ by %g (relative)\n",
                f->set_diff);
        return 1;
    }
    if (!(f->rows_diff <= 1e-6)) {
        fprintf(stderr, "fsa-bench: the sets from the rows and the polygons' differ by %g "
                        "(relative)\n", f->rows_diff);
        return 1;
    }
    return 0;
}

/* Time the problem c (polygons into poly, sets into K): the pass alone,
 * the polygons + pass, the polygons alone, and the baseline's polygons
 * (csv_build_clips) alone, in turn each repetition. 0; -1 - k when point
 * k's polygon overflows; 1 (message printed) when memory runs out or a
 * check of csv_check fails. */
static int csv_time(const fsa_constraints *c, fsa_polygon *poly, fsa_interval *K, int reps,
                    csv_figs *f)
{
    static double t[5][MAX_REPS];
    csv_window w, base;
    fsa_polygon *poly_base = malloc((size_t)c->n_points * sizeof *poly_base);
    int r, rc;
    if (poly_base == NULL) {
        fprintf(stderr, "fsa-bench: out of memory\n");
        return 1;
    }
    csv_window_init(&w, c, poly);
    csv_window_init(&base, c, poly_base);
    rc = csv_build(&w);
    rc = rc != 0 ? rc : csv_build_clips(&base);
    rc = rc != 0 ? rc : csv_check(&w, &base, K, f);
    for (r = 0; r < reps && rc == 0; ++r) {
        double t0 = now_ns(), t1, t2, t3, t4, t5;
        (void)csv_pass(&w, K, &f->kept);
        t1 = now_ns();
        (void)csv_build(&w);
        t2 = now_ns();
        (void)csv_pass(&w, K, &f->kept);
        t3 = now_ns();
        (void)csv_build_clips(&base);
        t4 = now_ns();
        if (f->rows_ok) {
            int kept_rows;
            (void)csv_pass_rows(c, K, &kept_rows);
        }
        t5 = now_ns();
        t[0][r] = t1 - t0;
        t[1][r] = t3 - t1;
        t[2][r] = t2 - t1;
        t[3][r] = t4 - t3;
        t[4][r] = t5 - t4;
        sink += K[0].hi + poly_base[0].u[0];
    }
    free(poly_base);
    if (rc != 0) {
        return rc;
    }
    f->pass = stats_of(t[0], reps);
    f->clip_pass = stats_of(t[1], reps);
    f->clip = stats_of(t[2], reps);
    f->clip_base = stats_of(t[3], reps);
    f->rows_pass = stats_of(t[4], reps);
    f->cap = K[0].lo <= K[0].hi && K[0].hi > 0.0 ? sqrt(K[0].hi) : 0.0;
    return 0;
}

static int run_constraints(const char *file, const char *profile, int json, int reps)
{
    fsa_constraints c;
    fsa_file_error err;
    fsa_polygon *poly;
    fsa_interval *K;
    csv_figs f;
    int k, rc;
    fsa_file_status fs;
    memset(&err, 0, sizeof err);
    fs = fsa_read_constraints_csv(file, &c, &err);
    if (fs != FSA_FILE_OK) {
        if (err.line > 0) {
            fprintf(stderr, "fsa-bench: %s:%d: %s\n", err.file, err.line, err.msg);
        } else {
            fprintf(stderr, "fsa-bench: %s: %s\n", err.file, err.msg);
        }
        return 2;
    }
    poly = malloc((size_t)c.n_points * sizeof *poly);
    K = malloc((size_t)c.n_points * sizeof *K);
    if (poly == NULL || K == NULL) {
        fprintf(stderr, "fsa-bench: out of memory\n");
        free(poly);
        free(K);
        fsa_constraints_free(&c);
        return 1;
    }
    memset(&f, 0, sizeof f);
    rc = csv_time(&c, poly, K, reps, &f);
    if (rc > 0) {
        free(poly);
        free(K);
        fsa_constraints_free(&c);
        return 1;
    }
    if (rc != 0) {
        fprintf(stderr, "fsa-bench: %s: point k = %d: the polygon would exceed FSA_POLY_MAX_VERTS "
                        "vertices\n", file, -1 - rc);
        free(poly);
        free(K);
        fsa_constraints_free(&c);
        return 2;
    }
    if (json) {
        printf("{\"file\": ");
        json_str(file);
        printf(", \"points\": %d, \"halfplanes\": %d, \"box\": {\"sdd_abs_max\": %g, "
               "\"x_max\": %g}, \"x_end\": 0, \"cap_mps\": %.12g, \"kept\": %d, ",
               c.n_points, c.n_rows, CSV_BOX_U, CSV_BOX_X, f.cap, f.kept);
        json_stats("pass_us", f.pass, 1e-3);
        printf(", ");
        json_stats("clip_pass_us", f.clip_pass, 1e-3);
        printf(", ");
        if (f.rows_ok) {
            json_stats("rows_pass_us", f.rows_pass, 1e-3);
        } else {
            printf("\"rows_pass_us\": null");
        }
        printf(", \"clip_ns_per_halfplane\": %.6g, \"clip_baseline_ns_per_halfplane\": %.6g, "
               "\"clip_speedup\": %.6g, \"sets_vs_baseline\": %.3g, \"sets_rows_vs_polygons\": "
               "%.3g}\n",
               f.clip.med / c.n_rows, f.clip_base.med / c.n_rows, f.clip_base.med / f.clip.med,
               f.set_diff, f.rows_diff);
    } else {
        printf("constraints: %s: %d points (s %.6g .. %.6g m), %d half-planes\n", file, c.n_points,
               c.s[0], c.s[c.n_points - 1], c.n_rows);
        printf("  each Omega_k = box |sdd| <= %g, 0 <= sd^2 <= %g clipped by its half-planes; x_end = 0\n",
               CSV_BOX_U, CSV_BOX_X);
        printf("  cap at s=0: %.9f m/s   (K_0 = [%.9g, %.9g])%s\n", f.cap, K[0].lo, K[0].hi,
               f.cap >= sqrt(CSV_BOX_X) * (1.0 - 1e-9) ? "  (only the box bounds it)" : "");
        if (f.kept < c.n_points) {
            printf("  impassable at k = %d (s = %.6g m): window kept %d points\n", f.kept, c.s[f.kept],
                   f.kept);
        }
        printf("  over %d runs, us         median      p99      max\n", reps);
        printf("  clip + backward pass   %9.2f %8.2f %8.2f   (half-planes -> controllable sets)\n",
               f.clip_pass.med * 1e-3, f.clip_pass.p99 * 1e-3, f.clip_pass.max * 1e-3);
        printf("  backward pass alone    %9.2f %8.2f %8.2f   (fsa_reach_profile, %.1f ns/point)\n",
               f.pass.med * 1e-3, f.pass.p99 * 1e-3, f.pass.max * 1e-3, f.pass.med / c.n_points);
        if (f.rows_ok) {
            printf("  sets from the rows     %9.2f %8.2f %8.2f   (fsa_reach_profile_rows: no polygon)\n",
                   f.rows_pass.med * 1e-3, f.rows_pass.p99 * 1e-3, f.rows_pass.max * 1e-3);
        } else {
            printf("  sets from the rows     (a point has more than %d rows: not taken)\n",
                   FSA_POLY_ROWS_MAX - 2);
        }
        printf("  polygons: %.1f ns per half-plane (fsa_polygon_from_rows), against %.1f clipped\n"
               "    row by row (fsa_halfplane_make + fsa_polygon_clip_all, the baseline): %.2fx;\n"
               "    the two routes' sets differ by at most %.2g (relative); the rows' sets and\n"
               "    the polygons' by %.2g\n",
               f.clip.med / c.n_rows, f.clip_base.med / c.n_rows, f.clip_base.med / f.clip.med,
               f.set_diff, f.rows_diff);
    }
    if (profile != NULL) {
        FILE *pf = fopen(profile, "w");
        if (pf == NULL) {
            fprintf(stderr, "fsa-bench: %s: %s\n", profile, strerror(errno));
            return 1;
        }
        fprintf(pf, "k,s,cap\n");
        for (k = 0; k < c.n_points; ++k) {
            double cap = K[k].lo <= K[k].hi && K[k].hi > 0.0 ? sqrt(K[k].hi) : 0.0;
            fprintf(pf, "%d,%.9g,%.9g\n", k, c.s[k], cap);
        }
        if (fclose(pf) != 0) {
            fprintf(stderr, "fsa-bench: %s: write error\n", profile);
            return 1;
        }
        if (!json) {
            printf("  profile written to %s\n", profile);
        }
    }
    free(K);
    free(poly);
    fsa_constraints_free(&c);
    return 0;
}

/* ---- Per point: fsa_eval_point, and the GLPK baseline ------------------- */

#ifndef FSA_BENCH_SMALL

#define SC_N 200          /* scene heightmap: 200 x 200 cells of 0.1 m */
#define SC_CELL 0.1
#define SC_X0 (-10.0)
#define MAX_PTS 1024

static fsa_cell sc_cells[SC_N * SC_N];
static fsa_terrain sc_terrain; /* the per-point scene's heightmap */
static fsa_path_point pts[MAX_PTS];

/* A Gaussian hill (1.2 m, sigma 2.5 m) with a faint ripple. */
static double hill(double x, double y)
{
    return 1.2 * exp(-(x * x + y * y) / (2.0 * 2.5 * 2.5)) + 0.05 * sin(0.7 * x) * cos(0.5 * y);
}

/* Sample one path (vertices xy) over the terrain; append its valid points. */
static int add_path(const fsa_terrain *t, const fsa_vehicle *v, const double *xy, int nv, int *n)
{
    fsa_spline sp;
    fsa_spline_knot knots[64];
    fsa_path_point tmp[MAX_PTS];
    int m, i;
    if (fsa_spline_fit(&sp, knots, 64, xy, nv) != FSA_OK ||
        fsa_path_sample(&sp, 0.1, tmp, MAX_PTS, &m) != FSA_OK ||
        fsa_path_solve_poses(t, v, tmp, m, NULL) != FSA_OK || fsa_path_differentiate(tmp, m) != FSA_OK) {
        return -1;
    }
    for (i = 0; i < m && *n < MAX_PTS; ++i) {
        if (tmp[i].status == FSA_OK) {
            pts[(*n)++] = tmp[i];
        }
    }
    return 0;
}

/* The scene: a straight line over the crest of the hill and a 300-degree
 * circle of radius 4 m around its shoulder. */
static int build_scene(const fsa_vehicle *v, int *n)
{
    fsa_terrain *t = &sc_terrain;
    double line[2 * 9], circ[2 * 16];
    int i, j;
    if (fsa_terrain_init(t, sc_cells, SC_N * SC_N, SC_N, SC_N, SC_CELL, SC_X0, SC_X0) != FSA_OK) {
        return -1;
    }
    for (j = 0; j < SC_N; ++j) {
        for (i = 0; i < SC_N; ++i) {
            (void)fsa_terrain_set(t, i, j, hill(SC_X0 + i * SC_CELL, SC_X0 + j * SC_CELL));
        }
    }
    for (i = 0; i < 9; ++i) {
        line[2 * i] = -8.0 + 2.0 * i;
        line[2 * i + 1] = 0.3;
    }
    for (i = 0; i < 16; ++i) {
        double th = (100.0 + 300.0 * i / 15.0) * 3.141592653589793 / 180.0;
        circ[2 * i] = 2.0 + 4.0 * cos(th);
        circ[2 * i + 1] = 4.0 * sin(th);
    }
    *n = 0;
    if (add_path(t, v, line, 9, n) != 0 || add_path(t, v, circ, 16, n) != 0) {
        return -1;
    }
    return 0;
}

/* The total FSA alone, as the governor computes it: fsa_eval_point_total
 * (no per-plane polygons or margins). */
static fsa_margins total_only(const fsa_vehicle *v, const fsa_path_point *pt, const fsa_options *opt)
{
    fsa_polygon poly;
    if (fsa_eval_point_total(v, pt, opt, &poly, NULL) != FSA_OK) {
        poly.n = 0;
    }
    return fsa_margins_of(&poly, opt->sdd_box_mps2, 1);
}

static double rel_dev(double a, double b)
{
    double den;
    if (isinf(a) || isinf(b)) {
        return isinf(a) && isinf(b) ? 0.0 : INFINITY;
    }
    den = fabs(a) > fabs(b) ? fabs(a) : fabs(b);
    return den < 1e-9 ? fabs(a - b) : fabs(a - b) / den;
}

/* max that lets NaN through (a NaN deviation must show). */
static double max_dev(double m, double d)
{
    return !(d <= m) ? d : m;
}

enum { LP_TOTAL = 0, LP_REUSE = 1, LP_FULL = 2, LP_MODES = 3 };

typedef struct point_figs {
    int n_pts;
    int n_limited;          /* points with DSM < v_max */
    int n_empty;
    double dsm_min, dsm_max, ssm_min, ssm_max;
    stats fsa_ns, total_only_ns, lp_ns[LP_MODES];
    double dev_dsm, dev_ssm;             /* LP totals vs res.m, every mode */
    double dev_plane_dsm, dev_plane_ssm; /* LP per plane vs res.plane[p].m */
    double dev_total_only;               /* total_only() vs res.m */
    int lp_errors;
    double mean_hp[FSA_PLANES];          /* half-planes per plane, mean */
    double mean_verts;                   /* vertices of the total FSA, mean */
} point_figs;

/* Per point: the core's results (fsa_*: the reference) and a run's. */
typedef struct points_data {
    double fsa_dsm[MAX_PTS], fsa_ssm[MAX_PTS], fsa_pdsm[MAX_PTS][FSA_PLANES],
        fsa_pssm[MAX_PTS][FSA_PLANES];
    double dsm[MAX_PTS], ssm[MAX_PTS], pdsm[MAX_PTS][FSA_PLANES], pssm[MAX_PTS][FSA_PLANES];
} points_data;

/* What bench_points' timed runs share: the scene's n points, their data,
 * the GLPK mode, the figures. */
typedef struct points_run {
    fsa_vehicle v;
    fsa_options opt;
    int n, mode;
    glp_smcp parm;
    glp_prob *shared;
    point_figs *f;
    points_data *d;
} points_run;

/* fsa_eval_point over the scene. */
static void points_eval(void *ctx)
{
    const points_run *w = (const points_run *)ctx;
    double acc = 0.0;
    int i;
    for (i = 0; i < w->n; ++i) {
        fsa_point_result res;
        (void)fsa_eval_point(&w->v, &pts[i], &w->opt, &res);
        acc += res.m.dsm_mps + res.m.ssm_mps2;
    }
    sink += acc;
}

/* The total alone, from public pieces, over the scene. */
static void points_total_only(void *ctx)
{
    points_run *w = (points_run *)ctx;
    double acc = 0.0;
    int i;
    for (i = 0; i < w->n; ++i) {
        fsa_margins m = total_only(&w->v, &pts[i], &w->opt);
        acc += m.dsm_mps + m.ssm_mps2;
        w->d->dsm[i] = m.dsm_mps;
        w->d->ssm[i] = m.ssm_mps2;
    }
    sink += acc;
}

static void points_total_only_dev(void *ctx)
{
    points_run *w = (points_run *)ctx;
    int i;
    for (i = 0; i < w->n; ++i) {
        w->f->dev_total_only = max_dev(w->f->dev_total_only, rel_dev(w->d->dsm[i], w->d->fsa_dsm[i]));
        w->f->dev_total_only = max_dev(w->f->dev_total_only, rel_dev(w->d->ssm[i], w->d->fsa_ssm[i]));
    }
}

/* GLPK in mode w->mode (LP_TOTAL, LP_REUSE, LP_FULL) over the scene. */
static void points_glpk(void *ctx)
{
    points_run *w = (points_run *)ctx;
    double acc = 0.0, box = w->opt.sdd_box_mps2;
    int i, p;
    for (i = 0; i < w->n; ++i) {
        fsa_plane_problem pp[FSA_PLANES];
        int rc = build_planes(&w->v, &pts[i], pp);
        if (rc == 0 && w->mode == LP_REUSE) {
            /* One problem object for every point: this point's
             * coefficients replace the last one's; the last optimal
             * basis is the warm start. */
            lp_data d;
            lp_build(&w->v, pp, box, MASK_ALL, &d);
            lp_load(w->shared, &d);
            rc = lp_margins(w->shared, &w->parm, box, &w->d->dsm[i], &w->d->ssm[i]);
        } else if (rc == 0) {
            rc = lp_fresh(&w->v, pp, box, MASK_ALL, &w->parm, &w->d->dsm[i], &w->d->ssm[i]);
            for (p = 0; w->mode == LP_FULL && rc >= 0 && p < FSA_PLANES; ++p) {
                rc = lp_fresh(&w->v, pp, box, 1u << p, &w->parm, &w->d->pdsm[i][p], &w->d->pssm[i][p]);
                acc += w->d->pdsm[i][p];
            }
        }
        if (rc < 0) {
            w->f->lp_errors++;
            w->d->dsm[i] = w->d->ssm[i] = NAN;
        }
        acc += w->d->dsm[i] + w->d->ssm[i];
    }
    sink += acc;
}

static void points_glpk_dev(void *ctx)
{
    points_run *w = (points_run *)ctx;
    point_figs *f = w->f;
    int i, p;
    for (i = 0; i < w->n; ++i) {
        f->dev_dsm = max_dev(f->dev_dsm, rel_dev(w->d->dsm[i], w->d->fsa_dsm[i]));
        f->dev_ssm = max_dev(f->dev_ssm, rel_dev(w->d->ssm[i], w->d->fsa_ssm[i]));
        for (p = 0; w->mode == LP_FULL && p < FSA_PLANES; ++p) {
            f->dev_plane_dsm = max_dev(f->dev_plane_dsm, rel_dev(w->d->pdsm[i][p], w->d->fsa_pdsm[i][p]));
            f->dev_plane_ssm = max_dev(f->dev_plane_ssm, rel_dev(w->d->pssm[i][p], w->d->fsa_pssm[i][p]));
        }
    }
}

static int bench_points(int reps, point_figs *f)
{
    static points_data d; /* 128 KiB: static, never on the stack */
    points_run w;
    int n, i, p;
    memset(&w, 0, sizeof w);
    w.d = &d;
    w.v = fsa_vehicle_default();
    w.opt = fsa_options_default();
    w.f = f;
    if (build_scene(&w.v, &n) != 0 || n < 10) {
        fprintf(stderr, "fsa-bench: could not build the per-point scene\n");
        return -1;
    }
    memset(f, 0, sizeof *f);
    f->n_pts = n;
    w.n = n;
    f->dsm_min = f->ssm_min = INFINITY;
    f->dsm_max = f->ssm_max = -INFINITY;
    for (i = 0; i < n; ++i) {
        fsa_point_result res;
        if (fsa_eval_point(&w.v, &pts[i], &w.opt, &res) != FSA_OK) {
            fprintf(stderr, "fsa-bench: point %d: fsa_eval_point failed\n", i);
            return -1;
        }
        w.d->fsa_dsm[i] = res.m.dsm_mps;
        w.d->fsa_ssm[i] = res.m.ssm_mps2;
        for (p = 0; p < FSA_PLANES; ++p) {
            w.d->fsa_pdsm[i][p] = res.plane[p].m.dsm_mps;
            w.d->fsa_pssm[i][p] = res.plane[p].m.ssm_mps2;
            f->mean_hp[p] += (double)res.plane[p].n_hp / n;
        }
        f->mean_verts += (double)res.total.n / n;
        f->n_limited += res.m.dsm_mps < w.v.v_max_mps * (1.0 - 1e-9);
        f->n_empty += res.m.empty;
        f->dsm_min = fmin(f->dsm_min, res.m.dsm_mps);
        f->dsm_max = fmax(f->dsm_max, res.m.dsm_mps);
        f->ssm_min = fmin(f->ssm_min, res.m.ssm_mps2);
        f->ssm_max = fmax(f->ssm_max, res.m.ssm_mps2);
    }
    f->fsa_ns = time_median(points_eval, NULL, &w, reps, n);
    f->total_only_ns = time_median(points_total_only, points_total_only_dev, &w, reps, n);
    /* GLPK */
    glp_init_smcp(&w.parm);
    w.parm.msg_lev = GLP_MSG_OFF;
    w.parm.presolve = GLP_OFF;
    glp_term_out(GLP_OFF);
    w.shared = glp_create_prob();
    glp_add_rows(w.shared, LP_MAX_ROWS);
    glp_add_cols(w.shared, LP_MAX_COLS);
    for (w.mode = 0; w.mode < LP_MODES; ++w.mode) {
        f->lp_ns[w.mode] = time_median(points_glpk, points_glpk_dev, &w, reps, n);
    }
    glp_delete_prob(w.shared);
    return 0;
}

/* ---- Half-planes -> controllable sets, against TOPP-RA ------------------ */

/* TOPP-RA's C++ library (Seidel LPs), its backward pass on the same kind
 * of raw half-plane problems, as issue 13 measured it on ANOTHER MACHINE
 * (an Intel Xeon, an earlier session): us for 64, 256, 1024 points at 3 and
 * at 24 half-planes a point. TOPP-RA is not built here, so by default the
 * ratio is one of machines and sessions, not of one run; --toppra-json
 * takes the medians toppra_peer measured instead (make bench-toppra: this
 * machine, on these very rows; its own ratios are the same-process ones). */
static const int TOPPRA_POINTS[3] = {64, 256, 1024};
static const int TOPPRA_HP[2] = {3, 24};
static const double TOPPRA_US_ISSUE13[2][3] = {{9.4, 39.0, 162.0}, {31.0, 241.0, 1040.0}};

typedef struct toppra_fig {
    int points, hp_per_point;
    csv_figs f;
    double toppra_us;     /* TOPP-RA's backward pass, us (toppra_peers's or issue 13's) */
    double ratio;         /* TOPP-RA us / the rows route's median (csv_pass_rows) */
    double ratio_clip;    /* TOPP-RA us / polygons + pass median */
} toppra_fig;

/* Where the TOPP-RA figures come from: issue 13's (NULL) or a toppra_peer
 * JSON file. */
typedef struct toppra_peer {
    const char *file;
    double us[2][3];      /* toppra_pass_us medians, [hp 3, 24][64, 256, 1024 points] */
} toppra_peer;

/* The six toppra_pass_us medians of toppra_peer's JSON (tools/bench/
 * toppra_peer.cpp writes one case a line: "case": "toppra-<n>x<h>", ...
 * "toppra_pass_us": {"median": X, ...}). 0, or -1 with a message. */
static int read_toppra_peer(const char *file, toppra_peer *p)
{
    static char buf[1 << 16];
    FILE *f = fopen(file, "r");
    size_t len;
    int i;
    if (f == NULL) {
        fprintf(stderr, "fsa-bench: %s: %s\n", file, strerror(errno));
        return -1;
    }
    len = fread(buf, 1, sizeof buf - 1, f);
    buf[len] = '\0';
    fclose(f);
    p->file = file;
    for (i = 0; i < 6; ++i) {
        char key[64];
        const char *at, *m;
        char *end;
        double us;
        (void)snprintf(key, sizeof key, "\"case\": \"toppra-%dx%d\"", TOPPRA_POINTS[i % 3],
                       TOPPRA_HP[i / 3]);
        at = strstr(buf, key);
        m = at != NULL ? strstr(at, "\"toppra_pass_us\": {\"median\": ") : NULL;
        us = m != NULL ? strtod(m + strlen("\"toppra_pass_us\": {\"median\": "), &end) : -1.0;
        if (m == NULL || !(us > 0.0 && us < 1e9)) {
            fprintf(stderr, "fsa-bench: %s: no toppra_pass_us median for %d points x %d "
                            "half-planes (a JSON of make bench-toppra wanted)\n",
                    file, TOPPRA_POINTS[i % 3], TOPPRA_HP[i / 3]);
            return -1;
        }
        p->us[i / 3][i % 3] = us;
    }
    return 0;
}

/* Problem of n points at h half-planes a point, grid 0.1 m. h = 24: the
 * governor's own rows -- the three planes' half-planes of the per-point
 * scene's path points (fsa_plane_halfplanes), the next points' taken on
 * where one has fewer than 24; h = 3: sdd <= A, -sdd <= D, sd^2 <= V(s)^2
 * with a slow zone (the closed form of tools/bench/constraints-example.csv).
 * Returns 0 or -1. */
static int toppra_problem(int n, int h, int n_pts, fsa_constraints *c)
{
    const fsa_vehicle v = fsa_vehicle_default();
    int k, q = 0;
    c->n_points = n;
    c->n_rows = n * h;
    c->s = malloc((size_t)n * sizeof *c->s);
    c->first = malloc((size_t)(n + 1) * sizeof *c->first);
    c->abc = malloc((size_t)n * (size_t)h * 3 * sizeof *c->abc);
    if (c->s == NULL || c->first == NULL || c->abc == NULL) {
        return -1;
    }
    for (k = 0; k < n; ++k) {
        double *row = &c->abc[3 * h * k];
        int m = 0;
        c->s[k] = 0.1 * k;
        c->first[k] = h * k;
        if (h == 3) {
            double s = c->s[k], vb = s > 0.4 * n * 0.1 && s < 0.6 * n * 0.1 ? 3.0 : 8.0;
            row[0] = 1.0; row[1] = 0.0; row[2] = -1.5;
            row[3] = -1.0; row[4] = 0.0; row[5] = -2.0;
            row[6] = 0.0; row[7] = 1.0; row[8] = -vb * vb;
            continue;
        }
        while (m < h) {
            const fsa_path_point *pt = &pts[q++ % n_pts];
            int p;
            for (p = 0; p < FSA_PLANES && m < h; ++p) {
                fsa_plane_problem pp;
                fsa_halfplane hp[FSA_PLANE_MAX_HP];
                int nh = 0, inf = 0, i;
                if (fsa_plane_build(&v, pt, (fsa_plane_id)p, &pp) != FSA_OK ||
                    fsa_plane_halfplanes(&pp, p, hp, &nh, &inf) != FSA_OK) {
                    continue;
                }
                for (i = 0; i < nh && m < h; ++i, ++m) {
                    row[3 * m] = hp[i].a;
                    row[3 * m + 1] = hp[i].b;
                    row[3 * m + 2] = hp[i].c;
                }
            }
        }
    }
    c->first[n] = n * h;
    return 0;
}

/* All six cases; 0 or -1. */
static int bench_toppra(int n_pts, int reps, const toppra_peer *peer, toppra_fig out[6])
{
    int a, b;
    for (a = 0; a < 2; ++a) {
        for (b = 0; b < 3; ++b) {
            toppra_fig *t = &out[3 * a + b];
            fsa_constraints c;
            fsa_polygon *poly = malloc((size_t)TOPPRA_POINTS[b] * sizeof *poly);
            fsa_interval *K = malloc((size_t)TOPPRA_POINTS[b] * sizeof *K);
            int rc;
            memset(&c, 0, sizeof c);
            memset(&t->f, 0, sizeof t->f);
            rc = poly != NULL && K != NULL &&
                         toppra_problem(TOPPRA_POINTS[b], TOPPRA_HP[a], n_pts, &c) == 0
                     ? csv_time(&c, poly, K, reps, &t->f)
                     : -1;
            t->points = TOPPRA_POINTS[b];
            t->hp_per_point = TOPPRA_HP[a];
            t->toppra_us = peer->file != NULL ? peer->us[a][b] : TOPPRA_US_ISSUE13[a][b];
            t->ratio = t->toppra_us / (t->f.rows_pass.med * 1e-3);
            t->ratio_clip = t->toppra_us / (t->f.clip_pass.med * 1e-3);
            free(poly);
            free(K);
            fsa_constraints_free(&c);
            if (rc != 0) {
                fprintf(stderr, "fsa-bench: the TOPP-RA comparison problems failed\n");
                return -1;
            }
        }
    }
    return 0;
}

/* Write the six problems as the CSV files --constraints reads (DIR/
 * toppra-<points>x<hp>.csv, %.17g: read back bit for bit), so that another
 * solver (TOPP-RA) and `fsa-bench --constraints` time the same rows. 0 or
 * -1 (message printed). */
static int write_toppra_cases(const char *dir, int n_pts)
{
    int a, b;
    for (a = 0; a < 2; ++a) {
        for (b = 0; b < 3; ++b) {
            fsa_constraints c;
            char name[4096];
            FILE *f;
            int k, r, ok;
            memset(&c, 0, sizeof c);
            (void)snprintf(name, sizeof name, "%s/toppra-%dx%d.csv", dir, TOPPRA_POINTS[b],
                           TOPPRA_HP[a]);
            if (toppra_problem(TOPPRA_POINTS[b], TOPPRA_HP[a], n_pts, &c) != 0) {
                fsa_constraints_free(&c);
                fprintf(stderr, "fsa-bench: out of memory\n");
                return -1;
            }
            f = fopen(name, "w");
            ok = f != NULL;
            if (ok) {
                fprintf(f, "# fsa-bench's TOPP-RA case: %d points x %d half-planes "
                           "a*sdd + b*sd^2 + c <= 0\nk,s,a,b,c\n",
                        TOPPRA_POINTS[b], TOPPRA_HP[a]);
                for (k = 0; k < c.n_points; ++k) {
                    for (r = c.first[k]; r < c.first[k + 1]; ++r) {
                        fprintf(f, "%d,%.17g,%.17g,%.17g,%.17g\n", k, c.s[k], c.abc[3 * r],
                                c.abc[3 * r + 1], c.abc[3 * r + 2]);
                    }
                }
                ok = fclose(f) == 0;
            }
            fsa_constraints_free(&c);
            if (!ok) {
                fprintf(stderr, "fsa-bench: %s: %s\n", name, strerror(errno));
                return -1;
            }
            printf("%s\n", name);
        }
    }
    return 0;
}

/* Whether every case is at least twice as fast as TOPP-RA's. */
static int toppra_all(const toppra_fig t[6])
{
    int i;
    for (i = 0; i < 6; ++i) {
        if (!(t[i].ratio >= 2.0)) {
            return 0;
        }
    }
    return 1;
}

static void print_toppra_text(const toppra_fig t[6], const toppra_peer *peer)
{
    int i;
    printf("half-planes -> controllable sets (clip + backward pass), against TOPP-RA's C++\n");
    if (peer->file != NULL) {
        printf("  backward pass (Seidel LPs; measured on this machine by toppra_peer, %s:\n"
               "  another process; its own same-process ratios are the ones to quote)\n",
               peer->file);
    } else {
        printf("  backward pass (Seidel LPs; issue 13's figures from ANOTHER MACHINE, an Intel\n"
               "  Xeon: not comparable here; make bench-toppra measures TOPP-RA on this one)\n");
    }
    printf("  %6s %4s %9s %9s %8s %8s %9s %9s %9s %7s %8s %8s %8s\n", "points", "hp", "clip+pass",
           "rows", "p99", "max", "pass", "clip_ns", "base_ns", "speedup", "TOPP-RA", "ratio",
           "r.clip");
    for (i = 0; i < 6; ++i) {
        const csv_figs *f = &t[i].f;
        int rows = t[i].points * t[i].hp_per_point;
        printf("  %6d %4d %9.2f %9.2f %8.2f %8.2f %9.2f %9.1f %9.1f %6.2fx %8.1f %7.2fx %7.2fx\n",
               t[i].points, t[i].hp_per_point, f->clip_pass.med * 1e-3, f->rows_pass.med * 1e-3,
               f->rows_pass.p99 * 1e-3, f->rows_pass.max * 1e-3, f->pass.med * 1e-3,
               f->clip.med / rows, f->clip_base.med / rows, f->clip_base.med / f->clip.med,
               t[i].toppra_us, t[i].ratio, t[i].ratio_clip);
    }
    printf("  (us; rows: the sets straight from the rows (fsa_reach_profile_rows), its p99, max;\n"
           "  clip_ns: ns per half-plane of fsa_polygon_from_rows, base_ns of the row-by-row\n"
           "  clip it replaces, speedup their ratio, same process; ratio = TOPP-RA / rows,\n"
           "  r.clip = TOPP-RA / clip+pass)\n\n");
}

static void print_toppra_json(const toppra_fig t[6], const toppra_peer *peer)
{
    int i;
    printf("\"constraints_vs_toppra\": [");
    for (i = 0; i < 6; ++i) {
        const csv_figs *f = &t[i].f;
        printf("%s{\"points\": %d, \"halfplanes_per_point\": %d, ", i ? ", " : "", t[i].points,
               t[i].hp_per_point);
        json_stats("clip_pass_us", f->clip_pass, 1e-3);
        printf(", ");
        json_stats("rows_pass_us", f->rows_pass, 1e-3);
        printf(", ");
        json_stats("pass_us", f->pass, 1e-3);
        printf(", \"clip_ns_per_halfplane\": %.6g, \"clip_baseline_ns_per_halfplane\": %.6g, "
               "\"clip_speedup\": %.6g, \"toppra_us\": %.6g, \"ratio_vs_toppra\": %.6g, "
               "\"ratio_vs_toppra_clip_pass\": %.6g, \"toppra_source\": ",
               f->clip.med / (t[i].points * t[i].hp_per_point),
               f->clip_base.med / (t[i].points * t[i].hp_per_point), f->clip_base.med / f->clip.med,
               t[i].toppra_us, t[i].ratio, t[i].ratio_clip);
        if (peer->file != NULL) {
            json_str(peer->file);
        } else {
            printf("\"issue13_other_machine\"");
        }
        printf("}");
    }
    printf("]");
}

/* ---- The incremental update on the bundled drive ------------------------ */

typedef struct drive_fig {
    int ok;
    int steps, long_steps;  /* updates; those with a window of >= 100 points */
    stats inc, full;        /* us per update, every step: kept / recomputed */
    stats inc_long, full_long; /* the same over the long windows */
    double eval_median;     /* FSAs evaluated per kept update (median) */
} drive_fig;

/* Replay the drive twice in step: the kept governor and one recomputed in
 * full (fsa_governor_invalidate) each update; time both. */
static void bench_drive(int exact, drive_fig *f)
{
    static drive_replay a, b;
    static double ti[MAX_SAMPLES], tf[MAX_SAMPLES], til[MAX_SAMPLES], tfl[MAX_SAMPLES], ev[MAX_SAMPLES];
    const char *repo = getenv("FSA_REPO");
    int64_t ta, tb;
    int n = 0, nl = 0;
    memset(f, 0, sizeof *f);
    if (drive_open(&a, repo ? repo : ".", 1, exact) != 0 ||
        drive_open(&b, repo ? repo : ".", 1, exact) != 0) {
        return;
    }
    while (n < MAX_SAMPLES && drive_step(&a, &ta) && drive_step(&b, &tb)) {
        fsa_governor_output oa, ob;
        double t0 = now_ns(), t1, t2;
        (void)fsa_governor_update(&a.node->gov, &a.node->state, ta, &oa);
        t1 = now_ns();
        fsa_governor_invalidate(&b.node->gov);
        (void)fsa_governor_update(&b.node->gov, &b.node->state, tb, &ob);
        t2 = now_ns();
        ti[n] = t1 - t0;
        tf[n] = t2 - t1;
        ev[n] = a.node->gov.n_evaluated;
        if (oa.n_points >= 100) {
            til[nl] = ti[n];
            tfl[nl++] = tf[n];
        }
        sink += oa.cap_mps + ob.cap_mps;
        n++;
    }
    drive_close(&a);
    drive_close(&b);
    f->ok = n > 0;
    f->steps = n;
    f->long_steps = nl;
    f->inc = stats_scaled(stats_of(ti, n), 1e-3);
    f->full = stats_scaled(stats_of(tf, n), 1e-3);
    f->inc_long = stats_scaled(stats_of(til, nl), 1e-3);
    f->full_long = stats_scaled(stats_of(tfl, nl), 1e-3);
    f->eval_median = stats_of(ev, n).med;
}

static void print_drive_text(const drive_fig d[2])
{
    int i;
    printf("the governor on the bundled drive with its plan (data/hill-crater: drive.lcmlog, plan\n"
           "  path.csv every 6th vertex), one update per pose (50 Hz): kept FSAs vs a full recompute\n");
    printf("  %-28s %6s %9s %8s %8s %9s %8s %8s %6s\n", "model", "steps", "kept_med", "p99", "max",
           "full_med", "p99", "max", "evals");
    for (i = 0; i < 2; ++i) {
        if (!d[i].ok) {
            printf("  %-28s (the drive could not be read: FSA_REPO?)\n", i ? "exact" : "quasi3d");
            continue;
        }
        printf("  %-28s %6d %9.2f %8.2f %8.2f %9.2f %8.2f %8.2f %6.0f\n",
               i ? "exact, inscribed-8 tricycle" : "quasi-3D", d[i].steps, d[i].inc.med, d[i].inc.p99,
               d[i].inc.max, d[i].full.med, d[i].full.p99, d[i].full.max, d[i].eval_median);
        printf("  %-28s %6d %9.2f %8.2f %8.2f %9.2f %8.2f %8.2f\n", "  windows >= 100 points",
               d[i].long_steps, d[i].inc_long.med, d[i].inc_long.p99, d[i].inc_long.max,
               d[i].full_long.med, d[i].full_long.p99, d[i].full_long.max);
    }
    printf("  (us per update; evals: FSAs a kept update computes, median)\n\n");
}

static void print_drive_json(const drive_fig d[2])
{
    int i;
    printf("\"incremental_drive\": {");
    for (i = 0; i < 2; ++i) {
        printf("%s\"%s\": {\"steps\": %d, \"long_window_steps\": %d, \"evaluated_median\": %.6g, ",
               i ? ", " : "", i ? "exact_tricycle_inscribed8" : "quasi3d", d[i].steps,
               d[i].long_steps, d[i].eval_median);
        json_stats("incremental_us", d[i].inc, 1.0);
        printf(", ");
        json_stats("full_us", d[i].full, 1.0);
        printf(", ");
        json_stats("incremental_long_us", d[i].inc_long, 1.0);
        printf(", ");
        json_stats("full_long_us", d[i].full_long, 1.0);
        printf("}");
    }
    printf("}");
}

/* ---- The exact 3-D model per point (issue #7) ---------------------------- */

#define X3_CONFIGS 4

typedef struct exact_figs {
    const char *name[X3_CONFIGS];
    stats ns[X3_CONFIGS];      /* fsa_model_eval_total, exact, per point */
    stats quasi_ns;            /* fsa_model_eval_total, quasi-3D (the baseline) */
    int inexact[X3_CONFIGS];   /* points where it stopped short of convergence */
    int failed[X3_CONFIGS];    /* points with a non-OK status */
    double mean_lp[X3_CONFIGS], mean_pivots[X3_CONFIGS];
} exact_figs;

/* Exact-model configuration c (0 .. X3_CONFIGS-1, the order of names in
 * bench_exact). */
static fsa_vehicle exact_vehicle(int c)
{
    fsa_vehicle v = fsa_vehicle_default();
    v.model.kind = FSA_MODEL_EXACT3D;
    v.model.contacts = c >= 2 ? FSA_CONTACTS_FOUR : FSA_CONTACTS_TRICYCLE;
    v.model.friction = (c % 2) == 0 ? FSA_X3_CIRCUMSCRIBED : FSA_X3_INSCRIBED;
    v.model.friction_sides = (c % 2) == 0 ? 4 : 8;
    return v;
}

static fsa_x3_work x3_work;

/* One run of time_model: fsa_model_eval_total over the first n points. */
typedef struct model_run {
    const fsa_vehicle *v;
    fsa_options opt;
    int n;
} model_run;

static void model_eval(void *ctx)
{
    const model_run *w = (const model_run *)ctx;
    double acc = 0.0;
    int i;
    for (i = 0; i < w->n; ++i) {
        fsa_polygon poly;
        (void)fsa_model_eval_total(w->v, &pts[i], &sc_terrain, &w->opt, &x3_work, &poly, NULL, NULL);
        acc += poly.n;
    }
    sink += acc;
}

/* Time fsa_model_eval_total over the per-point scene for vehicle v. */
static stats time_model(const fsa_vehicle *v, int n, int reps)
{
    model_run w;
    w.v = v;
    w.opt = fsa_options_default();
    w.n = n;
    return time_median(model_eval, NULL, &w, reps, n);
}

/* LPs and pivots per point and the points that did not converge. */
static void count_exact(const fsa_vehicle *v, int n, int c, exact_figs *f)
{
    fsa_options opt = fsa_options_default();
    fsa_x3_options o = fsa_model_x3_options(v, &opt);
    int i;
    for (i = 0; i < n; ++i) {
        fsa_x3_problem prob;
        fsa_x3_result res;
        if (fsa_model_x3_problem(v, &pts[i], &sc_terrain, &prob) != FSA_OK ||
            fsa_x3_eval(&prob, &o, &x3_work, &res) != FSA_OK) {
            f->failed[c]++;
            continue;
        }
        f->inexact[c] += !res.converged;
        f->mean_lp[c] += (double)res.n_lp / n;
        f->mean_pivots[c] += (double)res.pivots / n;
    }
}

/* After bench_points (the scene is built). */
static void bench_exact(int n, int reps, exact_figs *f)
{
    static const char *const names[X3_CONFIGS] = {"tricycle circumscribed-4",
                                                  "tricycle inscribed-8",
                                                  "four wheels circumscribed-4",
                                                  "four wheels inscribed-8"};
    fsa_vehicle q = fsa_vehicle_default(); /* the quasi-3D model */
    int c;
    memset(f, 0, sizeof *f);
    f->quasi_ns = time_model(&q, n, reps);
    for (c = 0; c < X3_CONFIGS; ++c) {
        fsa_vehicle v = exact_vehicle(c);
        f->name[c] = names[c];
        f->ns[c] = time_model(&v, n, reps);
        count_exact(&v, n, c, f);
    }
}

static void print_exact_text(const exact_figs *f, int n, const window_fig *w)
{
    double worst = 0.0;
    int c;
    printf("exact 3-D model per point (fsa_model_eval_total, same %d points; baseline: the\n"
           "  quasi-3D total through the same call, %.0f ns median)\n", n, f->quasi_ns.med);
    printf("  %-28s %10s %10s %10s %7s %7s %8s %s\n", "contacts, friction", "median_ns", "min_ns",
           "p90_ns", "ratio", "LPs", "pivots", "inexact/failed");
    for (c = 0; c < X3_CONFIGS; ++c) {
        printf("  %-28s %10.0f %10.0f %10.0f %7.1f %7.2f %8.1f %d/%d\n", f->name[c], f->ns[c].med,
               f->ns[c].min, f->ns[c].p90, f->ns[c].med / f->quasi_ns.med, f->mean_lp[c],
               f->mean_pivots[c], f->inexact[c], f->failed[c]);
        worst = fmax(worst, f->ns[c].med);
    }
    printf("  target <= 20 us per point (worst configuration %.1f us): %s\n", worst * 1e-3,
           worst <= 20000.0 ? "PASS" : "FAIL");
    if (w->init_status == FSA_OK) {
        printf("  governor, exact tricycle inscribed-8, %d-point window: median %.1f us (%d kept,\n"
               "    cap %.3f m/s, reason %d, flags 0x%x), target <= 5 ms: %s\n\n", w->n, w->us.med,
               w->got, w->cap_mps, w->reason, w->flags, w->us.med <= 5000.0 ? "PASS" : "FAIL");
    }
}

static void print_exact_json(const exact_figs *f, const window_fig *w)
{
    int c;
    printf("\"exact3d\": {\"quasi_per_point_ns\": %.6g, \"configs\": [", f->quasi_ns.med);
    for (c = 0; c < X3_CONFIGS; ++c) {
        printf("%s{\"name\": ", c ? ", " : "");
        json_str(f->name[c]);
        printf(", \"per_point_ns\": %.6g, \"ratio_to_quasi\": %.6g, \"lps\": %.4g, "
               "\"pivots\": %.4g, \"inexact\": %d, \"failed\": %d}",
               f->ns[c].med, f->ns[c].med / f->quasi_ns.med, f->mean_lp[c], f->mean_pivots[c],
               f->inexact[c], f->failed[c]);
    }
    printf("], \"window_256_us\": %.6g}", w->init_status == FSA_OK ? w->us.med : -1.0);
}

#endif /* !FSA_BENCH_SMALL */

/* ---- The small configuration's figures (fsa-bench-small) ---------------- */

/* Run <own dir>/fsa-bench-small [--json]; its output into buf. */
#ifndef FSA_BENCH_SMALL
static int run_small(int json, int reps, char *buf, size_t len)
{
    char self[4096], cmd[4300];
    ssize_t m = readlink("/proc/self/exe", self, sizeof self - 1);
    FILE *p;
    size_t got = 0;
    char *slash;
    buf[0] = '\0';
    if (m <= 0) {
        return -1;
    }
    self[m] = '\0';
    slash = strrchr(self, '/');
    if (slash == NULL || strchr(self, '\'') != NULL) {
        return -1;
    }
    snprintf(slash, sizeof self - (size_t)(slash - self), "/fsa-bench-small");
    if (access(self, X_OK) != 0) {
        return -1;
    }
    snprintf(cmd, sizeof cmd, "'%s' %s --reps %d 2>&1", self, json ? "--json" : "", reps);
    /* Runs our own sibling binary, the path quoted above. */
    p = popen(cmd, "r"); // NOLINT(cert-env33-c)
    if (p == NULL) {
        return -1;
    }
    while (got + 1 < len) {
        size_t k = fread(buf + got, 1, len - 1 - got, p);
        if (k == 0) {
            break;
        }
        got += k;
    }
    buf[got] = '\0';
    while (got > 0 && (buf[got - 1] == '\n' || buf[got - 1] == '\r')) {
        buf[--got] = '\0';
    }
    return pclose(p) == 0 ? 0 : -1;
}
#endif

/* ---- Main --------------------------------------------------------------- */

static void usage(FILE *f)
{
    fprintf(f,
#ifdef FSA_BENCH_SMALL
            "usage: fsa-bench-small [--json] [--reps N]\n"
            "  Sizes and governor timings of the small configuration (FSA_GOV_MAP_DIM=%d,\n"
            "  FSA_WINDOW_MAX_POINTS=%d, int16 cells); fsa-bench runs it.\n",
            FSA_GOV_MAP_DIM, FSA_WINDOW_MAX_POINTS
#else
            "usage: fsa-bench [--json] [--reps N]\n"
            "       fsa-bench --constraints FILE [--profile F] [--json] [--reps N]\n"
            "       fsa-bench --write-cases DIR\n"
            "       fsa-bench [--json] [--reps N] --toppra-json FILE\n"
            "       fsa-bench --help\n"
            "\n"
            "Without --constraints: per-point time of the total FSA's DSM and SSM\n"
            "(fsa_eval_point_total + margins) against a GLPK simplex baseline computing\n"
            "the same DSM and SSM (3 LPs per point, results checked to agree within 1e-6\n"
            "relative), and of the full evaluation (fsa_eval_point: every plane and the\n"
            "total) against 12 LPs; the exact 3-D model per point; governor update time\n"
            "for windows of 64, 256 and 1024 points (and 256 with the exact model); the\n"
            "size of every state struct (default configuration <= 512 KiB; the small one,\n"
            "from fsa-bench-small, <= 64 KiB).\n"
            "Every figure is a median over N runs (default %d).\n"
            "\n"
            "--constraints FILE  half-planes -> controllable sets: time the clips and the\n"
            "    backward pass (fsa_reach_profile, x_end = 0) together (TOPP-RA's work) and\n"
            "    the pass alone, on half-planes a*sdd + b*sd^2 + c <= 0 read from a CSV with the header\n"
            "    k,s,a,b,c: one half-plane a line, at grid point k (0, 1, 2, ... in order,\n"
            "    none missing) of arc length s (m, strictly increasing in k). sd^2 >= 0 is\n"
            "    implied; each point's polygon is the box |sdd| <= %g, 0 <= sd^2 <= %g\n"
            "    clipped by its half-planes. Blank lines and lines starting with # are\n"
            "    skipped. Prints the cap at s = 0, sqrt(max K_0), both times (median, p99,\n"
            "    max), the time of the same sets straight from the rows, no polygon built\n"
            "    (fsa_reach_profile_rows; points of at most %d rows) and the clip's ns per\n"
            "    half-plane (JSON: pass_us, clip_pass_us, rows_pass_us,\n"
            "    clip_ns_per_halfplane).\n"
            "    A malformed file: FILE:LINE: message, exit status 2.\n"
            "--profile F  with --constraints: write the CSV k,s,cap of sqrt(max K_k).\n"
            "--write-cases DIR  write the six TOPP-RA comparison problems (64, 256, 1024\n"
            "    points x 3, 24 half-planes) as DIR/toppra-<points>x<hp>.csv, the files\n"
            "    --constraints reads (%%.17g: the same rows bit for bit), and exit.\n"
            "--toppra-json FILE  constraints_vs_toppra against the TOPP-RA medians of\n"
            "    make bench-toppra's JSON (toppra_pass_us; this machine, another process)\n"
            "    instead of issue 13's figures from another machine (toppra_source says\n"
            "    which).\n"
            "--json       one JSON object instead of the tables.\n"
            "--reps N     repetitions per figure (1..%d, default %d).\n",
            DEFAULT_REPS, CSV_BOX_U, CSV_BOX_X, FSA_POLY_ROWS_MAX - 2, MAX_REPS, DEFAULT_REPS
#endif
    );
}

int main(int argc, char **argv)
{
    int json = 0, reps = DEFAULT_REPS, i;
    const char *constraints = NULL, *profile = NULL;
    char cpu[256];
    window_fig wf[3], wdef;
    int nwf = 0;
#ifdef FSA_BENCH_SMALL
    static const int sizes[] = {64, 128};
    const double step = 0.1, cell = 0.25;
    const int map_dim = 128;
#else
    static const int sizes[] = {64, 256, 1024};
    const double step = 0.05, cell = 0.5;
    const int map_dim = 256;
    point_figs pf;
    exact_figs xf;
    window_fig wx, ww[2];
    static const double wheel_r[2] = {0.1, 0.3};
    toppra_fig tp[6];
    const char *cases_dir = NULL;
    toppra_peer peer = {NULL, {{0.0}}};
    drive_fig dv[2];
    fsa_vehicle_model x3_model = exact_vehicle(1).model;
    static char small_out[16384];
    int small_ok;
#endif
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--reps") == 0 && i + 1 < argc) {
            char *end;
            long r = strtol(argv[++i], &end, 10);
            if (*end != '\0' || r < 1 || r > MAX_REPS) {
                fprintf(stderr, "fsa-bench: --reps wants 1..%d\n", MAX_REPS);
                return 2;
            }
            reps = (int)r;
#ifndef FSA_BENCH_SMALL
        } else if (strcmp(argv[i], "--constraints") == 0 && i + 1 < argc) {
            constraints = argv[++i];
        } else if (strcmp(argv[i], "--profile") == 0 && i + 1 < argc) {
            profile = argv[++i];
        } else if (strcmp(argv[i], "--write-cases") == 0 && i + 1 < argc) {
            cases_dir = argv[++i];
        } else if (strcmp(argv[i], "--toppra-json") == 0 && i + 1 < argc) {
            if (read_toppra_peer(argv[++i], &peer) != 0) {
                return 2;
            }
#endif
        } else {
            fprintf(stderr, "fsa-bench: unknown or incomplete option '%s' (see --help)\n", argv[i]);
            return 2;
        }
    }
    if (profile != NULL && constraints == NULL) {
        fprintf(stderr, "fsa-bench: --profile needs --constraints\n");
        return 2;
    }
    if (constraints != NULL) {
        return run_constraints(constraints, profile, json, reps);
    }
    cpu_model(cpu, sizeof cpu);
    for (i = 0; i < (int)(sizeof sizes / sizeof sizes[0]); ++i) {
        if (bench_window(sizes[i], step, cell, map_dim, reps, &wf[nwf]) != 0) {
            return 1;
        }
        nwf++;
    }
    if (bench_window(0, 0.0, 0.0, 0, reps, &wdef) < 0) {
        return 1;
    }
#ifdef FSA_BENCH_SMALL
    if (json) {
        printf("{\"config\": {\"FSA_GOV_MAP_DIM\": %d, \"FSA_WINDOW_MAX_POINTS\": %d, "
               "\"cell\": \"int16\"}, ",
               FSA_GOV_MAP_DIM, FSA_WINDOW_MAX_POINTS);
        print_sizes_json();
        printf(", ");
        print_window_json(wf, nwf);
        printf(", ");
        print_default_json(&wdef);
        printf("}\n");
    } else {
        printf("small configuration (fsa-bench-small; machine: nproc=%ld, cpu=%s)\n", n_cpus(), cpu);
        print_sizes_text();
        printf(" governor update, small configuration (median of %d)\n", reps);
        print_window_text(wf, nwf, step, cell, map_dim);
        print_default_text(&wdef);
    }
    return 0;
#else
    if (cases_dir != NULL) {
        fsa_vehicle v = fsa_vehicle_default();
        int n_pts = 0;
        if (build_scene(&v, &n_pts) != 0 || n_pts < 10) {
            fprintf(stderr, "fsa-bench: could not build the per-point scene\n");
            return 1;
        }
        return write_toppra_cases(cases_dir, n_pts) == 0 ? 0 : 1;
    }
    if (bench_points(reps, &pf) != 0) {
        return 1;
    }
    bench_exact(pf.n_pts, reps, &xf);
    if (bench_window_model(256, step, cell, map_dim, reps, &x3_model, &wx) != 0) {
        return 1;
    }
    if (bench_toppra(pf.n_pts, reps, &peer, tp) != 0) {
        return 1;
    }
    bench_drive(0, &dv[0]);
    bench_drive(1, &dv[1]);
    /* Ball wheels (fsa/wheel.h): the 256-point window again, same set-up. */
    for (i = 0; i < 2; ++i) {
        bench_wheel_r = wheel_r[i];
        if (bench_window(256, step, cell, map_dim, reps, &ww[i]) != 0) {
            return 1;
        }
    }
    bench_wheel_r = 0.0;
    small_ok = run_small(json, reps, small_out, sizeof small_out) == 0;
    {
        /* Like for like. per_point_ns: the evaluation that yields what the 3
         * LPs of the baseline yield, the total FSA's DSM and SSM
         * (fsa_eval_point_total + fsa_margins_of: the governor's); the full
         * evaluation (fsa_eval_point: 3 planes and the total, 4 sets of
         * margins) against the 12 LPs that yield all of that. The third
         * ratio, 3 LPs over the full evaluation, is printed as well. */
        double fsa = pf.total_only_ns.med, full = pf.fsa_ns.med;
        double ratio = pf.lp_ns[LP_TOTAL].med / fsa, ratio_reuse = pf.lp_ns[LP_REUSE].med / fsa;
        double ratio_full = pf.lp_ns[LP_FULL].med / full;
        double ratio_mixed = pf.lp_ns[LP_TOTAL].med / full;
        int agree = pf.lp_errors == 0 && pf.dev_dsm <= 1e-6 && pf.dev_ssm <= 1e-6 &&
                    pf.dev_plane_dsm <= 1e-6 && pf.dev_plane_ssm <= 1e-6;
        int w256 = -1, k;
        for (k = 0; k < nwf; ++k) {
            if (wf[k].n == 256) {
                w256 = k;
            }
        }
        if (json) {
            printf("{\"machine\": {\"nproc\": %ld, \"cpu\": ", n_cpus());
            json_str(cpu);
            printf(", \"compiler\": ");
            json_str(__VERSION__);
            printf("}, \"reps\": %d, ", reps);
            printf("\"points\": %d, \"per_point_ns\": %.6g, ", pf.n_pts, fsa);
            json_stats("per_point_ns_stats", pf.total_only_ns, 1.0);
            printf(", \"per_point_full_ns\": %.6g, ", full);
            json_stats("per_point_full_ns_stats", pf.fsa_ns, 1.0);
            printf(", ");
            printf("\"lp_per_point_ns\": %.6g, ", pf.lp_ns[LP_TOTAL].med);
            json_stats("lp_per_point_ns_stats", pf.lp_ns[LP_TOTAL], 1.0);
            printf(", \"lp_ratio\": %.6g, \"lp_lps_per_point\": 3, "
                   "\"lp_mode\": \"problem re-created per point, warm basis between its 3 LPs\", ",
                   ratio);
            printf("\"lp_reuse_per_point_ns\": %.6g, \"lp_reuse_ratio\": %.6g, ", pf.lp_ns[LP_REUSE].med,
                   ratio_reuse);
            printf("\"lp_full_per_point_ns\": %.6g, \"lp_full_ratio\": %.6g, \"lp_full_lps_per_point\": 12, ",
                   pf.lp_ns[LP_FULL].med, ratio_full);
            printf("\"lp_3_over_full_eval_ratio\": %.6g, ", ratio_mixed);
            printf("\"lp_max_rel_dev\": {\"dsm\": %.3g, \"ssm\": %.3g, \"plane_dsm\": %.3g, "
                   "\"plane_ssm\": %.3g}, \"lp_errors\": %d, \"lp_agree\": %s, ",
                   pf.dev_dsm, pf.dev_ssm, pf.dev_plane_dsm, pf.dev_plane_ssm, pf.lp_errors,
                   agree ? "true" : "false");
            print_window_json(wf, nwf);
            printf(", ");
            print_default_json(&wdef);
            printf(", \"window_setup\": {\"map_cells\": %d, \"cell_m\": %g, \"step_m\": %g}, ", map_dim,
                   cell, step);
            print_sizes_json();
            printf(", ");
            print_exact_json(&xf, &wx);
            printf(", ");
            if (w256 >= 0) {
                json_stats("full_update_256_us", wf[w256].us, 1.0);
                printf(", ");
            }
            print_drive_json(dv);
            printf(", ");
            print_toppra_json(tp, &peer);
            if (w256 >= 0) {
                /* issue 12: the same 256-point update on tiles of declared
                 * noise (conditioned when they arrive), and a 64 x 64
                 * tile's ingest with and without conditioning */
                window_fig wc;
                double plain_tile = 0.0;
                bench_sigma = 0.0;
                (void)bench_window(256, step, cell, map_dim, 1, &wc);
                plain_tile = bench_tile_ns;
                /* 2 mm: small enough at these 5 cm cells that the box leaves
                 * the whole window (the same points evaluated as plain) */
                bench_sigma = 0.002;
                if (bench_window(256, step, cell, map_dim, reps, &wc) == 0) {
                    printf(", \"conditioned_256\": {\"sigma_m\": %g, \"plain_us\": %.6g, "
                           "\"conditioned_us\": %.6g, \"ratio\": %.6g, \"tile_64_plain_us\": %.6g, "
                           "\"tile_64_conditioned_us\": %.6g, \"points\": %d, \"plain_points\": %d, "
                           "\"cap_mps\": %.6g, \"plain_cap_mps\": %.6g}",
                           bench_sigma, wf[w256].us.med, wc.us.med, wc.us.med / wf[w256].us.med,
                           plain_tile * 1e-3, bench_tile_ns * 1e-3, wc.got, wf[w256].got, wc.cap_mps,
                           wf[w256].cap_mps);
                }
                bench_sigma = 0.0;
            }
            printf(", \"wheels_window_256_us\": {\"0.1\": %.6g, \"0.3\": %.6g}", ww[0].us.med,
                   ww[1].us.med);
            printf(", \"small\": %s", small_ok ? small_out : "null");
            printf(", \"targets\": {\"window_256_le_200us\": %s, \"full_256_le_100us\": %s, "
                   "\"incremental_quasi3d_le_10us\": %s, \"incremental_exact_le_60us\": %s, "
                   "\"toppra_ge_2x_every_case\": %s, \"lp_ratio_ge_50\": %s, "
                   "\"lp_full_ratio_ge_50\": %s}}\n",
                   w256 >= 0 && wf[w256].us.med <= 200.0 ? "true" : "false",
                   w256 >= 0 && wf[w256].us.med <= 100.0 ? "true" : "false",
                   dv[0].ok && dv[0].inc.med <= 10.0 ? "true" : "false",
                   dv[1].ok && dv[1].inc.med <= 60.0 ? "true" : "false",
                   toppra_all(tp) ? "true" : "false", ratio >= 50.0 ? "true" : "false",
                   ratio_full >= 50.0 ? "true" : "false");
            return 0;
        }
        printf("fsa-bench %s   machine: nproc=%ld, cpu=%s, gcc %s\n", FSA_VERSION_STRING, n_cpus(),
               cpu, __VERSION__);
        printf("every figure: median of %d runs (min, p90 beside it)\n\n", reps);
        printf("per point: %d path points (a straight line over a 1.2 m Gaussian crest and a\n"
               "  300-degree circle of radius 4 m round its shoulder, step 0.1 m, default vehicle)\n",
               pf.n_pts);
        printf("  DSM %.3f..%.3f m/s (%d of %d points below v_max), SSM %.3f..%.3f m/s^2, %d empty\n",
               pf.dsm_min, pf.dsm_max, pf.n_limited, pf.n_pts, pf.ssm_min, pf.ssm_max, pf.n_empty);
        printf("  half-planes per point (mean): pitch %.1f, roll %.1f, yaw %.1f; total FSA %.1f vertices\n",
               pf.mean_hp[0], pf.mean_hp[1], pf.mean_hp[2], pf.mean_verts);
        printf("  %-24s %10s %10s %10s\n", "figure", "median_ns", "min_ns", "p90_ns");
        printf("  %-24s %10.0f %10.0f %10.0f   fsa_eval_point_total + its margins: the total's\n"
               "  %-24s %10s %10s %10s   DSM and SSM, as the 3 LPs (dev from full %.1g)\n",
               "per_point_ns", fsa, pf.total_only_ns.min, pf.total_only_ns.p90, "", "", "", "",
               pf.dev_total_only);
        printf("  %-24s %10.0f %10.0f %10.0f   fsa_eval_point (3 planes + total, 4 margins)\n",
               "per_point_full_ns", full, pf.fsa_ns.min, pf.fsa_ns.p90);
        printf("  %-24s %10.0f %10.0f %10.0f   GLPK, 3 LPs, problem re-created per point\n",
               "lp_per_point_ns", pf.lp_ns[LP_TOTAL].med, pf.lp_ns[LP_TOTAL].min, pf.lp_ns[LP_TOTAL].p90);
        printf("  %-24s %10.0f %10.0f %10.0f   GLPK, 3 LPs, one problem reused (warm basis)\n",
               "lp_reuse_per_point_ns", pf.lp_ns[LP_REUSE].med, pf.lp_ns[LP_REUSE].min,
               pf.lp_ns[LP_REUSE].p90);
        printf("  %-24s %10.0f %10.0f %10.0f   GLPK, 12 LPs: total + each plane (all fsa outputs)\n",
               "lp_full_per_point_ns", pf.lp_ns[LP_FULL].med, pf.lp_ns[LP_FULL].min,
               pf.lp_ns[LP_FULL].p90);
        printf("  LP: unknowns sdd, sd^2 and 4 force coordinates per plane (total: 14 columns,\n"
               "      17 rows); per point max sd^2, min and max sdd at sd^2 = 0; glp_simplex,\n"
               "      presolve off; fsa_plane_build is inside the timed LP loop\n");
        printf("  LP vs fsa, max relative deviation: total DSM %.2g, SSM %.2g; per plane DSM %.2g,\n"
               "      SSM %.2g; %d LP errors: %s\n",
               pf.dev_dsm, pf.dev_ssm, pf.dev_plane_dsm, pf.dev_plane_ssm, pf.lp_errors,
               agree ? "AGREE (<= 1e-6)" : "DISAGREE");
        printf("  lp_ratio = %.1f (3 LPs / per_point_ns; reused problem %.1f)   target >= 50: %s\n",
               ratio, ratio_reuse, ratio >= 50.0 ? "PASS" : "FAIL");
        printf("  lp_full_ratio = %.1f (12 LPs / per_point_full_ns)   target >= 50: %s\n", ratio_full,
               ratio_full >= 50.0 ? "PASS" : "FAIL");
        printf("  (3 LPs / per_point_full_ns, outputs not alike: %.1f)\n\n", ratio_mixed);
        print_exact_text(&xf, pf.n_pts, &wx);
        print_drive_text(dv);
        print_toppra_text(tp, &peer);
        printf("  targets: incremental quasi-3D <= 10 us %s, exact <= 60 us %s; >= 2x TOPP-RA on "
               "every case %s\n\n",
               dv[0].ok && dv[0].inc.med <= 10.0 ? "PASS" : "FAIL",
               dv[1].ok && dv[1].inc.med <= 60.0 ? "PASS" : "FAIL", toppra_all(tp) ? "PASS" : "FAIL");
        printf("governor update, fsa_governor_update (pose -> window -> FSA -> cap)\n");
        print_window_text(wf, nwf, step, cell, map_dim);
        for (i = 0; i < 2 && w256 >= 0; ++i) {
            printf("  256 points, ball wheels r = %.1f m (fsa/wheel.h): median %.1f us, %.2fx point\n"
                   "    wheels (%d kept, cap %.3f m/s, flags 0x%x)\n",
                   wheel_r[i], ww[i].us.med, ww[i].us.med / wf[w256].us.med, ww[i].got,
                   ww[i].cap_mps, ww[i].flags);
        }
        print_default_text(&wdef);
        if (w256 >= 0) {
            printf("  256-point update median %.1f us (p99 %.1f, max %.1f; %.2f us/point), target <= 200 us: "
                   "%s, <= 100 us: %s\n",
                   wf[w256].us.med, wf[w256].us.p99, wf[w256].us.max, wf[w256].us.med / 256.0,
                   wf[w256].us.med <= 200.0 ? "PASS" : "FAIL", wf[w256].us.med <= 100.0 ? "PASS" : "FAIL");
        }
        printf("\nsizes, default configuration\n");
        print_sizes_text();
        printf("\n");
        if (small_ok) {
            printf("%s\n", small_out);
        } else {
            printf("small configuration: fsa-bench-small not found beside fsa-bench or failed\n%s\n",
                   small_out);
        }
        return 0;
    }
#endif
}
