/* The governor: the closed form of docs/model.md §Closed forms, truncation by unknown, stale
 * terrain and empty FSA, honourability of the cap, unvouched input. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "fsa/capframe.h"
#include "fsa/governor.h"
#include "fsa/internal/window.h"
#include "world.h"

#define G0 FSA_G0

/* ---- Closed form of docs/model.md §Closed forms on the backward pass -- */

typedef struct box_window {
    double D, A, V, vb, sb, ds;
} box_window;

static void box_polygon(const void *ctx, int k, fsa_polygon *out)
{
    const box_window *w = ctx;
    double s = k * w->ds, v = s >= w->sb - 1e-12 ? w->vb : w->V;
    assert_int_equal(fsa_polygon_box(out, -w->D, w->A, 0.0, v * v), FSA_OK);
}

static double box_s(const void *ctx, int k) { return k * ((const box_window *)ctx)->ds; }

static void check_closed_form(double D, double A, double V, double vb, double sb, double S)
{
    static fsa_interval K[4001];
    box_window w;
    fsa_reach_input in;
    int first_empty, n;
    double want = V;
    w.D = D; w.A = A; w.V = V; w.vb = vb; w.sb = sb; w.ds = 0.05;
    in.ctx = &w;
    in.polygon = box_polygon;
    in.s = box_s;
    n = (int)lround(S / w.ds) + 1;
    assert_true(n <= 4001);
    assert_int_equal(fsa_reach_backward(&in, n, 0.0, K, &first_empty), FSA_OK);
    assert_int_equal(first_empty, -1);
    if (sqrt(vb * vb + 2 * D * sb) < want) {
        want = sqrt(vb * vb + 2 * D * sb);
    }
    if (sqrt(2 * D * S) < want) {
        want = sqrt(2 * D * S);
    }
    assert_close_rel(sqrt(K[0].hi), want, 1e-9, 1.0);
    assert_close_abs(K[n - 1].hi, 0.0, 1e-12);
}

static void test_closed_form_cap(void **state)
{
    (void)state;
    check_closed_form(5.0, 3.0, 10.0, 2.0, 8.0, 100.0);   /* slow zone binds */
    check_closed_form(5.0, 3.0, 6.0, 2.0, 80.0, 100.0);   /* V binds */
    check_closed_form(7.845, 3.0, 10.0, 8.0, 150.0, 3.0); /* window end binds */
    check_closed_form(2.0, 1.0, 10.0, 0.0, 10.0, 200.0);  /* stop zone ahead */
}

/* ---- The forward pass: the time-optimal profile ---------------------- */

/* Box FSAs |sdd| in [-D, A], sd <= V over [0, S] from rest to rest: the
 * optimum is bang-bang, v^2 = min(2 A s, V^2, 2 D (S - s)) at every point,
 * and its time V/A + V/D + (S - V^2/2A - V^2/2D)/V when V is reached,
 * else sqrt(2 s* / A) + sqrt(2 (S - s*) / D) with the switch at
 * s* = D S / (A + D). The per-segment constant sdd differs from it
 * only on the segment where the bang switches: rel 1e-3 at 5 cm. */
static void check_forward(double D, double A, double V, double S)
{
    static fsa_interval K[4001];
    static double x[4001];
    box_window w;
    fsa_reach_input in;
    int first_empty, n, done, k;
    double t, want;
    w.D = D; w.A = A; w.V = V; w.vb = V; w.sb = 2.0 * S; w.ds = 0.05;
    in.ctx = &w;
    in.polygon = box_polygon;
    in.s = box_s;
    n = (int)lround(S / w.ds) + 1;
    assert_int_equal(fsa_reach_backward(&in, n, 0.0, K, &first_empty), FSA_OK);
    assert_int_equal(fsa_reach_forward(&in, n, 0.0, K, x, &done, &t), FSA_OK);
    assert_int_equal(done, n);
    for (k = 0; k < n; ++k) {
        double s = k * w.ds, e = 2.0 * A * s;
        e = e < V * V ? e : V * V;
        e = e < 2.0 * D * (S - s) ? e : 2.0 * D * (S - s);
        assert_close_abs(x[k], e, 1e-9 * (1.0 + e));
    }
    if (V * V / (2.0 * A) + V * V / (2.0 * D) <= S) {
        want = V / A + V / D + (S - V * V / (2.0 * A) - V * V / (2.0 * D)) / V;
    } else {
        double s_star = D * S / (A + D);
        want = sqrt(2.0 * s_star / A) + sqrt(2.0 * (S - s_star) / D);
    }
    assert_close_rel(t, want, 1e-3, 1.0);
    /* Starting above K_0 is lowered to it; a start below an empty K stops. */
    assert_int_equal(fsa_reach_forward(&in, n, 1e6, K, x, &done, &t), FSA_OK);
    assert_close_abs(x[0], K[0].hi, 0.0);
    assert_int_equal(fsa_reach_forward(&in, 0, 0.0, K, x, &done, &t), FSA_E_ARG);
    assert_int_equal(fsa_reach_forward(&in, n, NAN, K, x, &done, &t), FSA_E_ARG);
}

static void test_forward_closed_form(void **state)
{
    (void)state;
    check_forward(5.0, 3.0, 10.0, 100.0); /* accelerate, cruise, brake */
    check_forward(5.0, 3.0, 20.0, 40.0);  /* V not reached */
    check_forward(2.0, 6.0, 4.0, 20.0);
}

/* ---- The band cut of the backward pass against clipping ------------- */

typedef struct two_points {
    fsa_polygon omega0;
    double lo, hi, ds;
} two_points;

static void two_polygon(const void *ctx, int k, fsa_polygon *out)
{
    const two_points *w = ctx;
    if (k == 0) {
        *out = w->omega0;
    } else {
        assert_int_equal(fsa_polygon_box(out, -50.0, 50.0, w->lo, w->hi), FSA_OK);
    }
}

static double two_s(const void *ctx, int k) { return k * ((const two_points *)ctx)->ds; }

/* A random convex polygon: the box cut by three random half-planes (may
 * come out empty). */
static void random_polygon(fsa_polygon *p, uint64_t *seed)
{
    int i;
    assert_int_equal(fsa_polygon_box(p, -20.0, 20.0, 0.0, 100.0), FSA_OK);
    for (i = 0; i < 3 && p->n > 0; ++i) {
        fsa_halfplane h;
        double th = 6.283185307179586 * test_uniform(seed);
        double u = 40.0 * test_uniform(seed) - 20.0, x = 100.0 * test_uniform(seed);
        /* Through (u, x), normal (cos, 5 sin): the x axis spans 5 times more. */
        assert_int_equal(fsa_halfplane_make(cos(th), 0.2 * sin(th), -(cos(th) * u + 0.2 * sin(th) * x), 0, &h),
                         FSA_OK);
        assert_int_equal(fsa_polygon_clip(p, &h, 1e-9), FSA_OK);
    }
}

/* K_0 of a two-point window is the x-extent of Omega_0 cut by the band
 * lo <= x + 2 ds u <= hi with [lo, hi] = K_1, which fsa_reach_backward
 * cuts without clipping: against the same cut made by two polygon clips,
 * for 4,000 random convex polygons and bands (one in five a single line),
 * both ends to 1e-9 relative, and the same emptiness wherever the band
 * misses or meets the polygon by more than 1e-6. */
static void test_band_cut_matches_clip(void **state)
{
    two_points w;
    fsa_reach_input in;
    fsa_interval K[2];
    uint64_t seed = 777u;
    int trial, both = 0;
    (void)state;
    in.ctx = &w;
    in.polygon = two_polygon;
    in.s = two_s;
    for (trial = 0; trial < 4000; ++trial) {
        fsa_polygon ref;
        fsa_halfplane h;
        int i, first_empty;
        double rlo = INFINITY, rhi = -INFINITY;
        random_polygon(&w.omega0, &seed);
        if (w.omega0.n == 0) {
            continue;
        }
        w.ds = 0.01 + 2.0 * test_uniform(&seed);
        w.lo = 100.0 * test_uniform(&seed);
        w.hi = w.lo + (trial % 5 == 0 ? 0.0 : 30.0 * test_uniform(&seed));
        assert_int_equal(fsa_reach_backward(&in, 2, 1e6, K, &first_empty), FSA_OK);
        /* The reference: Omega_0 clipped by the band's two lines. */
        ref = w.omega0;
        assert_int_equal(fsa_halfplane_make(2.0 * w.ds, 1.0, -w.hi, 0, &h), FSA_OK);
        assert_int_equal(fsa_polygon_clip(&ref, &h, 1e-9), FSA_OK);
        assert_int_equal(fsa_halfplane_make(-2.0 * w.ds, -1.0, w.lo, 0, &h), FSA_OK);
        assert_int_equal(fsa_polygon_clip(&ref, &h, 1e-9), FSA_OK);
        for (i = 0; i < ref.n; ++i) {
            rlo = fmin(rlo, ref.x[i]);
            rhi = fmax(rhi, ref.x[i]);
        }
        if (ref.n > 0 && first_empty < 0) {
            assert_close_rel(K[0].lo, rlo < 0.0 ? 0.0 : rlo, 1e-9, 1.0);
            assert_close_rel(K[0].hi, rhi, 1e-9, 1.0);
            both++;
        } else if ((ref.n > 0) != (first_empty < 0)) {
            /* Only where the band grazes the polygon. */
            double gap = INFINITY;
            for (i = 0; i < w.omega0.n; ++i) {
                double l = w.omega0.x[i] + 2.0 * w.ds * w.omega0.u[i];
                gap = fmin(gap, fmax(w.lo - l, l - w.hi));
            }
            assert_true(fabs(gap) <= 1e-6);
        }
    }
    assert_true(both > 1000); /* 1,625 */
}

