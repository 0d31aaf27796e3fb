/*
 * make bench: ns per 100 Hz step for both models together (one svc_step /
 * svc_ref_step runs the SVC and the SVC-VV), fixed point and double, on the
 * synthetic ride (inputs precomputed, so only the model is timed). Prints
 * figures; asserts nothing (timing is not a test).
 */
#include <stdio.h>
#include <time.h>

#include "../ref/engine.h"
#include "../sim/synthride.h"

#define N 200000

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static svc_input_t fin[N];
static double fd[N][3], wd[N][3];

int main(void)
{
    synthride_t s;
    synthride_opts_t so;
    svc_params_t p;
    svc_ref_params_t rp;
    svc_t m;
    svc_ref_t r;
    svc_output_t o;
    svc_ref_out_t ro;
    double t0, best_fx = 1e9, best_d = 1e9, sink = 0;
    long k;
    int rep, i;
    uint32_t sat = 0;

    synthride_opts_default(&so);
    synthride_init(&s, &so);
    for (k = 0; k < N; k++) {
        synthride_sample(&s, 0.01 * k, fd[k], wd[k]);
        for (i = 0; i < 3; i++) {
            fin[k].f[i] = fxc_from(fd[k][i], FX_ACC_FRAC, &sat);
            fin[k].w[i] = fxc_from(wd[k][i], FX_RATE_FRAC, &sat);
        }
        fin[k].theta_vv = 90 << FX_DEG_FRAC;
    }
    svc_params_default(&p);
    svc_ref_params_default(&rp);
    for (rep = 0; rep < 5; rep++) {
        svc_init(&m, &p);
        svc_start(&m, fin[0].f, fin[0].theta_vv);
        t0 = now();
        for (k = 0; k < N; k++) {
            svc_step(&m, &fin[k], &o);
        }
        t0 = (now() - t0) / N * 1e9;
        if (t0 < best_fx) best_fx = t0;
        sink += o.msi[0];
        svc_ref_init(&r, &rp);
        svc_ref_start(&r, fd[0], 90);
        t0 = now();
        for (k = 0; k < N; k++) {
            svc_ref_step(&r, fd[k], wd[k], 90, &ro);
        }
        t0 = (now() - t0) / N * 1e9;
        if (t0 < best_d) best_d = t0;
        sink += ro.msi[0];
    }
    printf("bench_model: %d steps of the synthetic ride, best of 5 runs, both models per step\n", N);
    printf("  fixed point (model/svc.c)     %8.1f ns/step\n", best_fx);
    printf("  double reference (host only) %8.1f ns/step\n", best_d);
    printf("  (checksum %.3f)\n", sink);
    return 0;
}
