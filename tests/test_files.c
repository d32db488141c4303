/* File port readers (ports/file/fsa_files.h): the ESRI grid layout and its
 * conventions, and for every kind of malformed input the reported line
 * and a message naming the problem. Inputs are written to temp files. */
#define _POSIX_C_SOURCE 200809L /* mkstemp */

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "support.h"

#include "fsa/status.h"
#include "fsa/terrain.h"
#include "fsa/vehicle.h"
#include "fsa_files.h"
#include "fsa_constraints_csv.h"

/* ------------------------------------------------------------------ */
/* Helpers                                                             */

/* Write text to a fresh temp file; path receives its name. */
static void write_temp(const char *text, char path[64])
{
    FILE *f;
    int fd;
    strcpy(path, "/tmp/fsa_test_files_XXXXXX");
    fd = mkstemp(path);
    assert_true(fd >= 0);
    f = fdopen(fd, "w");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    assert_int_equal(fclose(f), 0);
}

static void assert_mentions(const char *msg, const char *needle)
{
    if (strstr(msg, needle) == NULL) {
        print_error("message \"%s\" does not mention \"%s\"\n", msg, needle);
        fail();
    }
}

/* A reader failed on content: the file, line and problem are reported. */
static void assert_input_error(fsa_file_status st, const fsa_file_error *e,
                               const char *path, int line, const char *needle)
{
    assert_int_equal(st, FSA_FILE_E_INPUT);
    assert_string_equal(e->file, path);
    assert_int_equal(e->line, line);
    assert_mentions(e->msg, needle);
}

typedef struct grid {
    fsa_terrain t;
    fsa_cell *cells;
    fsa_file_status st;
    fsa_file_error e;
    char path[64];
} grid;

static void read_grid(const char *text, grid *g)
{
    write_temp(text, g->path);
    g->st = fsa_read_asc(g->path, &g->t, &g->cells, &g->e);
    unlink(g->path);
    if (g->st != FSA_FILE_OK) {
        assert_null(g->cells);
    }
}

static void expect_grid_error(const char *text, int line, const char *needle)
{
    grid g;
    read_grid(text, &g);
    assert_input_error(g.st, &g.e, g.path, line, needle);
}

/* ------------------------------------------------------------------ */
/* ESRI ASCII grid                                                     */

/* 5 columns, 4 rows; data line r, column c holds 10 r + c. */
#define ROWS_5x4 "0 1 2 3 4\n10 11 12 13 14\n20 21 22 23 24\n30 31 32 33 34\n"
#define HDR_5x4 "ncols 5\nnrows 4\n"
#define CORNER "xllcorner 100\nyllcorner 200\ncellsize 2\n"

static void asc_first_row_is_northernmost(void **state)
{
    grid g;
    int32_t i, j;
    (void)state;
    read_grid(HDR_5x4 CORNER ROWS_5x4, &g);
    assert_int_equal(g.st, FSA_FILE_OK);
    assert_int_equal(g.t.nx, 5);
    assert_int_equal(g.t.ny, 4);
    /* north-west corner (i = 0, j = ny - 1) is the first value read */
    assert_close_abs(fsa_terrain_sample(&g.t, 0, 3), 0.0, 0.0);
    assert_close_abs(fsa_terrain_sample(&g.t, 4, 0), 34.0, 0.0);
    for (j = 0; j < 4; ++j) {
        for (i = 0; i < 5; ++i) {
            assert_close_abs(fsa_terrain_sample(&g.t, i, j), 10.0 * (3 - j) + i, 0.0);
        }
    }
    free(g.cells);
}

/* Corner origin + half a cell is the centre origin; queries at cell
 * centres return the samples (values are point samples at centres). */
