/*
 * SI <-> fixed-point conversions for recorded values on the host: a double
 * in SI units to the model's Q formats (model/fx.h: FX_ACC_FRAC for m/s^2,
 * FX_RATE_FRAC for rad/s, FX_DEG_FRAC for degrees ...) and back. Used by
 * the replay port (host_sim/replay/replay.c), the emulator's replay generator and
 * the engine, so that every path rounds a recording the same way.
 */
#ifndef HOST_SIM_IO_FXCONV_H
#define HOST_SIM_IO_FXCONV_H

#include <stdint.h>

/* v * 2^frac rounded to nearest (ties away from zero), clamped to int32;
 * a clamp (or NaN, converted to 0) adds one to *sat. */
int32_t fxc_from(double v, int frac, uint32_t *sat);
/* v * 2^-frac. */
double fxc_to(int32_t v, int frac);

#endif
