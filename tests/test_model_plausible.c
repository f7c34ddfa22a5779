/* A success carries a physical result (src/model/plausible.c, docs/model.md section 6, "Plausible
 * results"): the end-of-run rule on the state and the run's extremes, what it lets through (mildly
 * negative pressures, a back-driven shaft), and the parameter bounds that keep absurd designs out. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

#include "model/model_internal.h"
#include "model/plausible.h"

static double constant_torque(double omega_m, void *user)
{
    (void)omega_m;
    return *(const double *)user;
}

/* A motor hook giving 1e6 N m (a thousand breakdown torques' worth on the default pump) drives
 * p_pow past 1e12 Pa within half a second: the run fails, naming p_pow, instead of succeeding. */
static void test_absurd_motor_torque_fails_naming_the_pressure(void **state)
{
    (void)state;
    double torque = 1e6;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_set_motor(m, constant_torque, &torque), DOSE_OK);
    assert_int_equal(dose_step(m, 0.5, 1.0), DOSE_ERANGE);
    assert_non_null(strstr(dose_last_error(m), "implausible result"));
    assert_non_null(strstr(dose_last_error(m), "p_pow"));
    /* dose_reset gives a usable model again */
    assert_int_equal(dose_set_motor(m, NULL, NULL), DOSE_OK);
    assert_int_equal(dose_reset(m), DOSE_OK);
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    /* and dose_step(m, DBL_MAX) with the hook: never a success carrying a non-finite state */
    assert_int_equal(dose_set_motor(m, constant_torque, &torque), DOSE_OK);
    int rc = dose_step(m, DBL_MAX, 1.0);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    if (rc == DOSE_OK) assert_true(isfinite(s.phi) && isfinite(s.omega) && isfinite(s.p_pow));
    assert_int_not_equal(rc, DOSE_OK);
    dose_model_free(m);
}

/* The rule itself, on states set by hand: non-finite members are named; a mildly negative
 * pressure and a back-driven shaft pass; a pressure or a speed a thousand times the design's
 * scale does not. */
static void test_the_rule_on_states(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_validate(m), DOSE_OK);
    dose_reset(m);
    /* the scale: the largest pressure or liquid modulus of the design (dispenser.liquid_modulus) */
    assert_close(m->derived.pressure_scale, 2.2e9, 0);
    assert_int_equal(dose_check_result(m, NULL), DOSE_OK);
    plant_state_t good = m->plant;

    m->plant.p_disp = -5e4, m->plant.omega = -200.0;
    assert_int_equal(dose_check_result(m, NULL), DOSE_OK);
    m->plant = good;
    m->plant.phi = (double)INFINITY;
    assert_int_equal(dose_check_result(m, NULL), DOSE_ENONFINITE);
    assert_non_null(strstr(dose_last_error(m), "phi = inf"));
    m->plant = good;
    m->plant.v = (double)NAN;
    assert_int_equal(dose_check_result(m, NULL), DOSE_ENONFINITE);
    assert_non_null(strstr(dose_last_error(m), "v = nan"));
    m->plant = good;
    m->plant.p_disp = -2.3e12;
    assert_int_equal(dose_check_result(m, NULL), DOSE_ERANGE);
    assert_non_null(strstr(dose_last_error(m), "p_disp"));
    m->plant = good;
    m->plant.p_pow = 2.1e12; /* just inside 1e3 * 2.2e9 */
    assert_int_equal(dose_check_result(m, NULL), DOSE_OK);
    m->plant = good;
    m->plant.omega = -1.6e5; /* beyond 1e3 * 157.08 rad/s */
    assert_int_equal(dose_check_result(m, NULL), DOSE_ERANGE);
    assert_non_null(strstr(dose_last_error(m), "omega"));
    /* the run's extremes count, not only where it ended */
    m->plant = good;
    cycle_tracker_t c;
    memset(&c, 0, sizeof c);
    for (int k = 0; k < N_TRACKED; k++) c.hi[k] = c.lo[k] = 0.0;
    c.hi[TRACK_P_POW] = 1.1e27;
    assert_int_equal(dose_check_result(m, &c), DOSE_ERANGE);
    dose_model_free(m);
}

/* The scale follows the design: a higher delivery pressure raises it, a wall modulus does not. */
static void test_the_scale_follows_the_design(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    set_or_fail(m, "dispenser.wall_modulus", 1e12);
    assert_close(m->derived.pressure_scale, 2.2e9, 0);
    set_or_fail(m, "line.delivery_pressure", 5e9);
    assert_close(m->derived.pressure_scale, 5e9, 0);
    dose_model_free(m);
}

/* Values no physical design has are refused when set (the examples of the issue among them),
 * subnormal numbers for every parameter. */
static void test_bounds_refuse_unphysical_values(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    static const struct {
        const char *name;
        double value;
    } refused[] = {
        {"gear.ratio", 1e-20},           {"gear.ratio", 1e-310},          {"motor.critical_slip", 5e-324},
        {"dispenser.dead_volume", 1e-300}, {"motor.sync_speed", 1e9},     {"line.delivery_pressure", 1e12},
        {"spring.rate", 5e-324},         {"friction.static", 4e-320},     {"cam.rise", 1e-9},
        {"power.relief_pressure", 2e-310}, {"dispenser.liquid_modulus", 1.0},
    };
    for (size_t k = 0; k < sizeof refused / sizeof refused[0]; k++) {
        double before = get_or_fail(m, refused[k].name);
        assert_int_equal(dose_set(m, refused[k].name, refused[k].value), DOSE_ERANGE);
        assert_non_null(strstr(dose_last_error(m), refused[k].name));
        assert_close(get_or_fail(m, refused[k].name), before, 0);
    }
    assert_non_null(strstr((dose_set(m, "spring.rate", 5e-324), dose_last_error(m)), "subnormal"));
    /* the ends of the ranges are designs */
    set_or_fail(m, "gear.ratio", 1e-3);
    set_or_fail(m, "spring.rate", 0.0);
    set_or_fail(m, "gear.ratio", 1e5);
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_absurd_motor_torque_fails_naming_the_pressure),
        cmocka_unit_test(test_the_rule_on_states),
        cmocka_unit_test(test_the_scale_follows_the_design),
        cmocka_unit_test(test_bounds_refuse_unphysical_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
