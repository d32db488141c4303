/* fsa-analyze: stability margins along a path over a heightmap.
 *
 * Reads a terrain (.asc), a path (CSV) and a vehicle (INI), runs the core
 * pipeline (spline fit, resampling, poses, differentiation, per-point FSA)
 * and writes one CSV row per path point; optionally the FSA polygons at one
 * point. Exit 0 on success (nothing on stderr), 2 on bad input or usage,
 * 1 on internal failure. See usage_text for the formats. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fsa/fsa.h"
#include "fsa/model.h"
#include "fsa/reach.h"
#include "fsa/surface.h"
#include "fsa_files.h"

#define PROG "fsa-analyze"
#define EXIT_INTERNAL 1
#define EXIT_INPUT 2
#define ARGS_HELP (-1)
/* Resampling guard: ~400 bytes a point, so at most about 4 GB. */
#define MAX_POINTS 10000000.0

static const char usage_text[] =
    "Usage: " PROG " --terrain FILE --path FILE --vehicle FILE [options]\n"
    "\n"
    "Dynamic and static stability margins (Mann & Shiller quasi-3D FSA) at\n"
    "every sample of a path driven over a heightmap.\n"
    "\n"
    "Options:\n"
    "  --terrain FILE   heightmap, ESRI ASCII grid (.asc): header keys ncols,\n"
    "                   nrows (4..8192), xllcorner|xllcenter, yllcorner|yllcenter,\n"
    "                   cellsize (m), optional NODATA_value (cells become unknown);\n"
    "                   then nrows lines of ncols heights (m), northernmost first;\n"
    "                   values are samples at cell centres\n"
    "  --path FILE      path CSV: header line 'x,y', then one vertex per line,\n"
    "                   world x east, y north (m); >= 2 vertices, no vertex equal\n"
    "                   to the previous one; the CG ground track follows a C2\n"
    "                   cubic spline through them\n"
    "  --vehicle FILE   vehicle INI: section [vehicle] with all of mass (kg),\n"
    "                   wheelbase, track, cg_behind_front, cg_height (m),\n"
    "                   ixx, iyy, izz (kg m^2), mu_x, mu_y, v_max (m/s); optional\n"
    "                   model = quasi3d | exact3d, and for exact3d contacts =\n"
    "                   tricycle | four, friction = inscribed | circumscribed,\n"
    "                   friction_sides = 3..8, gyroscopic = 0 | 1; optional\n"
    "                   wheel_radius (m, default 0: point contacts; each wheel\n"
    "                   then a ball of that radius, and a kink column);\n"
    "                   optional load_reserve (0 .. 0.5, default 0: the\n"
    "                   fraction of each wheel's static load kept as normal\n"
    "                   force, docs/model.md §Load reserve)\n"
    "  --step M         resampling step along the path, horizontal metres\n"
    "                   (default 0.1)\n"
    "  --out FILE       margins CSV (default: standard output)\n"
    "  --fsa-at S       also write the FSA polygons at the point nearest arc\n"
    "                   length S (m) ...\n"
    "  --fsa-out FILE   ... to FILE (both options or neither)\n"
    "  --model M        quasi3d | exact3d | both (default: the vehicle file's\n"
    "                   model, quasi3d when it names none). quasi3d: the paper's\n"
    "                   three planes; exact3d: the exact 3-D rigid-body FSA\n"
    "                   (contacts, friction pyramid, sides, gyroscopic term from\n"
    "                   the vehicle file): dsm, ssm, v_cap, status and v_const\n"
    "                   are its own and the per-plane columns stay empty; both:\n"
    "                   the quasi3d columns, then dsm_exact3d,ssm_exact3d,\n"
    "                   v_const_exact3d,v_cap_exact3d,status_exact3d last\n"
    "  --v-const        append the columns\n"
    "                   v_const_pitch,v_const_roll,v_const_yaw,v_const after\n"
    "                   status (see below); without it the header is exactly\n"
    "                   the one shown below\n"
    "  --terrain-sigma S   the heights are measurements with noise of standard\n"
    "                   deviation S (m, >= 0; 0 with no positive variance is an\n"
    "                   exact map: today's rows, unc_* all 0) per cell: the\n"
    "                   surface is estimated\n"
    "                   with its standard errors (fsa/surface.h: local quadratic\n"
    "                   fits, ICI scale choice) and the FSA holds for any terrain\n"
    "                   within --terrain-confidence standard errors; appends the\n"
    "                   columns unc_k,unc_w_ss_roll,unc_w_ss_pitch,unc_tilt (the\n"
    "                   interval half-widths used: 1/m, rad/m^2, rad/m^2, rad)\n"
    "  --terrain-variance FILE  per-cell height variance (m^2), an .asc grid of\n"
    "                   the terrain's shape; NODATA cells take --terrain-sigma^2\n"
    "                   (0 without it); implies the noisy-map analysis\n"
    "  --terrain-confidence K  the multiple of the standard error the caps hold\n"
    "                   for (default 2, >= 0); only with one of the two above\n"
    "                   (both models, the exact3d columns too: fsa_x3_eval_boxed)\n"
    "  --terrain-ici-gamma G  the ICI threshold of the estimate's scale choice\n"
    "                   (default 3; larger smooths more: fewer early stops on\n"
    "                   smooth ground, sharp features smoothed away)\n"
    "  --help           this text\n"
    "\n";

