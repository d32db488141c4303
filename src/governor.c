/* The onboard speed governor (see fsa/governor.h; docs/model.md
 * §Governor). */
#include "fsa/governor.h"
#include "fsa/internal/window.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* Pose solve tolerance, m: far below the map's own accuracy (cells are
 * stored to 1 mm in the int16 build). */
#define POSE_TOL_M 1e-6
/* A state stamped later than now by more than this is from the future. */
#define FUTURE_TOL_US 50000

/* Defaults of governor.h, clamped to this build's bounds so that the
 * default configuration is valid in any build. */
#define DEFAULT_POINTS 256
#define DEFAULT_MAP_CELLS 256

fsa_governor_config fsa_governor_config_default(void)
{
    fsa_governor_config c;
    c.vehicle = fsa_vehicle_default();
    c.options = fsa_options_default();
    c.step_m = 0.25;
    c.horizon_m = 30.0;
    c.max_points = DEFAULT_POINTS < FSA_WINDOW_MAX_POINTS ? DEFAULT_POINTS : FSA_WINDOW_MAX_POINTS;
    c.x_end_m2ps2 = 0.0;
    c.pose_max_age_us = 200000;
    c.terrain_max_age_us = 2000000;
    /* The branches differ in the small build (FSA_GOV_MAP_DIM 128). */
    c.map_nx = DEFAULT_MAP_CELLS < FSA_GOV_MAP_DIM ? DEFAULT_MAP_CELLS : FSA_GOV_MAP_DIM; // NOLINT(bugprone-branch-clone)
    c.map_ny = c.map_nx;
    c.cell_m = 0.25;
    c.actuation_latency_us = 0;
    return c;
}

fsa_status fsa_governor_config_check(const fsa_governor_config *c)
{
    fsa_status st;
    if (c == NULL) {
        return FSA_E_ARG;
    }
    st = fsa_vehicle_validate(&c->vehicle);
    if (st != FSA_OK) {
        return st;
    }
    if (!(c->step_m > 0.0) || !isfinite(c->step_m) || !(c->horizon_m >= 2.0 * c->step_m) ||
        !isfinite(c->horizon_m) || c->max_points < 3 || c->max_points > FSA_WINDOW_MAX_POINTS ||
        !(c->x_end_m2ps2 >= 0.0) || !isfinite(c->x_end_m2ps2) || c->pose_max_age_us <= 0 ||
        c->terrain_max_age_us <= 0 || c->actuation_latency_us < 0 ||
        c->actuation_latency_us > FSA_GOV_MAX_LATENCY_US || !(c->options.sdd_box_mps2 > 0.0) ||
        !(c->options.sdd_box_mps2 <= FSA_SDD_BOX_MAX)) {
        return FSA_E_ARG;
    }
    if (c->map_nx > FSA_GOV_MAP_DIM || c->map_ny > FSA_GOV_MAP_DIM ||
        (c->vehicle.model.kind == FSA_MODEL_EXACT3D && !FSA_GOV_EXACT3D)) {
        return FSA_E_CAPACITY;
    }
    if (c->map_nx < 4 || c->map_ny < 4 || !(c->cell_m > 0.0) || !isfinite(c->cell_m)) {
        return FSA_E_ARG;
    }
    return FSA_OK;
}

/* The world lattice point (a multiple of cell_m) nearest the first cell of
 * n cells centred on c, m (the grid rule of fsa_governor_init). Exact in
 * double wherever a map can be (an overflow to infinity is refused by
 * fsa_terrain_init). */
static double lattice_origin(double c, int32_t n, double cell_m)
{
    return floor((c - 0.5 * (n - 1) * cell_m) / cell_m + 0.5) * cell_m;
}

