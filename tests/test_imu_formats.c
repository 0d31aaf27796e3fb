/*
 * Tests for host_sim/io/imu_formats and the parsing the presets need in
 * imu_csv: each preset on its committed sample (tests/data; the x-io slice
 * is a licensed recording, the others are self-written in the documented
 * formats by tests/data/gen_format_samples.py, see tests/data/<name>.README.md),
 * integer-ns precision, '#' comments and blank separation, the folder
 * lookup and its errors, time-unit mismatches.
 * Usage: test_imu_formats [DATA_DIR]   (default "tests/data")
 */
#include "harness.h"
#include "../host_sim/io/imu_formats.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define G0 9.80665
#define HDR_NS "t,ax,ay,az,wx,wy,wz\n"

static char tmpdir[] = "/tmp/imufmtXXXXXX";

typedef struct {
    int status, at_open, n;
    imu_csv_row_t first, last;
    long long t0;
    int have_t0;
    char err[512];
} run_t;

static void run_path(run_t *o, const char *path, const imu_csv_opts_t *opts)
{
    imu_csv_t r;
    imu_csv_row_t row;
    int rc;

    memset(o, 0, sizeof *o);
    if (imu_csv_open(&r, path, opts, o->err, sizeof o->err) != 0) {
        o->status = -1;
        o->at_open = 1;
        return;
    }
    while ((rc = imu_csv_next(&r, &row, o->err, sizeof o->err)) == 1) {
        if (o->n == 0) {
            o->first = row;
        }
        o->last = row;
        o->n++;
    }
    o->status = rc;
    o->have_t0 = imu_csv_t0_ns(&r, &o->t0);
    imu_csv_close(&r);
}

static void tmp_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", tmpdir, name);
}

static void run_str(run_t *o, const char *name, const char *text, const imu_csv_opts_t *opts)
{
    char path[256];
    FILE *f;

    tmp_path(path, sizeof path, name);
    f = fopen(path, "wb");
    CHECK(f != NULL, "create %s", path);
    if (f == NULL) {
        memset(o, 0, sizeof *o);
        return;
    }
    fputs(text, f);
    fclose(f);
    run_path(o, path, opts);
    remove(path);
}

static void preset(imu_csv_opts_t *o, imu_format_t f)
{
    char err[256];
    imu_csv_opts_default(o);
    CHECK(imu_format_apply(f, o, err, sizeof err) == 0, "apply %s: %s", imu_format_name(f), err);
}

/* Field by field (memcmp would compare padding too). */
static int same_opts(const imu_csv_opts_t *a, const imu_csv_opts_t *b)
{
    int k, same = a->time_scale == b->time_scale && a->acc_scale == b->acc_scale &&
                  a->gyro_scale == b->gyro_scale && a->sep == b->sep &&
                  a->comments == b->comments && a->time_ns == b->time_ns &&
                  a->check_step == b->check_step && a->cols_absent == b->cols_absent;
    for (k = 0; k < IMU_CSV_NCOL; k++) {
        same = same && a->col[k] == b->col[k] && a->col_alt[k] == b->col_alt[k];
    }
    for (k = 0; k < 3; k++) {
        same = same && a->remap_src[k] == b->remap_src[k] && a->remap_sign[k] == b->remap_sign[k];
    }
    return same;
}

static void test_names(void)
{
    imu_format_t f;
    imu_csv_opts_t o, d;
    char err[256];
    int i;

    for (i = 0; i <= IMU_FMT_PHYPHOX; i++) {
        CHECK(imu_format_parse(imu_format_name((imu_format_t)i), &f, err, sizeof err) == 0 &&
              f == (imu_format_t)i, "round trip %d", i);
    }
    CHECK(imu_format_parse("EuRoC", &f, err, sizeof err) == -1 && strstr(err, "euroc") != NULL,
          "%s", err);
    CHECK(imu_format_is_folder(IMU_FMT_SENSORLOGGER) && imu_format_is_folder(IMU_FMT_PHYPHOX) &&
          !imu_format_is_folder(IMU_FMT_XIO), "folder formats");
    imu_csv_opts_default(&o);
    CHECK(imu_format_apply(IMU_FMT_PHYPHOX, &o, err, sizeof err) == -1 &&
          strstr(err, "folder format") != NULL, "%s", err);
    imu_csv_opts_default(&d);
    preset(&o, IMU_FMT_CSV);
    CHECK(same_opts(&o, &d), "csv preset is the defaults");
}

