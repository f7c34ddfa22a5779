/* The plunger's hybrid modes, stalls, cavitation, and the stepping API. */
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

#define PI 3.14159265358979323846

/* A hydraulic model held mid-stroke with a driving force P = fraction * breakaway force. The shaft
 * is made so heavy that the pump does not move in the test's time, and unloading is off, so the
 * pressures stay where they were put. */
static dose_model_t *held_mid_stroke(double fraction)
{
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    set_or_fail(m, "shaft.inertia", 1e9);
    set_or_fail(m, "pump.unload_conductance", 0.0);
    double d_pow = get_or_fail(m, "power.bore"), r_pow = get_or_fail(m, "power.rod");
    double d = get_or_fail(m, "dispenser.bore"), r = get_or_fail(m, "dispenser.rod");
    double a1 = PI * d_pow * d_pow / 4, a2 = PI * d * d / 4, a3 = PI * (d_pow * d_pow - r_pow * r_pow) / 4;
    double a4 = PI * (d * d - r * r) / 4;
    double p_disp = 3e6, x = 0.01, p7 = 1e5, p8 = 1e5;
    double spring = get_or_fail(m, "spring.rate") * (get_or_fail(m, "spring.preload") + x);
    double fp = get_or_fail(m, "power.seal_friction") * get_or_fail(m, "power.seal_height");
    double fd = get_or_fail(m, "dispenser.seal_friction") * get_or_fail(m, "dispenser.seal_height");
    /* breakaway = F0 + B5 p_pow + B6 p_disp + B7 p7 + B8 p8; P = a1 p_pow - rest; solve P = k*F(p_pow) */
    double b5 = PI * fp * d_pow / 2, b6 = PI * fd * d / 2, b7 = PI * fp * (d_pow + r_pow) / 2, b8 = PI * fd * (d + r) / 2;
    double rest = a2 * p_disp + a3 * p7 - a4 * p8 + spring;
    double base = 20.0 + b6 * p_disp + b7 * p7 + b8 * p8;
    double p_pow = (rest + fraction * base) / (a1 - fraction * b5);
    /* delivery valve shut (p_disp below p_press), supply valve shut (above p_supply) */
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    s.x = x, s.v = 0.0, s.mode = DOSE_MODE_STUCK, s.p_pow = p_pow, s.p_disp = p_disp, s.omega = 0.0;
    assert_int_equal(dose_set_state(m, &s), DOSE_OK);
    return m;
}

static void test_plunger_stays_stuck_below_breakaway(void **state)
{
    (void)state;
    dose_model_t *m = held_mid_stroke(0.9);
    assert_int_equal(dose_step(m, 0.05, 0.0), DOSE_OK);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_int_equal(s.mode, DOSE_MODE_STUCK);
    assert_true(s.x == 0.01 && s.v == 0.0);
    dose_model_free(m);

    m = held_mid_stroke(1.1);
    assert_int_equal(dose_step(m, 0.001, 0.0), DOSE_OK);
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_true(s.x > 0.01);
    assert_true(s.mode == DOSE_MODE_SLIDE_FWD || s.mode == DOSE_MODE_STUCK);
    dose_model_free(m);

    m = held_mid_stroke(-1.1); /* pulled back harder than friction holds */
    assert_int_equal(dose_step(m, 0.001, 0.0), DOSE_OK);
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_true(s.x < 0.01);
    dose_model_free(m);
}

static void test_stall_returns_partial_figures_and_keeps_model_usable(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    set_or_fail(m, "line.delivery_pressure", 1.5e8); /* beyond what the drive's pressure can push */
    set_or_fail(m, "cycle.t_max", 0.3);
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_ESTALL);
    assert_true(c.flags & DOSE_FLAG_STALLED);
    assert_non_null(strstr(dose_last_error(m), "cycle.t_max"));
    assert_close(c.duration, 0.3, 1e-12);
    assert_true(c.nsteps > 0 && c.p_pow_max > 1e6);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_close(s.t, 0.3, 1e-12);
    /* the model goes on: with a reachable pressure the next cycle completes */
    set_or_fail(m, "line.delivery_pressure", 6e6);
    set_or_fail(m, "cycle.t_max", 10.0);
    c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    assert_true(c.v_delivered > 5e-6);
    dose_model_free(m);
}

