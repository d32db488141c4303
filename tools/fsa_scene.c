/*
 * fsa-scene: write a test terrain (ESRI ASCII grid) and a CG ground-track
 * path (CSV) for a named scene.
 *
 *   fsa-scene NAME --asc FILE --path FILE [--res M] [--size-x M] [--size-y M]
 *             [--height M] [--width M] [--radius M] [--angle DEG]
 *             [--noise SIGMA --seed N --variance FILE] [--help]
 *
 * --noise SIGMA (m, default 0) adds seeded Gaussian height noise of standard
 * deviation SIGMA to every cell (tools/noise.h: the same world cell gets the
 * same deviate under the same --seed N, default 1, in every tool), and
 * --variance FILE writes the variance used (SIGMA^2 per cell, m^2) as an
 * .asc grid of the same shape (what fsa-analyze --terrain-variance reads).
 * Without --noise the output is unchanged to the byte.
 *
 * Options also accept the form --opt=VALUE. FILE "-" writes to stdout.
 *
 * Output formats
 *   .asc  header "ncols N", "nrows N", "xllcorner X", "yllcorner Y",
 *         "cellsize C", "NODATA_value -9999", then nrows lines of ncols
 *         heights (m), first data row northernmost. Each value is the scene's
 *         height at the cell centre x = xllcorner + cellsize/2 + i*cellsize,
 *         y = yllcorner + cellsize/2 + j*cellsize (j = 0 southernmost row).
 *         ncols = round(size_x/res), nrows = round(size_y/res), both in
 *         4..FSA_TERRAIN_MAX_DIM (8192). Heights are rounded to 1e-9 m and
 *         printed with "%.9g" (so far-field values like 3e-12 print as 0).
 *   .csv  header "x,y", then the CG ground track (m, world frame: x east,
 *         y north) as polyline vertices, printed with "%.15g" after rounding
 *         to 1e-9 m. The consumer fits a C2 cubic spline through them
 *         (docs/model.md §Path); vertices are 0.25 m apart on hill-crater, 0.5 m on the
 *         straight scenes, 2 degrees on flat-circle.
 *
 * Every terrain is an analytic function evaluated at cell centres, C1 or
 * smoother; every path vertex stays at least 3 m inside the map edges (the
 * tool checks and fails with exit 2 otherwise). Angles are degrees.
 *
 * Scenes and defaults (options not listed for a scene are rejected):
 *
 *   hill-crater  (like the paper's Fig. 10)  res 0.1, size 60 x 40,
 *                map x in [0, size_x], y in [0, size_y]; the 60 x 40 layout
 *                is centred in a larger map.
 *       --height 3    hill height (Gaussian, m)
 *       --width  6    hill sigma (m); hill centred at (17, 28)
 *       --radius 8    crater rim radius R (m), 6..10; floor 1.5 m * (R/8)
 *                     deep (Gaussian, sigma 0.55 R); rim ring 0.8 m * (R/8)
 *                     high, width 0.2 R (a Gaussian in r^2, smooth at the
 *                     centre); centred on the centre of the path's U-turn,
 *                     (43.498, 23.464) by default
 *       --angle  45   slope of the bank (deg). The bank is an east-west
 *                     scarp across the whole map centred at y = 9.5: a
 *                     smooth top-hat slope profile (difference of two tanh
 *                     edges 0.5 m wide, 3 m apart; its peak is
 *                     tanh(3) tan(angle) = 0.995 tan(angle)), dropping
 *                     3 tan(angle) m to the south; C-infinity. By default
 *                     tan(slope) > 0.8 for 8.347 < y < 10.653.
 *     Terrain z = hill + crater + bank; 0 on the upper terrace far from the
 *     features, -3 tan(angle) on the lower terrace (south).
 *     Path (serpentine, curvature continuous: C2 quintic blends between
 *     constant-curvature pieces, integrated with RK4): starts at x = 4 in
 *     the north-west heading south-east, turns left (radius 8, 45 deg) onto
 *     an eastward straight (y = 28) that crosses the hilltop (17, 28)
 *     exactly (a vertex, at horizontal arc length 14.894 m), enters the
 *     crater over its rim and makes a 180 deg right U-turn inside it
 *     (radius 0.5625 R = 4.5 m), leaves westward over the rim, turns left
 *     (radius 5, 90 deg) to head due south (x = 30.728) and descends the
 *     bank: tan of the slope along the path > 0.8 = mu_x over 2.3 m of
 *     horizontal arc length (74.39..76.69 m of 81.54 m, by default); it
 *     ends at y = 3.5 on the lower terrace. Curvature transitions are 2.5 m
 *     (start and last turns) and 3 m (U-turn) long. Elsewhere the slope
 *     along the path stays below tan 0.4 and the side slope below tan 0.36.
 *
 *   road-bump    flat ground with a cosine bump across a straight path,
 *                res 0.02, size 12 x 6, map centred on (0, 0)
 *       --height 0.1  bump height H (m)
 *       --width  0.5  bump length W along the path (m)
 *     z = H/2 (1 + cos(2 pi x / W)) for |x| < W/2, else 0 (C1).
 *     Path: y = 0 from x = -size_x/2 + 3 to size_x/2 - 3, heading east.
 *     (Default width 6 m rather than 4 m so the path is 3 m from the edges.)
 *
 *   flat-straight  level ground z = 0, res 0.1, size 30 x 10, centred on
 *                (0, 0). Path: y = 0 from x = -size_x/2 + 3 to size_x/2 - 3.
 *
 *   flat-circle  level ground z = 0, res 0.1, size (2 rho + 10) square,
 *                centred on (0, 0)
 *       --radius 8    CG radius rho (m)
 *     Path: circle of radius rho about (0, 0), counter-clockwise, a vertex
 *     every 2 degrees from the south point (0, -rho) (heading east) round to
 *     it again (181 vertices). The natural spline end conditions distort
 *     the curvature within a few vertices of the two ends.
 *
 *   slope-fall-line  plane z = tan(alpha) x, res 0.1, size 30 x 10, centred
 *                on (0, 0)
 *       --angle  15   slope alpha (deg)
 *     Path: y = 0, x from -size_x/2 + 3 to size_x/2 - 3: straight up the
 *     fall line (heading east, uphill). Reverse the CSV rows for downhill.
 *
 *   side-slope   plane z = tan(gamma) y, res 0.1, size 30 x 10, centred on
 *                (0, 0)
 *       --angle  20   side slope gamma (deg)
 *     Path: y = 0 heading east along the contour; uphill is to the left
 *     (north).
 *
 *   crest        cylindrical crest, axis along y (across the path), res 0.05,
 *                size 30 x 10, centred on (0, 0)
 *       --radius 5    R (m)
 *       --angle  30   half-angle theta of the cylindrical arc (deg)
 *     z = sqrt(R^2 - x^2) - R for |x| <= R sin(theta), continued by the
 *     tangent planes beyond (C1). Path: y = 0 over the top, heading east,
 *     x from -size_x/2 + 3 to size_x/2 - 3.
 *
 *   random       seeded by --seed N (default 1; the layout, apart from the
 *                --noise draws), res 0.05, size 40 x 16, centred on (0, 0)
 *       --height 0.06  bump height scale (m)
 *     z = six Gaussian hills (centres anywhere on the map, heights
 *     uniform in -1..1 m, sigma 3..6 m) + three cosine bumps across x
 *     (height --height x 0.5..1.5, length 0.6..1.2 m; one in each third of
 *     the path after a 6 m run-up). Path: x from -size_x/2 + 3 to
 *     size_x/2 - 3 every 0.5 m, y = A sin(2 pi x / lambda + phi) - y(start)
 *     with A 0.5..1.5 m, lambda 20..30 m, phi 0..2 pi (heading within 25
 *     deg of east, curvature radius >= 6.7 m).
 *
 * Exit status: 0 success; 1 I/O error; 2 usage error (unknown scene or
 * option, bad value, grid too small or large, path too close to an edge).
 *
 * Build: cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -Iinclude
 *        tools/fsa_scene.c -lm -o build/rel/fsa-scene
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fsa/config.h" /* FSA_TERRAIN_MAX_DIM only; no library link */
#include "noise.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MAX_DIM FSA_TERRAIN_MAX_DIM
#define EDGE_MARGIN 3.0   /* path vertices at least this far inside, m */

