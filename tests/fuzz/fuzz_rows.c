/* libFuzzer target: a point's polygon from its raw rows at once
 * (src/polygon.c: fsa_polygon_from_rows), the path that reads untrusted
 * CSV rows (tools/csv_clip.c, fsa-bench --constraints).
 *
 * Input: one mode byte, then the box, eps and up to FSA_POLY_ROWS_MAX + 1
 * rows a*u + b*x + c <= 0. Raw mode (mode bit 0 clear): every number is
 * the bytes' own double (NaN, infinities, subnormals, 1e300 all occur),
 * m may exceed FSA_POLY_ROWS_MAX, the labels may be NULL. Sane mode: a box
 * of small integers, eps one of 0, 1e-12, 1e-9, rows of small integer
 * coefficients (exact ties of three lines, parallel and duplicate rows,
 * rows touching at eps = 0, a = 0 or b = 0 rows, degenerate ones) or unit
 * normals at 2 pi k / 256 (cos() gives a = 1.8e-16 for a horizontal one)
 * through a point of small integers, each at a scale 2^-40 .. 2^40.
 *
 * Properties, every input:
 * - FSA_E_ARG exactly for a NULL abc with m > 0, m outside 0 ..
 *   FSA_POLY_ROWS_MAX, a bad box or one with a |bound| beyond 1e100, eps
 *   negative or beyond 1e100 (NaN too), or a non-finite row; FSA_E_ARG and FSA_E_CAPACITY leave p untouched (every
 *   byte); nothing else is returned;
 * - on FSA_OK: 0 .. FSA_POLY_MAX_VERTS vertices, each finite, inside the box
 *   within TOL S (S = 1 + the box's largest |bound|), within eps + TOL S
 *   (+ the rounding of the side itself) of every row that is not
 *   degenerate (|(a, b)| > 1e-12 (1 + |c|)), convex and counter-clockwise
 *   (every turn's cross product >= -TOL S times the two edges' lengths),
 *   and each labelled edge on its row's line (its ends' sides within
 *   [-TOL S - 2 ROWS_STEEP max|x|, 2 eps + TOL S]: a row read as an x
 *   bound, its a*u term at its worst over the box, has its edge up to
 *   max(eps, 2 ROWS_STEEP max|x|) inside its line; ROWS_STEEP = 2^26
 *   DBL_EPSILON, polygon.c).
 * Sane mode, the same rows clipped row by row (fsa_polygon_box +
 * fsa_halfplane_make + fsa_polygon_clip_all, the same eps) as the
 * reference: the support functions in 32 directions agree within
 * AGREE S + 2000 eps S, and the emptiness agrees unless the non-empty one
 * is thinner than that (a segment or a sliver within eps: at eps = 0 rows
 * touching exactly, u + x <= -4 and u + x >= -4, make a segment that the
 * clip's rounded crossings may miss, or keep only a point of: at eps = 0
 * such thin results are not compared). */
static void report(void);
#define FUZZ_REPORT() report()
#include "fuzz_util.h"

#include <float.h>

#include "fsa/polygon.h"
#include "../polygon_props.h"

#define TOL 1e-9   /* relative: rounding over the box's scale */
#define AGREE 1e-9 /* relative: the two routes' support functions */

static double box[4], eps, abc[3 * (FSA_POLY_ROWS_MAX + 1)];
static int label[FSA_POLY_ROWS_MAX + 1], m, sane, use_label;
static fsa_polygon poly, ref, before;
static fsa_status st;

static void report(void)
{
    int i;
    fprintf(stderr, "mode %s m %d eps %.17g box u [%.17g, %.17g] x [%.17g, %.17g] status %d\n",
            sane ? "sane" : "raw", m, eps, box[0], box[1], box[2], box[3], (int)st);
    for (i = 0; i < m && i <= FSA_POLY_ROWS_MAX; ++i) {
        fprintf(stderr, "  row %d: %.17g %.17g %.17g\n", i, abc[3 * i], abc[3 * i + 1],
                abc[3 * i + 2]);
    }
    for (i = 0; st == FSA_OK && i < poly.n && i < FSA_POLY_MAX_VERTS; ++i) {
        fprintf(stderr, "  vertex %d: (%.17g, %.17g) label %d\n", i, poly.u[i], poly.x[i],
                poly.label[i]);
    }
    for (i = 0; sane && i < ref.n && i < FSA_POLY_MAX_VERTS; ++i) {
        fprintf(stderr, "  clip vertex %d: (%.17g, %.17g) label %d\n", i, ref.u[i], ref.x[i],
                ref.label[i]);
    }
}

static double scale_of_box(void)
{
    double s = 1.0;
    int i;
    for (i = 0; i < 4; ++i) {
        s = fabs(box[i]) > s ? fabs(box[i]) : s;
    }
    return 1.0 + s;
}

