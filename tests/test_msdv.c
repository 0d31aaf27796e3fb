/*
 * ISO 2631-1 MSDV_z (model/msdv.c) against its double reference
 * (host_sim/ref/msdv_ref.c), the analog Wf and the standard's table:
 * coefficients, coefficient-word-length sensitivity, gains measured with
 * sines through the fixed-point code, time-domain parity on a ride and on
 * noise, the closed form for a sinusoid, zero and gravity inputs, the
 * dose's overflow bound and saturation. Figures: docs/msdv.md.
 */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "../model/msdv.h"
#include "../model/svc.h"
#include "../host_sim/ref/engine.h"
#include "harness.h"
#include "../host_sim/ref/msdv_ref.h"
#include "../host_sim/ref/svc_ref.h"
#include "../host_sim/sim/synthride.h"

#define PI 3.14159265358979323846
#define FS 100.0
#define LSB (1.0 / 2097152.0) /* Q10.21 */

/* ISO 2631-1:1997 Table 3, column Wf (factors x 1000) at the nominal
 * one-third-octave frequencies, with the number of decimals printed
 * (docs/msdv.md: where these come from, and why they are the analog Wf at
 * the nominal frequency rounded to the printed digits). */
static const struct {
    double f, w1000;
    int dec;
} table[] = {
    {0.02, 24.2, 1},   {0.025, 37.7, 1},  {0.0315, 59.7, 1}, {0.04, 97.1, 1},
    {0.05, 157, 0},    {0.063, 267, 0},   {0.08, 461, 0},    {0.1, 695, 0},
    {0.125, 895, 0},   {0.16, 1006, 0},   {0.2, 992, 0},     {0.25, 854, 0},
    {0.315, 619, 0},   {0.4, 384, 0},     {0.5, 224, 0},     {0.63, 116, 0},
    {0.8, 53.0, 1},    {1.0, 23.5, 1},    {1.25, 9.98, 2},   {1.6, 3.77, 2},
    {2.0, 1.55, 2},    {2.5, 0.64, 2},    {3.15, 0.25, 2},   {4.0, 0.097, 3},
};
#define NTAB ((int)(sizeof table / sizeof table[0]))

/* Bilinear-transform error bound vs the analog Wf at f: the transform maps
 * digital f onto analog f (1 + (pi f/fs)^2 / 3 + ...) relative to the
 * pre-warped corners, and Wf falls at most as f^-4 (above 1 Hz), so the
 * relative gain error is at most 4 (pi f/fs)^2 / 3, here with 10 % for
 * higher-order terms; 3e-5 covers the low-frequency sections' warping
 * (measured <= 8e-6), coefficient rounding (<= 6e-6) and the measurement. */
static double disc_tol(double f)
{
    double x = PI * f / FS;
    return 3e-5 + 1.1 * 4.0 * x * x / 3.0;
}

/* ---- coefficients and their word length ------------------------------ */

static void check_coefficients(const msdv_ref_sec_t *r)
{
    int k;
    for (k = 0; k < MSDV_NSEC; k++) {
        const msdv_sec_t *c = &msdv_sections[k];
        CHECK((double)c->n2 == round(ldexp(r[k].n2, 32)) && (double)c->n1 == round(ldexp(r[k].n1, 32)) &&
                  (double)c->n0 == round(ldexp(r[k].n0, 32)) &&
                  (double)c->d1 == round(ldexp(r[k].d1, 32)) &&
                  (double)c->d0 == round(ldexp(r[k].d0, 32)),
              "section %d: model coefficients differ from round(2^32 x) of the double design", k);
    }
    CHECK(msdv_sections[0].n1 == 0 && msdv_sections[0].n0 == 0,
          "H_h: double zero at z = 1 is not structural");
    CHECK(msdv_sections[1].n0 == msdv_sections[1].d0 && msdv_sections[2].n0 == msdv_sections[2].d0,
          "low-pass DC gain is not exactly 1");
}

/* Pole of D^2 + d1 D + d0 (upper half plane) as corner frequency (Hz)
 * and Q, through the inverse pre-warped bilinear map. 0 if the pair is not
 * complex and stable. */
