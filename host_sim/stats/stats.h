/*
 * Statistics of the paper's evaluation (host only): Pearson correlation,
 * paired t-test, 2x2 mixed-design ANOVA (within: condition LAD/WAD; between:
 * order group LAD->WAD / WAD->LAD, unequal group sizes allowed) and the
 * confusion matrix of MSI against MISC with accuracy, precision, recall, F1.
 *
 * p-values come from the regularized incomplete beta function I_x(a, b),
 * evaluated here (Lentz continued fraction + Lanczos log-gamma, ~1e-14
 * relative), so results do not depend on a statistics library:
 *   Student t, two-sided:  p = I_{df/(df+t^2)}(df/2, 1/2)
 *   F(d1, d2) upper tail:  p = I_{d2/(d2+d1 F)}(d2/2, d1/2)
 *
 * Typical use (one row per participant, lad[i]/wad[i] its mean MISC in each
 * condition, group[i] 0 for LAD->WAD and 1 for WAD->LAD):
 *
 *     stats_anova_t a;
 *     if (stats_mixed_anova_2x2(lad, wad, group, n, &a) != 0) { fail }
 *     printf("Conditions F(%g,%g) = %.3f, p = %.3f, np2 = %.3f\n",
 *            a.row[STATS_ROW_CONDITIONS].df1, a.row[STATS_ROW_CONDITIONS].df2,
 *            a.row[STATS_ROW_CONDITIONS].f, a.row[STATS_ROW_CONDITIONS].p,
 *            a.row[STATS_ROW_CONDITIONS].np2);
 *
 * Every function returns 0 or one of the negative STATS_E* codes below; on
 * an error *out is unspecified unless the function says otherwise. All
 * inputs must be finite (NaN/Inf is STATS_ENONFINITE). No global state, no
 * heap, no I/O: thread safe.
 */
#ifndef HOST_SIM_STATS_H
#define HOST_SIM_STATS_H

#include <stddef.h>

/* Error codes (all negative). */
#define STATS_EARG (-1)       /* NULL pointer, n too small, argument out of domain */
#define STATS_ENONFINITE (-2) /* an input value is NaN or infinite */
#define STATS_EDEGEN (-3)     /* zero variance / zero error term: statistic undefined */
#define STATS_EGROUP (-4)     /* group value not 0/1, or a group is empty */
#define STATS_ECONV (-5)      /* incomplete beta continued fraction did not converge */

/* Short English text for a STATS_E* code ("ok" for 0); never NULL. */
const char *stats_strerror(int code);

/* Regularized incomplete beta I_x(a, b) = B(x; a, b) / B(a, b) into *out.
 * Needs a > 0, b > 0, 0 <= x <= 1 (else STATS_EARG); STATS_ECONV if the
 * continued fraction has not converged after 1000 terms (does not happen
 * for a, b below ~1e5). Small results keep their relative accuracy when
 * x < (a+1)/(a+b+2) (the F and t tails of this module satisfy this when
 * p is small). */
int stats_betainc(double a, double b, double x, double *out);

/* Pearson product-moment correlation r of x[0..n-1] and y[0..n-1] (two-pass
 * means, then sum of products / sqrt of product of sums of squares), clamped
 * to [-1, 1]. STATS_EARG if a pointer is NULL or n < 2; STATS_EDEGEN if x or
 * y has zero variance. */
int stats_pearson(const double *x, const double *y, size_t n, double *r);

/* Paired (dependent) t-test of a against b, d[i] = a[i] - b[i]. */
typedef struct {
    double t;         /* mean_diff / (sd(d) / sqrt(n)), sd with n-1 */
    double df;        /* n - 1 */
    double p;         /* two-sided p-value */
    double mean_diff; /* mean of a[i] - b[i] */
} stats_t_result_t;

/* Paired t-test (same as scipy.stats.ttest_rel(a, b)). STATS_EARG if a
 * pointer is NULL or n < 2; STATS_EDEGEN if all differences are equal
 * (sd(d) = 0, t undefined). */
int stats_paired_t(const double *a, const double *b, size_t n,
                   stats_t_result_t *out);

/* Rows of stats_anova_t.row[]. */
#define STATS_ROW_GROUPS 0      /* between: order group */
#define STATS_ROW_CONDITIONS 1  /* within: LAD vs WAD */
#define STATS_ROW_INTERACTION 2 /* group x condition */
#define STATS_NROWS 3

