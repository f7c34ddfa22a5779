/* Parameters by name: the table, validation of single values, rules across parameters. */
#include <math.h>
#include <string.h>

#include "test_util.h"

#include "dose.h"

static dose_param_info_t info_of(int i)
{
    dose_param_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    assert_int_equal(dose_param_info(i, &info), DOSE_OK);
    return info;
}

static void test_table_is_complete_and_documented(void **state)
{
    (void)state;
    static const char *const spec_names[] = {
        "motor.sync_speed", "motor.breakdown_torque", "motor.critical_slip", "motor.inertia",
        "gear.ratio", "gear.efficiency", "shaft.inertia", "shaft.viscous_friction", "plunger.stroke",
        "plunger.mass", "spring.rate", "spring.preload", "friction.static", "dispenser.bore",
        "dispenser.rod", "dispenser.dead_volume", "dispenser.wall_thickness", "dispenser.wall_modulus",
        "dispenser.liquid_modulus", "dispenser.seal_friction", "dispenser.seal_height",
        "dispenser.viscous", "power.bore", "power.rod", "power.dead_volume", "power.wall_thickness",
        "power.wall_modulus", "power.liquid_modulus", "power.seal_friction", "power.seal_height",
        "power.viscous", "pump.type", "pump.displacement", "pump.gear_width", "pump.gear_module",
        "pump.gear_teeth", "pump.efficiency", "pump.inlet_pressure", "pump.unload_conductance",
        "line.supply_pressure", "line.delivery_pressure", "line.power_overflow_pressure",
        "line.dispenser_overflow_pressure", "valve.supply_conductance", "valve.delivery_conductance",
        "valve.transition_pressure", "liquid.vapor_pressure", "cam.law", "cam.rise", "cam.dwell_top",
        "cam.return", "cam.dwell_bottom", "cam.base_radius", "cam.eccentricity", "cam.friction",
        "cycle.t_max", "solver.method", "solver.rtol", "solver.max_steps"};
    for (size_t i = 0; i < sizeof spec_names / sizeof spec_names[0]; i++) {
        int index = dose_param_find(spec_names[i]);
        if (index < 0) fail_msg("parameter %s of the model specification is missing", spec_names[i]);
        dose_param_info_t info = info_of(index);
        assert_string_equal(info.name, spec_names[i]);
        assert_non_null(info.unit);
        assert_true(strlen(info.doc) > 10);
        assert_true(info.drives != 0);
    }
    int n = dose_param_count();
    assert_true(n >= (int)(sizeof spec_names / sizeof spec_names[0]));
    for (int i = 0; i < n; i++) {
        dose_param_info_t a = info_of(i);
        for (int j = 0; j < i; j++) assert_string_not_equal(a.name, info_of(j).name);
    }
    dose_param_info_t info = info_of(0);
    assert_int_equal(dose_param_info(n, &info), DOSE_EINVAL);
    assert_int_equal(dose_param_info(-1, &info), DOSE_EINVAL);
    assert_int_equal(dose_param_info(0, NULL), DOSE_EINVAL);
    assert_int_equal(dose_param_find("no.such"), DOSE_EUNKNOWN);
}

static void test_defaults_follow_the_spec(void **state)
{
    (void)state;
    dose_model_t *hyd = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_model_t *cam = dose_model_new(DOSE_DRIVE_CAM);
    assert_non_null(hyd);
    assert_non_null(cam);
    double v;
    assert_int_equal(dose_get(hyd, "gear.ratio", &v), DOSE_OK);
    assert_close(v, 1.0, 0);
    assert_int_equal(dose_get(cam, "gear.ratio", &v), DOSE_OK);
    assert_close(v, 15.0, 0);
    assert_int_equal(dose_get(cam, "shaft.inertia", &v), DOSE_OK);
    assert_close(v, 0.02, 0);
    assert_int_equal(dose_get(hyd, "pump.type", &v), DOSE_OK);
    assert_close(v, 1.0, 0);
    assert_int_equal(dose_get(hyd, "valve.delivery_conductance", &v), DOSE_OK);
    assert_close(v, 6e-8, 0);
    assert_int_equal(dose_get(cam, "cam.rise", &v), DOSE_OK);
    assert_close(v, 3.14159265358979323846, 1e-15);
    assert_int_equal(dose_get(hyd, "cycle.t_max", &v), DOSE_OK);
    assert_close(v, 10.0, 0);
    assert_int_equal(dose_get(hyd, "solver.rtol", &v), DOSE_OK);
    assert_close(v, 1e-6, 0);
    /* the table's per-drive defaults are what a new model holds */
    for (int i = 0; i < dose_param_count(); i++) {
        dose_param_info_t info = info_of(i);
        assert_int_equal(dose_get(hyd, info.name, &v), DOSE_OK);
        assert_true(v == info.default_hydraulic);
        assert_int_equal(dose_get(cam, info.name, &v), DOSE_OK);
        assert_true(v == info.default_cam);
    }
    dose_model_free(hyd);
    dose_model_free(cam);
}

