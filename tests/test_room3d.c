/*
 * The perspective room of ridegen --room paper (host_sim/sim/room3d.h,
 * docs/scene.md "The perspective room"): the chair's place on the slalom
 * (ridegen's path_pos, integrated from its heading), the camera model of
 * room3d_project against the head attitude's own rotation and gravity,
 * world verticals vertical in the image at zero roll and pitch, the
 * furniture out of the slalom's band, determinism, and scene.c's bare room;
 * the clutter of --room-clutter (room3d_clutter.h): nothing at density 0,
 * seeded, in the room and out of the band, and an edge histogram (Algorithm
 * 1's bins 30..150) less peaked than the bare room's.
 * ridegen.c is included whole (its main renamed) to reach its statics.
 */
#define main ridegen_main
#include "../host_sim/tools/ridegen.c"
#undef main

#include "../host_sim/sim/scene_world.h"
#include "harness.h"

/* scene.c's bare wall of 320 x 128, no noise, with the n overlays over */
static void bare_view(scene_opts_t *so, const scene_poly_t *over, int n)
{
    scene_opts_default(so);
    so->width = 320;
    so->height = 128;
    so->noise = 0;
    so->bare = 1;
    so->over = over;
    so->nover = n;
}

/* The path: starts at (0, 0), closes after a loop, moves along its heading,
 * the first half circle (a right turn) about C0 = (R, 0). */
static void test_path(void)
{
    double x, z, xmin = 1e9, xmax = -1e9, zmin = 1e9, zmax = -1e9, s;
    int i, bad = 0, badc = 0;
    CHECK(pos_init() == 0, "pos_init");
    path_pos(0.0, &x, &z);
    CHECK(fabs(x) < 1e-12 && fabs(z) < 1e-12, "start (%g, %g)", x, z);
    path_pos(LOOP_L * (1 - 1e-12), &x, &z);
    CHECK(fabs(x) < 1e-3 && fabs(z) < 1e-3, "loop does not close: (%g, %g)", x, z);
    for (i = 0; i < 200; i++) { /* velocity direction = (-sin psi, -cos psi) */
        double k, psi, xa, za, xb, zb, h = 1e-3;
        s = 0.5 + 0.3141 * i;
        path_at(s, &k, &psi);
        path_pos(s - h, &xa, &za);
        path_pos(s + h, &xb, &zb);
        if (fabs((xb - xa) / (2 * h) + sin(psi)) > 1e-4 || fabs((zb - za) / (2 * h) + cos(psi)) > 1e-4)
            bad++;
    }
    CHECK(bad == 0, "%d points move off their heading", bad);
    for (s = 0; s < LOOP_L; s += 0.01) {
        path_pos(s, &x, &z);
        xmin = x < xmin ? x : xmin;
        xmax = x > xmax ? x : xmax;
        zmin = z < zmin ? z : zmin;
        zmax = z > zmax ? z : zmax;
        if (s > 0.3 && s < PI * TURN_R - 0.3 &&
            fabs(hypot(x - TURN_R, z) - TURN_R) > 1e-3) /* away from the transition */
            badc++;
    }
    CHECK(badc == 0, "%d points of the first half circle off C0's circle", badc);
    CHECK(xmin > -0.02 && xmax < 10.02 && xmax > 9.9, "loop x range %g .. %g", xmin, xmax);
    CHECK(zmin > -1.27 && zmax < 1.27 && zmin < -1.2 && zmax > 1.2, "loop z range %g .. %g",
          zmin, zmax);
    /* in the room: the eye stays in the slalom's band, well inside the walls */
    CHECK(ROOM_X0 + xmin > 1.0 && ROOM_X0 + xmax < ROOM3D_LEN - 1.0 && ROOM_Z0 + zmin > 1.7 &&
              ROOM_Z0 + zmax < 4.3,
          "the loop in the room");
}

