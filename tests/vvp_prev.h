/*
 * The visual-vertical predictor as it was before issue 12's speed work
 * (model/vvp.c and fx_isqrt32 of commit 4bb8bfc, renamed prev_*, static):
 * the straightforward per-pixel pipeline that tests/test_vvp_fast.c
 * compares the current model/vvp.c against, histogram bin by histogram
 * bin. Kept verbatim apart from the names; do not "improve" it.
 */
#ifndef TESTS_VVP_PREV_H
#define TESTS_VVP_PREV_H

#include "../model/vvp.h"

typedef struct {
    vvp_config_t c;
    uint16_t wd, hd;
    int8_t m_shift;
    uint16_t acc[VVP_MAX_W];
    uint16_t ring[3][VVP_MAX_W];
    uint16_t in_rows;
    uint16_t d_rows;
    uint8_t in_frame;
    uint64_t sum[VVP_NB];        /* sum of M per bin */
    uint32_t cnt[VVP_NB];        /* pixels per bin */
    uint64_t m2min, m2max;
    int32_t theta;
    uint32_t frames;
} prev_vvp_t;

/* floor(16 sqrt(t)) for t = 64..255: the first estimate of fx_isqrt32. */
static const uint8_t prev_sqrt_tab[192] = {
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

/* round(sqrt(x)) with 32-bit arithmetic: an 8-bit first estimate from the
 * top bits of x (a table), two integer Newton steps r = (r + x / r) / 2,
 * which never fall below floor(sqrt(x)) and land within a few units of it,
 * then the exact floor by r * r > x, then round to nearest as fx_isqrt64
 * (up when x - r^2 > r). Equal to the bit-by-bit method for every x
 * (tests/test_fx.c checks every rounding threshold and random inputs; the
 * 2^32 inputs were compared once exhaustively, docs/performance.md). */
static uint16_t prev_isqrt32(uint32_t x)
{
    uint32_t r;
    int s;
    if (x == 0) {
        return 0;
    }
#if defined(__GNUC__)
    s = __builtin_clz(x) & ~1; /* even shift: x << s in [2^30, 2^32) */
#else
    for (s = 0; (x << s) < ((uint32_t)1 << 30); s += 2) {
    }
/* 0 if the current predictor v (its histogram, m2 minimum, whether every
 * m2 was the same, and its output a) agrees with the previous one p (b),
 * else which part differs: 1 m2, 2 + j bin j's count or sum, 200 the
 * outputs. Shared by tests/test_vvp_fast.c (host) and
 * tests/qemu/vvp_fast_m4.c (the Cortex-M4 path under QEMU). */
static int prev_vvp_diff(const vvp_t *v, const prev_vvp_t *p, const vvp_result_t *a,
                         const vvp_result_t *b)
{
    int j, i;
    /* (the maximum is gone: a frame whose m2 are all the same has every
     * weight 0, which the outputs below compare) */
    if (v->m2min != p->m2min) {
        return 1;
    }
    for (j = 0; j < VVP_NB; j++) {
        uint64_t h = v->hist[0][j + 1] + v->hist[1][j + 1];
        if ((h >> 40) != p->cnt[j] || (h & (((uint64_t)1 << 40) - 1)) != p->sum[j]) {
            return 2 + j;
        }
    }
    for (i = 0; i < 3; i++) {
        if (a->bin[i] != b->bin[i] || a->weight[i] != b->weight[i]) {
            return 200;
        }
    }
    if (a->theta != b->theta || a->theta_raw != b->theta_raw || a->flags != b->flags ||
        a->frame != b->frame) {
        return 200;
    }
    return 0;
}

#endif
    /* sqrt(x << s) ~ 16 sqrt(t) 2^8, t = top 8 bits; >= 1 */
    r = ((uint32_t)prev_sqrt_tab[((x << s) >> 24) - 64] << 8) >> (s / 2);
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

/* cos and sin of the boundaries 29.5 + j deg, j = 0..121, in Q.44
 * (checked against libm by tests/test_vvp.c). */
static const int64_t vvp_bcos[VVP_NB + 1] = {
    15311459327792LL, 15157940491781LL, 14999804400259LL, 14837099223009LL,
    14669874521606LL, 14498181234314LL, 14322071660571LL, 14141599445058LL,
    13956819561362LL, 13767788295225LL, 13574563227402LL, 13377203216120LL,
    13175768379150LL, 12970320075495LL, 12760920886699LL, 12547634597784LL,
    12330526177818LL, 12109661760130LL, 11885108622160LL, 11656935164971LL,
    11425210892407LL, 11190006389927LL, 10951393303101LL, 10709444315786LL,
    10464233127988LL, 10215834433409LL, 9964323896699LL, 9709778130404LL,
    9452274671629LL, 9191891958423LL, 8928709305883LL, 8662806881994LL,
    8394265683210LL, 8123167509782LL, 7849594940839LL, 7573631309237LL,
    7295360676171LL, 7014867805571LL, 6732238138282LL, 6447557766041LL,
    6160913405244LL, 5872392370543LL, 5582082548238LL, 5290072369514LL,
    4996450783500LL, 4701307230176LL, 4404731613127LL, 4106814272159LL,
    3807645955781LL, 3507317793558LL, 3205921268360LL, 2903548188486LL,
    2600290659708LL, 2296241057204LL, 1991491997431LL, 1686136309903LL,
    1380267008921LL, 1073977265237LL, 767360377674LL, 460509744707LL,
    153518836011LL, -153518836011LL, -460509744707LL, -767360377674LL,
    -1073977265237LL, -1380267008921LL, -1686136309903LL, -1991491997431LL,
    -2296241057204LL, -2600290659708LL, -2903548188486LL, -3205921268360LL,
    -3507317793558LL, -3807645955781LL, -4106814272159LL, -4404731613127LL,
    -4701307230176LL, -4996450783500LL, -5290072369514LL, -5582082548238LL,
    -5872392370543LL, -6160913405244LL, -6447557766041LL, -6732238138282LL,
    -7014867805571LL, -7295360676171LL, -7573631309237LL, -7849594940839LL,
    -8123167509782LL, -8394265683210LL, -8662806881994LL, -8928709305883LL,
    -9191891958423LL, -9452274671629LL, -9709778130404LL, -9964323896699LL,
    -10215834433409LL, -10464233127988LL, -10709444315786LL, -10951393303101LL,
    -11190006389927LL, -11425210892407LL, -11656935164971LL, -11885108622160LL,
    -12109661760130LL, -12330526177818LL, -12547634597784LL, -12760920886699LL,
    -12970320075495LL, -13175768379150LL, -13377203216120LL, -13574563227402LL,
    -13767788295225LL, -13956819561362LL, -14141599445058LL, -14322071660571LL,
    -14498181234314LL, -14669874521606LL, -14837099223009LL, -14999804400259LL,
    -15157940491781LL, -15311459327792LL,
};
static const int64_t vvp_bsin[VVP_NB + 1] = {
    8662806881994LL, 8928709305883LL, 9191891958423LL, 9452274671629LL,
    9709778130404LL, 9964323896699LL, 10215834433409LL, 10464233127988LL,
    10709444315786LL, 10951393303101LL, 11190006389927LL, 11425210892407LL,
    11656935164971LL, 11885108622160LL, 12109661760130LL, 12330526177818LL,
    12547634597784LL, 12760920886699LL, 12970320075495LL, 13175768379150LL,
    13377203216120LL, 13574563227402LL, 13767788295225LL, 13956819561362LL,
    14141599445058LL, 14322071660571LL, 14498181234314LL, 14669874521606LL,
    14837099223009LL, 14999804400259LL, 15157940491781LL, 15311459327792LL,
    15460314144966LL, 15604459600684LL, 15743851786843LL, 15878448243235LL,
    16008207970473LL, 16133091442489LL, 16253060618567LL, 16368078954933LL,
    16478111415888LL, 16583124484479LL, 16683086172708LL, 16777966031276LL,
    16867735158859LL, 16952366210911LL, 17031833407994LL, 17106112543630LL,
    17175180991674LL, 17239017713209LL, 17297603262950LL, 17350919795172LL,
    17398951069142LL, 17441682454068LL, 17479100933558LL, 17511195109580LL,
    17537955205936LL, 17559373071243LL, 17575442181411LL, 17586157641633LL,
    17591516187877LL, 17591516187877LL, 17586157641633LL, 17575442181411LL,
    17559373071243LL, 17537955205936LL, 17511195109580LL, 17479100933558LL,
    17441682454068LL, 17398951069142LL, 17350919795172LL, 17297603262950LL,
    17239017713209LL, 17175180991674LL, 17106112543630LL, 17031833407994LL,
    16952366210911LL, 16867735158859LL, 16777966031276LL, 16683086172708LL,
    16583124484479LL, 16478111415888LL, 16368078954933LL, 16253060618567LL,
    16133091442489LL, 16008207970473LL, 15878448243235LL, 15743851786843LL,
    15604459600684LL, 15460314144966LL, 15311459327792LL, 15157940491781LL,
    14999804400259LL, 14837099223009LL, 14669874521606LL, 14498181234314LL,
    14322071660571LL, 14141599445058LL, 13956819561362LL, 13767788295225LL,
    13574563227402LL, 13377203216120LL, 13175768379150LL, 12970320075495LL,
    12760920886699LL, 12547634597784LL, 12330526177818LL, 12109661760130LL,
    11885108622160LL, 11656935164971LL, 11425210892407LL, 11190006389927LL,
    10951393303101LL, 10709444315786LL, 10464233127988LL, 10215834433409LL,
    9964323896699LL, 9709778130404LL, 9452274671629LL, 9191891958423LL,
    8928709305883LL, 8662806881994LL,
};

/* The same boundaries in Q.14, for a 32-bit first test (see ge()). */
static const int16_t vvp_bcos14[VVP_NB + 1] = {
    14260, 14117, 13970, 13818, 13662, 13502, 13338, 13170, 12998, 12822,
    12642, 12458, 12271, 12080, 11885, 11686, 11484, 11278, 11069, 10856,
    10641, 10422, 10199, 9974, 9746, 9514, 9280, 9043, 8803, 8561,
    8316, 8068, 7818, 7565, 7311, 7053, 6794, 6533, 6270, 6005,
    5738, 5469, 5199, 4927, 4653, 4378, 4102, 3825, 3546, 3266,
    2986, 2704, 2422, 2139, 1855, 1570, 1285, 1000, 715, 429,
    143, -143, -429, -715, -1000, -1285, -1570, -1855, -2139, -2422,
    -2704, -2986, -3266, -3546, -3825, -4102, -4378, -4653, -4927, -5199,
    -5469, -5738, -6005, -6270, -6533, -6794, -7053, -7311, -7565, -7818,
    -8068, -8316, -8561, -8803, -9043, -9280, -9514, -9746, -9974, -10199,
    -10422, -10641, -10856, -11069, -11278, -11484, -11686, -11885, -12080, -12271,
    -12458, -12642, -12822, -12998, -13170, -13338, -13502, -13662, -13818, -13970,
    -14117, -14260,
};
static const int16_t vvp_bsin14[VVP_NB + 1] = {
    8068, 8316, 8561, 8803, 9043, 9280, 9514, 9746, 9974, 10199,
    10422, 10641, 10856, 11069, 11278, 11484, 11686, 11885, 12080, 12271,
    12458, 12642, 12822, 12998, 13170, 13338, 13502, 13662, 13818, 13970,
    14117, 14260, 14399, 14533, 14663, 14788, 14909, 15025, 15137, 15244,
    15346, 15444, 15537, 15626, 15709, 15788, 15862, 15931, 15996, 16055,
    16110, 16159, 16204, 16244, 16279, 16309, 16333, 16353, 16368, 16378,
    16383, 16383, 16378, 16368, 16353, 16333, 16309, 16279, 16244, 16204,
    16159, 16110, 16055, 15996, 15931, 15862, 15788, 15709, 15626, 15537,
    15444, 15346, 15244, 15137, 15025, 14909, 14788, 14663, 14533, 14399,
    14260, 14117, 13970, 13818, 13662, 13502, 13338, 13170, 12998, 12822,
    12642, 12458, 12271, 12080, 11885, 11686, 11484, 11278, 11069, 10856,
    10641, 10422, 10199, 9974, 9746, 9514, 9280, 9043, 8803, 8561,
    8316, 8068,
};

/* Bins by cotangent cell: for a folded gradient inside [b_0, b_NB), with
 * gx > 0, q = floor(256 gr / gx) (-453..452) puts gr / gx = cot(theta) in a
 * cell of width 1/256. The narrowest bin in cot space (the one at 90 deg,
 * 2 tan(0.5 deg) = 0.0175 wide) is over four cells wide, so a cell meets at
 * most two bins: vvp_qbin[q - VVP_Q_MIN], the bin of the cell's left end
 * (256, q), and the one below it. Written by host_sim/scripts/gen_vvp_qbin.py
 * from the Q.44 tables above; checked against atan2 by tests/test_vvp.c. */
#define VVP_Q_MIN (-453)
#define VVP_Q_MAX 452
static const uint8_t vvp_qbin[VVP_Q_MAX - VVP_Q_MIN + 1] = {
    121, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 119,
    119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 118, 118, 118, 118,
    118, 118, 118, 118, 118, 118, 118, 118, 118, 118, 118, 118, 117, 117, 117, 117, 117, 117, 117, 117,
    117, 117, 117, 117, 117, 117, 117, 116, 116, 116, 116, 116, 116, 116, 116, 116, 116, 116, 116, 116,
    116, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 114, 114, 114, 114, 114,
    114, 114, 114, 114, 114, 114, 114, 114, 113, 113, 113, 113, 113, 113, 113, 113, 113, 113, 113, 113,
    112, 112, 112, 112, 112, 112, 112, 112, 112, 112, 112, 112, 111, 111, 111, 111, 111, 111, 111, 111,
    111, 111, 111, 110, 110, 110, 110, 110, 110, 110, 110, 110, 110, 110, 109, 109, 109, 109, 109, 109,
    109, 109, 109, 109, 108, 108, 108, 108, 108, 108, 108, 108, 108, 108, 107, 107, 107, 107, 107, 107,
    107, 107, 107, 107, 106, 106, 106, 106, 106, 106, 106, 106, 106, 105, 105, 105, 105, 105, 105, 105,
    105, 105, 104, 104, 104, 104, 104, 104, 104, 104, 104, 103, 103, 103, 103, 103, 103, 103, 103, 102,
    102, 102, 102, 102, 102, 102, 102, 101, 101, 101, 101, 101, 101, 101, 101, 100, 100, 100, 100, 100,
    100, 100, 99, 99, 99, 99, 99, 99, 99, 99, 98, 98, 98, 98, 98, 98, 98, 97, 97, 97,
    97, 97, 97, 97, 96, 96, 96, 96, 96, 96, 96, 95, 95, 95, 95, 95, 95, 95, 94, 94,
    94, 94, 94, 94, 93, 93, 93, 93, 93, 93, 92, 92, 92, 92, 92, 92, 92, 91, 91, 91,
    91, 91, 91, 90, 90, 90, 90, 90, 90, 89, 89, 89, 89, 89, 89, 88, 88, 88, 88, 88,
    87, 87, 87, 87, 87, 87, 86, 86, 86, 86, 86, 85, 85, 85, 85, 85, 85, 84, 84, 84,
    84, 84, 83, 83, 83, 83, 83, 82, 82, 82, 82, 82, 82, 81, 81, 81, 81, 81, 80, 80,
    80, 80, 80, 79, 79, 79, 79, 79, 78, 78, 78, 78, 78, 77, 77, 77, 77, 77, 76, 76,
    76, 76, 76, 75, 75, 75, 75, 74, 74, 74, 74, 74, 73, 73, 73, 73, 73, 72, 72, 72,
    72, 71, 71, 71, 71, 71, 70, 70, 70, 70, 70, 69, 69, 69, 69, 68, 68, 68, 68, 68,
    67, 67, 67, 67, 66, 66, 66, 66, 66, 65, 65, 65, 65, 64, 64, 64, 64, 64, 63, 63,
    63, 63, 62, 62, 62, 62, 62, 61, 61, 61, 61, 60, 60, 60, 60, 60, 59, 59, 59, 59,
    58, 58, 58, 58, 58, 57, 57, 57, 57, 56, 56, 56, 56, 56, 55, 55, 55, 55, 54, 54,
    54, 54, 54, 53, 53, 53, 53, 52, 52, 52, 52, 52, 51, 51, 51, 51, 50, 50, 50, 50,
    50, 49, 49, 49, 49, 49, 48, 48, 48, 48, 47, 47, 47, 47, 47, 46, 46, 46, 46, 46,
    45, 45, 45, 45, 44, 44, 44, 44, 44, 43, 43, 43, 43, 43, 42, 42, 42, 42, 42, 41,
    41, 41, 41, 41, 40, 40, 40, 40, 40, 39, 39, 39, 39, 39, 38, 38, 38, 38, 38, 38,
    37, 37, 37, 37, 37, 36, 36, 36, 36, 36, 35, 35, 35, 35, 35, 35, 34, 34, 34, 34,
    34, 33, 33, 33, 33, 33, 33, 32, 32, 32, 32, 32, 31, 31, 31, 31, 31, 31, 30, 30,
    30, 30, 30, 30, 29, 29, 29, 29, 29, 29, 28, 28, 28, 28, 28, 28, 28, 27, 27, 27,
    27, 27, 27, 26, 26, 26, 26, 26, 26, 25, 25, 25, 25, 25, 25, 25, 24, 24, 24, 24,
    24, 24, 24, 23, 23, 23, 23, 23, 23, 23, 22, 22, 22, 22, 22, 22, 22, 21, 21, 21,
    21, 21, 21, 21, 21, 20, 20, 20, 20, 20, 20, 20, 19, 19, 19, 19, 19, 19, 19, 19,
    18, 18, 18, 18, 18, 18, 18, 18, 17, 17, 17, 17, 17, 17, 17, 17, 16, 16, 16, 16,
    16, 16, 16, 16, 16, 15, 15, 15, 15, 15, 15, 15, 15, 15, 14, 14, 14, 14, 14, 14,
    14, 14, 14, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 12, 12, 12, 12, 12, 12, 12,
    12, 12, 12, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 10, 10, 10, 10, 10, 10, 10,
    10, 10, 10, 10, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 8, 8, 8, 8, 8,
    8, 8, 8, 8, 8, 8, 8, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 6,
    6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 5, 5, 5, 5, 5, 5, 5, 5,
    5, 5, 5, 5, 5, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4,
    3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 2, 2, 2, 2, 2,
    2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0,
};

/* Even shift s of m2 = gx^2 + gr^2 before the square root, the largest that
 * keeps m2 2^s below 2^32 for the k in use (m2 <= 2 (1020 k^2)^2), so the
 * magnitude M = round(sqrt(m2 2^s)) (Q(s/2)) is a 32-bit square root.
 * s = 10, 6, 4, 2 for k = 1..4; k >= 5 shifts right (s < 0), dropping the
 * lowest bits of m2 (a relative change below 1e-9 of M). */
static int m_shift(int k)
{
    uint64_t m2max = (uint64_t)1020 * (uint64_t)(k * k);
    int s = 0;
    m2max = 2 * m2max * m2max;
    while ((m2max << (s + 2)) < ((uint64_t)1 << 32) && s < 28) {
        s += 2;
    }
    while (s <= 0 && (s == 0 ? m2max : (m2max >> -s)) >= ((uint64_t)1 << 32)) {
        s -= 2;
    }
    return s;
}

static uint32_t mag(const prev_vvp_t *v, uint64_t m2)
{
    uint64_t x = v->m_shift >= 0 ? m2 << v->m_shift : m2 >> -v->m_shift;
    return prev_isqrt32((uint32_t)x);
}


static int prev_vvp_init(prev_vvp_t *v, const vvp_config_t *c)
{
    if (c->k < 1 || c->k > VVP_MAX_K || c->width > VVP_MAX_W ||
        c->height > VVP_MAX_H || c->width / c->k < 3 || c->height / c->k < 3 ||
        (c->border != VVP_BORDER_INTERIOR && c->border != VVP_BORDER_REFLECT101)) {
        return VVP_EPARAM;
    }
    v->c.width = c->width; /* field by field: no memcpy in model/ */
    v->c.height = c->height;
    v->c.k = c->k;
    v->c.border = c->border;
    v->m_shift = (int8_t)m_shift(c->k);
    v->wd = (uint16_t)(c->width / c->k);
    v->hd = (uint16_t)(c->height / c->k);
    v->in_frame = 0;
    v->theta = (int32_t)90 << FX_DEG_FRAC;
    v->frames = 0;
    return VVP_OK;
}

static int prev_vvp_frame_begin(prev_vvp_t *v)
{
    int j;
    for (j = 0; j < VVP_NB; j++) {
        v->sum[j] = 0;
        v->cnt[j] = 0;
    }
    v->m2min = UINT64_MAX;
    v->m2max = 0;
    v->in_rows = 0;
    v->d_rows = 0;
    v->in_frame = 1;
    return VVP_OK;
}

/* theta(gx, gr) >= boundary j, exactly. First in 32 bits with the Q.14
 * table: its rounding moves the test by at most (|gx| + |gr|) / 2 (|gx|,
 * |gr| < 2^16, so nothing overflows); only inside that margin does the
 * exact Q.44 test decide. */
static int ge(int32_t gx, int32_t gr, int j)
{
    int32_t d = gx * (int32_t)vvp_bcos14[j] - gr * (int32_t)vvp_bsin14[j];
    int32_t tol = ((gx < 0 ? -gx : gx) + (gr < 0 ? -gr : gr)) / 2 + 1;
    if (d > tol) {
        return 1;
    }
    if (d < -tol) {
        return 0;
    }
    return (int64_t)gx * vvp_bcos[j] - (int64_t)gr * vvp_bsin[j] >= 0;
}

/* Bin 0..VVP_NB-1 of a folded gradient (gx > 0, or gx = 0 and gr >= 0),
 * or -1 outside [b_0, b_NB) (a zero gradient included): the cell's
 * candidate j or the bin below it, decided by one exact test. The cells at
 * the ends of the table hold the range's own boundaries: cell 452 meets
 * b_0 (candidate 0, below it -1: out), cell -453 meets b_NB (candidate NB:
 * out, below it NB - 1); cells beyond them are out altogether. */
static int bin_of(int32_t gx, int32_t gr)
{
    int32_t n, q;
    int j;
    if (gx == 0) {
        return -1; /* theta = 0 (gr > 0), or no direction */
    }
    n = gr * 256; /* |gr| < 2^16: no overflow */
    q = n >= 0 ? n / gx : -((-n + gx - 1) / gx); /* floor(n / gx) */
    if (q < VVP_Q_MIN || q > VVP_Q_MAX) {
        return -1;
    }
    j = vvp_qbin[q - VVP_Q_MIN];
    if (!ge(gx, gr, j)) {
        j--;
    }
    return j < VVP_NB ? j : -1;
}

static int prev_vvp_bin(int32_t gx, int32_t gr)
{
    int j;
    if (gx < 0 || (gx == 0 && gr < 0)) {
        gx = -gx;
        gr = -gr;
    }
    j = bin_of(gx, gr);
    return j < 0 ? -1 : VVP_BIN_LO + j;
}

static void pixel(prev_vvp_t *v, int32_t gx, int32_t gr)
{
    uint64_t m2;
    int lo;
    if (gx < 0 || (gx == 0 && gr < 0)) { /* fold to [0, 180) */
        gx = -gx;
        gr = -gr;
    }
    m2 = (uint64_t)((int64_t)gx * gx) + (uint64_t)((int64_t)gr * gr);
    if (m2 < v->m2min) {
        v->m2min = m2;
    }
    if (m2 > v->m2max) {
        v->m2max = m2;
    }
    lo = bin_of(gx, gr);
    if (lo < 0) {
        return; /* no direction, or outside [29.5, 150.5) */
    }
    v->sum[lo] += mag(v, m2);
    v->cnt[lo]++;
}

/* Sobel on decimated rows a (above), m (middle), b (below). */
static void grad_row(prev_vvp_t *v, const uint16_t *a, const uint16_t *m,
                     const uint16_t *b)
{
    const int w = v->wd;
    int c, c0 = 1, c1 = w - 2;
    if (v->c.border == VVP_BORDER_REFLECT101) {
        c0 = 0;
        c1 = w - 1;
    }
    for (c = c0; c <= c1; c++) {
        int l = c == 0 ? 1 : c - 1;           /* reflect-101 at the edges */
        int r = c == w - 1 ? w - 2 : c + 1;
        int32_t gx = ((int32_t)a[r] + 2 * (int32_t)m[r] + b[r]) -
                     ((int32_t)a[l] + 2 * (int32_t)m[l] + b[l]);
        int32_t gr = ((int32_t)b[l] + 2 * (int32_t)b[c] + b[r]) -
                     ((int32_t)a[l] + 2 * (int32_t)a[c] + a[r]);
        pixel(v, gx, gr);
    }
}

#define RING(v, r) ((v)->ring[(r) % 3])

static int prev_vvp_row(prev_vvp_t *v, const uint8_t *row)
{
    const int k = v->c.k, w = v->wd;
    int c, i, first;
    if (!v->in_frame || v->in_rows >= v->c.height) {
        return VVP_ESEQ;
    }
    if (v->d_rows < v->hd) { /* rows past k * hd are not used */
        first = v->in_rows % k == 0;
        for (c = 0; c < w; c++) {
            const uint8_t *p = row + c * k;
            uint16_t s = 0;
            for (i = 0; i < k; i++) {
                s = (uint16_t)(s + p[i]);
            }
            v->acc[c] = first ? s : (uint16_t)(v->acc[c] + s);
        }
        if (v->in_rows % k == k - 1) { /* block row complete */
            uint16_t *dst = RING(v, v->d_rows);
            for (c = 0; c < w; c++) {
                dst[c] = v->acc[c];
            }
            v->d_rows++;
            if (v->d_rows >= 3) { /* middle row d_rows - 2 is complete */
                int r = v->d_rows - 2;
                grad_row(v, RING(v, r - 1), RING(v, r), RING(v, r + 1));
            } else if (v->d_rows == 2 && v->c.border == VVP_BORDER_REFLECT101) {
                grad_row(v, RING(v, 1), RING(v, 0), RING(v, 1)); /* row 0 */
            }
        }
    }
    v->in_rows++;
    return VVP_OK;
}

/* The three heaviest bins by normalised magnitude (M - min M)/(max M -
 * min M), summed per bin: the common factor 1/(max - min) cancels in step 7,
 * the offset is sum(M) - n min M, exactly. Returns their total weight (0:
 * no edges). */
static inline uint64_t top3_bins(const prev_vvp_t *v, uint64_t top[3], int idx[3])
{
    uint64_t mmin, w;
    int j, i;
    if (v->m2max <= v->m2min) {
        return 0;
    }
    mmin = mag(v, v->m2min);
    for (j = 0; j < VVP_NB; j++) {
        w = v->sum[j] - (uint64_t)v->cnt[j] * mmin;
        /* three heaviest; equal weights: the smaller angle first
         * (bins are scanned by increasing angle; an equal weight never
         * displaces an earlier bin) */
        for (i = 0; i < 3; i++) {
            if (idx[i] < 0 || w > top[i]) {
                int t;
                for (t = 2; t > i; t--) {
                    top[t] = top[t - 1];
                    idx[t] = idx[t - 1];
                }
                top[i] = w;
                idx[i] = j;
                break;
            }
        }
    }
    return top[0] + top[1] + top[2];
}

/* theta_raw = sum(d w) / sum(w) of the top bins, Q9.22 deg, rounded; fills
 * out's bins and their Q2.30 weights. top[0] > 0 (the heaviest bin). */
static inline int32_t weighted_angle(uint64_t top[3], const int idx[3], vvp_result_t *out)
{
    uint64_t den, num = 0;
    int i;
    /* Reduce the weights below 2^30 by a common shift (ratios kept to
     * 2^-30). */
    while (top[0] >= ((uint64_t)1 << 30)) {
        for (i = 0; i < 3; i++) {
            top[i] >>= 1;
        }
    }
    den = top[0] + top[1] + top[2]; /* > 0: top[0] was > 0 and stays so */
    for (i = 0; i < 3; i++) {
        out->bin[i] = (uint8_t)(VVP_BIN_LO + idx[i]);
        num += (uint64_t)(VVP_BIN_LO + idx[i]) * top[i];
        out->weight[i] = (int32_t)(((top[i] << 30) + den / 2) / den);
    }
    return (int32_t)(((num << FX_DEG_FRAC) + den / 2) / den);
}

/* Two-rate smoothing of theta (Q9.22 deg, both positive): 0.7 raw + 0.3
 * prev within 4 deg of prev, else 0.2 raw + 0.8 prev; round half up. */
static inline int32_t smooth(int32_t prev, int32_t raw)
{
    int32_t d = raw - prev;
    int64_t t;
    if (d < 0) {
        d = -d;
    }
    if (d <= ((int32_t)4 << FX_DEG_FRAC)) {
        t = 7 * (int64_t)raw + 3 * (int64_t)prev;
    } else {
        t = 2 * (int64_t)raw + 8 * (int64_t)prev;
    }
    return (int32_t)((t + 5) / 10);
}

/* Weighted mean of the top-3 bins and the two-rate smoothing. */
static int prev_vvp_frame_end(prev_vvp_t *v, vvp_result_t *out)
{
    uint64_t top[3] = {0, 0, 0};
    int idx[3] = {-1, -1, -1}, i;

    if (!v->in_frame || v->in_rows != v->c.height) {
        v->in_frame = 0;
        return VVP_ESEQ;
    }
    v->in_frame = 0;
    if (v->c.border == VVP_BORDER_REFLECT101) { /* last row, reflected */
        int r = v->hd - 1;
        grad_row(v, RING(v, r - 1), RING(v, r), RING(v, r - 1));
    }
    out->frame = v->frames;
    if (v->frames != UINT32_MAX) {
        v->frames++;
    }
    out->flags = 0;

    if (top3_bins(v, top, idx) == 0) {
        out->flags |= VVP_FLAG_NO_EDGES;
        out->theta = out->theta_raw = v->theta;
        for (i = 0; i < 3; i++) {
            out->bin[i] = 0;
            out->weight[i] = 0;
        }
        return VVP_OK;
    }
    out->theta_raw = weighted_angle(top, idx, out);
    v->theta = smooth(v->theta, out->theta_raw);
    out->theta = v->theta;
    return VVP_OK;
}

static int prev_vvp_frame(prev_vvp_t *v, const uint8_t *img, uint32_t stride, vvp_result_t *out)
{
    uint32_t r;
    int rc = prev_vvp_frame_begin(v);
    for (r = 0; rc == VVP_OK && r < v->c.height; r++) {
        rc = prev_vvp_row(v, img + (uint64_t)r * stride);
    }
    return rc == VVP_OK ? prev_vvp_frame_end(v, out) : rc;
}

/* 0 if the current predictor v (its histogram, m2 minimum, whether every
 * m2 was the same, and its output a) agrees with the previous one p (b),
 * else which part differs: 1 m2, 2 + j bin j's count or sum, 200 the
 * outputs. Shared by tests/test_vvp_fast.c (host) and
 * tests/qemu/vvp_fast_m4.c (the Cortex-M4 path under QEMU). */
static int prev_vvp_diff(const vvp_t *v, const prev_vvp_t *p, const vvp_result_t *a,
                         const vvp_result_t *b)
{
    int j, i;
    /* (the maximum is gone: a frame whose m2 are all the same has every
     * weight 0, which the outputs below compare) */
    if (v->m2min != p->m2min) {
        return 1;
    }
    for (j = 0; j < VVP_NB; j++) {
        uint64_t h = v->hist[0][j + 1] + v->hist[1][j + 1];
        if ((h >> 40) != p->cnt[j] || (h & (((uint64_t)1 << 40) - 1)) != p->sum[j]) {
            return 2 + j;
        }
    }
    for (i = 0; i < 3; i++) {
        if (a->bin[i] != b->bin[i] || a->weight[i] != b->weight[i]) {
            return 200;
        }
    }
    if (a->theta != b->theta || a->theta_raw != b->theta_raw || a->flags != b->flags ||
        a->frame != b->frame) {
        return 200;
    }
    return 0;
}

#endif
