/*
 * Synthetic head-camera scenes; see scene.h for the geometry and contents,
 * scene_world.h for the worlds, docs/scene.md for how this renderer relates
 * to its supersampled reference (scene_ref.c).
 *
 * Implementation: exact-area antialiasing by signed-area accumulation.
 * The picture before blur is f(x, y) integrated over each pixel square,
 * where f is the world's luma, piecewise constant. f is written as a sum of
 * closed polygons with a weight each (region luma), so the integral is a
 * sum over their directed edges: an edge from row ya to yb adds, in every
 * row it crosses, its weight times the area of the row to the right of
 * it, stored as a difference along the row (acc[c] gets the part inside
 * cell c, acc[c + 1] the rest); a running sum along the row then gives the
 * pixel. Edges left of the image are clamped to column 0 (they still add to
 * every column), edges right of it dropped. Cost: one step per row and
 * cell an edge crosses, instead of 16 point tests per pixel.
 *
 * Room. The axis-aligned shapes of the bays in view are resolved into
 * disjoint tiles first (slabs between all shape x edges, runs of the
 * front-most luma in y, wall above the floor line and floor below where no
 * shape is), so overlapping shapes never blend: each tile edge carries the
 * luma jump across it. Bars (the diagonal rails) are composited on top with
 * their own exact coverage (dst += a (luma - dst)).
 * Tablet. Pages on the desk and word strokes on the pages never overlap:
 * the desk luma plus page rectangles weighted (page - desk) plus strokes
 * weighted (stroke - page).
 * Texture: the value noise of scene_world.h, from tables of the lattice
 * cells the frame needs, kept from frame to frame per octave
 * (bit-identical to evaluating the noise; docs/scene.md, "Speed").
 * Sensor noise: counter-based (pixel index and frame seed), an inverse
 * normal CDF table of 4096 quantiles indexed by 12 random bits, so any band
 * of rows can be drawn on its own (a Box-Muller stream, as scene_ref.c
 * draws, is sequential).
 */
#include "scene.h"

#include <math.h>
#include "dmath.h"
#include <stdlib.h>
#include <string.h>

#include "hotclone.h"
#if HOT_CLONES
#include <immintrin.h>
#endif
#include "scene_world.h"

/* ---- edges ------------------------------------------------------------- */

/* a directed edge in world coordinates and the weight it carries */
typedef struct {
    double x0, y0, x1, y1, w;
} edge_t;

typedef struct {
    edge_t *v;
    int n, cap;
} edges_t;

static int push_edge(edges_t *e, double x0, double y0, double x1, double y1, double w)
{
    if (w == 0.0 || (x0 == x1 && y0 == y1))
        return 0;
    if (e->n == e->cap) {
        int nc = e->cap ? 2 * e->cap : 1024;
        edge_t *nv = realloc(e->v, (size_t)nc * sizeof *nv);
        if (!nv)
            return -1;
        e->v = nv;
        e->cap = nc;
    }
    e->v[e->n].x0 = x0;
    e->v[e->n].y0 = y0;
    e->v[e->n].x1 = x1;
    e->v[e->n].y1 = y1;
    e->v[e->n].w = w;
    e->n++;
    return 0;
}

/* the rectangle [x0, x1] x [y0, y1] counter-clockwise (world y up) */
static int push_rect(edges_t *e, double x0, double x1, double y0, double y1, double w)
{
    return push_edge(e, x0, y0, x1, y0, w) | push_edge(e, x1, y0, x1, y1, w) |
           push_edge(e, x1, y1, x0, y1, w) | push_edge(e, x0, y1, x0, y0, w);
}

/* ---- rasterizer -------------------------------------------------------- */

/* The columns an edge touches in a row, for draw_poly (blend_spans): per
 * band row SP_STRIDE ints, the number of spans (-1: more than SP_MAX, not
 * kept), then start and end (exclusive) of each, in the order drawn. */
#define SP_MAX 16
#define SP_STRIDE (1 + 2 * SP_MAX)
static void span_add(int *sp, int s, int e)
{
    if (sp[0] < 0)
        return;
    if (sp[0] == SP_MAX) {
        sp[0] = -1;
        return;
    }
    sp[1 + 2 * sp[0]] = s;
    sp[2 + 2 * sp[0]] = e;
    sp[0]++;
}

/* One edge piece inside row `row` (acc row pointer), x from xa to xb in
 * [0, W], signed height dy (weight included): the area right of it. The
 * cells it adds to, c0 .. (int)hi + 1, go to sp unless NULL. */
static void cells(double *row, double xa, double xb, double dy, int W, int *sp)
{
    double lo = xa < xb ? xa : xb, hi = xa < xb ? xb : xa, inv;
    int c0, c1, c;
    if (lo < 0.0)
        lo = 0.0;
    if (hi > (double)W)
        hi = (double)W;
    if (lo > hi)
        lo = hi;
    c0 = (int)lo;
    if (sp)
        span_add(sp, c0, (int)hi + 2);
    if (hi <= (double)c0 + 1.0) { /* within one cell */
        double a = dy * ((double)c0 + 1.0 - 0.5 * (lo + hi));
        row[c0] += a;
        row[c0 + 1] += dy - a;
        return;
    }
    c1 = (int)hi;
    inv = dy / (hi - lo);
    for (c = c0; c <= c1; c++) {
        double s = c > c0 ? (double)c : lo, e = c < c1 ? (double)c + 1.0 : hi;
        double d = (e - s) * inv, a = d * ((double)c + 1.0 - 0.5 * (s + e));
        row[c] += a;
        row[c + 1] += d - a;
    }
}

/* acc: rows rb0 .. rb1 - 1 of the image, astr doubles apart, W + 2 used;
 * sp: NULL, or the band rows' span records the edges add to (SP_STRIDE
 * ints a row); spbuf: the records draw_poly uses */
typedef struct {
    double *acc;
    long astr;
    int W, H, rb0, rb1;
    int *sp, *spbuf;
} raster_t;

/* a piece with y0 < y1 inside the band and x within [0, W] */
static void raster_piece(const raster_t *R, double x0, double y0, double x1, double y1, double w)
{
    double dxdy = (x1 - x0) / (y1 - y0);
    int r = (int)floor(y0), rend = (int)ceil(y1);
    if (r < R->rb0)
        r = R->rb0;
    if (rend > R->rb1)
        rend = R->rb1;
    for (; r < rend; r++) {
        double ya = y0 > (double)r ? y0 : (double)r;
        double yb = y1 < (double)r + 1.0 ? y1 : (double)r + 1.0;
        if (yb <= ya)
            continue;
        cells(R->acc + (long)(r - R->rb0) * R->astr, x0 + (ya - y0) * dxdy,
              x0 + (yb - y0) * dxdy, (yb - ya) * w, R->W,
              R->sp ? R->sp + (long)(r - R->rb0) * SP_STRIDE : NULL);
    }
}

/* raster_piece(R, 0, y0, 0, y1, w), a piece left of the image clamped to
 * column 0: cells() adds (yb - ya) w * 1 to column 0 and the remaining
 * 0 to column 1 in each row; the zero is left out (adding +0 changes no
 * value but a -0, which the running sums never hold) */
static void raster_left(const raster_t *R, double y0, double y1, double w)
{
    int r = (int)floor(y0), rend = (int)ceil(y1);
    if (r < R->rb0)
        r = R->rb0;
    if (rend > R->rb1)
        rend = R->rb1;
    for (; r < rend; r++) {
        double ya = y0 > (double)r ? y0 : (double)r;
        double yb = y1 < (double)r + 1.0 ? y1 : (double)r + 1.0;
        if (yb <= ya)
            continue;
        R->acc[(long)(r - R->rb0) * R->astr] += (yb - ya) * w;
        if (R->sp)
            span_add(R->sp + (long)(r - R->rb0) * SP_STRIDE, 0, 1);
    }
}

