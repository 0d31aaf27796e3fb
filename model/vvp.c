/*
 * Visual-vertical predictor, integer only. See vvp.h and docs/vvp.md.
 *
 * Arithmetic (k <= 8): block sums <= 64 * 255 = 16320 (uint16); Sobel
 * |gx|, |gr| <= 4 * 16320 = 65280, Scharr (VVP_KERNEL_SCHARR, weights 3 10
 * 3) 16 * 16320 = 261120 (g_max()); gx^2 + gr^2 < 2^37 (< 2^32 where
 * gmax <= VVP_G32); magnitude M = round(sqrt((gx^2 + gr^2) 2^s)) in
 * Q(s/2) (< 2^16, m_shift); per-bin sums of M over at most 1920 * 1080 <
 * 2^21 pixels < 2^37, kept with the count in one 64-bit word (HIST_ONE).
 *
 * Two paths with the same results: the plain C one (every target; on the
 * host the row loops vectorise) and, with VVP_DSP (vvp.h), the Cortex-M4's
 * DSP instructions on int16 pairs. tests/test_vvp_fast.c and
 * tests/qemu/test_qemu_vvp_fast.sh compare each with the previous
 * per-pixel code (tests/vvp_prev.h) for the defaults, and the row passes
 * of the kernel and bin options with the per-pixel path (vvp_t.fast = 0);
 * docs/performance.md has the costs.
 *
 * Binning is exact: a folded gradient (gx, gr) (gx > 0, or gx = 0 and
 * gr >= 0) has edge angle theta = atan2(gx, gr) in [0, 180), and
 * theta >= b  <=>  gx cos b - gr sin b >= 0 for a boundary b in (0, 180).
 * Round bins (the default): b = d - 0.5 deg (bins are centred on their
 * integer labels), with cos b, sin b rounded to Q.44; no boundary d - 0.5
 * is a multiple of 45 deg, so no integer gradient lies on one, and
 * host_sim/scripts/gen_vvp_floor.py --check proves that the rounding
 * cannot change the sign of any test for |gx|, |gr| <= 261120 (the
 * smallest non-zero |gx cos b - gr sin b| of such an integer vector, from
 * the continued fraction of cot b, exceeds the rounding's effect): every
 * pixel lands in the bin its exact angle rounds to. Floor bins
 * (VVP_BINS_FLOOR): b = d deg, the same proof for the irrational ones, and
 * 45, 90, 135 deg, where integer gradients do lie, with cos and sin exactly
 * equal in magnitude (or 0): the test is exact there too, and a tie is >=.
 */
#include "vvp.h"

#include "fx.h"

#if VVP_DSP
#include <arm_acle.h>
#endif
#if VVP_SIMD
#include <immintrin.h>
#endif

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

/* Floor bins (VVP_BINS_FLOOR): boundaries b_j = 30 + j deg, j = 0..121, and
 * their cotangent cells q = -462..443; written by
 * host_sim/scripts/gen_vvp_floor.py (which also proves the Q.44 test exact). */