static void asc_center_and_corner_agree(void **state)
{
    grid a, b;
    (void)state;
    read_grid(HDR_5x4 CORNER ROWS_5x4, &a);
    read_grid(HDR_5x4 "xllcenter 101\nyllcenter 201\ncellsize 2\n" ROWS_5x4, &b);
    assert_int_equal(a.st, FSA_FILE_OK);
    assert_int_equal(b.st, FSA_FILE_OK);
    assert_close_abs(a.t.x0_m, 101.0, 0.0);
    assert_close_abs(a.t.y0_m, 201.0, 0.0);
    assert_close_abs(b.t.x0_m, a.t.x0_m, 0.0);
    assert_close_abs(b.t.y0_m, a.t.y0_m, 0.0);
    assert_close_abs(a.t.cell_m, 2.0, 0.0);
    {
        double z = NAN;
        /* cell (2, 1) centre: x = 101 + 2*2, y = 201 + 1*2; data line 2 */
        assert_int_equal(fsa_terrain_height(&b.t, 105.0, 203.0, &z, NULL, NULL), FSA_OK);
        assert_close_abs(z, 22.0, 1e-12);
    }
    free(a.cells);
    free(b.cells);
}

static void asc_keys_any_case_any_order(void **state)
{
    grid g;
    (void)state;
    read_grid("CellSize 2\nYLLCORNER 200\nNROWS 4\nxllCorner 100\nNCols 5\n"
              "nodata_VALUE -9999\n" ROWS_5x4, &g);
    assert_int_equal(g.st, FSA_FILE_OK);
    assert_close_abs(g.t.x0_m, 101.0, 0.0);
    assert_close_abs(fsa_terrain_sample(&g.t, 1, 3), 1.0, 0.0);
    free(g.cells);
}

static void asc_nodata_is_unknown(void **state)
{
    grid g;
    (void)state;
    read_grid(HDR_5x4 CORNER "NODATA_value -9999\n"
              "0 1 2 3 4\n10 11 -9999 13 14\n20 21 22 23 24\n30 31 32 33 34\n", &g);
    assert_int_equal(g.st, FSA_FILE_OK);
    /* data line 1 is j = 2 */
    assert_true(isnan(fsa_terrain_sample(&g.t, 2, 2)));
    assert_close_abs(fsa_terrain_sample(&g.t, 1, 2), 11.0, 0.0);
    assert_int_equal(fsa_terrain_height(&g.t, 105.0, 203.0, NULL, NULL, NULL),
                     FSA_E_UNKNOWN_TERRAIN);
    free(g.cells);
}

/* Without a NODATA_value no cell is unknown, whatever its value (kept
 * within the int16 cell build's range). */
static void asc_without_nodata_key_values_are_heights(void **state)
{
    grid g;
    int32_t i, j;
    (void)state;
    read_grid(HDR_5x4 CORNER "0 1 2 3 4\n10 11 -30 13 14\n20 21 22 23 24\n30 31 32 33 34\n",
              &g);
    assert_int_equal(g.st, FSA_FILE_OK);
    assert_close_abs(fsa_terrain_sample(&g.t, 2, 2), -30.0, 0.0);
    for (j = 0; j < 4; ++j) {
        for (i = 0; i < 5; ++i) {
            assert_false(isnan(fsa_terrain_sample(&g.t, i, j)));
        }
    }
    free(g.cells);
}

/* Heights far from 0 come back as written: the reader stores them
 * relative to their own range (which the int16 cell build needs). */
static void asc_high_terrain_keeps_its_heights(void **state)
{
    grid g;
    (void)state;
    read_grid(HDR_5x4 CORNER "1000 1001 1002 1003 1004\n1010 1011 1012 1013 1014\n"
              "1020 1021 1022 1023 1024\n1030 1031 1032 1033 1034\n", &g);
    assert_int_equal(g.st, FSA_FILE_OK);
    assert_close_abs(fsa_terrain_sample(&g.t, 0, 3), 1000.0, 0.0);
    assert_close_abs(fsa_terrain_sample(&g.t, 4, 0), 1034.0, 0.0);
    free(g.cells);
}

