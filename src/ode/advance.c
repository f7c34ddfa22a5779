/*
 * advance.c - dose_ode_advance: the driver shared by all methods.
 *
 * Step sequence (Hairer's dopri5 rules): before each attempt the step is capped by hmax; the
 * step-underflow test 0.1|h| <= |t| uround stops with DOSE_ESTEP; if t + 1.01 h passes tout the
 * step becomes tout - t, so tout is reached by stepping exactly onto it and f is never evaluated
 * beyond tout. The method's controller proposes the next size; after a rejected or failed
 * attempt the next accepted step may not grow.
 *
 * Failures: a right-hand side returning > 0, or NaN/inf, rejects the attempt and retries with
 * h/4 (counted in nsteps but neither in naccept nor nreject); NONFINITE_LIMIT such attempts in a row give DOSE_ENONFINITE; a step
 * underflow caused by shrinking after NaN/inf reports DOSE_ENONFINITE too. A return < 0 stops
 * with DOSE_ECALLBACK. On any failure *t and y are the last accepted point.
 *
 * Roots: after every accepted step the part of it after the caller's point is searched on the
 * interpolant (roots.c). At a root the integrator keeps its step; the caller's point moves to
 * the root, and the next call searches the rest of the step before stepping on.
 *
 * Passing tout (dose_ode_set_pass_tout, ode_carry.h): the steps are not shortened to land on
 * tout; the step that passes it answers tout from its interpolant, its roots searched up to tout
 * only, and the next call goes on from the integrator's own point, searching the rest first.
 */
#include <math.h>
#include <string.h>

#include "ode/ode_internal.h"

#define SHRINK_ON_FAILURE 0.25
#define NONFINITE_LIMIT 6u

static void output(const struct dose_ode *ode, double t_now, double *t, double *y)
{
    *t = dose_ode_public_time(ode, t_now);
    if (y != ode->y)
        dose_ode_state_at(ode, t_now, y);
}

/* The caller's point moves to the root; the integrator keeps its step. */
static int stop_at_root(struct dose_ode *ode, double troot, double *t, double *y)
{
    ode->t_user = troot;
    ode->stats.nroots++;
    output(ode, troot, t, y);
    return DOSE_ROOT;
}

/* A step shortened to land on tout often has so small an error that the controller only
 * proposes its largest growth (x10 for DOPRI5, x5 for RODAS4): that says nothing about the size
 * the solution allows, so go on with the size planned before the shortening if it is larger.
 * A proposal below the growth limits is informed by the short step's error and is kept. */
static double after_short_step(double hnew, double h_taken, double h_planned)
{
    if (fabs(hnew) < 4.99 * fabs(h_taken))
        return hnew;
    return fabs(hnew) > fabs(h_planned) ? hnew : h_planned;
}

/* Failure of an attempt (> 0 from the method): shrink and retry. Returns 0 to retry, else the
 * error to report. */
static int failed_attempt(struct dose_ode *ode, double h, int rc)
{
    ode->nfail++;
    ode->rejected = 1;
    ode->h = SHRINK_ON_FAILURE * h;
    ode->last_fail_nonfinite = rc == ODE_NONFINITE;
    if (rc == ODE_NONFINITE && ++ode->nonfinite_run >= NONFINITE_LIMIT)
        return DOSE_ENONFINITE;
    return 0;
}

