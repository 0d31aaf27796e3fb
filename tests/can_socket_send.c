/*
 * Test sender for hal/linux/can_socket (used by tests/test_can_socket.sh).
 *
 *   can_socket_send IFACE N        send N frames, print the counters
 *   can_socket_send --open IFACE   only open IFACE; a failure message on stderr
 *   can_socket_send --bad-args IFACE  argument checks on an open socket
 *   can_socket_send --burst IFACE N   send N frames without retrying on
 *                                  "queue full"; succeeds when every frame
 *                                  was either sent or counted as dropped
 *
 * Frame i (0-based): id 0x4D0 + i % 4, dlc i % 9, data[j] = (i + 0x11 * j) & 0xFF.
 * On "queue full" the frame is retried after waiting for POLLOUT, so every
 * frame reaches the bus; drops are still counted and reported.
 * Exit status: 0 success, 1 failure (message on stderr), 2 usage error.
 */
#include "../hal/linux/can_socket.h"

#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int send_frames(const char *ifname, long n, int retry)
{
    can_socket_t s;
    char err[256];
    uint8_t d[8];
    long i, retries = 0;
    int j, r;

    if (can_socket_open(&s, ifname, err, sizeof err) != 0) {
        fprintf(stderr, "can_socket_send: %s\n", err);
        return 1;
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < 8; j++)
            d[j] = (uint8_t)((i + 0x11 * j) & 0xFF);
        for (;;) {
            r = can_socket_send(&s, 0x4D0u + (uint32_t)(i % 4), (uint8_t)(i % 9), d, err, sizeof err);
            if (r != 1 || !retry)
                break;
            if (++retries > 10000) {
                fprintf(stderr, "can_socket_send: queue stays full\n");
                can_socket_close(&s);
                return 1;
            }
            {
                struct pollfd p;
                p.fd = s.fd;
                p.events = POLLOUT;
                p.revents = 0;
                (void)poll(&p, 1, 100);
            }
        }
        if (r == -1) {
            fprintf(stderr, "can_socket_send: frame %ld: %s\n", i, err);
            break;
        }
    }
    printf("sent=%lu dropped_full=%lu errors=%lu\n", s.sent, s.dropped_full, s.errors);
    can_socket_close(&s);
    return (s.errors == 0 && s.sent + (retry ? 0 : s.dropped_full) == (unsigned long)n) ? 0 : 1;
}

static int bad_args(const char *ifname)
{
    can_socket_t s;
    char err[256];
    uint8_t d[8] = {0};
    int nbad = 0;

    if (can_socket_open(&s, ifname, err, sizeof err) != 0) {
        fprintf(stderr, "can_socket_send: %s\n", err);
        return 1;
    }
#define EXPECT_FAIL(call, what)                                                   \
    do {                                                                          \
        err[0] = '\0';                                                            \
        if ((call) != -1 || err[0] == '\0') {                                     \
            fprintf(stderr, "bad-args: %s was not rejected with a message\n", what); \
            nbad++;                                                               \
        } else {                                                                  \
            printf("bad-args: %s -> %s\n", what, err);                            \
        }                                                                         \
    } while (0)
    EXPECT_FAIL(can_socket_send(&s, 0x800, 1, d, err, sizeof err), "id 0x800");
    EXPECT_FAIL(can_socket_send(&s, 0x4D0, 9, d, err, sizeof err), "dlc 9");
    EXPECT_FAIL(can_socket_send(&s, 0x4D0, 2, NULL, err, sizeof err), "NULL data");
    if (can_socket_send(&s, 0x4D0, 0, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "bad-args: dlc 0 with NULL data failed: %s\n", err);
        nbad++;
    }
    if (s.errors != 3 || s.sent != 1) {
        fprintf(stderr, "bad-args: counters sent=%lu errors=%lu, want 1 and 3\n", s.sent, s.errors);
        nbad++;
    }
    can_socket_close(&s);
    can_socket_close(&s);
    EXPECT_FAIL(can_socket_send(&s, 0x4D0, 0, NULL, err, sizeof err), "send after close");
    printf("bad-args: %s\n", nbad ? "FAILED" : "ok");
    return nbad ? 1 : 0;
}

int main(int argc, char **argv)
{
    char *end;
    long n;

    if (argc == 3 && strcmp(argv[1], "--open") == 0) {
        can_socket_t s;
        char err[256];
        if (can_socket_open(&s, argv[2], err, sizeof err) != 0) {
            fprintf(stderr, "can_socket_send: %s\n", err);
            return 1;
        }
        can_socket_close(&s);
        printf("opened %s\n", argv[2]);
        return 0;
    }
    if (argc == 3 && strcmp(argv[1], "--bad-args") == 0)
        return bad_args(argv[2]);
    if (argc == 3 && argv[1][0] != '-') {
        n = strtol(argv[2], &end, 10);
        if (*end == '\0' && n >= 0)
            return send_frames(argv[1], n, 1);
    }
    if (argc == 4 && strcmp(argv[1], "--burst") == 0) {
        n = strtol(argv[3], &end, 10);
        if (*end == '\0' && n >= 0)
            return send_frames(argv[2], n, 0);
    }
    fprintf(stderr, "usage: can_socket_send IFACE N | --burst IFACE N | --open IFACE | --bad-args IFACE\n");
    return 2;
}
