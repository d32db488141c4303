/* File port: ESRI ASCII grid, path CSV and vehicle INI readers
 * (see fsa_files.h). Uses stdio and malloc, unlike the core. */
#include "fsa_files.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "fsa/status.h"

/* Longest line the CSV and grid readers accept: a full 8192-column grid
 * row is about 100 KiB, so this only stops runaway (binary) input. */
#define LINE_MAX_BYTES ((size_t)1 << 24)

/* ------------------------------------------------------------------ */
/* Errors                                                              */

static void err_begin(fsa_file_error *err, const char *path)
{
    size_t n = strlen(path);
    if (n >= sizeof err->file) {
        n = sizeof err->file - 1;
    }
    memcpy(err->file, path, n);
    err->file[n] = '\0';
    err->line = 0;
    err->msg[0] = '\0';
}

static fsa_file_status verr(fsa_file_error *err, fsa_file_status st, int line,
                            const char *fmt, va_list ap)
{
    err->line = line;
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    return st;
}

/* Record a content problem at line (0: not line-specific). */
static fsa_file_status bad(fsa_file_error *err, int line, const char *fmt, ...)
{
    fsa_file_status st;
    va_list ap;
    va_start(ap, fmt);
    st = verr(err, FSA_FILE_E_INPUT, line, fmt, ap);
    va_end(ap);
    return st;
}

static fsa_file_status nomem(fsa_file_error *err)
{
    err->line = 0;
    snprintf(err->msg, sizeof err->msg, "out of memory");
    return FSA_FILE_E_NOMEM;
}

static fsa_file_status open_input(const char *path, FILE **f, fsa_file_error *err)
{
    *f = fopen(path, "r");
    if (*f == NULL) {
        return bad(err, 0, "cannot open: %s", strerror(errno));
    }
    return FSA_FILE_OK;
}

/* ------------------------------------------------------------------ */
/* Lines, tokens, numbers                                              */

typedef struct line_reader {
    FILE *f;
    char *buf;   /* current line, trailing white space (CR, LF) removed */
    size_t cap;
    int line;    /* 1-based number of the current line */
} line_reader;

/* Make room for at least 64 more bytes after len (so fgets always has
 * space to make progress). */
static int line_grow(line_reader *lr, size_t len)
{
    size_t cap = lr->cap ? lr->cap : 256;
    char *p;
    while (cap - len < 64) {
        cap *= 2;
    }
    if (cap == lr->cap) {
        return 1;
    }
    p = realloc(lr->buf, cap);
    if (p == NULL) {
        return 0;
    }
    lr->buf = p;
    lr->cap = cap;
    return 1;
}

/* Read the next line of any length (fgets in chunks, since getline is not
 * C99). Returns 1, 0 at end of file, or a negative fsa_file_status. */
static int read_line(line_reader *lr, fsa_file_error *err)
{
    size_t len = 0;
    for (;;) {
        if (len > LINE_MAX_BYTES) {
            return bad(err, lr->line + 1, "line longer than %lu bytes",
                       (unsigned long)LINE_MAX_BYTES);
        }
        if (!line_grow(lr, len)) {
            return nomem(err);
        }
        if (fgets(lr->buf + len, (int)(lr->cap - len), lr->f) == NULL) {
            break;
        }
        len += strlen(lr->buf + len);
        if (len > 0 && lr->buf[len - 1] == '\n') {
            break;
        }
    }
    if (ferror(lr->f)) {
        return bad(err, lr->line + 1, "read error: %s", strerror(errno));
    }
    if (len == 0) {
        return 0;
    }
    while (len > 0 && isspace((unsigned char)lr->buf[len - 1])) {
        --len;
    }
    lr->buf[len] = '\0';
    lr->line++;
    return 1;
}

/* The next line that is not blank; same returns as read_line. */
static int read_content_line(line_reader *lr, fsa_file_error *err)
{
    int r;
    while ((r = read_line(lr, err)) == 1 && lr->buf[0] == '\0') {
    }
    return r;
}

