/*
 * The paper's room in perspective (room3d.h; docs/scene.md, "The
 * perspective room"): the room's faces, built once per ride, and per frame
 * their projection, near-plane clipping and back-to-front order.
 */
#include "room3d.h"

#include <math.h>
#include "dmath.h"
#include <stdlib.h>
#include <string.h>

#include "scene_world.h"

/* ---- building the room ----------------------------------------------- */

/* the light's direction for the furniture's shading (unit, from above and
 * the Z = 6 side) */
static const double light_dir[3] = {0.27, 0.86, 0.43};

static room3d_face_t *add_face(room3d_t *rm, int obj, int cull, double luma, int n,
                               const double (*p)[3])
{
    room3d_face_t *f;
    int i, k;
    if (rm->nface >= ROOM3D_MAX_FACES)
        return NULL;
    f = &rm->face[rm->nface++];
    memset(f, 0, sizeof *f);
    f->n = n;
    f->obj = obj;
    f->cull = cull;
    f->luma = luma;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) {
            f->p[i][k] = p[i][k];
            f->c[k] += p[i][k] / n;
        }
    return f;
}

/* a rectangle on the plane axis = at (0: X, 1: Y, 2: Z), spanning
 * [a0, a1] x [b0, b1] in the other two axes (in X, Y, Z order) */
static void add_rect(room3d_t *rm, int axis, double at, double a0, double a1, double b0,
                     double b1, double luma)
{
    double p[4][3];
    int ia = axis == 0 ? 1 : 0, ib = axis == 2 ? 1 : 2, i;
    const double a[4] = {a0, a1, a1, a0}, b[4] = {b0, b0, b1, b1};
    for (i = 0; i < 4; i++) {
        p[i][axis] = at;
        p[i][ia] = a[i];
        p[i][ib] = b[i];
    }
    add_face(rm, 0, 0, luma, 4, (const double(*)[3])p);
}

/* a box of furniture object obj: local extents u (along), y (up), w
 * (across) about the object's origin (cx, cz) turned by yaw (rad, about Y),
 * base luma shaded per face by light_dir */
static void add_box(room3d_t *rm, int obj, double cx, double cz, double yaw, double u0,
                    double u1, double y0, double y1, double w0, double w1, double luma)
{
    static const int fv[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 2, 6, 4},
                                 {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}};
    /* outward normals in local (u, y, w) of the faces above: -w, +w, -y, +y, -u, +u */
    static const double fn[6][3] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0},
                                    {0, 1, 0},  {-1, 0, 0}, {1, 0, 0}};
    double v[8][3], cs = dm_cos(yaw), sn = dm_sin(yaw);
    int i, k;
    for (i = 0; i < 8; i++) { /* vertex i: y from bit 0, u from bit 1, w from bit 2 */
        double u = (i & 2) ? u1 : u0, y = (i & 1) ? y1 : y0, w = (i & 4) ? w1 : w0;
        v[i][0] = cx + u * cs + w * sn;
        v[i][1] = y;
        v[i][2] = cz - u * sn + w * cs;
    }
    for (k = 0; k < 6; k++) {
        double p[4][3], n[3], d;
        room3d_face_t *f;
        for (i = 0; i < 4; i++)
            memcpy(p[i], v[fv[k][i]], sizeof p[i]);
        n[0] = fn[k][0] * cs + fn[k][2] * sn;
        n[1] = fn[k][1];
        n[2] = -fn[k][0] * sn + fn[k][2] * cs;
        d = n[0] * light_dir[0] + n[1] * light_dir[1] + n[2] * light_dir[2];
        f = add_face(rm, obj, 1, luma * (0.62 + 0.38 * (d > 0 ? d : 0)), 4,
                     (const double(*)[3])p);
        if (f)
            memcpy(f->nrm, n, sizeof n);
    }
}

static int new_obj(room3d_t *rm, double cx, double cy, double cz)
{
    if (rm->nobj >= ROOM3D_MAX_OBJS)
        return -1;
    rm->nobj++;
    rm->obj_c[rm->nobj][0] = cx;
    rm->obj_c[rm->nobj][1] = cy;
    rm->obj_c[rm->nobj][2] = cz;
    return rm->nobj;
}

