/*
 * The lab's published In1 numbers: vertical test, gyro-only gravity, n = 2,
 * SVC parameters. f = (0, 9.81 + 9.81 sqrt(2) 0.234 sin(2 pi 0.2 t_k), 0),
 * w = 0, t_k = 0.01 k; the MSI after step k is stamped t_k + 0.01, which is
 * the output of the step that consumes sample k + 1.
 */
#include "../host_sim/ref/engine.h"
#include "harness.h"

static const struct { double t, msi; } in1[] = {
    {60.0, 0.213036}, {600.0, 14.333333}, {1800.0, 50.562003}, {7200.0, 70.989271}};

static void run(engine_kind_t kind, double tol)
{
    engine_t e;
    engine_opts_t o;
    engine_out_t out;
    double f[3] = {0, 9.81, 0}, w[3] = {0, 0, 0};
    long k, next = 0;
    engine_opts_default(&o);
    o.gravity = SVC_GRAVITY_GYRO_ONLY;
    CHECK(engine_init(&e, kind, &o) == 0, "init");
    CHECK(engine_start(&e, f, 90.0) == 0, "start");
    for (k = 0; k <= 720000 && next < 4; k++) {
        double t = 0.01 * (double)k;
        f[1] = 9.81 + 9.81 * sqrt(2.0) * 0.234 * sin(2.0 * 3.14159265358979323846 * 0.2 * t);
        engine_step(&e, f, w, 90.0, &out);
        if (k == lround(in1[next].t * 100.0)) {
            char what[96];
            snprintf(what, sizeof what, "%s MSI_SVC at %.0f s",
                     kind == ENGINE_FIXED ? "fixed" : "double", in1[next].t);
            printf("  %-28s %10.6f %% (In1 %10.6f, diff %+.2e)\n", what,
                   out.msi[SVC_MODEL_SVC], in1[next].msi,
                   out.msi[SVC_MODEL_SVC] - in1[next].msi);
            CHECK_NEAR(out.msi[SVC_MODEL_SVC], in1[next].msi, tol, what);
            next++;
        }
    }
    CHECK(next == 4, "all four checkpoints reached");
    CHECK(engine_saturations(&e) == 0, "no saturation (%u)", engine_saturations(&e));
}

int main(void)
{
    run(ENGINE_DOUBLE, 1e-3);
    run(ENGINE_FIXED, 0.05);
    return th_done("test_in1");
}