/* Next white-space separated token of *cursor (NUL-terminated in place),
 * or NULL when none is left. */
static char *take_token(char **cursor)
{
    char *s = *cursor, *e;
    while (*s != '\0' && isspace((unsigned char)*s)) {
        ++s;
    }
    if (*s == '\0') {
        *cursor = s;
        return NULL;
    }
    e = s;
    while (*e != '\0' && !isspace((unsigned char)*e)) {
        ++e;
    }
    if (*e != '\0') {
        *e++ = '\0';
    }
    *cursor = e;
    return s;
}

/* Strip leading and trailing white space in place. */
static char *trim(char *s)
{
    size_t n;
    while (isspace((unsigned char)*s)) {
        ++s;
    }
    n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1])) {
        s[--n] = '\0';
    }
    return s;
}

/* 1 if tok is one finite number and nothing else. Overflow gives HUGE_VAL
 * and so fails the finiteness test; "nan" and "inf" fail it too. */
static int parse_finite(const char *tok, double *out)
{
    char *end;
    double v;
    if (*tok == '\0') {
        return 0;
    }
    v = strtod(tok, &end);
    if (*end != '\0' || !isfinite(v)) {
        return 0;
    }
    *out = v;
    return 1;
}

/* ASCII case-insensitive equality (strcasecmp is POSIX, not C99). */
static int same_nocase(const char *a, const char *b)
{
    while (*a != '\0' && tolower((unsigned char)*a) == tolower((unsigned char)*b)) {
        ++a;
        ++b;
    }
    return *a == '\0' && *b == '\0';
}

/* ------------------------------------------------------------------ */
/* ESRI ASCII grid                                                     */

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
        if (same_nocase(name, asc_key_name[k])) {
            return k;
        }
    }
    return -1;
}

/* One "key value" header line. */
static fsa_file_status asc_header_line(asc_header *h, char *text, int line,
                                       fsa_file_error *err)
{
    char *cur = text, *key = take_token(&cur), *val = take_token(&cur);
    int k = asc_key_index(key);
    double v;
    if (k < 0) {
        return bad(err, line, "unknown header key '%.40s'", key);
    }
    if (val == NULL || take_token(&cur) != NULL) {
        return bad(err, line, "header line must be '%s <value>'", asc_key_name[k]);
    }
    if (h->line[k] != 0) {
        return bad(err, line, "duplicate header key '%s' (first on line %d)",
                   asc_key_name[k], h->line[k]);
    }
    if (!parse_finite(val, &v)) {
        return bad(err, line, "%s: '%.40s' is not a finite number", asc_key_name[k], val);
    }
    h->value[k] = v;
    h->line[k] = line;
    return FSA_FILE_OK;
}

/* Read header lines up to the first line not starting with a letter,
 * which is left in lr->buf. Returns 1 (a data line is pending), 0 (end
 * of file) or a negative fsa_file_status. */
