/*
 * Fixed-point helpers for the model core.
 *
 * Conventions (see docs/model.md for the full Q-format table):
 *   QM.N  signed two's complement, M integer bits including sign, N fraction
 *         bits; value = raw / 2^N. Q10.21 in int32_t covers +-1024 with a
 *         resolution of 4.77e-7.
 *   A "wide" state is an int64_t whose upper 32 bits are the int32 signal
 *   in its Q format and whose lower 32 bits are extra fraction: a Q10.21
 *   signal has a Q10.53 wide state. Increments e * k with e in QM.N (int32)
 *   and k in Q0.32 (uint32) land in the wide format exactly, with no
 *   rounding, so slow poles (dt/tau ~ 1e-5) never lose their increments.
 *
 * Rounding: every right shift here says how it rounds. fx_asr*() floor
 * (round toward -inf), fx_rshr*() round half up, i.e. floor(x/2^n + 1/2).
 * Neither relies on the implementation-defined >> of negative values.
 *
 * Saturation: helpers that can overflow take `uint32_t *sat`, clamp, and
 * increment *sat (which itself stops at UINT32_MAX). Nothing wraps.
 *
 * No floating point, no allocation, no I/O.
 */
#ifndef MODEL_FX_H
#define MODEL_FX_H

#include <stdint.h>

/* GCC and Clang forms (leading-zero counts, overflow flags, arithmetic >>)
 * of helpers that have a portable C99 form beside them, with the same
 * results. -DFX_PORTABLE selects the portable forms anyway, so that
 * tests/check_model.sh can test them on the host. */
#if defined(__GNUC__) && !defined(FX_PORTABLE)
#define FX_GNUC 1
#else
#define FX_GNUC 0
#endif

/* Q formats used across the model (fraction bits). */
#define FX_ACC_FRAC 21  /* Q10.21 m/s^2: specific force, g, v_s, ... */
#define FX_RATE_FRAC 23 /* Q8.23 rad/s: angular velocity */
#define FX_UNIT_FRAC 30 /* Q2.30 dimensionless: quaternions, unit vectors, h */
#define FX_GAIN_FRAC 24 /* Q8.24 dimensionless gains, 1/s gains */
#define FX_TIME_FRAC 16 /* Q16.16 seconds */
#define FX_ANG_FRAC 29  /* Q3.29 radians (CORDIC angles) */
#define FX_DEG_FRAC 22  /* Q9.22 degrees */
#define FX_PCT_FRAC 23  /* Q8.23 percent */

#define FX_ONE_UNIT ((int32_t)1 << FX_UNIT_FRAC)

/* Integer rational to Q format, rounded half away from zero; for
 * compile-time constants only (no floating point anywhere). */
#define FX_RATIO(num, den, frac)                                              \
    ((int32_t)((((int64_t)(num) * ((int64_t)1 << (frac))) +                   \
                (((num) >= 0) ? (den) / 2 : -((den) / 2))) / (den)))

/* 9.81 m/s^2, the model's gravity magnitude, in Q10.21. */
#define FX_G0 FX_RATIO(981, 100, FX_ACC_FRAC)

/* pi in Q3.29. */
#define FX_PI_ANG ((int32_t)1686629713)

static inline void fx_count(uint32_t *sat)
{
    if (*sat != UINT32_MAX) {
        (*sat)++;
    }
}

/* floor(x / 2^n), n in 0..62. */
static inline int64_t fx_asr64(int64_t x, unsigned n)
{
    return x >= 0 ? (x >> n) : ~((~x) >> n);
}

static inline int32_t fx_asr32(int32_t x, unsigned n)
{
    return x >= 0 ? (x >> n) : ~((~x) >> n);
}

/* floor(x / 2^n + 1/2), n in 1..62. Cannot overflow. */
static inline int64_t fx_rshr64(int64_t x, unsigned n)
{
    return fx_asr64(x, n) + (int64_t)(((uint64_t)x >> (n - 1)) & 1u);
}

static inline int32_t fx_sat32(int64_t v, uint32_t *sat)
{
#if FX_GNUC
    /* In range iff the low word sign-extends to v: one compare of the high
     * word with the low word's sign on a 32-bit core. (GCC and Clang define
     * the narrowing conversion as modulo 2^32.) */
    if ((int64_t)(int32_t)v != v) {
        fx_count(sat);
        return v > 0 ? INT32_MAX : INT32_MIN;
    }
    return (int32_t)v;
#else
    if (v > INT32_MAX) {
        fx_count(sat);
        return INT32_MAX;
    }
    if (v < INT32_MIN) {
        fx_count(sat);
        return INT32_MIN;
    }
    return (int32_t)v;
#endif
}

/* Saturating 64-bit add and subtract. With GCC or Clang the overflow test
 * is the add's own overflow flag (__builtin_*_overflow: two instructions
 * and a branch on a 32-bit core instead of two 64-bit compares); an
 * overflow only happens when the true result is beyond the range on the
 * side of b's sign (add) or opposite to it (subtract), so the clamp is the
 * same as the portable form's. */
