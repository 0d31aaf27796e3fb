#include "dcmi.h"

const dcmi_config_t dcmi_default_config = {
    160u, 120u, 2u, 0u, 4u, DCMI_CR_PCKPOL | DCMI_CR_VSPOL,
};

#define DCMI_DMA_POLLS 100000u

int dcmi_init(dcmi_cam_t *cam, rcc_regs_t *rcc, dcmi_regs_t *dcmi, dma_regs_t *dma,
              uint32_t dr_addr, uint32_t *ring, const dcmi_config_t *cfg)
{
    dma_stream_regs_t *s = &dma->S[DCMI_DMA_STREAM];
    uint32_t line = (uint32_t)cfg->width * cfg->bpp;
    uint32_t words;
    uint32_t n;

    if (cfg->width == 0u || cfg->width > DCMI_MAX_WIDTH || (cfg->bpp != 1u && cfg->bpp != 2u) ||
        cfg->half_lines == 0u || line % 4u != 0u || cfg->height % cfg->half_lines != 0u) {
        return -1;
    }
    words = DCMI_RING_WORDS(cfg->width, cfg->bpp, cfg->half_lines);
    if (words > 0xFFFFu) {
        return -1;
    }
    cam->dcmi = dcmi;
    cam->dma = dma;
    cam->dr_addr = dr_addr;
    cam->ring = (uint8_t *)ring;
    cam->cfg = *cfg;
    cam->rows_done = 0;
    cam->rows_read = 0;
    cam->frames = 0;
    cam->errors = 0;

    rcc->AHB1ENR |= RCC_AHB1ENR_DMA2EN;
    rcc->AHB2ENR |= RCC_AHB2ENR_DCMIEN;
    (void)rcc->AHB2ENR;

    dcmi->CR = 0;
    s->CR &= ~DMA_SxCR_EN;
    for (n = 0; n < DCMI_DMA_POLLS && (s->CR & DMA_SxCR_EN); n++) {
        st_poll();
    }
    if (s->CR & DMA_SxCR_EN) {
        return -1;
    }
    dma->LIFCR = DMA_S1_ALL;
    s->PAR = dr_addr;
    /* The pointer-to-integer cast is the DMA's bus address on the target;
     * on a 64-bit host only the low half lands in the fake register. */
    s->M0AR = (uint32_t)(uintptr_t)ring;
    s->NDTR = words;
    s->FCR = DMA_SxFCR_DMDIS | DMA_SxFCR_FTH_FULL | DMA_SxFCR_FEIE;
    s->CR = (DCMI_DMA_CHANNEL << DMA_SxCR_CHSEL_POS) | DMA_SxCR_PL_VHIGH | DMA_SxCR_MSIZE_WORD |
            DMA_SxCR_PSIZE_WORD | DMA_SxCR_MINC | DMA_SxCR_CIRC | DMA_SxCR_HTIE | DMA_SxCR_TCIE |
            DMA_SxCR_TEIE | DMA_SxCR_DMEIE; /* DIR = 00: peripheral to memory */

    /* 8-bit data (EDM 00), hardware sync (ESS 0), every frame (FCRC 00),
     * no crop, no JPEG. */
    dcmi->CR = (cfg->cr_sync & (DCMI_CR_PCKPOL | DCMI_CR_HSPOL | DCMI_CR_VSPOL)) |
               (cfg->snapshot ? DCMI_CR_CM : 0u);
    dcmi->ICR = DCMI_IT_FRAME | DCMI_IT_OVR | DCMI_IT_ERR | DCMI_IT_VSYNC | DCMI_IT_LINE;
    dcmi->IER = DCMI_IT_FRAME | DCMI_IT_OVR | DCMI_IT_ERR;
    return 0;
}

void dcmi_start(dcmi_cam_t *cam)
{
    cam->dma->S[DCMI_DMA_STREAM].CR |= DMA_SxCR_EN;
    cam->dcmi->CR |= DCMI_CR_ENABLE;
    cam->dcmi->CR |= DCMI_CR_CAPTURE;
}

void dcmi_dma_irq(dcmi_cam_t *cam)
{
    uint32_t isr = cam->dma->LISR & DMA_S1_ALL;

    cam->dma->LIFCR = isr;
    if (isr & (DMA_S1_TEIF | DMA_S1_DMEIF | DMA_S1_FEIF)) {
        cam->errors++;
    }
    /* HT and TC both pending means the ISR was late by a whole half: the
     * rows still count, dcmi_row detects the overrun. */
    if (isr & DMA_S1_HTIF) {
        cam->rows_done += cam->cfg.half_lines;
    }
    if (isr & DMA_S1_TCIF) {
        cam->rows_done += cam->cfg.half_lines;
    }
}

void dcmi_irq(dcmi_cam_t *cam)
{
    uint32_t mis = cam->dcmi->MIS;

    cam->dcmi->ICR = mis;
    if (mis & (DCMI_IT_OVR | DCMI_IT_ERR)) {
        cam->errors++;
    }
    if (mis & DCMI_IT_FRAME) {
        cam->frames++;
        if (cam->rows_done % cam->cfg.height != 0u) {
            cam->errors++; /* DMA and frame out of step */
        }
    }
}

int dcmi_row(dcmi_cam_t *cam, const uint8_t **row, uint32_t *row_in_frame)
{
    uint32_t done = cam->rows_done;
    uint32_t half = cam->cfg.half_lines;
    uint32_t line = (uint32_t)cam->cfg.width * cam->cfg.bpp;
    const uint8_t *src;
    uint32_t idx, i;

    if (done - cam->rows_read > half) { /* DMA is on the unread half */
        cam->rows_read = done - half;
        return HAL_ERR;
    }
    if (done == cam->rows_read) {
        return HAL_NONE;
    }
    idx = cam->rows_read % (2u * half);
    src = cam->ring + idx * line;
    if (cam->cfg.bpp == 2u) {
        for (i = 0; i < cam->cfg.width; i++) {
            cam->luma[i] = src[2u * i];
        }
        src = cam->luma;
    }
    if (cam->rows_done - cam->rows_read > half) { /* overwritten while copying */
        cam->rows_read = cam->rows_done - half;
        return HAL_ERR;
    }
    if (row_in_frame != NULL) {
        *row_in_frame = cam->rows_read % cam->cfg.height;
    }
    cam->rows_read++;
    *row = src;
    return HAL_OK;
}
