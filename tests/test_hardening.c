/* Regression tests of what the fuzzers (tests/fuzz/) found in the core:
 * each input once made a sanitizer fire or a safety property fail. */
#include "support.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fsa/fsa.h"
#include "points.h"
#include "fsa/governor.h"
#include "fsa/path.h"
#include "fsa/pose.h"
#include "fsa/reach.h"
#include "fsa/terrain.h"
#include "fsa/internal/valid_vehicle.h"
#include "fsa/internal/window.h"
#include "world.h"

#define T0 1700000000000000LL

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

/* fuzz_eval (tests/fuzz/eval/sliver-x-ci, decoded): the yaw plane's own
 * FSA is empty, so fsa_eval_point empties the total, but the fast path
 * clipped that plane into the pitch and roll planes' polygon and kept a
 * sliver (two vertices, 1e-3 m^2/s^2 long, within the 1e-9 clip
 * tolerance of the yaw half-planes). Now both apply one rule (src/fsa.c apply_plane_rule): the
 * FSA is empty in both. The point's numbers in fuzz_eval's field order:
 * x, y, psi, s; R by rows; c; per wheel the contact and normal; t, k, w_s,
 * w_ss. */
static void test_sliver_total_agrees(void **state)
{
    static const double f[46] = {
        -0x1.fda375a375a37p+4, -0x1.7c846c846c846p+5, -0x1.1f22b8bc5255fp+1, 0x1.9443944394438p+1,
        -0x1.641b05db5fb23p-1, -0x1.1bd941aa0c03dp-1, 0x1.d40768340939cp-2, 0x1.4d2a740c268afp-5,
        -0x1.54b9b5871b888p-1, -0x1.7d98f0a1d2854p-1, 0x1.6f494c2bffecdp-1, -0x1.ffc81c7e042c5p-2,
        0x1.f10cc29d5074ep-2, -0x1.caf46af46af46p+4, -0x1.7c846c846c846p+5, -0x1.3aee7aee7aee8p+2,
        -0x1.d83ec34730a23p+4, -0x1.79b7ce68bf26dp+5, 0x0.07a0000003fp-1022, 0x1.34e22b1cd6701p-1,
        -0x1.d4ac607105b2p+34, 0x1.3555432a60ddep-1, -0x1.cc6ad5abf5877p+4, -0x1.7c075ae35faa8p+5,
        -0x1.88327d9f00cdbp+2, 0x1.5defb294e8cbfp-1, -0x1.4f7fb9f3d4591p-1, 0x1.496afc3a3c3f5p-2,
        -0x1.c1bc132bc50a5p+4, -0x1.7632acd7a481fp+5, -0x1.5e68de7af0496p+2, 0x1.55f0ca74dd8e6p-1,
        -0x1.2857d94672fffp-1, 0x1.df2bf0b0d492cp-2, -0x1.641b05db5fb23p-1, -0x1.dadadadadadadp+27,
        0x1.6f494c2bffecdp-1, -0x1.f00f8a80e612ep-300, 0x1.f12079bec2842p+34, -0x1.1f8931c4f3ecep-3,
        -0x1.37fed1986b32p-3, -0x1.3333333333333p-2, -0x1.3333333333333p-2, 0x1.a7e80e4e74b33p-8,
        0x1.ba18207e86e5p-5, -0x1.293e5c718fa4cp-2};
    fsa_vehicle v = fsa_vehicle_default();
    fsa_options o = fsa_options_default();
    fsa_path_point pt;
    fsa_point_result r;
    fsa_polygon total;
    double *dst[46];
    int i, w, n = 0, dsm_plane;
    (void)state;
    memset(&pt, 0, sizeof pt);
    o.sdd_box_mps2 = 0x1.0ee9afe2b95p-3;
    dst[n++] = &pt.x_m, dst[n++] = &pt.y_m, dst[n++] = &pt.psi_rad, dst[n++] = &pt.s_m;
    for (i = 0; i < 9; ++i) {
        dst[n++] = &pt.pose.R.m[i / 3][i % 3];
    }
    dst[n++] = &pt.pose.c.x, dst[n++] = &pt.pose.c.y, dst[n++] = &pt.pose.c.z;
    for (w = 0; w < FSA_WHEELS; ++w) {
        dst[n++] = &pt.pose.contact[w].x, dst[n++] = &pt.pose.contact[w].y;
        dst[n++] = &pt.pose.contact[w].z, dst[n++] = &pt.pose.normal[w].x;
        dst[n++] = &pt.pose.normal[w].y, dst[n++] = &pt.pose.normal[w].z;
    }
    dst[n++] = &pt.t.x, dst[n++] = &pt.t.y, dst[n++] = &pt.t.z;
    dst[n++] = &pt.k.x, dst[n++] = &pt.k.y, dst[n++] = &pt.k.z;
    dst[n++] = &pt.w_s.x, dst[n++] = &pt.w_s.y, dst[n++] = &pt.w_s.z;
    dst[n++] = &pt.w_ss.x, dst[n++] = &pt.w_ss.y, dst[n++] = &pt.w_ss.z;
    assert_int_equal(n, 46);
    for (i = 0; i < n; ++i) {
        *dst[i] = f[i];
    }
    pt.pose.iterations = 3;
    pt.status = FSA_OK;
    assert_int_equal(fsa_eval_point(&v, &pt, &o, &r), FSA_OK);
    assert_int_equal(fsa_eval_point_total(&v, &pt, &o, &total, &dsm_plane), FSA_OK);
    /* The yaw plane's own FSA is empty: so is the total, in both. */
    assert_int_equal(r.plane[FSA_PLANE_YAW].poly.n, 0);
    assert_true(r.m.empty);
    assert_int_equal(r.total.n, 0);
    assert_int_equal(total.n, 0);
    assert_int_equal(dsm_plane, r.dsm_plane);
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
    v.ixx_kgm2 = FSA_VEH_PARAM_MIN; /* the point-mass limit */
    v.mu_y = 0.0;
    v.v_max_mps = 1e9;
    assert_int_equal(fsa_vehicle_validate(&v), FSA_OK);
}

