/*
 * msisim: replay a recorded IMU ride through both motion-sickness models
 * (6 DoF SVC and 6 DoF SVC-VV) and write one CSV row per sample.
 * Interface: docs/interfaces.md section 4; usage: msisim --help; docs/msisim.md.
 *
 * Exit status: 0 success, 1 output could not be written, 2 usage error,
 * 3 bad input (message on stderr naming file and line).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../../firmware/app.h"
#include "../replay/replay.h"
#include "../../model/vvp.h"
#include "../io/candump_parse.h"
#include "../io/cli.h"
#include "../ref/engine.h"
#include "../io/imu_csv.h"
#include "../io/imu_formats.h"
#include "../io/imu_stream.h"
#include "../io/outfile.h"
#include "../ref/vvp_ref.h"
#include "../io/camsrc.h"
#include "../io/camcal.h"
#include "../analysis/vsync.h"
#include "../lib/simopts.h"
#include "../lib/simrow.h"
#include "../version.h"

#define EXIT_WRITE 1
#define EXIT_USAGE CLI_EXIT_USAGE
#define EXIT_INPUT 3

enum { SYNC_OFF = 0, SYNC_AUTO, SYNC_MANUAL };

typedef struct {
    const char *imu, *acc, *gyro, *out, *video, *candump, *can, *can_name;
    int video_list;  /* --video-frames: video is an image list */
    int video_t0_set;
    int sync;          /* SYNC_OFF, SYNC_AUTO, SYNC_MANUAL (--video-sync) */
    double sync_ms;    /* ms: the SYNC_MANUAL offset */
    long can_base;
    double video_t0;
    int out_exact;   /* --out-format exact: floats with %.17g */
    int realtime;      /* --realtime: CAN frames at their recorded times */
    double speed;      /* --speed: that many times the recorded rate (> 0) */
    int progress;      /* 0 auto (stderr a terminal), 1 --progress, 2 --quiet */
    double cam_k[4];   /* --camera-intrinsics fx, fy, cx, cy (pixels; fx 0: none) */
    int log_time;      /* LOG_TIME_* (--log-time, host_sim/replay/replay.h) */
    int allow_mirror;  /* --allow-mirror: an --axis-remap of determinant -1 taken */
    const char *camera;  /* --camera FILE (host_sim/io/camcal.h) */
    camcal_t cal;        /* its calibration, once read */
    int cam_k_from;      /* 0: cam_k from --camera-intrinsics (or none), 1: from --camera */
    const char *cam_imu; /* --cam-imu FILE (NULL: none, or the quaternion) */
    int cam_q_set;       /* --cam-imu qw,qx,qy,qz given */
    double cam_q[4];
    int rot_set;         /* the camera <- IMU rotation below is known */
    double rot[3][3];
    const char *rot_from; /* where it came from, for the summary */
    simopts_t m;     /* the model's settings (host_sim/lib/simopts.h) */
    imu_csv_opts_t io;
    imu_format_t fmt;
    imu_format_files_t ff; /* a folder format's two files and their options */
    /* the import options given (--imu-col ...), replayed on a folder
     * format's two files */
    const char *imu_key[64], *imu_val[64];
    int n_imu;
} args_t;

/* ---- msisim's own options (the model's are simopts[]) ---- */

/* --help sections of the rows below */
enum { S_IN = 1, S_VIDEO = 2, S_OUT = 4, S_CAN = 8, S_IMPORT = 16 };

static int parse_video(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    args_t *a = base;
    if (a->video) {
        snprintf(msg, n, "give one of --video and --video-frames, once");
        return -2;
    }
    a->video = v;
    a->video_list = !strcmp(o->name, "video-frames");
    return 0;
}

static int parse_video_t0(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    static const opt_t real = {.name = "video-t0", .type = OPT_REAL, OPT_AT(args_t, video_t0)};
    args_t *a = base;
    (void)o;
    a->video_t0_set = 1;
    return opt_set(&real, a, v, msg, n);
}

static int parse_video_sync(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    static const opt_t ms = {.name = "video-sync", .type = OPT_REAL, .lo = -3.6e6, .hi = 3.6e6,
                             OPT_AT(args_t, sync_ms)};
    args_t *a = base;
    if (!strcmp(v, "off")) {
        a->sync = SYNC_OFF;
    } else if (!strcmp(v, "auto")) {
        a->sync = SYNC_AUTO;
    } else if (opt_set(&ms, a, v, msg, n) == 0) {
        a->sync = SYNC_MANUAL;
    } else {
        snprintf(msg, n, "'%s' is not %s", v, o->what);
        return -1;
    }
    return 0;
}

static int parse_can_name(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    if (!candump_ifname_ok(v)) {
        snprintf(msg, n, "'%s' is not %s", v, o->what);
        return -1;
    }
    ((args_t *)base)->can_name = v;
    return 0;
}

static int parse_can_base(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    args_t *a = base;
    char *end;
    errno = 0;
    a->can_base = strtol(v, &end, 0);
    if (errno || end == v || *end || a->can_base < 0 || a->can_base > 0x7FC) {
        snprintf(msg, n, "'%s' is not %s", v, o->what);
        return -1;
    }
    return 0;
}

/* --imu-format is applied before the loop (so that the import options
 * override the preset in any order) */
static int parse_nothing(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    (void)o, (void)base, (void)v, (void)msg, (void)n;
    return 0;
}

/* the import options: into a->io, and kept for a folder format's files */
static int parse_import(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    args_t *a = base;
    if (imu_csv_opt(&a->io, o->name, v, msg, n) != 0) {
        return -1;
    }
    if (a->n_imu == (int)(sizeof a->imu_key / sizeof a->imu_key[0])) {
        snprintf(msg, n, "more than %d import options", a->n_imu);
        return -2;
    }
    a->imu_key[a->n_imu] = o->name;
    a->imu_val[a->n_imu++] = v;
    return 0;
}

/* --camera-intrinsics fx,fy,cx,cy: vp3d's pinhole camera, full-frame pixels */
static int parse_intrinsics(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    args_t *a = base;
    double *q = a->cam_k;
    char tail;
    (void)o;
    if (sscanf(v, "%lf,%lf,%lf,%lf%c", &q[0], &q[1], &q[2], &q[3], &tail) != 4 ||
        !(q[0] >= 1 && q[0] <= 262144) || !(q[1] >= 1 && q[1] <= 262144) ||
        !(q[2] > -65536 && q[2] < 65536) || !(q[3] > -65536 && q[3] < 65536)) {
        snprintf(msg, n, "--camera-intrinsics: '%s' is not fx,fy,cx,cy in pixels "
                 "(fx, fy 1..262144, |cx|, |cy| < 65536)", v);
        return -2;
    }
    return 0;
}

/* --cam-imu FILE|qw,qx,qy,qz: the camera <- IMU rotation */
static int parse_cam_imu(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    args_t *a = base;
    double *q = a->cam_q, nq;
    char tail;
    (void)o;
    if (a->cam_imu || a->cam_q_set) {
        snprintf(msg, n, "--cam-imu given twice");
        return -2;
    }
    if (sscanf(v, "%lf,%lf,%lf,%lf%c", &q[0], &q[1], &q[2], &q[3], &tail) == 4) {
        nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (!(fabs(nq - 1.0) <= 1e-3)) {
            snprintf(msg, n, "--cam-imu: the quaternion %s has norm %g, not 1 (within 1e-3)", v, nq);
            return -2;
        }
        a->cam_q_set = 1;
        return 0;
    }
    if (strchr(v, ',')) {
        snprintf(msg, n, "--cam-imu: '%s' is neither qw,qx,qy,qz (four numbers) nor a file", v);
        return -2;
    }
    a->cam_imu = v;
    return 0;
}

static const opt_word_t out_formats[] = {{"fixed6", 0}, {"exact", 1}, {NULL, 0}};
static const opt_word_t log_times[] = {
    {"recording", LOG_TIME_RECORDING}, {"epoch", LOG_TIME_EPOCH}, {"zero", LOG_TIME_ZERO}, {NULL, 0}};

#define CUSTOM(fn) .type = OPT_CUSTOM, .parse = fn

