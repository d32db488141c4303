/* The speed-cap CAN frame codec (fsa/capframe.h): CRC against its definition
 * (AUTOSAR E2E P01) and the AUTOSAR CRC library check values, exact layout, round trips, rounding direction,
 * saturation, stop frames for unrepresentable input, error detection. */
#include "support.h"

#include <stdint.h>
#include <string.h>

#include "fsa/capframe.h"
#include "fsa/e2e.h"
#include "fsa/governor.h"
#include "fsa/reason.h"

#define DID FSA_CAPFRAME_DEFAULT_DATA_ID

static fsa_cap_msg msg(double cap, double lo, double hi, uint32_t flags, uint8_t reason)
{
    fsa_cap_msg m;
    m.cap_mps = cap;
    m.sdd_min_mps2 = lo;
    m.sdd_max_mps2 = hi;
    m.flags = flags;
    m.reason = reason;
    return m;
}


/* The CRC's definition, written apart from src/e2e.c: the remainder of
 * M(x) x^8 divided by G(x) = x^8 + x^4 + x^3 + x^2 + 1 (0x1D), by long
 * division over the message's bits (MSB first), which is the CRC with start
 * value 0x00 and final XOR 0x00 -- AUTOSAR E2E Profile 1's (SWS_E2E_00083). */
static uint8_t ref_remainder(const uint8_t *m, int n)
{
    uint8_t bits[8 * 40 + 8];
    int nb = 8 * n, i, j;
    unsigned r = 0;
    for (i = 0; i < nb; ++i) {
        bits[i] = (uint8_t)(m[i / 8] >> (7 - i % 8) & 1);
    }
    for (i = 0; i < 8; ++i) {
        bits[nb + i] = 0;
    }
    for (i = 0; i < nb; ++i) {
        if (bits[i]) {
            static const uint8_t g[9] = {1, 0, 0, 0, 1, 1, 1, 0, 1};
            for (j = 0; j < 9; ++j) {
                bits[i + j] ^= g[j];
            }
        }
    }
    for (i = 0; i < 8; ++i) {
        r = r << 1 | bits[nb + i];
    }
    return (uint8_t)r;
}

/* The P01 CRC of a frame by the definition: over the data ID's low byte,
 * its high byte, then bytes 1..7. */
static uint8_t ref_p01(const uint8_t f[8], uint16_t did)
{
    uint8_t m[9];
    m[0] = (uint8_t)(did & 0xFF);
    m[1] = (uint8_t)(did >> 8);
    memcpy(m + 2, f + 1, 7);
    return ref_remainder(m, 9);
}

static int hex_bytes(const char *hex, uint8_t *buf)
{
    int n = (int)strlen(hex) / 2, k;
    for (k = 0; k < n; ++k) {
        unsigned b;
        assert_int_equal(sscanf(hex + 2 * k, "%2x", &b), 1);
        buf[k] = (uint8_t)b;
    }
    return n;
}

static void test_crc_check_values(void **state)
{
    /* The register with start 0xFF and XOR 0xFF is the SAE J1850 standard
     * (check value 0x4B) and AUTOSAR's Crc_CalculateCRC8, whose SWS CRC
     * Library examples these are. */
    static const struct {
        const char *hex;
        uint8_t crc;
    } v[] = {{"00000000", 0x59}, {"F20183", 0x37}, {"0FAA0055", 0x79}, {"00FF5511", 0xB8},
             {"332255AABBCCDDEEFF", 0xCB}, {"926B55", 0x8C}, {"FFFFFFFF", 0x74}};
    uint8_t buf[16];
    size_t i;
    int k;
    (void)state;
    assert_int_equal(fsa_e2e_crc8(0xFF, (const uint8_t *)"123456789", 9) ^ 0xFF, 0x4B);
    /* P01's start 0x00, XOR 0x00: check value 0x37 (CRC-8/SAE-J1850 with
     * zero start and XOR); one byte 0x01 gives the polynomial itself. */
    assert_int_equal(fsa_e2e_crc8(0x00, (const uint8_t *)"123456789", 9), 0x37);
    assert_int_equal(ref_remainder((const uint8_t *)"123456789", 9), 0x37);
    buf[0] = 0x01;
    assert_int_equal(fsa_e2e_crc8(0x00, buf, 1), 0x1D);
    for (i = 0; i < sizeof v / sizeof v[0]; ++i) {
        int n = hex_bytes(v[i].hex, buf);
        assert_int_equal(fsa_e2e_crc8(0xFF, buf, n) ^ 0xFF, v[i].crc);
        assert_int_equal(fsa_e2e_crc8(0x00, buf, n), ref_remainder(buf, n));
        /* Chaining: split anywhere and continue with the register. */
        for (k = 0; k <= n; ++k) {
            assert_int_equal(fsa_e2e_crc8(fsa_e2e_crc8(0xFF, buf, k), buf + k, n - k) ^ 0xFF,
                             v[i].crc);
        }
    }
}