static int pole_fq(double d1, double d0, double *f0, double *q)
{
    double complex D, z, s;
    double disc = d1 * d1 - 4 * d0;
    if (disc >= 0) {
        return 0;
    }
    D = (-d1 + I * sqrt(-disc)) / 2;
    z = 1 + D;
    if (cabs(z) >= 1) {
        return 0;
    }
    s = 2 * FS * (z - 1) / (z + 1);
    *f0 = FS / PI * atan(cabs(s) / (2 * FS));
    *q = cabs(s) / (-2 * creal(s));
    return 1;
}

/* quantise to `frac` fraction bits */
static double qz(double v, int frac) { return ldexp(round(ldexp(v, frac)), -frac); }

/* One word-length option: 0 delta form Q0.32 (the model), 1 direct form
 * Q2.30, 2 direct form Q2.14, 3 delta form Q0.16. Quantises sec into out. */
static void quantise(const msdv_ref_sec_t *sec, int opt, msdv_ref_sec_t *out)
{
    int k;
    for (k = 0; k < MSDV_NSEC; k++) {
        msdv_ref_sec_t c = sec[k];
        if (opt == 0 || opt == 3) {
            int fr = opt == 0 ? 32 : 16;
            c.n2 = qz(c.n2, fr);
            c.n1 = qz(c.n1, fr);
            c.n0 = qz(c.n0, fr);
            c.d1 = qz(c.d1, fr);
            c.d0 = qz(c.d0, fr);
        } else {
            int fr = opt == 1 ? 30 : 14;
            /* z^2 + a1 z + a2 = D^2 + (2 + a1) D + (1 + a1 + a2) */
            double a1 = qz(c.d1 - 2, fr), a2 = qz(1 - c.d1 + c.d0, fr);
            double b0 = qz(c.n2, fr), b1 = qz(c.n1 - 2 * c.n2, fr), b2 = qz(c.n2 - c.n1 + c.n0, fr);
            c.d1 = 2 + a1;
            c.d0 = 1 + a1 + a2;
            c.n2 = b0;
            c.n1 = 2 * b0 + b1;
            c.n0 = b0 + b1 + b2;
        }
        out[k] = c;
    }
}

static void check_sensitivity(const msdv_ref_sec_t *sec)
{
    static const char *const name[4] = {"delta form, Q0.32 (model)", "direct form, Q2.30",
                                        "direct form, Q2.14", "delta form, Q0.16"};
    static const char *const sname[4] = {"H_h 0.08", "H_l 0.63", "H_t 0.25", "H_s 0.10"};
    double worst_f[4] = {0}, worst_q[4] = {0}, worst_g[4] = {0};
    int opt, k, i, unstable[4] = {0};
    printf("test_msdv: coefficient word length: max |pole error| over the 4 sections, max |gain error| 0.02..4 Hz\n");
    for (opt = 0; opt < 4; opt++) {
        msdv_ref_sec_t q[MSDV_NSEC];
        quantise(sec, opt, q);
        for (k = 0; k < MSDV_NSEC; k++) {
            double f0, q0, f1, q1;
            pole_fq(sec[k].d1, sec[k].d0, &f0, &q0);
            if (!pole_fq(q[k].d1, q[k].d0, &f1, &q1)) {
                unstable[opt]++;
                printf("test_msdv:   %-26s %s: poles no longer a stable complex pair\n", name[opt], sname[k]);
                continue;
            }
            if (fabs(f1 / f0 - 1) > worst_f[opt]) worst_f[opt] = fabs(f1 / f0 - 1);
            if (fabs(q1 / q0 - 1) > worst_q[opt]) worst_q[opt] = fabs(q1 / q0 - 1);
        }
        for (i = 0; i < NTAB && !unstable[opt]; i++) {
            double e = fabs(msdv_ref_digital(q, table[i].f) / msdv_ref_digital(sec, table[i].f) - 1);
            if (e > worst_g[opt]) worst_g[opt] = e;
        }
        if (!unstable[opt]) {
            printf("test_msdv:   %-26s f0 %.2e  Q %.2e  gain %.2e\n", name[opt], worst_f[opt],
                   worst_q[opt], worst_g[opt]);
        }
    }
    /* the model's word length: poles within 1e-5 relative, gain 1e-5 */
    CHECK(!unstable[0] && worst_f[0] < 1e-5 && worst_q[0] < 1e-5 && worst_g[0] < 1e-5,
          "Q0.32 delta form: pole f0 %.3g, Q %.3g, gain %.3g", worst_f[0], worst_q[0], worst_g[0]);
    /* direct form with the same number of bits places the poles worse */
    CHECK(!unstable[1] && worst_f[1] > 3 * worst_f[0], "direct form Q2.30 is not worse: %.3g vs %.3g",
          worst_f[1], worst_f[0]);
    CHECK(unstable[2] > 0 || worst_f[2] > 1e-2, "direct form Q2.14 unexpectedly accurate");
}

