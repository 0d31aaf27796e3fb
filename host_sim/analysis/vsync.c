/* Camera-to-IMU clock offset by cross-correlation; see vsync.h and
 * docs/msisim.md "Video sync". */
#include "vsync.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../model/vvp.h"

#define PI 3.14159265358979323846

void vsync_series_free(vsync_series_t *s)
{
    free(s->t);
    free(s->v);
    free(s->ok);
    memset(s, 0, sizeof *s);
}

int vsync_series_add(vsync_series_t *s, double t, double v, int ok)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 1024;
        double *nt = realloc(s->t, cap * sizeof *nt), *nv;
        unsigned char *nok;
        if (!nt) {
            return -1;
        }
        s->t = nt;
        if (!(nv = realloc(s->v, cap * sizeof *nv))) {
            return -1;
        }
        s->v = nv;
        if (!(nok = realloc(s->ok, cap))) {
            return -1;
        }
        s->ok = nok;
        s->cap = cap;
    }
    s->t[s->n] = t;
    s->v[s->n] = v;
    s->ok[s->n] = (unsigned char)(ok != 0);
    s->n++;
    return 0;
}

/* The correlation problem, prepared once: the usable frame intervals and
 * the running integral of the roll rate. */
typedef struct {
    const vsync_series_t *fr, *roll;
    double *cum;    /* deg: integral of the roll rate from roll->t[0] */
    size_t *pair;   /* first frame i of each usable interval ... */
    size_t *pend;   /* ... and its last frame j (t_j >= t_i + VSYNC_SPAN_S) */
    double *vid;    /* deg/s: the video's rate over each interval */
    double *imu;    /* deg/s: the IMU's over it, at the current d */
    double vid_mean, vid_ss; /* mean and sum of squared deviations of vid */
    long np;
} prob_t;

static void prob_free(prob_t *p)
{
    free(p->cum);
    free(p->pair);
    free(p->pend);
    free(p->vid);
    free(p->imu);
}

/* 0, or -1 (out of memory: p->np = -1; too little: p->np < MIN_PAIRS). */
static int prob_init(prob_t *p, const vsync_series_t *fr, const vsync_series_t *roll,
                     double window_s)
{
    size_t i, j;
    memset(p, 0, sizeof *p);
    p->fr = fr;
    p->roll = roll;
    p->cum = malloc((roll->n ? roll->n : 1) * sizeof *p->cum);
    p->pair = malloc((fr->n ? fr->n : 1) * sizeof *p->pair);
    p->pend = malloc((fr->n ? fr->n : 1) * sizeof *p->pend);
    p->vid = malloc((fr->n ? fr->n : 1) * sizeof *p->vid);
    p->imu = malloc((fr->n ? fr->n : 1) * sizeof *p->imu);
    if (!p->cum || !p->pair || !p->pend || !p->vid || !p->imu) {
        p->np = -1;
        return -1;
    }
    if (roll->n < 2) {
        return 0;
    }
    p->cum[0] = 0.0;
    for (i = 1; i < roll->n; i++) {
        p->cum[i] = p->cum[i - 1] + 0.5 * (roll->v[i] + roll->v[i - 1]) * (roll->t[i] - roll->t[i - 1]);
    }
    for (i = 0, j = 1; i + 1 < fr->n; i++) {
        double dt;
        if (j <= i) {
            j = i + 1;
        }
        while (j + 1 < fr->n && fr->t[j] < fr->t[i] + VSYNC_SPAN_S) {
            j++;
        }
        dt = fr->t[j] - fr->t[i];
        if (fr->ok[i] && fr->ok[j] && dt > 0 && dt <= VSYNC_SPAN_S + VSYNC_MAX_DT &&
            fr->t[i] - window_s >= roll->t[0] && fr->t[j] + window_s <= roll->t[roll->n - 1]) {
            p->pair[p->np] = i;
            p->pend[p->np] = j;
            p->vid[p->np] = (fr->v[j] - fr->v[i]) / dt;
            p->vid_mean += p->vid[p->np];
            p->np++;
        }
    }
    if (p->np > 0) {
        long j;
        p->vid_mean /= (double)p->np;
        for (j = 0; j < p->np; j++) {
            double e = p->vid[j] - p->vid_mean;
            p->vid_ss += e * e;
        }
    }
    return 0;
}

/* The running integral at time t (inside the roll span), from sample *k
 * on (t non-decreasing between calls). */
static double cum_at(const prob_t *p, double t, size_t *k)
{
    const double *rt = p->roll->t;
    size_t n = p->roll->n;
    while (*k + 2 < n && rt[*k + 1] <= t) {
        (*k)++;
    }
    while (*k > 0 && rt[*k] > t) {
        (*k)--;
    }
    {
        double a = rt[*k], b = rt[*k + 1], u = b > a ? (t - a) / (b - a) : 0.0;
        if (u < 0) u = 0;
        if (u > 1) u = 1;
        return p->cum[*k] + u * (p->cum[*k + 1] - p->cum[*k]);
    }
}

