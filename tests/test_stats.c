/*
 * Tests of host_sim/stats/stats.c against tests/stats/vectors.txt (written by
 * tests/stats/make_vectors.py with scipy; the test itself needs no python).
 *
 *     test_stats [VECTORS]     default tests/stats/vectors.txt
 *
 * Every statistic must match to 1e-6 relative with an absolute floor of
 * 1e-12; NaN expected values must be NaN.
 */
#include "../host_sim/stats/stats.h"
#include "harness.h"

#include <stdlib.h>
#include <string.h>

#define MAXN 64
#define TOK 64

/* Next whitespace separated token of f into buf; 0 at end of file. */
static int next_tok(FILE *f, char *buf)
{
    return fscanf(f, "%63s", buf) == 1;
}

/* Skip the rest of a comment line. */
static void skip_line(FILE *f)
{
    int c;
    while ((c = fgetc(f)) != EOF && c != '\n')
        ;
}

static int read_num(FILE *f, double *v)
{
    char buf[TOK], *end;
    if (!next_tok(f, buf))
        return 0;
    *v = strtod(buf, &end);
    return *end == '\0';
}

static int read_vec(FILE *f, double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!read_num(f, &v[i]))
            return 0;
    return 1;
}

static int close_enough(double got, double want)
{
    if (isnan(want))
        return isnan(got);
    return fabs(got - want) <= fmax(1e-6 * fabs(want), 1e-12);
}

#define CHECK_REL(got, want, name, what)                                    \
    do {                                                                    \
        double g_ = (got), w_ = (want);                                     \
        CHECK(close_enough(g_, w_), "%s %s: got %.17g want %.17g", (name),  \
              (what), g_, w_);                                              \
    } while (0)

static int read_n(FILE *f, size_t *n)
{
    double v;
    if (!read_num(f, &v) || v < 0 || v > MAXN || v != floor(v))
        return 0;
    *n = (size_t)v;
    return 1;
}

static void to_int(const double *v, int *o, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        o[i] = (int)v[i];
}

