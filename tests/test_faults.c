/*
 * Fault injection (tests/fault_hal.h) through the firmware loop
 * (firmware/app.c): one test per fault of docs/hal.md "Faults", each judged
 * by the bus a receiver sees. Every recorded frame is decoded with
 * msi_can_decode; every run checks (run_checks):
 *   - each app_poll call consumes exactly one sample and returns
 *     APP_STEPPED or APP_DISCARDED; app.steps = the STEPPED calls;
 *   - the CAN schedule: ANGLES, CONFLICT, MSI at the first step of every
 *     100 ms and HEARTBEAT of every 1 s of the loop's time (sample time,
 *     continuous across a time-base restart), nothing else;
 *   - rolling counters: the n-th frame of an identifier generated carries
 *     n mod 16, so on the bus the counter gaps equal the dropped frames;
 *   - CRC and ranges of every frame on the bus, MSI within [0, 85] %;
 *   - HEARTBEAT: TX_DROPPED = attempts dropped before it, UPTIME = loop time,
 *     never decreasing, WDG_RESET = app.wdg_reset, error counters never
 *     decreasing.
 * Then each test checks its fault's status flags at the right MSI frames,
 * the error counters in the heartbeats, and theta_vv held in ANGLES.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../firmware/app.h"
#include "../host_sim/replay/replay.h"
#include "fault_hal.h"
#include "harness.h"
#include "../host_sim/sim/scene.h"

#define BASE 0x4D0u
#define W 80
#define H 60
#define MS 1000
#define SEC 1000000LL
#define MAXSTEP 20000

static fault_hal_t fh;
static app_t app;
static uint8_t img_a[W * H], img_b[W * H];
static int64_t step_t[MAXSTEP], step_u[MAXSTEP];
static long nsteps, ndisc;
static int64_t att_u[FH_MAX_ATT]; /* loop time u of each CAN attempt (run_checks) */
static int16_t theta_a, theta_b; /* ANGLES raw of img_a / img_b, from clean runs */

/* ---- bus views ----------------------------------------------------------- */

static int kind_of(const fh_attempt_t *a) { return (int)a->f.id - (int)BASE; }

static int on_bus(const fh_attempt_t *a, msi_can_decoded_t *d)
{
    return a->rc == HAL_OK && msi_can_decode(&a->f, BASE, d) >= 0;
}

/* MSI frames on the bus: how many have `flag` set where they should not or
 * clear where they should; want(t) says which. */
typedef int (*want_fn)(int64_t t);
static int flag_mismatches(uint8_t flag, want_fn want, int *n_set)
{
    long i;
    int bad = 0;
    *n_set = 0;
    for (i = 0; i < fh.natt; i++) {
        msi_can_decoded_t d;
        if (!on_bus(&fh.att[i], &d) || d.kind != MSI_CAN_MSI) continue;
        if ((d.status & flag) != 0) (*n_set)++;
        if (((d.status & flag) != 0) != (want(att_u[i]) != 0)) {
            if (bad < 3)
                fprintf(stderr, "  flag 0x%02x at u = %lld us: %s\n", flag,
                        (long long)att_u[i], (d.status & flag) ? "set" : "clear");
            bad++;
        }
    }
    return bad;
}

enum { HB_IMU, HB_CAM, HB_TX };
/* Heartbeats on the bus at loop time u < t1 carry v0, t1 <= u < t2 v1,
 * from t2 on v2 (field: HB_*). Returns mismatches; *n = heartbeats seen. */
static int hb_levels(int field, int64_t t1, int v0, int64_t t2, int v1, int v2, int *n)
{
    long i;
    int bad = 0;
    *n = 0;
    for (i = 0; i < fh.natt; i++) {
        msi_can_decoded_t d;
        int v;
        if (!on_bus(&fh.att[i], &d) || d.kind != MSI_CAN_HEARTBEAT) continue;
        (*n)++;
        v = field == HB_IMU ? d.imu_errors : field == HB_CAM ? d.cam_errors : d.tx_dropped;
        if (v != (att_u[i] < t1 ? v0 : att_u[i] < t2 ? v1 : v2)) {
            if (bad < 3)
                fprintf(stderr, "  heartbeat at u = %lld us: counter %d is %d\n",
                        (long long)att_u[i], field, v);
            bad++;
        }
    }
    return bad;
}

/* Before t_change `before`, from it on `after`. */
static int hb_mismatches(int field, int64_t t_change, int before, int after, int *n)
{
    return hb_levels(field, t_change, before, t_change, after, after, n);
}

/* THETA_VV raw of the ANGLES frame on the bus at loop time t (INT16_MIN: none). */
static int theta_at(int64_t t)
{
    long i;
    for (i = 0; i < fh.natt; i++) {
        msi_can_decoded_t d;
        if (att_u[i] == t && on_bus(&fh.att[i], &d) && d.kind == MSI_CAN_ANGLES)
            return d.theta_raw[0];
    }
    return INT16_MIN;
}

/* ANGLES frames on the bus in [t0, t1) whose THETA_VV is not raw. */
static int theta_mismatches(int64_t t0, int64_t t1, int raw, int *n)
{
    long i;
    int bad = 0;
    *n = 0;
    for (i = 0; i < fh.natt; i++) {
        msi_can_decoded_t d;
        int64_t t = att_u[i];
        if (t < t0 || t >= t1 || !on_bus(&fh.att[i], &d) || d.kind != MSI_CAN_ANGLES) continue;
        (*n)++;
        bad += d.theta_raw[0] != raw;
    }
    return bad;
}

/* theta_vv held: every ANGLES frame in [t0, t1) equals the one at t0 - 100 ms. */
static int held(int64_t t0, int64_t t1, int *n)
{
    return theta_mismatches(t0, t1, theta_at(t0 - 100 * MS), n);
}

static long count_rc(int rc)
{
    long i, n = 0;
    for (i = 0; i < fh.natt; i++) n += fh.att[i].rc == rc;
    return n;
}

/* ---- the run and its invariant checks ------------------------------------ */