/* Pearson r of vid and imu(d); fills p->imu. -2 when undefined. */
static double prob_corr(prob_t *p, double d)
{
    size_t k = 0, k2 = 0; /* search positions of the intervals' starts and ends */
    long j;
    double mean = 0, ss = 0, sp = 0;
    if (p->np < 2 || p->vid_ss <= 0) {
        return -2;
    }
    for (j = 0; j < p->np; j++) {
        size_t i = p->pair[j], e = p->pend[j];
        const double *ft = p->fr->t;
        double a = cum_at(p, ft[i] + d, &k), b = cum_at(p, ft[e] + d, &k2);
        p->imu[j] = (b - a) / (ft[e] - ft[i]);
        mean += p->imu[j];
    }
    mean /= (double)p->np;
    for (j = 0; j < p->np; j++) {
        double e = p->imu[j] - mean;
        ss += e * e;
        sp += e * (p->vid[j] - p->vid_mean);
    }
    return ss > 0 ? sp / sqrt(ss * p->vid_ss) : -2;
}

/* Standard deviation of the roll rate over [a, b] (deg/s). */
static double roll_std(const vsync_series_t *roll, double a, double b)
{
    size_t i, n = 0;
    double m = 0, ss = 0;
    for (i = 0; i < roll->n; i++) {
        if (roll->t[i] >= a && roll->t[i] <= b) {
            m += roll->v[i];
            n++;
        }
    }
    if (n < 2) {
        return 0;
    }
    m /= (double)n;
    for (i = 0; i < roll->n; i++) {
        if (roll->t[i] >= a && roll->t[i] <= b) {
            ss += (roll->v[i] - m) * (roll->v[i] - m);
        }
    }
    return sqrt(ss / (double)(n - 1));
}

double vsync_corr(const vsync_series_t *frames, const vsync_series_t *roll, double window_s,
                  double d)
{
    prob_t p;
    double r = -2;
    if (prob_init(&p, frames, roll, window_s) == 0) {
        r = prob_corr(&p, d);
    }
    prob_free(&p);
    return r;
}

int vsync_estimate(const vsync_series_t *frames, const vsync_series_t *roll, double window_s,
                   vsync_result_t *r)
{
    prob_t p;
    long nc = 2 * (long)floor(window_s / VSYNC_COARSE_S + 1e-9) + 1, j, best = 0, lo, hi;
    long nfine = 2 * (long)llround(VSYNC_COARSE_S / VSYNC_FINE_S) + 1, fbest = 0;
    double *rc = NULL, rf[128], dbest, rmin = 2;
    int rcode = -1;

    memset(r, 0, sizeof *r);
    r->window_s = window_s;
    r->second = -1;
    if (prob_init(&p, frames, roll, window_s) != 0 || !(rc = calloc((size_t)nc, sizeof *rc))) {
        r->why = "out of memory";
        goto out;
    }
    r->pairs = p.np;
    if (p.np < VSYNC_MIN_PAIRS) {
        r->why = "too few frame intervals with edges inside the IMU recording (the search "
                 "window cut off at each end)";
        goto out;
    }
    if (p.vid_ss <= 0) {
        r->why = "the visual vertical never changes";
        goto out;
    }
    /* coarse: d = (j - nc/2) * step */
    for (j = 0; j < nc; j++) {
        rc[j] = prob_corr(&p, (double)(j - nc / 2) * VSYNC_COARSE_S);
        if (rc[j] > rc[best]) {
            best = j;
        }
        if (rc[j] > -2 && rc[j] < rmin) {
            rmin = rc[j];
        }
    }
    if (rc[best] <= -2) {
        r->why = "the IMU's roll rate never changes";
        goto out;
    }
    /* the main lobe: down from the peak to the first local minimum each side */
    for (lo = best; lo > 0 && rc[lo - 1] <= rc[lo]; lo--) {
    }
    for (hi = best; hi + 1 < nc && rc[hi + 1] <= rc[hi]; hi++) {
    }
    for (j = 0; j < nc; j++) {
        int peak = (j == 0 || rc[j - 1] <= rc[j]) && (j == nc - 1 || rc[j + 1] < rc[j]);
        if ((j < lo || j > hi) && peak && rc[j] > r->second) {
            r->second = rc[j];
        }
    }
    /* fine, around the coarse peak, then a parabola */
    dbest = (double)(best - nc / 2) * VSYNC_COARSE_S;
    if (nfine > (long)(sizeof rf / sizeof rf[0])) {
        nfine = sizeof rf / sizeof rf[0];
    }
    for (j = 0; j < nfine; j++) {
        double d = dbest + (double)(j - nfine / 2) * VSYNC_FINE_S;
        rf[j] = fabs(d) <= window_s + 1e-12 ? prob_corr(&p, d) : -3; /* not beyond the window */
        if (rf[j] > rf[fbest]) {
            fbest = j;
        }
    }
    r->offset_s = dbest + (double)(fbest - nfine / 2) * VSYNC_FINE_S;
    if (fbest > 0 && fbest < nfine - 1) {
        double den = rf[fbest - 1] - 2.0 * rf[fbest] + rf[fbest + 1];
        if (den < 0) {
            r->offset_s += 0.5 * (rf[fbest - 1] - rf[fbest + 1]) / den * VSYNC_FINE_S;
        }
    }
    r->peak = prob_corr(&p, r->offset_s);
    r->roll_rms_dps = roll_std(roll, frames->t[0], frames->t[frames->n - 1]);
    rcode = 0;
    r->lowest = rmin;
    if (rmin <= -VSYNC_MIN_PEAK && -rmin > r->peak) {
        r->why = "the visual vertical turns against the roll rate (a mirrored image, or a "
                 "camera not looking along the head's -z?)";
    } else if (r->roll_rms_dps < VSYNC_MIN_ROLL_DPS) {
        r->why = "too little roll to tell (roll rate RMS below 2 deg/s)";
    } else if (r->peak < VSYNC_MIN_PEAK) {
        /* before the peak's place: a peak this weak says nothing about
         * where the offset is (a WAD screen's noise put it at the window's
         * edge, docs/msisim.md "Video sync") */
        r->why = "too little roll to tell (the visual vertical does not follow the roll rate: "
                 "peak correlation below 0.5)";
    } else if (best == 0 || best == nc - 1) {
        r->why = "the peak is at the edge of the search window";
    } else if (r->second > VSYNC_MAX_SECOND * r->peak) {
        r->why = "ambiguous (another peak above 0.8 of the highest)";
    } else {
        r->confident = 1;
    }
out:
    if (rcode != 0) {
        r->offset_s = 0;
    }
    free(rc);
    prob_free(&p);
    return rcode;
}