/* 100 m of relief: fine in float cells; beyond the int16 cells' range,
 * which must be an error rather than cells silently unknown. */
static void asc_relief_beyond_the_cell_type(void **state)
{
    grid g;
    (void)state;
    read_grid(HDR_5x4 CORNER "0 1 2 3 4\n10 11 12 13 14\n20 21 22 23 24\n30 31 32 33 100\n", &g);
#ifdef FSA_CELL_INT16
    assert_input_error(g.st, &g.e, g.path, 0, "do not fit the terrain's cell type");
#else
    assert_int_equal(g.st, FSA_FILE_OK);
    assert_close_abs(fsa_terrain_sample(&g.t, 4, 0), 100.0, 0.0);
    free(g.cells);
#endif
}

static void asc_missing_keys(void **state)
{
    (void)state;
    expect_grid_error("ncols 5\nnrows 4\nxllcorner 100\nyllcorner 200\n" ROWS_5x4, 0,
                      "missing header key 'cellsize'");
    expect_grid_error("nrows 4\n" CORNER ROWS_5x4, 0, "missing header key 'ncols'");
    expect_grid_error(HDR_5x4 "yllcorner 200\ncellsize 2\n" ROWS_5x4, 0, "'xllcorner'");
}

static void asc_bad_header_values(void **state)
{
    (void)state;
    expect_grid_error("ncols 0\nnrows 4\n" CORNER ROWS_5x4, 1, "ncols must be positive");
    expect_grid_error("ncols 5\nnrows 9000\n" CORNER ROWS_5x4, 2, "FSA_TERRAIN_MAX_DIM");
    expect_grid_error("ncols 5\nnrows 3\n" CORNER ROWS_5x4, 2, "at least 4");
    expect_grid_error("ncols 5.5\nnrows 4\n" CORNER ROWS_5x4, 1, "integer");
    expect_grid_error(HDR_5x4 "xllcorner 100\nyllcorner 200\ncellsize -2\n" ROWS_5x4, 5,
                      "cellsize must be positive");
    expect_grid_error(HDR_5x4 "xllcorner abc\nyllcorner 200\ncellsize 2\n" ROWS_5x4, 3,
                      "'abc' is not a finite number");
    expect_grid_error(HDR_5x4 "dx 2\n" CORNER ROWS_5x4, 3, "unknown header key 'dx'");
    expect_grid_error(HDR_5x4 CORNER "NROWS 4\n" ROWS_5x4, 6, "duplicate header key 'nrows'");
    expect_grid_error(HDR_5x4 CORNER "xllcenter 101\n" ROWS_5x4, 6,
                      "both xllcorner and xllcenter");
    expect_grid_error("ncols 5 6\n", 1, "header line must be 'ncols <value>'");
}

static void asc_bad_values(void **state)
{
    (void)state;
    expect_grid_error(HDR_5x4 CORNER "0 1 2 3 4\n10 11 x2 13 14\n20 21 22 23 24\n30 31 32 33 34\n",
                      7, "'x2' is not a finite number (row 2, column 3)");
    expect_grid_error(HDR_5x4 CORNER "0 1 2 3 4\n10 11 12 13 14\n20 inf 22 23 24\n30 31 32 33 34\n",
                      8, "'inf' is not a finite number");
    expect_grid_error(HDR_5x4 CORNER "0 1 2 3 4\n10 11 12 13 14\n20 21 22 23 24\n30 31 1e999 33 34\n",
                      9, "'1e999' is not a finite number");
    expect_grid_error(HDR_5x4 CORNER "0 1 2 3 4\n10 11 12 13 14\n20 21 1e300 23 24\n30 31 32 33 34\n",
                      8, "out of float range");
}

