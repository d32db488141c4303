/* Reader of the raw half-plane files (see fsa_constraints_csv.h); what
 * fsa-bench --constraints read with a parser of its own before. */
#define _POSIX_C_SOURCE 200809L

#include "fsa_constraints_csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fsa/polygon.h"
#include "fsa_lines.h"

/* The port's error record (fsa_lines.h) with status st: an allocation
 * failure here names its line too, as it always did. */
static fsa_file_status fail(fsa_file_error *err, const char *file, int line, fsa_file_status st,
                            const char *msg)
{
    fsa_file_err_begin(err, file);
    (void)fsa_file_bad(err, line, "%s", msg);
    return st;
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

/* Grow the arrays to hold one more point and one more row. */
static int grow(fsa_constraints *c, int *cap_pts, int *cap_rows)
{
    if (c->n_points + 2 > *cap_pts) {
        int nc = *cap_pts ? 2 * *cap_pts : 256;
        double *s = realloc(c->s, (size_t)nc * sizeof *s);
        int *f;
        if (s == NULL) {
            return 0;
        }
        c->s = s;
        f = realloc(c->first, (size_t)(nc + 1) * sizeof *f);
        if (f == NULL) {
            return 0;
        }
        c->first = f;
        *cap_pts = nc;
    }
    if (c->n_rows + 1 > *cap_rows) {
        int nc = *cap_rows ? 2 * *cap_rows : 1024;
        double *abc = realloc(c->abc, (size_t)nc * 3 * sizeof *abc);
        if (abc == NULL) {
            return 0;
        }
        c->abc = abc;
        *cap_rows = nc;
    }
    return 1;
}

/* One data line (trimmed, in buf) into c. NULL, or the problem. */
static const char *take_row(char *p, fsa_constraints *c, int *cap_pts, int *cap_rows, int *nomem)
{
    char *fld[6], *end;
    int nf = 0;
    long k;
    double s, a, b, cc;
    fsa_halfplane h;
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
        return "expected 5 fields k,s,a,b,c";
    }
    errno = 0;
    k = strtol(trim(fld[0]), &end, 10);
    if (*trim(fld[0]) == '\0' || *end != '\0' || errno != 0 || k < 0 || k > 10000000) {
        return "k is not a non-negative integer";
    }
    if (!parse_double(trim(fld[1]), &s) || !parse_double(trim(fld[2]), &a) ||
        !parse_double(trim(fld[3]), &b) || !parse_double(trim(fld[4]), &cc)) {
        return "s, a, b, c must be finite numbers";
    }
    if (k != c->n_points - 1 && k != c->n_points) {
        return c->n_points == 0 ? "the first point must be k = 0"
                                : "k must stay the same or grow by 1 (points in order, none missing)";
    }
    if (k == c->n_points && c->n_points > 0 && !(s > c->s[c->n_points - 1])) {
        return "s must increase strictly from one point to the next";
    }
    if (k < c->n_points && s != c->s[k]) {
        return "s differs from the earlier lines of the same k";
    }
    if (fsa_halfplane_make(a, b, cc, 0, &h) == FSA_E_ARG) {
        return "invalid half-plane";
    }
    if (!grow(c, cap_pts, cap_rows)) {
        *nomem = 1;
        return "out of memory";
    }
    if (k == c->n_points) {
        c->s[c->n_points] = s;
        c->first[c->n_points] = c->n_rows;
        c->n_points++;
    }
    c->abc[3 * c->n_rows] = a;
    c->abc[3 * c->n_rows + 1] = b;
    c->abc[3 * c->n_rows + 2] = cc;
    c->n_rows++;
    c->first[c->n_points] = c->n_rows;
    return NULL;
}

/* Whether the trimmed line is the header "k,s,a,b,c" (spaces ignored). */
static int is_header(const char *p)
{
    char hdr[64];
    size_t i, j = 0;
    for (i = 0; p[i] != '\0' && j + 1 < sizeof hdr; ++i) {
        if (p[i] != ' ' && p[i] != '\t') {
            hdr[j++] = p[i];
        }
    }
    hdr[j] = '\0';
    return strcmp(hdr, "k,s,a,b,c") == 0;
}

fsa_file_status fsa_read_constraints_csv(const char *path, fsa_constraints *out,
                                         fsa_file_error *err)
{
    FILE *f;
    char buf[4096];
    int line = 0, have_header = 0, cap_pts = 0, cap_rows = 0, nomem = 0;
    const char *why = NULL;
    memset(out, 0, sizeof *out);
    f = fopen(path, "r");
    if (f == NULL) {
        return fail(err, path, 0, FSA_FILE_E_INPUT, strerror(errno));
    }
    while (why == NULL && fgets(buf, sizeof buf, f) != NULL) {
        char *p;
        ++line;
        if (strchr(buf, '\n') == NULL && !feof(f)) {
            why = "line longer than 4095 characters";
            break;
        }
        p = trim(buf);
        if (*p == '\0' || *p == '#') {
            continue;
        }
        if (!have_header) {
            have_header = is_header(p);
            why = have_header ? NULL : "expected the header \"k,s,a,b,c\"";
            continue;
        }
        why = take_row(p, out, &cap_pts, &cap_rows, &nomem);
    }
    if (why == NULL && ferror(f)) {
        why = "read error";
    }
    fclose(f);
    if (why == NULL && !have_header) {
        line = line > 0 ? line : 1;
        why = "no header \"k,s,a,b,c\"";
    }
    if (why == NULL && out->n_points == 0) {
        why = "no half-planes";
    }
    if (why != NULL) {
        fsa_constraints_free(out);
        return fail(err, path, line, nomem ? FSA_FILE_E_NOMEM : FSA_FILE_E_INPUT, why);
    }
    return FSA_FILE_OK;
}

void fsa_constraints_free(fsa_constraints *out)
{
    if (out != NULL) {
        free(out->s);
        free(out->first);
        free(out->abc);
        memset(out, 0, sizeof *out);
    }
}
