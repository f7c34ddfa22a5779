/*
 * dose.h - libdose, dynamics of volumetric liquid dosing systems (metering pumps).
 *
 * The whole public API in one C99 header:
 *   1. versions, error codes and conventions
 *   2. dose_ode_*   a self-contained ODE integrator (DOPRI5, RK4, a stiff Rosenbrock method)
 *                   with dense output and root finding
 *   3. dose_model_* the dosing-system model of docs/model.md: parameters by name, state,
 *                   dose_step (controller-driven) and dose_run_cycle (built-in controller)
 *
 * Conventions (docs/api.md has the details):
 *   - Functions that can fail return an int: DOSE_OK (0) or a positive status on success,
 *     a negative DOSE_E* code on failure. dose_strerror() names a code; dose_last_error()
 *     says what exactly went wrong on a model. A failed call changes nothing.
 *   - Structs that cross the API begin with `uint32_t size`, which the caller sets to
 *     sizeof(the struct) before the call. A newer library fills only the first `size`
 *     bytes of an older caller's struct, so structs may grow at their end without an ABI break.
 *   - Parameters cross by dotted name (dose_set/dose_get), never by struct layout.
 *   - No global mutable state: distinct objects may be used from distinct threads at once.
 *     One object must not be used from two threads at the same time.
 *   - Objects allocate only when created (dose_*_new); everything after that runs in the
 *     memory they were given. dose_*_init_in() places an object in caller memory instead.
 *   - All quantities are SI; pressures are absolute (Pa), angles in rad.
 *
 * SPDX-License-Identifier: MIT
 */
#ifndef DOSE_H
#define DOSE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(DOSE_BUILD_SHARED)
#define DOSE_API __declspec(dllexport)
#elif defined(__GNUC__) && __GNUC__ >= 4
#define DOSE_API __attribute__((visibility("default")))
#else
#define DOSE_API
#endif

/* ---------------------------------------------------------------------------------------------
 * 1. Versions and errors
 * ------------------------------------------------------------------------------------------- */

#define DOSE_VERSION_MAJOR 1
#define DOSE_VERSION_MINOR 2
#define DOSE_VERSION_PATCH 0
#define DOSE_VERSION_NUMBER (DOSE_VERSION_MAJOR * 10000 + DOSE_VERSION_MINOR * 100 + DOSE_VERSION_PATCH)

/** Run-time version, MAJOR*10000 + MINOR*100 + PATCH (compare with DOSE_VERSION_NUMBER). */
DOSE_API int dose_version(void);
/** Run-time version as "MAJOR.MINOR.PATCH". Static storage; never NULL. */
DOSE_API const char *dose_version_string(void);

/* The status and error codes, each with its dose_strerror text: one list for both.
 * X(name, value, text) */
#define DOSE_STATUS_CODES(X)                                                                       \
    X(DOSE_OK, 0, "success")                                                                       \
    X(DOSE_ROOT, 1, "stopped at a root of an event function") /* dose_ode_advance at a root */     \
    X(DOSE_EINVAL, -1, "invalid argument") /* a NULL pointer, NaN or otherwise invalid argument */ \
    X(DOSE_ENOMEM, -2, "out of memory or caller memory too small")                                 \
    X(DOSE_ESTEP, -3, "step size underflow") /* the integrator cannot go on */                     \
    X(DOSE_EMAXSTEPS, -4, "maximum number of steps reached") /* the step budget of one call */     \
    X(DOSE_ECALLBACK, -5, "a user callback failed") /* rhs, root, jacobian, hook, observer */      \
    X(DOSE_ENONFINITE, -6, "non-finite value (NaN or infinity) computed") /* by the integrator */ \
    X(DOSE_EUNKNOWN, -7, "unknown name") /* unknown parameter name or enumeration label */         \
    X(DOSE_ERANGE, -8, "value out of range") /* a value outside its documented bounds */           \
    X(DOSE_EINCONSISTENT, -9, "inconsistent parameters") /* valid alone, contradict each other */  \
    X(DOSE_ESTALL, -10, "cycle stalled: cycle.t_max reached") /* a cycle did not end in time */    \
    X(DOSE_ESTATE, -11, "call out of order") /* e.g. advance before init */                        \
    X(DOSE_ESINGULAR, -12, "singular iteration matrix") /* the stiff method's, stayed singular */ \
    X(DOSE_EMISUSE, -13, "called from inside a hook or observer of the same model") /* 1.2 */    \
    X(DOSE_EINTERRUPTED, -14, "interrupted") /* dose_interrupt or the progress callback; 1.2 */ \
    X(DOSE_FULL, 2, "the recorder's buffer is full: drain it and repeat the call") /* 1.2 */

