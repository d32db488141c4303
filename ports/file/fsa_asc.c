/* File port: the ESRI ASCII grid reader (fsa_read_asc, see fsa_files.h)
 * over the port's shared line reader (fsa_lines.h). */
#include "fsa_files.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fsa/status.h"
#include "fsa_lines.h"

enum asc_key {
    K_NCOLS, K_NROWS, K_XLLCORNER, K_XLLCENTER, K_YLLCORNER, K_YLLCENTER,
    K_CELLSIZE, K_NODATA, K_COUNT
};

static const char *const asc_key_name[K_COUNT] = {
    "ncols", "nrows", "xllcorner", "xllcenter", "yllcorner", "yllcenter",
    "cellsize", "NODATA_value"
};

typedef struct asc_header {
    double value[K_COUNT];
    int line[K_COUNT]; /* line of the key, 0 = not given */
} asc_header;

typedef struct asc_grid {
    int32_t nx, ny;
    double cell, x0, y0; /* x0, y0: centre of the south-west cell */
} asc_grid;

static int asc_key_index(const char *name)
{
    int k;
    for (k = 0; k < K_COUNT; ++k) {
        if (fsa_same_nocase(name, asc_key_name[k])) {
            return k;
        }
    }
    return -1;
}

/* One "key value" header line. */
static fsa_file_status asc_header_line(asc_header *h, char *text, int line,
                                       fsa_file_error *err)
{
    char *cur = text, *key = fsa_line_token(&cur), *val = fsa_line_token(&cur);
    int k = asc_key_index(key);
    double v;
    if (k < 0) {
        return fsa_file_bad(err, line, "unknown header key '%.40s'", key);
    }
    if (val == NULL || fsa_line_token(&cur) != NULL) {
        return fsa_file_bad(err, line, "header line must be '%s <value>'", asc_key_name[k]);
    }
    if (h->line[k] != 0) {
        return fsa_file_bad(err, line, "duplicate header key '%s' (first on line %d)",
                   asc_key_name[k], h->line[k]);
    }
    if (!fsa_parse_finite(val, &v)) {
        return fsa_file_bad(err, line, "%s: '%.40s' is not a finite number", asc_key_name[k], val);
    }
    h->value[k] = v;
    h->line[k] = line;
    return FSA_FILE_OK;
}

/* Read header lines up to the first line not starting with a letter,
 * which is left in lr->buf. Returns 1 (a data line is pending), 0 (end
 * of file) or a negative fsa_file_status. */
static int asc_read_header(fsa_line_reader *lr, asc_header *h, fsa_file_error *err)
{
    int r;
    memset(h, 0, sizeof *h);
    while ((r = fsa_line_read_content(lr, err)) == 1) {
        char *text = fsa_line_trim(lr->buf);
        if (!isalpha((unsigned char)text[0])) {
            return 1;
        }
        if (asc_header_line(h, text, lr->line, err) != FSA_FILE_OK) {
            return FSA_FILE_E_INPUT;
        }
    }
    return r;
}

/* ncols or nrows: an integer within the terrain's bounds. */
static fsa_file_status asc_dim(const asc_header *h, int k, int32_t *out,
                               fsa_file_error *err)
{
    double v = h->value[k];
    if (h->line[k] == 0) {
        return fsa_file_bad(err, 0, "missing header key '%s'", asc_key_name[k]);
    }
    if (v != floor(v)) {
        return fsa_file_bad(err, h->line[k], "%s must be an integer, got %g", asc_key_name[k], v);
    }
    if (v <= 0.0) {
        return fsa_file_bad(err, h->line[k], "%s must be positive, got %g", asc_key_name[k], v);
    }
    if (v > FSA_TERRAIN_MAX_DIM) {
        return fsa_file_bad(err, h->line[k], "%s = %g exceeds FSA_TERRAIN_MAX_DIM (%d)",
                   asc_key_name[k], v, FSA_TERRAIN_MAX_DIM);
    }
    if (v < 4.0) {
        /* the bicubic stencil needs 4 samples (fsa_terrain_init) */
        return fsa_file_bad(err, h->line[k], "%s must be at least 4, got %g", asc_key_name[k], v);
    }
    *out = (int32_t)v;
    return FSA_FILE_OK;
}

