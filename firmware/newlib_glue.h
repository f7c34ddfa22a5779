/* The platform functions newlib needs (newlib_glue.c) and what they report. */
#ifndef FIRMWARE_NEWLIB_GLUE_H
#define FIRMWARE_NEWLIB_GLUE_H

#include <stddef.h>

/* Bytes newlib's malloc has taken from the heap region through _sbrk so far. */
size_t heap_used(void);

#endif
