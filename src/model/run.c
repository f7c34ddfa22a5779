/* The run loop shared by dose_step and dose_run_cycle: integrate segment by segment, stop at
 * every root, let the drive apply mode changes and the controller, restart, and keep the cycle
 * figures and the observer up to date. */
#include <math.h>
#include <string.h>

#include "model/model_internal.h"
#include "model/plausible.h"
#include "model/recorder.h"
#include "model/run.h"
#include "model/tracker.h"
#include "ode/ode_carry.h"
#include "struct_copy.h"

void dose_run_fill_cycle(const dose_model_t *m, const cycle_tracker_t *c, const dose_ode_stats_t *st,
                         dose_cycle_t *out)
{
    if (out == NULL) return;
    dose_cycle_t full;
    memset(&full, 0, sizeof full);
    const run_context_t *run = &m->run;
    const int reports = m->ops->reports;
    full.flags = run->flags;
    if (st->stiff) full.flags |= DOSE_FLAG_STIFF;
    full.t_start = dose_model_time_at(m, c->t_start);
    full.duration = m->t - c->t_start;
    if (m->ops->forward_duration != NULL)
        full.forward_duration = m->ops->forward_duration(m, c->t_start);
    else
        full.forward_duration = run->reached_top ? run->t_forward_end - c->t_start : 0.0;
    full.v_delivered = m->plant.v_out - c->v_out0;
    full.v_intake = m->plant.v_in - c->v_in0;
    full.v_geometric = m->derived.v_geometric;
    full.volumetric_efficiency = full.v_delivered / full.v_geometric;
    full.p_disp_max = c->hi[TRACK_P_DISP], full.p_disp_min = c->lo[TRACK_P_DISP];
    full.p_pow_max = (reports & DOSE_REPORTS_POWER_CHAMBER) ? c->hi[TRACK_P_POW] : 0.0;
    full.omega_min = c->lo[TRACK_OMEGA], full.omega_max = c->hi[TRACK_OMEGA];
    full.motor_torque_max = c->hi[TRACK_TORQUE];
    full.e_motor = m->plant.e_motor - c->e0;
    full.mean_power = full.duration > 0.0 ? full.e_motor / full.duration : 0.0;
    full.pressure_angle_max = (reports & DOSE_REPORTS_CAM) ? c->hi[TRACK_ALPHA] : 0.0;
    full.nsteps = st->naccept, full.nrejected = st->nreject, full.nfev = st->nfev;
    full.nevents = run->nevents, full.njac = st->njac, full.ndecomp = st->ndecomp;
    dose_struct_copy_out(out, &full, sizeof full);
}

static void accumulate_stats(dose_model_t *m, const dose_ode_stats_t *st)
{
    dose_ode_stats_t *total = &m->stats_total;
    total->nfev += st->nfev, total->nsteps += st->nsteps, total->naccept += st->naccept;
    total->nreject += st->nreject, total->nroots += st->nroots;
    total->njac += st->njac, total->ndecomp += st->ndecomp;
    total->stiff |= st->stiff;
    if (st->naccept > 0) total->h_last = st->h_last;
}

static const char *mode_name(int mode)
{
    switch (mode) {
    case DOSE_MODE_STUCK: return "stuck";
    case DOSE_MODE_SLIDE_FWD: return "sliding forward";
    case DOSE_MODE_SLIDE_BWD: return "sliding back";
    case DOSE_MODE_AT_BOTTOM: return "at the bottom stop";
    default: return "at the top stop";
    }
}

/* The integrator for the run: method, tolerances from the drive's state scales, and what the
 * method can do (its capabilities, never its number) decides the rest. The thresholds the
 * events need go down to the drive as data. */
