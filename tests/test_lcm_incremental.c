/* The incremental governor (FSA_GOV_INCREMENTAL: node FSAs kept with the
 * terrain blocks their poses read) against a full recompute
 * (fsa_governor_invalidate before every update): the same caps,
 * accelerations, reasons, flags, windows and controllable sets, bit for
 * bit, over the bundled drive with its plan (quasi-3D and the exact
 * model's inscribed-8 tricycle) and over random drives (terrain re-sent,
 * changed, lost and aged under a moving vehicle, plans re-sent and
 * replaced, a vehicle that backs up). And the caches must be used: a
 * steady-state update evaluates a few points, not the window, poses only
 * the vehicle's own point (the nodes of its stencil are kept) and runs a
 * few steps of the backward pass (the controllable sets of the nodes
 * below the changes are kept). */
#define _POSIX_C_SOURCE 200809L

#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "fsa/governor.h"
#include "../tools/drive_replay.h"

static const char *repo(void)
{
    const char *r = getenv("FSA_REPO"); /* set by scripts/run-tests.sh */
    return r ? r : ".";
}

static int same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* Everything an update leaves, bit for bit: the output and, per window
 * point, its place, FSA and controllable set. Returns 1 if equal (else
 * prints the first difference). */
static int same_update(const fsa_governor *a, const fsa_governor_output *oa,
                       const fsa_governor *b, const fsa_governor_output *ob, long step)
{
    int k, i;
    if (!same_double(oa->cap_mps, ob->cap_mps) || !same_double(oa->sdd_min_mps2, ob->sdd_min_mps2) ||
        !same_double(oa->sdd_max_mps2, ob->sdd_max_mps2) ||
        !same_double(oa->binding_s_m, ob->binding_s_m) || oa->binding_plane != ob->binding_plane ||
        oa->reason != ob->reason || oa->flags != ob->flags || oa->n_points != ob->n_points ||
        !same_double(oa->window_end_s_m, ob->window_end_s_m) || a->n != b->n) {
        print_error("step %ld: outputs differ: cap %.17g / %.17g, sdd [%.17g, %.17g] / [%.17g, "
                    "%.17g], reason %d / %d, flags %#x / %#x, n %d / %d\n",
                    step, oa->cap_mps, ob->cap_mps, oa->sdd_min_mps2, oa->sdd_max_mps2,
                    ob->sdd_min_mps2, ob->sdd_max_mps2, oa->reason, ob->reason, oa->flags,
                    ob->flags, a->n, b->n);
        return 0;
    }
    for (k = 0; k < a->n; ++k) {
        const fsa_window_point *pa = fsa_governor_point(a, k), *pb = fsa_governor_point(b, k);
        int same = same_double(a->K[k].lo, b->K[k].lo) && same_double(a->K[k].hi, b->K[k].hi) &&
                   same_double(pa->s_m, pb->s_m) && pa->n == pb->n &&
                   memcmp(&pa->dsm_mps, &pb->dsm_mps, sizeof pa->dsm_mps) == 0 &&
                   pa->dsm_plane == pb->dsm_plane && pa->x_m == pb->x_m && pa->y_m == pb->y_m;
        for (i = 0; same && i < pa->n; ++i) {
            same = memcmp(&pa->u[i], &pb->u[i], sizeof pa->u[i]) == 0 &&
                   memcmp(&pa->x[i], &pb->x[i], sizeof pa->x[i]) == 0;
        }
        if (!same) {
            print_error("step %ld: window point %d differs (s %.17g / %.17g, K [%.17g, %.17g] / "
                        "[%.17g, %.17g])\n",
                        step, k, pa->s_m, pb->s_m, a->K[k].lo, a->K[k].hi, b->K[k].lo, b->K[k].hi);
            return 0;
        }
    }
    return 1;
}

static int cmp_int(const void *x, const void *y)
{
    return *(const int *)x - *(const int *)y;
}