static void run_checks(const char *name)
{
    long i, j, a = 0, bad_sched = 0, bad_cnt = 0, bad_bus = 0, bad_hb = 0, dropped = 0;
    int seen[MSI_CAN_NFRAMES] = {0}, last_cnt[MSI_CAN_NFRAMES], gap_drops[MSI_CAN_NFRAMES] = {0};
    long n_kind[MSI_CAN_NFRAMES] = {0};
    long last_up = -1, last_err[2] = {0, 0};
    int bad_gap = 0;

    CHECK(nsteps + ndisc == fh.delivered, "%s: %ld steps + %ld discarded != %ld samples", name,
          nsteps, ndisc, fh.delivered);
    CHECK(app.steps == (uint32_t)nsteps && app.imu_discarded == (uint32_t)ndisc,
          "%s: app.steps %u / discarded %u vs %ld / %ld", name, app.steps, app.imu_discarded,
          nsteps, ndisc);
    /* schedule, in the loop's time u = t - t_start */
    for (j = 0; j < nsteps; j++) {
        int due_can = j == 0 || step_u[j] / (100 * MS) > step_u[j - 1] / (100 * MS);
        int due_hb = j == 0 || step_u[j] / SEC > step_u[j - 1] / SEC;
        static const int order[3] = {MSI_CAN_ANGLES, MSI_CAN_CONFLICT, MSI_CAN_MSI};
        int k;
        if (due_can) {
            for (k = 0; k < 3; k++, a++) {
                if (a >= fh.natt || kind_of(&fh.att[a]) != order[k] || fh.att[a].t_us != step_t[j])
                    bad_sched++;
                else
                    att_u[a] = step_u[j];
            }
        }
        if (due_hb) {
            if (a >= fh.natt || kind_of(&fh.att[a]) != MSI_CAN_HEARTBEAT ||
                fh.att[a].t_us != step_t[j])
                bad_sched++;
            else
                att_u[a] = step_u[j];
            a++;
        }
    }
    CHECK(bad_sched == 0 && a == fh.natt, "%s: schedule: %ld wrong, %ld expected, %ld sent", name,
          bad_sched, a, fh.natt);
    for (i = 0; i < fh.natt; i++) {
        const fh_attempt_t *at = &fh.att[i];
        int k = kind_of(at);
        msi_can_decoded_t d;
        if (k < 0 || k >= MSI_CAN_NFRAMES) {
            bad_cnt++;
            continue;
        }
        if ((at->f.data[6] & 0x0F) != (n_kind[k] & 15)) bad_cnt++;
        n_kind[k]++;
        if (at->rc != HAL_OK) {
            dropped++;
            gap_drops[k]++;
            continue;
        }
        if (msi_can_decode(&at->f, BASE, &d) != k || !d.crc_ok || !d.range_ok) bad_bus++;
        if (k == MSI_CAN_MSI && (d.msi_raw[0] > 42500 ||
                                 (d.msi_raw[1] > 42500 && d.msi_raw[1] != MSI_CAN_NA_RAW)))
            bad_bus++;
        /* SVC-VV not available: always without a camera, else only while
         * the status says the camera is stale */
        if (k == MSI_CAN_MSI) {
            int na = d.msi_raw[1] == MSI_CAN_NA_RAW;
            if (fh.camera ? na && !(d.status & MSI_ST_CAM_STALE) : !na) bad_bus++;
        }
        /* the receiver's view: counter gap = frames dropped since the last one */
        if (seen[k] && d.counter != ((last_cnt[k] + 1 + gap_drops[k]) & 15)) bad_gap++;
        seen[k] = 1;
        last_cnt[k] = d.counter;
        gap_drops[k] = 0;
        if (k == MSI_CAN_HEARTBEAT) {
            /* this attempt is counted only after it: drops before it */
            long before = dropped, up;
            int64_t u = att_u[i];
            up = (long)(u / SEC > 0xFFFFFF ? 0xFFFFFF : u / SEC);
            if (d.tx_dropped != (before > 255 ? 255 : before)) bad_hb++;
            if ((long)d.uptime_s != up || (long)d.uptime_s < last_up) bad_hb++;
            if (d.wdg_reset != app.wdg_reset) bad_hb++;
            if (d.imu_errors < last_err[0] || d.cam_errors < last_err[1]) bad_hb++;
            last_up = (long)d.uptime_s;
            last_err[0] = d.imu_errors;
            last_err[1] = d.cam_errors;
        }
    }
    CHECK(bad_cnt == 0, "%s: %ld frames with the wrong rolling counter", name, bad_cnt);
    CHECK(bad_gap == 0, "%s: %d counter gaps differ from the frames dropped", name, bad_gap);
    CHECK(bad_bus == 0, "%s: %ld frames on the bus bad (CRC, range, MSI > 85 %%, SVC-VV "
          "availability)", name, bad_bus);
    CHECK(bad_hb == 0, "%s: %ld heartbeat fields wrong", name, bad_hb);
    CHECK(app.time_sat == 0, "%s: time arithmetic saturated %u times", name, (unsigned)app.time_sat);
    CHECK(app.tx_dropped == (uint32_t)dropped && app.tx_sent == (uint32_t)(fh.natt - dropped),
          "%s: tx_dropped %u sent %u of %ld", name, app.tx_dropped, app.tx_sent, fh.natt);
}

/* Run the loop to the end of the plan in fh. */
static void run(const char *name, int camera, uint8_t wdg)
{
    app_config_t c;
    hal_t h;
    int rc, bad_calls = 0;
    app_config_default(&c);
    c.camera = (uint8_t)camera;
    CHECK(app_init(&app, &c) == 0, "%s: init", name);
    if (wdg) {
        app_note_watchdog_reset(&app); /* as the board's main after a watchdog reset */
    }
    fh.camera = camera;
    fh.cam_w = W;
    fh.cam_h = H;
    if (!fh.img) fh.img = img_a;
    fh_bind(&fh, &h);
    nsteps = ndisc = 0;
    for (;;) {
        long before = fh.delivered;
        rc = app_poll(&app, &h);
        if (rc == APP_END) break;
        if (fh.delivered != before + 1) bad_calls++;
        if (rc == APP_STEPPED && nsteps < MAXSTEP) {
            step_t[nsteps] = app.t_us;
            step_u[nsteps] = app.t_us - app.t_start_us;
            nsteps++;
        } else if (rc == APP_DISCARDED) {
            ndisc++;
        } else {
            CHECK(0, "%s: app_poll returned %d (%s)", name, rc, app.err ? app.err : "HAL");
            break;
        }
    }
    CHECK(rc == APP_END && bad_calls == 0, "%s: loop ended %d, %d calls without one sample", name,
          rc, bad_calls);
    run_checks(name);
}