static int step_to(struct dose_ode *ode, double tout, int one_step, double *t, double *y)
{
    const ode_method_t *m = ode->method;
    uint64_t steps = 0;
    int rc;

    if (!ode->have_f) {
        rc = dose_ode_call_rhs(ode, ode->t, ode->y, ode->f);
        if (rc != 0) /* nothing to shrink at the start point */
            return rc == ODE_NONFINITE ? DOSE_ENONFINITE : DOSE_ECALLBACK;
        ode->have_f = 1;
    }
    if (ode->h == 0.0) {
        rc = m->initial_step(ode, tout, fmin(ode->hmax, fabs(tout - ode->t)), &ode->h);
        if (rc != 0)
            return rc;
    }

    while (ode->t != tout) {
        double h = ode->h, h_planned, err, hnew;
        int last = 0, passed;

        if (ode->max_steps != 0 && steps >= ode->max_steps)
            return DOSE_EMAXSTEPS;
        if (fabs(h) > ode->hmax)
            h = ode->dir * ode->hmax;
        if (0.1 * fabs(h) <= fabs(ode->t) * ODE_UROUND || h == 0.0)
            return ode->last_fail_nonfinite ? DOSE_ENONFINITE : DOSE_ESTEP;
        h_planned = h;
        if (!ode->pass_tout && (ode->t + 1.01 * h - tout) * ode->dir > 0.0) {
            h = tout - ode->t;
            last = 1;
        }
        steps++;
        ode->stats.nsteps++;
        rc = m->attempt(ode, h, &err);
        if (rc < 0)
            return rc;
        if (rc > 0) {
            if ((rc = failed_attempt(ode, h, rc)) != 0)
                return rc;
            continue;
        }
        hnew = m->control(ode, h, err);
        if (!(err <= 1.0)) {
            ode->stats.nreject++;
            ode->rejected = 1;
            ode->h = hnew;
            continue;
        }

        /* accepted */
        ode->stats.naccept++;
        m->accepted(ode, h);
        {
            double *swap = ode->y;
            ode->y = ode->ynew;
            ode->ynew = swap;
            swap = ode->f;
            ode->f = ode->fnew;
            ode->fnew = swap;
        }
        ode->t_old = ode->t;
        ode->t = last ? tout : ode->t + h;
        ode->h_done = h;
        ode->have_step = 1;
        ode->stats.h_last = fabs(h);
        ode->nonfinite_run = 0;
        ode->last_fail_nonfinite = 0;

        if (last)
            hnew = after_short_step(hnew, h, h_planned);
        if (fabs(hnew) > ode->hmax)
            hnew = ode->dir * ode->hmax;
        if (ode->rejected && fabs(hnew) > fabs(h_planned))
            hnew = h_planned;
        ode->rejected = 0;
        ode->h = hnew;

        /* A step that passed tout answers it from its interpolant: only the part up to tout is
         * searched for roots, the rest is the next call's (a root beyond tout is not the
         * caller's yet, who may change the problem there). */
        passed = ode->pass_tout && (ode->t - tout) * ode->dir > 0.0;
        if (ode->ng > 0) {
            double troot;
            rc = dose_ode_roots_search(ode, ode->t_old, passed ? tout : ode->t, &troot);
            if (rc < 0) {
                /* the roots of this step are unknown: stay before it */
                ode->t_user = ode->t_old;
                output(ode, ode->t_old, t, y);
                return rc;
            }
            if (rc == DOSE_ROOT)
                return stop_at_root(ode, troot, t, y);
        }
        ode->t_user = passed ? tout : ode->t;
        if (one_step || passed)
            break;
    }
    return DOSE_OK;
}

int dose_ode_integrate(dose_ode_t *ode, double tout_caller, int one_step, double *t, double *y)
{
    double tout, t_user_caller;
    int rc;
    if (ode == NULL || t == NULL || y == NULL || !isfinite(tout_caller))
        return DOSE_EINVAL;
    if (!ode->initialized)
        return DOSE_ESTATE;
    /* tout is judged as the caller sees the times, then taken to internal time (ode_internal.h) */
    tout = dose_ode_internal_time(ode, tout_caller);
    t_user_caller = dose_ode_public_time(ode, ode->t_user);
    if (!isfinite(tout))
        return DOSE_EINVAL; /* tout - t0 overflows */
    if (ode->dir == 0) {
        if (tout_caller == t_user_caller) {
            output(ode, ode->t_user, t, y);
            return DOSE_OK;
        }
        ode->dir = tout_caller > t_user_caller ? 1 : -1; /* a fresh start: the first tout sets it */
    } else if ((tout_caller - t_user_caller) * ode->dir < 0.0) {
        return DOSE_EINVAL;
    }
    if ((tout - ode->t_user) * ode->dir <= 0.0)
        tout = ode->t_user; /* not behind the caller's point as the caller sees it */
    ode->tout_public = tout_caller;
    ode->tout_internal = tout;

    if (ode->ng > 0 && ode->roots.need_baseline) {
        rc = dose_ode_roots_baseline(ode);
        if (rc < 0) {
            output(ode, ode->t_user, t, y);
            return rc;
        }
    }

    /* The part of the last step after the caller's point (after a root, or when tout fell
     * inside an earlier step): search it, then answer from the interpolant if tout is there. */
    if (ode->t_user != ode->t) {
        double tend = (tout - ode->t) * ode->dir < 0.0 ? tout : ode->t;
        if (ode->ng > 0) {
            double troot;
            rc = dose_ode_roots_search(ode, ode->t_user, tend, &troot);
            if (rc < 0) {
                output(ode, ode->t_user, t, y);
                return rc;
            }
            if (rc == DOSE_ROOT)
                return stop_at_root(ode, troot, t, y);
        }
        ode->t_user = tend;
        if (tend == tout || one_step) { /* one step: finishing the current one counts */
            output(ode, tend, t, y);
            return DOSE_OK;
        }
    }

    if (ode->t_user == tout) {
        output(ode, tout, t, y);
        return DOSE_OK;
    }
    rc = step_to(ode, tout, one_step, t, y);
    if (rc == DOSE_ROOT)
        return rc;
    if (rc == DOSE_OK || ode->t_user == ode->t)
        output(ode, ode->t_user, t, y);
    return rc;
}

int dose_ode_advance(dose_ode_t *ode, double tout, double *t, double *y)
{
    return dose_ode_integrate(ode, tout, 0, t, y);
}
