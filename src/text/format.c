/* The library's own snprintf (format.h): integers, strings and doubles from their exact
 * decimal value, without the printf family or an allocator. */
#include <stdint.h>
#include <string.h>

#include "text/bignum.h"
#include "text/format.h"

/* Where the text goes: at most size - 1 bytes kept, every byte counted. */
typedef struct {
    char *buf;
    size_t size, len;
} sink_t;

static void put(sink_t *s, char c)
{
    if (s->len + 1 < s->size) s->buf[s->len] = c;
    s->len++;
}

static void put_n(sink_t *s, char c, int n)
{
    for (; n > 0; n--) put(s, c);
}

typedef struct {
    int left, plus, space, zero;
    int width, precision; /* precision -1: none given */
} spec_t;

/* A converted field: sign or prefix, then body, padded to the width. */
static void put_field(sink_t *s, const spec_t *sp, const char *sign, const char *body, size_t body_len, int zero_ok)
{
    int len = (int)(strlen(sign) + body_len);
    int pad = sp->width > len ? sp->width - len : 0;
    if (!sp->left && !(sp->zero && zero_ok)) put_n(s, ' ', pad);
    for (; *sign; sign++) put(s, *sign);
    if (!sp->left && sp->zero && zero_ok) put_n(s, '0', pad);
    for (size_t i = 0; i < body_len; i++) put(s, body[i]);
    if (sp->left) put_n(s, ' ', pad);
}

static void put_unsigned(sink_t *s, const spec_t *sp, const char *sign, uintmax_t v)
{
    char digits[24];
    int n = sizeof digits;
    do {
        digits[--n] = (char)('0' + v % 10);
        v /= 10;
    } while (v != 0);
    put_field(s, sp, sign, digits + n, sizeof digits - (size_t)n, 1);
}

static void put_signed(sink_t *s, const spec_t *sp, intmax_t v)
{
    uintmax_t magnitude = v < 0 ? (uintmax_t)0 - (uintmax_t)v : (uintmax_t)v;
    put_unsigned(s, sp, v < 0 ? "-" : sp->plus ? "+" : sp->space ? " " : "", magnitude);
}

/* ---- doubles -------------------------------------------------------------------------------- */

/* The exact decimal digits of a positive finite double, in chunks of 9 (least significant
 * first): value = 0.d1 d2 ... dD x 10^(D + shift). */
typedef struct {
    uint32_t chunk[DOSE_BIGNUM_WORDS];
    int chunks, top_digits, ndigits, shift;
} decimal_t;

static void exact_decimal(double v, decimal_t *d)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int biased = (int)(bits >> 52 & 0x7ff);
    uint64_t mant = bits & ((UINT64_C(1) << 52) - 1);
    int e2 = biased == 0 ? -1074 : biased - 1075;
    if (biased != 0) mant |= UINT64_C(1) << 52;
    dose_bignum_t b;
    dose_bignum_set(&b, mant);
    if (e2 >= 0) {
        dose_bignum_shift_left(&b, e2);
        d->shift = 0;
    } else {
        dose_bignum_mul_pow5(&b, -e2); /* mant / 2^k = mant 5^k / 10^k */
        d->shift = e2;
    }
    d->chunks = 0;
    while (b.n > 0 && d->chunks < DOSE_BIGNUM_WORDS) d->chunk[d->chunks++] = dose_bignum_div_small(&b, 1000000000u);
    uint32_t top = d->chunk[d->chunks - 1];
    d->top_digits = 0;
    for (; top != 0; top /= 10) d->top_digits++;
    d->ndigits = d->top_digits + 9 * (d->chunks - 1);
}

/* Digit i (0: the most significant) of the exact value; 0 past its end. */
static int digit_at(const decimal_t *d, int i)
{
    if (i < 0 || i >= d->ndigits) return 0;
    int from_end = d->ndigits - 1 - i; /* position counted from the least significant digit */
    uint32_t c = d->chunk[from_end / 9];
    for (int k = from_end % 9; k > 0; k--) c /= 10;
    return (int)(c % 10);
}

/* The exact value rounded half to even to its first n digits (n may be 0 or negative: the
 * rounding is then at a position above the first digit). exp10: the decimal exponent of the
 * first digit, d1.d2... x 10^exp10, after a carry that adds a digit. */
typedef struct {
    const decimal_t *d;
    int n, exp10;
    int up, last_kept_not9, carried_out; /* carried_out: all kept digits were 9 (or none) */
} rounded_t;

