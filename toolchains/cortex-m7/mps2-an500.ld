/* Linker script: Cortex-M7 on QEMU's -M mps2-an500 (Arm MPS2 FPGA image AN500).
 *
 * Memory map (QEMU 7.2, `info mtree` on mps2-an500; the same as the AN385/AN386 images):
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1, 4 MiB (mirrored at 0x00400000): code and the
 *                             vector table (VTOR = 0). QEMU's -kernel loads the ELF's load
 *                             addresses here; on the board it is the "flash" image.
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2/3, 4 MiB (mirrored at 0x20400000): data, bss,
 *                             heap (newlib's printf buffers), stack.
 *   0x60000000 .. 0x60ffffff  PSRAM, 16 MiB (unused here).
 * SSRAM1 is RAM in QEMU, but it is treated as read-only code memory here, as on a part with
 * flash: .data is loaded into it and copied to RAM by Reset_Handler (startup.c).
 */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

_estack = ORIGIN(RAM) + LENGTH(RAM);   /* initial MSP (full-descending, 8-byte aligned) */
_min_stack_size = 64K;                 /* the heap never grows into the last 64 KiB */

SECTIONS
{
  .isr_vector :
  {
    . = ALIGN(128);                    /* VTOR alignment */
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    . = ALIGN(4);
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .rodata :
  {
    . = ALIGN(8);
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(8);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    PROVIDE_HIDDEN(__exidx_start = .);
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    PROVIDE_HIDDEN(__exidx_end = .);
  } > FLASH

  /* Static constructors: __libc_init_array runs these (startup.c calls it before main). */
  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  .data :
  {
    . = ALIGN(8);
    _sdata = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(8);
    _edata = .;
  } > RAM AT> FLASH
  _sidata = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    _sbss = .;
    __bss_start__ = _sbss;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    _ebss = .;
    __bss_end__ = _ebss;
  } > RAM

  /* Heap: from here up to the stack reserve (newlib's _sbrk starts at `end`). */
  . = ALIGN(8);
  PROVIDE(end = .);
  PROVIDE(_end = .);
  PROVIDE(__end__ = .);
  ASSERT(. + _min_stack_size <= _estack, "RAM overflow: no room left for the stack")

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}
