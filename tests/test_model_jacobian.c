/* The analytic Jacobians of both drives (src/model/drives/hydraulic_jacobian.c, cam_jacobian.c) against central differences of the
 * right-hand side, at many states in every mode, phase, direction and valve state; the valves'
 * entries near their kink; the stiff method's use of them. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

#include "model/drives/cam.h"
#include "model/drives/hydraulic.h"
#include "model/model_internal.h"

#define PI 3.14159265358979323846
#define N_MAX DOSE_MODEL_MAX_STATES

/* Central differences of the drive's right-hand side, column j with step 1e-6 of the state's
 * typical size (the model's own scales) or of |y_j| if larger. */
static void difference_jacobian(dose_model_t *m, const double *y, double *jac)
{
    const size_t n = m->ops->n_states;
    double scale[N_MAX], yp[N_MAX], fp[N_MAX], fm[N_MAX];
    m->ops->state_scales(m, scale);
    for (size_t j = 0; j < n; j++) {
        memcpy(yp, y, n * sizeof *yp);
        double h = 1e-6 * fmax(fabs(y[j]), scale[j]);
        yp[j] = y[j] + h;
        assert_int_equal(m->ops->rhs(0.0, yp, fp, m), 0);
        yp[j] = y[j] - h;
        assert_int_equal(m->ops->rhs(0.0, yp, fm, m), 0);
        for (size_t i = 0; i < n; i++) jac[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
    }
}

/* Every entry within 1e-6 relative, or (for entries that are 0 or nearly so) within 1e-8 of the
 * row's size per unit of the column: (|f_i| + sum_k |J_ik| scale_k) / scale_j. */
static int compare_at(dose_model_t *m, const double *y, const char *what)
{
    const size_t n = m->ops->n_states;
    double f[N_MAX], ja[N_MAX * N_MAX], jd[N_MAX * N_MAX], scale[N_MAX];
    m->ops->state_scales(m, scale);
    assert_int_equal(m->ops->rhs(0.0, y, f, m), 0);
    assert_int_equal(m->ops->jacobian(0.0, y, f, ja, m), 0);
    difference_jacobian(m, y, jd);
    /* at rest the hydraulic drive's x and v are constants of the segment: the analytic Jacobian
     * leaves their columns out on purpose (jacobian.c), while the right-hand side still reads them */
    if (m->ops->jacobian == dose_hydraulic_jacobian && m->mode != DOSE_MODE_SLIDE_FWD && m->mode != DOSE_MODE_SLIDE_BWD)
        for (size_t i = 0; i < n; i++) jd[i * n + HYD_X] = jd[i * n + HYD_V] = 0.0;
    for (size_t i = 0; i < n; i++) {
        double row = fabs(f[i]);
        for (size_t k = 0; k < n; k++) row += fabs(ja[i * n + k]) * scale[k];
        for (size_t j = 0; j < n; j++) {
            double a = ja[i * n + j], b = jd[i * n + j];
            double tol = fmax(1e-6 * fmax(fabs(a), fabs(b)), 1e-8 * row / scale[j]);
            if (!isfinite(a) || fabs(a - b) > tol)
                fail_msg("%s: J[%zu][%zu] = %.10g, differences give %.10g (tolerance %.3g)", what, i, j, a, b, tol);
        }
    }
    return 1;
}

/* ---- hydraulic drive ------------------------------------------------------------------------ */

static const int hydraulic_modes[] = {DOSE_MODE_SLIDE_FWD, DOSE_MODE_SLIDE_BWD, DOSE_MODE_STUCK,
                                      DOSE_MODE_AT_BOTTOM, DOSE_MODE_AT_TOP};

/* p_disp: supply valve open, both shut, delivery valve open; p_pow: below and above p0 */
static const double p_disp_values[] = {0.9e5, 1.2e5, 3e6, 6.05e6, 7.5e6};
static const double p_pow_values[] = {0.6e5, 2.5e6, 9e6};

static void hydraulic_states(dose_model_t *m, const char *label)
{
    int count = 0;
    for (size_t k = 0; k < sizeof hydraulic_modes / sizeof hydraulic_modes[0]; k++) {
        int mode = hydraulic_modes[k];
        for (int iu = 0; iu < 3; iu++) {
            m->mode = mode;
            m->u = iu == 0 ? 1.0 : iu == 1 ? 0.0 : 0.4;
            for (size_t a = 0; a < sizeof p_disp_values / sizeof p_disp_values[0]; a++)
                for (size_t b = 0; b < sizeof p_pow_values / sizeof p_pow_values[0]; b++) {
                    double y[HYD_N_STATES] = {0};
                    /* sliding: mostly in the mode's direction, some against it (a step's stages
                     * before the halt is located) */
                    double v = mode == DOSE_MODE_SLIDE_FWD ? (b == 1 ? -0.004 : 0.031)
                               : mode == DOSE_MODE_SLIDE_BWD ? (b == 1 ? 0.003 : -0.047) : 0.0;
                    double x = mode == DOSE_MODE_AT_BOTTOM ? 0.0 : mode == DOSE_MODE_AT_TOP ? 0.02 : 0.0123;
                    y[HYD_PHI] = 3.7 + (double)a, y[HYD_OMEGA] = 40.0 + 30.0 * (double)b - 25.0 * iu;
                    y[HYD_X] = x, y[HYD_V] = v;
                    y[HYD_P_POW] = p_pow_values[b], y[HYD_P_DISP] = p_disp_values[a];
                    y[HYD_V_OUT] = 1e-6, y[HYD_V_IN] = 2e-6, y[HYD_E_MOTOR] = 30.0;
                    char what[160];
                    snprintf(what, sizeof what, "%s: mode %d, u %g, p_disp %g, p_pow %g", label, mode, m->u,
                             y[HYD_P_DISP], y[HYD_P_POW]);
                    count += compare_at(m, y, what);
                }
        }
    }
    assert_int_equal(count, 5 * 3 * 5 * 3);
}

static void test_hydraulic_jacobian_matches_differences(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_non_null(m);
    assert_true(m->ops->jacobian == dose_hydraulic_jacobian);
    hydraulic_states(m, "hydraulic");
    m->thresholds.pressure = 0.06; /* as at rtol 1e-8: nothing here is near a valve's kink */
    hydraulic_states(m, "hydraulic, rtol 1e-8");
    set_or_fail(m, "pump.type", 0.0);
    set_or_fail(m, "gear.ratio", 3.0);
    set_or_fail(m, "gear.efficiency", 0.85);
    set_or_fail(m, "valve.transition_pressure", 2e4); /* the regularized law, near its knee too */
    hydraulic_states(m, "hydraulic, vane pump, gearbox, regularized valves");
    dose_model_free(m);
}

/* The relief valve open (p_pow = 9e6 above a 5e6 relief pressure, 2.5e6 just above a 2.4e6 one)
 * and closed (the other pressures): its entry in the p_pow row, in every mode and for any u. */
static void test_hydraulic_jacobian_with_the_relief_valve_open(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_non_null(m);
    set_or_fail(m, "power.relief_pressure", 5e6);
    set_or_fail(m, "power.relief_conductance", 3e-8);
    double y[HYD_N_STATES] = {0, 100.0, 0.02, 0, 9e6, 1.2e5, 0, 0, 0}, f[HYD_N_STATES];
    m->mode = DOSE_MODE_AT_TOP, m->u = 1.0;
    assert_int_equal(m->ops->rhs(0.0, y, f, m), 0);
    /* the relief flow is in the pressure's derivative: G sqrt(4e6) = 6e-5 against g2 omega */
    double g2 = 0.010 * 0.0015 * 0.0015 * 10 * 0.9, cap = m->derived.A1 * 0.02 + 2e-5;
    double k1 = (1.0 + 0.040 * 1.5e9 / (0.006 * 2.0e11)) / 1.5e9;
    assert_close(f[HYD_P_POW], (g2 * 100.0 - 3e-8 * 2e3) / (k1 * cap), 1e-12);
    hydraulic_states(m, "hydraulic, relief valve at 5 MPa");
    set_or_fail(m, "power.relief_pressure", 2.4e6);
    hydraulic_states(m, "hydraulic, relief valve at 2.4 MPa");
    dose_model_free(m);
}

/* A user motor characteristic, differentiated by central differences inside the Jacobian. */
static double cubic_motor(double omega_m, void *user)
{
    (void)user;
    double s = 1.0 - omega_m / 157.0;
    return 9.0 * s - 4.0 * s * s * s + 0.5;
}

static void test_hydraulic_jacobian_with_motor_hook(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_set_motor(m, cubic_motor, NULL), DOSE_OK);
    hydraulic_states(m, "hydraulic, motor hook");
    dose_model_free(m);
}