/* The cam drive's shaft at rest: its torques from the parameters (the fixtures' follower forces),
 * so that the library's stick/slip decision is checked against an independent sum. */
typedef struct cam_rest {
    double slope;        /* s'(phi), m/rad, by central difference of the lift */
    double drive_torque; /* u = 1 at omega = 0, on the driven shaft, N*m */
    double torque;       /* u * drive + s' P: what turns the shaft forward, friction left out */
    double held;         /* |s'| F_fric(0): the most static friction holds */
} cam_rest_t;

static dose_sample_t sample_of(const dose_model_t *m)
{
    dose_sample_t q;
    memset(&q, 0, sizeof q);
    q.size = sizeof q;
    assert_int_equal(dose_get_sample(m, &q), DOSE_OK);
    return q;
}

static double lift_at(dose_model_t *scratch, double phi)
{
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(scratch, &s), DOSE_OK);
    s.phi = phi, s.omega = 0.0;
    assert_int_equal(dose_set_state(scratch, &s), DOSE_OK);
    assert_int_equal(dose_get_state(scratch, &s), DOSE_OK);
    return s.x;
}

static cam_rest_t cam_at_rest(const dose_model_t *m, double phi, double x, double p_disp, double u)
{
    dose_model_t *scratch = dose_model_new(DOSE_DRIVE_CAM);
    assert_non_null(scratch);
    cam_rest_t r;
    double h = 1e-6;
    r.slope = (lift_at(scratch, phi + h) - lift_at(scratch, phi - h)) / (2 * h);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(scratch, &s), DOSE_OK);
    s.phi = phi, s.omega = 0.0, s.u = 1.0;
    assert_int_equal(dose_set_state(scratch, &s), DOSE_OK);
    r.drive_torque = sample_of(scratch).drive_torque;
    dose_model_free(scratch);

    /* the plunger's driving force P is the follower's load with the sign turned */
    r.torque = u * r.drive_torque - r.slope * follower_load_force(m, x, p_disp);
    r.held = fabs(r.slope) * follower_friction_force(m, 0.0, p_disp);
    return r;
}

/* Against a consumer pressure its motor cannot overcome the cam stops mid-rise, rolls back and
 * comes to rest held by friction. Each passage of omega through zero used to restart the
 * integration with friction's sign flipped, the restarts piling up at one instant until
 * solver.max_steps (1e7 by default). */
static void test_cam_stalls_at_rest_against_an_unreachable_pressure(void **state)
{
    (void)state;
    static const double methods[] = {DOSE_METHOD_RODAS5P, DOSE_METHOD_RODAS4, DOSE_METHOD_DOPRI5};
    double x_stuck[3];
    for (int k = 0; k < 3; k++) {
        dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
        set_or_fail(m, "line.delivery_pressure", 1.9e7);
        set_or_fail(m, "cycle.t_max", 2.0);
        set_or_fail(m, "solver.max_steps", 1e5);
        set_or_fail(m, "solver.method", methods[k]);
        dose_cycle_t c = new_cycle();
        assert_int_equal(dose_run_cycle(m, &c), DOSE_ESTALL);
        assert_true(c.flags & DOSE_FLAG_STALLED);
        assert_true(c.omega_min < 0.0); /* it rolled back before it stuck */
        dose_state_t s = new_state();
        assert_int_equal(dose_get_state(m, &s), DOSE_OK);
        assert_int_equal(s.mode, DOSE_MODE_STUCK);
        assert_true(s.omega == 0.0 && s.v == 0.0);
        cam_rest_t r = cam_at_rest(m, s.phi, s.x, s.p_disp, 1.0);
        assert_true(r.slope > 0.0 && fabs(r.torque) <= r.held);
        dose_sample_t q = sample_of(m);
        assert_close(q.load_torque, q.drive_torque, 1e-12); /* held: friction balances the drive */
        x_stuck[k] = s.x;

        /* it stays put, and once the consumer's pressure is within reach the cycle goes on */
        assert_int_equal(dose_step(m, 1.0, 1.0), DOSE_OK);
        dose_state_t after = new_state();
        assert_int_equal(dose_get_state(m, &after), DOSE_OK);
        assert_true(after.phi == s.phi && after.p_disp == s.p_disp && after.mode == DOSE_MODE_STUCK);
        /* (not DOPRI5: its step held by stability, that cycle would take over 1e5 steps) */
        if (methods[k] != DOSE_METHOD_DOPRI5) {
            set_or_fail(m, "line.delivery_pressure", 6e6);
            c = new_cycle();
            assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
            assert_true(c.v_delivered > 0.0);
        }
        dose_model_free(m);
    }
    assert_close(x_stuck[1], x_stuck[0], 2e-5);
    assert_close(x_stuck[2], x_stuck[0], 2e-5);
}

