/*
 * Tests for host_sim/ref/vvp_ref (docs/vvp.md): stripes score 90, edges at
 * known angles in the head x/y-up frame (the sign convention of step 5),
 * blank/saturated/uniform-gradient frames hold theta, the two-rate
 * smoothing, interior vs reflect101 borders, exact 45/135/90 bins and the
 * equal-weight tie rule, decimation by block means, bad arguments.
 * Every frame lives in a buffer with a stride wider than w whose padding is
 * garbage, so stride handling is exercised throughout.
 */
#include "harness.h"
#include "../host_sim/ref/vvp_ref.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAXW 400
#define MAXH 400
#define STRIDE ((size_t)MAXW + 3)
#define PI 3.14159265358979323846

static uint8_t buf[MAXH * (MAXW + 3)];
static uint8_t small[MAXH * (MAXW + 3)];
static uint32_t lcg_state = 12345u;

static uint32_t lcg(void)
{
    lcg_state = lcg_state * 1664525u + 1013904223u;
    return lcg_state >> 8;
}

static void garbage(uint8_t *b)
{
    size_t i;
    for (i = 0; i < sizeof buf; i++) {
        b[i] = (uint8_t)lcg();
    }
}

#define PX(b, r, c) ((b)[(size_t)(r) * STRIDE + (size_t)(c)])

static int run(vvp_ref_t *v, const uint8_t *b, int w, int h,
               vvp_ref_out_t *o)
{
    return vvp_ref_frame(v, b, w, h, STRIDE, o);
}

static void init(vvp_ref_t *v, int k, int border)
{
    vvp_ref_cfg_t c;
    c.k = k;
    c.border = border;
    c.kernel = VVP_REF_KERNEL_SOBEL;
    c.bins = VVP_REF_BINS_ROUND;
    vvp_ref_init(v, &c);
}

/* Sum of the histogram outside the listed bins. */
static double hist_other(const vvp_ref_out_t *o, int a, int b, int c, int d)
{
    double s = 0.0;
    int i;
    for (i = 0; i < 180; i++) {
        if (i != a && i != b && i != c && i != d) {
            s += o->hist[i];
        }
    }
    return s;
}

/* Intensity depending on the column only: smooth (sine) or step edges. */
static void draw_stripes(uint8_t *b, int w, int h, int step)
{
    int r, c;
    garbage(b);
    for (r = 0; r < h; r++) {
        for (c = 0; c < w; c++) {
            double val = step ? ((c / 7) % 2 ? 210.0 : 25.0)
                              : 128.0 + 100.0 * sin(2.0 * PI * c / 19.0);
            PX(b, r, c) = (uint8_t)floor(val + 0.5);
        }
    }
}

/* I(x, y) = g(-x sin a + y cos a), x = column, y = up = -row (centred):
 * the level lines run along direction a (deg) of the head x/y-up frame.
 * g: triangle wave of period P pixels, 0..255. */
static void draw_angle(uint8_t *b, int w, int h, double a_deg, double P)
{
    double a = a_deg * PI / 180.0, sa = sin(a), ca = cos(a);
    int r, c;
    garbage(b);
    for (r = 0; r < h; r++) {
        for (c = 0; c < w; c++) {
            double x = c - 0.5 * w, y = -(r - 0.5 * h);
            double u = (-x * sa + y * ca) / P;
            double t = 2.0 * fabs(u - floor(u) - 0.5);
            PX(b, r, c) = (uint8_t)floor(255.0 * t + 0.5);
        }
    }
}

static void fill(uint8_t *b, int w, int h, uint8_t val)
{
    int r, c;
    garbage(b);
    for (r = 0; r < h; r++) {
        for (c = 0; c < w; c++) {
            PX(b, r, c) = val;
        }
    }
}

/* I = h(c + r) ("/" level lines, 45) or h(c - r) ("\", 135): a step. */
static void draw_diag(uint8_t *b, int w, int h, int slash)
{
    int r, c;
    garbage(b);
    for (r = 0; r < h; r++) {
        for (c = 0; c < w; c++) {
            int j = slash ? c + r - (w + h) / 2 : c - r;
            PX(b, r, c) = j >= 0 ? 200 : 40;
        }
    }
}

