/**
 * @file capframe.h
 * @brief The speed-cap CAN frame: encoder and decoder of the governor's
 *        output as one classic CAN frame (DLC 8), protected by AUTOSAR E2E
 *        Profile 1 (CRC-8 over a data ID and the payload, 4-bit alive
 *        counter), and the receiver's check (P01 states, timeout).
 *
 * Pure C99: no I/O, no heap, no globals. The SocketCAN port
 * (ports/can/fsa_can.h) sends these frames; ports/can/fsa_cap.dbc describes
 * the same layout for CAN tools.
 *
 * Layout (CAN ID configurable, default 0x3A0; multi-byte fields little
 * endian, i.e. Intel / DBC "@1"; bit n = bit (n % 8) of byte n / 8):
 *
 * | bits  | byte(s)        | field    | type     | scale          | range                 |
 * | ----- | -------------- | -------- | -------- | -------------- | --------------------- |
 * | 0-7   | 0              | CRC      | uint8    | -              | CRC-8 SAE J1850       |
 * | 8-11  | 1 low nibble   | counter  | uint4    | 1              | 0..14 (15 never sent) |
 * | 12-15 | 1 high nibble  | reason   | uint4    | 1              | fsa_reason 0..11, 15 = invalid input |
 * | 16-31 | 2 (LSB), 3     | cap      | uint16   | 0.001 m/s      | 0 .. 65.535 m/s       |
 * | 32-43 | 4, 5 low nib.  | sdd_min  | int12    | 0.01 m/s^2     | -20.48 .. 20.47 m/s^2 |
 * | 44-55 | 5 high nib., 6 | sdd_max  | int12    | 0.01 m/s^2     | -20.48 .. 20.47 m/s^2 |
 * | 56-63 | 7              | flags    | 8 bits   | FSA_GOV_F_* bits 0..7 | STOP, OVERSPEED, TRUNCATED, UNKNOWN_AHEAD, STALE_TERRAIN, EMPTY_AHEAD, STALE_POSE, PLAN |
 *
 * The int12 fields are two's complement: sdd_min = byte4 | (byte5 & 0x0F) << 8,
 * sdd_max = byte5 >> 4 | byte6 << 4, each sign-extended from bit 11.
 * Only FSA_GOV_F_* bits 0..7 travel; higher bits (FSA_GOV_F_REDUCED, which
 * is informational) are dropped.
 *
 * Protection: AUTOSAR E2E Profile 1 exactly (fsa/e2e.h): CRC-8 SAE J1850
 * polynomial 0x1D with P01's start value 0x00 and final XOR 0x00 (not the
 * J1850 standard's 0xFF / 0xFF), over the 16-bit data ID, low byte then
 * high byte (data ID mode BOTH), then payload bytes 1..7; CRC offset 0,
 * counter offset 8 (low nibble of byte 1). The data ID is not transmitted:
 * a receiver configured with another data ID sees a CRC error, so a frame
 * sent on the right CAN ID by the wrong producer is rejected. The settings
 * of a stock AUTOSAR E2E library's receiver: E2E_P01_DATAID_BOTH,
 * CRCOffset 0, CounterOffset 8, DataLength 64 and this data ID (checked
 * against tests/check_e2e_p01.py, a P01 receiver written apart from this
 * code; no vendor library was run).
 *
 * Alive counter: the sender increments it by 1 modulo 15 for each frame it
 * hands to the bus (0, 1, ..., 14, 0, ...); 15 is never sent and decodes as
 * an error. fsa_capframe_decode() checks one frame; the receiver
 * (fsa_capframe_rx_*) adds P01's continuity check (repeat, loss, sequence)
 * and the timeout.
 *
 * Rounding and limits: the encoded values never promise the controller more
 * than the governor allowed. The cap rounds DOWN to the 0.001 m/s grid and
 * saturates at 65.535 m/s. The allowed acceleration interval
 * [sdd_min, sdd_max] is rounded INWARDS: sdd_max down, sdd_min up, each to
 * the 0.01 m/s^2 grid; sdd_max above 20.47 saturates to 20.47 and sdd_min
 * below -20.48 to -20.48 (both inwards). Guaranteed (in doubles):
 * decode(encode(m)).cap <= m.cap, .sdd_max <= m.sdd_max, .sdd_min >= m.sdd_min,
 * except for an interval narrower than the grid that holds no grid point (a
 * one-point interval: the governor at its FSA's apex, where the only
 * acceleration allowed is one value): it encodes as the one grid point
 * nearer to its middle, sdd_min = sdd_max, at most 0.005 m/s^2 outside it
 * (a STOP would mean full brakes where only that acceleration is allowed).
 * When the interval cannot be honoured -- a NaN or infinite cap or
 * acceleration, a negative cap, sdd_min > sdd_max, an interval lying
 * outside the range (sdd_max < -20.48 or sdd_min > 20.47), or a reason >
 * 14 -- encode() writes a STOP frame instead
 * (cap 0, sdd_min = sdd_max = 0, flags = the input's | FSA_GOV_F_STOP,
 * reason FSA_CAPFRAME_REASON_INVALID) and returns FSA_CAPFRAME_STOPPED. A
 * non-finite value is never encoded as a number. Input flags with
 * FSA_GOV_F_STOP set always encode cap 0.
 */