#define VVP_FQ_MIN (-462)
#define VVP_FQ_MAX 443
static const int64_t vvp_fcos[VVP_NB + 1] = {
    15235280022566LL, 15079446625141LL, 14919019882197LL, 14754048661272LL,
    14584583214199LL, 14410675161796LL, 14232377478138LL, 14049744474429LL,
    13862831782450LL, 13671696337618LL, 13476396361640LL, 13276991344782LL,
    13073542027743LL, 12866110383157LL, 12654759596711LL, 12439554047902LL,
    12220559290426LL, 11997842032206LL, 11771470115078LL, 11541512494120LL,
    11308039216651LL, 11071121400893LL, 10830831214309LL, 10587241851615LL,
    10340427512493LL, 10090463378981LL, 9837425592575LL, 9581391231036LL,
    9322438284911LL, 9060645633776LL, 8796093022208LL, 8528861035496LL,
    8259031075092LL, 7986685333816LL, 7711906770817LL, 7434779086310LL,
    7155386696071LL, 6873814705728LL, 6590148884838LL, 6304475640757LL,
    6016881992323LL, 5727455543347LL, 5436284455930LL, 5143457423605LL,
    4849063644324LL, 4553192793282LL, 4255934995607LL, 3957380798905LL,
    3657621145675LL, 3356747345612LL, 3054851047790LL, 2752024212746LL,
    2448359084468LL, 2143948162294LL, 1838884172741LL, 1533260041256LL,
    1227168863909LL, 920703879038LL, 613958438847LL, 307025980967LL,
    0LL, -307025980967LL, -613958438847LL, -920703879038LL,
    -1227168863909LL, -1533260041256LL, -1838884172741LL, -2143948162294LL,
    -2448359084468LL, -2752024212746LL, -3054851047790LL, -3356747345612LL,
    -3657621145675LL, -3957380798905LL, -4255934995607LL, -4553192793282LL,
    -4849063644324LL, -5143457423605LL, -5436284455930LL, -5727455543347LL,
    -6016881992323LL, -6304475640757LL, -6590148884838LL, -6873814705728LL,
    -7155386696071LL, -7434779086310LL, -7711906770817LL, -7986685333816LL,
    -8259031075092LL, -8528861035496LL, -8796093022208LL, -9060645633776LL,
    -9322438284911LL, -9581391231036LL, -9837425592575LL, -10090463378981LL,
    -10340427512493LL, -10587241851615LL, -10830831214309LL, -11071121400893LL,
    -11308039216651LL, -11541512494120LL, -11771470115078LL, -11997842032206LL,
    -12220559290426LL, -12439554047902LL, -12654759596711LL, -12866110383157LL,
    -13073542027743LL, -13276991344782LL, -13476396361640LL, -13671696337618LL,
    -13862831782450LL, -14049744474429LL, -14232377478138LL, -14410675161796LL,
    -14584583214199LL, -14754048661272LL, -14919019882197LL, -15079446625141LL,
    -15235280022566LL, -15386472606109LL,
};
static const int64_t vvp_fsin[VVP_NB + 1] = {
    8796093022208LL, 9060645633776LL, 9322438284911LL, 9581391231036LL,
    9837425592575LL, 10090463378981LL, 10340427512493LL, 10587241851615LL,
    10830831214309LL, 11071121400893LL, 11308039216651LL, 11541512494120LL,
    11771470115078LL, 11997842032206LL, 12220559290426LL, 12439554047902LL,
    12654759596711LL, 12866110383157LL, 13073542027743LL, 13276991344782LL,
    13476396361640LL, 13671696337618LL, 13862831782450LL, 14049744474429LL,
    14232377478138LL, 14410675161796LL, 14584583214199LL, 14754048661272LL,
    14919019882197LL, 15079446625141LL, 15235280022566LL, 15386472606109LL,
    15532978321044LL, 15674752540310LL, 15811752078108LL, 15943935203052LL,
    16071261650880LL, 16193692636723LL, 16311190866918LL, 16423720550364LL,
    16531247409431LL, 16633738690394LL, 16731163173418LL, 16823491182062LL,
    16910694592318LL, 16992746841184LL, 17069622934749LL, 17141299455812LL,
    17207754571008LL, 17268968037467LL, 17324921208974LL, 17375597041650LL,
    17420980099146LL, 17461056557343LL, 17495814208564LL, 17525242465291LL,
    17549332363392LL, 17568076564851LL, 17581469360003LL, 17589506669272LL,
    17592186044416LL, 17589506669272LL, 17581469360003LL, 17568076564851LL,
    17549332363392LL, 17525242465291LL, 17495814208564LL, 17461056557343LL,
    17420980099146LL, 17375597041650LL, 17324921208974LL, 17268968037467LL,
    17207754571008LL, 17141299455812LL, 17069622934749LL, 16992746841184LL,
    16910694592318LL, 16823491182062LL, 16731163173418LL, 16633738690394LL,
    16531247409431LL, 16423720550364LL, 16311190866918LL, 16193692636723LL,
    16071261650880LL, 15943935203052LL, 15811752078108LL, 15674752540310LL,
    15532978321044LL, 15386472606109LL, 15235280022566LL, 15079446625141LL,
    14919019882197LL, 14754048661272LL, 14584583214199LL, 14410675161796LL,
    14232377478138LL, 14049744474429LL, 13862831782450LL, 13671696337618LL,
    13476396361640LL, 13276991344782LL, 13073542027743LL, 12866110383157LL,
    12654759596711LL, 12439554047902LL, 12220559290426LL, 11997842032206LL,
    11771470115078LL, 11541512494120LL, 11308039216651LL, 11071121400893LL,
    10830831214309LL, 10587241851615LL, 10340427512493LL, 10090463378981LL,
    9837425592575LL, 9581391231036LL, 9322438284911LL, 9060645633776LL,
    8796093022208LL, 8528861035496LL,
};
static const int16_t vvp_fcos14[VVP_NB + 1] = {
    14189, 14044, 13894, 13741, 13583, 13421, 13255, 13085, 12911, 12733,
    12551, 12365, 12176, 11982, 11786, 11585, 11381, 11174, 10963, 10749,
    10531, 10311, 10087, 9860, 9630, 9397, 9162, 8923, 8682, 8438,
    8192, 7943, 7692, 7438, 7182, 6924, 6664, 6402, 6138, 5872,
    5604, 5334, 5063, 4790, 4516, 4240, 3964, 3686, 3406, 3126,
    2845, 2563, 2280, 1997, 1713, 1428, 1143, 857, 572, 286,
    0, -286, -572, -857, -1143, -1428, -1713, -1997, -2280, -2563,
    -2845, -3126, -3406, -3686, -3964, -4240, -4516, -4790, -5063, -5334,
    -5604, -5872, -6138, -6402, -6664, -6924, -7182, -7438, -7692, -7943,
    -8192, -8438, -8682, -8923, -9162, -9397, -9630, -9860, -10087, -10311,
    -10531, -10749, -10963, -11174, -11381, -11585, -11786, -11982, -12176, -12365,
    -12551, -12733, -12911, -13085, -13255, -13421, -13583, -13741, -13894, -14044,
    -14189, -14330,
};
static const int16_t vvp_fsin14[VVP_NB + 1] = {
    8192, 8438, 8682, 8923, 9162, 9397, 9630, 9860, 10087, 10311,
    10531, 10749, 10963, 11174, 11381, 11585, 11786, 11982, 12176, 12365,
    12551, 12733, 12911, 13085, 13255, 13421, 13583, 13741, 13894, 14044,
    14189, 14330, 14466, 14598, 14726, 14849, 14968, 15082, 15191, 15296,
    15396, 15491, 15582, 15668, 15749, 15826, 15897, 15964, 16026, 16083,
    16135, 16182, 16225, 16262, 16294, 16322, 16344, 16362, 16374, 16382,
    16384, 16382, 16374, 16362, 16344, 16322, 16294, 16262, 16225, 16182,
    16135, 16083, 16026, 15964, 15897, 15826, 15749, 15668, 15582, 15491,
    15396, 15296, 15191, 15082, 14968, 14849, 14726, 14598, 14466, 14330,
    14189, 14044, 13894, 13741, 13583, 13421, 13255, 13085, 12911, 12733,
    12551, 12365, 12176, 11982, 11786, 11585, 11381, 11174, 10963, 10749,
    10531, 10311, 10087, 9860, 9630, 9397, 9162, 8923, 8682, 8438,
    8192, 7943,
};
#if VVP_DSP
static const uint32_t vvp_fcs14[VVP_NB + 1] = {
    0xE000376Du, 0xDF0A36DCu, 0xDE163646u, 0xDD2535ADu, 0xDC36350Fu, 0xDB4B346Du,
    0xDA6233C7u, 0xD97C331Du, 0xD899326Fu, 0xD7B931BDu, 0xD6DD3107u, 0xD603304Du,
    0xD52D2F90u, 0xD45A2ECEu, 0xD38B2E0Au, 0xD2BF2D41u, 0xD1F62C75u, 0xD1322BA6u,
    0xD0702AD3u, 0xCFB329FDu, 0xCEF92923u, 0xCE432847u, 0xCD912767u, 0xCCE32684u,
    0xCC39259Eu, 0xCB9324B5u, 0xCAF123CAu, 0xCA5322DBu, 0xC9BA21EAu, 0xC92420F6u,
    0xC8932000u, 0xC8061F07u, 0xC77E1E0Cu, 0xC6FA1D0Eu, 0xC67A1C0Eu, 0xC5FF1B0Cu,
    0xC5881A08u, 0xC5161902u, 0xC4A917FAu, 0xC44016F0u, 0xC3DC15E4u, 0xC37D14D6u,
    0xC32213C7u, 0xC2CC12B6u, 0xC27B11A4u, 0xC22E1090u, 0xC1E70F7Cu, 0xC1A40E66u,
    0xC1660D4Eu, 0xC12D0C36u, 0xC0F90B1Du, 0xC0CA0A03u, 0xC09F08E8u, 0xC07A07CDu,
    0xC05A06B1u, 0xC03E0594u, 0xC0280477u, 0xC0160359u, 0xC00A023Cu, 0xC002011Eu,
    0xC0000000u, 0xC002FEE2u, 0xC00AFDC4u, 0xC016FCA7u, 0xC028FB89u, 0xC03EFA6Cu,
    0xC05AF94Fu, 0xC07AF833u, 0xC09FF718u, 0xC0CAF5FDu, 0xC0F9F4E3u, 0xC12DF3CAu,
    0xC166F2B2u, 0xC1A4F19Au, 0xC1E7F084u, 0xC22EEF70u, 0xC27BEE5Cu, 0xC2CCED4Au,
    0xC322EC39u, 0xC37DEB2Au, 0xC3DCEA1Cu, 0xC440E910u, 0xC4A9E806u, 0xC516E6FEu,
    0xC588E5F8u, 0xC5FFE4F4u, 0xC67AE3F2u, 0xC6FAE2F2u, 0xC77EE1F4u, 0xC806E0F9u,
    0xC893E000u, 0xC924DF0Au, 0xC9BADE16u, 0xCA53DD25u, 0xCAF1DC36u, 0xCB93DB4Bu,
    0xCC39DA62u, 0xCCE3D97Cu, 0xCD91D899u, 0xCE43D7B9u, 0xCEF9D6DDu, 0xCFB3D603u,
    0xD070D52Du, 0xD132D45Au, 0xD1F6D38Bu, 0xD2BFD2BFu, 0xD38BD1F6u, 0xD45AD132u,
    0xD52DD070u, 0xD603CFB3u, 0xD6DDCEF9u, 0xD7B9CE43u, 0xD899CD91u, 0xD97CCCE3u,
    0xDA62CC39u, 0xDB4BCB93u, 0xDC36CAF1u, 0xDD25CA53u, 0xDE16C9BAu, 0xDF0AC924u,
    0xE000C893u, 0xE0F9C806u,
};
#endif
static const uint8_t vvp_fqbin[VVP_FQ_MAX - VVP_FQ_MIN + 1] = {
    121, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 120, 119,
    119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 119, 118, 118, 118, 118,
    118, 118, 118, 118, 118, 118, 118, 118, 118, 118, 118, 118, 118, 117, 117, 117, 117, 117, 117, 117,
    117, 117, 117, 117, 117, 117, 117, 117, 116, 116, 116, 116, 116, 116, 116, 116, 116, 116, 116, 116,
    116, 116, 116, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 115, 114, 114, 114,
    114, 114, 114, 114, 114, 114, 114, 114, 114, 114, 113, 113, 113, 113, 113, 113, 113, 113, 113, 113,
    113, 113, 113, 112, 112, 112, 112, 112, 112, 112, 112, 112, 112, 112, 112, 111, 111, 111, 111, 111,
    111, 111, 111, 111, 111, 111, 110, 110, 110, 110, 110, 110, 110, 110, 110, 110, 110, 109, 109, 109,
    109, 109, 109, 109, 109, 109, 109, 109, 108, 108, 108, 108, 108, 108, 108, 108, 108, 108, 107, 107,
    107, 107, 107, 107, 107, 107, 107, 107, 106, 106, 106, 106, 106, 106, 106, 106, 106, 105, 105, 105,
    105, 105, 105, 105, 105, 105, 105, 104, 104, 104, 104, 104, 104, 104, 104, 103, 103, 103, 103, 103,
    103, 103, 103, 103, 102, 102, 102, 102, 102, 102, 102, 102, 101, 101, 101, 101, 101, 101, 101, 101,
    100, 100, 100, 100, 100, 100, 100, 100, 99, 99, 99, 99, 99, 99, 99, 98, 98, 98, 98, 98,
    98, 98, 97, 97, 97, 97, 97, 97, 97, 97, 96, 96, 96, 96, 96, 96, 96, 95, 95, 95,
    95, 95, 95, 94, 94, 94, 94, 94, 94, 94, 93, 93, 93, 93, 93, 93, 92, 92, 92, 92,
    92, 92, 92, 91, 91, 91, 91, 91, 91, 90, 90, 90, 90, 90, 90, 89, 89, 89, 89, 89,
    89, 88, 88, 88, 88, 88, 87, 87, 87, 87, 87, 87, 86, 86, 86, 86, 86, 86, 85, 85,
    85, 85, 85, 84, 84, 84, 84, 84, 84, 83, 83, 83, 83, 83, 82, 82, 82, 82, 82, 81,
    81, 81, 81, 81, 80, 80, 80, 80, 80, 79, 79, 79, 79, 79, 78, 78, 78, 78, 78, 77,
    77, 77, 77, 77, 76, 76, 76, 76, 76, 75, 75, 75, 75, 75, 74, 74, 74, 74, 74, 73,
    73, 73, 73, 72, 72, 72, 72, 72, 71, 71, 71, 71, 71, 70, 70, 70, 70, 69, 69, 69,
    69, 69, 68, 68, 68, 68, 68, 67, 67, 67, 67, 66, 66, 66, 66, 66, 65, 65, 65, 65,
    64, 64, 64, 64, 64, 63, 63, 63, 63, 62, 62, 62, 62, 62, 61, 61, 61, 61, 60, 60,
    60, 60, 60, 59, 59, 59, 59, 58, 58, 58, 58, 57, 57, 57, 57, 57, 56, 56, 56, 56,
    55, 55, 55, 55, 55, 54, 54, 54, 54, 53, 53, 53, 53, 53, 52, 52, 52, 52, 51, 51,
    51, 51, 51, 50, 50, 50, 50, 50, 49, 49, 49, 49, 48, 48, 48, 48, 48, 47, 47, 47,
    47, 47, 46, 46, 46, 46, 45, 45, 45, 45, 45, 44, 44, 44, 44, 44, 43, 43, 43, 43,
    43, 42, 42, 42, 42, 42, 41, 41, 41, 41, 41, 40, 40, 40, 40, 40, 39, 39, 39, 39,
    39, 38, 38, 38, 38, 38, 37, 37, 37, 37, 37, 36, 36, 36, 36, 36, 35, 35, 35, 35,
    35, 35, 34, 34, 34, 34, 34, 33, 33, 33, 33, 33, 33, 32, 32, 32, 32, 32, 32, 31,
    31, 31, 31, 31, 30, 30, 30, 30, 30, 30, 29, 29, 29, 29, 29, 29, 28, 28, 28, 28,
    28, 28, 27, 27, 27, 27, 27, 27, 27, 26, 26, 26, 26, 26, 26, 25, 25, 25, 25, 25,
    25, 25, 24, 24, 24, 24, 24, 24, 23, 23, 23, 23, 23, 23, 23, 22, 22, 22, 22, 22,
    22, 22, 22, 21, 21, 21, 21, 21, 21, 21, 20, 20, 20, 20, 20, 20, 20, 19, 19, 19,
    19, 19, 19, 19, 19, 18, 18, 18, 18, 18, 18, 18, 18, 17, 17, 17, 17, 17, 17, 17,
    17, 16, 16, 16, 16, 16, 16, 16, 16, 16, 15, 15, 15, 15, 15, 15, 15, 15, 15, 14,
    14, 14, 14, 14, 14, 14, 14, 14, 13, 13, 13, 13, 13, 13, 13, 13, 13, 12, 12, 12,
    12, 12, 12, 12, 12, 12, 12, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 10, 10, 10,
    10, 10, 10, 10, 10, 10, 10, 10, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 8,
    8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7,
    7, 7, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 5, 5, 5, 5, 5,
    5, 5, 5, 5, 5, 5, 5, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4,
    4, 4, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 2, 2, 2,
    2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0,
};

/* Even shift s of m2 = gx^2 + gr^2 before the square root, the largest that
 * keeps m2 2^s below 2^32 for the kernel and k in use (m2 <= 2 gmax^2, gmax
 * = g_max() = 1020 k^2 for Sobel), so the magnitude M = round(sqrt(m2 2^s))
 * (Q(s/2)) is a 32-bit square root. Sobel: s = 10, 6, 4, 2 for k = 1..4;
 * k >= 5 shifts right (s < 0), dropping the lowest bits of m2 (a relative
 * change below 1e-9 of M). Scharr (gmax 4 times Sobel's): s = 6, 2, 0, -2
 * for k = 1..4, down to -6 at k = 8. */