static void round_digits(const decimal_t *d, int n, int exp10, rounded_t *r)
{
    r->d = d;
    r->n = n;
    r->exp10 = exp10;
    int next = digit_at(d, n);
    int rest = 0;
    for (int i = n + 1; i < d->ndigits && !rest; i++) rest = digit_at(d, i) != 0;
    if (n < 0) {
        next = 0; /* a rounding above the first digit rounds everything away */
        rest = d->ndigits > 0;
    }
    int last = n >= 1 ? digit_at(d, n - 1) : 0;
    r->up = next > 5 || (next == 5 && (rest || (last & 1)));
    r->last_kept_not9 = -1;
    for (int i = n - 1; i >= 0; i--)
        if (digit_at(d, i) != 9) {
            r->last_kept_not9 = i;
            break;
        }
    r->carried_out = r->up && r->last_kept_not9 < 0;
    if (r->carried_out) r->exp10++;
}

/* Digit j of the rounded value (0: its first digit; past the kept digits 0). */
static int rounded_at(const rounded_t *r, int j)
{
    if (r->carried_out) return j == 0 ? 1 : 0;
    if (j >= r->n) return 0;
    if (!r->up || j < r->last_kept_not9) return digit_at(r->d, j);
    return j == r->last_kept_not9 ? digit_at(r->d, j) + 1 : 0;
}

/* The body of a double: at most 40 digits of precision plus 330 of a %f's integer part. */
#define BODY_SIZE 400

typedef struct {
    char text[BODY_SIZE];
    size_t len;
} body_t;

static void body_put(body_t *b, char c)
{
    if (b->len < BODY_SIZE) b->text[b->len++] = c;
}

static void body_exponent(body_t *b, char e, int exp10)
{
    body_put(b, e);
    body_put(b, exp10 < 0 ? '-' : '+');
    int mag = exp10 < 0 ? -exp10 : exp10;
    char digits[4];
    int n = 0;
    do {
        digits[n++] = (char)('0' + mag % 10);
        mag /= 10;
    } while (mag != 0);
    if (n < 2) digits[n++] = '0';
    while (n > 0) body_put(b, digits[--n]);
}

/* %e with precision p of d (zero when d->ndigits is 0). */
static void body_e(body_t *b, const decimal_t *d, int p, char e)
{
    rounded_t r;
    int exp10 = d->ndigits == 0 ? 0 : d->ndigits + d->shift - 1;
    round_digits(d, p + 1, exp10, &r);
    body_put(b, (char)('0' + rounded_at(&r, 0)));
    if (p > 0) body_put(b, '.');
    for (int j = 1; j <= p; j++) body_put(b, (char)('0' + rounded_at(&r, j)));
    body_exponent(b, e, r.exp10);
}

/* %f with precision p. */
static void body_f(body_t *b, const decimal_t *d, int p)
{
    rounded_t r;
    int exp10 = d->ndigits == 0 ? 0 : d->ndigits + d->shift - 1;
    round_digits(d, exp10 + 1 + p, exp10, &r);
    /* the rounded value's digit at the decimal position k (k = 0 the units, -1 the tenths) */
    int first = r.carried_out ? r.exp10 : exp10; /* position of rounded_at(&r, 0) */
    if (d->ndigits == 0) first = 0;
    for (int k = first > 0 ? first : 0; k >= -p; k--) {
        int j = first - k;
        int dig = d->ndigits == 0 ? 0 : (j >= 0 ? rounded_at(&r, j) : 0);
        body_put(b, (char)('0' + dig));
        if (k == 0 && p > 0) body_put(b, '.');
    }
}

/* %g: %e or %f by the exponent after rounding to p significant digits, trailing zeros dropped. */
static void body_g(body_t *b, const decimal_t *d, int p, char e)
{
    if (p == 0) p = 1;
    rounded_t r;
    int exp10 = d->ndigits == 0 ? 0 : d->ndigits + d->shift - 1;
    round_digits(d, p, exp10, &r);
    int x = d->ndigits == 0 ? 0 : r.exp10;
    if (p > x && x >= -4)
        body_f(b, d, p - 1 - x);
    else
        body_e(b, d, p - 1, e);
    /* drop the fraction's trailing zeros (before any exponent) and a bare point */
    size_t mantissa_end = b->len;
    for (size_t i = 0; i < b->len; i++)
        if (b->text[i] == e) mantissa_end = i;
    int has_point = 0;
    for (size_t i = 0; i < mantissa_end; i++) has_point |= b->text[i] == '.';
    if (!has_point) return;
    size_t keep = mantissa_end;
    while (keep > 0 && b->text[keep - 1] == '0') keep--;
    if (keep > 0 && b->text[keep - 1] == '.') keep--;
    memmove(b->text + keep, b->text + mantissa_end, b->len - mantissa_end);
    b->len -= mantissa_end - keep;
}

