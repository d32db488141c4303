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

/* ---- Re-plans that overlap the old plan (local spline) ----------------- */

/* How a drive's planner re-publishes: never (the bundled plan once), or
 * every REPLAN_TICKS poses a window of the bundled plan's vertices from two
 * behind the vehicle: sliding (vertices dropped behind, appended ahead),
 * dropping only (to the plan's end) or appending only (from its start). */
enum { REPLAN_NONE, REPLAN_SLIDE, REPLAN_DROP, REPLAN_APPEND };
#define REPLAN_TICKS 10
#define REPLAN_VERTICES 28 /* about 40 m of the bundled plan: past the 30 m horizon */

/* The planner's window of the bundled plan at the vehicle: *first and
 * the count. */
static int replan_window(const drive_replay *d, int mode, int *first)
{
    int v = drive_nearest_vertex(d, d->node->state.x_m, d->node->state.y_m);
    int lo = v - 2 < 0 ? 0 : v - 2, hi = v + REPLAN_VERTICES;
    hi = hi > d->plan_n ? d->plan_n : hi;
    if (mode == REPLAN_DROP) {
        hi = d->plan_n;
        lo = lo > d->plan_n - 3 ? d->plan_n - 3 : lo;
    } else if (mode == REPLAN_APPEND) {
        lo = 0;
        hi = hi > FSA_GOV_PLAN_MAX_VERTICES ? FSA_GOV_PLAN_MAX_VERTICES : hi;
    }
    *first = lo;
    return hi - lo;
}

/* Window nodes of the last update (j1 .. j1 + n - 2) the governor keeps. */
static int kept_window_nodes(const fsa_governor *g)
{
    int32_t j;
    int kept = 0;
    for (j = g->j1; g->n > 1 && j <= g->j1 + g->n - 2; ++j) {
        kept += g->node[j % FSA_GOV_NODES].j == j;
    }
    return kept;
}

/* The most nodes a re-plan of the local spline can take from a window.
 * A vertex's shape reads two vertices each side (fsa_spline_local_stencil),
 * one-sided within two of an end, so the spans a re-plan changes are the
 * new plan's first two and last two and the old plan's last two (their
 * end vertices' shapes were one-sided, now central). The planner's window
 * starts two vertices behind the vehicle, so the window (from the vehicle
 * on, its first stencil a node behind) meets at most span 1 at the start
 * and the old plan's last two (the new plan's last two lie past the old
 * end: nothing kept there). A span holds at most ceil(L / step) + 1 nodes
 * (L the longest span); the nodes whose stencil reaches one (one each
 * side) and either plan's end node go too: at most 3 (ceil(L / step) + 1)
 * + 2 * 3 + 2. */
static int replan_bound(const fsa_governor *g)
{
    double longest = 0.0;
    int k;
    for (k = 0; k + 1 < g->plan.n; ++k) {
        longest = fmax(longest, g->plan.knots[k].len_m);
    }
    return 3 * ((int)ceil(longest / g->cfg.step_m) + 1) + 8;
}

/* The bundled drive twice in step: a kept, b recomputed in full. With
 * local = 1 both use the local spline; replan: the planner (above). */
