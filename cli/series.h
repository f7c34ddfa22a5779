/* The time series of a run: the quantities of the CSV columns and the figure, in a growable
 * buffer (the library never allocates while running; the program may). */
#ifndef DOSESIM_SERIES_H
#define DOSESIM_SERIES_H

#include <stddef.h>

#include "dose.h"

/* One sample in SI units: the CSV's columns. */
typedef struct series_point {
    double t, phi, omega, x, v, p_pow, p_disp;
    double q_delivery, q_supply;     /* Q1 to the consumer, Q2 from the tank, m^3/s */
    double drive_torque, motor_torque;
    double u;
    int mode;                        /* DOSE_MODE_* */
    double load_torque;              /* pump or cam moment on the driven shaft, N*m (not in the CSV) */
    double pressure_angle;           /* cam pressure angle, rad (0 hydraulic; not in the CSV) */
} series_point_t;

typedef struct series {
    series_point_t *points;
    size_t count, capacity;
} series_t;

void series_point_from_sample(const dose_sample_t *s, series_point_t *p);
/* Append a copy. Returns 0, or -1 when the buffer cannot grow (out of memory). */
int series_append(series_t *s, const series_point_t *p);
void series_free(series_t *s);
/* Bytes one point takes, for messages about memory. */
size_t series_point_size(void);

#endif