/* A caller's vehicle is validated at every public evaluation (the case
 * above, v_max 1e200: its v_max^2 overflows the FSA's box), the
 * governor's once, at configuration (fsa/internal/valid_vehicle.h: its
 * per-point route does not validate again). For a valid vehicle the two
 * routes give the same polygon bit for bit under each model (quasi-3D,
 * exact tricycle, exact four wheels); the invalid one is refused by every
 * public entry, the FSA emptied and unlabelled. */
static fsa_x3_work g_work;

static void assert_same_polygon(const fsa_polygon *a, const fsa_polygon *b)
{
    assert_true(a->n >= 3);
    assert_int_equal(a->n, b->n);
    assert_memory_equal(a->u, b->u, (size_t)a->n * sizeof a->u[0]);
    assert_memory_equal(a->x, b->x, (size_t)a->n * sizeof a->x[0]);
}

static void test_vehicle_checked_per_call(void **state)
{
    int m;
    (void)state;
    for (m = 0; m < 3; ++m) {
        fsa_vehicle v = fsa_vehicle_default(), bad;
        fsa_path_point pt = flat_point(&v);
        fsa_polygon a, b;
        fsa_x3_problem p;
        int la = -2, lb = -3, ea = -2, eb = -3;
        if (m > 0) {
            v.model.kind = FSA_MODEL_EXACT3D;
            v.model.contacts = m == 1 ? FSA_CONTACTS_TRICYCLE : FSA_CONTACTS_FOUR;
        }
        assert_int_equal(fsa_vehicle_validate(&v), FSA_OK);
        assert_int_equal(fsa_model_eval_total(&v, &pt, NULL, NULL, &g_work, &a, &la, &ea), FSA_OK);
        assert_int_equal(fsa_model_eval_total_valid(&v, &pt, NULL, NULL, &g_work, &b, &lb, &eb),
                         FSA_OK);
        assert_same_polygon(&a, &b);
        assert_int_equal(la, lb);
        assert_int_equal(ea, eb);
        if (m == 0) {
            assert_int_equal(fsa_eval_point_total(&v, &pt, NULL, &a, &la), FSA_OK);
            assert_int_equal(fsa_eval_point_total_valid(&v, &pt, NULL, &b, &lb), FSA_OK);
            assert_same_polygon(&a, &b);
            assert_int_equal(la, lb);
        } else {
            assert_int_equal(fsa_model_x3_problem(&v, &pt, NULL, &p), FSA_OK);
        }
        bad = v;
        bad.v_max_mps = 1e200;
        b.n = 5;
        assert_int_equal(fsa_model_eval_total(&bad, &pt, NULL, NULL, &g_work, &b, &lb, NULL),
                         FSA_E_ARG);
        assert_int_equal(b.n, 0);
        assert_int_equal(lb, FSA_LIMIT_NONE);
        assert_int_equal(fsa_eval_point_total(&bad, &pt, NULL, &b, NULL), FSA_E_ARG);
        assert_int_equal(fsa_model_x3_problem(&bad, &pt, NULL, &p), FSA_E_ARG);
        assert_int_equal(m == 2 ? fsa_x3_build_four(&bad, &pt, NULL, &p)
                                : fsa_x3_build_tricycle(&bad, &pt, &p),
                         FSA_E_ARG);
    }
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
    /* Every status has its own English name: not "unknown status", no two
     * alike, FSA_OK the only one >= 0; and no value outside this list has
     * a name (the list is every enumerator: -Wswitch in status.c makes an
     * enumerator without a name a build error). */
    {
        const fsa_status all[] = {FSA_OK, FSA_E_ARG, FSA_E_CAPACITY, FSA_E_UNKNOWN_TERRAIN,
                                  FSA_E_NO_CONVERGENCE, FSA_E_DEGENERATE, FSA_E_NO_NEIGHBOUR,
                                  FSA_E_VEH_MASS, FSA_E_VEH_GEOMETRY, FSA_E_VEH_CG,
                                  FSA_E_VEH_INERTIA, FSA_E_VEH_FRICTION, FSA_E_VEH_SPEED,
                                  FSA_E_VEH_MODEL, FSA_E_VEH_RESERVE, FSA_E_ABI, FSA_E_LATTICE, FSA_E_CRC,
                                  FSA_E_COUNTER, FSA_E_CONTENT, FSA_E_DLC};
        const size_t n = sizeof all / sizeof all[0];
        size_t i, j, named = 0;
        int v;
        for (i = 0; i < n; ++i) {
            assert_string_not_equal(fsa_status_str(all[i]), "unknown status");
            assert_true(all[i] == FSA_OK || all[i] < 0);
            for (j = 0; j < i; ++j) {
                assert_int_not_equal(all[i], all[j]);
                if (strcmp(fsa_status_str(all[i]), fsa_status_str(all[j])) == 0) {
                    fail_msg("statuses %d and %d share the name \"%s\"", (int)all[i],
                             (int)all[j], fsa_status_str(all[i]));
                }
            }
        }
        for (v = -256; v <= 256; ++v) {
            named += strcmp(fsa_status_str((fsa_status)v), "unknown status") != 0;
        }
        assert_int_equal(named, n);
        assert_string_equal(fsa_status_str((fsa_status)-99), "unknown status");
    }
}