int vsync_imu_pass(const char *acc, const char *gyro, const imu_csv_opts_t *io,
                   const imu_stream_opts_t *so, vsync_series_t *roll, int *epoch,
                   double *epoch_s, char *err, size_t errlen)
{
    imu_stream_t s;
    imu_stream_opts_t o = *so;
    imu_stream_sample_t x;
    int rc;
    long long ns;
    o.warn = NULL; /* the run warns */
    *epoch = 0;
    *epoch_s = 0;
    if (imu_stream_open(&s, acc, gyro, io, &o, err, errlen) != 0) {
        return -1;
    }
    while ((rc = imu_stream_next(&s, &x, err, errlen)) == 1) {
        if (vsync_series_add(roll, x.t, -x.w[2] * (180.0 / PI), 1) != 0) {
            snprintf(err, errlen, "out of memory for the IMU's roll rate");
            rc = -1;
            break;
        }
    }
    if (rc == 0 && imu_stream_t0_ns(&s, &ns)) {
        *epoch = 1;
        *epoch_s = (double)ns * 1e-9;
    }
    imu_stream_close(&s);
    return rc;
}

int vsync_video_pass(const char *path, int list, double t0, camsrc_clock_t clock,
                     double imu_t_first, int epoch, double epoch_s, int k, int border,
                     vsync_series_t *frames, char *err, size_t errlen)
{
    static vvp_t v; /* large (row buffers for VVP_MAX_W) */
    camsrc_t c;
    vvp_config_t cfg;
    uint8_t *row;
    int rc = -1;
    if (camsrc_open(&c, path, list, t0, clock, VVP_MAX_W, VVP_MAX_H, err, errlen) != 0) {
        return -1;
    }
    if (epoch) {
        camsrc_set_imu_epoch(&c, epoch_s);
    }
    vvp_config_default(&cfg, (uint16_t)c.width, (uint16_t)c.height);
    cfg.k = (uint8_t)k;
    cfg.border = (uint8_t)border;
    row = malloc((size_t)c.width);
    if (!row || vvp_init(&v, &cfg) != VVP_OK) {
        snprintf(err, errlen, "%s: %s", path, row ? "frame size out of the VVP's range"
                                                  : "out of memory");
        goto out;
    }
    for (;;) {
        double t;
        vvp_result_t res;
        int r, i;
        if ((r = camsrc_peek(&c, imu_t_first, &t, err, errlen)) <= 0 ||
            (r = camsrc_begin(&c, err, errlen)) <= 0) {
            rc = r;
            break;
        }
        vvp_frame_begin(&v);
        for (i = 0; i < c.height; i++) {
            if (camsrc_read_row(&c, row, err, errlen) != 0) {
                goto out;
            }
            vvp_row(&v, row);
        }
        if (vvp_frame_end(&v, &res) != VVP_OK ||
            vsync_series_add(frames, t, ldexp((double)res.theta_raw, -FX_DEG_FRAC),
                             !(res.flags & VVP_FLAG_NO_EDGES)) != 0) {
            snprintf(err, errlen, "%s: frame %ld: VVP sequence error or out of memory", path,
                     c.used);
            goto out;
        }
    }
out:
    free(row);
    camsrc_close(&c);
    return rc;
}
