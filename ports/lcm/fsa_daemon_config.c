/* The daemon's INI configuration (see fsa_daemon_config.h). */
#include "fsa_daemon_config.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

fsa_daemon_config fsa_daemon_config_default(void)
{
    fsa_daemon_config c;
    memset(&c, 0, sizeof c);
    c.node = fsa_lcm_node_config_default();
    c.rate_hz = 50.0;
    strcpy(c.pose_channel, "FSA_POSE");
    strcpy(c.tile_channel, "FSA_TILE");
    strcpy(c.path_channel, "FSA_PATH");
    strcpy(c.status_channel, "FSA_STATUS");
    strcpy(c.plan_spline, "natural");
    c.can_id = 0x3A0;
    c.can_data_id = 0x0FA5;
    c.can_period_ms = 20.0;
    /* A controller obeys a frame after its period, the bus and the brake's
     * actuation: 50 to 300 ms (issue 16); the governor predicts over it. */
    c.node.gov.actuation_latency_us = 100000;
    return c;
}

/* Millisecond keys are read as doubles and converted after parsing. */
typedef struct ms_fields {
    double pose_age, terrain_age, plan_age, future, latency, hold;
} ms_fields;

#define KEY(sec, nm, ty, ptr, sz) {sec, nm, ty, ptr, sz, 0}
#define DKEY(sec, nm, ptr) KEY(sec, nm, FSA_INI_DOUBLE, ptr, sizeof(double))
#define IKEY(sec, nm, ptr) KEY(sec, nm, FSA_INI_INT, ptr, sizeof(int))
#define SKEY(sec, nm, arr) KEY(sec, nm, FSA_INI_STRING, arr, sizeof(arr))

static int config_keys(fsa_daemon_config *c, fsa_ini_vehicle *iv, ms_fields *ms, int *nx,
                       int *ny, int *pts, fsa_ini_key *k, int cap)
{
    fsa_governor_config *g = &c->node.gov;
    int n = fsa_ini_vehicle_keys(iv, k, cap);
    const fsa_ini_key rest[] = {
        IKEY("map", "nx", nx), IKEY("map", "ny", ny), DKEY("map", "cell_m", &g->cell_m),
#if FSA_GOV_CONDITION
        DKEY("map", "terrain_confidence_k", &g->terrain_confidence_k),
        DKEY("map", "terrain_sigma", &g->terrain_sigma_m),
        DKEY("window", "path_curvature_tol", &g->path_curvature_tol_m1),
#endif
        DKEY("window", "step_m", &g->step_m), DKEY("window", "horizon_m", &g->horizon_m),
        IKEY("window", "max_points", pts), DKEY("window", "x_end_m2ps2", &g->x_end_m2ps2),
        SKEY("window", "plan_spline", c->plan_spline),
        DKEY("limits", "pose_max_age_ms", &ms->pose_age),
        DKEY("limits", "terrain_max_age_ms", &ms->terrain_age),
        DKEY("limits", "plan_max_age_ms", &ms->plan_age),
        DKEY("limits", "future_tolerance_ms", &ms->future),
        DKEY("limits", "max_jump_m", &c->node.max_jump_m),
        DKEY("limits", "quat_tol", &c->node.quat_tol), DKEY("control", "rate_hz", &c->rate_hz),
        DKEY("control", "actuation_latency_ms", &ms->latency),
#if FSA_GOV_HOLD_ROBUST
        DKEY("control", "hold_ms", &ms->hold),
#endif
        SKEY("lcm", "url", c->lcm_url), SKEY("lcm", "pose_channel", c->pose_channel),
        SKEY("lcm", "tile_channel", c->tile_channel), SKEY("lcm", "path_channel", c->path_channel),
        SKEY("lcm", "status_channel", c->status_channel),
        SKEY("can", "interface", c->can_interface), IKEY("can", "id", &c->can_id),
        IKEY("can", "data_id", &c->can_data_id), DKEY("can", "period_ms", &c->can_period_ms),
        SKEY("can", "candump", c->candump_path),
    };
    int i, m = (int)(sizeof rest / sizeof rest[0]);
    if (n < 0 || n + m > cap) {
        return -1;
    }
    for (i = 0; i < m; ++i) {
        k[n + i] = rest[i];
    }
    return n + m;
}