#define DOSE_STATUS_ENUMERATOR_(name, value, text) name = (value),
enum { DOSE_STATUS_CODES(DOSE_STATUS_ENUMERATOR_) };

/** A short, static description of a status or error code; never NULL. */
DOSE_API const char *dose_strerror(int code);

/* ---------------------------------------------------------------------------------------------
 * 2. The ODE integrator
 *
 * Solves y' = f(t, y), y in R^n, with error control, dense output and root finding on g(t, y).
 * Methods: DOSE_METHOD_DOPRI5 (Dormand-Prince 5(4), Hairer's dopri5 step control; default),
 * DOSE_METHOD_RK4 (classic fixed-step Runge-Kutta, deterministic cost per step),
 * DOSE_METHOD_RODAS4 (L-stable Rosenbrock 4(3) with dense output, for stiff problems),
 * DOSE_METHOD_RODAS5P (Steinebach's L-stable Rosenbrock 5(4), dense output; since 1.1).
 *
 * Callback contract (as SUNDIALS): return 0 on success, > 0 for a recoverable failure (the
 * step is retried with a smaller size), < 0 to stop the integration with DOSE_ECALLBACK.
 * ------------------------------------------------------------------------------------------- */

typedef struct dose_ode dose_ode_t; /* opaque */

typedef int (*dose_rhs_fn)(double t, const double *y, double *dydt, void *user);
typedef int (*dose_root_fn)(double t, const double *y, double *g, void *user);
/** Jacobian J[i*n + j] = d f_i / d y_j (row-major n x n); fy = f(t, y) is given for free. */
typedef int (*dose_jac_fn)(double t, const double *y, const double *fy, double *jac, void *user);

enum { DOSE_METHOD_DOPRI5 = 0, DOSE_METHOD_RK4 = 1, DOSE_METHOD_RODAS4 = 2, DOSE_METHOD_RODAS5P = 3 };

/** The most root functions one integrator watches (storage is part of the object). */
#define DOSE_ODE_MAX_ROOTS 32

typedef struct dose_ode_stats {
    uint32_t size;      /* caller sets sizeof(dose_ode_stats_t) */
    uint64_t nfev;      /* right-hand-side evaluations (all of them, also for roots' sake) */
    uint64_t nsteps;    /* steps attempted */
    uint64_t naccept;   /* steps accepted */
    uint64_t nreject;   /* steps rejected by the error test */
    uint64_t nroots;    /* roots reported */
    int stiff;          /* DOPRI5's stiffness test has fired */
    double h_last;      /* size of the last accepted step */
    uint64_t njac;      /* Jacobian evaluations (stiff method) */
    uint64_t ndecomp;   /* LU factorizations (stiff method) */
} dose_ode_stats_t;

/** A new integrator for n equations; NULL on bad arguments (n == 0, f == NULL) or no memory.
 *  A library built with DOSE_NO_MALLOC has no allocator: NULL always; use dose_ode_init_in. */
DOSE_API dose_ode_t *dose_ode_new(size_t n, dose_rhs_fn f, void *user);
DOSE_API void dose_ode_free(dose_ode_t *ode);
/** Bytes dose_ode_init_in needs for n equations (0 if n is 0 or absurdly large). */
DOSE_API size_t dose_ode_size(size_t n);
/** Place an integrator in caller memory (suitably aligned for double, size >= dose_ode_size(n)).
 *  Returns the handle (== mem) or NULL on bad arguments. Do not call dose_ode_free on it. */
DOSE_API dose_ode_t *dose_ode_init_in(void *mem, size_t size, size_t n, dose_rhs_fn f, void *user);

