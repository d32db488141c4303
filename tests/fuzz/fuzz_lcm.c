/* libFuzzer target: LCM message validation and tile ingest
 * (ports/lcm fsa_lcm_node_handle), then the control tick.
 *
 * The input is a script of up to 24 steps. Each step is one of: raw bytes
 * handed to fsa_lcm_node_handle as a pose, tile or path (anything at all);
 * a well-formed but hostile pose, tile or path built from the input's
 * numbers (near plausible values, or NaN, infinities, huge, tiny, off the
 * lattice, out of order, from the future...) and encoded with lcm-gen's
 * encoder; or a control tick some time later.
 *
 * Properties (abort on violation):
 *  - a rejected message changes nothing the core or the governor sees
 *    (node config, map_ready, pose state, terrain and plan stamps, accepted
 *    counts, the whole governor struct) and increments exactly one rejection
 *    counter by one; an accepted one increments exactly one accepted count;
 *  - the tick's output is finite, 0 <= cap <= v_max, sdd_min <= sdd_max,
 *    cap 0 whenever FSA_GOV_F_STOP is set, a known reason, and so is the
 *    status message (every profile value finite, in [0, v_max]);
 *  - no tick follows a plan older than plan_max_age. */
static int last_reason = -1, last_kind = -1;
#define FUZZ_REPORT() fprintf(stderr, "message kind %d, rejected as %d\n", last_kind, last_reason)
#include "fuzz_util.h"

#include "fsa_lcm_node.h"

#define NOW0 1700000000000000LL /* an epoch time in us, like the daemon's */

static fsa_lcm_node node, before;
static uint8_t buf[16384];

static uint32_t sum(const uint32_t *v, int k)
{
    uint32_t s = 0;
    int i;
    for (i = 0; i < k; ++i) {
        s += v[i];
    }
    return s;
}

/* A time near now (mostly), or any int64. */
static int64_t fuzz_stamp(fuzz_in *f, int64_t now)
{
    uint8_t sel = fuzz_u8(f);
    if (sel < 230) {
        int16_t d;
        fuzz_bytes(f, &d, sizeof d);
        return now + (int64_t)d * 1000; /* +-32 s in ms steps */
    }
    return fuzz_i64(f);
}

static int hostile_pose(fuzz_in *f, int64_t now)
{
    fsa_lcm_pose_t p;
    double yaw = fuzz_double(f, 0.0, 4.0), qn;
    uint8_t sel = fuzz_u8(f);
    p.utime = fuzz_stamp(f, now);
    p.position[0] = fuzz_double(f, node.state.x_m, 6.0);
    p.position[1] = fuzz_double(f, node.state.y_m, 6.0);
    p.position[2] = fuzz_double(f, 0.0, 2.0);
    p.orientation[0] = cos(0.5 * yaw);
    p.orientation[1] = 0.0;
    p.orientation[2] = 0.0;
    p.orientation[3] = sin(0.5 * yaw);
    if (sel & 1) { /* any quaternion, perhaps normalised */
        int i;
        for (i = 0; i < 4; ++i) {
            p.orientation[i] = fuzz_double(f, 0.0, 1.0);
        }
        qn = sqrt(p.orientation[0] * p.orientation[0] + p.orientation[1] * p.orientation[1] +
                  p.orientation[2] * p.orientation[2] + p.orientation[3] * p.orientation[3]);
        if ((sel & 2) && qn > 0.0) {
            for (i = 0; i < 4; ++i) {
                p.orientation[i] /= qn;
            }
        }
    }
    p.speed = fuzz_double(f, 3.0, 6.0);
    p.yaw_rate = fuzz_double(f, 0.0, 1.0);
    return fsa_lcm_pose_t_encode(buf, 0, (int)sizeof buf, &p);
}