static void asc_wrong_value_counts(void **state)
{
    (void)state;
    expect_grid_error(HDR_5x4 CORNER "0 1 2 3 4\n10 11 12 13\n20 21 22 23 24\n30 31 32 33 34\n", 7,
                      "data row 2 has 4 values, expected ncols = 5");
    expect_grid_error(HDR_5x4 CORNER "0 1 2 3 4 5\n10 11 12 13 14\n20 21 22 23 24\n30 31 32 33 34\n",
                      6, "data row 1 has 6 values, expected ncols = 5");
    expect_grid_error(HDR_5x4 CORNER "0 1 2 3 4\n10 11 12 13 14\n20 21 22 23 24\n", 8,
                      "file ends after 3 of nrows = 4 data rows");
    expect_grid_error(HDR_5x4 CORNER ROWS_5x4 "\n40 41 42 43 44\n", 11,
                      "more than nrows = 4 data rows");
    expect_grid_error(HDR_5x4 CORNER, 5, "file ends after 0 of nrows = 4");
}

static void asc_crlf_and_blank_lines(void **state)
{
    grid g;
    (void)state;
    read_grid("ncols 5\r\nnrows 4\r\n\r\nxllcorner 100\r\nyllcorner 200\r\ncellsize 2\r\n"
              "0 1 2 3 4\r\n10 11 12 13 14\r\n\r\n20 21 22 23 24\r\n30 31 32 33 34", &g);
    assert_int_equal(g.st, FSA_FILE_OK);
    assert_close_abs(fsa_terrain_sample(&g.t, 4, 0), 34.0, 0.0);
    free(g.cells);
}

static void missing_files_are_reported(void **state)
{
    fsa_file_error e;
    fsa_terrain t;
    fsa_cell *cells;
    double *xy;
    int n;
    fsa_vehicle v;
    const char *p = "/nonexistent/fsa.file";
    (void)state;
    assert_input_error(fsa_read_asc(p, &t, &cells, &e), &e, p, 0, "cannot open");
    assert_input_error(fsa_read_path_csv(p, &xy, &n, &e), &e, p, 0, "cannot open");
    assert_input_error(fsa_read_vehicle_ini(p, &v, &e), &e, p, 0, "cannot open");
}

/* ------------------------------------------------------------------ */
/* Path CSV                                                            */

typedef struct path_read {
    double *xy;
    int n;
    fsa_file_status st;
    fsa_file_error e;
    char path[64];
} path_read;

static void read_path(const char *text, path_read *r)
{
    write_temp(text, r->path);
    r->st = fsa_read_path_csv(r->path, &r->xy, &r->n, &r->e);
    unlink(r->path);
    if (r->st != FSA_FILE_OK) {
        assert_null(r->xy);
    }
}

static void expect_path_error(const char *text, int line, const char *needle)
{
    path_read r;
    read_path(text, &r);
    assert_input_error(r.st, &r.e, r.path, line, needle);
}

static void csv_valid(void **state)
{
    path_read r;
    (void)state;
    read_path("x,y \r\n1.5,2\r\n 3 , -4e1 \r\n\r\n5,6", &r);
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_int_equal(r.n, 3);
    assert_close_abs(r.xy[0], 1.5, 0.0);
    assert_close_abs(r.xy[1], 2.0, 0.0);
    assert_close_abs(r.xy[2], 3.0, 0.0);
    assert_close_abs(r.xy[3], -40.0, 0.0);
    assert_close_abs(r.xy[5], 6.0, 0.0);
    free(r.xy);
}

