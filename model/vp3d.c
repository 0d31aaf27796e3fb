/*
 * vp3d: see vp3d.h and docs/vvp.md, section "vp3d".
 *
 * Q formats: a, b, s, t, normalised image coordinates in Q.14 (int32; s
 * stored times VP3D_W_ONE with the edge's weight in the low bits, es[]);
 * votes int16 counts; least-squares sums int64 (weighted Q.14 sums and
 * Q.28 sums of products; the normal equations' two products in 128 bits,
 * wide_t); angles Q9.22 deg; unit vectors and confidences Q2.30.
 * Rounding: divisions by fx_divr64 (half away from zero), shifts by
 * fx_rshr* (half up) unless said otherwise.
 */
#include "vp3d_internal.h"

/* |gx| of a sharp step of 1 grey level: (2 P0 + 2 P1 + P2) (D0 + D1) */
#define KSTEP ((2 * P0 + 2 * P1 + P2) * (D0 + D1))
#define GATE1 768   /* Q.14 residual gates of the three least-squares passes */
#define GATE2 512
#define GATE3 256
#define GATE_CONF 384 /* inlier gate counted for the confidence (~1.3 deg) */
#define RATIO_MIN 10  /* % of the kept edges that must be inliers */

void vp3d_config_default(vp3d_config_t *c, uint16_t width, uint16_t height)
{
    /* k = 2 from 400 columns on (the edges of a camera's ~1 px lens blur
     * are then about 1 decimated pixel wide, where the derivative filter's
     * orientation is most exact: docs/vvp.md "vp3d"), more where the
     * decimated width would pass 640 */
    unsigned k = width < 400u ? 1u : (width + 639u) / 640u;
    k = width >= 400u && k < 2u ? 2u : k;
    c->width = width;
    c->height = height;
    c->k = (uint8_t)(k < 1 ? 1 : (k > VP3D_MAX_K ? VP3D_MAX_K : k));
    /* 60 deg horizontal field of view: f = (W / 2) / tan 30 deg = W * 0.8660254 */
    c->fx4 = (int32_t)(((int64_t)width * 16 * 8660254 + 5000000) / 10000000);
    c->fy4 = c->fx4;
    c->cx4 = (int32_t)width * 8;
    c->cy4 = (int32_t)height * 8;
}

int vp3d_init(vp3d_t *v, const vp3d_config_t *c)
{
    unsigned wd, hd, i;
    if (c->k < 1 || c->k > VP3D_MAX_K || c->width > VP3D_MAX_W || c->height > VP3D_MAX_H ||
        c->width < 5u * c->k || c->height < 5u * c->k || c->fx4 < 16 || c->fy4 < 16 ||
        c->fx4 > (1 << 22) || c->fy4 > (1 << 22) || c->cx4 < -(1 << 20) ||
        c->cx4 > (1 << 20) || c->cy4 < -(1 << 20) || c->cy4 > (1 << 20)) {
        return VP3D_EPARAM;
    }
    wd = c->width / c->k;
    hd = c->height / c->k;
    if (wd > VP3D_MAX_WD) {
        return VP3D_EPARAM;
    }
    /* fy / fx within [1/2, 2] */
    if ((int64_t)c->fy4 * 2 < c->fx4 || (int64_t)c->fx4 * 2 < c->fy4) {
        return VP3D_EPARAM;
    }
    v->c = *c;
    v->wd = (uint16_t)wd;
    v->hd = (uint16_t)hd;
    for (i = 0; i < wd; i++) {
        /* block i covers columns ik .. ik + k - 1: centre ik + k/2 */
        int64_t rx4 = (int64_t)16 * i * c->k + 8 * c->k - c->cx4;
        v->xn[i] = (int32_t)fx_divr64(rx4 * ONE14, c->fx4);
    }
    v->q14 = (int32_t)fx_divr64((int64_t)c->fy4 * ONE14, c->fx4);
    v->n_min = (int32_t)((wd + hd) / 10u);
    if (v->n_min < 16) {
        v->n_min = 16;
    }
    v->in_frame = 0;
    v->valid = 0;
    v->sa = 0;
    v->sb = 0;
    v->sconf = 0;
    v->va = v->vb = 0;
    v->cn = 0;
    v->ca = v->cb = 0;
    v->frames = 0;
    return VP3D_OK;
}

