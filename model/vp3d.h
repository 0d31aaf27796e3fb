/*
 * vp3d: a second visual-vertical predictor, 3D (roll and pitch), from the
 * image alone (no IMU input). Design, Q formats, literature and measured
 * figures: docs/vvp.md, section "vp3d".
 *
 * Frames are streamed row by row as for model/vvp.h: vp3d_frame_begin(),
 * `height` calls of vp3d_row(), vp3d_frame_end(). The frame is decimated
 * by k x k block sums (its own, as vvp.c does: model/vvp.c is not shared
 * so that the two predictors stay independent), a 5x5 derivative runs on the
 * decimated rows, and every near-vertical edge pixel (contrast at least
 * VP3D_STEP_MIN, |gy| <= 1.25 |gx|, a local maximum of |gx| along
 * its row, and the VP3D_RUN_MIN-th or later of a chain of such pixels
 * in consecutive rows agreeing in orientation, so that short clutter does
 * not vote) becomes one great-circle constraint n . u = 0 on the unit
 * sphere of directions (Barnard's Gaussian sphere): n is the normal of
 * the edge's interpretation plane, u the scene's vertical direction.
 *
 * Camera frame: x right (columns), y down (rows), z along the optical axis.
 * Candidate up-directions are written u ~ (a, -1, b) (the gnomonic chart
 * of the hemisphere around -y, i.e. around "up" for an upright camera);
 * an edge through image point (rx, ry) (pixels from the principal point)
 * with Sobel gradient (gx, gy) has n ~ (1, s, -t), s = gy / gx,
 * t = (rx + ry s) / f, so its constraint is the straight line
 * a = s + t b in the (a, b) chart. The lines of the scene's verticals meet
 * at one point: a Hough vote over a 160 x 64 grid of (a, b) (a, b in
 * [-1.25, 1.25); coarse to fine: a 16 x 40 grid, then the fine cells
 * around its peak), then least squares on the inliers of the peak, each
 * edge weighted by its chain's length so far (at most VP3D_W_MAX), three
 * times with a narrowing gate; a distinct second candidate of similar
 * support lowers the confidence.
 *
 * Outputs (vp3d_result_t): the unit up-vector in the camera frame (Q2.30),
 * theta (image-plane roll, the convention of docs/interfaces.md section 1:
 * 90 upright, above 90 for a head rolled to its right), pitch (deg,
 * positive when the camera looks down: asin of up's component along the
 * camera's -z), a confidence 0..1 and flags; smoothed over frames by a
 * gated alpha-beta (constant-rate) filter (an outlier frame never moves
 * it; a new direction must repeat VP3D_REACQ_N frames before it is taken).
 *
 * Caller owns the vp3d_t. No allocation, no I/O, no floating point.
 */
#ifndef MODEL_VP3D_H
#define MODEL_VP3D_H

#include <stdint.h>

#include "fx.h"

/* Largest decimated width (columns after k x k decimation) and input
 * size; -D for a board. The Cortex-M builds default to the board's camera,
 * 160 x 120 (QQVGA, k = 1: 160 decimated columns) and 2048 edges, 23,336
 * bytes of vp3d_t in all (the host's: 67,632 bytes, VP3D_MAX_WD 1024 so
 * that app_config_t.vp3d_k = 1 takes frames up to 1024 columns; the
 * default k keeps to 640 decimated columns): the board's static RAM
 * budget (docs/performance.md). A frame with more than 2048 candidate
 * edges is thinned there (below) where the host keeps up to 4096, so the
 * board's results equal the host's on frames up to 2048 candidates (the
 * rendered room at 160 x 120 has up to 1,536). */
#if defined(__arm__) || defined(__thumb__)
#ifndef VP3D_MAX_WD
#define VP3D_MAX_WD 160
#endif
#ifndef VP3D_MAX_W
#define VP3D_MAX_W 160
#endif
#ifndef VP3D_MAX_H
#define VP3D_MAX_H 120
#endif
#ifndef VP3D_MAX_EDGES
#define VP3D_MAX_EDGES 2048
#endif
#endif
#ifndef VP3D_MAX_WD
#define VP3D_MAX_WD 1024
#endif
#ifndef VP3D_MAX_W
#define VP3D_MAX_W 3840
#endif
#ifndef VP3D_MAX_H
#define VP3D_MAX_H 2160
#endif
#define VP3D_MAX_K 8
/* Edge list (per frame): when full, every other edge is dropped and only
 * every 2nd (4th, ...) candidate is taken from then on (uniform over the
 * frame, deterministic). 8 bytes per edge. */
