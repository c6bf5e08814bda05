// SPDX-License-Identifier: Apache-2.0
/* Cortex-M7 test board support (QEMU -M mps2-an500): semihosting and a SysTick tick counter.
 * Implemented in startup.c. C and C++. */
#ifndef ACS_CORTEX_M7_BOARD_H
#define ACS_CORTEX_M7_BOARD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Semihosting (bkpt 0xAB; qemu -semihosting-config enable=on,target=native). */
void acs_semihost_write0(const char* s);               /* SYS_WRITE0: a NUL-terminated string */
__attribute__((noreturn)) void acs_semihost_exit(int status); /* SYS_EXIT_EXTENDED */

/* SysTick from the processor clock, reload 0xFFFFFF, an overflow counter in SysTick_Handler:
 * acs_ticks() is a 64-bit monotonic tick count. Under qemu -icount shift=N the virtual clock
 * advances 2^N ns per instruction, so ticks are an exact, repeatable instruction measure
 * (DWT CYCCNT is not emulated). */
void acs_systick_start(void);
uint64_t acs_ticks(void);
/* Exactly 2*n + 1 instructions (a subs/bne loop), for calibrating ticks per instruction. */
void acs_spin_instructions(uint32_t n);

#ifdef __cplusplus
}
#endif

#endif
