/* The model object and the interface between the generic run loop and the two drives. */
#ifndef DOSE_MODEL_INTERNAL_H
#define DOSE_MODEL_INTERNAL_H

#include "dose.h"
#include "model/params.h"

#define MODEL_MAX_STATES 9
#define MODEL_ERROR_SIZE 512
#define MODEL_MAX_ROOTS 16

/* Constants derived from the parameters once per change (docs/model.md, "Derived constants"). */
typedef struct model_derived {
    double A1, A2, A3, A4;          /* piston areas, m^2 */
    double B4, B5, B6, B7, B8;      /* friction coefficients */
    double K1, K2;                  /* effective compressibilities, 1/Pa */
    double g1, g2;                  /* pump torque and delivery per radian, m^3/rad */
    double inertia;                 /* I = I_motor*i^2 + I_shaft */
    double inv_inertia, inv_plunger_mass; /* 1/I, 1/m: the right-hand sides multiply */
    double cam_inertial_mass;       /* m / (1 - mu_cam), the follower's mass seen by the cam */
    double breakaway_fixed;         /* F0 + B7|p7| + B8|p8|: the part of F_fric(0) no state moves */
    double force_fixed;             /* -A3 p7 + A4 p8 - c x0: the part of P no state moves */
    double v_geometric;             /* A2*L */
    double cam_s0;                  /* sqrt(R0^2 - e^2) */
    double phase_start[4], phase_length[4]; /* cam phases within one revolution */
} model_derived_t;

/* The integrator's state vector of each drive (hydraulic.c, cam_drive.c, jacobian.c). */
enum {
    HYD_PHI, HYD_OMEGA, HYD_X, HYD_V, HYD_P_POW, HYD_P_DISP, HYD_V_OUT, HYD_V_IN, HYD_E_MOTOR,
    HYD_N_STATES
};
enum { CAM_PHI, CAM_OMEGA, CAM_P_DISP, CAM_V_OUT, CAM_V_IN, CAM_E_MOTOR, CAM_N_STATES };

/* The physical state in named form; the drives pack it into the integrator's vector. */
typedef struct plant_state {
    double phi, omega, x, v, p_pow, p_disp, v_out, v_in, e_motor;
} plant_state_t;

/* What the built-in cycle controller of a run is doing. */
typedef enum { CONTROL_HELD = 0, CONTROL_CYCLE = 1 } control_kind_t;

typedef struct run_context {
    control_kind_t control;
    int reached_top;        /* hydraulic cycle: x reached L, u switched to 0 */
    int cycle_done;
    double t_forward_end;   /* when the delivery stroke ended (NAN until then) */
    double phi_cycle_end;   /* cam cycle: the angle that ends the revolution */
    int in_rise;            /* cam: the current segment is the rise */
    double t_rise_start;    /* cam: when the current rise began */
    double rise_time;       /* cam: time spent in rises this cycle */
    uint64_t nevents;
    int flags;              /* DOSE_FLAG_* seen during the run */
} run_context_t;

struct model_drive;

struct dose_model {
    int drive;
    int owns_memory;
    const struct model_drive *ops;
    model_params_t params;
    model_derived_t derived;

    /* state */
    double t, u;
    int mode;
    int pristine;           /* still the default initial state: follows parameter changes */
    plant_state_t x;
    /* The shaft angle and the integrals V_out, V_in and E_m grow without bound over a run; the
     * integrator carries their change since the segment's start, this origin (set at every
     * restart, run.c), so that its relative tolerance applies to what a segment adds rather
     * than to a total that grows cycle after cycle. The other fields are 0. */
    plant_state_t origin;
    /* cam drive: the phase frozen for the current segment */
    int cam_phase;
    double cam_phase_start; /* absolute angle at which the current phase began */
    int cam_direction;      /* sign of omega frozen for the segment */
    int cam_motion_sign;    /* sign of v frozen for the segment (friction) */
    int cam_stuck;          /* the shaft held at rest by static friction for the segment */
    /* root k fired this segment and stays silent until the next restart, holding the sign it
     * crossed to (+1/-1); 0: live */
    signed char quiet_sign[MODEL_MAX_ROOTS];
    /* The solver's absolute tolerance on p_disp, set by configure_solver at each run's start
     * (0 before the first run): a valve's kink this close to the state is not resolved, and
     * the Jacobian's valve entries treat it so (jacobian.c). */
    double pressure_atol;
    double velocity_atol; /* the run's absolute tolerance of v (omega for the cam): a halt's resolution */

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
    char *error;                 /* -> error_storage: writable from const-model calls too */
    char error_storage[MODEL_ERROR_SIZE];
    dose_ode_t *ode;             /* lives in the same block, after the struct */
};

