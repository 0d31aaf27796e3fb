/*
 * Fixed-point helpers against libm / exact integer arithmetic:
 * rounding shifts, saturation counting, integer square root (exact to the
 * nearest integer), CORDIC atan2 and sin/cos, degree <-> radian conversion.
 */
#include <math.h>
#include <stdint.h>

#include "../model/fx.h"
#include "harness.h"

#define PI 3.14159265358979323846

static uint64_t rng = 88172645463325252ULL;
static uint64_t rnd(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static void test_shifts(void)
{
    uint32_t sat = 0;
    int64_t v;
    CHECK(fx_asr64(-1, 1) == -1 && fx_asr64(-3, 1) == -2 && fx_asr64(3, 1) == 1, "asr floors");
    CHECK(fx_rshr64(-3, 1) == -1 && fx_rshr64(3, 1) == 2 && fx_rshr64(-5, 2) == -1 &&
          fx_rshr64(-6, 2) == -1 && fx_rshr64(-7, 2) == -2, "rshr rounds half up");
    CHECK(fx_asr64(INT64_MIN, 63) == -1 && fx_rshr64(INT64_MAX, 62) == 2, "extremes");
    for (v = -1000; v <= 1000; v++) {
        if (fx_rshr64(v, 3) != (int64_t)floor((double)v / 8.0 + 0.5)) {
            CHECK(0, "rshr64(%lld, 3)", (long long)v);
            break;
        }
    }
    CHECK(fx_sat32((int64_t)INT32_MAX + 1, &sat) == INT32_MAX && sat == 1, "sat high counts");
    CHECK(fx_sat32((int64_t)INT32_MIN - 1, &sat) == INT32_MIN && sat == 2, "sat low counts");
    CHECK(fx_sat32(12345, &sat) == 12345 && sat == 2, "no sat, no count");
    CHECK(fx_add64(INT64_MAX - 1, 5, &sat) == INT64_MAX && sat == 3, "add64 sat");
    CHECK(fx_add64(INT64_MIN + 1, -5, &sat) == INT64_MIN && sat == 4, "add64 sat low");
    CHECK(fx_sub64(INT64_MAX - 1, -5, &sat) == INT64_MAX && sat == 5, "sub64 sat");
    CHECK(fx_sub64(INT64_MIN + 1, 5, &sat) == INT64_MIN && sat == 6, "sub64 sat low");
    CHECK(fx_sub64(0, INT64_MIN, &sat) == INT64_MAX && sat == 7, "sub64 of INT64_MIN");
    CHECK(fx_sub64(-1, INT64_MIN, &sat) == INT64_MAX && sat == 7, "sub64 exact max, no count");
    CHECK(fx_sub64(INT64_MIN, INT64_MIN, &sat) == 0 && fx_sub64(-7, 5, &sat) == -12 && sat == 7,
          "sub64 exact");
    sat = 4;
    CHECK(fx_shl64((int64_t)1 << 61, 2, &sat) == INT64_MAX && sat == 5, "shl64 sat");
    CHECK(fx_shl64(-((int64_t)1 << 61), 2, &sat) == INT64_MIN && sat == 5, "shl64 exact min, no count");
    CHECK(fx_shl64(-((int64_t)1 << 61) - 1, 2, &sat) == INT64_MIN && sat == 6, "shl64 sat low");
    sat = UINT32_MAX;
    fx_count(&sat);
    CHECK(sat == UINT32_MAX, "counter stops at UINT32_MAX");
    CHECK(FX_G0 == 20573061, "9.81 in Q10.21 is %d", FX_G0);
}

/* The bit-by-bit round(sqrt(x)) that fx_isqrt64 replaced (32 iterations),
 * kept here as the reference the fast forms must equal bit for bit. */
static uint32_t isqrt_bitwise(uint64_t x)
{
    uint64_t rem = x, root = 0, bit = (uint64_t)1 << 62;
    while (bit > rem) {
        bit >>= 2;
    }
    while (bit != 0) {
        if (rem >= root + bit) {
            rem -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    if (rem > root && root < UINT32_MAX) {
        root++;
    }
    return (uint32_t)root;
}

/* fx_isqrt64 (32-bit path below 2^32, one Karatsuba step above) equals the
 * bit-by-bit method: every x below 2^22, both sides of every rounding and
 * floor threshold (k^2 - 1, k^2, k^2 + k, k^2 + k + 1) for 3,000,000 random
 * k of every bit length, 5,000,000 random x of every bit length, and the
 * ends of the range. */
static void test_isqrt64_fast(void)
{
    long bad = 0, n = 0;
    uint64_t x;
    int i, j;
    for (x = 0; x < ((uint64_t)1 << 22); x++, n++) {
        if (fx_isqrt64(x) != isqrt_bitwise(x)) {
            bad++;
        }
    }
    for (i = 0; i < 3000000; i++) {
        uint64_t k = (rnd() >> 32) >> (rnd() % 33), c[6];
        c[0] = k * k;
        c[1] = c[0] - 1;
        c[2] = c[0] + k;
        c[3] = c[2] + 1;
        c[4] = c[0] + 1;
        c[5] = c[2] - 1;
        for (j = 0; j < 6; j++, n++) {
            if (fx_isqrt64(c[j]) != isqrt_bitwise(c[j])) {
                bad++;
            }
        }
    }
    for (i = 0; i < 5000000; i++, n++) {
        x = rnd() >> (rnd() % 64);
        if (fx_isqrt64(x) != isqrt_bitwise(x)) {
            bad++;
        }
    }
    {
        const uint64_t e[] = {UINT64_MAX, UINT64_MAX - 1, (uint64_t)1 << 62, ((uint64_t)1 << 62) - 1,
                              ((uint64_t)1 << 32), ((uint64_t)1 << 32) - 1, ((uint64_t)1 << 32) + 1,
                              (uint64_t)UINT32_MAX * UINT32_MAX, (uint64_t)UINT32_MAX * UINT32_MAX + UINT32_MAX,
                              (uint64_t)UINT32_MAX * UINT32_MAX + UINT32_MAX + 1};
        for (j = 0; j < (int)(sizeof e / sizeof e[0]); j++, n++) {
            if (fx_isqrt64(e[j]) != isqrt_bitwise(e[j])) {
                bad++;
            }
        }
    }
    CHECK(bad == 0, "isqrt64 differs from the bit-by-bit method in %ld of %ld cases", bad, n);
}

/* fx_udiv64 equals the C operator on both of its paths: random n and d of
 * every bit length (quotients below and above 2^32), divisors with their
 * top bit set and just below a power of two, n = q d + r at the ends of
 * the remainder range, and quotients at 2^32 - 1. */
static void test_udiv64(void)
{
    long bad = 0, n = 0;
    int i;
    for (i = 0; i < 4000000; i++, n++) {
        uint64_t a = rnd() >> (rnd() % 64), d = rnd() >> (rnd() % 64);
        if (d == 0) {
            d = 1;
        }
        if (fx_udiv64(a, d) != a / d) {
            bad++;
        }
    }
    for (i = 0; i < 2000000; i++) {
        uint64_t d = rnd() >> (32 + rnd() % 32), q, r, a;
        int j;
        if (d == 0) {
            d = 1;
        }
        q = (rnd() >> 32) >> (rnd() % 33);
        for (j = 0; j < 3; j++, n++) {
            r = j == 0 ? 0 : (j == 1 ? d - 1 : rnd() % d);
            a = q * d + r;
            if (fx_udiv64(a, d) != a / d) {
                bad++;
            }
        }
    }
    {
        const uint64_t dd[] = {1, 2, 3, 0xFFFFu, 0x10000u, 0x10001u, 0x7FFFFFFFu, 0x80000000u,
                               0x80000001u, 0xFFFFFFFFu, 0x100000000ULL};
        int j;
        for (j = 0; j < (int)(sizeof dd / sizeof dd[0]); j++) {
            uint64_t d = dd[j], a[4];
            int m;
            a[0] = d * 0xFFFFFFFFu;
            a[1] = a[0] + d - 1;
            a[2] = a[0] / 2;
            a[3] = UINT64_MAX;
            for (m = 0; m < 4; m++, n++) {
                if (fx_udiv64(a[m], d) != a[m] / d) {
                    bad++;
                }
            }
        }
    }
    CHECK(bad == 0, "fx_udiv64 differs from the C operator in %ld of %ld cases", bad, n);
}

/* The saturating adds (overflow-flag forms under GCC) against the exact
 * sum clamped, with the count: random operands of every size and the ends
 * of the range. */
__extension__ typedef __int128 i128_t; /* exact sums, host compilers only */

static void test_sat_add(void)
{
    long bad = 0, n = 0;
    int i, j;
    const int64_t e64[] = {INT64_MAX, INT64_MAX - 1, INT64_MIN, INT64_MIN + 1, 0, 1, -1};
    const int32_t e32[] = {INT32_MAX, INT32_MAX - 1, INT32_MIN, INT32_MIN + 1, 0, 1, -1};
    for (i = 0; i < 2000000 + 49; i++) {
        int64_t a, b;
        int32_t a32, b32;
        if (i < 49) {
            a = e64[i / 7];
            b = e64[i % 7];
            a32 = e32[i / 7];
            b32 = e32[i % 7];
        } else {
            a = (int64_t)(rnd() >> (1 + rnd() % 63)) * ((rnd() & 1) ? -1 : 1);
            b = (int64_t)(rnd() >> (1 + rnd() % 63)) * ((rnd() & 1) ? -1 : 1);
            a32 = (int32_t)(a >> 32);
            b32 = (int32_t)(b >> 32);
        }
        for (j = 0; j < 4; j++, n++) {
            uint32_t sat = 0, want_sat;
            i128_t x = j == 0 ? (i128_t)a + b : (j == 1 ? (i128_t)a - b
                         : (j == 2 ? (i128_t)a32 + b32 : (i128_t)a32 - b32));
            i128_t lo = j < 2 ? INT64_MIN : INT32_MIN, hi = j < 2 ? INT64_MAX : INT32_MAX;
            i128_t want = x > hi ? hi : (x < lo ? lo : x), got;
            want_sat = x > hi || x < lo;
            got = j == 0 ? fx_add64(a, b, &sat) : (j == 1 ? fx_sub64(a, b, &sat)
                  : (j == 2 ? fx_add(a32, b32, &sat) : fx_sub(a32, b32, &sat)));
            if (got != want || sat != want_sat) {
                bad++;
            }
        }
    }
    CHECK(bad == 0, "saturating add/sub wrong in %ld of %ld cases", bad, n);
}

/* fx_sat32, fx_hi and fx_mul (their GCC forms) against the portable
 * definitions written out here: round half up by floor + the first dropped
 * bit, clamp with a count. */
static int64_t ref_rshr(int64_t x, unsigned n)
{
    int64_t f = x >= 0 ? (x >> n) : ~((~x) >> n);
    return f + (int64_t)(((uint64_t)x >> (n - 1)) & 1u);
}
static int32_t ref_sat(int64_t v, uint32_t *sat)
{
    if (v > INT32_MAX || v < INT32_MIN) {
        (*sat)++;
        return v > 0 ? INT32_MAX : INT32_MIN;
    }
    return (int32_t)v;
}
static void test_sat_forms(void)
{
    long bad = 0, n = 0;
    int i;
    const int64_t e[] = {INT64_MAX, INT64_MAX - ((int64_t)1 << 31), INT64_MAX - ((int64_t)1 << 31) + 1,
                         INT64_MAX - ((int64_t)1 << 31) - 1, INT64_MIN, INT64_MIN + 1,
                         (int64_t)INT32_MAX, (int64_t)INT32_MAX + 1, (int64_t)INT32_MIN,
                         (int64_t)INT32_MIN - 1, 0, -1, 1, ((int64_t)1 << 31) - 1, -((int64_t)1 << 31)};
    for (i = 0; i < 3000000 + 15; i++, n += 3) {
        int64_t v = i < 15 ? e[i] : (int64_t)(rnd() >> (1 + rnd() % 63)) * ((rnd() & 1) ? -1 : 1);
        int32_t a = (int32_t)(rnd() >> 32) >> (rnd() % 32), b = (int32_t)(rnd() >> 32) >> (rnd() % 32);
        unsigned sh = 1 + (unsigned)(rnd() % 40);
        uint32_t s1 = 0, s2 = 0;
        if (fx_sat32(v, &s1) != ref_sat(v, &s2) || s1 != s2) {
            bad++;
        }
        if (fx_hi(v, &s1) != ref_sat(ref_rshr(v, 32), &s2) || s1 != s2) {
            bad++;
        }
        if (fx_mul(a, b, sh, &s1) != ref_sat(ref_rshr((int64_t)a * b, sh), &s2) || s1 != s2) {
            bad++;
        }
    }
    CHECK(bad == 0, "fx_sat32 / fx_hi / fx_mul differ from their definitions in %ld of %ld cases", bad, n);
}

/* The loop form of fx_atan2 before its steps were unrolled and its
 * normalisation took the leading-zero count: the unrolled one must equal
 * it bit for bit. */
static const int32_t ref_cordic_atan[30] = {
    421657428, 248918915, 131521918, 66762579, 33510843, 16771758,
    8387925,   4194219,   2097141,   1048575,  524288,   262144,
    131072,    65536,     32768,     16384,    8192,     4096,
    2048,      1024,      512,       256,      128,      64,
    32,        16,        8,         4,        2,        1};

static int32_t ref_atan2(int32_t y, int32_t x)
{
    int64_t xl = x, yl = y;
    int32_t z = 0;
    int32_t xi, yi;
    uint64_t m;
    int i, sh = 0;

    if (x == 0 && y == 0) {
        return 0;
    }
    /* Rotate into the right half plane (x >= 0), remembering +-pi. */
    if (xl < 0) {
        xl = -xl;
        yl = -yl;
        z = (y >= 0) ? FX_PI_ANG : -FX_PI_ANG;
    }
    /* Normalise so that max(|x|, |y|) lies in [2^28, 2^29): the CORDIC gain
     * (1.647) and the rotation keep every intermediate below 2^31. */
    m = (uint64_t)(xl > (yl < 0 ? -yl : yl) ? xl : (yl < 0 ? -yl : yl));
    while (m >= ((uint64_t)1 << 29)) {
        m >>= 1;
        sh--;
    }
    while (m < ((uint64_t)1 << 28)) {
        m <<= 1;
        sh++;
    }
    if (sh >= 0) {
        xi = (int32_t)(xl * ((int64_t)1 << sh));
        yi = (int32_t)(yl * ((int64_t)1 << sh));
    } else {
        xi = (int32_t)fx_asr64(xl, (unsigned)-sh);
        yi = (int32_t)fx_asr64(yl, (unsigned)-sh);
    }
    for (i = 0; i < 30; i++) {
        int32_t dx = fx_asr32(yi, (unsigned)i);
        int32_t dy = fx_asr32(xi, (unsigned)i);
        if (yi > 0) {
            xi += dx;
            yi -= dy;
            z += ref_cordic_atan[i];
        } else if (yi < 0) {
            xi -= dx;
            yi += dy;
            z -= ref_cordic_atan[i];
        } else {
            break; /* exactly on the axis: done, no dithering */
        }
    }
    /* Map -pi to +pi so that the range is (-pi, pi]. */
    if (z <= -FX_PI_ANG) {
        z = (int32_t)((int64_t)z + 2 * (int64_t)FX_PI_ANG);
    } else if (z > FX_PI_ANG) {
        z = (int32_t)((int64_t)z - 2 * (int64_t)FX_PI_ANG);
    }
    return z;
}

static void test_atan2_same(void)
{
    long bad = 0, n = 0;
    int i;
    const int32_t e[] = {0, 1, -1, INT32_MAX, INT32_MIN, 1 << 28, (1 << 28) - 1, 1 << 29, (1 << 29) - 1};
    for (i = 0; i < 81; i++, n++) {
        if (fx_atan2(e[i / 9], e[i % 9]) != ref_atan2(e[i / 9], e[i % 9])) {
            bad++;
        }
    }
    for (i = 0; i < 1000000; i++, n++) {
        int32_t x = (int32_t)(rnd() >> 32) >> (rnd() % 32);
        int32_t y = (int32_t)(rnd() >> 32) >> (rnd() % 32);
        if (fx_atan2(y, x) != ref_atan2(y, x)) {
            bad++;
        }
    }
    CHECK(bad == 0, "fx_atan2 differs from its loop form in %ld of %ld cases", bad, n);
}

static void test_isqrt(void)
{
    int i, bad = 0;
    uint64_t x;
    for (x = 0; x < 100000; x++) {
        uint64_t r = fx_isqrt64(x);
        /* nearest: (r - 1/2)^2 <= x < (r + 1/2)^2  <=>  r^2 - r < x + 1 ... */
        if (!(r * r - r <= x && x < r * r + r + 1)) bad++;
    }
    for (i = 0; i < 200000; i++) {
        uint64_t r;
        x = rnd() >> (rnd() % 64);
        r = fx_isqrt64(x);
        if (!((r == 0 || r * r - r <= x) && (r >= 4294967295u || x < r * r + r + 1))) bad++;
    }
    CHECK(bad == 0, "isqrt not nearest in %d cases", bad);
    CHECK(fx_isqrt64(UINT64_MAX) == UINT32_MAX, "isqrt(max)");
}

/* fx_isqrt32 (interpolated table, one exact correction) = round(sqrt(x))
 * capped at 65535, i.e. the bit-by-bit method: at both sides of every
 * place the result changes (x = k^2 + k and k^2 + k + 1 for every k), at
 * every square, around every interpolation node (i 2^24 for every shift:
 * where the chord's error is largest, in the middle between two nodes, and
 * at the nodes), at 2^32 - 1, and on 2,000,000 random inputs. */
static void test_isqrt32(void)
{
    long bad = 0, n = 0;
    uint32_t k, d;
    int i;
#define ISQ_REF(x) (isqrt_bitwise(x) > 65535u ? 65535u : isqrt_bitwise(x))
    for (k = 0; k <= 65535u; k++) {
        uint64_t c[4];
        int j;
        c[0] = (uint64_t)k * k;
        c[1] = c[0] + k;
        c[2] = c[1] + 1;
        c[3] = c[0] == 0 ? 0 : c[0] - 1;
        for (j = 0; j < 4; j++) {
            for (d = 0; d < 2; d++, n++) {
                uint64_t x = c[j] + d;
                if (x > UINT32_MAX) {
                    continue;
                }
                if (fx_isqrt32((uint32_t)x) != ISQ_REF(x)) {
                    bad++;
                }
            }
        }
    }
    for (k = 64; k <= 256; k++) {
        int s;
        for (s = 0; s <= 30; s += 2) {
            for (d = 0; d < 512; d++, n += 2) {
                uint64_t node = ((uint64_t)k << 24) >> s, mid = (((uint64_t)k << 24) + ((uint64_t)1 << 23)) >> s;
                uint64_t x = node + d - 256, y = mid + d - 256;
                if (x <= UINT32_MAX && fx_isqrt32((uint32_t)x) != ISQ_REF(x)) {
                    bad++;
                }
                if (y <= UINT32_MAX && fx_isqrt32((uint32_t)y) != ISQ_REF(y)) {
                    bad++;
                }
            }
        }
    }
    for (i = 0; i < 2000000; i++, n++) {
        uint32_t x = (uint32_t)(rnd() >> (rnd() % 33));
        if (fx_isqrt32(x) != ISQ_REF(x)) {
            bad++;
        }
    }
    CHECK(fx_isqrt32(UINT32_MAX) == 65535u && fx_isqrt32(0) == 0 && fx_isqrt32(1) == 1 &&
              fx_isqrt32(2) == 1 && fx_isqrt32(3) == 2,
          "isqrt32 at the ends");
    CHECK(bad == 0, "isqrt32 differs from round(sqrt) in %ld of %ld cases", bad, n);
#undef ISQ_REF
}

static void test_cordic(void)
{
    double max_at = 0, max_sc = 0, max_deg = 0;
    int i;
    for (i = 0; i < 200000; i++) {
        int32_t x = (int32_t)(rnd() >> 32) >> (rnd() % 31);
        int32_t y = (int32_t)(rnd() >> 32) >> (rnd() % 31);
        double e;
        if (x == 0 && y == 0) continue;
        e = fabs(ldexp(fx_atan2(y, x), -29) - atan2((double)y, (double)x));
        if (e > PI) e = fabs(e - 2 * PI);
        if (e > max_at) max_at = e;
    }
    CHECK(fx_atan2(0, 0) == 0, "atan2(0,0)");
    CHECK(fabs(ldexp(fx_atan2(0, -5), -29) - PI) < 1e-8, "atan2(0,-x) = +pi");
    CHECK(fabs(ldexp(fx_atan2(-1, -1000000), -29) + PI) < 1e-6, "atan2(-0,-x) ~ -pi");
    CHECK(fabs(ldexp(fx_atan2(7, 0), -29) - PI / 2) < 1e-8, "atan2(y, 0)");
    for (i = 0; i < 200000; i++) {
        int32_t a = (int32_t)(rnd() >> 32), c, s;
        double ad = ldexp(a, -29);
        fx_sincos(a, &c, &s);
        if (fabs(ldexp(c, -30) - cos(ad)) > max_sc) max_sc = fabs(ldexp(c, -30) - cos(ad));
        if (fabs(ldexp(s, -30) - sin(ad)) > max_sc) max_sc = fabs(ldexp(s, -30) - sin(ad));
    }
    for (i = -180 * 64; i <= 180 * 64; i++) {
        int32_t d = (int32_t)i * 65536; /* 1/64 deg steps in Q9.22 */
        double e = fabs(ldexp(fx_deg_to_ang(d), -29) - ldexp(d, -22) * PI / 180);
        double e2 = fabs(ldexp(fx_ang_to_deg(fx_deg_to_ang(d)), -22) - ldexp(d, -22));
        if (e > max_deg) max_deg = e;
        if (e2 * PI / 180 > max_deg) max_deg = e2 * PI / 180;
    }
    printf("  CORDIC atan2 max error %.2e rad, sin/cos %.2e, deg<->rad %.2e rad\n", max_at,
           max_sc, max_deg);
    CHECK(max_at < 1e-7, "atan2 error %.3g rad", max_at);
    CHECK(max_sc < 2e-8, "sincos error %.3g", max_sc);
    CHECK(max_deg < 1e-8, "deg/rad conversion error %.3g rad", max_deg);
}

int main(void)
{
    test_shifts();
    test_isqrt();
    test_isqrt32();
    test_cordic();
    test_isqrt64_fast();
    test_udiv64();
    test_sat_add();
    test_sat_forms();
    test_atan2_same();
    return th_done("test_fx");
}
