/*
 * Elementary functions that give the same bits on every x86-64 CPU, for the
 * synthetic world (ridegen's rides and renders, synthride) and msistudy's
 * statistics: SLEEF's scalar functions of 1.0 ULP (Debian libsleef-dev),
 * in place of glibc's libm.
 *
 * Why: glibc picks its sin, cos, tan, exp, log, atan, atan2, asin, acos
 * (and more) at load time by the CPU, an FMA build where the CPU has FMA
 * and AVX2; the variants differ in the last bit for some arguments, and a
 * rendered pixel then rounds the other way. ridegen's videos differed
 * between this machine and an x86-64 CPU without FMA (qemu-x86_64 -cpu
 * Nehalem): every case of tests/test_render_bytes.sh, so `make test` failed
 * there. SLEEF's scalar functions are plain C in the library, one build for
 * every CPU (tests/test_noavx2.sh compares ridegen's bytes natively and under
 * qemu-x86_64 -cpu Nehalem). sqrt, floor, ceil, fabs and fmod stay libm's:
 * IEEE exact. docs/scene.md, "Determinism".
 */
#ifndef HOST_SIM_SIM_DMATH_H
#define HOST_SIM_SIM_DMATH_H

#include <sleef.h>

static inline double dm_sin(double x) { return Sleef_sin_u10(x); }
static inline double dm_cos(double x) { return Sleef_cos_u10(x); }
static inline double dm_tan(double x) { return Sleef_tan_u10(x); }
static inline double dm_asin(double x) { return Sleef_asin_u10(x); }
static inline double dm_acos(double x) { return Sleef_acos_u10(x); }
static inline double dm_atan(double x) { return Sleef_atan_u10(x); }
static inline double dm_atan2(double y, double x) { return Sleef_atan2_u10(y, x); }
static inline double dm_exp(double x) { return Sleef_exp_u10(x); }
static inline double dm_log(double x) { return Sleef_log_u10(x); }
static inline double dm_log1p(double x) { return Sleef_log1p_u10(x); }
static inline double dm_tanh(double x) { return Sleef_tanh_u10(x); }
static inline double dm_erfc(double x) { return Sleef_erfc_u15(x); } /* 1.5 ULP */

#endif
