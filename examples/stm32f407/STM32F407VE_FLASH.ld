/* Linker script for the STM32F407VE: 512 KiB flash, 128 KiB SRAM (SRAM1 112 KiB + SRAM2 16 KiB,
 * contiguous) and 64 KiB core-coupled memory (RM0090 2.3 "Memory map" and 2.3.1 "Embedded
 * SRAM"). The STM32F407VG has 1 MiB flash: change FLASH's LENGTH. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 512K
  RAM (xrw)   : ORIGIN = 0x20000000, LENGTH = 128K
  CCMRAM (rw) : ORIGIN = 0x10000000, LENGTH = 64K
}

/* The stack grows down from the top of SRAM; the link fails when .data, .bss, the heap and the
 * minimum stack do not fit together. */
link_stack_top = ORIGIN(RAM) + LENGTH(RAM);
_min_heap_size = 0x0;
_min_stack_size = 0x1000;

SECTIONS
{
  .isr_vector :
  {
    . = ALIGN(4);
    KEEP(*(.isr_vector))
    . = ALIGN(4);
  } >FLASH

  .text :
  {
    . = ALIGN(4);
    *(.text)
    *(.text*)
    *(.glue_7)
    *(.glue_7t)
    *(.eh_frame)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
    _etext = .;
  } >FLASH

  /* Const data: the controller's knots, reciprocals and table live here. */
  .rodata :
  {
    . = ALIGN(4);
    *(.rodata)
    *(.rodata*)
    . = ALIGN(4);
  } >FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } >FLASH
  .ARM :
  {
    __exidx_start = .;
    *(.ARM.exidx*)
    __exidx_end = .;
  } >FLASH

  /* For newlib's __libc_init_array, if a project calls it. */
  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } >FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } >FLASH
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } >FLASH

  /* Initialised data: stored in flash, copied to SRAM by Reset_Handler. */
  link_data_load_start = LOADADDR(.data);
  .data :
  {
    . = ALIGN(4);
    link_data_start = .;
    *(.data)
    *(.data*)
    . = ALIGN(4);
    link_data_end = .;
  } >RAM AT> FLASH

  .bss :
  {
    . = ALIGN(4);
    link_bss_start = .;
    __bss_start__ = link_bss_start;
    *(.bss)
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    link_bss_end = .;
    __bss_end__ = link_bss_end;
  } >RAM

  ._user_heap_stack (NOLOAD) :
  {
    . = ALIGN(8);
    PROVIDE(end = .);
    PROVIDE(_end = .);
    . = . + _min_heap_size;
    . = . + _min_stack_size;
    . = ALIGN(8);
  } >RAM

  /* Core-coupled memory: zero wait states, but the DMA cannot reach it. Not initialised at
   * reset; put buffers there with __attribute__((section(".ccmram"))). */
  .ccmram (NOLOAD) :
  {
    . = ALIGN(4);
    *(.ccmram)
    *(.ccmram*)
    . = ALIGN(4);
  } >CCMRAM

  .ARM.attributes 0 : { *(.ARM.attributes) }
}
