/* Text output of the images: strings, integers and doubles formatted here rather than by
 * newlib's printf, so that what the image links from newlib is what the library needs. */
#ifndef FIRMWARE_PRINT_H
#define FIRMWARE_PRINT_H

#include <stdint.h>

void print_str(const char *s);
void print_uint(uint64_t value);
void print_int(int64_t value);
/* value in scientific notation with `digits` digits after the point (at most 15). */
void print_sci(double value, int digits);
/* value with `decimals` digits after the point (|value| < 1e15). */
void print_fixed(double value, int decimals);

#endif