/* a seminar table (1.2 x 0.45 m, top at 0.72 m, four legs) */
static void add_table(room3d_t *rm, double cx, double cz, double yaw, double luma)
{
    const double hu = 0.6, hw = 0.225, ins = 0.05, lg = 0.02;
    int obj = new_obj(rm, cx, 0.36, cz), i;
    if (obj < 0)
        return;
    add_box(rm, obj, cx, cz, yaw, -hu, hu, 0.69, 0.72, -hw, hw, luma);
    for (i = 0; i < 4; i++) {
        double u = (i & 1) ? hu - ins : -hu + ins, w = (i & 2) ? hw - ins : -hw + ins;
        add_box(rm, obj, cx, cz, yaw, u - lg, u + lg, 0.0, 0.69, w - lg, w + lg, 60.0);
    }
}

/* a chair (seat 0.42 m square at 0.45 m, back rest to 0.85 m at -u) */
static void add_chair(room3d_t *rm, double cx, double cz, double yaw, double luma)
{
    const double h = 0.21, lg = 0.0125;
    int obj = new_obj(rm, cx, 0.42, cz), i;
    if (obj < 0)
        return;
    add_box(rm, obj, cx, cz, yaw, -h, h, 0.42, 0.45, -h, h, luma);
    add_box(rm, obj, cx, cz, yaw, -h, -h + 0.02, 0.55, 0.85, -h, h, luma);
    for (i = 0; i < 4; i++) {
        double u = (i & 1) ? h - lg : -h + lg, w = (i & 2) ? h - lg : -h + lg;
        add_box(rm, obj, cx, cz, yaw, u - lg, u + lg, 0.0, (i & 1) ? 0.42 : 0.85, w - lg,
                w + lg, 55.0);
    }
}

/* a whiteboard (1.8 x 1.22 m) with the A0 MISC poster (0.841 x 1.189 m,
 * portrait: 11 rows of text under a title) on the end wall X = x */
static void add_board(room3d_t *rm, double x, sw_rng_t *g)
{
    const double zc = 0.5 * ROOM3D_WID;
    int i;
    add_rect(rm, 0, x, 0.80, 2.08, zc - 0.92, zc + 0.92, 150.0); /* aluminium frame */
    add_rect(rm, 0, x, 0.83, 2.05, zc - 0.89, zc + 0.89, 228.0); /* the board */
    add_rect(rm, 0, x, 0.80, 0.83, zc - 0.85, zc + 0.85, 120.0); /* marker tray */
    add_rect(rm, 0, x, 0.85, 2.039, zc - 0.4205, zc + 0.4205, 212.0); /* the poster */
    add_rect(rm, 0, x, 1.90, 1.98, zc - 0.34, zc + 0.34, 60.0);      /* its title */
    for (i = 0; i < 11; i++) { /* MISC 0 .. 10, top to bottom */
        double y = 1.83 - 0.082 * i, w = 0.25 + 0.40 * sw_rng_u(g);
        add_rect(rm, 0, x, y - 0.035, y, zc - 0.36, zc - 0.36 + w, 80.0);
    }
}

/* a window (1.6 x 1.2 m, sill at 0.9 m) centred at X = xc on the side wall
 * Z = z: frame, two panes of daylight, the mullion between them */
static void add_window(room3d_t *rm, double z, double xc)
{
    add_rect(rm, 2, z, xc - 0.85, xc + 0.85, 0.85, 2.15, 128.0);
    add_rect(rm, 2, z, xc - 0.78, xc - 0.03, 0.92, 2.08, 218.0);
    add_rect(rm, 2, z, xc + 0.03, xc + 0.78, 0.92, 2.08, 218.0);
}

/* a door (0.9 x 2.0 m leaf in a frame, handle) on the side wall Z = z */
static void add_door(room3d_t *rm, double z, double x0)
{
    add_rect(rm, 2, z, x0 - 0.05, x0 + 0.95, 0.0, 2.05, 110.0);
    add_rect(rm, 2, z, x0, x0 + 0.9, 0.0, 2.0, 145.0);
    add_rect(rm, 2, z, x0 + 0.72, x0 + 0.84, 0.98, 1.01, 55.0);
}

