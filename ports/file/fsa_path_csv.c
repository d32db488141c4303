/* File port: the path CSV reader (fsa_read_path_csv, see fsa_files.h)
 * over the port's shared line reader (fsa_lines.h). */
#include "fsa_files.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "fsa_lines.h"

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
        return fsa_file_bad(err, line, "expected 2 columns 'x,y', got %d", cols);
    }
    *comma = '\0';
    field[0] = fsa_line_trim(text);
    field[1] = fsa_line_trim(comma + 1);
    for (k = 0; k < 2; ++k) {
        if (!fsa_parse_finite(field[k], &p[k])) {
            return fsa_file_bad(err, line, "%s: '%.40s' is not a finite number", col[k], field[k]);
        }
    }
    return FSA_FILE_OK;
}

static fsa_file_status csv_read(fsa_line_reader *lr, point_list *pl, fsa_file_error *err)
{
    int r = fsa_line_read_content(lr, err);
    if (r <= 0) {
        return r < 0 ? (fsa_file_status)r : fsa_file_bad(err, 0, "empty file: expected the header 'x,y'");
    }
    if (strcmp(lr->buf, "x,y") != 0) {
        return fsa_file_bad(err, lr->line, "header must be 'x,y', got '%.40s'", lr->buf);
    }
    while ((r = fsa_line_read_content(lr, err)) == 1) {
        double p[2];
        fsa_file_status st = csv_row(lr->buf, lr->line, p, err);
        if (st != FSA_FILE_OK) {
            return st;
        }
        /* p[] set: csv_row returned FSA_FILE_OK just above. */
        if (pl->n > 0 && p[0] == pl->xy[2 * pl->n - 2] && p[1] == pl->xy[2 * pl->n - 1]) { // NOLINT(clang-analyzer-core.UndefinedBinaryOperatorResult)
            return fsa_file_bad(err, lr->line, "point (%g, %g) repeats the previous point", p[0], p[1]);
        }
        if (!point_push(pl, p)) {
            return fsa_file_nomem(err);
        }
    }
    if (r < 0) {
        return (fsa_file_status)r;
    }
    if (pl->n < 2) {
        return fsa_file_bad(err, 0, "path needs at least 2 points, got %d", pl->n);
    }
    return FSA_FILE_OK;
}

fsa_file_status fsa_read_path_csv(const char *path, double **xy, int *n,
                                  fsa_file_error *err)
{
    fsa_line_reader lr = {NULL, NULL, 0, 0};
    point_list pl = {NULL, 0, 0};
    fsa_file_status st;
    fsa_file_err_begin(err, path);
    *xy = NULL;
    *n = 0;
    if ((st = fsa_file_open(path, &lr.f, err)) != FSA_FILE_OK) {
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
