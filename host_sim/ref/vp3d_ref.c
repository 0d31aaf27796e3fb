/* Double reference of model/vp3d; see vp3d_ref.h. */
#include "vp3d_ref.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../model/vp3d.h" /* grid sizes, flags, thresholds (no code) */

#define PI 3.14159265358979323846
#define AMAX 1.25
#define NA VP3D_NA
#define NB VP3D_NB

void vp3d_ref_cfg_default(vp3d_ref_cfg_t *c, int width, int height)
{
    int k = width < 400 ? 1 : (width + 639) / 640;
    k = width >= 400 && k < 2 ? 2 : k;
    c->width = width;
    c->height = height;
    c->k = k < 1 ? 1 : (k > 8 ? 8 : k);
    c->fx = c->fy = width / 2.0 / tan(30 * PI / 180);
    c->cx = width / 2.0;
    c->cy = height / 2.0;
}

int vp3d_ref_init(vp3d_ref_t *r, const vp3d_ref_cfg_t *c)
{
    memset(r, 0, sizeof *r);
    r->c = *c;
    return 0;
}

static void angles(double a, double b, double *th, double *pi)
{
    *th = atan2(1, a) * 180 / PI;
    *pi = atan2(-b, sqrt(1 + a * a)) * 180 / PI;
}

static unsigned char ew[VP3D_MAX_EDGES]; /* least-squares weights (model/vp3d.c candidate) */

/* weighted least squares on the inliers within gate (each edge weighted by
 * its chain's length so far, at most VP3D_W_MAX); returns the inlier count */
static int refine(const double *s, const double *t, int n, double *a, double *b, double gate,
                  double bfix)
{
    double N = 0, St = 0, Ss = 0, Stt = 0, Sts = 0, den;
    int e, cnt = 0;
    for (e = 0; e < n; e++) {
        double res = *a - s[e] - t[e] * *b, w = ew[e];
        if (fabs(res) <= gate) {
            cnt++;
            N += w;
            St += w * t[e];
            Ss += w * s[e];
            Stt += w * t[e] * t[e];
            Sts += w * t[e] * s[e];
        }
    }
    if (cnt < 2) {
        return cnt;
    }
    den = N * Stt - St * St;
    if (den < N * N * 0.0025) {
        *b = bfix;
    } else {
        *b = (St * Ss - N * Sts) / den;
    }
    if (*b > 5) *b = 5;
    if (*b < -5) *b = -5;
    *a = (Ss + St * *b) / N;
    return cnt;
}

static int hough[NB][NA];
static int hc[VP3D_NCB][VP3D_NCA]; /* the coarse grid (model/vp3d.c coarse_vote) */
static int in_box(int i, int j, int xi, int xj)
{
    return xi >= 0 && abs(i - xi) <= 20 && abs(j - xj) <= 8;
}
/* the largest 3 x 3 sum outside the box around (xi, xj) when xi >= 0,
 * coarse to fine as model/vp3d.c peak(): the coarse grid's largest 3 x 3
 * sum (leaving out coarse cells wholly in the box; every other pixel of a
 * chain votes there), then the fine grid's (every edge's) largest 3 x 3
 * sum centred in that coarse cell or VP3D_FM fine cells around it */
