/* The model object: what the core keeps for every drive, and the drive's block (drive.h). */
#ifndef DOSE_MODEL_INTERNAL_H
#define DOSE_MODEL_INTERNAL_H

#include "dose.h"
#include "model/drive.h"
#include "model/params.h"
#include "struct_copy.h"
#include "model/interrupt.h"
#include "model/tables.h"

#define DOSE_MODEL_MAX_STATES 9
#define DOSE_MODEL_ERROR_SIZE 512
#define DOSE_MODEL_MAX_ROOTS 16
/* Room for the parameters of all drives of the registry and for the model's drive's data. */
#define DOSE_DRIVE_PARAMS_DOUBLES 64
#define DOSE_DRIVE_DATA_DOUBLES 32
/* Room for a run the recorder suspended (recorder.h) */
#define DOSE_SUSPENSION_DOUBLES 62

/* The shared derived constants (docs/model.md section 2, "Derived constants"); a drive keeps its own in
 * its data struct. */
typedef struct model_derived {
    double A2, A4;                  /* dispenser piston areas, m^2 */
    double B4, B6, B8;              /* friction coefficients */
    double K2;                      /* the dispenser's effective compressibility, 1/Pa */
    /* The power piston on the plunger's other side, set by a drive that has one (the hydraulic
     * drive), else 0: its areas, seal friction coefficients and rod-chamber pressure p7. */
    double A1, A3, B5, B7, p7;
    double inertia;                 /* I = I_motor*i^2 + I_shaft */
    double inv_inertia, inv_plunger_mass; /* 1/I, 1/m: the right-hand sides multiply */
    double breakaway_fixed;         /* F0 + B7|p7| + B8|p8|: the part of F_fric(0) no state moves */
    double force_fixed;             /* -A3 p7 + A4 p8 - c x0: the part of P no state moves */
    double v_geometric;             /* A2*L */
    double pressure_scale;          /* the design's largest pressure or liquid modulus (plausible.c) */
} model_derived_t;

/* The last failure of a call on a model (dose_last_error). */
typedef struct model_error {
    int code;                        /* its DOSE_E* code, 0 after a success that clears it */
    char text[DOSE_MODEL_ERROR_SIZE];
} model_error_t;

/* The busy guard (docs/api.md, "The error contract"): how many calls that may call the model's
 * hooks or observer are in progress on it, and whether dose_model_free was called from inside
 * one (the model is freed when the outermost of them returns). */
typedef struct model_guard {
    int busy;
    int free_pending;
} model_guard_t;

/* What the built-in cycle controller of a run is doing. */
typedef enum { CONTROL_HELD = 0, CONTROL_CYCLE = 1 } control_kind_t;

typedef struct run_context {
    control_kind_t control;
    int reached_top;        /* cycle: the top sensor fired, the motor switched off */
    int cycle_done;
    double t_forward_end;   /* when the delivery stroke ended (NAN until then) */
    uint64_t nevents;
    int flags;              /* DOSE_FLAG_* seen during the run */
} run_context_t;

/* Thresholds the events need, derived from the run's tolerances and handed down by the run
 * (run.c) at its start: a valve's kink closer than `pressure` to the state is not resolved
 * (the Jacobian's valve entries), a halt counts `speed` beyond zero (0 before the first run). */
typedef struct event_thresholds {
    double pressure, speed;
} event_thresholds_t;

struct dose_model {
    int drive;
    int owns_memory;
    const dose_drive_t *ops;
    model_params_t params;
    /* every drive's parameters (dose_drive_params_offset), the model's drive's own at own_params */
    double drive_params[DOSE_DRIVE_PARAMS_DOUBLES];
    size_t own_params;
    model_derived_t derived;
    double drive_data[DOSE_DRIVE_DATA_DOUBLES]; /* the drive's data struct (drive.h) */

    /* state */
    double t, u;            /* t: time since the clock's epoch (clock.c) */
    double clock_hi, clock_lo; /* the epoch, an exact sum of two doubles (clock.c) */
    /* dose_step carries on (run.c, docs/api.md "Ticks"): the integrator is where the last tick
     * left it, its step past the tick's end, and nothing changed since; tick_lo: the exact time
     * since the run's start is t + tick_lo (clock.c, dose_model_tick_end) */
    int carry;
    double tick_lo;
    int mode;
    int follows_defaults;   /* still the default initial state: follows parameter changes */
    plant_state_t plant;
    /* The shaft angle and the integrals V_out, V_in and E_m grow without bound over a run; the
     * integrator carries their change since the segment's start, this origin (set at every
     * restart, run.c), so that its relative tolerance applies to what a segment adds rather
     * than to a total that grows cycle after cycle. The other fields are 0. */
    plant_state_t origin;
    /* root k fired this segment and stays silent until the next restart, holding the sign it
     * crossed to (+1/-1); 0: live */
    signed char quiet_sign[DOSE_MODEL_MAX_ROOTS];
    event_thresholds_t thresholds;
    int long_steps;         /* the run's method takes long steps (its capabilities, run.c) */
    int fixed_step;         /* the run's method takes steps of a fixed size */

    /* hooks */
    dose_motor_fn motor_hook;
    void *motor_user;
    dose_cam_fn cam_hook;
    void *cam_user;
    dose_observer_fn observer;
    void *observer_user;
    double observer_interval;

