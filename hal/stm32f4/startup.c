/*
 * STM32F407 start-up: vector table (16 system exceptions + 82 interrupts),
 * Reset_Handler (copy .data, zero .bss, call main). The stack sits in the
 * CCM RAM (linker script: _sstack.._estack). Unused vectors and faults go
 * to Default_Handler, which spins until the IWDG resets the part.
 */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern int main(void);

#define SCB_VTOR (*(volatile uint32_t *)0xE000ED08u)

void Reset_Handler(void);
void Default_Handler(void);
void Default_Handler(void)
{
    for (;;) {
    }
}

/* Handlers defined elsewhere (port.c); weak so a build without them links. */
#define WEAK_DEFAULT __attribute__((weak, alias("Default_Handler")))
void NMI_Handler(void) WEAK_DEFAULT;
void HardFault_Handler(void) WEAK_DEFAULT;
void MemManage_Handler(void) WEAK_DEFAULT;
void BusFault_Handler(void) WEAK_DEFAULT;
void UsageFault_Handler(void) WEAK_DEFAULT;
void SVC_Handler(void) WEAK_DEFAULT;
void DebugMon_Handler(void) WEAK_DEFAULT;
void PendSV_Handler(void) WEAK_DEFAULT;
void SysTick_Handler(void) WEAK_DEFAULT;
void EXTI4_IRQHandler(void) WEAK_DEFAULT;         /* IRQ 10 */
void CAN1_SCE_IRQHandler(void) WEAK_DEFAULT;      /* IRQ 22 */
void DMA2_Stream1_IRQHandler(void) WEAK_DEFAULT;  /* IRQ 57 */
void DCMI_IRQHandler(void) WEAK_DEFAULT;          /* IRQ 78 */

typedef void (*vec_t)(void);
#define N_IRQ 82
#define D Default_Handler
__attribute__((section(".isr_vector"), used)) const vec_t vector_table[16 + N_IRQ] = {
    (vec_t)(uintptr_t)&_estack,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0, 0, 0, 0,
    SVC_Handler,
    DebugMon_Handler,
    0,
    PendSV_Handler,
    SysTick_Handler,
    /* IRQ 0..9 */
    D, D, D, D, D, D, D, D, D, D,
    /* 10 EXTI4, 11..19 */
    EXTI4_IRQHandler, D, D, D, D, D, D, D, D, D,
    /* 20, 21, 22 CAN1_SCE, 23..29 */
    D, D, CAN1_SCE_IRQHandler, D, D, D, D, D, D, D,
    /* 30..39 */
    D, D, D, D, D, D, D, D, D, D,
    /* 40..49 */
    D, D, D, D, D, D, D, D, D, D,
    /* 50..56, 57 DMA2_Stream1, 58, 59 */
    D, D, D, D, D, D, D, DMA2_Stream1_IRQHandler, D, D,
    /* 60..69 */
    D, D, D, D, D, D, D, D, D, D,
    /* 70..77, 78 DCMI, 79 */
    D, D, D, D, D, D, D, D, DCMI_IRQHandler, D,
    /* 80, 81 */
    D, D,
};
#undef D

void Reset_Handler(void)
{
    uint32_t *s = &_sidata, *d = &_sdata;

    while (d < &_edata) {
        *d++ = *s++;
    }
    for (d = &_sbss; d < &_ebss; d++) {
        *d = 0;
    }
    SCB_VTOR = (uint32_t)(uintptr_t)vector_table;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    (void)main();
    for (;;) { /* main never returns; if it does, the IWDG resets */
    }
}
