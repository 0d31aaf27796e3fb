#include "loop.h"

#include "iwdg.h"

void board_watchdog_boot(iwdg_regs_t *iwdg, rcc_regs_t *rcc, board_boot_t *b)
{
    b->csr = rcc->CSR & RCC_CSR_RSTF_MSK;
    b->wdg_reset = (b->csr & RCC_CSR_IWDGRSTF) ? 1u : 0u;
    rcc->CSR |= RCC_CSR_RMVF;
    st_poll(); /* lets a test play the flags being cleared */
    b->iwdg_rc = iwdg_start(iwdg, BOARD_IWDG_TIMEOUT_MS);
}

int board_loop_once(board_loop_t *l)
{
    int rc = l->poll(l->ctx);
    iwdg_kick(l->iwdg);
    if (l->iterations != UINT32_MAX) {
        l->iterations++;
    }
    if (rc < 0 && l->app_errors != UINT32_MAX) { /* an error code (APP_ERR) */
        l->app_errors++;
    }
    return rc;
}
