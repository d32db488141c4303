/* SocketCAN port: see fsa_can.h. */
#define _DEFAULT_SOURCE
#include "fsa_can.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

static int is_ext(uint32_t can_id)
{
    return can_id > CAN_SFF_MASK;
}

uint32_t fsa_can_wire_id(uint32_t can_id)
{
    return is_ext(can_id) ? (can_id | CAN_EFF_FLAG) : can_id;
}

void fsa_can_rx_filter(uint32_t can_id, uint32_t *filter_id, uint32_t *filter_mask)
{
    *filter_id = fsa_can_wire_id(can_id);
    *filter_mask = (is_ext(can_id) ? CAN_EFF_MASK : CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
}

static int set_nonblock_cloexec(int fd)
{
    int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0 || fcntl(fd, F_SETFD, FD_CLOEXEC) < 0) {
        return -errno;
    }
    return 0;
}

static void set_ifr(struct ifreq *ifr, const char *ifname)
{
    memset(ifr, 0, sizeof *ifr);
    strncpy(ifr->ifr_name, ifname, IFNAMSIZ - 1);
}

/* 1 if ifname reports IFF_UP, 0 if not, a negative errno if unknown. */
static int iface_up(int fd, const char *ifname)
{
    struct ifreq ifr;
    set_ifr(&ifr, ifname);
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) {
        return -errno;
    }
    return (ifr.ifr_flags & IFF_UP) != 0;
}

/* A raw CAN socket bound to ifname (looked up by name now), with its
 * receive filter (n filters at f; n = 0: receive nothing) and, if ts, kernel
 * receive timestamps. Both are set before bind(): a socket bound first
 * receives every identifier on the bus until its filter is set, and reads
 * them later as its own (the HIL daemon_replay once failed on this: the
 * monitor took the witness sender's 0x3A1 frame for a cap frame). */
static int bind_socket(const char *ifname, const struct can_filter *f, int n, int ts, int *out_fd)
{
    struct ifreq ifr;
    struct sockaddr_can addr;
    int fd, rc, one = 1;
    fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        return -errno;
    }
    rc = set_nonblock_cloexec(fd);
    if (rc == 0 && (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, n > 0 ? f : NULL,
                               (socklen_t)((size_t)n * sizeof *f)) < 0 ||
                    (ts && setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) < 0))) {
        rc = -errno;
    }
    if (rc == 0) {
        set_ifr(&ifr, ifname);
        if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
            rc = -errno;
        }
    }
    if (rc == 0) {
        memset(&addr, 0, sizeof addr);
        addr.can_family = AF_CAN;
        addr.can_ifindex = ifr.ifr_ifindex;
        if (bind(fd, (const struct sockaddr *)&addr, sizeof addr) < 0) {
            rc = -errno;
        }
    }
    if (rc != 0) {
        close(fd);
        return rc;
    }
    *out_fd = fd;
    return 0;
}

/* Create (receiving nothing), bind; up only if the interface reports IFF_UP. */
static int open_tx(fsa_can_port *p)
{
    int fd = -1, rc = bind_socket(p->ifname, NULL, 0, 0, &fd);
    if (rc == 0) {
        int up = iface_up(fd, p->ifname);
        rc = up == 1 ? 0 : up == 0 ? -ENETDOWN : up;
    }
    if (rc != 0) {
        if (fd >= 0) {
            close(fd);
        }
        return rc;
    }
    p->fd = fd;
    return 0;
}

static void go_down(fsa_can_port *p, int64_t now_us, int err)
{
    if (p->fd >= 0) {
        close(p->fd);
        p->fd = -1;
    }
    if (!p->c.down) {
        p->c.down = 1;
        p->c.down_events++;
    }
    p->c.last_errno = err;
    p->last_attempt_us = now_us;
    p->attempted = 1;
}