/* ---- sine measurements -------------------------------------------------- */

/* Amplitude of y's component at f by least squares on sin and cos over n
 * samples starting at sample k0. */
static double ls_amp(const double *y, long n, long k0, double f)
{
    double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0, det, a, b;
    long k;
    for (k = 0; k < n; k++) {
        double ph = 2 * PI * f * (double)(k0 + k) / FS, s = sin(ph), c = cos(ph);
        ss += s * s;
        cc += c * c;
        sc += s * c;
        ys += y[k] * s;
        yc += y[k] * c;
    }
    det = ss * cc - sc * sc;
    a = (ys * cc - yc * sc) / det;
    b = (yc * ss - ys * sc) / det;
    return sqrt(a * a + b * b);
}

static double ybuf[20000];

/* Gain at f of the fixed filter (fixed = 1) or the double reference:
 * input 9.81 + A sin(2 pi f t), 60 s to settle, then max(30 s, 2 periods). */
static double measure(int fixed, double f, double A)
{
    msdv_t m;
    msdv_ref_t r;
    long settle = 6000, n = (long)ceil(fmax(3000.0, 2 * FS / f)), k;
    msdv_init(&m);
    msdv_ref_init(&r);
    for (k = 0; k < settle + n; k++) {
        double x = 9.81 + A * sin(2 * PI * f * (double)k / FS), y;
        if (fixed) {
            y = msdv_filter(&m, (int32_t)llround(x / LSB)) * LSB;
        } else {
            y = msdv_ref_filter(&r, x);
        }
        if (k >= settle) {
            ybuf[k - settle] = y;
        }
    }
    CHECK(m.sat == 0, "saturation in the sine measurement at %g Hz", f);
    return ls_amp(ybuf, n, settle, f) / A;
}

static void check_gains(const msdv_ref_sec_t *sec)
{
    int i;
    double e_fd = 0, e_rd = 0;
    printf("test_msdv: |Wf| at the nominal 1/3-octave frequencies (sines of 100 m/s^2 through the code)\n");
    printf("test_msdv:   f Hz   table     analog      double-discr fixed        fixed/analog-1 fixed/double-1\n");
    for (i = 0; i < NTAB; i++) {
        double f = table[i].f, an = msdv_ref_analog(f), dd = msdv_ref_digital(sec, f);
        double gf = measure(1, f, 100.0), gr = measure(0, f, 100.0), tab = table[i].w1000 / 1000;
        double half = 0.5 * pow(10, -table[i].dec) / 1000;
        printf("test_msdv:   %-6g %-9.6g %.6e %.6e %.6e %+.2e      %+.2e\n", f, tab, an, dd, gf,
               gf / an - 1, gf / dd - 1);
        /* the table is the analog Wf at the nominal frequency, rounded */
        CHECK(fabs(an - tab) <= half * (1 + 1e-9), "%g Hz: analog %.6g vs table %.6g (+-%.3g)", f, an,
              tab, half);
        /* the double reference's time-domain code realises its own design */
        CHECK(fabs(gr / dd - 1) < 1e-9, "%g Hz: double time domain %.9g vs |H| %.9g", f, gr, dd);
        /* fixed vs double: coefficient rounding (<= 6e-6, sensitivity
         * table; 2e-5) plus the sections' output rounding: the input's
         * period is a whole number of samples at most frequencies, so the
         * rounding errors are periodic too and do not average out; bound
         * 0.5 LSB of the output amplitude */
        CHECK(fabs(gf / dd - 1) < 2e-5 + 0.5 * LSB / (100.0 * dd), "%g Hz: fixed %.9g vs double %.9g",
              f, gf, dd);
        CHECK(fabs(gf / an - 1) < disc_tol(f), "%g Hz: fixed %.6g vs analog %.6g (tol %.2g)", f, gf, an,
              disc_tol(f));
        CHECK(fabs(gf - tab) <= half + disc_tol(f) * tab, "%g Hz: fixed %.6g vs table %.6g", f, gf, tab);
        if (fabs(gf / dd - 1) > e_fd) e_fd = fabs(gf / dd - 1);
        if (fabs(dd / an - 1) > e_rd) e_rd = fabs(dd / an - 1);
    }
    printf("test_msdv: max |fixed/double - 1| %.2e, max |double-discrete/analog - 1| %.2e\n", e_fd, e_rd);
}

