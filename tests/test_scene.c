/*
 * Tests of the synthetic head-camera scenes (host_sim/sim/scene.c): determinism,
 * the roll sign convention (world verticals at theta_g, text lines at
 * theta_g - 90), coverage of the corners at strong rolls, panning, and
 * argument checks; the exact-area renderer against the supersampled one it
 * replaced (scene_ref.c), pixel by pixel; bands of rows against whole frames.
 *
 * Edge orientation is measured as docs/vvp.md does it: Sobel gx, gr on the
 * frame, edge angle atan2(gx, gr) folded to [0, 180), a magnitude-weighted
 * histogram of 1-degree bins (bin d = angles rounding to d), its peak.
 */
#include "harness.h"
#include "../host_sim/sim/scene.h"
#include "../host_sim/sim/scene_ref.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

/* peak of the magnitude-weighted edge-angle histogram, in degrees */
static int edge_peak(const uint8_t *img, int w, int h, size_t stride)
{
    double hist[180];
    int r, c, d, best = 0;
    memset(hist, 0, sizeof hist);
    for (r = 1; r < h - 1; r++) {
        const uint8_t *a = img + (size_t)(r - 1) * stride;
        const uint8_t *m = img + (size_t)r * stride;
        const uint8_t *b = img + (size_t)(r + 1) * stride;
        for (c = 1; c < w - 1; c++) {
            double gx = (a[c + 1] + 2.0 * m[c + 1] + b[c + 1]) -
                        (a[c - 1] + 2.0 * m[c - 1] + b[c - 1]);
            double gr = (b[c - 1] + 2.0 * b[c] + b[c + 1]) -
                        (a[c - 1] + 2.0 * a[c] + a[c + 1]);
            double mag = sqrt(gx * gx + gr * gr), ang;
            if (mag == 0.0)
                continue;
            ang = atan2(gx, gr) * 180.0 / 3.14159265358979323846;
            if (ang < 0.0)
                ang += 180.0;
            d = (int)floor(ang + 0.5);
            if (d >= 180)
                d -= 180;
            hist[d] += mag;
        }
    }
    for (d = 1; d < 180; d++)
        if (hist[d] > hist[best])
            best = d;
    return best;
}

/* |a - b| between two angles on the 180-degree circle */
static double fold_diff(double a, double b)
{
    double d = fmod(fabs(a - b), 180.0);
    return d > 90.0 ? 180.0 - d : d;
}

static double block_var(const uint8_t *img, size_t stride, int r0, int c0, int n)
{
    double s = 0.0, s2 = 0.0;
    int r, c;
    for (r = r0; r < r0 + n; r++)
        for (c = c0; c < c0 + n; c++) {
            double v = img[(size_t)r * stride + (size_t)c];
            s += v;
            s2 += v * v;
        }
    s /= (double)n * n;
    return s2 / ((double)n * n) - s * s;
}

static uint8_t *render(const scene_opts_t *o)
{
    uint8_t *img = malloc((size_t)o->width * (size_t)o->height);
    if (img && scene_render(o, img, (size_t)o->width) != 0) {
        free(img);
        return NULL;
    }
    return img;
}

static void test_determinism(void)
{
    scene_opts_t o;
    uint8_t *a, *b;
    int k;
    scene_opts_default(&o);
    o.width = 320;
    o.height = 240;
    o.theta_g = 104.0;
    for (k = 0; k < 2; k++) {
        o.kind = k ? SCENE_TABLET : SCENE_ROOM;
        o.seed = 7;
        a = render(&o);
        b = render(&o);
        CHECK(a && b, "render kind %d", o.kind);
        if (a && b)
            CHECK(memcmp(a, b, 320 * 240) == 0, "kind %d: same opts, same bytes", o.kind);
        free(b);
        o.seed = 8;
        b = render(&o);
        CHECK(b != NULL, "render seed 8");
        if (a && b)
            CHECK(memcmp(a, b, 320 * 240) != 0, "kind %d: other seed, other bytes", o.kind);
        free(a);
        free(b);
    }
}