fsa_status fsa_governor_init_abi(fsa_governor *g, size_t size, uint32_t signature,
                                 const fsa_governor_config *cfg, double x0_m, double y0_m)
{
    fsa_status st;
    double ox, oy;
    if (size != sizeof(fsa_governor) || fsa_build_check(signature) != FSA_OK) {
        return FSA_E_ABI; /* g is not this library's struct: do not touch it */
    }
    if (g == NULL || cfg == NULL || !isfinite(x0_m) || !isfinite(y0_m)) {
        return FSA_E_ARG;
    }
    st = fsa_governor_config_check(cfg);
    if (st != FSA_OK) {
        return st;
    }
    ox = lattice_origin(x0_m, cfg->map_nx, cfg->cell_m);
    oy = lattice_origin(y0_m, cfg->map_ny, cfg->cell_m);
    g->cfg = *cfg;
    st = fsa_terrain_init(&g->map, g->cells, FSA_GOV_MAP_DIM * FSA_GOV_MAP_DIM, cfg->map_nx,
                          cfg->map_ny, cfg->cell_m, ox, oy);
    if (st == FSA_OK) {
        st = fsa_terrain_attach_stamps(&g->map, g->blocks,
                                       (int32_t)(sizeof g->blocks / sizeof g->blocks[0]));
    }
    g->has_plan = 0;
    g->n = 0;
    return st;
}

fsa_status fsa_governor_ingest(fsa_governor *g, const fsa_tile *tile, int32_t *written)
{
    if (g == NULL) {
        return FSA_E_ARG;
    }
    return fsa_terrain_ingest(&g->map, tile, written);
}

fsa_status fsa_governor_set_plan(fsa_governor *g, const double *xy, int n)
{
    fsa_status st;
    if (g == NULL) {
        return FSA_E_ARG;
    }
    g->has_plan = 0;
    if (n == 0) {
        return FSA_OK;
    }
    st = fsa_spline_fit(&g->plan, g->knots, FSA_GOV_PLAN_MAX_VERTICES, xy, n);
    g->has_plan = st == FSA_OK;
    return st;
}

double fsa_governor_profile_cap(const fsa_governor *g, int k)
{
    if (g == NULL || k < 0 || k >= g->n || !(g->K[k].hi >= g->K[k].lo)) {
        return 0.0;
    }
    return sqrt(g->K[k].hi > 0.0 ? g->K[k].hi : 0.0);
}

/* now - stamp > max_age (max_age >= 0), without the overflow of the
 * subtraction for stamps far from now (any int64 may arrive, and
 * FSA_STAMP_NEVER is INT64_MIN). */
static int older_than(int64_t now, int64_t stamp, int64_t max_age)
{
    return stamp < now && (uint64_t)now - (uint64_t)stamp > (uint64_t)max_age;
}

/* ---- Output helpers ---------------------------------------------------- */

static void stop(fsa_governor_output *out, fsa_reason why, uint32_t flags, double at_s)
{
    out->cap_mps = 0.0;
    out->sdd_min_mps2 = 0.0;
    out->sdd_max_mps2 = 0.0;
    out->binding_s_m = at_s;
    out->binding_plane = FSA_LIMIT_NONE;
    out->reason = why;
    out->flags |= FSA_GOV_F_STOP | flags;
}

/* The reason for a status of the core inside the update. In the pose
 * stage (track point, pose solve, terrain ages, differences) the solve's
 * failures are POSE_SOLVE; in the evaluation stage the exact model's step
 * limit is MODEL and degenerate planes or contacts an empty FSA (as in
 * fsa_eval_point). Unknown terrain is that in both; a bound of the build
 * too small is CAPACITY; anything else (FSA_E_ARG: no input should cause
 * it) is INTERNAL, never passed off as terrain. */
static fsa_reason reason_of(fsa_status st, int eval_stage)
{
    switch (st) {
    case FSA_OK: return FSA_REASON_NONE;
    case FSA_E_UNKNOWN_TERRAIN: return FSA_REASON_UNKNOWN_TERRAIN;
    case FSA_E_NO_CONVERGENCE: return eval_stage ? FSA_REASON_MODEL : FSA_REASON_POSE_SOLVE;
    case FSA_E_DEGENERATE: return eval_stage ? FSA_REASON_EMPTY_FSA : FSA_REASON_POSE_SOLVE;
    case FSA_E_NO_NEIGHBOUR: return FSA_REASON_POSE_SOLVE;
    case FSA_E_CAPACITY: return FSA_REASON_CAPACITY;
    default: return FSA_REASON_INTERNAL;
    }
}

