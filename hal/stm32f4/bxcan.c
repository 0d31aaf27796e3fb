#include "bxcan.h"

static int wait_msr(can_regs_t *can, uint32_t mask, uint32_t want)
{
    uint32_t n;

    for (n = 0; n < BXCAN_WAIT_POLLS; n++) {
        if ((can->MSR & mask) == want) {
            return 1;
        }
        st_poll();
    }
    return (can->MSR & mask) == want;
}

int bxcan_init(can_regs_t *can, rcc_regs_t *rcc)
{
    rcc->APB1ENR |= RCC_APB1ENR_CAN1EN;
    (void)rcc->APB1ENR;

    /* Out of sleep (reset state), into init mode. */
    can->MCR = (can->MCR & ~CAN_MCR_SLEEP) | CAN_MCR_INRQ;
    if (!wait_msr(can, CAN_MSR_INAK | CAN_MSR_SLAK, CAN_MSR_INAK)) {
        return BXCAN_ERR_INIT;
    }
    can->MCR = CAN_MCR_INRQ | CAN_MCR_ABOM | CAN_MCR_TXFP | (can->MCR & CAN_MCR_DBF);
    can->BTR = BXCAN_BTR_VALUE; /* normal mode: LBKM = SILM = 0 */
    can->MCR &= ~CAN_MCR_INRQ;
    if (!wait_msr(can, CAN_MSR_INAK, 0)) {
        return BXCAN_ERR_START;
    }
    return BXCAN_OK;
}

int bxcan_send(can_regs_t *can, const can_frame_t *f)
{
    uint32_t tsr;
    unsigned mb;
    can_tx_mailbox_t *m;
    const uint8_t *d = f->data;

    if (f->id > 0x7FFu || f->dlc > 8u) {
        return HAL_ERR;
    }
    if (can->ESR & CAN_ESR_BOFF) {
        return HAL_CAN_BUS_OFF;
    }
    tsr = can->TSR;
    if (tsr & CAN_TSR_TME0) {
        mb = 0;
    } else if (tsr & CAN_TSR_TME1) {
        mb = 1;
    } else if (tsr & CAN_TSR_TME2) {
        mb = 2;
    } else {
        return HAL_CAN_FULL;
    }
    m = &can->TX[mb];
    m->TDTR = f->dlc;
    m->TDLR = (uint32_t)d[0] | ((uint32_t)d[1] << 8) | ((uint32_t)d[2] << 16) |
              ((uint32_t)d[3] << 24);
    m->TDHR = (uint32_t)d[4] | ((uint32_t)d[5] << 8) | ((uint32_t)d[6] << 16) |
              ((uint32_t)d[7] << 24);
    m->TIR = (f->id << CAN_TIR_STID_POS) | CAN_TIR_TXRQ;
    return HAL_OK;
}