static const opt_t tool_opts[] = {
    {.name = "imu", .type = OPT_TEXT, .arg = "FILE", OPT_AT(args_t, imu), .scope = S_IN,
     .help = "IMU CSV (t,ax,ay,az,wx,wy,wz: s, m/s^2, rad/s; '-' = standard input), or the "
             "folder of a folder --imu-format"},
    {.name = "acc", .type = OPT_TEXT, .arg = "FILE", OPT_AT(args_t, acc), .scope = S_IN,
     .help = "instead of --imu: an accelerometer CSV (t,ax,ay,az), with --gyro; the two, each "
             "at its own rate, are merged over the time both cover"},
    {.name = "gyro", .type = OPT_TEXT, .arg = "FILE", OPT_AT(args_t, gyro), .scope = S_IN,
     .help = "the gyroscope CSV (t,wx,wy,wz) beside --acc"},
    {.name = "video", .arg = "FILE|-", CUSTOM(parse_video), .scope = S_VIDEO,
     .help = "head-camera video (luma used): YUV4MPEG2, or any container and codec FFmpeg "
             "reads, each frame at its time stamp; '-' = standard input (YUV4MPEG2, or a "
             "stream FFmpeg reads without seeking). Without a video the visual vertical holds "
             "90 deg (upright); with one, each frame's theta_vv holds from the frame's time "
             "until the next frame's"},
    {.name = "video-frames", .arg = "LIST", CUSTOM(parse_video), .scope = S_VIDEO,
     .help = "instead of --video: an image sequence with one time stamp (ns) per image: "
             "EuRoC cam0/data.csv (images in data/) or times.txt (<ns> <s> lines, "
             "images/<ns>.png|jpg)"},
    {.name = "video-t0", .arg = "S", CUSTOM(parse_video_t0), .def = "0", .unit = "s",
     .what = "a number", .scope = S_VIDEO,
     .help = "IMU time of video frame 0 (without it, absolute video and IMU times are aligned "
             "as they are)"},
    {.name = "video-sync", .arg = "M", CUSTOM(parse_video_sync), .def = "off", .scope = S_VIDEO,
     .what = "off, auto or an offset in ms (|ms| <= 3600000)",
     .help = "off; auto: estimate the camera clock's offset (+-1 s) from the visual "
             "vertical's rate and the roll rate, applied only when confident; or an offset in "
             "ms added to every frame time (on top of --video-t0)"},
    {.name = "camera-intrinsics", .arg = "FX,FY,CX,CY", CUSTOM(parse_intrinsics), .scope = S_VIDEO,
     .what = "fx,fy,cx,cy in pixels", .unit = "px",
     .help = "with --vvp-method vp3d: the pinhole intrinsics in pixels of the full frame "
             "(without them a 60 deg horizontal field of view, principal point at the centre, "
             "is assumed and said on stderr)"},
    {.name = "camera", .type = OPT_TEXT, .arg = "FILE", OPT_AT(args_t, camera), .scope = S_VIDEO,
     .help = "the camera's calibration: a Kalibr camchain.yaml (cam0: intrinsics, radtan or "
             "equidistant distortion, T_cam_imu), a EuRoC sensor.yaml (intrinsics, "
             "distortion, T_BS) or an OpenCV calibration YAML (camera_matrix, "
             "distortion_coefficients). vp3d takes the intrinsics and sees the frames "
             "undistorted; the camera-IMU rotation, where the file has one, mounts the IMU "
             "(as --cam-imu; docs/msisim.md, \"Camera axes and mounting\")"},
    {.name = "cam-imu", .arg = "FILE|Q", CUSTOM(parse_cam_imu), .scope = S_VIDEO,
     .what = "a calibration file or qw,qx,qy,qz",
     .help = "the camera-IMU rotation alone (over --camera's): from a calibration file as "
             "--camera reads, or a unit quaternion qw,qx,qy,qz (Hamilton) taking IMU-frame "
             "vectors to the camera frame (x right, y down, z forward), as Kalibr's T_cam_imu; "
             "the head frame is then the camera's (x right, y up, z backward)"},
    {.name = "out", .type = OPT_TEXT, .arg = "FILE|-", OPT_AT(args_t, out), .scope = S_OUT,
     .help = "output CSV; '-' = standard output (then the summary goes to stderr)"},
    {.name = "log-time", .type = OPT_WORD, .arg = "T", .words = log_times, .def = "recording",
     OPT_AT(args_t, log_time), .scope = S_OUT,
     .help = "the time column of --out and the stamps of --candump: recording (the recording's "
             "own clock: a file with integer ns times, EuRoC or Sensor Logger, gets its first "
             "row's ns back; seconds-based files keep their times), epoch (the wall clock: the "
             "run's start plus the time since the first sample) or zero (the first sample at "
             "0)"},
    {.name = "progress", .type = OPT_FLAG, .lo = 1, OPT_AT(args_t, progress), .scope = S_OUT,
     .help = "a progress line on stderr (recording time done, of how much) even when stderr "
             "is not a terminal (by default only when it is)"},
    {.name = "quiet", .type = OPT_FLAG, .lo = 2, OPT_AT(args_t, progress), .scope = S_OUT,
     .help = "no progress line, even on a terminal"},
    {.name = "out-format", .type = OPT_WORD, .arg = "F", .words = out_formats, .def = "fixed6",
     OPT_AT(args_t, out_exact), .scope = S_OUT,
     .help = "fixed6: floats with 6 decimals; exact: %.17g (the doubles round-trip, as "
             "libsvcvv gives them)"},
    {.name = "candump", .type = OPT_TEXT, .arg = "FILE|-", OPT_AT(args_t, candump),
     .scope = S_CAN,
     .help = "write the firmware's frames as a candump -L log, time stamps from the recording "
             "(needs --engine fixed)"},
    {.name = "can", .type = OPT_TEXT, .arg = "IFACE", OPT_AT(args_t, can), .scope = S_CAN,
     .help = "send them on a SocketCAN interface (e.g. vcan0)"},
    {.name = "can-base", .arg = "ID", CUSTOM(parse_can_base), .def = "0x4D0", .scope = S_CAN,
     .what = "an 11-bit identifier 0..0x7FC",
     .help = "first of the four identifiers"},
    {.name = "can-name", .arg = "NAME", CUSTOM(parse_can_name), .def = "can0", .scope = S_CAN,
     .what = "an interface name a candump log can carry (1..15 characters, no space, CR or "
             "LF)",
     .help = "interface name written in the log (with --can, that interface's name)"},
    {.name = "realtime", .type = OPT_FLAG, .lo = 1, OPT_AT(args_t, realtime), .scope = S_CAN,
     .help = "pace the frames: each leaves at its recorded time after the first (like "
             "canplayer), on --can and --candump alike (a log is then flushed frame by frame, "
             "for a pipe or '-'); the run takes as long as the recording"},
    {.name = "speed", .type = OPT_REAL, .arg = "X", .lo = 0.01, .hi = 1000.0, .def = "1",
     OPT_AT(args_t, speed), .scope = S_CAN,
     .help = "with --realtime: X times the recorded rate (2: twice as fast)"},
    {.name = "imu-format", .arg = "F", CUSTOM(parse_nothing), .def = "csv", .scope = S_IMPORT,
     .help = "csv, xio, euroc, sensorlogger (folder), phyphox (folder): a logger's preset of "
             "the options below"},
    {.name = "imu-col", .arg = "KEY=NAME", CUSTOM(parse_import), .scope = S_IMPORT,
     .help = "header name for KEY in t,ax,ay,az,wx,wy,wz"},
    {.name = "time-unit", .arg = "U", CUSTOM(parse_import), .def = "s", .scope = S_IMPORT,
     .help = "s, ms, us, ns (integer)"},
    {.name = "acc-unit", .arg = "U", CUSTOM(parse_import), .def = "mps2", .scope = S_IMPORT,
     .help = "mps2, g"},
    {.name = "gyro-unit", .arg = "U", CUSTOM(parse_import), .def = "rads", .scope = S_IMPORT,
     .help = "rads, dps"},
    {.name = "axis-remap", .arg = "MAP", CUSTOM(parse_import), .scope = S_IMPORT,
     .help = "head axes from raw axes, e.g. x=x,y=z,z=-y"},
    {.name = "allow-mirror", .type = OPT_FLAG, .lo = 1, OPT_AT(args_t, allow_mirror),
     .scope = S_IMPORT,
     .help = "take an --axis-remap with determinant -1 (a mirror image: one swap or one sign "
             "flip too many), for a left-handed logger; without it such a remap is an error, "
             "as for a right-handed IMU it reverses the gyro's sense"},
    {.name = NULL},
};