/* ---- options ---------------------------------------------------------- */

enum {
    O_HEIGHT = 1u << 0,
    O_WIDTH = 1u << 1,
    O_RADIUS = 1u << 2,
    O_ANGLE = 1u << 3
};

typedef enum {
    SC_HILL_CRATER,
    SC_ROAD_BUMP,
    SC_FLAT_STRAIGHT,
    SC_FLAT_CIRCLE,
    SC_SLOPE_FALL_LINE,
    SC_SIDE_SLOPE,
    SC_CREST,
    SC_RANDOM
} scene_id;

typedef struct scene_def {
    const char *name;
    scene_id id;
    unsigned allowed;  /* O_* bits accepted besides --res/--size-x/--size-y */
    double res, size_x, size_y, height, width, radius, angle_deg;
} scene_def;

/* size 0 = derived from other parameters (flat-circle). */
static const scene_def SCENES[] = {
    {"hill-crater", SC_HILL_CRATER, O_HEIGHT | O_WIDTH | O_RADIUS | O_ANGLE,
     0.1, 60.0, 40.0, 3.0, 6.0, 8.0, 45.0},
    {"road-bump", SC_ROAD_BUMP, O_HEIGHT | O_WIDTH,
     0.02, 12.0, 6.0, 0.1, 0.5, 0.0, 0.0},
    {"flat-straight", SC_FLAT_STRAIGHT, 0u,
     0.1, 30.0, 10.0, 0.0, 0.0, 0.0, 0.0},
    {"flat-circle", SC_FLAT_CIRCLE, O_RADIUS,
     0.1, 0.0, 0.0, 0.0, 0.0, 8.0, 0.0},
    {"slope-fall-line", SC_SLOPE_FALL_LINE, O_ANGLE,
     0.1, 30.0, 10.0, 0.0, 0.0, 0.0, 15.0},
    {"side-slope", SC_SIDE_SLOPE, O_ANGLE,
     0.1, 30.0, 10.0, 0.0, 0.0, 0.0, 20.0},
    {"crest", SC_CREST, O_RADIUS | O_ANGLE,
     0.05, 30.0, 10.0, 0.0, 0.0, 5.0, 30.0},
    {"random", SC_RANDOM, O_HEIGHT,
     0.05, 40.0, 16.0, 0.06, 0.0, 0.0, 0.0},
};
#define N_SCENES (sizeof SCENES / sizeof SCENES[0])