/* The frame's CRC is P01's: equal to the definition on many frames; linear
 * (start 0x00, XOR 0x00: CRC(a ^ b) = CRC(a) ^ CRC(b), which the standard
 * J1850 start and XOR would break); 0 for data ID 0 and an all-zero frame. */
static void test_p01_crc_definition(void **state)
{
    uint64_t seed = 0x9E3779B97F4A7C15ull;
    uint8_t a[8], b[8], x[8];
    int n, k;
    (void)state;
    memset(a, 0, sizeof a);
    assert_int_equal(fsa_capframe_crc(a, 0x0000), 0x00);
    for (n = 0; n < 2000; ++n) {
        uint16_t da = (uint16_t)(test_uniform(&seed) * 65536.0);
        uint16_t db = (uint16_t)(test_uniform(&seed) * 65536.0);
        for (k = 0; k < 8; ++k) {
            a[k] = (uint8_t)(test_uniform(&seed) * 256.0);
            b[k] = (uint8_t)(test_uniform(&seed) * 256.0);
            x[k] = (uint8_t)(a[k] ^ b[k]);
        }
        assert_int_equal(fsa_capframe_crc(a, da), ref_p01(a, da));
        assert_int_equal(fsa_capframe_crc(x, (uint16_t)(da ^ db)),
                         fsa_capframe_crc(a, da) ^ fsa_capframe_crc(b, db));
    }
    /* The E2E library's protect step writes what the codec writes. */
    {
        fsa_e2e_p01_config c = fsa_e2e_p01_config_default(FSA_CAPFRAME_DEFAULT_DATA_ID);
        fsa_cap_msg m = msg(3.25, -2.0, 1.0, FSA_GOV_F_PLAN, 1);
        uint8_t ctr = 9;
        assert_int_equal(fsa_capframe_encode(&m, 9, FSA_CAPFRAME_DEFAULT_DATA_ID, a), FSA_CAPFRAME_OK);
        memcpy(b, a, 8);
        b[0] = 0;
        b[1] &= 0xF0;
        assert_int_equal(fsa_e2e_p01_protect(&c, &ctr, b), FSA_OK);
        assert_memory_equal(a, b, 8);
        assert_int_equal(ctr, 10);
        assert_int_equal(a[0], ref_p01(a, FSA_CAPFRAME_DEFAULT_DATA_ID));
    }
}

static void test_layout_golden(void **state)
{
    /* cap 5 m/s = 5000 = 0x1388; sdd_min -3 = -300 = 0xED4 (12-bit);
     * sdd_max 1.5 = 150 = 0x096; flags TRUNCATED|PLAN = 0x84; reason 2;
     * counter 7. P01 CRC over A5 0F 27 88 13 D4 6E 09 84 (data ID low,
     * high, bytes 1..7) = 0xAE (polynomial long division, worked out in
     * Python apart from this code). */
    static const uint8_t want[8] = {0xAE, 0x27, 0x88, 0x13, 0xD4, 0x6E, 0x09, 0x84};
    fsa_cap_msg m = msg(5.0, -3.0, 1.5, FSA_GOV_F_TRUNCATED | FSA_GOV_F_PLAN, 2), d;
    uint8_t f[8], c = 99;
    (void)state;
    assert_int_equal(fsa_capframe_encode(&m, 7, 0x0FA5, f), FSA_CAPFRAME_OK);
    assert_memory_equal(f, want, 8);
    assert_int_equal(fsa_capframe_decode(f, 0x0FA5, &d, &c), FSA_CAPFRAME_OK);
    assert_int_equal(c, 7);
    assert_true(d.cap_mps == 5.0 && d.sdd_min_mps2 == -3.0 && d.sdd_max_mps2 == 1.5);
    assert_int_equal(d.flags, FSA_GOV_F_TRUNCATED | FSA_GOV_F_PLAN);
    assert_int_equal(d.reason, 2);
}

