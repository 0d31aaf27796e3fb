/*
 * msistudy: the paper's evaluation over a cohort of recorded rides.
 *
 *   msistudy [-j N] [--msisim PATH] [--decimate K] [--vv-scale S]
 *            [--vvp-kernel sobel|scharr] [--vvp-bins round|floor] MANIFEST.csv
 *
 * MANIFEST.csv (header, columns by name, paths relative to the manifest):
 *   participant,group,condition,imu,video,misc
 *   group: LAD->WAD (or LAD-WAD, 0) | WAD->LAD (or WAD-LAD, 1)
 *   condition: LAD | WAD; video and misc may be empty. A misc file is a CSV
 *   with a column "misc", one row per minute (MISC 0..10).
 * Every file and every participant (one LAD and one WAD row, one group) is
 * checked before any work starts. Each trial runs build/host/msisim (the
 * firmware loop) as a child process, up to N at a time, with a progress
 * bar on stderr. Results on stdout:
 *   per trial: mean and max MSI of both models, Pearson r(theta_vv, theta_g);
 *   the SVC-VV's over the steps where it is available (msisim: a camera
 *   frame at most 1 s old), NaN without video; its ANOVAs and confusion
 *   matrices need it in every trial;
 *   2x2 mixed ANOVA (within: condition; between: order group) for mean and
 *   max MSI of each model: SS, DF1, DF2, MS, F, p, np2;
 *   paired two-sided t-test of r under LAD vs WAD;
 *   with MISC for everybody: the confusion matrix of MSI against MISC
 *   (positive = LAD < WAD), accuracy, precision, recall, F1, for mean and
 *   max, excluding participants whose MISC is 0 throughout;
 *   --compare paper: the paper's figures and issue 26's bands beside ours;
 *   --report-json FILE: the summary's numbers as JSON.
 * Ride manifests (a column "seed" instead of "imu"):
 *   participant,group,condition,seed[,person,minutes,drive_minutes,width,height,realism]
 *   (realism: ridegen --realism none|paper, none when absent) each trial is generated on the fly: ridegen --video - piped into
 *   msisim --video - (no video file). Results go to a study directory
 *   (--out-dir, default MANIFEST without .csv plus ".study"); a trial whose
 *   files and key (a hash of its parameters, the options and the ridegen
 *   and msisim binaries) are there is kept when the study is run again, so
 *   an interrupted study resumes; a missing or mismatching one is redone.
 *   docs/study.md.
 * Exit status: 0 ok, 1 a trial failed or the report lost, 2 usage error or
 * the study directory in use, 3 bad manifest.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../io/outfile.h"
#include "../lib/simopts.h"
#include "../sim/dmath.h"
#include "../stats/stats.h"
#include "../version.h"

#define MAXT 512
#define MAXP (MAXT / 2)

typedef struct {
    char participant[64];
    int group, cond; /* cond 0 = LAD, 1 = WAD */
    char imu[1024], video[1024], misc[1024], out[1100];
    int line;
    pid_t pid;
    /* ride manifests: ridegen's parameters, the trial's files in the study
     * directory (stem: DIR/participant-COND), its key (hash of everything
     * the result depends on) and whether a kept result was found */
    unsigned long long seed, person; /* person: ridegen --participant, if has_person */
    double minutes, drive_min;
    int width, height, kept, has_person;
    char realism[16]; /* ridegen --realism: none (column absent or empty) or paper */
    char stem[1100], key[17];
    /* results */
    /* r: r(theta_vv, theta_g), theta_g msisim's (the model's gravity);
     * r_f: r(theta_vv, theta_f), theta_f = atan2(f_y, f_x) of the measured
     * specific force f = g + a of the trial's IMU file, the paper's
     * evaluation (docs/study.md, "theta_g or theta_f"); NaN where the file
     * has no ax, ay on msisim's 10 ms grid */
    double msi_mean[2], msi_max[2], r, r_f, misc_mean, misc_max;
    int misc_all_zero, have_misc;
} trial_t;

static trial_t tr[MAXT];
static int ntr;

static int fail(int rc, const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, "msistudy: ");
    fprintf(stderr, fmt, a, b);
    fputc('\n', stderr);
    return rc;
}

