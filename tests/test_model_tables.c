/* Tabulated laws (dose_set_cam_table, dose_set_motor_table): a table sampled from a built-in
 * law reproduces that law's cycle, the cam's spline is consistent with its own derivatives and
 * continuous across rows and across the turn, the motor's interpolation is monotone and C1 and
 * held beyond its rows, and every broken rule of a table is refused naming its row, changing
 * nothing. */
#include <string.h>

#include "model/drives/cam_table.h"
#include "model/tables.h"
#include "model_fixtures.h"
#include "test_util.h"

#define PI 3.14159265358979323846
#define MAX_ROWS 1441

static double cam_phi[MAX_ROWS], cam_lift[MAX_ROWS], cam_work[3 * MAX_ROWS];

/* poly5 over rise pi and return pi (cam_law.c's f(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5), from the
 * formula, not from the library */
static double poly5_lift(double phi, double stroke)
{
    double tau = phi <= PI ? phi / PI : (phi - PI) / PI;
    double f = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    return phi <= PI ? stroke * f : stroke * (1.0 - f);
}

/* n rows of poly5 at equal angles over the turn, the last at 2 pi repeating the first */
static size_t sample_poly5(size_t n, double stroke)
{
    for (size_t k = 0; k < n; k++) {
        cam_phi[k] = 2.0 * PI * (double)k / (double)(n - 1);
        cam_lift[k] = poly5_lift(cam_phi[k], stroke);
    }
    cam_lift[n - 1] = cam_lift[0];
    return n;
}

static void set_cam_table_or_fail(dose_model_t *m, size_t n)
{
    set_or_fail(m, "cam.law", 5); /* "table" */
    int rc = dose_set_cam_table(m, cam_phi, cam_lift, n, cam_work, dose_cam_table_work_size(n));
    if (rc != DOSE_OK) fail_msg("dose_set_cam_table: %s", dose_last_error(m));
}

static void assert_cycles_agree(const dose_cycle_t *a, const dose_cycle_t *b, double tol)
{
    assert_close(a->duration, b->duration, tol);
    assert_close(a->forward_duration, b->forward_duration, tol);
    assert_close(a->v_delivered, b->v_delivered, tol);
    assert_close(a->v_intake, b->v_intake, tol);
    assert_close(a->p_disp_max, b->p_disp_max, tol);
    assert_close(a->omega_min, b->omega_min, tol);
    assert_close(a->omega_max, b->omega_max, tol);
    assert_close(a->motor_torque_max, b->motor_torque_max, tol);
    assert_close(a->e_motor, b->e_motor, tol);
    assert_close(a->pressure_angle_max, b->pressure_angle_max, tol);
}

/* The cycle of poly5 sampled every 5 degrees (73 rows) and every 0.25 degree (1441 rows) against
 * the built-in poly5, the first cycle (from the initial state) and the second: the figures agree
 * to 1e-4 and 5e-5 (the integrator's tolerance, not the spline, sets the second: the peak torque
 * between accepted steps) */
static void test_cam_table_of_poly5_reproduces_poly5(void **state)
{
    (void)state;
    const size_t rows[] = {73, 1441};
    const double tol[] = {1e-4, 5e-5};
    for (int i = 0; i < 2; i++) {
        dose_model_t *ref = dose_model_new(DOSE_DRIVE_CAM), *m = dose_model_new(DOSE_DRIVE_CAM);
        set_or_fail(ref, "cam.law", 1);
        set_cam_table_or_fail(m, sample_poly5(rows[i], get_or_fail(m, "plunger.stroke")));
        for (int cycle = 1; cycle <= 2; cycle++) { /* the first, from the initial state, too */
            dose_cycle_t want, got;
            run_cycles(ref, 1, &want);
            run_cycles(m, 1, &got);
            print_message("poly5 table of %zu rows, cycle %d: V_out %.9g (built-in %.9g), forward %.9g (%.9g), "
                          "E_m %.9g (%.9g)\n",
                          rows[i], cycle, got.v_delivered, want.v_delivered, got.forward_duration,
                          want.forward_duration, got.e_motor, want.e_motor);
            assert_cycles_agree(&got, &want, tol[i]);
        }
        dose_model_free(m);
        dose_model_free(ref);
    }
}

