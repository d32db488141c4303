/**
 * @file fsa_can.h
 * @brief SocketCAN port of fsa: sends the speed-cap frame
 *        (fsa/capframe.h) on a Linux CAN interface without ever blocking
 *        the control loop, and survives the interface going away.
 *
 * This is a port, not the core: Linux + POSIX, one raw CAN socket
 * (PF_CAN, SOCK_RAW, CAN_RAW), non-blocking (O_NONBLOCK), bound to one
 * named interface. No heap; all state is in the caller's fsa_can_port.
 *
 * Transmit only: the port's socket installs an empty CAN_RAW_FILTER, so
 * the kernel queues nothing to it (a send-only socket never fills a receive
 * buffer). Local loopback stays on (the kernel default), so candump and the
 * monitor on the same host see the frames.
 *
 * Sending (fsa_can_port_send): the message is encoded with the port's
 * alive counter, which advances (mod 15) only when the kernel accepted the
 * frame, so a counter gap on the bus means frames lost after the sender.
 *  - ENOBUFS / EAGAIN (transmit queue full): counted in tx_full, frame
 *    dropped, never retried, never blocks.
 *  - ENETDOWN / ENXIO / ENODEV (interface down, removed or renamed), or a
 *    failure to create/bind the socket: the port goes down (down = 1,
 *    down_events + 1, socket closed); the frame is dropped (dropped_down).
 *    A pending ENETDOWN left on the socket by an earlier down/up bounce is
 *    recognised (the interface reports IFF_UP) and the frame written again
 *    once.
 *  - While down, a send re-creates and re-binds the socket (looking the
 *    interface up by name again) at most once per retry_us (default
 *    500 ms, counted in reopen_attempts); the port is up again only when
 *    the bind succeeded and the interface reports IFF_UP, and that same
 *    send then goes out.
 *  - Any other error: tx_errors + 1, frame dropped.
 * The errno of the last failure is kept in last_errno.
 *
 * Timing is the caller's: pass a monotonic now_us. fsa_can_port_due()
 * keeps a drift-free send schedule.
 *
 * The receive helpers (fsa_can_rx_*) open a separate socket filtered to
 * one CAN ID with kernel receive timestamps, for the monitor and tests.
 *
 * Return values: README "Error conventions" (the ports' conventions in
 * one place).
 */
#ifndef FSA_CAN_H
#define FSA_CAN_H

#include <stdint.h>

#include "fsa/capframe.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Longest interface name kept, including the NUL (IFNAMSIZ on Linux). */
#define FSA_CAN_IFNAME_MAX 16
/** Default wait between re-open attempts while the port is down, us. */
#define FSA_CAN_DEFAULT_RETRY_US 500000

typedef struct fsa_can_counters {
    uint64_t sent;            /**< frames the kernel accepted */
    uint64_t tx_full;         /**< dropped: ENOBUFS / EAGAIN */
    uint64_t tx_errors;       /**< dropped: any other write error */
    uint64_t dropped_down;    /**< dropped: port down (including the send that found it) */
    uint64_t stop_frames;     /**< sends whose message was not representable: a STOP
                                   frame went instead (FSA_CAPFRAME_STOPPED) */
    uint64_t saturated;       /**< sends with a value clamped (FSA_CAPFRAME_SATURATED) */
    uint64_t down_events;     /**< transitions up -> down (and a failed first open) */
    uint64_t reopen_attempts; /**< socket re-create/bind attempts while down */
    uint64_t reopens;         /**< of which succeeded */
    int down;                 /**< 1 while the port is down */
    int last_errno;           /**< errno of the last failure, 0 if none yet */
} fsa_can_counters;

typedef struct fsa_can_port {
    int fd;                   /**< socket, -1 while down */
    char ifname[FSA_CAN_IFNAME_MAX];
    uint32_t can_id;          /**< as given: <= 0x7FF standard, else 29-bit extended */
    uint16_t data_id;         /**< E2E data ID mixed into the CRC */
    uint8_t counter;          /**< alive counter of the next frame, 0..14 */
    int64_t retry_us;         /**< wait between re-open attempts; may be changed */
    int64_t last_attempt_us;  /**< time of the last failure or re-open attempt */
    int attempted;            /**< last_attempt_us valid (else retry at once) */
    int64_t next_due_us;      /**< schedule of fsa_can_port_due() */
    int scheduled;            /**< next_due_us valid */
    int valid;                /**< opened with valid arguments */
    fsa_can_counters c;
} fsa_can_port;

