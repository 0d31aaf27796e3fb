/*
 * Integer square root and CORDIC for the model core. No floating point.
 */
#include "fx.h"

/* round(2^20 sqrt(i)) for i = 64..256: sqrt(i 2^24) in Q.8, the nodes of
 * fx_isqrt32's interpolation (neighbours differ by 32,800..65,282 < 2^16). */
const uint32_t fx_sqrt_tab[193] = {
    8388608u, 8453890u, 8518672u, 8582964u, 8646779u, 8710126u, 8773016u, 8835458u,
    8897462u, 8959037u, 9020192u, 9080935u, 9141274u, 9201217u, 9260772u, 9319947u,
    9378749u, 9437184u, 9495260u, 9552982u, 9610358u, 9667393u, 9724094u, 9780466u,
    9836515u, 9892246u, 9947665u, 10002778u, 10057588u, 10112101u, 10166322u, 10220255u,
    10273905u, 10327276u, 10380373u, 10433199u, 10485760u, 10538058u, 10590098u, 10641884u,
    10693419u, 10744707u, 10795751u, 10846554u, 10897121u, 10947455u, 10997558u, 11047434u,
    11097085u, 11146516u, 11195728u, 11244725u, 11293509u, 11342084u, 11390451u, 11438614u,
    11486575u, 11534336u, 11581900u, 11629270u, 11676448u, 11723436u, 11770236u, 11816851u,
    11863283u, 11909534u, 11955606u, 12001501u, 12047221u, 12092768u, 12138145u, 12183352u,
    12228392u, 12273267u, 12317979u, 12362529u, 12406919u, 12451150u, 12495225u, 12539145u,
    12582912u, 12626527u, 12669992u, 12713308u, 12756478u, 12799501u, 12842381u, 12885118u,
    12927713u, 12970169u, 13012486u, 13054666u, 13096710u, 13138620u, 13180396u, 13222040u,
    13263554u, 13304938u, 13346194u, 13387322u, 13428325u, 13469203u, 13509957u, 13550588u,
    13591098u, 13631488u, 13671758u, 13711910u, 13751945u, 13791864u, 13831667u, 13871357u,
    13910933u, 13950396u, 13989749u, 14028991u, 14068123u, 14107147u, 14146064u, 14184873u,
    14223577u, 14262176u, 14300670u, 14339061u, 14377350u, 14415537u, 14453623u, 14491609u,
    14529495u, 14567283u, 14604974u, 14642567u, 14680064u, 14717465u, 14754772u, 14791985u,
    14829104u, 14866131u, 14903065u, 14939908u, 14976661u, 15013324u, 15049897u, 15086382u,
    15122778u, 15159087u, 15195310u, 15231446u, 15267497u, 15303463u, 15339344u, 15375142u,
    15410857u, 15446489u, 15482039u, 15517508u, 15552895u, 15588203u, 15623431u, 15658579u,
    15693649u, 15728640u, 15763554u, 15798390u, 15833150u, 15867834u, 15902442u, 15936975u,
    15971434u, 16005818u, 16040128u, 16074366u, 16108530u, 16142622u, 16176643u, 16210592u,
    16244470u, 16278277u, 16312014u, 16345682u, 16379281u, 16412811u, 16446272u, 16479665u,
    16512991u, 16546250u, 16579442u, 16612568u, 16645628u, 16678622u, 16711551u, 16744416u,
    16777216u,
};

/* floor(16 sqrt(t)) for t = 64..255: the first estimate of fx_isqrt32. */
const uint8_t fx_sqrt_tab8[192] = {
    128, 128, 129, 130, 131, 132, 133, 134, 135, 136, 137, 138, 139, 140, 141, 142,
    143, 144, 144, 145, 146, 147, 148, 149, 150, 150, 151, 152, 153, 154, 155, 155,
    156, 157, 158, 159, 160, 160, 161, 162, 163, 163, 164, 165, 166, 167, 167, 168,
    169, 170, 170, 171, 172, 173, 173, 174, 175, 176, 176, 177, 178, 178, 179, 180,
    181, 181, 182, 183, 183, 184, 185, 185, 186, 187, 187, 188, 189, 189, 190, 191,
    192, 192, 193, 193, 194, 195, 195, 196, 197, 197, 198, 199, 199, 200, 201, 201,
    202, 203, 203, 204, 204, 205, 206, 206, 207, 208, 208, 209, 209, 210, 211, 211,
    212, 212, 213, 214, 214, 215, 215, 216, 217, 217, 218, 218, 219, 219, 220, 221,
    221, 222, 222, 223, 224, 224, 225, 225, 226, 226, 227, 227, 228, 229, 229, 230,
    230, 231, 231, 232, 232, 233, 234, 234, 235, 235, 236, 236, 237, 237, 238, 238,
    239, 240, 240, 241, 241, 242, 242, 243, 243, 244, 244, 245, 245, 246, 246, 247,
    247, 248, 248, 249, 249, 250, 250, 251, 251, 252, 252, 253, 253, 254, 254, 255,
};