/* s' and s'' of the spline are the derivatives of s and s' (central differences, to 1e-6 of
 * their scale), everywhere: inside intervals, at the rows, across the turn's closing row and a
 * turn later; and s, s', s'' are continuous at every row (left and right limits agree). */
static void test_cam_table_spline_is_consistent_and_continuous(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    const double stroke = get_or_fail(m, "plunger.stroke");
    size_t n = 37; /* every 10 degrees, and irregular: the rows moved off their grid */
    sample_poly5(n, stroke);
    for (size_t k = 1; k + 1 < n; k++) {
        cam_phi[k] += 0.03 * sin(7.0 * (double)k);
        cam_lift[k] = poly5_lift(cam_phi[k], stroke);
    }
    set_cam_table_or_fail(m, n);
    double lo = cam_lift[0], hi = cam_lift[0];
    for (size_t k = 0; k < n; k++) lo = fmin(lo, cam_lift[k]), hi = fmax(hi, cam_lift[k]);
    const double h = 1e-5;
    double worst1 = 0.0, worst2 = 0.0, jump = 0.0;
    for (int i = -50; i <= 1300; i++) {
        double phi = 2.0 * PI * (double)i / 1200.0 + 1e-3; /* beyond the turn both ways */
        double s[3], up[3], down[3];
        dose_cam_table_lift(m, phi, s, NULL);
        dose_cam_table_lift(m, phi + h, up, NULL);
        dose_cam_table_lift(m, phi - h, down, NULL);
        worst1 = fmax(worst1, fabs((up[0] - down[0]) / (2 * h) - s[1]) / stroke);
        worst2 = fmax(worst2, fabs((up[1] - down[1]) / (2 * h) - s[2]) / stroke);
    }
    for (size_t k = 0; k < n; k++) { /* the rows, the last (2 pi) and the first a turn on included */
        double at = cam_phi[k] - cam_phi[0], left[3], right[3];
        dose_cam_table_lift(m, at * (1 - 1e-14) - 1e-13, left, NULL);
        dose_cam_table_lift(m, at * (1 + 1e-14) + 1e-13, right, NULL);
        for (int j = 0; j < 3; j++) jump = fmax(jump, fabs(left[j] - right[j]) / stroke);
        assert_close_at(left[0], (cam_lift[k] - lo) * stroke / (hi - lo), 1e-9, stroke, "lift at a row", __FILE__,
                        __LINE__);
    }
    print_message("spline: |ds - s'| %.3g, |ds' - s''| %.3g, largest jump at a row %.3g (of the stroke)\n", worst1,
                  worst2, jump);
    assert_true(worst1 < 1e-6 && worst2 < 1e-6);
    assert_true(jump < 1e-9);
    dose_model_free(m);
}

/* The phases come from the rows: a table with dwells gives rise, dwell, return, dwell, and the
 * cycle's forward_duration is the time in the rise; a table whose lowest row is not at 0 starts
 * its default state there. The built-in poly5 with the same phases, turned by 40 degrees, is
 * the reference. */
