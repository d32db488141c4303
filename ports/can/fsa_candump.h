/**
 * @file fsa_candump.h
 * @brief candump log lines (the format of `candump -l` / `candump -L`,
 *        read by canplayer and log2asc), written and parsed without CAN.
 *
 * One classic CAN data frame per line:
 *
 *     (1700000000.123456) vcan0 3A0#0011223344556677
 *
 * "(" seconds (at least 10 digits, zero padded) "." microseconds (6 digits)
 * ") " interface " " identifier "#" data "\n": a standard (11-bit)
 * identifier as 3 upper-case hex digits, an extended one (29-bit) as 8;
 * data as 2 upper-case hex digits per byte, nothing for DLC 0. Pure C99
 * (no allocation, no I/O).
 *
 * Return values: README "Error conventions" (the ports' conventions in
 * one place).
 */
#ifndef FSA_CANDUMP_H
#define FSA_CANDUMP_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Enough for any line this module writes (with the newline and NUL). */
#define FSA_CANDUMP_LINE_MAX 96
/** Flag in *id from fsa_candump_parse(): the identifier was written as an
 *  extended (8-digit) one. Same bit as Linux's CAN_EFF_FLAG. */
#define FSA_CANDUMP_EFF 0x80000000u

/**
 * Write one line (with a trailing '\n') for a frame received at t_us
 * (microseconds since the epoch, >= 0) on ifname (no spaces, < 16 chars):
 * id <= 0x7FF is written as standard unless it has FSA_CANDUMP_EFF set;
 * ids above 0x7FF are extended (<= 0x1FFFFFFF). dlc 0..8.
 * @return the length written (without the NUL), or -1 for bad arguments or
 *         a buffer too small (then buf holds an empty string if n > 0).
 */
int fsa_candump_format(char *buf, size_t n, int64_t t_us, const char *ifname, uint32_t id,
                       const uint8_t *data, int dlc);

/** Results of fsa_candump_parse(). */
enum {
    FSA_CANDUMP_FRAME = 1,     /**< a classic data frame: outputs filled */
    FSA_CANDUMP_SKIP = 0,      /**< blank line, comment ('#'), or a frame kind
                                    this module does not handle (RTR, CAN FD "##",
                                    error frame): nothing filled */
    FSA_CANDUMP_MALFORMED = -1 /**< anything else */
};

/**
 * Parse one line as fsa_candump_format() and candump write it (a trailing
 * "\n", "\r\n", and candump -x's trailing " R" / " T" direction are
 * accepted). 1..9 fractional digits of the timestamp are read (truncated
 * to microseconds). ifname receives the interface (truncated to ifn - 1).
 * *id is the identifier, with FSA_CANDUMP_EFF set for an 8-digit one.
 */
int fsa_candump_parse(const char *line, int64_t *t_us, char *ifname, size_t ifn, uint32_t *id,
                      uint8_t data[8], int *dlc);

#ifdef __cplusplus
}
#endif

#endif /* FSA_CANDUMP_H */