/* ---- IMU ----------------------------------------------------------------- */

static int64_t w_lo, w_hi; /* window of an expected flag, inclusive */
static int in_window(int64_t t) { return t >= w_lo && t <= w_hi; }
static int never(int64_t t) { (void)t; return 0; }
static int64_t stale_at[4];
static int n_stale_at;
static int at_stale(int64_t t)
{
    int i;
    for (i = 0; i < n_stale_at; i++)
        if (t == stale_at[i]) return 1;
    return 0;
}

static void test_clean(void)
{
    int n, set;
    fh_init(&fh, 3000);
    run("clean", 0, 0);
    CHECK(nsteps == 3000 && ndisc == 0, "clean: %ld steps", nsteps);
    CHECK(hb_mismatches(HB_IMU, 0, 0, 0, &n) == 0 && n == 30, "clean: IMU_ERRORS 0 in %d heartbeats", n);
    CHECK(flag_mismatches(MSI_ST_IMU_STALE | MSI_ST_IMU_STUCK, never, &set) == 0,
          "clean: no IMU flag");
    w_lo = 0;
    w_hi = 10 * SEC - 1;
    CHECK(flag_mismatches(MSI_ST_INIT, in_window, &set) == 0 && set == 100, "clean: INIT 10 s (%d)", set);
}

static void test_imu_drop(void)
{
    int n, set;
    fh_init(&fh, 3000); /* one sample: a 20 ms gap */
    fh.drop_at = 1500;
    fh.drop_n = 1;
    run("drop 1", 0, 0);
    CHECK(nsteps == 2999, "drop 1: %ld steps", nsteps);
    CHECK(hb_mismatches(HB_IMU, 15010 * MS, 0, 1, &n) == 0 && n == 30, "drop 1: IMU_ERRORS 0 -> 1");
    CHECK(flag_mismatches(MSI_ST_IMU_STALE, never, &set) == 0, "drop 1: no IMU_STALE (%d)", set);

    fh_init(&fh, 3000); /* a burst of 3: 40 ms, still not stale */
    fh.drop_at = 1500;
    fh.drop_n = 3;
    run("drop 3", 0, 0);
    CHECK(hb_mismatches(HB_IMU, 15030 * MS, 0, 1, &n) == 0, "drop 3: one IMU error");
    CHECK(flag_mismatches(MSI_ST_IMU_STALE, never, &set) == 0, "drop 3: no IMU_STALE (%d)", set);

    fh_init(&fh, 3000); /* a burst of 30: 310 ms, stale on the step after it */
    fh.drop_at = 1500;
    fh.drop_n = 30;
    run("drop 30", 0, 0);
    CHECK(nsteps == 2970, "drop 30: %ld steps", nsteps);
    CHECK(hb_mismatches(HB_IMU, 15300 * MS, 0, 1, &n) == 0, "drop 30: one IMU error");
    stale_at[0] = 15300 * MS;
    n_stale_at = 1;
    CHECK(flag_mismatches(MSI_ST_IMU_STALE, at_stale, &set) == 0 && set == 1,
          "drop 30: IMU_STALE in the MSI frame at 15.30 s only (%d)", set);

    fh_init(&fh, 3000); /* 60 ms, ending on a step that sends nothing */
    fh.drop_at = 1502;  /* 15.01 s -> 15.07 s; frames at 15.00 and 15.10 */
    fh.drop_n = 5;
    run("drop 5", 0, 0);
    CHECK(hb_mismatches(HB_IMU, 15070 * MS, 0, 1, &n) == 0, "drop 5: one IMU error");
    stale_at[0] = 15100 * MS; /* latched into the next MSI frame */
    n_stale_at = 1;
    CHECK(flag_mismatches(MSI_ST_IMU_STALE, at_stale, &set) == 0 && set == 1,
          "drop 5: IMU_STALE latched into the MSI frame at 15.10 s only (%d)", set);
}

static void test_imu_clamped(void)
{
    int n, set;
    fh_init(&fh, 3000); /* one sample beyond the format at 15.00 s */
    fh.clamp_at = 1500;
    fh.clamp_n = 1;
    run("clamped", 0, 0);
    CHECK(nsteps == 3000, "clamped: %ld steps (the sample is used, clamped)", nsteps);
    CHECK(hb_mismatches(HB_IMU, 15 * SEC, 0, 1, &n) == 0 && n == 30, "clamped: IMU_ERRORS 0 -> 1");
    w_lo = 15 * SEC; /* SATURATED from that step on, for the rest of the run */
    w_hi = INT64_MAX;
    CHECK(flag_mismatches(MSI_ST_SATURATED, in_window, &set) == 0 && set == 150,
          "clamped: ST_SATURATED from 15.00 s on (%d frames)", set);
}

static void test_imu_free_fall(void)
{
    int n, set;
    fh_init(&fh, 3000); /* one step of |f| ~ 0 between two frames */
    fh.fall_at = 1503;
    fh.fall_n = 1;
    run("free fall 1", 0, 0);
    CHECK(nsteps == 3000 && hb_mismatches(HB_IMU, 0, 0, 0, &n) == 0,
          "free fall 1: every sample stepped, no IMU error");
    stale_at[0] = 15100 * MS; /* latched into the next MSI frame */
    n_stale_at = 1;
    CHECK(flag_mismatches(MSI_ST_NO_TILT, at_stale, &set) == 0 && set == 1,
          "free fall 1: ST_NO_TILT latched into the frame at 15.10 s only (%d)", set);

    fh_init(&fh, 3000); /* 300 ms of free fall: 15.00 .. 15.29 s */
    fh.fall_at = 1500;
    fh.fall_n = 30;
    run("free fall 30", 0, 0);
    stale_at[0] = 15000 * MS;
    stale_at[1] = 15100 * MS;
    stale_at[2] = 15200 * MS;
    stale_at[3] = 15300 * MS; /* latched from 15.21 .. 15.29 s */
    n_stale_at = 4;
    CHECK(flag_mismatches(MSI_ST_NO_TILT, at_stale, &set) == 0 && set == 4,
          "free fall 30: ST_NO_TILT in the frames at 15.0 .. 15.3 s only (%d)", set);
}