/* world up (0, 1) appears along (cos t, sin t) in (x right, y up) */
static void test_mapping(void)
{
    scene_opts_t o;
    const double th[] = {40.0, 60.0, 90.0, 120.0, 140.0};
    int i, k;
    scene_opts_default(&o);
    for (k = 0; k < 2; k++) {
        o.kind = k ? SCENE_TABLET : SCENE_ROOM;
        for (i = 0; i < 5; i++) {
            double t = th[i] * 3.14159265358979323846 / 180.0, x0, y0, x1, y1, x2, y2, l;
            o.theta_g = th[i];
            o.shift = 0.75;
            CHECK(scene_pixel_to_world(&o, 320.0, 240.0, &x0, &y0) == 0, "map");
            /* one pixel along (cos t, sin t): col + cos t, row - sin t */
            scene_pixel_to_world(&o, 320.0 + cos(t), 240.0 - sin(t), &x1, &y1);
            l = hypot(x1 - x0, y1 - y0);
            CHECK_NEAR(x0, 0.75, 1e-12, "image centre shows (shift, 0): x");
            CHECK_NEAR(y0, 0.0, 1e-12, "image centre shows (shift, 0): y");
            CHECK_NEAR((x1 - x0) / l, 0.0, 1e-12, "image dir theta_g is world up: x");
            CHECK_NEAR((y1 - y0) / l, 1.0, 1e-12, "image dir theta_g is world up: y");
            /* image rows downward (row + 1) never point up in the world */
            scene_pixel_to_world(&o, 320.0, 241.0, &x2, &y2);
            CHECK(y2 - y0 < 0.0 || th[i] == 0.0, "row + 1 goes down in the world");
        }
    }
}

static void test_orientation(void)
{
    scene_opts_t o;
    const double th[] = {60.0, 90.0, 120.0};
    uint64_t seed;
    int i;
    scene_opts_default(&o);
    o.width = 320;
    o.height = 240;
    o.clutter = 0.0;
    o.noise = 0.0;
    for (seed = 1; seed <= 3; seed++)
        for (i = 0; i < 3; i++) {
            uint8_t *img;
            int pk;
            o.seed = seed;
            o.theta_g = th[i];
            o.kind = SCENE_ROOM;
            img = render(&o);
            CHECK(img != NULL, "render room");
            if (!img)
                continue;
            pk = edge_peak(img, o.width, o.height, (size_t)o.width);
            CHECK(fold_diff(pk, th[i]) <= 2.0, "room seed %u theta_g %g: edge peak %d",
                  (unsigned)seed, th[i], pk);
            free(img);

            o.kind = SCENE_TABLET;
            img = render(&o);
            CHECK(img != NULL, "render tablet");
            if (!img)
                continue;
            pk = edge_peak(img, o.width, o.height, (size_t)o.width);
            CHECK(fold_diff(pk, th[i] - 90.0) <= 3.0,
                  "tablet seed %u theta_g %g: edge peak %d, want %g", (unsigned)seed,
                  th[i], pk, fmod(th[i] + 90.0, 180.0));
            free(img);
        }
    /* with the default clutter and noise the room still points at theta_g */
    scene_opts_default(&o);
    o.width = 320;
    o.height = 240;
    for (i = 0; i < 3; i++) {
        uint8_t *img;
        o.theta_g = th[i] + 3.0;
        img = render(&o);
        CHECK(img != NULL, "render");
        if (img) {
            int pk = edge_peak(img, o.width, o.height, (size_t)o.width);
            CHECK(fold_diff(pk, o.theta_g) <= 2.0, "default room theta_g %g: peak %d",
                  o.theta_g, pk);
        }
        free(img);
    }
}

static void test_coverage(void)
{
    scene_opts_t o;
    const double th[] = {40.0, 140.0};
    const double sh[] = {0.0, -1234.5, 98765.25};
    int i, j, k, kind;
    scene_opts_default(&o);
    o.width = 1000;
    o.height = 400;
    o.noise = 0.0;
    o.clutter = 0.0;
    for (kind = 0; kind < 2; kind++)
        for (i = 0; i < 2; i++)
            for (j = 0; j < 3; j++) {
                uint8_t *img;
                o.kind = kind;
                o.theta_g = th[i];
                o.shift = sh[j];
                img = render(&o);
                CHECK(img != NULL, "render");
                if (!img)
                    continue;
                for (k = 0; k < 4; k++) {
                    int r0 = (k & 1) ? o.height - 16 : 0;
                    int c0 = (k & 2) ? o.width - 16 : 0;
                    double v = block_var(img, (size_t)o.width, r0, c0, 16);
                    /* textured surface, not an empty constant corner */
                    CHECK(v > 0.5, "kind %d theta %g shift %g corner %d: var %g", kind,
                          th[i], sh[j], k, v);
                }
                free(img);
            }
}

