/*
 * The application loop; see app.h. Status rules (docs/can.md):
 *   INIT         fewer than 1000 steps (10 s) since the first sample
 *   IMU_STALE    the sample came more than 50 ms after the previous one,
 *                or starts a new time base after the clock went back
 *                (also counted in imu_errors)
 *   IMU_STUCK    f and w bit-identical for APP_IMU_STUCK_N samples in a row
 *                (counted once per run in imu_errors)
 *   CAM_NONE     no camera configured
 *   CAM_STALE    camera configured and no frame for more than 200 ms
 *   CAM_NO_EDGES the newest frame had no usable edges (theta_vv held)
 *   SATURATED    the model counted a saturation, or an IMU value was
 *                clamped to its Q format, since start
 *   NO_TILT      |f| < 1 m/s^2 at this step
 * SVC-VV not available (svcvv_na, CAN MSI_SVCVV 0xFFFF): no camera, no
 * frame yet, or none for more than 1 s (unless no_camera_vv is UPRIGHT).
 * Faults (docs/hal.md, "Faults"): a sample stamped at or before the previous
 * one is discarded (APP_DISCARDED, imu_errors), up to APP_IMU_RESYNC_N in a
 * row; the next is a new time base. A gap > APP_IMU_GAP_US counts one
 * imu_error; any gap only pauses the model (no catch-up, no restart). A
 * camera frame of a size the VVP cannot take, or aborted mid-frame
 * (HAL_FRAME_ABORT), is discarded and counted in cam_errors, theta_vv held;
 * a size change counts one cam_error and re-sizes the VVP.
 */
#include "app.h"

#define INIT_STEPS 1000u
#define IMU_PERIOD_US (1000000 / SVC_RATE_HZ)


void app_config_default(app_config_t *c)
{
    svc_params_default(&c->model);
    c->camera = 0;
    c->vvp_k = 2;
    c->vvp_border = VVP_BORDER_INTERIOR;
    c->vvp_kernel = VVP_KERNEL_SOBEL;
    c->vvp_bins = VVP_BINS_ROUND;
    c->can_base = MSI_CAN_BASE_DEFAULT;
    c->can_period_ms = 100;
    c->hb_period_ms = 1000;
    c->no_camera_vv = APP_NOCAM_VV_NA;
    c->vvp_method = APP_VVP_PAPER;
    c->cam_fx4 = c->cam_fy4 = c->cam_cx4 = c->cam_cy4 = 0;
    c->vp3d_k = 0;
}

int app_init(app_t *a, const app_config_t *c)
{
    a->cfg = *c;
    a->err = 0;
    if (c->vvp_method != APP_VVP_PAPER && (c->vvp_method != APP_VVP_VP3D || !APP_VP3D)) {
        a->err = c->vvp_method == APP_VVP_VP3D ? "vp3d is not built into this image (APP_VP3D)"
                                               : "loop configuration out of range";
        return -1;
    }
    if (c->vvp_method == APP_VVP_VP3D) {
        a->cfg.model.vv_scale = SVC_VV_3D; /* the visual vertical is 3D */
    }
    if (svc_init(&a->m, &a->cfg.model) != SVC_OK) {
        a->err = "model parameters out of range";
        return -1;
    }
    if (msi_can_init(&a->tx, c->can_base) != 0) {
        a->err = "CAN base identifier leaves no room for 4 frames below 0x800";
        return -1;
    }
    if (c->vvp_method == APP_VVP_VP3D && c->can_base > 0x7FFu - MSI_CAN_VV3D) {
        a->err = "CAN base identifier leaves no room for vp3d's VV3D frame (base + 4) below 0x800";
        return -1;
    }
    if (c->vvp_k < 1 || c->vvp_k > VVP_MAX_K || c->can_period_ms == 0 || c->hb_period_ms == 0 ||
        (c->vvp_kernel != VVP_KERNEL_SOBEL && c->vvp_kernel != VVP_KERNEL_SCHARR) ||
        (c->vvp_bins != VVP_BINS_ROUND && c->vvp_bins != VVP_BINS_FLOOR) ||
        (c->no_camera_vv != APP_NOCAM_VV_NA && c->no_camera_vv != APP_NOCAM_VV_UPRIGHT) ||
        c->vp3d_k > 8) {
        a->err = "loop configuration out of range";
        return -1;
    }
    a->theta_vv = (int32_t)90 << FX_DEG_FRAC;
    a->status = 0;
    a->svcvv_na = 0;
    a->st_latched = 0;
    a->vvp_no_edges = 0;
    a->vv_pitch = 0;
    a->vv_conf = 0;
    a->vv3[0] = 0;
    a->vv3[1] = FX_ONE_UNIT;
    a->vv3[2] = 0;
    a->vv3_new = 0;
    a->t_vv_us = 0;
    a->frames_est = 0;
    a->started = 0;
    a->idle_started = 0;
    a->cam_ready = 0;
    a->clamped_seen = 0;
    a->steps = a->frames = a->frames_no_edges = 0;
    a->imu_errors = a->cam_errors = a->tx_dropped = a->tx_sent = 0;
    a->imu_discarded = a->imu_resyncs = a->imu_gaps = a->imu_stuck_runs = 0;
    a->frames_aborted = a->frames_bad_size = a->cam_resizes = 0;
    a->imu_rejects = a->imu_stuck = 0;
    a->imu_same = 0;
    a->wdg_reset = 0;
    a->t_cam_us = 0;
    a->time_sat = 0;
    msdv_init(&a->msdv);
    return 0;
}

