/*
 * vp3d's least squares (docs/vvp.md "vp3d", step 6): the weighted
 * refinement on a peak's inliers and the confidence's inlier count; see
 * vp3d_internal.h. Q formats as model/vp3d.c: a, b, s, t Q.14 (es[]: s
 * times VP3D_W_ONE plus the edge's weight), weighted Q.14 sums and Q.28
 * sums of products in int64, the normal equations' products in 128 bits.
 */
#include "vp3d_internal.h"

#define VAR_T_MIN 671089 /* Q.28: var(t) >= 0.05^2, else the pitch is not fixed */

/* A signed 128-bit integer (hi: the upper 64 bits, two's complement) for
 * the weighted normal equations' products: n stt and st^2 reach 2^67
 * (n = sum of weights <= 2^18, stt <= 2^49). */
typedef struct {
    uint64_t lo;
    int64_t hi;
} wide_t;

/* x y exactly, from 32-bit limbs. */
static wide_t wide_mul(int64_t x, int64_t y)
{
    uint64_t ux = x < 0 ? 0u - (uint64_t)x : (uint64_t)x, uy = y < 0 ? 0u - (uint64_t)y : (uint64_t)y;
    uint64_t x0 = ux & 0xFFFFFFFFu, x1 = ux >> 32, y0 = uy & 0xFFFFFFFFu, y1 = uy >> 32;
    uint64_t p00 = x0 * y0, p01 = x0 * y1, p10 = x1 * y0, p11 = x1 * y1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);
    wide_t r;
    r.lo = (p00 & 0xFFFFFFFFu) | (mid << 32);
    r.hi = (int64_t)(p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32));
    if ((x < 0) != (y < 0)) { /* negate: ~r + 1 */
        r.lo = ~r.lo + 1u;
        r.hi = (int64_t)(~(uint64_t)r.hi + (r.lo == 0));
    }
    return r;
}

static wide_t wide_sub(wide_t x, wide_t y)
{
    wide_t r;
    r.lo = x.lo - y.lo;
    r.hi = (int64_t)((uint64_t)x.hi - (uint64_t)y.hi - (x.lo < y.lo));
    return r;
}

/* |x| < 2^47 */
static int wide_fits47(wide_t x)
{
    return (x.hi == 0 && x.lo < ((uint64_t)1 << 47)) ||
           (x.hi == -1 && x.lo > (uint64_t)0 - ((uint64_t)1 << 47));
}

/* floor(x / 2^n) for both of a pair until both are below 2^47 in size;
 * returned in *p64, *q64. */
static void shrink(wide_t p, wide_t q, int64_t *p64, int64_t *q64)
{
    while (!wide_fits47(p) || !wide_fits47(q)) {
        p.lo = (p.lo >> 1) | ((uint64_t)p.hi << 63);
        p.hi = fx_asr64(p.hi, 1);
        q.lo = (q.lo >> 1) | ((uint64_t)q.hi << 63);
        q.hi = fx_asr64(q.hi, 1);
    }
    *p64 = (int64_t)p.lo;
    *q64 = (int64_t)q.lo;
}

#define NC_SH 19
#define NC_ONE ((uint32_t)1 << NC_SH)
#if VP3D_MAX_EDGES > 4096 || VP3D_W_MAX * VP3D_MAX_EDGES >= (1 << NC_SH)
#error "refine: the weights' sum and the inlier count must fit nc"
#endif

/* Weighted least squares on the inliers of (a, b) within gate:
 * min sum w (a - s - t b)^2, w the edge's weight (its chain's length so
 * far, at most VP3D_W_MAX: docs/vvp.md "vp3d" step 6).
 * b_fix: the b used when the inliers do not fix it (*no_pitch set).
 * Returns the number of inliers (the estimate is updated only if >= 2). */
