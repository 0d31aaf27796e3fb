/*
 * msisim: replay a recorded IMU ride through both motion-sickness models
 * (6 DoF SVC and 6 DoF SVC-VV) and write one CSV row per sample.
 * Interface: INTERFACES.md section 4; usage: msisim --help; docs/msisim.md.
 *
 * Exit status: 0 success, 1 output could not be written, 2 usage error,
 * 3 bad input (message on stderr naming file and line).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "imu_csv.h"

#define EXIT_WRITE 1
#define EXIT_USAGE 2
#define EXIT_INPUT 3

static void usage(FILE *o)
{
    fputs(
        "usage: msisim --imu FILE.csv [--out FILE.csv|-] [options]\n"
        "\n"
        "Runs the 6 DoF SVC (K_vc=5, K_vvc=0) and the 6 DoF SVC-VV (K_vc=2.5,\n"
        "K_vvc=2.5) models on an IMU recording, one model step (10 ms) per\n"
        "sample, and writes t,theta_vv,theta_g,msi_svc,msi_svcvv,... per sample.\n"
        "Without video the visual vertical holds 90 deg (upright).\n"
        "\n"
        "  --imu FILE           IMU CSV (t,ax,ay,az,wx,wy,wz: s, m/s^2, rad/s)\n"
        "  --out FILE|-         output CSV; '-' = standard output (then the\n"
        "                       summary goes to stderr)\n"
        "  --engine E           fixed (default: the firmware's fixed-point core)\n"
        "                       or double (the double-precision reference)\n"
        "  --gravity G          cf (default: quaternion complementary filter)\n"
        "                       or gyro-only (dg/dt = -w x g, renormalised)\n"
        "  --hill-n N           Hill exponent 1..4 (default 2; the paper prints 1)\n"
        "  --cf-gain A          tilt-error fraction corrected per 10 ms step,\n"
        "                       0..1 (default 0.01, about a 1 s time constant)\n"
        "IMU import (for other loggers' files):\n"
        "  --imu-col KEY=NAME   header name for KEY in t,ax,ay,az,wx,wy,wz\n"
        "  --time-unit U        s (default), ms, us\n"
        "  --acc-unit U         mps2 (default), g\n"
        "  --gyro-unit U        rads (default), dps\n"
        "  --axis-remap MAP     head axes from raw axes, e.g. x=x,y=z,z=-y\n"
        "  -h, --help           this text\n"
        "\n"
        "Exit status: 0 ok, 1 write error, 2 usage error, 3 bad input.\n",
        o);
}

static int usage_error(const char *fmt, const char *arg)
{
    fputs("msisim: ", stderr);
    fprintf(stderr, fmt, arg);
    fputs("\n(try msisim --help)\n", stderr);
    return EXIT_USAGE;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return errno == 0 && end != s && *end == '\0' && isfinite(*v);
}

typedef struct {
    const char *imu, *out;
    engine_kind_t engine;
    engine_opts_t eo;
    imu_csv_opts_t io;
} args_t;

static int parse_args(int argc, char **argv, args_t *a)
{
    static const char *const imu_opts[] = {"imu-col", "time-unit", "acc-unit",
                                           "gyro-unit", "axis-remap"};
    int i;
    size_t k;
    memset(a, 0, sizeof *a);
    a->engine = ENGINE_FIXED;
    engine_opts_default(&a->eo);
    imu_csv_opts_default(&a->io);
    for (i = 1; i < argc; i++) {
        const char *o = argv[i], *v;
        char err[256];
        double d;
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            usage(stdout);
            exit(0);
        }
        if (strncmp(o, "--", 2) != 0) {
            return usage_error("unexpected argument '%s'", o);
        }
        if (i + 1 >= argc) {
            return usage_error("%s needs a value", o);
        }
        v = argv[++i];
        if (!strcmp(o, "--imu")) {
            a->imu = v;
        } else if (!strcmp(o, "--out")) {
            a->out = v;
        } else if (!strcmp(o, "--engine")) {
            if (!strcmp(v, "fixed")) {
                a->engine = ENGINE_FIXED;
            } else if (!strcmp(v, "double")) {
                a->engine = ENGINE_DOUBLE;
            } else {
                return usage_error("--engine: '%s' is not fixed or double", v);
            }
        } else if (!strcmp(o, "--gravity")) {
            if (!strcmp(v, "cf")) {
                a->eo.gravity = SVC_GRAVITY_CF;
            } else if (!strcmp(v, "gyro-only")) {
                a->eo.gravity = SVC_GRAVITY_GYRO_ONLY;
            } else {
                return usage_error("--gravity: '%s' is not cf or gyro-only", v);
            }
        } else if (!strcmp(o, "--hill-n")) {
            if (!parse_double(v, &d) || d != floor(d) || d < 1 || d > 4) {
                return usage_error("--hill-n: '%s' is not an integer 1..4", v);
            }
            a->eo.hill_n = (int)d;
        } else if (!strcmp(o, "--cf-gain")) {
            if (!parse_double(v, &d) || d < 0 || d > 1) {
                return usage_error("--cf-gain: '%s' is not a number in [0, 1]", v);
            }
            a->eo.cf_alpha = d;
        } else {
            for (k = 0; k < sizeof imu_opts / sizeof imu_opts[0]; k++) {
                if (!strcmp(o + 2, imu_opts[k])) {
                    break;
                }
            }
            if (k == sizeof imu_opts / sizeof imu_opts[0]) {
                return usage_error("unknown option '%s'", o);
            }
            if (imu_csv_opt(&a->io, o + 2, v, err, sizeof err) != 0) {
                fprintf(stderr, "msisim: %s: %s\n(try msisim --help)\n", o, err);
                return EXIT_USAGE;
            }
        }
    }
    if (!a->imu) {
        return usage_error("%s", "--imu FILE is required");
    }
    return 0;
}

/* Output goes to OUT.partial and is renamed to OUT only once complete, so a
 * failed run never leaves a file that looks finished. */
