/* The software-in-the-loop test of the dosing controller (dosing_controller.h) against the
 * libdose model of the default hydraulic pump: the same source on the host (sil_host.c) and in
 * the Cortex-M7 image (firmware/test_main.c). A set-point step, then a step in the consumer's
 * pressure; the true delivered flow of every stroke (from the model, which the controller
 * never sees) must settle within SIL_SETTLE_ERROR of the set point within SIL_SETTLE_TIME of
 * each step and stay there. */
#ifndef SIL_SCENARIO_H
#define SIL_SCENARIO_H

#include <stddef.h>

#define SIL_TICK 1e-3                 /* s: the controller's and the model's tick, 1 kHz */
#define SIL_FLOW_1 (150e-6 / 60.0)    /* m^3/s: 150 mL/min from the start */
#define SIL_FLOW_2 (200e-6 / 60.0)    /* 200 mL/min from SIL_T_SETPOINT */
#define SIL_T_SETPOINT 15.0           /* s (sil_scenario.c prints both step times) */
#define SIL_PRESSURE_2 12e6           /* Pa: the consumer's pressure from SIL_T_PRESSURE (6 MPa before) */
#define SIL_T_PRESSURE 35.0           /* s */
#define SIL_T_END 55.0                /* s */
#define SIL_SETTLE_TIME 8.0           /* s after each step */
#define SIL_SETTLE_ERROR 1e-3         /* relative: two ticks in a stroke period of 1.9 s */

/* One row of the response, per finished stroke. */
typedef struct sil_row {
    double t;          /* end of the stroke, s */
    double setpoint;   /* the set point the stroke was timed for, m^3/s */
    double flow_true;  /* the model's delivered volume over the stroke / its period, m^3/s */
    double flow_est;   /* the controller's estimate, m^3/s */
    double rate;       /* the controller's stroke-rate command for the next stroke, 1/s */
    double p_line;     /* the consumer's pressure, Pa */
} sil_row_t;

/* Provided by the program that runs the scenario (sil_host.c, firmware/sil_output.c). */
void sil_emit_text(const char *text);
void sil_emit_row(const sil_row_t *row);

/* Run the scenario in model memory `mem` of `size` bytes (>= dose_model_size()); prints the
 * CSV response and the verdict. Returns the number of failed checks. */
int sil_scenarios(void *mem, size_t size);

#endif
