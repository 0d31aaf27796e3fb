/*
 * The parts of the board's main loop (main.c) that run on the host against
 * fake registers (tests/board/test_watchdog.c): the watchdog at boot (reset
 * cause, IWDG start) and the fixed part of one loop iteration (poll the
 * firmware loop once, kick the watchdog).
 *
 * Watchdog: BOARD_IWDG_TIMEOUT_MS = 100 ms nominal (PR 0, RLR 799 at the
 * LSI's 32 kHz; 68..188 ms over the LSI's 17..47 kHz), kicked after every
 * app_poll (every 10 ms IMU sample, or sooner when idle). A hung loop (a
 * fault handler spinning in Default_Handler, a wait that never ends) stops
 * the kicks and the IWDG resets the part within 188 ms. At the next boot
 * RCC_CSR.IWDGRSTF tells it was the watchdog: board_watchdog_boot reports it
 * (main.c calls app_note_watchdog_reset: WDG_RESET in every HEARTBEAT of
 * that run) and clears the flags (RMVF) so the following reset reports only
 * its own cause.
 */
#ifndef HAL_STM32F4_LOOP_H
#define HAL_STM32F4_LOOP_H

#include <stdint.h>

#include "regs.h"

#define BOARD_IWDG_TIMEOUT_MS 100u

typedef struct {
    uint32_t csr;      /* RCC_CSR reset flags as found (RCC_CSR_RSTF_MSK) */
    uint8_t wdg_reset; /* 1: IWDGRSTF was set, the previous run hung */
    int iwdg_rc;       /* iwdg_start(): 0, -1, -2 */
} board_boot_t;

/* Read and clear (RMVF) the reset flags, then start the IWDG with
 * BOARD_IWDG_TIMEOUT_MS. */
void board_watchdog_boot(iwdg_regs_t *iwdg, rcc_regs_t *rcc, board_boot_t *b);

typedef struct {
    int (*poll)(void *ctx); /* the firmware loop: app_poll(&app, &h); a
                             * negative return is an error (APP_ERR) */
    void *ctx;
    iwdg_regs_t *iwdg;
    uint32_t iterations;    /* saturating */
    uint32_t app_errors;    /* negative poll returns, saturating */
} board_loop_t;

/* One iteration: poll once, kick the watchdog (KR = 0xAAAA), count a
 * negative return (the firmware's APP_ERR; this file does not include the
 * firmware). Returns the poll's code. */
int board_loop_once(board_loop_t *l);

#endif
