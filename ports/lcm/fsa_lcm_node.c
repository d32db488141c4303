/* LCM message validation and the control tick (see fsa_lcm_node.h). */
#include "fsa_lcm_node.h"

#include <math.h>
#include <string.h>

#define TILE_MAX 32

/* The status message describes its enumerated fields itself (constants in
 * governor_status_t.lcm, for Python, Java and lcm-spy users); the core's
 * enums must keep those values. A mismatch fails the build (C99: an array
 * of negative size). */
#define TIE(c_value, lcm_name) typedef char tie_##lcm_name[(c_value) == FSA_LCM_STATUS_(lcm_name) ? 1 : -1]
TIE(FSA_REASON_NONE, REASON_NONE);
TIE(FSA_REASON_DSM, REASON_DSM);
TIE(FSA_REASON_HORIZON, REASON_HORIZON);
TIE(FSA_REASON_PLAN_END, REASON_PLAN_END);
TIE(FSA_REASON_UNKNOWN_TERRAIN, REASON_UNKNOWN_TERRAIN);
TIE(FSA_REASON_STALE_TERRAIN, REASON_STALE_TERRAIN);
TIE(FSA_REASON_EMPTY_FSA, REASON_EMPTY_FSA);
TIE(FSA_REASON_IMPASSABLE, REASON_IMPASSABLE);
TIE(FSA_REASON_STALE_POSE, REASON_STALE_POSE);
TIE(FSA_REASON_INVALID_POSE, REASON_INVALID_POSE);
TIE(FSA_REASON_POSE_SOLVE, REASON_POSE_SOLVE);
TIE(FSA_REASON_MODEL, REASON_MODEL);
TIE(FSA_REASON_CAPACITY, REASON_CAPACITY);
TIE(FSA_REASON_INTERNAL, REASON_INTERNAL);
typedef char last_reason_has_its_constant[FSA_REASON_LAST == FSA_LCM_STATUS_(REASON_INTERNAL) ? 1 : -1];
TIE(FSA_GOV_F_STOP, FLAG_STOP);
TIE(FSA_GOV_F_OVERSPEED, FLAG_OVERSPEED);
TIE(FSA_GOV_F_TRUNCATED, FLAG_TRUNCATED);
TIE(FSA_GOV_F_UNKNOWN_AHEAD, FLAG_UNKNOWN_AHEAD);
TIE(FSA_GOV_F_STALE_TERRAIN, FLAG_STALE_TERRAIN);
TIE(FSA_GOV_F_EMPTY_AHEAD, FLAG_EMPTY_AHEAD);
TIE(FSA_GOV_F_STALE_POSE, FLAG_STALE_POSE);
TIE(FSA_GOV_F_PLAN, FLAG_PLAN);
TIE(FSA_GOV_F_REDUCED, FLAG_REDUCED);
TIE(FSA_GOV_F_INEXACT, FLAG_INEXACT);
TIE(FSA_GOV_F_KINK, FLAG_KINK);
TIE(FSA_LIMIT_NONE, PLANE_NONE);
TIE(FSA_PLANE_PITCH, PLANE_PITCH);
TIE(FSA_PLANE_ROLL, PLANE_ROLL);
TIE(FSA_PLANE_YAW, PLANE_YAW);
TIE(FSA_LIMIT_EXACT3D, PLANE_EXACT3D);
TIE(FSA_MODEL_QUASI3D, MODEL_QUASI3D);
TIE(FSA_MODEL_EXACT3D, MODEL_EXACT3D);
typedef char rejections_fit_the_status[FSA_REJ_COUNT <= 16 ? 1 : -1];

static const char *const reject_names[FSA_REJ_COUNT] = {
    "decode", "nonfinite", "quaternion", "future", "too_old", "out_of_order",
    "jump", "speed", "tile_size", "resolution", "lattice", "path", "variance"};

const char *fsa_lcm_reject_name(int r)
{
    return r >= 0 && r < FSA_REJ_COUNT ? reject_names[r] : "?";
}

/* What a user should look at first when a channel's messages are all
 * rejected for this reason (the daemon's and the replay's diagnostics). */
