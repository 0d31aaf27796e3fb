/*
 * libsvcvv; see svcvv.h (the contract) and docs/interfaces.md section 7.
 *
 * Fixed engine: the firmware loop (firmware/app.c) on a port of this file
 * (the "memory port" below): its IMU is the one sample the run hands it
 * before each app_poll(), its camera the queue of frames given. Double
 * engine: the double reference model and VVP, with the loop's status rules
 * (simrow.h). The batch IMU goes through imu_stream (host_sim/io), the
 * resampler msisim uses, so the same samples give the same grid.
 */
#include "svcvv.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../firmware/app.h"
#include "../../firmware/hal.h"
#include "../../model/fx.h"
#include "../../model/vp3d.h"
#include "../../model/vvp.h"
#include "../io/fxconv.h"
#include "../io/imu_stream.h"
#include "../ref/engine.h"
#include "../ref/vvp_ref.h"
#include "simopts.h"
#include "simrow.h"

#if SVCVV_NCOLS != SIM_ROW_NCOLS
#error "svcvv.h and simrow.h disagree on the columns"
#endif

enum { MODE_NONE = 0, MODE_BATCH, MODE_STREAM, MODE_VVP };
enum { CAM_NONE = 0, CAM_FRAMES, CAM_THETA };

typedef struct {
    double t;               /* s, IMU clock */
    const unsigned char *p; /* row 0 */
    size_t stride;          /* bytes between rows */
    unsigned char *own;     /* the copy (svcvv_frame), or NULL (svcvv_frames) */
} frame_t;

struct svcvv {
    simopts_t o;  /* options (svcvv_set; simopts.h) */
    int cam_on;   /* the run has a camera (decided at the first step) */
    int mode;
    int failed;  /* an error ended the run: err holds it */
    int ran;     /* svcvv_run() done */
    int setup;   /* the engine is initialised */
    char err[512];
    char err_final[512]; /* the message that ended the run */
    /* batch IMU, n samples */
    double *it, *iff, *iw;
    size_t in, icap;
    /* camera: frames or visual verticals, in time order, consumed from pos */
    int cam;
    int fw, fh;
    frame_t *fq;
    size_t fn, fcap, fpos;
    double *vt, *vth;
    size_t vn, vcap, vpos;
    double cam_t_last;  /* s, the last frame or theta time given */
    /* batch rows, and with vvp-method vp3d their SVCVV_NXCOLS columns more */
    double *rows, *xrows;
    size_t nrows, rcap, xcap;
    /* the step */
    long n;             /* steps done */
    double t_last;      /* s, the last step's time */
    /* fixed: the firmware loop on the memory port */
    app_t *app;
    hal_t h;
    hal_imu_sample_t pend;
    int has_pend;
    int cur;            /* 1: fq[fpos] is being read by the loop */
    uint16_t cur_row;
    /* double */
    engine_t *e;
    vvp_ref_t ref;
    sim_dstate_t ds;
    sim_cam_t dcam;
    /* svcvv_vvp with the fixed engine */
    vvp_t *vvp;
    /* svcvv_vp3d */
    vp3d_t *vp3d;
};

int svcvv_api_version(void) { return SVCVV_API_VERSION; }

const char *svcvv_column(int i)
{
    return i >= 0 && i < SVCVV_NCOLS ? sim_row_columns[i] : NULL;
}

static const char *const xcolumns[SVCVV_NXCOLS] = {"theta_vv_pitch", "theta_g_pitch",
                                                   "vv_conf"};

const char *svcvv_xcolumn(int i)
{
    return i >= 0 && i < SVCVV_NXCOLS ? xcolumns[i] : NULL;
}

int svcvv_xcolumns(const svcvv_t *s)
{
    return !s ? -1 : s->o.vvp_method == APP_VVP_VP3D ? SVCVV_NXCOLS : 0;
}

const char *svcvv_option(int i)
{
    const opt_t *o;
    for (o = simopts; o->name && i >= 0; o++) {
        if ((o->scope & SIMOPT_LIB) && i-- == 0) {
            return o->name;
        }
    }
    return NULL;
}

static int fail(svcvv_t *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->err, sizeof s->err, fmt, ap);
    va_end(ap);
    return -1;
}

/* The run is over: this message and every later call's. */
static int fail_final(svcvv_t *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->err_final, sizeof s->err_final, fmt, ap);
    va_end(ap);
    s->failed = 1;
    snprintf(s->err, sizeof s->err, "%s", s->err_final);
    return -1;
}

/* 0 when s takes a call; -1 with the reason otherwise. */
static int usable(svcvv_t *s)
{
    if (s->failed) {
        return fail(s, "this run ended with an error: %s (start a new run)", s->err_final);
    }
    s->err[0] = '\0';
    return 0;
}

svcvv_t *svcvv_new(void)
{
    svcvv_t *s = calloc(1, sizeof *s);
    if (!s) {
        return NULL;
    }
    simopts_default(&s->o, "svcvv"); /* msisim's defaults */
    return s;
}