/* Every grid value round-trips exactly (decode(encode) == input). */
static void test_roundtrip_grid(void **state)
{
    int32_t raw, k;
    uint8_t f[8], c;
    fsa_cap_msg m, d;
    (void)state;
    for (raw = 0; raw <= 65535; ++raw) {
        m = msg(raw / 1000.0, -1.0, 1.0, 0, 0);
        assert_int_equal(fsa_capframe_encode(&m, (uint8_t)(raw % 15), DID, f), FSA_CAPFRAME_OK);
        assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
        if (d.cap_mps != m.cap_mps || c != raw % 15) {
            print_error("cap raw %d: got %.17g counter %d\n", (int)raw, d.cap_mps, c);
            fail();
        }
    }
    for (raw = -2048; raw <= 2047; ++raw) {
        /* [raw, raw] and [raw, raw + 37]: both edges on the grid. */
        for (k = 0; k <= 37; k += 37) {
            int32_t hi = raw + k > 2047 ? 2047 : raw + k;
            m = msg(1.0, raw / 100.0, hi / 100.0, FSA_GOV_F_OVERSPEED, 1);
            assert_int_equal(fsa_capframe_encode(&m, 3, DID, f), FSA_CAPFRAME_OK);
            assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
            if (d.sdd_min_mps2 != m.sdd_min_mps2 || d.sdd_max_mps2 != m.sdd_max_mps2) {
                print_error("sdd raw %d..%d: got %.17g %.17g\n", (int)raw, (int)hi,
                            d.sdd_min_mps2, d.sdd_max_mps2);
                fail();
            }
        }
    }
}

/* Off-grid values: the cap rounds down, the interval rounds inwards, each by
 * less than one step. */
static void test_rounding_direction(void **state)
{
    uint64_t s = 0x9E3779B97F4A7C15ull;
    int i;
    uint8_t f[8], c;
    fsa_cap_msg m, d;
    (void)state;
    for (i = 0; i < 200000; ++i) {
        double cap = test_uniform(&s) * 70.0, lo = -20.0 * test_uniform(&s), hi = lo + 0.02 + 19.0 * test_uniform(&s);
        fsa_capframe_result r;
        if (i % 7 == 0) {
            hi = fabs(hi) + 0.02; /* symmetric */
            lo = -hi;
        }
        m = msg(cap, lo, hi, 0, 1);
        r = fsa_capframe_encode(&m, 0, DID, f);
        if (!(r == FSA_CAPFRAME_OK || (r == FSA_CAPFRAME_SATURATED && cap > 65.535))) {
            print_error("in %.17g [%.17g, %.17g]: %s\n", cap, lo, hi, fsa_capframe_result_str(r));
            fail();
        }
        assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
        if (!(d.cap_mps <= cap && (cap > 65.535 || cap - d.cap_mps < 0.001 + 1e-12) &&
              d.sdd_max_mps2 <= hi && hi - d.sdd_max_mps2 < 0.01 + 1e-12 && d.sdd_min_mps2 >= lo &&
              d.sdd_min_mps2 - lo < 0.01 + 1e-12)) {
            print_error("in %.17g [%.17g, %.17g] out %.17g [%.17g, %.17g]\n", cap, lo, hi,
                        d.cap_mps, d.sdd_min_mps2, d.sdd_max_mps2);
            fail();
        }
    }
    /* Just below a grid point: never rounds up to it. */
    m = msg(nextafter(1.234, 0.0), nextafter(-2.5, 0.0), nextafter(2.5, 0.0), 0, 0);
    assert_int_equal(fsa_capframe_encode(&m, 0, DID, f), FSA_CAPFRAME_OK);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
    assert_true(d.cap_mps == 1.233);
    assert_true(d.sdd_min_mps2 == -2.49);
    assert_true(d.sdd_max_mps2 == 2.49);
    /* Negative zero is a zero cap. */
    m = msg(-0.0, -0.0, 0.0, 0, 0);
    assert_int_equal(fsa_capframe_encode(&m, 0, DID, f), FSA_CAPFRAME_OK);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
    assert_true(d.cap_mps == 0.0 && d.sdd_min_mps2 == 0.0 && d.sdd_max_mps2 == 0.0);
}