/* The input's arguments: FSA_E_ARG is due exactly when this is 0. */
static int args_ok(void)
{
    int i;
    if (m < 0 || m > FSA_POLY_ROWS_MAX || !(eps >= 0.0) || !(eps <= 1e100)) {
        return 0;
    }
    for (i = 0; i < 4; ++i) {
        if (!(fabs(box[i]) <= 1e100)) {
            return 0;
        }
    }
    if (!(box[0] <= box[1]) || !(box[2] <= box[3])) {
        return 0;
    }
    for (i = 0; i < 3 * m; ++i) {
        if (!isfinite(abc[i])) {
            return 0;
        }
    }
    return 1;
}

/* |(a, b)| of row i without overflow, and its side at (u, x) with the
 * rounding bound of that side (both in the row's normalised units). */
static double row_norm(int i)
{
    return hypot(abc[3 * i], abc[3 * i + 1]);
}

static int row_degenerate(int i)
{
    double a = abc[3 * i], b = abc[3 * i + 1], c = abc[3 * i + 2];
    double big = fabs(a) > fabs(b) ? fabs(a) : fabs(b);
    /* the rule of fsa_halfplane_make, on the row as from_rows reads it
     * (rows beyond 1.3e154 scaled by 2^-600 first) */
    if (big > 1e154) {
        a *= 0x1p-600;
        b *= 0x1p-600;
        c *= 0x1p-600;
    }
    return hypot(a, b) <= 1e-12 * (1.0 + fabs(c));
}

static double row_side(int i, double u, double x, double *err)
{
    double a = abc[3 * i], b = abc[3 * i + 1], c = abc[3 * i + 2], n = row_norm(i);
    /* divide first: a row at 1e300 times a vertex would overflow */
    double an = a / n, bn = b / n, cn = c / n;
    *err = 8.0 * DBL_EPSILON * (fabs(an * u) + fabs(bn * x) + fabs(cn));
    return an * u + bn * x + cn;
}

static void check_ok_polygon(void)
{
    double S = scale_of_box(), tol = TOL * S;
    /* a row steeper in u(x) than max|u| / (2^26 DBL_EPSILON max|x|) is read
     * as an x bound taken at its worst over the box: its edge lies up to
     * twice that inside its line (polygon.c, ROWS_STEEP) */
    double x_abs = fabs(box[2]) > fabs(box[3]) ? fabs(box[2]) : fabs(box[3]);
    double inside = 2.0 * 0x1p26 * DBL_EPSILON * x_abs;
    int i, j;
    FUZZ_CHECK(poly.n >= 0 && poly.n <= FSA_POLY_MAX_VERTS);
    for (i = 0; i < poly.n; ++i) {
        FUZZ_CHECK(isfinite(poly.u[i]) && isfinite(poly.x[i]));
        FUZZ_CHECK(poly.u[i] >= box[0] - tol && poly.u[i] <= box[1] + tol);
        FUZZ_CHECK(poly.x[i] >= box[2] - tol && poly.x[i] <= box[3] + tol);
        for (j = 0; j < m; ++j) {
            double err, side;
            if (row_degenerate(j)) {
                continue;
            }
            side = row_side(j, poly.u[i], poly.x[i], &err);
            FUZZ_CHECK(side <= eps + tol + err);
        }
    }
    for (i = 0; poly.n >= 3 && i < poly.n; ++i) {
        int k = (i + 1) % poly.n, l = (i + 2) % poly.n;
        double eu = poly.u[k] - poly.u[i], ex = poly.x[k] - poly.x[i];
        double fu = poly.u[l] - poly.u[k], fx = poly.x[l] - poly.x[k];
        double cross = eu * fx - ex * fu;
        FUZZ_CHECK(cross >= -tol * (hypot(eu, ex) + hypot(fu, fx)));
    }
    for (i = 0; use_label && poly.n >= 2 && i < poly.n; ++i) {
        int k = (i + 1) % poly.n, r = poly.label[i];
        double e0, e1, s0, s1;
        FUZZ_CHECK(r == FSA_LABEL_BOX || (r >= 0 && r < m));
        if (r == FSA_LABEL_BOX || row_degenerate(r)) {
            continue;
        }
        s0 = row_side(r, poly.u[i], poly.x[i], &e0);
        s1 = row_side(r, poly.u[k], poly.x[k], &e1);
        FUZZ_CHECK(s0 >= -tol - e0 - inside && s0 <= 2.0 * eps + tol + e0);
        FUZZ_CHECK(s1 >= -tol - e1 - inside && s1 <= 2.0 * eps + tol + e1);
    }
}

/* About the polygon's least width: 2 area / diameter (0 for a segment or
 * a point; exact for a thin rectangle, within 2x of it for any convex one). */
static double width(const fsa_polygon *p)
{
    double d = polygon_diameter(p);
    return p->n >= 3 && d > 0.0 ? 2.0 * fabs(fsa_polygon_area(p)) / d : 0.0;
}