static void test_stripes(void)
{
    int step, border;
    for (step = 0; step < 2; step++) {
        for (border = 0; border < 2; border++) {
            vvp_ref_t v;
            vvp_ref_out_t o;
            init(&v, 1, border);
            draw_stripes(buf, 64, 40, step);
            CHECK(run(&v, buf, 64, 40, &o) == 0, "stripes rc");
            CHECK(o.no_edges == 0, "stripes step=%d border=%d: edges", step,
                  border);
            CHECK(o.bin[0] == 90, "stripes bin0 %d", o.bin[0]);
            CHECK(o.weight[0] == 1.0 && o.weight[1] == 0.0 &&
                      o.weight[2] == 0.0,
                  "stripes weights %g %g %g", o.weight[0], o.weight[1],
                  o.weight[2]);
            CHECK(o.theta_raw == 90.0, "stripes theta_raw %.17g", o.theta_raw);
            CHECK_NEAR(o.theta, 90.0, 1e-12, "stripes theta");
            CHECK(o.hist[90] > 0.0 && hist_other(&o, 90, 0, 0, 0) == 0.0,
                  "stripes: only bins 0, 90");
            CHECK(o.wd == 64 && o.hd == 40, "stripes size %d %d", o.wd, o.hd);
            CHECK(v.frames == 1 && v.theta == o.theta, "stripes state");
        }
    }
}

static void test_angles(void)
{
    static const double alphas[] = {60.0, 100.0, 135.0, 45.0, 80.0, 120.0};
    int ia, k, border;
    for (ia = 0; ia < (int)(sizeof alphas / sizeof alphas[0]); ia++) {
        for (k = 1; k <= 2; k++) {
            for (border = 0; border < 2; border++) {
                vvp_ref_t v;
                vvp_ref_out_t o;
                char what[64];
                int w = 160 * k, h = 120 * k;
                init(&v, k, border);
                draw_angle(buf, w, h, alphas[ia], 40.0);
                CHECK(run(&v, buf, w, h, &o) == 0, "angle rc");
                sprintf(what, "alpha %g k %d border %d theta_raw", alphas[ia],
                        k, border);
                CHECK_NEAR(o.theta_raw, alphas[ia], 1.0, what);
                CHECK(o.no_edges == 0, "%s: edges", what);
            }
        }
    }
    /* The sign convention in words: a "/" step edge scores 45, "\" 135. */
    {
        vvp_ref_t v;
        vvp_ref_out_t o;
        init(&v, 1, VVP_REF_BORDER_INTERIOR);
        draw_diag(buf, 50, 50, 1);
        CHECK(run(&v, buf, 50, 50, &o) == 0 && o.bin[0] == 45 &&
                  o.weight[0] == 1.0 && o.theta_raw == 45.0,
              "'/' edge: bin %d weight %g theta_raw %g", o.bin[0],
              o.weight[0], o.theta_raw);
        init(&v, 1, VVP_REF_BORDER_INTERIOR);
        draw_diag(buf, 50, 50, 0);
        CHECK(run(&v, buf, 50, 50, &o) == 0 && o.bin[0] == 135 &&
                  o.weight[0] == 1.0 && o.theta_raw == 135.0,
              "'\\' edge: bin %d weight %g theta_raw %g", o.bin[0],
              o.weight[0], o.theta_raw);
    }
}

