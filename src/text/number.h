/* number.h - the library's own strtod, for dose_set_string under DOSE_NO_MALLOC (the C
 * library's strtod may allocate: newlib's does). DOSE_STRTOD names the one the model uses. */
#ifndef DOSE_TEXT_NUMBER_H
#define DOSE_TEXT_NUMBER_H

/* Digits of a decimal number that are read exactly; those after them are not (number.c). */
#define DOSE_NUMBER_EXACT_DIGITS 40

/* As strtod for decimal text: leading white space, a sign, digits with a point, an exponent
 * (e or E), or inf, infinity, nan (any case). Correctly rounded (to nearest, ties to even)
 * when the number has at most DOSE_NUMBER_EXACT_DIGITS significant digits; past them within
 * one unit in the last place. Overflow gives an infinity, underflow 0 or a subnormal.
 * Hexadecimal floats are not read (end stops after the "0"). errno is not set. */
double dose_read_double(const char *text, char **end);

#ifdef DOSE_NO_MALLOC
#define DOSE_STRTOD dose_read_double
#else
#include <stdlib.h>
#define DOSE_STRTOD strtod
#endif

#endif /* DOSE_TEXT_NUMBER_H */
