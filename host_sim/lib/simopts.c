/* The model's settings table; see simopts.h. */
#include "simopts.h"

#include <stdio.h>
#include <string.h>

#include "../../firmware/app.h"

static const opt_word_t engines[] = {
    {"fixed", ENGINE_FIXED}, {"double", ENGINE_DOUBLE}, {NULL, 0}};
static const opt_word_t gravities[] = {
    {"cf", SVC_GRAVITY_CF}, {"gyro-only", SVC_GRAVITY_GYRO_ONLY}, {NULL, 0}};
static const opt_word_t scales[] = {
    {"paper", SVC_VV_PAPER}, {"projected", SVC_VV_PROJECTED}, {NULL, 0}};
static const opt_word_t nocam[] = {
    {"na", APP_NOCAM_VV_NA}, {"upright", APP_NOCAM_VV_UPRIGHT}, {NULL, 0}};
static const opt_word_t borders[] = {
    {"interior", VVP_BORDER_INTERIOR}, {"reflect101", VVP_BORDER_REFLECT101}, {NULL, 0}};
static const opt_word_t kernels[] = {
    {"sobel", VVP_KERNEL_SOBEL}, {"scharr", VVP_KERNEL_SCHARR}, {NULL, 0}};
static const opt_word_t bins[] = {
    {"round", VVP_BINS_ROUND}, {"floor", VVP_BINS_FLOOR}, {NULL, 0}};
static const opt_word_t methods[] = {
    {"paper", APP_VVP_PAPER}, {"vp3d", APP_VVP_VP3D}, {NULL, 0}};
static const opt_word_t cameras[] = {{"auto", 0}, {"on", 1}, {"off", 2}, {NULL, 0}};
static const opt_word_t resamples[] = {{"auto", 1}, {"off", 0}, {NULL, 0}};
static const opt_word_t gaps[] = {{"error", 0}, {"split", 1}, {NULL, 0}};
static const opt_word_t zeroone[] = {{"0", 0}, {"1", 1}, {NULL, 0}};
static const opt_word_t onoff[] = {{"on", 1}, {"off", 0}, {NULL, 0}};

#define CLI_LIB (SIMOPT_CLI | SIMOPT_LIB)

/* --gyro-bias auto|off|wx,wy,wz (rad/s, head frame; |each| <= 1) */
static int parse_gyro_bias(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    imu_stream_opts_t *so = &((simopts_t *)base)->so;
    double w[3];
    char tail;
    int j;
    if (!strcmp(v, "off")) {
        so->gyro_bias = IMU_BIAS_OFF;
        return 0;
    }
    if (!strcmp(v, "auto")) {
        so->gyro_bias = IMU_BIAS_AUTO;
        return 0;
    }
    if (sscanf(v, "%lf,%lf,%lf%c", &w[0], &w[1], &w[2], &tail) == 3 && w[0] >= -1 &&
        w[0] <= 1 && w[1] >= -1 && w[1] <= 1 && w[2] >= -1 && w[2] <= 1) {
        so->gyro_bias = IMU_BIAS_GIVEN;
        for (j = 0; j < 3; j++) so->gyro_bias_w[j] = w[j];
        return 0;
    }
    snprintf(msg, n, "'%s' is not %s", v, o->what);
    return -1;
}

/* --vp3d-decimate auto|1..8 (app_config_t.vp3d_k; auto: 0) */
static int parse_vp3d_k(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    simopts_t *s = base;
    char tail;
    int k;
    if (!strcmp(v, "auto")) {
        s->vp3d_k = 0;
        return 0;
    }
    if (sscanf(v, "%d%c", &k, &tail) == 1 && k >= 1 && k <= 8) {
        s->vp3d_k = k;
        return 0;
    }
    snprintf(msg, n, "'%s' is not %s", v, o->what);
    return -1;
}

/* libsvcvv's camera-intrinsics fx,fy,cx,cy (msisim has its own
 * --camera-intrinsics row, host_sim/tools/msisim.c, with the same ranges) */
static int parse_cam_k(const opt_t *o, void *base, const char *v, char *msg, size_t n)
{
    simopts_t *s = base;
    double q[4];
    char tail;
    (void)o;
    if (!strcmp(v, "none")) { /* the default: vp3d's own 60 deg field of view */
        memset(s->cam_k, 0, sizeof s->cam_k);
        return 0;
    }
    if (sscanf(v, "%lf,%lf,%lf,%lf%c", &q[0], &q[1], &q[2], &q[3], &tail) != 4 ||
        !(q[0] >= 1 && q[0] <= 262144) || !(q[1] >= 1 && q[1] <= 262144) ||
        !(q[2] > -65536 && q[2] < 65536) || !(q[3] > -65536 && q[3] < 65536)) {
        snprintf(msg, n, "'%s' is not fx,fy,cx,cy in pixels (fx, fy 1..262144, |cx|, "
                 "|cy| < 65536) or none", v);
        return -1;
    }
    memcpy(s->cam_k, q, sizeof q);
    return 0;
}