static void usage(FILE *f)
{
    fputs(
"usage: fsa-scene NAME --asc FILE --path FILE [--res M] [--size-x M]\n"
"                 [--size-y M] [--height M] [--width M] [--radius M]\n"
"                 [--angle DEG] [--noise SIGMA [--seed N] [--variance FILE]]\n"
"                 [--help]\n"
"\n"
"--noise SIGMA adds seeded Gaussian height noise (m) to every cell, --seed N\n"
"(default 1) picks it, --variance FILE writes the variance used (SIGMA^2,\n"
"m^2, per cell) as an .asc grid for fsa-analyze --terrain-variance.\n"
"\n"
"Writes a terrain (ESRI ASCII grid, cell-centre samples, first row north)\n"
"and the CG ground track (CSV \"x,y\", metres, x east, y north). FILE \"-\"\n"
"is stdout. Options may also be written --opt=VALUE.\n"
"\n"
"Scenes (defaults in brackets; other options are rejected):\n"
"  hill-crater      hill, crater and steep bank, serpentine path (Fig. 10)\n"
"                   --res [0.1] --size-x [60] --size-y [40]; map [0,X]x[0,Y]\n"
"                   --height hill height [3]  --width hill sigma [6]\n"
"                   --radius crater rim radius, 6..10 [8]\n"
"                   --angle bank slope (its plateau), deg [45]\n"
"  road-bump        cosine bump z = H/2 (1 + cos(2 pi x/W)), |x| < W/2\n"
"                   --res [0.02] --size-x [12] --size-y [6]\n"
"                   --height H [0.1]  --width W [0.5]\n"
"  flat-straight    level, straight path along y = 0\n"
"                   --res [0.1] --size-x [30] --size-y [10]\n"
"  flat-circle      level, CCW circle of CG radius rho about (0,0), 2 deg\n"
"                   --res [0.1] --size-x/--size-y [2 rho + 10] --radius [8]\n"
"  slope-fall-line  plane z = tan(alpha) x, path up the fall line (east)\n"
"                   --res [0.1] --size-x [30] --size-y [10] --angle [15]\n"
"  side-slope       plane z = tan(gamma) y, path along the contour (east,\n"
"                   uphill on the left)\n"
"                   --res [0.1] --size-x [30] --size-y [10] --angle [20]\n"
"  crest            z = sqrt(R^2 - x^2) - R for |x| <= R sin(theta), tangent\n"
"                   planes beyond; path over the top along y = 0\n"
"                   --res [0.05] --size-x [30] --size-y [10]\n"
"                   --radius R [5]  --angle theta [30]\n"
"  random           seeded (--seed [1]): 6 Gaussian hills (-1..1 m, sigma 3..6),\n"
"                   3 cosine bumps across the path (--height [0.06] x 0.5..1.5,\n"
"                   0.6..1.2 m long), path y = A sin(2 pi x/lambda + phi)\n"
"                   --res [0.05] --size-x [40] --size-y [16]\n"
"All scenes but hill-crater are centred on (0,0); straight paths run from\n"
"3 m inside the west edge to 3 m inside the east edge, heading east.\n"
"Exit status: 0 ok, 1 I/O error, 2 usage error.\n", f);
}

typedef struct params {
    const scene_def *scene;
    const char *asc_path, *csv_path, *var_path;
    double res, size_x, size_y, height, width, radius, angle_deg;
    double noise;       /* --noise: height noise sigma, m (0: none) */
    unsigned long seed; /* --seed */
    unsigned given; /* O_* bits given on the command line */
    int size_x_given, size_y_given;
} params;

/* The random scene's layout, drawn from --seed (build_random). */
#define RND_HILLS 6
#define RND_BUMPS 3
typedef struct random_scene {
    double hx[RND_HILLS], hy[RND_HILLS], hh[RND_HILLS], hs[RND_HILLS]; /* m */
    double bx[RND_BUMPS], bh[RND_BUMPS], bw[RND_BUMPS];                 /* m */
    double amp, wavelength, phase; /* path y = amp sin(2 pi x / wavelength + phase) */
} random_scene;

static int parse_num(const char *opt, const char *s, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !isfinite(v)) {
        fprintf(stderr, "fsa-scene: %s: not a number: '%s'\n", opt, s);
        return 0;
    }
    *out = v;
    return 1;
}