/* The formats (a second string: C99 limits a literal to 4095 bytes). */
static const char usage_formats[] =
    "Margins CSV, one row per sample, header:\n"
    "s,x,y,z,roll,pitch,yaw,dsm_pitch,dsm_roll,dsm_yaw,dsm,ssm_pitch,ssm_roll,ssm_yaw,ssm,v_cap,status\n"
    "  s          3-D arc length of the CG path (m); across samples without a\n"
    "             pose the horizontal step stands in\n"
    "  x,y,z      CG position (m); where the pose failed, x,y are the path's\n"
    "             ground-track point and z is empty\n"
    "  roll,pitch,yaw  ZYX Euler angles of the body (rad)\n"
    "  dsm_*      dynamic stability margin of each plane and of the vehicle:\n"
    "             highest feasible speed (m/s)\n"
    "  ssm_*      static stability margin, the smaller of the largest braking\n"
    "             and accelerating path accelerations at rest (m/s^2); 'inf'\n"
    "             for a plane that does not bound it\n"
    "  v_cap      speed cap of the governor (m/s): the highest speed from which\n"
    "             the vehicle can still follow the rest of the path and stop\n"
    "             by its end (or before the next point without a valid FSA)\n"
    "             without leaving any point's FSA (docs/model.md §Governor;\n"
    "             window = the rest of the path); 0 where the FSA is empty,\n"
    "             empty where the point has no valid geometry\n"
    "  status     ok | empty_fsa (the vehicle cannot even stand there) |\n"
    "             unknown_terrain (off the map or unknown cells) |\n"
    "             no_convergence (pose solve) | no_neighbour (pose known but a\n"
    "             neighbour's, needed for the derivatives, is not) |\n"
    "             degenerate | invalid | error; exact3d also inexact (its LP\n"
    "             budget ran out: the values are those of an inner polygon,\n"
    "             conservative); fields that could not be\n"
    "             computed are left empty, never guessed\n"
    "  v_const_*  (--v-const only) constant-speed limit of each plane and of\n"
    "             the vehicle: the highest speed on the slice sdd = 0 of the\n"
    "             FSA (m/s), 0 where sdd = 0 is infeasible; at most the DSM\n"
    "  kink       (last; only with a vehicle wheel_radius > 0) the wheels\n"
    "             (1 front, 2 rear left, 4 rear right, summed) within reach\n"
    "             of a kink of their centre locus (a rigid wheel meeting a\n"
    "             second face: an impact at any speed) at this sample or at\n"
    "             one whose pose enters its derivatives; 0 none, empty\n"
    "             without a pose. The quasi-static margins and v_cap say\n"
    "             nothing about the impact there (README, Finite wheels)\n"
    "\n"
    "FSA CSV (--fsa-out): polygon,vertex,sdd,sd2 with polygon one of pitch,\n"
    "roll, yaw, total (quasi3d), exact3d; vertices counter-clockwise in (sdd m/s^2, sd^2 m^2/s^2);\n"
    "no rows for an empty polygon.\n"
    "\n"
    "Exit status: 0 success, 2 bad input or usage (message FILE:LINE: problem\n"
    "on stderr), 1 internal failure.\n";

/* Which models the run evaluates (--model). */
enum { RUN_QUASI = 1, RUN_EXACT = 2, RUN_BOTH = RUN_QUASI | RUN_EXACT };

typedef struct options {
    const char *terrain, *path, *vehicle, *out, *fsa_out;
    const char *step_arg, *fsa_at_arg, *model_arg;
    const char *sigma_arg, *variance, *confidence_arg, *gamma_arg, *m3_arg;
    double step_m, fsa_at_m;
    double sigma_m, k_conf; /* --terrain-sigma, --terrain-confidence */
    double gamma;           /* --terrain-ici-gamma */
    double m3;              /* --terrain-curvature-rate, 1/m^2 */
    int noisy;              /* a noise level was declared */
    int v_const; /* --v-const: append the v_const columns */
    int run;     /* RUN_*; 0 until the vehicle's model decides it */
} options;

typedef struct scene {
    fsa_terrain terrain;
    fsa_cell *cells;
    float *var;              /* --terrain-variance, per cell */
    fsa_surface_node *nodes; /* the estimate (noisy maps) */
    double k_conf;           /* confidence multiple, 0 for exact maps */
    fsa_vehicle vehicle;
    double *xy;
    int n_xy;
} scene;

typedef struct track {
    fsa_spline_knot *knots;
    fsa_spline spline;
    fsa_path_point *pts;
    fsa_status *pose_st; /* pose status per point: fsa_path_differentiate
                            rewrites pts[].status with its own verdict */
    int n;
} track;

/* Columns before v_cap and status, in header order; then (--v-const)
 * the v_const columns after status, from C_VC on. */
enum { C_S, C_X, C_Y, C_Z, C_ROLL, C_PITCH, C_YAW, C_DSM,
       C_SSM = C_DSM + FSA_PLANES + 1, C_NUM = C_SSM + FSA_PLANES + 1, /* planes, then total */
       C_VC = C_NUM, C_ALL = C_VC + FSA_PLANES + 1 };

static const char csv_header[] =
    "s,x,y,z,roll,pitch,yaw,dsm_pitch,dsm_roll,dsm_yaw,dsm,ssm_pitch,ssm_roll,"
    "ssm_yaw,ssm,v_cap,status\n";
static const char csv_header_v_const[] = ",v_const_pitch,v_const_roll,v_const_yaw,v_const";
static const char csv_header_exact[] =
    ",dsm_exact3d,ssm_exact3d,v_const_exact3d,v_cap_exact3d,status_exact3d";

/* ------------------------------------------------------------------ */
/* Arguments                                                           */

static int usage_error(const char *fmt, const char *arg)
{
    fprintf(stderr, PROG ": ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\nTry '" PROG " --help'.\n");
    return EXIT_INPUT;
}