#ifndef FSA_CAPFRAME_H
#define FSA_CAPFRAME_H

#include <stdint.h>

#include "fsa/e2e.h"
#include "fsa/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default CAN identifier of the cap frame (11-bit), 0x3A0 = 928. */
#define FSA_CAPFRAME_DEFAULT_CAN_ID 0x3A0u
/** Default E2E data ID mixed into the CRC. */
#define FSA_CAPFRAME_DEFAULT_DATA_ID 0x0FA5u
/** Frame length, bytes (classic CAN, DLC 8). */
#define FSA_CAPFRAME_DLC 8
/** Counter values 0..FSA_CAPFRAME_COUNTER_MAX; the counter wraps after it. */
#define FSA_CAPFRAME_COUNTER_MAX 14u
/** Reason code on the wire for input the encoder could not represent. */
#define FSA_CAPFRAME_REASON_INVALID 15u
/** Scales: physical = raw * scale. */
#define FSA_CAPFRAME_CAP_SCALE 0.001
#define FSA_CAPFRAME_SDD_SCALE 0.01
/** Largest cap on the wire, m/s. */
#define FSA_CAPFRAME_CAP_MAX_MPS 65.535
/** Acceleration range on the wire, m/s^2. */
#define FSA_CAPFRAME_SDD_MIN_MPS2 (-20.48)
#define FSA_CAPFRAME_SDD_MAX_MPS2 20.47
/** FSA_GOV_F_* bits that travel in byte 7. */
#define FSA_CAPFRAME_FLAGS_MASK 0xFFu

/** One cap message (the fields of fsa_governor_output the controller needs). */
typedef struct fsa_cap_msg {
    double cap_mps;                    /**< speed cap, m/s */
    double sdd_min_mps2, sdd_max_mps2; /**< accelerations allowed now, m/s^2 */
    uint32_t flags;                    /**< FSA_GOV_F_* of reason.h */
    uint8_t reason;                    /**< fsa_reason of reason.h, or FSA_CAPFRAME_REASON_INVALID */
} fsa_cap_msg;

/** Results of the codec: >= 0 a frame was written / decoded, < 0 an error. */
typedef enum fsa_capframe_result {
    FSA_CAPFRAME_OK = 0,        /**< encoded / decoded exactly as documented */
    FSA_CAPFRAME_SATURATED = 1, /**< encode: a value was clamped (inwards) to its range */
    FSA_CAPFRAME_STOPPED = 2,   /**< encode: input not representable, STOP frame written */
    FSA_CAPFRAME_E_ARG = -1,    /**< NULL pointer, or encode counter > 14 (nothing written) */
    FSA_CAPFRAME_E_CRC = -2,    /**< decode: CRC mismatch (corruption or wrong data ID) */
    FSA_CAPFRAME_E_COUNTER = -3,/**< decode: counter 15, never sent */
    FSA_CAPFRAME_E_CONTENT = -4,/**< decode: CRC good but contents inconsistent (a STOP
                                     frame with cap > 0, or sdd_min > sdd_max) */
    FSA_CAPFRAME_E_DLC = -5     /**< receiver: the frame's length is not 8 */
} fsa_capframe_result;

/** The frame CRC, AUTOSAR E2E P01 (see above): over data_id (low byte,
 *  high byte) then data[1..7], start 0x00, XOR 0x00 (fsa_e2e_p01_crc). data
 *  is not checked (8 bytes). No errors; O(1): nine bytes, integer only. */
uint8_t fsa_capframe_crc(const uint8_t data[8], uint16_t data_id);

/**
 * Encode m with alive counter counter (0..14) into data[8].
 * @return FSA_CAPFRAME_OK, _SATURATED (clamped inwards), _STOPPED (a STOP
 *         frame was written instead, see above), or _E_ARG (NULL, counter
 *         > 14; data untouched).
 * Cost: O(1): a few double operations and the CRC; callable from an
 * interrupt with the FPU context saved (docs/threads.md).
 */
