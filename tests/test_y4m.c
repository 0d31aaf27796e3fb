/*
 * Tests for host_sim/y4m: every accepted colour space reads back the exact
 * luma of 3 frames (frame 2 right proves the chroma skip), timestamps,
 * standard input, and every header/frame error with its frame number.
 * Usage: test_y4m   (writes its files to a fresh /tmp/y4mXXXXXX, removed)
 */
#include "harness.h"
#include "../host_sim/io/y4m.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define W 7 /* odd on purpose: chroma sizes round up */
#define H 5
#define NF 3

static char tmpdir[] = "/tmp/y4mXXXXXX";
static char made[32][300]; /* files to remove at the end */
static int nmade;

static uint8_t luma_at(int f, int x, int y)
{
    return (uint8_t)(f * 37 + x * 3 + y * 11 + 1);
}

static const char *path_of(const char *name)
{
    static char buf[8][300];
    static int k;
    char *p = buf[k++ % 8];

    snprintf(p, sizeof buf[0], "%s/%s", tmpdir, name);
    return p;
}

static void remember(const char *path)
{
    int i;

    for (i = 0; i < nmade; i++) {
        if (strcmp(made[i], path) == 0) {
            return;
        }
    }
    if (nmade < 32) {
        snprintf(made[nmade++], sizeof made[0], "%s", path);
    }
}

static void write_raw(const char *name, const char *data, size_t len)
{
    const char *path = path_of(name);
    FILE *f = fopen(path, "wb");

    if (f == NULL) {
        perror(path);
        exit(2);
    }
    fwrite(data, 1, len, f);
    fclose(f);
    remember(path);
}

/*
 * Write header hdr (without '\n'), then nf frames: the W x H luma pattern
 * luma_at() and cbytes chroma bytes (a different pattern, so a wrong skip
 * shifts the next frame and is caught). frame1_line, when non-NULL, replaces
 * "FRAME\n" of frame 1. Returns the file size; the offset of each frame's
 * payload (after its FRAME line) goes to payload[f] when given.
 */
static long write_y4m(const char *name, const char *hdr, int nf,
                      size_t cbytes, const char *frame1_line, long *payload)
{
    const char *path = path_of(name);
    FILE *f = fopen(path, "wb");
    int fr, x, y;
    size_t i;
    long size;

    if (f == NULL) {
        perror(path);
        exit(2);
    }
    fprintf(f, "%s\n", hdr);
    for (fr = 0; fr < nf; fr++) {
        fputs(fr == 1 && frame1_line ? frame1_line : "FRAME\n", f);
        if (payload) {
            payload[fr] = ftell(f);
        }
        for (y = 0; y < H; y++) {
            for (x = 0; x < W; x++) {
                fputc(luma_at(fr, x, y), f);
            }
        }
        for (i = 0; i < cbytes; i++) {
            fputc((int)(0x80 + fr * 5 + i % 7), f);
        }
    }
    size = ftell(f);
    fclose(f);
    remember(path);
    return size;
}

static void cut(const char *name, long size)
{
    if (truncate(path_of(name), size) != 0) {
        perror("truncate");
        exit(2);
    }
}

/* Read a whole stream; returns frames read, or -1 - frames on error with
 * the message in err. Compares every luma byte; *bad counts mismatches. */
static int read_all(const char *path, const y4m_opts_t *o, char *err,
                    size_t errlen, int *bad)
{
    y4m_t v;
    uint8_t row[64];
    int rc, y, x, n = 0;

    *bad = 0;
    err[0] = '\0';
    if (y4m_open(&v, path, o, err, errlen) != 0) {
        y4m_close(&v);
        return -1000;
    }
    while ((rc = y4m_next_frame(&v, err, errlen)) == 1) {
        CHECK(v.frame == n, "frame index %ld, want %d", v.frame, n);
        for (y = 0; y < v.height; y++) {
            if (y4m_read_row(&v, row, err, errlen) != 0) {
                y4m_close(&v);
                return -1 - n;
            }
            for (x = 0; x < v.width; x++) {
                *bad += row[x] != luma_at(n, x, y);
            }
        }
        n++;
    }
    y4m_close(&v);
    return rc == 0 ? n : -1 - n;
}

