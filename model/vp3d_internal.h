/*
 * vp3d's internals shared by model/vp3d.c (the row pass, the least
 * squares, the smoothing), model/vp3d_vote.c (the coarse-to-fine vote) and
 * model/arch/vp3d_m4.c (the Cortex-M4's k = 1 row pass); not an interface.
 * Design: docs/vvp.md, section "vp3d".
 */
#ifndef MODEL_VP3D_INTERNAL_H
#define MODEL_VP3D_INTERNAL_H

#include <stdint.h>

#include "vp3d.h"

/* The Cortex-M4's (and any little-endian ARM with the DSP extension's)
 * dual 16-bit multiply-accumulates for the k = 1 row pass (process_row);
 * elsewhere the plain C form, which gives the same values. */
#if defined(__ARM_FEATURE_DSP) && defined(__ARM_FEATURE_SIMD32) && !defined(__ARM_BIG_ENDIAN) && \
    !defined(VP3D_NO_DSP)
#define VP3D_DSP 1
#else
#define VP3D_DSP 0
#endif

#define ONE14 16384
/* The 5-tap derivative filter pair: smoothing (P0, P1, P2, P1, P0),
 * derivative (-D0, -D1, 0, D1, D0); integers near the optimised pair of
 * Farid and Simoncelli (2004) (docs/vvp.md, "vp3d"), chosen over the
 * binomial / Sobel pair, whose orientation is biased by up to 0.9 deg at
 * 20-30 deg (measured, docs/vvp.md). */
#define P0 3
#define P1 20
#define P2 34
#define D0 2
#define D1 5
static inline int32_t iabs32(int32_t x) { return x < 0 ? -x : x; }

/* The row pass's rare path out of line (vp3d_candidate): the compiler
 * keeps the per-pixel loop's values in registers (the Cortex-M4's 13). */
#ifdef __GNUC__
#define VP3D_NOINLINE __attribute__((__noinline__))
#else
#define VP3D_NOINLINE
#endif

/* The row pass's per-row state (vp3d.c, process_row). */
typedef struct {
    const uint16_t *r0, *r1, *r2, *r3, *r4; /* the five decimated rows, top to bottom */
    const vp3d_cand_t *prev;                /* the row above's candidates, by column */
    unsigned np, p;                         /* their count; the first not left of i - 1 */
    int32_t yn;                             /* normalised y of the row, Q.14 */
} vp3d_rowctx_t;

/* Column i passed the contrast and row-maximum tests with gx: the rest of
 * the edge tests, the coherence chain and the edge list (vp3d.c). */
VP3D_NOINLINE void vp3d_candidate(vp3d_t *v, vp3d_rowctx_t *c, unsigned i, int32_t gx);

/* process_row at k = 1 and an even width on the DSP extension
 * (model/arch/vp3d_m4.c; VP3D_DSP only): the same candidates, in the same
 * order, as the plain C. */
void vp3d_row_dsp(vp3d_t *v, vp3d_rowctx_t *c, int32_t tmin);

/* The Hough peak, coarse to fine (model/vp3d_vote.c): xi < 0 votes and
 * returns the first; else the best outside the box around fine cell
 * (xi, xj). Its sum (-1: none), centre (*a, *b, Q.14) and cell (*bi, *bj). */
int32_t vp3d_peak(vp3d_t *v, int xi, int xj, int32_t *a, int32_t *b, int *bi, int *bj);

/* Weighted least squares on the inliers of (*a, *b) within gate
 * (model/vp3d_lsq.c): min sum w (a - s - t b)^2; b_fix the b used when the
 * inliers do not fix it (*no_pitch set). Returns the number of inliers
 * (the estimate is updated only if >= 2). */
uint32_t vp3d_refine(const vp3d_t *v, int32_t *a, int32_t *b, int32_t gate, int32_t b_fix,
                     int *no_pitch);
/* The edges within gate of (a, b). */
uint32_t vp3d_count_inliers(const vp3d_t *v, int32_t a, int32_t b, int32_t gate);

#endif