typedef struct {
    FILE *fp;
    char tmp[4096];
    const char *path; /* NULL: standard output */
} out_t;

static int out_open(out_t *o, const char *path)
{
    memset(o, 0, sizeof *o);
    if (!path || !strcmp(path, "-")) {
        o->fp = stdout;
        return 0;
    }
    if (snprintf(o->tmp, sizeof o->tmp, "%s.partial", path) >= (int)sizeof o->tmp) {
        fprintf(stderr, "msisim: %s: path too long\n", path);
        return -1;
    }
    o->path = path;
    if (!(o->fp = fopen(o->tmp, "w"))) {
        fprintf(stderr, "msisim: %s: %s\n", o->tmp, strerror(errno));
        return -1;
    }
    return 0;
}

static void out_abort(out_t *o)
{
    if (o->path && o->fp) {
        fclose(o->fp);
        remove(o->tmp);
    }
    o->fp = NULL;
}

static int out_finish(out_t *o)
{
    if (fflush(o->fp) != 0 || ferror(o->fp)) {
        fprintf(stderr, "msisim: %s: write error: %s\n", o->path ? o->tmp : "<stdout>",
                strerror(errno));
        out_abort(o);
        return -1;
    }
    if (!o->path) {
        return 0;
    }
    if (fclose(o->fp) != 0 || rename(o->tmp, o->path) != 0) {
        fprintf(stderr, "msisim: %s: %s\n", o->path, strerror(errno));
        o->fp = NULL;
        remove(o->tmp);
        return -1;
    }
    o->fp = NULL;
    return 0;
}

