/*
 * OmniVision OV7670 bring-up for the DCMI capture (dcmi.h): YUV422 QQVGA
 * 160x120, Y first (Y U Y V: the even bytes dcmi_row keeps are luma),
 * 320 bytes per row, 30 fps, PCLK rising edge, HREF high = data, VSYNC high =
 * blanking (dcmi_default_config). Register meanings from the OV7670/OV7171
 * datasheet and the OV7670 implementation guide; values in ov7670.c.
 *
 * XCLK: MCO1 on PA8 (AF0) from the HSI, 16 MHz undivided (in the sensor's
 * 10..48 MHz XCLK range; independent of clock_init, so it also runs when
 * the core stayed on the HSI). The sensor PLL (DBLV x6) makes 96 MHz of it,
 * the same PLL output as the implementation guide's 24 MHz x 4, and CLKRC =
 * 0x01 then gives the guide's 30 fps timing (PCLK 24 MHz / 4 = 6 MHz in
 * QQVGA after the COM14 divider). HSI accuracy (+-1 % trimmed at 25 C,
 * more over temperature) is the frame-rate accuracy.
 *
 * Sequence (ov7670_init): COM7 = 0x80 soft reset, OV7670_RESET_US wait,
 * PID (0x0A) must read 0x76 and VER (0x0B) 0x73, else OV7670_ERR_ID and
 * nothing more is written; then ov7670_qqvga_yuyv[] in order. The first
 * SCCB error ends it (its SCCB_ERR_* code is returned).
 */
#ifndef HAL_STM32F4_OV7670_H
#define HAL_STM32F4_OV7670_H

#include "regs.h"
#include "sccb.h"

#define OV7670_SCCB_ID 0x42u /* write; read 0x43 (7-bit address 0x21) */

/* Registers (datasheet table 5). */
#define OV7670_VREF 0x03u
#define OV7670_PID 0x0Au
#define OV7670_VER 0x0Bu
#define OV7670_COM3 0x0Cu
#define OV7670_CLKRC 0x11u
#define OV7670_COM7 0x12u
#define OV7670_COM10 0x15u
#define OV7670_HSTART 0x17u
#define OV7670_HSTOP 0x18u
#define OV7670_VSTRT 0x19u
#define OV7670_VSTOP 0x1Au
#define OV7670_HREF 0x32u
#define OV7670_TSLB 0x3Au
#define OV7670_COM13 0x3Du
#define OV7670_COM14 0x3Eu
#define OV7670_COM15 0x40u
#define OV7670_DBLV 0x6Bu
#define OV7670_SCALING_XSC 0x70u
#define OV7670_SCALING_YSC 0x71u
#define OV7670_SCALING_DCWCTR 0x72u
#define OV7670_SCALING_PCLK_DIV 0x73u
#define OV7670_SCALING_PCLK_DELAY 0xA2u

#define OV7670_COM7_RESET 0x80u
#define OV7670_PID_VALUE 0x76u
#define OV7670_VER_VALUE 0x73u

/* Registers settle within 1 ms of the soft reset (datasheet); 10 ms margin. */
#define OV7670_RESET_US 10000u
/* After XCLK starts, before the first SCCB access. */
#define OV7670_XCLK_US 1000u

/* RCC_CFGR MCO1 (RM0090 7.3.3): source 00 HSI, 01 LSE, 10 HSE, 11 PLL;
 * prescaler 0xx /1, 100 /2 ... 111 /5. */
#define RCC_CFGR_MCO1_POS 21u
#define RCC_CFGR_MCO1_MSK (0x3u << 21)
#define RCC_CFGR_MCO1_HSI (0x0u << 21)
#define RCC_CFGR_MCO1PRE_POS 24u
#define RCC_CFGR_MCO1PRE_MSK (0x7u << 24)
#define OV7670_XCLK_HZ 16000000u
#define OV7670_XCLK_PIN 8u /* PA8 */

enum {
    OV7670_OK = 0,
    /* SCCB_ERR_TIMEOUT / NACK / BUS / CLOCK (-1..-4) passed through */
    OV7670_ERR_ID = -10 /* PID/VER not 0x76/0x73: not an OV7670 */
};

typedef struct {
    uint8_t reg;
    uint8_t val;
} ov7670_reg_t;

/* The QQVGA YUYV 30 fps table (after the reset), written in this order. */
extern const ov7670_reg_t ov7670_qqvga_yuyv[];
extern const unsigned ov7670_qqvga_yuyv_len;

/* MCO1 = HSI / 1 on PA8 (AF0, high speed). */
void ov7670_xclk_start(rcc_regs_t *rcc, gpio_regs_t *gpioa);

/* Reset, identify, configure (see above). delay_us: busy wait. *id gets
 * PID << 8 | VER when they were read (may be NULL). OV7670_* / SCCB_ERR_*. */
int ov7670_init(sccb_t *bus, void (*delay_us)(uint32_t us), uint16_t *id);

/* Board bring-up: XCLK, wait, SCCB pins + I2C at the APB1 clock the RCC
 * really runs (sccb_apb1_hz), ov7670_init. The target passes RCC, GPIOA,
 * GPIOB, I2C1 and port_delay_us. */
int ov7670_board_init(rcc_regs_t *rcc, gpio_regs_t *gpioa, gpio_regs_t *gpiob, i2c_regs_t *i2c,
                      void (*delay_us)(uint32_t us), uint16_t *id);

#endif
