/*
 * Instruction clock for the emulator: SysTick on the processor clock with
 * the maximum reload, wraps counted in SysTick_Handler. Under
 * qemu -icount shift=0 on netduinoplus2 it runs at 168 MHz of virtual time
 * (1 ns per instruction), so instructions = ticks * 1000 / 168
 * (docs/performance.md, "Instructions"). Without -icount the figure follows host time.
 */
#ifndef HAL_QEMU_SYSTICK_H
#define HAL_QEMU_SYSTICK_H

#include <stdint.h>

void systick_start(void);
uint64_t systick_ticks(void); /* ticks since systick_start() */
/* ticks -> instructions (icount shift=0), rounded. */
uint64_t systick_to_instr(uint64_t ticks);

#endif