int main(int argc, char **argv)
{
    args_t a;
    imu_csv_t r;
    imu_csv_row_t s;
    engine_t e;
    engine_out_t y;
    out_t out = {0};
    char err[512];
    double t0 = 0, t_prev = 0, max_msi[2] = {0, 0}, last_msi[2] = {0, 0};
    double dt_max = 0;
    long n = 0, gaps = 0, no_tilt = 0;
    const double theta_vv = 90.0;
    int rc, j;
    FILE *summary;

    if ((rc = parse_args(argc, argv, &a)) != 0) {
        return rc;
    }
    if (engine_init(&e, a.engine, &a.eo) != 0) {
        fprintf(stderr, "msisim: model options out of range\n");
        return EXIT_USAGE;
    }
    if (imu_csv_open(&r, a.imu, &a.io, err, sizeof err) != 0) {
        fprintf(stderr, "msisim: %s\n", err);
        return EXIT_INPUT;
    }
    if (a.out && out_open(&out, a.out) != 0) {
        imu_csv_close(&r);
        return EXIT_WRITE;
    }
    if (out.fp) {
        fputs("t,theta_vv,theta_g,msi_svc,msi_svcvv,dv_svc,dv_svcvv,gx,gy,gz,flags\n",
              out.fp);
    }
    while ((rc = imu_csv_next(&r, &s, err, sizeof err)) == 1) {
        if (n == 0) {
            if (engine_start(&e, s.f, theta_vv) != 0) {
                fprintf(stderr,
                        "msisim: %s: first sample has |f| = %.3f m/s^2 < 1: no "
                        "initial gravity direction (is the accelerometer unit "
                        "right? see --acc-unit)\n",
                        a.imu, sqrt(s.f[0] * s.f[0] + s.f[1] * s.f[1] + s.f[2] * s.f[2]));
                rc = -2;
                break;
            }
            t0 = s.t;
        } else {
            double dt = s.t - t_prev;
            if (dt > dt_max) dt_max = dt;
            if (dt > 0.015) gaps++;
        }
        t_prev = s.t;
        engine_step(&e, s.f, s.w, theta_vv, &y);
        for (j = 0; j < 2; j++) {
            if (y.msi[j] > max_msi[j]) max_msi[j] = y.msi[j];
            last_msi[j] = y.msi[j];
        }
        if (y.flags & SVC_FLAG_NO_TILT) no_tilt++;
        if (out.fp) {
            fprintf(out.fp, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%u\n",
                    s.t, theta_vv, y.theta_g, y.msi[0], y.msi[1], y.dv_norm[0],
                    y.dv_norm[1], y.g[0], y.g[1], y.g[2], y.flags);
        }
        n++;
    }
    imu_csv_close(&r);
    if (rc < 0) {
        if (rc == -1) {
            fprintf(stderr, "msisim: %s\n", err);
        }
        out_abort(&out);
        return EXIT_INPUT;
    }
    if (n == 0) {
        fprintf(stderr, "msisim: %s: no samples after the header\n", a.imu);
        out_abort(&out);
        return EXIT_INPUT;
    }
    if (out.fp && out_finish(&out) != 0) {
        return EXIT_WRITE;
    }
    summary = (out.fp == stdout || (a.out && !strcmp(a.out, "-"))) ? stderr : stdout;
    {
        double dur = t_prev - t0, rate = n > 1 ? (double)(n - 1) / dur : 0;
        fprintf(summary, "msisim: %ld samples, %.2f s, %.2f Hz mean, engine %s, gravity %s, hill-n %d\n",
                n, dur, rate, a.engine == ENGINE_FIXED ? "fixed" : "double",
                a.eo.gravity == SVC_GRAVITY_CF ? "cf" : "gyro-only", a.eo.hill_n);
        fprintf(summary, "  model     MSI final   MSI max\n");
        fprintf(summary, "  SVC     %9.3f %% %9.3f %%\n", last_msi[0], max_msi[0]);
        fprintf(summary, "  SVC-VV  %9.3f %% %9.3f %%\n", last_msi[1], max_msi[1]);
        if (n > 1 && (rate < 95.0 || rate > 105.0)) {
            fprintf(stderr, "msisim: warning: %s is sampled at %.2f Hz; the model takes "
                    "one 10 ms step per sample, so its time axis is scaled by %.3f\n",
                    a.imu, rate, 100.0 / rate);
        }
        if (gaps) {
            fprintf(stderr, "msisim: warning: %ld gaps longer than 15 ms between samples "
                    "(largest %.3f s); each still counts as one 10 ms step\n", gaps, dt_max);
        }
        if (no_tilt) {
            fprintf(stderr, "msisim: warning: %ld samples with |f| < 1 m/s^2: gravity "
                    "tilt correction skipped there\n", no_tilt);
        }
        if (engine_saturations(&e)) {
            fprintf(stderr, "msisim: warning: %u fixed-point saturation events "
                    "(inputs beyond the Q formats of docs/model.md)\n",
                    engine_saturations(&e));
        }
    }
    return 0;
}
