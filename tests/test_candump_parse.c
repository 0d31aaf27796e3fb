/*
 * candump -L line parser and writer: good lines of every kind, every error
 * message, and parse(format(x)) == x over many frames.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "../host_sim/io/candump_parse.h"
#include "harness.h"

static int parse(const char *line, candump_rec_t *r, char *err, size_t n)
{
    err[0] = '\0';
    return candump_parse(line, r, err, n);
}

/* line must fail with a message containing want */
static void check_error(const char *line, const char *want)
{
    candump_rec_t r;
    char err[128];
    int rc = parse(line, &r, err, sizeof err);
    CHECK(rc == -1 && strstr(err, want) != NULL, "\"%s\": rc %d, err \"%s\", want \"%s\"", line,
          rc, err, want);
}

static void good_lines(void)
{
    candump_rec_t r;
    char err[128];
    static const uint8_t d8[8] = {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77};

    CHECK(parse("(1700000000.000000) can0 4D0#0011223344556677", &r, err, sizeof err) == 0,
          "basic: %s", err);
    CHECK(r.t_us == 1700000000000000ull, "t_us %llu", (unsigned long long)r.t_us);
    CHECK(strcmp(r.ifname, "can0") == 0, "ifname %s", r.ifname);
    CHECK(r.f.id == 0x4D0 && r.f.dlc == 8 && memcmp(r.f.data, d8, 8) == 0, "frame");
    CHECK(!r.extended && !r.rtr && !r.error, "flags");

    /* lower-case hex, trailing newline, CRLF, microseconds */
    CHECK(parse("(0000000001.000042) vcan0 7ff#deadBEEF\n", &r, err, sizeof err) == 0, "%s", err);
    CHECK(r.t_us == 1000042u && r.f.id == 0x7FF && r.f.dlc == 4 && r.f.data[0] == 0xDE &&
              r.f.data[3] == 0xEF && r.f.data[4] == 0,
          "lower case");
    CHECK(parse("(1.000000) can0 123#01\r\n", &r, err, sizeof err) == 0 && r.f.dlc == 1 &&
              r.t_us == 1000000u,
          "CRLF, short seconds: %s", err);

    /* zero data bytes */
    CHECK(parse("(1700000000.500000) can0 123#", &r, err, sizeof err) == 0 && r.f.dlc == 0 &&
              r.f.id == 0x123,
          "DLC 0: %s", err);

    /* extended */
    CHECK(parse("(1700000000.000000) can0 12345678#DEADBEEF", &r, err, sizeof err) == 0,
          "ext: %s", err);
    CHECK(r.extended && !r.rtr && r.f.id == (0x12345678u | CANDUMP_EFF_FLAG) && r.f.dlc == 4,
          "ext id %08X", (unsigned)r.f.id);
    CHECK(parse("(1700000000.000000) can0 000004D0#0011223344556677", &r, err, sizeof err) == 0 &&
              r.extended && (r.f.id & CANDUMP_EFF_MASK) == 0x4D0,
          "extended 0x4D0 is flagged, not standard");

    /* remote frames */
    CHECK(parse("(1700000000.000000) can0 123#R", &r, err, sizeof err) == 0 && r.rtr &&
              r.f.id == (0x123u | CANDUMP_RTR_FLAG) && r.f.dlc == 0,
          "RTR: %s", err);
    CHECK(parse("(1700000000.000000) can0 1FFFFFFF#R8", &r, err, sizeof err) == 0 && r.rtr &&
              r.extended && r.f.dlc == 8 &&
              r.f.id == (0x1FFFFFFFu | CANDUMP_EFF_FLAG | CANDUMP_RTR_FLAG),
          "ext RTR with length: %s", err);

    /* error frame */
    CHECK(parse("(1700000000.000000) can0 20000080#0000000000000000", &r, err, sizeof err) == 0 &&
              r.error && !r.extended && r.f.id == (CANDUMP_ERR_FLAG | 0x80u),
          "error frame: %s", err);

    /* padded interface name (candump on several interfaces), candump -x direction */
    CHECK(parse("(1700000000.000000)  can0 123#00", &r, err, sizeof err) == 0 &&
              strcmp(r.ifname, "can0") == 0,
          "padding: %s", err);
    CHECK(parse("(1700000000.000000) can0 123#00 R", &r, err, sizeof err) == 0 && r.f.dlc == 1,
          "direction R: %s", err);
    CHECK(parse("(1700000000.000000) can0 123#R T\n", &r, err, sizeof err) == 0 && r.rtr,
          "direction T: %s", err);
    CHECK(parse("(1700000000.000000) abcdefghijklmno 123#00", &r, err, sizeof err) == 0,
          "15-char name: %s", err);

    /* largest timestamp */
    CHECK(parse("(18446744073709.551615) can0 123#", &r, err, sizeof err) == 0 &&
              r.t_us == UINT64_MAX,
          "max t: %s", err);
}