void app_note_watchdog_reset(app_t *a)
{
    a->wdg_reset = 1;
}

void app_note_camera_errors(app_t *a, uint32_t n)
{
    a->cam_errors = a->cam_errors > UINT32_MAX - n ? UINT32_MAX : a->cam_errors + n;
}

void app_note_imu_error(app_t *a)
{
    fx_count(&a->imu_errors);
}

void app_get_stats(const app_t *a, app_stats_t *s)
{
    s->steps = a->steps;
    s->frames = a->frames;
    s->frames_no_edges = a->frames_no_edges;
    s->imu_errors = a->imu_errors;
    s->cam_errors = a->cam_errors;
    s->tx_sent = a->tx_sent;
    s->tx_dropped = a->tx_dropped;
    s->wdg_reset = a->wdg_reset;
}

const char *app_error(const app_t *a)
{
    return a->err;
}

/* Read and drop the rows of a frame the VVP cannot take: 0, or -1 on HAL_ERR. */
static int camera_skip(const hal_t *h, uint32_t rows)
{
    const uint8_t *row;
    for (; rows > 0; rows--) {
        int rc = h->cam_row(h->ctx, &row);
        if (rc == HAL_FRAME_ABORT) {
            return 0;
        }
        if (rc != HAL_OK) {
            return -1;
        }
    }
    return 0;
}

#if APP_VP3D
/* APP_VVP_VP3D: every camera frame stamped at or before t through vp3d. A
 * frame with an estimate (vp3d_result_t flags without NO_EST) sets the held
 * theta_vv, pitch, confidence and 3D vertical; one without holds them (and
 * sets vvp_no_edges); svcvv_na() reports n/a once none came for
 * APP_CAM_VV_US. Faults as camera_until. */
static int camera_until_vp3d(app_t *a, const hal_t *h, int64_t t)
{
    hal_cam_frame_t fr;
    int rc;
    while ((rc = h->cam_begin(h->ctx, t, &fr)) == HAL_OK) {
        vp3d_result_t r;
        uint32_t i;
        int rr = HAL_OK;
        if (!a->cam_ready || fr.width != a->vv.vp3d.c.width || fr.height != a->vv.vp3d.c.height) {
            vp3d_config_t vc;
            vp3d_config_default(&vc, fr.width, fr.height);
            if (a->cfg.cam_fx4 > 0) { /* calibrated intrinsics */
                vc.fx4 = a->cfg.cam_fx4;
                vc.fy4 = a->cfg.cam_fy4;
                vc.cx4 = a->cfg.cam_cx4;
                vc.cy4 = a->cfg.cam_cy4;
            }
            if (a->cfg.vp3d_k > 0) { /* the run's own decimation */
                vc.k = a->cfg.vp3d_k;
            }
            if (vp3d_init(&a->vv.vp3d, &vc) != VP3D_OK) {
                fx_count(&a->frames_bad_size);
                fx_count(&a->cam_errors);
                if (camera_skip(h, fr.height) != 0) {
                    return -1;
                }
                continue;
            }
            if (a->cam_ready) {
                fx_count(&a->cam_resizes);
                fx_count(&a->cam_errors);
            }
            a->cam_ready = 1;
        }
        vp3d_frame_begin(&a->vv.vp3d);
        for (i = 0; i < fr.height; i++) {
            const uint8_t *row;
            rr = h->cam_row(h->ctx, &row);
            if (rr != HAL_OK) {
                break;
            }
            vp3d_row(&a->vv.vp3d, row);
        }
        if (rr == HAL_FRAME_ABORT) {
            fx_count(&a->frames_aborted);
            fx_count(&a->cam_errors);
            continue;
        }
        if (rr != HAL_OK) {
            return -1;
        }
        if (vp3d_frame_end(&a->vv.vp3d, &r) != VP3D_OK) {
            a->err = "camera frame incomplete";
            return -1;
        }
        a->vvp_no_edges = (r.flags & (VP3D_FLAG_NO_EST | VP3D_FLAG_INVALID)) ? 1u : 0u;
        if (!(r.flags & VP3D_FLAG_INVALID) && !(r.flags & VP3D_FLAG_NO_EST)) {
            a->theta_vv = r.theta;
            a->vv_pitch = r.pitch;
            a->vv_conf = r.conf;
            vp3d_cam_to_head(r.u, a->vv3);
            a->vv3_new = 1;
            a->t_vv_us = fr.t_us;
            fx_count(&a->frames_est);
        }
        a->t_cam_us = fr.t_us;
        fx_count(&a->frames);
        if (a->vvp_no_edges) {
            fx_count(&a->frames_no_edges);
        }
    }
    return rc == HAL_ERR ? -1 : 0;
}
#endif