static void test_no_edges(void)
{
    vvp_ref_t v;
    vvp_ref_out_t o;
    int border, r, c;
    double held;
    for (border = 0; border < 2; border++) {
        init(&v, 1, border);
        fill(buf, 30, 20, 0);
        CHECK(run(&v, buf, 30, 20, &o) == 0, "blank rc");
        CHECK(o.no_edges == 1 && o.theta == 90.0 && o.theta_raw == 90.0,
              "blank: no_edges %d theta %g raw %g", o.no_edges, o.theta,
              o.theta_raw);
        CHECK(o.bin[0] == 0 && o.weight[0] == 0.0 &&
                  hist_other(&o, -1, -1, -1, -1) == 0.0,
              "blank: empty outputs");
        fill(buf, 30, 20, 255);
        CHECK(run(&v, buf, 30, 20, &o) == 0 && o.no_edges == 1 &&
                  o.theta == 90.0,
              "saturated: no_edges %d theta %g", o.no_edges, o.theta);
        /* A real frame (interior: 135 -> 0.2*135 + 0.8*90 = 99; reflect101
         * adds 90 from the top/bottom rows), then blank holds it. */
        draw_diag(buf, 30, 20, 0);
        CHECK(run(&v, buf, 30, 20, &o) == 0 && o.no_edges == 0, "diag rc");
        held = o.theta;
        if (border == VVP_REF_BORDER_INTERIOR) {
            CHECK_NEAR(held, 99.0, 1e-9, "diag after start");
        } else {
            CHECK(held > 90.5 && held < 99.0, "diag reflect101 %g", held);
        }
        fill(buf, 30, 20, 255);
        CHECK(run(&v, buf, 30, 20, &o) == 0 && o.no_edges == 1, "sat rc");
        CHECK(o.theta == held, "saturated holds theta");
        CHECK(o.theta_raw == held, "saturated theta_raw = held");
        fill(buf, 30, 20, 0);
        CHECK(run(&v, buf, 30, 20, &o) == 0 && o.no_edges == 1, "blank2 rc");
        CHECK(v.theta == held && o.theta == held, "blank holds theta");
        CHECK(v.frames == 5, "frames %ld", v.frames);
    }
    /* A uniform ramp: every interior pixel has the same M (max M = min M):
     * no usable edge although the gradient is not 0 (step 8). Range 0..128
     * so that the gray normalisation is exact (see the note in vvp_ref.c). */
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    garbage(buf);
    for (r = 0; r < 13; r++) {
        for (c = 0; c < 27; c++) {
            PX(buf, r, c) = (uint8_t)(4 * c + 2 * r);
        }
    }
    CHECK(run(&v, buf, 27, 13, &o) == 0 && o.no_edges == 1 &&
              o.theta == 90.0,
          "uniform ramp: no_edges %d theta %g", o.no_edges, o.theta);
}

static void test_smoothing(void)
{
    vvp_ref_t v;
    vvp_ref_out_t o;
    double prev, want;
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    /* 90 from theta_0 = 90: 0.7*90 + 0.3*90. */
    draw_stripes(buf, 64, 40, 1);
    CHECK(run(&v, buf, 64, 40, &o) == 0 && o.theta_raw == 90.0, "s1");
    CHECK_NEAR(o.theta, 90.0, 1e-9, "smooth 1");
    /* 135: |135 - 90| > 4 -> 0.2*135 + 0.8*90 = 99. */
    draw_diag(buf, 64, 40, 0);
    CHECK(run(&v, buf, 64, 40, &o) == 0 && o.theta_raw == 135.0, "s2");
    CHECK_NEAR(o.theta, 99.0, 1e-9, "smooth 2");
    /* 90: |90 - 99| > 4 -> 0.2*90 + 0.8*99 = 97.2. */
    draw_stripes(buf, 64, 40, 0);
    CHECK(run(&v, buf, 64, 40, &o) == 0 && o.theta_raw == 90.0, "s3");
    CHECK_NEAR(o.theta, 97.2, 1e-9, "smooth 3");
    /* ~100 (edges at 100 deg): within 4 of 97.2 -> 0.7 raw + 0.3 prev. */
    prev = v.theta;
    draw_angle(buf, 160, 120, 100.0, 40.0);
    CHECK(run(&v, buf, 160, 120, &o) == 0, "s4");
    CHECK(fabs(o.theta_raw - 100.0) <= 1.0 && fabs(o.theta_raw - prev) <= 4.0,
          "s4 raw %g", o.theta_raw);
    want = 0.7 * o.theta_raw + 0.3 * prev;
    CHECK_NEAR(o.theta, want, 1e-9, "smooth 4 (<= 4 branch)");
    /* Exactly 4 apart is the <= 4 branch: set 94 by hand, feed 90. */
    v.theta = 94.0;
    draw_stripes(buf, 64, 40, 1);
    CHECK(run(&v, buf, 64, 40, &o) == 0, "s5");
    CHECK_NEAR(o.theta, 0.7 * 90.0 + 0.3 * 94.0, 1e-9, "smooth 5 (= 4)");
    /* The brief's example: 90 then ~100 (> 4) then near 92. */
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    draw_stripes(buf, 64, 40, 1);
    run(&v, buf, 64, 40, &o);
    draw_angle(buf, 160, 120, 100.0, 40.0);
    CHECK(run(&v, buf, 160, 120, &o) == 0, "s6");
    CHECK_NEAR(o.theta, 0.2 * o.theta_raw + 0.8 * 90.0, 1e-9,
               "smooth 6 (> 4 branch)");
    CHECK_NEAR(o.theta, 92.0, 0.2, "smooth 6 near 92");
}

