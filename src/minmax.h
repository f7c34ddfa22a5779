/*
 * minmax.h - the larger and the smaller of two doubles, as one comparison.
 *
 * fmax and fmin are calls into libm wherever the compiler must honour their NaN rules (gcc and
 * clang at -O2 without -ffinite-math-only): a few nanoseconds each, several times per step on
 * the integrators' and the model's hot paths. These compile to one instruction. A NaN in a
 * gives b, as fmax and fmin do; b must be a number (a NaN there is returned).
 */
#ifndef DOSE_MINMAX_H
#define DOSE_MINMAX_H

static inline double dose_larger(double a, double b) { return a > b ? a : b; }
static inline double dose_smaller(double a, double b) { return a < b ? a : b; }

#endif /* DOSE_MINMAX_H */