static const char *const reject_hints[] = {
    "not this message type: check [lcm] pose_channel/tile_channel/path_channel and the "
    "publisher's LCM types (package fsa_lcm)",
    "the publisher sends NaN or infinity",
    "orientation is not a unit (w, x, y, z) quaternion ([limits] quat_tol)",
    "clock mismatch: stamps ahead of this clock; replaying a log (lcm-logplayer), run "
    "fsa-governor --clock log ([limits] future_tolerance_ms)",
    "clock mismatch: stamps older than the age limits by this clock; replaying a log "
    "(lcm-logplayer), run fsa-governor --clock log ([limits] pose_max_age_ms, "
    "terrain_max_age_ms, plan_max_age_ms)",
    "poses arrive out of order (two publishers on the channel?)",
    "the position jumps more than 1.5 v_max dt + [limits] max_jump_m",
    "speed negative or above 1.5 [vehicle] v_max",
    "tile nx, ny must be 1..32",
    "resolution mismatch: the tiles' resolution is not [map] cell_m; set [map] cell_m to it",
    "lattice mismatch: tile origins are not on the map's lattice (multiples of [map] cell_m); "
    "set [map] cell_m to the tiles' grid",
    "path: n = 0 or 2..64 vertices, none repeated",
    "tile variance: each cell's variance must be >= 0 and finite (NaN: unknown)"};
/* one hint per reason: a new reason without its hint fails the build */
typedef char every_reason_has_a_hint[sizeof reject_hints / sizeof reject_hints[0] ==
                                             (size_t)FSA_REJ_COUNT ? 1 : -1];

const char *fsa_lcm_reject_hint(int r)
{
    return r >= 0 && r < FSA_REJ_COUNT ? reject_hints[r] : "?";
}

const char *fsa_lcm_kind_name(fsa_lcm_kind k)
{
    return k == FSA_LCM_POSE ? "pose" : k == FSA_LCM_TILE ? "tile" : "path";
}

fsa_lcm_node_config fsa_lcm_node_config_default(void)
{
    fsa_lcm_node_config c;
    c.gov = fsa_governor_config_default();
    c.future_tol_us = 50000;
    c.plan_max_age_us = 1000000;
    c.quat_tol = 1e-3;
    c.max_jump_m = 2.0;
    return c;
}

fsa_status fsa_lcm_node_init_abi(fsa_lcm_node *n, size_t size, uint32_t signature,
                                 const fsa_lcm_node_config *cfg)
{
    fsa_status st;
    if (size != sizeof(fsa_lcm_node) || fsa_build_check(signature) != FSA_OK) {
        return FSA_E_ABI;
    }
    if (n == NULL || cfg == NULL || cfg->future_tol_us < 0 || cfg->plan_max_age_us < 0 ||
        !(cfg->quat_tol > 0.0) ||
        !(cfg->max_jump_m >= 0.0) || !isfinite(cfg->max_jump_m)) {
        return FSA_E_ARG;
    }
    memset(n, 0, sizeof *n);
    n->cfg = *cfg;
    /* Validate the governor config now (the map is placed later). */
    st = fsa_governor_init(&n->gov, &cfg->gov, 0.0, 0.0);
    return st;
}

/* Place the map centred as near (x, y) as the world lattice allows (the
 * grid rule of fsa_governor_init). A position so far out that the map's
 * origin overflows (beyond 1e307 m) keeps the map fsa_lcm_node_init made:
 * its terrain stays unknown there, so the governor stops. */
static void place_map(fsa_lcm_node *n, double x, double y)
{
    (void)fsa_governor_init(&n->gov, &n->cfg.gov, x, y);
    n->map_ready = 1;
}

static int reject(fsa_lcm_node *n, fsa_lcm_kind kind, fsa_lcm_reject why)
{
    n->rejected[why]++;
    n->rejected_kind[kind]++;
    n->last_reject[kind] = why;
    return -1;
}

