/* Small helpers shared by the cmocka test programs. */
#ifndef DOSE_TEST_UTIL_H
#define DOSE_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

/* |actual - expected| <= tol * max(|expected|, floor), with both numbers in the failure message. */
#define assert_close(actual, expected, rel_tol)                                                    \
    assert_close_at((actual), (expected), (rel_tol), 1e-300, #actual, __FILE__, __LINE__)

void assert_close_at(double actual, double expected, double rel_tol, double floor_value,
                     const char *what, const char *file, int line);

#endif
