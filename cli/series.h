/* The time series of a run: the quantities of the CSV columns and the figure, in a growable
 * buffer (the library never allocates while running; the program may), thinned as it grows
 * when it feeds only a figure. */
#ifndef DOSESIM_SERIES_H
#define DOSESIM_SERIES_H

#include <stddef.h>

#include "dose.h"

/* The quantities a figure plots (svg.c's panels) and u: those with an envelope. */
enum { SERIES_BANDS = 9 };

/* One sample in SI units: the CSV's columns. */
typedef struct series_point {
    double t, phi, omega, x, v, p_pow, p_disp;
    double q_delivery, q_supply;     /* Q1 to the consumer, Q2 from the tank, m^3/s */
    double drive_torque, motor_torque;
    double u;
    int mode;                        /* DOSE_MODE_* */
    double load_torque;              /* pump or cam moment on the driven shaft, N*m (not in the CSV) */
    double pressure_angle;           /* cam pressure angle, rad (0 hydraulic; not in the CSV) */
    /* The envelope of each plotted quantity (series_band_of) since the point before: the lowest
     * and highest value the integrator gave from just after that point up to this one (the
     * library's recorder, dose_recorder_t); the value itself where nothing else is known. */
    double lo[SERIES_BANDS], hi[SERIES_BANDS];
} series_point_t;

typedef struct series {
    series_point_t *points;
    size_t count, capacity;
    size_t limit;   /* 0: every point is kept; else thinned for the figure when it reaches limit
                       points (series.c), so it never holds more than limit */
} series_t;

/* The limit of a figure's series: 65536 points, 17 MB, about 1 100 slices of the run's time;
 * the figure's plot is 866 pixels wide. */
enum { SERIES_FIGURE_LIMIT = 1 << 16 };

void series_point_from_sample(const dose_sample_t *s, series_point_t *p);
/* A recorded sample with its envelope (lo, hi: the recorder's, dose_recorder_t). */
void series_point_from_recorded(const dose_sample_t *s, const dose_sample_t *lo, const dose_sample_t *hi,
                                series_point_t *p);
/* The band index of the quantity at offsetof(series_point_t, member), or -1 if it has none. */
int series_band_of(size_t offset);
/* The envelope of the quantity at `offset` of p: its band, or the value itself if it has none. */
double series_low(const series_point_t *p, size_t offset);
double series_high(const series_point_t *p, size_t offset);
/* Append a copy (thinning first when the limit is reached). Returns 0, or -1 when the buffer
 * cannot grow (out of memory). */
int series_append(series_t *s, const series_point_t *p);
void series_free(series_t *s);
/* Bytes one point takes, for messages about memory. */
size_t series_point_size(void);

#endif