static void test_cam_table_phases_from_rows(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    const double stroke = get_or_fail(m, "plunger.stroke");
    /* lowest at 40 deg, rise to 160, dwell to 200, return to 320, dwell to 400 = 40 */
    size_t n = 0;
    for (int deg = 0; deg <= 360; deg += 5, n++) {
        double a = (deg < 40 ? deg + 360 : deg) - 40.0; /* from the lowest row */
        double s = a < 120   ? poly5_lift(a / 120.0 * PI, 1)
                   : a < 160 ? 1
                   : a < 280 ? poly5_lift(PI + (a - 160) / 120.0 * PI, 1)
                             : 0;
        cam_phi[n] = deg * PI / 180.0;
        cam_lift[n] = 0.003 + stroke * s; /* an offset: lift measured from elsewhere */
    }
    set_cam_table_or_fail(m, n);
    dose_state_t s0 = new_state();
    assert_int_equal(dose_get_state(m, &s0), DOSE_OK);
    assert_close(s0.phi, 40 * PI / 180, 1e-12);
    assert_close_at(s0.x, 0.0, 1e-12, stroke, "x at the start", __FILE__, __LINE__);
    dose_cycle_t c;
    run_cycles(m, 2, &c);
    const char *const names[] = {"cam.law", "cam.rise", "cam.dwell_top", "cam.return", "cam.dwell_bottom", NULL};
    const double values[] = {1, 120 * PI / 180, 40 * PI / 180, 120 * PI / 180, 80 * PI / 180};
    dose_model_t *ref = model_with(DOSE_DRIVE_CAM, names, values);
    dose_cycle_t want;
    run_cycles(ref, 2, &want);
    print_message("dwells: forward %.9g (built-in %.9g), V_out %.9g (%.9g)\n", c.forward_duration,
                  want.forward_duration, c.v_delivered, want.v_delivered);
    assert_cycles_agree(&c, &want, 1e-4);
    dose_model_free(ref);
    dose_model_free(m);
}

/* What a broken table is told, naming its row; a refused table leaves the model's table as it
 * was (its cycle unchanged, bit for bit). */
static void test_cam_table_errors_name_the_row(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    const double stroke = get_or_fail(m, "plunger.stroke");
    size_t n = sample_poly5(73, stroke);
    set_cam_table_or_fail(m, n);
    static double phi[80], lift[80], work[240];
    struct {
        const char *what;
        size_t row;
        double phi, lift;
        size_t n;
        const char *expect;
    } cases[] = {
        {"angles not increasing", 10, 0.5, -1, 73, "cam table row 10: angle"},
        {"a NaN lift", 20, -1, (double)NAN, 73, "cam table row 20: angle"},
        {"not closing at 2 pi", 73, 6.2, -1, 73, "cam table row 73: angle 6.2000"},
        {"not beginning at 0", 1, 0.01, -1, 73, "cam table row 1: angle 0.01"},
        {"last lift differs", 73, -1, 0.001, 73, "cam table row 73 (phi = 2*pi): lift 0.001"},
        {"a dip within the rise", 15, -1, 0.0001, 73, "cam table row 15 (phi = "},
        {"a bump within the return", 60, -1, 0.019, 73, "cam table row 60 (phi = "},
        {"too few rows", 0, -1, -1, 4, "cam table: 4 rows: needs at least 5"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        memcpy(phi, cam_phi, sizeof phi);
        memcpy(lift, cam_lift, sizeof lift);
        if (cases[i].phi >= 0) phi[cases[i].row - 1] = cases[i].phi;
        if (cases[i].lift != -1) lift[cases[i].row - 1] = cases[i].lift;
        int rc = dose_set_cam_table(m, phi, lift, cases[i].n, work, sizeof work / sizeof work[0]);
        print_message("%s: %s\n", cases[i].what, dose_last_error(m));
        assert_int_equal(rc, DOSE_EINVAL);
        assert_non_null(strstr(dose_last_error(m), cases[i].expect));
    }
    /* a second rise: the lift falls to its lowest, rises a little and falls again */
    memcpy(lift, cam_lift, sizeof lift);
    lift[66] = lift[67] = 0.0, lift[68] = 0.001, lift[69] = lift[70] = lift[71] = 0.0;
    assert_int_equal(dose_set_cam_table(m, cam_phi, lift, 73, work, 240), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "cam table row 69 (phi = "));
    /* workspace, drive, NULL */
    assert_int_equal(dose_set_cam_table(m, cam_phi, cam_lift, 73, work, 218), DOSE_ENOMEM);
    assert_non_null(strstr(dose_last_error(m), "218 doubles; 73 rows need 219"));
    assert_int_equal(dose_set_cam_table(m, NULL, cam_lift, 73, work, 240), DOSE_EINVAL);
    dose_model_t *hy = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_set_cam_table(hy, cam_phi, cam_lift, 73, work, 240), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(hy), "the hydraulic drive has no cam"));
    dose_model_free(hy);
    /* the table in use is untouched by all of that */
    dose_cycle_t c, ref;
    run_cycles(m, 1, &c);
    dose_model_t *fresh = dose_model_new(DOSE_DRIVE_CAM);
    set_cam_table_or_fail(fresh, 73);
    run_cycles(fresh, 1, &ref);
    assert_true(c.v_delivered == ref.v_delivered && c.duration == ref.duration && c.e_motor == ref.e_motor);
    /* rules across parameters: the lift's range is the stroke; a law = table needs a table */
    set_or_fail(m, "plunger.stroke", 0.021);
    assert_int_equal(dose_validate(m), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(m), "plunger.stroke = 0.021 m must be that range"));
    assert_int_equal(dose_run_cycle(m, NULL), DOSE_EINCONSISTENT);
    set_or_fail(m, "plunger.stroke", 0.02 * 1.004); /* within 0.5 %: scaled to the stroke */
    assert_int_equal(dose_validate(m), DOSE_OK);
    assert_int_equal(dose_set_cam_table(m, NULL, NULL, 0, NULL, 0), DOSE_OK); /* removed */
    assert_int_equal(dose_validate(m), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(m), "cam.law = table: needs a cam table"));
    dose_model_free(fresh);
    dose_model_free(m);
}