static int m_shift(uint32_t gmax)
{
    uint64_t m2max = gmax;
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

/* The square-root argument m2 2^s of a 64-bit m2 (any k). */
static inline uint32_t m_arg64(const vvp_t *v, uint64_t m2)
{
    return (uint32_t)((m2 << v->m_sl) >> v->m_sr);
}

/* The largest |gx|, |gr| of a kernel at decimation k: the block sums are
 * <= 255 k^2 and a kernel's weights on one side sum to 4 (Sobel 1 2 1) or
 * 16 (Scharr 3 10 3). */
static uint32_t g_max(int kernel, int k)
{
    return (kernel == VVP_KERNEL_SCHARR ? 4080u : 1020u) * (uint32_t)(k * k);
}

/* The 32-bit plain row pass needs m2 <= 2 gmax^2 < 2^32, so gx^2 + gr^2
 * and its shifted square-root argument stay in 32 bits: gmax <= VVP_G32
 * (Sobel k <= 6, Scharr k <= 3); the others take the 64-bit per-pixel
 * path. */
#define VVP_G32 46340u
/* The 32-bit first bin test (ge()) needs |gx|, |gr| < 2^16 (Sobel any k,
 * Scharr k <= 4); above, the 64-bit test alone decides (wide). */
#define VVP_G16 65535u
/* The Cortex-M4 row pass works on int16 lanes and gx^2 + gr^2 in one
 * __smuad: gmax <= VVP_DSP_G (Sobel k <= 5). */
#define VVP_DSP_G 32767u

void vvp_config_default(vvp_config_t *c, uint16_t width, uint16_t height)
{
    c->width = width;
    c->height = height;
    c->k = 2;
    c->border = VVP_BORDER_INTERIOR;
    c->kernel = VVP_KERNEL_SOBEL;
    c->bins = VVP_BINS_ROUND;
}

#if VVP_SIMD
static void simd_init(vvp_t *v);
#endif

int vvp_init(vvp_t *v, const vvp_config_t *c)
{
    int s;
    uint32_t gmax;
    if (c->k < 1 || c->k > VVP_MAX_K || c->width > VVP_MAX_W ||
        c->height > VVP_MAX_H || c->width / c->k < 3 || c->height / c->k < 3 ||
        (c->border != VVP_BORDER_INTERIOR && c->border != VVP_BORDER_REFLECT101) ||
        (c->kernel != VVP_KERNEL_SOBEL && c->kernel != VVP_KERNEL_SCHARR) ||
        (c->bins != VVP_BINS_ROUND && c->bins != VVP_BINS_FLOOR)) {
        return VVP_EPARAM;
    }
    v->c.width = c->width; /* field by field: no memcpy in model/ */
    v->c.height = c->height;
    v->c.k = c->k;
    v->c.border = c->border;
    v->c.kernel = c->kernel;
    v->c.bins = c->bins;
    gmax = g_max(c->kernel, c->k);
    s = m_shift(gmax);
    v->m_sl = (uint8_t)(s > 0 ? s : 0);
    v->m_sr = (uint8_t)(s < 0 ? -s : 0);
    v->wide = gmax > VVP_G16;
#if VVP_DSP
    v->fast = c->kernel == VVP_KERNEL_SOBEL ? gmax <= VVP_DSP_G : c->k <= 2;
    v->use_recip = 0;
#else
    v->fast = gmax <= VVP_G32;
#endif
    if (v->fast && (c->kernel != VVP_KERNEL_SOBEL || c->bins != VVP_BINS_ROUND)) {
        v->fast = 2;
    }
#if !VVP_DSP
    v->use_recip = gmax <= VVP_RECIP_MAX;
    if (v->use_recip) {
        uint32_t g;
        v->recip[0] = 0;
        for (g = 1; g <= VVP_RECIP_MAX; g++) {
            v->recip[g] = UINT32_MAX / g;
        }
    }
#endif
    v->wd = (uint16_t)(c->width / c->k);
    v->hd = (uint16_t)(c->height / c->k);
#if VVP_SIMD
    simd_init(v);
#endif
    v->in_frame = 0;
    v->theta = (int32_t)90 << FX_DEG_FRAC;
    v->frames = 0;
    return VVP_OK;
}

int vvp_frame_begin(vvp_t *v)
{
    int j;
    for (j = 0; j < VVP_NB + 2; j++) {
        v->hist[0][j] = 0;
        v->hist[1][j] = 0;
    }
#if VVP_SIMD
    for (j = 0; (v->simd & VVP_SIMD_ROW) && j < VVP_NB + 2; j++) {
        v->hx[0][j] = 0;
        v->hx[1][j] = 0;
    }
#endif
    v->m2min = UINT64_MAX;
    v->in_rows = 0;
    v->d_rows = 0;
    v->in_frame = 1;
    return VVP_OK;
}

/* Functions below that take `bins` (VVP_BINS_*) are called with a
 * constant where speed matters: each rule gets its own inlined code. */
#if defined(__GNUC__)
#define VVP_INLINE static inline __attribute__((__always_inline__))
/* the row passes of the options stay out of grad_row(), whose default
 * pass is inlined there as before the options (the same code and cost) */
#define VVP_NOINLINE static __attribute__((__noinline__))
#else
#define VVP_INLINE static inline
#define VVP_NOINLINE static
#endif

/* The tables of a bin rule: Q.14 boundaries, cotangent cells and their
 * offset (-VVP_Q_MIN, -VVP_FQ_MIN); both rules have 906 cells. */
#define B_COS14(bins) ((bins) ? vvp_fcos14 : vvp_bcos14)
#define B_SIN14(bins) ((bins) ? vvp_fsin14 : vvp_bsin14)
#define B_QBIN(bins) ((bins) ? vvp_fqbin : vvp_qbin)
#define B_QOFF(bins) ((bins) ? -VVP_FQ_MIN : -VVP_Q_MIN)
#define VVP_NCELL 906
#if VVP_Q_MAX - VVP_Q_MIN + 1 != VVP_NCELL || VVP_FQ_MAX - VVP_FQ_MIN + 1 != VVP_NCELL
#error "both bin rules need 906 cotangent cells"
#endif

/* theta(gx, gr) >= boundary j, exactly (gx > 0): the Q.44 test (round
 * bins; ge_exact_floor: floor bins). |gx|, |gr| <= 4080 * 64 (Scharr at
 * k = 8): |gx cos - gr sin| 2^44 <= |g| 2^44 < 2^63, and the tables'
 * rounding cannot change a sign there (host_sim/scripts/gen_vvp_floor.py
 * --check proves it for both rules); on the floor boundaries 45, 90 and
 * 135 deg, cos and sin are exactly equal in magnitude (or 0), so a
 * gradient on them gives 0 and is >=: [45, 46), [90, 91), [135, 136). */
static int ge_exact(int32_t gx, int32_t gr, int j)
{
    return (int64_t)gx * vvp_bcos[j] - (int64_t)gr * vvp_bsin[j] >= 0;
}

static int ge_exact_floor(int32_t gx, int32_t gr, int j)
{
    return (int64_t)gx * vvp_fcos[j] - (int64_t)gr * vvp_fsin[j] >= 0;
}

#define GE_EXACT(bins, gx, gr, j) ((bins) ? ge_exact_floor(gx, gr, j) : ge_exact(gx, gr, j))

/* theta(gx, gr) >= boundary j, exactly (gx > 0). First in 32 bits with the
 * Q.14 table: its rounding (at most 1/2 per coefficient) moves the test by
 * at most (gx + |gr|) / 2 < tol = gx + |gr| (>= 1 for gx > 0; |gx|, |gr| <
 * 2^16, so nothing overflows); only inside that margin does the exact Q.44
 * test decide. */
static inline int ge(int32_t gx, int32_t gr, int j, int bins)
{
    int32_t d = gx * (int32_t)B_COS14(bins)[j] - gr * (int32_t)B_SIN14(bins)[j];
    int32_t tol = gx + (gr < 0 ? -gr : gr);
    /* one rarely taken branch: the answer itself goes either way at random
     * in an image, so it is not a branch */
    if ((uint32_t)(d + tol) <= 2u * (uint32_t)tol) { /* -tol <= d <= tol */
        return GE_EXACT(bins, gx, gr, j);
    }
    return d > tol;
}

/* Cell of a folded gradient (gx > 0, or gx = 0 and gr >= 0): with
 * n = 256 gr + o gx (o = 453 round, 462 floor), the gradient lies in the
 * 906 cells of the cotangent table (round q = -453..452, floor
 * -462..443; q = floor(256 gr / gx) = floor(n / gx) - o) iff
 * 0 <= n < 906 gx: one multiply-compare decides "outside" before any
 * division, and a zero gradient or gx = 0 is outside (906 gx = 0). Returns
 * the table index q + o = floor(n / gx), or -1 outside. |gr|, gx <=
 * 4080 * 64 < 2^18: |n| < 2^28. */
static inline int cell_of(int32_t gx, int32_t gr, int bins)
{
    uint32_t n = (uint32_t)(gr * 256 + B_QOFF(bins) * gx);
    if (n >= (uint32_t)(VVP_NCELL * gx)) {
        return -1;
    }
    return (int)(n / (uint32_t)gx);
}

/* Bin -1..VVP_NB of a folded gradient inside the table's cells: the cell's
 * candidate j or the bin below it, decided by one exact test. The cells at
 * the ends of the table hold the range's own boundaries: the last cell
 * meets b_0 (candidate 0, below it -1: outside), the first b_NB (candidate
 * NB: outside, below it NB - 1); -1 and NB are the histogram's two
 * discarded slots. bin_in_cell_wide: the same without the 32-bit first
 * test, for |gx| or |gr| >= 2^16. */
static inline int bin_in_cell(int32_t gx, int32_t gr, int cell, int bins)
{
    int j = B_QBIN(bins)[cell];
    return j - 1 + ge(gx, gr, j, bins);
}

static inline int bin_in_cell_wide(int32_t gx, int32_t gr, int cell, int bins)
{
    int j = B_QBIN(bins)[cell];
    return j - 1 + GE_EXACT(bins, gx, gr, j);
}

int vvp_bin_rule(int32_t gx, int32_t gr, uint8_t bins)
{
    int j, cell;
    const int32_t gm = (int32_t)g_max(VVP_KERNEL_SCHARR, VVP_MAX_K);
    if (bins > VVP_BINS_FLOOR || gx > gm || gx < -gm || gr > gm || gr < -gm) {
        return -1;
    }
    if (gx < 0 || (gx == 0 && gr < 0)) {
        gx = -gx;
        gr = -gr;
    }
    cell = bins ? cell_of(gx, gr, 1) : cell_of(gx, gr, 0);
    if (cell < 0) {
        return -1; /* no direction, or outside the range of bins 30..150 */
    }
    if (gx > (int32_t)VVP_G16 || gr > (int32_t)VVP_G16 || gr < -(int32_t)VVP_G16) {
        j = bins ? bin_in_cell_wide(gx, gr, cell, 1) : bin_in_cell_wide(gx, gr, cell, 0);
    } else {
        j = bins ? bin_in_cell(gx, gr, cell, 1) : bin_in_cell(gx, gr, cell, 0);
    }
    return j < 0 || j >= VVP_NB ? -1 : VVP_BIN_LO + j;
}

int vvp_bin(int32_t gx, int32_t gr)
{
    int j, cell;
    if (gx < 0 || (gx == 0 && gr < 0)) {
        gx = -gx;
        gr = -gr;
    }
    cell = cell_of(gx, gr, VVP_BINS_ROUND);
    if (cell < 0) {
        return -1; /* no direction, or outside [29.5, 150.5) */
    }
    j = bin_in_cell(gx, gr, cell, VVP_BINS_ROUND);
    return j < 0 || j >= VVP_NB ? -1 : VVP_BIN_LO + j;
}

/* One histogram entry: count in bits 40.., sum of M (< 2^16 each, at most
 * 1920 x 1080 < 2^21 pixels: < 2^37) below. */
#define HIST_ONE ((uint64_t)1 << 40)
#define HIST_M(h) ((h) & (HIST_ONE - 1))
#define HIST_N(h) ((h) >> 40)

/* A folded gradient and its square-root argument x = m2 2^s: bin and
 * magnitude into the histogram if its angle is in the range of bins
 * 30..150 (wide: |gx| or |gr| may be >= 2^16). */
static inline void add_pixel(vvp_t *v, int32_t gx, int32_t gr, uint32_t x, int bins, int wide)
{
    int cell = cell_of(gx, gr, bins);
    if (cell >= 0) {
        int j = wide ? bin_in_cell_wide(gx, gr, cell, bins) : bin_in_cell(gx, gr, cell, bins);
        v->hist[0][j + 1] += HIST_ONE + fx_isqrt32(x);
    }
}

#if !VVP_DSP
/* add_pixel() for a gradient inside the cells (0 <= n < 906 gx), without
 * the division, for gx <= VVP_RECIP_MAX: R = floor((2^32 - 1) / gx) lies
 * in (2^32 / gx - 2, 2^32 / gx], so with n < 906 gx < 2^22,
 * floor(n R / 2^32) is floor(n / gx) or one below it (the error is under
 * 2n / 2^32 < 2^-9), and one multiply-compare fixes it; no unpredictable
 * branch. */
static inline void add_inside_recip(const vvp_t *v, uint64_t *hist, int32_t gx, int32_t gr,
                                    uint32_t x, int bins)
{
    uint32_t n = (uint32_t)(gr * 256 + B_QOFF(bins) * gx), q;
    q = (uint32_t)(((uint64_t)n * v->recip[gx]) >> 32);
    q += (q + 1) * (uint32_t)gx <= n;
    hist[bin_in_cell(gx, gr, (int)q, bins) + 1] += HIST_ONE + fx_isqrt32(x);
}
#endif

/* One pixel, unfolded, any k (the border columns, and the rows the row
 * passes do not serve: vvp_t.fast = 0), for a bin rule and range. */
VVP_INLINE void pixel_t(vvp_t *v, int32_t gx, int32_t gr, int bins, int wide)
{
    uint64_t m2;
    if (gx < 0) { /* fold to [0, 180) (gx = 0 is outside either way) */
        gx = -gx;
        gr = -gr;
    }
    m2 = (uint64_t)((int64_t)gx * gx) + (uint64_t)((int64_t)gr * gr);
    if (m2 < v->m2min) {
        v->m2min = m2;
    }
    add_pixel(v, gx, gr, m_arg64(v, m2), bins, wide);
}

/* One pixel of the defaults, Sobel and round bins (the border columns and
 * k >= 7 on the plain path, k >= 6 on the Cortex-M4): the code it was
 * before the options, out of line, so that the default's per-pixel path
 * compiles as it did (pixel_t() serves the options). */
static void pixel(vvp_t *v, int32_t gx, int32_t gr)
{
    uint64_t m2;
    if (gx < 0) { /* fold to [0, 180) (gx = 0 is outside either way) */
        gx = -gx;
        gr = -gr;
    }
    m2 = (uint64_t)((int64_t)gx * gx) + (uint64_t)((int64_t)gr * gr);
    if (m2 < v->m2min) {
        v->m2min = m2;
    }
    add_pixel(v, gx, gr, m_arg64(v, m2), VVP_BINS_ROUND, 0);
}

/* pixel_t() for v's configuration (the border columns of the options). */
static void pixel_opt(vvp_t *v, int32_t gx, int32_t gr)
{
    if (v->wide) {
        if (v->c.bins) {
            pixel_t(v, gx, gr, 1, 1);
        } else {
            pixel_t(v, gx, gr, 0, 1);
        }
    } else if (v->c.bins) {
        pixel_t(v, gx, gr, 1, 0);
    } else {
        pixel_t(v, gx, gr, 0, 0);
    }
}

/* a border column's pixel */
static void pixel_border(vvp_t *v, int32_t gx, int32_t gr)
{
    if (v->c.kernel == VVP_KERNEL_SOBEL && v->c.bins == VVP_BINS_ROUND) {
        pixel(v, gx, gr);
    } else {
        pixel_opt(v, gx, gr);
    }
}

/* Sobel of column c of decimated rows a (above), m (middle), b (below)
 * with neighbour columns l and r. */
#define SOBEL_GX(a, m, b, l, r) \
    (((int32_t)(a)[r] + 2 * (int32_t)(m)[r] + (b)[r]) - ((int32_t)(a)[l] + 2 * (int32_t)(m)[l] + (b)[l]))
#define SOBEL_GR(a, b, l, c, r) \
    (((int32_t)(b)[l] + 2 * (int32_t)(b)[c] + (b)[r]) - ((int32_t)(a)[l] + 2 * (int32_t)(a)[c] + (a)[r]))
/* Scharr (VVP_KERNEL_SCHARR): smoothing weights 3, 10, 3 */
#define SCHARR_GX(a, m, b, l, r) \
    ((3 * ((int32_t)(a)[r] + (b)[r]) + 10 * (int32_t)(m)[r]) - (3 * ((int32_t)(a)[l] + (b)[l]) + 10 * (int32_t)(m)[l]))
#define SCHARR_GR(a, b, l, c, r) \
    ((3 * ((int32_t)(b)[l] + (b)[r]) + 10 * (int32_t)(b)[c]) - (3 * ((int32_t)(a)[l] + (a)[r]) + 10 * (int32_t)(a)[c]))
/* the kernel's (a constant where speed matters) */
#define K_GX(kernel, a, m, b, l, r) ((kernel) ? SCHARR_GX(a, m, b, l, r) : SOBEL_GX(a, m, b, l, r))
#define K_GR(kernel, a, b, l, c, r) ((kernel) ? SCHARR_GR(a, b, l, c, r) : SOBEL_GR(a, b, l, c, r))

#if VVP_DSP
/* The Cortex-M4 path: the rows as pairs of 16-bit values, two columns per
 * DSP instruction. With Sobel at k <= 5 (gmax <= VVP_DSP_G) the block sums
 * (<= 255 k^2), the vertical sums a + 2m + b and the gradients (<= 1020
 * k^2 = 25500) fit int16 lanes, and gx^2 + gr^2 (<= 2 x 25500^2 < 2^31)
 * one __smuad. Scharr at k <= 2 (gradients <= 16320) in the same lanes,
 * with its own sums (DSP_VS, below); Scharr at k >= 3 takes the per-pixel
 * path (vvp_init: fast = 0). */

/* 32-bit words of 16-bit pairs read from the uint16_t rows (which start
 * 4-byte aligned, vvp.h), and of 4 bytes from an input row (any
 * alignment: the M4 loads unaligned words) */
typedef uint32_t __attribute__((__may_alias__)) vvp_w32;
typedef uint32_t __attribute__((__may_alias__, __aligned__(1))) vvp_w32u;

/* (c14, -s14) of each boundary, packed for __smuad: (gx, gr) . (c, -s) is
 * the Q.14 test of ge(); the same numbers as vvp_bcos14 and vvp_bsin14. */
static const uint32_t vvp_cs14[VVP_NB + 1] = {
    0xE07C37B4u, 0xDF843725u, 0xDE8F3692u, 0xDD9D35FAu, 0xDCAD355Eu, 0xDBC034BEu,
    0xDAD6341Au, 0xD9EE3372u, 0xD90A32C6u, 0xD8293216u, 0xD74A3162u, 0xD66F30AAu,
    0xD5982FEFu, 0xD4C32F30u, 0xD3F22E6Du, 0xD3242DA6u, 0xD25A2CDCu, 0xD1932C0Eu,
    0xD0D02B3Du, 0xD0112A68u, 0xCF562991u, 0xCE9E28B6u, 0xCDEA27D7u, 0xCD3A26F6u,
    0xCC8E2612u, 0xCBE6252Au, 0xCB422440u, 0xCAA22353u, 0xCA062263u, 0xC96E2171u,
    0xC8DB207Cu, 0xC84C1F84u, 0xC7C11E8Au, 0xC73B1D8Du, 0xC6B91C8Fu, 0xC63C1B8Du,
    0xC5C31A8Au, 0xC54F1985u, 0xC4DF187Eu, 0xC4741775u, 0xC40E166Au, 0xC3AC155Du,
    0xC34F144Fu, 0xC2F6133Fu, 0xC2A3122Du, 0xC254111Au, 0xC20A1006u, 0xC1C50EF1u,
    0xC1840DDAu, 0xC1490CC2u, 0xC1120BAAu, 0xC0E10A90u, 0xC0B40976u, 0xC08C085Bu,
    0xC069073Fu, 0xC04B0622u, 0xC0330505u, 0xC01F03E8u, 0xC01002CBu, 0xC00601ADu,
    0xC001008Fu, 0xC001FF71u, 0xC006FE53u, 0xC010FD35u, 0xC01FFC18u, 0xC033FAFBu,
    0xC04BF9DEu, 0xC069F8C1u, 0xC08CF7A5u, 0xC0B4F68Au, 0xC0E1F570u, 0xC112F456u,
    0xC149F33Eu, 0xC184F226u, 0xC1C5F10Fu, 0xC20AEFFAu, 0xC254EEE6u, 0xC2A3EDD3u,
    0xC2F6ECC1u, 0xC34FEBB1u, 0xC3ACEAA3u, 0xC40EE996u, 0xC474E88Bu, 0xC4DFE782u,
    0xC54FE67Bu, 0xC5C3E576u, 0xC63CE473u, 0xC6B9E371u, 0xC73BE273u, 0xC7C1E176u,
    0xC84CE07Cu, 0xC8DBDF84u, 0xC96EDE8Fu, 0xCA06DD9Du, 0xCAA2DCADu, 0xCB42DBC0u,
    0xCBE6DAD6u, 0xCC8ED9EEu, 0xCD3AD90Au, 0xCDEAD829u, 0xCE9ED74Au, 0xCF56D66Fu,
    0xD011D598u, 0xD0D0D4C3u, 0xD193D3F2u, 0xD25AD324u, 0xD324D25Au, 0xD3F2D193u,
    0xD4C3D0D0u, 0xD598D011u, 0xD66FCF56u, 0xD74ACE9Eu, 0xD829CDEAu, 0xD90ACD3Au,
    0xD9EECC8Eu, 0xDAD6CBE6u, 0xDBC0CB42u, 0xDCADCAA2u, 0xDD9DCA06u, 0xDE8FC96Eu,
    0xDF84C8DBu, 0xE07CC84Cu,
};

#define B_CS14(bins) ((bins) ? vvp_fcs14 : vvp_cs14)

/* One gradient packed as (gx, gr) int16 lanes, not folded; mn: the
 * row's m2 minimum; sl: v->m_sl (v->m_sr is 0 at k <= 5);
 * bins: the bin rule (a constant). */
#define DSP_PIXEL(v, g0, mn, sl, bins)                                                \
    do {                                                                          \
        int32_t g_ = (g0);                                                        \
        uint32_t m2_ = (uint32_t)__smuad(g_, g_), n_;                             \
        int32_t gx_, gr_;                                                         \
        mn = m2_ < mn ? m2_ : mn;                                                 \
        if ((int16_t)g_ < 0) { /* fold: both lanes negated */                     \
            g_ = __ssub16(0, g_);                                                 \
        }                                                                         \
        gx_ = (int16_t)g_;                                                        \
        gr_ = g_ >> 16; /* arithmetic (GCC): the high lane */                    \
        n_ = (uint32_t)(__smlabb(g_, B_QOFF(bins), 0) + gr_ * 256);               \
        if (n_ < (uint32_t)(VVP_NCELL * gx_)) { /* inside: cell_of() */         \
            int j_ = B_QBIN(bins)[n_ / (uint32_t)gx_];                            \
            int32_t d_ = __smuad(g_, (int32_t)B_CS14(bins)[j_]);                  \
            int32_t tol_ = gx_ + (gr_ < 0 ? -gr_ : gr_);                          \
            j_ += __builtin_expect((uint32_t)(d_ + tol_) <= 2u * (uint32_t)tol_, 0) \
                      ? GE_EXACT(bins, gx_, gr_, j_) : d_ > tol_; /* (rarely exact) */ \
            (v)->hist[0][j_] += HIST_ONE + fx_isqrt32(m2_ << (sl));     \
        }                                                                         \
    } while (0)

/* The kernel's sums on packed pairs (kernel a constant). Sobel: vs = a +
 * 2m + b per lane, vd = b - a (int16 lanes), gr = vd(c-1) + 2 vd(c) +
 * vd(c+1). Scharr at k <= 2 (block sums <= 1020): vs = 3 (a + b) + 10 m
 * <= 16320 and vd = b - a + off (off = 255 k^2, so 0 <= vd <= 2040) as
 * plain 32-bit arithmetic on the packed word: every lane of every
 * intermediate stays in 0..65535, so no carry or borrow crosses lanes (t 3
 * = t + 2t, m 10 = 2 (m + 4m): shifts of a lane below 2^15); gr's sum 3
 * (vd(c-1) + vd(c+1)) + 10 vd(c) <= 32640 likewise, less 16 off per lane
 * (__ssub16): |gr| <= 16320 in an int16 lane, as gx = vs(c+1) - vs(c-1). */
#define DSP_T3(t) ((t) + ((t) << 1))
#define DSP_T10(t) ((((t) + ((t) << 2))) << 1)
#define DSP_VS(kernel, A, M, B) \
    ((kernel) ? DSP_T3((A) + (B)) + DSP_T10(M) : __uadd16(__uadd16(A, B), __uadd16(M, M)))
#define DSP_VD(kernel, A, B, off) \
    ((kernel) ? (B) + (off) - (A) : (uint32_t)__ssub16((int32_t)(B), (int32_t)(A)))
#define DSP_GR(kernel, xdp, xd, vd, off16)                                              \
    ((kernel) ? __ssub16((int32_t)(DSP_T3((xdp) + (xd)) + DSP_T10(vd)), (int32_t)(off16)) \
              : __sadd16(__sadd16((int32_t)(xdp), (int32_t)(xd)), __sadd16((int32_t)(vd), (int32_t)(vd))))
/* one lane of vd as a signed difference, and gr of one column from three */
#define DSP_LO(kernel, vd, off) \
    ((kernel) ? (int32_t)((vd) & 0xFFFFu) - (int32_t)((off) & 0xFFFFu) : (int32_t)(int16_t)(vd))
#define DSP_HI(kernel, vd, off) \
    ((kernel) ? (int32_t)((vd) >> 16) - (int32_t)((off) & 0xFFFFu) : (int32_t)(int16_t)((vd) >> 16))
#define DSP_GR1(kernel, l, c, r) ((kernel) ? 3 * ((l) + (r)) + 10 * (c) : (l) + 2 * (c) + (r))

/* Interior columns 1..w-2, Sobel at k <= 5 or Scharr at k <= 2, in two
 * passes (one loop would
 * need more registers than the M4 has). First the gradients, packed
 * (gx, gr) into v->g: pair p holds columns 2p, 2p+1; vs = a + 2m + b and
 * vd = b - a per pair, then for the columns 2p, 2p+1 gx = vs(c+1) - vs(c-1)
 * from the pairs shifted by one column, and gr = vd(c-1) + 2 vd(c) +
 * vd(c+1). Reads the pair holding column w (inside the VVP_MAX_W row,
 * VVP_MAX_W even) but uses no column >= w. Then each pixel. */
VVP_INLINE void grad_interior_dsp_t(vvp_t *v, const uint16_t *a16, const uint16_t *m16,
                                    const uint16_t *b16, int kernel, int bins)
{
    const vvp_w32 *a = (const vvp_w32 *)a16, *m = (const vvp_w32 *)m16, *b = (const vvp_w32 *)b16;
    const int w = v->wd;
    const unsigned sl = v->m_sl;
    uint32_t *g = v->g;
    uint32_t mn = UINT32_MAX;
    uint32_t vs, vd, vsn, vdn, x, xd, xp, xdp, A, M, B;
    int32_t gx, gr;
    int p, c;
    /* Scharr: the offset that keeps vd's lanes >= 0 (255 k^2), and 16 times
     * it, which the kernel's 3 + 10 + 3 weights add to gr's lanes */
    const uint32_t off = kernel ? 0x00010001u * (255u * v->c.k * v->c.k) : 0u, off16 = off << 4;
    (void)off16;
    /* pairs 0 and 1 */
    A = a[0]; M = m[0]; B = b[0];
    vs = DSP_VS(kernel, A, M, B);
    vd = DSP_VD(kernel, A, B, off);
    A = a[1]; M = m[1]; B = b[1];
    vsn = DSP_VS(kernel, A, M, B);
    vdn = DSP_VD(kernel, A, B, off);
    x = (vs >> 16) | (vsn << 16);  /* vs(1), vs(2) */
    xd = (vd >> 16) | (vdn << 16); /* vd(1), vd(2) */
    /* column 1: gx = vs(2) - vs(0), gr = vd(0) + 2 vd(1) + vd(2) */
    gx = (int32_t)(x >> 16) - (int32_t)(vs & 0xFFFFu);
    gr = DSP_GR1(kernel, DSP_LO(kernel, vd, off), DSP_HI(kernel, vd, off), DSP_LO(kernel, vdn, off));
    g[1] = ((uint32_t)gx & 0xFFFFu) | ((uint32_t)gr << 16);
    /* columns 2p and 2p+1 from pairs p-1 (xp, xdp: shifted), p (vs, vd)
     * and p+1 (loaded into vsn, vdn); x, xd: the shifted pair p */
#define DSP_PAIR(xp, xdp, vs, vd, vsn, vdn, x, xd)                                            \
    do {                                                                                      \
        int32_t GX, GR;                                                                       \
        A = a[p + 1]; M = m[p + 1]; B = b[p + 1];                                             \
        vsn = DSP_VS(kernel, A, M, B);                                                        \
        vdn = DSP_VD(kernel, A, B, off);                                                      \
        x = (vs >> 16) | (vsn << 16);                                                         \
        xd = (vd >> 16) | (vdn << 16);                                                        \
        GX = __ssub16((int32_t)x, (int32_t)xp);                                               \
        GR = DSP_GR(kernel, xdp, xd, vd, off16);                                              \
        g[2 * p] = ((uint32_t)GX & 0xFFFFu) | ((uint32_t)GR << 16);                          \
        g[2 * p + 1] = ((uint32_t)GX >> 16) | ((uint32_t)GR & 0xFFFF0000u);                  \
    } while (0)
    /* two pairs an iteration, the roles of the variables swapped instead
     * of copied */
    for (p = 1; 2 * p + 3 <= w - 2; p++) {
        DSP_PAIR(x, xd, vsn, vdn, vs, vd, xp, xdp);
        p++;
        DSP_PAIR(xp, xdp, vs, vd, vsn, vdn, x, xd);
    }
    if (2 * p + 1 <= w - 2) { /* one pair left */
        DSP_PAIR(x, xd, vsn, vdn, vs, vd, xp, xdp);
        p++;
        x = xp;
        xd = xdp;
        vsn = vs;
        vdn = vd;
    }
#undef DSP_PAIR
    if (2 * p <= w - 2) { /* the last column, even: pairs p-1, p */
        xp = x;
        xdp = xd;
        vs = vsn;
        vd = vdn;
        gx = (int32_t)(vs >> 16) - (int32_t)(xp & 0xFFFFu);    /* vs(2p+1) - vs(2p-1) */
        gr = DSP_GR1(kernel, DSP_LO(kernel, xdp, off), DSP_LO(kernel, vd, off),
                     DSP_HI(kernel, vd, off)); /* vd(2p-1), vd(2p), vd(2p+1) */
        g[2 * p] = ((uint32_t)gx & 0xFFFFu) | ((uint32_t)gr << 16);
    }
    for (c = 1; c <= w - 2; c++) {
        DSP_PIXEL(v, (int32_t)g[c], mn, sl, bins);
    }
    if (mn < v->m2min) {
        v->m2min = mn;
    }
}

/* grad_interior_dsp_t() for each bin rule */
static void grad_interior_dsp(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b)
{
    grad_interior_dsp_t(v, a, m, b, VVP_KERNEL_SOBEL, VVP_BINS_ROUND);
}

/* the other combinations, outside grad_row() */
VVP_NOINLINE void grad_interior_dsp_opt(vvp_t *v, const uint16_t *a, const uint16_t *m,
                                        const uint16_t *b)
{
    if (v->c.kernel == VVP_KERNEL_SOBEL) {
        grad_interior_dsp_t(v, a, m, b, VVP_KERNEL_SOBEL, VVP_BINS_FLOOR);
    } else if (v->c.bins == VVP_BINS_ROUND) {
        grad_interior_dsp_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_ROUND);
    } else {
        grad_interior_dsp_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_FLOOR);
    }
}
#else
#if VVP_SIMD
/* The AVX2 form of grad_interior32_t() (vvp_t.simd & VVP_SIMD_ROW:
 * use_recip, the CPU has AVX2, wd >= 18), the same bits by the same
 * arithmetic, 8 or 16 lanes at a time; compiled for AVX2 alone (the target
 * attribute), the rest of the file stays baseline x86-64. At use_recip
 * (gmax <= 4080) the block sums, the kernel's sums and gx, gr fit int16
 * lanes, and _mm256_madd_epi16 on (gx, gr) pairs gives gx^2 + gr^2,
 * n = o gx + 256 gr, n - 906 gx and the Q.14 boundary test
 * gx cos14 - gr sin14 in 32 bits, as the scalar code computes them. Three
 * passes over a row:
 * (A) 16 columns at a time: gradients, folding, m2 and its minimum, the
 *     inside test 0 <= n < 906 gx (the sign bits of n and n - 906 gx); the
 *     inside lanes packed to the front (a permutation per 8-bit mask,
 *     vvp_t.perm) and stored as (gx, gr) pairs (v->gx), 8 dummy entries
 *     after them;
 * (B) 8 listed pixels at a time: m2 again (one madd) and its square-root
 *     argument; the cell q = floor(n R / 2^32) (R = v->recip[gx],
 *     gathered; 32 x 32 -> 64 products) and its multiply-compare
 *     correction as add_inside_recip(); the boundary of the cell's
 *     candidate j (vvp_t.cell_cs, gathered); ge()'s Q.14 test with
 *     tolerance gx + |gr| (lanes inside it: the exact Q.44 test in scalar,
 *     rare); fx_isqrt32() lane by lane (isqrt8); q << 17 | ge << 16 | M
 *     stored as one word (v->gr);
 * (C) the histogram adds, scalar: the slot j + ge from a byte per cell and
 *     answer (vvp_t.qslot), four histograms in turn (hist[0..1], hx[0..1]).
 *     The order of the adds differs from the plain path's; their sums do
 *     not. tests/test_vvp_fast.c compares both paths.
 * (Measured and not kept, docs/performance.md: the candidate bin gathered
 * in (B); the histogram adds inside the loop of (B); two groups an
 * iteration; the reciprocal gathered a group ahead or loaded in scalar;
 * 32-bit products for q; the square root in a loop of its own.) */
