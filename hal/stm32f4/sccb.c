#include "sccb.h"

#include "clock.h"

#define HSI_HZ 16000000u
#define SR1_ERRORS (I2C_SR1_AF | I2C_SR1_BERR | I2C_SR1_ARLO | I2C_SR1_OVR)

int sccb_timing(uint32_t pclk1_hz, uint32_t *freq, uint32_t *ccr, uint32_t *trise)
{
    uint32_t mhz = pclk1_hz / 1000000u;
    uint32_t c;

    /* RM0090 27.6.2: FREQ 2..42 MHz (at least 2 MHz in standard mode). */
    if (mhz < 2u || mhz > 42u) {
        return SCCB_ERR_CLOCK;
    }
    c = (pclk1_hz + 2u * SCCB_HZ - 1u) / (2u * SCCB_HZ); /* round up: <= 100 kHz */
    if (c < 4u) {
        c = 4u; /* minimum in standard mode */
    }
    *freq = mhz;
    *ccr = c;
    *trise = mhz + 1u; /* 1000 ns / t_PCLK1 + 1 */
    return SCCB_OK;
}

uint32_t sccb_apb1_hz(const rcc_regs_t *rcc)
{
    static const uint16_t hpre_div[8] = {2u, 4u, 8u, 16u, 64u, 128u, 256u, 512u};
    uint32_t cfgr = rcc->CFGR;
    uint32_t sws = cfgr & RCC_CFGR_SWS_MSK;
    uint32_t hz = sws == RCC_CFGR_SWS_PLL ? CLOCK_SYSCLK_HZ
                  : sws == (RCC_CFGR_SW_HSE << 2) ? CLOCK_HSE_HZ : HSI_HZ;
    uint32_t hpre = (cfgr & RCC_CFGR_HPRE_MSK) >> RCC_CFGR_HPRE_POS;
    uint32_t ppre1 = (cfgr & RCC_CFGR_PPRE1_MSK) >> RCC_CFGR_PPRE1_POS;

    if (hpre & 8u) {
        hz /= hpre_div[hpre & 7u];
    }
    if (ppre1 & 4u) {
        hz >>= (ppre1 & 3u) + 1u; /* 100: /2 ... 111: /16 */
    }
    return hz;
}

int sccb_init(sccb_t *b, rcc_regs_t *rcc, i2c_regs_t *i2c, uint32_t pclk1_hz)
{
    uint32_t freq, ccr, trise;

    b->i2c = i2c;
    rcc->APB1ENR |= RCC_APB1ENR_I2C1EN;
    (void)rcc->APB1ENR;
    /* Reset the peripheral (clears a BUSY flag left by a glitch at power-up). */
    rcc->APB1RSTR |= RCC_APB1RSTR_I2C1RST;
    rcc->APB1RSTR &= ~RCC_APB1RSTR_I2C1RST;
    i2c->CR1 = 0; /* PE off while the timing is written */
    if (sccb_timing(pclk1_hz, &freq, &ccr, &trise) != SCCB_OK) {
        return SCCB_ERR_CLOCK;
    }
    i2c->CR2 = freq; /* no interrupts, no DMA */
    i2c->CCR = ccr;  /* F/S = 0: standard mode, duty 1:1 */
    i2c->TRISE = trise;
    i2c->CR1 = I2C_CR1_PE; /* ACK off: single-byte reads end with NACK */
    return SCCB_OK;
}

void sccb_pins_init(gpio_regs_t *gpiob)
{
    static const uint8_t pins[2] = {SCCB_SCL_PIN, SCCB_SDA_PIN};
    unsigned i;

    /* Not gpio_config (board.c), which makes outputs push-pull: here the
     * output type is open drain before the pin becomes AF, so the pin never
     * drives the bus high. */
    for (i = 0; i < 2u; i++) {
        uint32_t pin = pins[i];
        uint32_t sh2 = 2u * pin;
        uint32_t sh4 = 4u * (pin & 7u);

        gpiob->AFR[pin >> 3] = (gpiob->AFR[pin >> 3] & ~(0xFu << sh4)) | (GPIO_AF4_I2C1 << sh4);
        gpiob->OTYPER |= 1u << pin;
        gpiob->OSPEEDR = (gpiob->OSPEEDR & ~(3u << sh2)) | (GPIO_SPEED_MED << sh2);
        gpiob->PUPDR = (gpiob->PUPDR & ~(3u << sh2)) | (GPIO_PULL_UP << sh2);
        gpiob->MODER = (gpiob->MODER & ~(3u << sh2)) | (GPIO_MODE_AF << sh2);
    }
}

/* ---- transfers ----------------------------------------------------------- */