static void free_frames(svcvv_t *s)
{
    size_t i;
    for (i = 0; i < s->fn; i++) {
        free(s->fq[i].own);
    }
    free(s->fq);
    s->fq = NULL;
    s->fn = s->fcap = s->fpos = 0;
}

void svcvv_free(svcvv_t *s)
{
    if (!s) {
        return;
    }
    free(s->it);
    free(s->iff);
    free(s->iw);
    free_frames(s);
    free(s->vt);
    free(s->vth);
    free(s->rows);
    free(s->xrows);
    free(s->app);
    free(s->e);
    free(s->vvp);
    free(s->vp3d);
    free(s);
}

int svcvv_ended(const svcvv_t *s)
{
    return s ? s->failed : -1;
}

const char *svcvv_error(const svcvv_t *s)
{
    return s ? s->err : "no run (NULL)";
}

/* ---- options ---------------------------------------------------------- */

int svcvv_set(svcvv_t *s, const char *name, const char *value)
{
    const opt_t *o;
    char msg[512];
    if (!s || usable(s) != 0) {
        return -1;
    }
    if (!name || !value) {
        return fail(s, "svcvv_set: NULL name or value");
    }
    if (s->mode != MODE_NONE || s->cam != CAM_NONE) {
        return fail(s, "option '%s': options are set before any input", name);
    }
    if (!(o = opt_find(simopts, name, SIMOPT_LIB))) {
        char names[400] = "";
        int i;
        for (i = 0; svcvv_option(i); i++) {
            strcat(names, i ? ", " : "");
            strcat(names, svcvv_option(i));
        }
        return fail(s, "unknown option '%s' (options: %s)", name, names);
    }
    switch (opt_set(o, &s->o, value, msg, sizeof msg)) {
    case 0:
        return 0;
    case -2: /* a whole message */
        return fail(s, "%s", msg);
    default:
        return fail(s, "%s: %s", name, msg);
    }
}

/* ---- input checks ----------------------------------------------------- */

/* Times: |t| below 1e12 s (the 1 us clock stays in int64), and a batch
 * run's samples within SVCVV_SPAN_MAX of its first (its rows are kept in
 * memory: 7 days are 60 million rows, 6.8 GB). */
#define T_ABS_MAX 1e12
#define SPAN_MAX (7.0 * 86400.0)

static int finite3(const double *v)
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* f (m/s^2) and w (rad/s) within the fixed engine's Q formats (model/fx.h:
 * |f| < 1024 m/s^2, |w| < 256 rad/s), far beyond what a head meets: the
 * fixed engine would clamp beyond them and the double engine overflow, so
 * both refuse. */
static int in_range(const double *f, const double *w)
{
    const double fmax = ldexp(1.0, 31 - FX_ACC_FRAC), wmax = ldexp(1.0, 31 - FX_RATE_FRAC);
    int j;
    for (j = 0; j < 3; j++) {
        if (!(fabs(f[j]) < fmax) || !(fabs(w[j]) < wmax)) {
            return 0;
        }
    }
    return 1;
}

static int grow(void **p, size_t *cap, size_t need, size_t size)
{
    size_t c = *cap ? *cap : 1024;
    void *q;
    if (need <= *cap) {
        return 0;
    }
    while (c < need) {
        c *= 2;
    }
    q = realloc(*p, c * size);
    if (!q) {
        return -1;
    }
    *p = q;
    *cap = c;
    return 0;
}

int svcvv_imu(svcvv_t *s, size_t n, const double *t, const double *f, const double *w)
{
    size_t i, cap;
    if (!s || usable(s) != 0) {
        return -1;
    }
    if (s->mode != MODE_NONE && s->mode != MODE_BATCH) {
        return fail(s, "svcvv_imu is for batch runs (this run is %s)",
                    s->mode == MODE_STREAM ? "streaming: use svcvv_step" : "for svcvv_vvp");
    }
    if (s->ran) {
        return fail(s, "svcvv_imu after svcvv_run: a run is run once");
    }
    if (n == 0) {
        s->mode = MODE_BATCH;
        return 0;
    }
    if (!t || !f || !w) {
        return fail(s, "svcvv_imu: NULL array");
    }
    for (i = 0; i < n; i++) {
        double prev = i ? t[i - 1] : s->in ? s->it[s->in - 1] : -INFINITY;
        if (!isfinite(t[i]) || fabs(t[i]) >= T_ABS_MAX) {
            return fail(s, "imu: t[%zu] is not a finite number below 1e12 s", i);
        }
        if (!finite3(f + 3 * i) || !finite3(w + 3 * i)) {
            return fail(s, "imu: sample %zu (t = %.6f s) has a value that is not a finite "
                        "number (NaN or infinity)", i, t[i]);
        }
        if (!(t[i] > prev)) {
            return fail(s, "imu: t[%zu] = %.9g s is not after the sample before it (%.9g s): "
                        "times must increase", i, t[i], prev);
        }
        if (t[i] - (s->in ? s->it[0] : t[0]) > SPAN_MAX) {
            return fail(s, "imu: t[%zu] = %.9g s is more than 7 days after the first sample: "
                        "a batch run keeps its rows in memory (use streaming for longer)",
                        i, t[i]);
        }
        if (!in_range(f + 3 * i, w + 3 * i)) {
            return fail(s, "imu: sample %zu (t = %.6f s) is beyond the model's input range "
                        "(|f| < 1024 m/s^2, |w| < 256 rad/s per axis): are the units m/s^2 "
                        "and rad/s?", i, t[i]);
        }
    }
    cap = s->icap;
    if (grow((void **)&s->it, &cap, s->in + n, sizeof *s->it) != 0) {
        return fail(s, "imu: out of memory for %zu samples", s->in + n);
    }
    cap = s->icap;
    if (grow((void **)&s->iff, &cap, s->in + n, 3 * sizeof *s->iff) != 0) {
        return fail(s, "imu: out of memory for %zu samples", s->in + n);
    }
    cap = s->icap;
    if (grow((void **)&s->iw, &cap, s->in + n, 3 * sizeof *s->iw) != 0) {
        return fail(s, "imu: out of memory for %zu samples", s->in + n);
    }
    s->icap = cap;
    memcpy(s->it + s->in, t, n * sizeof *t);
    memcpy(s->iff + 3 * s->in, f, 3 * n * sizeof *f);
    memcpy(s->iw + 3 * s->in, w, 3 * n * sizeof *w);
    s->in += n;
    s->mode = MODE_BATCH;
    return 0;
}

