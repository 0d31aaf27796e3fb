/* Complete-or-nothing output files of the host tools; see outfile.h. */
#include "outfile.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>

enum { IDLE = 0, OPEN = 1, FINISHED = 2 };

int outfile_open(outfile_t *o, const char *prog, const char *path)
{
    struct stat st;
    memset(o, 0, sizeof *o);
    o->prog = prog;
    if (!path || !strcmp(path, "-")) {
        o->fp = stdout;
        o->state = OPEN;
        return 0;
    }
    if (snprintf(o->tmp, sizeof o->tmp, "%s.partial", path) >= (int)sizeof o->tmp) {
        fprintf(stderr, "%s: %s: path too long\n", prog, path);
        return -1;
    }
    /* caught now, not by the rename after the whole run */
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        fprintf(stderr, "%s: %s: is a directory\n", prog, path);
        return -1;
    }
    if (!(o->fp = fopen(o->tmp, "w"))) {
        fprintf(stderr, "%s: %s: %s\n", prog, o->tmp, strerror(errno));
        return -1;
    }
    o->path = path;
    o->state = OPEN;
    return 0;
}

int outfile_finish(outfile_t *o)
{
    int bad;
    if (o->state != OPEN) {
        return 0;
    }
    bad = fflush(o->fp) != 0 || ferror(o->fp);
    if (!bad && o->path) {
        bad = fclose(o->fp) != 0;
        o->fp = NULL; /* closed even when fclose failed */
        if (!bad) {
            o->state = FINISHED;
        }
    }
    if (bad) {
        int e = errno ? errno : EIO;
        fprintf(stderr, "%s: %s: write error: %s\n", o->prog, o->path ? o->tmp : "<stdout>",
                strerror(e));
        return -1;
    }
    if (!o->path) { /* standard output: nothing to rename */
        o->fp = NULL;
        o->state = IDLE;
    }
    return 0;
}

int outfile_commit(outfile_t *o)
{
    if (outfile_finish(o) != 0) {
        return -1;
    }
    if (o->state != FINISHED) {
        return 0;
    }
    if (rename(o->tmp, o->path) != 0) {
        fprintf(stderr, "%s: %s: %s\n", o->prog, o->path, strerror(errno));
        return -1;
    }
    o->state = IDLE;
    return 0;
}

void outfile_abort(outfile_t *o)
{
    if (o->state != IDLE && o->path) {
        FILE *old;
        if (o->fp) {
            fclose(o->fp);
        }
        remove(o->tmp);
        if ((old = fopen(o->path, "r")) != NULL) {
            fclose(old);
            fprintf(stderr, "%s: %s not written; the file there is from an earlier run, "
                    "left unchanged\n", o->prog, o->path);
        } else {
            fprintf(stderr, "%s: %s not written\n", o->prog, o->path);
        }
    }
    o->fp = NULL;
    o->state = IDLE;
}