int fsa_can_port_open(fsa_can_port *p, const char *ifname, uint32_t can_id, uint16_t data_id)
{
    size_t n;
    int rc;
    if (p == NULL) {
        return -EINVAL;
    }
    memset(p, 0, sizeof *p);
    p->fd = -1;
    n = ifname != NULL ? strlen(ifname) : 0;
    /* Both bounds: equal on Linux today, but FSA_CAN_IFNAME_MAX is ours. */
    if (n == 0 || n >= FSA_CAN_IFNAME_MAX || n >= IFNAMSIZ || can_id > CAN_EFF_MASK) { // NOLINT(misc-redundant-expression)
        return -EINVAL;
    }
    memcpy(p->ifname, ifname, n + 1);
    p->can_id = can_id;
    p->data_id = data_id;
    p->retry_us = FSA_CAN_DEFAULT_RETRY_US;
    p->valid = 1;
    rc = open_tx(p);
    if (rc != 0) {
        p->c.down = 1;
        p->c.down_events = 1;
        p->c.last_errno = -rc;
    }
    return rc;
}

static int write_frame(int fd, const struct can_frame *fr)
{
    ssize_t n;
    do {
        n = write(fd, fr, sizeof *fr);
    } while (n < 0 && errno == EINTR);
    if (n < 0) {
        return -errno;
    }
    return n == (ssize_t)sizeof *fr ? 0 : -EIO;
}

int fsa_can_port_send(fsa_can_port *p, const fsa_cap_msg *m, int64_t now_us)
{
    uint8_t data[FSA_CAPFRAME_DLC];
    fsa_capframe_encoding r = FSA_CAPFRAME_EXACT;
    int rc;
    if (p == NULL || m == NULL || !p->valid) {
        return -EINVAL;
    }
    if (fsa_capframe_encode(m, p->counter, p->data_id, data, &r) != FSA_OK) {
        p->c.tx_errors++;
        p->c.last_errno = EINVAL;
        return -EINVAL;
    }
    rc = fsa_can_port_send_frame(p, data, r, now_us);
    if (rc == 0) {
        p->counter = fsa_capframe_next_counter(p->counter);
    }
    return rc;
}

int fsa_can_port_send_frame(fsa_can_port *p, const uint8_t data[FSA_CAPFRAME_DLC],
                            fsa_capframe_encoding r, int64_t now_us)
{
    struct can_frame fr;
    int rc, e;
    if (p == NULL || data == NULL || !p->valid) {
        return -EINVAL;
    }
    if (p->fd < 0) {
        if (p->attempted && now_us - p->last_attempt_us < p->retry_us) {
            p->c.dropped_down++;
            return -ENETDOWN;
        }
        p->attempted = 1;
        p->last_attempt_us = now_us;
        p->c.reopen_attempts++;
        rc = open_tx(p);
        if (rc != 0) {
            p->c.last_errno = -rc;
            p->c.dropped_down++;
            return rc;
        }
        p->c.reopens++;
        p->c.down = 0;
    }
    memset(&fr, 0, sizeof fr);
    fr.can_id = fsa_can_wire_id(p->can_id);
    fr.can_dlc = FSA_CAPFRAME_DLC;
    memcpy(fr.data, data, FSA_CAPFRAME_DLC);
    if (r == FSA_CAPFRAME_STOPPED) {
        p->c.stop_frames++;
    } else if (r == FSA_CAPFRAME_SATURATED) {
        p->c.saturated++;
    }
    rc = write_frame(p->fd, &fr);
    if (rc == -ENETDOWN && iface_up(p->fd, p->ifname) == 1) {
        /* An error left pending by an earlier down/up bounce: the interface
         * is up now and the pending error has been consumed. */
        rc = write_frame(p->fd, &fr);
    }
    if (rc == 0) {
        p->c.sent++;
        return 0;
    }
    e = -rc;
    if (e == ENOBUFS || e == EAGAIN || e == EWOULDBLOCK) {
        p->c.tx_full++;
        p->c.last_errno = e;
    } else if (e == ENETDOWN || e == ENXIO || e == ENODEV) {
        go_down(p, now_us, e);
        p->c.dropped_down++;
    } else {
        p->c.tx_errors++;
        p->c.last_errno = e;
    }
    return rc;
}