/* Furniture: inside the room, out of the band Z 1.45 .. 4.55 the chair sweeps. */
static void test_layout(void)
{
    static room3d_t a, b;
    uint64_t seed;
    int i, j, out = 0, inband = 0, differ = 0;
    for (seed = 1; seed <= 30; seed++) {
        room3d_build(&a, seed);
        for (i = 0; i < a.nface; i++)
            for (j = 0; j < a.face[i].n; j++) {
                const double *p = a.face[i].p[j];
                if (p[0] < -1e-9 || p[0] > ROOM3D_LEN + 1e-9 || p[1] < -1e-9 ||
                    p[1] > ROOM3D_HGT + 1e-9 || p[2] < -1e-9 || p[2] > ROOM3D_WID + 1e-9)
                    out++;
                if (a.face[i].obj > 0 && p[2] > 1.45 && p[2] < 4.55)
                    inband++;
            }
        room3d_build(&b, seed);
        CHECK(memcmp(&a, &b, sizeof a) == 0, "seed %llu: two builds differ", (unsigned long long)seed);
        room3d_build(&b, seed + 1000);
        differ += memcmp(&a, &b, sizeof a) != 0;
        CHECK(a.nface < ROOM3D_MAX_FACES && a.nobj == 18, "seed %llu: %d faces, %d objects",
              (unsigned long long)seed, a.nface, a.nobj);
    }
    CHECK(out == 0, "%d vertices outside the room", out);
    CHECK(inband == 0, "%d furniture vertices in the slalom's band", inband);
    CHECK(differ == 30, "seeds give the same furniture (%d of 30 differ)", differ);
}

/* room3d_project against the attitude: known points, and a vertical
 * segment on the optical axis seen along theta_g = atan2(g_y, g_x). */
static void test_projection(void)
{
    const double eye[3] = {5.0, 1.2, 3.0}, f = 128.0;
    double q[4], x, y;
    int i;
    head_attitude(0, 0, 0, 0, q); /* heading 0 faces -Z */
    CHECK(room3d_project(eye, q, f, (const double[3]){6.0, 1.7, 1.0}, &x, &y) == 0, "in front");
    CHECK_NEAR(x, 64.0, 1e-9, "x of (1, 0.5) at depth 2");
    CHECK_NEAR(y, 32.0, 1e-9, "y of (1, 0.5) at depth 2");
    CHECK(room3d_project(eye, q, f, (const double[3]){5.0, 1.2, 4.0}, &x, &y) == -1, "behind");
    head_attitude(0.5 * PI, 0, 0, 0, q); /* heading 90 deg (a left turn) faces -X */
    CHECK(room3d_project(eye, q, f, (const double[3]){3.0, 1.2, 2.0}, &x, &y) == 0, "psi 90");
    CHECK_NEAR(x, 64.0, 1e-9, "psi 90: -Z is to the right");
    CHECK_NEAR(y, 0.0, 1e-9, "psi 90: at eye height");
    for (i = 0; i < 40; i++) {
        double ro = 0.3 * sin(1.3 * i), pi = -0.6 + 0.03 * i, ya = 0.5 * cos(0.7 * i), psi = 0.4 * i;
        double g[3], Rd[3], P0[3], P1[3], x0, y0, x1, y1, d = 2.0 + 0.1 * i, qc[4];
        int k;
        head_attitude(psi, ro, pi, ya, q);
        if (i % 3 == 0)
            head_apply_posture(-0.4, q);
        /* the optical axis: R (0, 0, -1), from the quaternion's own rotation (svc_ref) */
        qc[0] = q[0];
        qc[1] = -q[1];
        qc[2] = -q[2];
        qc[3] = -q[3];
        {
            double v[4] = {0, 0, 0, -1}, t[4], r4[4];
            svc_ref_qmul(q, v, t);
            svc_ref_qmul(t, qc, r4);
            for (k = 0; k < 3; k++)
                Rd[k] = r4[k + 1];
        }
        for (k = 0; k < 3; k++) {
            P0[k] = eye[k] + d * Rd[k];
            P1[k] = P0[k];
        }
        CHECK(room3d_project(eye, q, f, P0, &x0, &y0) == 0 && fabs(x0) < 1e-9 && fabs(y0) < 1e-9,
              "pose %d: the optical axis off the centre (%g, %g)", i, x0, y0);
        P1[1] += 1e-4;
        room3d_project(eye, q, f, P1, &x1, &y1);
        svc_ref_gravity(q, g);
        {
            double a = atan2(y1 - y0, x1 - x0) / DEG, tg = atan2(g[1], g[0]) / DEG;
            CHECK_NEAR(a, tg, 1e-3, "a vertical on the axis at theta_g");
        }
    }
}

/* zero roll and pitch: every vertical edge of the room projects to a
 * vertical image segment, from anywhere on the path at any yaw */
