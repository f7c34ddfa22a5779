#include "ode_problems.h"

#include <math.h>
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

void check_bouncing_ball(int method, int zero_height, double overshoot)
{
    const double e = 0.8, h0 = 1.0;
    const int falling = -1;
    dose_ode_t *ode = dose_ode_new(2, ball, NULL);
    double y[2] = {h0, 0.0}, t;
    int which[1];
    assert_non_null(ode);
    assert_int_equal(dose_ode_set_method(ode, method), DOSE_OK);
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-10, 1e-12), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, height, zero_height ? NULL : &falling), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    double t_exact = sqrt(2.0 * h0 / GRAVITY), v = GRAVITY * t_exact;
    for (int k = 1; k <= 10; k++) {
        assert_int_equal(dose_ode_advance(ode, 100.0, &t, y), DOSE_ROOT);
        assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
        assert_int_equal(which[0], -1);
        if (!(fabs(t - t_exact) < 1e-10))
            fail_msg("impact %d at %.15g, exact %.15g", k, t, t_exact);
        assert_true(y[0] <= 0.0 && y[0] > -overshoot); /* the crossing has happened */
        assert_true(fabs(y[1] + v) < 1e-9);
        if (zero_height)
            y[0] = 0.0;
        y[1] = -e * y[1];
        assert_int_equal(dose_ode_init(ode, t, y), DOSE_OK);
        v *= e;
        t_exact += 2.0 * v / GRAVITY;
    }
    assert_int_equal(stats_of(ode).nroots, 10);
    dose_ode_free(ode);
}
