/*
 * The firmware's application loop: the same code on the board and in the
 * host simulation (msisim), driven through a hal_t.
 *
 * Each IMU sample steps both models (model/svc.h) once (10 ms). Before the
 * step, every camera frame stamped at or before the sample's time is run
 * through the visual-vertical predictor (model/vvp.h) row by row, so the
 * newest frame's theta_vv holds until the next one (zero-order hold). On a
 * fixed schedule of sample time the CAN frames of firmware/can_msi.h go
 * out; a full queue or bus-off drops the frame and counts it, never
 * blocking the loop.
 *
 * No allocation, no I/O except through the HAL.
 */
#ifndef FIRMWARE_APP_H
#define FIRMWARE_APP_H

#include <stdint.h>

#include "hal.h"
#include "../model/msdv.h"
#include "../model/svc.h"
#include "../model/vvp.h"
#include "can_msi.h"

/* 1: the loop carries the second VVP, model/vp3d.h (app_config_t.vvp_method
 * APP_VVP_VP3D). The host always has it; the board images when built with
 * FW_DEFS=-DFW_VVP_METHOD=1 (firmware/build_options.h), with vp3d's board
 * sizes (model/vp3d.h: 160 x 120, 13,080 bytes, sharing app_t.vv with
 * Algorithm 1's vvp_t: a run uses one of them; docs/performance.md). */
#ifndef APP_VP3D
#if (defined(__arm__) || defined(__thumb__)) && !(defined(FW_VVP_METHOD) && FW_VVP_METHOD == 1)
#define APP_VP3D 0
#else
#define APP_VP3D 1
#endif
#endif
#if APP_VP3D
#include "../model/vp3d.h"
#endif

/* Visual-vertical predictor of the loop (app_config_t.vvp_method). */
enum {
    APP_VVP_PAPER = 0, /* Algorithm 1 (model/vvp.h), image-plane roll (default) */
    APP_VVP_VP3D = 1   /* model/vp3d.h: roll and pitch, entering SVC-VV as a 3D
                        * vector (the model's vv_scale becomes SVC_VV_3D) */
};

typedef struct {
    svc_params_t model;   /* svc_params_default() */
    uint8_t camera;       /* 1: the HAL has a camera */
    uint8_t vvp_k;        /* decimation 1..8 */
    uint8_t vvp_border;   /* VVP_BORDER_* */
    uint8_t vvp_kernel;   /* VVP_KERNEL_* (default Sobel; docs/vvp.md) */
    uint8_t vvp_bins;     /* VVP_BINS_* (default round; docs/vvp.md) */
    uint16_t can_base;    /* first of the 4 identifiers (default 0x4D0) */
    uint16_t can_period_ms; /* MSI/ANGLES/CONFLICT period (default 100) */
    uint16_t hb_period_ms;  /* HEARTBEAT period (default 1000) */
    uint8_t no_camera_vv;   /* APP_NOCAM_VV_* (default NA) */
    uint8_t vvp_method;     /* APP_VVP_* (default PAPER) */
    /* APP_VVP_VP3D: camera intrinsics at the frame's full resolution, Q.4
     * pixels (vp3d_config_t); cam_fx4 = 0 (default): vp3d's own 60 deg
     * horizontal field of view, principal point at the centre */
    int32_t cam_fx4, cam_fy4, cam_cx4, cam_cy4;
    /* APP_VVP_VP3D: vp3d's decimation k, 1..8 (VP3D_MAX_K); 0 (default):
     * vp3d's own choice (vp3d_config_default: 1 below 400 columns, else 2
     * or more; docs/vvp.md "vp3d"). A frame whose decimated width passes
     * VP3D_MAX_WD is refused as a bad size. */
    uint8_t vp3d_k;
} app_config_t;

/* The SVC-VV MSI without a live camera (no frame yet, none for more than
 * APP_CAM_VV_US, or no camera configured): the model keeps running on the
 * held theta_vv (90 deg before the first frame), only its report changes. */