static void errors(void)
{
    char err[4];
    candump_rec_t r;
    check_error("", "empty line");
    check_error("   \n", "empty line");
    check_error("1700000000.000000 can0 123#00", "bad timestamp");
    check_error("(1700000000) can0 123#00", "bad timestamp");
    check_error("(1700000000.00000) can0 123#00", "bad timestamp");
    check_error("(1700000000.0000000) can0 123#00", "bad timestamp");
    check_error("(.000000) can0 123#00", "bad timestamp");
    check_error("(-1.000000) can0 123#00", "bad timestamp");
    check_error("(1700000000.000000can0 123#00", "bad timestamp");
    check_error("(1700000000.000000)can0 123#00", "bad timestamp");
    check_error("(18446744073709.551616) can0 123#", "bad timestamp");
    check_error("(123456789012345.000000) can0 123#", "bad timestamp");
    check_error("(1700000000.000000)", "missing interface name");
    check_error("(1700000000.000000)   ", "missing interface name");
    check_error("(1700000000.000000) abcdefghijklmnop 123#00", "longer than 15");
    check_error("(1700000000.000000) can0", "missing frame");
    check_error("(1700000000.000000) can0 \n", "missing frame");
    check_error("(1700000000.000000) can0 12#00", "bad identifier");
    check_error("(1700000000.000000) can0 1234#00", "bad identifier");
    check_error("(1700000000.000000) can0 123456789#00", "bad identifier");
    check_error("(1700000000.000000) can0 123 00", "bad identifier");
    check_error("(1700000000.000000) can0 12G#00", "bad identifier");
    check_error("(1700000000.000000) can0 800#00", "standard identifier 0x800 above 0x7FF");
    check_error("(1700000000.000000) can0 40000000#00", "above 0x1FFFFFFF");
    check_error("(1700000000.000000) can0 E0000000#00", "above 0x1FFFFFFF");
    check_error("(1700000000.000000) can0 123##100112233", "CAN FD frames are not supported");
    check_error("(1700000000.000000) can0 12345678##0", "CAN FD frames are not supported");
    check_error("(1700000000.000000) can0 123#0G", "bad data digit 'G'");
    check_error("(1700000000.000000) can0 123#X0", "bad data digit 'X'");
    check_error("(1700000000.000000) can0 123#11.22", "bad data digit '.'");
    check_error("(1700000000.000000) can0 123#001", "odd number of data digits");
    check_error("(1700000000.000000) can0 123#001\n", "odd number of data digits");
    check_error("(1700000000.000000) can0 123#001122334455667788", "more than 8 data bytes");
    check_error("(1700000000.000000) can0 123#R9", "bad remote frame length '9'");
    check_error("(1700000000.000000) can0 123#RX", "bad remote frame length 'X'");
    check_error("(1700000000.000000) can0 123#r", "bad data digit 'r'");
    check_error("(1700000000.000000) can0 123#00 extra", "unexpected text after the frame");
    check_error("(1700000000.000000) can0 123#00 R R", "unexpected text after the frame");
    check_error("(1700000000.000000) can0 123#00\tX", "bad data digit");
    check_error("(1700000000.000000) can0 123#00\n\n", "unexpected text after the frame");
    /* short and absent error buffers are safe */
    CHECK(candump_parse("x", &r, err, sizeof err) == -1 && strlen(err) == 3, "truncated err");
    CHECK(candump_parse("x", &r, NULL, 0) == -1, "NULL err");
}

static uint32_t rng = 12345u;
static uint32_t next(void)
{
    rng = rng * 1664525u + 1013904223u;
    return rng >> 8;
}

