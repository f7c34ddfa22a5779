/* The hydraulic drive's relief valve (docs/model.md section 4, "Relief valve"): the failed limit
 * switch it protects against, its steady state against the pump's delivery and the motor's torque
 * balance, the cycle flag, and a design without one. */
#include <math.h>
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

/* The default gear pump's coefficients per radian (docs/model.md section 2), rebuilt here:
 * g1 = b m^2 (z + 1), g2 = b m^2 z eta. */
#define G1 (0.010 * 0.0015 * 0.0015 * 11.0)
#define G2 (0.010 * 0.0015 * 0.0015 * 10.0 * 0.9)
#define P_INLET 1e5

typedef struct extremes {
    double p_pow_max, omega_min, omega_max, q_relief_max;
    double relief_above_q; /* largest p_pow - p_relief - (q_relief / G)^2 seen while open */
    double p_relief, g_relief;
} extremes_t;

static int track(const dose_sample_t *s, void *user)
{
    extremes_t *e = user;
    if (s->p_pow > e->p_pow_max) e->p_pow_max = s->p_pow;
    if (s->omega < e->omega_min) e->omega_min = s->omega;
    if (s->omega > e->omega_max) e->omega_max = s->omega;
    if (s->q_relief > e->q_relief_max) e->q_relief_max = s->q_relief;
    if (s->q_relief > 0.0) {
        double w = s->q_relief / e->g_relief;
        double off = fabs(s->p_pow - e->p_relief - w * w);
        if (off > e->relief_above_q) e->relief_above_q = off;
    }
    return 0;
}

static void extremes_reset(extremes_t *e, const dose_model_t *m)
{
    memset(e, 0, sizeof *e);
    e->p_pow_max = -HUGE_VAL, e->omega_min = HUGE_VAL, e->omega_max = -HUGE_VAL;
    e->p_relief = get_or_fail(m, "power.relief_pressure");
    e->g_relief = get_or_fail(m, "power.relief_conductance");
}

/* The plunger on the top stop with the motor on: the limit switch failed to switch it off. */
static dose_model_t *failed_limit_switch(double relief_pressure, int method)
{
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_non_null(m);
    set_or_fail(m, "power.relief_pressure", relief_pressure);
    set_or_fail(m, "solver.method", method);
    /* 3 s in one dose_step: DOPRI5's stability-held steps need more than the per-tick default */
    set_or_fail(m, "solver.max_steps_per_tick", 1e7);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    s.x = get_or_fail(m, "plunger.stroke"), s.mode = DOSE_MODE_AT_TOP;
    assert_int_equal(dose_set_state(m, &s), DOSE_OK);
    return m;
}

/* Without the valve the pump drives the closed chamber to over 40 MPa and the pressure turns the
 * pump backwards beyond -150 rad/s (the fault of the issue); with it the pressure stays within
 * what the valve passes at the pump's largest delivery, p_relief + (g2 omega_max / G)^2, and the
 * backward swing is far smaller. With the defaults the motor's breakdown torque (5.7 N m) is
 * below the pump's torque at the relief pressure (g1 (25 MPa - p0) = 6.2 N m): the motor cannot
 * hold it, the shaft still slows and swings back, but by less than the closed circuit's. */
static void test_failed_limit_switch_is_held_at_the_relief_pressure(void **state)
{
    (void)state;
    static const int methods[] = {DOSE_METHOD_RODAS5P, DOSE_METHOD_DOPRI5};
    for (size_t k = 0; k < sizeof methods / sizeof methods[0]; k++) {
        extremes_t none, relief;
        dose_model_t *m = failed_limit_switch(0.0, methods[k]);
        extremes_reset(&none, m);
        assert_int_equal(dose_set_observer(m, track, &none, 1e-4), DOSE_OK);
        assert_int_equal(dose_step(m, 3.0, 1.0), DOSE_OK);
        assert_true(none.p_pow_max > 40e6);
        assert_true(none.omega_min < -150.0);
        assert_true(none.q_relief_max == 0.0);
        dose_model_free(m);

        m = failed_limit_switch(25e6, methods[k]);
        extremes_reset(&relief, m);
        assert_int_equal(dose_set_observer(m, track, &relief, 1e-4), DOSE_OK);
        assert_int_equal(dose_step(m, 3.0, 1.0), DOSE_OK);
        double w = G2 * relief.omega_max / relief.g_relief;
        assert_true(relief.q_relief_max > 0.0);
        assert_true(relief.p_pow_max > 25e6);
        assert_true(relief.p_pow_max <= 25e6 + w * w * 1.001);
        assert_true(relief.omega_min > -100.0);
        assert_true(relief.relief_above_q < 1.0); /* the sample's flow is the law's at its pressure */
        assert_true(G1 * (25e6 - P_INLET) > get_or_fail(m, "motor.breakdown_torque"));
        dose_model_free(m);
    }
}