/* x-io preset = the worked example's seven options. */
static void test_xio(const char *dir)
{
    static const char *const opt[][2] = {
        {"imu-col", "t=Time (s)"}, {"imu-col", "ax=Accelerometer X (g)"},
        {"imu-col", "ay=Accelerometer Y (g)"}, {"imu-col", "az=Accelerometer Z (g)"},
        {"imu-col", "wx=Gyroscope X (deg/s)"}, {"imu-col", "wy=Gyroscope Y (deg/s)"},
        {"imu-col", "wz=Gyroscope Z (deg/s)"}, {"acc-unit", "g"}, {"gyro-unit", "dps"},
        {"axis-remap", "x=x,y=z,z=-y"}};
    imu_csv_opts_t a, b;
    run_t ra, rb;
    char path[512], err[256];
    size_t i;

    snprintf(path, sizeof path, "%s/fusion_sensor_data_slice.csv", dir);
    preset(&a, IMU_FMT_XIO);
    imu_csv_opts_default(&b);
    for (i = 0; i < sizeof opt / sizeof opt[0]; i++) {
        CHECK(imu_csv_opt(&b, opt[i][0], opt[i][1], err, sizeof err) == 0, "%s", err);
    }
    run_path(&ra, path, &a);
    run_path(&rb, path, &b);
    CHECK(ra.status == 0 && ra.n == 6000, "xio: %d rows, %s", ra.n, ra.err);
    CHECK(rb.status == 0 && memcmp(&ra.first, &rb.first, sizeof ra.first) == 0 &&
          memcmp(&ra.last, &rb.last, sizeof ra.last) == 0, "xio preset = the seven options");
    CHECK(ra.first.f[1] > 9.0 && ra.first.f[1] < 10.6, "xio: z up at rest -> head y %g",
          ra.first.f[1]);
}

static void test_euroc(const char *dir)
{
    imu_csv_opts_t o;
    run_t r;
    char path[512];

    preset(&o, IMU_FMT_EUROC);
    snprintf(path, sizeof path, "%s/euroc_imu0_data.csv", dir);
    run_path(&r, path, &o);
    CHECK(r.status == 0 && r.n == 400, "euroc csv: %d rows, %s", r.n, r.err);
    CHECK(r.first.t == 0.0, "euroc: first t %.17g (relative to the first row)", r.first.t);
    CHECK_NEAR(r.last.t, 399 * 0.005, 1e-12, "euroc last t");
    CHECK(r.have_t0 && r.t0 == 1403636579758555392LL, "euroc t0 %lld", r.t0);
    CHECK_NEAR(r.first.f[1], G0, 1e-12, "euroc a_y (acc after gyro in the file)");
    CHECK_NEAR(r.last.w[1], 0.5 * sin(3.14159265358979323846 * 399 * 0.005), 1e-12,
               "euroc w_y, identity remap");

    snprintf(path, sizeof path, "%s/euroc_imu.txt", dir);
    run_path(&r, path, &o);
    CHECK(r.status == 0 && r.n == 150, "euroc txt: %d rows, %s", r.n, r.err);
    CHECK(r.first.t == 0.0, "euroc txt first t %.17g", r.first.t);
    CHECK_NEAR(r.last.t, 1.49, 1e-12, "euroc txt last t");
    CHECK_NEAR(r.first.f[1], G0, 1e-9, "euroc txt a_y");

    /* times in seconds instead of ns: caught */
    run_str(&r, "sec.csv", "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],"
            "w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
            "1403636579.75,0,0,0,0,9.8,0\n1403636579.76,0,0,0,0,9.8,0\n", &o);
    CHECK(r.status == -1 && r.n == 0 && strstr(r.err, "sec.csv:2: field 1 (t) is not an "
          "integer number of nanoseconds") != NULL, "%s", r.err);
    /* integer times stepping by 10 (ms written as ns?): caught by the step check */
    run_str(&r, "ms.txt", "# timestamp[ns] w.x w.y w.z a.x a.y a.z\n"
            "0 0 0 0 0 9.8 0\n10 0 0 0 0 9.8 0\n20 0 0 0 0 9.8 0\n", &o);
    CHECK(r.status == -1 && r.n == 1 && strstr(r.err, "ms.txt:3: time step 1e-08 s") != NULL &&
          strstr(r.err, "time unit") != NULL, "%s", r.err);
}

