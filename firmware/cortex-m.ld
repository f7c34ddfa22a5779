/* Linker script of the Cortex-M test images on QEMU's MPS2 boards (mps2-an386, Cortex-M4;
 * mps2-an500, Cortex-M7). Both boards map ZBT SSRAM1 (4 MB) at 0x00000000, where the vector
 * table must be and where the image plays the part of flash, and ZBT SSRAM2/3 (4 MB) at
 * 0x20000000 for data, heap and stack (QEMU's hw/arm/mps2.c; ARM application notes AN386 and
 * AN500). The lengths below are what a mid-size MCU has, so that an image too large for one
 * fails to link rather than passing here. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 512K
}

STACK_SIZE = 64K;
HEAP_SIZE = 16K;  /* only newlib's number formatting asks for it (firmware/newlib_glue.c) */

ENTRY(reset_handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    .data : ALIGN(8)
    {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(8);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(8)
    {
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(8);
        __bss_end = .;
    } > RAM

    .heap (NOLOAD) : ALIGN(8)
    {
        __heap_start = .;
        . += HEAP_SIZE;
        __heap_end = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_bottom = .;
        . += STACK_SIZE;
        __stack_top = .;
    } > RAM
}
