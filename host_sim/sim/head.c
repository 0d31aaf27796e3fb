/* The synthetic rides' head model and head IMU; see head.h. */
#include "head.h"

#include <math.h>
#include "dmath.h"

#include "../ref/svc_ref.h"
#include "rng.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

void head_random_init(head_random_t *k, uint64_t seed, uint64_t salt, double noise)
{
    int i;
    k->rng = seed * 0x9E3779B97F4A7C15ULL + salt;
    if (k->rng == 0) {
        k->rng = 1;
    }
    for (i = 0; i < 12; i++) {
        k->ph[i] = 2.0 * PI * rng_uniform(&k->rng);
        k->amp[i] = 0.5 + rng_uniform(&k->rng);
    }
    for (i = 0; i < 3; i++) {
        k->bias_f[i] = noise * 0.05 * (2.0 * rng_uniform(&k->rng) - 1.0);
        k->bias_w[i] = noise * 0.003 * (2.0 * rng_uniform(&k->rng) - 1.0);
    }
}

void head_angles(const head_params_t *c, const head_random_t *k, double t, double alat,
                 double along, double *roll, double *pitch, double *yaw)
{
    const double *a = k->amp, *p = k->ph;
    double glance = dm_sin(2 * PI * t / 37.0 + p[9]);
    glance = glance * glance * glance * glance * glance; /* rare, large */
    *roll = c->roll_lat * DEG * alat + c->roll_amp[0] * DEG * a[0] * dm_sin(2 * PI * 0.31 * t + p[0]) +
            c->roll_amp[1] * DEG * a[1] * dm_sin(2 * PI * 0.83 * t + p[1]) +
            c->roll_amp[2] * DEG * a[2] * dm_sin(2 * PI * 1.7 * t + p[2]) +
            c->glance_roll * DEG * c->glance_scale * dm_sin(2 * PI * t / 53.0 + p[10]) * glance;
    /* sway leads each product, so that sway 1 gives the same bits as before */
    *pitch = c->pitch_long * DEG * along + c->sway * 2 * DEG * a[3] * dm_sin(2 * PI * 0.23 * t + p[3]) +
             c->sway * 1 * DEG * a[4] * dm_sin(2 * PI * 0.97 * t + p[4]) +
             c->sway * 0.4 * DEG * a[5] * dm_sin(2 * PI * 2.1 * t + p[5]) + c->pitch_offset;
    *yaw = c->sway * 5 * DEG * a[6] * dm_sin(2 * PI * 0.17 * t + p[6]) +
           c->sway * 2 * DEG * a[7] * dm_sin(2 * PI * 0.61 * t + p[7]) +
           c->glance_yaw * DEG * c->glance_scale * glance;
}

static void qaxis(double ang, int axis, double q[4])
{
    q[0] = dm_cos(ang / 2);
    q[1] = q[2] = q[3] = 0;
    q[1 + axis] = dm_sin(ang / 2);
}

void head_attitude(double psi, double roll, double pitch, double yaw, double q[4])
{
    double qv[4], qy[4], qp[4], qr[4];
    qaxis(psi, 1, qv);
    qaxis(yaw, 1, qy);
    qaxis(pitch, 0, qp);
    qaxis(roll, 2, qr);
    svc_ref_qmul(qv, qy, q);
    svc_ref_qmul(q, qp, q);
    svc_ref_qmul(q, qr, q);
}

/* Body rate w = 2 vec(q* dq/dt), rad/s, from the attitudes q0 at t - h/2
 * and q1 at t + h/2 (central difference) and q at t. */
static void body_rate(const double q[4], const double q0[4], const double q1[4], double h,
                      double w[3])
{
    double dq[4], qc[4] = {q[0], -q[1], -q[2], -q[3]}, r4[4];
    int i;
    for (i = 0; i < 4; i++) {
        dq[i] = (q1[i] - q0[i]) / h;
    }
    svc_ref_qmul(qc, dq, r4);
    for (i = 0; i < 3; i++) {
        w[i] = 2 * r4[i + 1];
    }
}

/* Specific force in the head frame, f = R^T (a + g_up) = q* (a + g) q, for
 * the world acceleration a (m/s^2). */
static void specific_force(const double q[4], const double a[3], double f[3])
{
    double qc[4] = {q[0], -q[1], -q[2], -q[3]}, p4[4], r4[4];
    int i;
    p4[0] = 0;
    p4[1] = a[0];
    p4[2] = a[1] + 9.81;
    p4[3] = a[2];
    svc_ref_qmul(qc, p4, r4);
    svc_ref_qmul(r4, q, r4);
    for (i = 0; i < 3; i++) {
        f[i] = r4[i + 1];
    }
}

double head_posture(const head_params_t *p, double t)
{
    double u;
    if (p->posture == 0.0 || t <= p->posture_t0) {
        return 0.0;
    }
    if (t >= p->posture_t1) {
        return p->posture;
    }
    u = (t - p->posture_t0) / (p->posture_t1 - p->posture_t0);
    return p->posture * (0.5 - 0.5 * dm_cos(PI * u));
}

void head_apply_posture(double posture, double q[4])
{
    double qp[4];
    qaxis(posture, 0, qp);
    svc_ref_qmul(q, qp, q);
}

void head_imu_clean(head_attitude_fn att, void *ctx, double t, double psi, double along,
                    double alat, double f[3], double w[3])
{
    const double h = 1e-4;
    double q[4], q0[4], q1[4], acc[3];
    att(ctx, t, q);
    att(ctx, t - h / 2, q0);
    att(ctx, t + h / 2, q1);
    body_rate(q, q0, q1, h, w);
    /* vehicle acceleration in the world: forward (-sin psi, 0, -cos psi),
     * left (-cos psi, 0, sin psi) */
    acc[0] = -along * dm_sin(psi) - alat * dm_cos(psi);
    acc[1] = 0;
    acc[2] = -along * dm_cos(psi) + alat * dm_sin(psi);
    specific_force(q, acc, f);
}

void head_imu_sample(head_attitude_fn att, void *ctx, double t, double psi, double along,
                     double alat, head_random_t *k, double noise, double f[3], double w[3])
{
    int i;
    head_imu_clean(att, ctx, t, psi, along, alat, f, w);
    for (i = 0; i < 3; i++) {
        f[i] += k->bias_f[i] + noise * 0.03 * rng_gauss(&k->rng);
        w[i] += k->bias_w[i] + noise * 0.004 * rng_gauss(&k->rng);
    }
}