/* Returns 0 to continue, or an exit status (0 for --help via *done). */
static int parse_args(int argc, char **argv, params *p, int *done)
{
    const char *name = NULL;
    double res = 0, sx = 0, sy = 0, h = 0, w = 0, r = 0, a = 0;
    int have_res = 0;
    size_t k;
    int i;

    memset(p, 0, sizeof *p);
    p->seed = 1;
    *done = 0;
    for (i = 1; i < argc; ++i) {
        const char *arg = argv[i];
        const char *val = NULL;
        char opt[32];
        const char *eq;
        size_t len;

        if (arg[0] != '-' || arg[1] != '-') {
            if (strcmp(arg, "-h") == 0) {
                usage(stdout);
                *done = 1;
                return 0;
            }
            if (arg[0] == '-') {
                fprintf(stderr, "fsa-scene: unknown option '%s'\n", arg);
                return 2;
            }
            if (name != NULL) {
                fprintf(stderr, "fsa-scene: more than one scene name ('%s', "
                        "'%s')\n", name, arg);
                return 2;
            }
            name = arg;
            continue;
        }
        eq = strchr(arg, '=');
        len = eq ? (size_t)(eq - arg) : strlen(arg);
        if (len >= sizeof opt) {
            fprintf(stderr, "fsa-scene: unknown option '%s'\n", arg);
            return 2;
        }
        memcpy(opt, arg, len);
        opt[len] = '\0';
        if (strcmp(opt, "--help") == 0) {
            usage(stdout);
            *done = 1;
            return 0;
        }
        if (strcmp(opt, "--asc") && strcmp(opt, "--path") &&
            strcmp(opt, "--res") && strcmp(opt, "--size-x") &&
            strcmp(opt, "--size-y") && strcmp(opt, "--height") &&
            strcmp(opt, "--width") && strcmp(opt, "--radius") &&
            strcmp(opt, "--angle") && strcmp(opt, "--noise") &&
            strcmp(opt, "--seed") && strcmp(opt, "--variance")) {
            fprintf(stderr, "fsa-scene: unknown option '%s' (try --help)\n",
                    opt);
            return 2;
        }
        if (eq) {
            val = eq + 1;
        } else if (i + 1 < argc) {
            val = argv[++i];
        } else {
            fprintf(stderr, "fsa-scene: %s needs a value\n", opt);
            return 2;
        }
        if (strcmp(opt, "--asc") == 0) { p->asc_path = val; continue; }
        if (strcmp(opt, "--path") == 0) { p->csv_path = val; continue; }
        if (strcmp(opt, "--variance") == 0) { p->var_path = val; continue; }
        if (strcmp(opt, "--noise") == 0) {
            if (!parse_num(opt, val, &p->noise) || !(p->noise >= 0.0 && p->noise < 10.0)) {
                fprintf(stderr, "fsa-scene: --noise: '%s' is not a sigma in 0..10 m\n", val);
                return 2;
            }
            continue;
        }
        if (strcmp(opt, "--seed") == 0) {
            char *end;
            errno = 0;
            p->seed = strtoul(val, &end, 10);
            if (end == val || *end != '\0' || errno != 0) {
                fprintf(stderr, "fsa-scene: --seed: '%s' is not a whole number\n", val);
                return 2;
            }
            continue;
        }
        if (strcmp(opt, "--res") == 0) {
            if (!parse_num(opt, val, &res)) return 2;
            have_res = 1;
        } else if (strcmp(opt, "--size-x") == 0) {
            if (!parse_num(opt, val, &sx)) return 2;
            p->size_x_given = 1;
        } else if (strcmp(opt, "--size-y") == 0) {
            if (!parse_num(opt, val, &sy)) return 2;
            p->size_y_given = 1;
        } else if (strcmp(opt, "--height") == 0) {
            if (!parse_num(opt, val, &h)) return 2;
            p->given |= O_HEIGHT;
        } else if (strcmp(opt, "--width") == 0) {
            if (!parse_num(opt, val, &w)) return 2;
            p->given |= O_WIDTH;
        } else if (strcmp(opt, "--radius") == 0) {
            if (!parse_num(opt, val, &r)) return 2;
            p->given |= O_RADIUS;
        } else { /* --angle */
            if (!parse_num(opt, val, &a)) return 2;
            p->given |= O_ANGLE;
        }
    }

    if (name == NULL) {
        fputs("fsa-scene: no scene name given\n", stderr);
        usage(stderr);
        return 2;
    }
    for (k = 0; k < N_SCENES; ++k)
        if (strcmp(SCENES[k].name, name) == 0) break;
    if (k == N_SCENES) {
        fprintf(stderr, "fsa-scene: unknown scene '%s'; scenes:", name);
        for (k = 0; k < N_SCENES; ++k) fprintf(stderr, " %s", SCENES[k].name);
        fputc('\n', stderr);
        return 2;
    }
    p->scene = &SCENES[k];
    if (p->given & ~p->scene->allowed) {
        static const char *const names[] = {"--height", "--width", "--radius",
                                            "--angle"};
        unsigned bad = p->given & ~p->scene->allowed;
        int b;
        for (b = 0; b < 4; ++b)
            if (bad & (1u << b))
                fprintf(stderr, "fsa-scene: %s has no meaning for scene "
                        "'%s'\n", names[b], name);
        return 2;
    }
    if (p->asc_path == NULL || p->csv_path == NULL) {
        fputs("fsa-scene: both --asc FILE and --path FILE are required\n",
              stderr);
        return 2;
    }

    p->res = have_res ? res : p->scene->res;
    p->height = (p->given & O_HEIGHT) ? h : p->scene->height;
    p->width = (p->given & O_WIDTH) ? w : p->scene->width;
    p->radius = (p->given & O_RADIUS) ? r : p->scene->radius;
    p->angle_deg = (p->given & O_ANGLE) ? a : p->scene->angle_deg;
    if (p->scene->id == SC_FLAT_CIRCLE) {
        p->size_x = p->size_x_given ? sx : 2.0 * p->radius + 10.0;
        p->size_y = p->size_y_given ? sy : 2.0 * p->radius + 10.0;
    } else {
        p->size_x = p->size_x_given ? sx : p->scene->size_x;
        p->size_y = p->size_y_given ? sy : p->scene->size_y;
    }
    return 0;
}

static int check_range(const char *what, double v, double lo, double hi,
                       int lo_open)
{
    if ((lo_open ? v <= lo : v < lo) || v > hi) {
        fprintf(stderr, "fsa-scene: %s = %g out of range %s%g, %g]\n", what,
                v, lo_open ? "(" : "[", lo, hi);
        return 0;
    }
    return 1;
}