int vp3d_frame_begin(vp3d_t *v)
{
    unsigned i;
    for (i = 0; i < v->wd; i++) {
        v->acc[i] = 0;
    }
    v->ncl[0] = v->ncl[1] = 0; /* no candidates above the first row */
    v->cur = 0;
    v->in_rows = 0;
    v->d_rows = 0;
    v->kr = 0;
    v->n_edges = 0;
    v->stride = 1;
    v->n_cand = 0;
    v->in_frame = 1;
    return VP3D_OK;
}

/* Keep one edge (s, t) of least-squares weight w (1 .. VP3D_W_MAX),
 * thinning the list when it is full; vote: it votes in the Hough grid
 * (every other pixel of a chain, candidate()). */
static void edge_add(vp3d_t *v, int32_t s, int32_t t, unsigned vote, unsigned w)
{
    uint32_t c = v->n_cand++;
    if ((c & (uint32_t)(v->stride - 1u)) != 0) {
        return;
    }
    if (v->n_edges == VP3D_MAX_EDGES) {
        unsigned i;
        for (i = 0; i < VP3D_MAX_EDGES / 2; i++) {
            v->es[i] = v->es[2 * i];
            v->et[i] = v->et[2 * i];
        }
        for (i = 0; i < VP3D_MAX_EDGES / 64; i++) { /* bit 2 i -> bit i */
            uint32_t w = 0, lo = v->evote[2 * i], hi = v->evote[2 * i + 1];
            unsigned b;
            for (b = 0; b < 16; b++) {
                w |= ((lo >> (2 * b)) & 1u) << b;
                w |= ((hi >> (2 * b)) & 1u) << (b + 16);
            }
            v->evote[i] = w;
        }
        v->n_edges = VP3D_MAX_EDGES / 2;
        v->stride = (uint16_t)(v->stride * 2u);
        if ((c & (uint32_t)(v->stride - 1u)) != 0) {
            return;
        }
    }
    v->es[v->n_edges] = s * VP3D_W_ONE + (int32_t)w; /* |s| <= 2.5: < 2^23 */
    v->et[v->n_edges] = t;
    if ((v->n_edges & 31u) == 0) {
        v->evote[v->n_edges >> 5] = 0;
    }
    v->evote[v->n_edges >> 5] |= (uint32_t)(vote != 0) << (v->n_edges & 31u);
    v->n_edges++;
}

/* Edge coherence: the longest chain among the previous row's candidates
 * (x, y) = (|gx|, gy sign(gx)) in columns i - 1, i, i + 1 whose
 * orientation agrees with this one's, |y1/x1 - y/x| <= VP3D_COH_N /
 * VP3D_COH_D (exact integers: each product < 2^47); 0 when none. */
static int agrees(int32_t x1, int32_t y1, int32_t x, int32_t y)
{
    int64_t d = (int64_t)y1 * x - (int64_t)y * x1;
    return x1 > 0 && VP3D_COH_D * (d < 0 ? -d : d) <= VP3D_COH_N * (int64_t)x1 * x;
}

/* gx of column i (2 .. wd - 3) from the smoothed row; 0 outside. */
static int32_t gx_at(const int32_t *sv, unsigned wd, unsigned i)
{
    if (i < 2u || i + 2u >= wd) {
        return 0;
    }
    return D0 * (sv[i + 2] - sv[i - 2]) + D1 * (sv[i + 1] - sv[i - 1]);
}

/* Column i passed the contrast and row-maximum tests with gx: its gy (the
 * derivative down the columns, smoothed along the row), the near-vertical
 * test, the coherence chain and, from the VP3D_RUN_MIN-th pixel of a chain
 * on, the edge (s, t). */
