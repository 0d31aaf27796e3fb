/*
 * The application loop; see app.h. Status rules (docs/can.md):
 *   INIT         fewer than 1000 steps (10 s) since the first sample
 *   IMU_STALE    the sample came more than 50 ms after the previous one
 *                (also counted in imu_errors)
 *   CAM_NONE     no camera configured
 *   CAM_STALE    camera configured and no frame for more than 200 ms
 *   CAM_NO_EDGES the newest frame had no usable edges (theta_vv held)
 *   SATURATED    the model counted a saturation, or an IMU value was
 *                clamped to its Q format, since start
 *   NO_TILT      |f| < 1 m/s^2 at this step
 */
#include "app.h"

#define INIT_STEPS 1000u
#define IMU_STALE_US 50000
#define CAM_STALE_US 200000

static void inc(uint32_t *c)
{
    if (*c != UINT32_MAX) {
        (*c)++;
    }
}

void app_config_default(app_config_t *c)
{
    svc_params_default(&c->model);
    c->camera = 0;
    c->vvp_k = 2;
    c->vvp_border = VVP_BORDER_INTERIOR;
    c->can_base = MSI_CAN_BASE_DEFAULT;
    c->can_period_ms = 100;
    c->hb_period_ms = 1000;
}

int app_init(app_t *a, const app_config_t *c)
{
    a->cfg = *c;
    a->err = 0;
    if (svc_init(&a->m, &c->model) != SVC_OK) {
        a->err = "model parameters out of range";
        return -1;
    }
    if (msi_can_init(&a->tx, c->can_base) != 0) {
        a->err = "CAN base identifier leaves no room for 4 frames below 0x800";
        return -1;
    }
    if (c->vvp_k < 1 || c->vvp_k > VVP_MAX_K || c->can_period_ms == 0 || c->hb_period_ms == 0) {
        a->err = "loop configuration out of range";
        return -1;
    }
    a->theta_vv = (int32_t)90 << FX_DEG_FRAC;
    a->status = 0;
    a->vvp_no_edges = 0;
    a->started = 0;
    a->cam_ready = 0;
    a->clamped_seen = 0;
    a->steps = a->frames = a->frames_no_edges = 0;
    a->imu_errors = a->cam_errors = a->tx_dropped = a->tx_sent = 0;
    a->t_cam_us = 0;
    return 0;
}

/* Run every camera frame stamped at or before t through the VVP. */
static int camera_until(app_t *a, const hal_t *h, int64_t t)
{
    hal_cam_frame_t fr;
    int rc;
    while ((rc = h->cam_begin(h->ctx, t, &fr)) == HAL_OK) {
        vvp_result_t r;
        uint32_t i;
        if (!a->cam_ready || fr.width != a->vvp.c.width || fr.height != a->vvp.c.height) {
            vvp_config_t vc;
            int32_t keep = a->cam_ready ? a->vvp.theta : a->theta_vv;
            vvp_config_default(&vc, fr.width, fr.height);
            vc.k = a->cfg.vvp_k;
            vc.border = a->cfg.vvp_border;
            if (vvp_init(&a->vvp, &vc) != VVP_OK) {
                a->err = "camera frame size outside the visual-vertical limits "
                         "(VVP_MAX_W x VVP_MAX_H, at least 3 x 3 after decimation)";
                return -1;
            }
            a->vvp.theta = keep;
            a->cam_ready = 1;
        }
        vvp_frame_begin(&a->vvp);
        for (i = 0; i < fr.height; i++) {
            const uint8_t *row;
            if (h->cam_row(h->ctx, &row) != HAL_OK) {
                return -1;
            }
            vvp_row(&a->vvp, row);
        }
        if (vvp_frame_end(&a->vvp, &r) != VVP_OK) {
            a->err = "camera frame incomplete";
            return -1;
        }
        a->theta_vv = r.theta;
        a->vvp_no_edges = (r.flags & VVP_FLAG_NO_EDGES) ? 1u : 0u;
        a->t_cam_us = fr.t_us;
        inc(&a->frames);
        if (a->vvp_no_edges) {
            inc(&a->frames_no_edges);
        }
    }
    return rc == HAL_ERR ? -1 : 0;
}

