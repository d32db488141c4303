/* AUTOSAR E2E Profile 1 (see fsa/e2e.h for the settings). */
#include "fsa/e2e.h"

#include <stddef.h>

#define CRC_POLY 0x1Du
#define COUNTER_MOD 15u

uint8_t fsa_e2e_crc8(uint8_t reg, const uint8_t *p, int n)
{
    int i, b;
    for (i = 0; i < n; ++i) {
        reg = (uint8_t)(reg ^ p[i]);
        for (b = 0; b < 8; ++b) {
            reg = (uint8_t)((reg & 0x80u) ? (unsigned)(reg << 1) ^ CRC_POLY : (unsigned)(reg << 1));
        }
    }
    return reg;
}

fsa_e2e_p01_config fsa_e2e_p01_config_default(uint16_t data_id)
{
    fsa_e2e_p01_config c;
    c.data_id = data_id;
    c.data_length = 8;
    c.max_delta_counter_init = 1;
    c.max_no_new_or_repeated_data = FSA_E2E_P01_COUNTER_MAX;
    c.sync_counter_init = 1;
    return c;
}

int fsa_e2e_p01_config_ok(const fsa_e2e_p01_config *cfg)
{
    return cfg != NULL && cfg->data_length >= 2 && cfg->data_length <= FSA_E2E_P01_MAX_BYTES &&
           cfg->max_delta_counter_init >= 1 &&
           cfg->max_delta_counter_init <= FSA_E2E_P01_COUNTER_MAX &&
           cfg->max_no_new_or_repeated_data <= FSA_E2E_P01_COUNTER_MAX &&
           cfg->sync_counter_init <= FSA_E2E_P01_COUNTER_MAX;
}

/* SWS_E2E_00082/00083: over the data ID (mode BOTH: low byte, high byte),
 * then the data without the CRC byte (offset 0), start 0x00, XOR 0x00. */
uint8_t fsa_e2e_p01_crc(const fsa_e2e_p01_config *cfg, const uint8_t *data)
{
    uint8_t id[2];
    id[0] = (uint8_t)(cfg->data_id & 0xFFu);
    id[1] = (uint8_t)(cfg->data_id >> 8);
    return fsa_e2e_crc8(fsa_e2e_crc8(0x00u, id, 2), data + 1, (int)cfg->data_length - 1);
}

fsa_status fsa_e2e_p01_protect(const fsa_e2e_p01_config *cfg, uint8_t *counter, uint8_t *data)
{
    if (!fsa_e2e_p01_config_ok(cfg) || counter == NULL || data == NULL ||
        *counter > FSA_E2E_P01_COUNTER_MAX) {
        return FSA_E_ARG;
    }
    data[1] = (uint8_t)((data[1] & 0xF0u) | *counter);
    data[0] = fsa_e2e_p01_crc(cfg, data);
    *counter = (uint8_t)((*counter + 1u) % COUNTER_MOD);
    return FSA_OK;
}

void fsa_e2e_p01_check_init(fsa_e2e_p01_check_state *st)
{
    if (st == NULL) {
        return;
    }
    st->last_valid_counter = 0;
    st->max_delta_counter = 0;
    st->wait_for_first_data = 1;
    st->lost_data = 0;
    st->sync_counter = 0;
    st->no_new_or_repeated_data_counter = 0;
    st->delta = 0;
    st->status = FSA_E2E_P01_NONEWDATA;
}

static void count_no_new(fsa_e2e_p01_check_state *st)
{
    if (st->no_new_or_repeated_data_counter < FSA_E2E_P01_COUNTER_MAX) {
        st->no_new_or_repeated_data_counter++;
    }
}

/* Counter + 1 (good is OK) or + 2 .. + max_delta (good is OKSOMELOST): take
 * the counter. After more no-new/repeated checks in a row than allowed the
 * verdict is SYNC and the sync counter restarts; while it runs down, SYNC
 * too (AUTOSAR 4.2, SWS E2E Library figure "E2E_P01Check"). */
