#include "icm42688.h"

#define ICM_ACC_NUM 125525120 /* 9.80665 * 2^21 / 2048 = ICM_ACC_NUM / ICM_ACC_DEN */
#define ICM_ACC_DEN 12500
#define ICM_GYR_K 38342752043515LL /* round(2^55 * pi / 2952), see header */

const icm42688_axis_t icm42688_head_axes[3] = {
    {0u, +1}, /* head x (right)    = chip x (right) */
    {2u, +1}, /* head y (up)       = chip z (up) */
    {1u, -1}, /* head z (backward) = -chip y (forward) */
};

void icm42688_spi_init(spi_regs_t *spi, rcc_regs_t *rcc)
{
    rcc->APB2ENR |= RCC_APB2ENR_SPI1EN;
    (void)rcc->APB2ENR;
    spi->CR1 = 0; /* SPE off while configuring */
    spi->CR2 = 0;
    spi->CR1 = ICM_SPI_CR1 & ~SPI_CR1_SPE;
    spi->CR1 = ICM_SPI_CR1;
}

static int spi_wait(volatile uint32_t *sr, uint32_t mask, uint32_t want)
{
    uint32_t n;

    for (n = 0; n < SPI_WAIT_POLLS; n++) {
        if ((*sr & mask) == want) {
            return 0;
        }
        st_poll();
    }
    return (*sr & mask) == want ? 0 : -1;
}

int spi_xfer(void *ctx, const uint8_t *tx, uint8_t *rx, unsigned n)
{
    spi_dev_t *d = ctx;
    unsigned i;
    int rc = 0;

    d->cs_port->BSRR = 1u << (d->cs_pin + 16u); /* CS low */
    (void)d->spi->DR; /* drop a stale byte so RXNE pairs with this transfer */
    for (i = 0; i < n && rc == 0; i++) {
        rc = spi_wait(&d->spi->SR, SPI_SR_TXE, SPI_SR_TXE);
        if (rc == 0) {
            d->spi->DR = tx != NULL ? tx[i] : 0u;
            st_poll();
            rc = spi_wait(&d->spi->SR, SPI_SR_RXNE, SPI_SR_RXNE);
        }
        if (rc == 0) {
            uint8_t b = (uint8_t)d->spi->DR;
            if (rx != NULL) {
                rx[i] = b;
            }
        }
    }
    if (rc == 0) {
        rc = spi_wait(&d->spi->SR, SPI_SR_BSY, 0);
    }
    d->cs_port->BSRR = 1u << d->cs_pin; /* CS high */
    return rc;
}

void icm42688_exti_init(rcc_regs_t *rcc, syscfg_regs_t *syscfg, exti_regs_t *exti)
{
    rcc->APB2ENR |= RCC_APB2ENR_SYSCFGEN;
    (void)rcc->APB2ENR;
    /* EXTICR2 (index 1) holds lines 4..7; line 4 in bits 3:0. */
    syscfg->EXTICR[1] = (syscfg->EXTICR[1] & ~0xFu) | SYSCFG_EXTI_PORTC;
    exti->RTSR |= 1u << 4;
    exti->FTSR &= ~(1u << 4);
    exti->PR = 1u << 4;
    exti->IMR |= 1u << 4;
}

int icm42688_write(const icm42688_bus_t *bus, uint8_t reg, uint8_t val)
{
    uint8_t tx[2];

    tx[0] = (uint8_t)(reg & 0x7Fu);
    tx[1] = val;
    return bus->xfer(bus->ctx, tx, NULL, 2u) == 0 ? ICM_OK : ICM_ERR_BUS;
}

int icm42688_read(const icm42688_bus_t *bus, uint8_t reg, uint8_t *buf, unsigned n)
{
    uint8_t tx[17] = {0};
    uint8_t rx[17];
    unsigned i;

    if (n > 16u) {
        return ICM_ERR_BUS;
    }
    tx[0] = (uint8_t)(reg | ICM_SPI_READ);
    if (bus->xfer(bus->ctx, tx, rx, n + 1u) != 0) {
        return ICM_ERR_BUS;
    }
    for (i = 0; i < n; i++) {
        buf[i] = rx[i + 1u];
    }
    return ICM_OK;
}

static void delay(const icm42688_bus_t *bus, uint32_t us)
{
    if (bus->delay_us != NULL) {
        bus->delay_us(bus->ctx, us);
    }
}

