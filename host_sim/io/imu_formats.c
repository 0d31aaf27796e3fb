/* Logger format presets; see imu_formats.h and docs/msisim.md. */
#include "imu_formats.h"
#include "errmsg.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#define G0 9.80665
#define DEG2RAD (3.14159265358979323846 / 180.0)

static const char *const names[] = {"csv", "xio", "euroc", "sensorlogger", "phyphox"};
#define NFMT ((int)(sizeof names / sizeof names[0]))

int imu_format_parse(const char *name, imu_format_t *f, char *err, size_t errlen)
{
    int i;

    for (i = 0; name != NULL && i < NFMT; i++) {
        if (strcmp(name, names[i]) == 0) {
            *f = (imu_format_t)i;
            return 0;
        }
    }
    errmsg_set(err, errlen, "unknown format \"%s\" (want csv, xio, euroc, "
               "sensorlogger, phyphox)", name != NULL ? name : "");
    return -1;
}

const char *imu_format_name(imu_format_t f)
{
    return (int)f >= 0 && (int)f < NFMT ? names[f] : "?";
}

int imu_format_is_folder(imu_format_t f)
{
    return f == IMU_FMT_SENSORLOGGER || f == IMU_FMT_PHYPHOX;
}

static void set_cols(imu_csv_opts_t *o, const char *const c[IMU_CSV_NCOL])
{
    int k;
    for (k = 0; k < IMU_CSV_NCOL; k++) {
        o->col[k] = c[k];
    }
}

