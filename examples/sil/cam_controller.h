/* A flow controller for the cam-drive pump as firmware would have it (examples/sil,
 * docs/firmware.md): tick-driven, no allocation, no library calls, plain C99. The motor command
 * u sets the shaft speed (in the model u scales the induction motor's torque, so the speed
 * moves by its slip: a narrow band, docs/firmware.md), and with it the strokes per minute.
 *
 * Sensors sampled every tick: the plunger position and the pump-head pressure. A revolution is
 * marked where the plunger rises through mid-stroke (the crossing time interpolated between
 * ticks); its dose is A (x_top - x_bottom) - C (p_top - p_bottom) as on the hydraulic drive
 * (dosing_controller.h), its flow that over the revolution's period. A PI law on the relative
 * flow error of each revolution sets u; anti-windup: the integral is held within u's limits.
 * The lower limit keeps the motor off its stall (docs/firmware.md). */
#ifndef CAM_CONTROLLER_H
#define CAM_CONTROLLER_H

typedef struct cam_controller_config {
    double tick;            /* s */
    double plunger_area;    /* A, m^2 */
    double stroke;          /* L, m */
    double head_compliance; /* C, m^3/Pa */
    double u_min, u_max;    /* motor command limits */
    double u_start;         /* command before the first measured revolution */
    double kp, ki;          /* PI gains: u per relative flow error (ki per revolution) */
} cam_controller_config_t;

typedef struct cam_sensors {
    double x;      /* plunger position, m */
    double p_head; /* pump-head pressure, Pa */
} cam_sensors_t;

typedef struct cam_controller {
    cam_controller_config_t cfg;
    double setpoint;      /* m^3/s */
    double t;             /* s */
    double u;             /* motor command */
    double integral;      /* the PI's integral part of u */
    double x_prev;        /* position of the last tick */
    double t_mark;        /* time of the last mid-stroke crossing, s; < 0 before the first */
    double x_top, p_top, x_bottom, p_bottom; /* extremes of the current revolution */
    unsigned long revolutions;
    double dose, flow, period; /* of the last finished revolution */
} cam_controller_t;

void cam_controller_init(cam_controller_t *c, const cam_controller_config_t *cfg, double setpoint);
void cam_controller_set_flow(cam_controller_t *c, double setpoint);
/* One tick: sensors in, motor command c->u out. Returns 1 in the tick that finished a
 * revolution (c->flow, c->dose, c->period and c->t_mark are then new). */
int cam_controller_tick(cam_controller_t *c, const cam_sensors_t *s);

#endif