/* Run every camera frame stamped at or before t through the VVP. */
static int camera_until(app_t *a, const hal_t *h, int64_t t)
{
    hal_cam_frame_t fr;
    int rc;
    while ((rc = h->cam_begin(h->ctx, t, &fr)) == HAL_OK) {
        vvp_result_t r;
        uint32_t i;
        int rr = HAL_OK;
        if (!a->cam_ready || fr.width != a->vv.vvp.c.width || fr.height != a->vv.vvp.c.height) {
            vvp_config_t vc;
            int32_t keep = a->cam_ready ? a->vv.vvp.theta : a->theta_vv;
            vvp_config_default(&vc, fr.width, fr.height);
            vc.k = a->cfg.vvp_k;
            vc.border = a->cfg.vvp_border;
            vc.kernel = a->cfg.vvp_kernel;
            vc.bins = a->cfg.vvp_bins;
            if (vvp_init(&a->vv.vvp, &vc) != VVP_OK) {
                /* too big or too small for the VVP: dropped, counted, the
                 * previous size (if any) stays configured, theta_vv held */
                fx_count(&a->frames_bad_size);
                fx_count(&a->cam_errors);
                if (camera_skip(h, fr.height) != 0) {
                    return -1;
                }
                continue;
            }
            if (a->cam_ready) { /* size changed mid-stream */
                fx_count(&a->cam_resizes);
                fx_count(&a->cam_errors);
            }
            a->vv.vvp.theta = keep;
            a->cam_ready = 1;
        }
        vvp_frame_begin(&a->vv.vvp);
        for (i = 0; i < fr.height; i++) {
            const uint8_t *row;
            rr = h->cam_row(h->ctx, &row);
            if (rr != HAL_OK) {
                break;
            }
            vvp_row(&a->vv.vvp, row);
        }
        if (rr == HAL_FRAME_ABORT) { /* live camera lost the frame: drop it */
            fx_count(&a->frames_aborted);
            fx_count(&a->cam_errors);
            continue;
        }
        if (rr != HAL_OK) {
            return -1;
        }
        if (vvp_frame_end(&a->vv.vvp, &r) != VVP_OK) {
            a->err = "camera frame incomplete";
            return -1;
        }
        a->theta_vv = r.theta;
        a->vvp_no_edges = (r.flags & VVP_FLAG_NO_EDGES) ? 1u : 0u;
        a->t_cam_us = fr.t_us;
        fx_count(&a->frames);
        if (a->vvp_no_edges) {
            fx_count(&a->frames_no_edges);
        }
    }
    return rc == HAL_ERR ? -1 : 0;
}

void app_visual_vertical(app_t *a, int64_t t_us, int32_t theta_vv)
{
    a->theta_vv = theta_vv;
    a->vvp_no_edges = 0;
    a->t_cam_us = t_us;
    fx_count(&a->frames);
}

static void send(app_t *a, const hal_t *h, int kind, const msi_can_signals_t *s,
                 const msi_can_health_t *hl, int64_t t)
{
    can_frame_t f;
    int rc;
    msi_can_encode(&a->tx, kind, s, hl, &f);
    rc = h->can_send(h->ctx, &f, t);
    if (rc == HAL_OK) {
        fx_count(&a->tx_sent);
    } else {
        fx_count(&a->tx_dropped); /* full, bus-off or error: never block */
    }
}