/* ---- cam drive ------------------------------------------------------------------------------ */

/* A user cam law: a smooth rise and return (not a built-in one), s in [0, 0.015]. */
static int user_cam(double phi, double s[3], void *user)
{
    (void)user;
    const double a = 0.0075;
    s[0] = a * (1.0 - cos(phi)) + 0.001 * sin(2.0 * phi) * sin(phi);
    s[1] = a * sin(phi) + 0.001 * (2.0 * cos(2.0 * phi) * sin(phi) + sin(2.0 * phi) * cos(phi));
    s[2] = a * cos(phi) + 0.001 * (-5.0 * sin(2.0 * phi) * sin(phi) + 4.0 * cos(2.0 * phi) * cos(phi));
    return 0;
}

/* States at fractions of every phase, turning forward and backward, with each valve state. */
static int cam_states(dose_model_t *m, const char *label)
{
    int count = 0;
    const double fractions[] = {0.07, 0.31, 0.5, 0.77, 0.95};
    const double omegas[] = {10.4, -3.1, 0.9};
    for (int phase = 0; phase < 4; phase++) {
        if (cam_data(m)->phase_length[phase] <= 0.0) continue;
        for (size_t f = 0; f < sizeof fractions / sizeof fractions[0]; f++)
            for (size_t w = 0; w < sizeof omegas / sizeof omegas[0]; w++)
                for (size_t a = 0; a < sizeof p_disp_values / sizeof p_disp_values[0]; a++) {
                    double phi = cam_data(m)->phase_start[phase] + fractions[f] * cam_data(m)->phase_length[phase];
                    m->plant.phi = phi, m->plant.omega = omegas[w], m->plant.p_disp = p_disp_values[a];
                    dose_cam_locate_phase(m, phi, omegas[w] > 0.0 ? 1 : -1);
                    assert_int_equal(cam_data(m)->phase, phase);
                    m->ops->begin_segment(m); /* direction and friction sign of the segment */
                    double y[CAM_N_STATES];
                    m->ops->pack(m, y);
                    char what[160];
                    snprintf(what, sizeof what, "%s: phase %d at %.2f, omega %g, p_disp %g", label, phase,
                             fractions[f], omegas[w], p_disp_values[a]);
                    count += compare_at(m, y, what);
                }
    }
    return count;
}