static uint32_t flag_of(fsa_reason r)
{
    switch (r) {
    case FSA_REASON_UNKNOWN_TERRAIN: return FSA_GOV_F_UNKNOWN_AHEAD;
    case FSA_REASON_STALE_TERRAIN: return FSA_GOV_F_STALE_TERRAIN;
    case FSA_REASON_EMPTY_FSA:
    case FSA_REASON_IMPASSABLE: return FSA_GOV_F_EMPTY_AHEAD;
    default: return 0u;
    }
}

/* ---- The window sweep -------------------------------------------------- */

/* Streaming state: the last four points' geometry (ring buffer). */
typedef struct sweep {
    fsa_governor *g;
    int64_t now_us;
    fsa_track track;
    fsa_path_point ring[4];
    fsa_terrain_memo memo[FSA_WHEELS]; /* each wheel's terrain reads (the map is fixed during a sweep) */
    int n_posed;          /* points with a valid pose */
    fsa_reason end_reason;/* why posing stopped (HORIZON if it did not) */
    int n_eval;           /* points evaluated into g->win */
    uint32_t flags;
} sweep;

/* The start of point k's pose solve: the contact plane extrapolated from
 * the up to three points before it (into k's own slot, free until solved:
 * the ring holds four), level ground at k = 0. */
static const fsa_pose *pose_guess(sweep *w, int k)
{
    const fsa_pose *prev[3];
    int n = k < 3 ? k : 3, i;
    if (n == 0) {
        return NULL;
    }
    for (i = 0; i < n; ++i) {
        prev[i] = &w->ring[(k - n + i) % 4].pose;
    }
    fsa_pose_extrapolate(prev, n, &w->ring[k % 4].pose);
    return &w->ring[k % 4].pose;
}

/* Pose of window point k into the ring; the reason it fails, or NONE. */
static fsa_reason pose_point(sweep *w, int k)
{
    fsa_path_point *p = &w->ring[k % 4];
    const fsa_pose *guess = pose_guess(w, k);
    double dist;
    int c;
    fsa_status st = fsa_track_point(&w->track, k, &p->x_m, &p->y_m, &p->psi_rad, &dist);
    if (st == FSA_OK) {
        st = fsa_pose_solve_memo(&w->g->map, w->memo, &w->g->cfg.vehicle, p->x_m, p->y_m,
                                 p->psi_rad, POSE_TOL_M, guess, &p->pose);
    }
    p->status = st;
    if (st != FSA_OK) {
        return reason_of(st, 0);
    }
    for (c = 0; c < FSA_WHEELS; ++c) {
        int64_t stamp;
        st = fsa_terrain_oldest_memo(&w->g->map, &w->memo[c], p->pose.contact[c].x,
                                     p->pose.contact[c].y, &stamp);
        if (st != FSA_OK) {
            p->status = st;
            return reason_of(st, 0);
        }
        if (older_than(w->now_us, stamp, w->g->cfg.terrain_max_age_us)) {
            p->status = FSA_E_UNKNOWN_TERRAIN; /* too old to count as known */
            return FSA_REASON_STALE_TERRAIN;
        }
    }
    p->s_m = k == 0 ? 0.0
                    : w->ring[(k - 1) % 4].s_m +
                          fsa_v3_norm(fsa_v3_sub(p->pose.c, w->ring[(k - 1) % 4].pose.c));
    return FSA_REASON_NONE;
}

/* Keep the point's total FSA, reduced in place to FSA_GOV_POLY_VERTS. The
 * DSM is the unreduced FSA's (the reduction is an inner approximation). */
static void keep_point(sweep *w, int k, const fsa_path_point *p, fsa_polygon *q, int dsm_plane)
{
    fsa_window_point *wp = &w->g->win[k];
    double top = fsa_polygon_max_x(q, NULL, NULL);
    int i;
    if (q->n > FSA_GOV_POLY_VERTS) {
        fsa_polygon_reduce(q, FSA_GOV_POLY_VERTS);
        w->flags |= FSA_GOV_F_REDUCED;
    }
    wp->s_m = p->s_m;
    wp->x_m = (float)p->x_m;
    wp->y_m = (float)p->y_m;
    wp->dsm_mps = (float)(top > 0.0 ? sqrt(top) : 0.0);
    wp->dsm_plane = (int8_t)dsm_plane;
    wp->n = (int8_t)q->n;
    for (i = 0; i < q->n; ++i) {
        wp->u[i] = (float)q->u[i];
        wp->x[i] = (float)q->x[i];
    }
}

