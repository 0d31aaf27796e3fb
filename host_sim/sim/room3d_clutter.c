/*
 * Clutter for the perspective room (room3d_clutter.h; docs/scene.md,
 * "Clutter in the perspective room"): boxes of any orientation added to a
 * built room as furniture objects.
 */
#include "room3d_clutter.h"

#include <math.h>
#include <string.h>

#include "dmath.h"
#include "scene_world.h"

/* room3d.c's light for the furniture's shading (unit, from above and the
 * Z = 6 side); the same shading formula as its add_box */
static const double cl_light[3] = {0.27, 0.86, 0.43};

#define TABLE_TOP 0.72 /* m, room3d.c's table top height */

typedef struct {
    room3d_t *rm;
    sw_rng_t g;
    int added;
} cl_t;

static double U(cl_t *c, double a, double b) { return a + (b - a) * sw_rng_u(&c->g); }

static void v_set(double v[3], double x, double y, double z)
{
    v[0] = x;
    v[1] = y;
    v[2] = z;
}

static double v_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void v_cross(const double a[3], const double b[3], double o[3])
{
    double t[3];
    t[0] = a[1] * b[2] - a[2] * b[1];
    t[1] = a[2] * b[0] - a[0] * b[2];
    t[2] = a[0] * b[1] - a[1] * b[0];
    memcpy(o, t, sizeof t);
}

static void v_norm(double v[3])
{
    double n = sqrt(v_dot(v, v));
    if (n > 0) {
        v[0] /= n;
        v[1] /= n;
        v[2] /= n;
    }
}

/* o = a + s b */
static void v_madd(const double a[3], double s, const double b[3], double o[3])
{
    int k;
    for (k = 0; k < 3; k++)
        o[k] = a[k] + s * b[k];
}

/* v turned by ang (rad) about the unit axis k (Rodrigues) */
static void v_rot(double v[3], const double k[3], double ang)
{
    double c = dm_cos(ang), s = dm_sin(ang), kv[3], d = v_dot(k, v), o[3];
    int i;
    v_cross(k, v, kv);
    for (i = 0; i < 3; i++)
        o[i] = v[i] * c + kv[i] * s + k[i] * d * (1 - c);
    memcpy(v, o, sizeof o);
}

static int cl_obj(cl_t *c, const double ctr[3])
{
    room3d_t *rm = c->rm;
    if (rm->nobj >= ROOM3D_MAX_OBJS)
        return -1;
    rm->nobj++;
    memcpy(rm->obj_c[rm->nobj], ctr, sizeof rm->obj_c[0]);
    return rm->nobj;
}

/* a box of object obj: centre ctr, unit axes a[0..2] (right-handed), half
 * extents h[0..2] along them, base luma shaded per face */
static void cl_box(cl_t *c, int obj, const double ctr[3], double a[3][3],
                   const double h[3], double luma)
{
    static const int fv[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 2, 6, 4},
                                 {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}};
    /* the faces above: -a2, +a2, -a1, +a1, -a0, +a0 (vertex i: a1 from bit
     * 0, a0 from bit 1, a2 from bit 2, as room3d.c's add_box) */
    static const int fa[6] = {2, 2, 1, 1, 0, 0}, fs[6] = {-1, 1, -1, 1, -1, 1};
    double v[8][3];
    room3d_t *rm = c->rm;
    int i, k, m;
    if (obj < 0)
        return;
    for (i = 0; i < 8; i++)
        for (k = 0; k < 3; k++)
            v[i][k] = ctr[k] + ((i & 2) ? h[0] : -h[0]) * a[0][k] +
                      ((i & 1) ? h[1] : -h[1]) * a[1][k] + ((i & 4) ? h[2] : -h[2]) * a[2][k];
    { /* a beam standing on the floor: its foot's corners onto the floor, not under it */
        double ymin = 0;
        for (i = 0; i < 8; i++)
            ymin = v[i][1] < ymin ? v[i][1] : ymin;
        for (i = 0; i < 8; i++)
            v[i][1] -= ymin;
    }
    for (m = 0; m < 6; m++) {
        room3d_face_t *f;
        double n[3], d;
        if (rm->nface >= ROOM3D_MAX_FACES)
            return;
        f = &rm->face[rm->nface++];
        memset(f, 0, sizeof *f);
        f->n = 4;
        f->obj = obj;
        f->cull = 1;
        for (k = 0; k < 3; k++)
            n[k] = fs[m] * a[fa[m]][k];
        d = v_dot(n, cl_light);
        f->luma = luma * (0.62 + 0.38 * (d > 0 ? d : 0));
        for (i = 0; i < 4; i++)
            for (k = 0; k < 3; k++) {
                f->p[i][k] = v[fv[m][i]][k];
                f->c[k] += 0.25 * v[fv[m][i]][k];
            }
        memcpy(f->nrm, n, sizeof n);
        c->added++;
    }
}

