/**
 * @file fsa_lines.h
 * @brief File port: what every reader of the port shares — "FILE:LINE:
 *        problem" error reporting into an fsa_file_error, a line reader of
 *        any line length, white-space tokens and finite numbers.
 *
 * Used by the ESRI grid, path CSV, INI and constraints CSV readers (one
 * file per format, fsa_asc.c, fsa_path_csv.c, fsa_ini.c, fsa_vehicle_ini.c,
 * fsa_constraints_csv.c), so that each of them only says what its format
 * is. Like the rest of the port: stdio and malloc, nothing printed.
 */
#ifndef FSA_LINES_H
#define FSA_LINES_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include "fsa_files.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Longest line fsa_line_read accepts: a full 8192-column grid row is
 *  about 100 KiB, so this only stops runaway (binary) input. */
#define FSA_LINE_MAX_BYTES ((size_t)1 << 24)

/** Start an error record for path: the name (truncated to fit), line 0,
 *  no message. Every reader calls it first. O(strlen(path)). */
void fsa_file_err_begin(fsa_file_error *err, const char *path);

/** Set err's line (1-based, 0: not line-specific) and printf-style message
 *  (truncated to fit). @return st. */
fsa_file_status fsa_file_verr(fsa_file_error *err, fsa_file_status st, int line,
                              const char *fmt, va_list ap);

/** A content problem at line (0: not line-specific).
 *  @return FSA_FILE_E_INPUT. */
fsa_file_status fsa_file_bad(fsa_file_error *err, int line, const char *fmt, ...);

/** An allocation failed: line 0, "out of memory". @return FSA_FILE_E_NOMEM. */
fsa_file_status fsa_file_nomem(fsa_file_error *err);

/** fopen(path, "r") into *f; on failure "cannot open: <strerror>".
 *  @return FSA_FILE_OK or FSA_FILE_E_INPUT. */
fsa_file_status fsa_file_open(const char *path, FILE **f, fsa_file_error *err);

/** Lines of an open file (start as {f, NULL, 0, 0}; free buf when done). */
typedef struct fsa_line_reader {
    FILE *f;
    char *buf;   /**< current line, trailing white space (CR, LF) removed */
    size_t cap;  /**< bytes allocated at buf */
    int line;    /**< 1-based number of the current line */
} fsa_line_reader;

/** Read the next line of any length up to FSA_LINE_MAX_BYTES (fgets in
 *  chunks, since getline is not C99). Errors name line lr->line + 1.
 *  @return 1, 0 at end of file, or a negative fsa_file_status. O(length). */
int fsa_line_read(fsa_line_reader *lr, fsa_file_error *err);

/** The next line that is not blank; same returns as fsa_line_read. */
int fsa_line_read_content(fsa_line_reader *lr, fsa_file_error *err);

/** Next white-space separated token of *cursor (NUL-terminated in place,
 *  *cursor moved past it), or NULL when none is left. */
char *fsa_line_token(char **cursor);

/** Strip leading and trailing white space of s in place; returns the start. */
char *fsa_line_trim(char *s);

/** 1 (and *out set) if tok is one finite number and nothing else, else 0.
 *  Overflow, "nan" and "inf" fail. */
int fsa_parse_finite(const char *tok, double *out);

/** ASCII case-insensitive equality (strcasecmp is POSIX, not C99). */
int fsa_same_nocase(const char *a, const char *b);

#ifdef __cplusplus
}
#endif

#endif /* FSA_LINES_H */
