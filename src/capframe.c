/* The speed-cap CAN frame (see fsa/capframe.h for the layout). */
#include "fsa/capframe.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "fsa/e2e.h"
#include "fsa/reason.h"

#define CAP_RAW_MAX 65535
#define SDD_RAW_MIN (-2048)
#define SDD_RAW_MAX 2047

uint8_t fsa_capframe_crc(const uint8_t data[8], uint16_t data_id)
{
    fsa_e2e_p01_config e2e = fsa_e2e_p01_config_default(data_id);
    return fsa_e2e_p01_crc(&e2e, data);
}

uint8_t fsa_capframe_next_counter(uint8_t c)
{
    return (uint8_t)(c >= FSA_CAPFRAME_COUNTER_MAX ? 0u : c + 1u);
}

/* Largest k in [0, 65535] with k / 1000.0 <= v (v finite, >= 0). The
 * corrections absorb the rounding of v * 1000 so that the decoded double
 * never exceeds v and grid values round-trip exactly. */
static int32_t cap_down(double v, int *sat)
{
    int32_t k;
    if (v >= FSA_CAPFRAME_CAP_MAX_MPS) {
        if (v > FSA_CAPFRAME_CAP_MAX_MPS) {
            *sat = 1;
        }
        return CAP_RAW_MAX;
    }
    k = (int32_t)floor(v * 1000.0);
    while (k > 0 && (double)k / 1000.0 > v) {
        --k;
    }
    if (k < CAP_RAW_MAX && (double)(k + 1) / 1000.0 <= v) {
        ++k;
    }
    return k;
}

/* Largest k in [-2048, 2047] with k / 100.0 <= v; 0 if v < -20.48 (none). */
static int sdd_down(double v, int32_t *out, int *sat)
{
    int32_t k;
    if (v >= FSA_CAPFRAME_SDD_MAX_MPS2) {
        if (v > FSA_CAPFRAME_SDD_MAX_MPS2) {
            *sat = 1;
        }
        *out = SDD_RAW_MAX;
        return 1;
    }
    if (v < FSA_CAPFRAME_SDD_MIN_MPS2) {
        return 0;
    }
    k = (int32_t)floor(v * 100.0);
    while (k > SDD_RAW_MIN && (double)k / 100.0 > v) {
        --k;
    }
    if (k < SDD_RAW_MAX && (double)(k + 1) / 100.0 <= v) {
        ++k;
    }
    *out = k;
    return 1;
}

/* Smallest k in [-2048, 2047] with k / 100.0 >= v; 0 if v > 20.47 (none). */
static int sdd_up(double v, int32_t *out, int *sat)
{
    int32_t k;
    if (v <= FSA_CAPFRAME_SDD_MIN_MPS2) {
        if (v < FSA_CAPFRAME_SDD_MIN_MPS2) {
            *sat = 1;
        }
        *out = SDD_RAW_MIN;
        return 1;
    }
    if (v > FSA_CAPFRAME_SDD_MAX_MPS2) {
        return 0;
    }
    k = (int32_t)ceil(v * 100.0);
    while (k < SDD_RAW_MAX && (double)k / 100.0 < v) {
        ++k;
    }
    if (k > SDD_RAW_MIN && (double)(k - 1) / 100.0 >= v) {
        --k;
    }
    *out = k;
    return 1;
}

static void pack(uint8_t data[8], uint8_t counter, uint8_t reason, int32_t cap, int32_t kmin,
                 int32_t kmax, uint32_t flags, uint16_t data_id)
{
    uint32_t umin = (uint32_t)kmin & 0xFFFu, umax = (uint32_t)kmax & 0xFFFu;
    fsa_e2e_p01_config e2e = fsa_e2e_p01_config_default(data_id);
    data[1] = (uint8_t)((unsigned)(reason & 0x0Fu) << 4);
    data[2] = (uint8_t)((uint32_t)cap & 0xFFu);
    data[3] = (uint8_t)(((uint32_t)cap >> 8) & 0xFFu);
    data[4] = (uint8_t)(umin & 0xFFu);
    data[5] = (uint8_t)((umin >> 8) | (umax & 0x0Fu) << 4);
    data[6] = (uint8_t)(umax >> 4);
    data[7] = (uint8_t)(flags & FSA_CAPFRAME_FLAGS_MASK);
    /* AUTOSAR E2E P01's protect step: the counter (<= 14, checked by the
     * caller) into the low nibble of byte 1, the CRC into byte 0. */
    (void)fsa_e2e_p01_protect(&e2e, &counter, data);
}