static void expect_open_err(const char *what, const char *hdr_bytes,
                            size_t len, const y4m_opts_t *o, const char *want)
{
    char err[512];
    y4m_t v;
    int rc;

    write_raw("bad.y4m", hdr_bytes, len);
    rc = y4m_open(&v, path_of("bad.y4m"), o, err, sizeof err);
    CHECK(rc == -1, "%s: open should fail", what);
    CHECK(rc != -1 || strstr(err, want) != NULL, "%s: \"%s\" lacks \"%s\"",
          what, err, want);
    CHECK(rc != -1 || strstr(err, "bad.y4m: ") != NULL,
          "%s: no file name in \"%s\"", what, err);
    y4m_close(&v);
}

#define OPEN_ERR(hdr, want) expect_open_err(hdr, hdr, strlen(hdr), NULL, want)

static void test_colour_spaces(void)
{
    static const struct {
        const char *c; /* C tag, "" = absent */
        int cw, ch;
        y4m_chroma_t kind;
    } cs[] = {
        {"", 4, 3, Y4M_C_420},        {" Cmono", 0, 0, Y4M_C_MONO},
        {" C420jpeg", 4, 3, Y4M_C_420}, {" C420paldv", 4, 3, Y4M_C_420},
        {" C420mpeg2", 4, 3, Y4M_C_420}, {" C420", 4, 3, Y4M_C_420},
        {" C422", 4, 5, Y4M_C_422},   {" C444", 7, 5, Y4M_C_444},
    };
    size_t i;
    char hdr[128], err[512];
    int bad, n;
    y4m_t v;

    for (i = 0; i < sizeof cs / sizeof cs[0]; i++) {
        snprintf(hdr, sizeof hdr,
                 "YUV4MPEG2 W%d H%d F25:1 Ip A1:1%s XYSCSS=FOO XCOLORRANGE=X",
                 W, H, cs[i].c);
        write_y4m("c.y4m", hdr, NF, 2 * (size_t)cs[i].cw * cs[i].ch,
                  "FRAME Ixyz Xfoo\n", NULL);
        CHECK(y4m_open(&v, path_of("c.y4m"), NULL, err, sizeof err) == 0,
              "%s: %s", hdr, err);
        CHECK(v.width == W && v.height == H && v.fps_num == 25 &&
                  v.fps_den == 1,
              "%s: geometry", hdr);
        CHECK(v.chroma == cs[i].kind && v.chroma_w == cs[i].cw &&
                  v.chroma_h == cs[i].ch,
              "%s: chroma %d %d x %d", hdr, (int)v.chroma, v.chroma_w,
              v.chroma_h);
        CHECK(v.frame_bytes == (size_t)(W * H + 2 * cs[i].cw * cs[i].ch),
              "%s: frame_bytes %lu", hdr, (unsigned long)v.frame_bytes);
        CHECK(v.aspect_num == 1 && v.aspect_den == 1 && v.interlace == 'p',
              "%s: A/I", hdr);
        y4m_close(&v);
        n = read_all(path_of("c.y4m"), NULL, err, sizeof err, &bad);
        CHECK(n == NF, "%s: read %d frames: %s", hdr, n, err);
        CHECK(bad == 0, "%s: %d luma bytes differ", hdr, bad);
    }
}

/* Reading only row 0 of each frame: next_frame skips the rest. */
static void test_partial_rows(void)
{
    char err[512];
    uint8_t row[W];
    y4m_t v;
    int n = 0, x, bad = 0;

    write_y4m("p.y4m", "YUV4MPEG2 W7 H5 F25:1 C422", NF, 2 * 4 * 5, NULL,
              NULL);
    CHECK(y4m_open(&v, path_of("p.y4m"), NULL, err, sizeof err) == 0, "%s",
          err);
    while (y4m_next_frame(&v, err, sizeof err) == 1) {
        if (n != 1) { /* frame 1: no row at all */
            CHECK(y4m_read_row(&v, row, err, sizeof err) == 0, "%s", err);
            for (x = 0; x < W; x++) {
                bad += row[x] != luma_at(n, x, 0);
            }
        }
        n++;
    }
    CHECK(n == NF && bad == 0, "partial: %d frames, %d bad", n, bad);
    CHECK(y4m_frame_count(&v) == NF, "frame count %ld",
          y4m_frame_count(&v));
    CHECK(y4m_next_frame(&v, err, sizeof err) == 0, "0 again after end");
    CHECK(y4m_read_row(&v, row, err, sizeof err) == -1 &&
              strstr(err, "no frame started") != NULL,
          "row after end: %s", err);
    y4m_close(&v);
    y4m_close(&v); /* twice is harmless */
}