/* The field of o that option name sets, or NULL if name is unknown. */
static const char **option_slot(options *o, const char *name)
{
    static const char *const names[] = {"--terrain", "--path", "--vehicle", "--out",
                                        "--fsa-out", "--step", "--fsa-at", "--model",
                                        "--terrain-sigma", "--terrain-variance",
                                        "--terrain-confidence", "--terrain-ici-gamma",
                                        "--terrain-curvature-rate"};
    const char **slots[13];
    size_t k;
    slots[0] = &o->terrain;
    slots[1] = &o->path;
    slots[2] = &o->vehicle;
    slots[3] = &o->out;
    slots[4] = &o->fsa_out;
    slots[5] = &o->step_arg;
    slots[6] = &o->fsa_at_arg;
    slots[7] = &o->model_arg;
    slots[8] = &o->sigma_arg;
    slots[9] = &o->variance;
    slots[10] = &o->confidence_arg;
    slots[11] = &o->gamma_arg;
    slots[12] = &o->m3_arg;
    for (k = 0; k < sizeof names / sizeof names[0]; ++k) {
        if (strcmp(name, names[k]) == 0) {
            return slots[k];
        }
    }
    return NULL;
}

/* Whole-string finite number. */
static int parse_number(const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v)) {
        return 0;
    }
    *out = v;
    return 1;
}

/* Cross-option checks and numeric values. */
static int check_options(options *o)
{
    if (o->terrain == NULL || o->path == NULL || o->vehicle == NULL) {
        return usage_error("%s", "--terrain, --path and --vehicle are required");
    }
    o->step_m = 0.1;
    if (o->step_arg != NULL && (!parse_number(o->step_arg, &o->step_m) || !(o->step_m > 0.0))) {
        return usage_error("--step: '%s' is not a positive number of metres", o->step_arg);
    }
    if ((o->fsa_at_arg == NULL) != (o->fsa_out == NULL)) {
        return usage_error("%s", "--fsa-at and --fsa-out go together");
    }
    if (o->fsa_at_arg != NULL && !parse_number(o->fsa_at_arg, &o->fsa_at_m)) {
        return usage_error("--fsa-at: '%s' is not a number of metres", o->fsa_at_arg);
    }
    o->noisy = o->sigma_arg != NULL || o->variance != NULL;
    if (o->sigma_arg != NULL && (!parse_number(o->sigma_arg, &o->sigma_m) || !(o->sigma_m >= 0.0))) {
        return usage_error("--terrain-sigma: '%s' is not a standard deviation >= 0 m", o->sigma_arg);
    }
    o->k_conf = 2.0;
    if (o->confidence_arg != NULL && !o->noisy) {
        return usage_error("%s", "--terrain-confidence needs --terrain-sigma or --terrain-variance");
    }
    if (o->confidence_arg != NULL &&
        (!parse_number(o->confidence_arg, &o->k_conf) || !(o->k_conf >= 0.0))) {
        return usage_error("--terrain-confidence: '%s' is not a number >= 0", o->confidence_arg);
    }
    o->gamma = FSA_SURFACE_GAMMA_DEFAULT;
    if (o->gamma_arg != NULL && !o->noisy) {
        return usage_error("%s", "--terrain-ici-gamma needs --terrain-sigma or --terrain-variance");
    }
    if (o->gamma_arg != NULL && (!parse_number(o->gamma_arg, &o->gamma) || !(o->gamma > 0.0))) {
        return usage_error("--terrain-ici-gamma: '%s' is not a number > 0", o->gamma_arg);
    }
    o->m3 = 0.0;
    if (o->m3_arg != NULL && !o->noisy) {
        return usage_error("%s", "--terrain-curvature-rate needs --terrain-sigma or --terrain-variance");
    }
    if (o->m3_arg != NULL && (!parse_number(o->m3_arg, &o->m3) || !(o->m3 >= 0.0))) {
        return usage_error("--terrain-curvature-rate: '%s' is not a number >= 0 (1/m^2)", o->m3_arg);
    }
    if (o->model_arg != NULL) {
        o->run = strcmp(o->model_arg, "quasi3d") == 0   ? RUN_QUASI
                 : strcmp(o->model_arg, "exact3d") == 0 ? RUN_EXACT
                 : strcmp(o->model_arg, "both") == 0    ? RUN_BOTH
                                                        : 0;
        if (o->run == 0) {
            return usage_error("--model: '%s' is not quasi3d, exact3d or both", o->model_arg);
        }
    }
    return 0;
}

/* 0, ARGS_HELP, or EXIT_INPUT after printing the problem. */
static int parse_args(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    for (i = 1; i < argc; ++i) {
        const char **slot;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            return ARGS_HELP;
        }
        if (strcmp(argv[i], "--v-const") == 0) {
            if (o->v_const) {
                return usage_error("%s given twice", argv[i]);
            }
            o->v_const = 1;
            continue;
        }
        slot = option_slot(o, argv[i]);
        if (slot == NULL) {
            return usage_error("unknown argument '%s'", argv[i]);
        }
        if (i + 1 >= argc) {
            return usage_error("%s needs a value", argv[i]);
        }
        if (*slot != NULL) {
            return usage_error("%s given twice", argv[i]);
        }
        *slot = argv[++i];
    }
    return check_options(o);
}

/* ------------------------------------------------------------------ */
/* Input                                                               */

static int file_error(const fsa_file_error *e, fsa_file_status st)
{
    if (e->line > 0) {
        fprintf(stderr, PROG ": %s:%d: %s\n", e->file, e->line, e->msg);
    } else {
        fprintf(stderr, PROG ": %s: %s\n", e->file, e->msg);
    }
    return st == FSA_FILE_E_NOMEM ? EXIT_INTERNAL : EXIT_INPUT;
}

