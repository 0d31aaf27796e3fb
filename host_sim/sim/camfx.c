/* A real head camera's effects on a rendered frame; see camfx.h. */
#include "camfx.h"
#include "hotclone.h"

#include <math.h>
#include "dmath.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NQ 4096 /* entries of the normal-quantile table (12-bit indices) */
#define PAD 24  /* border of the blur's padded input: no sample moves farther (px) */
#define TILE 16 /* the blur's displacement is taken constant over TILE x TILE pixels */

/* The presets, one row each (docs/scene.md, "Camera realism", gives each
 * value's source). "paper": the paper's head camera (1280 x 720, 30 fps,
 * cropped to 1000 x 480) indoors, its pixel values referred to a 320-pixel
 * wide frame (one frame pixel averages about (1000 / 320)^2 = 9.8 camera
 * pixels: noise variances / 9.8, fixed-pattern rms / 3.1); the bit rate as
 * bits per pixel of a GoPro HD HERO's 720p30 mode (8 Mbit/s). */
static const struct {
    const char *name;
    camfx_params_t p;
} presets[] = {
    /* none: every effect off; the AE and codec values are those a knob
     * that turns them on starts from */
    {"none", {0, 0, 0, 0, 0, 0, 0, 118, 8, 0.25, 8, 0, 0, 0, CAMFX_CODEC_NONE, 0,
              8e6 / (1280.0 * 720.0 * 30.0)}},
    {"paper",
     {/* shot */ 0.04, /* read */ 1.0, /* prnu */ 0.005, /* dsnu */ 0.5,
      /* exposure_ms */ 20, /* focal_px */ 0,
      /* ae */ 1, /* ae_target */ 118, /* ae_lag */ 8, /* ae_min */ 0.25, /* ae_max */ 8,
      /* vignette */ 0.3, /* k1 */ -0.08, /* k2 */ 0.01,
      /* codec */ CAMFX_CODEC_H264, /* bitrate_kbps */ 0,
      /* bpp: 8e6 bit/s / (1280 * 720 px * 30 /s) */ 8e6 / (1280.0 * 720.0 * 30.0)}},
};

int camfx_preset(const char *name, camfx_params_t *p)
{
    size_t i;
    for (i = 0; i < sizeof presets / sizeof presets[0]; i++) {
        if (!strcmp(name, presets[i].name)) {
            *p = presets[i].p;
            return 0;
        }
    }
    return -1;
}

int camfx_noisy(const camfx_params_t *p)
{
    return p->shot > 0 || p->read > 0;
}

int camfx_active(const camfx_params_t *p)
{
    return camfx_noisy(p) || p->prnu > 0 || p->dsnu > 0 || p->exposure_ms > 0 || p->ae ||
           p->vignette > 0 || p->k1 != 0 || p->k2 != 0;
}

int camfx_check(const camfx_params_t *p, char *msg, size_t n)
{
    const char *bad = NULL;
    if (!(p->shot >= 0 && p->shot <= 100)) {
        bad = "shot noise must be 0..100 DN";
    } else if (!(p->read >= 0 && p->read <= 100)) {
        bad = "read noise must be 0..100 DN";
    } else if (!(p->prnu >= 0 && p->prnu <= 0.5)) {
        bad = "PRNU must be 0..0.5";
    } else if (!(p->dsnu >= 0 && p->dsnu <= 50)) {
        bad = "DSNU must be 0..50 DN";
    } else if (!(p->exposure_ms >= 0 && p->exposure_ms <= 1000)) {
        bad = "exposure must be 0..1000 ms";
    } else if (!(p->focal_px >= 0 && p->focal_px <= 1e5)) {
        bad = "focal length must be 0..1e5 px";
    } else if (!(p->ae_target > 0 && p->ae_target < 255)) {
        bad = "AE target must be inside 0..255 DN";
    } else if (!(p->ae_lag >= 1 && p->ae_lag <= 1000)) {
        bad = "AE lag must be 1..1000 frames";
    } else if (!(p->ae_min > 0 && p->ae_min <= 1 && p->ae_max >= 1 && p->ae_max <= 64)) {
        bad = "AE gain range must be within 0..1 .. 1..64";
    } else if (!(p->vignette >= 0 && p->vignette <= 0.95)) {
        bad = "vignette must be 0..0.95";
    } else if (!(p->k1 >= -0.5 && p->k1 <= 0.5 && p->k2 >= -0.5 && p->k2 <= 0.5)) {
        bad = "distortion k1, k2 must be -0.5..0.5";
    } else if (p->codec < CAMFX_CODEC_NONE || p->codec > CAMFX_CODEC_MJPEG) {
        bad = "unknown codec";
    } else if (!(p->bitrate_kbps >= 0 && p->bitrate_kbps <= 1e6 && p->bpp >= 0 && p->bpp <= 24)) {
        bad = "bit rate must be 0..1e6 kbit/s";
    }
    if (bad) {
        snprintf(msg, n, "%s", bad);
        return -1;
    }
    return 0;
}

