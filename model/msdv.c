/*
 * ISO 2631-1 MSDV_z; see msdv.h and docs/msdv.md.
 */
#include "msdv.h"

/* round(2^32 c) of the double design (host_sim/ref/msdv_ref.c, bilinear
 * transform at 100 Hz, each section pre-warped at its corner frequencies);
 * tests/test_msdv.c recomputes and compares them. */
const msdv_sec_t msdv_sections[MSDV_NSEC] = {
    /* H_h: high-pass 0.08 Hz, Q 1/sqrt2: n1 = n0 = 0 (double zero at z = 1) */
    {4279728764u, 0, 0, 30531131, 108133},
    /* H_l: low-pass 0.63 Hz, Q 1/sqrt2: n0 = d0 (DC gain exactly 1) */
    {1636433u, 6545730, 6545730, 240373445, 6545730},
    /* H_t: low-pass 0.25 Hz, Q 0.86 (f3 = infinity): n0 = d0 */
    {262532u, 1050129, 1050129, 78784910, 1050129},
    /* H_s: zeros 0.0625 Hz Q 0.80, poles 0.1 Hz Q 0.80 */
    {4288641465u, 21066198, 65974, 33769319, 168895},
};

/* round(2^33 / 9.81): g (Q10.21) x this / 2^24 = g / 9.81 in Q2.30. */
#define MSDV_INV_G0 875630438

void msdv_init(msdv_t *m)
{
    int k;
    for (k = 0; k < MSDV_NSEC; k++) {
        m->s[k][0] = m->s[k][1] = 0;
    }
    m->a_w = 0;
    m->dose_hi = 0;
    m->dose_lo = 0;
    m->sat = 0;
    m->started = 0;
}

int32_t msdv_vertical(const int32_t f[3], const int32_t g[3], uint32_t *sat)
{
    int64_t acc = 0;
    int i;
    for (i = 0; i < 3; i++) {
        /* u_i = g_i / 9.81 in Q2.30: at most 2^30 (+ rounding) for |g| =
         * 9.81; |g_i x INV| < 2^61 for any int32 g_i, and u_i is
         * saturated to int32 for g outside the contract (counted) */
        int32_t u = fx_sat32(fx_rshr64((int64_t)g[i] * MSDV_INV_G0, 24), sat);
        /* |f_i u_i| <= 2^62; the sum saturates (only outside the contract) */
        acc = fx_add64(acc, (int64_t)f[i] * u, sat);
    }
    return fx_sat32(fx_rshr64(acc, 30), sat); /* Q10.51 -> Q10.21 */
}

int32_t msdv_filter(msdv_t *m, int32_t a_v)
{
    int32_t x = a_v;
    int k;
    if (!m->started) {
        /* steady state for a constant a_v: the high-pass output is 0, its
         * state holds -n2 a_v; the later sections see 0 */
        m->s[0][0] = -((int64_t)a_v * (int64_t)msdv_sections[0].n2);
        m->s[0][1] = 0;
        m->started = 1;
    }
    for (k = 0; k < MSDV_NSEC; k++) {
        const msdv_sec_t *c = &msdv_sections[k];
        int64_t *s = m->s[k];
        /* every product: |x| <= 2^31, |c| < 2^32 (n2) or 2^31: below 2^63,
         * exact in Q10.53; the two-term increments are below 2^60 + 2^60
         * because |n1|, |n0|, |d1|, |d0| < 2^28 (all below 0.06) */
        int32_t y = fx_hi(fx_add64(s[0], (int64_t)x * (int64_t)c->n2, &m->sat), &m->sat);
        int64_t i1 = (int64_t)x * c->n1 - (int64_t)y * c->d1;
        int64_t i0 = (int64_t)x * c->n0 - (int64_t)y * c->d0;
        s[0] = fx_add64(fx_add64(s[0], i1, &m->sat), s[1], &m->sat);
        s[1] = fx_add64(s[1], i0, &m->sat);
        x = y;
    }
    m->a_w = x;
    return x;
}

void msdv_accumulate(msdv_t *m, int32_t a_w)
{
    /* a_w^2 in Q20.42, at most 2^62; split at bit 24 so that the sum is
     * kept exactly: dose_lo collects the low bits and carries */
    uint64_t sq = (uint64_t)((int64_t)a_w * a_w);
    uint32_t lo = m->dose_lo + (uint32_t)(sq & 0xFFFFFFu); /* < 2^25 */
    uint64_t inc = (sq >> MSDV_DOSE_SHIFT) + (lo >> MSDV_DOSE_SHIFT);
    if (m->dose_hi > UINT64_MAX - inc) {
        m->dose_hi = UINT64_MAX; /* about 7.8 days of full-scale a_w */
        m->dose_lo = 0xFFFFFFu;
        fx_count(&m->sat);
    } else {
        m->dose_hi += inc;
        m->dose_lo = lo & 0xFFFFFFu;
    }
}

int32_t msdv_step(msdv_t *m, const int32_t f[3], const int32_t g[3])
{
    int32_t a_w = msdv_filter(m, msdv_vertical(f, g, &m->sat));
    msdv_accumulate(m, a_w);
    return a_w;
}

uint32_t msdv_value(const msdv_t *m)
{
    /* MSDV = sqrt(0.01 x sum a_w^2) with sum = X / 2^(18 + e) for
     * X = dose_hi 2^e + (dose_lo >> (24 - e)), e even: the largest e <= 24
     * that keeps X in 64 bits, for the most bits under the root. Then
     * MSDV in Q.12 = 0.1 sqrt(X) 2^(12 - 9 - e/2) = 4 r / (5 2^(e/2)),
     * r = round(sqrt(X)) < 2^32. */
    unsigned e = MSDV_DOSE_SHIFT, h;
    uint64_t x, r, den;
    while (e > 0 && (m->dose_hi >> (64u - e)) != 0) {
        e -= 2;
    }
    x = e ? (m->dose_hi << e) | ((uint64_t)m->dose_lo >> (MSDV_DOSE_SHIFT - e)) : m->dose_hi;
    r = fx_isqrt64(x);
    h = e / 2;
    den = (uint64_t)5 << h;
    return (uint32_t)fx_udiv64(4 * r + den / 2, den); /* <= 4 x 2^32 / 5 < 2^32 */
}
