/* The onboard speed governor (see fsa/governor.h; docs/model.md
 * §Governor). */
#include "fsa/governor.h"
#include "fsa/internal/valid_vehicle.h"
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
    c.plan_spline = FSA_SPLINE_NATURAL;
    c.x_end_m2ps2 = 0.0;
    c.pose_max_age_us = 200000;
    c.terrain_max_age_us = 2000000;
    /* The branches differ in the small build (FSA_GOV_MAP_DIM 128). */
    c.map_nx = DEFAULT_MAP_CELLS < FSA_GOV_MAP_DIM ? DEFAULT_MAP_CELLS : FSA_GOV_MAP_DIM; // NOLINT(bugprone-branch-clone)
    c.map_ny = c.map_nx;
    c.cell_m = 0.25;
    c.actuation_latency_us = 0;
#if FSA_GOV_HOLD_ROBUST
    c.hold_us = 0;
#endif
#if FSA_GOV_CONDITION
    c.terrain_confidence_k = 2.0;
    c.terrain_sigma_m = 0.0;
    c.path_curvature_tol_m1 = 0.0;
#endif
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
        !(c->options.sdd_box_mps2 <= FSA_SDD_BOX_MAX) ||
        (c->plan_spline != FSA_SPLINE_NATURAL && c->plan_spline != FSA_SPLINE_LOCAL)) {
        return FSA_E_ARG;
    }
#if FSA_GOV_HOLD_ROBUST
    if (c->hold_us < 0 || c->hold_us > FSA_GOV_MAX_HOLD_US) {
        return FSA_E_ARG;
    }
#endif
#if FSA_GOV_CONDITION
    if (!(c->terrain_confidence_k >= 0.0 && c->terrain_confidence_k <= 10.0) ||
        !(c->terrain_sigma_m >= 0.0 && c->terrain_sigma_m <= FSA_COND_SIGMA_MAX_M) ||
        !(c->path_curvature_tol_m1 >= 0.0 && c->path_curvature_tol_m1 <= FSA_GOV_MAX_PATH_KAPPA_TOL)) {
        return FSA_E_ARG;
    }
#endif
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
#if FSA_GOV_CONDITION
    memset(g->cond, 0, sizeof g->cond);
    g->cond_any = 0;
#endif
    g->has_plan = 0;
#if FSA_GOV_INCREMENTAL
    g->moved_seq = g->map.seq;
#endif
    g->n = 0;
    g->j1 = 1;
    g->n_evaluated = 0;
    fsa_governor_invalidate(g);
    return st;
}

#if FSA_GOV_CONDITION
/* Whether any block's code is not EXACT (0): O(blocks), once per tile. */
static uint8_t any_code(const fsa_cond_code *codes, int32_t n)
{
    int32_t i;
    fsa_cond_code acc = 0;
    for (i = 0; i < n; ++i) {
        acc |= codes[i];
    }
    return acc != 0;
}
#endif

fsa_status fsa_governor_ingest(fsa_governor *g, const fsa_tile *tile, int32_t *written)
{
    if (g == NULL) {
        return FSA_E_ARG;
    }
#if FSA_GOV_CONDITION
    {
        fsa_status st = fsa_cond_ingest(&g->map, g->cond, tile, g->cfg.terrain_sigma_m, written);
        g->cond_any = any_code(g->cond, (int32_t)(sizeof g->cond / sizeof g->cond[0]));
        return st;
    }
#else
    return fsa_terrain_ingest(&g->map, tile, written);
#endif
}

/* Whether vertex i of a new plan xy equals vertex j of the fitted plan
 * old, bit for bit: the bits, not the values (a -0 vertex fits other bits
 * than a +0). */
static int same_vertex(const fsa_spline *old, int j, const double *xy, int i)
{
    return memcmp(&old->knots[j].x[0], &xy[2 * i], sizeof xy[0]) == 0 && // NOLINT(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c)
           memcmp(&old->knots[j].y[0], &xy[2 * i + 1], sizeof xy[0]) == 0; // NOLINT(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c)
}

/* Whether the plan was fitted through exactly these vertices (the fit is
 * deterministic, so the same vertices give the same spline, bit for bit). */
static int same_vertices(const fsa_spline *sp, const double *xy, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!same_vertex(sp, i, xy, i)) {
            return 0;
        }
    }
    return 1;
}

#if FSA_GOV_INCREMENTAL
/* ---- A new local plan over the old one -------------------------------- */

/* Whether new vertex v's shape (tangent, curvature) is old vertex v + m's:
 * the same stencil (fsa_spline_local_stencil), shifted by m, inside the
 * run r0 .. r1 of equal vertices. */
static int same_shape(int v, int n, int n_old, int m, int r0, int r1)
{
    int hi, hi_old, lo = fsa_spline_local_stencil(v, n, &hi);
    int lo_old = fsa_spline_local_stencil(v + m, n_old, &hi_old);
    return lo >= r0 && hi <= r1 && lo + m == lo_old && hi + m == hi_old;
}

/* The longest run of new vertices equal to old ones at a shift m (new
 * vertex i = old vertex i + m for i in *r0 .. *r1); 0 if none. O(n n_old). */
static int vertex_run(const fsa_spline *old, const double *xy, int n, int *m, int *r0, int *r1)
{
    int best = 0, sh, i;
    for (sh = -(n - 1); sh <= old->n - 1; ++sh) {
        int run = 0;
        for (i = 0; i < n; ++i) {
            int j = i + sh;
            run = (j >= 0 && j < old->n && same_vertex(old, j, xy, i)) ? run + 1 : 0;
            if (run > best) {
                best = run;
                *m = sh;
                *r1 = i;
                *r0 = i - run + 1;
            }
        }
    }
    return best > 0;
}

/* The spans the new plan shares with the old (k_lo .. k_hi: their ends'
 * shapes the same), the longest such run; 0 if none. */
static int shared_spans(const fsa_spline *old, const double *xy, int n, int *m, int *k_lo,
                        int *k_hi)
{
    int r0 = 0, r1 = -1, k, run = 0, best = 0;
    if (!vertex_run(old, xy, n, m, &r0, &r1)) {
        return 0;
    }
    for (k = r0; k < r1; ++k) {
        run = same_shape(k, n, old->n, *m, r0, r1) && same_shape(k + 1, n, old->n, *m, r0, r1)
                  ? run + 1 : 0;
        if (run > best) {
            best = run;
            *k_hi = k;
            *k_lo = k - run + 1;
        }
    }
    return best > 0;
}

/* Whether lattice node j evaluates the same under both plans: strictly
 * between either plan's first and last nodes (those sit at the plans' own
 * ends), and at j * step inside the shared arc lengths [s_lo, s_hi) (on a
 * shared span, with the same span boundaries around it). */
typedef struct replan {
    int32_t lo, hi;   /* nodes strictly inside both plans */
    double s_lo, s_hi;
    double step_m;
} replan;

static int node_same(const replan *r, int32_t j)
{
    double d = (double)j * r->step_m; /* as fsa_track_node */
    return j > r->lo && j < r->hi && d >= r->s_lo && d < r->s_hi;
}

/* Whether nodes a .. b all evaluate the same. */
static int nodes_same(const replan *r, int32_t a, int32_t b)
{
    int32_t j;
    for (j = a; j <= b; ++j) {
        if (!node_same(r, j)) {
            return 0;
        }
    }
    return 1;
}

/* Drop what the new plan changes: a kept node whose stencil (j-1 .. j+1,
 * central in both plans: j is below both last nodes) or the pose chain of
 * its first node is not the same, and a ring pose whose chain is not.
 * K needs nothing here: a changed node in the window is evaluated again,
 * and the pass re-runs from the window's end down past it (pass_reuse). */
static int32_t keep_shared(fsa_governor *g, const replan *r)
{
    int32_t dropped = 0;
    int i;
    for (i = 0; i < FSA_GOV_NODES; ++i) {
        int32_t j = g->node[i].j;
        if (j != INT32_MIN &&
            !nodes_same(r, (j - 1) - (j - 1) % FSA_GOV_POSE_CHAIN, j + 1)) {
            g->node[i].j = INT32_MIN;
            dropped++;
        }
    }
    for (i = 0; i < 3; ++i) {
        int32_t j = g->ring[i].j;
        if (j != INT32_MIN && !nodes_same(r, j - j % FSA_GOV_POSE_CHAIN, j)) {
            g->ring[i].j = INT32_MIN;
            dropped++;
        }
    }
    return dropped;
}

/* Nodes and ring poses kept now. */
static int32_t kept_count(const fsa_governor *g)
{
    int32_t n = 0;
    int i;
    for (i = 0; i < FSA_GOV_NODES; ++i) {
        n += g->node[i].j != INT32_MIN;
    }
    for (i = 0; i < 3; ++i) {
        n += g->ring[i].j != INT32_MIN;
    }
    return n;
}
#endif

