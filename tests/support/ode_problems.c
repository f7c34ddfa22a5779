#include "ode_problems.h"

#include <string.h>

#include "test_util.h"

dose_ode_stats_t stats_of(const dose_ode_t *ode)
{
    dose_ode_stats_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    assert_int_equal(dose_ode_get_stats(ode, &s), DOSE_OK);
    return s;
}

int ball(double t, const double *y, double *f, void *u)
{
    (void)t, (void)u;
    f[0] = y[1];
    f[1] = -GRAVITY;
    return 0;
}

int height(double t, const double *y, double *g, void *u)
{
    (void)t, (void)u;
    g[0] = y[0];
    return 0;
}

int oscillator(double t, const double *y, double *f, void *u)
{
    (void)t, (void)u;
    f[0] = y[1];
    f[1] = -y[0];
    return 0;
}

int first_component(double t, const double *y, double *g, void *u)
{
    (void)t, (void)u;
    g[0] = y[0];
    return 0;
}

int unit_speed(double t, const double *y, double *f, void *u)
{
    (void)t, (void)y, (void)u;
    f[0] = 1.0;
    return 0;
}
