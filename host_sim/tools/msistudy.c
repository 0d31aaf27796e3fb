/*
 * msistudy: the paper's evaluation over a cohort of recorded rides.
 *
 *   msistudy [-j N] [--msisim PATH] [--decimate K] [--vv-scale S] MANIFEST.csv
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
 *   max, excluding participants whose MISC is 0 throughout.
 * Exit status: 0 ok, 1 a trial failed, 2 usage error, 3 bad manifest.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../stats/stats.h"

#define MAXT 512
#define MAXP (MAXT / 2)

typedef struct {
    char participant[64];
    int group, cond; /* cond 0 = LAD, 1 = WAD */
    char imu[1024], video[1024], misc[1024], out[1100];
    int line;
    pid_t pid;
    /* results */
    double msi_mean[2], msi_max[2], r, misc_mean, misc_max;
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

static int read_manifest(const char *path)
{
    char line[4096], dir[1024], *f[16], where[1200];
    int col[6] = {-1, -1, -1, -1, -1, -1}, nf, i, ln = 0;
    static const char *names[6] = {"participant", "group", "condition", "imu", "video", "misc"};
    FILE *fp = fopen(path, "r");
    const char *slash = strrchr(path, '/');
    if (!fp) return fail(3, "%s: %s", path, strerror(errno));
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
    if (!fgets(line, sizeof line, fp)) {
        fclose(fp);
        return fail(3, "%s: empty manifest%s", path, "");
    }
    ln = 1;
    nf = split(line, f, 16);
    for (i = 0; i < nf; i++) {
        int k;
        for (k = 0; k < 6; k++) if (!strcmp(f[i], names[k])) col[k] = i;
    }
    for (i = 0; i < 4; i++) {
        if (col[i] < 0) {
            fclose(fp);
            return fail(3, "%s:1: missing column \"%s\"", path, names[i]);
        }
    }
    while (fgets(line, sizeof line, fp)) {
        trial_t *t;
        const char *g, *c;
        ln++;
        if (line[0] == '\n' || line[0] == '\r') continue;
        snprintf(where, sizeof where, "%s:%d", path, ln);
        nf = split(line, f, 16);
        if (ntr >= MAXT) { fclose(fp); return fail(3, "%s: more than %s trials", where, "512"); }
        t = &tr[ntr];
        memset(t, 0, sizeof *t);
        t->line = ln;
        for (i = 0; i < 4; i++) {
            if (col[i] >= nf || !*f[col[i]]) { fclose(fp); return fail(3, "%s: empty %s", where, names[i]); }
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
        join(t->imu, sizeof t->imu, dir, f[col[3]]);
        if (col[4] >= 0 && col[4] < nf) join(t->video, sizeof t->video, dir, f[col[4]]);
        if (col[5] >= 0 && col[5] < nf) join(t->misc, sizeof t->misc, dir, f[col[5]]);
        if (!exists(t->imu)) { fclose(fp); return fail(3, "%s: IMU file %s not found", where, t->imu); }
        if (*t->video && !exists(t->video)) { fclose(fp); return fail(3, "%s: video file %s not found", where, t->video); }
        if (*t->misc && !exists(t->misc)) { fclose(fp); return fail(3, "%s: MISC file %s not found", where, t->misc); }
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

/* Per-trial figures from msisim's CSV. */
static int read_result(trial_t *t)
{
    static double th_vv[200000], th_g[200000];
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
    return 0;
}

static void progress(int done, int total)
{
    int w = 30, k = total ? done * w / total : w, i;
    if (!isatty(2)) {
        fprintf(stderr, "msistudy: %d/%d trials done\n", done, total);
        return;
    }
    fputs("\r[", stderr);
    for (i = 0; i < w; i++) fputc(i < k ? '#' : '.', stderr);
    fprintf(stderr, "] %d/%d trials", done, total);
    if (done == total) fputc('\n', stderr);
}

static void print_anova(const char *what, const double *lad, const double *wad, const int *grp)
{
    static const char *src[STATS_NROWS] = {"Groups", "Conditions", "Interaction"};
    stats_anova_t a;
    int rc = stats_mixed_anova_2x2(lad, wad, grp, (size_t)np, &a), i;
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
    const char *manifest, *msisim;
    char self[1024]; /* default msisim: next to this program */
    char kbuf[8];    /* --decimate, passed on as given */
    const char *vv_scale; /* --vv-scale, passed on (paper or projected) */
    int jobs;
} opts_t;

/* Parse the command line into o: 0, or the exit status (message printed). */
static int parse_args(int argc, char **argv, opts_t *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->jobs = 2;
    snprintf(o->kbuf, sizeof o->kbuf, "2");
    o->vv_scale = "paper";
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            puts("usage: msistudy [-j N] [--msisim PATH] [--decimate K] [--vv-scale paper|projected]\n"
                 "       MANIFEST.csv (SVC-VV per trial: over the steps with camera frames)\n"
                 "MANIFEST: participant,group,condition,imu,video,misc (see the source header\n"
                 "or docs/study.md). Exit: 0 ok, 1 a trial failed, 2 usage, 3 bad manifest.");
            exit(0);
        } else if (!strcmp(argv[i], "-j") && i + 1 < argc) {
            o->jobs = atoi(argv[++i]);
            if (o->jobs < 1 || o->jobs > 64) return fail(2, "-j %s: need 1..64%s", argv[i], "");
        } else if (!strcmp(argv[i], "--msisim") && i + 1 < argc) {
            o->msisim = argv[++i];
        } else if (!strcmp(argv[i], "--vv-scale") && i + 1 < argc) {
            o->vv_scale = argv[++i];
            if (strcmp(o->vv_scale, "paper") && strcmp(o->vv_scale, "projected"))
                return fail(2, "--vv-scale %s: need paper or projected%s", o->vv_scale, "");
        } else if (!strcmp(argv[i], "--decimate") && i + 1 < argc) {
            snprintf(o->kbuf, sizeof o->kbuf, "%s", argv[++i]);
        } else if (argv[i][0] == '-') {
            return fail(2, "unknown option %s%s", argv[i], "");
        } else if (!o->manifest) {
            o->manifest = argv[i];
        } else {
            return fail(2, "unexpected argument %s%s", argv[i], "");
        }
    }
    if (!o->manifest) return fail(2, "usage: msistudy [-j N] MANIFEST.csv%s%s", "", "");
    if (!o->msisim) {
        const char *sl = strrchr(argv[0], '/');
        snprintf(o->self, sizeof o->self, "%.*smsisim", sl ? (int)(sl - argv[0] + 1) : 0, argv[0]);
        o->msisim = o->self;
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

/* Start msisim on trial t (child process, output to t->out): 0 or -1. */
static int start_trial(const opts_t *o, trial_t *t)
{
    pid_t p = fork();
    if (p == 0) {
        const char *av[16];
        int k = 0;
        av[k++] = o->msisim; av[k++] = "--imu"; av[k++] = t->imu;
        if (*t->video) { av[k++] = "--video"; av[k++] = t->video; av[k++] = "--decimate"; av[k++] = o->kbuf; }
        av[k++] = "--vv-scale"; av[k++] = o->vv_scale;
        av[k++] = "--out"; av[k++] = t->out; av[k] = NULL;
        freopen("/dev/null", "w", stdout);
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
                fprintf(stderr, "\nmsistudy: %s:%s: trial %s %s failed (msisim exit %d)\n", manifest,
                        ln, tr[i].participant, tr[i].cond ? "WAD" : "LAD",
                        WIFEXITED(st) ? WEXITSTATUS(st) : -1);
                failed++;
            }
        }
    }
    return failed;
}

/* Run every trial, up to -j at a time, with the progress bar: 0, or 1
 * when a trial failed (message printed). */
static int run_trials(const opts_t *o)
{
    char tmpl[] = "/tmp/msistudyXXXXXX";
    int i, running = 0, next = 0, done = 0, failed = 0;
    if (!mkdtemp(tmpl)) return fail(1, "mkdtemp: %s%s", strerror(errno), "");
    for (i = 0; i < ntr; i++) snprintf(tr[i].out, sizeof tr[i].out, "%s/trial%03d.csv", tmpl, i);

    progress(0, ntr);
    while (done < ntr) {
        while (running < o->jobs && next < ntr) {
            if (start_trial(o, &tr[next]) != 0) return fail(1, "fork: %s%s", strerror(errno), "");
            next++;
            running++;
        }
        failed += reap_trial(o->manifest);
        running--;
        done++;
        progress(done, ntr);
    }
    for (i = 0; i < ntr; i++) remove(tr[i].out);
    rmdir(tmpl);
    return failed ? 1 : 0;
}

/* Mean and max MSI and r of every trial. */
static void print_trials(void)
{
    int i;
    printf("Per trial\n  %-12s %-9s %-4s %10s %10s %10s %10s %8s\n", "participant", "group", "cond",
           "mean SVC", "max SVC", "mean VV", "max VV", "r");
    for (i = 0; i < ntr; i++) {
        trial_t *t = &tr[i];
        printf("  %-12s %-9s %-4s %9.4f%% %9.4f%% %9.4f%% %9.4f%% %8.4f\n", t->participant,
               t->group ? "WAD->LAD" : "LAD->WAD", t->cond ? "WAD" : "LAD", t->msi_mean[0], t->msi_max[0],
               t->msi_mean[1], t->msi_max[1], t->r);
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
        print_anova(what[w], lad, wad, grp);
    }
}

/* Paired t-test of r(theta_vv, theta_g), LAD vs WAD. */
static void print_ttest(void)
{
    double rl[MAXP], rw[MAXP];
    stats_t_result_t t;
    int i;
    for (i = 0; i < np; i++) {
        rl[i] = tr[pl[i]].r;
        rw[i] = tr[pw[i]].r;
    }
    if (stats_paired_t(rl, rw, (size_t)np, &t) == 0) {
        printf("\nPaired t-test of r(theta_vv, theta_g), LAD vs WAD: mean difference %.4f, t(%.0f) = %.4f, "
               "p = %.4g (two-sided)%s\n", t.mean_diff, t.df, t.t, t.p, t.p < 0.05 ? " *" : "");
    } else {
        printf("\nPaired t-test of r: not available (r needs video with varying theta_vv in every trial)\n");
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

int main(int argc, char **argv)
{
    opts_t o;
    int rc;
    if ((rc = parse_args(argc, argv, &o)) != 0) return rc;
    if ((rc = load_study(o.manifest)) != 0) return rc;
    if ((rc = run_trials(&o)) != 0) return rc;
    print_trials();
    print_anovas();
    print_ttest();
    print_misc();
    return 0;
}