static int asc_read_header(line_reader *lr, asc_header *h, fsa_file_error *err)
{
    int r;
    memset(h, 0, sizeof *h);
    while ((r = read_content_line(lr, err)) == 1) {
        char *text = trim(lr->buf);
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
        return bad(err, 0, "missing header key '%s'", asc_key_name[k]);
    }
    if (v != floor(v)) {
        return bad(err, h->line[k], "%s must be an integer, got %g", asc_key_name[k], v);
    }
    if (v <= 0.0) {
        return bad(err, h->line[k], "%s must be positive, got %g", asc_key_name[k], v);
    }
    if (v > FSA_TERRAIN_MAX_DIM) {
        return bad(err, h->line[k], "%s = %g exceeds FSA_TERRAIN_MAX_DIM (%d)",
                   asc_key_name[k], v, FSA_TERRAIN_MAX_DIM);
    }
    if (v < 4.0) {
        /* the bicubic stencil needs 4 samples (fsa_terrain_init) */
        return bad(err, h->line[k], "%s must be at least 4, got %g", asc_key_name[k], v);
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
        return bad(err, later, "both %s and %s given", asc_key_name[corner],
                   asc_key_name[center]);
    }
    if (h->line[corner] != 0) {
        *out = h->value[corner] + 0.5 * cell;
    } else if (h->line[center] != 0) {
        *out = h->value[center];
    } else {
        return bad(err, 0, "missing header key '%s' (or '%s')", asc_key_name[corner],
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
        return bad(err, 0, "missing header key 'cellsize'");
    }
    g->cell = h->value[K_CELLSIZE];
    if (!(g->cell > 0.0)) {
        return bad(err, h->line[K_CELLSIZE], "cellsize must be positive, got %g", g->cell);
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
    while ((tok = take_token(&cur)) != NULL) {
        double v;
        if (i >= g->nx) { /* keep counting for the message */
            ++i;
            continue;
        }
        if (!parse_finite(tok, &v)) {
            return bad(err, line, "'%.40s' is not a finite number (row %ld, column %ld)",
                       tok, (long)r + 1, (long)i + 1);
        }
        if (h->line[K_NODATA] != 0 && v == h->value[K_NODATA]) {
            v = NAN; /* unknown: the core never invents terrain */
        } else if (fabs(v) > FLT_MAX) {
            return bad(err, line, "'%.40s' is out of float range (row %ld, column %ld)",
                       tok, (long)r + 1, (long)i + 1);
        } else {
            vals->lo = fmin(vals->lo, v);
            vals->hi = fmax(vals->hi, v);
        }
        vals->v[i + g->nx * j] = (float)v;
        ++i;
    }
    if (i != g->nx) {
        return bad(err, line, "data row %ld has %ld values, expected ncols = %ld",
                   (long)r + 1, (long)i, (long)g->nx);
    }
    return FSA_FILE_OK;
}

/* The pending data line and the rest of the file: exactly ny rows. */
static fsa_file_status asc_read_data(line_reader *lr, const asc_grid *g, const asc_header *h,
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
            return bad(err, lr->line, "file ends after %ld of nrows = %ld data rows",
                       (long)r, (long)g->ny);
        }
        st = asc_data_row(g, h, lr->buf, r, lr->line, vals, err);
        if (st != FSA_FILE_OK) {
            return st;
        }
        more = read_content_line(lr, err);
    }
    if (more < 0) {
        return (fsa_file_status)more;
    }
    if (more == 1) {
        return bad(err, lr->line, "more than nrows = %ld data rows", (long)g->ny);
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
        return nomem(err);
    }
    /* g is complete: asc_header_check returned FSA_FILE_OK (the analyzer
     * does not follow that contract). */
    ts = fsa_terrain_init(t, *cells, g->nx * g->ny, g->nx, g->ny, g->cell, g->x0, g->y0); // NOLINT(clang-analyzer-core.CallAndMessage)
    if (ts != FSA_OK) {
        return bad(err, 0, "terrain rejected: %s", fsa_status_str(ts));
    }
    t->z_ref_m = vals->lo <= vals->hi ? floor(0.5 * (vals->lo + vals->hi) + 0.5) : 0.0;
    for (j = 0; j < g->ny; ++j) {
        for (i = 0; i < g->nx; ++i) {
            double z = vals->v[i + g->nx * j];
            if (fsa_terrain_set(t, i, j, z) != FSA_OK ||
                (!isnan(z) && isnan(fsa_terrain_sample(t, i, j)))) {
                return bad(err, 0, "heights %g to %g m do not fit the terrain's cell type",
                           vals->lo, vals->hi);
            }
        }
    }
    return FSA_FILE_OK;
}

