/**
 * @file fsa_files.h
 * @brief File port of fsa: readers for an ESRI ASCII grid (terrain), a path
 *        CSV and a vehicle INI file.
 *
 * This is a port, not the core: it uses stdio and malloc. Every reader
 * stops at the first problem and describes it in an fsa_file_error (file
 * name, 1-based line or 0 when the problem is not tied to one line, and an
 * English message), so a tool can print "FILE:LINE: MSG". Nothing is
 * printed here. On failure no output is left allocated.
 *
 * Units are SI throughout: metres, kilograms, seconds.
 *
 * One source file per format: fsa_asc.c, fsa_path_csv.c, fsa_ini.c (the
 * table-driven INI reader), fsa_vehicle_ini.c, and fsa_constraints_csv.c
 * (fsa_constraints_csv.h), all over the shared line reader and error
 * reporting of fsa_lines.h.
 *
 * Return values: README "Error conventions" (the ports' conventions in
 * one place).
 */
#ifndef FSA_FILES_H
#define FSA_FILES_H

#include <stddef.h>

#include "fsa/terrain.h"
#include "fsa/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Where and what a reader found wrong. */
typedef struct fsa_file_error {
    char file[256]; /**< file name as given (truncated to fit) */
    int line;       /**< 1-based line, 0 if not line-specific */
    char msg[256];  /**< the problem, e.g. "missing key 'mass' in [vehicle]" */
} fsa_file_error;

/** Result of a reader. */
typedef enum fsa_file_status {
    FSA_FILE_OK = 0,
    FSA_FILE_E_INPUT = -1, /**< cannot open/read, or malformed content: see err */
    FSA_FILE_E_NOMEM = -2  /**< an allocation failed (err says so) */
} fsa_file_status;

/**
 * Read an ESRI ASCII grid into a terrain.
 *
 * Header: lines "key value", keys case-insensitive in any order: ncols,
 * nrows (integers, 4..FSA_TERRAIN_MAX_DIM), xllcorner or xllcenter,
 * yllcorner or yllcenter, cellsize (m, > 0), optional NODATA_value. Each
 * key at most once; unknown keys are errors. The header ends at the first
 * line not starting with a letter. Then exactly nrows data lines of exactly
 * ncols numbers each (one grid row per line, as ESRI and GDAL write them;
 * blank lines are ignored), the first line northernmost.
 *
 * Values are heights (m) sampled at cell centres: the south-west centre is
 * (xllcorner + cellsize/2, yllcorner + cellsize/2), or (xllcenter,
 * yllcenter). Logical cell (i, j) of the terrain is column i (east) and row
 * j counted from the south, so data line r fills j = nrows - 1 - r. Values
 * equal to NODATA_value become NaN (unknown); any other value must be a
 * finite number within float range.
 *
 * @param path   file to read
 * @param t      terrain set up by fsa_terrain_init over *cells
 * @param cells  receives the malloc'ed cell buffer (ncols*nrows cells);
 *               the caller frees it after the last use of t. NULL on error.
 * @param err    filled on error (must not be NULL)
 * @return FSA_FILE_OK, FSA_FILE_E_INPUT, FSA_FILE_E_NOMEM.
 */
fsa_file_status fsa_read_asc(const char *path, fsa_terrain *t, fsa_cell **cells,
                             fsa_file_error *err);

/**
 * Read a path polyline from CSV.
 *
 * First line exactly "x,y" (trailing spaces or CR allowed); then one vertex
 * per line: two finite numbers (world x east, y north, m) separated by one
 * comma, spaces around them allowed. Blank lines are ignored. At least 2
 * vertices; a vertex equal to the previous one is an error (the spline
 * through the vertices needs distinct consecutive points).
 *
 * @param xy   receives a malloc'ed array x0, y0, x1, y1, ... (caller frees);
 *             NULL on error
 * @param n    receives the number of vertices
 * @return FSA_FILE_OK, FSA_FILE_E_INPUT, FSA_FILE_E_NOMEM.
 */
fsa_file_status fsa_read_path_csv(const char *path, double **xy, int *n,
                                  fsa_file_error *err);

