/* Small ODE problems and helpers shared by the integrator tests. */
#ifndef DOSE_TEST_ODE_PROBLEMS_H
#define DOSE_TEST_ODE_PROBLEMS_H

#include "dose.h"

#define GRAVITY 9.81

/* The integrator's statistics (fails the test if they cannot be read). */
dose_ode_stats_t stats_of(const dose_ode_t *ode);
/* A falling ball y = (height, speed); root: the height. */
int ball(double t, const double *y, double *f, void *u);
int height(double t, const double *y, double *g, void *u);
/* The harmonic oscillator y'' = -y as (y, y'); root: y itself. */
int oscillator(double t, const double *y, double *f, void *u);
int first_component(double t, const double *y, double *g, void *u);
/* y' = 1: the state is the time. */
int unit_speed(double t, const double *y, double *f, void *u);

#endif