static void test_imu_duplicate(void)
{
    int n, set;
    fh_init(&fh, 3000);
    fh.dup_at = 1500;
    fh.dup_n = 3;
    run("duplicate", 0, 0);
    CHECK(nsteps == 3000 && ndisc == 3, "duplicate: %ld steps, %ld discarded", nsteps, ndisc);
    /* the heartbeat of 15.00 s goes out on sample 1500, before its copies */
    CHECK(hb_mismatches(HB_IMU, 15005 * MS, 0, 3, &n) == 0, "duplicate: IMU_ERRORS 0 -> 3");
    CHECK(flag_mismatches(MSI_ST_IMU_STALE, never, &set) == 0, "duplicate: not stale");
}

static void test_imu_out_of_order(void)
{
    int n, set;
    fh_init(&fh, 3000);
    fh.swap_at = 1500; /* 1499, 1501, 1500, 1502 */
    run("out of order", 0, 0);
    CHECK(nsteps == 2999 && ndisc == 1, "out of order: %ld steps, %ld discarded", nsteps, ndisc);
    /* 1501 leaves a 20 ms gap (1), 1500 is rejected (1) */
    CHECK(hb_levels(HB_IMU, 15010 * MS, 0, 16 * SEC, 1, 2, &n) == 0,
          "out of order: IMU_ERRORS 0, 1 (15.01 s: the gap), 2 (the rejected sample)");
    CHECK(flag_mismatches(MSI_ST_IMU_STALE, never, &set) == 0, "out of order: not stale");
}

static void test_imu_stuck(void)
{
    int n, set;
    fh_init(&fh, 3000); /* samples 1500..1800 identical (301) */
    fh.stuck_at = 1500;
    fh.stuck_n = 300;
    run("stuck", 0, 0);
    CHECK(nsteps == 3000, "stuck: every sample steps the model (%ld)", nsteps);
    w_lo = (1500 + APP_IMU_STUCK_N - 1) * 10 * MS; /* the 20th identical sample */
    w_hi = 1800 * 10 * MS;
    CHECK(flag_mismatches(MSI_ST_IMU_STUCK, in_window, &set) == 0 && set == 29,
          "stuck: IMU_STUCK from 15.19 to 18.00 s (%d frames)", set);
    CHECK(hb_mismatches(HB_IMU, w_lo, 0, 1, &n) == 0, "stuck: one IMU error per stuck run");

    fh_init(&fh, 3000); /* 19 identical samples: within sensor noise odds, not flagged */
    fh.stuck_at = 1500;
    fh.stuck_n = APP_IMU_STUCK_N - 2;
    run("stuck 19", 0, 0);
    CHECK(flag_mismatches(MSI_ST_IMU_STUCK, never, &set) == 0 && app.imu_errors == 0,
          "19 identical samples: not stuck (%d, %u)", set, app.imu_errors);
}

static void test_imu_jump_forward(void)
{
    static const int64_t jumps[4] = {100 * MS, 2 * SEC, 3600 * SEC, (int64_t)1 << 50};
    int j, n, set;
    for (j = 0; j < 4; j++) {
        char name[48];
        snprintf(name, sizeof name, "jump +%lld us", (long long)jumps[j]);
        fh_init(&fh, 3000);
        fh.jump_at = 1500;
        fh.jump_us = jumps[j];
        run(name, 0, 0);
        CHECK(nsteps == 3000 && ndisc == 0, "%s: %ld steps (the model holds, no restart)", name,
              nsteps);
        stale_at[0] = 15 * SEC + jumps[j];
        n_stale_at = 1;
        CHECK(flag_mismatches(MSI_ST_IMU_STALE, at_stale, &set) == 0 && set == 1,
              "%s: IMU_STALE on the first frame after the gap only (%d)", name, set);
        CHECK(hb_mismatches(HB_IMU, stale_at[0], 0, 1, &n) == 0, "%s: one IMU error", name);
        CHECK(app.steps > 1000 && !(app.status & MSI_ST_INIT), "%s: not re-initialised", name);
    }
}

static void test_imu_jump_backward(void)
{
    static const int64_t jumps[3] = {-100 * MS, -2 * SEC, -3600 * SEC};
    int j, n, set;
    for (j = 0; j < 3; j++) {
        char name[48];
        snprintf(name, sizeof name, "jump %lld us", (long long)jumps[j]);
        fh_init(&fh, 3000);
        fh.jump_at = 1500;
        fh.jump_us = jumps[j];
        run(name, 0, 0);
        /* samples 1500..1509 are at or before 14.99 s: rejected */
        CHECK(ndisc == APP_IMU_RESYNC_N && nsteps == 3000 - APP_IMU_RESYNC_N,
              "%s: %ld discarded, %ld steps", name, ndisc, nsteps);
        if (j == 0) { /* sample 1510 is 15.00 s again: the stream simply continues */
            CHECK(app.imu_resyncs == 0 && app.imu_errors == APP_IMU_RESYNC_N,
                  "%s: no restart, %u errors", name, app.imu_errors);
            CHECK(flag_mismatches(MSI_ST_IMU_STALE, never, &set) == 0, "%s: not stale", name);
        } else { /* sample 1510 starts a new time base, stale once */
            stale_at[0] = 15100 * MS; /* loop time: continuous */
            n_stale_at = 1;
            CHECK(app.imu_resyncs == 1, "%s: time base restarted", name);
            CHECK(flag_mismatches(MSI_ST_IMU_STALE, at_stale, &set) == 0 && set == 1,
                  "%s: IMU_STALE once at the restart (%d)", name, set);
            CHECK(theta_at(stale_at[0]) != INT16_MIN, "%s: frames at the restart", name);
        }
        CHECK(hb_mismatches(HB_IMU, j ? 15100 * MS : 15 * SEC, 0, j ? 11 : 10, &n) == 0 && n == 30,
              "%s: IMU_ERRORS 0 -> %d (%d heartbeats)", name, j ? 11 : 10, n);
    }
}

