/*
 * Synthetic head-camera scenes (host only): 8-bit luma frames of an indoor
 * room, or of a tablet page of text, as seen by a head rolled so that world
 * up appears in the image along theta_g (docs/interfaces.md section 1). They feed
 * the visual-vertical tests (docs/vvp.md).
 *
 * Geometry. Image coordinates (x right, y up) relative to the image centre,
 * in pixels: x = col + 0.5 - W/2, y = H/2 - row - 0.5 (rows grow along -y).
 * With t = theta_g, the image point (x, y) shows the world-plane point
 *
 *     P = (shift, shift_y) + p * (x * xh + y * yh),
 *     xh = (sin t,  cos t),   yh = (-cos t, sin t),
 *
 * a rotation by 90 - t, so the image direction (cos t, sin t) shows world
 * up (0, 1): world verticals appear at angle theta_g, a head rolled to its
 * right (theta_g > 90) sees them above 90. p is the pixel pitch:
 *   SCENE_ROOM:   world units are metres, the image height spans 3 m
 *                 (p = 3 / H); eye height 1.2 m above the floor (world
 *                 Y = 0 at the eye, the floor line at Y = -1.2).
 *   SCENE_TABLET: world units are image heights (p = 1 / H).
 * scene_pixel_to_world() gives this mapping for any (col, row).
 *
 * The world is generated procedurally and is unbounded: the room is a row
 * of 1.8 m bays (bay k covers X in [1.8 k, 1.8 (k + 1)), contents drawn from
 * a hash of (seed, k)), the tablet a row of pages, so any roll and any
 * shift fill the whole image, and frames that differ only by `shift` show
 * the same world panned (videos).
 *
 * Room: per bay a tall column spanning the whole height (strong contrast,
 * a shaded side strip), then a door, a window (frame, mullion, transom) or a
 * whiteboard (thin frame); the floor line at Y = -1.2. Clutter (tables with
 * legs, wall shelves, diagonal rails and boards, boxes) is lower contrast
 * and shorter; `clutter` scales how many (0 = none, about 3 per bay at 1).
 * `decor` adds clutter with non-vertical edges (people with slanted limbs,
 * chairs and tables seen at angles, crooked posters, windows and room
 * corners in perspective; a stream of its own, so the rest is unchanged),
 * drawn in front of the other shapes. Overlays (scene_poly_t) are drawn
 * last, in image coordinates: the rider's props (scene_props.h).
 * Mid-frequency value-noise texture (wall plaster, floor) and a smooth
 * lighting variation are added per pixel.
 * Tablet: light pages (margin, paragraphs) of dark horizontal word strokes;
 * the text lines dominate the edges, so the edge direction is theta_g - 90
 * (folded to [0, 180)), not theta_g. `clutter` is not used.
 *
 * Pixels: the exact area average of the scene over each pixel square
 * (analytic antialiasing; a supersampled reference renderer is
 * scene_ref.h, docs/scene.md compares them), a lens blur, texture, then
 * Gaussian sensor noise (std-dev `noise`), rounded and clamped to 0..255.
 * Deterministic: the same opts give the same bytes. The noise is seeded from
 * seed, theta_g and shift, so frames of a video differ in noise; each
 * pixel's draw depends only on that seed and its index, so a band of rows
 * (scene_render_rows) equals the same rows of the whole frame.
 * Not reentrant: work buffers, the noise table, the texture's lattice
 * cells and the last room's edges are kept between calls (the tools draw
 * one frame at a time).
 */
#ifndef HOST_SIM_SCENE_H
#define HOST_SIM_SCENE_H

#include <stddef.h>
#include <stdint.h>

enum { SCENE_ROOM = 0, SCENE_TABLET = 1 };

/* Largest accepted width and height (pixels). */
#define SCENE_MAX_DIM 16384

/* Largest vertex count of an overlay polygon. */
#define SCENE_POLY_MAX 12