static void test_verticals(void)
{
    static room3d_t rm;
    int pose, i, j, nv = 0, bad = 0;
    room3d_build(&rm, 7);
    for (pose = 0; pose < 24; pose++) {
        double q[4], eye[3], x, z, psi, k;
        double s = 1.3 * pose;
        path_pos(s, &x, &z);
        path_at(s, &k, &psi);
        eye[0] = ROOM_X0 + x;
        eye[1] = EYE_H;
        eye[2] = ROOM_Z0 + z;
        head_attitude(psi, 0, 0, 0.2 * sin(pose), q);
        for (i = 0; i < rm.nface; i++)
            for (j = 0; j < rm.face[i].n; j++) {
                const double *a = rm.face[i].p[j], *b = rm.face[i].p[(j + 1) % rm.face[i].n];
                double xa, ya, xb, yb;
                if (a[0] != b[0] || a[2] != b[2] || a[1] == b[1])
                    continue;
                if (room3d_project(eye, q, 128.0, a, &xa, &ya) ||
                    room3d_project(eye, q, 128.0, b, &xb, &yb))
                    continue;
                nv++;
                if (fabs(xa - xb) > 1e-9 * (1 + fabs(xa)))
                    bad++;
            }
    }
    CHECK(nv > 1000, "only %d vertical edges seen", nv);
    CHECK(bad == 0, "%d of %d vertical edges not vertical", bad, nv);
}

/* the frame's polygons: deterministic, on the frame, the room's shell
 * first, and drawn by scene.c's bare room; bare's checks */
static void test_frame(void)
{
    static room3d_t rm;
    static scene_poly_t a[ROOM3D_MAX_FACES], b[ROOM3D_MAX_FACES];
    static uint8_t img[320 * 128], img2[320 * 128];
    const double eye[3] = {ROOM_X0 + 5.0, EYE_H, ROOM_Z0 + 1.0};
    double q[4];
    scene_opts_t so;
    int na, nb, i, off = 0, lo = 255, hi = 0;
    room3d_build(&rm, 3);
    head_attitude(-0.5 * PI, 0.1, -0.05, 0, q); /* facing +X, the far end wall */
    na = room3d_frame(&rm, eye, q, 128.0, 320, 128, a, ROOM3D_MAX_FACES);
    nb = room3d_frame(&rm, eye, q, 128.0, 320, 128, b, ROOM3D_MAX_FACES);
    CHECK(na > 20 && na == nb && memcmp(a, b, (size_t)na * sizeof a[0]) == 0,
          "frames differ or too few polygons (%d, %d)", na, nb);
    for (i = 0; i < na; i++) {
        double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
        int k;
        for (k = 0; k < a[i].n; k++) {
            x0 = a[i].x[k] < x0 ? a[i].x[k] : x0;
            x1 = a[i].x[k] > x1 ? a[i].x[k] : x1;
            y0 = a[i].y[k] < y0 ? a[i].y[k] : y0;
            y1 = a[i].y[k] > y1 ? a[i].y[k] : y1;
        }
        off += a[i].n < 3 || a[i].n > ROOM3D_FACE_V + 1 || x1 <= -160 || x0 >= 160 ||
               y1 <= -64 || y0 >= 64;
    }
    CHECK(off == 0, "%d polygons off the frame or malformed", off);
    CHECK(room3d_frame(&rm, eye, q, 128.0, 320, 128, b, 5) == 5, "max respected");
    /* scene.c draws them over the bare wall */
    bare_view(&so, a, na);
    CHECK(scene_render(&so, img, 320) == 0 && scene_render(&so, img2, 320) == 0 &&
              memcmp(img, img2, sizeof img) == 0,
          "bare render not deterministic");
    so.nover = 0;
    CHECK(scene_render(&so, img, 320) == 0, "bare, no overlays");
    for (i = 0; i < 320 * 128; i++) {
        lo = img[i] < lo ? img[i] : lo;
        hi = img[i] > hi ? img[i] : hi;
    }
    CHECK(lo >= SW_WALL_L - 13 && hi <= SW_WALL_L + 13, "bare wall %d .. %d", lo, hi);
    so.bare = 2;
    CHECK(scene_render(&so, img, 320) == -1, "bare 2 accepted");
    so.bare = 1;
    so.kind = SCENE_TABLET;
    CHECK(scene_render(&so, img, 320) == -1, "bare tablet accepted");
}

/* the tablet under a neck posture (props_frame_posture): its centre where
 * the head attitude with head_apply_posture (the camera of --room paper)
 * puts the torso-fixed point; posture 0 is props_frame */