static void usage(FILE *o)
{
    fputs("usage: msisim --imu FILE.csv | --acc FILE.csv --gyro FILE.csv\n"
          "              [--video FILE|- | --video-frames LIST] [--out FILE.csv|-]\n"
          "              [--candump FILE.log] [--can IFACE] [options]\n"
          "\n"
          "Runs the 6 DoF SVC (K_vc=5, K_vvc=0) and the 6 DoF SVC-VV (K_vc=2.5,\n"
          "K_vvc=2.5) models on an IMU recording put onto the model's 10 ms grid,\n"
          "and writes t,theta_vv,theta_g,msi_svc,msi_svcvv,...,imu_flags per step.\n"
          "\nInput:\n", o);
    opt_help(o, tool_opts, S_IN);
    fputs("\nVideo:\n", o);
    opt_help(o, tool_opts, S_VIDEO);
    fputs("\nModel, VVP and resampling (libsvcvv's svcvv_set takes the same names and\n"
          "values without the \"--\"; docs/msisim.md):\n", o);
    opt_help(o, simopts, SIMOPT_CLI);
    fputs("\nOutput:\n", o);
    opt_help(o, tool_opts, S_OUT);
    fputs("\nCAN output (the firmware's frames, docs/can.md and docs/msi.dbc):\n", o);
    opt_help(o, tool_opts, S_CAN);
    fputs("\nIMU import (for other loggers' files):\n", o);
    opt_help(o, tool_opts, S_IMPORT);
    fputs("  -h, --help           this text\n"
          "  --help-table         the options as a tab-separated table (for man pages)\n"
          "  --version            the version\n"
          "\n"
          "Exit status: 0 ok, 1 write error, 2 usage error, 3 bad input.\n", o);
}

/* --camera and --cam-imu: the calibration read, vp3d's intrinsics, and the
 * mounting (docs/msisim.md, "Camera axes and mounting"): the head frame is
 * the camera's with y and z flipped (x right, y up, z backward), so every
 * IMU row becomes head = C R f, C = diag(1, -1, -1), R the camera <- IMU
 * rotation (after --axis-remap). 0, or -1 with the message printed. */
static int mounting(args_t *a)
{
    char err[512];
    int i, j;
    if (a->camera && a->cam_k[0] > 0) {
        exit(cli_usage_error("msisim", "give --camera FILE or --camera-intrinsics, not both "
                             "(the file's intrinsics describe its undistorted frames)"));
    }
    if (a->camera) {
        if (camcal_read(a->camera, &a->cal, err, sizeof err) != 0) {
            fprintf(stderr, "msisim: --camera: %s\n", err);
            return -1;
        }
        if (a->m.vvp_method == APP_VVP_VP3D) {
            /* the file's pixel centres are at integers (OpenCV, Kalibr);
             * vp3d's at col + 0.5 (model/vp3d.h) */
            a->cam_k[0] = a->cal.fx;
            a->cam_k[1] = a->cal.fy;
            a->cam_k[2] = a->cal.cx + 0.5;
            a->cam_k[3] = a->cal.cy + 0.5;
            a->cam_k_from = 1;
        }
        if (a->cal.has_rot && !a->cam_imu && !a->cam_q_set) {
            memcpy(a->rot, a->cal.r, sizeof a->rot);
            a->rot_set = 1;
            a->rot_from = a->cal.format == CAMCAL_KALIBR ? "--camera (T_cam_imu)"
                                                          : "--camera (T_BS transposed)";
        }
        if (a->m.vvp_method != APP_VVP_VP3D) {
            fprintf(stderr, "msisim: --camera %s: %s%s\n", a->camera,
                    a->rot_set ? "the camera-IMU rotation mounts the IMU; " : "",
                    "the intrinsics and distortion are for --vvp-method vp3d (Algorithm 1 has "
                    "no camera model)");
        }
    }
    if (a->cam_imu) {
        camcal_t c;
        if (camcal_read(a->cam_imu, &c, err, sizeof err) != 0) {
            fprintf(stderr, "msisim: --cam-imu: %s\n", err);
            return -1;
        }
        if (!c.has_rot) {
            fprintf(stderr, "msisim: --cam-imu: %s: this %s has no camera-IMU transform "
                    "(T_cam_imu, T_BS)\n", a->cam_imu, camcal_format_name(c.format));
            return -1;
        }
        memcpy(a->rot, c.r, sizeof a->rot);
        a->rot_set = 1;
        a->rot_from = "--cam-imu FILE";
    } else if (a->cam_q_set) {
        double *q = a->cam_q, nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        double w = q[0] / nq, x = q[1] / nq, y = q[2] / nq, z = q[3] / nq;
        double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
        memcpy(a->rot, r, sizeof a->rot);
        a->rot_set = 1;
        a->rot_from = "--cam-imu quaternion";
    }
    if (a->rot_set) { /* head = C R: rows 2 and 3 negated */
        a->m.so.mount_on = 1;
        for (i = 0; i < 3; i++) {
            for (j = 0; j < 3; j++) {
                a->m.so.mount[i][j] = i == 0 ? a->rot[i][j] : -a->rot[i][j];
            }
        }
    }
    return 0;
}

/* "msisim: MESSAGE" and the --help hint on stderr; returns EXIT_USAGE. */
#define usage_error(...) cli_usage_error("msisim", __VA_ARGS__)

