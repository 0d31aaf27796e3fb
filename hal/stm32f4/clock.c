#include "clock.h"

/* Wait until (*reg & mask) == want, at most CLOCK_WAIT_POLLS iterations. */
static int wait_bits(volatile uint32_t *reg, uint32_t mask, uint32_t want)
{
    uint32_t n;

    for (n = 0; n < CLOCK_WAIT_POLLS; n++) {
        if ((*reg & mask) == want) {
            return 1;
        }
        st_poll();
    }
    return (*reg & mask) == want;
}

int clock_init(rcc_regs_t *rcc, flash_regs_t *flash)
{
    const uint32_t pll_fields = RCC_PLLCFGR_PLLM_MSK | RCC_PLLCFGR_PLLN_MSK |
                                RCC_PLLCFGR_PLLP_MSK | RCC_PLLCFGR_PLLSRC_HSE |
                                RCC_PLLCFGR_PLLQ_MSK;
    uint32_t cfgr;

    rcc->CR |= RCC_CR_HSEON;
    if (!wait_bits(&rcc->CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) {
        return CLOCK_ERR_HSE;
    }

    /* Latency before the clock goes up; RM0090 3.5.1 asks to read it back. */
    flash->ACR = FLASH_ACR_LATENCY_5WS | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    if ((flash->ACR & FLASH_ACR_LATENCY_MSK) != FLASH_ACR_LATENCY_5WS) {
        return CLOCK_ERR_FLASH;
    }

    /* Bus prescalers before the switch, so APB1 never exceeds 42 MHz. */
    cfgr = rcc->CFGR;
    cfgr &= ~(RCC_CFGR_HPRE_MSK | RCC_CFGR_PPRE1_MSK | RCC_CFGR_PPRE2_MSK);
    cfgr |= RCC_CFGR_HPRE_DIV1 | RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2;
    rcc->CFGR = cfgr;

    /* PLL off (it is off after reset) while reconfiguring; reserved bits of
     * PLLCFGR keep their reset value. PLLP field: (P / 2) - 1. */
    rcc->CR &= ~RCC_CR_PLLON;
    if (!wait_bits(&rcc->CR, RCC_CR_PLLRDY, 0)) {
        return CLOCK_ERR_PLL;
    }
    rcc->PLLCFGR = (rcc->PLLCFGR & ~pll_fields) |
                   (CLOCK_PLL_M << RCC_PLLCFGR_PLLM_POS) |
                   (CLOCK_PLL_N << RCC_PLLCFGR_PLLN_POS) |
                   ((CLOCK_PLL_P / 2u - 1u) << RCC_PLLCFGR_PLLP_POS) |
                   RCC_PLLCFGR_PLLSRC_HSE |
                   (CLOCK_PLL_Q << RCC_PLLCFGR_PLLQ_POS);
    rcc->CR |= RCC_CR_PLLON;
    if (!wait_bits(&rcc->CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) {
        return CLOCK_ERR_PLL;
    }

    rcc->CFGR = (rcc->CFGR & ~RCC_CFGR_SW_MSK) | RCC_CFGR_SW_PLL;
    if (!wait_bits(&rcc->CFGR, RCC_CFGR_SWS_MSK, RCC_CFGR_SWS_PLL)) {
        return CLOCK_ERR_SWITCH;
    }
    return CLOCK_OK;
}

int systick_start(systick_regs_t *st, uint32_t hclk_hz, uint32_t hz)
{
    uint32_t ticks;

    if (hz == 0u || hclk_hz / hz == 0u || hclk_hz / hz > 0x1000000u) {
        return -1;
    }
    ticks = hclk_hz / hz;
    st->CTRL = 0;
    st->LOAD = ticks - 1u;
    st->VAL = 0;
    st->CTRL = SYSTICK_CTRL_CLKSOURCE | SYSTICK_CTRL_TICKINT | SYSTICK_CTRL_ENABLE;
    return 0;
}