/* Zero frame except a ramp along the top row: interior sees only gradients
 * at ~153..180 deg (outside 30..150) -> no edge; reflect101 also scores the
 * top row itself, where gr = 0 (D[-1] = D[1]) -> all weight in bin 90. */
static void test_border(void)
{
    vvp_ref_t v;
    vvp_ref_out_t o;
    int r, c;
    garbage(buf);
    for (r = 0; r < 16; r++) {
        for (c = 0; c < 32; c++) {
            PX(buf, r, c) = r == 0 ? (uint8_t)(4 * c) : 0;
        }
    }
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    CHECK(run(&v, buf, 32, 16, &o) == 0, "border rc");
    CHECK(o.no_edges == 1 && o.hist[90] == 0.0,
          "interior: no_edges %d hist90 %g", o.no_edges, o.hist[90]);
    init(&v, 1, VVP_REF_BORDER_REFLECT101);
    CHECK(run(&v, buf, 32, 16, &o) == 0, "border rc");
    CHECK(o.no_edges == 0 && o.hist[90] > 0.0 && o.bin[0] == 90 &&
              o.weight[0] == 1.0 && o.theta_raw == 90.0,
          "reflect101: no_edges %d hist90 %g bin %d w %g raw %g", o.no_edges,
          o.hist[90], o.bin[0], o.weight[0], o.theta_raw);
    /* Top row c = 1..30: M = 16 (D in units of 4/124); max M at row 1,
     * c = 31 (reflected: gx = 0, gr = -(120 + 2*124 + 120)/4 = -122 units
     * of 4): 488; min M = 0 (zero rows). */
    CHECK_NEAR(o.hist[90], 30.0 * 16.0 / 488.0, 1e-12, "reflect101 hist90");
}

/* Diamond I = |c - 16| + |r - 16| on 33x33 (values 0..32: normalisation
 * exact): quadrants |gx| = |gr| exactly -> 45 and 135 with equal weights,
 * the row through the centre has gr = 0 -> 90, the column gx = 0 -> 0. */
static void test_ties(void)
{
    vvp_ref_t v;
    vvp_ref_out_t o;
    int r, c;
    garbage(buf);
    for (r = 0; r < 33; r++) {
        for (c = 0; c < 33; c++) {
            PX(buf, r, c) = (uint8_t)(abs(c - 16) + abs(r - 16));
        }
    }
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    CHECK(run(&v, buf, 33, 33, &o) == 0 && o.no_edges == 0, "ties rc");
    CHECK(o.hist[45] == 450.0 && o.hist[135] == 450.0,
          "ties: hist45 %.17g hist135 %.17g", o.hist[45], o.hist[135]);
    CHECK_NEAR(o.hist[90], 30.0 / sqrt(2.0), 1e-12, "ties: hist90");
    CHECK_NEAR(o.hist[0], 30.0 / sqrt(2.0), 1e-12, "ties: hist0");
    CHECK(hist_other(&o, 0, 45, 90, 135) == 0.0, "ties: other bins empty");
    CHECK(o.bin[0] == 45 && o.bin[1] == 135 && o.bin[2] == 90,
          "ties: order %d %d %d", o.bin[0], o.bin[1], o.bin[2]);
    CHECK(o.weight[0] == o.weight[1] && o.weight[2] < o.weight[0],
          "ties: weights %g %g %g", o.weight[0], o.weight[1], o.weight[2]);
    CHECK_NEAR(o.weight[0] + o.weight[1] + o.weight[2], 1.0, 1e-15,
               "ties: weights sum");
    CHECK_NEAR(o.theta_raw, 90.0, 1e-9, "ties: theta_raw");
}

