/*
 * stm32f407-helmet hal_t port; see port.h. Interrupt handlers: SysTick,
 * EXTI4 (IMU data ready), DMA2 stream 1 (camera rows), DCMI (frame end,
 * errors).
 */
#include "port.h"

#include "board.h"
#include "bxcan.h"
#include "clock.h"

#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)
#define SCB_ICSR_PENDSTSET (1u << 26)
#define EXTI_LINE4 (1u << 4)

/* The camera ring: DMA2 writes it, so SRAM1/2 (not CCM), word-aligned. */
static uint32_t cam_ring[PORT_CAM_RING_WORDS] __attribute__((section(".dma_buffers"), aligned(4)));

static hal_stm32f4_t *g_port; /* for the interrupt handlers */

/* ---- time base ---------------------------------------------------------- */

static volatile uint32_t ms_lo, ms_hi;
static uint32_t cyc_per_us = CLOCK_HCLK_HZ / 1000000u;
static uint32_t systick_load;

static inline void barrier(void) { __asm__ volatile("" ::: "memory"); }
static inline uint32_t irq_save(void)
{
    uint32_t m;
    __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(m) : : "memory");
    return m;
}
static inline void irq_restore(uint32_t m)
{
    __asm__ volatile("msr primask, %0" : : "r"(m) : "memory");
}

void SysTick_Handler(void);
void SysTick_Handler(void)
{
    uint32_t lo = ms_lo + 1u;
    if (lo == 0u) {
        ms_hi = ms_hi + 1u;
    }
    ms_lo = lo;
}

int port_time_init(uint32_t hclk_hz)
{
    if (hclk_hz < 1000000u || systick_start(SYSTICK, hclk_hz, 1000u) != 0) {
        return -1;
    }
    cyc_per_us = hclk_hz / 1000000u;
    systick_load = hclk_hz / 1000u - 1u;
    SCB_SHPR3 = (SCB_SHPR3 & 0x00FFFFFFu) | ((PRIO_SYSTICK << (8u - NVIC_PRIO_BITS)) << 24);
    return 0;
}

int64_t port_now_us(void)
{
    uint32_t hi, lo, v1, v2, pend, v;
    uint64_t ms;

    do {
        hi = ms_hi;
        lo = ms_lo;
        v1 = SYSTICK->VAL;
        pend = SCB_ICSR & SCB_ICSR_PENDSTSET;
        v2 = SYSTICK->VAL;
    } while (hi != ms_hi || lo != ms_lo);
    ms = ((uint64_t)hi << 32) | lo;
    v = v1;
    if (pend) { /* wrapped, not yet counted (we preempt SysTick or PRIMASK) */
        ms++;
        v = v2;
    }
    if (v > systick_load) {
        v = systick_load;
    }
    return (int64_t)(ms * 1000u + (systick_load - v) / cyc_per_us);
}

void port_delay_us(uint32_t us)
{
    int64_t end = port_now_us() + (int64_t)us + 1;
    while (port_now_us() < end) {
    }
}

static void bus_delay(void *ctx, uint32_t us)
{
    (void)ctx;
    port_delay_us(us);
}

/* ---- IMU ---------------------------------------------------------------- */

void port_init(hal_stm32f4_t *p)
{
    unsigned i;
    uint8_t *b = (uint8_t *)p;
    for (i = 0; i < sizeof *p; i++) {
        b[i] = 0;
    }
    p->spi.spi = SPI1;
    p->spi.cs_port = GPIOC;
    p->spi.cs_pin = BOARD_IMU_CS_PIN;
    p->bus.xfer = spi_xfer;
    p->bus.delay_us = bus_delay;
    p->bus.ctx = &p->spi;
    p->err = "no error";
    g_port = p;
}

int port_imu_start(hal_stm32f4_t *p)
{
    int rc;

    p->imu_on = 0;
    EXTI->IMR &= ~EXTI_LINE4;
    icm42688_spi_init(SPI1, RCC);
    rc = icm42688_init(&p->bus);
    if (rc != ICM_OK) {
        p->err = rc == ICM_ERR_WHOAMI ? "IMU: WHO_AM_I is not 0x47" : "IMU: SPI timeout";
        return rc;
    }
    p->imu_settle_us = port_now_us() + PORT_IMU_SETTLE_US;
    p->q_head = p->q_tail = 0;
    p->imu_on = 1;
    icm42688_exti_init(RCC, SYSCFG, EXTI); /* clears PR, unmasks line 4 */
    nvic_enable(NVIC, IRQ_EXTI4, PRIO_EXTI4);
    return ICM_OK;
}

