/*
 * Fixed point vs double reference, both models, both gravity modes:
 *   - a still upright head for one hour: MSI stays 0 within 1e-3 %;
 *   - the lab's vertical test (0.2 Hz, 0.234 g RMS along y), 7200 s;
 *   - the roll/yaw-rich synthetic ride (host_sim/synthride), 25 min, with a
 *     30 Hz zero-order-held visual vertical that follows the true head roll.
 * Asserts max |MSI_fixed - MSI_double| <= 0.05 percentage points per model
 * and max |theta_g fixed - double| <= 0.05 deg, and prints the figures.
 */
#include <math.h>
#include <string.h>

#include "../host_sim/ref/engine.h"
#include "../host_sim/sim/synthride.h"
#include "harness.h"

#define PI 3.14159265358979323846

enum { SC_STILL, SC_VERTICAL, SC_RIDE };
static const char *sc_name[] = {"still head 3600 s", "vertical test 7200 s",
                                "synthetic ride 1500 s"};

typedef struct {
    double msi[2], theta, dv[2], msi_peak[2];
} maxdiff_t;

static double angdiff(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d > 180) d -= 360;
    if (d < -180) d += 360;
    return fabs(d);
}

static void run(int sc, int gravity, maxdiff_t *md)
{
    engine_t ef, ed;
    engine_opts_t o;
    engine_out_t of, od;
    synthride_t sr;
    synthride_opts_t so;
    double f[3] = {0, 9.81, 0}, w[3] = {0, 0, 0}, vv = 90.0;
    long k, n = sc == SC_STILL ? 360000 : sc == SC_VERTICAL ? 720000 : 150000;
    int j;

    memset(md, 0, sizeof *md);
    engine_opts_default(&o);
    o.gravity = gravity;
    engine_init(&ef, ENGINE_FIXED, &o);
    engine_init(&ed, ENGINE_DOUBLE, &o);
    synthride_opts_default(&so);
    so.drive_s = 1200;
    synthride_init(&sr, &so);
    for (k = 0; k < n; k++) {
        double t = 0.01 * (double)k;
        if (sc == SC_VERTICAL) {
            f[1] = 9.81 + 9.81 * sqrt(2.0) * 0.234 * sin(2 * PI * 0.2 * t);
        } else if (sc == SC_RIDE) {
            synthride_sample(&sr, t, f, w);
            if (k % 10 == 0 || k % 10 == 3 || k % 10 == 7) { /* ~30 Hz */
                double q[4], g[3];
                synthride_attitude(&sr, t, q);
                svc_ref_gravity(q, g);
                vv = floor(atan2(g[1], g[0]) * 180 / PI * 10 + 0.5) / 10;
            }
        }
        if (k == 0) {
            engine_start(&ef, f, vv);
            engine_start(&ed, f, vv);
        }
        engine_step(&ef, f, w, vv, &of);
        engine_step(&ed, f, w, vv, &od);
        for (j = 0; j < 2; j++) {
            double d = fabs(of.msi[j] - od.msi[j]);
            if (d > md->msi[j]) md->msi[j] = d;
            d = fabs(of.dv_norm[j] - od.dv_norm[j]);
            if (d > md->dv[j]) md->dv[j] = d;
            if (od.msi[j] > md->msi_peak[j]) md->msi_peak[j] = od.msi[j];
        }
        if (angdiff(of.theta_g, od.theta_g) > md->theta)
            md->theta = angdiff(of.theta_g, od.theta_g);
    }
    CHECK(engine_saturations(&ef) == 0, "%s: %u saturations", sc_name[sc],
          engine_saturations(&ef));
}

int main(void)
{
    int sc, gm;
    printf("  %-22s %-9s %12s %12s %12s %12s %11s\n", "scenario", "gravity",
           "MSI_SVC max", "|dMSI_SVC|", "MSI_VV max", "|dMSI_VV|", "|dtheta_g|");
    for (sc = 0; sc < 3; sc++) {
        for (gm = 0; gm < 2; gm++) {
            maxdiff_t md;
            char what[128];
            run(sc, gm, &md);
            printf("  %-22s %-9s %10.4f %% %10.2e %10.4f %% %10.2e %9.2e deg\n",
                   sc_name[sc], gm ? "gyro-only" : "cf", md.msi_peak[0],
                   md.msi[0], md.msi_peak[1], md.msi[1], md.theta);
            snprintf(what, sizeof what, "%s/%s MSI_SVC", sc_name[sc], gm ? "gyro" : "cf");
            CHECK(md.msi[0] <= 0.05, "%s: max |diff| %.3g pp > 0.05", what, md.msi[0]);
            snprintf(what, sizeof what, "%s/%s MSI_SVCVV", sc_name[sc], gm ? "gyro" : "cf");
            CHECK(md.msi[1] <= 0.05, "%s: max |diff| %.3g pp > 0.05", what, md.msi[1]);
            CHECK(md.theta <= 0.05, "%s/%s theta_g: max |diff| %.3g deg > 0.05",
                  sc_name[sc], gm ? "gyro" : "cf", md.theta);
            if (sc == SC_STILL) {
                CHECK(md.msi_peak[0] <= 1e-3 && md.msi_peak[1] <= 1e-3,
                      "still head: MSI peak %.3g / %.3g %% > 1e-3", md.msi_peak[0],
                      md.msi_peak[1]);
            } else {
                /* the scenario must actually provoke the model */
                CHECK(md.msi_peak[0] > 1.0, "%s: MSI only reached %.3g %%",
                      sc_name[sc], md.msi_peak[0]);
            }
        }
    }
    return th_done("test_parity");
}