static void test_times(void)
{
    char err[512];
    y4m_t v;

    write_y4m("t.y4m", "YUV4MPEG2 W7 H5 F30:1 Cmono", 0, 0, NULL, NULL);
    CHECK(y4m_open(&v, path_of("t.y4m"), NULL, err, sizeof err) == 0, "%s",
          err);
    CHECK_NEAR(y4m_frame_time(&v, 0, 0.0), 0.0, 1e-12, "30:1 f0");
    CHECK_NEAR(y4m_frame_time(&v, 3, 0.0), 0.1, 1e-12, "30:1 f3");
    CHECK_NEAR(y4m_frame_time(&v, 90, 2.5), 5.5, 1e-12, "30:1 f90 t0");
    CHECK(y4m_next_frame(&v, err, sizeof err) == 0, "no frames: clean end");
    CHECK(y4m_frame_count(&v) == 0, "zero frames");
    y4m_close(&v);

    write_y4m("t.y4m", "YUV4MPEG2 W7 H5 F30000:1001 Cmono", 0, 0, NULL,
              NULL);
    CHECK(y4m_open(&v, path_of("t.y4m"), NULL, err, sizeof err) == 0, "%s",
          err);
    CHECK(v.fps_num == 30000 && v.fps_den == 1001, "ntsc rate");
    CHECK_NEAR(y4m_frame_time(&v, 30, 0.0), 1.001, 1e-12, "ntsc f30");
    CHECK_NEAR(y4m_frame_time(&v, 1, 0.0), 1001.0 / 30000.0, 1e-15,
               "ntsc f1");
    CHECK_NEAR(y4m_frame_time(&v, 30000, -1.0), 1000.0, 1e-9,
               "ntsc f30000 t0");
    y4m_close(&v);
}

static void test_stdin(void)
{
    char err[512];
    long size;
    int n, bad;

    write_y4m("s.y4m", "YUV4MPEG2 W7 H5 F30:1 C420mpeg2", NF, 2 * 4 * 3,
              NULL, NULL);
    if (freopen(path_of("s.y4m"), "rb", stdin) == NULL) {
        perror("freopen");
        exit(2);
    }
    n = read_all("-", NULL, err, sizeof err, &bad);
    CHECK(n == NF && bad == 0, "stdin: %d frames, %d bad: %s", n, bad, err);

    size = write_y4m("s.y4m", "YUV4MPEG2 W7 H5 F30:1 C420mpeg2", NF,
                     2 * 4 * 3, NULL, NULL);
    cut("s.y4m", size - 1);
    if (freopen(path_of("s.y4m"), "rb", stdin) == NULL) {
        perror("freopen");
        exit(2);
    }
    n = read_all("-", NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 2, "stdin truncated: %d", n);
    CHECK(strstr(err, "<stdin>: frame 2: truncated in chroma (got 23 of 24 "
                      "bytes)") != NULL,
          "stdin msg: %s", err);
}

