/*
 * Visual-vertical predictor (VVP): Algorithm 1 of the paper, integer only,
 * streaming. Specification, readings of the paper and measured costs:
 * docs/vvp.md.
 *
 * A frame is delivered row by row (a camera DMA line or a file reader can
 * feed it): vvp_frame_begin(), then exactly `height` calls of vvp_row(),
 * then vvp_frame_end(). Working memory is O(width): one row of k x k block
 * sums being accumulated, the last three decimated rows and one row of
 * gradients between the passes of a row (vvp_row_memory); never a frame
 * copy.
 *
 * Angle convention (docs/interfaces.md section 1): degrees in the head's x-y
 * plane from +x toward +y, upright 90; image columns along +x, image rows
 * along -y. A head rolled to its right sees theta above 90 (like theta_g).
 *
 * Caller owns the vvp_t. No allocation, no I/O, no floating point.
 */
#ifndef MODEL_VVP_H
#define MODEL_VVP_H

#include <stdint.h>

#include "fx.h"

/* Compile-time maxima of the input frame; override with -D for a board
 * (the static buffers scale with VVP_MAX_W). */
#ifndef VVP_MAX_W
#define VVP_MAX_W 1920
#endif
#ifndef VVP_MAX_H
#define VVP_MAX_H 1080
#endif
#define VVP_MAX_K 8
#if VVP_MAX_W % 2
#error "VVP_MAX_W must be even (vvp.c reads rows as pairs on the Cortex-M4)"
#endif

/* 1: the Cortex-M4 path of vvp.c (DSP instructions on pairs of 16-bit
 * values, arm_acle.h); 0: the plain C path (the host, the Cortex-M0, any
 * other target), which tests/test_vvp_fast.c checks bit for bit. */
#if defined(__ARM_FEATURE_DSP) && defined(__ARM_FEATURE_SIMD32)
#define VVP_DSP 1
#else
#define VVP_DSP 0
#endif

/* 1: the plain path on x86-64 (GCC or clang) also has an AVX2 form of
 * its row passes, chosen at run time (vvp_t.simd) when the CPU has AVX2;
 * -DVVP_NO_SIMD leaves it out (the nofp flavour, -mgeneral-regs-only).
 * The struct below depends on it: one setting per program. */
#if !VVP_DSP && defined(__x86_64__) && defined(__GNUC__) && !defined(VVP_NO_SIMD)
#define VVP_SIMD 1
#define VVP_SIMD_PAD 8 /* row buffers' slack for 8-lane stores */
#define VVP_SIMD_ROW 1 /* vvp_t.simd: the row pass (at use_recip) */
#define VVP_SIMD_DEC 2 /* vvp_t.simd: the decimation (k = 1, 2, 4, 8) */
#else
#define VVP_SIMD 0
#define VVP_SIMD_PAD 0
#endif

/* Up to k = VVP_RECIP_K (Sobel; Scharr at k = 1), |gx| <= VVP_RECIP_MAX
 * and vvp.c bins with a table of reciprocals instead of a division. */
#define VVP_RECIP_K 2
#define VVP_RECIP_MAX (1020 * VVP_RECIP_K * VVP_RECIP_K)

#define VVP_BIN_LO 30 /* first histogram bin used (deg) */
#define VVP_BIN_HI 150 /* last histogram bin used (deg) */
#define VVP_NB (VVP_BIN_HI - VVP_BIN_LO + 1) /* 121 bins */

enum {
    VVP_OK = 0,
    VVP_EPARAM = -1, /* configuration out of range */
    VVP_ESEQ = -2    /* rows and frame calls out of order / wrong count */
};

enum {
    VVP_BORDER_INTERIOR = 0,  /* only pixels with a full 3x3 neighbourhood */
    VVP_BORDER_REFLECT101 = 1 /* every pixel, OpenCV BORDER_REFLECT_101 */
};

/* Gradient kernel (docs/vvp.md, "Kernel and bin options"). */
enum {
    VVP_KERNEL_SOBEL = 0, /* the paper's 3x3 Sobel, smoothing (1, 2, 1);
                             |gx|, |gr| <= 1020 k^2 (default) */
    VVP_KERNEL_SCHARR = 1 /* 3x3 Scharr, smoothing (3, 10, 3): a deviation,
                             off by default; |gx|, |gr| <= 4080 k^2 */
};

/* Histogram bin rule (docs/vvp.md step 6 and "Kernel and bin options"). */
enum {
    VVP_BINS_ROUND = 0, /* bin d holds [d - 0.5, d + 0.5) deg: integer labels
                           at bin centres (default) */
    VVP_BINS_FLOOR = 1  /* bin d holds [d, d + 1) deg, np.histogram's with
                           integer edges: a deviation, off by default */
};