/* The total FSA of point p under the vehicle's model. A build without the
 * exact model (the config check refuses EXACT3D there) calls the quasi-3D
 * evaluation directly, so that neither the exact model's code nor its
 * stack is on its call graph (the small build's 64 KiB, make cross). */
static fsa_status eval_total(fsa_governor *g, const fsa_path_point *p, fsa_polygon *total,
                             int *dsm_plane, int *exact)
{
#if FSA_GOV_EXACT3D
    return fsa_model_eval_total(&g->cfg.vehicle, p, &g->map, &g->cfg.options, &g->x3, total,
                                dsm_plane, exact);
#else
    *exact = 1;
    return fsa_eval_point_total(&g->cfg.vehicle, p, &g->cfg.options, total, dsm_plane);
#endif
}

/* Differentiate and evaluate window point k from the stencil (a, b, c):
 * the total FSA alone under the vehicle's model (fsa_model_eval_total),
 * the only part the governor uses. Returns 0 when its FSA is empty or
 * unknown (the window ends before it). */
static int eval_point(sweep *w, int k, int a, int b, int c)
{
    fsa_path_point *p = &w->ring[k % 4];
    fsa_polygon total;
    int dsm_plane, exact;
    fsa_status st;
    st = fsa_path_differentiate_at(&w->ring[a % 4], &w->ring[b % 4], &w->ring[c % 4], p);
    if (st != FSA_OK) {
        w->end_reason = reason_of(st, 0);
        return 0;
    }
    p->status = FSA_OK;
    st = eval_total(w->g, p, &total, &dsm_plane, &exact);
    if (st != FSA_OK || total.n == 0) {
        w->end_reason = st != FSA_OK ? reason_of(st, 1) : FSA_REASON_EMPTY_FSA;
        return 0;
    }
    if (!exact) {
        w->flags |= FSA_GOV_F_INEXACT; /* inner polygon: inside the FSA */
    }
    keep_point(w, k, p, &total, dsm_plane);
    w->n_eval = k + 1;
    return 1;
}

/* Pose every point up to the first failure, evaluating each as soon as its
 * stencil is complete; stops at the first empty FSA. */
static void run_sweep(sweep *w)
{
    int k, n = w->track.n;
    w->end_reason = FSA_REASON_NONE;
    w->n_eval = 0;
    for (k = 0; k < n; ++k) {
        fsa_reason why = pose_point(w, k);
        if (why != FSA_REASON_NONE) {
            w->end_reason = why;
            break;
        }
        w->n_posed = k + 1;
        if (k == 2 && !eval_point(w, 0, 0, 1, 2)) {
            return;
        }
        if (k >= 2 && !eval_point(w, k - 1, k - 2, k - 1, k)) {
            return;
        }
    }
    /* The last posed point, one-sided. */
    if (w->n_posed >= 3) {
        int e = w->n_posed - 1;
        (void)eval_point(w, e, e - 2, e - 1, e);
    }
}

/* ---- The backward pass and the cap ------------------------------------- */

static void window_polygon(const void *ctx, int k, fsa_polygon *out)
{
    const fsa_window_point *wp = &((const fsa_governor *)ctx)->win[k];
    int i;
    out->n = wp->n;
    for (i = 0; i < wp->n; ++i) {
        out->u[i] = wp->u[i];
        out->x[i] = wp->x[i];
        out->label[i] = FSA_LABEL_BOX;
    }
}

static double window_s(const void *ctx, int k)
{
    return ((const fsa_governor *)ctx)->win[k].s_m;
}

/* Backward pass over g->win[0..n-1] into g->K; returns the points kept
 * (an impassable point ends the window before it). */
static int backward(fsa_governor *g, int n, double x_end, int *impassable)
{
    fsa_reach_input in;
    int kept = 0;
    in.ctx = g;
    in.polygon = window_polygon;
    in.s = window_s;
    *impassable = 0;
    if (n < 1 || fsa_reach_profile(&in, n, x_end, g->K, &kept) != FSA_OK) {
        return 0;
    }
    *impassable = kept < n;
    return kept;
}