static void test_frame_errors(void)
{
    const char *hdr = "YUV4MPEG2 W7 H5 F30:1 C420jpeg";
    long off[NF], size;
    char err[512];
    int n, bad;
    y4m_t v;
    uint8_t row[W];

    /* Truncated luma in frame 2, row 3 (0-based) partly there. */
    write_y4m("e.y4m", hdr, NF, 24, NULL, off);
    cut("e.y4m", off[2] + 3 * W + 2);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 2 && strstr(err, "frame 2: truncated: luma row 3 of 5"),
          "luma trunc: %d %s", n, err);

    /* Same file, but the rows are skipped by y4m_next_frame. */
    CHECK(y4m_open(&v, path_of("e.y4m"), NULL, err, sizeof err) == 0, "%s",
          err);
    while ((n = y4m_next_frame(&v, err, sizeof err)) == 1) {
    }
    CHECK(n == -1 && strstr(err, "e.y4m: frame 2: truncated: luma row 3 of 5"),
          "skip trunc: %s", err);
    CHECK(y4m_next_frame(&v, err, sizeof err) == -1 &&
              strstr(err, "stopped after an earlier error"),
          "sticky: %s", err);
    CHECK(y4m_read_row(&v, row, err, sizeof err) == -1, "sticky row");
    y4m_close(&v);

    /* Truncated chroma of frame 1 (cut inside frame 1's chroma). */
    write_y4m("e.y4m", hdr, NF, 24, NULL, off);
    cut("e.y4m", off[1] + W * H + 10);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 1 &&
              strstr(err, "frame 1: truncated in chroma (got 10 of 24"),
          "chroma trunc: %d %s", n, err);

    /* Missing chroma entirely at the end: not a clean end. */
    write_y4m("e.y4m", hdr, NF, 24, NULL, off);
    cut("e.y4m", off[2] + W * H);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 2 && strstr(err, "frame 2: truncated in chroma (got 0"),
          "no chroma: %d %s", n, err);

    /* Frame 2 payload empty: EOF right after "FRAME\n". */
    write_y4m("e.y4m", hdr, NF, 24, NULL, off);
    cut("e.y4m", off[2]);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 2 && strstr(err, "frame 2: truncated: luma row 0 of 5"),
          "empty payload: %d %s", n, err);

    /* Cut inside the FRAME marker of frame 2. */
    write_y4m("e.y4m", hdr, NF, 24, NULL, off);
    cut("e.y4m", off[2] - 3);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 2 && strstr(err, "frame 2: truncated: FRAME line"),
          "cut marker: %d %s", n, err);

    /* Cut inside FRAME parameters of frame 1. */
    write_y4m("e.y4m", hdr, NF, 24, "FRAME Ixyz\n", off);
    cut("e.y4m", off[1] - 3);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 1 && strstr(err, "frame 1: truncated: FRAME line"),
          "cut params: %d %s", n, err);

    /* Bad markers on frame 1. */
    write_y4m("e.y4m", hdr, NF, 24, "FRAMX\n", off);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 1 &&
              strstr(err, "frame 1: expected FRAME, got \"FRAMX\\n\""),
          "FRAMX: %d %s", n, err);
    write_y4m("e.y4m", hdr, NF, 24, "FRAMES\n", off);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 1 && strstr(err, "frame 1: expected FRAME, got"),
          "FRAMES: %d %s", n, err);
    write_y4m("e.y4m", hdr, NF, 24, "FRAME", off); /* no newline */
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 1 && strstr(err, "frame 1: expected FRAME, got"),
          "FRAME<byte>: %d %s", n, err);

    /* Too much chroma (wrong C tag in effect): frame 1 sees luma bytes. */
    write_y4m("e.y4m", hdr, NF, 25, NULL, off);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 1 && strstr(err, "e.y4m: frame 1: expected FRAME, got"),
          "extra byte: %d %s", n, err);

    /* Trailing garbage after the last complete frame. */
    size = write_y4m("e.y4m", hdr, NF, 24, NULL, off);
    {
        FILE *a = fopen(path_of("e.y4m"), "ab");
        fputs("\n", a);
        fclose(a);
    }
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == -1 - 3 && strstr(err, "frame 3: expected FRAME, got \"\\n\""),
          "trailing newline: %d %s (size %ld)", n, err, size);

    /* EOF exactly after a frame: clean, and frame count is right. */
    write_y4m("e.y4m", hdr, NF, 24, NULL, off);
    n = read_all(path_of("e.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == NF && bad == 0, "clean end: %d %s", n, err);
}

static void test_header_errors(void)
{
    y4m_opts_t o;
    char err[512];
    y4m_t v;
    int n, bad;

    expect_open_err("empty", "", 0, NULL, "empty file");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1", "truncated header (no newline");
    OPEN_ERR("YUV4MPEG2 W7 H5", "truncated header");
    OPEN_ERR("YUV4MPEG", "truncated header");
    OPEN_ERR("RIFF....", "not a YUV4MPEG2 stream (starts with \"R\")");
    OPEN_ERR("YUV4MPEG2W7 H5 F30:1\n", "not a YUV4MPEG2 stream");
    OPEN_ERR("YUV4MPEG2\n", "missing W (width)");
    OPEN_ERR("YUV4MPEG2 H5 F30:1\n", "missing W (width)");
    OPEN_ERR("YUV4MPEG2 W7 F30:1\n", "missing H (height)");
    OPEN_ERR("YUV4MPEG2 W7 H5\n", "missing F (frame rate)");
    OPEN_ERR("YUV4MPEG2 W0 H5 F30:1\n", "width must be > 0: \"W0\"");
    OPEN_ERR("YUV4MPEG2 W7 H0 F30:1\n", "height must be > 0: \"H0\"");
    OPEN_ERR("YUV4MPEG2 W-7 H5 F30:1\n", "bad width token \"W-7\"");
    OPEN_ERR("YUV4MPEG2 W7x H5 F30:1\n", "bad width token \"W7x\"");
    OPEN_ERR("YUV4MPEG2 W H5 F30:1\n", "bad width token \"W\"");
    OPEN_ERR("YUV4MPEG2 W99999999999 H5 F30:1\n", "bad width token");
    OPEN_ERR("YUV4MPEG2 W7 H5x F30:1\n", "bad height token \"H5x\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:0\n", "bad frame rate token \"F30:0\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F0:1\n", "bad frame rate token \"F0:1\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30\n", "bad frame rate token \"F30\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1x\n", "bad frame rate token");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1 Ax\n", "bad aspect token \"Ax\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1 Iq\n", "bad interlacing token \"Iq\"");
    /* found by tests/fuzz/fuzz_y4m (regress/fuzz_y4m/interlace_nul_byte):
     * strchr() matched the terminator, so "I" + NUL was taken as interlace 0 */
    expect_open_err("I + NUL byte", "YUV4MPEG2 W7 H5 F30:1 I\0\n", 25, NULL,
                    "bad interlacing token \"I\\x00\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1 C444alpha\n",
             "unsupported colour space \"C444alpha\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1 C411\n", "unsupported colour space \"C411\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1 C420p10\n", "\"C420p10\" (8-bit");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1 Cmono16\n", "\"Cmono16\"");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1 C\n", "unsupported colour space \"C\"");
    OPEN_ERR("YUV4MPEG2 W7  H5 F30:1\n", "empty token at byte 13");
    OPEN_ERR("YUV4MPEG2 W7 H5 F30:1 \n", "empty token at byte 22");
    OPEN_ERR("YUV4MPEG2  W7 H5 F30:1\n", "empty token at byte 10");

    {
        char big[Y4M_LINE_MAX + 20];
        memset(big, 'X', sizeof big);
        memcpy(big, "YUV4MPEG2 W7 H5 F30:1 X", 23);
        big[sizeof big - 1] = '\n';
        expect_open_err("long", big, sizeof big, NULL,
                        "header longer than 1023 bytes");
    }

    /* Above the maximum: error, not a crash; at the maximum: fine. */
    y4m_opts_default(&o);
    o.max_w = 6;
    o.max_h = 100;
    expect_open_err("max", "YUV4MPEG2 W7 H5 F30:1\n", 22, &o,
                    "7 x 5 exceeds the maximum 6 x 100");
    o.max_w = 100;
    o.max_h = 4;
    expect_open_err("max", "YUV4MPEG2 W7 H5 F30:1\n", 22, &o,
                    "7 x 5 exceeds the maximum 100 x 4");
    OPEN_ERR("YUV4MPEG2 W5000 H5 F30:1\n",
             "5000 x 5 exceeds the maximum 4096 x 4096");
    o.max_w = W;
    o.max_h = H;
    write_y4m("m.y4m", "YUV4MPEG2 W7 H5 F30:1", NF, 24, NULL, NULL);
    n = read_all(path_of("m.y4m"), &o, err, sizeof err, &bad);
    CHECK(n == NF && bad == 0, "at max: %d %s", n, err);
    o.max_w = 0;
    n = read_all(path_of("m.y4m"), &o, err, sizeof err, &bad);
    CHECK(n == -1000 && strstr(err, "invalid options"), "opts: %s", err);

    /* Repeated tag: the later one wins. Unknown tags ignored. */
    write_y4m("m.y4m", "YUV4MPEG2 W9 H5 F30:1 W7 Zzz Q", NF, 24, NULL, NULL);
    n = read_all(path_of("m.y4m"), NULL, err, sizeof err, &bad);
    CHECK(n == NF && bad == 0, "repeat/unknown: %d %s", n, err);

    CHECK(y4m_open(&v, path_of("nonexistent.y4m"), NULL, err, sizeof err) ==
                  -1 &&
              strstr(err, "nonexistent.y4m: cannot open"),
          "missing file: %s", err);
    y4m_close(&v);
    CHECK(y4m_open(&v, tmpdir, NULL, err, sizeof err) == -1 &&
              strstr(err, "read error"),
          "directory: %s", err);
    y4m_close(&v);
    /* NULL err with errlen 0 is allowed. */
    CHECK(y4m_open(&v, path_of("nonexistent.y4m"), NULL, NULL, 0) == -1,
          "NULL err");
    y4m_close(&v);
}

int main(void)
{
    int i;

    if (mkdtemp(tmpdir) == NULL) {
        perror("mkdtemp");
        return 2;
    }
    test_colour_spaces();
    test_partial_rows();
    test_times();
    test_stdin();
    test_frame_errors();
    test_header_errors();
    for (i = 0; i < nmade; i++) {
        remove(made[i]);
    }
    CHECK(rmdir(tmpdir) == 0, "rmdir %s", tmpdir);
    return th_done("test_y4m");
}
