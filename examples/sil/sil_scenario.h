/* The software-in-the-loop tests of the flow controllers (dosing_controller.h for the
 * hydraulic drive, cam_controller.h for the cam drive) against the libdose model of the
 * default pumps: the same source on the host (sil_host.c) and in the Cortex-M7 image
 * (firmware/test_main.c). Each: a set-point step, then a step in the consumer's pressure the
 * controller is not told about; the true delivered flow of every stroke (from the model, which
 * the controller never sees) must settle within the error bound of the set point within the
 * settling time of each step and stay there. */
#ifndef SIL_SCENARIO_H
#define SIL_SCENARIO_H

#include <stddef.h>

#define SIL_TICK 1e-3 /* s: the controllers' and the model's tick, 1 kHz */

/* Hydraulic drive: the stroke rate. */
#define SIL_HYD_FLOW_1 (150e-6 / 60.0) /* m^3/s: 150 mL/min from the start */
#define SIL_HYD_FLOW_2 (200e-6 / 60.0) /* 200 mL/min from the set-point step */
#define SIL_HYD_T_SETPOINT 15.0        /* s */
#define SIL_HYD_PRESSURE_2 12e6        /* Pa: the consumer's pressure after its step (6 MPa before) */
#define SIL_HYD_T_PRESSURE 35.0        /* s */
#define SIL_HYD_T_END 55.0             /* s */
#define SIL_HYD_SETTLE_TIME 8.0        /* s after each step */
#define SIL_HYD_SETTLE_ERROR 1e-3      /* relative: two ticks in a stroke period of 1.9 s */

/* Cam drive: the shaft speed, within the few percent the motor's slip allows. */
#define SIL_CAM_FLOW_1 (612e-6 / 60.0) /* m^3/s */
#define SIL_CAM_FLOW_2 (606e-6 / 60.0)
#define SIL_CAM_T_SETPOINT 10.0
#define SIL_CAM_PRESSURE_2 8e6
#define SIL_CAM_T_PRESSURE 20.0
#define SIL_CAM_T_END 30.0
#define SIL_CAM_SETTLE_TIME 5.0
#define SIL_CAM_SETTLE_ERROR 1e-3

/* One row of a response, per finished stroke. */
typedef struct sil_row {
    int drive;         /* DOSE_DRIVE_* */
    double t;          /* end of the stroke, s */
    double setpoint;   /* the set point the stroke was made for, m^3/s */
    double flow_true;  /* the model's delivered volume over the stroke / its period, m^3/s */
    double flow_est;   /* the controller's estimate, m^3/s */
    double command;    /* hydraulic: stroke rate for the next stroke, 1/s; cam: u */
    double p_line;     /* the consumer's pressure, Pa */
} sil_row_t;

/* Provided by the program that runs the scenario (sil_host.c, firmware/sil_output.c). */
void sil_emit_text(const char *text);
void sil_emit_row(const sil_row_t *row);

/* Run both scenarios in model memory `mem` of `size` bytes (>= dose_model_size()); prints the
 * CSV responses and the verdicts. Returns the number of failed checks. */
int sil_scenarios(void *mem, size_t size);

#endif