DOSE_API int dose_ode_set_method(dose_ode_t *ode, int method);
/** Scalar tolerances: rtol > 0, atol >= 0 (defaults 1e-6, 1e-9). */
DOSE_API int dose_ode_set_tolerances(dose_ode_t *ode, double rtol, double atol);
/** Per-component absolute tolerances atol[0..n-1], copied. */
DOSE_API int dose_ode_set_tolerances_v(dose_ode_t *ode, double rtol, const double *atol);
/** Step budget per dose_ode_advance call (default 100000; 0 = unlimited). */
DOSE_API int dose_ode_set_max_steps(dose_ode_t *ode, uint64_t max_steps);
/** Largest step size (default: infinity, i.e. |tout - t|). */
DOSE_API int dose_ode_set_max_step_size(dose_ode_t *ode, double hmax);
/** First step size (0 = automatic, Hairer's HINIT; the default). For RK4 the fixed step. */
DOSE_API int dose_ode_set_initial_step(dose_ode_t *ode, double h0);
/** Watch ng <= DOSE_ODE_MAX_ROOTS root functions g; direction[i]: +1 rising only, -1 falling
 *  only, 0 both (copied; NULL = all 0). ng = 0 removes them. */
DOSE_API int dose_ode_set_roots(dose_ode_t *ode, size_t ng, dose_root_fn g, const int *direction);
/** Interior points at which g is sampled in every step, so that two sign changes inside one
 *  step are not missed (default 4; 0 compares the step's ends only). */
DOSE_API int dose_ode_set_root_samples(dose_ode_t *ode, unsigned samples);
/** A user Jacobian for the stiff method (NULL: finite differences, the default). */
DOSE_API int dose_ode_set_jacobian(dose_ode_t *ode, dose_jac_fn jac);
/** autonomous = 1: f does not depend on t, and the stiff methods skip df/dt (one evaluation of
 *  f per Jacobian). 0 (the default): df/dt by a forward difference. Since 1.1. */
DOSE_API int dose_ode_set_autonomous(dose_ode_t *ode, int autonomous);

/** (Re)start at (t0, y0): counters of the current run kept, step history and FSAL stage reset.
 *  Root functions that are exactly zero at t0 stay inactive until they move away from zero. */
DOSE_API int dose_ode_init(dose_ode_t *ode, double t0, const double *y0);
/** Integrate towards tout (either direction), writing the reached time and state.
 *  DOSE_OK: *t == tout. DOSE_ROOT: stopped at the earliest root, *t its time (see root_info);
 *  calling again goes on from there. On failure *t, y hold the last good point. */
DOSE_API int dose_ode_advance(dose_ode_t *ode, double tout, double *t, double *y);
/** One step: like dose_ode_advance, but returns after the next accepted step (DOSE_OK, *t its
 *  end, which may be tout) or at a root inside it (DOSE_ROOT); never passes tout. For callers
 *  that watch every step, as CVODE's CV_ONE_STEP mode with a stop time. */
DOSE_API int dose_ode_step(dose_ode_t *ode, double tout, double *t, double *y);
/** which[i] for i < ng: +1 g_i rose through 0, -1 fell, 0 no root, for the last DOSE_ROOT. */
DOSE_API int dose_ode_root_info(const dose_ode_t *ode, int *which);
/** The dense-output solution at any t inside the last accepted step. */
DOSE_API int dose_ode_dense(const dose_ode_t *ode, double t, double *y);
DOSE_API int dose_ode_get_stats(const dose_ode_t *ode, dose_ode_stats_t *stats);
/** Zero the counters of dose_ode_get_stats (the stiffness flag too). */
DOSE_API int dose_ode_reset_stats(dose_ode_t *ode);

/** What an integration method can do (dose_ode_method_info; since 1.2). A program (and the model)
 *  chooses by these, never by the method's number. */
typedef struct dose_ode_method_info {
    uint32_t size;       /* caller sets sizeof(dose_ode_method_info_t) */
    const char *name;    /* "dopri5", "rk4", "rodas4", "rodas5p" (static storage) */
    int order;           /* order of the solution */
    int error_order;     /* order of the embedded error estimate (0: no error control) */
    int dense_order;     /* order of the dense output */
    int uses_jacobian;   /* a (user or difference) Jacobian enters every step: implicit in it */
    int fixed_step;      /* steps of the size dose_ode_set_initial_step gives, no error control */
    int long_steps;      /* stable on stiff problems: steps may span much of a slow transient */
} dose_ode_method_info_t;

/** The capabilities of method (DOSE_METHOD_*); DOSE_EINVAL for an unknown one. Since 1.2. */
DOSE_API int dose_ode_method_info(int method, dose_ode_method_info_t *info);

/* ---------------------------------------------------------------------------------------------
 * 3. The dosing model
 * ------------------------------------------------------------------------------------------- */

typedef struct dose_model dose_model_t; /* opaque */

enum { DOSE_DRIVE_CAM = 0, DOSE_DRIVE_HYDRAULIC = 1 }; /* the paper's D */

