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
 *       sizeof            every state struct; 512 KiB / 64 KiB budgets
 *   fsa-bench --constraints FILE [--profile F] [--json] [--reps N]
 *       the backward pass alone on half-planes read from a CSV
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

#ifndef FSA_BENCH_SMALL
#include <glpk.h>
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
    double med, min, p90;
} stats;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* Median, minimum and 90th percentile (nearest rank) of n samples. */
static stats stats_of(const double *v, int n)
{
    double s[MAX_REPS] = {0};
    stats r;
    int i, k90;
    for (i = 0; i < n; ++i) {
        s[i] = v[i];
    }
    qsort(s, (size_t)n, sizeof s[0], cmp_double);
    r.min = s[0];
    r.med = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    k90 = (int)ceil(0.9 * n) - 1;
    r.p90 = s[k90 < 0 ? 0 : k90];
    return r;
}

static void json_stats(const char *key, stats s, double scale)
{
    printf("\"%s\": {\"median\": %.6g, \"min\": %.6g, \"p90\": %.6g}", key, s.med * scale,
           s.min * scale, s.p90 * scale);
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
static float tile_h[TILE * TILE];

/* Fill the whole map with tiles on its lattice, stamped `stamp`. */
static int fill_map(fsa_governor *g, int64_t stamp)
{
    int ti, tj, i, j;
    double cell = g->map.cell_m;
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
            t.var = NULL;
            for (j = 0; j < TILE; ++j) {
                for (i = 0; i < TILE; ++i) {
                    tile_h[i + TILE * j] = (float)rolling(t.x0_m + i * cell, t.y0_m + j * cell);
                }
            }
            if (fsa_governor_ingest(g, &t, NULL) != FSA_OK) {
                return -1;
            }
        }
    }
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

