/*
 * Synthetic head-camera scenes; see scene.h for the geometry and contents.
 *
 * Implementation: the world is a list of shapes (axis-aligned rectangles and
 * oriented bars) with a luma each, built for the X range the image can see.
 * Shapes are bucketed along world X (BUCKET_W wide buckets, front-most shape
 * first in each bucket), so a sample costs one bucket look-up and a few
 * point-in-shape tests. The tablet is a row of pages whose word strokes are
 * kept per text line, sorted by X, and found by binary search.
 */
#include "scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SS 4                 /* supersampling per axis */
#define PI_D 3.14159265358979323846

/* ---- random numbers ---------------------------------------------------- */

static uint64_t mix64(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

typedef struct {
    uint64_t s;
} rng_t;

static uint64_t rng_next(rng_t *r)
{
    r->s += 0x9E3779B97F4A7C15ULL;
    return mix64(r->s);
}

/* uniform in [0, 1) */
static double rng_u(rng_t *r)
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

static double rng_range(rng_t *r, double a, double b)
{
    return a + (b - a) * rng_u(r);
}

static void rng_seed2(rng_t *r, uint64_t seed, uint64_t stream, int64_t k)
{
    r->s = mix64(seed ^ mix64(stream ^ mix64((uint64_t)k)));
}

static uint64_t dbl_bits(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

/* ---- value noise (texture) --------------------------------------------- */

static double lattice(uint64_t seed, int64_t ix, int64_t iy)
{
    uint64_t h = mix64(seed ^ ((uint64_t)ix * 0xD6E8FEB86659FD93ULL) ^
                       ((uint64_t)iy * 0xA0761D6478BD642FULL));
    return (double)(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/* smooth noise in [-1, 1], one lattice cell per unit */
static double vnoise(uint64_t seed, double x, double y)
{
    double fx = floor(x), fy = floor(y);
    double tx = x - fx, ty = y - fy;
    int64_t ix = (int64_t)fx, iy = (int64_t)fy;
    double a = lattice(seed, ix, iy), b = lattice(seed, ix + 1, iy);
    double c = lattice(seed, ix, iy + 1), d = lattice(seed, ix + 1, iy + 1);
    tx = tx * tx * (3.0 - 2.0 * tx);
    ty = ty * ty * (3.0 - 2.0 * ty);
    return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/* ---- shapes ------------------------------------------------------------ */

enum { SH_RECT, SH_BAR };

typedef struct {
    int type;
    int layer;                    /* larger = in front */
    double x0, x1, y0, y1;        /* the rectangle, or the bar's bounding box */
    double cx, cy, ux, uy, hl, hw; /* bar: centre, unit direction, half length, half width */
    double luma;
} shape_t;

typedef struct {
    shape_t *v;
    int n, cap;
} shapes_t;

#define LAYER_MAX 4

static int push_shape(shapes_t *s, const shape_t *sh)
{
    if (s->n == s->cap) {
        int nc = s->cap ? 2 * s->cap : 256;
        shape_t *nv = realloc(s->v, (size_t)nc * sizeof *nv);
        if (!nv)
            return -1;
        s->v = nv;
        s->cap = nc;
    }
    s->v[s->n++] = *sh;
    return 0;
}

static int add_rect(shapes_t *s, int layer, double x0, double x1, double y0,
                    double y1, double luma)
{
    shape_t sh;
    memset(&sh, 0, sizeof sh);
    sh.type = SH_RECT;
    sh.layer = layer;
    sh.x0 = x0;
    sh.x1 = x1;
    sh.y0 = y0;
    sh.y1 = y1;
    sh.luma = luma;
    return push_shape(s, &sh);
}

/* a bar of length len, width wid, centred at (cx, cy), at angle ang_deg */
static int add_bar(shapes_t *s, int layer, double cx, double cy, double len,
                   double wid, double ang_deg, double luma)
{
    shape_t sh;
    double a = ang_deg * PI_D / 180.0, ex, ey;
    memset(&sh, 0, sizeof sh);
    sh.type = SH_BAR;
    sh.layer = layer;
    sh.cx = cx;
    sh.cy = cy;
    sh.ux = cos(a);
    sh.uy = sin(a);
    sh.hl = 0.5 * len;
    sh.hw = 0.5 * wid;
    ex = fabs(sh.ux) * sh.hl + fabs(sh.uy) * sh.hw;
    ey = fabs(sh.uy) * sh.hl + fabs(sh.ux) * sh.hw;
    sh.x0 = cx - ex;
    sh.x1 = cx + ex;
    sh.y0 = cy - ey;
    sh.y1 = cy + ey;
    sh.luma = luma;
    return push_shape(s, &sh);
}

/* ---- room -------------------------------------------------------------- */

#define BAY_W 1.8
#define FLOOR_Y (-1.2)
#define TALL 1e6                  /* "up to the ceiling": beyond any view */
#define WALL_L 165.0
#define FLOOR_L 100.0
#define BUCKET_W 0.25

/* a frame of bars of width fw around [x0, x1] x [y0, y1] (outer edge) */
static int add_frame(shapes_t *s, int layer, double x0, double x1, double y0,
                     double y1, double fw, double luma, int bottom)
{
    int e = 0;
    e |= add_rect(s, layer, x0, x0 + fw, y0, y1, luma);
    e |= add_rect(s, layer, x1 - fw, x1, y0, y1, luma);
    e |= add_rect(s, layer, x0, x1, y1 - fw, y1, luma);
    if (bottom)
        e |= add_rect(s, layer, x0, x1, y0, y0 + fw, luma);
    return e;
}

static int build_bay(shapes_t *s, uint64_t seed, int64_t k, double clutter)
{
    rng_t r;
    double bx = BAY_W * (double)k, cw, c0, c1, lum, f0, f1, w, x0;
    int e = 0, kind, n, i;

    rng_seed2(&r, seed, 0x524F4F4DULL, k);
    /* column: full height, dark (mostly) or light, with a shaded side */
    cw = rng_range(&r, 0.24, 0.42);
    c0 = bx + rng_range(&r, 0.0, 0.22);
    c1 = c0 + cw;
    lum = rng_u(&r) < 0.75 ? rng_range(&r, 45.0, 75.0) : rng_range(&r, 225.0, 240.0);
    {
        double sw = cw * rng_range(&r, 0.28, 0.45);
        if (rng_u(&r) < 0.5) {
            e |= add_rect(s, 3, c0, c0 + sw, FLOOR_Y, TALL, lum * 0.72);
            e |= add_rect(s, 3, c0 + sw, c1, FLOOR_Y, TALL, lum);
        } else {
            e |= add_rect(s, 3, c0, c1 - sw, FLOOR_Y, TALL, lum);
            e |= add_rect(s, 3, c1 - sw, c1, FLOOR_Y, TALL, lum * 0.72);
        }
    }
    /* free wall between this column and the next bay */
    f0 = c1 + 0.12;
    f1 = bx + BAY_W - 0.08;
    kind = (int)(rng_u(&r) * 4.0); /* 0 door, 1 window, 2 whiteboard, 3 two narrow windows */
    if (kind == 0) {
        w = rng_range(&r, 0.85, 1.0);
        x0 = f0 + rng_range(&r, 0.0, f1 - f0 - w);
        e |= add_frame(s, 2, x0, x0 + w, FLOOR_Y, FLOOR_Y + 2.15, 0.07,
                       rng_range(&r, 40.0, 70.0), 0);
        e |= add_rect(s, 1, x0, x0 + w, FLOOR_Y, FLOOR_Y + 2.15,
                      rng_range(&r, 105.0, 135.0));
        /* door handle */
        e |= add_rect(s, 2, x0 + w - 0.16, x0 + w - 0.12, FLOOR_Y + 0.95,
                      FLOOR_Y + 1.1, 215.0);
    } else if (kind == 1 || kind == 3) {
        int nw = kind == 1 ? 1 : 2, j;
        double gap = 0.15, top = rng_range(&r, 1.15, 1.45), bot = rng_range(&r, -0.45, -0.2);
        double frame = rng_range(&r, 45.0, 75.0), pane = rng_range(&r, 205.0, 240.0);
        w = (f1 - f0 - (nw - 1) * gap) / nw;
        for (j = 0; j < nw; j++) {
            double a = f0 + j * (w + gap), m = a + 0.5 * w;
            e |= add_frame(s, 2, a, a + w, bot, top, 0.07, frame, 1);
            e |= add_rect(s, 2, m - 0.03, m + 0.03, bot, top, frame); /* mullion */
            e |= add_rect(s, 2, a, a + w, top - 0.45, top - 0.4, frame); /* transom */
            e |= add_rect(s, 1, a, a + w, bot, top, pane);
        }
    } else {
        double top = rng_range(&r, 0.8, 1.0), bot = rng_range(&r, -0.35, -0.2);
        w = rng_range(&r, 0.9, f1 - f0);
        x0 = f0 + rng_range(&r, 0.0, f1 - f0 - w);
        e |= add_frame(s, 2, x0, x0 + w, bot, top, 0.03, 140.0, 1);
        e |= add_rect(s, 1, x0, x0 + w, bot, top, 238.0);
        /* marker tray */
        e |= add_rect(s, 2, x0 + 0.1 * w, x0 + 0.9 * w, bot - 0.03, bot, 120.0);
    }

    /* clutter: weaker contrast, shorter */
    n = (int)floor(clutter * 3.0 + rng_u(&r) * clutter * 1.5 + 1e-9);
    for (i = 0; i < n; i++) {
        double t = rng_u(&r), lx = bx + rng_range(&r, 0.0, BAY_W);
        double d = rng_u(&r) < 0.5 ? -1.0 : 1.0;
        if (t < 0.3) { /* table: top, legs, maybe a box on it */
            double tw = rng_range(&r, 0.8, 1.6), ty = FLOOR_Y + rng_range(&r, 0.7, 0.78);
            double tl = WALL_L + d * rng_range(&r, 25.0, 40.0);
            e |= add_rect(s, 4, lx, lx + tw, ty - 0.04, ty, tl);
            e |= add_rect(s, 4, lx + 0.05, lx + 0.09, FLOOR_Y, ty, tl);
            e |= add_rect(s, 4, lx + tw - 0.09, lx + tw - 0.05, FLOOR_Y, ty, tl);
            if (rng_u(&r) < 0.5) {
                double bw = rng_range(&r, 0.15, 0.4);
                e |= add_rect(s, 4, lx + 0.2, lx + 0.2 + bw, ty,
                              ty + rng_range(&r, 0.08, 0.25),
                              WALL_L - d * rng_range(&r, 20.0, 35.0));
            }
        } else if (t < 0.6) { /* wall shelf */
            double sw = rng_range(&r, 0.5, 1.1), sy = rng_range(&r, -0.4, 1.3);
            e |= add_rect(s, 2, lx, lx + sw, sy, sy + 0.03,
                          WALL_L + d * rng_range(&r, 25.0, 40.0));
        } else if (t < 0.85) { /* diagonal rail / leaning board */
            double ang = rng_range(&r, 20.0, 70.0) * (rng_u(&r) < 0.5 ? 1.0 : -1.0);
            double len = rng_range(&r, 0.5, 1.1);
            e |= add_bar(s, 4, lx, rng_range(&r, -0.9, 1.0), len,
                         rng_range(&r, 0.03, 0.06), ang,
                         WALL_L + d * rng_range(&r, 25.0, 40.0));
        } else { /* low cabinet / box on the floor */
            double bw = rng_range(&r, 0.3, 0.7), bh = rng_range(&r, 0.2, 0.5);
            e |= add_rect(s, 4, lx, lx + bw, FLOOR_Y, FLOOR_Y + bh,
                          WALL_L + d * rng_range(&r, 20.0, 35.0));
        }
    }
    return e ? -1 : 0;
}

typedef struct {
    shapes_t sh;
    double bx0, inv_bw;
    int nb;
    int *start;                   /* nb + 1 offsets into idx */
    int *idx;
} room_t;

static void room_free(room_t *rm)
{
    free(rm->sh.v);
    free(rm->start);
    free(rm->idx);
}

static int room_build(room_t *rm, uint64_t seed, double clutter, double xmin,
                      double xmax)
{
    int64_t k, kmin = (int64_t)floor(xmin / BAY_W) - 2;
    int64_t kmax = (int64_t)floor(xmax / BAY_W) + 2;
    int i, b, total, layer;
    int *fill;

    memset(rm, 0, sizeof *rm);
    for (k = kmin; k <= kmax; k++)
        if (build_bay(&rm->sh, seed, k, clutter) != 0)
            return -1;
    rm->bx0 = BAY_W * (double)kmin;
    rm->inv_bw = 1.0 / BUCKET_W;
    rm->nb = (int)ceil(BAY_W * (double)(kmax - kmin + 1) / BUCKET_W);
    rm->start = calloc((size_t)rm->nb + 1, sizeof *rm->start);
    fill = calloc((size_t)rm->nb + 1, sizeof *fill);
    if (!rm->start || !fill) {
        free(fill);
        return -1;
    }
    /* count, then fill front layers first */
    for (i = 0; i < rm->sh.n; i++) {
        int b0 = (int)floor((rm->sh.v[i].x0 - rm->bx0) * rm->inv_bw);
        int b1 = (int)floor((rm->sh.v[i].x1 - rm->bx0) * rm->inv_bw);
        if (b0 < 0)
            b0 = 0;
        if (b1 > rm->nb - 1)
            b1 = rm->nb - 1;
        for (b = b0; b <= b1; b++)
            rm->start[b + 1]++;
    }
    for (b = 0; b < rm->nb; b++)
        rm->start[b + 1] += rm->start[b];
    total = rm->start[rm->nb];
    rm->idx = malloc((size_t)(total > 0 ? total : 1) * sizeof *rm->idx);
    if (!rm->idx) {
        free(fill);
        return -1;
    }
    for (layer = LAYER_MAX; layer >= 0; layer--) {
        for (i = 0; i < rm->sh.n; i++) {
            int b0, b1;
            if (rm->sh.v[i].layer != layer)
                continue;
            b0 = (int)floor((rm->sh.v[i].x0 - rm->bx0) * rm->inv_bw);
            b1 = (int)floor((rm->sh.v[i].x1 - rm->bx0) * rm->inv_bw);
            if (b0 < 0)
                b0 = 0;
            if (b1 > rm->nb - 1)
                b1 = rm->nb - 1;
            for (b = b0; b <= b1; b++)
                rm->idx[rm->start[b] + fill[b]++] = i;
        }
    }
    free(fill);
    return 0;
}

static double room_sample(const room_t *rm, double x, double y)
{
    int b = (int)floor((x - rm->bx0) * rm->inv_bw), j;
    if (b >= 0 && b < rm->nb) {
        for (j = rm->start[b]; j < rm->start[b + 1]; j++) {
            const shape_t *s = &rm->sh.v[rm->idx[j]];
            if (x < s->x0 || x >= s->x1 || y < s->y0 || y >= s->y1)
                continue;
            if (s->type == SH_BAR) {
                double dx = x - s->cx, dy = y - s->cy;
                if (fabs(dx * s->ux + dy * s->uy) > s->hl ||
                    fabs(dy * s->ux - dx * s->uy) > s->hw)
                    continue;
            }
            return s->luma;
        }
    }
    return y < FLOOR_Y ? FLOOR_L : WALL_L;
}

/* per-pixel texture at world point (x, y): plaster grain, floor grain,
 * smooth lighting */
static double room_texture(uint64_t tseed, double x, double y)
{
    double t = 4.0 * vnoise(tseed, x * 16.0, y * 16.0) +
               8.0 * vnoise(tseed ^ 0x1111ULL, x * 1.5, y * 1.5);
    if (y < FLOOR_Y)
        t += 5.0 * vnoise(tseed ^ 0x2222ULL, x * 25.0, y * 8.0);
    return t;
}

/* ---- tablet ------------------------------------------------------------ */

#define PAGE_GAP 0.12
#define LINE_SP (1.0 / 18.0)
#define STROKE_H (0.42 * LINE_SP)
#define PAGE_L 226.0
#define DESK_L 48.0

typedef struct {
    double hw, hh, period, top, margin;
    int q0, nq, nl;               /* pages q0 .. q0 + nq - 1, lines per page */
    int *lstart;                  /* (nq * nl + 1) offsets into w */
    float *w;                     /* word strokes: x0, x1, luma triples (page-local x) */
} tablet_t;

static void tablet_free(tablet_t *tb)
{
    free(tb->lstart);
    free(tb->w);
}

static int tablet_build(tablet_t *tb, uint64_t seed, double half_diag,
                        double xmin, double xmax)
{
    int q, j, nw = 0, cap = 4096;

    memset(tb, 0, sizeof *tb);
    /* pages fill most of the view at any roll */
    tb->hw = 0.85 * half_diag;
    tb->hh = 0.85 * half_diag;
    if (tb->hh < 0.62)
        tb->hh = 0.62;
    if (tb->hw < 0.62)
        tb->hw = 0.62;
    tb->period = 2.0 * tb->hw + PAGE_GAP;
    tb->margin = 0.06;
    tb->top = tb->hh - tb->margin;
    tb->nl = (int)floor((2.0 * (tb->hh - tb->margin)) / LINE_SP);
    if (tb->nl < 1)
        tb->nl = 1;
    tb->q0 = (int)floor((xmin + 0.5 * tb->period) / tb->period) - 1;
    tb->nq = (int)floor((xmax + 0.5 * tb->period) / tb->period) + 1 - tb->q0 + 1;
    tb->lstart = malloc(((size_t)tb->nq * (size_t)tb->nl + 1) * sizeof *tb->lstart);
    tb->w = malloc((size_t)cap * 3 * sizeof *tb->w);
    if (!tb->lstart || !tb->w)
        return -1;
    for (q = 0; q < tb->nq; q++) {
        rng_t r;
        int para_left = 0;
        rng_seed2(&r, seed, 0x5441424CULL, (int64_t)(tb->q0 + q));
        for (j = 0; j < tb->nl; j++) {
            double x = -tb->hw + tb->margin, xend = tb->hw - tb->margin;
            tb->lstart[q * tb->nl + j] = nw;
            if (para_left == 0) { /* paragraph break: blank line, indent */
                para_left = 3 + (int)(rng_u(&r) * 7.0);
                continue;
            }
            if (--para_left == 0) /* last line of a paragraph is short */
                xend = x + (xend - x) * rng_range(&r, 0.2, 0.8);
            if (para_left > 0 && j > 0 && tb->lstart[q * tb->nl + j - 1] == nw)
                x += 0.08; /* indent after a blank line */
            while (1) {
                double len = rng_range(&r, 0.012, 0.11);
                if (x + len > xend)
                    break;
                if (nw == cap) {
                    float *nv = realloc(tb->w, (size_t)cap * 2 * 3 * sizeof *nv);
                    if (!nv)
                        return -1;
                    tb->w = nv;
                    cap *= 2;
                }
                tb->w[3 * nw] = (float)x;
                tb->w[3 * nw + 1] = (float)(x + len);
                tb->w[3 * nw + 2] = (float)rng_range(&r, 25.0, 70.0);
                nw++;
                x += len + rng_range(&r, 0.015, 0.025);
            }
        }
    }
    tb->lstart[tb->nq * tb->nl] = nw;
    return 0;
}

static double tablet_sample(const tablet_t *tb, double x, double y)
{
    double qf = floor((x + 0.5 * tb->period) / tb->period);
    double lx = x - qf * tb->period, d, dy;
    int q = (int)qf - tb->q0, j, lo, hi;
    if (fabs(lx) > tb->hw || fabs(y) > tb->hh || q < 0 || q >= tb->nq)
        return DESK_L;
    d = (tb->top - y) / LINE_SP;
    if (d < 0.0 || d >= (double)tb->nl)
        return PAGE_L;
    j = (int)d;
    dy = (d - (double)j - 0.5) * LINE_SP;
    if (fabs(dy) > 0.5 * STROKE_H)
        return PAGE_L;
    /* last word with x0 <= lx */
    lo = tb->lstart[q * tb->nl + j];
    hi = tb->lstart[q * tb->nl + j + 1];
    while (hi - lo > 1) {
        int m = (lo + hi) / 2;
        if ((double)tb->w[3 * m] <= lx)
            lo = m;
        else
            hi = m;
    }
    if (lo < tb->lstart[q * tb->nl + j + 1] && (double)tb->w[3 * lo] <= lx &&
        lx < (double)tb->w[3 * lo + 1])
        return (double)tb->w[3 * lo + 2];
    return PAGE_L;
}

/* paper grain and lighting; a coarser grain on the desk around the pages */
static double tablet_texture(const tablet_t *tb, uint64_t tseed, double x, double y)
{
    double t = 2.0 * vnoise(tseed, x * 120.0, y * 120.0) +
               6.0 * vnoise(tseed ^ 0x3333ULL, x * 1.2, y * 1.2);
    double lx = x - floor((x + 0.5 * tb->period) / tb->period) * tb->period;
    if (fabs(lx) > tb->hw || fabs(y) > tb->hh)
        t += 5.0 * vnoise(tseed ^ 0x4444ULL, x * 30.0, y * 30.0);
    return t;
}

/* ---- public ------------------------------------------------------------ */

void scene_opts_default(scene_opts_t *o)
{
    if (!o)
        return;
    o->width = 640;
    o->height = 480;
    o->theta_g = 90.0;
    o->kind = SCENE_ROOM;
    o->clutter = 0.3;
    o->noise = 2.0;
    o->seed = 1;
    o->shift = 0.0;
}

static int geom_ok(const scene_opts_t *o)
{
    return o && o->width >= 1 && o->height >= 1 && o->width <= SCENE_MAX_DIM &&
           o->height <= SCENE_MAX_DIM &&
           (o->kind == SCENE_ROOM || o->kind == SCENE_TABLET) &&
           isfinite(o->theta_g) && isfinite(o->shift) && fabs(o->shift) <= 1e6;
}

typedef struct {
    double p;                     /* pixel pitch, world units */
    double ax, bx, ay, by;        /* world = (shift, 0) + x * (ax, ay) + y * (bx, by) */
} geom_t;

static void make_geom(const scene_opts_t *o, geom_t *g)
{
    double t = o->theta_g * PI_D / 180.0;
    double s = sin(t), c = cos(t);
    g->p = (o->kind == SCENE_ROOM ? 3.0 : 1.0) / (double)o->height;
    /* xh = (sin t, cos t), yh = (-cos t, sin t), scaled by the pitch */
    g->ax = g->p * s;
    g->ay = g->p * c;
    g->bx = -g->p * c;
    g->by = g->p * s;
}

int scene_pixel_to_world(const scene_opts_t *o, double col, double row,
                         double *wx, double *wy)
{
    geom_t g;
    double x, y;
    if (!geom_ok(o) || !wx || !wy || !isfinite(col) || !isfinite(row))
        return -1;
    make_geom(o, &g);
    x = col - 0.5 * o->width;
    y = 0.5 * o->height - row;
    *wx = o->shift + x * g.ax + y * g.bx;
    *wy = x * g.ay + y * g.by;
    return 0;
}

/* in-place 1 4 6 4 1 / 16 filter of n values v[0], v[step], ...; tmp holds n */
static void blur_line(double *v, size_t step, int n, double *tmp)
{
    int i;
    for (i = 0; i < n; i++)
        tmp[i] = v[(size_t)i * step];
    for (i = 0; i < n; i++) {
        int a = i - 2 < 0 ? 0 : i - 2, b = i - 1 < 0 ? 0 : i - 1;
        int d = i + 1 > n - 1 ? n - 1 : i + 1, e = i + 2 > n - 1 ? n - 1 : i + 2;
        v[(size_t)i * step] =
            (tmp[a] + 4.0 * tmp[b] + 6.0 * tmp[i] + 4.0 * tmp[d] + tmp[e]) * (1.0 / 16.0);
    }
}

int scene_render(const scene_opts_t *o, uint8_t *img, size_t stride)
{
    geom_t g;
    room_t rm;
    tablet_t tb;
    double half_diag, xmin, xmax;
    uint64_t tseed;
    rng_t nr;
    int r, c, i, rc = 0, room;
    int have_spare = 0;
    double spare = 0.0, *buf = NULL, *tmp = NULL;

    if (!geom_ok(o) || !img || stride < (size_t)o->width ||
        !isfinite(o->clutter) || o->clutter < 0.0 || o->clutter > 1.0 ||
        !isfinite(o->noise) || o->noise < 0.0)
        return -1;
    make_geom(o, &g);
    room = o->kind == SCENE_ROOM;
    /* world X range of the view: a disc of the half diagonal, plus a margin */
    half_diag = 0.5 * sqrt((double)o->width * o->width + (double)o->height * o->height) * g.p;
    xmin = o->shift - half_diag - g.p;
    xmax = o->shift + half_diag + g.p;
    memset(&rm, 0, sizeof rm);
    memset(&tb, 0, sizeof tb);
    if (room ? room_build(&rm, o->seed, o->clutter, xmin, xmax)
             : tablet_build(&tb, o->seed, half_diag, xmin, xmax)) {
        rc = -1;
        goto out;
    }
    tseed = mix64(o->seed ^ 0x7E7E7E7EULL);
    nr.s = mix64(o->seed ^ 0x4E4F495345ULL) ^ mix64(dbl_bits(o->theta_g)) ^
           mix64(dbl_bits(o->shift) + 0x51ULL);

    buf = malloc((size_t)o->width * (size_t)o->height * sizeof *buf);
    tmp = malloc((size_t)(o->width > o->height ? o->width : o->height) * sizeof *tmp);
    if (!buf || !tmp) {
        rc = -1;
        goto out;
    }
    /* 1. geometry, 4 x 4 = 16 samples per pixel (area antialiasing) on a
     * sheared grid: sample (sx, sy) at ((4 sx + sy + 0.5) / 16,
     * (4 sy + sx + 0.5) / 16), so that the 16 samples have 16 distinct
     * columns and 16 distinct rows and near-axis edges get 16 coverage
     * levels rather than 4. */
    for (r = 0; r < o->height; r++) {
        double *brow = buf + (size_t)r * (size_t)o->width;
        double yv[SS * SS];
        for (i = 0; i < SS * SS; i++)
            yv[i] = 0.5 * o->height - ((double)r + ((double)(4 * (i / SS) + i % SS) + 0.5) / 16.0);
        for (c = 0; c < o->width; c++) {
            double acc = 0.0, wx, wy, xb = (double)c - 0.5 * o->width;
            for (i = 0; i < SS * SS; i++) {
                double x = xb + ((double)(4 * (i % SS) + i / SS) + 0.5) / 16.0;
                double y = yv[i];
                wx = o->shift + x * g.ax + y * g.bx;
                wy = x * g.ay + y * g.by;
                acc += room ? room_sample(&rm, wx, wy) : tablet_sample(&tb, wx, wy);
            }
            brow[c] = acc * (1.0 / (SS * SS));
        }
    }
    /* 2. lens blur: binomial 1 4 6 4 1 / 16 (sigma 1 px) along rows and
     * columns, edges clamped. Without it the Sobel angle of a sharp edge
     * a few degrees off an axis is pulled toward the axis. */
    for (r = 0; r < o->height; r++)
        blur_line(buf + (size_t)r * (size_t)o->width, 1, o->width, tmp);
    for (c = 0; c < o->width; c++)
        blur_line(buf + c, (size_t)o->width, o->height, tmp);
    /* 3. texture, noise, rounding */
    for (r = 0; r < o->height; r++) {
        uint8_t *row = img + (size_t)r * stride;
        const double *brow = buf + (size_t)r * (size_t)o->width;
        for (c = 0; c < o->width; c++) {
            double v = brow[c], wx, wy;
            double xc = (double)c + 0.5 - 0.5 * o->width;
            double yc = 0.5 * o->height - ((double)r + 0.5);
            wx = o->shift + xc * g.ax + yc * g.bx;
            wy = xc * g.ay + yc * g.by;
            v += room ? room_texture(tseed, wx, wy) : tablet_texture(&tb, tseed, wx, wy);
            if (o->noise > 0.0) {
                double z;
                if (have_spare) {
                    z = spare;
                    have_spare = 0;
                } else {
                    double u1 = rng_u(&nr), u2 = rng_u(&nr), m;
                    if (u1 < 1e-300)
                        u1 = 1e-300;
                    m = sqrt(-2.0 * log(u1));
                    z = m * cos(2.0 * PI_D * u2);
                    spare = m * sin(2.0 * PI_D * u2);
                    have_spare = 1;
                }
                v += o->noise * z;
            }
            v = floor(v + 0.5);
            row[c] = (uint8_t)(v < 0.0 ? 0.0 : v > 255.0 ? 255.0 : v);
        }
    }
out:
    free(buf);
    free(tmp);
    if (room)
        room_free(&rm);
    else
        tablet_free(&tb);
    return rc;
}