static fsa_file_status range_error(fsa_file_error *err, const char *what)
{
    err->line = 0;
    snprintf(err->msg, sizeof err->msg, "%s", what);
    return FSA_FILE_E_INPUT;
}

fsa_file_status fsa_daemon_config_read(const char *path, fsa_daemon_config *cfg,
                                       fsa_file_error *err)
{
    fsa_daemon_config c = fsa_daemon_config_default();
    fsa_governor_config *g = &c.node.gov;
    ms_fields ms;
    fsa_ini_vehicle iv;
    fsa_ini_key keys[64];
    int lines[64], nx = g->map_nx, ny = g->map_ny, pts = g->max_points, n;
    fsa_file_status st;
    ms.pose_age = (double)g->pose_max_age_us / 1000.0;
    ms.terrain_age = (double)g->terrain_max_age_us / 1000.0;
    ms.plan_age = (double)c.node.plan_max_age_us / 1000.0;
    ms.future = (double)c.node.future_tol_us / 1000.0;
    ms.latency = (double)g->actuation_latency_us / 1000.0;
#if FSA_GOV_HOLD_ROBUST
    ms.hold = (double)g->hold_us / 1000.0;
#else
    ms.hold = 0.0;
#endif
    n = config_keys(&c, &iv, &ms, &nx, &ny, &pts, keys, 64);
    st = fsa_read_ini(path, keys, n, lines, err);
    if (st == FSA_FILE_OK) {
        st = fsa_ini_check_vehicle(&iv, lines, &g->vehicle, err);
    }
    if (st != FSA_FILE_OK) {
        return st;
    }
    /* In range before the conversion to int64_t us (undefined beyond). */
    if (!(ms.pose_age > 0.0 && ms.pose_age <= 1e9) ||
        !(ms.terrain_age > 0.0 && ms.terrain_age <= 1e9) ||
        !(ms.plan_age > 0.0 && ms.plan_age <= 1e9) ||
        !(ms.future >= 0.0 && ms.future <= 1e9)) {
        return range_error(err, "[limits] ages must be in (0, 1e9] ms, future_tolerance_ms in [0, 1e9]");
    }
    if (!(ms.latency >= 0.0 && ms.latency <= FSA_GOV_MAX_LATENCY_US / 1000.0)) {
        return range_error(err, "[control] actuation_latency_ms must be in [0, 1000]");
    }
    if (!(ms.hold >= 0.0 && ms.hold <= FSA_GOV_MAX_HOLD_US / 1000.0)) {
        return range_error(err, "[control] hold_ms must be in [0, 1000]");
    }
    if (!(c.node.quat_tol > 0.0) || !(c.node.max_jump_m >= 0.0) || !isfinite(c.node.max_jump_m)) {
        return range_error(err, "[limits] quat_tol must be > 0 and max_jump_m finite, >= 0");
    }
    g->map_nx = nx;
    g->map_ny = ny;
    g->max_points = pts;
    g->pose_max_age_us = (int64_t)(ms.pose_age * 1000.0);
    g->terrain_max_age_us = (int64_t)(ms.terrain_age * 1000.0);
    c.node.plan_max_age_us = (int64_t)(ms.plan_age * 1000.0);
    c.node.future_tol_us = (int64_t)(ms.future * 1000.0);
    g->actuation_latency_us = (int64_t)llround(ms.latency * 1000.0);
#if FSA_GOV_HOLD_ROBUST
    g->hold_us = (int64_t)llround(ms.hold * 1000.0);
#endif
    if (!(c.rate_hz >= 1.0 && c.rate_hz <= 1000.0)) {
        return range_error(err, "[control] rate_hz must be in 1..1000");
    }
    /* An id above 0x7FF is a 29-bit extended identifier, as in the CAN port
     * (fsa_can_port_open) and fsa-can-monitor --id. */
    if (c.can_id < 0 || c.can_id > 0x1FFFFFFF || c.can_data_id < 0 || c.can_data_id > 0xFFFF ||
        !(c.can_period_ms >= 1.0 && c.can_period_ms <= 10000.0)) {
        return range_error(err, "[can] id must be 0..0x1FFFFFFF (above 0x7FF: 29-bit extended), "
                                "data_id 0..0xFFFF, period_ms 1..10000");
    }
    {
        /* Frames go out on control ticks (fsa_loop_tick): a period that is
         * not a whole number of ticks would be stretched (10 ms at 50 Hz
         * gives 20 ms) or alternate (30 ms gives 20, 40, 20, ...). Within
         * 1 us, as fsa_loop rounds both to whole microseconds. */
        double tick_us = (double)llround(1e6 / c.rate_hz);
        double k = (double)llround(c.can_period_ms * 1000.0) / tick_us;
        if (!(k >= 1.0 - 1e-9) || fabs(k - floor(k + 0.5)) * tick_us > 1.0) {
            snprintf(err->msg, sizeof err->msg,
                     "[can] period_ms = %g is not a whole multiple of the control period (%g ms at "
                     "[control] rate_hz = %g)", c.can_period_ms, tick_us / 1000.0, c.rate_hz);
            err->line = 0;
            return FSA_FILE_E_INPUT;
        }
    }
    if (strcmp(c.plan_spline, "natural") == 0) {
        g->plan_spline = FSA_SPLINE_NATURAL;
    } else if (strcmp(c.plan_spline, "local") == 0) {
        g->plan_spline = FSA_SPLINE_LOCAL;
    } else {
        return range_error(err, "[window] plan_spline must be natural or local");
    }
#if FSA_GOV_CONDITION
    if (!(g->terrain_confidence_k >= 0.0 && g->terrain_confidence_k <= 10.0) ||
        !(g->terrain_sigma_m >= 0.0 && g->terrain_sigma_m <= FSA_COND_SIGMA_MAX_M)) {
        return range_error(err, "[map] terrain_confidence_k must be in [0, 10], terrain_sigma "
                                "in [0, 1] m");
    }
    if (!(g->path_curvature_tol_m1 >= 0.0 && g->path_curvature_tol_m1 <= FSA_GOV_MAX_PATH_KAPPA_TOL)) {
        return range_error(err, "[window] path_curvature_tol must be in [0, 0.5] 1/m");
    }
#endif
    {
        /* The governor's own checks decide the rest (one place for them). */
        fsa_status gs = fsa_governor_config_check(g);
        if (gs != FSA_OK) {
            err->line = 0;
            snprintf(err->msg, sizeof err->msg, "invalid [map]/[window]/[limits] values: %s",
                     fsa_status_str(gs));
            return FSA_FILE_E_INPUT;
        }
    }
    *cfg = c;
    return FSA_FILE_OK;
}