static int out_of_memory(void);
static int internal(const char *what, fsa_status st);

/* --terrain-variance: the grid must be the terrain's, cell for cell. */
static int load_variance(const options *o, scene *sc)
{
    fsa_terrain vt;
    fsa_cell *vc = NULL;
    fsa_file_error e;
    fsa_file_status st = fsa_read_asc(o->variance, &vt, &vc, &e);
    const fsa_terrain *t = &sc->terrain;
    int32_t i, j;
    if (st != FSA_FILE_OK) {
        return file_error(&e, st);
    }
    if (vt.nx != t->nx || vt.ny != t->ny || fabs(vt.cell_m - t->cell_m) > 1e-9 * t->cell_m ||
        fabs(vt.x0_m - t->x0_m) > 1e-6 * t->cell_m || fabs(vt.y0_m - t->y0_m) > 1e-6 * t->cell_m) {
        fprintf(stderr, PROG ": %s: not the grid of %s (size, cell or origin differ)\n", o->variance,
                o->terrain);
        free(vc);
        return EXIT_INPUT;
    }
    sc->var = malloc((size_t)t->nx * (size_t)t->ny * sizeof *sc->var);
    if (sc->var == NULL || fsa_terrain_attach_variance(&sc->terrain, sc->var, t->nx * t->ny) != FSA_OK) {
        free(vc);
        return out_of_memory();
    }
    for (j = 0; j < t->ny; ++j) {
        for (i = 0; i < t->nx; ++i) {
            if (fsa_terrain_set_variance(&sc->terrain, i, j, fsa_terrain_sample(&vt, i, j)) != FSA_OK) {
                fprintf(stderr, PROG ": %s: cell (%d, %d): a variance is >= 0 m^2\n", o->variance,
                        (int)i, (int)j);
                free(vc);
                return EXIT_INPUT;
            }
        }
    }
    free(vc);
    return 0;
}

/* Whether a declared variance is positive somewhere. */
static int any_variance(const fsa_terrain *t)
{
    int32_t i, j;
    for (j = 0; t->var != NULL && j < t->ny; ++j) {
        for (i = 0; i < t->nx; ++i) {
            if (fsa_terrain_variance(t, i, j) > 0.0) {
                return 1;
            }
        }
    }
    return 0;
}

/* A noisy map: the surface estimate, attached to the terrain so that the
 * poses and their derivatives come from it (fsa/surface.h). */
static int estimate_surface(const options *o, scene *sc)
{
    fsa_surface_bank *bank = malloc(sizeof *bank);
    const fsa_terrain *t = &sc->terrain;
    size_t nwork = FSA_SURFACE_WORK_DOUBLES(t->nx, 64);
    double *work = malloc(nwork * sizeof *work);
    fsa_status st = FSA_E_ARG;
    sc->nodes = malloc((size_t)t->nx * (size_t)t->ny * sizeof *sc->nodes);
    if (bank != NULL && work != NULL && sc->nodes != NULL &&
        (st = fsa_surface_bank_init(bank, t->cell_m, o->gamma)) == FSA_OK &&
        (st = fsa_surface_bank_class(bank, o->m3, o->k_conf)) == FSA_OK) {
        st = fsa_surface_estimate(t, bank, o->sigma_m, 0, t->nx - 1, 0, t->ny - 1, sc->nodes, work,
                                  nwork);
    }
    free(bank);
    free(work);
    if (sc->nodes == NULL || st != FSA_OK) {
        return sc->nodes == NULL ? out_of_memory() : internal("fsa_surface_estimate", st);
    }
    fsa_surface_attach(&sc->terrain, sc->nodes);
    sc->k_conf = o->k_conf;
    return 0;
}

static int load_scene(const options *o, scene *sc)
{
    fsa_file_error e;
    fsa_file_status st;
    int rc = 0;
    if ((st = fsa_read_asc(o->terrain, &sc->terrain, &sc->cells, &e)) != FSA_FILE_OK ||
        (st = fsa_read_path_csv(o->path, &sc->xy, &sc->n_xy, &e)) != FSA_FILE_OK ||
        (st = fsa_read_vehicle_ini(o->vehicle, &sc->vehicle, &e)) != FSA_FILE_OK) {
        return file_error(&e, st);
    }
    if (o->variance != NULL) {
        rc = load_variance(o, sc);
    }
    /* Noise of zero (sigma 0 and no positive variance) is an exact map:
     * today's analysis, bit for bit, with a zero box in the unc columns. */
    if (rc == 0 && o->noisy && (o->sigma_m > 0.0 || any_variance(&sc->terrain))) {
        rc = estimate_surface(o, sc);
    }
    return rc;
}

static int internal(const char *what, fsa_status st)
{
    fprintf(stderr, PROG ": internal error: %s: %s\n", what, fsa_status_str(st));
    return EXIT_INTERNAL;
}

static int out_of_memory(void)
{
    fprintf(stderr, PROG ": out of memory\n");
    return EXIT_INTERNAL;
}