static void expect_decoded(const fsa_cap_msg *m, fsa_capframe_result want_r, double cap, double lo,
                           double hi)
{
    uint8_t f[8], c;
    fsa_cap_msg d;
    assert_int_equal(fsa_capframe_encode(m, 0, DID, f), want_r);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
    if (d.cap_mps != cap || d.sdd_min_mps2 != lo || d.sdd_max_mps2 != hi) {
        print_error("got %.17g [%.17g, %.17g], want %.17g [%.17g, %.17g]\n", d.cap_mps,
                    d.sdd_min_mps2, d.sdd_max_mps2, cap, lo, hi);
        fail();
    }
}

static void test_saturation(void **state)
{
    fsa_cap_msg m;
    (void)state;
    m = msg(65.535, -20.48, 20.47, 0, 0); /* the range edges: exact */
    expect_decoded(&m, FSA_CAPFRAME_OK, 65.535, -20.48, 20.47);
    m = msg(1e9, -1e9, 1e9, 0, 0); /* all clamped inwards */
    expect_decoded(&m, FSA_CAPFRAME_SATURATED, 65.535, -20.48, 20.47);
    m = msg(70.0, -1.0, 1.0, 0, 0);
    expect_decoded(&m, FSA_CAPFRAME_SATURATED, 65.535, -1.0, 1.0);
    m = msg(3.0, -25.0, -20.0, FSA_GOV_F_OVERSPEED, 0); /* lo below range: up to -20.48 */
    expect_decoded(&m, FSA_CAPFRAME_SATURATED, 3.0, -20.48, -20.0);
    m = msg(3.0, 20.0, 30.0, 0, 0); /* hi above range: down to 20.47 */
    expect_decoded(&m, FSA_CAPFRAME_SATURATED, 3.0, 20.0, 20.47);
}

static void expect_stop(const fsa_cap_msg *m)
{
    uint8_t f[8], c;
    fsa_cap_msg d;
    assert_int_equal(fsa_capframe_encode(m, 5, DID, f), FSA_CAPFRAME_STOPPED);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
    assert_int_equal(c, 5);
    assert_true(d.cap_mps == 0.0 && d.sdd_min_mps2 == 0.0 && d.sdd_max_mps2 == 0.0);
    assert_true(d.flags & FSA_GOV_F_STOP);
    assert_int_equal(d.flags, (m->flags | FSA_GOV_F_STOP) & 0xFFu);
    assert_int_equal(d.reason, FSA_CAPFRAME_REASON_INVALID);
}

static void test_nonfinite_and_unrepresentable_stop(void **state)
{
    const double bad[] = {NAN, -NAN, INFINITY, -INFINITY};
    size_t i;
    fsa_cap_msg m;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        m = msg(bad[i], -1.0, 1.0, 0, 0);
        expect_stop(&m);
        m = msg(2.0, bad[i], 1.0, FSA_GOV_F_TRUNCATED, 1);
        expect_stop(&m);
        m = msg(2.0, -1.0, bad[i], 0, 2);
        expect_stop(&m);
    }
    m = msg(-0.5, -1.0, 1.0, 0, 0); /* negative cap */
    expect_stop(&m);
    m = msg(1.0, 1.0, -1.0, 0, 0); /* sdd_min > sdd_max */
    expect_stop(&m);
    m = msg(1.0, -30.0, -25.0, FSA_GOV_F_OVERSPEED, 0); /* all below the range */
    expect_stop(&m);
    m = msg(1.0, 21.0, 22.0, 0, 0); /* all above the range */
    expect_stop(&m);
    m = msg(1.0, -1.0, 1.0, 0, 15); /* reason out of range */
    expect_stop(&m);
    m = msg(1.0, -1.0, 1.0, 0, 200);
    expect_stop(&m);
}