static void put_double(sink_t *s, const spec_t *sp, double v, char conv)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int negative = (int)(bits >> 63);
    const char *sign = negative ? "-" : sp->plus ? "+" : sp->space ? " " : "";
    int upper = conv == 'E' || conv == 'F' || conv == 'G';
    if ((bits >> 52 & 0x7ff) == 0x7ff) {
        int nan = (bits & ((UINT64_C(1) << 52) - 1)) != 0;
        const char *word = nan ? (upper ? "NAN" : "nan") : (upper ? "INF" : "inf");
        put_field(s, sp, sign, word, 3, 0);
        return;
    }
    int p = sp->precision < 0 ? 6 : sp->precision;
    if (p > DOSE_FORMAT_MAX_PRECISION) p = DOSE_FORMAT_MAX_PRECISION;
    decimal_t d;
    if ((bits & ~(UINT64_C(1) << 63)) == 0) {
        d.ndigits = 0;
        d.shift = 0;
    } else {
        exact_decimal(negative ? -v : v, &d);
    }
    body_t b;
    b.len = 0;
    char e = upper ? 'E' : 'e';
    if (conv == 'e' || conv == 'E')
        body_e(&b, &d, p, e);
    else if (conv == 'f' || conv == 'F')
        body_f(&b, &d, p);
    else
        body_g(&b, &d, p, e);
    put_field(s, sp, sign, b.text, b.len, 1);
}

/* ---- the directives ------------------------------------------------------------------------- */

static const char *read_spec(const char *f, spec_t *sp)
{
    memset(sp, 0, sizeof *sp);
    sp->precision = -1;
    for (;; f++) {
        if (*f == '-') sp->left = 1;
        else if (*f == '+') sp->plus = 1;
        else if (*f == ' ') sp->space = 1;
        else if (*f == '0') sp->zero = 1;
        else break;
    }
    for (; *f >= '0' && *f <= '9'; f++) sp->width = sp->width * 10 + (*f - '0');
    if (*f == '.') {
        sp->precision = 0;
        for (f++; *f >= '0' && *f <= '9'; f++)
            if (sp->precision < 1000) sp->precision = sp->precision * 10 + (*f - '0');
    }
    return f;
}

int dose_vformat(char *buf, size_t size, const char *fmt, va_list ap)
{
    sink_t s = {buf, size, 0};
    for (const char *f = fmt; *f; f++) {
        if (*f != '%') {
            put(&s, *f);
            continue;
        }
        const char *start = f;
        spec_t sp;
        f = read_spec(f + 1, &sp);
        char length = 0;
        if (*f == 'l' || *f == 'z') length = *f++;
        switch (*f) {
        case 'd':
        case 'i':
            put_signed(&s, &sp, length == 'l' ? va_arg(ap, long) : length == 'z' ? (intmax_t)va_arg(ap, size_t) : va_arg(ap, int));
            break;
        case 'u':
            put_unsigned(&s, &sp, "",
                         length == 'l' ? va_arg(ap, unsigned long) : length == 'z' ? va_arg(ap, size_t) : va_arg(ap, unsigned));
            break;
        case 'c': {
            char c = (char)va_arg(ap, int);
            put_field(&s, &sp, "", &c, 1, 0);
            break;
        }
        case 's': {
            const char *str = va_arg(ap, const char *);
            if (str == NULL) str = "(null)";
            size_t n = 0;
            while (str[n] && (sp.precision < 0 || n < (size_t)sp.precision)) n++;
            put_field(&s, &sp, "", str, n, 0);
            break;
        }
        case 'e': case 'E': case 'f': case 'F': case 'g': case 'G':
            put_double(&s, &sp, va_arg(ap, double), *f);
            break;
        case '%':
            put(&s, '%');
            break;
        default: /* not a conversion of this formatter: the directive as it is */
            for (const char *c = start; c <= f && *c; c++) put(&s, *c);
            if (*f == '\0') f--;
            break;
        }
    }
    if (size > 0) buf[s.len < size ? s.len : size - 1] = '\0';
    return s.len > (size_t)INT32_MAX ? INT32_MAX : (int)s.len;
}

int dose_format(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = dose_vformat(buf, size, fmt, ap);
    va_end(ap);
    return n;
}