/* ---- Governor on a synthetic world ------------------------------------ */

static fsa_governor g;
static float tile_h[256 * 256];

static double w_flat(double x, double y) { (void)x; (void)y; return 0.0; }
static double w_hills(double x, double y)
{
    return 1.2 * exp(-((x - 12) * (x - 12) + (y - 1) * (y - 1)) / 18.0) + 0.15 * sin(0.8 * x) * cos(0.6 * y);
}
/* Flat, then from x = 12 a side slope far too steep to stand on. */
static double w_cliff(double x, double y)
{
    double f = 0.5 * (1.0 + tanh((x - 12.0) / 0.5));
    return f * 1.2 * y;
}

/* Ingest the world over the map cells with x <= x_max (a sensor's reach). */
static void sense(world_fn f, double x_max, int64_t stamp)
{
    world_sense(&g, f, x_max, stamp, tile_h, sizeof tile_h / sizeof tile_h[0]);
}

static fsa_vehicle_state state_at(double x, double y, double psi, double v, double yaw_rate, int64_t t)
{
    fsa_vehicle_state s;
    s.stamp_us = t;
    s.x_m = x;
    s.y_m = y;
    s.psi_rad = psi;
    s.speed_mps = v;
    s.yaw_rate_rps = yaw_rate;
    return s;
}

static void setup(double horizon)
{
    fsa_governor_config c = fsa_governor_config_default();
    c.horizon_m = horizon;
    c.step_m = 0.2;
    c.max_points = 512;
    c.vehicle.v_max_mps = 20.0; /* so that the stopping distances bind */
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
}

static fsa_polygon window_poly(int k)
{
    fsa_polygon p;
    int i;
    p.n = fsa_governor_point(&g, k)->n;
    for (i = 0; i < p.n; ++i) {
        p.u[i] = fsa_governor_point(&g, k)->u[i];
        p.x[i] = fsa_governor_point(&g, k)->x[i];
        p.label[i] = 0;
    }
    return p;
}

static void test_flat_window_end(void **state)
{
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 2.0, 0.0, 1000);
    (void)state;
    setup(5.0);
    sense(w_flat, 1e9, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    /* Stop within the 5 m window at mu_x g0: sqrt(2 D S). */
    assert_close_rel(o.cap_mps, sqrt(2.0 * 0.8 * G0 * 5.0), 1e-6, 1.0);
    assert_int_equal(o.reason, FSA_REASON_HORIZON);
    assert_int_equal(o.flags & FSA_GOV_F_STOP, 0);
    assert_int_equal(o.n_points, 26);
    assert_close_rel(o.sdd_min_mps2, -0.8 * G0, 1e-6, 1.0);
    assert_close_rel(o.sdd_max_mps2, 0.8 * G0, 1e-6, 1.0);
    assert_close_abs(fsa_governor_profile_cap(&g, o.n_points - 1), 0.0, 1e-6);
}

/* Unknown terrain beyond x = 8: the window ends before it and the vehicle
 * can stop within the known part. */
static void test_unknown_truncates(void **state)
{
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 2.0, 0.0, 1000);
    (void)state;
    setup(30.0);
    sense(w_flat, 8.0, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_int_equal(o.reason, FSA_REASON_UNKNOWN_TERRAIN);
    assert_true(o.flags & FSA_GOV_F_TRUNCATED);
    assert_true(o.flags & FSA_GOV_F_UNKNOWN_AHEAD);
    /* The front wheel (0.8 m ahead) and the 4x4 stencil reach 0.2-0.4 m
     * beyond the CG: the window ends 6.6..7.2 m ahead. */
    assert_true(o.window_end_s_m > 6.6 && o.window_end_s_m < 7.2);
    assert_close_rel(o.cap_mps, sqrt(2.0 * 0.8 * G0 * o.window_end_s_m), 1e-6, 1.0);
}

/* Terrain older than its limit ahead truncates the window the same way. */
static void test_stale_truncates(void **state)
{
    fsa_governor_output o;
    int64_t now = 10 * 1000000;
    fsa_vehicle_state s = state_at(0, 0, 0, 2.0, 0.0, now);
    (void)state;
    setup(30.0);
    sense(w_flat, 1e9, now - 5 * 1000000); /* all old ... */
    sense(w_flat, 10.0, now - 100000);      /* ... but x <= 10 fresh */
    assert_int_equal(fsa_governor_update(&g, &s, now, &o), FSA_OK);
    assert_int_equal(o.reason, FSA_REASON_STALE_TERRAIN);
    assert_true(o.flags & FSA_GOV_F_STALE_TERRAIN);
    assert_true(o.window_end_s_m > 7.0 && o.window_end_s_m < 10.0);
    assert_true(o.cap_mps <= sqrt(2.0 * 0.8 * G0 * 10.0));
    /* Everything stale, under the vehicle too: stop. */
    s.stamp_us = now + 4 * 1000000;
    assert_int_equal(fsa_governor_update(&g, &s, now + 4 * 1000000, &o), FSA_OK);
    assert_close_abs(o.cap_mps, 0.0, 0.0);
    assert_true(o.flags & FSA_GOV_F_STOP);
    assert_int_equal(o.reason, FSA_REASON_STALE_TERRAIN);
}

static void drive_profile(int brake);

/* A point whose FSA is empty stops the vehicle before it. */
static void test_empty_fsa_stops(void **state)
{
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 1.0, 0.0, 1000);
    (void)state;
    setup(30.0);
    sense(w_cliff, 1e9, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_int_equal(o.reason, FSA_REASON_EMPTY_FSA);
    assert_true(o.flags & FSA_GOV_F_EMPTY_AHEAD);
    /* tan(side slope) passes mu_y = 0.7 at x = 12.08; the rear wheels are
     * 0.8 m behind the CG. */
    assert_true(o.window_end_s_m < 13.0 && o.window_end_s_m > 11.0);
    /* About what braking at mu_x g0 allows (the banking CG path adds
     * normal load); exactly honourable: */
    assert_true(o.cap_mps <= sqrt(2.0 * 0.8 * G0 * o.window_end_s_m) * 1.05);
    drive_profile(1);
    drive_profile(0);
    /* Standing on it: cap 0. */
    s = state_at(13.0, 0, 0, 0.0, 0.0, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_close_abs(o.cap_mps, 0.0, 0.0);
    assert_true(o.flags & FSA_GOV_F_STOP);
    assert_int_equal(o.reason, FSA_REASON_EMPTY_FSA);
}

/* Honourable: from the cap, braking at the allowed deceleration (or
 * accelerating at the allowed maximum) keeps every point inside its FSA
 * and reaches the end of the window at the terminal speed; the profile
 * never exceeds a DSM ahead. */
static void drive_profile(int brake)
{
    double x = g.K[0].hi;
    int k;
    for (k = 0; k + 1 < g.n; ++k) {
        fsa_polygon om = window_poly(k);
        double ds = fsa_governor_point(&g, k + 1)->s_m - fsa_governor_point(&g, k)->s_m, lo, hi, u;
        assert_true(fsa_reach_accel_range(&om, x, ds, g.K[k + 1], &lo, &hi));
        u = brake ? lo : hi;
        assert_true(fsa_polygon_contains(&om, u, x, 1e-6 * (1.0 + x)));
        x += 2.0 * ds * u;
        x = x < 0.0 ? 0.0 : x;
        assert_true(x <= g.K[k + 1].hi * (1.0 + 1e-9) + 1e-9);
        /* Riding the very top of K, rounding accumulates: project back, as
         * any controller tracking the cap would. */
        x = x > g.K[k + 1].hi ? g.K[k + 1].hi : x;
        assert_true(sqrt(x) <= fsa_governor_point(&g, k + 1)->dsm_mps * (1.0 + 1e-6) + 1e-6);
    }
    assert_true(x <= 1e-6);
}

static void test_cap_honourable(void **state)
{
    fsa_governor_output o;
    double yaw;
    int k, cases = 0;
    (void)state;
    for (yaw = -0.6; yaw <= 0.61; yaw += 0.3) {
        fsa_vehicle_state s = state_at(0, 0, 0.1, 4.0, yaw, 1000);
        setup(25.0);
        sense(w_hills, 1e9, 1000);
        assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
        assert_true(o.n_points > 50);
        assert_true(o.cap_mps > 0.5);
        for (k = 0; k < g.n; ++k) {
            assert_true(fsa_governor_profile_cap(&g, k) <= fsa_governor_point(&g, k)->dsm_mps * (1.0 + 1e-6) + 1e-6);
        }
        assert_true(o.cap_mps <= fsa_governor_point(&g, 0)->dsm_mps * (1.0 + 1e-6));
        drive_profile(1);
        drive_profile(0);
        cases++;
    }
    assert_int_equal(cases, 5);
}

/* Anything the governor cannot vouch for caps the speed to 0 with a reason. */
static void test_unvouched_input(void **state)
{
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 2.0, 0.0, 1000);
    (void)state;
    setup(10.0);
    sense(w_flat, 1e9, 1000);
    s.x_m = NAN;
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_true(o.cap_mps == 0.0 && (o.flags & FSA_GOV_F_STOP) && o.reason == FSA_REASON_INVALID_POSE);
    s = state_at(0, 0, 0, -1.0, 0.0, 1000); /* negative speed */
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_true(o.cap_mps == 0.0 && o.reason == FSA_REASON_INVALID_POSE);
    s = state_at(0, 0, 0, 2.0, 0.0, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000 + 300000, &o), FSA_OK); /* 0.3 s old */
    assert_true(o.cap_mps == 0.0 && (o.flags & FSA_GOV_F_STALE_POSE) && o.reason == FSA_REASON_STALE_POSE);
    s.stamp_us = 1000 + 1000000; /* from the future */
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_true(o.cap_mps == 0.0 && o.reason == FSA_REASON_STALE_POSE);
    s = state_at(500, 0, 0, 2.0, 0.0, 1000); /* off the map */
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_true(o.cap_mps == 0.0 && o.reason == FSA_REASON_UNKNOWN_TERRAIN);
    assert_true(isfinite(o.sdd_min_mps2) && isfinite(o.sdd_max_mps2) && isfinite(o.binding_s_m));
    assert_int_equal(fsa_governor_update(NULL, &s, 1000, &o), FSA_E_ARG);
}