/* The bundled drive twice in step: a kept, b recomputed in full. */
static void drive_pair(int model_exact, long max_steps, int max_median_evaluated)
{
    static drive_replay a, b;
    static int evaluated[4000], posed[4000], steps[4000];
    fsa_governor_output oa, ob;
    int64_t ta, tb;
    long step = 0, full_windows = 0, compared = 0;
    int ne = 0, min_full_posed = 1 << 30;
    assert_int_equal(drive_open(&a, repo(), 1, model_exact), 0);
    assert_int_equal(drive_open(&b, repo(), 1, model_exact), 0);
    while (step < max_steps && drive_step(&a, &ta)) {
        assert_true(drive_step(&b, &tb));
        assert_true(ta == tb);
        assert_int_equal(fsa_governor_update(&a.node->gov, &a.node->state, ta, &oa), FSA_OK);
        fsa_governor_invalidate(&b.node->gov);
        assert_int_equal(fsa_governor_update(&b.node->gov, &b.node->state, tb, &ob), FSA_OK);
        if (!same_update(&a.node->gov, &oa, &b.node->gov, &ob, step)) {
            fail();
        }
        compared++;
        /* The recompute evaluates every point it reaches (the vehicle's own
         * and each node up to the first failure, which evaluates at most
         * one more), the kept one fewer. */
        assert_true(b.node->gov.n_evaluated >= oa.n_points);
        /* A full update solves at least the vehicle's pose and its two
         * stencil nodes, and runs a pass step per point. */
        assert_true(b.node->gov.n_pass_steps >= oa.n_points);
        if (oa.n_points > 50 && ne < (int)(sizeof evaluated / sizeof evaluated[0])) {
            min_full_posed = b.node->gov.n_posed < min_full_posed ? b.node->gov.n_posed
                                                                   : min_full_posed;
            posed[ne] = a.node->gov.n_posed;
            steps[ne] = a.node->gov.n_pass_steps;
            evaluated[ne++] = a.node->gov.n_evaluated;
            full_windows++;
        }
        assert_true((oa.flags & FSA_GOV_F_PLAN) != 0);
        step++;
    }
    drive_close(&a);
    drive_close(&b);
    assert_true(compared > 100);
    assert_true(ne > 0);
    qsort(evaluated, (size_t)ne, sizeof evaluated[0], cmp_int);
    qsort(posed, (size_t)ne, sizeof posed[0], cmp_int);
    qsort(steps, (size_t)ne, sizeof steps[0], cmp_int);
    print_message("drive (%s): %ld updates equal bit for bit; over %ld windows of > 50 points the "
                  "kept governor evaluated a median of %d FSAs per update (max %d), solved a "
                  "median of %d poses (max %d; a full update at least %d) and ran a median of %d "
                  "pass steps (max %d)\n",
                  model_exact ? "exact inscribed-8 tricycle" : "quasi-3D", compared, full_windows,
                  evaluated[ne / 2], evaluated[ne - 1], posed[ne / 2], posed[ne - 1],
                  min_full_posed, steps[ne / 2], steps[ne - 1]);
    assert_true(full_windows > 50); /* the drive gives long windows */
    assert_true(evaluated[ne / 2] <= max_median_evaluated);
    assert_true(min_full_posed >= 3);
    assert_true(posed[ne / 2] <= 1);  /* the vehicle's own point */
    assert_true(steps[ne / 2] <= 10); /* of windows of more than 50 points */
}

static void test_drive_quasi3d(void **state)
{
    (void)state;
    drive_pair(0, 100000, 3);
}

static void test_drive_exact(void **state)
{
    (void)state;
    drive_pair(1, 100000, 3); /* the recompute costs a few ms a step */
}

/* ---- Random drives ----------------------------------------------------- */

#define RD_CELLS 64
#define RD_TILE 16

/* The world: rolling ground and a bump of height bump[0] at (bump[1], 0). */
static double rd_height(double x, double y, const double bump[2])
{
    double dx = x - bump[1];
    return 0.4 * sin(0.35 * x) * cos(0.27 * y) + 0.08 * x + bump[0] * exp(-0.5 * (dx * dx + y * y));
}