/* A frame (or its times) may be added: 0 or -1. */
static int camera_ok(svcvv_t *s)
{
    if (s->o.camera == 2) {
        return fail(s, "camera input to a run with camera off");
    }
    if (s->setup && !s->cam_on) {
        return fail(s, "camera input after the first step of a run without a camera (camera "
                    "auto found none before it): set camera on for a camera that starts later");
    }
    return 0;
}

static int frame_ok(svcvv_t *s, double t, int width, int height)
{
    if (camera_ok(s) != 0) {
        return -1;
    }
    if (s->mode == MODE_VVP) {
        return fail(s, "this run is for svcvv_vvp: frames for a model run need a new run");
    }
    if (s->ran) {
        return fail(s, "camera input after svcvv_run: a run is run once");
    }
    if (s->cam == CAM_THETA) {
        return fail(s, "this run takes visual verticals (svcvv_theta_vv): not frames too");
    }
    if (!isfinite(t) || fabs(t) >= T_ABS_MAX) {
        return fail(s, "frame time is not a finite number below 1e12 s");
    }
    if (s->fn > 0 && (width != s->fw || height != s->fh)) {
        return fail(s, "frame at t = %.6f s is %d x %d: the run's frames are %d x %d", t,
                    width, height, s->fw, s->fh);
    }
    if (width < 1 || height < 1 || width > VVP_MAX_W || height > VVP_MAX_H) {
        return fail(s, "frame of %d x %d: frames are 1 x 1 .. %d x %d luma pixels", width,
                    height, VVP_MAX_W, VVP_MAX_H);
    }
    if (width / s->o.decimate < 3 || height / s->o.decimate < 3) {
        return fail(s, "frame of %d x %d is too small for decimate %d (need 3 x 3 "
                    "decimated pixels)", width, height, s->o.decimate);
    }
    if (s->cam == CAM_FRAMES && !(t > s->cam_t_last)) {
        return fail(s, "frame time %.9g s is not after the previous frame's (%.9g s): "
                    "times must increase", t, s->cam_t_last);
    }
    return 0;
}

/* Append a frame (own: the copy to free, or NULL). */
static int frame_add(svcvv_t *s, double t, const unsigned char *p, size_t stride,
                     unsigned char *own, int width, int height)
{
    if (s->fpos > 0 && 2 * s->fpos >= s->fn) { /* streaming: drop the used entries */
        memmove(s->fq, s->fq + s->fpos, (s->fn - s->fpos) * sizeof *s->fq);
        s->fn -= s->fpos;
        s->fpos = 0;
    }
    if (grow((void **)&s->fq, &s->fcap, s->fn + 1, sizeof *s->fq) != 0) {
        free(own);
        return fail(s, "out of memory for frame %zu", s->fn);
    }
    s->fq[s->fn].t = t;
    s->fq[s->fn].p = p;
    s->fq[s->fn].stride = stride;
    s->fq[s->fn].own = own;
    s->fn++;
    s->fw = width;
    s->fh = height;
    s->cam = CAM_FRAMES;
    s->cam_t_last = t;
    return 0;
}

int svcvv_frame(svcvv_t *s, double t, const unsigned char *luma, int width, int height,
                size_t stride)
{
    unsigned char *c;
    int r;
    if (!s || usable(s) != 0) {
        return -1;
    }
    if (!luma) {
        return fail(s, "svcvv_frame: NULL frame");
    }
    if (frame_ok(s, t, width, height) != 0) {
        return -1;
    }
    if (stride < (size_t)width) {
        return fail(s, "frame stride %zu is less than its width %d", stride, width);
    }
    c = malloc((size_t)width * (size_t)height);
    if (!c) {
        return fail(s, "out of memory for a %d x %d frame", width, height);
    }
    for (r = 0; r < height; r++) {
        memcpy(c + (size_t)r * (size_t)width, luma + (size_t)r * stride, (size_t)width);
    }
    return frame_add(s, t, c, (size_t)width, c, width, height);
}

