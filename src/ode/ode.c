/*
 * ode.c - the integrator object: its one memory block, the setters, (re)start, dense output,
 * root report and statistics. The integration loop itself is in advance.c.
 *
 * Memory: dose_ode_size(n) bytes hold the struct and every work array, including what the stiff
 * methods need (stage vectors, an n x n Jacobian and LU matrix, n pivots and n column indices),
 * so that switching methods never allocates. dose_ode_new is the only allocation;
 * dose_ode_init_in lets firmware provide the block instead. The object points into its own
 * block: it must not be moved.
 *
 * Every public function checks its arguments; a call that fails changes nothing.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "minmax.h"
#include "ode/ode_carry.h"
#include "ode/ode_internal.h"
#include "struct_copy.h"

#define DEFAULT_RTOL 1e-6
#define DEFAULT_ATOL 1e-9
#define DEFAULT_MAX_STEPS 100000u
#define DEFAULT_ROOT_SAMPLES 4u
#define MAX_ROOT_SAMPLES 1000u
#define DEFAULT_STIFF_INTERVAL 1000u /* Hairer's NSTIFF */

/* Vectors of length n: y, ynew, f, fnew, atol, yroot, the stages, the dense coefficients. */
#define NVEC (6 + ODE_NSTAGE + ODE_NCONT)

/* The strictest alignment of anything stored in the block (C99 has no max_align_t). */
union ode_align {
    double d;
    uint64_t u;
    void *p;
    void (*fp)(void);
};
struct ode_align_probe {
    char c;
    union ode_align a;
};
#define ODE_ALIGN offsetof(struct ode_align_probe, a)

/* The struct, rounded up so that the vectors after it start on a 64-byte boundary. */
static size_t header_size(void)
{
    const size_t a = 64;
    return (sizeof(struct dose_ode) + a - 1) / a * a;
}

size_t dose_ode_size(size_t n)
{
    size_t doubles;
    if (n == 0 || n > (size_t)INT32_MAX || n > SIZE_MAX / n)
        return 0;
    doubles = n * n;
    if (doubles > (SIZE_MAX / sizeof(double) - NVEC * n) / 2)
        return 0;
    doubles = 2 * doubles + NVEC * n; /* Jacobian and LU matrix, then the vectors */
    if (doubles > (SIZE_MAX - header_size() - 2 * n * sizeof(int)) / sizeof(double))
        return 0;
    return header_size() + doubles * sizeof(double) + 2 * n * sizeof(int);
}

dose_ode_t *dose_ode_init_in(void *mem, size_t size, size_t n, dose_rhs_fn f, void *user)
{
    struct dose_ode *ode = mem;
    const size_t need = dose_ode_size(n);
    size_t i;

    if (mem == NULL || f == NULL || need == 0 || size < need || (uintptr_t)mem % ODE_ALIGN != 0)
        return NULL;
    memset(ode, 0, need); /* the vectors too: a snapshot (snapshot.c) copies the block as it is */
    ode->n = n;
    ode->rhs = f;
    ode->user = user;
    ode->mem_size = size;
    ode->method = &dose_ode_method_dopri5;
    ode->method_id = DOSE_METHOD_DOPRI5;
    ode->rtol = DEFAULT_RTOL;
    ode->hmax = HUGE_VAL;
    ode->max_steps = DEFAULT_MAX_STEPS;
    ode->root_samples = DEFAULT_ROOT_SAMPLES;
    ode->stiff_interval = DEFAULT_STIFF_INTERVAL;
    ode->stats.size = (uint32_t)sizeof(dose_ode_stats_t);
    dose_ode_place_vectors(ode);
    for (i = 0; i < n; i++)
        ode->atol[i] = DEFAULT_ATOL;
    return ode;
}