/* ---- the motor table ------------------------------------------------------------------------ */

static double motor_w[MAX_ROWS], motor_m[MAX_ROWS];

static double constant_torque(double omega_m, void *user)
{
    (void)omega_m;
    return *(const double *)user;
}

/* A constant torque as a table (two rows) runs exactly as the same torque given by a hook, for
 * both drives under the stiff RODAS5P (whose Jacobian takes the table's slope, 0, and the hook's
 * central difference, 0), and on the cam under DOPRI5 too (no Jacobian; the hydraulic cycle's
 * 1.5 million evaluations under DOPRI5 would take minutes under valgrind, for the same code). */
static void test_constant_motor_table_equals_constant_hook(void **state)
{
    (void)state;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++)
        for (int method = drive == DOSE_DRIVE_CAM ? 0 : 1; method < 2; method++) {
            double torque = drive == DOSE_DRIVE_CAM ? 3.0 : 4.0;
            double w[2] = {0.0, 200.0}, tq[2] = {torque, torque};
            dose_model_t *a = dose_model_new(drive), *b = dose_model_new(drive);
            set_or_fail(a, "solver.method", method ? 3 : 0);
            set_or_fail(b, "solver.method", method ? 3 : 0);
            assert_int_equal(dose_set_motor(a, constant_torque, &torque), DOSE_OK);
            assert_int_equal(dose_set_motor_table(b, w, tq, 2), DOSE_OK);
            dose_cycle_t ca, cb;
            run_cycles(a, 2, &ca);
            run_cycles(b, 2, &cb);
            assert_cycles_agree(&cb, &ca, 1e-12);
            dose_model_free(a);
            dose_model_free(b);
        }
}

static double kloss(double w)
{
    const double w0 = 157.08, mk = 5.7, sk = 0.36, lag = w0 - w, a = sk * w0;
    return 2.0 * mk * lag * a / (lag * lag + a * a);
}

/* The Kloss law sampled over 0 .. 1.05 w0 reproduces the built-in Kloss motor's cycles (both
 * drives, the stiff method too): 121 rows to 1e-4, 601 rows to 1e-5. */