int fsa_can_port_due(fsa_can_port *p, int64_t now_us, int64_t period_us)
{
    if (p == NULL) {
        return 0;
    }
    if (period_us <= 0) {
        return 1;
    }
    if (!p->scheduled) {
        p->scheduled = 1;
        p->next_due_us = now_us + period_us;
        return 1;
    }
    if (now_us < p->next_due_us) {
        return 0;
    }
    if (now_us - p->next_due_us >= period_us) {
        p->next_due_us = now_us + period_us;
    } else {
        p->next_due_us += period_us;
    }
    return 1;
}

int64_t fsa_can_port_next_due(const fsa_can_port *p)
{
    return p != NULL ? p->next_due_us : 0;
}

int fsa_can_port_is_up(const fsa_can_port *p)
{
    return p != NULL && p->valid && p->fd >= 0 && !p->c.down;
}

void fsa_can_port_close(fsa_can_port *p)
{
    if (p != NULL && p->fd >= 0) {
        close(p->fd);
        p->fd = -1;
    }
}

int fsa_can_rx_open(const char *ifname, uint32_t can_id)
{
    struct can_filter f;
    int fd = -1, rc;
    if (ifname == NULL || ifname[0] == '\0' || strlen(ifname) >= IFNAMSIZ ||
        can_id > CAN_EFF_MASK) {
        return -EINVAL;
    }
    fsa_can_rx_filter(can_id, &f.can_id, &f.can_mask);
    rc = bind_socket(ifname, &f, 1, 1, &fd);
    return rc != 0 ? rc : fd;
}

int fsa_can_rx_read(int fd, uint32_t *id, uint8_t data[8], int *dlc, int64_t *t_us)
{
    struct can_frame fr;
    struct iovec iov;
    struct msghdr mh;
    struct cmsghdr *cm;
    union {
        char buf[CMSG_SPACE(sizeof(struct timeval))];
        struct cmsghdr align;
    } ctl;
    struct timeval tv;
    ssize_t n;
    int have_ts = 0;
    if (id == NULL || data == NULL || dlc == NULL || t_us == NULL) {
        return -EINVAL;
    }
    iov.iov_base = &fr;
    iov.iov_len = sizeof fr;
    memset(&mh, 0, sizeof mh);
    mh.msg_iov = &iov;
    mh.msg_iovlen = 1;
    mh.msg_control = ctl.buf;
    mh.msg_controllen = sizeof ctl.buf;
    do {
        n = recvmsg(fd, &mh, 0);
    } while (n < 0 && errno == EINTR);
    if (n < 0) {
        return (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -errno;
    }
    if (n != (ssize_t)sizeof fr || fr.can_dlc > 8) {
        return -EIO;
    }
    for (cm = CMSG_FIRSTHDR(&mh); cm != NULL; cm = CMSG_NXTHDR(&mh, cm)) {
        if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SCM_TIMESTAMP &&
            cm->cmsg_len >= CMSG_LEN(sizeof tv)) {
            memcpy(&tv, CMSG_DATA(cm), sizeof tv);
            have_ts = 1;
        }
    }
    if (!have_ts) {
        gettimeofday(&tv, NULL);
    }
    *t_us = (int64_t)tv.tv_sec * 1000000 + (int64_t)tv.tv_usec;
    *id = (fr.can_id & CAN_EFF_FLAG) ? (fr.can_id & CAN_EFF_MASK) : (fr.can_id & CAN_SFF_MASK);
    *dlc = fr.can_dlc;
    memset(data, 0, 8);
    memcpy(data, fr.data, fr.can_dlc);
    return 1;
}