/* Spline and resampled points with their poses and derivatives. */
static int build_track(const options *o, const scene *sc, track *tr)
{
    double count;
    fsa_status st;
    int i;
    tr->knots = malloc((size_t)sc->n_xy * sizeof *tr->knots);
    if (tr->knots == NULL) {
        return out_of_memory();
    }
    st = fsa_spline_fit(&tr->spline, tr->knots, sc->n_xy, sc->xy, sc->n_xy);
    if (st != FSA_OK) {
        fprintf(stderr, PROG ": %s: spline fit failed: %s\n", o->path, fsa_status_str(st));
        return EXIT_INPUT;
    }
    count = floor(tr->spline.length_m / o->step_m) + 2.0;
    if (!(count <= MAX_POINTS)) {
        fprintf(stderr, PROG ": --step %g over a %g m path gives more than %.0f points\n",
                o->step_m, tr->spline.length_m, MAX_POINTS);
        return EXIT_INPUT;
    }
    tr->pts = malloc((size_t)count * sizeof *tr->pts);
    tr->pose_st = malloc((size_t)count * sizeof *tr->pose_st);
    if (tr->pts == NULL || tr->pose_st == NULL) {
        return out_of_memory();
    }
    st = fsa_path_sample(&tr->spline, o->step_m, tr->pts, (int)count, &tr->n);
    if (st != FSA_OK) {
        return internal("fsa_path_sample", st);
    }
    if (tr->n < 3) {
        /* the derivatives need a three-point stencil */
        fprintf(stderr, PROG ": %s: path (%g m) too short for --step %g: needs 3 samples\n",
                o->path, tr->spline.length_m, o->step_m);
        return EXIT_INPUT;
    }
    st = fsa_path_solve_poses(&sc->terrain, &sc->vehicle, tr->pts, tr->n, NULL);
    if (st != FSA_OK) {
        return internal("fsa_path_solve_poses", st);
    }
    for (i = 0; i < tr->n; ++i) {
        tr->pose_st[i] = tr->pts[i].status;
    }
    st = fsa_path_differentiate(tr->pts, tr->n);
    return st == FSA_OK ? 0 : internal("fsa_path_differentiate", st);
}

/* ------------------------------------------------------------------ */
/* Output                                                              */

static const char *status_word(fsa_status st)
{
    switch (st) {
    case FSA_OK: return "ok";
    case FSA_E_UNKNOWN_TERRAIN: return "unknown_terrain";
    case FSA_E_NO_CONVERGENCE: return "no_convergence";
    case FSA_E_NO_NEIGHBOUR: return "no_neighbour";
    case FSA_E_DEGENERATE: return "degenerate";
    case FSA_E_ARG: return "invalid";
    default: return "error";
    }
}

/* A number, "inf"/"-inf", or nothing for NaN (= not computed). */
static void put_num(FILE *f, double v)
{
    if (isnan(v)) {
        return;
    }
    if (isinf(v)) {
        fputs(v > 0.0 ? "inf" : "-inf", f);
        return;
    }
    fprintf(f, "%.9g", v + 0.0); /* + 0.0 turns -0 into 0 */
}

/* One sample's row: values (NaN = empty), v_cap and its status word. */
/* The exact model's columns (--model both). */
enum { X_DSM, X_SSM, X_VC, X_CAP, X_ALL };

typedef struct row {
    double v[C_ALL];
    double v_cap;
    const char *status;
    double x3[X_ALL];        /* the exact model's (RUN_EXACT) */
    const char *x3_status;
    int kink;                /* wheel radius > 0: the kink column (-1: empty) */
    fsa_geom_bounds unc;     /* the interval box used (noisy maps) */
} row;

static void row_geometry(const fsa_path_point *pt, int pose_ok, row *r)
{
    r->v[C_S] = pt->s_m;
    r->v[C_X] = pose_ok ? pt->pose.c.x : pt->x_m;
    r->v[C_Y] = pose_ok ? pt->pose.c.y : pt->y_m;
    if (pose_ok) {
        r->v[C_Z] = pt->pose.c.z;
        fsa_m3_euler_zyx(&pt->pose.R, &r->v[C_ROLL], &r->v[C_PITCH], &r->v[C_YAW]);
    }
}

/* Margins of the planes the core could analyse, and of the total. */
static void row_margins(const fsa_point_result *res, row *r)
{
    int p;
    for (p = 0; p < FSA_PLANES; ++p) {
        if (res->plane[p].status == FSA_OK) {
            r->v[C_DSM + p] = res->plane[p].m.dsm_mps;
            r->v[C_SSM + p] = res->plane[p].m.ssm_mps2;
            r->v[C_VC + p] = res->plane[p].m.v_const_mps;
        }
    }
    r->v[C_DSM + FSA_PLANES] = res->m.dsm_mps;
    r->v[C_SSM + FSA_PLANES] = res->m.ssm_mps2;
    r->v[C_VC + FSA_PLANES] = res->m.v_const_mps;
}

/* The map is a measurement: both models hold for the box of k standard
 * errors (zero for an exact map, into opt and r->unc). */
static fsa_status sample_box(const scene *sc, const fsa_path_point *pt, fsa_options *opt, row *r)
{
    fsa_status st = FSA_OK;
    if (sc->nodes != NULL) {
        st = fsa_surface_bounds(&sc->terrain, &sc->vehicle, pt, sc->k_conf, &opt->bounds);
    }
    if (st == FSA_OK) {
        r->unc = opt->bounds;
    }
    return st;
}

/* Evaluate sample i into r (and res). Returns the core's status;
 * *evaluated is 1 when res holds a result. */
static fsa_status eval_sample(const scene *sc, const track *tr, int i,
                              fsa_point_result *res, row *r, int *evaluated)
{
    const fsa_path_point *pt = &tr->pts[i];
    fsa_status st = tr->pose_st[i] != FSA_OK ? tr->pose_st[i] : pt->status;
    fsa_options opt = fsa_options_default();
    *evaluated = 0;
    if (st == FSA_OK) {
        st = sample_box(sc, pt, &opt, r);
    }
    if (st == FSA_OK) {
        st = fsa_eval_point(&sc->vehicle, pt, &opt, res);
        /* a degenerate point still has its (empty) FSA and valid planes */
        *evaluated = st == FSA_OK || st == FSA_E_DEGENERATE;
    }
    if (*evaluated) {
        row_margins(res, r);
    }
    r->status = st != FSA_OK ? status_word(st) : res->m.empty ? "empty_fsa" : "ok";
    return st;
}