#define VVP_AVX2_FN static __attribute__((__noinline__, __target__("avx2,popcnt")))
#define VVP_AVX2_INLINE static inline __attribute__((__always_inline__, __target__("avx2,popcnt")))

/* fx_isqrt32() (the interpolated-table form) of 8 lanes x > 0 */
VVP_AVX2_INLINE __m256i isqrt8(__m256i x)
{
    const __m256i z = _mm256_setzero_si256(), msb = _mm256_set1_epi32(INT32_MIN);
    __m256i y = x, s, sh, i, t0, t1, f, e, r, rr;
    /* the even shift of fx_even_shift32() in four halving steps */
    s = _mm256_and_si256(_mm256_cmpeq_epi32(_mm256_srli_epi32(y, 16), z), _mm256_set1_epi32(16));
    y = _mm256_sllv_epi32(y, s);
    sh = _mm256_and_si256(_mm256_cmpeq_epi32(_mm256_srli_epi32(y, 24), z), _mm256_set1_epi32(8));
    y = _mm256_sllv_epi32(y, sh);
    s = _mm256_add_epi32(s, sh);
    sh = _mm256_and_si256(_mm256_cmpeq_epi32(_mm256_srli_epi32(y, 28), z), _mm256_set1_epi32(4));
    y = _mm256_sllv_epi32(y, sh);
    s = _mm256_add_epi32(s, sh);
    sh = _mm256_and_si256(_mm256_cmpeq_epi32(_mm256_srli_epi32(y, 30), z), _mm256_set1_epi32(2));
    y = _mm256_sllv_epi32(y, sh);
    s = _mm256_add_epi32(s, sh);
    i = _mm256_sub_epi32(_mm256_srli_epi32(y, 24), _mm256_set1_epi32(64));
    /* the nodes i and i + 1 of each lane as one 64-bit gather element,
     * four lanes a gather, then split into t0 (nodes i) and t1 (i + 1) */
    {
        const __m256i ev = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
        __m256i p0 = _mm256_i32gather_epi64((const long long *)fx_sqrt_tab, _mm256_castsi256_si128(i), 4);
        __m256i p1 = _mm256_i32gather_epi64((const long long *)fx_sqrt_tab, _mm256_extracti128_si256(i, 1), 4);
        p0 = _mm256_permutevar8x32_epi32(p0, ev);
        p1 = _mm256_permutevar8x32_epi32(p1, ev);
        t0 = _mm256_permute2x128_si256(p0, p1, 0x20);
        t1 = _mm256_permute2x128_si256(p0, p1, 0x31);
    }
    f = _mm256_and_si256(_mm256_srli_epi32(y, 8), _mm256_set1_epi32(0xFFFF));
    e = _mm256_add_epi32(_mm256_add_epi32(t0, _mm256_set1_epi32(69)),
                         _mm256_srli_epi32(_mm256_mullo_epi32(_mm256_sub_epi32(t1, t0), f), 16));
    r = _mm256_srlv_epi32(e, _mm256_add_epi32(_mm256_srli_epi32(s, 1), _mm256_set1_epi32(8)));
    r = _mm256_min_epu32(r, _mm256_set1_epi32(65535));
    /* r -= r * r > x (unsigned) */
    rr = _mm256_mullo_epi32(r, r);
    r = _mm256_add_epi32(r, _mm256_cmpgt_epi32(_mm256_xor_si256(rr, msb), _mm256_xor_si256(x, msb)));
    /* r += (x - r * r > r) & (r < 65535); x - r * r <= 2 r < 2^17 */
    rr = _mm256_sub_epi32(x, _mm256_mullo_epi32(r, r));
    return _mm256_sub_epi32(r, _mm256_and_si256(_mm256_cmpgt_epi32(rr, r),
                                                _mm256_cmpgt_epi32(_mm256_set1_epi32(65535), r)));
}

