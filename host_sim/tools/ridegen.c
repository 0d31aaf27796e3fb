/*
 * ridegen: synthetic ride of the paper's study (host only). Writes a head
 * IMU recording (CSV, docs/interfaces.md section 2) and optionally a head-camera
 * video (Y4M Cmono, section 3) for the LAD or WAD riding condition.
 *
 * Path. Four rotation centres C0..C3 on a line, 2.5 m apart (X = 0, 2.5,
 * 5, 7.5 m; the loop spans 10 m x 2.5 m inside the 12.5 m x 6 m room), turn
 * radius R = 1.25 m, so neighbouring circles touch. One loop is eight half
 * circles: out over C0 (right), C1 (left), C2 (right), C3 (left), around C3
 * (left) and back over C2 (right), C1 (left), C0 (right): every circle is
 * driven once in full, two clockwise and two counter-clockwise, so left and
 * right turns are equal (half-turn counts never differ by more than one).
 * Loop length 8 pi R = 31.4 m. The curvature changes sign at the touching
 * points through a 0.4 m raised-cosine transition (finite jerk); heading is
 * its exact integral.
 *
 * Speed. Raised-cosine ramp from 0 to V in 6 s, cruise, ramp down to 0 in
 * the last 6 s of driving (--drive-minutes), then stopped. V is the largest
 * speed with V <= 1.67 m/s (6 km/h) and V^2 / R <= 0.95 * 1.7 m/s^2
 * (1.43 m/s); the horizontal speed and |a| = |(dv/dt, v^2 kappa)| are
 * checked at every IMU sample, and generation fails if a limit is broken.
 *
 * Head (relative to the chair): roll away from the turn (passive response,
 * -3 deg per m/s^2 of lateral acceleration, 0.2 s lag), pitch with the
 * longitudinal acceleration (2 deg per m/s^2, 0.2 s lag), seeded smooth
 * random roll/pitch/yaw (sum of sinusoids) and occasional glances (yaw);
 * WAD adds a constant pitch down of 35 deg (looking at the tablet), smaller
 * glances (the head model and IMU shared with synthride: sim/head.h). IMU at 100 Hz: w = body rate of the head attitude, f = R^T (a +
 * g_up), white noise (0.03 m/s^2, 0.004 rad/s) and a seeded constant bias.
 * That is --realism none (the default). --realism paper (docs/scene.md):
 * --head-motion paper, the same own motion and glances in both conditions
 * and WAD's tablet posture (the person's stand flexion) as a neck pitch
 * applied last, lowered from upright between 2 and 5 s (sim/participant.h);
 * --imu-model icm20948, the ICM-20948's noise, offsets, drift and 16-bit
 * quantisation (sim/imu_model.h) in the IMU's mounted frame; --content
 * paper (below); and the camera's paper preset (below).
 *
 * Video (frame i at t = i / fps). LAD: SCENE_ROOM at the true theta_g =
 * dm_atan2(g_y, g_x) of the head attitude, shift = -3 m x (chair heading + head
 * yaw) so the room pans as the chair turns (a wall about 3 m away). WAD: the
 * tablet is fixed to the head, so SCENE_TABLET at a constant theta_g of 90
 * fills the lower 80 % of the frame; the top 20 % rows show the room at the
 * true theta_g (the part of the room visible above the tablet).
 *
 * Scene content (docs/scene.md, "Scene content"; every default draws the
 * frames above, byte for byte):
 *   --decor D   non-vertical clutter in the room, density 0..4 (people with
 *               slanted limbs, chairs and tables at angles, crooked posters,
 *               windows and room corners in perspective; 2 items
 *               per 1.8 m bay at 1), both conditions;
 *   --lap S     LAD: knees and the wheelchair's arm rests at the bottom of
 *               the frame, covering the share S (0..0.5) of it at the
 *               neutral head pose; fixed to the torso, so they turn with
 *               minus the head's roll and shift with its pitch and yaw;
 *   --tablet stand  WAD: the tablet hangs on a neck stand (fixed to the
 *               torso, which moves with the chair): the DPT-RP1 (302.6 x
 *               224 mm) --tablet-dist mm from the eye (380), --tablet-drop
 *               deg below the torso's horizontal (50), drawn per frame by
 *               an exact projection over the whole room, which is seen at
 *               the head's pitch (the wall 3 m ahead); --tablet-follow F
 *               (0..1, 0) lets it follow that share of the head's rotation
 *               about the rider's posture (1: head-fixed);
 *               --tablet head (default): the head-fixed page above;
 *   --hands S   WAD with --tablet stand: the writing hand (forearm, stylus)
 *               and the holding hand cover the share S (0..0.6) of the
 *               tablet's face;
 *   --room-pitch on  LAD: the room is seen at the head's pitch (the wall
 *               3 m ahead pans vertically by 3 dm_tan(pitch) m), as under WAD
 *               with --tablet stand (there always);
 *   --room flat|paper  flat (default): the wall plane above; paper: the
 *               paper's 12.5 m x 6 m room in perspective (sim/room3d.h),
 *               seen from the eye 1.2 m over the chair's place on the path
 *               (path_pos: the loop starts at room X 1.25, Z 3, facing -Z)
 *               at the head's attitude, focal length H px; the props above
 *               over it; part of --realism paper, not of --content paper;
 *   --room-clutter C  paper room: the clutter of a laboratory in use
 *               (sim/room3d_clutter.h: monitors, laptops, binders and
 *               boxes on the tables, standing people, tripods, boards
 *               leaning on the walls, boxes on the floor), density 0..4
 *               (default 0; --realism paper: PAPER_ROOM_CLUTTER);
 *   --content none|paper  all of them at once: none is today's frames,
 *               paper the values of docs/scene.md, "The paper preset"
 *               (options given explicitly take precedence, in any order).
 * The head angles relative to the chair (sim/head.h) are those relative to
 * the torso: the torso is taken to move with the chair.
 *
 * Deterministic: the same options give byte-identical files.
 * Summary on stderr: max speed, max |a|, completed left / right half turns.
 * Camera (--realism none|paper and one option per effect; docs/scene.md,
 * "Camera realism"). none, the default: the rendered frames as they are
 * (no camera code runs: today's bytes). Otherwise each rendered frame goes
 * through what a head camera does, in its order (sim/camfx.h): motion blur
 * from the head's angular rate over the exposure (from the attitude at
 * t -+ t_exp / 2), barrel distortion, vignetting, auto-exposure, shot and
 * read noise and the fixed-pattern PRNU / DSNU (from the seed); then
 * compression (sim/camcodec.h: H.264 by libx264 or MJPEG, through
 * libavcodec) and decoding back, at a camera's bit rate. paper: the preset
 * of camfx.c's table; any knob given overrides it. When the camera draws
 * sensor noise the scene renders without its own.
 *
 * Deterministic: the same options give byte-identical files (the camera
 * too, on every x86-64 CPU: tests/test_camfx.sh).
 * Summary on stderr: max speed, max |a|, completed left / right half turns;
 * with a codec, the video's bit rate against its target.
 *
 * Output files are written as FILE.partial and renamed to FILE only when
 * both (IMU and video) are complete; on any failure the .partial files are
 * removed and an earlier FILE is left unchanged (io/outfile.h; FILE "-" is
 * standard output, for one of the two). Streaming, `--video -` with an IMU
 * FILE: the IMU file is committed as soon as it is complete, before the
 * first frame, so that a reader at the other end of the pipe (msisim --imu
 * FILE --video -) can open it; a later video failure then leaves it. Exit status: 0 ok,
 * 1 a speed/acceleration limit was violated, 2 usage error, 3 an output
 * could not be written.
 */
