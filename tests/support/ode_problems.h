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
/* Drop a ball from 1 m, restitution 0.8, with the given method: impact k at t_k = t_1 +
 * sum 2 u_j / g, u_j = 0.8^j v_1, located to 1e-10, the height just past zero by at most
 * `overshoot`. zero_height: the jump puts the ball exactly on the floor (g = 0 at the restart:
 * inactive until it leaves zero) with both directions watched; otherwise the interpolated
 * height is kept and only falling crossings are watched. */
void check_bouncing_ball(int method, int zero_height, double overshoot);
/* The harmonic oscillator y'' = -y as (y, y'); root: y itself. */
int oscillator(double t, const double *y, double *f, void *u);
int first_component(double t, const double *y, double *g, void *u);
/* y' = 1: the state is the time. */
int unit_speed(double t, const double *y, double *f, void *u);

#endif
