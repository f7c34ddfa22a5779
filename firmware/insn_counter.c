/* insn_counter.h: timer 1 of the CMSDK APB dual timer at 0x40002000 (hw/arm/mps2.c of QEMU),
 * free-running, 32 bits, no prescaler, counting down. */
#include "insn_counter.h"

#define DUALTIMER1_LOAD (*(volatile uint32_t *)0x40002000u)
#define DUALTIMER1_VALUE (*(volatile uint32_t *)0x40002004u)
#define DUALTIMER1_CONTROL (*(volatile uint32_t *)0x40002008u)
#define CONTROL_ENABLE 0x80u
#define CONTROL_32BIT 0x02u

#define TIMER_HZ 25000000.0

void insn_counter_start(void)
{
    DUALTIMER1_CONTROL = 0;
    DUALTIMER1_LOAD = 0xFFFFFFFFu;
    DUALTIMER1_CONTROL = CONTROL_ENABLE | CONTROL_32BIT; /* free-running: wraps to 0xFFFFFFFF */
}

uint32_t insn_counter_read(void) { return 0xFFFFFFFFu - DUALTIMER1_VALUE; }

double insn_counter_instructions(uint32_t counts)
{
    /* counts / TIMER_HZ seconds of virtual time, 2^shift ns per instruction */
    return (double)counts * (1e9 / TIMER_HZ) / (double)(1u << ICOUNT_SHIFT);
}

double insn_counter_calibrate(uint32_t iterations, double *expected)
{
    uint32_t start = insn_counter_read();
    uint32_t n = iterations;
    /* five instructions per iteration: three nops, subs, bne */
    __asm__ volatile("1:\n\tnop\n\tnop\n\tnop\n\tsubs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    uint32_t end = insn_counter_read();
    *expected = 5.0 * (double)iterations;
    return insn_counter_instructions(end - start);
}