/* Polygons of a reach window: point 2 admits only sd^2 in [1, 4] (a minimum
 * speed), point 3 forces stopping (x_end = 0), the rest are plain boxes. */
static void rp_polygon(const void *ctx, int k, fsa_polygon *out)
{
    (void)ctx;
    assert_int_equal(fsa_polygon_box(out, -1.0, 1.0, k == 2 ? 1.0 : 0.0, 4.0), FSA_OK);
}

static double rp_s(const void *ctx, int k)
{
    (void)ctx;
    return 0.1 * (double)k;
}

static double rp_s_flat(const void *ctx, int k)
{
    (void)ctx;
    (void)k;
    return 1.0;
}

static void rp_box(const void *ctx, int k, fsa_polygon *out)
{
    (void)ctx;
    (void)k;
    assert_int_equal(fsa_polygon_box(out, -1.0, 1.0, 0.0, 4.0), FSA_OK);
}

/* fsa_reach_profile restarts the pass before an impassable point: point 2
 * cannot slow from sd^2 >= 1 to the stop at point 3 within 0.1 m, so its K
 * is empty and the window the vehicle at point 0 sees ends at point 1. */
static void test_reach_profile_restart(void **state)
{
    fsa_reach_input in;
    fsa_interval K[4];
    int first_empty = 7, n_kept = -1;
    (void)state;
    in.ctx = NULL;
    in.polygon = rp_polygon;
    in.s = rp_s;
    assert_int_equal(fsa_reach_backward(&in, 4, 0.0, K, &first_empty), FSA_OK);
    assert_int_equal(first_empty, 2);
    assert_true(K[2].lo > K[2].hi);
    assert_int_equal(fsa_reach_profile(&in, 4, 0.0, K, &n_kept), FSA_OK);
    assert_int_equal(n_kept, 2);
    assert_true(K[2].lo > K[2].hi);  /* impassable */
    assert_true(K[3].lo <= K[3].hi); /* the stop itself is fine */
    assert_true(K[3].hi <= 1e-12);
    /* Restarted with x_end = 0 before point 2: point 1 must come to rest. */
    assert_true(K[1].lo <= K[1].hi);
    assert_true(K[1].lo <= 1e-12);
    assert_true(K[1].hi <= 2.0 * 0.1 * 1.0 + 1e-9);
    assert_true(K[0].lo <= K[0].hi);
    /* n_kept may be NULL. */
    assert_int_equal(fsa_reach_profile(&in, 4, 0.0, K, NULL), FSA_OK);
    /* Errors of the pass come through. */
    assert_int_equal(fsa_reach_profile(NULL, 4, 0.0, K, &n_kept), FSA_E_ARG);
}