/* The cam shaft put at rest mid-rise, valves shut, with a drive torque that leaves the net torque
 * at fraction * what static friction holds. */
static dose_model_t *cam_resting_mid_rise(double fraction, double omega, double *u, double *phi)
{
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    dose_model_t *scratch = dose_model_new(DOSE_DRIVE_CAM);
    double half = 0.5 * get_or_fail(m, "plunger.stroke");
    *phi = 0.0;
    while (lift_at(scratch, *phi) < half) *phi += 1e-3; /* the rise begins at phi = 0 */
    dose_model_free(scratch);
    double p_disp = 3e6; /* between supply (0.15 MPa) and delivery (6 MPa): both valves shut */
    double x = lift_at(m, *phi);
    cam_rest_t r = cam_at_rest(m, *phi, x, p_disp, 0.0);
    *u = (fraction * r.held - r.torque) / r.drive_torque;
    assert_true(*u >= 0.0 && *u <= 1.0);
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    s.phi = *phi, s.omega = omega, s.p_disp = p_disp, s.u = *u;
    assert_int_equal(dose_set_state(m, &s), DOSE_OK);
    return m;
}

static void test_cam_shaft_sticks_within_static_friction_and_breaks_away_beyond(void **state)
{
    (void)state;
    static const double fractions[] = {0.9, -0.9, 1.1, -1.1};
    for (int k = 0; k < 4; k++) {
        double u, phi;
        dose_model_t *m = cam_resting_mid_rise(fractions[k], 0.0, &u, &phi);
        assert_int_equal(dose_step(m, 0.01, u), DOSE_OK);
        dose_state_t s = new_state();
        assert_int_equal(dose_get_state(m, &s), DOSE_OK);
        if (fabs(fractions[k]) < 1.0) {
            assert_true(s.phi == phi && s.omega == 0.0 && s.p_disp == 3e6);
            assert_int_equal(s.mode, DOSE_MODE_STUCK);
        } else {
            assert_true(fractions[k] > 0 ? s.phi > phi : s.phi < phi);
            assert_int_equal(s.mode, fractions[k] > 0 ? DOSE_MODE_SLIDE_FWD : DOSE_MODE_SLIDE_BWD);
        }
        dose_model_free(m);
    }
}

typedef struct halts {
    int n, n_samples;
    double t[64];
    int mode_after[64]; /* the mode the shaft turns on in from each halt */
} halts_t;

static int record_halts(const dose_sample_t *s, void *user)
{
    halts_t *h = user;
    if (h->n_samples++ > 0 && s->omega == 0.0 && h->n < 64) {
        h->t[h->n] = s->t;
        h->mode_after[h->n++] = s->mode;
    }
    return 0;
}

/* Turned forward against a torque beyond what friction holds, the shaft stops and turns back,
 * the liquid in the shut chamber springs it forward again, and so on: each reversal one halt at
 * one instant, no rocking about omega = 0 piling events up there. */