/* Already faster than the cap: flagged, with the strongest deceleration
 * the FSA allows at the current speed. */
static void test_overspeed(void **state)
{
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 9.0, 0.0, 1000);
    (void)state;
    setup(30.0);
    sense(w_flat, 4.0, 1000); /* terrain just appeared: only 4 m known */
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_true(o.cap_mps < 9.0);
    assert_true(o.flags & FSA_GOV_F_OVERSPEED);
    assert_close_rel(o.sdd_min_mps2, -0.8 * G0, 1e-6, 1.0);
    assert_true(o.sdd_max_mps2 <= 0.0);
}

/* Overspeed at the top of a turn's FSA (the closed loop's flat circle,
 * docs/results.md section 9): the exact tricycle on level ground turning on
 * R = 8 m tips about the front-to-outer-rear edge at about 6.26 m/s, where
 * its FSA narrows to one point; braking there moves load onto the single
 * front wheel, accelerating onto the rear pair. At 6.5 m/s, beyond that
 * top, with or without the latency's prediction, the output must not ask
 * for acceleration (that ran the plant from 6.1 to 6.5 m/s and tipped it)
 * nor be a one-point interval off the frame's 0.01 m/s^2 grid (the frame
 * encoder sent it as a STOP: full brakes in the turn), nor full braking. */
static void test_overspeed_apex_turn(void **state)
{
    const double R = 8.0, v = 6.5;
    const int64_t lat[] = {0, 150000};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof lat / sizeof lat[0]; ++i) {
        fsa_governor_config c = fsa_governor_config_default();
        fsa_governor_output o;
        fsa_vehicle_state s = state_at(0, 0, 0, v, v / R, 1000);
        fsa_cap_msg m;
        uint8_t f[8], cnt;
        fsa_capframe_encoding how;
        c.vehicle.model.kind = FSA_MODEL_EXACT3D;
        c.vehicle.model.contacts = FSA_CONTACTS_TRICYCLE;
        c.horizon_m = 12.0;
        c.actuation_latency_us = lat[i];
        assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
        sense(w_flat, 1e9, 1000);
        assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
        print_message("R %.0f m at %.2f m/s, latency %lld us: cap %.3f, sdd [%.4f, %.4f], flags %x\n",
                      R, v, (long long)lat[i], o.cap_mps, o.sdd_min_mps2, o.sdd_max_mps2,
                      (unsigned)o.flags);
        assert_true(o.cap_mps > 5.5 && o.cap_mps < v); /* the tricycle's tip, below the quasi-3D 7.35 */
        assert_true(o.flags & FSA_GOV_F_OVERSPEED);
        assert_true(o.sdd_min_mps2 <= o.sdd_max_mps2 && o.sdd_max_mps2 <= 0.0);
        assert_true(o.sdd_min_mps2 > -0.5 * 0.8 * G0);
        m = fsa_governor_cap_msg(&o);
        how = FSA_CAPFRAME_STOPPED;
        assert_int_equal(fsa_capframe_encode(&m, 0, FSA_CAPFRAME_DEFAULT_DATA_ID, f, &how), FSA_OK);
        assert_true(how != FSA_CAPFRAME_STOPPED);
        assert_int_equal(fsa_capframe_decode(f, FSA_CAPFRAME_DEFAULT_DATA_ID, &m, &cnt), FSA_OK);
        assert_int_equal(m.flags & FSA_GOV_F_STOP, 0);
    }
}

/* Overspeed where the FSA allows no braking: a 40 deg downhill, steeper
 * than the friction angle atan(mu_x), so that even full braking leaves
 * sdd >= g0 (sin 40 - mu_x cos 40) = 0.294 m/s^2 > 0 at every speed (no
 * curvature: the slice does not depend on sd). The vehicle at 12 m/s is
 * above v_max and the cap: the allowed accelerations are that least one at
 * both ends, not an inverted interval (fuzz_lcm found sdd_min 6.2 >
 * sdd_max 0). x_end is large so that the window is not impassable. */
/* 40 deg downhill along +x. */
static double w_downhill_40(double x, double y)
{
    (void)y;
    return -tan(40.0 * M_PI / 180.0) * x;
}

static void test_overspeed_cannot_brake(void **state)
{
    const double th = 40.0 * M_PI / 180.0, lo = G0 * (sin(th) - 0.8 * cos(th));
    fsa_governor_config c = fsa_governor_config_default();
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 12.0, 0.0, 1000);
    (void)state;
    c.horizon_m = 10.0;
    c.step_m = 0.2;
    c.x_end_m2ps2 = 1e4;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
    sense(w_downhill_40, 1e9, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    print_message("downhill 40 deg at 12 m/s: cap %.3f, sdd [%.4f, %.4f], least braking %.4f\n",
                  o.cap_mps, o.sdd_min_mps2, o.sdd_max_mps2, lo);
    assert_true(o.flags & FSA_GOV_F_OVERSPEED);
    assert_true(o.cap_mps < 12.0);
    assert_true(o.sdd_min_mps2 <= o.sdd_max_mps2);
    assert_close_rel(o.sdd_min_mps2, lo, 1e-3, 1.0);
    assert_close_rel(o.sdd_max_mps2, lo, 1e-3, 1.0);
}

/* A planned path is followed, and the window ends with it. */
/* A step 0.5 m high across the path at x = 4, within one 0.25 m cell: on
 * the map its toe is concave with a radius of about 0.13 m, below the
 * wheel's 0.3 m (a lower step, 0.2 m, is a 0.6 m-radius ramp on this grid:
 * no kink). */
static double w_step(double x, double y)
{
    (void)y;
    return 0.25 * (1.0 + tanh((x - 4.0) / 0.02));
}

/* Ball wheels (wheel_radius 0.3 m) on level ground: the cap of point
 * wheels (stop within the window at mu_x g0: sqrt(2 D S)), no kink. */
static void test_wheels_on_flat(void **state)
{
    fsa_governor_config c = fsa_governor_config_default();
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 2.0, 0.0, 1000);
    (void)state;
    c.horizon_m = 5.0;
    c.step_m = 0.2;
    c.vehicle.v_max_mps = 20.0;
    c.vehicle.wheel_radius_m = 0.3;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
    sense(w_flat, 1e9, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_close_rel(o.cap_mps, sqrt(2.0 * 0.8 * G0 * 5.0), 1e-6, 1.0);
    assert_int_equal(o.flags & (FSA_GOV_F_STOP | FSA_GOV_F_KINK), 0);
}

/* Ball wheels before a step higher than a fraction of their radius: the
 * wheel meets the step's edge and the floor at once (a kink of the centre
 * locus), so FSA_GOV_F_KINK; point wheels over the same map do not. */
static void test_wheels_kink_flag(void **state)
{
    fsa_governor_config c = fsa_governor_config_default();
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 1.0, 0.0, 1000);
    int r;
    (void)state;
    for (r = 0; r <= 1; ++r) {
        c.horizon_m = 10.0;
        c.step_m = 0.2;
        c.vehicle.wheel_radius_m = r ? 0.3 : 0.0;
        assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
        sense(w_step, 1e9, 1000);
        assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
        assert_int_equal((o.flags & FSA_GOV_F_KINK) != 0, r);
        assert_true(o.n_points >= 15); /* the window reaches the step's toe */
    }
}