/* Time arithmetic on the ports' stamps saturates (model/fx.h), counted in
 * time_sat: a garbage stamp (a corrupted register, a port bug) may sit
 * anywhere in int64, and a signed overflow would be undefined behaviour.
 * Within the +-2^62 us (146,000 years) of any real clock these are the
 * plain + and -. */
/* The first point of the grid next + n * period after t (next <= t): O(1),
 * so a time stamp jumping ahead by hours costs one division. */
static int64_t next_due(int64_t next, int64_t t, uint16_t period_ms, uint32_t *sat)
{
    int64_t p = (int64_t)period_ms * 1000;
    int64_t n = fx_sub64(t, next, sat) / p + 1; /* >= 1 */
    if (n > INT64_MAX / p) {
        fx_count(sat);
        return INT64_MAX;
    }
    return fx_add64(next, n * p, sat);
}

/* HEARTBEAT if due at time t. */
static void heartbeat(app_t *a, const hal_t *h, int64_t t)
{
    msi_can_health_t hl;
    if (t >= a->next_hb_us) {
        /* whole seconds since start, clamped (not wrapped) to 32 bits after
         * 136 years; the CAN encoder clamps it again to u24 (194 days) */
        int64_t up = fx_sub64(t, a->t_start_us, &a->time_sat) / 1000000;
        hl.uptime_s = up < 0 ? 0u : (up > (int64_t)UINT32_MAX ? UINT32_MAX : (uint32_t)up);
        hl.tx_dropped = a->tx_dropped;
        hl.imu_errors = a->imu_errors;
        hl.cam_errors = a->cam_errors;
        hl.wdg_reset = a->wdg_reset;
        send(a, h, MSI_CAN_HEARTBEAT, 0, &hl, t);
        a->next_hb_us = next_due(a->next_hb_us, t, a->cfg.hb_period_ms, &a->time_sat);
    }
}

/* The head's pitch of the last step, Q9.22 deg: asin(g_z / |g|) of the
 * gravity estimate (up), as atan2(g_z, |(g_x, g_y)|); + head pitched down
 * (docs/can.md, VV3D: the CSV's theta_g_pitch, which the host computes in
 * double, agrees within the CAN signal's 0.01 deg). */
static int32_t g_pitch(const app_t *a)
{
    const int32_t *g = a->out.g;
    uint64_t h2 = (uint64_t)((int64_t)g[0] * g[0]) + (uint64_t)((int64_t)g[1] * g[1]);
    return fx_ang_to_deg(fx_atan2(g[2], (int32_t)fx_isqrt64(h2)));
}

/* The frames due at time t (the step's sample time; on a live port whose
 * IMU went silent, the port's clock), with the last step's values. */
static void can_schedule(app_t *a, const hal_t *h, int64_t t)
{
    msi_can_signals_t s;
    if (t >= a->next_can_us) {
        s.msi[0] = a->out.msi[0];
        s.msi[1] = a->out.msi[1];
        s.theta_vv = a->theta_vv;
        s.theta_g = svc_theta_g(&a->out);
        s.dv[0] = a->out.dv_norm[0];
        s.dv[1] = a->out.dv_norm[1];
        s.msdv = msdv_value(&a->msdv);
        s.status = (uint8_t)(a->status | a->st_latched);
        s.svcvv_na = a->svcvv_na;
        /* MSI last: a receiver acting on it has this cycle's other two */
        send(a, h, MSI_CAN_ANGLES, &s, 0, t);
        send(a, h, MSI_CAN_CONFLICT, &s, 0, t);
        if (a->cfg.vvp_method == APP_VVP_VP3D) { /* VV3D: vp3d only (docs/can.md) */
            s.vv_pitch = a->vv_pitch;
            s.g_pitch = g_pitch(a);
            s.vv_conf = a->vv_conf;
            s.vv_na = !a->cfg.camera || a->frames_est == 0 ||
                      fx_sub64(a->t_us, a->t_vv_us, &a->time_sat) > APP_CAM_VV_US;
            send(a, h, MSI_CAN_VV3D, &s, 0, t);
        }
        send(a, h, MSI_CAN_MSI, &s, 0, t);
        a->st_latched = 0; /* reported (or counted as dropped) */
        a->next_can_us = next_due(a->next_can_us, t, a->cfg.can_period_ms, &a->time_sat);
    }
    heartbeat(a, h, t);
}

