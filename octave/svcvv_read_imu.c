/*
 * [t, acc, gyro] = svcvv_read_imu(path[, opts])
 *
 * An IMU recording read as msisim reads it (host_sim/lib/svcvv_io.h,
 * svcvv_read_imu): the file's rows in the head frame, ready for
 * svcvv_run(t, acc, gyro, ...), with no resampling (svcvv_run does it).
 *
 *   path   a CSV (or blank-separated) IMU file
 *   opts   struct, optional: msisim's import options with '_' for '-':
 *            imu_format  'csv' | 'xio' | 'euroc'  (a preset, applied first)
 *            imu_col     'KEY=NAME', or a cell array of them
 *            time_unit   's' | 'ms' | 'us' | 'ns'
 *            acc_unit    'mps2' | 'g'
 *            gyro_unit   'rads' | 'dps'
 *            axis_remap  e.g. 'x=x,y=z,z=-y'
 *
 *   t      n x 1 s; acc n x 3 m/s^2; gyro n x 3 rad/s
 *
 * Errors: svcvv:nargin, svcvv:badOptions, svcvv:unknownOption,
 * svcvv:badOptionValue (not a string), svcvv:readImu (the importer's
 * message: "FILE:LINE: ...", a bad option value, a folder format).
 */
#include <stdio.h>
#include <string.h>

#include <mex.h>

#include "../host_sim/lib/svcvv_io.h"

#define NOPT_MAX 32
#define VAL_MAX 256

static const char *const import_options[] = {"imu-format", "imu-col",   "time-unit",
                                             "acc-unit",   "gyro-unit", "axis-remap"};
#define NIMPORT (sizeof import_options / sizeof import_options[0])

/* a string field value into buf (VAL_MAX bytes) */
static void string_value(const mxArray *v, const char *field, char *buf)
{
    if (v == NULL || !mxIsChar(v) || mxGetM(v) > 1 || mxGetString(v, buf, VAL_MAX) != 0) {
        mexErrMsgIdAndTxt("svcvv:badOptionValue",
                          "opts.%s must be a string (of at most %d characters)%s", field,
                          VAL_MAX - 1,
                          strcmp(field, "imu_col") == 0 ? " or a cell array of them" : "");
    }
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    const char *keys[NOPT_MAX], *values[NOPT_MAX];
    char path[4096], err[1024], vals[NOPT_MAX][VAL_MAX];
    double *t = NULL, *f = NULL, *w = NULL;
    const mxArray *opts = nrhs == 2 ? prhs[1] : NULL;
    size_t n = 0, i, j;
    int nopt = 0, nf, k;
    double *pt, *pa, *pg;

    if (nrhs < 1 || nrhs > 2 || nlhs > 3) {
        mexErrMsgIdAndTxt("svcvv:nargin", "usage: [t, acc, gyro] = svcvv_read_imu(path[, opts])");
    }
    if (!mxIsChar(prhs[0]) || mxGetM(prhs[0]) > 1 || mxGetString(prhs[0], path, sizeof path) != 0) {
        mexErrMsgIdAndTxt("svcvv:badClass", "path must be a string (the IMU file)");
    }
    /* nothing is allocated until the library call: the errors above and
     * below need no cleanup */
    if (opts != NULL && !mxIsEmpty(opts)) {
        if (!mxIsStruct(opts) || mxGetNumberOfElements(opts) != 1) {
            mexErrMsgIdAndTxt("svcvv:badOptions", "opts must be a scalar struct (got %s)",
                              mxGetClassName(opts));
        }
        nf = mxGetNumberOfFields(opts);
        for (k = 0; k < nf; k++) {
            const char *field = mxGetFieldNameByNumber(opts, k);
            const mxArray *v = mxGetFieldByNumber(opts, 0, k);
            const char *name = NULL;
            char fn[32];
            for (i = 0; i < NIMPORT && name == NULL; i++) {
                size_t c;
                for (c = 0; import_options[i][c] != '\0' && c + 1 < sizeof fn; c++) {
                    fn[c] = import_options[i][c] == '-' ? '_' : import_options[i][c];
                }
                fn[c] = '\0';
                if (strcmp(fn, field) == 0) {
                    name = import_options[i];
                }
            }
            if (name == NULL) {
                mexErrMsgIdAndTxt("svcvv:unknownOption",
                                  "unknown option '%s' (options: imu_format, imu_col, time_unit, "
                                  "acc_unit, gyro_unit, axis_remap)",
                                  field);
            }
            if (v != NULL && mxIsCell(v) && strcmp(name, "imu-col") == 0) {
                size_t c, nc = mxGetNumberOfElements(v);
                for (c = 0; c < nc; c++) {
                    if (nopt == NOPT_MAX) {
                        mexErrMsgIdAndTxt("svcvv:badOptions", "more than %d import options",
                                          NOPT_MAX);
                    }
                    string_value(mxGetCell(v, c), field, vals[nopt]);
                    keys[nopt] = name;
                    values[nopt] = vals[nopt];
                    nopt++;
                }
                continue;
            }
            if (nopt == NOPT_MAX) {
                mexErrMsgIdAndTxt("svcvv:badOptions", "more than %d import options", NOPT_MAX);
            }
            string_value(v, field, vals[nopt]);
            keys[nopt] = name;
            values[nopt] = vals[nopt];
            nopt++;
        }
    }
    if (svcvv_read_imu(path, keys, values, nopt, &t, &f, &w, &n, err, sizeof err) != 0) {
        /* the library freed what it had allocated; t, f, w are NULL */
        mexErrMsgIdAndTxt("svcvv:readImu", "%s", err);
    }
    plhs[0] = mxCreateDoubleMatrix(n, 1, mxREAL);
    if (nlhs > 1) {
        plhs[1] = mxCreateDoubleMatrix(n, 3, mxREAL);
    }
    if (nlhs > 2) {
        plhs[2] = mxCreateDoubleMatrix(n, 3, mxREAL);
    }
    pt = mxGetPr(plhs[0]);
    pa = nlhs > 1 ? mxGetPr(plhs[1]) : NULL;
    pg = nlhs > 2 ? mxGetPr(plhs[2]) : NULL;
    for (i = 0; i < n; i++) {
        pt[i] = t[i];
        for (j = 0; j < 3; j++) {
            if (pa != NULL) {
                pa[i + j * n] = f[3 * i + j];
            }
            if (pg != NULL) {
                pg[i + j * n] = w[3 * i + j];
            }
        }
    }
    svcvv_free_array(t);
    svcvv_free_array(f);
    svcvv_free_array(w);
}