/* An interval narrower than the 0.01 m/s^2 grid between two grid points
 * (the governor at its FSA's apex: one acceleration allowed) is the grid
 * point nearer to its middle, not a STOP (full brakes): at most half a step
 * outside it. */
static void test_narrow_interval_nearest_grid_point(void **state)
{
    const double lo[] = {0.001, 0.007, -0.5031, -0.5031, 7.3641, -7.8458};
    const double hi[] = {0.003, 0.009, -0.5031, -0.5029, 7.3643, -7.8449};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof lo / sizeof lo[0]; ++i) {
        const double g = round((lo[i] + hi[i]) * 50.0) / 100.0; /* nearest of the 0.01 grid */
        fsa_cap_msg m = msg(2.0, lo[i], hi[i], FSA_GOV_F_OVERSPEED, FSA_REASON_DSM);
        expect_decoded(&m, FSA_CAPFRAME_OK, 2.0, g, g);
        assert_true(g >= lo[i] - 0.005 - 1e-12 && g <= hi[i] + 0.005 + 1e-12);
    }
}

static void test_stop_flag_forces_zero_cap(void **state)
{
    fsa_cap_msg m = msg(4.0, 0.0, 0.0, FSA_GOV_F_STOP | FSA_GOV_F_STALE_POSE, FSA_REASON_STALE_POSE);
    uint8_t f[8], c;
    fsa_cap_msg d;
    (void)state;
    assert_int_equal(fsa_capframe_encode(&m, 1, DID, f), FSA_CAPFRAME_OK);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
    assert_true(d.cap_mps == 0.0);
    assert_int_equal(d.flags, FSA_GOV_F_STOP | FSA_GOV_F_STALE_POSE);
    assert_int_equal(d.reason, FSA_REASON_STALE_POSE);
}

static void test_flags_and_reasons(void **state)
{
    uint32_t fl;
    uint8_t r, f[8], c;
    fsa_cap_msg m, d;
    (void)state;
    for (fl = 0; fl < 0x200u; ++fl) {
        for (r = 0; r < 15; ++r) {
            m = msg((fl & FSA_GOV_F_STOP) ? 0.0 : 2.5, -1.0, 0.5, fl, r);
            assert_int_equal(fsa_capframe_encode(&m, r, DID, f), FSA_CAPFRAME_OK);
            assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
            assert_int_equal(d.flags, fl & 0xFFu); /* FSA_GOV_F_REDUCED is dropped */
            assert_int_equal(d.reason, r);
        }
    }
}

static void make_frames(uint8_t frames[][8], int n)
{
    int i;
    uint64_t s = 12345;
    for (i = 0; i < n; ++i) {
        fsa_cap_msg m = msg(test_uniform(&s) * 12.0, -6.0 * test_uniform(&s), 3.0 * test_uniform(&s), (uint32_t)(i * 37) & 0x7Eu,
                            (uint8_t)(i % 11));
        assert_int_equal(fsa_capframe_encode(&m, (uint8_t)(i % 15), DID, frames[i]),
                         FSA_CAPFRAME_OK);
    }
}

/* CRC-8 0x1D detects every 1- and 2-bit error in the 64-bit frame. */
/* The governor's output as the frame's message (fsa_governor_cap_msg): the
 * frame carries its cap, accelerations, flags (bits 0..7) and reason, never
 * promising more (cap down, interval inwards, capframe.h); no output at
 * all (NULL) is a STOP frame. */
