/* The cam drive's own parameters, data and state vector (cam.c, cam_jacobian.c). */
#ifndef DOSE_DRIVES_CAM_H
#define DOSE_DRIVES_CAM_H

#include "model/drives/cam_law.h"
#include "model/model_internal.h"

typedef struct cam_params {
    double law, rise, dwell_top, return_angle, dwell_bottom;
    double base_radius, eccentricity, friction;
} cam_params_t;

typedef struct cam_data {
    /* derived constants */
    double inertial_mass;                   /* m / (1 - mu_cam), the follower's mass seen by the cam */
    double s0;                              /* sqrt(R0^2 - e^2) */
    double phase_start[4], phase_length[4]; /* cam phases within one revolution */
    /* the segment, frozen at its start */
    int phase;
    double phase_start_abs; /* absolute angle at which the current phase began */
    int direction;          /* sign of omega */
    int motion_sign;        /* sign of v (friction) */
    int stuck;              /* the shaft held at rest by static friction */
    /* the run (to the end of the struct: dose_drive_cam.run_data_offset) */
    int cycle;            /* the run is a cycle: the end of its revolution is watched */
    double phi_cycle_end; /* the angle that ends the revolution of a cycle */
    int in_rise;          /* the current segment is the rise */
    double t_rise_start;  /* when the current rise began */
    double rise_time;     /* time spent in rises this cycle */
} cam_data_t;

/* The integrator's state vector. */
enum { CAM_PHI, CAM_OMEGA, CAM_P_DISP, CAM_V_OUT, CAM_V_IN, CAM_E_MOTOR, CAM_N_STATES };

static inline const cam_params_t *cam_params(const dose_model_t *m) { return dose_own_params(m); }
static inline const cam_data_t *cam_data(const dose_model_t *m) { return dose_own_data_const(m); }
static inline cam_data_t *cam_data_mut(dose_model_t *m) { return dose_own_data(m); }

/* Cam profile s, s', s'' at absolute angle phi within the frozen phase; nonzero on hook failure. */
int dose_cam_profile(const dose_model_t *m, double phi, double s[3]);
/* The fraction tau of the segment's phase at phi for the built-in laws. */
double dose_cam_phase_tau(const dose_model_t *m, double phi);
/* The phase that phi lies in, from the segment's phase on in its direction, and its fraction tau
 * there (the segment's phase and dose_cam_phase_tau's tau while phi is inside it). */
double dose_cam_phase_at(const dose_model_t *m, double phi, int *phase);
/* Locate the cam phase that phi (absolute) lies in, for motion in direction dir (+1/-1). */
void dose_cam_locate_phase(dose_model_t *m, double phi, int dir);
/* The cam's pressure angle alpha for a lift s, s', s'' (docs/model.md section 5, "Cam drive"). */
double dose_cam_pressure_angle(const dose_model_t *m, const double lift[3]);
int dose_cam_jacobian(double t, const double *y, const double *fy, double *jac, void *user);

#endif /* DOSE_DRIVES_CAM_H */
