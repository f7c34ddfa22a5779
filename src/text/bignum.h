/* bignum.h - unsigned integers of a few thousand bits, enough for the exact decimal value of
 * any double (format.c) and for comparing a decimal number with a binary midpoint (number.c).
 * On the stack of the one call that uses them: no allocation. */
#ifndef DOSE_TEXT_BIGNUM_H
#define DOSE_TEXT_BIGNUM_H

#include <stdint.h>

/* 2^-1074 is 5^1074 / 10^1074: 2,494 bits; a decimal of 40 digits times 5^383 and shifted
 * by 1,100 bits stays below 3,000 (number.c). */
#define DOSE_BIGNUM_WORDS 96

typedef struct dose_bignum {
    uint32_t w[DOSE_BIGNUM_WORDS]; /* least significant first */
    int n;                         /* words in use; 0 is zero */
    int overflow;                  /* an operation needed more words: the value is wrong */
} dose_bignum_t;

void dose_bignum_set(dose_bignum_t *b, uint64_t v);
void dose_bignum_mul_small(dose_bignum_t *b, uint32_t f);
void dose_bignum_add_small(dose_bignum_t *b, uint32_t a);
void dose_bignum_mul_pow5(dose_bignum_t *b, int k);
void dose_bignum_shift_left(dose_bignum_t *b, int bits);
/* b /= d; returns the remainder. */
uint32_t dose_bignum_div_small(dose_bignum_t *b, uint32_t d);
/* -1, 0, +1 as a < b, a == b, a > b. */
int dose_bignum_compare(const dose_bignum_t *a, const dose_bignum_t *b);

#endif /* DOSE_TEXT_BIGNUM_H */
