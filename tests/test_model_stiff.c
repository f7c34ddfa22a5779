/* Both default dosing cycles with either stiff method (solver.method = rodas5p, the default,
 * and rodas4) agree with DOPRI5 at tight tolerance: the cycle figures within 10 rtol. */
#include <math.h>
#include <string.h>

#include "test_util.h"

#include "dose.h"
#include "model_fixtures.h"

static dose_cycle_t one_cycle(int drive, double method, double rtol, double cam_law)
{
    dose_model_t *m = dose_model_new(drive);
    dose_cycle_t c = new_cycle();
    assert_non_null(m);
    set_or_fail(m, "solver.method", method);
    set_or_fail(m, "solver.rtol", rtol);
    set_or_fail(m, "solver.max_steps", 1e7);
    if (drive == DOSE_DRIVE_CAM) set_or_fail(m, "cam.law", cam_law);
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    dose_model_free(m);
    return c;
}

/* Each stiff method at each rtol against DOPRI5 at 1e-9: duration, volumes and energy within
 * 10 rtol, in a small fraction of the explicit method's steps, and without a valve's chatter
 * (rejected steps fewer than half the accepted ones: a chatter costs thousands; the stiff
 * methods' rejections gather where a valve's kink is crossed, 27 of 168 steps for RODAS4 and 59
 * of 162 for Rodas5P on the cam cycle at rtol 1e-6). */
static void compare(int drive, double cam_law)
{
    static const double rtols[] = {1e-6, 1e-7, 1e-8};
    static const double methods[] = {DOSE_METHOD_RODAS4, DOSE_METHOD_RODAS5P};
    dose_cycle_t r = one_cycle(drive, 0.0, 1e-9, cam_law);
    assert_true(r.njac == 0 && r.ndecomp == 0);
    for (size_t k = 0; k < sizeof rtols / sizeof rtols[0] * 2; k++) {
        double rel = 10.0 * rtols[k / 2];
        dose_cycle_t s = one_cycle(drive, methods[k % 2], rtols[k / 2], cam_law);
        assert_close(s.duration, r.duration, rel);
        assert_close(s.v_delivered, r.v_delivered, rel);
        assert_close(s.v_intake, r.v_intake, rel);
        assert_close(s.e_motor, r.e_motor, rel);
        /* the extremes, looked for inside the stiff methods' long steps (tracker.c), against
         * DOPRI5's at its step ends, which resolve a peak to about 1e-5. (Not p_disp_min: the
         * suction's pressure dip, at the supply valve's kink where DOPRI5 chatters, agrees to
         * 1e-4 only.) */
        double rel_extreme = rel > 2e-5 ? rel : 2e-5;
        assert_close(s.p_disp_max, r.p_disp_max, rel_extreme);
        assert_close(s.omega_min, r.omega_min, rel_extreme);
        assert_close(s.omega_max, r.omega_max, rel_extreme);
        assert_close(s.motor_torque_max, r.motor_torque_max, rel_extreme);
        if (drive == DOSE_DRIVE_CAM)
            assert_close(s.pressure_angle_max, r.pressure_angle_max, rel_extreme);
        else
            assert_close(s.p_pow_max, r.p_pow_max, rel_extreme);
        assert_true(s.njac > 0 && s.ndecomp >= s.njac);
        assert_true(s.nsteps * 20 < r.nsteps); /* the point of the stiff method */
        assert_true(s.nrejected * 2 < s.nsteps);
    }
}

/* Hydraulic drive: about 1.1e3 / 2.0e3 / 3.7e3 steps (RODAS4) and 580 / 930 / 1500 (Rodas5P) at
 * rtol 1e-6 / 1e-7 / 1e-8 against 2.5e5. */
static void test_hydraulic_cycle_agrees_with_dopri5(void **state)
{
    (void)state;
    compare(DOSE_DRIVE_HYDRAULIC, 0.0);
}

/* Cam drive, valve.transition_pressure = 0: the valves close while the plunger comes to rest at
 * the ends of the rise and the return, where sqrt(dp) has its infinite slope. The Jacobian's
 * valve entries there (src/model/jacobian_elements.c, docs/stiff.md "Valves") keep RODAS4 converging:
 * about 170 / 290 / 610 steps at rtol 1e-6 / 1e-7 / 1e-8 (with the exact tangent there instead:
 * 3.6e3 steps and 2.3e3 rejected at 1e-8; with finite differences 1.5e5, 1e-6 off). */
static void test_cam_cycle_agrees_with_dopri5(void **state)
{
    (void)state;
    compare(DOSE_DRIVE_CAM, 0.0);
}

/* The cycloidal law's plunger leaves the top faster (v ~ tau^2) than the default law's (tau^3):
 * with the tangent of the just-open delivery valve at the start of the return, the linearized
 * valve lets liquid back and pins the chamber pressure, and the delivered volume comes out
 * short (24 rtol at 1e-7). */
static void test_cam_cycle_cycloidal_law_agrees_with_dopri5(void **state)
{
    (void)state;
    compare(DOSE_DRIVE_CAM, 2.0);
}

/* A cam cycle from a state whose angle lies an ulp before a phase boundary (the start of a
 * rise: 2 pi, 2000 pi as a double rounds it), on it, or an ulp after it. The state belongs to
 * the rise, at its start; evaluated an ulp before it, the law gave the plunger a velocity of
 * -1e-46 m/s, the supply valve's slope read the plunger as drawing back, and the first step
 * passed the displaced liquid back through the closed valve: the dose 8e-5 short with Rodas5P
 * at rtol 1e-6. Each start against DOPRI5 at 1e-10 from the same state, within 10 rtol. */
static dose_cycle_t cycle_from_angle(double method, double rtol, double phi)
{
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    dose_state_t s = new_state();
    dose_cycle_t c = new_cycle();
    set_or_fail(m, "solver.method", method);
    set_or_fail(m, "solver.rtol", rtol);
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    s.phi = phi;
    assert_int_equal(dose_set_state(m, &s), DOSE_OK);
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    dose_model_free(m);
    return c;
}

static void test_cam_cycle_from_an_ulp_before_a_phase_boundary(void **state)
{
    (void)state;
    const double pi = 3.14159265358979323846, boundaries[2] = {2.0 * pi, 2000.0 * pi};
    static const double methods[] = {DOSE_METHOD_RODAS4, DOSE_METHOD_RODAS5P};
    for (int b = 0; b < 2; b++)
        for (int side = -1; side <= 1; side++) {
            double phi = side == 0 ? boundaries[b] : nextafter(boundaries[b], side * 1e9);
            dose_cycle_t r = cycle_from_angle(DOSE_METHOD_DOPRI5, 1e-10, phi);
            for (int k = 0; k < 2; k++) {
                dose_cycle_t c = cycle_from_angle(methods[k], 1e-6, phi);
                assert_close(c.duration, r.duration, 1e-5);
                assert_close(c.v_delivered, r.v_delivered, 1e-5);
                assert_close(c.v_intake, r.v_intake, 1e-5);
                assert_close(c.e_motor, r.e_motor, 1e-5);
            }
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hydraulic_cycle_agrees_with_dopri5),
        cmocka_unit_test(test_cam_cycle_agrees_with_dopri5),
        cmocka_unit_test(test_cam_cycle_cycloidal_law_agrees_with_dopri5),
        cmocka_unit_test(test_cam_cycle_from_an_ulp_before_a_phase_boundary),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
