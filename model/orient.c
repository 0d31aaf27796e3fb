/*
 * Quaternion complementary filter and gyro-only gravity, fixed point.
 * Formats: quaternions and rotation matrices Q2.30, f and g Q10.21 m/s^2,
 * w Q8.23 rad/s, angles Q3.29 rad. Products are formed in 64 bits and
 * rounded half up (fx_rshr64) back to 32.
 */
#include "orient.h"

#include "fx.h"

#define ONE FX_ONE_UNIT

void orient_qmul(const int32_t a[4], const int32_t b[4], int32_t r[4])
{
    /* |a|, |b| <= ~1: each sum is bounded by |a||b| <= ~2^60. */
    int64_t w = (int64_t)a[0] * b[0] - (int64_t)a[1] * b[1] -
                (int64_t)a[2] * b[2] - (int64_t)a[3] * b[3];
    int64_t x = (int64_t)a[0] * b[1] + (int64_t)a[1] * b[0] +
                (int64_t)a[2] * b[3] - (int64_t)a[3] * b[2];
    int64_t y = (int64_t)a[0] * b[2] - (int64_t)a[1] * b[3] +
                (int64_t)a[2] * b[0] + (int64_t)a[3] * b[1];
    int64_t z = (int64_t)a[0] * b[3] + (int64_t)a[1] * b[2] -
                (int64_t)a[2] * b[1] + (int64_t)a[3] * b[0];
    r[0] = (int32_t)fx_rshr64(w, 30);
    r[1] = (int32_t)fx_rshr64(x, 30);
    r[2] = (int32_t)fx_rshr64(y, 30);
    r[3] = (int32_t)fx_rshr64(z, 30);
}

void orient_qnormalize(int32_t q[4], uint32_t *sat)
{
    /* Scale so that the largest component lies in [2^29, 2^30] (exact left
     * shifts for small q), then: sum of squares in Q.58 (each square
     * pre-shifted by 2, so four int32 squares cannot overflow), |q| in Q.29,
     * 1/|q| in Q2.30. Works for any non-zero q. */
    uint64_t n2 = 0;
    uint32_t n, m = 0;
    int64_t inv;
    int i;
    unsigned sh = 0;
    for (i = 0; i < 4; i++) {
        uint32_t a = q[i] < 0 ? (uint32_t)0 - (uint32_t)q[i] : (uint32_t)q[i];
        if (a > m) {
            m = a;
        }
    }
    /* Fast path, the normal case (|q|^2 = 1 + e with |e| < 2^-12 after a
     * gyro step below 3.5 rad/s or a tilt correction): one Newton step
     * q * (3 - |q|^2)/2 leaves |q|^2 - 1 below 0.75 e^2 < 5e-8, with no
     * square root and no division. Larger |e| (fast rotations, start-up)
     * takes the exact path below. */
    if (m <= ((uint32_t)1 << 30) + ((uint32_t)1 << 26)) {
        int64_t x = 0, e;
        for (i = 0; i < 4; i++) {
            x += (int64_t)q[i] * q[i]; /* Q.60, < 4.6 * 2^60 */
        }
        e = fx_rshr64(x, 30) - ONE; /* Q2.30 */
        if (e > -((int64_t)1 << 18) && e < ((int64_t)1 << 18)) {
            int32_t f = (int32_t)(ONE - fx_rshr64(e, 1)); /* (3 - |q|^2)/2 */
            for (i = 0; i < 4; i++) {
                q[i] = (int32_t)fx_rshr64((int64_t)q[i] * f, 30);
            }
            return;
        }
    }
    if (m == 0) {
        q[0] = ONE;
        q[1] = q[2] = q[3] = 0;
        fx_count(sat);
        return;
    }
    while (m < ((uint32_t)1 << 29)) {
        m <<= 1;
        sh++;
    }
    for (i = 0; i < 4; i++) {
        int32_t v = (int32_t)((uint32_t)q[i] << sh); /* |v| <= 2^30 */
        q[i] = v;
        n2 += (uint64_t)((int64_t)v * v) >> 2;
    }
    n = fx_isqrt64(n2); /* >= 2^28 */
    inv = fx_divr64((int64_t)1 << 59, (int64_t)n); /* <= 2^31 */
    for (i = 0; i < 4; i++) { /* |q_i inv| <= 2^61 -> <= 2^31 after >> 30 */
        q[i] = fx_sat32(fx_rshr64((int64_t)q[i] * inv, 30), sat);
    }
}