/* Separable I = a c + g(r), g falling by b per row over rows 3..7 only
 * (W 20, H 12): gx = 8a everywhere; gr = 8b on rows 4..6, 4b on rows 3
 * and 7, 0 elsewhere (-> 90, the minimum M, weight 0). */
static void draw_band(uint8_t *b, int a, int bb)
{
    int r, c;
    garbage(b);
    for (r = 0; r < 12; r++) {
        int t = r < 3 ? 0 : r > 7 ? 4 : r - 3;
        for (c = 0; c < 20; c++) {
            PX(b, r, c) = (uint8_t)(a * c + bb * t + (bb < 0 ? -4 * bb : 0));
        }
    }
}

/* Rounding bins (step 6): bin d is [d - 0.5, d + 0.5), [179.5, 180) -> 0,
 * and the 30..150 window is inclusive. */
static void test_rounding(void)
{
    vvp_ref_t v;
    vvp_ref_out_t o;
    int c;
    /* atan2(40, -32) = 128.660 -> 129, atan2(40, -16) = 111.801 -> 112. */
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    draw_band(buf, 5, -4);
    CHECK(run(&v, buf, 20, 12, &o) == 0 && o.no_edges == 0, "round rc");
    CHECK(o.bin[0] == 129 && o.bin[1] == 112,
          "round: bins %d %d (floor binning gives 128 111)", o.bin[0],
          o.bin[1]);
    CHECK_NEAR(o.hist[129], 54.0, 1e-9, "round: hist129 (3 rows x 18)");
    CHECK(o.hist[112] > 0.0 && o.hist[128] == 0.0 && o.hist[111] == 0.0,
          "round: neighbours empty");
    CHECK(hist_other(&o, 129, 112, 90, -1) == 0.0, "round: other bins");
    /* atan2(32, -56) = 150.255 -> 150: inside the window. */
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    draw_band(buf, 4, -7);
    CHECK(run(&v, buf, 20, 12, &o) == 0 && o.bin[0] == 150,
          "window: bin %d (150 expected)", o.bin[0]);
    /* atan2(32, 56) = 29.745 -> 30: inside the window. */
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    draw_band(buf, 4, 7);
    CHECK(run(&v, buf, 20, 12, &o) == 0 && o.bin[0] == 30,
          "window: bin %d (30 expected)", o.bin[0]);
    /* Near 180: I = f(c) + 200 - 100 r on 8x3, f = 0 0 0 1 2 3 3 3.
     * Row 1: gr = -800 (units of 1/203); gx = 0 (c 1, 6: 180 -> 0, the
     * minimum M), 4 (c 2, 5: 179.714 -> bin 0), 8 (c 3, 4: 179.427 -> 179).
     * Nothing in 30..150: no edge, but the histogram is reported. */
    garbage(buf);
    for (c = 0; c < 8; c++) {
        int f = c < 3 ? 0 : c > 5 ? 3 : c - 2;
        PX(buf, 0, c) = (uint8_t)(f + 200);
        PX(buf, 1, c) = (uint8_t)(f + 100);
        PX(buf, 2, c) = (uint8_t)f;
    }
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    CHECK(run(&v, buf, 8, 3, &o) == 0 && o.no_edges == 1, "fold rc");
    CHECK_NEAR(o.hist[179], 2.0, 1e-9, "fold: hist179");
    CHECK(o.hist[0] > 0.4 && o.hist[0] < 0.6 && o.hist[178] == 0.0,
          "fold: hist0 %g (2 x ~0.25) hist178 %g", o.hist[0], o.hist[178]);
}