/* floor(sqrt(x)) in 32-bit arithmetic: the rounded root, one lower when
 * it rounded up (r^2 > x; r <= 65535, so r^2 does not wrap). */
static uint32_t isqrt32_floor(uint32_t x)
{
    uint32_t r = fx_isqrt32(x);
    return r - (r * r > x);
}

/* round(sqrt(x)) for 64-bit x without a 64-bit division or a bit-by-bit
 * loop. Below 2^32 the 32-bit floor above. Otherwise x is shifted left by
 * an even 2t into n in [2^62, 2^64) and the floor root of n comes from one
 * step of the "Karatsuba" square root (Zimmermann 1999): the 16-bit root s1
 * of n's top 32 bits and its remainder r1 <= 2 s1, then the next 16 root
 * bits q = floor((r1 2^16 + a1) / (2 s1)) (a1 = bits 16..31 of n), done as
 * two 8-bit long-division steps so each UDIV stays within 32 bits
 * (2 s1 < 2^17, partial remainders < 2^25); S = s1 2^16 + q is floor(sqrt n)
 * or one above it. floor(S / 2^t) is then floor(sqrt(x)) or within one of
 * it, and the exact correction by r^2 > x and (r + 1)^2 <= x (one 32 x 32
 * -> 64 multiply each) makes it exact whatever the estimate's error.
 * Rounding as before: up when x - r^2 > r, i.e. sqrt(x) >= r + 1/2.
 * tests/test_fx.c compares it with the bit-by-bit method. */
uint32_t fx_isqrt64(uint64_t x)
{
    uint32_t r;
    uint64_t rem;
    if (x == 0) {
        return 0;
    }
    if ((x >> 32) == 0) {
        r = isqrt32_floor((uint32_t)x);
    } else {
        unsigned s = 0;
        uint64_t n;
        uint32_t nh, s1, r1, d, num, qh, ql, u;
#if FX_GNUC
        s = (unsigned)__builtin_clzll(x) & ~1u;
#else
        while (((x << s) >> 62) == 0) {
            s += 2;
        }
#endif
        n = x << s;
        nh = (uint32_t)(n >> 32);        /* [2^30, 2^32) */
        s1 = isqrt32_floor(nh);          /* [2^15, 2^16) */
        r1 = nh - s1 * s1;               /* <= 2 s1 < 2^17 */
        d = 2 * s1;                      /* [2^16, 2^17) */
        num = (r1 << 8) | (uint32_t)((n >> 24) & 0xFFu);
        qh = num / d;
        u = num - qh * d;
        num = (u << 8) | (uint32_t)((n >> 16) & 0xFFu);
        ql = num / d;
        /* S = s1 2^16 + q, q = 256 qh + ql <= 2^16 + 1: below 2^33 */
        rem = (((uint64_t)s1 << 16) + ((uint64_t)qh << 8) + ql) >> (s / 2);
        r = rem > UINT32_MAX ? UINT32_MAX : (uint32_t)rem;
    }
    while ((uint64_t)r * r > x) {
        r--;
    }
    while (r < UINT32_MAX && (uint64_t)(r + 1) * (r + 1) <= x) {
        r++;
    }
    rem = x - (uint64_t)r * r; /* floor root: 0 <= rem <= 2 r */
    if (rem > r && r < UINT32_MAX) {
        r++;
    }
    return r;
}

