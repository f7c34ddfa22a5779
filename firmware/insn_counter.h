/* Instructions executed, counted by QEMU's -icount mode: there every guest instruction advances
 * the virtual clock by 2^shift ns, and the MPS2 boards' CMSDK dual timer counts that clock at
 * 25 MHz. The count is QEMU's, deterministic and the same on every host: a proxy for cycles
 * (a real Cortex-M7 retires up to 2 instructions per cycle, an M4 takes 1 to 14 per
 * instruction; flash wait states add more), documented as such in docs/firmware.md. */
#ifndef FIRMWARE_INSN_COUNTER_H
#define FIRMWARE_INSN_COUNTER_H

#include <stdint.h>

/* The -icount shift the images are run with (firmware/firmware.mk passes the same). */
#ifndef ICOUNT_SHIFT
#define ICOUNT_SHIFT 7
#endif

/* Start the free-running timer. */
void insn_counter_start(void);
/* Timer counts since the start; modular, so the difference of two readings is exact. */
uint32_t insn_counter_read(void);
/* Instructions in a difference of readings. */
double insn_counter_instructions(uint32_t counts);
/* Run a loop of a known number of instructions and return what the counter measured, so that
 * the image can show the proxy works before it reports figures with it. */
double insn_counter_calibrate(uint32_t iterations, double *expected);

#endif