int svcvv_frames(svcvv_t *s, size_t n, const double *t, const unsigned char *luma,
                 int width, int height)
{
    size_t i, fn0;
    if (!s || usable(s) != 0) {
        return -1;
    }
    if (s->mode == MODE_STREAM) {
        return fail(s, "svcvv_frames keeps the caller's memory, for batch runs: a "
                    "streaming run copies each frame with svcvv_frame");
    }
    if (n == 0) {
        return 0;
    }
    if (!t || !luma) {
        return fail(s, "svcvv_frames: NULL array");
    }
    fn0 = s->fn;
    for (i = 0; i < n; i++) {
        if (frame_ok(s, t[i], width, height) != 0 ||
            frame_add(s, t[i], luma + i * (size_t)width * (size_t)height, (size_t)width, NULL,
                      width, height) != 0) {
            char why[sizeof s->err];
            snprintf(why, sizeof why, "%s", s->err);
            s->fn = fn0; /* the call had no effect */
            s->cam = fn0 ? CAM_FRAMES : CAM_NONE;
            s->cam_t_last = fn0 ? s->fq[fn0 - 1].t : 0;
            return fail(s, "frames[%zu]: %s", i, why);
        }
    }
    s->mode = MODE_BATCH;
    return 0;
}

int svcvv_theta_vv(svcvv_t *s, size_t n, const double *t, const double *theta)
{
    size_t i, cap;
    if (!s || usable(s) != 0) {
        return -1;
    }
    if (s->mode == MODE_VVP || s->ran) {
        return fail(s, "svcvv_theta_vv: %s", s->ran ? "after svcvv_run: a run is run once"
                                                    : "this run is for svcvv_vvp");
    }
    if (s->cam == CAM_FRAMES) {
        return fail(s, "this run takes frames: not visual verticals (svcvv_theta_vv) too");
    }
    if (s->o.vvp_method == APP_VVP_VP3D) {
        return fail(s, "svcvv_theta_vv: vvp-method vp3d finds a 3D visual vertical in "
                    "frames: an image-plane angle alone does not give one (give frames)");
    }
    if (camera_ok(s) != 0) {
        return -1;
    }
    if (n == 0) {
        return 0;
    }
    if (!t || !theta) {
        return fail(s, "svcvv_theta_vv: NULL array");
    }
    for (i = 0; i < n; i++) {
        double prev = i ? t[i - 1] : s->vn ? s->cam_t_last : -INFINITY;
        if (!isfinite(t[i]) || !isfinite(theta[i]) || fabs(t[i]) >= T_ABS_MAX) {
            return fail(s, "theta_vv[%zu]: the time or the angle is not a finite number (times "
                        "below 1e12 s)", i);
        }
        if (!(t[i] > prev)) {
            return fail(s, "theta_vv: t[%zu] = %.9g s is not after the value before it "
                        "(%.9g s): times must increase", i, t[i], prev);
        }
        if (theta[i] <= -180.0 || theta[i] > 180.0) {
            return fail(s, "theta_vv[%zu] = %g deg is outside (-180, 180]", i, theta[i]);
        }
    }
    if (s->vpos > 0) { /* streaming: drop the used values */
        memmove(s->vt, s->vt + s->vpos, (s->vn - s->vpos) * sizeof *s->vt);
        memmove(s->vth, s->vth + s->vpos, (s->vn - s->vpos) * sizeof *s->vth);
        s->vn -= s->vpos;
        s->vpos = 0;
    }
    cap = s->vcap;
    if (grow((void **)&s->vt, &cap, s->vn + n, sizeof *s->vt) != 0) {
        return fail(s, "out of memory for %zu visual verticals", s->vn + n);
    }
    cap = s->vcap;
    if (grow((void **)&s->vth, &cap, s->vn + n, sizeof *s->vth) != 0) {
        return fail(s, "out of memory for %zu visual verticals", s->vn + n);
    }
    s->vcap = cap;
    memcpy(s->vt + s->vn, t, n * sizeof *t);
    memcpy(s->vth + s->vn, theta, n * sizeof *theta);
    s->vn += n;
    s->cam = CAM_THETA;
    s->cam_t_last = t[n - 1];
    return 0;
}

/* ---- the memory port: the firmware loop's HAL over this run ------------ */

static int64_t to_us(double t) { return (int64_t)llround(t * 1e6); }

static int mem_imu_read(void *ctx, hal_imu_sample_t *smp)
{
    svcvv_t *s = ctx;
    if (!s->has_pend) {
        return HAL_NONE;
    }
    *smp = s->pend;
    s->has_pend = 0;
    return HAL_OK;
}

/* The frames stamped at or before up_to_us, one per call (as the replay
 * port, host_sim/replay/replay.c, with its 1 us rounding). */