static void test_imu_glitch(void)
{
    int set;
    fh_init(&fh, 3000); /* one sample stamped an hour ahead */
    fh.glitch_at = 1500;
    fh.glitch_us = 3600 * SEC;
    run("glitch +1 h", 0, 0);
    CHECK(ndisc == APP_IMU_RESYNC_N && nsteps == 3000 - APP_IMU_RESYNC_N && app.imu_resyncs == 1,
          "glitch: %ld discarded, %ld steps", ndisc, nsteps);
    stale_at[0] = 3615 * SEC;       /* loop time of the glitch */
    stale_at[1] = 3615110LL * MS;   /* and of the way back, 110 ms later */
    n_stale_at = 2;
    CHECK(flag_mismatches(MSI_ST_IMU_STALE, at_stale, &set) == 0 && set == 2,
          "glitch: IMU_STALE at the glitch and at the way back (%d)", set);
    CHECK(app.imu_errors == 2 + APP_IMU_RESYNC_N, "glitch: %u IMU errors", app.imu_errors);
}

/* ---- camera -------------------------------------------------------------- */

/* Expected CAM_STALE at t for frames dropped in [drop_at, drop_at + n). */
static long cs_drop_at, cs_drop_n;
static int cam_stale_drop(int64_t t)
{
    long k = (long)(t * 3 / 100000); /* newest frame stamped <= t */
    while (k > 0 && (fh_frame_t(k) > t || (k >= cs_drop_at && k < cs_drop_at + cs_drop_n))) k--;
    return t - fh_frame_t(k) > APP_CAM_STALE_US;
}

static void test_cam_clean(void)
{
    int n, set;
    fh_init(&fh, 3000);
    run("camera clean", 1, 0);
    theta_a = (int16_t)theta_at(20 * SEC);
    CHECK(theta_mismatches(20 * SEC, 30 * SEC, theta_a, &n) == 0 && n == 100,
          "camera clean: theta_vv settled (%d)", n);
    CHECK(theta_a > 9500, "room rolled to 105 deg: theta_vv %d", theta_a);
    CHECK(flag_mismatches(MSI_ST_CAM_STALE | MSI_ST_CAM_NO_EDGES | MSI_ST_CAM_NONE, never, &set) == 0,
          "camera clean: no camera flag");
    CHECK(hb_mismatches(HB_CAM, 0, 0, 0, &n) == 0, "camera clean: CAM_ERRORS 0");
    fh_init(&fh, 3000);
    fh.img = img_b;
    run("camera clean b", 1, 0);
    theta_b = (int16_t)theta_at(20 * SEC);
    CHECK(theta_b < 8500, "room rolled to 75 deg: theta_vv %d", theta_b);
}

static void test_cam_drop(void)
{
    int n, set;
    fh_init(&fh, 3000); /* 4 frames: 167 ms between frames, not stale */
    fh.cdrop_at = 450;
    fh.cdrop_n = 4;
    fh.img2 = img_b;
    fh.img2_from = 450;
    run("cam drop 4", 1, 0);
    CHECK(flag_mismatches(MSI_ST_CAM_STALE, never, &set) == 0, "cam drop 4: not stale (%d)", set);
    CHECK(held(15 * SEC, 15200 * MS, &n) == 0 && n == 2 && theta_at(15200 * MS) < theta_at(14900 * MS),
          "cam drop 4: theta_vv held until frame 454 (15.13 s), then follows it");
    fh_init(&fh, 3000); /* 10 frames: 367 ms */
    fh.cdrop_at = cs_drop_at = 450;
    fh.cdrop_n = cs_drop_n = 10;
    fh.img2 = img_b;
    fh.img2_from = 450;
    run("cam drop 10", 1, 0);
    CHECK(flag_mismatches(MSI_ST_CAM_STALE, cam_stale_drop, &set) == 0 && set == 2,
          "cam drop 10: CAM_STALE after 200 ms without a frame (%d)", set);
    CHECK(held(15 * SEC, 15400 * MS, &n) == 0 && n == 4 && theta_at(15400 * MS) < theta_at(14900 * MS),
          "cam drop 10: theta_vv held until frame 460 (15.33 s)");
    CHECK(hb_mismatches(HB_CAM, 0, 0, 0, &n) == 0, "cam drop: the loop cannot see drops");
}

static void test_cam_late(void)
{
    int n, set;
    fh_init(&fh, 3000); /* frames 450..452 (15.00..15.07 s) ready 300 ms late */
    fh.late_at = 450;
    fh.late_n = 3;
    fh.late_us = 300 * MS;
    fh.img2 = img_b;
    fh.img2_from = 450;
    run("cam late", 1, 0);
    w_lo = 15200 * MS;
    w_hi = 15300 * MS;
    CHECK(flag_mismatches(MSI_ST_CAM_STALE, in_window, &set) == 0 && set == 2,
          "cam late: CAM_STALE while the newest frame is > 200 ms old (%d)", set);
    CHECK(held(15 * SEC, 15300 * MS, &n) == 0 && theta_at(15300 * MS) < theta_at(15200 * MS),
          "cam late: held while waiting, then the late frame is used (theta %d, %d)",
          theta_at(15200 * MS), theta_at(15300 * MS));
    CHECK(app.frames == 900, "cam late: every frame processed (%u)", app.frames);
    CHECK(hb_mismatches(HB_CAM, 0, 0, 0, &n) == 0, "cam late: no camera error");
}

static void test_cam_blank(void)
{
    int n, set;
    fh_init(&fh, 3000); /* frames 450..479: one second of gray */
    fh.blank_at = 450;
    fh.blank_n = 30;
    fh.img2 = img_b;
    fh.img2_from = 480;
    run("cam blank", 1, 0);
    w_lo = 15 * SEC;
    w_hi = 16 * SEC - 1;
    CHECK(flag_mismatches(MSI_ST_CAM_NO_EDGES, in_window, &set) == 0 && set == 10,
          "cam blank: CAM_NO_EDGES for the blank second (%d)", set);
    CHECK(held(15 * SEC, 16 * SEC, &n) == 0 && n == 10, "cam blank: theta_vv held (%d)", n);
    CHECK(theta_at(16 * SEC) < theta_at(15900 * MS) && theta_at(29900 * MS) == theta_b,
          "cam blank: then the new view (%d)", theta_at(29900 * MS));
    CHECK(app.frames_no_edges == 30 && hb_mismatches(HB_CAM, 0, 0, 0, &n) == 0,
          "cam blank: %u no-edge frames, not errors", app.frames_no_edges);
    CHECK(flag_mismatches(MSI_ST_CAM_STALE, never, &set) == 0, "cam blank: not stale");
}

