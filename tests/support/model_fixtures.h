/* Models and runs shared by the model tests. */
#ifndef DOSE_TEST_MODEL_FIXTURES_H
#define DOSE_TEST_MODEL_FIXTURES_H

#include "dose.h"

/* A model of the drive with name=value pairs applied (NULL-terminated names); fails the test on
 * a refused value. */
dose_model_t *model_with(int drive, const char *const *names, const double *values);
void set_or_fail(dose_model_t *m, const char *name, double value);
double get_or_fail(const dose_model_t *m, const char *name);
dose_cycle_t new_cycle(void);
dose_state_t new_state(void);
/* Run n cycles, the last one's figures in *last; fails the test unless every cycle succeeds. */
void run_cycles(dose_model_t *m, int n, dose_cycle_t *last);

/* The cam follower's forces rebuilt from the parameters (docs/model.md section 5), so that tests check
 * the library's sums against their own: the load A2 p - A4 p8 + c (x0 + x), and the friction's
 * magnitude F0 + B4 |v| + B6 |p| + B8 |p8| (at v = 0 the breakaway force). */
double follower_load_force(const dose_model_t *m, double x, double p_disp);
double follower_friction_force(const dose_model_t *m, double v, double p_disp);

#endif