static void test_props_posture(void)
{
    props_t pp;
    static props_ride_t pr;
    scene_poly_t a[PROPS_MAX_POLYS], b[PROPS_MAX_POLYS];
    int i, na, nb;
    props_default(&pp);
    pp.f = 128.0;
    pp.tablet = 1;
    pp.hands = 0.12;
    CHECK(props_init(&pr, &pp, 320, 128) == 0, "props_init");
    na = props_frame(&pr, 1.0, 0.05, -0.1, 0.2, a);
    nb = props_frame_posture(&pr, 1.0, 0.05, -0.1, 0.2, 0.0, b);
    CHECK(na == nb && memcmp(a, b, (size_t)na * sizeof a[0]) == 0, "posture 0 is not props_frame");
    for (i = 0; i < 12; i++) {
        double ro = 0.08 * sin(1.7 * i), pi = 0.05 * cos(0.9 * i), ya = 0.15 * sin(0.4 * i);
        double post = -0.05 * i, q[4], x, y, dr = pp.drop * DEG, xi, yi, d, u;
        const double eye[3] = {0, 0, 0};
        double c[3];
        c[0] = 0;
        c[1] = -pp.dist * sin(dr);
        c[2] = -pp.dist * cos(dr);
        head_attitude(0, ro, pi, ya, q);
        head_apply_posture(post, q);
        CHECK(room3d_project(eye, q, 128.0, c, &x, &y) == 0, "tablet behind");
        nb = props_frame_posture(&pr, 1.0, ro, pi, ya, post, b);
        CHECK(nb > 0 && b[0].n == 4, "no tablet body");
        /* the body's diagonals meet at its centre's image */
        d = (b[0].x[2] - b[0].x[0]) * (b[0].y[3] - b[0].y[1]) -
            (b[0].y[2] - b[0].y[0]) * (b[0].x[3] - b[0].x[1]);
        u = ((b[0].x[1] - b[0].x[0]) * (b[0].y[3] - b[0].y[1]) -
             (b[0].y[1] - b[0].y[0]) * (b[0].x[3] - b[0].x[1])) / d;
        xi = b[0].x[0] + u * (b[0].x[2] - b[0].x[0]);
        yi = b[0].y[0] + u * (b[0].y[2] - b[0].y[0]);
        CHECK_NEAR(xi, x, 1e-6, "tablet centre x under the posture");
        CHECK_NEAR(yi, y, 1e-6, "tablet centre y under the posture");
    }
}

/* Algorithm 1's histogram (docs/vvp.md steps 3-7: Sobel at full
 * resolution, magnitude weights normalised, rounding bins) of a frame: the
 * share of bins 30..150's weight in their three heaviest bins */
static double top3_share(const uint8_t *img, int W, int H)
{
    static double M[320 * 128], A[320 * 128];
    double h[181] = {0}, mn = 1e300, mx = -1e300, tot = 0, t3 = 0;
    int r, c, k, n = 0;
    for (r = 1; r < H - 1; r++)
        for (c = 1; c < W - 1; c++) {
            const uint8_t *p = img + r * W + c;
            double gx = (p[-W + 1] + 2.0 * p[1] + p[W + 1]) - (p[-W - 1] + 2.0 * p[-1] + p[W - 1]);
            double gr = (p[W - 1] + 2.0 * p[W] + p[W + 1]) - (p[-W - 1] + 2.0 * p[-W] + p[-W + 1]);
            double a = atan2(gx, gr) / DEG;
            M[n] = sqrt(gx * gx + gr * gr);
            A[n] = a < 0 ? a + 180 : a;
            mn = M[n] < mn ? M[n] : mn;
            mx = M[n] > mx ? M[n] : mx;
            n++;
        }
    for (k = 0; k < n; k++) {
        int b = (int)floor(A[k] + 0.5) % 180;
        if (b >= 30 && b <= 150)
            h[b] += (M[k] - mn) / (mx - mn);
    }
    for (k = 0; k < 3; k++) {
        int b, best = 30;
        for (b = 30; b <= 150; b++)
            best = h[b] > h[best] ? b : best;
        t3 += h[best];
        h[best] = -h[best] - 1; /* taken; restored for the total below */
    }
    for (k = 30; k <= 150; k++)
        tot += h[k] < 0 ? -h[k] - 1 : h[k];
    return t3 / tot;
}

/* --room-clutter: density 0 adds nothing; seeded; grows with the density
 * and fits; every vertex in the room, above the floor and out of the
 * slalom's band (X 0.95 .. 11.55, Z 1.45 .. 4.55); drawn, it spreads the
 * edge histogram (six LAD views along the path, no camera effects) */