/* fsa_reach_*: one bad argument at a time. */
static void test_reach_argument_rules(void **state)
{
    fsa_reach_input in, b;
    fsa_interval K[4], kn = {0.0, 4.0};
    fsa_polygon om;
    double lo, hi;
    int fe;
    (void)state;
    in.ctx = NULL;
    in.polygon = rp_box;
    in.s = rp_s;
    assert_int_equal(fsa_reach_backward(&in, 4, 1.0, K, &fe), FSA_OK);
    assert_int_equal(fe, -1);
    assert_int_equal(fsa_reach_backward(NULL, 4, 1.0, K, &fe), FSA_E_ARG);
    b = in;
    b.polygon = NULL;
    assert_int_equal(fsa_reach_backward(&b, 4, 1.0, K, &fe), FSA_E_ARG);
    b = in;
    b.s = NULL;
    assert_int_equal(fsa_reach_backward(&b, 4, 1.0, K, &fe), FSA_E_ARG);
    assert_int_equal(fsa_reach_backward(&in, 4, 1.0, NULL, &fe), FSA_E_ARG);
    assert_int_equal(fsa_reach_backward(&in, 4, 1.0, K, NULL), FSA_E_ARG);
    assert_int_equal(fsa_reach_backward(&in, 0, 1.0, K, &fe), FSA_E_ARG);
    assert_int_equal(fsa_reach_backward(&in, 4, -1.0, K, &fe), FSA_E_ARG);
    assert_int_equal(fsa_reach_backward(&in, 4, NAN, K, &fe), FSA_E_ARG);
    assert_int_equal(fsa_reach_backward(&in, 4, INFINITY, K, &fe), FSA_E_ARG);
    b = in;
    b.s = rp_s_flat; /* s not increasing */
    assert_int_equal(fsa_reach_backward(&b, 4, 1.0, K, &fe), FSA_E_ARG);

    assert_int_equal(fsa_polygon_box(&om, -1.0, 1.0, 0.0, 4.0), FSA_OK);
    assert_true(fsa_reach_accel_range(&om, 1.0, 0.1, kn, &lo, &hi));
    assert_false(fsa_reach_accel_range(NULL, 1.0, 0.1, kn, &lo, &hi));
    assert_false(fsa_reach_accel_range(&om, 1.0, 0.1, kn, NULL, &hi));
    assert_false(fsa_reach_accel_range(&om, 1.0, 0.1, kn, &lo, NULL));
    assert_false(fsa_reach_accel_range(&om, 1.0, 0.0, kn, &lo, &hi));
    assert_false(fsa_reach_accel_range(&om, 1.0, NAN, kn, &lo, &hi));
    assert_false(fsa_reach_accel_range(&om, 9.0, 0.1, kn, &lo, &hi)); /* x0 outside */
}

static fsa_spline_knot g_knots[8];

/* fsa_spline_* and fsa_path_*: one bad argument at a time. */
static void test_path_argument_rules(void **state)
{
    const double xy[] = {0.0, 0.0, 1.0, 0.0, 2.0, 0.5};
    double bad[6];
    fsa_spline sp, empty;
    fsa_path_point pts[16], a, c, d;
    fsa_vehicle v = fsa_vehicle_default();
    fsa_terrain t;
    double x, y, psi;
    int n, i;
    (void)state;
    memset(&empty, 0, sizeof empty);
    memset(&t, 0, sizeof t);
    assert_int_equal(fsa_spline_fit(NULL, g_knots, 8, xy, 3), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit(&sp, NULL, 8, xy, 3), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit(&sp, g_knots, 8, NULL, 3), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit(&sp, g_knots, 8, xy, 1), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit(&sp, g_knots, 2, xy, 3), FSA_E_CAPACITY);
    for (i = 0; i < 2; ++i) {
        memcpy(bad, xy, sizeof bad);
        bad[2 + i] = NAN;
        assert_int_equal(fsa_spline_fit(&sp, g_knots, 8, bad, 3), FSA_E_ARG);
    }
    assert_int_equal(fsa_spline_fit(&sp, g_knots, 8, xy, 3), FSA_OK);

    assert_int_equal(fsa_spline_eval(NULL, 0.5, &x, &y, &psi), FSA_E_ARG);
    assert_int_equal(fsa_spline_eval(&empty, 0.5, &x, &y, &psi), FSA_E_ARG);
    assert_int_equal(fsa_spline_eval(&sp, NAN, &x, &y, &psi), FSA_E_ARG);
    assert_int_equal(fsa_spline_eval(&sp, 0.5, NULL, &y, &psi), FSA_E_ARG);
    assert_int_equal(fsa_spline_eval(&sp, 0.5, &x, NULL, &psi), FSA_E_ARG);
    assert_int_equal(fsa_spline_eval(&sp, 0.5, &x, &y, NULL), FSA_E_ARG);
    /* Clamped to the ends. */
    assert_int_equal(fsa_spline_eval(&sp, -5.0, &x, &y, &psi), FSA_OK);
    assert_true(fabs(x) < 1e-12 && fabs(y) < 1e-12);
    assert_int_equal(fsa_spline_eval(&sp, 1e6, &x, &y, &psi), FSA_OK);
    assert_true(fabs(x - 2.0) < 1e-9 && fabs(y - 0.5) < 1e-9);

    assert_int_equal(fsa_path_sample(NULL, 0.5, pts, 16, &n), FSA_E_ARG);
    assert_int_equal(fsa_path_sample(&sp, 0.5, NULL, 16, &n), FSA_E_ARG);
    assert_int_equal(fsa_path_sample(&sp, 0.5, pts, 16, NULL), FSA_E_ARG);
    assert_int_equal(fsa_path_sample(&sp, 0.0, pts, 16, &n), FSA_E_ARG);
    assert_int_equal(fsa_path_sample(&sp, NAN, pts, 16, &n), FSA_E_ARG);
    assert_int_equal(fsa_path_sample(&sp, INFINITY, pts, 16, &n), FSA_E_ARG);
    assert_int_equal(fsa_path_sample(&sp, 0.5, pts, 2, &n), FSA_E_CAPACITY);
    assert_int_equal(n, 0);

    assert_int_equal(fsa_path_solve_poses(NULL, &v, pts, 1, NULL), FSA_E_ARG);
    assert_int_equal(fsa_path_solve_poses(&t, NULL, pts, 1, NULL), FSA_E_ARG);
    assert_int_equal(fsa_path_solve_poses(&t, &v, NULL, 1, NULL), FSA_E_ARG);
    assert_int_equal(fsa_path_solve_poses(&t, &v, pts, -1, NULL), FSA_E_ARG);

    a = flat_point(&v);
    c = a;
    d = a;
    a.s_m = 0.0;
    c.s_m = 0.1;
    d.s_m = 0.2;
    assert_int_equal(fsa_path_differentiate_at(NULL, &c, &d, &a), FSA_E_ARG);
    assert_int_equal(fsa_path_differentiate_at(&a, NULL, &d, &a), FSA_E_ARG);
    assert_int_equal(fsa_path_differentiate_at(&a, &c, NULL, &a), FSA_E_ARG);
    assert_int_equal(fsa_path_differentiate_at(&a, &c, &d, NULL), FSA_E_ARG);
    c.s_m = 0.0; /* s_1 == s_0 */
    assert_int_equal(fsa_path_differentiate_at(&a, &c, &d, &a), FSA_E_DEGENERATE);
    c.s_m = 0.3; /* s_2 < s_1 */
    assert_int_equal(fsa_path_differentiate_at(&a, &c, &d, &a), FSA_E_DEGENERATE);
    c.s_m = NAN;
    assert_int_equal(fsa_path_differentiate_at(&a, &c, &d, &a), FSA_E_DEGENERATE);

    assert_int_equal(fsa_path_differentiate(NULL, 3), FSA_E_ARG);
    assert_int_equal(fsa_path_differentiate(pts, 2), FSA_E_ARG);
}