int imu_format_apply(imu_format_t f, imu_csv_opts_t *o, char *err, size_t errlen)
{
    static const char *const xio[IMU_CSV_NCOL] = {
        "Time (s)", "Accelerometer X (g)", "Accelerometer Y (g)",
        "Accelerometer Z (g)", "Gyroscope X (deg/s)", "Gyroscope Y (deg/s)",
        "Gyroscope Z (deg/s)"};
    /* the '#' of "#timestamp [ns]" is the comment mark, removed */
    static const char *const euroc[IMU_CSV_NCOL] = {
        "timestamp [ns]", "a_RS_S_x [m s^-2]", "a_RS_S_y [m s^-2]",
        "a_RS_S_z [m s^-2]", "w_RS_S_x [rad s^-1]", "w_RS_S_y [rad s^-1]",
        "w_RS_S_z [rad s^-1]"};
    static const char *const euroc_txt[IMU_CSV_NCOL] = {
        "timestamp[ns]", "a.x", "a.y", "a.z", "w.x", "w.y", "w.z"};
    int k;

    switch (f) {
    case IMU_FMT_CSV:
        return 0;
    case IMU_FMT_XIO:
        set_cols(o, xio);
        o->acc_scale = G0;
        o->gyro_scale = DEG2RAD;
        o->remap_src[0] = 0; o->remap_sign[0] = 1;  /* x = x */
        o->remap_src[1] = 2; o->remap_sign[1] = 1;  /* y = z */
        o->remap_src[2] = 1; o->remap_sign[2] = -1; /* z = -y */
        return 0;
    case IMU_FMT_EUROC:
        set_cols(o, euroc);
        for (k = 0; k < IMU_CSV_NCOL; k++) {
            o->col_alt[k] = euroc_txt[k];
        }
        o->sep = IMU_CSV_SEP_AUTO;
        o->comments = 1;
        o->time_ns = 1;
        o->time_scale = 1e-9;
        o->check_step = 1;
        o->acc_scale = 1.0;
        o->gyro_scale = 1.0;
        return 0;
    default:
        break;
    }
    errmsg_set(err, errlen, "%s is a folder format: its accelerometer and "
               "gyroscope are separate files (imu_format_find_files)",
               imu_format_name(f));
    return -1;
}

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static int is_file(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* dir/name into buf; 0, or -1 when it does not fit. */
static int join(char *buf, size_t n, const char *dir, const char *name)
{
    size_t l = strlen(dir);
    int w = snprintf(buf, n, "%s%s%s", dir, l > 0 && dir[l - 1] == '/' ? "" : "/", name);
    return w >= 0 && (size_t)w < n ? 0 : -1;
}

/* One header + first row of a small CSV (Sensor Logger's Metadata.csv):
 * the value under column `key` into val (quotes and blanks removed).
 * Returns 1 found, 0 not. */
static int meta_value(const char *path, const char *key, char *val, size_t n)
{
    char hdr[2048], row[2048];
    char *hp, *rp;
    FILE *fp = fopen(path, "r");
    int found = 0;

    if (fp == NULL) {
        return 0;
    }
    if (fgets(hdr, sizeof hdr, fp) == NULL || fgets(row, sizeof row, fp) == NULL) {
        fclose(fp);
        return 0;
    }
    fclose(fp);
    hp = hdr;
    rp = row;
    while (hp != NULL && rp != NULL) {
        char *he = strchr(hp, ','), *re = strchr(rp, ',');
        char *b, *e;
        if (he != NULL) {
            *he = '\0';
        }
        if (re != NULL) {
            *re = '\0';
        }
        /* trim blanks, quotes, CR, LF and a byte order mark */
        for (b = hp; *b == ' ' || *b == '"' || (unsigned char)*b >= 0xEF; b++) {
        }
        for (e = b + strlen(b); e > b && strchr(" \"\r\n", e[-1]) != NULL; e--) {
        }
        *e = '\0';
        if (strcmp(b, key) == 0) {
            for (b = rp; *b == ' ' || *b == '"'; b++) {
            }
            for (e = b + strlen(b); e > b && strchr(" \"\r\n", e[-1]) != NULL; e--) {
            }
            *e = '\0';
            snprintf(val, n, "%s", b);
            found = 1;
            break;
        }
        hp = he != NULL ? he + 1 : NULL;
        rp = re != NULL ? re + 1 : NULL;
    }
    return found;
}

#define ABSENT_GYRO (1u << 4 | 1u << 5 | 1u << 6)
#define ABSENT_ACC (1u << 1 | 1u << 2 | 1u << 3)

int imu_format_find_files(imu_format_t f, const char *dir, imu_format_files_t *out,
                          char *err, size_t errlen)
{
    static const char *const sl[IMU_CSV_NCOL] = {"time", "x", "y", "z", "x", "y", "z"};
    static const char *const ph[IMU_CSV_NCOL] = {
        "Time (s)", "Acceleration x (m/s^2)", "Acceleration y (m/s^2)",
        "Acceleration z (m/s^2)", "Gyroscope x (rad/s)", "Gyroscope y (rad/s)",
        "Gyroscope z (rad/s)"};
    const char *acc_name, *gyro_name = "Gyroscope.csv";
    const char *what = f == IMU_FMT_SENSORLOGGER ? "Sensor Logger folder export"
                                                 : "phyphox folder export";
    imu_csv_opts_t o;
    int guessed = 0; /* Sensor Logger platform guessed from the files */

    if (!imu_format_is_folder(f)) {
        errmsg_set(err, errlen, "%s is not a folder format", imu_format_name(f));
        return -1;
    }
    if (!is_dir(dir)) {
        errmsg_set(err, errlen, "%s: not a folder (--imu-format %s reads the "
                   "folder of a %s; unzip it first)", dir, imu_format_name(f), what);
        return -1;
    }
    imu_csv_opts_default(&o);
    o.check_step = 1;
    out->note = "";
    if (f == IMU_FMT_SENSORLOGGER) {
        char meta[IMU_FMT_PATH_MAX], plat[32] = "", stdz[32] = "";
        int have_meta = join(meta, sizeof meta, dir, "Metadata.csv") == 0 &&
                        meta_value(meta, "platform", plat, sizeof plat);
        if (have_meta) {
            meta_value(meta, "standardisation", stdz, sizeof stdz);
        }
        set_cols(&o, sl);
        o.time_ns = 1;
        o.time_scale = 1e-9;
        if (join(out->acc_path, sizeof out->acc_path, dir, "TotalAcceleration.csv") != 0) {
            goto too_long;
        }
        if (have_meta ? strcmp(plat, "ios") != 0 : is_file(out->acc_path)) {
            acc_name = "TotalAcceleration.csv";
            out->note = have_meta ? "Android (Metadata.csv platform): "
                                    "TotalAcceleration.csv, m/s^2"
                                  : "Android (TotalAcceleration.csv present), m/s^2";
        } else {
            acc_name = "AccelerometerUncalibrated.csv";
            if (have_meta && strcmp(stdz, "true") == 0) {
                out->note = "iOS, standardised units and frames (Metadata.csv): "
                            "AccelerometerUncalibrated.csv, m/s^2";
            } else {
                guessed = !have_meta;
                /* iOS default: g, and the opposite sign to Android */
                o.acc_scale = -G0;
                out->note = have_meta ? "iOS (Metadata.csv platform): "
                                        "AccelerometerUncalibrated.csv, -g"
                                      : "iOS assumed (no TotalAcceleration.csv, no "
                                        "Metadata.csv): AccelerometerUncalibrated.csv, -g";
            }
        }
    } else {
        set_cols(&o, ph);
        acc_name = "Accelerometer.csv";
    }
    if (join(out->acc_path, sizeof out->acc_path, dir, acc_name) != 0 ||
        join(out->gyro_path, sizeof out->gyro_path, dir, gyro_name) != 0) {
        goto too_long;
    }
    if (!is_file(out->acc_path)) {
        if (guessed) {
            errmsg_set(err, errlen, "%s: no TotalAcceleration.csv or "
                       "AccelerometerUncalibrated.csv (%s; enable the raw "
                       "accelerometer in the app: Accelerometer.csv has gravity "
                       "removed and is not specific force)", dir, what);
        } else {
            errmsg_set(err, errlen, "%s: no %s (%s)", dir, acc_name, what);
        }
        return -1;
    }
    if (!is_file(out->gyro_path)) {
        errmsg_set(err, errlen, "%s: no %s (%s)", dir, gyro_name, what);
        return -1;
    }
    out->acc_opts = o;
    out->acc_opts.cols_absent = ABSENT_GYRO;
    out->gyro_opts = o;
    out->gyro_opts.cols_absent = ABSENT_ACC;
    out->gyro_opts.acc_scale = 1.0;
    return 0;
too_long:
    errmsg_set(err, errlen, "%s: path too long", dir);
    return -1;
}