static int configure_solver(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    const dose_drive_t *drive = m->ops;
    double scale[DOSE_MODEL_MAX_STATES], atol[DOSE_MODEL_MAX_STATES];
    dose_ode_method_info_t caps = {sizeof caps, NULL, 0, 0, 0, 0, 0, 0};
    int rc = dose_ode_method_info((int)p->solver_method, &caps);
    drive->state_scales(m, scale);
    for (size_t i = 0; i < drive->n_states; i++) atol[i] = p->solver_rtol * scale[i];
    if (rc == DOSE_OK) rc = dose_ode_set_method(m->ode, (int)p->solver_method);
    if (rc != DOSE_OK)
        return dose_model_fail(m, rc, "solver.method = %g: not available in this build", p->solver_method);
    for (size_t i = 0; i < drive->n_states; i++)
        if (!(atol[i] > 0.0) || !isfinite(atol[i]))
            return dose_model_fail(m, DOSE_EINVAL,
                                   "the typical magnitude of state %zu of the %s drive is %g, so its absolute tolerance "
                                   "(solver.rtol times it) is not a finite positive number: a parameter is out of scale "
                                   "(the shaft speed's is motor.sync_speed / gear.ratio = %g / %g rad/s)",
                                   i, drive->name, scale[i], p->motor_sync_speed, p->gear_ratio);
    rc = dose_ode_set_tolerances_v(m->ode, p->solver_rtol, atol);
    if (rc == DOSE_OK) rc = dose_ode_set_initial_step(m->ode, caps.fixed_step ? p->solver_fixed_step : 0.0);
    if (rc == DOSE_OK) rc = dose_ode_set_max_steps(m->ode, 0);
    /* A method that uses a Jacobian gets the drive's analytic one (docs/stiff.md), which needs to
     * know how finely the chamber pressure is resolved (the thresholds below). */
    if (rc == DOSE_OK) rc = dose_ode_set_jacobian(m->ode, caps.uses_jacobian ? drive->jacobian : NULL);
    /* the drives' right-hand sides read the state and the segment's mode, never t */
    if (rc == DOSE_OK) rc = dose_ode_set_autonomous(m->ode, 1);
    m->thresholds.pressure = atol[drive->pressure_state];
    m->thresholds.speed = atol[drive->speed_state];
    m->long_steps = caps.long_steps;
    /* Short steps (an explicit method's are held near 1e-5 s by stability, far below the time
     * between two events): the step's ends and the integrator's dip test at them suffice, and
     * interior samples would quadruple the cost of a cycle. Long steps are short in the
     * transients, where the dip test suffices as well, but span most of a stroke elsewhere (a
     * delivery stroke takes three): one sample at mid-step splits those, for 8% of a cycle's
     * cost (docs/stiff.md). */
    if (rc == DOSE_OK) rc = dose_ode_set_root_samples(m->ode, caps.long_steps ? 1u : 0u);
    if (rc != DOSE_OK) return dose_model_fail(m, rc, "cannot configure the integrator: %s", dose_strerror(rc));
    m->fixed_step = caps.fixed_step;
    return dose_ode_reset_stats(m->ode);
}

/* The sinks of a sample: the observer, the recorder, or both. */
enum { TO_OBSERVER = 1, TO_RECORDER = 2 };

/* The sample of the state y at the model's time, to the observer (every accepted step at
 * interval 0, or the multiples of the interval) and to the recorder (recorder.c): both are
 * given the very same sample. */
static int observe_to(dose_model_t *m, const double *y, int sinks)
{
    if (m->observer == NULL) sinks &= ~TO_OBSERVER;
    if (m->recorder == NULL) sinks &= ~TO_RECORDER;
    if (sinks == 0) return DOSE_OK;
    dose_sample_t own, *sample = &own, *slot = (sinks & TO_RECORDER) ? dose_recorder_slot(m) : NULL;
    if (slot != NULL) sample = slot; /* made where it is kept: no copy */
    m->ops->sample(m, y, sample);
    if (sinks & TO_RECORDER) dose_recorder_put(m, sample);
    if ((sinks & TO_OBSERVER) && m->observer(sample, m->observer_user) != 0)
        return dose_model_fail(m, DOSE_ECALLBACK, "the observer stopped the run at t = %.9g s", sample->t);
    return DOSE_OK;
}

static int observe(dose_model_t *m, const double *y) { return observe_to(m, y, TO_OBSERVER | TO_RECORDER); }

static int observe_now(dose_model_t *m)
{
    if (m->observer == NULL && m->recorder == NULL) return DOSE_OK;
    double y[DOSE_MODEL_MAX_STATES];
    m->ops->pack(m, y);
    return observe(m, y);
}

/* The first grid time of a sink of the given interval at a run's start (public time): the
 * multiple at or after it; the start itself is sampled anyway, so one after that. */
static double first_grid(double interval, double t_public)
{
    if (interval <= 0.0) return 0.0;
    double next = interval * ceil(t_public / interval);
    return next <= t_public ? next + interval : next;
}

static double next_grid_after(double grid, double interval) { return interval * (floor(grid / interval + 0.5) + 1.0); }

/* Grid samples inside the step (t_prev, t]; *next_grid (public time: the grid is k * interval
 * of it) advances past them. When the observer stops the run, the model is left at the sample
 * it saw last (the dense output there). */
