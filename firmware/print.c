/* print.h: buffered in a small array, each call one semihosting write. */
#include <math.h>

#include "print.h"
#include "semihost.h"

void print_str(const char *s) { semihost_write(s); }

static char *format_uint(char *end, uint64_t value)
{
    *--end = '\0';
    do {
        *--end = (char)('0' + value % 10u);
        value /= 10u;
    } while (value != 0);
    return end;
}

void print_uint(uint64_t value)
{
    char text[24];
    semihost_write(format_uint(text + sizeof text, value));
}

void print_int(int64_t value)
{
    if (value < 0) {
        semihost_write("-");
        print_uint((uint64_t)0 - (uint64_t)value);
    } else {
        print_uint((uint64_t)value);
    }
}

/* the digits of |value| < 1e15 rounded to `decimals` places, with sign and point */
void print_fixed(double value, int decimals)
{
    if (!isfinite(value)) {
        semihost_write(isnan(value) ? "nan" : value > 0 ? "inf" : "-inf");
        return;
    }
    if (value < 0.0) semihost_write("-");
    double scale = 1.0;
    for (int i = 0; i < decimals; i++) scale *= 10.0;
    uint64_t scaled = (uint64_t)(fabs(value) * scale + 0.5);
    uint64_t whole = scaled / (uint64_t)scale, fraction = scaled % (uint64_t)scale;
    print_uint(whole);
    if (decimals <= 0) return;
    char text[24];
    char *p = text + sizeof text;
    *--p = '\0';
    for (int i = 0; i < decimals; i++, fraction /= 10u) *--p = (char)('0' + fraction % 10u);
    *--p = '.';
    semihost_write(p);
}

/* The exponent found by scaling with 10 rather than by log10(), so that the image's printing
 * links no libm function the library does not use itself. */
static double ten_to_minus(int digits)
{
    double x = 1.0;
    for (int i = 0; i < digits; i++) x /= 10.0;
    return x;
}

void print_sci(double value, int digits)
{
    if (!isfinite(value) || value == 0.0) {
        print_fixed(value, digits);
        if (value == 0.0) semihost_write("e+00");
        return;
    }
    double mantissa = fabs(value), limit = 10.0 - 0.5 * ten_to_minus(digits); /* 9.9996 shows as 10.000 */
    int exponent = 0;
    while (mantissa >= limit) mantissa /= 10.0, exponent++;
    while (mantissa < 1.0 - 0.5 * ten_to_minus(digits)) mantissa *= 10.0, exponent--;
    print_fixed(value < 0.0 ? -mantissa : mantissa, digits);
    semihost_write(exponent < 0 ? "e-" : "e+");
    if (exponent < 0) exponent = -exponent;
    if (exponent < 10) semihost_write("0");
    print_uint((uint64_t)exponent);
}