/* Each bad value is refused with a message naming the parameter, and nothing changes. */
static void expect_refused(dose_model_t *m, const char *name, double bad, int code)
{
    double before, after;
    assert_int_equal(dose_get(m, name, &before), DOSE_OK);
    int rc = dose_set(m, name, bad);
    if (rc != code) fail_msg("dose_set(%s, %g) returned %d, expected %d", name, bad, rc, code);
    if (strstr(dose_last_error(m), name) == NULL)
        fail_msg("message '%s' does not name %s", dose_last_error(m), name);
    assert_int_equal(dose_get(m, name, &after), DOSE_OK);
    assert_true(before == after);
}

static void test_every_parameter_refuses_bad_values(void **state)
{
    (void)state;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *m = dose_model_new(drive);
        for (int i = 0; i < dose_param_count(); i++) {
            dose_param_info_t info = info_of(i);
            int kind = info.flags & DOSE_PARAM_KIND_MASK;
            expect_refused(m, info.name, (double)NAN, DOSE_EINVAL);
            expect_refused(m, info.name, HUGE_VAL, DOSE_EINVAL);
            if (isfinite(info.min)) {
                if (info.flags & DOSE_PARAM_MIN_OPEN) expect_refused(m, info.name, info.min, DOSE_ERANGE);
                expect_refused(m, info.name, info.min - 1.0 - fabs(info.min), DOSE_ERANGE);
            }
            if (isfinite(info.max)) {
                if (info.flags & DOSE_PARAM_MAX_OPEN) expect_refused(m, info.name, info.max, DOSE_ERANGE);
                expect_refused(m, info.name, info.max + 1.0 + fabs(info.max), DOSE_ERANGE);
            }
            if (kind != DOSE_PARAM_REAL) expect_refused(m, info.name, info.min + 0.5, DOSE_ERANGE);
            /* a good value round-trips exactly */
            double good = kind == DOSE_PARAM_REAL && info.default_hydraulic != 0.0 &&
                                  info.default_hydraulic * 0.75 > info.min
                              ? info.default_hydraulic * 0.75
                              : info.min + (kind == DOSE_PARAM_REAL && (info.flags & DOSE_PARAM_MIN_OPEN) ? 1e-3 : 0.0);
            if (!isfinite(good)) good = 0.0;
            double back;
            if (dose_set(m, info.name, good) != DOSE_OK) fail_msg("%s = %g refused: %s", info.name, good, dose_last_error(m));
            assert_int_equal(dose_get(m, info.name, &back), DOSE_OK);
            assert_true(back == good);
            double def = drive == DOSE_DRIVE_CAM ? info.default_cam : info.default_hydraulic;
            assert_int_equal(dose_set(m, info.name, def), DOSE_OK);
        }
        expect_refused(m, "plunger.stroke", -0.02, DOSE_ERANGE);
        assert_int_equal(dose_set(m, "no.such", 1.0), DOSE_EUNKNOWN);
        assert_non_null(strstr(dose_last_error(m), "no.such"));
        assert_int_equal(dose_set(m, NULL, 1.0), DOSE_EINVAL);
        double v;
        assert_int_equal(dose_get(m, "no.such", &v), DOSE_EUNKNOWN);
        assert_int_equal(dose_get(m, "plunger.stroke", NULL), DOSE_EINVAL);
        dose_model_free(m);
    }
    assert_int_equal(dose_set(NULL, "plunger.stroke", 1.0), DOSE_EINVAL);
}