/* Wait for any bit of `mask` in SR1; an error flag ends the wait. */
static int wait_sr1(i2c_regs_t *i2c, uint32_t mask)
{
    uint32_t n;

    for (n = 0; n < SCCB_POLLS; n++) {
        uint32_t sr1 = i2c->SR1;
        if (sr1 & I2C_SR1_AF) {
            return SCCB_ERR_NACK;
        }
        if (sr1 & (I2C_SR1_BERR | I2C_SR1_ARLO)) {
            return SCCB_ERR_BUS;
        }
        if (sr1 & mask) {
            return SCCB_OK;
        }
        st_poll();
    }
    return SCCB_ERR_TIMEOUT;
}

/* Wait until CR1.STOP is cleared by hardware and the bus is free. */
static int wait_idle(i2c_regs_t *i2c)
{
    uint32_t n;

    for (n = 0; n < SCCB_POLLS; n++) {
        if (!(i2c->CR1 & I2C_CR1_STOP) && !(i2c->SR2 & I2C_SR2_BUSY)) {
            return SCCB_OK;
        }
        st_poll();
    }
    return SCCB_ERR_TIMEOUT;
}

static void stop(i2c_regs_t *i2c)
{
    i2c->CR1 |= I2C_CR1_STOP;
    st_poll();
}

/* End a failed transfer: STOP, clear the rc_w0 error flags. */
static int fail(i2c_regs_t *i2c, int rc)
{
    stop(i2c);
    i2c->SR1 = i2c->SR1 & ~SR1_ERRORS;
    return rc;
}

/* START and the address byte; ADDR is still set on success. */
static int start_addr(i2c_regs_t *i2c, uint8_t addr)
{
    int rc = wait_idle(i2c);

    if (rc != SCCB_OK) {
        return rc; /* bus held busy: no STOP of ours can help */
    }
    i2c->CR1 |= I2C_CR1_START;
    st_poll();
    rc = wait_sr1(i2c, I2C_SR1_SB);
    if (rc != SCCB_OK) {
        return fail(i2c, rc);
    }
    i2c->DR = addr; /* reading SR1 (above) then writing DR clears SB */
    st_poll();
    rc = wait_sr1(i2c, I2C_SR1_ADDR);
    if (rc != SCCB_OK) {
        return fail(i2c, rc);
    }
    return SCCB_OK;
}

static void clear_addr(i2c_regs_t *i2c)
{
    (void)i2c->SR1; /* ADDR clears on SR1 then SR2 read */
    (void)i2c->SR2;
}

/* Transmit bytes after the address, wait for the last to be shifted out
 * (BTF), then STOP. */
static int send(i2c_regs_t *i2c, const uint8_t *p, unsigned n)
{
    unsigned i;
    int rc;

    clear_addr(i2c);
    for (i = 0; i < n; i++) {
        rc = wait_sr1(i2c, I2C_SR1_TXE);
        if (rc != SCCB_OK) {
            return fail(i2c, rc);
        }
        i2c->DR = p[i];
        st_poll();
    }
    rc = wait_sr1(i2c, I2C_SR1_BTF);
    if (rc != SCCB_OK) {
        return fail(i2c, rc);
    }
    stop(i2c);
    return SCCB_OK;
}

int sccb_write(sccb_t *b, uint8_t id, uint8_t reg, uint8_t val)
{
    const uint8_t bytes[2] = {reg, val};
    int rc = start_addr(b->i2c, (uint8_t)(id & 0xFEu));

    return rc != SCCB_OK ? rc : send(b->i2c, bytes, 2u);
}

int sccb_read(sccb_t *b, uint8_t id, uint8_t reg, uint8_t *val)
{
    i2c_regs_t *i2c = b->i2c;
    int rc;

    /* 2-phase write: sub-address, STOP. */
    rc = start_addr(i2c, (uint8_t)(id & 0xFEu));
    if (rc == SCCB_OK) {
        rc = send(i2c, &reg, 1u);
    }
    if (rc != SCCB_OK) {
        return rc;
    }
    /* 2-phase read, one byte (RM0090 27.3.3, single byte): ACK off before
     * ADDR is cleared, STOP right after, then wait RxNE. */
    rc = start_addr(i2c, (uint8_t)(id | 1u));
    if (rc != SCCB_OK) {
        return rc;
    }
    i2c->CR1 &= ~I2C_CR1_ACK;
    clear_addr(i2c);
    stop(i2c);
    rc = wait_sr1(i2c, I2C_SR1_RXNE);
    if (rc != SCCB_OK) {
        return fail(i2c, rc);
    }
    *val = (uint8_t)i2c->DR;
    return SCCB_OK;
}