/* Split a CSV line in place (no quoting), trimming spaces and \r\n. */
static int split(char *line, char **f, int max)
{
    int n = 0;
    char *p = line, *e;
    for (;;) {
        char *c = strchr(p, ',');
        if (c) *c = '\0';
        while (*p == ' ' || *p == '\t') p++;
        e = p + strlen(p);
        while (e > p && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n')) *--e = '\0';
        if (n < max) f[n++] = p;
        if (!c) break;
        p = c + 1;
    }
    return n;
}

static void join(char *dst, size_t n, const char *dir, const char *path)
{
    if (!*path || path[0] == '/') snprintf(dst, n, "%s", path);
    else snprintf(dst, n, "%s/%s", dir, path);
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* A number in [lo, hi] (integer when integral): 0, or -1. */
static int parse_num(const char *s, double lo, double hi, int integral, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(*v) || *v < lo || *v > hi) return -1;
    return integral && *v != floor(*v) ? -1 : 0;
}

static int ride_mode; /* the manifest gives ridegen parameters, not files */

enum { C_PART, C_GROUP, C_COND, C_IMU, C_VIDEO, C_MISC, C_SEED, C_MIN, C_DRIVE, C_W, C_H, C_PERSON,
       C_REALISM, NCOL };

/* Ride parameters of row f into t: 0, or 3 with the message printed. */
static int ride_params(trial_t *t, char **f, int nf, const int *col, const char *where)
{
    double v;
    char *end;
    const char *sd = f[col[C_SEED]];
    errno = 0;
    t->seed = strtoull(sd, &end, 10);
    if (errno || end == sd || *end || sd[0] == '-') return fail(3, "%s: seed \"%s\" is not a non-negative integer", where, sd);
    t->minutes = 25;
    t->drive_min = 20;
    t->width = 320;
    t->height = 128;
    snprintf(t->realism, sizeof t->realism, "none");
    if (col[C_REALISM] >= 0 && col[C_REALISM] < nf && *f[col[C_REALISM]]) {
        const char *rv = f[col[C_REALISM]];
        if (strcmp(rv, "none") && strcmp(rv, "paper")) return fail(3, "%s: realism \"%s\" is not none or paper", where, rv);
        snprintf(t->realism, sizeof t->realism, "%s", rv);
    }
    if (col[C_MIN] >= 0 && col[C_MIN] < nf && *f[col[C_MIN]]) {
        if (parse_num(f[col[C_MIN]], 0.01, 1e4, 0, &v)) return fail(3, "%s: minutes \"%s\" not in 0.01..10000", where, f[col[C_MIN]]);
        t->minutes = v;
    }
    if (col[C_DRIVE] >= 0 && col[C_DRIVE] < nf && *f[col[C_DRIVE]]) {
        if (parse_num(f[col[C_DRIVE]], 0, 1e4, 0, &v)) return fail(3, "%s: drive_minutes \"%s\" not in 0..10000", where, f[col[C_DRIVE]]);
        t->drive_min = v;
    }
    if (t->drive_min > t->minutes) t->drive_min = t->minutes;
    if (col[C_W] >= 0 && col[C_W] < nf && *f[col[C_W]]) {
        if (parse_num(f[col[C_W]], 8, 1280, 1, &v)) return fail(3, "%s: width \"%s\" not an integer in 8..1280", where, f[col[C_W]]);
        t->width = (int)v;
    }
    if (col[C_PERSON] >= 0 && col[C_PERSON] < nf && *f[col[C_PERSON]]) {
        const char *ps = f[col[C_PERSON]];
        errno = 0;
        t->person = strtoull(ps, &end, 10);
        if (errno || end == ps || *end || ps[0] == '-') return fail(3, "%s: person \"%s\" is not a non-negative integer", where, ps);
        t->has_person = 1;
    }
    if (col[C_H] >= 0 && col[C_H] < nf && *f[col[C_H]]) {
        if (parse_num(f[col[C_H]], 8, 720, 1, &v)) return fail(3, "%s: height \"%s\" not an integer in 8..720", where, f[col[C_H]]);
        t->height = (int)v;
    }
    return 0;
}

static int read_manifest(const char *path)
{
    char line[4096], dir[1024], *f[16], where[1200];
    int col[NCOL], nf, i, ln = 0, rc;
    static const char *names[NCOL] = {"participant", "group", "condition", "imu", "video", "misc",
                                      "seed", "minutes", "drive_minutes", "width", "height", "person",
                                      "realism"};
    FILE *fp = fopen(path, "r");
    const char *slash = strrchr(path, '/');
    if (!fp) return fail(3, "%s: %s", path, strerror(errno));
    for (i = 0; i < NCOL; i++) col[i] = -1;
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
    if (!fgets(line, sizeof line, fp)) {
        fclose(fp);
        return fail(3, "%s: empty manifest%s", path, "");
    }
    ln = 1;
    nf = split(line, f, 16);
    for (i = 0; i < nf; i++) {
        int k;
        for (k = 0; k < NCOL && strcmp(f[i], names[k]); k++) {
        }
        if (k == NCOL) { fclose(fp); return fail(3, "%s:1: unknown column \"%s\"", path, f[i]); }
        if (col[k] >= 0) { fclose(fp); return fail(3, "%s:1: column \"%s\" twice", path, f[i]); }
        col[k] = i;
    }
    ride_mode = col[C_SEED] >= 0; /* a ride manifest has seed where a file one has imu */
    for (i = 0; i < 4; i++) {
        if (col[i] < 0 && !(i == C_IMU && ride_mode)) {
            fclose(fp);
            return fail(3, "%s:1: missing column \"%s\"", path, names[i]);
        }
    }
    for (i = C_IMU; i < NCOL; i++) {
        int ride_col = i >= C_SEED;
        if (col[i] >= 0 && ride_col != ride_mode && i != C_MISC) {
            fclose(fp);
            return fail(3, "%s:1: column \"%s\" cannot be mixed with \"seed\"/\"imu\" (ride or file manifest)", path,
                        names[i]);
        }
    }
    while (fgets(line, sizeof line, fp)) {
        trial_t *t;
        const char *g, *c;
        int need[4] = {C_PART, C_GROUP, C_COND, C_IMU};
        ln++;
        if (line[0] == '\n' || line[0] == '\r') continue;
        snprintf(where, sizeof where, "%s:%d", path, ln);
        nf = split(line, f, 16);
        if (ntr >= MAXT) { fclose(fp); return fail(3, "%s: more than %s trials", where, "512"); }
        t = &tr[ntr];
        memset(t, 0, sizeof *t);
        t->line = ln;
        if (ride_mode) need[3] = C_SEED;
        for (i = 0; i < 4; i++) {
            if (col[need[i]] >= nf || !*f[col[need[i]]]) { fclose(fp); return fail(3, "%s: empty %s", where, names[need[i]]); }
        }
        snprintf(t->participant, sizeof t->participant, "%s", f[col[0]]);
        g = f[col[1]];
        c = f[col[2]];
        if (!strcmp(g, "LAD->WAD") || !strcmp(g, "LAD-WAD") || !strcmp(g, "0")) t->group = 0;
        else if (!strcmp(g, "WAD->LAD") || !strcmp(g, "WAD-LAD") || !strcmp(g, "1")) t->group = 1;
        else { fclose(fp); return fail(3, "%s: group \"%s\" is not LAD->WAD or WAD->LAD", where, g); }
        if (!strcmp(c, "LAD")) t->cond = 0;
        else if (!strcmp(c, "WAD")) t->cond = 1;
        else { fclose(fp); return fail(3, "%s: condition \"%s\" is not LAD or WAD", where, c); }
        if (col[C_MISC] >= 0 && col[C_MISC] < nf) join(t->misc, sizeof t->misc, dir, f[col[C_MISC]]);
        if (*t->misc && !exists(t->misc)) { fclose(fp); return fail(3, "%s: MISC file %s not found", where, t->misc); }
        if (ride_mode) {
            const char *q;
            for (q = t->participant; *q; q++)
                if (!(isalnum((unsigned char)*q) || *q == '_' || *q == '-' || *q == '.')) {
                    fclose(fp);
                    return fail(3, "%s: participant \"%s\": use letters, digits, _ - . (it names files)", where, t->participant);
                }
            if ((rc = ride_params(t, f, nf, col, where)) != 0) { fclose(fp); return rc; }
            ntr++;
            continue;
        }
        join(t->imu, sizeof t->imu, dir, f[col[3]]);
        if (col[4] >= 0 && col[4] < nf) join(t->video, sizeof t->video, dir, f[col[4]]);
        if (!exists(t->imu)) { fclose(fp); return fail(3, "%s: IMU file %s not found", where, t->imu); }
        if (*t->video && !exists(t->video)) { fclose(fp); return fail(3, "%s: video file %s not found", where, t->video); }
        ntr++;
    }
    fclose(fp);
    return 0;
}

/* Pairs: pl[p] = LAD trial, pw[p] = WAD trial of participant p. */
static int pl[MAXP], pw[MAXP], np;

static int pair_up(const char *manifest)
{
    int i, j;
    char ln[32];
    for (i = 0; i < ntr; i++) {
        int found = -1;
        for (j = 0; j < np; j++) {
            int k = pl[j] >= 0 ? pl[j] : pw[j];
            if (!strcmp(tr[k].participant, tr[i].participant)) found = j;
        }
        if (found < 0) {
            found = np++;
            pl[found] = pw[found] = -1;
        }
        if ((tr[i].cond == 0 ? pl : pw)[found] >= 0) {
            snprintf(ln, sizeof ln, "%d", tr[i].line);
            fprintf(stderr, "msistudy: %s:%s: participant %s has two %s rows\n", manifest, ln,
                    tr[i].participant, tr[i].cond ? "WAD" : "LAD");
            return 3;
        }
        (tr[i].cond == 0 ? pl : pw)[found] = i;
    }
    for (j = 0; j < np; j++) {
        if (pl[j] < 0 || pw[j] < 0) {
            fprintf(stderr, "msistudy: %s: participant %s has no %s trial (both conditions are needed)\n",
                    manifest, tr[pl[j] >= 0 ? pl[j] : pw[j]].participant, pl[j] < 0 ? "LAD" : "WAD");
            return 3;
        }
        if (tr[pl[j]].has_person != tr[pw[j]].has_person || tr[pl[j]].person != tr[pw[j]].person) {
            fprintf(stderr, "msistudy: %s:%d: participant %s is two persons (person differs from line %d)\n",
                    manifest, tr[pw[j]].line, tr[pl[j]].participant, tr[pl[j]].line);
            return 3;
        }
        if (tr[pl[j]].group != tr[pw[j]].group) {
            fprintf(stderr, "msistudy: %s: participant %s is in two groups\n", manifest,
                    tr[pl[j]].participant);
            return 3;
        }
    }
    if (np < 3) {
        fprintf(stderr, "msistudy: %s: %d participants; the ANOVA needs at least 3\n", manifest, np);
        return 3;
    }
    return 0;
}

static int read_misc(trial_t *t)
{
    char line[1024], *f[32];
    int col = -1, nf, i, n = 0;
    double sum = 0, mx = 0;
    FILE *fp = fopen(t->misc, "r");
    if (!fp || !fgets(line, sizeof line, fp)) { if (fp) fclose(fp); return -1; }
    nf = split(line, f, 32);
    for (i = 0; i < nf; i++) if (!strcmp(f[i], "misc")) col = i;
    if (col < 0) { fclose(fp); return -1; }
    while (fgets(line, sizeof line, fp)) {
        char *end;
        double v;
        nf = split(line, f, 32);
        if (col >= nf) { fclose(fp); return -1; }
        v = strtod(f[col], &end);
        if (end == f[col] || *end || !(v >= 0 && v <= 10)) { fclose(fp); return -1; }
        sum += v;
        if (v > mx) mx = v;
        n++;
    }
    fclose(fp);
    if (n == 0) return -1;
    t->misc_mean = sum / n;
    t->misc_max = mx;
    t->misc_all_zero = mx == 0;
    t->have_misc = 1;
    return 0;
}

/* theta_f of the trial's IMU file at msisim's row times t[0..n-1] (s):
 * atan2(ay, ax) in degrees (90: f straight up the head's y, as theta_g),
 * the paper's theta_g "estimated from the measured acceleration (f = g +
 * a)"; 0 with every row matched (an IMU row within 0.5 ms), -1 otherwise
 * (a file without t, ax, ay columns, or not on the grid: recorded at
 * another rate, msisim resampled it). */
static int read_theta_f(const char *path, const double *tt, long n, double *th_f)
{
    char line[1024], *f[32];
    int nf, i, ct = -1, cx = -1, cy = -1;
    long k = 0;
    FILE *fp = fopen(path, "r");
    if (!fp || !fgets(line, sizeof line, fp)) { if (fp) fclose(fp); return -1; }
    nf = split(line, f, 32);
    for (i = 0; i < nf; i++) {
        if (!strcmp(f[i], "t")) ct = i;
        if (!strcmp(f[i], "ax")) cx = i;
        if (!strcmp(f[i], "ay")) cy = i;
    }
    if (ct < 0 || cx < 0 || cy < 0) { fclose(fp); return -1; }
    while (k < n && fgets(line, sizeof line, fp)) {
        double t;
        nf = split(line, f, 32);
        if (nf <= ct || nf <= cx || nf <= cy) break;
        t = atof(f[ct]);
        if (t < tt[k] - 5e-4) continue; /* before this row (msisim cut it) */
        if (t > tt[k] + 5e-4) break;    /* a row of msisim's without an IMU row */
        th_f[k++] = dm_atan2(atof(f[cy]), atof(f[cx])) * (180.0 / 3.14159265358979323846);
    }
    fclose(fp);
    return k == n ? 0 : -1;
}

/* Per-trial figures from msisim's CSV. */
static int read_result(trial_t *t)
{
    static double th_vv[200000], th_g[200000], th_t[200000], th_f[200000];
    char ipath[1200];
    char line[1024], *f[32];
    long n = 0;
    int i, nf;
    double s[2] = {0, 0};
    long nv[2] = {0, 0}; /* rows with a value: SVC-VV is empty when not available */
    FILE *fp = fopen(t->out, "r");
    if (!fp || !fgets(line, sizeof line, fp)) { if (fp) fclose(fp); return -1; }
    t->msi_max[0] = t->msi_max[1] = 0;
    while (fgets(line, sizeof line, fp)) {
        nf = split(line, f, 32);
        if (nf < 5) { fclose(fp); return -1; }
        for (i = 0; i < 2; i++) {
            double v;
            if (!*f[3 + i]) { /* not available (no live camera) */
                continue;
            }
            v = atof(f[3 + i]);
            s[i] += v;
            nv[i]++;
            if (v > t->msi_max[i]) t->msi_max[i] = v;
        }
        if (n < 200000) {
            th_t[n] = atof(f[0]);
            th_vv[n] = atof(f[1]);
            th_g[n] = atof(f[2]);
        }
        n++;
    }
    fclose(fp);
    if (n == 0) return -1;
    /* mean and max over the rows with a value; none: NaN (n/a) */
    for (i = 0; i < 2; i++) {
        t->msi_mean[i] = nv[i] ? s[i] / (double)nv[i] : NAN;
        if (!nv[i]) t->msi_max[i] = NAN;
    }
    if (stats_pearson(th_vv, th_g, (size_t)(n < 200000 ? n : 200000), &t->r) != 0) t->r = NAN;
    /* the IMU file: the manifest's, or the ride's own (DIR/P-COND.imu.csv) */
    if (t->imu[0]) snprintf(ipath, sizeof ipath, "%s", t->imu);
    else snprintf(ipath, sizeof ipath, "%s.imu.csv", t->stem);
    if (read_theta_f(ipath, th_t, n < 200000 ? n : 200000, th_f) != 0 ||
        stats_pearson(th_vv, th_f, (size_t)(n < 200000 ? n : 200000), &t->r_f) != 0) {
        t->r_f = NAN;
    }
    return 0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double t_start;

/* done of total trials, ran of them in this run (the others were kept):
 * a bar on a terminal, else a plain line; elapsed time and, once a trial
 * has run, the time left at this run's rate. */
static void progress(int done, int total, int ran)
{
    int w = 30, k = total ? done * w / total : w, i;
    double el = now_s() - t_start, left = ran > 0 ? el / ran * (total - done) : -1;
    char eta[48] = "";
    if (left >= 0 && done < total) snprintf(eta, sizeof eta, ", about %.0f s left", left);
    if (!isatty(2)) {
        fprintf(stderr, "msistudy: %d/%d trials done, %.0f s elapsed%s\n", done, total, el, eta);
        return;
    }
    fputs("\r[", stderr);
    for (i = 0; i < w; i++) fputc(i < k ? '#' : '.', stderr);
    fprintf(stderr, "] %d/%d trials, %.0f s elapsed%s   ", done, total, el, eta);
    if (done == total) fputc('\n', stderr);
}

/* The condition rows of the four ANOVAs (mean, max SVC; mean, max
 * SVC-VV), for the summary (--report-json, --compare): NaN when not run. */
static double cond_f[4] = {NAN, NAN, NAN, NAN}, cond_p[4] = {NAN, NAN, NAN, NAN};

static void print_anova(int which, const char *what, const double *lad, const double *wad,
                        const int *grp)
{
    static const char *src[STATS_NROWS] = {"Groups", "Conditions", "Interaction"};
    stats_anova_t a;
    int rc = stats_mixed_anova_2x2(lad, wad, grp, (size_t)np, &a), i;
    if (rc == 0) {
        cond_f[which] = a.row[STATS_ROW_CONDITIONS].f;
        cond_p[which] = a.row[STATS_ROW_CONDITIONS].p;
    }
    printf("\n2x2 mixed ANOVA, %s (within: condition; between: order group; %zu + %zu participants)%s\n",
           what, a.n_group[0], a.n_group[1], rc ? " [degenerate error term]" : "");
    printf("  %-12s %12s %4s %4s %12s %10s %10s %8s\n", "Effect", "SS", "DF1", "DF2", "MS", "F", "p", "np2");
    for (i = 0; i < STATS_NROWS; i++) {
        const stats_anova_row_t *r = &a.row[i];
        printf("  %-12s %12.6g %4.0f %4.0f %12.6g %10.4f %10.4g %8.4f%s\n", src[i], r->ss, r->df1, r->df2,
               r->ms, r->f, r->p, r->np2, r->p < 0.05 ? " *" : "");
    }
}

/* The command line. */
typedef struct {
    const char *manifest, *msisim, *ridegen, *outdir;
    char self[1024], selfrg[1024], dirbuf[1100]; /* defaults: next to this program */
    char kbuf[8];    /* --decimate, passed on as given */
    const char *vv_scale; /* --vv-scale, passed on (paper or projected) */
    const char *vvp_kernel, *vvp_bins; /* --vvp-kernel, --vvp-bins, passed on
                                          (sobel|scharr, round|floor) */
    const char *report_json; /* --report-json FILE: the summary's numbers */
    const char *compare;     /* --compare paper: the paper's figures beside ours */
    int jobs;
} opts_t;

/* --decimate is passed on as given (msisim checks it; the study key
 * hashes the text) */
static int parse_decimate(const opt_t *r, void *base, const char *v, char *msg, size_t n)
{
    (void)r, (void)msg, (void)n;
    snprintf(((opts_t *)base)->kbuf, sizeof ((opts_t *)base)->kbuf, "%s", v);
    return 0;
}

/* msistudy's options; check: passed on to msisim, the words checked
 * against the model's table (simopts[], whose help --help shows) */
static const opt_t study_opts[] = {
    {.name = "msisim", .type = OPT_TEXT, .arg = "PATH", OPT_AT(opts_t, msisim), .scope = 1,
     .help = "the msisim that runs each trial (default: the one beside msistudy)"},
    {.name = "ridegen", .type = OPT_TEXT, .arg = "PATH", OPT_AT(opts_t, ridegen), .scope = 1,
     .help = "the ridegen of ride manifests (default: the one beside msistudy)"},
    {.name = "out-dir", .type = OPT_TEXT, .arg = "DIR", OPT_AT(opts_t, outdir), .scope = 1,
     .help = "study directory of a ride manifest (default: MANIFEST without .csv plus "
             "\".study\"): results kept there, resumable"},
    {.name = "report-json", .type = OPT_TEXT, .arg = "FILE", OPT_AT(opts_t, report_json), .scope = 1,
     .help = "write the summary's numbers (r, the condition effects, WAD - LAD) as JSON"},
    {.name = "compare", .type = OPT_TEXT, .arg = "paper|none", OPT_AT(opts_t, compare), .scope = 1,
     .help = "paper: end the report with the paper's figures and issue 26's bands beside "
             "ours [default none]"},
    {.name = "decimate", .type = OPT_CUSTOM, .parse = parse_decimate, .scope = 2},
    {.name = "vv-scale", .type = OPT_TEXT, OPT_AT(opts_t, vv_scale), .scope = 2, .check = 1},
    {.name = "vvp-kernel", .type = OPT_TEXT, OPT_AT(opts_t, vvp_kernel), .scope = 2, .check = 1},
    {.name = "vvp-bins", .type = OPT_TEXT, OPT_AT(opts_t, vvp_bins), .scope = 2, .check = 1},
    {.name = NULL},
};

static void usage(void)
{
    puts("usage: msistudy [-j N] [--msisim PATH] [--ridegen PATH] [--decimate K]\n"
         "                [--vv-scale paper|projected] [--vvp-kernel sobel|scharr]\n"
         "                [--vvp-bins round|floor] [--out-dir DIR] [--compare paper|none]\n"
         "                [--report-json FILE] MANIFEST.csv\n"
         "MANIFEST: participant,group,condition,imu,video,misc (recorded rides) or\n"
         "participant,group,condition,seed[,person,minutes,drive_minutes,width,height,\n"
         "realism] (rides generated by ridegen, results kept in DIR, resumable); docs/study.md.\n"
         "SVC-VV per trial: over the steps with camera frames.\n\n"
         "  -j N                 trials run at once, 1..64 [default 2]");
    opt_help(stdout, study_opts, 1);
    puts("\npassed on to msisim (msisim --help):");
    opt_help(stdout, simopts, SIMOPT_STUDY);
    puts("  -h, --help           this text\n"
         "  --version            the version\n"
         "\nExit: 0 ok, 1 a trial failed, 2 usage, 3 bad manifest.");
}

/* Parse the command line into o: 0, or the exit status (message printed). */
static int parse_args(int argc, char **argv, opts_t *o)
{
    int i;
    const opt_t *d;
    char dmsg[64];
    memset(o, 0, sizeof *o);
    o->jobs = 2;
    for (d = study_opts; d->name; d++) { /* the passed-on options: msisim's defaults */
        if (d->scope == 2) {
            (void)opt_set(d, o, opt_find(simopts, d->name, SIMOPT_STUDY)->def, dmsg, sizeof dmsg);
        }
    }
    for (i = 1; i < argc; i++) {
        const opt_t *r = !strncmp(argv[i], "--", 2) ? opt_find(study_opts, argv[i] + 2, ~0u) : NULL;
        char msg[512], what[256];
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage();
            exit(0);
        } else if (!strcmp(argv[i], "--version")) {
            puts("msistudy " SVCVV_VERSION);
            exit(0);
        } else if (!strcmp(argv[i], "-j") && i + 1 < argc) {
            o->jobs = atoi(argv[++i]);
            if (o->jobs < 1 || o->jobs > 64) return fail(2, "-j %s: need 1..64%s", argv[i], "");
        } else if (r && i + 1 < argc) {
            const opt_t *m = opt_find(simopts, r->name, SIMOPT_STUDY);
            if (r->check && opt_check(m, argv[i + 1], msg, sizeof msg) != 0) {
                opt_what(m, what, sizeof what);
                fprintf(stderr, "msistudy: --%s %s: need %s\n", r->name, argv[i + 1], what);
                return 2;
            }
            (void)opt_set(r, o, argv[++i], msg, sizeof msg); /* text: cannot fail */
        } else if (argv[i][0] == '-') {
            return fail(2, "unknown option %s%s", argv[i], "");
        } else if (!o->manifest) {
            o->manifest = argv[i];
        } else {
            return fail(2, "unexpected argument %s%s", argv[i], "");
        }
    }
    if (!o->manifest) return fail(2, "usage: msistudy [-j N] MANIFEST.csv%s%s", "", "");
    if (!o->compare) o->compare = "none";
    if (strcmp(o->compare, "none") && strcmp(o->compare, "paper"))
        return fail(2, "--compare %s: need paper or none%s", o->compare, "");
    {
        const char *sl = strrchr(argv[0], '/');
        int n = sl ? (int)(sl - argv[0] + 1) : 0;
        snprintf(o->self, sizeof o->self, "%.*smsisim", n, argv[0]);
        snprintf(o->selfrg, sizeof o->selfrg, "%.*sridegen", n, argv[0]);
        if (!o->msisim) o->msisim = o->self;
        if (!o->ridegen) o->ridegen = o->selfrg;
    }
    if (!o->outdir) {
        size_t l = strlen(o->manifest);
        if (l > 4 && !strcmp(o->manifest + l - 4, ".csv")) l -= 4;
        snprintf(o->dirbuf, sizeof o->dirbuf, "%.*s.study", (int)l, o->manifest);
        o->outdir = o->dirbuf;
    }
    return 0;
}

/* Read and check the manifest, the pairs and the MISC files: 0 or 3. */
static int load_study(const char *manifest)
{
    int rc, i;
    if ((rc = read_manifest(manifest)) != 0 || (rc = pair_up(manifest)) != 0) return rc;
    for (i = 0; i < ntr; i++) {
        if (*tr[i].misc && read_misc(&tr[i]) != 0) {
            char ln[16];
            snprintf(ln, sizeof ln, "%d", tr[i].line);
            return fail(3, "%s: bad MISC file (need a column \"misc\" of values 0..10): %s", tr[i].misc, ln);
        }
    }
    return 0;
}

/* ---- ride trials: keys, the streamed run, resume ---- */

/* FNV-1a, 64 bits */
static unsigned long long fnv(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *c = p;
    while (n--) h = (h ^ *c++) * 0x100000001B3ULL;
    return h;
}
#define FNV0 0xCBF29CE484222325ULL

/* FNV-1a of a file's bytes into *h: 0, or -1 when it cannot be read */
static int fnv_file(const char *path, unsigned long long *h)
{
    char buf[65536];
    size_t n;
    FILE *fp = fopen(path, "rb");
    if (!fp) return -1;
    *h = FNV0;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0) *h = fnv(*h, buf, n);
    n = (size_t)ferror(fp);
    fclose(fp);
    return n ? -1 : 0;
}

