/*
 * make bench: ns per frame of the visual-vertical predictor on a rendered
 * 1000x400 room (host_sim/sim/scene.c), integer (model/vvp.c, streamed row by
 * row) and double reference, at k = 1, 2, 4, 8; and ns per decimated pixel.
 * Prints figures; asserts nothing. --pgm FILE also writes the rendered frame
 * (binary PGM), for host_sim/bench/bench_opencv.py to time the OpenCV float
 * pipeline on the same frame.
 */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "../ref/vvp_ref.h"
#include "../sim/scene.h"
#include "../../model/vvp.h"

#define W 1000
#define H 400
#define REPS 20

static uint8_t img[H][W];
static vvp_t v;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); /* CPU time: the machine may be shared */
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    scene_opts_t o;
    int k;
    double sink = 0;
    scene_opts_default(&o);
    o.width = W;
    o.height = H;
    o.theta_g = 97;
    scene_render(&o, &img[0][0], W);
    if (argc == 3 && strcmp(argv[1], "--pgm") == 0) {
        FILE *f = fopen(argv[2], "wb");
        if (!f || fprintf(f, "P5\n%d %d\n255\n", W, H) < 0 ||
            fwrite(img, 1, sizeof img, f) != sizeof img || fclose(f) != 0) {
            fprintf(stderr, "bench_vvp: cannot write %s\n", argv[2]);
            return 1;
        }
    } else if (argc != 1) {
        fprintf(stderr, "usage: bench_vvp [--pgm FILE]\n");
        return 2;
    }
    printf("bench_vvp: %dx%d rendered room, best of %d frames\n", W, H, REPS);
    printf("  %-3s %14s %18s %16s\n", "k", "fixed ns/frame", "fixed ns/dec.pixel", "double ns/frame");
    for (k = 1; k <= 8; k *= 2) {
        vvp_config_t c;
        vvp_ref_t r;
        vvp_ref_cfg_t rc;
        vvp_result_t fo;
        vvp_ref_out_t ro;
        double best = 1e30, bestd = 1e30, t;
        int i;
        vvp_config_default(&c, W, H);
        c.k = (uint8_t)k;
        vvp_init(&v, &c);
        rc.k = k;
        rc.border = VVP_REF_BORDER_INTERIOR;
        rc.kernel = VVP_REF_KERNEL_SOBEL;
        rc.bins = VVP_REF_BINS_ROUND;
        vvp_ref_init(&r, &rc);
        for (i = 0; i < REPS; i++) {
            t = now();
            vvp_frame(&v, &img[0][0], W, &fo);
            t = now() - t;
            if (t < best) best = t;
            t = now();
            vvp_ref_frame(&r, &img[0][0], W, H, W, &ro);
            t = now() - t;
            if (t < bestd) bestd = t;
        }
        sink += fo.theta + ro.theta;
        printf("  %-3d %14.0f %18.1f %16.0f\n", k, best * 1e9,
               best * 1e9 / ((double)(W / k) * (double)(H / k)), bestd * 1e9);
    }
    printf("  (checksum %.3f)\n", sink);
    return 0;
}