static void send(app_t *a, const hal_t *h, int kind, const msi_can_signals_t *s,
                 const msi_can_health_t *hl)
{
    can_frame_t f;
    int rc;
    msi_can_encode(&a->tx, kind, s, hl, &f);
    rc = h->can_send(h->ctx, &f, a->t_us);
    if (rc == HAL_OK) {
        inc(&a->tx_sent);
    } else {
        inc(&a->tx_dropped); /* full, bus-off or error: never block */
    }
}

static void can_schedule(app_t *a, const hal_t *h)
{
    msi_can_signals_t s;
    msi_can_health_t hl;
    if (a->t_us >= a->next_can_us) {
        s.msi[0] = a->out.msi[0];
        s.msi[1] = a->out.msi[1];
        s.theta_vv = a->theta_vv;
        s.theta_g = svc_theta_g(&a->out);
        s.dv[0] = a->out.dv_norm[0];
        s.dv[1] = a->out.dv_norm[1];
        s.status = a->status;
        /* MSI last: a receiver acting on it has this cycle's other two */
        send(a, h, MSI_CAN_ANGLES, &s, 0);
        send(a, h, MSI_CAN_CONFLICT, &s, 0);
        send(a, h, MSI_CAN_MSI, &s, 0);
        while (a->next_can_us <= a->t_us) { /* catch up after a gap */
            a->next_can_us += (int64_t)a->cfg.can_period_ms * 1000;
        }
    }
    if (a->t_us >= a->next_hb_us) {
        hl.uptime_s = (uint32_t)((a->t_us - a->t_start_us) / 1000000);
        hl.tx_dropped = a->tx_dropped;
        hl.imu_errors = a->imu_errors;
        hl.cam_errors = a->cam_errors;
        send(a, h, MSI_CAN_HEARTBEAT, 0, &hl);
        while (a->next_hb_us <= a->t_us) {
            a->next_hb_us += (int64_t)a->cfg.hb_period_ms * 1000;
        }
    }
}

int app_poll(app_t *a, const hal_t *h)
{
    hal_imu_sample_t s;
    svc_input_t in;
    int rc = h->imu_read(h->ctx, &s), i;
    uint8_t st = 0;

    if (rc == HAL_NONE || rc == HAL_END) {
        return rc == HAL_NONE ? APP_IDLE : APP_END;
    }
    if (rc != HAL_OK) {
        return APP_ERR;
    }
    if (a->cfg.camera && camera_until(a, h, s.t_us) != 0) {
        return APP_ERR;
    }
    if (!a->started) {
        if (svc_start(&a->m, s.f, a->theta_vv) != SVC_OK) {
            a->err = "first IMU sample has |f| < 1 m/s^2: no initial gravity direction";
            return APP_ERR;
        }
        a->started = 1;
        a->t_start_us = s.t_us;
        a->next_can_us = s.t_us;
        a->next_hb_us = s.t_us;
    } else if (s.t_us - a->t_us > IMU_STALE_US) {
        st |= MSI_ST_IMU_STALE;
        inc(&a->imu_errors);
    }
    a->t_us = s.t_us;
    if (s.clamped) {
        inc(&a->imu_errors);
        a->clamped_seen = 1;
    }
    for (i = 0; i < 3; i++) {
        in.f[i] = s.f[i];
        in.w[i] = s.w[i];
    }
    in.theta_vv = a->theta_vv;
    svc_step(&a->m, &in, &a->out);
    inc(&a->steps);
    if (a->steps <= INIT_STEPS) {
        st |= MSI_ST_INIT;
    }
    if (!a->cfg.camera) {
        st |= MSI_ST_CAM_NONE;
    } else if (a->frames == 0 || s.t_us - a->t_cam_us > CAM_STALE_US) {
        st |= MSI_ST_CAM_STALE;
    }
    if (a->vvp_no_edges) {
        st |= MSI_ST_CAM_NO_EDGES;
    }
    if (svc_saturations(&a->m) != 0 || a->clamped_seen) {
        st |= MSI_ST_SATURATED;
    }
    if (a->out.flags & SVC_FLAG_NO_TILT) {
        st |= MSI_ST_NO_TILT;
    }
    a->status = st;
    can_schedule(a, h);
    return APP_STEPPED;
}