/* libsvcvv lists its options (svcvv_option) in this order. */
const opt_t simopts[] = {
    {.name = "engine", .type = OPT_WORD, .arg = "E", .words = engines, .def = "fixed",
     .help = "fixed: the firmware loop and fixed-point core (the board's arithmetic); double: "
             "the double-precision reference model and VVP",
     OPT_AT(simopts_t, engine), .scope = CLI_LIB},
    {.name = "gravity", .type = OPT_WORD, .arg = "G", .words = gravities, .def = "cf",
     .help = "cf: quaternion complementary filter; gyro-only: dg/dt = -w x g, renormalised",
     OPT_AT(simopts_t, eo.gravity), .scope = CLI_LIB},
    {.name = "hill-n", .type = OPT_INT, .arg = "N", .lo = 1, .hi = 4, .def = "2",
     .help = "Hill exponent of the MSI (the paper prints 1; docs/model.md)",
     OPT_AT(simopts_t, eo.hill_n), .scope = CLI_LIB},
    {.name = "cf-gain", .type = OPT_REAL, .arg = "A", .lo = 0, .hi = 1, .def = "0.01",
     .help = "tilt-error fraction the complementary filter corrects per 10 ms step (0.01: "
             "about a 1 s time constant)",
     OPT_AT(simopts_t, eo.cf_alpha), .scope = CLI_LIB},
    {.name = "vv-scale", .type = OPT_WORD, .arg = "S", .words = scales, .def = "paper",
     .help = "paper: |vv_s| = 9.81; projected: |vv_s| = |T g_hat| (the camera gives a "
             "direction only; docs/model.md, \"vv_scale\")",
     OPT_AT(simopts_t, eo.vv_scale), .scope = CLI_LIB | SIMOPT_STUDY},
    {.name = "k-vc", .type = OPT_REAL, .arg = "K", .lo = 0, .hi = 99, .def = "2.5", .unit = "1/s",
     .what = "a gain in 1/s, 0..99",
     .help = "the SVC-VV's vertical-conflict gain K_vc (the paper's 2.5; the SVC keeps 5; "
             "docs/model.md, \"K_vc and K_vvc\")",
     OPT_AT(simopts_t, eo.k_vc), .scope = CLI_LIB},
    {.name = "k-vvc", .type = OPT_REAL, .arg = "K", .lo = 0, .hi = 99, .def = "2.5", .unit = "1/s",
     .what = "a gain in 1/s, 0..99",
     .help = "the SVC-VV's visual-vertical gain K_vvc (the paper's 2.5; the SVC keeps 0)",
     OPT_AT(simopts_t, eo.k_vvc), .scope = CLI_LIB},
    {.name = "no-camera-vv", .type = OPT_WORD, .arg = "M", .words = nocam, .def = "na",
     .help = "na: the SVC-VV MSI is not available (empty CSV field, CAN 0xFFFF) before the "
             "first frame and more than 1 s after the last; upright: reported as computed "
             "with theta_vv held (90 deg without a camera)",
     OPT_AT(simopts_t, no_camera_vv), .scope = CLI_LIB},
    {.name = "decimate", .type = OPT_INT, .arg = "K", .lo = 1, .hi = VVP_MAX_K, .def = "2",
     .help = "visual vertical on K x K block means (2: 1000x400 -> 500x200; docs/vvp.md)",
     OPT_AT(simopts_t, decimate), .scope = CLI_LIB | SIMOPT_STUDY},
    {.name = "vvp-border", .type = OPT_WORD, .arg = "B", .words = borders, .def = "interior",
     .help = "Sobel border: interior pixels only, or every pixel with OpenCV's "
             "BORDER_REFLECT_101",
     OPT_AT(simopts_t, border), .scope = CLI_LIB},
    {.name = "vvp-kernel", .type = OPT_WORD, .arg = "K", .words = kernels, .def = "sobel",
     .help = "gradient kernel: sobel (the paper's) or scharr (3-10-3)",
     OPT_AT(simopts_t, vvp_kernel), .scope = CLI_LIB | SIMOPT_STUDY},
    {.name = "vvp-bins", .type = OPT_WORD, .arg = "R", .words = bins, .def = "round",
     .help = "histogram bins: round (1 deg bins centred on their labels) or floor ([d, d+1), "
             "as np.histogram)",
     OPT_AT(simopts_t, vvp_bins), .scope = CLI_LIB | SIMOPT_STUDY},
    {.name = "vvp-method", .type = OPT_WORD, .arg = "M", .words = methods, .def = "paper",
     .help = "paper: Algorithm 1, the image-plane roll; vp3d: roll and pitch from the image "
             "(the vertical vanishing point), SVC-VV then gets a 3D visual vertical and the "
             "CSV the columns theta_vv_pitch, theta_g_pitch, vv_conf; --engine fixed only "
             "(docs/vvp.md, \"vp3d\")",
     OPT_AT(simopts_t, vvp_method), .scope = CLI_LIB},
    {.name = "vp3d-decimate", .type = OPT_CUSTOM, .parse = parse_vp3d_k, .arg = "K",
     .def = "auto", .what = "auto or a decimation 1..8",
     .help = "with vvp-method vp3d: its K x K block means; auto: vp3d's own choice (1 below "
             "400 columns, else 2 or more); 1 may suit a real camera up to 1000 columns "
             "(docs/vvp.md, \"vp3d\", \"Decimation on real cameras\")",
     .scope = CLI_LIB},
    {.name = "camera-intrinsics", .type = OPT_CUSTOM, .parse = parse_cam_k, .arg = "FX,FY,CX,CY",
     .def = "none", .what = "fx,fy,cx,cy in pixels or none", .unit = "px",
     .help = "with vvp-method vp3d: the pinhole intrinsics in pixels of the full frame "
             "(msisim --camera-intrinsics); none: a 60 deg horizontal field of view, "
             "principal point at the centre",
     OPT_AT(simopts_t, cam_k), .scope = SIMOPT_LIB},
    {.name = "camera", .type = OPT_WORD, .words = cameras, .def = "auto",
     .help = "auto: the run has a camera when camera input is given before it starts; on: a "
             "camera whose frames start later; off: no camera",
     OPT_AT(simopts_t, camera), .scope = SIMOPT_LIB},
    {.name = "resample", .type = OPT_WORD, .arg = "M", .words = resamples, .def = "auto",
     .help = "auto: onto the 10 ms grid (low-pass above 105 Hz, then linear interpolation; "
             "a file already on the grid passes untouched); off: one step per row, 95..105 Hz "
             "only (libsvcvv: batch runs only)",
     OPT_AT(simopts_t, so.resample), .scope = CLI_LIB},
    {.name = "max-gap", .type = OPT_REAL, .arg = "S", .lo = 1e-9, .hi = IMU_STREAM_MAX_GAP_LIMIT,
     .def = "1", .unit = "s", .what = "a time in s, > 0 and <= 3600",
     .help = "longest gap between rows the grid fills; a longer one is an error (exit 3) "
             "naming its rows, or with --gap split a restart of the grid (docs/msisim.md, "
             "\"Bounded work\")",
     OPT_AT(simopts_t, so.max_gap), .scope = CLI_LIB},
    {.name = "gap", .type = OPT_WORD, .arg = "M", .words = gaps, .def = "error",
     .help = "error: a gap over --max-gap ends the run (exit 3); split: the grid starts "
             "again at the row after it",
     OPT_AT(simopts_t, so.gap_split), .scope = CLI_LIB},
    {.name = "strict", .type = OPT_WORD, .words = zeroone, .def = "0",
     .help = "1: duplicate, out-of-order rows and gaps are errors (batch runs only)",
     OPT_AT(simopts_t, so.strict), .scope = SIMOPT_LIB},
    {.name = "gravity-check", .type = OPT_WORD, .words = onoff, .def = "on",
     .help = "check that the accelerometer reads 1 g (median |f| 9.81 m/s^2 +- 20 %; batch "
             "runs only)",
     OPT_AT(simopts_t, so.gravity_check), .scope = SIMOPT_LIB},
    {.name = "gyro-bias", .arg = "B", .type = OPT_CUSTOM, .parse = parse_gyro_bias,
     .def = "off", .unit = "rad/s",
     .what = "auto, off or wx,wy,wz (each -1..1)",
     .help = "off: the gyro as read (a still-period bias over 0.01 rad/s is warned about); "
             "auto: the gyro mean over the recording's still periods (1 s windows at 1 g, "
             "accelerometer and gyro steady; at least 2 s) is subtracted; wx,wy,wz: that "
             "bias (head frame) is subtracted (docs/msisim.md, \"Gyro bias\")",
     .scope = SIMOPT_CLI},
    /* msisim's spelling of the last two: flags */
    {.name = "strict", .type = OPT_FLAG, .lo = 1,
     .help = "duplicate, out-of-order rows and gaps are errors (exit 3) instead of dropped or "
             "filled and counted",
     OPT_AT(simopts_t, so.strict), .scope = SIMOPT_CLI},
    {.name = "no-gravity-check", .type = OPT_FLAG, .lo = 0,
     .help = "skip the check that the accelerometer reads 1 g (median |f| 9.81 m/s^2 +- 20 %; "
             "docs/msisim.md)",
     OPT_AT(simopts_t, so.gravity_check), .scope = SIMOPT_CLI},
    {.name = NULL},
};

void simopts_default(simopts_t *s, const char *prog)
{
    memset(s, 0, sizeof *s);
    engine_opts_default(&s->eo);
    imu_stream_opts_default(&s->so);
    s->so.prog = prog;
    opt_defaults(simopts, s, ~0u);
}