/* A live port has no sample now (HAL_NONE) and its clock says `now`. The bus
 * must not fall silent with the IMU: before the first sample only HEARTBEAT
 * goes out (uptime from the first call; no model values exist yet); once the
 * last sample is more than 50 ms old, the schedule goes on with the last
 * step's values and ST_IMU_STALE, until samples come back. */
static void imu_silent(app_t *a, const hal_t *h, int64_t now)
{
    if (!a->started) {
        if (!a->idle_started) {
            a->idle_started = 1;
            a->t_start_us = now;
            a->next_hb_us = now;
        }
        heartbeat(a, h, now);
        return;
    }
    if (fx_sub64(now, a->t_us, &a->time_sat) > APP_IMU_STALE_US) {
        a->st_latched |= MSI_ST_IMU_STALE;
        can_schedule(a, h, now);
    }
}

/* Move the loop's time base by d (after the sample clock went back). */
static void time_shift(app_t *a, int64_t d)
{
    a->t_us = fx_add64(a->t_us, d, &a->time_sat);
    a->t_start_us = fx_add64(a->t_start_us, d, &a->time_sat);
    a->t_cam_us = fx_add64(a->t_cam_us, d, &a->time_sat);
    a->next_can_us = fx_add64(a->next_can_us, d, &a->time_sat);
    a->next_hb_us = fx_add64(a->next_hb_us, d, &a->time_sat);
}

/* Stuck IMU: f and w bit-identical to the previous sample APP_IMU_STUCK_N
 * times in a row (a frozen sensor or bus); one imu_error per run. */
static void stuck_check(app_t *a, const hal_imu_sample_t *s)
{
    int same = a->steps > 0, i;
    for (i = 0; i < 3; i++) {
        same = same && s->f[i] == a->imu_last[i] && s->w[i] == a->imu_last[3 + i];
        a->imu_last[i] = s->f[i];
        a->imu_last[3 + i] = s->w[i];
    }
    if (!same) {
        a->imu_same = 0;
        a->imu_stuck = 0;
    } else if (a->imu_same < UINT16_MAX) {
        a->imu_same++;
        if (a->imu_same + 1u >= APP_IMU_STUCK_N && !a->imu_stuck) {
            a->imu_stuck = 1;
            fx_count(&a->imu_stuck_runs);
            fx_count(&a->imu_errors);
        }
    }
}

/* A sample stamped at or before the last one: discarded (APP_DISCARDED) up
 * to APP_IMU_RESYNC_N in a row, then taken as a new time base (0). */
static inline int time_order(app_t *a, const hal_imu_sample_t *s)
{
    int64_t expected;
    if (!a->started || s->t_us > a->t_us) {
        return 0;
    }
    if (a->imu_rejects < APP_IMU_RESYNC_N) { /* duplicate or out of order */
        a->imu_rejects++;
        fx_count(&a->imu_discarded);
        fx_count(&a->imu_errors);
        return APP_DISCARDED;
    }
    /* still going back: the clock jumped. New time base, as if this
     * sample came one period after each rejected one (a gap, so
     * IMU_STALE below and CAN frames due at once). */
    expected = fx_add64(a->t_us, (int64_t)(a->imu_rejects + 1) * IMU_PERIOD_US, &a->time_sat);
    time_shift(a, fx_sub64(s->t_us, expected, &a->time_sat));
    fx_count(&a->imu_resyncs);
    return 0;
}

/* First sample: start the models and the schedules (APP_ERR if |f| is too
 * small). Later ones: count a gap, and add MSI_ST_IMU_STALE to *st for a
 * long one. 0 or APP_ERR. */
static inline int start_or_gap(app_t *a, const hal_imu_sample_t *s, uint8_t *st)
{
    int64_t gap;
    if (!a->started) {
        if (svc_start(&a->m, s->f, a->theta_vv) != SVC_OK) {
            a->err = "first IMU sample has |f| < 1 m/s^2: no initial gravity direction";
            return APP_ERR;
        }
        a->started = 1;
        a->next_can_us = s->t_us;
        if (!a->idle_started) { /* else uptime and heartbeats go on from then */
            a->t_start_us = s->t_us;
            a->next_hb_us = s->t_us;
        }
        return 0;
    }
    gap = fx_sub64(s->t_us, a->t_us, &a->time_sat);
    if (gap > APP_IMU_GAP_US) { /* a sample or more missing */
        fx_count(&a->imu_errors);
        fx_count(&a->imu_gaps);
    }
    if (gap > APP_IMU_STALE_US) {
        *st |= MSI_ST_IMU_STALE;
    }
    return 0;
}

