/*
 * Head orientation helpers for the model: unit quaternions in Q2.30, the
 * complementary filter that tracks gravity in the head frame, and the
 * gyro-only gravity integrator. No floating point, no I/O.
 *
 * Quaternion q = (w, x, y, z) maps head-frame vectors to the world frame:
 * v_world = q v_head q*. The world frame has y up, like an upright head, so
 * gravity ("up", as the paper's g) in the head frame is 9.81 R(q)^T (0,1,0).
 */
#ifndef MODEL_ORIENT_H
#define MODEL_ORIENT_H

#include <stdint.h>

/* Hamilton product r = a (x) b, Q2.30 in and out, rounded. r may alias. */
void orient_qmul(const int32_t a[4], const int32_t b[4], int32_t r[4]);

/* q / |q| in place (Q2.30). A zero quaternion becomes identity and counts
 * one saturation event. */
void orient_qnormalize(int32_t q[4], uint32_t *sat);

/* The rotation matrix of unit q, Q2.30: v_world = R v_head. */
void orient_qmatrix(const int32_t q[4], int32_t r[3][3]);

/* Smallest rotation taking the direction of f (any scale, non-zero) to
 * world up (0, 1, 0). f exactly down gives a half turn about x. */
void orient_q_from_up(const int32_t f[3], int32_t q[4], uint32_t *sat);

/* Head-frame gravity (up) of attitude q: 9.81 R(q)^T (0,1,0), Q10.21. */
void orient_gravity(const int32_t q[4], int32_t g[3]);

/*
 * One complementary-filter step (Wetzstein's formulation):
 *   1. gyro: q <- normalise(q + dt/2 q (x) (0, w))   (forward Euler)
 *   2. tilt: u = R(q) f; rotate q, in the world frame, by alpha * phi about
 *      the axis u x up, phi = angle(u, up); normalise.
 * w: Q8.23 rad/s; f: Q10.21 m/s^2; k_dt: dt in Q0.32; alpha: Q8.24 in
 * [0, 1]. Returns 1 when the tilt step was skipped because |f| < 1 m/s^2
 * (no usable direction), else 0.
 */
int orient_cf_step(int32_t q[4], const int32_t w[3], const int32_t f[3],
                   uint32_t k_dt, int32_t alpha, uint32_t *sat);

/* One gyro-only step on a wide Q10.53 gravity vector:
 * g <- 9.81 n(g + dt g x w), n() = normalisation. w: Q8.23 rad/s. */
void orient_gyro_step(int64_t g[3], const int32_t w[3], uint32_t k_dt,
                      uint32_t *sat);

/* Per-step rotation angle w * dt, Q2.30 rad, from w in Q8.23 rad/s. */
void orient_step_angle(const int32_t w[3], uint32_t k_dt, int32_t a[3],
                       uint32_t *sat);

/* Wide increment for d v/dt = v x w over one step: inc = v x (w dt), with
 * v in Q10.21 and a = w dt in Q2.30; result in Q10.53. */
void orient_cross_inc(const int32_t v[3], const int32_t a[3], int64_t inc[3],
                      uint32_t *sat);

#endif