static int parse_args(int argc, char **argv, args_t *a)
{
    int i;
    memset(a, 0, sizeof *a);
    simopts_default(&a->m, "msisim");
    opt_defaults(tool_opts, a, ~0u);
    a->can_base = MSI_CAN_BASE_DEFAULT; /* the OPT_CUSTOM rows' defaults */
    a->can_name = "can0";
    imu_csv_opts_default(&a->io);
    /* the preset first, so that the import options override it in any order */
    for (i = 1; i + 1 < argc; i++) {
        char err[256];
        if (!strcmp(argv[i], "--imu-format") &&
            (imu_format_parse(argv[i + 1], &a->fmt, err, sizeof err) != 0 ||
             (!imu_format_is_folder(a->fmt) &&
              imu_format_apply(a->fmt, &a->io, err, sizeof err) != 0))) {
            return usage_error("--imu-format: %s", err);
        }
    }
    for (i = 1; i < argc; i++) {
        const char *o = argv[i];
        const opt_t *row = NULL;
        void *base = a;
        char msg[512];
        int rc;
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            usage(stdout);
            exit(0);
        }
        if (!strcmp(o, "--version")) {
            puts("msisim " SVCVV_VERSION);
            exit(0);
        }
        if (!strcmp(o, "--help-table")) {
            opt_table(stdout, tool_opts, ~0u, 1);
            opt_table(stdout, simopts, SIMOPT_CLI, 0);
            exit(0);
        }
        if (strncmp(o, "--", 2) != 0) {
            return usage_error("unexpected argument '%s'", o);
        }
        if (!(row = opt_find(tool_opts, o + 2, ~0u)) &&
            (row = opt_find(simopts, o + 2, SIMOPT_CLI)) != NULL) {
            base = &a->m;
        }
        if (row && row->type == OPT_FLAG) { /* the options without a value */
            (void)opt_set(row, base, NULL, msg, sizeof msg);
            continue;
        }
        if (i + 1 >= argc) {
            return usage_error("%s needs a value", o);
        }
        if (!row) {
            return usage_error("unknown option '%s'", o);
        }
        if ((rc = opt_set(row, base, argv[++i], msg, sizeof msg)) != 0) {
            return rc == -2 ? usage_error("%s", msg) : usage_error("%s: %s", o, msg);
        }
    }
    a->io.allow_mirror = a->allow_mirror;
    if (imu_csv_remap_det(&a->io) < 0 && !a->allow_mirror) {
        const int *q = a->io.remap_src, *g = a->io.remap_sign;
        return usage_error("--axis-remap x=%s%c,y=%s%c,z=%s%c is a mirror image (determinant "
                           "-1), not a rotation: for a right-handed IMU it reverses the "
                           "gyro's sense and mirrors roll; flip one more sign or swap one "
                           "more pair (docs/msisim.md, \"Camera axes and mounting\"), or "
                           "give --allow-mirror for a left-handed logger",
                           g[0] < 0 ? "-" : "", 'x' + q[0], g[1] < 0 ? "-" : "", 'x' + q[1],
                           g[2] < 0 ? "-" : "", 'x' + q[2]);
    }
    if (a->imu && (a->acc || a->gyro)) {
        return usage_error("--imu or --acc and --gyro, not both");
    }
    if (!a->imu && (!a->acc) != (!a->gyro)) {
        return usage_error("--acc and --gyro go together");
    }
    if (!a->imu && !a->acc) {
        return usage_error("--imu FILE is required (or --acc FILE --gyro FILE)");
    }
    if (a->acc && !a->m.so.resample) {
        return usage_error("--acc and --gyro are merged on the 10 ms grid: they need "
                           "--resample auto");
    }
    if (imu_format_is_folder(a->fmt)) {
        char err[512];
        int j;
        if (!a->imu || a->acc) {
            return usage_error("--imu-format %s reads a folder: --imu DIR", imu_format_name(a->fmt));
        }
        if (imu_format_find_files(a->fmt, a->imu, &a->ff, err, sizeof err) != 0) {
            fprintf(stderr, "msisim: %s\n", err);
            exit(3);
        }
        for (j = 0; j < a->n_imu; j++) { /* the user's options over the preset's */
            if (imu_csv_opt(&a->ff.acc_opts, a->imu_key[j], a->imu_val[j], err, sizeof err) != 0 ||
                imu_csv_opt(&a->ff.gyro_opts, a->imu_key[j], a->imu_val[j], err, sizeof err) != 0) {
                return usage_error("--%s: %s", a->imu_key[j], err);
            }
        }
        fprintf(stderr, "msisim: --imu-format %s: accelerometer %s, gyroscope %s (%s)\n",
                imu_format_name(a->fmt), a->ff.acc_path, a->ff.gyro_path, a->ff.note);
        if (!a->m.so.resample) {
            return usage_error("--imu-format %s: the two files are merged on the 10 ms grid: "
                               "it needs --resample auto", imu_format_name(a->fmt));
        }
        a->ff.acc_opts.allow_mirror = a->ff.gyro_opts.allow_mirror = a->allow_mirror;
        if (imu_csv_remap_det(&a->ff.acc_opts) < 0 && !a->allow_mirror) {
            return usage_error("--imu-format %s with that --axis-remap is a mirror image "
                               "(determinant -1): flip one more sign, or --allow-mirror",
                               imu_format_name(a->fmt));
        }
        a->imu = NULL;
        a->acc = a->ff.acc_path;
        a->gyro = a->ff.gyro_path;
        a->io = a->ff.acc_opts;
        a->m.so.gyro_csv = &a->ff.gyro_opts;
    }
    if (a->sync != SYNC_OFF && !a->video) {
        return usage_error("--video-sync needs --video or --video-frames");
    }
    if (a->sync == SYNC_AUTO &&
        (!strcmp(a->video, "-") || (a->imu && !strcmp(a->imu, "-")) ||
         (a->acc && !strcmp(a->acc, "-")) || (a->gyro && !strcmp(a->gyro, "-")))) {
        return usage_error("--video-sync auto reads the IMU and the video twice (once to "
                           "estimate the offset, once to run): give files, not '-' "
                           "(or give the offset: --video-sync MS)");
    }
    if ((a->candump || a->can) && a->m.engine != ENGINE_FIXED) {
        return usage_error("--candump and --can send the firmware's frames: they need "
                                 "--engine fixed");
    }
    if (mounting(a) != 0) {
        exit(EXIT_INPUT);
    }
    if (a->cam_k[0] > 0 && a->m.vvp_method != APP_VVP_VP3D) {
        return usage_error("--camera-intrinsics feeds --vvp-method vp3d (Algorithm 1 has no "
                           "camera model)");
    }
    if (a->m.vp3d_k > 0 && a->m.vvp_method != APP_VVP_VP3D) {
        return usage_error("--vp3d-decimate is vp3d's (--vvp-method vp3d); Algorithm 1's is "
                           "--decimate");
    }
    if (a->m.vvp_method == APP_VVP_VP3D && a->m.engine != ENGINE_FIXED) {
        return usage_error("--vvp-method vp3d runs in the firmware loop: it needs --engine fixed");
    }
    if (a->m.vvp_method == APP_VVP_VP3D && a->m.eo.vv_scale != SVC_VV_PAPER) {
        return usage_error("--vvp-method vp3d gives SVC-VV a 3D visual vertical: "
                           "--vv-scale does not apply");
    }
    if (a->m.vvp_method == APP_VVP_VP3D && a->video && !(a->cam_k[0] > 0)) {
        fprintf(stderr, "msisim: --vvp-method vp3d without --camera or --camera-intrinsics: a 60 deg "
                "horizontal field of view is assumed, principal point at the image centre\n");
    }
    if (a->realtime && !a->candump && !a->can) {
        return usage_error("--realtime paces the CAN frames: it needs --can or --candump");
    }
    if (a->speed != 1.0 && !a->realtime) {
        return usage_error("--speed sets --realtime's pace: give --realtime too");
    }
    if (a->candump && a->out && !strcmp(a->candump, "-") && !strcmp(a->out, "-")) {
        return usage_error("--out - and --candump - cannot both use standard output");
    }
    return 0;
}

/* The head camera for --engine double (the fixed engine runs the firmware
 * loop, firmware/app.c, with the same zero-order hold): frames are read
 * lazily through camsrc, as the HAL does, each frame's theta_vv holding
 * from its time stamp until the next frame's. */
typedef struct {
    int on, eof;
    camsrc_t c;
    vvp_ref_t ref;
    uint8_t *frame; /* one luma frame */
    double theta;   /* held visual vertical, deg */
    unsigned flags; /* bit 0: the held frame had no usable edges */
    long used, no_edges;
} video_t;

/* The clock rule of docs/msisim.md "Video": --video-t0 puts frame 0 there;
 * without it, absolute video and IMU times are aligned as they are. */
static camsrc_clock_t video_clock(const args_t *a)
{
    return a->video_t0_set ? CAMSRC_CLOCK_RELATIVE : CAMSRC_CLOCK_AUTO;
}

static int video_open(video_t *w, const args_t *a, char *err, size_t n)
{
    vvp_ref_cfg_t c;
    memset(w, 0, sizeof *w);
    w->theta = 90.0;
    if (!a->video) {
        return 0;
    }
    if (camsrc_open(&w->c, a->video, a->video_list, a->video_t0, video_clock(a), VVP_MAX_W,
                    VVP_MAX_H, err, n) != 0) {
        return -1;
    }
    w->on = 1;
    sim_vvp_ref_config(&c, a->m.decimate, a->m.border, a->m.vvp_kernel, a->m.vvp_bins);
    vvp_ref_init(&w->ref, &c);
    w->frame = malloc((size_t)w->c.width * (size_t)w->c.height);
    if (!w->frame) {
        snprintf(err, n, "out of memory for a %d x %d frame", w->c.width, w->c.height);
        return -1;
    }
    return 0;
}