static int validate(const params *p)
{
    int ok = 1;
    ok &= check_range("--res", p->res, 0.0, 10.0, 1);
    ok &= check_range("--size-x", p->size_x, 0.0, 1e5, 1);
    ok &= check_range("--size-y", p->size_y, 0.0, 1e5, 1);
    switch (p->scene->id) {
    case SC_HILL_CRATER:
        ok &= check_range("--height", p->height, 0.0, 20.0, 0);
        ok &= check_range("--width", p->width, 0.5, 20.0, 0);
        ok &= check_range("--radius", p->radius, 6.0, 10.0, 0);
        ok &= check_range("--angle", p->angle_deg, 0.0, 80.0, 0);
        break;
    case SC_ROAD_BUMP:
        ok &= check_range("--height", p->height, -2.0, 2.0, 0);
        ok &= check_range("--width", p->width, 0.0, 100.0, 1);
        break;
    case SC_FLAT_CIRCLE:
        ok &= check_range("--radius", p->radius, 0.0, 1e4, 1);
        break;
    case SC_SLOPE_FALL_LINE:
    case SC_SIDE_SLOPE:
        ok &= check_range("--angle", p->angle_deg, -80.0, 80.0, 0);
        break;
    case SC_CREST:
        ok &= check_range("--radius", p->radius, 0.0, 1e4, 1);
        ok &= check_range("--angle", p->angle_deg, 0.0, 89.0, 1);
        break;
    case SC_RANDOM:
        ok &= check_range("--height", p->height, 0.0, 0.5, 0);
        ok &= check_range("--size-x", p->size_x, 20.0, 1e5, 0);
        ok &= check_range("--size-y", p->size_y, 10.0, 1e5, 0);
        break;
    case SC_FLAT_STRAIGHT:
        break;
    }
    return ok;
}

/* ---- path building ---------------------------------------------------- */

typedef struct path {
    double *xy; /* x0, y0, x1, y1, ... */
    int n, cap;
} path;

static int path_push(path *pa, double x, double y)
{
    if (pa->n == pa->cap) {
        int cap = pa->cap ? 2 * pa->cap : 256;
        double *q = realloc(pa->xy, (size_t)cap * 2 * sizeof *q);
        if (q == NULL) return 0;
        pa->xy = q;
        pa->cap = cap;
    }
    pa->xy[2 * pa->n] = x;
    pa->xy[2 * pa->n + 1] = y;
    pa->n++;
    return 1;
}

/* Straight path from (x0, y) to (x1, y), vertices every `step` m or less. */
static int path_straight(path *pa, double x0, double x1, double y,
                         double step)
{
    int n = (int)ceil((x1 - x0) / step - 1e-9), i;
    if (n < 1) n = 1;
    for (i = 0; i <= n; ++i)
        if (!path_push(pa, x0 + (x1 - x0) * i / n, y)) return 0;
    return 1;
}

/*
 * Curvature-profile path: pieces of horizontal arc length len over which
 * the curvature goes from k0 to k1 with the quintic smoothstep
 * 6t^5 - 15t^4 + 10t^3 (C2 at the joints), constant if k0 == k1.
 * Heading and position are integrated with RK4.
 */
typedef struct piece { double len, k0, k1; } piece;

typedef struct pose2 { double x, y, th; } pose2;

