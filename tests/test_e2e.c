/* AUTOSAR E2E Profile 1 receiver (fsa/e2e.h) and the cap-frame receiver
 * (fsa_capframe_rx_*): state sequences worked out by hand from the P01
 * check's definition (AUTOSAR SWS E2E Library, E2E_P01Check, 4.2: every
 * call first widens MaxDeltaCounter by one; the verdict from the CRC, the
 * first data, then the counter step against MaxDeltaCounter), not from the
 * code's output. */
#include "support.h"

#include <string.h>

#include "fsa/capframe.h"
#include "fsa/e2e.h"

#define DID FSA_CAPFRAME_DEFAULT_DATA_ID

static void frame(uint8_t counter, uint16_t did, uint8_t f[8])
{
    fsa_cap_msg m;
    fsa_capframe_encoding how = FSA_CAPFRAME_STOPPED;
    m.cap_mps = 2.0 + 0.1 * counter;
    m.sdd_min_mps2 = -1.0;
    m.sdd_max_mps2 = 1.0;
    m.flags = 0;
    m.reason = 2;
    assert_int_equal(fsa_capframe_encode(&m, counter, did, f, &how), FSA_OK);
    assert_int_equal(how, FSA_CAPFRAME_EXACT);
}

/* One check of counter c (or of no data with c < 0): the state after. */
static fsa_e2e_p01_status chk(const fsa_e2e_p01_config *cfg, fsa_e2e_p01_check_state *st, int c)
{
    uint8_t f[8];
    if (c < 0) {
        assert_int_equal(fsa_e2e_p01_check(cfg, st, NULL), FSA_OK);
    } else {
        frame((uint8_t)c, DID, f);
        assert_int_equal(fsa_e2e_p01_check(cfg, st, f), FSA_OK);
    }
    return st->status;
}

static void test_p01_sequence(void **state)
{
    fsa_e2e_p01_config cfg = fsa_e2e_p01_config_default(DID);
    fsa_e2e_p01_check_state st;
    uint8_t f[8];
    (void)state;
    assert_int_equal(cfg.data_length, 8);
    fsa_e2e_p01_check_init(&st);
    assert_int_equal(chk(&cfg, &st, -1), FSA_E2E_P01_NONEWDATA);
    assert_int_equal(chk(&cfg, &st, 0), FSA_E2E_P01_INITIAL);
    assert_int_equal(chk(&cfg, &st, 1), FSA_E2E_P01_OK);
    assert_int_equal(chk(&cfg, &st, 1), FSA_E2E_P01_REPEATED);
    assert_int_equal(chk(&cfg, &st, 2), FSA_E2E_P01_OK);
    /* one frame lost: step 2 <= MaxDeltaCounter (1, widened to 2) */
    assert_int_equal(chk(&cfg, &st, 4), FSA_E2E_P01_OKSOMELOST);
    assert_int_equal(st.lost_data, 1);
    /* step 6: wrong sequence; sync_counter_init 1 takes the new counter */
    assert_int_equal(chk(&cfg, &st, 10), FSA_E2E_P01_WRONGSEQUENCE);
    assert_int_equal(st.last_valid_counter, 10);
    assert_int_equal(chk(&cfg, &st, 11), FSA_E2E_P01_SYNC);
    assert_int_equal(chk(&cfg, &st, 12), FSA_E2E_P01_OK);
    /* a corrupted 13, then the intact one */
    frame(13, DID, f);
    f[4] ^= 0x20;
    assert_int_equal(fsa_e2e_p01_check(&cfg, &st, f), FSA_OK);
    assert_int_equal(st.status, FSA_E2E_P01_WRONGCRC);
    assert_int_equal(chk(&cfg, &st, 13), FSA_E2E_P01_OK);
    /* the wrap 14 -> 0 is a step of 1 */
    assert_int_equal(chk(&cfg, &st, 14), FSA_E2E_P01_OK);
    assert_int_equal(chk(&cfg, &st, 0), FSA_E2E_P01_OK);
    /* two cycles without data widen the step allowed to 4: 0 -> 3 is OK
     * with 2 lost (a cyclic receiver expects the frames it did not see) */
    assert_int_equal(chk(&cfg, &st, -1), FSA_E2E_P01_NONEWDATA);
    assert_int_equal(chk(&cfg, &st, -1), FSA_E2E_P01_NONEWDATA);
    assert_int_equal(chk(&cfg, &st, 3), FSA_E2E_P01_OKSOMELOST);
    assert_int_equal(st.lost_data, 2);
    /* counter 15 with a good CRC: refused as input, status kept */
    frame(14, DID, f);
    f[1] = (uint8_t)(f[1] | 0x0F);
    f[0] = fsa_capframe_crc(f, DID);
    assert_int_equal(fsa_e2e_p01_check(&cfg, &st, f), FSA_E_COUNTER);
    assert_int_equal(st.status, FSA_E2E_P01_OKSOMELOST);
    f[2] ^= 0x01; /* and with a bad CRC: the counter is checked first */
    assert_int_equal(fsa_e2e_p01_check(&cfg, &st, f), FSA_E_COUNTER);
    assert_int_equal(st.status, FSA_E2E_P01_OKSOMELOST);
    /* another producer's data ID: a CRC error */
    frame(4, (uint16_t)(DID ^ 0x0100), f);
    assert_int_equal(fsa_e2e_p01_check(&cfg, &st, f), FSA_OK);
    assert_int_equal(st.status, FSA_E2E_P01_WRONGCRC);
}

