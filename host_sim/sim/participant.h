/*
 * Synthetic participants (host only): people differ in how they move their
 * head, sit and wear the helmet. A participant is drawn from a seed
 * (deterministic: the same seed, the same person on every machine) and
 * turns ridegen's one default rider into that person, in both conditions.
 * docs/study.md, "Participants", gives each range and why.
 */
#ifndef HOST_SIM_PARTICIPANT_H
#define HOST_SIM_PARTICIPANT_H

#include <stdint.h>

#include "head.h"

typedef struct {
    double motion;      /* own head motion (roll, pitch, yaw sway) x this; 0.5 .. 2.0 */
    double roll_lat;    /* deg of roll per m/s^2 of lateral acceleration; -5.5 .. -0.5 */
    double pitch_long;  /* deg of pitch per m/s^2 of longitudinal acceleration; 0.5 .. 3.5 */
    double look_around; /* glance size x this (LAD; WAD 0.3 x this); 0.3 .. 1.8 */
    double wad_pitch;   /* deg, head pitch while working on the tablet (down < 0); -50 .. -20 */
    double mount[3];    /* deg, IMU mounting error about head z (roll), x (pitch), y (yaw); -3 .. 3 */
    double stand_flex;  /* deg, neck flexion on the tablet stand (--head-motion paper's WAD
                         * posture, down < 0); PART_STAND_FLEX_MIN .. MAX */
} participant_t;

/* The documented ranges (inclusive), for the checks and the tests. */
#define PART_MOTION_MIN 0.5
#define PART_MOTION_MAX 2.0
#define PART_ROLL_LAT_MIN (-5.5)
#define PART_ROLL_LAT_MAX (-0.5)
#define PART_PITCH_LONG_MIN 0.5
#define PART_PITCH_LONG_MAX 3.5
#define PART_LOOK_MIN 0.3
#define PART_LOOK_MAX 1.8
#define PART_WAD_PITCH_MIN (-50.0)
#define PART_WAD_PITCH_MAX (-20.0)
#define PART_MOUNT_MAX 3.0
/* stand_flex: normal, mean PART_STAND_FLEX_MEAN, SD PART_STAND_FLEX_SD,
 * clamped (drawn after every other parameter, so the others are as before;
 * docs/study.md "Participants", docs/scene.md "Head motion by condition") */
#define PART_STAND_FLEX_MEAN (-15.0)
#define PART_STAND_FLEX_SD 6.0
#define PART_STAND_FLEX_MIN (-35.0)
#define PART_STAND_FLEX_MAX (-5.0)

/* Draw participant seed. */
void participant_draw(participant_t *p, uint64_t seed);

/* ridegen's default rider: motion 1, roll -3, pitch 2, look-around 1, WAD
 * pitch -35, no mounting error, stand flexion PART_STAND_FLEX_MEAN. */
void participant_default(participant_t *p);

/* The head parameters of p under WAD (wad 1) or LAD (0). */
void participant_head(const participant_t *p, int wad, head_params_t *h);

/* The paper head motion (ridegen --head-motion paper, docs/scene.md "Head
 * motion by condition"): the same own motion, responses and glances (x
 * look_around) in both conditions; WAD adds the tablet posture (stand_flex)
 * as a neck pitch after every other angle, lowered from upright between
 * PART_POSTURE_T0 and PART_POSTURE_T1 s. */
#define PART_POSTURE_T0 2.0
#define PART_POSTURE_T1 5.0
void participant_head_paper(const participant_t *p, int wad, head_params_t *h);

/* v (3) from the head frame into the IMU's frame, mounted with p's error. */
void participant_mount(const participant_t *p, double v[3]);

#endif