static void accept_counter(const fsa_e2e_p01_config *cfg, fsa_e2e_p01_check_state *st,
                           uint8_t counter, fsa_e2e_p01_status good)
{
    st->max_delta_counter = cfg->max_delta_counter_init;
    st->last_valid_counter = counter;
    st->lost_data = (uint8_t)(st->delta - 1u);
    if (st->no_new_or_repeated_data_counter > cfg->max_no_new_or_repeated_data) {
        st->no_new_or_repeated_data_counter = 0;
        st->sync_counter = cfg->sync_counter_init;
        st->status = FSA_E2E_P01_SYNC;
        return;
    }
    st->no_new_or_repeated_data_counter = 0;
    if (st->sync_counter > 0) {
        st->sync_counter--;
        st->status = FSA_E2E_P01_SYNC;
    } else {
        st->status = good;
    }
}

fsa_status fsa_e2e_p01_check(const fsa_e2e_p01_config *cfg, fsa_e2e_p01_check_state *st,
                             const uint8_t *data)
{
    uint8_t counter;
    if (!fsa_e2e_p01_config_ok(cfg) || st == NULL) {
        return FSA_E_ARG;
    }
    /* Every call widens the counter step allowed: a receiver called once
     * per cycle accepts the steps of the cycles it saw nothing in. */
    if (st->max_delta_counter < FSA_E2E_P01_COUNTER_MAX) {
        st->max_delta_counter++;
    }
    if (data == NULL) {
        count_no_new(st);
        st->status = FSA_E2E_P01_NONEWDATA;
        return FSA_OK;
    }
    counter = (uint8_t)(data[1] & 0x0Fu);
    if (counter > FSA_E2E_P01_COUNTER_MAX) {
        return FSA_E_COUNTER; /* AUTOSAR's E2E_E_INPUTERR_WRONG */
    }
    if (fsa_e2e_p01_crc(cfg, data) != data[0]) {
        st->status = FSA_E2E_P01_WRONGCRC;
        return FSA_OK;
    }
    if (st->wait_for_first_data) {
        st->wait_for_first_data = 0;
        st->max_delta_counter = cfg->max_delta_counter_init;
        st->last_valid_counter = counter;
        st->delta = 0;
        st->status = FSA_E2E_P01_INITIAL;
        return FSA_OK;
    }
    st->delta = (uint8_t)((counter + COUNTER_MOD - st->last_valid_counter) % COUNTER_MOD);
    if (st->delta == 0) {
        count_no_new(st);
        st->status = FSA_E2E_P01_REPEATED;
    } else if (st->delta == 1) {
        accept_counter(cfg, st, counter, FSA_E2E_P01_OK);
    } else if (st->delta <= st->max_delta_counter) {
        accept_counter(cfg, st, counter, FSA_E2E_P01_OKSOMELOST);
    } else {
        /* Resynchronise on the new counter only when SYNC checks follow. */
        st->no_new_or_repeated_data_counter = 0;
        st->sync_counter = cfg->sync_counter_init;
        if (st->sync_counter > 0) {
            st->max_delta_counter = cfg->max_delta_counter_init;
            st->last_valid_counter = counter;
        }
        st->status = FSA_E2E_P01_WRONGSEQUENCE;
    }
    return FSA_OK;
}

const char *fsa_e2e_p01_status_str(fsa_e2e_p01_status s)
{
    switch (s) {
    case FSA_E2E_P01_OK: return "E2E_P01STATUS_OK";
    case FSA_E2E_P01_NONEWDATA: return "E2E_P01STATUS_NONEWDATA";
    case FSA_E2E_P01_WRONGCRC: return "E2E_P01STATUS_WRONGCRC";
    case FSA_E2E_P01_SYNC: return "E2E_P01STATUS_SYNC";
    case FSA_E2E_P01_INITIAL: return "E2E_P01STATUS_INITIAL";
    case FSA_E2E_P01_REPEATED: return "E2E_P01STATUS_REPEATED";
    case FSA_E2E_P01_OKSOMELOST: return "E2E_P01STATUS_OKSOMELOST";
    case FSA_E2E_P01_WRONGSEQUENCE: return "E2E_P01STATUS_WRONGSEQUENCE";
    }
    return "unknown E2E P01 status";
}