/* an edge in pixel coordinates (x = column, y = row, both continuous) */
static void raster_edge(const raster_t *R, double x0, double y0, double x1, double y1, double w)
{
    double t[4], dxdy, W = (double)R->W;
    int nt = 0, i;
    if (y0 == y1)
        return;
    if (y0 > y1) { /* upward: the same piece with the opposite sign */
        double tx = x0, ty = y0;
        x0 = x1;
        y0 = y1;
        x1 = tx;
        y1 = ty;
        w = -w;
    }
    if (y1 <= (double)R->rb0 || y0 >= (double)R->rb1 || (x0 >= W && x1 >= W))
        return;
    dxdy = (x1 - x0) / (y1 - y0);
    if (y0 < (double)R->rb0) {
        x0 += ((double)R->rb0 - y0) * dxdy;
        y0 = (double)R->rb0;
    }
    if (y1 > (double)R->rb1) {
        x1 -= (y1 - (double)R->rb1) * dxdy;
        y1 = (double)R->rb1;
    }
    if (x0 >= 0.0 && x1 >= 0.0 && x0 <= W && x1 <= W) {
        raster_piece(R, x0, y0, x1, y1, w);
        return;
    }
    /* split where it crosses x = 0 and x = W: left of 0 it is a vertical
     * piece at 0, right of W it adds nothing */
    t[nt++] = 0.0;
    if (x0 != x1) {
        double a = (0.0 - x0) / (x1 - x0), b = (W - x0) / (x1 - x0);
        if (a > 0.0 && a < 1.0)
            t[nt++] = a;
        if (b > 0.0 && b < 1.0)
            t[nt++] = b;
        if (nt == 3 && t[1] > t[2]) {
            double s = t[1];
            t[1] = t[2];
            t[2] = s;
        }
    }
    t[nt++] = 1.0;
    for (i = 0; i + 1 < nt; i++) {
        double ya = y0 + (y1 - y0) * t[i], yb = y0 + (y1 - y0) * t[i + 1];
        double xa = x0 + (x1 - x0) * t[i], xb = x0 + (x1 - x0) * t[i + 1];
        double xm = 0.5 * (xa + xb);
        if (yb <= ya || xm > W)
            continue;
        if (xm < 0.0)
            raster_left(R, ya, yb, w);
        else
            raster_piece(R, xa, ya, xb, yb, w);
    }
}

/* world -> pixel coordinates of the frame */
typedef struct {
    double shift, shift_y, s, c, inv_p, hw, hh; /* hw, hh: half width, half height */
} xform_t;

static void make_xform(const scene_opts_t *o, const sw_geom_t *g, xform_t *X)
{
    double t = o->theta_g * SCENE_PI / 180.0;
    X->shift = o->shift;
    X->shift_y = o->shift_y;
    X->s = dm_sin(t);
    X->c = dm_cos(t);
    X->inv_p = 1.0 / g->p;
    X->hw = 0.5 * o->width;
    X->hh = 0.5 * o->height;
}

/* image x = (s (X - shift) + c Y) / p, y = (-c (X - shift) + s Y) / p
 * (the inverse of scene_pixel_to_world), column = x + W/2, row = H/2 - y */
static void to_pixel(const xform_t *X, double wx, double wy, double *col, double *row)
{
    double dx = wx - X->shift;
    if (X->shift_y != 0.0)
        wy -= X->shift_y;
    *col = X->hw + (X->s * dx + X->c * wy) * X->inv_p;
    *row = X->hh - (-X->c * dx + X->s * wy) * X->inv_p;
}

static void raster_edges(const raster_t *R, const xform_t *X, const edges_t *E)
{
    int i;
    for (i = 0; i < E->n; i++) {
        const edge_t *e = &E->v[i];
        double c0, r0, c1, r1;
        to_pixel(X, e->x0, e->y0, &c0, &r0);
        to_pixel(X, e->x1, e->y1, &c1, &r1);
        raster_edge(R, c0, r0, c1, r1, e->w);
    }
}

/* ---- room: shapes -> disjoint tiles -> edges --------------------------- */

typedef struct {
    double y0, y1, l; /* a run of luma l over [y0, y1) */
} run_t;

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* front-most first: larger layer, then the shape appended first */
static const sw_shape_t *g_sort_shapes;
static int cmp_front(const void *a, const void *b)
{
    const sw_shape_t *s = g_sort_shapes;
    int i = *(const int *)a, j = *(const int *)b;
    if (s[i].layer != s[j].layer)
        return s[j].layer - s[i].layer;
    return i - j;
}

static int uniq(double *v, int n)
{
    int i, m = 0;
    qsort(v, (size_t)n, sizeof *v, cmp_dbl);
    for (i = 0; i < n; i++)
        if (m == 0 || v[i] != v[m - 1])
            v[m++] = v[i];
    return m;
}

/* vertical boundary at x between runs a (left slab) and b (right slab),
 * either may be empty (na, nb 0): downward edges of weight b - a */
static int emit_vertical(edges_t *E, double x, const run_t *a, int na, const run_t *b, int nb)
{
    int i = 0, j = 0, e = 0;
    double y = -SW_TALL;
    while (y < SW_TALL) {
        double la = 0.0, lb = 0.0, ya = SW_TALL, yb = SW_TALL, ye;
        while (i < na && a[i].y1 <= y)
            i++;
        while (j < nb && b[j].y1 <= y)
            j++;
        if (i < na) {
            la = a[i].l;
            ya = a[i].y1;
        }
        if (j < nb) {
            lb = b[j].l;
            yb = b[j].y1;
        }
        ye = ya < yb ? ya : yb;
        e |= push_edge(E, x, ye, x, y, lb - la);
        y = ye;
    }
    return e;
}

/* Edges of the room of bays kmin..kmax; the bars go to *bars (indices into
 * sh, front-most last). 0, or -1 when memory runs out. */
static int room_edges(edges_t *E, const sw_shapes_t *sh, int64_t kmin, int64_t kmax,
                      int **bars, int *nbars)
{
    double xlo = SW_BAY_W * (double)kmin, xhi = SW_BAY_W * (double)(kmax + 1);
    double *xs = NULL, *ys = NULL;
    int *ord = NULL, *cov = NULL, nord = 0, nx = 0, i, k, rc = -1;
    run_t *ra = NULL, *rb = NULL;
    int na = 0;

    *bars = malloc((size_t)(sh->n + 1) * sizeof **bars);
    ord = malloc((size_t)(sh->n + 1) * sizeof *ord);
    cov = malloc((size_t)(sh->n + 1) * sizeof *cov);
    xs = malloc((size_t)(2 * sh->n + 2) * sizeof *xs);
    ys = malloc((size_t)(2 * sh->n + 3) * sizeof *ys);
    ra = malloc((size_t)(2 * sh->n + 3) * sizeof *ra);
    rb = malloc((size_t)(2 * sh->n + 3) * sizeof *rb);
    if (!*bars || !ord || !cov || !xs || !ys || !ra || !rb)
        goto out;
    *nbars = 0;
    for (i = 0; i < sh->n; i++)
        if (sh->v[i].type == SW_BAR)
            (*bars)[(*nbars)++] = i;
        else
            ord[nord++] = i;
    /* bars back to front: the first appended is drawn last */
    for (i = 0; i < *nbars / 2; i++) {
        int t = (*bars)[i];
        (*bars)[i] = (*bars)[*nbars - 1 - i];
        (*bars)[*nbars - 1 - i] = t;
    }
    g_sort_shapes = sh->v;
    qsort(ord, (size_t)nord, sizeof *ord, cmp_front);
    xs[nx++] = xlo;
    xs[nx++] = xhi;
    for (i = 0; i < nord; i++) {
        const sw_shape_t *s = &sh->v[ord[i]];
        if (s->x0 > xlo && s->x0 < xhi)
            xs[nx++] = s->x0;
        if (s->x1 > xlo && s->x1 < xhi)
            xs[nx++] = s->x1;
    }
    nx = uniq(xs, nx);
    for (k = 0; k + 1 < nx; k++) {
        double xm = 0.5 * (xs[k] + xs[k + 1]);
        int ny = 0, ncov = 0, nr = 0, j;
        run_t *t;
        ys[ny++] = -SW_TALL;
        ys[ny++] = SW_TALL;
        ys[ny++] = SW_FLOOR_Y;
        for (i = 0; i < nord; i++) {
            const sw_shape_t *s = &sh->v[ord[i]];
            if (xm < s->x0 || xm >= s->x1)
                continue;
            cov[ncov++] = ord[i];
            if (s->y0 > -SW_TALL && s->y0 < SW_TALL)
                ys[ny++] = s->y0;
            if (s->y1 > -SW_TALL && s->y1 < SW_TALL)
                ys[ny++] = s->y1;
        }
        ny = uniq(ys, ny);
        for (j = 0; j + 1 < ny; j++) {
            double ym = 0.5 * (ys[j] + ys[j + 1]);
            double l = ym < SW_FLOOR_Y ? SW_FLOOR_L : SW_WALL_L;
            for (i = 0; i < ncov; i++) {
                const sw_shape_t *s = &sh->v[cov[i]];
                if (ym >= s->y0 && ym < s->y1) {
                    l = s->luma;
                    break;
                }
            }
            if (nr > 0 && rb[nr - 1].l == l) {
                rb[nr - 1].y1 = ys[j + 1];
            } else {
                rb[nr].y0 = ys[j];
                rb[nr].y1 = ys[j + 1];
                rb[nr].l = l;
                nr++;
            }
        }
        /* horizontal edges: bottom, between runs, top */
        if (push_edge(E, xs[k], -SW_TALL, xs[k + 1], -SW_TALL, rb[0].l) ||
            push_edge(E, xs[k], SW_TALL, xs[k + 1], SW_TALL, -rb[nr - 1].l))
            goto out;
        for (j = 0; j + 1 < nr; j++)
            if (push_edge(E, xs[k], rb[j].y1, xs[k + 1], rb[j].y1, rb[j + 1].l - rb[j].l))
                goto out;
        if (emit_vertical(E, xs[k], ra, na, rb, nr))
            goto out;
        t = ra;
        ra = rb;
        rb = t;
        na = nr;
    }
    if (emit_vertical(E, xs[nx - 1], ra, na, rb, 0))
        goto out;
    rc = 0;
out:
    free(ord);
    free(cov);
    free(xs);
    free(ys);
    free(ra);
    free(rb);
    return rc;
}