static void test_cam_jacobian_matches_differences(void **state)
{
    (void)state;
    const int laws[] = {CAM_POLY7, CAM_POLY5, CAM_CYCLOIDAL, CAM_HARMONIC};
    for (size_t k = 0; k < 4; k++) {
        dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
        assert_true(m->ops->jacobian == dose_cam_jacobian);
        set_or_fail(m, "cam.law", laws[k]);
        /* all four phases present */
        set_or_fail(m, "cam.rise", 2.4);
        set_or_fail(m, "cam.dwell_top", 0.6);
        set_or_fail(m, "cam.return", 2.6);
        set_or_fail(m, "cam.dwell_bottom", 2.0 * PI - 5.6);
        char label[40];
        snprintf(label, sizeof label, "cam law %d", laws[k]);
        assert_int_equal(cam_states(m, label), 4 * 5 * 3 * 5);
        m->u = 0.35; /* a partial motor torque (dose_step) */
        m->thresholds.pressure = 0.06;
        assert_int_equal(cam_states(m, label), 4 * 5 * 3 * 5);
        dose_model_free(m);
    }
}

static void test_cam_jacobian_with_hooks(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    set_or_fail(m, "cam.law", CAM_USER);
    assert_int_equal(dose_set_cam(m, user_cam, NULL), DOSE_OK);
    assert_int_equal(dose_set_motor(m, cubic_motor, NULL), DOSE_OK);
    assert_int_equal(cam_states(m, "cam, user law and motor"), 2 * 5 * 3 * 5);
    set_or_fail(m, "valve.transition_pressure", 5e3);
    assert_int_equal(cam_states(m, "cam, user law, regularized valves"), 2 * 5 * 3 * 5);
    dose_model_free(m);
}