#include <errno.h>
#include <math.h>
#include "../sim/dmath.h"
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../io/outfile.h"
#include "../sim/head.h"
#include "../sim/imu_model.h"
#include "../sim/participant.h"
#include "../sim/room3d.h"
#include "../sim/room3d_clutter.h"
#include "../ref/svc_ref.h"
#include "../sim/camcodec.h"
#include "../sim/camfx.h"
#include "../sim/scene.h"
#include "../sim/scene_props.h"
#include "../version.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

#define TURN_R 1.25          /* m */
#define TRANS_L 0.4          /* m, curvature transition length */
#define V_MAX 1.67           /* m/s */
#define A_MAX 1.7            /* m/s^2 */
#define RAMP_S 6.0           /* s */
#define IMU_DT 0.01          /* s */
#define WALL_D 3.0           /* m, pan distance */
#define WAD_ROOM_FRAC 0.2
#define EYE_H 1.2            /* m, the seated rider's eye above the floor (the flat room's) */
#define ROOM_X0 1.25         /* m, room X of the path's start (the loop spans X 1.25 .. 11.25) */
#define ROOM_Z0 3.0          /* m, room Z of the path's start (the loop spans Z 1.75 .. 4.25) */

enum { LAD = 0, WAD = 1 };

/* Half-circle turn directions of one loop: +1 left (CCW from above), -1 right. */
static const int loop_sign[8] = {-1, +1, -1, +1, +1, -1, +1, -1};

typedef struct {
    int cond;
    double total_s, drive_s, V;
    head_params_t head;
    participant_t person; /* the rider (participant_default unless --participant) */
    int mounted;          /* --participant: the IMU has person's mounting error */
    head_random_t rnd; /* head-motion phases and amplitudes, IMU biases, noise stream */
    imu_model_t imu;   /* --imu-model (IMU_MODEL_BASIC: head.c's bias and noise) */
} ride_t;

/* --realism presets and their parts (docs/scene.md): none = the rides
 * before the options, bit for bit; paper = --head-motion paper --imu-model
 * icm20948. */
enum { HEAD_BASIC = 0, HEAD_PAPER = 1 };


/* ---- speed and arc length (analytic) ---- */

static double speed(const ride_t *r, double t)
{
    double T = r->drive_s, v = r->V;
    if (t <= 0 || t >= T) {
        return 0;
    }
    if (t < RAMP_S) {
        v *= 0.5 - 0.5 * dm_cos(PI * t / RAMP_S);
    }
    if (t > T - RAMP_S) {
        v *= 0.5 - 0.5 * dm_cos(PI * (T - t) / RAMP_S);
    }
    return v;
}

static double accel_long(const ride_t *r, double t)
{
    double T = r->drive_s, a = 0;
    if (t <= 0 || t >= T) {
        return 0;
    }
    if (t < RAMP_S) {
        a = r->V * 0.5 * PI / RAMP_S * dm_sin(PI * t / RAMP_S);
        if (t > T - RAMP_S) { /* overlapping ramps (very short drive) */
            a = a * (0.5 - 0.5 * dm_cos(PI * (T - t) / RAMP_S)) -
                r->V * (0.5 - 0.5 * dm_cos(PI * t / RAMP_S)) * 0.5 * PI / RAMP_S *
                    dm_sin(PI * (T - t) / RAMP_S);
        }
    } else if (t > T - RAMP_S) {
        a = -r->V * 0.5 * PI / RAMP_S * dm_sin(PI * (T - t) / RAMP_S);
    }
    return a;
}

/* integral of v over [0, t] for the ramp-up / cruise / ramp-down shape */
static double ramp_int(double V, double t) /* integral of V(0.5-0.5cos(pi x/T)) */
{
    return V * (0.5 * t - 0.5 * RAMP_S / PI * dm_sin(PI * t / RAMP_S));
}

static double arclen(const ride_t *r, double t)
{
    double T = r->drive_s, V = r->V, s;
    if (t <= 0 || T <= 0) {
        return 0;
    }
    if (T < 2 * RAMP_S) { /* degenerate: numeric (Simpson, fine grid) */
        int n = 2000, i;
        double h, sum = 0, te = t < T ? t : T;
        h = te / n;
        for (i = 0; i <= n; i++) {
            double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
            sum += w * speed(r, i * h);
        }
        return sum * h / 3;
    }
    if (t > T) {
        t = T;
    }
    if (t <= RAMP_S) {
        return ramp_int(V, t);
    }
    s = ramp_int(V, RAMP_S);
    if (t <= T - RAMP_S) {
        return s + V * (t - RAMP_S);
    }
    s += V * (T - 2 * RAMP_S);
    /* ramp down: v = V(0.5 - 0.5 dm_cos(pi (T - x)/RAMP_S)), x in [T-RAMP_S, t] */
    return s + ramp_int(V, RAMP_S) - ramp_int(V, T - t);
}

/* ---- path geometry: curvature and heading as functions of arc length ---- */

static int seg_sign(long i)
{
    long k = i % 8;
    if (k < 0) {
        k += 8;
    }
    return loop_sign[k];
}

/* curvature (1/m, + = left) and heading (rad, integral of curvature) at s */
static void path_at(double s, double *kappa, double *psi)
{
    const double L = PI * TURN_R, h = TRANS_L / 2;
    long i = (long)floor(s / L), ib;
    double u = s - (double)i * L, x, a, b, k, p;
    long loops = i / 8; /* each loop nets zero heading */
    long j;
    /* step-curvature heading: sum of complete segments of this loop */
    p = 0;
    for (j = loops * 8; j < i; j++) {
        p += seg_sign(j) * PI;
    }
    p += seg_sign(i) * u / TURN_R;
    k = seg_sign(i) / TURN_R;
    /* nearest boundary */
    ib = (u < L / 2) ? i : i + 1;
    x = s - (double)ib * L;
    a = seg_sign(ib - 1) / TURN_R;
    b = seg_sign(ib) / TURN_R;
    if (ib > 0 && fabs(x) < h && a != b) {
        double z = PI * (x + h) / (2 * h);
        k = a + (b - a) * 0.5 * (1 - dm_cos(z));
        p += (b - a) * ((x + h) / 2 - h / PI * dm_sin(z) - (x > 0 ? x : 0));
    }
    *kappa = k;
    *psi = p;
}

