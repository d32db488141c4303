/* Measures of a polygon shared by the tests and the fuzz targets (no
 * cmocka: tests/fuzz includes it too). */
#ifndef FSA_TEST_POLYGON_PROPS_H
#define FSA_TEST_POLYGON_PROPS_H

#include <math.h>

#include "fsa/polygon.h"

/* The support value max over p's vertices of du u + dx x (-inf when p is
 * empty): one polygon lies inside another when its support is nowhere
 * larger. */
static inline double polygon_support(const fsa_polygon *p, double du, double dx)
{
    double best = -INFINITY;
    int i;
    for (i = 0; i < p->n; ++i) {
        double h = du * p->u[i] + dx * p->x[i];
        best = h > best ? h : best;
    }
    return best;
}

/* The largest distance between two of p's vertices (0 for fewer than 2). */
static inline double polygon_diameter(const fsa_polygon *p)
{
    double d = 0.0;
    int i, j;
    for (i = 0; i < p->n; ++i) {
        for (j = i + 1; j < p->n; ++j) {
            double e = hypot(p->u[i] - p->u[j], p->x[i] - p->x[j]);
            d = e > d ? e : d;
        }
    }
    return d;
}

#endif /* FSA_TEST_POLYGON_PROPS_H */