static int observe_grid(dose_model_t *m, double t, double *next_grid)
{
    if (m->observer == NULL || m->observer_interval <= 0.0) return DOSE_OK;
    double y[DOSE_MODEL_MAX_STATES], t_model = m->t;
    while (dose_model_time_since_epoch(m, *next_grid) <= t) {
        const double t_grid = dose_model_time_since_epoch(m, *next_grid);
        if (dose_ode_dense(m->ode, t_grid, y) == DOSE_OK) {
            m->t = t_grid;
            if (observe_to(m, y, TO_OBSERVER) != DOSE_OK) {
                m->ops->unpack(m, y, &m->plant);
                return DOSE_ECALLBACK;
            }
        }
        *next_grid = next_grid_after(*next_grid, m->observer_interval);
    }
    m->t = t_model;
    return DOSE_OK;
}

/* The recorder's grid samples inside the step (t_prev, t], as observe_grid's, while it has
 * room. Returns 0 when all are written, 1 when grid points are left for after a drain. */
static int record_grid(dose_model_t *m, double t)
{
    const double interval = m->recorder->interval;
    if (interval <= 0.0) return 0;
    double y[DOSE_MODEL_MAX_STATES], t_model = m->t, t_grid;
    int left = 0;
    /* the sample made straight into its slot: thousands per cycle at 1e-4 s */
    while ((t_grid = dose_model_time_since_epoch(m, m->recorder_next_grid)) <= t) {
        if (dose_recorder_room(m) == 0) {
            left = 1;
            break;
        }
        if (dose_ode_dense(m->ode, t_grid, y) == DOSE_OK) {
            dose_sample_t own, *slot = dose_recorder_slot(m), *sample = slot != NULL ? slot : &own;
            m->t = t_grid;
            m->ops->sample(m, y, sample);
            dose_recorder_put(m, sample);
        }
        m->recorder_next_grid = next_grid_after(m->recorder_next_grid, interval);
    }
    m->t = t_model;
    return left;
}

/* The places the samples at the end of an accepted step (t_prev, t] take: an event's two (the
 * event and the state after its mode change), or the step's own at interval 0. */
static size_t places_at_step_end(const dose_model_t *m, int step_rc)
{
    if (step_rc == DOSE_ROOT) return 2;
    return m->recorder->interval == 0.0 ? 1 : 0;
}

/* The recorder's part of an accepted step: its grid inside the step, and room for what its end
 * writes. 0: done; 1: the arrays are full (the run suspends before it applies the step). */
static int record_step(dose_model_t *m, double t, int step_rc)
{
    if (m->recorder == NULL) return 0;
    if (record_grid(m, t)) return 1;
    return dose_recorder_room(m) < places_at_step_end(m, step_rc);
}

/* An accepted step's end that is no sample is still a point of the recorder's envelope (the
 * grid samples inside the step, on the interpolant, are points of it as samples). The model is
 * at the step's end. */
static void record_step_end(dose_model_t *m, const double *y, int step_rc)
{
    if (step_rc == DOSE_ROOT || !dose_recorder_wants_points(m) || m->recorder->interval == 0.0) return;
    dose_sample_t sample;
    m->ops->sample(m, y, &sample);
    dose_recorder_see(m, &sample);
}

static int plant_is_finite(const plant_state_t *s)
{
    return isfinite(s->phi) && isfinite(s->omega) && isfinite(s->x) && isfinite(s->v) && isfinite(s->p_pow) &&
           isfinite(s->p_disp) && isfinite(s->v_out) && isfinite(s->v_in) && isfinite(s->e_motor);
}

/* At a step boundary: has the caller asked the run to stop (dose_interrupt, from anywhere), or
 * does the progress callback, called every progress_every steps and at every event? The state
 * is that of the boundary, consistent: a later call goes on from it. */
static int stop_requested(dose_model_t *m, uint64_t steps, int at_event, uint64_t *next_progress)
{
    if (dose_interrupt_flag_load(&m->interrupt)) {
        dose_interrupt_flag_store(&m->interrupt, 0);
        return dose_model_fail(m, DOSE_EINTERRUPTED, "interrupted (dose_interrupt) at t = %.9g s after %llu steps",
                               m->t, (unsigned long long)steps);
    }
    if (m->progress == NULL || (!at_event && steps < *next_progress)) return DOSE_OK;
    while (*next_progress <= steps) *next_progress += m->progress_every;
    if (m->progress(m->t, steps, m->progress_user) != 0)
        return dose_model_fail(m, DOSE_EINTERRUPTED, "the progress callback stopped the run at t = %.9g s after %llu steps",
                               m->t, (unsigned long long)steps);
    return DOSE_OK;
}