fsa_capframe_result fsa_capframe_encode(const fsa_cap_msg *m, uint8_t counter, uint16_t data_id,
                                        uint8_t data[8])
{
    int sat = 0, ok;
    int32_t cap = 0, kmin = 0, kmax = 0;
    if (m == NULL || data == NULL || counter > FSA_CAPFRAME_COUNTER_MAX) {
        return FSA_CAPFRAME_E_ARG;
    }
    ok = isfinite(m->cap_mps) && isfinite(m->sdd_min_mps2) && isfinite(m->sdd_max_mps2) &&
         m->cap_mps >= 0.0 && m->sdd_min_mps2 <= m->sdd_max_mps2 &&
         m->reason < FSA_CAPFRAME_REASON_INVALID;
    if (ok) {
        cap = (m->flags & FSA_GOV_F_STOP) ? 0 : cap_down(m->cap_mps, &sat);
        ok = sdd_up(m->sdd_min_mps2, &kmin, &sat) && sdd_down(m->sdd_max_mps2, &kmax, &sat);
        if (ok && kmin == kmax + 1) {
            /* Narrower than the grid, between two neighbours (a one-point
             * slice: the FSA's apex, hold this acceleration): the nearer
             * neighbour, at most half a step (0.005 m/s^2) outside. A STOP
             * here would mean full brakes where only this one is allowed. */
            kmin = kmax = (m->sdd_min_mps2 + m->sdd_max_mps2) * 50.0 - (double)kmax < 0.5
                              ? kmax : kmin;
        }
        ok = ok && kmin <= kmax;
    }
    if (!ok) {
        pack(data, counter, (uint8_t)FSA_CAPFRAME_REASON_INVALID, 0, 0, 0,
             m->flags | FSA_GOV_F_STOP, data_id);
        return FSA_CAPFRAME_STOPPED;
    }
    pack(data, counter, m->reason, cap, kmin, kmax, m->flags, data_id);
    return sat ? FSA_CAPFRAME_SATURATED : FSA_CAPFRAME_OK;
}

static int32_t sext12(uint32_t u)
{
    int32_t v = (int32_t)(u & 0xFFFu);
    return (v & 0x800) ? v - 0x1000 : v;
}

fsa_capframe_result fsa_capframe_decode(const uint8_t data[8], uint16_t data_id, fsa_cap_msg *out,
                                        uint8_t *counter)
{
    uint8_t c, reason;
    uint32_t cap, flags;
    int32_t kmin, kmax;
    if (data == NULL || out == NULL || counter == NULL) {
        return FSA_CAPFRAME_E_ARG;
    }
    if (fsa_capframe_crc(data, data_id) != data[0]) {
        return FSA_CAPFRAME_E_CRC;
    }
    c = (uint8_t)(data[1] & 0x0Fu);
    if (c > FSA_CAPFRAME_COUNTER_MAX) {
        return FSA_CAPFRAME_E_COUNTER;
    }
    reason = (uint8_t)(data[1] >> 4);
    cap = (uint32_t)data[2] | (uint32_t)data[3] << 8;
    kmin = sext12((uint32_t)data[4] | ((uint32_t)data[5] & 0x0Fu) << 8);
    kmax = sext12((uint32_t)data[5] >> 4 | (uint32_t)data[6] << 4);
    flags = data[7];
    if (kmin > kmax || ((flags & FSA_GOV_F_STOP) && cap != 0) ||
        (reason == FSA_CAPFRAME_REASON_INVALID && !(flags & FSA_GOV_F_STOP))) {
        return FSA_CAPFRAME_E_CONTENT;
    }
    out->cap_mps = (double)cap / 1000.0;
    out->sdd_min_mps2 = (double)kmin / 100.0;
    out->sdd_max_mps2 = (double)kmax / 100.0;
    out->flags = flags;
    out->reason = reason;
    *counter = c;
    return FSA_CAPFRAME_OK;
}

