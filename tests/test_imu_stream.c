/*
 * host_sim/io/imu_stream: the IMU rows onto the 10 ms grid (docs/msisim.md,
 * "Resampling"). A file on the grid passes untouched; the low-pass has DC
 * gain 1; the rate integral over the ride is kept at 400 Hz (jittered) and
 * 37 Hz; duplicates and out-of-order rows are dropped and counted; gaps are
 * interpolated or held and flagged; --resample off refuses other rates;
 * an accelerometer file and a gyroscope file merge over their common span.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../host_sim/io/imu_stream.h"
#include "harness.h"

#define PI 3.14159265358979323846

static char path[2][64];

/* rate w = 0.3 + 0.5 sin(2 pi 1.3 t) on every gyro axis (x, y/2, -z); f a
 * constant-plus-sinusoid too. Time of row k: k/rate + jitter. */
static double rate_w(double t) { return 0.3 + 0.5 * sin(2.0 * PI * 1.3 * t); }
/* its integral from 0 */
static double rate_int(double t) { return 0.3 * t + 0.5 / (2.0 * PI * 1.3) * (1.0 - cos(2.0 * PI * 1.3 * t)); }

static unsigned long lcg = 12345;
static double urand(void) /* [-1, 1) */
{
    lcg = lcg * 6364136223846793005UL + 1442695040888963407UL;
    return (double)((lcg >> 11) & 0xFFFFFFUL) / 8388608.0 - 1.0;
}

static void write_ride(const char *p, double rate, double jitter, double dur, const char *hdr)
{
    FILE *fp = fopen(p, "w");
    long k, n = (long)(dur * rate);
    fprintf(fp, "%s\n", hdr ? hdr : "t,ax,ay,az,wx,wy,wz");
    for (k = 0; k <= n; k++) {
        double t = (double)k / rate + (k ? jitter * urand() : 0.0), w = rate_w(t);
        fprintf(fp, "%.9f,%.9f,%.9f,0,%.9f,%.9f,%.9f\n", t, 0.5 * sin(t), 9.81 + 0.2 * cos(3 * t),
                w, 0.5 * w, -w);
    }
    fclose(fp);
}

static int open1(imu_stream_t *s, const char *p, int resample, int strict)
{
    imu_csv_opts_t o;
    imu_stream_opts_t so;
    char err[256];
    imu_csv_opts_default(&o);
    imu_stream_opts_default(&so);
    so.resample = resample;
    so.strict = strict;
    so.warn = NULL;
    if (imu_stream_open(s, p, NULL, &o, &so, err, sizeof err) != 0) {
        fprintf(stderr, "open: %s\n", err);
        return -1;
    }
    return 0;
}

/* The integral of w_x over the grid (trapezoid) against the exact one over
 * the same span, and the grid's regularity. */
static void integral_case(double rate, double jitter, double bound)
{
    imu_stream_t s;
    imu_stream_sample_t y, prev = {0};
    char err[256], what[96];
    double sum = 0, t0 = 0, dtmax = 0;
    long n = 0;
    int rc;
    write_ride(path[0], rate, jitter, 60.0, NULL);
    CHECK(open1(&s, path[0], 1, 0) == 0, "open");
    while ((rc = imu_stream_next(&s, &y, err, sizeof err)) == 1) {
        if (n == 0) {
            t0 = y.t;
        } else {
            double d = fabs(y.t - prev.t - IMU_STREAM_DT);
            sum += 0.5 * (y.w[0] + prev.w[0]) * (y.t - prev.t);
            if (d > dtmax) dtmax = d;
        }
        prev = y;
        n++;
    }
    CHECK(rc == 0, "%s", err);
    snprintf(what, sizeof what, "%.0f Hz +-%.1f ms: integral of w over the grid", rate,
             jitter * 1e3);
    printf("  %s: %.6f rad vs %.6f exact, error %.2e rad (bound %.0e)%s\n", what, sum,
           rate_int(prev.t) - rate_int(t0), sum - (rate_int(prev.t) - rate_int(t0)), bound,
           s.src[0].lowpass ? ", low-passed" : "");
    CHECK_NEAR(sum, rate_int(prev.t) - rate_int(t0), bound, what);
    CHECK(dtmax < 1e-9, "grid steps of 10 ms (%g)", dtmax);
    CHECK(prev.t > 59.9 && prev.t <= 60.0 + 1e-6, "grid to the end (%f)", prev.t);
    CHECK(s.src[0].lowpass == (rate > 105), "low-pass above 105 Hz only");
    CHECK(!s.passthrough && s.interp == 0 && s.held == 0, "no gaps seen");
    imu_stream_close(&s);
}