static int mem_cam_begin(void *ctx, int64_t up_to_us, hal_cam_frame_t *fr)
{
    svcvv_t *s = ctx;
    if (s->cur) { /* the previous frame is done */
        free(s->fq[s->fpos].own);
        s->fq[s->fpos].own = NULL;
        s->fpos++;
        s->cur = 0;
    }
    if (s->cam != CAM_FRAMES || s->fpos == s->fn || to_us(s->fq[s->fpos].t) > up_to_us) {
        return HAL_NONE;
    }
    s->cur = 1;
    s->cur_row = 0;
    fr->t_us = to_us(s->fq[s->fpos].t);
    fr->width = (uint16_t)s->fw;
    fr->height = (uint16_t)s->fh;
    return HAL_OK;
}

static int mem_cam_row(void *ctx, const uint8_t **row)
{
    svcvv_t *s = ctx;
    const frame_t *fr = &s->fq[s->fpos];
    if (!s->cur || s->cur_row >= s->fh) {
        snprintf(s->err, sizeof s->err, "camera row read past the frame");
        return HAL_ERR;
    }
    *row = fr->p + (size_t)s->cur_row++ * fr->stride;
    return HAL_OK;
}

static int mem_can_send(void *ctx, const can_frame_t *f, int64_t t_us)
{
    (void)ctx;
    (void)f;
    (void)t_us;
    return HAL_OK; /* the rows carry what the frames do */
}

static const char *mem_last_error(void *ctx) { return ((svcvv_t *)ctx)->err; }

/* ---- the step ----------------------------------------------------------- */

/* The double VVP of this run's options. */
static void ref_config(const svcvv_t *s, vvp_ref_cfg_t *c)
{
    sim_vvp_ref_config(c, s->o.decimate, s->o.border, s->o.vvp_kernel, s->o.vvp_bins);
}

static int setup(svcvv_t *s)
{
    if (s->setup) {
        return 0;
    }
    s->cam_on = s->o.camera == 1 || (s->o.camera == 0 && s->cam != CAM_NONE);
    /* msisim's checks of the same options (host_sim/tools/msisim.c) */
    if (s->o.cam_k[0] > 0 && s->o.vvp_method != APP_VVP_VP3D) {
        return fail_final(s, "camera-intrinsics feeds vvp-method vp3d (Algorithm 1 has no "
                          "camera model)");
    }
    if (s->o.vp3d_k > 0 && s->o.vvp_method != APP_VVP_VP3D) {
        return fail_final(s, "vp3d-decimate is vp3d's (vvp-method vp3d); Algorithm 1's is "
                          "decimate");
    }
    if (s->o.vvp_method == APP_VVP_VP3D && s->o.engine != ENGINE_FIXED) {
        return fail_final(s, "vvp-method vp3d runs in the firmware loop: it needs engine fixed");
    }
    if (s->o.vvp_method == APP_VVP_VP3D && s->o.eo.vv_scale != SVC_VV_PAPER) {
        return fail_final(s, "vvp-method vp3d gives SVC-VV a 3D visual vertical: vv-scale "
                          "does not apply");
    }
    if (s->o.engine == ENGINE_FIXED) {
        app_config_t c;
        s->app = calloc(1, sizeof *s->app);
        if (!s->app) {
            return fail_final(s, "out of memory");
        }
        sim_app_config(&c, &s->o.eo, s->o.no_camera_vv, s->cam_on, s->o.decimate, s->o.border,
                       s->o.vvp_kernel, s->o.vvp_bins);
        c.vvp_method = (uint8_t)s->o.vvp_method;
        c.vp3d_k = (uint8_t)s->o.vp3d_k; /* vp3d-decimate (0: vp3d's own) */
        if (s->o.cam_k[0] > 0) { /* Q.4 pixels, as msisim rounds them */
            c.cam_fx4 = (int32_t)llround(s->o.cam_k[0] * 16);
            c.cam_fy4 = (int32_t)llround(s->o.cam_k[1] * 16);
            c.cam_cx4 = (int32_t)llround(s->o.cam_k[2] * 16);
            c.cam_cy4 = (int32_t)llround(s->o.cam_k[3] * 16);
        }
        if (app_init(s->app, &c) != 0) {
            return fail_final(s, "%s", app_error(s->app));
        }
        s->h.ctx = s;
        s->h.imu_read = mem_imu_read;
        s->h.cam_begin = mem_cam_begin;
        s->h.cam_row = mem_cam_row;
        s->h.can_send = mem_can_send;
        s->h.last_error = mem_last_error;
        s->h.now_us = NULL;
    } else {
        vvp_ref_cfg_t c;
        s->e = calloc(1, sizeof *s->e);
        if (!s->e) {
            return fail_final(s, "out of memory");
        }
        if (engine_init(s->e, ENGINE_DOUBLE, &s->o.eo) != 0) {
            return fail_final(s, "model options out of range");
        }
        ref_config(s, &c);
        vvp_ref_init(&s->ref, &c);
        memset(&s->dcam, 0, sizeof s->dcam);
        s->dcam.on = s->cam_on;
        s->dcam.theta = 90.0;
        s->ds.n = 0;
    }
    s->setup = 1;
    return 0;
}

/* The double engine's camera up to t: frames through the double VVP, or
 * the given visual verticals. */