static void test_plan(void **state)
{
    fsa_governor_output o;
    const double plan[6] = {-1.0, 0.0, 3.0, 0.0, 6.0, 0.0};
    fsa_vehicle_state s = state_at(0.0, 0.1, 0, 2.0, 0.0, 1000);
    (void)state;
    setup(30.0);
    sense(w_flat, 1e9, 1000);
    assert_int_equal(fsa_governor_set_plan(&g, plan, 3), FSA_OK);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_true(o.flags & FSA_GOV_F_PLAN);
    assert_int_equal(o.reason, FSA_REASON_PLAN_END);
    assert_close_abs(fsa_governor_point(&g, g.n - 1)->x_m, 6.0, 1e-4);
    assert_close_abs(fsa_governor_point(&g, g.n - 1)->y_m, 0.0, 1e-4);
    assert_close_rel(o.cap_mps, sqrt(2.0 * 0.8 * G0 * fsa_governor_point(&g, g.n - 1)->s_m), 1e-6, 1.0);
    assert_close_abs(fsa_governor_point(&g, 0)->x_m, 0.0, 1e-3);
    assert_int_equal(fsa_governor_set_plan(&g, plan, 0), FSA_OK);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_int_equal(o.flags & FSA_GOV_F_PLAN, 0);
}

/* The local plan spline (plan_spline = FSA_SPLINE_LOCAL): on flat ground
 * along a straight plan the cap is the stop at the plan's end, sqrt(2 mu_x
 * g0 d) (docs/model.md §Closed forms, case 1), as with the natural one; a
 * re-plan that drops the first vertex and appends one keeps the origin of
 * the arc lengths (node j stays at x = -1 + j step) and the nodes on the
 * span it shares; one that would start before the origin starts a new one;
 * a reversal is refused and leaves no plan. */