static void test_cam_truncated(void)
{
    int n, set;
    fh_init(&fh, 3000); /* frames 450..454 abort after 20 of 60 rows */
    fh.trunc_at = 450;
    fh.trunc_n = 5;
    fh.trunc_rows = 20;
    fh.img2 = img_b;
    fh.img2_from = 450;
    run("cam truncated", 1, 0);
    CHECK(app.frames_aborted == 5 && app.frames == 895 && fh.frames_full == 895,
          "cam truncated: %u aborted, %u processed", app.frames_aborted, app.frames);
    /* frame 450 aborts at sample 1500, before the 15.00 s heartbeat */
    CHECK(hb_levels(HB_CAM, 15 * SEC, 0, 16 * SEC, 1, 5, &n) == 0,
          "cam truncated: CAM_ERRORS 0, 1 (15 s), 5 (from 16 s)");
    CHECK(held(15 * SEC, 15200 * MS, &n) == 0 && n == 2,
          "cam truncated: theta_vv held through the aborted frames");
    CHECK(theta_at(15200 * MS) < theta_at(15100 * MS), "cam truncated: next whole frame used");
    CHECK(flag_mismatches(MSI_ST_CAM_STALE | MSI_ST_CAM_NO_EDGES, never, &set) == 0,
          "cam truncated: 200 ms between whole frames is not stale");
}

static void test_cam_wrong_size(void)
{
    int n, set;
    fh_init(&fh, 3000); /* 3 frames of 40 x 30: the VVP re-sizes twice */
    fh.size_at = 450;
    fh.size_n = 3;
    fh.size_w = 40;
    fh.size_h = 30;
    run("size 40x30", 1, 0);
    CHECK(app.cam_resizes == 2 && app.frames == 900, "40x30: %u resizes, %u frames",
          app.cam_resizes, app.frames);
    CHECK(hb_levels(HB_CAM, 15 * SEC, 0, 16 * SEC, 1, 2, &n) == 0, "40x30: CAM_ERRORS 0, 1, 2");
    CHECK(theta_at(29900 * MS) == theta_a, "40x30: back on the full frame");

    fh_init(&fh, 3000); /* too small for k = 2 (1 x 1 decimated) */
    fh.size_at = 450;
    fh.size_n = 6;
    fh.size_w = 2;
    fh.size_h = 2;
    fh.img2 = img_b;
    fh.img2_from = 450;
    run("size 2x2", 1, 0);
    CHECK(app.frames_bad_size == 6 && app.cam_resizes == 0 && app.frames == 894,
          "2x2: %u dropped, %u resizes", app.frames_bad_size, app.cam_resizes);
    CHECK(hb_levels(HB_CAM, 15 * SEC, 0, 16 * SEC, 1, 6, &n) == 0, "2x2: CAM_ERRORS 0, 1, 6");
    CHECK(held(15 * SEC, 15200 * MS, &n) == 0 && n == 2 && theta_at(15200 * MS) < theta_at(14900 * MS),
          "2x2: theta_vv held, then the next frame used");

    fh_init(&fh, 3000); /* wider than VVP_MAX_W: rows drained, dropped */
    fh.size_at = 450;
    fh.size_n = 6;
    fh.size_w = VVP_MAX_W + 8;
    fh.size_h = H;
    fh.img2 = img_b;
    fh.img2_from = 450;
    run("size too wide", 1, 0);
    CHECK(app.frames_bad_size == 6 && app.frames == 894 && fh.frames_full == 900,
          "too wide: %u dropped, rows drained (%ld whole)", app.frames_bad_size, fh.frames_full);
    CHECK(held(15 * SEC, 15200 * MS, &n) == 0 && n == 2 &&
              flag_mismatches(MSI_ST_CAM_STALE, never, &set) == 0,
          "too wide: theta_vv held, not stale");
}

/* ---- CAN ----------------------------------------------------------------- */

static void test_can_full(void)
{
    long k;
    int n;
    fh_init(&fh, 3000);
    fh.full_every = 7;
    run("CAN full every 7th", 0, 0);
    CHECK(count_rc(HAL_CAN_FULL) == fh.natt / 7 && nsteps == 3000,
          "full every 7th: %ld dropped of %ld", count_rc(HAL_CAN_FULL), fh.natt);
    for (k = 0; k < MSI_CAN_NFRAMES; k++) {
        long i, d = 0;
        for (i = 0; i < fh.natt; i++) d += kind_of(&fh.att[i]) == k && fh.att[i].rc != HAL_OK;
        CHECK(d > 0, "full every 7th: identifier %ld lost frames (%ld)", k, d);
    }
    fh_init(&fh, 3000); /* a burst of 40 attempts (~1.3 s) */
    fh.full_at = 450;
    fh.full_n = 40;
    run("CAN full burst", 0, 0);
    CHECK(count_rc(HAL_CAN_FULL) == 40 && app.tx_dropped == 40, "burst: %u dropped", app.tx_dropped);
    CHECK(hb_mismatches(HB_TX, 16 * SEC, 0, 40, &n) == 0 && fh.att[450].t_us < 15 * SEC &&
              fh.att[489].t_us > 15 * SEC,
          "burst: TX_DROPPED 0 -> 40 (the 15 s heartbeat itself lost)");
}

static void test_can_bus_off(void)
{
    long i;
    int n, on_bus_in = 0;
    fh_init(&fh, 3000);
    fh.busoff_from_us = 15 * SEC;
    fh.busoff_until_us = 17 * SEC;
    run("bus-off 2 s", 0, 0);
    for (i = 0; i < fh.natt; i++)
        on_bus_in += fh.att[i].rc == HAL_OK && fh.att[i].t_us >= 15 * SEC && fh.att[i].t_us < 17 * SEC;
    CHECK(on_bus_in == 0 && count_rc(HAL_CAN_BUS_OFF) == 20 * 3 + 2,
          "bus-off: %ld dropped (20 cycles + 2 heartbeats)", count_rc(HAL_CAN_BUS_OFF));
    CHECK(hb_mismatches(HB_TX, 17 * SEC, 0, 62, &n) == 0, "bus-off: first heartbeat after: 62");
    CHECK(theta_at(17 * SEC) != INT16_MIN, "bus-off: schedule resumes at 17.0 s");
    CHECK(nsteps == 3000, "bus-off: the loop never waits");
}