static int run_vectors(const char *path, int *counts)
{
    static const char *const rown[STATS_NROWS] = {"Groups", "Conditions",
                                                  "Interaction"};
    static const char *const coln[7] = {"SS", "DF1", "DF2", "MS",
                                        "F", "p", "np2"};
    FILE *f = fopen(path, "r");
    char kind[TOK], name[TOK];
    double a[MAXN], b[MAXN], c[MAXN], d[MAXN], e[MAXN], w[32];
    int gi[MAXN];
    size_t n;

    if (!f) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    while (next_tok(f, kind)) {
        if (kind[0] == '#') {
            skip_line(f);
            continue;
        }
        if (strcmp(kind, "betainc") == 0) {
            double got = -1.0;
            if (!read_vec(f, w, 4))
                goto bad;
            CHECK(stats_betainc(w[0], w[1], w[2], &got) == 0, "betainc rc");
            CHECK_REL(got, w[3], "betainc", "I");
            counts[4]++;
            continue;
        }
        if (!next_tok(f, name) || !read_n(f, &n))
            goto bad;
        if (strcmp(kind, "pearson") == 0) {
            double r = NAN;
            if (!read_vec(f, a, n) || !read_vec(f, b, n) || !read_vec(f, w, 1))
                goto bad;
            CHECK(stats_pearson(a, b, n, &r) == 0, "%s pearson rc", name);
            CHECK_REL(r, w[0], name, "r");
            counts[0]++;
        } else if (strcmp(kind, "ttest") == 0) {
            stats_t_result_t t;
            memset(&t, 0, sizeof t);
            if (!read_vec(f, a, n) || !read_vec(f, b, n) || !read_vec(f, w, 4))
                goto bad;
            CHECK(stats_paired_t(a, b, n, &t) == 0, "%s ttest rc", name);
            CHECK_REL(t.t, w[0], name, "t");
            CHECK_REL(t.df, w[1], name, "df");
            CHECK_REL(t.p, w[2], name, "p");
            CHECK_REL(t.mean_diff, w[3], name, "mean_diff");
            counts[1]++;
        } else if (strcmp(kind, "anova") == 0) {
            stats_anova_t an;
            int k;
            memset(&an, 0, sizeof an);
            if (!read_vec(f, a, n) || !read_vec(f, b, n) || !read_vec(f, c, n) ||
                !read_vec(f, w, 23))
                goto bad;
            to_int(c, gi, n);
            CHECK(stats_mixed_anova_2x2(a, b, gi, n, &an) == 0, "%s anova rc",
                  name);
            for (k = 0; k < STATS_NROWS; k++) {
                const stats_anova_row_t *r = &an.row[k];
                const double got[7] = {r->ss, r->df1, r->df2, r->ms,
                                       r->f,  r->p,   r->np2};
                int j;
                char what[64];
                for (j = 0; j < 7; j++) {
                    snprintf(what, sizeof what, "%s %s", rown[k], coln[j]);
                    CHECK_REL(got[j], w[7 * k + j], name, what);
                }
            }
            CHECK_REL(an.ss_err_between, w[21], name, "ss_err_between");
            CHECK_REL(an.ss_err_within, w[22], name, "ss_err_within");
            CHECK(an.row[STATS_ROW_CONDITIONS].eps == 1.0 &&
                      isnan(an.row[STATS_ROW_GROUPS].eps) &&
                      isnan(an.row[STATS_ROW_INTERACTION].eps),
                  "%s eps", name);
            counts[2]++;
        } else if (strcmp(kind, "confusion") == 0) {
            stats_confusion_t cm;
            int ex[MAXN];
            unsigned flags;
            memset(&cm, 0, sizeof cm);
            if (!read_vec(f, a, n) || !read_vec(f, b, n) || !read_vec(f, c, n) ||
                !read_vec(f, d, n) || !read_vec(f, e, n) || !read_vec(f, w, 9))
                goto bad;
            to_int(e, ex, n);
            CHECK(stats_confusion(a, b, c, d, ex, n, &cm) == 0,
                  "%s confusion rc", name);
            CHECK(cm.tp == (unsigned)w[0] && cm.fp == (unsigned)w[1] &&
                      cm.fn == (unsigned)w[2] && cm.tn == (unsigned)w[3] &&
                      cm.n_used == (unsigned)w[4],
                  "%s counts %u %u %u %u %u", name, cm.tp, cm.fp, cm.fn, cm.tn,
                  cm.n_used);
            CHECK_REL(cm.accuracy, w[5], name, "accuracy");
            CHECK_REL(cm.precision, w[6], name, "precision");
            CHECK_REL(cm.recall, w[7], name, "recall");
            CHECK_REL(cm.f1, w[8], name, "f1");
            flags = (isnan(w[5]) ? STATS_CONF_NAN_ACCURACY : 0u) |
                    (isnan(w[6]) ? STATS_CONF_NAN_PRECISION : 0u) |
                    (isnan(w[7]) ? STATS_CONF_NAN_RECALL : 0u) |
                    (isnan(w[8]) ? STATS_CONF_NAN_F1 : 0u);
            CHECK(cm.nan_flags == flags, "%s nan_flags %u want %u", name,
                  cm.nan_flags, flags);
            counts[3]++;
        } else {
            goto bad;
        }
    }
    fclose(f);
    return 0;
bad:
    fprintf(stderr, "%s: malformed record (%s)\n", path, kind);
    fclose(f);
    return -1;
}

