/* The stack's high-water mark by painting: startup fills the unused stack with a pattern, and
 * stack_used() finds the deepest word that no longer holds it. */
#ifndef FIRMWARE_STACK_H
#define FIRMWARE_STACK_H

#include <stddef.h>

/* Fill the stack below the caller's frame with the pattern (called once, from startup). */
void stack_paint(void);
/* Bytes of stack ever used since stack_paint (from the top of the stack region). */
size_t stack_used(void);
/* Size of the stack region of the linker script. */
size_t stack_size(void);

#endif
