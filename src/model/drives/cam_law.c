/* Built-in cam laws (docs/model.md section 5, "Cam law"). */
#include "model/drives/cam_law.h"

#include <math.h>

#include "constants.h"

void dose_cam_lift(int law, double tau, double f[3])
{
    double t2 = tau * tau, t3 = t2 * tau;
    switch (law) {
    case CAM_POLY5:
        f[0] = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
        f[1] = t2 * (30.0 - 60.0 * tau + 30.0 * t2);
        f[2] = tau * (60.0 - 180.0 * tau + 120.0 * t2);
        break;
    case CAM_CYCLOIDAL:
        f[0] = tau - sin(2.0 * DOSE_PI * tau) / (2.0 * DOSE_PI);
        f[1] = 1.0 - cos(2.0 * DOSE_PI * tau);
        f[2] = 2.0 * DOSE_PI * sin(2.0 * DOSE_PI * tau);
        break;
    case CAM_HARMONIC:
        f[0] = 0.5 * (1.0 - cos(DOSE_PI * tau));
        f[1] = 0.5 * DOSE_PI * sin(DOSE_PI * tau);
        f[2] = 0.5 * DOSE_PI * DOSE_PI * cos(DOSE_PI * tau);
        break;
    default: /* CAM_POLY7, the paper's law */
        f[0] = t3 * tau * (35.0 - 84.0 * tau + 70.0 * t2 - 20.0 * t3);
        f[1] = t3 * (140.0 - 420.0 * tau + 420.0 * t2 - 140.0 * t3);
        f[2] = t2 * (420.0 - 1680.0 * tau + 2100.0 * t2 - 840.0 * t3);
        break;
    }
}

void dose_cam_phase_profile(int law, int phase, double stroke, double beta, double tau, double s[3])
{
    double f[3];
    switch (phase) {
    case CAM_PHASE_RISE:
        dose_cam_lift(law, tau, f);
        s[0] = stroke * f[0];
        s[1] = stroke * f[1] / beta;
        s[2] = stroke * f[2] / (beta * beta);
        break;
    case CAM_PHASE_RETURN:
        dose_cam_lift(law, tau, f);
        s[0] = stroke * (1.0 - f[0]);
        s[1] = -stroke * f[1] / beta;
        s[2] = -stroke * f[2] / (beta * beta);
        break;
    case CAM_PHASE_DWELL_TOP: s[0] = stroke, s[1] = 0.0, s[2] = 0.0; break;
    default: s[0] = 0.0, s[1] = 0.0, s[2] = 0.0; break;
    }
}
