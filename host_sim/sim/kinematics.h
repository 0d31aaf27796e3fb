/*
 * Head kinematics for the synthetic rides (host only, double): the IMU's
 * view of a head attitude q (unit quaternion head -> world, world y up).
 */
#ifndef HOST_SIM_KINEMATICS_H
#define HOST_SIM_KINEMATICS_H

#include <stdint.h>

#include "../ref/svc_ref.h"
#include "rng.h"

/* The random part of a synthetic ride: 12 phases and amplitudes of the
 * head-motion components, the IMU's constant biases, and the stream that
 * drew them and draws the sensor noise. */
typedef struct {
    double ph[12], amp[12]; /* rad; relative amplitudes 0.5 .. 1.5 */
    double bias_f[3];       /* m/s^2, up to +-0.05 x noise */
    double bias_w[3];       /* rad/s, up to +-0.003 x noise */
    uint64_t rng;           /* xorshift64* state, non-zero */
} kin_random_t;

/* Draw them from seed (any value) and a per-generator salt; noise scales
 * the biases (1 realistic, 0 none). */
static inline void kin_random_init(kin_random_t *k, uint64_t seed, uint64_t salt, double noise)
{
    int i;
    k->rng = seed * 0x9E3779B97F4A7C15ULL + salt;
    if (k->rng == 0) {
        k->rng = 1;
    }
    for (i = 0; i < 12; i++) {
        k->ph[i] = 2.0 * 3.14159265358979323846 * rng_uniform(&k->rng);
        k->amp[i] = 0.5 + rng_uniform(&k->rng);
    }
    for (i = 0; i < 3; i++) {
        k->bias_f[i] = noise * 0.05 * (2.0 * rng_uniform(&k->rng) - 1.0);
        k->bias_w[i] = noise * 0.003 * (2.0 * rng_uniform(&k->rng) - 1.0);
    }
}

/* Add the IMU's bias and white noise (0.03 m/s^2, 0.004 rad/s rms, x noise)
 * to an ideal sample. */
static inline void kin_imu_errors(kin_random_t *k, double noise, double f[3], double w[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        f[i] += k->bias_f[i] + noise * 0.03 * rng_gauss(&k->rng);
        w[i] += k->bias_w[i] + noise * 0.004 * rng_gauss(&k->rng);
    }
}

/* Body rate w = 2 vec(q* dq/dt), rad/s, from the attitudes q0 at t - h/2
 * and q1 at t + h/2 (central difference) and q at t. */
static inline void kin_body_rate(const double q[4], const double q0[4], const double q1[4],
                                 double h, double w[3])
{
    double dq[4], qc[4] = {q[0], -q[1], -q[2], -q[3]}, r4[4];
    int i;
    for (i = 0; i < 4; i++) {
        dq[i] = (q1[i] - q0[i]) / h;
    }
    svc_ref_qmul(qc, dq, r4);
    for (i = 0; i < 3; i++) {
        w[i] = 2 * r4[i + 1];
    }
}

/* Specific force in the head frame, f = R^T (a + g_up) = q* (a + g) q, for
 * the world acceleration a (m/s^2). */
static inline void kin_specific_force(const double q[4], const double a[3], double f[3])
{
    double qc[4] = {q[0], -q[1], -q[2], -q[3]}, p4[4], r4[4];
    int i;
    p4[0] = 0;
    p4[1] = a[0];
    p4[2] = a[1] + 9.81;
    p4[3] = a[2];
    svc_ref_qmul(qc, p4, r4);
    svc_ref_qmul(r4, q, r4);
    for (i = 0; i < 3; i++) {
        f[i] = r4[i + 1];
    }
}

#endif
