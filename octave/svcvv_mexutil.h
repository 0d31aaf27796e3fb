/*
 * What the two MEX functions (svcvv_run.c, svcvv_vvp.c) share: an error
 * path that frees the run and every buffer before it raises, the options
 * struct, and MATLAB-order frames turned into the C library's luma rows.
 *
 * Plain mex.h API only (no Octave-only calls), so the same files build as
 * an Octave MEX (mkoctfile --mex) and a MATLAB MEX (mex): docs/octave.md.
 *
 * mexErrMsgIdAndTxt does not return (it longjmps back to the interpreter),
 * so nothing after it runs: smx_fail() frees first, then raises. Messages
 * do not name the function: Octave puts "svcvv_run: " before them, MATLAB
 * "Error using svcvv_run" above them.
 */
#ifndef SVCVV_MEXUTIL_H
#define SVCVV_MEXUTIL_H

#include <stddef.h>

#include <mex.h>
#include "../host_sim/lib/svcvv.h"

/* What a call owns: the run and up to SMX_NBUF malloc'd buffers. */
#define SMX_NBUF 6
typedef struct {
    svcvv_t *run;
    void *buf[SMX_NBUF];
} smx_ctx_t;

/* A buffer of n elements of size sz, owned by c (freed by smx_free or
 * smx_fail). Out of memory: raises svcvv:noMemory. */
void *smx_alloc(smx_ctx_t *c, size_t n, size_t sz);

/* Free everything c owns (idempotent). */
void smx_free(smx_ctx_t *c);

/* Free everything c owns, then raise error ID with the printf-style
 * message (formatted first, so it may quote svcvv_error(c->run)). Never
 * returns (mex.h does not declare mexErrMsgIdAndTxt noreturn, so an
 * abort() follows it that is never reached). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4), noreturn))
#endif
void smx_fail(smx_ctx_t *c, const char *id, const char *fmt, ...);

/* c->run = svcvv_new(), or raise svcvv:noMemory. */
void smx_new_run(smx_ctx_t *c);

/*
 * Apply the options struct OPTS (NULL or [] : none) to c->run: each field
 * name is a library option with '_' for '-' (hill_n -> hill-n), its value
 * a string, a real finite scalar (printed with %.17g, so it parses back to
 * the same double) or a logical scalar ("1"/"0"; gravity_check: "on"/"off").
 * ALLOWED (NULL: every option of svcvv_option()) limits the option names;
 * SKIP lists field names the caller reads itself (NULL-terminated, or
 * NULL). Raises svcvv:badOptions (not
 * a scalar struct), svcvv:unknownOption, svcvv:badOptionValue (not a string
 * or scalar, or the library refused it: its message).
 */
void smx_options(smx_ctx_t *c, const mxArray *opts, const char *const *allowed,
                 const char *const *skip);

/* opts.NAME or NULL (opts NULL or [] : NULL). */
const mxArray *smx_field(const mxArray *opts, const char *name);

/* opts.layout: 0 for 'hw' (or none), 1 for 'wh'; raises
 * svcvv:badOptionValue otherwise. */
int smx_layout_wh(smx_ctx_t *c, const mxArray *opts);

/*
 * A stack of frames A as the library wants it: n frames of h rows of w
 * bytes back to back, row-major. A is uint8, real; with wh = 0 it is
 * h x w or h x w x n (element (r, c, k) is row r from the top, column c
 * from the left of frame k), transposed into a buffer owned by c; with
 * wh = 1 it is w x h or w x h x n (element (c, r, k)), which is already
 * that order: A's own data is returned, no copy. Raises svcvv:badFrame
 * (class, dimensions, empty, larger than the library's int) naming WHAT.
 */
const unsigned char *smx_frames(smx_ctx_t *c, const mxArray *a, const char *what, int wh,
                                int *w, int *h, size_t *n);

/*
 * A real double vector (n x 1 or 1 x n, not sparse) named WHAT, its
 * length in *n; raises svcvv:badShape or svcvv:badClass. Empty allowed
 * only when allow_empty.
 */
const double *smx_vector(smx_ctx_t *c, const mxArray *a, const char *what, size_t *n,
                         int allow_empty);

#endif