/* The reference: the box clipped row by row; 0 if a clip overflowed. */
static int clip_rows(void)
{
    int i;
    FUZZ_CHECK(fsa_polygon_box(&ref, box[0], box[1], box[2], box[3]) == FSA_OK);
    for (i = 0; i < m; ++i) {
        fsa_halfplane h;
        fsa_status s = fsa_halfplane_make(abc[3 * i], abc[3 * i + 1], abc[3 * i + 2], i, &h);
        if (s == FSA_E_DEGENERATE) {
            ref.n = abc[3 * i + 2] > 0.0 ? 0 : ref.n;
            continue;
        }
        FUZZ_CHECK(s == FSA_OK);
        if (fsa_polygon_clip_all(&ref, &h, 1, eps, NULL) != FSA_OK) {
            return 0;
        }
    }
    return 1;
}

static void check_agreement(void)
{
    double S = scale_of_box(), tol = AGREE * S + 2000.0 * eps * S;
    int d;
    if (!clip_rows()) {
        return;
    }
    if (poly.n == 0 || ref.n == 0) {
        FUZZ_CHECK((poly.n == 0 ? width(&ref) : width(&poly)) <= tol);
        return;
    }
    if (eps == 0.0 && (width(&poly) <= tol || width(&ref) <= tol)) {
        return; /* a segment at eps = 0: the clip's rounded crossings may
                   keep any part of it (a point of it, or none), and rows
                   that are each other's negatives up to an ulp make a
                   wedge whose apex rounding moves anywhere along it (one
                   way is not held either: the clip kept 3.5 of x past
                   x = 32, where the exact rows end) */
    }
    for (d = 0; d < 32; ++d) {
        double t = 2.0 * M_PI * d / 32.0, du = cos(t), dx = sin(t);
        FUZZ_CHECK(fabs(polygon_support(&poly, du, dx) - polygon_support(&ref, du, dx)) <= tol);
    }
}

/* A small integer -8 .. 8 from one byte. */
static double small_int(fuzz_in *f)
{
    return (double)(fuzz_u8(f) % 17) - 8.0;
}

static void sane_input(fuzz_in *f)
{
    static const double eps_of[4] = {0.0, 1e-12, 1e-9, 0.0};
    int i;
    box[0] = -1.0 - (double)(fuzz_u8(f) % 16);
    box[1] = box[0] + (double)(fuzz_u8(f) % 32);
    box[2] = (double)(fuzz_u8(f) % 8);
    box[3] = box[2] + (double)(fuzz_u8(f) % 32);
    eps = eps_of[fuzz_u8(f) % 4];
    m = fuzz_u8(f) % (FSA_POLY_ROWS_MAX + 1);
    for (i = 0; i < m; ++i) {
        uint8_t kind = fuzz_u8(f);
        double s = ldexp(1.0, (int)(fuzz_u8(f) % 81) - 40);
        if (kind & 1) { /* a unit normal at 2 pi k / 256 through a small-integer point */
            double t = 2.0 * M_PI * fuzz_u8(f) / 256.0, u0 = small_int(f),
                   x0 = box[2] + (double)(fuzz_u8(f) % 32);
            abc[3 * i] = cos(t) * s;
            abc[3 * i + 1] = sin(t) * s;
            abc[3 * i + 2] = -(cos(t) * u0 + sin(t) * x0) * s;
        } else {
            abc[3 * i] = small_int(f) * s;
            abc[3 * i + 1] = small_int(f) * s;
            abc[3 * i + 2] = 4.0 * small_int(f) * s;
        }
    }
}

static void raw_input(fuzz_in *f)
{
    int i;
    for (i = 0; i < 4; ++i) {
        box[i] = fuzz_double(f, i < 2 ? (i == 0 ? -10.0 : 10.0) : (i == 2 ? 0.0 : 100.0), 50.0);
    }
    eps = fuzz_double(f, 1e-9, 1e-9);
    m = fuzz_u8(f) % (FSA_POLY_ROWS_MAX + 2);
    for (i = 0; i < 3 * m; ++i) {
        abc[i] = fuzz_double(f, 0.0, 10.0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in f = fuzz_in_make(data, size);
    uint8_t mode = fuzz_u8(&f);
    int i, null_abc;
    sane = mode & 1;
    use_label = !(mode & 2);
    null_abc = !sane && (mode & 0x0c) == 0x0c;
    if (sane) {
        sane_input(&f);
    } else {
        raw_input(&f);
    }
    for (i = 0; i <= FSA_POLY_ROWS_MAX; ++i) {
        label[i] = i;
    }
    /* p filled with a pattern: an error must leave every byte of it */
    memset(&poly, 0xA5, sizeof poly);
    poly.n = (int)(mode >> 4) % (FSA_POLY_MAX_VERTS + 1);
    memcpy(&before, &poly, sizeof poly);
    st = fsa_polygon_from_rows(&poly, box[0], box[1], box[2], box[3], null_abc ? NULL : abc,
                               use_label ? label : NULL, m, eps);
    FUZZ_CHECK(st == FSA_OK || st == FSA_E_ARG || st == FSA_E_CAPACITY);
    FUZZ_CHECK((st == FSA_E_ARG) == (!args_ok() || (null_abc && m > 0)));
    if (st != FSA_OK) {
        FUZZ_CHECK(memcmp(&poly, &before, sizeof poly) == 0);
        return 0;
    }
    check_ok_polygon();
    if (sane) {
        check_agreement();
    }
    return 0;
}