uint64_t fx_udiv64(uint64_t n, uint64_t d)
{
    uint32_t dn, d1, d0, nh, n1, n0, q1, q0, rhat, mid;
    uint64_t nn;
    unsigned s;
    if ((d >> 32) != 0 || (n >> 32) >= d) {
        return n / d; /* divisor or quotient beyond 32 bits */
    }
    if ((n >> 32) == 0) {
        return (uint32_t)n / (uint32_t)d;
    }
    /* Normalise: the divisor's top bit set, dn = d1 2^16 + d0; n shifted
     * alike stays below dn 2^32. Each step estimates a 16-bit quotient
     * digit from the top digit d1 and corrects it (at most twice) with d0. */
#if FX_GNUC
    s = (unsigned)__builtin_clz((uint32_t)d);
#else
    for (s = 0; ((uint32_t)d << s) < 0x80000000u; s++) {
    }
#endif
    dn = (uint32_t)d << s;
    d1 = dn >> 16;
    d0 = dn & 0xFFFFu;
    nn = n << s;
    nh = (uint32_t)(nn >> 32); /* < dn */
    n1 = (uint32_t)(nn >> 16) & 0xFFFFu;
    n0 = (uint32_t)nn & 0xFFFFu;
    q1 = nh / d1;
    rhat = nh - q1 * d1;
    while (q1 > 0xFFFFu || q1 * d0 > ((rhat << 16) | n1)) {
        q1--;
        rhat += d1;
        if (rhat > 0xFFFFu) {
            break;
        }
    }
    mid = ((nh << 16) | n1) - q1 * dn; /* the partial remainder, < dn (mod 2^32) */
    q0 = mid / d1;
    rhat = mid - q0 * d1;
    while (q0 > 0xFFFFu || q0 * d0 > ((rhat << 16) | n0)) {
        q0--;
        rhat += d1;
        if (rhat > 0xFFFFu) {
            break;
        }
    }
    return ((uint64_t)q1 << 16) | q0;
}

#define CORDIC_N 30

/* atan(2^-i) in Q3.29, i = 0..29. */
static const int32_t cordic_atan[CORDIC_N] = {
    421657428, 248918915, 131521918, 66762579, 33510843, 16771758,
    8387925,   4194219,   2097141,   1048575,  524288,   262144,
    131072,    65536,     32768,     16384,    8192,     4096,
    2048,      1024,      512,       256,      128,      64,
    32,        16,        8,         4,        2,        1};

/* 1 / prod(sqrt(1 + 2^-2i)), i = 0..29, in Q2.30. */
#define CORDIC_GAIN_INV ((int32_t)652032874)

int32_t fx_atan2(int32_t y, int32_t x)
{
    int64_t xl = x, yl = y;
    int32_t z = 0;
    int32_t xi, yi;
    uint64_t m;
    int sh = 0;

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
#if FX_GNUC
    sh = __builtin_clzll(m) - 35; /* 29 - bit length of m (m > 0) */
#else
    while (m >= ((uint64_t)1 << 29)) {
        m >>= 1;
        sh--;
    }
    while (m < ((uint64_t)1 << 28)) {
        m <<= 1;
        sh++;
    }
#endif
    if (sh >= 0) {
        xi = (int32_t)(xl * ((int64_t)1 << sh));
        yi = (int32_t)(yl * ((int64_t)1 << sh));
    } else {
        xi = (int32_t)fx_asr64(xl, (unsigned)-sh);
        yi = (int32_t)fx_asr64(yl, (unsigned)-sh);
    }
    /* The 30 vectoring steps, unrolled so that each shift is a constant
 * (on ARM the shifted operand of the add itself); the same arithmetic as
 * the loop it replaced: both shifts from the step's inputs, and done when
 * y is exactly 0 (on the axis: no dithering). */
#define CORDIC_VEC(i)                                                         \
    do {                                                                      \
        int32_t dx_ = fx_asr32(yi, (i)), dy_ = fx_asr32(xi, (i));             \
        if (yi > 0) {                                                         \
            xi += dx_;                                                        \
            yi -= dy_;                                                        \
            z += cordic_atan[(i)];                                            \
        } else if (yi < 0) {                                                  \
            xi -= dx_;                                                        \
            yi += dy_;                                                        \
            z -= cordic_atan[(i)];                                            \
        } else {                                                              \
            goto on_axis;                                                     \
        }                                                                     \
    } while (0)
    CORDIC_VEC(0); CORDIC_VEC(1); CORDIC_VEC(2); CORDIC_VEC(3); CORDIC_VEC(4);
    CORDIC_VEC(5); CORDIC_VEC(6); CORDIC_VEC(7); CORDIC_VEC(8); CORDIC_VEC(9);
    CORDIC_VEC(10); CORDIC_VEC(11); CORDIC_VEC(12); CORDIC_VEC(13); CORDIC_VEC(14);
    CORDIC_VEC(15); CORDIC_VEC(16); CORDIC_VEC(17); CORDIC_VEC(18); CORDIC_VEC(19);
    CORDIC_VEC(20); CORDIC_VEC(21); CORDIC_VEC(22); CORDIC_VEC(23); CORDIC_VEC(24);
    CORDIC_VEC(25); CORDIC_VEC(26); CORDIC_VEC(27); CORDIC_VEC(28); CORDIC_VEC(29);
#undef CORDIC_VEC
on_axis:
    /* Map -pi to +pi so that the range is (-pi, pi]. */
    if (z <= -FX_PI_ANG) {
        z = (int32_t)((int64_t)z + 2 * (int64_t)FX_PI_ANG);
    } else if (z > FX_PI_ANG) {
        z = (int32_t)((int64_t)z - 2 * (int64_t)FX_PI_ANG);
    }
    return z;
}