void fsa_daemon_config_help(void)
{
    fsa_daemon_config c = fsa_daemon_config_default();
    const fsa_governor_config *g = &c.node.gov;
#if FSA_GOV_CONDITION
    double help_k = g->terrain_confidence_k, help_sigma = g->terrain_sigma_m;
    double help_tol = g->path_curvature_tol_m1;
#else
    double help_k = 0.0, help_sigma = 0.0; /* refused in this build: no conditioning */
    double help_tol = 0.0;
#endif
    printf("Config file (INI; every section but [vehicle] optional):\n"
           "  [vehicle]  mass wheelbase track cg_behind_front cg_height ixx iyy izz mu_x mu_y v_max\n"
           "             (SI units, all required; as the fsa-analyze vehicle file)\n"
           "             and the model: model = quasi3d (default) | exact3d; with exact3d\n"
           "             contacts = tricycle | four, friction = inscribed | circumscribed,\n"
           "             friction_sides = 3..8 (default 8), gyroscopic = 0 | 1 (default 0)\n"
           "  [map]      nx = %d, ny = %d (cells, <= %d), cell_m = %g: the rolling local\n"
           "             heightmap; tiles must have cell_m as their resolution;\n"
           "             terrain_confidence_k = %g (0..10): tiles that declare their noise (a\n"
           "             per-cell variance, or terrain_sigma) are conditioned when they arrive\n"
           "             (a local quadratic fit of the heights) and each cap holds for any\n"
           "             terrain within k standard errors of the fit; terrain_sigma = %g (m,\n"
           "             0..1): the noise of tile cells without a variance (0: exact)\n"
           "  [window]   step_m = %g, horizon_m = %g, max_points = %d (<= %d), x_end_m2ps2 = %g:\n"
           "             look-ahead spacing and length, its point budget, and the sd^2 allowed\n"
           "             at its end (0: able to stop within the horizon);\n"
           "             path_curvature_tol = %g (1/m, 0..0.5): the tracking tolerance, each\n"
           "             cap holds for any course curving within this of the path's (0: none;\n"
           "             not in a build without the map box);\n"
           "             plan_spline = %s | local: the planned path's spline, natural (a\n"
           "             global cubic: a new plan re-evaluates every node) or local (C2\n"
           "             quintic spans from their neighbouring vertices: a new plan sharing\n"
           "             a run of vertices keeps the nodes on the spans it shares)\n"
           "  [limits]   pose_max_age_ms = %g, terrain_max_age_ms = %g (older is not trusted:\n"
           "             a stale pose, or stale terrain under the vehicle, caps at 0 with the\n"
           "             reason), plan_max_age_ms = %g (an older planned path is rejected, and\n"
           "             the plan in force is dropped once this old: the look-ahead follows\n"
           "             the extrapolated arc again, flag PLAN off, status plans_expired),\n"
           "             future_tolerance_ms = %g (stamps later than now + this are\n"
           "             rejected), max_jump_m = %g (a pose may move 1.5 v_max dt + this),\n"
           "             quat_tol = %g (| |q| - 1 | allowed)\n"
           "  [control]  rate_hz = %g: the control loop (one governor update and status per tick),\n"
           "             actuation_latency_ms = %g (0..1000): from a frame to the vehicle obeying\n"
           "             it; the cap is for the state predicted then, the vehicle accelerating\n"
           "             as hard as its FSA allows until it obeys (0: the pose as received),\n"
           "             hold_ms = 0 (0..1000): how long the vehicle holds one sdd (a frame\n"
           "             period plus its actuator's lag); > 0: every FSA is cut to the sdd\n"
           "             that, held that long, stays inside each FSA it reaches (0: none)\n"
           "  [lcm]      url = (LCM default), pose_channel = %s, tile_channel = %s,\n"
           "             path_channel = %s, status_channel = %s\n"
           "  [can]      interface = (none: no CAN socket), id = 0x%X (0..0x7FF: an 11-bit\n"
           "             standard ID; 0x800..0x1FFFFFFF: a 29-bit extended ID, CAN_EFF_FLAG),\n"
           "             data_id = 0x%04X (E2E data ID in the CRC), period_ms = %g (frame period:\n"
           "             a whole multiple of the control period, 1000 / rate_hz ms),\n"
           "             candump = (none: path of a candump-format log of the frames)\n",
           g->map_nx, g->map_ny, FSA_GOV_MAP_DIM, g->cell_m, help_k, help_sigma, g->step_m,
           g->horizon_m,
           g->max_points, FSA_WINDOW_MAX_POINTS, g->x_end_m2ps2, help_tol, c.plan_spline,
           g->pose_max_age_us / 1000.0,
           g->terrain_max_age_us / 1000.0, c.node.plan_max_age_us / 1000.0,
           c.node.future_tol_us / 1000.0, c.node.max_jump_m,
           c.node.quat_tol, c.rate_hz, g->actuation_latency_us / 1000.0, c.pose_channel, c.tile_channel, c.path_channel,
           c.status_channel, (unsigned)c.can_id, (unsigned)c.can_data_id, c.can_period_ms);
}