/* panning by a whole number of pixels moves the picture by that many columns */
static void test_pan(void)
{
    scene_opts_t o;
    uint8_t *a, *b;
    int r, c, same = 0, n = 0, kind;
    for (kind = 0; kind < 2; kind++) {
        scene_opts_default(&o);
        o.width = 320;
        o.height = 240;
        o.noise = 0.0;
        o.kind = kind;
        o.shift = 0.5;
        a = render(&o);
        o.shift = 0.5 + 20.0 * (kind == SCENE_ROOM ? 3.0 : 1.0) / o.height;
        b = render(&o);
        CHECK(a && b, "render");
        if (a && b) {
            same = n = 0;
            CHECK(memcmp(a, b, 320 * 240) != 0, "shift changes the picture");
            for (r = 0; r < o.height; r++)
                for (c = 0; c < o.width - 20; c++) {
                    n++;
                    same += abs(a[r * o.width + c + 20] - b[r * o.width + c]) <= 1;
                }
            CHECK(same >= 0.995 * n, "kind %d: pan by 20 px: %d of %d pixels match", kind,
                  same, n);
        }
        free(a);
        free(b);
    }
}

static void test_noise_and_stride(void)
{
    scene_opts_t o;
    uint8_t *a, *b, *big;
    double s = 0.0, s2 = 0.0;
    int i, r, ok = 1;
    scene_opts_default(&o);
    o.width = 200;
    o.height = 150;
    o.noise = 0.0;
    a = render(&o);
    o.noise = 5.0;
    b = render(&o);
    CHECK(a && b, "render");
    if (a && b) {
        for (i = 0; i < 200 * 150; i++) {
            double d = (double)b[i] - a[i];
            s += d;
            s2 += d * d;
        }
        s /= 200 * 150;
        CHECK(fabs(s) < 0.2, "noise mean %g", s);
        CHECK_NEAR(sqrt(s2 / (200 * 150) - s * s), 5.0, 0.4, "noise std-dev");
    }
    /* stride larger than width: padding untouched, rows identical */
    big = malloc(150 * 256);
    if (big) {
        memset(big, 0xAB, 150 * 256);
        CHECK(scene_render(&o, big, 256) == 0, "stride 256");
        for (r = 0; r < 150; r++) {
            if (b && memcmp(big + r * 256, b + r * 200, 200) != 0)
                ok = 0;
            for (i = 200; i < 256; i++)
                if (big[r * 256 + i] != 0xAB)
                    ok = 0;
        }
        CHECK(ok, "stride: same rows, padding untouched");
    }
    free(big);
    free(a);
    free(b);
}

static void test_bad_args(void)
{
    scene_opts_t o;
    uint8_t img[64 * 64];
    double x, y;
    scene_opts_default(&o);
    o.width = 64;
    o.height = 64;
    CHECK(scene_render(&o, img, 64) == 0, "good args");
    CHECK(scene_render(NULL, img, 64) == -1, "NULL opts");
    CHECK(scene_render(&o, NULL, 64) == -1, "NULL img");
    CHECK(scene_render(&o, img, 63) == -1, "stride < width");
    o.width = 0;
    CHECK(scene_render(&o, img, 64) == -1, "width 0");
    o.width = 64;
    o.height = -3;
    CHECK(scene_render(&o, img, 64) == -1, "height < 0");
    o.height = 64;
    o.kind = 7;
    CHECK(scene_render(&o, img, 64) == -1, "bad kind");
    o.kind = SCENE_ROOM;
    o.theta_g = NAN;
    CHECK(scene_render(&o, img, 64) == -1, "theta NaN");
    o.theta_g = 90.0;
    o.clutter = 1.5;
    CHECK(scene_render(&o, img, 64) == -1, "clutter > 1");
    o.clutter = -0.1;
    CHECK(scene_render(&o, img, 64) == -1, "clutter < 0");
    o.clutter = 0.3;
    o.noise = -1.0;
    CHECK(scene_render(&o, img, 64) == -1, "noise < 0");
    o.noise = INFINITY;
    CHECK(scene_render(&o, img, 64) == -1, "noise inf");
    o.noise = 2.0;
    o.shift = INFINITY;
    CHECK(scene_render(&o, img, 64) == -1, "shift inf");
    CHECK(scene_pixel_to_world(&o, 1.0, 1.0, &x, &y) == -1, "map: shift inf");
    o.shift = 0.0;
    CHECK(scene_pixel_to_world(&o, 1.0, 1.0, NULL, &y) == -1, "map: NULL out");
    CHECK(scene_pixel_to_world(NULL, 1.0, 1.0, &x, &y) == -1, "map: NULL opts");
}

