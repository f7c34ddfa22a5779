/*
 * clock.c - the model's time: an epoch plus the time since it.
 *
 * m->t counts from the epoch clock_hi + clock_lo, an unevaluated sum of two doubles kept exact
 * by Knuth's two-sum. Every run starts by moving the epoch to the current time (m->t = 0), so
 * the integrator, the cycle figures and dose_step's dt work on the time since the run's start,
 * small and exact, however long the model has been running; the public time (dose_get_state,
 * samples, t_start, messages) is the double nearest the epoch plus m->t, as exact as a double
 * allows. A controller ticking dose_step at 1 kHz for years therefore advances by exactly dt
 * per tick, and a cycle at t = 1e12 s has the figures of the same cycle at t = 0.
 *
 * Ticks that carry on (run.c) do not move the epoch: the integrator goes on in the run's time,
 * which then grows by the double nearest each tick's exact end. What that double lacks of the
 * exact time (tick_lo, below an ulp of t) is added to the epoch, so the public time still
 * advances by exactly dt per tick, and the next tick's end is taken from the exact time, so the
 * run's time never drifts from it either.
 */
#include "model/model_internal.h"

/* s + e == a + b exactly (round to nearest). */
static void two_sum(double a, double b, double *s, double *e)
{
    const double sum = a + b, b_part = sum - a;
    *e = (a - (sum - b_part)) + (b - b_part);
    *s = sum;
}

double dose_model_time_at(const dose_model_t *m, double t)
{
    double s, e;
    two_sum(m->clock_hi, t, &s, &e);
    return s + (e + m->clock_lo);
}

double dose_model_time(const dose_model_t *m)
{
    return dose_model_time_at(m, m->t);
}

double dose_model_time_since_epoch(const dose_model_t *m, double t_public)
{
    return (t_public - m->clock_hi) - m->clock_lo;
}

void dose_model_clock_set(dose_model_t *m, double t_public)
{
    m->clock_hi = t_public;
    m->clock_lo = 0.0;
    m->t = 0.0;
    m->tick_lo = 0.0;
}

void dose_model_clock_rebase(dose_model_t *m)
{
    double s, e;
    two_sum(m->clock_hi, m->t, &s, &e);
    two_sum(s, e + m->clock_lo, &m->clock_hi, &m->clock_lo);
    m->t = 0.0;
    m->tick_lo = 0.0;
}

/* The epoch moved by d, kept exact (d is far below an ulp of the epoch's high part). */
static void clock_shift(dose_model_t *m, double d)
{
    double s, e;
    two_sum(m->clock_hi, d, &s, &e);
    two_sum(s, e + m->clock_lo, &m->clock_hi, &m->clock_lo);
}

void dose_model_tick_end(const dose_model_t *m, double dt, double *t_end, double *lo)
{
    double s, e;
    two_sum(m->t, dt, &s, &e);
    e += m->tick_lo; /* the exact end is s + e */
    *t_end = s + e;
    *lo = e - (*t_end - s);
}

void dose_model_clock_tick_done(dose_model_t *m, double lo)
{
    /* public = epoch + t: the epoch takes the new lack and gives back the old one */
    clock_shift(m, lo);
    clock_shift(m, -m->tick_lo);
    m->tick_lo = lo;
}
