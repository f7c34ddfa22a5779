#include "model_fixtures.h"

#include <math.h>
#include <string.h>

#include "test_util.h"

void set_or_fail(dose_model_t *m, const char *name, double value)
{
    if (dose_set(m, name, value) != DOSE_OK) fail_msg("dose_set(%s, %g): %s", name, value, dose_last_error(m));
}

double get_or_fail(const dose_model_t *m, const char *name)
{
    double value = (double)NAN;
    if (dose_get(m, name, &value) != DOSE_OK) fail_msg("dose_get(%s): %s", name, dose_last_error(m));
    return value;
}

dose_model_t *model_with(int drive, const char *const *names, const double *values)
{
    dose_model_t *m = dose_model_new(drive);
    assert_non_null(m);
    for (int i = 0; names != NULL && names[i] != NULL; i++) set_or_fail(m, names[i], values[i]);
    return m;
}

dose_cycle_t new_cycle(void)
{
    dose_cycle_t c;
    memset(&c, 0, sizeof c);
    c.size = sizeof c;
    return c;
}

dose_state_t new_state(void)
{
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    return s;
}

void run_cycles(dose_model_t *m, int n, dose_cycle_t *last)
{
    for (int i = 0; i < n; i++) {
        *last = new_cycle();
        int rc = dose_run_cycle(m, last);
        if (rc != DOSE_OK) fail_msg("cycle %d: %s (%s)", i + 1, dose_strerror(rc), dose_last_error(m));
    }
}

#define PI 3.14159265358979323846

double follower_load_force(const dose_model_t *m, double x, double p_disp)
{
    double bore = get_or_fail(m, "dispenser.bore"), rod = get_or_fail(m, "dispenser.rod");
    double a2 = PI * bore * bore / 4, a4 = PI * (bore * bore - rod * rod) / 4;
    double p8 = get_or_fail(m, "line.dispenser_overflow_pressure");
    return a2 * p_disp - a4 * p8 + get_or_fail(m, "spring.rate") * (get_or_fail(m, "spring.preload") + x);
}

double follower_friction_force(const dose_model_t *m, double v, double p_disp)
{
    double bore = get_or_fail(m, "dispenser.bore"), rod = get_or_fail(m, "dispenser.rod");
    double seal = get_or_fail(m, "dispenser.seal_friction") * get_or_fail(m, "dispenser.seal_height");
    double b6 = PI * seal * bore / 2, b8 = PI * seal * (bore + rod) / 2;
    double p8 = get_or_fail(m, "line.dispenser_overflow_pressure");
    return get_or_fail(m, "friction.static") + get_or_fail(m, "dispenser.viscous") * fabs(v) + b6 * fabs(p_disp) +
           b8 * fabs(p8);
}