/* ridegen's argument values of trial t, in order */
static void ride_args(const trial_t *t, char v[6][32])
{
    snprintf(v[5], 32, "%llu", t->person);
    snprintf(v[0], 32, "%.17g", t->minutes);
    snprintf(v[1], 32, "%.17g", t->drive_min);
    snprintf(v[2], 32, "%llu", t->seed);
    snprintf(v[3], 32, "%d", t->width);
    snprintf(v[4], 32, "%d", t->height);
}

/* The key of trial t: its ridegen parameters, msisim's options and the
 * bytes of both programs (a rebuilt renderer or model redoes the trial). */
static void trial_key(const opts_t *o, trial_t *t, unsigned long long bins)
{
    char v[6][32], buf[512];
    int i, n;
    unsigned long long h = FNV0;
    ride_args(t, v);
    n = snprintf(buf, sizeof buf, "msistudy trial 1|%s|person %d", t->cond ? "WAD" : "LAD", t->has_person);
    h = fnv(h, buf, (size_t)n);
    for (i = 0; i < 6; i++) h = fnv(fnv(h, "|", 1), v[i], strlen(v[i]));
    n = snprintf(buf, sizeof buf, "|decimate %s|vv-scale %s|", o->kbuf, o->vv_scale);
    h = fnv(h, buf, (size_t)n);
    if (strcmp(o->vvp_kernel, "sobel") || strcmp(o->vvp_bins, "round")) {
        /* (the VVP options only when not the defaults: keys of studies
         * made before the options stay valid) */
        n = snprintf(buf, sizeof buf, "vvp-kernel %s|vvp-bins %s|", o->vvp_kernel, o->vvp_bins);
        h = fnv(h, buf, (size_t)n);
    }
    if (strcmp(t->realism, "none")) {
        /* (only when not none: keys of studies made before the column stay valid) */
        n = snprintf(buf, sizeof buf, "realism %s|", t->realism);
        h = fnv(h, buf, (size_t)n);
    }
    h = fnv(h, &bins, sizeof bins);
    snprintf(t->key, sizeof t->key, "%016llx", h);
}