void dose_ode_place_vectors(struct dose_ode *ode)
{
    const size_t n = ode->n;
    double *p = (double *)(void *)((char *)ode + header_size());
    size_t i;
    ode->y = p;
    ode->ynew = p + n;
    ode->f = p + 2 * n;
    ode->fnew = p + 3 * n;
    ode->atol = p + 4 * n;
    ode->yroot = p + 5 * n;
    p += 6 * n;
    for (i = 0; i < ODE_NSTAGE; i++, p += n) /* consecutive: the Rosenbrock methods rely on it */
        ode->stage[i] = p;
    for (i = 0; i < ODE_NCONT; i++, p += n)
        ode->cont[i] = p;
    ode->jacobian = p;
    ode->lu = p + n * n;
    ode->pivots = (int *)(void *)(p + 2 * n * n);
    ode->active = ode->pivots + n;
}

dose_ode_t *dose_ode_new(size_t n, dose_rhs_fn f, void *user)
{
    size_t size = dose_ode_size(n);
    void *mem;
    dose_ode_t *ode;
    if (size == 0 || f == NULL)
        return NULL;
#ifdef DOSE_NO_MALLOC
    (void)mem;
    (void)ode;
    (void)user;
    return NULL; /* no allocator in this build: dose_ode_init_in places it in caller memory */
#else
    mem = malloc(size);
    if (mem == NULL)
        return NULL;
    ode = dose_ode_init_in(mem, size, n, f, user);
    if (ode == NULL) {
        free(mem);
        return NULL;
    }
    ode->owned = 1;
    return ode;
#endif
}

void dose_ode_free(dose_ode_t *ode)
{
    /* caller memory (dose_ode_init_in) is the caller's to release */
#ifdef DOSE_NO_MALLOC
    (void)ode; /* nothing was allocated */
#else
    if (ode != NULL && ode->owned)
        free(ode);
#endif
}

/* Forget the step history and restart at (t0, ode->y), t0 internal: the FSAL stage is stale (y
 * may have jumped), the controller starts afresh, root functions get new reference signs. */
static void restart(struct dose_ode *ode, double t0)
{
    if (t0 != ode->tout_internal) { /* (a method switch at the last tout keeps it exact) */
        ode->tout_public = ode->epoch + t0;
        ode->tout_internal = t0;
    }
    ode->t = t0;
    ode->t_user = t0;
    ode->t_old = t0;
    ode->h_done = 0.0;
    ode->dir = 0;
    ode->have_step = 0;
    ode->have_f = 0;
    ode->h = 0.0;
    ode->rejected = 0;
    ode->nonfinite_run = 0;
    ode->last_fail_nonfinite = 0;
    ode->method->reset(ode);
    ode->roots.need_baseline = 1;
    memset(ode->roots.info, 0, sizeof ode->roots.info);
    ode->initialized = 1;
}

int dose_ode_init(dose_ode_t *ode, double t0, const double *y0)
{
    size_t i;
    if (ode == NULL || y0 == NULL || !isfinite(t0))
        return DOSE_EINVAL;
    for (i = 0; i < ode->n; i++)
        if (!isfinite(y0[i]))
            return DOSE_EINVAL;
    memmove(ode->y, y0, ode->n * sizeof *y0);
    ode->epoch = t0;
    ode->tout_internal = (double)NAN; /* the last run's tout means nothing now */
    restart(ode, 0.0);
    return DOSE_OK;
}

/* t - epoch, except for the times the caller was given (the integrator's and the caller's
 * points, the start of the last step, the last tout): those map back exactly, so that handing
 * one back is never taken as a point behind the caller's or outside the step. */
double dose_ode_internal_time(const struct dose_ode *ode, double t)
{
    if (t == ode->tout_public)
        return ode->tout_internal;
    if (t == dose_ode_public_time(ode, ode->t_user))
        return ode->t_user;
    if (t == dose_ode_public_time(ode, ode->t))
        return ode->t;
    if (t == dose_ode_public_time(ode, ode->t_old))
        return ode->t_old;
    return t - ode->epoch;
}