/**
 * Read vehicle parameters from an INI file (parsed by libinih).
 *
 * One section [vehicle] with every one of these keys, SI units, each once:
 *   mass (kg), wheelbase (m), track (m), cg_behind_front (m), cg_height (m),
 *   ixx, iyy, izz (kg m^2), mu_x, mu_y (-), v_max (m/s);
 * optionally wheel_radius (m, 0 <= r < cg_height; default 0: point
 * contacts, fsa/wheel.h) and load_reserve (fraction in [0, 0.5] of each
 * wheel's static load kept as normal force, default 0; docs/model.md
 * §Load reserve);
 * and, optionally, the model choice (vehicle.h fsa_vehicle_model, model.h):
 *   model = quasi3d | exact3d          (default quasi3d: the paper's planes)
 *   contacts = tricycle | four         (exact3d; default tricycle)
 *   friction = inscribed | circumscribed (exact3d; default inscribed:
 *                                        conservative)
 *   friction_sides = 3 .. 8            (exact3d; default 8)
 *   gyroscopic = 0 | 1                 (exact3d; default 0)
 * The four exact3d keys with model quasi3d (or no model key) are errors.
 * Keys and the section name are lower case, as written here. Values are
 * finite numbers. Unknown keys, keys outside [vehicle], other sections
 * (even empty ones), duplicate and missing keys are errors; so is a
 * parameter set that fsa_vehicle_validate rejects (the message is its
 * fsa_status_str, the line that of the offending key). Comments: lines
 * starting with ';' or '#', and ' ;' after a value. Lines are limited to
 * libinih's 200-byte buffer (longer ones are an error, not split).
 *
 * @param v    receives the parameters and model (only written on success)
 * @return FSA_FILE_OK, FSA_FILE_E_INPUT, FSA_FILE_E_NOMEM.
 */
fsa_file_status fsa_read_vehicle_ini(const char *path, fsa_vehicle *v,
                                     fsa_file_error *err);

/** Value types of a table-driven INI file. */
typedef enum fsa_ini_type { FSA_INI_DOUBLE, FSA_INI_INT, FSA_INI_STRING } fsa_ini_type;

/** One key of a table-driven INI file. */
typedef struct fsa_ini_key {
    const char *section;   /**< section name, lower case */
    const char *name;      /**< key name */
    fsa_ini_type type;     /**< DOUBLE: finite number; INT: integer; STRING */
    void *dst;             /**< double*, int* or char[dst_size] */
    size_t dst_size;       /**< bytes at dst (strings: including the NUL) */
    int required;          /**< missing required keys are errors */
} fsa_ini_key;

/**
 * Read an INI file against a table of at most 64 keys: sections are the
 * tables' section names; unknown sections and keys, duplicates, values
 * that do not parse as their type, over-long lines and missing required
 * keys are errors naming the line. Values of keys not given are left as
 * they were (so the caller pre-fills defaults).
 * @param key_line  receives, per key, the line it was on (0 = not given);
 *                  may be NULL
 */
fsa_file_status fsa_read_ini(const char *path, const fsa_ini_key *keys, int n_keys,
                             int *key_line, fsa_file_error *err);

/** Keys of the [vehicle] section: 13 numbers (11 required, wheel_radius
 *  and load_reserve optional), then the 5 model keys. */
#define FSA_INI_VEHICLE_KEYS 18

/** What the [vehicle] keys are read into (fsa_ini_vehicle_keys). */
typedef struct fsa_ini_vehicle {
    fsa_vehicle vehicle;   /**< the numbers */
    char model[16], contacts[16], friction[16]; /**< "" when not given */
    int friction_sides, gyroscopic;
} fsa_ini_vehicle;

/** Reset *iv and fill keys[0 .. FSA_INI_VEHICLE_KEYS-1] with the [vehicle]
 *  section's keys writing into it (the numbers but wheel_radius required, the
 *  model keys optional). @return FSA_INI_VEHICLE_KEYS, or -1 if capacity is less. */
int fsa_ini_vehicle_keys(fsa_ini_vehicle *iv, fsa_ini_key *keys, int capacity);

/** The model keys parsed and fsa_vehicle_validate run, with an error naming
 *  the offending key's line; key_line as filled by fsa_read_ini for the
 *  fsa_ini_vehicle_keys part. *v is written on success only. */
fsa_file_status fsa_ini_check_vehicle(const fsa_ini_vehicle *iv, const int *key_line,
                                      fsa_vehicle *v, fsa_file_error *err);

#ifdef __cplusplus
}
#endif

#endif /* FSA_FILES_H */
