#include "ov7670.h"

#include "board.h"

/* After the COM7 soft reset every register is at its default; only these are
 * changed. Order: clocks and format first, then scaling, window, byte order.
 * Bits named reserved keep their default value. */
const ov7670_reg_t ov7670_qqvga_yuyv[] = {
    /* CLKRC: bit 6 = 0 (use the prescaler), bits 5:0 = 1: internal clock =
     * PLL output / 4 (= 96 MHz / 4 = 24 MHz: the 30 fps VGA timing of
     * 784 x 510 pixel times, 2 PCLK each). */
    {OV7670_CLKRC, 0x01u},
    /* DBLV: bits 7:6 = 10: PLL x6 (16 MHz XCLK -> 96 MHz), bit 4 = 0:
     * internal regulator on, bits 3:0 = 0xA reserved default. */
    {OV7670_DBLV, 0x8Au},
    /* COM7: bit 7 = 0 (no reset), bits 5:3 = 0 (no preset CIF/QVGA/QCIF
     * size: VGA timing, scaled below), bits 2,0 = 00: YUV output. */
    {OV7670_COM7, 0x00u},
    /* COM3: bit 2 DCW enable (down-sampling, cropping, windowing), bit 3
     * scale enable off (the DCW does the /4), no output swap. */
    {OV7670_COM3, 0x04u},
    /* COM14: bit 4 DCW and PCLK scaling enable, bit 3 manual scaling,
     * bits 2:0 = 010: PCLK divided by 4 (6 MHz, 320 bytes per row). */
    {OV7670_COM14, 0x1Au},
    /* SCALING_XSC / YSC: bit 7 = 0 no test pattern, bits 6:0 the default
     * horizontal (0x3A) and vertical (0x35) scale factors. */
    {OV7670_SCALING_XSC, 0x3Au},
    {OV7670_SCALING_YSC, 0x35u},
    /* SCALING_DCWCTR: bits 5:4 = 10 vertical down-sample by 4, bits 1:0 =
     * 10 horizontal down-sample by 4 (640x480 -> 160x120), no averaging. */
    {OV7670_SCALING_DCWCTR, 0x22u},
    /* SCALING_PCLK_DIV: bits 7:4 reserved (0xF), bit 3 = 0 divider not
     * bypassed, bits 2:0 = 010: DSP scale clock / 4 (matches COM14). */
    {OV7670_SCALING_PCLK_DIV, 0xF2u},
    /* SCALING_PCLK_DELAY: bits 6:0 = 2, scaling output delay (the guide's
     * QQVGA value, aligns HREF with the down-sampled pixels). */
    {OV7670_SCALING_PCLK_DELAY, 0x02u},
    /* Output window (implementation guide QQVGA values): HSTART/HSTOP are
     * the high 8 bits of the horizontal start/stop, HREF bits 5:3 / 2:0
     * their low 3 bits (0xA4: 100 / 100, bits 7:6 = 10 HREF edge offset);
     * VSTRT/VSTOP the high 8 bits of the vertical start/stop, VREF bits
     * 3:2 / 1:0 their low 2 bits. */
    {OV7670_HSTART, 0x16u},
    {OV7670_HSTOP, 0x04u},
    {OV7670_HREF, 0xA4u},
    {OV7670_VSTRT, 0x02u},
    {OV7670_VSTOP, 0x7Au},
    {OV7670_VREF, 0x0Au},
    /* TSLB: bit 3 = 0 with COM13 bit 0 = 0: output order Y U Y V (luma
     * first, as dcmi_row expects; the reset value 0x0D gives U Y V Y),
     * bit 0 = 0: no automatic window after the size change (set above),
     * bit 2 reserved default 1. */
    {OV7670_TSLB, 0x04u},
    /* COM13: bit 7 gamma on, bit 6 = 0 UV saturation fixed, bit 3 reserved
     * default 1, bit 0 = 0 UV not swapped (see TSLB). */
    {OV7670_COM13, 0x88u},
    /* COM15: bits 7:6 = 11 full output range 0x00..0xFF, bits 5:4 = 00
     * (RGB565/555 off: YUV). */
    {OV7670_COM15, 0xC0u},
    /* COM10: VSYNC high = blanking, HREF high = data, PCLK always toggles,
     * data changes on the falling edge (DCMI samples on the rising edge):
     * dcmi_default_config's PCKPOL | VSPOL. */
    {OV7670_COM10, 0x00u},
};
const unsigned ov7670_qqvga_yuyv_len = sizeof ov7670_qqvga_yuyv / sizeof ov7670_qqvga_yuyv[0];

void ov7670_xclk_start(rcc_regs_t *rcc, gpio_regs_t *gpioa)
{
    static const board_pin_t mco1 = {0u, OV7670_XCLK_PIN, GPIO_MODE_AF, GPIO_AF0_MCO,
                                     GPIO_PULL_NONE, GPIO_SPEED_HIGH};

    rcc->CR |= RCC_CR_HSION; /* on since reset; never switched off */
    rcc->AHB1ENR |= RCC_AHB1ENR_GPIOAEN;
    (void)rcc->AHB1ENR;
    rcc->CFGR = (rcc->CFGR & ~(RCC_CFGR_MCO1_MSK | RCC_CFGR_MCO1PRE_MSK)) | RCC_CFGR_MCO1_HSI;
    gpio_config(gpioa, &mco1);
}

int ov7670_init(sccb_t *bus, void (*delay_us)(uint32_t us), uint16_t *id)
{
    uint8_t pid, ver;
    unsigned i;
    int rc;

    rc = sccb_write(bus, OV7670_SCCB_ID, OV7670_COM7, OV7670_COM7_RESET);
    if (rc != SCCB_OK) {
        return rc;
    }
    delay_us(OV7670_RESET_US);
    rc = sccb_read(bus, OV7670_SCCB_ID, OV7670_PID, &pid);
    if (rc == SCCB_OK) {
        rc = sccb_read(bus, OV7670_SCCB_ID, OV7670_VER, &ver);
    }
    if (rc != SCCB_OK) {
        return rc;
    }
    if (id != NULL) {
        *id = (uint16_t)((pid << 8) | ver);
    }
    if (pid != OV7670_PID_VALUE || ver != OV7670_VER_VALUE) {
        return OV7670_ERR_ID;
    }
    for (i = 0; i < ov7670_qqvga_yuyv_len; i++) {
        rc = sccb_write(bus, OV7670_SCCB_ID, ov7670_qqvga_yuyv[i].reg, ov7670_qqvga_yuyv[i].val);
        if (rc != SCCB_OK) {
            return rc;
        }
    }
    return OV7670_OK;
}

int ov7670_board_init(rcc_regs_t *rcc, gpio_regs_t *gpioa, gpio_regs_t *gpiob, i2c_regs_t *i2c,
                      void (*delay_us)(uint32_t us), uint16_t *id)
{
    sccb_t bus;
    int rc;

    ov7670_xclk_start(rcc, gpioa);
    delay_us(OV7670_XCLK_US);
    rcc->AHB1ENR |= RCC_AHB1ENR_GPIOBEN;
    (void)rcc->AHB1ENR;
    sccb_pins_init(gpiob);
    rc = sccb_init(&bus, rcc, i2c, sccb_apb1_hz(rcc));
    if (rc != SCCB_OK) {
        return rc;
    }
    return ov7670_init(&bus, delay_us, id);
}
