/*
 * Deterministic synthetic IMU ride (host only): a vehicle slaloming at up to
 * 1.5 m/s with alternating 1.25 m-radius turns, a passenger's head that
 * leans into the lateral acceleration, nods with the longitudinal one, and
 * makes its own roll/pitch/yaw movements (smooth seeded noise plus
 * occasional large glances), measured by a head IMU at 100 Hz with white
 * noise and a constant bias. Kinematically consistent: w is the body rate of
 * the head attitude and f = R^T (a + g_up) in the head frame.
 *
 * This is the built-in example ride of `make demo` and the roll/yaw-rich
 * ride of the parity tests; the full ride generator of the paper's study
 * (room, camera) is a later tool.
 */
#ifndef HOST_SIM_SYNTHRIDE_H
#define HOST_SIM_SYNTHRIDE_H

#include <stdint.h>

#include "head.h"

typedef struct {
    uint64_t seed;     /* any value; same seed, same ride */
    double drive_s;    /* seconds of slalom driving, then stopped */
    double noise;      /* sensor noise scale: 1 = realistic, 0 = none */
} synthride_opts_t;

typedef struct {
    synthride_opts_t o;
    head_random_t rnd; /* head-motion phases and amplitudes, IMU biases, noise stream */
    long hc_n;         /* heading cache: grid index and heading (rad) */
    double hc_psi, hc_psi_prev; /* at hc_n and hc_n - 1 */
} synthride_t;

void synthride_opts_default(synthride_opts_t *o);
void synthride_init(synthride_t *s, const synthride_opts_t *o);
/* Sample at time t (s): specific force f (m/s^2) and rate w (rad/s) in the
 * head frame. Call with increasing t (the noise stream advances). */
void synthride_sample(synthride_t *s, double t, double f[3], double w[3]);
/* The noise-free head attitude at t (unit quaternion head -> world).
 * Mutates only a heading cache. */
void synthride_attitude(synthride_t *s, double t, double q[4]);

#endif