void EXTI4_IRQHandler(void);
void EXTI4_IRQHandler(void)
{
    hal_stm32f4_t *p = g_port;
    int64_t t = port_now_us();
    uint32_t head, next;
    uint8_t st;

    EXTI->PR = EXTI_LINE4;
    if (p == 0 || !p->imu_on) {
        return;
    }
    head = p->q_head;
    next = (head + 1u) & (PORT_IMU_QUEUE - 1u);
    if (next == p->q_tail) {
        p->imu_overruns++;
        return;
    }
    if (icm42688_read(&p->bus, ICM_REG_TEMP_DATA1, p->q[head].raw, ICM_BURST_LEN) != ICM_OK) {
        p->imu_bus_errors++;
        return;
    }
    /* Clears DATA_RDY_INT (INT_CONFIG0 reset value: clear on status read). */
    (void)icm42688_read(&p->bus, ICM_REG_INT_STATUS, &st, 1u);
    p->q[head].t_us = t;
    barrier();
    p->q_head = next;
}

int port_imu_pending(const hal_stm32f4_t *p) { return p->q_head != p->q_tail; }

static int imu_read(void *ctx, hal_imu_sample_t *s)
{
    hal_stm32f4_t *p = ctx;
    uint32_t tail;

    while ((tail = p->q_tail) != p->q_head) {
        const port_imu_raw_t *r = &p->q[tail];
        int64_t t;
        barrier();
        t = r->t_us;
        if (t >= p->imu_settle_us) {
            s->t_us = t;
            s->clamped = icm42688_decode(r->raw + 2, s->f, s->w) != 0;
        }
        barrier();
        p->q_tail = (tail + 1u) & (PORT_IMU_QUEUE - 1u);
        if (t >= p->imu_settle_us) {
            p->imu_samples++;
            return HAL_OK;
        }
    }
    return HAL_NONE;
}

/* ---- camera ------------------------------------------------------------- */

static int cam_setup(hal_stm32f4_t *p)
{
    dcmi_config_t cfg = dcmi_default_config;
    uint32_t m;
    int rc;

    cfg.width = PORT_CAM_WIDTH;
    cfg.height = PORT_CAM_HEIGHT;
    cfg.bpp = PORT_CAM_BPP;
    cfg.half_lines = PORT_CAM_HALF_LINES;
    m = irq_save();
    rc = dcmi_init(&p->cam, RCC, DCMI, DMA2, DCMI_DR_ADDR, cam_ring, &cfg);
    p->frame_t[0] = p->frame_t[1] = 0;
    p->rows_left = 0;
    if (rc == 0) {
        dcmi_start(&p->cam);
    }
    irq_restore(m);
    return rc;
}

int port_cam_start(hal_stm32f4_t *p)
{
    if (cam_setup(p) != 0) {
        p->err = "camera: DCMI/DMA setup failed";
        return -1;
    }
    nvic_enable(NVIC, IRQ_DMA2_STREAM1, PRIO_DMA2_STREAM1);
    nvic_enable(NVIC, IRQ_DCMI, PRIO_DCMI);
    p->cam_on = 1;
    return 0;
}

void DMA2_Stream1_IRQHandler(void);
void DMA2_Stream1_IRQHandler(void)
{
    hal_stm32f4_t *p = g_port;
    uint32_t before, after, r, h, half;
    int64_t t;

    if (p == 0) {
        DMA2->LIFCR = DMA_S1_ALL;
        return;
    }
    h = p->cam.cfg.height;
    half = p->cam.cfg.half_lines;
    before = p->cam.rows_done;
    dcmi_dma_irq(&p->cam);
    after = p->cam.rows_done;
    t = port_now_us();
    for (r = before; r != after; r += half) {
        if (r % h == 0u) { /* first half of frame r / h is in */
            p->frame_t[(r / h) & 1u] = t - (int64_t)half * PORT_CAM_ROW_US;
        }
    }
}

void DCMI_IRQHandler(void);
void DCMI_IRQHandler(void)
{
    if (g_port != 0) {
        dcmi_irq(&g_port->cam);
    } else {
        DCMI->ICR = DCMI->MIS;
    }
}