static void cmp_out(const vvp_ref_out_t *a, const vvp_ref_out_t *b,
                    const char *what)
{
    CHECK(a->wd == b->wd && a->hd == b->hd, "%s: size %dx%d vs %dx%d", what,
          a->wd, a->hd, b->wd, b->hd);
    CHECK(memcmp(a->hist, b->hist, sizeof a->hist) == 0, "%s: hist", what);
    CHECK(a->theta_raw == b->theta_raw && a->theta == b->theta &&
              a->no_edges == b->no_edges,
          "%s: theta_raw %.17g vs %.17g", what, a->theta_raw, b->theta_raw);
    CHECK(a->bin[0] == b->bin[0] && a->bin[1] == b->bin[1] &&
              a->bin[2] == b->bin[2],
          "%s: bins", what);
}

static void test_decimation(void)
{
    static const int ks[] = {2, 3, 5, 8};
    int ik, pat, border, r, c;
    for (pat = 0; pat < 2; pat++) {
        int ws = 37, hs = 29;
        if (pat == 0) {
            draw_angle(small, ws, hs, 60.0, 12.0);
        } else {
            garbage(small);
        }
        for (ik = 0; ik < 4; ik++) {
            int k = ks[ik];
            for (border = 0; border < 2; border++) {
                vvp_ref_t v1, vk;
                vvp_ref_out_t o1, ok;
                int w = ws * k + (k - 1), h = hs * k + (k > 2 ? k - 2 : 1);
                char what[64];
                garbage(buf); /* remainder rows/columns stay garbage */
                for (r = 0; r < hs * k; r++) {
                    for (c = 0; c < ws * k; c++) {
                        PX(buf, r, c) = PX(small, r / k, c / k);
                    }
                }
                init(&v1, 1, border);
                init(&vk, k, border);
                CHECK(run(&v1, small, ws, hs, &o1) == 0, "dec rc1");
                CHECK(run(&vk, buf, w, h, &ok) == 0, "dec rck");
                sprintf(what, "decimation pat %d k %d border %d", pat, k,
                        border);
                cmp_out(&ok, &o1, what);
                if (pat == 0) {
                    CHECK_NEAR(ok.theta_raw, 60.0, 1.5, what);
                }
            }
        }
    }
    /* Block mean (not a sample): 2x2 blocks {0, 0, 0, 4 s} vs s. */
    {
        vvp_ref_t v1, vk;
        vvp_ref_out_t o1, ok;
        garbage(small);
        for (r = 0; r < 12; r++) {
            for (c = 0; c < 20; c++) {
                PX(small, r, c) = (c / 5) % 2 ? 60 : 5;
            }
        }
        garbage(buf);
        for (r = 0; r < 24; r++) {
            for (c = 0; c < 40; c++) {
                PX(buf, r, c) = (r % 2 && c % 2)
                                    ? (uint8_t)(4 * PX(small, r / 2, c / 2))
                                    : 0;
            }
        }
        init(&v1, 1, VVP_REF_BORDER_INTERIOR);
        init(&vk, 2, VVP_REF_BORDER_INTERIOR);
        CHECK(run(&v1, small, 20, 12, &o1) == 0 &&
                  run(&vk, buf, 40, 24, &ok) == 0,
              "mean rc");
        cmp_out(&ok, &o1, "block mean");
        CHECK(ok.theta_raw == 90.0, "block mean stripes %g", ok.theta_raw);
    }
}

/* An area-sampled straight step edge through the centre of a w x w frame
 * at angle a (deg, from +x toward +y up): 16 x 16 samples a pixel. */
static void draw_step(uint8_t *b, int w, double a_deg)
{
    double nx = -sin(a_deg * PI / 180.0), ny = cos(a_deg * PI / 180.0);
    int r, c, i, j;
    garbage(b);
    for (r = 0; r < w; r++) {
        for (c = 0; c < w; c++) {
            int in = 0;
            for (i = 0; i < 16; i++) {
                for (j = 0; j < 16; j++) {
                    double x = c + (j + 0.5) / 16.0 - w / 2.0;
                    double y = -(r + (i + 0.5) / 16.0 - w / 2.0);
                    in += x * nx + y * ny > 0.0;
                }
            }
            PX(b, r, c) = (uint8_t)(50 + (150 * in + 128) / 256);
        }
    }
}