static int double_camera(svcvv_t *s, double t)
{
    int64_t tu = to_us(t);
    while (s->cam == CAM_FRAMES && s->fpos < s->fn && to_us(s->fq[s->fpos].t) <= tu) {
        frame_t *fr = &s->fq[s->fpos];
        vvp_ref_out_t o;
        if (vvp_ref_frame(&s->ref, fr->p, s->fw, s->fh, fr->stride, &o) != 0) {
            return fail_final(s, "frame at t = %.6f s: the double VVP refused it (out of "
                              "memory?)", fr->t);
        }
        s->dcam.theta = o.theta;
        s->dcam.no_edges = o.no_edges ? 1u : 0u;
        s->dcam.used++;
        s->dcam.last_t = fr->t;
        free(fr->own);
        fr->own = NULL;
        s->fpos++;
    }
    while (s->cam == CAM_THETA && s->vpos < s->vn && to_us(s->vt[s->vpos]) <= tu) {
        s->dcam.theta = s->vth[s->vpos];
        s->dcam.no_edges = 0;
        s->dcam.used++;
        s->dcam.last_t = s->vt[s->vpos];
        s->vpos++;
    }
    return 0;
}

/* One model step: 0 with the row in v (and its vp3d columns in xv when
 * not NULL), or -1 (the run has ended). */
static int step(svcvv_t *s, double t, const double f[3], const double w[3], unsigned imu_flags,
                double *v, double *xv)
{
    sim_row_t y;
    int i;
    if (s->o.engine == ENGINE_FIXED) {
        uint32_t sat = 0;
        int rc;
        int64_t tu = to_us(t);
        while (s->cam == CAM_THETA && s->vpos < s->vn && to_us(s->vt[s->vpos]) <= tu) {
            app_visual_vertical(s->app, to_us(s->vt[s->vpos]),
                                fxc_from(s->vth[s->vpos], FX_DEG_FRAC, &sat));
            s->vpos++;
        }
        s->pend.t_us = tu;
        for (i = 0; i < 3; i++) {
            s->pend.f[i] = fxc_from(f[i], FX_ACC_FRAC, &sat);
            s->pend.w[i] = fxc_from(w[i], FX_RATE_FRAC, &sat);
        }
        s->pend.clamped = sat != 0;
        s->has_pend = 1;
        rc = app_poll(s->app, &s->h);
        s->has_pend = 0;
        if (rc == APP_DISCARDED) {
            return fail_final(s, "imu: t = %.6f s is not after the previous sample's on the "
                              "1 us clock", t);
        }
        if (rc != APP_STEPPED) {
            const app_t *a = s->app;
            if (!a->started && a->err) {
                return fail_final(s, "imu: %s (are the accelerometer values in m/s^2?)",
                                  a->err);
            }
            return fail_final(s, "%s", a->err ? a->err : s->err);
        }
        sim_row_fixed(s->app, t, imu_flags, &y);
    } else {
        engine_out_t o;
        if (double_camera(s, t) != 0) {
            return -1;
        }
        if (s->n == 0 && engine_start(s->e, f, s->dcam.theta) != 0) {
            return fail_final(s, "imu: first IMU sample has |f| < 1 m/s^2: no initial "
                              "gravity direction (are the accelerometer values in m/s^2?)");
        }
        engine_step(s->e, f, w, s->dcam.theta, &o);
        sim_row_double(&s->ds, &o, t, imu_flags, &s->dcam, s->o.no_camera_vv, &y);
    }
    sim_row_values(&y, v);
    if (xv) { /* msisim's order of the vp3d columns */
        xv[0] = y.theta_vv_pitch;
        xv[1] = y.theta_g_pitch;
        xv[2] = y.vv_conf;
    }
    s->n++;
    s->t_last = t;
    return 0;
}

int svcvv_run(svcvv_t *s)
{
    imu_stream_t st;
    imu_stream_sample_t smp;
    char err[512];
    int rc;
    if (!s || usable(s) != 0) {
        return -1;
    }
    if (s->mode == MODE_STREAM || s->mode == MODE_VVP) {
        return fail(s, "svcvv_run is for batch runs (this run is %s)",
                    s->mode == MODE_STREAM ? "streaming" : "for svcvv_vvp");
    }
    if (s->ran) {
        return fail(s, "svcvv_run: a run is run once");
    }
    if (s->in == 0) {
        return fail(s, "svcvv_run: no IMU samples (svcvv_imu)");
    }
    s->mode = MODE_BATCH;
    if (setup(s) != 0) {
        return -1;
    }
    if (imu_stream_open_mem(&st, "imu", s->in, s->it, s->iff, s->iw, &s->o.so, err,
                            sizeof err) != 0) {
        return fail_final(s, "%s", err);
    }
    while ((rc = imu_stream_next(&st, &smp, err, sizeof err)) == 1) {
        if (grow((void **)&s->rows, &s->rcap, s->nrows + 1, SVCVV_NCOLS * sizeof *s->rows) != 0) {
            imu_stream_close(&st);
            return fail_final(s, "out of memory after %zu rows", s->nrows);
        }
        if (s->o.vvp_method == APP_VVP_VP3D &&
            grow((void **)&s->xrows, &s->xcap, s->nrows + 1,
                 SVCVV_NXCOLS * sizeof *s->xrows) != 0) {
            imu_stream_close(&st);
            return fail_final(s, "out of memory after %zu rows", s->nrows);
        }
        if (step(s, smp.t, smp.f, smp.w, smp.flags, s->rows + SVCVV_NCOLS * s->nrows,
                 s->xrows ? s->xrows + SVCVV_NXCOLS * s->nrows : NULL) != 0) {
            imu_stream_close(&st);
            return -1;
        }
        s->nrows++;
    }
    imu_stream_close(&st);
    s->ran = 1;
    free_frames(s); /* the caller's memory is not looked at again */
    if (rc < 0) {
        return fail_final(s, "%s", err);
    }
    if (s->nrows == 0) {
        return fail_final(s, "imu: no samples on the 10 ms grid");
    }
    return 0;
}