/* pass (A) for 8 (gx, gr) pairs p of the columns whose lanes `valid`
 * marks: the inside lanes appended at *cnt; returns their m2 */
VVP_AVX2_INLINE __m256i avx2_list(const vvp_t *v, __m256i p, __m256i valid, __m256i offs, __m256i offs2,
                                  uint32_t *pg, int *cnt)
{
    /* 0 <= n < 906 gx: n >= 0 and n - 906 gx < 0, the sign bits that
     * movemask takes */
    const __m256i in = _mm256_andnot_si256(_mm256_madd_epi16(p, offs), _mm256_madd_epi16(p, offs2));
    const int mk = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_and_si256(in, valid)));
    const __m256i perm = _mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *)v->perm[mk]));
    _mm256_storeu_si256((__m256i *)(pg + *cnt), _mm256_permutevar8x32_epi32(p, perm));
    *cnt += __builtin_popcount((unsigned)mk);
    return _mm256_madd_epi16(p, p);
}

/* pass (A) for columns c0..c0+15 (c0 >= 1, c0 + 15 <= w - 2); the lanes of
 * columns below c (c0 <= c) are not listed again; returns the minimum of
 * their m2 (the lanes not listed again are columns already seen: they may
 * enter the minimum again) */
VVP_AVX2_INLINE __m256i avx2_cols(const vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b,
                                  int c0, int c, __m256i offs, __m256i offs2, uint32_t *pg, int *cnt,
                                  int kernel)
{
#define LD(r, o) _mm256_loadu_si256((const __m256i *)((r) + c0 + (o)))
    const __m256i a0 = LD(a, -1), a1 = LD(a, 0), a2 = LD(a, 1), m0 = LD(m, -1), m2 = LD(m, 1),
                  b0 = LD(b, -1), b1 = LD(b, 0), b2 = LD(b, 1);
#undef LD
    __m256i gx, gr, lo, hi, vlo, vhi;
    if (kernel) { /* Scharr: 3 (a + b) + 10 m; 3 (l + r) + 10 c */
        const __m256i k3 = _mm256_set1_epi16(3), k10 = _mm256_set1_epi16(10);
        gx = _mm256_sub_epi16(
            _mm256_add_epi16(_mm256_mullo_epi16(_mm256_add_epi16(a2, b2), k3), _mm256_mullo_epi16(m2, k10)),
            _mm256_add_epi16(_mm256_mullo_epi16(_mm256_add_epi16(a0, b0), k3), _mm256_mullo_epi16(m0, k10)));
        gr = _mm256_sub_epi16(
            _mm256_add_epi16(_mm256_mullo_epi16(_mm256_add_epi16(b0, b2), k3), _mm256_mullo_epi16(b1, k10)),
            _mm256_add_epi16(_mm256_mullo_epi16(_mm256_add_epi16(a0, a2), k3), _mm256_mullo_epi16(a1, k10)));
    } else { /* Sobel: a + 2m + b; l + 2c + r */
        gx = _mm256_sub_epi16(_mm256_add_epi16(_mm256_add_epi16(a2, b2), _mm256_add_epi16(m2, m2)),
                              _mm256_add_epi16(_mm256_add_epi16(a0, b0), _mm256_add_epi16(m0, m0)));
        gr = _mm256_sub_epi16(_mm256_add_epi16(_mm256_add_epi16(b0, b2), _mm256_add_epi16(b1, b1)),
                              _mm256_add_epi16(_mm256_add_epi16(a0, a2), _mm256_add_epi16(a1, a1)));
    }
    /* fold: gx >= 0, both negated where gx < 0 (gr's sign from gx | 1,
     * so gx = 0 keeps gr) */
    gr = _mm256_sign_epi16(gr, _mm256_or_si256(gx, _mm256_set1_epi16(1)));
    gx = _mm256_abs_epi16(gx);
    /* (gx, gr) pairs of columns c0 + 0..3, 8..11 and c0 + 4..7, 12..15 */
    lo = _mm256_unpacklo_epi16(gx, gr);
    hi = _mm256_unpackhi_epi16(gx, gr);
    if (c == c0) {
        vlo = vhi = _mm256_set1_epi32(-1);
    } else {
        const __m256i d = _mm256_set1_epi32(c - c0 - 1);
        vlo = _mm256_cmpgt_epi32(_mm256_setr_epi32(0, 1, 2, 3, 8, 9, 10, 11), d);
        vhi = _mm256_cmpgt_epi32(_mm256_setr_epi32(4, 5, 6, 7, 12, 13, 14, 15), d);
    }
    lo = avx2_list(v, lo, vlo, offs, offs2, pg, cnt);
    hi = avx2_list(v, hi, vhi, offs, offs2, pg, cnt);
    return _mm256_min_epu32(lo, hi);
}

