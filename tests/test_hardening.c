/* Regression tests of what the fuzzers (tests/fuzz/) found in the core:
 * each input once made a sanitizer fire or a safety property fail. */
#include "support.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fsa/fsa.h"
#include "fsa/governor.h"
#include "fsa/window.h"

#define T0 1700000000000000LL

static fsa_path_point flat_point(const fsa_vehicle *v)
{
    fsa_path_point pt;
    memset(&pt, 0, sizeof pt);
    assert_int_equal(fsa_pose_on_plane(v, fsa_v3(0, 0, 0), fsa_v3(0, 0, 1), 0, 0, 0, &pt.pose), FSA_OK);
    pt.t = fsa_v3(1, 0, 0);
    pt.status = FSA_OK;
    return pt;
}

/* fuzz_eval: a NaN (or an overflow to infinity) in the point's geometry
 * made NaN half-plane rows, which both evaluations dropped as satisfied
 * (every comparison with NaN is false), and the governor's fast path
 * (fsa_eval_point_total) vouched for a point the full evaluation called
 * empty. Now any non-finite row empties the FSA in both. */
static void test_nonfinite_geometry_empty(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    int field;
    (void)state;
    for (field = 0; field < 4; ++field) {
        fsa_path_point pt = flat_point(&v);
        fsa_point_result r;
        fsa_polygon total;
        double bad = field % 2 ? INFINITY : NAN;
        if (field < 2) {
            pt.k.z = bad;
        } else {
            pt.w_ss.y = bad;
        }
        (void)fsa_eval_point(&v, &pt, NULL, &r);
        (void)fsa_eval_point_total(&v, &pt, NULL, &total, NULL);
        assert_true(r.m.empty);
        assert_int_equal(r.total.n, 0);
        assert_true(r.m.dsm_mps == 0.0);
        assert_int_equal(total.n, 0);
    }
}

/* fuzz_governor: a vehicle state stamped near INT64_MIN overflowed
 * now - stamp (undefined; under UBSan an abort). Any stamp far from now is
 * stale: cap 0, STOP, STALE_POSE. */
static void test_governor_extreme_stamps(void **state)
{
    static fsa_governor g;
    fsa_governor_config c = fsa_governor_config_default();
    fsa_vehicle_state st;
    fsa_governor_output o;
    const int64_t stamps[] = {INT64_MIN, INT64_MIN + 1, INT64_MAX, -T0};
    size_t i;
    (void)state;
    c.map_nx = c.map_ny = 32;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
    memset(&st, 0, sizeof st);
    st.speed_mps = 1.0;
    for (i = 0; i < sizeof stamps / sizeof stamps[0]; ++i) {
        st.stamp_us = stamps[i];
        assert_int_equal(fsa_governor_update(&g, &st, T0, &o), FSA_OK);
        assert_true(o.cap_mps == 0.0);
        assert_true(o.flags & FSA_GOV_F_STOP);
        assert_int_equal(o.reason, FSA_REASON_STALE_POSE);
    }
}

/* fuzz_governor: a valid config with a tiny step (1e-300 m) made
 * fsa_track_init convert horizon / step (1e301) to int: undefined. The
 * window is now max_points long. */
static void test_tiny_step_window(void **state)
{
    static fsa_governor g;
    fsa_governor_config c = fsa_governor_config_default();
    fsa_vehicle_state st;
    fsa_governor_output o;
    fsa_track tr;
    (void)state;
    memset(&st, 0, sizeof st);
    st.speed_mps = 1.0;
    assert_int_equal(fsa_track_init(&tr, &st, NULL, 1e-300, 30.0, 40), FSA_OK);
    assert_int_equal(tr.n, 40);
    assert_int_equal(fsa_track_init(&tr, &st, NULL, 1.0, 30.0, 40), FSA_OK);
    assert_int_equal(tr.n, 31);
    c.map_nx = c.map_ny = 32;
    c.step_m = 1e-300;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
    st.stamp_us = T0;
    assert_int_equal(fsa_governor_update(&g, &st, T0, &o), FSA_OK);
    assert_true(o.cap_mps == 0.0); /* no terrain: unknown under the vehicle */
}

/* fuzz_eval: v_max = 1e200 passed validation and made the FSA box
 * infinite (v_max^2 overflows): non-finite polygon vertices. Parameters
 * are now bounded to [1e-9, 1e9] (inertias, friction [0, 1e9]). */
static void test_vehicle_bounds(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    (void)state;
    v.v_max_mps = 1e200;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_E_VEH_SPEED);
    v = fsa_vehicle_default();
    v.cg_height_m = 5e-324;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_E_VEH_GEOMETRY);
    v = fsa_vehicle_default();
    v.mass_kg = 2e9;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_E_VEH_MASS);
    v = fsa_vehicle_default();
    v.izz_kgm2 = 1e10;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_E_VEH_INERTIA);
    v = fsa_vehicle_default();
    v.ixx_kgm2 = 0.0;
    v.mu_y = 0.0;
    v.v_max_mps = 1e9;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_OK);
}