static void init_opt(vvp_ref_t *v, int k, int kernel, int bins)
{
    vvp_ref_cfg_t c;
    c.k = k;
    c.border = VVP_REF_BORDER_INTERIOR;
    c.kernel = kernel;
    c.bins = bins;
    vvp_ref_init(v, &c);
}

/* The kernel and bin options (docs/vvp.md "Kernel and bin options"):
 * floor bins put an angle in [d, d + 1); Scharr keeps the direction of a
 * linear ramp and is closer than Sobel to the true angle of step edges. */
static void test_options(void)
{
    vvp_ref_t v;
    vvp_ref_out_t o;
    double e_sobel = 0.0, e_scharr = 0.0;
    int a;
    /* the rounding cases of test_rounding, floored: 128.660 -> 128,
     * 111.801 -> 111, 150.255 -> 150, 29.745 -> 29 (outside 30..150) */
    init_opt(&v, 1, VVP_REF_KERNEL_SOBEL, VVP_REF_BINS_FLOOR);
    draw_band(buf, 5, -4);
    CHECK(run(&v, buf, 20, 12, &o) == 0 && o.bin[0] == 128 && o.bin[1] == 111,
          "floor: bins %d %d (128 111 expected)", o.bin[0], o.bin[1]);
    CHECK_NEAR(o.hist[128], 54.0, 1e-9, "floor: hist128 (3 rows x 18)");
    CHECK(o.hist[129] == 0.0 && o.hist[112] == 0.0, "floor: the rounding bins empty");
    init_opt(&v, 1, VVP_REF_KERNEL_SOBEL, VVP_REF_BINS_FLOOR);
    draw_band(buf, 4, -7);
    CHECK(run(&v, buf, 20, 12, &o) == 0 && o.bin[0] == 150, "floor: bin %d (150)", o.bin[0]);
    init_opt(&v, 1, VVP_REF_KERNEL_SOBEL, VVP_REF_BINS_FLOOR);
    draw_band(buf, 4, 7);
    CHECK(run(&v, buf, 20, 12, &o) == 0 && o.hist[29] > 0.0 && o.hist[30] == 0.0 &&
              o.bin[0] != 29,
          "floor: 29.745 in bin 29, outside the window (top bin %d)", o.bin[0]);
    /* exact 45 deg (gx = gr): bin 45 in both rules */
    init_opt(&v, 1, VVP_REF_KERNEL_SOBEL, VVP_REF_BINS_FLOOR);
    draw_diag(buf, 40, 40, 1);
    CHECK(run(&v, buf, 40, 40, &o) == 0 && o.bin[0] == 45, "floor: the / diagonal in bin %d", o.bin[0]);
    /* Scharr: the band's linear ramp keeps its direction (same bins) */
    init_opt(&v, 1, VVP_REF_KERNEL_SCHARR, VVP_REF_BINS_ROUND);
    draw_band(buf, 5, -4);
    CHECK(run(&v, buf, 20, 12, &o) == 0 && o.bin[0] == 129 && o.bin[1] == 112,
          "scharr: bins %d %d (129 112 expected)", o.bin[0], o.bin[1]);
    /* Scharr against Sobel on area-sampled step edges at 40..140 deg */
    for (a = 40; a <= 140; a += 5) {
        draw_step(buf, 120, a + 0.3);
        init_opt(&v, 1, VVP_REF_KERNEL_SOBEL, VVP_REF_BINS_ROUND);
        CHECK(run(&v, buf, 120, 120, &o) == 0 && !o.no_edges, "step %d sobel", a);
        if (fabs(o.theta_raw - (a + 0.3)) > e_sobel) e_sobel = fabs(o.theta_raw - (a + 0.3));
        init_opt(&v, 1, VVP_REF_KERNEL_SCHARR, VVP_REF_BINS_ROUND);
        CHECK(run(&v, buf, 120, 120, &o) == 0 && !o.no_edges, "step %d scharr", a);
        if (fabs(o.theta_raw - (a + 0.3)) > e_scharr) e_scharr = fabs(o.theta_raw - (a + 0.3));
    }
    printf("  area-sampled step edges 40.3..140.3 deg, k=1: max |theta_raw - angle| Sobel %.2f, "
           "Scharr %.2f deg\n", e_sobel, e_scharr);
    CHECK(e_scharr < e_sobel, "Scharr (%.2f deg) not closer than Sobel (%.2f deg)", e_scharr, e_sobel);
    /* bad option values */
    init_opt(&v, 1, 2, VVP_REF_BINS_ROUND);
    CHECK(run(&v, buf, 40, 40, &o) == -1, "kernel 2");
    init_opt(&v, 1, VVP_REF_KERNEL_SOBEL, 2);
    CHECK(run(&v, buf, 40, 40, &o) == -1, "bins 2");
    vvp_ref_init(&v, NULL);
    CHECK(v.cfg.kernel == VVP_REF_KERNEL_SOBEL && v.cfg.bins == VVP_REF_BINS_ROUND,
          "init NULL: Sobel, round");
}

