/* The dosing model against physics: conservation, limits, trends, and the reference figures of an
 * independent implementation of the specification. */
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

#define PI 3.14159265358979323846

/* Reference figures of the default designs (the model specification's, from an independent implementation; docs/model.md section 9). */
static void test_default_hydraulic_cycle_matches_reference(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    assert_close(c.duration, 1.53, 0.02);
    assert_close(c.forward_duration, 0.80, 0.02);
    assert_close(c.v_delivered, 6.26e-6, 0.005);
    assert_close(c.v_geometric, PI * 0.02 * 0.02 / 4 * 0.02, 1e-12);
    assert_true(c.v_delivered < c.v_geometric);
    assert_close(c.volumetric_efficiency, c.v_delivered / c.v_geometric, 1e-12);
    assert_true(c.p_disp_max > 6.0e6 && c.p_disp_max < 6.5e6);
    assert_true(c.p_disp_min < 1.5e5);
    assert_true(c.p_pow_max > 1e6);
    assert_int_equal(c.flags & DOSE_FLAG_STALLED, 0);
    assert_true(c.nevents >= 4);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_int_equal(s.mode, DOSE_MODE_AT_BOTTOM);
    assert_true(s.x == 0.0 && s.v == 0.0);
    assert_close(s.t, c.duration, 1e-12);
    dose_model_free(m);
}

static void test_default_cam_cycle_matches_reference(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    assert_close(c.duration, 0.61, 0.02);
    assert_true(c.forward_duration > 0.3 * c.duration && c.forward_duration < 0.7 * c.duration);
    assert_true(c.v_delivered > 0.95 * c.v_geometric && c.v_delivered < c.v_geometric);
    assert_true(c.pressure_angle_max > 0.0 && c.pressure_angle_max < PI / 2);
    assert_close(c.p_pow_max, 0.0, 0);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_close(s.phi, 2 * PI, 1e-9);
    dose_model_free(m);
}

/* At the periodic steady state the same mass comes in and goes out: with the liquid's effective
 * compressibility K2 and delta_p the pressure rise from intake to delivery, V_in/V_out - 1 is
 * exp(K2*delta_p) - 1 to within a few percent. */
static void test_mass_balance_of_compressible_liquid(void **state)
{
    (void)state;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *m = dose_model_new(drive);
        dose_cycle_t c;
        run_cycles(m, 3, &c);
        double bore = get_or_fail(m, "dispenser.bore"), liquid = get_or_fail(m, "dispenser.liquid_modulus");
        double k2 = (1 + bore * liquid / (get_or_fail(m, "dispenser.wall_thickness") *
                                          get_or_fail(m, "dispenser.wall_modulus"))) / liquid;
        double dp = get_or_fail(m, "line.delivery_pressure") - get_or_fail(m, "line.supply_pressure");
        double expected = expm1(k2 * dp);
        double measured = c.v_intake / c.v_delivered - 1.0;
        /* the cam pushes faster at mid-stroke: its delivery valve's own pressure drop (p_disp_max
         * is 0.5 MPa over the consumer's) adds to the compression, hence the wider margin */
        assert_close(measured, expected, drive == DOSE_DRIVE_CAM ? 0.08 : 0.03);
        dose_model_free(m);
    }
}

/* Stiffer liquid and walls: the dose tends to the geometric volume. Nearly all of the default
 * gap (0.37 %) is the liquid's compression at full chamber, K2*dp*(dV + A2*L)/(A2*L) = 0.36 %,
 * so stiffening k-fold must shrink the gap about k-fold. */
static void test_dose_tends_to_geometric_volume(void **state)
{
    (void)state;
    double gaps[3];
    for (int k = 0; k < 3; k++) {
        double stiff = pow(2.0, k);
        static const char *const names[] = {"dispenser.liquid_modulus", "dispenser.wall_modulus", NULL};
        const double values[] = {2.2e9 * stiff, 2e11 * stiff};
        dose_model_t *m = model_with(DOSE_DRIVE_HYDRAULIC, names, values);
        dose_cycle_t c;
        run_cycles(m, 1, &c);
        gaps[k] = 1.0 - c.volumetric_efficiency;
        assert_true(gaps[k] > 0.0);
        if (k > 0) assert_close(gaps[k] / gaps[k - 1], 0.5, 0.1);
        dose_model_free(m);
    }
    assert_close(gaps[0], 0.0037, 0.05);
}

/* Stiffer liquid and walls and wider valves together: the dose goes to the geometric volume. */
static void test_dose_tends_to_geometric_volume_with_open_valves(void **state)
{
    (void)state;
    static const double stiffness[] = {1.0, 5.5, 30.0}, openness[] = {1.0, 3.16, 10.0};
    double previous_gap = 1.0;
    for (int k = 0; k < 3; k++) {
        for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
            static const char *const names[] = {"dispenser.liquid_modulus", "dispenser.wall_modulus",
                                                "valve.delivery_conductance", "valve.supply_conductance", NULL};
            const double values[] = {2.2e9 * stiffness[k], 2e11 * stiffness[k], 6e-8 * openness[k],
                                     2e-7 * openness[k]};
            dose_model_t *m = model_with(drive, names, values);
            dose_cycle_t c;
            run_cycles(m, 1, &c);
            double gap = 1.0 - c.volumetric_efficiency;
            assert_true(gap > 0.0);
            if (drive == DOSE_DRIVE_HYDRAULIC) {
                assert_true(gap < previous_gap);
                previous_gap = gap;
            }
            if (k == 2) assert_true(gap < 2e-4); /* from 0.37 % at the defaults */
            dose_model_free(m);
        }
    }
}

