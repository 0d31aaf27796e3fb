/*
 * Seeded pseudo-random numbers for the synthetic rides (host only):
 * xorshift64* (Vigna), uniform doubles in (0, 1), and Box-Muller normals.
 * Deterministic: the same state gives the same stream on every machine.
 * The state must be non-zero.
 */
#ifndef HOST_SIM_RNG_H
#define HOST_SIM_RNG_H

#include <math.h>
#include "dmath.h"
#include <stdint.h>

static inline uint64_t rng_u64(uint64_t *x)
{
    *x ^= *x >> 12;
    *x ^= *x << 25;
    *x ^= *x >> 27;
    return *x * 0x2545F4914F6CDD1DULL;
}

/* Uniform in (0, 1): 53 random bits, centred in their interval. */
static inline double rng_uniform(uint64_t *x)
{
    return ((double)(rng_u64(x) >> 11) + 0.5) / 9007199254740992.0;
}

/* Standard normal (Box-Muller, one of the pair). */
static inline double rng_gauss(uint64_t *x)
{
    double u = rng_uniform(x), v = rng_uniform(x);
    return sqrt(-2.0 * dm_log(u)) * dm_cos(2.0 * 3.14159265358979323846 * v);
}

#endif