struct camfx {
    camfx_params_t p;
    int w, h;
    size_t npix;
    uint64_t seed;
    int32_t *ridx;   /* lens remap per output pixel: top-left source index (NULL: identity) */
    float *rfx, *rfy; /* and its bilinear weights */
    float *pad;      /* work: the input with a border of PAD replicated pixels */
    float *blur;     /* work: the motion-blurred ideal image */
    float *gain;     /* per pixel: vignetting x (1 + PRNU) */
    float *dark;     /* per pixel: DSNU offset, DN (NULL: none) */
    float *geo;      /* work: the frame after blur and lens */
    float *z;        /* work: the frame's standard normals */
    float q[NQ];     /* normal quantiles at (i + 0.5) / NQ */
    double ae;       /* gain of the next frame */
    float read2;     /* read^2 */
};

static uint64_t splitmix(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

/* Standard normal quantile (Acklam's rational approximation, relative error
 * 1.2e-9, enough for a 4096-entry table). */
static double norm_quantile(double u)
{
    static const double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                -2.759285104469687e+02, 1.383577518672690e+02,
                                -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                -1.556989798598866e+02, 6.680131188771972e+01,
                                -1.328068155288572e+01};
    static const double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                -2.400758277161838e+00, -2.549732539343734e+00,
                                4.374664141464968e+00, 2.938163982698783e+00};
    static const double d[4] = {7.784695709041462e-03, 3.224671290700398e-01,
                                2.445134137142996e+00, 3.754408661907416e+00};
    double q, r;
    if (u < 0.02425 || u > 1 - 0.02425) {
        q = sqrt(-2 * dm_log(u < 0.5 ? u : 1 - u));
        r = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
        return u < 0.5 ? r : -r;
    }
    q = u - 0.5;
    r = q * q;
    return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
           (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

/* Fill z[0..n-1] with standard normals from the quantile table, stream s:
 * one 64-bit hash of (s, k) gives 5 draws of 12 bits. */
static HOT_INLINE void normals(const camfx_t *c, uint64_t s, float *z, size_t n)
{
    size_t i = 0, k = 0;
    uint64_t x;
    for (; i + 5 <= n; i += 5, k++) { /* whole hashes: no test per draw */
        x = splitmix(s ^ splitmix(k));
        z[i] = c->q[x & (NQ - 1)];
        z[i + 1] = c->q[(x >> 12) & (NQ - 1)];
        z[i + 2] = c->q[(x >> 24) & (NQ - 1)];
        z[i + 3] = c->q[(x >> 36) & (NQ - 1)];
        z[i + 4] = c->q[(x >> 48) & (NQ - 1)];
    }
    for (x = splitmix(s ^ splitmix(k)); i < n; i++, x >>= 12) {
        z[i] = c->q[x & (NQ - 1)];
    }
}

static double focal(const camfx_t *c)
{
    return c->p.focal_px > 0 ? c->p.focal_px : (double)c->h;
}

/* The lens remap: for each output pixel, the ideal position it shows. */
static void build_remap(camfx_t *c)
{
    double f = focal(c), cx = 0.5 * c->w, cy = 0.5 * c->h;
    double k1 = c->p.k1, k2 = c->p.k2, rc = sqrt(cx * cx + cy * cy) / f, ruc, s;
    int col, row, it;
    /* the corner's ideal radius ruc: r_d(ruc) = rc; the table then scales
     * ideal radii by s = rc / ruc so that the corner shows the corner (the
     * centre is magnified by 1 / s under barrel distortion) */
    ruc = rc;
    for (it = 0; it < 50; it++) {
        ruc = rc / (1 + k1 * ruc * ruc + k2 * ruc * ruc * ruc * ruc);
    }
    s = rc / ruc;
    for (row = 0; row < c->h; row++) {
        for (col = 0; col < c->w; col++) {
            double x = (col + 0.5 - cx) / f, y = (row + 0.5 - cy) / f;
            double rd = sqrt(x * x + y * y), ru = rd, m;
            for (it = 0; it < 50; it++) {
                ru = rd / (1 + k1 * ru * ru + k2 * ru * ru * ru * ru);
            }
            double sxp, syp;
            int x0, y0;
            size_t k = (size_t)row * c->w + col;
            m = (rd > 0 ? ru / rd : 1) * s;
            /* source position in pixels from the top-left corner, the
             * pixel centres at +0.5: bilinear between x0, x0 + 1 */
            sxp = x * m * f + cx - 0.5;
            syp = y * m * f + cy - 0.5;
            if (sxp < 0) sxp = 0;
            if (syp < 0) syp = 0;
            if (sxp > c->w - 1) sxp = c->w - 1;
            if (syp > c->h - 1) syp = c->h - 1;
            x0 = (int)sxp;
            y0 = (int)syp;
            if (x0 > c->w - 2) x0 = c->w - 2 < 0 ? 0 : c->w - 2;
            if (y0 > c->h - 2) y0 = c->h - 2 < 0 ? 0 : c->h - 2;
            c->ridx[k] = (int32_t)((size_t)y0 * c->w + x0);
            c->rfx[k] = c->w > 1 ? (float)(sxp - x0) : 0;
            c->rfy[k] = c->h > 1 ? (float)(syp - y0) : 0;
        }
    }
}

camfx_t *camfx_new(const camfx_params_t *p, int width, int height, uint64_t seed)
{
    camfx_t *c;
    char msg[80];
    size_t i;
    if (width < 1 || height < 1 || camfx_check(p, msg, sizeof msg) != 0) {
        return NULL;
    }
    c = calloc(1, sizeof *c);
    if (!c) {
        return NULL;
    }
    c->p = *p;
    c->w = width;
    c->h = height;
    c->npix = (size_t)width * (size_t)height;
    c->seed = seed;
    c->ae = 1.0;
    c->read2 = (float)(p->read * p->read);
    for (i = 0; i < NQ; i++) {
        c->q[i] = (float)norm_quantile((i + 0.5) / NQ);
    }
    c->gain = malloc(c->npix * sizeof *c->gain);
    c->geo = malloc(c->npix * sizeof *c->geo);
    c->z = malloc(c->npix * sizeof *c->z);
    if (!c->gain || !c->geo || !c->z) {
        camfx_free(c);
        return NULL;
    }
    if (p->exposure_ms > 0) {
        c->pad = malloc((size_t)(width + 2 * PAD) * (size_t)(height + 2 * PAD) * sizeof *c->pad);
        c->blur = malloc(c->npix * sizeof *c->blur);
        if (!c->pad || !c->blur) {
            camfx_free(c);
            return NULL;
        }
    }
    if ((p->k1 != 0 || p->k2 != 0) && width > 1 && height > 1) {
        c->ridx = malloc(c->npix * sizeof *c->ridx);
        c->rfx = malloc(c->npix * sizeof *c->rfx);
        c->rfy = malloc(c->npix * sizeof *c->rfy);
        if (!c->ridx || !c->rfx || !c->rfy) {
            camfx_free(c);
            return NULL;
        }
        build_remap(c);
    }
    /* vignetting: gain(r) = 1 / (1 + (r / fv)^2)^2, corner 1 - vignette */
    {
        double cx = 0.5 * width, cy = 0.5 * height, rc2 = cx * cx + cy * cy, a = 0;
        int col, row;
        if (p->vignette > 0) {
            a = (1 / sqrt(1 - p->vignette) - 1) / rc2; /* 1 / fv^2 */
        }
        normals(c, splitmix(seed ^ 0x50524E55ULL), c->geo, c->npix); /* "PRNU" */
        for (row = 0; row < height; row++) {
            for (col = 0; col < width; col++) {
                double x = col + 0.5 - cx, y = row + 0.5 - cy, v = 1 + a * (x * x + y * y);
                size_t k = (size_t)row * width + col;
                double gk = 1 / (v * v) * (1 + p->prnu * c->geo[k]);
                c->gain[k] = (float)(gk > 0 ? gk : 0); /* never negative: sqrtf's argument */
            }
        }
    }
    if (p->dsnu > 0) {
        c->dark = malloc(c->npix * sizeof *c->dark);
        if (!c->dark) {
            camfx_free(c);
            return NULL;
        }
        normals(c, splitmix(seed ^ 0x44534E55ULL), c->dark, c->npix); /* "DSNU" */
        for (i = 0; i < c->npix; i++) {
            c->dark[i] *= (float)p->dsnu;
        }
    }
    return c;
}

void camfx_free(camfx_t *c)
{
    if (c) {
        free(c->ridx);
        free(c->rfx);
        free(c->rfy);
        free(c->pad);
        free(c->blur);
        free(c->gain);
        free(c->dark);
        free(c->geo);
        free(c->z);
        free(c);
    }
}

double camfx_gain(const camfx_t *c)
{
    return c->ae;
}

/* sin and cos of a small angle (|a| < 0.5 rad) by their Taylor series:
 * no libm call per frame (the same bits on every CPU) */
static void sincos_small(double a, double *s, double *co)
{
    double a2 = a * a;
    *s = a * (1 - a2 / 6 * (1 - a2 / 20 * (1 - a2 / 42 * (1 - a2 / 72))));
    *co = 1 - a2 / 2 * (1 - a2 / 12 * (1 - a2 / 30 * (1 - a2 / 56 * (1 - a2 / 90))));
}

/* The motion blur into c->blur (input * K, not yet divided): K copies of
 * the frame, each moved by its sample's rotation and shift; a tile of TILE x
 * TILE pixels takes its centre's displacement (the rotation's spread over
 * a tile: |angle| x 11 px, a tenth of a pixel at 0.01 rad) and so one set
 * of bilinear weights. Returns K. */
HOT_AVX2 static int blur(camfx_t *c, const uint8_t *in, const double w[3])
{
    int W = c->w, H = c->h, PW = W + 2 * PAD, K = 1, j, col, row, tx, ty;
    float cs[CAMFX_BLUR_MAX], sn[CAMFX_BLUR_MAX], sx[CAMFX_BLUR_MAX], sy[CAMFX_BLUR_MAX];
    double cx = 0.5 * W, cy = 0.5 * H;
    /* over the exposure, about the frame's time: the image turns by
     * w_z t (a head turning counter-clockwise about its backward z sees
     * the room turn clockwise, which is counter-clockwise in rows that grow
     * down), shifts by f w_y t to the right (a yaw to the left) and by
     * f w_x t down (a pitch up) */
    double te = 1e-3 * c->p.exposure_ms, f = focal(c);
    double ang = w[2] * te, dx = f * w[1] * te, dy = f * w[0] * te;
    double len = fabs(ang) * sqrt(cx * cx + cy * cy) + sqrt(dx * dx + dy * dy);
    if (fabs(ang) > 0.1) {
        ang = ang > 0 ? 0.1 : -0.1;
    }
    if (len < 0.25) {
        return 0;
    }
    K = (int)ceil(len) + 1;
    if (K > CAMFX_BLUR_MAX) {
        K = CAMFX_BLUR_MAX;
    }
    for (j = 0; j < K; j++) {
        double u = (j + 0.5) / K - 0.5, s, co;
        sincos_small(ang * u, &s, &co);
        cs[j] = (float)co;
        sn[j] = (float)s;
        sx[j] = (float)(dx * u);
        sy[j] = (float)(dy * u);
    }
    /* the padded input: border pixels replicated */
    for (row = -PAD; row < H + PAD; row++) {
        const uint8_t *src = in + (size_t)(row < 0 ? 0 : row >= H ? H - 1 : row) * W;
        float *d = c->pad + (size_t)(row + PAD) * PW;
        for (col = 0; col < PAD; col++) {
            d[col] = src[0];
            d[PAD + W + col] = src[W - 1];
        }
        for (col = 0; col < W; col++) {
            d[PAD + col] = src[col];
        }
    }
    memset(c->blur, 0, c->npix * sizeof *c->blur);
    for (ty = 0; ty < H; ty += TILE) {
        for (tx = 0; tx < W; tx += TILE) {
            int tw = W - tx < TILE ? W - tx : TILE, th = H - ty < TILE ? H - ty : TILE;
            float px = (float)(tx + 0.5 * tw - cx), py = (float)(ty + 0.5 * th - cy);
            for (j = 0; j < K; j++) {
                float ddx = cs[j] * px - sn[j] * py + sx[j] - px;
                float ddy = sn[j] * px + cs[j] * py + sy[j] - py;
                int ix, iy, r;
                float fx, fy, w00, w01, w10, w11;
                if (ddx > PAD - 1) ddx = PAD - 1;
                if (ddx < 1 - PAD) ddx = 1 - PAD;
                if (ddy > PAD - 1) ddy = PAD - 1;
                if (ddy < 1 - PAD) ddy = 1 - PAD;
                ix = (int)floorf(ddx);
                iy = (int)floorf(ddy);
                fx = ddx - (float)ix;
                fy = ddy - (float)iy;
                w00 = (1 - fx) * (1 - fy);
                w01 = fx * (1 - fy);
                w10 = (1 - fx) * fy;
                w11 = fx * fy;
                for (r = 0; r < th; r++) {
                    const float *p0 = c->pad + (size_t)(ty + r + iy + PAD) * PW + (tx + ix + PAD);
                    const float *p1 = p0 + PW;
                    float *o = c->blur + (size_t)(ty + r) * W + tx;
                    int q;
                    for (q = 0; q < tw; q++) {
                        o[q] += w00 * p0[q] + w01 * p0[q + 1] + w10 * p1[q] + w11 * p1[q + 1];
                    }
                }
            }
        }
    }
    return K;
}

/* Stages 1 and 2 into c->geo. */
static HOT_INLINE void geometry(camfx_t *c, const uint8_t *in, const double w[3])
{
    int K = w && c->p.exposure_ms > 0 ? blur(c, in, w) : 0, W = c->w;
    size_t k;
    if (K == 0) {
        if (!c->ridx) {
            for (k = 0; k < c->npix; k++) {
                c->geo[k] = in[k];
            }
            return;
        }
        for (k = 0; k < c->npix; k++) {
            const uint8_t *p = in + c->ridx[k];
            float fx = c->rfx[k], a = p[0] + fx * (float)(p[1] - p[0]);
            float b = p[W] + fx * (float)(p[W + 1] - p[W]);
            c->geo[k] = a + c->rfy[k] * (b - a);
        }
        return;
    }
    {
        float inv = 1.0f / (float)K;
        if (!c->ridx) {
            for (k = 0; k < c->npix; k++) {
                c->geo[k] = c->blur[k] * inv;
            }
            return;
        }
        for (k = 0; k < c->npix; k++) {
            const float *p = c->blur + c->ridx[k];
            float fx = c->rfx[k], a = p[0] + fx * (p[1] - p[0]);
            float b = p[W] + fx * (p[W + 1] - p[W]);
            c->geo[k] = (a + c->rfy[k] * (b - a)) * inv;
        }
    }
}

HOT_AVX2 void camfx_frame(camfx_t *c, const uint8_t *in, uint8_t *out, const double w[3], long index)
{
    float g = (float)c->ae, shot = (float)(c->p.shot * c->ae), read2 = c->read2;
    float *v = c->geo, *z = c->z;
    const float *gain = c->gain;
    uint64_t s = splitmix(c->seed ^ splitmix((uint64_t)index ^ 0x4E4F495345ULL)); /* "NOISE" */
    size_t k, n = c->npix;
    uint64_t sum = 0;
    geometry(c, in, w);
    /* plain loops, one operation each, for the vectoriser (the same
     * float operations per pixel in the same order as one loop) */
    for (k = 0; k < n; k++) {
        v[k] = v[k] * gain[k] * g;
    }
    if (camfx_noisy(&c->p)) {
        normals(c, s, z, n);
        for (k = 0; k < n; k++) {
            v[k] += sqrtf(shot * v[k] + read2) * z[k];
        }
    }
    if (c->dark) {
        for (k = 0; k < n; k++) {
            v[k] += c->dark[k];
        }
    }
    for (k = 0; k < n; k++) { /* clip, round (x >= 0: + 0.5, truncate) */
        float x = v[k] < 0 ? 0 : v[k];
        x = x > 255 ? 255 : x;
        out[k] = (uint8_t)(int)(x + 0.5f);
    }
    for (k = 0; k < n; k++) {
        sum += out[k];
    }
    if (c->p.ae) {
        double mean = (double)sum / (double)c->npix, want;
        if (mean < 0.5) {
            mean = 0.5;
        }
        want = c->ae * c->p.ae_target / mean;
        c->ae += (want - c->ae) / c->p.ae_lag;
        if (c->ae < c->p.ae_min) {
            c->ae = c->p.ae_min;
        }
        if (c->ae > c->p.ae_max) {
            c->ae = c->p.ae_max;
        }
    }
}
