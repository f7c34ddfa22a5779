/* The motor command of the per-tick benchmarks (bench/tick.c, firmware/tick_main.c): what the
 * built-in cycle controller of dose_run_cycle does, decided tick by tick from the state as a
 * firmware loop would. Hydraulic: u = 1 until the plunger rests on the top stop (the limit
 * switch), then u = 0 until it is back on the bottom stop, then the next stroke at once. Cam:
 * u = 1 throughout. Header-only, plain C99, so that both programs step the same plant alike. */
#ifndef BENCH_TICK_LOAD_H
#define BENCH_TICK_LOAD_H

#include "dose.h"

typedef struct tick_load {
    int returning; /* hydraulic: the top switch has tripped, the motor is off */
} tick_load_t;

static inline double tick_load_command(tick_load_t *load, const dose_model_t *m)
{
    if (dose_model_drive(m) == DOSE_DRIVE_CAM) return 1.0;
    dose_state_t s;
    s.size = sizeof s;
    if (dose_get_state(m, &s) != DOSE_OK) return 0.0;
    if (s.mode == DOSE_MODE_AT_TOP) load->returning = 1;
    if (s.mode == DOSE_MODE_AT_BOTTOM) load->returning = 0;
    return load->returning ? 0.0 : 1.0;
}

#endif