static int peak(int xi, int xj, int *bi, int *bj)
{
    int i, j, best = -1, ci = VP3D_NCA / 2, cj = VP3D_NCB / 2, i0, i1, j0, j1;
    *bi = NA / 2;
    *bj = NB / 2;
    for (j = 1; j + 1 < VP3D_NCB; j++) {
        for (i = 1; i + 1 < VP3D_NCA; i++) {
            int sum = 0, dj, di;
            if (in_box(VP3D_CA * i, VP3D_CB * j, xi, xj) &&
                in_box(VP3D_CA * i + VP3D_CA - 1, VP3D_CB * j + VP3D_CB - 1, xi, xj)) {
                continue;
            }
            for (dj = -1; dj <= 1; dj++)
                for (di = -1; di <= 1; di++) sum += hc[j + dj][i + di];
            if (sum > best) {
                best = sum;
                ci = i;
                cj = j;
            }
        }
    }
    if (best < 0) {
        return -1;
    }
    i0 = VP3D_CA * ci - VP3D_FM < 1 ? 1 : VP3D_CA * ci - VP3D_FM;
    i1 = VP3D_CA * ci + VP3D_CA - 1 + VP3D_FM > NA - 2 ? NA - 2 : VP3D_CA * ci + VP3D_CA - 1 + VP3D_FM;
    j0 = VP3D_CB * cj - VP3D_FM < 1 ? 1 : VP3D_CB * cj - VP3D_FM;
    j1 = VP3D_CB * cj + VP3D_CB - 1 + VP3D_FM > NB - 2 ? NB - 2 : VP3D_CB * cj + VP3D_CB - 1 + VP3D_FM;
    *bi = (i0 + i1) / 2;
    *bj = (j0 + j1) / 2;
    best = -1;
    for (j = j0; j <= j1; j++) {
        for (i = i0; i <= i1; i++) {
            int sum = 0, dj, di;
            if (in_box(i, j, xi, xj)) {
                continue;
            }
            for (dj = -1; dj <= 1; dj++)
                for (di = -1; di <= 1; di++) sum += hough[j + dj][i + di];
            if (sum > best) {
                best = sum;
                *bi = i;
                *bj = j;
            }
        }
    }
    return best;
}
/* three least-squares passes and the inlier count; 1 on success */
static int solve(const double *s, const double *t, int n, double *a, double *b, double bfix,
                 int *nin)
{
    int e;
    *nin = 0;
    if (refine(s, t, n, a, b, 768 / 16384.0, bfix) < 2 || refine(s, t, n, a, b, 512 / 16384.0, bfix) < 2 ||
        refine(s, t, n, a, b, 256 / 16384.0, bfix) < 2) {
        return 0;
    }
    for (e = 0; e < n; e++) {
        *nin += fabs(*a - s[e] - t[e] * *b) <= 384 / 16384.0;
    }
    return 1;
}