/* ---- time domain --------------------------------------------------------- */

/* sum a_w^2 of a msdv_t in (m/s^2)^2 (exact to double precision) */
static double dose_of(const msdv_t *m)
{
    return ldexp((double)m->dose_hi, -18) + ldexp((double)m->dose_lo, -42);
}

static void check_ride(void)
{
    synthride_opts_t o;
    synthride_t sr;
    engine_t ef, ed;
    engine_opts_t eo;
    msdv_t m;
    msdv_ref_t r, rt, ry; /* the vertical alternatives: true world up, head y */
    double da = 0, amax = 0, t;
    const double head_up[3] = {0, 9.81, 0};
    long k, n = 60000; /* 10 min */
    uint32_t sat = 0;
    synthride_opts_default(&o);
    o.seed = 5;
    synthride_init(&sr, &o);
    engine_opts_default(&eo);
    engine_init(&ef, ENGINE_FIXED, &eo);
    engine_init(&ed, ENGINE_DOUBLE, &eo);
    msdv_init(&m);
    msdv_ref_init(&r);
    msdv_ref_init(&rt);
    msdv_ref_init(&ry);
    for (k = 0; k < n; k++) {
        double f[3], w[3], q[4], gt[3];
        int32_t fq[3], gq[3];
        engine_out_t of, od;
        int i;
        t = (double)k / FS;
        synthride_sample(&sr, t, f, w);
        if (k == 0) {
            engine_start(&ef, f, 90.0);
            engine_start(&ed, f, 90.0);
        }
        engine_step(&ef, f, w, 90.0, &of);
        engine_step(&ed, f, w, 90.0, &od);
        for (i = 0; i < 3; i++) {
            fq[i] = fxc_from(f[i], FX_ACC_FRAC, &sat);
            gq[i] = fxc_from(of.g[i], FX_ACC_FRAC, &sat);
        }
        msdv_step(&m, fq, gq);
        msdv_ref_step(&r, f, od.g);
        /* true world up in the head frame: R(q)^T (0, 9.81, 0) */
        synthride_attitude(&sr, t, q);
        gt[0] = 9.81 * 2 * (q[1] * q[2] + q[0] * q[3]);
        gt[1] = 9.81 * (1 - 2 * (q[1] * q[1] + q[3] * q[3]));
        gt[2] = 9.81 * 2 * (q[2] * q[3] - q[0] * q[1]);
        msdv_ref_step(&rt, f, gt);
        msdv_ref_step(&ry, f, head_up);
        if (fabs(m.a_w * LSB - r.a_w) > da) da = fabs(m.a_w * LSB - r.a_w);
        if (fabs(r.a_w) > amax) amax = fabs(r.a_w);
    }
    {
        double vf = msdv_value(&m) / 4096.0, vd = msdv_ref_value(&r);
        printf("test_msdv: synthetic ride 600 s: MSDV_z fixed %.6f, double %.6f m/s^1.5 (rel %.2e); "
               "max |a_w| %.4f m/s^2, max |a_w fixed - double| %.2e m/s^2\n",
               vf, vd, vf / vd - 1, amax, da);
        printf("test_msdv: the vertical axis on this ride: MSDV_z along the model's g %.4f, along the "
               "true world up %.4f, along the head's y axis %.4f m/s^1.5\n", vd, msdv_ref_value(&rt),
               msdv_ref_value(&ry));
        /* docs/msdv.md: the head axis mixes tilt and horizontal motion in;
         * the model's g removes most of it, not all (somatogravic tilt) */
        CHECK(msdv_ref_value(&ry) > 3 * vd && vd > msdv_ref_value(&rt),
              "vertical alternatives not ordered as documented");
        CHECK(m.sat == 0 && sat == 0, "ride: %u saturations", m.sat + sat);
        CHECK(vd > 0.5, "ride MSDV %.3g: the test ride has too little vertical motion", vd);
        /* the two engines' gravity estimates differ by < 1e-5 deg, the
         * filters by coefficient rounding (6e-6) and 0.5 LSB per section:
         * 1e-5 of the peak a_w, 2e-5 relative MSDV (+ 0.9 LSB of Q.12) */
        CHECK(da < 1e-5 * amax + 4 * LSB, "ride: a_w differs by %.3g", da);
        CHECK(fabs(vf - vd) < 2e-5 * vd + 0.9 / 4096, "ride: MSDV %.9g vs %.9g", vf, vd);
        /* the exact sums (before the Q20.12 square root): 4e-5 relative */
        CHECK(fabs(dose_of(&m) / (r.dose * FS) - 1) < 4e-5, "ride: dose %.9g vs %.9g", dose_of(&m),
              r.dose * FS);
        printf("test_msdv: synthetic ride: sum a_w^2 fixed/double - 1 = %.2e\n",
               dose_of(&m) / (r.dose * FS) - 1);
    }
}