void dose_ode_state_at(const struct dose_ode *ode, double t, double *y)
{
    if (t == ode->t || !ode->have_step)
        memcpy(y, ode->y, ode->n * sizeof *y);
    else
        ode->method->dense(ode, t, y);
}

const ode_method_t *dose_ode_method_of(int method)
{
    switch (method) {
    case DOSE_METHOD_DOPRI5: return &dose_ode_method_dopri5;
    case DOSE_METHOD_RK4: return &dose_ode_method_rk4;
    case DOSE_METHOD_RODAS4: return &dose_ode_method_rodas4;
    case DOSE_METHOD_RODAS5P: return &dose_ode_method_rodas5p;
    default: return NULL;
    }
}

int dose_ode_method_info(int method, dose_ode_method_info_t *info)
{
    const ode_method_t *m = dose_ode_method_of(method);
    dose_ode_method_info_t full;
    if (m == NULL || info == NULL)
        return DOSE_EINVAL;
    memset(&full, 0, sizeof full);
    full.name = m->name;
    full.order = m->caps.order;
    full.error_order = m->caps.error_order;
    full.dense_order = m->caps.dense_order;
    full.uses_jacobian = m->caps.uses_jacobian;
    full.fixed_step = m->caps.fixed_step;
    full.long_steps = m->caps.long_steps;
    return dose_struct_copy_out(info, &full, sizeof full);
}

int dose_ode_set_method(dose_ode_t *ode, int method)
{
    const ode_method_t *m = dose_ode_method_of(method);
    if (ode == NULL || m == NULL)
        return DOSE_EINVAL;
    if (m == ode->method)
        return DOSE_OK;
    if (ode->initialized) {
        /* Go on from the caller's point with the new method, as after dose_ode_init there. */
        double tu = ode->t_user;
        if (tu != ode->t) {
            dose_ode_state_at(ode, tu, ode->yroot);
            memcpy(ode->y, ode->yroot, ode->n * sizeof *ode->y);
        }
        ode->method = m;
        ode->method_id = method;
        restart(ode, tu);
    } else {
        ode->method = m;
        ode->method_id = method;
        m->reset(ode);
    }
    return DOSE_OK;
}

int dose_ode_set_tolerances(dose_ode_t *ode, double rtol, double atol)
{
    size_t i;
    if (ode == NULL || !isfinite(rtol) || !(rtol > 0.0) || !isfinite(atol) || !(atol >= 0.0))
        return DOSE_EINVAL;
    ode->rtol = rtol;
    for (i = 0; i < ode->n; i++)
        ode->atol[i] = atol;
    return DOSE_OK;
}

int dose_ode_set_tolerances_v(dose_ode_t *ode, double rtol, const double *atol)
{
    size_t i;
    if (ode == NULL || atol == NULL || !isfinite(rtol) || !(rtol > 0.0))
        return DOSE_EINVAL;
    for (i = 0; i < ode->n; i++)
        if (!isfinite(atol[i]) || !(atol[i] >= 0.0))
            return DOSE_EINVAL;
    ode->rtol = rtol;
    memcpy(ode->atol, atol, ode->n * sizeof *atol);
    return DOSE_OK;
}

int dose_ode_set_max_steps(dose_ode_t *ode, uint64_t max_steps)
{
    if (ode == NULL)
        return DOSE_EINVAL;
    ode->max_steps = max_steps;
    return DOSE_OK;
}

int dose_ode_set_max_step_size(dose_ode_t *ode, double hmax)
{
    /* +inf is allowed: no limit but |tout - t| */
    if (ode == NULL || isnan(hmax) || !(hmax > 0.0))
        return DOSE_EINVAL;
    ode->hmax = hmax;
    return DOSE_OK;
}

int dose_ode_set_initial_step(dose_ode_t *ode, double h0)
{
    if (ode == NULL || !isfinite(h0) || h0 < 0.0)
        return DOSE_EINVAL;
    ode->h0 = h0;
    return DOSE_OK;
}

