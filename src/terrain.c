/* Heightmap with circular storage and Catmull-Rom bicubic queries
 * (see fsa/terrain.h). */
#include "fsa/terrain.h"

#include <math.h>
#include <stddef.h>

fsa_status fsa_terrain_init(fsa_terrain *t, fsa_cell *cells, int32_t capacity,
                            int32_t nx, int32_t ny, double cell_m,
                            double x0_m, double y0_m)
{
    int32_t i;
    if (t == NULL || cells == NULL || nx < 4 || ny < 4 || nx > FSA_TERRAIN_MAX_DIM ||
        ny > FSA_TERRAIN_MAX_DIM || !isfinite(cell_m) || !(cell_m > 0.0) ||
        !isfinite(x0_m) || !isfinite(y0_m)) {
        return FSA_E_ARG;
    }
    if ((int64_t)nx * ny > capacity) {
        return FSA_E_CAPACITY;
    }
    t->cells = cells;
    t->capacity = capacity;
    t->nx = nx;
    t->ny = ny;
    t->cell_m = cell_m;
    t->x0_m = x0_m;
    t->y0_m = y0_m;
    t->ox = 0;
    t->oy = 0;
    t->stamp_us = 0;
    for (i = 0; i < nx * ny; ++i) {
        t->cells[i] = (fsa_cell)NAN;
    }
    return FSA_OK;
}

/* Storage index of logical (i, j); both already range-checked. */
static int32_t storage_index(const fsa_terrain *t, int32_t i, int32_t j)
{
    int32_t si = i + t->ox, sj = j + t->oy;
    if (si >= t->nx) {
        si -= t->nx;
    }
    if (sj >= t->ny) {
        sj -= t->ny;
    }
    return si + t->nx * sj;
}

fsa_cell *fsa_terrain_cell(fsa_terrain *t, int32_t i, int32_t j)
{
    if (t == NULL || i < 0 || j < 0 || i >= t->nx || j >= t->ny) {
        return NULL;
    }
    return &t->cells[storage_index(t, i, j)];
}

double fsa_terrain_sample(const fsa_terrain *t, int32_t i, int32_t j)
{
    if (t == NULL || i < 0 || j < 0 || i >= t->nx || j >= t->ny) {
        return NAN;
    }
    return (double)t->cells[storage_index(t, i, j)];
}

/* Catmull-Rom weights w[0..3] for samples at -1, 0, 1, 2 and their
 * derivatives dw with respect to the fraction f in [0, 1]. */
static void catmull_rom(double f, double w[4], double dw[4])
{
    double f2 = f * f, f3 = f2 * f;
    w[0] = 0.5 * (-f3 + 2.0 * f2 - f);
    w[1] = 0.5 * (3.0 * f3 - 5.0 * f2 + 2.0);
    w[2] = 0.5 * (-3.0 * f3 + 4.0 * f2 + f);
    w[3] = 0.5 * (f3 - f2);
    dw[0] = 0.5 * (-3.0 * f2 + 4.0 * f - 1.0);
    dw[1] = 0.5 * (9.0 * f2 - 10.0 * f);
    dw[2] = 0.5 * (-9.0 * f2 + 8.0 * f + 1.0);
    dw[3] = 0.5 * (3.0 * f2 - 2.0 * f);
}

/* Split grid coordinate g into the stencil base i0 (so that i0-1..i0+2 is
 * the stencil) and fraction f. Returns 0 if the stencil leaves 0..n-1. */
static int locate(double g, int32_t n, int32_t *i0, double *f)
{
    double fl;
    if (!(g >= 1.0) || !(g <= (double)(n - 2))) {
        return 0;
    }
    fl = floor(g);
    *i0 = (int32_t)fl;
    *f = g - fl;
    if (*i0 == n - 2) { /* exactly on the last queryable sample */
        *i0 = n - 3;
        *f = 1.0;
    }
    return 1;
}

fsa_status fsa_terrain_height(const fsa_terrain *t, double x, double y,
                              double *z, double *dzdx, double *dzdy)
{
    int32_t i0, j0, a, b;
    double fx, fy, wx[4], dwx[4], wy[4], dwy[4];
    double h = 0.0, hx = 0.0, hy = 0.0;
    if (t == NULL || !isfinite(x) || !isfinite(y)) {
        return FSA_E_ARG;
    }
    if (!locate((x - t->x0_m) / t->cell_m, t->nx, &i0, &fx) ||
        !locate((y - t->y0_m) / t->cell_m, t->ny, &j0, &fy)) {
        return FSA_E_UNKNOWN_TERRAIN;
    }
    catmull_rom(fx, wx, dwx);
    catmull_rom(fy, wy, dwy);
    for (b = 0; b < 4; ++b) {
        for (a = 0; a < 4; ++a) {
            double s = (double)t->cells[storage_index(t, i0 - 1 + a, j0 - 1 + b)];
            if (isnan(s)) {
                return FSA_E_UNKNOWN_TERRAIN;
            }
            h += wx[a] * wy[b] * s;
            hx += dwx[a] * wy[b] * s;
            hy += wx[a] * dwy[b] * s;
        }
    }
    if (z != NULL) {
        *z = h;
    }
    if (dzdx != NULL) {
        *dzdx = hx / t->cell_m;
    }
    if (dzdy != NULL) {
        *dzdy = hy / t->cell_m;
    }
    return FSA_OK;
}

fsa_status fsa_terrain_normal(const fsa_terrain *t, double x, double y, fsa_vec3 *n)
{
    double gx, gy;
    fsa_status st = fsa_terrain_height(t, x, y, NULL, &gx, &gy);
    if (st == FSA_OK && n != NULL) {
        *n = fsa_v3_unit(fsa_v3(-gx, -gy, 1.0));
    }
    return st;
}