static void test_betainc_known(void)
{
    double v = -1.0;
    CHECK(stats_betainc(3.0, 3.0, 0.5, &v) == 0 && fabs(v - 0.5) < 1e-14,
          "I_0.5(3,3) = %.17g", v);
    CHECK(stats_betainc(1.0, 1.0, 0.37, &v) == 0 && fabs(v - 0.37) < 1e-14,
          "I_x(1,1) = %.17g", v);
    CHECK(stats_betainc(2.5, 1.0, 0.6, &v) == 0 &&
              fabs(v - pow(0.6, 2.5)) < 1e-14,
          "I_x(a,1) = %.17g", v);
    CHECK(stats_betainc(1.0, 4.0, 0.2, &v) == 0 &&
              fabs(v - (1.0 - pow(0.8, 4.0))) < 1e-14,
          "I_x(1,b) = %.17g", v);
    /* I_x(1/2,1/2) = (2/pi) asin(sqrt(x)) */
    CHECK(stats_betainc(0.5, 0.5, 0.3, &v) == 0 &&
              fabs(v - 2.0 / M_PI * asin(sqrt(0.3))) < 1e-14,
          "I_x(.5,.5) = %.17g", v);
    CHECK(stats_betainc(2.0, 3.0, 0.0, &v) == 0 && v == 0.0, "I_0");
    CHECK(stats_betainc(2.0, 3.0, 1.0, &v) == 0 && v == 1.0, "I_1");
    /* Student t, df 10: two-sided p at t = 2.228138851986 is 0.05 */
    CHECK(stats_betainc(5.0, 0.5, 10.0 / (10.0 + 2.228138851986 * 2.228138851986),
                        &v) == 0 && fabs(v - 0.05) < 1e-10,
          "t(10) p = %.17g", v);
    CHECK(stats_betainc(0.0, 1.0, 0.5, &v) == STATS_EARG, "a = 0");
    CHECK(stats_betainc(1.0, -1.0, 0.5, &v) == STATS_EARG, "b < 0");
    CHECK(stats_betainc(1.0, 1.0, 1.5, &v) == STATS_EARG, "x > 1");
    CHECK(stats_betainc(1.0, 1.0, -0.1, &v) == STATS_EARG, "x < 0");
    CHECK(stats_betainc(1.0, 1.0, NAN, &v) == STATS_ENONFINITE, "x NaN");
    CHECK(stats_betainc(1.0, 1.0, 0.5, NULL) == STATS_EARG, "NULL out");
}

