/*
 * make bench: frames per second of the head-camera renderer
 * (host_sim/sim/scene.c) per riding condition and resolution, drawn as
 * ridegen draws them: LAD a room frame at a changing roll and pan; WAD the
 * head-fixed tablet frame (drawn once) under the room's top 20 % of rows
 * (scene_render_rows); with the paper's scene content (ridegen --content
 * paper: docs/scene.md, "Scene content"): LAD with the non-vertical clutter
 * and the lap, WAD with the tablet on the neck stand and the hands over the
 * whole room frame, all drawn per frame; the perspective room of ridegen
 * --room paper (sim/room3d.h) with those props. Also the supersampled reference renderer
 * (scene_ref.c) on a few 320x128 frames, for the speed-up. One core;
 * process CPU time (clock_gettime CLOCK_PROCESS_CPUTIME_ID), so other load
 * on the machine slows the figures less than wall time. Prints figures;
 * asserts nothing. docs/scene.md, "Speed". Then the camera of ridegen
 * --realism paper (sim/camfx.h, sim/camcodec.h) at 320x128: its pixel
 * effects alone, its H.264 encode and decode alone, and whole frames
 * (render, camera, codec) as ridegen makes them (docs/scene.md, "Camera
 * realism").
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../sim/camcodec.h"
#include "../sim/camfx.h"
#include "../sim/head.h"
#include "../sim/room3d.h"
#include "../sim/scene.h"
#include "../sim/scene_props.h"
#include "../sim/scene_ref.h"

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* frame i of a ride-like sequence: roll within +-8 deg, panning 2 m/s */
static void frame_opts(scene_opts_t *o, int i)
{
    o->kind = SCENE_ROOM;
    o->theta_g = 90.0 + 8.0 * sin(0.05 * i) + 2.0 * sin(0.31 * i);
    o->shift = -0.066 * i;
}

/* frames per second of n frames with the paper's scene content (decor 1,
 * LAD lap 0.08, WAD the tablet on the stand with hands 0.12) */
static double run_content(int wad, int w, int h, int n, unsigned long *sum)
{
    scene_opts_t o;
    props_t p;
    props_ride_t pr;
    scene_poly_t ov[PROPS_MAX_POLYS];
    uint8_t *img = malloc((size_t)w * (size_t)h);
    int i;
    double t0, t;
    if (!img) {
        fprintf(stderr, "bench_render: out of memory\n");
        exit(1);
    }
    props_default(&p);
    p.f = h;
    p.tablet = wad;
    p.pitch0 = wad ? -35.0 * 3.14159265358979323846 / 180.0 : 0.0;
    p.hands = wad ? 0.12 : 0.0;
    p.lap = wad ? 0.0 : 0.08;
    if (props_init(&pr, &p, w, h) != 0) {
        fprintf(stderr, "bench_render: props_init failed\n");
        exit(1);
    }
    scene_opts_default(&o);
    o.width = w;
    o.height = h;
    o.decor = 1.0;
    t0 = cpu_now();
    for (i = 0; i < n; i++) {
        double roll, pitch = p.pitch0 + 0.03 * sin(0.13 * i), yaw = 0.05 * sin(0.07 * i);
        frame_opts(&o, i);
        roll = (o.theta_g - 90.0) * -3.14159265358979323846 / 180.0;
        o.nover = props_frame(&pr, i / 30.0, roll, pitch, yaw, ov);
        o.over = ov;
        o.shift_y = wad ? 3.0 * tan(pitch) : 0.0;
        if (scene_render(&o, img, (size_t)w) != 0) {
            fprintf(stderr, "bench_render: scene_render failed\n");
            exit(1);
        }
        *sum += img[(size_t)(i % h) * w + (size_t)(i % w)];
    }
    t = cpu_now() - t0;
    free(img);
    return (double)n / t;
}

/* frames per second of n frames of the perspective room (ridegen --room
 * paper: sim/room3d.h) with the props of --content paper (LAD the lap, WAD
 * the tablet on the stand and hands under a -20 deg neck posture), the eye
 * moving along the room at 1.4 m/s and turning */
