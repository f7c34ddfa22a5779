/*
 * run_for.c - dose_run_for: the built-in cycle controller of dose_run_cycle, advanced by the
 * caller's time steps. The controller's memory (the run context, the drive's run data, the
 * cycle's tracker and work) lives in the caller's dose_cycle_run_t between calls, so that the
 * model stays the plain state dose_get_state reports and a run can be saved and resumed by
 * copying two structs. A cycle's times are counted from its epoch (clock.c), which the memory
 * keeps: each cycle begins by moving the model's epoch to its start, as dose_run_cycle does, and
 * a call that goes on with it puts the model back onto that epoch first.
 */
#include <math.h>
#include <string.h>

#include "model/model_internal.h"
#include "model/plausible.h"
#include "model/run.h"

#define CYCLE_UNDER_WAY 0x646f7365u /* "dose": tells a cycle under way from a zeroed struct */
/* room for a drive's run data (drive.h, run_data_size) in the caller's struct */
#define DOSE_DRIVE_RUN_DATA_BYTES 128

typedef struct cycle_memory {
    uint32_t under_way; /* 0 or CYCLE_UNDER_WAY */
    int drive;          /* the drive whose cycle it is */
    run_context_t run;
    cycle_tracker_t tracker;
    dose_ode_stats_t work; /* the integrator's work in the cycle's pieces so far */
    double clock_hi, clock_lo;    /* the epoch the cycle's times count from (clock.c) */
    double t_last, t_public_last; /* the model's time since it, and the public time, at the last call's end */
    double drive_run[DOSE_DRIVE_RUN_DATA_BYTES / sizeof(double)];
} cycle_memory_t;

/* the memory fits into the public struct's storage (a C99 compile-time check) */
typedef char cycle_memory_fits[sizeof(cycle_memory_t) <= sizeof(((dose_cycle_run_t *)0)->kept) ? 1 : -1];

static void add_work(dose_ode_stats_t *total, const dose_ode_stats_t *piece)
{
    total->nfev += piece->nfev, total->nsteps += piece->nsteps, total->naccept += piece->naccept;
    total->nreject += piece->nreject, total->nroots += piece->nroots;
    total->njac += piece->njac, total->ndecomp += piece->ndecomp;
    total->stiff |= piece->stiff;
    if (piece->naccept > 0) total->h_last = piece->h_last;
}

static int check_arguments(dose_model_t *m, double dt, const dose_cycle_run_t *run, const cycle_memory_t *mem,
                           const dose_cycle_t *current, const dose_cycle_t *ended)
{
    if (!(dt > 0.0) || !isfinite(dt)) return dose_model_fail(m, DOSE_EINVAL, "dose_run_for: dt = %g: must be a finite number > 0", dt);
    if (!(m->t + dt > m->t))
        return dose_model_fail(m, DOSE_EINVAL, "dose_run_for: dt = %g is below the time resolution at t = %g", dt, m->t);
    if (run->size < sizeof(dose_cycle_run_t))
        return dose_model_fail(m, DOSE_EINVAL, "dose_run_for: run->size = %u: must be sizeof(dose_cycle_run_t) = %u",
                               (unsigned)run->size, (unsigned)sizeof(dose_cycle_run_t));
    if ((current != NULL && current->size < sizeof(uint32_t)) || (ended != NULL && ended->size < sizeof(uint32_t)))
        return dose_model_fail(m, DOSE_EINVAL, "dose_run_for: a cycle's size is not set (use sizeof(dose_cycle_t))");
    if (m->ops->run_data_size > sizeof mem->drive_run ||
        m->ops->run_data_offset + m->ops->run_data_size > m->ops->data_size)
        return dose_model_fail(m, DOSE_EINVAL, "dose_run_for: the %s drive's run data (%u bytes) does not fit into "
                               "dose_cycle_run_t (%u bytes)", m->ops->name, (unsigned)m->ops->run_data_size,
                               (unsigned)sizeof mem->drive_run);
    if (mem->under_way == 0) return DOSE_OK;
    if (mem->under_way != CYCLE_UNDER_WAY || mem->run.control != CONTROL_CYCLE)
        return dose_model_fail(m, DOSE_EINVAL, "dose_run_for: *run is neither zeroed nor left by dose_run_for");
    if (mem->drive != m->drive)
        return dose_model_fail(m, DOSE_EINVAL, "dose_run_for: *run holds a cycle of another drive (%d, the model's is %d)",
                               mem->drive, m->drive);
    const double t_began = mem->clock_hi + (mem->clock_lo + mem->tracker.t_start);
    if (!(t_began <= dose_model_time(m)))
        return dose_model_fail(m, DOSE_EINVAL, "dose_run_for: *run's cycle began at t = %.9g s, after the model's t = %.9g s "
                               "(zero *run to begin a new cycle)", t_began, dose_model_time(m));
    return DOSE_OK;
}

