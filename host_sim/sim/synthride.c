#include "kinematics.h"
#include "rng.h"
#include "synthride.h"

#include <math.h>
#include <string.h>

#include "../ref/svc_ref.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

void synthride_opts_default(synthride_opts_t *o)
{
    o->seed = 1;
    o->drive_s = 1200.0;
    o->noise = 1.0;
}


void synthride_init(synthride_t *s, const synthride_opts_t *o)
{
    memset(s, 0, sizeof *s);
    s->o = *o;
    kin_random_init(&s->rnd, o->seed, 0x1234567ULL, o->noise);
}

/* Vehicle speed (m/s) and yaw rate (rad/s): 10 s ramp up, slalom of
 * alternating 1.25 m turns (period 2 * pi * 1.25 / 1.5 ~ 5.2 s per half
 * circle), smooth sign changes, 10 s ramp down at the end of driving. */
static double speed(const synthride_t *s, double t)
{
    double v = 1.5, T = s->o.drive_s;
    if (t < 0 || t > T) {
        return 0;
    }
    if (t < 10) {
        v *= 0.5 - 0.5 * cos(PI * t / 10);
    }
    if (t > T - 10) {
        v *= 0.5 - 0.5 * cos(PI * (T - t) / 10);
    }
    return v;
}

static double yaw_rate(const synthride_t *s, double t)
{
    const double R = 1.25, half = PI * R / 1.5; /* s per half circle */
    double ph = fmod(t, 2 * half) / half;       /* 0..2 */
    double sgn = tanh(6.0 * sin(PI * ph));      /* smooth +-1 */
    return speed(s, t) / R * sgn;
}

/* Vehicle heading: integral of the yaw rate (Simpson on a 0.01 s grid),
 * cached at the last grid point so that increasing queries cost O(1). */
static double heading(synthride_t *s, double t)
{
    const double dt = 0.01;
    long n = (long)floor(t / dt), k;
    double x, h;
    if (t <= 0) {
        return 0;
    }
    if (n < s->hc_n - 1) {
        s->hc_n = 0;
        s->hc_psi = s->hc_psi_prev = 0;
    }
    for (k = s->hc_n; k < n; k++) {
        x = (double)k * dt;
        s->hc_psi_prev = s->hc_psi;
        s->hc_psi += dt / 6.0 * (yaw_rate(s, x) + 4 * yaw_rate(s, x + dt / 2) +
                                 yaw_rate(s, x + dt));
    }
    if (n > s->hc_n) {
        s->hc_n = n;
    }
    x = (double)n * dt;
    h = (n == s->hc_n ? s->hc_psi : s->hc_psi_prev) +
        (t - x) * yaw_rate(s, 0.5 * (x + t));
    return h;
}

static void qaxis(double ang, int axis, double q[4])
{
    q[0] = cos(ang / 2);
    q[1] = q[2] = q[3] = 0;
    q[1 + axis] = sin(ang / 2);
}

/* Head angles relative to the vehicle: roll (about z), pitch (about x), yaw
 * (about y), in rad. Lean into the lateral acceleration, nod with the
 * longitudinal one, plus own movements. */
static void head_angles(const synthride_t *s, double t, double *roll,
                        double *pitch, double *yaw)
{
    const double *a = s->rnd.amp, *p = s->rnd.ph;
    double alat = speed(s, t) * yaw_rate(s, t); /* m/s^2, + = left turn */
    double along = (speed(s, t + 0.05) - speed(s, t - 0.05)) / 0.1;
    double glance = sin(2 * PI * t / 37.0 + p[9]);
    glance = glance * glance * glance * glance * glance; /* rare, large */
    *roll = -4.0 * DEG * alat + 3 * DEG * a[0] * sin(2 * PI * 0.31 * t + p[0]) +
            1.5 * DEG * a[1] * sin(2 * PI * 0.83 * t + p[1]) +
            0.5 * DEG * a[2] * sin(2 * PI * 1.7 * t + p[2]) +
            12 * DEG * sin(2 * PI * t / 53.0 + p[10]) * glance;
    *pitch = 3.0 * DEG * along + 2 * DEG * a[3] * sin(2 * PI * 0.23 * t + p[3]) +
             1 * DEG * a[4] * sin(2 * PI * 0.97 * t + p[4]) +
             0.4 * DEG * a[5] * sin(2 * PI * 2.1 * t + p[5]);
    *yaw = 5 * DEG * a[6] * sin(2 * PI * 0.17 * t + p[6]) +
           2 * DEG * a[7] * sin(2 * PI * 0.61 * t + p[7]) +
           35 * DEG * glance;
}

void synthride_attitude(synthride_t *s, double t, double q[4])
{
    double r, pi, y, qv[4], qy[4], qp[4], qr[4];
    head_angles(s, t, &r, &pi, &y);
    qaxis(heading(s, t), 1, qv);
    qaxis(y, 1, qy);
    qaxis(pi, 0, qp);
    qaxis(r, 2, qr);
    svc_ref_qmul(qv, qy, q);
    svc_ref_qmul(q, qp, q);
    svc_ref_qmul(q, qr, q);
}

void synthride_sample(synthride_t *s, double t, double f[3], double w[3])
{
    const double h = 1e-4;
    double q[4], q0[4], q1[4], acc[3], psi, v;
    synthride_attitude(s, t, q);
    synthride_attitude(s, t - h / 2, q0);
    synthride_attitude(s, t + h / 2, q1);
    kin_body_rate(q, q0, q1, h, w);
    /* world acceleration of the vehicle: forward (-sin psi, 0, -cos psi) */
    psi = heading(s, t);
    v = speed(s, t);
    {
        double vdot = (speed(s, t + h) - speed(s, t - h)) / (2 * h);
        double r = yaw_rate(s, t);
        acc[0] = -vdot * sin(psi) - v * r * cos(psi);
        acc[1] = 0;
        acc[2] = -vdot * cos(psi) + v * r * sin(psi);
    }
    kin_specific_force(q, acc, f);
    kin_imu_errors(&s->rnd, s->o.noise, f, w);
}
