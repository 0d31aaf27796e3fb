/*
 * Clock tree of the stm32f407-helmet board and the SysTick time base.
 *
 * HSE 8 MHz -> PLL (M=8, N=336, P=2, Q=7): VCO in 1 MHz, VCO 336 MHz,
 * SYSCLK = HCLK = 168 MHz, PLL48CK = 48 MHz (USB/SDIO), APB1 = 42 MHz
 * (/4, timers x2 = 84 MHz), APB2 = 84 MHz (/2). FLASH 5 wait states
 * (RM0090 table 10, 2.7..3.6 V, 150 < HCLK <= 168 MHz), prefetch and caches
 * on. The regulator stays at its reset value, scale 1 (PWR_CR.VOS = 1),
 * which 168 MHz requires.
 */
#ifndef HAL_STM32F4_CLOCK_H
#define HAL_STM32F4_CLOCK_H

#include "regs.h"

#define CLOCK_HSE_HZ 8000000u
#define CLOCK_SYSCLK_HZ 168000000u
#define CLOCK_HCLK_HZ 168000000u
#define CLOCK_APB1_HZ 42000000u
#define CLOCK_APB2_HZ 84000000u

#define CLOCK_PLL_M 8u
#define CLOCK_PLL_N 336u
#define CLOCK_PLL_P 2u
#define CLOCK_PLL_Q 7u

/* Poll budget of each wait (iterations, not time: HSE start-up is ~2 ms,
 * about 10^4 iterations on the 16 MHz HSI; 10^6 leaves a wide margin and
 * still ends in well under a second). */
#define CLOCK_WAIT_POLLS 1000000u

enum {
    CLOCK_OK = 0,
    CLOCK_ERR_HSE = -1,    /* HSERDY never set: still on HSI 16 MHz */
    CLOCK_ERR_FLASH = -2,  /* latency read back wrong */
    CLOCK_ERR_PLL = -3,    /* PLLRDY never set: still on HSI */
    CLOCK_ERR_SWITCH = -4  /* SWS never showed the PLL */
};

/* Run the whole sequence; on an error the core keeps running on HSI with
 * FLASH latency 5 WS (safe at any lower clock). Returns CLOCK_*. */
int clock_init(rcc_regs_t *rcc, flash_regs_t *flash);

/* SysTick at `hz` from HCLK (`hclk_hz` / hz must be <= 2^24): 1 kHz on
 * this board (LOAD = 167999). Interrupt enabled. Returns 0, or -1 if the
 * reload does not fit. */
int systick_start(systick_regs_t *st, uint32_t hclk_hz, uint32_t hz);

#endif