/* One step of both models and the MSDV on the accepted sample s. */
static inline void models_step(app_t *a, const hal_imu_sample_t *s)
{
    svc_input_t in;
    int i;
    for (i = 0; i < 3; i++) {
        in.f[i] = s->f[i];
        in.w[i] = s->w[i];
    }
    in.theta_vv = a->theta_vv;
    if (a->vv3_new) { /* vp3d: the newest 3D estimate, held from this step on */
        svc_set_vv3(&a->m, a->vv3);
        a->vv3_new = 0;
    }
    svc_step(&a->m, &in, &a->out);
    msdv_step(&a->msdv, in.f, a->out.g); /* vertical: f along the model's g */
    fx_count(&a->steps);
}

/* The MSI_ST_* flags of the step at sample time t (see the top of the file). */
static inline uint8_t step_status(app_t *a, int64_t t, uint8_t st)
{
    if (a->steps <= INIT_STEPS) {
        st |= MSI_ST_INIT;
    }
    if (!a->cfg.camera) {
        st |= MSI_ST_CAM_NONE;
    } else if (a->frames == 0 || fx_sub64(t, a->t_cam_us, &a->time_sat) > APP_CAM_STALE_US) {
        st |= MSI_ST_CAM_STALE;
    }
    if (a->vvp_no_edges) {
        st |= MSI_ST_CAM_NO_EDGES;
    }
    if (svc_saturations(&a->m) != 0 || msdv_saturations(&a->msdv) != 0 || a->clamped_seen) {
        st |= MSI_ST_SATURATED;
    }
    if (a->out.flags & SVC_FLAG_NO_TILT) {
        st |= MSI_ST_NO_TILT;
    }
    if (a->imu_stuck) {
        st |= MSI_ST_IMU_STUCK;
    }
    return st;
}

/* The SVC-VV MSI of the step at sample time t is not available: no live
 * camera (no frame yet, or the newest more than APP_CAM_VV_US old). */
static inline uint8_t svcvv_na(app_t *a, int64_t t)
{
    if (a->cfg.no_camera_vv == APP_NOCAM_VV_UPRIGHT) {
        return 0;
    }
    if (a->cfg.vvp_method == APP_VVP_VP3D) { /* the estimate held for APP_CAM_VV_US */
        return !a->cfg.camera || a->frames_est == 0 ||
               fx_sub64(t, a->t_vv_us, &a->time_sat) > APP_CAM_VV_US;
    }
    return !a->cfg.camera || a->frames == 0 ||
           fx_sub64(t, a->t_cam_us, &a->time_sat) > APP_CAM_VV_US;
}

int app_poll(app_t *a, const hal_t *h)
{
    hal_imu_sample_t s;
    int rc = h->imu_read(h->ctx, &s);
    uint8_t st = 0;

    if (rc == HAL_NONE) {
        if (h->now_us) {
            imu_silent(a, h, h->now_us(h->ctx));
        }
        return APP_IDLE;
    }
    if (rc == HAL_END) {
        return APP_END;
    }
    if (rc != HAL_OK) {
        return APP_ERR;
    }
    if (time_order(a, &s) == APP_DISCARDED) {
        return APP_DISCARDED;
    }
#if APP_VP3D
    if (a->cfg.camera && a->cfg.vvp_method == APP_VVP_VP3D) {
        if (camera_until_vp3d(a, h, s.t_us) != 0) {
            return APP_ERR;
        }
    } else
#endif
    if (a->cfg.camera && camera_until(a, h, s.t_us) != 0) {
        return APP_ERR;
    }
    if (start_or_gap(a, &s, &st) != 0) {
        return APP_ERR;
    }
    a->imu_rejects = 0;
    a->t_us = s.t_us;
    stuck_check(a, &s);
    if (s.clamped) {
        fx_count(&a->imu_errors);
        a->clamped_seen = 1;
    }
    models_step(a, &s);
    a->status = step_status(a, s.t_us, st);
    a->svcvv_na = svcvv_na(a, s.t_us);
    a->st_latched |= (uint8_t)(a->status & (MSI_ST_IMU_STALE | MSI_ST_NO_TILT));
    can_schedule(a, h, a->t_us);
    return APP_STEPPED;
}