fsa_status fsa_capframe_rx_init(fsa_capframe_rx *rx, uint16_t data_id, int64_t timeout_us)
{
    if (rx == NULL || timeout_us <= 0) {
        return FSA_E_ARG;
    }
    rx->e2e = fsa_e2e_p01_config_default(data_id);
    fsa_e2e_p01_check_init(&rx->state);
    rx->timeout_us = timeout_us;
    rx->last_t_us = 0;
    rx->have_t = 0;
    return FSA_OK;
}

static void rx_gap(fsa_capframe_rx *rx, int64_t t_us, fsa_capframe_rx_result *res)
{
    res->gap_us = rx->have_t ? t_us - rx->last_t_us : -1;
    res->timeout = rx->have_t && res->gap_us > rx->timeout_us;
}

fsa_status fsa_capframe_rx_frame(fsa_capframe_rx *rx, int64_t t_us, const uint8_t *data, int dlc,
                                 fsa_capframe_rx_result *res)
{
    fsa_status st;
    if (rx == NULL || res == NULL || (data == NULL && dlc > 0)) {
        return FSA_E_ARG;
    }
    memset(res, 0, sizeof *res);
    rx_gap(rx, t_us, res);
    rx->have_t = 1;
    rx->last_t_us = t_us;
    res->e2e = FSA_E2E_P01_NONEWDATA;
    if (dlc != FSA_CAPFRAME_DLC) {
        res->decode = FSA_CAPFRAME_E_DLC; /* not a cap frame: no E2E check */
        return FSA_OK;
    }
    st = fsa_e2e_p01_check(&rx->e2e, &rx->state, data);
    if (st != FSA_OK) {
        res->decode = FSA_CAPFRAME_E_COUNTER; /* counter 15: P01 refuses the input */
        return FSA_OK;
    }
    res->e2e = rx->state.status;
    res->counter = (uint8_t)(data[1] & 0x0Fu);
    res->delta = rx->state.delta;
    res->decode = fsa_capframe_decode(data, rx->e2e.data_id, &res->msg, &res->counter);
    return FSA_OK;
}

fsa_status fsa_capframe_rx_none(fsa_capframe_rx *rx, int64_t t_us, fsa_capframe_rx_result *res)
{
    if (rx == NULL || res == NULL) {
        return FSA_E_ARG;
    }
    memset(res, 0, sizeof *res);
    rx_gap(rx, t_us, res);
    (void)fsa_e2e_p01_check(&rx->e2e, &rx->state, NULL);
    res->e2e = rx->state.status;
    res->decode = FSA_CAPFRAME_OK;
    return FSA_OK;
}

int fsa_capframe_rx_usable(const fsa_capframe_rx_result *res)
{
    return res != NULL && !res->timeout && res->decode == FSA_CAPFRAME_OK &&
           (res->e2e == FSA_E2E_P01_OK || res->e2e == FSA_E2E_P01_OKSOMELOST);
}

const char *fsa_capframe_result_str(fsa_capframe_result r)
{
    switch (r) {
    case FSA_CAPFRAME_OK: return "ok";
    case FSA_CAPFRAME_SATURATED: return "saturated";
    case FSA_CAPFRAME_STOPPED: return "not representable, stop frame sent";
    case FSA_CAPFRAME_E_ARG: return "invalid argument";
    case FSA_CAPFRAME_E_CRC: return "crc mismatch";
    case FSA_CAPFRAME_E_COUNTER: return "counter 15 (never sent)";
    case FSA_CAPFRAME_E_CONTENT: return "inconsistent contents";
    case FSA_CAPFRAME_E_DLC: return "DLC is not 8";
    }
    return "unknown result";
}
