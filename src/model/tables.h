/* tables.h - laws given as tables of the caller's (dose_set_motor_table, dose_set_cam_table):
 * what the model keeps of them. The arrays stay the caller's: the model holds pointers to them
 * and to the caller's workspace of the cam's spline, so that nothing is allocated (docs/api.md,
 * "Tabulated laws"). */
#ifndef DOSE_MODEL_TABLES_H
#define DOSE_MODEL_TABLES_H

#include <stddef.h>

/* The motor's torque over its speed, interpolated by monotone piecewise cubics (motor_table.c);
 * n == 0: no table. */
typedef struct dose_motor_table {
    const double *omega, *torque;
    size_t n;
} dose_motor_table_t;

/* The cam's lift over one turn, a periodic cubic spline (drives/cam_table.c); n == 0: no table.
 * The knots phi[0..n-1] span [phi[0], phi[n-1]], which the turn [0, 2 pi) maps onto linearly
 * (angle_scale = (phi[n-1] - phi[0]) / 2 pi, within 1e-6 of 1); second derivatives of the
 * spline in curvature[0..n-1] (the caller's workspace). The lift is measured from its lowest
 * row (low) and spans `range`; the phases of the turn come from the rows (phase_start,
 * phase_length: rise, dwell at the top, return, dwell at the bottom). */
typedef struct dose_cam_table {
    const double *phi, *lift;
    const double *curvature;
    size_t n;
    double angle_scale, low, range;
    double phase_start[4], phase_length[4];
} dose_cam_table_t;

/* The torque of a motor table at motor speed omega_m, and its slope dM/d(omega_m) (slope may be
 * NULL). Outside the table the end values are held (slope 0). */
double dose_motor_table_torque(const dose_motor_table_t *t, double omega_m, double *slope);

#endif /* DOSE_MODEL_TABLES_H */
