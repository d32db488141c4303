/* Memory map of QEMU's mps2-an500 (ARM MPS2 with the AN500 FPGA image,
 * Cortex-M7; QEMU hw/arm/mps2.c): ZBT SSRAM1 4 MiB at 0 holds the vector
 * table, code and constants (QEMU loads the ELF there; on a board it is
 * the flash); ZBT SSRAM2&3 4 MiB at 0x20000000 the data, the heap newlib's
 * printf takes its buffers from, and the stack at the top. The tests' big
 * static arrays (the closed-form heightmap, the governor, about 1.3 MiB and
 * 0.5 MiB) fit in it. tests/target/startup.c copies .data and clears .bss. */
MEMORY
{
    SSRAM1 (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    SSRAM23 (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(fsa_reset_handler)

/* Kept free below the top of SSRAM2&3 for the stack (the worst stack of
 * fsa_governor_update is about 5 KiB, make cross; the tests add theirs). */
STACK_SIZE = 256K;

SECTIONS
{
    .text : {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        KEEP(*(.init)) KEEP(*(.fini))
        . = ALIGN(4);
        __preinit_array_start = .; KEEP(*(.preinit_array)) __preinit_array_end = .;
        __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .;
        __fini_array_start = .; KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) __fini_array_end = .;
        . = ALIGN(8);
    } > SSRAM1
    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > SSRAM1
    .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > SSRAM1

    .data : ALIGN(8) {
        __data_start__ = .;
        *(.data .data.*)
        . = ALIGN(8);
        __data_end__ = .;
    } > SSRAM23 AT > SSRAM1
    __data_load__ = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(8) {
        __bss_start__ = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(8);
        __bss_end__ = .;
    } > SSRAM23

    /* newlib's _sbrk grows the heap from `end` towards the stack. */
    end = .;
    _end = .;
    __end__ = .;
    __stack_top__ = ORIGIN(SSRAM23) + LENGTH(SSRAM23);
    ASSERT(end + STACK_SIZE <= __stack_top__, "mps2-an500.ld: no room left for the stack")
}