/* The exact model at sample i: its columns in r, its FSA in *total;
 * *usable is 1 when that FSA is non-empty (a window of the caps). */
static fsa_status eval_exact_sample(const scene *sc, const track *tr, int i, fsa_x3_work *work,
                                    fsa_polygon *total, row *r, int *usable)
{
    const fsa_path_point *pt = &tr->pts[i];
    fsa_status st = tr->pose_st[i] != FSA_OK ? tr->pose_st[i] : pt->status;
    fsa_options opt = fsa_options_default();
    fsa_vehicle vx = sc->vehicle;
    int exact = 1;
    *usable = 0;
    total->n = 0;
    r->x3_status = NULL;
    if (st == FSA_OK) {
        st = sample_box(sc, pt, &opt, r); /* the exact model takes the box too */
    }
    if (st == FSA_OK) {
        vx.model.kind = FSA_MODEL_EXACT3D; /* the file's contacts and friction */
        st = fsa_model_eval_total(&vx, pt, &sc->terrain, &opt, work, total, NULL, &exact);
    }
    if (st == FSA_OK) {
        fsa_margins m = fsa_margins_of(total, opt.sdd_box_mps2, 1);
        r->x3[X_DSM] = m.dsm_mps;
        r->x3[X_SSM] = m.ssm_mps2;
        r->x3[X_VC] = m.v_const_mps;
        r->x3[X_CAP] = 0.0; /* the caps fill it where the FSA is not empty */
        *usable = !m.empty;
        r->x3_status = m.empty ? "empty_fsa" : exact ? "ok" : "inexact";
    }
    if (r->x3_status == NULL) {
        r->x3_status = status_word(st);
    }
    return st;
}

/* An empty row: every value NaN (empty), the geometry of sample i. */
/* The kink column of sample i: the wheels (bits 1 << FSA_WHEEL_*) within
 * reach of a kink of the centre locus at i or at a neighbour of its
 * finite differences (whose poses enter its derivatives); -1 when i has
 * no pose. */
static int row_kink(const track *tr, int i)
{
    int k = 0, j;
    if (tr->pose_st[i] != FSA_OK) {
        return -1;
    }
    for (j = i - 1; j <= i + 1; ++j) {
        if (j >= 0 && j < tr->n && tr->pose_st[j] == FSA_OK) {
            k |= tr->pts[j].pose.kinks;
        }
    }
    return k;
}

static void row_start(const track *tr, int i, row *r)
{
    int k;
    for (k = 0; k < C_ALL; ++k) {
        r->v[k] = NAN;
    }
    for (k = 0; k < X_ALL; ++k) {
        r->x3[k] = NAN;
    }
    r->v_cap = NAN;
    r->status = r->x3_status = "";
    r->unc.k_m1 = r->unc.w_ss[0] = r->unc.w_ss[1] = r->unc.w_ss[2] = r->unc.tilt_rad = NAN;
    row_geometry(&tr->pts[i], tr->pose_st[i] == FSA_OK, r);
    r->kink = row_kink(tr, i);
}

/* --model exact3d: the exact model's values in the vehicle's columns. */
static void row_exact_main(row *r)
{
    r->v[C_DSM + FSA_PLANES] = r->x3[X_DSM];
    r->v[C_SSM + FSA_PLANES] = r->x3[X_SSM];
    r->v[C_VC + FSA_PLANES] = r->x3[X_VC];
    r->v_cap = r->x3[X_CAP];
    r->status = r->x3_status;
}

static void write_row(FILE *f, const row *r, int v_const, int exact_cols, int unc_cols,
                      int kink_col)
{
    int k;
    for (k = 0; k < C_NUM; ++k) {
        if (k > 0) {
            fputc(',', f);
        }
        put_num(f, r->v[k]);
    }
    fputc(',', f);
    put_num(f, r->v_cap);
    fprintf(f, ",%s", r->status);
    for (k = C_VC; v_const && k < C_ALL; ++k) {
        fputc(',', f);
        put_num(f, r->v[k]);
    }
    for (k = 0; exact_cols && k < X_ALL; ++k) {
        fputc(',', f);
        put_num(f, r->x3[k]);
    }
    if (exact_cols) {
        fprintf(f, ",%s", r->x3_status);
    }
    if (unc_cols) {
        const double u[4] = {r->unc.k_m1, r->unc.w_ss[0], r->unc.w_ss[1], r->unc.tilt_rad};
        for (k = 0; k < 4; ++k) {
            fputc(',', f);
            put_num(f, u[k]);
        }
    }
    if (kink_col && r->kink >= 0) {
        fprintf(f, ",%d", r->kink);
    } else if (kink_col) {
        fputc(',', f);
    }
    fputc('\n', f);
}

/* Index of the sample whose s is nearest s_m, -1 if none has an s. */
static int nearest_sample(const track *tr, double s_m)
{
    int i, best = -1;
    for (i = 0; i < tr->n; ++i) {
        double d = fabs(tr->pts[i].s_m - s_m);
        if (isfinite(d) && (best < 0 || d < fabs(tr->pts[best].s_m - s_m))) {
            best = i;
        }
    }
    return best;
}

static FILE *open_output(const char *file)
{
    FILE *f = file == NULL ? stdout : fopen(file, "w");
    if (f == NULL) {
        fprintf(stderr, PROG ": %s: cannot open for writing: %s\n", file, strerror(errno));
    }
    return f;
}

