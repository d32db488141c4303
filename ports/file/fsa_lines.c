/* File port: the line reader and error reporting that every reader of
 * the port shares (see fsa_lines.h). Uses stdio and malloc, unlike the core. */
#include "fsa_lines.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ */
/* Errors                                                              */

void fsa_file_err_begin(fsa_file_error *err, const char *path)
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

fsa_file_status fsa_file_verr(fsa_file_error *err, fsa_file_status st, int line,
                              const char *fmt, va_list ap)
{
    err->line = line;
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    return st;
}

/* Record a content problem at line (0: not line-specific). */
fsa_file_status fsa_file_bad(fsa_file_error *err, int line, const char *fmt, ...)
{
    fsa_file_status st;
    va_list ap;
    va_start(ap, fmt);
    st = fsa_file_verr(err, FSA_FILE_E_INPUT, line, fmt, ap);
    va_end(ap);
    return st;
}

fsa_file_status fsa_file_nomem(fsa_file_error *err)
{
    err->line = 0;
    snprintf(err->msg, sizeof err->msg, "out of memory");
    return FSA_FILE_E_NOMEM;
}

fsa_file_status fsa_file_open(const char *path, FILE **f, fsa_file_error *err)
{
    *f = fopen(path, "r");
    if (*f == NULL) {
        return fsa_file_bad(err, 0, "cannot open: %s", strerror(errno));
    }
    return FSA_FILE_OK;
}

/* ------------------------------------------------------------------ */
/* Lines, tokens, numbers                                              */

/* Make room for at least 64 more bytes after len (so fgets always has
 * space to make progress). */
static int line_grow(fsa_line_reader *lr, size_t len)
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
int fsa_line_read(fsa_line_reader *lr, fsa_file_error *err)
{
    size_t len = 0;
    for (;;) {
        if (len > FSA_LINE_MAX_BYTES) {
            return fsa_file_bad(err, lr->line + 1, "line longer than %lu bytes",
                       (unsigned long)FSA_LINE_MAX_BYTES);
        }
        if (!line_grow(lr, len)) {
            return fsa_file_nomem(err);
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
        return fsa_file_bad(err, lr->line + 1, "read error: %s", strerror(errno));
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

/* The next line that is not blank; same returns as fsa_line_read. */
int fsa_line_read_content(fsa_line_reader *lr, fsa_file_error *err)
{
    int r;
    while ((r = fsa_line_read(lr, err)) == 1 && lr->buf[0] == '\0') {
    }
    return r;
}

/* Next white-space separated token of *cursor (NUL-terminated in place),
 * or NULL when none is left. */
char *fsa_line_token(char **cursor)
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
char *fsa_line_trim(char *s)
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
int fsa_parse_finite(const char *tok, double *out)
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
int fsa_same_nocase(const char *a, const char *b)
{
    while (*a != '\0' && tolower((unsigned char)*a) == tolower((unsigned char)*b)) {
        ++a;
        ++b;
    }
    return *a == '\0' && *b == '\0';
}
