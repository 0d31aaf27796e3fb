/*
 * Double reference of the visual-vertical predictor; see vvp_ref.h and
 * docs/vvp.md. Kept deliberately plain: each block is one numbered step of
 * the specification, performed literally (including the gray
 * normalisation of step 2, which changes no result).
 *
 * Caveat of the literal double arithmetic: step 2 divides by max D - min D,
 * which is inexact unless that range is a power of two, so pixels with
 * equal exact gradients can differ in M by an ulp. On a frame whose exact
 * M is uniform (a pure linear ramp, e.g. I = 3c + 2r) the rule max M = min M
 * of step 8 then fails by rounding and step 12 amplifies ulp noise into
 * weights in [0, 1]: the integer implementation reports no edge, this one a
 * meaningless theta_raw. Such frames are outside the parity domain.
 *
 * Floor bins put the exact ties of integer images (gr = 0, |gx| = |gr|:
 * 90, 45, 135 deg) on bin edges, where that ulp noise would move them to
 * either side (89 or 90) at random. With floor bins the gradients are
 * therefore taken from the integer block sums and then scaled by the same
 * normalisation, 1 / (k^2 (max D - min D)): the same real numbers as the
 * literal order, with one rounding, so equal integer gradients stay
 * exactly equal and the ties land in [45, 46), [90, 91), [135, 136) as
 * np.histogram puts exact 45.0, 90.0, 135.0 (docs/vvp.md "Kernel and bin
 * options"). Round bins keep the literal order (their ties sit at bin
 * centres, where an ulp moves nothing).
 */
#include "vvp_ref.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REF_PI 3.14159265358979323846

void vvp_ref_init(vvp_ref_t *v, const vvp_ref_cfg_t *c)
{
    memset(v, 0, sizeof *v);
    if (c) {
        v->cfg = *c;
    } else {
        v->cfg.k = 1;
        v->cfg.border = VVP_REF_BORDER_INTERIOR;
        v->cfg.kernel = VVP_REF_KERNEL_SOBEL;
        v->cfg.bins = VVP_REF_BINS_ROUND;
    }
    v->theta = 90.0; /* theta_0 */
    v->frames = 0;
}

/* BORDER_REFLECT_101 index on 0..n-1 (n >= 2): -1 -> 1, n -> n-2. */
static int reflect101(int i, int n)
{
    if (i < 0) {
        return -i;
    }
    if (i >= n) {
        return 2 * n - 2 - i;
    }
    return i;
}

/* Step 6's bin of the angle t in [0, 180): rounded to the nearest degree,
 * [179.5, 180) folded into bin 0 (bins round), or its floor (bins floor). */
static int angle_bin(double t, int bins)
{
    int d = (int)floor(bins == VVP_REF_BINS_FLOOR ? t : t + 0.5);
    if (d >= 180) {
        d = 0;
    }
    if (d < 0) { /* not reached: t >= 0 */
        d = 0;
    }
    return d;
}

