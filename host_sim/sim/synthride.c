#include "synthride.h"

#include <math.h>
#include "dmath.h"
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

void synthride_opts_default(synthride_opts_t *o)
{
    static const synthride_opts_t d = {1, 1200.0, 1.0}; /* seed 1, 20 min driving, noise 1 */
    *o = d;
}

void synthride_init(synthride_t *s, const synthride_opts_t *o)
{
    memset(s, 0, sizeof *s);
    s->o = *o;
    head_random_init(&s->rnd, o->seed, 0x1234567ULL, o->noise);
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
        v *= 0.5 - 0.5 * dm_cos(PI * t / 10);
    }
    if (t > T - 10) {
        v *= 0.5 - 0.5 * dm_cos(PI * (T - t) / 10);
    }
    return v;
}

static double yaw_rate(const synthride_t *s, double t)
{
    const double R = 1.25, half = PI * R / 1.5; /* s per half circle */
    double ph = fmod(t, 2 * half) / half;       /* 0..2 */
    double sgn = dm_tanh(6.0 * dm_sin(PI * ph));      /* smooth +-1 */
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

/* The passenger: leans into the lateral acceleration (4 deg per m/s^2),
 * nods with the longitudinal one (3 deg per m/s^2), plus own movements and
 * large glances (12 deg roll, 35 deg yaw). */
static const head_params_t passenger = {
    -4.0, 3.0, {3, 1.5, 0.5}, 12, 35, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0,
};

void synthride_attitude(synthride_t *s, double t, double q[4])
{
    double roll, pitch, yaw;
    double alat = speed(s, t) * yaw_rate(s, t); /* m/s^2, + = left turn */
    double along = (speed(s, t + 0.05) - speed(s, t - 0.05)) / 0.1;
    head_angles(&passenger, &s->rnd, t, alat, along, &roll, &pitch, &yaw);
    head_attitude(heading(s, t), roll, pitch, yaw, q);
}

static void attitude_at(void *ctx, double t, double q[4])
{
    synthride_attitude(ctx, t, q);
}

void synthride_sample(synthride_t *s, double t, double f[3], double w[3])
{
    const double h = 1e-4;
    double psi = heading(s, t), v = speed(s, t);
    double vdot = (speed(s, t + h) - speed(s, t - h)) / (2 * h);
    head_imu_sample(attitude_at, s, t, psi, vdot, v * yaw_rate(s, t), &s->rnd, s->o.noise, f, w);
}