/* Tabulated laws (cam_table.c, motor_table.c): the spline's third derivative (piecewise
 * constant) and the monotone cubic's slope enter the Jacobian analytically. The table: poly5
 * rises and returns of 2.4 and 2.6 rad with dwells between, about every 5 degrees; the motor: a
 * falling curve of 12 rows. */
static double table_phi[73], table_lift[73], table_work[3 * 73];
static const double table_w[] = {0, 21.5, 52.3, 91, 118, 135, 145, 150, 154, 157.08, 165, 180}; /* no row at a state of hydraulic_states */
static const double table_tq[] = {4.1, 4.3, 4.9, 5.6, 5.7, 5.0, 3.6, 2.4, 1.1, 0.0, -2.0, -4.0};

static double table_poly5(double tau) { return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau); }

static void test_jacobian_with_tables(void **state)
{
    (void)state;
    const double rise = 2.4, dwell = 0.6, ret = 2.6, L = 0.02;
    for (int k = 0; k < 73; k++) {
        /* rows off a regular grid, so that no state of cam_states falls on a row, where the
         * differences would straddle a jump of the third derivative */
        double phi = 2.0 * PI * k / 72.0 + (k % 72 ? 0.013 * sin(3.0 * k) : 0.0), s = 0;
        table_phi[k] = phi;
        if (phi < rise) s = table_poly5(phi / rise);
        else if (phi < rise + dwell) s = 1;
        else if (phi < rise + dwell + ret) s = 1 - table_poly5((phi - rise - dwell) / ret);
        table_lift[k] = L * s;
    }
    table_lift[72] = table_lift[0];
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    set_or_fail(m, "cam.law", 5);
    assert_int_equal(dose_set_cam_table(m, table_phi, table_lift, 73, table_work, 3 * 73), DOSE_OK);
    assert_int_equal(dose_set_motor_table(m, table_w, table_tq, 12), DOSE_OK);
    m->u = 0.7;
    assert_int_equal(cam_states(m, "cam, tables"), 4 * 5 * 3 * 5);
    dose_model_free(m);
    m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_set_motor_table(m, table_w, table_tq, 12), DOSE_OK);
    hydraulic_states(m, "hydraulic, motor table");
    dose_model_free(m);
}

/* ---- the valves near their kink ------------------------------------------------------------- */

/* A cam state in the rise with the chamber at p_disp; the Jacobian and right-hand side there. */
static void cam_at(dose_model_t *m, double fraction, double p_disp, double *y, double *f, double *jac)
{
    double phi = fraction * cam_data(m)->phase_length[CAM_PHASE_RISE];
    m->plant.phi = phi, m->plant.omega = 10.4, m->plant.p_disp = p_disp;
    dose_cam_locate_phase(m, phi, 1);
    m->ops->begin_segment(m);
    m->ops->pack(m, y);
    assert_int_equal(m->ops->rhs(0.0, y, f, m), 0);
    assert_int_equal(m->ops->jacobian(0.0, y, f, jac, m), 0);
}

