/*
 * vp3d's Hough vote and peaks, coarse to fine; see vp3d_internal.h and
 * docs/vvp.md, section "vp3d" (step 5). Q formats as model/vp3d.c: a, b,
 * s, t Q.14, a + 1.25 in Q.28 while voting, votes int16 counts.
 */
#include "vp3d_internal.h"

/* The vote (docs/vvp.md "vp3d", step 5), coarse to fine. Every other
 * pixel of a coherent chain (evote) votes along its line a = s + t b into
 * a coarse grid of VP3D_NCB x VP3D_NCA cells (VP3D_CB fine rows by
 * VP3D_CA fine columns each), one vote per coarse row, at the row's centre
 * b; the coarse peak (the largest 3 x 3 sum) picks a coarse cell, and only
 * there and VP3D_FM fine cells around it are the fine VP3D_NB x VP3D_NA
 * grid's votes of every kept edge counted (fine_peak: one vote per fine
 * row, and a one-cell margin for the 3 x 3 sums), whose largest 3 x 3 sum
 * is the peak. 16 coarse votes for half the edges and 10 fine ones, where
 * the whole fine grid took 64 (and 19 more for the second peak): the
 * board's frame budget (docs/performance.md, "vp3d on the board"). */
#define AOFF28 (VP3D_AB_MAX * ONE14)          /* 1.25 in Q.28: a28 = a + 1.25 */
#define ARANGE28 (2u * VP3D_AB_MAX * ONE14)   /* 2.5 in Q.28: 0 <= a28 < this */
#define CB_SH (14 + VP3D_ABIN_SH + 2)         /* a28 >> CB_SH: coarse column */
#define FB_SH (14 + VP3D_ABIN_SH)             /* a28 >> FB_SH: fine column */
/* coarse row R's centre b: -1.25 + (R + 1/2) VP3D_CB VP3D_BBIN (Q.14) */
#define CBC0 (-VP3D_AB_MAX + VP3D_CB * VP3D_BBIN / 2)

static void coarse_vote(vp3d_t *v)
{
    int16_t *h = &v->hc[0][0];
    unsigned e, n = v->n_edges, i;
    const int32_t *es = v->es, *et = v->et;
    for (i = 0; i < VP3D_NCB * VP3D_NCA; i++) {
        h[i] = 0;
    }
    for (e = 0; e < n; e++) {
        if (!((v->evote[e >> 5] >> (e & 31u)) & 1u)) {
            continue;
        }
        /* a + 1.25 at coarse row R's centre, Q.28, stepped row by row
         * (exact: integer adds). In 32 bits: |s| <= 2.5 (fy / fx <= 2),
         * |t| <= 3 (process_row), |b| <= 21760 even one step past the last
         * row, so the sum, s 2^14 + t b + 1.25 2^28, stays within
         * -1.41e9 .. 2.08e9. One unsigned compare for 0 <= a28 < 2.5 2^28. */
        const int32_t t = et[e], step = t * (VP3D_CB * VP3D_BBIN);
        int32_t a28 = (es[e] & -VP3D_W_ONE) * (ONE14 / VP3D_W_ONE) + t * CBC0 + AOFF28; /* s 2^14 */
        int16_t *row = h, *const end = h + VP3D_NCB * VP3D_NCA;
        /* four rows a step (VP3D_NCB is a multiple of 4) */
#define VOTE1(o)                                                                   \
    if ((uint32_t)a28 < ARANGE28) {                                                \
        row[(o) * VP3D_NCA + ((uint32_t)a28 >> CB_SH)]++;                          \
    }                                                                              \
    a28 += step
        for (; row < end; row += 4 * VP3D_NCA) {
            VOTE1(0);
            VOTE1(1);
            VOTE1(2);
            VOTE1(3);
        }
#undef VOTE1
    }
}

/* The peak's exclusion box for the second peak (fine cells around the
 * first): |i - xi| <= PEAK2_DA, |j - xj| <= PEAK2_DB. */
#define PEAK2_DA 20 /* 0.31 in a */
#define PEAK2_DB 8  /* 0.31 in b */
static int in_box(int i, int j, int xi, int xj)
{
    return xi >= 0 && i - xi <= PEAK2_DA && xi - i <= PEAK2_DA && j - xj <= PEAK2_DB &&
           xj - j <= PEAK2_DB;
}

/* Coarse cell of the largest 3 x 3 sum (the first in scan order), centres
 * 1 .. VP3D_NCB - 2 by 1 .. VP3D_NCA - 2, leaving out (xi >= 0) those whose
 * fine cells are all in the box around the fine cell (xi, xj); -1 when
 * none is left. */
static int32_t coarse_peak(const vp3d_t *v, int xi, int xj, int *ci, int *cj)
{
    int32_t col[VP3D_NCA], best = -1;
    int i, j;
    *ci = VP3D_NCA / 2;
    *cj = VP3D_NCB / 2;
    for (j = 1; j + 1 < VP3D_NCB; j++) {
        const int16_t *r0 = v->hc[j - 1], *r1 = v->hc[j], *r2 = v->hc[j + 1];
        for (i = 0; i < VP3D_NCA; i++) {
            col[i] = (int32_t)r0[i] + r1[i] + r2[i];
        }
        for (i = 1; i + 1 < VP3D_NCA; i++) {
            int32_t sum = col[i - 1] + col[i] + col[i + 1];
            if (sum > best && !(in_box(VP3D_CA * i, VP3D_CB * j, xi, xj) &&
                                in_box(VP3D_CA * i + VP3D_CA - 1, VP3D_CB * j + VP3D_CB - 1, xi, xj))) {
                best = sum;
                *ci = i;
                *cj = j;
            }
        }
    }
    return best;
}