/* the axes of an upright object turned by yaw about Y: a0 along, a1 up,
 * a2 across (room3d.c's u, y, w) */
static void yaw_axes(double yaw, double a[3][3])
{
    v_set(a[0], dm_cos(yaw), 0, -dm_sin(yaw));
    v_set(a[1], 0, 1, 0);
    v_set(a[2], dm_sin(yaw), 0, dm_cos(yaw));
}

/* a beam of object obj from point p to point q, cross-section t0 (along
 * the part of side perpendicular to the beam) x t2 */
static void cl_beam(cl_t *c, int obj, const double p[3], const double q[3], double t0,
                    double t2, const double side[3], double luma)
{
    double a[3][3], ctr[3], h[3], L;
    int k;
    for (k = 0; k < 3; k++) {
        a[1][k] = q[k] - p[k];
        ctr[k] = 0.5 * (p[k] + q[k]);
    }
    L = sqrt(v_dot(a[1], a[1]));
    if (L <= 0)
        return;
    v_norm(a[1]);
    v_madd(side, -v_dot(side, a[1]), a[1], a[0]);
    v_norm(a[0]);
    v_cross(a[0], a[1], a[2]);
    v_set(h, 0.5 * t0, 0.5 * L, 0.5 * t2);
    cl_box(c, obj, ctr, a, h, luma);
}

/* ---- on the tables ---------------------------------------------------- */

/* one item on a table top at (x, z), turned by yaw; mid: at the middle
 * of the table (the only place a monitor, the widest, stays on the top) */