static void csv_malformed(void **state)
{
    (void)state;
    expect_path_error("", 0, "empty file");
    expect_path_error("x;y\n1;2\n", 1, "header must be 'x,y'");
    expect_path_error("y,x\n1,2\n3,4\n", 1, "header must be 'x,y'");
    expect_path_error("x,y\n", 0, "at least 2 points, got 0");
    expect_path_error("x,y\n1,2\n", 0, "at least 2 points, got 1");
    expect_path_error("x,y\n1,2\n3,abc\n", 3, "y: 'abc' is not a finite number");
    expect_path_error("x,y\n1,2\n,4\n", 3, "x: '' is not a finite number");
    expect_path_error("x,y\n1,2\n3,nan\n", 3, "'nan' is not a finite number");
    expect_path_error("x,y\n1,2\n3,4,5\n", 3, "expected 2 columns 'x,y', got 3");
    expect_path_error("x,y\n1,2\n3\n", 3, "expected 2 columns 'x,y', got 1");
    expect_path_error("x,y\n1,2\n3,4\n3,4.0\n", 4, "repeats the previous point");
}

/* ------------------------------------------------------------------ */
/* Vehicle INI                                                         */

/* The default vehicle of docs/model.md §Vehicle, one key per line 2..12. */
static const char *const ini_lines[] = {
    "[vehicle]", "mass = 300", "wheelbase = 1.6", "track = 1.2", "cg_behind_front = 0.8",
    "cg_height = 0.6", "ixx = 50", "iyy = 80", "izz = 90", "mu_x = 0.8", "mu_y = 0.7",
    "v_max = 10",
};
#define INI_LINES ((int)(sizeof ini_lines / sizeof ini_lines[0]))

/* The default file with line `line` (1-based) replaced by `repl` (which
 * may hold several lines, or be "" to drop it); line 0 replaces nothing.
 * `extra` is appended. */
static void ini_text(char *buf, size_t cap, int line, const char *repl, const char *extra)
{
    int k;
    buf[0] = '\0';
    for (k = 0; k < INI_LINES; ++k) {
        const char *text = k + 1 == line ? repl : ini_lines[k];
        if (*text != '\0') {
            strncat(buf, text, cap - strlen(buf) - 1);
            strncat(buf, "\n", cap - strlen(buf) - 1);
        }
    }
    strncat(buf, extra, cap - strlen(buf) - 1);
}

typedef struct veh_read {
    fsa_vehicle v;
    fsa_file_status st;
    fsa_file_error e;
    char path[64];
} veh_read;

static void read_vehicle(int line, const char *repl, const char *extra, veh_read *r)
{
    char text[1024];
    ini_text(text, sizeof text, line, repl, extra);
    write_temp(text, r->path);
    r->st = fsa_read_vehicle_ini(r->path, &r->v, &r->e);
    unlink(r->path);
}

static void expect_vehicle_error(int line, const char *repl, const char *extra, int err_line,
                                 const char *needle)
{
    veh_read r;
    read_vehicle(line, repl, extra, &r);
    assert_input_error(r.st, &r.e, r.path, err_line, needle);
}

/* Field by field (a struct's padding bytes are unspecified). */
static void assert_vehicle_equal(const fsa_vehicle *a, const fsa_vehicle *b)
{
    const double fa[] = {a->mass_kg, a->wheelbase_m, a->track_m, a->cg_behind_front_m,
                         a->cg_height_m, a->ixx_kgm2, a->iyy_kgm2, a->izz_kgm2, a->mu_x, a->mu_y,
                         a->v_max_mps, a->wheel_radius_m, a->load_reserve};
    const double fb[] = {b->mass_kg, b->wheelbase_m, b->track_m, b->cg_behind_front_m,
                         b->cg_height_m, b->ixx_kgm2, b->iyy_kgm2, b->izz_kgm2, b->mu_x, b->mu_y,
                         b->v_max_mps, b->wheel_radius_m, b->load_reserve};
    assert_memory_equal(fa, fb, sizeof fa);
    assert_int_equal(a->model.kind, b->model.kind);
    assert_int_equal(a->model.contacts, b->model.contacts);
    assert_int_equal(a->model.friction, b->model.friction);
    assert_int_equal(a->model.friction_sides, b->model.friction_sides);
    assert_int_equal(a->model.gyroscopic, b->model.gyroscopic);
}

