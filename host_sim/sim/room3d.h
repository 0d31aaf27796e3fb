/*
 * The paper's room in true perspective (host only, double): a 12.5 m x
 * 6 m x 2.7 m box (floor carpet tiles, ceiling light panels, four walls
 * with skirting, a whiteboard with the A0 MISC poster at each end, two
 * doors, three windows) and seeded tables and chairs standing at different
 * angles along the side walls, seen by the head camera from its pose. It yields image-space
 * polygons (scene_poly_t) painted back to front by scene.c's exact-coverage
 * rasterizer (scene_opts_t.bare = 1 draws nothing else). ridegen --room
 * paper; docs/scene.md, "The perspective room", gives the layout and where
 * it departs from the paper's room.
 *
 * Frames and units. Room frame: metres, X along the room's length
 * (0 .. ROOM3D_LEN), Y up (floor Y = 0, ceiling ROOM3D_HGT), Z across
 * (0 .. ROOM3D_WID); right-handed. It is ridegen's world frame (world y
 * up, heading psi = 0 facing -Z) shifted by the loop's start point. The
 * camera: the head frame of docs/interfaces.md section 1 (x right, y up,
 * z back, looking along -z), attitude q (unit quaternion head -> room,
 * w x y z), a pinhole of focal length f pixels at the point eye (m). Image
 * coordinates: pixels, x right, y up, from the image centre (scene.h):
 *     x = f p_x / -p_z,  y = f p_y / -p_z,  p = R(q)^T (P - eye).
 */
#ifndef HOST_SIM_ROOM3D_H
#define HOST_SIM_ROOM3D_H

#include <stdint.h>

#include "scene.h"

#define ROOM3D_LEN 12.5 /* m, X extent (the paper's 12.5 m) */
#define ROOM3D_WID 6.0  /* m, Z extent (the paper's 6 m) */
#define ROOM3D_HGT 2.7  /* m, ceiling height (assumed) */
#define ROOM3D_NEAR 0.05 /* m, near clipping plane (depth) */

/* A planar convex face of at most 4 vertices (m, room frame). */
#define ROOM3D_FACE_V 4
#define ROOM3D_MAX_FACES 2560 /* the room 827, its clutter (room3d_clutter.h) up to about 1400 */
#define ROOM3D_MAX_OBJS 120

typedef struct {
    int n;
    double p[ROOM3D_FACE_V][3];
    double luma;
    int obj;       /* 0: the shell and what lies flat on it (drawn first, in order),
                      else the furniture object (1 .. nobj) */
    int cull;      /* 1: drawn only when its front (normal nrm) faces the camera */
    double nrm[3]; /* outward normal (cull faces) */
    double c[3];   /* centroid */
} room3d_face_t;

typedef struct {
    int nface, nobj;
    room3d_face_t face[ROOM3D_MAX_FACES];
    double obj_c[ROOM3D_MAX_OBJS + 1][3]; /* object centres (m), index 1 .. nobj */
} room3d_t;

/* The room of seed (the furniture's angles and places: docs/scene.md). */
void room3d_build(room3d_t *rm, uint64_t seed);

/* The room seen from eye (m) at attitude q (head -> room) with focal
 * length f (px) in a W x H frame: up to max polygons into out, back to
 * front (faces clipped at the near plane, faces turned away and faces off
 * the frame left out); returns their count. */
int room3d_frame(const room3d_t *rm, const double eye[3], const double q[4], double f, int W,
                 int H, scene_poly_t *out, int max);

/* One room point's image position (px, image coordinates above): 0, or -1
 * when its depth is below ROOM3D_NEAR. */
int room3d_project(const double eye[3], const double q[4], double f, const double P[3],
                   double *x, double *y);

#endif