static void table_item(cl_t *c, double x, double z, double yaw, int mid)
{
    double a[3][3], ctr[3], h[3], y0 = TABLE_TOP;
    double kind = sw_rng_u(&c->g);
    int obj;
    v_set(ctr, x, y0 + 0.2, z);
    obj = cl_obj(c, ctr);
    yaw_axes(yaw, a);
    if (kind < 0.3 && mid) { /* a monitor: foot, neck, screen tilted back 0-15 deg */
        double lu = U(c, 28, 55), tilt = U(c, 0, 0.26), p[3], q[3];
        v_set(ctr, x, y0 + 0.0075, z);
        v_set(h, 0.11, 0.0075, 0.09);
        cl_box(c, obj, ctr, a, h, lu);
        v_set(p, x, y0 + 0.015, z);
        v_set(q, x, y0 + 0.25, z);
        cl_beam(c, obj, p, q, 0.05, 0.03, a[0], lu);
        v_rot(a[1], a[0], -tilt);
        v_rot(a[2], a[0], -tilt);
        v_madd(q, 0.02, a[2], ctr);
        v_madd(ctr, 0.06, a[1], ctr);
        v_set(h, 0.5 * U(c, 0.48, 0.62), 0.5 * U(c, 0.30, 0.38), 0.015);
        cl_box(c, obj, ctr, a, h, lu);
    } else if (kind < 0.55) { /* an open laptop (also off the middle for a monitor): the lid
                                 10-40 deg past upright */
        double lu = sw_rng_u(&c->g) < 0.5 ? U(c, 140, 200) : U(c, 32, 50);
        double open = U(c, 0.17, 0.70), hw = 0.5 * U(c, 0.30, 0.36), hd = 0.5 * U(c, 0.21, 0.25);
        double hinge[3];
        v_set(ctr, x, y0 + 0.01, z);
        v_set(h, hw, 0.01, hd);
        cl_box(c, obj, ctr, a, h, lu);
        v_madd(ctr, -hd, a[2], hinge); /* the back edge (-a2) */
        hinge[1] = y0 + 0.02;
        v_rot(a[1], a[0], -open); /* the lid leans back, away from the user at +a2 */
        v_rot(a[2], a[0], -open);
        v_madd(hinge, hd, a[1], ctr);
        v_set(h, hw, hd, 0.004);
        cl_box(c, obj, ctr, a, h, lu);
    } else if (kind < 0.8) { /* binders standing, leaning 0-25 deg sideways */
        int i, n = 2 + (int)(3 * sw_rng_u(&c->g));
        double lean = U(c, 0, 0.44) * (sw_rng_u(&c->g) < 0.5 ? -1 : 1);
        double a2[3][3];
        memcpy(a2, a, sizeof a2);
        v_rot(a2[0], a[2], lean);
        v_rot(a2[1], a[2], lean);
        for (i = 0; i < n; i++) {
            double off = (i - 0.5 * (n - 1)) * 0.062 / dm_cos(lean);
            v_set(ctr, x, y0, z);
            v_madd(ctr, off, a[0], ctr);
            v_madd(ctr, 0.16, a2[1], ctr);
            v_set(h, 0.03, 0.16, 0.14);
            cl_box(c, obj, ctr, a2, h, U(c, 40, 210));
        }
    } else { /* a cardboard box, or a paper stack */
        int paper = sw_rng_u(&c->g) < 0.4;
        if (paper)
            v_set(h, 0.15, 0.5 * U(c, 0.02, 0.09), 0.105);
        else
            v_set(h, 0.5 * U(c, 0.25, 0.45), 0.5 * U(c, 0.18, 0.35), 0.5 * U(c, 0.22, 0.35));
        v_set(ctr, x, y0 + h[1], z);
        cl_box(c, obj, ctr, a, h, paper ? U(c, 215, 240) : U(c, 125, 170));
    }
}

/* the tables of room3d_build: their top faces (obj > 0, facing up, at the
 * table top's height): centre and long axis */
static int find_tables(const room3d_t *rm, double tc[][3], double tu[][3], int max)
{
    int i, n = 0;
    for (i = 0; i < rm->nface && n < max; i++) {
        const room3d_face_t *f = &rm->face[i];
        if (f->obj > 0 && f->cull && f->nrm[1] > 0.99 && fabs(f->c[1] - TABLE_TOP) < 1e-9) {
            int k;
            for (k = 0; k < 3; k++) {
                tc[n][k] = f->c[k];
                tu[n][k] = f->p[1][k] - f->p[0][k]; /* add_box's face +y: u0 -> u1 */
            }
            v_norm(tu[n]);
            n++;
        }
    }
    return n;
}

/* ---- on the floor ----------------------------------------------------- */