/* The step budget of the call: a cycle's (solver.max_steps) or a dose_step's
 * (solver.max_steps_per_tick), named in the message of the call that uses it up. */
static int budget_used_up(dose_model_t *m, control_kind_t control, double t_end)
{
    if (control == CONTROL_CYCLE)
        return dose_model_fail(m, DOSE_EMAXSTEPS, "solver.max_steps = %.0f reached at t = %.9g s; the cycle's "
                               "figures so far are filled in", m->params.solver_max_steps, dose_model_time(m));
    return dose_model_fail(m, DOSE_EMAXSTEPS, "dose_step: solver.max_steps_per_tick = %.0f reached at t = %.9g s, "
                           "before t = %.9g s; the state is consistent: another dose_step goes on from it",
                           m->params.solver_max_steps_per_tick, dose_model_time(m), dose_model_time_at(m, t_end));
}

static int restart_integrator(dose_model_t *m)
{
    double y[DOSE_MODEL_MAX_STATES];
    const plant_state_t *s = &m->plant;
    memset(&m->origin, 0, sizeof m->origin);
    m->origin.phi = s->phi, m->origin.v_out = s->v_out, m->origin.v_in = s->v_in, m->origin.e_motor = s->e_motor;
    m->ops->pack(m, y);
    return dose_ode_init(m->ode, m->t, y);
}

/* Restart after a mode change, going on with the step size the solution allowed before it rather
 * than a fresh initial-step estimate, which costs evaluations and rejected steps. */
static int restart_after_event(dose_model_t *m)
{
    dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
    dose_ode_get_stats(m->ode, &st);
    /* (configure_solver sets the automatic estimate back for the next run) */
    if (!m->fixed_step && st.h_last > 0.0)
        dose_ode_set_initial_step(m->ode, st.h_last);
    return restart_integrator(m);
}

static int integration_failed(dose_model_t *m, int rc, double t)
{
    /* a hook, or the right-hand side on its behalf (the motor's law), said what failed */
    if (rc == DOSE_ECALLBACK && m->error->code < 0) return m->error->code;
    return dose_model_fail(m, rc, "integration failed at t = %.9g s: %s", dose_model_time_at(m, t), dose_strerror(rc));
}

/* A run starts from a finite state. One that is not comes from the parameters (the default
 * initial state: the shaft starts at motor.sync_speed / gear.ratio) or from an earlier run that
 * overflowed; the message names the member and the way out. */
static int check_start_state(dose_model_t *m)
{
    const plant_state_t *s = &m->plant;
    const double values[] = {m->t, s->phi, s->omega, s->x, s->v, s->p_pow, s->p_disp, s->v_out, s->v_in, s->e_motor};
    static const char *const names[] = {"t", "phi", "omega", "x", "v", "p_pow", "p_disp", "v_out", "v_in", "e_motor"};
    for (size_t i = 0; i < sizeof values / sizeof values[0]; i++) {
        if (isfinite(values[i])) continue;
        if (m->follows_defaults)
            return dose_model_fail(m, DOSE_EINVAL,
                                   "the default initial state has %s = %g, not finite: a parameter is out of scale (the "
                                   "shaft starts at motor.sync_speed / gear.ratio = %g / %g rad/s)",
                                   names[i], values[i], m->params.motor_sync_speed, m->params.gear_ratio);
        return dose_model_fail(m, DOSE_EINVAL,
                               "the model's state has %s = %g, not finite (left by an earlier run that overflowed): "
                               "dose_reset or dose_set_state gives it a usable one", names[i], values[i]);
    }
    return DOSE_OK;
}

/* Everything that can refuse a run, before anything of the model changes: a refused run leaves
 * the model exactly as it was. */
int dose_run_prepare(dose_model_t *m)
{
    int rc = dose_model_validate(m);
    if (rc == DOSE_OK) rc = check_start_state(m);
    if (rc == DOSE_OK) rc = configure_solver(m);
    return rc;
}

/* The run acts on what the drive's sensors saw (on_roots): cavitation is a flag of the run; the
 * built-in cycle controller runs the motor until the top sensor (the limit switch turns it off
 * there, once) and ends the cycle when the plunger is back at the bottom after that or the shaft
 * completed its revolution. Returns the drive's answer, for its restart. */