/* The renderer against the supersampled reference on a handful of
 * noise-free 320x128 frames (room at rolls 45..130 and pans, tablet pages
 * at 60..104): the two differ only in how edges are antialiased (exact pixel
 * area against 16 point samples, so up to 1/32 of an edge's contrast before
 * the blur, more where a 3-pixel word stroke's samples happen to miss),
 * the lighting octave's interpolation (< 0.25 gray) and which of a table and
 * a rail is in front where they cross. Bounds: the figures measured when
 * the renderer was written (room max 8, mean 0.26; tablet max 9, mean
 * 0.76), with some room: docs/scene.md. */
static void test_vs_reference(void)
{
    static const double th[2][4] = {{45.0, 75.0, 104.0, 130.0}, {60.0, 75.0, 90.0, 104.0}};
    static const double max_ok[2] = {10.0, 12.0}, mean_ok[2] = {0.4, 1.0};
    enum { W = 320, H = 128 };
    static uint8_t a[W * H], b[W * H];
    int k, i, j;
    for (k = 0; k < 2; k++) {
        int mx = 0;
        double mean = 0.0;
        for (i = 0; i < 4; i++) {
            scene_opts_t o;
            scene_opts_default(&o);
            o.width = W;
            o.height = H;
            o.kind = k ? SCENE_TABLET : SCENE_ROOM;
            o.theta_g = th[k][i];
            o.shift = 0.37 * i;
            o.seed = (uint64_t)(1 + i);
            o.noise = 0.0;
            CHECK(scene_render_ref(&o, a, W) == 0 && scene_render(&o, b, W) == 0, "render");
            for (j = 0; j < W * H; j++) {
                int d = abs((int)a[j] - (int)b[j]);
                mx = d > mx ? d : mx;
                mean += d;
            }
        }
        mean /= 4.0 * W * H;
        printf("  %s vs supersampled reference, 4 frames 320x128: max |diff| %d, mean %.3f gray\n",
               k ? "tablet" : "room  ", mx, mean);
        CHECK(mx <= max_ok[k], "%s: max |diff| %d <= %g", k ? "tablet" : "room", mx, max_ok[k]);
        CHECK(mean <= mean_ok[k], "%s: mean |diff| %.3f <= %g", k ? "tablet" : "room", mean,
              mean_ok[k]);
    }
}

/* scene_render_rows gives the same bytes as the same rows of the frame */
static void test_rows(void)
{
    enum { W = 120, H = 50 };
    static const int band[][2] = {{0, 1}, {0, 10}, {1, 3}, {20, 7}, {47, 3}, {49, 1}, {0, H}};
    static uint8_t full[W * H], part[W * H];
    int k, i;
    for (k = 0; k < 2; k++) {
        scene_opts_t o;
        scene_opts_default(&o);
        o.width = W;
        o.height = H;
        o.kind = k ? SCENE_TABLET : SCENE_ROOM;
        o.theta_g = 104.0;
        o.shift = -2.5;
        CHECK(scene_render(&o, full, W) == 0, "full frame");
        for (i = 0; i < (int)(sizeof band / sizeof band[0]); i++) {
            memset(part, 0, sizeof part);
            CHECK(scene_render_rows(&o, band[i][0], band[i][1], part, W) == 0, "band");
            CHECK(memcmp(part, full + band[i][0] * W, (size_t)band[i][1] * W) == 0,
                  "kind %d rows %d..%d equal the frame's", k, band[i][0],
                  band[i][0] + band[i][1] - 1);
        }
        CHECK(scene_render_rows(&o, -1, 2, part, W) == -1, "row0 < 0");
        CHECK(scene_render_rows(&o, 0, 0, part, W) == -1, "no rows");
        CHECK(scene_render_rows(&o, 45, 6, part, W) == -1, "rows past the bottom");
    }
}

static void test_speed(void)
{
    scene_opts_t o;
    uint8_t *img;
    clock_t t0;
    double dt;
    scene_opts_default(&o);
    o.width = 1000;
    o.height = 400;
    o.theta_g = 75.0;
    img = malloc(1000 * 400);
    if (!img)
        return;
    t0 = clock();
    CHECK(scene_render(&o, img, 1000) == 0, "render 1000x400");
    dt = (double)(clock() - t0) / CLOCKS_PER_SEC;
    /* a figure, not a test: timing is never asserted */
    printf("  1000x400 room frame rendered in %.3f s (CPU)\n", dt);
    free(img);
}

int main(void)
{
    test_determinism();
    test_mapping();
    test_orientation();
    test_coverage();
    test_pan();
    test_noise_and_stride();
    test_bad_args();
    test_vs_reference();
    test_rows();
    test_speed();
    return th_done("test_scene");
}