static void test_from_governor_output(void **state)
{
    fsa_governor_output o;
    fsa_cap_msg m, d;
    uint8_t f[8], c;
    (void)state;
    memset(&o, 0, sizeof o);
    o.cap_mps = 4.2371;
    o.sdd_min_mps2 = -3.456;
    o.sdd_max_mps2 = 1.238;
    o.binding_s_m = 7.5;
    o.flags = FSA_GOV_F_OVERSPEED | FSA_GOV_F_PLAN | FSA_GOV_F_REDUCED;
    o.reason = FSA_REASON_HORIZON;
    m = fsa_governor_cap_msg(&o);
    assert_true(m.cap_mps == o.cap_mps && m.sdd_min_mps2 == o.sdd_min_mps2 &&
                m.sdd_max_mps2 == o.sdd_max_mps2);
    assert_int_equal(m.flags, o.flags);
    assert_int_equal(m.reason, FSA_REASON_HORIZON);
    assert_int_equal(fsa_capframe_encode(&m, 3, DID, f), FSA_CAPFRAME_OK);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_OK);
    assert_true(d.cap_mps == 4.237 && d.sdd_min_mps2 == -3.45 && d.sdd_max_mps2 == 1.23);
    assert_int_equal(d.flags, FSA_GOV_F_OVERSPEED | FSA_GOV_F_PLAN); /* REDUCED is bit 8 */
    assert_int_equal(d.reason, FSA_REASON_HORIZON);
    m = fsa_governor_cap_msg(NULL);
    assert_true(m.cap_mps == 0.0 && (m.flags & FSA_GOV_F_STOP));
    expect_stop(&m);
}

static void test_bit_flips_detected(void **state)
{
    uint8_t frames[30][8], f[8], c;
    fsa_cap_msg d;
    int i, a, b;
    (void)state;
    make_frames(frames, 30);
    for (i = 0; i < 30; ++i) {
        assert_int_equal(fsa_capframe_decode(frames[i], DID, &d, &c), FSA_CAPFRAME_OK);
        for (a = 0; a < 64; ++a) {
            memcpy(f, frames[i], 8);
            f[a / 8] ^= (uint8_t)(1u << (a % 8));
            assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_E_CRC);
            for (b = a + 1; b < 64; ++b) {
                f[b / 8] ^= (uint8_t)(1u << (b % 8));
                if (fsa_capframe_decode(f, DID, &d, &c) != FSA_CAPFRAME_E_CRC) {
                    print_error("frame %d: bits %d and %d flipped undetected\n", i, a, b);
                    fail();
                }
                f[b / 8] ^= (uint8_t)(1u << (b % 8));
            }
        }
    }
}

static void test_wrong_data_id(void **state)
{
    uint8_t frames[30][8], c;
    fsa_cap_msg d;
    int i, b, caught = 0, total = 0;
    uint32_t id;
    (void)state;
    make_frames(frames, 30);
    for (i = 0; i < 30; ++i) {
        for (b = 0; b < 16; ++b) { /* every data ID one bit away: always */
            c = 77;
            assert_int_equal(fsa_capframe_decode(frames[i], (uint16_t)(DID ^ (1u << b)), &d, &c),
                             FSA_CAPFRAME_E_CRC);
            assert_int_equal(c, 77); /* untouched on error */
        }
        for (id = 0; id <= 0xFFFFu; id += 7) { /* arbitrary others: all but ~1/256 */
            if (id == DID) {
                continue;
            }
            ++total;
            caught += fsa_capframe_decode(frames[i], (uint16_t)id, &d, &c) != FSA_CAPFRAME_OK;
        }
    }
    assert_true(caught > total - total / 100);
}