/* Fit a local plan, carrying the old local plan's arc-length coordinates
 * over the spans the two share and keeping the nodes on them (with
 * FSA_GOV_INCREMENTAL; otherwise a fresh origin). */
static fsa_status set_local_plan(fsa_governor *g, const double *xy, int n)
{
    fsa_status st;
#if FSA_GOV_INCREMENTAL
    double keep_s[FSA_GOV_PLAN_MAX_VERTICES];
    int m = 0, k_lo = 0, k_hi = -1, v;
    replan r;
    int shared = g->has_plan && g->plan.kind == FSA_SPLINE_LOCAL && xy != NULL && n >= 2 &&
                 n <= FSA_GOV_PLAN_MAX_VERTICES && shared_spans(&g->plan, xy, n, &m, &k_lo, &k_hi);
    g->n_replan_dropped = kept_count(g);
    if (shared) {
        r.step_m = g->cfg.step_m;
        r.lo = fsa_plan_begin_node(&g->plan, r.step_m);
        r.hi = fsa_plan_end_node(&g->plan, r.step_m);
        for (v = k_lo; v <= k_hi + 1; ++v) {
            keep_s[v - k_lo] = g->plan.knots[v + m].s0_m;
        }
        st = fsa_spline_fit_local(&g->plan, g->knots, FSA_GOV_PLAN_MAX_VERTICES, xy, n, k_lo,
                                  k_hi + 1, keep_s);
        shared = st == FSA_OK && g->plan.knots[0].s0_m >= 0.0;
        if (shared) {
            int32_t lo = fsa_plan_begin_node(&g->plan, r.step_m);
            int32_t hi = fsa_plan_end_node(&g->plan, r.step_m);
            r.lo = lo > r.lo ? lo : r.lo;
            r.hi = hi < r.hi ? hi : r.hi;
            r.s_lo = g->plan.knots[k_lo].s0_m; /* keep_s[0], carried over */
            r.s_hi = g->plan.knots[k_hi + 1].s0_m;
            g->n_replan_dropped = keep_shared(g, &r);
            g->has_plan = 1;
            return FSA_OK;
        }
    }
#endif
    /* No run shared (or one that would start before the origin): a new one. */
    g->has_plan = 0;
    fsa_governor_invalidate(g);
    st = fsa_spline_fit_local(&g->plan, g->knots, FSA_GOV_PLAN_MAX_VERTICES, xy, n, 0, 0, NULL);
    g->has_plan = st == FSA_OK;
    return st;
}