/** Plunger modes of the hybrid automaton (cam drive: the direction the cam moves it). */
enum {
    DOSE_MODE_STUCK = 0,     /* at rest mid-stroke, held by static friction */
    DOSE_MODE_SLIDE_FWD = 1, /* moving, v > 0 (delivery) */
    DOSE_MODE_SLIDE_BWD = 2, /* moving, v < 0 (return / intake) */
    DOSE_MODE_AT_BOTTOM = 3, /* resting on the bottom stop, x = 0 */
    DOSE_MODE_AT_TOP = 4     /* resting on the top stop, x = L */
};

/** Flags of a cycle (dose_cycle_t.flags) */
enum {
    DOSE_FLAG_STALLED = 1,    /* cycle.t_max reached before the cycle ended */
    DOSE_FLAG_CAVITATION = 2, /* p_disp fell below liquid.vapor_pressure */
    DOSE_FLAG_STIFF = 4,      /* DOPRI5's stiffness test fired */
    DOSE_FLAG_RELIEF = 8      /* the hydraulic drive's relief valve was open (power.relief_pressure
                                 exceeded): the delivery was limited by the relief, not the drive */
};

/** Parameter kinds and bound flags (dose_param_info_t.flags) */
enum {
    DOSE_PARAM_REAL = 0,
    DOSE_PARAM_INTEGER = 1,   /* value must be integral */
    DOSE_PARAM_ENUM = 2,      /* value is an index into labels */
    DOSE_PARAM_KIND_MASK = 3,
    DOSE_PARAM_MIN_OPEN = 4,  /* value must be > min (else >= min) */
    DOSE_PARAM_MAX_OPEN = 8   /* value must be < max (else <= max) */
};

/** Which drives use a parameter (dose_param_info_t.drives, a bit mask) */
enum { DOSE_USED_BY_CAM = 1 << DOSE_DRIVE_CAM, DOSE_USED_BY_HYDRAULIC = 1 << DOSE_DRIVE_HYDRAULIC };

typedef struct dose_param_info {
    uint32_t size;              /* caller sets sizeof(dose_param_info_t) */
    int flags;                  /* DOSE_PARAM_* kind | bound flags */
    int drives;                 /* DOSE_USED_BY_* mask */
    int nlabels;                /* enumerations: number of labels (value = label index) */
    const char *name;           /* dotted name, e.g. "dispenser.bore" (static storage) */
    const char *unit;           /* SI unit, "" for dimensionless */
    const char *doc;            /* one-line description */
    const char *const *labels;  /* enumerations: nlabels labels, else NULL */
    double default_cam;         /* default for DOSE_DRIVE_CAM (dose_param_default: any drive) */
    double default_hydraulic;   /* default for DOSE_DRIVE_HYDRAULIC (kept for 1.0 callers) */
    double min, max;            /* bounds (see DOSE_PARAM_MIN_OPEN / _MAX_OPEN; +-inf if none) */
} dose_param_info_t;

typedef struct dose_state {
    uint32_t size;   /* caller sets sizeof(dose_state_t) */
    int mode;        /* DOSE_MODE_* */
    double t;        /* model time, s */
    double phi;      /* driven-shaft angle, rad */
    double omega;    /* driven-shaft speed, rad/s */
    double x;        /* plunger displacement, m (0 bottom .. L top) */
    double v;        /* plunger speed, m/s (> 0 delivery) */
    double p_pow;    /* power-chamber pressure, Pa (0 for the cam drive) */
    double p_disp;   /* dispenser-chamber pressure, Pa */
    double p7;       /* power-cylinder overflow pressure, Pa (constant) */
    double p8;       /* dispenser overflow pressure, Pa (constant) */
    double v_out;    /* volume delivered to the consumer since reset, m^3 */
    double v_in;     /* volume drawn from the tank since reset, m^3 */
    double e_motor;  /* energy given by the motor shaft since reset, J */
    double u;        /* control input last applied, 0..1 */
} dose_state_t;

