/* Instructions executed on the target, counted under QEMU: run with
 * -icount shift=0 (one instruction = 1 ns of virtual time) and read CMSDK
 * APB timer 0 of the mps2 boards (0x40000000, a 32-bit down counter on the
 * 25 MHz peripheral clock, which QEMU drives from that virtual time). A
 * loop of known length (2 instructions per turn) calibrates instructions
 * per timer tick, so the figures do not rest on the clock's nominal rate;
 * the resolution is one tick (about 40 instructions). The Cortex-M7's own
 * cycle counter (DWT CYCCNT) is not emulated by QEMU, and QEMU's cycle is
 * one instruction: these are instruction counts, not cycles of a real M7.
 * On the host every function is a no-op and nothing is printed. */
#ifndef FSA_TARGET_INSN_H
#define FSA_TARGET_INSN_H

#include <stdint.h>
#include <stdio.h>

#if defined(__arm__)

/* CMSDK APB timer 0: 0x40000000 on mps2-an500; its secure alias
 * 0x50000000 on mps2-an505 (the program runs in the secure state). */
#ifndef FSA_INSN_TIMER_BASE
#define FSA_INSN_TIMER_BASE 0x40000000u
#endif
#define INSN_TIMER ((volatile uint32_t *)FSA_INSN_TIMER_BASE) /* CTRL, VALUE, RELOAD */
#define INSN_CAL_TURNS 1000000u

static double insn_per_tick = 0.0;

static inline uint32_t insn_start(void) { return INSN_TIMER[1]; }
static inline uint32_t insn_stop(uint32_t t0) { return t0 - INSN_TIMER[1]; }

/* Start the timer free-running from 2^32 - 1 and calibrate it. */
static inline void insn_calibrate(void)
{
    uint32_t n = INSN_CAL_TURNS, t0, ticks;
    INSN_TIMER[0] = 0;
    INSN_TIMER[2] = 0xFFFFFFFFu;
    INSN_TIMER[1] = 0xFFFFFFFFu;
    INSN_TIMER[0] = 1;
    t0 = insn_start();
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    ticks = insn_stop(t0);
    insn_per_tick = ticks > 0 ? 2.0 * INSN_CAL_TURNS / ticks : 0.0;
    printf("INSN calibration: %u instructions in %lu timer ticks: %.3f instructions per tick\n",
           2u * INSN_CAL_TURNS, (unsigned long)ticks, insn_per_tick);
}

/* Print ticks (over n calls) as instructions per call. */
static inline void insn_report(const char *what, uint32_t ticks, int n)
{
    printf("INSN %s: %.0f instructions per call (%d calls)\n", what,
           (double)ticks * insn_per_tick / n, n);
}

#else

static inline uint32_t insn_start(void) { return 0; }
static inline uint32_t insn_stop(uint32_t t0) { return t0; }
static inline void insn_calibrate(void) {}
static inline void insn_report(const char *what, uint32_t ticks, int n)
{
    (void)what;
    (void)ticks;
    (void)n;
}

#endif

#endif