void room3d_build(room3d_t *rm, uint64_t seed)
{
    const double L = ROOM3D_LEN, Wd = ROOM3D_WID, Hc = ROOM3D_HGT, sk = 0.08;
    sw_rng_t g;
    int i, j, side;
    memset(rm, 0, sizeof *rm);
    sw_rng_seed2(&g, seed, 0x524F4F4D3344ULL, 0);
    /* the shell: floor, ceiling, walls (a convex box: from inside, each
     * ray meets one face, so their order does not matter) */
    add_rect(rm, 1, 0.0, 0.0, L, 0.0, Wd, 104.0);
    add_rect(rm, 1, Hc, 0.0, L, 0.0, Wd, 196.0);
    add_rect(rm, 0, 0.0, 0.0, Hc, 0.0, Wd, 172.0);
    add_rect(rm, 0, L, 0.0, Hc, 0.0, Wd, 168.0);
    add_rect(rm, 2, 0.0, 0.0, L, 0.0, Hc, 158.0);
    add_rect(rm, 2, Wd, 0.0, L, 0.0, Hc, 164.0);
    /* carpet tiles, 0.5 m, every other one a little darker */
    for (i = 0; i < 25; i++)
        for (j = 0; j < 12; j++)
            if ((i + j) % 2)
                add_rect(rm, 1, 0.0, 0.5 * i, 0.5 * i + 0.5, 0.5 * j, 0.5 * j + 0.5, 97.0);
    /* skirting */
    add_rect(rm, 0, 0.0, 0.0, sk, 0.0, Wd, 74.0);
    add_rect(rm, 0, L, 0.0, sk, 0.0, Wd, 74.0);
    add_rect(rm, 2, 0.0, 0.0, L, 0.0, sk, 74.0);
    add_rect(rm, 2, Wd, 0.0, L, 0.0, sk, 74.0);
    /* ceiling light panels, 1.2 x 0.3 m, two rows of four */
    for (i = 0; i < 4; i++)
        for (j = 0; j < 2; j++) {
            double x = 1.75 + 3.0 * i, z = 2.0 + 2.0 * j;
            add_rect(rm, 1, Hc, x - 0.6, x + 0.6, z - 0.15, z + 0.15, 250.0);
        }
    add_door(rm, 0.0, 10.6);
    add_door(rm, Wd, 1.0);
    for (i = 0; i < 3; i++)
        add_window(rm, Wd, 3.6 + 3.0 * i);
    add_board(rm, 0.0, &g);
    add_board(rm, L, &g);
    /* furniture along the side walls, out of the slalom's band (Z 1.45 ..
     * 4.55 with the chair's width): per side three tables at seeded angles,
     * each with two chairs turned any way */
    for (side = 0; side < 2; side++) {
        double zc = side ? Wd - 0.75 : 0.75;
        for (i = 0; i < 3; i++) {
            double x = 2.4 + 3.8 * i + 0.6 * (sw_rng_u(&g) - 0.5);
            double yaw = (sw_rng_u(&g) - 0.5) * SCENE_PI;
            add_table(rm, x, zc + 0.1 * (sw_rng_u(&g) - 0.5), yaw, 178.0 + 14.0 * sw_rng_u(&g));
            for (j = 0; j < 2; j++) {
                double xc = x + (j ? 1.05 : -1.05) + 0.2 * (sw_rng_u(&g) - 0.5);
                double zz = zc + 0.3 * (sw_rng_u(&g) - 0.5);
                add_chair(rm, xc, zz, 2.0 * SCENE_PI * sw_rng_u(&g), 62.0 + 20.0 * sw_rng_u(&g));
            }
        }
    }
}

/* ---- one frame --------------------------------------------------------- */

static void rot_of(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z);
    R[1] = 2 * (x * y - w * z);
    R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);
    R[4] = 1 - 2 * (x * x + z * z);
    R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);
    R[7] = 2 * (y * z + w * x);
    R[8] = 1 - 2 * (x * x + y * y);
}

/* p = R^T (P - eye) */
static void to_cam(const double R[9], const double eye[3], const double P[3], double p[3])
{
    double d0 = P[0] - eye[0], d1 = P[1] - eye[1], d2 = P[2] - eye[2];
    p[0] = R[0] * d0 + R[3] * d1 + R[6] * d2;
    p[1] = R[1] * d0 + R[4] * d1 + R[7] * d2;
    p[2] = R[2] * d0 + R[5] * d1 + R[8] * d2;
}

int room3d_project(const double eye[3], const double q[4], double f, const double P[3],
                   double *x, double *y)
{
    double R[9], p[3];
    rot_of(q, R);
    to_cam(R, eye, P, p);
    if (!(-p[2] >= ROOM3D_NEAR))
        return -1;
    *x = f * p[0] / -p[2];
    *y = f * p[1] / -p[2];
    return 0;
}

typedef struct {
    int face;
    double od, fd; /* squared distances of its object's centre and its centroid */
} ord_t;

/* p is drawn before q: its object farther, then the face farther, then
 * the lower face index (a total order: the sorted list is the same
 * whatever the algorithm) */
