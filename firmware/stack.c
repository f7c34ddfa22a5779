/* Painted-stack measurement (stack.h). The region is [__stack_bottom, __stack_top) of cortex-m.ld. */
#include <stdint.h>

#include "stack.h"

extern uint32_t __stack_bottom[], __stack_top[];

#define STACK_PAINT 0xC0FFEE5Au

void stack_paint(void)
{
    uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    /* leave the words just below the stack pointer alone: this function's own frame may grow
     * into them while it runs */
    for (volatile uint32_t *p = __stack_bottom; p < sp - 16; p++) *p = STACK_PAINT;
}

size_t stack_used(void)
{
    const uint32_t *p = __stack_bottom;
    while (p < __stack_top && *p == STACK_PAINT) p++;
    return (size_t)((const char *)__stack_top - (const char *)p);
}

size_t stack_size(void) { return (size_t)((const char *)__stack_top - (const char *)__stack_bottom); }