/* A kept result: DIR/x.done holds "KEY RESULTHASH" and the result file
 * still has that hash. 1 kept (results read), 0 to be run. */
static int check_kept(trial_t *t)
{
    char path[1200], key[40], res[40], want[17];
    unsigned long long h;
    FILE *fp;
    int ok;
    snprintf(path, sizeof path, "%s.done", t->stem);
    if (!(fp = fopen(path, "r"))) return 0;
    ok = fscanf(fp, "%39s %39s", key, res) == 2;
    fclose(fp);
    if (!ok || strcmp(key, t->key) || fnv_file(t->out, &h) != 0) return 0;
    snprintf(want, sizeof want, "%016llx", h);
    return !strcmp(want, res) && read_result(t) == 0;
}

/* The worker's ridegen and msisim, for on_worker_stop(). */
static volatile pid_t worker_kids[2];

/* SIGINT, SIGTERM in a ride worker (the whole process group has it): wait
 * for ridegen and msisim to end (their .partial files removed), then die of
 * the signal, so msistudy's reaping of the worker covers them too. */
static void on_worker_stop(int sig)
{
    int i;
    for (i = 0; i < 2; i++) {
        if (worker_kids[i] > 0) {
            while (waitpid(worker_kids[i], NULL, 0) < 0 && errno == EINTR) {
            }
        }
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

/* In the trial's child: ridegen --video - | msisim --video -, then the
 * result under its name and the .done record. Exit status 0 or 1. */
static int ride_child(const opts_t *o, const trial_t *t)
{
    char v[6][32], imu[1200], tmp[1200], log[1200], done[1200];
    int pfd[2], st, rc = 0, fd;
    pid_t a, b;
    unsigned long long h;
    outfile_t rec;
    ride_args(t, v);
    snprintf(imu, sizeof imu, "%s.imu.csv", t->stem);
    snprintf(tmp, sizeof tmp, "%s.partial", t->out);
    snprintf(log, sizeof log, "%s.log", t->stem);
    snprintf(done, sizeof done, "%s.done", t->stem);
    remove(done);
    /* msistudy's own names (the study directory is locked): whatever is
     * there, a planted link too, goes; unlink never follows a link */
    unlink(tmp);
    unlink(log);
    snprintf(log, sizeof log, "%s.done.partial", t->stem);
    unlink(log);
    snprintf(log, sizeof log, "%s.log", t->stem);
    if (pipe(pfd) != 0) return 1;
    fd = open(log, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0644);
    if ((a = fork()) == 0) {
        const char *av[] = {o->ridegen, "--condition", t->cond ? "WAD" : "LAD", "--minutes", v[0],
                            "--drive-minutes", v[1], "--seed", v[2], "--width", v[3], "--height", v[4],
                            "--imu", imu, "--video", "-", NULL, NULL, NULL, NULL, NULL};
        int k = 17;
        if (t->has_person) {
            av[k++] = "--participant";
            av[k++] = v[5];
        }
        if (strcmp(t->realism, "none")) { /* none: ridegen's default, not passed */
            av[k++] = "--realism";
            av[k++] = t->realism;
        }
        dup2(pfd[1], 1);
        if (fd >= 0) dup2(fd, 2);
        close(pfd[0]);
        close(pfd[1]);
        execv(o->ridegen, (char *const *)av);
        fprintf(stderr, "msistudy: cannot run %s: %s\n", o->ridegen, strerror(errno));
        _exit(127);
    }
    if ((b = fork()) == 0) {
        const char *av[] = {o->msisim, "--imu", imu, "--video", "-", "--decimate", o->kbuf,
                            "--vv-scale", o->vv_scale, "--vvp-kernel", o->vvp_kernel,
                            "--vvp-bins", o->vvp_bins, "--out", tmp, NULL};
        dup2(pfd[0], 0);
        if (fd >= 0) dup2(fd, 2);
        close(pfd[0]);
        close(pfd[1]);
        if (!freopen("/dev/null", "w", stdout)) _exit(127);
        execv(o->msisim, (char *const *)av);
        fprintf(stderr, "msistudy: cannot run %s: %s\n", o->msisim, strerror(errno));
        _exit(127);
    }
    {
        sigset_t stop;
        sigemptyset(&stop);
        sigaddset(&stop, SIGINT);
        sigaddset(&stop, SIGTERM);
        sigprocmask(SIG_BLOCK, &stop, NULL);
        worker_kids[0] = a;
        worker_kids[1] = b;
        signal(SIGINT, on_worker_stop);
        signal(SIGTERM, on_worker_stop);
        sigprocmask(SIG_UNBLOCK, &stop, NULL);
    }
    close(pfd[0]);
    close(pfd[1]);
    if (fd >= 0) close(fd);
    if (a < 0 || b < 0) return 1;
    if (waitpid(a, &st, 0) != a || !WIFEXITED(st) || WEXITSTATUS(st) != 0) rc = 1;
    if (waitpid(b, &st, 0) != b || !WIFEXITED(st) || WEXITSTATUS(st) != 0) rc = 1;
    if (rc || rename(tmp, t->out) != 0 || fnv_file(t->out, &h) != 0) return 1;
    /* the record, committed by rename too (host_sim/io/outfile.h) */
    if (outfile_open(&rec, "msistudy", done) != 0) return 1;
    fprintf(rec.fp, "%s %016llx\n", t->key, h);
    if (outfile_commit(&rec) != 0) {
        outfile_abort(&rec);
        return 1;
    }
    return 0;
}

/* Start trial t (child process, output to t->out): 0 or -1. */
static int start_trial(const opts_t *o, trial_t *t)
{
    sigset_t stop, old;
    pid_t p;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    sigprocmask(SIG_BLOCK, &stop, &old); /* until its pid is in tr[] for on_stop() */
    p = fork();
    if (p == 0) {
        /* the worker and its children: a process group of their own, which
         * on_stop() signals; the default reaction to the signals */
        setpgid(0, 0);
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        sigprocmask(SIG_SETMASK, &old, NULL);
    } else if (p > 0) {
        setpgid(p, p);
        t->pid = p;
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    if (p == 0 && ride_mode) {
        _exit(ride_child(o, t));
    } else if (p == 0) {
        const char *av[20];
        int k = 0;
        av[k++] = o->msisim; av[k++] = "--imu"; av[k++] = t->imu;
        if (*t->video) {
            av[k++] = "--video"; av[k++] = t->video; av[k++] = "--decimate"; av[k++] = o->kbuf;
            av[k++] = "--vvp-kernel"; av[k++] = o->vvp_kernel; av[k++] = "--vvp-bins"; av[k++] = o->vvp_bins;
        }
        av[k++] = "--vv-scale"; av[k++] = o->vv_scale;
        av[k++] = "--out"; av[k++] = t->out; av[k] = NULL;
        if (!freopen("/dev/null", "w", stdout)) _exit(127);
        execv(o->msisim, (char *const *)av);
        fprintf(stderr, "msistudy: cannot run %s: %s\n", o->msisim, strerror(errno));
        _exit(127);
    }
    if (p < 0) return -1;
    t->pid = p;
    return 0;
}

/* Wait for one child and read its trial's results; 1 if it failed. */
static int reap_trial(const char *manifest)
{
    int st, i, failed = 0;
    pid_t p = wait(&st);
    for (i = 0; i < ntr; i++) {
        if (tr[i].pid == p) {
            tr[i].pid = 0;
            if (!WIFEXITED(st) || WEXITSTATUS(st) != 0 || read_result(&tr[i]) != 0) {
                char ln[16];
                snprintf(ln, sizeof ln, "%d", tr[i].line);
                fprintf(stderr, "\nmsistudy: %s:%s: trial %s %s failed (%s exit %d%s%s)\n", manifest,
                        ln, tr[i].participant, tr[i].cond ? "WAD" : "LAD", ride_mode ? "ridegen | msisim" : "msisim",
                        WIFEXITED(st) ? WEXITSTATUS(st) : -1, ride_mode ? "; log " : "",
                        ride_mode ? tr[i].stem : "");
                failed++;
            }
        }
    }
    return failed;
}

/* One msistudy per study directory: an flock on DIR/.msistudy.lock, held
 * (and inherited by the forked workers, not by the tools they exec) until
 * exit. 0, or 2 with "another msistudy (pid N) is using DIR". */
static int lock_dir(const char *dir)
{
    static int lockfd = -1;
    char p[1000], b[32];
    ssize_t k;
    snprintf(p, sizeof p, "%.900s/.msistudy.lock", dir);
    if ((lockfd = open(p, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644)) < 0) {
        fprintf(stderr, "msistudy: %s: %s\n", p, strerror(errno));
        return 1;
    }
    if (flock(lockfd, LOCK_EX | LOCK_NB) != 0) {
        k = pread(lockfd, b, sizeof b - 1, 0);
        b[k > 0 ? k : 0] = '\0';
        fprintf(stderr, "msistudy: another msistudy (pid %ld) is using %s\n", strtol(b, NULL, 10),
                dir);
        close(lockfd);
        lockfd = -1;
        return 2;
    }
    k = snprintf(b, sizeof b, "%ld\n", (long)getpid());
    if (ftruncate(lockfd, 0) != 0 || pwrite(lockfd, b, (size_t)k, 0) != k) {
        fprintf(stderr, "msistudy: %s: %s\n", p, strerror(errno));
        return 1;
    }
    return 0;
}

/* Ride manifests: the study directory, each trial's files and key, and
 * which trials are kept. Returns the number kept, or -1 (message printed). */
static int prepare_rides(const opts_t *o)
{
    unsigned long long hr, hm, bins;
    int i, kept = 0;
    if (strlen(o->outdir) > 900) {
        fprintf(stderr, "msistudy: --out-dir: path too long\n");
        return -1;
    }
    if (mkdir(o->outdir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "msistudy: %s: %s\n", o->outdir, strerror(errno));
        return -1;
    }
    if ((i = lock_dir(o->outdir)) != 0) {
        return -i;
    }
    if (fnv_file(o->ridegen, &hr) != 0 || fnv_file(o->msisim, &hm) != 0) {
        fprintf(stderr, "msistudy: cannot read %s or %s\n", o->ridegen, o->msisim);
        return -1;
    }
    bins = fnv(fnv(FNV0, &hr, sizeof hr), &hm, sizeof hm);
    for (i = 0; i < ntr; i++) {
        trial_t *t = &tr[i];
        char name[64], stem[1100]; /* locals: the fields share the struct tr[] */
        memcpy(name, t->participant, sizeof name);
        snprintf(stem, sizeof stem, "%.900s/%.63s-%s", o->outdir, name, t->cond ? "WAD" : "LAD");
        memcpy(t->stem, stem, sizeof stem);
        snprintf(t->out, sizeof t->out, "%.1080s.msi.csv", stem);
        trial_key(o, t, bins);
        t->kept = check_kept(t);
        kept += t->kept;
    }
    if (kept) fprintf(stderr, "msistudy: %d of %d trials already complete in %s, kept\n", kept, ntr, o->outdir);
    return kept;
}

/* Run every trial, up to -j at a time, with the progress bar: 0, or 1
 * when a trial failed (message printed). */
static char tmpl[] = "/tmp/msistudyXXXXXX"; /* without a study directory: the trial files */
static int have_tmpl;

/* SIGINT, SIGTERM: forwarded to every worker's process group, each worker
 * reaped, the temporary trial files removed; then msistudy dies of the
 * signal (exit status 130, 143). async-signal-safe calls only. */
static void on_stop(int sig)
{
    int i;
    for (i = 0; i < ntr; i++) {
        if (tr[i].pid > 0) kill(-tr[i].pid, sig);
    }
    for (i = 0; i < ntr; i++) {
        if (tr[i].pid > 0) {
            while (waitpid(tr[i].pid, NULL, 0) < 0 && errno == EINTR) {
            }
        }
    }
    if (have_tmpl) {
        for (i = 0; i < ntr; i++) unlink(tr[i].out);
        rmdir(tmpl);
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

static int run_trials(const opts_t *o)
{
    int i, running = 0, next = 0, done = 0, failed = 0, ran = 0;
    t_start = now_s();
    if (ride_mode) {
        if ((done = prepare_rides(o)) < 0) return done == -2 ? 2 : 1;
    } else {
        if (!mkdtemp(tmpl)) return fail(1, "mkdtemp: %s%s", strerror(errno), "");
        for (i = 0; i < ntr; i++) snprintf(tr[i].out, sizeof tr[i].out, "%s/trial%03d.csv", tmpl, i);
        have_tmpl = 1;
    }
    progress(done, ntr, 0);
    while (done < ntr) {
        while (running < o->jobs && next < ntr) {
            if (tr[next].kept) {
                next++;
                continue;
            }
            if (start_trial(o, &tr[next]) != 0) return fail(1, "fork: %s%s", strerror(errno), "");
            next++;
            running++;
        }
        failed += reap_trial(o->manifest);
        running--;
        done++;
        ran++;
        progress(done, ntr, ran);
    }
    if (!ride_mode) {
        for (i = 0; i < ntr; i++) remove(tr[i].out);
        rmdir(tmpl);
    }
    return failed ? 1 : 0;
}

/* Mean and max MSI and r of every trial. */
static void print_trials(void)
{
    int i;
    printf("Per trial (r: r(theta_vv, theta_g), msisim's gravity; r_f: r(theta_vv, theta_f), the "
           "measured f's direction, the paper's)\n  %-12s %-9s %-4s %10s %10s %10s %10s %8s %8s\n",
           "participant", "group", "cond", "mean SVC", "max SVC", "mean VV", "max VV", "r", "r_f");
    for (i = 0; i < ntr; i++) {
        trial_t *t = &tr[i];
        printf("  %-12s %-9s %-4s %9.4f%% %9.4f%% %9.4f%% %9.4f%% %8.4f %8.4f\n", t->participant,
               t->group ? "WAD->LAD" : "LAD->WAD", t->cond ? "WAD" : "LAD", t->msi_mean[0], t->msi_max[0],
               t->msi_mean[1], t->msi_max[1], t->r, t->r_f);
    }
}

/* SVC-VV has a value in every trial (each had camera frames). */
static int vv_available(void)
{
    int i;
    for (i = 0; i < ntr; i++) {
        if (isnan(tr[i].msi_mean[1])) return 0;
    }
    return 1;
}

/* The four ANOVAs: mean and max MSI of each model. */
static void print_anovas(void)
{
    static const char *what[4] = {"mean MSI, 6 DoF SVC", "max MSI, 6 DoF SVC",
                                  "mean MSI, 6 DoF SVC-VV", "max MSI, 6 DoF SVC-VV"};
    double lad[MAXP], wad[MAXP];
    int grp[MAXP], i, w;
    for (i = 0; i < np; i++) grp[i] = tr[pl[i]].group;
    for (w = 0; w < 4; w++) {
        int model = w / 2, mx = w % 2;
        for (i = 0; i < np; i++) {
            lad[i] = mx ? tr[pl[i]].msi_max[model] : tr[pl[i]].msi_mean[model];
            wad[i] = mx ? tr[pw[i]].msi_max[model] : tr[pw[i]].msi_mean[model];
        }
        if (model == 1 && !vv_available()) {
            printf("\n2x2 mixed ANOVA, %s: not available (SVC-VV needs video in every trial)\n",
                   what[w]);
            continue;
        }
        print_anova(w, what[w], lad, wad, grp);
    }
}

/* Between participants: mean, SD and coefficient of variation (SD / mean)
 * of each model's mean MSI per condition. */
static void print_spread(void)
{
    int c, model, i;
    printf("\nBetween participants (%d): mean MSI per trial, SD and coefficient of variation\n", np);
    for (c = 0; c < 2; c++)
        for (model = 0; model < 2; model++) {
            double m = 0, v = 0;
            for (i = 0; i < np; i++) m += tr[c ? pw[i] : pl[i]].msi_mean[model];
            m /= np;
            for (i = 0; i < np; i++) {
                double d = tr[c ? pw[i] : pl[i]].msi_mean[model] - m;
                v += d * d;
            }
            v = sqrt(v / (np - 1));
            printf("  %-4s %-6s mean %9.4f%%  SD %9.4f%%  CV %.3f\n", c ? "WAD" : "LAD", model ? "SVC-VV" : "SVC",
                   m, v, m > 0 ? v / m : NAN);
        }
}

/* Paired t-tests of r(theta_vv, theta_g) and of r(theta_vv, theta_f), LAD vs WAD. */
static void print_ttest(void)
{
    double rl[MAXP], rw[MAXP];
    stats_t_result_t t;
    int i, k;
    for (k = 0; k < 2; k++) {
        const char *th = k ? "theta_f" : "theta_g";
        for (i = 0; i < np; i++) {
            rl[i] = k ? tr[pl[i]].r_f : tr[pl[i]].r;
            rw[i] = k ? tr[pw[i]].r_f : tr[pw[i]].r;
        }
        if (stats_paired_t(rl, rw, (size_t)np, &t) == 0) {
            printf("%sPaired t-test of r(theta_vv, %s), LAD vs WAD: mean difference %.4f, t(%.0f) = %.4f, "
                   "p = %.4g (two-sided)%s\n", k ? "" : "\n", th, t.mean_diff, t.df, t.t, t.p,
                   t.p < 0.05 ? " *" : "");
        } else {
            printf("%sPaired t-test of r(theta_vv, %s): not available (r needs video with varying "
                   "theta_vv in every trial%s)\n", k ? "" : "\n", th,
                   k ? " and an IMU file with t, ax, ay on msisim's 10 ms grid" : "");
        }
    }
}

/* With MISC for every trial: MSI against MISC, confusion matrices. */
static void print_misc(void)
{
    double ml[MAXP], mw[MAXP], sl[MAXP], sw[MAXP];
    int ex[MAXP], k, model, i, all = 1;
    for (i = 0; i < ntr; i++) all = all && tr[i].have_misc;
    if (!all) return;
    for (k = 0; k < 2; k++) {
        for (model = 0; model < 2; model++) {
            stats_confusion_t c;
            if (model == 1 && !vv_available()) {
                printf("MSI vs MISC (%s, SVC-VV): not available (SVC-VV needs video in every "
                       "trial)\n", k ? "max" : "mean");
                continue;
            }
            for (i = 0; i < np; i++) {
                const trial_t *a = &tr[pl[i]], *b = &tr[pw[i]];
                ml[i] = k ? a->misc_max : a->misc_mean;
                mw[i] = k ? b->misc_max : b->misc_mean;
                sl[i] = k ? a->msi_max[model] : a->msi_mean[model];
                sw[i] = k ? b->msi_max[model] : b->msi_mean[model];
                ex[i] = a->misc_all_zero && b->misc_all_zero;
            }
            stats_confusion(ml, mw, sl, sw, ex, (size_t)np, &c);
            printf("%sMSI vs MISC (%s, %s; positive = LAD < WAD; %u used): TP %u FP %u FN %u TN %u, "
                   "accuracy %.3f precision %.3f recall %.3f F1 %.3f\n", k || model ? "" : "\n",
                   k ? "max" : "mean", model ? "SVC-VV" : "SVC", c.n_used, c.tp, c.fp, c.fn, c.tn,
                   c.accuracy, c.precision, c.recall, c.f1);
        }
    }
}

/* ---- the summary: our figures, the paper's, issue 26's bands ---- */

typedef struct {
    double lad_r_mean, lad_r_sd, wad_r_mean, wad_r_sd;     /* r(theta_vv, theta_f): the paper's */
    double lad_rg_mean, lad_rg_sd, wad_rg_mean, wad_rg_sd; /* r(theta_vv, theta_g): the model's gravity */
    double svc_lad, svc_wad, svc_max_lad, svc_max_wad;     /* mean over participants, % */
    double vv_lad, vv_wad, vv_max_lad, vv_max_wad;
} summary_t;

static void mean_sd(const double *v, int n, double *m, double *sd)
{
    double a = 0, q = 0;
    int i;
    for (i = 0; i < n; i++) a += v[i];
    a /= n;
    for (i = 0; i < n; i++) q += (v[i] - a) * (v[i] - a);
    *m = a;
    *sd = n > 1 ? sqrt(q / (n - 1)) : NAN;
}

static void summarise(summary_t *s)
{
    double v[8][MAXP], sd;
    int i, k;
    for (i = 0; i < np; i++) {
        v[0][i] = tr[pl[i]].r;
        v[1][i] = tr[pw[i]].r;
    }
    mean_sd(v[0], np, &s->lad_rg_mean, &s->lad_rg_sd);
    mean_sd(v[1], np, &s->wad_rg_mean, &s->wad_rg_sd);
    for (i = 0; i < np; i++) {
        const trial_t *a = &tr[pl[i]], *b = &tr[pw[i]];
        v[0][i] = a->r_f;
        v[1][i] = b->r_f;
        v[2][i] = a->msi_mean[0];
        v[3][i] = b->msi_mean[0];
        v[4][i] = a->msi_max[0];
        v[5][i] = b->msi_max[0];
        v[6][i] = a->msi_mean[1];
        v[7][i] = b->msi_mean[1];
    }
    mean_sd(v[0], np, &s->lad_r_mean, &s->lad_r_sd);
    mean_sd(v[1], np, &s->wad_r_mean, &s->wad_r_sd);
    mean_sd(v[2], np, &s->svc_lad, &sd);
    mean_sd(v[3], np, &s->svc_wad, &sd);
    mean_sd(v[4], np, &s->svc_max_lad, &sd);
    mean_sd(v[5], np, &s->svc_max_wad, &sd);
    mean_sd(v[6], np, &s->vv_lad, &sd);
    mean_sd(v[7], np, &s->vv_wad, &sd);
    for (i = 0; i < np; i++) {
        v[6][i] = tr[pl[i]].msi_max[1];
        v[7][i] = tr[pw[i]].msi_max[1];
    }
    mean_sd(v[6], np, &s->vv_max_lad, &sd);
    mean_sd(v[7], np, &s->vv_max_wad, &sd);
    for (k = 0; k < 2; k++) { /* r undefined somewhere: no mean */
        if (isnan(k ? s->wad_r_mean : s->lad_r_mean)) *(k ? &s->wad_r_sd : &s->lad_r_sd) = NAN;
        if (isnan(k ? s->wad_rg_mean : s->lad_rg_mean)) *(k ? &s->wad_rg_sd : &s->lad_rg_sd) = NAN;
    }
}

/* The rows of the comparison: key, what, the paper's figure (text), the
 * band (lo..hi, NaN for an open end) and our value. */
typedef struct {
    const char *key, *what, *paper;
    double lo, hi, ours;
} band_t;

static int bands(const summary_t *s, band_t *b)
{
    int n = 0;
    b[n++] = (band_t){"lad_r_mean", "LAD r(theta_vv, theta_f), mean", "0.44", 0.30, 0.58, s->lad_r_mean};
    b[n++] = (band_t){"lad_r_sd", "LAD r(theta_vv, theta_f), SD", "0.14", 0.08, 0.20, s->lad_r_sd};
    b[n++] = (band_t){"svc_p", "SVC, condition effect on mean MSI, p", "0.626 (F = 0.244)", 0.05, NAN,
                      cond_p[0]};
    b[n++] = (band_t){"svcvv_wad_minus_lad_pp", "SVC-VV, WAD - LAD mean MSI, pp", "about 0.8", 0.4, 1.6,
                      s->vv_wad - s->vv_lad};
    b[n++] = (band_t){"svcvv_F_mean", "SVC-VV, condition effect on mean MSI, F", "9.49", 4, 20,
                      cond_f[2]};
    b[n++] = (band_t){"svcvv_F_max", "SVC-VV, condition effect on max MSI, F", "10.72", 4, 25,
                      cond_f[3]};
    return n;
}

static const char *band_mark(const band_t *b)
{
    if (isnan(b->ours)) return "n/a";
    if ((!isnan(b->lo) && b->ours < b->lo) || (!isnan(b->hi) && b->ours > b->hi)) return "OUT";
    return "in";
}

static void print_compare(const summary_t *s)
{
    band_t b[8];
    int n = bands(s, b), i;
    printf("\nAgainst the paper (27 real riders, F(1, 25)) and issue 26's bands (in: inside the band); "
           "here %d participants, F(1, %d)\n", np, np - 2);
    printf("  %-48s %-18s %-12s %12s %s\n", "measure", "paper", "band", "here", "");
    for (i = 0; i < n; i++) {
        char band[32];
        if (isnan(b[i].hi)) snprintf(band, sizeof band, "> %g", b[i].lo);
        else snprintf(band, sizeof band, "%g .. %g", b[i].lo, b[i].hi);
        printf("  %-48s %-18s %-12s %12.4g %s\n", b[i].what, b[i].paper, band, b[i].ours, band_mark(&b[i]));
    }
    printf("  (also: SVC condition F %.4g (paper 0.244), max MSI F %.4g p %.4g (paper 0.104, 0.750); "
           "SVC-VV p mean %.4g, max %.4g (paper 0.005, 0.003))\n",
           cond_f[0], cond_f[1], cond_p[1], cond_p[2], cond_p[3]);
    printf("  (theta_f: the measured specific force's direction, as the paper evaluated theta_g \"from the "
           "measured acceleration (f = g + a)\"; against msisim's theta_g, the model's gravity: LAD r "
           "mean %.4g SD %.4g, WAD r mean %.4g SD %.4g)\n",
           s->lad_rg_mean, s->lad_rg_sd, s->wad_rg_mean, s->wad_rg_sd);
}

/* A JSON number, null for NaN (JSON has none). */
static void json_num(FILE *fp, const char *key, double v, int last)
{
    if (isnan(v) || isinf(v)) fprintf(fp, "  \"%s\": null%s\n", key, last ? "" : ",");
    else fprintf(fp, "  \"%s\": %.17g%s\n", key, v, last ? "" : ",");
}

static int write_json(const char *path, const summary_t *s)
{
    outfile_t of;
    band_t b[8];
    int n = bands(s, b), i, realism_mixed = 0;
    FILE *fp;
    if (outfile_open(&of, "msistudy", path) != 0) return 1;
    fp = of.fp;
    for (i = 1; i < ntr; i++) realism_mixed |= strcmp(tr[i].realism, tr[0].realism) != 0;
    fprintf(fp, "{\n  \"participants\": %d,\n  \"realism\": \"%s\",\n", np,
            ntr == 0 || !ride_mode ? "recorded" : realism_mixed ? "mixed" : tr[0].realism);
    json_num(fp, "lad_r_mean", s->lad_r_mean, 0);
    json_num(fp, "lad_r_sd", s->lad_r_sd, 0);
    json_num(fp, "wad_r_mean", s->wad_r_mean, 0);
    json_num(fp, "wad_r_sd", s->wad_r_sd, 0);
    json_num(fp, "lad_r_g_mean", s->lad_rg_mean, 0);
    json_num(fp, "lad_r_g_sd", s->lad_rg_sd, 0);
    json_num(fp, "wad_r_g_mean", s->wad_rg_mean, 0);
    json_num(fp, "wad_r_g_sd", s->wad_rg_sd, 0);
    json_num(fp, "svc_F", cond_f[0], 0);
    json_num(fp, "svc_p", cond_p[0], 0);
    json_num(fp, "svc_F_max", cond_f[1], 0);
    json_num(fp, "svc_p_max", cond_p[1], 0);
    json_num(fp, "svc_lad_mean", s->svc_lad, 0);
    json_num(fp, "svc_wad_mean", s->svc_wad, 0);
    json_num(fp, "svc_wad_minus_lad_pp", s->svc_wad - s->svc_lad, 0);
    json_num(fp, "svc_max_wad_minus_lad_pp", s->svc_max_wad - s->svc_max_lad, 0);
    json_num(fp, "svcvv_F_mean", cond_f[2], 0);
    json_num(fp, "svcvv_p_mean", cond_p[2], 0);
    json_num(fp, "svcvv_F_max", cond_f[3], 0);
    json_num(fp, "svcvv_p_max", cond_p[3], 0);
    json_num(fp, "svcvv_lad_mean", s->vv_lad, 0);
    json_num(fp, "svcvv_wad_mean", s->vv_wad, 0);
    json_num(fp, "svcvv_wad_minus_lad_pp", s->vv_wad - s->vv_lad, 0);
    json_num(fp, "svcvv_max_wad_minus_lad_pp", s->vv_max_wad - s->vv_max_lad, 0);
    fprintf(fp, "  \"bands\": {\n");
    for (i = 0; i < n; i++) {
        fprintf(fp, "    \"%s\": {\"lo\": %g, \"hi\": ", b[i].key, b[i].lo);
        if (isnan(b[i].hi)) fprintf(fp, "null");
        else fprintf(fp, "%g", b[i].hi);
        fprintf(fp, ", \"paper\": \"%s\", \"ours\": ", b[i].paper);
        if (isnan(b[i].ours)) fprintf(fp, "null");
        else fprintf(fp, "%.17g", b[i].ours);
        fprintf(fp, ", \"in_band\": %s}%s\n",
                !strcmp(band_mark(&b[i]), "n/a") ? "null" : !strcmp(band_mark(&b[i]), "in") ? "true" : "false",
                i + 1 < n ? "," : "");
    }
    fprintf(fp, "  }\n}\n");
    if (outfile_commit(&of) != 0) {
        outfile_abort(&of);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    opts_t o;
    int rc;
    if ((rc = parse_args(argc, argv, &o)) != 0) return rc;
    if ((rc = load_study(o.manifest)) != 0) return rc;
    {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sigemptyset(&sa.sa_mask);
        sigaddset(&sa.sa_mask, SIGINT);
        sigaddset(&sa.sa_mask, SIGTERM);
        sa.sa_handler = on_stop;
        sigaction(SIGINT, &sa, NULL);
        sigaction(SIGTERM, &sa, NULL);
        outfile_signals("msistudy"); /* SIGXFSZ: a reported write error */
    }
    if ((rc = run_trials(&o)) != 0) return rc;
    print_trials();
    print_anovas();
    print_spread();
    print_ttest();
    print_misc();
    if (!strcmp(o.compare, "paper") || o.report_json) {
        summary_t sm;
        summarise(&sm);
        if (!strcmp(o.compare, "paper")) print_compare(&sm);
        if (o.report_json && write_json(o.report_json, &sm) != 0) {
            outfile_close_stdout("msistudy");
            return 1;
        }
    }
    return outfile_close_stdout("msistudy"); /* a lost report is an error (exit 1) */
}