/* ---- path position (--room paper): the integral of the heading ---- */

/* Forward is (-sin psi, -cos psi) in world (x, z) (sim/head.c). The path
 * repeats every loop (8 half circles, heading net zero, the loop closes:
 * tests/test_room3d.c), so one loop is tabulated at POS_DS steps by
 * Simpson's rule and a point between nodes is integrated from the node
 * below (Simpson again, at most POS_DS, error far below a millimetre). */
#define POS_DS 0.01 /* m */
#define LOOP_L (8 * PI * TURN_R)
static double *pos_x, *pos_z;
static long pos_n;

static void pos_step(double s0, double h, double *dx, double *dz)
{
    double k, p0, p1, p2;
    path_at(s0, &k, &p0);
    path_at(s0 + 0.5 * h, &k, &p1);
    path_at(s0 + h, &k, &p2);
    *dx = -h / 6 * (dm_sin(p0) + 4 * dm_sin(p1) + dm_sin(p2));
    *dz = -h / 6 * (dm_cos(p0) + 4 * dm_cos(p1) + dm_cos(p2));
}

static int pos_init(void)
{
    long i;
    if (pos_x) {
        return 0;
    }
    pos_n = (long)ceil(LOOP_L / POS_DS) + 1;
    pos_x = malloc((size_t)(pos_n + 1) * sizeof *pos_x);
    pos_z = malloc((size_t)(pos_n + 1) * sizeof *pos_z);
    if (!pos_x || !pos_z) {
        return -1;
    }
    pos_x[0] = pos_z[0] = 0;
    for (i = 0; i < pos_n; i++) {
        double dx, dz;
        pos_step(i * POS_DS, POS_DS, &dx, &dz);
        pos_x[i + 1] = pos_x[i] + dx;
        pos_z[i + 1] = pos_z[i] + dz;
    }
    return 0;
}

/* The chair's place (m, world x and z from its start point) at arc length s. */
static void path_pos(double s, double *x, double *z)
{
    double u = s - floor(s / LOOP_L) * LOOP_L, dx, dz;
    long i = (long)floor(u / POS_DS);
    i = i < 0 ? 0 : i >= pos_n ? pos_n - 1 : i;
    pos_step(i * POS_DS, u - i * POS_DS, &dx, &dz);
    *x = pos_x[i] + dx;
    *z = pos_z[i] + dz;
}

/* Chair heading (rad), yaw rate (rad/s), lateral acceleration (m/s^2, + left) */
static void chair(const ride_t *r, double t, double *psi, double *yr,
                  double *alat)
{
    double k, v = speed(r, t);
    path_at(arclen(r, t), &k, psi);
    *yr = v * k;
    *alat = v * v * k;
}

/* The default rider (participant_default): rolls away from the turn
 * (passive response, 3 deg per m/s^2), pitches with the longitudinal
 * acceleration (2 deg per m/s^2), both 0.2 s late; glances of 6 deg roll
 * and 30 deg yaw (0.3 of that under WAD, which also looks 35 deg down at
 * the tablet). --participant N draws another person (sim/participant.h). */

/* head angles relative to the chair at t (rad; sim/head.h) */
static void head_rel(const ride_t *r, double t, double *ro, double *pi, double *ya)
{
    const double lag = 0.2;
    double psi, yr, alat;
    chair(r, t - lag, &psi, &yr, &alat);
    head_angles(&r->head, &r->rnd, t, alat, accel_long(r, t - lag), ro, pi, ya);
}

/* head attitude (head -> world, world y up); *pan = chair heading + head yaw */
static void attitude(const ride_t *r, double t, double q[4], double *pan)
{
    double ro, pi, ya, psi, yr, alat;
    head_rel(r, t, &ro, &pi, &ya);
    chair(r, t, &psi, &yr, &alat);
    head_attitude(psi, ro, pi, ya, q);
    if (r->head.posture != 0.0) {
        head_apply_posture(head_posture(&r->head, t), q);
    }
    if (pan) {
        *pan = psi + ya;
    }
}

static void attitude_at(void *ctx, double t, double q[4])
{
    attitude(ctx, t, q, NULL);
}

static void imu_sample(ride_t *r, double t, double f[3], double w[3])
{
    double psi, k, sp = speed(r, t);
    path_at(arclen(r, t), &k, &psi);
    if (r->imu.kind == IMU_MODEL_BASIC) {
        head_imu_sample(attitude_at, r, t, psi, accel_long(r, t), sp * sp * k, &r->rnd, 1.0, f, w);
    } else {
        head_imu_clean(attitude_at, r, t, psi, accel_long(r, t), sp * sp * k, f, w);
    }
    if (r->mounted) {
        participant_mount(&r->person, f);
        participant_mount(&r->person, w);
    }
    if (r->imu.kind != IMU_MODEL_BASIC) {
        imu_model_apply(&r->imu, t, f, w); /* the part reads in its own (mounted) frame */
    }
}

static double true_theta_g(const ride_t *r, double t, double *pan)
{
    double q[4], g[3];
    attitude(r, t, q, pan);
    svc_ref_gravity(q, g);
    return dm_atan2(g[1], g[0]) / DEG;
}

static void ride_init(ride_t *r, int cond, double total_s, double drive_s,
                      uint64_t seed, const uint64_t *person, int head_motion,
                      imu_model_kind_t imu_kind)
{
    memset(r, 0, sizeof *r);
    r->cond = cond;
    r->total_s = total_s;
    r->drive_s = drive_s;
    r->V = sqrt(0.95 * A_MAX * TURN_R);
    if (r->V > V_MAX) {
        r->V = V_MAX;
    }
    if (person) {
        participant_draw(&r->person, *person);
        r->mounted = 1;
    } else {
        participant_default(&r->person);
    }
    if (head_motion == HEAD_PAPER) {
        participant_head_paper(&r->person, cond == WAD, &r->head);
    } else {
        participant_head(&r->person, cond == WAD, &r->head);
    }
    head_random_init(&r->rnd, seed, 0x7654321ULL + (uint64_t)cond, 1.0);
    imu_model_init(&r->imu, imu_kind, seed, 0x1A2B3C4DULL + (uint64_t)cond);
}

/* The IMU CSV and the video, under FILE.partial until both are complete. */
static outfile_t imu_out, video_out;

/* Drop both outputs (an earlier FILE stays as it was): exit status 3. */
static int write_failed(void)
{
    outfile_abort(&imu_out);
    outfile_abort(&video_out);
    return 3;
}

/* The usage on stderr after msg (a usage error, returns 2), or the whole
 * help on stdout (msg NULL). */