static void test_motor_table_of_kloss_reproduces_kloss(void **state)
{
    (void)state;
    const size_t rows[] = {121, 601};
    const double tol[] = {1e-4, 1e-5};
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++)
        for (int i = 0; i < 2; i++) {
            for (size_t k = 0; k < rows[i]; k++) {
                motor_w[k] = 1.05 * 157.08 * (double)k / (double)(rows[i] - 1);
                motor_m[k] = kloss(motor_w[k]);
            }
            dose_model_t *ref = dose_model_new(drive), *m = dose_model_new(drive);
            set_or_fail(ref, "solver.method", 3);
            set_or_fail(m, "solver.method", 3);
            assert_int_equal(dose_set_motor_table(m, motor_w, motor_m, rows[i]), DOSE_OK);
            dose_cycle_t want, got;
            run_cycles(ref, 2, &want);
            run_cycles(m, 2, &got);
            print_message("%s, Kloss table of %zu rows: E_m %.9g (built-in %.9g), T %.9g (%.9g)\n",
                          drive == DOSE_DRIVE_CAM ? "cam" : "hydraulic", rows[i], got.e_motor, want.e_motor,
                          got.duration, want.duration);
            assert_cycles_agree(&got, &want, tol[i]);
            dose_model_free(ref);
            dose_model_free(m);
        }
}

/* Between monotone rows the interpolant is monotone and never leaves the rows' range; it and
 * its slope are continuous at the rows; the slope is the derivative of the torque; beyond the
 * rows the end torques are held with slope 0. */
static void test_motor_table_is_monotone_c1_and_held_outside(void **state)
{
    (void)state;
    /* a measured-looking curve: steep near the no-load speed, flat near stall, uneven rows */
    const double w[] = {0, 20, 50, 90, 120, 135, 145, 150, 154, 157.08};
    const double tq[] = {4.1, 4.3, 4.9, 5.6, 5.7, 5.0, 3.6, 2.4, 1.1, 0.0};
    dose_motor_table_t t = {w, tq, 10};
    double prev = dose_motor_table_torque(&t, 0.0, NULL), worst = 0.0;
    for (int i = 1; i <= 15708; i++) {
        double x = (double)i * 0.01, slope, up, down;
        double y = dose_motor_table_torque(&t, x, &slope);
        size_t k = 0;
        while (w[k + 1] < x) k++; /* the interval of x */
        double lo = fmin(tq[k], tq[k + 1]), hi = fmax(tq[k], tq[k + 1]);
        assert_true(y >= lo - 1e-12 && y <= hi + 1e-12); /* no overshoot between rows */
        if (tq[k + 1] >= tq[k])
            assert_true(y >= prev - 1e-12);
        else
            assert_true(y <= prev + 1e-12);
        up = dose_motor_table_torque(&t, x + 1e-6, NULL), down = dose_motor_table_torque(&t, x - 1e-6, NULL);
        if (x > 1e-5 && x < 157.08 - 1e-5) worst = fmax(worst, fabs((up - down) / 2e-6 - slope));
        prev = y;
    }
    assert_true(worst < 1e-5);
    for (int k = 1; k < 9; k++) { /* C1 at the rows */
        double sl, sr;
        double l = dose_motor_table_torque(&t, w[k] - 1e-9, &sl), r = dose_motor_table_torque(&t, w[k] + 1e-9, &sr);
        assert_close_at(l, tq[k], 1e-7, 1.0, "torque at a row", __FILE__, __LINE__);
        assert_close_at(r, tq[k], 1e-7, 1.0, "torque at a row", __FILE__, __LINE__);
        assert_close_at(sl, sr, 1e-6, 1.0, "slope at a row", __FILE__, __LINE__);
    }
    double slope = 1.0;
    assert_true(dose_motor_table_torque(&t, -500.0, &slope) == 4.1 && slope == 0.0);
    assert_true(dose_motor_table_torque(&t, 1e4, &slope) == 0.0 && slope == 0.0);
}