/* composite bar s over buf (band rows, W wide) with its exact coverage;
 * R->acc is scratch */
HOT_AVX2 static void draw_bar(const raster_t *R, const xform_t *X, const sw_shape_t *s, double *buf)
{
    double px[4], py[4], cmin = 1e300, cmax = -1e300, rmin = 1e300, rmax = -1e300;
    double nx = -s->uy, ny = s->ux;
    int i, r, r0, r1, c0, c1, c;
    for (i = 0; i < 4; i++) { /* counter-clockwise: u, then n = u turned +90 */
        double a = (i == 1 || i == 2) ? s->hl : -s->hl, b = i >= 2 ? s->hw : -s->hw;
        to_pixel(X, s->cx + a * s->ux + b * nx, s->cy + a * s->uy + b * ny, &px[i], &py[i]);
        cmin = px[i] < cmin ? px[i] : cmin;
        cmax = px[i] > cmax ? px[i] : cmax;
        rmin = py[i] < rmin ? py[i] : rmin;
        rmax = py[i] > rmax ? py[i] : rmax;
    }
    if (cmax <= 0.0 || cmin >= (double)R->W || rmax <= (double)R->rb0 || rmin >= (double)R->rb1)
        return;
    r0 = rmin < (double)R->rb0 ? R->rb0 : (int)floor(rmin);
    r1 = rmax > (double)R->rb1 ? R->rb1 : (int)ceil(rmax);
    c0 = cmin < 0.0 ? 0 : (int)floor(cmin);
    c1 = cmax > (double)R->W ? R->W : (int)floor(cmax);
    for (r = r0; r < r1; r++)
        memset(R->acc + (long)(r - R->rb0) * R->astr + c0, 0,
               (size_t)(c1 + 2 - c0) * sizeof *R->acc);
    for (i = 0; i < 4; i++)
        raster_edge(R, px[i], py[i], px[(i + 1) % 4], py[(i + 1) % 4], 1.0);
    for (r = r0; r < r1; r++) {
        const double *a = R->acc + (long)(r - R->rb0) * R->astr;
        double *d = buf + (long)(r - R->rb0) * R->W, cov = 0.0;
        for (c = c0; c < c1 + 1 && c < R->W; c++) {
            double al;
            cov += a[c];
            al = cov < 0.0 ? 0.0 : cov > 1.0 ? 1.0 : cov;
            d[c] += al * (s->luma - d[c]);
        }
    }
}

/* The first c >= e below ce with a[c] != 0 (or ce): eight at a time
 * while all eight are +-0 (their bits but the sign are zero), then one by
 * one. */
static HOT_INLINE int zero_run_end(const double *a, int e, int ce)
{
    while (e + 8 <= ce) {
        uint64_t u[8];
        memcpy(u, a + e, sizeof u);
        if (((u[0] | u[1] | u[2] | u[3] | u[4] | u[5] | u[6] | u[7]) << 1) != 0)
            break;
        e += 8;
    }
    while (e < ce && a[e] == 0.0)
        e++;
    return e;
}

/* The blend's alpha of a running coverage: min(|cov|, 1). */
static HOT_INLINE double cov_alpha(double cov)
{
    double al = cov < 0.0 ? -cov : cov;
    return al > 1.0 ? 1.0 : al;
}

/* d[k] += al (l - d[k]) for k in c .. e - 1, one alpha over a run of cells
 * without coverage; al = 0 leaves d as it is. */
static HOT_INLINE void blend_run(double *d, int c, int e, double al, double l)
{
    int k;
    if (al != 0.0)
        for (k = c; k < e; k++)
            d[k] += al * (l - d[k]);
}

/* d[c] += al_c (l - d[c]) for c in c0 .. ce - 1, al_c = min(|cov_c|, 1),
 * cov_c the running sum of a[c0 .. c]: draw_poly's blend. Where a[c] is
 * zero (most of a row: the edges touch only the cells they cross) cov_c
 * is the sum before it, so a run of zeros takes one al, in a loop the
 * compiler vectorises, and al = 0 (outside the polygon) leaves d as it is
 * (d + 0 (l - d) is d); the same values as the running sum pixel by pixel. */
static HOT_INLINE void blend_row(const double *a, double *d, int c0, int ce, double l)
{
    double cov = 0.0;
    int c = c0, e;
    while (c < ce) {
        if (a[c] != 0.0) {
            cov += a[c];
            d[c] += cov_alpha(cov) * (l - d[c]);
            c++;
            continue;
        }
        e = zero_run_end(a, c + 1, ce);
        blend_run(d, c, e, cov_alpha(cov), l);
        c = e;
    }
}

/* blend_row with the row's spans sp (span_add): the cells outside them are
 * zero (draw_poly cleared them and no edge touched them), so each gap
 * between spans is one run of the same al, as blend_row's runs, found
 * without reading it; the spans' cells as blend_row's nonzero ones. The
 * same values; more spans than kept: blend_row. */
static HOT_INLINE void blend_spans(const double *a, double *d, int c0, int ce, double l, int *sp)
{
    double cov = 0.0;
    int n = sp[0], *q = sp + 1, i, j, c = c0;
    if (n < 0) {
        blend_row(a, d, c0, ce, l);
        return;
    }
    for (i = 1; i < n; i++) { /* by start, insertion (two or three as a rule) */
        int s0 = q[2 * i], e0 = q[2 * i + 1];
        for (j = i; j > 0 && q[2 * j - 2] > s0; j--) {
            q[2 * j] = q[2 * j - 2];
            q[2 * j + 1] = q[2 * j - 1];
        }
        q[2 * j] = s0;
        q[2 * j + 1] = e0;
    }
    for (i = 0; i <= n; i++) {
        int s = i < n ? q[2 * i] : ce, e = i < n ? q[2 * i + 1] : ce;
        s = s < c ? c : s > ce ? ce : s;
        e = e > ce ? ce : e;
        if (s > c) { /* the gap c .. s - 1: zeros */
            blend_run(d, c, s, cov_alpha(cov), l);
            c = s;
        }
        for (; c < e; c++) {
            cov += a[c];
            d[c] += cov_alpha(cov) * (l - d[c]);
        }
    }
}

/* composite the polygon of n vertices (pixel coordinates: column, row) of
 * luma l over buf with its exact coverage, as draw_bar; R->acc is scratch.
 * Either winding; the coverage of a simple polygon is |winding| clamped. */
HOT_AVX2 static void draw_poly(const raster_t *R, const double *px, const double *py, int n, double l,
                      double *buf)
{
    double cmin = 1e300, cmax = -1e300, rmin = 1e300, rmax = -1e300;
    int i, r, r0, r1, c0, c1, ce;
    raster_t Q = *R; /* R, the edges' spans kept */
    for (i = 0; i < n; i++) {
        cmin = px[i] < cmin ? px[i] : cmin;
        cmax = px[i] > cmax ? px[i] : cmax;
        rmin = py[i] < rmin ? py[i] : rmin;
        rmax = py[i] > rmax ? py[i] : rmax;
    }
    if (cmax <= 0.0 || cmin >= (double)R->W || rmax <= (double)R->rb0 || rmin >= (double)R->rb1)
        return;
    r0 = rmin < (double)R->rb0 ? R->rb0 : (int)floor(rmin);
    r1 = rmax > (double)R->rb1 ? R->rb1 : (int)ceil(rmax);
    c0 = cmin < 0.0 ? 0 : (int)floor(cmin);
    c1 = cmax > (double)R->W ? R->W : (int)floor(cmax);
    Q.sp = R->spbuf;
    for (r = r0; r < r1; r++) {
        memset(R->acc + (long)(r - R->rb0) * R->astr + c0, 0,
               (size_t)(c1 + 2 - c0) * sizeof *R->acc);
        Q.sp[(long)(r - R->rb0) * SP_STRIDE] = 0;
    }
    for (i = 0; i < n; i++)
        raster_edge(&Q, px[i], py[i], px[(i + 1) % n], py[(i + 1) % n], 1.0);
    ce = c1 + 1 < R->W ? c1 + 1 : R->W;
    for (r = r0; r < r1; r++)
        blend_spans(R->acc + (long)(r - R->rb0) * R->astr, buf + (long)(r - R->rb0) * R->W, c0,
                    ce, l, Q.sp + (long)(r - R->rb0) * SP_STRIDE);
}