/* The sd^2 at which point k's own FSA binds the cap profile: its top
 * (the DSM^2, top) or, if lower, its highest sd^2 at sdd = 0 (the
 * constant-speed limit): a profile that reaches either is held there by the
 * point itself, not by what lies beyond. On a curve of constant curvature
 * the profile runs along the constant-speed limit, below a top reached only
 * while braking or accelerating. */
static double limit_x(const fsa_governor *g, int k, double top)
{
    fsa_polygon p;
    double lo, hi;
    window_polygon(g, k, &p);
    return fsa_polygon_x_range_at(&p, 0.0, 1e-9, &lo, &hi) && hi < top ? hi : top;
}

/* Walk forward while each K_k is held below the limits of the point's own
 * FSA (limit_x) by the need to reach K_k+1: the first point whose own FSA
 * binds is the binding constraint; if none, the window's end binds. */
static void binding(const fsa_governor *g, int n, fsa_reason end_reason, fsa_governor_output *out)
{
    int k;
    double v2 = g->cfg.vehicle.v_max_mps * g->cfg.vehicle.v_max_mps;
    for (k = 0; k < n; ++k) {
        double top = (double)g->win[k].dsm_mps * (double)g->win[k].dsm_mps;
        if (g->K[k].hi >= limit_x(g, k, top) * (1.0 - 1e-5) - 1e-9) {
            out->binding_s_m = g->win[k].s_m;
            out->binding_plane = g->win[k].dsm_plane;
            out->reason = top >= v2 * (1.0 - 1e-6) ? FSA_REASON_NONE : FSA_REASON_DSM;
            return;
        }
    }
    out->binding_s_m = out->window_end_s_m;
    out->binding_plane = FSA_LIMIT_NONE;
    out->reason = end_reason;
}

/* The accelerations allowed at window point k with sd^2 x0, ds before
 * point k + 1 (now: k = 0, x0 = v^2, the whole first segment), and the
 * overspeed case (forced by over: the state left a K on its way there). */
static void accel_at(const fsa_governor *g, int n, int k, double x0, double ds, int over,
                     fsa_governor_output *out)
{
    fsa_polygon om;
    fsa_interval next;
    double lo, hi, top;
    window_polygon(g, k, &om);
    next = g->K[k + 1 < n ? k + 1 : k];
    if (!over && x0 <= g->K[k].hi && n > 1 &&
        fsa_reach_accel_range(&om, x0, ds, next, &lo, &hi)) {
        out->sdd_min_mps2 = lo;
        out->sdd_max_mps2 = hi;
        return;
    }
    /* Faster than the cap (or no room): brake as hard as the FSA allows at
     * the current speed, or at its top if the speed is beyond it; never
     * accelerate more than needed. Where the FSA allows no braking at all
     * (its whole slice is sdd > 0: a downhill steeper than the friction
     * angle, found by fuzz_lcm) the least acceleration it allows is both
     * ends: an inverted interval would promise nothing. */
    out->flags |= FSA_GOV_F_OVERSPEED;
    top = fsa_polygon_max_x(&om, NULL, NULL);
    if (!fsa_polygon_u_range_at(&om, x0 < top ? x0 : top, 1e-9 * (1.0 + x0), &lo, &hi)) {
        lo = hi = 0.0;
    }
    out->sdd_min_mps2 = lo;
    out->sdd_max_mps2 = hi < 0.0 ? hi : (lo > 0.0 ? lo : 0.0);
}

/* ---- Actuation latency (governor.h, fsa_governor_update) --------------- */

/* The worst state at the time the vehicle obeys. */
typedef struct predicted {
    int k;         /* last window point at or behind it */
    double s_m;    /* its arc length, m */
    double x;      /* its sd^2 */
    double cap2;   /* least K_j.hi over the points j <= k + 1 */
    int over;      /* 1: a point passed with sd^2 above K_j.hi, or past the window */
} predicted;

/* The largest sdd point k's FSA allows at sd^2 x (at its top beyond it; the
 * outer box bound if the slice is empty): the worst a vehicle that has not
 * reacted yet can do there. *top_x gets the FSA's top: an admissible
 * motion does not accelerate past it. */
