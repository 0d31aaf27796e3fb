/*
 * Cortex-M4 start-up for qemu -M netduinoplus2: vector table, Reset_Handler
 * (copy .data, zero .bss, start the SysTick instruction clock, call main),
 * fault handlers that report over semihosting and exit non-zero.
 */
#include <stdint.h>

#include "semihost.h"
#include "systick.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern int main(void);

void Reset_Handler(void);
void SysTick_Handler(void);
static void fault(const char *name) __attribute__((noreturn));

static void NMI_Handler(void) { fault("NMI"); }
static void HardFault_Handler(void) { fault("HardFault"); }
static void MemManage_Handler(void) { fault("MemManage"); }
static void BusFault_Handler(void) { fault("BusFault"); }
static void UsageFault_Handler(void) { fault("UsageFault"); }
static void Default_Handler(void) { fault("unexpected interrupt"); }

static void fault(const char *name)
{
    sh_write0("qemu: fault: ");
    sh_write0(name);
    sh_write0("\n");
    sh_exit_failure();
}

/* 16 system exceptions + 82 STM32F405 interrupts, all to Default_Handler. */
#define N_IRQ 82
typedef void (*vec_t)(void);
__attribute__((section(".isr_vector"), used)) const vec_t vector_table[16 + N_IRQ] = {
    (vec_t)(uintptr_t)&_estack,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0, 0, 0, 0,
    Default_Handler, /* SVCall */
    Default_Handler, /* DebugMon */
    0,
    Default_Handler, /* PendSV */
    SysTick_Handler,
#define D1 Default_Handler,
#define D10 D1 D1 D1 D1 D1 D1 D1 D1 D1 D1
    D10 D10 D10 D10 D10 D10 D10 D10 D1 D1 /* 82 */
#undef D10
#undef D1
};

void Reset_Handler(void)
{
    uint32_t *s = &_sidata, *d = &_sdata;
    while (d < &_edata) {
        *d++ = *s++;
    }
    for (d = &_sbss; d < &_ebss; d++) {
        *d = 0;
    }
    systick_start();
    (void)main();
    sh_exit_failure(); /* main must exit through semihosting */
}