/* Garbage time stamps anywhere in int64 (a corrupted register, a port bug):
 * the loop's time arithmetic saturates (no signed overflow: the ASan/UBSan
 * build of this test aborts on one), the loop keeps going and UPTIME never
 * goes back. Found by fuzz_app (tests/fuzz/regress/fuzz_app/). */
static const int64_t garbage_t[] = {
    0, 10000, 20000, INT64_MAX, INT64_MIN, INT64_MIN + 1, INT64_MIN + 2, INT64_MIN + 3,
    INT64_MIN + 4, INT64_MIN + 5, INT64_MIN + 6, INT64_MIN + 7, INT64_MIN + 8, INT64_MIN + 9,
    INT64_MIN + 10, /* the 11th back in a row: a new time base near INT64_MIN */
    INT64_MIN + 10010, INT64_MAX - 5, INT64_MAX - 4, -5, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5,
    6, /* back again: another new time base */
    INT64_MAX, INT64_MIN, 7, 8};
#define N_GARBAGE ((long)(sizeof garbage_t / sizeof garbage_t[0]))
static long garbage_i;
static int garbage_imu(void *c, hal_imu_sample_t *s)
{
    fault_hal_t *f = c;
    if (garbage_i >= N_GARBAGE) return HAL_END;
    fh_values(garbage_i, s);
    s->t_us = garbage_t[garbage_i++];
    s->clamped = 0;
    f->delivered++;
    return HAL_OK;
}

static void test_imu_garbage_stamps(void)
{
    app_config_t cfg;
    hal_t h;
    long i, polls = 0, bad = 0, hb = 0, crc_bad = 0;
    int rc;
    uint32_t up_prev = 0;
    int up_back = 0;
    fh_init(&fh, 0);
    fh_bind(&fh, &h);
    h.imu_read = garbage_imu;
    garbage_i = 0;
    app_config_default(&cfg);
    CHECK(app_init(&app, &cfg) == 0, "garbage stamps: init");
    while ((rc = app_poll(&app, &h)) != APP_END) {
        polls++;
        if (rc != APP_STEPPED && rc != APP_DISCARDED) bad++;
        if (polls > 2 * N_GARBAGE) break;
    }
    for (i = 0; i < fh.natt; i++) {
        msi_can_decoded_t d;
        if (msi_can_decode(&fh.att[i].f, BASE, &d) < 0 || !d.crc_ok || !d.range_ok) {
            crc_bad++;
            continue;
        }
        if (d.kind == MSI_CAN_HEARTBEAT) {
            hb++;
            if (d.uptime_s < up_prev) up_back = 1;
            up_prev = d.uptime_s;
        }
    }
    CHECK(rc == APP_END && polls == N_GARBAGE && bad == 0,
          "garbage stamps: one sample per poll, only STEPPED/DISCARDED (%ld polls, %ld bad)", polls, bad);
    CHECK(app.steps + app.imu_discarded == (uint32_t)N_GARBAGE && app.imu_resyncs == 2,
          "garbage stamps: %u steps + %u discarded, %u resyncs (want 2)", (unsigned)app.steps,
          (unsigned)app.imu_discarded, (unsigned)app.imu_resyncs);
    CHECK(crc_bad == 0 && hb >= 2 && !up_back && up_prev == 0xFFFFFFu,
          "garbage stamps: %ld frames bad, %ld heartbeats, UPTIME never back, ends clamped (%u)",
          crc_bad, hb, (unsigned)up_prev);
    CHECK(app.time_sat > 0, "garbage stamps: the saturations are counted (%u)", (unsigned)app.time_sat);
}

/* A live port whose IMU falls silent (HAL_NONE, the port's clock running):
 * the bus keeps its schedule with the last values and ST_IMU_STALE; before
 * the first sample only HEARTBEAT goes out. */
static void run_live(const char *name, long *steps, long *idles, long *others)
{
    app_config_t cfg;
    hal_t h;
    int rc;
    fh_bind(&fh, &h);
    app_config_default(&cfg);
    CHECK(app_init(&app, &cfg) == 0, "%s: init", name);
    *steps = *idles = *others = 0;
    while ((rc = app_poll(&app, &h)) != APP_END) {
        if (rc == APP_STEPPED) (*steps)++;
        else if (rc == APP_IDLE) (*idles)++;
        else { (*others)++; break; }
    }
}