static double worst_sdd(const fsa_governor *g, int k, double x, double *top_x)
{
    fsa_polygon p;
    double lo, hi, top;
    window_polygon(g, k, &p);
    top = fsa_polygon_max_x(&p, NULL, NULL);
    *top_x = top;
    if (!fsa_polygon_u_range_at(&p, x < top ? x : top, 1e-9 * (1.0 + x), &lo, &hi)) {
        return g->cfg.options.sdd_box_mps2;
    }
    return hi;
}

static void take_point(const fsa_governor *g, int j, predicted *p)
{
    p->cap2 = g->K[j].hi < p->cap2 ? g->K[j].hi : p->cap2;
}

/* Advance (s, sd^2) from point 0 for t_s seconds with the worst sdd of each
 * segment's first point, held over the segment (constant u: the segment
 * takes 2 ds / (v_k + v_k+1)). Bounded by the window's n points. */
static void predict(const fsa_governor *g, int n, double v0, double t_s, predicted *p)
{
    double x = v0 * v0, t = t_s;
    int k = 0;
    p->cap2 = g->K[0].hi;
    p->over = x > g->K[0].hi;
    p->s_m = 0.0;
    while (t > 0.0 && k < n - 1) {
        double top, ds = g->win[k + 1].s_m - g->win[k].s_m, u = worst_sdd(g, k, x, &top);
        double v = sqrt(x), x1 = x + 2.0 * ds * u;
        if (x <= top && x1 > top) { /* inside its FSA it stops accelerating at the top */
            x1 = top;
            u = (x1 - x) / (2.0 * ds);
        }
        double dt = x1 > 0.0 ? 2.0 * ds / (v + sqrt(x1)) : INFINITY; /* else stops within */
        if (dt > t) {
            double vt = v + u * t, w;
            if (vt < 0.0) { /* u < 0: stopped at t = v / -u, and stays */
                t = -v / u;
                vt = 0.0;
            }
            p->s_m += v * t + 0.5 * u * t * t;
            x = vt * vt;
            take_point(g, k + 1, p);
            /* Against K.hi interpolated between the two points. */
            w = (p->s_m - g->win[k].s_m) / ds;
            p->over |= x > (1.0 - w) * g->K[k].hi + w * g->K[k + 1].hi;
            t = 0.0;
            break;
        }
        t -= dt;
        x = x1;
        ++k;
        p->s_m = g->win[k].s_m;
        take_point(g, k, p);
        p->over |= x > g->K[k].hi;
    }
    /* Still moving at the window's end: beyond what is vouched for. */
    p->over |= t > 0.0 && x > 0.0;
    p->k = k;
    p->x = x;
}

/* The cap and accelerations for the predicted state (latency > 0). */
static void latency_output(const fsa_governor *g, int n, const fsa_vehicle_state *st,
                           int64_t now_us, fsa_governor_output *out)
{
    predicted p;
    /* |now - stamp| is bounded by the age checks, so no overflow. */
    double t = ((double)(now_us - st->stamp_us) + (double)g->cfg.actuation_latency_us) * 1e-6;
    double ds;
    predict(g, n, st->speed_mps, t > 0.0 ? t : 0.0, &p);
    out->cap_mps = sqrt(p.cap2 > 0.0 ? p.cap2 : 0.0);
    if (out->cap_mps > g->cfg.vehicle.v_max_mps) {
        out->cap_mps = g->cfg.vehicle.v_max_mps;
    }
    out->predicted_s_m = p.s_m;
    out->predicted_speed_mps = sqrt(p.x);
    ds = p.k + 1 < n ? g->win[p.k + 1].s_m - p.s_m : 0.0;
    if (!(ds > 1e-9)) {
        ds = p.k + 1 < n ? g->win[p.k + 1].s_m - g->win[p.k].s_m : 1.0;
    }
    accel_at(g, n, p.k, p.x, ds, p.over, out);
}

static int state_valid(const fsa_vehicle_state *st)
{
    return isfinite(st->x_m) && isfinite(st->y_m) && isfinite(st->psi_rad) &&
           isfinite(st->speed_mps) && isfinite(st->yaw_rate_rps) && st->speed_mps >= 0.0;
}

/* What the sweep leaves for the rest of the update: a few numbers, so the
 * sweep's ring of path points is out of scope (its stack reused) by the
 * time the backward pass and the polygon of accel_at need theirs. */
