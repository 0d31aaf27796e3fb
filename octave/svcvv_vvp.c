/*
 * r = svcvv_vvp(frames[, opts])
 *
 * The helmet's visual-vertical predictor alone (host_sim/lib/svcvv.h,
 * svcvv_vvp), on one frame or a video:
 *
 *   frames  h x w uint8 luma (row 1 the top of the picture), or h x w x n:
 *           n frames of one video, in order (the predictor smooths over
 *           frames, so frame k's theta depends on the frames before it;
 *           separate calls are separate videos)
 *   opts    struct, optional: engine, decimate, vvp_border, vvp_kernel,
 *           vvp_bins (the library's options with '_' for '-'); layout
 *           'hw' (default) or 'wh' (frames w x h x n, each transposed,
 *           used in place)
 *
 *   r.theta      n x 1 deg, smoothed (docs/interfaces.md section 1:
 *                upright 90, a head rolled right > 90)
 *   r.theta_raw  n x 1 deg, before smoothing
 *   r.no_edges   n x 1 logical, the frame had no edges (theta held)
 *   r.bins       n x 3 deg, the top-3 histogram bins
 *   r.weights    n x 3, their weights (each row sums to 1)
 *
 * Errors: svcvv:nargin, svcvv:badFrame, svcvv:badOptions,
 * svcvv:unknownOption, svcvv:badOptionValue, svcvv:vvp (the library refused
 * the frame: its message), svcvv:noMemory.
 */
#include <string.h>

#include "svcvv_mexutil.h"

static const char *const vvp_options[] = {"engine", "decimate", "vvp-border", "vvp-kernel",
                                          "vvp-bins", NULL};
static const char *const vvp_skip[] = {"layout", NULL};

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    static const char *names[] = {"theta", "theta_raw", "no_edges", "bins", "weights"};
    smx_ctx_t c;
    const unsigned char *luma;
    int w, h, j;
    size_t n, k, plane;
    mxArray *theta, *raw, *noe, *bins, *wts, *out;
    double *res, *pt, *pr, *pb, *pw;
    mxLogical *pn;

    memset(&c, 0, sizeof c);
    if (nrhs < 1 || nrhs > 2 || nlhs > 1) {
        mexErrMsgIdAndTxt("svcvv:nargin", "usage: r = svcvv_vvp(frames[, opts])");
    }
    luma = smx_frames(&c, prhs[0], "frames", smx_layout_wh(&c, nrhs == 2 ? prhs[1] : NULL), &w,
                      &h, &n);
    smx_new_run(&c);
    smx_options(&c, nrhs == 2 ? prhs[1] : NULL, vvp_options, vvp_skip);

    /* every frame first, into our buffer: the outputs are created only
     * once nothing can fail any more */
    res = (double *)smx_alloc(&c, n, SVCVV_VVP_NOUT * sizeof *res);
    plane = (size_t)w * (size_t)h;
    for (k = 0; k < n; k++) {
        if (svcvv_vvp(c.run, luma + k * plane, w, h, (size_t)w, res + k * SVCVV_VVP_NOUT) != 0) {
            smx_fail(&c, "svcvv:vvp", "frame %zu: %s", k + 1, svcvv_error(c.run));
        }
    }
    theta = mxCreateDoubleMatrix(n, 1, mxREAL);
    raw = mxCreateDoubleMatrix(n, 1, mxREAL);
    noe = mxCreateLogicalMatrix(n, 1);
    bins = mxCreateDoubleMatrix(n, 3, mxREAL);
    wts = mxCreateDoubleMatrix(n, 3, mxREAL);
    pt = mxGetPr(theta);
    pr = mxGetPr(raw);
    pn = mxGetLogicals(noe);
    pb = mxGetPr(bins);
    pw = mxGetPr(wts);
    for (k = 0; k < n; k++) {
        const double *o = res + k * SVCVV_VVP_NOUT;
        pt[k] = o[0];
        pr[k] = o[1];
        pn[k] = o[2] != 0.0;
        for (j = 0; j < 3; j++) {
            pb[k + (size_t)j * n] = o[3 + j];
            pw[k + (size_t)j * n] = o[6 + j];
        }
    }
    smx_free(&c);
    out = mxCreateStructMatrix(1, 1, 5, names);
    mxSetField(out, 0, "theta", theta);
    mxSetField(out, 0, "theta_raw", raw);
    mxSetField(out, 0, "no_edges", noe);
    mxSetField(out, 0, "bins", bins);
    mxSetField(out, 0, "weights", wts);
    plhs[0] = out;
}
