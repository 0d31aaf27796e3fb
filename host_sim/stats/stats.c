/*
 * Statistics of the paper's evaluation; see stats.h.
 */
#include "stats.h"

#include <math.h>
#include <sleef.h> /* SLEEF's scalar log, log1p, exp: the same bits on every x86-64
                     * CPU, as host_sim/sim/dmath.h says for the synthetic world */

/* A sum of squared deviations at or below STATS_DEGEN_REL times the sum of
 * squares of the raw values is rounding noise: treated as exactly zero. */
#define STATS_DEGEN_REL 1e-28
#define STATS_CF_MAXIT 1000
#define STATS_CF_EPS 1e-15
#define STATS_CF_TINY 1e-300

const char *stats_strerror(int code)
{
    switch (code) {
    case 0: return "ok";
    case STATS_EARG: return "invalid argument";
    case STATS_ENONFINITE: return "input value is not finite";
    case STATS_EDEGEN: return "zero variance: statistic undefined";
    case STATS_EGROUP: return "group must be 0 or 1 and both groups non-empty";
    case STATS_ECONV: return "incomplete beta did not converge";
    default: return "unknown error";
    }
}

/* log Gamma(x) for x > 0: Lanczos approximation (g = 7, 9 terms), with
 * Gamma(x) = Gamma(x + 1) / x below 0.5. */
static double stats_lgamma(double x)
{
    static const double c[9] = {
        0.99999999999980993,     676.5203681218851,
        -1259.1392167224028,     771.32342877765313,
        -176.61502916214059,     12.507343278686905,
        -0.13857109526572012,    9.9843695780195716e-6,
        1.5056327351493116e-7};
    double z, a, t;
    int i;

    if (x < 0.5)
        return stats_lgamma(x + 1.0) - Sleef_log_u10(x);
    z = x - 1.0;
    a = c[0];
    for (i = 1; i < 9; i++)
        a += c[i] / (z + (double)i);
    t = z + 7.5;
    return 0.91893853320467274178 + (z + 0.5) * Sleef_log_u10(t) - t + Sleef_log_u10(a);
}

/* One modified-Lentz step with the coefficient aa: updates c and d (kept
 * away from 0) and returns the factor d c for the fraction. */
static double stats_lentz_step(double aa, double *c, double *d)
{
    *d = 1.0 + aa * *d;
    if (fabs(*d) < STATS_CF_TINY)
        *d = STATS_CF_TINY;
    *c = 1.0 + aa / *c;
    if (fabs(*c) < STATS_CF_TINY)
        *c = STATS_CF_TINY;
    *d = 1.0 / *d;
    return *d * *c;
}

/* Continued fraction of I_x(a, b) (modified Lentz), as in Numerical Recipes
 * betacf. Returns 0 and *out, or STATS_ECONV. */
static int stats_betacf(double a, double b, double x, double *out)
{
    double qab = a + b, qap = a + 1.0, qam = a - 1.0;
    double c = 1.0, d = 1.0 - qab * x / qap, h;
    int m;

    if (fabs(d) < STATS_CF_TINY)
        d = STATS_CF_TINY;
    d = 1.0 / d;
    h = d;
    for (m = 1; m <= STATS_CF_MAXIT; m++) {
        double m2 = 2.0 * m, del;
        /* the even and then the odd coefficient of the fraction */
        h *= stats_lentz_step(m * (b - m) * x / ((qam + m2) * (a + m2)), &c, &d);
        del = stats_lentz_step(-(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)), &c, &d);
        h *= del;
        if (fabs(del - 1.0) < STATS_CF_EPS) {
            *out = h;
            return 0;
        }
    }
    return STATS_ECONV;
}

int stats_betainc(double a, double b, double x, double *out)
{
    double lbt, cf;
    int rc;

    if (!out)
        return STATS_EARG;
    if (!isfinite(a) || !isfinite(b) || !isfinite(x))
        return STATS_ENONFINITE;
    if (!(a > 0.0) || !(b > 0.0) || x < 0.0 || x > 1.0)
        return STATS_EARG;
    if (x == 0.0) {
        *out = 0.0;
        return 0;
    }
    if (x == 1.0) {
        *out = 1.0;
        return 0;
    }
    lbt = stats_lgamma(a + b) - stats_lgamma(a) - stats_lgamma(b) +
          a * Sleef_log_u10(x) + b * Sleef_log1p_u10(-x);
    if (x < (a + 1.0) / (a + b + 2.0)) {
        rc = stats_betacf(a, b, x, &cf);
        if (rc)
            return rc;
        *out = Sleef_exp_u10(lbt) * cf / a;
    } else {
        rc = stats_betacf(b, a, 1.0 - x, &cf);
        if (rc)
            return rc;
        *out = 1.0 - Sleef_exp_u10(lbt) * cf / b;
    }
    if (*out < 0.0)
        *out = 0.0;
    if (*out > 1.0)
        *out = 1.0;
    return 0;
}

