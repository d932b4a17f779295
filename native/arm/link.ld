/* The MPS2 boards' SSRAM1 at 0 (code, read-only data, data: QEMU loads the ELF there, so
 * nothing is copied at start) and SSRAM2 at 0x20000000 (the stack, growing down). */
MEMORY {
  CODE (rwx) : ORIGIN = 0x00000000, LENGTH = 4M
  STACK (rw) : ORIGIN = 0x20000000, LENGTH = 4M
}
SECTIONS {
  .text : { KEEP(*(.vectors)) *(.text*) *(.rodata*) . = ALIGN(4); } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  .data : { *(.data*) . = ALIGN(4); } > CODE
  .bss (NOLOAD) : { __bss_start__ = .; *(.bss*) *(COMMON) . = ALIGN(4); __bss_end__ = .; } > CODE
  end = .;
  _end = .;
  __stack_top__ = ORIGIN(STACK) + LENGTH(STACK);
}
