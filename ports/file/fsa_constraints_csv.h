/**
 * @file fsa_constraints_csv.h
 * @brief File port: the raw half-plane files of fsa-bench --constraints
 *        ("k,s,a,b,c": a controllable-set problem as TOPP-RA takes it).
 *
 * Header line exactly "k,s,a,b,c" (spaces allowed); blank lines and lines
 * starting with '#' are skipped. Each row is one half-plane
 * a*sdd + b*sd^2 + c <= 0 of grid point k (0, 1, 2, ... in order, none
 * missing, rows of one point together) at arc length s (m, strictly
 * increasing from one point to the next, the same on every row of a
 * point). Every number finite; every row must normalise (fsa_halfplane_make:
 * a row with (a, b) = 0 is kept, the constraint c <= 0). As every reader of
 * this port: stdio and malloc, the first problem in an fsa_file_error, no
 * output left allocated on failure.
 */
#ifndef FSA_CONSTRAINTS_CSV_H
#define FSA_CONSTRAINTS_CSV_H

#include "fsa_files.h"

/** A file's rows: point k's are rows first[k] .. first[k+1]-1. */
typedef struct fsa_constraints {
    int n_points;
    int n_rows;
    double *s;    /**< n_points arc lengths, m */
    int *first;   /**< n_points + 1 row indices */
    double *abc;  /**< 3 * n_rows: a, b, c of each row, as read */
} fsa_constraints;

/** Read path into *out (free with fsa_constraints_free).
 *  @return FSA_FILE_OK, FSA_FILE_E_INPUT (err: file, line, message),
 *          FSA_FILE_E_NOMEM. */
fsa_file_status fsa_read_constraints_csv(const char *path, fsa_constraints *out,
                                         fsa_file_error *err);

/** Free what fsa_read_constraints_csv allocated (out may be NULL). */
void fsa_constraints_free(fsa_constraints *out);

#endif /* FSA_CONSTRAINTS_CSV_H */