static void test_plan_local(void **state)
{
    fsa_governor_output o;
    fsa_governor_config c;
    double p1[18], p2[18], p3[22]; /* x = -1, 1 .. 15; 1 .. 17; -3 .. 17 */
    const double rev[6] = {0.0, 0.0, 4.0, 0.0, 2.0, 0.0};
    fsa_vehicle_state s = state_at(0.0, 0.1, 0, 2.0, 0.0, 1000);
    int32_t kept = 0;
    int i;
    (void)state;
    for (i = 0; i < 11; ++i) {
        if (i < 9) {
            p1[2 * i] = -1.0 + 2.0 * i;
            p2[2 * i] = 1.0 + 2.0 * i;
            p1[2 * i + 1] = p2[2 * i + 1] = 0.0;
        }
        p3[2 * i] = -3.0 + 2.0 * i;
        p3[2 * i + 1] = 0.0;
    }
    setup(30.0);
    c = g.cfg;
    c.plan_spline = FSA_SPLINE_LOCAL;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
    sense(w_flat, 1e9, 1000);
    assert_int_equal(fsa_governor_set_plan(&g, p1, 9), FSA_OK);
    assert_int_equal(g.plan.kind, FSA_SPLINE_LOCAL);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_true(o.flags & FSA_GOV_F_PLAN);
    assert_int_equal(o.reason, FSA_REASON_PLAN_END);
    assert_close_abs(fsa_governor_point(&g, g.n - 1)->x_m, 15.0, 1e-5);
    assert_close_abs(fsa_governor_point(&g, 1)->x_m, -1.0 + 0.2 * g.j1, 1e-6); /* float storage */
    assert_close_rel(o.cap_mps, sqrt(2.0 * 0.8 * G0 * fsa_governor_point(&g, g.n - 1)->s_m), 1e-6, 1.0);
#if FSA_GOV_INCREMENTAL
    for (i = 0; i < FSA_GOV_NODES; ++i) {
        kept += g.node[i].j != INT32_MIN;
    }
#endif
    /* Drop -1, append 17: the spans from x = 5 to 11 (new vertices 2 .. 5,
     * whose stencils are central in both plans) are the old ones. */
    assert_int_equal(fsa_governor_set_plan(&g, p2, 9), FSA_OK);
    assert_close_abs(g.plan.knots[0].s0_m, 2.0, 1e-9); /* x = 1 is 2 m past x = -1 */
#if FSA_GOV_INCREMENTAL
    /* nodes at x in [5, 11) but the two at each end of it whose stencils
     * reach out: 26 kept of the 80 or so */
    assert_true(kept > 60 && g.n_replan_dropped < kept - 20 && g.n_replan_dropped > kept - 32);
#endif
    s = state_at(2.0, 0.1, 0, 2.0, 0.0, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_int_equal(o.reason, FSA_REASON_PLAN_END);
    assert_close_abs(fsa_governor_point(&g, 1)->x_m, -1.0 + 0.2 * g.j1, 1e-6); /* float storage */
    assert_close_abs(fsa_governor_point(&g, g.n - 1)->x_m, 17.0, 1e-5);
    assert_close_rel(o.cap_mps, sqrt(2.0 * 0.8 * G0 * fsa_governor_point(&g, g.n - 1)->s_m), 1e-6, 1.0);
#if FSA_GOV_INCREMENTAL
    assert_true(g.n_evaluated < o.n_points - 20); /* the shared spans' nodes were kept */
#endif
    /* Two vertices prepended: the start would be 2 m before the origin. */
    assert_int_equal(fsa_governor_set_plan(&g, p3, 11), FSA_OK);
    assert_true(g.plan.knots[0].s0_m == 0.0);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_close_abs(fsa_governor_point(&g, 1)->x_m, -3.0 + 0.2 * g.j1, 1e-6); /* float storage */
    assert_int_equal(g.n_evaluated, o.n_points);
    /* A reversal: no circle through its vertices, refused, no plan. */
    assert_int_equal(fsa_governor_set_plan(&g, rev, 3), FSA_E_ARG);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    assert_int_equal(o.flags & FSA_GOV_F_PLAN, 0);
}

/* A plan the vehicle has left is dropped (FSA_GOV_PLAN_MAX_OFFSET_M, 1 m,
 * or heading against it): the window is the vehicle's own arc, posed
 * where it is, not the plan's terrain beside it, until a plan is set
 * again. Inside the offset the plan is followed (its end binds). */
static void test_plan_left(void **state)
{
    fsa_governor_output o;
    const double plan[6] = {-1.0, 0.0, 3.0, 0.0, 6.0, 0.0};
    const double off = FSA_GOV_PLAN_MAX_OFFSET_M;
    fsa_vehicle_state near = state_at(0.0, 0.9 * off, 0, 2.0, 0.0, 1000);
    fsa_vehicle_state beside = state_at(0.0, 1.1 * off, 0, 2.0, 0.0, 1000);
    fsa_vehicle_state back = state_at(0.0, 0.1, 3.14159265358979, 2.0, 0.0, 1000);
    (void)state;
    setup(30.0);
    sense(w_flat, 1e9, 1000);
    assert_int_equal(fsa_governor_set_plan(&g, plan, 3), FSA_OK);
    assert_int_equal(fsa_governor_update(&g, &near, 1000, &o), FSA_OK);
    assert_true(o.flags & FSA_GOV_F_PLAN);
    assert_int_equal(o.reason, FSA_REASON_PLAN_END);
    assert_close_abs(fsa_governor_point(&g, g.n - 1)->y_m, 0.0, 1e-4);
    /* 1.1 m beside it: the arc (straight, heading 0) from the vehicle. */
    assert_int_equal(fsa_governor_update(&g, &beside, 1000, &o), FSA_OK);
    assert_int_equal(o.flags & FSA_GOV_F_PLAN, 0);
    assert_true(o.reason != FSA_REASON_PLAN_END && g.n >= 2);
    assert_close_abs(fsa_governor_point(&g, 0)->y_m, 1.1 * off, 1e-6);
    assert_close_abs(fsa_governor_point(&g, g.n - 1)->y_m, 1.1 * off, 1e-6);
    assert_true(fsa_governor_point(&g, g.n - 1)->x_m > 6.0);
    /* Dropped: back on it, still the arc, until the plan comes again. */
    assert_int_equal(fsa_governor_update(&g, &near, 1000, &o), FSA_OK);
    assert_int_equal(o.flags & FSA_GOV_F_PLAN, 0);
    assert_int_equal(fsa_governor_set_plan(&g, plan, 3), FSA_OK);
    assert_int_equal(fsa_governor_update(&g, &near, 1000, &o), FSA_OK);
    assert_true(o.flags & FSA_GOV_F_PLAN);
    /* On it but heading the other way: dropped, the arc runs to -x. */
    assert_int_equal(fsa_governor_update(&g, &back, 1000, &o), FSA_OK);
    assert_int_equal(o.flags & FSA_GOV_F_PLAN, 0);
    assert_true(fsa_governor_point(&g, g.n - 1)->x_m < -6.0);
}

/* Update on flat ground driving a level circle of radius rho (left turn,
 * the current arc from the yaw rate) with the given model; the
 * constant-speed limit v_const of every window point's kept FSA in vc. */
static fsa_governor_output circle_update_tol(fsa_model_kind kind, double rho, double tol,
                                             double *vc_min, double *vc_max)
{
    fsa_governor_config c = fsa_governor_config_default();
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 5.0, 5.0 / rho, 1000);
    int k;
    c.horizon_m = 28.0;
    c.step_m = 0.2;
    c.vehicle.v_max_mps = 20.0;
    c.vehicle.model.kind = kind;
    c.vehicle.model.friction = FSA_X3_CIRCUMSCRIBED; /* the paper's pyramid */
    c.vehicle.model.friction_sides = 4;
#if FSA_GOV_CONDITION
    c.path_curvature_tol_m1 = tol;
#else
    assert_true(tol == 0.0);
#endif
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
    sense(w_flat, 1e9, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    *vc_min = INFINITY;
    *vc_max = 0.0;
    for (k = 0; k < o.n_points; ++k) {
        fsa_polygon p = window_poly(k);
        double lo, hi;
        assert_true(fsa_polygon_x_range_at(&p, 0.0, 1e-9, &lo, &hi));
        *vc_min = fmin(*vc_min, sqrt(hi));
        *vc_max = fmax(*vc_max, sqrt(hi));
    }
    return o;
}

static fsa_governor_output circle_update(fsa_model_kind kind, double rho, double *vc_min,
                                         double *vc_max)
{
    return circle_update_tol(kind, rho, 0.0, vc_min, vc_max);
}

/* The exact model in the governor, on a level 8 m circle: the tricycle
 * tips about the edge from the front wheel to the outer rear wheel, so
 * its constant-speed limit is sqrt(rho g0 a T / (2 h L)) (geometry,
 * tests/test_exact3d.c); the cap stays below it, the binding constraint
 * is the exact model's; the quasi-3D governor on the same circle allows
 * more (the paper's optimism, issue #7). */
static void test_exact_model_circle(void **state)
{
    const double rho = 8.0, a = 0.8, T = 1.2, h = 0.6, L = 1.6;
    double v_tip = sqrt(rho * G0 * a * T / (2.0 * h * L)), lo, hi, lo_q, hi_q;
    fsa_governor_output o, q;
    (void)state;
    o = circle_update(FSA_MODEL_EXACT3D, rho, &lo, &hi);
    print_message("exact3d: cap %.4f m/s, v_const %.4f..%.4f (closed form %.4f), %d points, "
                  "reason %d at %.2f m\n", o.cap_mps, lo, hi, v_tip, (int)o.n_points, (int)o.reason,
                  o.binding_s_m);
    assert_int_equal(o.n_points, 141);
    assert_close_rel(lo, v_tip, 0.01, 1.0);
    assert_close_rel(hi, v_tip, 0.01, 1.0);
    assert_true(o.cap_mps <= hi * (1.0 + 1e-6));
    assert_true(o.cap_mps > 0.9 * v_tip);
    assert_int_equal(o.flags & (FSA_GOV_F_STOP | FSA_GOV_F_INEXACT), 0);
    assert_int_equal(o.reason, FSA_REASON_DSM);
    assert_int_equal(o.binding_plane, FSA_LIMIT_EXACT3D);
    q = circle_update(FSA_MODEL_QUASI3D, rho, &lo_q, &hi_q);
    print_message("quasi3d: cap %.4f m/s, v_const %.4f..%.4f: %.1f %% above the exact model\n",
                  q.cap_mps, lo_q, hi_q, 100.0 * (q.cap_mps / o.cap_mps - 1.0));
    assert_true(lo_q > 1.1 * hi);
    assert_true(q.cap_mps > 1.1 * o.cap_mps);
}

#if FSA_GOV_CONDITION
/* The tracking tolerance (path_curvature_tol; docs/model.md
 * §Tracking tolerance) on an exact map, where the governor otherwise takes no box:
 * on the level 8 m circle every window point's constant-speed limit is
 * that of curvature 1/rho + tol, for the exact tricycle (tip about F-RR)
 * and the quasi-3D model (sliding, mu_y < T/2h); back at tol 0 the
 * window is the one before, bit for bit (the box is off again: nothing of
 * the tolerant run is left in the governor). */
static void test_path_kappa_tol_circle(void **state)
{
    const double rho = 8.0, a = 0.8, T = 1.2, h = 0.6, L = 1.6, mu_y = 0.7, tol = 0.065;
    double lo, hi, lo0, hi0;
    fsa_window_point w0[3];
    fsa_governor_output o;
    int k;
    (void)state;
    o = circle_update_tol(FSA_MODEL_EXACT3D, rho, 0.0, &lo0, &hi0);
    for (k = 0; k < 3; ++k) {
        w0[k] = *fsa_governor_point(&g, 40 * k);
    }
    o = circle_update_tol(FSA_MODEL_EXACT3D, rho, tol, &lo, &hi);
    print_message("exact3d, tol %.3f: cap %.4f, v_const %.4f..%.4f (closed form %.4f; tol 0 "
                  "%.4f..%.4f)\n", tol, o.cap_mps, lo, hi,
                  sqrt((a * T * G0 / (2.0 * L)) / (h * (1.0 / rho + tol))), lo0, hi0);
    assert_close_rel(lo, sqrt((a * T * G0 / (2.0 * L)) / (h * (1.0 / rho + tol))), 0.01, 1.0);
    assert_close_rel(hi, sqrt((a * T * G0 / (2.0 * L)) / (h * (1.0 / rho + tol))), 0.01, 1.0);
    assert_true(o.cap_mps <= hi * (1.0 + 1e-6));
    o = circle_update_tol(FSA_MODEL_QUASI3D, rho, tol, &lo, &hi);
    assert_close_rel(lo, sqrt(mu_y * G0 / (1.0 / rho + tol)), 0.01, 1.0);
    assert_close_rel(hi, sqrt(mu_y * G0 / (1.0 / rho + tol)), 0.01, 1.0);
    o = circle_update_tol(FSA_MODEL_EXACT3D, rho, 0.0, &lo, &hi);
    assert_true(lo == lo0 && hi == hi0);
    for (k = 0; k < 3; ++k) {
        /* the kept fields (vertices past n are not written: not compared) */
        const fsa_window_point *p = fsa_governor_point(&g, 40 * k);
        assert_int_equal(p->n, w0[k].n);
        assert_memory_equal(&p->s_m, &w0[k].s_m, sizeof p->s_m);
        assert_memory_equal(&p->dsm_mps, &w0[k].dsm_mps, sizeof p->dsm_mps);
        assert_memory_equal(p->u, w0[k].u, sizeof p->u[0] * (size_t)p->n);
        assert_memory_equal(p->x, w0[k].x, sizeof p->x[0] * (size_t)p->n);
    }
    /* out of range: refused */
    {
        fsa_governor_config c = fsa_governor_config_default();
        c.path_curvature_tol_m1 = -1e-3;
        assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
        c.path_curvature_tol_m1 = FSA_GOV_MAX_PATH_KAPPA_TOL * 1.01;
        assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
        c.path_curvature_tol_m1 = NAN;
        assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
    }
}
#endif

/* The four-wheel exact model places its front wheels at +-T/2 (exact3d.h):
 * with the terrain unknown for x > 6 m, y > 0.55 m, the left front wheel
 * reaches it when the CG is at 6 - a, while the tricycle's contacts (front
 * on the centre line, rear at -b) are still on known ground. The window
 * ends there for unknown terrain, not for a pose or an empty FSA; the
 * tricycle's window runs on. */
/* Flat, unknown for x > 6 m on the left (y > 0.55 m). */
static double w_unknown_left(double x, double y)
{
    return x > 6.0 && y > 0.55 ? NAN : 0.0;
}

static void test_exact_four_wheels_unknown_terrain(void **state)
{
    const double a = 0.8, x_unknown = 6.0;
    fsa_governor_config c = fsa_governor_config_default();
    fsa_governor_output o;
    fsa_vehicle_state s = state_at(0, 0, 0, 2.0, 0.0, 1000);
    (void)state;
    c.horizon_m = 10.0;
    c.step_m = 0.2;
    c.vehicle.model.kind = FSA_MODEL_EXACT3D;
    c.vehicle.model.contacts = FSA_CONTACTS_FOUR;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
    sense(w_unknown_left, 1e9, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    print_message("four wheels: window ends at s = %.2f m (reason %d), unknown from x = %.2f m\n",
                  o.window_end_s_m, (int)o.reason, x_unknown - a);
    assert_int_equal(o.reason, FSA_REASON_UNKNOWN_TERRAIN);
    assert_true(o.flags & FSA_GOV_F_TRUNCATED);
    assert_true(o.flags & FSA_GOV_F_UNKNOWN_AHEAD);
    /* the last point kept has its wheels within a bicubic stencil (2 cells)
     * of the unknown cells */
    assert_true(o.window_end_s_m < x_unknown - a);
    assert_true(o.window_end_s_m > x_unknown - a - 3.0 * g.map.cell_m - c.step_m);
    assert_true(o.cap_mps > 0.0);
    c.vehicle.model.contacts = FSA_CONTACTS_TRICYCLE;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
    sense(w_unknown_left, 1e9, 1000);
    assert_int_equal(fsa_governor_update(&g, &s, 1000, &o), FSA_OK);
    print_message("tricycle: window ends at s = %.2f m\n", o.window_end_s_m);
    assert_true(o.window_end_s_m > x_unknown - a + 0.5);
}

static void test_config_rejected(void **state)
{
    fsa_governor_config c = fsa_governor_config_default();
    (void)state;
    /* The default is valid in any build, and its map holds its horizon. */
    assert_int_equal(fsa_governor_config_check(&c), FSA_OK);
    assert_true(c.max_points <= FSA_WINDOW_MAX_POINTS && c.map_nx <= FSA_GOV_MAP_DIM);
    assert_close_abs(c.cell_m, 0.25, 0.0);
    if (c.map_nx == 256) {
        assert_true(0.5 * c.map_nx * c.cell_m > c.horizon_m);
    }
    c.map_nx = FSA_GOV_MAP_DIM + 1;
    assert_int_equal(fsa_governor_init(&g, &c, 0, 0), FSA_E_CAPACITY);
    c = fsa_governor_config_default();
    c.max_points = FSA_WINDOW_MAX_POINTS + 1;
    assert_int_equal(fsa_governor_init(&g, &c, 0, 0), FSA_E_ARG);
    c = fsa_governor_config_default();
    c.vehicle.mass_kg = 0;
    assert_int_equal(fsa_governor_init(&g, &c, 0, 0), FSA_E_VEH_MASS);
    c = fsa_governor_config_default();
    c.step_m = NAN;
    assert_int_equal(fsa_governor_init(&g, &c, 0, 0), FSA_E_ARG);
    /* The model choice: the exact model where the build carries it. */
    c = fsa_governor_config_default();
    c.vehicle.model.kind = FSA_MODEL_EXACT3D;
    assert_int_equal(fsa_governor_config_check(&c), FSA_GOV_EXACT3D ? FSA_OK : FSA_E_CAPACITY);
    c.vehicle.model.friction_sides = 2;
    assert_int_equal(fsa_governor_init(&g, &c, 0, 0), FSA_E_VEH_MODEL);
    c = fsa_governor_config_default();
    c.vehicle.model.contacts = FSA_CONTACTS_FOUR; /* quasi-3D is the tricycle's */
    assert_int_equal(fsa_governor_init(&g, &c, 0, 0), FSA_E_VEH_MODEL);
    c = fsa_governor_config_default();
    assert_true(c.actuation_latency_us == 0); /* the library's default: no prediction */
    c.actuation_latency_us = -1;
    assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
    c.actuation_latency_us = FSA_GOV_MAX_LATENCY_US + 1;
    assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
    /* The plan's spline: natural by default, local, nothing else. */
    c = fsa_governor_config_default();
    assert_int_equal(c.plan_spline, FSA_SPLINE_NATURAL);
    c.plan_spline = FSA_SPLINE_LOCAL;
    assert_int_equal(fsa_governor_config_check(&c), FSA_OK);
    c.plan_spline = 2;
    assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
    c.plan_spline = -1;
    assert_int_equal(fsa_governor_init(&g, &c, 0, 0), FSA_E_ARG);
}


/* ---- Actuation latency ------------------------------------------------- */

static void setup_latency(double horizon, int64_t latency_us)
{
    fsa_governor_config c;
    setup(horizon);
    c = g.cfg;
    c.actuation_latency_us = latency_us;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
}

/* Flat and straight: every point's FSA is |sdd| <= mu_x g0 = a at any
 * speed (below v_max), K_k.hi = 2 a (H - s_k). A pose 50 ms old and a
 * latency of 100 ms: the worst case is full acceleration for T = 0.15 s,
 * v = v0 + a T, s = v0 T + a T^2 / 2, and the cap is the least K.hi up to
 * the point ahead of s: 2 a (H - s_{k+1}). */
static void test_latency_closed_form(void **state)
{
    fsa_governor_output o;
    const double a = 0.8 * G0, v0 = 2.0, T = 0.15, H = 5.0, step = 0.2;
    const int64_t now = 1000000;
    fsa_vehicle_state s = state_at(0, 0, 0, v0, 0.0, now - 50000);
    double s_pred = v0 * T + 0.5 * a * T * T, v_pred = v0 + a * T;
    int k_ahead = (int)floor(s_pred / step) + 1;
    (void)state;
    setup_latency(H, 100000);
    sense(w_flat, 1e9, now);
    assert_int_equal(fsa_governor_update(&g, &s, now, &o), FSA_OK);
    printf("predicted s %.12f (closed form %.12f), v %.12f (%.12f)\n", o.predicted_s_m, s_pred,
           o.predicted_speed_mps, v_pred);
    assert_close_rel(o.predicted_s_m, s_pred, 1e-6, 1.0); /* FSA vertices are floats */
    assert_close_rel(o.predicted_speed_mps, v_pred, 1e-6, 1.0);
    assert_close_rel(o.cap_mps, sqrt(2.0 * a * (H - k_ahead * step)), 1e-6, 1.0);
    assert_true(o.cap_mps < sqrt(2.0 * a * H) - 0.1); /* lower than without latency */
    assert_int_equal(o.flags & (FSA_GOV_F_OVERSPEED | FSA_GOV_F_STOP), 0);
    assert_close_rel(o.sdd_min_mps2, -a, 1e-6, 1.0);
    assert_true(o.sdd_max_mps2 <= a * (1.0 + 1e-6));
    /* At 8.5 m/s the pose is inside K_0 (72.25 < 2 a H = 78.5) but 100 ms
     * of full acceleration is not: brake now, as hard as allowed. */
    s = state_at(0, 0, 0, 8.5, 0.0, now);
    assert_int_equal(fsa_governor_update(&g, &s, now, &o), FSA_OK);
    assert_true(o.flags & FSA_GOV_F_OVERSPEED);
    assert_close_rel(o.sdd_min_mps2, -a, 1e-6, 1.0);
    assert_true(o.sdd_max_mps2 <= 0.0);
    setup_latency(H, 0);
    sense(w_flat, 1e9, now);
    assert_int_equal(fsa_governor_update(&g, &s, now, &o), FSA_OK);
    assert_int_equal(o.flags & FSA_GOV_F_OVERSPEED, 0);
    assert_true(o.predicted_s_m == 0.0 && o.predicted_speed_mps == 8.5);
}

/* A latency that takes the vehicle past the known window (1 s at 9 m/s,
 * 5 m known) is overspeed, with the cap of the window's end. */
static void test_latency_past_window(void **state)
{
    fsa_governor_output o;
    const int64_t now = 1000000;
    fsa_vehicle_state s = state_at(0, 0, 0, 9.0, 0.0, now);
    (void)state;
    setup_latency(30.0, 1000000);
    sense(w_flat, 5.0, now);
    assert_int_equal(fsa_governor_update(&g, &s, now, &o), FSA_OK);
    assert_true(o.flags & FSA_GOV_F_OVERSPEED);
    assert_true(o.cap_mps >= 0.0 && o.cap_mps < 1e-6); /* the window's end K is [0, 0] */
    assert_true(isfinite(o.sdd_min_mps2) && o.sdd_min_mps2 < 0.0);
}

/* Closed loop: a point vehicle on the flat with the sensor's reach at 8 m
 * accelerates from rest towards 20 m/s and obeys each output L = 200 ms
 * after it was computed (it tracks the cap with accelerations inside the
 * allowed interval; until its first output arrives it holds still), and
 * holds each for the 20 ms period. With the governor's latency set to L
 * plus that period (governor.h: the latency includes the frame period) it
 * stops at the known window's end (window_end_s_m) within a quarter of the
 * window's 0.2 m step; with latency 0 it overshoots by about v L. */
static double drive_to_edge(int64_t gov_latency_us)
{
    enum { L_TICKS = 10, TICKS = 400 };
    const double dt = 0.02;
    fsa_governor_output q[L_TICKS + 1], o;
    double x = 0.0, v = 0.0, x_max = 0.0, end_s = -1.0;
    int i;
    setup_latency(30.0, gov_latency_us);
    sense(w_flat, 8.0, 0);
    for (i = 0; i < TICKS; ++i) {
        int64_t now = (int64_t)i * 20000;
        fsa_vehicle_state s = state_at(x, 0, 0, v, 0.0, now);
        double u = 0.0;
        sense(w_flat, 8.0, now); /* keep the terrain fresh */
        assert_int_equal(fsa_governor_update(&g, &s, now, &o), FSA_OK);
        if (end_s < 0.0) {
            end_s = o.window_end_s_m;
        }
        q[i % (L_TICKS + 1)] = o;
        if (i >= L_TICKS) {
            const fsa_governor_output *f = &q[(i - L_TICKS) % (L_TICKS + 1)];
            double want = f->cap_mps < 20.0 ? f->cap_mps : 20.0;
            u = (want - v) / dt;
            u = u < f->sdd_min_mps2 ? f->sdd_min_mps2 : (u > f->sdd_max_mps2 ? f->sdd_max_mps2 : u);
            if (f->flags & FSA_GOV_F_STOP) {
                u = -0.8 * G0; /* no interval to keep: full brakes */
            }
        }
        if (v + u * dt < 0.0) { /* stops within the step, and stays */
            x += v * v / (2.0 * -u);
            v = 0.0;
        } else {
            x += v * dt + 0.5 * u * dt * dt;
            v += u * dt;
        }
        x_max = x > x_max ? x : x_max;
        if (getenv("FSA_DEBUG_LOOP")) {
            printf("%d x %.3f v %.3f cap %.3f sdd [%.2f %.2f] fl %x u %.2f\n", i, x, v, o.cap_mps,
                   o.sdd_min_mps2, o.sdd_max_mps2, (unsigned)o.flags, u);
        }
    }
    printf("latency %lld us: window end %.3f m, farthest %.3f m, final speed %.4f m/s\n",
           (long long)gov_latency_us, end_s, x_max, v);
    assert_true(end_s > 5.0);
    assert_true(v < 1e-3); /* stopped */
    return x_max - end_s;
}

static void test_latency_closed_loop(void **state)
{
    double with = drive_to_edge(220000), without = drive_to_edge(0);
    (void)state;
    assert_true(with <= 0.05); /* a quarter of the 0.2 m step: 1.6 cm measured */
    assert_true(without > 0.5);
}

/* ---- Hold-robust FSAs (hold_us, docs/model.md §Hold-robust FSA) ------ */

/* The road bump of docs/results.md §3 (10 cm, 0.5 m cosine) from x = 2 m. */
static double w_road_bump(double x, double y)
{
    (void)y;
    return x >= 2.0 && x <= 2.5 ? 0.05 * (1.0 - cos(2.0 * M_PI * (x - 2.0) / 0.5)) : 0.0;
}

static void setup_hold(int64_t hold_us)
{
    fsa_governor_config c = fsa_governor_config_default();
    c.horizon_m = 5.0;
    c.step_m = 0.05;
    c.cell_m = 0.05;
    c.max_points = 512;
    c.hold_us = hold_us;
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
}

/* Hold each end and the middle of the interval an update allows from the
 * vehicle's own state (sd^2 = v^2, no latency), as a sampled controller
 * does for its tick and its actuator's lag, for T: the vehicle covers
 * v T + u T^2 / 2 (or stops before, at v^2 / 2|u|) and reaches each window
 * point j on the way at sd^2 v^2 + 2 s_j u. Counts the points it reaches
 * outside their own FSA (by more than 1e-6); *checked: the intervals
 * held. Ticks where the vehicle is over its cap (OVERSPEED: nothing it
 * can do is promised) or stops are not held. */
static int held_escapes(double x_veh, double v, double hold_s, int *checked)
{
    fsa_governor_output o;
    fsa_vehicle_state st = state_at(x_veh, 0.0, 0.0, v, 0.0, 1000);
    double us[3];
    int escapes = 0, i, j;
    assert_int_equal(fsa_governor_update(&g, &st, 1000, &o), FSA_OK);
    if (o.flags & (FSA_GOV_F_OVERSPEED | FSA_GOV_F_STOP)) {
        return 0;
    }
    us[0] = o.sdd_min_mps2;
    us[1] = o.sdd_max_mps2;
    us[2] = 0.5 * (o.sdd_min_mps2 + o.sdd_max_mps2);
    for (i = 0; i < 3; ++i) {
        double travel = v * hold_s + 0.5 * us[i] * hold_s * hold_s;
        for (j = 1; j < o.n_points; ++j) {
            double s = fsa_governor_point(&g, j)->s_m, x = v * v + 2.0 * s * us[i];
            fsa_polygon p = window_poly(j);
            if (s > travel || x < 0.0) {
                break; /* not reached within the hold, or stopped before */
            }
            escapes += !fsa_polygon_contains(&p, us[i], x, 1e-6);
        }
    }
    (*checked)++;
    return escapes;
}

/* On the road bump (0.05 m map and window), every speed from 0.5 to 4 m/s
 * at every 5 cm from 0.5 to 2.45 m: without the hold (hold_us 0) some
 * allowed sdd, held 150 ms, reaches points ahead outside their FSA (the
 * foot's strong braking into the crest, the crest's slow top after the
 * approach: docs/results.md 9.12); with hold_us = 150 ms none does. The
 * flat closed form is the same with and without it: braking at mu_x g0
 * to a stop at the window's end holds at every point (sqrt(2 D S)). */
static void test_hold_robust_bump(void **state)
{
    fsa_governor_output o;
    fsa_vehicle_state st = state_at(0, 0, 0, 2.0, 0.0, 1000);
    int checked_off = 0, checked_on = 0, off = 0, on = 0, xi, vi;
    (void)state;
    for (xi = 0; xi < 40; ++xi) {
        for (vi = 0; vi < 8; ++vi) {
            double x = 0.5 + 0.05 * xi, v = 0.5 + 0.5 * vi;
            setup_hold(0);
            sense(w_road_bump, 1e9, 1000);
            off += held_escapes(x, v, 0.15, &checked_off);
            setup_hold(150000);
            sense(w_road_bump, 1e9, 1000);
            on += held_escapes(x, v, 0.15, &checked_on);
        }
    }
    printf("hold-robust on the road bump: held intervals reaching outside an FSA ahead: %d "
           "(of %d updates) without the hold, %d (of %d) with 150 ms\n",
           off, checked_off, on, checked_on);
    assert_true(checked_on > 100 && checked_off > 100);
    assert_true(off > 0);
    assert_int_equal(on, 0);
    /* Flat: the closed form of test_flat_window_end with the hold. */
    setup_hold(150000);
    sense(w_flat, 1e9, 1000);
    assert_int_equal(fsa_governor_update(&g, &st, 1000, &o), FSA_OK);
    printf("flat: cap %.9f (closed form %.9f), sdd [%.6f, %.6f], n %ld end %.4f reason %d\n",
           o.cap_mps, sqrt(2.0 * 0.8 * G0 * 5.0), o.sdd_min_mps2, o.sdd_max_mps2, (long)o.n_points,
           o.window_end_s_m, (int)o.reason);
    assert_close_rel(o.cap_mps, sqrt(2.0 * 0.8 * G0 * 5.0), 1e-6, 1.0);
    assert_close_rel(o.sdd_min_mps2, -0.8 * G0, 1e-6, 1.0);
    assert_close_rel(o.sdd_max_mps2, 0.8 * G0, 1e-6, 1.0);
    /* The key's range. */
    {
        fsa_governor_config c = fsa_governor_config_default();
        c.hold_us = -1;
        assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
        c.hold_us = FSA_GOV_MAX_HOLD_US + 1;
        assert_int_equal(fsa_governor_config_check(&c), FSA_E_ARG);
        c.hold_us = FSA_GOV_MAX_HOLD_US;
        assert_int_equal(fsa_governor_config_check(&c), FSA_OK);
    }
}

/* ---- fsa_spline_nearest: the pruned search = every span refined ------- */

/* The search before the pruning (every span sampled and refined), kept
 * as the reference. */
static double ref_span_nearest(const fsa_spline *sp, int k, double x, double y, double *best_d2)
{
    const fsa_spline_knot *kn = &sp->knots[k];
    double s_lo = kn->s0_m, len = kn->len_m, best_s = s_lo, a, b;
    int i, it;
    *best_d2 = INFINITY;
    for (i = 0; i <= 8; ++i) {
        double s = s_lo + len * i / 8.0, px, py, psi, d2;
        (void)fsa_spline_eval(sp, s, &px, &py, &psi);
        d2 = (px - x) * (px - x) + (py - y) * (py - y);
        if (d2 < *best_d2) {
            *best_d2 = d2;
            best_s = s;
        }
    }
    a = best_s - len / 8.0;
    b = best_s + len / 8.0;
    a = a < s_lo ? s_lo : a;
    b = b > s_lo + len ? s_lo + len : b;
    for (it = 0; it < 40; ++it) {
        double m1 = b - 0.618033988749895 * (b - a), m2 = a + 0.618033988749895 * (b - a);
        double x1, y1, x2, y2, psi;
        (void)fsa_spline_eval(sp, m1, &x1, &y1, &psi);
        (void)fsa_spline_eval(sp, m2, &x2, &y2, &psi);
        if ((x1 - x) * (x1 - x) + (y1 - y) * (y1 - y) < (x2 - x) * (x2 - x) + (y2 - y) * (y2 - y)) {
            b = m2;
        } else {
            a = m1;
        }
    }
    {
        double px, py, psi, s = 0.5 * (a + b);
        (void)fsa_spline_eval(sp, s, &px, &py, &psi);
        if ((px - x) * (px - x) + (py - y) * (py - y) < *best_d2) {
            *best_d2 = (px - x) * (px - x) + (py - y) * (py - y);
            best_s = s;
        }
    }
    return best_s;
}

static double ref_spline_nearest(const fsa_spline *sp, double x_m, double y_m)
{
    double best = 0.0, best_d2 = INFINITY;
    int k;
    if (sp == NULL || sp->n < 2) {
        return 0.0;
    }
    for (k = 0; k < sp->n - 1; ++k) {
        double d2, s = ref_span_nearest(sp, k, x_m, y_m, &d2);
        if (d2 < best_d2) {
            best_d2 = d2;
            best = s;
        }
    }
    return best;
}

/* Random plans (serpentines, hairpins where two spans pass near the same
 * point, U-turns) and points near and far: the pruned search in the
 * spans' own parameter finds a point as near as refining every span in
 * arc length does (the same point but for ties). */
static void test_nearest_matches_full_search(void **state)
{
    uint64_t rng = 0x1234567887654321ull;
    fsa_spline sp;
    fsa_spline_knot knots[64];
    int trial, q;
    long pruned_equal = 0;
    (void)state;
    for (trial = 0; trial < 200; ++trial) {
        double xy[2 * 64];
        int n = 2 + (int)(test_uniform(&rng) * 62.0), i;
        double step = 0.3 + 3.0 * test_uniform(&rng), turn = 0.8 * test_uniform(&rng), psi = 0.0;
        xy[0] = xy[1] = 0.0;
        for (i = 1; i < n; ++i) {
            psi += turn * sin(0.3 * i + trial) + (test_uniform(&rng) - 0.5) * 0.3;
            xy[2 * i] = xy[2 * i - 2] + step * cos(psi);
            xy[2 * i + 1] = xy[2 * i - 1] + step * sin(psi);
        }
        if (fsa_spline_fit(&sp, knots, 64, xy, n) != FSA_OK) {
            continue;
        }
        for (q = 0; q < 50; ++q) {
            int v = (int)(test_uniform(&rng) * n);
            double x = xy[2 * v] + (test_uniform(&rng) - 0.5) * 4.0 * step;
            double y = xy[2 * v + 1] + (test_uniform(&rng) - 0.5) * 4.0 * step;
            double a = fsa_spline_nearest(&sp, x, y), b = ref_spline_nearest(&sp, x, y);
            double xa, ya, xb, yb;
            assert_int_equal(fsa_spline_eval_xy(&sp, a, &xa, &ya), FSA_OK);
            assert_int_equal(fsa_spline_eval_xy(&sp, b, &xb, &yb), FSA_OK);
            /* As near as the full search's point (1e-9 m), and the same
             * point unless two are equally near (a hairpin's two sides). */
            assert_true(hypot(xa - x, ya - y) <= hypot(xb - x, yb - y) + 1e-9);
            pruned_equal += fabs(a - b) <= 1e-6;
        }
    }
    assert_true(pruned_equal > 9900);
}

/* The grid rule of fsa_governor_init: the map's cells lie on the world
 * lattice (multiples of cell_m) wherever the map is centred, so a tile cut
 * on that lattice is taken, and one half a cell off is refused with its own
 * status and changes nothing. */
static void test_map_on_world_lattice(void **state)
{
    fsa_governor_config c = fsa_governor_config_default();
    static const double centres[][2] = {{0.0, 0.0}, {0.1, -0.1}, {1234.567, -89.01}};
    float h[16];
    fsa_tile tile;
    int32_t written, i, k;
    double z;
    (void)state;
    for (i = 0; i < 16; ++i) {
        h[i] = 0.5f;
    }
    for (k = 0; k < 3; ++k) {
        double fi, fj, cx = centres[k][0], cy = centres[k][1];
        assert_int_equal(fsa_governor_init(&g, &c, cx, cy), FSA_OK);
        /* Cell (0,0) on the lattice, and the map's centre within half a
         * cell of the requested one. */
        fi = g.map.x0_m / c.cell_m;
        fj = g.map.y0_m / c.cell_m;
        assert_close_abs(fi, floor(fi + 0.5), 1e-9);
        assert_close_abs(fj, floor(fj + 0.5), 1e-9);
        assert_true(fabs(g.map.x0_m + 0.5 * (c.map_nx - 1) * c.cell_m - cx) <= 0.5 * c.cell_m + 1e-9);
        assert_true(fabs(g.map.y0_m + 0.5 * (c.map_ny - 1) * c.cell_m - cy) <= 0.5 * c.cell_m + 1e-9);
        memset(&tile, 0, sizeof tile);
        tile.nx = 4;
        tile.ny = 4;
        tile.cell_m = c.cell_m;
        tile.x0_m = floor(cx / c.cell_m) * c.cell_m; /* a lattice point near the centre */
        tile.y0_m = floor(cy / c.cell_m) * c.cell_m;
        tile.stamp_us = 1;
        tile.h = h;
        assert_int_equal(fsa_governor_ingest(&g, &tile, &written), FSA_OK);
        assert_int_equal(written, 16);
        assert_int_equal(fsa_terrain_height(&g.map, tile.x0_m + 1.5 * c.cell_m,
                                            tile.y0_m + 1.5 * c.cell_m, &z, NULL, NULL),
                         FSA_OK);
        assert_close_abs(z, 0.5, 1e-6);
        tile.x0_m += 0.5 * c.cell_m;
        assert_int_equal(fsa_governor_ingest(&g, &tile, &written), FSA_E_LATTICE);
        assert_int_equal(written, 0);
        tile.x0_m -= 0.5 * c.cell_m;
        tile.cell_m = 2.0 * c.cell_m;
        assert_int_equal(fsa_governor_ingest(&g, &tile, &written), FSA_E_LATTICE);
    }
    /* Far from the world origin (2e9 cells, beyond the terrain's int32
     * lattice index): still on the lattice; an infinite centre refused. */
    assert_int_equal(fsa_governor_init(&g, &c, 2e9 * c.cell_m, -2e9 * c.cell_m), FSA_OK);
    assert_close_abs(g.map.x0_m / c.cell_m, floor(g.map.x0_m / c.cell_m), 0.0);
    assert_close_abs(g.map.y0_m / c.cell_m, floor(g.map.y0_m / c.cell_m), 0.0);
    assert_int_equal(fsa_governor_init(&g, &c, INFINITY, 0.0), FSA_E_ARG);
}

/* The build check: a caller whose struct size or knobs differ from the
 * library's is refused before the library writes to its struct (the
 * outside program of test_install does it with real other knobs). */
static void test_abi_refused(void **state)
{
    fsa_governor_config c = fsa_governor_config_default();
    static unsigned char fence[64];
    (void)state;
    assert_int_equal(fsa_build_signature(), FSA_BUILD_SIGNATURE);
    assert_int_equal(fsa_build_check(FSA_BUILD_SIGNATURE), FSA_OK);
    assert_int_equal(fsa_build_check(FSA_BUILD_SIGNATURE ^ 1u), FSA_E_ABI);
    /* A struct one byte smaller than the library's, or another signature:
     * nothing written (a 64-byte buffer would not survive a real init). */
    memset(fence, 0xA5, sizeof fence);
    assert_int_equal(fsa_governor_init_abi((fsa_governor *)(void *)fence, sizeof(fsa_governor) - 1,
                                           FSA_BUILD_SIGNATURE, &c, 0.0, 0.0),
                     FSA_E_ABI);
    assert_int_equal(fsa_governor_init_abi((fsa_governor *)(void *)fence, sizeof(fsa_governor),
                                           FSA_BUILD_SIGNATURE + 1u, &c, 0.0, 0.0),
                     FSA_E_ABI);
    assert_int_equal(fence[0], 0xA5);
    assert_int_equal(fence[63], 0xA5);
    assert_int_equal(fsa_terrain_init_abi(&g.map, sizeof(fsa_cell) + 1, FSA_BUILD_SIGNATURE,
                                          g.cells, 16, 4, 4, 1.0, 0.0, 0.0),
                     FSA_E_ABI);
    assert_string_equal(fsa_status_str(FSA_E_ABI),
                        "caller built with other FSA_* sizes than the library (config.h)");
    /* The macro passes the caller's own size and signature: accepted. */
    assert_int_equal(fsa_governor_init(&g, &c, 0.0, 0.0), FSA_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_form_cap),   cmocka_unit_test(test_flat_window_end),
        cmocka_unit_test(test_nearest_matches_full_search),
        cmocka_unit_test(test_band_cut_matches_clip),
        cmocka_unit_test(test_unknown_truncates), cmocka_unit_test(test_stale_truncates),
        cmocka_unit_test(test_empty_fsa_stops),   cmocka_unit_test(test_cap_honourable),
        cmocka_unit_test(test_unvouched_input),   cmocka_unit_test(test_overspeed),
        cmocka_unit_test(test_plan),
        cmocka_unit_test(test_plan_left),              cmocka_unit_test(test_exact_model_circle),
#if FSA_GOV_CONDITION
        cmocka_unit_test(test_path_kappa_tol_circle),
#endif
        cmocka_unit_test(test_wheels_on_flat),    cmocka_unit_test(test_wheels_kink_flag),
        cmocka_unit_test(test_exact_four_wheels_unknown_terrain),
        cmocka_unit_test(test_overspeed_cannot_brake),
        cmocka_unit_test(test_overspeed_apex_turn),
        cmocka_unit_test(test_config_rejected),
        cmocka_unit_test(test_plan_local),
        cmocka_unit_test(test_latency_closed_form),
        cmocka_unit_test(test_forward_closed_form),
        cmocka_unit_test(test_latency_past_window),
        cmocka_unit_test(test_latency_closed_loop),
        cmocka_unit_test(test_hold_robust_bump),
        cmocka_unit_test(test_map_on_world_lattice), cmocka_unit_test(test_abi_refused),
    };
    return cmocka_run_group_tests_name("governor", tests, NULL, NULL);
}
