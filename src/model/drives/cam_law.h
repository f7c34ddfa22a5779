/* Cam laws: the four phases of one revolution and the built-in lift functions. */
#ifndef DOSE_MODEL_CAM_LAW_H
#define DOSE_MODEL_CAM_LAW_H

enum { CAM_POLY7 = 0, CAM_POLY5 = 1, CAM_CYCLOIDAL = 2, CAM_HARMONIC = 3, CAM_USER = 4 };

enum { CAM_PHASE_RISE = 0, CAM_PHASE_DWELL_TOP = 1, CAM_PHASE_RETURN = 2, CAM_PHASE_DWELL_BOTTOM = 3 };

/* f(tau), f'(tau), f''(tau) of a built-in law (tau may stray slightly outside [0, 1]: the
 * polynomial or trigonometric form is simply continued there). */
void dose_cam_lift(int law, double tau, double f[3]);

/* s, ds/dphi, d2s/dphi2 within one phase of length beta, tau = (phi - phase start) / beta. */
void dose_cam_phase_profile(int law, int phase, double stroke, double beta, double tau, double s[3]);

#endif
