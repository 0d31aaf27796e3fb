#include "iwdg.h"

int iwdg_compute(uint32_t timeout_ms, uint32_t *pr, uint32_t *rlr)
{
    uint32_t p;

    if (timeout_ms == 0u || timeout_ms > 32768u) {
        return -1;
    }
    for (p = 0; p <= 6u; p++) {
        /* LSI ticks per counter step: 4 << p; counts = t * f / (4 << p),
         * rounded to nearest. */
        uint32_t div = 4u << p;
        uint32_t counts = (timeout_ms * (IWDG_LSI_HZ / 1000u) + div / 2u) / div;
        if (counts >= 1u && counts <= 4096u) {
            *pr = p;
            *rlr = counts - 1u;
            return 0;
        }
    }
    return -1;
}

static void key(iwdg_regs_t *iwdg, uint32_t k)
{
    iwdg->KR = k;
    st_poll(); /* KR is write-only: lets a test see each key */
}

int iwdg_start(iwdg_regs_t *iwdg, uint32_t timeout_ms)
{
    uint32_t pr, rlr, n;

    if (iwdg_compute(timeout_ms, &pr, &rlr) != 0) {
        return -1;
    }
    key(iwdg, IWDG_KEY_START);
    key(iwdg, IWDG_KEY_ACCESS);
    iwdg->PR = pr;
    iwdg->RLR = rlr;
    for (n = 0; n < IWDG_WAIT_POLLS && (iwdg->SR & (IWDG_SR_PVU | IWDG_SR_RVU)); n++) {
        st_poll();
    }
    if (iwdg->SR & (IWDG_SR_PVU | IWDG_SR_RVU)) {
        return -2;
    }
    key(iwdg, IWDG_KEY_RELOAD);
    return 0;
}
