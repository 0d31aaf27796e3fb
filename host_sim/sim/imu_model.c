/* A real head IMU's errors; see imu_model.h and docs/scene.md "IMU model". */
#include "imu_model.h"

#include <math.h>
#include "dmath.h"
#include <string.h>

#include "rng.h"

#define PI 3.14159265358979323846
#define DPS (PI / 180.0) /* rad/s per deg/s */

int imu_model_parse(const char *s, imu_model_kind_t *kind)
{
    if (!strcmp(s, "basic")) {
        *kind = IMU_MODEL_BASIC;
    } else if (!strcmp(s, "icm20948")) {
        *kind = IMU_MODEL_ICM20948;
    } else if (!strcmp(s, "icm20948-raw")) {
        *kind = IMU_MODEL_ICM20948_RAW;
    } else {
        return -1;
    }
    return 0;
}

static double sym(uint64_t *r, double half)
{
    return half * (2.0 * rng_uniform(r) - 1.0);
}

void imu_model_init(imu_model_t *m, imu_model_kind_t kind, uint64_t seed, uint64_t salt)
{
    double bw = IMU_RATE_HZ / 2.0; /* white noise over the Nyquist band */
    int i;
    memset(m, 0, sizeof *m);
    m->kind = kind;
    m->rng = (seed + 0x1C3A20948ULL) * 0x9E3779B97F4A7C15ULL ^ salt;
    if (m->rng == 0) {
        m->rng = 1;
    }
    rng_u64(&m->rng);
    m->acc_sd = IMU_ACC_NOISE_UG * 1e-6 * IMU_G * sqrt(bw);
    m->gyro_sd = IMU_GYRO_NOISE_DPS * DPS * sqrt(bw);
    m->acc_lsb = IMU_G / IMU_ACC_LSB_PER_G;
    m->gyro_lsb = DPS / IMU_GYRO_LSB_PER_DPS;
    for (i = 0; i < 3; i++) {
        m->acc_sens[i] = sym(&m->rng, IMU_ACC_SENS_TOL);
        m->acc_off[i] = sym(&m->rng, IMU_ACC_OFFSET_MG * 1e-3 * IMU_G);
        m->acc_drift[i] = sym(&m->rng, IMU_ACC_DRIFT_MG_PER_C * 1e-3 * IMU_G);
        m->gyro_off[i] = sym(&m->rng, IMU_GYRO_OFFSET_DPS * DPS);
        m->gyro_drift[i] = sym(&m->rng, IMU_GYRO_DRIFT_DPS_PER_C * DPS);
    }
    for (i = 0; i < 3 && kind == IMU_MODEL_ICM20948; i++) {
        /* zeroed at rest at power-on: what is left is the mean of the
         * noise over the IMU_GYRO_CAL_S averaged (drawn after the rest, so
         * that both kinds are the same part otherwise) */
        m->gyro_off[i] = m->gyro_sd / sqrt(IMU_GYRO_CAL_S * IMU_RATE_HZ) * rng_gauss(&m->rng);
    }
}

double imu_model_quantise(double v, double lsb)
{
    double c = floor(v / lsb + 0.5);
    if (c > 32767.0) {
        c = 32767.0;
    } else if (c < -32768.0) {
        c = -32768.0;
    }
    return c * lsb;
}

void imu_model_apply(imu_model_t *m, double t, double f[3], double w[3])
{
    double temp = IMU_WARMUP_C * (1.0 - dm_exp(-(t > 0 ? t : 0) / IMU_WARMUP_S));
    int i;
    for (i = 0; i < 3; i++) {
        double a = (1.0 + m->acc_sens[i]) * f[i] + m->acc_off[i] + m->acc_drift[i] * temp +
                   m->acc_sd * rng_gauss(&m->rng);
        double g = w[i] + m->gyro_off[i] + m->gyro_drift[i] * temp +
                   m->gyro_sd * rng_gauss(&m->rng);
        f[i] = imu_model_quantise(a, m->acc_lsb);
        w[i] = imu_model_quantise(g, m->gyro_lsb);
    }
}