static void test_valve_entries_near_the_kink(void **state)
{
    (void)state;
    enum { N = CAM_N_STATES };
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    const double pp = get_or_fail(m, "line.delivery_pressure"), g = get_or_fail(m, "valve.delivery_conductance");
    const double tol = 0.06;
    double y[N], f[N], jac[N * N], lift[3];
    m->thresholds.pressure = tol;

    /* the rise's end: the plunger asks a small flow q_eq = A2 v of the delivery valve */
    const double fraction = 0.977;
    cam_at(m, fraction, pp, y, f, jac);
    assert_int_equal(dose_cam_profile(m, y[CAM_PHI], lift), 0);
    double q_eq = m->derived.A2 * lift[1] * y[CAM_OMEGA], dp_eq = (q_eq / g) * (q_eq / g);
    assert_true(dp_eq > tol && dp_eq < 10.0 * tol); /* resolved, but within the band of the kink */

    /* exactly at the kink and on the closed side within the band: the chord to the equilibrium */
    const double dps[] = {0.0, -0.2, -0.5};
    for (size_t k = 0; k < 3; k++) {
        cam_at(m, fraction, pp + dps[k], y, f, jac);
        assert_close(jac[CAM_V_OUT * N + CAM_P_DISP], q_eq / (dp_eq - dps[k]), 1e-9);
    }
    /* closed beyond the band: the exact derivative, 0 */
    cam_at(m, fraction, pp - 1.0, y, f, jac);
    assert_true(jac[CAM_V_OUT * N + CAM_P_DISP] == 0.0);
    /* open near the resolved equilibrium: the exact tangent G / (2 sqrt(dp)) */
    cam_at(m, fraction, pp + 0.5, y, f, jac);
    assert_close(jac[CAM_V_OUT * N + CAM_P_DISP], 0.5 * g / sqrt(0.5), 1e-12);
    /* the same slope in the chamber's row: A2 v - Q1 + Q2 is a linear invariant with V_out */
    double cap = m->derived.K2 * (m->params.dispenser.dead_volume + m->derived.A2 * (m->params.plunger_stroke - lift[0]));
    assert_close(-jac[CAM_P_DISP * N + CAM_P_DISP] * cap, jac[CAM_V_OUT * N + CAM_P_DISP], 1e-12);

    /* an unresolved equilibrium (the plunger nearly at rest): the chord from the open side too */
    const double fraction_end = 0.99995;
    cam_at(m, fraction_end, pp, y, f, jac);
    assert_int_equal(dose_cam_profile(m, y[CAM_PHI], lift), 0);
    q_eq = m->derived.A2 * lift[1] * y[CAM_OMEGA], dp_eq = (q_eq / g) * (q_eq / g);
    assert_true(q_eq > 0.0 && dp_eq < tol);
    cam_at(m, fraction_end, pp + 0.3, y, f, jac);
    assert_close(jac[CAM_V_OUT * N + CAM_P_DISP], g / (sqrt(0.3) + sqrt(dp_eq)), 1e-9);

    /* the plunger drawing back (return phase): within the band the valve is seen closed */
    double phi = cam_data(m)->phase_start[CAM_PHASE_RETURN] + 0.3 * cam_data(m)->phase_length[CAM_PHASE_RETURN];
    m->plant.phi = phi, m->plant.omega = 10.4, m->plant.p_disp = pp + 0.3;
    dose_cam_locate_phase(m, phi, 1);
    m->ops->begin_segment(m);
    m->ops->pack(m, y);
    assert_int_equal(m->ops->rhs(0.0, y, f, m), 0);
    assert_int_equal(m->ops->jacobian(0.0, y, f, jac, m), 0);
    assert_true(jac[CAM_V_OUT * N + CAM_P_DISP] == 0.0 && jac[CAM_P_DISP * N + CAM_P_DISP] == 0.0);

    /* without a tolerance (outside a run) every entry is the exact derivative, and finite even an
     * ulp above the kink */
    m->thresholds.pressure = 0.0;
    cam_at(m, fraction, nextafter(pp, 2.0 * pp), y, f, jac);
    for (size_t i = 0; i < N * N; i++) assert_true(isfinite(jac[i]));
    assert_true(jac[CAM_V_OUT * N + CAM_P_DISP] > 0.0);
    dose_model_free(m);
}

/* ---- failures and use ----------------------------------------------------------------------- */

static double broken_motor(double omega_m, void *user)
{
    (void)user;
    return omega_m > 10.0 ? (double)NAN : 1.0;
}

static void test_jacobian_reports_a_failing_hook(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_set_motor(m, broken_motor, NULL), DOSE_OK);
    double y[HYD_N_STATES] = {0}, f[HYD_N_STATES] = {0}, jac[HYD_N_STATES * HYD_N_STATES];
    y[HYD_OMEGA] = 100.0, y[HYD_P_POW] = 1e5, y[HYD_P_DISP] = 1.5e5;
    m->u = 1.0;
    assert_true(dose_hydraulic_jacobian(0.0, y, f, jac, m) < 0);
    assert_non_null(strstr(dose_last_error(m), "motor hook"));
    dose_model_free(m);
}

