/* libFuzzer target: the cap frame codec (src/capframe.c).
 * Decode arbitrary 8 bytes with an arbitrary data ID; encode arbitrary
 * doubles (any bit pattern, NaN and infinities included) and flags.
 * Properties: decode fails or gives finite values on the wire grid with
 * sdd_min <= sdd_max, counter <= 14, cap 0 if STOP; encode of anything
 * non-finite (or negative cap) is a STOP frame (decodes with cap 0 and the
 * STOP flag), never a number; a frame the encoder wrote always decodes and
 * never promises more than the input (cap down, interval inwards; one
 * narrower than the grid with no grid point inside: the nearer one). The
 * receiver (fsa_capframe_rx_*, AUTOSAR E2E P01): any frame sequence gives
 * one of P01's states, a usable cap only when decoded and in sequence. */
#include "fuzz_util.h"

#include "fsa/capframe.h"
#include "fsa/reason.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in f = fuzz_in_make(data, size);
    uint8_t frame[8], counter, c2;
    uint16_t id;
    fsa_cap_msg m, d;
    fsa_capframe_result r;
    fuzz_bytes(&f, frame, sizeof frame);
    fuzz_bytes(&f, &id, sizeof id);
    counter = 0xAA;
    memset(&d, 0x5A, sizeof d);
    r = fsa_capframe_decode(frame, id, &d, &counter);
    FUZZ_CHECK(fsa_capframe_result_str(r) != NULL);
    if (r == FSA_CAPFRAME_OK) {
        FUZZ_CHECK(counter <= FSA_CAPFRAME_COUNTER_MAX);
        FUZZ_CHECK(isfinite(d.cap_mps) && d.cap_mps >= 0.0 && d.cap_mps <= FSA_CAPFRAME_CAP_MAX_MPS);
        FUZZ_CHECK(isfinite(d.sdd_min_mps2) && isfinite(d.sdd_max_mps2));
        FUZZ_CHECK(d.sdd_min_mps2 <= d.sdd_max_mps2);
        FUZZ_CHECK(d.flags <= FSA_CAPFRAME_FLAGS_MASK);
        FUZZ_CHECK(!(d.flags & FSA_GOV_F_STOP) || d.cap_mps == 0.0);
    } else {
        FUZZ_CHECK(r < 0 && counter == 0xAA); /* untouched on error */
    }

    /* The receiver over up to 4 more frames of the input, at fuzzed gaps. */
    {
        fsa_capframe_rx rx;
        fsa_capframe_rx_result res;
        int64_t t = 0;
        int k;
        FUZZ_CHECK(fsa_capframe_rx_init(&rx, id, 60000) == FSA_OK);
        for (k = 0; k < 4; ++k) {
            int dlc = (fuzz_u8(&f) & 7) == 0 ? 4 : 8;
            fsa_e2e_p01_status e;
            fuzz_bytes(&f, frame, sizeof frame);
            t += (int64_t)fuzz_u8(&f) * 1000;
            FUZZ_CHECK(fsa_capframe_rx_frame(&rx, t, frame, dlc, &res) == FSA_OK);
            e = res.e2e;
            FUZZ_CHECK(e == FSA_E2E_P01_OK || e == FSA_E2E_P01_NONEWDATA || e == FSA_E2E_P01_WRONGCRC ||
                       e == FSA_E2E_P01_SYNC || e == FSA_E2E_P01_INITIAL || e == FSA_E2E_P01_REPEATED ||
                       e == FSA_E2E_P01_OKSOMELOST || e == FSA_E2E_P01_WRONGSEQUENCE);
            FUZZ_CHECK(res.delta <= FSA_CAPFRAME_COUNTER_MAX && res.counter <= 15);
            FUZZ_CHECK(!fsa_capframe_rx_usable(&res) ||
                       (res.decode == FSA_CAPFRAME_OK && !res.timeout &&
                        (e == FSA_E2E_P01_OK || e == FSA_E2E_P01_OKSOMELOST)));
            FUZZ_CHECK(res.timeout == (k > 0 && res.gap_us > 60000));
        }
    }

    /* Encode: either raw doubles or plausible ones with specials mixed in. */
    if (fuzz_u8(&f) & 1) {
        m.cap_mps = fuzz_raw_double(&f);
        m.sdd_min_mps2 = fuzz_raw_double(&f);
        m.sdd_max_mps2 = fuzz_raw_double(&f);
    } else {
        m.cap_mps = fuzz_double(&f, 10.0, 20.0);
        m.sdd_min_mps2 = fuzz_double(&f, -5.0, 25.0);
        m.sdd_max_mps2 = fuzz_double(&f, 5.0, 25.0);
    }
    fuzz_bytes(&f, &m.flags, sizeof m.flags);
    m.reason = fuzz_u8(&f);
    counter = fuzz_u8(&f);
    memset(frame, 0xEE, sizeof frame);
    r = fsa_capframe_encode(&m, counter, id, frame);
    if (counter > FSA_CAPFRAME_COUNTER_MAX) {
        uint8_t k;
        FUZZ_CHECK(r == FSA_CAPFRAME_E_ARG);
        for (k = 0; k < 8; ++k) {
            FUZZ_CHECK(frame[k] == 0xEE);
        }
        return 0;
    }
    FUZZ_CHECK(r == FSA_CAPFRAME_OK || r == FSA_CAPFRAME_SATURATED || r == FSA_CAPFRAME_STOPPED);
    if (!isfinite(m.cap_mps) || !isfinite(m.sdd_min_mps2) || !isfinite(m.sdd_max_mps2) ||
        m.cap_mps < 0.0) {
        FUZZ_CHECK(r == FSA_CAPFRAME_STOPPED); /* a NaN never becomes a number */
    }
    FUZZ_CHECK(fsa_capframe_decode(frame, id, &d, &c2) == FSA_CAPFRAME_OK);
    FUZZ_CHECK(c2 == counter);
    if (r == FSA_CAPFRAME_STOPPED) {
        FUZZ_CHECK(d.cap_mps == 0.0 && d.sdd_min_mps2 == 0.0 && d.sdd_max_mps2 == 0.0);
        FUZZ_CHECK((d.flags & FSA_GOV_F_STOP) != 0);
    } else {
        FUZZ_CHECK(d.cap_mps <= m.cap_mps);
        if (m.sdd_max_mps2 - m.sdd_min_mps2 < 0.01 && d.sdd_min_mps2 == d.sdd_max_mps2 &&
            (d.sdd_max_mps2 > m.sdd_max_mps2 || d.sdd_min_mps2 < m.sdd_min_mps2)) {
            /* narrower than the grid, no grid point inside: the nearer one */
            FUZZ_CHECK(d.sdd_min_mps2 >= m.sdd_min_mps2 - 0.005 - 1e-9 &&
                       d.sdd_max_mps2 <= m.sdd_max_mps2 + 0.005 + 1e-9);
        } else {
            FUZZ_CHECK(d.sdd_max_mps2 <= m.sdd_max_mps2 && d.sdd_min_mps2 >= m.sdd_min_mps2);
        }
        FUZZ_CHECK(d.flags == (m.flags & FSA_CAPFRAME_FLAGS_MASK));
        if (m.flags & FSA_GOV_F_STOP) {
            FUZZ_CHECK(d.cap_mps == 0.0);
        }
    }
    return 0;
}