VP3D_NOINLINE void vp3d_candidate(vp3d_t *v, vp3d_rowctx_t *c, unsigned i, int32_t gx)
{
    static const int32_t P[5] = {P0, P1, P2, P1, P0};
    int32_t gy = 0, ax = iabs32(gx), y, s, t;

    unsigned m, run = 0, q;
    vp3d_cand_t *cl;
    for (m = 0; m < 5; m++) {
        unsigned x = i + m - 2u;
        gy += P[m] * (D0 * ((int32_t)c->r4[x] - c->r0[x]) + D1 * ((int32_t)c->r3[x] - c->r1[x]));
    }
    if (4 * (int64_t)iabs32(gy) > 5 * (int64_t)ax) {
        return;
    }
    y = gx < 0 ? -gy : gy;
    /* the row above's candidates in columns i - 1 .. i + 1 (no two
     * candidates of a row are neighbours: the row-maximum test) */
    while (c->p < c->np && c->prev[c->p].col + 1u < i) {
        c->p++;
    }
    for (q = c->p; q < c->np && c->prev[q].col <= i + 1u; q++) {
        if (agrees(c->prev[q].x, c->prev[q].y, ax, y) && c->prev[q].run > run) {
            run = c->prev[q].run;
        }
    }
    run++;
    cl = &v->cl[v->cur][v->ncl[v->cur]++];
    cl->x = ax;
    cl->y = y;
    cl->col = (uint16_t)i;
    cl->run = (uint8_t)(run > 255u ? 255u : run);
    if (run < VP3D_RUN_MIN) {
        return;
    }
    /* s = (gy fy) / (gx fx) in Q.14 (|s| <= 2.5), rounded */
    {
        /* fx_divr64's rounding (half away from zero), its 32-bit division
         * inline when the rounded numerator fits (every k = 1 frame of
         * square pixels) */
        uint64_t un = (uint64_t)(uint32_t)iabs32(y) * (uint32_t)v->q14 + (uint32_t)(ax / 2);
        uint32_t q = (un >> 32) == 0 ? (uint32_t)un / (uint32_t)ax : (uint32_t)fx_udiv64(un, (uint64_t)ax);
        s = y >= 0 ? (int32_t)q : -(int32_t)q;
    }
    /* t = x + y s */
    t = v->xn[i] + (int32_t)fx_rshr64((int64_t)c->yn * s, 14);
    if (t > 3 * ONE14 || t < -3 * ONE14) {
        return; /* beyond a 143 deg field of view: keeps the vote in 32 bits */
    }
    /* the 5th, 7th, ... pixel of a chain votes (coarse_vote; every pixel
     * from the 255th on): every kept edge counts in the least squares,
     * weighted by its chain's length so far (at most VP3D_W_MAX: step 6) */
    edge_add(v, s, t, ((cl->run - VP3D_RUN_MIN) & 1u) == 0,
             cl->run > VP3D_W_MAX ? VP3D_W_MAX : cl->run);
}

/* Decimated row j (0-based) is the centre of the five rows in the ring:
 * the separable 5 x 5 derivative (P, D above); a sharp step of c grey
 * levels gives |gx| = KSTEP c k^2 in block-sum units. Then the
 * near-vertical candidates (candidate()). The column smoothing runs on
 * two columns at once in 32 bits where the rows are single pixels (k = 1:
 * every partial sum < 2^16, so the two 16-bit halves never carry into each
 * other and the sums are exact), gx on the smoothed row's central
 * differences u_i = sv[i + 1] - sv[i - 1]: gx_i = D0 (u_(i+1) + u_(i-1)) +
 * D1 u_i; gy only where gx passes. The results are those of the plain
 * per-pixel filter (docs/vvp.md "vp3d", step 2). */