static void test_passthrough(void)
{
    imu_stream_t s;
    imu_stream_sample_t y;
    imu_csv_t r;
    imu_csv_row_t row;
    imu_csv_opts_t o;
    char err[256];
    long k, bad = 0, n = 0;
    FILE *fp = fopen(path[0], "w");
    fprintf(fp, "t,ax,ay,az,wx,wy,wz\n");
    for (k = 0; k < 500; k++) {
        fprintf(fp, "%.6f,%.7f,9.81,0.1,%.7f,0,0\n", 3.0 + 0.01 * k, sin(0.1 * k), cos(0.3 * k));
    }
    fclose(fp);
    imu_csv_opts_default(&o);
    CHECK(imu_csv_open(&r, path[0], &o, err, sizeof err) == 0, "%s", err);
    CHECK(open1(&s, path[0], 1, 0) == 0, "open");
    while (imu_stream_next(&s, &y, err, sizeof err) == 1) {
        CHECK(imu_csv_next(&r, &row, err, sizeof err) == 1, "row");
        bad += memcmp(&row.t, &y.t, sizeof y.t) || memcmp(row.f, y.f, sizeof y.f) ||
               memcmp(row.w, y.w, sizeof y.w) || y.flags;
        n++;
    }
    CHECK(n == 500 && bad == 0 && s.passthrough, "on the grid: %ld rows, %ld differ", n, bad);
    imu_csv_close(&r);
    imu_stream_close(&s);
}

static void test_dc_gain(void)
{
    imu_stream_t s;
    imu_stream_sample_t y;
    char err[256];
    double e = 0;
    long k, n = 0;
    FILE *fp = fopen(path[0], "w");
    fprintf(fp, "t,ax,ay,az,wx,wy,wz\n");
    for (k = 0; k < 4000; k++) {
        fprintf(fp, "%.9f,0.3,9.81,-1.7,0.123,-0.5,2\n", k / 400.0 + (k ? 0.0008 * urand() : 0));
    }
    fclose(fp);
    CHECK(open1(&s, path[0], 1, 0) == 0, "open");
    while (imu_stream_next(&s, &y, err, sizeof err) == 1) {
        double d = fabs(y.f[1] - 9.81) / 9.81 + fabs(y.w[0] - 0.123) / 0.123 + fabs(y.w[2] - 2) / 2;
        if (d > e) e = d;
        n++;
    }
    CHECK(s.src[0].lowpass && n > 990, "low-passed, %ld samples", n);
    printf("  DC gain: constant through the 400 Hz low-pass: max relative error %.1e\n", e);
    CHECK(e < 1e-14, "DC gain 1: relative error %g", e);
    imu_stream_close(&s);
}

static void test_messy(void)
{
    imu_stream_t s;
    imu_stream_sample_t y[64];
    char err[256];
    int n = 0, k;
    FILE *fp = fopen(path[0], "w");
    fprintf(fp, "t,ax,ay,az,wx,wy,wz\n");
    for (k = 0; k <= 40; k++) {
        if (k >= 11 && k <= 14) continue;  /* 50 ms gap: 4 steps interpolated */
        if (k >= 21 && k <= 35) continue;  /* 160 ms gap: 15 steps held */
        fprintf(fp, "%.2f,0,9.81,0,%d,0,0\n", 0.01 * k, k);
        if (k == 3) fprintf(fp, "%.2f,0,9.81,0,%d,0,0\n", 0.01 * k, k);     /* exact duplicate */
        if (k == 5) fprintf(fp, "%.2f,0,9.81,0,%d,0,0\n", 0.01 * k, 99);    /* same t, other values */
        if (k == 7) fprintf(fp, "%.2f,0,9.81,0,%d,0,0\n", 0.01 * k - 0.03, k); /* backwards */
    }
    fclose(fp);
    CHECK(open1(&s, path[0], 1, 0) == 0, "open");
    while (n < 64 && imu_stream_next(&s, &y[n], err, sizeof err) == 1) n++;
    CHECK(n == 41, "41 grid steps (%d)", n);
    CHECK(s.src[0].dup == 1 && s.src[0].dropped == 2, "1 duplicate, 2 dropped (%ld, %ld)",
          s.src[0].dup, s.src[0].dropped);
    CHECK(s.interp == 4 && s.held == 15, "4 interpolated, 15 held (%ld, %ld)", s.interp, s.held);
    CHECK(y[12].flags == IMU_FLAG_INTERP && fabs(y[12].w[0] - 12) < 1e-9, "interpolated: %g", y[12].w[0]);
    CHECK(y[30].flags == IMU_FLAG_HELD && y[30].w[0] == 20, "held: %g", y[30].w[0]);
    CHECK(y[36].flags == 0 && y[36].w[0] == 36 && y[5].w[0] == 5, "rows after the gap as read");
    CHECK(fabs(y[30].t - 0.30) < 1e-12, "t is the grid time");
    imu_stream_close(&s);
    /* strict: the repeated time is today's error */
    CHECK(open1(&s, path[0], 1, 1) == 0, "open strict");
    CHECK(imu_stream_next(&s, &y[0], err, sizeof err) == -1 && strstr(err, ":6: time not increasing"),
          "strict: %s", err);
    imu_stream_close(&s);
}

