/* Numbers as text that reads back as the very same double: the shortest of 15, 16 or 17
 * significant digits that does (what scripts need, without the noise digits of a blind %.17g:
 * 0.021 stays "0.021", a grid time 0.0015 stays "0.0015" when it is that double). */
#ifndef DOSESIM_NUMBER_TEXT_H
#define DOSESIM_NUMBER_TEXT_H

#include <stddef.h>
#include <stdio.h>

/* Writes at most size bytes (32 always suffice); non-finite values as "nan", "inf", "-inf". */
void number_text(double v, char *out, size_t size);
/* number_text into f. */
void number_print(FILE *f, double v);

#endif