static int hostile_tile(fuzz_in *f, int64_t now)
{
    static fsa_lcm_heightmap_tile_t t;
    double cell = node.cfg.gov.cell_m;
    uint8_t sel = fuzz_u8(f), kind = fuzz_u8(f);
    int16_t oi, oj;
    int i;
    double base = fuzz_double(f, 0.0, 3.0), gx = fuzz_double(f, 0.0, 0.5),
           gy = fuzz_double(f, 0.0, 0.5);
    t.utime = fuzz_stamp(f, now);
    t.resolution = (sel & 1) ? fuzz_double(f, cell, 0.1) : cell;
    fuzz_bytes(f, &oi, sizeof oi);
    fuzz_bytes(f, &oj, sizeof oj);
    /* On the lattice near the vehicle, or anywhere. */
    t.origin[0] = (sel & 2) ? fuzz_double(f, node.state.x_m, 20.0)
                            : (floor(node.state.x_m / cell) + (oi % 48)) * cell;
    t.origin[1] = (sel & 4) ? fuzz_double(f, node.state.y_m, 20.0)
                            : (floor(node.state.y_m / cell) + (oj % 48)) * cell;
    if (sel & 8) {
        fuzz_bytes(f, &t.nx, sizeof t.nx);
        fuzz_bytes(f, &t.ny, sizeof t.ny);
    } else {
        t.nx = (int16_t)(1 + fuzz_u8(f) % 32);
        t.ny = (int16_t)(1 + fuzz_u8(f) % 32);
    }
    for (i = 0; i < 1024; ++i) {
        int ci = i % 32, cj = i / 32;
        double h = base + gx * ci * cell + gy * cj * cell;
        /* kind: a plane; with holes (NaN); a cliff; or spikes of specials */
        if (kind % 4 == 1 && (i * 7 + kind) % 5 == 0) {
            h = NAN;
        } else if (kind % 4 == 2 && ci > 16) {
            h += 50.0;
        } else if (kind % 4 == 3 && fuzz_left(f) > 0 && (i % 37) == 0) {
            h = fuzz_double(f, 0.0, 1e3);
        }
        t.heights[i] = (float)h;
    }
    return fsa_lcm_heightmap_tile_t_encode(buf, 0, (int)sizeof buf, &t);
}

static int hostile_path(fuzz_in *f, int64_t now)
{
    static fsa_lcm_planned_path_t p;
    uint8_t sel = fuzz_u8(f);
    int i;
    double x = node.state.x_m, y = node.state.y_m, psi = fuzz_double(f, 0.0, 3.2);
    p.utime = fuzz_stamp(f, now);
    if (sel & 1) {
        fuzz_bytes(f, &p.n, sizeof p.n);
    } else {
        p.n = (int16_t)(fuzz_u8(f) % 66);
    }
    for (i = 0; i < 64; ++i) {
        if (sel & 2) {
            x = fuzz_double(f, x, 3.0);
            y = fuzz_double(f, y, 3.0);
        } else {
            double step = fuzz_double(f, 1.0, 1.0);
            psi += fuzz_double(f, 0.0, 0.3);
            x += step * cos(psi);
            y += step * sin(psi);
        }
        p.x[i] = x;
        p.y[i] = y;
    }
    return fsa_lcm_planned_path_t_encode(buf, 0, (int)sizeof buf, &p);
}