/* Two rows 1 ns apart at a 1.7e18 ns epoch stay distinct and ordered. */
static void test_ns(void)
{
    imu_csv_opts_t o;
    run_t r;
    char err[256];

    imu_csv_opts_default(&o);
    CHECK(imu_csv_opt(&o, "time-unit", "ns", err, sizeof err) == 0 && o.time_ns, "ns opt");
    run_str(&r, "ns.csv", HDR_NS "1700000000000000000,0,9.8,0,0,0,0\n"
            "1700000000000000001,0,9.8,0,0,0,0\n", &o);
    CHECK(r.status == 0 && r.n == 2, "ns: %d rows %s", r.n, r.err);
    CHECK(r.first.t == 0.0 && r.last.t == 1e-9, "ns: t %.17g, %.17g", r.first.t, r.last.t);
    CHECK(r.t0 == 1700000000000000000LL, "ns t0 %lld", r.t0);
    run_str(&r, "ns2.csv", HDR_NS "1700000000000000001,0,9.8,0,0,0,0\n"
            "1700000000000000001,0,9.8,0,0,0,0\n", &o);
    CHECK(r.status == -1 && strstr(r.err, "ns2.csv:3: time not increasing: "
          "1700000000000000001 after 1700000000000000001") != NULL, "%s", r.err);
    run_str(&r, "ns3.csv", HDR_NS "9223372036854775808,0,9.8,0,0,0,0\n", &o);
    CHECK(r.status == -1 && strstr(r.err, "outside the int64 range") != NULL, "%s", r.err);
    run_str(&r, "ns4.csv", HDR_NS "-5,0,9.8,0,0,0,0\n+5,0,9.8,0,0,0,0\n", &o);
    CHECK(r.status == 0 && r.last.t == 1e-8, "signed ns: %s %.17g", r.err, r.last.t);
    run_str(&r, "ns5.csv", HDR_NS "-9223372036854775808,0,9.8,0,0,0,0\n"
            "9223372036854775807,0,9.8,0,0,0,0\n", &o);
    CHECK(r.status == -1 && r.n == 1 && strstr(r.err, "more than 2^51 ns") != NULL, "%s", r.err);
    run_str(&r, "ns6.csv", HDR_NS "1e9,0,9.8,0,0,0,0\n", &o);
    CHECK(r.status == -1 && strstr(r.err, "not an integer number of nanoseconds") != NULL,
          "%s", r.err);
    CHECK(imu_csv_opt(&o, "time-unit", "s", err, sizeof err) == 0 && !o.time_ns, "s clears ns");
}