/* passes (B) and (C) */
VVP_AVX2_INLINE void avx2_bin(vvp_t *v, int cnt, __m256i offs, __m128i sl, int bins)
{
    const uint32_t *pg = (const uint32_t *)v->gx;
    uint32_t *po = (uint32_t *)v->gr;
    const __m256i one = _mm256_set1_epi32(1), z = _mm256_setzero_si256();
    uint64_t *h0 = v->hist[0], *h1 = v->hist[1], *h2 = v->hx[0], *h3 = v->hx[1];
    const uint8_t *qbin = B_QBIN(bins), *qslot = &v->qslot[0][0];
    int i;
    for (i = 0; i < cnt; i += 8) {
        const __m256i g = _mm256_loadu_si256((const __m256i *)(pg + i));
        const __m256i x = _mm256_sll_epi32(_mm256_madd_epi16(g, g), sl); /* m2 2^s */
        const __m256i gx = _mm256_and_si256(g, _mm256_set1_epi32(0xFFFF));
        const __m256i gr = _mm256_srai_epi32(g, 16);
        const __m256i n = _mm256_madd_epi16(g, offs);
        const __m256i rc = _mm256_i32gather_epi32((const int *)v->recip, gx, 4);
        __m256i q, t, cs, d, tol, e, far, u;
        int ex;
        /* q = floor(n R / 2^32), then + 1 where (q + 1) gx <= n */
        q = _mm256_blend_epi32(_mm256_srli_epi64(_mm256_mul_epu32(n, rc), 32),
                               _mm256_mul_epu32(_mm256_srli_epi64(n, 32), _mm256_srli_epi64(rc, 32)), 0xAA);
        t = _mm256_madd_epi16(_mm256_add_epi32(q, one), gx); /* (q + 1 < 2^15, gx < 2^15) */
        q = _mm256_sub_epi32(q, _mm256_cmpgt_epi32(_mm256_add_epi32(n, one), t));
        cs = _mm256_i32gather_epi32(v->cell_cs, q, 4);
        d = _mm256_madd_epi16(g, cs);
        tol = _mm256_add_epi32(gx, _mm256_abs_epi32(gr));
        e = _mm256_add_epi32(d, tol);
        far = _mm256_or_si256(_mm256_cmpgt_epi32(z, e), _mm256_cmpgt_epi32(e, _mm256_add_epi32(tol, tol)));
        /* q << 17 | ge << 16 | M */
        u = _mm256_or_si256(_mm256_slli_epi32(q, 17),
                            _mm256_or_si256(_mm256_and_si256(_mm256_cmpgt_epi32(d, tol), _mm256_set1_epi32(0x10000)),
                                            isqrt8(x)));
        _mm256_storeu_si256((__m256i *)(po + i), u);
        ex = ~_mm256_movemask_ps(_mm256_castsi256_ps(far)) & 0xFF;
        if (__builtin_expect(ex != 0, 0)) { /* -tol <= d <= tol: the exact test */
            do {
                int l = __builtin_ctz((unsigned)ex);
                int32_t gxl = (int32_t)(pg[i + l] & 0xFFFFu), grl = (int32_t)pg[i + l] >> 16;
                uint32_t ul = po[i + l];
                po[i + l] = (ul & ~0x10000u) | (uint32_t)GE_EXACT(bins, gxl, grl, qbin[ul >> 17]) << 16;
                ex &= ex - 1;
            } while (ex);
        }
    }
    /* slot j - 1 + ge + 1 of bin_in_cell(), j the cell's candidate */
#define SLOT(u) (qslot[(u) >> 16])
    for (i = 0; i + 3 < cnt; i += 4) {
        uint32_t u0 = po[i], u1 = po[i + 1], u2 = po[i + 2], u3 = po[i + 3];
        h0[SLOT(u0)] += HIST_ONE + (u0 & 0xFFFFu);
        h1[SLOT(u1)] += HIST_ONE + (u1 & 0xFFFFu);
        h2[SLOT(u2)] += HIST_ONE + (u2 & 0xFFFFu);
        h3[SLOT(u3)] += HIST_ONE + (u3 & 0xFFFFu);
    }
    for (; i < cnt; i++) {
        uint32_t u = po[i];
        h0[SLOT(u)] += HIST_ONE + (u & 0xFFFFu);
    }
#undef SLOT
}