static void check_tick(int64_t now)
{
    fsa_governor_output out;
    static fsa_lcm_governor_status_t msg;
    double vmax = node.cfg.gov.vehicle.v_max_mps;
    int k;
    fsa_lcm_node_tick(&node, now, &out);
    FUZZ_CHECK(!(out.flags & FSA_GOV_F_PLAN) ||
               (node.gov.has_plan && now - node.plan_utime <= node.cfg.plan_max_age_us));
    FUZZ_CHECK(isfinite(out.cap_mps) && out.cap_mps >= 0.0 && out.cap_mps <= vmax);
    FUZZ_CHECK(isfinite(out.sdd_min_mps2) && isfinite(out.sdd_max_mps2));
    FUZZ_CHECK(out.sdd_min_mps2 <= out.sdd_max_mps2);
    FUZZ_CHECK(isfinite(out.binding_s_m) && isfinite(out.window_end_s_m));
    FUZZ_CHECK(!(out.flags & FSA_GOV_F_STOP) || out.cap_mps == 0.0);
    FUZZ_CHECK(out.reason >= FSA_REASON_NONE && out.reason <= FSA_REASON_LAST);
    FUZZ_CHECK(out.binding_plane >= FSA_LIMIT_NONE && out.binding_plane < FSA_PLANES);
    fsa_lcm_node_status(&node, &out, now, &msg);
    FUZZ_CHECK(msg.n_profile >= 0 && msg.n_profile <= 128);
    for (k = 0; k < msg.n_profile; ++k) {
        FUZZ_CHECK(isfinite(msg.profile_s[k]));
        FUZZ_CHECK(isfinite(msg.profile_cap[k]) && msg.profile_cap[k] >= 0.0f &&
                   msg.profile_cap[k] <= (float)vmax);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in f = fuzz_in_make(data, size);
    fsa_lcm_node_config cfg = fsa_lcm_node_config_default();
    int64_t now = NOW0;
    int step;
    /* A small map and window: the same code, more executions per second. */
    cfg.gov.map_nx = cfg.gov.map_ny = 64;
    cfg.gov.max_points = 48;
    cfg.gov.horizon_m = 10.0;
    FUZZ_CHECK(fsa_lcm_node_init(&node, &cfg) == FSA_OK);
    for (step = 0; step < 24 && fuzz_left(&f) > 0; ++step) {
        uint8_t op = fuzz_u8(&f);
        fsa_lcm_kind kind = (fsa_lcm_kind)(op % 3);
        const void *msg = buf;
        int len, rc;
        uint32_t rej, acc;
        if (op >= 224) { /* a tick, 0..255 ms later */
            now += (int64_t)fuzz_u8(&f) * 1000;
            check_tick(now);
            continue;
        }
        if (op >= 160) { /* raw bytes */
            uint16_t want;
            fuzz_bytes(&f, &want, sizeof want);
            len = (int)(want % 12000u);
            if ((size_t)len > fuzz_left(&f)) {
                len = (int)fuzz_left(&f);
            }
            msg = f.p + f.at;
            f.at += (size_t)len;
        } else if (kind == FSA_LCM_POSE) {
            len = hostile_pose(&f, now);
        } else if (kind == FSA_LCM_TILE) {
            len = hostile_tile(&f, now);
        } else {
            len = hostile_path(&f, now);
        }
        if (len < 0) {
            continue;
        }
        memcpy(&before, &node, sizeof node);
        rej = sum(node.rejected, FSA_REJ_COUNT);
        acc = sum(node.accepted, 3);
        last_kind = (int)kind;
        last_reason = -1;
        rc = fsa_lcm_node_handle(&node, kind, msg, len, now);
        if (rc != 0) {
            int r;
            for (r = 0; r < FSA_REJ_COUNT; ++r) {
                if (node.rejected[r] != before.rejected[r]) {
                    last_reason = r; /* named in a failure report */
                }
            }
            FUZZ_CHECK(rc == -1);
            FUZZ_CHECK(sum(node.rejected, FSA_REJ_COUNT) == rej + 1);
            FUZZ_CHECK(sum(node.accepted, 3) == acc);
            FUZZ_CHECK(memcmp(&node.cfg, &before.cfg, sizeof node.cfg) == 0);
            FUZZ_CHECK(node.map_ready == before.map_ready && node.have_pose == before.have_pose);
            FUZZ_CHECK(memcmp(&node.state, &before.state, sizeof node.state) == 0);
            FUZZ_CHECK(node.terrain_utime == before.terrain_utime);
            FUZZ_CHECK(node.plan_utime == before.plan_utime);
            FUZZ_CHECK(memcmp(&node.gov, &before.gov, sizeof node.gov) == 0);
        } else {
            FUZZ_CHECK(sum(node.rejected, FSA_REJ_COUNT) == rej);
            FUZZ_CHECK(sum(node.accepted, 3) == acc + 1);
            FUZZ_CHECK(node.map_ready || kind == FSA_LCM_PATH);
        }
    }
    check_tick(now);
    return 0;
}
