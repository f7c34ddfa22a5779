/* Reset and fault handling of the Cortex-M test images: the vector table, copying .data from
 * flash, zeroing .bss, enabling the FPU, painting the stack for the high-water measurement
 * (stack.c), then main() and its status through semihosting. Symbols come from cortex-m.ld. */
#include <stdint.h>

#include "semihost.h"
#include "stack.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];

int main(void);
void reset_handler(void) __attribute__((noreturn));
void fault_handler(void) __attribute__((noreturn));

/* Only the entries a program without interrupts can reach: a fault of any kind stops the run. */
__attribute__((section(".vectors"), used)) static void (*const vector_table[16])(void) = {
    (void (*)(void))(uintptr_t)__stack_top, /* initial stack pointer */
    reset_handler,
    fault_handler, /* NMI */
    fault_handler, /* HardFault */
    fault_handler, /* MemManage */
    fault_handler, /* BusFault */
    fault_handler, /* UsageFault */
    0, 0, 0, 0,
    fault_handler, /* SVCall */
    fault_handler, /* DebugMonitor */
    0,
    fault_handler, /* PendSV */
    fault_handler, /* SysTick */
};

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)

/* Coprocessors 10 and 11 (the FPU) full access; nothing may touch a floating-point register
 * before this, so this function does no floating-point work. */
static void enable_fpu(void)
{
    SCB_CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
}

void reset_handler(void)
{
    for (uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
    for (uint32_t *dst = __bss_start; dst < __bss_end;) *dst++ = 0;
    enable_fpu();
    stack_paint();
    semihost_exit(main());
}

static void write_hex(uint32_t value)
{
    char text[11] = "0x";
    for (int i = 0; i < 8; i++) text[2 + i] = "0123456789abcdef"[(value >> (28 - 4 * i)) & 0xFu];
    text[10] = '\0';
    semihost_write(text);
}

void fault_handler(void)
{
    semihost_write("FAULT: exception, CFSR = ");
    write_hex(SCB_CFSR);
    semihost_write("\n");
    semihost_exit(3);
}
