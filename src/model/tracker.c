/*
 * tracker.c - the cycle's extremes (peak pressures, speeds, torque, pressure angle).
 *
 * They are taken at every step end and restart. The stiff methods' steps can be long (a cam
 * cycle takes under 200, a delivery stroke three), so their extremes are also looked for on the
 * interpolant inside each step: one sample at mid-step shows how far the interpolant bends
 * away from the chord between the step's ends. Only where that bend could carry a quantity
 * past its running extreme, by more than the tolerance, is the step sampled at all its
 * INTERIOR_SAMPLES - 1 interior points, and a peak among them refined at the vertex of the
 * parabola through its neighbours. Most steps (the short ones of the transients, and any step
 * that stays away from the extremes) cost one interpolation instead of seven.
 */
#include <math.h>
#include <string.h>

#include "minmax.h"
#include "model/tracker.h"

#define INTERIOR_SAMPLES 8 /* pieces of a step sampled in full */

/* The tracked quantities of the plant state s. */
static void values_of(const dose_model_t *m, const plant_state_t *s, double *q)
{
    q[TRACK_P_DISP] = s->p_disp;
    q[TRACK_P_POW] = s->p_pow;
    q[TRACK_OMEGA] = s->omega;
    q[TRACK_TORQUE] = (m->ops->reports & DOSE_REPORTS_SHAFT) ? m->u * dose_motor_torque(m, m->params.gear_ratio * s->omega) : 0.0;
    q[TRACK_ALPHA] = m->ops->pressure_angle != NULL ? m->ops->pressure_angle(m, s) : -HUGE_VAL;
}

/* Comparisons rather than fmax and fmin (minmax.h): this runs several times per step. A NaN
 * compares false and leaves the extremes as they were. */
static void record(cycle_tracker_t *c, const double *q)
{
    for (int k = 0; k < N_TRACKED; k++) {
        if (q[k] > c->hi[k]) c->hi[k] = q[k];
        if (q[k] < c->lo[k]) c->lo[k] = q[k];
    }
}

void dose_tracker_point(const dose_model_t *m, cycle_tracker_t *c)
{
    values_of(m, &m->plant, c->last);
    record(c, c->last);
}

void dose_tracker_start(const dose_model_t *m, cycle_tracker_t *c)
{
    c->t_start = m->t;
    c->v_out0 = m->plant.v_out, c->v_in0 = m->plant.v_in, c->e0 = m->plant.e_motor;
    for (int k = 0; k < N_TRACKED; k++) c->hi[k] = -HUGE_VAL, c->lo[k] = HUGE_VAL;
    dose_tracker_point(m, c);
}

/* Could the interpolant, through q0 (start), qm (middle) and q1 (end), pass a running extreme
 * by more than the tolerance inside the step? Its bend at the middle, |qm - (q0 + q1) / 2|,
 * decides, as it does exactly for a parabola through the three points: with
 * bend = 2 |qm - (q0 + q1) / 2| the parabola is monotone when bend <= |q1 - q0| / 2 (its
 * extremes are the ends), and otherwise leaves the three points' range by at most bend / 2.
 * The interpolants are cubics and quartics of a step that met its error test: the parabola's
 * bound is taken twice. */
static int may_pass(const cycle_tracker_t *c, const double *q0, const double *qm, const double *q1,
                    double rtol)
{
    for (int k = 0; k < N_TRACKED; k++) {
        if (!isfinite(q0[k]) || !isfinite(qm[k]) || !isfinite(q1[k])) continue;
        double bend = 2.0 * fabs(qm[k] - 0.5 * (q0[k] + q1[k]));
        if (bend <= rtol * dose_larger(fabs(q0[k]), fabs(q1[k]))) continue; /* straight */
        if (bend <= 0.25 * fabs(q1[k] - q0[k])) continue;                   /* monotone */
        double high = dose_larger(dose_larger(q0[k], q1[k]), qm[k]);
        double low = dose_smaller(dose_smaller(q0[k], q1[k]), qm[k]);
        if (high + bend > c->hi[k] || low - bend < c->lo[k]) return 1;
    }
    return 0;
}

/* The tracked values at time tk on the step's interpolant (the model unchanged). */
static int values_at(const dose_model_t *m, double tk, double *q)
{
    double y[DOSE_MODEL_MAX_STATES];
    plant_state_t s;
    if (dose_ode_dense(m->ode, tk, y) != DOSE_OK) return -1;
    m->ops->unpack(m, y, &s);
    values_of(m, &s, q);
    return 0;
}

/* The step sampled at INTERIOR_SAMPLES + 1 points; where a quantity's largest or smallest sample
 * is inside, the vertex of the parabola through it and its neighbours is sampled too, so that a
 * peak between two samples is found to the interpolant's accuracy. */
static void sample_step(const dose_model_t *m, cycle_tracker_t *c, double t_prev, double t, const double *q0,
                        const double *qm, const double *q1)
{
    double q[INTERIOR_SAMPLES + 1][N_TRACKED], dt = (t - t_prev) / INTERIOR_SAMPLES;
    memcpy(q[0], q0, sizeof q[0]);
    memcpy(q[INTERIOR_SAMPLES / 2], qm, sizeof q[0]);
    memcpy(q[INTERIOR_SAMPLES], q1, sizeof q[0]);
    for (int j = 1; j < INTERIOR_SAMPLES; j++) {
        if (2 * j == INTERIOR_SAMPLES) continue; /* the middle, done */
        if (values_at(m, t_prev + dt * j, q[j]) != 0) return;
        record(c, q[j]);
    }
    for (int k = 0; k < N_TRACKED; k++) {
        for (int side = -1; side <= 1; side += 2) { /* the minimum, then the maximum */
            int best = 0;
            for (int j = 1; j <= INTERIOR_SAMPLES; j++)
                if (side * q[j][k] > side * q[best][k]) best = j;
            if (best == 0 || best == INTERIOR_SAMPLES || !isfinite(q[best][k])) continue;
            double fl = q[best - 1][k], fc = q[best][k], fr = q[best + 1][k];
            double curvature = fl - 2.0 * fc + fr;
            if (!(side * curvature < 0.0)) continue;
            double offset = 0.5 * (fl - fr) / curvature; /* in samples, within (-1/2, 1/2) */
            double qv[N_TRACKED];
            if (values_at(m, t_prev + dt * (best + offset), qv) != 0) return;
            record(c, qv);
        }
    }
}

void dose_tracker_step(const dose_model_t *m, cycle_tracker_t *c, double t_prev, double t)
{
    double q0[N_TRACKED], q1[N_TRACKED], qm[N_TRACKED];
    memcpy(q0, c->last, sizeof q0);
    values_of(m, &m->plant, q1);
    record(c, q1);
    memcpy(c->last, q1, sizeof q1);
    if (!m->long_steps) return;

    if (values_at(m, 0.5 * (t_prev + t), qm) == 0) {
        record(c, qm);
        if (may_pass(c, q0, qm, q1, m->params.solver_rtol)) sample_step(m, c, t_prev, t, q0, qm, q1);
    }
}