/* fuzz_eval: an sdd box of 1e308 passed (finite) and clipping it made
 * NaN vertices (inf - inf). Now bounded by FSA_SDD_BOX_MAX. */
static void test_sdd_box_bound(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_path_point pt = flat_point(&v);
    fsa_options o = fsa_options_default();
    fsa_point_result r;
    fsa_polygon total;
    fsa_governor_config c = fsa_governor_config_default();
    (void)state;
    o.sdd_box_mps2 = 1e308;
    assert_int_equal(fsa_eval_point(&v, &pt, &o, &r), FSA_E_ARG);
    assert_int_equal(fsa_eval_point_total(&v, &pt, &o, &total, NULL), FSA_E_ARG);
    c.options.sdd_box_mps2 = 1e308;
    assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
    o.sdd_box_mps2 = FSA_SDD_BOX_MAX;
    assert_int_equal(fsa_eval_point(&v, &pt, &o, &r), FSA_OK);
}

/* Every argument rule of the configuration and window entry points, one
 * bad value at a time (also lifts branch coverage: docs/coverage.md). */
static void test_argument_rules(void **state)
{
    fsa_governor_config c;
    fsa_vehicle_state st;
    fsa_track tr;
    fsa_status s;
    int k;
    (void)state;
    assert_int_equal(fsa_governor_config_check(NULL), FSA_E_ARG);
    for (k = 0; k < 16; ++k) {
        c = fsa_governor_config_default();
        switch (k) {
        case 0: c.step_m = 0.0; break;
        case 1: c.step_m = INFINITY; break;
        case 2: c.horizon_m = c.step_m; break;
        case 3: c.horizon_m = INFINITY; break;
        case 4: c.max_points = 2; break;
        case 5: c.max_points = FSA_WINDOW_MAX_POINTS + 1; break;
        case 6: c.x_end_m2ps2 = -1.0; break;
        case 7: c.x_end_m2ps2 = INFINITY; break;
        case 8: c.pose_max_age_us = 0; break;
        case 9: c.terrain_max_age_us = 0; break;
        case 10: c.options.sdd_box_mps2 = 0.0; break;
        case 11: c.options.sdd_box_mps2 = INFINITY; break;
        case 12: c.map_nx = 3; break;
        case 13: c.cell_m = 0.0; break;
        case 14: c.cell_m = INFINITY; break;
        default: c.vehicle.mass_kg = -1.0; break;
        }
        s = fsa_governor_config_check(&c);
        assert_true(s != FSA_OK);
    }
    c = fsa_governor_config_default();
    c.map_ny = FSA_GOV_MAP_DIM + 1;
    assert_int_equal(fsa_governor_config_check(&c), FSA_E_CAPACITY);
    memset(&st, 0, sizeof st);
    assert_int_equal(fsa_track_init(NULL, &st, NULL, 0.25, 10.0, 40), FSA_E_ARG);
    assert_int_equal(fsa_track_init(&tr, NULL, NULL, 0.25, 10.0, 40), FSA_E_ARG);
    for (k = 0; k < 11; ++k) {
        fsa_vehicle_state b = st;
        double step = 0.25, hor = 10.0;
        int mp = 40;
        switch (k) {
        case 0: b.x_m = NAN; break;
        case 1: b.y_m = NAN; break;
        case 2: b.psi_rad = INFINITY; break;
        case 3: b.speed_mps = NAN; break;
        case 4: b.yaw_rate_rps = NAN; break;
        case 5: step = 0.0; break;
        case 6: step = INFINITY; break;
        case 7: hor = 0.0; break;
        case 8: hor = INFINITY; break;
        case 9: mp = 1; break;
        default: mp = FSA_WINDOW_MAX_POINTS + 1; break;
        }
        assert_int_equal(fsa_track_init(&tr, &b, NULL, step, hor, mp), FSA_E_ARG);
    }
    assert_true(fsa_spline_nearest(NULL, 0.0, 0.0) == 0.0);
    /* Every status has its own English name. */
    {
        const fsa_status all[] = {FSA_OK, FSA_E_ARG, FSA_E_CAPACITY, FSA_E_UNKNOWN_TERRAIN,
                                  FSA_E_NO_CONVERGENCE, FSA_E_DEGENERATE, FSA_E_NO_NEIGHBOUR,
                                  FSA_E_VEH_MASS, FSA_E_VEH_GEOMETRY, FSA_E_VEH_CG,
                                  FSA_E_VEH_INERTIA, FSA_E_VEH_FRICTION, FSA_E_VEH_SPEED};
        size_t i;
        for (i = 0; i < sizeof all / sizeof all[0]; ++i) {
            assert_string_not_equal(fsa_status_str(all[i]), "unknown status");
        }
        assert_string_equal(fsa_status_str((fsa_status)-99), "unknown status");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nonfinite_geometry_empty),
        cmocka_unit_test(test_governor_extreme_stamps),
        cmocka_unit_test(test_tiny_step_window),
        cmocka_unit_test(test_vehicle_bounds),
        cmocka_unit_test(test_argument_rules),
        cmocka_unit_test(test_sdd_box_bound),
    };
    return cmocka_run_group_tests_name("hardening", tests, NULL, NULL);
}