/* Gaussian noise on 9.81 through the filter only: fixed vs double on the
 * same (quantised) input. */
static void check_noise(void)
{
    msdv_t m;
    msdv_ref_t r;
    uint64_t s = 0x9E3779B97F4A7C15ull;
    double da = 0, amax = 0;
    long k;
    msdv_init(&m);
    msdv_ref_init(&r);
    for (k = 0; k < 100000; k++) {
        double u1, u2, x;
        int32_t xq;
        s ^= s << 13; s ^= s >> 7; s ^= s << 17;
        u1 = ((double)(s >> 11) + 0.5) / 9007199254740992.0;
        s ^= s << 13; s ^= s >> 7; s ^= s << 17;
        u2 = ((double)(s >> 11) + 0.5) / 9007199254740992.0;
        x = 9.81 + 2.0 * sqrt(-2 * log(u1)) * cos(2 * PI * u2);
        xq = (int32_t)llround(x / LSB);
        msdv_accumulate(&m, msdv_filter(&m, xq));
        msdv_ref_filter(&r, xq * LSB);
        r.dose += r.a_w * r.a_w / FS;
        if (fabs(m.a_w * LSB - r.a_w) > da) da = fabs(m.a_w * LSB - r.a_w);
        if (fabs(r.a_w) > amax) amax = fabs(r.a_w);
    }
    printf("test_msdv: white noise 2 m/s^2 rms, 1000 s: max |a_w fixed - double| %.2e m/s^2 (%.1f LSB), "
           "MSDV %.6f vs %.6f\n", da, da / LSB, msdv_value(&m) / 4096.0, msdv_ref_value(&r));
    CHECK(da < 1e-5 * amax + 4 * LSB, "noise: a_w differs by %.3g", da);
    CHECK(fabs(msdv_value(&m) / 4096.0 - msdv_ref_value(&r)) < 2e-5 * msdv_ref_value(&r) + 0.9 / 4096,
          "noise: MSDV differs");
    printf("test_msdv: white noise: sum a_w^2 fixed/double - 1 = %.2e\n", dose_of(&m) / (r.dose * FS) - 1);
    CHECK(fabs(dose_of(&m) / (r.dose * FS) - 1) < 4e-5, "noise: dose differs");
}

/* A vertical sine of 1 m/s^2 at 0.16 Hz on gravity, through msdv_step:
 * the dose grows by (A |Wf|)^2 / 2 per second; MSDV = A |Wf| sqrt(T / 2). */