static void test_p01_repeats_then_sync(void **state)
{
    fsa_e2e_p01_config cfg = fsa_e2e_p01_config_default(DID);
    fsa_e2e_p01_check_state st;
    (void)state;
    cfg.max_no_new_or_repeated_data = 2;
    fsa_e2e_p01_check_init(&st);
    assert_int_equal(chk(&cfg, &st, 5), FSA_E2E_P01_INITIAL);
    assert_int_equal(chk(&cfg, &st, 5), FSA_E2E_P01_REPEATED);
    assert_int_equal(chk(&cfg, &st, -1), FSA_E2E_P01_NONEWDATA);
    assert_int_equal(chk(&cfg, &st, 5), FSA_E2E_P01_REPEATED);
    /* 3 no-new/repeated in a row > 2: SYNC, and the sync counter (1) restarts */
    assert_int_equal(chk(&cfg, &st, 6), FSA_E2E_P01_SYNC);
    assert_int_equal(chk(&cfg, &st, 7), FSA_E2E_P01_SYNC);
    assert_int_equal(chk(&cfg, &st, 8), FSA_E2E_P01_OK);
}

static void test_p01_without_sync(void **state)
{
    /* sync_counter_init 0 (AUTOSAR 4.0's machine): a wrong sequence does
     * not take the counter; a wider max_delta_counter_init tolerates loss. */
    fsa_e2e_p01_config cfg = fsa_e2e_p01_config_default(DID);
    fsa_e2e_p01_check_state st;
    (void)state;
    cfg.sync_counter_init = 0;
    cfg.max_delta_counter_init = 3;
    fsa_e2e_p01_check_init(&st);
    assert_int_equal(chk(&cfg, &st, 0), FSA_E2E_P01_INITIAL);
    assert_int_equal(chk(&cfg, &st, 4), FSA_E2E_P01_OKSOMELOST); /* 4 <= 3 + 1 */
    assert_int_equal(chk(&cfg, &st, 10), FSA_E2E_P01_WRONGSEQUENCE);
    assert_int_equal(st.last_valid_counter, 4);
    assert_int_equal(chk(&cfg, &st, 5), FSA_E2E_P01_OK);
}

