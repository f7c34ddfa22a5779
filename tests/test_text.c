/* The library's own formatter and number reader (src/text/, used under DOSE_NO_MALLOC) against
 * the C library's snprintf and strtod: byte for byte, and bit for bit. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "text/format.h"
#include "text/number.h"

/* The formats are tables of what is compared; truncation is what one test is about. */
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wformat-truncation"
#endif

/* A reproducible stream of 64-bit patterns (xorshift64*). */
static uint64_t next_random(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * UINT64_C(2685821657736338717);
}

static double double_of_bits(uint64_t bits)
{
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

static const double table[] = {0.0, -0.0, 1.0, -1.0, 0.5, 1.5, 2.5, 0.125, 0.1, 0.2, 0.3, 1.0 / 3.0,
                               2.0 / 3.0, 9.5, 99.5, 999999.5, 9999995.0, 0.00001, 0.0001, 0.000123456789,
                               123456.0, 1234567.0, 1e15, 1e16, 1e17, 1e21, 1e22, 1e23, 1e100, 1e300,
                               1e-300, 1e-5, 9.9999995e-5, 5e-324, 2.2250738585072014e-308, DBL_MAX,
                               DBL_MIN, DBL_EPSILON, 3.14159265358979, 6.02214076e23, 101325.0, 6e6,
                               97450.2, 0.045, 1e-6, 1e-8, 5.45e-5, 1.2345e-7, 0.15, 0.25, 0.35,
                               4503599627370496.5, 9007199254740993.0, 123.456, 1e-310, 7.0e-45};

static const char *const double_formats[] = {"%g", "%.9g", "%.12g", "%.17g", "%.1g", "%.0g", "%e", "%.3e",
                                             "%.0e", "%.0f", "%f", "%.3f", "%.17e", "%.40g", "%G", "%E"};

static void expect_same_double(const char *fmt, double v)
{
    char mine[512], libc[512];
    int n_mine = dose_format(mine, sizeof mine, fmt, v);
    int n_libc = snprintf(libc, sizeof libc, fmt, v);
    if (n_mine != n_libc || strcmp(mine, libc) != 0)
        fail_msg("%s of %a: formatter '%s' (%d), snprintf '%s' (%d)", fmt, v, mine, n_mine, libc, n_libc);
}

static void test_doubles_as_printf(void **state)
{
    (void)state;
    for (size_t f = 0; f < sizeof double_formats / sizeof *double_formats; f++) {
        for (size_t i = 0; i < sizeof table / sizeof *table; i++) {
            if (strchr(double_formats[f], 'f') && fabs(table[i]) > 1e30) continue; /* 300 digits */
            expect_same_double(double_formats[f], table[i]);
            expect_same_double(double_formats[f], -table[i]);
        }
    }
    expect_same_double("%f", DBL_MAX); /* 309 integer digits */
    expect_same_double("%g", HUGE_VAL);
    expect_same_double("%g", -HUGE_VAL);
    expect_same_double("%E", HUGE_VAL);
    expect_same_double("%g", (double)NAN);
}

/* Doubles of every exponent, and decimal ties (x.5 at the rounding digit), at random. */
static void test_random_doubles_as_printf(void **state)
{
    (void)state;
    uint64_t s = 0x9e3779b97f4a7c15u;
    for (int i = 0; i < 20000; i++) {
        double v = double_of_bits(next_random(&s));
        if (!isfinite(v)) continue;
        expect_same_double("%g", v);
        expect_same_double("%.17g", v);
        expect_same_double("%.9e", v);
    }
    for (int i = 0; i < 5000; i++) {
        double v = (double)(next_random(&s) % 2000000) / 8.0; /* exact ties in %.0f, %g */
        expect_same_double("%.0f", v);
        expect_same_double("%.1f", v);
        expect_same_double("%g", v);
        expect_same_double("%.2g", v * 1e-3);
    }
}

static void test_integers_strings_and_flags_as_printf(void **state)
{
    (void)state;
    char mine[128], libc[128];
#define SAME(...)                                                                                   \
    do {                                                                                            \
        int n1 = dose_format(mine, sizeof mine, __VA_ARGS__);                                       \
        int n2 = snprintf(libc, sizeof libc, __VA_ARGS__);                                          \
        if (n1 != n2 || strcmp(mine, libc) != 0) fail_msg("'%s' against '%s'", mine, libc);        \
    } while (0)
    SAME("%d %d %d %d", 0, -1, 2147483647, -2147483647 - 1);
    SAME("%i|%5d|%-5d|%05d|%+d|% d", 42, 42, 42, -42, 7, 7);
    SAME("%u %u", 0u, 4294967295u);
    SAME("%ld %ld %lu", 1234567890123L, -9223372036854775807L - 1, 18446744073709551615UL);
    SAME("%zu %zu", (size_t)0, (size_t)-1);
    SAME("[%c%c] %%", 'a', '=');
    SAME("%s = '%s': unknown label; expected %s, %s", "cam.law", "bogus", "harmonic", "cycloidal");
    SAME("%.3s|%8s|%-8s|", "abcdef", "ab", "ab");
    SAME("%s", "");
    SAME("%10.3g|%-10.3g|%010.3f|%+g|% g", 3.14159, 3.14159, -3.14159, 2.0, 2.0);
    SAME("solver.max_steps = %.0f reached at t = %.9g s", 500.0, 0.802345678901);
#undef SAME
}

static void test_truncation_as_snprintf(void **state)
{
    (void)state;
    char mine[8], libc[8];
    for (size_t size = 0; size <= sizeof mine; size++) {
        memset(mine, 'x', sizeof mine);
        memset(libc, 'x', sizeof libc);
        int n1 = dose_format(mine, size, "%s = %g!", "abc", 1.25);
        int n2 = snprintf(libc, size, "%s = %g!", "abc", 1.25);
        assert_int_equal(n1, n2);
        assert_memory_equal(mine, libc, sizeof mine);
    }
}

static void expect_same_number(const char *text)
{
    char *end_mine, *end_libc;
    double mine = dose_read_double(text, &end_mine);
    double libc = strtod(text, &end_libc);
    if (end_mine != end_libc) fail_msg("'%s': reader stops at %td, strtod at %td", text, end_mine - text, end_libc - text);
    if (isnan(libc) ? !isnan(mine) : memcmp(&mine, &libc, sizeof mine) != 0)
        fail_msg("'%s': reader %a, strtod %a", text, mine, libc);
}

static void test_numbers_as_strtod(void **state)
{
    (void)state;
    static const char *const texts[] = {
        "0", "-0", "+0.0", "1", "-1", "0.5", ".5", "5.", "1e3", "1E-3", "1e+3", "  \t42", "1.5e", "1.5e+",
        "3.14159265358979323846264338327950288", "0.1", "0.3", "2.2250738585072011e-308",
        "2.2250738585072012e-308", "4.9406564584124654e-324", "2.4703282292062327e-324",
        "2.4703282292062328e-324", "1e-400", "1.7976931348623157e308", "1.7976931348623158e308",
        "1.7976931348623159e308", "1e309", "9007199254740993", "9007199254740992.5",
        "123456789012345678901234567890", "0.000000000000000000000000000000001234", "1e-5", "6e6",
        "101325", "1.0000000000000002", "0.99999999999999994", "7.038531e-26", "inf", "-Infinity",
        "NaN", "nan", "infinit", "abc", "", "-", ".", "e5", "12abc", "1.2.3", "00012.500e-0003", "1e99999",
        "1e-99999", "0e99999", "8.98846567431158e307", "4.35679886e-9",
    };
    for (size_t i = 0; i < sizeof texts / sizeof *texts; i++) expect_same_number(texts[i]);
}

/* Random doubles printed with 17, 15, 9 and 5 digits read back, and random decimal strings. */
static void test_random_numbers_as_strtod(void **state)
{
    (void)state;
    uint64_t s = 0x2545f4914f6cdd1du;
    char text[96];
    static const char *const formats[] = {"%.17g", "%.16e", "%.15g", "%.9g", "%.5g", "%.25e"};
    for (int i = 0; i < 20000; i++) {
        double v = double_of_bits(next_random(&s));
        if (!isfinite(v)) continue;
        snprintf(text, sizeof text, formats[i % 6], v);
        expect_same_number(text);
    }
    for (int i = 0; i < 20000; i++) {
        uint64_t r = next_random(&s);
        int ndigits = 1 + (int)(r % 45), point = (int)((r >> 8) % 50), exponent = (int)((r >> 16) % 700) - 350;
        int n = 0;
        for (int k = 0; k < ndigits; k++) {
            if (k == point) text[n++] = '.';
            text[n++] = (char)('0' + next_random(&s) % 10);
        }
        snprintf(text + n, sizeof text - (size_t)n, "e%d", exponent);
        expect_same_number(text);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_doubles_as_printf),
        cmocka_unit_test(test_random_doubles_as_printf),
        cmocka_unit_test(test_integers_strings_and_flags_as_printf),
        cmocka_unit_test(test_truncation_as_snprintf),
        cmocka_unit_test(test_numbers_as_strtod),
        cmocka_unit_test(test_random_numbers_as_strtod),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