/* The drive's run data between the model and the memory (drive.h, run_data_offset). */
static void put_drive_run(dose_model_t *m, const cycle_memory_t *mem)
{
    memcpy((char *)dose_own_data(m) + m->ops->run_data_offset, mem->drive_run, m->ops->run_data_size);
}

static void keep_drive_run(const dose_model_t *m, cycle_memory_t *mem)
{
    memcpy(mem->drive_run, (const char *)dose_own_data_const(m) + m->ops->run_data_offset, m->ops->run_data_size);
}

/* The model onto the epoch of the cycle under way, its public time kept: to the bit where it is
 * the time the last call ended at (the state saved then and set back, in this or another model). */
static void put_clock(dose_model_t *m, const cycle_memory_t *mem)
{
    if (m->clock_hi == mem->clock_hi && m->clock_lo == mem->clock_lo) return;
    const double t_public = dose_model_time(m);
    m->clock_hi = mem->clock_hi, m->clock_lo = mem->clock_lo;
    m->t = t_public == mem->t_public_last ? mem->t_last : dose_model_time_since_epoch(m, t_public);
}

/* The figures of the cycle under way; at the instant one ended and none has begun, an empty one. */
static void fill_current(const dose_model_t *m, const cycle_memory_t *mem, dose_cycle_t *current)
{
    if (current == NULL) return;
    if (mem->under_way) {
        dose_run_fill_cycle(m, &mem->tracker, &mem->work, current);
        return;
    }
    dose_cycle_t empty;
    memset(&empty, 0, sizeof empty);
    empty.size = current->size < sizeof empty ? current->size : (uint32_t)sizeof empty;
    empty.t_start = dose_model_time(m);
    empty.v_geometric = m->derived.v_geometric;
    memcpy(current, &empty, empty.size);
}

static int run_for(dose_model_t *m, double dt, dose_cycle_run_t *run, dose_cycle_t *current, dose_cycle_t *ended)
{
    cycle_memory_t mem;
    memcpy(&mem, run->kept, sizeof mem);
    int rc = check_arguments(m, dt, run, &mem, current, ended);
    if (rc == DOSE_OK && m->recorder != NULL)
        return dose_model_fail(m, DOSE_ESTATE, "dose_run_for: a recorder is set (dose_set_recorder): it records "
                               "dose_step and dose_run_cycle; remove it, or observe with dose_set_observer");
    if (rc == DOSE_OK) rc = dose_run_prepare(m);
    if (rc != DOSE_OK) return rc;

    if (mem.under_way) put_clock(m, &mem);
    double t_target = m->t + dt;
    int cycles_ended = 0;
    while (m->t < t_target) {
        static const run_start_t new_cycle = {CONTROL_CYCLE, 1.0};
        const int going_on = mem.under_way != 0;
        if (going_on) {
            m->run = mem.run;
            put_drive_run(m, &mem);
        } else {
            /* a cycle counts from its start, as dose_run_cycle's: the target moves with the epoch */
            t_target -= m->t;
            dose_model_clock_rebase(m);
            mem.clock_hi = m->clock_hi, mem.clock_lo = m->clock_lo;
            memset(&mem.work, 0, sizeof mem.work);
            mem.work.size = sizeof mem.work;
        }
        /* the instant dose_run_cycle would call the cycle stalled, computed as it does */
        const double t_stall = (going_on ? mem.tracker.t_start : m->t) + m->params.cycle_t_max;
        dose_ode_stats_t piece;
        rc = dose_run_piece(m, t_stall < t_target ? t_stall : t_target, going_on ? NULL : &new_cycle, &mem.tracker,
                            &piece);
        mem.under_way = CYCLE_UNDER_WAY;
        mem.drive = m->drive;
        mem.run = m->run;
        keep_drive_run(m, &mem);
        add_work(&mem.work, &piece);
        if (rc != DOSE_OK) break;
        if (m->run.cycle_done || m->t >= t_stall) {
            if (!m->run.cycle_done) m->run.flags |= DOSE_FLAG_STALLED;
            dose_run_fill_cycle(m, &mem.tracker, &mem.work, ended);
            cycles_ended++;
            mem.under_way = 0;
        }
    }
    if (rc == DOSE_OK) rc = dose_check_result(m, &mem.tracker); /* no success with an impossible state */
    mem.t_last = m->t, mem.t_public_last = dose_model_time(m);
    fill_current(m, &mem, current);
    memcpy(run->kept, &mem, sizeof mem);
    return rc != DOSE_OK ? rc : cycles_ended;
}

int dose_run_for(dose_model_t *m, double dt, dose_cycle_run_t *run, dose_cycle_t *current, dose_cycle_t *ended)
{
    if (m == NULL || run == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE; /* from inside a hook or observer of m */
    dose_model_enter(m);
    return dose_model_leave(m, run_for(m, dt, run, current, ended));
}