static int usage(const char *msg)
{
    FILE *o = msg ? stderr : stdout;
    if (msg) {
        fprintf(stderr, "ridegen: %s\n", msg);
    }
    fprintf(o,
            "usage: ridegen --condition LAD|WAD [--minutes M] [--drive-minutes D]\n"
            "               [--seed N] [--participant P] [--width W --height H] [--fps F]\n"
            "               [--realism none|paper] [--head-motion basic|paper]\n"
            "               [--imu-model basic|icm20948|icm20948-raw] [--no-video]\n"
            "               [--content none|paper] [--decor D] [--lap S]\n"
            "               [--tablet head|stand] [--tablet-follow F] [--tablet-dist MM]\n"
            "               [--tablet-drop DEG] [--hands S] [--room-pitch on|off]\n"
            "               [--room flat|paper] [--room-clutter C]\n"
            "               [camera options]\n"
            "               --imu OUT.csv|- [--video OUT.y4m|-]   (at most one of them -, stdout)\n");
    if (msg) {
        fprintf(o, "(ridegen --help: all options)\n");
        return 2;
    }
    fprintf(o,
            "\n"
            "Generates one participant's ride of the paper's study (docs/study.md): the\n"
            "IMU recording of a car ride and, unless --no-video, the head camera's video.\n"
            "\n"
            "Options:\n"
            "  --condition LAD|WAD  looking-ahead or working-at-a-display condition (required)\n"
            "  --minutes M          total length in minutes (default 25)\n"
            "  --drive-minutes D    minutes of driving, then stopped (default 20); the\n"
            "                       speed and |a| limits are checked at every sample\n"
            "  --seed N             seed of the head's random motion and the IMU noise\n"
            "                       (default 1)\n"
            "  --participant P      draw participant P (head response, IMU mounting\n"
            "                       error: sim/participant.h); default: the default rider\n"
            "  --width W, --height H  video size in pixels, 1..16384, aspect at most 8:1\n"
            "                       (default 320 x 128)\n"
            "  --fps F              video frame rate, 1..1000 (default 30)\n"
            "  --realism none|paper the realism preset (default none: the rides as before\n"
            "                       the option, bit for bit); paper = --head-motion paper\n"
            "                       --imu-model icm20948 --content paper --room paper and\n"
            "                       the camera's paper preset (docs/scene.md); the options below\n"
            "                       override its parts\n"
            "  --head-motion basic|paper  the head motion by condition: basic (WAD a\n"
            "                       constant 35 deg pitch, smaller glances) or paper\n"
            "                       (docs/scene.md \"Head motion by condition\")\n"
            "  --imu-model basic|icm20948|icm20948-raw  the IMU's errors: basic (white\n"
            "                       noise, small bias) or the ICM-20948's noise, offsets,\n"
            "                       drift and 16-bit quantisation (raw: gyro not zeroed)\n"
            "  --no-video           write no video (--video is ignored)\n"
            "  --content none|paper scene content preset: none today's frames (default),\n"
            "                       paper the options below at docs/scene.md's preset;\n"
            "                       options given explicitly take precedence\n"
            "  --decor D            non-vertical clutter (people, furniture at angles,\n"
            "                       crooked posters, perspective), density 0..4 (default 0)\n"
            "  --lap S              LAD: knees and arm rests cover the share S of the\n"
            "                       frame, 0..0.5 (default 0)\n"
            "  --tablet head|stand  WAD: head-fixed page (default) or the tablet on a\n"
            "                       neck stand, fixed to the torso\n"
            "  --tablet-follow F    stand: share of the head's rotation it follows, 0..1 (0)\n"
            "  --tablet-dist MM     stand: eye to tablet centre, 100..2000 mm (380)\n"
            "  --tablet-drop DEG    stand: tablet centre below the horizontal, -60..80 (50)\n"
            "  --hands S            stand: hands and stylus cover the share S of the\n"
            "                       tablet, 0..0.6 (default 0)\n"
            "  --room flat|paper    the room: flat, a wall plane about 3 m away panned and\n"
            "                       turned with the head (today's frames), or paper, the\n"
            "                       paper's 12.5 x 6 m room in perspective from the chair's\n"
            "                       place on the slalom and the head's attitude (tables,\n"
            "                       chairs, whiteboards with posters; docs/scene.md);\n"
            "                       default flat, paper under --realism paper\n"
            "  --room-clutter C     paper room: monitors, laptops, binders on the tables,\n"
            "                       people, tripods, leaning boards, floor boxes; density\n"
            "                       0..4 (default 0; --realism paper: 1)\n"
            "  --room-pitch on|off  LAD: the room seen at the head's pitch (default off;\n"
            "                       always on with --tablet stand under WAD)\n"
            "  --imu OUT.csv|-      the IMU CSV (docs/interfaces.md section 2); '-': stdout\n"
            "  --video OUT.y4m|-    the video as YUV4MPEG2 (gray); '-': stdout\n"
            "  --version            print the version and exit\n"
            "  -h, --help           this text\n");
    fprintf(o,
            "\n"
            "Camera realism (docs/scene.md, \"Camera realism\"): what a real head camera\n"
            "makes of the rendered frames; --realism's preset, then any knob overrides it:\n"
            "  --shot-noise G       shot noise, variance G x signal (DN^2 per DN, at gain 1)\n"
            "  --read-noise SD      read noise, DN rms\n"
            "  --prnu F             pixel gain non-uniformity, fraction rms (fixed per seed)\n"
            "  --dsnu SD            dark offset non-uniformity, DN rms (fixed per seed)\n"
            "  --exposure-ms T      exposure time, ms: motion blur from the head's rate\n"
            "  --focal-px F         focal length, pixels (0: the frame height, the scene's)\n"
            "  --auto-exposure on|off  gain controller on the mean luma\n"
            "  --ae-target DN       the mean luma it aims at (default 118)\n"
            "  --ae-lag N           its time constant, frames (default 8)\n"
            "  --vignette F         fraction of light lost at the frame corners (cos^4 law)\n"
            "  --distortion K1,K2   radial lens distortion (K1 < 0: barrel)\n"
            "  --codec h264|mjpeg|none  compression, decoded back (FFmpeg's libavcodec)\n"
            "  --bitrate KBPS       its bit rate, kbit/s (default: the preset's bits per\n"
            "                       pixel, 0.29 for paper: a 720p30 camera at 8 Mbit/s)\n"
            "The scene's own noise (2 DN) is left out when shot or read noise is on.\n"
            "\n"
            "Exit status: 0 ok, 1 limit violated, 2 usage error, 3 output not written\n"
            "(outputs appear only when complete; see docs/study.md).\n");
    return 0;
}

static int parse_num(const char *s, double lo, double hi, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v) || v < lo || v > hi) {
        return -1;
    }
    *out = v;
    return 0;
}

/* The scene content of --content paper (docs/scene.md, "The paper preset"). */
#define PAPER_DECOR 1.0
#define PAPER_LAP 0.08
#define PAPER_HANDS 0.12
#define PAPER_FOLLOW 0.5
/* --realism paper's clutter in the perspective room (docs/scene.md,
 * "Clutter in the perspective room": as much as a plausible laboratory
 * holds, which real indoor frames' edge histograms ask for; measured on
 * the calibration cohort) */
