/*
 * libsvcvv's C API (host_sim/lib/svcvv.h; docs/interfaces.md section 7)
 * on a synthetic ride: a head rolling +-20 deg at 0.2 Hz for 20 s, and a
 * 64 x 48 camera at 10 fps seeing one straight edge that turns with it.
 * tests/test_svcvv.sh compares the library with msisim on recordings; this
 * program checks what msisim cannot show:
 *  - visual verticals given directly (svcvv_theta_vv) with the values the
 *    predictor alone (svcvv_vvp) gives for the same frames reproduce the
 *    run with the frames, every column, both engines;
 *  - a streaming run with camera on, its frames arriving later, equals the
 *    batch run;
 *  - every bad argument fails with its message and no effect (the same
 *    run then gives the clean result); a bad input ends the run, and every
 *    later call says so; NULL handles fail cleanly.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../host_sim/lib/svcvv.h"
#include "harness.h"

#define N 2000   /* IMU samples, 100 Hz */
#define NF 200   /* frames, 10 fps */
#define W 64
#define H 48

static double t[N], f[3 * N], w[3 * N], ft[NF];
static unsigned char frames[NF][H][W];

static double roll(double tt) { return 20.0 * M_PI / 180.0 * sin(2 * M_PI * 0.2 * tt); }

static void make_ride(void)
{
    int i, x, y;
    for (i = 0; i < N; i++) {
        double p = roll(t[i] = 0.01 * i);
        f[3 * i] = -9.81 * sin(p);
        f[3 * i + 1] = 9.81 * cos(p);
        f[3 * i + 2] = 0.0;
        w[3 * i] = w[3 * i + 1] = 0.0;
        w[3 * i + 2] = 20.0 * M_PI / 180.0 * 2 * M_PI * 0.2 * cos(2 * M_PI * 0.2 * t[i]);
    }
    for (i = 0; i < NF; i++) { /* a soft edge through the centre, turning with the roll */
        double a = roll(ft[i] = 0.1 * i + 0.005);
        for (y = 0; y < H; y++) {
            for (x = 0; x < W; x++) {
                double d = (x - W / 2.0) * cos(a) + (y - H / 2.0) * sin(a);
                frames[i][y][x] = (unsigned char)lround(128.0 + 80.0 * tanh(d / 3.0));
            }
        }
    }
}

static svcvv_t *new_run(const char *engine)
{
    svcvv_t *s = svcvv_new();
    CHECK(s != NULL, "svcvv_new");
    CHECK(svcvv_set(s, "engine", engine) == 0, "engine %s: %s", engine, svcvv_error(s));
    return s;
}

/* The rows of s equal those of r in every column (NaN equals NaN). */
static void same_rows(const svcvv_t *a, const svcvv_t *b, const char *what)
{
    size_t i, n = svcvv_nrows(a), bad = 0;
    const double *x = svcvv_rows(a), *y = svcvv_rows(b);
    CHECK(n == svcvv_nrows(b) && n > 0, "%s: %zu vs %zu rows", what, n, svcvv_nrows(b));
    for (i = 0; n == svcvv_nrows(b) && i < n * SVCVV_NCOLS; i++) {
        if (!(x[i] == y[i] || (isnan(x[i]) && isnan(y[i])))) {
            if (bad++ == 0) {
                fprintf(stderr, "%s: row %zu column %s: %.17g vs %.17g\n", what,
                        i / SVCVV_NCOLS, svcvv_column((int)(i % SVCVV_NCOLS)), x[i], y[i]);
            }
        }
    }
    CHECK(bad == 0, "%s: %zu values differ", what, bad);
}

static int has(const svcvv_t *s, const char *part)
{
    return strstr(svcvv_error(s), part) != NULL;
}