static void test_bad_args(void)
{
    vvp_ref_t v;
    vvp_ref_out_t o;
    vvp_ref_cfg_t c;
    fill(buf, 40, 40, 7);
    init(&v, 1, VVP_REF_BORDER_INTERIOR);
    memset(&o, 0x5a, sizeof o);
    CHECK(vvp_ref_frame(NULL, buf, 40, 40, STRIDE, &o) == -1, "NULL v");
    CHECK(vvp_ref_frame(&v, NULL, 40, 40, STRIDE, &o) == -1, "NULL img");
    CHECK(vvp_ref_frame(&v, buf, 40, 40, STRIDE, NULL) == -1, "NULL out");
    CHECK(vvp_ref_frame(&v, buf, 40, 40, 39, &o) == -1, "stride < w");
    CHECK(vvp_ref_frame(&v, buf, 2, 40, STRIDE, &o) == -1, "w 2");
    CHECK(vvp_ref_frame(&v, buf, 40, 2, STRIDE, &o) == -1, "h 2");
    CHECK(vvp_ref_frame(&v, buf, 0, 40, STRIDE, &o) == -1, "w 0");
    CHECK(vvp_ref_frame(&v, buf, -5, 40, STRIDE, &o) == -1, "w < 0");
    CHECK(vvp_ref_frame(&v, buf, 40, -5, STRIDE, &o) == -1, "h < 0");
    CHECK(v.frames == 0 && v.theta == 90.0, "bad args leave state");
    CHECK(((const unsigned char *)&o)[0] == 0x5a, "bad args leave out");
    CHECK(vvp_ref_frame(&v, buf, 3, 3, 3, &o) == 0, "3x3 ok");
    init(&v, 0, VVP_REF_BORDER_INTERIOR);
    CHECK(run(&v, buf, 40, 40, &o) == -1, "k 0");
    init(&v, 9, VVP_REF_BORDER_INTERIOR);
    CHECK(run(&v, buf, 40, 40, &o) == -1, "k 9");
    init(&v, 8, VVP_REF_BORDER_INTERIOR);
    CHECK(run(&v, buf, 23, 40, &o) == -1, "k 8, w 23 -> wd 2");
    CHECK(run(&v, buf, 24, 24, &o) == 0 && o.wd == 3 && o.hd == 3,
          "k 8, 24x24 -> 3x3");
    init(&v, 1, 2);
    CHECK(run(&v, buf, 40, 40, &o) == -1, "border 2");
    vvp_ref_init(&v, NULL);
    CHECK(v.cfg.k == 1 && v.cfg.border == VVP_REF_BORDER_INTERIOR &&
              v.theta == 90.0 && v.frames == 0,
          "init NULL cfg");
    c.k = 4;
    c.border = VVP_REF_BORDER_REFLECT101;
    c.kernel = VVP_REF_KERNEL_SOBEL;
    c.bins = VVP_REF_BINS_ROUND;
    vvp_ref_init(&v, &c);
    CHECK(v.cfg.k == 4 && v.cfg.border == 1 && v.theta == 90.0, "init cfg");
}

int main(void)
{
    test_stripes();
    test_angles();
    test_no_edges();
    test_smoothing();
    test_border();
    test_ties();
    test_rounding();
    test_decimation();
    test_bad_args();
    test_options();
    return th_done("test_vvp_ref");
}