/* What each drive provides to the generic run loop (hydraulic.c, cam_drive.c). */
typedef struct model_drive {
    size_t n_states;
    size_t n_roots;
    void (*pack)(const dose_model_t *m, double *y);
    void (*unpack)(dose_model_t *m, const double *y);
    dose_rhs_fn rhs;             /* user pointer: the model */
    /* Analytic df/dy of rhs in the same frozen segment (jacobian.c), for the stiff method. */
    dose_jac_fn jacobian;
    dose_root_fn roots;
    const int *root_directions;
    /* Freeze what the coming segment's equations depend on (mode, phase, signs). */
    void (*begin_segment)(dose_model_t *m);
    /* Apply the roots that fired (which[] from dose_ode_root_info): mode changes, impacts,
     * controller actions. Returns 1 when the integrator must restart, 0 when it may go on. */
    int (*on_roots)(dose_model_t *m, const int *which);
    void (*sample)(const dose_model_t *m, const double *y, dose_sample_t *s);
    void (*initial_state)(dose_model_t *m);
    /* Atol scales per integrator state. */
    void (*state_scales)(const dose_model_t *m, double *scale);
} model_drive_t;

extern const model_drive_t dose_drive_hydraulic;
extern const model_drive_t dose_drive_cam;
/* jacobian.c: J[i*n + j] = d rhs_i / d y_j of each drive's right-hand side in the current
 * segment, for the stiff method (user pointer: the model; docs/stiff.md). */
int dose_hydraulic_jacobian(double t, const double *y, const double *fy, double *jac, void *user);
int dose_cam_jacobian(double t, const double *y, const double *fy, double *jac, void *user);

/* The run uses one of the stiff (Rosenbrock) methods: the analytic Jacobian, long steps. */
static inline int model_stiff_method(const dose_model_t *m)
{
    const int method = (int)m->params.solver_method;
    return method == DOSE_METHOD_RODAS4 || method == DOSE_METHOD_RODAS5P;
}

/* The value of root function k: its live value, or the constant sign it crossed to once it has
 * fired in this segment (a constant on the far side never crosses again). */
static inline double quiet_or_live(const dose_model_t *m, int k, double live)
{
    return m->quiet_sign[k] != 0 ? (double)m->quiet_sign[k] : live;
}

/* The roots among `roots` that fired (which[k] = +1 rose, -1 fell) fall silent, on their new side. */
static inline void silence_fired(dose_model_t *m, const int *which, const int *roots, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (which[roots[k]] != 0) m->quiet_sign[roots[k]] = (signed char)which[roots[k]];
}

void dose_model_derive(dose_model_t *m);
int dose_model_fail(const dose_model_t *m, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
double dose_motor_torque(const dose_model_t *m, double omega_m);
/* Breakaway force F_fric(0) and driving force P of the hydraulic plunger for a state. */
double dose_plunger_breakaway(const dose_model_t *m, double p_pow, double p_disp);
double dose_plunger_driving_force(const dose_model_t *m, double x, double p_pow, double p_disp);
double dose_plunger_friction(const dose_model_t *m, double v, double p_pow, double p_disp);
/* Q1 (delivery valve, to the consumer) and Q2 (supply valve, from the tank) at p_disp. */
void dose_dispenser_valve_flows(const dose_model_t *m, double p_disp, double *q_out, double *q_in);
/* The cam's pressure angle alpha for a lift s, s', s'' (docs/model.md, "Cam drive"). */
double dose_cam_pressure_angle(const dose_model_t *m, const double lift[3]);
/* Cam profile s, s', s'' at absolute angle phi within the frozen phase; nonzero on hook failure. */
int dose_cam_profile(const dose_model_t *m, double phi, double s[3]);
/* The fraction tau of the segment's phase at phi for the built-in laws (cam_drive.c). */
double dose_cam_phase_tau(const dose_model_t *m, double phi);
/* Locate the cam phase that phi (absolute) lies in, for motion in direction dir (+1/-1). */
void dose_cam_locate_phase(dose_model_t *m, double phi, int dir);
int dose_model_validate(dose_model_t *m);

#endif