static void ini_valid(void **state)
{
    veh_read r;
    fsa_vehicle d = fsa_vehicle_default();
    (void)state;
    read_vehicle(0, "", "; a comment\n# another\n", &r);
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_vehicle_equal(&r.v, &d);
}

static void ini_missing_key(void **state)
{
    (void)state;
    expect_vehicle_error(9, "", "", 0, "missing key 'izz' in [vehicle]");
    expect_vehicle_error(2, "", "", 0, "missing key 'mass'");
    expect_vehicle_error(1, "", "", 1, "outside section [vehicle]");
}

static void ini_unknown_key_and_section(void **state)
{
    (void)state;
    expect_vehicle_error(0, "", "colour = red\n", 13, "unknown key 'colour'");
    expect_vehicle_error(4, "Track = 1.2", "", 4, "unknown key 'Track'");
    expect_vehicle_error(0, "", "[engine]\n", 13, "unknown section [engine]");
    expect_vehicle_error(0, "", "[engine]\npower = 5\n", 13, "unknown section [engine]");
}

static void ini_bad_syntax_and_values(void **state)
{
    (void)state;
    expect_vehicle_error(2, "mass = heavy", "", 2, "mass: 'heavy' is not a finite number");
    expect_vehicle_error(2, "mass = inf", "", 2, "'inf' is not a finite number");
    expect_vehicle_error(3, "wheelbase 1.6", "", 3, "syntax error");
    expect_vehicle_error(0, "", "mass = 310\n", 13, "duplicate key 'mass' (first on line 2)");
}

/* Physics rejected by fsa_vehicle_validate: the core's message and the
 * line of the key that breaks the rule. */
static void ini_invalid_physics(void **state)
{
    (void)state;
    expect_vehicle_error(2, "mass = -300", "", 2, fsa_status_str(FSA_E_VEH_MASS));
    expect_vehicle_error(2, "mass = -300", "", 2, "mass = -300");
    expect_vehicle_error(5, "cg_behind_front = 2.0", "", 5, fsa_status_str(FSA_E_VEH_CG));
    expect_vehicle_error(6, "cg_height = 0", "", 6, fsa_status_str(FSA_E_VEH_GEOMETRY));
    expect_vehicle_error(8, "iyy = -1", "", 8, fsa_status_str(FSA_E_VEH_INERTIA));
    expect_vehicle_error(11, "mu_y = -0.1", "", 11, fsa_status_str(FSA_E_VEH_FRICTION));
    expect_vehicle_error(12, "v_max = 0", "", 12, fsa_status_str(FSA_E_VEH_SPEED));
}

/* wheel_radius: optional (default 0, as the default vehicle), read in
 * metres; negative, non-finite or not below cg_height is rejected at its
 * line with the core's message. */
static void ini_wheel_radius(void **state)
{
    veh_read r;
    (void)state;
    read_vehicle(0, "", "wheel_radius = 0.25\n", &r);
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_true(r.v.wheel_radius_m == 0.25);
    read_vehicle(0, "", "", &r);
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_true(r.v.wheel_radius_m == 0.0);
    expect_vehicle_error(0, "", "wheel_radius = -0.1\n", 13, fsa_status_str(FSA_E_VEH_GEOMETRY));
    expect_vehicle_error(0, "", "wheel_radius = 0.7\n", 13, "wheel_radius = 0.7");
    expect_vehicle_error(0, "", "wheel_radius = nan\n", 13, "is not a finite number");
}

/* load_reserve: optional (default 0), a fraction; outside [0, 0.5] or
 * not finite is rejected at its line with the core's message. */