/* Centre of the first cell along one axis, from exactly one of the
 * corner or centre keys. */
static fsa_file_status asc_origin(const asc_header *h, int corner, int center,
                                  double cell, double *out, fsa_file_error *err)
{
    if (h->line[corner] != 0 && h->line[center] != 0) {
        int later = h->line[corner] > h->line[center] ? h->line[corner] : h->line[center];
        return fsa_file_bad(err, later, "both %s and %s given", asc_key_name[corner],
                   asc_key_name[center]);
    }
    if (h->line[corner] != 0) {
        *out = h->value[corner] + 0.5 * cell;
    } else if (h->line[center] != 0) {
        *out = h->value[center];
    } else {
        return fsa_file_bad(err, 0, "missing header key '%s' (or '%s')", asc_key_name[corner],
                   asc_key_name[center]);
    }
    return FSA_FILE_OK;
}

static fsa_file_status asc_header_check(const asc_header *h, asc_grid *g,
                                        fsa_file_error *err)
{
    fsa_file_status st;
    if ((st = asc_dim(h, K_NCOLS, &g->nx, err)) != FSA_FILE_OK ||
        (st = asc_dim(h, K_NROWS, &g->ny, err)) != FSA_FILE_OK) {
        return st;
    }
    if (h->line[K_CELLSIZE] == 0) {
        return fsa_file_bad(err, 0, "missing header key 'cellsize'");
    }
    g->cell = h->value[K_CELLSIZE];
    if (!(g->cell > 0.0)) {
        return fsa_file_bad(err, h->line[K_CELLSIZE], "cellsize must be positive, got %g", g->cell);
    }
    if ((st = asc_origin(h, K_XLLCORNER, K_XLLCENTER, g->cell, &g->x0, err)) != FSA_FILE_OK) {
        return st;
    }
    return asc_origin(h, K_YLLCORNER, K_YLLCENTER, g->cell, &g->y0, err);
}

/* The grid's values as read, before they go into the terrain. */
typedef struct asc_values {
    float *v;      /* v[i + nx*j], j counted from the south; NaN = NODATA */
    double lo, hi; /* range of the known values; lo > hi while there is none */
} asc_values;

/* One data line: row r (0 = northernmost) of exactly nx values. */
static fsa_file_status asc_data_row(const asc_grid *g, const asc_header *h, char *text,
                                    int32_t r, int line, asc_values *vals, fsa_file_error *err)
{
    char *cur = text, *tok;
    int32_t i = 0, j = g->ny - 1 - r; /* logical rows count from the south */
    while ((tok = fsa_line_token(&cur)) != NULL) {
        double v;
        if (i >= g->nx) { /* keep counting for the message */
            ++i;
            continue;
        }
        if (!fsa_parse_finite(tok, &v)) {
            return fsa_file_bad(err, line, "'%.40s' is not a finite number (row %ld, column %ld)",
                       tok, (long)r + 1, (long)i + 1);
        }
        if (h->line[K_NODATA] != 0 && v == h->value[K_NODATA]) {
            v = NAN; /* unknown: the core never invents terrain */
        } else if (fabs(v) > FLT_MAX) {
            return fsa_file_bad(err, line, "'%.40s' is out of float range (row %ld, column %ld)",
                       tok, (long)r + 1, (long)i + 1);
        } else {
            vals->lo = fmin(vals->lo, v);
            vals->hi = fmax(vals->hi, v);
        }
        vals->v[i + g->nx * j] = (float)v;
        ++i;
    }
    if (i != g->nx) {
        return fsa_file_bad(err, line, "data row %ld has %ld values, expected ncols = %ld",
                   (long)r + 1, (long)i, (long)g->nx);
    }
    return FSA_FILE_OK;
}