/* Output flags. */
#define VVP_FLAG_NO_EDGES 0x01u /* no usable gradient: theta held */

typedef struct {
    uint16_t width;  /* input pixels per row, 3k .. VVP_MAX_W */
    uint16_t height; /* input rows per frame, 3k .. VVP_MAX_H */
    uint8_t k;       /* decimation factor 1..VVP_MAX_K (k x k box mean) */
    uint8_t border;  /* VVP_BORDER_* (default interior) */
    uint8_t kernel;  /* VVP_KERNEL_* (default Sobel) */
    uint8_t bins;    /* VVP_BINS_* (default round) */
} vvp_config_t;

typedef struct {
    int32_t theta;     /* Q9.22 deg: smoothed visual vertical (held on
                          VVP_FLAG_NO_EDGES frames) */
    int32_t theta_raw; /* Q9.22 deg: weighted mean of the top 3 bins, before
                          smoothing; the held theta on no-edge frames */
    uint8_t bin[3];    /* top-3 bin labels in deg (30..150), heaviest first */
    int32_t weight[3]; /* Q2.30: their weights / the sum of the three */
    uint32_t flags;    /* VVP_FLAG_* */
    uint32_t frame;    /* 0-based index of this frame since vvp_init */
} vvp_result_t;

typedef struct {
    /* histogram of the frame in progress (bins 30..150) */
    uint64_t hist[2][VVP_NB + 2]; /* bin j in hist[0][j + 1] + hist[1][j + 1]:
                                     pixels << 40 + sum of M (Q(s/2), < 2^16
                                     each); slots 0 and VVP_NB + 1 are
                                     discarded */
    uint64_t m2min;              /* min of gx^2 + gr^2 over the region */
    /* (after the 64-bit members: the rows start 8-byte aligned, and
     * VVP_MAX_W is even, so the Cortex-M4 path reads them as 32-bit pairs) */
    uint16_t acc[VVP_MAX_W];     /* block sums of the block row in progress */
    uint16_t ring[3][VVP_MAX_W]; /* decimated rows r % 3 (block sums) */
#if VVP_DSP
    uint32_t g[VVP_MAX_W];       /* one row of Sobel (or Scharr) gradients, (gx, gr)
                                    int16 pairs (vvp.c grad_interior_dsp) */
#else
    /* one row of folded Sobel gradients (gx >= 0, block-sum units) and
     * gx^2 + gr^2, between the passes of vvp.c's grad_interior32 */
    int32_t gx[VVP_MAX_W + VVP_SIMD_PAD], gr[VVP_MAX_W + VVP_SIMD_PAD];
    uint32_t m2[VVP_MAX_W];
    uint16_t idx[VVP_MAX_W];     /* columns of that row inside bins 30..150 */
    uint32_t recip[VVP_RECIP_MAX + 1]; /* floor((2^32 - 1) / g), k <= VVP_RECIP_K */
#if VVP_SIMD
    /* the AVX2 row pass (vvp.c grad_avx2_t), filled by vvp_init where
     * it serves (vvp_t.simd & VVP_SIMD_ROW), 9,452 bytes: per cotangent
     * cell of the bin rule the Q.14 boundary of its candidate bin as an
     * int16 pair (cos14, -sin14), and the histogram slot for either
     * answer of its test; the lane permutations that pack the lanes of an
     * 8-bit mask to the front; two more histograms, added into hist[0]
     * and hist[1] at vvp_frame_end */
    int32_t cell_cs[906];
    uint8_t qslot[906][2];
    uint8_t perm[256][8];
    uint64_t hx[2][VVP_NB + 2];
#endif
#endif
    vvp_config_t c;
    uint16_t wd, hd;             /* decimated size: floor(W/k), floor(H/k) */
    uint8_t m_sl, m_sr;          /* m2 shift left / right before the square
                                    root (vvp.c m_shift) */
    uint8_t fast;                /* the row passes of vvp.c (the DSP or the
                                    32-bit plain one) serve this kernel and
                                    k: 1 Sobel with round bins, 2 another
                                    combination; 0: pixel by pixel (vvp_init
                                    sets it; tests clear it to compare) */
    uint8_t use_recip;           /* plain path: 1 if |gx| <= VVP_RECIP_MAX
                                    for this kernel and k (recip[] filled) */
    uint8_t wide;                /* 1: |gx|, |gr| may reach 2^16 (Scharr,
                                    k >= 5): bin tests in 64 bits only */
#if VVP_SIMD
    uint8_t simd;                /* VVP_SIMD_* flags: the AVX2 forms in use
                                    (the CPU has AVX2; vvp_init sets them;
                                    tests clear them to compare with the
                                    plain C) */
#endif
    uint16_t in_rows;            /* input rows received in this frame */
    uint16_t d_rows;             /* decimated rows completed */
    uint8_t in_frame;
    int32_t theta;               /* Q9.22 deg: last output, 90 at start */
    uint32_t frames;
} vvp_t;