#ifndef VP3D_MAX_EDGES
#define VP3D_MAX_EDGES 4096
#endif

/* Hough grid over the (a, b) chart, a, b in Q.14: a in [-1.25, 1.25) in
 * VP3D_NA bins of 256 (0.0156), b in [-1.25, 1.25) in VP3D_NB bins of
 * 640 (0.039). */
#define VP3D_NA 160
#define VP3D_NB 64
#define VP3D_AB_MAX 20480 /* 1.25 in Q.14 */
#define VP3D_ABIN_SH 8
#define VP3D_BBIN 640
/* The vote runs coarse to fine (vp3d.c, docs/vvp.md "vp3d" step 5): a
 * coarse grid of VP3D_NCB x VP3D_NCA cells of VP3D_CB fine rows by VP3D_CA
 * fine columns, then the fine grid in a window of the coarse peak's cell,
 * VP3D_FM fine cells around it and a one-cell margin (VP3D_WIN fine cells
 * a side). */
#define VP3D_CA 4
#define VP3D_CB 4
#define VP3D_NCA (VP3D_NA / VP3D_CA)
#define VP3D_NCB (VP3D_NB / VP3D_CB)
#ifndef VP3D_FM
#define VP3D_FM 2 /* fine cells beyond the coarse peak's cell searched */
#endif
#define VP3D_WIN (VP3D_CA + 2 * VP3D_FM + 2)

#define VP3D_STEP_MIN 20   /* least contrast of a sharp vertical step (grey
                              levels of the k x k means) to be an edge */
#define VP3D_RUN_MIN 5     /* an edge pixel votes only as the 5th (or later)
                              of a chain of near-vertical candidates in
                              consecutive rows, each within one column and
                              VP3D_COH of the one above */
#define VP3D_COH_N 1       /* orientation agreement of a chain's neighbours: */
#define VP3D_COH_D 8       /* |gy1/gx1 - gy2/gx2| <= N / D (0.125, about 7 deg) */
#define VP3D_W_MAX 64      /* an edge's least-squares weight: its chain's
                              length so far, at most this (docs/vvp.md
                              "vp3d" step 6) */
#define VP3D_W_SH 7        /* the weight's bits in es[] (VP3D_W_MAX < 2^7) */
#define VP3D_W_ONE (1 << VP3D_W_SH)
#define VP3D_REACQ_N 3     /* frames a new direction must repeat */
#define VP3D_GATE_DEG 8    /* smoothed vs new beyond this: not smoothed in */

enum { VP3D_OK = 0, VP3D_EPARAM = -1, VP3D_ESEQ = -2 };

/* Output flags. */
#define VP3D_FLAG_NO_EST 0x01u  /* this frame gave no estimate (too few or
                                   too scattered verticals): smoothed held */
#define VP3D_FLAG_NO_PITCH 0x02u /* this frame's verticals do not fix the
                                   pitch (all near one image column):
                                   pitch taken from the smoothed value */
#define VP3D_FLAG_GATED 0x04u   /* this frame's estimate disagreed with the
                                   smoothed one and was not taken (yet) */
#define VP3D_FLAG_JUMP 0x08u    /* the smoothed value jumped to a direction
                                   seen VP3D_REACQ_N frames in a row */
#define VP3D_FLAG_INVALID 0x10u /* no smoothed estimate exists yet */

typedef struct {
    uint16_t width, height; /* input pixels, 5k .. VP3D_MAX_W / _H */
    uint8_t k;              /* decimation 1..8; floor(width / k) <= VP3D_MAX_WD */
    /* Intrinsics of the full-resolution image, Q.4 pixels: focal lengths
     * and principal point (pixel centres at col + 0.5). Default
     * (vp3d_config_default): a 60 deg horizontal field of view, square
     * pixels, the image centre. */
    int32_t fx4, fy4, cx4, cy4;
} vp3d_config_t;

