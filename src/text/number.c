/* The library's own strtod (number.h): an approximation from the first 19 digits, then
 * corrected to the nearest double by exact comparisons with the midpoints to its neighbours. */
#include <stdint.h>
#include <string.h>

#include "text/bignum.h"
#include "text/number.h"

typedef struct {
    dose_bignum_t digits; /* the significant digits read exactly, as an integer */
    uint64_t first19;     /* the first 19 of them */
    int count;            /* significant digits seen (exact or not) */
    int exp10;            /* value = digits x 10^exp10 (+ what was dropped) */
    int dropped_nonzero;  /* a nonzero digit past DOSE_NUMBER_EXACT_DIGITS */
} read_decimal_t;

static int lower(int c) { return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c; }

static int is_space(int c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

/* The word w (lower case) at s in any case: its length, else 0. */
static size_t word_at(const char *s, const char *w)
{
    size_t n = 0;
    while (w[n] && lower((unsigned char)s[n]) == w[n]) n++;
    return w[n] == '\0' ? n : 0;
}

static double from_bits(uint64_t bits)
{
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

static uint64_t to_bits(double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    return bits;
}

/* A positive double (or the infinity, as 2^1024) as m x 2^e. */
static void split(uint64_t bits, uint64_t *m, int *e)
{
    int biased = (int)(bits >> 52);
    *m = bits & ((UINT64_C(1) << 52) - 1);
    if (biased == 0x7ff) {
        *m = UINT64_C(1) << 52;
        *e = 972;
    } else if (biased == 0) {
        *e = -1074;
    } else {
        *m |= UINT64_C(1) << 52;
        *e = biased - 1075;
    }
}

/* Compare the decimal with the midpoint of the adjacent positive doubles a < b (as bits). */
static int compare_midpoint(const read_decimal_t *d, uint64_t a, uint64_t b)
{
    uint64_t ma, mb;
    int ea, eb;
    split(a, &ma, &ea);
    split(b, &mb, &eb);
    int e = ea < eb ? ea : eb;
    uint64_t mid = (ma << (ea - e)) + (mb << (eb - e)); /* midpoint = mid x 2^(e - 1) */
    int pow2 = e - 1;
    dose_bignum_t lhs = d->digits, rhs;
    dose_bignum_set(&rhs, mid);
    /* digits x 5^exp10 x 2^exp10 against mid x 2^pow2: move the 5s to one side, then the 2s */
    if (d->exp10 >= 0)
        dose_bignum_mul_pow5(&lhs, d->exp10);
    else
        dose_bignum_mul_pow5(&rhs, -d->exp10);
    if (d->exp10 > pow2)
        dose_bignum_shift_left(&lhs, d->exp10 - pow2);
    else
        dose_bignum_shift_left(&rhs, pow2 - d->exp10);
    int c = dose_bignum_compare(&lhs, &rhs);
    return c == 0 && d->dropped_nonzero ? 1 : c;
}

/* The nearest double to the decimal, from an approximation within a few units in the last place. */
static double nearest(const read_decimal_t *d, double approx)
{
    uint64_t z = to_bits(approx);
    if (z >= UINT64_C(0x7ff0000000000000)) z = UINT64_C(0x7fefffffffffffff); /* may still round to inf */
    for (int iter = 0; iter < 64; iter++) {
        if (z >= UINT64_C(0x7ff0000000000000)) return from_bits(UINT64_C(0x7ff0000000000000));
        int c = compare_midpoint(d, z, z + 1);
        if (c > 0 || (c == 0 && (z & 1))) {
            z++;
            continue;
        }
        if (z == 0) break;
        c = compare_midpoint(d, z - 1, z);
        if (c < 0 || (c == 0 && (z & 1))) {
            z--;
            continue;
        }
        break;
    }
    return from_bits(z);
}

static const double exact_pow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                     1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* first19 x 10^e10 in doubles: within a few units in the last place where it is normal. */
static double approximate(uint64_t first19, int e10)
{
    double v = (double)first19;
    for (; e10 > 22 && v < 1e300; e10 -= 22) v *= 1e22;
    for (; e10 < -22 && v > 1e-300; e10 += 22) v /= 1e22;
    if (e10 > 22) return v * 1e300 * 1e300; /* far beyond the largest double: inf */
    if (e10 < -22) return 0.0;
    return e10 >= 0 ? v * exact_pow10[e10] : v / exact_pow10[-e10];
}

double dose_read_double(const char *text, char **end)
{
    const char *s = text;
    while (is_space((unsigned char)*s)) s++;
    int negative = *s == '-';
    if (*s == '-' || *s == '+') s++;
    size_t w;
    if ((w = word_at(s, "infinity")) != 0 || (w = word_at(s, "inf")) != 0 || (w = word_at(s, "nan")) != 0) {
        double v = s[0] == 'n' || s[0] == 'N' ? from_bits(UINT64_C(0x7ff8000000000000)) : from_bits(UINT64_C(0x7ff0000000000000));
        if (end) *end = (char *)(uintptr_t)(s + w);
        return negative ? -v : v;
    }
    read_decimal_t d;
    dose_bignum_set(&d.digits, 0);
    d.first19 = 0;
    d.count = 0;
    d.exp10 = 0;
    d.dropped_nonzero = 0;
    int seen_digit = 0, first19_count = 0, after_point = 0;
    for (;; s++) {
        int c = (unsigned char)*s;
        if (c == '.' && !after_point) {
            after_point = 1;
            continue;
        }
        if (c < '0' || c > '9') break;
        seen_digit = 1;
        if (c == '0' && d.count == 0) { /* a leading zero: only moves the point */
            if (after_point) d.exp10--;
            continue;
        }
        d.count++;
        if (d.count <= DOSE_NUMBER_EXACT_DIGITS) {
            dose_bignum_mul_small(&d.digits, 10);
            dose_bignum_add_small(&d.digits, (uint32_t)(c - '0'));
            if (after_point) d.exp10--;
        } else {
            d.dropped_nonzero |= c != '0';
            if (!after_point) d.exp10++;
        }
        if (first19_count < 19) {
            d.first19 = d.first19 * 10 + (uint64_t)(c - '0');
            first19_count++;
        }
    }
    if (!seen_digit) {
        if (end) *end = (char *)(uintptr_t)text;
        return 0.0;
    }
    if (lower((unsigned char)*s) == 'e') {
        const char *e = s + 1;
        int exp_negative = *e == '-';
        if (*e == '-' || *e == '+') e++;
        if (*e >= '0' && *e <= '9') {
            long x = 0;
            for (; *e >= '0' && *e <= '9'; e++)
                if (x < 100000) x = x * 10 + (*e - '0');
            d.exp10 += (int)(exp_negative ? -x : x);
            s = e;
        }
    }
    if (end) *end = (char *)(uintptr_t)s;
    double v;
    int kept = d.count < DOSE_NUMBER_EXACT_DIGITS ? d.count : DOSE_NUMBER_EXACT_DIGITS;
    int magnitude = kept + d.exp10; /* the value is below 10^magnitude, at least 10^(magnitude - 1) */
    if (d.count == 0 || magnitude < -324)
        v = 0.0;
    else if (magnitude > 310)
        v = from_bits(UINT64_C(0x7ff0000000000000));
    else {
        /* first19 x 10^(exponent of its last digit) */
        int e19 = d.exp10 + kept - first19_count;
        v = nearest(&d, approximate(d.first19, e19));
    }
    return negative ? -v : v;
}