static void test_basics(void)
{
    int i;
    CHECK(svcvv_api_version() == SVCVV_API_VERSION, "api version");
    CHECK(!strcmp(svcvv_column(0), "t") && !strcmp(svcvv_column(4), "msi_svcvv") &&
          !strcmp(svcvv_column(SVCVV_NCOLS - 1), "imu_flags"), "column names");
    CHECK(svcvv_column(SVCVV_NCOLS) == NULL && svcvv_column(-1) == NULL, "column past the end");
    for (i = 0; svcvv_option(i); i++) {
        svcvv_t *s = svcvv_new();
        /* every listed option is known: a bad value is refused by name */
        CHECK(svcvv_set(s, svcvv_option(i), "nonsense") == -1 && has(s, svcvv_option(i)) &&
              !has(s, "unknown"), "option %s: %s", svcvv_option(i), svcvv_error(s));
        svcvv_free(s);
    }
    CHECK(i >= 13, "%d options", i);
    CHECK(svcvv_run(NULL) == -1 && svcvv_set(NULL, "engine", "fixed") == -1 &&
          svcvv_nrows(NULL) == 0 && svcvv_rows(NULL) == NULL && svcvv_error(NULL) != NULL,
          "NULL run");
    svcvv_free(NULL);
}

/* The run with the frames equals the run with the predictor's own
 * visual verticals of those frames. */
static void test_theta_equivalence(const char *engine)
{
    svcvv_t *a = new_run(engine), *v = new_run(engine), *b = new_run(engine);
    double th[NF], out[SVCVV_VVP_NOUT];
    int i, edges = 1;
    CHECK(svcvv_imu(a, N, t, f, w) == 0, "imu: %s", svcvv_error(a));
    CHECK(svcvv_frames(a, NF, ft, &frames[0][0][0], W, H) == 0, "frames: %s", svcvv_error(a));
    CHECK(svcvv_run(a) == 0, "run with frames: %s", svcvv_error(a));
    for (i = 0; i < NF; i++) {
        CHECK(svcvv_vvp(v, &frames[i][0][0], W, H, W, out) == 0, "vvp: %s", svcvv_error(v));
        th[i] = out[0];
        edges &= out[2] == 0.0;
    }
    CHECK(edges, "%s: every synthetic frame has edges", engine);
    /* the predictor follows the edge: its normal (cos a, sin a) in image
     * coordinates (rows down) is (cos a, -sin a) in the head frame, so the
     * edge's direction, the visual vertical, is at 90 - a deg (within the
     * lag of the predictor's smoothing) */
    CHECK_NEAR(th[NF - 1], 90.0 - roll(ft[NF - 1]) * 180.0 / M_PI, 3.0, "vvp theta of the last frame");
    CHECK(svcvv_imu(b, N, t, f, w) == 0, "imu: %s", svcvv_error(b));
    CHECK(svcvv_theta_vv(b, NF, ft, th) == 0, "theta_vv: %s", svcvv_error(b));
    CHECK(svcvv_run(b) == 0, "run with theta_vv: %s", svcvv_error(b));
    same_rows(a, b, engine);
    svcvv_free(a);
    svcvv_free(v);
    svcvv_free(b);
}

/* A live camera that starts later (camera on) gives the batch rows. */
static void test_streaming(const char *engine)
{
    svcvv_t *a = new_run(engine), *s = new_run(engine), *late = new_run(engine);
    double row[SVCVV_NCOLS];
    const double *ra;
    size_t bad = 0;
    int i, j, k = 0;
    CHECK(svcvv_imu(a, N, t, f, w) == 0 && svcvv_frames(a, NF, ft, &frames[0][0][0], W, H) == 0 &&
          svcvv_run(a) == 0, "batch: %s", svcvv_error(a));
    ra = svcvv_rows(a);
    CHECK(svcvv_set(s, "camera", "on") == 0, "camera on");
    for (i = 0; i < N; i++) {
        while (k < NF && ft[k] <= t[i]) {
            CHECK(svcvv_frame(s, ft[k], &frames[k][0][0], W, H, W) == 0, "frame: %s", svcvv_error(s));
            k++;
        }
        CHECK(svcvv_step(s, t[i], f + 3 * i, w + 3 * i, row) == 0, "step: %s", svcvv_error(s));
        for (j = 0; j < SVCVV_NCOLS; j++) {
            double x = ra[i * SVCVV_NCOLS + j];
            bad += !(x == row[j] || (isnan(x) && isnan(row[j])));
        }
    }
    CHECK(bad == 0, "%s streaming: %zu values differ from the batch run", engine, bad);
    CHECK(svcvv_nrows(s) == 0, "streaming keeps no rows");
    /* camera auto: a frame after the first step has nowhere to go */
    CHECK(svcvv_step(late, t[0], f, w, row) == 0, "late: %s", svcvv_error(late));
    CHECK(svcvv_frame(late, ft[0], &frames[0][0][0], W, H, W) == -1 && has(late, "camera on"),
          "late frame: %s", svcvv_error(late));
    CHECK(svcvv_step(late, t[1], f + 3, w + 3, row) == 0, "late step after the refusal: %s",
          svcvv_error(late));
    svcvv_free(a);
    svcvv_free(s);
    svcvv_free(late);
}

