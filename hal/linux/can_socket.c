/* SocketCAN sender for the Linux port: see can_socket.h. */
#include "can_socket.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>

/* printf into err[errlen], truncating; nothing when err is NULL or errlen
 * is 0 (the port keeps no dependency on the host tools' errmsg). */
static void set_err(char *err, size_t errlen, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void set_err(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (err == NULL || errlen == 0) {
        return;
    }
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

/* rx = 0: send-only (empty receive filter); rx = 1: receive every frame. */
static int open_socket(can_socket_t *s, const char *ifname, int rx, char *err, size_t errlen)
{
    struct sockaddr_can addr;
    unsigned int idx;
    int fd, flags;
    size_t n;

    if (s == NULL)
        return -1;
    memset(s, 0, sizeof *s);
    s->fd = -1;
    if (ifname == NULL || (n = strlen(ifname)) == 0 || n >= sizeof s->ifname) {
        set_err(err, errlen, "'%s': bad CAN interface name (1..%u characters)",
                ifname ? ifname : "(null)", (unsigned)(sizeof s->ifname - 1));
        return -1;
    }
    memcpy(s->ifname, ifname, n + 1);

    fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT || errno == ESOCKTNOSUPPORT)
            set_err(err, errlen, "%s: PF_CAN not supported by this kernel (no CAN support)", ifname);
        else
            set_err(err, errlen, "%s: socket(PF_CAN): %s", ifname, strerror(errno));
        return -1;
    }
    if (fcntl(fd, F_SETFD, FD_CLOEXEC) < 0 || (flags = fcntl(fd, F_GETFL)) < 0
        || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
        set_err(err, errlen, "%s: fcntl: %s", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    /* send-only: no receive filters, so nothing accumulates on the socket */
    if (!rx && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, NULL, 0) < 0) {
        set_err(err, errlen, "%s: setsockopt(CAN_RAW_FILTER): %s", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    idx = if_nametoindex(ifname);
    if (idx == 0) {
        if (errno == ENODEV || errno == ENXIO || errno == 0)
            set_err(err, errlen, "%s: no such CAN interface", ifname);
        else
            set_err(err, errlen, "%s: if_nametoindex: %s", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        if (errno == ENODEV)
            set_err(err, errlen, "%s: not a CAN interface", ifname);
        else
            set_err(err, errlen, "%s: bind: %s", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    s->fd = fd;
    return 0;
}

int can_socket_open(can_socket_t *s, const char *ifname, char *err, size_t errlen)
{
    return open_socket(s, ifname, 0, err, errlen);
}

int can_socket_open_rx(can_socket_t *s, const char *ifname, char *err, size_t errlen)
{
    return open_socket(s, ifname, 1, err, errlen);
}

int can_socket_send(can_socket_t *s, uint32_t id, uint8_t dlc, const uint8_t *data,
                    char *err, size_t errlen)
{
    struct can_frame f;
    ssize_t w;

    if (s == NULL) {
        set_err(err, errlen, "CAN send: no socket");
        return -1;
    }
    if (s->fd < 0) {
        s->errors++;
        set_err(err, errlen, "%s: CAN socket not open", s->ifname[0] ? s->ifname : "?");
        return -1;
    }
    if (id > CAN_SFF_MASK || dlc > CAN_MAX_DLEN || (dlc > 0 && data == NULL)) {
        s->errors++;
        set_err(err, errlen, "%s: bad CAN frame (id 0x%lX, dlc %u): need id <= 0x7FF, dlc <= 8, data",
                s->ifname, (unsigned long)id, (unsigned)dlc);
        return -1;
    }
    memset(&f, 0, sizeof f);
    f.can_id = id;
    f.can_dlc = dlc;
    if (dlc > 0)
        memcpy(f.data, data, dlc);
    do {
        w = write(s->fd, &f, sizeof f);
    } while (w < 0 && errno == EINTR);
    if (w == (ssize_t)sizeof f) {
        s->sent++;
        return 0;
    }
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
        s->dropped_full++;
        return 1;
    }
    s->errors++;
    if (w < 0)
        set_err(err, errlen, "%s: CAN send: %s", s->ifname, strerror(errno));
    else
        set_err(err, errlen, "%s: CAN send: short write (%ld of %u bytes)", s->ifname,
                (long)w, (unsigned)sizeof f);
    return -1;
}

void can_socket_close(can_socket_t *s)
{
    if (s == NULL)
        return;
    if (s->fd >= 0)
        close(s->fd);
    s->fd = -1;
}