static void test_p01_args(void **state)
{
    fsa_e2e_p01_config cfg = fsa_e2e_p01_config_default(DID);
    fsa_e2e_p01_check_state st;
    uint8_t f[8] = {0}, c = 15;
    (void)state;
    fsa_e2e_p01_check_init(&st);
    assert_int_equal(fsa_e2e_p01_check(NULL, &st, f), FSA_E_ARG);
    assert_int_equal(fsa_e2e_p01_check(&cfg, NULL, f), FSA_E_ARG);
    assert_int_equal(fsa_e2e_p01_protect(&cfg, &c, f), FSA_E_ARG);
    assert_int_equal(f[0], 0);
    cfg.data_length = 31;
    assert_int_equal(fsa_e2e_p01_config_ok(&cfg), 0);
    cfg.data_length = 8;
    cfg.max_delta_counter_init = 0;
    assert_int_equal(fsa_e2e_p01_config_ok(&cfg), 0);
    assert_string_equal(fsa_e2e_p01_status_str(FSA_E2E_P01_WRONGSEQUENCE),
                        "E2E_P01STATUS_WRONGSEQUENCE");
    /* AUTOSAR's values of the states */
    assert_int_equal(FSA_E2E_P01_NONEWDATA, 0x01);
    assert_int_equal(FSA_E2E_P01_INITIAL, 0x04);
    assert_int_equal(FSA_E2E_P01_WRONGSEQUENCE, 0x40);
}

static void test_capframe_rx(void **state)
{
    fsa_capframe_rx rx;
    fsa_capframe_rx_result r;
    uint8_t f[8];
    (void)state;
    assert_int_equal(fsa_capframe_rx_init(&rx, DID, 0), FSA_E_ARG);
    assert_int_equal(fsa_capframe_rx_init(&rx, DID, 60000), FSA_OK);
    frame(3, DID, f);
    assert_int_equal(fsa_capframe_rx_frame(&rx, 1000000, f, 8, &r), FSA_OK);
    assert_int_equal(r.e2e, FSA_E2E_P01_INITIAL);
    assert_int_equal(r.decode, FSA_OK);
    assert_int_equal(r.gap_us, -1);
    assert_false(fsa_capframe_rx_usable(&r)); /* continuity not known yet */
    frame(4, DID, f);
    assert_int_equal(fsa_capframe_rx_frame(&rx, 1020000, f, 8, &r), FSA_OK);
    assert_int_equal(r.e2e, FSA_E2E_P01_OK);
    assert_true(fsa_capframe_rx_usable(&r));
    assert_true(r.msg.cap_mps == 2.4 && r.counter == 4 && r.gap_us == 20000);
    /* 70 ms later: in sequence, but timed out */
    frame(5, DID, f);
    assert_int_equal(fsa_capframe_rx_frame(&rx, 1090000, f, 8, &r), FSA_OK);
    assert_int_equal(r.e2e, FSA_E2E_P01_OK);
    assert_true(r.timeout);
    assert_false(fsa_capframe_rx_usable(&r));
    /* a short frame: no E2E check */
    assert_int_equal(fsa_capframe_rx_frame(&rx, 1110000, f, 4, &r), FSA_OK);
    assert_int_equal(r.decode, FSA_E_DLC);
    assert_int_equal(r.e2e, FSA_E2E_P01_NONEWDATA);
    /* good CRC, inconsistent contents (STOP with a cap): E2E OK, not usable */
    frame(6, DID, f);
    f[7] |= 0x01;
    f[0] = fsa_capframe_crc(f, DID);
    assert_int_equal(fsa_capframe_rx_frame(&rx, 1130000, f, 8, &r), FSA_OK);
    assert_int_equal(r.e2e, FSA_E2E_P01_OK);
    assert_int_equal(r.decode, FSA_E_CONTENT);
    assert_false(fsa_capframe_rx_usable(&r));
    /* nothing for a while: no new data, timed out */
    assert_int_equal(fsa_capframe_rx_none(&rx, 1150000, &r), FSA_OK);
    assert_int_equal(r.e2e, FSA_E2E_P01_NONEWDATA);
    assert_false(r.timeout);
    assert_int_equal(fsa_capframe_rx_none(&rx, 1200000, &r), FSA_OK);
    assert_true(r.timeout);
    assert_int_equal(fsa_capframe_rx_frame(NULL, 0, f, 8, &r), FSA_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p01_sequence),
        cmocka_unit_test(test_p01_repeats_then_sync),
        cmocka_unit_test(test_p01_without_sync),
        cmocka_unit_test(test_p01_args),
        cmocka_unit_test(test_capframe_rx),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