/** What an observer sees: the state plus the flows and torques at that instant. */
typedef struct dose_sample {
    uint32_t size;        /* observer: set by the library; dose_get_sample: set by the caller */
    int mode;             /* DOSE_MODE_* */
    double t, phi, omega, x, v, p_pow, p_disp, p7, p8, v_out, v_in, e_motor, u;
    double q_delivery;    /* Q1, to the consumer, m^3/s */
    double q_supply;      /* Q2, from the tank, m^3/s */
    double q_unload;      /* power chamber to the pump inlet, m^3/s (hydraulic) */
    double motor_torque;  /* u * M_m(i*omega) at the motor shaft, N*m */
    double drive_torque;  /* u * M_m(i*omega) * i * eta_gear on the driven shaft, N*m */
    double load_torque;   /* pump g1*(p_pow - p0) or cam F_follower*s' on the driven shaft, N*m */
    double pressure_angle;/* cam pressure angle alpha, rad (0 for the hydraulic drive) */
    double q_relief;      /* power chamber through the relief valve to the pump inlet, m^3/s
                             (hydraulic; the last field: present when size covers it) */
} dose_sample_t;

/** The figures of one cycle (docs/model.md, "Cycle figures"). */
typedef struct dose_cycle {
    uint32_t size;                 /* caller sets sizeof(dose_cycle_t) */
    int flags;                     /* DOSE_FLAG_* */
    double t_start;                /* model time the cycle began, s */
    double duration;               /* s */
    double forward_duration;       /* delivery stroke (hydraulic: to x = L, 0 if x never got
                                      there; cam: the time spent in the rise), s */
    double v_delivered;            /* V_out over the cycle, m^3 */
    double v_intake;               /* V_in over the cycle, m^3 */
    double v_geometric;            /* A2 * L, m^3 */
    double volumetric_efficiency;  /* v_delivered / v_geometric */
    double p_disp_max, p_disp_min; /* Pa */
    double p_pow_max;              /* Pa (0 for the cam drive) */
    double omega_min, omega_max;   /* driven shaft, rad/s */
    double motor_torque_max;       /* at the motor shaft, N*m */
    double e_motor;                /* J */
    double mean_power;             /* e_motor / duration, W */
    double pressure_angle_max;     /* max |alpha|, rad (cam; 0 hydraulic) */
    uint64_t nsteps, nrejected, nfev, nevents;
    uint64_t njac, ndecomp;        /* stiff method's work */
} dose_cycle_t;

/** Motor hook: torque at the motor shaft (N*m) for motor speed omega_motor (rad/s). */
typedef double (*dose_motor_fn)(double omega_motor, void *user);
/** Cam hook: s[0] = s(phi) (m), s[1] = ds/dphi, s[2] = d2s/dphi2 for phi in [0, 2*pi).
 *  Return 0 on success, nonzero to stop the run (DOSE_ECALLBACK). A NaN or infinite s[k], like
 *  a motor hook's non-finite torque, stops it with DOSE_ECALLBACK too, the model at the last
 *  good point.
 *  Inside a hook or observer, a call that changes or runs the same model returns DOSE_EMISUSE
 *  and changes nothing; dose_model_free is deferred to the end of the running call. */
typedef int (*dose_cam_fn)(double phi, double s[3], void *user);
/** Observer: return 0 to go on, nonzero to stop the run (DOSE_ECALLBACK, state kept). */
typedef int (*dose_observer_fn)(const dose_sample_t *sample, void *user);

/** A new model of the given drive with every parameter at its default and the default initial
 *  state; NULL on a bad drive or no memory. A library built with DOSE_NO_MALLOC (docs/firmware.md)
 *  has no allocator: NULL always; place the model in caller memory with dose_model_init_in. */
DOSE_API dose_model_t *dose_model_new(int drive);
/** Free a model of dose_model_new. Called from inside one of m's hooks or observer, the model
 *  is freed when the call that runs the hook returns (that call's result is still returned). */
DOSE_API void dose_model_free(dose_model_t *m);
/** Bytes a model needs (for dose_model_init_in). */
DOSE_API size_t dose_model_size(void);
/** Place a model in caller memory (aligned for double, size >= dose_model_size()); NULL on
 *  bad arguments. Do not call dose_model_free on it. */
DOSE_API dose_model_t *dose_model_init_in(void *mem, size_t size, int drive);
DOSE_API int dose_model_drive(const dose_model_t *m);

/** Set a parameter by dotted name. Checks the value alone (finite, bounds, integral, label
 *  index); rules across parameters are checked by dose_validate and when a run starts. */
DOSE_API int dose_set(dose_model_t *m, const char *name, double value);
/** As dose_set, the value given as text: a number, or an enumeration label ("gear", "poly7").
 *  Built with DOSE_NO_MALLOC the library reads the number itself: decimal, not hexadecimal. */
