/* Unsigned big integers for the exact decimal conversions of format.c and number.c. */
#include "text/bignum.h"

static void trim(dose_bignum_t *b)
{
    while (b->n > 0 && b->w[b->n - 1] == 0) b->n--;
}

void dose_bignum_set(dose_bignum_t *b, uint64_t v)
{
    b->w[0] = (uint32_t)v;
    b->w[1] = (uint32_t)(v >> 32);
    b->n = 2;
    b->overflow = 0;
    trim(b);
}

void dose_bignum_mul_small(dose_bignum_t *b, uint32_t f)
{
    uint64_t carry = 0;
    for (int i = 0; i < b->n; i++) {
        uint64_t t = (uint64_t)b->w[i] * f + carry;
        b->w[i] = (uint32_t)t;
        carry = t >> 32;
    }
    if (carry == 0) return;
    if (b->n == DOSE_BIGNUM_WORDS) {
        b->overflow = 1;
        return;
    }
    b->w[b->n++] = (uint32_t)carry;
}

void dose_bignum_add_small(dose_bignum_t *b, uint32_t a)
{
    uint64_t carry = a;
    for (int i = 0; i < b->n && carry != 0; i++) {
        uint64_t t = (uint64_t)b->w[i] + carry;
        b->w[i] = (uint32_t)t;
        carry = t >> 32;
    }
    if (carry == 0) return;
    if (b->n == DOSE_BIGNUM_WORDS) {
        b->overflow = 1;
        return;
    }
    b->w[b->n++] = (uint32_t)carry;
}

void dose_bignum_mul_pow5(dose_bignum_t *b, int k)
{
    for (; k >= 13; k -= 13) dose_bignum_mul_small(b, 1220703125u); /* 5^13 < 2^32 */
    uint32_t f = 1;
    for (; k > 0; k--) f *= 5;
    dose_bignum_mul_small(b, f);
}

void dose_bignum_shift_left(dose_bignum_t *b, int bits)
{
    if (b->n == 0 || bits <= 0) return;
    int words = bits / 32, rest = bits % 32;
    int n = b->n + words + 1;
    if (n > DOSE_BIGNUM_WORDS) {
        b->overflow = 1;
        return;
    }
    for (int i = n - 1; i >= words; i--) {
        int src = i - words;
        uint64_t hi = src < b->n ? b->w[src] : 0;
        uint64_t lo = src - 1 >= 0 && src - 1 < b->n ? b->w[src - 1] : 0;
        b->w[i] = (uint32_t)(((hi << 32 | lo) << rest) >> 32);
    }
    for (int i = 0; i < words; i++) b->w[i] = 0;
    b->n = n;
    trim(b);
}

uint32_t dose_bignum_div_small(dose_bignum_t *b, uint32_t d)
{
    uint64_t rem = 0;
    for (int i = b->n - 1; i >= 0; i--) {
        uint64_t t = rem << 32 | b->w[i];
        b->w[i] = (uint32_t)(t / d);
        rem = t % d;
    }
    trim(b);
    return (uint32_t)rem;
}

int dose_bignum_compare(const dose_bignum_t *a, const dose_bignum_t *b)
{
    if (a->n != b->n) return a->n < b->n ? -1 : 1;
    for (int i = a->n - 1; i >= 0; i--)
        if (a->w[i] != b->w[i]) return a->w[i] < b->w[i] ? -1 : 1;
    return 0;
}