/* Read and process one frame. 1 done, 0 end of video, -1 error. */
static int video_frame(video_t *w, char *err, size_t n)
{
    vvp_ref_out_t o;
    int rc = camsrc_begin(&w->c, err, n), r;
    if (rc <= 0) {
        return rc;
    }
    for (r = 0; r < w->c.height; r++) {
        if (camsrc_read_row(&w->c, w->frame + (size_t)r * (size_t)w->c.width, err, n) != 0) {
            return -1;
        }
    }
    vvp_ref_frame(&w->ref, w->frame, w->c.width, w->c.height, (size_t)w->c.width, &o);
    w->theta = o.theta;
    w->flags = o.no_edges ? 1u : 0u;
    w->used++;
    if (w->flags) {
        w->no_edges++;
    }
    return 1;
}

/* Process every frame stamped at or before t (times rounded to 1 us, as
 * the firmware loop's). */
static int video_at(video_t *w, double t, char *err, size_t n)
{
    while (w->on && !w->eof) {
        double next_t;
        int rc = camsrc_peek(&w->c, t, &next_t, err, n);
        if (rc < 0) {
            return -1;
        }
        if (rc > 0 && llround(next_t * 1e6) > llround(t * 1e6)) {
            break;
        }
        if (rc > 0) {
            rc = video_frame(w, err, n);
            if (rc < 0) {
                return -1;
            }
        }
        if (rc == 0) {
            w->eof = 1;
        }
    }
    return 0;
}

static void video_close(video_t *w)
{
    if (w->on) {
        camsrc_close(&w->c);
    }
    free(w->frame);
    w->frame = NULL;
}

/* One output row: host_sim/lib/simrow.h (libsvcvv builds its rows the same way). */
typedef sim_row_t row_t;

/* The simulation: the firmware loop on the Linux HAL (fixed engine), or the
 * double reference engine with the double VVP. */
typedef struct {
    int fixed;
    hal_linux_t hal;
    hal_t h;
    app_t app;
    imu_stream_t r;
    engine_t e;
    video_t vid;
    long n;
    sim_dstate_t ds; /* the double engine's status state */
    const char *imu_name;
    int no_camera_vv; /* APP_NOCAM_VV_* (double engine; the loop has its own) */
} sim_t;

static sim_t sim;
/* --log-time: the time base of the outputs, and the run's start on the
 * wall clock (us since the epoch, for LOG_TIME_EPOCH) */
static int log_time_mode;
static int64_t log_wall0_us;

/* 0, or an exit status with the message printed. */
static int sim_open(sim_t *m, const args_t *a)
{
    char err[512];
    int piped = a->video && !strcmp(a->video, "-"); /* the video comes down a pipe */
    m->fixed = a->m.engine == ENGINE_FIXED;
    m->n = 0;
    m->ds.n = 0;
    m->imu_name = a->imu ? a->imu : a->acc;
    m->no_camera_vv = a->m.no_camera_vv;
    if (m->fixed) {
        app_config_t c;
        sim_app_config(&c, &a->m.eo, a->m.no_camera_vv, a->video != NULL, a->m.decimate,
                       a->m.border, a->m.vvp_kernel, a->m.vvp_bins);
        c.can_base = (uint16_t)a->can_base;
        c.vvp_method = (uint8_t)a->m.vvp_method; /* --vvp-method */
        c.vp3d_k = (uint8_t)a->m.vp3d_k;         /* --vp3d-decimate (0: vp3d's own) */
        if (a->cam_k[0] > 0) { /* --camera-intrinsics, Q.4 pixels */
            c.cam_fx4 = (int32_t)llround(a->cam_k[0] * 16);
            c.cam_fy4 = (int32_t)llround(a->cam_k[1] * 16);
            c.cam_cx4 = (int32_t)llround(a->cam_k[2] * 16);
            c.cam_cy4 = (int32_t)llround(a->cam_k[3] * 16);
        }
        if (app_init(&m->app, &c) != 0) {
            fprintf(stderr, "msisim: %s\n", app_error(&m->app));
            return EXIT_USAGE;
        }
        hal_linux_init(&m->hal);
        /* a video on stdin first: its writer (ridegen --video -) commits the
         * IMU file before the first frame, so the header's arrival means the
         * IMU file is there */
        if ((piped && hal_linux_open_camera(&m->hal, a->video, a->video_list, a->video_t0,
                                            video_clock(a)) != 0) ||
            hal_linux_open_imu_stream(&m->hal, m->imu_name, a->gyro, &a->io, &a->m.so) != 0 ||
            (a->video && !piped &&
             hal_linux_open_camera(&m->hal, a->video, a->video_list, a->video_t0,
                                   video_clock(a)) != 0)) {
            fprintf(stderr, "msisim: %s\n", m->hal.err);
            hal_linux_close(&m->hal);
            return EXIT_INPUT;
        }
        if (a->video && (m->hal.cam.width / a->m.decimate < 3 ||
                         m->hal.cam.height / a->m.decimate < 3)) {
            fprintf(stderr, "msisim: %s: %d x %d is too small for --decimate %d (need 3 x 3 "
                    "decimated pixels)\n", a->video, m->hal.cam.width, m->hal.cam.height,
                    a->m.decimate);
            hal_linux_close(&m->hal);
            return EXIT_INPUT;
        }
        if (a->video && a->m.vvp_method == APP_VVP_VP3D && a->m.vp3d_k > 0 &&
            (m->hal.cam.width / a->m.vp3d_k > VP3D_MAX_WD || m->hal.cam.width < 5 * a->m.vp3d_k ||
             m->hal.cam.height < 5 * a->m.vp3d_k)) {
            fprintf(stderr, "msisim: %s: %d x %d does not suit --vp3d-decimate %d (vp3d takes "
                    "at least 5 x 5 and at most %d decimated columns)\n", a->video,
                    m->hal.cam.width, m->hal.cam.height, a->m.vp3d_k, VP3D_MAX_WD);
            hal_linux_close(&m->hal);
            return EXIT_INPUT;
        }
        if (a->video && a->m.vvp_method == APP_VVP_VP3D && a->camera &&
            a->cal.dist != CAMCAL_DIST_NONE &&
            camsrc_set_rectify(&m->hal.cam, &a->cal, err, sizeof err) != 0) {
            /* --camera's distortion: vp3d sees the frames undistorted */
            fprintf(stderr, "msisim: --camera %s: %s\n", a->camera, err);
            hal_linux_close(&m->hal);
            return EXIT_INPUT;
        }
        if (a->can && hal_linux_open_can(&m->hal, a->can) != 0) {
            fprintf(stderr, "msisim: %s\n", m->hal.err);
            hal_linux_close(&m->hal);
            return EXIT_INPUT;
        }
        if (a->realtime) {
            hal_linux_set_pace(&m->hal, a->speed);
        }
        hal_linux_set_log_time(&m->hal, a->log_time, log_wall0_us);
        hal_linux_bind(&m->hal, &m->h);
        return 0;
    }
    if (engine_init(&m->e, ENGINE_DOUBLE, &a->m.eo) != 0) {
        fprintf(stderr, "msisim: model options out of range\n");
        return EXIT_USAGE;
    }
    if (piped && video_open(&m->vid, a, err, sizeof err) != 0) { /* as above */
        fprintf(stderr, "msisim: %s\n", err);
        video_close(&m->vid);
        return EXIT_INPUT;
    }
    if (imu_stream_open(&m->r, m->imu_name, a->gyro, &a->io, &a->m.so, err, sizeof err) != 0) {
        fprintf(stderr, "msisim: %s\n", err);
        if (piped)
            video_close(&m->vid);
        return EXIT_INPUT;
    }
    if (!piped && video_open(&m->vid, a, err, sizeof err) != 0) {
        fprintf(stderr, "msisim: %s\n", err);
        imu_stream_close(&m->r);
        video_close(&m->vid);
        return EXIT_INPUT;
    }
    if (m->vid.on && (m->vid.c.width / a->m.decimate < 3 || m->vid.c.height / a->m.decimate < 3)) {
        fprintf(stderr, "msisim: %s: %d x %d is too small for --decimate %d (need 3 x 3 "
                "decimated pixels)\n", a->video, m->vid.c.width, m->vid.c.height, a->m.decimate);
        imu_stream_close(&m->r);
        video_close(&m->vid);
        return EXIT_INPUT;
    }
    return 0;
}