/* ---- text layers (scene.h, scene_poly_t n == 0) ------------------------ */

#define TX_LINES 20       /* text lines on the unit square */
#define TX_MARGIN 0.04    /* of the square, each side */

/* word strokes of one seed on the unit square: u0, u1, v0, v1, luma */
static struct {
    int valid;
    uint64_t seed;
    int n;
    float *w;
} g_text;

static int text_build(uint64_t seed)
{
    sw_rng_t r;
    int j, cap = 1024, para_left = 0;
    double pitch = (1.0 - 2.0 * TX_MARGIN) / TX_LINES, sh = 0.42 * pitch;
    if (g_text.valid && g_text.seed == seed)
        return 0;
    free(g_text.w);
    memset(&g_text, 0, sizeof g_text);
    g_text.w = malloc((size_t)cap * 5 * sizeof *g_text.w);
    if (!g_text.w)
        return -1;
    sw_rng_seed2(&r, seed, 0x54455854ULL, 0);
    for (j = 0; j < TX_LINES; j++) {
        double u = TX_MARGIN, uend = 1.0 - TX_MARGIN;
        double vc = 1.0 - TX_MARGIN - ((double)j + 0.5) * pitch;
        if (para_left == 0) { /* paragraph break: a blank line, then an indent */
            para_left = 3 + (int)(sw_rng_u(&r) * 6.0);
            continue;
        }
        if (--para_left == 0)
            uend = u + (uend - u) * (0.2 + 0.6 * sw_rng_u(&r));
        while (1) {
            double len = 0.015 + 0.1 * sw_rng_u(&r);
            if (u + len > uend)
                break;
            if (g_text.n == cap) {
                float *nv = realloc(g_text.w, (size_t)cap * 2 * 5 * sizeof *nv);
                if (!nv)
                    return -1;
                g_text.w = nv;
                cap *= 2;
            }
            g_text.w[5 * g_text.n] = (float)u;
            g_text.w[5 * g_text.n + 1] = (float)(u + len);
            g_text.w[5 * g_text.n + 2] = (float)(vc - 0.5 * sh);
            g_text.w[5 * g_text.n + 3] = (float)(vc + 0.5 * sh);
            g_text.w[5 * g_text.n + 4] = (float)(25.0 + 45.0 * sw_rng_u(&r));
            g_text.n++;
            u += len + 0.012 + 0.01 * sw_rng_u(&r);
        }
    }
    g_text.seed = seed;
    g_text.valid = 1;
    return 0;
}

/* image (column, row) of the square's point (u, v) under the homography */
static void text_map(const scene_poly_t *p, double hw, double hh, double u, double v,
                     double *col, double *row)
{
    const double *h = p->h;
    double q = h[6] * u + h[7] * v + h[8];
    *col = hw + (h[0] * u + h[1] * v + h[2]) / q;
    *row = hh - (h[3] * u + h[4] * v + h[5]) / q;
}

/* add the strokes of text layer p, (stroke luma - p->luma), to buf */
static int draw_text(const raster_t *R, const scene_poly_t *p, double *buf)
{
    double hw = 0.5 * R->W, hh, cmin = 1e300, cmax = -1e300, rmin = 1e300, rmax = -1e300;
    int i, r, r0, r1, c0, c1, c;
    if (text_build(p->seed))
        return -1;
    hh = 0.5 * R->H;
    for (i = 0; i < 4; i++) { /* the square's image (convex: the screen is in front) */
        double cc, rr, q = p->h[6] * (i & 1) + p->h[7] * (i >> 1) + p->h[8];
        if (!(q > 0.0))
            return 0;
        text_map(p, hw, hh, (double)(i & 1), (double)(i >> 1), &cc, &rr);
        cmin = cc < cmin ? cc : cmin;
        cmax = cc > cmax ? cc : cmax;
        rmin = rr < rmin ? rr : rmin;
        rmax = rr > rmax ? rr : rmax;
    }
    if (cmax <= 0.0 || cmin >= (double)R->W || rmax <= (double)R->rb0 || rmin >= (double)R->rb1)
        return 0;
    r0 = rmin < (double)R->rb0 ? R->rb0 : (int)floor(rmin);
    r1 = rmax > (double)R->rb1 ? R->rb1 : (int)ceil(rmax);
    c0 = cmin < 0.0 ? 0 : (int)floor(cmin);
    c1 = cmax > (double)R->W ? R->W : (int)floor(cmax);
    for (r = r0; r < r1; r++)
        memset(R->acc + (long)(r - R->rb0) * R->astr + c0, 0,
               (size_t)(c1 + 2 - c0) * sizeof *R->acc);
    for (i = 0; i < g_text.n; i++) {
        const float *w = g_text.w + 5 * i;
        double pc[4], pr[4], wt = (double)w[4] - p->luma;
        int k;
        text_map(p, hw, hh, w[0], w[2], &pc[0], &pr[0]);
        text_map(p, hw, hh, w[1], w[2], &pc[1], &pr[1]);
        text_map(p, hw, hh, w[1], w[3], &pc[2], &pr[2]);
        text_map(p, hw, hh, w[0], w[3], &pc[3], &pr[3]);
        for (k = 0; k < 4; k++)
            raster_edge(R, pc[k], pr[k], pc[(k + 1) & 3], pr[(k + 1) & 3], wt);
    }
    for (r = r0; r < r1; r++) {
        const double *a = R->acc + (long)(r - R->rb0) * R->astr;
        double *d = buf + (long)(r - R->rb0) * R->W, v = 0.0;
        for (c = c0; c < c1 + 1 && c < R->W; c++) {
            v += a[c];
            d[c] += v;
        }
    }
    return 0;
}

/* ---- tablet ------------------------------------------------------------ */

static int tablet_edges(edges_t *E, const sw_tablet_t *tb)
{
    int q, j, m, e = 0;
    for (q = 0; q < tb->nq; q++) {
        double xc = (double)(tb->q0 + q) * tb->period;
        e |= push_rect(E, xc - tb->hw, xc + tb->hw, -tb->hh, tb->hh, SW_PAGE_L - SW_DESK_L);
        for (j = 0; j < tb->nl; j++) {
            double yc = tb->top - ((double)j + 0.5) * SW_LINE_SP;
            for (m = tb->lstart[q * tb->nl + j]; m < tb->lstart[q * tb->nl + j + 1]; m++)
                e |= push_rect(E, xc + (double)tb->w[3 * m], xc + (double)tb->w[3 * m + 1],
                               yc - 0.5 * SW_STROKE_H, yc + 0.5 * SW_STROKE_H,
                               (double)tb->w[3 * m + 2] - SW_PAGE_L);
        }
    }
    return e ? -1 : 0;
}

/* ---- texture: value-noise octaves from lattice tables ------------------ */

#define OCT_MAX_TABLE (1L << 22) /* larger footprints evaluate the noise directly */
#define OCT_MAX_CACHE (1L << 20) /* cells kept with a margin (32 MB at most a slot) */
#define OCT_SLOTS 6              /* the room's 3 octaves, the tablet's 3 */

/* A lattice cell of an octave: its lower-left value a, the step along x
 * to the lower-right value (b - a), the upper-left value c and its step
 * (d - c), the very differences sw_vnoise forms, so the same bits. */
typedef struct {
    double a, ba, c, dc;
} cell4_t;

/* The cells of one seed and frequency over a box of lattice cells
 * [x0, x0 + nx) x [y0, y0 + ny), kept from frame to frame: a video's
 * frames see nearly the same box, and the values do not depend on it. */
typedef struct {
    int valid;
    uint64_t seed;
    double fx, fy;
    int64_t x0, y0;
    long nx, ny;
    cell4_t *v;
} octcache_t;
static octcache_t g_oct[OCT_SLOTS];