static void round_trip(void)
{
    char line[CANDUMP_LINE_MAX], err[128];
    const char *names[] = {"can0", "vcan0", "x", "abcdefghijklmno"};
    candump_rec_t r;
    can_frame_t f;
    int k, i, bad = 0, n;
    uint64_t t;

    for (k = 0; k < 20000; k++) {
        uint32_t kind = next() % 6;
        memset(&f, 0, sizeof f);
        if (kind <= 1) {
            f.id = next() & CANDUMP_SFF_MASK;
        } else if (kind == 2) {
            f.id = (next() ^ (next() << 16)) & CANDUMP_EFF_MASK;
            f.id |= CANDUMP_EFF_FLAG;
        } else if (kind == 3) {
            f.id = (next() & CANDUMP_SFF_MASK) | CANDUMP_RTR_FLAG;
        } else if (kind == 4) {
            f.id = ((next() ^ (next() << 16)) & CANDUMP_EFF_MASK) | CANDUMP_EFF_FLAG |
                   CANDUMP_RTR_FLAG;
        } else {
            f.id = (next() & 0xFFFu) | CANDUMP_ERR_FLAG;
        }
        f.dlc = (uint8_t)(next() % 9);
        if (!(f.id & CANDUMP_RTR_FLAG)) {
            for (i = 0; i < f.dlc; i++) {
                f.data[i] = (uint8_t)next();
            }
        }
        t = k == 0 ? 0 : k == 1 ? UINT64_MAX : ((uint64_t)next() << 24 ^ next());
        n = candump_format(line, sizeof line, t, names[k % 4], &f);
        if (n < 0 || candump_parse(line, &r, err, sizeof err) != 0 || r.t_us != t ||
            strcmp(r.ifname, names[k % 4]) != 0 || r.f.id != f.id || r.f.dlc != f.dlc ||
            memcmp(r.f.data, f.data, 8) != 0 ||
            r.extended != !!(f.id & CANDUMP_EFF_FLAG) || r.rtr != !!(f.id & CANDUMP_RTR_FLAG) ||
            r.error != !!(f.id & CANDUMP_ERR_FLAG)) {
            if (bad++ < 5) {
                CHECK(0, "round trip %d: \"%s\" (%s)", k, line, err);
            }
        }
    }
    CHECK(bad == 0, "%d of 20000 round trips differ", bad);
}

static void writer(void)
{
    char line[CANDUMP_LINE_MAX];
    can_frame_t f = {0x4D0, 8, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77}};
    int n = candump_format(line, sizeof line, 1700000000000000ull, "can0", &f);
    CHECK(n == 45 && strcmp(line, "(1700000000.000000) can0 4D0#0011223344556677") == 0, "%d %s",
          n, line);
    f.data[0] = 0xAB;
    f.dlc = 1;
    candump_format(line, sizeof line, 42, "vcan0", &f);
    CHECK(strcmp(line, "(0000000000.000042) vcan0 4D0#AB") == 0, "upper case, padding: %s", line);
    f.id = 0x12345u | CANDUMP_EFF_FLAG;
    f.dlc = 0;
    candump_format(line, sizeof line, 0, "can0", &f);
    CHECK(strcmp(line, "(0000000000.000000) can0 00012345#") == 0, "ext: %s", line);
    f.id = 0x7FFu | CANDUMP_RTR_FLAG;
    candump_format(line, sizeof line, 0, "can0", &f);
    CHECK(strcmp(line, "(0000000000.000000) can0 7FF#R") == 0, "rtr: %s", line);
    f.dlc = 3;
    candump_format(line, sizeof line, 0, "can0", &f);
    CHECK(strcmp(line, "(0000000000.000000) can0 7FF#R3") == 0, "rtr len: %s", line);
    /* errors: small buffer, bad dlc, bad names */
    f.id = 0x123;
    f.dlc = 8;
    CHECK(candump_format(line, 45, 1700000000000000ull, "can0", &f) == -1, "45 bytes too small");
    CHECK(candump_format(line, 46, 1700000000000000ull, "can0", &f) == 45, "46 bytes fit");
    f.dlc = 9;
    CHECK(candump_format(line, sizeof line, 0, "can0", &f) == -1, "dlc 9");
    f.dlc = 0;
    CHECK(candump_format(line, sizeof line, 0, "", &f) == -1, "empty name");
    CHECK(candump_format(line, sizeof line, 0, "a b", &f) == -1, "space in name");
    CHECK(candump_format(line, sizeof line, 0, "abcdefghijklmnop", &f) == -1, "long name");
    /* found by tests/fuzz/fuzz_candump (regress/fuzz_candump/ifname_cr): a
     * name with '\r' or '\n' was written, and the line did not parse back */
    CHECK(candump_format(line, sizeof line, 0, "can\r0", &f) == -1, "CR in name");
    CHECK(candump_format(line, sizeof line, 0, "can0\n", &f) == -1, "LF in name");
    CHECK(candump_ifname_ok("vcan0") && candump_ifname_ok("abcdefghijklmno") &&
              !candump_ifname_ok("") && !candump_ifname_ok("abcdefghijklmnop") &&
              !candump_ifname_ok("a b") && !candump_ifname_ok("a\rb") && !candump_ifname_ok("ab\n"),
          "candump_ifname_ok: the rule candump_format applies (1..15, no space, CR, LF)");
    {
        candump_rec_t r;
        CHECK(candump_format(line, sizeof line, 7, "can0-#()", &f) > 0 &&
                  candump_parse(line, &r, NULL, 0) == 0 && strcmp(r.ifname, "can0-#()") == 0,
              "printable name round trip: \"%s\"", line);
    }
}

int main(void)
{
    good_lines();
    errors();
    writer();
    round_trip();
    return th_done("test_candump_parse");
}