static void test_labels(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    double v;
    assert_int_equal(dose_set_string(m, "cam.law", "cycloidal"), DOSE_OK);
    assert_int_equal(dose_get(m, "cam.law", &v), DOSE_OK);
    assert_close(v, 2.0, 0);
    assert_int_equal(dose_set_string(m, "solver.method", "rk4"), DOSE_OK);
    assert_int_equal(dose_get(m, "solver.method", &v), DOSE_OK);
    assert_close(v, 1.0, 0);
    assert_int_equal(dose_set_string(m, "pump.type", "vane"), DOSE_OK);
    assert_int_equal(dose_get(m, "pump.type", &v), DOSE_OK);
    assert_close(v, 0.0, 0);
    assert_int_equal(dose_set_string(m, "plunger.stroke", "0.025"), DOSE_OK);
    assert_int_equal(dose_get(m, "plunger.stroke", &v), DOSE_OK);
    assert_close(v, 0.025, 0);
    assert_int_equal(dose_set_string(m, "cam.law", "poly9"), DOSE_EUNKNOWN);
    assert_non_null(strstr(dose_last_error(m), "cam.law"));
    assert_non_null(strstr(dose_last_error(m), "poly9"));
    assert_non_null(strstr(dose_last_error(m), "harmonic"));
    assert_int_equal(dose_get(m, "cam.law", &v), DOSE_OK);
    assert_close(v, 2.0, 0);
    assert_int_equal(dose_set_string(m, "plunger.stroke", "2cm"), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "plunger.stroke"));
    assert_int_equal(dose_set_string(m, "plunger.stroke", "-1"), DOSE_ERANGE);
    assert_int_equal(dose_get(m, "plunger.stroke", &v), DOSE_OK);
    assert_close(v, 0.025, 0);
    dose_model_free(m);
}

static void test_rules_across_parameters(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_validate(m), DOSE_OK);
    assert_string_equal(dose_last_error(m), "");
    /* set in any order: an intermediate inconsistent state is accepted by dose_set */
    assert_int_equal(dose_set(m, "dispenser.rod", 0.03), DOSE_OK);
    assert_int_equal(dose_validate(m), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(m), "dispenser.rod = 0.03: must be smaller than dispenser.bore (0.02)"));
    assert_int_equal(dose_set(m, "power.rod", 0.05), DOSE_OK);
    assert_int_equal(dose_validate(m), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(m), "dispenser.rod"));
    assert_non_null(strstr(dose_last_error(m), "power.rod = 0.05: must be smaller than power.bore (0.04)"));

    dose_state_t before = {sizeof before, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    dose_state_t after = before;
    assert_int_equal(dose_get_state(m, &before), DOSE_OK);
    dose_cycle_t cycle;
    memset(&cycle, 0, sizeof cycle);
    cycle.size = sizeof cycle;
    assert_int_equal(dose_run_cycle(m, &cycle), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(m), "power.rod"));
    assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_EINCONSISTENT);
    assert_int_equal(dose_get_state(m, &after), DOSE_OK);
    assert_memory_equal(&before, &after, sizeof before);

    assert_int_equal(dose_set(m, "dispenser.rod", 0.012), DOSE_OK);
    assert_int_equal(dose_set(m, "power.rod", 0.012), DOSE_OK);
    assert_int_equal(dose_validate(m), DOSE_OK);
    dose_model_free(m);

    dose_model_t *cam = dose_model_new(DOSE_DRIVE_CAM);
    assert_int_equal(dose_set(cam, "cam.rise", 2.0), DOSE_OK);
    assert_int_equal(dose_validate(cam), DOSE_EINCONSISTENT);
    const char *msg = dose_last_error(cam);
    assert_non_null(strstr(msg, "cam.rise"));
    assert_non_null(strstr(msg, "cam.dwell_top"));
    assert_non_null(strstr(msg, "cam.return"));
    assert_non_null(strstr(msg, "cam.dwell_bottom"));
    assert_non_null(strstr(msg, "2*pi"));
    assert_int_equal(dose_set(cam, "cam.dwell_top", 3.14159265358979323846 - 2.0), DOSE_OK);
    assert_int_equal(dose_validate(cam), DOSE_OK);
    assert_int_equal(dose_set(cam, "cam.eccentricity", 0.05), DOSE_OK);
    assert_int_equal(dose_validate(cam), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(cam), "cam.base_radius"));
    assert_int_equal(dose_set(cam, "cam.eccentricity", 0.0), DOSE_OK);
    assert_int_equal(dose_set_string(cam, "cam.law", "user"), DOSE_OK);
    assert_int_equal(dose_validate(cam), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(cam), "cam hook"));
    assert_int_equal(dose_set(cam, "motor.inertia", 0.0), DOSE_OK);
    assert_int_equal(dose_set(cam, "shaft.inertia", 0.0), DOSE_OK);
    assert_int_equal(dose_validate(cam), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(cam), "total inertia"));
    dose_model_free(cam);
}