static double run_room3d(int wad, int w, int h, int n, unsigned long *sum)
{
    static room3d_t rm;
    static scene_poly_t ov[ROOM3D_MAX_FACES + PROPS_MAX_POLYS];
    scene_opts_t o;
    props_t p;
    props_ride_t pr;
    uint8_t *img = malloc((size_t)w * (size_t)h);
    int i;
    double t0, t, post = wad ? -20.0 * 3.14159265358979323846 / 180.0 : 0.0;
    if (!img) {
        fprintf(stderr, "bench_render: out of memory\n");
        exit(1);
    }
    props_default(&p);
    p.f = h;
    p.tablet = wad;
    p.hands = wad ? 0.12 : 0.0;
    p.lap = wad ? 0.0 : 0.08;
    p.follow = 0.5;
    if (props_init(&pr, &p, w, h) != 0) {
        fprintf(stderr, "bench_render: props_init failed\n");
        exit(1);
    }
    room3d_build(&rm, 1);
    scene_opts_default(&o);
    o.width = w;
    o.height = h;
    o.bare = 1;
    t0 = cpu_now();
    for (i = 0; i < n; i++) {
        double roll, pitch = 0.03 * sin(0.13 * i), yaw = 0.05 * sin(0.07 * i), q[4];
        double eye[3] = {1.25 + fmod(0.047 * i, 10.0), 1.2, 3.0 + 1.2 * sin(0.02 * i)};
        int nr;
        frame_opts(&o, i);
        roll = (o.theta_g - 90.0) * -3.14159265358979323846 / 180.0;
        head_attitude(0.6 * i / 30.0, roll, pitch, yaw, q);
        head_apply_posture(post, q);
        nr = room3d_frame(&rm, eye, q, h, w, h, ov, ROOM3D_MAX_FACES);
        o.nover = nr + props_frame_posture(&pr, i / 30.0, roll, pitch, yaw, post, ov + nr);
        o.over = ov;
        if (scene_render(&o, img, (size_t)w) != 0) {
            fprintf(stderr, "bench_render: scene_render failed\n");
            exit(1);
        }
        *sum += img[(size_t)(i % h) * w + (size_t)(i % w)];
    }
    t = cpu_now() - t0;
    free(img);
    return (double)n / t;
}

/* frames per second of n frames of condition wad (0 LAD, 1 WAD) at w x h,
 * with the reference renderer when ref; *sum gets a checksum */
static double run(int wad, int ref, int w, int h, int n, unsigned long *sum)
{
    scene_opts_t o;
    size_t npix = (size_t)w * (size_t)h;
    uint8_t *img = malloc(npix), *tablet = malloc(npix);
    int i, room_rows = (int)floor(0.2 * h + 0.5);
    double t0, t = 0.0;
    if (!img || !tablet) {
        fprintf(stderr, "bench_render: out of memory\n");
        exit(1);
    }
    scene_opts_default(&o);
    o.width = w;
    o.height = h;
    t0 = cpu_now();
    if (wad) {
        o.kind = SCENE_TABLET;
        (ref ? scene_render_ref : scene_render)(&o, tablet, (size_t)w);
    }
    for (i = 0; i < n; i++) {
        frame_opts(&o, i);
        if (!wad) {
            (ref ? scene_render_ref : scene_render)(&o, img, (size_t)w);
        } else if (ref) { /* what ridegen did before: a whole room frame */
            scene_render_ref(&o, img, (size_t)w);
            memcpy(img + (size_t)room_rows * w, tablet + (size_t)room_rows * w,
                   npix - (size_t)room_rows * w);
        } else {
            memcpy(img, tablet, npix);
            scene_render_rows(&o, 0, room_rows, img, (size_t)w);
        }
        *sum += img[(size_t)(i % h) * w + (size_t)(i % w)];
    }
    t = cpu_now() - t0;
    free(img);
    free(tablet);
    return (double)n / t;
}

static int sink(void *ctx, const uint8_t *f)
{
    *(unsigned long *)ctx += f[0];
    return 0;
}

/* frames/s of the paper camera at w x h under condition wad: what (0 camfx
 * alone on pre-rendered frames, 1 the codec alone, 2 render + camfx +
 * codec, as ridegen) */