int icm42688_init(const icm42688_bus_t *bus)
{
    static const uint8_t cfg[][2] = {
        {ICM_REG_INT_CONFIG, ICM_INT_CONFIG_VALUE},
        {ICM_REG_INT_CONFIG1, ICM_INT_CONFIG1_VALUE},
        {ICM_REG_INT_SOURCE0, ICM_INT_SOURCE0_UI_DRDY_INT1},
        {ICM_REG_GYRO_CONFIG0, ICM_GYRO_CONFIG0_VALUE},
        {ICM_REG_ACCEL_CONFIG0, ICM_ACCEL_CONFIG0_VALUE},
        {ICM_REG_PWR_MGMT0, ICM_PWR_MGMT0_LN},
    };
    uint8_t who = 0;
    unsigned i;

    if (icm42688_write(bus, ICM_REG_BANK_SEL, 0u) != ICM_OK ||
        icm42688_write(bus, ICM_REG_DEVICE_CONFIG, ICM_DEVICE_CONFIG_SOFT_RESET) != ICM_OK) {
        return ICM_ERR_BUS;
    }
    delay(bus, 1000u); /* soft reset: 1 ms before the next access */
    if (icm42688_read(bus, ICM_REG_WHO_AM_I, &who, 1u) != ICM_OK) {
        return ICM_ERR_BUS;
    }
    if (who != ICM_WHO_AM_I_VALUE) {
        return ICM_ERR_WHOAMI;
    }
    for (i = 0; i < sizeof cfg / sizeof cfg[0]; i++) {
        if (icm42688_write(bus, cfg[i][0], cfg[i][1]) != ICM_OK) {
            return ICM_ERR_BUS;
        }
    }
    delay(bus, 200u); /* after a sensor leaves OFF: no writes for 200 us */
    return ICM_OK;
}

static int32_t be16(const uint8_t *p)
{
    /* Two's complement without relying on an implementation-defined cast. */
    int32_t u = ((int32_t)p[0] << 8) | p[1];
    return u >= 0x8000 ? u - 0x10000 : u;
}

/* round(|c| * num / den) with the sign of c, halves away from zero. */
static int32_t scale_acc(int32_t c)
{
    int64_t m = (int64_t)(c < 0 ? -c : c) * ICM_ACC_NUM;
    int64_t q = (m + ICM_ACC_DEN / 2) / ICM_ACC_DEN;
    return (int32_t)(c < 0 ? -q : q);
}

static int32_t scale_gyr(int32_t c)
{
    /* |c| <= 32768 = 2^15 and K < 2^46: the product stays below 2^61. */
    uint64_t m = (uint64_t)(c < 0 ? -c : c) * (uint64_t)ICM_GYR_K;
    int64_t q = (int64_t)((m + (1ull << 31)) >> 32);
    return (int32_t)(c < 0 ? -q : q);
}

int icm42688_decode(const uint8_t raw[12], int32_t f[3], int32_t w[3])
{
    int32_t a[3], g[3];
    int rails = 0;
    unsigned i;

    for (i = 0; i < 3u; i++) {
        a[i] = be16(raw + 2u * i);
        g[i] = be16(raw + 6u + 2u * i);
        rails += (a[i] == -32768 || a[i] == 32767) + (g[i] == -32768 || g[i] == 32767);
    }
    for (i = 0; i < 3u; i++) {
        const icm42688_axis_t *ax = &icm42688_head_axes[i];
        f[i] = scale_acc(ax->sign * a[ax->src]); /* -(-32768) fits in int32 */
        w[i] = scale_gyr(ax->sign * g[ax->src]);
    }
    return rails;
}

int icm42688_sample(const icm42688_bus_t *bus, int64_t t_us, hal_imu_sample_t *s,
                    int32_t *temp_c100)
{
    uint8_t raw[ICM_BURST_LEN];

    if (icm42688_read(bus, ICM_REG_TEMP_DATA1, raw, ICM_BURST_LEN) != ICM_OK) {
        return ICM_ERR_BUS;
    }
    s->t_us = t_us;
    s->clamped = icm42688_decode(raw + 2, s->f, s->w) != 0;
    if (temp_c100 != NULL) {
        /* 100 * (t / 132.48 + 25) = t * 1250 / 1656 + 2500, rounded to
         * nearest, halves away from zero. */
        int32_t t = be16(raw);
        int32_t n = t * 1250;
        *temp_c100 = (n >= 0 ? (n + 828) / 1656 : -((-n + 828) / 1656)) + 2500;
    }
    return ICM_OK;
}