static void ini_load_reserve(void **state)
{
    veh_read r;
    (void)state;
    read_vehicle(0, "", "load_reserve = 0.05\n", &r);
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_true(r.v.load_reserve == 0.05);
    read_vehicle(0, "", "", &r);
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_true(r.v.load_reserve == 0.0);
    expect_vehicle_error(0, "", "load_reserve = -0.01\n", 13, fsa_status_str(FSA_E_VEH_RESERVE));
    expect_vehicle_error(0, "", "load_reserve = 0.6\n", 13, "load_reserve = 0.6");
    expect_vehicle_error(0, "", "load_reserve = inf\n", 13, "is not a finite number");
}

/* The model keys: every choice lands in v.model; exact3d-only keys with
 * quasi3d, unknown words and ranges are errors at their line. */
static void ini_model_keys(void **state)
{
    veh_read r;
    (void)state;
    read_vehicle(0, "", "model = exact3d\ncontacts = four\nfriction = circumscribed\n"
                        "friction_sides = 4\ngyroscopic = 1\n", &r);
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_int_equal(r.v.model.kind, FSA_MODEL_EXACT3D);
    assert_int_equal(r.v.model.contacts, FSA_CONTACTS_FOUR);
    assert_int_equal(r.v.model.friction, FSA_X3_CIRCUMSCRIBED);
    assert_int_equal(r.v.model.friction_sides, 4);
    assert_int_equal(r.v.model.gyroscopic, 1);
    read_vehicle(0, "", "model = exact3d\n", &r); /* the exact model's defaults */
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_int_equal(r.v.model.kind, FSA_MODEL_EXACT3D);
    assert_int_equal(r.v.model.contacts, FSA_CONTACTS_TRICYCLE);
    assert_int_equal(r.v.model.friction, FSA_X3_INSCRIBED);
    assert_int_equal(r.v.model.friction_sides, 8);
    assert_int_equal(r.v.model.gyroscopic, 0);
    read_vehicle(0, "", "model = quasi3d\n", &r);
    assert_int_equal(r.st, FSA_FILE_OK);
    assert_int_equal(r.v.model.kind, FSA_MODEL_QUASI3D);
    expect_vehicle_error(0, "", "model = exact\n", 13, "model must be quasi3d or exact3d, not 'exact'");
    expect_vehicle_error(0, "", "friction = inscribed\n", 13,
                         "'friction' applies to model = exact3d only");
    expect_vehicle_error(0, "", "model = quasi3d\ncontacts = four\n", 14,
                         "'contacts' applies to model = exact3d only");
    expect_vehicle_error(0, "", "model = exact3d\ncontacts = six\n", 14,
                         "contacts must be tricycle or four, not 'six'");
    expect_vehicle_error(0, "", "model = exact3d\nfriction = cone\n", 14,
                         "friction must be inscribed or circumscribed, not 'cone'");
    expect_vehicle_error(0, "", "model = exact3d\nfriction_sides = 9\n", 14,
                         "friction_sides must be 3 .. 8, not 9");
    expect_vehicle_error(0, "", "model = exact3d\nfriction_sides = 2\n", 14,
                         "friction_sides must be 3 .. 8, not 2");
    expect_vehicle_error(0, "", "model = exact3d\ngyroscopic = 2\n", 14,
                         "gyroscopic must be 0 or 1, not 2");
    expect_vehicle_error(0, "", "model = exact3d\nmodel = exact3d\n", 14, "duplicate key 'model'");
}

static void ini_long_line_is_an_error(void **state)
{
    char repl[400];
    (void)state;
    memset(repl, ' ', sizeof repl);
    memcpy(repl, "mass = 300", 10);
    repl[sizeof repl - 1] = '\0';
    expect_vehicle_error(2, repl, "", 2, "line longer than");
}

/* ------------------------------------------------------------------ */
/* Raw half-plane files (fsa_constraints_csv.h)                        */

