/*
 * SocketCAN sender for the Linux port (hal/linux).
 *
 * Sends classic CAN frames (11-bit identifiers, 0..8 data bytes) on a raw
 * SocketCAN interface such as vcan0 or can0. The socket is send-only (it
 * installs an empty receive filter, so bus traffic never queues up on it)
 * and non-blocking: a full transmit queue drops the frame and counts it
 * instead of stalling the caller's loop.
 *
 * Error messages are single lines without a trailing newline, written to
 * err (at most errlen bytes including the terminating NUL, truncated if
 * longer). err may be NULL or errlen 0 when the caller does not want them.
 */
#ifndef HAL_LINUX_CAN_SOCKET_H
#define HAL_LINUX_CAN_SOCKET_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    int fd;                  /* raw CAN socket, -1 when closed */
    char ifname[16];         /* interface name, NUL-terminated (IFNAMSIZ) */
    unsigned long sent;      /* frames handed to the kernel */
    unsigned long dropped_full; /* frames dropped: queue full (EAGAIN/ENOBUFS) */
    unsigned long errors;    /* frames rejected for any other reason */
} can_socket_t;

/*
 * Opens a raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to ifname,
 * non-blocking and close-on-exec, and resets the counters.
 * ifname: 1..15 characters, e.g. "vcan0".
 * Returns 0 on success (s->fd >= 0), or -1 with s->fd = -1 and a message in
 * err, for example:
 *   "IFACE: PF_CAN not supported by this kernel (no CAN support)"
 *   "vcan9: no such CAN interface"
 *   "eth0: not a CAN interface"
 *   "vcan0: bind: <strerror>"
 * On failure nothing needs to be closed (can_socket_close is still safe).
 */
int can_socket_open(can_socket_t *s, const char *ifname, char *err, size_t errlen);

/* The same, for receiving (msimon): every frame on the interface, no
 * filter; non-blocking (poll the fd, then read one struct can_frame). */
int can_socket_open_rx(can_socket_t *s, const char *ifname, char *err, size_t errlen);

/*
 * Sends one classic data frame: id is the 11-bit identifier (0..0x7FF),
 * dlc the number of data bytes (0..8) read from data (data may be NULL
 * when dlc is 0). Never blocks.
 * Returns
 *    0  the frame was queued for transmission (s->sent incremented);
 *    1  the transmit queue is full (EAGAIN/EWOULDBLOCK/ENOBUFS): the frame
 *       is dropped, s->dropped_full incremented, err untouched;
 *   -1  any other failure: bad argument (id > 0x7FF, dlc > 8, data NULL
 *       with dlc > 0, socket not open), interface down (ENETDOWN), short
 *       write, ...: s->errors incremented and a message in err.
 * Interrupted writes (EINTR) are retried.
 */
int can_socket_send(can_socket_t *s, uint32_t id, uint8_t dlc, const uint8_t *data,
                    char *err, size_t errlen);

/* Closes the socket if open and sets s->fd to -1; the counters and ifname
 * are kept for reporting. Safe to call twice or after a failed open. */
void can_socket_close(can_socket_t *s);

#endif