static void test_motor_table_errors_and_rules(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    double w[4] = {0, 50, 50, 160}, tq[4] = {4, 5, 3, 0};
    assert_int_equal(dose_set_motor_table(m, w, tq, 4), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "motor table row 3: speed 50 rad/s: the speeds must increase"));
    w[2] = 100, tq[1] = (double)INFINITY;
    assert_int_equal(dose_set_motor_table(m, w, tq, 4), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "motor table row 2: speed 50 rad/s, torque inf N*m: must be finite"));
    assert_int_equal(dose_set_motor_table(m, w, tq, 1), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "1 row: needs at least 2"));
    tq[1] = 5;
    w[3] = 150; /* short of motor.sync_speed = 157.08 */
    assert_int_equal(dose_set_motor_table(m, w, tq, 4), DOSE_OK);
    assert_int_equal(dose_validate(m), DOSE_EINCONSISTENT);
    assert_non_null(strstr(dose_last_error(m), "they must cover 0 .. motor.sync_speed = 157.08 rad/s"));
    set_or_fail(m, "motor.sync_speed", 150);
    assert_int_equal(dose_validate(m), DOSE_OK);
    /* one motor at a time: a hook replaces the table, NULL the Kloss law */
    double torque = 2.0;
    assert_int_equal(dose_set_motor(m, constant_torque, &torque), DOSE_OK);
    dose_sample_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    assert_int_equal(dose_get_sample(m, &s), DOSE_OK);
    assert_true(s.motor_torque == 0.0); /* u = 0 at the start: the torque times u */
    assert_int_equal(dose_set_motor(m, NULL, NULL), DOSE_OK);
    assert_int_equal(dose_set_motor_table(m, NULL, NULL, 0), DOSE_OK);
    dose_model_free(m);
}

/* ---- a hook's failure says where the integrator asked ------------------------------------- */

static double kloss_below_200(double omega_m, void *user)
{
    double *fastest = user;
    if (omega_m > *fastest) *fastest = omega_m;
    return omega_m > 200.0 ? (double)NAN : kloss(omega_m);
}

/* The shaft of the default hydraulic design never turns faster than 157 rad/s; the stiff
 * method's trial stages ask for more, and the failure there says so, with the time. */
static void test_a_hook_failure_names_time_and_trial_stage(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    double fastest = 0.0;
    assert_int_equal(dose_set_motor(m, kloss_below_200, &fastest), DOSE_OK);
    dose_cycle_t c = new_cycle();
    int rc = DOSE_OK;
    for (int i = 0; i < 3 && rc == DOSE_OK; i++) rc = dose_run_cycle(m, &c);
    print_message("%s\n", dose_last_error(m));
    assert_int_equal(rc, DOSE_ECALLBACK);
    assert_true(fastest > 200.0);
    assert_non_null(strstr(dose_last_error(m), "motor hook returned a non-finite torque at motor speed "));
    assert_non_null(strstr(dose_last_error(m), " rad/s, t = "));
    assert_non_null(strstr(dose_last_error(m), " s: a trial stage of the integrator"));
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_true(s.omega < 160.0); /* the last good point: a point of the solution */
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cam_table_of_poly5_reproduces_poly5),
        cmocka_unit_test(test_cam_table_spline_is_consistent_and_continuous),
        cmocka_unit_test(test_cam_table_phases_from_rows),
        cmocka_unit_test(test_cam_table_errors_name_the_row),
        cmocka_unit_test(test_constant_motor_table_equals_constant_hook),
        cmocka_unit_test(test_motor_table_of_kloss_reproduces_kloss),
        cmocka_unit_test(test_motor_table_is_monotone_c1_and_held_outside),
        cmocka_unit_test(test_motor_table_errors_and_rules),
        cmocka_unit_test(test_a_hook_failure_names_time_and_trial_stage),
    };
    return cmocka_run_group_tests_name("model_tables", tests, NULL, NULL);
}