static void test_creation_and_caller_memory(void **state)
{
    (void)state;
    assert_null(dose_model_new(2));
    assert_null(dose_model_new(-1));
    size_t size = dose_model_size();
    assert_true(size > 0);
    static double block[4096];
    assert_true(sizeof block >= size);
    assert_null(dose_model_init_in(block, size - 1, DOSE_DRIVE_CAM));
    assert_null(dose_model_init_in(NULL, size, DOSE_DRIVE_CAM));
    assert_null(dose_model_init_in((char *)block + 1, size, DOSE_DRIVE_CAM));
    dose_model_t *m = dose_model_init_in(block, size, DOSE_DRIVE_CAM);
    assert_non_null(m);
    assert_int_equal(dose_model_drive(m), DOSE_DRIVE_CAM);
    assert_int_equal(dose_set(m, "cam.friction", 0.1), DOSE_OK);
    double v;
    assert_int_equal(dose_get(m, "cam.friction", &v), DOSE_OK);
    assert_close(v, 0.1, 0);
    dose_model_free(NULL);
    assert_string_equal(dose_last_error(NULL), "no model (NULL)");
}

/* Cam angles typed to a few digits are accepted within 1e-4 of the turn and scaled to close it:
 * a cycle then equals the one with the exact angles to the shares' precision, and a sum off by
 * more is refused. */
static void test_cam_angles_close_the_turn_within_a_tolerance(void **state)
{
    (void)state;
    dose_model_t *exact = dose_model_new(DOSE_DRIVE_CAM), *typed = dose_model_new(DOSE_DRIVE_CAM);
    assert_int_equal(dose_set(typed, "cam.rise", 3.14159), DOSE_OK);
    assert_int_equal(dose_set(typed, "cam.return", 3.14159), DOSE_OK);
    assert_int_equal(dose_validate(typed), DOSE_OK);
    dose_cycle_t a, b;
    memset(&a, 0, sizeof a), memset(&b, 0, sizeof b);
    a.size = b.size = sizeof a;
    assert_int_equal(dose_run_cycle(exact, &a), DOSE_OK);
    assert_int_equal(dose_run_cycle(typed, &b), DOSE_OK);
    /* the same shares of the turn (1/2 and 1/2): the same cycle to the integrator's tolerance */
    assert_true(fabs(b.duration / a.duration - 1.0) < 1e-5);
    assert_true(fabs(b.v_delivered / a.v_delivered - 1.0) < 1e-5);
    assert_true(fabs(b.forward_duration / a.forward_duration - 1.0) < 1e-5);
    /* unscaled, the rise would end 2.65e-6 rad early and the turn 5.3e-6 rad short; a share of
     * the rise that differs tells the scaling apart from the refusal */
    assert_int_equal(dose_set(typed, "cam.rise", 3.2), DOSE_OK);
    assert_int_equal(dose_set(typed, "cam.return", 3.0), DOSE_OK);
    assert_int_equal(dose_validate(typed), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(typed), "must be 2*pi to within"));
    dose_model_free(exact);
    dose_model_free(typed);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_is_complete_and_documented),
        cmocka_unit_test(test_defaults_follow_the_spec),
        cmocka_unit_test(test_every_parameter_refuses_bad_values),
        cmocka_unit_test(test_labels),
        cmocka_unit_test(test_rules_across_parameters),
        cmocka_unit_test(test_cam_angles_close_the_turn_within_a_tolerance),
        cmocka_unit_test(test_creation_and_caller_memory),
    };
    return cmocka_run_group_tests_name("params", tests, NULL, NULL);
}
