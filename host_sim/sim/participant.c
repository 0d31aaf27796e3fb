/* Synthetic participants; see participant.h and docs/study.md. */
#include "participant.h"

#include <math.h>
#include "dmath.h"

#include "rng.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static double clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static double uni(uint64_t *r, double lo, double hi)
{
    return lo + (hi - lo) * rng_uniform(r);
}

void participant_default(participant_t *p)
{
    p->motion = 1.0;
    p->roll_lat = -3.0;
    p->pitch_long = 2.0;
    p->look_around = 1.0;
    p->wad_pitch = -35.0;
    p->mount[0] = p->mount[1] = p->mount[2] = 0.0;
    p->stand_flex = PART_STAND_FLEX_MEAN;
}

void participant_draw(participant_t *p, uint64_t seed)
{
    uint64_t r = seed * 0xD1B54A32D192ED03ULL + 0x5EED0F9E0B1EULL;
    int i;
    if (r == 0) {
        r = 1;
    }
    rng_u64(&r); /* decorrelate neighbouring seeds */
    /* log-normal around 1 (sigma 0.35): a factor of about 2 either way */
    p->motion = clampd(dm_exp(0.35 * rng_gauss(&r)), PART_MOTION_MIN, PART_MOTION_MAX);
    p->roll_lat = uni(&r, PART_ROLL_LAT_MIN, PART_ROLL_LAT_MAX);
    p->pitch_long = uni(&r, PART_PITCH_LONG_MIN, PART_PITCH_LONG_MAX);
    p->look_around = clampd(dm_exp(0.4 * rng_gauss(&r)), PART_LOOK_MIN, PART_LOOK_MAX);
    p->wad_pitch = clampd(-35.0 + 6.0 * rng_gauss(&r), PART_WAD_PITCH_MIN, PART_WAD_PITCH_MAX);
    for (i = 0; i < 3; i++) {
        p->mount[i] = uni(&r, -PART_MOUNT_MAX, PART_MOUNT_MAX);
    }
    p->stand_flex = clampd(PART_STAND_FLEX_MEAN + PART_STAND_FLEX_SD * rng_gauss(&r),
                           PART_STAND_FLEX_MIN, PART_STAND_FLEX_MAX);
}

void participant_head(const participant_t *p, int wad, head_params_t *h)
{
    h->roll_lat = p->roll_lat;
    h->pitch_long = p->pitch_long;
    h->roll_amp[0] = 2.5 * p->motion;
    h->roll_amp[1] = 1.2 * p->motion;
    h->roll_amp[2] = 0.4 * p->motion;
    h->glance_roll = 6;
    h->glance_yaw = 30;
    h->glance_scale = (wad ? 0.3 : 1.0) * p->look_around;
    h->pitch_offset = wad ? p->wad_pitch * DEG : 0.0;
    h->sway = p->motion;
    h->posture = h->posture_t0 = h->posture_t1 = 0.0;
}

void participant_head_paper(const participant_t *p, int wad, head_params_t *h)
{
    participant_head(p, 0, h);
    if (wad) {
        h->posture = p->stand_flex * DEG;
        h->posture_t0 = PART_POSTURE_T0;
        h->posture_t1 = PART_POSTURE_T1;
    }
}

/* rotate v by -angle about axis (0 x, 1 y, 2 z): into a frame turned by angle */
static void rot_into(double v[3], int axis, double angle)
{
    int a = (axis + 1) % 3, b = (axis + 2) % 3;
    double c = dm_cos(angle), s = dm_sin(angle), va = v[a], vb = v[b];
    v[a] = c * va + s * vb;
    v[b] = -s * va + c * vb;
}

void participant_mount(const participant_t *p, double v[3])
{
    /* the IMU is the head frame turned by yaw (y), pitch (x), roll (z), in
     * head_attitude's order; a vector's sensor coordinates undo them in turn */
    rot_into(v, 1, p->mount[2] * DEG);
    rot_into(v, 0, p->mount[1] * DEG);
    rot_into(v, 2, p->mount[0] * DEG);
}