/* Rows grouped by point, as written; comments and blank lines skipped. */
static void constraints_rows_by_point(void **state)
{
    char path[64];
    fsa_constraints c;
    fsa_file_error e;
    (void)state;
    write_temp("# a comment\n k , s , a , b , c \n0,0,1,0,-1.5\n0,0,-1,0,-2\n\n1,0.5,0,1,-64\n"
               "2,1.25,0,0,0.5\n",
               path);
    assert_int_equal(fsa_read_constraints_csv(path, &c, &e), FSA_FILE_OK);
    assert_int_equal(c.n_points, 3);
    assert_int_equal(c.n_rows, 4);
    assert_int_equal(c.first[0], 0);
    assert_int_equal(c.first[1], 2);
    assert_int_equal(c.first[2], 3);
    assert_int_equal(c.first[3], 4);
    assert_true(c.s[1] == 0.5 && c.s[2] == 1.25);
    assert_true(c.abc[3] == -1.0 && c.abc[8] == -64.0 && c.abc[11] == 0.5); /* (0, 0, c) kept */
    fsa_constraints_free(&c);
    unlink(path);
}

/* Every malformed file: its line and the problem. */
static void constraints_errors_name_line(void **state)
{
    static const struct {
        const char *text;
        int line;
        const char *needle;
    } cases[] = {
        {"x,y\n0,0,1,0,1\n", 1, "header"},
        {"k,s,a,b,c\n1,0,1,0,1\n", 2, "first point"},
        {"k,s,a,b,c\n0,0,1,0,1\n2,1,1,0,1\n", 3, "grow by 1"},
        {"k,s,a,b,c\n0,0,1,0,1\n1,0,1,0,1\n", 3, "increase strictly"},
        {"k,s,a,b,c\n0,0,1,0,1\n0,0.5,1,0,1\n", 3, "differs"},
        {"k,s,a,b,c\n0,0,1,nan,1\n", 2, "finite"},
        {"k,s,a,b,c\n0,0,1,0\n", 2, "5 fields"},
        {"k,s,a,b,c\n-1,0,1,0,1\n", 2, "non-negative"},
        {"k,s,a,b,c\n0,0,1e200,1e200,1\n", 2, "invalid half-plane"},
        {"k,s,a,b,c\n", 1, "no half-planes"},
        {"# only a comment\n", 1, "no header"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char path[64];
        fsa_constraints c;
        fsa_file_error e;
        fsa_file_status st;
        write_temp(cases[i].text, path);
        st = fsa_read_constraints_csv(path, &c, &e);
        assert_input_error(st, &e, path, cases[i].line, cases[i].needle);
        assert_null(c.s);
        unlink(path);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(constraints_rows_by_point),
        cmocka_unit_test(constraints_errors_name_line),
        cmocka_unit_test(asc_first_row_is_northernmost),
        cmocka_unit_test(asc_center_and_corner_agree),
        cmocka_unit_test(asc_keys_any_case_any_order),
        cmocka_unit_test(asc_nodata_is_unknown),
        cmocka_unit_test(asc_without_nodata_key_values_are_heights),
        cmocka_unit_test(asc_high_terrain_keeps_its_heights),
        cmocka_unit_test(asc_relief_beyond_the_cell_type),
        cmocka_unit_test(asc_missing_keys),
        cmocka_unit_test(asc_bad_header_values),
        cmocka_unit_test(asc_bad_values),
        cmocka_unit_test(asc_wrong_value_counts),
        cmocka_unit_test(asc_crlf_and_blank_lines),
        cmocka_unit_test(missing_files_are_reported),
        cmocka_unit_test(csv_valid),
        cmocka_unit_test(csv_malformed),
        cmocka_unit_test(ini_valid),
        cmocka_unit_test(ini_missing_key),
        cmocka_unit_test(ini_unknown_key_and_section),
        cmocka_unit_test(ini_bad_syntax_and_values),
        cmocka_unit_test(ini_invalid_physics),
        cmocka_unit_test(ini_model_keys),
        cmocka_unit_test(ini_wheel_radius),
        cmocka_unit_test(ini_load_reserve),
        cmocka_unit_test(ini_long_line_is_an_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
