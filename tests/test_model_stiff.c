/* Both default dosing cycles with solver.method = rodas4 agree with DOPRI5 at tight tolerance. */
#include <string.h>

#include "test_util.h"

#include "dose.h"
#include "model_fixtures.h"

static dose_cycle_t one_cycle(int drive, double method, double rtol)
{
    dose_model_t *m = dose_model_new(drive);
    dose_cycle_t c = new_cycle();
    assert_non_null(m);
    set_or_fail(m, "solver.method", method);
    set_or_fail(m, "solver.rtol", rtol);
    set_or_fail(m, "solver.max_steps", 1e7);
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    dose_model_free(m);
    return c;
}

static void compare(int drive, double rtol, double rel)
{
    dose_cycle_t s = one_cycle(drive, 2.0, rtol), r = one_cycle(drive, 0.0, 1e-9);
    assert_close(s.duration, r.duration, rel);
    assert_close(s.v_delivered, r.v_delivered, rel);
    assert_close(s.v_intake, r.v_intake, rel);
    assert_close(s.e_motor, r.e_motor, rel);
    assert_true(s.njac > 0 && s.ndecomp >= s.njac);
    assert_true(r.njac == 0 && r.ndecomp == 0);
    assert_true(s.nsteps * 20 < r.nsteps); /* the point of the stiff method */
}

/* Hydraulic drive: rodas4 at rtol 1e-8 within 10 rtol of DOPRI5 at 1e-9 (about 3.7e3 steps
 * against 2.5e5). */
static void test_hydraulic_cycle_agrees_with_dopri5(void **state)
{
    (void)state;
    compare(DOSE_DRIVE_HYDRAULIC, 1e-8, 1e-7);
}

/* Cam drive: duration within 10 rtol; the volumes and energy only within 1e-6 relative.
 * Known gap (see docs/stiff.md): with valve.transition_pressure = 0 the valve flow
 * G sqrt(dp) has an infinite derivative where a valve closes, and RODAS4's error estimate
 * rejects most steps there; the fix belongs to the model (a transition pressure) or to an
 * event at valve closing. */
static void test_cam_cycle_agrees_with_dopri5(void **state)
{
    (void)state;
    dose_cycle_t s = one_cycle(DOSE_DRIVE_CAM, 2.0, 1e-8), r = one_cycle(DOSE_DRIVE_CAM, 0.0, 1e-9);
    assert_close(s.duration, r.duration, 1e-7);
    assert_close(s.v_delivered, r.v_delivered, 1e-6);
    assert_close(s.v_intake, r.v_intake, 1e-6);
    assert_close(s.e_motor, r.e_motor, 1e-6);
    assert_true(s.njac > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hydraulic_cycle_agrees_with_dopri5),
        cmocka_unit_test(test_cam_cycle_agrees_with_dopri5),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
