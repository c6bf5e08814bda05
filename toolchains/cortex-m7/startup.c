// SPDX-License-Identifier: Apache-2.0
/* Startup code for the Cortex-M7 test programs (QEMU -M mps2-an500, linker script
 * mps2-an500.ld; link with --specs=rdimon.specs -nostartfiles).
 *
 * Reset_Handler: enables the FPU (CPACR CP10/CP11 full access, DSB, ISB) before any
 * floating-point instruction can run, copies .data from its load address, zeroes .bss,
 * initialises newlib's semihosting I/O (librdimon), runs the static constructors
 * (__libc_init_array), calls main() and exits through semihosting SYS_EXIT_EXTENDED with
 * main's status. Faults print the fault status registers and the stacked PC over
 * semihosting and exit with status 3.
 */
#include <stdint.h>
#include <stdio.h>

#include "board.h"

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[];
extern uint32_t _estack[];

extern int main(void);
extern void __libc_init_array(void);
extern void initialise_monitor_handles(void);

/* -nostartfiles: crti.o/crtn.o are not linked, so provide the (empty) _init/_fini that
 * __libc_init_array/__libc_fini_array call; constructors come from .init_array. */
void _init(void) {}
void _fini(void) {}

/* ---------------------------------------------------------------- registers */
#define REG32(addr) (*(volatile uint32_t*)(addr))
#define SCB_CPACR REG32(0xE000ED88u)
#define SCB_HFSR REG32(0xE000ED2Cu)
#define SCB_CFSR REG32(0xE000ED28u)
#define SCB_MMFAR REG32(0xE000ED34u)
#define SCB_BFAR REG32(0xE000ED38u)
#define SYST_CSR REG32(0xE000E010u)
#define SYST_RVR REG32(0xE000E014u)
#define SYST_CVR REG32(0xE000E018u)

/* ---------------------------------------------------------------- semihosting */
enum { kSysWrite0 = 0x04, kSysExitExtended = 0x20 };
enum { kAdpStoppedApplicationExit = 0x20026 };

static inline uint32_t semihost(uint32_t op, const void* arg) {
  register uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void acs_semihost_write0(const char* s) { (void)semihost(kSysWrite0, s); }

void acs_semihost_exit(int status) {
  const uint32_t block[2] = {kAdpStoppedApplicationExit, (uint32_t)status};
  for (;;) {
    (void)semihost(kSysExitExtended, block);
  }
}

/* ---------------------------------------------------------------- SysTick */
static volatile uint32_t g_systick_overflows;

void SysTick_Handler(void) { ++g_systick_overflows; }

void acs_systick_start(void) {
  SYST_CSR = 0;
  SYST_RVR = 0x00FFFFFFu;
  SYST_CVR = 0;                         /* any write clears the counter */
  SYST_CSR = (1u << 2) | (1u << 1) | 1u; /* processor clock, interrupt, enable */
}

uint64_t acs_ticks(void) {
  uint32_t before, cvr;
  do {
    before = g_systick_overflows;
    cvr = SYST_CVR;
  } while (before != g_systick_overflows); /* a wrap in between: read again */
  return (uint64_t)before * 0x01000000u + (0x00FFFFFFu - (cvr & 0x00FFFFFFu));
}

__attribute__((naked)) void acs_spin_instructions(uint32_t n) {
  (void)n;
  __asm__ volatile(
      "1: subs r0, r0, #1\n"
      "   bne 1b\n"
      "   bx lr\n");
}

/* ---------------------------------------------------------------- faults */
static char* put_hex(char* p, uint32_t v) {
  static const char digits[] = "0123456789abcdef";
  *p++ = '0';
  *p++ = 'x';
  for (int i = 7; i >= 0; --i) *p++ = digits[(v >> (4 * i)) & 0xFu];
  return p;
}

static char* put_str(char* p, const char* s) {
  while (*s) *p++ = *s++;
  return p;
}

/* Called with the exception frame (r0-r3, r12, lr, pc, xpsr) and the fault's name. */
__attribute__((used, noreturn)) void fault_report(const uint32_t* frame, const char* name) {
  char buf[192];
  char* p = put_str(buf, "\n*** ");
  p = put_str(p, name);
  p = put_str(p, ": CFSR=");
  p = put_hex(p, SCB_CFSR);
  p = put_str(p, " HFSR=");
  p = put_hex(p, SCB_HFSR);
  p = put_str(p, " MMFAR=");
  p = put_hex(p, SCB_MMFAR);
  p = put_str(p, " BFAR=");
  p = put_hex(p, SCB_BFAR);
  p = put_str(p, " PC=");
  p = put_hex(p, frame[6]);
  p = put_str(p, " LR=");
  p = put_hex(p, frame[5]);
  p = put_str(p, "\n");
  *p = '\0';
  acs_semihost_write0(buf);
  acs_semihost_exit(3);
}

/* Each fault handler picks the stack the frame was pushed on (EXC_RETURN bit 2) and passes
 * it, with its name, to fault_report. Written in assembly so that nothing touches the stack
 * (or the FPU) first. */
#define ACS_FAULT_HANDLER(fn, label)                      \
  __attribute__((used)) const char fn##_name[] = label;   \
  __attribute__((naked, used)) void fn(void) {            \
    __asm__ volatile(                                     \
        "tst lr, #4\n"                                    \
        "ite eq\n"                                        \
        "mrseq r0, msp\n"                                 \
        "mrsne r0, psp\n"                                 \
        "ldr r1, =" #fn "_name\n"                         \
        "b fault_report\n"                                \
        ".ltorg\n");                                      \
  }

ACS_FAULT_HANDLER(HardFault_Handler, "HardFault")
ACS_FAULT_HANDLER(MemManage_Handler, "MemManage")
ACS_FAULT_HANDLER(BusFault_Handler, "BusFault")
ACS_FAULT_HANDLER(UsageFault_Handler, "UsageFault")
ACS_FAULT_HANDLER(NMI_Handler, "NMI")
ACS_FAULT_HANDLER(Default_Handler, "unexpected interrupt")

void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));

/* ---------------------------------------------------------------- reset */
__attribute__((noreturn, used)) void c_startup(void) {
  for (uint32_t *src = _sidata, *dst = _sdata; dst < _edata;) *dst++ = *src++;
  for (uint32_t* dst = _sbss; dst < _ebss;) *dst++ = 0u;
  initialise_monitor_handles(); /* newlib's stdin/stdout/stderr over semihosting */
  __libc_init_array();          /* static constructors */
  const int status = main();
  fflush(NULL);
  acs_semihost_exit(status);
}

/* The FPU is off at reset: any VFP instruction (the compiler may use the FP registers for
 * plain copies at -mfloat-abi=hard) would be a NOCP UsageFault. So the first thing is
 * CPACR |= 0xF << 20, and a DSB/ISB so that the next instruction sees it, in assembly, before
 * any compiled C runs. */
__attribute__((naked, noreturn)) void Reset_Handler(void) {
  __asm__ volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b c_startup\n"
      ".ltorg\n");
}

/* ---------------------------------------------------------------- vector table */
typedef void (*vector_t)(void);

/* 16 system exceptions and the MPS2 AN500's first 32 external interrupts (none enabled). */
__attribute__((section(".isr_vector"), used)) const vector_t g_vectors[16 + 32] = {
    (vector_t)_estack,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0,
    0,
    0,
    0,
    SVC_Handler,
    DebugMon_Handler,
    0,
    PendSV_Handler,
    SysTick_Handler,
    [16 ... 16 + 31] = Default_Handler,
};
