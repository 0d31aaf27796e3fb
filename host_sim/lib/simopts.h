/*
 * The model's settings, one table for every front end: msisim's and
 * msistudy's options, libsvcvv's svcvv_set() names (and so the Python and
 * Octave bindings'), their --help lines and docs. A new setting is one row
 * in simopts.c (and its field here). docs/interfaces.md section 8.
 */
#ifndef HOST_SIM_SIMOPTS_H
#define HOST_SIM_SIMOPTS_H

#include "../../model/vvp.h"
#include "../io/imu_stream.h"
#include "../io/opt.h"
#include "../ref/engine.h"

/* The settings (what msisim and a libsvcvv run are configured with). */
typedef struct {
    engine_kind_t engine;
    engine_opts_t eo;          /* gravity, vv_scale, hill_n, cf_alpha */
    int decimate;              /* VVP decimation k, 1..VVP_MAX_K */
    int border;                /* VVP_BORDER_* */
    int vvp_kernel, vvp_bins;  /* VVP_KERNEL_*, VVP_BINS_* */
    int vvp_method;            /* APP_VVP_* (firmware/app.h): paper or vp3d */
    int vp3d_k;                /* vp3d's decimation 1..8, 0: its own (app_config_t.vp3d_k) */
    double cam_k[4];           /* libsvcvv camera-intrinsics fx, fy, cx, cy (pixels of
                                * the full frame; fx 0: none, vp3d's 60 deg default) */
    int no_camera_vv;          /* APP_NOCAM_VV_* (firmware/app.h) */
    int camera;                /* libsvcvv: 0 auto, 1 on, 2 off */
    imu_stream_opts_t so;      /* resample, strict, gravity_check from the table */
} simopts_t;

/* Scope bits of the rows: which front end takes the option. */
#define SIMOPT_CLI 1u   /* msisim --NAME */
#define SIMOPT_LIB 2u   /* svcvv_set(NAME) */
#define SIMOPT_STUDY 4u /* msistudy --NAME (passed on to msisim) */

/* The table (ends with a row whose name is NULL). */
extern const opt_t simopts[];

/* The defaults: engine_opts_default and imu_stream_opts_default, then
 * every row's default (so a setting one front end lacks keeps the value
 * the other documents); so.prog = prog. */
void simopts_default(simopts_t *s, const char *prog);

#endif
