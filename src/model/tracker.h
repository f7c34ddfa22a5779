/*
 * tracker.h - the extremes and start values of a cycle, kept by the run loop (run.c) at every
 * step end and restart and, for the stiff methods, inside the steps (tracker.c).
 */
#ifndef DOSE_MODEL_TRACKER_H
#define DOSE_MODEL_TRACKER_H

#include "model/model_internal.h"

/* The quantities whose extremes a cycle reports. */
enum { TRACK_P_DISP, TRACK_P_POW, TRACK_OMEGA, TRACK_TORQUE, TRACK_ALPHA, N_TRACKED };

typedef struct cycle_tracker {
    double t_start, v_out0, v_in0, e0;
    double hi[N_TRACKED], lo[N_TRACKED]; /* running extremes */
    double last[N_TRACKED];              /* the values at the last point tracked */
} cycle_tracker_t;

/* A cycle starts at the model's present state. */
void dose_tracker_start(const dose_model_t *m, cycle_tracker_t *c);
/* The model's present state (m->plant, m->u) is a point of the cycle. */
void dose_tracker_point(const dose_model_t *m, cycle_tracker_t *c);
/* The accepted step (t_prev, t] has ended at the model's present state: its end, and for a
 * method with long steps its inside (on the interpolant; the model is not changed). */
void dose_tracker_step(const dose_model_t *m, cycle_tracker_t *c, double t_prev, double t);

#endif /* DOSE_MODEL_TRACKER_H */