int vvp_ref_frame(vvp_ref_t *v, const uint8_t *img, int w, int h,
                  size_t stride, vvp_ref_out_t *out)
{
    int k, wd, hd, r, c, r0, r1, c0, c1, i, j, nsel;
    double *D, *M, *S; /* S: block sums (floor bins' gradients) */
    int *B; /* bin of each pixel of the Sobel region */
    size_t n;
    double dmin, dmax, mmin, mmax, sum, raw, prev, ws, wc;
    int have_m, no_edges;
    int sel[3];

    if (!v || !img || !out || w <= 0 || h <= 0 || stride < (size_t)w) {
        return -1;
    }
    k = v->cfg.k;
    if (k < 1 || k > 8) {
        return -1;
    }
    if (v->cfg.border != VVP_REF_BORDER_INTERIOR &&
        v->cfg.border != VVP_REF_BORDER_REFLECT101) {
        return -1;
    }
    if ((v->cfg.kernel != VVP_REF_KERNEL_SOBEL && v->cfg.kernel != VVP_REF_KERNEL_SCHARR) ||
        (v->cfg.bins != VVP_REF_BINS_ROUND && v->cfg.bins != VVP_REF_BINS_FLOOR)) {
        return -1;
    }
    /* the kernel's smoothing weights (side, centre): its scale cancels in
     * the normalised magnitudes and the angle */
    ws = v->cfg.kernel == VVP_REF_KERNEL_SCHARR ? 3.0 : 1.0;
    wc = v->cfg.kernel == VVP_REF_KERNEL_SCHARR ? 10.0 : 2.0;
    wd = w / k;
    hd = h / k;
    if (wd < 3 || hd < 3) {
        return -1;
    }
    n = (size_t)wd * (size_t)hd;
    D = malloc(n * sizeof *D);
    M = malloc(n * sizeof *M);
    S = v->cfg.bins == VVP_REF_BINS_FLOOR ? malloc(n * sizeof *S) : NULL;
    B = malloc(n * sizeof *B);
    if (!D || !M || (!S && v->cfg.bins == VVP_REF_BINS_FLOOR) || !B) {
        free(D);
        free(M);
        free(S);
        free(B);
        return -1;
    }

    /* Step 1: decimation, D[r][c] = mean of the k x k block (remainder
     * rows and columns of the input unused). k = 1 is the gray image. */
    for (r = 0; r < hd; r++) {
        for (c = 0; c < wd; c++) {
            double s = 0.0;
            for (i = 0; i < k; i++) {
                const uint8_t *row = img + (size_t)(k * r + i) * stride;
                for (j = 0; j < k; j++) {
                    s += (double)row[k * c + j];
                }
            }
            if (S) {
                S[(size_t)r * wd + c] = s;
            }
            D[(size_t)r * wd + c] = s / (double)(k * k);
        }
    }

    /* Step 2: min-max gray normalisation. max D = min D: a constant frame,
     * every gradient is 0 (left at 0 instead of dividing by zero). */
    dmin = dmax = D[0];
    for (i = 1; i < (int)n; i++) {
        if (D[i] < dmin) {
            dmin = D[i];
        }
        if (D[i] > dmax) {
            dmax = D[i];
        }
    }
    for (i = 0; i < (int)n; i++) {
        D[i] = dmax > dmin ? (D[i] - dmin) / (dmax - dmin) : 0.0;
    }

    /* Step 3 region. */
    if (v->cfg.border == VVP_REF_BORDER_INTERIOR) {
        r0 = 1;
        r1 = hd - 2;
        c0 = 1;
        c1 = wd - 2;
    } else {
        r0 = 0;
        r1 = hd - 1;
        c0 = 0;
        c1 = wd - 1;
    }

    /* Steps 3-5: Sobel (or Scharr) gx, gr; M; Theta folded to [0, 180) and
     * binned. */
    have_m = 0;
    mmin = mmax = 0.0;
    for (r = r0; r <= r1; r++) {
        const double *up = D + (size_t)reflect101(r - 1, hd) * wd;
        const double *md = D + (size_t)r * wd;
        const double *dn = D + (size_t)reflect101(r + 1, hd) * wd;
        /* (floor bins only: S is NULL otherwise) */
        const double *su = S ? S + (size_t)reflect101(r - 1, hd) * wd : NULL;
        const double *sm = S ? S + (size_t)r * wd : NULL;
        const double *sd = S ? S + (size_t)reflect101(r + 1, hd) * wd : NULL;
        for (c = c0; c <= c1; c++) {
            int cl = reflect101(c - 1, wd), cr = reflect101(c + 1, wd);
            double gx, gr, m;
            if (v->cfg.bins == VVP_REF_BINS_FLOOR) { /* see the top of the file */
                double scale = (double)(k * k) * (dmax - dmin);
                gx = ((ws * su[cr] + wc * sm[cr] + ws * sd[cr]) -
                      (ws * su[cl] + wc * sm[cl] + ws * sd[cl]));
                gr = ((ws * sd[cl] + wc * sd[c] + ws * sd[cr]) -
                      (ws * su[cl] + wc * su[c] + ws * su[cr]));
                gx = dmax > dmin ? gx / scale : 0.0;
                gr = dmax > dmin ? gr / scale : 0.0;
            } else {
                gx = (ws * up[cr] + wc * md[cr] + ws * dn[cr]) -
                     (ws * up[cl] + wc * md[cl] + ws * dn[cl]);
                gr = (ws * dn[cl] + wc * dn[c] + ws * dn[cr]) -
                     (ws * up[cl] + wc * up[c] + ws * up[cr]);
            }
            m = sqrt(gx * gx + gr * gr);
            int d;
            if (gx == 0.0 && gr == 0.0) {
                d = 0;
            } else {
                double t = atan2(gx, gr) * (180.0 / REF_PI);
                if (t < 0.0) {
                    t += 180.0;
                }
                if (t >= 180.0) { /* 180 itself (and -0 rounding up) is 0 */
                    t -= 180.0;
                }
                d = angle_bin(t, v->cfg.bins);
            }
            M[(size_t)r * wd + c] = m;
            B[(size_t)r * wd + c] = d;
            if (!have_m || m < mmin) {
                mmin = m;
            }
            if (!have_m || m > mmax) {
                mmax = m;
            }
            have_m = 1;
        }
    }

    /* Steps 12-14: min-max normalised M accumulated into the histogram. */
    memset(out->hist, 0, sizeof out->hist);
    if (mmax > mmin) {
        for (r = r0; r <= r1; r++) {
            for (c = c0; c <= c1; c++) {
                size_t p = (size_t)r * wd + c;
                out->hist[B[p]] += (M[p] - mmin) / (mmax - mmin);
            }
        }
    }
    free(D);
    free(M);
    free(S);
    free(B);

    /* Steps 15-18: the three heaviest of bins 30..150, heaviest first,
     * equal weights: smaller label first. */
    for (nsel = 0; nsel < 3; nsel++) {
        int best = -1;
        for (i = 30; i <= 150; i++) {
            int taken = 0;
            for (j = 0; j < nsel; j++) {
                if (sel[j] == i) {
                    taken = 1;
                }
            }
            if (taken) {
                continue;
            }
            if (best < 0 || out->hist[i] > out->hist[best]) {
                best = i;
            }
        }
        sel[nsel] = best;
    }
    sum = out->hist[sel[0]] + out->hist[sel[1]] + out->hist[sel[2]];

    /* Step 8 of the spec: no usable edge -> hold theta. */
    prev = v->theta;
    no_edges = !(mmax > mmin) || !(sum > 0.0);
    if (no_edges) {
        for (i = 0; i < 3; i++) {
            out->bin[i] = 0;
            out->weight[i] = 0.0;
        }
        out->theta_raw = prev;
        out->theta = prev;
    } else {
        /* Step 19: theta_raw = sum(d_i c_i). */
        raw = 0.0;
        for (i = 0; i < 3; i++) {
            out->bin[i] = sel[i];
            out->weight[i] = out->hist[sel[i]] / sum;
            raw += (double)sel[i] * out->weight[i];
        }
        out->theta_raw = raw;
        /* Step 20: two-rate smoothing. */
        if (fabs(raw - prev) <= 4.0) {
            out->theta = 0.7 * raw + 0.3 * prev;
        } else {
            out->theta = 0.2 * raw + 0.8 * prev;
        }
    }
    out->no_edges = no_edges;
    out->wd = wd;
    out->hd = hd;
    v->theta = out->theta;
    v->frames++;
    return 0;
}
