/*
 * SCCB master (OmniVision serial camera control bus, I2C-compatible) on the
 * STM32F407 I2C peripheral, standard mode 100 kHz, polled. Written from
 * RM0090 rev 19 section 27 (I2C) and the OmniVision SCCB specification.
 *
 * Transactions (SCCB has no repeated start: every phase ends with STOP):
 *   write:  S id(W) ACK sub ACK data ACK P         (3-phase write)
 *   read:   S id(W) ACK sub ACK P                  (2-phase write)
 *           S id(R) ACK data NACK P                (2-phase read)
 * The sensor's ACK is the SCCB "don't care" bit; the OV7670 drives it low,
 * so a missing ACK is reported as SCCB_ERR_NACK (absent / unpowered sensor).
 *
 * Every wait is bounded (SCCB_POLLS iterations, each calling st_poll() so a
 * host test can play the peripheral) and every error ends the transfer with
 * a STOP and clears the error flags. The register block comes by pointer:
 * host tests pass a fake in RAM.
 *
 * Board: I2C1, SCL PB8, SDA PB9 (AF4, open drain, internal pull-up; the
 * module should also carry 4.7 kOhm pull-ups to 3.3 V). PB6/PB7, the other
 * I2C1 pins, are DCMI D5/VSYNC; CAN1 is on PD0/PD1, not PB8/PB9.
 */
#ifndef HAL_STM32F4_SCCB_H
#define HAL_STM32F4_SCCB_H

#include "regs.h"

/* ---- I2C (RM0090 27.6), not in regs.h --------------------------------- */
typedef struct {
    ST_REG CR1;   /* 0x00 */
    ST_REG CR2;   /* 0x04 */
    ST_REG OAR1;  /* 0x08 */
    ST_REG OAR2;  /* 0x0C */
    ST_REG DR;    /* 0x10 */
    ST_REG SR1;   /* 0x14 */
    ST_REG SR2;   /* 0x18 */
    ST_REG CCR;   /* 0x1C */
    ST_REG TRISE; /* 0x20 */
    ST_REG FLTR;  /* 0x24 */
} i2c_regs_t;
ST_OFFSET(i2c_regs_t, DR, 0x10);
ST_OFFSET(i2c_regs_t, CCR, 0x1C);
ST_OFFSET(i2c_regs_t, FLTR, 0x24);

#define I2C_CR1_PE (1u << 0)
#define I2C_CR1_START (1u << 8)
#define I2C_CR1_STOP (1u << 9)
#define I2C_CR1_ACK (1u << 10)
#define I2C_CR1_SWRST (1u << 15)
#define I2C_CR2_FREQ_MSK (0x3Fu << 0) /* APB1 clock in MHz, 2..42 */
#define I2C_SR1_SB (1u << 0)
#define I2C_SR1_ADDR (1u << 1)
#define I2C_SR1_BTF (1u << 2)
#define I2C_SR1_STOPF (1u << 4)
#define I2C_SR1_RXNE (1u << 6)
#define I2C_SR1_TXE (1u << 7)
#define I2C_SR1_BERR (1u << 8)  /* rc_w0 */
#define I2C_SR1_ARLO (1u << 9)  /* rc_w0 */
#define I2C_SR1_AF (1u << 10)   /* rc_w0: acknowledge failure */
#define I2C_SR1_OVR (1u << 11)  /* rc_w0 */
#define I2C_SR2_MSL (1u << 0)
#define I2C_SR2_BUSY (1u << 1)
#define I2C_SR2_TRA (1u << 2)
#define I2C_CCR_MSK (0xFFFu << 0) /* standard mode: t_high = t_low = CCR / f_PCLK1 */
#define I2C_CCR_FS (1u << 15)

#define RCC_APB1ENR_I2C1EN (1u << 21)
#define RCC_APB1RSTR_I2C1RST (1u << 21)
#define GPIO_AF0_MCO 0u
#define GPIO_AF4_I2C1 4u

#define I2C1_BASE 0x40005400u
#define I2C1 ((i2c_regs_t *)I2C1_BASE)

/* Board pins: port B, SCL 8, SDA 9. */
#define SCCB_SCL_PIN 8u
#define SCCB_SDA_PIN 9u

#define SCCB_HZ 100000u
/* Poll budget of each wait: one byte at 100 kHz is 90 us, about 1500
 * iterations at 168 MHz (or 150 on the 16 MHz HSI); 20000 is a wide margin
 * and still gives up within a few ms. */
#define SCCB_POLLS 20000u

enum {
    SCCB_OK = 0,
    SCCB_ERR_TIMEOUT = -1, /* flag never came (bus stuck busy, no clock) */
    SCCB_ERR_NACK = -2,    /* no ACK to the id or a written byte */
    SCCB_ERR_BUS = -3,     /* bus error or arbitration lost */
    SCCB_ERR_CLOCK = -4    /* APB1 outside 2..42 MHz (sccb_init) */
};

typedef struct {
    i2c_regs_t *i2c;
} sccb_t;

/* The three timing registers for 100 kHz standard mode from the APB1
 * clock: FREQ = MHz, CCR = ceil(f / 200 kHz) (>= 4), TRISE = MHz + 1
 * (1000 ns maximum rise time). 42 MHz: FREQ 42, CCR 210, TRISE 43.
 * Returns SCCB_OK or SCCB_ERR_CLOCK. */
int sccb_timing(uint32_t pclk1_hz, uint32_t *freq, uint32_t *ccr, uint32_t *trise);

/* The APB1 clock the RCC is really running (CFGR SWS, HPRE, PPRE1): 42 MHz
 * after clock_init, 16 or 4 MHz if it stopped early on the HSI. */
uint32_t sccb_apb1_hz(const rcc_regs_t *rcc);

/* I2C1 clock on, peripheral reset, timing for 100 kHz, ACK off, enable.
 * Returns SCCB_OK or SCCB_ERR_CLOCK (peripheral left disabled). */
int sccb_init(sccb_t *b, rcc_regs_t *rcc, i2c_regs_t *i2c, uint32_t pclk1_hz);

/* PB8 SCL / PB9 SDA: AF4, open drain, pull-up. */
void sccb_pins_init(gpio_regs_t *gpiob);

/* id is the 8-bit write address (OV7670: 0x42; read uses id | 1). */
int sccb_write(sccb_t *b, uint8_t id, uint8_t reg, uint8_t val);
int sccb_read(sccb_t *b, uint8_t id, uint8_t reg, uint8_t *val);

#endif
