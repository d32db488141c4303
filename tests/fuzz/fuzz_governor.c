/* libFuzzer target: the governor (src/governor.c fsa_governor_update)
 * after ingesting fuzzed terrain tiles (on and off the lattice, any size,
 * heights plausible, cliffs, holes, specials; stamps near now or anything),
 * an optional fuzzed plan, and a fuzzed vehicle state (any stamp, any
 * numbers incl. non-finite), twice (the second update recentres the map);
 * with the quasi-3D or the exact 3-D model (tricycle or four wheels,
 * inscribed 8-sided or circumscribed 4-sided pyramids).
 *
 * Properties: no crash; every output number finite; 0 <= cap <= v_max;
 * sdd_min <= sdd_max; cap 0 whenever FSA_GOV_F_STOP is set; a non-finite
 * or stale state always stops; a known reason and binding plane (the
 * exact model's label only under the exact model); the cap
 * profile finite, in [0, v_max], 0 outside the window. */
#include "fuzz_util.h"

#include "fsa/governor.h"

#define NOW0 1700000000000000LL

static fsa_governor g;
static float hbuf[32 * 32];

static int64_t fuzz_stamp(fuzz_in *f, int64_t now)
{
    uint8_t sel = fuzz_u8(f);
    if (sel < 230) {
        int16_t d;
        fuzz_bytes(f, &d, sizeof d);
        return now + (int64_t)d * 1000;
    }
    return fuzz_i64(f);
}

static void ingest(fuzz_in *f, int64_t now)
{
    fsa_tile t;
    double cell = g.cfg.cell_m;
    uint8_t sel = fuzz_u8(f), kind = fuzz_u8(f);
    int8_t oi = (int8_t)fuzz_u8(f), oj = (int8_t)fuzz_u8(f);
    double base = fuzz_double(f, 0.0, 2.0), gx = fuzz_double(f, 0.0, 0.4),
           gy = fuzz_double(f, 0.0, 0.4);
    int32_t i, written;
    fsa_status st;
    t.nx = 1 + fuzz_u8(f) % 32;
    t.ny = 1 + fuzz_u8(f) % 32;
    t.cell_m = (sel & 1) ? fuzz_double(f, cell, 0.05) : cell;
    t.x0_m = (sel & 2) ? fuzz_double(f, 0.0, 10.0) : (double)(oi % 40 - 16) * cell;
    t.y0_m = (sel & 4) ? fuzz_double(f, 0.0, 10.0) : (double)(oj % 40 - 16) * cell;
    t.stamp_us = fuzz_stamp(f, now);
    for (i = 0; i < t.nx * t.ny; ++i) {
        double h = base + gx * (i % t.nx) * cell + gy * (i / t.nx) * cell;
        if (kind % 4 == 1 && (i * 7 + kind) % 5 == 0) {
            h = NAN;
        } else if (kind % 4 == 2 && i % t.nx > t.nx / 2) {
            h += 2.0 * (kind >> 2);
        } else if (kind % 4 == 3 && (i % 29) == 0) {
            h = fuzz_double(f, 0.0, 1e4);
        }
        hbuf[i] = (float)h;
    }
    t.h = hbuf;
    t.var = NULL;
    st = fsa_governor_ingest(&g, &t, &written);
    FUZZ_CHECK(st == FSA_OK || st == FSA_E_ARG || st == FSA_E_LATTICE);
    FUZZ_CHECK(written >= 0 && written <= t.nx * t.ny);
}