static int bench_window_model(int n, double step, double cell, int map_dim, int reps,
                              const fsa_vehicle_model *model, window_fig *f)
{
    fsa_governor_config cfg = fsa_governor_config_default();
    fsa_vehicle_state st;
    fsa_governor_output out;
    double t[MAX_REPS];
    const int64_t now = 1000000;
    int r, as_default = n <= 0; /* n <= 0: fsa_governor_config_default() as it is */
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
    st.stamp_us = now;
    st.x_m = 0.0;
    st.y_m = 0.0;
    st.psi_rad = 0.3;
    st.speed_mps = 5.0;
    st.yaw_rate_rps = 0.1;
    for (r = 0; r < 3; ++r) {
        (void)fsa_governor_update(&gov, &st, now, &out);
    }
    for (r = 0; r < reps; ++r) {
        double t0 = now_ns();
        (void)fsa_governor_update(&gov, &st, now, &out);
        t[r] = now_ns() - t0;
        sink += out.cap_mps;
    }
    f->n = n;
    f->got = out.n_points;
    f->horizon_m = cfg.horizon_m;
    f->end_m = out.window_end_s_m;
    f->us = stats_of(t, reps);
    f->us.med *= 1e-3;
    f->us.min *= 1e-3;
    f->us.p90 *= 1e-3;
    f->cap_mps = out.cap_mps;
    f->reason = (int)out.reason;
    f->flags = out.flags;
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

/* ---- --constraints: the backward pass alone ----------------------------- */

/* The box every point's polygon is cut from (docs/model.md §FSA: sdd_box plays no
 * role here: the file's half-planes are all there is). */
#define CSV_BOX_U 1e3   /* |sdd| <= 1000 m/s^2 */
#define CSV_BOX_X 1e4   /* sd^2 <= 10000 m^2/s^2 (sd <= 100 m/s) */

typedef struct csv_window {
    int n;                /* points */
    double *s;            /* s_k */
    fsa_polygon *poly;    /* Omega_k */
    int n_hp;             /* half-planes read */
} csv_window;

static void csv_polygon(const void *ctx, int k, fsa_polygon *out)
{
    *out = ((const csv_window *)ctx)->poly[k];
}

static double csv_s(const void *ctx, int k)
{
    return ((const csv_window *)ctx)->s[k];
}

static char *trim(char *p)
{
    char *e;
    while (*p == ' ' || *p == '\t') {
        ++p;
    }
    e = p + strlen(p);
    while (e > p && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n')) {
        *--e = '\0';
    }
    return p;
}

static int parse_double(const char *f, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(f, &end);
    return *f != '\0' && *end == '\0' && errno == 0 && isfinite(*out);
}

static int csv_fail(const char *file, long line, const char *msg)
{
    fprintf(stderr, "fsa-bench: %s:%ld: %s\n", file, line, msg);
    return 2;
}

/* Read FILE into w (see the help text for the format). Returns 0, or 2
 * after printing "FILE:LINE: message". */
static int csv_read(const char *file, csv_window *w)
{
    FILE *f = fopen(file, "r");
    char buf[4096];
    long line = 0;
    int cap = 0, have_header = 0, rc = 2;
    w->n = 0;
    w->n_hp = 0;
    w->s = NULL;
    w->poly = NULL;
    if (f == NULL) {
        fprintf(stderr, "fsa-bench: %s: %s\n", file, strerror(errno));
        return 2;
    }
    while (fgets(buf, sizeof buf, f) != NULL) {
        char *p, *fld[6];
        int nf = 0;
        long k;
        double s, a, b, c;
        char *end;
        fsa_halfplane h;
        fsa_status st;
        ++line;
        if (strchr(buf, '\n') == NULL && !feof(f)) {
            rc = csv_fail(file, line, "line longer than 4095 characters");
            goto fail;
        }
        p = trim(buf);
        if (*p == '\0' || *p == '#') {
            continue;
        }
        if (!have_header) {
            char hdr[64];
            size_t i, j = 0;
            for (i = 0; p[i] != '\0' && j + 1 < sizeof hdr; ++i) {
                if (p[i] != ' ' && p[i] != '\t') {
                    hdr[j++] = p[i];
                }
            }
            hdr[j] = '\0';
            if (strcmp(hdr, "k,s,a,b,c") != 0) {
                rc = csv_fail(file, line, "expected the header \"k,s,a,b,c\"");
                goto fail;
            }
            have_header = 1;
            continue;
        }
        fld[nf++] = p;
        for (; *p != '\0'; ++p) {
            if (*p == ',') {
                *p = '\0';
                if (nf == 6) {
                    break;
                }
                fld[nf++] = p + 1;
            }
        }
        if (nf != 5) {
            rc = csv_fail(file, line, "expected 5 fields k,s,a,b,c");
            goto fail;
        }
        errno = 0;
        k = strtol(trim(fld[0]), &end, 10);
        if (*trim(fld[0]) == '\0' || *end != '\0' || errno != 0 || k < 0 || k > 10000000) {
            rc = csv_fail(file, line, "k is not a non-negative integer");
            goto fail;
        }
        if (!parse_double(trim(fld[1]), &s) || !parse_double(trim(fld[2]), &a) ||
            !parse_double(trim(fld[3]), &b) || !parse_double(trim(fld[4]), &c)) {
            rc = csv_fail(file, line, "s, a, b, c must be finite numbers");
            goto fail;
        }
        if (k != w->n - 1 && k != w->n) {
            rc = csv_fail(file, line,
                          w->n == 0 ? "the first point must be k = 0"
                                    : "k must stay the same or grow by 1 (points in order, none missing)");
            goto fail;
        }
        if (k == w->n) {
            /* A new point. */
            if (w->n > 0 && !(s > w->s[w->n - 1])) {
                rc = csv_fail(file, line, "s must increase strictly from one point to the next");
                goto fail;
            }
            if (w->n == cap) {
                int nc = cap ? 2 * cap : 256;
                double *ns = realloc(w->s, (size_t)nc * sizeof *ns);
                fsa_polygon *np;
                if (ns == NULL) {
                    rc = csv_fail(file, line, "out of memory");
                    goto fail;
                }
                w->s = ns;
                np = realloc(w->poly, (size_t)nc * sizeof *np);
                if (np == NULL) {
                    rc = csv_fail(file, line, "out of memory");
                    goto fail;
                }
                w->poly = np;
                cap = nc;
            }
            w->s[w->n] = s;
            (void)fsa_polygon_box(&w->poly[w->n], -CSV_BOX_U, CSV_BOX_U, 0.0, CSV_BOX_X);
            w->n++;
        } else if (s != w->s[k]) {
            rc = csv_fail(file, line, "s differs from the earlier lines of the same k");
            goto fail;
        }
        st = fsa_halfplane_make(a, b, c, 0, &h);
        if (st == FSA_E_DEGENERATE) {
            if (c > 0.0) {
                w->poly[k].n = 0; /* 0 a + 0 b + c <= 0 with c > 0: nothing feasible */
            }
        } else if (st != FSA_OK) {
            rc = csv_fail(file, line, "invalid half-plane");
            goto fail;
        } else if (fsa_polygon_clip(&w->poly[k], &h, 1e-9) != FSA_OK) {
            rc = csv_fail(file, line, "the polygon would exceed FSA_POLY_MAX_VERTS vertices");
            goto fail;
        }
        w->n_hp++;
    }
    if (ferror(f)) {
        rc = csv_fail(file, line, "read error");
        goto fail;
    }
    fclose(f);
    if (!have_header) {
        return csv_fail(file, line > 0 ? line : 1, "no header \"k,s,a,b,c\"");
    }
    if (w->n == 0) {
        return csv_fail(file, line, "no half-planes");
    }
    return 0;
fail:
    fclose(f);
    return rc;
}

static int run_constraints(const char *file, const char *profile, int json, int reps)
{
    csv_window w;
    fsa_reach_input in;
    fsa_interval *K;
    double t[MAX_REPS], cap;
    int kept = 0, r, k, rc = csv_read(file, &w);
    stats ts;
    if (rc != 0) {
        free(w.s);
        free(w.poly);
        return rc;
    }
    K = malloc((size_t)w.n * sizeof *K);
    if (K == NULL) {
        fprintf(stderr, "fsa-bench: out of memory\n");
        return 1;
    }
    in.ctx = &w;
    in.polygon = csv_polygon;
    in.s = csv_s;
    for (r = 0; r < reps; ++r) {
        double t0 = now_ns();
        fsa_status st = fsa_reach_profile(&in, w.n, 0.0, K, &kept);
        t[r] = now_ns() - t0;
        if (st != FSA_OK) {
            fprintf(stderr, "fsa-bench: fsa_reach_profile: %s\n", fsa_status_str(st));
            return 1;
        }
        sink += K[0].hi;
    }
    ts = stats_of(t, reps);
    cap = K[0].lo <= K[0].hi && K[0].hi > 0.0 ? sqrt(K[0].hi) : 0.0;
    if (json) {
        printf("{\"file\": ");
        json_str(file);
        printf(", \"points\": %d, \"halfplanes\": %d, \"box\": {\"sdd_abs_max\": %g, "
               "\"x_max\": %g}, \"x_end\": 0, \"cap_mps\": %.12g, \"kept\": %d, ",
               w.n, w.n_hp, CSV_BOX_U, CSV_BOX_X, cap, kept);
        json_stats("pass_us", ts, 1e-3);
        printf("}\n");
    } else {
        printf("constraints: %s: %d points (s %.6g .. %.6g m), %d half-planes\n", file, w.n, w.s[0],
               w.s[w.n - 1], w.n_hp);
        printf("  each Omega_k = box |sdd| <= %g, 0 <= sd^2 <= %g clipped by its half-planes; x_end = 0\n",
               CSV_BOX_U, CSV_BOX_X);
        printf("  cap at s=0: %.9f m/s   (K_0 = [%.9g, %.9g])%s\n", cap, K[0].lo, K[0].hi,
               cap >= sqrt(CSV_BOX_X) * (1.0 - 1e-9) ? "  (only the box bounds it)" : "");
        if (kept < w.n) {
            printf("  impassable at k = %d (s = %.6g m): window kept %d points\n", kept, w.s[kept], kept);
        }
        printf("  backward pass (fsa_reach_profile): median %.2f us, min %.2f, p90 %.2f over %d runs "
               "(%.1f ns/point)\n",
               ts.med * 1e-3, ts.min * 1e-3, ts.p90 * 1e-3, reps, ts.med / w.n);
    }
    if (profile != NULL) {
        FILE *f = fopen(profile, "w");
        if (f == NULL) {
            fprintf(stderr, "fsa-bench: %s: %s\n", profile, strerror(errno));
            return 1;
        }
        fprintf(f, "k,s,cap\n");
        for (k = 0; k < w.n; ++k) {
            double c = K[k].lo <= K[k].hi && K[k].hi > 0.0 ? sqrt(K[k].hi) : 0.0;
            fprintf(f, "%d,%.9g,%.9g\n", k, w.s[k], c);
        }
        if (fclose(f) != 0) {
            fprintf(stderr, "fsa-bench: %s: write error\n", profile);
            return 1;
        }
        if (!json) {
            printf("  profile written to %s\n", profile);
        }
    }
    free(K);
    free(w.s);
    free(w.poly);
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

/* The LP of a set of planes (mask: bit p = plane p). Unknowns: sdd,
 * x = sd^2, then 4 force coordinates phi per plane (contact 0 d1, d2,
 * contact 1 d1, d2); GLPK indices are 1-based. Rows: the plane's 3
 * equations of motion E phi - U sdd - V x = Q, and for a cone plane the 4
 * rows +-phi_t - mu phi_n <= 0; phi_n >= 0 and the yaw box |phi| <= mu N are
 * column bounds. The total (all three planes): 14 columns, 17 rows. Built
 * from the fsa_plane_build output as planes.h defines it, not from planes.c. */
#define COL_SDD 1
#define COL_X 2
#define LP_MAX_COLS 14
#define LP_MAX_ROWS 17
#define LP_MAX_NZ 80
#define MASK_ALL 7u

typedef struct lp_data {
    int n_rows, n_cols, ne;
    int ia[1 + LP_MAX_NZ], ja[1 + LP_MAX_NZ];
    double ar[1 + LP_MAX_NZ];
    int row_type[1 + LP_MAX_ROWS];
    double row_lo[1 + LP_MAX_ROWS], row_hi[1 + LP_MAX_ROWS];
    int col_type[1 + LP_MAX_COLS];
    double col_lo[1 + LP_MAX_COLS], col_hi[1 + LP_MAX_COLS];
} lp_data;

static void lp_put(lp_data *d, int r, int c, double v)
{
    if (v != 0.0) {
        d->ne++;
        d->ia[d->ne] = r;
        d->ja[d->ne] = c;
        d->ar[d->ne] = v;
    }
}

static void lp_col(lp_data *d, int c, double lo, double hi)
{
    d->col_type[c] = lo == hi ? GLP_FX : (isinf(lo) && isinf(hi) ? GLP_FR : (isinf(hi) ? GLP_LO : GLP_DB));
    d->col_lo[c] = isinf(lo) ? 0.0 : lo;
    d->col_hi[c] = isinf(hi) ? 0.0 : hi;
}

static void lp_build(const fsa_vehicle *v, const fsa_plane_problem pp[FSA_PLANES], double box,
                     unsigned mask, lp_data *d)
{
    int p, row = 0, col = COL_X, i;
    d->ne = 0;
    lp_col(d, COL_SDD, -box, box);
    lp_col(d, COL_X, 0.0, v->v_max_mps * v->v_max_mps);
    for (p = 0; p < FSA_PLANES; ++p) {
        const fsa_plane_problem *q = &pp[p];
        double u[3], vv[3], g[3];
        int r, c0 = col + 1;
        if (!(mask & (1u << p))) {
            continue;
        }
        col += 4;
        u[0] = q->mass_kg * q->t.a; u[1] = q->mass_kg * q->t.b; u[2] = q->inertia_kgm2 * q->w_s;
        vv[0] = q->mass_kg * q->k.a; vv[1] = q->mass_kg * q->k.b; vv[2] = q->inertia_kgm2 * q->w_ss;
        g[0] = -q->mass_kg * q->g.a; g[1] = -q->mass_kg * q->g.b; g[2] = 0.0;
        for (r = 0; r < 3; ++r) {
            ++row;
            for (i = 0; i < 2; ++i) {
                const fsa_plane_contact *c = &q->contact[i];
                const fsa_vec2 *dd[2];
                int j;
                dd[0] = &c->d1;
                dd[1] = &c->d2;
                for (j = 0; j < 2; ++j) {
                    double e = r == 0 ? dd[j]->a : (r == 1 ? dd[j]->b : fsa_v2_cross(c->r, *dd[j]));
                    lp_put(d, row, c0 + 2 * i + j, e);
                }
            }
            lp_put(d, row, COL_SDD, -u[r]);
            lp_put(d, row, COL_X, -vv[r]);
            d->row_type[row] = GLP_FX;
            d->row_lo[row] = d->row_hi[row] = g[r];
        }
        for (i = 0; i < 2; ++i) {
            const fsa_plane_contact *c = &q->contact[i];
            int n1 = c0 + 2 * i, n2 = c0 + 2 * i + 1;
            if (q->friction == FSA_FRICTION_BOX) {
                lp_col(d, n1, -c->mu1 * c->load_n, c->mu1 * c->load_n);
                lp_col(d, n2, -c->mu2 * c->load_n, c->mu2 * c->load_n);
            } else {
                int sg;
                lp_col(d, n1, 0.0, INFINITY);
                lp_col(d, n2, -INFINITY, INFINITY);
                for (sg = -1; sg <= 1; sg += 2) {
                    ++row;
                    lp_put(d, row, n2, (double)sg);
                    lp_put(d, row, n1, -c->mu2);
                    d->row_type[row] = GLP_UP;
                    d->row_lo[row] = 0.0;
                    d->row_hi[row] = 0.0;
                }
            }
        }
    }
    d->n_rows = row;
    d->n_cols = col;
}

static void lp_load(glp_prob *lp, const lp_data *d)
{
    int i;
    for (i = 1; i <= d->n_rows; ++i) {
        glp_set_row_bnds(lp, i, d->row_type[i], d->row_lo[i], d->row_hi[i]);
    }
    for (i = 1; i <= d->n_cols; ++i) {
        glp_set_col_bnds(lp, i, d->col_type[i], d->col_lo[i], d->col_hi[i]);
    }
    glp_load_matrix(lp, d->ne, d->ia, d->ja, d->ar);
}

/* One simplex solve; retries from the standard basis if the warm basis
 * is unusable. Returns 1 optimal (value in *val), 0 infeasible, -1 error. */
static int lp_solve(glp_prob *lp, const glp_smcp *parm, double *val)
{
    int ret = glp_simplex(lp, parm), st;
    if (ret != 0) {
        glp_std_basis(lp);
        ret = glp_simplex(lp, parm);
    }
    if (ret != 0) {
        return -1;
    }
    st = glp_get_status(lp);
    if (st == GLP_OPT) {
        *val = glp_get_obj_val(lp);
        return 1;
    }
    return st == GLP_NOFEAS ? 0 : -1;
}

/* The 3 LPs: DSM^2 = max x; SSM from min and max sdd with x fixed to 0
 * (docs/model.md §Margins, eqs. 46-47; box-bound SSM reported as INFINITY, as fsa does). */
static int lp_margins(glp_prob *lp, const glp_smcp *parm, double box, double *dsm, double *ssm)
{
    double xmax = 0.0, lo = 0.0, hi = 0.0;
    int r;
    glp_set_obj_coef(lp, COL_SDD, 0.0);
    glp_set_obj_coef(lp, COL_X, 1.0);
    glp_set_obj_dir(lp, GLP_MAX);
    r = lp_solve(lp, parm, &xmax);
    *dsm = 0.0;
    *ssm = 0.0;
    if (r <= 0) {
        return r; /* 0: empty FSA */
    }
    *dsm = xmax > 0.0 ? sqrt(xmax) : 0.0;
    glp_set_col_bnds(lp, COL_X, GLP_FX, 0.0, 0.0);
    glp_set_obj_coef(lp, COL_X, 0.0);
    glp_set_obj_coef(lp, COL_SDD, 1.0);
    glp_set_obj_dir(lp, GLP_MIN);
    r = lp_solve(lp, parm, &lo);
    if (r < 0) {
        return -1;
    }
    if (r == 1) {
        glp_set_obj_dir(lp, GLP_MAX);
        if (lp_solve(lp, parm, &hi) != 1) {
            return -1;
        }
        if (hi > 0.0 && lo < 0.0) {
            *ssm = hi <= -lo ? hi : -lo;
            if (*ssm >= box * (1.0 - 1e-12)) {
                *ssm = INFINITY;
            }
        }
    }
    return 1;
}

/* Fresh problem: create, load, 3 solves (warm between them), delete. */
static int lp_fresh(const fsa_vehicle *v, const fsa_plane_problem pp[FSA_PLANES], double box,
                    unsigned mask, const glp_smcp *parm, double *dsm, double *ssm)
{
    lp_data d;
    glp_prob *lp;
    int r;
    lp_build(v, pp, box, mask, &d);
    lp = glp_create_prob();
    glp_add_rows(lp, d.n_rows);
    glp_add_cols(lp, d.n_cols);
    lp_load(lp, &d);
    r = lp_margins(lp, parm, box, dsm, ssm);
    glp_delete_prob(lp);
    return r;
}

static int build_planes(const fsa_vehicle *v, const fsa_path_point *pt, fsa_plane_problem pp[FSA_PLANES])
{
    int p;
    for (p = 0; p < FSA_PLANES; ++p) {
        if (fsa_plane_build(v, pt, (fsa_plane_id)p, &pp[p]) != FSA_OK) {
            return -1;
        }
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

static int bench_points(int reps, point_figs *f)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_options opt = fsa_options_default();
    static double fsa_dsm[MAX_PTS], fsa_ssm[MAX_PTS], fsa_pdsm[MAX_PTS][FSA_PLANES],
        fsa_pssm[MAX_PTS][FSA_PLANES];
    static double dsm[MAX_PTS], ssm[MAX_PTS], pdsm[MAX_PTS][FSA_PLANES], pssm[MAX_PTS][FSA_PLANES];
    double t[MAX_REPS], box = opt.sdd_box_mps2;
    glp_smcp parm;
    glp_prob *shared;
    int n, r, i, p, mode;
    if (build_scene(&v, &n) != 0 || n < 10) {
        fprintf(stderr, "fsa-bench: could not build the per-point scene\n");
        return -1;
    }
    memset(f, 0, sizeof *f);
    f->n_pts = n;
    f->dsm_min = f->ssm_min = INFINITY;
    f->dsm_max = f->ssm_max = -INFINITY;
    for (i = 0; i < n; ++i) {
        fsa_point_result res;
        if (fsa_eval_point(&v, &pts[i], &opt, &res) != FSA_OK) {
            fprintf(stderr, "fsa-bench: point %d: fsa_eval_point failed\n", i);
            return -1;
        }
        fsa_dsm[i] = res.m.dsm_mps;
        fsa_ssm[i] = res.m.ssm_mps2;
        for (p = 0; p < FSA_PLANES; ++p) {
            fsa_pdsm[i][p] = res.plane[p].m.dsm_mps;
            fsa_pssm[i][p] = res.plane[p].m.ssm_mps2;
            f->mean_hp[p] += (double)res.plane[p].n_hp / n;
        }
        f->mean_verts += (double)res.total.n / n;
        f->n_limited += res.m.dsm_mps < v.v_max_mps * (1.0 - 1e-9);
        f->n_empty += res.m.empty;
        f->dsm_min = fmin(f->dsm_min, res.m.dsm_mps);
        f->dsm_max = fmax(f->dsm_max, res.m.dsm_mps);
        f->ssm_min = fmin(f->ssm_min, res.m.ssm_mps2);
        f->ssm_max = fmax(f->ssm_max, res.m.ssm_mps2);
    }
    /* fsa_eval_point */
    for (r = 0; r < reps; ++r) {
        double t0 = now_ns(), acc = 0.0;
        for (i = 0; i < n; ++i) {
            fsa_point_result res;
            (void)fsa_eval_point(&v, &pts[i], &opt, &res);
            acc += res.m.dsm_mps + res.m.ssm_mps2;
        }
        t[r] = (now_ns() - t0) / n;
        sink += acc;
    }
    f->fsa_ns = stats_of(t, reps);
    /* the total alone, from public pieces */
    for (r = 0; r < reps; ++r) {
        double t0 = now_ns(), acc = 0.0;
        for (i = 0; i < n; ++i) {
            fsa_margins m = total_only(&v, &pts[i], &opt);
            acc += m.dsm_mps + m.ssm_mps2;
            dsm[i] = m.dsm_mps;
            ssm[i] = m.ssm_mps2;
        }
        t[r] = (now_ns() - t0) / n;
        sink += acc;
        for (i = 0; i < n; ++i) {
            f->dev_total_only = max_dev(f->dev_total_only, rel_dev(dsm[i], fsa_dsm[i]));
            f->dev_total_only = max_dev(f->dev_total_only, rel_dev(ssm[i], fsa_ssm[i]));
        }
    }
    f->total_only_ns = stats_of(t, reps);
    /* GLPK */
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    parm.presolve = GLP_OFF;
    glp_term_out(GLP_OFF);
    shared = glp_create_prob();
    glp_add_rows(shared, LP_MAX_ROWS);
    glp_add_cols(shared, LP_MAX_COLS);
    for (mode = 0; mode < LP_MODES; ++mode) {
        for (r = 0; r < reps; ++r) {
            double t0 = now_ns(), acc = 0.0;
            for (i = 0; i < n; ++i) {
                fsa_plane_problem pp[FSA_PLANES];
                int rc = build_planes(&v, &pts[i], pp);
                if (rc == 0 && mode == LP_REUSE) {
                    /* One problem object for every point: this point's
                     * coefficients replace the last one's; the last optimal
                     * basis is the warm start. */
                    lp_data d;
                    lp_build(&v, pp, box, MASK_ALL, &d);
                    lp_load(shared, &d);
                    rc = lp_margins(shared, &parm, box, &dsm[i], &ssm[i]);
                } else if (rc == 0) {
                    rc = lp_fresh(&v, pp, box, MASK_ALL, &parm, &dsm[i], &ssm[i]);
                    for (p = 0; mode == LP_FULL && rc >= 0 && p < FSA_PLANES; ++p) {
                        rc = lp_fresh(&v, pp, box, 1u << p, &parm, &pdsm[i][p], &pssm[i][p]);
                        acc += pdsm[i][p];
                    }
                }
                if (rc < 0) {
                    f->lp_errors++;
                    dsm[i] = ssm[i] = NAN;
                }
                acc += dsm[i] + ssm[i];
            }
            t[r] = (now_ns() - t0) / n;
            sink += acc;
            for (i = 0; i < n; ++i) {
                f->dev_dsm = max_dev(f->dev_dsm, rel_dev(dsm[i], fsa_dsm[i]));
                f->dev_ssm = max_dev(f->dev_ssm, rel_dev(ssm[i], fsa_ssm[i]));
                for (p = 0; mode == LP_FULL && p < FSA_PLANES; ++p) {
                    f->dev_plane_dsm = max_dev(f->dev_plane_dsm, rel_dev(pdsm[i][p], fsa_pdsm[i][p]));
                    f->dev_plane_ssm = max_dev(f->dev_plane_ssm, rel_dev(pssm[i][p], fsa_pssm[i][p]));
                }
            }
        }
        f->lp_ns[mode] = stats_of(t, reps);
    }
    glp_delete_prob(shared);
    return 0;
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

/* Time fsa_model_eval_total over the per-point scene for vehicle v. */
static stats time_model(const fsa_vehicle *v, int n, int reps)
{
    fsa_options opt = fsa_options_default();
    double t[MAX_REPS];
    int r, i;
    for (r = 0; r < reps; ++r) {
        double t0 = now_ns(), acc = 0.0;
        for (i = 0; i < n; ++i) {
            fsa_polygon poly;
            (void)fsa_model_eval_total(v, &pts[i], &sc_terrain, &opt, &x3_work, &poly, NULL, NULL);
            acc += poly.n;
        }
        t[r] = (now_ns() - t0) / n;
        sink += acc;
    }
    return stats_of(t, reps);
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
            "--constraints FILE  run the backward pass (fsa_reach_profile, x_end = 0) alone\n"
            "    on half-planes a*sdd + b*sd^2 + c <= 0 read from a CSV with the header\n"
            "    k,s,a,b,c: one half-plane a line, at grid point k (0, 1, 2, ... in order,\n"
            "    none missing) of arc length s (m, strictly increasing in k). sd^2 >= 0 is\n"
            "    implied; each point's polygon is the box |sdd| <= %g, 0 <= sd^2 <= %g\n"
            "    clipped by its half-planes. Blank lines and lines starting with # are\n"
            "    skipped. Prints the cap at s = 0, sqrt(max K_0), and the pass's time.\n"
            "    A malformed file: FILE:LINE: message, exit status 2.\n"
            "--profile F  with --constraints: write the CSV k,s,cap of sqrt(max K_k).\n"
            "--json       one JSON object instead of the tables.\n"
            "--reps N     repetitions per figure (1..%d, default %d).\n",
            DEFAULT_REPS, CSV_BOX_U, CSV_BOX_X, MAX_REPS, DEFAULT_REPS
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
    window_fig wx;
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
    if (bench_points(reps, &pf) != 0) {
        return 1;
    }
    bench_exact(pf.n_pts, reps, &xf);
    if (bench_window_model(256, step, cell, map_dim, reps, &x3_model, &wx) != 0) {
        return 1;
    }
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
            printf(", \"small\": %s", small_ok ? small_out : "null");
            printf(", \"targets\": {\"window_256_le_200us\": %s, \"lp_ratio_ge_50\": %s, "
                   "\"lp_full_ratio_ge_50\": %s}}\n",
                   w256 >= 0 && wf[w256].us.med <= 200.0 ? "true" : "false",
                   ratio >= 50.0 ? "true" : "false", ratio_full >= 50.0 ? "true" : "false");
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
        printf("governor update, fsa_governor_update (pose -> window -> FSA -> cap)\n");
        print_window_text(wf, nwf, step, cell, map_dim);
        print_default_text(&wdef);
        if (w256 >= 0) {
            printf("  256-point update median %.1f us (%.2f us/point), target <= 200 us: %s\n",
                   wf[w256].us.med, wf[w256].us.med / 256.0, wf[w256].us.med <= 200.0 ? "PASS" : "FAIL");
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