fsa_capframe_result fsa_capframe_encode(const fsa_cap_msg *m, uint8_t counter, uint16_t data_id,
                                        uint8_t data[8]);

/**
 * Decode data[8] checked against data_id. On success fills *out and
 * *counter (both required). The decoded values are raw * scale exactly
 * (raw / 1000.0, raw / 100.0); flags holds bits 0..7 only.
 * @return FSA_CAPFRAME_OK, or _E_ARG (NULL), _E_CRC, _E_COUNTER, _E_CONTENT;
 *         on an error *out and *counter are left untouched.
 * Cost: O(1): the CRC and a few conversions (as fsa_capframe_encode).
 */
fsa_capframe_result fsa_capframe_decode(const uint8_t data[8], uint16_t data_id, fsa_cap_msg *out,
                                        uint8_t *counter);

/** Next alive counter after c: (c + 1) mod 15; any c >= 14 gives 0. No
 *  errors; O(1). */
uint8_t fsa_capframe_next_counter(uint8_t c);

/**
 * The receiver (a controller's side, fsa-can-monitor's): AUTOSAR E2E P01's
 * check (fsa_e2e_p01_config_default: a counter step of 1, 1 sync check)
 * plus the frame's decode and a timeout on the gap between frames.
 * Caller-owned; no heap.
 */
typedef struct fsa_capframe_rx {
    fsa_e2e_p01_config e2e;
    fsa_e2e_p01_check_state state;
    int64_t timeout_us;     /**< largest gap between two frames, us */
    int64_t last_t_us;      /**< time of the last frame (any) */
    int have_t;
} fsa_capframe_rx;

/** One frame's (or one empty cycle's) verdict. */
typedef struct fsa_capframe_rx_result {
    fsa_e2e_p01_status e2e;     /**< P01's state: OK, INITIAL, SYNC, REPEATED, OKSOMELOST,
                                     WRONGSEQUENCE, WRONGCRC, or NONEWDATA (no E2E check:
                                     a DLC or counter-15 error, or an empty cycle) */
    fsa_capframe_result decode; /**< FSA_CAPFRAME_OK (msg valid), _E_CRC, _E_COUNTER
                                     (15), _E_CONTENT, _E_DLC */
    int timeout;                /**< 1: more than timeout_us since the previous frame */
    int64_t gap_us;             /**< since the previous frame, us; -1 before the first */
    uint8_t counter;            /**< the frame's counter (with a valid E2E check) */
    uint8_t delta;              /**< its step from the last valid counter (P01's) */
    fsa_cap_msg msg;            /**< the decoded cap, if decode == FSA_CAPFRAME_OK */
} fsa_capframe_rx_result;

/** Start a receiver for data_id with a timeout (> 0 us).
 *  @return FSA_OK or FSA_E_ARG (NULL, timeout <= 0; *rx untouched). O(1). */
fsa_status fsa_capframe_rx_init(fsa_capframe_rx *rx, uint16_t data_id, int64_t timeout_us);

/**
 * A frame of dlc bytes received at t_us: the gap and timeout, then (DLC 8
 * only) the P01 check, then the decode; *res filled. Cost: two CRCs.
 * @return FSA_OK, or FSA_E_ARG (NULL rx or res, or data NULL with dlc > 0:
 *         nothing changed).
 */
fsa_status fsa_capframe_rx_frame(fsa_capframe_rx *rx, int64_t t_us, const uint8_t *data, int dlc,
                                 fsa_capframe_rx_result *res);

/** A receive cycle at t_us without a frame: P01's NONEWDATA, and the
 *  timeout if the last frame is older than timeout_us.
 *  @return FSA_OK or FSA_E_ARG (NULL: nothing changed). O(1). */
fsa_status fsa_capframe_rx_none(fsa_capframe_rx *rx, int64_t t_us, fsa_capframe_rx_result *res);

/** 1 if the result's cap may be used: decoded, no timeout, and P01 OK or
 *  OKSOMELOST (new data in sequence; not the first frame, a repeat, a
 *  resynchronisation or a wrong sequence); 0 otherwise and for NULL. O(1). */
int fsa_capframe_rx_usable(const fsa_capframe_rx_result *res);

/** Short English name of a result ("ok", "crc mismatch", ...). Never NULL:
 *  a value outside the enum gives "unknown result". O(1). */
const char *fsa_capframe_result_str(fsa_capframe_result r);

#ifdef __cplusplus
}
#endif

#endif /* FSA_CAPFRAME_H */