static double delivered_with(int drive, const char *name, double value)
{
    const char *const names[] = {name, NULL};
    const double values[] = {value};
    dose_model_t *m = model_with(drive, names, values);
    dose_cycle_t c;
    run_cycles(m, 1, &c);
    dose_model_free(m);
    return c.v_delivered;
}

static void test_dose_falls_with_delivery_pressure_and_dead_volume(void **state)
{
    (void)state;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        double low = delivered_with(drive, "line.delivery_pressure", 2e6);
        double mid = delivered_with(drive, "line.delivery_pressure", 6e6);
        double high = delivered_with(drive, "line.delivery_pressure", 12e6);
        assert_true(low > mid && mid > high);
        double small = delivered_with(drive, "dispenser.dead_volume", 1e-6);
        double large = delivered_with(drive, "dispenser.dead_volume", 2e-5);
        assert_true(small > large);
    }
}

static void test_motor_energy_exceeds_hydraulic_work(void **state)
{
    (void)state;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *m = dose_model_new(drive);
        dose_cycle_t c;
        run_cycles(m, 2, &c);
        double work = c.v_delivered * (get_or_fail(m, "line.delivery_pressure") - get_or_fail(m, "line.supply_pressure"));
        assert_true(c.e_motor > work);
        assert_close(c.mean_power, c.e_motor / c.duration, 1e-12);
        dose_model_free(m);
    }
}

typedef struct series {
    int n;
    double t[20000], omega[20000], v[20000], x[20000], p_disp[20000], load[20000], alpha[20000];
} series_t;

static int record(const dose_sample_t *s, void *user)
{
    series_t *r = user;
    if (r->n >= 20000) return 1;
    r->t[r->n] = s->t, r->omega[r->n] = s->omega, r->v[r->n] = s->v, r->x[r->n] = s->x;
    r->p_disp[r->n] = s->p_disp, r->load[r->n] = s->load_torque, r->alpha[r->n] = s->pressure_angle;
    r->n++;
    return 0;
}

/* phi is integrated; the sampled speed averaged over the cycle must give the same revolution. */
static void test_cam_cycle_is_one_revolution_at_mean_speed(void **state)
{
    (void)state;
    static series_t r;
    r.n = 0;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    assert_int_equal(dose_set_observer(m, record, &r, 1e-4), DOSE_OK);
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    double integral = 0.0;
    for (int i = 1; i < r.n; i++) integral += 0.5 * (r.omega[i] + r.omega[i - 1]) * (r.t[i] - r.t[i - 1]);
    double mean_speed = integral / (r.t[r.n - 1] - r.t[0]);
    assert_close(c.duration, 2 * PI / mean_speed, 1e-4);
    assert_true(c.omega_min < mean_speed && mean_speed < c.omega_max);
    dose_model_free(m);
}

/* Zero eccentricity: the load torque is the follower force times s' = v/omega, the force
 * rebuilt here from the sampled motion (acceleration by central differences). */
static void test_cam_torque_is_follower_force_times_lift_slope(void **state)
{
    (void)state;
    static series_t r;
    for (int ecc = 0; ecc < 2; ecc++) {
        r.n = 0;
        dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
        set_or_fail(m, "cam.eccentricity", ecc ? 0.01 : 0.0);
        assert_int_equal(dose_set_observer(m, record, &r, 5e-5), DOSE_OK);
        dose_cycle_t c = new_cycle();
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        double mass = get_or_fail(m, "plunger.mass"), f = get_or_fail(m, "cam.friction");
        int checked = 0;
        for (int i = 1; i + 1 < r.n; i++) {
            double dt1 = r.t[i] - r.t[i - 1], dt2 = r.t[i + 1] - r.t[i];
            if (fabs(dt1 - 5e-5) > 1e-9 || fabs(dt2 - 5e-5) > 1e-9 || fabs(r.v[i]) < 0.02) continue;
            double accel = (r.v[i + 1] - r.v[i - 1]) / (dt1 + dt2);
            double friction = follower_friction_force(m, r.v[i], r.p_disp[i]) * (r.v[i] > 0 ? 1 : -1);
            double force = mass * accel / (1 - f) + follower_load_force(m, r.x[i], r.p_disp[i]) + friction;
            assert_close_at(r.load[i], force * r.v[i] / r.omega[i], 2e-3, 1.0, "load torque", __FILE__, __LINE__);
            checked++;
        }
        assert_true(checked > 500);
        if (ecc) assert_true(c.pressure_angle_max > 0.0);
        dose_model_free(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_hydraulic_cycle_matches_reference),
        cmocka_unit_test(test_default_cam_cycle_matches_reference),
        cmocka_unit_test(test_mass_balance_of_compressible_liquid),
        cmocka_unit_test(test_dose_tends_to_geometric_volume),
        cmocka_unit_test(test_dose_tends_to_geometric_volume_with_open_valves),
        cmocka_unit_test(test_dose_falls_with_delivery_pressure_and_dead_volume),
        cmocka_unit_test(test_motor_energy_exceeds_hydraulic_work),
        cmocka_unit_test(test_cam_cycle_is_one_revolution_at_mean_speed),
        cmocka_unit_test(test_cam_torque_is_follower_force_times_lift_slope),
    };
    return cmocka_run_group_tests_name("model_physics", tests, NULL, NULL);
}