/* 1 row, 0 end, -1 error (message in err). */
static int sim_next(sim_t *m, row_t *y, char *err, size_t n)
{
    if (m->fixed) {
        int rc;
        const app_t *a = &m->app;
        do { /* a rejected sample (APP_DISCARDED) makes no row; the CSV
              * reader already refuses non-increasing time */
            rc = app_poll(&m->app, &m->h);
        } while (rc == APP_DISCARDED);
        if (rc == APP_END) {
            return 0;
        }
        if (rc != APP_STEPPED) {
            if (!a->started && a->err) {
                snprintf(err, n, "%s: %s (is the accelerometer unit right? see --acc-unit)",
                         m->imu_name, a->err);
            } else {
                snprintf(err, n, "%s", a->err ? a->err : m->h.last_error(m->h.ctx));
            }
            return -1;
        }
        sim_row_fixed(a, m->hal.last_t, m->hal.last_flags, y);
    } else {
        imu_stream_sample_t s;
        engine_out_t o;
        sim_cam_t cam;
        int rc = imu_stream_next(&m->r, &s, err, n);
        if (rc <= 0) {
            return rc;
        }
        if (m->n == 0 && m->vid.on) { /* an IMU on an epoch ns clock: the camera on it too */
            long long ns;
            if (imu_stream_t0_ns(&m->r, &ns)) {
                camsrc_set_imu_epoch(&m->vid.c, (double)ns * 1e-9);
            }
        }
        if (video_at(&m->vid, s.t, err, n) != 0) {
            return -1;
        }
        if (m->n == 0 && engine_start(&m->e, s.f, m->vid.theta) != 0) {
            snprintf(err, n, "%s: first IMU sample has |f| < 1 m/s^2: no initial gravity "
                     "direction (is the accelerometer unit right? see --acc-unit)", m->imu_name);
            return -1;
        }
        engine_step(&m->e, s.f, s.w, m->vid.theta, &o);
        cam.on = m->vid.on;
        cam.used = m->vid.used;
        cam.last_t = m->vid.c.last_t;
        cam.theta = m->vid.theta;
        cam.no_edges = m->vid.flags;
        sim_row_double(&m->ds, &o, s.t, s.flags, &cam, m->no_camera_vv, y);
    }
    m->n++;
    return 1;
}

static void sim_close(sim_t *m)
{
    if (m->fixed) {
        hal_linux_close(&m->hal);
    } else {
        imu_stream_close(&m->r);
        video_close(&m->vid);
    }
}

/* --video-sync (docs/msisim.md "Video sync"): the estimate of auto, and
 * the offset added to every frame time. */
static vsync_result_t vsync_res;
static double vsync_applied; /* s */

/* Estimate (auto: the IMU and video passes of vsync.h) or take the
 * offset, and hand it to the run's camera before its first frame: 0, or
 * EXIT_INPUT with the message printed. */
static int video_sync(const args_t *a)
{
    vsync_series_t roll = {0}, frames = {0};
    camsrc_t *cam = sim.fixed ? &sim.hal.cam : &sim.vid.c;
    char err[512];
    int epoch, rc = 0;
    double epoch_s;
    vsync_applied = 0.0;
    if (a->sync == SYNC_MANUAL) {
        vsync_applied = a->sync_ms * 1e-3;
    } else if (a->sync == SYNC_AUTO) {
        if (vsync_imu_pass(sim.imu_name, a->gyro, &a->io, &a->m.so, &roll, &epoch, &epoch_s, err,
                           sizeof err) != 0 ||
            (roll.n > 0 && vsync_video_pass(a->video, a->video_list, a->video_t0, video_clock(a),
                                            roll.t[0], epoch, epoch_s, a->m.decimate, a->m.border,
                                            &frames, err, sizeof err) != 0)) {
            fprintf(stderr, "msisim: --video-sync auto: %s\n", err);
            rc = EXIT_INPUT;
        } else {
            vsync_estimate(&frames, &roll, VSYNC_WINDOW_S, &vsync_res);
            if (vsync_res.confident) {
                vsync_applied = vsync_res.offset_s;
            } else {
                fprintf(stderr, "msisim: warning: --video-sync auto: no offset applied: %s\n",
                        vsync_res.why);
            }
        }
        vsync_series_free(&roll);
        vsync_series_free(&frames);
    }
    if (vsync_applied != 0.0) {
        camsrc_set_offset(cam, vsync_applied);
    }
    return rc;
}

/* The summary's --video-sync line. */
static void print_sync_summary(FILE *o, const args_t *a, const camsrc_t *v)
{
    const vsync_result_t *r = &vsync_res;
    char t0[80] = "";
    if (a->sync == SYNC_OFF) {
        return;
    }
    if (!v->absolute && vsync_applied != 0.0) {
        snprintf(t0, sizeof t0, "; the same as --video-t0 %.9f", a->video_t0 + vsync_applied);
    }
    if (a->sync == SYNC_MANUAL) {
        fprintf(o, "  video sync: %+.3f ms added to every frame time (--video-sync)%s\n",
                vsync_applied * 1e3, t0);
        return;
    }
    if (r->confident) {
        fprintf(o, "  video sync: auto: offset %+.1f ms applied to every frame time%s\n",
                r->offset_s * 1e3, t0);
    } else {
        fprintf(o, "  video sync: auto: no offset applied: %s\n", r->why);
    }
    if (r->pairs >= VSYNC_MIN_PAIRS) {
        char second[32] = "none";
        if (r->second > -1) {
            snprintf(second, sizeof second, "%.3f", r->second);
        }
        fprintf(o, "       estimate %+.1f ms: correlation peak %.3f, next peak %s, lowest %.3f, "
                "roll rate %.2f deg/s RMS, %ld frame intervals, search +-%.0f ms\n",
                r->offset_s * 1e3, r->peak, second, r->lowest, r->roll_rms_dps, r->pairs,
                r->window_s * 1e3);
    }
}

/* What the summary reports about a run. */
typedef struct {
    double t0, t_prev, max_msi[2], last_msi[2], dt_max, last_msdv;
    long n, gaps, no_tilt;
    long vv_na;  /* rows whose SVC-VV MSI is not available */
    int last_na; /* the last row's is not */
} run_t;

/* Open --out and --candump as OUT.partial, hand the log to the HAL and
 * write the CSV header: 0, or -1 with the message printed. */
static int open_outputs(const args_t *a, outfile_t *out, outfile_t *dump)
{
    if ((a->out && outfile_open(out, "msisim", a->out) != 0) ||
        (a->candump && outfile_open(dump, "msisim", a->candump) != 0)) {
        outfile_abort(out);
        return -1;
    }
    if (dump->fp) {
        hal_linux_set_candump(&sim.hal, dump->fp, a->can ? a->can : a->can_name);
    }
    if (out->fp) {
        fputs("t,theta_vv,theta_g,msi_svc,msi_svcvv,dv_svc,dv_svcvv,gx,gy,gz,flags,status,msdv_z,imu_flags",
              out->fp);
        /* --vvp-method vp3d: three columns more, at the end (paper: as before) */
        fputs(a->m.vvp_method == APP_VVP_VP3D ? ",theta_vv_pitch,theta_g_pitch,vv_conf\n" : "\n",
              out->fp);
    }
    return 0;
}

/* The progress line (--progress, --quiet; by default when stderr is a
 * terminal): "msisim: T of SPAN s (P %)" rewritten in place at most twice a
 * second, SPAN the recording's grid span where the stream knows it. */
typedef struct {
    int on, shown;
    struct timespec last;
} progress_t;
static progress_t prog;

static void progress_tick(double t)
{
    const imu_stream_t *st = sim.fixed ? &sim.hal.imu : &sim.r;
    struct timespec now;
    (void)clock_gettime(CLOCK_MONOTONIC, &now);
    if (prog.shown && (double)(now.tv_sec - prog.last.tv_sec) +
                      (double)(now.tv_nsec - prog.last.tv_nsec) * 1e-9 < 0.5) {
        return;
    }
    prog.last = now;
    prog.shown = 1;
    if (st->t_end > st->t0) {
        double span = st->t_end - st->t0, done = t - st->t0;
        fprintf(stderr, "\rmsisim: %.1f of %.1f s (%.0f %%)  ", done, span,
                100.0 * (done < 0.0 ? 0.0 : done > span ? 1.0 : done / span));
    } else {
        fprintf(stderr, "\rmsisim: %.1f s  ", t);
    }
}

