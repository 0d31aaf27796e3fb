/*
 * Independent watchdog from the LSI (32 kHz nominal; 17..47 kHz over
 * temperature and parts, so the real timeout lies in 68..188 ms for a
 * nominal 100 ms).
 *
 *   timeout = 4 * 2^PR * (RLR + 1) / f_LSI, PR 0..6, RLR 0..4095.
 * iwdg_start picks the smallest prescaler whose reload fits (best
 * resolution): 100 ms -> PR = 0 (/4), RLR = 799: 4 * 800 / 32000 = 0.1 s.
 * Once started it cannot be stopped (until reset).
 */
#ifndef HAL_STM32F4_IWDG_H
#define HAL_STM32F4_IWDG_H

#include "regs.h"

#define IWDG_LSI_HZ 32000u
#define IWDG_WAIT_POLLS 100000u /* PVU/RVU clear after ~5 LSI cycles */

/* Prescaler code and reload for timeout_ms; -1 if out of range
 * (max 4 * 64 * 4096 / 32 kHz = 32768 ms; min 1 ms here). */
int iwdg_compute(uint32_t timeout_ms, uint32_t *pr, uint32_t *rlr);

/* Start: KR = 0xCCCC (starts the watchdog and the LSI), KR = 0x5555
 * (unlock PR/RLR), PR, RLR, wait SR.PVU = SR.RVU = 0 (bounded), KR = 0xAAAA
 * (reload with the new value). Returns 0, -1 on a bad timeout (nothing
 * written), -2 if the update flags never cleared (watchdog running with
 * the old/default values: 512 ms). */
int iwdg_start(iwdg_regs_t *iwdg, uint32_t timeout_ms);

/* Reload the counter (KR = 0xAAAA). */
static inline void iwdg_kick(iwdg_regs_t *iwdg)
{
    iwdg->KR = IWDG_KEY_RELOAD;
}

#endif