static void test_cam_shaft_reverses_without_chatter(void **state)
{
    (void)state;
    double u, phi;
    dose_model_t *m = cam_resting_mid_rise(-1.5, 0.5, &u, &phi);
    halts_t h;
    memset(&h, 0, sizeof h);
    assert_int_equal(dose_set_observer(m, record_halts, &h, 0.0), DOSE_OK);
    assert_int_equal(dose_step(m, 0.05, u), DOSE_OK);
    assert_true(h.n >= 2 && h.n <= 10);
    for (int k = 0; k < h.n; k++) {
        assert_int_equal(h.mode_after[k], k % 2 == 0 ? DOSE_MODE_SLIDE_BWD : DOSE_MODE_SLIDE_FWD);
        if (k > 0) assert_true(h.t[k] - h.t[k - 1] > 1e-3);
    }
    dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
    assert_int_equal(dose_get_stats(m, &st), DOSE_OK);
    assert_true(st.nsteps < 1000);
    dose_model_free(m);
}

static void test_cavitation_is_flagged_with_a_small_supply_valve(void **state)
{
    (void)state;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *m = dose_model_new(drive);
        dose_cycle_t c;
        run_cycles(m, 1, &c);
        assert_int_equal(c.flags & DOSE_FLAG_CAVITATION, 0);
        set_or_fail(m, "valve.supply_conductance", 2e-8);
        c = new_cycle();
        int rc = dose_run_cycle(m, &c);
        assert_true(rc == DOSE_OK || rc == DOSE_ESTALL);
        assert_true(c.flags & DOSE_FLAG_CAVITATION);
        assert_true(c.p_disp_min < get_or_fail(m, "liquid.vapor_pressure"));
        dose_model_free(m);
    }
}

/* A controller ticking dose_step every millisecond with the built-in controller's schedule. */
static void test_step_reproduces_run_cycle(void **state)
{
    (void)state;
    dose_model_t *reference = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(reference, &c), DOSE_OK);

    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_state_t s = new_state();
    double u = 1.0, tick = 1e-3;
    int reached_top = 0, ticks = 0;
    for (; ticks < 5000; ticks++) {
        assert_int_equal(dose_step(m, tick, u), DOSE_OK);
        assert_int_equal(dose_get_state(m, &s), DOSE_OK);
        if (!reached_top && s.mode == DOSE_MODE_AT_TOP) reached_top = 1, u = 0.0;
        if (reached_top && s.mode == DOSE_MODE_AT_BOTTOM) break;
    }
    assert_true(reached_top);
    assert_close(s.t, (ticks + 1) * tick, 1e-9);
    assert_true(fabs(s.t - c.duration) <= 2 * tick);
    assert_close(s.v_out, c.v_delivered, 2e-3);
    assert_close(s.v_in, c.v_intake, 2e-3);
    dose_model_free(m);
    dose_model_free(reference);
}

/* A cycle's figures do not depend on the totals run before it: the same cycle from a state whose
 * shaft angle has turned 1000 more revolutions and whose V_out, V_in and E_m hold 2000 more doses'
 * worth (as after a long run) gives the same figures, for both drives and the stiff default.
 * (Integrated as totals, rtol would apply to them: 1.25e-2 m^3 against a dose of 6e-6.) The
 * state is taken inside a stroke, away from the cam's phase boundaries; the figures agree to a
 * third of rtol, the angle's round-off at 6e3 rad changing a step here and there (1.7e-7 seen on
 * the cam's intake; totals integrated as totals would be off by about 2000 rtol). */