static void test_imu_silent(void)
{
    long steps, idles, others, i, n_msi = 0, n_quiet = 0, bad_quiet = 0, stale_after = 0, bad = 0;
    int64_t last_msi = -1, max_dt = 0, t_first_msi = -1;
    uint16_t held[2] = {0, 0};
    int have_held = 0, hb16 = 0, hb_bad = 0, n_hb = 0;
    fh_init(&fh, 3000);
    fh.live = 1;
    fh.dead_from_us = 15 * SEC; /* silent 15.0 .. 17.0 s: samples 1500..1699 lost */
    fh.dead_until_us = 17 * SEC;
    run_live("silent", &steps, &idles, &others);
    CHECK(steps == 2800 && others == 0 && idles == fh.idle_calls && idles == 2000,
          "silent: %ld steps, %ld idle polls (want 2800, 2000)", steps, idles);
    for (i = 0; i < fh.natt; i++) {
        msi_can_decoded_t d;
        int64_t t = fh.att[i].t_us;
        if (msi_can_decode(&fh.att[i].f, BASE, &d) < 0 || !d.crc_ok || !d.range_ok) {
            bad++;
            continue;
        }
        if (d.kind == MSI_CAN_HEARTBEAT) {
            n_hb++;
            if ((int64_t)d.uptime_s != t / SEC) hb_bad++;
            if (t == 16 * SEC) hb16 = 1 + (d.imu_errors == 0);
            continue;
        }
        if (d.kind != MSI_CAN_MSI) continue;
        n_msi++;
        if (last_msi >= 0 && t - last_msi > max_dt) max_dt = t - last_msi;
        last_msi = t;
        if (t > 15 * SEC && t < 17 * SEC) { /* sent while the IMU is silent */
            n_quiet++;
            if (!(d.status & MSI_ST_IMU_STALE)) bad_quiet++;
            if (!have_held) {
                held[0] = d.msi_raw[0];
                held[1] = d.msi_raw[1];
                have_held = 1;
            } else if (d.msi_raw[0] != held[0] || d.msi_raw[1] != held[1]) {
                bad_quiet++;
            }
        } else if (t >= 17100 * MS && (d.status & MSI_ST_IMU_STALE)) {
            stale_after++;
        }
    }
    CHECK(bad == 0, "silent: %ld frames bad", bad);
    CHECK(n_quiet == 20 && bad_quiet == 0,
          "silent: 20 MSI frames while silent (%ld), all IMU_STALE with the held MSI (%ld bad)",
          n_quiet, bad_quiet);
    CHECK(max_dt <= 150 * MS && n_msi == 300,
          "silent: MSI frames never more than 150 ms apart (%lld us), %ld in 30 s",
          (long long)max_dt, n_msi);
    CHECK(stale_after == 0, "silent: IMU_STALE ends with the samples (%ld after 17.1 s)", stale_after);
    CHECK(n_hb == 30 && hb_bad == 0 && hb16 == 2,
          "silent: %d heartbeats, uptime right (%d bad), the one at 16 s sent while silent (%d)",
          n_hb, hb_bad, hb16);

    fh_init(&fh, 1000); /* silent from boot: no sample before 3 s */
    fh.live = 1;
    fh.dead_from_us = 0;
    fh.dead_until_us = 3 * SEC;
    run_live("silent at boot", &steps, &idles, &others);
    n_hb = hb_bad = 0;
    n_msi = 0;
    for (i = 0; i < fh.natt; i++) {
        msi_can_decoded_t d;
        int64_t t = fh.att[i].t_us;
        if (msi_can_decode(&fh.att[i].f, BASE, &d) < 0 || !d.crc_ok) continue;
        if (d.kind == MSI_CAN_HEARTBEAT) {
            n_hb++;
            if ((int64_t)d.uptime_s != t / SEC || t % SEC != 0) hb_bad++;
        } else if (d.kind == MSI_CAN_MSI) {
            if (t_first_msi < 0) t_first_msi = t;
            n_msi++;
        }
    }
    CHECK(steps == 700 && others == 0, "silent at boot: %ld steps", steps);
    CHECK(n_hb == 10 && hb_bad == 0,
          "silent at boot: HEARTBEAT at 0..9 s with the uptime since boot (%d, %d bad)", n_hb, hb_bad);
    CHECK(t_first_msi == 3 * SEC && n_msi == 70,
          "silent at boot: no MSI frame before the first sample (first at %lld us, %ld frames)",
          (long long)t_first_msi, n_msi);
}

static void test_wdg_flag(void)
{
    long i;
    int hb = 0, other = 0;
    fh_init(&fh, 500);
    run("watchdog flag", 0, 1);
    for (i = 0; i < fh.natt; i++) {
        msi_can_decoded_t d;
        if (!on_bus(&fh.att[i], &d)) continue;
        if (d.kind == MSI_CAN_HEARTBEAT) hb += d.wdg_reset && (fh.att[i].f.data[6] & 0x10);
        else other += (fh.att[i].f.data[6] & 0xF0) != 0;
    }
    CHECK(hb == 5 && other == 0, "WDG_RESET in all 5 heartbeats (%d), nowhere else (%d)", hb, other);
}

/* The replay port keeps a truncated Y4M file fatal (msisim exit 3). */
static void test_replay_truncated_is_fatal(void)
{
    char imu[] = "/tmp/test_faults_imuXXXXXX", vid[] = "/tmp/test_faults_vidXXXXXX";
    int fi = mkstemp(imu), fv = mkstemp(vid), k, rc;
    FILE *a = fi >= 0 ? fdopen(fi, "w") : NULL, *v = fv >= 0 ? fdopen(fv, "w") : NULL;
    hal_linux_t *p = malloc(sizeof *p);
    imu_csv_opts_t o;
    app_config_t c;
    hal_t h;
    CHECK(a && v && p, "temp files");
    if (!a || !v || !p) return;
    fprintf(a, "t,ax,ay,az,wx,wy,wz\n");
    for (k = 0; k < 100; k++) fprintf(a, "%.2f,0.0%d,9.81,0,0.00%d,0,0\n", k * 0.01, k % 7, k % 5);
    fprintf(v, "YUV4MPEG2 W16 H16 F10:1 Ip A1:1 Cmono\n");
    for (k = 0; k < 3; k++) {
        int x;
        fprintf(v, "FRAME\n");
        for (x = 0; x < (k < 2 ? 256 : 100); x++) fputc(x % 16 < 8 ? 40 : 200, v);
    }
    fclose(a);
    fclose(v);
    hal_linux_init(p);
    imu_csv_opts_default(&o);
    CHECK(hal_linux_open_imu(p, imu, &o) == 0 && hal_linux_open_camera(p, vid, 0, 0.0, CAMSRC_CLOCK_RELATIVE) == 0,
          "replay open: %s", p->err);
    hal_linux_bind(p, &h);
    app_config_default(&c);
    c.camera = 1;
    app_init(&app, &c);
    while ((rc = app_poll(&app, &h)) == APP_STEPPED) {
    }
    CHECK(rc == APP_ERR && app.frames == 2 && app.cam_errors == 0,
          "truncated Y4M: APP_ERR (%d) after %u frames: %s", rc, app.frames, h.last_error(h.ctx));
    hal_linux_close(p);
    free(p);
    remove(imu);
    remove(vid);
}

static void render(uint8_t *img, double theta_g)
{
    scene_opts_t o;
    scene_opts_default(&o);
    o.width = W;
    o.height = H;
    o.theta_g = theta_g;
    CHECK(scene_render(&o, img, W) == 0, "scene_render");
}

int main(void)
{
    render(img_a, 105.0);
    render(img_b, 75.0);
    test_clean();
    test_imu_drop();
    test_imu_clamped();
    test_imu_free_fall();
    test_imu_duplicate();
    test_imu_out_of_order();
    test_imu_stuck();
    test_imu_jump_forward();
    test_imu_jump_backward();
    test_imu_glitch();
    test_imu_garbage_stamps();
    test_imu_silent();
    test_cam_clean();
    test_cam_drop();
    test_cam_late();
    test_cam_blank();
    test_cam_truncated();
    test_cam_wrong_size();
    test_can_full();
    test_can_bus_off();
    test_wdg_flag();
    test_replay_truncated_is_fatal();
    return th_done("test_faults");
}