    run_context_t run;
    dose_ode_stats_t stats_total; /* finished runs */
    /* The last failure: its code and message, set together by dose_model_fail. The one member
     * a call on a const model may change (docs/api.md, "Errors"): reached through this pointer
     * to error_storage. */
    model_error_t *error;
    model_error_t error_storage;
    dose_ode_t *ode;             /* lives in the same block, after the struct */
    /* The busy guard, reached through this pointer to guard_storage so that a call on a const
     * model that runs a hook (dose_get_sample) counts as well. */
    model_guard_t *guard;
    model_guard_t guard_storage;
    /* dose_interrupt's request: written from any thread or a signal handler, read at every step
     * boundary of a run (interrupt.c). */
    dose_interrupt_flag_t interrupt;
    /* the progress callback (dose_set_progress): every progress_every accepted steps and at
     * every event */
    dose_progress_fn progress;
    void *progress_user;
    uint64_t progress_every;
    /* From here to the end: the caller's (its recorder and tables), which a snapshot leaves out
     * and a restore keeps (snapshot.c checks that they stay the last members). */
    /* the recorder (dose_set_recorder, recorder.c): the caller's struct, the recorder's next grid
     * time (public time), the envelope of the points since its last sample (empty: !recorder_seen)
     * and a run it suspended (run_suspension_t of recorder.h) */
    dose_recorder_t *recorder;
    double recorder_next_grid;
    int recorder_seen;
    dose_sample_t recorder_lo, recorder_hi;
    double suspended[DOSE_SUSPENSION_DOUBLES];
    /* laws given as tables of the caller's (tables.h): the motor's torque (instead of the Kloss
     * law or a hook: dose_set_motor_table) and the cam's lift (cam.law = table) */
    dose_motor_table_t motor_table;
    dose_cam_table_t cam_table;
};

/* The drive's own parameter struct and data struct of a model. */
static inline const void *dose_own_params(const dose_model_t *m)
{
    return (const char *)m->drive_params + m->own_params;
}
static inline void *dose_own_data(dose_model_t *m) { return m->drive_data; }
static inline const void *dose_own_data_const(const dose_model_t *m) { return m->drive_data; }

/* The value of root function k: its live value, or the constant sign it crossed to once it has
 * fired in this segment (a constant on the far side never crosses again). */
static inline double dose_quiet_or_live(const dose_model_t *m, int k, double live)
{
    return m->quiet_sign[k] != 0 ? (double)m->quiet_sign[k] : live;
}

/* The roots among `roots` that fired (which[k] = +1 rose, -1 fell) fall silent, on their new side. */
static inline void dose_silence_fired(dose_model_t *m, const int *which, const int *roots, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (which[roots[k]] != 0) m->quiet_sign[roots[k]] = (signed char)which[roots[k]];
}

void dose_model_derive(dose_model_t *m);
/* Record a failure: its code and message together (the message from fmt); returns code. */
int dose_model_fail(const dose_model_t *m, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
double dose_motor_torque(const dose_model_t *m, double omega_m);
/* Breakaway force F_fric(0) and driving force P of the plunger for a state (p_pow: the power
 * chamber's pressure, 0 without one). */
double dose_plunger_breakaway(const dose_model_t *m, double p_pow, double p_disp);
double dose_plunger_driving_force(const dose_model_t *m, double x, double p_pow, double p_disp);
double dose_plunger_friction(const dose_model_t *m, double v, double p_pow, double p_disp);
/* dose_set_state's rules for a plunger with its own state: x in [0, L], the mode agrees with x, v. */
int dose_plunger_check_state(const dose_model_t *m, const dose_state_t *s);
/* Q1 (delivery valve, to the consumer) and Q2 (supply valve, from the tank) at p_disp. */
void dose_dispenser_valve_flows(const dose_model_t *m, double p_disp, double *q_out, double *q_in);
int dose_model_validate(dose_model_t *m);
/* clock.c: the public time of the model's time t (m->t: dose_model_time), and back; the epoch
 * set to a public time (t = 0 there) or moved to the current time (m->t = 0, the public time
 * kept). */
double dose_model_time_at(const dose_model_t *m, double t);
double dose_model_time(const dose_model_t *m);
double dose_model_time_since_epoch(const dose_model_t *m, double t_public);
void dose_model_clock_set(dose_model_t *m, double t_public);
void dose_model_clock_rebase(dose_model_t *m);
/* A tick of dt that goes on from the run's time m->t: its end (the double nearest the exact
 * time) in *t_end and what that double lacks of it in *lo, for dose_model_clock_tick_done after
 * the tick, which keeps the public time exact: the epoch takes up the difference. */
void dose_model_tick_end(const dose_model_t *m, double dt, double *t_end, double *lo);
void dose_model_clock_tick_done(dose_model_t *m, double lo);
/* The busy guard: a call that changes or runs the model refuses (DOSE_EMISUSE) while the model
 * is busy; a call that may run a hook enters before and leaves after (leave frees the model
 * when dose_model_free was deferred: the caller must not touch it then, and returns rc). */
int dose_model_refuse_busy(const dose_model_t *m);
void dose_model_enter(const dose_model_t *m);
int dose_model_leave(const dose_model_t *m, int rc);
/* The motor torque was not finite: the failure, naming the hook or the Kloss law's parameters. */
int dose_motor_torque_failed(const dose_model_t *m, double omega_m);

#endif