static void test_cycle_does_not_depend_on_the_totals_before_it(void **state)
{
    (void)state;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_cycle_t fresh = new_cycle(), late = new_cycle();
        dose_model_t *m = dose_model_new(drive), *n = dose_model_new(drive);
        dose_state_t s = new_state();
        assert_int_equal(dose_step(m, 0.1, 1.0), DOSE_OK);
        assert_int_equal(dose_get_state(m, &s), DOSE_OK);
        assert_int_equal(dose_run_cycle(m, &fresh), DOSE_OK);
        s.phi += 2000.0 * PI, s.v_out += 1.25e-2, s.v_in += 1.25e-2, s.e_motor += 1e5;
        assert_int_equal(dose_set_state(n, &s), DOSE_OK);
        assert_int_equal(dose_run_cycle(n, &late), DOSE_OK);
        assert_close(late.duration, fresh.duration, 3e-7);
        assert_close(late.v_delivered, fresh.v_delivered, 3e-7);
        assert_close(late.v_intake, fresh.v_intake, 3e-7);
        assert_close(late.e_motor, fresh.e_motor, 3e-7);
        assert_close(late.p_disp_max, fresh.p_disp_max, 3e-7);
        dose_model_free(m);
        dose_model_free(n);
    }
}

static void test_state_round_trip_and_validation(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_step(m, 0.2, 1.0), DOSE_OK);
    dose_state_t a = new_state(), b = new_state();
    assert_int_equal(dose_get_state(m, &a), DOSE_OK);
    assert_int_equal(dose_set_state(m, &a), DOSE_OK);
    assert_int_equal(dose_get_state(m, &b), DOSE_OK);
    assert_memory_equal(&a, &b, sizeof a);

    dose_state_t bad = a;
    bad.x = 1.0;
    assert_int_equal(dose_set_state(m, &bad), DOSE_ERANGE);
    assert_non_null(strstr(dose_last_error(m), "plunger.stroke"));
    bad = a, bad.p_disp = (double)NAN;
    assert_int_equal(dose_set_state(m, &bad), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "p_disp"));
    bad = a, bad.mode = 42;
    assert_int_equal(dose_set_state(m, &bad), DOSE_EINVAL);
    bad = a, bad.mode = DOSE_MODE_AT_TOP;
    assert_int_equal(dose_set_state(m, &bad), DOSE_EINVAL);
    bad = a, bad.size = 4;
    assert_int_equal(dose_set_state(m, &bad), DOSE_EINVAL);
    assert_int_equal(dose_get_state(m, &b), DOSE_OK);
    assert_memory_equal(&a, &b, sizeof a);

    assert_int_equal(dose_step(m, -1.0, 1.0), DOSE_EINVAL);
    assert_int_equal(dose_step(m, (double)NAN, 1.0), DOSE_EINVAL);
    assert_int_equal(dose_step(m, 1e-3, 1.5), DOSE_ERANGE);
    assert_non_null(strstr(dose_last_error(m), "u = 1.5"));
    assert_int_equal(dose_get_state(m, &b), DOSE_OK);
    assert_memory_equal(&a, &b, sizeof a);

    assert_int_equal(dose_reset(m), DOSE_OK);
    assert_int_equal(dose_get_state(m, &b), DOSE_OK);
    assert_true(b.t == 0.0 && b.x == 0.0 && b.v_out == 0.0 && b.mode == DOSE_MODE_AT_BOTTOM);
    assert_close(b.omega, 157.08, 1e-15);
    /* the default initial state follows the parameters until the model runs */
    set_or_fail(m, "line.supply_pressure", 2e5);
    assert_int_equal(dose_get_state(m, &b), DOSE_OK);
    assert_close(b.p_disp, 2e5, 0);
    dose_model_free(m);

    dose_model_t *cam = dose_model_new(DOSE_DRIVE_CAM);
    assert_int_equal(dose_get_state(cam, &a), DOSE_OK);
    a.phi = PI / 2; /* mid-rise: x follows the cam law */
    assert_int_equal(dose_set_state(cam, &a), DOSE_OK);
    assert_int_equal(dose_get_state(cam, &b), DOSE_OK);
    assert_close(b.x, 0.01, 1e-12);
    assert_int_equal(b.mode, DOSE_MODE_SLIDE_FWD);
    dose_model_free(cam);
}

/* Kloss with the default motor, written as elements.c evaluates it (one division) */
static double kloss(double omega_m, void *user)
{
    (void)user;
    double lag = 157.08 - omega_m, slip_speed = 0.36 * 157.08;
    return 2.0 * 5.7 * lag * slip_speed / (lag * lag + slip_speed * slip_speed);
}