size_t svcvv_nrows(const svcvv_t *s) { return s ? s->nrows : 0; }

const double *svcvv_rows(const svcvv_t *s) { return s ? s->rows : NULL; }

const double *svcvv_xrows(const svcvv_t *s) { return s ? s->xrows : NULL; }

int svcvv_step(svcvv_t *s, double t, const double f[3], const double w[3], double *row)
{
    return svcvv_step_x(s, t, f, w, row, NULL);
}

int svcvv_step_x(svcvv_t *s, double t, const double f[3], const double w[3], double *row,
                 double *xrow)
{
    if (!s || usable(s) != 0) {
        return -1;
    }
    if (s->mode == MODE_BATCH || s->mode == MODE_VVP) {
        return fail(s, "svcvv_step is for streaming runs (this run is %s)",
                    s->mode == MODE_BATCH ? "batch: svcvv_imu and svcvv_run" : "for svcvv_vvp");
    }
    if (!f || !w || !row) {
        return fail(s, "svcvv_step: NULL argument");
    }
    if (!isfinite(t) || !finite3(f) || !finite3(w) || fabs(t) >= T_ABS_MAX) {
        return fail(s, "imu: sample at t = %g s has a value that is not a finite number "
                    "(NaN or infinity; times below 1e12 s)", t);
    }
    if (!in_range(f, w)) {
        return fail(s, "imu: sample at t = %.6f s is beyond the model's input range (|f| < "
                    "1024 m/s^2, |w| < 256 rad/s per axis): are the units m/s^2 and rad/s?", t);
    }
    if (s->n > 0 && !(to_us(t) > to_us(s->t_last))) {
        return fail(s, "imu: t = %.9g s is not after the previous step's %.9g s (on the 1 us "
                    "clock): times must increase", t, s->t_last);
    }
    s->mode = MODE_STREAM;
    if (setup(s) != 0) {
        return -1;
    }
    return step(s, t, f, w, 0, row, xrow);
}

int svcvv_vp3d(svcvv_t *s, const unsigned char *luma, int width, int height, size_t stride,
               double out[SVCVV_VP3D_NOUT])
{
    vp3d_result_t r;
    int i;
    if (!s || usable(s) != 0) {
        return -1;
    }
    if ((s->mode != MODE_NONE && s->mode != MODE_VVP) || s->vvp || s->setup) {
        return fail(s, "svcvv_vp3d: this run is a model run or svcvv_vvp's; vp3d alone needs a "
                    "run of its own");
    }
    if (s->cam != CAM_NONE) {
        return fail(s, "svcvv_vp3d: this run already has camera input for a model run");
    }
    if (s->o.engine != ENGINE_FIXED) {
        return fail(s, "svcvv_vp3d: vp3d is fixed point only: it needs engine fixed");
    }
    if (!luma || !out) {
        return fail(s, "svcvv_vp3d: NULL argument");
    }
    if (stride < (size_t)width) {
        return fail(s, "frame stride %zu is less than its width %d", stride, width);
    }
    if ((s->fw || s->fh) && (width != s->fw || height != s->fh)) {
        return fail(s, "frame is %d x %d: this run's frames are %d x %d", width, height, s->fw,
                    s->fh);
    }
    if (!s->vp3d) {
        vp3d_config_t c;
        if (width < 1 || height < 1 || width > VP3D_MAX_W || height > VP3D_MAX_H) {
            return fail(s, "frame of %d x %d: vp3d takes up to %d x %d", width, height,
                        VP3D_MAX_W, VP3D_MAX_H);
        }
        s->vp3d = malloc(sizeof *s->vp3d);
        if (!s->vp3d) {
            return fail(s, "out of memory");
        }
        vp3d_config_default(&c, (uint16_t)width, (uint16_t)height);
        if (s->o.vp3d_k > 0) { /* vp3d-decimate */
            c.k = (uint8_t)s->o.vp3d_k;
        }
        if (s->o.cam_k[0] > 0) { /* Q.4 pixels, as the model run rounds them */
            c.fx4 = (int32_t)llround(s->o.cam_k[0] * 16);
            c.fy4 = (int32_t)llround(s->o.cam_k[1] * 16);
            c.cx4 = (int32_t)llround(s->o.cam_k[2] * 16);
            c.cy4 = (int32_t)llround(s->o.cam_k[3] * 16);
        }
        if (vp3d_init(s->vp3d, &c) != VP3D_OK) {
            free(s->vp3d);
            s->vp3d = NULL;
            return fail(s, "vp3d refused a %d x %d frame (or the camera intrinsics)", width,
                        height);
        }
    }
    if (vp3d_frame(s->vp3d, luma, (uint32_t)stride, &r) != VP3D_OK) {
        return fail(s, "vp3d refused the frame");
    }
    out[0] = fxc_to(r.theta, FX_DEG_FRAC);
    out[1] = fxc_to(r.pitch, FX_DEG_FRAC);
    out[2] = fxc_to(r.conf, FX_UNIT_FRAC);
    out[3] = (r.flags & (VP3D_FLAG_NO_EST | VP3D_FLAG_INVALID)) ? 1.0 : 0.0;
    out[4] = fxc_to(r.theta_raw, FX_DEG_FRAC);
    out[5] = fxc_to(r.pitch_raw, FX_DEG_FRAC);
    out[6] = fxc_to(r.conf_raw, FX_UNIT_FRAC);
    for (i = 0; i < 3; i++) {
        out[7 + i] = fxc_to(r.u[i], FX_UNIT_FRAC);
    }
    out[10] = r.edges;
    out[11] = r.inliers;
    out[12] = r.flags;
    s->mode = MODE_VVP;
    s->fw = width;
    s->fh = height;
    return 0;
}