#define PAPER_ROOM_CLUTTER 1.0

/* The largest aspect ratio of the video, either way (width / height or
 * height / width). Real cameras stay under 3:1. The renderer (sim/scene.h)
 * takes any (the VVP tests render odd shapes such as 1000 x 3), but the
 * tablet's page layout, sized by the image diagonal in units of its height,
 * grows with the square of the ratio: 4000 x 8 took over a minute for 18
 * frames. */
#define MAX_ASPECT 8

/* The command line. */
typedef struct {
    int cond, width, height, fps;
    double minutes, drive_min;
    uint64_t seed, person;
    int has_person;                    /* --participant given */
    int realism;                       /* 0 none, 1 paper */
    int head_motion;                   /* HEAD_*, -1: the preset's */
    int imu_model;                     /* imu_model_kind_t, -1: the preset's */
    const char *imu_path, *video_path; /* video_path NULL: no video */
    /* scene content (docs/scene.md); the defaults draw today's frames */
    double decor;      /* --decor: non-vertical clutter density, 0..4 */
    double lap;        /* --lap: LAD, share of the frame under knees and arm rests */
    int stand;         /* --tablet stand (1) or head (0): WAD's tablet */
    double hands;      /* --hands: WAD stand, share of the tablet under the hands */
    double tab_dist, tab_drop, tab_follow; /* --tablet-dist mm, --tablet-drop deg, --tablet-follow */
    int room_pitch;    /* --room-pitch on: the room seen at the head's pitch (LAD) */
    int room;          /* --room: 0 flat (the wall plane), 1 paper (the perspective room,
                          sim/room3d.h); -1 until parsed: the preset's */
    double room_clutter; /* --room-clutter: the perspective room's clutter density, 0..4;
                            -1 until parsed: the preset's */
    camfx_params_t cam;                /* the camera: --realism, then the knobs */
} opts_t;

/* A camera knob: option name, its field of camfx_params_t, range. */
typedef struct {
    const char *name;
    size_t off;
    double lo, hi;
} knob_t;

static const knob_t knobs[] = {
    {"--shot-noise", offsetof(camfx_params_t, shot), 0, 100},
    {"--read-noise", offsetof(camfx_params_t, read), 0, 100},
    {"--prnu", offsetof(camfx_params_t, prnu), 0, 0.5},
    {"--dsnu", offsetof(camfx_params_t, dsnu), 0, 50},
    {"--exposure-ms", offsetof(camfx_params_t, exposure_ms), 0, 1000},
    {"--focal-px", offsetof(camfx_params_t, focal_px), 0, 1e5},
    {"--ae-target", offsetof(camfx_params_t, ae_target), 1, 254},
    {"--ae-lag", offsetof(camfx_params_t, ae_lag), 1, 1000},
    {"--vignette", offsetof(camfx_params_t, vignette), 0, 0.95},
    {"--bitrate", offsetof(camfx_params_t, bitrate_kbps), 1, 1e6},
};
#define NKNOBS (sizeof knobs / sizeof knobs[0])