/* fsa_pose_*: one bad argument at a time. */
static void test_pose_argument_rules(void **state)
{
    fsa_vehicle v = fsa_vehicle_default();
    fsa_terrain t;
    fsa_cell cells[16 * 16];
    fsa_pose p, g;
    const fsa_pose *prev[1];
    fsa_vec3 o = fsa_v3(0, 0, 0), up = fsa_v3(0, 0, 1);
    int i, j;
    (void)state;
    assert_int_equal(fsa_terrain_init(&t, cells, 16 * 16, 16, 16, 0.5, -4.0, -4.0), FSA_OK);
    for (j = 0; j < 16; ++j) {
        for (i = 0; i < 16; ++i) {
            assert_int_equal(fsa_terrain_set(&t, i, j, 0.0), FSA_OK);
        }
    }
    assert_int_equal(fsa_pose_on_plane(NULL, o, up, 0, 0, 0, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_on_plane(&v, o, up, 0, 0, 0, NULL), FSA_E_ARG);
    assert_int_equal(fsa_pose_on_plane(&v, o, up, NAN, 0, 0, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_on_plane(&v, o, up, 0, NAN, 0, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_on_plane(&v, o, up, 0, 0, INFINITY, &p), FSA_E_ARG);
    /* A vertical plane, and a non-finite normal. */
    assert_int_equal(fsa_pose_on_plane(&v, o, fsa_v3(1, 0, 0), 0, 0, 0, &p), FSA_E_DEGENERATE);
    assert_int_equal(fsa_pose_on_plane(&v, o, fsa_v3(NAN, 0, 1), 0, 0, 0, &p), FSA_E_DEGENERATE);
    assert_int_equal(fsa_pose_on_plane(&v, o, fsa_v3(INFINITY, 0, 1), 0, 0, 0, &p),
                     FSA_E_DEGENERATE);

    assert_int_equal(fsa_pose_solve(NULL, &v, 0, 0, 0, 1e-9, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_solve(&t, NULL, 0, 0, 0, 1e-9, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_solve(&t, &v, 0, 0, 0, 1e-9, NULL), FSA_E_ARG);
    assert_int_equal(fsa_pose_solve(&t, &v, 0, 0, 0, 0.0, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_solve(&t, &v, 0, 0, 0, NAN, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_solve(&t, &v, NAN, 0, 0, 1e-9, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_solve(&t, &v, 0, INFINITY, 0, 1e-9, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_solve(&t, &v, 0, 0, NAN, 1e-9, &p), FSA_E_ARG);
    assert_int_equal(fsa_pose_solve(&t, &v, 0, 0, 0, 1e-9, &p), FSA_OK);
    /* A non-finite guess is ignored. */
    g = p;
    g.contact[FSA_WHEEL_F].x = NAN;
    assert_int_equal(fsa_pose_solve_from(&t, &v, 0.05, 0, 0, 1e-9, &g, &p), FSA_OK);
    /* A guess standing on a vertical plane is ignored too. */
    g = p;
    memset(&g.R, 0, sizeof g.R);
    g.R.m[0][2] = 1.0;
    assert_int_equal(fsa_pose_solve_from(&t, &v, 0.05, 0, 0, 1e-9, &g, &p), FSA_OK);

    /* fsa_pose_extrapolate ignores bad arguments and leaves out alone. */
    g = p;
    prev[0] = &p;
    fsa_pose_extrapolate(NULL, 1, &g);
    fsa_pose_extrapolate(prev, 0, &g);
    fsa_pose_extrapolate(prev, 1, NULL);
    assert_memory_equal(&g, &p, sizeof g);
}

/* fsa_terrain_*: one bad argument at a time. */
static void test_terrain_argument_rules(void **state)
{
    fsa_terrain t;
    fsa_cell cells[8 * 8];
    fsa_terrain_block blk[4];
    float h[4] = {0, 0, 0, 0};
    fsa_tile tile, b;
    double z, gx, gy;
    int64_t stamp;
    int32_t written;
    int k;
    (void)state;
    assert_int_equal(fsa_terrain_init(NULL, cells, 64, 8, 8, 0.5, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, NULL, 64, 8, 8, 0.5, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 3, 8, 0.5, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, 3, 0.5, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, FSA_TERRAIN_MAX_DIM + 1, 8, 0.5, 0, 0),
                     FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, FSA_TERRAIN_MAX_DIM + 1, 0.5, 0, 0),
                     FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, 8, INFINITY, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, 8, 0.0, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, 8, NAN, 0, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, 8, 0.5, NAN, 0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, 8, 0.5, 0, INFINITY), FSA_E_ARG);
    assert_int_equal(fsa_terrain_init(&t, cells, 63, 8, 8, 0.5, 0, 0), FSA_E_CAPACITY);
    /* An origin too far out for the lattice index still initialises. */
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, 8, 0.5, 1e12, -1e12), FSA_OK);
    assert_int_equal(fsa_terrain_init(&t, cells, 64, 8, 8, 0.5, 0, 0), FSA_OK);

    assert_int_equal(fsa_terrain_set(NULL, 0, 0, 0.0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_set(&t, -1, 0, 0.0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_set(&t, 0, -1, 0.0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_set(&t, 8, 0, 0.0), FSA_E_ARG);
    assert_int_equal(fsa_terrain_set(&t, 0, 8, 0.0), FSA_E_ARG);
    assert_true(isnan(fsa_terrain_sample(NULL, 0, 0)));
    assert_true(isnan(fsa_terrain_sample(&t, -1, 0)));
    assert_true(isnan(fsa_terrain_sample(&t, 0, -1)));
    assert_true(isnan(fsa_terrain_sample(&t, 8, 0)));
    assert_true(isnan(fsa_terrain_sample(&t, 0, 8)));

    assert_int_equal(fsa_terrain_height(NULL, 1, 1, &z, &gx, &gy), FSA_E_ARG);
    assert_int_equal(fsa_terrain_height(&t, NAN, 1, &z, &gx, &gy), FSA_E_ARG);
    assert_int_equal(fsa_terrain_height(&t, 1, INFINITY, &z, &gx, &gy), FSA_E_ARG);

    assert_int_equal(fsa_terrain_recenter(NULL, 1, 1), FSA_E_ARG);
    assert_int_equal(fsa_terrain_recenter(&t, NAN, 1), FSA_E_ARG);
    assert_int_equal(fsa_terrain_recenter(&t, 1, INFINITY), FSA_E_ARG);
    assert_int_equal(fsa_terrain_recenter(&t, 1e12, 1), FSA_E_ARG);
    assert_int_equal(fsa_terrain_recenter(&t, 1, -1e12), FSA_E_ARG);

    /* Without block stamps: the whole map's stamp; off the map: unknown. */
    t.stamp_us = 1234;
    assert_int_equal(fsa_terrain_oldest(&t, 1.0, 1.0, &stamp), FSA_OK);
    assert_true(stamp == 1234);
    assert_int_equal(fsa_terrain_oldest(&t, -100.0, 1.0, &stamp), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_terrain_oldest(&t, 1.0, 100.0, &stamp), FSA_E_UNKNOWN_TERRAIN);
    assert_int_equal(fsa_terrain_oldest(NULL, 1.0, 1.0, &stamp), FSA_E_ARG);
    assert_int_equal(fsa_terrain_oldest(&t, 1.0, 1.0, NULL), FSA_E_ARG);
    assert_int_equal(fsa_terrain_oldest(&t, NAN, 1.0, &stamp), FSA_E_ARG);
    assert_int_equal(fsa_terrain_oldest(&t, 1.0, INFINITY, &stamp), FSA_E_ARG);

    assert_int_equal(fsa_terrain_attach_stamps(NULL, blk, 4), FSA_E_ARG);
    assert_int_equal(fsa_terrain_attach_stamps(&t, NULL, 4), FSA_E_ARG);

    memset(&tile, 0, sizeof tile);
    tile.nx = 2;
    tile.ny = 2;
    tile.cell_m = 0.5;
    tile.x0_m = 1.0;
    tile.y0_m = 1.0;
    tile.stamp_us = 10;
    tile.h = h;
    tile.var = NULL;
    assert_int_equal(fsa_terrain_ingest(&t, &tile, &written), FSA_OK);
    assert_int_equal(written, 4);
    assert_int_equal(fsa_terrain_ingest(NULL, &tile, &written), FSA_E_ARG);
    assert_int_equal(written, 0);
    assert_int_equal(fsa_terrain_ingest(&t, NULL, NULL), FSA_E_ARG);
    for (k = 0; k < 13; ++k) {
        b = tile;
        switch (k) {
        case 0: b.h = NULL; break;
        case 1: b.nx = 0; break;
        case 2: b.ny = 0; break;
        case 3: b.nx = FSA_TERRAIN_MAX_DIM + 1; break;
        case 4: b.ny = FSA_TERRAIN_MAX_DIM + 1; break;
        case 5: b.cell_m = 0.25; break;
        case 6: b.cell_m = NAN; break;
        case 7: b.x0_m = NAN; break;
        case 8: b.y0_m = INFINITY; break;
        case 9: b.x0_m = 1e12; break;
        case 10: b.y0_m = -1e12; break;
        case 11: b.x0_m = 1.1; break; /* off the lattice */
        default: b.y0_m = 0.9; break;
        }
        /* another cell size or an origin off the lattice: FSA_E_LATTICE */
        assert_int_equal(fsa_terrain_ingest(&t, &b, &written),
                         k == 5 || k >= 11 ? FSA_E_LATTICE : FSA_E_ARG);
    }
}

/* fsa_track_point: one bad argument at a time. */
static void test_track_point_argument_rules(void **state)
{
    fsa_vehicle_state st;
    fsa_track tr;
    double x, y, psi;
    (void)state;
    memset(&st, 0, sizeof st);
    assert_int_equal(fsa_track_init(&tr, &st, NULL, 0.25, 10.0, 40), FSA_OK);
    assert_int_equal(fsa_track_point(&tr, 0, &x, &y, &psi, NULL), FSA_OK);
    assert_int_equal(fsa_track_point(NULL, 0, &x, &y, &psi, NULL), FSA_E_ARG);
    assert_int_equal(fsa_track_point(&tr, -1, &x, &y, &psi, NULL), FSA_E_ARG);
    assert_int_equal(fsa_track_point(&tr, tr.n, &x, &y, &psi, NULL), FSA_E_ARG);
    assert_int_equal(fsa_track_point(&tr, 0, NULL, &y, &psi, NULL), FSA_E_ARG);
    assert_int_equal(fsa_track_point(&tr, 0, &x, NULL, &psi, NULL), FSA_E_ARG);
    assert_int_equal(fsa_track_point(&tr, 0, &x, &y, NULL, NULL), FSA_E_ARG);
}

/* ---- Reasons only a particular terrain produces ------------------------ */

static fsa_governor g_world;
static float g_tile[256 * 256];

/* A step 5 m high across the path at x = 12: no pose stands on it. */
static double w_wall(double x, double y)
{
    (void)y;
    return x >= 12.0 ? 5.0 : 0.0;
}

/* Flat to x = 10, then a concave bend up into a ramp (z = 0.8 (x - 10)^2)
 * with a side slope of 0.8 phased in: past mu_y = 0.7 sideways, so the
 * points up there hold only with the extra normal load that speed over the
 * concave bend brings (their FSA is empty at sd^2 = 0, non-empty above). */
static double w_ramp(double x, double y)
{
    double f = 0.5 * (1.0 + tanh((x - 10.0) / 0.5)), d = x > 10.0 ? x - 10.0 : 0.0;
    return f * 0.8 * y + 0.8 * d * d;
}

/* A fresh governor (0.2 m steps, 30 m horizon) that has seen f at x <= x_max. */
static void world_setup(world_fn f, double x_max)
{
    fsa_governor_config c = fsa_governor_config_default();
    c.horizon_m = 30.0;
    c.step_m = 0.2;
    c.max_points = 512;
    c.vehicle.v_max_mps = 20.0;
    assert_int_equal(fsa_governor_init(&g_world, &c, 0.0, 0.0), FSA_OK);
    world_sense(&g_world, f, x_max, 1000, g_tile, sizeof g_tile / sizeof g_tile[0]);
}

static fsa_governor_output world_update(double x, double v)
{
    fsa_governor_output o;
    fsa_vehicle_state s;
    memset(&s, 0, sizeof s);
    s.stamp_us = 1000;
    s.x_m = x;
    s.speed_mps = v;
    assert_int_equal(fsa_governor_update(&g_world, &s, 1000, &o), FSA_OK);
    return o;
}

/* The pose solve fails where the front wheel meets the step: the window
 * ends there with FSA_REASON_POSE_SOLVE (no UNKNOWN / EMPTY flag: the
 * terrain is known and the failure is the solve's). */
static void test_pose_solve_reason(void **state)
{
    fsa_governor_output o;
    (void)state;
    world_setup(w_wall, 1e9);
    o = world_update(0.0, 1.0);
    assert_int_equal(o.reason, FSA_REASON_POSE_SOLVE);
    assert_true(o.flags & FSA_GOV_F_TRUNCATED);
    assert_false(o.flags & (FSA_GOV_F_STOP | FSA_GOV_F_UNKNOWN_AHEAD | FSA_GOV_F_EMPTY_AHEAD));
    assert_true(o.n_points >= 2);
    /* The front wheel is ahead of the CG: the window ends before x = 12. */
    assert_true(o.window_end_s_m > 9.0 && o.window_end_s_m < 12.0);
    assert_true(o.cap_mps > 0.0);
    assert_true(o.cap_mps <= sqrt(2.0 * 0.8 * 9.80665 * o.window_end_s_m) * 1.05);
}

/* Impassable: the ramp is seen only to x = 13, so the window must stop by
 * there, but the ramp's points need speed to hold on: no profile passes
 * them, their K comes out empty although their FSA is not, and the window
 * ends before the ramp with FSA_REASON_IMPASSABLE. */
static void test_impassable_reason(void **state)
{
    fsa_governor_output o;
    (void)state;
    world_setup(w_ramp, 13.0);
    o = world_update(0.0, 1.0);
    assert_int_equal(o.reason, FSA_REASON_IMPASSABLE);
    assert_true(o.flags & FSA_GOV_F_TRUNCATED);
    assert_true(o.flags & FSA_GOV_F_EMPTY_AHEAD);
    assert_false(o.flags & FSA_GOV_F_STOP);
    assert_true(o.n_points >= 2);
    assert_true(o.window_end_s_m > 9.0 && o.window_end_s_m < 13.0);
    assert_true(o.cap_mps > 0.0);
    /* The vehicle's own point on the ramp: nothing to vouch for. */
    o = world_update(12.0, 1.0);
    assert_true(o.flags & FSA_GOV_F_STOP);
    assert_close_abs(o.cap_mps, 0.0, 0.0);
}

static double w_level(double x, double y)
{
    (void)x;
    (void)y;
    return 0.0;
}

/* fuzz_governor: a plan whose first two vertices lie a denormal apart
 * (4.9e-324 m: distinct, as the fit asked) was fitted with infinite span
 * coefficients (1 / h) and a NaN length, and the window's node indices
 * came from that NaN (a NaN to int conversion, undefined: INT32_MIN on
 * x86-64, then j1 - 1 overflowed). Now the fit refuses a plan whose spans
 * are not finite, and the governor follows the arc. The vertices are the
 * fuzzer's. */
static void test_denormal_plan_step(void **state)
{
    static const double tiny[6] = {-3.1570794769255654e-321, -9.2390275772313104e-322,
                                   -3.1620201333839779e-321, -9.2390275772313104e-322,
                                   -1.4224221645980939,      -0.72356642031899709};
    /* Coordinates at the double range: the chord overflows to infinity. */
    static const double huge[6] = {0.0, 0.0, 1e308, 0.0, -1e308, 1.0};
    fsa_spline sp;
    fsa_spline_knot kn[3];
    fsa_governor_output o;
    (void)state;
    assert_int_equal(fsa_spline_fit(&sp, kn, 3, tiny, 3), FSA_E_ARG);
    assert_int_equal(fsa_spline_fit(&sp, kn, 3, huge, 3), FSA_E_ARG);
    world_setup(w_level, 1e9);
    assert_int_equal(fsa_governor_set_plan(&g_world, tiny, 3), FSA_E_ARG);
    o = world_update(0.0, 2.0);
    assert_false(o.flags & (FSA_GOV_F_PLAN | FSA_GOV_F_STOP));
    assert_true(o.cap_mps > 0.0 && o.cap_mps <= 20.0);
    assert_true(o.n_points >= 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nonfinite_geometry_empty),
        cmocka_unit_test(test_sliver_total_agrees),
        cmocka_unit_test(test_governor_extreme_stamps),
        cmocka_unit_test(test_tiny_step_window),
        cmocka_unit_test(test_vehicle_bounds),
        cmocka_unit_test(test_vehicle_checked_per_call),
        cmocka_unit_test(test_argument_rules),
        cmocka_unit_test(test_sdd_box_bound),
        cmocka_unit_test(test_reach_profile_restart),
        cmocka_unit_test(test_reach_argument_rules),
        cmocka_unit_test(test_path_argument_rules),
        cmocka_unit_test(test_pose_argument_rules),
        cmocka_unit_test(test_terrain_argument_rules),
        cmocka_unit_test(test_track_point_argument_rules),
        cmocka_unit_test(test_pose_solve_reason),
        cmocka_unit_test(test_impassable_reason),
        cmocka_unit_test(test_denormal_plan_step),
    };
    return cmocka_run_group_tests_name("hardening", tests, NULL, NULL);
}