/* The pending data line and the rest of the file: exactly ny rows. */
static fsa_file_status asc_read_data(fsa_line_reader *lr, const asc_grid *g, const asc_header *h,
                                     int pending, asc_values *vals, fsa_file_error *err)
{
    int32_t r;
    int more = pending;
    for (r = 0; r < g->ny; ++r) {
        fsa_file_status st;
        if (more < 0) {
            return (fsa_file_status)more;
        }
        if (more == 0) {
            return fsa_file_bad(err, lr->line, "file ends after %ld of nrows = %ld data rows",
                       (long)r, (long)g->ny);
        }
        st = asc_data_row(g, h, lr->buf, r, lr->line, vals, err);
        if (st != FSA_FILE_OK) {
            return st;
        }
        more = fsa_line_read_content(lr, err);
    }
    if (more < 0) {
        return (fsa_file_status)more;
    }
    if (more == 1) {
        return fsa_file_bad(err, lr->line, "more than nrows = %ld data rows", (long)g->ny);
    }
    return FSA_FILE_OK;
}

/* Terrain over a new cell buffer holding vals. Heights are stored relative
 * to the (whole-metre) middle of their range, so that the int16 cell build
 * (about +-32 m around z_ref_m) holds as much relief as it can; a height
 * the cell type still cannot hold is an error here, where fsa_terrain_set
 * would silently make it unknown. */
static fsa_file_status asc_build(fsa_terrain *t, fsa_cell **cells, const asc_grid *g,
                                 const asc_values *vals, fsa_file_error *err)
{
    int32_t i, j;
    fsa_status ts;
    *cells = malloc((size_t)g->nx * (size_t)g->ny * sizeof **cells);
    if (*cells == NULL) {
        return fsa_file_nomem(err);
    }
    /* g is complete: asc_header_check returned FSA_FILE_OK (the analyzer
     * does not follow that contract). */
    ts = fsa_terrain_init(t, *cells, g->nx * g->ny, g->nx, g->ny, g->cell, g->x0, g->y0); // NOLINT(clang-analyzer-core.CallAndMessage)
    if (ts != FSA_OK) {
        return fsa_file_bad(err, 0, "terrain rejected: %s", fsa_status_str(ts));
    }
    t->z_ref_m = vals->lo <= vals->hi ? floor(0.5 * (vals->lo + vals->hi) + 0.5) : 0.0;
    for (j = 0; j < g->ny; ++j) {
        for (i = 0; i < g->nx; ++i) {
            double z = vals->v[i + g->nx * j];
            if (fsa_terrain_set(t, i, j, z) != FSA_OK ||
                (!isnan(z) && isnan(fsa_terrain_sample(t, i, j)))) {
                return fsa_file_bad(err, 0, "heights %g to %g m do not fit the terrain's cell type",
                           vals->lo, vals->hi);
            }
        }
    }
    return FSA_FILE_OK;
}

fsa_file_status fsa_read_asc(const char *path, fsa_terrain *t, fsa_cell **cells,
                             fsa_file_error *err)
{
    fsa_line_reader lr = {NULL, NULL, 0, 0};
    asc_values vals = {NULL, HUGE_VAL, -HUGE_VAL};
    asc_header h;
    asc_grid g;
    fsa_file_status st;
    int pending;
    fsa_file_err_begin(err, path);
    *cells = NULL;
    if ((st = fsa_file_open(path, &lr.f, err)) != FSA_FILE_OK) {
        return st;
    }
    pending = asc_read_header(&lr, &h, err);
    st = pending < 0 ? (fsa_file_status)pending : asc_header_check(&h, &g, err);
    if (st == FSA_FILE_OK) {
        /* g set: asc_header_check returned FSA_FILE_OK. */
        vals.v = malloc((size_t)g.nx * (size_t)g.ny * sizeof *vals.v); // NOLINT(clang-analyzer-core.UndefinedBinaryOperatorResult)
        st = vals.v == NULL ? fsa_file_nomem(err) : asc_read_data(&lr, &g, &h, pending, &vals, err);
    }
    if (st == FSA_FILE_OK) {
        st = asc_build(t, cells, &g, &vals, err);
    }
    fclose(lr.f);
    free(lr.buf);
    free(vals.v);
    if (st != FSA_FILE_OK) {
        free(*cells);
        *cells = NULL;
    }
    return st;
}