int svcvv_vvp(svcvv_t *s, const unsigned char *luma, int width, int height, size_t stride,
              double out[SVCVV_VVP_NOUT])
{
    int i;
    if (!s || usable(s) != 0) {
        return -1;
    }
    if ((s->mode != MODE_NONE && s->mode != MODE_VVP) || s->vp3d) {
        return fail(s, "svcvv_vvp: this run is a model run or svcvv_vp3d's; the predictor "
                    "alone needs a run of its own");
    }
    if (s->cam != CAM_NONE) {
        return fail(s, "svcvv_vvp: this run already has camera input for a model run");
    }
    if (!luma || !out) {
        return fail(s, "svcvv_vvp: NULL argument");
    }
    if (stride < (size_t)width) {
        return fail(s, "frame stride %zu is less than its width %d", stride, width);
    }
    if ((s->fw || s->fh) && (width != s->fw || height != s->fh)) {
        return fail(s, "frame is %d x %d: this run's frames are %d x %d", width, height, s->fw,
                    s->fh);
    }
    if (width < 1 || height < 1 || width > VVP_MAX_W || height > VVP_MAX_H ||
        width / s->o.decimate < 3 || height / s->o.decimate < 3) {
        return fail(s, "frame of %d x %d: frames are up to %d x %d with at least 3 x 3 "
                    "decimated pixels (decimate %d)", width, height, VVP_MAX_W, VVP_MAX_H,
                    s->o.decimate);
    }
    if (s->o.engine == ENGINE_FIXED) {
        vvp_result_t r;
        if (!s->vvp) {
            vvp_config_t c;
            s->vvp = malloc(sizeof *s->vvp);
            if (!s->vvp) {
                return fail(s, "out of memory");
            }
            vvp_config_default(&c, (uint16_t)width, (uint16_t)height);
            c.k = (uint8_t)s->o.decimate;
            c.border = (uint8_t)s->o.border;
            c.kernel = (uint8_t)s->o.vvp_kernel;
            c.bins = (uint8_t)s->o.vvp_bins;
            if (vvp_init(s->vvp, &c) != VVP_OK) {
                free(s->vvp);
                s->vvp = NULL;
                return fail(s, "the VVP refused a %d x %d frame", width, height);
            }
        }
        if (vvp_frame(s->vvp, luma, (uint32_t)stride, &r) != VVP_OK) {
            return fail(s, "the VVP refused the frame");
        }
        out[0] = fxc_to(r.theta, FX_DEG_FRAC);
        out[1] = fxc_to(r.theta_raw, FX_DEG_FRAC);
        out[2] = (r.flags & VVP_FLAG_NO_EDGES) ? 1.0 : 0.0;
        for (i = 0; i < 3; i++) {
            out[3 + i] = r.bin[i];
            out[6 + i] = ldexp((double)r.weight[i], -30);
        }
    } else {
        vvp_ref_out_t o;
        if (!s->setup) {
            vvp_ref_cfg_t c;
            ref_config(s, &c);
            vvp_ref_init(&s->ref, &c);
            s->setup = 1;
        }
        if (vvp_ref_frame(&s->ref, luma, width, height, stride, &o) != 0) {
            return fail(s, "the double VVP refused the frame (out of memory?)");
        }
        out[0] = o.theta;
        out[1] = o.theta_raw;
        out[2] = o.no_edges ? 1.0 : 0.0;
        for (i = 0; i < 3; i++) {
            out[3 + i] = o.bin[i];
            out[6 + i] = o.weight[i];
        }
    }
    s->mode = MODE_VVP;
    s->fw = width;
    s->fh = height;
    return 0;
}