DOSE_API int dose_set_string(dose_model_t *m, const char *name, const char *text);
DOSE_API int dose_get(const dose_model_t *m, const char *name, double *value);
/** What the last failed call on m was about; "" if none. Owned by m. */
DOSE_API const char *dose_last_error(const dose_model_t *m);
/** Check the rules that tie parameters together; the message names every parameter involved. */
DOSE_API int dose_validate(dose_model_t *m);

DOSE_API int dose_param_count(void);
DOSE_API int dose_param_info(int index, dose_param_info_t *info);
/** Index of a parameter by name, or DOSE_EUNKNOWN. */
DOSE_API int dose_param_find(const char *name);

DOSE_API int dose_set_motor(dose_model_t *m, dose_motor_fn f, void *user); /* NULL: Kloss */
DOSE_API int dose_set_cam(dose_model_t *m, dose_cam_fn f, void *user);     /* NULL: cam.law */

/** Back to the default initial state (docs/model.md), t = 0, integrals 0; parameters kept. */
DOSE_API int dose_reset(dose_model_t *m);
DOSE_API int dose_get_state(const dose_model_t *m, dose_state_t *s);
/** Set the state (t, phi, omega, x, v, p_pow, p_disp, v_out, v_in, e_motor, mode, u); p7, p8 come
 *  from the parameters. x must be within [0, L]; the mode must agree with x and v. The next
 *  dose_step restarts the integrator there (dose_snapshot_* save and restore a run whole). */
DOSE_API int dose_set_state(dose_model_t *m, const dose_state_t *s);

/** Advance exactly dt > 0 with the control input u in [0, 1] held, through any events. A tick
 *  with the same u as the last, when nothing was changed since (no dose_set, dose_set_state,
 *  dose_reset, hook, other run or failure), carries the integration on where the last left it;
 *  otherwise the integrator restarts at the tick's start (docs/api.md, "Ticks"). */
DOSE_API int dose_step(dose_model_t *m, double dt, double u);
/** One cycle with the built-in controller, its figures in *out (out may be NULL). The end state
 *  is the start of the next cycle. DOSE_ESTALL: cycle.t_max reached, the figures so far in *out,
 *  the model usable. */
DOSE_API int dose_run_cycle(dose_model_t *m, dose_cycle_t *out);

/** Call f at the start of every run, at every accepted step (interval 0) or at every multiple
 *  of `interval` seconds of model time (by dense output), and at every event (at the event, and
 *  again after the mode change when there is one). f NULL removes it. */
DOSE_API int dose_set_observer(dose_model_t *m, dose_observer_fn f, void *user, double interval);
/** The instantaneous sample (state, flows, torques) of the current state; the caller sets
 *  s->size (the library fills at most that many bytes). */
DOSE_API int dose_get_sample(const dose_model_t *m, dose_sample_t *s);
/** Integrator statistics accumulated since creation or the last reset of them. */
DOSE_API int dose_get_stats(const dose_model_t *m, dose_ode_stats_t *stats);

/* ---- drives by number and name, defaults per drive (since 1.2) ---------------------------- */

/** What a drive has, beyond the plunger and the dispenser every drive moves
 *  (dose_drive_info_t.reports): which state and figure members carry its values. */
enum {
    DOSE_REPORTS_SHAFT = 1,         /* a motor turns a driven shaft: phi, omega, torques, e_motor */
    DOSE_REPORTS_POWER_CHAMBER = 2, /* a power cylinder: p_pow, p7, q_unload, p_pow_max */
    DOSE_REPORTS_CAM = 4            /* a cam: pressure_angle, pressure_angle_max */
};

typedef struct dose_drive_info {
    uint32_t size;            /* caller sets sizeof(dose_drive_info_t) */
    const char *name;         /* "cam", "hydraulic": as the command line spells it (static) */
    const char *description;  /* one line */
    int reports;              /* DOSE_REPORTS_* */
} dose_drive_info_t;

/** The number of drives of this library; the drives are numbered 0 .. count - 1 (0 is
 *  DOSE_DRIVE_CAM, 1 DOSE_DRIVE_HYDRAULIC) and a parameter's DOSE_USED_BY_* bit is 1 << drive. */