/**
 * Set up p for ifname (shorter than FSA_CAN_IFNAME_MAX), CAN ID can_id
 * (<= 0x7FF: standard frame; 0x800 .. 0x1FFFFFFF: extended frame) and E2E
 * data ID data_id, and try to open the socket now.
 * @return 0 if the port is up; -EINVAL for bad arguments (p is unusable);
 *         another negative errno if the interface could not be opened now:
 *         p is then valid but down, and fsa_can_port_send() retries.
 *         The first attempt counts in neither reopen_attempts nor down_events
 *         unless it failed (then down_events = 1).
 */
int fsa_can_port_open(fsa_can_port *p, const char *ifname, uint32_t can_id, uint16_t data_id);

/**
 * Encode m with the port's counter and send it now, without blocking.
 * now_us: the caller's monotonic clock (only the re-open throttle uses it).
 * @return 0 if the kernel accepted the frame; otherwise a negative errno
 *         (-ENOBUFS/-EAGAIN: queue full; -ENETDOWN etc.: port down, incl.
 *         while waiting for the next re-open; -EINVAL: p or m NULL or p not
 *         opened). The frame is dropped on any error; see the file comment.
 */
int fsa_can_port_send(fsa_can_port *p, const fsa_cap_msg *m, int64_t now_us);

/**
 * Send a payload encoded elsewhere (fsa_capframe_encode, with the caller's
 * alive counter: the port's is neither used nor advanced), now, without
 * blocking, with the same error handling as fsa_can_port_send(). r is how
 * it was encoded (fsa_capframe_encode's *how; counted in stop_frames /
 * saturated). The daemon sends the
 * loop's frame this way, so that the frame in its candump log is the frame
 * on the bus (fsa_loop_deliver).
 * @return as fsa_can_port_send() (-EINVAL: p or data NULL, p not opened).
 */
int fsa_can_port_send_frame(fsa_can_port *p, const uint8_t data[FSA_CAPFRAME_DLC],
                            fsa_capframe_encoding r, int64_t now_us);

/**
 * Send schedule: returns 1 when a frame is due at now_us (the first call
 * is always due) and then advances the schedule by period_us; 0 otherwise.
 * The k-th due time is t0 + k * period_us (no drift); if the caller has
 * fallen a whole period behind, the schedule restarts from now_us (no
 * burst of catch-up frames).
 */
int fsa_can_port_due(fsa_can_port *p, int64_t now_us, int64_t period_us);

/** Next due time set by fsa_can_port_due(), us (for sleeping until it). */
int64_t fsa_can_port_next_due(const fsa_can_port *p);

/** 1 if the port is up (socket bound, interface up at the last check). */
int fsa_can_port_is_up(const fsa_can_port *p);

/** Close the socket (idempotent); the counters stay readable. */
void fsa_can_port_close(fsa_can_port *p);

/**
 * The identifier word of a frame with can_id, as struct can_frame.can_id
 * carries it: an extended ID (> 0x7FF) with CAN_EFF_FLAG set, a standard
 * one as is (what fsa_can_port_send() writes).
 */
uint32_t fsa_can_wire_id(uint32_t can_id);

/**
 * The receive filter of fsa_can_rx_open() for can_id (struct can_filter's
 * can_id and can_mask): exactly that identifier, of its own format (the
 * mask includes CAN_EFF_FLAG, so a standard 0x1A0 does not receive the
 * extended 0x18FEF1A0, nor the reverse), data frames only (CAN_RTR_FLAG).
 */
void fsa_can_rx_filter(uint32_t can_id, uint32_t *filter_id, uint32_t *filter_mask);

/**
 * Receive socket for can_id on ifname: raw CAN, filter = that ID only
 * (standard or extended as in fsa_can_port_open, data frames only; RTR and
 * error frames are not received), kernel receive timestamps (SO_TIMESTAMP),
 * non-blocking. The filter is set before bind(), so the socket never holds
 * a frame of another ID, not even in its first moment. @return the fd, or a
 * negative errno.
 */
int fsa_can_rx_open(const char *ifname, uint32_t can_id);

/**
 * Read one frame from an fsa_can_rx_open() socket.
 * @return 1 with *id (without flag bits), data[0..*dlc-1], *dlc and *t_us
 *         (kernel receive time, CLOCK_REALTIME, us) filled; 0 if nothing is
 *         waiting; a negative errno on error (-ENETDOWN when the interface
 *         went down: the socket stays bound and receives again once it is up).
 */
int fsa_can_rx_read(int fd, uint32_t *id, uint8_t data[8], int *dlc, int64_t *t_us);

#ifdef __cplusplus
}
#endif

#endif /* FSA_CAN_H */