static int ord_before(const ord_t *p, const ord_t *q)
{
    if (p->od != q->od)
        return p->od > q->od;
    if (p->fd != q->fd)
        return p->fd > q->fd;
    return p->face < q->face;
}

static double dist2(const double a[3], const double b[3])
{
    double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return x * x + y * y + z * z;
}

/* clip, project and append face f: 1 if appended */
static int emit(const room3d_face_t *f, const double R[9], const double eye[3], double fpx,
                double hw, double hh, scene_poly_t *o)
{
    double c[ROOM3D_FACE_V][3], cx[ROOM3D_FACE_V + 2][3];
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    int i, m = 0, nin = 0;
    for (i = 0; i < f->n; i++) {
        to_cam(R, eye, f->p[i], c[i]);
        nin += -c[i][2] >= ROOM3D_NEAR;
    }
    if (nin == 0)
        return 0;
    for (i = 0; i < f->n; i++) { /* Sutherland-Hodgman at depth ROOM3D_NEAR */
        const double *a = c[i], *b = c[(i + 1) % f->n];
        double da = -a[2] - ROOM3D_NEAR, db = -b[2] - ROOM3D_NEAR;
        if (da >= 0)
            memcpy(cx[m++], a, sizeof cx[0]);
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            int k;
            for (k = 0; k < 3; k++)
                cx[m][k] = a[k] + t * (b[k] - a[k]);
            m++;
        }
    }
    if (m < 3)
        return 0;
    memset(o, 0, sizeof *o);
    o->n = m;
    o->luma = f->luma;
    for (i = 0; i < m; i++) {
        double d = -cx[i][2];
        o->x[i] = fpx * cx[i][0] / d;
        o->y[i] = fpx * cx[i][1] / d;
        x0 = o->x[i] < x0 ? o->x[i] : x0;
        x1 = o->x[i] > x1 ? o->x[i] : x1;
        y0 = o->y[i] < y0 ? o->y[i] : y0;
        y1 = o->y[i] > y1 ? o->y[i] : y1;
    }
    return !(x1 <= -hw || x0 >= hw || y1 <= -hh || y0 >= hh);
}

int room3d_frame(const room3d_t *rm, const double eye[3], const double q[4], double f, int W,
                 int H, scene_poly_t *out, int max)
{
    /* the faces to sort (cand, in face order), then in the last call's
     * order (prev: its sorted faces; slot: a face's cand entry + 1), so
     * that an insertion sort has little to move: the eye moves little
     * from one frame to the next */
    static ord_t cand[ROOM3D_MAX_FACES], ord[ROOM3D_MAX_FACES];
    static int prev[ROOM3D_MAX_FACES], nprev, slot[ROOM3D_MAX_FACES];
    double R[9], hw = 0.5 * W, hh = 0.5 * H;
    int i, j, n = 0, no = 0, nc = 0;
    rot_of(q, R);
    for (i = 0; i < rm->nface && n < max; i++) {
        const room3d_face_t *fc = &rm->face[i];
        if (fc->obj == 0) {
            n += emit(fc, R, eye, f, hw, hh, &out[n]);
            continue;
        }
        if (fc->cull && (eye[0] - fc->c[0]) * fc->nrm[0] + (eye[1] - fc->c[1]) * fc->nrm[1] +
                                (eye[2] - fc->c[2]) * fc->nrm[2] <= 0)
            continue;
        cand[nc].face = i;
        cand[nc].od = dist2(rm->obj_c[fc->obj], eye);
        cand[nc].fd = dist2(fc->c, eye);
        slot[i] = ++nc;
    }
    for (i = 0; i < nprev; i++) /* the last order first, */
        if (prev[i] < rm->nface && slot[prev[i]]) {
            ord[no++] = cand[slot[prev[i]] - 1];
            slot[prev[i]] = 0;
        }
    for (i = 0; i < nc; i++) /* then the new ones */
        if (slot[cand[i].face]) {
            ord[no++] = cand[i];
            slot[cand[i].face] = 0;
        }
    for (i = 1; i < no; i++) {
        ord_t t = ord[i];
        for (j = i; j > 0 && ord_before(&t, &ord[j - 1]); j--)
            ord[j] = ord[j - 1];
        ord[j] = t;
    }
    for (i = 0; i < no; i++)
        prev[i] = ord[i].face;
    nprev = no;
    for (i = 0; i < no && n < max; i++)
        n += emit(&rm->face[ord[i].face], R, eye, f, hw, hh, &out[n]);
    return n;
}