static void drive_pair_plans(int model_exact, long max_steps, int max_median_evaluated, int local,
                             int replan, int64_t hold_us)
{
    static drive_replay a, b;
    static int evaluated[4000], posed[4000], steps[4000];
    fsa_governor_output oa, ob;
    int64_t ta, tb;
    long step = 0, full_windows = 0, compared = 0, replans = 0, lost_total = 0, kept_total = 0;
    int ne = 0, min_full_posed = 1 << 30, lost_max = 0, bound = 0;
    assert_int_equal(drive_open(&a, repo(), 1, model_exact), 0);
    assert_int_equal(drive_open(&b, repo(), 1, model_exact), 0);
    /* hold-robust FSAs (hold_us): a node's K then reads the nodes its
     * hold reaches too, and the kept pass must know it (pass_reuse) */
    a.node->gov.cfg.hold_us = a.node->cfg.gov.hold_us = hold_us;
    b.node->gov.cfg.hold_us = b.node->cfg.gov.hold_us = hold_us;
    if (local) {
        a.node->gov.cfg.plan_spline = FSA_SPLINE_LOCAL;
        a.node->cfg.gov.plan_spline = FSA_SPLINE_LOCAL;
        b.node->cfg.gov.plan_spline = FSA_SPLINE_LOCAL;
        b.node->gov.cfg.plan_spline = FSA_SPLINE_LOCAL;
    }
    while (step < max_steps && drive_step(&a, &ta)) {
        assert_true(drive_step(&b, &tb));
        assert_true(ta == tb);
        if (replan != REPLAN_NONE && step % REPLAN_TICKS == 0) {
            int first, nv = replan_window(&a, replan, &first), before = kept_window_nodes(&a.node->gov), lost;
            assert_int_equal(fsa_governor_set_plan(&a.node->gov, a.plan_xy + 2 * first, nv), FSA_OK);
            assert_int_equal(fsa_governor_set_plan(&b.node->gov, b.plan_xy + 2 * first, nv), FSA_OK);
            lost = before - kept_window_nodes(&a.node->gov);
            bound = replan_bound(&a.node->gov);
            if (step > 0 && local) {
                /* Only the nodes on the spans the re-plan changed go. */
                if (lost > bound) {
                    print_error("step %ld: a re-plan dropped %d of %d window nodes (bound %d)\n",
                                step, lost, before, bound);
                    fail();
                }
                lost_max = lost > lost_max ? lost : lost_max;
                lost_total += lost;
                kept_total += before - lost;
                replans++;
            }
        }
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
    if (replan != REPLAN_NONE && local) {
        print_message("re-plans (mode %d): %ld, window nodes kept across them %ld, dropped %ld "
                      "(max %d a re-plan, bound %d)\n",
                      replan, replans, kept_total, lost_total, lost_max, bound);
        assert_true(replans > 50);
        assert_true(kept_total > 20 * lost_total); /* the overlap is kept */
    }
    assert_true(compared > 100);
    assert_true(ne > 0);
    qsort(evaluated, (size_t)ne, sizeof evaluated[0], cmp_int);
    qsort(posed, (size_t)ne, sizeof posed[0], cmp_int);
    qsort(steps, (size_t)ne, sizeof steps[0], cmp_int);
    print_message("drive (%s, hold %lld us): %ld updates equal bit for bit; over %ld windows of > 50 points the "
                  "kept governor evaluated a median of %d FSAs per update (max %d), solved a "
                  "median of %d poses (max %d; a full update at least %d) and ran a median of %d "
                  "pass steps (max %d)\n",
                  model_exact ? "exact inscribed-8 tricycle" : "quasi-3D", (long long)hold_us, compared, full_windows,
                  evaluated[ne / 2], evaluated[ne - 1], posed[ne / 2], posed[ne - 1],
                  min_full_posed, steps[ne / 2], steps[ne - 1]);
    assert_true(full_windows > 50); /* the drive gives long windows */
    assert_true(evaluated[ne / 2] <= max_median_evaluated);
    assert_true(min_full_posed >= 3);
    assert_true(posed[ne / 2] <= 1);  /* the vehicle's own point */
    /* of windows of more than 50 points; with the hold, K is kept only
     * below the nodes the hold reaches from a change (v_max T + sdd_box
     * T^2 / 2 of path: 7 nodes of 0.25 m at 150 ms) */
    assert_true(steps[ne / 2] <= 10 + (hold_us > 0 ? 8 : 0));
}

static void drive_pair(int model_exact, long max_steps, int max_median_evaluated)
{
    drive_pair_plans(model_exact, max_steps, max_median_evaluated, 0, REPLAN_NONE, 0);
}

static void test_drive_local_once(void **state)
{
    (void)state;
    drive_pair_plans(0, 100000, 3, 1, REPLAN_NONE, 0);
}

static void test_drive_local_slide(void **state)
{
    (void)state;
    drive_pair_plans(0, 100000, 3, 1, REPLAN_SLIDE, 0);
}

static void test_drive_local_drop(void **state)
{
    (void)state;
    drive_pair_plans(0, 100000, 3, 1, REPLAN_DROP, 0);
}

static void test_drive_local_append(void **state)
{
    (void)state;
    drive_pair_plans(0, 100000, 3, 1, REPLAN_APPEND, 0);
}

static void test_drive_quasi3d(void **state)
{
    (void)state;
    drive_pair(0, 100000, 3);
}

/* The same with hold-robust FSAs (hold_us = 150 ms): the natural and the
 * local spline, the planner sliding its plan. */
static void test_drive_hold(void **state)
{
    (void)state;
    drive_pair_plans(0, 100000, 3, 0, REPLAN_NONE, 150000);
    drive_pair_plans(0, 100000, 3, 1, REPLAN_SLIDE, 150000);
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

/* Vertex v of random drive d's road (the vehicle follows it). */
static void rd_vertex(int v, int drive, double *xy)
{
    xy[0] = -1.0 + 2.5 * v;
    xy[1] = 0.6 * sin(0.9 * v + drive);
}

/* The local spline's planner events (random drives): the plan slid to the
 * vehicle (from the vertex behind it: dropped and appended), a vertex
 * appended, the first dropped. The others (the same plan again, its last
 * vertex moved, the arc) are both kinds'. */
static void rd_local_plan(int r, int drive, double x, double *plan, int *v0, int *nv)
{
    int v;
    if (r >= 60 && r < 66) {
        *v0 = (int)floor((x + 1.0) / 2.5) - 1; /* below 0 at the start: prepended */
        *nv = 8;
        for (v = 0; v < *nv; ++v) {
            rd_vertex(*v0 + v, drive, &plan[2 * v]);
        }
    } else if (r >= 66 && r < 69 && *nv < 12) {
        rd_vertex(*v0 + *nv, drive, &plan[2 * *nv]);
        (*nv)++;
    } else if (r >= 69 && r < 72 && *nv > 4) {
        memmove(plan, plan + 2, sizeof(double) * 2 * (size_t)(*nv - 1));
        (*v0)++;
        (*nv)--;
    }
}

static void random_drives(int local, int64_t hold_us)
{
    static fsa_governor a, b;
    uint64_t rng = 0x9e3779b97f4a7c15ull;
    int drive;
    long compared = 0, kept_updates = 0, kept_poses = 0, kept_pass = 0, backed = 0;
    long replans = 0, replans_kept = 0;
    for (drive = 0; drive < 7; ++drive) {
        fsa_governor_config c = fsa_governor_config_default();
        fsa_governor_output oa, ob;
        double plan[2 * 12], x = 0.0, y = 0.0, bump[2] = {0.0, 0.0};
        int64_t t = 1000000;
        int step, nv = 8, v, v0 = 0;
        c.map_nx = c.map_ny = RD_CELLS;
        c.cell_m = 0.25;
        c.horizon_m = 6.0 + 2.0 * drive;
        c.terrain_max_age_us = drive == 1 ? 400000 : 3000000; /* drive 1: terrain ages */
        c.plan_spline = local ? FSA_SPLINE_LOCAL : FSA_SPLINE_NATURAL;
        c.hold_us = hold_us;
        if (drive == 5) {
            c.vehicle.model.kind = FSA_MODEL_EXACT3D;
            c.vehicle.model.contacts = FSA_CONTACTS_TRICYCLE;
            c.vehicle.model.friction = FSA_X3_INSCRIBED;
            c.vehicle.model.friction_sides = 8;
        }
        assert_int_equal(fsa_governor_init(&a, &c, 0.0, 0.0), FSA_OK);
        assert_int_equal(fsa_governor_init(&b, &c, 0.0, 0.0), FSA_OK);
        for (v = 0; v < nv; ++v) {
            rd_vertex(v, drive, &plan[2 * v]);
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
            } else if (local && r >= 60 && r < 72) {
                int kept_before = 0, i;
                for (i = 0; i < FSA_GOV_NODES; ++i) {
                    kept_before += a.node[i].j != INT32_MIN;
                }
                rd_local_plan(r, drive, x, plan, &v0, &nv);
                assert_int_equal(fsa_governor_set_plan(&a, plan, nv), FSA_OK);
                assert_int_equal(fsa_governor_set_plan(&b, plan, nv), FSA_OK);
                replans++;
                replans_kept += kept_before > 0 && a.n_replan_dropped < kept_before;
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
    print_message("random drives (%s spline, hold %lld us): %ld updates equal bit for bit, %ld of them kept "
                  "some FSAs, %ld some poses, %ld some controllable sets (%ld steps back); %ld "
                  "overlapping re-plans, %ld of them kept nodes\n",
                  local ? "local" : "natural", (long long)hold_us, compared, kept_updates, kept_poses, kept_pass,
                  backed, replans, replans_kept);
    if (local) {
        assert_true(replans > 50);
        assert_true(replans_kept > replans / 3);
    }
    assert_true(kept_updates > compared / 10); /* the caches were exercised */
    assert_true(kept_poses > compared / 10);
    assert_true(kept_pass > compared / 10);
    assert_true(backed > 5);
}

/* Terrain ageing with no new tile: a steady update skips the kept nodes'
 * terrain checks while the map is unchanged (their oldest stamp bounded
 * by the last sweep's), so the window must still end where a full
 * recompute's does as the stamps age past terrain_max_age, the far
 * blocks first (sensed earlier), then all; re-sent tiles (the same
 * heights, a newer stamp) make them fresh again. The vehicle creeps: the
 * map moves at the first update only. */
static void test_terrain_ages_unchanged(void **state)
{
    static fsa_governor a, b;
    fsa_governor_config c = fsa_governor_config_default();
    fsa_governor_output oa, ob;
    double plan[2 * 8], bump[2] = {0.0, 0.0};
    uint64_t rng = 7, r2;
    int64_t t0 = 5000000, t = t0;
    int step, v, stale = 0, stopped = 0, fresh_again = 0, skipped = 0;
    int32_t ti, tj;
    (void)state;
    c.map_nx = c.map_ny = RD_CELLS;
    c.cell_m = 0.25;
    c.horizon_m = 10.0;
    c.terrain_max_age_us = 600000;
    assert_int_equal(fsa_governor_init(&a, &c, 0.0, 0.0), FSA_OK);
    assert_int_equal(fsa_governor_init(&b, &c, 0.0, 0.0), FSA_OK);
    for (v = 0; v < 8; ++v) {
        rd_vertex(v, 0, &plan[2 * v]);
    }
    assert_int_equal(fsa_governor_set_plan(&a, plan, 8), FSA_OK);
    assert_int_equal(fsa_governor_set_plan(&b, plan, 8), FSA_OK);
    for (tj = 0; tj < RD_CELLS; tj += RD_TILE) {
        for (ti = 0; ti < RD_CELLS; ti += RD_TILE) {
            /* the blocks from x = 4 m on (lattice 16 +, the map's origin
             * at -8 m) sensed 200 ms before the rest */
            int64_t stamp = a.map.x0_m + ti * a.map.cell_m >= 4.0 ? t0 - 200000 : t0;
            r2 = rng;
            rd_tile(&a, ti, tj, bump, stamp, &rng, 0.0);
            rd_tile(&b, ti, tj, bump, stamp, &r2, 0.0);
        }
    }
    for (step = 0; step < 60; ++step) {
        fsa_vehicle_state st;
        double x = 0.5 + 0.001 * step;
        uint64_t seq;
        t += 20000;
        if (step == 40 || step == 41) {
            /* everything re-sent, the same heights: fresh again (twice: a
             * block the map's move left partly written keeps the oldest
             * write's stamp until it is written whole again) */
            for (tj = 0; tj < RD_CELLS; tj += RD_TILE) {
                for (ti = 0; ti < RD_CELLS; ti += RD_TILE) {
                    r2 = rng;
                    rd_tile(&a, ti, tj, bump, t, &rng, 0.0);
                    rd_tile(&b, ti, tj, bump, t, &r2, 0.0);
                }
            }
        }
        st.stamp_us = t;
        st.x_m = x;
        st.y_m = 0.6 * sin(0.9 * (x + 1.0) / 2.5);
        st.psi_rad = 0.3 * cos(0.9 * (x + 1.0) / 2.5);
        st.speed_mps = 0.05;
        st.yaw_rate_rps = 0.0;
        seq = a.map.seq;
        assert_int_equal(fsa_governor_update(&a, &st, t, &oa), FSA_OK);
        skipped += a.map.seq == seq && a.chk_hi >= a.chk_lo && oa.reason != FSA_REASON_STALE_TERRAIN;
        fsa_governor_invalidate(&b);
        assert_int_equal(fsa_governor_update(&b, &st, t, &ob), FSA_OK);
        if (!same_update(&a, &oa, &b, &ob, step)) {
            fail();
        }
        stale += oa.reason == FSA_REASON_STALE_TERRAIN && oa.n_points > 1;
        stopped += oa.reason == FSA_REASON_STALE_TERRAIN && oa.n_points <= 1;
        fresh_again += step > 40 && oa.reason != FSA_REASON_STALE_TERRAIN;
    }
    print_message("ageing terrain: %d updates with the far part stale, %d all stale, %d fresh "
                  "again after the re-send; %d skipped the kept nodes' checks\n",
                  stale, stopped, fresh_again, skipped);
    assert_true(stale > 0);   /* the far blocks aged first ... */
    assert_true(stopped > 0); /* ... then everything */
    assert_true(fresh_again > 0);
    assert_true(skipped > 10); /* the skip was exercised */
}

static void test_random_drives(void **state)
{
    (void)state;
    random_drives(0, 0);
}

/* With hold-robust FSAs (hold_us = 150 ms; the drives' 2 - 3 m/s over a
 * window of 0.25 m nodes whose terrain changes ahead). */
static void test_random_drives_hold(void **state)
{
    (void)state;
    random_drives(0, 150000);
    random_drives(1, 150000);
}

static void test_random_drives_local(void **state)
{
    (void)state;
    random_drives(1, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_drives),
        cmocka_unit_test(test_random_drives_local),
        cmocka_unit_test(test_random_drives_hold),
        cmocka_unit_test(test_drive_hold),
        cmocka_unit_test(test_terrain_ages_unchanged),
        cmocka_unit_test(test_drive_quasi3d),
        cmocka_unit_test(test_drive_exact),
        cmocka_unit_test(test_drive_local_once),
        cmocka_unit_test(test_drive_local_slide),
        cmocka_unit_test(test_drive_local_drop),
        cmocka_unit_test(test_drive_local_append),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
