/* Axis ranges and ticks with nice numbers (1, 2, 5 times a power of ten). */
#ifndef DOSESIM_TICKS_H
#define DOSESIM_TICKS_H

#include <stddef.h>

typedef struct axis {
    double lo, hi;  /* the axis range */
    double step;    /* distance between ticks */
    int decimals;   /* decimals that show a tick value exactly */
} axis_t;

/* An axis for data in [min, max] with about target ticks. widen != 0 rounds the range out to
 * whole ticks (value axes); widen == 0 keeps [min, max] as it is (the time axis). A range of
 * zero width is opened around its value. */
void axis_nice(double min, double max, int target, int widen, axis_t *a);
/* A value axis for data in [min, max]: the data's range and AXIS_MARGIN of it on each side,
 * never across zero when the data is all on one side of it (0…20 mm of data: 0…20.8 mm),
 * with about target ticks inside it. */
#define AXIS_MARGIN 0.04
void axis_for_data(double min, double max, int target, axis_t *a);
/* The first tick at or above a->lo. */
double axis_first_tick(const axis_t *a);
/* A tick value as text ("0.25", "150", never "-0"). */
void axis_format(const axis_t *a, double value, char *out, size_t size);

#endif