/* One ANOVA table row, columns as in the paper (and pingouin.mixed_anova). */
typedef struct {
    double ss;  /* sum of squares of the effect */
    double df1; /* effect degrees of freedom (1 for every row of a 2x2) */
    double df2; /* error degrees of freedom (n - 2 for every row) */
    double ms;  /* ss / df1 */
    double f;   /* ms / ms_error of the row's stratum */
    double p;   /* upper tail of F(df1, df2) at f */
    double np2; /* partial eta squared ss / (ss + ss_error of the stratum) */
    double eps; /* sphericity epsilon: 1 for Conditions (2 levels), NaN else */
} stats_anova_row_t;

typedef struct {
    stats_anova_row_t row[STATS_NROWS];
    double ss_err_between; /* subjects within groups, df n - 2 */
    double ss_err_within;  /* condition x subjects within groups, df n - 2 */
    size_t n_group[2];     /* participants in group 0 and group 1 */
} stats_anova_t;

/* 2x2 mixed-design ANOVA. lad[i], wad[i]: participant i's value in each
 * condition; group[i]: 0 or 1. Unequal group sizes are handled exactly:
 * with s_i = lad_i + wad_i, d_i = wad_i - lad_i, N = n, n_g group sizes,
 * S_g, D_g group means of s, d and S, D their means over all N:
 *   SS_groups      = sum_g n_g (S_g - S)^2 / 2
 *   SS_err_between = sum_i (s_i - S_g(i))^2 / 2
 *   SS_conditions  = N D^2 / 2
 *   SS_interaction = sum_g n_g (D_g - D)^2 / 2
 *   SS_err_within  = sum_i (d_i - D_g(i))^2 / 2
 * which is the long-form decomposition of pingouin.mixed_anova (conditions
 * SS from the condition marginal means, i.e. weighted by group size;
 * interaction = total - groups - conditions - cell residual). Groups is
 * tested against SS_err_between, Conditions and Interaction against
 * SS_err_within, each with df (1, N - 2).
 * STATS_EARG if a pointer is NULL or n < 3; STATS_EGROUP if a group value
 * is not 0 or 1 or a group has no participant; STATS_EDEGEN if an error
 * SS is 0 (relative to the data scale): then ss, df1, df2, ms,
 * ss_err_* and n_group are filled and f, p, np2 of the affected rows are NaN. */
int stats_mixed_anova_2x2(const double *lad, const double *wad,
                          const int *group, size_t n, stats_anova_t *out);

/* Bits of stats_confusion_t.nan_flags: which ratios had a zero denominator
 * (and are NaN). */
#define STATS_CONF_NAN_ACCURACY 1u  /* no participant left (TP+FP+FN+TN = 0) */
#define STATS_CONF_NAN_PRECISION 2u /* TP + FP = 0 */
#define STATS_CONF_NAN_RECALL 4u    /* TP + FN = 0 */
#define STATS_CONF_NAN_F1 8u        /* precision or recall NaN, or both 0 */

typedef struct {
    unsigned tp, fp, fn, tn; /* counts over included participants */
    unsigned n_used;         /* tp + fp + fn + tn */
    double accuracy;         /* (TP + TN) / n_used */
    double precision;        /* TP / (TP + FP) */
    double recall;           /* TP / (TP + FN) */
    double f1;               /* 2 P R / (P + R) */
    unsigned nan_flags;      /* STATS_CONF_NAN_* bits */
} stats_confusion_t;

/* Confusion matrix of the predicted MSI against the reported MISC
 * (paper table "Definition of confusion matrix"): for participant i, true
 * positive state is misc_lad[i] < misc_wad[i], predicted positive state is
 * msi_lad[i] < msi_wad[i]; equality is negative. exclude may be NULL (keep
 * everybody); otherwise participants with exclude[i] != 0 are skipped (the
 * paper excludes those who reported MISC = 0 at all times in both
 * conditions; that needs the time series, so the caller decides). A zero
 * denominator gives NaN and sets the matching nan_flags bit; this is not an
 * error. STATS_EARG if a data pointer or out is NULL (n = 0 is allowed);
 * STATS_ENONFINITE if a value of an included participant is not finite
 * (excluded participants' values are not read). */
int stats_confusion(const double *misc_lad, const double *misc_wad,
                    const double *msi_lad, const double *msi_wad,
                    const int *exclude, size_t n, stats_confusion_t *out);

#endif