/* a standing person (an experimenter) with the feet about (x, z) */
static void person(cl_t *c, double x, double z)
{
    double yaw = U(c, 0, 2 * SCENE_PI), hgt = U(c, 1.55, 1.88), a[3][3];
    double hip[3], sh[3], p[3], q[3], dir[3], up[3] = {0, 1, 0};
    double lean = U(c, -0.10, 0.10), spread = U(c, 0.03, 0.20), stride = U(c, -0.15, 0.15);
    double shirt = sw_rng_u(&c->g) < 0.5 ? U(c, 35, 85) : U(c, 160, 215);
    double trous = U(c, 40, 95), skin = U(c, 115, 160);
    int obj, s;
    yaw_axes(yaw, a);
    v_set(hip, x, 0.52 * hgt, z);
    obj = cl_obj(c, hip);
    for (s = -1; s <= 1; s += 2) { /* legs: apart, one ahead */
        v_madd(hip, 0.09 * s, a[0], p);
        v_madd(p, 0.06 * s + s * 0.52 * hgt * dm_tan(spread), a[0], q);
        v_madd(q, s * stride, a[2], q);
        q[1] = 0.0;
        cl_beam(c, obj, q, p, 0.13, 0.15, a[0], trous);
    }
    /* torso leaning sideways by lean, and forward or back a little */
    memcpy(dir, up, sizeof dir);
    v_rot(dir, a[2], lean);
    v_rot(dir, a[0], U(c, -0.08, 0.08));
    v_madd(hip, 0.30 * hgt, dir, sh);
    cl_beam(c, obj, hip, sh, 0.38, 0.22, a[0], shirt);
    for (s = -1; s <= 1; s += 2) { /* arms swung 5-25 deg out, forward or back */
        double sw = U(c, 0.09, 0.44), fb = U(c, -0.5, 0.5);
        double d[3] = {0, -1, 0};
        v_madd(sh, 0.23 * s, a[0], p);
        p[1] -= 0.03;
        v_rot(d, a[2], -s * sw);
        v_rot(d, a[0], fb);
        v_madd(p, 0.36 * hgt, d, q);
        cl_beam(c, obj, p, q, 0.085, 0.09, a[0], shirt);
    }
    v_madd(sh, 0.04, dir, p); /* neck gap, then the head */
    v_madd(p, 0.13 * hgt, dir, q);
    cl_beam(c, obj, p, q, 0.17, 0.20, a[0], skin);
}

/* a camera tripod standing at (x, z): three legs splayed from its head */
static void tripod(cl_t *c, double x, double z)
{
    double top = U(c, 1.1, 1.5), r = U(c, 0.28, 0.45), t0 = U(c, 0, 2 * SCENE_PI);
    double hd[3], ft[3], a[3][3], h[3], side[3] = {0, 0, 1}, lu = U(c, 25, 45);
    int obj, k;
    v_set(hd, x, top, z);
    obj = cl_obj(c, hd);
    for (k = 0; k < 3; k++) {
        double ang = t0 + k * 2.0 * SCENE_PI / 3.0;
        v_set(ft, x + r * dm_cos(ang), 0.0, z + r * dm_sin(ang));
        v_set(side, -dm_sin(ang), 0, dm_cos(ang));
        cl_beam(c, obj, ft, hd, 0.03, 0.03, side, lu);
    }
    yaw_axes(U(c, 0, 2 * SCENE_PI), a);
    v_set(h, 0.07, 0.06, 0.11);
    hd[1] = top + 0.06;
    cl_box(c, obj, hd, a, h, lu);
}

/* a stack of one to three cardboard boxes at (x, z), each turned its own way */
static void box_stack(cl_t *c, double x, double z)
{
    double y = 0.0, a[3][3], h[3], ctr[3];
    int obj, i, n = 1 + (int)(3 * sw_rng_u(&c->g));
    v_set(ctr, x, 0.3, z);
    obj = cl_obj(c, ctr);
    for (i = 0; i < n; i++) {
        double s = 1.0 - 0.2 * i;
        yaw_axes(U(c, 0, 2 * SCENE_PI), a);
        v_set(h, s * U(c, 0.16, 0.30), U(c, 0.12, 0.25), s * U(c, 0.14, 0.25));
        v_set(ctr, x + U(c, -0.04, 0.04), y + h[1], z + U(c, -0.04, 0.04));
        cl_box(c, obj, ctr, a, h, U(c, 120, 170));
        y += 2 * h[1];
    }
}

/* a board, a framed poster or a folded table leaning on the side wall
 * Z = zw (0 or ROOM3D_WID) at X = x: its top on the wall, leaning 8-20 deg */
static void leaning_board(cl_t *c, double x, double zw)
{
    double ht = U(c, 0.8, 1.6), wd = U(c, 0.5, 0.9), lean = U(c, 0.14, 0.35);
    double a[3][3], h[3], ctr[3], in = zw > 0 ? -1.0 : 1.0;
    int obj;
    v_set(a[0], 1, 0, 0);
    v_set(a[1], 0, dm_cos(lean), -in * dm_sin(lean)); /* up and toward the wall */
    v_cross(a[0], a[1], a[2]);
    v_set(h, 0.5 * wd, 0.5 * ht, 0.012);
    v_set(ctr, x, 0.5 * ht * dm_cos(lean), zw + in * (0.5 * ht * dm_sin(lean) + 0.02));
    obj = cl_obj(c, ctr);
    cl_box(c, obj, ctr, a, h, U(c, 90, 230));
}

