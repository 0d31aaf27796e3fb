/*
 * candump -L line parser and writer; format in candump_parse.h.
 */
#include "candump_parse.h"
#include "errmsg.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Value of hex digit c (either case), or -1. */
static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

static int is_end(char c) { return c == '\0' || c == '\n' || c == '\r'; }

/* Spaces only (candump pads with spaces; tabs are not part of the format). */
static const char *skip_spaces(const char *p)
{
    while (*p == ' ') {
        p++;
    }
    return p;
}

/* "(S.UUUUUU)" -> *t_us; returns the position after ')' or NULL. */
static const char *parse_time(const char *p, uint64_t *t_us)
{
    uint64_t s = 0, us = 0;
    int n = 0;
    if (*p++ != '(') {
        return NULL;
    }
    while (*p >= '0' && *p <= '9') {
        if (++n > 14) {
            return NULL;
        }
        s = s * 10u + (uint64_t)(*p++ - '0');
    }
    if (n == 0 || *p++ != '.') {
        return NULL;
    }
    for (n = 0; n < 6; n++) {
        if (p[n] < '0' || p[n] > '9') {
            return NULL;
        }
        us = us * 10u + (uint64_t)(p[n] - '0');
    }
    p += 6;
    if (*p++ != ')') {
        return NULL;
    }
    if (s > (UINT64_MAX - us) / 1000000u) {
        return NULL;
    }
    *t_us = s * 1000000u + us;
    return p;
}

int candump_parse(const char *line, candump_rec_t *r, char *err, size_t errlen)
{
    const char *p = line, *q;
    size_t len;
    uint32_t id = 0;
    int ndig, i, hi, lo;

    memset(r, 0, sizeof *r);
    p = skip_spaces(p);
    if (is_end(*p)) {
        errmsg_set(err, errlen, "empty line");
        return -1;
    }
    p = parse_time(p, &r->t_us);
    if (p == NULL) {
        errmsg_set(err, errlen, "bad timestamp: expected (SECONDS.MICROSECONDS)");
        return -1;
    }
    if (*p != ' ') {
        errmsg_set(err, errlen, is_end(*p) ? "missing interface name"
                                       : "bad timestamp: expected (SECONDS.MICROSECONDS)");
        return -1;
    }
    p = skip_spaces(p);
    for (q = p; !is_end(*q) && *q != ' '; q++) {
    }
    len = (size_t)(q - p);
    if (len == 0) {
        errmsg_set(err, errlen, "missing interface name");
        return -1;
    }
    if (len >= CANDUMP_IFNAME_MAX) {
        errmsg_set(err, errlen, "interface name longer than %d characters", CANDUMP_IFNAME_MAX - 1);
        return -1;
    }
    memcpy(r->ifname, p, len);
    r->ifname[len] = '\0';
    p = skip_spaces(q);
    if (is_end(*p)) {
        errmsg_set(err, errlen, "missing frame after the interface name");
        return -1;
    }

    /* identifier */
    for (ndig = 0; hexval(p[ndig]) >= 0; ndig++) {
        if (ndig < 8) {
            id = (id << 4) | (uint32_t)hexval(p[ndig]);
        }
    }
    if ((ndig != 3 && ndig != 8) || p[ndig] != '#') {
        errmsg_set(err, errlen, "bad identifier: expected 3 or 8 hex digits and '#'");
        return -1;
    }
    if (ndig == 3) {
        if (id > CANDUMP_SFF_MASK) {
            errmsg_set(err, errlen, "standard identifier 0x%03X above 0x7FF", (unsigned)id);
            return -1;
        }
    } else if (id & CANDUMP_ERR_FLAG) {
        if (id & ~(CANDUMP_ERR_FLAG | CANDUMP_EFF_MASK)) {
            errmsg_set(err, errlen, "extended identifier 0x%08X above 0x1FFFFFFF", (unsigned)id);
            return -1;
        }
        r->error = 1; /* as can-utils: an error frame is not flagged EFF */
    } else {
        if (id > CANDUMP_EFF_MASK) {
            errmsg_set(err, errlen, "extended identifier 0x%08X above 0x1FFFFFFF", (unsigned)id);
            return -1;
        }
        id |= CANDUMP_EFF_FLAG;
        r->extended = 1;
    }
    p += ndig + 1;
    if (*p == '#') {
        errmsg_set(err, errlen, "CAN FD frames are not supported");
        return -1;
    }

    /* data, or R[len] */
    if (*p == 'R') {
        id |= CANDUMP_RTR_FLAG;
        r->rtr = 1;
        p++;
        if (!is_end(*p) && *p != ' ') {
            if (*p < '0' || *p > '8') {
                errmsg_set(err, errlen, "bad remote frame length '%c' (expected 0..8)", *p);
                return -1;
            }
            r->f.dlc = (uint8_t)(*p - '0');
            p++;
        }
    } else {
        for (i = 0; !is_end(*p) && *p != ' '; i++) {
            hi = hexval(p[0]);
            if (hi < 0) {
                errmsg_set(err, errlen, "bad data digit '%c'", p[0]);
                return -1;
            }
            if (is_end(p[1]) || p[1] == ' ') {
                errmsg_set(err, errlen, "odd number of data digits");
                return -1;
            }
            lo = hexval(p[1]);
            if (lo < 0) {
                errmsg_set(err, errlen, "bad data digit '%c'", p[1]);
                return -1;
            }
            if (i >= 8) {
                errmsg_set(err, errlen, "more than 8 data bytes");
                return -1;
            }
            r->f.data[i] = (uint8_t)(hi << 4 | lo);
            p += 2;
        }
        r->f.dlc = (uint8_t)i;
    }
    r->f.id = id;

    /* optional direction of candump -x, then the end of the line */
    q = skip_spaces(p);
    if (q != p && (*q == 'R' || *q == 'T') && (is_end(q[1]) || q[1] == ' ')) {
        q = skip_spaces(q + 1);
    }
    if (*q == '\r') {
        q++;
    }
    if (*q == '\n') {
        q++;
    }
    if (*q != '\0') {
        errmsg_set(err, errlen, "unexpected text after the frame: \"%.20s\"", p);
        return -1;
    }
    return 0;
}

int candump_ifname_ok(const char *s)
{
    size_t len = strlen(s);
    return len > 0 && len < CANDUMP_IFNAME_MAX && strpbrk(s, " \r\n") == NULL;
}

int candump_format(char *buf, size_t n, uint64_t t_us, const char *ifname,
                   const can_frame_t *f)
{
    if (!candump_ifname_ok(ifname)) {
        if (n > 0) {
            buf[0] = '\0';
        }
        return -1;
    }
    return candump_line(buf, n, t_us, ifname, f);
}
