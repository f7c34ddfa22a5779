/* The third drive (linear_actuator.c) through the public API only, in the test build that links
 * it (make check-drive): it is enumerated, has its parameter and defaults, and runs cycles
 * whose figures are checked against what the physics says exactly. */
#include <math.h>
#include <string.h>

#include "dose.h"
#include "test_util.h"

static int linear_drive(void)
{
    int drive = dose_drive_find("linear");
    assert_true(drive >= 2); /* after the built-in pair */
    return drive;
}

static void test_the_drive_is_enumerated(void **state)
{
    (void)state;
    int drive = linear_drive();
    assert_int_equal(dose_drive_count(), drive + 1);
    dose_drive_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    assert_int_equal(dose_drive_info(drive, &info), DOSE_OK);
    assert_string_equal(info.name, "linear");
    assert_true(strlen(info.description) > 0);
    assert_int_equal(info.reports & (DOSE_REPORTS_SHAFT | DOSE_REPORTS_CAM | DOSE_REPORTS_POWER_CHAMBER), 0);
    assert_int_equal(dose_drive_find("cam"), DOSE_DRIVE_CAM);
    assert_int_equal(dose_drive_find("hydraulic"), DOSE_DRIVE_HYDRAULIC);
}

static void test_its_parameters(void **state)
{
    (void)state;
    int drive = linear_drive(), index = dose_param_find("actuator.force");
    assert_true(index >= 0);
    dose_param_info_t p;
    memset(&p, 0, sizeof p);
    p.size = sizeof p;
    assert_int_equal(dose_param_info(index, &p), DOSE_OK);
    assert_int_equal(p.drives, 1 << drive); /* its own */
    double value;
    assert_int_equal(dose_param_default(index, drive, &value), DOSE_OK);
    assert_true(value == 2500.0);
    /* the shared ones it uses, not the motor's */
    int motor = dose_param_find("motor.sync_speed"), bore = dose_param_find("dispenser.bore");
    assert_int_equal(dose_param_info(motor, &p), DOSE_OK);
    assert_int_equal(p.drives & (1 << drive), 0);
    assert_int_equal(dose_param_info(bore, &p), DOSE_OK);
    assert_int_equal(p.drives, (1 << drive) | DOSE_USED_BY_CAM | DOSE_USED_BY_HYDRAULIC);
    /* a shared parameter's default is the drive's own where it gives one, else the table's */
    assert_int_equal(dose_param_default(dose_param_find("spring.rate"), drive, &value), DOSE_OK);
    assert_true(value == 1000.0);
    assert_int_equal(dose_param_default(dose_param_find("spring.rate"), DOSE_DRIVE_HYDRAULIC, &value), DOSE_OK);
    assert_true(value == 5000.0);
    assert_int_equal(dose_param_default(dose_param_find("plunger.mass"), drive, &value), DOSE_OK);
    assert_true(value == 1.5);
    assert_int_equal(dose_param_default(index, drive + 1, &value), DOSE_EINVAL);
}

/* One cycle of the drive with a method; the figures. */
static dose_cycle_t one_cycle(int method)
{
    dose_model_t *m = dose_model_new(linear_drive());
    assert_non_null(m);
    assert_int_equal(dose_set(m, "solver.method", method), DOSE_OK);
    dose_cycle_t c;
    memset(&c, 0, sizeof c);
    c.size = sizeof c;
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_int_equal(s.mode, DOSE_MODE_AT_BOTTOM); /* a cycle ends back at the bottom */
    assert_true(s.x == 0.0);
    /* the next cycle starts there and is the same */
    dose_cycle_t next;
    memset(&next, 0, sizeof next);
    next.size = sizeof next;
    assert_int_equal(dose_run_cycle(m, &next), DOSE_OK);
    assert_close(next.v_delivered, c.v_delivered, 1e-4);
    dose_model_free(m);
    return c;
}

static void test_a_cycle_by_the_physics(void **state)
{
    (void)state;
    const double force = 2500.0, stroke = 0.020, bore = 0.020;
    const double v_geo = 3.14159265358979323846 * bore * bore / 4.0 * stroke;
    const int methods[] = {DOSE_METHOD_DOPRI5, DOSE_METHOD_RODAS5P};
    dose_cycle_t c[2];
    for (int k = 0; k < 2; k++) {
        c[k] = one_cycle(methods[k]);
        assert_int_equal(c[k].flags & (DOSE_FLAG_STALLED | DOSE_FLAG_CAVITATION), 0);
        assert_close(c[k].v_geometric, v_geo, 1e-15);
        /* E = u F over the stroke while on: F L, a linear invariant of the equations (E' = F x') */
        assert_close(c[k].e_motor, force * stroke, 1e-9);
        /* The dispenser's liquid is compressed from the supply to the delivery pressure before
         * the delivery valve opens, at the full chamber volume V0 = dV + A2 L: about
         * K2 V0 dp less than the swept volume comes out. It expands again at the top, at the
         * dead volume only: about K2 dp A2 L more is drawn in than delivered. */
        const double dp = 6.0e6 - 1.5e5, v0 = 2e-6 + v_geo;
        const double k2 = (1.0 + bore * 2.2e9 / (0.005 * 2.0e11)) / 2.2e9; /* dispenser wall and liquid */
        const double deficit = v_geo - c[k].v_delivered, surplus = c[k].v_intake - c[k].v_delivered;
        assert_true(deficit > 0.9 * k2 * v0 * dp && deficit < 1.3 * k2 * v0 * dp);
        assert_true(surplus > 0.9 * k2 * dp * v_geo && surplus < 1.3 * k2 * dp * v_geo);
        assert_true(c[k].forward_duration > 0.0 && c[k].forward_duration < c[k].duration);
        assert_true(c[k].p_disp_max > 6.0e6);        /* above the delivery pressure to open */
        assert_true(c[k].pressure_angle_max == 0.0); /* no cam, no power chamber, no shaft */
        assert_true(c[k].p_pow_max == 0.0 && c[k].motor_torque_max == 0.0 && c[k].omega_max == 0.0);
    }
    /* two methods agree */
    assert_close(c[1].v_delivered, c[0].v_delivered, 1e-4);
    assert_close(c[1].duration, c[0].duration, 1e-4);
}

static void test_a_weak_actuator_is_refused(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(linear_drive());
    assert_int_equal(dose_set(m, "actuator.force", 1000.0), DOSE_OK);
    assert_int_equal(dose_run_cycle(m, NULL), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(m), "actuator.force = 1000"));
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_drive_is_enumerated),
        cmocka_unit_test(test_its_parameters),
        cmocka_unit_test(test_a_cycle_by_the_physics),
        cmocka_unit_test(test_a_weak_actuator_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