/* Parse the command line into o: 0, or the exit status (usage printed). */
static int parse_args(int argc, char **argv, opts_t *o)
{
    int no_video = 0, i, content = -1, given = 0;
    double v;
    const char *realism = "none";
    /* the knobs given, applied over the preset after the loop */
    double kval[NKNOBS], k1 = 0, k2 = 0;
    int kset[NKNOBS] = {0}, dist_set = 0, ae = -1, codec = -1;
    size_t j;
    o->cond = -1;
    o->width = 320;
    o->height = 128;
    o->fps = 30;
    o->minutes = 25;
    o->drive_min = 20;
    o->seed = 1;
    o->has_person = 0;
    o->realism = 0;
    o->head_motion = -1;
    o->imu_model = -1;
    o->imu_path = o->video_path = NULL;
    o->decor = o->lap = o->hands = 0.0;
    o->stand = 0;
    o->tab_dist = 380.0;
    o->tab_drop = 50.0;
    o->tab_follow = 0.0;
    o->room_pitch = 0;
    o->room = -1;
    o->room_clutter = -1.0;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--no-video")) {
            no_video = 1;
            continue;
        }
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(NULL);
            exit(0);
        }
        if (!strcmp(a, "--version")) {
            printf("ridegen %s\n", SVCVV_VERSION);
            exit(0);
        }
        if (!val) {
            return usage("missing value or unknown option");
        }
        i++;
        if (!strcmp(a, "--condition")) {
            if (!strcmp(val, "LAD")) {
                o->cond = LAD;
            } else if (!strcmp(val, "WAD")) {
                o->cond = WAD;
            } else {
                return usage("--condition must be LAD or WAD");
            }
        } else if (!strcmp(a, "--minutes")) {
            if (parse_num(val, 1.0 / 6000, 1e4, &o->minutes)) {
                return usage("bad --minutes");
            }
        } else if (!strcmp(a, "--drive-minutes")) {
            if (parse_num(val, 0, 1e4, &o->drive_min)) {
                return usage("bad --drive-minutes");
            }
        } else if (!strcmp(a, "--seed") || !strcmp(a, "--participant")) {
            char *end;
            uint64_t v64;
            errno = 0;
            v64 = strtoull(val, &end, 10);
            if (errno || end == val || *end || val[0] == '-') {
                return usage(a[2] == 's' ? "bad --seed" : "bad --participant");
            }
            if (a[2] == 's') {
                o->seed = v64;
            } else {
                o->person = v64;
                o->has_person = 1;
            }
        } else if (!strcmp(a, "--width") || !strcmp(a, "--height") ||
                   !strcmp(a, "--fps")) {
            if (parse_num(val, 1, !strcmp(a, "--fps") ? 1000 : SCENE_MAX_DIM, &v) ||
                v != floor(v)) {
                return usage("bad --width, --height or --fps");
            }
            if (a[2] == 'w') {
                o->width = (int)v;
            } else if (a[2] == 'h') {
                o->height = (int)v;
            } else {
                o->fps = (int)v;
            }
        } else if (!strcmp(a, "--content")) {
            if (!strcmp(val, "paper")) {
                content = 1;
            } else if (!strcmp(val, "none")) {
                content = 0;
            } else {
                return usage("--content must be none or paper");
            }
        } else if (!strcmp(a, "--decor")) {
            if (parse_num(val, 0, 4, &o->decor)) {
                return usage("bad --decor (0..4)");
            }
            given |= 1;
        } else if (!strcmp(a, "--lap")) {
            if (parse_num(val, 0, 0.5, &o->lap)) {
                return usage("bad --lap (0..0.5)");
            }
            given |= 2;
        } else if (!strcmp(a, "--hands")) {
            if (parse_num(val, 0, 0.6, &o->hands)) {
                return usage("bad --hands (0..0.6)");
            }
            given |= 4;
        } else if (!strcmp(a, "--tablet")) {
            if (!strcmp(val, "stand")) {
                o->stand = 1;
            } else if (!strcmp(val, "head")) {
                o->stand = 0;
            } else {
                return usage("--tablet must be head or stand");
            }
            given |= 8;
        } else if (!strcmp(a, "--tablet-follow")) {
            if (parse_num(val, 0, 1, &o->tab_follow)) {
                return usage("bad --tablet-follow (0..1)");
            }
            given |= 16;
        } else if (!strcmp(a, "--room")) {
            if (!strcmp(val, "flat")) {
                o->room = 0;
            } else if (!strcmp(val, "paper")) {
                o->room = 1;
            } else {
                return usage("--room must be flat or paper");
            }
        } else if (!strcmp(a, "--room-clutter")) {
            if (parse_num(val, 0, ROOM3D_CLUTTER_MAX, &o->room_clutter)) {
                return usage("bad --room-clutter (0..4)");
            }
        } else if (!strcmp(a, "--room-pitch")) {
            if (!strcmp(val, "on")) {
                o->room_pitch = 1;
            } else if (!strcmp(val, "off")) {
                o->room_pitch = 0;
            } else {
                return usage("--room-pitch must be on or off");
            }
            given |= 32;
        } else if (!strcmp(a, "--tablet-dist")) {
            if (parse_num(val, 100, 2000, &o->tab_dist)) {
                return usage("bad --tablet-dist (100..2000 mm)");
            }
        } else if (!strcmp(a, "--tablet-drop")) {
            if (parse_num(val, -60, 80, &o->tab_drop)) {
                return usage("bad --tablet-drop (-60..80 deg)");
            }
        } else if (!strcmp(a, "--realism")) {
            if (!strcmp(val, "none")) {
                o->realism = 0;
            } else if (!strcmp(val, "paper")) {
                o->realism = 1;
            } else {
                return usage("--realism must be none or paper");
            }
            realism = val;
        } else if (!strcmp(a, "--head-motion")) {
            if (!strcmp(val, "basic")) {
                o->head_motion = HEAD_BASIC;
            } else if (!strcmp(val, "paper")) {
                o->head_motion = HEAD_PAPER;
            } else {
                return usage("--head-motion must be basic or paper");
            }
        } else if (!strcmp(a, "--imu-model")) {
            imu_model_kind_t k;
            if (imu_model_parse(val, &k) != 0) {
                return usage("--imu-model must be basic, icm20948 or icm20948-raw");
            }
            o->imu_model = (int)k;
        } else if (!strcmp(a, "--auto-exposure")) {
            if (strcmp(val, "on") && strcmp(val, "off")) {
                return usage("--auto-exposure must be on or off");
            }
            ae = !strcmp(val, "on");
        } else if (!strcmp(a, "--codec")) {
            if (!strcmp(val, "h264")) {
                codec = CAMFX_CODEC_H264;
            } else if (!strcmp(val, "mjpeg")) {
                codec = CAMFX_CODEC_MJPEG;
            } else if (!strcmp(val, "none")) {
                codec = CAMFX_CODEC_NONE;
            } else {
                return usage("--codec must be h264, mjpeg or none");
            }
        } else if (!strcmp(a, "--distortion")) {
            char *end;
            errno = 0;
            k1 = strtod(val, &end);
            if (errno || end == val || *end != ',' ||
                (k2 = strtod(end + 1, &end), errno || *end) || !isfinite(k1) ||
                !isfinite(k2) || fabs(k1) > 0.5 || fabs(k2) > 0.5) {
                return usage("--distortion must be K1,K2, each within -0.5..0.5");
            }
            dist_set = 1;
        } else if (!strcmp(a, "--imu")) {
            o->imu_path = val;
        } else if (!strcmp(a, "--video")) {
            o->video_path = val;
        } else {
            for (j = 0; j < NKNOBS && strcmp(a, knobs[j].name); j++) {
            }
            if (j == NKNOBS) {
                return usage("unknown option");
            }
            if (parse_num(val, knobs[j].lo, knobs[j].hi, &kval[j])) {
                static char m[80];
                snprintf(m, sizeof m, "bad %s (%g..%g)", knobs[j].name, knobs[j].lo, knobs[j].hi);
                return usage(m);
            }
            kset[j] = 1;
        }
    }
    camfx_preset(realism, &o->cam);
    for (j = 0; j < NKNOBS; j++) {
        if (kset[j]) {
            *(double *)((char *)&o->cam + knobs[j].off) = kval[j];
        }
    }
    if (dist_set) {
        o->cam.k1 = k1;
        o->cam.k2 = k2;
    }
    if (ae >= 0) {
        o->cam.ae = ae;
    }
    if (codec >= 0) {
        o->cam.codec = codec;
    }
    {
        char m[96], e[80];
        if (camfx_check(&o->cam, e, sizeof e) != 0) {
            snprintf(m, sizeof m, "camera: %s", e);
            return usage(m);
        }
    }
    if (o->cam.codec != CAMFX_CODEC_NONE && (o->width % 2 || o->height % 2)) {
        return usage("--codec needs an even --width and --height");
    }
    if (o->width > MAX_ASPECT * o->height || o->height > MAX_ASPECT * o->width) {
        return usage("--width / --height: aspect ratio at most 8:1");
    }
    if (o->cond < 0) {
        return usage("--condition is required");
    }
    if (content < 0) { /* --realism paper includes the scene content's preset */
        content = o->realism;
    }
    if (content) { /* the preset, under any option given explicitly */
        o->decor = given & 1 ? o->decor : PAPER_DECOR;
        o->lap = given & 2 ? o->lap : PAPER_LAP;
        o->stand = given & 8 ? o->stand : 1;
        o->hands = given & 4 ? o->hands : o->stand ? PAPER_HANDS : 0.0;
        o->tab_follow = given & 16 ? o->tab_follow : PAPER_FOLLOW;
        o->room_pitch = given & 32 ? o->room_pitch : 1;
    }
    if (o->cond == WAD && !o->stand && o->hands > 0) {
        return usage("--hands needs --tablet stand");
    }
    if (!o->imu_path) {
        return usage("--imu is required");
    }
    if (no_video) {
        o->video_path = NULL;
    }
    if (o->head_motion < 0) {
        o->head_motion = o->realism ? HEAD_PAPER : HEAD_BASIC;
    }
    if (o->imu_model < 0) {
        o->imu_model = o->realism ? (int)IMU_MODEL_ICM20948 : (int)IMU_MODEL_BASIC;
    }
    if (o->room < 0) { /* the perspective room is --realism paper's (not --content's) */
        o->room = o->realism;
    }
    if (o->room_clutter < 0) {
        o->room_clutter = o->realism ? PAPER_ROOM_CLUTTER : 0.0;
    }
    if (!strcmp(o->imu_path, "-") && o->video_path && !strcmp(o->video_path, "-")) {
        return usage("--imu - and --video - cannot both use standard output");
    }
    return 0;
}