typedef struct {
    int32_t u[3];      /* Q2.30 unit up-vector, camera frame (x right, y
                          down, z optical axis); (0, -1, 0) upright */
    int32_t theta;     /* Q9.22 deg: image-plane roll, 90 upright */
    int32_t pitch;     /* Q9.22 deg: + camera looking down */
    int32_t conf;      /* Q2.30: confidence 0..1 of the smoothed value */
    /* this frame alone (valid unless VP3D_FLAG_NO_EST) */
    int32_t theta_raw, pitch_raw; /* Q9.22 deg */
    int32_t conf_raw;  /* Q2.30 */
    uint16_t edges;    /* near-vertical edge pixels kept */
    uint16_t inliers;  /* of those, on the final estimate */
    uint32_t flags;    /* VP3D_FLAG_* */
    uint32_t frame;
} vp3d_result_t;

/* A near-vertical candidate of a decimated row, for the coherence rule:
 * |gx| and gy sign(gx) (block-sum units), its column and the length of the
 * chain of agreeing candidates ending there (rows, saturating at 255). */
typedef struct {
    int32_t x, y;
    uint16_t col;
    uint8_t run;
} vp3d_cand_t;

typedef struct {
    int16_t hc[VP3D_NCB][VP3D_NCA];  /* the coarse grid's votes (counts,
                                        < 2^15; vp3d.c, coarse_vote) */
    int16_t hw[VP3D_WIN][VP3D_WIN];  /* the fine grid's votes in the
                                        peak's window (fine_peak) */
    int32_t es[VP3D_MAX_EDGES];      /* edge s in Q.14 times VP3D_W_ONE, plus
                                        its least-squares weight 1..VP3D_W_MAX
                                        (the low VP3D_W_SH bits: vp3d.c) */
    int32_t et[VP3D_MAX_EDGES];      /* edge t, Q.14 */
    uint32_t evote[VP3D_MAX_EDGES / 32]; /* bit e: edge e votes (vp3d.c, candidate) */
    uint16_t acc[VP3D_MAX_WD];       /* block sums of the row in progress */
    uint16_t ring[5][VP3D_MAX_WD];   /* last five decimated rows, row r in r % 5 */
    int32_t gx[VP3D_MAX_WD];         /* one row's column sums (process_row) */
    /* edge coherence (docs/vvp.md "vp3d" step 3): the near-vertical
     * candidates of the previous decimated row and of the row in progress
     * (cl[cur]: the previous; ncl: counts), by column: at most one in two
     * columns (the row-maximum test) */
    vp3d_cand_t cl[2][VP3D_MAX_WD / 2];
    uint16_t ncl[2];
    uint8_t cur;
    vp3d_config_t c;
    uint16_t wd, hd;
    int32_t xn[VP3D_MAX_WD];         /* Q.14 normalised image x (rx / fx)
                                        of each decimated column's centre */
    int32_t q14;                     /* Q.14 fy / fx */
    int32_t n_min;                   /* least inliers for an estimate */
    uint16_t in_rows, d_rows, kr;
    uint8_t in_frame;
    uint16_t n_edges;
    uint16_t stride, phase;          /* edge subsampling */
    uint32_t n_cand;                 /* candidates seen this frame */
    /* smoothed state, (a, b) in Q.14, and its rate (va, vb: Q.14 per
     * frame with an estimate; the alpha-beta filter of docs/vvp.md "vp3d"
     * step 8) */
    int32_t sa, sb, sconf;
    int32_t va, vb;
    uint8_t valid;
    int32_t ca, cb;                  /* re-acquisition candidate */
    uint8_t cn;
    uint32_t frames;
} vp3d_t;

void vp3d_config_default(vp3d_config_t *c, uint16_t width, uint16_t height);
int vp3d_init(vp3d_t *v, const vp3d_config_t *c);
int vp3d_frame_begin(vp3d_t *v);
int vp3d_row(vp3d_t *v, const uint8_t *row);
int vp3d_frame_end(vp3d_t *v, vp3d_result_t *out);
int vp3d_frame(vp3d_t *v, const uint8_t *img, uint32_t stride, vp3d_result_t *out);

/* The head-frame up-vector (x right, y up, z backward: docs/model.md) of a
 * camera-frame one, for a camera looking along the head's -z: (x, -y, -z). */
static inline void vp3d_cam_to_head(const int32_t uc[3], int32_t uh[3])
{
    uh[0] = uc[0];
    uh[1] = -uc[1];
    uh[2] = -uc[2];
}

#endif
