/* Path points with written-down geometry, shared by the tests. */
#ifndef FSA_TEST_POINTS_H
#define FSA_TEST_POINTS_H

#include <string.h>

#include "fsa/path.h"
#include "fsa/pose.h"

/* A point standing on flat ground at the origin, heading east, with no
 * curvature or rotation: the starting point of the plane tests. */
static fsa_path_point flat_point(const fsa_vehicle *v)
{
    fsa_path_point pt;
    memset(&pt, 0, sizeof pt);
    assert_int_equal(fsa_pose_on_plane(v, fsa_v3(0, 0, 0), fsa_v3(0, 0, 1), 0, 0, 0, &pt.pose), FSA_OK);
    pt.t = fsa_v3(1, 0, 0);
    pt.status = FSA_OK;
    return pt;
}

#endif