/* What the summary and the limit check need. */
typedef struct {
    double max_v, max_a; /* m/s, m/s^2 */
    long left, right;    /* completed half turns */
} ride_stats_t;

/* Write the IMU CSV (finished, not yet committed) and measure the ride:
 * 0, or -1 with the message printed. */
static int write_imu(ride_t *r, ride_stats_t *st)
{
    long n, k;
    FILE *fi = imu_out.fp;
    n = (long)floor(r->total_s / IMU_DT + 0.5);
    fprintf(fi, "t,ax,ay,az,wx,wy,wz\n");
    for (k = 0; k < n; k++) {
        double t = k * IMU_DT, f[3], w[3], sp, al, kap, psi, a;
        imu_sample(r, t, f, w);
        sp = speed(r, t);
        path_at(arclen(r, t), &kap, &psi);
        al = accel_long(r, t);
        a = sqrt(al * al + sp * sp * kap * sp * sp * kap);
        if (sp > st->max_v) {
            st->max_v = sp;
        }
        if (a > st->max_a) {
            st->max_a = a;
        }
        fprintf(fi, "%.2f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", t, f[0], f[1],
                f[2], w[0], w[1], w[2]);
    }
    if (outfile_finish(&imu_out) != 0) {
        return -1;
    }
    {
        double tend = n > 0 ? (n - 1) * IMU_DT : 0;
        long segs = (long)floor(arclen(r, tend) / (PI * TURN_R)), j;
        for (j = 0; j < segs; j++) {
            if (seg_sign(j) > 0) {
                st->left++;
            } else {
                st->right++;
            }
        }
    }
    return 0;
}

/* The head-fixed tablet frame of WAD (theta_g 90, shift 0: the same bytes
 * at every frame, noise included, so it is drawn once): 0 or -1. */
static int render_tablet(scene_opts_t so, uint8_t *tablet)
{
    so.kind = SCENE_TABLET;
    so.theta_g = 90.0;
    so.shift = 0;
    return scene_render(&so, tablet, (size_t)so.width);
}

/* Render one frame at time t into img: LAD the room (and the lap props,
 * pr non-NULL); WAD with the tablet on the neck stand (stand) the room at
 * the head's pitch with the tablet and hands over it (pr); WAD with the
 * head-fixed tablet the room's top rows (only those are drawn:
 * scene_render_rows) over the tablet frame (tablet, from render_tablet).
 * 0 or -1. */
static int render_frame(const ride_t *r, scene_opts_t *so, double t, uint8_t *img,
                        const uint8_t *tablet, const props_ride_t *pr, int stand, int room_pitch,
                        const room3d_t *room)
{
    int width = so->width, room_rows = (int)floor(WAD_ROOM_FRAC * so->height + 0.5), nroom = 0;
    size_t npix = (size_t)width * (size_t)so->height;
    double pan, tg = true_theta_g(r, t, &pan);
    static scene_poly_t over[ROOM3D_MAX_FACES + PROPS_MAX_POLYS];
    so->kind = SCENE_ROOM;
    so->theta_g = tg;
    so->shift = -WALL_D * pan;
    so->nover = 0;
    if (room) { /* the perspective room from the eye over the chair's place */
        double q[4], eye[3], x, z;
        attitude(r, t, q, NULL);
        path_pos(arclen(r, t), &x, &z);
        eye[0] = ROOM_X0 + x;
        eye[1] = EYE_H;
        eye[2] = ROOM_Z0 + z;
        nroom = room3d_frame(room, eye, q, so->height, so->width, so->height, over,
                             ROOM3D_MAX_FACES);
        so->bare = 1;
        so->nover = nroom;
        so->over = over;
    }
    if (pr || (room_pitch && r->cond == LAD)) {
        double ro, pi, ya;
        head_rel(r, t, &ro, &pi, &ya);
        if (pr) { /* the perspective room's camera has the posture: so have the props */
            double post = room && r->head.posture != 0.0 ? head_posture(&r->head, t) : 0.0;
            so->nover = nroom + props_frame_posture(pr, t, ro, pi, ya, post, over + nroom);
            so->over = over;
        }
        if (stand || room_pitch) { /* the wall WALL_D ahead, seen at the head's pitch */
            so->shift_y = WALL_D * dm_tan(pi);
        }
    }
    if (r->cond == LAD || stand) {
        int rc = scene_render(so, img, (size_t)width);
        so->over = NULL;
        so->nover = 0;
        return rc;
    }
    memcpy(img, tablet, npix);
    return room_rows > 0 ? scene_render_rows(so, 0, room_rows, img, (size_t)width) : 0;
}

/* The head's angular rate (rad/s, head frame) over the exposure of te s
 * about t: the rotation between the attitudes at t - te/2 and t + te/2. */
static void head_rate(const ride_t *r, double t, double te, double w[3])
{
    double a[4], b[4], d[4], sg;
    attitude(r, t - 0.5 * te, a, NULL);
    attitude(r, t + 0.5 * te, b, NULL);
    /* d = conj(a) b: the rotation in the head frame */
    d[0] = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    d[1] = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
    d[2] = a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1];
    d[3] = a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0];
    sg = d[0] < 0 ? -2.0 / te : 2.0 / te;
    w[0] = sg * d[1];
    w[1] = sg * d[2];
    w[2] = sg * d[3];
}

/* Where the video's frames go: straight to the file, or after the codec. */
typedef struct {
    FILE *fv;
    const char *path;
    size_t npix;
    long written;
} frame_sink_t;

static int put_frame(void *ctx, const uint8_t *img)
{
    frame_sink_t *s = ctx;
    if (fputs("FRAME\n", s->fv) == EOF || fwrite(img, 1, s->npix, s->fv) != s->npix) {
        fprintf(stderr, "ridegen: %s: write error at frame %ld: %s\n", s->path, s->written,
                strerror(errno));
        return -1;
    }
    s->written++;
    return 0;
}

/* Open and write the video (finished, not yet committed): 0, or -1 with
 * the message printed. With a camera (--realism, the knobs), each rendered
 * frame goes through camfx (sim/camfx.h) and the codec (sim/camcodec.h). */
