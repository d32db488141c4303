/**
 * @file e2e.h
 * @brief AUTOSAR E2E Profile 1 (P01): the CRC-8 SAE J1850 it uses, the
 *        sender's protect step and the receiver's check with P01's states
 *        (AUTOSAR SWS E2E Library, profile 1; PRS E2E protocol).
 *
 * Exactly profile 1 with these settings (fixed here, those of the fsa cap
 * frame, capframe.h):
 *  - CRC-8 SAE J1850 polynomial 0x1D (MSB first, not reflected) with P01's
 *    start value 0x00 and final XOR 0x00 (SWS_E2E_00083; AUTOSAR's
 *    Crc_CalculateCRC8 starts at 0xFF and XORs with 0xFF, which P01 undoes
 *    around its calls). Check value of "123456789" with 0x00/0x00: 0x37
 *    (with 0xFF/0xFF, the SAE J1850 standard: 0x4B).
 *  - Data ID mode E2E_P01_DATAID_BOTH: the CRC runs over the data ID's low
 *    byte, then its high byte, then every data byte except the CRC byte.
 *  - CRCOffset 0 (byte 0), CounterOffset 8 (the low nibble of byte 1).
 *  - Counter 0..14, +1 per frame sent, 14 wraps to 0 (15 is never sent).
 * The receiver's state machine is P01's as of AUTOSAR 4.2 (with the SYNC
 * state after a resynchronisation; with sync_counter_init = 0 it reduces to
 * the 4.0 one, where a WRONGSEQUENCE does not take the new counter).
 *
 * Pure C99, no I/O, no heap, no globals; every loop bounded by the data
 * length (at most FSA_E2E_P01_MAX_BYTES).
 */
#ifndef FSA_E2E_H
#define FSA_E2E_H

#include <stdint.h>

#include "fsa/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** P01's largest protected length: 240 bits. */
#define FSA_E2E_P01_MAX_BYTES 30
/** P01's largest counter value; 15 is invalid. */
#define FSA_E2E_P01_COUNTER_MAX 14u

/**
 * CRC-8 polynomial 0x1D (SAE J1850), MSB first: the register after n
 * bytes of p starting from register reg, without any final XOR. P01 is
 * fsa_e2e_crc8(0x00, ...) (start 0x00, XOR 0x00); the SAE J1850 standard
 * CRC is fsa_e2e_crc8(0xFF, ...) ^ 0xFF. Chaining is continuing with the
 * returned register. No errors: p is not checked (valid for n bytes; may be
 * NULL when n <= 0, which returns reg). Cost: O(n), 8 shift steps a byte.
 */
uint8_t fsa_e2e_crc8(uint8_t reg, const uint8_t *p, int n);

/** P01 configuration (AUTOSAR E2E_P01ConfigType, offsets fixed above). */
typedef struct fsa_e2e_p01_config {
    uint16_t data_id;              /**< mixed into the CRC (both bytes), not sent */
    uint8_t data_length;           /**< bytes, 2..FSA_E2E_P01_MAX_BYTES (DataLength / 8) */
    uint8_t max_delta_counter_init;     /**< largest counter step still OK(SOMELOST), 1..14 */
    uint8_t max_no_new_or_repeated_data;/**< 0..14: more no-new/repeated checks in a row
                                             than this, and the next OK is a SYNC */
    uint8_t sync_counter_init;     /**< 0..14: SYNC checks after a resynchronisation */
} fsa_e2e_p01_config;

/** P01 check states, with AUTOSAR's values (E2E_P01CheckStatusType). */
typedef enum fsa_e2e_p01_status {
    FSA_E2E_P01_OK = 0x00,            /**< new data, counter + 1 */
    FSA_E2E_P01_NONEWDATA = 0x01,     /**< check called without new data */
    FSA_E2E_P01_WRONGCRC = 0x02,      /**< CRC mismatch (corruption or another data ID) */
    FSA_E2E_P01_SYNC = 0x03,          /**< counter + 1 but still synchronising */
    FSA_E2E_P01_INITIAL = 0x04,       /**< first valid data since init */
    FSA_E2E_P01_REPEATED = 0x08,      /**< same counter as the last valid data */
    FSA_E2E_P01_OKSOMELOST = 0x20,    /**< counter + 2 .. + max_delta_counter: data lost */
    FSA_E2E_P01_WRONGSEQUENCE = 0x40  /**< counter step beyond max_delta_counter */
} fsa_e2e_p01_status;

/** Receiver state (AUTOSAR E2E_P01CheckStateType), caller-owned. */
typedef struct fsa_e2e_p01_check_state {
    uint8_t last_valid_counter;
    uint8_t max_delta_counter;
    uint8_t wait_for_first_data;   /**< 1 until the first valid data */
    uint8_t lost_data;             /**< frames lost at the last OKSOMELOST */
    uint8_t sync_counter;
    uint8_t no_new_or_repeated_data_counter;
    uint8_t delta;                 /**< counter step of the last checked data (not AUTOSAR's) */
    fsa_e2e_p01_status status;     /**< the last check's state */
} fsa_e2e_p01_check_state;

/** Settings of the fsa cap frame: data ID data_id, 8 bytes, a step of 1
 *  (any loss is OKSOMELOST at best), 14 no-new/repeated, 1 sync check.
 *  No errors; O(1). */
fsa_e2e_p01_config fsa_e2e_p01_config_default(uint16_t data_id);

/** The P01 CRC of data (cfg->data_length bytes; byte 0, the CRC, skipped).
 *  Cost: 8 (data_length + 1) shift steps. */
uint8_t fsa_e2e_p01_crc(const fsa_e2e_p01_config *cfg, const uint8_t *data);

/**
 * Sender (E2E_P01Protect): write *counter into the low nibble of data[1]
 * (the high nibble kept), the CRC into data[0], and advance *counter
 * (mod 15).
 * @return FSA_OK, or FSA_E_ARG (NULL, a bad config (fsa_e2e_p01_config_ok),
 *         *counter > 14): nothing written.
 * Cost: one fsa_e2e_p01_crc.
 */
fsa_status fsa_e2e_p01_protect(const fsa_e2e_p01_config *cfg, uint8_t *counter, uint8_t *data);

/** 1 if cfg is usable (lengths and counts in their ranges), else 0 (also
 *  for NULL). O(1). */
int fsa_e2e_p01_config_ok(const fsa_e2e_p01_config *cfg);

/** Receiver state at start-up (E2E_P01CheckInit): waiting for first data.
 *  NULL is ignored. O(1). */
void fsa_e2e_p01_check_init(fsa_e2e_p01_check_state *st);

/**
 * Receiver (E2E_P01Check): check data (cfg->data_length bytes), or, with
 * data == NULL, a cycle without new data; the verdict in st->status.
 * @return FSA_OK (st->status set), FSA_E_ARG (NULL cfg or st, a bad
 *         config) or FSA_E_COUNTER (a received counter of 15, checked
 *         before the CRC: AUTOSAR's E2E_E_INPUTERR_WRONG); on an error
 *         st->status is left as it was.
 * Cost: one fsa_e2e_p01_crc.
 */
fsa_status fsa_e2e_p01_check(const fsa_e2e_p01_config *cfg, fsa_e2e_p01_check_state *st,
                             const uint8_t *data);

/** AUTOSAR's name of a state ("E2E_P01STATUS_OK", ...). Never NULL: a
 *  value outside the enum gives "unknown E2E P01 status". O(1). */
const char *fsa_e2e_p01_status_str(fsa_e2e_p01_status s);

#ifdef __cplusplus
}
#endif

#endif /* FSA_E2E_H */