static void progress_end(void)
{
    if (prog.shown) {
        fputs("\r\033[K", stderr); /* the line cleared: the summary follows */
        prog.shown = 0;
    }
}

/* Step the simulation to the end of the recording, one CSV row per sample
 * (when out is open), and collect the summary's figures: 0 at the end, -1
 * on an input error (message in err). */
static int run(outfile_t *out, run_t *s, int exact, int vp3d, char *err, size_t errlen)
{
    row_t y;
    int rc, j;
    int64_t off_us = 0; /* --log-time's offset of the time column */
    memset(s, 0, sizeof *s);
    while ((rc = sim_next(&sim, &y, err, errlen)) == 1) {
        if (s->n == 0) {
            s->t0 = y.t;
            off_us = log_time_offset_us(sim.fixed ? &sim.hal.imu : &sim.r, log_time_mode,
                                        log_wall0_us);
        } else {
            double dt = y.t - s->t_prev;
            if (dt > s->dt_max) s->dt_max = dt;
            if (dt > 0.015) s->gaps++;
        }
        s->t_prev = y.t;
        for (j = 0; j < 2; j++) {
            if (j == 1 && y.svcvv_na) {
                continue;
            }
            if (y.msi[j] > s->max_msi[j]) s->max_msi[j] = y.msi[j];
            s->last_msi[j] = y.msi[j];
        }
        s->last_na = y.svcvv_na;
        if (y.svcvv_na) s->vv_na++;
        s->last_msdv = y.msdv;
        if (y.flags & SVC_FLAG_NO_TILT) s->no_tilt++;
        if (out->fp) {
            /* a not available SVC-VV MSI is an empty field, which pandas
             * and numpy.genfromtxt read as missing (docs/interfaces.md) */
            char vv[32] = "";
            if (!y.svcvv_na) {
                snprintf(vv, sizeof vv, exact ? "%.17g" : "%.6f", y.msi[1]);
            }
            char tcol[48]; /* the time column (--log-time) */
            if (off_us == 0) {
                snprintf(tcol, sizeof tcol, exact ? "%.17g" : "%.6f", y.t);
            } else if (exact) {
                snprintf(tcol, sizeof tcol, "%.17g", y.t + (double)off_us * 1e-6);
            } else { /* whole microseconds, exact at epoch magnitudes */
                long long us = (long long)llround(y.t * 1e6) + (long long)off_us;
                snprintf(tcol, sizeof tcol, "%s%lld.%06lld", us < 0 ? "-" : "",
                         (us < 0 ? -us : us) / 1000000, (us < 0 ? -us : us) % 1000000);
            }
            if (exact) { /* round-trip exact: libsvcvv's doubles, bit for bit */
                fprintf(out->fp, "%s,%.17g,%.17g,%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%u,%u,"
                        "%.17g,%u", tcol, y.theta_vv, y.theta_g, y.msi[0], vv, y.dv[0], y.dv[1],
                        y.g[0], y.g[1], y.g[2], y.flags, y.status, y.msdv, y.imu_flags);
            } else {
                fprintf(out->fp, "%s,%.6f,%.6f,%.6f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%u,%u,%.6f,%u",
                        tcol, y.theta_vv, y.theta_g, y.msi[0], vv, y.dv[0], y.dv[1],
                        y.g[0], y.g[1], y.g[2], y.flags, y.status, y.msdv, y.imu_flags);
            }
            if (vp3d) { /* --vvp-method vp3d's columns */
                fprintf(out->fp, exact ? ",%.17g,%.17g,%.17g" : ",%.6f,%.6f,%.6f", y.theta_vv_pitch,
                        y.theta_g_pitch, y.vv_conf);
            }
            fputc('\n', out->fp);
        }
        s->n++;
        if (prog.on && (s->n & 127) == 0) {
            progress_tick(y.t);
        }
    }
    progress_end();
    return rc < 0 ? -1 : 0;
}

/* The summary's IMU lines: how the rows were put onto the grid, what was
 * dropped, filled and cut (docs/msisim.md, "Summary"). */
static void print_imu_summary(FILE *o, const args_t *a, const imu_stream_t *st)
{
    int i;
    for (i = 0; i < st->nsrc; i++) {
        const imu_stream_src_t *c = &st->src[i];
        char between[96];
        const char *how;
        snprintf(between, sizeof between, "its rows on the 10 ms grid passed through, the %ld "
                 "steps between them interpolated", st->out - (long)c->n);
        how = !a->m.so.resample ? "one step per row (--resample off)"
              : st->passthrough ? (st->out > (long)c->n ? between : "on the 10 ms grid, passed through")
              : c->lowpass ? "low-pass 40 Hz, then linear interpolation onto the 10 ms grid"
                           : "linear interpolation onto the 10 ms grid";
        fprintf(o, "  IMU%s: %s: %zu rows, %.2f Hz (median interval), %s\n",
                st->nsrc == 1 ? "" : i == 0 ? " acc" : " gyro", imu_stream_name(st, i), c->n,
                c->dt_nom > 0 ? 1.0 / c->dt_nom : 0.0, how);
        if (c->dup || c->dropped || c->gaps) {
            fprintf(o, "       dropped %ld exact duplicate rows, %ld rows out of time order; "
                    "%ld gaps\n", c->dup, c->dropped, c->gaps);
        }
        if (st->nsrc == 2) {
            fprintf(o, "       cut %.3f s at the start, %.3f s at the end (outside the other "
                    "file's span)\n", c->cut_start, c->cut_end);
        }
    }
    if (st->interp || st->held) {
        fprintf(o, "  IMU steps: %ld interpolated across gaps <= 100 ms (imu_flags bit 0), "
                "%ld held over longer gaps (bit 1); longest gap %.3f s\n", st->interp,
                st->held, st->gap_max);
    }
}

/* The summary (stdout, or stderr when an output is on stdout) and the
 * warnings (stderr). */
