/*
 * stm32f407-helmet board: pin table, GPIO helper, NVIC priorities. The pin
 * assignment lives only here (board.c) and in docs/board.md.
 */
#ifndef HAL_STM32F4_BOARD_H
#define HAL_STM32F4_BOARD_H

#include "regs.h"

/* One pin: port index (0 = A ... 4 = E), pin 0..15, mode, AF, pull. */
typedef struct {
    uint8_t port;
    uint8_t pin;
    uint8_t mode;  /* GPIO_MODE_* */
    uint8_t af;    /* GPIO_AF*, used when mode is GPIO_MODE_AF */
    uint8_t pull;  /* GPIO_PULL_* */
    uint8_t speed; /* GPIO_SPEED_* */
} board_pin_t;

/* Configure one pin of `gpio` (push-pull output type). */
void gpio_config(gpio_regs_t *gpio, const board_pin_t *p);

/* The board's pins (SPI1 + IMU CS/INT, DCMI, CAN1); see docs/board.md. */
extern const board_pin_t board_pins[];
extern const unsigned board_pin_count;

/* Enable the GPIO port clocks and configure every pin of board_pins;
 * gpio[i] is port i (A..E). Leaves the IMU chip select high (idle). */
void board_pins_init(rcc_regs_t *rcc, gpio_regs_t *const gpio[5]);

/* IMU chip select and data-ready pins (also in board_pins). */
#define BOARD_IMU_CS_PORT 2u /* PC5 */
#define BOARD_IMU_CS_PIN 5u
#define BOARD_IMU_INT_PIN 4u /* PC4, EXTI4 */

/* NVIC priorities (0 = most urgent, 0..15). The DCMI DMA half/complete
 * interrupt has the tightest deadline (a row buffer half must be claimed
 * before the DMA wraps onto it); SysTick drives the time base. */
#define PRIO_DMA2_STREAM1 1u
#define PRIO_DCMI 2u
#define PRIO_EXTI4 3u
#define PRIO_SYSTICK 4u
#define PRIO_CAN1_SCE 5u

/* Set the priority of IRQ `irq` and enable it. */
void nvic_enable(nvic_regs_t *nvic, unsigned irq, unsigned prio);

#endif