static void process_row(vp3d_t *v, unsigned j)
{
    vp3d_rowctx_t c;
    unsigned wd = v->wd, i;
    int32_t *sv = v->gx; /* the column-smoothed row */
    const int32_t tmin = KSTEP * VP3D_STEP_MIN * v->c.k * v->c.k;
    /* normalised y of this row's centre, Q.14 */
    int64_t ry4 = (int64_t)16 * j * v->c.k + 8 * v->c.k - v->c.cy4;
    c.r0 = v->ring[(j + 3) % 5];
    c.r1 = v->ring[(j + 4) % 5];
    c.r2 = v->ring[j % 5];
    c.r3 = v->ring[(j + 1) % 5];
    c.r4 = v->ring[(j + 2) % 5];
    c.yn = (int32_t)fx_divr64(ry4 * ONE14, v->c.fy4);
    c.prev = v->cl[v->cur];
    c.np = v->ncl[v->cur];
    c.p = 0;
    v->cur ^= 1u;
    v->ncl[v->cur] = 0;
#if VP3D_DSP
    if (v->c.k == 1 && (wd & 1u) == 0) {
        vp3d_row_dsp(v, &c, tmin);
        return;
    }
#endif
    if (v->c.k == 1) {
        /* rows of pixels: 80 x 255 < 2^16 per half */
        for (i = 0; i + 1 < wd; i += 2) {
#define W2(r) ((uint32_t)(r)[i] | (uint32_t)(r)[i + 1] << 16) /* columns i, i + 1 */
            uint32_t sw = P0 * (W2(c.r0) + W2(c.r4)) + P1 * (W2(c.r1) + W2(c.r3)) + P2 * W2(c.r2);
#undef W2
            sv[i] = (int32_t)(sw & 0xFFFFu);
            sv[i + 1] = (int32_t)(sw >> 16);
        }
        for (; i < wd; i++) {
            sv[i] = P0 * ((int32_t)c.r0[i] + c.r4[i]) + P1 * ((int32_t)c.r1[i] + c.r3[i]) +
                    P2 * (int32_t)c.r2[i];
        }
    } else {
        for (i = 0; i < wd; i++) {
            sv[i] = P0 * ((int32_t)c.r0[i] + c.r4[i]) + P1 * ((int32_t)c.r1[i] + c.r3[i]) +
                    P2 * (int32_t)c.r2[i];
        }
    }
    /* |gx| of columns 2 .. wd - 3, two columns a step (columns 1 and
     * wd - 2 count as 0); a column is tested once its right neighbour's
     * |gx| is known: at least tmin, at least the left neighbour's, above
     * the right one's (non-maximum suppression along the row) */
    {
        const int32_t *p = sv + 2, *end = sv + (wd - 2u);
        int32_t um1 = sv[2] - sv[0], u0 = sv[3] - sv[1]; /* u_(i-1), u_i */
        int32_t al = 0, am = 0; /* |gx| of columns i - 2, i - 1 */
        while (p + 1 < end) {
            int32_t u1 = p[2] - p[0], u2 = p[3] - p[1];  /* u_(i+1), u_(i+2) */
            int32_t a0 = iabs32(D0 * (u1 + um1) + D1 * u0); /* |gx_i| */
            int32_t a1 = iabs32(D0 * (u2 + u0) + D1 * u1);  /* |gx_(i+1)| */
            if (am >= tmin && am >= al && am > a0) {
                vp3d_candidate(v, &c, (unsigned)(p - sv) - 1u, gx_at(sv, wd, (unsigned)(p - sv) - 1u));
            }
            if (a0 >= tmin && a0 >= am && a0 > a1) {
                vp3d_candidate(v, &c, (unsigned)(p - sv), gx_at(sv, wd, (unsigned)(p - sv)));
            }
            um1 = u1;
            u0 = u2;
            al = a0;
            am = a1;
            p += 2;
        }
        if (p < end) { /* wd odd: column wd - 3 */
            int32_t a0 = iabs32(D0 * (p[2] - p[0] + um1) + D1 * u0);
            if (am >= tmin && am >= al && am > a0) {
                vp3d_candidate(v, &c, (unsigned)(p - sv) - 1u, gx_at(sv, wd, (unsigned)(p - sv) - 1u));
            }
            al = am;
            am = a0;
        }
        if (am >= tmin && am >= al) { /* column wd - 3, its right neighbour 0 */
            vp3d_candidate(v, &c, wd - 3u, gx_at(sv, wd, wd - 3u));
        }
    }
}

