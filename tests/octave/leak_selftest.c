/*
 * A MEX that leaks one libsvcvv run on purpose, for tests/test_octave.sh:
 * its valgrind filter must report this leak (and no other with svcvv_,
 * smx_ or mexFunction in its stack), or the filter could not see one.
 */
#include <mex.h>
#include "../../host_sim/lib/svcvv.h"

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    svcvv_t *s = svcvv_new();
    (void)nlhs;
    (void)nrhs;
    (void)prhs;
    (void)plhs;
    if (s == NULL) {
        mexErrMsgIdAndTxt("svcvv:noMemory", "svcvv_new failed");
    }
    /* s is dropped here: the leak */
}
