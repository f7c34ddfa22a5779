/* The time series of a run: the quantities of the CSV columns and the figure, in a growable
 * buffer (the library never allocates while running; the program may), thinned as it grows
 * when it feeds only a figure. */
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
    size_t limit;   /* 0: every point is kept; else thinned for the figure when it reaches limit
                       points (series.c), so it never holds more than limit */
} series_t;

/* The limit of a figure's series: 131072 points, 13 MB, about 2 400 slices of the run's time;
 * the figure's plot is 866 pixels wide. */
enum { SERIES_FIGURE_LIMIT = 1 << 17 };

void series_point_from_sample(const dose_sample_t *s, series_point_t *p);
/* Append a copy (thinning first when the limit is reached). Returns 0, or -1 when the buffer
 * cannot grow (out of memory). */
int series_append(series_t *s, const series_point_t *p);
void series_free(series_t *s);
/* Bytes one point takes, for messages about memory. */
size_t series_point_size(void);

#endif