int vp3d_row(vp3d_t *v, const uint8_t *row)
{
    unsigned i, k = v->c.k, wd = v->wd;
    if (!v->in_frame || v->in_rows >= v->c.height) {
        return VP3D_ESEQ;
    }
    v->in_rows++;
    if (v->d_rows >= v->hd) {
        return VP3D_OK; /* rows below the last full block */
    }
    if (k == 1) {
        /* straight into the ring */
        uint16_t *dst = v->ring[v->d_rows % 5];
        for (i = 0; i < wd; i++) {
            dst[i] = row[i];
        }
    } else if (++v->kr < k) {
        for (i = 0; i < wd; i++) {
            const uint8_t *p = row + i * k;
            unsigned m, sum = 0;
            for (m = 0; m < k; m++) {
                sum += p[m];
            }
            v->acc[i] = (uint16_t)(v->acc[i] + sum);
        }
        return VP3D_OK;
    } else {
        /* the block's last row: its sums into the ring */
        uint16_t *dst = v->ring[v->d_rows % 5];
        v->kr = 0;
        for (i = 0; i < wd; i++) {
            const uint8_t *p = row + i * k;
            unsigned m, sum = 0;
            for (m = 0; m < k; m++) {
                sum += p[m];
            }
            dst[i] = (uint16_t)(v->acc[i] + sum);
            v->acc[i] = 0;
        }
    }
    v->d_rows++;
    if (v->d_rows >= 5) {
        process_row(v, v->d_rows - 3u);
    }
    return VP3D_OK;
}

/* Up-vector and angles of (a, b): u ~ (a, -1, b). */
static void ab_angles(int32_t a, int32_t b, int32_t u[3], int32_t *theta, int32_t *pitch)
{
    uint64_t h2 = (uint64_t)((int64_t)a * a) + ((uint64_t)1 << 28); /* Q.28 */
    uint32_t h = fx_isqrt64(h2);                                      /* Q.14 */
    if (u) {
        /* |(a, -1, b)| in Q.28 (a^2 + b^2 + 1 < 2^31 in Q.28) */
        uint32_t n = fx_isqrt64((h2 + (uint64_t)((int64_t)b * b)) << 28);
        u[0] = (int32_t)fx_divr64((int64_t)a * ((int64_t)1 << 44), n);
        u[1] = (int32_t)fx_divr64(-((int64_t)1 << 58), n);
        u[2] = (int32_t)fx_divr64((int64_t)b * ((int64_t)1 << 44), n);
    }
    *theta = fx_ang_to_deg(fx_atan2(ONE14, a));
    *pitch = fx_ang_to_deg(fx_atan2(-b, (int32_t)h));
}

static int near_deg(int32_t x, int32_t y)
{
    int32_t d = x - y;
    return d <= (VP3D_GATE_DEG << FX_DEG_FRAC) && d >= -(VP3D_GATE_DEG << FX_DEG_FRAC);
}

/* cos 75 deg in Q2.30: two directions at least 75 deg apart are "orthogonal" */
#define ORTHO_DOT 277904574

/* The three least-squares passes from (*a, *b) and the confidence's inlier
 * count (*nin, 0 when a pass fails): 1 on success. */
static int solve(const vp3d_t *v, int32_t *a, int32_t *b, int32_t bfix, int *no_pitch,
                 uint32_t *nin)
{
    *nin = 0;
    if (vp3d_refine(v, a, b, GATE1, bfix, no_pitch) >= 2 && vp3d_refine(v, a, b, GATE2, bfix, no_pitch) >= 2 &&
        vp3d_refine(v, a, b, GATE3, bfix, no_pitch) >= 2) {
        *nin = vp3d_count_inliers(v, *a, *b, GATE_CONF);
        return 1;
    }
    return 0;
}