/* The interior columns 1..w-2 of a row, kernel and bin rule constants */
VVP_AVX2_INLINE void grad_avx2_t(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b,
                                 int kernel, int bins)
{
    const int w = v->wd;
    const __m128i sl = _mm_cvtsi32_si128(v->m_sl); /* (m_sr = 0 at use_recip) */
    /* (o, 256) pairs: n = o gx + 256 gr; (o - 906, 256): n - 906 gx */
    const __m256i offs = _mm256_set1_epi32((int)(256u << 16 | (uint32_t)B_QOFF(bins)));
    const __m256i offs2 = _mm256_set1_epi32((int)(256u << 16 | (uint16_t)(B_QOFF(bins) - VVP_NCELL)));
    uint32_t *pg = (uint32_t *)v->gx;
    __m256i mn = _mm256_set1_epi32(-1);
    uint32_t mm[8], mnr;
    int c, cnt = 0, l;
    for (c = 1; c + 15 <= w - 2; c += 16) {
        mn = _mm256_min_epu32(mn, avx2_cols(v, a, m, b, c, c, offs, offs2, pg, &cnt, kernel));
    }
    if (c <= w - 2) { /* the last columns: 16 ending at w - 2 (w >= 18) */
        mn = _mm256_min_epu32(mn, avx2_cols(v, a, m, b, w - 17, c, offs, offs2, pg, &cnt, kernel));
    }
    /* 8 dummy entries, (gx, gr) = (1, 0), after the list: pass (B) reads
     * whole groups of 8, all inside the cells */
    _mm256_storeu_si256((__m256i *)(pg + cnt), _mm256_set1_epi32(1));
    _mm256_storeu_si256((__m256i *)mm, mn);
    mnr = mm[0];
    for (l = 1; l < 8; l++) {
        mnr = mm[l] < mnr ? mm[l] : mnr;
    }
    if (mnr < v->m2min) {
        v->m2min = mnr;
    }
    avx2_bin(v, cnt, offs, sl, bins);
}

VVP_AVX2_FN void grad_avx2_sobel_round(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b)
{
    grad_avx2_t(v, a, m, b, VVP_KERNEL_SOBEL, VVP_BINS_ROUND);
}
VVP_AVX2_FN void grad_avx2_sobel_floor(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b)
{
    grad_avx2_t(v, a, m, b, VVP_KERNEL_SOBEL, VVP_BINS_FLOOR);
}
VVP_AVX2_FN void grad_avx2_scharr_round(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b)
{
    grad_avx2_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_ROUND);
}
VVP_AVX2_FN void grad_avx2_scharr_floor(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b)
{
    grad_avx2_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_FLOOR);
}

/* decimate_row() with AVX2 for k = 1, 2, 4, 8 (vvp_t.simd & VVP_SIMD_DEC):
 * 16 output columns at a time (the byte sums by maddubs with ones, madd
 * with ones, or sad against zero, all exact), the last w % 16 as the C
 * loop; reads bytes below w k only */
VVP_AVX2_FN void decimate_avx2(uint16_t *dst, const uint16_t *acc, const uint8_t *row, int w, int k)
{
    const __m256i one8 = _mm256_set1_epi8(1), one16 = _mm256_set1_epi16(1), z = _mm256_setzero_si256();
    int c, i;
#define LDB(o) _mm256_loadu_si256((const __m256i *)(p + (o)))
    for (c = 0; c + 16 <= w; c += 16) {
        const uint8_t *p = row + c * k;
        __m256i s;
        if (k == 1) {
            s = _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)p));
        } else if (k == 2) { /* byte pairs */
            s = _mm256_maddubs_epi16(LDB(0), one8);
        } else if (k == 4) { /* pairs of pairs in 32-bit lanes, packed (in-lane) and reordered */
            s = _mm256_packus_epi32(_mm256_madd_epi16(_mm256_maddubs_epi16(LDB(0), one8), one16),
                                    _mm256_madd_epi16(_mm256_maddubs_epi16(LDB(32), one8), one16));
            s = _mm256_permute4x64_epi64(s, 0xD8);
        } else { /* k == 8: sums of 8 bytes in 64-bit lanes, packed twice and reordered */
            s = _mm256_packus_epi32(_mm256_packus_epi32(_mm256_sad_epu8(LDB(0), z), _mm256_sad_epu8(LDB(32), z)),
                                    _mm256_packus_epi32(_mm256_sad_epu8(LDB(64), z), _mm256_sad_epu8(LDB(96), z)));
            s = _mm256_permutevar8x32_epi32(s, _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7));
        }
        if (acc) {
            s = _mm256_add_epi16(s, _mm256_loadu_si256((const __m256i *)(acc + c)));
        }
        _mm256_storeu_si256((__m256i *)(dst + c), s);
    }
#undef LDB
    for (; c < w; c++) {
        const uint8_t *p = row + c * k;
        uint16_t s = acc ? acc[c] : 0;
        for (i = 0; i < k; i++) {
            s = (uint16_t)(s + p[i]);
        }
        dst[c] = s;
    }
}

/* vvp_init's part: whether the AVX2 pass serves v's configuration on this
 * CPU, and its tables for the bin rule */
static void simd_init(vvp_t *v)
{
    int q, mk, l, n;
    const int avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
    const int k = v->c.k;
    v->simd = (uint8_t)((avx2 && v->use_recip && v->wd >= 18 ? VVP_SIMD_ROW : 0) |
                        (avx2 && (k == 1 || k == 2 || k == 4 || k == 8) ? VVP_SIMD_DEC : 0));
    if (!(v->simd & VVP_SIMD_ROW)) {
        return;
    }
    for (q = 0; q < VVP_NCELL; q++) {
        const int bins = v->c.bins;
        int j = B_QBIN(bins)[q];
        v->qslot[q][0] = (uint8_t)j;
        v->qslot[q][1] = (uint8_t)(j + 1);
        v->cell_cs[q] = (int32_t)((uint32_t)(uint16_t)B_COS14(bins)[j] |
                                  ((uint32_t)(uint16_t)-B_SIN14(bins)[j] << 16));
    }
    for (mk = 0; mk < 256; mk++) {
        for (l = n = 0; l < 8; l++) {
            v->perm[mk][l] = 0;
            if (mk >> l & 1) {
                v->perm[mk][n++] = (uint8_t)l;
            }
        }
    }
}

/* grad_avx2_t() for a kernel and bin rule (constants) */
VVP_INLINE void grad_avx2(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b, int kernel,
                          int bins)
{
    if (kernel) {
        if (bins) {
            grad_avx2_scharr_floor(v, a, m, b);
        } else {
            grad_avx2_scharr_round(v, a, m, b);
        }
    } else if (bins) {
        grad_avx2_sobel_floor(v, a, m, b);
    } else {
        grad_avx2_sobel_round(v, a, m, b);
    }
}
#endif

/* The interior columns 1..w-2 at gmax <= VVP_G32 (vvp_t.fast) in two
 * passes: gradients, folding, m2 and its minimum in simple
 * loops over the row that a compiler vectorises; then the binning, pixel
 * by pixel. kernel, bins: VVP_KERNEL_*, VVP_BINS_* (constants). */