fsa_file_status fsa_read_asc(const char *path, fsa_terrain *t, fsa_cell **cells,
                             fsa_file_error *err)
{
    line_reader lr = {NULL, NULL, 0, 0};
    asc_values vals = {NULL, HUGE_VAL, -HUGE_VAL};
    asc_header h;
    asc_grid g;
    fsa_file_status st;
    int pending;
    err_begin(err, path);
    *cells = NULL;
    if ((st = open_input(path, &lr.f, err)) != FSA_FILE_OK) {
        return st;
    }
    pending = asc_read_header(&lr, &h, err);
    st = pending < 0 ? (fsa_file_status)pending : asc_header_check(&h, &g, err);
    if (st == FSA_FILE_OK) {
        /* g set: asc_header_check returned FSA_FILE_OK. */
        vals.v = malloc((size_t)g.nx * (size_t)g.ny * sizeof *vals.v); // NOLINT(clang-analyzer-core.UndefinedBinaryOperatorResult)
        st = vals.v == NULL ? nomem(err) : asc_read_data(&lr, &g, &h, pending, &vals, err);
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

/* ------------------------------------------------------------------ */
/* Path CSV                                                            */

typedef struct point_list {
    double *xy;
    int n, cap;
} point_list;

static int point_push(point_list *pl, const double p[2])
{
    if (pl->n == pl->cap) {
        int cap = pl->cap ? 2 * pl->cap : 64;
        double *q;
        if (pl->cap > INT_MAX / 4) {
            return 0;
        }
        q = realloc(pl->xy, (size_t)cap * 2 * sizeof *q);
        if (q == NULL) {
            return 0;
        }
        pl->xy = q;
        pl->cap = cap;
    }
    /* p[] set: the caller's csv_row returned FSA_FILE_OK. */
    pl->xy[2 * pl->n] = p[0];     // NOLINT(clang-analyzer-core.uninitialized.Assign)
    pl->xy[2 * pl->n + 1] = p[1]; // NOLINT(clang-analyzer-core.uninitialized.Assign)
    pl->n++;
    return 1;
}

/* One "x,y" row into p. */
static fsa_file_status csv_row(char *text, int line, double p[2], fsa_file_error *err)
{
    static const char *const col[2] = {"x", "y"};
    char *field[2], *comma = strchr(text, ',');
    int k;
    if (comma == NULL || strchr(comma + 1, ',') != NULL) {
        int cols = 1;
        for (; *text != '\0'; ++text) {
            cols += *text == ',';
        }
        return bad(err, line, "expected 2 columns 'x,y', got %d", cols);
    }
    *comma = '\0';
    field[0] = trim(text);
    field[1] = trim(comma + 1);
    for (k = 0; k < 2; ++k) {
        if (!parse_finite(field[k], &p[k])) {
            return bad(err, line, "%s: '%.40s' is not a finite number", col[k], field[k]);
        }
    }
    return FSA_FILE_OK;
}

static fsa_file_status csv_read(line_reader *lr, point_list *pl, fsa_file_error *err)
{
    int r = read_content_line(lr, err);
    if (r <= 0) {
        return r < 0 ? (fsa_file_status)r : bad(err, 0, "empty file: expected the header 'x,y'");
    }
    if (strcmp(lr->buf, "x,y") != 0) {
        return bad(err, lr->line, "header must be 'x,y', got '%.40s'", lr->buf);
    }
    while ((r = read_content_line(lr, err)) == 1) {
        double p[2];
        fsa_file_status st = csv_row(lr->buf, lr->line, p, err);
        if (st != FSA_FILE_OK) {
            return st;
        }
        /* p[] set: csv_row returned FSA_FILE_OK just above. */
        if (pl->n > 0 && p[0] == pl->xy[2 * pl->n - 2] && p[1] == pl->xy[2 * pl->n - 1]) { // NOLINT(clang-analyzer-core.UndefinedBinaryOperatorResult)
            return bad(err, lr->line, "point (%g, %g) repeats the previous point", p[0], p[1]);
        }
        if (!point_push(pl, p)) {
            return nomem(err);
        }
    }
    if (r < 0) {
        return (fsa_file_status)r;
    }
    if (pl->n < 2) {
        return bad(err, 0, "path needs at least 2 points, got %d", pl->n);
    }
    return FSA_FILE_OK;
}

fsa_file_status fsa_read_path_csv(const char *path, double **xy, int *n,
                                  fsa_file_error *err)
{
    line_reader lr = {NULL, NULL, 0, 0};
    point_list pl = {NULL, 0, 0};
    fsa_file_status st;
    err_begin(err, path);
    *xy = NULL;
    *n = 0;
    if ((st = open_input(path, &lr.f, err)) != FSA_FILE_OK) {
        return st;
    }
    st = csv_read(&lr, &pl, err);
    fclose(lr.f);
    free(lr.buf);
    if (st != FSA_FILE_OK) {
        free(pl.xy);
        return st;
    }
    *xy = pl.xy;
    *n = pl.n;
    return FSA_FILE_OK;
}

/* ------------------------------------------------------------------ */
/* Vehicle INI                                                         */

/* A table-driven INI reader (libinih underneath): every key of the table
 * belongs to one section; unknown sections and keys, duplicates, values
 * that do not parse and missing required keys are errors with the line. */

#define INI_MAX_KEYS 64

typedef struct ini_ctx {
    FILE *f;
    int line;                   /* lines handed to inih so far */
    const fsa_ini_key *keys;
    int n_keys;
    int key_line[INI_MAX_KEYS]; /* 0 = key not given */
    fsa_file_error *err;
    int failed;                 /* the first error is kept */
} ini_ctx;

/* Record an error at the current line unless one is already recorded.
 * Returns 0, which is also what tells inih a handler failed. */
static int ini_fail(ini_ctx *c, const char *fmt, ...)
{
    va_list ap;
    if (!c->failed) {
        va_start(ap, fmt);
        verr(c->err, FSA_FILE_E_INPUT, c->line, fmt, ap);
        va_end(ap);
        c->failed = 1;
    }
    return 0;
}

static int ini_known_section(const ini_ctx *c, const char *s, size_t len)
{
    int k;
    for (k = 0; k < c->n_keys; ++k) {
        if (strlen(c->keys[k].section) == len && strncmp(c->keys[k].section, s, len) == 0) {
            return 1;
        }
    }
    return 0;
}

/* A "[name]" line naming no section of the table is an error. Checked on
 * the raw line because inih reports sections only through their keys. */
static void ini_check_section(ini_ctx *c, const char *s)
{
    const char *end;
    while (isspace((unsigned char)*s)) {
        ++s;
    }
    if (*s != '[' || (end = strchr(s, ']')) == NULL) {
        return; /* not a section; inih reports a malformed one */
    }
    if (!ini_known_section(c, s + 1, (size_t)(end - s - 1))) {
        ini_fail(c, "unknown section [%.*s]", (int)(end - s - 1 > 40 ? 40 : end - s - 1), s + 1);
    }
}

/* fgets-style reader for ini_parse_stream. It counts lines, because the
 * packaged libinih is built without INI_HANDLER_LINENO and the handler
 * needs the line of each key; and it refuses lines that do not fit inih's
 * buffer, which inih would otherwise split silently into two lines. */
static char *ini_read(char *str, int num, void *stream)
{
    ini_ctx *c = stream;
    size_t len;
    if (fgets(str, num, c->f) == NULL) {
        return NULL;
    }
    c->line++;
    len = strlen(str);
    if (len > 0 && str[len - 1] != '\n' && !feof(c->f)) {
        ini_fail(c, "line longer than %d characters", num - 2);
        return NULL;
    }
    ini_check_section(c, str);
    return str;
}

static int ini_key_index(const ini_ctx *c, const char *section, const char *name)
{
    int k;
    for (k = 0; k < c->n_keys; ++k) {
        if (strcmp(section, c->keys[k].section) == 0 && strcmp(name, c->keys[k].name) == 0) {
            return k;
        }
    }
    return -1;
}

/* Store one value by the key's type; 0 if it does not parse. */
static int ini_store(const fsa_ini_key *key, const char *value)
{
    double x;
    switch (key->type) {
    case FSA_INI_DOUBLE:
        if (!parse_finite(value, &x)) {
            return 0;
        }
        *(double *)key->dst = x;
        return 1;
    case FSA_INI_INT:
        if (!parse_finite(value, &x) || x != floor(x) || fabs(x) > 2147483647.0) {
            return 0;
        }
        *(int *)key->dst = (int)x;
        return 1;
    default:
        if (strlen(value) >= key->dst_size) {
            return 0;
        }
        memcpy(key->dst, value, strlen(value) + 1);
        return 1;
    }
}

static const char *ini_type_name(fsa_ini_type t)
{
    return t == FSA_INI_DOUBLE ? "a finite number" : t == FSA_INI_INT ? "an integer" : "a short string";
}

static int ini_on_key(void *user, const char *section, const char *name, const char *value)
{
    ini_ctx *c = user;
    int k = ini_key_index(c, section, name);
    if (!ini_known_section(c, section, strlen(section))) {
        for (k = 0; k < c->n_keys; ++k) { /* name the section it belongs in */
            if (strcmp(name, c->keys[k].name) == 0) {
                return ini_fail(c, "key '%.40s' outside section [%s]", name, c->keys[k].section);
            }
        }
        return ini_fail(c, "key '%.40s' outside a known section", name);
    }
    if (k < 0) {
        return ini_fail(c, "unknown key '%.40s' in [%.40s]", name, section);
    }
    if (c->key_line[k] != 0) {
        return ini_fail(c, "duplicate key '%s' (first on line %d)", name, c->key_line[k]);
    }
    if (!ini_store(&c->keys[k], value)) {
        return ini_fail(c, "%s: '%.40s' is not %s", name, value, ini_type_name(c->keys[k].type));
    }
    c->key_line[k] = c->line;
    return 1;
}

fsa_file_status fsa_read_ini(const char *path, const fsa_ini_key *keys, int n_keys,
                             int *key_line, fsa_file_error *err)
{
    ini_ctx c;
    fsa_file_status st;
    int r, k;
    err_begin(err, path);
    memset(&c, 0, sizeof c);
    if (n_keys < 1 || n_keys > INI_MAX_KEYS) {
        return bad(err, 0, "internal: %d keys in the INI table", n_keys);
    }
    c.err = err;
    c.keys = keys;
    c.n_keys = n_keys;
    if ((st = open_input(path, &c.f, err)) != FSA_FILE_OK) {
        return st;
    }
    r = ini_parse_stream(ini_read, &c, ini_on_key, &c);
    if (ferror(c.f) && !c.failed) {
        st = bad(err, c.line, "read error: %s", strerror(errno));
    } else if (c.failed) {
        st = FSA_FILE_E_INPUT;
    } else if (r > 0) {
        st = bad(err, r, "syntax error: expected 'key = value' or '[section]'");
    } else if (r < 0) {
        st = nomem(err); /* inih's only other failure: its line buffer */
    }
    fclose(c.f);
    for (k = 0; st == FSA_FILE_OK && k < n_keys; ++k) {
        if (keys[k].required && c.key_line[k] == 0) {
            st = bad(err, 0, "missing key '%s' in [%s]", keys[k].name, keys[k].section);
        }
    }
    if (key_line != NULL) {
        memcpy(key_line, c.key_line, sizeof(int) * (size_t)n_keys);
    }
    return st;
}

/* ---- The vehicle section -------------------------------------------- */

static const struct veh_key {
    const char *name;
    size_t offset; /* of the double in fsa_vehicle */
} veh_keys[] = {
    {"mass", offsetof(fsa_vehicle, mass_kg)},
    {"wheelbase", offsetof(fsa_vehicle, wheelbase_m)},
    {"track", offsetof(fsa_vehicle, track_m)},
    {"cg_behind_front", offsetof(fsa_vehicle, cg_behind_front_m)},
    {"cg_height", offsetof(fsa_vehicle, cg_height_m)},
    {"ixx", offsetof(fsa_vehicle, ixx_kgm2)},
    {"iyy", offsetof(fsa_vehicle, iyy_kgm2)},
    {"izz", offsetof(fsa_vehicle, izz_kgm2)},
    {"mu_x", offsetof(fsa_vehicle, mu_x)},
    {"mu_y", offsetof(fsa_vehicle, mu_y)},
    {"v_max", offsetof(fsa_vehicle, v_max_mps)},
    {"wheel_radius", offsetof(fsa_vehicle, wheel_radius_m)}, /* optional, default 0 */
};
#define VEH_KEYS ((int)(sizeof veh_keys / sizeof veh_keys[0]))
/* The first VEH_REQUIRED numbers are required; the rest default to 0. */
#define VEH_REQUIRED 11

/* The model keys (optional), after the VEH_KEYS numbers in the table. */
enum { MK_MODEL, MK_CONTACTS, MK_FRICTION, MK_SIDES, MK_GYRO, MODEL_KEYS };
static const char *const model_keys[MODEL_KEYS] = {"model", "contacts", "friction",
                                                   "friction_sides", "gyroscopic"};

static double *veh_field(fsa_vehicle *v, int k)
{
    return (double *)(void *)((char *)v + veh_keys[k].offset);
}

static fsa_ini_key ini_key(const char *name, fsa_ini_type type, void *dst, size_t size,
                           int required)
{
    fsa_ini_key k;
    k.section = "vehicle";
    k.name = name;
    k.type = type;
    k.dst = dst;
    k.dst_size = size;
    k.required = required;
    return k;
}

int fsa_ini_vehicle_keys(fsa_ini_vehicle *iv, fsa_ini_key *keys, int capacity)
{
    int k;
    if (capacity < FSA_INI_VEHICLE_KEYS) {
        return -1;
    }
    memset(iv, 0, sizeof *iv);
    iv->friction_sides = 8; /* the exact model's defaults (fsa_vehicle_default) */
    for (k = 0; k < VEH_KEYS; ++k) {
        keys[k] = ini_key(veh_keys[k].name, FSA_INI_DOUBLE, veh_field(&iv->vehicle, k),
                          sizeof(double), k < VEH_REQUIRED);
    }
    keys[VEH_KEYS + MK_MODEL] =
        ini_key(model_keys[MK_MODEL], FSA_INI_STRING, iv->model, sizeof iv->model, 0);
    keys[VEH_KEYS + MK_CONTACTS] =
        ini_key(model_keys[MK_CONTACTS], FSA_INI_STRING, iv->contacts, sizeof iv->contacts, 0);
    keys[VEH_KEYS + MK_FRICTION] =
        ini_key(model_keys[MK_FRICTION], FSA_INI_STRING, iv->friction, sizeof iv->friction, 0);
    keys[VEH_KEYS + MK_SIDES] =
        ini_key(model_keys[MK_SIDES], FSA_INI_INT, &iv->friction_sides, sizeof(int), 0);
    keys[VEH_KEYS + MK_GYRO] =
        ini_key(model_keys[MK_GYRO], FSA_INI_INT, &iv->gyroscopic, sizeof(int), 0);
    return FSA_INI_VEHICLE_KEYS;
}

/* The key whose value breaks the first failing rule of
 * fsa_vehicle_validate: the first one that, replaced by the default
 * vehicle's value, changes the verdict. Locating it this way keeps the
 * physics rules in one place (the core). -1 if none does. */
static int veh_culprit(const fsa_vehicle *v, fsa_status st)
{
    fsa_vehicle def = fsa_vehicle_default();
    int k;
    for (k = 0; k < VEH_KEYS; ++k) {
        fsa_vehicle probe = *v;
        *veh_field(&probe, k) = *veh_field(&def, k);
        if (fsa_vehicle_validate(&probe) != st) {
            return k;
        }
    }
    return -1;
}

/* Index of word in words[0..n-1] (empty text: 0, the default), or -1. */
static int word_index(const char *text, const char *const *words, int n)
{
    int i;
    if (text[0] == '\0') {
        return 0;
    }
    for (i = 0; i < n; ++i) {
        if (strcmp(text, words[i]) == 0) {
            return i;
        }
    }
    return -1;
}

/* The model keys into v->model; every error names its key's line. */
static fsa_file_status parse_model(const fsa_ini_vehicle *iv, const int *line, fsa_vehicle *v,
                                   fsa_file_error *err)
{
    static const char *const kinds[] = {"quasi3d", "exact3d"};
    static const char *const contacts[] = {"tricycle", "four"};
    static const char *const frictions[] = {"inscribed", "circumscribed"};
    int kind = word_index(iv->model, kinds, 2), c = word_index(iv->contacts, contacts, 2);
    int f = word_index(iv->friction, frictions, 2), k;
    if (kind < 0) {
        return bad(err, line[MK_MODEL], "model must be quasi3d or exact3d, not '%s'", iv->model);
    }
    for (k = MK_CONTACTS; kind == 0 && k < MODEL_KEYS; ++k) {
        if (line[k] != 0) {
            return bad(err, line[k], "'%s' applies to model = exact3d only",
                       model_keys[k]);
        }
    }
    if (c < 0) {
        return bad(err, line[MK_CONTACTS], "contacts must be tricycle or four, not '%s'",
                   iv->contacts);
    }
    if (f < 0) {
        return bad(err, line[MK_FRICTION], "friction must be inscribed or circumscribed, not '%s'",
                   iv->friction);
    }
    if (iv->friction_sides < 3 || iv->friction_sides > FSA_X3_MAX_SIDES) {
        return bad(err, line[MK_SIDES], "friction_sides must be 3 .. %d, not %d", FSA_X3_MAX_SIDES,
                   iv->friction_sides);
    }
    if (iv->gyroscopic != 0 && iv->gyroscopic != 1) {
        return bad(err, line[MK_GYRO], "gyroscopic must be 0 or 1, not %d", iv->gyroscopic);
    }
    v->model.kind = kind == 0 ? FSA_MODEL_QUASI3D : FSA_MODEL_EXACT3D;
    v->model.contacts = c == 0 ? FSA_CONTACTS_TRICYCLE : FSA_CONTACTS_FOUR;
    v->model.friction = f == 0 ? FSA_X3_INSCRIBED : FSA_X3_CIRCUMSCRIBED;
    v->model.friction_sides = iv->friction_sides;
    v->model.gyroscopic = iv->gyroscopic;
    return FSA_FILE_OK;
}

fsa_file_status fsa_ini_check_vehicle(const fsa_ini_vehicle *iv, const int *key_line,
                                      fsa_vehicle *v, fsa_file_error *err)
{
    fsa_vehicle tmp = iv->vehicle;
    fsa_file_status fs = parse_model(iv, key_line + VEH_KEYS, &tmp, err);
    fsa_status st;
    int k;
    if (fs != FSA_FILE_OK) {
        return fs;
    }
    st = fsa_vehicle_validate(&tmp);
    if (st == FSA_OK) {
        *v = tmp;
        return FSA_FILE_OK;
    }
    k = veh_culprit(&tmp, st);
    if (k < 0) {
        return bad(err, 0, "invalid vehicle: %s", fsa_status_str(st));
    }
    return bad(err, key_line[k], "invalid vehicle: %s (%s = %g)", fsa_status_str(st),
               veh_keys[k].name, *veh_field(&tmp, k));
}

fsa_file_status fsa_read_vehicle_ini(const char *path, fsa_vehicle *v,
                                     fsa_file_error *err)
{
    fsa_ini_key keys[FSA_INI_VEHICLE_KEYS];
    int lines[FSA_INI_VEHICLE_KEYS];
    fsa_ini_vehicle iv;
    fsa_file_status st;
    (void)fsa_ini_vehicle_keys(&iv, keys, FSA_INI_VEHICLE_KEYS);
    st = fsa_read_ini(path, keys, FSA_INI_VEHICLE_KEYS, lines, err);
    return st == FSA_FILE_OK ? fsa_ini_check_vehicle(&iv, lines, v, err) : st;
}