typedef struct sweep_result {
    int n_track;          /* window points asked */
    int n_eval;           /* points evaluated into g->win */
    fsa_reason end_reason;/* why the window ends (HORIZON if it does not) */
    uint32_t flags;
} sweep_result;

/* Pose and evaluate the window of state st; 0 if no track can be made. */
static int sweep_window(fsa_governor *g, const fsa_vehicle_state *st, int64_t now_us,
                        sweep_result *res)
{
    sweep w;
    int c;
    w.g = g;
    w.now_us = now_us;
    w.flags = g->has_plan ? FSA_GOV_F_PLAN : 0u;
    w.n_posed = 0;
    for (c = 0; c < FSA_WHEELS; ++c) {
        fsa_terrain_memo_reset(&w.memo[c]);
    }
    if (fsa_track_init(&w.track, st, g->has_plan ? &g->plan : NULL, g->cfg.step_m,
                       g->cfg.horizon_m, g->cfg.max_points) != FSA_OK) {
        return 0;
    }
    run_sweep(&w);
    if (w.end_reason == FSA_REASON_NONE) {
        w.end_reason = g->has_plan && w.track.n < g->cfg.max_points &&
                               (double)(w.track.n - 1) * g->cfg.step_m < g->cfg.horizon_m - 1e-9
                           ? FSA_REASON_PLAN_END : FSA_REASON_HORIZON;
    }
    res->n_track = w.track.n;
    res->n_eval = w.n_eval;
    res->end_reason = w.end_reason;
    res->flags = w.flags;
    return 1;
}

fsa_status fsa_governor_update(fsa_governor *g, const fsa_vehicle_state *st, int64_t now_us,
                               fsa_governor_output *out)
{
    sweep_result w;
    int n, impassable, full;
    if (g == NULL || st == NULL || out == NULL) {
        return FSA_E_ARG;
    }
    memset(out, 0, sizeof *out);
    out->binding_plane = FSA_LIMIT_NONE;
    g->n = 0;
    if (!state_valid(st)) {
        stop(out, FSA_REASON_INVALID_POSE, 0u, 0.0);
        return FSA_OK;
    }
    if (older_than(now_us, st->stamp_us, g->cfg.pose_max_age_us) ||
        older_than(st->stamp_us, now_us, FUTURE_TOL_US)) {
        stop(out, FSA_REASON_STALE_POSE, FSA_GOV_F_STALE_POSE, 0.0);
        return FSA_OK;
    }
    (void)fsa_terrain_recenter(&g->map, st->x_m, st->y_m);
    if (!sweep_window(g, st, now_us, &w)) {
        stop(out, FSA_REASON_INVALID_POSE, 0u, 0.0);
        return FSA_OK;
    }
    out->flags |= w.flags;
    full = w.end_reason == FSA_REASON_HORIZON && w.n_eval == w.n_track;
    n = backward(g, w.n_eval, full ? g->cfg.x_end_m2ps2 : 0.0, &impassable);
    if (impassable) {
        w.end_reason = FSA_REASON_IMPASSABLE;
    }
    if (n < w.n_track) {
        out->flags |= FSA_GOV_F_TRUNCATED | flag_of(w.end_reason);
    }
    g->n = n;
    out->n_points = n;
    out->window_end_s_m = n > 0 ? g->win[n - 1].s_m : 0.0;
    if (n < 2) {
        /* Nothing ahead can be vouched for: the vehicle's own point failed. */
        stop(out, w.end_reason, flag_of(w.end_reason), 0.0);
        return FSA_OK;
    }
    out->cap_mps = sqrt(g->K[0].hi > 0.0 ? g->K[0].hi : 0.0);
    if (out->cap_mps > g->cfg.vehicle.v_max_mps) {
        out->cap_mps = g->cfg.vehicle.v_max_mps;
    }
    binding(g, n, w.end_reason, out);
    out->predicted_speed_mps = st->speed_mps;
    if (g->cfg.actuation_latency_us > 0) {
        latency_output(g, n, st, now_us, out);
        return FSA_OK;
    }
    accel_at(g, n, 0, st->speed_mps * st->speed_mps, g->win[1].s_m - g->win[0].s_m, 0, out);
    return FSA_OK;
}
