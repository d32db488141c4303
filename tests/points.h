/* Path points with written-down geometry, shared by the tests. */
#ifndef FSA_TEST_POINTS_H
#define FSA_TEST_POINTS_H

#include <string.h>

#include "fsa/path.h"
#include "fsa/polygon.h"
#include "fsa/pose.h"
#include "polygon_props.h"

/* A point standing on flat ground at the origin, heading east, with no
 * curvature or rotation: the starting point of the plane tests. */
static inline fsa_path_point flat_point(const fsa_vehicle *v)
{
    fsa_path_point pt;
    memset(&pt, 0, sizeof pt);
    assert_int_equal(fsa_pose_on_plane(v, fsa_v3(0, 0, 0), fsa_v3(0, 0, 1), 0, 0, 0, &pt.pose), FSA_OK);
    pt.t = fsa_v3(1, 0, 0);
    pt.status = FSA_OK;
    return pt;
}

/* A point standing on the plane through the origin with normal n, ground
 * track (x, y), heading psi, path tangent t, curvature k, rates w_s, w_ss
 * (every input written down analytically; s_m unused). */
static inline fsa_path_point point_on_plane(const fsa_vehicle *v, fsa_vec3 n, double x, double y,
                                            double psi, fsa_vec3 t, fsa_vec3 k, fsa_vec3 w_s,
                                            fsa_vec3 w_ss)
{
    fsa_path_point pt;
    memset(&pt, 0, sizeof pt);
    assert_int_equal(fsa_pose_on_plane(v, fsa_v3(0, 0, 0), n, x, y, psi, &pt.pose), FSA_OK);
    pt.x_m = x;
    pt.y_m = y;
    pt.psi_rad = psi;
    pt.t = t;
    pt.k = k;
    pt.w_s = w_s;
    pt.w_ss = w_ss;
    pt.status = FSA_OK;
    return pt;
}

/* Polygon a inside polygon b within tol: support values in 64 directions
 * (an empty a is inside anything; a non-empty a needs a non-empty b). */
static inline void assert_polygon_inside(const fsa_polygon *a, const fsa_polygon *b, double tol)
{
    int k;
    if (a->n == 0) {
        return;
    }
    assert_true(b->n > 0);
    for (k = 0; k < 64; ++k) {
        double th = 2.0 * M_PI * k / 64;
        assert_true(polygon_support(a, cos(th), sin(th)) <= polygon_support(b, cos(th), sin(th)) + tol);
    }
}

#endif