static int write_video(const ride_t *r, const opts_t *o)
{
    scene_opts_t so;
    size_t npix = (size_t)o->width * (size_t)o->height;
    uint8_t *img, *tablet, *cimg;
    long k, nframes;
    int rc = 0;
    props_ride_t props;
    const props_ride_t *prp = NULL;
    camfx_t *cam = NULL;
    camcodec_t *codec = NULL;
    const room3d_t *room = NULL;
    frame_sink_t sink;
    double te = 1e-3 * o->cam.exposure_ms;
    double kbps = o->cam.bitrate_kbps > 0 ? o->cam.bitrate_kbps
                                          : 1e-3 * o->cam.bpp * (double)npix * o->fps;
    if (outfile_open(&video_out, "ridegen", o->video_path) != 0) {
        return -1;
    }
    sink.fv = video_out.fp;
    sink.path = o->video_path;
    sink.npix = npix;
    sink.written = 0;
    img = malloc(npix);
    tablet = malloc(npix);
    cimg = malloc(npix);
    if (!img || !tablet || !cimg) {
        fprintf(stderr, "ridegen: out of memory\n");
        free(img);
        free(tablet);
        free(cimg);
        return -1;
    }
    if (camfx_active(&o->cam) && !(cam = camfx_new(&o->cam, o->width, o->height, o->seed))) {
        fprintf(stderr, "ridegen: out of memory (camera)\n");
        rc = -1;
    }
    if (rc == 0 && o->cam.codec != CAMFX_CODEC_NONE) {
        char msg[160];
        if (!(codec = camcodec_open(o->cam.codec, o->width, o->height, o->fps, kbps, put_frame,
                                    &sink, msg, sizeof msg))) {
            fprintf(stderr, "ridegen: codec: %s\n", msg);
            rc = -1;
        }
    }
    fprintf(sink.fv, "YUV4MPEG2 W%d H%d F%d:1 Ip A1:1 Cmono\n", o->width, o->height, o->fps);
    nframes = (long)ceil(r->total_s * o->fps - 1e-9);
    scene_opts_default(&so);
    so.width = o->width;
    so.height = o->height;
    so.seed = o->seed;
    so.decor = o->decor;
    if ((r->cond == LAD && o->lap > 0) || (r->cond == WAD && o->stand)) {
        props_t pp;
        props_default(&pp);
        pp.f = o->height; /* the room's image height spans 3 m at WALL_D = 3 m */
        pp.tablet = r->cond == WAD;
        pp.dist = o->tab_dist;
        pp.drop = o->tab_drop;
        pp.follow = o->tab_follow;
        pp.pitch0 = r->head.pitch_offset;
        pp.hands = r->cond == WAD ? o->hands : 0.0;
        pp.lap = r->cond == LAD ? o->lap : 0.0;
        pp.seed = o->seed;
        if (props_init(&props, &pp, o->width, o->height) != 0) {
            fprintf(stderr, "ridegen: bad scene props\n");
            rc = -1;
        }
        prp = &props;
    }
    if (camfx_noisy(&o->cam)) {
        so.noise = 0; /* the camera's sensor noise replaces the scene's */
    }
    if (rc == 0 && o->room) {
        static room3d_t room3d;
        room3d_build(&room3d, o->seed);
        room3d_clutter(&room3d, o->seed, o->room_clutter);
        room = &room3d;
        if (pos_init() != 0) {
            fprintf(stderr, "ridegen: out of memory (path)\n");
            rc = -1;
        }
    }
    if (rc == 0 && r->cond == WAD && !o->stand && render_tablet(so, tablet) != 0) {
        fprintf(stderr, "ridegen: scene_render failed (tablet)\n");
        rc = -1;
    }
    for (k = 0; k < nframes && rc == 0; k++) {
        double t = (double)k / o->fps;
        const uint8_t *f = img;
        if (render_frame(r, &so, t, img, tablet, prp, r->cond == WAD && o->stand, o->room_pitch,
                         room) != 0) {
            fprintf(stderr, "ridegen: scene_render failed at frame %ld\n", k);
            rc = -1;
            break;
        }
        if (cam) {
            double w[3];
            if (te > 0) {
                head_rate(r, t, te, w);
            }
            camfx_frame(cam, img, cimg, te > 0 ? w : NULL, k);
            f = cimg;
        }
        if (codec) {
            if (camcodec_push(codec, f) != 0) {
                fprintf(stderr, "ridegen: codec failed at frame %ld\n", k);
                rc = -1;
            }
        } else if (put_frame(&sink, f) != 0) {
            rc = -1;
        }
    }
    if (rc == 0 && codec && (camcodec_finish(codec) != 0 || sink.written != nframes)) {
        fprintf(stderr, "ridegen: codec: %ld of %ld frames decoded\n", sink.written, nframes);
        rc = -1;
    }
    if (rc == 0 && codec && nframes > 0) {
        fprintf(stderr, "ridegen: camera: %s at %.0f kbit/s (target %.0f)\n",
                o->cam.codec == CAMFX_CODEC_H264 ? "H.264" : "MJPEG",
                8e-3 * (double)camcodec_bytes(codec) * o->fps / (double)nframes, kbps);
    }
    camcodec_close(codec);
    camfx_free(cam);
    free(img);
    free(tablet);
    free(cimg);
    if (rc == 0 && outfile_finish(&video_out) != 0) {
        rc = -1;
    }
    return rc;
}

int main(int argc, char **argv)
{
    opts_t o;
    ride_t r;
    ride_stats_t st = {0, 0, 0, 0};
    int rc;

    if ((rc = parse_args(argc, argv, &o)) != 0) {
        return rc;
    }
    if (outfile_is_stdout(o.imu_path)) o.imu_path = "-"; /* /dev/stdout: as "-" */
    if (outfile_is_stdout(o.video_path)) o.video_path = "-";
    {   /* before any work: not both outputs on one path */
        const outfile_role_t roles[] = {{"--imu", o.imu_path, 1}, {"--video", o.video_path, 1}};
        if (outfile_check("ridegen", roles, 2) != 0) {
            return 2;
        }
    }
    ride_init(&r, o.cond, o.minutes * 60.0, o.drive_min * 60.0, o.seed,
              o.has_person ? &o.person : NULL, o.head_motion, (imu_model_kind_t)o.imu_model);
    if (outfile_open(&imu_out, "ridegen", o.imu_path) != 0) {
        return 3;
    }
    if (write_imu(&r, &st) != 0) {
        return write_failed();
    }
    if (st.max_v > V_MAX + 1e-9 || st.max_a > A_MAX + 1e-9) {
        fprintf(stderr, "ridegen: limit violated: speed %.3f m/s, |a| %.3f m/s^2\n",
                st.max_v, st.max_a);
        outfile_abort(&imu_out);
        return 1;
    }
    if (o.video_path && !strcmp(o.video_path, "-") && outfile_commit(&imu_out) != 0) {
        return write_failed(); /* streaming: the reader needs the IMU first */
    }
    if (o.video_path && write_video(&r, &o) != 0) {
        return write_failed();
    }
    /* both complete before either is renamed */
    if (outfile_commit(&imu_out) != 0 || outfile_commit(&video_out) != 0) {
        return write_failed();
    }
    fprintf(stderr,
            "ridegen: %s %.2f min (drive %.2f min), max speed %.3f m/s, "
            "max |a| %.3f m/s^2, half turns left %ld right %ld\n",
            o.cond == WAD ? "WAD" : "LAD", o.minutes, o.drive_min, st.max_v, st.max_a,
            st.left, st.right);
    return 0;
}