static void test_clutter(void)
{
    static room3d_t a, b, c0;
    static scene_poly_t ov[ROOM3D_MAX_FACES];
    static uint8_t img[320 * 128];
    uint64_t seed;
    int i, j, out = 0, inband = 0, bad_n = 0, differ = 0, pose;
    double sh[2] = {0, 0};
    for (seed = 1; seed <= 30; seed++) {
        int n1, n2, n4;
        room3d_build(&a, seed);
        memcpy(&c0, &a, sizeof a);
        CHECK(room3d_clutter(&a, seed, 0.0) == 0 && memcmp(&a, &c0, sizeof a) == 0,
              "seed %llu: density 0 changed the room", (unsigned long long)seed);
        n1 = room3d_clutter(&a, seed, 1.0);
        memcpy(&b, &c0, sizeof b);
        CHECK(room3d_clutter(&b, seed, 1.0) == n1 && memcmp(&a, &b, sizeof a) == 0,
              "seed %llu: two clutters differ", (unsigned long long)seed);
        memcpy(&b, &c0, sizeof b);
        room3d_clutter(&b, seed + 1000, 1.0);
        differ += memcmp(&a, &b, sizeof a) != 0;
        memcpy(&b, &c0, sizeof b);
        n2 = room3d_clutter(&b, seed, 2.0);
        memcpy(&b, &c0, sizeof b);
        n4 = room3d_clutter(&b, seed, ROOM3D_CLUTTER_MAX);
        bad_n += !(n1 > 100 && n2 > n1 && n4 > n2 && b.nface < ROOM3D_MAX_FACES &&
                   b.nobj < ROOM3D_MAX_OBJS && b.nface == c0.nface + n4);
        /* it only appends: the room's own faces and objects as they were */
        bad_n += memcmp(b.face, c0.face, (size_t)c0.nface * sizeof b.face[0]) != 0 ||
                 memcmp(b.obj_c, c0.obj_c, sizeof b.obj_c[0] * (size_t)(c0.nobj + 1)) != 0;
        for (i = c0.nface; i < b.nface; i++)
            for (j = 0; j < b.face[i].n; j++) {
                const double *p = b.face[i].p[j];
                if (p[0] < -1e-9 || p[0] > ROOM3D_LEN + 1e-9 || p[1] < -1e-9 ||
                    p[1] > ROOM3D_HGT + 1e-9 || p[2] < -1e-9 || p[2] > ROOM3D_WID + 1e-9)
                    out++;
                if (p[0] > 0.95 && p[0] < 11.55 && p[2] > 1.45 && p[2] < 4.55)
                    inband++;
            }
    }
    CHECK(bad_n == 0, "%d: face counts not growing with the density, too many, or the room changed",
          bad_n);
    CHECK(differ == 30, "seeds give the same clutter (%d of 30 differ)", differ);
    CHECK(out == 0, "%d clutter vertices outside the room", out);
    CHECK(inband == 0, "%d clutter vertices in the slalom's band", inband);
    room3d_build(&a, 5);
    memcpy(&b, &a, sizeof b);
    room3d_clutter(&b, 5, 2.0);
    for (pose = 0; pose < 6; pose++) {
        double q[4], eye[3], x, z, psi, k, s = 2.1 + 5.0 * pose;
        scene_opts_t so;
        int m;
        path_pos(s, &x, &z);
        path_at(s, &k, &psi);
        eye[0] = ROOM_X0 + x;
        eye[1] = EYE_H;
        eye[2] = ROOM_Z0 + z;
        head_attitude(psi, 0.05 * sin(pose), -0.05, 0.3 * cos(pose), q);
        for (m = 0; m < 2; m++) {
            bare_view(&so, ov, room3d_frame(m ? &b : &a, eye, q, 128.0, 320, 128, ov, ROOM3D_MAX_FACES));
            CHECK(scene_render(&so, img, 320) == 0, "render");
            sh[m] += top3_share(img, 320, 128) / 6;
        }
    }
    printf("test_room3d: top-3 share of bins 30..150, six views: bare room %.4f, clutter 2 %.4f\n",
           sh[0], sh[1]);
    CHECK(sh[1] < 0.9 * sh[0], "clutter 2 leaves the histogram as peaked (%.4f vs %.4f)", sh[1],
          sh[0]);
}

int main(void)
{
    test_props_posture();
    test_path();
    test_layout();
    test_projection();
    test_verticals();
    test_frame();
    test_clutter();
    return th_done("test_room3d");
}