enum {
    APP_NOCAM_VV_NA = 0,     /* not available (CSV empty, CAN 0xFFFF; default) */
    APP_NOCAM_VV_UPRIGHT = 1 /* reported as computed with the held theta_vv
                              * (upright room without a camera), as the
                              * paper's offline runs report it */
};

enum {
    APP_STEPPED = 0, /* one sample consumed, outputs in app_t.out */
    APP_IDLE = 1,    /* nothing to do (live ports) */
    APP_END = 2,     /* replay finished */
    APP_DISCARDED = 3, /* one sample consumed and rejected (duplicate or
                        * earlier time stamp): no step, no CAN; counted */
    APP_ERR = -1     /* HAL error (hal->last_error) or model start refused */
};

typedef struct {
    app_config_t cfg;
    svc_t m;
    msdv_t msdv;            /* ISO 2631-1 MSDV_z, one step per model step */
    union {                 /* the visual-vertical predictor of cfg.vvp_method:
                             * one per run, so they share their memory */
        vvp_t vvp;          /* APP_VVP_PAPER */
#if APP_VP3D
        vp3d_t vp3d;        /* APP_VVP_VP3D */
#endif
    } vv;
    msi_can_tx_t tx;
    /* outputs of the last step */
    svc_output_t out;
    int32_t theta_vv;       /* Q9.22 deg, held camera value (90 without) */
    uint8_t status;         /* MSI_ST_* of the last step */
    uint8_t svcvv_na;       /* 1: the last step's SVC-VV MSI is not available
                             * (app_config_t.no_camera_vv) */
    uint8_t st_latched;     /* IMU_STALE / NO_TILT seen at any step since the
                             * last MSI frame: sent in the next one, so a
                             * one-step event is never lost between frames */
    uint8_t vvp_no_edges;   /* last frame had no usable edges (vp3d: no
                             * estimate) */
    /* APP_VVP_VP3D: the held estimate (from the newest frame that gave one) */
    int32_t vv_pitch;       /* Q9.22 deg, + camera looking down (0 before) */
    int32_t vv_conf;        /* Q2.30, 0..1 (0 before) */
    int32_t vv3[3];         /* Q2.30 head-frame unit visual vertical */
    uint8_t vv3_new;        /* vv3 changed: svc_set_vv3 at the next step */
    int64_t t_vv_us;        /* time of the newest frame with an estimate */
    uint32_t frames_est;    /* frames that gave an estimate */
    /* timing */
    int64_t t_us, t_start_us, t_cam_us; /* last sample, first, last frame */
    int64_t next_can_us, next_hb_us;
    uint8_t started, cam_ready;
    uint8_t idle_started;   /* a live port's clock was seen before the first sample */
    uint8_t clamped_seen;   /* an IMU value was clamped since start */
    /* IMU fault detection (docs/hal.md, "Faults") */
    uint8_t imu_rejects;    /* consecutive samples discarded (time not increasing) */
    uint8_t imu_stuck;      /* the stuck run reached APP_IMU_STUCK_N */
    uint16_t imu_same;      /* samples bit-identical to the previous one, in a row */
    int32_t imu_last[6];    /* f, w of the previous accepted sample */
    uint8_t wdg_reset;      /* app_note_watchdog_reset() was called
                             * (HEARTBEAT WDG_RESET); 0 on the host */
    /* counters (saturating) */
    uint32_t steps, frames, frames_no_edges;
    uint32_t imu_errors, cam_errors, tx_dropped, tx_sent;
    uint32_t imu_discarded, imu_resyncs, imu_gaps, imu_stuck_runs; /* in imu_errors */
    uint32_t frames_aborted, frames_bad_size, cam_resizes;         /* in cam_errors */
    uint32_t time_sat;      /* time arithmetic saturated (stamps > 2^62 us apart) */
    const char *err; /* the loop's own reason for APP_ERR (NULL: see HAL) */
} app_t;

