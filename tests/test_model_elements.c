/* The elements one by one: motor, valves, compressibility, cam laws. */
#include "test_util.h"

#include "model/drives/cam_law.h"
#include "model/elements.h"
#include "model/params.h"

static void test_kloss_characteristic(void **state)
{
    (void)state;
    const double w0 = 157.08, mk = 5.7, sk = 0.36;
    assert_true(dose_motor_kloss(w0, w0, mk, sk) == 0.0);               /* no torque at synchronous speed */
    assert_close(dose_motor_kloss(w0 * (1 - sk), w0, mk, sk), mk, 1e-14); /* breakdown torque at s = s_k */
    assert_close(dose_motor_kloss(0.0, w0, mk, sk), 2 * mk * sk / (1 + sk * sk), 1e-14); /* starting torque */
    assert_true(dose_motor_kloss(w0 * 1.1, w0, mk, sk) < 0.0);           /* generator above synchronism */
    /* the maximum over slip is M_k, at s_k */
    double best = 0.0, best_slip = 0.0;
    for (int k = 1; k < 10000; k++) {
        double s = k * 1e-4, torque = dose_motor_kloss(w0 * (1 - s), w0, mk, sk);
        if (torque > best) best = torque, best_slip = s;
    }
    assert_close(best, mk, 1e-7);
    assert_close(best_slip, sk, 1e-3);
}

static void test_valve_laws(void **state)
{
    (void)state;
    assert_true(dose_valve_flow(2e-7, -1e5, 0.0) == 0.0);
    assert_true(dose_valve_flow(2e-7, 0.0, 0.0) == 0.0);
    assert_close(dose_valve_flow(2e-7, 4e4, 0.0), 2e-7 * 200.0, 1e-15);
    /* regularized: linear near 0 (slope G/sqrt(delta)), the root law far from it */
    double delta = 1e3;
    assert_close(dose_valve_flow(2e-7, 1.0, delta) / 1.0, 2e-7 / sqrt(delta), 1e-6);
    assert_close(dose_valve_flow(2e-7, 1e7, delta), 2e-7 * sqrt(1e7), 1e-8);
    assert_true(dose_valve_flow(2e-7, -5.0, delta) == 0.0);
    assert_close(dose_orifice_flow(2e-7, -4e4), -2e-7 * 200.0, 1e-15);
    assert_close(dose_orifice_flow(2e-7, 4e4), 2e-7 * 200.0, 1e-15);
}

static void test_effective_compressibility(void **state)
{
    (void)state;
    /* a rigid wall leaves the liquid's own compressibility */
    assert_close(dose_effective_compressibility(0.02, 0.005, 1e30, 2.2e9), 1 / 2.2e9, 1e-12);
    assert_close(dose_effective_compressibility(0.02, 0.005, 2e11, 2.2e9), (1 + 0.02 * 2.2e9 / (0.005 * 2e11)) / 2.2e9, 1e-14);
}

static void test_cam_laws_are_smooth_lifts(void **state)
{
    (void)state;
    const int laws[] = {CAM_POLY7, CAM_POLY5, CAM_CYCLOIDAL, CAM_HARMONIC};
    for (size_t k = 0; k < 4; k++) {
        double f0[3], f1[3];
        dose_cam_lift(laws[k], 0.0, f0);
        dose_cam_lift(laws[k], 1.0, f1);
        assert_close_at(f0[0], 0.0, 1e-15, 1.0, "f(0)", __FILE__, __LINE__);
        assert_close(f1[0], 1.0, 1e-14);
        assert_close_at(f0[1], 0.0, 1e-14, 1.0, "f'(0)", __FILE__, __LINE__);
        assert_close_at(f1[1], 0.0, 1e-12, 1.0, "f'(1)", __FILE__, __LINE__);
        /* f' and f'' are the derivatives of f (central differences) */
        for (double tau = 0.05; tau < 1.0; tau += 0.1) {
            double lo[3], hi[3], mid[3], h = 1e-5;
            dose_cam_lift(laws[k], tau - h, lo);
            dose_cam_lift(laws[k], tau + h, hi);
            dose_cam_lift(laws[k], tau, mid);
            assert_close_at(mid[1], (hi[0] - lo[0]) / (2 * h), 1e-7, 1.0, "f'", __FILE__, __LINE__);
            assert_close_at(mid[2], (hi[1] - lo[1]) / (2 * h), 1e-6, 1.0, "f''", __FILE__, __LINE__);
            assert_true(mid[1] > 0.0); /* a rise rises */
        }
    }
    /* the paper's law has zero acceleration at both ends; the harmonic law does not */
    double f[3];
    dose_cam_lift(CAM_POLY7, 1.0, f);
    assert_close_at(f[2], 0.0, 1e-12, 1.0, "poly7 f''(1)", __FILE__, __LINE__);
    dose_cam_lift(CAM_HARMONIC, 0.0, f);
    assert_close(f[2], 0.5 * 3.14159265358979323846 * 3.14159265358979323846, 1e-14);
    /* phases: the return mirrors the rise, dwells stand still */
    double s[3];
    dose_cam_phase_profile(CAM_POLY7, CAM_PHASE_RETURN, 0.02, 3.0, 0.25, s);
    double r[3];
    dose_cam_phase_profile(CAM_POLY7, CAM_PHASE_RISE, 0.02, 3.0, 0.25, r);
    assert_close(s[0], 0.02 - r[0], 1e-14);
    assert_close(s[1], -r[1], 1e-14);
    dose_cam_phase_profile(CAM_POLY7, CAM_PHASE_DWELL_TOP, 0.02, 1.0, 0.5, s);
    assert_true(s[0] == 0.02 && s[1] == 0.0 && s[2] == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kloss_characteristic),
        cmocka_unit_test(test_valve_laws),
        cmocka_unit_test(test_effective_compressibility),
        cmocka_unit_test(test_cam_laws_are_smooth_lifts),
    };
    return cmocka_run_group_tests_name("model_elements", tests, NULL, NULL);
}