int vp3d_frame_end(vp3d_t *v, vp3d_result_t *out)
{
    int32_t a = 0, b = 0, conf = 0, th = 0, pi = 0;
    uint32_t flags = 0, nin = 0;
    int no_pitch = 0, est = 0;
    uint32_t sat = 0, nrival = 0;
    if (!v->in_frame || v->in_rows != v->c.height) {
        v->in_frame = 0;
        return VP3D_ESEQ;
    }
    v->in_frame = 0;
    if (v->n_edges >= (uint32_t)v->n_min) {
        int32_t bfix, best, a2, b2;
        int ci, cj, np2 = 0;
        best = vp3d_peak(v, -1, -1, &a, &b, &ci, &cj);
        bfix = v->valid ? v->sb : b;
        if (solve(v, &a, &b, bfix, &no_pitch, &nin)) {
            int32_t best2 = vp3d_peak(v, ci, cj, &a2, &b2, &ci, &cj);
            /* A second peak at least a third as strong, refined: when it is
             * (near) orthogonal to the first, one of the two is the
             * vertical and the other a horizontal direction whose lines
             * also look near-vertical (a floor's receding lines seen from
             * a camera pitched down): the vertical is taken to be the one
             * nearer the camera's upright -y (the larger -u_y: the smaller
             * total tilt), if it has at least half the inliers
             * (docs/vvp.md "vp3d", step 6). The vote being coarse to
             * fine, the second can have more votes than the first (the
             * coarse peak's window was not the fine grid's best): the two
             * then change places, as the whole grid's search would have
             * found them. */
            uint32_t nin2 = 0;
            if (3 * best2 >= best && solve(v, &a2, &b2, bfix, &np2, &nin2)) {
                if (best2 > best) {
                    int32_t x;
                    uint32_t xn;
                    int xp;
                    x = a, a = a2, a2 = x;
                    x = b, b = b2, b2 = x;
                    xn = nin, nin = nin2, nin2 = xn;
                    xp = no_pitch, no_pitch = np2, np2 = xp;
                    x = best, best = best2, best2 = x;
                }
            }
            if (3 * best2 >= best && nin2 > 0 && 2 * nin2 >= nin) {
                int32_t u1[3], u2[3], t1, p1, t2, p2;
                int64_t dot;
                ab_angles(a, b, u1, &t1, &p1);
                ab_angles(a2, b2, u2, &t2, &p2);
                dot = fx_asr64((int64_t)u1[0] * u2[0] + (int64_t)u1[1] * u2[1] +
                                   (int64_t)u1[2] * u2[2], 30);
                if (dot < ORTHO_DOT && dot > -ORTHO_DOT) {
                    if (u2[1] < u1[1]) {
                        a = a2;
                        b = b2;
                        nin = nin2;
                        no_pitch = np2;
                    }
                } else if (!(near_deg(t1, t2) && near_deg(p1, p2))) {
                    nrival = nin2; /* a distinct rival: lowers the confidence */
                }
            }
        }
        if (nin > 0) {
            /* inlier share and count, each mapped to 0..1 */
            if ((int32_t)nin >= v->n_min && nin * 100u >= RATIO_MIN * (uint32_t)v->n_edges &&
                a > -VP3D_AB_MAX && a < VP3D_AB_MAX && b > -VP3D_AB_MAX && b < VP3D_AB_MAX) {
                /* (ratio - 0.1) / 0.2 and n / (3 n_min), clamped, multiplied */
                int64_t r30 = fx_divr64((int64_t)nin << 30, v->n_edges); /* Q2.30 */
                int64_t c1 = (r30 - FX_RATIO(10, 100, 30)) * 5;
                int64_t c2 = fx_divr64((int64_t)nin << 30, 3 * (int64_t)v->n_min);
                c1 = c1 > FX_ONE_UNIT ? FX_ONE_UNIT : (c1 < 0 ? 0 : c1);
                c2 = c2 > FX_ONE_UNIT ? FX_ONE_UNIT : c2;
                conf = (int32_t)fx_rshr64(c1 * c2, 30);
                if (nrival > 0) {
                    /* against a distinct, non-orthogonal rival candidate:
                     * x 2 (nin - nrival) / nin, clamped; a tie is no
                     * estimate (docs/vvp.md "vp3d", step 7) */
                    int64_t c3 = fx_divr64(((int64_t)nin - nrival) * ((int64_t)1 << 31), nin);
                    c3 = c3 > FX_ONE_UNIT ? FX_ONE_UNIT : (c3 < 0 ? 0 : c3);
                    conf = (int32_t)fx_rshr64((int64_t)conf * c3, 30);
                }
                est = conf > 0;
            }
        }
    }
    if (!est) {
        flags |= VP3D_FLAG_NO_EST;
        v->sconf = (int32_t)fx_rshr64((int64_t)v->sconf * 3, 2); /* decays 1/4 per frame */
    } else {
        int32_t sth, spi;
        if (no_pitch) {
            flags |= VP3D_FLAG_NO_PITCH;
        }
        ab_angles(a, b, 0, &th, &pi);
        if (!v->valid) {
            v->sa = a;
            v->sb = b;
            v->sconf = conf;
            v->va = v->vb = 0;
            v->valid = 1;
            v->cn = 0;
        } else {
            ab_angles(v->sa, v->sb, 0, &sth, &spi);
            if (near_deg(th, sth) && (no_pitch || near_deg(pi, spi))) {
                /* alpha-beta (constant rate) filter: predicted = smoothed
                 * + rate, smoothed = predicted + alpha (new - predicted),
                 * rate += beta (new - predicted), alpha = 3/4 conf, beta =
                 * alpha^2 / (2 - alpha) (step 8) */
                int32_t w = (int32_t)fx_rshr64((int64_t)conf * 3, 2); /* alpha, Q2.30 */
                int32_t w2 = (int32_t)fx_rshr64((int64_t)w * w, 30);
                int32_t bw = (int32_t)fx_divr64((int64_t)w2 << 30, ((int64_t)2 << 30) - w);
                int32_t pa = fx_add(v->sa, v->va, &sat), pb = fx_add(v->sb, v->vb, &sat);
                int32_t ra = fx_sub(a, pa, &sat), rb = fx_sub(b, pb, &sat);
                v->sa = fx_add(pa, fx_mul(ra, w, 30, &sat), &sat);
                v->sb = fx_add(pb, fx_mul(rb, w, 30, &sat), &sat);
                v->va = fx_add(v->va, fx_mul(ra, bw, 30, &sat), &sat);
                v->vb = fx_add(v->vb, fx_mul(rb, bw, 30, &sat), &sat);
                v->sconf = v->sconf + (int32_t)fx_asr32(conf - v->sconf, 1);
                v->cn = 0;
            } else {
                int32_t cth, cpi;
                flags |= VP3D_FLAG_GATED;
                ab_angles(v->ca, v->cb, 0, &cth, &cpi);
                if (v->cn > 0 && near_deg(th, cth) && near_deg(pi, cpi)) {
                    v->cn++;
                } else {
                    v->cn = 1;
                }
                v->ca = a;
                v->cb = b;
                if (v->cn >= VP3D_REACQ_N) {
                    v->sa = a;
                    v->sb = b;
                    v->sconf = conf;
                    v->va = v->vb = 0;
                    v->cn = 0;
                    flags |= VP3D_FLAG_JUMP;
                }
            }
        }
    }
    if (v->valid) {
        ab_angles(v->sa, v->sb, out->u, &out->theta, &out->pitch);
        out->conf = v->sconf;
    } else {
        flags |= VP3D_FLAG_INVALID;
        out->u[0] = 0;
        out->u[1] = -FX_ONE_UNIT;
        out->u[2] = 0;
        out->theta = (int32_t)90 << FX_DEG_FRAC;
        out->pitch = 0;
        out->conf = 0;
    }
    out->theta_raw = est ? th : out->theta;
    out->pitch_raw = est ? pi : out->pitch;
    out->conf_raw = conf;
    out->edges = v->n_edges;
    out->inliers = (uint16_t)nin;
    out->flags = flags;
    out->frame = v->frames++;
    return VP3D_OK;
}

int vp3d_frame(vp3d_t *v, const uint8_t *img, uint32_t stride, vp3d_result_t *out)
{
    unsigned r;
    vp3d_frame_begin(v);
    for (r = 0; r < v->c.height; r++) {
        vp3d_row(v, img + (uint32_t)r * stride);
    }
    return vp3d_frame_end(v, out);
}