typedef struct {
    uint64_t seed;
    double fx, fy;    /* lattice cells per world unit along X, Y */
    int64_t ix0, iy0; /* the frame's table origin, as the renderer has always used it */
    long nx, ny;      /* its lattice points (nx - 1 by ny - 1 cells) */
    long stride;      /* cells per row of v */
    const cell4_t *v; /* cell (ix0 + i, iy0 + j) at v[j * stride + i], or NULL: */
    double *lat;      /* ny rows of nx lattice values (frames whose box needs more than
                         OCT_MAX_CACHE cells: the memory of before), or NULL: sw_vnoise */
} oct_t;

/* the lattice of seed at (fx, fy) over the world box [x0, x1] x [y0, y1],
 * from cache slot `slot` (extended when the box leaves it). ix0, iy0, nx
 * and ny are what the frame's own table was: the fractions below are
 * computed relative to ix0, iy0, which sets their last bits. */
static int oct_init(oct_t *o, int slot, uint64_t seed, double fx, double fy, double x0,
                    double x1, double y0, double y1)
{
    octcache_t *k = &g_oct[slot];
    long i, j;
    o->seed = seed;
    o->fx = fx;
    o->fy = fy;
    o->v = NULL;
    o->ix0 = (int64_t)floor(x0 * fx) - 1;
    o->iy0 = (int64_t)floor(y0 * fy) - 1;
    o->nx = (long)((int64_t)floor(x1 * fx) - o->ix0 + 3);
    o->ny = (long)((int64_t)floor(y1 * fy) - o->iy0 + 3);
    o->lat = NULL;
    if (o->nx <= 0 || o->ny <= 0 || o->nx > OCT_MAX_TABLE / o->ny)
        return 0;
    if (o->nx > OCT_MAX_CACHE / o->ny) { /* a table for this frame only, as before */
        o->lat = malloc((size_t)o->nx * (size_t)o->ny * sizeof *o->lat);
        if (!o->lat)
            return -1;
        for (j = 0; j < o->ny; j++)
            for (i = 0; i < o->nx; i++)
                o->lat[j * o->nx + i] = sw_lattice(seed, o->ix0 + i, o->iy0 + j);
        return 0;
    }
    if (!k->valid || k->seed != seed || k->fx != fx || k->fy != fy || o->ix0 < k->x0 ||
        o->iy0 < k->y0 || o->ix0 + o->nx - 1 > k->x0 + k->nx || o->iy0 + o->ny - 1 > k->y0 + k->ny) {
        /* rebuild with a margin of the box's width each side along x (the
         * pan) and half its height along y, if that is not too large */
        long mx = o->nx, my = o->ny / 2;
        double *row0, *row1, *t;
        free(k->v);
        memset(k, 0, sizeof *k);
        if ((o->nx + 2 * mx) > OCT_MAX_CACHE / (o->ny + 2 * my))
            mx = my = 0;
        k->nx = o->nx - 1 + 2 * mx;
        k->ny = o->ny - 1 + 2 * my;
        k->x0 = o->ix0 - mx;
        k->y0 = o->iy0 - my;
        k->v = malloc((size_t)k->nx * (size_t)k->ny * sizeof *k->v);
        row0 = malloc(2 * (size_t)(k->nx + 1) * sizeof *row0);
        if (!k->v || !row0) {
            free(k->v);
            free(row0);
            k->v = NULL;
            return -1;
        }
        row1 = row0 + k->nx + 1;
        for (i = 0; i <= k->nx; i++)
            row0[i] = sw_lattice(seed, k->x0 + i, k->y0);
        for (j = 0; j < k->ny; j++) {
            cell4_t *cr = k->v + j * k->nx;
            for (i = 0; i <= k->nx; i++)
                row1[i] = sw_lattice(seed, k->x0 + i, k->y0 + j + 1);
            for (i = 0; i < k->nx; i++) {
                cr[i].a = row0[i];
                cr[i].ba = row0[i + 1] - row0[i];
                cr[i].c = row1[i];
                cr[i].dc = row1[i + 1] - row1[i];
            }
            t = row0;
            row0 = row1;
            row1 = t;
        }
        free(row0 < row1 ? row0 : row1);
        k->seed = seed;
        k->fx = fx;
        k->fy = fy;
        k->valid = 1;
    }
    o->stride = k->nx;
    o->v = k->v + (o->iy0 - k->y0) * k->nx + (o->ix0 - k->x0);
    return 0;
}

/* sw_vnoise(seed, x * fx, y * fy), the same arithmetic but for the cell
 * look-up: the coordinates relative to the table are positive, so
 * truncation is floor (no branches); at a cell boundary both cells give
 * the same value (the noise is continuous), so the last-bit differences
 * of the fractions are all that changes (< 1e-9 gray levels). */
static inline double oct_eval(const oct_t *o, double x, double y)
{
    double u = x * o->fx, v = y * o->fy, tx, ty, e;
    const cell4_t *p;
    long iu, iv;
    if (!o->v && !o->lat)
        return sw_vnoise(o->seed, u, v);
    u -= (double)o->ix0;
    v -= (double)o->iy0;
    iu = (long)u;
    iv = (long)v;
    tx = u - (double)iu;
    ty = v - (double)iv;
    tx = tx * tx * (3.0 - 2.0 * tx);
    ty = ty * ty * (3.0 - 2.0 * ty);
    if (!o->v) {
        const double *q = o->lat + iv * o->nx + iu;
        double a = q[0], b = q[1], c = q[o->nx], d = q[o->nx + 1];
        return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
    }
    p = o->v + iv * o->stride + iu;
    e = p->a + p->ba * tx;
    return e + ((p->c + p->dc * tx) - e) * ty;
}

/* Work arrays of one row for oct_add_row (W entries each). */
typedef struct {
    double *sx, *sy;
    int *iu, *iv;
} octw_t;

#if HOT_CLONES
/* oct_add_row's last loop, four pixels at a time, for CPUs with AVX2: a
 * pixel's cell (a, ba, c, dc) is one 32-byte load, four of them transposed
 * into a vector of each (instead of the 16 scalar loads gcc's emulated
 * gather makes), then the loop's operations in its order, no FMA. Returns
 * the first pixel left to the plain loop. */
__attribute__((target("avx2"))) static int oct_interp_avx2(const cell4_t *tab, const int *iu,
                                                           const double *sx, const double *sy,
                                                           double amp, int c0, int c1, double *tex)
{
    const __m256d va = _mm256_set1_pd(amp);
    int c;
    for (c = c0; c + 4 <= c1; c += 4) {
        __m256d q0 = _mm256_loadu_pd(&tab[iu[c]].a), q1 = _mm256_loadu_pd(&tab[iu[c + 1]].a);
        __m256d q2 = _mm256_loadu_pd(&tab[iu[c + 2]].a), q3 = _mm256_loadu_pd(&tab[iu[c + 3]].a);
        __m256d l01 = _mm256_unpacklo_pd(q0, q1), h01 = _mm256_unpackhi_pd(q0, q1);
        __m256d l23 = _mm256_unpacklo_pd(q2, q3), h23 = _mm256_unpackhi_pd(q2, q3);
        __m256d a = _mm256_permute2f128_pd(l01, l23, 0x20), cc = _mm256_permute2f128_pd(l01, l23, 0x31);
        __m256d ba = _mm256_permute2f128_pd(h01, h23, 0x20), dc = _mm256_permute2f128_pd(h01, h23, 0x31);
        __m256d tx = _mm256_loadu_pd(sx + c), ty = _mm256_loadu_pd(sy + c);
        __m256d e = _mm256_add_pd(a, _mm256_mul_pd(ba, tx));
        __m256d f = _mm256_add_pd(cc, _mm256_mul_pd(dc, tx));
        __m256d v = _mm256_add_pd(e, _mm256_mul_pd(_mm256_sub_pd(f, e), ty));
        _mm256_storeu_pd(tex + c, _mm256_add_pd(_mm256_loadu_pd(tex + c), _mm256_mul_pd(va, v)));
    }
    return c;
}
#endif

/* tex[c] += amp * oct_eval(o, wx[c], wy[c]) for c in c0 .. c1 - 1, all of
 * which have wy[c] < ylim (the caller's floor run; +inf: no limit; the
 * direct evaluation without a table tests it per pixel): oct_eval's
 * arithmetic, op for op, in loops gcc vectorises (the fractions and
 * smoothsteps; the look-ups and the interpolation with emulated gathers),
 * so the same bits. (int) truncation equals oct_eval's (long): the
 * coordinates relative to the table are positive and below OCT_MAX_TABLE,
 * and so are the cell indices. */
