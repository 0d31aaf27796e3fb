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
 * capped at 65535, i.e. the bit-by-bit fx_isqrt64: at both sides of every
 * place the result changes (x = k^2 + k and k^2 + k + 1 for every k), at
 * every square, around every interpolation node (i 2^24 for every shift:
 * where the chord's error is largest, in the middle between two nodes, and
 * at the nodes), at 2^32 - 1, and on 2,000,000 random inputs. */
static void test_isqrt32(void)
{
    long bad = 0, n = 0;
    uint32_t k, d;
    int i;
#define ISQ_REF(x) (fx_isqrt64(x) > 65535u ? 65535u : fx_isqrt64(x))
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
    return th_done("test_fx");
}