int vp3d_ref_frame(vp3d_ref_t *r, const uint8_t *img, long stride, vp3d_ref_out_t *o)
{
    const vp3d_ref_cfg_t *c = &r->c;
    int k = c->k, wd = c->width / k, hd = c->height / k, i, j, e, n = 0, stride_e = 1;
    long cand = 0;
    int nmin = (wd + hd) / 10 < 16 ? 16 : (wd + hd) / 10;
    double *d = malloc(sizeof *d * (size_t)wd * (size_t)hd);
    double *es = malloc(sizeof *es * VP3D_MAX_EDGES), *et = malloc(sizeof *et * VP3D_MAX_EDGES);
    static unsigned char ev[VP3D_MAX_EDGES]; /* votes (model/vp3d.c candidate) */
    int vote = 0, run = 0;
    double *px = 0, *py = 0, *cx = 0, *cy = 0;
    int *pr = 0, *cr = 0;
    double a = 0, b = 0, conf = 0, th = 90, pi = 0, tmin = 560.0 * VP3D_STEP_MIN * k * k;
    int est = 0, nin = 0, nrival = 0;
    unsigned flags = 0;
    if (!d || !es || !et) {
        free(d);
        free(es);
        free(et);
        return -1;
    }
    for (j = 0; j < hd; j++) {
        for (i = 0; i < wd; i++) {
            int x, y;
            double sum = 0;
            for (y = 0; y < k; y++) {
                for (x = 0; x < k; x++) {
                    sum += img[(long)(j * k + y) * stride + i * k + x];
                }
            }
            d[(long)j * wd + i] = sum;
        }
    }
#define D(x, y) d[(long)(y) * wd + (x)]
    /* edge coherence (model/vp3d.c chain()): previous row's candidates */
    px = calloc((size_t)wd, sizeof *px);
    py = calloc((size_t)wd, sizeof *py);
    pr = calloc((size_t)wd, sizeof *pr);
    cx = calloc((size_t)wd, sizeof *cx);
    cy = calloc((size_t)wd, sizeof *cy);
    cr = calloc((size_t)wd, sizeof *cr);
    if (!px || !py || !pr || !cx || !cy || !cr) {
        free(d);
        free(es);
        free(et);
        free(px);
        free(py);
        free(pr);
        free(cx);
        free(cy);
        free(cr);
        return -1;
    }
    for (j = 2; j + 2 < hd; j++) {
        double *sw;
        int *swr;
        for (i = 0; i < wd; i++) {
            cx[i] = cy[i] = 0;
            cr[i] = 0;
        }
        double yn = ((j + 0.5) * k - c->cy) / c->fy;
        for (i = 2; i + 2 < wd; i++) {
            static const double P[5] = {3, 20, 34, 20, 3}, Dt[5] = {-2, -5, 0, 5, 2};
            double gx[3], gy = 0, s, t;
            int m, q, di;
            for (di = -1; di <= 1; di++) {
                int x = i + di;
                gx[di + 1] = 0;
                if (x < 2 || x + 2 >= wd) { /* columns 1 and wd - 2 count as 0 */
                    continue;
                }
                for (m = 0; m < 5; m++) {
                    for (q = 0; q < 5; q++) {
                        gx[di + 1] += P[m] * Dt[q] * D(x + q - 2, j + m - 2);
                    }
                }
            }
            if (fabs(gx[1]) < tmin || fabs(gx[1]) < fabs(gx[0]) || fabs(gx[1]) <= fabs(gx[2])) {
                continue;
            }
            for (m = 0; m < 5; m++) {
                for (q = 0; q < 5; q++) {
                    gy += Dt[m] * P[q] * D(i + q - 2, j + m - 2);
                }
            }
            if (4 * fabs(gy) > 5 * fabs(gx[1])) {
                continue;
            }
            {
                /* chain of agreeing candidates in the row above */
                double X = fabs(gx[1]), Y = gx[1] < 0 ? -gy : gy;
                int best = 0;
                for (di = -1; di <= 1; di++) {
                    double X1 = px[i + di], Y1 = py[i + di];
                    if (X1 > 0 && VP3D_COH_D * fabs(Y1 * X - Y * X1) <= VP3D_COH_N * X1 * X &&
                        pr[i + di] > best) {
                        best = pr[i + di];
                    }
                }
                cx[i] = X;
                cy[i] = Y;
                cr[i] = best + 1 > 255 ? 255 : best + 1;
                if (best + 1 < VP3D_RUN_MIN) {
                    continue;
                }
                vote = (cr[i] - VP3D_RUN_MIN) % 2 == 0; /* every other pixel of a chain */
                run = cr[i];
            }
            s = gy / gx[1] * (c->fy / c->fx);
            t = ((i + 0.5) * k - c->cx) / c->fx + yn * s;
            if (fabs(t) > 3) {
                continue;
            }
            /* the list and its thinning as model/vp3d.c */
            if (cand++ % stride_e != 0) {
                continue;
            }
            if (n == VP3D_MAX_EDGES) {
                for (e = 0; e < VP3D_MAX_EDGES / 2; e++) {
                    es[e] = es[2 * e];
                    et[e] = et[2 * e];
                    ev[e] = ev[2 * e];
                    ew[e] = ew[2 * e];
                }
                n = VP3D_MAX_EDGES / 2;
                stride_e *= 2;
                if ((cand - 1) % stride_e != 0) {
                    continue;
                }
            }
            es[n] = s;
            et[n] = t;
            ev[n] = (unsigned char)vote;
            ew[n] = (unsigned char)(run > VP3D_W_MAX ? VP3D_W_MAX : run);
            n++;
        }
        sw = px;
        px = cx;
        cx = sw;
        sw = py;
        py = cy;
        cy = sw;
        swr = pr;
        pr = cr;
        cr = swr;
    }
#undef D
    free(px);
    free(py);
    free(pr);
    free(cx);
    free(cy);
    free(cr);
    if (n >= nmin) {
        int bi, bj, jb, best;
        double bfix, a2, b2;
        memset(hough, 0, sizeof hough);
        for (e = 0; e < n; e++) {
            for (jb = 0; jb < NB; jb++) {
                double bc = -AMAX + (jb + 0.5) * (2 * AMAX / NB);
                double ai = floor((es[e] + et[e] * bc + AMAX) / (2 * AMAX / NA));
                if (ai >= 0 && ai < NA) {
                    hough[jb][(int)ai]++;
                }
            }
        }
        memset(hc, 0, sizeof hc);
        for (e = 0; e < n; e++) {
            if (!ev[e]) {
                continue;
            }
            for (jb = 0; jb < VP3D_NCB; jb++) {
                double bc = -AMAX + (jb + 0.5) * (2 * AMAX / VP3D_NCB);
                double ai = floor((es[e] + et[e] * bc + AMAX) / (2 * AMAX / VP3D_NCA));
                if (ai >= 0 && ai < VP3D_NCA) {
                    hc[jb][(int)ai]++;
                }
            }
        }
        best = peak(-1, -1, &bi, &bj);
        a = -AMAX + (bi + 0.5) * (2 * AMAX / NA);
        b = -AMAX + (bj + 0.5) * (2 * AMAX / NB);
        bfix = r->valid ? r->sb : b;
        if (solve(es, et, n, &a, &b, bfix, &nin)) {
            int bi2, bj2, best2 = peak(bi, bj, &bi2, &bj2), nin2 = 0;
            a2 = -AMAX + (bi2 + 0.5) * (2 * AMAX / NA);
            b2 = -AMAX + (bj2 + 0.5) * (2 * AMAX / NB);
            /* the second peak; the two change places when the second has
             * more votes (model/vp3d.c: the coarse-to-fine search) */
            if (3 * best2 >= best && solve(es, et, n, &a2, &b2, bfix, &nin2) && best2 > best) {
                double x;
                int xn;
                x = a, a = a2, a2 = x;
                x = b, b = b2, b2 = x;
                xn = nin, nin = nin2, nin2 = xn;
                xn = best, best = best2, best2 = xn;
            }
            {
                /* the second, orthogonal peak nearer upright (model/vp3d.c) */
                if (3 * best2 >= best && nin2 > 0 && 2 * nin2 >= nin) {
                    double n1 = sqrt(1 + a * a + b * b), n2 = sqrt(1 + a2 * a2 + b2 * b2);
                    double dot = (a * a2 + 1 + b * b2) / (n1 * n2), t1, p1, t2, p2;
                    angles(a, b, &t1, &p1);
                    angles(a2, b2, &t2, &p2);
                    if (fabs(dot) < cos(75 * PI / 180)) {
                        if (-1 / n2 < -1 / n1) {
                            a = a2;
                            b = b2;
                            nin = nin2;
                        }
                    } else if (!(fabs(t1 - t2) <= VP3D_GATE_DEG && fabs(p1 - p2) <= VP3D_GATE_DEG)) {
                        nrival = nin2; /* a distinct rival (model/vp3d.c) */
                    }
                }
            }
            if (nin >= nmin && nin * 100 >= 10 * n && fabs(a) < AMAX && fabs(b) < AMAX) {
                double c1 = ((double)nin / n - 0.1) / 0.2, c2 = nin / (3.0 * nmin);
                c1 = c1 > 1 ? 1 : (c1 < 0 ? 0 : c1);
                c2 = c2 > 1 ? 1 : c2;
                conf = c1 * c2;
                if (nrival > 0) {
                    double c3 = 2.0 * (nin - nrival) / nin;
                    conf *= c3 > 1 ? 1 : (c3 < 0 ? 0 : c3);
                }
                est = conf > 0;
            }
        }
    }
    if (!est) {
        flags |= VP3D_FLAG_NO_EST;
        r->sconf *= 0.75;
    } else {
        double sth, spi;
        angles(a, b, &th, &pi);
        if (!r->valid) {
            r->sa = a;
            r->sb = b;
            r->sconf = conf;
            r->va = r->vb = 0;
            r->valid = 1;
            r->cn = 0;
        } else {
            angles(r->sa, r->sb, &sth, &spi);
            if (fabs(th - sth) <= VP3D_GATE_DEG && fabs(pi - spi) <= VP3D_GATE_DEG) {
                /* alpha-beta filter (model/vp3d.c) */
                double al = 0.75 * conf, be = al * al / (2 - al);
                double pa = r->sa + r->va, pb = r->sb + r->vb;
                r->sa = pa + al * (a - pa);
                r->sb = pb + al * (b - pb);
                r->va += be * (a - pa);
                r->vb += be * (b - pb);
                r->sconf += (conf - r->sconf) / 2;
                r->cn = 0;
            } else {
                double cth, cpi;
                flags |= VP3D_FLAG_GATED;
                angles(r->ca, r->cb, &cth, &cpi);
                r->cn = (r->cn > 0 && fabs(th - cth) <= VP3D_GATE_DEG &&
                         fabs(pi - cpi) <= VP3D_GATE_DEG) ? r->cn + 1 : 1;
                r->ca = a;
                r->cb = b;
                if (r->cn >= VP3D_REACQ_N) {
                    r->sa = a;
                    r->sb = b;
                    r->sconf = conf;
                    r->va = r->vb = 0;
                    r->cn = 0;
                    flags |= VP3D_FLAG_JUMP;
                }
            }
        }
    }
    if (r->valid) {
        double nn = sqrt(1 + r->sa * r->sa + r->sb * r->sb);
        angles(r->sa, r->sb, &o->theta, &o->pitch);
        o->conf = r->sconf;
        o->u[0] = r->sa / nn;
        o->u[1] = -1 / nn;
        o->u[2] = r->sb / nn;
    } else {
        flags |= VP3D_FLAG_INVALID;
        o->theta = 90;
        o->pitch = 0;
        o->conf = 0;
        o->u[0] = o->u[2] = 0;
        o->u[1] = -1;
    }
    o->theta_raw = est ? th : o->theta;
    o->pitch_raw = est ? pi : o->pitch;
    o->conf_raw = conf;
    o->edges = n;
    o->inliers = nin;
    o->flags = flags;
    free(d);
    free(es);
    free(et);
    return 0;
}