static void check_sine_closed_form(const msdv_ref_sec_t *sec)
{
    msdv_t m;
    const double A = 1.0, f = 0.16;
    const int32_t g[3] = {0, FX_G0, 0};
    long k, k1 = 6000, k2 = 6000 + 60000; /* 60 s settle, then 600 s = 96 periods */
    double d1 = 0, d2, want, an = msdv_ref_analog(f), dd = msdv_ref_digital(sec, f), v, vc;
    msdv_init(&m);
    for (k = 0; k < k2; k++) {
        int32_t fv[3] = {0, 0, 0};
        fv[1] = (int32_t)llround((9.81 + A * sin(2 * PI * f * (double)k / FS)) / LSB);
        if (k == k1) {
            d1 = dose_of(&m);
        }
        msdv_step(&m, fv, g);
    }
    d2 = dose_of(&m);
    /* sum a_w^2 over 60000 steps of a sine of amplitude A |H| */
    want = A * A * dd * dd / 2 * 60000.0;
    printf("test_msdv: 0.16 Hz sine, 600 s after settling: sum a_w^2 %.6f vs closed form %.6f "
           "(rel %.2e); with analog |Wf| %.2e\n", d2 - d1, want, (d2 - d1) / want - 1,
           (d2 - d1) / (A * A * an * an / 2 * 60000.0) - 1);
    CHECK(fabs((d2 - d1) / want - 1) < 4e-5, "sine dose increment %.9g vs %.9g", d2 - d1, want);
    CHECK(fabs((d2 - d1) / (A * A * an * an / 2 * 60000.0) - 1) < 2 * disc_tol(f),
          "sine dose vs analog |Wf|");
    /* the whole run from the sine's onset: MSDV = A |Wf| sqrt(T/2) less
     * the onset transient, while the weighting's response builds up (its
     * slowest poles decay with 0.36 1/s): measured -3.2e-3 of MSDV here,
     * a dose deficit worth 4.2 s of steady sine. Bound 5e-3 (6.6 s) */
    v = msdv_value(&m) / 4096.0;
    vc = A * an * sqrt(660.0 / 2);
    printf("test_msdv: 0.16 Hz sine, 660 s from onset: MSDV_z %.6f vs A |Wf| sqrt(T/2) = %.6f m/s^1.5 "
           "(rel %.2e: the onset transient)\n", v, vc, v / vc - 1);
    CHECK(v < vc && fabs(v / vc - 1) < 5e-3, "sine MSDV %.6g vs closed form %.6g", v, vc);
}

static void check_zero_and_gravity(void)
{
    msdv_t m;
    const int32_t z[3] = {0, 0, 0};
    int32_t up[3] = {0, FX_G0, 0}, tilt[3];
    long k;
    int bad = 0;
    msdv_init(&m);
    CHECK(msdv_value(&m) == 0, "MSDV before any step");
    for (k = 0; k < 360000; k++) { /* 1 h of nothing (f = 0: free fall) */
        bad |= msdv_step(&m, z, up) != 0;
    }
    CHECK(!bad && m.dose_hi == 0 && m.dose_lo == 0 && msdv_value(&m) == 0 && m.sat == 0,
          "zero input: a_w or dose not 0");
    /* gravity, upright and tilted 30 deg (f = g): the DC is removed exactly */
    tilt[0] = FX_RATIO(981 * 50, 10000, FX_ACC_FRAC);    /* 9.81 sin 30 */
    tilt[1] = FX_RATIO(981 * 86603, 10000000, FX_ACC_FRAC); /* 9.81 cos 30 */
    tilt[2] = 0;
    for (k = 0; k < 2 * 180000; k++) { /* 30 min upright, then 30 min tilted */
        const int32_t *v = k < 180000 ? up : tilt;
        if (k == 0 || k == 180000) {
            msdv_init(&m);
        }
        bad |= msdv_step(&m, v, v) != 0;
        if (k == 180000 - 1) {
            CHECK(!bad && msdv_value(&m) == 0 && m.dose_hi == 0, "gravity upright: a_w not 0");
        }
    }
    CHECK(!bad && msdv_value(&m) == 0 && m.dose_hi == 0, "gravity tilted 30 deg: a_w not 0");
    /* a 0.1 m/s^2 step on gravity: a transient, then back to 0 without a
     * limit cycle; the dose is the analog step response's energy */
    {
        msdv_ref_t r;
        int32_t f2[3] = {0, FX_G0 + FX_RATIO(1, 10, FX_ACC_FRAC), 0};
        double f2d[3] = {0, 9.91, 0}, upd[3] = {0, 9.81, 0};
        int maxtail = 0;
        msdv_init(&m);
        msdv_ref_init(&r);
        for (k = 0; k < 120000; k++) {
            int32_t a = msdv_step(&m, k < 100 ? up : f2, up);
            msdv_ref_step(&r, k < 100 ? upd : f2d, upd);
            if (k > 60000 && (a < 0 ? -a : a) > maxtail) maxtail = a < 0 ? -a : a;
        }
        printf("test_msdv: 0.1 m/s^2 step on gravity: MSDV_z %.6f (double %.6f) m/s^1.5; "
               "|a_w| after 600 s <= %d LSB\n", msdv_value(&m) / 4096.0, msdv_ref_value(&r), maxtail);
        CHECK(maxtail <= 1, "step: a_w does not settle to 0 (%d LSB)", maxtail);
        CHECK(fabs(msdv_value(&m) / 4096.0 - msdv_ref_value(&r)) < 2e-5 * msdv_ref_value(&r) + 0.9 / 4096,
              "step: MSDV differs from the double reference");
    }
}