/* The stiff method uses the analytic Jacobian: no right-hand sides for its columns (6 stages and
 * one time difference per accepted step, 5 per rejected one, against n + 1 more with differences). */
static void test_stiff_runs_use_the_analytic_jacobian(void **state)
{
    (void)state;
    const int drives[] = {DOSE_DRIVE_CAM, DOSE_DRIVE_HYDRAULIC};
    for (size_t k = 0; k < 2; k++) {
        dose_model_t *m = dose_model_new(drives[k]);
        set_or_fail(m, "solver.method", 2.0);
        set_or_fail(m, "solver.rtol", 1e-6);
        dose_cycle_t c = new_cycle();
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        assert_true(c.njac > 0);
        assert_true(c.nfev < 8 * (c.nsteps + c.nrejected) + 50);
        dose_model_free(m);
    }
}

/* The stages of a step that crosses a phase end evaluate the law past it: there the cam's own
 * law holds (the phase the angle falls in), not the segment's polynomial continued, in either
 * direction of turning. */
static void test_cam_law_past_the_phase_end_is_the_next_phase(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    const double pi = 3.14159265358979323846, rise = pi - 0.5, stroke = get_or_fail(m, "plunger.stroke");
    set_or_fail(m, "cam.rise", rise);
    set_or_fail(m, "cam.dwell_top", 0.5);
    double s[3], want[3];
    /* in the rise, turning forward: past its end the dwell at the top, then the return */
    dose_cam_locate_phase(m, 0.3, 1);
    assert_int_equal(cam_data(m)->phase, CAM_PHASE_RISE);
    assert_int_equal(dose_cam_profile(m, rise + 0.2, s), 0);
    assert_true(s[0] == stroke && s[1] == 0.0 && s[2] == 0.0);
    assert_int_equal(dose_cam_profile(m, rise + 0.6, s), 0);
    dose_cam_phase_profile(CAM_POLY7, CAM_PHASE_RETURN, stroke, pi, 0.1 / pi, want);
    for (int k = 0; k < 3; k++) assert_close(s[k], want[k], 1e-12);
    /* the continued rise polynomial would have the plunger elsewhere */
    dose_cam_phase_profile(CAM_POLY7, CAM_PHASE_RISE, stroke, rise, 1.0 + 0.6 / rise, want);
    assert_true(fabs(want[0] - s[0]) > 1e-3 * stroke);
    /* inside the phase nothing changes */
    assert_int_equal(dose_cam_profile(m, 1.0, s), 0);
    dose_cam_phase_profile(CAM_POLY7, CAM_PHASE_RISE, stroke, rise, 1.0 / rise, want);
    for (int k = 0; k < 3; k++) assert_true(s[k] == want[k]);
    /* in the return, turning backward: before its start the dwell, then the rise */
    dose_cam_locate_phase(m, pi + 0.3, -1);
    assert_int_equal(cam_data(m)->phase, CAM_PHASE_RETURN);
    assert_int_equal(dose_cam_profile(m, rise + 0.1, s), 0);
    assert_true(s[0] == stroke && s[1] == 0.0 && s[2] == 0.0);
    assert_int_equal(dose_cam_profile(m, rise - 0.2, s), 0);
    dose_cam_phase_profile(CAM_POLY7, CAM_PHASE_RISE, stroke, rise, (rise - 0.2) / rise, want);
    for (int k = 0; k < 3; k++) assert_close(s[k], want[k], 1e-12);
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hydraulic_jacobian_matches_differences),
        cmocka_unit_test(test_hydraulic_jacobian_with_the_relief_valve_open),
        cmocka_unit_test(test_hydraulic_jacobian_with_motor_hook),
        cmocka_unit_test(test_cam_jacobian_matches_differences),
        cmocka_unit_test(test_cam_jacobian_with_hooks),
        cmocka_unit_test(test_jacobian_with_tables),
        cmocka_unit_test(test_valve_entries_near_the_kink),
        cmocka_unit_test(test_cam_law_past_the_phase_end_is_the_next_phase),
        cmocka_unit_test(test_jacobian_reports_a_failing_hook),
        cmocka_unit_test(test_stiff_runs_use_the_analytic_jacobian),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