static int poly7_cam(double phi, double s[3], void *user)
{
    (void)user;
    double L = 0.02;
    int rise = phi < PI;
    double tau = rise ? phi / PI : (phi - PI) / PI;
    double t2 = tau * tau, t3 = t2 * tau;
    double f = t3 * tau * (35 - 84 * tau + 70 * t2 - 20 * t3);
    double f1 = t3 * (140 - 420 * tau + 420 * t2 - 140 * t3);
    double f2 = t2 * (420 - 1680 * tau + 2100 * t2 - 840 * t3);
    s[0] = rise ? L * f : L * (1 - f);
    s[1] = (rise ? 1 : -1) * L * f1 / PI;
    s[2] = (rise ? 1 : -1) * L * f2 / (PI * PI);
    return 0;
}

static int failing_cam(double phi, double s[3], void *user)
{
    (void)user;
    s[0] = s[1] = s[2] = 0.0;
    return phi > 1.0;
}

/* With an explicit method a hook equal to the built-in gives the very same numbers. The stiff
 * method differentiates a hook by central differences where it differentiates Kloss exactly,
 * so there the results agree to far below the tolerance instead. */
static void test_hooks_equal_to_builtins_give_the_same_results(void **state)
{
    (void)state;
    for (int method = DOSE_METHOD_DOPRI5; method <= DOSE_METHOD_RODAS4; method += 2)
        for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
            dose_model_t *builtin = dose_model_new(drive), *hooked = dose_model_new(drive);
            set_or_fail(builtin, "solver.method", method);
            set_or_fail(hooked, "solver.method", method);
            assert_int_equal(dose_set_motor(hooked, kloss, NULL), DOSE_OK);
            dose_cycle_t a, b;
            run_cycles(builtin, 1, &a);
            run_cycles(hooked, 1, &b);
            double same = method == DOSE_METHOD_DOPRI5 ? 0.0 : 1e-6; /* rtol */
            assert_close(b.duration, a.duration, same);
            assert_close(b.v_delivered, a.v_delivered, same);
            assert_close(b.e_motor, a.e_motor, same);
            if (method == DOSE_METHOD_DOPRI5) assert_true(b.nsteps == a.nsteps);
            dose_model_free(builtin);
            dose_model_free(hooked);
        }
    /* the user's poly7 measures tau from phi mod 2*pi, the built-in from the phase's start: the
     * same law to rounding */
    dose_model_t *builtin = NULL, *hooked = NULL;
    dose_cycle_t a, b;
    for (int method = DOSE_METHOD_DOPRI5; method <= DOSE_METHOD_RODAS4; method += 2) {
        dose_model_free(builtin);
        dose_model_free(hooked);
        builtin = dose_model_new(DOSE_DRIVE_CAM), hooked = dose_model_new(DOSE_DRIVE_CAM);
        set_or_fail(builtin, "solver.method", method);
        set_or_fail(hooked, "solver.method", method);
        assert_int_equal(dose_set_cam(hooked, poly7_cam, NULL), DOSE_OK);
        assert_int_equal(dose_set_string(hooked, "cam.law", "user"), DOSE_OK);
        run_cycles(builtin, 1, &a);
        run_cycles(hooked, 1, &b);
        double same = method == DOSE_METHOD_DOPRI5 ? 1e-9 : 1e-6;
        assert_close(b.duration, a.duration, same);
        assert_close(b.v_delivered, a.v_delivered, same);
        assert_close(b.p_disp_max, a.p_disp_max, same);
        assert_close(b.motor_torque_max, a.motor_torque_max, same);
    }

    /* a failing hook stops the run with a message, and the model stays usable */
    assert_int_equal(dose_set_cam(hooked, failing_cam, NULL), DOSE_OK);
    b = new_cycle();
    assert_int_equal(dose_run_cycle(hooked, &b), DOSE_ECALLBACK);
    assert_non_null(strstr(dose_last_error(hooked), "cam hook"));
    assert_true(b.duration > 0.0);
    assert_int_equal(dose_set_cam(hooked, poly7_cam, NULL), DOSE_OK);
    b = new_cycle();
    assert_int_equal(dose_run_cycle(hooked, &b), DOSE_OK);
    dose_model_free(builtin);
    dose_model_free(hooked);
}