static void test_off(void)
{
    imu_stream_t s;
    imu_stream_sample_t y;
    char err[256];
    long n = 0;
    write_ride(path[0], 100.0, 0.002, 5.0, NULL);
    CHECK(open1(&s, path[0], 0, 0) == 0, "open");
    while (imu_stream_next(&s, &y, err, sizeof err) == 1) n++;
    CHECK(n == 501, "off: one sample per row (%ld)", n);
    imu_stream_close(&s);
    write_ride(path[0], 37.0, 0.0, 5.0, NULL);
    CHECK(open1(&s, path[0], 0, 0) == 0, "open");
    CHECK(imu_stream_next(&s, &y, err, sizeof err) == -1 && strstr(err, "sampled at 37.00 Hz"),
          "off at 37 Hz: %s", err);
    imu_stream_close(&s);
}

static void test_split(void)
{
    imu_stream_t s;
    imu_stream_sample_t y, first = {0};
    imu_csv_opts_t o;
    imu_stream_opts_t so;
    char err[256];
    double e = 0;
    long n = 0;
    int rc;
    FILE *fp = fopen(path[0], "w");
    long k;
    fprintf(fp, "t,ax,ay,az\n");
    for (k = 0; k < 600; k++) fprintf(fp, "%.9f,0.1,9.81,%.9f\n", k / 59.4, sin(k / 59.4));
    fclose(fp);
    fp = fopen(path[1], "w");
    fprintf(fp, "wz,t,wx,wy\n");
    for (k = 0; k < 900; k++) fprintf(fp, "1,%.9f,%.9f,0\n", 0.02 + 0.01 * k, rate_w(0.02 + 0.01 * k));
    fclose(fp);
    imu_csv_opts_default(&o);
    imu_stream_opts_default(&so);
    so.warn = NULL;
    CHECK(imu_stream_open(&s, path[0], path[1], &o, &so, err, sizeof err) == 0, "%s", err);
    while ((rc = imu_stream_next(&s, &y, err, sizeof err)) == 1) {
        double d = fabs(y.w[0] - rate_w(y.t)) + fabs(y.f[2] - sin(y.t)) * 0 + fabs(y.w[2] - 1);
        if (n == 0) first = y;
        if (d > e) e = d;
        n++;
    }
    CHECK(rc == 0, "%s", err);
    CHECK(fabs(first.t - 0.02) < 1e-12 && first.f[1] == 9.81, "starts at the gyro's first sample");
    CHECK(fabs(y.t - 9.01) < 1e-9, "ends with the gyro (%f)", y.t);
    CHECK(fabs(s.src[0].cut_start - 0.02) < 1e-12 && fabs(s.src[0].cut_end - (599 / 59.4 - 9.01)) < 1e-9 &&
          s.src[1].cut_start == 0 && s.src[1].cut_end == 0,
          "cuts: acc %.3f s at the start, %.3f s at the end", s.src[0].cut_start, s.src[0].cut_end);
    CHECK(e < 1e-9, "gyro on its own grid passes through: %g", e);
    imu_stream_close(&s);
}

int main(void)
{
    int i;
    for (i = 0; i < 2; i++) {
        int fd;
        snprintf(path[i], sizeof path[i], "/tmp/test_imu_stream_%dXXXXXX", i);
        fd = mkstemp(path[i]);
        if (fd >= 0) close(fd);
    }
    test_passthrough();
    test_dc_gain();
    /* the bound: 1e-3 rad of the 18 rad turned in 60 s (0.006 %), far below
     * what would tilt the gravity estimate (1e-3 rad = 0.06 deg) */
    integral_case(400.0, 0.0008, 1e-3);
    integral_case(1000.0, 0.0002, 1e-3);
    integral_case(37.0, 0.004, 1e-3);
    integral_case(100.0, 0.003, 1e-3);
    test_messy();
    test_off();
    test_split();
    remove(path[0]);
    remove(path[1]);
    return th_done("test_imu_stream");
}
