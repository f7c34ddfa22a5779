/* Units as people read them: the library's ASCII unit strings made typographic. */
#ifndef DOSESIM_UNITS_H
#define DOSESIM_UNITS_H

#include <stddef.h>

/* "N*m" -> "N·m", "m^3" -> "m³", "m^4/(s*N^0.5)" -> "m⁴/(s·√N)", "1" and "" -> "" (UTF-8).
 * Writes at most size bytes including the terminating NUL; returns out. */
char *units_pretty(const char *ascii, char *out, size_t size);
/* Columns a UTF-8 string takes on a terminal (one per code point: the units and symbols used
 * here are all single-width). */
size_t units_display_width(const char *utf8);

#endif
