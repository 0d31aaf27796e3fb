/*
 * Logger format presets for the IMU importer (host only): what
 * msisim --imu-format NAME sets in imu_csv_opts_t, so nobody has to type
 * seven --imu-col options. Sources and samples: docs/msisim.md "Your
 * recording", tests/data/<name>.README.md.
 *
 * Single-file formats (imu_format_apply fills the options):
 *   csv           the defaults (docs/interfaces.md section 2): no change
 *   xio           x-io Technologies' logger CSV ("Time (s)",
 *                 "Gyroscope X (deg/s)", "Accelerometer X (g)", ...), z up at
 *                 rest: axis remap x=x,y=z,z=-y
 *   euroc         ASL/EuRoC imu0/data.csv ("#timestamp [ns],w_RS_S_x
 *                 [rad s^-1],...,a_RS_S_x [m s^-2],...") or the blank
 *                 separated text variant ("# timestamp[ns] w.x w.y w.z a.x
 *                 a.y a.z"); integer ns times (row t relative to the first
 *                 row), first step checked; axis remap identity (the body
 *                 frame of the sensor is not knowable in general)
 * Folder formats (one file per sensor; imu_format_find_files):
 *   sensorlogger  Sensor Logger app export: Gyroscope.csv (rad/s) and, for
 *                 specific force, TotalAcceleration.csv (Android, m/s^2) or
 *                 AccelerometerUncalibrated.csv (iOS: g and the opposite
 *                 sign unless "Standardise Units & Frames" was on); never
 *                 the gravity-removed Accelerometer.csv
 *   phyphox       phyphox export: Accelerometer.csv ("Acceleration x
 *                 (m/s^2)", with g) and Gyroscope.csv ("Gyroscope x
 *                 (rad/s)"); never "Linear Acceleration.csv"
 * Both phone formats use axis remap identity: the phone upright in
 * portrait with its screen facing backward (phone x right, y up, z out of
 * the screen = head x, y, z).
 *
 * Options given after the preset (--axis-remap, --acc-unit, ...) replace
 * that one setting of the preset.
 */
#ifndef HOST_SIM_IMU_FORMATS_H
#define HOST_SIM_IMU_FORMATS_H

#include <stddef.h>

#include "imu_csv.h"

typedef enum {
    IMU_FMT_CSV = 0,
    IMU_FMT_XIO,
    IMU_FMT_EUROC,
    IMU_FMT_SENSORLOGGER,
    IMU_FMT_PHYPHOX
} imu_format_t;

/* Longest path imu_format_find_files returns, with its NUL. */
#define IMU_FMT_PATH_MAX 1024

/* "csv", "xio", "euroc", "sensorlogger", "phyphox" into *f: 0, or -1 with
 * a message listing the names. */
int imu_format_parse(const char *name, imu_format_t *f, char *err, size_t errlen);

/* The name imu_format_parse accepts for f ("?" for an unknown value). */
const char *imu_format_name(imu_format_t f);

/* 1 for the folder formats (sensorlogger, phyphox), else 0. */
int imu_format_is_folder(imu_format_t f);

/* Set the preset of a single-file format in o (start from
 * imu_csv_opts_default). Returns 0, or -1 with a message for a folder
 * format (use imu_format_find_files) or an unknown f. */
int imu_format_apply(imu_format_t f, imu_csv_opts_t *o, char *err, size_t errlen);

/* The two files of a folder format and how to read each. acc_opts reads
 * t and ax, ay, az only (wx..wz absent), gyro_opts t and wx, wy, wz only;
 * both carry the same time unit and axis remap. Column name strings are
 * static. note: which rule chose the accelerometer file (e.g. "Android
 * (Metadata.csv platform)"), for messages. */
typedef struct {
    char acc_path[IMU_FMT_PATH_MAX];
    char gyro_path[IMU_FMT_PATH_MAX];
    imu_csv_opts_t acc_opts;
    imu_csv_opts_t gyro_opts;
    const char *note;
} imu_format_files_t;

/*
 * Find the accelerometer and gyroscope files of folder format f in dir and
 * fill *out. Returns 0, or -1 with a message naming the folder and the
 * missing file, e.g.
 *   "rec/: no Gyroscope.csv (sensorlogger folder export)"
 *   "rec/: no TotalAcceleration.csv or AccelerometerUncalibrated.csv (...)"
 *   "rec: not a folder (sensorlogger exports one; unzip it first)"
 * Sensor Logger: Metadata.csv's platform (android|ios) and
 * standardisation (true|false) columns decide, when present; otherwise
 * TotalAcceleration.csv means Android, and AccelerometerUncalibrated.csv
 * alone means iOS with the default (unstandardised) units.
 */
int imu_format_find_files(imu_format_t f, const char *dir, imu_format_files_t *out,
                          char *err, size_t errlen);

#endif
