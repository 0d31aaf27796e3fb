/*
 * ISO 2631-1:1997 motion sickness dose value MSDV_z, fixed point, 100 Hz.
 *
 *   a_v  = f . g / 9.81          vertical specific force, m/s^2: the head
 *                                 IMU's f projected on the model's gravity
 *                                 "up" estimate (svc_output_t.g), i.e.
 *                                 world vertical (docs/msdv.md)
 *   a_w  = Wf(a_v)               ISO 2631-1 motion-sickness weighting
 *                                 (H_h H_l H_t H_s, K = 1): 4 biquads, each
 *                                 the bilinear transform pre-warped at its
 *                                 corners, in delta form (D = z - 1)
 *   dose = sum a_w^2 dt          m^2/s^3, dt = 10 ms
 *   MSDV_z = sqrt(dose)          m/s^1.5
 *
 * Delta-form transposed direct form II per section (k = 0..3):
 *   y = n2 x + s1;  s1 += n1 x - d1 y + s2;  s2 += n0 x - d0 y
 * Coefficients in Q0.32 (n2 unsigned, the rest signed int32, all < 1):
 * the products x * c of a Q10.21 signal land exactly in the states' wide
 * Q10.53 format (fx.h), so no state increment is ever rounded; the only
 * rounding is each section's output y (0.5 LSB), which reaches the output
 * through D^2 / den(D), a high-pass: not amplified by the poles near z = 1.
 * Coefficient word length and pole sensitivity: docs/msdv.md.
 *
 * Caller owns the msdv_t. No allocation, no I/O, no floating point.
 */
#ifndef MODEL_MSDV_H
#define MODEL_MSDV_H

#include <stdint.h>

#include "fx.h"

#define MSDV_NSEC 4
#define MSDV_DOSE_SHIFT 24 /* dose = sum a_w^2 (Q20.42) split at bit 24 */
#define MSDV_VALUE_FRAC 12 /* MSDV_z output: Q20.12 m/s^1.5 (uint32) */

/* One section's coefficients, Q0.32 (value = raw / 2^32). */
typedef struct {
    uint32_t n2;               /* [0, 1) */
    int32_t n1, n0, d1, d0;    /* (-0.5, 0.5) */
} msdv_sec_t;

/* The four sections, in cascade order: H_h (0.08 Hz), H_l (0.63 Hz),
 * H_t (0.25 Hz, Q 0.86), H_s (0.0625 Hz Q 0.80 over 0.1 Hz Q 0.80).
 * They equal round(2^32 x) of host_sim/ref/msdv_ref.c's double design
 * (checked by tests/test_msdv.c). */
extern const msdv_sec_t msdv_sections[MSDV_NSEC];

typedef struct {
    int64_t s[MSDV_NSEC][2]; /* Q10.53 m/s^2 (wide): delta-form states */
    int32_t a_w;             /* Q10.21 m/s^2: weighted vertical of the last step */
    uint64_t dose_hi;        /* sum a_w^2 / 2^24 in Q20.42: Q.18 (m/s^2)^2 x steps;
                                dose = dose_hi / 2^18 x 0.01 m^2/s^3.
                                Saturates at UINT64_MAX (counted) */
    uint32_t dose_lo;        /* the low 24 bits, [0, 2^24): the sum is exact */
    uint32_t sat;            /* saturation events (saturates) */
    uint8_t started;
} msdv_t;

/* Zero state; the first msdv_filter()/msdv_step() starts the filter at the
 * steady state for a constant input equal to its sample (no start-up
 * transient from the 9.81 m/s^2 of gravity). */
void msdv_init(msdv_t *m);

/* a_v = f . g / 9.81 in Q10.21 m/s^2 (f, g Q10.21; |g| = 9.81 as the
 * model's gravity estimators guarantee). Saturates (counted in *sat). */
int32_t msdv_vertical(const int32_t f[3], const int32_t g[3], uint32_t *sat);

/* One step of Wf on a_v (Q10.21 m/s^2); returns a_w (Q10.21 m/s^2) and
 * keeps it in m->a_w. Does not touch the dose. */
int32_t msdv_filter(msdv_t *m, int32_t a_v);

/* dose += a_w^2 (exact; saturates at its maximum, counted). */
void msdv_accumulate(msdv_t *m, int32_t a_w);

/* msdv_vertical + msdv_filter + msdv_accumulate; returns a_w. */
int32_t msdv_step(msdv_t *m, const int32_t f[3], const int32_t g[3]);

/* MSDV_z = sqrt(dose) in Q20.12 m/s^1.5, rounded (error below 0.5 LSB +
 * 0.4 LSB of the integer square root = 2.2e-4 m/s^1.5). At most 838,861
 * m/s^1.5 (dose_hi = UINT64_MAX), so it never clamps. Costs an integer
 * square root: call it when the value is reported, not every step. */
uint32_t msdv_value(const msdv_t *m);

static inline uint32_t msdv_saturations(const msdv_t *m) { return m->sat; }

#endif