/* Default configuration for a frame size: k = 2, interior border (the
 * accuracy/cost trade-off of docs/vvp.md for 1000x400-class input), the
 * paper's Sobel kernel, round bins. */
void vvp_config_default(vvp_config_t *c, uint16_t width, uint16_t height);

/* Check c and reset: theta = 90, no frame in progress. VVP_OK or
 * VVP_EPARAM (v untouched). */
int vvp_init(vvp_t *v, const vvp_config_t *c);

/* Start a frame (an unfinished frame is discarded). */
int vvp_frame_begin(vvp_t *v);

/* One input row of `width` bytes. VVP_ESEQ if no frame is in progress or
 * all `height` rows have been given. */
int vvp_row(vvp_t *v, const uint8_t *row);

/* Finish the frame and fill *out. VVP_ESEQ if fewer than `height` rows
 * were given (the frame is discarded, theta unchanged). */
int vvp_frame_end(vvp_t *v, vvp_result_t *out);

/* Convenience: a whole frame in memory, row i at img + i * stride. */
int vvp_frame(vvp_t *v, const uint8_t *img, uint32_t stride, vvp_result_t *out);

/* The histogram bin of one Sobel gradient (gx along +x, gr along the rows,
 * |gx|, |gr| < 2^16): the edge angle atan2(gx, gr) in [0, 180) after folding
 * (gx, gr) to gx > 0, or gx = 0 and gr >= 0,
 * rounded to the nearest degree, 30..150; -1 for a zero gradient or an angle
 * outside [29.5, 150.5). Exactly what vvp_row() bins (for tests and tools). */
int vvp_bin(int32_t gx, int32_t gr);

/* vvp_bin() under a bin rule (VVP_BINS_*; any other value: -1), for
 * |gx|, |gr| <= 4080 * VVP_MAX_K^2 (Scharr's bound): round rounds to the
 * nearest degree as vvp_bin(); floor takes [d, d + 1) to d, so an exact
 * 45, 90 or 135 deg (|gx| = |gr|, gr = 0) is bin 45, 90, 135, and angles
 * outside [30, 151) are -1. Exactly what vvp_row() bins. */
int vvp_bin_rule(int32_t gx, int32_t gr, uint8_t bins);

/* w14: per boundary b_j (j = 0..VVP_NB) of a bin rule (VVP_BINS_*), two words
 * of Q.14 int16 lanes for the Cortex-M4 path of vvp.c, read together:
 * low, (cos b_j, -sin b_j), so that __smuad with a (gx, gr) pair gives the
 * boundary test gx cos b_j - gr sin b_j; high, (sin c, cos c) of the
 * centre c = 30 + j deg (checked against libm by tests/test_vvp.c). A
 * folded gradient (gx, gr) of edge angle theta = atan2(gx, gr) has gx sin c
 * + gr cos c = |g| cos(theta - c), its magnitude to within cos(1 deg) when
 * theta is within 1 deg of c: for the gradients of a cotangent cell that
 * meets b_j, c = b_j + 0.5 deg (round) or b_j (floor), and a cell is
 * narrower than 0.23 deg. */
typedef struct {
    uint8_t qbin[906];        /* cotangent cell -> candidate boundary (vvp.c) */
    uint64_t w14[VVP_NB + 1]; /* per boundary, as above */
} vvp_rule_tab_t;
/* [VVP_BINS_ROUND], [VVP_BINS_FLOOR]; one structure per rule so that the
 * Cortex-M4 path reaches both of its tables from one base register */
extern const vvp_rule_tab_t vvp_rule_tab[2];