/* With a relief pressure the motor can hold (10 MPa: g1 (p - p0) = 2.45 N m), the state settles:
 * the relief valve passes exactly what the pump delivers, g2 omega (nothing else leaves the
 * chamber with the plunger on its stop and the unloading path shut), the pressure stands
 * (g2 omega / G)^2 above p_relief, and the motor's Kloss torque at omega balances the pump's
 * torque and the shaft's friction - each rebuilt here from the parameters. */
static void test_open_relief_valve_passes_the_pump_delivery(void **state)
{
    (void)state;
    static const int methods[] = {DOSE_METHOD_RODAS5P, DOSE_METHOD_DOPRI5};
    for (size_t k = 0; k < sizeof methods / sizeof methods[0]; k++) {
        const double p_relief = 10e6, g_relief = 2e-7;
        dose_model_t *m = failed_limit_switch(p_relief, methods[k]);
        /* at rtol 1e-9 p_pow is resolved to 6 mPa, 3e-7 of the 21 kPa rise over p_relief */
        set_or_fail(m, "solver.rtol", 1e-9);
        assert_int_equal(dose_step(m, 2.0, 1.0), DOSE_OK);
        dose_sample_t s;
        memset(&s, 0, sizeof s);
        s.size = sizeof s;
        assert_int_equal(dose_get_sample(m, &s), DOSE_OK);
        double delivery = G2 * s.omega;
        assert_close(s.q_relief, delivery, 1e-5);
        assert_close(s.p_pow - p_relief, (delivery / g_relief) * (delivery / g_relief), 2e-5);
        /* Kloss: M = 2 M_k s s_k / (s^2 + s_k^2), s = (w0 - w) / w0 */
        double slip = (157.08 - s.omega) / 157.08;
        double motor = 2.0 * 5.7 * slip * 0.36 / (slip * slip + 0.36 * 0.36);
        assert_close(motor, G1 * (s.p_pow - P_INLET) + 1e-4 * s.omega, 1e-6);
        assert_true(s.q_unload == 0.0 && s.v == 0.0);
        dose_model_free(m);
    }
}

/* The flag: a cycle in which the valve opens (a relief pressure just below the default cycle's
 * peak power-chamber pressure of 1.9 MPa: the stroke slows but completes; at 1.8 MPa the valve
 * caps the plunger's force below what the delivery needs and the cycle stalls) carries DOSE_FLAG_RELIEF and its peak is bounded by the
 * valve; the default cycle, which never reaches 25 MPa, does not, and a cycle that starts with
 * the valve open (no opening event) is flagged too. */
static void test_a_cycle_with_the_valve_open_is_flagged(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_non_null(m);
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    assert_int_equal(c.flags & DOSE_FLAG_RELIEF, 0);
    double v_default = c.v_delivered;
    dose_model_free(m);

    m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    set_or_fail(m, "power.relief_pressure", 1.85e6);
    c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    assert_int_not_equal(c.flags & DOSE_FLAG_RELIEF, 0);
    double w = G2 * c.omega_max / 2e-7;
    assert_true(c.p_pow_max > 1.85e6 && c.p_pow_max <= 1.85e6 + w * w * 1.001);
    assert_true(c.forward_duration > 0.0);
    assert_close(c.v_delivered, v_default, 0.01); /* the stroke still completes, */
    assert_true(c.forward_duration > 0.802 * 1.02);  /* later than the default's 0.80 s */
    dose_model_free(m);

    m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    s.p_pow = 26e6;
    assert_int_equal(dose_set_state(m, &s), DOSE_OK);
    c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    assert_int_not_equal(c.flags & DOSE_FLAG_RELIEF, 0);
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK); /* the next one, from a normal state */
    assert_int_equal(c.flags & DOSE_FLAG_RELIEF, 0);
    dose_model_free(m);
}

/* The parameters: defaults and bounds as documented, the rule against a valve open at rest. */
static void test_relief_parameters(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_close(get_or_fail(m, "power.relief_pressure"), 25e6, 0);
    assert_close(get_or_fail(m, "power.relief_conductance"), 2e-7, 0);
    assert_int_equal(dose_set(m, "power.relief_pressure", -1.0), DOSE_ERANGE);
    assert_int_equal(dose_set(m, "power.relief_conductance", -1e-7), DOSE_ERANGE);
    set_or_fail(m, "power.relief_pressure", 0.5e5); /* below pump.inlet_pressure: open at rest */
    assert_int_equal(dose_validate(m), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(m), "power.relief_pressure"));
    assert_non_null(strstr(dose_last_error(m), "pump.inlet_pressure"));
    set_or_fail(m, "power.relief_pressure", 0.0); /* no valve */
    assert_int_equal(dose_validate(m), DOSE_OK);
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_failed_limit_switch_is_held_at_the_relief_pressure),
        cmocka_unit_test(test_open_relief_valve_passes_the_pump_delivery),
        cmocka_unit_test(test_a_cycle_with_the_valve_open_is_flagged),
        cmocka_unit_test(test_relief_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
