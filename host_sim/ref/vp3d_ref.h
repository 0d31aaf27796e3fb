/*
 * Double-precision reference of model/vp3d (docs/vvp.md, "vp3d"): the same
 * steps on a whole frame in memory, in double from the edge slopes on (the
 * decimation, the 5 x 5 derivative and the choice of edge pixels are exact
 * integers in both). tests/test_vp3d_parity.c compares the two. Host only.
 */
#ifndef HOST_SIM_REF_VP3D_REF_H
#define HOST_SIM_REF_VP3D_REF_H

#include <stdint.h>

typedef struct {
    int width, height, k;
    double fx, fy, cx, cy; /* full-resolution pixels */
} vp3d_ref_cfg_t;

typedef struct {
    double theta, pitch, conf;       /* smoothed, deg, deg, 0..1 */
    double theta_raw, pitch_raw, conf_raw;
    double u[3];                     /* camera frame */
    int edges, inliers;
    unsigned flags;                  /* VP3D_FLAG_* of model/vp3d.h */
} vp3d_ref_out_t;

typedef struct {
    vp3d_ref_cfg_t c;
    double sa, sb, sconf, ca, cb;
    double va, vb; /* the smoothed value's rate per frame (alpha-beta) */
    int valid, cn;
} vp3d_ref_t;

/* The defaults of vp3d_config_default for a frame size. */
void vp3d_ref_cfg_default(vp3d_ref_cfg_t *c, int width, int height);
int vp3d_ref_init(vp3d_ref_t *r, const vp3d_ref_cfg_t *c);
/* One frame (row i at img + i * stride): 0, -1 out of memory. */
int vp3d_ref_frame(vp3d_ref_t *r, const uint8_t *img, long stride, vp3d_ref_out_t *o);

#endif