/* Flush and close (not stdout's stream itself); 0 or EXIT_INTERNAL. */
static int close_output(FILE *f, const char *file)
{
    int bad = fflush(f) != 0 || ferror(f);
    if (f != stdout) {
        bad = fclose(f) != 0 || bad;
    }
    if (bad) {
        fprintf(stderr, PROG ": %s: write error\n", file == NULL ? "stdout" : file);
        return EXIT_INTERNAL;
    }
    return 0;
}

static void write_polygon(FILE *f, const char *name, const fsa_polygon *p)
{
    int k;
    for (k = 0; k < p->n; ++k) {
        fprintf(f, "%s,%d,", name, k);
        put_num(f, p->u[k]);
        fputc(',', f);
        put_num(f, p->x[k]);
        fputc('\n', f);
    }
}

/* The polygons at --fsa-at: the quasi-3D planes and total (res, when run)
 * and the exact model's (x3, when run). */
static int write_fsa(const char *file, const fsa_point_result *res, const fsa_polygon *x3)
{
    FILE *f = open_output(file);
    int p;
    if (f == NULL) {
        return EXIT_INPUT;
    }
    fputs("polygon,vertex,sdd,sd2\n", f);
    for (p = 0; res != NULL && p < FSA_PLANES; ++p) {
        write_polygon(f, fsa_plane_name((fsa_plane_id)p), &res->plane[p].poly);
    }
    if (res != NULL) {
        write_polygon(f, "total", &res->total);
    }
    if (x3 != NULL) {
        write_polygon(f, "exact3d", x3);
    }
    return close_output(f, file);
}

/* The governor's backward pass over runs of samples with a non-empty FSA
 * (fsa_reach_profile): each run is a window that ends with a stop before
 * the next sample the governor could not vouch for. */
typedef struct cap_ctx {
    const fsa_polygon *poly;
    const fsa_path_point *pts;
} cap_ctx;

static void cap_polygon(const void *ctx, int k, fsa_polygon *out)
{
    *out = ((const cap_ctx *)ctx)->poly[k];
}

static double cap_s(const void *ctx, int k)
{
    return ((const cap_ctx *)ctx)->pts[k].s_m;
}

/* cap[k] = the cap at every usable sample (ok[k]); others untouched. */
static int caps_for_runs(const track *tr, const fsa_polygon *poly, const unsigned char *ok,
                         double *cap)
{
    fsa_interval *K = malloc(sizeof *K * (size_t)(tr->n > 0 ? tr->n : 1));
    int a = 0, b, k;
    if (K == NULL) {
        return -1;
    }
    while (a < tr->n) {
        cap_ctx c;
        fsa_reach_input in;
        if (!ok[a]) {
            a++;
            continue;
        }
        for (b = a; b < tr->n && ok[b]; ++b) {
        }
        c.poly = poly + a;
        c.pts = tr->pts + a;
        in.ctx = &c;
        in.polygon = cap_polygon;
        in.s = cap_s;
        if (fsa_reach_profile(&in, b - a, 0.0, K + a, NULL) != FSA_OK) {
            free(K);
            return -1;
        }
        for (k = a; k < b; ++k) {
            cap[k] = K[k].hi >= K[k].lo && K[k].hi > 0.0 ? sqrt(K[k].hi) : 0.0;
        }
        a = b;
    }
    free(K);
    return 0;
}

/* Per-model buffers of a run: each sample's total FSA, whether it is
 * usable, and its cap. */
typedef struct model_run {
    fsa_polygon *poly;
    unsigned char *ok;
    double *cap;
} model_run;

/* Buffers for n samples when the model is run (used), none otherwise. */
static int run_alloc(model_run *m, size_t n, int used)
{
    m->poly = used ? malloc(n * sizeof *m->poly) : NULL;
    m->ok = used ? calloc(n, 1) : NULL;
    m->cap = used ? malloc(n * sizeof *m->cap) : NULL;
    return !used || (m->poly != NULL && m->ok != NULL && m->cap != NULL);
}

static void run_free(model_run *m)
{
    free(m->poly);
    free(m->ok);
    free(m->cap);
}

/* What one pass over the samples produces besides the rows. */
typedef struct eval_out {
    fsa_point_result res, at_res; /* scratch; the quasi-3D result at --fsa-at */
    fsa_x3_work x3;               /* the exact model's workspace */
    const char *at_word;          /* why --fsa-at has no FSA, or NULL */
    int failures;                 /* points the core refused (internal errors) */
} eval_out;

/* The quasi-3D model at sample i into rows[i] and q. */
static void eval_quasi(const scene *sc, const track *tr, int i, int at, row *rows, model_run *q,
                       eval_out *e)
{
    int evaluated;
    fsa_status st = eval_sample(sc, tr, i, &e->res, &rows[i], &evaluated);
    e->failures += st == FSA_E_ARG; /* the core refused a point it made */
    if (i == at) {
        e->at_word = evaluated ? NULL : rows[i].status;
        e->at_res = e->res;
    }
    q->ok[i] = evaluated && st == FSA_OK && !e->res.m.empty;
    q->cap[i] = evaluated ? 0.0 : NAN; /* empty FSA: 0 */
    if (q->ok[i]) {
        q->poly[i] = e->res.total;
    }
}

/* The exact model at sample i into rows[i] and x. */
static void eval_exact(const scene *sc, const track *tr, int i, int at, row *rows, model_run *x,
                       eval_out *e)
{
    int usable;
    fsa_status st = eval_exact_sample(sc, tr, i, &e->x3, &x->poly[i], &rows[i], &usable);
    e->failures += st == FSA_E_ARG;
    x->ok[i] = usable;
    x->cap[i] = rows[i].x3[X_CAP];
    if (i == at && x->poly[i].n == 0 && e->at_word == NULL) {
        e->at_word = rows[i].x3_status;
    }
}

