#include "test_util.h"

#include <stdio.h>

void assert_close_at(double actual, double expected, double rel_tol, double floor_value,
                     const char *what, const char *file, int line)
{
    double scale = fmax(fabs(expected), floor_value);
    if (!(fabs(actual - expected) <= rel_tol * scale)) {
        print_error("%s = %.17g, expected %.17g (relative tolerance %g, off by %.3g)\n", what, actual,
                    expected, rel_tol, fabs(actual - expected) / scale);
        _fail(file, line);
    }
}
