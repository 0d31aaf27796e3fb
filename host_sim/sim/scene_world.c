/*
 * The worlds of the synthetic scenes; see scene_world.h and scene.h. Both
 * renderers (scene.c, scene_ref.c) build their worlds here, so the same
 * seeds give them the same shapes, lumas and texture.
 */
#include "scene_world.h"

#include <math.h>
#include "dmath.h"
#include <stdlib.h>
#include <string.h>

#define PI_D SCENE_PI

/* ---- random numbers ---------------------------------------------------- */

uint64_t sw_mix64(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static uint64_t rng_next(sw_rng_t *r)
{
    r->s += 0x9E3779B97F4A7C15ULL;
    return sw_mix64(r->s);
}

/* uniform in [0, 1) */
double sw_rng_u(sw_rng_t *r)
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

static double rng_range(sw_rng_t *r, double a, double b)
{
    return a + (b - a) * sw_rng_u(r);
}

void sw_rng_seed2(sw_rng_t *r, uint64_t seed, uint64_t stream, int64_t k)
{
    r->s = sw_mix64(seed ^ sw_mix64(stream ^ sw_mix64((uint64_t)k)));
}

uint64_t sw_dbl_bits(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

/* ---- value noise (texture) --------------------------------------------- */

double sw_lattice(uint64_t seed, int64_t ix, int64_t iy)
{
    uint64_t h = sw_mix64(seed ^ ((uint64_t)ix * 0xD6E8FEB86659FD93ULL) ^
                       ((uint64_t)iy * 0xA0761D6478BD642FULL));
    return (double)(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/* smooth noise in [-1, 1], one sw_lattice cell per unit */
double sw_vnoise(uint64_t seed, double x, double y)
{
    double fx = floor(x), fy = floor(y);
    double tx = x - fx, ty = y - fy;
    int64_t ix = (int64_t)fx, iy = (int64_t)fy;
    double a = sw_lattice(seed, ix, iy), b = sw_lattice(seed, ix + 1, iy);
    double c = sw_lattice(seed, ix, iy + 1), d = sw_lattice(seed, ix + 1, iy + 1);
    tx = tx * tx * (3.0 - 2.0 * tx);
    ty = ty * ty * (3.0 - 2.0 * ty);
    return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/* ---- shapes ------------------------------------------------------------ */




static int push_shape(sw_shapes_t *s, const sw_shape_t *sh)
{
    if (s->n == s->cap) {
        int nc = s->cap ? 2 * s->cap : 256;
        sw_shape_t *nv = realloc(s->v, (size_t)nc * sizeof *nv);
        if (!nv)
            return -1;
        s->v = nv;
        s->cap = nc;
    }
    s->v[s->n++] = *sh;
    return 0;
}

static int add_rect(sw_shapes_t *s, int layer, double x0, double x1, double y0,
                    double y1, double luma)
{
    sw_shape_t sh;
    memset(&sh, 0, sizeof sh);
    sh.type = SW_RECT;
    sh.layer = layer;
    sh.x0 = x0;
    sh.x1 = x1;
    sh.y0 = y0;
    sh.y1 = y1;
    sh.luma = luma;
    return push_shape(s, &sh);
}

/* a bar of length len, width wid, centred at (cx, cy), at angle ang_deg */
static int add_bar(sw_shapes_t *s, int layer, double cx, double cy, double len,
                   double wid, double ang_deg, double luma)
{
    sw_shape_t sh;
    double a = ang_deg * PI_D / 180.0, ex, ey;
    memset(&sh, 0, sizeof sh);
    sh.type = SW_BAR;
    sh.layer = layer;
    sh.cx = cx;
    sh.cy = cy;
    sh.ux = dm_cos(a);
    sh.uy = dm_sin(a);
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


/* a frame of bars of width fw around [x0, x1] x [y0, y1] (outer edge) */
static int add_frame(sw_shapes_t *s, int layer, double x0, double x1, double y0,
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

static int build_bay(sw_shapes_t *s, uint64_t seed, int64_t k, double clutter)
{
    sw_rng_t r;
    double bx = SW_BAY_W * (double)k, cw, c0, c1, lum, f0, f1, w, x0;
    int e = 0, kind, n, i;

    sw_rng_seed2(&r, seed, 0x524F4F4DULL, k);
    /* column: full height, dark (mostly) or light, with a shaded side */
    cw = rng_range(&r, 0.24, 0.42);
    c0 = bx + rng_range(&r, 0.0, 0.22);
    c1 = c0 + cw;
    lum = sw_rng_u(&r) < 0.75 ? rng_range(&r, 45.0, 75.0) : rng_range(&r, 225.0, 240.0);
    {
        double sw = cw * rng_range(&r, 0.28, 0.45);
        if (sw_rng_u(&r) < 0.5) {
            e |= add_rect(s, 3, c0, c0 + sw, SW_FLOOR_Y, SW_TALL, lum * 0.72);
            e |= add_rect(s, 3, c0 + sw, c1, SW_FLOOR_Y, SW_TALL, lum);
        } else {
            e |= add_rect(s, 3, c0, c1 - sw, SW_FLOOR_Y, SW_TALL, lum);
            e |= add_rect(s, 3, c1 - sw, c1, SW_FLOOR_Y, SW_TALL, lum * 0.72);
        }
    }
    /* free wall between this column and the next bay */
    f0 = c1 + 0.12;
    f1 = bx + SW_BAY_W - 0.08;
    kind = (int)(sw_rng_u(&r) * 4.0); /* 0 door, 1 window, 2 whiteboard, 3 two narrow windows */
    if (kind == 0) {
        w = rng_range(&r, 0.85, 1.0);
        x0 = f0 + rng_range(&r, 0.0, f1 - f0 - w);
        e |= add_frame(s, 2, x0, x0 + w, SW_FLOOR_Y, SW_FLOOR_Y + 2.15, 0.07,
                       rng_range(&r, 40.0, 70.0), 0);
        e |= add_rect(s, 1, x0, x0 + w, SW_FLOOR_Y, SW_FLOOR_Y + 2.15,
                      rng_range(&r, 105.0, 135.0));
        /* door handle */
        e |= add_rect(s, 2, x0 + w - 0.16, x0 + w - 0.12, SW_FLOOR_Y + 0.95,
                      SW_FLOOR_Y + 1.1, 215.0);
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
    n = (int)floor(clutter * 3.0 + sw_rng_u(&r) * clutter * 1.5 + 1e-9);
    for (i = 0; i < n; i++) {
        double t = sw_rng_u(&r), lx = bx + rng_range(&r, 0.0, SW_BAY_W);
        double d = sw_rng_u(&r) < 0.5 ? -1.0 : 1.0;
        if (t < 0.3) { /* table: top, legs, maybe a box on it */
            double tw = rng_range(&r, 0.8, 1.6), ty = SW_FLOOR_Y + rng_range(&r, 0.7, 0.78);
            double tl = SW_WALL_L + d * rng_range(&r, 25.0, 40.0);
            e |= add_rect(s, 4, lx, lx + tw, ty - 0.04, ty, tl);
            e |= add_rect(s, 4, lx + 0.05, lx + 0.09, SW_FLOOR_Y, ty, tl);
            e |= add_rect(s, 4, lx + tw - 0.09, lx + tw - 0.05, SW_FLOOR_Y, ty, tl);
            if (sw_rng_u(&r) < 0.5) {
                double bw = rng_range(&r, 0.15, 0.4);
                e |= add_rect(s, 4, lx + 0.2, lx + 0.2 + bw, ty,
                              ty + rng_range(&r, 0.08, 0.25),
                              SW_WALL_L - d * rng_range(&r, 20.0, 35.0));
            }
        } else if (t < 0.6) { /* wall shelf */
            double sw = rng_range(&r, 0.5, 1.1), sy = rng_range(&r, -0.4, 1.3);
            e |= add_rect(s, 2, lx, lx + sw, sy, sy + 0.03,
                          SW_WALL_L + d * rng_range(&r, 25.0, 40.0));
        } else if (t < 0.85) { /* diagonal rail / leaning board */
            double ang = rng_range(&r, 20.0, 70.0) * (sw_rng_u(&r) < 0.5 ? 1.0 : -1.0);
            double len = rng_range(&r, 0.5, 1.1);
            e |= add_bar(s, 4, lx, rng_range(&r, -0.9, 1.0), len,
                         rng_range(&r, 0.03, 0.06), ang,
                         SW_WALL_L + d * rng_range(&r, 25.0, 40.0));
        } else { /* low cabinet / box on the floor */
            double bw = rng_range(&r, 0.3, 0.7), bh = rng_range(&r, 0.2, 0.5);
            e |= add_rect(s, 4, lx, lx + bw, SW_FLOOR_Y, SW_FLOOR_Y + bh,
                          SW_WALL_L + d * rng_range(&r, 20.0, 35.0));
        }
    }
    return e ? -1 : 0;
}

/* ---- decor: non-vertical clutter ---------------------------------------- */

static int push_poly(sw_polys_t *s, int layer, const double *xy, int n, double luma)
{
    sw_poly_t *p;
    int i;
    if (s->n == s->cap) {
        int nc = s->cap ? 2 * s->cap : 64;
        sw_poly_t *nv = realloc(s->v, (size_t)nc * sizeof *nv);
        if (!nv)
            return -1;
        s->v = nv;
        s->cap = nc;
    }
    p = &s->v[s->n++];
    p->n = n;
    p->layer = layer;
    p->luma = luma;
    p->x0 = p->y0 = 1e300;
    p->x1 = p->y1 = -1e300;
    for (i = 0; i < n; i++) {
        p->x[i] = xy[2 * i];
        p->y[i] = xy[2 * i + 1];
        p->x0 = p->x[i] < p->x0 ? p->x[i] : p->x0;
        p->x1 = p->x[i] > p->x1 ? p->x[i] : p->x1;
        p->y0 = p->y[i] < p->y0 ? p->y[i] : p->y0;
        p->y1 = p->y[i] > p->y1 ? p->y[i] : p->y1;
    }
    return 0;
}

int sw_limb_quad(double ax, double ay, double bx, double by, double wa, double wb, double q[8])
{
    double dx = bx - ax, dy = by - ay, l = sqrt(dx * dx + dy * dy), nx, ny;
    if (l <= 0.0)
        return -1;
    nx = -dy / l;
    ny = dx / l;
    q[0] = ax - 0.5 * wa * nx;
    q[1] = ay - 0.5 * wa * ny;
    q[2] = bx - 0.5 * wb * nx;
    q[3] = by - 0.5 * wb * ny;
    q[4] = bx + 0.5 * wb * nx;
    q[5] = by + 0.5 * wb * ny;
    q[6] = ax + 0.5 * wa * nx;
    q[7] = ay + 0.5 * wa * ny;
    return 0;
}

/* a limb (sw_limb_quad); one of no length is left out */
static int push_limb(sw_polys_t *s, int layer, double ax, double ay, double bx, double by,
                     double wa, double wb, double luma)
{
    double q[8];
    if (sw_limb_quad(ax, ay, bx, by, wa, wb, q) != 0)
        return 0;
    return push_poly(s, layer, q, 4, luma);
}

/* the rectangle of half sizes (hx, hy) about (cx, cy) turned by ang (rad) */
static int push_rot_rect(sw_polys_t *s, int layer, double cx, double cy, double hx, double hy,
                         double ang, double luma)
{
    double c = dm_cos(ang), sn = dm_sin(ang), q[8];
    int i;
    for (i = 0; i < 4; i++) {
        double a = (i == 1 || i == 2) ? hx : -hx, b = i >= 2 ? hy : -hy;
        q[2 * i] = cx + a * c - b * sn;
        q[2 * i + 1] = cy + a * sn + b * c;
    }
    return push_poly(s, layer, q, 4, luma);
}

static double deg(double d)
{
    return d * PI_D / 180.0;
}

/* a standing or walking person, feet at y = fy around x = cx: slanted legs
 * and arms, a leaning torso, a 10-gon head */
static int decor_person(sw_polys_t *s, sw_rng_t *r, double cx, double fy)
{
    double h = rng_range(r, 1.55, 1.85), lean = deg(rng_range(r, -6.0, 6.0));
    double hipy = fy + 0.5 * h, shy = fy + 0.82 * h, hip_w = 0.16, sh_w = 0.22;
    double top = sw_rng_u(r) < 0.6 ? rng_range(r, 35.0, 90.0) : rng_range(r, 185.0, 230.0);
    double legs = rng_range(r, 30.0, 110.0), skin = rng_range(r, 115.0, 160.0);
    double stride = deg(rng_range(r, 2.0, 20.0)), swing = deg(rng_range(r, 5.0, 32.0));
    double hx = cx, sx = cx - dm_sin(lean) * (shy - hipy);
    double ll = hipy - fy, al = 0.36 * h, q[20], hr = 0.105, hcx, hcy;
    int e = 0, i, side;
    /* legs: each from its hip to a foot, spread by the stride */
    for (side = -1; side <= 1; side += 2) {
        double a = side * stride * (0.5 + 0.5 * sw_rng_u(r));
        double ax = hx + side * 0.07;
        e |= push_limb(s, 2, ax, hipy, ax + ll * dm_sin(a), hipy - ll * dm_cos(a), 0.15, 0.10, legs);
    }
    /* torso: hips to shoulders, leaning */
    q[0] = hx - hip_w;
    q[1] = hipy - 0.04;
    q[2] = hx + hip_w;
    q[3] = hipy - 0.04;
    q[4] = sx + sh_w;
    q[5] = shy;
    q[6] = sx - sh_w;
    q[7] = shy;
    e |= push_poly(s, 2, q, 4, top);
    /* arms: from the shoulders, swung, some bent at the elbow */
    for (side = -1; side <= 1; side += 2) {
        double a = -side * swing * (0.4 + 0.6 * sw_rng_u(r)), ex, ey;
        double ax = sx + side * (sh_w - 0.03), ay = shy - 0.03;
        ex = ax + 0.5 * al * dm_sin(a) + side * 0.03;
        ey = ay - 0.5 * al * dm_cos(a);
        e |= push_limb(s, 2, ax, ay, ex, ey, 0.10, 0.085, top);
        a += sw_rng_u(r) < 0.5 ? side * deg(rng_range(r, 10.0, 50.0)) : 0.0;
        e |= push_limb(s, 2, ex, ey, ex + 0.5 * al * dm_sin(-a), ey - 0.5 * al * dm_cos(a), 0.085,
                       0.07, skin);
    }
    /* head, a little ahead of the shoulders along the lean */
    hcx = sx - dm_sin(lean) * 0.14;
    hcy = shy + 0.05 + hr;
    for (i = 0; i < 10; i++) {
        double t = 2.0 * PI_D * (double)i / 10.0;
        q[2 * i] = hcx + 0.85 * hr * dm_cos(t);
        q[2 * i + 1] = hcy + hr * dm_sin(t);
    }
    e |= push_limb(s, 2, sx, shy - 0.02, hcx, hcy - 0.6 * hr, 0.07, 0.07, skin);
    e |= push_poly(s, 2, q, 10, skin * rng_range(r, 0.55, 1.0));
    return e;
}

/* a chair seen at an angle: a slanted seat, a backrest leaning back, four
 * splayed legs */
static int decor_chair(sw_polys_t *s, sw_rng_t *r, double cx, double d)
{
    double sy = SW_FLOOR_Y + rng_range(r, 0.42, 0.5), sw = rng_range(r, 0.38, 0.5);
    double skew = rng_range(r, 0.06, 0.16) * d, back = deg(rng_range(r, 8.0, 20.0)) * d;
    double l = sw_rng_u(r) < 0.7 ? rng_range(r, 35.0, 85.0) : rng_range(r, 95.0, 135.0);
    double q[8], bh = rng_range(r, 0.38, 0.5), bx = cx + (d > 0 ? -0.5 : 0.5) * sw;
    int e = 0, i;
    /* seat: a parallelogram, its far edge higher and shifted (perspective) */
    q[0] = cx - 0.5 * sw;
    q[1] = sy;
    q[2] = cx + 0.5 * sw;
    q[3] = sy + 0.5 * skew;
    q[4] = cx + 0.5 * sw + skew;
    q[5] = sy + 0.06 + 0.5 * skew;
    q[6] = cx - 0.5 * sw + skew;
    q[7] = sy + 0.06;
    e |= push_poly(s, 1, q, 4, l);
    e |= push_limb(s, 1, bx + 0.5 * skew, sy + 0.04, bx + 0.5 * skew + bh * dm_sin(back),
                   sy + 0.04 + bh * dm_cos(back), 0.05, 0.05, l);
    e |= push_rot_rect(s, 1, bx + 0.5 * skew + 0.8 * bh * dm_sin(back),
                       sy + 0.04 + 0.8 * bh * dm_cos(back), 0.5 * sw * 0.8, 0.09, -back * 0.4, l);
    for (i = 0; i < 4; i++) {
        double fx = cx + (i & 1 ? 0.45 : -0.45) * sw + (i & 2 ? skew : 0.0);
        double splay = deg(rng_range(r, 3.0, 14.0)) * (i & 1 ? 1.0 : -1.0);
        double lh = sy - SW_FLOOR_Y + (i & 2 ? 0.5 * skew : 0.0);
        e |= push_limb(s, 1, fx, sy + (i & 2 ? 0.04 : 0.0), fx + lh * dm_tan(splay),
                       SW_FLOOR_Y + (i & 2 ? 0.06 : 0.0), 0.035, 0.03, l * 0.85);
    }
    return e;
}

/* a table seen at an angle: a top in perspective (a trapezoid), splayed legs */
static int decor_table(sw_polys_t *s, sw_rng_t *r, double cx, double d)
{
    double ty = SW_FLOOR_Y + rng_range(r, 0.7, 0.76), tw = rng_range(r, 0.8, 1.5);
    double tilt = deg(rng_range(r, 4.0, 14.0)) * d, depth = rng_range(r, 0.08, 0.16);
    double l = SW_WALL_L + (sw_rng_u(r) < 0.5 ? -1.0 : 1.0) * rng_range(r, 30.0, 55.0);
    double q[8], x0 = cx - 0.5 * tw, x1 = cx + 0.5 * tw, dy0 = 0.0, dy1 = tw * dm_tan(tilt);
    int e = 0, i;
    q[0] = x0;
    q[1] = ty + dy0;
    q[2] = x1;
    q[3] = ty + dy1;
    q[4] = x1 - 0.1 * tw * d;
    q[5] = ty + dy1 + depth;
    q[6] = x0 + 0.1 * tw * d;
    q[7] = ty + dy0 + depth;
    e |= push_poly(s, 1, q, 4, l);
    for (i = 0; i < 2; i++) {
        double fx = i ? x1 - 0.06 : x0 + 0.06, fy = ty + (i ? dy1 : dy0);
        double splay = deg(rng_range(r, 2.0, 10.0)) * (i ? 1.0 : -1.0);
        double lh = fy - SW_FLOOR_Y + 0.04;
        e |= push_limb(s, 1, fx, fy, fx + lh * dm_tan(splay), SW_FLOOR_Y - 0.04, 0.045, 0.04,
                       l * 0.8);
    }
    return e;
}

/* a poster or picture hung slightly crooked: a light sheet, a darker
 * picture block and lines of text, all at the same small angle */
static int decor_poster(sw_polys_t *s, sw_rng_t *r, double cx)
{
    int big = sw_rng_u(r) < 0.4, e = 0, i;
    double hx = big ? 0.42 : rng_range(r, 0.18, 0.3), hy = big ? 0.595 : rng_range(r, 0.22, 0.4);
    double ang = deg(rng_range(r, 1.0, 7.0)) * (sw_rng_u(r) < 0.5 ? -1.0 : 1.0);
    double cy = rng_range(r, 0.0, 0.75), c = dm_cos(ang), sn = dm_sin(ang);
    double pl = rng_range(r, 215.0, 242.0), il = rng_range(r, 70.0, 160.0);
    e |= push_rot_rect(s, 0, cx, cy, hx, hy, ang, pl);
    /* picture in the upper half, text lines below */
    e |= push_rot_rect(s, 0, cx - sn * 0.3 * hy, cy + c * 0.3 * hy, 0.8 * hx, 0.45 * hy, ang, il);
    for (i = 0; i < 4; i++) {
        double oy = -0.3 * hy - 0.15 * hy * (double)i;
        e |= push_rot_rect(s, 0, cx - sn * oy, cy + c * oy, 0.75 * hx, 0.025 * hy + 0.006, ang,
                           pl - rng_range(r, 80.0, 140.0));
    }
    return e;
}

/* a window on a side wall seen in perspective: vertical sides, top and
 * bottom converging; frame, pane, a mullion */
static int decor_window(sw_polys_t *s, sw_rng_t *r, double cx, double d)
{
    double w = rng_range(r, 0.5, 1.0), hn = rng_range(r, 0.9, 1.4), k = rng_range(r, 0.55, 0.85);
    double hf = hn * k, cy = rng_range(r, 0.2, 0.6);
    double xl = cx - 0.5 * w, xr = cx + 0.5 * w, hl = d > 0 ? hn : hf, hr = d > 0 ? hf : hn;
    double fl = rng_range(r, 40.0, 80.0), pane = rng_range(r, 200.0, 240.0), q[8], f = 0.06;
    int e = 0;
    q[0] = xl;
    q[1] = cy - 0.5 * hl;
    q[2] = xr;
    q[3] = cy - 0.5 * hr;
    q[4] = xr;
    q[5] = cy + 0.5 * hr;
    q[6] = xl;
    q[7] = cy + 0.5 * hl;
    e |= push_poly(s, 0, q, 4, fl);
    q[0] = xl + f;
    q[1] = cy - 0.5 * hl + f + (hl - hr) * 0.5 * f / w;
    q[2] = xr - f;
    q[3] = cy - 0.5 * hr + f - (hl - hr) * 0.5 * f / w;
    q[4] = xr - f;
    q[5] = cy + 0.5 * hr - f + (hl - hr) * 0.5 * f / w;
    q[6] = xl + f;
    q[7] = cy + 0.5 * hl - f - (hl - hr) * 0.5 * f / w;
    e |= push_poly(s, 0, q, 4, pane);
    {
        double hm = 0.5 * (hl + hr);
        e |= push_limb(s, 0, cx, cy - 0.5 * hm, cx, cy + 0.5 * hm, 0.04, 0.04, fl);
        e |= push_limb(s, 0, xl, cy + 0.25 * hl, xr, cy + 0.25 * hr, 0.035, 0.035, fl);
    }
    return e;
}

/* a room corner or a side opening seen in perspective: a side wall of
 * another luma whose floor line and top line run toward the vanishing
 * point at eye height (Y = 0), so they are steep near the view's edge:
 * the long receding lines a real room shows (the floor and ceiling edges
 * of side walls, corridor openings), 25..65 deg from the horizontal */
static int decor_corner(sw_polys_t *s, sw_rng_t *r, double cx, double d)
{
    double w = rng_range(r, 0.35, 0.8), fl = deg(rng_range(r, 25.0, 65.0));
    double tl = deg(rng_range(r, 15.0, 40.0)), q[8];
    double xn = cx - 0.5 * w * d, xf = cx + 0.5 * w * d; /* near side, far side */
    double l = SW_WALL_L + (sw_rng_u(r) < 0.5 ? -1.0 : 1.0) * rng_range(r, 18.0, 40.0);
    /* near edge: floor far below, top far above; far edge: closer to Y = 0 */
    q[0] = xn;
    q[1] = SW_FLOOR_Y - w * dm_tan(fl);
    q[2] = xf;
    q[3] = SW_FLOOR_Y;
    q[4] = xf;
    q[5] = 1.6;
    q[6] = xn;
    q[7] = 1.6 + w * dm_tan(tl);
    if (d < 0) { /* keep the winding (either is drawn the same) */
        double t0 = q[0], t1 = q[1];
        q[0] = q[2];
        q[1] = q[3];
        q[2] = t0;
        q[3] = t1;
        t0 = q[4];
        t1 = q[5];
        q[4] = q[6];
        q[5] = q[7];
        q[6] = t0;
        q[7] = t1;
    }
    return push_poly(s, 0, q, 4, l);
}

static int decor_bay(sw_polys_t *s, uint64_t seed, int64_t k, double decor)
{
    sw_rng_t r;
    double bx = SW_BAY_W * (double)k;
    int n, i, e = 0;
    sw_rng_seed2(&r, seed, 0x4445434FULL, k);
    n = (int)floor(decor * 2.0 + sw_rng_u(&r) * decor * 0.8 + 1e-9);
    for (i = 0; i < n; i++) {
        double t = sw_rng_u(&r), lx = bx + rng_range(&r, 0.1, SW_BAY_W - 0.1);
        double d = sw_rng_u(&r) < 0.5 ? -1.0 : 1.0;
        if (t < 0.3)
            e |= decor_person(s, &r, lx, SW_FLOOR_Y - rng_range(&r, 0.0, 0.2));
        else if (t < 0.52)
            e |= decor_chair(s, &r, lx, d);
        else if (t < 0.7)
            e |= decor_table(s, &r, lx, d);
        else if (t < 0.82)
            e |= decor_poster(s, &r, lx);
        else if (t < 0.9)
            e |= decor_window(s, &r, lx, d);
        else
            e |= decor_corner(s, &r, lx, d);
    }
    return e ? -1 : 0;
}

int sw_room_decor(sw_polys_t *s, uint64_t seed, double decor, int64_t kmin, int64_t kmax)
{
    int64_t k;
    int n0 = s->n, i, j, m;
    if (decor <= 0.0)
        return 0;
    for (k = kmin; k <= kmax; k++)
        if (decor_bay(s, seed, k, decor) != 0)
            return -1;
    /* stable by layer: counting pass per layer (qsort is not stable) */
    m = s->n - n0;
    if (m > 1) {
        sw_poly_t *t = malloc((size_t)m * sizeof *t);
        if (!t)
            return -1;
        for (j = 0, i = 0; j < 3; j++) {
            int q;
            for (q = 0; q < m; q++)
                if (s->v[n0 + q].layer == j)
                    t[i++] = s->v[n0 + q];
        }
        memcpy(s->v + n0, t, (size_t)m * sizeof *t);
        free(t);
    }
    return 0;
}

/* per-pixel texture at world point (x, y): plaster grain, floor grain,
 * smooth lighting */
double sw_room_texture(uint64_t tseed, double x, double y)
{
    double t = 4.0 * sw_vnoise(tseed, x * 16.0, y * 16.0) +
               8.0 * sw_vnoise(tseed ^ 0x1111ULL, x * 1.5, y * 1.5);
    if (y < SW_FLOOR_Y)
        t += 5.0 * sw_vnoise(tseed ^ 0x2222ULL, x * 25.0, y * 8.0);
    return t;
}

/* ---- tablet ------------------------------------------------------------ */

#define PAGE_GAP 0.12


void sw_tablet_free(sw_tablet_t *tb)
{
    free(tb->lstart);
    free(tb->w);
}

int sw_tablet_build(sw_tablet_t *tb, uint64_t seed, double half_diag,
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
    tb->nl = (int)floor((2.0 * (tb->hh - tb->margin)) / SW_LINE_SP);
    if (tb->nl < 1)
        tb->nl = 1;
    tb->q0 = (int)floor((xmin + 0.5 * tb->period) / tb->period) - 1;
    tb->nq = (int)floor((xmax + 0.5 * tb->period) / tb->period) + 1 - tb->q0 + 1;
    tb->lstart = malloc(((size_t)tb->nq * (size_t)tb->nl + 1) * sizeof *tb->lstart);
    tb->w = malloc((size_t)cap * 3 * sizeof *tb->w);
    if (!tb->lstart || !tb->w)
        return -1;
    for (q = 0; q < tb->nq; q++) {
        sw_rng_t r;
        int para_left = 0;
        sw_rng_seed2(&r, seed, 0x5441424CULL, (int64_t)(tb->q0 + q));
        for (j = 0; j < tb->nl; j++) {
            double x = -tb->hw + tb->margin, xend = tb->hw - tb->margin;
            tb->lstart[q * tb->nl + j] = nw;
            if (para_left == 0) { /* paragraph break: blank line, indent */
                para_left = 3 + (int)(sw_rng_u(&r) * 7.0);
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

/* paper grain and lighting; a coarser grain on the desk around the pages */
double sw_tablet_texture(const sw_tablet_t *tb, uint64_t tseed, double x, double y)
{
    double t = 2.0 * sw_vnoise(tseed, x * 120.0, y * 120.0) +
               6.0 * sw_vnoise(tseed ^ 0x3333ULL, x * 1.2, y * 1.2);
    double lx = x - floor((x + 0.5 * tb->period) / tb->period) * tb->period;
    if (fabs(lx) > tb->hw || fabs(y) > tb->hh)
        t += 5.0 * sw_vnoise(tseed ^ 0x4444ULL, x * 30.0, y * 30.0);
    return t;
}

/* ---- mapping ----------------------------------------------------------- */

int sw_geom_ok(const scene_opts_t *o)
{
    return o && o->width >= 1 && o->height >= 1 && o->width <= SCENE_MAX_DIM &&
           o->height <= SCENE_MAX_DIM &&
           (o->kind == SCENE_ROOM || o->kind == SCENE_TABLET) &&
           isfinite(o->theta_g) && isfinite(o->shift) && fabs(o->shift) <= 1e6 &&
           isfinite(o->shift_y) && fabs(o->shift_y) <= 1e6;
}


void sw_make_geom(const scene_opts_t *o, sw_geom_t *g)
{
    double t = o->theta_g * PI_D / 180.0;
    double s = dm_sin(t), c = dm_cos(t);
    g->p = (o->kind == SCENE_ROOM ? 3.0 : 1.0) / (double)o->height;
    /* xh = (sin t, cos t), yh = (-cos t, sin t), scaled by the pitch */
    g->ax = g->p * s;
    g->ay = g->p * c;
    g->bx = -g->p * c;
    g->by = g->p * s;
}

/* in-place 1 4 6 4 1 / 16 filter of n values v[0], v[step], ...; tmp holds n */
void sw_blur_line(double *v, long step, int n, double *tmp)
{
    int i;
    for (i = 0; i < n; i++)
        tmp[i] = v[(long)i * step];
    for (i = 0; i < n; i++) {
        int a = i - 2 < 0 ? 0 : i - 2, b = i - 1 < 0 ? 0 : i - 1;
        int d = i + 1 > n - 1 ? n - 1 : i + 1, e = i + 2 > n - 1 ? n - 1 : i + 2;
        v[(long)i * step] =
            (tmp[a] + 4.0 * tmp[b] + 6.0 * tmp[i] + 4.0 * tmp[d] + tmp[e]) * (1.0 / 16.0);
    }
}


int sw_opts_ok(const scene_opts_t *o)
{
    int i, j;
    if (!(sw_geom_ok(o) && isfinite(o->clutter) && o->clutter >= 0.0 && o->clutter <= 1.0 &&
          isfinite(o->noise) && o->noise >= 0.0 && isfinite(o->decor) && o->decor >= 0.0 &&
          o->decor <= 4.0 && o->nover >= 0 && o->nover <= 4096 && (o->over || o->nover == 0) &&
          (o->bare == 0 || (o->bare == 1 && o->kind == SCENE_ROOM))))
        return 0;
    for (i = 0; i < o->nover; i++) {
        const scene_poly_t *p = &o->over[i];
        if (p->n < 0 || p->n == 1 || p->n == 2 || p->n > SCENE_POLY_MAX || !isfinite(p->luma))
            return 0;
        for (j = 0; j < p->n; j++)
            if (!isfinite(p->x[j]) || !isfinite(p->y[j]) || fabs(p->x[j]) > 1e7 ||
                fabs(p->y[j]) > 1e7)
                return 0;
        for (j = 0; p->n == 0 && j < 9; j++)
            if (!isfinite(p->h[j]))
                return 0;
    }
    return 1;
}

uint64_t sw_texture_seed(const scene_opts_t *o)
{
    return sw_mix64(o->seed ^ 0x7E7E7E7EULL);
}

uint64_t sw_noise_seed(const scene_opts_t *o)
{
    uint64_t s = sw_mix64(o->seed ^ 0x4E4F495345ULL) ^ sw_mix64(sw_dbl_bits(o->theta_g)) ^
                 sw_mix64(sw_dbl_bits(o->shift) + 0x51ULL);
    if (o->shift_y != 0.0) /* (so that shift_y 0 keeps the seeds of before) */
        s ^= sw_mix64(sw_dbl_bits(o->shift_y) + 0x59ULL);
    return s;
}

void sw_room_bays(double xmin, double xmax, int64_t *kmin, int64_t *kmax)
{
    *kmin = (int64_t)floor(xmin / SW_BAY_W) - 2;
    *kmax = (int64_t)floor(xmax / SW_BAY_W) + 2;
}

int sw_room_shapes(sw_shapes_t *s, uint64_t seed, double clutter, int64_t kmin, int64_t kmax)
{
    int64_t k;
    for (k = kmin; k <= kmax; k++)
        if (build_bay(s, seed, k, clutter) != 0)
            return -1;
    return 0;
}