uint32_t vp3d_refine(const vp3d_t *v, int32_t *a, int32_t *b, int32_t gate, int32_t b_fix,
                       int *no_pitch)
{
    /* nc: the inliers' weights plus 2^19 per inlier (the weights' sum <
     * 2^19: at most 4096 edges of weight <= 64; their count < 2^13): one
     * register for both in the loop */
    uint32_t nc = 0, cnt;
    int64_t n, st = 0, stt = 0, ss = 0, sts = 0;
    unsigned e, e0, e1;
    const int32_t a0 = *a, b0 = *b;
    /* st and ss in 32 bits over blocks of at most 256 edges (|w t| <
     * 2^21.6, |w s| < 2^21.4: a block's sums < 2^30), then into the 64-bit
     * sums: fewer registers in the loop (the Cortex-M4's 13) */
    for (e0 = 0; e0 < v->n_edges; e0 = e1) {
        int32_t st32 = 0, ss32 = 0;
        e1 = v->n_edges - e0 > 256u ? e0 + 256u : v->n_edges;
        if (b0 < 32768 && b0 > -32768) {
            /* |t b| < 3 2^14 2^15: the product and its rounding in 32 bits
             * (the same values as the 64-bit form below) */
            for (e = e0; e < e1; e++) {
                int32_t es = v->es[e], s = fx_asr32(es, VP3D_W_SH), t = v->et[e], tb = t * b0;
                int32_t r = a0 - s - (fx_asr32(tb, 14) + (int32_t)(((uint32_t)tb >> 13) & 1u));
                if ((uint32_t)(r + gate) <= (uint32_t)(2 * gate)) { /* |r| <= gate */
                    int32_t w = es & (VP3D_W_ONE - 1), wt = w * t;
                    nc += (uint32_t)w + NC_ONE;
                    st32 += wt;
                    ss32 += w * s;
                    stt += (int64_t)wt * t;
                    sts += (int64_t)wt * s;
                }
            }
        } else {
            for (e = e0; e < e1; e++) {
                int32_t es = v->es[e], s = fx_asr32(es, VP3D_W_SH), t = v->et[e];
                int32_t r = a0 - s - (int32_t)fx_rshr64((int64_t)t * b0, 14);
                if (r <= gate && r >= -gate) {
                    int32_t w = es & (VP3D_W_ONE - 1), wt = w * t;
                    nc += (uint32_t)w + NC_ONE;
                    st32 += wt;
                    ss32 += w * s;
                    stt += (int64_t)wt * t;
                    sts += (int64_t)wt * s;
                }
            }
        }
        st += st32;
        ss += ss32;
    }
    cnt = nc >> NC_SH;
    n = (int64_t)(nc & (NC_ONE - 1u));
    if (cnt < 2) {
        return cnt;
    }
    {
        /* n^2 var(t) (weighted), Q.28: >= 0 */
        wide_t den = wide_sub(wide_mul(n, stt), wide_mul(st, st));
        wide_t lim = wide_mul(n * n, VAR_T_MIN); /* n^2 < 2^37 */
        int64_t bb;
        if (den.hi < lim.hi || (den.hi == lim.hi && den.lo < lim.lo)) {
            *no_pitch = 1;
            bb = b_fix;
        } else {
            int64_t num64, den64;
            *no_pitch = 0;
            shrink(wide_sub(wide_mul(st, ss), wide_mul(n, sts)), den, &num64, &den64);
            bb = den64 > 0 ? fx_divr64(num64 * ONE14, den64) : b_fix;
        }
        if (bb > 4 * VP3D_AB_MAX) {
            bb = 4 * VP3D_AB_MAX;
        }
        if (bb < -4 * VP3D_AB_MAX) {
            bb = -4 * VP3D_AB_MAX;
        }
        *b = (int32_t)bb;
        /* ss 2^14 < 2^48, st bb < 2^51 */
        *a = (int32_t)fx_divr64(ss * ONE14 + st * bb, n * ONE14);
    }
    return cnt;
}

uint32_t vp3d_count_inliers(const vp3d_t *v, int32_t a, int32_t b, int32_t gate)
{
    uint32_t n = 0;
    unsigned e;
    if (b < 32768 && b > -32768) { /* as vp3d_refine() */
        for (e = 0; e < v->n_edges; e++) {
            int32_t tb = v->et[e] * b;
            int32_t r = a - fx_asr32(v->es[e], VP3D_W_SH) -
                        (fx_asr32(tb, 14) + (int32_t)(((uint32_t)tb >> 13) & 1u));
            n += (uint32_t)(r + gate) <= (uint32_t)(2 * gate);
        }
        return n;
    }
    for (e = 0; e < v->n_edges; e++) {
        int32_t r = a - fx_asr32(v->es[e], VP3D_W_SH) - (int32_t)fx_rshr64((int64_t)v->et[e] * b, 14);
        n += (r <= gate && r >= -gate);
    }
    return n;
}