void orient_qmatrix(const int32_t q[4], int32_t r[3][3])
{
    int64_t ww = (int64_t)q[0] * q[0], xx = (int64_t)q[1] * q[1];
    int64_t yy = (int64_t)q[2] * q[2], zz = (int64_t)q[3] * q[3];
    int64_t xy = (int64_t)q[1] * q[2], xz = (int64_t)q[1] * q[3];
    int64_t yz = (int64_t)q[2] * q[3], wx = (int64_t)q[0] * q[1];
    int64_t wy = (int64_t)q[0] * q[2], wz = (int64_t)q[0] * q[3];
    /* Q.60 sums, each within +-2^61 for |q| ~ 1; shift 30 -> Q2.30. The
     * factor 2 is folded into the shift (29). */
    r[0][0] = (int32_t)fx_rshr64(ww + xx - yy - zz, 30);
    r[0][1] = (int32_t)fx_rshr64(xy - wz, 29);
    r[0][2] = (int32_t)fx_rshr64(xz + wy, 29);
    r[1][0] = (int32_t)fx_rshr64(xy + wz, 29);
    r[1][1] = (int32_t)fx_rshr64(ww - xx + yy - zz, 30);
    r[1][2] = (int32_t)fx_rshr64(yz - wx, 29);
    r[2][0] = (int32_t)fx_rshr64(xz - wy, 29);
    r[2][1] = (int32_t)fx_rshr64(yz + wx, 29);
    r[2][2] = (int32_t)fx_rshr64(ww - xx - yy + zz, 30);
}

void orient_q_from_up(const int32_t f[3], int32_t q[4], uint32_t *sat)
{
    /* Half-way quaternion: for unit a and b = up, q ~ (1 + a.b, a x b)
     * = (1 + a_y, -a_z, 0, a_x). */
    uint64_t n2 = (uint64_t)((int64_t)f[0] * f[0]) +
                  (uint64_t)((int64_t)f[1] * f[1]) +
                  (uint64_t)((int64_t)f[2] * f[2]);
    uint32_t n = fx_isqrt64(n2 >> 2); /* |f| / 2, any scale */
    int32_t a[3];
    int i;
    if (n == 0) {
        q[0] = ONE;
        q[1] = q[2] = q[3] = 0;
        fx_count(sat);
        return;
    }
    for (i = 0; i < 3; i++) { /* a = f/|f| in Q2.30 */
        a[i] = fx_sat32(fx_divr64((int64_t)f[i] * (ONE / 2), (int64_t)n), sat);
    }
    /* Halved so that 1 + a_y <= 2 stays inside Q2.30. For a_y < 0 the sum
     * 1 + a_y cancels; use the identity 1 + a_y = (a_x^2 + a_z^2)/(1 - a_y)
     * of a unit vector instead, which keeps full relative precision when f
     * points nearly straight down. */
    if (a[1] >= 0) {
        q[0] = (int32_t)fx_rshr64((int64_t)ONE + a[1], 1);
    } else {
        int64_t h2 = (int64_t)a[0] * a[0] + (int64_t)a[2] * a[2]; /* Q.60 */
        q[0] = (int32_t)fx_divr64(fx_rshr64(h2, 1), (int64_t)ONE - a[1]);
    }
    q[1] = (int32_t)fx_rshr64(-(int64_t)a[2], 1);
    q[2] = 0;
    q[3] = (int32_t)fx_rshr64((int64_t)a[0], 1);
    if (q[0] == 0 && q[1] == 0 && q[3] == 0) { /* straight down */
        q[1] = ONE;
    }
    orient_qnormalize(q, sat);
}

void orient_gravity(const int32_t q[4], int32_t g[3])
{
    /* Second row of R(q), scaled by 9.81: Q2.30 * Q10.21 -> Q10.21. */
    int64_t xy = (int64_t)q[1] * q[2], wz = (int64_t)q[0] * q[3];
    int64_t yz = (int64_t)q[2] * q[3], wx = (int64_t)q[0] * q[1];
    int64_t r0 = fx_rshr64(xy + wz, 29);
    int64_t r1 = fx_rshr64((int64_t)q[0] * q[0] - (int64_t)q[1] * q[1] +
                               (int64_t)q[2] * q[2] - (int64_t)q[3] * q[3],
                           30);
    int64_t r2 = fx_rshr64(yz - wx, 29);
    g[0] = (int32_t)fx_rshr64(r0 * FX_G0, 30);
    g[1] = (int32_t)fx_rshr64(r1 * FX_G0, 30);
    g[2] = (int32_t)fx_rshr64(r2 * FX_G0, 30);
}

void orient_step_angle(const int32_t w[3], uint32_t k_dt, int32_t a[3],
                       uint32_t *sat)
{
    /* Q8.23 * Q0.32 = Q8.55 -> Q2.30 (shift 25); |w| > 200 rad/s
     * saturates. */
    int i;
    for (i = 0; i < 3; i++) {
        a[i] = fx_sat32(fx_rshr64((int64_t)w[i] * (int64_t)k_dt, 25), sat);
    }
}

void orient_cross_inc(const int32_t v[3], const int32_t a[3], int64_t inc[3],
                      uint32_t *sat)
{
    /* Q10.21 * Q2.30 = Q12.51 products; difference saturated; << 2 to the
     * wide Q10.53 format, saturated. */
    int64_t c0 = fx_add64((int64_t)v[1] * a[2], -((int64_t)v[2] * a[1]), sat);
    int64_t c1 = fx_add64((int64_t)v[2] * a[0], -((int64_t)v[0] * a[2]), sat);
    int64_t c2 = fx_add64((int64_t)v[0] * a[1], -((int64_t)v[1] * a[0]), sat);
    inc[0] = fx_shl64(c0, 2, sat);
    inc[1] = fx_shl64(c1, 2, sat);
    inc[2] = fx_shl64(c2, 2, sat);
}

