/*
 * Props of the rider's own body and vehicle in the head camera's view (host
 * only, double), as overlays for scene.h (scene_poly_t, image coordinates:
 * pixels, x right, y up, from the image centre):
 *
 *   - the tablet on a neck-hanging stand (WAD): a Sony DPT-RP1 (302.6 x
 *     224 mm, used landscape) whose centre is `dist` mm from the eye,
 *     `drop` deg below the torso's horizontal, its face square to the line
 *     of sight. It hangs from the neck, so it is fixed to the torso, not
 *     the head: seen from the head it turns by minus the head's roll and
 *     shifts with the head's pitch and yaw relative to the torso (exact
 *     pinhole projection of its corners; the text on its screen is a
 *     scene.h text layer mapped by the same projection);
 *   - hands over the tablet (WAD): the writing hand with its forearm and
 *     the stylus, moving along the text lines, and the other hand holding
 *     the tablet's left edge; `hands` sets the share of the tablet's face
 *     they cover;
 *   - knees and the wheelchair's arm rests at the bottom of the frame
 *     (LAD); `lap` sets the share of the frame they cover at the neutral
 *     head pose. Also fixed to the torso.
 *
 * Frames. Head frame of docs/interfaces.md section 1 (x right, y up, z
 * back, the camera looks along -z); the torso frame is the head frame at
 * zero head angles (the head angles of sim/head.h are relative to it); a
 * pinhole camera of focal length f pixels. Head angles in rad, as
 * head_angles() gives them (pitch < 0: looking down).
 * docs/scene.md, "Props", gives the geometry and the reasons.
 */
#ifndef HOST_SIM_SCENE_PROPS_H
#define HOST_SIM_SCENE_PROPS_H

#include <stdint.h>

#include "scene.h"

/* The most overlays one frame of props needs. */
#define PROPS_MAX_POLYS 16

typedef struct {
    double f;          /* pixels, focal length (ridegen: the frame height, the room's
                          3 m seen at 3 m) */
    int tablet;        /* 1: draw the tablet (WAD), 0: not */
    double dist;       /* mm, eye to the tablet's centre (default 380) */
    double drop;       /* deg, the tablet centre below the torso's horizontal (default 50) */
    double follow;     /* 0..1, share of the head's rotation (about the posture
                          roll 0, pitch pitch0, yaw 0) the tablet follows; 0 torso-fixed
                          (default), 1 head-fixed */
    double pitch0;     /* rad, the rider's mean head pitch (follow's reference) */
    double hands;      /* 0..0.6, share of the tablet's face covered by hands and
                          stylus (0: none) */
    double hand_move;  /* 0..1, how far the writing hand travels over the page (1 default:
                          along the text lines and down the page; 0: at the page centre) */
    double lap;        /* 0..0.5, share of the frame covered by knees and arm rests at the
                          neutral head pose (0: none) */
    uint64_t seed;     /* lumas and the hand's path */
} props_t;

/* dist 380, drop 50, follow 0, pitch0 0, hands 0, hand_move 1, lap 0, tablet 0,
 * seed 1; f must be set. */
void props_default(props_t *p);

/* Per-ride set-up (the prop sizes that give the asked shares): 0, or -1
 * on bad parameters. W, H: the frame in pixels. */
typedef struct {
    props_t p;
    int W, H;
    double hand_scale;   /* hand sizes times this */
    double lap_h;        /* px, height of the lap props at the neutral pose */
    double luma_knee, luma_rest, luma_skin, luma_sleeve, luma_body;
    double ph[4];        /* phases of the hand's path */
} props_ride_t;

int props_init(props_ride_t *pr, const props_t *p, int W, int H);

/* The overlays of the frame at time t (s) for head angles roll, pitch, yaw
 * (rad, relative to the torso) into out (PROPS_MAX_POLYS): their count. The
 * tablet's screen page is a polygon of luma SCENE_PROPS_PAGE_L followed by
 * its text layer. */
#define SCENE_PROPS_PAGE_L 226.0
int props_frame(const props_ride_t *pr, double t, double roll, double pitch, double yaw,
                scene_poly_t *out);

/* The same with the neck pitch posture (rad, head_apply_posture's: applied
 * after roll, pitch and yaw, about the head's x axis; ridegen --room paper
 * passes --head-motion paper's) as the last rotation of the head relative
 * to the torso. The tablet does not follow it (the stand holds the tablet
 * where the flexed head looks at it; --tablet-follow shares the rest of the
 * head's motion). posture 0 is props_frame, byte for byte. */
int props_frame_posture(const props_ride_t *pr, double t, double roll, double pitch, double yaw,
                        double posture, scene_poly_t *out);

/* Area of the polygon (x[i], y[i]) clipped to the rectangle [x0, x1] x
 * [y0, y1] (either winding; a simple polygon). */
double props_clip_area(const double *x, const double *y, int n, double x0, double x1,
                       double y0, double y1);

#endif