/* A tile of RD_TILE^2 cells at lattice (i0, j0) of g's map: heights of the
 * world (quantised to 1 cm, as a sensor's), a few unmeasured. */
static void rd_tile(fsa_governor *g, int32_t i0, int32_t j0, const double bump[2], int64_t stamp,
                    uint64_t *rng, double p_nan)
{
    float h[RD_TILE * RD_TILE];
    fsa_tile t;
    int i, j;
    memset(&t, 0, sizeof t);
    t.nx = t.ny = RD_TILE;
    t.cell_m = g->map.cell_m;
    t.x0_m = g->map.x0_m + i0 * g->map.cell_m;
    t.y0_m = g->map.y0_m + j0 * g->map.cell_m;
    t.stamp_us = stamp;
    t.h = h;
    for (j = 0; j < RD_TILE; ++j) {
        for (i = 0; i < RD_TILE; ++i) {
            double z = rd_height(t.x0_m + i * t.cell_m, t.y0_m + j * t.cell_m, bump);
            h[i + RD_TILE * j] = test_uniform(rng) < p_nan ? NAN : (float)(0.01 * floor(z / 0.01 + 0.5));
        }
    }
    (void)fsa_governor_ingest(g, &t, NULL);
}

static void test_random_drives(void **state)
{
    static fsa_governor a, b;
    uint64_t rng = 0x9e3779b97f4a7c15ull;
    int drive;
    long compared = 0, kept_updates = 0, kept_poses = 0, kept_pass = 0, backed = 0;
    (void)state;
    for (drive = 0; drive < 7; ++drive) {
        fsa_governor_config c = fsa_governor_config_default();
        fsa_governor_output oa, ob;
        double plan[2 * 8], x = 0.0, y = 0.0, bump[2] = {0.0, 0.0};
        int64_t t = 1000000;
        int step, nv = 8, v;
        c.map_nx = c.map_ny = RD_CELLS;
        c.cell_m = 0.25;
        c.horizon_m = 6.0 + 2.0 * drive;
        c.terrain_max_age_us = drive == 1 ? 400000 : 3000000; /* drive 1: terrain ages */
        if (drive == 5) {
            c.vehicle.model.kind = FSA_MODEL_EXACT3D;
            c.vehicle.model.contacts = FSA_CONTACTS_TRICYCLE;
            c.vehicle.model.friction = FSA_X3_INSCRIBED;
            c.vehicle.model.friction_sides = 8;
        }
        assert_int_equal(fsa_governor_init(&a, &c, 0.0, 0.0), FSA_OK);
        assert_int_equal(fsa_governor_init(&b, &c, 0.0, 0.0), FSA_OK);
        for (v = 0; v < nv; ++v) {
            plan[2 * v] = -1.0 + 2.5 * v;
            plan[2 * v + 1] = 0.6 * sin(0.9 * v + drive);
        }
        for (step = 0; step < 150; ++step) {
            fsa_vehicle_state st;
            int r = (int)(test_uniform(&rng) * 100.0);
            t += 20000;
            x += 0.02 + 0.1 * test_uniform(&rng);
            if (drive == 6 && r % 7 == 0) {
                x -= 0.4; /* drive 6 backs up now and then: its window starts behind the last */
                backed++;
            }
            y = 0.6 * sin(0.9 * (x + 1.0) / 2.5 + drive) + 0.05 * (test_uniform(&rng) - 0.5);
            /* The same world event for both: tiles (the same heights again,
             * changed ones, holes), plans (again, or new). */
            if (step == 0) {
                int32_t ti, tj;
                for (tj = 0; tj < RD_CELLS; tj += RD_TILE) {
                    for (ti = 0; ti < RD_CELLS; ti += RD_TILE) {
                        uint64_t r2 = rng;
                        rd_tile(&a, ti, tj, bump, t, &rng, 0.0);
                        rd_tile(&b, ti, tj, bump, t, &r2, 0.0);
                    }
                }
            } else if (r < 45) {
                /* A forward sensor: a tile on the stamp blocks, up to 8 m
                 * ahead; now and then the world changes ahead (and the
                 * tile sees it), now and then a tile has holes. */
                int32_t i0 = (int32_t)((x - a.map.x0_m) / a.map.cell_m) +
                             (int32_t)(test_uniform(&rng) * 2.0 * RD_TILE) - 8;
                int32_t j0 = (int32_t)(test_uniform(&rng) * (RD_CELLS - RD_TILE));
                uint64_t r2;
                if (r < 12) {
                    bump[0] = 0.3 * test_uniform(&rng);
                    bump[1] = x + 1.0 + 5.0 * test_uniform(&rng);
                    i0 = (int32_t)((bump[1] - a.map.x0_m) / a.map.cell_m) - RD_TILE / 2;
                }
                i0 = i0 - (a.map.gx0 + i0) % 8;
                j0 = j0 - (a.map.gy0 + j0) % 8;
                i0 = i0 < 0 ? 0 : (i0 > RD_CELLS - RD_TILE ? RD_CELLS - RD_TILE : i0);
                j0 = j0 < 0 ? 0 : (j0 > RD_CELLS - RD_TILE ? RD_CELLS - RD_TILE : j0);
                r2 = rng;
                rd_tile(&a, i0, j0, bump, t, &rng, r < 4 ? 0.2 : 0.0);
                rd_tile(&b, i0, j0, bump, t, &r2, r < 4 ? 0.2 : 0.0);
            }
            if (r >= 40 && r < 50) {
                assert_int_equal(fsa_governor_set_plan(&a, plan, nv), FSA_OK); /* again */
                assert_int_equal(fsa_governor_set_plan(&b, plan, nv), FSA_OK);
            } else if (r >= 50 && r < 53) {
                plan[2 * (nv - 1) + 1] += 0.1; /* a new plan */
                assert_int_equal(fsa_governor_set_plan(&a, plan, nv), FSA_OK);
                assert_int_equal(fsa_governor_set_plan(&b, plan, nv), FSA_OK);
            } else if (r == 53) {
                assert_int_equal(fsa_governor_set_plan(&a, NULL, 0), FSA_OK); /* the arc */
                assert_int_equal(fsa_governor_set_plan(&b, NULL, 0), FSA_OK);
            } else if (step == 2 || (r >= 54 && r < 60)) {
                assert_int_equal(fsa_governor_set_plan(&a, plan, nv), FSA_OK);
                assert_int_equal(fsa_governor_set_plan(&b, plan, nv), FSA_OK);
            }
            st.stamp_us = t;
            st.x_m = x;
            st.y_m = y;
            st.psi_rad = 0.3 * cos(0.9 * (x + 1.0) / 2.5 + drive);
            st.speed_mps = 2.0 + test_uniform(&rng);
            st.yaw_rate_rps = 0.2 * (test_uniform(&rng) - 0.5);
            assert_int_equal(fsa_governor_update(&a, &st, t, &oa), FSA_OK);
            fsa_governor_invalidate(&b);
            assert_int_equal(fsa_governor_update(&b, &st, t, &ob), FSA_OK);
            if (!same_update(&a, &oa, &b, &ob, step)) {
                print_error("random drive %d\n", drive);
                fail();
            }
            compared++;
            kept_updates += a.n > 3 && a.n_evaluated < b.n_evaluated;
            kept_poses += a.n > 3 && a.n_posed < b.n_posed;
            kept_pass += a.n > 3 && a.n_pass_steps < b.n_pass_steps;
        }
    }
    print_message("random drives: %ld updates equal bit for bit, %ld of them kept some FSAs, %ld "
                  "some poses, %ld some controllable sets (%ld steps back)\n",
                  compared, kept_updates, kept_poses, kept_pass, backed);
    assert_true(kept_updates > compared / 10); /* the caches were exercised */
    assert_true(kept_poses > compared / 10);
    assert_true(kept_pass > compared / 10);
    assert_true(backed > 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_drives),
        cmocka_unit_test(test_drive_quasi3d),
        cmocka_unit_test(test_drive_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