int room3d_clutter(room3d_t *rm, uint64_t seed, double density)
{
    /* the free places on the floor: the gaps between the table groups by
     * the side walls (Z 0.7 and 5.3; room3d_build's tables at X about 2.4,
     * 6.2, 10.0 with chairs 1.05 m either side) and the end strips beside
     * the whiteboards, all outside the slalom's band Z 1.45 .. 4.55 and
     * X 0.95 .. 11.55 */
    static const double spot[][2] = {{0.7, 0.75},  {4.3, 0.75},  {8.1, 0.75},  {11.8, 0.75},
                                     {0.7, 5.25},  {4.3, 5.25},  {8.1, 5.25},  {11.8, 5.25},
                                     {0.5, 1.75},  {0.5, 4.25},  {12.0, 1.75}, {12.0, 4.25}};
    static const double gap_x[4] = {0.7, 4.3, 8.1, 11.8};
    double tc[16][3], tu[16][3];
    cl_t c;
    int i, j, nt;
    if (density <= 0)
        return 0;
    if (density > ROOM3D_CLUTTER_MAX)
        density = ROOM3D_CLUTTER_MAX;
    memset(&c, 0, sizeof c);
    c.rm = rm;
    sw_rng_seed2(&c.g, seed, 0x434C55545452ULL, 0);
    nt = find_tables(rm, tc, tu, 16);
    for (i = 0; i < nt; i++) { /* up to three items a table, at three slots along it */
        int n = (int)floor(2.0 * density + sw_rng_u(&c.g)), slot[3] = {0, 1, 2};
        double w[3];
        v_cross(tu[i], (const double[3]){0, 1, 0}, w);
        n = n > 3 ? 3 : n;
        for (j = 2; j > 0; j--) { /* shuffle the slots */
            int k = (int)((j + 1) * sw_rng_u(&c.g)), t = slot[j];
            slot[j] = slot[k];
            slot[k] = t;
        }
        for (j = 0; j < n; j++) {
            double s = 0.3 * (slot[j] - 1) + U(&c, -0.03, 0.03), t = U(&c, -0.06, 0.06);
            double x = tc[i][0] + s * tu[i][0] + t * w[0];
            double z = tc[i][2] + s * tu[i][2] + t * w[2];
            table_item(&c, x, z, U(&c, 0, 2 * SCENE_PI), slot[j] == 1);
        }
    }
    for (i = 0; i < (int)(sizeof spot / sizeof spot[0]); i++) {
        /* half an item a spot per unit of density, two at most (side by side) */
        int n = (int)floor(0.5 * density + sw_rng_u(&c.g));
        n = n > 2 ? 2 : n;
        for (j = 0; j < n; j++) {
            double k = sw_rng_u(&c.g), off = n == 2 ? (j ? 0.22 : -0.22) : 0.0;
            double x = spot[i][0] + (i < 8 ? off : 0.0) + U(&c, -0.05, 0.05);
            double z = spot[i][1] + (i < 8 ? 0.0 : off) + U(&c, -0.05, 0.05);
            if (i < 8 && k < 0.4) /* (the end strips' spots: boxes only, by the wall) */
                person(&c, x, z);
            else if (i < 8 && k < 0.6)
                tripod(&c, x, z);
            else
                box_stack(&c, x, z);
        }
    }
    for (i = 0; i < 8; i++) /* boards leaning on the side walls in the gaps */
        if (sw_rng_u(&c.g) < 0.4 * density)
            leaning_board(&c, gap_x[i % 4] + U(&c, -0.1, 0.1), i < 4 ? 0.0 : ROOM3D_WID);
    return c.added;
}