static inline int64_t fx_add64(int64_t a, int64_t b, uint32_t *sat)
{
#if FX_GNUC
    int64_t r;
    if (__builtin_add_overflow(a, b, &r)) {
        fx_count(sat);
        return b > 0 ? INT64_MAX : INT64_MIN;
    }
    return r;
#else
    if (b > 0 && a > INT64_MAX - b) {
        fx_count(sat);
        return INT64_MAX;
    }
    if (b < 0 && a < INT64_MIN - b) {
        fx_count(sat);
        return INT64_MIN;
    }
    return a + b;
#endif
}

static inline int64_t fx_sub64(int64_t a, int64_t b, uint32_t *sat)
{
#if FX_GNUC
    int64_t r;
    if (__builtin_sub_overflow(a, b, &r)) {
        fx_count(sat);
        return b < 0 ? INT64_MAX : INT64_MIN;
    }
    return r;
#else
    if (b < 0 && a > INT64_MAX + b) {
        fx_count(sat);
        return INT64_MAX;
    }
    if (b > 0 && a < INT64_MIN + b) {
        fx_count(sat);
        return INT64_MIN;
    }
    return a - b;
#endif
}

/* a * 2^n with saturation, n in 0..62. */
static inline int64_t fx_shl64(int64_t a, unsigned n, uint32_t *sat)
{
    if (a > (INT64_MAX >> n)) {
        fx_count(sat);
        return INT64_MAX;
    }
    if (a < -(INT64_MAX >> n) - 1) { /* = -2^(63-n) */
        fx_count(sat);
        return INT64_MIN;
    }
    return (int64_t)((uint64_t)a << n);
}

/* round(a * b / 2^n) saturated to int32, n in 1..62. */
static inline int32_t fx_mul(int32_t a, int32_t b, unsigned n, uint32_t *sat)
{
    return fx_sat32(fx_rshr64((int64_t)a * b, n), sat);
}

/* a + b and a - b saturated to int32 (the overflow flag with GCC/Clang,
 * as fx_add64). */
static inline int32_t fx_add(int32_t a, int32_t b, uint32_t *sat)
{
#if FX_GNUC
    int32_t r;
    if (__builtin_add_overflow(a, b, &r)) {
        fx_count(sat);
        return b > 0 ? INT32_MAX : INT32_MIN;
    }
    return r;
#else
    return fx_sat32((int64_t)a + b, sat);
#endif
}
static inline int32_t fx_sub(int32_t a, int32_t b, uint32_t *sat)
{
#if FX_GNUC
    int32_t r;
    if (__builtin_sub_overflow(a, b, &r)) {
        fx_count(sat);
        return b < 0 ? INT32_MAX : INT32_MIN;
    }
    return r;
#else
    return fx_sat32((int64_t)a - b, sat);
#endif
}

/* The int32 signal held in a wide state: round(x / 2^32), saturated.
 * round(x / 2^32) only leaves the int32 range upwards, at 2^31, for
 * x >= 2^63 - 2^31, exactly when x + 2^31 overflows; otherwise it is the
 * high word of x + 2^31. With GCC/Clang that is the add's overflow flag and
 * the high word (their >> of a negative value is arithmetic). */
static inline int32_t fx_hi(int64_t x, uint32_t *sat)
{
#if FX_GNUC
    int64_t r;
    if (__builtin_add_overflow(x, (int64_t)1 << 31, &r)) {
        fx_count(sat);
        return INT32_MAX;
    }
    return (int32_t)(r >> 32);
#else
    return fx_sat32(fx_rshr64(x, 32), sat);
#endif
}

/* A wide state holding the int32 signal v exactly. */
static inline int64_t fx_wide(int32_t v)
{
    return (int64_t)((uint64_t)(int64_t)v << 32);
}

/* Wide increment e * k: e in QM.N (int32), k in Q0.32, result in the wide
 * format QM.(N+32). Exact; |e * k| < 2^63 always. */
static inline int64_t fx_winc(int32_t e, uint32_t k)
{
    return (int64_t)e * (int64_t)k;
}

/* floor(n / d) for d > 0, exactly as the C operator. When d < 2^32 and
 * the quotient fits in 32 bits it is done with two 32-bit divisions (the
 * long division of Knuth's algorithm D on 16-bit digits) instead of the
 * compiler's generic 64-bit division helper, which costs a few hundred
 * instructions on a 32-bit core; otherwise with the C operator.
 * tests/test_fx.c compares both paths with the operator. */
uint64_t fx_udiv64(uint64_t n, uint64_t d);

/* round(n / d) for d > 0, halves away from zero; |n| < 2^62. */
static inline int64_t fx_divr64(int64_t n, int64_t d)
{
    uint64_t q = fx_udiv64((uint64_t)(n >= 0 ? n : -n) + (uint64_t)(d / 2), (uint64_t)d);
    return n >= 0 ? (int64_t)q : -(int64_t)q;
}

/* round(sqrt(x)), exact to the nearest integer. */
uint32_t fx_isqrt64(uint64_t x);