typedef struct sample_count {
    int n;
    double last_t;
} sample_count_t;

static int count_samples(const dose_sample_t *s, void *user)
{
    sample_count_t *count = user;
    assert_true(s->size == sizeof *s);
    count->n++;
    count->last_t = s->t;
    return count->n >= 100; /* stop after 100 samples */
}

static void test_observer_grid_and_stop(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    sample_count_t count = {0, 0.0};
    assert_int_equal(dose_set_observer(m, count_samples, &count, -1.0), DOSE_EINVAL);
    assert_int_equal(dose_set_observer(m, count_samples, &count, 1e-3), DOSE_OK);
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_ECALLBACK);
    assert_int_equal(count.n, 100);
    assert_non_null(strstr(dose_last_error(m), "observer"));
    /* the model is left at the sample the observer saw last: a grid point or an event */
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_true(s.t == count.last_t);
    assert_true(s.t > 0.09 && s.t < 0.1);
    assert_int_equal(dose_set_observer(m, NULL, NULL, 0.0), DOSE_OK);
    c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
    dose_model_free(m);
}

/* Size-versioned structs: an older caller's smaller struct gets its prefix only, and a newer
 * caller's larger one is accepted. */
static void test_struct_sizes_are_respected(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    unsigned char buffer[sizeof(dose_sample_t) + 64];
    memset(buffer, 0xAB, sizeof buffer);
    dose_sample_t *sample = (dose_sample_t *)(void *)buffer;
    size_t prefix = offsetof(dose_sample_t, t) + sizeof(double);
    sample->size = (uint32_t)prefix;
    assert_int_equal(dose_get_sample(m, sample), DOSE_OK);
    assert_int_equal(sample->size, prefix);
    assert_close(sample->t, 0.0, 0);
    for (size_t i = prefix; i < sizeof buffer; i++) assert_int_equal(buffer[i], 0xAB);
    sample->size = 0;
    assert_int_equal(dose_get_sample(m, sample), DOSE_EINVAL);

    /* a newer caller's larger state: ours is filled and its size written back */
    unsigned char big[sizeof(dose_state_t) + 32];
    memset(big, 0, sizeof big);
    dose_state_t *s = (dose_state_t *)(void *)big;
    s->size = (uint32_t)sizeof big;
    assert_int_equal(dose_get_state(m, s), DOSE_OK);
    assert_int_equal(s->size, sizeof(dose_state_t));
    s->size = (uint32_t)sizeof big;
    assert_int_equal(dose_set_state(m, s), DOSE_OK);
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plunger_stays_stuck_below_breakaway),
        cmocka_unit_test(test_stall_returns_partial_figures_and_keeps_model_usable),
        cmocka_unit_test(test_cam_stalls_at_rest_against_an_unreachable_pressure),
        cmocka_unit_test(test_cam_shaft_sticks_within_static_friction_and_breaks_away_beyond),
        cmocka_unit_test(test_cam_shaft_reverses_without_chatter),
        cmocka_unit_test(test_cavitation_is_flagged_with_a_small_supply_valve),
        cmocka_unit_test(test_step_reproduces_run_cycle),
        cmocka_unit_test(test_cycle_does_not_depend_on_the_totals_before_it),
        cmocka_unit_test(test_state_round_trip_and_validation),
        cmocka_unit_test(test_hooks_equal_to_builtins_give_the_same_results),
        cmocka_unit_test(test_observer_grid_and_stop),
        cmocka_unit_test(test_struct_sizes_are_respected),
    };
    return cmocka_run_group_tests_name("model_modes", tests, NULL, NULL);
}