fsa_status fsa_governor_set_plan(fsa_governor *g, const double *xy, int n)
{
    fsa_status st;
    if (g == NULL) {
        return FSA_E_ARG;
    }
    /* The same vertices again (a planner republishing its path) keep the
     * lattice and so every kept node; any other natural plan moves the
     * nodes (a global fit: every span moves), a local one only those on
     * the spans it changes (set_local_plan). */
    if (g->has_plan && xy != NULL && n == g->plan.n && same_vertices(&g->plan, xy, n)) {
#if FSA_GOV_INCREMENTAL
        g->n_replan_dropped = 0;
#endif
        return FSA_OK;
    }
    if (g->cfg.plan_spline == FSA_SPLINE_LOCAL && n != 0) {
        return set_local_plan(g, xy, n);
    }
#if FSA_GOV_INCREMENTAL
    g->n_replan_dropped = kept_count(g);
#endif
    g->has_plan = 0;
    fsa_governor_invalidate(g);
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

fsa_cap_msg fsa_governor_cap_msg(const fsa_governor_output *out)
{
    fsa_cap_msg m;
    if (out == NULL) {
        /* Nothing to vouch for: the safe outcome, never a guess. */
        m.cap_mps = 0.0;
        m.sdd_min_mps2 = m.sdd_max_mps2 = 0.0;
        m.flags = FSA_GOV_F_STOP;
        m.reason = FSA_CAPFRAME_REASON_INVALID;
        return m;
    }
    m.cap_mps = out->cap_mps;
    m.sdd_min_mps2 = out->sdd_min_mps2;
    m.sdd_max_mps2 = out->sdd_max_mps2;
    m.flags = out->flags;
    m.reason = (uint8_t)out->reason;
    return m;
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

/* Window point k's storage: the vehicle's own point in win[0], lattice
 * node j in win[1 + j mod FSA_GOV_NODES] (a ring: the window slides along
 * the plan's lattice without moving what it keeps). */
static int node_slot(int32_t j)
{
    return 1 + (int)(j % FSA_GOV_NODES);
}

static const fsa_window_point *win_at(const fsa_governor *g, int k)
{
    return &g->win[k == 0 ? 0 : node_slot(g->j1 + k - 1)];
}

const fsa_window_point *fsa_governor_point(const fsa_governor *g, int k)
{
    if (g == NULL || k < 0 || k >= g->n) {
        return NULL;
    }
    return win_at(g, k);
}

void fsa_governor_invalidate(fsa_governor *g)
{
#if FSA_GOV_INCREMENTAL
    int i;
    for (i = 0; g != NULL && i < FSA_GOV_NODES; ++i) {
        g->node[i].j = INT32_MIN;
    }
    for (i = 0; g != NULL && i < 3; ++i) {
        g->ring[i].j = INT32_MIN;
    }
    if (g != NULL) {
        g->pass_j1 = INT32_MIN;
        g->bind_j = INT32_MIN;
        g->chk_lo = 0;
        g->chk_hi = INT32_MIN;
        g->chk_oldest_us = INT64_MAX;
    }
#else
    (void)g;
#endif
}

/* One posed lattice node (or the vehicle's point) of the sweep (its box:
 * with a plan also the blocks of its chain's nodes before it,
 * pose_chained). */
typedef fsa_gov_posed posed;

/* Streaming state: the last three posed nodes (ring by lattice index:
 * node j's stencil is j-1, j, j+1 -- or j-2, j-1, j at the plan's end --
 * three consecutive nodes, distinct mod 3). */
typedef struct sweep {
    fsa_governor *g;
    int64_t now_us;
    fsa_track track;
    int32_t j_end;        /* the lattice's last node */
#if !FSA_GOV_INCREMENTAL
    posed ring[3];        /* in the governor when it keeps them (g->ring) */
#endif
    fsa_terrain_memo memo[FSA_WHEELS];
    fsa_reason end_reason;/* why the window ends (NONE while it does not) */
    int n_eval;           /* window points evaluated, in order */
    int32_t dirty_lo, dirty_hi; /* nodes evaluated, not kept, this update (lo > hi: none) */
    uint32_t flags;
} sweep;

static int32_t floor_block(int32_t cell)
{
    return cell >= 0 ? cell / FSA_STAMP_BLOCK : -((-cell + FSA_STAMP_BLOCK - 1) / FSA_STAMP_BLOCK);
}

/* The blocks the memos read since their reset (the pose solve's queries:
 * every stencil it loaded). */
static void read_box(const sweep *w, int32_t box[4])
{
    int32_t lo[2] = {INT32_MAX, INT32_MAX}, hi[2] = {INT32_MIN, INT32_MIN};
    int c, a;
    for (c = 0; c < FSA_WHEELS; ++c) {
        for (a = 0; a < 2; ++a) {
            lo[a] = w->memo[c].read_lo[a] < lo[a] ? w->memo[c].read_lo[a] : lo[a];
            hi[a] = w->memo[c].read_hi[a] > hi[a] ? w->memo[c].read_hi[a] : hi[a];
        }
    }
    if (lo[0] > hi[0] || lo[1] > hi[1]) {
        box[0] = box[1] = 0;
        box[2] = box[3] = -1;
        return;
    }
    box[0] = floor_block(lo[0]);
    box[1] = floor_block(lo[1]);
    box[2] = floor_block(hi[0]);
    box[3] = floor_block(hi[1]);
}

static void box_union(int32_t acc[4], const int32_t b[4])
{
    if (b[0] > b[2]) {
        return;
    }
    if (acc[0] > acc[2]) {
        acc[0] = b[0]; acc[1] = b[1]; acc[2] = b[2]; acc[3] = b[3];
        return;
    }
    acc[0] = b[0] < acc[0] ? b[0] : acc[0];
    acc[1] = b[1] < acc[1] ? b[1] : acc[1];
    acc[2] = b[2] > acc[2] ? b[2] : acc[2];
    acc[3] = b[3] > acc[3] ? b[3] : acc[3];
}

/* Ball wheels (fsa/wheel.h, r > 0) read the terrain around each centre
 * through the locus search, not through the memos: load the stencils at
 * the corners of the square that search covers (the centre, contact +
 * r n, +- (r + one cell)) into the wheel's memo, so that the read box --
 * the blocks whose age and changes decide the point -- holds every block
 * those reads can touch. */
static void ball_reads(sweep *w, const fsa_pose *pose)
{
    const fsa_terrain *map = &w->g->map;
    double r = w->g->cfg.vehicle.wheel_radius_m, d = r + map->cell_m;
    int64_t stamp;
    int c, i;
    for (c = 0; c < FSA_WHEELS; ++c) {
        double cx = pose->contact[c].x + r * pose->normal[c].x;
        double cy = pose->contact[c].y + r * pose->normal[c].y;
        for (i = 0; i < 4; ++i) {
            (void)fsa_terrain_oldest_memo(map, &w->memo[c], cx + ((i & 1) ? d : -d),
                                          cy + ((i & 2) ? d : -d), &stamp);
        }
    }
}

/* Pose at (x, y, psi) into q: a cold solve (level ground under the CG)
 * without a guess, else started from guess (fsa_pose_solve_memo: three
 * height queries along a path). The result is a function of the place,
 * the terrain and the guess alone, whatever was posed before. With a plan
 * (nodes kept with their box) the memos are reset first, so that the
 * blocks in the box are the solve's own; a warm solve on the arc (nothing
 * kept) restarts them instead, keeping each wheel's stencil from the point
 * before (a contact mostly stays in its cell over a step): its box then
 * also holds those stencils, which that point's age check covered. */
static void pose_at(sweep *w, posed *q, const fsa_pose *guess)
{
    int c;
    int64_t stamp;
    fsa_status st;
    double x = q->p.x_m, y = q->p.y_m, psi = q->p.psi_rad;
    for (c = 0; c < FSA_WHEELS; ++c) {
        if (guess != NULL && !w->g->has_plan) {
            fsa_terrain_memo_restart(&w->g->map, &w->memo[c]);
        } else {
            fsa_terrain_memo_reset(&w->memo[c]);
        }
    }
    if (guess == NULL) {
        /* The cold solve's first query, at the CG, does not go through a
         * memo: load its stencil into one, so that the box holds it too. */
        (void)fsa_terrain_oldest_memo(&w->g->map, &w->memo[0], x, y, &stamp);
    }
    st = fsa_pose_solve_memo(&w->g->map, w->memo, &w->g->cfg.vehicle, x, y, psi, POSE_TOL_M, guess,
                             &q->p.pose);
#if FSA_GOV_INCREMENTAL
    w->g->n_posed++;
#endif
    q->p.status = st;
    q->why = reason_of(st, 0);
    if (st == FSA_OK && w->g->cfg.vehicle.wheel_radius_m > 0.0) {
        ball_reads(w, &q->p.pose);
        if (q->p.pose.kinks != 0) {
            w->flags |= FSA_GOV_F_KINK; /* an impact the FSA does not bound */
        }
    }
    read_box(w, q->box);
#if FSA_GOV_INCREMENTAL
    q->seq = w->g->map.seq;
#endif
}

/* Lattice node j posed (from the ring, or solved into it). */
static int ring_slot(int32_t j)
{
    return (int)(((j % 3) + 3) % 3);
}

/* The ring entry of node j (the governor's, kept between updates, in the
 * incremental build; the sweep's own otherwise). */
static const posed *ring_at_c(const sweep *w, int32_t j)
{
#if FSA_GOV_INCREMENTAL
    return &w->g->ring[ring_slot(j)];
#else
    return &w->ring[ring_slot(j)];
#endif
}

/* The same slot, writable: the const the reader adds is dropped again
 * only for a writable sweep (as strchr does for its string). */
static posed *ring_at(sweep *w, int32_t j)
{
    return (posed *)ring_at_c(w, j);
}

/* The plan's first lattice node: 0 unless a local plan starts past its
 * origin (the test first: the natural kind's start is 0). */
static int32_t first_node(const fsa_governor *g)
{
    return g->plan.knots[0].s0_m > 0.0 ? fsa_plan_begin_node(&g->plan, g->cfg.step_m) : 0;
}

/* Pose chains. A warm solve (started from the poses before it,
 * fsa_pose_extrapolate) takes about a third of a cold one's height
 * queries, but its result depends on where it started. So with a plan
 * the lattice is cut into chains of FSA_GOV_POSE_CHAIN nodes, the first
 * of each (j a multiple of it) posed cold and every other one warm from
 * the up to three nodes of its chain before it: node j's pose is a
 * function of its lattice index and the terrain its chain read (its box
 * holds the chain's blocks before it), the same in an incremental and a
 * full update. On the arc (nothing kept) the window is one chain from
 * its first node. */
static int32_t chain_start(const sweep *w, int32_t j)
{
    int32_t c, b;
    if (!w->g->has_plan) {
        return j < w->g->j1 ? j : w->g->j1; /* run_sweep set j1 */
    }
    c = j - j % FSA_GOV_POSE_CHAIN; /* j >= the plan's first node >= 0 */
    b = first_node(w->g);
    return c < b ? b : c; /* a local plan's first node (fsa_track_node) */
}

/* How many nodes before j (in its chain, at most 3) its solve starts from. */
static int chain_depth(const sweep *w, int32_t j)
{
    int32_t d = j - chain_start(w, j);
    return d < 3 ? (int)d : 3;
}

/* Whether the ring holds every node node j's solve starts from. */
static int ring_ready(const sweep *w, int32_t j)
{
    int d, n = chain_depth(w, j);
    for (d = 1; d <= n; ++d) {
        if (ring_at_c(w, j - d)->j != j - d) {
            return 0;
        }
    }
    return 1;
}

/* Node j's start, extrapolated into its own ring slot (which holds node
 * j - 3: fsa_pose_extrapolate reads every pose before it writes) from the
 * nodes of its chain before it, or NULL (cold: the first of its chain, or
 * one before it failed, which then taints it). */
static const fsa_pose *chain_guess(sweep *w, int32_t j, int *tainted)
{
    posed *q = ring_at(w, j);
    const fsa_pose *prev[3];
    int d, n = chain_depth(w, j), failed = 0;
    *tainted = 0;
    for (d = 1; d <= n; ++d) {
        const posed *b = ring_at_c(w, j - d);
        prev[n - d] = &b->p.pose;
        failed |= b->why != FSA_REASON_NONE;
#if FSA_GOV_INCREMENTAL
        *tainted |= b->tainted;
#endif
    }
    *tainted |= failed;
    if (n == 0 || failed) {
        return NULL;
    }
    fsa_pose_extrapolate(prev, n, &q->p.pose);
    return &q->p.pose;
}

/* A node with no pose (off the track, or the track cannot place it): a
 * pose-solve verdict, an empty terrain box, nothing tainted. */
static void mark_unposed(posed *q)
{
    q->why = FSA_REASON_POSE_SOLVE;
    q->box[0] = q->box[1] = 0;
    q->box[2] = q->box[3] = -1;
#if FSA_GOV_INCREMENTAL
    q->tainted = 0;
#endif
}

/* Pose node j (0 <= j <= j_end) into its ring slot, the ring holding the
 * nodes of its chain before it; with a plan its box takes theirs too (the
 * box of node j - 1 holds those before it). */
static void pose_chained(sweep *w, int32_t j)
{
    posed *q = ring_at(w, j);
    const fsa_pose *guess;
    int tainted;
    q->j = j;
    if (fsa_track_node(&w->track, j, &q->p.x_m, &q->p.y_m, &q->p.psi_rad, &q->p.s_m) != FSA_OK) {
        mark_unposed(q);
        return;
    }
    guess = chain_guess(w, j, &tainted);
    pose_at(w, q, guess);
    if (guess != NULL && w->g->has_plan) {
        box_union(q->box, ring_at_c(w, j - 1)->box); /* what the start read */
    }
#if FSA_GOV_INCREMENTAL
    q->tainted = (uint8_t)(tainted != 0);
#else
    (void)tainted;
#endif
}

static posed *pose_node(sweep *w, int32_t j)
{
    posed *q = ring_at(w, j);
    int32_t i, i0;
    if (q->j == j) {
        return q;
    }
    if (j < 0 || j > w->j_end ||
        (w->g->has_plan && j < first_node(w->g))) {
        q->j = j;
        mark_unposed(q);
        return q;
    }
    /* Pose the chain from the first node whose start the ring holds
     * (bounded: its first node needs none). */
    for (i0 = j; i0 > chain_start(w, j) && !ring_ready(w, i0); --i0) {
    }
    for (i = i0; i <= j; ++i) {
        pose_chained(w, i);
    }
    return q;
}

static double cg_distance(const posed *a, const posed *b)
{
    return fsa_v3_norm(fsa_v3_sub(b->p.pose.c, a->p.pose.c));
}

/* Keep the point's total FSA, reduced in place to FSA_GOV_POLY_VERTS. The
 * DSM is the unreduced FSA's (the reduction is an inner approximation).
 * Returns the flags it raises. */
static uint32_t keep_point(fsa_window_point *wp, const fsa_path_point *p, fsa_polygon *q,
                           int dsm_plane)
{
    double top = fsa_polygon_max_x(q, NULL, NULL);
    uint32_t flags = 0u;
    int i;
    if (q->n > FSA_GOV_POLY_VERTS) {
        fsa_polygon_reduce(q, FSA_GOV_POLY_VERTS);
        flags |= FSA_GOV_F_REDUCED;
    }
    wp->x_m = (float)p->x_m;
    wp->y_m = (float)p->y_m;
    wp->dsm_mps = (float)(top > 0.0 ? sqrt(top) : 0.0);
    wp->dsm_plane = (int8_t)dsm_plane;
    wp->n = (int8_t)q->n;
    for (i = 0; i < q->n; ++i) {
        wp->u[i] = (float)q->u[i];
        wp->x[i] = (float)q->x[i];
    }
    return flags;
}

/* The total FSA of point p under the vehicle's model. A build without the
 * exact model (the config check refuses EXACT3D there) calls the quasi-3D
 * evaluation directly, so that neither the exact model's code nor its
 * stack is on its call graph (the small build's 64 KiB, make cross). */
static fsa_status eval_total(fsa_governor *g, const fsa_path_point *p, double step_m,
                             fsa_polygon *total, int *dsm_plane, int *exact)
{
#if FSA_GOV_CONDITION
    /* the contacts' standard errors as the planes' interval box (zero on
     * exact terrain: the exact code path, bit for bit) */
    fsa_options o = g->cfg.options;
    const fsa_options *opt = &o;
    if (g->cond_any) {
        fsa_status bs = fsa_cond_bounds(&g->map, g->cond, &g->cfg.vehicle, p, step_m,
                                        g->cfg.terrain_confidence_k, &o.bounds);
        if (bs != FSA_OK) {
            return bs;
        }
    } else {
        /* every block EXACT: the box fsa_cond_bounds would give, +0 in
         * every field, without its 4 block look-ups (8 % of a 256-point
         * update on an exact map, callgrind) */
        memset(&o.bounds, 0, sizeof o.bounds);
    }
    /* the course may curve off the path's by the declared tolerance: on
     * top of the map's box, and a box even on an exact map (0: none, the
     * route above bit for bit) */
    o.bounds.k_course_m1 = g->cfg.path_curvature_tol_m1;
#else
    const fsa_options *opt = &g->cfg.options;
    (void)step_m; /* no conditioning: no box */
#endif
    /* g->cfg.vehicle passed fsa_governor_config_check (fsa_governor_init)
     * and is not changed after: not validated again per point. */
#if FSA_GOV_EXACT3D
    return fsa_model_eval_total_valid(&g->cfg.vehicle, p, &g->map, opt, &g->x3, total, dsm_plane,
                                      exact);
#else
    *exact = 1;
    return fsa_eval_point_total_valid(&g->cfg.vehicle, p, opt, total, dsm_plane);
#endif
}

/* The smaller horizontal spacing of the stencil's ground-track points, m:
 * what its second differences are taken over (fsa_cond_se). */
static double track_spacing(const posed *a, const posed *b, const posed *c)
{
    double d1 = hypot(b->p.x_m - a->p.x_m, b->p.y_m - a->p.y_m);
    double d2 = hypot(c->p.x_m - b->p.x_m, c->p.y_m - b->p.y_m);
    return d1 < d2 ? d1 : d2;
}

/* Differentiate the stencil (a, b, c) at point `at` (one of them) with
 * arc lengths local to it -- s_a, s_b, s_c from the CG distances, at's 0
 * -- so the result does not depend on where the window starts; then
 * evaluate its total FSA into wp. The reason it fails, or NONE. */
static fsa_reason eval_stencil(sweep *w, posed *a, posed *b, posed *c, posed *at,
                               fsa_window_point *wp, uint32_t *flags)
{
    fsa_polygon total;
    int dsm_plane, exact;
    fsa_status st;
    double dab = cg_distance(a, b), dbc = cg_distance(b, c);
    if (a->why != FSA_REASON_NONE || b->why != FSA_REASON_NONE || c->why != FSA_REASON_NONE) {
        return a->why != FSA_REASON_NONE ? a->why : (b->why != FSA_REASON_NONE ? b->why : c->why);
    }
    a->p.s_m = at == a ? 0.0 : (at == b ? -dab : -dbc - dab);
    b->p.s_m = at == a ? dab : (at == b ? 0.0 : -dbc);
    c->p.s_m = at == a ? dab + dbc : (at == b ? dbc : 0.0);
    if (fsa_path_differentiate_at(&a->p, &b->p, &c->p, &at->p) != FSA_OK) {
        return FSA_REASON_POSE_SOLVE;
    }
    at->p.status = FSA_OK;
    w->g->n_evaluated++;
    st = eval_total(w->g, &at->p, track_spacing(a, b, c), &total, &dsm_plane, &exact);
    if (st != FSA_OK || total.n == 0) {
        return st != FSA_OK ? reason_of(st, 1) : FSA_REASON_EMPTY_FSA;
    }
    *flags = keep_point(wp, &at->p, &total, dsm_plane) | (exact ? 0u : FSA_GOV_F_INEXACT);
    return FSA_REASON_NONE;
}

/* Evaluate lattice node j into its slot: central stencil (j-1, j, j+1),
 * one-sided (j-2, j-1, j) at the plan's end. *seg = CG distance from node
 * j-1, *box = the blocks the three solves read. */
static fsa_reason eval_node(sweep *w, int32_t j, double *seg, int32_t box[4], uint32_t *flags,
                            int *tainted)
{
    int last = j == w->j_end;
    posed *a = pose_node(w, last ? j - 2 : j - 1);
    posed *b = pose_node(w, last ? j - 1 : j);
    posed *c = pose_node(w, last ? j : j + 1);
    fsa_reason why;
    box[0] = box[1] = 0;
    box[2] = box[3] = -1;
    box_union(box, a->box);
    box_union(box, b->box);
    box_union(box, c->box);
#if FSA_GOV_INCREMENTAL
    *tainted = a->tainted || b->tainted || c->tainted;
#else
    *tainted = 0;
#endif
    *flags = 0u;
    why = eval_stencil(w, a, b, c, last ? c : b, &w->g->win[node_slot(j)], flags);
    *seg = last ? cg_distance(b, c) : cg_distance(a, b);
    return why;
}

#if FSA_GOV_INCREMENTAL
/* Keep node j's record (its FSA is in its window slot; or, why != NONE,
 * the reason its evaluation failed) with the blocks its poses read.
 * Kept unless the model reads the map itself (the exact model's fourth
 * wheel) or the wheels are balls: those reads are not all in the box
 * (ball_reads bounds them, for the ages, but a cold solve's intermediate
 * reads can lie outside it). A failure is kept only while the map has not
 * moved (window_node): a query off the map fails without a read in the
 * box. */
static void keep_node(fsa_governor *g, fsa_gov_node *nd, int32_t j, const int32_t box[4],
                      int tainted, uint32_t flags, fsa_reason why)
{
    if ((g->cfg.vehicle.model.kind != FSA_MODEL_EXACT3D ||
         g->cfg.vehicle.model.contacts != FSA_CONTACTS_FOUR) &&
        !(g->cfg.vehicle.wheel_radius_m > 0.0) && /* ball wheels: a box, not every read */
        !tainted && /* a failed pose's failure is not in the box */
        box[0] <= box[2] && box[1] <= box[3] && /* a failure may have read nothing */
        box[2] - box[0] <= UINT8_MAX && box[3] - box[1] <= UINT8_MAX) {
        nd->j = j;
        nd->bx0 = box[0];
        nd->by0 = box[1];
        nd->wx = (uint8_t)(box[2] - box[0]);
        nd->wy = (uint8_t)(box[3] - box[1]);
        nd->flags = (uint8_t)(flags >> 8); /* REDUCED and INEXACT are bits 8, 9 */
        nd->why = (uint8_t)why;
        nd->seq = g->map.seq;
    }
}
#endif

#if FSA_GOV_INCREMENTAL
/* Whether kept node j passed the check in the last sweep that reached it
 * (chk_lo .. chk_hi) and the map has not changed since (its seq, raised
 * then): the same blocks, the same stamps, so the same answer; its oldest
 * stamp is >= the bound, which is fresh (run_sweep). */
static int checked(const fsa_governor *g, const fsa_gov_node *nd, int32_t j)
{
    return nd->j == j && nd->why == FSA_REASON_NONE && nd->seq == g->map.seq && j >= g->chk_lo &&
           j <= g->chk_hi;
}

/* A check's oldest stamp into the bound of the checked range
 * (chk_oldest_us: the least of every check that went into it). */
static void take_oldest(fsa_governor *g, int64_t oldest)
{
    g->chk_oldest_us = oldest < g->chk_oldest_us ? oldest : g->chk_oldest_us;
}
#endif

/* Node j of the window: kept (incremental build, terrain unchanged) or
 * evaluated; then its terrain's age. The reason it ends the window, or
 * NONE; *seg as eval_node. */
static fsa_reason window_node(sweep *w, int32_t j, double *seg)
{
    fsa_governor *g = w->g;
    int32_t box[4];
    uint32_t flags;
    int64_t oldest;
    int tainted;
    fsa_reason why;
#if FSA_GOV_INCREMENTAL
    fsa_gov_node *nd = &g->node[node_slot(j) - 1];
    if (checked(g, nd, j)) {
        *seg = nd->seg_m;
        w->flags |= (uint32_t)nd->flags << 8;
        return FSA_REASON_NONE;
    }
    if (nd->j == j && (nd->why == FSA_REASON_NONE || nd->seq >= g->moved_seq) &&
        fsa_terrain_blocks_unchanged(&g->map, nd->bx0, nd->by0, nd->bx0 + nd->wx,
                                     nd->by0 + nd->wy, nd->seq, &oldest)) {
        if (nd->why != FSA_REASON_NONE) {
            return (fsa_reason)nd->why; /* failed as before: it ends the window */
        }
        *seg = nd->seg_m;
        w->flags |= (uint32_t)nd->flags << 8;
        if (older_than(w->now_us, oldest, g->cfg.terrain_max_age_us)) {
            return FSA_REASON_STALE_TERRAIN;
        }
        /* No block changed after nd->seq, so none after the map's seq now:
         * a check from either gives the same answer from here on. */
        nd->seq = g->map.seq;
        take_oldest(g, oldest);
        return FSA_REASON_NONE;
    }
    nd->j = INT32_MIN;
#endif
    w->dirty_lo = j < w->dirty_lo ? j : w->dirty_lo;
    w->dirty_hi = j > w->dirty_hi ? j : w->dirty_hi;
    why = eval_node(w, j, seg, box, &flags, &tainted);
    if (why != FSA_REASON_NONE) {
#if FSA_GOV_INCREMENTAL
        keep_node(g, nd, j, box, tainted, 0u, why);
#endif
        return why;
    }
#if FSA_GOV_INCREMENTAL
    nd->seg_m = *seg; /* the pass's step from node j - 1 (pass_ds), kept or not */
#endif
    w->flags |= flags;
    if (!fsa_terrain_blocks_unchanged(&g->map, box[0], box[1], box[2], box[3], g->map.seq,
                                      &oldest)) {
        return FSA_REASON_UNKNOWN_TERRAIN; /* no stamps: cannot vouch */
    }
#if FSA_GOV_INCREMENTAL
    keep_node(g, nd, j, box, tainted, flags, FSA_REASON_NONE);
#endif
    if (older_than(w->now_us, oldest, g->cfg.terrain_max_age_us)) {
        return FSA_REASON_STALE_TERRAIN;
    }
#if FSA_GOV_INCREMENTAL
    take_oldest(g, oldest);
#endif
    return FSA_REASON_NONE;
}

/* The vehicle's own point, window point 0, stencil (vehicle, j1, j1 + 1);
 * *d1 = its CG distance to node j1. Nodes j1 and j1 + 1 are posed first
 * (their chains may pass through the ring slot of j1 - 1); the vehicle is
 * posed into that slot, which node j1's evaluation (after it) overwrites,
 * warm from node j1's pose (a step ahead at most; nothing of the
 * vehicle's point is kept, and node j1's pose is the same in a full
 * update), cold if there is none. */
static fsa_reason vehicle_point(sweep *w, int32_t j1, double *d1)
{
    posed *v = ring_at(w, j1 - 1), *a, *b;
    double x, y, psi;
    uint32_t flags = 0u;
    int64_t oldest;
    fsa_reason why;
    uint32_t flags0 = w->flags;
    const posed *near = NULL;
    if (j1 + 1 <= w->j_end) {
        (void)pose_node(w, j1 + 1); /* j1 too if in its chain: the ring holds the chain's last three */
        /* Warm from node j1 only where posing node j1 + 1 from an empty
         * ring poses node j1 too (it is in j1 + 1's chain): what a full
         * update does, whatever the kept ring holds (with a plan and
         * chains of one node the vehicle is posed cold). */
        near = ring_at(w, j1);
        near = chain_start(w, j1 + 1) <= j1 && near->j == j1 && near->why == FSA_REASON_NONE
                   ? near
                   : NULL;
    }
    if (fsa_track_point(&w->track, 0, &x, &y, &psi, NULL) != FSA_OK) {
        w->flags = flags0;
        return FSA_REASON_INVALID_POSE;
    }
    v->j = INT32_MIN;
    v->p.x_m = x;
    v->p.y_m = y;
    v->p.psi_rad = psi;
    pose_at(w, v, near != NULL ? &near->p.pose : NULL);
    if (v->why != FSA_REASON_NONE) {
        w->flags = flags0; /* no window: the nodes' flags are not raised */
        return v->why;
    }
    if (!fsa_terrain_blocks_unchanged(&w->g->map, v->box[0], v->box[1], v->box[2], v->box[3],
                                      w->g->map.seq, &oldest)) {
        return FSA_REASON_UNKNOWN_TERRAIN;
    }
    if (older_than(w->now_us, oldest, w->g->cfg.terrain_max_age_us)) {
        return FSA_REASON_STALE_TERRAIN;
    }
    if (j1 + 1 > w->j_end) {
        return FSA_REASON_PLAN_END; /* too little plan left for a stencil */
    }
    a = pose_node(w, j1);
    b = pose_node(w, j1 + 1);
    why = eval_stencil(w, v, a, b, v, &w->g->win[0], &flags);
    w->flags |= flags;
    *d1 = cg_distance(v, a);
    return why;
}

/* The ring at the start of a sweep: in the incremental build the posed
 * nodes of the last update are kept while the blocks their solves read are
 * unchanged since (a pose is a function of its lattice index and that
 * terrain, pose_at; a failed or tainted one is posed again), else emptied. */
static void ring_refresh(sweep *w)
{
    int i;
    for (i = 0; i < 3; ++i) {
#if FSA_GOV_INCREMENTAL
        posed *q = &w->g->ring[i];
        int64_t oldest;
        if (q->j != INT32_MIN &&
            (q->why != FSA_REASON_NONE || q->tainted ||
             w->g->cfg.vehicle.wheel_radius_m > 0.0 || /* ball wheels: a box, not every read */
             !fsa_terrain_blocks_unchanged(&w->g->map, q->box[0], q->box[1], q->box[2], q->box[3],
                                           q->seq, &oldest))) {
            q->j = INT32_MIN;
        }
#else
        w->ring[i].j = INT32_MIN;
#endif
    }
}

/* After the nodes (whose new ones, posed at the window's end, take the
 * ring): pose nodes j1 and j1 + 1 again into it, so that the next update
 * -- mostly at the same j1 -- finds the vehicle's stencil there (the
 * vehicle_point just posed both, so no flag is new). Costs two solves in
 * an update that evaluated a new node, saves them in the next ones. */
static void ring_prime(sweep *w, int32_t j1)
{
#if FSA_GOV_INCREMENTAL
    if (!w->g->has_plan || j1 + 1 > w->j_end || w->g->cfg.vehicle.wheel_radius_m > 0.0) {
        return; /* nothing kept (ring_refresh) */
    }
    if (ring_at_c(w, j1 + 1)->j != j1 + 1) {
        (void)pose_node(w, j1 + 1);
    }
    if (ring_at_c(w, j1)->j != j1) {
        (void)pose_node(w, j1);
    }
#else
    (void)w;
    (void)j1;
#endif
}

/* Evaluate the window in order, up to the first point that ends it; the
 * arc lengths from the vehicle summed from the kept distances (the same
 * additions whether a node was kept or evaluated). */
static void run_sweep(sweep *w, int32_t j1, int32_t j_last)
{
    /* The caller set g, now_us, track, j_end and flags; the rest is written
     * here before it is read. */
    // cppcheck-suppress ctuuninitvar
    fsa_governor *g = w->g;
    double s, seg;
    int32_t j;
    ring_refresh(w);
    w->dirty_lo = INT32_MAX;
    w->dirty_hi = INT32_MIN;
    w->end_reason = FSA_REASON_NONE;
    w->n_eval = 0;
    g->j1 = j1;
    g->n_evaluated = 0;
#if FSA_GOV_INCREMENTAL
    /* The checked nodes skip their check (window_node) while the bound is
     * fresh: a node whose seq is still the map's has the stamps it had
     * then, its oldest >= the bound, and older_than is monotone in the
     * stamp. The bound only falls (every check of this sweep goes into
     * it): once stale, it restarts with the checks of this sweep. */
    if (older_than(w->now_us, g->chk_oldest_us, g->cfg.terrain_max_age_us)) {
        g->chk_hi = INT32_MIN;
        g->chk_oldest_us = INT64_MAX;
    }
#endif
    w->end_reason = vehicle_point(w, j1, &s);
    if (w->end_reason != FSA_REASON_NONE) {
        return;
    }
    g->win[0].s_m = 0.0;
    w->n_eval = 1;
    for (j = j1; j <= j_last; ++j) {
        fsa_reason why = window_node(w, j, &seg);
        if (why != FSA_REASON_NONE) {
            w->end_reason = why;
            break;
        }
        if (j > j1) {
            s += seg;
        }
        g->win[node_slot(j)].s_m = s;
        w->n_eval++;
    }
#if FSA_GOV_INCREMENTAL
    /* nodes j1 .. j - 1 passed (those that skipped their check are >= the
     * bound as it was, the others went into it); a sweep that ended at the
     * vehicle's point (above) changed no node: the range holds */
    g->chk_lo = j1;
    g->chk_hi = j - 1;
#endif
    ring_prime(w, j1);
}

/* ---- The backward pass and the cap ------------------------------------- */

/* Window point wp's kept FSA as a polygon (its float vertices widened). */
static void stored_polygon(const fsa_window_point *wp, fsa_polygon *out)
{
    int i;
    out->n = wp->n;
    for (i = 0; i < wp->n; ++i) {
        out->u[i] = wp->u[i];
        out->x[i] = wp->x[i];
        out->label[i] = FSA_LABEL_BOX;
    }
}

static double pass_ds(const void *ctx, int k);

#if FSA_GOV_HOLD_ROBUST
/* The on-line tolerance of the hold-robust cut (the FSA clip's, fsa.c). */
#define HOLD_EPS 1e-9

/* The longest path any point's hold covers, m: v_max T + sdd_box T^2 / 2
 * (every FSA lies in the box |sdd| <= sdd_box, sd^2 <= v_max^2). */
static double hold_reach_max(const fsa_governor *g)
{
    double t = (double)g->cfg.hold_us * 1e-6;
    return g->cfg.vehicle.v_max_mps * t + 0.5 * g->cfg.options.sdd_box_mps2 * t * t;
}

/* D_k: the path a state at point k covers in the hold T with its sdd
 * held, m: at most v T + u T^2 / 2 for its speed v and sdd u <= the
 * largest of point k's FSA. v is bounded by the FSA's top speed (the DSM,
 * kept with the point) and, once K_k+1 is known (the pass runs from the
 * window's end down), by what K_k can hold: x + 2 ds_k u <= K_k+1.hi with
 * u >= -sdd_box, so x <= K_k+1.hi + 2 ds_k sdd_box (a state faster than
 * that is outside K_k, and nothing is promised for it: OVERSPEED). From
 * point k's own FSA, ds_k and K_k+1 alone: the K of a kept node stays a
 * function of the nodes from it to the window's end. */
static double hold_reach(const fsa_governor *g, int k)
{
    const fsa_window_point *wp = win_at(g, k);
    double t = (double)g->cfg.hold_us * 1e-6, u = 0.0, d, d_max = hold_reach_max(g);
    double x = (double)wp->dsm_mps * (double)wp->dsm_mps;
    int i;
    for (i = 0; i < wp->n; ++i) {
        u = wp->u[i] > u ? wp->u[i] : u;
    }
    if (k + 1 < g->n && g->K[k + 1].lo <= g->K[k + 1].hi) {
        double xk = g->K[k + 1].hi + 2.0 * pass_ds(g, k) * g->cfg.options.sdd_box_mps2;
        x = xk < x ? xk : x;
    }
    d = sqrt(x > 0.0 ? x : 0.0) * t + 0.5 * u * t * t;
    return d < d_max ? d : d_max;
}

/* Cut out (point k's FSA) to the hold-robust FSA (docs/model.md
 * §Hold-robust FSA): the states whose sdd, held from k, lands inside the
 * FSA of every window point j up to D_k ahead that it reaches (j = k + 1
 * always, which it must reach: TOPP-RA's first-order interpolation),
 * x_j = x + 2 (s_j - s_k) u; one that stops short of j >= k + 2 is not
 * held to j (fsa_polygon_clip_held's reached). The distances are the
 * pass's own steps (pass_ds), summed from k, so that a kept node's
 * polygon comes out the same bit for bit. A clip that would overflow the
 * polygon empties it (the point is then impassable: conservative). */
static void hold_cut(const fsa_governor *g, int k, fsa_polygon *out)
{
    fsa_polygon ahead;
    double reach = hold_reach(g, k), d = 0.0;
    int j;
    for (j = k + 1; j < g->n && out->n > 0; ++j) {
        d += pass_ds(g, j - 1);
        if (j > k + 1 && d > reach) {
            break;
        }
        stored_polygon(win_at(g, j), &ahead);
        if (fsa_polygon_clip_held(out, &ahead, d, j > k + 1, HOLD_EPS) != FSA_OK) {
            out->n = 0;
        }
    }
}
#endif

/* The polygon of window point k the pass, the cap and the accelerations
 * use: its kept FSA, hold-robust with hold_us > 0 (over the window's
 * points 0 .. g->n - 1). */
static void window_polygon(const void *ctx, int k, fsa_polygon *out)
{
    const fsa_governor *g = (const fsa_governor *)ctx;
    stored_polygon(win_at(g, k), out);
#if FSA_GOV_HOLD_ROBUST
    if (g->cfg.hold_us > 0) {
        hold_cut(g, k, out);
    }
#endif
}

/* The pass's ds from window point k to k + 1, m. With kept nodes the CG
 * distance seg of node j1 + k (k >= 1), not the difference of the summed
 * arc lengths: those move in their last bits with the vehicle (s_1 = its
 * distance to node j1), seg does not, so K of a node is a function of the
 * nodes from it to the window's end alone and can be kept. Point 0's ds is
 * s_1 - s_0 in both. */
static double pass_ds(const void *ctx, int k)
{
    const fsa_governor *g = (const fsa_governor *)ctx;
#if FSA_GOV_INCREMENTAL
    if (k >= 1) {
        return g->node[node_slot(g->j1 + k) - 1].seg_m;
    }
#endif
    return win_at(g, k + 1)->s_m - win_at(g, k)->s_m;
}

#if FSA_GOV_HOLD_ROBUST && FSA_GOV_INCREMENTAL
/* The highest node whose hold-robust polygon (hold_cut) reads only nodes
 * up to lim (the last node unchanged and in both passes' windows): node k
 * reads k + 1 and every node within D_k <= hold_reach_max of it, so k
 * qualifies once nodes k + 1 .. lim span more than that (1 um over, for
 * the other order of the sum here); INT32_MIN if none from j1 does. */
static int32_t hold_top(const fsa_governor *g, int32_t lim)
{
    double d = 0.0, d_max = hold_reach_max(g) + 1e-6;
    int32_t k;
    for (k = lim - 1; k >= g->j1; --k) {
        d += g->node[node_slot(k + 1) - 1].seg_m;
        if (d > d_max) {
            return k;
        }
    }
    return INT32_MIN;
}
#endif

/* Move the last pass's K of nodes j1 .. to their window points now (node
 * j at point 1 + j - j1); returns the window point below which they may be
 * reused (the nodes there unchanged, below both passes' ends), 0 if none. */
static int pass_reuse(fsa_governor *g, int n, int32_t pass_j1, int32_t dirty_lo)
{
#if FSA_GOV_INCREMENTAL
    int32_t j_end = g->j1 + n - 2, j_top, j_prev_end;
    if (pass_j1 == INT32_MIN || g->j1 < pass_j1) {
        return 0;
    }
    j_prev_end = pass_j1 + g->pass_n - 2;
    /* Reusable: nodes below the first evaluated one, and below both ends
     * (the terminal point's K is the terminal set's). */
    j_top = j_end < j_prev_end ? j_end : j_prev_end;
#if FSA_GOV_HOLD_ROBUST
    if (g->cfg.hold_us > 0) {
        j_top = hold_top(g, dirty_lo - 1 < j_top ? dirty_lo - 1 : j_top);
    } else
#endif
    {
        j_top = dirty_lo - 1 < j_top - 1 ? dirty_lo - 1 : j_top - 1;
    }
    if (j_top < g->j1) {
        return 0;
    }
    if (g->j1 > pass_j1) {
        memmove(&g->K[1], &g->K[1 + (g->j1 - pass_j1)],
                (size_t)(j_top - g->j1 + 1) * sizeof g->K[0]);
    }
    return 1 + (int)(j_top - g->j1) + 1;
#else
    (void)g;
    (void)n;
    (void)pass_j1;
    (void)dirty_lo;
    return 0;
#endif
}

/* Backward pass over window points 0..n-1 into g->K (fsa_reach_pass:
 * fsa_reach_profile's restarts before each impassable point, with the ds
 * of pass_ds); returns the points kept (an impassable point ends the
 * window before it). With kept K (pass_reuse) it runs from the end down
 * to the first reusable point whose K comes out bit for bit as kept:
 * every K below is then the same function of the same inputs. */
static int backward(fsa_governor *g, int n, double x_end, int32_t pass_j1, int32_t dirty_lo,
                    int *impassable)
{
    fsa_reach_steps w;
    int k, end = 0, steps = 0;
    *impassable = 0;
    if (n < 1) {
        return 0;
    }
    for (k = 0; k + 1 < n; ++k) {
        if (!(win_at(g, k + 1)->s_m > win_at(g, k)->s_m)) {
            return 0; /* as fsa_reach_backward's FSA_E_ARG */
        }
    }
    w.ctx = g;
    w.polygon = window_polygon;
    w.ds = pass_ds;
    w.kept_lo = 1;
    w.kept_hi = n > 1 ? pass_reuse(g, n, pass_j1, dirty_lo) : 0;
    if (fsa_reach_pass(&w, n, x_end, g->K, &end, &steps) != FSA_OK) {
        return 0;
    }
#if FSA_GOV_INCREMENTAL
    g->n_pass_steps += steps;
#endif
    *impassable = end < n;
#if FSA_GOV_INCREMENTAL
    if (!*impassable && g->has_plan) {
        g->pass_j1 = g->j1;
        g->pass_n = n;
    }
#endif
    return end;
}

/* The polygon of window point k for a state at sd^2 x that may be over
 * it (the accelerations allowed, the worst ones, the vehicle's own
 * slice): the hold-robust one where it holds x, the point's own FSA above
 * its top. A state faster than any held motion allows is past every
 * promise (OVERSPEED): it brakes as hard as its own point allows, not as
 * the weakest point within its hold does (the hold-robust polygon's top:
 * on the road bump that kept the vehicle faster for longer, 4 violations
 * at 150 ms against 0; braking no harder than every point within the hold
 * allows at rest was worse too, 5: docs/results.md 9.12). Without the
 * hold, window_polygon's. */
static void polygon_for(const fsa_governor *g, int k, double x, fsa_polygon *out)
{
    window_polygon(g, k, out);
#if FSA_GOV_HOLD_ROBUST
    if (g->cfg.hold_us > 0 && !(x <= fsa_polygon_max_x(out, NULL, NULL))) {
        stored_polygon(win_at(g, k), out);
    }
#else
    (void)x;
#endif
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
static void binding(fsa_governor *g, int n, fsa_reason end_reason, int k_from,
                    fsa_governor_output *out)
{
    int k;
    double v2 = g->cfg.vehicle.v_max_mps * g->cfg.vehicle.v_max_mps;
    for (k = 0; k < n; k = k == 0 ? k_from : k + 1) {
        double top = (double)win_at(g, k)->dsm_mps * (double)win_at(g, k)->dsm_mps;
        if (g->K[k].hi >= limit_x(g, k, top) * (1.0 - 1e-5) - 1e-9) {
            out->binding_s_m = win_at(g, k)->s_m;
            out->binding_plane = win_at(g, k)->dsm_plane;
            out->reason = top >= v2 * (1.0 - 1e-6) ? FSA_REASON_NONE : FSA_REASON_DSM;
            break;
        }
    }
#if FSA_GOV_INCREMENTAL
    g->bind_j = g->j1 + (int32_t)k - 1;
#endif
    if (k >= n) {
        out->binding_s_m = out->window_end_s_m;
        out->binding_plane = FSA_LIMIT_NONE;
        out->reason = end_reason;
    }
}

/* Where the binding walk goes on after point 0: past the points whose
 * test is the last update's. K[1 .. n - steps] are the last pass's, of
 * nodes not evaluated since (pass_reuse; the pass stops at a kept K that
 * comes out the same and jumps to point 0), so their FSAs and K are those
 * that update's walk found not binding from its first node up to bind_j:
 * the same test, the same answer. */
static int walk_from(const fsa_governor *g, int n, int32_t pass_j1, int32_t bind_j)
{
#if FSA_GOV_INCREMENTAL
    int32_t k_hi;
    if (pass_j1 == INT32_MIN || bind_j == INT32_MIN || g->j1 < pass_j1) {
        return 1;
    }
    k_hi = (int32_t)n - g->n_pass_steps;
    k_hi = bind_j - g->j1 < k_hi ? bind_j - g->j1 : k_hi;
    return k_hi >= 1 ? (int)k_hi + 1 : 1;
#else
    (void)g;
    (void)n;
    (void)pass_j1;
    (void)bind_j;
    return 1;
#endif
}

/* The accelerations allowed at window point k with sd^2 x0, ds before
 * point k + 1 (now: k = 0, x0 = v^2, the whole first segment), and the
 * overspeed case (forced by over: the state left a K on its way there).
 * own: the slice of the vehicle's own point at its own speed (own_slice)
 * where (k, x0) is another state (the predicted one, latency_output); NULL
 * where it is that state (its slice is the one taken here) or the slice
 * is empty. */
static void accel_at(const fsa_governor *g, int n, int k, double x0, double ds, int over,
                     const fsa_interval *own, fsa_governor_output *out)
{
    fsa_polygon om;
    fsa_interval next;
    double lo, hi, top;
    polygon_for(g, k, x0, &om);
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
     * ends: an inverted interval would promise nothing.
     * Where the top is an apex (one point, not an edge as the v_max box's
     * is) the slice there allows one sdd only: that one-point interval is a
     * frame no grid point fits (sent as a STOP: full brakes in a turn, which
     * lifted the tricycle on flat-circle, docs/results.md section 9), so the
     * slice is taken at the cap K_k.hi (< top), the speed to brake to.
     * Where the slice is accelerations only but the FSA holds sdd = 0 at
     * lower speeds (the tricycle's near the top of a turn's FSA:
     * accelerating loads the rear pair), every admissible motion runs on to
     * the top and past it: the vehicle holds its speed instead (flat-circle:
     * intervals of [1.2, 2.5] m/s^2 took it from 6.1 to 6.5 m/s, past the
     * exact top 6.26, and tipped it).
     * Where these leave no braking at the state taken here (the predicted
     * one) but the vehicle's own point allows some at its own speed (own),
     * the range is that point's braking [lo, min(hi, 0)]: a hold keeps the
     * vehicle over caps that fall to a stop ahead until only braking
     * harder than the FSA allows is left (flat-circle, docs/results.md
     * section 9.5: 30 hold frames over caps falling 5.98 -> 2.77 m/s, then
     * -6.01 m/s^2 and a wheel off). */
    out->flags |= FSA_GOV_F_OVERSPEED;
    top = fsa_polygon_max_x(&om, NULL, NULL);
    x0 = x0 < top ? x0 : top;
    if (!fsa_polygon_u_range_at(&om, x0, 1e-9 * (1.0 + x0), &lo, &hi)) {
        lo = hi = 0.0;
    } else if (hi - lo < 1e-6 * (1.0 + fabs(lo)) && g->K[k].hi < top) {
        /* the top is an apex, not an edge (the v_max box's is one) */
        x0 = g->K[k].hi > 0.0 ? g->K[k].hi : 0.0;
        if (!fsa_polygon_u_range_at(&om, x0, 1e-9 * (1.0 + x0), &lo, &hi)) {
            lo = hi = 0.0;
        }
    }
    if (lo >= 0.0 && own != NULL && own->lo < 0.0) {
        out->sdd_min_mps2 = own->lo;
        out->sdd_max_mps2 = own->hi < 0.0 ? own->hi : 0.0;
        return;
    }
    /* (next only takes the x-range: it is not used past this point) */
    if (lo > 0.0 && fsa_polygon_x_range_at(&om, 0.0, 1e-9, &next.lo, &next.hi)) {
        lo = 0.0;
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
    polygon_for(g, k, x, &p);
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
        double top, ds = win_at(g, k + 1)->s_m - win_at(g, k)->s_m, u = worst_sdd(g, k, x, &top);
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
            w = (p->s_m - win_at(g, k)->s_m) / ds;
            p->over |= x > (1.0 - w) * g->K[k].hi + w * g->K[k + 1].hi;
            t = 0.0;
            break;
        }
        t -= dt;
        x = x1;
        ++k;
        p->s_m = win_at(g, k)->s_m;
        take_point(g, k, p);
        p->over |= x > g->K[k].hi;
    }
    /* Still moving at the window's end: beyond what is vouched for. */
    p->over |= t > 0.0 && x > 0.0;
    p->k = k;
    p->x = x;
}

/* The slice of point 0's FSA at the pose's own sd^2 x0 (at its top beyond
 * it): what the vehicle's own point allows at its own speed; 0 if empty. */
static int own_slice(const fsa_governor *g, double x0, fsa_interval *own)
{
    fsa_polygon p;
    double top;
    polygon_for(g, 0, x0, &p);
    top = fsa_polygon_max_x(&p, NULL, NULL);
    x0 = x0 < top ? x0 : top;
    return fsa_polygon_u_range_at(&p, x0, 1e-9 * (1.0 + x0), &own->lo, &own->hi);
}

/* Narrow [sdd_min, sdd_max] to the vehicle's own point's slice own, unless
 * that leaves nothing. The predicted state is the fastest and farthest the
 * vehicle can be when it obeys; a vehicle that did not accelerate flat out
 * is behind it, nearer the pose, so the interval must hold there too
 * (hill-crater: the predicted point 1.5 m up the path allowed 7.2 m/s^2
 * where the vehicle's own point allowed under 7.0). An overspeed braking
 * range accel_at took from own is inside own already. */
static void within_point0(const fsa_interval *own, fsa_governor_output *out)
{
    double lo = own->lo > out->sdd_min_mps2 ? own->lo : out->sdd_min_mps2;
    double hi = own->hi < out->sdd_max_mps2 ? own->hi : out->sdd_max_mps2;
    if (lo <= hi) {
        out->sdd_min_mps2 = lo;
        out->sdd_max_mps2 = hi;
    }
}

/* The cap and accelerations for the predicted state (latency > 0). */
static void latency_output(const fsa_governor *g, int n, const fsa_vehicle_state *st,
                           int64_t now_us, fsa_governor_output *out)
{
    predicted p;
    fsa_interval own;
    int has_own;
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
    ds = p.k + 1 < n ? win_at(g, p.k + 1)->s_m - p.s_m : 0.0;
    if (!(ds > 1e-9)) {
        ds = p.k + 1 < n ? win_at(g, p.k + 1)->s_m - win_at(g, p.k)->s_m : 1.0;
    }
    has_own = own_slice(g, st->speed_mps * st->speed_mps, &own);
    accel_at(g, n, p.k, p.x, ds, p.over, has_own ? &own : NULL, out);
    if (has_own) {
        within_point0(&own, out);
    }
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
    int32_t dirty_lo, dirty_hi; /* nodes evaluated this update (sweep) */
    fsa_reason end_reason;/* why the window ends (HORIZON if it does not) */
    uint32_t flags;
} sweep_result;

/* Whether the vehicle of st has left the plan of track tr (its start
 * there, x0_m y0_m psi0_rad, the plan's point nearest it): its CG farther
 * than FSA_GOV_PLAN_MAX_OFFSET_M from it, or heading the other way (more
 * than 90 deg off the plan's heading). */
static int off_plan(const fsa_track *tr, const fsa_vehicle_state *st)
{
    return hypot(st->x_m - tr->x0_m, st->y_m - tr->y0_m) > FSA_GOV_PLAN_MAX_OFFSET_M ||
           cos(st->psi_rad - tr->psi0_rad) < 0.0;
}

/* Pose and evaluate the window of state st; 0 if no track can be made.
 * A plan the vehicle has left (off_plan) is dropped: the window's FSAs
 * would be those of terrain it is not on (a rolled-over plant drove 25 m
 * beside its plan under caps for the plan's terrain: docs/results.md 9.8);
 * the update follows the vehicle's arc instead, as without a plan, until
 * fsa_governor_set_plan sets one again. */
static int sweep_window(fsa_governor *g, const fsa_vehicle_state *st, int64_t now_us,
                        sweep_result *res)
{
    sweep w;
    int32_t j1, j_last;
    fsa_status ts;
    w.g = g;
    w.now_us = now_us;
    ts = fsa_track_init(&w.track, st, g->has_plan ? &g->plan : NULL, g->cfg.step_m,
                        g->cfg.horizon_m, g->cfg.max_points);
    if (!g->has_plan && ts != FSA_OK) {
        return 0;
    }
    /* With the state (state_valid) and the config (fsa_governor_config_check)
     * checked, a plan's track fails only where the plan cannot be evaluated
     * at the vehicle: left, as a plan the vehicle is off. */
    if (g->has_plan && (ts != FSA_OK || off_plan(&w.track, st))) {
        g->has_plan = 0;
        if (fsa_track_init(&w.track, st, NULL, g->cfg.step_m, g->cfg.horizon_m,
                           g->cfg.max_points) != FSA_OK) {
            return 0;
        }
    }
    w.flags = g->has_plan ? FSA_GOV_F_PLAN : 0u;
    if (fsa_track_nodes(&w.track, g->cfg.horizon_m, g->cfg.max_points, &j1, &j_last,
                        &w.j_end) != FSA_OK) {
        return 0;
    }
    if (!g->has_plan) {
        /* The arc starts at the vehicle: every node moves with it, so none
         * is kept from one update to the next. */
        fsa_governor_invalidate(g);
    }
    run_sweep(&w, j1, j_last);
    res->n_track = 1 + (j_last >= j1 ? j_last - j1 + 1 : 0);
    if (w.end_reason == FSA_REASON_NONE) {
        w.end_reason = g->has_plan && j_last == w.j_end &&
                               g->plan.length_m - w.track.s0_m < g->cfg.horizon_m - 1e-9
                           ? FSA_REASON_PLAN_END : FSA_REASON_HORIZON;
    }
    res->n_eval = w.n_eval;
    res->dirty_lo = w.dirty_lo;
    res->dirty_hi = w.dirty_hi;
    res->end_reason = w.end_reason;
    res->flags = w.flags;
    return 1;
}

fsa_status fsa_governor_update(fsa_governor *g, const fsa_vehicle_state *st, int64_t now_us,
                               fsa_governor_output *out)
{
    sweep_result w;
    int n, impassable, full;
    int32_t pass_j1 = INT32_MIN, bind_j = INT32_MIN;
    if (g == NULL || st == NULL || out == NULL) {
        return FSA_E_ARG;
    }
#if FSA_GOV_INCREMENTAL
    /* The last pass's K (and its walk's answers) are reusable only by the
     * pass that follows its sweep: an update that ends before drops them. */
    pass_j1 = g->pass_j1;
    g->pass_j1 = INT32_MIN;
    bind_j = g->bind_j;
    g->bind_j = INT32_MIN;
    g->n_posed = 0;
    g->n_pass_steps = 0;
#endif
    memset(out, 0, sizeof *out);
    out->binding_plane = FSA_LIMIT_NONE;
    g->n = 0;
    g->n_evaluated = 0;
    if (!state_valid(st)) {
        stop(out, FSA_REASON_INVALID_POSE, 0u, 0.0);
        return FSA_OK;
    }
    if (older_than(now_us, st->stamp_us, g->cfg.pose_max_age_us) ||
        older_than(st->stamp_us, now_us, FUTURE_TOL_US)) {
        stop(out, FSA_REASON_STALE_POSE, FSA_GOV_F_STALE_POSE, 0.0);
        return FSA_OK;
    }
    {
        int32_t gx0 = g->map.gx0, gy0 = g->map.gy0;
        (void)fsa_terrain_recenter(&g->map, st->x_m, st->y_m);
#if FSA_GOV_INCREMENTAL
        if (g->map.gx0 != gx0 || g->map.gy0 != gy0) {
            g->moved_seq = g->map.seq;
        }
#else
        (void)gx0;
        (void)gy0;
#endif
    }
    if (!sweep_window(g, st, now_us, &w)) {
        stop(out, FSA_REASON_INVALID_POSE, 0u, 0.0);
        return FSA_OK;
    }
    out->flags |= w.flags;
    if (!g->has_plan) {
        pass_j1 = INT32_MIN; /* a plan dropped by the sweep (off_plan): its pass is not the arc's */
    }
    full = w.end_reason == FSA_REASON_HORIZON && w.n_eval == w.n_track;
    g->n = w.n_eval; /* the points the pass's polygons may read (hold_cut) */
    n = backward(g, w.n_eval, full ? g->cfg.x_end_m2ps2 : 0.0, pass_j1, w.dirty_lo, &impassable);
    if (impassable) {
        w.end_reason = FSA_REASON_IMPASSABLE;
    }
    if (n < w.n_track) {
        out->flags |= FSA_GOV_F_TRUNCATED | flag_of(w.end_reason);
    }
    g->n = n;
    out->n_points = n;
    out->window_end_s_m = n > 0 ? win_at(g, n - 1)->s_m : 0.0;
    if (n < 2) {
        /* Nothing ahead can be vouched for: the vehicle's own point failed. */
        stop(out, w.end_reason, flag_of(w.end_reason), 0.0);
        return FSA_OK;
    }
    out->cap_mps = sqrt(g->K[0].hi > 0.0 ? g->K[0].hi : 0.0);
    if (out->cap_mps > g->cfg.vehicle.v_max_mps) {
        out->cap_mps = g->cfg.vehicle.v_max_mps;
    }
    binding(g, n, w.end_reason, walk_from(g, n, pass_j1, bind_j), out);
    out->predicted_speed_mps = st->speed_mps;
    if (g->cfg.actuation_latency_us > 0) {
        latency_output(g, n, st, now_us, out);
        return FSA_OK;
    }
    accel_at(g, n, 0, st->speed_mps * st->speed_mps, win_at(g, 1)->s_m - win_at(g, 0)->s_m, 0,
             NULL, out);
    return FSA_OK;
}