static void check(const fsa_vehicle_state *st, int64_t now, const fsa_governor_output *out)
{
    double vmax = g.cfg.vehicle.v_max_mps;
    int k;
    FUZZ_CHECK(isfinite(out->cap_mps) && out->cap_mps >= 0.0 && out->cap_mps <= vmax);
    FUZZ_CHECK(isfinite(out->sdd_min_mps2) && isfinite(out->sdd_max_mps2));
    FUZZ_CHECK(out->sdd_min_mps2 <= out->sdd_max_mps2);
    FUZZ_CHECK(isfinite(out->binding_s_m) && isfinite(out->window_end_s_m));
    FUZZ_CHECK(!(out->flags & FSA_GOV_F_STOP) || out->cap_mps == 0.0);
    FUZZ_CHECK(out->reason >= FSA_REASON_NONE && out->reason <= FSA_REASON_LAST);
    if (g.cfg.vehicle.model.kind == FSA_MODEL_EXACT3D) {
        FUZZ_CHECK(out->binding_plane == FSA_LIMIT_NONE || out->binding_plane == FSA_LIMIT_EXACT3D);
    } else {
        FUZZ_CHECK(out->binding_plane >= FSA_LIMIT_NONE && out->binding_plane < FSA_PLANES);
    }
    FUZZ_CHECK(out->n_points >= 0 && out->n_points <= g.cfg.max_points);
    if (!isfinite(st->x_m) || !isfinite(st->y_m) || !isfinite(st->psi_rad) ||
        !isfinite(st->speed_mps) || !isfinite(st->yaw_rate_rps) || st->speed_mps < 0.0 ||
        st->stamp_us < now - g.cfg.pose_max_age_us) {
        FUZZ_CHECK((out->flags & FSA_GOV_F_STOP) && out->cap_mps == 0.0);
    }
    for (k = -1; k <= out->n_points; ++k) {
        double c = fsa_governor_profile_cap(&g, k);
        FUZZ_CHECK(isfinite(c) && c >= 0.0 && c <= vmax * (1.0 + 1e-9));
        if (k < 0 || k >= out->n_points) {
            FUZZ_CHECK(c == 0.0);
        }
    }
}

static void state_of(fuzz_in *f, int64_t now, fsa_vehicle_state *st)
{
    st->stamp_us = fuzz_stamp(f, now);
    st->x_m = fuzz_double(f, 0.0, 4.0);
    st->y_m = fuzz_double(f, 0.0, 4.0);
    st->psi_rad = fuzz_double(f, 0.0, 3.2);
    st->speed_mps = fuzz_double(f, 4.0, 6.0);
    st->yaw_rate_rps = fuzz_double(f, 0.0, 0.5);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in f = fuzz_in_make(data, size);
    fsa_governor_config cfg = fsa_governor_config_default();
    fsa_vehicle_state st;
    fsa_governor_output out;
    int64_t now = NOW0;
    uint8_t sel = fuzz_u8(&f);
    int k, n_tiles = 1 + (sel & 7);
    cfg.map_nx = cfg.map_ny = 64;
    cfg.max_points = 48;
    cfg.horizon_m = 10.0;
    if (sel & 8) {
        cfg.x_end_m2ps2 = fuzz_double(&f, 4.0, 4.0);
        cfg.step_m = fuzz_double(&f, 0.3, 0.2);
    }
    if (sel & 32) { /* the exact model: contacts and friction from sel too */
        cfg.vehicle.model.kind = FSA_MODEL_EXACT3D;
        cfg.vehicle.model.contacts = (sel & 64) ? FSA_CONTACTS_FOUR : FSA_CONTACTS_TRICYCLE;
        cfg.vehicle.model.friction = (sel & 128) ? FSA_X3_CIRCUMSCRIBED : FSA_X3_INSCRIBED;
        cfg.vehicle.model.friction_sides = (sel & 128) ? 4 : 8;
    }
    if (fsa_governor_init(&g, &cfg, 0.0, 0.0) != FSA_OK) {
        return 0; /* a fuzzed config the check rejected */
    }
    for (k = 0; k < n_tiles; ++k) {
        ingest(&f, now);
    }
    if (sel & 16) {
        double xy[2 * 8], x = 0.0, y = 0.0, psi = fuzz_double(&f, 0.0, 3.2);
        int n = fuzz_u8(&f) % 9;
        for (k = 0; k < n; ++k) {
            double step = fuzz_double(&f, 1.5, 1.5);
            psi += fuzz_double(&f, 0.0, 0.5);
            x += step * cos(psi);
            y += step * sin(psi);
            xy[2 * k] = x;
            xy[2 * k + 1] = y;
        }
        (void)fsa_governor_set_plan(&g, xy, n);
    }
    state_of(&f, now, &st);
    FUZZ_CHECK(fsa_governor_update(&g, &st, now, &out) == FSA_OK);
    check(&st, now, &out);
    /* Later, somewhere else (the map recentres, terrain ages). */
    now += (int64_t)fuzz_u8(&f) * 10000;
    state_of(&f, now, &st);
    FUZZ_CHECK(fsa_governor_update(&g, &st, now, &out) == FSA_OK);
    check(&st, now, &out);
    return 0;
}