/* Fault thresholds (docs/hal.md, "Faults"). */
#define APP_IMU_GAP_US 15000     /* > 1.5 periods: a sample is missing (counted) */
#define APP_IMU_STALE_US 50000   /* > 50 ms: also MSI_ST_IMU_STALE */
#define APP_IMU_RESYNC_N 10      /* after 10 rejected samples in a row, the
                                  * 11th is taken as a new time base */
#define APP_IMU_STUCK_N 20       /* bit-identical f and w for 20 samples (200 ms) */
#define APP_CAM_STALE_US 200000  /* no frame for > 200 ms: MSI_ST_CAM_STALE */
#define APP_CAM_VV_US 1000000    /* no frame for > 1 s: SVC-VV not available;
                                  * with vp3d, no frame with an estimate for
                                  * > 1 s (the estimate is held until then) */

/* Defaults: paper parameters, no camera, k = 2, interior, Sobel, round
 * bins, base 0x4D0,
 * 100 ms / 1000 ms, SVC-VV not available without a live camera. */
void app_config_default(app_config_t *c);

/* Check the configuration (model parameters, CAN base, VVP options).
 * 0 or -1. */
int app_init(app_t *a, const app_config_t *c);

/* Consume at most one IMU sample (and the camera frames due before it),
 * step the models, send the CAN frames that are due. */
int app_poll(app_t *a, const hal_t *h);

/* ---- Faults a port detects itself (call after app_init, which clears
 * them). The ports report through these, never through app_t's fields. */

/* The part started after a watchdog reset: every HEARTBEAT from now on
 * carries WDG_RESET, until the next app_init. */
void app_note_watchdog_reset(app_t *a);

/* n camera frames the port lost before the loop saw them (DMA overrun,
 * sync lost): added to cam_errors (HEARTBEAT CAM_ERRORS), saturating at
 * UINT32_MAX. */
void app_note_camera_errors(app_t *a, uint32_t n);

/* One IMU fault the port saw without a sample (e.g. the sensor's start-up
 * failed): one more imu_error (HEARTBEAT IMU_ERRORS), saturating. */
void app_note_imu_error(app_t *a);

/* A visual vertical measured outside the loop (a camera processor of its
 * own, or libsvcvv's svcvv_theta_vv(): a VVP run elsewhere), taken exactly
 * as a frame's result at t_us: theta_vv (Q9.22 deg, docs/interfaces.md
 * section 1) holds from the next step on, the frame counters and the
 * camera's time advance, no_edges clears. Call between app_poll()s, before
 * the step of the first sample at or after t_us; cfg.camera must be 1 for
 * the camera status bits to read it. */
void app_visual_vertical(app_t *a, int64_t t_us, int32_t theta_vv);

/* ---- Read-only view for the ports' logs and the host tools. */

/* The loop's counters since app_init; each saturates at UINT32_MAX. */
typedef struct {
    uint32_t steps;           /* model steps (one per accepted 10 ms IMU sample) */
    uint32_t frames;          /* camera frames run through the VVP */
    uint32_t frames_no_edges; /* of those, frames without usable edges */
    uint32_t imu_errors;      /* IMU faults, the port's included (HEARTBEAT) */
    uint32_t cam_errors;      /* camera faults, the port's included (HEARTBEAT) */
    uint32_t tx_sent;         /* CAN frames the HAL accepted */
    uint32_t tx_dropped;      /* CAN frames dropped: full queue, bus-off, error */
    uint8_t wdg_reset;        /* 1: app_note_watchdog_reset() was called */
} app_stats_t;

/* Copy the counters into *s. */
void app_get_stats(const app_t *a, app_stats_t *s);

/* The loop's own reason for its last APP_ERR (a constant string), or NULL
 * when the HAL failed: then h->last_error(h->ctx) has the reason. */
const char *app_error(const app_t *a);

#endif