/* The fine grid's votes in the window of coarse cell (ci, cj) and VP3D_FM
 * fine cells around it (and one more, for the 3 x 3 sums), and the fine
 * cell of the largest 3 x 3 sum centred there
 * (the first in scan order; none in the box around (xi, xj) when
 * xi >= 0, none on the grid's border rows and columns): its sum (-1 when
 * every cell is excluded), its centre in *a, *b and its cell in *bi, *bj.
 * The votes are the whole fine grid's in those cells (one per edge and
 * fine row, at the row's centre b). */
static int32_t fine_peak(vp3d_t *v, int ci, int cj, int xi, int xj, int32_t *a, int32_t *b,
                         int *bi, int *bj)
{
    /* centres i0 .. i1, j0 .. j1; window columns i0 - 1 .. i1 + 1, rows j0 - 1 .. j1 + 1 */
    const int i0 = VP3D_CA * ci - VP3D_FM < 1 ? 1 : VP3D_CA * ci - VP3D_FM;
    const int i1 = VP3D_CA * ci + VP3D_CA - 1 + VP3D_FM > VP3D_NA - 2 ? VP3D_NA - 2 : VP3D_CA * ci + VP3D_CA - 1 + VP3D_FM;
    const int j0 = VP3D_CB * cj - VP3D_FM < 1 ? 1 : VP3D_CB * cj - VP3D_FM;
    const int j1 = VP3D_CB * cj + VP3D_CB - 1 + VP3D_FM > VP3D_NB - 2 ? VP3D_NB - 2 : VP3D_CB * cj + VP3D_CB - 1 + VP3D_FM;
    const int nc = i1 - i0 + 3, nr = j1 - j0 + 3;
    const int32_t lo28 = (int32_t)((uint32_t)(i0 - 1) << FB_SH); /* window's a28 range */
    const uint32_t w28 = (uint32_t)nc << FB_SH;
    /* b at window row 0's centre (fine row j0 - 1), Q.14 */
    const int32_t bc0 = -VP3D_AB_MAX + VP3D_BBIN / 2 + (j0 - 1) * VP3D_BBIN;
    const int32_t *es = v->es, *et = v->et;
    int16_t *h = &v->hw[0][0];
    int32_t best = -1;
    unsigned e, n = v->n_edges;
    int i, j;
    for (i = 0; i < VP3D_WIN * VP3D_WIN; i++) {
        h[i] = 0;
    }
    for (e = 0; e < n; e++) {
        /* a + 1.25 at window row 0, Q.28, minus the window's left edge
         * (< 6.8e8): within -2.0e9 .. 2.0e9 (coarse_vote's bounds, |b| <=
         * 20160) */
        const int32_t t = et[e], step = t * VP3D_BBIN;
        int32_t q = (es[e] & -VP3D_W_ONE) * (ONE14 / VP3D_W_ONE) + t * bc0 + AOFF28 - lo28;
        int32_t qe = q + step * (nr - 1); /* at the last row: a line is monotonic in b */
        int16_t *row = h;
        int r;
        if ((q < 0 && qe < 0) || (q >= (int32_t)w28 && qe >= (int32_t)w28)) {
            continue; /* misses the window */
        }
        for (r = 0; r < nr; r++, row += VP3D_WIN) {
            if ((uint32_t)q < w28) {
                row[(uint32_t)q >> FB_SH]++;
            }
            q += step;
        }
    }
    *bi = (i0 + i1) / 2;
    *bj = (j0 + j1) / 2;
    for (j = j0; j <= j1; j++) {
        const int16_t *r0 = v->hw[j - j0], *r1 = v->hw[j - j0 + 1], *r2 = v->hw[j - j0 + 2];
        int32_t col[VP3D_WIN];
        for (i = 0; i < nc; i++) {
            col[i] = (int32_t)r0[i] + r1[i] + r2[i];
        }
        for (i = i0; i <= i1; i++) {
            int32_t sum = col[i - i0] + col[i - i0 + 1] + col[i - i0 + 2];
            if (sum > best && !in_box(i, j, xi, xj)) {
                best = sum;
                *bi = i;
                *bj = j;
            }
        }
    }
    *a = -VP3D_AB_MAX + (int32_t)((unsigned)*bi << VP3D_ABIN_SH) + (1 << (VP3D_ABIN_SH - 1));
    *b = -VP3D_AB_MAX + (int32_t)*bj * VP3D_BBIN + VP3D_BBIN / 2;
    return best;
}

/* The peak: the fine peak in the window of the coarse peak, outside the
 * box around (xi, xj) when xi >= 0 (the second peak; coarse_vote has run
 * for the first). */
int32_t vp3d_peak(vp3d_t *v, int xi, int xj, int32_t *a, int32_t *b, int *bi, int *bj)
{
    int ci, cj;
    if (xi < 0) {
        coarse_vote(v);
    }
    if (coarse_peak(v, xi, xj, &ci, &cj) < 0) {
        *a = *b = 0;
        *bi = VP3D_NA / 2;
        *bj = VP3D_NB / 2;
        return -1;
    }
    return fine_peak(v, ci, cj, xi, xj, a, b, bi, bj);
}