/* Upper tail P(F > f) of F(d1, d2), f >= 0. */
static int stats_f_sf(double f, double d1, double d2, double *p)
{
    if (f <= 0.0) {
        *p = 1.0;
        return 0;
    }
    return stats_betainc(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f), p);
}

static int stats_all_finite(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int stats_pearson(const double *x, const double *y, size_t n, double *r)
{
    double mx = 0.0, my = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
    double rx = 0.0, ry = 0.0, v;
    size_t i;

    if (!x || !y || !r || n < 2)
        return STATS_EARG;
    if (!stats_all_finite(x, n) || !stats_all_finite(y, n))
        return STATS_ENONFINITE;
    for (i = 0; i < n; i++) {
        mx += x[i];
        my += y[i];
        rx += x[i] * x[i];
        ry += y[i] * y[i];
    }
    mx /= (double)n;
    my /= (double)n;
    for (i = 0; i < n; i++) {
        double dx = x[i] - mx, dy = y[i] - my;
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    if (sxx <= STATS_DEGEN_REL * rx || syy <= STATS_DEGEN_REL * ry)
        return STATS_EDEGEN;
    v = sxy / (sqrt(sxx) * sqrt(syy));
    *r = v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v);
    return 0;
}

int stats_paired_t(const double *a, const double *b, size_t n,
                   stats_t_result_t *out)
{
    double md = 0.0, ss = 0.0, raw = 0.0, df, t, p;
    size_t i;
    int rc;

    if (!a || !b || !out || n < 2)
        return STATS_EARG;
    if (!stats_all_finite(a, n) || !stats_all_finite(b, n))
        return STATS_ENONFINITE;
    for (i = 0; i < n; i++) {
        double d = a[i] - b[i];
        md += d;
        raw += d * d;
    }
    md /= (double)n;
    for (i = 0; i < n; i++) {
        double e = (a[i] - b[i]) - md;
        ss += e * e;
    }
    if (ss <= STATS_DEGEN_REL * raw)
        return STATS_EDEGEN;
    df = (double)(n - 1);
    t = md / (sqrt(ss / df) / sqrt((double)n));
    rc = stats_betainc(df / 2.0, 0.5, df / (df + t * t), &p);
    if (rc)
        return rc;
    out->t = t;
    out->df = df;
    out->p = p;
    out->mean_diff = md;
    return 0;
}

/* Fill f, p, np2 of row r against error ss_err with df2; NaN if ss_err is
 * degenerate. */
static int stats_anova_test(stats_anova_row_t *r, double ss_err, int degen)
{
    if (degen) {
        r->f = NAN;
        r->p = NAN;
        r->np2 = NAN;
        return 0;
    }
    r->f = r->ms / (ss_err / r->df2);
    r->np2 = r->ss / (r->ss + ss_err);
    return stats_f_sf(r->f, r->df1, r->df2, &r->p);
}

int stats_mixed_anova_2x2(const double *lad, const double *wad,
                          const int *group, size_t n, stats_anova_t *out)
{
    double sg[2] = {0.0, 0.0}, dg[2] = {0.0, 0.0};
    double s_all = 0.0, d_all = 0.0, raw = 0.0;
    double ss_grp = 0.0, ss_int = 0.0, ss_eb = 0.0, ss_ew = 0.0;
    size_t ng[2] = {0, 0}, i;
    int k, rc, degen_b, degen_w;

    if (!lad || !wad || !group || !out || n < 3)
        return STATS_EARG;
    if (!stats_all_finite(lad, n) || !stats_all_finite(wad, n))
        return STATS_ENONFINITE;
    for (i = 0; i < n; i++) {
        double s = lad[i] + wad[i], d = wad[i] - lad[i];
        if (group[i] != 0 && group[i] != 1)
            return STATS_EGROUP;
        ng[group[i]]++;
        sg[group[i]] += s;
        dg[group[i]] += d;
        s_all += s;
        d_all += d;
        raw += lad[i] * lad[i] + wad[i] * wad[i];
    }
    if (ng[0] == 0 || ng[1] == 0)
        return STATS_EGROUP;
    s_all /= (double)n;
    d_all /= (double)n;
    for (k = 0; k < 2; k++) {
        sg[k] /= (double)ng[k];
        dg[k] /= (double)ng[k];
        ss_grp += (double)ng[k] * (sg[k] - s_all) * (sg[k] - s_all);
        ss_int += (double)ng[k] * (dg[k] - d_all) * (dg[k] - d_all);
    }
    for (i = 0; i < n; i++) {
        double es = lad[i] + wad[i] - sg[group[i]];
        double ed = wad[i] - lad[i] - dg[group[i]];
        ss_eb += es * es;
        ss_ew += ed * ed;
    }
    ss_grp /= 2.0;
    ss_int /= 2.0;
    ss_eb /= 2.0;
    ss_ew /= 2.0;

    out->row[STATS_ROW_GROUPS].ss = ss_grp;
    out->row[STATS_ROW_CONDITIONS].ss = (double)n * d_all * d_all / 2.0;
    out->row[STATS_ROW_INTERACTION].ss = ss_int;
    for (k = 0; k < STATS_NROWS; k++) {
        out->row[k].df1 = 1.0;
        out->row[k].df2 = (double)(n - 2);
        out->row[k].ms = out->row[k].ss / out->row[k].df1;
        out->row[k].eps = NAN;
    }
    out->row[STATS_ROW_CONDITIONS].eps = 1.0;
    out->ss_err_between = ss_eb;
    out->ss_err_within = ss_ew;
    out->n_group[0] = ng[0];
    out->n_group[1] = ng[1];

    degen_b = ss_eb <= STATS_DEGEN_REL * raw;
    degen_w = ss_ew <= STATS_DEGEN_REL * raw;
    rc = stats_anova_test(&out->row[STATS_ROW_GROUPS], ss_eb, degen_b);
    if (!rc)
        rc = stats_anova_test(&out->row[STATS_ROW_CONDITIONS], ss_ew, degen_w);
    if (!rc)
        rc = stats_anova_test(&out->row[STATS_ROW_INTERACTION], ss_ew, degen_w);
    if (rc)
        return rc;
    return (degen_b || degen_w) ? STATS_EDEGEN : 0;
}

int stats_confusion(const double *misc_lad, const double *misc_wad,
                    const double *msi_lad, const double *msi_wad,
                    const int *exclude, size_t n, stats_confusion_t *out)
{
    unsigned tp = 0, fp = 0, fn = 0, tn = 0, flags = 0;
    double acc, prec, rec, f1;
    size_t i;

    if (!misc_lad || !misc_wad || !msi_lad || !msi_wad || !out)
        return STATS_EARG;
    for (i = 0; i < n; i++) {
        int truth, pred;
        if (exclude && exclude[i])
            continue;
        if (!isfinite(misc_lad[i]) || !isfinite(misc_wad[i]) ||
            !isfinite(msi_lad[i]) || !isfinite(msi_wad[i]))
            return STATS_ENONFINITE;
        truth = misc_lad[i] < misc_wad[i];
        pred = msi_lad[i] < msi_wad[i];
        if (truth && pred)
            tp++;
        else if (pred)
            fp++;
        else if (truth)
            fn++;
        else
            tn++;
    }
    out->tp = tp;
    out->fp = fp;
    out->fn = fn;
    out->tn = tn;
    out->n_used = tp + fp + fn + tn;
    if (out->n_used) {
        acc = (double)(tp + tn) / (double)out->n_used;
    } else {
        acc = NAN;
        flags |= STATS_CONF_NAN_ACCURACY;
    }
    if (tp + fp) {
        prec = (double)tp / (double)(tp + fp);
    } else {
        prec = NAN;
        flags |= STATS_CONF_NAN_PRECISION;
    }
    if (tp + fn) {
        rec = (double)tp / (double)(tp + fn);
    } else {
        rec = NAN;
        flags |= STATS_CONF_NAN_RECALL;
    }
    if (isnan(prec) || isnan(rec) || prec + rec == 0.0) {
        f1 = NAN;
        flags |= STATS_CONF_NAN_F1;
    } else {
        f1 = 2.0 * prec * rec / (prec + rec);
    }
    out->accuracy = acc;
    out->precision = prec;
    out->recall = rec;
    out->f1 = f1;
    out->nan_flags = flags;
    return 0;
}