static void test_comments_blanks(void)
{
    imu_csv_opts_t o;
    run_t r;

    imu_csv_opts_default(&o);
    o.comments = 1;
    o.sep = IMU_CSV_SEP_AUTO;
    run_str(&r, "c1.txt", "# recorded by hand\n#\n# t ax ay az wx wy wz\n"
            "0 0 9.8 0 0 0 0\n# a comment between rows\n  0.01\t0  9.8 0 0 0 0.5  \n", &o);
    CHECK(r.status == 0 && r.n == 2 && r.last.w[2] == 0.5, "blank sep, comments: %d %s",
          r.n, r.err);
    run_str(&r, "c2.csv", "# note\nt,ax,ay,az,wx,wy,wz\n0,0,9.8,0,0,0,0\n", &o);
    CHECK(r.status == 0 && r.n == 1, "plain header after a comment: %s", r.err);
    run_str(&r, "c3.csv", "# only comments\n# t,ax\n", &o);
    CHECK(r.status == -1 && r.at_open && strstr(r.err, "c3.csv:2: no header line") != NULL,
          "%s", r.err);
    run_str(&r, "c4.csv", "# t ax ay\nx,y\n", &o);
    CHECK(r.status == -1 && strstr(r.err, "c4.csv:2: missing column \"t\"") != NULL &&
          strstr(r.err, "'#' line") != NULL, "%s", r.err);
    run_str(&r, "c5.txt", "t ax ay az wx wy wz\n0 0 9.8 0 0 0\n", &o);
    CHECK(r.status == -1 && strstr(r.err, "c5.txt:2: expected 7 fields, got 6") != NULL,
          "%s", r.err);
    /* without comments a '#' line is data (and bad) as before */
    imu_csv_opts_default(&o);
    run_str(&r, "c6.csv", "t,ax,ay,az,wx,wy,wz\n# no\n", &o);
    CHECK(r.status == -1 && strstr(r.err, "c6.csv:2: expected 7 fields, got 1") != NULL,
          "%s", r.err);
    /* quoted header names */
    o.col[0] = "Time (s)";
    run_str(&r, "q.csv", "\"Time (s)\",ax,ay,az,wx,wy,wz\n0,0,9.8,0,0,0,0\n", &o);
    CHECK(r.status == 0 && r.n == 1, "quoted name: %s", r.err);
}

/* Read a folder format's two files, checking count, start and end. */
/* t_motion: the known motion's time of the last row (t_last + any offset) */
static void check_pair(const imu_format_files_t *ff, int n, double t_last, double t_motion,
                       double fy, const char *what)
{
    run_t a, g;

    run_path(&a, ff->acc_path, &ff->acc_opts);
    run_path(&g, ff->gyro_path, &ff->gyro_opts);
    CHECK(a.status == 0 && a.n == n, "%s acc: %d rows, %s", what, a.n, a.err);
    CHECK(g.status == 0 && g.n == n, "%s gyro: %d rows, %s", what, g.n, g.err);
    CHECK_NEAR(a.last.t, t_last, 1e-9, what);
    CHECK_NEAR(g.last.t, t_last, 1e-9, what);
    CHECK_NEAR(a.first.f[1], fy, 1e-6, what);
    CHECK(a.first.w[1] == 0.0 && g.first.f[1] == 0.0, "%s: absent columns read 0", what);
    CHECK_NEAR(g.last.w[1], 0.5 * sin(3.14159265358979323846 * t_motion), 1e-6, what);
}