static double smooth5(double t)
{
    if (t <= 0.0) return 0.0;
    if (t >= 1.0) return 1.0;
    return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

static double piece_kappa(const piece *pc, double u)
{
    return pc->k0 + (pc->k1 - pc->k0) * smooth5(u / pc->len);
}

static void rk4(const piece *pc, double u, double h, pose2 *s)
{
    double k1t = piece_kappa(pc, u);
    double k2t = piece_kappa(pc, u + 0.5 * h);
    double k4t = piece_kappa(pc, u + h);
    double th1 = s->th;
    double th2 = s->th + 0.5 * h * k1t;
    double th3 = s->th + 0.5 * h * k2t;
    double th4 = s->th + h * k2t;
    s->x += h / 6.0 * (cos(th1) + 2.0 * cos(th2) + 2.0 * cos(th3) + cos(th4));
    s->y += h / 6.0 * (sin(th1) + 2.0 * sin(th2) + 2.0 * sin(th3) + sin(th4));
    s->th += h / 6.0 * (k1t + 4.0 * k2t + k4t);
}

/*
 * Integrate one piece from state *s at running arc length *sig, pushing a
 * vertex each time sig crosses a multiple of `spacing` (exactly on it).
 */
static int run_piece(path *pa, const piece *pc, pose2 *s, double *sig,
                     double spacing)
{
    const double hmax = 0.005;
    double u = 0.0;
    while (u < pc->len - 1e-12) {
        double next = (floor(*sig / spacing + 1e-9) + 1.0) * spacing;
        double seg = next - *sig;
        int hit = 1, n, i;
        double h;
        if (seg > pc->len - u) { seg = pc->len - u; hit = 0; }
        if (fabs(seg - (next - *sig)) < 1e-12) hit = 1;
        n = (int)ceil(seg / hmax);
        if (n < 1) n = 1;
        h = seg / n;
        for (i = 0; i < n; ++i) {
            rk4(pc, u, h, s);
            u += h;
        }
        *sig += seg;
        if (hit) {
            *sig = next; /* kill drift */
            if (!path_push(pa, s->x, s->y)) return 0;
        }
    }
    return 1;
}

/* The hill-crater layout (computed once; crater centre follows the path). */
typedef struct hill_crater {
    double hx, hy, hh, hs;          /* hill centre, height, sigma */
    double cx, cy, cr;              /* crater centre, rim radius */
    double c_depth, c_sig, c_rimh, c_rimw;
    double b_y, b_tan, b_len, b_w;  /* bank centre y, max slope, length, edge */
} hill_crater;

static int build_hill_crater(const params *p, hill_crater *hc, path *pa)
{
    const double spacing = 0.25;
    const double ox = 0.5 * (p->size_x - 60.0), oy = 0.5 * (p->size_y - 40.0);
    const double r_start = 8.0, r_u = 0.5625 * p->radius, r_l = 5.0;
    const double y_end = 3.5 + oy, x_start = 4.0 + ox;
    path back = {NULL, 0, 0};
    pose2 s;
    double sig;
    int i;

    hc->hx = 17.0 + ox;
    hc->hy = 28.0 + oy;
    hc->hh = p->height;
    hc->hs = p->width;
    hc->cr = p->radius;
    hc->c_depth = 1.5 * p->radius / 8.0;
    hc->c_sig = 0.55 * p->radius;
    hc->c_rimh = 0.8 * p->radius / 8.0;
    hc->c_rimw = 0.2 * p->radius;
    hc->b_y = 9.5 + oy;
    hc->b_tan = tan(p->angle_deg * DEG);
    hc->b_len = 3.0;
    hc->b_w = 0.5;

    /* Backward from the hilltop (heading west): straight 4 m, then the
     * start turn traversed in reverse (a right turn of 45 deg, radius 8),
     * then straight until x <= x_start. */
    {
        const double kk = -1.0 / r_start, tr = 2.5;
        piece pcs[4];
        pcs[0].len = 3.0; pcs[0].k0 = 0.0; pcs[0].k1 = 0.0;
        pcs[1].len = tr; pcs[1].k0 = 0.0; pcs[1].k1 = kk;
        pcs[2].len = (PI / 4.0) / fabs(kk) - tr; pcs[2].k0 = kk;
        pcs[2].k1 = kk;
        pcs[3].len = tr; pcs[3].k0 = kk; pcs[3].k1 = 0.0;
        s.x = hc->hx; s.y = hc->hy; s.th = PI; sig = 0.0;
        if (!path_push(&back, s.x, s.y)) goto oom;
        for (i = 0; i < 4; ++i)
            if (!run_piece(&back, &pcs[i], &s, &sig, spacing)) goto oom;
        /* heading is now 3 pi / 4 (north-west): straight to x_start */
        {
            piece st;
            double d = (s.x - x_start) / cos(PI / 4.0);
            st.len = d;
            st.k0 = st.k1 = 0.0;
            if (d > 0 && !run_piece(&back, &st, &s, &sig, spacing)) goto oom;
            /* make sure the final vertex is the end point */
            if (back.xy[2 * back.n - 2] != s.x) {
                double lx = back.xy[2 * back.n - 2], ly = back.xy[2 * back.n - 1];
                if (hypot(s.x - lx, s.y - ly) < 0.5 * spacing) back.n--;
                if (!path_push(&back, s.x, s.y)) goto oom;
            }
        }
        for (i = back.n - 1; i >= 1; --i)
            if (!path_push(pa, back.xy[2 * i], back.xy[2 * i + 1])) goto oom;
        free(back.xy);
        back.xy = NULL;
    }

    /* Forward from the hilltop (heading east). */
    {
        const double tr_u = 3.0, tr_l = 2.5;
        const double ku = -1.0 / r_u, kl = 1.0 / r_l;
        piece pcs[9];
        double half_arc = 0.5 * (PI / fabs(ku) - tr_u);
        pcs[0].len = 25.0; pcs[0].k0 = 0.0; pcs[0].k1 = 0.0;
        pcs[1].len = tr_u; pcs[1].k0 = 0.0; pcs[1].k1 = ku;
        pcs[2].len = half_arc; pcs[2].k0 = ku; pcs[2].k1 = ku;
        pcs[3] = pcs[2];
        pcs[4].len = tr_u; pcs[4].k0 = ku; pcs[4].k1 = 0.0;
        pcs[5].len = 5.0; pcs[5].k0 = 0.0; pcs[5].k1 = 0.0;
        pcs[6].len = tr_l; pcs[6].k0 = 0.0; pcs[6].k1 = kl;
        pcs[7].len = (PI / 2.0) / kl - tr_l; pcs[7].k0 = kl; pcs[7].k1 = kl;
        pcs[8].len = tr_l; pcs[8].k0 = kl; pcs[8].k1 = 0.0;
        s.x = hc->hx; s.y = hc->hy; s.th = 0.0; sig = 0.0;
        if (!path_push(pa, s.x, s.y)) goto oom;
        for (i = 0; i < 9; ++i) {
            if (!run_piece(pa, &pcs[i], &s, &sig, spacing)) goto oom;
            if (i == 2) { /* mid U-turn: centre of curvature, to the right */
                hc->cx = s.x + sin(s.th) / fabs(ku);
                hc->cy = s.y - cos(s.th) / fabs(ku);
            }
        }
        /* heading is now -pi/2 (south): straight down the bank to y_end */
        {
            piece st;
            st.len = s.y - y_end;
            st.k0 = st.k1 = 0.0;
            if (st.len > 0 && !run_piece(pa, &st, &s, &sig, spacing))
                goto oom;
            if (pa->xy[2 * pa->n - 1] != s.y) {
                double lx = pa->xy[2 * pa->n - 2], ly = pa->xy[2 * pa->n - 1];
                if (hypot(s.x - lx, s.y - ly) < 0.5 * spacing) pa->n--;
                if (!path_push(pa, s.x, s.y)) goto oom;
            }
        }
    }
    return 1;
oom:
    free(back.xy);
    return 0;
}

/* ---- terrains --------------------------------------------------------- */

/* ln cosh(a), without overflow. */
static double lncosh(double a)
{
    a = fabs(a);
    return a + log1p(exp(-2.0 * a)) - log(2.0);
}

static double z_hill_crater(const hill_crater *hc, double x, double y)
{
    double dx = x - hc->hx, dy = y - hc->hy;
    double z = hc->hh * exp(-(dx * dx + dy * dy) / (2.0 * hc->hs * hc->hs));
    double r2, q, u;
    dx = x - hc->cx;
    dy = y - hc->cy;
    r2 = dx * dx + dy * dy;
    /* crater: Gaussian floor and a rim ring, both functions of r^2 so the
     * surface is smooth at the centre too. */
    z -= hc->c_depth * exp(-r2 / (2.0 * hc->c_sig * hc->c_sig));
    q = (r2 - hc->cr * hc->cr) / (2.0 * hc->cr * hc->c_rimw);
    z += hc->c_rimh * exp(-q * q);
    /* bank: slope profile dz/du = -tan/2 [tanh((u+l/2)/w) - tanh((u-l/2)/w)]
     * with u = b_y - y (distance south of the bank centre). */
    u = hc->b_y - y;
    z += -0.5 * hc->b_tan * hc->b_w *
             (lncosh((u + 0.5 * hc->b_len) / hc->b_w) -
              lncosh((u - 0.5 * hc->b_len) / hc->b_w)) -
         0.5 * hc->b_tan * hc->b_len;
    return z;
}

/* ---- the random scene ---------------------------------------------- */

/* Uniform deviate in [lo, hi) number k of the scene's draws under seed
 * (noise.h's mixer on a stream apart from the height noise's cells). */
static double rnd_uniform(unsigned long seed, int k, double lo, double hi)
{
    uint64_t h = fsa_noise_mix(fsa_noise_mix((uint64_t)seed ^ 0x52414E44ULL) ^ (uint64_t)k);
    return lo + (hi - lo) * (double)(h >> 11) * (1.0 / 9007199254740992.0);
}

/* Six Gaussian hills anywhere on the map (heights -1..1 m, sigma 3..6 m:
 * slopes under about 0.2), three cosine bumps across the path after a 6 m
 * run-up, one in each third of the rest (height --height x 0.5..1.5,
 * length 0.6..1.2 m), and a path y = A sin(2 pi x / lambda + phi) with A
 * 0.5..1.5 m and lambda 20..30 m (radius of curvature >= 6.8 m). */
static int build_random(const params *p, random_scene *r, path *pa, double xll, double yll,
                        double xa, double xb)
{
    int k, n, q = 0;
    double x, len = xb - xa - 9.0;
    for (k = 0; k < RND_HILLS; ++k) {
        r->hx[k] = rnd_uniform(p->seed, q++, xll, xll + p->size_x);
        r->hy[k] = rnd_uniform(p->seed, q++, yll, yll + p->size_y);
        r->hh[k] = rnd_uniform(p->seed, q++, -1.0, 1.0);
        r->hs[k] = rnd_uniform(p->seed, q++, 3.0, 6.0);
    }
    for (k = 0; k < RND_BUMPS; ++k) {
        r->bw[k] = rnd_uniform(p->seed, q++, 0.6, 1.2);
        r->bh[k] = p->height * rnd_uniform(p->seed, q++, 0.5, 1.5);
        r->bx[k] = xa + 6.0 + len * (k + rnd_uniform(p->seed, q++, 0.1, 0.9)) / RND_BUMPS;
    }
    r->amp = rnd_uniform(p->seed, q++, 0.5, 1.5);
    r->wavelength = rnd_uniform(p->seed, q++, 20.0, 30.0);
    r->phase = rnd_uniform(p->seed, q++, 0.0, 2.0 * PI);
    n = (int)floor((xb - xa) / 0.5 + 1e-9);
    for (k = 0; k <= n; ++k) {
        double y0 = r->amp * sin(2.0 * PI * xa / r->wavelength + r->phase);
        x = xa + 0.5 * k;
        if (!path_push(pa, x, r->amp * sin(2.0 * PI * x / r->wavelength + r->phase) - y0)) {
            return 0;
        }
    }
    return 1;
}

static double z_random(const random_scene *r, double x, double y)
{
    double z = 0.0;
    int k;
    for (k = 0; k < RND_HILLS; ++k) {
        double dx = x - r->hx[k], dy = y - r->hy[k];
        z += r->hh[k] * exp(-0.5 * (dx * dx + dy * dy) / (r->hs[k] * r->hs[k]));
    }
    for (k = 0; k < RND_BUMPS; ++k) {
        double u = x - r->bx[k];
        if (fabs(u) < 0.5 * r->bw[k]) {
            z += 0.5 * r->bh[k] * (1.0 + cos(2.0 * PI * u / r->bw[k]));
        }
    }
    return z;
}

static double z_scene(const params *p, const hill_crater *hc,
                      const random_scene *rs, double x, double y)
{
    switch (p->scene->id) {
    case SC_RANDOM:
        return z_random(rs, x, y);
    case SC_HILL_CRATER:
        return z_hill_crater(hc, x, y);
    case SC_ROAD_BUMP:
        if (fabs(x) < 0.5 * p->width)
            return 0.5 * p->height * (1.0 + cos(2.0 * PI * x / p->width));
        return 0.0;
    case SC_SLOPE_FALL_LINE:
        return tan(p->angle_deg * DEG) * x;
    case SC_SIDE_SLOPE:
        return tan(p->angle_deg * DEG) * y;
    case SC_CREST: {
        double R = p->radius, th = p->angle_deg * DEG;
        double x1 = R * sin(th), ax = fabs(x);
        if (ax <= x1) return sqrt(R * R - x * x) - R;
        return R * cos(th) - R - tan(th) * (ax - x1);
    }
    case SC_FLAT_STRAIGHT:
    case SC_FLAT_CIRCLE:
        return 0.0;
    }
    return 0.0;
}

/* ---- output ----------------------------------------------------------- */

static double round9(double v)
{
    v = floor(v * 1e9 + 0.5) / 1e9;
    return v == 0.0 ? 0.0 : v; /* no "-0" */
}

static FILE *open_out(const char *name)
{
    FILE *f = strcmp(name, "-") == 0 ? stdout : fopen(name, "w");
    if (f == NULL)
        fprintf(stderr, "fsa-scene: cannot write '%s': %s\n", name,
                strerror(errno));
    return f;
}

static int close_out(FILE *f, const char *name)
{
    int bad = ferror(f);
    if (f == stdout) bad |= fflush(f) != 0;
    else bad |= fclose(f) != 0;
    if (bad) fprintf(stderr, "fsa-scene: error writing '%s'\n", name);
    return !bad;
}

int main(int argc, char **argv)
{
    params p;
    hill_crater hc;
    random_scene rs;
    path pa = {NULL, 0, 0};
    int done, rc, i, j;
    long nc, nr;
    double xll, yll, res, step;
    FILE *f;

    rc = parse_args(argc, argv, &p, &done);
    if (rc != 0) return rc;
    if (done) return 0;
    if (!validate(&p)) return 2;

    res = p.res;
    nc = lround(p.size_x / res);
    nr = lround(p.size_y / res);
    if (nc < 4 || nr < 4 || nc > MAX_DIM || nr > MAX_DIM) {
        fprintf(stderr, "fsa-scene: grid %ld x %ld cells; each side must be "
                "4..%d cells (change --res or --size-x/--size-y)\n", nc, nr,
                MAX_DIM);
        return 2;
    }
    if (p.scene->id == SC_HILL_CRATER) {
        xll = 0.0;
        yll = 0.0;
    } else {
        xll = round9(-0.5 * (double)nc * res);
        yll = round9(-0.5 * (double)nr * res);
    }

    /* path */
    memset(&hc, 0, sizeof hc);
    memset(&rs, 0, sizeof rs);
    step = 0.5;
    {
        double xa = xll + EDGE_MARGIN, xb = xll + (double)nc * res - EDGE_MARGIN;
        int ok = 1;
        switch (p.scene->id) {
        case SC_HILL_CRATER:
            ok = build_hill_crater(&p, &hc, &pa);
            break;
        case SC_RANDOM:
            ok = build_random(&p, &rs, &pa, xll, yll, xa, xb);
            break;
        case SC_FLAT_CIRCLE:
            for (i = 0; i <= 180 && ok; ++i) {
                double a = -0.5 * PI + (i % 180) * 2.0 * DEG;
                ok = path_push(&pa, p.radius * cos(a), p.radius * sin(a));
            }
            break;
        default:
            if (xb <= xa) {
                fputs("fsa-scene: map too short for a path 3 m inside both "
                      "edges\n", stderr);
                return 2;
            }
            ok = path_straight(&pa, xa, xb, 0.0, step);
            break;
        }
        if (!ok) {
            fputs("fsa-scene: out of memory\n", stderr);
            free(pa.xy);
            return 1;
        }
    }
    /* every vertex at least 3 m inside the map */
    {
        double x0 = xll + EDGE_MARGIN - 1e-9, y0 = yll + EDGE_MARGIN - 1e-9;
        double x1 = xll + (double)nc * res - EDGE_MARGIN + 1e-9;
        double y1 = yll + (double)nr * res - EDGE_MARGIN + 1e-9;
        for (i = 0; i < pa.n; ++i) {
            double x = pa.xy[2 * i], y = pa.xy[2 * i + 1];
            if (x < x0 || x > x1 || y < y0 || y > y1) {
                fprintf(stderr, "fsa-scene: path vertex %d (%.3f, %.3f) is "
                        "less than %.0f m inside the map [%g, %g] x [%g, %g];"
                        " enlarge --size-x/--size-y\n", i, x, y, EDGE_MARGIN,
                        xll, xll + (double)nc * res, yll,
                        yll + (double)nr * res);
                free(pa.xy);
                return 2;
            }
        }
    }

    /* terrain */
    f = open_out(p.asc_path);
    if (f == NULL) { free(pa.xy); return 1; }
    fprintf(f, "ncols %ld\nnrows %ld\nxllcorner %.15g\nyllcorner %.15g\n"
            "cellsize %.15g\nNODATA_value -9999\n", nc, nr, xll, yll, res);
    for (j = (int)nr - 1; j >= 0; --j) {
        double y = yll + res * (j + 0.5);
        for (i = 0; i < (int)nc; ++i) {
            double x = xll + res * (i + 0.5);
            double z = z_scene(&p, &hc, &rs, x, y);
            if (p.noise > 0.0) {
                z += p.noise * fsa_noise_gauss(p.seed, fsa_noise_index(x, res),
                                               fsa_noise_index(y, res));
            }
            fprintf(f, i ? " %.9g" : "%.9g", round9(z));
        }
        fputc('\n', f);
    }
    if (!close_out(f, p.asc_path)) { free(pa.xy); return 1; }
    if (p.var_path != NULL) {
        f = open_out(p.var_path);
        if (f == NULL) { free(pa.xy); return 1; }
        fprintf(f, "ncols %ld\nnrows %ld\nxllcorner %.15g\nyllcorner %.15g\n"
                "cellsize %.15g\nNODATA_value -9999\n", nc, nr, xll, yll, res);
        for (j = (int)nr - 1; j >= 0; --j) {
            for (i = 0; i < (int)nc; ++i)
                fprintf(f, i ? " %.9g" : "%.9g", p.noise * p.noise);
            fputc('\n', f);
        }
        if (!close_out(f, p.var_path)) { free(pa.xy); return 1; }
    }

    f = open_out(p.csv_path);
    if (f == NULL) { free(pa.xy); return 1; }
    fputs("x,y\n", f);
    for (i = 0; i < pa.n; ++i)
        fprintf(f, "%.15g,%.15g\n", round9(pa.xy[2 * i]),
                round9(pa.xy[2 * i + 1]));
    free(pa.xy);
    if (!close_out(f, p.csv_path)) return 1;
    return 0;
}