static double run_cam(int wad, int what, int w, int h, int n, unsigned long *sum)
{
    enum { NPRE = 16 };
    scene_opts_t o;
    camfx_params_t p;
    camfx_t *cam;
    camcodec_t *cc = NULL;
    size_t npix = (size_t)w * (size_t)h;
    uint8_t *pre = malloc(npix * NPRE), *tablet = malloc(npix), *img = malloc(npix),
            *out = malloc(npix);
    char msg[160];
    int i, room_rows = (int)floor(0.2 * h + 0.5);
    double t0, t;
    if (!pre || !tablet || !img || !out) {
        fprintf(stderr, "bench_render: out of memory\n");
        exit(1);
    }
    camfx_preset("paper", &p);
    cam = camfx_new(&p, w, h, 1);
    scene_opts_default(&o);
    o.width = w;
    o.height = h;
    o.noise = 0;
    if (wad) {
        o.kind = SCENE_TABLET;
        scene_render(&o, tablet, (size_t)w);
    }
    for (i = 0; i < NPRE; i++) {
        frame_opts(&o, i);
        memcpy(pre + npix * i, tablet, npix);
        if (wad) {
            scene_render_rows(&o, 0, room_rows, pre + npix * i, (size_t)w);
        } else {
            scene_render(&o, pre + npix * i, (size_t)w);
        }
    }
    if (what > 0 && !(cc = camcodec_open(CAMFX_CODEC_H264, w, h, 30, 1e-3 * p.bpp * npix * 30, sink, sum,
                                          msg, sizeof msg))) {
        fprintf(stderr, "bench_render: %s\n", msg);
        exit(1);
    }
    t0 = cpu_now();
    for (i = 0; i < n; i++) {
        /* the chair turning (1.1 rad/s yaw) and some head roll */
        double wr[3] = {0.05 * sin(0.1 * i), 1.1, 0.2 * sin(0.05 * i)};
        const uint8_t *f = pre + npix * (i % NPRE);
        if (what == 2) {
            frame_opts(&o, i);
            if (wad) {
                memcpy(img, tablet, npix);
                scene_render_rows(&o, 0, room_rows, img, (size_t)w);
            } else {
                scene_render(&o, img, (size_t)w);
            }
            f = img;
        }
        if (what != 1) {
            camfx_frame(cam, f, out, wr, i);
            f = out;
        }
        if (cc) {
            camcodec_push(cc, f);
        }
        *sum += f[(size_t)(i % h) * w + (size_t)(i % w)];
    }
    if (cc) {
        camcodec_finish(cc);
    }
    t = cpu_now() - t0;
    camcodec_close(cc);
    camfx_free(cam);
    free(pre);
    free(tablet);
    free(img);
    free(out);
    return (double)n / t;
}

int main(void)
{
    static const int res[2][2] = {{320, 128}, {1000, 400}};
    static const int frames[2] = {2000, 200};
    unsigned long sum = 0;
    int c, r;
    printf("bench_render: frames/s on one core (CPU time), ride-like roll and pan\n");
    printf("  %-4s %-9s %12s %12s\n", "cond", "size", "frames/s", "ms/frame");
    for (c = 0; c < 2; c++)
        for (r = 0; r < 2; r++) {
            double fps = run(c, 0, res[r][0], res[r][1], frames[r], &sum);
            printf("  %-4s %4dx%-4d %12.0f %12.3f\n", c ? "WAD" : "LAD", res[r][0], res[r][1],
                   fps, 1e3 / fps);
        }
    for (c = 0; c < 2; c++)
        for (r = 0; r < 2; r++) {
            double fps = run_content(c, res[r][0], res[r][1], frames[r], &sum);
            printf("  %-4s %4dx%-4d %12.0f %12.3f   (--content paper: %s)\n", c ? "WAD" : "LAD",
                   res[r][0], res[r][1], fps, 1e3 / fps,
                   c ? "tablet on the stand, hands, decor" : "decor, lap");
        }
    for (c = 0; c < 2; c++)
        for (r = 0; r < 2; r++) {
            double fps = run_room3d(c, res[r][0], res[r][1], frames[r], &sum);
            printf("  %-4s %4dx%-4d %12.0f %12.3f   (--room paper: the perspective room, %s)\n",
                   c ? "WAD" : "LAD", res[r][0], res[r][1], fps, 1e3 / fps,
                   c ? "tablet, hands" : "lap");
        }
    for (c = 0; c < 2; c++) {
        double fps = run(c, 1, 320, 128, 20, &sum);
        printf("  %-4s %4dx%-4d %12.1f %12.3f   (scene_ref.c, the renderer before)\n",
               c ? "WAD" : "LAD", 320, 128, fps, 1e3 / fps);
    }
    printf("bench_render: ridegen --realism paper at 320x128 (frames/s, CPU time)\n");
    printf("  %-4s %12s %12s %12s\n", "cond", "camfx", "h264 enc+dec", "whole frame");
    for (c = 0; c < 2; c++) {
        double a = run_cam(c, 0, 320, 128, 3000, &sum), b = run_cam(c, 1, 320, 128, 1500, &sum),
               f = run_cam(c, 2, 320, 128, 1500, &sum);
        printf("  %-4s %12.0f %12.0f %12.0f\n", c ? "WAD" : "LAD", a, b, f);
    }
    printf("  (checksum %lu)\n", sum);
    return 0;
}