static void test_folders(const char *dir)
{
    imu_format_files_t ff;
    char path[512], err[512], sub[256];

    snprintf(path, sizeof path, "%s/sensorlogger_android", dir);
    CHECK(imu_format_find_files(IMU_FMT_SENSORLOGGER, path, &ff, err, sizeof err) == 0,
          "%s", err);
    CHECK(strstr(ff.acc_path, "/TotalAcceleration.csv") != NULL &&
          strstr(ff.gyro_path, "/Gyroscope.csv") != NULL, "%s %s", ff.acc_path, ff.gyro_path);
    check_pair(&ff, 200, 1.99, 1.99, G0, "sensorlogger android");

    snprintf(path, sizeof path, "%s/sensorlogger_ios/", dir);
    CHECK(imu_format_find_files(IMU_FMT_SENSORLOGGER, path, &ff, err, sizeof err) == 0,
          "%s", err);
    CHECK(strstr(ff.acc_path, "ios/AccelerometerUncalibrated.csv") != NULL, "%s", ff.acc_path);
    CHECK(ff.acc_opts.acc_scale == -G0, "ios: g and the opposite sign");
    check_pair(&ff, 200, 1.99, 1.99, G0, "sensorlogger ios");

    snprintf(path, sizeof path, "%s/phyphox", dir);
    CHECK(imu_format_find_files(IMU_FMT_PHYPHOX, path, &ff, err, sizeof err) == 0, "%s", err);
    check_pair(&ff, 200, 2.0023, 2.0023, G0, "phyphox");

    /* errors name the folder and the missing file */
    CHECK(imu_format_find_files(IMU_FMT_PHYPHOX, tmpdir, &ff, err, sizeof err) == -1 &&
          strstr(err, tmpdir) != NULL && strstr(err, "no Accelerometer.csv") != NULL, "%s", err);
    CHECK(imu_format_find_files(IMU_FMT_SENSORLOGGER, tmpdir, &ff, err, sizeof err) == -1 &&
          strstr(err, "no TotalAcceleration.csv or AccelerometerUncalibrated.csv") != NULL,
          "%s", err);
    snprintf(sub, sizeof sub, "%s/TotalAcceleration.csv", tmpdir);
    fclose(fopen(sub, "w"));
    CHECK(imu_format_find_files(IMU_FMT_SENSORLOGGER, tmpdir, &ff, err, sizeof err) == -1 &&
          strstr(err, tmpdir) != NULL && strstr(err, "no Gyroscope.csv") != NULL, "%s", err);
    remove(sub);
    snprintf(sub, sizeof sub, "%s/Accelerometer.csv", tmpdir); /* gravity removed: never used */
    fclose(fopen(sub, "w"));
    CHECK(imu_format_find_files(IMU_FMT_SENSORLOGGER, tmpdir, &ff, err, sizeof err) == -1 &&
          strstr(err, "gravity removed") != NULL, "%s", err);
    remove(sub);
    snprintf(path, sizeof path, "%s/euroc_imu.txt", dir);
    CHECK(imu_format_find_files(IMU_FMT_PHYPHOX, path, &ff, err, sizeof err) == -1 &&
          strstr(err, "not a folder") != NULL, "%s", err);
    CHECK(imu_format_find_files(IMU_FMT_EUROC, dir, &ff, err, sizeof err) == -1, "euroc: one file");
}

static void test_absent_opts(void)
{
    imu_csv_opts_t o;
    run_t r;

    imu_csv_opts_default(&o);
    o.cols_absent = 1u;
    run_str(&r, "abs1.csv", "t,ax,ay,az,wx,wy,wz\n", &o);
    CHECK(r.at_open && strstr(r.err, "invalid options: cols_absent") != NULL, "%s", r.err);
    o.cols_absent = 0x7Eu;
    run_str(&r, "abs2.csv", "t,ax,ay,az,wx,wy,wz\n", &o);
    CHECK(r.at_open && strstr(r.err, "cols_absent") != NULL, "%s", r.err);
    o.cols_absent = 0;
    o.col_alt[1] = "ay";
    run_str(&r, "abs3.csv", "t,ax,ay,az,wx,wy,wz\n", &o);
    CHECK(r.at_open && strstr(r.err, "both use column \"ay\"") != NULL, "%s", r.err);
    o.col_alt[1] = NULL;
    o.sep = 7;
    run_str(&r, "abs4.csv", "t,ax,ay,az,wx,wy,wz\n", &o);
    CHECK(r.at_open && strstr(r.err, "sep must be") != NULL, "%s", r.err);
}

int main(int argc, char **argv)
{
    const char *datadir = argc > 1 ? argv[1] : "tests/data";

    if (mkdtemp(tmpdir) == NULL) {
        perror("mkdtemp");
        CHECK(0, "mkdtemp failed");
        return th_done("test_imu_formats");
    }
    test_names();
    test_xio(datadir);
    test_euroc(datadir);
    test_ns();
    test_comments_blanks();
    test_folders(datadir);
    test_absent_opts();
    CHECK(rmdir(tmpdir) == 0, "rmdir %s: %s", tmpdir, strerror(errno));
    return th_done("test_imu_formats");
}