DOSE_API int dose_drive_count(void);
DOSE_API int dose_drive_info(int drive, dose_drive_info_t *info);
/** The number of the drive of that name, or DOSE_EUNKNOWN. */
DOSE_API int dose_drive_find(const char *name);
/** The default of parameter `index` for a drive (any drive of dose_drive_count; the
 *  dose_param_info_t fields default_cam and default_hydraulic stay for callers of 1.0/1.1). */
DOSE_API int dose_param_default(int index, int drive, double *value);

/* ---- interrupting a run, its progress (since 1.2) ----------------------------------------- */

/** Stop the run in progress on m (dose_step, dose_run_cycle) at its next step boundary: it
 *  returns DOSE_EINTERRUPTED with the state of that boundary, consistent and resumable (the
 *  figures so far in the cycle's *out), and the request is used up. Safe to call from another
 *  thread or from a signal handler (one atomic store) and from a hook or observer of m. A request
 *  made while no run is in progress is dropped when the next run starts (as sqlite3_interrupt). */
DOSE_API void dose_interrupt(dose_model_t *m);

/** Progress callback: the model time t and the steps the running call has taken. Return 0 to go
 *  on, nonzero to stop the run as dose_interrupt does (DOSE_EINTERRUPTED). */
typedef int (*dose_progress_fn)(double t, uint64_t steps, void *user);
/** Call f during every run after each `every` accepted steps (every >= 1) and at every event.
 *  f NULL removes it. */
DOSE_API int dose_set_progress(dose_model_t *m, dose_progress_fn f, void *user, uint64_t every);

/* ---- the built-in controller on the caller's clock (since 1.2) ---------------------------- */

/** The built-in controller's memory between dose_run_for calls: the cycle under way, its
 *  controller and its figures so far. Plain data the caller holds: zero it and set size to begin;
 *  copy it, together with dose_get_state, to save a run and to go on from the copy exactly.
 *  The contents of `kept` are the library's own. */
typedef struct dose_cycle_run {
    uint32_t size;   /* caller sets sizeof(dose_cycle_run_t) */
    double kept[64]; /* library's */
} dose_cycle_run_t;

/** Advance exactly dt > 0 under the built-in limit-switch controller of dose_run_cycle, going
 *  on with the cycle *run holds (or beginning one at the present state): a cycle ends where
 *  dose_run_cycle's would and the next begins at once, as with repeated dose_run_cycle calls; a
 *  cycle that lasts cycle.t_max ends there with DOSE_FLAG_STALLED. Returns the number of cycles
 *  that ended within dt (>= 0), the figures of the last of them in *ended (untouched if none),
 *  and those of the cycle under way, up to now, in *current (either may be NULL; the caller sets
 *  its size). The integrator restarts at every call (unlike dose_step's ticks, which carry on). On failure the model, *run
 *  and *current hold the last good point. */
DOSE_API int dose_run_for(dose_model_t *m, double dt, dose_cycle_run_t *run, dose_cycle_t *current,
                          dose_cycle_t *ended);

/* ---- recording samples into caller memory (since 1.2) ------------------------------------- */

/** A recorder: the samples of the runs (those an observer with the same interval sees: the start
 *  of every run, every multiple of `interval` of model time or every accepted step, every event
 *  and the state after its mode change) written into arrays the caller owns, no call per sample.
 *  With lo and hi, each sample also carries the envelope of its interval: lo[k] and hi[k] hold
 *  the smallest and largest value of every member (t and mode too) among all the points the
 *  integrator gave since sample k - 1, up to and including sample k: every accepted step's end,
 *  every event, and the samples themselves (docs/api.md, "Recording"). The library keeps a
 *  pointer to the struct (dose_set_recorder) and updates `count` and `total`; the caller drains
 *  by reading samples[0 .. count) and setting count to 0, and may change the arrays and the
 *  capacity between calls. */
typedef struct dose_recorder {
    uint32_t size;          /* caller sets sizeof(dose_recorder_t) */
    uint32_t sample_size;   /* caller sets sizeof(dose_sample_t): the stride of the arrays */
    double interval;        /* sampling interval, s, finite >= 0; 0: every accepted step */
    dose_sample_t *samples; /* capacity samples (caller's memory) */
    dose_sample_t *lo, *hi; /* NULL, or capacity samples each: the envelope (both or neither) */
    size_t capacity;        /* samples each array holds, >= 2 */
    size_t count;           /* samples in the arrays now (library: += ; caller: = 0 to drain) */
    uint64_t total;         /* samples written since dose_set_recorder (library's count) */
} dose_recorder_t;

