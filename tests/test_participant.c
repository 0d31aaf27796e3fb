/*
 * Tests of the synthetic participants (host_sim/sim/participant.c): over
 * 1,000 seeds every parameter stays inside its documented range
 * (docs/study.md), the same seed gives the same person, the cohort really
 * spreads over the ranges, and the default person is ridegen's default
 * rider (participant_default).
 */
#include "harness.h"
#include "../host_sim/sim/participant.h"

#include <string.h>

static int in(double v, double lo, double hi)
{
    return v >= lo && v <= hi;
}

int main(void)
{
    participant_t p, q;
    head_params_t h;
    double mn[9], mx[9], v[9];
    int bad = 0, i, k, n = 1000;
    for (k = 0; k < 9; k++) {
        mn[k] = 1e9;
        mx[k] = -1e9;
    }
    for (i = 0; i < n; i++) {
        participant_draw(&p, (uint64_t)i);
        v[0] = p.motion;
        v[1] = p.roll_lat;
        v[2] = p.pitch_long;
        v[3] = p.look_around;
        v[4] = p.wad_pitch;
        v[5] = p.mount[0];
        v[6] = p.mount[1];
        v[7] = p.mount[2];
        v[8] = p.stand_flex;
        if (!in(p.motion, PART_MOTION_MIN, PART_MOTION_MAX) ||
            !in(p.roll_lat, PART_ROLL_LAT_MIN, PART_ROLL_LAT_MAX) ||
            !in(p.pitch_long, PART_PITCH_LONG_MIN, PART_PITCH_LONG_MAX) ||
            !in(p.look_around, PART_LOOK_MIN, PART_LOOK_MAX) ||
            !in(p.wad_pitch, PART_WAD_PITCH_MIN, PART_WAD_PITCH_MAX) ||
            !in(p.mount[0], -PART_MOUNT_MAX, PART_MOUNT_MAX) ||
            !in(p.mount[1], -PART_MOUNT_MAX, PART_MOUNT_MAX) ||
            !in(p.mount[2], -PART_MOUNT_MAX, PART_MOUNT_MAX) ||
            !in(p.stand_flex, PART_STAND_FLEX_MIN, PART_STAND_FLEX_MAX))
            bad++;
        for (k = 0; k < 9; k++) {
            mn[k] = v[k] < mn[k] ? v[k] : mn[k];
            mx[k] = v[k] > mx[k] ? v[k] : mx[k];
        }
        participant_draw(&q, (uint64_t)i);
        if (memcmp(&p, &q, sizeof p) != 0)
            bad += 1000;
    }
    CHECK(bad == 0, "1000 seeds: %d out of range or not reproducible", bad);
    /* the cohort covers most of each range (not one person 1000 times) */
    CHECK(mn[0] < 0.7 && mx[0] > 1.6, "motion spans %.2f..%.2f", mn[0], mx[0]);
    CHECK(mn[1] < -5.0 && mx[1] > -1.0, "roll response spans %.2f..%.2f", mn[1], mx[1]);
    CHECK(mn[2] < 1.0 && mx[2] > 3.0, "pitch response spans %.2f..%.2f", mn[2], mx[2]);
    CHECK(mn[3] < 0.5 && mx[3] > 1.5, "look-around spans %.2f..%.2f", mn[3], mx[3]);
    CHECK(mn[4] < -45.0 && mx[4] > -25.0, "WAD pitch spans %.1f..%.1f", mn[4], mx[4]);
    for (k = 5; k < 8; k++)
        CHECK(mn[k] < -2.5 && mx[k] > 2.5, "mounting %d spans %.2f..%.2f", k - 5, mn[k], mx[k]);
    /* 10 deg either side of the mean, or up to the clamp where it is nearer
     * (mean -15, clamp -5: 1.7 SD, so the clamp is reached) */
    CHECK(mn[8] < PART_STAND_FLEX_MEAN - 10.0 &&
              mx[8] >= (PART_STAND_FLEX_MEAN + 10.0 < PART_STAND_FLEX_MAX ? PART_STAND_FLEX_MEAN + 10.0
                                                                          : PART_STAND_FLEX_MAX),
          "stand flexion spans %.1f..%.1f", mn[8], mx[8]);
    participant_draw(&p, 1);
    participant_draw(&q, 2);
    CHECK(memcmp(&p, &q, sizeof p) != 0, "seeds 1 and 2: two people");
    /* the default person is ridegen's rider before participants existed */
    participant_default(&p);
    participant_head(&p, 0, &h);
    CHECK(h.roll_lat == -3.0 && h.pitch_long == 2.0 && h.roll_amp[0] == 2.5 &&
              h.roll_amp[1] == 1.2 && h.roll_amp[2] == 0.4 && h.glance_roll == 6 &&
              h.glance_yaw == 30 && h.glance_scale == 1.0 && h.pitch_offset == 0.0 &&
              h.sway == 1.0,
          "default LAD rider");
    participant_head(&p, 1, &h);
    CHECK(h.glance_scale == 0.3 && h.pitch_offset == -35.0 * 3.14159265358979323846 / 180.0,
          "default WAD rider");
    {
        double w[3] = {0.0, 9.81, 0.0};
        participant_draw(&p, 3);
        participant_mount(&p, w);
        CHECK_NEAR(sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), 9.81, 1e-12,
                   "mounting rotates, keeps length");
        CHECK(fabs(w[1] - 9.81) > 1e-6 && w[1] > 9.81 * cos(5.2 * 3.14159265358979323846 / 180.0) - 1e-9,
              "mounting error of a few degrees: y %.6f", w[1]);
    }
    /* the paper head motion (docs/scene.md): LAD as basic LAD; WAD the same
     * head (glances too) plus the posture, lowered between PART_POSTURE_T0
     * and _T1 by a raised cosine */
    {
        head_params_t l, w, b;
        double prev = 0.0, x;
        int mono = 1, j;
        participant_draw(&p, 4);
        participant_head(&p, 0, &b);
        participant_head_paper(&p, 0, &l);
        participant_head_paper(&p, 1, &w);
        CHECK(memcmp(&l, &b, sizeof l) == 0, "paper LAD = basic LAD");
        CHECK(w.glance_scale == l.glance_scale && w.pitch_offset == 0.0 && w.sway == l.sway &&
                  w.roll_lat == l.roll_lat,
              "paper WAD: the LAD head, no pitch offset");
        CHECK(w.posture == p.stand_flex * 3.14159265358979323846 / 180.0 && l.posture == 0.0 &&
                  w.posture_t0 == PART_POSTURE_T0 && w.posture_t1 == PART_POSTURE_T1 &&
                  PART_POSTURE_T1 > PART_POSTURE_T0,
              "paper WAD posture = the person's stand flexion");
        CHECK(head_posture(&w, 0.0) == 0.0 && head_posture(&w, PART_POSTURE_T0) == 0.0 &&
                  head_posture(&w, PART_POSTURE_T1) == w.posture && head_posture(&w, 100.0) == w.posture &&
                  head_posture(&l, 100.0) == 0.0,
              "posture: upright before t0, the posture after t1");
        CHECK_NEAR(head_posture(&w, 0.5 * (PART_POSTURE_T0 + PART_POSTURE_T1)), 0.5 * w.posture, 1e-12,
                   "posture half way at the midpoint");
        for (j = 0; j <= 100; j++) {
            x = head_posture(&w, PART_POSTURE_T0 + j * (PART_POSTURE_T1 - PART_POSTURE_T0) / 100.0);
            mono = mono && x <= prev + 1e-15; /* down: decreasing */
            prev = x;
        }
        CHECK(mono, "posture lowers monotonically");
    }
    return th_done("test_participant");
}