/* The nodes of fx_isqrt32 (fx.c). */
extern const uint32_t fx_sqrt_tab[193];

/* The even left shift s that puts x > 0 in [2^30, 2^32): both forms of
 * fx_isqrt32 start from it. */
static inline int fx_even_shift32(uint32_t x)
{
#if FX_GNUC
    return __builtin_clz(x) & ~1;
#else
    int s;
    for (s = 0; (x << s) < ((uint32_t)1 << 30); s += 2) {
    }
    return s;
#endif
}

/* fx_isqrt32: round(sqrt(x)), 32-bit arithmetic only. Two forms with the
 * same results: with a hardware divide (__ARM_FEATURE_IDIV: Cortex-M3/M4,
 * where UDIV is one instruction), an 8-bit table estimate and two Newton
 * steps; elsewhere (the host, where a division costs tens of cycles, and the
 * Cortex-M0, which has none), an interpolated table and no division. */
#if defined(__ARM_FEATURE_IDIV)
/* floor(16 sqrt(t)) for t = 64..255 (fx.c). */
extern const uint8_t fx_sqrt_tab8[192];
/* round(sqrt(x)) with 32-bit arithmetic: an 8-bit first estimate from the
 * top bits of x (a table), two integer Newton steps r = (r + x / r) / 2,
 * which never fall below floor(sqrt(x)) and land within a few units of it,
 * then the exact floor by r * r > x, then round to nearest as fx_isqrt64
 * (up when x - r^2 > r). Equal to the bit-by-bit method for every x
 * (tests/test_fx.c checks every rounding threshold and random inputs; the
 * 2^32 inputs were compared once exhaustively, docs/performance.md). */
static inline uint16_t fx_isqrt32(uint32_t x)
{
    uint32_t r;
    int s;
    if (x == 0) {
        return 0;
    }
    s = fx_even_shift32(x);
    /* sqrt(x << s) ~ 16 sqrt(t) 2^8, t = top 8 bits; >= 1 */
    r = ((uint32_t)fx_sqrt_tab8[((x << s) >> 24) - 64] << 8) >> (s / 2);
    r = (r + x / r) >> 1;
    r = (r + x / r) >> 1;
    if (r > 65535u) {
        r = 65535u;
    }
    while (r * r > x) {
        r--;
    }
    if (x - r * r > r && r < 65535u) {
        r++;
    }
    return (uint16_t)r;
}
#else
/* round(sqrt(x)) with 32-bit arithmetic and no division. y = x 4^h in
 * [2^30, 2^32); sqrt(y) in Q.8 is interpolated linearly between the table
 * nodes at multiples of 2^24 (i = y >> 24, fraction f = 16 bits of y below
 * it): sqrt is concave, so the chord lies below it by at most
 * 2^48 / 8 x max |sqrt''| = 0.25 (at y = 2^30); the node rounding (1/512),
 * the floor of the product and the 8 bits of y dropped (1/256 each) make
 * the interpolant E fall short by less than 0.262 and never exceed sqrt(y)
 * by more than 1/512, so E + 69/256 lies in [sqrt(y), sqrt(y) + 0.273) and
 * r = floor((E + 69/256) / 2^h) is floor(sqrt(x)) or one above it: one
 * test r^2 > x gives the floor, then round to nearest as fx_isqrt64 (up
 * when x - r^2 > r), saturated at 65535. Equal to the bit-by-bit method for
 * every x (tests/test_fx.c checks every rounding threshold and random
 * inputs; the 2^32 inputs were compared once exhaustively,
 * docs/performance.md). */
static inline uint16_t fx_isqrt32(uint32_t x)
{
    uint32_t y, i, e, r;
    int s;
    if (x == 0) {
        return 0;
    }
    s = fx_even_shift32(x);
    y = x << s;
    i = (y >> 24) - 64;
    e = fx_sqrt_tab[i] + (((fx_sqrt_tab[i + 1] - fx_sqrt_tab[i]) * ((y >> 8) & 0xFFFFu)) >> 16) + 69u;
    r = e >> (8 + s / 2);
    r = r > 65535u ? 65535u : r;
    /* the corrections as 0/1 sums, without branches: the rounding goes
     * either way at random in an image */
    r -= r * r > x;
    r += (x - r * r > r) & (r < 65535u);
    return (uint16_t)r;
}
#endif

/* CORDIC. Angles in Q3.29 radians, vectors in any consistent scale.
 * fx_atan2(y, x): angle of (x, y) in (-pi, pi]; 0 for (0, 0). Error below
 * 1e-7 rad (tests/test_fx.c). */
int32_t fx_atan2(int32_t y, int32_t x);
/* cos and sin of `ang` (Q3.29 rad, any value) in Q2.30. Error below 2e-8
 * (measured 1.6e-8: truncation in the 30 shift-and-add steps). */
void fx_sincos(int32_t ang, int32_t *c, int32_t *s);

/* Degrees Q9.22 <-> radians Q3.29, rounded. */
int32_t fx_deg_to_ang(int32_t deg);
int32_t fx_ang_to_deg(int32_t ang);

#endif