static int all_finite(const double *v, int k)
{
    int i;
    for (i = 0; i < k; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

/* now - utime > max_age (max_age >= 0). Differences in uint64_t: a stamp
 * may be any int64, and now - utime would overflow for one far in the past
 * (or now + tol near the end). */
static int older_than(int64_t utime, int64_t now_us, int64_t max_age)
{
    return utime < now_us && (uint64_t)now_us - (uint64_t)utime > (uint64_t)max_age;
}

/* Timestamp rule shared by every message: not from the future, not older
 * than max_age. Returns the reason or -1 if fine. */
static int stamp_rule(const fsa_lcm_node *n, int64_t utime, int64_t now_us, int64_t max_age)
{
    if (utime > now_us && (uint64_t)utime - (uint64_t)now_us > (uint64_t)n->cfg.future_tol_us) {
        return FSA_REJ_FUTURE;
    }
    if (older_than(utime, now_us, max_age)) {
        return FSA_REJ_TOO_OLD;
    }
    return -1;
}

static int pose_rules(const fsa_lcm_node *n, const fsa_lcm_pose_t *p, int64_t now_us)
{
    const double *q = p->orientation;
    double qn, scalars[2];
    int r;
    scalars[0] = p->speed;
    scalars[1] = p->yaw_rate;
    if (!all_finite(p->position, 3) || !all_finite(q, 4) || !all_finite(scalars, 2)) {
        return FSA_REJ_NONFINITE;
    }
    qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (fabs(qn - 1.0) > n->cfg.quat_tol) {
        return FSA_REJ_QUATERNION;
    }
    if (p->speed < 0.0 || p->speed > 1.5 * n->cfg.gov.vehicle.v_max_mps) {
        return FSA_REJ_SPEED;
    }
    if ((r = stamp_rule(n, p->utime, now_us, n->cfg.gov.pose_max_age_us)) >= 0) {
        return r;
    }
    if (n->have_pose && now_us - n->state.stamp_us <= n->cfg.gov.pose_max_age_us) {
        /* Against a fresh previous pose: in order, and no teleporting. */
        double dt = (double)(p->utime - n->state.stamp_us) * 1e-6;
        double d = hypot(p->position[0] - n->state.x_m, p->position[1] - n->state.y_m);
        if (p->utime < n->state.stamp_us) {
            return FSA_REJ_OUT_OF_ORDER;
        }
        if (d > n->cfg.gov.vehicle.v_max_mps * 1.5 * dt + n->cfg.max_jump_m) {
            return FSA_REJ_JUMP;
        }
    }
    return -1;
}

static int handle_pose(fsa_lcm_node *n, const void *data, int len, int64_t now_us)
{
    fsa_lcm_pose_t p;
    const double *q;
    int r;
    if (fsa_lcm_pose_t_decode(data, 0, len, &p) != len) {
        return reject(n, FSA_LCM_POSE, FSA_REJ_DECODE);
    }
    if ((r = pose_rules(n, &p, now_us)) >= 0) {
        return reject(n, FSA_LCM_POSE, (fsa_lcm_reject)r);
    }
    if (!n->map_ready) {
        place_map(n, p.position[0], p.position[1]);
    }
    q = p.orientation; /* (w, x, y, z): yaw of the ZYX decomposition */
    n->state.stamp_us = p.utime;
    n->state.x_m = p.position[0];
    n->state.y_m = p.position[1];
    n->state.psi_rad = atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
    n->state.speed_mps = p.speed;
    n->state.yaw_rate_rps = p.yaw_rate;
    n->have_pose = 1;
    n->accepted[FSA_ACC_POSES]++;
    return 0;
}

static int tile_rules(const fsa_lcm_node *n, const fsa_lcm_heightmap_tile_t *t, int64_t now_us)
{
    int i, j, r;
    if (t->nx < 1 || t->ny < 1 || t->nx > TILE_MAX || t->ny > TILE_MAX) {
        return FSA_REJ_TILE_SIZE;
    }
    if (!isfinite(t->resolution) || !all_finite(t->origin, 2)) {
        return FSA_REJ_NONFINITE;
    }
    if (!(fabs(t->resolution - n->cfg.gov.cell_m) <= 1e-9 * n->cfg.gov.cell_m)) {
        return FSA_REJ_RESOLUTION;
    }
    for (j = 0; j < t->ny; ++j) {
        for (i = 0; i < t->nx; ++i) {
            float h = t->heights[i + TILE_MAX * j], v = t->variance[i + TILE_MAX * j];
            if (isinf(h)) {
                return FSA_REJ_NONFINITE; /* NaN is "unknown"; infinity is an error */
            }
            if (!isnan(v) && !(v >= 0.0f && isfinite(v))) {
                return FSA_REJ_VARIANCE; /* NaN is "unknown"; < 0 or inf is an error */
            }
        }
    }
    if ((r = stamp_rule(n, t->utime, now_us, n->cfg.gov.terrain_max_age_us)) >= 0) {
        return r;
    }
    return -1;
}

static int handle_tile(fsa_lcm_node *n, const void *data, int len, int64_t now_us)
{
    fsa_tile tile;
    float packed[TILE_MAX * TILE_MAX], packed_var[TILE_MAX * TILE_MAX];
    int i, j, r, placed;
    if (fsa_lcm_heightmap_tile_t_decode(data, 0, len, &n->tile) != len) {
        return reject(n, FSA_LCM_TILE, FSA_REJ_DECODE);
    }
    if ((r = tile_rules(n, &n->tile, now_us)) >= 0) {
        return reject(n, FSA_LCM_TILE, (fsa_lcm_reject)r);
    }
    placed = !n->map_ready;
    if (placed) {
        place_map(n, n->tile.origin[0], n->tile.origin[1]);
    }
    /* The message's rows are 32 wide; the core's tile is nx wide. */
    for (j = 0; j < n->tile.ny; ++j) {
        for (i = 0; i < n->tile.nx; ++i) {
            packed[i + n->tile.nx * j] = n->tile.heights[i + TILE_MAX * j];
            packed_var[i + n->tile.nx * j] = n->tile.variance[i + TILE_MAX * j];
        }
    }
    tile.nx = n->tile.nx;
    tile.ny = n->tile.ny;
    tile.cell_m = n->tile.resolution;
    tile.x0_m = n->tile.origin[0];
    tile.y0_m = n->tile.origin[1];
    tile.stamp_us = n->tile.utime;
    tile.h = packed;
    tile.var = packed_var;
    if (fsa_governor_ingest(&n->gov, &tile, NULL) != FSA_OK) {
        if (placed) {
            /* Undo the placement: a rejected message changes nothing (the
             * governor as fsa_lcm_node_init left it). */
            (void)fsa_governor_init(&n->gov, &n->cfg.gov, 0.0, 0.0);
            n->map_ready = 0;
        }
        return reject(n, FSA_LCM_TILE, FSA_REJ_LATTICE);
    }
    if (n->tile.utime > n->terrain_utime) {
        n->terrain_utime = n->tile.utime;
    }
    n->accepted[FSA_ACC_TILES]++;
    return 0;
}

static int handle_path(fsa_lcm_node *n, const void *data, int len, int64_t now_us)
{
    double xy[2 * 64];
    int i, r;
    const fsa_lcm_planned_path_t *p = &n->path;
    if (fsa_lcm_planned_path_t_decode(data, 0, len, &n->path) != len) {
        return reject(n, FSA_LCM_PATH, FSA_REJ_DECODE);
    }
    if (p->n < 0 || p->n == 1 || p->n > 64) {
        return reject(n, FSA_LCM_PATH, FSA_REJ_PATH);
    }
    if (!all_finite(p->x, p->n) || !all_finite(p->y, p->n)) {
        return reject(n, FSA_LCM_PATH, FSA_REJ_NONFINITE);
    }
    if ((r = stamp_rule(n, p->utime, now_us, n->cfg.plan_max_age_us)) >= 0) {
        return reject(n, FSA_LCM_PATH, (fsa_lcm_reject)r);
    }
    for (i = 0; i < p->n; ++i) {
        xy[2 * i] = p->x[i];
        xy[2 * i + 1] = p->y[i];
    }
    if (p->n > 0) {
        /* Fit on the side first: fsa_governor_set_plan clears the plan on
         * error, and a rejected message must change nothing. */
        fsa_spline sp;
        fsa_spline_knot knots[64];
        fsa_status fit = n->cfg.gov.plan_spline == FSA_SPLINE_LOCAL
                             ? fsa_spline_fit_local(&sp, knots, 64, xy, p->n, 0, 0, NULL)
                             : fsa_spline_fit(&sp, knots, 64, xy, p->n);
        if (fit != FSA_OK) {
            return reject(n, FSA_LCM_PATH, FSA_REJ_PATH); /* repeated vertices, a reversal (local) */
        }
    }
    if (fsa_governor_set_plan(&n->gov, xy, p->n) != FSA_OK) {
        return reject(n, FSA_LCM_PATH, FSA_REJ_PATH); /* not reached: the same fit succeeded */
    }
    n->plan_utime = p->n > 0 ? p->utime : 0;
    n->accepted[FSA_ACC_PATHS]++;
    return 0;
}

int fsa_lcm_node_handle(fsa_lcm_node *n, fsa_lcm_kind kind, const void *data, int len,
                        int64_t now_us)
{
    if (n == NULL || data == NULL || len < 0) {
        return -1;
    }
    switch (kind) {
    case FSA_LCM_POSE: return handle_pose(n, data, len, now_us);
    case FSA_LCM_TILE: return handle_tile(n, data, len, now_us);
    default: return handle_path(n, data, len, now_us);
    }
}

void fsa_lcm_node_tick(fsa_lcm_node *n, int64_t now_us, fsa_governor_output *out)
{
    if (n->gov.has_plan && older_than(n->plan_utime, now_us, n->cfg.plan_max_age_us)) {
        /* The planner went quiet: its last path no longer says where the
         * vehicle goes. Back to the extrapolated arc (n = 0 clears). */
        (void)fsa_governor_set_plan(&n->gov, NULL, 0);
        n->plans_expired++;
    }
    if (!n->have_pose || !n->map_ready) {
        memset(out, 0, sizeof *out);
        out->binding_plane = FSA_LIMIT_NONE;
        out->reason = FSA_REASON_STALE_POSE; /* no pose yet */
        out->flags = FSA_GOV_F_STOP | FSA_GOV_F_STALE_POSE;
        n->gov.n = 0;
        return;
    }
    (void)fsa_governor_update(&n->gov, &n->state, now_us, out);
}

void fsa_lcm_node_status(const fsa_lcm_node *n, const fsa_governor_output *out, int64_t now_us,
                         fsa_lcm_governor_status_t *msg)
{
    int k, m;
    memset(msg, 0, sizeof *msg);
    msg->utime = now_us;
    msg->cap = out->cap_mps;
    msg->sdd_min = out->sdd_min_mps2;
    msg->sdd_max = out->sdd_max_mps2;
    msg->binding_s = out->binding_s_m;
    msg->binding_plane = (int8_t)out->binding_plane;
    msg->model = (int8_t)n->gov.cfg.vehicle.model.kind;
    msg->reason = (int8_t)out->reason;
    msg->flags = (int32_t)out->flags;
    msg->pose_utime = n->have_pose ? n->state.stamp_us : 0;
    msg->terrain_utime = n->terrain_utime;
    msg->plan_utime = n->gov.has_plan ? n->plan_utime : 0;
    msg->plans_expired = (int32_t)n->plans_expired;
    for (k = 0; k < FSA_REJ_COUNT; ++k) {
        msg->rejected[k] = (int32_t)n->rejected[k];
    }
    for (k = 0; k < 3; ++k) {
        msg->accepted[k] = (int32_t)n->accepted[k];
    }
    /* The cap profile, subsampled evenly to at most 128 points. */
    m = n->gov.n;
    msg->n_profile = (int16_t)(m < 128 ? m : 128);
    for (k = 0; k < msg->n_profile; ++k) {
        int src = m <= 128 ? k : (int)((long)k * (m - 1) / 127);
        msg->profile_s[k] = (float)fsa_governor_point(&n->gov, src)->s_m;
        msg->profile_cap[k] = (float)fsa_governor_profile_cap(&n->gov, src);
    }
}
