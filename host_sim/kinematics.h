/*
 * Head kinematics for the synthetic rides (host only, double): the IMU's
 * view of a head attitude q (unit quaternion head -> world, world y up).
 */
#ifndef HOST_SIM_KINEMATICS_H
#define HOST_SIM_KINEMATICS_H

#include "ref/svc_ref.h"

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
