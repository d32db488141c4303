/* Bare-metal start-up for QEMU's mps2-an500 (Cortex-M7): the vector table,
 * the reset handler (FPU on, .data copied, .bss cleared, newlib's
 * semihosting handles opened, main called, exit through semihosting) and a
 * fault handler that reports and exits with a failure. With
 * mps2-an500.ld and newlib's librdimon (--specs=rdimon.specs
 * -nostartfiles): printf reaches the host's stdout through semihosting,
 * which QEMU provides with -semihosting-config enable=on,target=native.
 * Not part of the library: a board brings its own start-up and linker
 * script (examples/README.md). */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int main(void);
void initialise_monitor_handles(void);
void fsa_reset_handler(void);
void fsa_fault_handler(void);

extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __stack_top__[];

/* Coprocessor Access Control Register: CP10 and CP11 (the FPU) full access. */
#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)

typedef void (*vector_fn)(void);

/* Initial stack pointer, reset, then NMI, HardFault, MemManage, BusFault,
 * UsageFault; nothing else is enabled. */
__attribute__((section(".vectors"), used)) static const vector_fn vectors[16] = {
    (vector_fn)(uintptr_t)__stack_top__, fsa_reset_handler, fsa_fault_handler, fsa_fault_handler,
    fsa_fault_handler, fsa_fault_handler, fsa_fault_handler, 0, 0, 0, 0,
    fsa_fault_handler, fsa_fault_handler, 0, fsa_fault_handler, fsa_fault_handler};

/* Semihosting call (ARMv7-M: BKPT 0xAB, operation in r0, argument in r1). */
static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void fsa_fault_handler(void)
{
    /* SYS_WRITE0, then SYS_EXIT with ADP_Stopped_RunTimeErrorUnknown: QEMU
     * exits with status 1. */
    static const uint32_t exit_reason = 0x20023u;
    semihost(0x04, "target: FAULT (hard fault or exception)\n");
    semihost(0x18, (const void *)(uintptr_t)exit_reason);
    for (;;) {
    }
}

/* What crti.o would bring (-nostartfiles leaves it out): newlib's exit()
 * runs __libc_fini_array, which calls _fini; there are no C++ globals. */
void _init(void);
void _fini(void);
void _init(void) {}
void _fini(void) {}

static char stdout_buf[256];

/* Words between two linker symbols (as integers: they are different
 * objects to C, whose pointers must not be compared). */
static size_t words(const uint32_t *from, const uint32_t *to)
{
    return (size_t)((uintptr_t)to - (uintptr_t)from) / sizeof(uint32_t);
}

void fsa_reset_handler(void)
{
    size_t i, n;
    /* The FPU first: the code below may already use it (-mfloat-abi=hard). */
    SCB_CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    n = words(__data_start__, __data_end__);
    for (i = 0; i < n; ++i) {
        __data_start__[i] = __data_load__[i];
    }
    n = words(__bss_start__, __bss_end__);
    for (i = 0; i < n; ++i) {
        __bss_start__[i] = 0;
    }
    initialise_monitor_handles();
    /* Line-buffered from a static buffer: what was printed before a fault
     * is out, and printf needs no heap for it. */
    setvbuf(stdout, stdout_buf, _IOLBF, sizeof stdout_buf);
    exit(main());
}
