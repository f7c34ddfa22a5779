/* The figure: the paper's Figure 7 panels stacked on a shared time axis, as SVG 1.1. */
#ifndef DOSESIM_SVG_H
#define DOSESIM_SVG_H

#include <stdio.h>

#include "series.h"

/* One design's curve in every panel. */
typedef struct plot_trace {
    const char *label;      /* the design's name (legend of a comparison) */
    const series_t *series;
    size_t first, count;    /* the points shown */
    double t0;              /* subtracted from t: a comparison starts each trace at 0 */
    int drive;              /* DOSE_DRIVE_*: the power-cylinder panel is hydraulic only */
    double gear_ratio;      /* i: a comparison plots the motor speed i*omega */
} plot_trace_t;

typedef struct plot {
    const char *title;
    const char *time_label;      /* label of the time axis */
    const plot_trace_t *traces;
    size_t ntraces;              /* 1 for a run; a comparison colours the traces apart and shows
                                    the motor speed i*omega, which both drives share, rather than
                                    the driven shaft's, which a gearbox divides */
    const double *cycle_starts;  /* times of dashed "cycle N" markers (NULL: none) */
    size_t ncycle_starts;
} plot_t;

/* Write the figure. standalone != 0: a complete SVG file (XML declaration, namespace);
 * 0: an <svg> element to place inside HTML. */
void svg_write(FILE *f, const plot_t *p, int standalone);

/* Where svg_write puts time: t_lo .. t_hi from x_lo to x_hi, the panels from y_top to
 * y_bottom (the time cursor of the report's animation, cli/animation.c). */
typedef struct svg_time_geometry {
    double t_lo, t_hi, x_lo, x_hi, y_top, y_bottom;
} svg_time_geometry_t;

void svg_time_geometry(const plot_t *p, svg_time_geometry_t *g);

#endif