/* The Cortex-M4's square root in the VVP (vvp.c; one division, which is
 * one instruction there): round(sqrt(x)) for x = (gx^2 + gr^2) 2^sl < 2^32
 * of an integer gradient g != 0 (sl even, 0..28), from an estimate E =
 * vvp_near_estimate(dot, sl) of sqrt(x), where dot = gx S + gr C and (S, C)
 * (the high word of vvp_rule_tab[].w14) is of a centre c within 1 deg of g's angle
 * theta.
 * vvp_isqrt_near(E, x) equals fx_isqrt32(x) for every such input
 * (tests/test_vvp.c checks every gradient of Sobel at k = 1, 2 and Scharr
 * at k = 1 against it, with every centre within 1 deg, and samples the
 * rest). Why: with s = sqrt(x) = 2^h |g| >= 1 (h = sl / 2) and the
 * lanes' rounding e (|e| <= (|gx| + |gr|) / 2 <= 0.708 |g|), dot / 2^(14 -
 * h) = s cos(theta - c) + e 2^(h - 14), within (s (1 - 1.96e-4), s (1 +
 * 4.33e-5)] (cos 1 deg = 1 - 1.52e-4). So E = floor(dot / 2^(14 - h)) lies
 * in (s (1 - d) - 1, s (1 + d')] (d = 1.96e-4, d' = 4.33e-5) and is >= 1
 * when h >= 1 (s >= 2); at h = 0 one more keeps E >= 1. For any E >= 1 in
 * (s (1 - d) - 1, s (1 + d') + 1], one Newton step r = floor((E +
 * floor(x / E)) / 2) = floor((E + x / E) / 2) is >= floor(s) (E + x/E >= 2
 * s) and at most floor(s + (E - s)^2 / (2 E)), where (E - s)^2 < 2 E for
 * every s in [1, 2^16): above s, (d' s + 1)^2 < 2 s <= 2 E; below, (d s +
 * 1)^2 < 2 E (< 2 for s <= 2; for s > 2, 2 E > 2 s (1 - d) - 2 and d^2 s^2
 * + 4 d s + 3 < 2 s). So r is floor(s) or floor(s) + 1, and so is
 * round(s): it is r iff (r - 1/2)^2 <= x < (r + 1/2)^2, that is -r < t <=
 * r for t = x - r^2 (integers), r + 1 if t > r, r - 1 if t <= -r. As
 * fx_isqrt32, with no saturation needed: round(sqrt(x)) <= 65535 for x <
 * 65535.5^2, and the VVP's m_shift() keeps x <= 2.7e9. */
static inline uint32_t vvp_near_estimate(int32_t dot, unsigned sl)
{
    return ((uint32_t)dot >> (14u - sl / 2u)) + (sl == 0u);
}

static inline uint32_t vvp_isqrt_near(uint32_t e, uint32_t x)
{
    uint32_t r = (e + x / e) >> 1;
    int32_t t = (int32_t)(x - r * r); /* |t| <= 2 r + 1 */
    /* + (t > r) - (t <= -r), as sign bits (r - t < 0, t + r - 1 < 0) */
    return r + ((uint32_t)((int32_t)r - t) >> 31) - ((uint32_t)(t + (int32_t)r - 1) >> 31);
}

/* Static working memory in bytes actually used for a configuration (the
 * arrays are sized for VVP_MAX_W): per decimated column 8 bytes of block
 * sums and the gradients of a row, 4 bytes on the Cortex-M4 path, 14 on the
 * plain path; the plain path's reciprocals for k <= VVP_RECIP_K (Sobel)
 * or k = 1 (Scharr, whose |gx| is 4 times Sobel's); with VVP_SIMD, where
 * the AVX2 row pass may serve (the reciprocals', at least 18 decimated
 * columns), its tables and two more histograms, 9,452 bytes, and the 8
 * entries of slack after each of the two row buffers it writes (counted
 * whether or not the CPU has AVX2: vvp_init decides that at run time). */
static inline uint32_t vvp_row_memory(const vvp_config_t *c)
{
#if VVP_DSP
    return 12u * (uint32_t)(c->width / c->k);
#else
    uint32_t gmax = (c->kernel == VVP_KERNEL_SCHARR ? 4080u : 1020u) * c->k * c->k;
    uint32_t simd = 0;
#if VVP_SIMD
    if (gmax <= VVP_RECIP_MAX && c->width / c->k >= 18) {
        simd = (uint32_t)(sizeof(((vvp_t *)0)->cell_cs) + sizeof(((vvp_t *)0)->qslot) +
                          sizeof(((vvp_t *)0)->perm) + sizeof(((vvp_t *)0)->hx) + 2 * 4 * VVP_SIMD_PAD);
    }
#endif
    return 22u * (uint32_t)(c->width / c->k) +
           (gmax <= VVP_RECIP_MAX ? 4u * (VVP_RECIP_MAX + 1) : 0u) + simd;
#endif
}

#endif
