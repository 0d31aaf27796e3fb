/*
 * Double-precision reference of the ISO 2631-1 motion sickness dose value
 * (host only): the same discretised Wf weighting as model/msdv.c, with
 * exact (unquantised) coefficients, plus the analog |Wf(j 2 pi f)|.
 * docs/msdv.md has the definitions and the measured figures.
 *
 * Units: SI. Input: specific force f and the head-frame gravity "up"
 * vector g (m/s^2, |g| = 9.81); the weighted signal a_w in m/s^2; the dose
 * integral of a_w^2 dt in m^2/s^3; MSDV_z = sqrt(dose) in m/s^1.5.
 */
#ifndef HOST_SIM_REF_MSDV_REF_H
#define HOST_SIM_REF_MSDV_REF_H

#define MSDV_REF_NSEC 4
#define MSDV_REF_FS 100.0 /* Hz */

/* One biquad in delta form (Delta = z - 1, docs/msdv.md):
 *   H = (n2 D^2 + n1 D + n0) / (D^2 + d1 D + d0) */
typedef struct {
    double n2, n1, n0, d1, d0;
} msdv_ref_sec_t;

/* Wf parameters of ISO 2631-1:1997 Table 3 (motion sickness), Hz. */
#define MSDV_F1 0.08
#define MSDV_F2 0.63
#define MSDV_F4 0.25
#define MSDV_Q4 0.86
#define MSDV_F5 0.0625
#define MSDV_Q5 0.80
#define MSDV_F6 0.1
#define MSDV_Q6 0.80

typedef struct {
    msdv_ref_sec_t sec[MSDV_REF_NSEC]; /* msdv_ref_design() */
    double s[MSDV_REF_NSEC][2]; /* delta-form states (m/s^2) */
    double a_w;                 /* m/s^2, last output */
    double dose;                /* m^2/s^3: sum of a_w^2 dt */
    int started;
} msdv_ref_t;

/* The four sections (band-limiting high-pass f1, low-pass f2, the
 * transition low-pass f4/Q4, the upward step f5/Q5 over f6/Q6), each the
 * bilinear transform at 100 Hz pre-warped at its own corner frequencies. */
void msdv_ref_design(msdv_ref_sec_t sec[MSDV_REF_NSEC]);

/* |Wf(j 2 pi f)| of the analog weighting (K = 1). */
double msdv_ref_analog(double f_hz);
/* |H(e^{j 2 pi f / fs})| of the discretised cascade with coefficients sec. */
double msdv_ref_digital(const msdv_ref_sec_t sec[MSDV_REF_NSEC], double f_hz);

void msdv_ref_init(msdv_ref_t *m);
/* One 10 ms step of the weighting on the vertical specific force av
 * (m/s^2); the first call sets the steady state for a constant av. Returns
 * a_w. Does not accumulate the dose. */
double msdv_ref_filter(msdv_ref_t *m, double av);
/* Vertical specific force f . g / 9.81 (m/s^2). */
double msdv_ref_vertical(const double f[3], const double g[3]);
/* Projection, weighting and dose (+= a_w^2 dt); returns a_w. */
double msdv_ref_step(msdv_ref_t *m, const double f[3], const double g[3]);
/* MSDV_z = sqrt(dose), m/s^1.5. */
double msdv_ref_value(const msdv_ref_t *m);

#endif