/* 1 m/s^2 squared in Q.42: below this |f| the tilt step is skipped. */
#define TILT_MIN_F2 ((int64_t)1 << 42)

int orient_cf_step(int32_t q[4], const int32_t w[3], const int32_t f[3],
                   uint32_t k_dt, int32_t alpha, uint32_t *sat)
{
    int32_t h[3], p[4], r[3][3], u[3], qc[4];
    int32_t phi, beta, cb, sb;
    uint64_t s2, c2; /* up to 2^62 each: unsigned, so the sum cannot overflow */
    uint32_t s;
    int i;

    /* 1. Gyro: q + q (x) (0, w dt/2). */
    for (i = 0; i < 3; i++) { /* Q8.23 * Q0.32 = Q.55 -> Q2.30 halved */
        h[i] = fx_sat32(fx_rshr64((int64_t)w[i] * (int64_t)k_dt, 26), sat);
    }
    {
        int32_t hv[4] = {0, 0, 0, 0};
        hv[1] = h[0];
        hv[2] = h[1];
        hv[3] = h[2];
        orient_qmul(q, hv, p);
        for (i = 0; i < 4; i++) {
            p[i] = fx_add(q[i], p[i], sat);
        }
    }
    orient_qnormalize(p, sat);

    /* 2. Tilt: measured up in the world frame. */
    orient_qmatrix(p, r);
    for (i = 0; i < 3; i++) {
        int64_t acc = (int64_t)r[i][0] * f[0] + (int64_t)r[i][1] * f[1] +
                      (int64_t)r[i][2] * f[2];
        u[i] = fx_sat32(fx_rshr64(acc, 30), sat);
    }
    s2 = (uint64_t)((int64_t)u[0] * u[0]) + (uint64_t)((int64_t)u[2] * u[2]);
    c2 = (uint64_t)((int64_t)u[1] * u[1]);
    if (s2 + c2 < (uint64_t)TILT_MIN_F2) {
        for (i = 0; i < 4; i++) {
            q[i] = p[i];
        }
        return 1;
    }
    s = fx_isqrt64(s2); /* |u_xz|, Q10.21, < 2^31.5 */
    if (s == 0 && u[1] > 0) {     /* already straight up */
        for (i = 0; i < 4; i++) {
            q[i] = p[i];
        }
        return 0;
    }
    /* phi in [0, pi]: angle between u and up. */
    phi = fx_atan2(fx_sat32((int64_t)s, sat), u[1]);
    beta = (int32_t)fx_rshr64((int64_t)phi * alpha, 25); /* alpha phi / 2 */
    fx_sincos(beta, &cb, &sb);
    qc[0] = cb;
    qc[2] = 0;
    if (s == 0) { /* straight down: turn about world x */
        qc[1] = sb;
        qc[3] = 0;
    } else { /* axis (u x up)/|u x up| = (-u_z, 0, u_x)/s */
        qc[1] = fx_sat32(fx_divr64(-(int64_t)sb * u[2], (int64_t)s), sat);
        qc[3] = fx_sat32(fx_divr64((int64_t)sb * u[0], (int64_t)s), sat);
    }
    orient_qmul(qc, p, q);
    orient_qnormalize(q, sat);
    return 0;
}

void orient_gyro_step(int64_t g[3], const int32_t w[3], uint32_t k_dt,
                      uint32_t *sat)
{
    int32_t a[3], gh[3];
    int64_t inc[3];
    uint64_t n2 = 0;
    uint32_t n;
    int32_t scale;
    int i;

    orient_step_angle(w, k_dt, a, sat);
    for (i = 0; i < 3; i++) {
        gh[i] = fx_hi(g[i], sat);
    }
    orient_cross_inc(gh, a, inc, sat); /* dg/dt = -w x g = g x w */
    for (i = 0; i < 3; i++) {
        g[i] = fx_add64(g[i], inc[i], sat);
        gh[i] = fx_hi(g[i], sat);
        n2 += (uint64_t)((int64_t)gh[i] * gh[i]); /* Q.42, < 3 * 2^62 */
    }
    n = fx_isqrt64(n2); /* |g| in Q.21 */
    if (n == 0) {
        fx_count(sat);
        return;
    }
    /* scale = 9.81 / |g| in Q2.30; g <- g * scale on the full wide value:
     * g = hi 2^32 + lo with 0 <= lo < 2^32, so g s = (hi s) 2^32 + lo s. */
    scale = fx_sat32(fx_divr64((int64_t)FX_G0 << 30, (int64_t)n), sat);
    for (i = 0; i < 3; i++) {
        int64_t hi = fx_asr64(g[i], 32);
        int64_t lo = g[i] - hi * ((int64_t)1 << 32);
        int64_t top = fx_shl64(hi * scale, 2, sat);
        g[i] = fx_add64(top, fx_rshr64(lo * scale, 30), sat);
    }
}