/* An overlay drawn over the scene, in image coordinates (pixels, x right,
 * y up, from the image centre: the x, y of "Geometry"), in the order given,
 * each with its exact coverage (dst += coverage (luma - dst)), before the
 * lens blur (docs/scene.md, "Overlays").
 *   n >= 3: a polygon of n vertices (x[i], y[i]), simple (convex or not,
 *           either winding), of luma `luma`.
 *   n == 0: a text layer: the word strokes of a page (seeded by `seed`) on
 *           the unit square (u right, v up, 0..1) mapped to the image by
 *           the homography h: (x, y) = (h0 u + h1 v + h2, h3 u + h4 v + h5)
 *           / (h6 u + h7 v + h8), the perspective image of a flat screen.
 *           Drawn additively as (stroke luma - luma): it belongs over an
 *           opaque polygon of that luma covering the square's image (the
 *           strokes keep a margin of 4 % inside the square). */
typedef struct {
    int n;
    double x[SCENE_POLY_MAX], y[SCENE_POLY_MAX];
    double luma;
    double h[9];
    uint64_t seed;
} scene_poly_t;

typedef struct {
    int width, height;     /* pixels, 1 .. SCENE_MAX_DIM */
    double theta_g;        /* deg, direction of world up in the image (x right, y up) */
    int kind;              /* SCENE_ROOM or SCENE_TABLET */
    double clutter;        /* 0..1 amount of horizontal/diagonal clutter, default 0.3 */
    double noise;          /* sensor noise std-dev in gray levels (>= 0), default 2 */
    uint64_t seed;         /* layout and noise seed */
    double shift;          /* horizontal pan in world units (|shift| <= 1e6), default 0 */
    /* Additions (docs/scene.md); their defaults draw the frames as before,
     * byte for byte. */
    double decor;          /* 0..4, density of the room's non-vertical clutter: people,
                              chairs and tables at angles, crooked posters, windows in
                              perspective (2 items per 1.8 m bay at 1, 4-5 at 2); default 0.
                              SCENE_ROOM only */
    double shift_y;        /* vertical pan in world units (|shift_y| <= 1e6): the image
                              centre shows world Y = shift_y; default 0 */
    const scene_poly_t *over; /* nover overlays drawn over the scene, or NULL; default NULL */
    int nover;             /* 0 .. 4096, default 0 */
    int bare;              /* SCENE_ROOM: 1 draws no flat room (no shapes, decor or floor),
                              only a plain wall of luma SW_WALL_L with the wall's texture
                              under the overlays: ridegen --room paper paints the
                              perspective room (room3d.h) as overlays; 0 (default): the
                              flat room. 0 or 1 */
} scene_opts_t;

/* 640 x 480, theta_g 90, SCENE_ROOM, clutter 0.3, noise 2, seed 1, shift 0,
 * decor 0, shift_y 0, no overlays, bare 0. */
void scene_opts_default(scene_opts_t *o);

/* Fill img (height rows of width bytes, row i at img + i * stride).
 * Returns 0, or -1 on bad arguments (NULL pointers, size out of range,
 * stride < width, unknown kind, non-finite theta_g or shift, clutter outside
 * 0..1, negative or non-finite noise, decor outside 0..4, a bad shift_y,
 * nover outside 0..4096, over NULL with nover > 0, an overlay with n of 1,
 * 2 or above SCENE_POLY_MAX or non-finite coordinates) or when memory runs
 * out. */
int scene_render(const scene_opts_t *o, uint8_t *img, size_t stride);

/* Rows row0 .. row0 + nrows - 1 of the frame scene_render(o) draws, byte
 * for byte, into img (row row0 at img); the cost grows with nrows. Returns
 * 0, or -1 as scene_render, or for a row range outside 0 .. height. */
int scene_render_rows(const scene_opts_t *o, int row0, int nrows, uint8_t *img, size_t stride);

/* World-plane point (*wx, *wy) shown at image position (col, row) in pixel
 * units (pixel centres at col + 0.5, row + 0.5). Only width, height,
 * theta_g, kind, shift and shift_y are used. Returns 0, -1 on bad arguments. */
int scene_pixel_to_world(const scene_opts_t *o, double col, double row,
                         double *wx, double *wy);

#endif
