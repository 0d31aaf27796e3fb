#include "msdv_ref.h"

#include <complex.h>
#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* Analog section (b2 s^2 + b1 s + b0) / (s^2 + a1 s + a0) to delta form by
 * the bilinear transform s = c (z - 1)/(z + 1) = c D/(D + 2), c = 2 fs:
 *   num: D^2 (b2 c^2 + b1 c + b0) + D (2 b1 c + 4 b0) + 4 b0
 *   den: D^2 (c^2 + a1 c + a0)    + D (2 a1 c + 4 a0) + 4 a0
 * both divided by the leading denominator coefficient. */
static msdv_ref_sec_t bilinear(double b2, double b1, double b0, double a1, double a0)
{
    const double c = 2.0 * MSDV_REF_FS;
    const double N = c * c + a1 * c + a0;
    msdv_ref_sec_t s;
    s.n2 = (b2 * c * c + b1 * c + b0) / N;
    s.n1 = (2.0 * b1 * c + 4.0 * b0) / N;
    s.n0 = 4.0 * b0 / N;
    s.d1 = (2.0 * a1 * c + 4.0 * a0) / N;
    s.d0 = 4.0 * a0 / N;
    return s;
}

/* Pre-warped angular frequency: the analog corner that the bilinear
 * transform maps exactly onto f. */
static double warp(double f) { return 2.0 * MSDV_REF_FS * tan(PI * f / MSDV_REF_FS); }

void msdv_ref_design(msdv_ref_sec_t sec[MSDV_REF_NSEC])
{
    const double w1 = warp(MSDV_F1), w2 = warp(MSDV_F2), w4 = warp(MSDV_F4);
    const double w5 = warp(MSDV_F5), w6 = warp(MSDV_F6), q12 = sqrt(0.5);
    /* H_h: s^2 / (s^2 + w1/Q1 s + w1^2) */
    sec[0] = bilinear(1.0, 0.0, 0.0, w1 / q12, w1 * w1);
    /* H_l: w2^2 / (s^2 + w2/Q2 s + w2^2) */
    sec[1] = bilinear(0.0, 0.0, w2 * w2, w2 / q12, w2 * w2);
    /* H_t with f3 = infinity: w4^2 / (s^2 + w4/Q4 s + w4^2) */
    sec[2] = bilinear(0.0, 0.0, w4 * w4, w4 / MSDV_Q4, w4 * w4);
    /* H_s: (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2) */
    sec[3] = bilinear(1.0, w5 / MSDV_Q5, w5 * w5, w6 / MSDV_Q6, w6 * w6);
}

double msdv_ref_analog(double f_hz)
{
    const double w1 = 2 * PI * MSDV_F1, w2 = 2 * PI * MSDV_F2, w4 = 2 * PI * MSDV_F4;
    const double w5 = 2 * PI * MSDV_F5, w6 = 2 * PI * MSDV_F6, q12 = sqrt(0.5);
    double complex s = I * 2 * PI * f_hz;
    double complex hh = s * s / (s * s + w1 / q12 * s + w1 * w1);
    double complex hl = w2 * w2 / (s * s + w2 / q12 * s + w2 * w2);
    double complex ht = w4 * w4 / (s * s + w4 / MSDV_Q4 * s + w4 * w4);
    double complex hs = (s * s + w5 / MSDV_Q5 * s + w5 * w5) / (s * s + w6 / MSDV_Q6 * s + w6 * w6);
    return cabs(hh * hl * ht * hs);
}

double msdv_ref_digital(const msdv_ref_sec_t sec[MSDV_REF_NSEC], double f_hz)
{
    double complex D = cexp(I * 2 * PI * f_hz / MSDV_REF_FS) - 1.0, h = 1.0;
    int k;
    for (k = 0; k < MSDV_REF_NSEC; k++) {
        const msdv_ref_sec_t *c = &sec[k];
        h *= (c->n2 * D * D + c->n1 * D + c->n0) / (D * D + c->d1 * D + c->d0);
    }
    return cabs(h);
}

void msdv_ref_init(msdv_ref_t *m)
{
    memset(m, 0, sizeof *m);
    msdv_ref_design(m->sec);
}

/* Delta-form transposed direct form II, the same as model/msdv.c:
 *   y = n2 x + s1;  s1 += n1 x - d1 y + s2;  s2 += n0 x - d0 y */
double msdv_ref_filter(msdv_ref_t *m, double av)
{
    const msdv_ref_sec_t *sec = m->sec;
    double x = av;
    int k;
    if (!m->started) {
        /* steady state for constant av: the high-pass holds it, y = 0 */
        m->s[0][0] = -sec[0].n2 * av;
        m->s[0][1] = 0;
        m->started = 1;
    }
    for (k = 0; k < MSDV_REF_NSEC; k++) {
        const msdv_ref_sec_t *c = &sec[k];
        double y = c->n2 * x + m->s[k][0];
        m->s[k][0] += c->n1 * x - c->d1 * y + m->s[k][1];
        m->s[k][1] += c->n0 * x - c->d0 * y;
        x = y;
    }
    m->a_w = x;
    return x;
}

double msdv_ref_vertical(const double f[3], const double g[3])
{
    return (f[0] * g[0] + f[1] * g[1] + f[2] * g[2]) / 9.81;
}

double msdv_ref_step(msdv_ref_t *m, const double f[3], const double g[3])
{
    double a = msdv_ref_filter(m, msdv_ref_vertical(f, g));
    m->dose += a * a / MSDV_REF_FS;
    return a;
}

double msdv_ref_value(const msdv_ref_t *m) { return sqrt(m->dose); }