HOT_AVX2 static void oct_add_row(const oct_t *o, double amp, const double *wx, const double *wy, int c0,
                        int c1, double ylim, double *tex, const octw_t *w)
{
    const double fx = o->fx, fy = o->fy, x0 = (double)o->ix0, y0 = (double)o->iy0;
    const cell4_t *tab = o->v;
    double *restrict sx = w->sx, *restrict sy = w->sy;
    int *restrict iu = w->iu, *restrict iv = w->iv;
    const long st = o->stride;
    int c;
    if (!tab) {
        for (c = c0; c < c1; c++)
            if (wy[c] < ylim)
                tex[c] += amp * oct_eval(o, wx[c], wy[c]);
        return;
    }
    for (c = c0; c < c1; c++) {
        double u = wx[c] * fx, v = wy[c] * fy, tx, ty;
        int i, j;
        u -= x0;
        v -= y0;
        i = (int)u;
        j = (int)v;
        tx = u - (double)i;
        ty = v - (double)j;
        iu[c] = i;
        iv[c] = j;
        sx[c] = tx * tx * (3.0 - 2.0 * tx);
        sy[c] = ty * ty * (3.0 - 2.0 * ty);
    }
    for (c = c0; c < c1; c++)
        iu[c] += iv[c] * (int)st;
#if HOT_CLONES
    if (hot_avx2())
        c0 = oct_interp_avx2(tab, iu, sx, sy, amp, c0, c1, tex);
#endif
    for (c = c0; c < c1; c++) {
        const cell4_t *q = tab + iu[c];
        double tx = sx[c], ty = sy[c], e = q->a + q->ba * tx;
        tex[c] += amp * (e + ((q->c + q->dc * tx) - e) * ty);
    }
}

/* out[i] = amp * oct_eval(o, x[i], y[i]) for i < n, as oct_add_row */
static HOT_INLINE void oct_points(const oct_t *o, double amp, const double *x, const double *y, int n,
                       double *out, const octw_t *w)
{
    const double fx = o->fx, fy = o->fy, x0 = (double)o->ix0, y0 = (double)o->iy0;
    const cell4_t *tab = o->v;
    double *restrict sx = w->sx, *restrict sy = w->sy;
    int *restrict iu = w->iu, *restrict iv = w->iv;
    const long st = o->stride;
    int c;
    if (!tab) {
        for (c = 0; c < n; c++)
            out[c] = amp * oct_eval(o, x[c], y[c]);
        return;
    }
    for (c = 0; c < n; c++) {
        double u = x[c] * fx, v = y[c] * fy, tx, ty;
        int i, j;
        u -= x0;
        v -= y0;
        i = (int)u;
        j = (int)v;
        tx = u - (double)i;
        ty = v - (double)j;
        iu[c] = i;
        iv[c] = j;
        sx[c] = tx * tx * (3.0 - 2.0 * tx);
        sy[c] = ty * ty * (3.0 - 2.0 * ty);
    }
    for (c = 0; c < n; c++) {
        const cell4_t *q = tab + (long)iv[c] * st + iu[c];
        double tx = sx[c], ty = sy[c], e = q->a + q->ba * tx;
        out[c] = amp * (e + ((q->c + q->dc * tx) - e) * ty);
    }
}

/* amp times the smooth lighting octave o along a row of n pixels, into t:
 * exact at every COARSE_STEP-th pixel and the last, linear in between. Its
 * cells are 1 / 1.5 m (room, 28 px at 128 rows) or 1 / 1.2 image heights
 * (tablet, 107 px) wide, so the interpolation is off by at most
 * amp * 12 / cell^2 * COARSE_STEP^2 / 8 gray levels (0.24 for the room at
 * 128 rows, less at more rows; bound from the smoothstep's curvature).
 * The knots are pixels 0, 4, .., 4 m (the last multiple of 4 below n) and
 * n - 1 when that is not one of them; kx, ky, kv: n / 4 + 2 entries. */
#define COARSE_STEP 4
HOT_AVX2 static void coarse_row(const oct_t *o, double amp, const double *wx, const double *wy, int n,
                       double *t, const octw_t *w, double *kx, double *ky, double *kv)
{
    int m = (n - 1) / COARSE_STEP, nk = m + 1, j, c;
    for (j = 0; j <= m; j++) {
        kx[j] = wx[COARSE_STEP * j];
        ky[j] = wy[COARSE_STEP * j];
    }
    if (COARSE_STEP * m != n - 1) {
        kx[nk] = wx[n - 1];
        ky[nk] = wy[n - 1];
        nk++;
    }
    oct_points(o, amp, kx, ky, nk, kv, w);
    for (j = 0; j < m; j++) {
        double a = kv[j], d = (kv[j + 1] - a) * 0.25;
        t[4 * j] = a;
        t[4 * j + 1] = a + d;
        t[4 * j + 2] = a + 2.0 * d;
        t[4 * j + 3] = a + 3.0 * d;
    }
    c = COARSE_STEP * m;
    if (c == n - 1) {
        t[c] = kv[m];
    } else { /* the last knot is the last pixel */
        double a = kv[m], b = kv[m + 1], d = (b - a) / (double)(n - 1 - c);
        int k;
        for (k = 0; c + k < n - 1; k++)
            t[c + k] = a + d * (double)k;
        t[n - 1] = b;
    }
}

/* ---- sensor noise ------------------------------------------------------ */

#define NZ_BITS 12                 /* 4096 quantiles (16 kB, stays in L1); |z| <= 3.35 */
#define NZ_PER_HASH 5              /* 12-bit draws per 64-bit hash */
#define NZ_MASK ((1u << NZ_BITS) - 1)
static float nz_tab[1 << NZ_BITS]; /* standard normal quantiles at (k + 0.5) / 2^NZ_BITS */
static double nz_d[1 << NZ_BITS];  /* the same, widened (exactly) once */
static int nz_ready;

/* sw_mix64 (scene_world.c), here where the compiler can inline it: one
 * call per 5 pixels otherwise */
