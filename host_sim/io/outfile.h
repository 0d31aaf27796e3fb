/*
 * One output file of a host tool, written so that a failed run never leaves
 * a file that looks finished (docs/msisim.md, "Output files"):
 *
 *   outfile_t o = {0};
 *   if (outfile_open(&o, "tool", path) != 0) -> fail   (writes PATH.partial)
 *   fprintf(o.fp, ...);                                 (any stdio calls)
 *   if (outfile_commit(&o) != 0) -> fail                (PATH.partial -> PATH)
 *   on any failure: outfile_abort(&o);                  (PATH.partial removed)
 *
 * PATH "-" (or NULL) is standard output: nothing is renamed, commit only
 * flushes. With several outputs that must appear together, outfile_finish()
 * each (flush and close, still under .partial) before committing any.
 *
 * No silent failure: every error (path too long, a directory in the way,
 * open, write, flush, close, rename) is reported on stderr as
 * "PROG: PATH: WHAT" with the errno text, and the function returns -1.
 * outfile_abort() says "PROG: PATH not written" (plus "; the file there is
 * from an earlier run, left unchanged" when PATH exists) when it dropped
 * an output, and nothing for one that was never opened or already
 * committed. A zeroed outfile_t is idle: finish, commit and abort on it do
 * nothing and succeed.
 */
#ifndef HOST_SIM_OUTFILE_H
#define HOST_SIM_OUTFILE_H

#include <stdio.h>

#define OUTFILE_PATH_MAX 4096

typedef struct {
    FILE *fp;                    /* write here while open; NULL otherwise */
    const char *prog;            /* message prefix, e.g. "msisim" */
    const char *path;            /* final name; NULL: standard output */
    char tmp[OUTFILE_PATH_MAX];  /* PATH.partial */
    int state;                   /* 0 idle, 1 open, 2 finished (complete in tmp) */
} outfile_t;

/* Open PATH.partial for writing (PATH "-" or NULL: standard output).
 * 0, or -1 with the reason on stderr (o is then idle). */
int outfile_open(outfile_t *o, const char *prog, const char *path);

/* Flush and close; a file stays in PATH.partial until outfile_commit().
 * 0 (also when idle or already finished), or -1 with the reason on stderr
 * (the output is still to be aborted). */
int outfile_finish(outfile_t *o);

/* Finish (if still open) and rename PATH.partial to PATH: 0, or -1 with
 * the reason on stderr (then outfile_abort()). */
int outfile_commit(outfile_t *o);

/* Drop an open or finished output: close it, remove PATH.partial, leave
 * PATH as it was, and say so on stderr. Safe to call more than once. */
void outfile_abort(outfile_t *o);

#endif