/* Evaluate every sample under the models of o->run (rows, FSAs), then the
 * caps of each. */
static void eval_rows(const options *o, const scene *sc, const track *tr, int at, row *rows,
                      model_run *q, model_run *x, eval_out *e)
{
    int i;
    e->at_word = at < 0 ? "no sample has an arc length" : NULL;
    for (i = 0; i < tr->n; ++i) {
        row_start(tr, i, &rows[i]);
        if (o->run & RUN_QUASI) {
            eval_quasi(sc, tr, i, at, rows, q, e);
        }
        if (o->run & RUN_EXACT) {
            eval_exact(sc, tr, i, at, rows, x, e);
        }
    }
    if (((o->run & RUN_QUASI) && caps_for_runs(tr, q->poly, q->ok, q->cap) != 0) ||
        ((o->run & RUN_EXACT) && caps_for_runs(tr, x->poly, x->ok, x->cap) != 0)) {
        e->failures++;
    }
    for (i = 0; i < tr->n; ++i) {
        if (o->run & RUN_QUASI) {
            rows[i].v_cap = q->cap[i];
        }
        if (o->run & RUN_EXACT) {
            rows[i].x3[X_CAP] = x->cap[i];
        }
        if (o->run == RUN_EXACT) {
            row_exact_main(&rows[i]);
        }
    }
}

static void write_rows(FILE *f, const row *rows, int n, int v_const, int exact_cols, int unc_cols,
                       int kink_col)
{
    int i;
    /* the header with the optional columns before its newline */
    fwrite(csv_header, 1, sizeof csv_header - 2, f);
    if (v_const) {
        fputs(csv_header_v_const, f);
    }
    if (exact_cols) {
        fputs(csv_header_exact, f);
    }
    if (unc_cols) {
        fputs(",unc_k,unc_w_ss_roll,unc_w_ss_pitch,unc_tilt", f);
    }
    if (kink_col) {
        fputs(",kink", f);
    }
    fputc('\n', f);
    for (i = 0; i < n; ++i) {
        write_row(f, &rows[i], v_const, exact_cols, unc_cols, kink_col);
    }
}

/* The margins CSV; 0 or an exit status. */
static int write_margins(const options *o, const scene *sc, const row *rows, int n)
{
    FILE *f = open_output(o->out);
    if (f == NULL) {
        return EXIT_INPUT;
    }
    write_rows(f, rows, n, o->v_const, o->run == RUN_BOTH, o->noisy,
               sc->vehicle.wheel_radius_m > 0.0);
    return close_output(f, o->out);
}

/* Margins CSV, then the FSA at --fsa-at. */
static int analyze(const options *o, const scene *sc, const track *tr)
{
    /* On the heap, not static: a few KiB each, and GCC 12 -O2 has been
     * seen to place such a static, written only through a pointer, in
     * .rodata (ipa-cp; cf. GCC PR 107769). */
    eval_out *e = malloc(sizeof *e);
    size_t n = (size_t)(tr->n > 0 ? tr->n : 1);
    row *rows = malloc(n * sizeof *rows);
    model_run q, x;
    int at = o->fsa_out != NULL ? nearest_sample(tr, o->fsa_at_m) : -1;
    int rc = EXIT_INTERNAL, ok = run_alloc(&q, n, o->run & RUN_QUASI) &
                                  run_alloc(&x, n, o->run & RUN_EXACT);
    if (e == NULL || rows == NULL || !ok) {
        rc = out_of_memory();
    } else {
        e->failures = 0;
        eval_rows(o, sc, tr, at, rows, &q, &x, e);
        rc = write_margins(o, sc, rows, tr->n);
    }
    if (rc == 0 && e->failures > 0) {
        fprintf(stderr, PROG ": internal error: the core rejected %d point(s)\n", e->failures);
        rc = EXIT_INTERNAL;
    }
    if (rc == 0 && o->fsa_out != NULL && e->at_word != NULL) {
        fprintf(stderr, PROG ": --fsa-at %g: no FSA at the nearest sample (%s)\n", o->fsa_at_m,
                e->at_word);
        rc = EXIT_INPUT;
    }
    if (rc == 0 && o->fsa_out != NULL) {
        rc = write_fsa(o->fsa_out, (o->run & RUN_QUASI) ? &e->at_res : NULL,
                       (o->run & RUN_EXACT) ? &x.poly[at] : NULL);
    }
    run_free(&q);
    run_free(&x);
    free(rows);
    free(e);
    return rc;
}

int main(int argc, char **argv)
{
    options o;
    scene sc;
    track tr;
    int rc = parse_args(argc, argv, &o);
    if (rc == ARGS_HELP) {
        fputs(usage_text, stdout);
        fputs(usage_formats, stdout);
        return 0;
    }
    if (rc != 0) {
        return rc;
    }
    memset(&sc, 0, sizeof sc);
    memset(&tr, 0, sizeof tr);
    rc = load_scene(&o, &sc);
    if (rc == 0 && o.run == 0) {
        o.run = sc.vehicle.model.kind == FSA_MODEL_EXACT3D ? RUN_EXACT : RUN_QUASI;
    }
    if (rc == 0) {
        rc = build_track(&o, &sc, &tr);
    }
    if (rc == 0) {
        rc = analyze(&o, &sc, &tr);
    }
    free(tr.knots);
    free(tr.pts);
    free(tr.pose_st);
    free(sc.cells);
    free(sc.var);
    free(sc.nodes);
    free(sc.xy);
    return rc;
}
