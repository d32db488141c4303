/* Memory map of QEMU's mps2-an505 (ARM MPS2 with the AN505 FPGA image,
 * Cortex-M33 with TrustZone; QEMU hw/arm/mps2-tz.c), secure state: the
 * CPU fetches its vector table from the secure alias of ZBT SSRAM1 at
 * 0x10000000 (4 MiB), which holds everything here: the first MiB the
 * vector table, code and constants, the other three the data, heap and
 * stack (the names of the regions are mps2-an500.ld's, so that the two
 * scripts differ in the MEMORY block only). tests/target/startup.c copies
 * .data and clears .bss. */
MEMORY
{
    SSRAM1 (rx)  : ORIGIN = 0x10000000, LENGTH = 1M
    SSRAM23 (rwx) : ORIGIN = 0x10100000, LENGTH = 3M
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