static void print_summary(const args_t *a, const run_t *s)
{
    FILE *summary = (a->out && !strcmp(a->out, "-")) || (a->candump && !strcmp(a->candump, "-"))
                        ? stderr : stdout;
    double dur = s->t_prev - s->t0, rate = s->n > 1 ? (double)(s->n - 1) / dur : 0;
    uint32_t sat = sim.fixed ? svc_saturations(&sim.app.m) + msdv_saturations(&sim.app.msdv) +
                                   (uint32_t)sim.hal.clamped : 0;
    app_stats_t st;
    app_get_stats(&sim.app, &st); /* read only with the fixed engine */
    fprintf(summary, "msisim: %ld samples, %.2f s, %.2f Hz mean, engine %s, gravity %s, hill-n %d%s\n",
            s->n, dur, rate, sim.fixed ? "fixed" : "double",
            a->m.eo.gravity == SVC_GRAVITY_CF ? "cf" : "gyro-only", a->m.eo.hill_n,
            a->m.eo.vv_scale == SVC_VV_PROJECTED ? ", vv-scale projected" : "");
    fprintf(summary, "  model     MSI final   MSI max\n");
    fprintf(summary, "  SVC     %9.3f %% %9.3f %%\n", s->last_msi[0], s->max_msi[0]);
    if (s->vv_na == s->n && a->m.vvp_method == APP_VVP_VP3D && a->video) {
        fprintf(summary, "  SVC-VV        n/a         n/a   (vp3d found no reliable verticals "
                "in any frame)\n");
    } else if (s->vv_na == s->n) {
        fprintf(summary, "  SVC-VV        n/a         n/a   (SVC-VV needs a camera: --video; "
                "--no-camera-vv upright\n"
                "                                   computes it against an upright room)\n");
    } else {
        char fin[32];
        snprintf(fin, sizeof fin, "%9.3f %%", s->last_msi[1]);
        fprintf(summary, "  SVC-VV  %11s %9.3f %%\n", s->last_na ? "n/a" : fin, s->max_msi[1]);
    }
    fprintf(summary, "  MSDV_z  %9.3f m/s^1.5 (ISO 2631-1 Wf, vertical)\n", s->last_msdv);
    print_imu_summary(summary, a, sim.fixed ? &sim.hal.imu : &sim.r);
    if (a->rot_set) {
        const double (*r)[3] = a->rot;
        fprintf(summary, "  mounting: camera <- IMU rotation from %s: [%.4f %.4f %.4f; %.4f %.4f "
                "%.4f; %.4f %.4f %.4f]; head = diag(1, -1, -1) R\n", a->rot_from, r[0][0],
                r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2]);
    }
    if (a->m.so.gyro_bias != IMU_BIAS_OFF) {
        const imu_stream_t *st2 = sim.fixed ? &sim.hal.imu : &sim.r;
        fprintf(summary, "  gyro bias: (%.5f, %.5f, %.5f) rad/s subtracted (%s); still periods "
                "%.0f s\n", st2->bias_used[0], st2->bias_used[1], st2->bias_used[2],
                a->m.so.gyro_bias == IMU_BIAS_AUTO ? (st2->bias_ok ? "auto: their estimate"
                                                                   : "auto: no estimate")
                                                   : "--gyro-bias", st2->still_s);
    }
    if (a->video) {
        const camsrc_t *v = sim.fixed ? &sim.hal.cam : &sim.vid.c;
        long used = sim.fixed ? (long)st.frames : sim.vid.used;
        long noe = sim.fixed ? (long)st.frames_no_edges : sim.vid.no_edges;
        int eof = sim.fixed ? sim.hal.cam_eof : sim.vid.eof;
        double last = v->used > 0 ? v->last_t : a->video_t0;
        fprintf(summary, "  video: %ld frames of %d x %d at %.3f fps%s used, --decimate %d%s%s, "
                "%ld without usable edges\n", used, v->width, v->height, camsrc_fps(v),
                v->kind == CAMSRC_Y4M ? "" : " (mean, own time stamps)", a->m.decimate,
                a->m.vvp_kernel == VVP_KERNEL_SCHARR ? ", --vvp-kernel scharr" : "",
                a->m.vvp_bins == VVP_BINS_FLOOR ? ", --vvp-bins floor" : "", noe);
        if (a->m.vvp_method == APP_VVP_VP3D) { /* --vvp-method vp3d's own line */
            fprintf(summary, "  visual vertical: vp3d (3D), %lu of %ld frames with an estimate "
                    "(k = %u, %s)\n", (unsigned long)sim.app.frames_est, used,
                    (unsigned)sim.app.vv.vp3d.c.k,
                    a->cam_k_from ? "--camera" : a->cam_k[0] > 0 ? "--camera-intrinsics"
                                                  : "60 deg horizontal field of view");
        }
        if (v->kind != CAMSRC_Y4M) {
            int epoch;
            double first = camsrc_first_time(v, &epoch);
            char why[160];
            snprintf(why, sizeof why, "absolute (the container's creation_time %s + each "
                     "frame's time stamp, on the IMU's epoch seconds)", v->f.creation);
            fprintf(summary, "  video clock: %s; first frame stamped %.9f s%s, at IMU time "
                    "%.6f s\n", v->creation ? why : v->absolute
                    ? "absolute (video and IMU in epoch seconds)"
                    : "relative (frame 0 at --video-t0)", first,
                    epoch ? " since the epoch" : "", v->first_t);
            if (!v->absolute && v->f.has_creation) {
                fprintf(summary, "       the container's creation_time %s is not used: %s\n",
                        v->f.creation, a->video_t0_set ? "--video-t0 given"
                        : "the IMU's times are not epoch times");
            }
        }
        print_sync_summary(summary, a, v);
        if (eof && last < s->t_prev - 0.5) {
            fprintf(stderr, "msisim: warning: the video ended at %.3f s, before the IMU "
                    "recording (%.3f s); theta_vv held its last value\n", last, s->t_prev);
        }
        if (s->vv_na > 0 && s->vv_na < s->n) {
            fprintf(summary, "  SVC-VV not available in %ld of %ld steps (no camera frame yet, "
                    "or none for more than 1 s)\n", s->vv_na, s->n);
        }
    }
    if (sim.fixed && (a->candump || a->can)) {
        fprintf(summary, "  CAN: %u frames sent%s%s, %u dropped, base 0x%03X\n",
                st.tx_sent, a->candump ? " to " : "", a->candump ? a->candump : "",
                st.tx_dropped, (unsigned)a->can_base);
    }
    if (s->gaps && a->m.so.resample) { /* --gap split: the grid restarted after each */
        fprintf(stderr, "msisim: warning: the grid split at %ld gaps over --max-gap %g s "
                "(largest %.3f s; --gap split)\n", s->gaps, a->m.so.max_gap, s->dt_max);
    } else if (s->gaps) { /* only with --resample off: the grid has none */
        fprintf(stderr, "msisim: warning: %ld gaps longer than 15 ms between samples "
                "(largest %.3f s); each still counts as one 10 ms step (--resample off)\n",
                s->gaps, s->dt_max);
    }
    if (s->no_tilt) {
        fprintf(stderr, "msisim: warning: %ld samples with |f| < 1 m/s^2: gravity "
                "tilt correction skipped there\n", s->no_tilt);
    }
    if (sat) {
        fprintf(stderr, "msisim: warning: %u fixed-point saturation events "
                "(inputs beyond the Q formats of docs/model.md)\n", sat);
    }
}

int main(int argc, char **argv)
{
    args_t a;
    run_t s;
    outfile_t out = {0}, dump = {0}; /* OUT.partial until the run succeeded */
    char err[512];
    int rc;

    if ((rc = parse_args(argc, argv, &a)) != 0) {
        return rc;
    }
    if (outfile_is_stdout(a.out)) a.out = "-"; /* /dev/stdout: as "-" (summary to stderr) */
    if (outfile_is_stdout(a.candump)) a.candump = "-";
    {   /* before any work: no output over an input, no two on one path */
        const outfile_role_t roles[] = {
            {"--out", a.out, 1}, {"--candump", a.candump, 1}, {"--imu", a.imu, 0},
            {"--acc", a.acc, 0}, {"--gyro", a.gyro, 0}, {"--video", a.video, 0}};
        if (outfile_check("msisim", roles, (int)(sizeof roles / sizeof roles[0])) != 0) {
            return EXIT_USAGE;
        }
    }
    {
        struct timespec now;
        (void)clock_gettime(CLOCK_REALTIME, &now);
        log_wall0_us = (int64_t)now.tv_sec * 1000000 + now.tv_nsec / 1000;
        log_time_mode = a.log_time;
    }
    if ((rc = sim_open(&sim, &a)) != 0) {
        return rc;
    }
    if ((rc = video_sync(&a)) != 0) {
        sim_close(&sim);
        return rc;
    }
    if (open_outputs(&a, &out, &dump) != 0) {
        sim_close(&sim);
        return EXIT_WRITE;
    }
    prog.on = a.progress == 1 || (a.progress == 0 && isatty(2));
    if ((rc = run(&out, &s, a.out_exact, a.m.vvp_method == APP_VVP_VP3D, err, sizeof err)) != 0 ||
        s.n == 0) {
        if (rc != 0) {
            fprintf(stderr, "msisim: %s\n", err);
        } else {
            fprintf(stderr, "msisim: %s: no samples after the header\n",
                    a.imu ? a.imu : a.acc);
        }
        outfile_abort(&out);
        outfile_abort(&dump);
        sim_close(&sim);
        return EXIT_INPUT;
    }
    /* both complete before either is renamed: a failure leaves neither */
    rc = outfile_finish(&out) != 0;
    rc |= outfile_finish(&dump) != 0; /* finished (or failed) whatever the first did */
    if (rc || outfile_commit(&out) != 0 || outfile_commit(&dump) != 0) {
        outfile_abort(&out);
        outfile_abort(&dump);
        sim_close(&sim);
        return EXIT_WRITE;
    }
    print_summary(&a, &s);
    sim_close(&sim);
    return 0;
}