/* |ang| < 0.1 rad: Taylor series to b^6, error below 3e-11 plus a few
 * LSB of rounding; much cheaper than 30 CORDIC steps (the complementary
 * filter's per-step correction angle is always this small). */
#define SMALL_ANG ((int32_t)53687091) /* 0.1 rad in Q3.29 */

static void sincos_small(int32_t ang, int32_t *c, int32_t *s)
{
    int64_t b = (int64_t)ang * 2; /* Q2.30 */
    int64_t b2 = fx_rshr64(b * b, 30), b3 = fx_rshr64(b2 * b, 30);
    int64_t b4 = fx_rshr64(b2 * b2, 30), b5 = fx_rshr64(b4 * b, 30);
    int64_t b6 = fx_rshr64(b4 * b2, 30);
    *s = (int32_t)(b - fx_divr64(b3, 6) + fx_divr64(b5, 120));
    *c = (int32_t)(FX_ONE_UNIT - fx_rshr64(b2, 1) + fx_divr64(b4, 24) - fx_divr64(b6, 720));
}

void fx_sincos(int32_t ang, int32_t *c, int32_t *s)
{
    int64_t a = ang;
    int32_t xi = CORDIC_GAIN_INV, yi = 0, z;
    int neg = 0, i;

    if (ang > -SMALL_ANG && ang < SMALL_ANG) {
        sincos_small(ang, c, s);
        return;
    }

    /* Reduce to [-pi, pi], then to [-pi/2, pi/2] by a half turn. */
    while (a > FX_PI_ANG) {
        a -= 2 * (int64_t)FX_PI_ANG;
    }
    while (a < -FX_PI_ANG) {
        a += 2 * (int64_t)FX_PI_ANG;
    }
    if (a > FX_PI_ANG / 2) {
        a -= FX_PI_ANG;
        neg = 1;
    } else if (a < -(FX_PI_ANG / 2)) {
        a += FX_PI_ANG;
        neg = 1;
    }
    z = (int32_t)a;
    for (i = 0; i < CORDIC_N; i++) {
        int32_t dx = fx_asr32(yi, (unsigned)i);
        int32_t dy = fx_asr32(xi, (unsigned)i);
        if (z >= 0) {
            xi -= dx;
            yi += dy;
            z -= cordic_atan[i];
        } else {
            xi += dx;
            yi -= dy;
            z += cordic_atan[i];
        }
    }
    *c = neg ? -xi : xi;
    *s = neg ? -yi : yi;
}

/* pi/180 * 2^36 and 180/pi * 2^24, rounded. */
#define DEG_TO_ANG_Q36 ((int64_t)1199381129)
#define ANG_TO_DEG_Q24 ((int64_t)961263669)

int32_t fx_deg_to_ang(int32_t deg)
{
    /* Q9.22 * Q.36 = Q.58 -> Q3.29. |deg| < 512 gives |ang| < 8.94 rad,
     * which does not fit Q3.29: callers pass |deg| <= 229 (the documented
     * range of angle inputs); larger values saturate. */
    int64_t r = fx_rshr64((int64_t)deg * DEG_TO_ANG_Q36, 29);
    if (r > INT32_MAX) {
        return INT32_MAX;
    }
    if (r < INT32_MIN) {
        return INT32_MIN;
    }
    return (int32_t)r;
}

int32_t fx_ang_to_deg(int32_t ang)
{
    /* Q3.29 * Q8.24 = Q.53 -> Q9.22 (shift 31); |ang| < 4 rad -> < 230 deg,
     * which always fits. */
    return (int32_t)fx_rshr64((int64_t)ang * ANG_TO_DEG_Q24, 31);
}