/** Record the runs of m into *rec (NULL: stop recording), which must stay valid while it is
 *  set. When the arrays are full, dose_step and dose_run_cycle return DOSE_FULL (2, a success)
 *  with the run suspended between two steps: drain or grow the arrays and repeat the same call
 *  (same arguments) to go on exactly where it stopped, as if the arrays had been large enough;
 *  nothing is lost or repeated. Any other change to the model (a parameter, the state, another
 *  kind of run) abandons the suspended run at its last step boundary. A run that begins with
 *  fewer than 2 free places returns DOSE_FULL at once, having changed nothing. dose_run_for
 *  refuses to run while a recorder is set (DOSE_ESTATE). */
DOSE_API int dose_set_recorder(dose_model_t *m, dose_recorder_t *rec);
/* ---- tabulated laws: a measured motor curve and cam lift (since 1.2) ----------------------- */

/** The motor's torque over its speed from a table: n >= 2 rows, omega_motor[k] (rad/s, at the
 *  motor shaft, strictly increasing) and torque[k] (N*m), finite. The arrays stay the caller's
 *  and must outlive their use (the model keeps the pointers; nothing is copied or allocated).
 *  Interpolated by monotone piecewise cubics (Fritsch-Carlson / PCHIP): continuous with their
 *  slope, never overshooting the rows. Outside the rows the end torques are held (slope 0): the
 *  integrator's trial stages evaluate the motor far beyond the speeds the shaft reaches
 *  (docs/api.md, "Hooks and tables"). The rows must cover 0 .. motor.sync_speed (the run starts
 *  there), a rule checked by dose_validate and when a run starts. One motor at a time: the table
 *  replaces a motor hook, dose_set_motor replaces the table; (NULL, NULL, 0) removes it (Kloss). */
DOSE_API int dose_set_motor_table(dose_model_t *m, const double *omega_motor, const double *torque, size_t n);

/** Doubles of workspace dose_set_cam_table needs for n rows (3n); 0 for fewer than 5 rows. */
DOSE_API size_t dose_cam_table_work_size(size_t n);
/** The cam's lift over one turn from a table (the cam drive; used while cam.law = table): n >= 5
 *  rows phi[k] (rad, strictly increasing from 0 to 2*pi, each end within 1e-6 rad) and lift[k]
 *  (m), the last row repeating the first. The lift rises from its lowest row to its highest
 *  (the rise: forward_duration is the time spent there), may dwell there, falls back (the
 *  return) and may dwell at the bottom: once per turn, else DOSE_EINVAL naming the row. It is
 *  measured from its lowest row and scaled to plunger.stroke, which its range must equal to
 *  within 0.5 % (a rule of dose_validate). Interpolated by a periodic cubic spline: lift, slope
 *  and curvature continuous over the turn, also where it closes. The coefficients go to the
 *  caller's work (nwork >= dose_cam_table_work_size(n) doubles, not overlapping the rows); rows
 *  and work stay the caller's and must outlive their use (nothing is allocated). A model at its
 *  default initial state moves to the new table's lowest point. (NULL, NULL, 0, NULL, 0)
 *  removes the table. */
DOSE_API int dose_set_cam_table(dose_model_t *m, const double *phi, const double *lift, size_t n, double *work,
                                size_t nwork);
/* ---- snapshots: the whole state of a run, to go on from it bit for bit (since 1.2) --------- */

/** Bytes a snapshot takes (the same for every drive of this build). */
DOSE_API size_t dose_snapshot_size(void);
/** Save everything that makes m's next calls what they will be, into buf (size >=
 *  dose_snapshot_size(), any alignment): the parameters, the state, the integrator where dose_step
 *  carries it on, the counters. Not saved: the hooks, observer, progress callback and their user
 *  pointers (the caller's; a restored model keeps its own). Plain bytes: they may be copied,
 *  stored and restored in another model of the same drive and build, also in another process.
 *  Refused (DOSE_EMISUSE) inside a hook or observer: a run mid-way is no point to go on from. */
DOSE_API int dose_snapshot_save(const dose_model_t *m, void *buf, size_t size);
/** Make m what it was when buf was saved: the same calls then give the same results, to the bit.
 *  A snapshot of another drive, build or version (or damaged bytes) is refused with DOSE_EINVAL
 *  and changes nothing. */
DOSE_API int dose_snapshot_restore(dose_model_t *m, const void *buf, size_t size);

#ifdef __cplusplus
}
#endif
#endif /* DOSE_H */