static void test_errors(void)
{
    svcvv_t *clean = new_run("fixed"), *s = new_run("fixed"), *z = new_run("double");
    double bt[3] = {0.0, 0.01, 0.005}, nanf[9] = {0, 9.81, 0, 0, NAN, 0, 0, 9.81, 0}, row[SVCVV_NCOLS];
    double zf[3] = {0.0, 0.1, 0.0};
    CHECK(svcvv_imu(clean, N, t, f, w) == 0 && svcvv_frames(clean, NF, ft, &frames[0][0][0], W, H) == 0 &&
          svcvv_run(clean) == 0, "clean run: %s", svcvv_error(clean));

    CHECK(svcvv_set(s, "enigne", "fixed") == -1 && has(s, "unknown option 'enigne'") &&
          has(s, "engine"), "unknown option: %s", svcvv_error(s));
    CHECK(svcvv_set(s, "hill-n", "7") == -1 && has(s, "hill-n: '7' is not an integer 1..4"),
          "bad value: %s", svcvv_error(s));
    CHECK(svcvv_set(s, "cf-gain", "nan") == -1 && has(s, "cf-gain"), "NaN gain: %s", svcvv_error(s));
    CHECK(svcvv_imu(s, 3, t, nanf, w) == -1 && has(s, "not a finite number"), "NaN: %s", svcvv_error(s));
    CHECK(svcvv_imu(s, 3, bt, f, w) == -1 && has(s, "times must increase"), "backwards: %s",
          svcvv_error(s));
    CHECK(svcvv_imu(s, 3, NULL, f, w) == -1 && has(s, "NULL"), "NULL array");
    {
        double big[3] = {0.0, 2000.0, 0.0}, fast[3] = {0.0, 0.0, 300.0}, far = 8 * 86400.0;
        CHECK(svcvv_imu(s, 1, t, big, w) == -1 && has(s, "beyond the model's input range"),
              "|f| > 1024: %s", svcvv_error(s));
        CHECK(svcvv_imu(s, 1, t, f, fast) == -1 && has(s, "beyond the model's input range"),
              "|w| > 256: %s", svcvv_error(s));
        CHECK(svcvv_step(z, 0.0, big, w, row) == -1 && has(z, "input range") && !svcvv_ended(z),
              "step |f| > 1024: %s", svcvv_error(z));
        CHECK(svcvv_imu(clean, 1, &far, f, w) == -1, "imu after the run");
        CHECK(svcvv_ended(s) == 0 && svcvv_ended(NULL) == -1, "refusals do not end a run");
    }
    CHECK(svcvv_imu(s, N / 2, t, f, w) == 0, "first half: %s", svcvv_error(s));
    CHECK(svcvv_imu(s, 1, t, f, w) == -1 && has(s, "times must increase"), "across calls: %s",
          svcvv_error(s));
    CHECK(svcvv_set(s, "engine", "double") == -1 && has(s, "before any input"), "late option: %s",
          svcvv_error(s));
    {
        double far = t[N / 2 - 1] + 7 * 86400.0 + 1.0;
        CHECK(svcvv_imu(s, 1, &far, f, w) == -1 && has(s, "7 days"), "span: %s", svcvv_error(s));
    }
    CHECK(svcvv_imu(s, N - N / 2, t + N / 2, f + 3 * (N / 2), w + 3 * (N / 2)) == 0,
          "second half: %s", svcvv_error(s));
    CHECK(svcvv_frame(s, 0.0, &frames[0][0][0], 6, 5, W) == -1 && has(s, "too small"),
          "tiny frame: %s", svcvv_error(s));
    CHECK(svcvv_frame(s, 0.0, &frames[0][0][0], W, H, W - 1) == -1 && has(s, "stride"),
          "stride: %s", svcvv_error(s));
    CHECK(svcvv_frames(s, NF / 2, ft, &frames[0][0][0], W, H) == 0, "frames: %s", svcvv_error(s));
    CHECK(svcvv_frame(s, ft[NF / 2], &frames[NF / 2][0][0], W / 2, H, W) == -1 &&
          has(s, "the run's frames are 64 x 48"), "other size: %s", svcvv_error(s));
    CHECK(svcvv_frames(s, 2, ft, &frames[0][0][0], W, H) == -1 && has(s, "times must increase"),
          "frames going back: %s", svcvv_error(s));
    CHECK(svcvv_theta_vv(s, 1, ft, ft) == -1 && has(s, "takes frames"), "theta and frames: %s",
          svcvv_error(s));
    CHECK(svcvv_frames(s, NF - NF / 2, ft + NF / 2, &frames[NF / 2][0][0], W, H) == 0,
          "the other frames: %s", svcvv_error(s));
    CHECK(svcvv_step(s, 99.0, f, w, row) == -1 && has(s, "streaming"), "step in batch: %s",
          svcvv_error(s));
    CHECK(svcvv_vvp(s, &frames[0][0][0], W, H, W, row) == -1, "vvp on a model run");
    CHECK(svcvv_run(s) == 0, "run after the refused calls: %s", svcvv_error(s));
    same_rows(clean, s, "after refused calls");
    CHECK(svcvv_run(s) == -1 && has(s, "once"), "second run: %s", svcvv_error(s));
    CHECK(svcvv_imu(s, 1, t, f, w) == -1, "imu after the run");

    /* a head starting upside down, its other components of 1e-200 (found by
     * fuzz_svcvv: the double reference's start quaternion underflowed to
     * NaN): finite rows from both engines, and the same gravity */
    {
        double uf[3] = {-7.4e-200, -22.2, 2.6e-289}, tiny[3] = {2.6e-289, 3.9e-311, 0.0}, r2[2][SVCVV_NCOLS];
        int e2, k2;
        for (e2 = 0; e2 < 2; e2++) {
            svcvv_t *u = new_run(e2 ? "double" : "fixed");
            int fin = 1;
            CHECK(svcvv_step(u, 0.0, uf, tiny, r2[e2]) == 0, "upside down: %s", svcvv_error(u));
            for (k2 = 1; k2 < 5; k2++) {
                CHECK(svcvv_step(u, 0.01 * k2, tiny, tiny, r2[e2]) == 0, "tiny f: %s", svcvv_error(u));
                fin &= isfinite(r2[e2][3]) && isfinite(r2[e2][5]) && isfinite(r2[e2][8]);
            }
            CHECK(fin, "%s engine: finite rows after an upside-down start", e2 ? "double" : "fixed");
            svcvv_free(u);
        }
        CHECK_NEAR(r2[0][8], r2[1][8], 1e-3, "upside down: gy fixed vs double");
    }
    /* a first sample with |f| < 1 m/s^2 ends the run */
    CHECK(svcvv_step(z, 0.0, zf, w, row) == -1 && has(z, "|f| < 1 m/s^2"), "no gravity: %s",
          svcvv_error(z));
    CHECK(svcvv_ended(z) == 1, "the run has ended");
    CHECK(svcvv_step(z, 0.01, f, w, row) == -1 && has(z, "ended with an error") &&
          has(z, "|f| < 1 m/s^2"), "after the end: %s", svcvv_error(z));
    svcvv_free(clean);
    svcvv_free(s);
    svcvv_free(z);
}

int main(void)
{
    make_ride();
    test_basics();
    test_theta_equivalence("fixed");
    test_theta_equivalence("double");
    test_streaming("fixed");
    test_streaming("double");
    test_errors();
    return th_done("test_svcvv");
}