VVP_INLINE void grad_interior32_t(vvp_t *v, const uint16_t *a, const uint16_t *m,
                                  const uint16_t *b, int kernel, int bins)
{
    const int w = v->wd;
    const unsigned sl = v->m_sl, sr = v->m_sr;
    int32_t *gx = v->gx, *gr = v->gr;
    uint32_t *m2 = v->m2;
    uint32_t mn = UINT32_MAX;
    int c;
#if VVP_SIMD
    if (v->simd & VVP_SIMD_ROW) {
        grad_avx2(v, a, m, b, kernel, bins);
        return;
    }
#endif
    for (c = 1; c < w - 1; c++) {
        int32_t x = K_GX(kernel, a, m, b, c - 1, c + 1);
        int32_t y = K_GR(kernel, a, b, c - 1, c, c + 1);
        int32_t s = -(int32_t)(x < 0); /* fold: gx >= 0 */
        uint32_t q;
        x = (x ^ s) - s;
        y = (y ^ s) - s;
        q = (uint32_t)x * (uint32_t)x + (uint32_t)y * (uint32_t)y;
        gx[c] = x;
        gr[c] = y;
        m2[c] = q;
        mn = q < mn ? q : mn;
    }
    if (mn < v->m2min) {
        v->m2min = mn;
    }
    if (v->use_recip) {
        /* whether a pixel is inside goes either way at random in an image:
         * list those inside without a branch, then bin them */
        uint16_t *in = v->idx;
        int n = 0, i;
        for (c = 1; c < w - 1; c++) {
            in[n] = (uint16_t)c;
            n += (uint32_t)(gr[c] * 256 + B_QOFF(bins) * gx[c]) < (uint32_t)(VVP_NCELL * gx[c]);
        }
        /* neighbours often share a bin: two histograms, taken in turn, so
         * that one add need not wait for the last */
        for (i = 0; i + 1 < n; i += 2) {
            c = in[i];
            add_inside_recip(v, v->hist[0], gx[c], gr[c], (m2[c] << sl) >> sr, bins);
            c = in[i + 1];
            add_inside_recip(v, v->hist[1], gx[c], gr[c], (m2[c] << sl) >> sr, bins);
        }
        if (i < n) {
            c = in[i];
            add_inside_recip(v, v->hist[0], gx[c], gr[c], (m2[c] << sl) >> sr, bins);
        }
    } else {
        for (c = 1; c < w - 1; c++) {
            add_pixel(v, gx[c], gr[c], (m2[c] << sl) >> sr, bins, 0);
        }
    }
}

/* grad_interior32_t() for each kernel and bin rule */
static void grad_interior32(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b)
{
    grad_interior32_t(v, a, m, b, VVP_KERNEL_SOBEL, VVP_BINS_ROUND);
}

VVP_NOINLINE void grad_interior32_opt(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b)
{
    if (v->c.kernel == VVP_KERNEL_SOBEL) {
        grad_interior32_t(v, a, m, b, VVP_KERNEL_SOBEL, VVP_BINS_FLOOR);
    } else if (v->c.bins == VVP_BINS_ROUND) {
        grad_interior32_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_ROUND);
    } else {
        grad_interior32_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_FLOOR);
    }
}
#endif

/* The interior columns pixel by pixel (vvp_t.fast = 0), for a kernel, bin
 * rule and range (constants). */
VVP_INLINE void grad_pixels_t(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b,
                              int kernel, int bins, int wide)
{
    const int w = v->wd;
    int c;
    for (c = 1; c < w - 1; c++) {
        pixel_t(v, K_GX(kernel, a, m, b, c - 1, c + 1), K_GR(kernel, a, b, c - 1, c, c + 1), bins,
                wide);
    }
}

/* grad_pixels_t() for v's configuration */
VVP_NOINLINE void grad_pixels(vvp_t *v, const uint16_t *a, const uint16_t *m, const uint16_t *b)
{
    if (v->c.kernel == VVP_KERNEL_SOBEL) { /* never wide */
        if (v->c.bins == VVP_BINS_ROUND) {
            grad_pixels_t(v, a, m, b, VVP_KERNEL_SOBEL, VVP_BINS_ROUND, 0);
        } else {
            grad_pixels_t(v, a, m, b, VVP_KERNEL_SOBEL, VVP_BINS_FLOOR, 0);
        }
    } else if (v->wide) {
        if (v->c.bins == VVP_BINS_ROUND) {
            grad_pixels_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_ROUND, 1);
        } else {
            grad_pixels_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_FLOOR, 1);
        }
    } else if (v->c.bins == VVP_BINS_ROUND) {
        grad_pixels_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_ROUND, 0);
    } else {
        grad_pixels_t(v, a, m, b, VVP_KERNEL_SCHARR, VVP_BINS_FLOOR, 0);
    }
}

/* Sobel (or Scharr) on decimated rows a (above), m (middle), b (below). */
static void grad_row(vvp_t *v, const uint16_t *a, const uint16_t *m,
                     const uint16_t *b)
{
    const int w = v->wd, kernel = v->c.kernel;
    if (v->c.border == VVP_BORDER_REFLECT101) { /* column 0: l = r = 1 */
        pixel_border(v, 0, K_GR(kernel, a, b, 1, 0, 1));
    }
#if VVP_DSP
    if (v->fast == 1) { /* Sobel, round */
        grad_interior_dsp(v, a, m, b);
    } else if (v->fast) {
        grad_interior_dsp_opt(v, a, m, b);
    } else if (kernel == VVP_KERNEL_SOBEL && v->c.bins == VVP_BINS_ROUND) {
        int c;
        for (c = 1; c < w - 1; c++) { /* as before the options */
            pixel(v, SOBEL_GX(a, m, b, c - 1, c + 1), SOBEL_GR(a, b, c - 1, c, c + 1));
        }
    } else {
        grad_pixels(v, a, m, b);
    }
#else
    if (v->fast == 1) { /* Sobel, round */
        grad_interior32(v, a, m, b);
    } else if (v->fast) {
        grad_interior32_opt(v, a, m, b);
    } else if (kernel == VVP_KERNEL_SOBEL && v->c.bins == VVP_BINS_ROUND) {
        int c;
        for (c = 1; c < w - 1; c++) { /* as before the options */
            pixel(v, SOBEL_GX(a, m, b, c - 1, c + 1), SOBEL_GR(a, b, c - 1, c, c + 1));
        }
    } else {
        grad_pixels(v, a, m, b);
    }
#endif
    if (v->c.border == VVP_BORDER_REFLECT101) { /* column w-1: l = r = w-2 */
        pixel_border(v, 0, K_GR(kernel, a, b, w - 2, w - 1, w - 2));
    }
}

#define RING(v, r) ((v)->ring[(r) % 3])

/* dst = acc + the k x k block sums of one input row (acc = 0: the first
 * row of a block; dst may be acc), in loops per k that a compiler
 * vectorises for k = 1, 2. */
static void decimate_row(uint16_t *dst, const uint16_t *acc, const uint8_t *row, int w, int k)
{
    int c, i;
#if VVP_DSP
    if (k <= 2) { /* four input bytes a word: __uxtb16 splits bytes 0, 2 and 1, 3 */
        const vvp_w32u *in = (const vvp_w32u *)row;
        const vvp_w32 *ac = (const vvp_w32 *)acc;
        vvp_w32 *out = (vvp_w32 *)dst;
        int n = w / 2; /* whole pairs of output columns */
        if (k == 1) { /* (acc = 0: a block is one row) */
            for (c = 0; c + 1 < n; c += 2) { /* columns 2c .. 2c+3 */
                uint32_t x = in[c / 2], e = __uxtb16(x), o = __uxtb16(x >> 8);
                out[c] = (e & 0xFFFFu) | (o << 16);
                out[c + 1] = (e >> 16) | (o & 0xFFFF0000u);
            }
            for (c = 4 * (n / 2); c < w; c++) {
                dst[c] = row[c];
            }
        } else {
            if (!acc) {
                for (c = 0; c < n; c++) { /* (b0 + b1, b2 + b3) */
                    uint32_t x = in[c];
                    out[c] = __uxtab16(__uxtb16(x), x >> 8);
                }
            } else {
                for (c = 0; c < n; c++) {
                    uint32_t x = in[c];
                    out[c] = __uadd16(ac[c], __uxtab16(__uxtb16(x), x >> 8));
                }
            }
            if (w & 1) {
                c = w - 1;
                dst[c] = (uint16_t)((acc ? acc[c] : 0) + row[2 * c] + row[2 * c + 1]);
            }
        }
        return;
    }
#endif
    if (k == 1) {
        for (c = 0; c < w; c++) {
            dst[c] = row[c]; /* k = 1 blocks are single rows (acc = 0) */
        }
    } else if (k == 2) {
        if (!acc) {
            for (c = 0; c < w; c++) {
                dst[c] = (uint16_t)(row[2 * c] + row[2 * c + 1]);
            }
        } else {
            for (c = 0; c < w; c++) {
                dst[c] = (uint16_t)(acc[c] + row[2 * c] + row[2 * c + 1]);
            }
        }
    } else {
        for (c = 0; c < w; c++) {
            const uint8_t *p = row + c * k;
            uint16_t s = acc ? acc[c] : 0;
            for (i = 0; i < k; i++) {
                s = (uint16_t)(s + p[i]);
            }
            dst[c] = s;
        }
    }
}

int vvp_row(vvp_t *v, const uint8_t *row)
{
    const int k = v->c.k, w = v->wd;
    if (!v->in_frame || v->in_rows >= v->c.height) {
        return VVP_ESEQ;
    }
    if (v->d_rows < v->hd) { /* rows past k * hd are not used */
        const int first = v->in_rows % k == 0, last = v->in_rows % k == k - 1;
        /* a block row builds up in acc and its last input row lands in
         * the ring (k = 1: straight there) */
#if VVP_SIMD
        if (v->simd & VVP_SIMD_DEC) {
            decimate_avx2(last ? RING(v, v->d_rows) : v->acc, first ? 0 : v->acc, row, w, k);
        } else
#endif
        decimate_row(last ? RING(v, v->d_rows) : v->acc, first ? 0 : v->acc, row, w, k);
        if (last) { /* block row complete */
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
 * no edges). A frame whose M are all the same (max M = min M, where the
 * paper's normalisation divides by zero) has every weight 0 and so a total
 * of 0: no test of the maximum is needed, nor a maximum. */
static inline uint64_t top3_bins(const vvp_t *v, uint64_t top[3], int idx[3])
{
    uint64_t mmin, w;
    int j, i;
    mmin = fx_isqrt32(m_arg64(v, v->m2min));
    for (j = 0; j < VVP_NB; j++) {
        uint64_t h = v->hist[0][j + 1] + v->hist[1][j + 1];
        w = HIST_M(h) - HIST_N(h) * mmin;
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
int vvp_frame_end(vvp_t *v, vvp_result_t *out)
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
#if VVP_SIMD
    for (i = 0; (v->simd & VVP_SIMD_ROW) && i < VVP_NB + 2; i++) { /* the AVX2 pass's two more */
        v->hist[0][i] += v->hx[0][i];
        v->hist[1][i] += v->hx[1][i];
    }
#endif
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

int vvp_frame(vvp_t *v, const uint8_t *img, uint32_t stride, vvp_result_t *out)
{
    uint32_t r;
    int rc = vvp_frame_begin(v);
    for (r = 0; rc == VVP_OK && r < v->c.height; r++) {
        rc = vvp_row(v, img + (uint64_t)r * stride);
    }
    return rc == VVP_OK ? vvp_frame_end(v, out) : rc;
}