static int act_on_sensors(dose_model_t *m, int sensed)
{
    run_context_t *run = &m->run;
    if (sensed & DOSE_SENSOR_CAVITATION) run->flags |= DOSE_FLAG_CAVITATION;
    if (sensed & DOSE_SENSOR_RELIEF) run->flags |= DOSE_FLAG_RELIEF;
    if (run->control != CONTROL_CYCLE) return sensed;
    if ((sensed & DOSE_SENSOR_TOP) && !run->reached_top) {
        run->reached_top = 1;
        run->t_forward_end = m->t;
        m->u = 0.0;
        m->ops->begin_segment(m); /* the input changed: the segment's decisions are taken again */
    }
    if (((sensed & DOSE_SENSOR_BOTTOM) && run->reached_top) || (sensed & DOSE_SENSOR_REVOLUTION))
        run->cycle_done = 1;
    return sensed;
}

/* A success carries a physical result (plausible.c): else the run fails, naming what broke the
 * rule; a run that failed already keeps its own cause. */
static int result_checked(dose_model_t *m, const cycle_tracker_t *tracker, int rc)
{
    return rc == DOSE_OK ? dose_check_result(m, tracker) : rc;
}

void dose_run_begin(dose_model_t *m, control_kind_t control, double u)
{
    if (m->follows_defaults) m->ops->initial_state(m);
    m->follows_defaults = 0;
    m->error->code = DOSE_OK;
    m->error->text[0] = '\0';
    dose_interrupt_flag_store(&m->interrupt, 0); /* a request made between runs is dropped */
    m->carry = 0; /* the integrator restarts (dose_step says again when it may carry on) */
    m->u = u;
    memset(&m->run, 0, sizeof m->run);
    m->run.control = control;
    m->ops->begin_run(m, control == CONTROL_CYCLE);
    /* The drive's segment start packs and unpacks the state through the origin; the one a former
     * run left would round phi and the integrals differently from one history to another, and a
     * state set from dose_get_state would not go on as the run it came from. */
    memset(&m->origin, 0, sizeof m->origin);
    m->ops->begin_segment(m);
}

int dose_run_apply_roots(dose_model_t *m, const int *which) { return act_on_sensors(m, m->ops->on_roots(m, which)); }

/* A piece that goes on with the run the previous one left (run.h): the controller and the
 * drive's run as they are, the segment's decisions taken again at the present state. */
static void run_go_on(dose_model_t *m)
{
    if (m->follows_defaults) m->ops->initial_state(m);
    m->follows_defaults = 0;
    m->error->code = DOSE_OK;
    m->error->text[0] = '\0';
    m->carry = 0;
    memset(&m->origin, 0, sizeof m->origin); /* (as dose_run_begin) */
    m->ops->begin_segment(m);
}

/* The samples of the end of an accepted step at interval 0: to the sinks of that interval. */
static int observe_step_end(dose_model_t *m, const double *y)
{
    int sinks = 0;
    if (m->observer != NULL && m->observer_interval == 0.0) sinks |= TO_OBSERVER;
    if (m->recorder != NULL && m->recorder->interval == 0.0) sinks |= TO_RECORDER;
    return observe_to(m, y, sinks);
}

/* The work of a piece: the integrator's counters now less those at its start (the step size and
 * the stiffness flag as they are now). Carried ticks go on without a restart, so the counters
 * run on over many calls. */
static void stats_since(const dose_ode_stats_t *now, const dose_ode_stats_t *base, dose_ode_stats_t *st)
{
    *st = *now;
    st->nfev -= base->nfev, st->nsteps -= base->nsteps, st->naccept -= base->naccept;
    st->nreject -= base->nreject, st->nroots -= base->nroots;
    st->njac -= base->njac, st->ndecomp -= base->ndecomp;
}

/* The run loop from the model's state (or the step a suspension left pending) to loop->t_end.
 * DOSE_FULL: the recorder is full before the step it has taken is applied; *loop holds what
 * the loop needs to go on with it, the model is at the step's start. */