int dose_ode_set_pass_tout(dose_ode_t *ode, int on)
{
    if (ode == NULL || (on != 0 && on != 1))
        return DOSE_EINVAL;
    ode->pass_tout = on;
    return DOSE_OK;
}

int dose_ode_set_roots(dose_ode_t *ode, size_t ng, dose_root_fn g, const int *direction)
{
    size_t i;
    if (ode == NULL || ng > DOSE_ODE_MAX_ROOTS || (ng > 0 && g == NULL))
        return DOSE_EINVAL;
    if (direction != NULL)
        for (i = 0; i < ng; i++)
            if (direction[i] < -1 || direction[i] > 1)
                return DOSE_EINVAL;
    ode->ng = ng;
    ode->g = ng > 0 ? g : NULL;
    for (i = 0; i < DOSE_ODE_MAX_ROOTS; i++)
        ode->rootdir[i] = (direction != NULL && i < ng) ? direction[i] : 0;
    /* new functions: their signs at the caller's point are taken on the next advance */
    ode->roots.need_baseline = 1;
    memset(ode->roots.info, 0, sizeof ode->roots.info);
    return DOSE_OK;
}

int dose_ode_set_root_samples(dose_ode_t *ode, unsigned samples)
{
    if (ode == NULL || samples > MAX_ROOT_SAMPLES)
        return DOSE_EINVAL;
    ode->root_samples = samples;
    return DOSE_OK;
}

int dose_ode_set_jacobian(dose_ode_t *ode, dose_jac_fn jac)
{
    if (ode == NULL)
        return DOSE_EINVAL;
    ode->jac = jac; /* used by the stiff method; NULL: finite differences */
    return DOSE_OK;
}

int dose_ode_set_autonomous(dose_ode_t *ode, int autonomous)
{
    if (ode == NULL || (autonomous != 0 && autonomous != 1))
        return DOSE_EINVAL;
    ode->autonomous = autonomous; /* from the next Jacobian on */
    return DOSE_OK;
}

int dose_ode_root_info(const dose_ode_t *ode, int *which)
{
    if (ode == NULL || which == NULL)
        return DOSE_EINVAL;
    if (ode->ng > 0)
        memcpy(which, ode->roots.info, ode->ng * sizeof *which);
    return DOSE_OK;
}

int dose_ode_dense(const dose_ode_t *ode, double t_caller, double *y)
{
    double lo, hi, t;
    if (ode == NULL || y == NULL || !isfinite(t_caller))
        return DOSE_EINVAL;
    if (!ode->initialized)
        return DOSE_ESTATE;
    if (!ode->have_step) {
        if (t_caller != dose_ode_public_time(ode, ode->t))
            return DOSE_EINVAL;
        memcpy(y, ode->y, ode->n * sizeof *y);
        return DOSE_OK;
    }
    /* the step as the caller sees it; inside, the internal time is kept within the step */
    lo = dose_smaller(ode->t_old, ode->t);
    hi = dose_larger(ode->t_old, ode->t);
    if (t_caller < dose_ode_public_time(ode, lo) || t_caller > dose_ode_public_time(ode, hi))
        return DOSE_EINVAL;
    t = dose_larger(lo, dose_smaller(dose_ode_internal_time(ode, t_caller), hi));
    dose_ode_state_at(ode, t, y);
    return DOSE_OK;
}

int dose_ode_get_stats(const dose_ode_t *ode, dose_ode_stats_t *stats)
{
    if (ode == NULL || stats == NULL)
        return DOSE_EINVAL;
    return dose_struct_copy_out(stats, &ode->stats, sizeof ode->stats);
}

int dose_ode_reset_stats(dose_ode_t *ode)
{
    if (ode == NULL)
        return DOSE_EINVAL;
    memset(&ode->stats, 0, sizeof ode->stats);
    ode->nfail = 0;
    ode->stats.size = (uint32_t)sizeof(dose_ode_stats_t);
    return DOSE_OK;
}
