/*
 * The supersampled reference renderer; see scene_ref.h. It draws the same
 * worlds as scene.c (scene_world.h) by point sampling, the straightforward
 * way that scene.c's exact-area rasterizer is checked against.
 */
#include "scene_ref.h"

#include <math.h>
#include "dmath.h"
#include <stdlib.h>
#include <string.h>

#include "scene_world.h"

#define SS 4                 /* supersampling per axis */
#define PI_D SCENE_PI
#define BUCKET_W 0.25

typedef struct {
    sw_shapes_t sh;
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
    int64_t kmin, kmax;
    int i, b, total, layer;
    int *fill;

    memset(rm, 0, sizeof *rm);
    sw_room_bays(xmin, xmax, &kmin, &kmax);
    if (sw_room_shapes(&rm->sh, seed, clutter, kmin, kmax) != 0)
        return -1;
    rm->bx0 = SW_BAY_W * (double)kmin;
    rm->inv_bw = 1.0 / BUCKET_W;
    rm->nb = (int)ceil(SW_BAY_W * (double)(kmax - kmin + 1) / BUCKET_W);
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
    for (layer = SW_LAYER_MAX; layer >= 0; layer--) {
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
            const sw_shape_t *s = &rm->sh.v[rm->idx[j]];
            if (x < s->x0 || x >= s->x1 || y < s->y0 || y >= s->y1)
                continue;
            if (s->type == SW_BAR) {
                double dx = x - s->cx, dy = y - s->cy;
                if (fabs(dx * s->ux + dy * s->uy) > s->hl ||
                    fabs(dy * s->ux - dx * s->uy) > s->hw)
                    continue;
            }
            return s->luma;
        }
    }
    return y < SW_FLOOR_Y ? SW_FLOOR_L : SW_WALL_L;
}

static double tablet_sample(const sw_tablet_t *tb, double x, double y)
{
    double qf = floor((x + 0.5 * tb->period) / tb->period);
    double lx = x - qf * tb->period, d, dy;
    int q = (int)qf - tb->q0, j, lo, hi;
    if (fabs(lx) > tb->hw || fabs(y) > tb->hh || q < 0 || q >= tb->nq)
        return SW_DESK_L;
    d = (tb->top - y) / SW_LINE_SP;
    if (d < 0.0 || d >= (double)tb->nl)
        return SW_PAGE_L;
    j = (int)d;
    dy = (d - (double)j - 0.5) * SW_LINE_SP;
    if (fabs(dy) > 0.5 * SW_STROKE_H)
        return SW_PAGE_L;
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
    return SW_PAGE_L;
}

int scene_render_ref(const scene_opts_t *o, uint8_t *img, size_t stride)
{
    sw_geom_t g;
    room_t rm;
    sw_tablet_t tb;
    double half_diag, xmin, xmax;
    uint64_t tseed;
    sw_rng_t nr;
    int r, c, i, rc = 0, room;
    int have_spare = 0;
    double spare = 0.0, *buf = NULL, *tmp = NULL;

    if (!sw_geom_ok(o) || !img || stride < (size_t)o->width ||
        !isfinite(o->clutter) || o->clutter < 0.0 || o->clutter > 1.0 ||
        !isfinite(o->noise) || o->noise < 0.0)
        return -1;
    if (o->decor != 0.0 || o->shift_y != 0.0 || o->nover != 0 || o->bare != 0)
        return -1; /* the additions (decor, shift_y, overlays, bare) are scene.c's only */
    sw_make_geom(o, &g);
    room = o->kind == SCENE_ROOM;
    /* world X range of the view: a disc of the half diagonal, plus a margin */
    half_diag = 0.5 * sqrt((double)o->width * o->width + (double)o->height * o->height) * g.p;
    xmin = o->shift - half_diag - g.p;
    xmax = o->shift + half_diag + g.p;
    memset(&rm, 0, sizeof rm);
    memset(&tb, 0, sizeof tb);
    if (room ? room_build(&rm, o->seed, o->clutter, xmin, xmax)
             : sw_tablet_build(&tb, o->seed, half_diag, xmin, xmax)) {
        rc = -1;
        goto out;
    }
    tseed = sw_texture_seed(o);
    nr.s = sw_noise_seed(o);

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
        sw_blur_line(buf + (size_t)r * (size_t)o->width, 1, o->width, tmp);
    for (c = 0; c < o->width; c++)
        sw_blur_line(buf + c, (long)o->width, o->height, tmp);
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
            v += room ? sw_room_texture(tseed, wx, wy) : sw_tablet_texture(&tb, tseed, wx, wy);
            if (o->noise > 0.0) {
                double z;
                if (have_spare) {
                    z = spare;
                    have_spare = 0;
                } else {
                    double u1 = sw_rng_u(&nr), u2 = sw_rng_u(&nr), m;
                    if (u1 < 1e-300)
                        u1 = 1e-300;
                    m = sqrt(-2.0 * dm_log(u1));
                    z = m * dm_cos(2.0 * PI_D * u2);
                    spare = m * dm_sin(2.0 * PI_D * u2);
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
        sw_tablet_free(&tb);
    return rc;
}