static void test_errors(void)
{
    const double x[4] = {1, 2, 3, 4}, y[4] = {2, 1, 4, 3};
    const double k[4] = {5, 5, 5, 5}, bad[4] = {1, NAN, 3, 4};
    const double xp1[4] = {2, 3, 4, 5};
    const int g[4] = {0, 1, 0, 1}, g0[4] = {0, 0, 0, 0}, g2[4] = {0, 1, 2, 1};
    const double lad[4] = {1, 2, 3, 4}, wad_shift[4] = {2, 3, 4, 5};
    double r;
    stats_t_result_t t;
    stats_anova_t an;
    stats_confusion_t cm;

    CHECK(stats_pearson(x, y, 1, &r) == STATS_EARG, "pearson n=1");
    CHECK(stats_pearson(NULL, y, 4, &r) == STATS_EARG, "pearson NULL");
    CHECK(stats_pearson(x, y, 4, NULL) == STATS_EARG, "pearson NULL out");
    CHECK(stats_pearson(x, k, 4, &r) == STATS_EDEGEN, "pearson const y");
    CHECK(stats_pearson(k, x, 4, &r) == STATS_EDEGEN, "pearson const x");
    CHECK(stats_pearson(x, bad, 4, &r) == STATS_ENONFINITE, "pearson NaN");
    CHECK(stats_pearson(x, y, 2, &r) == 0 && fabs(r + 1.0) < 1e-15,
          "pearson n=2 r=%.17g", r);
    CHECK(stats_pearson(x, xp1, 4, &r) == 0 && fabs(r - 1.0) < 1e-15,
          "pearson r=1");

    CHECK(stats_paired_t(x, y, 1, &t) == STATS_EARG, "t n=1");
    CHECK(stats_paired_t(x, NULL, 4, &t) == STATS_EARG, "t NULL");
    CHECK(stats_paired_t(x, y, 4, NULL) == STATS_EARG, "t NULL out");
    CHECK(stats_paired_t(x, xp1, 4, &t) == STATS_EDEGEN, "t constant diff");
    CHECK(stats_paired_t(x, bad, 4, &t) == STATS_ENONFINITE, "t NaN");

    CHECK(stats_mixed_anova_2x2(x, y, g, 2, &an) == STATS_EARG, "anova n=2");
    CHECK(stats_mixed_anova_2x2(x, y, NULL, 4, &an) == STATS_EARG,
          "anova NULL group");
    CHECK(stats_mixed_anova_2x2(x, y, g, 4, NULL) == STATS_EARG,
          "anova NULL out");
    CHECK(stats_mixed_anova_2x2(x, y, g0, 4, &an) == STATS_EGROUP,
          "anova one group");
    CHECK(stats_mixed_anova_2x2(x, y, g2, 4, &an) == STATS_EGROUP,
          "anova group 2");
    CHECK(stats_mixed_anova_2x2(x, bad, g, 4, &an) == STATS_ENONFINITE,
          "anova NaN");
    /* wad = lad + 1 for everybody: within error 0 */
    CHECK(stats_mixed_anova_2x2(lad, wad_shift, g, 4, &an) == STATS_EDEGEN,
          "anova zero within error");
    CHECK(an.row[STATS_ROW_CONDITIONS].ss == 2.0 &&
              isnan(an.row[STATS_ROW_CONDITIONS].f) &&
              isnan(an.row[STATS_ROW_INTERACTION].p) &&
              !isnan(an.row[STATS_ROW_GROUPS].p) && an.ss_err_within == 0.0,
          "anova degenerate fill: SS %g", an.row[STATS_ROW_CONDITIONS].ss);

    CHECK(stats_confusion(x, y, x, NULL, NULL, 4, &cm) == STATS_EARG,
          "confusion NULL");
    CHECK(stats_confusion(x, y, x, y, NULL, 4, NULL) == STATS_EARG,
          "confusion NULL out");
    CHECK(stats_confusion(x, y, bad, y, NULL, 4, &cm) == STATS_ENONFINITE,
          "confusion NaN");
    {
        const int ex[4] = {0, 1, 0, 0};
        CHECK(stats_confusion(x, y, bad, y, ex, 4, &cm) == 0 && cm.n_used == 3,
              "confusion NaN excluded");
    }
    CHECK(stats_confusion(x, y, x, y, NULL, 0, &cm) == 0 && cm.n_used == 0 &&
              isnan(cm.accuracy) && cm.nan_flags == 15u,
          "confusion n=0");
    /* x < y for i=0,2; identical arrays as prediction: perfect */
    CHECK(stats_confusion(x, y, x, y, NULL, 4, &cm) == 0 && cm.tp == 2 &&
              cm.tn == 2 && cm.f1 == 1.0 && cm.nan_flags == 0,
          "confusion perfect");
    CHECK(strcmp(stats_strerror(STATS_EDEGEN), "unknown error") != 0 &&
              strcmp(stats_strerror(-99), "unknown error") == 0,
          "strerror");
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "tests/stats/vectors.txt";
    int counts[5] = {0, 0, 0, 0, 0};

    test_betainc_known();
    test_errors();
    CHECK(run_vectors(path, counts) == 0, "read %s", path);
    /* guard against a truncated or empty vector file */
    CHECK(counts[0] >= 8 && counts[1] >= 7 && counts[2] >= 7 &&
              counts[3] >= 7 && counts[4] >= 10,
          "vector records: pearson %d ttest %d anova %d confusion %d "
          "betainc %d",
          counts[0], counts[1], counts[2], counts[3], counts[4]);
    return th_done("test_stats");
}