static int run_loop(dose_model_t *m, run_loop_t *loop, cycle_tracker_t *tracker)
{
    int rc = DOSE_OK;
    run_context_t *run = &m->run;
    const double t_end = loop->t_end;
    double y[DOSE_MODEL_MAX_STATES];
    dose_ode_stats_t used = {sizeof used, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
    dose_ode_get_stats(m->ode, &used);
    uint64_t steps_used = used.nsteps - loop->base.nsteps;
    while (m->t < t_end && !run->cycle_done) {
        double t, t_prev = m->t;
        int step_rc;
        if (loop->pending) { /* the step taken before the suspension: its observer grid is done */
            t = loop->pending_t, step_rc = loop->pending_rc;
            memcpy(y, loop->pending_y, sizeof y);
            loop->pending = 0;
        } else {
            /* the budget counts attempts, rejected ones too: a step that needs more than are left
             * stops before the attempt that would exceed it */
            step_rc = steps_used < loop->max_steps ? dose_ode_set_max_steps(m->ode, loop->max_steps - steps_used)
                                                   : DOSE_EMAXSTEPS;
            if (step_rc == DOSE_OK) step_rc = dose_ode_step(m->ode, t_end, &t, y);
            if (step_rc == DOSE_EMAXSTEPS) {
                rc = budget_used_up(m, run->control, t_end);
                break;
            }
            if (step_rc < 0) {
                /* y is the last good point, which the model holds already (unpacking it again would
                 * evaluate a cam hook that may fail there now, writing NaN into x) */
                if (t != m->t) {
                    m->t = t;
                    m->ops->unpack(m, y, &m->plant);
                }
                rc = integration_failed(m, step_rc, t);
                break;
            }
            if ((rc = observe_grid(m, t, &loop->next_grid)) != DOSE_OK) break;
        }
        if (record_step(m, t, step_rc)) {
            loop->pending = 1, loop->pending_t = t, loop->pending_rc = step_rc;
            memcpy(loop->pending_y, y, sizeof y);
            rc = DOSE_FULL;
            break;
        }
        m->t = t;
        m->ops->unpack(m, y, &m->plant);
        if (plant_is_finite(&m->plant)) loop->last_good = m->plant, loop->last_good_t = t, loop->last_good_mode = m->mode;
        dose_tracker_step(m, tracker, t_prev, t);
        record_step_end(m, y, step_rc);
        if (step_rc == DOSE_ROOT) {
            int which[DOSE_ODE_MAX_ROOTS];
            dose_ode_root_info(m->ode, which);
            run->nevents++;
            if ((rc = observe(m, y)) != DOSE_OK) break; /* the event itself */
            if (dose_run_apply_roots(m, which) & DOSE_SEGMENT_RESTART) {
                if ((rc = restart_after_event(m)) != DOSE_OK) {
                    rc = integration_failed(m, rc, t);
                    break;
                }
                dose_tracker_point(m, tracker);
                if ((rc = observe_now(m)) != DOSE_OK) break; /* the state after the transition */
            }
        } else if ((rc = observe_step_end(m, y)) != DOSE_OK) {
            break;
        }
        rc = DOSE_OK;
        dose_ode_stats_t now = {sizeof now, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
        dose_ode_get_stats(m->ode, &now);
        steps_used = now.nsteps - loop->base.nsteps;
        if (steps_used >= loop->max_steps) {
            rc = budget_used_up(m, run->control, t_end);
            break;
        }
        if (!run->cycle_done && m->t < t_end &&
            (rc = stop_requested(m, now.naccept - loop->base.naccept, step_rc == DOSE_ROOT, &loop->next_progress)) != DOSE_OK)
            break;
    }
    /* A hook that fails where it once gave the state (the cam's x and v, unpacked again when a
     * segment begins) must not leave NaN in it: the model keeps the last good point. */
    if (rc < 0 && !plant_is_finite(&m->plant))
        m->plant = loop->last_good, m->t = loop->last_good_t, m->mode = loop->last_good_mode;
    return rc;
}

/* The end of a piece (or of a whole run): its flags and the integrator's work since the piece
 * began (loop->base). */
static void piece_done(dose_model_t *m, const cycle_tracker_t *tracker, const run_loop_t *loop, dose_ode_stats_t *st)
{
    dose_ode_stats_t now = {sizeof now, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
    if (tracker->lo[TRACK_P_DISP] < m->params.vapor_pressure) m->run.flags |= DOSE_FLAG_CAVITATION;
    dose_ode_get_stats(m->ode, &now);
    stats_since(&now, &loop->base, st);
    accumulate_stats(m, st);
}

/* The loop's start at the integrator's present point: its end, the grids, the first samples,
 * the budget, the last good point (loop->base already taken). */
static int loop_begin(dose_model_t *m, double t_end, run_loop_t *loop)
{
    int rc;
    loop->t_end = t_end;
    const double t_public = dose_model_time(m);
    loop->next_grid = first_grid(m->observer_interval, t_public);
    if (m->recorder != NULL) m->recorder_next_grid = first_grid(m->recorder->interval, t_public);
    if ((rc = observe_now(m)) != DOSE_OK) return rc;
    loop->max_steps = (uint64_t)(m->run.control == CONTROL_CYCLE ? m->params.solver_max_steps
                                                                 : m->params.solver_max_steps_per_tick);
    loop->next_progress = m->progress_every;
    loop->last_good = m->plant, loop->last_good_t = m->t, loop->last_good_mode = m->mode;
    return DOSE_OK;
}

/* Begin a piece: the run (or its going on), the figures, the integrator, the first samples. */
static int piece_begin(dose_model_t *m, double t_end, const run_start_t *start, cycle_tracker_t *tracker,
                       run_loop_t *loop)
{
    int rc;
    if (start != NULL) dose_run_begin(m, start->control, start->u);
    else run_go_on(m);
    if (start != NULL) dose_tracker_start(m, tracker);
    else dose_tracker_point(m, tracker);
    memset(loop, 0, sizeof *loop);
    loop->base.size = sizeof loop->base;
    dose_ode_get_stats(m->ode, &loop->base);
    /* Only dose_step's held runs pass their end, to carry on from there (carry_on below); a
     * cycle's pieces end on their targets, as one long call would. */
    dose_ode_set_pass_tout(m->ode, m->run.control == CONTROL_HELD);
    if ((rc = restart_integrator(m)) != DOSE_OK) return dose_model_fail(m, rc, "cannot start the integrator: %s", dose_strerror(rc));
    return loop_begin(m, t_end, loop);
}

/* Integrate from the current state to t_end, after dose_run_prepare succeeded (run.h). A piece
 * of dose_run_for never suspends: that call refuses to run with a recorder. */
int dose_run_piece(dose_model_t *m, double t_end, const run_start_t *start, cycle_tracker_t *tracker,
                   dose_ode_stats_t *st)
{
    run_loop_t loop;
    int rc = piece_begin(m, t_end, start, tracker, &loop);
    if (rc == DOSE_OK) rc = run_loop(m, &loop, tracker);
    piece_done(m, tracker, &loop, st);
    return rc;
}

/* The end of a whole run (dose_step, dose_run_cycle): a stall, the figures, the result's check. */
static int run_ended(dose_model_t *m, const run_loop_t *loop, const cycle_tracker_t *tracker, int rc,
                     dose_cycle_t *out)
{
    dose_ode_stats_t st_run = {sizeof st_run, 0, 0, 0, 0, 0, 0, 0.0, 0, 0}, *st = &st_run;
    piece_done(m, tracker, loop, st);
    if (rc == DOSE_OK && m->run.control == CONTROL_CYCLE && !m->run.cycle_done) {
        m->run.flags |= DOSE_FLAG_STALLED;
        rc = dose_model_fail(m, DOSE_ESTALL, "cycle stalled: not finished after cycle.t_max = %g s (plunger %s at x = %g m)",
                        m->params.cycle_t_max, mode_name(m->mode), m->plant.x);
    }
    dose_run_fill_cycle(m, tracker, st, out);
    return result_checked(m, tracker, rc);
}

/* A run's end or, when the recorder is full (DOSE_FULL), its suspension, with the figures so far
 * in *out either way; kind and dt say which call goes on with a suspended run. */
static int run_or_suspend(dose_model_t *m, const run_loop_t *loop, const cycle_tracker_t *tracker, int rc,
                          dose_cycle_t *out, suspended_kind_t kind, double dt, double u)
{
    if (rc != DOSE_FULL) return run_ended(m, loop, tracker, rc, out);
    dose_ode_stats_t now = {sizeof now, 0, 0, 0, 0, 0, 0, 0.0, 0, 0}, st;
    dose_ode_get_stats(m->ode, &now); /* (added to the model's totals when the run ends) */
    stats_since(&now, &loop->base, &st);
    dose_run_fill_cycle(m, tracker, &st, out);
    dose_suspend_run(m, kind, dt, u, loop, tracker);
    return DOSE_FULL;
}

/* A whole run of dose_step (kind SUSPENDED_STEP: dt with u held) or dose_run_cycle (one cycle of
 * the built-in controller, its figures in *out), or the going on of the one the recorder
 * suspended when this is the call that repeats it. */
static int run_call(dose_model_t *m, suspended_kind_t kind, double dt, double u, dose_cycle_t *out)
{
    cycle_tracker_t tracker;
    run_loop_t loop;
    int rc = dose_recorder_check(m);
    if (rc != DOSE_OK) return rc;
    if (dose_resume_run(m, kind, dt, u, &loop, &tracker)) {
        rc = run_loop(m, &loop, &tracker);
        return run_or_suspend(m, &loop, &tracker, rc, out, kind, dt, u);
    }
    if (m->recorder != NULL && dose_recorder_room(m) == 0) return DOSE_FULL; /* nothing changed */
    if ((rc = dose_run_prepare(m)) != DOSE_OK) return rc;
    dose_model_clock_rebase(m); /* m->t = 0: the run integrates exactly dt at any model time */
    const int cycle = kind == SUSPENDED_CYCLE;
    const double t_end = m->t + (cycle ? m->params.cycle_t_max : dt);
    const run_start_t start = {cycle ? CONTROL_CYCLE : CONTROL_HELD, cycle ? 1.0 : u};
    rc = piece_begin(m, t_end, &start, &tracker, &loop);
    if (rc == DOSE_OK) rc = run_loop(m, &loop, &tracker);
    return run_or_suspend(m, &loop, &tracker, rc, out, kind, dt, u);
}

/* The run's time since its start, against dt, up to which ticks carry on: the tick's end is
 * then still resolved to 2^-20 of dt (after 2^32 ticks, 5 days at 10 kHz, the run restarts). */
#define CARRY_TICKS_MAX 4294967296.0

/* May this tick go on where the last one left the integrator? Only when that tick succeeded
 * and nothing changed since (m->carry, cleared by whatever changes the model: model.c), with
 * the same input u. */
static int may_carry_on(const dose_model_t *m, double dt, double u)
{
    /* a recorder's tick restarts: its suspension (DOSE_FULL) goes on as the run it began */
    return m->carry && m->recorder == NULL && u == m->u && m->run.control == CONTROL_HELD &&
           m->t < CARRY_TICKS_MAX * dt;
}

/* A tick that goes on with the integrator where the last one left it, its step past the last
 * tick's end (docs/api.md, "Ticks"): no validation (nothing changed since the last run
 * validated), no restart, no new segment; the observer, the figures' checks, the budget and the
 * last good point as in any run. */
static int carry_on(dose_model_t *m, double dt)
{
    double t_end, lo;
    cycle_tracker_t tracker;
    run_loop_t loop;
    dose_model_tick_end(m, dt, &t_end, &lo);
    m->error->code = DOSE_OK;
    m->error->text[0] = '\0';
    dose_interrupt_flag_store(&m->interrupt, 0); /* (as dose_run_begin) */
    m->run.flags = 0, m->run.nevents = 0;
    dose_tracker_start(m, &tracker);
    memset(&loop, 0, sizeof loop);
    loop.base.size = sizeof loop.base;
    dose_ode_get_stats(m->ode, &loop.base);
    int rc = loop_begin(m, t_end, &loop);
    if (rc == DOSE_OK) rc = run_loop(m, &loop, &tracker);
    rc = run_ended(m, &loop, &tracker, rc, NULL);
    if (rc == DOSE_OK) dose_model_clock_tick_done(m, lo);
    return rc;
}

int dose_step(dose_model_t *m, double dt, double u)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    if (!(dt > 0.0) || !isfinite(dt)) return dose_model_fail(m, DOSE_EINVAL, "dose_step: dt = %g: must be a finite number > 0", dt);
    if (!(u >= 0.0 && u <= 1.0)) return dose_model_fail(m, DOSE_ERANGE, "dose_step: u = %g: must be in [0, 1]", u);
    dose_model_enter(m);
    int rc;
    if (may_carry_on(m, dt, u)) {
        rc = carry_on(m, dt);
    } else {
        m->carry = 0;
        rc = run_call(m, SUSPENDED_STEP, dt, u, NULL);
    }
    m->carry = rc == DOSE_OK; /* a failed tick leaves the last good point: the next one restarts */
    return dose_model_leave(m, rc);
}

int dose_run_cycle(dose_model_t *m, dose_cycle_t *out)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    if (out != NULL && out->size < sizeof(uint32_t))
        return dose_model_fail(m, DOSE_EINVAL, "dose_run_cycle: out->size is not set (use sizeof(dose_cycle_t))");
    dose_model_enter(m);
    const int rc = run_call(m, SUSPENDED_CYCLE, 0.0, 1.0, out);
    return dose_model_leave(m, rc);
}