static int cam_begin(void *ctx, int64_t up_to_us, hal_cam_frame_t *fr)
{
    hal_stm32f4_t *p = ctx;
    dcmi_cam_t *c = &p->cam;
    uint32_t h = c->cfg.height, half = c->cfg.half_lines, done, read, m;
    int64_t t;

    if (!p->cam_on) {
        return HAL_NONE;
    }
    p->rows_left = 0;
    if (c->errors != 0u) { /* DMA error, DCMI overrun or lost frame sync */
        if (!p->frame_bad) { /* an aborted frame was counted by the loop */
            p->cam_lost++;
        }
        p->frame_bad = 0;
        p->cam_restarts++;
        if (cam_setup(p) != 0) {
            p->cam_on = 0;
            p->err = "camera: restart failed";
        }
        return HAL_NONE;
    }
    done = c->rows_done;
    read = c->rows_read;
    if (read % h != 0u || done - read > half) {
        /* Frames went by unread: skip to the newest one still claimable. */
        uint32_t start = done - done % h;
        uint32_t from = read - read % h;
        if (done - start > half) {
            start += h; /* its first rows are overwritten: wait for the next */
        }
        uint32_t lost = (start - from + h - 1u) / h;
        if (p->frame_bad && lost > 0u) {
            lost--; /* the frame aborted (HAL_FRAME_ABORT) is the loop's to count */
        }
        p->frame_bad = 0;
        p->cam_lost += lost;
        c->rows_read = read = start;
    }
    if (done - read < half || done == read) {
        return HAL_NONE; /* the next frame's first half is not in yet */
    }
    m = irq_save();
    t = p->frame_t[(read / h) & 1u];
    irq_restore(m);
    if (t > up_to_us) {
        return HAL_NONE;
    }
    fr->t_us = t;
    fr->width = c->cfg.width;
    fr->height = (uint16_t)h;
    p->rows_left = h;
    p->frame_bad = 0;
    return HAL_OK;
}

static int cam_row(void *ctx, const uint8_t **row)
{
    hal_stm32f4_t *p = ctx;

    if (p->rows_left == 0u) {
        p->err = "camera: cam_row without a frame";
        return HAL_ERR;
    }
    p->rows_left--;
    {
        int64_t t0 = port_now_us();
        for (;;) {
            int rc = dcmi_row(&p->cam, row, 0);
            if (rc == HAL_OK && p->cam.errors == 0u) {
                return HAL_OK;
            }
            if (rc == HAL_ERR || p->cam.errors != 0u ||
                port_now_us() - t0 > PORT_CAM_ROW_TIMEOUT_US) {
                /* rows overwritten, DMA/DCMI error or camera stopped: the
                 * loop drops the frame and counts it (cam_errors) */
                p->frame_bad = 1;
                p->rows_left = 0;
                return HAL_FRAME_ABORT;
            }
            __asm__ volatile("wfi"); /* next DMA half, or SysTick */
        }
    }
}

/* ---- CAN ---------------------------------------------------------------- */

int port_can_start(hal_stm32f4_t *p)
{
    int rc = bxcan_init(CAN1, RCC);
    p->can_on = rc == BXCAN_OK;
    if (rc != BXCAN_OK) {
        p->err = rc == BXCAN_ERR_START ? "CAN: no bus (never left init mode)"
                                       : "CAN: never entered init mode";
    }
    return rc;
}

static int can_send(void *ctx, const can_frame_t *f, int64_t t_us)
{
    hal_stm32f4_t *p = ctx;
    (void)t_us;
    if (!p->can_on) {
        return HAL_CAN_BUS_OFF;
    }
    return bxcan_send(CAN1, f);
}

static int64_t now_us(void *ctx)
{
    (void)ctx;
    return port_now_us();
}

static const char *last_error(void *ctx) { return ((hal_stm32f4_t *)ctx)->err; }

void port_bind(hal_stm32f4_t *p, hal_t *h)
{
    h->ctx = p;
    h->imu_read = imu_read;
    h->cam_begin = cam_begin; /* HAL_NONE while the camera is off */
    h->cam_row = cam_row;
    h->can_send = can_send;
    h->last_error = last_error;
    h->now_us = now_us;
}
