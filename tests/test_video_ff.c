/*
 * host_sim/io/video_ff and camsrc: inputs made with the ffmpeg tool in a
 * temporary directory (a lossless H.264 MP4 with jittered, variable frame
 * times; PNG image lists in both list forms), checked against the Y4M the
 * same frames came from: luma byte for byte, each frame's time stamp, the
 * size limit, and the one-line messages of bad inputs.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../host_sim/io/camsrc.h"
#include "../host_sim/io/video_ff.h"
#include "../host_sim/io/y4m.h"
#include "harness.h"

#define W 48
#define H 32
#define N 12

static char dir[] = "/tmp/test_video_ff.XXXXXX";
static char cmd[4096];

static int sh(const char *fmt, const char *a)
{
    snprintf(cmd, sizeof cmd, fmt, a, a, a, a);
    return system(cmd);
}

/* The frames of src.y4m, W x H x N bytes. */
static int read_y4m(uint8_t *buf)
{
    char path[300], err[512];
    y4m_t y;
    int f = 0, r;
    snprintf(path, sizeof path, "%s/src.y4m", dir);
    if (y4m_open(&y, path, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    while (f < N && y4m_next_frame(&y, err, sizeof err) == 1) {
        for (r = 0; r < H; r++) {
            y4m_read_row(&y, buf + ((size_t)f * H + (size_t)r) * W, err, sizeof err);
        }
        f++;
    }
    y4m_close(&y);
    return f == N ? 0 : -1;
}

/* Read every frame of an open reader: count, luma equal to ref, times. */
static void check_frames(video_ff_t *v, const uint8_t *ref, const int64_t *want_ns, const char *what)
{
    uint8_t row[W];
    char err[512];
    int rc, f = 0, r, same = 1, times = 1;
    while ((rc = video_ff_next_frame(v, err, sizeof err)) == 1) {
        if (f < N) {
            for (r = 0; r < H; r++) {
                if (video_ff_read_row(v, row, err, sizeof err) != 0 ||
                    memcmp(row, ref + ((size_t)f * H + (size_t)r) * W, W) != 0) {
                    same = 0;
                }
            }
            /* 1/15360 s ticks in the MP4: within 33 us of the wanted time */
            if (llabs(v->t_ns - want_ns[f]) > 33000) {
                times = 0;
                fprintf(stderr, "%s: frame %d at %lld ns, want %lld\n", what, f,
                        (long long)v->t_ns, (long long)want_ns[f]);
            }
        }
        f++;
    }
    CHECK(rc == 0, "%s: end: %d %s", what, rc, err);
    CHECK(f == N, "%s: %d frames, want %d", what, f, N);
    CHECK(same, "%s: luma differs from the Y4M's", what);
    CHECK(times, "%s: time stamps", what);
    CHECK(video_ff_next_frame(v, err, sizeof err) == 0, "%s: end repeats", what);
}

/* The list cam0/NAME holding text fails to open with want in the message. */
static void list_fails(const char *name, const char *text, const char *want)
{
    char path[300], err[512];
    video_ff_t v;
    FILE *fp;
    snprintf(path, sizeof path, "%s/cam0/%s", dir, name);
    fp = fopen(path, "w");
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
    CHECK(video_ff_open_list(&v, path, NULL, err, sizeof err) == -1 && strstr(err, want) &&
          !strchr(err, '\n'), "%s: %s (want %s)", name, err, want);
    video_ff_close(&v);
}

int main(void)
{
    static uint8_t ref[(size_t)W * H * N];
    int64_t ns[N];
    char path[300], err[512];
    video_ff_t v;
    video_ff_opts_t o;
    camsrc_t c;
    double t;
    int i, ok;
    FILE *fp;

    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    /* 12 frames of a moving test pattern, gray; then the same frames as a
     * lossless H.264 MP4 with frame i at i/30 s + 5 ms * (i mod 3), in
     * 1/15360 s ticks */
    ok = sh("ffmpeg -loglevel error -y -f lavfi -i testsrc=size=48x32:rate=30 -frames:v 12 "
            "-f yuv4mpegpipe -pix_fmt gray %s/src.y4m", dir) == 0;
    ok = ok && sh("ffmpeg -loglevel error -y -i %s/src.y4m -vf 'settb=1/15360,setpts=N*512+77*mod(N\\,3)' "
                  "-fps_mode passthrough -enc_time_base:v 1/15360 -video_track_timescale 15360 "
                  "-c:v libx264 -qp 0 -pix_fmt gray %s/vfr.mp4", dir) == 0;
    CHECK(ok, "ffmpeg could not make the inputs (%s)", cmd);
    CHECK(read_y4m(ref) == 0, "src.y4m");
    for (i = 0; i < N; i++) {
        ns[i] = ((int64_t)i * 512 + 77 * (i % 3)) * 1000000000LL / 15360;
    }

    snprintf(path, sizeof path, "%s/vfr.mp4", dir);
    CHECK(video_ff_open(&v, path, NULL, err, sizeof err) == 0, "open mp4: %s", err);
    CHECK(v.width == W && v.height == H, "mp4 size %d x %d", v.width, v.height);
    CHECK(!v.t_first_epoch && v.t_first == 0.0, "mp4 first time %g", v.t_first);
    CHECK(strstr(v.format, "h264") != NULL, "format %s", v.format);
    check_frames(&v, ref, ns, "mp4");
    video_ff_close(&v);
    video_ff_close(&v); /* twice is harmless */

    /* the size limit */
    video_ff_opts_default(&o);
    o.max_w = 40;
    CHECK(video_ff_open(&v, path, &o, err, sizeof err) == -1 && strstr(err, "vfr.mp4: 48 x 32 "
          "exceeds the maximum 40 x 4096"), "limit: %s", err);
    video_ff_close(&v);

    /* image lists: the frames as PNGs, EuRoC data.csv (epoch ns) and
     * times.txt (small ns) */
    ok = sh("mkdir -p %s/cam0/data %s/seq/images && ffmpeg -loglevel error -y -i %s/src.y4m "
            "-start_number 0 %s/cam0/data/%%02d.png", dir) == 0;
    CHECK(ok, "pngs: %s", cmd);
    snprintf(path, sizeof path, "%s/cam0/data.csv", dir);
    fp = fopen(path, "w");
    fprintf(fp, "#timestamp [ns],filename\r\n");
    for (i = 0; i < N; i++) {
        fprintf(fp, "%lld,%02d.png\r\n", 1403636579763555584LL + (long long)ns[i], i);
    }
    fclose(fp);
    CHECK(video_ff_open_list(&v, path, NULL, err, sizeof err) == 0, "open data.csv: %s", err);
    CHECK(v.count == N && v.width == W && v.height == H, "list %ld x %d x %d", v.count, v.width,
          v.height);
    CHECK(v.t_first_epoch && v.t_first > 1.4036365797e9 && v.t_first < 1.4036365798e9,
          "epoch first %.3f", v.t_first);
    check_frames(&v, ref, ns, "data.csv");
    video_ff_close(&v);

    snprintf(path, sizeof path, "%s/seq/times.txt", dir);
    fp = fopen(path, "w");
    for (i = 0; i < N; i++) {
        char src[300], dst[300];
        long long t_ns = 1000000 + (long long)ns[i];
        fprintf(fp, "%lld %.9f\n", t_ns, (double)t_ns * 1e-9);
        snprintf(src, sizeof src, "%s/cam0/data/%02d.png", dir, i);
        snprintf(dst, sizeof dst, "%s/seq/images/%lld.png", dir, t_ns);
        CHECK(link(src, dst) == 0, "link %s", dst);
    }
    fclose(fp);
    CHECK(video_ff_open_list(&v, path, NULL, err, sizeof err) == 0, "open times.txt: %s", err);
    CHECK(!v.t_first_epoch && v.t_first == 1e-3, "times.txt first %.9f", v.t_first);
    check_frames(&v, ref, ns, "times.txt");
    video_ff_close(&v);

    /* camsrc: Y4M by magic, the MP4 by FFmpeg; times on the IMU clock */
    snprintf(path, sizeof path, "%s/vfr.mp4", dir);
    CHECK(camsrc_open(&c, path, 0, 2.0, CAMSRC_CLOCK_AUTO, 64, 64, err, sizeof err) == 0 &&
          c.kind == CAMSRC_FF, "camsrc mp4: %s", err);
    CHECK(camsrc_peek(&c, 0.0, &t, err, sizeof err) == 1 && t == 2.0, "peek 0: %g", t);
    CHECK(camsrc_begin(&c, err, sizeof err) == 1, "begin 0");
    CHECK(camsrc_peek(&c, 0.0, &t, err, sizeof err) == 1 && fabs(t - (2.0 + 589.0 / 15360)) < 1e-9,
          "peek 1 (rows of 0 unread): %.9f", t);
    camsrc_close(&c);
    snprintf(cmd, sizeof cmd, "cp %s/src.y4m %s/src.video", dir, dir);
    CHECK(system(cmd) == 0, "cp");
    snprintf(path, sizeof path, "%s/src.video", dir);
    CHECK(camsrc_open(&c, path, 0, 0.5, CAMSRC_CLOCK_AUTO, 64, 64, err, sizeof err) == 0 &&
          c.kind == CAMSRC_Y4M, "camsrc y4m by magic: %s", err);
    CHECK(camsrc_peek(&c, 0.0, &t, err, sizeof err) == 1 && camsrc_begin(&c, err, sizeof err) == 1 &&
          camsrc_peek(&c, 0.0, &t, err, sizeof err) == 1 && t == 0.5 + 1.0 / 30, "y4m t %.9f", t);
    camsrc_close(&c);
    /* absolute: epoch video and epoch IMU -> the list's own times */
    snprintf(path, sizeof path, "%s/cam0/data.csv", dir);
    CHECK(camsrc_open(&c, path, 1, 0.0, CAMSRC_CLOCK_AUTO, 64, 64, err, sizeof err) == 0 &&
          camsrc_peek(&c, 1403636579.0, &t, err, sizeof err) == 1 && c.absolute &&
          fabs(t - 1403636579.763555584) < 1e-6, "absolute: %.6f %s", t, err);
    camsrc_close(&c);
    CHECK(camsrc_open(&c, path, 1, 0.25, CAMSRC_CLOCK_AUTO, 64, 64, err, sizeof err) == 0 &&
          camsrc_peek(&c, 12.0, &t, err, sizeof err) == 1 && !c.absolute && t == 0.25,
          "relative IMU: %.6f", t);
    camsrc_close(&c);

    /* bad inputs: one line naming the file */
    snprintf(path, sizeof path, "%s/junk.mp4", dir);
    fp = fopen(path, "w");
    for (i = 0; i < 4000; i++) fputc((i * 7919) & 0xff, fp);
    fclose(fp);
    CHECK(video_ff_open(&v, path, NULL, err, sizeof err) == -1 && strstr(err, "junk.mp4: ") &&
          !strchr(err, '\n'), "junk: %s", err);
    video_ff_close(&v);
    snprintf(path, sizeof path, "%s/none.mp4", dir);
    CHECK(video_ff_open(&v, path, NULL, err, sizeof err) == -1 && strstr(err, "none.mp4: cannot open"),
          "missing: %s", err);
    video_ff_close(&v);
    list_fails("empty.csv", "#timestamp [ns],filename\n", "empty.csv: no images listed");
    list_fails("missing.csv", "#timestamp [ns],filename\n100,00.png\n200,gone.png\n",
               "missing.csv:3: ");
    list_fails("missing.csv", "#timestamp [ns],filename\n100,00.png\n200,gone.png\n",
               "data/gone.png: cannot open");
    list_fails("missing.csv", "200,00.png\n100,01.png\n",
               "missing.csv:2: time stamp 100 ns is not after");
    list_fails("missing.csv", "1e9,00.png\n", "missing.csv:1: bad time stamp");
    snprintf(path, sizeof path, "%s/cam0/missing.csv", dir);
    fp = fopen(path, "w");
    /* an image that does not decode: found at its frame */
    snprintf(cmd, sizeof cmd, "cp %s/junk.mp4 %s/cam0/data/bad.png", dir, dir);
    CHECK(system(cmd) == 0, "cp junk");
    fprintf(fp, "100,00.png\n200,bad.png\n");
    fclose(fp);
    CHECK(video_ff_open_list(&v, path, NULL, err, sizeof err) == 0, "open: %s", err);
    CHECK(video_ff_next_frame(&v, err, sizeof err) == 1, "frame 0");
    CHECK(video_ff_next_frame(&v, err, sizeof err) == -1 && strstr(err, "missing.csv: frame 1: ") &&
          strstr(err, "bad.png"), "undecodable image: %s", err);
    CHECK(video_ff_next_frame(&v, err, sizeof err) == -1, "error repeats");
    video_ff_close(&v);

    /* creation_time tags: UTC to epoch seconds (calendar.timegm's values) */
    CHECK(video_ff_parse_utc("2023-11-14T22:13:20.150000Z", &t) == 0 &&
          fabs(t - 1700000000.15) < 1e-6, "utc with fraction: %.6f", t);
    CHECK(video_ff_parse_utc("2000-02-29 12:00:00", &t) == 0 && t == 951825600.0,
          "utc leap day, space, no Z: %.6f", t);
    CHECK(video_ff_parse_utc("1999-12-31T23:59:59Z", &t) == 0 && t == 946684799.0,
          "utc 1999: %.6f", t);
    CHECK(video_ff_parse_utc("1970-01-01T00:00:00.000000Z", &t) == 0 && t == 0.0, "utc 0");
    CHECK(video_ff_parse_utc("2023-11-14T22:13:20+02:00", &t) == -1, "zone offset refused");
    CHECK(video_ff_parse_utc("2023-13-01T00:00:00Z", &t) == -1, "month 13 refused");
    CHECK(video_ff_parse_utc("yesterday", &t) == -1, "words refused");
    CHECK(video_ff_parse_utc("2023-11-14T22:13", &t) == -1, "no seconds refused");

    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) {
        fprintf(stderr, "could not remove %s\n", dir);
    }
    return th_done("test_video_ff");
}