static void test_counter(void **state)
{
    uint8_t c, n, f[8], got;
    fsa_cap_msg m = msg(1.0, -1.0, 1.0, 0, 0), d;
    (void)state;
    for (c = 0; c < 14; ++c) {
        assert_int_equal(fsa_capframe_next_counter(c), c + 1);
    }
    assert_int_equal(fsa_capframe_next_counter(14), 0);
    assert_int_equal(fsa_capframe_next_counter(15), 0);
    /* 0..14 round-trip; a wrap after 14 gives 0 again. */
    for (n = 0, c = 0; n < 40; ++n, c = fsa_capframe_next_counter(c)) {
        assert_int_equal(fsa_capframe_encode(&m, c, DID, f), FSA_CAPFRAME_OK);
        assert_int_equal(fsa_capframe_decode(f, DID, &d, &got), FSA_CAPFRAME_OK);
        assert_int_equal(got, n % 15);
    }
    assert_int_equal(fsa_capframe_encode(&m, 15, DID, f), FSA_CAPFRAME_E_ARG);
    /* Counter 15 with a good CRC is still refused. */
    assert_int_equal(fsa_capframe_encode(&m, 14, DID, f), FSA_CAPFRAME_OK);
    f[1] = (uint8_t)(f[1] | 0x0F);
    f[0] = fsa_capframe_crc(f, DID);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &got), FSA_CAPFRAME_E_COUNTER);
}

static void test_decode_content(void **state)
{
    uint8_t f[8], c;
    fsa_cap_msg m = msg(1.0, -1.0, 1.0, 0, 0), d;
    (void)state;
    /* sdd_min > sdd_max with a good CRC. */
    assert_int_equal(fsa_capframe_encode(&m, 0, DID, f), FSA_CAPFRAME_OK);
    f[4] = 0xFF;
    f[5] = (uint8_t)((f[5] & 0xF0) | 0x07); /* sdd_min = 2047 */
    f[0] = fsa_capframe_crc(f, DID);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_E_CONTENT);
    /* STOP with a cap > 0. */
    assert_int_equal(fsa_capframe_encode(&m, 0, DID, f), FSA_CAPFRAME_OK);
    f[7] |= FSA_GOV_F_STOP;
    f[0] = fsa_capframe_crc(f, DID);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_E_CONTENT);
    /* Reason 15 without STOP. */
    assert_int_equal(fsa_capframe_encode(&m, 0, DID, f), FSA_CAPFRAME_OK);
    f[1] |= 0xF0;
    f[0] = fsa_capframe_crc(f, DID);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, &c), FSA_CAPFRAME_E_CONTENT);
}

static void test_null_args(void **state)
{
    uint8_t f[8] = {0}, c;
    fsa_cap_msg m = msg(1.0, -1.0, 1.0, 0, 0), d;
    (void)state;
    assert_int_equal(fsa_capframe_encode(NULL, 0, DID, f), FSA_CAPFRAME_E_ARG);
    assert_int_equal(fsa_capframe_encode(&m, 0, DID, NULL), FSA_CAPFRAME_E_ARG);
    assert_int_equal(fsa_capframe_decode(NULL, DID, &d, &c), FSA_CAPFRAME_E_ARG);
    assert_int_equal(fsa_capframe_decode(f, DID, NULL, &c), FSA_CAPFRAME_E_ARG);
    assert_int_equal(fsa_capframe_decode(f, DID, &d, NULL), FSA_CAPFRAME_E_ARG);
    assert_string_equal(fsa_capframe_result_str(FSA_CAPFRAME_E_CRC), "crc mismatch");
    assert_string_equal(fsa_capframe_result_str((fsa_capframe_result)42), "unknown result");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_values),
        cmocka_unit_test(test_p01_crc_definition),
        cmocka_unit_test(test_layout_golden),
        cmocka_unit_test(test_roundtrip_grid),
        cmocka_unit_test(test_rounding_direction),
        cmocka_unit_test(test_saturation),
        cmocka_unit_test(test_nonfinite_and_unrepresentable_stop),
        cmocka_unit_test(test_narrow_interval_nearest_grid_point),
        cmocka_unit_test(test_stop_flag_forces_zero_cap),
        cmocka_unit_test(test_flags_and_reasons),
        cmocka_unit_test(test_from_governor_output),
        cmocka_unit_test(test_bit_flips_detected),
        cmocka_unit_test(test_wrong_data_id),
        cmocka_unit_test(test_counter),
        cmocka_unit_test(test_decode_content),
        cmocka_unit_test(test_null_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