static inline uint64_t nz_mix(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static void nz_init(void)
{
    const int n = 1 << NZ_BITS;
    double z = 0.0;
    int k, it;
    for (k = n / 2; k < n; k++) { /* Newton on Phi(z) = p from the previous root */
        double p = ((double)k + 0.5) / (double)n;
        for (it = 0; it < 60; it++) {
            double f = 0.5 * dm_erfc(-z / sqrt(2.0)) - p;
            double step = f / (dm_exp(-0.5 * z * z) / sqrt(2.0 * SCENE_PI));
            z -= step;
            if (fabs(step) < 1e-13)
                break;
        }
        nz_tab[k] = (float)z;
        nz_tab[n - 1 - k] = (float)-z;
    }
    for (k = 0; k < n; k++)
        nz_d[k] = (double)nz_tab[k];
    nz_ready = 1;
}

/* ---- scratch ----------------------------------------------------------- */

/* Work buffers kept from frame to frame (a video's frames have one size):
 * no page faults and zeroing by the kernel per frame. This, and the noise
 * table, make scene_render not reentrant (the tools are single-threaded). */
typedef struct {
    double *v;
    size_t n;
} scratch_t;
static scratch_t g_acc, g_buf, g_tmp, g_wk, g_sp;

/* The room's edges for the last seed, clutter and bays: the frames of a
 * video mostly see the same bays, so their shapes are resolved into tiles
 * once (the bays in view change every dozen frames or so at full yaw). */
static struct {
    int valid;
    uint64_t seed;
    double clutter;
    int64_t kmin, kmax;
    double decor;
    sw_shapes_t sh;
    edges_t E;
    int *bars, nbars; /* rails, back to front */
    sw_polys_t dec;   /* decor, back to front */
} g_room;

static double *scratch(scratch_t *s, size_t n)
{
    if (n > s->n) {
        double *nv = realloc(s->v, n * sizeof *nv);
        if (!nv)
            return NULL;
        s->v = nv;
        s->n = n;
    }
    return s->v;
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
    o->decor = 0.0;
    o->shift_y = 0.0;
    o->over = NULL;
    o->nover = 0;
    o->bare = 0;
}

int scene_pixel_to_world(const scene_opts_t *o, double col, double row,
                         double *wx, double *wy)
{
    sw_geom_t g;
    double x, y;
    if (!sw_geom_ok(o) || !wx || !wy || !isfinite(col) || !isfinite(row))
        return -1;
    sw_make_geom(o, &g);
    x = col - 0.5 * o->width;
    y = 0.5 * o->height - row;
    *wx = o->shift + x * g.ax + y * g.bx;
    *wy = x * g.ay + y * g.by + o->shift_y;
    return 0;
}

/* 1 4 6 4 1 / 16 along a row of n of src into dst, ends clamped
 * (sw_blur_line's arithmetic) */
static HOT_INLINE void blur_row_to(const double *src, double *dst, int n, double *tmp)
{
    int i;
    if (n < 5) {
        memcpy(dst, src, (size_t)n * sizeof *src);
        sw_blur_line(dst, 1, n, tmp);
        return;
    }
    dst[0] = (src[0] + 4.0 * src[0] + 6.0 * src[0] + 4.0 * src[1] + src[2]) * (1.0 / 16.0);
    dst[1] = (src[0] + 4.0 * src[0] + 6.0 * src[1] + 4.0 * src[2] + src[3]) * (1.0 / 16.0);
    for (i = 2; i < n - 2; i++)
        dst[i] = (src[i - 2] + 4.0 * src[i - 1] + 6.0 * src[i] + 4.0 * src[i + 1] + src[i + 2]) *
                 (1.0 / 16.0);
    dst[n - 2] = (src[n - 4] + 4.0 * src[n - 3] + 6.0 * src[n - 2] + 4.0 * src[n - 1] +
                  src[n - 1]) * (1.0 / 16.0);
    dst[n - 1] = (src[n - 3] + 4.0 * src[n - 2] + 6.0 * src[n - 1] + 4.0 * src[n - 1] +
                  src[n - 1]) * (1.0 / 16.0);
}

HOT_AVX2 int scene_render_rows(const scene_opts_t *o, int row0, int nrows, uint8_t *img, size_t stride)
{
    sw_geom_t g;
    xform_t X;
    raster_t R;
    edges_t E = {NULL, 0, 0};
    sw_tablet_t tb;
    oct_t oc[3];
    int noct = 0, W, H, rb0, rb1, nb, r, c, i, rc = -1, room, hnext = 0;
    double half_diag, xmin, xmax, *buf, *tmp, *wxs, *wys, *tex, *vrow, *wk, *zs, *kx, *ky, *kv, *colx, *coly, *ring;
    octw_t ow;
    uint64_t tseed, nseed;

    if (!sw_opts_ok(o) || !img || stride < (size_t)o->width || row0 < 0 || nrows < 1 ||
        row0 > o->height - nrows)
        return -1;
    if (!nz_ready)
        nz_init();
    W = o->width;
    H = o->height;
    sw_make_geom(o, &g);
    make_xform(o, &g, &X);
    room = o->kind == SCENE_ROOM;
    memset(&tb, 0, sizeof tb);
    memset(oc, 0, sizeof oc);
    /* the rows drawn: the asked ones and 2 more each side for the blur */
    rb0 = row0 - 2 < 0 ? 0 : row0 - 2;
    rb1 = row0 + nrows + 2 > H ? H : row0 + nrows + 2;
    nb = rb1 - rb0;
    half_diag = 0.5 * sqrt((double)W * W + (double)H * H) * g.p;
    xmin = o->shift - half_diag - g.p;
    xmax = o->shift + half_diag + g.p;

    R.W = W;
    R.H = H;
    R.rb0 = rb0;
    R.rb1 = rb1;
    R.astr = W + 2;
    R.acc = scratch(&g_acc, (size_t)nb * (size_t)R.astr);
    buf = scratch(&g_buf, (size_t)nb * (size_t)W);
    tmp = scratch(&g_tmp, (size_t)(W > H ? W : H) * 5);
    wk = scratch(&g_wk, (size_t)W * 15 + 8);
    R.sp = NULL;
    R.spbuf = (int *)(void *)scratch(&g_sp, ((size_t)nb * SP_STRIDE + 1) / 2);
    if (!R.acc || !buf || !tmp || !wk || !R.spbuf)
        goto out;
    ow.sx = wk;
    ow.sy = wk + W;
    zs = wk + 2 * W;
    ow.iu = (int *)(void *)(wk + 3 * W);
    ow.iv = (int *)(void *)(wk + 4 * W);
    kx = wk + 5 * W;
    ky = kx + W + 2;
    kv = ky + W + 2;
    colx = kv + W + 2;
    coly = colx + W;
    ring = coly + W;
    for (c = 0; c < W; c++) { /* the columns' part of the pixel centres' world points */
        double xc = (double)c + 0.5 - 0.5 * W;
        colx[c] = o->shift + xc * g.ax;
        coly[c] = xc * g.ay;
    }
    memset(R.acc, 0, (size_t)nb * (size_t)R.astr * sizeof *R.acc);

    /* 1. geometry: exact pixel areas (bare: none, the wall's luma below) */
    if (room && o->bare) {
    } else if (room) {
        int64_t kmin, kmax;
        sw_room_bays(xmin, xmax, &kmin, &kmax);
        if (!g_room.valid || g_room.seed != o->seed || g_room.clutter != o->clutter ||
            g_room.kmin != kmin || g_room.kmax != kmax || g_room.decor != o->decor) {
            free(g_room.E.v);
            free(g_room.sh.v);
            free(g_room.bars);
            free(g_room.dec.v);
            memset(&g_room, 0, sizeof g_room);
            if (sw_room_shapes(&g_room.sh, o->seed, o->clutter, kmin, kmax) ||
                room_edges(&g_room.E, &g_room.sh, kmin, kmax, &g_room.bars, &g_room.nbars) ||
                sw_room_decor(&g_room.dec, o->seed, o->decor, kmin, kmax))
                goto out;
            g_room.seed = o->seed;
            g_room.clutter = o->clutter;
            g_room.decor = o->decor;
            g_room.kmin = kmin;
            g_room.kmax = kmax;
            g_room.valid = 1;
        }
        raster_edges(&R, &X, &g_room.E);
    } else {
        if (sw_tablet_build(&tb, o->seed, half_diag, xmin, xmax) || tablet_edges(&E, &tb))
            goto out;
        raster_edges(&R, &X, &E);
    }
    /* the running sums along the rows, four rows at a time (independent
     * chains of additions the CPU overlaps; each row's sum in its order);
     * bare: no edges, the sums of zeros are the wall's luma itself */
    if (room && o->bare)
        for (c = 0; c < nb * W; c++)
            buf[c] = SW_WALL_L;
    for (r = 0; r < nb && !(room && o->bare); r++) {
        const double v0 = room ? (o->bare ? SW_WALL_L : 0.0) : SW_DESK_L;
        if (r + 4 <= nb) {
            const double *a0 = R.acc + (long)r * R.astr, *a1 = a0 + R.astr, *a2 = a1 + R.astr,
                         *a3 = a2 + R.astr;
            double *d0 = buf + (long)r * W, *d1 = d0 + W, *d2 = d1 + W, *d3 = d2 + W;
            double s0 = v0, s1 = v0, s2 = v0, s3 = v0;
            for (c = 0; c < W; c++) {
                s0 += a0[c];
                s1 += a1[c];
                s2 += a2[c];
                s3 += a3[c];
                d0[c] = s0;
                d1[c] = s1;
                d2[c] = s2;
                d3[c] = s3;
            }
            r += 3;
        } else {
            const double *a = R.acc + (long)r * R.astr;
            double *d = buf + (long)r * W, v = v0;
            for (c = 0; c < W; c++) {
                v += a[c];
                d[c] = v;
            }
        }
    }
    for (i = 0; room && !o->bare && i < g_room.nbars; i++)
        draw_bar(&R, &X, &g_room.sh.v[g_room.bars[i]], buf);
    for (i = 0; room && !o->bare && i < g_room.dec.n; i++) {
        const sw_poly_t *p = &g_room.dec.v[i];
        double px[SW_POLY_MAX], py[SW_POLY_MAX];
        int k;
        if (p->x1 < xmin || p->x0 > xmax)
            continue;
        for (k = 0; k < p->n; k++)
            to_pixel(&X, p->x[k], p->y[k], &px[k], &py[k]);
        draw_poly(&R, px, py, p->n, p->luma, buf);
    }
    for (i = 0; i < o->nover; i++) { /* overlays, image coordinates */
        const scene_poly_t *p = &o->over[i];
        double px[SCENE_POLY_MAX], py[SCENE_POLY_MAX];
        int k;
        if (p->n == 0) {
            if (draw_text(&R, p, buf))
                goto out;
            continue;
        }
        for (k = 0; k < p->n; k++) {
            px[k] = 0.5 * W + p->x[k];
            py[k] = 0.5 * H - p->y[k];
        }
        draw_poly(&R, px, py, p->n, p->luma, buf);
    }

    /* 2. lens blur, 1 4 6 4 1 / 16 along rows, then (row by row in step 3)
     * along columns, edges clamped at the image's borders; the band's extra
     * rows absorb the rest */
    /* (the row blur is done in the row loop below, into a ring of the 5
     * rows the column blur of a row reads, while they are in cache) */

    /* 3. texture, noise, rounding, for the asked rows */
    wxs = tmp + (W > H ? W : H);
    wys = wxs + (W > H ? W : H);
    tex = wys + (W > H ? W : H);
    vrow = tex + (W > H ? W : H);
    tseed = sw_texture_seed(o);
    nseed = sw_noise_seed(o);
    {
        double wx0 = 1e300, wx1 = -1e300, wy0 = 1e300, wy1 = -1e300;
        for (i = 0; i < 4; i++) { /* world box of the pixel centres */
            double xc = (i & 1 ? (double)W - 0.5 : 0.5) - 0.5 * W;
            double yc = 0.5 * H - ((i & 2 ? (double)(row0 + nrows - 1) : (double)row0) + 0.5);
            double wx = o->shift + xc * g.ax + yc * g.bx, wy = xc * g.ay + yc * g.by + o->shift_y;
            wx0 = wx < wx0 ? wx : wx0;
            wx1 = wx > wx1 ? wx : wx1;
            wy0 = wy < wy0 ? wy : wy0;
            wy1 = wy > wy1 ? wy : wy1;
        }
        if (room) {
            if (oct_init(&oc[noct++], 0, tseed, 16.0, 16.0, wx0, wx1, wy0, wy1) ||
                oct_init(&oc[noct++], 1, tseed ^ 0x1111ULL, 1.5, 1.5, wx0, wx1, wy0, wy1) ||
                oct_init(&oc[noct++], 2, tseed ^ 0x2222ULL, 25.0, 8.0, wx0, wx1, wy0,
                         wy1 < SW_FLOOR_Y ? wy1 : SW_FLOOR_Y))
                goto out;
        } else if (oct_init(&oc[noct++], 3, tseed, 120.0, 120.0, wx0, wx1, wy0, wy1) ||
                   oct_init(&oc[noct++], 4, tseed ^ 0x3333ULL, 1.2, 1.2, wx0, wx1, wy0, wy1) ||
                   oct_init(&oc[noct++], 5, tseed ^ 0x4444ULL, 30.0, 30.0, wx0, wx1, wy0, wy1)) {
            goto out;
        }
    }
    for (r = row0; r < row0 + nrows; r++) {
        uint8_t *row = img + (size_t)(r - row0) * stride;
        const double *brow = vrow;
        double yc = 0.5 * H - ((double)r + 0.5);
        uint64_t pix = (uint64_t)r * (uint64_t)W, h = 0;
        int rr = r - rb0;
        {
            int need = rr + 2 > nb - 1 ? nb - 1 : rr + 2;
            const double *pa, *pb, *pc, *pd, *pe;
            for (; hnext <= need; hnext++) /* band rows are row-blurred in order, once */
                blur_row_to(buf + (long)hnext * W, ring + (long)(hnext % 5) * W, W, tmp);
            pa = ring + (long)((rr - 2 < 0 ? 0 : rr - 2) % 5) * W;
            pb = ring + (long)((rr - 1 < 0 ? 0 : rr - 1) % 5) * W;
            pc = ring + (long)(rr % 5) * W;
            pd = ring + (long)((rr + 1 > nb - 1 ? nb - 1 : rr + 1) % 5) * W;
            pe = ring + (long)((rr + 2 > nb - 1 ? nb - 1 : rr + 2) % 5) * W;
            for (c = 0; c < W; c++)
                vrow[c] = (pa[c] + 4.0 * pb[c] + 6.0 * pc[c] + 4.0 * pd[c] + pe[c]) * (1.0 / 16.0);
        }
        /* world points of the pixel centres, then one octave at a time
         * (independent iterations the CPU can overlap) */
        if (o->shift_y != 0.0) {
            const double sy = o->shift_y;
            for (c = 0; c < W; c++) { /* shift + xc ax + yc bx, xc ay + yc by + shift_y */
                double y = coly[c] + yc * g.by;
                wxs[c] = colx[c] + yc * g.bx;
                wys[c] = y + sy;
            }
        } else {
            for (c = 0; c < W; c++) {
                wxs[c] = colx[c] + yc * g.bx;
                wys[c] = coly[c] + yc * g.by;
            }
        }
        if (room) {
            int f0 = 0, f1 = W;
            coarse_row(&oc[1], 8.0, wxs, wys, W, tex, &ow, kx, ky, kv);
            oct_add_row(&oc[0], 4.0, wxs, wys, 0, W, HUGE_VAL, tex, &ow);
            /* the floor's pixels: wys is monotonic along the row (an
             * exact step in xc times a constant, plus constants: rounding
             * is monotonic), so they are one run, found by bisection */
            if (!(wys[0] < SW_FLOOR_Y) && !(wys[W - 1] < SW_FLOOR_Y)) {
                f1 = 0;
            } else if (!(wys[0] < SW_FLOOR_Y)) { /* a suffix: first floor pixel */
                int lo = 0, hi = W - 1;
                while (hi - lo > 1) {
                    int mid = lo + (hi - lo) / 2;
                    if (wys[mid] < SW_FLOOR_Y)
                        hi = mid;
                    else
                        lo = mid;
                }
                f0 = hi;
            } else if (!(wys[W - 1] < SW_FLOOR_Y)) { /* a prefix: last floor pixel */
                int lo = 0, hi = W - 1;
                while (hi - lo > 1) {
                    int mid = lo + (hi - lo) / 2;
                    if (wys[mid] < SW_FLOOR_Y)
                        lo = mid;
                    else
                        hi = mid;
                }
                f1 = lo + 1;
            }
            if (f0 < f1 && !o->bare)
                oct_add_row(&oc[2], 5.0, wxs, wys, f0, f1, SW_FLOOR_Y, tex, &ow);
        } else {
            coarse_row(&oc[1], 6.0, wxs, wys, W, tex, &ow, kx, ky, kv);
            for (c = 0; c < W; c++)
                tex[c] += 2.0 * oct_eval(&oc[0], wxs[c], wys[c]);
            for (c = 0; c < W; c++) {
                double wx = wxs[c], wy = wys[c];
                double lx = wx - floor((wx + 0.5 * tb.period) / tb.period) * tb.period;
                if (fabs(lx) > tb.hw || fabs(wy) > tb.hh)
                    tex[c] += 5.0 * oct_eval(&oc[2], wx, wy);
            }
        }
        /* floor(v + 0.5) clamped to 0..255 (truncation is floor here):
         * v <= -0.5 gives 0 and v >= 254.5 gives 255 either way */
        if (o->noise > 0.0) { /* pixel i: draw i % 5 of hash i / 5 */
            const double ns = o->noise;
            unsigned k = (unsigned)(pix % NZ_PER_HASH);
            uint64_t q = pix / NZ_PER_HASH;
            c = 0;
            if (k != 0) { /* the rest of the hash the row starts in */
                h = nz_mix(nseed + q++);
                for (; k < NZ_PER_HASH && c < W; k++)
                    zs[c++] = nz_d[(h >> (NZ_BITS * k)) & NZ_MASK];
            }
            for (; c + NZ_PER_HASH <= W; c += NZ_PER_HASH) {
                h = nz_mix(nseed + q++);
                zs[c] = nz_d[h & NZ_MASK];
                zs[c + 1] = nz_d[(h >> NZ_BITS) & NZ_MASK];
                zs[c + 2] = nz_d[(h >> (2 * NZ_BITS)) & NZ_MASK];
                zs[c + 3] = nz_d[(h >> (3 * NZ_BITS)) & NZ_MASK];
                zs[c + 4] = nz_d[(h >> (4 * NZ_BITS)) & NZ_MASK];
            }
            if (c < W) {
                h = nz_mix(nseed + q);
                for (k = 0; c < W; k++)
                    zs[c++] = nz_d[(h >> (NZ_BITS * k)) & NZ_MASK];
            }
            for (c = 0; c < W; c++) {
                double v = brow[c] + tex[c];
                v += ns * zs[c];
                v = v < -0.5 ? -0.5 : v;
                v = v > 254.5 ? 254.5 : v;
                row[c] = (uint8_t)(int)(v + 0.5);
            }
        } else {
            for (c = 0; c < W; c++) {
                double v = brow[c] + tex[c];
                v = v < -0.5 ? -0.5 : v;
                v = v > 254.5 ? 254.5 : v;
                row[c] = (uint8_t)(int)(v + 0.5);
            }
        }
    }
    rc = 0;
out:
    for (i = 0; i < noct; i++)
        free(oc[i].lat);
    free(E.v);
    sw_tablet_free(&tb);
    return rc;
}

int scene_render(const scene_opts_t *o, uint8_t *img, size_t stride)
{
    if (!o)
        return -1;
    return scene_render_rows(o, 0, o->height, img, stride);
}
