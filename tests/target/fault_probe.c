// SPDX-License-Identifier: Apache-2.0
/* Cortex-M7 check of the fault path (startup.c): executes an undefined instruction. The
 * UsageFault escalates to HardFault (no configurable fault handler is enabled); the handler
 * must print it over semihosting and exit with status 3. */
#include <stdio.h>

int main(void) {
  printf("fault probe: executing UDF\n");
  fflush(stdout);
  __asm__ volatile("udf #0");
  printf("fault probe: still running after UDF\n");
  return 0;
}