static void check_vertical(void)
{
    uint32_t sat = 0;
    int32_t f[3], g[3], big[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, a;
    double fd[3] = {1.5, -2.25, 3.0}, gd[3] = {9.81 * 0.6, 9.81 * 0.8, 0};
    int i;
    for (i = 0; i < 3; i++) {
        f[i] = fxc_from(fd[i], FX_ACC_FRAC, &sat);
        g[i] = fxc_from(gd[i], FX_ACC_FRAC, &sat);
    }
    a = msdv_vertical(f, g, &sat);
    CHECK_NEAR(a * LSB, msdv_ref_vertical(fd, gd), 2 * LSB, "f . g / 9.81");
    CHECK(sat == 0, "vertical: saturated");
    a = msdv_vertical(big, big, &sat); /* |g| != 9.81: out of the contract, but no UB */
    CHECK(a == INT32_MAX && sat > 0, "vertical: full-scale f not saturated (%d, %u)", a, sat);
}

/* Dose bound: 7 days of full-scale a_w (|a_w| = 1024 m/s^2, a_w^2 = 2^62
 * in Q20.42) do not overflow; the dose saturates (counted) after 2^26
 * steps = 7.77 days, and MSDV stays at its maximum. */
static void check_overflow(void)
{
    static msdv_t m;
    const long week = 7L * 86400 * 100;
    long k;
    uint32_t prev = 0, v;
    int mono = 1;
    msdv_init(&m);
    for (k = 0; k < week; k++) {
        msdv_accumulate(&m, INT32_MIN);
        if ((k & 0xFFFFF) == 0) {
            v = msdv_value(&m);
            mono &= v >= prev;
            prev = v;
        }
    }
    CHECK(m.sat == 0 && m.dose_hi == (uint64_t)week << 38 && m.dose_lo == 0,
          "7 days of full-scale a_w: dose %llu (sat %u)", (unsigned long long)m.dose_hi, m.sat);
    v = msdv_value(&m);
    printf("test_msdv: 7 days at |a_w| = 1024 m/s^2: dose at %.1f %% of its range, MSDV_z %.1f m/s^1.5 "
           "(sqrt(0.01 N) 1024 = %.1f)\n", 100.0 * ldexp((double)m.dose_hi, -64), v / 4096.0,
           1024.0 * sqrt(0.01 * (double)week));
    CHECK(fabs(v / 4096.0 - 1024.0 * sqrt(0.01 * (double)week)) < 0.5 / 4096 + 1e-9 * v,
          "MSDV after 7 days");
    for (; k < (1L << 26) + 1000; k++) {
        msdv_accumulate(&m, INT32_MIN);
    }
    v = msdv_value(&m);
    /* capacity 2^26 - 1 full-scale steps: the 2^26-th saturates */
    CHECK(mono && m.sat == 1001 && m.dose_hi == UINT64_MAX && v >= prev,
          "saturation: sat %u, dose %llu, MSDV %u", m.sat, (unsigned long long)m.dose_hi, v);
    CHECK(fabs(v / 4096.0 - 0.1 * sqrt(ldexp(1, 46))) < 1.0 / 4096, "MSDV at full dose %.6f", v / 4096.0);
    /* 2 m/s^2 rms for 7 days uses 2^-18 of the range */
    msdv_init(&m);
    for (k = 0; k < 1000; k++) {
        msdv_accumulate(&m, (k & 1) ? FX_RATIO(2, 1, FX_ACC_FRAC) : -FX_RATIO(2, 1, FX_ACC_FRAC));
    }
    printf("test_msdv: 2 m/s^2 rms: 7 days fill %.2e of the dose range (%.0f years to saturation)\n",
           ldexp((double)m.dose_hi, -64) * (double)week / 1000.0,
           ldexp(1, 64) / ((double)m.dose_hi / 1000.0) / (100.0 * 86400 * 365.25));
    CHECK(ldexp((double)m.dose_hi, -64) * (double)week / 1000.0 < 1e-5, "2 m/s^2 rms bound");
}

/* Saturating input through the whole filter: a +-1024 m/s^2 square wave
 * (the Q10.21 limits) for 10 min saturates the sections (counted), a_w and
 * MSDV stay defined, and the filter recovers on gravity. */
static void check_saturating_input(void)
{
    msdv_t m;
    const int32_t up[3] = {0, FX_G0, 0};
    long k;
    uint32_t prev = 0, v;
    int mono = 1, tail = 0;
    msdv_init(&m);
    for (k = 0; k < 60000; k++) {
        int32_t f[3] = {0, ((k / 312) & 1) ? INT32_MAX : INT32_MIN, 0};
        msdv_step(&m, f, up);
        if (k % 1000 == 0) {
            v = msdv_value(&m);
            mono &= v >= prev;
            prev = v;
        }
    }
    printf("test_msdv: +-1024 m/s^2 square wave 600 s: %u saturations, MSDV_z %.1f m/s^1.5\n", m.sat,
           msdv_value(&m) / 4096.0);
    CHECK(m.sat > 0 && mono, "saturating input: sat %u, monotone %d", m.sat, mono);
    for (k = 0; k < 60000; k++) {
        int32_t a = msdv_step(&m, up, up);
        if (k > 30000 && (a < 0 ? -a : a) > tail) tail = a < 0 ? -a : a;
    }
    CHECK(tail <= 1, "no recovery after saturation: |a_w| %d LSB", tail);
}

static void check_value_rounding(void)
{
    static const uint64_t hi[] = {0, 1, 2, 3, 1000, 123456789, 1ull << 40, (1ull << 40) + 12345,
                                  0x123456789ABCDEFull, UINT64_MAX / 3, UINT64_MAX};
    static const uint32_t lo[] = {0, 0xFFFFFF, 0x800000, 1, 12345, 0, 0, 0xABCDEF, 77, 0, 0xFFFFFF};
    double worst = 0;
    size_t i;
    for (i = 0; i < sizeof hi / sizeof hi[0]; i++) {
        msdv_t m;
        double exact, got;
        msdv_init(&m);
        m.dose_hi = hi[i];
        m.dose_lo = lo[i];
        exact = sqrt(0.01 * (ldexp((double)hi[i], -18) + ldexp((double)lo[i], -42))) * 4096;
        got = msdv_value(&m);
        if (fabs(got - exact) > worst) worst = fabs(got - exact);
    }
    printf("test_msdv: msdv_value: max error %.3f LSB of Q20.12\n", worst);
    CHECK(worst <= 0.9 + 1e-6, "msdv_value rounding %.3f LSB", worst);
}

int main(void)
{
    msdv_ref_sec_t sec[MSDV_REF_NSEC];
    msdv_ref_design(sec);
    check_coefficients(sec);
    check_sensitivity(sec);
    check_gains(sec);
    check_ride();
    check_noise();
    check_sine_closed_form(sec);
    check_zero_and_gravity();
    check_vertical();
    check_value_rounding();
    check_overflow();
    check_saturating_input();
    return th_done("test_msdv");
}
