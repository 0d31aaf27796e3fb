/*
 * The rider's props in the head camera's view; see scene_props.h and
 * docs/scene.md, "Props".
 */
#include "scene_props.h"

#include <math.h>
#include "dmath.h"
#include <string.h>

#include "scene_world.h"

#define PI_D SCENE_PI
#define TAB_W 302.6 /* mm, DPT-RP1 outline, landscape */
#define TAB_H 224.0
#define SCR_W 270.3 /* mm, its 13.3 in 4:3 screen */
#define SCR_H 202.7
#define SCR_DY 4.0  /* mm, the screen sits a little above the outline's centre */

void props_default(props_t *p)
{
    memset(p, 0, sizeof *p);
    p->dist = 380.0;
    p->drop = 50.0;
    p->follow = 0.0;
    p->hand_move = 1.0;
    p->seed = 1;
}

/* ---- geometry ---------------------------------------------------------- */

typedef struct {
    double m[9]; /* head <- torso: P_head = m P_torso (row-major) */
} rot_t;

/* R = Ry(yaw) Rx(pitch) Rz(roll) Rx(posture) is head -> torso
 * (head_attitude's order, vehicle heading aside, then head_apply_posture's
 * neck pitch); m = R^T */
static void make_rot(rot_t *r, double roll, double pitch, double yaw, double posture)
{
    double cr = dm_cos(roll), sr = dm_sin(roll), cp = dm_cos(pitch), sp = dm_sin(pitch);
    double cy = dm_cos(yaw), sy = dm_sin(yaw);
    double Rz[9] = {cr, -sr, 0, sr, cr, 0, 0, 0, 1};
    double Rx[9] = {1, 0, 0, 0, cp, -sp, 0, sp, cp};
    double Ry[9] = {cy, 0, sy, 0, 1, 0, -sy, 0, cy};
    double A[9], R[9];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            A[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                A[3 * i + j] += Ry[3 * i + k] * Rx[3 * k + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            R[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                R[3 * i + j] += A[3 * i + k] * Rz[3 * k + j];
        }
    if (posture != 0.0) { /* R = R Rx(posture); posture 0 leaves R as it was */
        double c = dm_cos(posture), s = dm_sin(posture), P[9];
        for (i = 0; i < 3; i++) {
            P[3 * i] = R[3 * i];
            P[3 * i + 1] = R[3 * i + 1] * c + R[3 * i + 2] * s;
            P[3 * i + 2] = -R[3 * i + 1] * s + R[3 * i + 2] * c;
        }
        memcpy(R, P, sizeof P);
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            r->m[3 * i + j] = R[3 * j + i];
}

static void rot_apply(const rot_t *r, const double p[3], double q[3])
{
    int i;
    for (i = 0; i < 3; i++)
        q[i] = r->m[3 * i] * p[0] + r->m[3 * i + 1] * p[1] + r->m[3 * i + 2] * p[2];
}

/* project torso-frame points to image coordinates: 0, or -1 when one is
 * not well in front of the camera */
static int project(const rot_t *r, double f, const double (*pt)[3], int n, double *x, double *y)
{
    int i;
    for (i = 0; i < n; i++) {
        double q[3], nrm;
        rot_apply(r, pt[i], q);
        nrm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        if (!(-q[2] > 0.05 * nrm))
            return -1;
        x[i] = f * q[0] / -q[2];
        y[i] = f * q[1] / -q[2];
    }
    return 0;
}

/* ---- clipping (areas of the shares) ------------------------------------ */

static int clip_half(const double *x, const double *y, int n, int axis, double lim, int keep_le,
                     double *ox, double *oy)
{
    int i, m = 0;
    for (i = 0; i < n; i++) {
        int j = (i + 1) % n;
        double a = axis ? y[i] : x[i], b = axis ? y[j] : x[j];
        int ina = keep_le ? a <= lim : a >= lim, inb = keep_le ? b <= lim : b >= lim;
        if (ina) {
            ox[m] = x[i];
            oy[m] = y[i];
            m++;
        }
        if (ina != inb) {
            double t = (lim - a) / (b - a);
            ox[m] = x[i] + t * (x[j] - x[i]);
            oy[m] = y[i] + t * (y[j] - y[i]);
            m++;
        }
    }
    return m;
}

double props_clip_area(const double *x, const double *y, int n, double x0, double x1,
                       double y0, double y1)
{
    double ax[4 * SCENE_POLY_MAX + 8], ay[4 * SCENE_POLY_MAX + 8];
    double bx[4 * SCENE_POLY_MAX + 8], by[4 * SCENE_POLY_MAX + 8], s = 0.0;
    int m, i;
    if (n < 3 || n > SCENE_POLY_MAX)
        return 0.0;
    m = clip_half(x, y, n, 0, x0, 0, ax, ay);
    m = clip_half(ax, ay, m, 0, x1, 1, bx, by);
    m = clip_half(bx, by, m, 1, y0, 0, ax, ay);
    m = clip_half(ax, ay, m, 1, y1, 1, bx, by);
    for (i = 0; i < m; i++) {
        int j = (i + 1) % m;
        s += bx[i] * by[j] - bx[j] * by[i];
    }
    return 0.5 * fabs(s);
}

/* ---- the hands (tablet-plane mm, origin at the tablet's centre) --------- */

/* an ellipse of radii (a, b) about (cx, cy) turned by ang, 10 vertices */
static void ellipse(double cx, double cy, double a, double b, double ang, double *x, double *y)
{
    int i;
    for (i = 0; i < 10; i++) {
        double t = 2.0 * PI_D * i / 10.0, u = a * dm_cos(t), v = b * dm_sin(t);
        x[i] = cx + u * dm_cos(ang) - v * dm_sin(ang);
        y[i] = cy + u * dm_sin(ang) + v * dm_cos(ang);
    }
}

/* sw_limb_quad's quad into x[4], y[4] (every limb here has a length) */
static void limb(double ax, double ay, double bx, double by, double wa, double wb, double *x,
                 double *y)
{
    double q[8];
    int i;
    sw_limb_quad(ax, ay, bx, by, wa, wb, q);
    for (i = 0; i < 4; i++) {
        x[i] = q[2 * i];
        y[i] = q[2 * i + 1];
    }
}

typedef struct {
    int n;
    double x[SCENE_POLY_MAX], y[SCENE_POLY_MAX];
    double luma;
} hpoly_t;

/* the hand polygons (back to front) for the stylus tip at (tx, ty) mm,
 * sizes times s: their count (at most 7) */
static int hand_polys(const props_ride_t *pr, double tx, double ty, double s, hpoly_t *h)
{
    int n = 0;
    /* the holding hand at the left edge: palm and wrist outside, thumb over it */
    ellipse(-TAB_W / 2 - 38.0 * s, -30.0, 42.0 * s, 58.0 * s, 0.3, h[n].x, h[n].y);
    h[n].n = 10;
    h[n++].luma = pr->luma_skin * 0.92;
    limb(-TAB_W / 2 - 40.0 * s, -70.0, -TAB_W / 2 - 90.0 * s, -330.0, 60.0 * s, 75.0 * s,
         h[n].x, h[n].y);
    h[n].n = 4;
    h[n++].luma = pr->luma_sleeve;
    limb(-TAB_W / 2 - 12.0 * s, -45.0, -TAB_W / 2 + 38.0 * s, -10.0, 24.0 * s, 20.0 * s,
         h[n].x, h[n].y);
    h[n].n = 4;
    h[n++].luma = pr->luma_skin;
    /* the writing hand: forearm, palm, fingers, then the stylus over them */
    limb(tx + 75.0 * s, ty - 95.0 * s, tx + 175.0 * s, ty - 330.0 * s, 66.0 * s, 84.0 * s,
         h[n].x, h[n].y);
    h[n].n = 4;
    h[n++].luma = pr->luma_sleeve;
    ellipse(tx + 55.0 * s, ty - 68.0 * s, 40.0 * s, 52.0 * s, 0.6, h[n].x, h[n].y);
    h[n].n = 10;
    h[n++].luma = pr->luma_skin;
    limb(tx + 10.0 * s, ty - 12.0 * s, tx + 48.0 * s, ty - 55.0 * s, 20.0 * s, 30.0 * s,
         h[n].x, h[n].y);
    h[n].n = 4;
    h[n++].luma = pr->luma_skin * 0.95;
    limb(tx, ty, tx + 72.0 * s, ty - 98.0 * s, 6.0 * s, 10.0 * s, h[n].x, h[n].y);
    h[n].n = 4;
    h[n++].luma = 30.0;
    return n;
}

static int inside(const hpoly_t *h, double x, double y)
{
    int i, j, in = 0;
    for (i = 0, j = h->n - 1; i < h->n; j = i++)
        if ((h->y[i] > y) != (h->y[j] > y) &&
            x < h->x[j] + (y - h->y[j]) * (h->x[i] - h->x[j]) / (h->y[i] - h->y[j]))
            in = !in;
    return in;
}

/* the share of the tablet's face inside the union of the hand polygons
 * (the hands overlap one another), on a grid of 320 x 237 cell centres */
#define HS_NX 320
#define HS_NY 237
static double hands_share(const props_ride_t *pr, double s)
{
    hpoly_t h[8];
    int n = hand_polys(pr, 0.0, 0.0, s, h), i, j, k;
    double bx0[8], bx1[8], by0[8], by1[8];
    long cnt = 0;
    for (k = 0; k < n; k++) {
        bx0[k] = by0[k] = 1e300;
        bx1[k] = by1[k] = -1e300;
        for (i = 0; i < h[k].n; i++) {
            bx0[k] = fmin(bx0[k], h[k].x[i]);
            bx1[k] = fmax(bx1[k], h[k].x[i]);
            by0[k] = fmin(by0[k], h[k].y[i]);
            by1[k] = fmax(by1[k], h[k].y[i]);
        }
    }
    for (j = 0; j < HS_NY; j++) {
        double y = -TAB_H / 2 + TAB_H * (j + 0.5) / HS_NY;
        for (i = 0; i < HS_NX; i++) {
            double x = -TAB_W / 2 + TAB_W * (i + 0.5) / HS_NX;
            for (k = 0; k < n; k++)
                if (x >= bx0[k] && x <= bx1[k] && y >= by0[k] && y <= by1[k] &&
                    inside(&h[k], x, y)) {
                    cnt++;
                    break;
                }
        }
    }
    return (double)cnt / ((double)HS_NX * HS_NY);
}

/* ---- the lap (neutral-image pixels, lifted onto a plane 1 unit ahead) --- */

/* the lap polygons for prop height hgt px: count (4) */
static int lap_polys(const props_ride_t *pr, double hgt, hpoly_t *h)
{
    double W = pr->W, H = pr->H, b = -0.5 * H - 0.25 * H; /* bottom, well below the frame */
    int n = 0, side, i;
    for (side = -1; side <= 1; side += 2) { /* knees: a half ellipse on a base */
        double cx = side * 0.11 * W, cy = -0.5 * H + 0.35 * hgt, a = 0.105 * W, r = 0.65 * hgt;
        h[n].x[0] = cx - a;
        h[n].y[0] = b;
        h[n].x[1] = cx + a;
        h[n].y[1] = b;
        for (i = 0; i < 9; i++) {
            double t = PI_D * i / 8.0;
            h[n].x[2 + i] = cx + a * dm_cos(t);
            h[n].y[2 + i] = cy + r * dm_sin(t);
        }
        h[n].n = 11;
        h[n++].luma = pr->luma_knee;
    }
    for (side = -1; side <= 1; side += 2) { /* arm rests, converging on the view */
        double e = side * (0.5 * W + 0.25 * H);
        h[n].x[0] = e;
        h[n].y[0] = b;
        h[n].x[1] = side * 0.30 * W;
        h[n].y[1] = b;
        h[n].x[2] = side * 0.36 * W;
        h[n].y[2] = -0.5 * H + 0.75 * hgt;
        h[n].x[3] = e;
        h[n].y[3] = -0.5 * H + hgt;
        h[n].n = 4;
        h[n++].luma = pr->luma_rest;
    }
    return n;
}

static double lap_share(const props_ride_t *pr, double hgt)
{
    hpoly_t h[4];
    int n = lap_polys(pr, hgt, h), i;
    double a = 0.0;
    for (i = 0; i < n; i++)
        a += props_clip_area(h[i].x, h[i].y, h[i].n, -0.5 * pr->W, 0.5 * pr->W, -0.5 * pr->H,
                             0.5 * pr->H);
    return a / ((double)pr->W * pr->H);
}

/* the s with share(s) = target, share increasing in s (bisection) */
static double solve(double (*share)(const props_ride_t *, double), const props_ride_t *pr,
                    double lo, double hi, double target)
{
    int it;
    for (it = 0; it < 40; it++) {
        double m = 0.5 * (lo + hi);
        if (share(pr, m) < target)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

int props_init(props_ride_t *pr, const props_t *p, int W, int H)
{
    sw_rng_t r;
    int i;
    if (!p || !pr || W < 1 || H < 1 || !(p->f > 0.0) || !isfinite(p->f) ||
        !(p->dist >= 100.0 && p->dist <= 2000.0) || !(p->drop >= -60.0 && p->drop <= 80.0) ||
        !(p->follow >= 0.0 && p->follow <= 1.0) || !isfinite(p->pitch0) ||
        !(p->hands >= 0.0 && p->hands <= 0.6) || !(p->hand_move >= 0.0 && p->hand_move <= 1.0) ||
        !(p->lap >= 0.0 && p->lap <= 0.5))
        return -1;
    memset(pr, 0, sizeof *pr);
    pr->p = *p;
    pr->W = W;
    pr->H = H;
    sw_rng_seed2(&r, p->seed, 0x50524F50ULL, 0);
    pr->luma_knee = 45.0 + 70.0 * sw_rng_u(&r);
    pr->luma_rest = 25.0 + 20.0 * sw_rng_u(&r);
    pr->luma_skin = 125.0 + 45.0 * sw_rng_u(&r);
    pr->luma_sleeve = sw_rng_u(&r) < 0.6 ? 35.0 + 60.0 * sw_rng_u(&r) : 170.0 + 60.0 * sw_rng_u(&r);
    pr->luma_body = 60.0 + 25.0 * sw_rng_u(&r);
    for (i = 0; i < 4; i++)
        pr->ph[i] = 2.0 * PI_D * sw_rng_u(&r);
    pr->hand_scale = p->hands > 0.0 ? solve(hands_share, pr, 0.0, 6.0, p->hands) : 0.0;
    pr->lap_h = p->lap > 0.0 ? solve(lap_share, pr, 0.0, 2.0 * H, p->lap) : 0.0;
    return 0;
}

/* ---- a frame ----------------------------------------------------------- */

static int emit(scene_poly_t *o, const rot_t *r, double f, const double *tx, const double *ty,
                int n, const double c[3], const double ex[3], const double ey[3], double luma)
{
    double pt[SCENE_POLY_MAX][3];
    int i, k;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++)
            pt[i][k] = c[k] + tx[i] * ex[k] + ty[i] * ey[k];
    memset(o, 0, sizeof *o);
    if (project(r, f, (const double(*)[3])pt, n, o->x, o->y))
        return 0;
    o->n = n;
    o->luma = luma;
    return 1;
}

int props_frame(const props_ride_t *pr, double t, double roll, double pitch, double yaw,
                scene_poly_t *out)
{
    return props_frame_posture(pr, t, roll, pitch, yaw, 0.0, out);
}

int props_frame_posture(const props_ride_t *pr, double t, double roll, double pitch, double yaw,
                        double posture, scene_poly_t *out)
{
    const props_t *p = &pr->p;
    rot_t r;
    int n = 0;
    if (p->lap > 0.0 && !p->tablet) {
        hpoly_t h[4];
        double c[3] = {0.0, 0.0, -1.0}, ex[3] = {1.0 / p->f, 0.0, 0.0}, ey[3] = {0.0, 1.0 / p->f, 0.0};
        int m = lap_polys(pr, pr->lap_h, h), i;
        make_rot(&r, roll, pitch, yaw, posture);
        for (i = 0; i < m; i++)
            n += emit(&out[n], &r, p->f, h[i].x, h[i].y, h[i].n, c, ex, ey, h[i].luma);
    }
    if (p->tablet) {
        double k = 1.0 - p->follow, dr = p->drop * PI_D / 180.0;
        double c[3] = {0.0, -p->dist * dm_sin(dr), -p->dist * dm_cos(dr)};
        double ex[3] = {1.0, 0.0, 0.0}, ey[3] = {0.0, dm_cos(dr), -dm_sin(dr)};
        double x[4], y[4];
        int i;
        make_rot(&r, k * roll, p->pitch0 + k * (pitch - p->pitch0), k * yaw, posture);
        for (i = 0; i < 4; i++) {
            x[i] = (i == 1 || i == 2) ? TAB_W / 2 : -TAB_W / 2;
            y[i] = i >= 2 ? TAB_H / 2 : -TAB_H / 2;
        }
        n += emit(&out[n], &r, p->f, x, y, 4, c, ex, ey, pr->luma_body);
        for (i = 0; i < 4; i++) {
            x[i] = (i == 1 || i == 2) ? SCR_W / 2 : -SCR_W / 2;
            y[i] = (i >= 2 ? SCR_H / 2 : -SCR_H / 2) + SCR_DY;
        }
        if (emit(&out[n], &r, p->f, x, y, 4, c, ex, ey, SCENE_PROPS_PAGE_L)) {
            /* text layer: the screen's unit square through the projection */
            double A[3], B[3], D[3], o3[3], a3[3], b3[3];
            scene_poly_t *q = &out[++n];
            int j;
            for (j = 0; j < 3; j++) {
                o3[j] = c[j] - SCR_W / 2 * ex[j] + (SCR_DY - SCR_H / 2) * ey[j];
                a3[j] = SCR_W * ex[j];
                b3[j] = SCR_H * ey[j];
            }
            rot_apply(&r, a3, A);
            rot_apply(&r, b3, B);
            rot_apply(&r, o3, D);
            memset(q, 0, sizeof *q);
            q->n = 0;
            q->luma = SCENE_PROPS_PAGE_L;
            q->seed = p->seed;
            q->h[0] = p->f * A[0];
            q->h[1] = p->f * B[0];
            q->h[2] = p->f * D[0];
            q->h[3] = p->f * A[1];
            q->h[4] = p->f * B[1];
            q->h[5] = p->f * D[1];
            q->h[6] = -A[2];
            q->h[7] = -B[2];
            q->h[8] = -D[2];
            n++;
        }
        if (p->hands > 0.0) {
            hpoly_t h[8];
            double mv = p->hand_move, tx, ty;
            int m;
            /* the tip sweeps along the lines (5.3 s a line) and down the page (61 s) */
            tx = mv * (100.0 * dm_sin(2.0 * PI_D * t / 5.3 + pr->ph[0]) +
                       12.0 * dm_sin(2.0 * PI_D * t / 1.7 + pr->ph[1]));
            ty = mv * (75.0 * dm_sin(2.0 * PI_D * t / 61.0 + pr->ph[2]) +
                       6.0 * dm_sin(2.0 * PI_D * t / 2.9 + pr->ph[3]));
            m = hand_polys(pr, tx, ty, pr->hand_scale, h);
            for (i = 0; i < m; i++)
                n += emit(&out[n], &r, p->f, h[i].x, h[i].y, h[i].n, c, ex, ey, h[i].luma);
        }
    }
    return n;
}
