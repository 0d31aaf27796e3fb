/*
 * Double-precision reference of the visual-vertical predictor (host only).
 *
 * Algorithm 1 of the paper, step by step and literally, as specified in
 * docs/vvp.md: block-mean decimation by k, min-max gray normalisation,
 * Sobel x and rows-y, M = sqrt(gx^2 + gr^2), Theta = atan2(gx, gr) in
 * degrees folded to [0, 180), min-max normalised M, a 180-bin histogram
 * with rounding bins, the three heaviest of bins 30..150, their weighted
 * mean, the no-edge rule and the two-rate smoothing (theta_0 = 90).
 * Whole frame in double with libm (atan2, sqrt); used by the parity tests
 * against the integer streaming model/vvp.c.
 *
 * Angles are in degrees in the head x-y plane from +x (image columns,
 * rightward) toward +y (up, i.e. image rows upward): an edge along image
 * columns scores 90, a "/" edge (lower left to upper right) 45, a "\"
 * edge 135; a head rolled to its right sees verticals above 90.
 */
#ifndef HOST_SIM_REF_VVP_REF_H
#define HOST_SIM_REF_VVP_REF_H

#include <stddef.h>
#include <stdint.h>

/* Sobel border handling (docs/vvp.md step 3). */
enum {
    VVP_REF_BORDER_INTERIOR = 0,  /* pixels with a full 3x3 neighbourhood */
    VVP_REF_BORDER_REFLECT101 = 1 /* every pixel, D[-1] = D[1], D[n] = D[n-2] */
};

/* Gradient kernel (docs/vvp.md "Kernel and bin options"). */
enum {
    VVP_REF_KERNEL_SOBEL = 0, /* the paper's 3x3 Sobel, smoothing (1, 2, 1) */
    VVP_REF_KERNEL_SCHARR = 1 /* 3x3 Scharr, smoothing (3, 10, 3): a deviation */
};

/* Histogram bin rule. */
enum {
    VVP_REF_BINS_ROUND = 0, /* bin d = [d - 0.5, d + 0.5): labels at bin centres */
    VVP_REF_BINS_FLOOR = 1  /* bin d = [d, d + 1), as np.histogram with integer edges */
};

typedef struct {
    int k;      /* decimation factor, 1..8 (1: full resolution) */
    int border; /* VVP_REF_BORDER_* */
    int kernel; /* VVP_REF_KERNEL_* (0: Sobel) */
    int bins;   /* VVP_REF_BINS_* (0: round) */
} vvp_ref_cfg_t;

typedef struct {
    vvp_ref_cfg_t cfg;
    double theta; /* deg, last smoothed output; 90 before the first frame */
    long frames;  /* frames accepted (vvp_ref_frame returned 0), no-edge ones included */
} vvp_ref_t;

typedef struct {
    double theta;      /* deg, smoothed (held on no-edge frames) */
    double theta_raw;  /* deg, before smoothing; = previous theta on no-edge frames */
    int bin[3];        /* top-3 bin labels (deg, 30..150), heaviest first, equal
                          weights smaller label first; 0 on no-edge frames */
    double weight[3];  /* their weights divided by the sum of the three; 0 on
                          no-edge frames */
    double hist[180];  /* the normalised-magnitude histogram (step 6), bin d =
                          angles in [d - 0.5, d + 0.5), [179.5, 180) in bin 0
                          (bins round), or in [d, d + 1) (bins floor); all 0
                          when max M = min M */
    int no_edges;      /* 1: no usable gradient (max M = min M, or the top-3
                          weights sum to 0), theta held */
    int wd, hd;        /* decimated size: floor(w / k), floor(h / k) */
} vvp_ref_out_t;

/* theta = 90, frames = 0, cfg copied (NULL: k = 1, interior, Sobel,
 * round). */
void vvp_ref_init(vvp_ref_t *v, const vvp_ref_cfg_t *c);

/*
 * One 8-bit luma frame: h rows of w bytes, row i at img + i * stride (rows
 * grow downward, i.e. along head -y). Fills *out and updates v->theta and
 * v->frames. Returns 0, or -1 on bad arguments (NULL pointer, k out of
 * 1..8, border, kernel or bins not one of their values, stride < w, decimated image smaller
 * than 3x3, allocation failure); on -1 neither *v nor *out is changed.
 * Allocates a few Wd x Hd double arrays, freed before returning.
 */
int vvp_ref_frame(vvp_ref_t *v, const uint8_t *img, int w, int h,
                  size_t stride, vvp_ref_out_t *out);

#endif
